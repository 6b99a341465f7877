//! What [`Analysis::check`](crate::Analysis::check) takes and gives: the
//! options of both engines ([`CheckOptions`]) and one answer type
//! ([`Answer`]) with a [`Verdict`], whichever engine answered.

use std::fmt;
use std::sync::Arc;
use std::sync::atomic::AtomicU64;

use plp_core::diagnostic::Diagnostic;

use crate::verify;
use crate::verify::symbolic::{SymbolicOptions, SymbolicResult};

/// Options of [`Analysis::check`](crate::Analysis::check): each engine's own,
/// and an optional run counter.
///
/// ```
/// let options = plp::CheckOptions {
///     statistical: plp::verify::Options { seed: 7, ..Default::default() },
///     ..Default::default()
/// };
/// assert_eq!(options.statistical.seed, 7);
/// assert!(options.symbolic.reduction);
/// ```
#[derive(Debug, Clone, Default)]
pub struct CheckOptions {
    /// The statistical engine's options (seed, ε, α, runs, threads, …),
    /// used for every query that is not symbolic.
    pub statistical: verify::Options,
    /// The symbolic engine's options (order, limits, reduction, traces),
    /// used for `E<>`, `A[]`, `E[]`, `A<>` and `-->`. Its `time_scale` is
    /// set from the translation.
    pub symbolic: SymbolicOptions,
    /// Counts the statistical runs as they finish, e.g. for a progress
    /// display (the symbolic engine does not count).
    pub progress: Option<Arc<AtomicU64>>,
}

impl From<verify::Options> for CheckOptions {
    fn from(statistical: verify::Options) -> CheckOptions {
        CheckOptions {
            statistical,
            ..CheckOptions::default()
        }
    }
}

impl From<SymbolicOptions> for CheckOptions {
    fn from(symbolic: SymbolicOptions) -> CheckOptions {
        CheckOptions {
            symbolic,
            ..CheckOptions::default()
        }
    }
}

/// What an answer says about its query.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Verdict {
    /// The property holds: a symbolic query proved, a hypothesis or
    /// comparison accepted.
    Satisfied,
    /// The property does not hold: a symbolic query refuted, a hypothesis
    /// or comparison rejected.
    Violated,
    /// A verdict was asked for and not reached: the symbolic search hit a
    /// limit, or the sequential test hit its run limit.
    Undecided,
    /// The query asks for a number, not a verdict (`Pr[…](…)`,
    /// `E[…](max: …)`, `simulate`): the answer is an estimate.
    Estimated,
}

impl Verdict {
    /// Whether this verdict should fail a check run (`Violated` or
    /// `Undecided`): what `plp verify`'s exit status reports.
    ///
    /// ```
    /// use plp::Verdict;
    /// assert!(Verdict::Violated.fails() && Verdict::Undecided.fails());
    /// assert!(!Verdict::Satisfied.fails() && !Verdict::Estimated.fails());
    /// ```
    pub fn fails(self) -> bool {
        matches!(self, Verdict::Violated | Verdict::Undecided)
    }

    /// Whether the property holds, when the verdict says: `Some(true)` for
    /// `Satisfied`, `Some(false)` for `Violated`, `None` otherwise.
    ///
    /// ```
    /// use plp::Verdict;
    /// assert_eq!(Verdict::Violated.holds(), Some(false));
    /// assert_eq!(Verdict::Estimated.holds(), None);
    /// ```
    pub fn holds(self) -> Option<bool> {
        match self {
            Verdict::Satisfied => Some(true),
            Verdict::Violated => Some(false),
            Verdict::Undecided | Verdict::Estimated => None,
        }
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Verdict::Satisfied => "satisfied",
            Verdict::Violated => "violated",
            Verdict::Undecided => "undecided",
            Verdict::Estimated => "estimated",
        })
    }
}

/// The answer to one query, from the engine that answered it. It prints as
/// that engine's report.
#[derive(Debug, Clone)]
pub enum Answer {
    /// From the statistical engine.
    Statistical(verify::CheckResult),
    /// From the symbolic (zone-based) engine.
    Symbolic(SymbolicResult),
}

impl Answer {
    /// The query as the user wrote it (printed).
    pub fn query(&self) -> &str {
        match self {
            Answer::Statistical(r) => &r.query,
            Answer::Symbolic(r) => &r.query,
        }
    }

    /// The query's kind as the engine names it (`probability`,
    /// `hypothesis`, …, `E<>`, `A[]`, …).
    pub fn kind(&self) -> &str {
        match self {
            Answer::Statistical(r) => &r.kind,
            Answer::Symbolic(r) => &r.kind,
        }
    }

    /// What the answer says about the query.
    pub fn verdict(&self) -> Verdict {
        // Symbolic queries and hypothesis tests ask for a verdict; the
        // other statistical forms ask for a number.
        let asks_verdict = match self {
            Answer::Statistical(r) => matches!(
                r.details,
                verify::Details::Hypothesis { .. } | verify::Details::Comparison { .. }
            ),
            Answer::Symbolic(_) => true,
        };
        let satisfied = match self {
            Answer::Statistical(r) => r.satisfied,
            Answer::Symbolic(r) => r.satisfied,
        };
        match (satisfied, asks_verdict) {
            (Some(true), _) => Verdict::Satisfied,
            (Some(false), _) => Verdict::Violated,
            (None, true) => Verdict::Undecided,
            (None, false) => Verdict::Estimated,
        }
    }

    /// The warnings that came with the answer (time-locks, Zeno runs,
    /// vacuity, run limits; the symbolic engine reports its limits in the
    /// result instead).
    pub fn warnings(&self) -> &[Diagnostic] {
        match self {
            Answer::Statistical(r) => &r.warnings,
            Answer::Symbolic(_) => &[],
        }
    }

    /// The statistical engine's result, when it answered.
    pub fn statistical(&self) -> Option<&verify::CheckResult> {
        match self {
            Answer::Statistical(r) => Some(r),
            Answer::Symbolic(_) => None,
        }
    }

    /// The symbolic engine's result, when it answered.
    pub fn symbolic(&self) -> Option<&SymbolicResult> {
        match self {
            Answer::Symbolic(r) => Some(r),
            Answer::Statistical(_) => None,
        }
    }

    /// The statistical engine's result, when it answered (else the answer
    /// back).
    ///
    /// # Errors
    /// The answer itself when the symbolic engine gave it.
    pub fn into_statistical(self) -> Result<verify::CheckResult, Answer> {
        match self {
            Answer::Statistical(r) => Ok(r),
            other => Err(other),
        }
    }

    /// The symbolic engine's result, when it answered (else the answer back).
    ///
    /// # Errors
    /// The answer itself when the statistical engine gave it.
    pub fn into_symbolic(self) -> Result<SymbolicResult, Answer> {
        match self {
            Answer::Symbolic(r) => Ok(r),
            other => Err(other),
        }
    }
}

impl fmt::Display for Answer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Answer::Statistical(r) => r.fmt(f),
            Answer::Symbolic(r) => r.fmt(f),
        }
    }
}
