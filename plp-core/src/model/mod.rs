//! The PLP model: everything a system *is*, before any translation.
//!
//! A [`System`] holds declared [`Variable`]s and [`Constant`]s, shared
//! [`Resource`]s, the [`Plp`]s of its components and one or more
//! [`ControlGraph`]s that schedule them. Every type is plain data with public
//! fields and serde support; build systems with the builder API
//! ([`crate::builder`]), from the original tool's XML (`plp-xml`), or from the
//! `#[plp]` macros, and check them with [`crate::validate`].
//!
//! Numbers are exact [`Decimal`](crate::Decimal)s in the user's units: times in
//! time units, probabilities in [0, 1].

mod distribution;
mod graph;
mod plp;
mod system;
mod variable;

pub use distribution::{Case, Distribution, Given};
pub use graph::{Binding, CondBranch, ControlGraph, Invocation, Join, Node, NodeKind, ProbBranch};
pub use plp::{
    Achieve, ConcurrentModule, Detect, FailureMode, Initially, Maintain, Observe, Parameter,
    ParameterKind, Plp, PlpBody, PlpKind, Probability, ProgressMeasure, ResourceRequirement,
    ResourceUse, Termination,
};
pub use system::System;
pub use variable::{Constant, Resource, Value, VarType, Variable};
