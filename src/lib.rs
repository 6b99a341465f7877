//! `plp`: Performance Level Profiles for robot software components.
//!
//! State what each component promises (a PLP: success and failure
//! probabilities, runtimes, preconditions, goals, side effects, concurrency
//! requirements) and how a script schedules the components (a control graph);
//! check the description, translate it into a network of probabilistic timed
//! automata, export it to UPPAAL and verify it.
//!
//! This facade re-exports the workspace crates; depend on it alone.
//!
//! ```
//! use plp::prelude::*;
//!
//! let system = System::builder("door")
//!     .bool_var("door_open", false)
//!     .plp(Plp::achieve("open_door")
//!         .precondition("!door_open")
//!         .goal("door_open = true")
//!         .success(0.9)
//!         .failure_mode("stuck", 0.1)
//!         .runtime(Distribution::uniform(2.0, 5.0)))
//!     .graph(ControlGraph::builder("script").launcher("open", |l| l.run("open_door")))
//!     .build()?;
//!
//! let model = plp::Model::new(&system, &["Pr[<=10](<> open_door.succeeded)"])?;
//! let mut xml = Vec::new();
//! model.write_uppaal(&mut xml, &plp::uppaal::WriteOptions::default())?;
//! assert!(String::from_utf8_lossy(&xml).contains("open_door"));
//! println!("{}", model.summary());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![forbid(unsafe_code)]

use std::fmt;
use std::io;
use std::path::Path;

pub use plp_core as core;
pub use plp_core::*;
pub use plp_uppaal as uppaal;
pub use plp_verify as verify;
pub use plp_xml as xml;

pub use plp_macros::{control_graph, plp, system, world};

#[doc(hidden)]
#[path = "private.rs"]
pub mod __private;
pub mod build;
mod cross_item;
pub mod pipeline;

use plp_core::translate::{Input, TranslateOptions, Translation, translate_with};

/// A system translated for export and verification, with its queries.
#[derive(Debug, Clone)]
pub struct Model {
    /// The translation (network, scales, name map).
    pub translation: Translation,
    /// The queries as the user wrote them.
    pub queries: Vec<Query>,
    /// The same queries over the network's names, time bounds in ticks.
    pub lowered: Vec<Query>,
    /// The system's name.
    pub name: String,
}

impl Model {
    /// Translates a system with default options and lowers the queries.
    ///
    /// # Errors
    /// Diagnostics for queries that do not parse or name unknown things,
    /// and for anything translation cannot express.
    pub fn new<'a>(system: impl Into<Input<'a>>, queries: &[&str]) -> Result<Model, Diagnostics> {
        Model::with_options(system, queries, TranslateOptions::default())
    }

    /// As [`Model::new`], with translation options. A system given by value
    /// is freed on the way (see [`Input`]): the model is the same, the peak
    /// memory lower for large systems.
    ///
    /// # Errors
    /// As [`Model::new`].
    ///
    /// ```
    /// let system = plp::reference::door_crossing().unwrap();
    /// let query = ["Pr[<=30](<> cross_door.done)"];
    /// let borrowed = plp::Model::new(&system, &query).unwrap();
    /// let given = plp::Model::with_options(system, &query, Default::default()).unwrap();
    /// assert_eq!(given.network(), borrowed.network());
    /// assert_eq!(given.query_texts(), borrowed.query_texts());
    /// ```
    pub fn with_options<'a>(
        system: impl Into<Input<'a>>,
        queries: &[&str],
        options: TranslateOptions,
    ) -> Result<Model, Diagnostics> {
        let system = system.into();
        let name = match &system {
            Input::Borrowed(s) => s.name.clone(),
            Input::Given(s) => s.name.clone(),
        };
        Model::translated(&name, queries, options, |o| translate_with(system, o))
    }

    /// Parses the queries, translates with `translate` (the queries' time
    /// bounds added to the options) and lowers the queries.
    fn translated(
        name: &str,
        queries: &[&str],
        mut options: TranslateOptions,
        translate: impl FnOnce(&TranslateOptions) -> Result<Translation, Diagnostics>,
    ) -> Result<Model, Diagnostics> {
        let mut parsed = Vec::new();
        let mut errors = Diagnostics::new();
        for (i, q) in queries.iter().enumerate() {
            match parse_query(q) {
                Ok(q) => parsed.push(q),
                Err(d) => errors.push(d.at(ModelPath::query(i))),
            }
        }
        if errors.has_errors() {
            return Err(errors);
        }
        for q in &parsed {
            for b in q.bounds() {
                if let plp_core::query::Bound::Time(t) = b.bound {
                    options.query_times.push(t);
                }
            }
        }
        let translation = translate(&options)?;
        let mut lowered = Vec::new();
        for (i, q) in parsed.iter().enumerate() {
            match translation.lower_query(q) {
                Ok(l) => lowered.push(l),
                Err(ds) => errors.extend(ds.into_iter().map(|d| d.at(ModelPath::query(i)))),
            }
        }
        errors.into_result(Model {
            translation,
            queries: parsed,
            lowered,
            name: name.to_string(),
        })
    }

    /// The network.
    pub fn network(&self) -> &ir::Network {
        &self.translation.network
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
    /// As [`Model::write_uppaal`].
    pub fn write_uppaal_file(
        &self,
        path: impl AsRef<Path>,
        options: &uppaal::WriteOptions,
    ) -> Result<(), uppaal::WriteError> {
        uppaal::write_file(path, self.network(), &self.query_texts(), options)
    }

    /// Answers query `index` with the statistical engine. The result speaks
    /// of the query as the user wrote it; times stay in the model's units.
    ///
    /// For a probability or hypothesis query, it also watches every PLP with
    /// preconditions: when some runs started it and every one of them ended
    /// with its last start failing its preconditions (`failed_precondition`:
    /// its status keeps the last outcome), the result
    /// carries a [`Code::PreconditionsNeverHeld`] warning. The end
    /// predicates it adds for this are not reported in
    /// [`CheckResult::end_states`](verify::CheckResult::end_states), which
    /// lists only those of `options`.
    ///
    /// # Errors
    /// An index out of range, invalid options, or a query the statistical
    /// engine does not answer (symbolic queries go to the symbolic engine).
    pub fn check(
        &self,
        index: usize,
        options: &verify::Options,
    ) -> Result<verify::CheckResult, Diagnostics> {
        self.check_with(index, options, |c| c)
    }

    /// As [`Model::check`], with the checker adjusted by `configure` first,
    /// e.g. to count runs for a progress display:
    ///
    /// ```
    /// use std::sync::{Arc, atomic::{AtomicU64, Ordering}};
    /// let system = plp::reference::door_crossing().unwrap();
    /// let model = plp::Model::new(&system, &["Pr[<=30; 200](<> cross_door.done)"]).unwrap();
    /// let runs_done = Arc::new(AtomicU64::new(0));
    /// let r = model
    ///     .check_with(0, &Default::default(), |c| c.progress(runs_done.clone()))
    ///     .unwrap();
    /// assert_eq!((r.runs, runs_done.load(Ordering::Relaxed)), (200, 200));
    /// ```
    ///
    /// # Errors
    /// As [`Model::check`].
    pub fn check_with<'m>(
        &'m self,
        index: usize,
        options: &verify::Options,
        configure: impl FnOnce(verify::Checker<'m>) -> verify::Checker<'m>,
    ) -> Result<verify::CheckResult, Diagnostics> {
        let (lowered, user) = self.query(index)?;
        let watched = match lowered {
            Query::Probability(_) | Query::Hypothesis(_) => self.precondition_watches(),
            _ => Vec::new(),
        };
        let mut options = options.clone();
        let own = options.end_predicates.len();
        for w in &watched {
            options.end_predicates.push(w.trapped.clone());
            options.end_predicates.push(w.started.clone());
        }
        let mut result =
            configure(verify::Checker::with_options(self.network(), options)).check(lowered)?;
        result.query = user.to_string();
        if result.end_states.len() == own + 2 * watched.len() {
            let ours = result.end_states.split_off(own);
            for (w, pair) in watched.iter().zip(ours.chunks_exact(2)) {
                let (trapped, started) = (pair[0].held_in_runs, pair[1].held_in_runs);
                if started > 0 && trapped == started {
                    let runs = if started == 1 { "run" } else { "runs" };
                    result.warnings.push(
                        Diagnostic::warning(
                            Code::PreconditionsNeverHeld,
                            format!(
                                "the preconditions of `{}` never held in the {started} {runs} that started it",
                                w.plp
                            ),
                        )
                        .at(ModelPath::plp(&w.plp).field("preconditions"))
                        .with_help(format!(
                            "check the state the script leaves before starting `{}`",
                            w.plp
                        )),
                    );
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
                Query::Symbolic(plp_core::query::SymbolicQuery::Possibly(e)) => Some(e.to_string()),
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

    /// Answers symbolic query `index` (`E<>`, `A[]`, `E[]`, `A<>`, `-->`)
    /// exhaustively with the zone-based checker, configured by `checker`
    /// (order, limits); the result speaks of the query as the user wrote it.
    ///
    /// ```
    /// let system = plp::reference::benchmarks::sequence(5).unwrap();
    /// let model = plp::Model::new(&system, &["E<> node_sequential_00001.done"]).unwrap();
    /// let r = model.check_symbolic(0, |c| c).unwrap();
    /// assert_eq!(r.satisfied, Some(true), "{r}");
    /// ```
    ///
    /// # Errors
    /// An index out of range, a statistical query, or a network outside the
    /// symbolic fragment (exact sampling of runtimes: translate with
    /// [`RuntimeEncoding::Discretised`](translate::RuntimeEncoding)).
    pub fn check_symbolic(
        &self,
        index: usize,
        checker: impl FnOnce(
            verify::symbolic::SymbolicChecker<'_>,
        ) -> verify::symbolic::SymbolicChecker<'_>,
    ) -> Result<verify::symbolic::SymbolicResult, Diagnostics> {
        let (lowered, user) = self.query(index)?;
        let c = verify::symbolic::SymbolicChecker::new(self.network())
            .time_scale(self.translation.scales.time);
        let mut result = checker(c).check(lowered)?;
        result.query = user.to_string();
        Ok(result)
    }

    /// Replays run `run` of query `index` under `seed`: every transition, in order.
    ///
    /// # Errors
    /// As [`Model::check`].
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

/// A PLP whose preconditions [`Model::check`] watches: end predicates over
/// the network's names.
struct PreconditionWatch {
    plp: String,
    trapped: String,
    started: String,
}

/// Checks one query on a system with the statistical engine.
///
/// ```
/// let system = plp::reference::benchmarks::sequence(10).unwrap();
/// let r = plp::check(&system, "Pr[<=30](<> node_sequential_00001.done)", &Default::default()).unwrap();
/// let (lo, hi) = r.interval;
/// assert!(lo <= 0.999f64.powi(10) && 0.999f64.powi(10) <= hi, "{r}");
/// ```
///
/// # Errors
/// As [`Model::new`] and [`Model::check`].
pub fn check(
    system: &model::System,
    query: &str,
    options: &verify::Options,
) -> Result<verify::CheckResult, Diagnostics> {
    Model::new(system, &[query])?.check(0, options)
}

/// Asserts in a test that a probability lies above (`>=`) or below (`<=`) a
/// threshold, decided by Wald's sequential test with the default (or the
/// given) statistical options and a fixed seed. On failure it panics with the
/// estimate, the interval, the runs, the seed, and how to replay a failing run.
///
/// ```
/// let system = plp::reference::benchmarks::sequence(10).unwrap();
/// plp::assert_probability!(system, "Pr[<=30](<> node_sequential_00001.done)" >= 0.95);
/// plp::assert_probability!(system, "Pr[<=30](<> move_forward_00003.failed)" <= 0.05);
/// ```
#[macro_export]
macro_rules! assert_probability {
    ($system:expr, $q:literal >= $theta:expr) => {
        $crate::assert_probability!($system, $q >= $theta, $crate::verify::Options::default())
    };
    ($system:expr, $q:literal <= $theta:expr) => {
        $crate::assert_probability!($system, $q <= $theta, $crate::verify::Options::default())
    };
    ($system:expr, $q:literal >= $theta:expr, $opts:expr) => {
        $crate::__private::assert_probability(&$system, $q, ">=", $theta, &$opts)
    };
    ($system:expr, $q:literal <= $theta:expr, $opts:expr) => {
        $crate::__private::assert_probability(&$system, $q, "<=", $theta, &$opts)
    };
}

/// Sizes of a translated system.
#[derive(Debug, Clone)]
pub struct Summary {
    /// The system's name.
    pub name: String,
    /// Counts of the network.
    pub stats: ir::Stats,
    /// Clock ticks per time unit.
    pub ticks: u64,
    /// Units per real value.
    pub value_scale: u64,
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "system `{}`", self.name)?;
        writeln!(f, "  {}", self.stats)?;
        write!(
            f,
            "  time scale: {} tick(s) per time unit; reals in units of 1/{}",
            self.ticks, self.value_scale
        )
    }
}

/// The README's examples, compiled and run as doc tests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

/// Everything a user of the builder needs, plus [`Model`].
pub mod prelude {
    pub use crate::Model;
    pub use plp_core::prelude::*;
}
