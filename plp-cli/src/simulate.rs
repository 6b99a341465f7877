//! `plp simulate`: simulate missions of a system and write what a robot
//! behaving as its PLPs declare would log — to learn back, to monitor, or
//! to test a log pipeline.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use plp::logs::read::Format;
use plp::logs::write::{LogFile, McapEncoding};
use plp::pipeline::Pipeline;
use plp::simulated_log::{SimulatedLog, simulate_log};
use plp::{Code, Diagnostic, Diagnostics};

use crate::source::SourceArgs;

/// `plp simulate`.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub source: SourceArgs,
    /// Where to write the log: .jsonl, .csv or .mcap.
    #[arg(long, value_name = "FILE")]
    pub log: PathBuf,
    /// How many missions to simulate.
    #[arg(long, value_name = "N", default_value_t = 100)]
    pub runs: u64,
    /// How long each mission lasts, in the model's time units.
    #[arg(long, value_name = "T", default_value_t = 100.0)]
    pub time: f64,
    /// Master seed; mission i is seeded from (seed, i).
    #[arg(long, default_value_t = plp::verify::DEFAULT_SEED)]
    pub seed: u64,
    /// The log's format, when the extension does not tell: jsonl, csv or mcap.
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// MCAP only: the topic of the events.
    #[arg(long, value_name = "TOPIC", default_value = "/plp/events")]
    pub topic: String,
    /// MCAP only: `ros2` writes std_msgs/msg/String messages in CDR (as a ROS 2
    /// node publishes them), `json` writes JSON messages.
    #[arg(long, value_name = "ENCODING", default_value = "ros2")]
    pub encoding: String,
}

/// Runs `plp simulate`.
pub fn run(args: &SimulateArgs) -> Result<ExitCode, Diagnostics> {
    let format = match &args.format {
        Some(f) => f
            .parse::<Format>()
            .map_err(|e| option(format!("--format {f}: {e}")))?,
        None => Format::from_path(&args.log).ok_or_else(|| {
            option(format!(
                "cannot tell the format of `{}` from its extension",
                args.log.display()
            ))
        })?,
    };
    let encoding = match args.encoding.as_str() {
        "ros2" => McapEncoding::Ros2String,
        "json" => McapEncoding::Json,
        other => return Err(option(format!("--encoding {other}: give ros2 or json"))),
    };
    let (system, warnings) = Pipeline::new()
        .load_options(crate::load_options())
        .checked_system(args.source.source()?, &mut ())?;
    if !warnings.is_empty() {
        crate::print_diagnostics(&warnings);
    }
    let options = SimulatedLog {
        runs: args.runs,
        time_bound: args.time,
        seed: args.seed,
    };
    let events = simulate_log(&system, &options)?;
    let count = events.len();
    let file = LogFile {
        format,
        topic: args.topic.clone(),
        encoding,
    };
    plp::logs::write::write_log(&args.log, file, events).map_err(Diagnostics::from)?;
    eprintln!(
        "wrote {count} records of {} missions to {}",
        args.runs,
        args.log.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn option(message: String) -> Diagnostics {
    Diagnostics::from(
        Diagnostic::error(Code::LogOption, message)
            .with_help("name the log .jsonl, .csv or .mcap, or pass --format"),
    )
}
