//! Reference systems, built with the [builder API](crate::builder): the
//! examples of the paper and of the original tool, and the two benchmark
//! families of its evaluation. Tests, benches, examples and the command line
//! use them as fixed, well-understood inputs, and the functions next to them
//! give the exact answers where they are known (the ground truth of the
//! statistical and symbolic engines' tests).
//!
//! - [`door_crossing`]: the paper's Fig. 4 (go to a door, look, open it if
//!   closed, go through), with the numbers documented there.
//! - [`door_and_key`]: the original tool's `Examples/example_02` (a locked door
//!   and a key), field for field.
//! - [`fetch`]: a mobile manipulator that retries a slipped grasp while
//!   holding its arm steady (recovery, and two PLPs started together).
//! - [`benchmarks::tree`] and [`benchmarks::sequence`]: the paper's
//!   "comprehensive" probability tree of height H and its "scalability"
//!   sequence of N PLPs, with the original generators' exact names.
//!
//! Every constructor returns `Result<System, Diagnostics>`: the systems are
//! fixed and tested to build without errors, so in practice the result is
//! `Ok`; the `Result` carries what [`validate`](crate::validate::validate)
//! would say should a future rule reject one, and the benchmark constructors
//! reject sizes they cannot build (see [`benchmarks::MAX_TREE_HEIGHT`]).
//!
//! ```
//! let system = plp_core::reference::door_crossing()?;
//! assert_eq!(system.graphs[0].name, "cross_door");
//! # Ok::<(), plp_core::Diagnostics>(())
//! ```

pub mod benchmarks;
mod door;
mod fetch;

pub use fetch::{FETCH_GRASP_RETRIES, FETCH_MAX_DURATION, fetch, fetch_done_probability};

pub use door::{
    DOOR_AND_KEY_MAX_DURATION, DOOR_CROSSING_MAX_DURATION, door_and_key,
    door_and_key_reach_probability, door_crossing, door_crossing_reach_probability,
    door_crossing_wrong_belief_probability,
};
