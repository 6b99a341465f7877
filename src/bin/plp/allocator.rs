//! The allocator and its one setting.
//!
//! `plp` allocates with mimalloc: the compile pipeline makes millions of
//! small allocations, on several threads; mimalloc is faster than the
//! system allocator on them and reuses memory freed by another thread (see
//! the README's performance table). It is built with `no_thp`: with
//! transparent huge pages the kernel zeroes 2 MB per first touch, which
//! cost more system time than it saved.
//!
//! mimalloc 3 keeps the pages it frees for a second before it gives them
//! back to the system (its `purge_delay`). A compile frees large parts of
//! its memory on the way (the loader's warnings and parse tables, the
//! loaded model while the file is written) and allocates as much anew, so
//! with that delay its resident memory is the sum of both: on the
//! 90,000-automaton benchmarks, 80 MB more than with a delay of 10 ms (the
//! delay of mimalloc 2), at the same speed. Every page given back and used
//! again costs a page fault, though: a delay of 30 ms gave the same peaks
//! as 10 ms and took about 5 % off the time (eight runs of each benchmark
//! at each delay); 50 ms added 10 MB to the sequence's peak, 100 ms 20 MB.
//! mimalloc reads the setting
//! from the environment when the process starts (setting it later needs
//! `unsafe` FFI, which the workspace forbids), so `plp` starts itself once
//! more with [`PURGE_DELAY_VAR`] set to [`PURGE_DELAY_MS`] when it is not
//! set. A value the caller set is kept; where starting again is not
//! possible, `plp` goes on with mimalloc's default.

/// mimalloc's environment variable for its purge delay (milliseconds).
pub const PURGE_DELAY_VAR: &str = "MIMALLOC_PURGE_DELAY";

/// The purge delay `plp` runs with unless the caller set another.
pub const PURGE_DELAY_MS: &str = "30";

#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Replaces this process with `plp` itself, with the same arguments and the
/// purge delay set, when the environment does not set one; returns (and
/// the process goes on as it is) when it does, or when the replacement
/// cannot start.
pub fn start_with_purge_delay() {
    if std::env::var_os(PURGE_DELAY_VAR).is_some() {
        return;
    }
    #[cfg(unix)]
    {
        use std::os::unix::process::CommandExt;
        let Ok(exe) = std::env::current_exe() else {
            return;
        };
        let mut args = std::env::args_os();
        let mut command = std::process::Command::new(exe);
        if let Some(name) = args.next() {
            command.arg0(name);
        }
        // `exec` returns only if the new image could not start.
        let _failed = command
            .args(args)
            .env(PURGE_DELAY_VAR, PURGE_DELAY_MS)
            .exec();
    }
}

/// The purge delay this process runs with, as the environment gives it
/// (`None`: mimalloc's default).
pub fn purge_delay() -> Option<String> {
    std::env::var_os(PURGE_DELAY_VAR).map(|v| v.to_string_lossy().into_owned())
}
