//! `plp export` and `plp compile`: write the UPPAAL model of a system.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;
use plp::Diagnostics;
use plp::pipeline::{Observer, Pipeline, Source, Step};
use plp::translate::{RuntimeEncoding, TranslateOptions};
use plp::uppaal::WriteOptions;

use crate::source::SourceArgs;

/// Options of the exported file.
#[derive(Args, Debug, Clone)]
pub struct OutputArgs {
    /// Where to write the UPPAAL model.
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// A query to put into the file's <queries> (may be given several times).
    #[arg(short, long = "query", value_name = "QUERY")]
    pub queries: Vec<String>,
    /// Encode normal, gamma and lognormal runtimes as K weighted windows
    /// (for symbolic analysis) instead of exact samples.
    #[arg(long, value_name = "K")]
    pub discretise: Option<u32>,
    /// No layout, no comments, no indentation: the smallest file.
    #[arg(long)]
    pub compact: bool,
    /// Leave out x/y coordinates (UPPAAL's GUI lays the automata out itself).
    #[arg(long)]
    pub no_layout: bool,
    /// Leave out the comments naming the model element of each automaton and location.
    #[arg(long)]
    pub no_comments: bool,
    /// Write every automaton as a template of its own, even identical ones.
    #[arg(long)]
    pub no_share: bool,
}

impl OutputArgs {
    fn write_options(&self) -> WriteOptions {
        let mut o = if self.compact {
            WriteOptions::compact()
        } else {
            WriteOptions::default()
        };
        o.layout &= !self.no_layout;
        o.comments &= !self.no_comments;
        o.share_templates &= !self.no_share;
        o
    }
}

/// `plp export`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    #[command(flatten)]
    pub source: SourceArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// `plp compile`: the original tool's `-verify` inputs to an UPPAAL file.
#[derive(Args, Debug)]
pub struct CompileArgs {
    /// The directory of PLP documents.
    pub plp_dir: PathBuf,
    /// The control graph document.
    pub control_graph: PathBuf,
    /// The configurations document.
    pub configurations: PathBuf,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Runs `plp export`.
pub fn run(args: &ExportArgs) -> Result<ExitCode, Diagnostics> {
    write(args.source.source()?, &args.output)
}

/// Runs `plp compile`.
pub fn run_compile(args: &CompileArgs) -> Result<ExitCode, Diagnostics> {
    let source = Source::OriginalFormat {
        plp_dir: args.plp_dir.clone(),
        control_graph: args.control_graph.clone(),
        configurations: args.configurations.clone(),
    };
    write(source, &args.output)
}

/// The pipeline of a command: its queries and translation options, and
/// how it loads the original format.
pub fn pipeline(queries: &[String], discretise: Option<u32>) -> Pipeline {
    Pipeline::new()
        .load_options(crate::load_options())
        .translate_options(TranslateOptions {
            runtime: match discretise {
                Some(k) => RuntimeEncoding::Discretised { windows: k.max(1) },
                None => RuntimeEncoding::Exact,
            },
            query_times: Vec::new(),
        })
        .queries(queries)
}

/// Prints the warnings of each step as soon as it ends.
pub struct PrintWarnings;

impl Observer for PrintWarnings {
    fn step_done(&mut self, _: Step, warnings: &Diagnostics) {
        if !warnings.is_empty() {
            crate::print_diagnostics(warnings);
        }
    }
}

fn write(source: Source, out: &OutputArgs) -> Result<ExitCode, Diagnostics> {
    let started = Instant::now();
    let compiled = pipeline(&out.queries, out.discretise).compile(
        source,
        &out.output,
        &out.write_options(),
        &mut PrintWarnings,
    )?;
    println!("{} PLPs, {} control nodes", compiled.plps, compiled.nodes);
    println!("{}", compiled.analysis.summary());
    println!(
        "wrote {} ({:.1} MB, {} queries) in {:.2} s",
        out.output.display(),
        compiled.file_bytes as f64 / 1e6,
        compiled.analysis.queries().len(),
        started.elapsed().as_secs_f64()
    );
    // The process ends here: freeing a large network item by item only costs time.
    std::mem::forget(compiled);
    Ok(ExitCode::SUCCESS)
}
