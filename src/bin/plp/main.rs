//! The `plp` command: export, compile, verify and benchmark PLP systems.
//!
//! Run `plp --help` for the commands and `plp <command> --help` for their
//! options. Diagnostics go to stderr with their code, location and hint;
//! the exit status is 0 on success, 1 when a verification fails, 2 on bad input.

#![forbid(unsafe_code)]

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// mimalloc: the compile pipeline makes millions of small allocations, on
/// several threads; it is faster than the system allocator on them and
/// reuses memory freed by another thread (see the README's performance table).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

mod bench;
mod bench_verify;
mod export;
#[path = "gen.rs"]
mod generate; // `gen` is a reserved word in edition 2024
mod source;
mod verify;

/// Performance Level Profiles: model, translate, export and verify robot scripts.
#[derive(Parser, Debug)]
#[command(name = "plp", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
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
    Verify(verify::VerifyArgs),
    /// Write the paper's benchmark families in the original tool's XML format.
    Gen(generate::GenArgs),
    /// Measure compile time, peak memory and file size on the benchmark families.
    Bench(bench::BenchArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Export(args) => export::run(&args),
        Command::Compile(args) => export::run_compile(&args),
        Command::Verify(args) => verify::run(&args),
        Command::Gen(args) => generate::run(&args),
        Command::Bench(args) => bench::run(&args),
    };
    match result {
        Ok(code) => code,
        Err(diagnostics) => {
            eprintln!("{diagnostics}");
            ExitCode::from(2)
        }
    }
}
