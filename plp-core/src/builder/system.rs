//! The system builder: declarations, PLPs and control graphs, then one
//! [`build`](SystemBuilder::build) that reports every problem — the builder's
//! own (syntax, numbers, missing fields) and all of [`validate`]'s.

use crate::hash::HashSet;
use std::ops::RangeInclusive;

use super::convert::{IntoDecimal, IntoValue};
use super::graph::ControlGraphBuilder;
use super::plp::{PlpBuilder, PlpKindMarker};
use crate::diagnostic::{Diagnostic, Diagnostics, ModelPath, PathItem};
use crate::model::{Constant, ControlGraph, Plp, Resource, System, Value, VarType, Variable};
use crate::validate::validate;

/// Something [`SystemBuilder::plp`] accepts: a [`PlpBuilder`] or a ready [`Plp`].
///
/// ```
/// use plp_core::prelude::*;
/// let ready = Plp::achieve("a").runtime(Distribution::uniform(1.0, 2.0)).build()?;
/// let (plp, problems) = ready.into_plp();
/// assert!(problems.is_empty());
/// # Ok::<(), Diagnostics>(())
/// ```
pub trait IntoPlp {
    /// The PLP, and the problems recorded while building it.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let (plp, problems) = Plp::achieve("a").into_plp();
    /// assert_eq!(problems.len(), 1); // no runtime
    /// assert_eq!(plp.name, "a");
    /// ```
    fn into_plp(self) -> (Plp, Diagnostics);
}

impl IntoPlp for Plp {
    fn into_plp(self) -> (Plp, Diagnostics) {
        (self, Diagnostics::new())
    }
}

impl<K: PlpKindMarker> IntoPlp for PlpBuilder<K> {
    fn into_plp(self) -> (Plp, Diagnostics) {
        self.finish()
    }
}

/// Something [`SystemBuilder::graph`] accepts: a [`ControlGraphBuilder`] or a
/// ready [`ControlGraph`].
///
/// ```
/// use plp_core::prelude::*;
/// let (graph, problems) = ControlGraph::builder("s").launcher("n", |l| l.run("p")).into_graph();
/// assert_eq!(graph.root, "n");
/// assert!(problems.is_empty());
/// ```
pub trait IntoGraph {
    /// The graph, and the problems recorded while building it.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let (graph, problems) = ControlGraph::builder("empty").into_graph();
    /// assert!(problems.has_errors()); // no nodes, so no root
    /// ```
    fn into_graph(self) -> (ControlGraph, Diagnostics);
}

impl IntoGraph for ControlGraph {
    fn into_graph(self) -> (ControlGraph, Diagnostics) {
        (self, Diagnostics::new())
    }
}

impl IntoGraph for ControlGraphBuilder {
    fn into_graph(self) -> (ControlGraph, Diagnostics) {
        self.finish()
    }
}

/// A fluent builder of a [`System`].
///
/// Nothing stops at the first problem: every method records what is wrong and
/// carries on, and [`build`](SystemBuilder::build) returns all of it. Adding an
/// item costs the same whatever the system's size (checks that look across
/// items, such as duplicate names, run once, in validation).
///
/// ```
/// use plp_core::prelude::*;
/// let system = System::builder("door")
///     .bool_var("door_open", false)
///     .int_var("robot_location", 0..=5, 1)
///     .constant("doorway", 3)
///     .plp(Plp::achieve("open_door")
///         .precondition("robot_location == doorway && !door_open")
///         .goal("door_open = true")
///         .success(0.9)
///         .failure_mode("stuck", 0.1)
///         .runtime(Distribution::uniform(2.0, 5.0)))
///     .graph(ControlGraph::builder("script").launcher("open", |l| l.run("open_door")))
///     .build()?;
/// assert_eq!(system.plps.len(), 1);
/// # Ok::<(), Diagnostics>(())
/// ```
#[derive(Debug, Clone)]
#[must_use = "a system builder does nothing until it is built"]
pub struct SystemBuilder {
    system: System,
    errors: Diagnostics,
}

impl System {
    /// Starts building a system.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let builder: SystemBuilder = System::builder("door");
    /// ```
    pub fn builder(name: impl Into<String>) -> SystemBuilder {
        SystemBuilder {
            system: System {
                name: name.into(),
                ..System::default()
            },
            errors: Diagnostics::new(),
        }
    }
}

impl SystemBuilder {
    fn fail(&mut self, d: Diagnostic, path: ModelPath) {
        self.errors.push(d.at(path));
    }

    fn value(&mut self, v: impl IntoValue, path: impl FnOnce() -> ModelPath) -> Value {
        v.into_value().unwrap_or_else(|d| {
            self.fail(d, path());
            Value::Bool(false)
        })
    }

    /// Describes the system.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let s = System::builder("door").doc("Crossing a door.").build()?;
    /// assert_eq!(s.doc, "Crossing a door.");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn doc(mut self, text: impl Into<String>) -> Self {
        self.system.doc = text.into();
        self
    }

    /// Declares a boolean variable with its initial value.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let s = System::builder("door").bool_var("door_open", false).build()?;
    /// assert_eq!(s.variable("door_open").unwrap().ty, VarType::Bool);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn bool_var(mut self, name: impl Into<String>, initial: bool) -> Self {
        self.system
            .variables
            .push(Variable::new(name, VarType::Bool, initial));
        self
    }

    /// Declares an integer variable with its range and initial value.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let s = System::builder("door").int_var("robot_location", 0..=5, 1).build()?;
    /// assert_eq!(s.variable("robot_location").unwrap().ty, VarType::Int { lo: 0, hi: 5 });
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn int_var(
        mut self,
        name: impl Into<String>,
        range: RangeInclusive<i64>,
        initial: i64,
    ) -> Self {
        let ty = VarType::Int {
            lo: *range.start(),
            hi: *range.end(),
        };
        self.system.variables.push(Variable::new(name, ty, initial));
        self
    }

    /// Declares a real variable with its range, resolution (the smallest step)
    /// and initial value. Numbers are taken exactly as written (`0.5` is `0.5`).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let s = System::builder("robot").real_var("battery", 0.0..=100.0, 0.5, 80.0).build()?;
    /// assert_eq!(s.variable("battery").unwrap().ty.to_string(), "real[0, 100] step 0.5");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn real_var<T: IntoDecimal + Copy>(
        mut self,
        name: impl Into<String>,
        range: RangeInclusive<T>,
        resolution: T,
        initial: T,
    ) -> Self {
        let name = name.into();
        let num = |v: T, this: &mut SystemBuilder| {
            v.into_decimal().unwrap_or_else(|d| {
                this.fail(d, ModelPath::variable(name.clone()));
                crate::Decimal::ZERO
            })
        };
        let lo = num(*range.start(), &mut self);
        let hi = num(*range.end(), &mut self);
        let resolution = num(resolution, &mut self);
        let initial = num(initial, &mut self);
        let ty = VarType::Real { lo, hi, resolution };
        self.system.variables.push(Variable::new(name, ty, initial));
        self
    }

    /// Declares a ready-made variable (with a doc, say).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let v = Variable { doc: "Whether the door is open.".into(), ..Variable::new("door_open", VarType::Bool, false) };
    /// let s = System::builder("door").add_variable(v).build()?;
    /// assert_eq!(s.variables[0].doc, "Whether the door is open.");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn add_variable(mut self, variable: Variable) -> Self {
        self.system.variables.push(variable);
        self
    }

    /// Declares a named constant (`bool`, integer, `f64` taken exactly, or
    /// [`Decimal`](crate::Decimal)).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let s = System::builder("door").constant("doorway", 3).constant("speed", 0.5).build()?;
    /// assert_eq!(s.constant("doorway").unwrap().value, Value::from(3));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn constant(mut self, name: impl Into<String>, value: impl IntoValue) -> Self {
        let name = name.into();
        let value = self.value(value, || ModelPath::constant(name.clone()));
        self.system.constants.push(Constant::new(name, value));
        self
    }

    /// Declares a ready-made constant (with a doc, say).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let c = Constant { doc: "In front of the door.".into(), ..Constant::new("doorway", 3) };
    /// let s = System::builder("door").add_constant(c).build()?;
    /// assert_eq!(s.constants[0].doc, "In front of the door.");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn add_constant(mut self, constant: Constant) -> Self {
        self.system.constants.push(constant);
        self
    }

    /// Declares a resource of one unit (an arm, a camera).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let s = System::builder("robot").resource("arm").build()?;
    /// assert_eq!(s.resource("arm").unwrap().capacity, None);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn resource(mut self, name: impl Into<String>) -> Self {
        self.system.resources.push(Resource {
            name: name.into(),
            capacity: None,
            doc: String::new(),
        });
        self
    }

    /// Declares a resource with a capacity, for quantity requirements.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let s = System::builder("robot").resource_with_capacity("power", 10).build()?;
    /// assert_eq!(s.resource("power").unwrap().capacity, Some(Decimal::from(10)));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn resource_with_capacity(
        mut self,
        name: impl Into<String>,
        capacity: impl IntoDecimal,
    ) -> Self {
        let name = name.into();
        let capacity = match capacity.into_decimal() {
            Ok(c) => Some(c),
            Err(d) => {
                self.fail(d, ModelPath(vec![PathItem::Resource(name.clone())]));
                None
            }
        };
        self.system.resources.push(Resource {
            name,
            capacity,
            doc: String::new(),
        });
        self
    }

    /// Declares a ready-made resource (with a doc, say).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let r = Resource { name: "arm".into(), capacity: None, doc: "The left arm.".into() };
    /// let s = System::builder("robot").add_resource(r).build()?;
    /// assert_eq!(s.resources[0].doc, "The left arm.");
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn add_resource(mut self, resource: Resource) -> Self {
        self.system.resources.push(resource);
        self
    }

    /// Adds a PLP: a [`PlpBuilder`] (its problems join the system's) or a ready [`Plp`].
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let s = System::builder("door")
    ///     .bool_var("door_seen_open", false)
    ///     .plp(Plp::observe("is_door_open").output("door_seen_open").runtime(Distribution::uniform(1.0, 2.0)))
    ///     .graph(ControlGraph::builder("look").launcher("l", |l| l.run("is_door_open")))
    ///     .build()?;
    /// assert!(s.plp("is_door_open").is_some());
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn plp(mut self, plp: impl IntoPlp) -> Self {
        let (plp, errors) = plp.into_plp();
        self.errors.extend(errors);
        self.system.plps.push(plp);
        self
    }

    /// Adds several PLPs of one type (builders of one kind, or ready PLPs).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let steps = (1..=3).map(|i| Plp::achieve(format!("step_{i}")).runtime(Distribution::uniform(1.0, 2.0)));
    /// let s = System::builder("seq").plps(steps).build()?;
    /// assert_eq!(s.plps.len(), 3);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn plps<P: IntoPlp>(mut self, plps: impl IntoIterator<Item = P>) -> Self {
        for p in plps {
            let (plp, errors) = p.into_plp();
            self.errors.extend(errors);
            self.system.plps.push(plp);
        }
        self
    }

    /// Adds a control graph: a [`ControlGraphBuilder`] or a ready
    /// [`ControlGraph`]. A system may have several; all start at time 0.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let s = System::builder("two")
    ///     .plp(Plp::achieve("p").runtime(Distribution::constant(1.0)))
    ///     .plp(Plp::achieve("q").runtime(Distribution::constant(1.0)))
    ///     .graph(ControlGraph::builder("left").launcher("l", |l| l.run("p")))
    ///     .graph(ControlGraph::builder("right").launcher("r", |l| l.run("q")))
    ///     .build()?;
    /// assert_eq!(s.graphs.len(), 2);
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn graph(mut self, graph: impl IntoGraph) -> Self {
        let (graph, errors) = graph.into_graph();
        self.errors.extend(errors);
        self.system.graphs.push(graph);
        self
    }

    /// Builds and validates the system; warnings are dropped (use
    /// [`build_with_warnings`](Self::build_with_warnings) to keep them).
    ///
    /// # Errors
    /// Every problem the builder recorded plus everything
    /// [`validate`] reports, when any of them is an error.
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let err = System::builder("bad")
    ///     .plp(Plp::achieve("a").precondition("x ==").goal("y := ").runtime(Distribution::uniform(1.0, 2.0)))
    ///     .graph(ControlGraph::builder("g").launcher("n", |l| l.run("a")))
    ///     .build()
    ///     .unwrap_err();
    /// assert_eq!(err.len(), 2);
    /// assert_eq!(err.iter().next().unwrap().path.to_string(), "plp `a` › preconditions[0]");
    /// ```
    pub fn build(self) -> Result<System, Diagnostics> {
        self.build_with_warnings().map(|(system, _)| system)
    }

    /// Builds and validates the system, returning it with its warnings.
    ///
    /// Validation findings at a model element the builder already reported
    /// (the same path or one below it) are left out: they would only repeat
    /// the first problem through its placeholder.
    ///
    /// # Errors
    /// As [`build`](Self::build).
    ///
    /// ```
    /// use plp_core::prelude::*;
    /// let (system, warnings) = System::builder("ok").build_with_warnings()?;
    /// assert!(warnings.iter().all(|w| !w.is_error()));
    /// # Ok::<(), Diagnostics>(())
    /// ```
    pub fn build_with_warnings(self) -> Result<(System, Diagnostics), Diagnostics> {
        let SystemBuilder { system, mut errors } = self;
        let found = validate(&system);
        if errors.is_empty() {
            errors = found;
        } else {
            let flagged: HashSet<Vec<PathItem>> = errors.iter().map(|d| d.path.0.clone()).collect();
            for d in found {
                let repeats = (1..=d.path.0.len()).any(|n| flagged.contains(&d.path.0[..n]));
                if !repeats {
                    errors.push(d);
                }
            }
        }
        if errors.has_errors() {
            Err(errors)
        } else {
            Ok((system, errors))
        }
    }
}
