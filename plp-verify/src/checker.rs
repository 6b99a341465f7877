//! The statistical model checker: a builder over a network that answers
//! statistical queries by simulating runs.
//!
//! ```
//! use plp_core::ir::*;
//! use plp_verify::Checker;
//!
//! // A coin: from `toss`, a branchpoint goes to `heads` (weight 3) or `tails` (1).
//! let mut net = Network::new();
//! let t = net.add_clock("t");
//! let p = net.add_automaton("Coin", Origin::Other(String::new()));
//! net.set_clock_owner(t, p);
//! let a = net.automaton_mut(p).unwrap();
//! let toss = a.add_location(Location::normal("toss").with_invariant(Expr::clock(t).le(Expr::int(1))));
//! let heads = a.add_location(Location::normal("heads"));
//! let tails = a.add_location(Location::normal("tails"));
//! let bp = a.add_branchpoint(Branchpoint::new());
//! a.set_initial(toss);
//! a.add_edge(Edge::new(toss, bp));
//! a.add_edge(Edge::new(bp, heads).with_weight(3));
//! a.add_edge(Edge::new(bp, tails).with_weight(1));
//!
//! let r = Checker::new(&net).seed(11).check_str("Pr[<=2](<> Coin.heads)").unwrap();
//! assert!(r.interval.0 <= 0.75 && 0.75 <= r.interval.1);
//! let h = Checker::new(&net).seed(7).check_str("Pr[<=2](<> Coin.heads) >= 0.6").unwrap();
//! assert_eq!(h.satisfied, Some(true));
//! ```
//!
//! # Reproducibility
//!
//! Run `i` draws from a stream seeded by `(seed, i)` only. Runs are executed
//! in parallel in batches and their results combined **in run-index order**,
//! so sequential procedures stop at the same run and report the same numbers
//! whatever the thread count. [`replay`] re-runs one run and returns its
//! trace.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, OnceLock};
use std::time::Instant;

use plp_core::Decimal;
use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, TextSpan};
use plp_core::expr::{Expr as MExpr, parse_expr};
use plp_core::ir::Network;
use plp_core::ir::eval::EvalError;
use plp_core::query::{
    Aggregate, Bound, ComparisonQuery, ExpectationQuery, HypothesisQuery, PathFormula,
    ProbabilityQuery, Query, Relation, SimulateQuery,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::estimate::{Estimator, clopper_pearson};
use crate::observe::{ExtremeObs, Nothing, PathObs, TraceStep, Tracing, TrajObs, Watched};
use crate::predicate::{Predicate, compile_expr, compile_predicate};
use crate::report::{Abnormal, CheckResult, Details, EndState, Trajectory, Vacuity};
use crate::sim::{Horizon, Limits, Observer, RunEnd, Sim};
use crate::sim_network::{SimNetwork, require_valid};
use crate::special::t_quantile;
use crate::sprt::{Decision, Sprt};
use plp_core::suggest::closest;

/// The default master seed.
pub const DEFAULT_SEED: u64 = 1;
/// Runs of an expectation query without `; N` and without [`Options::runs`].
pub const DEFAULT_EXPECTATION_RUNS: u64 = 100;

/// Statistical parameters and limits (UPPAAL's defaults, see `uppaal-format.md` §6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Options {
    /// The master seed.
    pub seed: u64,
    /// ε: half-width of estimation intervals.
    pub epsilon: f64,
    /// α: 1 − confidence; Type-I error of tests.
    pub alpha: f64,
    /// β: Type-II error of tests.
    pub beta: f64,
    /// δ: half-width of the indifference region of tests.
    pub delta: f64,
    /// A fixed run count for queries without `; N` (`None`: sequential, or
    /// the form's default).
    pub runs: Option<u64>,
    /// Worker threads (`None`: rayon's global pool).
    pub threads: Option<usize>,
    /// Transitions without time advancing before a run is called Zeno.
    pub zeno_limit: u64,
    /// Transitions per run before it is stopped.
    pub max_steps: u64,
    /// Runs a sequential procedure may use before giving up.
    pub max_runs: u64,
    /// Predicates over the network's names (the texts of query predicates,
    /// e.g. `P.trap || n > 2`) evaluated on the final state of every counted
    /// run of probability and hypothesis queries; how many runs ended with
    /// each one true is in [`CheckResult::end_states`], in this order. A
    /// run's final state is where it stopped: at its bound, or earlier when
    /// its path formula was decided (`<> p` once `p` holds). Other query
    /// forms ignore them.
    #[serde(default)]
    pub end_predicates: Vec<String>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            seed: DEFAULT_SEED,
            epsilon: 0.05,
            alpha: 0.05,
            beta: 0.05,
            delta: 0.01,
            runs: None,
            threads: None,
            zeno_limit: 100_000,
            max_steps: 1_000_000_000,
            max_runs: 10_000_000,
            end_predicates: Vec::new(),
        }
    }
}

impl Options {
    pub(crate) fn check(&self) -> Result<(), Diagnostics> {
        let mut out = Diagnostics::new();
        let unit = |name: &str, v: f64, out: &mut Diagnostics| {
            if !(v > 0.0 && v < 1.0) {
                out.push(
                    Diagnostic::error(
                        Code::InvalidOption,
                        format!("{name} = {v} is not in (0, 1)"),
                    )
                    .with_help(format!("UPPAAL's default {name} is 0.05 (δ: 0.01)")),
                );
            }
        };
        unit("epsilon", self.epsilon, &mut out);
        unit("alpha", self.alpha, &mut out);
        unit("beta", self.beta, &mut out);
        unit("delta", self.delta, &mut out);
        if self.runs == Some(0) {
            out.push(Diagnostic::error(
                Code::InvalidOption,
                "runs = 0: at least one run is needed",
            ));
        }
        if self.threads == Some(0) {
            out.push(Diagnostic::error(
                Code::InvalidOption,
                "threads = 0: at least one thread is needed",
            ));
        }
        if self.max_runs == 0 || self.zeno_limit == 0 || self.max_steps == 0 {
            out.push(Diagnostic::error(
                Code::InvalidOption,
                "max_runs, zeno_limit and max_steps must be positive",
            ));
        }
        out.into_result(())
    }

    pub(crate) fn limits(&self) -> Limits {
        Limits {
            zeno: self.zeno_limit,
            max_steps: self.max_steps,
        }
    }
}

/// A replayed run: every transition with its time, automaton, locations,
/// synchronisation and updates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    /// The query the run was made for.
    pub query: String,
    /// The master seed.
    pub seed: u64,
    /// The run index.
    pub run: u64,
    /// The transitions, in order (a broadcast gives one step per automaton moved).
    pub steps: Vec<TraceStep>,
    /// How the run ended.
    pub end: RunEnd,
    /// Whether the run satisfied the query's path formula (`None` for other forms).
    pub satisfied: Option<bool>,
}

impl std::fmt::Display for Trace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "run {} of seed {} for {}",
            self.run, self.seed, self.query
        )?;
        for s in &self.steps {
            writeln!(f, "  {s}")?;
        }
        write!(f, "  end: {}", self.end)?;
        if let Some(s) = self.satisfied {
            write!(
                f,
                " — the path formula {}",
                if s { "held" } else { "did not hold" }
            )?;
        }
        Ok(())
    }
}

/// A path formula resolved against the network.
struct PathPlan {
    horizon: Horizon,
    pred: Predicate,
    always: bool,
}

/// The outcome of one path run.
struct PathRec {
    success: bool,
    initial: bool,
    ever_true: bool,
    changed: bool,
    end: RunEnd,
    steps: u64,
    /// Per end predicate, whether it held in the final state (empty without
    /// end predicates: no allocation).
    end_held: Vec<bool>,
}

/// Forwards to another observer and, when the run ends, evaluates the end
/// predicates on the final state.
struct AtEnd<'o, 'p, O> {
    inner: &'o mut O,
    preds: &'p [Predicate],
    held: Vec<bool>,
}

impl<O: Observer> Observer for AtEnd<'_, '_, O> {
    #[inline]
    fn start(&mut self, s: &Sim<'_>) -> Result<bool, EvalError> {
        self.inner.start(s)
    }
    #[inline]
    fn before_delay(&mut self, s: &Sim<'_>, t: f64) -> Result<bool, EvalError> {
        self.inner.before_delay(s, t)
    }
    #[inline]
    fn after_step(&mut self, s: &Sim<'_>) -> Result<bool, EvalError> {
        self.inner.after_step(s)
    }
    fn end(&mut self, s: &Sim<'_>, t: f64, end: &RunEnd) {
        self.inner.end(s, t, end);
        if !matches!(end, RunEnd::Error { .. }) {
            let v = s.at(t);
            // An end predicate that cannot be evaluated counts as false.
            self.held = self
                .preds
                .iter()
                .map(|p| p.holds(&v).unwrap_or(false))
                .collect();
        }
    }
}

/// The statistical model checker over one network.
///
/// Builder methods set [`Options`]; [`Checker::check`] answers a query.
pub struct Checker<'n> {
    net: &'n Network,
    opts: Options,
    model: OnceLock<Result<SimNetwork, Diagnostics>>,
    runs_done: Option<Arc<AtomicU64>>,
}

impl<'n> Checker<'n> {
    /// A checker with UPPAAL's default parameters.
    pub fn new(net: &'n Network) -> Checker<'n> {
        Checker::with_options(net, Options::default())
    }

    /// A checker with the given options.
    pub fn with_options(net: &'n Network, opts: Options) -> Checker<'n> {
        Checker {
            net,
            opts,
            model: OnceLock::new(),
            runs_done: None,
        }
    }

    /// The options in force.
    pub fn options(&self) -> &Options {
        &self.opts
    }

    /// The network.
    pub(crate) fn net(&self) -> &'n Network {
        self.net
    }

    /// Counts every simulated run into `runs_done`, so that another thread
    /// can show progress (the `plp` command's status line does). Runs are
    /// simulated in parallel batches, so the count can pass the result's
    /// `runs`: the last batch's runs after the stopping rule's are simulated
    /// and not counted in the estimate.
    ///
    /// ```
    /// use std::sync::{Arc, atomic::{AtomicU64, Ordering}};
    /// use plp_verify::{Checker, fixtures};
    /// let net = fixtures::chain(5, 9, 1);
    /// let runs_done = Arc::new(AtomicU64::new(0));
    /// let r = Checker::new(&net)
    ///     .progress(runs_done.clone())
    ///     .check_str(&fixtures::chain_query(5))
    ///     .unwrap();
    /// assert!(runs_done.load(Ordering::Relaxed) >= r.runs);
    /// ```
    pub fn progress(mut self, runs_done: Arc<AtomicU64>) -> Self {
        self.runs_done = Some(runs_done);
        self
    }

    /// Sets the master seed.
    pub fn seed(mut self, seed: u64) -> Self {
        self.opts.seed = seed;
        self
    }
    /// Sets ε.
    pub fn epsilon(mut self, e: f64) -> Self {
        self.opts.epsilon = e;
        self
    }
    /// Sets α.
    pub fn alpha(mut self, a: f64) -> Self {
        self.opts.alpha = a;
        self
    }
    /// Sets β.
    pub fn beta(mut self, b: f64) -> Self {
        self.opts.beta = b;
        self
    }
    /// Sets δ.
    pub fn delta(mut self, d: f64) -> Self {
        self.opts.delta = d;
        self
    }
    /// Fixes the run count of queries without `; N`.
    pub fn runs(mut self, n: u64) -> Self {
        self.opts.runs = Some(n);
        self
    }
    /// Sets the number of worker threads.
    pub fn threads(mut self, k: usize) -> Self {
        self.opts.threads = Some(k);
        self
    }
    /// Sets the Zeno limit (transitions without time advancing).
    pub fn zeno_limit(mut self, n: u64) -> Self {
        self.opts.zeno_limit = n;
        self
    }
    /// Sets the maximal transitions per run.
    pub fn max_steps(mut self, n: u64) -> Self {
        self.opts.max_steps = n;
        self
    }
    /// Sets the maximal runs of sequential procedures.
    pub fn max_runs(mut self, n: u64) -> Self {
        self.opts.max_runs = n;
        self
    }
    /// Adds an end predicate (see [`Options::end_predicates`]).
    pub fn end_predicate(mut self, text: impl Into<String>) -> Self {
        self.opts.end_predicates.push(text.into());
        self
    }

    /// The network compiled for simulation (once).
    pub(crate) fn model(&self) -> Result<&SimNetwork, Diagnostics> {
        let r = self.model.get_or_init(|| {
            require_valid(self.net, "simulated")?;
            SimNetwork::compile(self.net)
        });
        r.as_ref().map_err(Clone::clone)
    }

    /// Parses a query (IR-level names) and checks it.
    pub fn check_str(&self, query: &str) -> Result<CheckResult, Diagnostics> {
        let q = plp_core::parse_query(query).map_err(Diagnostics::from)?;
        self.check(&q)
    }

    /// Answers a statistical query.
    ///
    /// # Errors
    /// Invalid options ([`Code::InvalidOption`]), an invalid network
    /// ([`Code::NotSimulable`]), unknown or ill-typed names in the query
    /// ([`Code::UnknownPredicateName`], [`Code::PredicateType`]), a query form
    /// this engine does not answer ([`Code::UnsupportedQuery`]), or a runtime
    /// error in a run ([`Code::SimulationError`], reported once with the run
    /// index).
    pub fn check(&self, query: &Query) -> Result<CheckResult, Diagnostics> {
        self.opts.check()?;
        let started = Instant::now();
        let text = query.to_string();
        let model = match query {
            Query::Symbolic(_) => {
                return Err(Diagnostic::error(
                    Code::UnsupportedQuery,
                    format!(
                        "`{}` is a symbolic query; it is answered by the symbolic (zone) engine, not by simulation",
                        query.kind_name()
                    ),
                )
                .in_text(text.clone(), TextSpan::new(0, text.len()))
                .with_help("use the symbolic checker, or ask a statistical question such as `Pr[<=T](<> p)`")
                .into());
            }
            _ => self.model()?,
        };
        let pool = self.pool()?;
        let run = || match query {
            Query::Probability(p) => self.probability(model, p, &text),
            Query::Hypothesis(h) => self.hypothesis(model, h, &text),
            Query::Comparison(c) => self.comparison(model, c, &text),
            Query::Expectation(e) => self.expectation(model, e, &text),
            Query::Simulate(s) => self.simulate(model, s, &text),
            Query::Symbolic(_) => Err(Diagnostics::new()),
        };
        let mut r = match &pool {
            Some(p) => p.install(run),
            None => run(),
        }?;
        r.wall_time_s = started.elapsed().as_secs_f64();
        Ok(r)
    }

    fn pool(&self) -> Result<Option<rayon::ThreadPool>, Diagnostics> {
        match self.opts.threads {
            None => Ok(None),
            Some(k) => rayon::ThreadPoolBuilder::new()
                .num_threads(k)
                .build()
                .map(Some)
                .map_err(|e| {
                    Diagnostic::error(
                        Code::InvalidOption,
                        format!("cannot start {k} threads: {e}"),
                    )
                    .into()
                }),
        }
    }

    // ── resolution ──────────────────────────────────────────────────────

    fn horizon(&self, b: &Bound, text: &str) -> Result<Horizon, Diagnostics> {
        match b {
            Bound::Time(t) => Ok(Horizon::Time(t.to_f64())),
            Bound::Steps(k) => Ok(Horizon::Steps(*k)),
            Bound::Clock { clock, limit } => match self.net.clock(clock) {
                Some(c) => Ok(Horizon::Clock(c.0, limit.to_f64())),
                None => {
                    let names: Vec<&str> = self.net.clocks().iter().map(|c| c.name()).collect();
                    let span = text
                        .find(clock.as_str())
                        .map_or(TextSpan::new(0, text.len()), |s| {
                            TextSpan::new(s, s + clock.len())
                        });
                    let help = closest(clock, &names).map_or_else(
                        || "the bound `x<=C` names a clock of the network".to_owned(),
                        |c| format!("did you mean `{c}`?"),
                    );
                    Err(Diagnostic::error(
                        Code::UnknownPredicateName,
                        format!("unknown clock `{clock}` in the bound"),
                    )
                    .in_text(text.to_owned(), span)
                    .with_help(help)
                    .into())
                }
            },
        }
    }

    fn predicate(&self, e: &MExpr, text: &str) -> Result<Predicate, Diagnostics> {
        let p = compile_predicate(e, self.net, Some(text))?;
        no_deadlock(&p, text)?;
        Ok(p)
    }

    /// The compiled end predicates, in option order.
    fn end_predicates(&self) -> Result<Vec<Predicate>, Diagnostics> {
        let mut out = Vec::new();
        let mut errors = Diagnostics::new();
        for text in &self.opts.end_predicates {
            let compiled = parse_expr(text)
                .map_err(Diagnostics::from)
                .and_then(|e| self.predicate(&e, text));
            match compiled {
                Ok(p) => out.push(p),
                Err(d) => errors.extend(d),
            }
        }
        errors.into_result(out)
    }

    fn path_plan(&self, p: &ProbabilityQuery, text: &str) -> Result<PathPlan, Diagnostics> {
        let horizon = self.horizon(&p.bounds.bound, text);
        let pred = self.predicate(p.path.predicate(), text);
        match (horizon, pred) {
            (Ok(horizon), Ok(pred)) => Ok(PathPlan {
                horizon,
                pred,
                always: matches!(p.path, PathFormula::Always(_)),
            }),
            (h, p) => {
                let mut out = Diagnostics::new();
                if let Err(d) = h {
                    out.extend(d);
                }
                if let Err(d) = p {
                    out.extend(d);
                }
                Err(out)
            }
        }
    }

    // ── running ─────────────────────────────────────────────────────────

    /// Runs `n` runs from index `start` in parallel; results in index order.
    fn batch<R, F>(&self, model: &SimNetwork, start: u64, n: u64, f: F) -> Vec<R>
    where
        R: Send,
        F: Fn(&mut Sim<'_>, u64) -> R + Sync + Send,
    {
        let net = self.net;
        let n = usize::try_from(n).unwrap_or(usize::MAX);
        (0..n)
            .into_par_iter()
            .with_min_len(4)
            .map_init(
                || Sim::new(model, net),
                |sim, i| {
                    let r = f(sim, start + i as u64);
                    if let Some(done) = &self.runs_done {
                        done.fetch_add(1, Ordering::Relaxed);
                    }
                    r
                },
            )
            .collect()
    }

    /// Runs `n` runs in batches of bounded size, handing each result to
    /// `take` in run-index order (memory stays bounded for any `n`).
    fn chunked<R, F>(
        &self,
        model: &SimNetwork,
        n: u64,
        f: F,
        mut take: impl FnMut(u64, R) -> Result<(), Diagnostics>,
    ) -> Result<(), Diagnostics>
    where
        R: Send,
        F: Fn(&mut Sim<'_>, u64) -> R + Sync + Send,
    {
        let mut next = 0u64;
        while next < n {
            let k = (n - next).min(16_384);
            for (j, r) in self.batch(model, next, k, &f).into_iter().enumerate() {
                take(next + j as u64, r)?;
            }
            next += k;
        }
        Ok(())
    }

    fn path_run(
        &self,
        sim: &mut Sim<'_>,
        plan: &PathPlan,
        ends: &[Predicate],
        run: u64,
    ) -> PathRec {
        let mut obs = PathObs::new(Watched::new(&plan.pred, sim.m.nvars), plan.always, true);
        let (seed, limits) = (self.opts.seed, self.opts.limits());
        let (end, end_held) = if ends.is_empty() {
            (
                sim.run(seed, run, plan.horizon, limits, &mut obs),
                Vec::new(),
            )
        } else {
            let mut at_end = AtEnd {
                inner: &mut obs,
                preds: ends,
                held: Vec::new(),
            };
            let end = sim.run(seed, run, plan.horizon, limits, &mut at_end);
            (end, at_end.held)
        };
        PathRec {
            success: obs.outcome(),
            initial: obs.initial.unwrap_or(false),
            ever_true: obs.ever_true,
            changed: obs.changed(),
            end,
            steps: sim.steps,
            end_held,
        }
    }

    /// Feeds path runs in index order to `decide` until it says stop.
    /// Returns the counted records' summary.
    fn sequential(
        &self,
        model: &SimNetwork,
        plan: &PathPlan,
        ends: &[Predicate],
        fixed: Option<u64>,
        text: &str,
        mut decide: impl FnMut(bool) -> bool,
    ) -> Result<PathSummary, Diagnostics> {
        let limit = fixed.unwrap_or(self.opts.max_runs);
        let threads = rayon::current_num_threads() as u64;
        let mut batch = (8 * threads).max(32);
        let mut s = PathSummary {
            end_counts: vec![0; ends.len()],
            ..PathSummary::default()
        };
        let mut next = 0u64;
        'outer: while next < limit {
            let n = batch.min(limit - next);
            let recs = self.batch(model, next, n, |sim, i| self.path_run(sim, plan, ends, i));
            for (j, r) in recs.into_iter().enumerate() {
                let i = next + j as u64;
                s.add(i, r, text, self.opts.seed)?;
                if decide(s.last) {
                    s.decided = true;
                    break 'outer;
                }
            }
            next += n;
            batch = (batch * 2).min(16_384);
        }
        Ok(s)
    }

    fn probability(
        &self,
        model: &SimNetwork,
        p: &ProbabilityQuery,
        text: &str,
    ) -> Result<CheckResult, Diagnostics> {
        let plan = self.path_plan(p, text)?;
        let ends = self.end_predicates()?;
        let fixed = p.bounds.runs.or(self.opts.runs);
        let mut est = Estimator::new(self.opts.alpha, self.opts.epsilon);
        let s = self.sequential(model, &plan, &ends, fixed, text, |ok| {
            fixed.is_none() && est.push(ok)
        })?;
        let mut warnings = s.warnings(&plan.pred);
        if fixed.is_none() && !s.decided {
            warnings.push(run_limit(s.runs, "the interval did not reach ±ε"));
        }
        Ok(self.result(
            text,
            "probability",
            &s,
            Details::Probability {
                sequential: fixed.is_none(),
                epsilon: self.opts.epsilon,
            },
            None,
            s.first_false,
            warnings,
        ))
    }

    fn hypothesis(
        &self,
        model: &SimNetwork,
        h: &HypothesisQuery,
        text: &str,
    ) -> Result<CheckResult, Diagnostics> {
        let plan = self.path_plan(&h.probability, text)?;
        let ends = self.end_predicates()?;
        let fixed = h.probability.bounds.runs.or(self.opts.runs);
        let theta = h.threshold.to_f64();
        let mut t = Sprt::new(
            h.relation,
            theta,
            self.opts.delta,
            self.opts.alpha,
            self.opts.beta,
        );
        let s = self.sequential(model, &plan, &ends, fixed, text, |ok| {
            t.push(ok) != Decision::Undecided
        })?;
        let decision = t.decision();
        let mut warnings = s.warnings(&plan.pred);
        if decision == Decision::Undecided {
            warnings.push(run_limit(s.runs, "the sequential test did not decide"));
        }
        let satisfied = match decision {
            Decision::Accept => Some(true),
            Decision::Reject => Some(false),
            Decision::Undecided => None,
        };
        let failing = match h.relation {
            Relation::AtLeast => s.first_false,
            Relation::AtMost => s.first_true,
        };
        Ok(self.result(
            text,
            "hypothesis",
            &s,
            Details::Hypothesis {
                relation: h.relation,
                threshold: theta,
                delta: self.opts.delta,
                decision,
                llr: t.llr.clamp(f64::MIN, f64::MAX),
                fixed_runs: fixed.is_some(),
            },
            satisfied,
            failing,
            warnings,
        ))
    }

    fn comparison(
        &self,
        model: &SimNetwork,
        c: &ComparisonQuery,
        text: &str,
    ) -> Result<CheckResult, Diagnostics> {
        let left = self.path_plan(&c.left, text);
        let right = self.path_plan(&c.right, text);
        let (left, right) = match (left, right) {
            (Ok(l), Ok(r)) => (l, r),
            (l, r) => {
                let mut out = Diagnostics::new();
                if let Err(d) = l {
                    out.extend(d);
                }
                if let Err(d) = r {
                    out.extend(d);
                }
                return Err(out);
            }
        };
        let fixed = c
            .left
            .bounds
            .runs
            .or(c.right.bounds.runs)
            .or(self.opts.runs);
        let limit = fixed.unwrap_or(self.opts.max_runs / 2);
        // Discordant pairs: the fraction where only the left side holds is
        // ≥ 1/2 exactly when Pr(left) ≥ Pr(right).
        let mut t = Sprt::new(
            c.relation,
            0.5,
            self.opts.delta,
            self.opts.alpha,
            self.opts.beta,
        );
        let mut ls = PathSummary::default();
        let mut rs = PathSummary::default();
        let (mut lo, mut ro) = (0u64, 0u64);
        let threads = rayon::current_num_threads() as u64;
        let mut batch = (8 * threads).max(32);
        let mut next = 0u64;
        let mut decision = Decision::Undecided;
        'outer: while next < limit {
            let n = batch.min(limit - next);
            let recs = self.batch(model, next, n, |sim, i| {
                let a = self.path_run(sim, &left, &[], 2 * i);
                let b = self.path_run(sim, &right, &[], 2 * i + 1);
                (a, b)
            });
            for (j, (a, b)) in recs.into_iter().enumerate() {
                let i = next + j as u64;
                ls.add(2 * i, a, text, self.opts.seed)?;
                rs.add(2 * i + 1, b, text, self.opts.seed)?;
                if ls.last != rs.last {
                    if ls.last {
                        lo += 1;
                    } else {
                        ro += 1;
                    }
                    decision = t.push(ls.last);
                    if decision != Decision::Undecided {
                        break 'outer;
                    }
                }
            }
            next += n;
            batch = (batch * 2).min(16_384);
        }
        let mut warnings = ls.warnings(&left.pred);
        warnings.extend(rs.warnings(&right.pred));
        if decision == Decision::Undecided {
            warnings.push(run_limit(
                ls.runs,
                "the comparison did not decide (the probabilities may be equal)",
            ));
        }
        let satisfied = match decision {
            Decision::Accept => Some(true),
            Decision::Reject => Some(false),
            Decision::Undecided => None,
        };
        let pl = ratio(ls.successes, ls.runs);
        let pr = ratio(rs.successes, rs.runs);
        let mut r = self.result(
            text,
            "comparison",
            &ls,
            Details::Comparison {
                relation: c.relation,
                left: pl,
                right: pr,
                pairs: ls.runs,
                left_only: lo,
                right_only: ro,
                decision,
            },
            satisfied,
            None,
            warnings,
        );
        r.transitions += rs.transitions;
        r.abnormal.time_locks += rs.abnormal.time_locks;
        r.abnormal.zeno += rs.abnormal.zeno;
        Ok(r)
    }

    fn expectation(
        &self,
        model: &SimNetwork,
        e: &ExpectationQuery,
        text: &str,
    ) -> Result<CheckResult, Diagnostics> {
        let horizon = self.horizon(&e.bounds.bound, text)?;
        let p = compile_expr(&e.expr, self.net, Some(text))?;
        no_deadlock(&p, text)?;
        let n = e
            .bounds
            .runs
            .or(self.opts.runs)
            .unwrap_or(DEFAULT_EXPECTATION_RUNS);
        let max = e.aggregate == Aggregate::Max;
        let mut abnormal = Abnormal::default();
        let mut values = Vec::new();
        let mut transitions = 0;
        self.chunked(
            model,
            n,
            |sim, i| {
                let mut obs = ExtremeObs::new(Watched::new(&p, sim.m.nvars), max);
                let end = sim.run(self.opts.seed, i, horizon, self.opts.limits(), &mut obs);
                (obs.best, end, sim.steps)
            },
            |i, (v, end, steps)| {
                runtime_error(&end, i, text, self.opts.seed)?;
                abnormal.count(i, &end);
                transitions += steps;
                values.push(v);
                Ok(())
            },
        )?;
        let nf = values.len() as f64;
        let mean = values.iter().sum::<f64>() / nf.max(1.0);
        let var = if values.len() > 1 {
            values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (nf - 1.0)
        } else {
            0.0
        };
        let sd = var.sqrt();
        let half = if values.len() > 1 {
            t_quantile(1.0 - self.opts.alpha / 2.0, nf - 1.0) * sd / nf.sqrt()
        } else {
            0.0
        };
        let mut warnings = abnormal_warnings(&abnormal, n);
        if values.len() == 1 {
            warnings.push(Diagnostic::warning(
                Code::RunLimit,
                "one run gives no confidence interval for the mean",
            ));
        }
        Ok(CheckResult {
            query: text.to_owned(),
            kind: "expectation".into(),
            runs: n,
            successes: 0,
            estimate: mean,
            interval: (mean - half, mean + half),
            confidence: 1.0 - self.opts.alpha,
            satisfied: None,
            seed: self.opts.seed,
            wall_time_s: 0.0,
            transitions,
            vacuity: None,
            end_states: Vec::new(),
            abnormal,
            failing_run: None,
            details: Details::Expectation {
                aggregate: e.aggregate,
                std_dev: sd,
            },
            warnings,
        })
    }

    fn simulate(
        &self,
        model: &SimNetwork,
        q: &SimulateQuery,
        text: &str,
    ) -> Result<CheckResult, Diagnostics> {
        let horizon = self.horizon(&q.bounds.bound, text)?;
        let mut errors = Diagnostics::new();
        let mut exprs = Vec::new();
        for e in &q.exprs {
            match compile_expr(e, self.net, Some(text))
                .and_then(|p| no_deadlock(&p, text).map(|_| p))
            {
                Ok(p) => exprs.push(p),
                Err(d) => errors.extend(d),
            }
        }
        let filter = match &q.filter {
            Some(f) => match self.predicate(&f.predicate, text) {
                Ok(p) => Some((f.limit, p)),
                Err(d) => {
                    errors.extend(d);
                    None
                }
            },
            None => None,
        };
        if errors.has_errors() {
            return Err(errors);
        }
        let n = q.bounds.runs.or(self.opts.runs).unwrap_or(1);
        let mut abnormal = Abnormal::default();
        let mut transitions = 0;
        let mut kept = Vec::new();
        let mut successes = 0;
        let limit = filter.as_ref().and_then(|(k, _)| *k).unwrap_or(u64::MAX);
        self.chunked(
            model,
            n,
            |sim, i| {
                let ws = exprs.iter().map(|p| Watched::new(p, sim.m.nvars)).collect();
                let f = filter
                    .as_ref()
                    .map(|(_, p)| PathObs::new(Watched::new(p, sim.m.nvars), false, false));
                let mut obs = TrajObs::new(ws, f);
                let end = sim.run(self.opts.seed, i, horizon, self.opts.limits(), &mut obs);
                let ok = obs.filter.as_ref().is_none_or(|f| f.outcome());
                (obs.series, ok, end, sim.steps)
            },
            |i, (series, ok, end, steps)| {
                runtime_error(&end, i, text, self.opts.seed)?;
                abnormal.count(i, &end);
                transitions += steps;
                if ok {
                    successes += 1;
                    if (kept.len() as u64) < limit {
                        kept.push(Trajectory {
                            run: i,
                            series,
                            satisfied: true,
                        });
                    }
                }
                Ok(())
            },
        )?;
        let (lo, hi) = clopper_pearson(successes, n, self.opts.alpha);
        Ok(CheckResult {
            query: text.to_owned(),
            kind: "simulate".into(),
            runs: n,
            successes,
            estimate: ratio(successes, n),
            interval: (lo, hi),
            confidence: 1.0 - self.opts.alpha,
            satisfied: None,
            seed: self.opts.seed,
            wall_time_s: 0.0,
            transitions,
            vacuity: None,
            end_states: Vec::new(),
            warnings: abnormal_warnings(&abnormal, n),
            abnormal,
            failing_run: None,
            details: Details::Simulate {
                exprs: q.exprs.iter().map(|e| e.to_string()).collect(),
                trajectories: kept,
            },
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn result(
        &self,
        text: &str,
        kind: &str,
        s: &PathSummary,
        details: Details,
        satisfied: Option<bool>,
        failing: Option<u64>,
        warnings: Vec<Diagnostic>,
    ) -> CheckResult {
        let (lo, hi) = clopper_pearson(s.successes, s.runs, self.opts.alpha);
        CheckResult {
            query: text.to_owned(),
            kind: kind.to_owned(),
            runs: s.runs,
            successes: s.successes,
            estimate: ratio(s.successes, s.runs),
            interval: (lo, hi),
            confidence: 1.0 - self.opts.alpha,
            satisfied,
            seed: self.opts.seed,
            wall_time_s: 0.0,
            transitions: s.transitions,
            vacuity: Some(s.vacuity.clone()),
            end_states: self
                .opts
                .end_predicates
                .iter()
                .zip(&s.end_counts)
                .map(|(p, &k)| EndState {
                    predicate: p.clone(),
                    held_in_runs: k,
                })
                .collect(),
            abnormal: s.abnormal.clone(),
            failing_run: failing,
            details,
            warnings,
        }
    }

    /// Re-runs run `run` of the checker's seed for `query` and returns its trace.
    ///
    /// For a comparison, even run indices are runs of the left property and
    /// odd ones of the right (pair `i` is runs `2i` and `2i + 1`).
    pub fn replay(&self, query: &Query, run: u64) -> Result<Trace, Diagnostics> {
        self.opts.check()?;
        let text = query.to_string();
        let model = self.model()?;
        let mut sim = Sim::new(model, self.net);
        let limits = self.opts.limits();
        let seed = self.opts.seed;
        let path = |p: &ProbabilityQuery| -> Result<Trace, Diagnostics> {
            let plan = self.path_plan(p, &text)?;
            let mut inner = PathObs::new(Watched::new(&plan.pred, model.nvars), plan.always, true);
            let mut obs = Tracing {
                inner: &mut inner,
                steps: Vec::new(),
            };
            let mut sim = Sim::new(model, self.net);
            let end = sim.run(seed, run, plan.horizon, limits, &mut obs);
            let steps = obs.steps;
            Ok(Trace {
                query: text.clone(),
                seed,
                run,
                steps,
                end,
                satisfied: Some(inner.outcome()),
            })
        };
        let plain = |sim: &mut Sim<'_>, b: &Bound| -> Result<Trace, Diagnostics> {
            let horizon = self.horizon(b, &text)?;
            let mut inner = Nothing;
            let mut obs = Tracing {
                inner: &mut inner,
                steps: Vec::new(),
            };
            let end = sim.run(seed, run, horizon, limits, &mut obs);
            Ok(Trace {
                query: text.clone(),
                seed,
                run,
                steps: obs.steps,
                end,
                satisfied: None,
            })
        };
        match query {
            Query::Symbolic(_) => Err(Diagnostic::error(
                Code::UnsupportedQuery,
                "symbolic queries are answered by the symbolic engine; there is no run to replay",
            )
            .into()),
            Query::Probability(p) => path(p),
            Query::Hypothesis(h) => path(&h.probability),
            Query::Comparison(c) => path(if run.is_multiple_of(2) {
                &c.left
            } else {
                &c.right
            }),
            Query::Expectation(e) => plain(&mut sim, &e.bounds.bound),
            Query::Simulate(s) => plain(&mut sim, &s.bounds.bound),
        }
    }
}

fn no_deadlock(p: &Predicate, text: &str) -> Result<(), Diagnostics> {
    if p.uses_deadlock {
        let span = text
            .find("deadlock")
            .map_or(TextSpan::new(0, text.len()), |s| TextSpan::new(s, s + 8));
        return Err(Diagnostic::error(
            Code::UnsupportedQuery,
            "`deadlock` is not supported by the statistical engine",
        )
        .in_text(text.to_owned(), span)
        .with_help("ask `E<> deadlock` / `A[] !deadlock` of the symbolic engine")
        .into());
    }
    Ok(())
}

fn ratio(k: u64, n: u64) -> f64 {
    if n == 0 { 0.0 } else { k as f64 / n as f64 }
}

fn run_limit(runs: u64, what: &str) -> Diagnostic {
    Diagnostic::warning(Code::RunLimit, format!("{what} within {runs} runs"))
        .with_help("raise the run limit (`max_runs`, or `; N` in the query), or relax ε / δ")
}

fn runtime_error(end: &RunEnd, run: u64, text: &str, seed: u64) -> Result<(), Diagnostics> {
    if let RunEnd::Error { message, time } = end {
        return Err(Diagnostic::error(
            Code::SimulationError,
            format!("run {run} aborted at time {time}: {message}"),
        )
        .in_text(text.to_owned(), TextSpan::new(0, text.len()))
        .with_help(format!(
            "replay it with `Checker::new(&network).seed({seed}).replay(&query, {run})`"
        ))
        .into());
    }
    Ok(())
}

fn abnormal_warnings(a: &Abnormal, runs: u64) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let first = a
        .first
        .as_ref()
        .map_or(String::new(), |(i, e)| format!("; the first, run {i}: {e}"));
    if a.time_locks > 0 {
        out.push(
            Diagnostic::warning(
                Code::TimeLock,
                format!("{} of {runs} runs reached a time-lock{first}", a.time_locks),
            )
            .with_help("a location's invariant (or urgency) forces leaving but no edge is enabled; the run was judged on its prefix"),
        );
    }
    if a.zeno > 0 {
        out.push(
            Diagnostic::warning(
                Code::ZenoRun,
                format!("{} of {runs} runs were Zeno (too many transitions without time passing){first}", a.zeno),
            )
            .with_help("look for a loop of urgent/committed locations or zero-delay edges"),
        );
    }
    if a.step_limits > 0 {
        out.push(Diagnostic::warning(
            Code::RunLimit,
            format!("{} of {runs} runs hit the step limit{first}", a.step_limits),
        ));
    }
    out
}

/// Counted path runs, in index order.
#[derive(Default)]
struct PathSummary {
    runs: u64,
    successes: u64,
    transitions: u64,
    vacuity: Vacuity,
    abnormal: Abnormal,
    first_false: Option<u64>,
    first_true: Option<u64>,
    last: bool,
    decided: bool,
    /// Per end predicate, the runs whose final state satisfied it.
    end_counts: Vec<u64>,
}

impl PathSummary {
    fn add(&mut self, i: u64, r: PathRec, text: &str, seed: u64) -> Result<(), Diagnostics> {
        runtime_error(&r.end, i, text, seed)?;
        self.runs += 1;
        self.successes += u64::from(r.success);
        self.transitions += r.steps;
        self.vacuity.held_in_runs += u64::from(r.ever_true);
        self.vacuity.changed_in_runs += u64::from(r.changed);
        self.vacuity.held_initially_in_runs += u64::from(r.initial);
        self.abnormal.count(i, &r.end);
        for (k, held) in self.end_counts.iter_mut().zip(&r.end_held) {
            *k += u64::from(*held);
        }
        if r.success {
            self.first_true.get_or_insert(i);
        } else {
            self.first_false.get_or_insert(i);
        }
        self.last = r.success;
        Ok(())
    }

    fn warnings(&self, p: &Predicate) -> Vec<Diagnostic> {
        let mut out = abnormal_warnings(&self.abnormal, self.runs);
        if self.runs > 0 && self.vacuity.never_held() {
            out.push(
                Diagnostic::warning(
                    Code::VacuousPredicate,
                    format!(
                        "the predicate `{}` never held in any of the {} runs",
                        p.text, self.runs
                    ),
                )
                .with_help("check the names and the time bound; the estimate is probably vacuous"),
            );
        } else if self.runs > 0 && self.vacuity.never_changed() && !p.is_constant() {
            let which = if self.vacuity.held_initially_in_runs == self.runs {
                "held in the initial state of every run"
            } else {
                "never changed its value in any run"
            };
            out.push(Diagnostic::warning(
                Code::VacuousPredicate,
                format!("the predicate `{}` {which}", p.text),
            ));
        }
        out
    }
}

/// Re-runs one run of a query and returns its trace (see [`Checker::replay`]).
///
/// ```
/// use plp_core::ir::*;
/// let mut net = Network::new();
/// let p = net.add_automaton("P", Origin::Other(String::new()));
/// let a = net.automaton_mut(p).unwrap();
/// let s = a.add_location(Location::urgent("s"));
/// let d = a.add_location(Location::normal("d"));
/// a.set_initial(s);
/// a.add_edge(Edge::new(s, d));
/// let q = "Pr[<=1](<> P.d)".parse().unwrap();
/// let t = plp_verify::replay(&net, &q, 1, 0).unwrap();
/// assert_eq!(t.steps.len(), 1);
/// assert_eq!((t.steps[0].from.as_str(), t.steps[0].to.as_str()), ("s", "d"));
/// ```
pub fn replay(net: &Network, query: &Query, seed: u64, run: u64) -> Result<Trace, Diagnostics> {
    Checker::new(net).seed(seed).replay(query, run)
}

/// Simulates `runs` runs up to `time_bound` on the current thread, watching
/// nothing, and returns the transitions made and the seconds taken — the
/// raw simulation throughput (transitions per second per core).
///
/// ```
/// use plp_core::ir::*;
/// let mut net = Network::new();
/// let t = net.add_clock("t");
/// let p = net.add_automaton("P", Origin::Other(String::new()));
/// net.set_clock_owner(t, p);
/// let a = net.automaton_mut(p).unwrap();
/// let l = a.add_location(Location::normal("l").with_invariant(Expr::clock(t).le(Expr::int(1))));
/// a.set_initial(l);
/// a.add_edge(Edge::new(l, l).with_update(Update::reset(t)));
/// let (n, secs) = plp_verify::throughput(&net, 10, 100.0).unwrap();
/// assert!(n >= 10 * 100 && secs >= 0.0);
/// ```
pub fn throughput(net: &Network, runs: u64, time_bound: f64) -> Result<(u64, f64), Diagnostics> {
    let checker = Checker::new(net);
    let model = checker.model()?;
    let mut sim = Sim::new(model, net);
    let limits = checker.opts.limits();
    let started = Instant::now();
    let mut total = 0;
    for i in 0..runs {
        let mut obs = Nothing;
        let _ = sim.run(
            checker.opts.seed,
            i,
            Horizon::Time(time_bound),
            limits,
            &mut obs,
        );
        total += sim.steps;
    }
    Ok((total, started.elapsed().as_secs_f64()))
}

/// Formats θ for a query text (always with a decimal point).
#[doc(hidden)]
pub fn __theta(theta: f64) -> String {
    match Decimal::from_f64(theta) {
        Some(d) if d.is_integer() => format!("{d}.0"),
        Some(d) => d.to_string(),
        None => format!("{theta}"),
    }
}
