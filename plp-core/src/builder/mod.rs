//! The builder API: the typed, fluent front door for describing a system in Rust.
//!
//! Start with [`System::builder`](crate::model::System::builder), declare
//! variables, constants and resources, add PLPs made with
//! [`Plp::achieve`](crate::model::Plp::achieve) / `maintain` / `observe` /
//! `detect`, add one or more control graphs made with
//! [`ControlGraph::builder`](crate::model::ControlGraph::builder), and
//! [`build`](SystemBuilder::build):
//!
//! ```
//! use plp_core::prelude::*;
//!
//! let system = System::builder("door")
//!     .bool_var("door_open", false)
//!     .bool_var("door_seen_open", false)
//!     .int_var("robot_location", 0..=5, 1)
//!     .real_var("battery", 0.0..=100.0, 0.5, 80.0)
//!     .constant("doorway", 3)
//!     .resource("arm")
//!     .plp(Plp::achieve("open_door")
//!         .doc("Pushes the door open.")
//!         .requires_exclusive("arm")
//!         .precondition("robot_location == doorway && !door_open")
//!         .goal("door_open = true")
//!         .success(0.9)
//!         .failure_mode("stuck", 0.05)
//!         .runtime(Distribution::uniform(2.0, 5.0))
//!         .failure_runtime(Distribution::uniform(1.0, 2.0)))
//!     .plp(Plp::achieve("move_to")
//!         .input("destination", VarType::Int { lo: 0, hi: 5 })
//!         .goal("robot_location = destination")
//!         .success(0.99)
//!         .runtime(Distribution::normal(10.0, 2.0)))
//!     .plp(Plp::observe("is_door_open")
//!         .output("door_seen_open")
//!         .ground_truth("door_open")
//!         .correct(0.98)
//!         .runtime(Distribution::uniform(1.0, 2.0)))
//!     .graph(ControlGraph::builder("cross_door")
//!         .launcher("go_to_door", |l| l.run_with("move_to", [("destination", "doorway")]).run("is_door_open").then("decide"))
//!         .conditional("decide", |c| c.branch("door_seen_open", "go_through").branch("!door_seen_open", "open"))
//!         .launcher("open", |l| l.run("open_door").then("go_through"))
//!         .launcher("go_through", |l| l.run_with("move_to", [("destination", "4")]))
//!         .root("go_to_door"))
//!     .build()?;
//! assert_eq!(system.plps.len(), 3);
//! assert_eq!(system.graphs[0].nodes.len(), 4);
//! # Ok::<(), Diagnostics>(())
//! ```
//!
//! **Inputs.** Wherever the model wants an expression, an assignment list or
//! side effects, pass text (parsed with [`crate::expr`]'s syntax) or a built
//! value ([`IntoExpr`], [`IntoAssignments`], [`IntoEffects`]). Probabilities and
//! times take `f64` (converted exactly as it prints: `0.999` stays `0.999`), an
//! integer, decimal text or a [`Decimal`](crate::Decimal) ([`IntoDecimal`]);
//! conditional values take `_given(condition, value)` cases, first match wins,
//! and a fixed value given as well is the fallback tried last.
//!
//! **Errors.** No method panics or stops: each records what is wrong at the
//! [`ModelPath`](crate::diagnostic::ModelPath) of the field (`plp `open_door` ›
//! preconditions[0]`), keeping the text and span of a parse error, and
//! [`SystemBuilder::build`] returns all of them together with everything
//! [`validate`](crate::validate::validate) finds. Errors make the build fail;
//! warnings alone do not ([`SystemBuilder::build_with_warnings`] returns them).
//!
//! ```
//! use plp_core::prelude::*;
//! let err = System::builder("typos")
//!     .int_var("robot_location", 0..=5, 0)
//!     .bool_var("door_open", false)
//!     .plp(Plp::achieve("open_door")
//!         .precondition("robot_location == && door_open")
//!         .goal("door_open == true")
//!         .runtime(Distribution::uniform(2.0, 5.0)))
//!     .graph(ControlGraph::builder("g")
//!         .conditional("decide", |c| c.branch("door_open)", "open"))
//!         .launcher("open", |l| l.run("open_door")))
//!     .build()
//!     .unwrap_err();
//! let paths: Vec<String> = err.iter().map(|d| d.path.to_string()).collect();
//! assert_eq!(paths, [
//!     "plp `open_door` › preconditions[0]",
//!     "plp `open_door` › goal",
//!     "graph `g` › node `decide` › branches[0] › condition",
//! ]);
//! ```
//!
//! **Cost.** Adding an item never looks at the other items, so building is
//! linear in the size of the system (the benchmark systems of
//! [`crate::reference::benchmarks`] have 90,000 automata).
//!
//! **Shape.** One generic [`PlpBuilder<K>`] holds the fields every PLP has; the
//! kind marker `K` ([`AchieveKind`], [`MaintainKind`], [`ObserveKind`],
//! [`DetectKind`]) unlocks the kind's own methods, and the marker traits
//! [`WithOutcomes`], [`WithRuntimes`], [`WithSuccessTermination`] share the
//! methods of fields several kinds have. Nodes work the same way with
//! [`NodeBuilder<K>`].
//!
//! **Back to source.** [`code`] prints a PLP as the builder calls that
//! rebuild it, and as the `#[plp::plp(…)]` attribute of the macros.

pub mod code;
mod convert;
mod graph;
mod plp;
mod system;

pub use convert::{
    IntoAssignments, IntoDecimal, IntoEffects, IntoExpr, IntoGivenDecimal, IntoValue,
};
pub use graph::{
    ConcurrentBuilder, ConcurrentKind, ConditionalBuilder, ConditionalKind, ControlGraphBuilder,
    FallbackBuilder, FallbackKind, LauncherBuilder, LauncherKind, NodeBuilder,
    ProbabilisticBuilder, ProbabilisticKind, RunBuilder, RunsKind,
};
pub use plp::{
    AchieveBuilder, AchieveKind, DetectBuilder, DetectKind, FailureModeBuilder, MaintainBuilder,
    MaintainKind, ObserveBuilder, ObserveKind, PlpBuilder, PlpKindMarker, WithOutcomes,
    WithRuntimes, WithSuccessTermination,
};
pub use system::{IntoGraph, IntoPlp, SystemBuilder};

/// Everything a builder user needs, in one import: `use plp_core::prelude::*;`.
///
/// ```
/// use plp_core::prelude::*;
/// let s: Result<System, Diagnostics> = System::builder("empty").build();
/// assert!(s.is_ok());
/// ```
pub mod prelude {
    pub use super::{
        AchieveBuilder, ConcurrentBuilder, ConditionalBuilder, ControlGraphBuilder, DetectBuilder,
        FailureModeBuilder, FallbackBuilder, IntoAssignments, IntoDecimal, IntoEffects, IntoExpr,
        IntoGivenDecimal, IntoGraph, IntoPlp, IntoValue, LauncherBuilder, MaintainBuilder,
        NodeBuilder, ObserveBuilder, PlpBuilder, ProbabilisticBuilder, RunBuilder, SystemBuilder,
    };
    pub use crate::decimal::Decimal;
    pub use crate::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath, Severity};
    pub use crate::expr::{Assignment, Effect, Expr};
    pub use crate::model::{
        Achieve, Binding, Case, ConcurrentModule, CondBranch, Constant, ControlGraph, Detect,
        Distribution, FailureEdge, FailureMode, Given, Initially, Invocation, Join, Maintain, Node,
        NodeKind, Observe, Parameter, ParameterKind, Plp, PlpBody, PlpKind, ProbBranch,
        ProgressMeasure, Recovery, Resource, ResourceRequirement, ResourceUse, System, Termination,
        Value, VarType, Variable,
    };
}
