//! [`Analysis`]: a system translated for export and verification, with its
//! queries, and the one way to answer them ([`Analysis::check`]).
//!
//! An analysis owns the [`Translation`] (network, scales, name map), the
//! queries as the user wrote them and the same queries lowered over the
//! network's names. [`Analysis::check`] sends a query to the engine that
//! answers it — symbolic forms (`E<>`, `A[]`, `E[]`, `A<>`, `-->`) to the
//! zone-based checker, everything else to the statistical one — and returns
//! an [`Answer`] with a [`Verdict`](crate::Verdict), so callers never branch on the form.

use std::io;
use std::path::Path;

use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};
use plp_core::query::{Bound, Query, SymbolicQuery, parse_query};
use plp_core::translate::{Input, TranslateOptions, Translation, translate_with};
use plp_core::{expr, ir};

use crate::answer::{Answer, CheckOptions};
use crate::{Summary, uppaal, verify};

/// A system translated for export and verification, with its queries.
///
/// ```
/// use plp::{Analysis, CheckOptions, Verdict};
///
/// let system = plp::reference::door_crossing().unwrap();
/// let analysis = Analysis::new(
///     &system,
///     &["Pr[<=30](<> cross_door.done)", "E<> cross_door.done"],
/// )
/// .unwrap();
/// let options = CheckOptions::default();
/// let estimate = analysis.check(0, &options).unwrap();
/// assert_eq!(estimate.verdict(), Verdict::Estimated);
/// let reachable = analysis.check(1, &options).unwrap();
/// assert_eq!(reachable.verdict(), Verdict::Satisfied, "{reachable}");
/// ```
#[derive(Debug, Clone)]
pub struct Analysis {
    translation: Translation,
    queries: Vec<Query>,
    lowered: Vec<Query>,
    name: String,
}

impl Analysis {
    /// Translates a system with default options and lowers the queries.
    ///
    /// # Errors
    /// Diagnostics for queries that do not parse or name unknown things,
    /// and for anything translation cannot express.
    pub fn new<'a>(
        system: impl Into<Input<'a>>,
        queries: &[&str],
    ) -> Result<Analysis, Diagnostics> {
        Analysis::with_options(system, queries, TranslateOptions::default())
    }

    /// As [`Analysis::new`], with translation options. A system given by value
    /// is freed on the way (see [`Input`]): the analysis is the same, the peak
    /// memory lower for large systems.
    ///
    /// # Errors
    /// As [`Analysis::new`].
    ///
    /// ```
    /// let system = plp::reference::door_crossing().unwrap();
    /// let query = ["Pr[<=30](<> cross_door.done)"];
    /// let borrowed = plp::Analysis::new(&system, &query).unwrap();
    /// let given = plp::Analysis::with_options(system, &query, Default::default()).unwrap();
    /// assert_eq!(given.network(), borrowed.network());
    /// assert_eq!(given.query_texts(), borrowed.query_texts());
    /// ```
    pub fn with_options<'a>(
        system: impl Into<Input<'a>>,
        queries: &[&str],
        mut options: TranslateOptions,
    ) -> Result<Analysis, Diagnostics> {
        let system = system.into();
        let name = system.system().name.clone();
        let parsed = parse_all(queries)?;
        for q in &parsed {
            for b in q.bounds() {
                if let Bound::Time(t) = b.bound {
                    options.query_times.push(t);
                }
            }
        }
        let translation = translate_with(system, &options)?;
        let mut lowered = Vec::new();
        let mut errors = Diagnostics::new();
        for (i, q) in parsed.iter().enumerate() {
            match translation.lower_query(q) {
                Ok(l) => lowered.push(l),
                Err(ds) => errors.extend(ds.into_iter().map(|d| d.at(ModelPath::query(i)))),
            }
        }
        errors.into_result(Analysis {
            translation,
            queries: parsed,
            lowered,
            name,
        })
    }

    /// The network.
    pub fn network(&self) -> &ir::Network {
        &self.translation.network
    }

    /// The translation: network, scales, name map and its warnings.
    pub fn translation(&self) -> &Translation {
        &self.translation
    }

    /// The queries as the user wrote them (parsed).
    pub fn queries(&self) -> &[Query] {
        &self.queries
    }

    /// The same queries over the network's names, time bounds in ticks.
    pub fn lowered(&self) -> &[Query] {
        &self.lowered
    }

    /// The system's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The queries as UPPAAL formulas (one line each, decimal θ), with the
    /// user's text as comment.
    pub fn query_texts(&self) -> Vec<uppaal::QueryText> {
        self.lowered
            .iter()
            .zip(&self.queries)
            .map(|(l, q)| {
                uppaal::QueryText::new(l.lower_ranges().to_string()).with_comment(q.to_string())
            })
            .collect()
    }

    /// Writes the UPPAAL model with the queries.
    ///
    /// # Errors
    /// I/O errors, and a network the writer refuses.
    pub fn write_uppaal(
        &self,
        out: impl io::Write,
        options: &uppaal::WriteOptions,
    ) -> Result<(), uppaal::WriteError> {
        uppaal::write_network(self.network(), &self.query_texts(), options, out)
    }

    /// Writes the UPPAAL model to a file (atomically: a temporary file renamed).
    ///
    /// # Errors
    /// As [`Analysis::write_uppaal`].
    pub fn write_uppaal_file(
        &self,
        path: impl AsRef<Path>,
        options: &uppaal::WriteOptions,
    ) -> Result<(), uppaal::WriteError> {
        uppaal::write_file(path, self.network(), &self.query_texts(), options)
    }

    /// Answers query `index` with the engine for its form. The answer speaks
    /// of the query as the user wrote it; times stay in the model's units.
    ///
    /// A symbolic query (`E<>`, `A[]`, `E[]`, `A<>`, `-->`) is explored
    /// exhaustively with [`CheckOptions::symbolic`] (its time scale is the
    /// translation's); any other query is simulated with
    /// [`CheckOptions::statistical`], counting runs into
    /// [`CheckOptions::progress`] when set:
    ///
    /// ```
    /// use std::sync::{Arc, atomic::{AtomicU64, Ordering}};
    /// let system = plp::reference::door_crossing().unwrap();
    /// let analysis = plp::Analysis::new(&system, &["Pr[<=30; 200](<> cross_door.done)"]).unwrap();
    /// let runs_done = Arc::new(AtomicU64::new(0));
    /// let options = plp::CheckOptions { progress: Some(runs_done.clone()), ..Default::default() };
    /// let answer = analysis.check(0, &options).unwrap();
    /// let runs = answer.statistical().map(|r| r.runs);
    /// assert_eq!((runs, runs_done.load(Ordering::Relaxed)), (Some(200), 200));
    /// ```
    ///
    /// For a probability or hypothesis query, it also watches every PLP with
    /// preconditions: when some runs started it and every one of them ended
    /// with its last start failing its preconditions (`failed_precondition`:
    /// its status keeps the last outcome), the answer
    /// carries a [`Code::PreconditionsNeverHeld`] warning. The end
    /// predicates it adds for this are not reported in
    /// [`CheckResult::end_states`](verify::CheckResult::end_states), which
    /// lists only those of the options.
    ///
    /// # Errors
    /// An index out of range, invalid options, or a network outside the
    /// symbolic fragment for a symbolic query (exact sampling of runtimes:
    /// translate with [`RuntimeEncoding::Discretised`](plp_core::translate::RuntimeEncoding)).
    pub fn check(&self, index: usize, options: &CheckOptions) -> Result<Answer, Diagnostics> {
        let (lowered, user) = self.query(index)?;
        if lowered.is_symbolic() {
            let mut result = verify::symbolic::SymbolicChecker::with_options(
                self.network(),
                options.symbolic.clone(),
            )
            .time_scale(self.translation.scales.time)
            .check(lowered)?;
            result.query = user.to_string();
            return Ok(Answer::Symbolic(result));
        }
        self.check_statistical(lowered, user, options)
            .map(Answer::Statistical)
    }

    fn check_statistical(
        &self,
        lowered: &Query,
        user: &Query,
        options: &CheckOptions,
    ) -> Result<verify::CheckResult, Diagnostics> {
        let watched = match lowered {
            Query::Probability(_) | Query::Hypothesis(_) => self.precondition_watches(),
            _ => Vec::new(),
        };
        let mut statistical = options.statistical.clone();
        let own = statistical.end_predicates.len();
        for w in &watched {
            statistical.end_predicates.push(w.trapped.clone());
            statistical.end_predicates.push(w.started.clone());
        }
        let mut checker = verify::Checker::with_options(self.network(), statistical);
        if let Some(runs) = &options.progress {
            checker = checker.progress(runs.clone());
        }
        let mut result = checker.check(lowered)?;
        result.query = user.to_string();
        if result.end_states.len() == own + 2 * watched.len() {
            let ours = result.end_states.split_off(own);
            for (w, pair) in watched.iter().zip(ours.chunks_exact(2)) {
                let (trapped, started) = (pair[0].held_in_runs, pair[1].held_in_runs);
                if started > 0 && trapped == started {
                    result.warnings.push(w.never_held(started));
                }
            }
        }
        Ok(result)
    }

    /// Every PLP with a `trap_precondition` location, with the end
    /// predicates "its last start failed its preconditions" and "it has started",
    /// over the network's names.
    fn precondition_watches(&self) -> Vec<PreconditionWatch> {
        let lower = |e: expr::Expr| -> Option<String> {
            match self.translation.lower_query(&Query::possibly(e)).ok()? {
                Query::Symbolic(SymbolicQuery::Possibly(e)) => Some(e.to_string()),
                _ => None,
            }
        };
        let mut out = Vec::new();
        for a in self.network().automata() {
            let ir::Origin::Plp { name } = a.origin() else {
                continue;
            };
            if a.location_by_name("trap_precondition").is_none() {
                continue;
            }
            // The status keeps the last run's outcome, also when the PLP
            // recovers (its trap is then passed, not final).
            let trapped = lower(expr::Expr::var(format!("{name}.failed_precondition")));
            let started = lower(expr::Expr::var(format!("{name}.idle")).not());
            if let (Some(trapped), Some(started)) = (trapped, started) {
                out.push(PreconditionWatch {
                    plp: name.clone(),
                    trapped,
                    started,
                });
            }
        }
        out
    }

    /// Replays run `run` of statistical query `index` under `seed`: every
    /// transition, in order.
    ///
    /// # Errors
    /// An index out of range, or a query that is not simulated.
    pub fn replay(&self, index: usize, seed: u64, run: u64) -> Result<verify::Trace, Diagnostics> {
        let (lowered, _) = self.query(index)?;
        verify::replay(self.network(), lowered, seed, run)
    }

    fn query(&self, index: usize) -> Result<(&Query, &Query), Diagnostics> {
        match (self.lowered.get(index), self.queries.get(index)) {
            (Some(l), Some(q)) => Ok((l, q)),
            _ => Err(Diagnostics::from(Diagnostic::error(
                Code::InvalidQueryBound,
                format!(
                    "there is no query {} (the model has {})",
                    index + 1,
                    self.queries.len()
                ),
            ))),
        }
    }

    /// A summary for people: sizes and scales.
    pub fn summary(&self) -> Summary {
        Summary {
            name: self.name.clone(),
            stats: self.network().stats(),
            ticks: self.translation.scales.time,
            value_scale: self.translation.scales.value,
        }
    }
}

/// Parses every query; the errors of all of them, each at its query.
fn parse_all(queries: &[&str]) -> Result<Vec<Query>, Diagnostics> {
    let mut parsed = Vec::new();
    let mut errors = Diagnostics::new();
    for (i, q) in queries.iter().enumerate() {
        match parse_query(q) {
            Ok(q) => parsed.push(q),
            Err(d) => errors.push(d.at(ModelPath::query(i))),
        }
    }
    errors.into_result(parsed)
}

/// A PLP whose preconditions [`Analysis::check`] watches: end predicates over
/// the network's names.
struct PreconditionWatch {
    plp: String,
    trapped: String,
    started: String,
}

impl PreconditionWatch {
    /// The warning that its preconditions never held in the `started` runs
    /// that started it.
    fn never_held(&self, started: u64) -> Diagnostic {
        let runs = if started == 1 { "run" } else { "runs" };
        Diagnostic::warning(
            Code::PreconditionsNeverHeld,
            format!(
                "the preconditions of `{}` never held in the {started} {runs} that started it",
                self.plp
            ),
        )
        .at(ModelPath::plp(&self.plp).field("preconditions"))
        .with_help(format!(
            "check the state the script leaves before starting `{}`",
            self.plp
        ))
    }
}
