//! The drift test: Wald's sequential probability ratio test of a declared
//! success probability, run again and again over an unbounded log.
//!
//! One test weighs H0: p = p0 (the declared probability) against
//! H1: p = p1 = max(p0 − δ, 0.0001) with error rates α and β = α. Each
//! run's outcome adds ln(p1 / p0) (a success) or ln((1 − p1) / (1 − p0))
//! (a failure) to the log-likelihood ratio; the test accepts H1 when the
//! ratio reaches ln((1 − β) / α) and accepts H0 when it falls to
//! ln(β / (1 − α)). Either way it then starts again.
//!
//! **Restarts spend α.** A monitor restarts its test after every
//! acceptance of H0 (on a PLP that behaves as declared, every 80 runs or
//! so for p0 = 0.9, δ = 0.1), and each new test may raise a false alarm
//! with probability up to α: with a fixed α = 0.05, two thirds of logs of
//! 2,000 runs at the declared probability would report a drift. So the
//! `k`-th test since the last report uses α_k = α · 6 / (π² k²) (the
//! α_k add up to α) for its upper boundary: by Ville's inequality each
//! test raises a false alarm with probability at most α_k / (1 − β), so a
//! PLP that behaves as declared is reported at most with probability
//! α / (1 − α) over the whole log, however long. The boundary grows
//! slowly (2 ln k), so a real drift is still found within a few dozen
//! runs. After a report the count starts again at `k = 1`.

use std::f64::consts::PI;

/// One PLP's (or one success case's) drift test.
#[derive(Debug, Clone)]
pub(super) struct Sprt {
    /// The declared probability.
    pub(super) p0: f64,
    /// The alternative.
    pub(super) p1: f64,
    /// Whether the test runs (p1 < p0).
    pub(super) active: bool,
    /// The increment of a success.
    ls: f64,
    /// The increment of a failure.
    lf: f64,
    /// The overall error rate.
    alpha: f64,
    /// The boundary of H1 for the current test.
    upper: f64,
    /// The boundary of H0 for the current test.
    lower: f64,
    /// The log-likelihood ratio so far.
    llr: f64,
    /// Runs in the current test.
    pub(super) runs: u32,
    /// Successes in the current test.
    pub(super) successes: u32,
    /// The number of the current test since the last report (from 1).
    pub(super) test: u32,
}

/// What a test found when it accepted H1.
#[derive(Debug, Clone, Copy)]
pub(super) struct Drift {
    /// Successes in the test.
    pub(super) successes: u32,
    /// Runs in the test.
    pub(super) runs: u32,
    /// The number of the test since the last report (from 1).
    pub(super) test: u32,
    /// The test's own α.
    pub(super) alpha_k: f64,
}

/// The smallest alternative probability.
const MIN_P1: f64 = 0.0001;

impl Sprt {
    /// A test of `p0` with the overall error rate `alpha` and the
    /// indifference `delta`.
    pub(super) fn new(p0: f64, alpha: f64, delta: f64) -> Sprt {
        let p1 = (p0 - delta).max(MIN_P1);
        let active = p1 < p0 && p0 <= 1.0;
        let mut s = Sprt {
            p0,
            p1,
            active,
            ls: (p1 / p0).ln(),
            // A failure of a PLP declared to always succeed: infinitely
            // more likely under H1.
            lf: ((1.0 - p1) / (1.0 - p0)).ln(),
            alpha,
            upper: 0.0,
            lower: 0.0,
            llr: 0.0,
            runs: 0,
            successes: 0,
            test: 1,
        };
        s.restart();
        s
    }

    /// The α of test `k`.
    fn alpha_k(&self, k: u32) -> f64 {
        let k = f64::from(k);
        self.alpha * 6.0 / (PI * PI * k * k)
    }

    /// Starts the current test (number `self.test`) from nothing.
    fn restart(&mut self) {
        let a = self.alpha_k(self.test);
        let b = self.alpha;
        self.upper = ((1.0 - b) / a).ln();
        self.lower = (b / (1.0 - a)).ln();
        self.llr = 0.0;
        self.runs = 0;
        self.successes = 0;
    }

    /// Adds one run's outcome; `Some` when the test accepts H1 (then it has
    /// started again, as the first test since a report).
    pub(super) fn update(&mut self, success: bool) -> Option<Drift> {
        if !self.active {
            return None;
        }
        self.runs += 1;
        if success {
            self.successes += 1;
            self.llr += self.ls;
        } else {
            self.llr += self.lf;
        }
        if self.llr >= self.upper {
            let found = Drift {
                successes: self.successes,
                runs: self.runs,
                test: self.test,
                alpha_k: self.alpha_k(self.test),
            };
            self.test = 1;
            self.restart();
            Some(found)
        } else if self.llr <= self.lower {
            self.test = self.test.saturating_add(1);
            self.restart();
            None
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_failures_are_found_and_all_successes_are_not() {
        let mut s = Sprt::new(0.9, 0.05, 0.1);
        // ln(0.2 / 0.1) = 0.693 per failure; the boundary is ln(0.95 / 0.0304) = 3.44.
        let found = (1..=10).find_map(|i| s.update(false).map(|d| (i, d)));
        let (i, d) = found.expect("found");
        assert_eq!(i, 5);
        assert_eq!((d.successes, d.runs, d.test), (0, 5, 1));
        let mut s = Sprt::new(0.9, 0.05, 0.1);
        assert!((0..10_000).all(|_| s.update(true).is_none()));
        assert!(s.test > 100);
    }

    #[test]
    fn degenerate_probabilities_are_not_tested() {
        assert!(!Sprt::new(0.0, 0.05, 0.1).active);
        assert!(!Sprt::new(0.0001, 0.05, 0.1).active);
        assert!(Sprt::new(0.05, 0.05, 0.1).active);
        let mut one = Sprt::new(1.0, 0.05, 0.1);
        assert!(one.update(true).is_none());
        assert!(one.update(false).is_some());
    }
}
