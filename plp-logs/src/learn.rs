//! Learning PLP numbers from runs: what `plp learn` prints.
//!
//! Per PLP of the log, from its runs ([`crate::runs`]):
//!
//! - the success probability and each failure mode's probability, with
//!   exact Clopper–Pearson intervals at the confidence `C` ([`interval`]);
//!   a failure without a mode counts as the `general` failure;
//! - for observe PLPs (with a system), the probability of failing to
//!   observe and, when the log carries the variables the ground truth reads
//!   (in `vars` of the end, or earlier `var` events), the probability that an
//!   observation is correct;
//! - the runtime given success and given failure: the maximum-likelihood
//!   fit of every family ([`fit`]), the family with the smallest AIC, and the
//!   Kolmogorov–Smirnov statistic and p-value of that fit ([`ks`]); the
//!   failure runtime is fitted to the failures in a mode, general failures
//!   and failures to observe (not to failures that end a run at any moment:
//!   a false precondition, a concurrency or resource failure, a termination);
//! - with `by`, the same numbers per value of a parameter or variable at the
//!   start (what `success(if NAME == v => p, …)` writes).
//!
//! With a system, each number is compared with what the PLP declares: a
//! declared probability outside its interval, or a declared runtime that the
//! KS test rejects at level `1 − C`, becomes a [`Flag`] with both values.
//! Conditional probabilities are compared case by case (the case that held
//! at each run's start, judged from the parameters and the variables the
//! log has reported, else their initial values). With a prior weight `K`,
//! the declared success probability is a Beta prior worth `K` runs and the
//! posterior mean and credible interval are reported too.
//!
//! ```
//! use plp_logs::learn::{LearnOptions, Learner};
//! use plp_logs::{Event, LoggedOutcome};
//! let mut l = Learner::new(None, LearnOptions::default())?;
//! for i in 0..10 {
//!     let t = f64::from(i) * 10.0;
//!     l.push(Event::start(t, "open_door"), 2 * i as u64 + 1)?;
//!     let outcome = if i < 8 { LoggedOutcome::Success } else { LoggedOutcome::failure("stuck") };
//!     l.push(Event::end(t + 2.0 + f64::from(i) / 10.0, "open_door", outcome), 2 * i as u64 + 2)?;
//! }
//! let learned = l.finish();
//! let door = &learned.plps[0];
//! assert_eq!((door.runs, door.success.estimate), (10, 0.8));
//! assert!(door.success.lower < 0.5 && door.success.upper > 0.97);
//! assert_eq!(door.failure_modes[0].name, "stuck");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::borrow::Cow;

use plp_core::expr::Expr;
use plp_core::expr::eval::evaluate;
use plp_core::hash::HashMap;
use plp_core::model::{Distribution, Given, Plp, PlpBody, PlpKind, System, VarType};
use plp_core::suggest;
use plp_core::{Code, Diagnostic, Diagnostics};
use serde::Serialize;
use serde_json::json;

use crate::event::{Event, EventKind, LoggedOutcome, Value};
use crate::fit::{self, Family, Fit};
use crate::interval::{self, Interval};
use crate::ks;
use crate::runs::{Pairer, Run};

/// How to learn.
#[derive(Debug, Clone, PartialEq)]
pub struct LearnOptions {
    /// The confidence of the intervals, in (0, 1); the KS tests reject at `1 − confidence`.
    pub confidence: f64,
    /// Split the numbers by this parameter or variable's value at the start.
    pub by: Option<String>,
    /// Treat the declared success probability as a Beta prior worth this many runs.
    pub prior_weight: Option<f64>,
}

impl Default for LearnOptions {
    fn default() -> LearnOptions {
        LearnOptions {
            confidence: 0.95,
            by: None,
            prior_weight: None,
        }
    }
}

impl LearnOptions {
    /// Checks the options.
    ///
    /// # Errors
    /// `PLP0907` for a confidence outside (0, 1) or a negative or non-finite prior weight.
    pub fn check(&self) -> Result<(), Diagnostic> {
        if !(self.confidence > 0.0 && self.confidence < 1.0) {
            let mut d = Diagnostic::error(
                Code::LogOption,
                format!(
                    "--confidence is {}; it must lie strictly between 0 and 1",
                    self.confidence
                ),
            );
            if self.confidence > 1.0 && self.confidence < 100.0 {
                d = d.with_help(format!(
                    "for {} % write {}",
                    self.confidence,
                    self.confidence / 100.0
                ));
            }
            return Err(d);
        }
        if let Some(k) = self.prior_weight
            && !(k.is_finite() && k >= 0.0)
        {
            return Err(Diagnostic::error(
                Code::LogOption,
                format!("--prior-weight is {k}; it must be a finite number of runs, 0 or more"),
            ));
        }
        Ok(())
    }
}

/// What was learned from a log.
#[derive(Debug, Clone, Serialize)]
pub struct Learned {
    /// Per PLP, in the order the log first mentions them.
    pub plps: Vec<LearnedPlp>,
    /// Records read ([`learn`] counts the events it is given; a caller that
    /// feeds a [`Learner`] sets it from the reader's summary).
    pub records: u64,
    /// Records skipped as bad (set by the caller).
    pub skipped: u64,
    /// The confidence of the intervals.
    pub confidence: f64,
    /// Warnings: runs left open, too few runs to fit, …
    #[serde(skip)]
    pub warnings: Diagnostics,
}

impl Learned {
    /// The PLP of that name.
    pub fn plp(&self, name: &str) -> Option<&LearnedPlp> {
        self.plps.iter().find(|p| p.name == name)
    }

    /// Every flag of every PLP, with its PLP.
    pub fn flags(&self) -> impl Iterator<Item = (&str, &Flag)> {
        self.plps
            .iter()
            .flat_map(|p| p.flags.iter().map(move |f| (p.name.as_str(), f)))
    }
}

/// The numbers learned for one PLP.
#[derive(Debug, Clone, Serialize)]
pub struct LearnedPlp {
    /// The PLP.
    pub name: String,
    /// Its kind: declared by the system, else `observe` when the log reports
    /// observed values, else `achieve`.
    pub kind: PlpKind,
    /// Completed runs.
    pub runs: u64,
    /// Successful runs.
    pub successes: u64,
    /// The success probability.
    pub success: Interval,
    /// The posterior of the success probability (with a prior weight and a
    /// declared, unconditional success probability).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub posterior: Option<Interval>,
    /// Each failure mode's probability (declared modes first, then the
    /// others in the order the log shows them; `general` for failures
    /// without a mode).
    pub failure_modes: Vec<ModeEstimate>,
    /// An observe PLP's numbers.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub observation: Option<ObservationEstimate>,
    /// The runtime of successful runs.
    pub runtime: Option<RuntimeFit>,
    /// The runtime of failed runs.
    pub failure_runtime: Option<RuntimeFit>,
    /// The declared conditional success probability, case by case.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub cases: Vec<CaseEstimate>,
    /// The numbers per value of the `by` parameter or variable.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub by: Option<ByGroups>,
    /// Declared numbers the log contradicts.
    pub flags: Vec<Flag>,
}

/// A failure mode's probability.
#[derive(Debug, Clone, Serialize)]
pub struct ModeEstimate {
    /// The mode (`general`: a failure without a mode).
    pub name: String,
    /// Runs that ended in it.
    pub count: u64,
    /// Its probability.
    #[serde(flatten)]
    pub probability: Interval,
}

/// An observe PLP's numbers.
#[derive(Debug, Clone, Serialize)]
pub struct ObservationEstimate {
    /// The probability of failing to observe.
    pub failure_to_observe: Interval,
    /// The probability that an observation is correct, among the
    /// observations whose ground truth the log carries.
    pub correct: Option<Interval>,
    /// Observations compared with their ground truth.
    pub judged: u64,
    /// How many of them were correct.
    pub judged_correct: u64,
}

/// A fitted runtime distribution.
#[derive(Debug, Clone, Serialize)]
pub struct RuntimeFit {
    /// The family with the smallest AIC.
    pub family: Family,
    /// Its parameters (`value`; `lo`, `hi`; `rate`; `mean`, `sd`; `shape`, `scale`; `mu`, `sigma`).
    pub params: serde_json::Map<String, serde_json::Value>,
    /// The Kolmogorov–Smirnov statistic of the chosen fit.
    pub ks_statistic: f64,
    /// Its p-value (conservative: the parameters come from the same data).
    pub ks_p: f64,
    /// The durations fitted.
    pub samples: u64,
    /// Every family that fits, with its AIC.
    pub fits: Vec<Fit>,
    #[serde(skip)]
    best: Fit,
}

impl RuntimeFit {
    /// The chosen fit as a model distribution (parameters to 6 significant digits).
    pub fn distribution(&self) -> Distribution {
        self.best.distribution()
    }

    /// The chosen fit.
    pub fn best(&self) -> &Fit {
        &self.best
    }
}

/// One case of a declared conditional success probability.
#[derive(Debug, Clone, Serialize)]
pub struct CaseEstimate {
    /// The case's position among the declared cases.
    pub index: usize,
    /// The case's condition, as written.
    pub condition: String,
    /// The declared probability.
    pub declared: f64,
    /// Runs that started while it was the first case to hold.
    pub runs: u64,
    /// How many of them succeeded.
    pub successes: u64,
    /// The success probability of those runs.
    pub success: Interval,
}

/// The numbers per value of a parameter or variable.
#[derive(Debug, Clone, Serialize)]
pub struct ByGroups {
    /// The parameter or variable.
    pub name: String,
    /// One group per value seen at a start, in increasing order; runs that
    /// did not carry the value are in a group whose `value` is `null`.
    pub groups: Vec<Group>,
}

/// The numbers of the runs that started with one value.
#[derive(Debug, Clone, Serialize)]
pub struct Group {
    /// The value.
    pub value: Option<Value>,
    /// Completed runs.
    pub runs: u64,
    /// The success probability.
    pub success: Interval,
    /// Each failure mode's probability.
    pub failure_modes: Vec<ModeEstimate>,
    /// The runtime of successful runs.
    pub runtime: Option<RuntimeFit>,
    /// The runtime of failed runs.
    pub failure_runtime: Option<RuntimeFit>,
}

/// A declared number the log contradicts.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Flag {
    /// What is contradicted (`success`, `failure_modes.stuck`, `runtime_success`, …).
    pub field: String,
    /// The declared value (a probability, or a distribution as written).
    pub declared: serde_json::Value,
    /// What the log shows (the estimate and its interval, or the fitted distribution).
    pub observed: serde_json::Value,
    /// Both, in a sentence.
    pub message: String,
}

/// The outcome tallies of a set of runs.
#[derive(Debug, Clone, Default)]
struct Tally {
    runs: u64,
    successes: u64,
    /// Failure counts by mode, in first-seen order.
    modes: Vec<(String, u64)>,
    success_times: Vec<f64>,
    failure_times: Vec<f64>,
}

impl Tally {
    fn add(&mut self, run: &Run) {
        self.runs += 1;
        let d = run.duration();
        match &run.outcome {
            LoggedOutcome::Success => {
                self.successes += 1;
                self.success_times.push(d);
            }
            LoggedOutcome::Failure { mode } => {
                let name = mode.as_deref().unwrap_or("general");
                match self.modes.iter_mut().find(|(m, _)| m == name) {
                    Some((_, c)) => *c += 1,
                    None => self.modes.push((name.to_string(), 1)),
                }
                if follows_failure_runtime(name) {
                    self.failure_times.push(d);
                }
            }
        }
    }
}

/// Whether a run that failed this way lasted its failure runtime: a
/// failure mode, the general failure, an observe PLP's failure to observe.
/// The other failures (a false precondition, a concurrency or resource
/// failure, a termination, a maintained condition lost) end a run at any
/// moment, so their durations say nothing about the failure runtime.
fn follows_failure_runtime(failure: &str) -> bool {
    matches!(failure, "general" | "observe") || !plp_core::model::is_reserved_failure_name(failure)
}

/// What is known about one PLP while the log is read.
#[derive(Debug, Default)]
struct Acc {
    name: String,
    all: Tally,
    /// Per declared success case (index into the cases).
    cases: Vec<Tally>,
    /// Per `by` value (`None`: not carried).
    groups: Vec<(Option<Value>, Tally)>,
    observed: u64,
    failed_to_observe: u64,
    judged: u64,
    correct: u64,
    saw_observed: bool,
}

/// Learns from events one at a time (see the [module](self) docs).
#[derive(Debug)]
pub struct Learner<'s> {
    system: Option<&'s System>,
    opts: LearnOptions,
    pairer: Pairer,
    index: HashMap<String, usize>,
    accs: Vec<Acc>,
    by_seen: bool,
}

impl<'s> Learner<'s> {
    /// A learner, for a log of this system (or of any PLPs, without one).
    ///
    /// # Errors
    /// `PLP0907` for impossible options.
    pub fn new(system: Option<&'s System>, opts: LearnOptions) -> Result<Learner<'s>, Diagnostic> {
        opts.check()?;
        let mut tracked: Vec<String> = Vec::new();
        if let Some(s) = system {
            let mut add = |e: &Expr| {
                for n in e.names() {
                    if s.variable(n).is_some() && !tracked.iter().any(|t| t == n) {
                        tracked.push(n.to_string());
                    }
                }
            };
            for p in &s.plps {
                if let Some(g) = declared_success(p) {
                    g.conditions().for_each(&mut add);
                }
                if let PlpBody::Observe(o) = &p.body
                    && let Some(truth) = &o.ground_truth
                {
                    add(truth);
                }
            }
        }
        if let Some(by) = &opts.by
            && !tracked.contains(by)
        {
            tracked.push(by.clone());
        }
        let pairer = Pairer::new(tracked);
        Ok(Learner {
            system,
            opts,
            pairer,
            index: HashMap::default(),
            accs: Vec::new(),
            by_seen: false,
        })
    }

    /// Takes the next event of the log, with its record number.
    ///
    /// # Errors
    /// `PLP0905` for a PLP, parameter, variable or failure mode the system
    /// does not have; `PLP0906` for an end without a start or a second start
    /// of a running run. A rejected event changes nothing (a caller that
    /// skips bad records goes on with the next).
    pub fn push(&mut self, event: Event, record: u64) -> Result<(), Diagnostic> {
        if let Some(s) = self.system {
            check_names(s, &event, record)?;
        }
        let Some(run) = self
            .pairer
            .push(event, record)
            .map_err(|d| at_record(d, record))?
        else {
            return Ok(());
        };
        let i = match self.index.get(run.plp.as_str()) {
            Some(&i) => i,
            None => {
                self.index.insert(run.plp.clone(), self.accs.len());
                self.accs.push(Acc {
                    name: run.plp.clone(),
                    ..Acc::default()
                });
                self.accs.len() - 1
            }
        };
        let declared = self.system.and_then(|s| s.plp(&run.plp));
        let case = declared.and_then(|p| self.case_at_start(p, &run));
        let by = self.opts.by.as_deref().and_then(|b| self.by_value(b, &run));
        self.by_seen |= by.is_some();
        let truth = declared.and_then(|p| self.ground_truth(p, &run));
        let acc = &mut self.accs[i];
        acc.all.add(&run);
        if let Some((k, n)) = case {
            if acc.cases.len() < n {
                acc.cases.resize_with(n, Tally::default);
            }
            acc.cases[k].add(&run);
        }
        if self.opts.by.is_some() {
            match acc.groups.iter_mut().find(|(v, _)| *v == by) {
                Some((_, t)) => t.add(&run),
                None => {
                    let mut t = Tally::default();
                    t.add(&run);
                    acc.groups.push((by, t));
                }
            }
        }
        if run.observed.is_some() {
            acc.saw_observed = true;
        }
        match (&run.outcome, run.observed) {
            (LoggedOutcome::Success, observed) => {
                acc.observed += 1;
                if let (Some(seen), Some(truth)) = (observed, truth) {
                    acc.judged += 1;
                    acc.correct += u64::from(same_value(seen, truth));
                }
            }
            (LoggedOutcome::Failure { .. }, _) => acc.failed_to_observe += 1,
        }
        Ok(())
    }

    /// The value of `name` at the run's start: a parameter, else a tracked variable.
    fn by_value(&self, name: &str, run: &Run) -> Option<Value> {
        run.param(name).or_else(|| {
            let i = self.pairer.tracked().iter().position(|t| t == name)?;
            run.at_start.get(i).copied().flatten()
        })
    }

    /// The index of the declared success case that held at the run's
    /// start, and the number of cases; `None` when the probability is
    /// unconditional or no case can be judged.
    fn case_at_start(&self, plp: &Plp, run: &Run) -> Option<(usize, usize)> {
        let success = declared_success(plp)?;
        let Given::Cases(cases) = success.as_ref() else {
            return None;
        };
        let lookup = |n: &str| self.lookup(plp, run, &run.at_start, n);
        let k = cases
            .iter()
            .position(|c| matches!(evaluate(&c.when, &lookup), Ok(Value::Bool(true))))?;
        Some((k, cases.len()))
    }

    /// An observe PLP's ground truth at the run's end.
    fn ground_truth(&self, plp: &Plp, run: &Run) -> Option<Value> {
        let PlpBody::Observe(o) = &plp.body else {
            return None;
        };
        let truth = o.ground_truth.as_ref()?;
        let tracked = self.pairer.tracked();
        // Judged only when the log itself reported every variable the
        // ground truth reads (an initial value is not evidence).
        let reported = truth.names().iter().all(|n| {
            plp.parameter(n).is_some()
                || match tracked.iter().position(|t| t == n) {
                    Some(i) => run.at_end.get(i).copied().flatten().is_some(),
                    None => self.system.is_some_and(|s| s.constant(n).is_some()),
                }
        });
        if !reported {
            return None;
        }
        evaluate(truth, &|n: &str| self.lookup(plp, run, &run.at_end, n)).ok()
    }

    /// A name in a PLP's expression: its parameter (as started, else its
    /// default or its type's lowest value), a variable (as the log last
    /// reported it, else its initial value), a constant.
    fn lookup(&self, plp: &Plp, run: &Run, state: &[Option<Value>], name: &str) -> Option<Value> {
        if let Some(p) = plp.parameter(name) {
            return run.param(name).or(p.default).or(Some(lowest(&p.ty)));
        }
        let system = self.system?;
        if let Some(i) = self.pairer.tracked().iter().position(|t| t == name)
            && let Some(v) = state.get(i).copied().flatten()
        {
            return Some(v);
        }
        if let Some(v) = system.variable(name) {
            return Some(v.initial);
        }
        system.constant(name).map(|c| c.value)
    }

    /// The numbers learned, once the log has been read.
    pub fn finish(self) -> Learned {
        let mut warnings = self.pairer.finish();
        let conf = self.opts.confidence;
        if let Some(by) = &self.opts.by
            && !self.by_seen
            && !self.accs.is_empty()
        {
            warnings.push(
                Diagnostic::warning(
                    Code::LogOption,
                    format!("no run carries `{by}` at its start (as a parameter or a variable): nothing is split by it"),
                ),
            );
        }
        let plps = self
            .accs
            .iter()
            .map(|acc| {
                let declared = self.system.and_then(|s| s.plp(&acc.name));
                summarise(acc, declared, &self.opts, &mut warnings)
            })
            .collect();
        Learned {
            plps,
            records: 0,
            skipped: 0,
            confidence: conf,
            warnings,
        }
    }
}

/// Learns from a whole log (events with their record numbers); `records`
/// counts the events, `skipped` stays 0 (the reader's to say).
///
/// # Errors
/// The first rejected event's diagnostic (see [`Learner::push`]), or bad options.
pub fn learn(
    events: impl IntoIterator<Item = (Event, u64)>,
    system: Option<&System>,
    opts: LearnOptions,
) -> Result<Learned, Diagnostics> {
    let mut l = Learner::new(system, opts)?;
    let mut records = 0;
    for (e, n) in events {
        l.push(e, n)?;
        records += 1;
    }
    let mut learned = l.finish();
    learned.records = records;
    Ok(learned)
}

fn at_record(d: Diagnostic, record: u64) -> Diagnostic {
    let message = format!("record {record}: {}", d.message);
    Diagnostic { message, ..d }
}

/// `PLP0905` for names the system does not have.
fn check_names(s: &System, e: &Event, record: u64) -> Result<(), Diagnostic> {
    let unknown = |what: &str, name: &str, candidates: Vec<&str>| {
        Diagnostic::error(
            Code::LogUnknownName,
            format!("record {record}: the system has no {what} `{name}`"),
        )
        .with_help(suggest::hint(
            name,
            candidates,
            "log the names the system uses, or learn without a system",
        ))
    };
    let var_names = || {
        s.variables
            .iter()
            .map(|v| v.name.as_str())
            .collect::<Vec<_>>()
    };
    let check_vars = |vars: &[(String, Value)]| -> Result<(), Diagnostic> {
        for (k, _) in vars {
            if s.variable(k).is_none() {
                return Err(unknown("variable", k, var_names()));
            }
        }
        Ok(())
    };
    match &e.kind {
        EventKind::Var { var, .. } => {
            if s.variable(var).is_none() {
                return Err(unknown("variable", var, var_names()));
            }
        }
        EventKind::Start {
            plp, params, vars, ..
        } => {
            let p = s.plp(plp).ok_or_else(|| {
                unknown("PLP", plp, s.plps.iter().map(|p| p.name.as_str()).collect())
            })?;
            for (k, _) in params {
                if p.parameter(k).is_none() {
                    let names = p.parameters.iter().map(|q| q.name.as_str()).collect();
                    return Err(unknown(&format!("parameter of `{plp}` named"), k, names));
                }
            }
            check_vars(vars)?;
        }
        EventKind::End {
            plp, outcome, vars, ..
        } => {
            let p = s.plp(plp).ok_or_else(|| {
                unknown("PLP", plp, s.plps.iter().map(|p| p.name.as_str()).collect())
            })?;
            if let LoggedOutcome::Failure { mode: Some(m) } = outcome {
                let names = p.failure_names();
                if !names.iter().any(|n| n == m) {
                    let refs = names.iter().map(String::as_str).collect();
                    return Err(unknown(&format!("failure of `{plp}` named"), m, refs));
                }
            }
            check_vars(vars)?;
        }
    }
    Ok(())
}

/// The success probability a PLP declares (an observe PLP's is one minus
/// its failure to observe), as `f64`s.
fn declared_success(plp: &Plp) -> Option<Cow<'_, Given<plp_core::Decimal>>> {
    Some(match &plp.body {
        PlpBody::Achieve(a) => Cow::Borrowed(&a.success),
        PlpBody::Maintain(m) => Cow::Borrowed(&m.success),
        PlpBody::Observe(o) => {
            Cow::Owned(o.failure_to_observe.map(|p| plp_core::Decimal::ONE - *p))
        }
        PlpBody::Detect(d) => Cow::Borrowed(&d.true_positive),
    })
}

fn lowest(ty: &VarType) -> Value {
    match ty {
        VarType::Bool => Value::Bool(false),
        VarType::Int { lo, .. } => Value::from(*lo),
        VarType::Real { lo, .. } => Value::Num(*lo),
    }
}

fn same_value(a: Value, b: Value) -> bool {
    match (a, b) {
        (Value::Num(x), Value::Num(y)) => x == y,
        (Value::Bool(x), Value::Bool(y)) => x == y,
        (Value::Bool(x), Value::Num(y)) | (Value::Num(y), Value::Bool(x)) => {
            y == plp_core::Decimal::from(i32::from(x))
        }
    }
}

fn summarise(
    acc: &Acc,
    declared: Option<&Plp>,
    opts: &LearnOptions,
    warnings: &mut Diagnostics,
) -> LearnedPlp {
    let conf = opts.confidence;
    let t = &acc.all;
    let kind = declared.map(Plp::kind).unwrap_or(if acc.saw_observed {
        PlpKind::Observe
    } else {
        PlpKind::Achieve
    });
    let declared_modes: Vec<&str> = declared
        .map(|p| p.failure_modes().iter().map(|m| m.name.as_str()).collect())
        .unwrap_or_default();
    let success = interval::clopper_pearson(t.successes, t.runs, conf);
    let failure_modes = mode_estimates(t, &declared_modes, conf);
    let runtime = runtime_fit(&acc.name, "successful", &t.success_times, warnings);
    let failure_runtime = if t.runs > t.successes {
        runtime_fit(&acc.name, "failed", &t.failure_times, warnings)
    } else {
        None
    };
    let mut out = LearnedPlp {
        name: acc.name.clone(),
        kind,
        runs: t.runs,
        successes: t.successes,
        success,
        posterior: None,
        failure_modes,
        observation: None,
        runtime,
        failure_runtime,
        cases: Vec::new(),
        by: None,
        flags: Vec::new(),
    };
    if kind == PlpKind::Observe {
        out.observation = Some(ObservationEstimate {
            failure_to_observe: interval::clopper_pearson(acc.failed_to_observe, t.runs, conf),
            correct: (acc.judged > 0)
                .then(|| interval::clopper_pearson(acc.correct, acc.judged, conf)),
            judged: acc.judged,
            judged_correct: acc.correct,
        });
    }
    if opts.by.is_some() {
        let mut groups: Vec<&(Option<Value>, Tally)> = acc.groups.iter().collect();
        groups.sort_by(|a, b| order_values(a.0, b.0));
        out.by = Some(ByGroups {
            name: opts.by.clone().unwrap_or_default(),
            groups: groups
                .into_iter()
                .map(|(v, g)| Group {
                    value: *v,
                    runs: g.runs,
                    success: interval::clopper_pearson(g.successes, g.runs, conf),
                    failure_modes: mode_estimates(g, &declared_modes, conf),
                    runtime: runtime_fit(
                        &acc.name,
                        "successful",
                        &g.success_times,
                        &mut Diagnostics::new(),
                    ),
                    failure_runtime: runtime_fit(
                        &acc.name,
                        "failed",
                        &g.failure_times,
                        &mut Diagnostics::new(),
                    ),
                })
                .collect(),
        });
    }
    if let Some(p) = declared {
        compare(&mut out, acc, p, opts);
    }
    out
}

fn order_values(a: Option<Value>, b: Option<Value>) -> std::cmp::Ordering {
    let key = |v: Option<Value>| match v {
        None => (2, plp_core::Decimal::ZERO),
        Some(Value::Bool(b)) => (0, plp_core::Decimal::from(i32::from(b))),
        Some(Value::Num(d)) => (1, d),
    };
    key(a).cmp(&key(b))
}

fn mode_estimates(t: &Tally, declared: &[&str], conf: f64) -> Vec<ModeEstimate> {
    let mut names: Vec<&str> = declared.to_vec();
    for (m, _) in &t.modes {
        if !names.contains(&m.as_str()) {
            names.push(m);
        }
    }
    names
        .into_iter()
        .map(|name| {
            let count = t
                .modes
                .iter()
                .find(|(m, _)| m == name)
                .map_or(0, |(_, c)| *c);
            ModeEstimate {
                name: name.to_string(),
                count,
                probability: interval::clopper_pearson(count, t.runs, conf),
            }
        })
        .collect()
}

fn runtime_fit(
    plp: &str,
    which: &str,
    times: &[f64],
    warnings: &mut Diagnostics,
) -> Option<RuntimeFit> {
    if times.is_empty() {
        return None;
    }
    let Some(best) = fit::best_fit(times) else {
        warnings.push(Diagnostic::warning(
            Code::TooFewRuns,
            format!(
                "`{plp}` has {} {which} run{}: no {} runtime is fitted",
                times.len(),
                if times.len() == 1 { "" } else { "s" },
                if which == "failed" {
                    "failure"
                } else {
                    "success"
                }
            ),
        ));
        return None;
    };
    let test = ks::ks_test(times, |x| best.cdf(x));
    Some(RuntimeFit {
        family: best.family,
        params: best
            .params
            .iter()
            .map(|(k, v)| ((*k).to_string(), json!(v)))
            .collect(),
        ks_statistic: test.statistic,
        ks_p: test.p_value,
        samples: times.len() as u64,
        fits: fit::fit_all(times),
        best,
    })
}

/// Flags the declared numbers the log contradicts.
fn compare(out: &mut LearnedPlp, acc: &Acc, p: &Plp, opts: &LearnOptions) {
    let conf = opts.confidence;
    let mut flags = Vec::new();
    let mut prob = |field: String, declared: f64, observed: &Interval, what: &str| {
        if observed.estimate.is_nan() || observed.contains(declared) {
            return;
        }
        flags.push(Flag {
            message: format!(
                "`{}` declares {what} {declared}; the log shows {:.4} ({:.4}–{:.4} at {} % confidence)",
                out.name,
                observed.estimate,
                observed.lower,
                observed.upper,
                conf * 100.0
            ),
            field,
            declared: json!(declared),
            observed: json!({"estimate": observed.estimate, "lower": observed.lower, "upper": observed.upper}),
        });
    };
    match declared_success(p).as_deref() {
        Some(Given::Always(d)) => {
            let d = d.to_f64();
            if p.kind() != PlpKind::Observe {
                prob(
                    "success".into(),
                    d,
                    &out.success,
                    "a success probability of",
                );
            }
            if let Some(k) = opts.prior_weight {
                out.posterior = Some(interval::beta_posterior(
                    out.successes,
                    out.runs,
                    d,
                    k,
                    conf,
                ));
            }
        }
        Some(Given::Cases(cases)) => {
            for (k, c) in cases.iter().enumerate() {
                let Some(t) = acc.cases.get(k).filter(|t| t.runs > 0) else {
                    continue;
                };
                let est = interval::clopper_pearson(t.successes, t.runs, conf);
                let condition = c.when.to_string();
                prob(
                    format!("success[{k}]"),
                    c.then.to_f64(),
                    &est,
                    &format!("a success probability (if {condition}) of"),
                );
                out.cases.push(CaseEstimate {
                    index: k,
                    successes: t.successes,
                    condition,
                    declared: c.then.to_f64(),
                    runs: t.runs,
                    success: est,
                });
            }
        }
        None => {}
    }
    for m in p.failure_modes() {
        if let (Given::Always(d), Some(e)) = (
            &m.probability,
            out.failure_modes.iter().find(|e| e.name == m.name),
        ) {
            prob(
                format!("failure_modes.{}", m.name),
                d.to_f64(),
                &e.probability,
                &format!("a probability of failing with `{}` of", m.name),
            );
        }
    }
    if let PlpBody::Observe(o) = &p.body
        && let Some(obs) = &out.observation
    {
        if let Given::Always(d) = &o.failure_to_observe {
            prob(
                "failure_to_observe".into(),
                d.to_f64(),
                &obs.failure_to_observe,
                "a probability of failing to observe of",
            );
        }
        if let (Given::Always(d), Some(c)) = (&o.correct, &obs.correct) {
            prob(
                "correct".into(),
                d.to_f64(),
                c,
                "a probability of a correct observation of",
            );
        }
    }
    let (success_rt, failure_rt) = declared_runtimes(p);
    let mut runtime = |field: &str,
                       declared: Option<&Distribution>,
                       times: &[f64],
                       fit: &Option<RuntimeFit>| {
        let Some(d) = declared else { return };
        if times.len() < 2 {
            return;
        }
        let test = ks::ks_test(times, |x| d.cdf(x));
        if test.p_value >= 1.0 - conf {
            return;
        }
        let learned = fit.as_ref().map(|f| f.distribution().to_string());
        flags.push(Flag {
            field: field.to_string(),
            declared: json!(d.to_string()),
            observed: json!({"fit": learned, "ks_statistic": test.statistic, "ks_p": test.p_value}),
            message: format!(
                "`{}` declares a {} runtime {d}; the {} durations reject it (KS D = {:.4}, p = {} < {}){}",
                out.name,
                if field == "runtime_failure" { "failure" } else { "success" },
                times.len(),
                test.statistic,
                p_text(test.p_value),
                p_text(1.0 - conf),
                learned.map(|l| format!("; they fit {l}")).unwrap_or_default()
            ),
        });
    };
    runtime(
        "runtime_success",
        success_rt,
        &acc.all.success_times,
        &out.runtime,
    );
    runtime(
        "runtime_failure",
        failure_rt,
        &acc.all.failure_times,
        &out.failure_runtime,
    );
    out.flags = flags;
}

/// A p-value in a sentence: 3 decimals, or 3 significant digits when small.
fn p_text(p: f64) -> String {
    if p >= 0.001 || p == 0.0 {
        format!("{p:.3}")
    } else {
        format!("{p:.2e}")
    }
}

/// A PLP's unconditional success and failure runtimes (the failure
/// runtime defaults to the success runtime).
fn declared_runtimes(p: &Plp) -> (Option<&Distribution>, Option<&Distribution>) {
    let (s, f) = match &p.body {
        PlpBody::Achieve(a) => (&a.runtime_success, &a.runtime_failure),
        PlpBody::Maintain(m) => (&m.runtime_success, &m.runtime_failure),
        PlpBody::Observe(o) => (&o.runtime_success, &o.runtime_failure),
        PlpBody::Detect(_) => return (None, None),
    };
    let s_fixed = s.fixed();
    (s_fixed, f.as_ref().map_or(s_fixed, |f| f.fixed()))
}
