//! Wald's sequential probability ratio test for `Pr(…) >= θ` / `<= θ`, with
//! the indifference region `[θ − δ, θ + δ]` and error bounds α (false
//! positives) and β (false negatives), as UPPAAL does (`uppaal-format.md` §6).
//!
//! For `>= θ`: p0 = θ + δ, p1 = θ − δ (clamped to `[0, 1]`). After each run
//! the log-likelihood ratio moves by `ln(p1/p0)` on a success and by
//! `ln((1−p1)/(1−p0))` on a failure; the test accepts "`>= θ`" when the ratio
//! falls to `ln(β/(1−α))` and rejects it when it climbs to `ln((1−β)/α)`.
//! `<= θ` is the mirror image (outcomes and θ complemented). `>= 0` and
//! `<= 1` hold whatever the probability and are accepted after one run.
//!
//! ```
//! use plp_verify::sprt::{Decision, Sprt};
//! use plp_core::query::Relation;
//! let mut t = Sprt::new(Relation::AtLeast, 0.5, 0.01, 0.05, 0.05);
//! let mut d = Decision::Undecided;
//! let mut n = 0;
//! while d == Decision::Undecided { d = t.push(true); n += 1; }
//! assert_eq!(d, Decision::Accept);
//! assert!(n < 200);
//! ```

use plp_core::query::Relation;
use serde::{Deserialize, Serialize};

/// The state of a sequential test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Decision {
    /// More runs are needed.
    Undecided,
    /// The hypothesis (`>= θ` or `<= θ`) is accepted.
    Accept,
    /// The hypothesis is rejected.
    Reject,
}

/// A running SPRT.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sprt {
    mirror: bool,
    /// `>= 0` or `<= 1`: true whatever the probability.
    trivial: bool,
    on_success: f64,
    on_failure: f64,
    accept_at: f64,
    reject_at: f64,
    /// The current log-likelihood ratio.
    pub llr: f64,
    /// Runs so far.
    pub runs: u64,
    /// Successes so far (of the original outcomes).
    pub successes: u64,
    /// p0 (the upper end of the indifference region, in the tested direction).
    pub p0: f64,
    /// p1 (the lower end).
    pub p1: f64,
}

impl Sprt {
    /// A test of `Pr relation theta` with indifference `delta` and errors `alpha`, `beta`.
    pub fn new(relation: Relation, theta: f64, delta: f64, alpha: f64, beta: f64) -> Sprt {
        let mirror = relation == Relation::AtMost;
        let theta = if mirror { 1.0 - theta } else { theta };
        let trivial = theta <= 0.0;
        let p0 = (theta + delta).min(1.0);
        let p1 = (theta - delta).max(0.0);
        let ln = |x: f64| if x <= 0.0 { f64::NEG_INFINITY } else { x.ln() };
        Sprt {
            mirror,
            trivial,
            on_success: ln(p1) - ln(p0),
            on_failure: ln(1.0 - p1) - ln(1.0 - p0),
            accept_at: (beta / (1.0 - alpha)).ln(),
            reject_at: ((1.0 - beta) / alpha).ln(),
            llr: 0.0,
            runs: 0,
            successes: 0,
            p0,
            p1,
        }
    }

    /// Adds one run's outcome (whether the path formula held).
    pub fn push(&mut self, success: bool) -> Decision {
        self.runs += 1;
        self.successes += u64::from(success);
        let s = success != self.mirror;
        let step = if s { self.on_success } else { self.on_failure };
        if !step.is_nan() {
            self.llr += step;
        }
        self.decision()
    }

    /// The current decision.
    pub fn decision(&self) -> Decision {
        if self.trivial && self.runs > 0 {
            return Decision::Accept;
        }
        if self.llr.is_nan() {
            return Decision::Undecided;
        }
        if self.llr <= self.accept_at {
            Decision::Accept
        } else if self.llr >= self.reject_at {
            Decision::Reject
        } else {
            Decision::Undecided
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(rel: Relation, theta: f64, outcome: impl Fn(u64) -> bool) -> (Decision, u64) {
        let mut t = Sprt::new(rel, theta, 0.01, 0.05, 0.05);
        for i in 0..1_000_000 {
            let d = t.push(outcome(i));
            if d != Decision::Undecided {
                return (d, i + 1);
            }
        }
        (Decision::Undecided, 1_000_000)
    }

    #[test]
    fn decides_both_ways() {
        // p = 0.7 deterministic pattern (7 of every 10).
        let p07 = |i: u64| i % 10 < 7;
        assert_eq!(run(Relation::AtLeast, 0.6, p07).0, Decision::Accept);
        assert_eq!(run(Relation::AtLeast, 0.8, p07).0, Decision::Reject);
        assert_eq!(run(Relation::AtMost, 0.8, p07).0, Decision::Accept);
        assert_eq!(run(Relation::AtMost, 0.6, p07).0, Decision::Reject);
    }

    #[test]
    fn extreme_thresholds_decide_at_once() {
        assert_eq!(run(Relation::AtLeast, 0.0, |_| true), (Decision::Accept, 1));
        assert_eq!(
            run(Relation::AtLeast, 1.0, |_| false),
            (Decision::Reject, 1)
        );
        assert_eq!(run(Relation::AtMost, 1.0, |_| true).0, Decision::Accept);
    }
}
