//! `plp bench`: the benchmarks, on the paper's two benchmark families.
//!
//! - `compile` ([`compile`]): original-format XML to an UPPAAL file, per
//!   size, each measurement in a child process ([`measure`]);
//! - `smc` and `symbolic` ([`verify`]): the paper's queries with each engine;
//! - `logs` ([`logs`]): learning and monitoring on a log of 1,000,000 events;
//! - `report` ([`report`]): all of them, written as `docs/performance.md`.
//!
//! Every table is markdown, so it can be pasted or written as it is.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand, ValueEnum};
use plp::{Code, Diagnostic, Diagnostics};

pub mod compile;
pub mod logs;
pub mod measure;
pub mod report;
pub mod verify;

/// `plp bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub command: BenchCommand,
}

/// The benchmarks.
#[derive(Subcommand, Debug)]
pub enum BenchCommand {
    /// Compile both benchmark families from original-format XML to UPPAAL
    /// files and print time, peak memory and file size per size.
    Compile(CompileBench),
    /// One measurement, in a process of its own (used by `compile`).
    #[command(hide = true)]
    CompileOne(CompileOne),
    /// The statistical engine on the paper's `Pr` queries (tree: `direction
    /// == 1` within 100; sequence: the launcher done within 3N).
    Smc(verify::VerifyBench),
    /// The symbolic engine on the paper's `E<>` queries (the last leaf's
    /// `achieve_false` succeeds; the sequence's launcher is done).
    Symbolic(verify::VerifyBench),
    /// `plp learn` and `plp monitor` on a simulated log of about 1,000,000
    /// events, and the online monitor's throughput.
    Logs(logs::LogsBench),
    /// Run every benchmark and write the performance document (by default
    /// `docs/performance.md`), saying the command and the machine at its top.
    Report(report::ReportArgs),
}

/// Where the system comes from.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum From {
    /// The original tool's XML inputs, generated beforehand (what the
    /// original tool compiles).
    Xml,
    /// The builder API (`plp::reference::benchmarks`), no files read.
    Builder,
}

/// The benchmark families.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum FamilyName {
    /// The probability tree of height H.
    Tree,
    /// One launcher running N PLPs.
    Sequence,
}

/// `plp bench compile`.
#[derive(Args, Debug)]
pub struct CompileBench {
    /// Tree heights: a comma-separated list of numbers and inclusive ranges
    /// `a..b` (default 2..13). Giving only --sequence runs no trees.
    #[arg(long, value_name = "LIST", value_parser = parse_sizes)]
    pub tree: Option<Sizes>,
    /// Sequence lengths, as for --tree (default
    /// 50,100,200,400,700,1400,2800,5600,11200,22500,45000,90000). Giving only
    /// --tree runs no sequences.
    #[arg(long, value_name = "LIST", value_parser = parse_sizes)]
    pub sequence: Option<Sizes>,
    /// Where the system comes from: the original-format XML (timed: load,
    /// validate, translate, write) or the builder (build, validate,
    /// translate, write).
    #[arg(long, value_enum, default_value = "xml")]
    pub from: From,
    /// Add the child's CPU time (all threads, user and system, from
    /// /proc/self/stat), a column per phase (load or build, validate,
    /// translate, write) and the peak memory after loading and after
    /// translating.
    #[arg(long)]
    pub phases: bool,
    /// Write the smallest file (no layout, comments or indentation) instead
    /// of the default, fully laid-out one.
    #[arg(long)]
    pub compact: bool,
    /// Run each size K times (each in a fresh process) and report the fastest
    /// run; the peak memory is the largest of the K runs.
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub repeat: u32,
    /// The directory for the temporary inputs and outputs (default: the
    /// system's temporary directory).
    #[arg(long, value_name = "DIR")]
    pub temp_dir: Option<PathBuf>,
}

/// `plp bench compile-one`: measure one compilation in this process.
#[derive(Args, Debug)]
pub struct CompileOne {
    /// The family.
    #[arg(long, value_enum)]
    pub family: FamilyName,
    /// The tree's height or the sequence's length.
    #[arg(long)]
    pub size: u32,
    /// Where the system comes from.
    #[arg(long, value_enum)]
    pub from: From,
    /// The generated inputs (plps/, control_graph.xml, configurations.xml);
    /// the UPPAAL file is written here too.
    #[arg(long, value_name = "DIR")]
    pub dir: PathBuf,
    /// Write the smallest file.
    #[arg(long)]
    pub compact: bool,
}

/// The paper's tree heights.
pub const TREE_DEFAULT: [u32; 12] = [2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13];
/// The paper's sequence lengths.
pub const SEQUENCE_DEFAULT: [u32; 12] = [
    50, 100, 200, 400, 700, 1400, 2800, 5600, 11200, 22500, 45000, 90000,
];

/// An error of the benchmark's own (a directory, a child process).
pub fn error(message: String, help: &str) -> Diagnostics {
    Diagnostics::from(Diagnostic::error(Code::Io, message).with_help(help.to_string()))
}

/// A list of sizes, as given on the command line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Sizes(pub Vec<u32>);

/// The size-list parser, for other benchmark commands.
pub fn parse_sizes_arg(text: &str) -> Result<Sizes, String> {
    parse_sizes(text)
}

/// Parses `2..13`, `50,100,700`, `2..4,8` (ranges are inclusive).
fn parse_sizes(text: &str) -> Result<Sizes, String> {
    let bad = |part: &str| {
        format!(
            "`{part}` is not a size or a range; write numbers and inclusive ranges separated by commas, e.g. `2..6,10` or `50,700`"
        )
    };
    let mut out = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        match part.split_once("..") {
            Some((a, b)) => {
                let a: u32 = a.trim().parse().map_err(|_| bad(part))?;
                let b: u32 = b
                    .trim()
                    .trim_start_matches('=')
                    .parse()
                    .map_err(|_| bad(part))?;
                if a > b {
                    return Err(bad(part));
                }
                out.extend(a..=b);
            }
            None => out.push(part.parse().map_err(|_| bad(part))?),
        }
    }
    Ok(Sizes(out))
}

/// `tree` or `sequence`.
pub fn family_name(f: FamilyName) -> &'static str {
    match f {
        FamilyName::Tree => "tree",
        FamilyName::Sequence => "sequence",
    }
}

/// Runs `plp bench`.
pub fn run(args: &BenchArgs) -> Result<ExitCode, Diagnostics> {
    match &args.command {
        BenchCommand::Compile(a) => compile::run(a),
        BenchCommand::CompileOne(a) => measure::run_one(a),
        BenchCommand::Smc(a) => verify::run_smc(a),
        BenchCommand::Symbolic(a) => verify::run_symbolic(a),
        BenchCommand::Logs(a) => logs::run(a),
        BenchCommand::Report(a) => report::run(a),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse() {
        assert_eq!(parse_sizes("2..4,8"), Ok(Sizes(vec![2, 3, 4, 8])));
        assert_eq!(parse_sizes("50, 700"), Ok(Sizes(vec![50, 700])));
        assert_eq!(parse_sizes(""), Ok(Sizes(vec![])));
        assert!(parse_sizes("4..2").is_err());
        assert!(parse_sizes("x").is_err());
    }
}
