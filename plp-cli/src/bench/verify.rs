//! `plp bench smc` and `plp bench symbolic`: the paper's verification
//! queries on both benchmark families, as markdown tables; and the
//! simulator's throughput for `plp bench report`.

use std::fmt::Write as _;
use std::process::ExitCode;
use std::time::Instant;

use clap::{Args, ValueEnum};
use plp::reference::benchmarks;
use plp::verify::Options;
use plp::verify::symbolic::{Order, SymbolicOptions};
use plp::{Analysis, CheckOptions, Code, Diagnostic, Diagnostics};

use crate::bench::Sizes;

/// The sizes of `plp bench smc` / `plp bench symbolic`.
#[derive(Args, Debug)]
pub struct VerifyBench {
    /// Tree heights (comma-separated numbers and inclusive ranges `a..b`).
    #[arg(long, value_name = "LIST", value_parser = crate::bench::parse_sizes_arg)]
    pub tree: Option<Sizes>,
    /// Sequence lengths, as for --tree.
    #[arg(long, value_name = "LIST", value_parser = crate::bench::parse_sizes_arg)]
    pub sequence: Option<Sizes>,
    /// Search order of the symbolic engine.
    #[arg(long, value_enum, default_value_t = BenchOrder::Bfs)]
    pub order: BenchOrder,
    /// Master seed of the statistical engine.
    #[arg(long, default_value_t = plp::verify::DEFAULT_SEED)]
    pub seed: u64,
    /// Explore every interleaving of committed steps (no partial-order reduction).
    #[arg(long)]
    pub no_reduction: bool,
}

/// Search order.
#[derive(ValueEnum, Debug, Clone, Copy)]
pub enum BenchOrder {
    /// Breadth-first.
    Bfs,
    /// Depth-first.
    Dfs,
}

fn sizes(
    args: &VerifyBench,
    tree_default: &[u32],
    seq_default: &[u32],
) -> Vec<(&'static str, u32)> {
    let (t, s) = match (&args.tree, &args.sequence) {
        (None, None) => (tree_default.to_vec(), seq_default.to_vec()),
        (t, s) => (
            t.as_ref().map(|t| t.0.clone()).unwrap_or_default(),
            s.as_ref().map(|s| s.0.clone()).unwrap_or_default(),
        ),
    };
    t.into_iter()
        .map(|h| ("tree", h))
        .chain(s.into_iter().map(|n| ("sequence", n)))
        .collect()
}

/// The system and the paper's query for one size.
fn case(
    family: &str,
    size: u32,
    symbolic: bool,
) -> Result<(plp::model::System, String), Diagnostics> {
    if family == "tree" {
        let system = benchmarks::tree(size)?;
        let query = if symbolic {
            format!(
                "E<> {}.succeeded",
                benchmarks::tree_last_achieve_false(size)
            )
        } else {
            "Pr[<=100](<> direction == 1)".to_string()
        };
        Ok((system, query))
    } else {
        let system = benchmarks::sequence(size)?;
        let query = if symbolic {
            "E<> node_sequential_00001.done".to_string()
        } else {
            format!("Pr[<={}](<> node_sequential_00001.done)", 3 * size)
        };
        Ok((system, query))
    }
}

/// Runs `plp bench smc`.
pub fn run_smc(args: &VerifyBench) -> Result<ExitCode, Diagnostics> {
    print!("{}", smc_table(args)?);
    Ok(ExitCode::SUCCESS)
}

/// Runs `plp bench symbolic`.
pub fn run_symbolic(args: &VerifyBench) -> Result<ExitCode, Diagnostics> {
    print!("{}", symbolic_table(args)?);
    Ok(ExitCode::SUCCESS)
}

/// The statistical engine on the paper's `Pr` query per size, at UPPAAL's
/// defaults (ε = α = 0.05): a markdown table.
pub fn smc_table(args: &VerifyBench) -> Result<String, Diagnostics> {
    let mut out = String::from(
        "| family | size | automata | query | runs | transitions | engine (s) | wall (s) | M transitions/s | estimate | interval |\n|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---|\n",
    );
    for (family, size) in sizes(args, &[2, 3, 4, 5, 6], &[50, 100, 200, 400, 700]) {
        let started = Instant::now();
        let (system, query) = case(family, size, false)?;
        let analysis = Analysis::new(&system, &[query.as_str()])?;
        let options = CheckOptions::from(Options {
            seed: args.seed,
            ..Options::default()
        });
        let answer = analysis.check(0, &options)?;
        let r = answer
            .statistical()
            .ok_or_else(|| not_answered_by("statistical", &query))?;
        let wall = started.elapsed().as_secs_f64();
        let _ = writeln!(
            out,
            "| {family} | {size} | {} | `{query}` | {} | {} | {:.3} | {wall:.3} | {:.2} | {:.4} | [{:.4}, {:.4}] |",
            analysis.network().automata().len(),
            r.runs,
            r.transitions,
            r.wall_time_s,
            r.transitions as f64 / r.wall_time_s.max(1e-9) / 1e6,
            r.estimate,
            r.interval.0,
            r.interval.1,
        );
    }
    Ok(out)
}

/// The symbolic engine on the paper's `E<>` query per size, without
/// traces: a markdown table.
pub fn symbolic_table(args: &VerifyBench) -> Result<String, Diagnostics> {
    let order = match args.order {
        BenchOrder::Bfs => Order::Bfs,
        BenchOrder::Dfs => Order::Dfs,
    };
    let mut out = String::from(
        "| family | size | automata | query | order | states | reduced | engine (s) | wall (s) | satisfied |\n|---|---:|---:|---|---|---:|---:|---:|---:|---|\n",
    );
    for (family, size) in sizes(args, &[2, 3, 4, 5, 6], &[50, 100, 200, 400, 700]) {
        let started = Instant::now();
        let (system, query) = case(family, size, true)?;
        let analysis = Analysis::new(&system, &[query.as_str()])?;
        let options = CheckOptions::from(SymbolicOptions {
            order,
            trace: false,
            reduction: !args.no_reduction,
            ..SymbolicOptions::default()
        });
        let answer = analysis.check(0, &options)?;
        let r = answer
            .symbolic()
            .ok_or_else(|| not_answered_by("symbolic", &query))?;
        let wall = started.elapsed().as_secs_f64();
        let _ = writeln!(
            out,
            "| {family} | {size} | {} | `{query}` | {order:?} | {} | {} | {:.3} | {wall:.3} | {} |",
            analysis.network().automata().len(),
            r.states_stored,
            if r.reduction {
                r.states_reduced.to_string()
            } else {
                "off".to_owned()
            },
            r.seconds,
            r.satisfied.map_or("unknown".to_string(), |s| s.to_string()),
        );
    }
    Ok(out)
}

/// The simulator's throughput: `runs` runs of the sequence of `n` PLPs to
/// the bound 3N on `threads` threads, in transitions per second of engine
/// time; and the result it came from.
pub fn throughput(
    n: u32,
    runs: u64,
    threads: usize,
) -> Result<(f64, plp::verify::CheckResult), Diagnostics> {
    let (system, query) = case("sequence", n, false)?;
    let query = query.replacen("](", &format!("; {runs}]("), 1);
    let analysis = Analysis::new(&system, &[query.as_str()])?;
    let options = CheckOptions::from(Options {
        threads: Some(threads),
        ..Options::default()
    });
    let r = analysis
        .check(0, &options)?
        .into_statistical()
        .map_err(|_| not_answered_by("statistical", &query))?;
    Ok((r.transitions as f64 / r.wall_time_s.max(1e-9), r))
}

/// The benchmark's query was not answered by the engine it measures.
fn not_answered_by(engine: &str, query: &str) -> Diagnostics {
    Diagnostics::from(
        Diagnostic::error(
            Code::UnsupportedQuery,
            format!("`{query}` is not answered by the {engine} engine"),
        )
        .with_help("the benchmark measures one engine; give a query of its form"),
    )
}
