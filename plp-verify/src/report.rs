//! The result of a statistical check: serialisable (the CLI prints it as
//! JSON) and printable for people.
//!
//! Every result states the query, its kind, the runs and successes, the
//! estimate with its interval and confidence, the verdict of hypothesis
//! tests, the master seed, the wall time, vacuity information and warnings
//! (time-locks, Zeno runs, … counted over the runs).

use std::fmt;

use plp_core::diagnostic::Diagnostic;
use plp_core::query::{Aggregate, Relation};
use serde::{Deserialize, Serialize};

use crate::sim::RunEnd;
use crate::sprt::Decision;

/// How often a predicate held and changed over the runs.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Vacuity {
    /// Runs in which the predicate held at some observed point.
    pub held_in_runs: u64,
    /// Runs in which the predicate took both values.
    pub changed_in_runs: u64,
    /// Runs in which it held in the initial state.
    pub held_initially_in_runs: u64,
}

impl Vacuity {
    /// The predicate never held in any run.
    pub fn never_held(&self) -> bool {
        self.held_in_runs == 0
    }
    /// The predicate never changed its value in any run.
    pub fn never_changed(&self) -> bool {
        self.changed_in_runs == 0
    }
}

/// How many runs ended in a state satisfying an end predicate
/// ([`Options::end_predicates`](crate::Options::end_predicates)).
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct EndState {
    /// The predicate, as given.
    pub predicate: String,
    /// Counted runs whose final state satisfied it.
    pub held_in_runs: u64,
}

/// Runs that ended abnormally.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Abnormal {
    /// Runs that reached a time-lock.
    pub time_locks: u64,
    /// Zeno runs (too many transitions without time passing).
    pub zeno: u64,
    /// Runs that ended in a deadlock in time before their bound (not an error).
    pub deadlocks: u64,
    /// Runs that hit the step limit.
    pub step_limits: u64,
    /// The first abnormal run: its index and how it ended.
    pub first: Option<(u64, RunEnd)>,
}

impl Abnormal {
    /// Counts one run's end.
    pub(crate) fn count(&mut self, run: u64, end: &RunEnd) {
        let bad = match end {
            RunEnd::TimeLock { .. } => {
                self.time_locks += 1;
                true
            }
            RunEnd::Zeno { .. } => {
                self.zeno += 1;
                true
            }
            RunEnd::StepLimit { .. } => {
                self.step_limits += 1;
                true
            }
            RunEnd::Deadlock { .. } => {
                self.deadlocks += 1;
                false
            }
            _ => false,
        };
        if bad && self.first.is_none() {
            self.first = Some((run, end.clone()));
        }
    }
}

/// One recorded run of `simulate`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// The run index (replayable with the result's seed).
    pub run: u64,
    /// One series per expression, in query order: `(time, value)` at the
    /// start, at every change and at the end.
    pub series: Vec<Vec<(f64, f64)>>,
    /// Whether the filter predicate held (always true without a filter).
    pub satisfied: bool,
}

/// What is particular to each query kind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "form")]
pub enum Details {
    /// `Pr[…](<> p)` / `([] p)`.
    Probability {
        /// Whether the run count was chosen by the sequential stopping rule.
        sequential: bool,
        /// ε, the requested half-width.
        epsilon: f64,
    },
    /// `Pr[…](…) >= θ` / `<= θ`.
    Hypothesis {
        /// `>=` or `<=`.
        relation: Relation,
        /// θ.
        threshold: f64,
        /// Indifference half-width δ.
        delta: f64,
        /// The decision.
        decision: Decision,
        /// The final log-likelihood ratio.
        llr: f64,
        /// Whether a fixed run count (`; N`) limited the test.
        fixed_runs: bool,
    },
    /// `Pr[…](a) >= Pr[…](b)`.
    Comparison {
        /// `>=` or `<=`.
        relation: Relation,
        /// Estimate of the left probability.
        left: f64,
        /// Estimate of the right probability.
        right: f64,
        /// Runs of each side.
        pairs: u64,
        /// Pairs where only the left side held.
        left_only: u64,
        /// Pairs where only the right side held.
        right_only: u64,
        /// The decision.
        decision: Decision,
    },
    /// `E[…](max: e)` / `(min: e)`.
    Expectation {
        /// `max` or `min`.
        aggregate: Aggregate,
        /// The sample standard deviation of the per-run values.
        std_dev: f64,
    },
    /// `simulate […] {…}`.
    Simulate {
        /// The expressions, as written.
        exprs: Vec<String>,
        /// The kept runs.
        trajectories: Vec<Trajectory>,
    },
}

/// The answer to a statistical query.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckResult {
    /// The query, as printed.
    pub query: String,
    /// Its kind (`probability`, `hypothesis`, `comparison`, `expectation`, `simulate`).
    pub kind: String,
    /// Runs used.
    pub runs: u64,
    /// Runs that satisfied the path formula (or the simulate filter).
    pub successes: u64,
    /// The estimated probability, or the estimated mean for expectations.
    pub estimate: f64,
    /// The interval `[lower, upper]` at `confidence` (Clopper–Pearson for
    /// probabilities, Student-t for means).
    pub interval: (f64, f64),
    /// The interval's confidence, `1 − α`.
    pub confidence: f64,
    /// The verdict of hypothesis tests and comparisons (`None`: no verdict,
    /// including undecided tests).
    pub satisfied: Option<bool>,
    /// The master seed.
    pub seed: u64,
    /// Wall-clock time in seconds.
    pub wall_time_s: f64,
    /// Discrete transitions simulated over the counted runs.
    pub transitions: u64,
    /// How often the predicate held and changed (path formulas only).
    pub vacuity: Option<Vacuity>,
    /// Per end predicate ([`Options::end_predicates`](crate::Options::end_predicates)),
    /// in how many counted runs it held in the final state (probability and
    /// hypothesis queries; empty otherwise).
    #[serde(default)]
    pub end_states: Vec<EndState>,
    /// Runs that ended abnormally.
    pub abnormal: Abnormal,
    /// A run that violated the property (for replay), if any.
    pub failing_run: Option<u64>,
    /// Form-specific facts.
    pub details: Details,
    /// Warnings (time-locks, Zeno runs, vacuity, run limits).
    pub warnings: Vec<Diagnostic>,
}

impl fmt::Display for CheckResult {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}", self.query)?;
        let (lo, hi) = self.interval;
        let conf = self.confidence * 100.0;
        match &self.details {
            Details::Expectation { aggregate, std_dev } => {
                writeln!(
                    f,
                    "  mean of the per-run {} = {:.6} ∈ [{lo:.6}, {hi:.6}] ({conf:.4}% CI), sd {std_dev:.6}, {} runs",
                    aggregate.keyword(),
                    self.estimate,
                    self.runs
                )?;
            }
            Details::Comparison {
                left,
                right,
                pairs,
                left_only,
                right_only,
                decision,
                ..
            } => {
                writeln!(
                    f,
                    "  {}: left ≈ {left:.4}, right ≈ {right:.4} from {pairs} pairs of runs ({left_only} left-only, {right_only} right-only wins)",
                    verdict(self.satisfied, *decision)
                )?;
            }
            Details::Simulate {
                exprs,
                trajectories,
            } => {
                writeln!(
                    f,
                    "  {} runs, {} kept; expressions: {}",
                    self.runs,
                    trajectories.len(),
                    exprs.join(", ")
                )?;
            }
            Details::Hypothesis {
                relation,
                threshold,
                decision,
                ..
            } => {
                writeln!(
                    f,
                    "  {} (Pr {} {threshold}): {} of {} runs, p̂ = {:.6} ∈ [{lo:.6}, {hi:.6}] ({conf:.4}% CI)",
                    verdict(self.satisfied, *decision),
                    relation.symbol(),
                    self.successes,
                    self.runs,
                    self.estimate
                )?;
            }
            Details::Probability { .. } => {
                writeln!(
                    f,
                    "  Pr ∈ [{lo:.6}, {hi:.6}] ({conf:.4}% CI), p̂ = {:.6}: {} of {} runs",
                    self.estimate, self.successes, self.runs
                )?;
            }
        }
        write!(
            f,
            "  seed {}, {} transitions, {:.3} s",
            self.seed, self.transitions, self.wall_time_s
        )?;
        for w in &self.warnings {
            write!(f, "\n  warning[{}]: {}", w.code, w.message)?;
        }
        Ok(())
    }
}

fn verdict(satisfied: Option<bool>, d: Decision) -> &'static str {
    match (satisfied, d) {
        (Some(true), _) => "satisfied",
        (Some(false), _) => "not satisfied",
        (None, _) => "undecided",
    }
}
