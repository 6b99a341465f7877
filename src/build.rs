//! Writing UPPAAL files and system documents from a build script.
//!
//! Macros never write files. A crate that wants its systems as UPPAAL models
//! calls [`write_uppaal`] from `build.rs`; the file lands in `OUT_DIR` (or
//! wherever [`write_uppaal_to`] is told), next to the system's document
//! `<system name>.plp.json` ([`crate::system_file`]), which every `plp`
//! command takes as its system (`plp verify target/…/door_crossing.plp.json
//! --query …`). A build script cannot use the crate's own items, so the
//! system is shared through a module file both compile — `#[path =
//! "src/system.rs"] mod system;` in `build.rs`, `mod system;` in the crate
//! (see `examples/door-robot`).
//!
//! [`write_uppaal`] tells Cargo where the files are: a `cargo:warning` line
//! with both paths (shown when the build script runs), and the environment
//! variables `PLP_UPPAAL_<NAME>` and `PLP_SYSTEM_<NAME>` (the system's name
//! in upper case) for the crate, so its code and tests find them with
//! `env!("PLP_SYSTEM_DOOR_CROSSING")`.
//!
//! ```no_run
//! // build.rs
//! # fn door() -> plp::model::System { plp::reference::door_crossing().expect("builds") }
//! fn main() {
//!     let path = plp::build::write_uppaal(door(), &["Pr[<=30](<> cross_door.done)"], "door.xml")
//!         .unwrap_or_else(|e| panic!("{e}"));
//!     println!("cargo:rerun-if-changed=src/system.rs");
//!     println!("cargo:warning=wrote {}", path.display());
//! }
//! ```

use std::fmt;
use std::path::{Path, PathBuf};

use crate::pipeline::{Pipeline, Source};
use plp_core::Diagnostics;
use plp_core::model::System;

/// Why a build-script export failed.
#[derive(Debug)]
pub enum BuildError {
    /// `OUT_DIR` is not set (not running inside a build script).
    NoOutDir,
    /// The system or a query is invalid.
    Model(Diagnostics),
    /// The file could not be written.
    Write(plp_uppaal::WriteError),
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::NoOutDir => f.write_str(
                "OUT_DIR is not set: call this from a build script, or use write_uppaal_to",
            ),
            BuildError::Model(ds) => write!(f, "the system cannot be exported:\n{ds}"),
            BuildError::Write(e) => write!(f, "cannot write the UPPAAL file: {e}"),
        }
    }
}

impl std::error::Error for BuildError {}

/// Translates `system`, and writes it with `queries` as `OUT_DIR/<file_name>`,
/// and its document as `OUT_DIR/<system name>.plp.json`; returns the UPPAAL
/// file's path, and tells Cargo both (see the [module](self) docs).
///
/// # Errors
/// [`BuildError`]: no `OUT_DIR`, an invalid system or query, an I/O error.
pub fn write_uppaal(
    system: System,
    queries: &[&str],
    file_name: &str,
) -> Result<PathBuf, BuildError> {
    let dir = std::env::var_os("OUT_DIR").ok_or(BuildError::NoOutDir)?;
    let dir = Path::new(&dir);
    let key = env_key(&system.name);
    let document = dir.join(document_name(&system));
    let path = write_uppaal_to(dir, system, queries, file_name)?;
    println!("cargo:rustc-env=PLP_UPPAAL_{key}={}", path.display());
    println!("cargo:rustc-env=PLP_SYSTEM_{key}={}", document.display());
    println!(
        "cargo:warning=plp: wrote {} and {}",
        path.display(),
        document.display()
    );
    Ok(path)
}

/// The file name of a system's document: `<name>.plp.json`.
pub fn document_name(system: &System) -> String {
    format!("{}.plp.json", system.name)
}

/// A system's name as an environment variable's suffix: upper case, every
/// character that is not a letter or digit as `_` (`door-crossing` →
/// `DOOR_CROSSING`).
fn env_key(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_uppercase()
            } else {
                '_'
            }
        })
        .collect()
}

/// As [`write_uppaal`], into a chosen folder (created if missing), without
/// telling Cargo.
///
/// ```
/// let dir = std::env::temp_dir().join("plp-build-doc");
/// let system = plp::reference::door_crossing()?;
/// let path = plp::build::write_uppaal_to(&dir, system.clone(), &["Pr[<=30](<> cross_door.done)"], "door.xml")?;
/// let xml = std::fs::read_to_string(&path)?;
/// assert!(plp::uppaal::check_document(&xml).iter().all(|d| !d.is_error()));
/// let document = dir.join(plp::build::document_name(&system));
/// assert_eq!(plp::system_file::read(&document)?, system);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// As [`write_uppaal`].
pub fn write_uppaal_to(
    dir: &Path,
    system: System,
    queries: &[&str],
    file_name: &str,
) -> Result<PathBuf, BuildError> {
    std::fs::create_dir_all(dir).map_err(|e| BuildError::Write(plp_uppaal::WriteError::from(e)))?;
    crate::system_file::write(&system, dir.join(document_name(&system)))
        .map_err(|d| BuildError::Model(Diagnostics::from(d)))?;
    let path = dir.join(file_name);
    Pipeline::new()
        .queries(queries.iter().copied())
        .compile(
            Source::System(system),
            &path,
            &plp_uppaal::WriteOptions::default(),
            &mut (),
        )
        .map_err(BuildError::Model)?;
    Ok(path)
}
