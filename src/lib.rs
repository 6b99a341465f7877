//! `plp`: Performance Level Profiles for robot software components.
//!
//! State what each component promises (a PLP: success and failure
//! probabilities, runtimes, preconditions, goals, side effects, concurrency
//! requirements) and how a script schedules the components (a control graph);
//! check the description, translate it into a network of probabilistic timed
//! automata, export it to UPPAAL and verify it.
//!
//! This facade re-exports the workspace crates; depend on it alone.

#![forbid(unsafe_code)]

pub use plp_core as core;
pub use plp_core::*;
