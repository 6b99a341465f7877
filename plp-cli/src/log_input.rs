//! What `plp learn` and `plp monitor` read: an execution log (its format,
//! topic, time scale, what to do with bad records) and, optionally, the
//! system it is a log of (a built-in, or the original tool's three inputs).

use std::path::PathBuf;

use clap::Args;
use plp::logs::read::{Format, ReadOptions};
use plp::model::System;
use plp::pipeline::{Pipeline, Source};
use plp::{Code, Diagnostic, Diagnostics};

/// The log and how to read it.
#[derive(Args, Debug, Clone)]
pub struct LogArgs {
    /// The execution log: JSON Lines (.jsonl), CSV (.csv) or MCAP (.mcap);
    /// `-` reads JSON Lines or CSV from stdin (with --format).
    #[arg(value_name = "LOG")]
    pub log: PathBuf,
    /// The log's format, when its extension does not tell: jsonl, csv or mcap.
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// The MCAP topic of the events.
    #[arg(long, value_name = "TOPIC", default_value = "/plp/events")]
    pub topic: String,
    /// Multiply the log's times by this to get the model's time units
    /// (e.g. 1e-9 for nanoseconds when the model counts seconds).
    #[arg(long, value_name = "S", default_value_t = 1.0)]
    pub time_scale: f64,
    /// Count bad records (and unmatched or unknown ones) as warnings and go
    /// on, instead of stopping at the first.
    #[arg(long)]
    pub skip_bad: bool,
}

impl LogArgs {
    /// The reader's options.
    pub fn read_options(&self) -> Result<ReadOptions, Diagnostics> {
        let format = match &self.format {
            None => None,
            Some(f) => Some(f.parse::<Format>().map_err(|e| {
                Diagnostics::from(
                    Diagnostic::error(Code::LogOption, format!("--format {f}: {e}"))
                        .with_help("give jsonl, csv or mcap"),
                )
            })?),
        };
        if !(self.time_scale.is_finite() && self.time_scale > 0.0) {
            return Err(Diagnostics::from(
                Diagnostic::error(
                    Code::LogOption,
                    format!(
                        "--time-scale is {}; it must be a positive number",
                        self.time_scale
                    ),
                )
                .with_help("1e-9 converts nanoseconds to seconds"),
            ));
        }
        Ok(ReadOptions {
            format,
            topic: self.topic.clone(),
            time_scale: self.time_scale,
            skip_bad: self.skip_bad,
        })
    }
}

/// The system a log is read against.
#[derive(Args, Debug, Clone)]
pub struct LogSystemArgs {
    /// A built-in system: door, door_and_key, fetch, tree:<H>, sequence:<N>.
    #[arg(long, value_name = "NAME", conflicts_with = "inputs")]
    pub example: Option<String>,
    /// A system document (`<name>.plp.json`), or the original tool's
    /// inputs: PLP directory, control graph, configurations.
    #[arg(num_args = 1..=3, value_names = ["SYSTEM.plp.json | PLP_DIR", "CONTROL_GRAPH", "CONFIGURATIONS"])]
    pub inputs: Vec<PathBuf>,
}

impl LogSystemArgs {
    /// The checked system, if one is given (its warnings printed).
    pub fn system(&self) -> Result<Option<System>, Diagnostics> {
        let source = if let Some(name) = &self.example {
            Source::System(crate::source::built_in(name)?)
        } else {
            match self.inputs.as_slice() {
                [] => return Ok(None),
                [document] => Source::Document(document.clone()),
                [dir, graph, config] => Source::OriginalFormat {
                    plp_dir: dir.clone(),
                    control_graph: graph.clone(),
                    configurations: config.clone(),
                },
                _ => {
                    return Err(Diagnostics::from(
                        Diagnostic::error(Code::MissingField, "two system inputs given").with_help(
                            "give a system document, or PLP_DIR CONTROL_GRAPH CONFIGURATIONS",
                        ),
                    ));
                }
            }
        };
        let (system, warnings) = Pipeline::new()
            .load_options(crate::load_options())
            .checked_system(source, &mut ())?;
        if !warnings.is_empty() {
            crate::print_diagnostics(&warnings);
        }
        Ok(Some(system))
    }

    /// The system, which this command needs.
    pub fn required(&self, command: &str) -> Result<System, Diagnostics> {
        self.system()?.ok_or_else(|| {
            Diagnostics::from(
                Diagnostic::error(Code::MissingField, format!("`plp {command}` needs a system"))
                    .with_help(format!(
                        "give SYSTEM.plp.json or PLP_DIR CONTROL_GRAPH CONFIGURATIONS after the log, or --example with one of: {}",
                        crate::source::BUILT_IN
                    )),
            )
        })
    }
}

/// Reads a log into `push`, counting what `push` rejects as skipped when
/// `skip_bad` is set (each a warning), else stopping at it. Returns the
/// records read, the records skipped, and the warnings.
pub fn read(
    args: &LogArgs,
    mut push: impl FnMut(plp::logs::Event, u64) -> Result<(), Diagnostic>,
) -> Result<(u64, u64, Diagnostics), Diagnostics> {
    let opts = args.read_options()?;
    let mut rejected: Option<Diagnostic> = None;
    let mut extra_skipped = 0u64;
    let mut warnings = Diagnostics::new();
    let summary = plp::logs::read::read_events(&args.log, &opts, |event, record| {
        if rejected.is_some() {
            return;
        }
        if let Err(d) = push(event, record) {
            if opts.skip_bad {
                extra_skipped += 1;
                warnings.push(Diagnostic {
                    severity: plp::Severity::Warning,
                    ..d
                });
            } else {
                rejected = Some(d);
            }
        }
    })?;
    if let Some(d) = rejected {
        return Err(Diagnostics::from(d));
    }
    let mut all = summary.warnings;
    all.append(warnings);
    Ok((summary.records, summary.skipped + extra_skipped, all))
}
