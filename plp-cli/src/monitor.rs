//! `plp monitor`: check an execution log against a system, offline — the
//! same checks `plp::logs::monitor::Monitor` makes inside a running robot.

use std::process::ExitCode;

use clap::Args;
use plp::Diagnostics;
use plp::logs::monitor::Monitor;

use crate::log_input::LogArgs;
use crate::source::SourceArgs;

/// `plp monitor`.
#[derive(Args, Debug)]
pub struct MonitorArgs {
    #[command(flatten)]
    pub log: LogArgs,
    #[command(flatten)]
    pub system: SourceArgs,
    /// Print one JSON object per violation (`{"t", "plp", "kind", "message"}`) instead of text.
    #[arg(long)]
    pub json: bool,
    /// Error rates of the drift test (Wald's SPRT on each success probability).
    #[arg(long, value_name = "A", default_value_t = 0.05)]
    pub alpha: f64,
    /// The drift test's alternative: the declared success probability minus this.
    #[arg(long, value_name = "D", default_value_t = 0.1)]
    pub drift_delta: f64,
}

/// Runs `plp monitor`: exits with 1 when the log violates the system.
pub fn run(args: &MonitorArgs) -> Result<ExitCode, Diagnostics> {
    let system = crate::log_input::required_system(&args.system, "monitor")?;
    let mut monitor = Monitor::new(&system)
        .with_alpha(args.alpha)?
        .with_drift_delta(args.drift_delta)?;
    let mut count = 0usize;
    let mut last = 0.0f64;
    let json = args.json;
    let mut report = |v: &plp::logs::monitor::Violation| {
        count += 1;
        if json {
            println!("{}", serde_json::to_string(v).unwrap_or_default());
        } else {
            println!(
                "t={:<10} {:<16} {:<18} {}",
                v.t,
                v.plp,
                kind_name(v),
                v.message
            );
        }
    };
    let (records, skipped, warnings) = crate::log_input::read(&args.log, |e, _| {
        last = last.max(e.t);
        for v in monitor.event(&e) {
            report(v);
        }
        Ok(())
    })?;
    for v in monitor.finish(last) {
        report(v);
    }
    if !warnings.is_empty() {
        crate::print_diagnostics(&warnings);
    }
    if !json {
        eprintln!(
            "{records} records{}: {count} violation{}",
            if skipped > 0 {
                format!(" ({skipped} skipped)")
            } else {
                String::new()
            },
            if count == 1 { "" } else { "s" }
        );
    }
    Ok(if count > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

fn kind_name(v: &plp::logs::monitor::Violation) -> String {
    serde_json::to_value(v.kind)
        .ok()
        .and_then(|k| k.as_str().map(str::to_string))
        .unwrap_or_default()
}
