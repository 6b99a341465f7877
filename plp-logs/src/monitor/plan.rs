//! What a [`Monitor`](super::Monitor) works out from the system once, in
//! [`Monitor::new`](super::Monitor::new): every condition with the names it
//! reads resolved to slots, each PLP's checks as indices into those
//! conditions, and the reverse lists (which conditions read a variable or a
//! PLP's outcome, which PLPs name a PLP as a `parallel` or `mutex` module)
//! that let an event touch only what it affects.
//!
//! Names in a PLP's expressions resolve as validation resolves them
//! (`plp_core::validate`): the PLP's own parameters by bare name, then the
//! system's variables and constants (parameters may not reuse their names),
//! then the outcomes of PLPs (`open_door.running`, `grasp.failed_slip`, as
//! [`FailureLayout::outcome`](plp_core::model::FailureLayout::outcome)
//! reads them). A name none of these knows is a [`Code::LogUnknownName`]
//! warning of the monitor and has no value when the condition is evaluated.

use std::borrow::Cow;

use plp_core::expr::Expr;
use plp_core::expr::quantifier::expand_quantifiers;
use plp_core::expr::typeck::TypeEnv;
use plp_core::hash::HashMap;
use plp_core::model::{
    ConcurrentModule, Distribution, Given, Initially, Outcome, Plp, PlpBody, PlpKind, ResourceUse,
    System, Value, VarType,
};
use plp_core::{Code, Decimal, Diagnostic, Diagnostics, ModelPath};

use super::ViolationKind;

/// Where the value of a name comes from.
#[derive(Debug, Clone)]
pub(super) enum Slot {
    /// The run's parameter at this position.
    Param(usize),
    /// The system variable at this position.
    Var(usize),
    /// A constant.
    Const(Value),
    /// Whether a PLP's last run has this outcome.
    Outcome(usize, Outcome),
    /// A name the system lacks.
    Unknown,
}

/// What a condition is for: names it in messages and says under which kind
/// an evaluation error other than an unknown name is reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Role {
    /// A precondition.
    Precondition,
    /// A concurrency condition.
    Concurrency,
    /// A case of the success probability.
    SuccessCase,
    /// A case of the success runtime.
    RuntimeCase,
    /// A case of the failure runtime.
    FailureRuntimeCase,
    /// A case of a maintain PLP's time until its condition is true.
    DelayCase,
}

impl Role {
    /// The condition as a message names it.
    pub(super) fn noun(self) -> &'static str {
        match self {
            Role::Precondition => "precondition",
            Role::Concurrency => "concurrency condition",
            Role::SuccessCase => "success probability case",
            Role::RuntimeCase => "success runtime case",
            Role::FailureRuntimeCase => "failure runtime case",
            Role::DelayCase => "time-until-true case",
        }
    }

    /// The kind under which an evaluation error (other than an unknown
    /// name) of the condition is reported.
    pub(super) fn error_kind(self) -> ViolationKind {
        match self {
            Role::Precondition => ViolationKind::Precondition,
            Role::Concurrency => ViolationKind::Concurrency,
            _ => ViolationKind::UnknownOutcome,
        }
    }
}

/// A condition, ready to evaluate.
#[derive(Debug)]
pub(super) struct Cond<'s> {
    /// The expression evaluated: the model's own, or the model's with its
    /// quantifiers expanded (so that evaluating it allocates nothing).
    pub(super) expr: Cow<'s, Expr>,
    /// The expression as the model writes it, for messages.
    pub(super) original: &'s Expr,
    /// Every name it reads, with where its value comes from.
    pub(super) names: Box<[(&'s str, Slot)]>,
    /// The PLP it belongs to.
    pub(super) plp: usize,
    /// What it is for.
    pub(super) role: Role,
}

/// A value given by cases, with its conditions as indices into
/// [`Plan::conds`]; for [`Given::Always`] no conditions and one value.
#[derive(Debug, Clone)]
pub(super) struct Cases<T> {
    /// The conditions, first match wins (empty for a fixed value).
    pub(super) conds: Vec<usize>,
    /// The value of each case (one for a fixed value).
    pub(super) values: Vec<T>,
}

impl<T> Cases<T> {
    /// Whether the value is fixed.
    pub(super) fn is_fixed(&self) -> bool {
        self.conds.is_empty()
    }
}

/// The durations a runtime distribution allows.
#[derive(Debug, Clone)]
pub(super) struct Support {
    /// The shortest.
    pub(super) lo: f64,
    /// The longest (`f64::INFINITY` when unbounded).
    pub(super) hi: f64,
    /// The distribution as written (`uniform(2, 5)`).
    pub(super) text: String,
}

impl Support {
    fn of(d: &Distribution) -> Support {
        let (lo, hi) = match *d {
            Distribution::Uniform { lo, hi } => (lo.to_f64(), hi.to_f64()),
            Distribution::Constant { value } => (value.to_f64(), value.to_f64()),
            // Exponential, gamma, lognormal, and the normal truncated at 0.
            _ => (0.0, f64::INFINITY),
        };
        Support {
            lo,
            hi,
            text: d.to_string(),
        }
    }
}

/// A `parallel` or `mutex` module of a PLP.
#[derive(Debug, Clone)]
pub(super) struct Module<'s> {
    /// `parallel` (true) or `mutex`.
    pub(super) parallel: bool,
    /// The other PLP, when the system has it.
    pub(super) other: Option<usize>,
    /// Its name.
    pub(super) name: &'s str,
    /// The position among the PLP's concurrency requirements.
    pub(super) item: usize,
}

/// Everything the monitor checks of one PLP.
#[derive(Debug)]
pub(super) struct PlpPlan<'s> {
    /// The PLP's name.
    pub(super) name: &'s str,
    /// Its kind.
    pub(super) kind: PlpKind,
    /// Parameters with the value they have when a start does not bind them
    /// (the default, or the type's lowest value, or `false`).
    pub(super) params: Vec<(&'s str, Value)>,
    /// Preconditions (indices into [`Plan::conds`]).
    pub(super) pre: Vec<usize>,
    /// Concurrency conditions; the `k`-th is requirement `k`.
    pub(super) conc: Vec<usize>,
    /// `parallel` and `mutex` modules.
    pub(super) modules: Vec<Module<'s>>,
    /// The requirement number of `complete_mutex`, when set.
    pub(super) complete_mutex: Option<usize>,
    /// How many concurrency requirements there are (conditions, modules,
    /// complete mutex).
    pub(super) items: usize,
    /// Resources held while running: resource index and quantity.
    pub(super) resources: Vec<(usize, Decimal)>,
    /// The probability of success (achieve, maintain: `success`; observe:
    /// 1 − `failure_to_observe`; detect: none).
    pub(super) success: Option<Cases<f64>>,
    /// The success runtime, when runs of this kind last their runtime.
    pub(super) runtime: Option<Cases<Support>>,
    /// The failure runtime, when declared (and runtimes are checked).
    pub(super) failure_runtime: Option<Cases<Support>>,
    /// A maintain PLP's time until its condition is true, before the
    /// success runtime.
    pub(super) delay: Option<Cases<Support>>,
    /// Whether a success may come before the runtime (success terminations).
    pub(super) early_success: bool,
    /// Every failure's name, in [`Plp::failure_names`] order.
    pub(super) failures: Vec<String>,
    /// Whether a failure of that position is one the PLP's probabilities
    /// draw at the start, and so lasts the failure runtime and counts in
    /// the drift test (the failure modes, the general failure and the
    /// observe failure).
    pub(super) drawn_failure: Vec<bool>,
    /// The position of the general failure.
    pub(super) general: usize,
    /// The type of an observe PLP's output.
    pub(super) output_ty: Option<VarType>,
    /// Where its drift tests start in [`Plan::drift_p0`] (one per success
    /// case).
    pub(super) drift_base: usize,
}

/// The monitor's precomputed tables.
#[derive(Debug)]
pub(super) struct Plan<'s> {
    /// Every condition of every PLP.
    pub(super) conds: Vec<Cond<'s>>,
    /// Per PLP.
    pub(super) plps: Vec<PlpPlan<'s>>,
    /// PLP name → index.
    pub(super) plp_index: HashMap<&'s str, usize>,
    /// Variable name → index.
    pub(super) var_index: HashMap<&'s str, usize>,
    /// The variables' names.
    pub(super) var_names: Vec<&'s str>,
    /// The variables' initial values.
    pub(super) initial: Vec<Value>,
    /// Per variable: (PLP, condition, requirement) of the concurrency
    /// conditions that read it.
    pub(super) var_readers: Vec<Vec<(usize, usize, usize)>>,
    /// Per PLP: the concurrency conditions that read its outcome.
    pub(super) status_readers: Vec<Vec<(usize, usize, usize)>>,
    /// Per PLP: (PLP, requirement) of the PLPs that need it `parallel`.
    pub(super) parallel_dependents: Vec<Vec<(usize, usize)>>,
    /// Per PLP: (PLP, requirement) of the PLPs that exclude it (`mutex`).
    pub(super) mutex_dependents: Vec<Vec<(usize, usize)>>,
    /// The PLPs with `complete_mutex`.
    pub(super) complete_mutex: Vec<usize>,
    /// Resource names.
    pub(super) resource_names: Vec<&'s str>,
    /// Resource capacities (one unit when the model gives none).
    pub(super) capacity: Vec<Decimal>,
    /// The declared success probability of each drift test.
    pub(super) drift_p0: Vec<f64>,
    /// The largest parameter count of a PLP.
    pub(super) max_params: usize,
    /// The largest concurrency requirement count of a PLP.
    pub(super) max_items: usize,
    /// What construction found.
    pub(super) diagnostics: Diagnostics,
}

fn lowest(ty: &VarType) -> Value {
    match ty {
        VarType::Bool => Value::Bool(false),
        VarType::Int { lo, .. } => Value::from(*lo),
        VarType::Real { lo, .. } => Value::Num(*lo),
    }
}

fn has_quantifier(e: &Expr) -> bool {
    match e {
        Expr::Quant { .. } => true,
        Expr::Bool(_) | Expr::Num(_) | Expr::Var(_) | Expr::Deadlock => false,
        Expr::Unary { expr, .. } => has_quantifier(expr),
        Expr::Binary { lhs, rhs, .. } => has_quantifier(lhs) || has_quantifier(rhs),
        Expr::InRange { expr, lo, hi, .. } => {
            has_quantifier(expr) || has_quantifier(lo) || has_quantifier(hi)
        }
    }
}

struct Builder<'s> {
    system: &'s System,
    constants: TypeEnv<'s>,
    plan: Plan<'s>,
}

impl<'s> Builder<'s> {
    fn resolve(&self, plp: &'s Plp, name: &str) -> Slot {
        if let Some(k) = plp.parameters.iter().position(|p| p.name == name) {
            return Slot::Param(k);
        }
        if let Some(&i) = self.plan.var_index.get(name) {
            return Slot::Var(i);
        }
        if let Some(c) = self.system.constant(name) {
            return Slot::Const(c.value);
        }
        if let Some((head, attr)) = name.split_once('.')
            && let Some(&q) = self.plan.plp_index.get(head)
            && let Some(o) = self.system.plps[q].failures().outcome(attr)
        {
            return Slot::Outcome(q, o);
        }
        Slot::Unknown
    }

    /// Adds a condition of PLP `p` and returns its index.
    fn cond(&mut self, p: usize, plp: &'s Plp, e: &'s Expr, role: Role) -> usize {
        let mut names = Vec::new();
        for n in e.names() {
            let slot = self.resolve(plp, n);
            if matches!(slot, Slot::Unknown) {
                let hint = plp_core::suggest::suggest(
                    n,
                    plp.parameters
                        .iter()
                        .map(|q| q.name.as_str())
                        .chain(self.plan.var_names.iter().copied())
                        .chain(self.system.constants.iter().map(|c| c.name.as_str())),
                );
                let mut d = Diagnostic::warning(
                    Code::LogUnknownName,
                    format!(
                        "the {} `{e}` of `{}` reads `{n}`, which the system does not have; the monitor reports it when it is evaluated",
                        role.noun(),
                        plp.name
                    ),
                )
                .at(ModelPath::plp(&plp.name));
                if let Some(h) = hint {
                    d = d.with_help(format!("did you mean `{h}`?"));
                }
                self.plan.diagnostics.push(d);
            }
            names.push((n, slot));
        }
        let expr = if has_quantifier(e) {
            match expand_quantifiers(e, &self.constants) {
                Ok(x) => Cow::Owned(x),
                Err(_) => Cow::Borrowed(e),
            }
        } else {
            Cow::Borrowed(e)
        };
        self.plan.conds.push(Cond {
            expr,
            original: e,
            names: names.into_boxed_slice(),
            plp: p,
            role,
        });
        self.plan.conds.len() - 1
    }

    fn cases<T: Clone, U>(
        &mut self,
        p: usize,
        plp: &'s Plp,
        g: &'s Given<T>,
        role: Role,
        f: impl Fn(&T) -> U,
    ) -> Cases<U> {
        match g {
            Given::Always(v) => Cases {
                conds: Vec::new(),
                values: vec![f(v)],
            },
            Given::Cases(cs) => Cases {
                conds: cs
                    .iter()
                    .map(|c| self.cond(p, plp, &c.when, role))
                    .collect(),
                values: cs.iter().map(|c| f(&c.then)).collect(),
            },
        }
    }

    fn runtimes(
        &mut self,
        p: usize,
        plp: &'s Plp,
        success: &'s Given<Distribution>,
        failure: Option<&'s Given<Distribution>>,
    ) -> (Cases<Support>, Option<Cases<Support>>) {
        let s = self.cases(p, plp, success, Role::RuntimeCase, Support::of);
        let f = failure.map(|g| self.cases(p, plp, g, Role::FailureRuntimeCase, Support::of));
        (s, f)
    }

    fn plp(&mut self, p: usize, plp: &'s Plp) {
        let path = ModelPath::plp(&plp.name);
        let params: Vec<(&'s str, Value)> = plp
            .parameters
            .iter()
            .map(|q| (q.name.as_str(), q.default.unwrap_or_else(|| lowest(&q.ty))))
            .collect();
        let pre: Vec<usize> = plp
            .preconditions
            .iter()
            .map(|e| self.cond(p, plp, e, Role::Precondition))
            .collect();
        let conc: Vec<usize> = plp
            .concurrency_conditions
            .iter()
            .map(|e| self.cond(p, plp, e, Role::Concurrency))
            .collect();
        let mut item = conc.len();
        let mut modules = Vec::new();
        for m in &plp.concurrent_modules {
            let other = self.plan.plp_index.get(m.plp()).copied();
            if other.is_none() {
                self.plan.diagnostics.push(
                    Diagnostic::warning(
                        Code::LogUnknownName,
                        format!(
                            "`{}` names the module `{}`, which the system does not have; the requirement is not checked",
                            plp.name,
                            m.plp()
                        ),
                    )
                    .at(path.clone()),
                );
            }
            modules.push(Module {
                parallel: matches!(m, ConcurrentModule::Parallel(_)),
                other,
                name: m.plp(),
                item,
            });
            item += 1;
        }
        let complete_mutex = plp.complete_mutex.then_some(item);
        let items = item + usize::from(plp.complete_mutex);
        let mut resources = Vec::new();
        for r in &plp.resources {
            match self.system.resources.iter().position(|x| x.name == r.resource) {
                Some(i) => {
                    let amount = match r.usage {
                        ResourceUse::Exclusive => self.plan.capacity[i],
                        ResourceUse::Quantity(d) => d,
                    };
                    resources.push((i, amount));
                }
                None => self.plan.diagnostics.push(
                    Diagnostic::warning(
                        Code::LogUnknownName,
                        format!(
                            "`{}` requires the resource `{}`, which the system does not have; its use is not checked",
                            plp.name, r.resource
                        ),
                    )
                    .at(path.clone()),
                ),
            }
        }
        let (success, runtime, failure_runtime, delay, early_success, output_ty) = match &plp.body {
            PlpBody::Achieve(a) => {
                let s = self.cases(p, plp, &a.success, Role::SuccessCase, |d| d.to_f64());
                let (r, f) = self.runtimes(p, plp, &a.runtime_success, a.runtime_failure.as_ref());
                let early = !a.success_termination.is_empty();
                (Some(s), Some(r), f, None, early, None)
            }
            PlpBody::Maintain(m) => {
                let s = self.cases(p, plp, &m.success, Role::SuccessCase, |d| d.to_f64());
                let timed = m.success_termination.is_empty() && m.failure_termination.is_empty();
                if timed {
                    let (r, f) =
                        self.runtimes(p, plp, &m.runtime_success, m.runtime_failure.as_ref());
                    let delay = match &m.initially {
                        Initially::True => None,
                        Initially::After(g) => {
                            Some(self.cases(p, plp, g, Role::DelayCase, Support::of))
                        }
                    };
                    (Some(s), Some(r), f, delay, false, None)
                } else {
                    (Some(s), None, None, None, false, None)
                }
            }
            PlpBody::Observe(o) => {
                let s = self.cases(p, plp, &o.failure_to_observe, Role::SuccessCase, |q| {
                    (Decimal::ONE - *q).to_f64()
                });
                let (r, f) = self.runtimes(p, plp, &o.runtime_success, o.runtime_failure.as_ref());
                let ty = plp
                    .parameter(&o.output)
                    .map(|q| q.ty.clone())
                    .or_else(|| self.system.variable(&o.output).map(|v| v.ty.clone()));
                (Some(s), Some(r), f, None, false, ty)
            }
            PlpBody::Detect(_) => (None, None, None, None, false, None),
        };
        let failures = plp.failure_names();
        let modes = plp.failure_modes().len();
        let general = modes; // "general" follows the failure modes.
        let drawn_failure = failures
            .iter()
            .enumerate()
            .map(|(k, n)| k <= general || (plp.kind() == PlpKind::Observe && n == "observe"))
            .collect();
        let drift_base = self.plan.drift_p0.len();
        if let Some(s) = &success {
            self.plan.drift_p0.extend(s.values.iter().copied());
        }
        self.plan.max_params = self.plan.max_params.max(params.len());
        self.plan.max_items = self.plan.max_items.max(items);
        self.plan.plps.push(PlpPlan {
            name: &plp.name,
            kind: plp.kind(),
            params,
            pre,
            conc,
            modules,
            complete_mutex,
            items,
            resources,
            success,
            runtime,
            failure_runtime,
            delay,
            early_success,
            failures,
            drawn_failure,
            general,
            output_ty,
            drift_base,
        });
    }
}

impl<'s> Plan<'s> {
    /// Works out everything from the system.
    pub(super) fn new(system: &'s System) -> Plan<'s> {
        let mut constants = TypeEnv::new();
        for c in &system.constants {
            constants.add_constant(c.name.as_str(), c.value);
        }
        let mut plp_index = HashMap::default();
        for (i, p) in system.plps.iter().enumerate() {
            // The first of two PLPs of one name is the one names resolve to.
            plp_index.entry(p.name.as_str()).or_insert(i);
        }
        let mut var_index = HashMap::default();
        for (i, v) in system.variables.iter().enumerate() {
            var_index.entry(v.name.as_str()).or_insert(i);
        }
        let n = system.plps.len();
        let plan = Plan {
            conds: Vec::new(),
            plps: Vec::with_capacity(n),
            plp_index,
            var_index,
            var_names: system.variables.iter().map(|v| v.name.as_str()).collect(),
            initial: system.variables.iter().map(|v| v.initial).collect(),
            var_readers: vec![Vec::new(); system.variables.len()],
            status_readers: vec![Vec::new(); n],
            parallel_dependents: vec![Vec::new(); n],
            mutex_dependents: vec![Vec::new(); n],
            complete_mutex: Vec::new(),
            resource_names: system.resources.iter().map(|r| r.name.as_str()).collect(),
            capacity: system
                .resources
                .iter()
                .map(|r| r.capacity.unwrap_or(Decimal::ONE))
                .collect(),
            drift_p0: Vec::new(),
            max_params: 0,
            max_items: 0,
            diagnostics: Diagnostics::new(),
        };
        let mut b = Builder {
            system,
            constants,
            plan,
        };
        for (i, p) in system.plps.iter().enumerate() {
            b.plp(i, p);
        }
        let mut plan = b.plan;
        plan.link();
        plan
    }

    /// Fills the reverse lists.
    fn link(&mut self) {
        for (p, pp) in self.plps.iter().enumerate() {
            for (k, &c) in pp.conc.iter().enumerate() {
                for (_, slot) in self.conds[c].names.iter() {
                    match slot {
                        Slot::Var(v) => self.var_readers[*v].push((p, c, k)),
                        Slot::Outcome(q, _) => self.status_readers[*q].push((p, c, k)),
                        _ => {}
                    }
                }
            }
            for m in &pp.modules {
                if let Some(q) = m.other {
                    if m.parallel {
                        self.parallel_dependents[q].push((p, m.item));
                    } else {
                        self.mutex_dependents[q].push((p, m.item));
                    }
                }
            }
            if pp.complete_mutex.is_some() {
                self.complete_mutex.push(p);
            }
        }
    }
}
