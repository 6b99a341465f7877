//! Freeing large values off the critical path.
//!
//! A loaded system of 90,000 PLPs is millions of small allocations: freeing
//! it item by item takes a noticeable share of a compile. The loader's
//! warnings (by default only the first few of each code are kept; with
//! `--all-warnings` a generated system has one per PLP) are freed on a
//! thread of their own while the system is validated or translated; once
//! the network is built the system is freed the same way while the writer
//! runs (the writer leaves a core idle now and then), and the network
//! itself is never freed: the process ends right after writing it.

/// Runs `work` while `value` is freed on a thread of its own, and returns
/// what `work` gave once both are done. A panic while freeing (a bug in a
/// destructor) is raised again here.
pub fn while_freeing<T: Send + 'static, R>(value: T, work: impl FnOnce() -> R) -> R {
    let freeing = std::thread::spawn(move || drop(value));
    let out = work();
    if let Err(panic) = freeing.join() {
        std::panic::resume_unwind(panic);
    }
    out
}
