//! The allocator and its one setting: the only place of the workspace that
//! knows which allocator runs, and the only `unsafe` code.
//!
//! `plp` allocates with mimalloc: the compile pipeline makes millions of
//! small allocations, on several threads; mimalloc is faster than the
//! system allocator on them and reuses memory freed by another thread. It
//! is built with `no_thp`: with transparent huge pages the kernel zeroes
//! 2 MB per first touch, which cost more system time than it saved.
//!
//! mimalloc 3 keeps the pages it frees for a second before it gives them
//! back to the system (its `purge_delay`). A compile frees large parts of
//! its memory on the way (the loader's warnings and parse tables, the
//! loaded model while the file is written) and allocates as much anew, so
//! with that delay its resident memory is the sum of both: on the
//! 90,000-automaton benchmarks, 80 MB more than with a delay of 10 ms (the
//! delay of mimalloc 2), at the same speed. Every page given back and used
//! again costs a page fault, though: a delay of 30 ms gives the same peaks
//! as 10 ms and is about 5 % faster; 50 ms adds 10 MB to the sequence's
//! peak. So `plp` sets the delay to [`PURGE_DELAY_MS`] before it allocates
//! anything large, unless the environment sets `MIMALLOC_PURGE_DELAY`
//! (which mimalloc reads itself, and which is kept).

/// The purge delay `plp` runs with unless the environment sets another, in
/// milliseconds.
pub const PURGE_DELAY_MS: i64 = 30;

/// mimalloc's environment variable for its purge delay (milliseconds).
pub const PURGE_DELAY_VAR: &str = "MIMALLOC_PURGE_DELAY";

/// `mi_option_purge_delay` in mimalloc 3's `mi_option_t` (its header
/// `mimalloc.h` numbers the options in order; the Rust binding names this
/// one only for mimalloc 2).
const MI_OPTION_PURGE_DELAY: libmimalloc_sys::mi_option_t = 15;

#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Sets the purge delay, unless the environment sets one.
pub fn set_purge_delay() {
    if std::env::var_os(PURGE_DELAY_VAR).is_some() {
        return;
    }
    // SAFETY: `mi_option_set` takes a plain integer option id and value and
    // only stores the value in mimalloc's option table (an atomic store);
    // the id is a valid option of the mimalloc version this binary links
    // (libmimalloc-sys builds mimalloc 3 unless its `v2` feature is on, and
    // this crate does not turn it on). It has no other precondition.
    #[allow(unsafe_code)]
    unsafe {
        libmimalloc_sys::mi_option_set(MI_OPTION_PURGE_DELAY, PURGE_DELAY_MS as _);
    }
}

/// The purge delay this process runs with, in milliseconds.
pub fn purge_delay() -> String {
    std::env::var(PURGE_DELAY_VAR).unwrap_or_else(|_| PURGE_DELAY_MS.to_string())
}
