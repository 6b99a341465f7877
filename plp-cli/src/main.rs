//! The `plp` command: export, compile, verify and benchmark PLP systems;
//! simulate their execution logs, learn PLPs from logs, monitor logs.
//!
//! Run `plp --help` for the commands and `plp <command> --help` for their
//! options. Diagnostics go to stderr with their code, location and hint;
//! the exit status is 0 on success, 1 when a verification fails (a property
//! violated, or a verdict asked for and not reached: a search or test stopped
//! by a limit), 2 on bad input.

use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Parser, Subcommand};

mod allocator;
mod bench;
mod export;
#[path = "gen.rs"]
mod generate; // `gen` is a reserved word in edition 2024
mod learn;
mod log_input;
mod monitor;
mod simulate;
mod source;
mod status;
mod verify;

/// Performance Level Profiles: model, translate, export and verify robot scripts.
#[derive(Parser, Debug)]
#[command(name = "plp", version, about, long_about = None)]
struct Cli {
    /// List every warning: by default at most 3 of each code are printed
    /// and the rest counted.
    #[arg(long, global = true)]
    all_warnings: bool,
    #[command(subcommand)]
    command: Command,
}

/// Whether `--all-warnings` was given.
static ALL_WARNINGS: AtomicBool = AtomicBool::new(false);

/// How many warnings of one code are printed without `--all-warnings`.
const WARNINGS_PER_CODE: usize = 3;

/// How the original tool's inputs are loaded: unless `--all-warnings` was
/// given, only the warnings that are printed are kept (the rest counted).
pub fn load_options() -> plp::xml::LoadOptions {
    plp::xml::LoadOptions {
        warnings_per_code: (!ALL_WARNINGS.load(Ordering::Relaxed)).then_some(WARNINGS_PER_CODE),
    }
}

/// Prints diagnostics to stderr: every error, and the warnings folded per
/// code unless `--all-warnings` was given.
pub fn print_diagnostics(diagnostics: &plp::Diagnostics) {
    if ALL_WARNINGS.load(Ordering::Relaxed) {
        eprintln!("{diagnostics}");
    } else {
        eprintln!("{}", diagnostics.folded(WARNINGS_PER_CODE));
    }
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Write the UPPAAL model of a system (built-in, or the original tool's inputs).
    Export(export::ExportArgs),
    /// Translate the original tool's inputs (PLP directory, control graph,
    /// configurations) into an UPPAAL model, like its `-verify` mode.
    Compile(export::CompileArgs),
    /// Answer queries about a system: statistical ones (`Pr[<=T](<> p)`,
    /// `Pr[…] >= θ`, `E[…](max: e)`, `simulate …`) by simulation, symbolic ones
    /// (`E<> p`, `A[] p`, `E[] p`, `A<> p`, `p --> q`) exhaustively over zones.
    /// Exits with 1 when a property is violated or left undecided by a limit.
    Verify(verify::VerifyArgs),
    /// Write the paper's benchmark families in the original tool's XML format.
    Gen(generate::GenArgs),
    /// Measure compile time, peak memory and file size on the benchmark families.
    Bench(bench::BenchArgs),
    /// Simulate missions of a system and write their execution log (JSON
    /// Lines, CSV or MCAP).
    Simulate(simulate::SimulateArgs),
    /// Learn PLP numbers from an execution log: probabilities with exact
    /// intervals, fitted runtimes; with a system, flag the declared numbers
    /// the log contradicts (exit 1) and write the learned PLPs back.
    Learn(learn::LearnArgs),
    /// Check an execution log against a system: preconditions, runtimes,
    /// outcomes, concurrency, resources, drift of success probabilities
    /// (exit 1 on any violation).
    Monitor(monitor::MonitorArgs),
}

fn main() -> ExitCode {
    allocator::set_purge_delay();
    let cli = Cli::parse();
    ALL_WARNINGS.store(cli.all_warnings, Ordering::Relaxed);
    let result = match cli.command {
        Command::Export(args) => export::run(&args),
        Command::Compile(args) => export::run_compile(&args),
        Command::Verify(args) => verify::run(&args),
        Command::Gen(args) => generate::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Learn(args) => learn::run(&args),
        Command::Monitor(args) => monitor::run(&args),
    };
    match result {
        Ok(code) => code,
        Err(diagnostics) => {
            print_diagnostics(&diagnostics);
            ExitCode::from(2)
        }
    }
}
