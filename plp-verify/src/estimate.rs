//! Probability estimation: exact (Clopper–Pearson) binomial intervals and
//! UPPAAL's sequential stopping rule.
//!
//! After `n` runs with `k` successes the interval at confidence `1 − α` is
//! `[Beta⁻¹(α/2; k, n−k+1), Beta⁻¹(1−α/2; k+1, n−k)]` (0 when `k = 0`, 1 when
//! `k = n`). Sequential estimation stops at the first `n` where **both**
//! `p̂ − lower ≤ ε` and `upper − p̂ ≤ ε` (`p̂ = k/n`), which reproduces the
//! documented run counts of UPPAAL: 72 runs when every run fails (ε = α =
//! 0.05) and about 400 in the worst case (p ≈ 0.5), see `uppaal-format.md` §6.
//!
//! The rule needs no quantile: `lower ≥ p̂ − ε` holds exactly when the Beta
//! CDF at `p̂ − ε` is at most `α/2`, and likewise for the upper side, so each
//! check costs two incomplete-beta evaluations.
//!
//! ```
//! use plp_verify::estimate::{clopper_pearson, precise_enough};
//! let (lo, hi) = clopper_pearson(0, 72, 0.05);
//! assert_eq!(lo, 0.0);
//! assert!(hi <= 0.05 && precise_enough(0, 72, 0.05, 0.05));
//! assert!(!precise_enough(0, 71, 0.05, 0.05));
//! ```

use crate::special::beta_cdf;

pub use plp_core::special::clopper_pearson;

/// Whether the interval after `k` successes in `n` runs is within ±`epsilon`
/// of `k/n` on both sides (UPPAAL's sequential stopping rule).
pub fn precise_enough(k: u64, n: u64, alpha: f64, epsilon: f64) -> bool {
    if n == 0 {
        return false;
    }
    let k = k.min(n);
    let (kf, nf) = (k as f64, n as f64);
    let p = kf / nf;
    // lower >= p - ε  ⇔  CDF_{Beta(k, n-k+1)}(p - ε) <= α/2
    let low_ok =
        k == 0 || p - epsilon <= 0.0 || beta_cdf(p - epsilon, kf, nf - kf + 1.0) <= alpha / 2.0;
    if !low_ok {
        return false;
    }
    // upper <= p + ε  ⇔  CDF_{Beta(k+1, n-k)}(p + ε) >= 1 - α/2
    k == n || p + epsilon >= 1.0 || beta_cdf(p + epsilon, kf + 1.0, nf - kf) >= 1.0 - alpha / 2.0
}

/// A sequential estimator: feed outcomes in run order until [`Estimator::done`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimator {
    /// Runs so far.
    pub runs: u64,
    /// Successes so far.
    pub successes: u64,
    alpha: f64,
    epsilon: f64,
}

impl Estimator {
    /// A new estimator.
    pub fn new(alpha: f64, epsilon: f64) -> Estimator {
        Estimator {
            runs: 0,
            successes: 0,
            alpha,
            epsilon,
        }
    }

    /// Adds one outcome; returns whether the estimate is now precise enough.
    pub fn push(&mut self, success: bool) -> bool {
        self.runs += 1;
        self.successes += u64::from(success);
        self.done()
    }

    /// Whether the stopping rule holds.
    pub fn done(&self) -> bool {
        precise_enough(self.successes, self.runs, self.alpha, self.epsilon)
    }
}

/// The number of runs sequential estimation needs when the runs produce the
/// outcomes of `outcome(i)` (for tests and documentation).
pub fn runs_needed(alpha: f64, epsilon: f64, limit: u64, outcome: impl Fn(u64) -> bool) -> u64 {
    let mut e = Estimator::new(alpha, epsilon);
    for i in 0..limit {
        if e.push(outcome(i)) {
            return e.runs;
        }
    }
    limit
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_failures_stop_at_72() {
        assert_eq!(runs_needed(0.05, 0.05, 10_000, |_| false), 72);
        assert_eq!(runs_needed(0.05, 0.05, 10_000, |_| true), 72);
    }

    #[test]
    fn worst_case_is_about_400() {
        // Alternating outcomes keep p̂ at 1/2.
        let n = runs_needed(0.05, 0.05, 10_000, |i| i % 2 == 0);
        assert!((400..=411).contains(&n), "{n}");
        // Every k/n has stopped by 404 (uppaal-format.md §6).
        for n in 404..420u64 {
            for k in 0..=n {
                assert!(precise_enough(k, n, 0.05, 0.05), "{k}/{n}");
            }
        }
        assert!(!precise_enough(200, 400, 0.05, 0.05));
        assert!(precise_enough(201, 402, 0.05, 0.05));
    }

    #[test]
    fn interval_matches_known_values() {
        // R: binom.test(3, 10)$conf.int = 0.06673951 0.65245285
        let (lo, hi) = clopper_pearson(3, 10, 0.05);
        assert!((lo - 0.066_739_51).abs() < 1e-7, "{lo}");
        assert!((hi - 0.652_452_85).abs() < 1e-7, "{hi}");
        let (lo, hi) = clopper_pearson(10, 10, 0.05);
        assert!((lo - 0.691_502_3).abs() < 1e-6 && hi == 1.0, "{lo}");
    }
}
