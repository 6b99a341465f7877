//! `plp`: Performance Level Profiles for robot software components.
//!
//! State what each component promises (a PLP: success and failure
//! probabilities, runtimes, preconditions, goals, side effects, concurrency
//! requirements) and how a script schedules the components (a control graph);
//! check the description, translate it into a network of probabilistic timed
//! automata, export it to UPPAAL and verify it.
//!
//! This facade re-exports the workspace crates; depend on it alone.
//!
//! ```
//! use plp::prelude::*;
//!
//! let system = System::builder("door")
//!     .bool_var("door_open", false)
//!     .plp(Plp::achieve("open_door")
//!         .precondition("!door_open")
//!         .goal("door_open = true")
//!         .success(0.9)
//!         .failure_mode("stuck", 0.1)
//!         .runtime(Distribution::uniform(2.0, 5.0)))
//!     .graph(ControlGraph::builder("script").launcher("open", |l| l.run("open_door")))
//!     .build()?;
//!
//! let analysis = plp::Analysis::new(&system, &["Pr[<=10](<> open_door.succeeded)"])?;
//! let mut xml = Vec::new();
//! analysis.write_uppaal(&mut xml, &plp::uppaal::WriteOptions::default())?;
//! assert!(String::from_utf8_lossy(&xml).contains("open_door"));
//! println!("{}", analysis.summary());
//! println!("{}", analysis.check(0, &plp::CheckOptions::default())?);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![forbid(unsafe_code)]

use std::fmt;

pub use plp_core as core;
pub use plp_core::*;
pub use plp_logs as logs;
pub use plp_uppaal as uppaal;
pub use plp_verify as verify;
pub use plp_xml as xml;

pub use plp_macros::{control_graph, plp, system, world};

#[doc(hidden)]
#[path = "private.rs"]
pub mod __private;
pub mod build;
mod cross_item;
pub mod pipeline;
pub mod simulated_log;
pub mod system_file;

pub mod analysis;
pub mod answer;

pub use analysis::Analysis;
pub use answer::{Answer, CheckOptions, Verdict};

/// Checks one query on a system, with the engine for its form (see
/// [`Analysis::check`]).
///
/// ```
/// let system = plp::reference::benchmarks::sequence(10).unwrap();
/// let answer = plp::check(&system, "Pr[<=30](<> node_sequential_00001.done)", &Default::default()).unwrap();
/// let (lo, hi) = answer.statistical().unwrap().interval;
/// assert!(lo <= 0.999f64.powi(10) && 0.999f64.powi(10) <= hi, "{answer}");
/// let answer = plp::check(&system, "E<> node_sequential_00001.done", &Default::default()).unwrap();
/// assert_eq!(answer.verdict(), plp::Verdict::Satisfied);
/// ```
///
/// # Errors
/// As [`Analysis::new`] and [`Analysis::check`].
pub fn check(
    system: &model::System,
    query: &str,
    options: &CheckOptions,
) -> Result<Answer, Diagnostics> {
    Analysis::new(system, &[query])?.check(0, options)
}

/// Asserts in a test that a probability lies above (`>=`) or below (`<=`) a
/// threshold, decided by Wald's sequential test with the default (or the
/// given) statistical options and a fixed seed. On failure it panics with the
/// estimate, the interval, the runs, the seed, and how to replay a failing run.
///
/// ```
/// let system = plp::reference::benchmarks::sequence(10).unwrap();
/// plp::assert_probability!(system, "Pr[<=30](<> node_sequential_00001.done)" >= 0.95);
/// plp::assert_probability!(system, "Pr[<=30](<> move_forward_00003.failed)" <= 0.05);
/// ```
#[macro_export]
macro_rules! assert_probability {
    ($system:expr, $q:literal >= $theta:expr) => {
        $crate::assert_probability!($system, $q >= $theta, $crate::verify::Options::default())
    };
    ($system:expr, $q:literal <= $theta:expr) => {
        $crate::assert_probability!($system, $q <= $theta, $crate::verify::Options::default())
    };
    ($system:expr, $q:literal >= $theta:expr, $opts:expr) => {
        $crate::__private::assert_probability(&$system, $q, ">=", $theta, &$opts)
    };
    ($system:expr, $q:literal <= $theta:expr, $opts:expr) => {
        $crate::__private::assert_probability(&$system, $q, "<=", $theta, &$opts)
    };
}

/// Sizes of a translated system.
#[derive(Debug, Clone)]
pub struct Summary {
    /// The system's name.
    pub name: String,
    /// Counts of the network.
    pub stats: ir::Stats,
    /// Clock ticks per time unit.
    pub ticks: u64,
    /// Units per real value.
    pub value_scale: u64,
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "system `{}`", self.name)?;
        writeln!(f, "  {}", self.stats)?;
        write!(
            f,
            "  time scale: {} tick(s) per time unit; reals in units of 1/{}",
            self.ticks, self.value_scale
        )
    }
}

/// The README's examples, compiled and run as doc tests.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

/// Everything a user of the builder needs, plus [`Analysis`] and what
/// checking needs.
pub mod prelude {
    pub use crate::{Analysis, Answer, CheckOptions, Verdict};
    pub use plp_core::prelude::*;
}
