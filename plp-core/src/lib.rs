//! `plp-core`: what a PLP system *is*.
//!
//! This crate holds the model of Performance Level Profiles (PLPs) and control
//! graphs, the expression language shared by conditions, assignments and query
//! predicates, the builder API, validation with coded diagnostics, the query
//! language, the network of probabilistic timed automata (the IR), and the
//! translation from model to IR. It does no I/O and draws no random numbers.
//!
//! Most users depend on the facade crate `plp`, which re-exports everything here.

#![forbid(unsafe_code)]

pub mod builder;
pub mod decimal;
pub mod diagnostic;
pub mod expr;
pub mod hash;
pub mod ir;
pub mod model;
pub mod query;
pub mod reference;
pub mod special;
pub mod suggest;
pub mod translate;
pub mod validate;

pub use builder::prelude;
pub use builder::{ControlGraphBuilder, PlpBuilder, SystemBuilder};
pub use decimal::Decimal;
pub use diagnostic::{Code, Diagnostic, Diagnostics, ModelPath, OmittedWarnings, Severity};
pub use query::{Query, parse_query};
