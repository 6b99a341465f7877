//! Performance Level Profiles: what one component promises.
//!
//! Every PLP has the common part of [`Plp`] and one kind-specific [`PlpBody`]:
//! [`Achieve`] (reach a goal), [`Maintain`] (keep a condition true), [`Observe`]
//! (measure a value) or [`Detect`] (notice when a condition becomes true). The
//! fields follow the paper and the original tool's XML schemas; how each one
//! acts on the translated automaton is documented in `crate::translate`.

use serde::{Deserialize, Serialize};

use super::distribution::{Distribution, Given};
use super::variable::VarType;
use crate::decimal::Decimal;
use crate::expr::{Assignment, Effect, Expr};

/// A probability: an exact decimal that validation checks lies in [0, 1].
pub type Probability = Decimal;

/// The four kinds of PLP.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlpKind {
    /// Reach a goal.
    Achieve,
    /// Keep a condition true.
    Maintain,
    /// Measure a value.
    Observe,
    /// Notice when a condition becomes true.
    Detect,
}

impl std::fmt::Display for PlpKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            PlpKind::Achieve => "achieve",
            PlpKind::Maintain => "maintain",
            PlpKind::Observe => "observe",
            PlpKind::Detect => "detect",
        })
    }
}

/// A Performance Level Profile.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Plp {
    /// The name, an identifier unique among the system's PLPs.
    pub name: String,
    /// What the component does (from its doc comment with the macros).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub doc: String,
    /// Parameters, bound per invocation in the control graph.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub parameters: Vec<Parameter>,
    /// Resources the PLP holds while it runs.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub resources: Vec<ResourceRequirement>,
    /// Conditions that must all hold when the PLP starts; otherwise it fails
    /// at once (`trap_precondition`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub preconditions: Vec<Expr>,
    /// Conditions that must hold throughout the run; a violation fails it at once.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub concurrency_conditions: Vec<Expr>,
    /// PLPs that must (parallel) or must not (mutex) run alongside.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub concurrent_modules: Vec<ConcurrentModule>,
    /// No other PLP may run alongside this one (the schema's `complete_mutex`).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub complete_mutex: bool,
    /// Effects applied when the PLP ends, after its goal.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub side_effects: Vec<Effect>,
    /// Conditions that must become true at least at the given frequency while running.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub progress_measures: Vec<ProgressMeasure>,
    /// When set, the PLP starts again after a run while this condition holds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub repeat: Option<Expr>,
    /// The kind-specific part.
    pub body: PlpBody,
}

impl Plp {
    /// A PLP with only a name and a body; every list empty.
    pub fn new(name: impl Into<String>, body: PlpBody) -> Plp {
        Plp {
            name: name.into(),
            doc: String::new(),
            parameters: Vec::new(),
            resources: Vec::new(),
            preconditions: Vec::new(),
            concurrency_conditions: Vec::new(),
            concurrent_modules: Vec::new(),
            complete_mutex: false,
            side_effects: Vec::new(),
            progress_measures: Vec::new(),
            repeat: None,
            body,
        }
    }

    /// Which kind the PLP is.
    pub fn kind(&self) -> PlpKind {
        match self.body {
            PlpBody::Achieve(_) => PlpKind::Achieve,
            PlpBody::Maintain(_) => PlpKind::Maintain,
            PlpBody::Observe(_) => PlpKind::Observe,
            PlpBody::Detect(_) => PlpKind::Detect,
        }
    }

    /// The parameter with that name.
    pub fn parameter(&self, name: &str) -> Option<&Parameter> {
        self.parameters.iter().find(|p| p.name == name)
    }

    /// The failure modes of an achieve or maintain PLP.
    pub fn failure_modes(&self) -> &[FailureMode] {
        match &self.body {
            PlpBody::Achieve(a) => &a.failure_modes,
            PlpBody::Maintain(m) => &m.failure_modes,
            PlpBody::Observe(_) | PlpBody::Detect(_) => &[],
        }
    }

    /// How a run of this PLP can fail, by the names queries and failure
    /// edges use (`grasp.failed_slip`, `on_failure(slip) -> …`), in a fixed
    /// order: the failure modes, then the [`FAILURES`] that do not depend
    /// on the kind, `concurrent_<k>` for each concurrency condition,
    /// concurrent module and complete mutex (in that order), `resource_<k>`
    /// for each required resource, `termination`, and the kind's own
    /// failure (`maintained`, `observe` or `missed`; none for achieve).
    /// Translation records failure `k` as the status `3 + k`.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("grasp").success(0.8).failure_mode("slip", 0.2)
    ///     .parallel_with("hold").runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert_eq!(
    ///     p.failure_names(),
    ///     ["slip", "general", "precondition", "no_condition", "no_outcome", "no_runtime",
    ///      "concurrent_0", "termination"]
    /// );
    /// assert_eq!(p.failures().code("concurrent_0"), Some(6));
    /// assert_eq!(p.failures().codes_matching("concurrent"), [6]);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn failure_names(&self) -> Vec<String> {
        self.failures().names()
    }

    /// The layout of [`Plp::failure_names`]: what turns a failure's name
    /// into its position without the PLP.
    pub fn failures(&self) -> FailureLayout {
        let modes: Vec<&str> = self
            .failure_modes()
            .iter()
            .map(|m| m.name.as_str())
            .collect();
        FailureLayout {
            modes: modes.join(",").into_boxed_str(),
            concurrent: self.concurrency_conditions.len()
                + self.concurrent_modules.len()
                + usize::from(self.complete_mutex),
            resources: self.resources.len(),
            kind: match self.body {
                PlpBody::Achieve(_) => None,
                PlpBody::Maintain(_) => Some("maintained"),
                PlpBody::Observe(_) => Some("observe"),
                PlpBody::Detect(_) => Some("missed"),
            },
        }
    }
}

/// The names of a PLP's failures, in the order of
/// [`Plp::failure_names`], held compactly (translation keeps one per PLP,
/// to name failures in queries and conditions once the PLPs are freed).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FailureLayout {
    /// The failure modes' names, joined by `,`.
    modes: Box<str>,
    concurrent: usize,
    resources: usize,
    kind: Option<&'static str>,
}

impl FailureLayout {
    fn mode_names(&self) -> impl Iterator<Item = &str> {
        self.modes.split(',').filter(|m| !m.is_empty())
    }

    /// Every failure's name, in order.
    pub fn names(&self) -> Vec<String> {
        let mut out: Vec<String> = self.mode_names().map(str::to_string).collect();
        out.extend(FAILURES.iter().map(|f| (*f).to_string()));
        out.extend((0..self.concurrent).map(|k| format!("concurrent_{k}")));
        out.extend((0..self.resources).map(|k| format!("resource_{k}")));
        out.push("termination".into());
        out.extend(self.kind.map(str::to_string));
        out
    }

    /// How many failures there are.
    pub fn count(&self) -> usize {
        self.mode_names().count()
            + FAILURES.len()
            + self.concurrent
            + self.resources
            + 1
            + usize::from(self.kind.is_some())
    }

    /// The position of the failure of that name.
    pub fn code(&self, failure: &str) -> Option<usize> {
        let mut base = 0;
        for m in self.mode_names() {
            if m == failure {
                return Some(base);
            }
            base += 1;
        }
        if let Some(i) = FAILURES.iter().position(|f| *f == failure) {
            return Some(base + i);
        }
        base += FAILURES.len();
        let numbered = |stem: &str| -> Option<usize> {
            let k = failure.strip_prefix(stem)?.strip_prefix('_')?;
            let canonical = !k.is_empty()
                && k.bytes().all(|b| b.is_ascii_digit())
                && (k.len() == 1 || !k.starts_with('0'));
            if canonical { k.parse().ok() } else { None }
        };
        if let Some(k) = numbered("concurrent").filter(|&k| k < self.concurrent) {
            return Some(base + k);
        }
        base += self.concurrent;
        if let Some(k) = numbered("resource").filter(|&k| k < self.resources) {
            return Some(base + k);
        }
        base += self.resources;
        if failure == "termination" {
            return Some(base);
        }
        (self.kind == Some(failure)).then_some(base + 1)
    }

    /// What `p.<attr>` means for this PLP in a condition or a query:
    /// `idle`, `running`, `succeeded`, `failed` (any failure) or
    /// `failed_<x>` for a failure `x` (or `failed_concurrent`,
    /// `failed_resource` for every numbered one).
    ///
    /// ```
    /// use plp_core::model::Outcome;
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("grasp").success(0.8).failure_mode("slip", 0.2)
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// let f = p.failures();
    /// assert_eq!(f.outcome("succeeded"), Some(Outcome::Succeeded));
    /// assert_eq!(f.outcome("failed_slip"), Some(Outcome::Failed(vec![0])));
    /// assert_eq!(f.outcome("failed_slp"), None);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn outcome(&self, attr: &str) -> Option<Outcome> {
        match attr {
            "idle" => Some(Outcome::Idle),
            "running" => Some(Outcome::Running),
            "succeeded" => Some(Outcome::Succeeded),
            "failed" => Some(Outcome::Failed(Vec::new())),
            _ => {
                let codes = self.codes_matching(attr.strip_prefix("failed_")?);
                (!codes.is_empty()).then_some(Outcome::Failed(codes))
            }
        }
    }

    /// Every `<attr>` that [`FailureLayout::outcome`] knows, for hints.
    pub fn outcome_names(&self) -> Vec<String> {
        let mut out: Vec<String> = ["idle", "running", "succeeded", "failed"]
            .iter()
            .map(|s| (*s).to_string())
            .collect();
        out.extend(self.names().into_iter().map(|n| format!("failed_{n}")));
        if self.concurrent > 0 {
            out.push("failed_concurrent".into());
        }
        if self.resources > 0 {
            out.push("failed_resource".into());
        }
        out
    }

    /// The failures a name stands for: the failure of that name, or for
    /// `concurrent` and `resource` every numbered one; empty when none.
    pub fn codes_matching(&self, failure: &str) -> Vec<usize> {
        if let Some(c) = self.code(failure) {
            return vec![c];
        }
        let count = match failure {
            "concurrent" => self.concurrent,
            "resource" => self.resources,
            _ => return Vec::new(),
        };
        match self.code(&format!("{failure}_0")) {
            Some(c) => (c..c + count).collect(),
            None => Vec::new(),
        }
    }
}

/// The outcome of a PLP's last run, as conditions and queries name it
/// (`grasp.succeeded`, `grasp.failed_slip`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// Never started.
    Idle,
    /// Running now.
    Running,
    /// The last run succeeded.
    Succeeded,
    /// The last run failed: with one of these failures (positions in
    /// [`Plp::failure_names`]), or with any when the list is empty.
    Failed(Vec<usize>),
}

/// The failures every PLP may have besides its failure modes, as
/// [`Plp::failure_names`] lists them: the general failure, preconditions
/// that do not hold at the start, and no case of a conditional probability
/// (or runtime) holding, or every probability being zero.
pub const FAILURES: [&str; 5] = [
    "general",
    "precondition",
    "no_condition",
    "no_outcome",
    "no_runtime",
];

/// Names a failure mode may not take, because other failures have them
/// (see [`Plp::failure_names`]): [`FAILURES`], `termination`, the kinds'
/// own failures, and `concurrent`, `resource` and their numbered forms.
pub fn is_reserved_failure_name(name: &str) -> bool {
    FAILURES.contains(&name)
        || [
            "termination",
            "maintained",
            "observe",
            "missed",
            "concurrent",
            "resource",
        ]
        .contains(&name)
        || ["concurrent_", "resource_"].iter().any(|stem| {
            name.strip_prefix(stem)
                .is_some_and(|k| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()))
        })
}

/// The kind-specific part of a PLP.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum PlpBody {
    /// Reach a goal.
    Achieve(Achieve),
    /// Keep a condition true.
    Maintain(Maintain),
    /// Measure a value.
    Observe(Observe),
    /// Notice when a condition becomes true.
    Detect(Detect),
}

/// How a parameter is used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ParameterKind {
    /// Given by the caller (`move_to(destination)`); must be bound.
    Input,
    /// Written by the PLP (an observation's result); may be bound to a variable that receives it.
    Output,
    /// Tunes the execution (speed, tolerance); bound or left at its default.
    Execution,
    /// Part of the PLP's state that no one observes.
    NonObservable,
}

/// A PLP parameter.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Parameter {
    /// The name, unique within the PLP.
    pub name: String,
    /// Its type.
    pub ty: VarType,
    /// How it is used.
    pub kind: ParameterKind,
    /// The value before any binding (defaults to the type's lowest value, or `false`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub default: Option<super::variable::Value>,
    /// What it means.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub doc: String,
}

/// How a PLP uses a resource.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ResourceUse {
    /// The PLP needs the resource for itself: no other running PLP may hold it.
    Exclusive,
    /// The PLP needs this much of the resource's capacity while it runs.
    Quantity(Decimal),
}

/// A resource a PLP holds while it runs.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ResourceRequirement {
    /// The resource's name, declared in the system.
    pub resource: String,
    /// How it is used.
    pub usage: ResourceUse,
}

/// A requirement on another PLP running alongside.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "relation", content = "plp")]
pub enum ConcurrentModule {
    /// The other PLP must be running for the whole run of this one.
    Parallel(String),
    /// The other PLP must not run at any time during this one.
    Mutex(String),
}

impl ConcurrentModule {
    /// The other PLP.
    pub fn plp(&self) -> &str {
        match self {
            ConcurrentModule::Parallel(p) | ConcurrentModule::Mutex(p) => p,
        }
    }
}

/// A progress measure: `condition` must become true at least `frequency`
/// times per time unit while the PLP runs.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ProgressMeasure {
    /// The condition that marks progress.
    pub condition: Expr,
    /// Minimal rate, per time unit.
    pub frequency: Decimal,
}

/// A failure mode: a named way to fail, with its probability and what holds
/// after it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FailureMode {
    /// The name (`collision`), an identifier unique within the PLP.
    pub name: String,
    /// The probability that a run ends in this mode.
    pub probability: Given<Probability>,
    /// Effects that characterise the failure (`collision_alert = true`), applied when it happens.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub effects: Vec<Assignment>,
    /// What it means.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub doc: String,
}

/// How a maintain or detect PLP's run can end other than by its runtime.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// When the condition becomes true.
    When(Expr),
    /// After this long, in time units.
    After(Decimal),
}

/// Reach a goal: with some probability the goal holds at the end.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Achieve {
    /// The assignments that make the goal true on success.
    pub goal: Vec<Assignment>,
    /// Probability of success (the rest is failure modes and general failure).
    pub success: Given<Probability>,
    /// Named failure modes.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failure_modes: Vec<FailureMode>,
    /// Probability of an unnamed failure; when `None`, whatever success and
    /// the failure modes leave (the remainder up to 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub general_failure: Option<Given<Probability>>,
    /// How long a successful run takes.
    pub runtime_success: Given<Distribution>,
    /// How long a failed run takes; when `None`, the success runtime.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub runtime_failure: Option<Given<Distribution>>,
    /// Conditions that end the run successfully at once when they become true.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub success_termination: Vec<Expr>,
    /// Conditions that end the run in failure at once when they become true.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failure_termination: Vec<Expr>,
}

/// How a maintained condition starts.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Initially {
    /// It holds from the start.
    True,
    /// It becomes true after a delay drawn from the distribution.
    After(Given<Distribution>),
}

/// Keep a condition true until a termination.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Maintain {
    /// The condition kept true while the PLP runs.
    pub maintained: Expr,
    /// Whether it holds at once, or after a delay.
    pub initially: Initially,
    /// What ends the run successfully (a condition or a time-out); empty means the runtime.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub success_termination: Vec<Termination>,
    /// What ends the run in failure.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failure_termination: Vec<Termination>,
    /// Probability that the condition is kept until a success termination.
    pub success: Given<Probability>,
    /// Named failure modes.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failure_modes: Vec<FailureMode>,
    /// Probability of an unnamed failure; `None` means the remainder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub general_failure: Option<Given<Probability>>,
    /// How long a successful run lasts.
    pub runtime_success: Given<Distribution>,
    /// How long until a failure; `None` means the success runtime.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub runtime_failure: Option<Given<Distribution>>,
}

/// Measure a value and write it to an output.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Observe {
    /// The output parameter (or variable) that receives the observed value.
    pub output: String,
    /// The true value being observed; when `None`, the observation is a free
    /// choice over the output's type (uniform in simulation).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground_truth: Option<Expr>,
    /// Probability that nothing is observed (the PLP fails).
    pub failure_to_observe: Given<Probability>,
    /// Probability that an observation is correct; otherwise another value of
    /// the output's type is reported.
    pub correct: Given<Probability>,
    /// Conditions that end the run in failure at once.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failure_termination: Vec<Expr>,
    /// How long an observation takes.
    pub runtime_success: Given<Distribution>,
    /// How long a failure to observe takes; `None` means the success runtime.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub runtime_failure: Option<Given<Distribution>>,
}

/// Notice when a condition becomes true.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Detect {
    /// The condition detected.
    pub condition: Expr,
    /// Probability that the condition, once true, is detected (a true positive).
    pub true_positive: Given<Probability>,
    /// Rate, per time unit, of false detections while the condition is false.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub false_positive_rate: Option<Decimal>,
    /// How long detection takes once the condition holds; `None` means at once.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub detection_time: Option<Given<Distribution>>,
    /// Conditions that end the run in failure at once.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failure_termination: Vec<Expr>,
}
