//! The door-crossing robot, written with the `plp` macros.
//!
//! - [`system`] holds the world, the three components with their PLPs, the
//!   control graph and the system with its `#[verify]` tests;
//! - `build.rs` compiles the same file and writes `door.xml` (an UPPAAL
//!   model with [`system::QUERIES`]) into `OUT_DIR`; [`UPPAAL_XML`] is that
//!   file. Beside it, `door_crossing.plp.json` is the system for the `plp`
//!   command (`plp verify "$PATH" --query …`); the build prints both paths,
//!   and `env!("PLP_SYSTEM_DOOR_CROSSING")` is the document's.
//!
//! `cargo test -p door-robot` runs the generated probability tests.

pub mod system;

/// The UPPAAL model written by the build script.
pub const UPPAAL_XML: &str = include_str!(concat!(env!("OUT_DIR"), "/door.xml"));
