//! The door-crossing robot, written with the `plp` macros.
//!
//! - [`system`] holds the world, the three components with their PLPs, the
//!   control graph and the system with its `#[verify]` tests;
//! - `build.rs` compiles the same file and writes `door.xml` (an UPPAAL
//!   model with [`system::QUERIES`]) into `OUT_DIR`; [`UPPAAL_XML`] is that file.
//!
//! `cargo test -p door-robot` runs the generated probability tests.

pub mod system;

/// The UPPAAL model written by the build script.
pub const UPPAAL_XML: &str = include_str!(concat!(env!("OUT_DIR"), "/door.xml"));
