//! Checking runs against a system as they happen.
//!
//! A [`Monitor`] follows a robot's execution one event at a time — a PLP
//! started, a PLP ended, a variable changed — and reports each event's
//! [`Violation`]s of what the system's PLPs promise. It is made for a
//! robot's control loop: [`Monitor::new`] works everything out once (name
//! → index maps, each PLP's conditions with the names they read resolved
//! to slots, which conditions read each variable), and the fast path —
//! [`Monitor::start`], [`Monitor::end`], [`Monitor::set_var`] with the
//! [`PlpId`]s and [`VarId`]s it hands out — does no allocation and no hash
//! lookup per event in the steady state. [`Monitor::event`] takes a log's
//! [`Event`]s with names instead. [`Monitor`] has an example.
//!
//! # The checks
//!
//! | kind | when | what |
//! |---|---|---|
//! | [`precondition`](ViolationKind::Precondition) | start | a precondition is false |
//! | [`runtime_too_long`](ViolationKind::RuntimeTooLong), [`runtime_too_short`](ViolationKind::RuntimeTooShort) | end, [`finish`](Monitor::finish) | the run's duration lies outside the support of the runtime that applies |
//! | [`unknown_outcome`](ViolationKind::UnknownOutcome) | start, end | a failure mode the PLP lacks; an end with no run; a second start of a running run; a success of probability 0; an observed value outside the output's type |
//! | [`concurrency`](ViolationKind::Concurrency) | start, end, variable change | a concurrency condition false while running; a `parallel` module not running; a `mutex` module running; anything else running alongside a `complete_mutex` PLP |
//! | [`resource`](ViolationKind::Resource) | start | running PLPs hold more of a resource than its capacity |
//! | [`drift`](ViolationKind::Drift) | end | the success rate is below the declared probability (a sequential test) |
//! | [`unknown_name`](ViolationKind::UnknownName) | any | an event names a PLP, variable or parameter the system lacks; a condition reads a name the system lacks |
//!
//! **State.** Variables start at their initial values and take every value
//! the log reports: [`Monitor::set_var`], `var` events, and the `vars` of
//! starts and ends (applied before the start or end itself). The monitor
//! applies no goals or effects of its own: a robot's log reports what
//! changed. The outcomes of PLPs that conditions read (`open_door.running`,
//! `grasp.failed_slip`) follow the starts and ends.
//!
//! **Names** in conditions resolve as validation resolves them: the PLP's
//! parameters by bare name (a parameter a start does not bind has its
//! default, or the type's lowest value, or `false`), then the system's
//! variables and constants, then the outcomes of PLPs. A name none of these
//! knows is a [`Code::LogUnknownName`] warning in
//! [`Monitor::diagnostics`], and the first evaluation of its condition
//! reports an [`unknown_name`](ViolationKind::UnknownName) violation (once
//! per condition). A condition that has no value for another reason
//! (a division by zero) is reported once too, under the check that needed
//! it (`precondition`, `concurrency`, or `unknown_outcome` for the case
//! conditions of probabilities and runtimes). A condition that cannot be
//! evaluated counts as holding for preconditions and concurrency
//! conditions, and as not holding for cases.
//!
//! **Runs** are keyed by PLP and, with [`Monitor::event`], by the event's
//! `id`: runs of one PLP with different ids may overlap, an end pairs with
//! the run of the same id (an end without id with the run without id). The
//! fast path has no ids: each PLP has at most one run at a time. A start of
//! a run that is still running (same PLP, same id) reports
//! `unknown_outcome` and drops the earlier run.
//!
//! **Cases.** Conditional values (`Given::Cases`) take the first case
//! whose condition holds **at the start** (over the state just before the
//! run, as the model decides them): the monitor records the case of the
//! success probability, the success runtime, the failure runtime and a
//! maintain PLP's time until true when the run starts, and judges its end
//! by them. When no case holds the model fails the run at once
//! (`no_condition`): its runtime is then not checked, and a logged success
//! is an `unknown_outcome`.
//!
//! **Runtimes.** A run's duration is `t_end − t_start`; it is checked for
//! the kinds whose run length is their runtime: achieve and observe PLPs,
//! and maintain PLPs without success or failure terminations (for those the
//! success runtime follows the time until true, when there is one); detect
//! PLPs run until they detect, so they are not checked. A success is judged
//! by the success runtime — only its upper bound when success terminations
//! may end the run early. A failure in one of the failure modes, a general
//! failure (a failure without a mode, or `general`) and an observe PLP's
//! failure to observe (`observe`) are judged by the failure runtime (the
//! success runtime when none is declared); the other failures
//! (`precondition`, `concurrent_0`, `resource_0`, `termination`,
//! `maintained`, …) may happen at any time and are not, nor is a failure
//! in a mode the PLP lacks (it is an `unknown_outcome`). The supports are
//! `uniform(lo, hi)`: \[lo, hi\], `constant(c)`: exactly c, and
//! exponential, gamma, lognormal and normal (truncated at 0): \[0, ∞).
//! Each bound has a tolerance of 1e-9 relative plus 1e-9 absolute, so a
//! duration computed from two logged times is not a violation by rounding.
//! [`Monitor::finish`] reports the runs still open whose upper bound is
//! already exceeded.
//!
//! **Concurrency requirements** are judged when the run starts and
//! whenever what they read changes: a concurrency condition when a variable
//! or PLP outcome it reads changes (only the conditions of running PLPs that
//! read it are evaluated again), a `parallel` module when the module's last
//! run ends, a `mutex` module or `complete_mutex` when another PLP starts.
//! Each requirement is reported at most once per run.
//!
//! **Resources.** An exclusive use counts as the resource's whole capacity
//! (one unit when the model gives no capacity), a quantity as itself; each
//! start that brings the sum over the capacity reports `resource` naming
//! every holder.
//!
//! **Drift.** Each PLP with a success probability (achieve, maintain:
//! `success`; observe: 1 − `failure_to_observe`; detect PLPs have none),
//! and for conditional probabilities each case, runs Wald's sequential
//! probability ratio test of the declared p0 against p0 − δ
//! ([`Monitor::with_alpha`], [`Monitor::with_drift_delta`]) at every end
//! whose outcome the probabilities speak of: a success, a failure in a
//! failure mode, a general failure, an observe PLP's failure to observe.
//! Runs ending in the other failures (a false precondition, a concurrency
//! or resource failure, a termination, an unknown mode) are not counted.
//! When it finds the success rate lower, it reports `drift` and starts
//! again; when it finds the rate as declared, it starts again silently.
//! Later tests spend the error rate so that a PLP that behaves as declared
//! raises a false alarm with probability at most about α over a whole log,
//! however long (details in the module's source, `monitor/sprt.rs`).
//! Probabilities of 0 (and below the smallest alternative, 0.0001) are not
//! tested.
//!
//! # No allocation on the fast path
//!
//! All state lives in vectors indexed by [`PlpId`], [`VarId`], resource
//! index and run slot, sized in [`Monitor::new`]. Conditions are evaluated
//! with [`plp_core::expr::eval::evaluate`] through a lookup that finds a
//! name among the few its condition reads (quantifiers are expanded at
//! construction, so evaluation allocates nothing). The violations of a call
//! go to one vector that is cleared, not freed, at each call; run slots are
//! reused (a new slot is made only when more runs overlap than ever
//! before), and so is the vector of each PLP's open runs. Only a violation
//! allocates (its PLP name and message), and [`Monitor::event`] copies a
//! run's `id` into its slot's reused string.

mod plan;
mod sprt;

use std::fmt::Write as _;

use serde::Serialize;

use plp_core::expr::eval::{EvalError, evaluate};
use plp_core::model::{Outcome, PlpKind, System, Value};
use plp_core::{Code, Decimal, Diagnostic, Diagnostics};

use crate::event::{Event, EventKind, LoggedOutcome};
use plan::{Cases, Plan, Slot, Support};
use sprt::Sprt;

/// A PLP of the monitored system, by position (from [`Monitor::plp_id`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PlpId(u32);

impl PlpId {
    /// The PLP's position in the system's `plps`.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A variable of the monitored system, by position (from
/// [`Monitor::var_id`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct VarId(u32);

impl VarId {
    /// The variable's position in the system's `variables`.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One way a run broke what its PLP promises.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Violation {
    /// When it was seen, in the log's time.
    pub t: f64,
    /// The PLP whose promise is broken (for an unknown name, the name the
    /// event gave, or empty for a variable event).
    pub plp: String,
    /// Which check.
    pub kind: ViolationKind,
    /// What happened, with the numbers.
    pub message: String,
}

/// The checks of a [`Monitor`] (the [module docs](self) say when each one
/// applies).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ViolationKind {
    /// A precondition was false at a start.
    Precondition,
    /// A run lasted longer than its runtime allows.
    RuntimeTooLong,
    /// A run ended sooner than its runtime allows.
    RuntimeTooShort,
    /// An end the PLP cannot have: an unknown failure mode, no run to end,
    /// a success of probability 0, an observed value out of range; or a
    /// second start of a run that has not ended.
    UnknownOutcome,
    /// A concurrency requirement broken while running.
    Concurrency,
    /// A resource held beyond its capacity.
    Resource,
    /// The success rate is below the declared probability.
    Drift,
    /// A name the system lacks, in an event or a condition.
    UnknownName,
}

impl ViolationKind {
    /// The kind as it is serialized (`runtime_too_long`).
    pub fn as_str(self) -> &'static str {
        match self {
            ViolationKind::Precondition => "precondition",
            ViolationKind::RuntimeTooLong => "runtime_too_long",
            ViolationKind::RuntimeTooShort => "runtime_too_short",
            ViolationKind::UnknownOutcome => "unknown_outcome",
            ViolationKind::Concurrency => "concurrency",
            ViolationKind::Resource => "resource",
            ViolationKind::Drift => "drift",
            ViolationKind::UnknownName => "unknown_name",
        }
    }
}

impl std::fmt::Display for ViolationKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The outcome of a PLP's last run, as conditions read it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Last {
    Idle,
    Succeeded,
    Failed(usize),
}

/// One of a PLP's conditional values.
#[derive(Debug, Clone, Copy)]
enum Which {
    Success,
    Runtime,
    FailureRuntime,
    Delay,
}

/// A run in progress (a reusable slot).
#[derive(Debug)]
struct Run {
    plp: usize,
    /// The event's `id`, when `has_id`.
    id: String,
    has_id: bool,
    t_start: f64,
    /// The run's parameters, in the PLP's order.
    params: Vec<Value>,
    /// The case of the success probability, success runtime, failure
    /// runtime and time until true chosen at start (`None`: no case held).
    success_case: Option<usize>,
    runtime_case: Option<usize>,
    failure_case: Option<usize>,
    delay_case: Option<usize>,
    /// Which concurrency requirements were reported.
    reported: Vec<bool>,
    /// Whether `finish` reported it overdue.
    overdue: bool,
}

/// The relative and absolute tolerance of runtime bounds.
const TOLERANCE: f64 = 1e-9;

fn slack(bound: f64) -> f64 {
    TOLERANCE * bound.abs() + TOLERANCE
}

/// A number for a message: at most 9 decimals, without trailing zeros.
fn num(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    let s = format!("{x:.9}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// The mutable state, apart from the plan, so that evaluating (which reads
/// the state) and reporting (which writes `out`) borrow different fields.
#[derive(Debug)]
struct State {
    values: Vec<Value>,
    /// Open runs per PLP.
    running: Vec<u32>,
    last: Vec<Last>,
    total_running: usize,
    used: Vec<Decimal>,
    open: Vec<Vec<usize>>,
    runs: Vec<Run>,
    free: Vec<usize>,
    /// Conditions whose evaluation error was reported.
    cond_reported: Vec<bool>,
}

impl State {
    fn slot_value(&self, slot: &Slot, params: &[Value]) -> Option<Value> {
        match slot {
            Slot::Param(i) => params.get(*i).copied(),
            Slot::Var(i) => self.values.get(*i).copied(),
            Slot::Const(v) => Some(*v),
            Slot::Outcome(q, o) => Some(Value::Bool(self.outcome_holds(*q, o))),
            Slot::Unknown => None,
        }
    }

    fn outcome_holds(&self, q: usize, o: &Outcome) -> bool {
        let running = self.running[q] > 0;
        match o {
            Outcome::Running => running,
            Outcome::Idle => !running && self.last[q] == Last::Idle,
            Outcome::Succeeded => !running && self.last[q] == Last::Succeeded,
            Outcome::Failed(codes) => {
                !running
                    && matches!(self.last[q], Last::Failed(c) if codes.is_empty() || codes.contains(&c))
            }
        }
    }
}

/// Follows a robot's runs and reports what breaks the system's PLPs (the
/// [module docs](self) say what each check does and when).
///
/// Each call returns the violations that call found, in a buffer the next
/// call reuses; copy them out (`.to_vec()`) to keep them.
///
/// ```
/// use plp_core::prelude::*;
/// use plp_logs::monitor::{Monitor, ViolationKind};
/// use plp_logs::LoggedOutcome;
///
/// let system = plp_core::reference::door_crossing()?;
/// let mut m = Monitor::new(&system);
/// let open = m.plp_id("open_door").expect("a PLP of the system");
/// let location = m.var_id("robot_location").expect("a variable");
///
/// // Not at the door: the precondition is false.
/// let v = m.start(0.0, open, &[]);
/// assert_eq!(v.len(), 1);
/// assert_eq!(v[0].kind, ViolationKind::Precondition);
/// // Ran 7 time units; uniform(2, 5) allows at most 5.
/// let v = m.end(7.0, open, &LoggedOutcome::Success);
/// assert_eq!(v[0].kind, ViolationKind::RuntimeTooLong);
/// assert!(v[0].message.contains("ran 7 time units"));
///
/// // At the door, a run that takes 3: nothing to report.
/// assert!(m.set_var(8.0, location, Value::from(1)).is_empty());
/// assert!(m.start(8.0, open, &[]).is_empty());
/// assert!(m.end(11.0, open, &LoggedOutcome::failure("stuck")).is_empty());
/// assert_eq!(m.violations_so_far(), 2);
/// # Ok::<(), Diagnostics>(())
/// ```
#[derive(Debug)]
pub struct Monitor<'s> {
    plan: Plan<'s>,
    st: State,
    drift: Vec<Sprt>,
    alpha: f64,
    delta: f64,
    out: Vec<Violation>,
    total: usize,
}

/// Pushes a violation.
fn report(
    out: &mut Vec<Violation>,
    total: &mut usize,
    t: f64,
    plp: &str,
    kind: ViolationKind,
    message: String,
) {
    *total += 1;
    out.push(Violation {
        t,
        plp: plp.to_string(),
        kind,
        message,
    });
}

impl<'s> Monitor<'s> {
    /// A monitor of `system`, before any event: every variable at its
    /// initial value, no PLP running, α = 0.05 and δ = 0.1 for the drift
    /// test. Names the system lacks (a condition's, a module's, a
    /// resource's) are warnings in [`Monitor::diagnostics`].
    pub fn new(system: &'s System) -> Monitor<'s> {
        let plan = Plan::new(system);
        let n = plan.plps.len();
        let st = State {
            values: plan.initial.clone(),
            running: vec![0; n],
            last: vec![Last::Idle; n],
            total_running: 0,
            used: vec![Decimal::ZERO; plan.capacity.len()],
            open: (0..n).map(|_| Vec::new()).collect(),
            runs: Vec::with_capacity(n.min(1024)),
            free: Vec::with_capacity(n.min(1024)),
            cond_reported: vec![false; plan.conds.len()],
        };
        let mut m = Monitor {
            plan,
            st,
            drift: Vec::new(),
            alpha: 0.05,
            delta: 0.1,
            out: Vec::with_capacity(16),
            total: 0,
        };
        m.reset_drift();
        m
    }

    fn reset_drift(&mut self) {
        self.drift = self
            .plan
            .drift_p0
            .iter()
            .map(|&p0| Sprt::new(p0, self.alpha, self.delta))
            .collect();
    }

    /// The same monitor with the drift test's error rates α = β = `alpha`
    /// (default 0.05). Drift tests start again.
    ///
    /// # Errors
    /// [`Code::LogOption`] unless 0 < `alpha` < 0.5 (with β = α, Wald's
    /// boundaries cross at 0.5).
    ///
    /// ```
    /// let system = plp_core::reference::door_crossing()?;
    /// let m = plp_logs::monitor::Monitor::new(&system);
    /// assert_eq!(m.with_alpha(1.5).unwrap_err().code.as_str(), "PLP0907");
    /// # Ok::<(), plp_core::Diagnostics>(())
    /// ```
    pub fn with_alpha(mut self, alpha: f64) -> Result<Monitor<'s>, Diagnostic> {
        if !(alpha > 0.0 && alpha < 0.5) {
            return Err(Diagnostic::error(
                Code::LogOption,
                format!("the monitor's α is {alpha}; it must lie strictly between 0 and 0.5"),
            )
            .with_help(if (0.5..1.0).contains(&alpha) {
                "the drift test uses β = α, and Wald's test needs α + β < 1: e.g. 0.05"
            } else {
                "for 5 % write 0.05"
            }));
        }
        self.alpha = alpha;
        self.reset_drift();
        Ok(self)
    }

    /// The same monitor with the drift test's indifference `delta`
    /// (default 0.1): the alternative is p0 − δ, at least 0.0001. Drift
    /// tests start again.
    ///
    /// # Errors
    /// [`Code::LogOption`] unless 0 < `delta` < 1.
    pub fn with_drift_delta(mut self, delta: f64) -> Result<Monitor<'s>, Diagnostic> {
        if !(delta > 0.0 && delta < 1.0) {
            return Err(Diagnostic::error(
                Code::LogOption,
                format!("the monitor's drift δ is {delta}; it must lie strictly between 0 and 1"),
            )
            .with_help("δ is how far below the declared probability counts as drift: e.g. 0.1"));
        }
        self.delta = delta;
        self.reset_drift();
        Ok(self)
    }

    /// What construction found: [`Code::LogUnknownName`] warnings for names
    /// the system lacks.
    pub fn diagnostics(&self) -> &Diagnostics {
        &self.plan.diagnostics
    }

    /// The PLP of that name.
    pub fn plp_id(&self, name: &str) -> Option<PlpId> {
        let i = *self.plan.plp_index.get(name)?;
        u32::try_from(i).ok().map(PlpId)
    }

    /// The variable of that name.
    pub fn var_id(&self, name: &str) -> Option<VarId> {
        let i = *self.plan.var_index.get(name)?;
        u32::try_from(i).ok().map(VarId)
    }

    /// The current value of a variable.
    pub fn value(&self, var: VarId) -> Option<Value> {
        self.st.values.get(var.index()).copied()
    }

    /// How many runs of the PLP are open.
    pub fn running(&self, plp: PlpId) -> usize {
        self.st.running.get(plp.index()).map_or(0, |&n| n as usize)
    }

    /// How many violations all calls found so far.
    pub fn violations_so_far(&self) -> usize {
        self.total
    }

    /// A run of `plp` starts at `t` with these parameters (by name; the
    /// others keep their defaults). Returns what the start broke.
    pub fn start(&mut self, t: f64, plp: PlpId, params: &[(&str, Value)]) -> &[Violation] {
        self.out.clear();
        if plp.index() < self.plan.plps.len() {
            self.start_run(t, plp.index(), None, params.iter().map(|(n, v)| (*n, *v)));
        }
        &self.out
    }

    /// The run of `plp` ends at `t`. Returns what the end broke.
    pub fn end(&mut self, t: f64, plp: PlpId, outcome: &LoggedOutcome) -> &[Violation] {
        self.out.clear();
        if plp.index() < self.plan.plps.len() {
            self.end_run(t, plp.index(), None, outcome, None);
        }
        &self.out
    }

    /// The run of an observe PLP ends at `t` with the value it reported
    /// (checked against the output's type). Returns what the end broke.
    pub fn end_observed(
        &mut self,
        t: f64,
        plp: PlpId,
        outcome: &LoggedOutcome,
        observed: Value,
    ) -> &[Violation] {
        self.out.clear();
        if plp.index() < self.plan.plps.len() {
            self.end_run(t, plp.index(), None, outcome, Some(observed));
        }
        &self.out
    }

    /// A variable takes a new value at `t`. Returns the concurrency
    /// conditions of running PLPs it broke.
    pub fn set_var(&mut self, t: f64, var: VarId, value: Value) -> &[Violation] {
        self.out.clear();
        self.assign(t, var.index(), value);
        &self.out
    }

    /// One event of a log, by names: an unknown PLP, variable or parameter
    /// is an [`unknown_name`](ViolationKind::UnknownName) violation (and the
    /// rest of the event is still applied); the `vars` of a start or end are
    /// applied first, then the start or end, paired by PLP and `id`.
    ///
    /// ```
    /// use plp_logs::monitor::{Monitor, ViolationKind};
    /// use plp_logs::{Event, LoggedOutcome};
    ///
    /// let system = plp_core::reference::door_crossing()?;
    /// let mut m = Monitor::new(&system);
    /// let go = Event::start(0.0, "move_to").with_param("destination", 1).with_id("a");
    /// assert!(m.event(&go).is_empty());
    /// let done = Event::end(5.0, "move_to", LoggedOutcome::Success)
    ///     .with_id("a")
    ///     .with_var("robot_location", 1);
    /// assert!(m.event(&done).is_empty());
    /// let v = m.event(&Event::start(5.0, "open_dor"));
    /// assert_eq!(v[0].kind, ViolationKind::UnknownName);
    /// assert!(v[0].message.contains("did you mean `open_door`?"));
    /// # Ok::<(), plp_core::Diagnostics>(())
    /// ```
    pub fn event(&mut self, e: &Event) -> &[Violation] {
        self.out.clear();
        let t = e.t;
        match &e.kind {
            EventKind::Var { var, value } => self.assign_named(t, "", var, *value),
            EventKind::Start {
                plp,
                id,
                params,
                vars,
            } => {
                for (n, v) in vars {
                    self.assign_named(t, plp, n, *v);
                }
                match self.plan.plp_index.get(plp.as_str()).copied() {
                    Some(p) => self.start_run(
                        t,
                        p,
                        id.as_deref(),
                        params.iter().map(|(n, v)| (n.as_str(), *v)),
                    ),
                    None => self.unknown_plp(t, plp),
                }
            }
            EventKind::End {
                plp,
                id,
                outcome,
                observed,
                vars,
            } => {
                for (n, v) in vars {
                    self.assign_named(t, plp, n, *v);
                }
                match self.plan.plp_index.get(plp.as_str()).copied() {
                    Some(p) => self.end_run(t, p, id.as_deref(), outcome, *observed),
                    None => self.unknown_plp(t, plp),
                }
            }
        }
        &self.out
    }

    /// The log ends at `t`: reports every run still open that has already
    /// run longer than its runtimes allow (once per run; the runs stay
    /// open).
    pub fn finish(&mut self, t: f64) -> &[Violation] {
        self.out.clear();
        for p in 0..self.plan.plps.len() {
            for k in 0..self.st.open[p].len() {
                let r = self.st.open[p][k];
                self.check_overdue(t, r);
            }
        }
        &self.out
    }

    // ----- names -----

    fn unknown_plp(&mut self, t: f64, plp: &str) {
        let hint = plp_core::suggest::hint(
            plp,
            self.plan.plps.iter().map(|p| p.name),
            "it is not checked",
        );
        report(
            &mut self.out,
            &mut self.total,
            t,
            plp,
            ViolationKind::UnknownName,
            format!("the system has no PLP `{plp}`: {hint}"),
        );
    }

    fn assign_named(&mut self, t: f64, plp: &str, var: &str, value: Value) {
        match self.plan.var_index.get(var).copied() {
            Some(v) => self.assign(t, v, value),
            None => {
                let hint = plp_core::suggest::hint(
                    var,
                    self.plan.var_names.iter().copied(),
                    "its value is ignored",
                );
                report(
                    &mut self.out,
                    &mut self.total,
                    t,
                    plp,
                    ViolationKind::UnknownName,
                    format!("the system has no variable `{var}`: {hint}"),
                );
            }
        }
    }

    // ----- evaluation -----

    /// Evaluates condition `c` for a run with these parameters; an error is
    /// reported (once per condition) and gives `None`.
    fn eval(&mut self, t: f64, c: usize, params: &[Value]) -> Option<bool> {
        let cond = &self.plan.conds[c];
        let st = &self.st;
        let lookup = |name: &str| -> Option<Value> {
            let (_, slot) = cond.names.iter().find(|(n, _)| *n == name)?;
            st.slot_value(slot, params)
        };
        let err = match evaluate(&cond.expr, &lookup) {
            Ok(Value::Bool(b)) => return Some(b),
            Ok(Value::Num(d)) => EvalError::TypeMismatch(format!("it is the number {d}")),
            Err(e) => e,
        };
        self.eval_error(t, c, &err);
        None
    }

    fn eval_error(&mut self, t: f64, c: usize, err: &EvalError) {
        if std::mem::replace(&mut self.st.cond_reported[c], true) {
            return;
        }
        let cond = &self.plan.conds[c];
        let plp = self.plan.plps[cond.plp].name;
        let (kind, message) = match err {
            EvalError::UnknownName(n) => (
                ViolationKind::UnknownName,
                format!(
                    "the {} `{}` of `{plp}` reads `{n}`, which the system does not have; it is not checked",
                    cond.role.noun(),
                    cond.original
                ),
            ),
            other => (
                cond.role.error_kind(),
                format!(
                    "the {} `{}` of `{plp}` has no value: {other}",
                    cond.role.noun(),
                    cond.original
                ),
            ),
        };
        report(&mut self.out, &mut self.total, t, plp, kind, message);
    }

    /// The values of the names condition `c` reads, for a message.
    fn describe(&self, c: usize, params: &[Value]) -> String {
        let cond = &self.plan.conds[c];
        let mut s = String::new();
        for (n, slot) in cond.names.iter() {
            if let Slot::Const(_) = slot {
                continue;
            }
            if let Some(v) = self.st.slot_value(slot, params) {
                if !s.is_empty() {
                    s.push_str(", ");
                }
                let _ = write!(s, "{n} = {v}");
            }
        }
        s
    }

    /// The conditions of one of `p`'s conditional values (empty when it is
    /// fixed, `None` when the PLP has no such value or it is not checked).
    fn case_conds(&self, p: usize, which: Which) -> Option<&[usize]> {
        let pp = &self.plan.plps[p];
        let conds = match which {
            Which::Success => &pp.success.as_ref()?.conds,
            Which::Runtime => &pp.runtime.as_ref()?.conds,
            Which::FailureRuntime => &pp.failure_runtime.as_ref()?.conds,
            Which::Delay => &pp.delay.as_ref()?.conds,
        };
        Some(conds)
    }

    /// The first case of one of `p`'s conditional values whose condition
    /// holds.
    fn choose(&mut self, t: f64, p: usize, which: Which, params: &[Value]) -> Option<usize> {
        let n = self.case_conds(p, which)?.len();
        if n == 0 {
            return Some(0);
        }
        for k in 0..n {
            let c = self.case_conds(p, which)?[k];
            if self.eval(t, c, params) == Some(true) {
                return Some(k);
            }
        }
        None
    }

    // ----- runs -----

    fn take_slot(&mut self, p: usize) -> usize {
        if let Some(r) = self.st.free.pop() {
            self.st.runs[r].plp = p;
            return r;
        }
        self.st.runs.push(Run {
            plp: p,
            id: String::new(),
            has_id: false,
            t_start: 0.0,
            params: Vec::with_capacity(self.plan.max_params),
            success_case: None,
            runtime_case: None,
            failure_case: None,
            delay_case: None,
            reported: Vec::with_capacity(self.plan.max_items),
            overdue: false,
        });
        self.st.runs.len() - 1
    }

    /// The open run of `p` with this id.
    fn find_run(&self, p: usize, id: Option<&str>) -> Option<usize> {
        self.st.open[p].iter().position(|&r| {
            let run = &self.st.runs[r];
            match id {
                None => !run.has_id,
                Some(id) => run.has_id && run.id == id,
            }
        })
    }

    /// Removes the open run at position `pos` of `p`'s open runs and gives
    /// back what it holds.
    fn close(&mut self, p: usize, pos: usize) -> usize {
        let r = self.st.open[p].remove(pos);
        self.st.free.push(r);
        self.st.running[p] -= 1;
        self.st.total_running -= 1;
        for &(i, q) in &self.plan.plps[p].resources {
            self.st.used[i] = self.st.used[i].checked_sub(q).unwrap_or(Decimal::ZERO);
        }
        r
    }

    fn start_run<'a>(
        &mut self,
        t: f64,
        p: usize,
        id: Option<&str>,
        params: impl Iterator<Item = (&'a str, Value)>,
    ) {
        // A second start of a run that has not ended.
        if let Some(pos) = self.find_run(p, id) {
            let old = self.st.open[p][pos];
            let t0 = self.st.runs[old].t_start;
            self.close(p, pos);
            let name = self.plan.plps[p].name;
            let which = id.map_or(String::new(), |i| format!(" (id `{i}`)"));
            report(
                &mut self.out,
                &mut self.total,
                t,
                name,
                ViolationKind::UnknownOutcome,
                format!(
                    "`{name}`{which} starts again at t = {} while its run from t = {} has not ended; that run is dropped without an outcome",
                    num(t),
                    num(t0)
                ),
            );
        }
        let r = self.take_slot(p);
        {
            let pp = &self.plan.plps[p];
            let run = &mut self.st.runs[r];
            run.t_start = t;
            run.has_id = id.is_some();
            run.id.clear();
            if let Some(id) = id {
                run.id.push_str(id);
            }
            run.params.clear();
            run.params.extend(pp.params.iter().map(|(_, v)| *v));
            run.reported.clear();
            run.reported.resize(pp.items, false);
            run.overdue = false;
        }
        for (n, v) in params {
            match self.plan.plps[p].params.iter().position(|(q, _)| *q == n) {
                Some(k) => self.st.runs[r].params[k] = v,
                None => {
                    let pp = &self.plan.plps[p];
                    let hint = plp_core::suggest::hint(
                        n,
                        pp.params.iter().map(|(q, _)| *q),
                        "the value is ignored",
                    );
                    let name = pp.name;
                    report(
                        &mut self.out,
                        &mut self.total,
                        t,
                        name,
                        ViolationKind::UnknownName,
                        format!("`{name}` has no parameter `{n}`: {hint}"),
                    );
                }
            }
        }
        // The parameters move out of the slot while conditions read them
        // (the vector is put back, so its buffer is reused).
        let params = std::mem::take(&mut self.st.runs[r].params);
        self.check_preconditions(t, p, &params);
        let success_case = self.choose(t, p, Which::Success, &params);
        let runtime_case = self.choose(t, p, Which::Runtime, &params);
        let failure_case = self.choose(t, p, Which::FailureRuntime, &params);
        let delay_case = self.choose(t, p, Which::Delay, &params);
        {
            let run = &mut self.st.runs[r];
            run.success_case = success_case;
            run.runtime_case = runtime_case;
            run.failure_case = failure_case;
            run.delay_case = delay_case;
        }
        self.st.runs[r].params = params;
        // Running from now on.
        self.st.open[p].push(r);
        self.st.running[p] += 1;
        self.st.total_running += 1;
        self.take_resources(t, p);
        self.check_own_concurrency(t, p, r);
        self.check_others_on_start(t, p, r);
        self.recheck_status_readers(t, p);
    }

    fn check_preconditions(&mut self, t: f64, p: usize, params: &[Value]) {
        for k in 0..self.plan.plps[p].pre.len() {
            let c = self.plan.plps[p].pre[k];
            if self.eval(t, c, params) == Some(false) {
                let name = self.plan.plps[p].name;
                let values = self.describe(c, params);
                let with = if values.is_empty() {
                    String::new()
                } else {
                    format!(" ({values})")
                };
                report(
                    &mut self.out,
                    &mut self.total,
                    t,
                    name,
                    ViolationKind::Precondition,
                    format!(
                        "`{name}` starts at t = {} with its precondition `{}` false{with}",
                        num(t),
                        self.plan.conds[c].original
                    ),
                );
            }
        }
    }

    fn take_resources(&mut self, t: f64, p: usize) {
        for k in 0..self.plan.plps[p].resources.len() {
            let (i, q) = self.plan.plps[p].resources[k];
            let used = self.st.used[i].checked_add(q).unwrap_or(self.st.used[i]);
            self.st.used[i] = used;
            let cap = self.plan.capacity[i];
            if used > cap {
                let holders = self.holders(i);
                let name = self.plan.plps[p].name;
                let resource = self.plan.resource_names[i];
                report(
                    &mut self.out,
                    &mut self.total,
                    t,
                    name,
                    ViolationKind::Resource,
                    format!(
                        "`{name}` starts at t = {} and takes {q} of `{resource}`: running PLPs hold {used} of its capacity {cap} ({holders})",
                        num(t)
                    ),
                );
            }
        }
    }

    /// Who holds resource `i`, for a message.
    fn holders(&self, i: usize) -> String {
        let mut s = String::new();
        for (p, pp) in self.plan.plps.iter().enumerate() {
            let n = self.st.running[p];
            if n == 0 {
                continue;
            }
            for &(j, q) in &pp.resources {
                if j == i {
                    if !s.is_empty() {
                        s.push_str(", ");
                    }
                    let _ = write!(s, "`{}` {q}", pp.name);
                    if n > 1 {
                        let _ = write!(s, " × {n}");
                    }
                }
            }
        }
        s
    }

    /// Marks requirement `item` of run `r` reported; whether it was not yet.
    fn first_report(&mut self, r: usize, item: usize) -> bool {
        match self.st.runs[r].reported.get_mut(item) {
            Some(f) if !*f => {
                *f = true;
                true
            }
            _ => false,
        }
    }

    /// The other PLPs running, for a message.
    fn others_running(&self, p: usize) -> String {
        let mut s = String::new();
        for (q, &n) in self.st.running.iter().enumerate() {
            if q != p && n > 0 {
                if !s.is_empty() {
                    s.push_str(", ");
                }
                let _ = write!(s, "`{}`", self.plan.plps[q].name);
            }
        }
        s
    }

    /// A new run `r` of `p`: its own concurrency requirements.
    fn check_own_concurrency(&mut self, t: f64, p: usize, r: usize) {
        for k in 0..self.plan.plps[p].conc.len() {
            let c = self.plan.plps[p].conc[k];
            self.check_condition(t, p, r, c, k, true);
        }
        for k in 0..self.plan.plps[p].modules.len() {
            let m = &self.plan.plps[p].modules[k];
            let (parallel, item, other_name) = (m.parallel, m.item, m.name);
            let Some(q) = m.other else { continue };
            let others = self.st.running[q] as usize - usize::from(q == p);
            let broken = if parallel { others == 0 } else { others > 0 };
            if broken && self.first_report(r, item) {
                let name = self.plan.plps[p].name;
                let message = if parallel {
                    format!(
                        "`{name}` starts at t = {} while its parallel module `{other_name}` is not running",
                        num(t)
                    )
                } else {
                    format!(
                        "`{name}` starts at t = {} while its mutex module `{other_name}` is running",
                        num(t)
                    )
                };
                report(
                    &mut self.out,
                    &mut self.total,
                    t,
                    name,
                    ViolationKind::Concurrency,
                    message,
                );
            }
        }
        if let Some(item) = self.plan.plps[p].complete_mutex {
            let others = self.st.total_running - self.st.running[p] as usize;
            if others > 0 && self.first_report(r, item) {
                let name = self.plan.plps[p].name;
                let who = self.others_running(p);
                report(
                    &mut self.out,
                    &mut self.total,
                    t,
                    name,
                    ViolationKind::Concurrency,
                    format!(
                        "`{name}` (complete mutex) starts at t = {} while {who} running",
                        num(t),
                        who = with_verb(&who)
                    ),
                );
            }
        }
    }

    /// Concurrency condition `c` (requirement `k`) of run `r` of `p`, as
    /// the run starts or while it runs.
    fn check_condition(&mut self, t: f64, p: usize, r: usize, c: usize, k: usize, start: bool) {
        if self.st.runs[r].reported.get(k).copied().unwrap_or(true) {
            return;
        }
        let params = std::mem::take(&mut self.st.runs[r].params);
        if self.eval(t, c, &params) == Some(false) {
            self.st.runs[r].reported[k] = true;
            let name = self.plan.plps[p].name;
            let values = self.describe(c, &params);
            let with = if values.is_empty() {
                String::new()
            } else {
                format!(" ({values})")
            };
            let since = self.st.runs[r].t_start;
            let at = if start {
                format!("starts at t = {}", num(t))
            } else {
                format!("is running (since t = {}) at t = {}", num(since), num(t))
            };
            report(
                &mut self.out,
                &mut self.total,
                t,
                name,
                ViolationKind::Concurrency,
                format!(
                    "`{name}` {at} with its concurrency condition `{}` false{with}",
                    self.plan.conds[c].original
                ),
            );
        }
        self.st.runs[r].params = params;
    }

    /// Run `r` of `p` started: the requirements of other running PLPs that
    /// exclude it.
    fn check_others_on_start(&mut self, t: f64, p: usize, r: usize) {
        let pn = self.plan.plps[p].name;
        for k in 0..self.plan.mutex_dependents[p].len() {
            let (q, item) = self.plan.mutex_dependents[p][k];
            self.report_open_runs(t, q, item, Some(r), |qn, since| {
                format!(
                    "its mutex module `{pn}` starts at t = {} while `{qn}` is running (since t = {})",
                    num(t),
                    num(since)
                )
            });
        }
        for k in 0..self.plan.complete_mutex.len() {
            let q = self.plan.complete_mutex[k];
            if q == p {
                continue;
            }
            let Some(item) = self.plan.plps[q].complete_mutex else {
                continue;
            };
            self.report_open_runs(t, q, item, None, |qn, since| {
                format!(
                    "`{pn}` starts at t = {} while `{qn}` (complete mutex) is running (since t = {})",
                    num(t),
                    num(since)
                )
            });
        }
    }

    /// The outcome of `p` changed: concurrency conditions that read it.
    fn recheck_status_readers(&mut self, t: f64, p: usize) {
        for k in 0..self.plan.status_readers[p].len() {
            let (q, c, item) = self.plan.status_readers[p][k];
            for j in 0..self.st.open[q].len() {
                let rq = self.st.open[q][j];
                self.check_condition(t, q, rq, c, item, false);
            }
        }
    }

    fn assign(&mut self, t: f64, v: usize, value: Value) {
        let Some(slot) = self.st.values.get_mut(v) else {
            return;
        };
        if *slot == value {
            return;
        }
        *slot = value;
        for k in 0..self.plan.var_readers[v].len() {
            let (q, c, item) = self.plan.var_readers[v][k];
            for j in 0..self.st.open[q].len() {
                let rq = self.st.open[q][j];
                self.check_condition(t, q, rq, c, item, false);
            }
        }
    }

    fn end_run(
        &mut self,
        t: f64,
        p: usize,
        id: Option<&str>,
        outcome: &LoggedOutcome,
        observed: Option<Value>,
    ) {
        let name = self.plan.plps[p].name;
        let Some(pos) = self.find_run(p, id) else {
            let which = id.map_or(String::new(), |i| format!(" with id `{i}`"));
            let open = self.st.running[p];
            let note = if open > 0 {
                format!(
                    " ({open} run{} of it open with other ids)",
                    if open == 1 { " is" } else { "s are" }
                )
            } else {
                String::new()
            };
            report(
                &mut self.out,
                &mut self.total,
                t,
                name,
                ViolationKind::UnknownOutcome,
                format!(
                    "`{name}` ends at t = {} but no run of it{which} is running{note}",
                    num(t)
                ),
            );
            return;
        };
        let r = self.st.open[p][pos];
        // Which failure, if any (`None` for a success and an unknown mode).
        let code = match outcome {
            LoggedOutcome::Success => None,
            LoggedOutcome::Failure { mode: None } => Some(self.plan.plps[p].general),
            LoggedOutcome::Failure { mode: Some(m) } => {
                match self.plan.plps[p].failures.iter().position(|f| f == m) {
                    Some(c) => Some(c),
                    None => {
                        let pp = &self.plan.plps[p];
                        let hint =
                            plp_core::suggest::hint(m, pp.failures.iter().map(String::as_str), "");
                        let hint = if hint.is_empty() {
                            String::new()
                        } else {
                            format!("; {hint}")
                        };
                        report(
                            &mut self.out,
                            &mut self.total,
                            t,
                            name,
                            ViolationKind::UnknownOutcome,
                            format!(
                                "`{name}` fails at t = {} in the mode `{m}`, which it does not have (its failures: {}){hint}",
                                num(t),
                                pp.failures.join(", ")
                            ),
                        );
                        // A failure as outcomes go, but neither timed nor counted.
                        None
                    }
                }
            }
        };
        let success = outcome.is_success();
        if success {
            self.check_success_possible(t, p, r);
            if let Some(v) = observed {
                self.check_observed(t, p, v);
            }
            self.check_runtime(t, p, r, None);
            self.update_drift(t, p, r, true);
        } else if let Some(c) = code {
            self.check_runtime(t, p, r, Some(c));
            if self.plan.plps[p]
                .drawn_failure
                .get(c)
                .copied()
                .unwrap_or(false)
            {
                self.update_drift(t, p, r, false);
            }
        }
        self.close(p, pos);
        if self.st.running[p] == 0 {
            self.st.last[p] = match (success, code) {
                (true, _) => Last::Succeeded,
                (false, Some(c)) => Last::Failed(c),
                // An unknown mode: as the outcome `failed` reads it.
                (false, None) => Last::Failed(self.plan.plps[p].general),
            };
            self.check_parallel_dependents(t, p);
        }
        self.recheck_status_readers(t, p);
    }

    fn check_success_possible(&mut self, t: f64, p: usize, r: usize) {
        let pp = &self.plan.plps[p];
        let Some(cases) = &pp.success else { return };
        let name = pp.name;
        let message = match self.st.runs[r].success_case {
            None => format!(
                "`{name}` succeeds at t = {}, but no case of its success probability held when it started (t = {})",
                num(t),
                num(self.st.runs[r].t_start)
            ),
            Some(k) if cases.values.get(k).copied() == Some(0.0) => {
                let which = if cases.is_fixed() {
                    String::new()
                } else {
                    format!(
                        " in the case `{}` that held at its start",
                        self.plan.conds[cases.conds[k]].original
                    )
                };
                format!(
                    "`{name}` succeeds at t = {}, but its success probability is 0{which}",
                    num(t)
                )
            }
            Some(_) => return,
        };
        report(
            &mut self.out,
            &mut self.total,
            t,
            name,
            ViolationKind::UnknownOutcome,
            message,
        );
    }

    fn check_observed(&mut self, t: f64, p: usize, v: Value) {
        let pp = &self.plan.plps[p];
        if pp.kind != PlpKind::Observe {
            return;
        }
        let Some(ty) = &pp.output_ty else { return };
        if !ty.admits(&v) {
            let name = pp.name;
            let message = format!(
                "`{name}` observes {v} at t = {}, outside its output's type {ty}",
                num(t)
            );
            report(
                &mut self.out,
                &mut self.total,
                t,
                name,
                ViolationKind::UnknownOutcome,
                message,
            );
        }
    }

    /// The support that applies to run `r` for a success (`code` `None`)
    /// or failure `code`, with its description; `None` when unchecked.
    fn support(&self, p: usize, r: usize, code: Option<usize>) -> Option<(f64, f64, String)> {
        let pp = &self.plan.plps[p];
        let run = &self.st.runs[r];
        let runtime = pp.runtime.as_ref()?;
        let pick = |cases: &Cases<Support>, k: Option<usize>| -> Option<(Support, String)> {
            let k = k?;
            let s = cases.values.get(k)?.clone();
            let note = if cases.is_fixed() {
                String::new()
            } else {
                format!(" (case `{}`)", self.plan.conds[cases.conds[k]].original)
            };
            Some((s, note))
        };
        match code {
            None => {
                let (s, note) = pick(runtime, run.runtime_case)?;
                let mut lo = s.lo;
                let mut hi = s.hi;
                let mut text = format!("success runtime {}{note}", s.text);
                if let Some(delay) = &pp.delay {
                    let (d, dnote) = pick(delay, run.delay_case)?;
                    lo += d.lo;
                    hi += d.hi;
                    let _ = write!(text, " after its time until true {}{dnote}", d.text);
                }
                if pp.early_success {
                    lo = f64::NEG_INFINITY;
                }
                Some((lo, hi, text))
            }
            Some(c) => {
                if !pp.drawn_failure.get(c).copied().unwrap_or(false) {
                    return None;
                }
                let (s, note) = match &pp.failure_runtime {
                    Some(f) => pick(f, run.failure_case)?,
                    None => pick(runtime, run.runtime_case)?,
                };
                let what = if pp.failure_runtime.is_some() {
                    "failure runtime"
                } else {
                    "runtime (its failure runtime too)"
                };
                Some((s.lo, s.hi, format!("{what} {}{note}", s.text)))
            }
        }
    }

    fn check_runtime(&mut self, t: f64, p: usize, r: usize, code: Option<usize>) {
        let Some((lo, hi, text)) = self.support(p, r, code) else {
            return;
        };
        let d = t - self.st.runs[r].t_start;
        let name = self.plan.plps[p].name;
        let how = match code {
            None => String::from("succeeds"),
            Some(c) => format!("fails ({})", self.plan.plps[p].failures[c]),
        };
        if d > hi + slack(hi) {
            let message = format!(
                "`{name}` ran {} time units (t = {} to {}) and {how}; its {text} allows at most {}",
                num(d),
                num(self.st.runs[r].t_start),
                num(t),
                num(hi)
            );
            report(
                &mut self.out,
                &mut self.total,
                t,
                name,
                ViolationKind::RuntimeTooLong,
                message,
            );
        } else if d < lo - slack(lo) {
            let message = format!(
                "`{name}` ran {} time units (t = {} to {}) and {how}; its {text} allows at least {}",
                num(d),
                num(self.st.runs[r].t_start),
                num(t),
                num(lo)
            );
            report(
                &mut self.out,
                &mut self.total,
                t,
                name,
                ViolationKind::RuntimeTooShort,
                message,
            );
        }
    }

    fn check_overdue(&mut self, t: f64, r: usize) {
        let p = self.st.runs[r].plp;
        if self.st.runs[r].overdue {
            return;
        }
        let Some((_, hi_s, text)) = self.support(p, r, None) else {
            return;
        };
        let general = self.plan.plps[p].general;
        let (hi, text) = match self.support(p, r, Some(general)) {
            Some((_, hi_f, ftext)) if hi_f > hi_s => (hi_f, ftext),
            _ => (hi_s, text),
        };
        let d = t - self.st.runs[r].t_start;
        if d > hi + slack(hi) {
            self.st.runs[r].overdue = true;
            let name = self.plan.plps[p].name;
            let message = format!(
                "`{name}` has run {} time units (since t = {}) without ending when the log ends at t = {}; its {text} allows at most {}",
                num(d),
                num(self.st.runs[r].t_start),
                num(t),
                num(hi)
            );
            report(
                &mut self.out,
                &mut self.total,
                t,
                name,
                ViolationKind::RuntimeTooLong,
                message,
            );
        }
    }

    fn update_drift(&mut self, t: f64, p: usize, r: usize, success: bool) {
        let pp = &self.plan.plps[p];
        let Some(cases) = &pp.success else { return };
        let Some(k) = self.st.runs[r].success_case else {
            return;
        };
        let i = pp.drift_base + k;
        let Some(test) = self.drift.get_mut(i) else {
            return;
        };
        let Some(found) = test.update(success) else {
            return;
        };
        let (p0, p1) = (test.p0, test.p1);
        let name = pp.name;
        let case = if cases.is_fixed() {
            String::new()
        } else {
            format!(
                " in the case `{}`",
                self.plan.conds[cases.conds[k]].original
            )
        };
        let message = format!(
            "`{name}` succeeded {} of its last {} runs{case}; declared {}: the success probability is below {} (SPRT, α = {} over the whole log; test {} since the last report, at α = {})",
            found.successes,
            found.runs,
            num(p0),
            num(p1),
            num(self.alpha),
            found.test,
            sig(found.alpha_k)
        );
        report(
            &mut self.out,
            &mut self.total,
            t,
            name,
            ViolationKind::Drift,
            message,
        );
    }

    /// The last run of `p` ended: PLPs that need it `parallel`.
    fn check_parallel_dependents(&mut self, t: f64, p: usize) {
        let pn = self.plan.plps[p].name;
        for k in 0..self.plan.parallel_dependents[p].len() {
            let (q, item) = self.plan.parallel_dependents[p][k];
            self.report_open_runs(t, q, item, None, |qn, since| {
                format!(
                    "its parallel module `{pn}` ends at t = {} while `{qn}` is running (since t = {})",
                    num(t),
                    num(since)
                )
            });
        }
    }

    /// A `concurrency` violation of requirement `item` for every open run
    /// of `q` (but `skip`) not yet reported for it; `message` is given
    /// `q`'s name and the run's start.
    fn report_open_runs(
        &mut self,
        t: f64,
        q: usize,
        item: usize,
        skip: Option<usize>,
        message: impl Fn(&str, f64) -> String,
    ) {
        let qn = self.plan.plps[q].name;
        for j in 0..self.st.open[q].len() {
            let rq = self.st.open[q][j];
            if Some(rq) == skip || !self.first_report(rq, item) {
                continue;
            }
            let since = self.st.runs[rq].t_start;
            report(
                &mut self.out,
                &mut self.total,
                t,
                qn,
                ViolationKind::Concurrency,
                message(qn, since),
            );
        }
    }
}

/// `` `a` is `` or `` `a`, `b` are ``.
fn with_verb(names: &str) -> String {
    if names.contains(", ") {
        format!("{names} are")
    } else {
        format!("{names} is")
    }
}

/// A small probability with three significant digits.
fn sig(x: f64) -> String {
    if x <= 0.0 || !x.is_finite() {
        return num(x);
    }
    let digits = (2 - x.log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_short() {
        assert_eq!(num(2.5999999999999996), "2.6");
        assert_eq!(num(7.0), "7");
        assert_eq!(num(-0.0), "0");
        assert_eq!(sig(0.030396355), "0.0304");
        assert_eq!(sig(0.05), "0.05");
    }
}
