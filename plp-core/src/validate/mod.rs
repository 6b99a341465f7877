//! Validation of a model: every rule of the model, every diagnostic collected.
//!
//! (Being written: until it lands, `validate` accepts every system.)

use crate::diagnostic::Diagnostics;
use crate::model::System;

/// Checks a system and returns every problem found (errors and warnings).
pub fn validate(system: &System) -> Diagnostics {
    let _ = system;
    Diagnostics::new()
}
