//! What `plp learn` and `plp monitor` read: an execution log (its format,
//! topic, time scale, what to do with bad records) and, optionally, the
//! system it is a log of ([`SourceArgs`]: a built-in, a system document, or
//! the original tool's three inputs).

use std::path::PathBuf;

use clap::Args;
use plp::logs::read::{Format, ReadOptions};
use plp::model::System;
use plp::pipeline::Pipeline;

use crate::source::SourceArgs;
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
        Ok(ReadOptions {
            format,
            topic: self.topic.clone(),
            time_scale: self.time_scale,
            skip_bad: self.skip_bad,
        })
    }
}

/// The checked system of a log command, if one is given (its warnings printed).
pub fn system(source: &SourceArgs) -> Result<Option<System>, Diagnostics> {
    let Some(source) = source.given()? else {
        return Ok(None);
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
pub fn required_system(source: &SourceArgs, command: &str) -> Result<System, Diagnostics> {
    system(source)?.ok_or_else(|| {
        Diagnostics::from(
            Diagnostic::error(Code::MissingField, format!("`plp {command}` needs a system"))
                .with_help(format!(
                    "give SYSTEM.plp.json or PLP_DIR CONTROL_GRAPH CONFIGURATIONS after the log, or --example with one of: {}",
                    crate::source::BUILT_IN
                )),
        )
    })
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
