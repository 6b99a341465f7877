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
pub use graph::{
    Binding, CondBranch, ControlGraph, FailureEdge, Invocation, Join, Node, NodeKind, ProbBranch,
    Recovery,
};
pub use plp::{
    Achieve, ConcurrentModule, Detect, FAILURES, FailureLayout, FailureMode, Initially, Maintain,
    Observe, Outcome, Parameter, ParameterKind, Plp, PlpBody, PlpKind, Probability,
    ProgressMeasure, ResourceRequirement, ResourceUse, Termination, is_reserved_failure_name,
};
pub use system::System;
pub use variable::{Constant, Resource, Value, VarType, Variable};
