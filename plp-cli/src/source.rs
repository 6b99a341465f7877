//! Where a command's system comes from: a built-in example or benchmark, or
//! the original tool's three inputs (PLP directory, control graph,
//! configurations).

use std::path::PathBuf;

use clap::Args;
use plp::model::System;
use plp::reference::{self, benchmarks};
use plp::{Code, Diagnostic, Diagnostics};

/// The built-in systems, as named on the command line.
pub const BUILT_IN: &str = "door, door_and_key, fetch, tree:<H>, sequence:<N>";

/// Which system a command works on.
#[derive(Args, Debug, Clone)]
pub struct SourceArgs {
    /// A built-in system: door, door_and_key, fetch, tree:<H>, sequence:<N>.
    #[arg(long, value_name = "NAME", conflicts_with = "inputs")]
    pub example: Option<String>,
    /// The original tool's inputs: PLP directory, control graph, configurations.
    #[arg(num_args = 3, value_names = ["PLP_DIR", "CONTROL_GRAPH", "CONFIGURATIONS"])]
    pub inputs: Vec<PathBuf>,
}

/// A loaded system and the warnings found while loading it.
pub struct Loaded {
    pub system: System,
    pub warnings: Diagnostics,
    /// Discretisation windows suggested by the inputs' settings.
    pub windows: Option<u32>,
}

impl SourceArgs {
    /// Loads the system, validating it.
    pub fn load(&self) -> Result<Loaded, Diagnostics> {
        if let Some(name) = &self.example {
            let system = built_in(name)?;
            return Ok(Loaded {
                system,
                warnings: Diagnostics::new(),
                windows: None,
            });
        }
        let [dir, graph, config] = self.inputs.as_slice() else {
            return Err(Diagnostics::from(
                Diagnostic::error(Code::MissingField, "no system given")
                    .with_help(format!(
                        "give PLP_DIR CONTROL_GRAPH CONFIGURATIONS, or --example with one of: {BUILT_IN}"
                    )),
            ));
        };
        let project = plp::xml::load_project_with(dir, graph, config, &crate::load_options())?;
        // The loader's warnings, then validation's findings.
        let mut warnings = project.warnings;
        warnings.append(plp::validate::validate(&project.system));
        if warnings.has_errors() {
            return Err(warnings);
        }
        Ok(Loaded {
            system: project.system,
            warnings,
            windows: Some(project.settings.discretisation_intervals),
        })
    }
}

/// Builds a built-in system by name (`door`, `door_and_key`, `fetch`, `tree:3`, `sequence:700`).
pub fn built_in(name: &str) -> Result<System, Diagnostics> {
    let unknown = || {
        Diagnostics::from(
            Diagnostic::error(
                Code::UnknownName,
                format!("no built-in system named `{name}`"),
            )
            .with_help(format!("choose one of: {BUILT_IN}")),
        )
    };
    let size = |text: &str| text.parse::<u32>().map_err(|_| unknown());
    match name.split_once(':') {
        None if name == "door" => reference::door_crossing(),
        None if name == "door_and_key" => reference::door_and_key(),
        None if name == "fetch" => reference::fetch(),
        Some(("tree", h)) => benchmarks::tree(size(h)?),
        Some(("sequence", n)) => benchmarks::sequence(size(n)?),
        _ => Err(unknown()),
    }
}
