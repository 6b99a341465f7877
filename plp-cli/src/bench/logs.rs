//! `plp bench logs`: learning and monitoring on a log of about 1,000,000
//! events — the simulated missions of the door-crossing system, written as
//! JSON Lines like a robot's log.
//!
//! Measured: the `plp learn` and `plp monitor` commands on the file, each
//! in a child process (wall time, the fastest of `--repeat` runs: reading,
//! pairing, fitting, comparing with the system); and the online monitor in
//! this process on the events in memory, on one thread, through its fast
//! path (ids resolved beforehand) and through `Monitor::event` (names).

use std::path::PathBuf;
use std::process::{Command, ExitCode, Stdio};
use std::time::Instant;

use clap::Args;
use plp::Diagnostics;
use plp::logs::monitor::Monitor;
use plp::logs::read::Format;
use plp::logs::{Event, EventKind};
use plp::simulated_log::{SimulatedLog, simulate_log};

use super::compile::thousands;
use super::error;

/// `plp bench logs`.
#[derive(Args, Debug, Clone)]
pub struct LogsBench {
    /// About how many events the log has (whole missions are kept).
    #[arg(long, value_name = "N", default_value_t = 1_000_000)]
    pub events: u64,
    /// Run each command K times and keep the fastest.
    #[arg(long, value_name = "K", default_value_t = 3)]
    pub repeat: u32,
    /// Where to write the log (default: the system's temporary directory).
    #[arg(long, value_name = "DIR")]
    pub temp_dir: Option<PathBuf>,
}

/// Runs `plp bench logs` and prints its table.
pub fn run(args: &LogsBench) -> Result<ExitCode, Diagnostics> {
    print!("{}", table(args)?);
    Ok(ExitCode::SUCCESS)
}

/// The missions whose log has about `events` events.
fn simulated(events: u64) -> Result<Vec<Event>, Diagnostics> {
    let door = plp::reference::door_crossing()?;
    let options = |runs| SimulatedLog {
        runs,
        time_bound: 60.0,
        seed: plp::verify::DEFAULT_SEED,
    };
    let sample = simulate_log(&door, &options(1_000))?;
    let per_mission = (sample.len() as f64 / 1_000.0).max(1.0);
    // A little more than needed: the rate of the sample is an estimate.
    let missions = ((events as f64 / per_mission * 1.02).ceil() as u64).max(1);
    simulate_log(&door, &options(missions))
}

/// The fastest wall time of `plp <args…>` over `repeat` runs.
fn command_time(args: &[&str], repeat: u32) -> Result<f64, Diagnostics> {
    let exe = std::env::current_exe().map_err(|e| {
        error(
            format!("cannot find the plp binary: {e}"),
            "run plp from its build",
        )
    })?;
    let mut best = f64::INFINITY;
    for _ in 0..repeat.max(1) {
        let started = Instant::now();
        let status = Command::new(&exe)
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .map_err(|e| {
                error(
                    format!("cannot run `plp {}`: {e}", args.join(" ")),
                    "check the binary",
                )
            })?;
        let seconds = started.elapsed().as_secs_f64();
        // learn and monitor exit with 1 when they flag something; 2 is an error.
        if status.code() == Some(2) || status.code().is_none() {
            return Err(error(
                format!("`plp {}` failed ({status})", args.join(" ")),
                "run the command by hand to see its diagnostics",
            ));
        }
        best = best.min(seconds);
    }
    Ok(best)
}

/// The online monitor's time over the events: through the fast path and
/// through `Monitor::event`.
fn monitor_times(events: &[Event]) -> Result<(f64, f64), Diagnostics> {
    let door = plp::reference::door_crossing()?;
    // The fast path takes ids: resolved once, as a robot resolves them at start-up.
    enum Fast {
        Start(plp::logs::monitor::PlpId),
        End(plp::logs::monitor::PlpId, plp::logs::LoggedOutcome),
        Var(plp::logs::monitor::VarId, plp::logs::Value),
    }
    let mut monitor = Monitor::new(&door);
    let fast: Vec<(f64, Fast)> = events
        .iter()
        .filter_map(|e| {
            let f = match &e.kind {
                EventKind::Start { plp, .. } => Fast::Start(monitor.plp_id(plp)?),
                EventKind::End { plp, outcome, .. } => {
                    Fast::End(monitor.plp_id(plp)?, outcome.clone())
                }
                EventKind::Var { var, value } => Fast::Var(monitor.var_id(var)?, *value),
            };
            Some((e.t, f))
        })
        .collect();
    let started = Instant::now();
    let mut found = 0usize;
    for (t, f) in &fast {
        found += match f {
            Fast::Start(p) => monitor.start(*t, *p, &[]).len(),
            Fast::End(p, o) => monitor.end(*t, *p, o).len(),
            Fast::Var(v, x) => monitor.set_var(*t, *v, *x).len(),
        };
    }
    let fast_s = started.elapsed().as_secs_f64();
    let mut named = Monitor::new(&door);
    let started = Instant::now();
    for e in events {
        found += named.event(e).len();
    }
    let named_s = started.elapsed().as_secs_f64();
    std::hint::black_box(found);
    Ok((fast_s, named_s))
}

/// The benchmark's markdown table.
pub fn table(args: &LogsBench) -> Result<String, Diagnostics> {
    let events = simulated(args.events)?;
    let n = events.len();
    let dir = args.temp_dir.clone().unwrap_or_else(std::env::temp_dir);
    let path = dir.join(format!("plp-bench-log-{}.jsonl", std::process::id()));
    plp::logs::write::write_log(&path, Format::JsonLines, events.iter().cloned())
        .map_err(Diagnostics::from)?;
    let file = path.to_string_lossy().into_owned();
    let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    let learn = command_time(
        &["learn", &file, "--example", "door", "--json"],
        args.repeat,
    );
    let monitor = command_time(
        &["monitor", &file, "--example", "door", "--json"],
        args.repeat,
    );
    let _ = std::fs::remove_file(&path);
    let (learn, monitor) = (learn?, monitor?);
    let (fast, named) = monitor_times(&events)?;
    let rate = |s: f64| n as f64 / s / 1e6;
    Ok(format!(
        "| what | events | seconds | M events/s |\n\
         |---|---:|---:|---:|\n\
         | `plp learn log.jsonl --example door --json` (a {:.0} MB file) | {} | {learn:.3} | {:.2} |\n\
         | `plp monitor log.jsonl --example door --json` | {} | {monitor:.3} | {:.2} |\n\
         | `Monitor::start`/`end`/`set_var` (in memory, one thread) | {} | {fast:.3} | {:.1} |\n\
         | `Monitor::event` (in memory, one thread) | {} | {named:.3} | {:.1} |\n",
        bytes as f64 / 1e6,
        thousands(n as u64),
        rate(learn),
        thousands(n as u64),
        rate(monitor),
        thousands(n as u64),
        rate(fast),
        thousands(n as u64),
        rate(named),
    ))
}
