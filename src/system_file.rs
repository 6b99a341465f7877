//! System documents: a system as a versioned JSON file (`<name>.plp.json`),
//! so that a system written in Rust can be given to the `plp` command.
//!
//! The document is one JSON object:
//!
//! ```json
//! {"format": "plp-system", "version": 1, "system": { … the serialised model … }}
//! ```
//!
//! `system` is [`System`] as serde writes it. Reading checks the wrapper, the
//! version, the model's shape (every error with its line and column) and
//! then validates the system like any other input: a hand-edited file gets
//! coded diagnostics, never a panic.
//!
//! ```
//! let door = plp::reference::door_crossing()?;
//! let text = plp::system_file::to_string(&door);
//! let (back, warnings) = plp::system_file::from_str(&text, "door.plp.json")?;
//! assert_eq!(back, door);
//! assert!(!warnings.has_errors());
//! let bad = plp::system_file::from_str("{\"format\": \"plp-system\", \"version\": 9}", "x.json");
//! assert_eq!(bad.unwrap_err().iter().next().unwrap().code, plp::Code::SystemDocument);
//! # Ok::<(), plp::Diagnostics>(())
//! ```

use std::path::Path;

use plp_core::diagnostic::SourceLocation;
use plp_core::model::System;
use plp_core::{Code, Diagnostic, Diagnostics};
use serde::{Deserialize, Serialize};

/// The `format` of a system document.
pub const FORMAT: &str = "plp-system";
/// The version this build writes and reads.
pub const VERSION: u32 = 1;

#[derive(Serialize)]
struct Document<'a> {
    format: &'static str,
    version: u32,
    system: &'a System,
}

#[derive(Deserialize)]
struct Header {
    format: Option<String>,
    version: Option<u32>,
}

#[derive(Deserialize)]
struct Body {
    system: System,
}

/// The document of a system, pretty-printed.
pub fn to_string(system: &System) -> String {
    let doc = Document {
        format: FORMAT,
        version: VERSION,
        system,
    };
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}

/// Writes the document of a system.
///
/// # Errors
/// `PLP0419` when the file cannot be written.
pub fn write(system: &System, path: impl AsRef<Path>) -> Result<(), Diagnostic> {
    let path = path.as_ref();
    std::fs::write(path, to_string(system) + "\n")
        .map_err(|e| Diagnostic::error(Code::Io, format!("cannot write `{}`: {e}", path.display())))
}

fn malformed(name: &str, message: String, e: Option<&serde_json::Error>) -> Diagnostics {
    let mut d = Diagnostic::error(Code::SystemDocument, format!("`{name}`: {message}"))
        .with_help("write it with plp::system_file::write (or plp::build), or fix the field named");
    if let Some(e) = e
        && e.line() > 0
    {
        d = d.in_file(SourceLocation {
            file: name.to_string(),
            line: e.line(),
            column: e.column(),
        });
    }
    Diagnostics::from(d)
}

/// Reads a system document's text: the system, validated, and its warnings.
///
/// # Errors
/// `PLP0420` for text that is not a system document of this version (with
/// the line and column of a JSON error); validation's errors.
pub fn from_str(text: &str, name: &str) -> Result<(System, Diagnostics), Diagnostics> {
    let system = parse(text, name)?;
    let findings = plp_core::validate::validate(&system);
    if findings.has_errors() {
        return Err(findings);
    }
    Ok((system, findings))
}

/// Reads a system document's text without validating the system (the
/// pipeline validates it as it validates every input).
///
/// # Errors
/// As [`from_str`], but for validation.
pub fn parse(text: &str, name: &str) -> Result<System, Diagnostics> {
    let header: Header = serde_json::from_str(text)
        .map_err(|e| malformed(name, format!("not a JSON object: {e}"), Some(&e)))?;
    if header.format.as_deref() != Some(FORMAT) {
        return Err(malformed(
            name,
            format!(
                "not a system document (its `format` is {}, not \"{FORMAT}\")",
                header
                    .format
                    .map_or("missing".to_string(), |f| format!("\"{f}\""))
            ),
            None,
        ));
    }
    match header.version {
        Some(VERSION) => {}
        v => {
            return Err(malformed(
                name,
                format!(
                    "version {} of the system document; this build reads version {VERSION}",
                    v.map_or("(missing)".to_string(), |v| v.to_string())
                ),
                None,
            ));
        }
    }
    let body: Body = serde_json::from_str(text)
        .map_err(|e| malformed(name, format!("not a system: {e}"), Some(&e)))?;
    Ok(body.system)
}

/// Reads a system document without validating it (see [`parse`]).
///
/// # Errors
/// `PLP0419` when the file cannot be read; as [`parse`].
pub fn read(path: impl AsRef<Path>) -> Result<System, Diagnostics> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| {
        Diagnostics::from(Diagnostic::error(
            Code::Io,
            format!("cannot read `{}`: {e}", path.display()),
        ))
    })?;
    parse(&text, &path.display().to_string())
}
