//! The PLP builder: one generic [`PlpBuilder<K>`] for the fields every PLP
//! has, with kind-specific methods in impl blocks for the marker types
//! [`AchieveKind`], [`MaintainKind`], [`ObserveKind`] and [`DetectKind`].
//!
//! Methods shared by several kinds (success probabilities and failure modes of
//! achieve and maintain, runtimes of achieve, maintain and observe, success
//! terminations of achieve and maintain) live in impl blocks bounded by the
//! marker traits [`WithOutcomes`], [`WithRuntimes`] and
//! [`WithSuccessTermination`], so each exists once and only where the model has
//! the field.
//!
//! Every method records problems instead of failing: bad text keeps its span
//! and is reported at the field's [`ModelPath`] (`plp `open_door` ›
//! preconditions[0]`) when the PLP is built.
//!
//! Defaults for fields left unset: success probability 1 (achieve, maintain),
//! failure to observe 0 and correct observation 1 (observe), true positive 1
//! (detect), maintained condition initially true. A runtime is required for
//! achieve, maintain and observe; a maintained condition, an observation output
//! and a detected condition are required for their kinds; a missing one is a
//! [`Code::MissingField`] error.

use std::marker::PhantomData;

use super::convert::{
    GivenAcc, IntoAssignments, IntoDecimal, IntoEffects, IntoExpr, IntoGivenDecimal, IntoValue,
};
use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};
use crate::expr::{Assignment, Effect, Expr};
use crate::model::{
    Achieve, ConcurrentModule, Detect, Distribution, FailureMode, Given, Initially, Maintain,
    Observe, Parameter, ParameterKind, Plp, PlpBody, PlpKind, ProgressMeasure, ResourceRequirement,
    ResourceUse, Termination, VarType,
};

mod sealed {
    pub trait Sealed {}
}

/// The kind a [`PlpBuilder`] builds; implemented by the four marker types only.
///
/// ```
/// use plp_core::builder::{AchieveKind, PlpKindMarker};
/// use plp_core::model::PlpKind;
/// assert_eq!(AchieveKind::KIND, PlpKind::Achieve);
/// ```
pub trait PlpKindMarker: sealed::Sealed {
    /// The kind.
    ///
    /// ```
    /// use plp_core::builder::{DetectKind, PlpKindMarker};
    /// assert_eq!(DetectKind::KIND.to_string(), "detect");
    /// ```
    const KIND: PlpKind;
}

/// Kinds with a success probability, failure modes and a general failure
/// probability: achieve and maintain.
///
/// ```
/// use plp_core::prelude::*;
/// let p = Plp::maintain("hold").maintained("holding").success(0.99)
///     .runtime(Distribution::constant(5.0)).build()?;
/// # Ok::<(), Diagnostics>(())
/// ```
pub trait WithOutcomes: PlpKindMarker {}

/// Kinds with runtimes given success and given failure: achieve, maintain,
/// observe.
///
/// ```
/// use plp_core::prelude::*;
/// let p = Plp::observe("look").output("seen").runtime(Distribution::uniform(1.0, 2.0)).build()?;
/// # Ok::<(), Diagnostics>(())
/// ```
pub trait WithRuntimes: PlpKindMarker {}

/// Kinds with success termination conditions: achieve and maintain.
///
/// ```
/// use plp_core::prelude::*;
/// let p = Plp::achieve("wait_for_door").success_termination("door_open")
///     .runtime(Distribution::exponential(0.1)).build()?;
/// # Ok::<(), Diagnostics>(())
/// ```
pub trait WithSuccessTermination: PlpKindMarker {}

macro_rules! marker {
    ($(#[$doc:meta])* $name:ident = $kind:ident: $($tr:ident),*) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
        pub struct $name;
        impl sealed::Sealed for $name {}
        impl PlpKindMarker for $name {
            const KIND: PlpKind = PlpKind::$kind;
        }
        $( impl $tr for $name {} )*
    };
}

marker!(
    /// Marks a builder of an achieve PLP ([`Plp::achieve`]).
    ///
    /// ```
    /// use plp_core::builder::{AchieveKind, PlpBuilder};
    /// use plp_core::model::Plp;
    /// let b: PlpBuilder<AchieveKind> = Plp::achieve("open_door");
    /// ```
    AchieveKind = Achieve: WithOutcomes, WithRuntimes, WithSuccessTermination
);
marker!(
    /// Marks a builder of a maintain PLP ([`Plp::maintain`]).
    ///
    /// ```
    /// use plp_core::builder::{MaintainKind, PlpBuilder};
    /// use plp_core::model::Plp;
    /// let b: PlpBuilder<MaintainKind> = Plp::maintain("hold_key");
    /// ```
    MaintainKind = Maintain: WithOutcomes, WithRuntimes, WithSuccessTermination
);
marker!(
    /// Marks a builder of an observe PLP ([`Plp::observe`]).
    ///
    /// ```
    /// use plp_core::builder::{ObserveKind, PlpBuilder};
    /// use plp_core::model::Plp;
    /// let b: PlpBuilder<ObserveKind> = Plp::observe("is_door_open");
    /// ```
    ObserveKind = Observe: WithRuntimes
);
marker!(
    /// Marks a builder of a detect PLP ([`Plp::detect`]).
    ///
    /// ```
    /// use plp_core::builder::{DetectKind, PlpBuilder};
    /// use plp_core::model::Plp;
    /// let b: PlpBuilder<DetectKind> = Plp::detect("wall_ahead");
    /// ```
    DetectKind = Detect:
);

/// A builder of an achieve PLP.
///
/// ```
/// use plp_core::prelude::*;
/// let b: AchieveBuilder = Plp::achieve("open_door");
/// ```
pub type AchieveBuilder = PlpBuilder<AchieveKind>;
/// A builder of a maintain PLP.
///
/// ```
/// use plp_core::prelude::*;
/// let b: MaintainBuilder = Plp::maintain("hold_key");
/// ```
pub type MaintainBuilder = PlpBuilder<MaintainKind>;
/// A builder of an observe PLP.
///
/// ```
/// use plp_core::prelude::*;
/// let b: ObserveBuilder = Plp::observe("is_door_open");
/// ```
pub type ObserveBuilder = PlpBuilder<ObserveKind>;
/// A builder of a detect PLP.
///
/// ```
/// use plp_core::prelude::*;
/// let b: DetectBuilder = Plp::detect("wall_ahead");
/// ```
pub type DetectBuilder = PlpBuilder<DetectKind>;

/// The kind-specific fields being assembled; only those of the builder's kind
/// are ever set.
#[derive(Debug, Clone, Default)]
struct Body {
    goal: Vec<Assignment>,
    success: GivenAcc<Decimal>,
    failure_modes: Vec<FailureMode>,
    general_failure: GivenAcc<Decimal>,
    runtime_success: GivenAcc<Distribution>,
    runtime_failure: GivenAcc<Distribution>,
    success_termination: Vec<Termination>,
    failure_termination: Vec<Termination>,
    maintained: Option<Expr>,
    true_after: GivenAcc<Distribution>,
    output: Option<String>,
    ground_truth: Option<Expr>,
    failure_to_observe: GivenAcc<Decimal>,
    correct: GivenAcc<Decimal>,
    condition: Option<Expr>,
    true_positive: GivenAcc<Decimal>,
    false_positive_rate: Option<Decimal>,
    detection_time: GivenAcc<Distribution>,
}

type Sel<T> = fn(&mut Body) -> &mut GivenAcc<T>;

/// A fluent builder of one [`Plp`]; `K` is the kind ([`AchieveKind`], …).
/// Start one with [`Plp::achieve`], [`Plp::maintain`], [`Plp::observe`] or
/// [`Plp::detect`]; hand it to [`SystemBuilder::plp`](super::SystemBuilder::plp)
/// or finish it alone with [`build`](PlpBuilder::build).
///
/// ```
/// use plp_core::prelude::*;
/// let open_door = Plp::achieve("open_door")
///     .doc("Pushes the door open.")
///     .precondition("robot_location == doorway && !door_open")
///     .goal("door_open = true")
///     .success(0.9)
///     .failure_mode("stuck", 0.1)
///     .runtime(Distribution::uniform(2.0, 5.0))
///     .failure_runtime(Distribution::uniform(1.0, 2.0))
///     .build()?;
/// assert_eq!(open_door.kind(), PlpKind::Achieve);
/// # Ok::<(), Diagnostics>(())
/// ```
#[derive(Debug, Clone)]
#[must_use = "a PLP builder does nothing until it is added to a system or built"]
pub struct PlpBuilder<K> {
    name: String,
    doc: String,
    parameters: Vec<Parameter>,
    resources: Vec<ResourceRequirement>,
    preconditions: Vec<Expr>,
    concurrency_conditions: Vec<Expr>,
    concurrent_modules: Vec<ConcurrentModule>,
    complete_mutex: bool,
    side_effects: Vec<Effect>,
    progress_measures: Vec<ProgressMeasure>,
    repeat: Option<Expr>,
    body: Box<Body>,
    errors: Diagnostics,
    kind: PhantomData<K>,
}

impl Plp {
    /// Starts an achieve PLP: a component that tries to make a goal true.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("move_to").goal("moved = true").runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert_eq!(p.name, "move_to");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn achieve(name: impl Into<String>) -> AchieveBuilder {
        PlpBuilder::new(name.into())
    }

    /// Starts a maintain PLP: a component that keeps a condition true.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::maintain("hold_key").maintained("holding_key")
    ///     .runtime(Distribution::constant(25.0)).build()?;
    /// assert_eq!(p.kind(), PlpKind::Maintain);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn maintain(name: impl Into<String>) -> MaintainBuilder {
        PlpBuilder::new(name.into())
    }

    /// Starts an observe PLP: a component that measures a value.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::observe("is_door_open").output("door_seen_open").ground_truth("door_open")
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert_eq!(p.kind(), PlpKind::Observe);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn observe(name: impl Into<String>) -> ObserveBuilder {
        PlpBuilder::new(name.into())
    }

    /// Starts a detect PLP: a component that notices when a condition becomes true.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::detect("wall").condition("distance_to_wall < 1").build()?;
    /// assert_eq!(p.kind(), PlpKind::Detect);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn detect(name: impl Into<String>) -> DetectBuilder {
        PlpBuilder::new(name.into())
    }
}

/// Helpers shared by every method: conversions that record their errors.
impl<K> PlpBuilder<K> {
    fn new(name: String) -> PlpBuilder<K> {
        PlpBuilder {
            name,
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
            body: Box::default(),
            errors: Diagnostics::new(),
            kind: PhantomData,
        }
    }

    fn fail(&mut self, d: Diagnostic, path: impl FnOnce(ModelPath) -> ModelPath) {
        let at = path(ModelPath::plp(self.name.clone()));
        self.errors.push(d.at(at));
    }

    /// The expression, or a neutral placeholder after recording the error
    /// (the build then fails, so the placeholder never escapes).
    fn expr(&mut self, e: impl IntoExpr, path: impl FnOnce(ModelPath) -> ModelPath) -> Expr {
        e.into_expr().unwrap_or_else(|d| {
            self.fail(d, path);
            Expr::Bool(false)
        })
    }

    fn decimal(
        &mut self,
        v: impl IntoDecimal,
        path: impl FnOnce(ModelPath) -> ModelPath,
    ) -> Decimal {
        v.into_decimal().unwrap_or_else(|d| {
            self.fail(d, path);
            Decimal::ZERO
        })
    }

    fn set_prob(&mut self, field: &'static str, value: impl IntoGivenDecimal, sel: Sel<Decimal>) {
        match value.into_given() {
            Ok(g) => sel(&mut self.body).set(g),
            Err(d) => self.fail(d, |p| p.field(field)),
        }
    }

    fn push_prob(
        &mut self,
        field: &'static str,
        when: impl IntoExpr,
        value: impl IntoDecimal,
        sel: Sel<Decimal>,
    ) {
        let i = sel(&mut self.body).next_index();
        let when = self.expr(when, |p| p.field(field).index(i));
        let value = self.decimal(value, |p| p.field(field).index(i));
        sel(&mut self.body).push(when, value);
    }

    fn set_dist(&mut self, value: impl Into<Given<Distribution>>, sel: Sel<Distribution>) {
        sel(&mut self.body).set(value.into());
    }

    fn push_dist(
        &mut self,
        field: &'static str,
        when: impl IntoExpr,
        value: Distribution,
        sel: Sel<Distribution>,
    ) {
        let i = sel(&mut self.body).next_index();
        let when = self.expr(when, |p| p.field(field).index(i));
        sel(&mut self.body).push(when, value);
    }

    fn param(
        mut self,
        name: &str,
        ty: VarType,
        kind: ParameterKind,
        default: Option<crate::model::Value>,
    ) -> Self {
        self.parameters.push(Parameter {
            name: name.to_string(),
            ty,
            kind,
            default,
            doc: String::new(),
        });
        self
    }
}

impl<K: PlpKindMarker> PlpBuilder<K> {
    /// The PLP's name.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// assert_eq!(Plp::achieve("open_door").name(), "open_door");
    /// ```
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Describes what the component does.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::detect("wall").condition("near_wall").doc("Bumper contact.").build()?;
    /// assert_eq!(p.doc, "Bumper contact.");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn doc(mut self, text: impl Into<String>) -> Self {
        self.doc = text.into();
        self
    }

    /// Declares an input parameter, bound by each invocation
    /// (`move_to(destination)`).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("move_to").input("destination", VarType::Int { lo: 0, hi: 5 })
    ///     .goal("robot_location = destination").runtime(Distribution::uniform(4.0, 6.0)).build()?;
    /// assert_eq!(p.parameters[0].kind, ParameterKind::Input);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn input(self, name: &str, ty: VarType) -> Self {
        self.param(name, ty, ParameterKind::Input, None)
    }

    /// Declares an output parameter, written by the PLP.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::observe("look").output_param("seen", VarType::Bool).output("seen")
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert_eq!(p.parameters[0].kind, ParameterKind::Output);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn output_param(self, name: &str, ty: VarType) -> Self {
        self.param(name, ty, ParameterKind::Output, None)
    }

    /// Declares an execution parameter (a speed, a tolerance) with its default.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("drive").execution_param("speed", VarType::Int { lo: 1, hi: 3 }, 2)
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert_eq!(p.parameters[0].default, Some(Value::from(2)));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn execution_param(mut self, name: &str, ty: VarType, default: impl IntoValue) -> Self {
        let i = self.parameters.len();
        let default = match default.into_value() {
            Ok(v) => Some(v),
            Err(d) => {
                self.fail(d, |p| p.field("parameters").index(i));
                None
            }
        };
        self.param(name, ty, ParameterKind::Execution, default)
    }

    /// Declares a non-observable parameter (internal state no one reads).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("grasp").non_observable_param("slip", VarType::Bool)
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert_eq!(p.parameters[0].kind, ParameterKind::NonObservable);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn non_observable_param(self, name: &str, ty: VarType) -> Self {
        self.param(name, ty, ParameterKind::NonObservable, None)
    }

    /// Declares a parameter with every field given (a doc, a default).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("move_to")
    ///     .parameter(Parameter {
    ///         name: "destination".into(),
    ///         ty: VarType::Int { lo: 0, hi: 5 },
    ///         kind: ParameterKind::Input,
    ///         default: None,
    ///         doc: "Where to go.".into(),
    ///     })
    ///     .runtime(Distribution::uniform(4.0, 6.0)).build()?;
    /// assert_eq!(p.parameters[0].doc, "Where to go.");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn parameter(mut self, parameter: Parameter) -> Self {
        self.parameters.push(parameter);
        self
    }

    /// Requires a resource for the PLP alone while it runs.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("grasp").requires_exclusive("arm").runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert_eq!(p.resources[0].usage, ResourceUse::Exclusive);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn requires_exclusive(mut self, resource: impl Into<String>) -> Self {
        self.resources.push(ResourceRequirement {
            resource: resource.into(),
            usage: ResourceUse::Exclusive,
        });
        self
    }

    /// Requires an amount of a resource's capacity while the PLP runs.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("drive").requires_quantity("power", 2.5).runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert_eq!(p.resources[0].usage, ResourceUse::Quantity("2.5".parse().unwrap()));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn requires_quantity(
        mut self,
        resource: impl Into<String>,
        amount: impl IntoDecimal,
    ) -> Self {
        let i = self.resources.len();
        let amount = self.decimal(amount, |p| p.field("resources").index(i));
        self.resources.push(ResourceRequirement {
            resource: resource.into(),
            usage: ResourceUse::Quantity(amount),
        });
        self
    }

    /// Adds a precondition: it must hold when the PLP starts (all are AND-ed).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("open_door").precondition("at_door").precondition("!door_open")
    ///     .runtime(Distribution::uniform(2.0, 5.0)).build()?;
    /// assert_eq!(p.preconditions.len(), 2);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn precondition(mut self, condition: impl IntoExpr) -> Self {
        let i = self.preconditions.len();
        let e = self.expr(condition, |p| p.field("preconditions").index(i));
        self.preconditions.push(e);
        self
    }

    /// Adds a concurrency condition: it must hold throughout the run.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("door_unlock").concurrency_condition("holding_key")
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert_eq!(p.concurrency_conditions[0].to_string(), "holding_key");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn concurrency_condition(mut self, condition: impl IntoExpr) -> Self {
        let i = self.concurrency_conditions.len();
        let e = self.expr(condition, |p| p.field("concurrency_conditions").index(i));
        self.concurrency_conditions.push(e);
        self
    }

    /// Requires another PLP to run alongside for this PLP's whole run.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("door_unlock").parallel_with("maintain_key_hold")
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert_eq!(p.concurrent_modules, vec![ConcurrentModule::Parallel("maintain_key_hold".into())]);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn parallel_with(mut self, plp: impl Into<String>) -> Self {
        self.concurrent_modules
            .push(ConcurrentModule::Parallel(plp.into()));
        self
    }

    /// Forbids another PLP to run at any time during this one.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("drive").mutex_with("charge").runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert_eq!(p.concurrent_modules[0].plp(), "charge");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn mutex_with(mut self, plp: impl Into<String>) -> Self {
        self.concurrent_modules
            .push(ConcurrentModule::Mutex(plp.into()));
        self
    }

    /// Forbids every other PLP to run alongside this one.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("calibrate").complete_mutex().runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert!(p.complete_mutex);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn complete_mutex(mut self) -> Self {
        self.complete_mutex = true;
        self
    }

    /// Adds side effects, applied when the PLP ends (after its goal):
    /// assignments, `if (cond) { … }` and `forall (i : lo..=hi) { … }`.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("drive").side_effect("odometer = odometer + 1; if (battery < 10) { low = true }")
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert_eq!(p.side_effects.len(), 2);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn side_effect(mut self, effects: impl IntoEffects) -> Self {
        match effects.into_effects() {
            Ok(fx) => self.side_effects.extend(fx),
            Err(d) => self.fail(d, |p| p.field("side_effects")),
        }
        self
    }

    /// Adds a progress measure: `condition` must become true at least
    /// `frequency` times per time unit while the PLP runs.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("walk").progress_measure("moved", 0.5).runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert_eq!(p.progress_measures[0].frequency.to_string(), "0.5");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn progress_measure(
        mut self,
        condition: impl IntoExpr,
        frequency: impl IntoDecimal,
    ) -> Self {
        let i = self.progress_measures.len();
        let condition = self.expr(condition, |p| p.field("progress_measures").index(i));
        let frequency = self.decimal(frequency, |p| p.field("progress_measures").index(i));
        self.progress_measures.push(ProgressMeasure {
            condition,
            frequency,
        });
        self
    }

    /// Starts the PLP again after each run while `condition` holds.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("knock").repeat_while("!door_open").runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// assert_eq!(p.repeat.unwrap().to_string(), "!door_open");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn repeat_while(mut self, condition: impl IntoExpr) -> Self {
        let e = self.expr(condition, |p| p.field("repeat"));
        self.repeat = Some(e);
        self
    }

    /// Adds a failure termination condition: the run ends in failure at once
    /// when it becomes true.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::detect("person").condition("person_near").failure_termination("battery_empty").build()?;
    /// let PlpBody::Detect(d) = &p.body else { unreachable!() };
    /// assert_eq!(d.failure_termination.len(), 1);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn failure_termination(mut self, condition: impl IntoExpr) -> Self {
        let i = self.body.failure_termination.len();
        let e = self.expr(condition, |p| p.field("failure_termination").index(i));
        self.body.failure_termination.push(Termination::When(e));
        self
    }

    /// Finishes the PLP alone. Only the builder's own checks run here (syntax,
    /// missing fields); names and probabilities are checked by
    /// [`SystemBuilder::build`](super::SystemBuilder::build).
    ///
    /// # Errors
    /// Every problem recorded while building.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let err = Plp::achieve("open_door").precondition("at_door &&").build().unwrap_err();
    /// assert_eq!(err.len(), 2); // the bad precondition and the missing runtime
    /// ```
    pub fn build(self) -> Result<Plp, Diagnostics> {
        let (plp, errors) = self.finish();
        errors.into_result(plp)
    }

    /// The PLP and every problem recorded (placeholders stand where input was bad).
    pub(crate) fn finish(mut self) -> (Plp, Diagnostics) {
        let body = std::mem::take(&mut *self.body);
        let body = match K::KIND {
            PlpKind::Achieve => self.finish_achieve(body),
            PlpKind::Maintain => self.finish_maintain(body),
            PlpKind::Observe => self.finish_observe(body),
            PlpKind::Detect => self.finish_detect(body),
        };
        let plp = Plp {
            name: self.name,
            doc: self.doc,
            parameters: self.parameters,
            resources: self.resources,
            preconditions: self.preconditions,
            concurrency_conditions: self.concurrency_conditions,
            concurrent_modules: self.concurrent_modules,
            complete_mutex: self.complete_mutex,
            side_effects: self.side_effects,
            progress_measures: self.progress_measures,
            repeat: self.repeat,
            body,
        };
        (plp, self.errors)
    }

    fn required_runtime(&mut self, acc: GivenAcc<Distribution>) -> Given<Distribution> {
        acc.finish().unwrap_or_else(|| {
            self.missing_kind(
                "runtime_success",
                "runtime",
                "give one with `.runtime(Distribution::uniform(lo, hi))`",
            );
            Given::Always(Distribution::constant(0.0))
        })
    }

    fn missing_kind(&mut self, field: &'static str, what: &str, help: &str) {
        let d = Diagnostic::error(
            Code::MissingField,
            format!("{} PLP `{}` has no {what}", K::KIND, self.name),
        )
        .with_help(help.to_string());
        self.fail(d, |p| p.field(field));
    }

    fn finish_achieve(&mut self, b: Body) -> PlpBody {
        let runtime_success = self.required_runtime(b.runtime_success);
        PlpBody::Achieve(Achieve {
            goal: b.goal,
            success: b.success.finish().unwrap_or(Given::Always(Decimal::ONE)),
            failure_modes: b.failure_modes,
            general_failure: b.general_failure.finish(),
            runtime_success,
            runtime_failure: b.runtime_failure.finish(),
            success_termination: when_only(b.success_termination),
            failure_termination: when_only(b.failure_termination),
        })
    }

    fn finish_maintain(&mut self, b: Body) -> PlpBody {
        let maintained = b.maintained.unwrap_or_else(|| {
            self.missing_kind(
                "maintained",
                "maintained condition",
                "give one with `.maintained(\"holding_key\")`",
            );
            Expr::Bool(true)
        });
        let runtime_success = self.required_runtime(b.runtime_success);
        PlpBody::Maintain(Maintain {
            maintained,
            initially: b
                .true_after
                .finish()
                .map_or(Initially::True, Initially::After),
            success_termination: b.success_termination,
            failure_termination: b.failure_termination,
            success: b.success.finish().unwrap_or(Given::Always(Decimal::ONE)),
            failure_modes: b.failure_modes,
            general_failure: b.general_failure.finish(),
            runtime_success,
            runtime_failure: b.runtime_failure.finish(),
        })
    }

    fn finish_observe(&mut self, b: Body) -> PlpBody {
        let output = b.output.unwrap_or_else(|| {
            self.missing_kind(
                "output",
                "output",
                "name the variable or output parameter that receives the observation with `.output(\"door_seen_open\")`",
            );
            String::new()
        });
        let runtime_success = self.required_runtime(b.runtime_success);
        PlpBody::Observe(Observe {
            output,
            ground_truth: b.ground_truth,
            failure_to_observe: b
                .failure_to_observe
                .finish()
                .unwrap_or(Given::Always(Decimal::ZERO)),
            correct: b.correct.finish().unwrap_or(Given::Always(Decimal::ONE)),
            failure_termination: when_only(b.failure_termination),
            runtime_success,
            runtime_failure: b.runtime_failure.finish(),
        })
    }

    fn finish_detect(&mut self, b: Body) -> PlpBody {
        let condition = b.condition.unwrap_or_else(|| {
            self.missing_kind(
                "condition",
                "detected condition",
                "give one with `.condition(\"wall_ahead\")`",
            );
            Expr::Bool(false)
        });
        PlpBody::Detect(Detect {
            condition,
            true_positive: b
                .true_positive
                .finish()
                .unwrap_or(Given::Always(Decimal::ONE)),
            false_positive_rate: b.false_positive_rate,
            detection_time: b.detection_time.finish(),
            failure_termination: when_only(b.failure_termination),
        })
    }
}

/// The conditions of terminations (kinds other than maintain only ever hold `When`).
fn when_only(ts: Vec<Termination>) -> Vec<Expr> {
    ts.into_iter()
        .filter_map(|t| match t {
            Termination::When(e) => Some(e),
            Termination::After(_) => None,
        })
        .collect()
}

impl<K: WithOutcomes> PlpBuilder<K> {
    /// Sets the success probability: a number (`0.9`, exact), a [`Decimal`], or a
    /// whole [`Given`]. Alongside [`success_given`](Self::success_given) cases, a
    /// fixed value is the one used when no case holds (tried last). Default: 1.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("move").success(0.999).runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// let PlpBody::Achieve(a) = &p.body else { unreachable!() };
    /// assert_eq!(a.success, Given::Always("0.999".parse().unwrap()));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn success(mut self, probability: impl IntoGivenDecimal) -> Self {
        self.set_prob("success", probability, |b| &mut b.success);
        self
    }

    /// Adds a conditional success probability: `probability` when `condition`
    /// holds at the start (first matching case wins).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("cross").success_given("door_open", 0.95).success_given("true", 0.5)
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// let PlpBody::Achieve(a) = &p.body else { unreachable!() };
    /// assert_eq!(a.success.conditions().count(), 2);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn success_given(
        mut self,
        condition: impl IntoExpr,
        probability: impl IntoDecimal,
    ) -> Self {
        self.push_prob("success", condition, probability, |b| &mut b.success);
        self
    }

    /// Adds a named failure mode with a fixed probability.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("open_door").success(0.9).failure_mode("stuck", 0.1)
    ///     .runtime(Distribution::uniform(2.0, 5.0)).build()?;
    /// let PlpBody::Achieve(a) = &p.body else { unreachable!() };
    /// assert_eq!(a.failure_modes[0].name, "stuck");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn failure_mode(self, name: impl Into<String>, probability: impl IntoGivenDecimal) -> Self {
        self.failure_mode_with(name, |m| m.probability(probability))
    }

    /// Adds a named failure mode configured by a closure: conditional
    /// probabilities, effects that characterise it, a doc.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("move").success(0.999)
    ///     .failure_mode_with("collision", |m| m
    ///         .probability(0.001)
    ///         .effect("collision_alert = true")
    ///         .doc("Bumped into something."))
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// let PlpBody::Achieve(a) = &p.body else { unreachable!() };
    /// assert_eq!(a.failure_modes[0].effects[0].target, "collision_alert");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn failure_mode_with(
        mut self,
        name: impl Into<String>,
        configure: impl FnOnce(FailureModeBuilder) -> FailureModeBuilder,
    ) -> Self {
        let base = ModelPath::plp(self.name.clone())
            .field("failure_modes")
            .index(self.body.failure_modes.len());
        let builder = configure(FailureModeBuilder::new(name.into(), base));
        let (mode, errors) = builder.finish();
        self.errors.extend(errors);
        self.body.failure_modes.push(mode);
        self
    }

    /// Sets the probability of an unnamed failure. When never set, the general
    /// failure is whatever success and the failure modes leave.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("grasp").success(0.8).general_failure(0.2)
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// let PlpBody::Achieve(a) = &p.body else { unreachable!() };
    /// assert!(a.general_failure.is_some());
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn general_failure(mut self, probability: impl IntoGivenDecimal) -> Self {
        self.set_prob("general_failure", probability, |b| &mut b.general_failure);
        self
    }

    /// Adds a conditional general failure probability.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("grasp").success_given("wet", 0.5).general_failure_given("wet", 0.5)
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// let PlpBody::Achieve(a) = &p.body else { unreachable!() };
    /// assert!(!a.general_failure.as_ref().unwrap().is_fixed());
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn general_failure_given(
        mut self,
        condition: impl IntoExpr,
        probability: impl IntoDecimal,
    ) -> Self {
        self.push_prob("general_failure", condition, probability, |b| {
            &mut b.general_failure
        });
        self
    }
}

impl<K: WithRuntimes> PlpBuilder<K> {
    /// Sets how long a successful run takes (required). Alongside
    /// [`runtime_given`](Self::runtime_given) cases, it is the fallback.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("move").runtime(Distribution::normal(10.0, 2.0)).build()?;
    /// let PlpBody::Achieve(a) = &p.body else { unreachable!() };
    /// assert_eq!(a.runtime_success, Given::Always(Distribution::normal(10.0, 2.0)));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn runtime(mut self, distribution: impl Into<Given<Distribution>>) -> Self {
        self.set_dist(distribution, |b| &mut b.runtime_success);
        self
    }

    /// Adds a conditional runtime given success.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("move").runtime_given("carrying", Distribution::uniform(6.0, 9.0))
    ///     .runtime(Distribution::uniform(4.0, 6.0)).build()?;
    /// let PlpBody::Achieve(a) = &p.body else { unreachable!() };
    /// assert_eq!(a.runtime_success.values().count(), 2);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn runtime_given(mut self, condition: impl IntoExpr, distribution: Distribution) -> Self {
        self.push_dist("runtime_success", condition, distribution, |b| {
            &mut b.runtime_success
        });
        self
    }

    /// Sets how long a failed run takes; when never set, the success runtime.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("move").runtime(Distribution::uniform(1.0, 2.0))
    ///     .failure_runtime(Distribution::uniform(0.0, 1.0)).build()?;
    /// let PlpBody::Achieve(a) = &p.body else { unreachable!() };
    /// assert!(a.runtime_failure.is_some());
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn failure_runtime(mut self, distribution: impl Into<Given<Distribution>>) -> Self {
        self.set_dist(distribution, |b| &mut b.runtime_failure);
        self
    }

    /// Adds a conditional runtime given failure.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("move").runtime(Distribution::uniform(1.0, 2.0))
    ///     .failure_runtime_given("slippery", Distribution::uniform(0.0, 3.0)).build()?;
    /// let PlpBody::Achieve(a) = &p.body else { unreachable!() };
    /// assert_eq!(a.runtime_failure.as_ref().unwrap().conditions().count(), 1);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn failure_runtime_given(
        mut self,
        condition: impl IntoExpr,
        distribution: Distribution,
    ) -> Self {
        self.push_dist("runtime_failure", condition, distribution, |b| {
            &mut b.runtime_failure
        });
        self
    }
}

impl<K: WithSuccessTermination> PlpBuilder<K> {
    /// Adds a success termination condition: the run ends successfully at once
    /// when it becomes true.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::maintain("hold").maintained("holding").success_termination("can_drop")
    ///     .runtime(Distribution::constant(25.0)).build()?;
    /// let PlpBody::Maintain(m) = &p.body else { unreachable!() };
    /// assert_eq!(m.success_termination, vec![Termination::When(Expr::var("can_drop"))]);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn success_termination(mut self, condition: impl IntoExpr) -> Self {
        let i = self.body.success_termination.len();
        let e = self.expr(condition, |p| p.field("success_termination").index(i));
        self.body.success_termination.push(Termination::When(e));
        self
    }
}

impl PlpBuilder<AchieveKind> {
    /// Adds goal assignments, made on success (`"door_open = true"`, or several
    /// separated by `;`).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("key_take").goal("holding_key = true; key_location = 0")
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// let PlpBody::Achieve(a) = &p.body else { unreachable!() };
    /// assert_eq!(a.goal.len(), 2);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn goal(mut self, assignments: impl IntoAssignments) -> Self {
        match assignments.into_assignments() {
            Ok(a) => self.body.goal.extend(a),
            Err(d) => self.fail(d, |p| p.field("goal")),
        }
        self
    }
}

impl PlpBuilder<MaintainKind> {
    /// Sets the condition kept true while the PLP runs (required).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::maintain("hold").maintained("holding_key").runtime(Distribution::constant(25.0)).build()?;
    /// let PlpBody::Maintain(m) = &p.body else { unreachable!() };
    /// assert_eq!(m.maintained, Expr::var("holding_key"));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn maintained(mut self, condition: impl IntoExpr) -> Self {
        let e = self.expr(condition, |p| p.field("maintained"));
        self.body.maintained = Some(e);
        self
    }

    /// States that the maintained condition holds from the start (the default;
    /// undoes [`true_after`](Self::true_after)).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::maintain("hold").maintained("holding").initially_true()
    ///     .runtime(Distribution::constant(25.0)).build()?;
    /// let PlpBody::Maintain(m) = &p.body else { unreachable!() };
    /// assert_eq!(m.initially, Initially::True);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn initially_true(mut self) -> Self {
        self.body.true_after = GivenAcc::default();
        self
    }

    /// States that the maintained condition becomes true after a delay.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::maintain("heat").maintained("warm").true_after(Distribution::exponential(0.5))
    ///     .runtime(Distribution::constant(60.0)).build()?;
    /// let PlpBody::Maintain(m) = &p.body else { unreachable!() };
    /// assert!(matches!(m.initially, Initially::After(_)));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn true_after(mut self, delay: impl Into<Given<Distribution>>) -> Self {
        self.set_dist(delay, |b| &mut b.true_after);
        self
    }

    /// Adds a conditional delay until the maintained condition is true.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::maintain("heat").maintained("warm")
    ///     .true_after_given("cold_start", Distribution::uniform(5.0, 10.0))
    ///     .true_after(Distribution::uniform(1.0, 2.0))
    ///     .runtime(Distribution::constant(60.0)).build()?;
    /// let PlpBody::Maintain(m) = &p.body else { unreachable!() };
    /// let Initially::After(d) = &m.initially else { unreachable!() };
    /// assert_eq!(d.values().count(), 2);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn true_after_given(mut self, condition: impl IntoExpr, delay: Distribution) -> Self {
        self.push_dist("initially", condition, delay, |b| &mut b.true_after);
        self
    }

    /// Ends the run successfully after a time-out, in time units.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::maintain("hold").maintained("holding").success_timeout(30.0)
    ///     .runtime(Distribution::constant(30.0)).build()?;
    /// let PlpBody::Maintain(m) = &p.body else { unreachable!() };
    /// assert_eq!(m.success_termination, vec![Termination::After(Decimal::from(30))]);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn success_timeout(mut self, time: impl IntoDecimal) -> Self {
        let i = self.body.success_termination.len();
        let t = self.decimal(time, |p| p.field("success_termination").index(i));
        self.body.success_termination.push(Termination::After(t));
        self
    }

    /// Ends the run in failure after a time-out, in time units.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::maintain("hold").maintained("holding").failure_timeout(40)
    ///     .runtime(Distribution::constant(30.0)).build()?;
    /// let PlpBody::Maintain(m) = &p.body else { unreachable!() };
    /// assert_eq!(m.failure_termination, vec![Termination::After(Decimal::from(40))]);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn failure_timeout(mut self, time: impl IntoDecimal) -> Self {
        let i = self.body.failure_termination.len();
        let t = self.decimal(time, |p| p.field("failure_termination").index(i));
        self.body.failure_termination.push(Termination::After(t));
        self
    }
}

impl PlpBuilder<ObserveKind> {
    /// Names the variable or output parameter that receives the observed value
    /// (required).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::observe("look").output("door_seen_open").runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// let PlpBody::Observe(o) = &p.body else { unreachable!() };
    /// assert_eq!(o.output, "door_seen_open");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn output(mut self, target: impl Into<String>) -> Self {
        self.body.output = Some(target.into());
        self
    }

    /// Sets the true value being observed. Without one, the observation is a
    /// free choice over the output's type.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::observe("look").output("seen").ground_truth("door_open")
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// let PlpBody::Observe(o) = &p.body else { unreachable!() };
    /// assert_eq!(o.ground_truth, Some(Expr::var("door_open")));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn ground_truth(mut self, value: impl IntoExpr) -> Self {
        let e = self.expr(value, |p| p.field("ground_truth"));
        self.body.ground_truth = Some(e);
        self
    }

    /// Sets the probability that nothing is observed (the PLP fails). Default: 0.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::observe("look").output("seen").failure_to_observe(0.01)
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// let PlpBody::Observe(o) = &p.body else { unreachable!() };
    /// assert_eq!(o.failure_to_observe, Given::Always("0.01".parse().unwrap()));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn failure_to_observe(mut self, probability: impl IntoGivenDecimal) -> Self {
        self.set_prob("failure_to_observe", probability, |b| {
            &mut b.failure_to_observe
        });
        self
    }

    /// Adds a conditional probability of failing to observe.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::observe("look").output("seen").failure_to_observe_given("dark", 0.3)
    ///     .failure_to_observe(0.01).runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// let PlpBody::Observe(o) = &p.body else { unreachable!() };
    /// assert_eq!(o.failure_to_observe.values().count(), 2);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn failure_to_observe_given(
        mut self,
        condition: impl IntoExpr,
        probability: impl IntoDecimal,
    ) -> Self {
        self.push_prob("failure_to_observe", condition, probability, |b| {
            &mut b.failure_to_observe
        });
        self
    }

    /// Sets the probability that an observation is correct. Default: 1.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::observe("look").output("seen").correct(0.98)
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// let PlpBody::Observe(o) = &p.body else { unreachable!() };
    /// assert_eq!(o.correct, Given::Always("0.98".parse().unwrap()));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn correct(mut self, probability: impl IntoGivenDecimal) -> Self {
        self.set_prob("correct", probability, |b| &mut b.correct);
        self
    }

    /// Adds a conditional probability that an observation is correct.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::observe("look").output("seen").correct_given("lights_on", 0.99).correct(0.7)
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// let PlpBody::Observe(o) = &p.body else { unreachable!() };
    /// assert_eq!(o.correct.conditions().count(), 2);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn correct_given(
        mut self,
        condition: impl IntoExpr,
        probability: impl IntoDecimal,
    ) -> Self {
        self.push_prob("correct", condition, probability, |b| &mut b.correct);
        self
    }
}

impl PlpBuilder<DetectKind> {
    /// Sets the condition detected (required).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::detect("wall").condition("distance < 1").build()?;
    /// let PlpBody::Detect(d) = &p.body else { unreachable!() };
    /// assert_eq!(d.condition.to_string(), "distance < 1");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn condition(mut self, condition: impl IntoExpr) -> Self {
        let e = self.expr(condition, |p| p.field("condition"));
        self.body.condition = Some(e);
        self
    }

    /// Sets the probability that the condition, once true, is detected. Default: 1.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::detect("wall").condition("near").true_positive(0.97).build()?;
    /// let PlpBody::Detect(d) = &p.body else { unreachable!() };
    /// assert_eq!(d.true_positive, Given::Always("0.97".parse().unwrap()));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn true_positive(mut self, probability: impl IntoGivenDecimal) -> Self {
        self.set_prob("true_positive", probability, |b| &mut b.true_positive);
        self
    }

    /// Adds a conditional true-positive probability.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::detect("wall").condition("near").true_positive_given("foggy", 0.6).true_positive(0.97).build()?;
    /// let PlpBody::Detect(d) = &p.body else { unreachable!() };
    /// assert_eq!(d.true_positive.values().count(), 2);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn true_positive_given(
        mut self,
        condition: impl IntoExpr,
        probability: impl IntoDecimal,
    ) -> Self {
        self.push_prob("true_positive", condition, probability, |b| {
            &mut b.true_positive
        });
        self
    }

    /// Sets the rate, per time unit, of false detections while the condition is false.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::detect("wall").condition("near").false_positive_rate(0.01).build()?;
    /// let PlpBody::Detect(d) = &p.body else { unreachable!() };
    /// assert_eq!(d.false_positive_rate, Some("0.01".parse().unwrap()));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn false_positive_rate(mut self, rate: impl IntoDecimal) -> Self {
        let r = self.decimal(rate, |p| p.field("false_positive_rate"));
        self.body.false_positive_rate = Some(r);
        self
    }

    /// Sets how long detection takes once the condition holds (default: at once).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::detect("wall").condition("near").detection_time(Distribution::uniform(0.1, 0.3)).build()?;
    /// let PlpBody::Detect(d) = &p.body else { unreachable!() };
    /// assert!(d.detection_time.is_some());
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn detection_time(mut self, delay: impl Into<Given<Distribution>>) -> Self {
        self.set_dist(delay, |b| &mut b.detection_time);
        self
    }

    /// Adds a conditional detection time.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::detect("wall").condition("near")
    ///     .detection_time_given("foggy", Distribution::uniform(0.5, 1.0)).build()?;
    /// let PlpBody::Detect(d) = &p.body else { unreachable!() };
    /// assert_eq!(d.detection_time.as_ref().unwrap().conditions().count(), 1);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn detection_time_given(mut self, condition: impl IntoExpr, delay: Distribution) -> Self {
        self.push_dist("detection_time", condition, delay, |b| {
            &mut b.detection_time
        });
        self
    }
}

/// Configures one failure mode inside
/// [`PlpBuilder::failure_mode_with`]: its probability (fixed or conditional),
/// the effects that characterise it, and a doc.
///
/// ```
/// use plp_core::prelude::*;
/// let p = Plp::achieve("grasp").success_given("dry", 0.9).success(0.6)
///     .failure_mode_with("slip", |m| m.probability_given("dry", 0.1).probability(0.4).effect("dropped = true"))
///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
/// let PlpBody::Achieve(a) = &p.body else { unreachable!() };
/// assert_eq!(a.failure_modes[0].probability.values().count(), 2);
/// # Ok::<(), Diagnostics>(())
/// ```
#[derive(Debug, Clone)]
#[must_use]
pub struct FailureModeBuilder {
    name: String,
    probability: GivenAcc<Decimal>,
    effects: Vec<Assignment>,
    doc: String,
    base: ModelPath,
    errors: Diagnostics,
}

impl FailureModeBuilder {
    fn new(name: String, base: ModelPath) -> FailureModeBuilder {
        FailureModeBuilder {
            name,
            probability: GivenAcc::default(),
            effects: Vec::new(),
            doc: String::new(),
            base,
            errors: Diagnostics::new(),
        }
    }

    fn fail(&mut self, d: Diagnostic, path: ModelPath) {
        self.errors.push(d.at(path));
    }

    /// Sets the probability that a run ends in this mode (the fallback when
    /// conditional cases are also given).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("move").success(0.9).failure_mode_with("collision", |m| m.probability(0.1))
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn probability(mut self, probability: impl IntoGivenDecimal) -> Self {
        match probability.into_given() {
            Ok(g) => self.probability.set(g),
            Err(d) => {
                let at = self.base.clone().field("probability");
                self.fail(d, at);
            }
        }
        self
    }

    /// Adds a conditional probability of this mode.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("move").success_given("clear", 0.99)
    ///     .failure_mode_with("collision", |m| m.probability_given("clear", 0.01))
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn probability_given(
        mut self,
        condition: impl IntoExpr,
        probability: impl IntoDecimal,
    ) -> Self {
        let i = self.probability.next_index();
        let when = match condition.into_expr() {
            Ok(e) => e,
            Err(d) => {
                let p = self.base.clone().field("probability").index(i);
                self.fail(d, p);
                Expr::Bool(false)
            }
        };
        let value = match probability.into_decimal() {
            Ok(v) => v,
            Err(d) => {
                let p = self.base.clone().field("probability").index(i);
                self.fail(d, p);
                Decimal::ZERO
            }
        };
        self.probability.push(when, value);
        self
    }

    /// Adds assignments that hold after this failure (`"collision_alert = true"`).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("move").success(0.9)
    ///     .failure_mode_with("collision", |m| m.probability(0.1).effect("collision_alert = true"))
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn effect(mut self, assignments: impl IntoAssignments) -> Self {
        match assignments.into_assignments() {
            Ok(a) => self.effects.extend(a),
            Err(d) => {
                let at = self.base.clone().field("effects");
                self.fail(d, at);
            }
        }
        self
    }

    /// Describes the failure.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let p = Plp::achieve("move").success(0.9)
    ///     .failure_mode_with("collision", |m| m.probability(0.1).doc("Bumped into an obstacle."))
    ///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn doc(mut self, text: impl Into<String>) -> Self {
        self.doc = text.into();
        self
    }

    fn finish(mut self) -> (FailureMode, Diagnostics) {
        let probability = match std::mem::take(&mut self.probability).finish() {
            Some(p) => p,
            None => {
                let d = Diagnostic::error(
                    Code::MissingField,
                    format!("failure mode `{}` has no probability", self.name),
                )
                .with_help("give one with `.probability(0.1)`");
                let at = self.base.clone().field("probability");
                self.fail(d, at);
                Given::Always(Decimal::ZERO)
            }
        };
        (
            FailureMode {
                name: self.name,
                probability,
                effects: self.effects,
                doc: self.doc,
            },
            self.errors,
        )
    }
}
