//! Where a command's system comes from: a built-in example or benchmark, or
//! the original tool's three inputs (PLP directory, control graph,
//! configurations).

use std::path::PathBuf;

use clap::Args;
use plp::model::System;
use plp::pipeline::Source;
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
    /// A system document (`<name>.plp.json`, written by `plp::build` or
    /// `plp::system_file::write`), or the original tool's inputs: PLP
    /// directory, control graph, configurations.
    #[arg(num_args = 1..=3, value_names = ["SYSTEM.plp.json | PLP_DIR", "CONTROL_GRAPH", "CONFIGURATIONS"])]
    pub inputs: Vec<PathBuf>,
}

impl SourceArgs {
    /// The system these arguments name, for the pipeline.
    pub fn source(&self) -> Result<Source, Diagnostics> {
        self.given()?.ok_or_else(|| {
            Diagnostics::from(
                Diagnostic::error(Code::MissingField, "no system given").with_help(format!(
                    "give SYSTEM.plp.json, or PLP_DIR CONTROL_GRAPH CONFIGURATIONS, or --example with one of: {BUILT_IN}"
                )),
            )
        })
    }

    /// The system these arguments name, if they name one.
    pub fn given(&self) -> Result<Option<Source>, Diagnostics> {
        if let Some(name) = &self.example {
            return Ok(Some(Source::System(built_in(name)?)));
        }
        Ok(match self.inputs.as_slice() {
            [] => None,
            [document] => Some(Source::Document(document.clone())),
            [dir, graph, config] => Some(Source::OriginalFormat {
                plp_dir: dir.clone(),
                control_graph: graph.clone(),
                configurations: config.clone(),
            }),
            _ => {
                return Err(Diagnostics::from(
                    Diagnostic::error(Code::MissingField, "two system inputs given").with_help(
                        "give a system document, or PLP_DIR CONTROL_GRAPH CONFIGURATIONS",
                    ),
                ));
            }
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
