//! The status line `plp verify` keeps on stderr (when it is a terminal)
//! while a query is checked: the query, the runs simulated so far (once the
//! statistical engine has finished one) and the time taken, redrawn four
//! times a second.

use std::io::Write;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Runs `work` with a run counter and shows `label` with the count until
/// `work` returns; the line is cleared afterwards.
pub fn with_run_counter<T>(label: &str, work: impl FnOnce(Arc<AtomicU64>) -> T) -> T {
    let runs = Arc::new(AtomicU64::new(0));
    let done = Arc::new(AtomicBool::new(false));
    let ticker = {
        let (runs, done, label) = (runs.clone(), done.clone(), label.to_owned());
        std::thread::spawn(move || {
            let start = Instant::now();
            let mut err = std::io::stderr();
            while !done.load(Ordering::Relaxed) {
                let seconds = start.elapsed().as_secs_f64();
                let _ = match runs.load(Ordering::Relaxed) {
                    0 => write!(err, "\r\x1b[2K{label}: {seconds:.1} s"),
                    n => write!(err, "\r\x1b[2K{label}: {n} runs, {seconds:.1} s"),
                };
                let _ = err.flush();
                // Sleep in short steps so that a fast query ends at once.
                for _ in 0..25 {
                    if done.load(Ordering::Relaxed) {
                        break;
                    }
                    std::thread::sleep(Duration::from_millis(10));
                }
            }
            let _ = write!(err, "\r\x1b[2K");
            let _ = err.flush();
        })
    };
    let out = work(runs);
    done.store(true, Ordering::Relaxed);
    let _ = ticker.join();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_counter_reaches_the_work_and_the_result_comes_back() {
        let n = with_run_counter("test", |runs| {
            runs.fetch_add(3, Ordering::Relaxed);
            runs.load(Ordering::Relaxed) * 2
        });
        assert_eq!(n, 6);
    }
}
