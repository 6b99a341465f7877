//! Freeing large values off the critical path.
//!
//! A loaded system of 90,000 PLPs is millions of small allocations: freeing
//! it item by item takes a noticeable share of a compile. Once the network
//! is built the system is freed on a thread of its own while the writer runs
//! (the writer leaves a core idle now and then), and the network itself is
//! never freed: the process ends right after writing it.

use std::thread::JoinHandle;

/// Frees `value` on a new thread; [`Freeing::wait`] waits for it to finish.
pub fn in_background<T: Send + 'static>(value: T) -> Freeing {
    Freeing(std::thread::spawn(move || drop(value)))
}

/// A value being freed by [`in_background`].
pub struct Freeing(JoinHandle<()>);

impl Freeing {
    /// Waits until the value is freed. A panic while freeing (a bug in a
    /// destructor) is raised again here.
    pub fn wait(self) {
        if let Err(panic) = self.0.join() {
            std::panic::resume_unwind(panic);
        }
    }
}
