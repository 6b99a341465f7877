//! `plp export` and `plp compile`: write the UPPAAL model of a system.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;
use plp::translate::{RuntimeEncoding, TranslateOptions};
use plp::uppaal::WriteOptions;
use plp::{Diagnostics, Model};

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
    write(&args.source, &args.output)
}

/// Runs `plp compile`.
pub fn run_compile(args: &CompileArgs) -> Result<ExitCode, Diagnostics> {
    let source = SourceArgs {
        example: None,
        inputs: vec![
            args.plp_dir.clone(),
            args.control_graph.clone(),
            args.configurations.clone(),
        ],
    };
    write(&source, &args.output)
}

fn write(source: &SourceArgs, out: &OutputArgs) -> Result<ExitCode, Diagnostics> {
    let started = Instant::now();
    let mut loaded = source.load()?;
    // Printed, then freed while the system is translated: a generated
    // system can carry a warning per PLP.
    let warnings = std::mem::take(&mut loaded.warnings);
    if !warnings.is_empty() {
        crate::print_diagnostics(&warnings);
    }
    let windows = out
        .discretise
        .or(loaded.windows.filter(|_| out.discretise.is_some()));
    let options = TranslateOptions {
        runtime: match windows {
            Some(k) => RuntimeEncoding::Discretised { windows: k.max(1) },
            None => RuntimeEncoding::Exact,
        },
        query_times: Vec::new(),
    };
    let queries: Vec<&str> = out.queries.iter().map(String::as_str).collect();
    let system = &loaded.system;
    let counts = format!(
        "{} PLPs, {} control nodes",
        system.plps.len(),
        system.graphs.iter().map(|g| g.nodes.len()).sum::<usize>()
    );
    // The PLPs are freed as soon as their automata are built.
    let model = crate::background_free::while_freeing(warnings, || {
        Model::with_options_releasing_plps(&mut loaded.system, &queries, options)
    })?;
    if !model.translation.warnings.is_empty() {
        crate::print_diagnostics(&model.translation.warnings);
    }
    // The system is not needed any more: it is freed while the writer runs.
    crate::background_free::while_freeing(loaded, || {
        model.write_uppaal_file(&out.output, &out.write_options())
    })
    .map_err(|e| Diagnostics::from(e.to_diagnostic()))?;
    let size = std::fs::metadata(&out.output).map(|m| m.len()).unwrap_or(0);
    println!("{counts}");
    println!("{}", model.summary());
    println!(
        "wrote {} ({:.1} MB, {} queries) in {:.2} s",
        out.output.display(),
        size as f64 / 1e6,
        model.queries.len(),
        started.elapsed().as_secs_f64()
    );
    // The process ends here: freeing a large network item by item only costs time.
    std::mem::forget(model);
    Ok(ExitCode::SUCCESS)
}
