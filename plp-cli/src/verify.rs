//! `plp verify`: answer queries about a system with the built-in engines.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use plp::verify::Options;
use plp::verify::symbolic::{Limits, Order, SymbolicOptions};
use plp::{Answer, CheckOptions, Code, Diagnostic, Diagnostics};

use crate::source::SourceArgs;

/// `plp verify`.
#[derive(Args, Debug)]
pub struct VerifyArgs {
    #[command(flatten)]
    pub source: SourceArgs,
    /// A query, in UPPAAL syntax over the model's names (may be given several times).
    #[arg(short, long = "query", value_name = "QUERY")]
    pub queries: Vec<String>,
    /// A file of queries, one per line (`//` comments, `\` continues a line).
    #[arg(long, value_name = "FILE")]
    pub query_file: Option<PathBuf>,
    /// Master seed; run i is seeded from (seed, i), so results do not depend on threads.
    #[arg(long, default_value_t = plp::verify::DEFAULT_SEED)]
    pub seed: u64,
    /// ε: half-width of probability estimates.
    #[arg(long, default_value_t = 0.05)]
    pub epsilon: f64,
    /// α: 1 − confidence of intervals; Type-I error of hypothesis tests.
    #[arg(long, default_value_t = 0.05)]
    pub alpha: f64,
    /// β: Type-II error of hypothesis tests.
    #[arg(long, default_value_t = 0.05)]
    pub beta: f64,
    /// δ: half-width of the indifference region of hypothesis tests.
    #[arg(long, default_value_t = 0.01)]
    pub delta: f64,
    /// A fixed number of runs instead of the sequential stopping rule.
    #[arg(long, value_name = "N")]
    pub runs: Option<u64>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "K")]
    pub threads: Option<usize>,
    /// Print one JSON object per query instead of text.
    #[arg(long)]
    pub json: bool,
    /// Print the transitions of run N of the first query (after checking it).
    #[arg(long, value_name = "N")]
    pub replay: Option<u64>,
    /// Encode normal, gamma and lognormal runtimes as K weighted windows
    /// (needed for symbolic queries when such runtimes occur).
    #[arg(long, value_name = "K")]
    pub discretise: Option<u32>,
    /// Search order of symbolic queries (`E<>`, `A[]`, `E[]`, `A<>`, `-->`).
    #[arg(long, value_enum, default_value_t = SearchOrder::Bfs)]
    pub order: SearchOrder,
    /// Stop a symbolic search after this many stored states.
    #[arg(long, value_name = "N")]
    pub max_states: Option<u64>,
    /// Stop a symbolic search after this many seconds.
    #[arg(long, value_name = "S")]
    pub time_limit: Option<f64>,
    /// Stop a symbolic search when its state store exceeds this many MB.
    #[arg(long, value_name = "MB")]
    pub memory_limit: Option<u64>,
    /// Explore every interleaving of committed steps: turn off the
    /// partial-order reduction of `E<>` and `A[]` searches.
    #[arg(long)]
    pub no_reduction: bool,
}

/// Search order of the symbolic engine.
#[derive(clap::ValueEnum, Debug, Clone, Copy)]
pub enum SearchOrder {
    /// Breadth-first: shortest witnesses.
    Bfs,
    /// Depth-first.
    Dfs,
}

impl VerifyArgs {
    fn check_options(&self) -> CheckOptions {
        let statistical = Options {
            seed: self.seed,
            epsilon: self.epsilon,
            alpha: self.alpha,
            beta: self.beta,
            delta: self.delta,
            runs: self.runs,
            threads: self.threads,
            ..Options::default()
        };
        let symbolic = SymbolicOptions {
            order: match self.order {
                SearchOrder::Bfs => Order::Bfs,
                SearchOrder::Dfs => Order::Dfs,
            },
            limits: Limits {
                max_states: self.max_states,
                max_memory: self.memory_limit.map(|mb| mb << 20),
                max_seconds: self.time_limit,
            },
            reduction: !self.no_reduction,
            ..SymbolicOptions::default()
        };
        CheckOptions {
            statistical,
            symbolic,
            progress: None,
        }
    }

    fn query_texts(&self) -> Result<Vec<String>, Diagnostics> {
        let mut out = self.queries.clone();
        if let Some(path) = &self.query_file {
            let text = std::fs::read_to_string(path).map_err(|e| {
                Diagnostics::from(
                    Diagnostic::error(
                        Code::QuerySyntax,
                        format!("cannot read {}: {e}", path.display()),
                    )
                    .with_help("give a readable query file"),
                )
            })?;
            let entries = plp::query::parse_queries(&text)?;
            out.extend(entries.into_iter().map(|e| e.query.to_string()));
        }
        if out.is_empty() {
            return Err(Diagnostics::from(
                Diagnostic::error(Code::QuerySyntax, "no query given")
                    .with_help("add --query 'Pr[<=100](<> goal)' or --query-file FILE"),
            ));
        }
        Ok(out)
    }
}

/// One answer as the JSON object `--json` prints.
fn json(answer: &Answer) -> String {
    let result = match answer {
        Answer::Statistical(result) => result,
        Answer::Symbolic(r) => {
            return serde_json::json!({
                "query": r.query,
                "kind": r.kind,
                "satisfied": r.satisfied,
                "states": r.states_stored,
                "states_explored": r.states_explored,
                "states_reduced": r.states_reduced,
                "reduction": r.reduction,
                "seconds": r.seconds,
                "peak_memory_mb": r.peak_memory_bytes >> 20,
                "limit": r.limit,
            })
            .to_string();
        }
    };
    serde_json::json!({
        "query": result.query,
        "kind": result.kind,
        "estimate": result.estimate,
        "lower": result.interval.0,
        "upper": result.interval.1,
        "confidence": result.confidence,
        "runs": result.runs,
        "successes": result.successes,
        "satisfied": result.satisfied,
        "seed": result.seed,
        "seconds": result.wall_time_s,
        "transitions": result.transitions,
        "warnings": result.warnings.iter().map(ToString::to_string).collect::<Vec<_>>(),
    })
    .to_string()
}

/// Runs `plp verify`.
pub fn run(args: &VerifyArgs) -> Result<ExitCode, Diagnostics> {
    let source = args.source.source()?;
    let texts = args.query_texts()?;
    let analysis = crate::export::pipeline(&texts, args.discretise)
        .analysis(source, &mut crate::export::PrintWarnings)?
        .analysis;
    let options = args.check_options();
    let progress = std::io::stderr().is_terminal() && !args.json;
    let mut failed = false;
    let mut errors = Diagnostics::new();
    for (i, text) in texts.iter().enumerate() {
        let checked = if progress {
            let label = format!("[{}/{}] {text}", i + 1, texts.len());
            crate::status::with_run_counter(&label, |runs| {
                let options = CheckOptions {
                    progress: Some(runs),
                    ..options.clone()
                };
                analysis.check(i, &options)
            })
        } else {
            analysis.check(i, &options)
        };
        let answer = match checked {
            Ok(answer) => answer,
            Err(d) => {
                errors.extend(d.into_iter().map(|d| d.at(plp::ModelPath::query(i))));
                continue;
            }
        };
        failed |= answer.verdict().fails();
        if args.json {
            println!("{}", json(&answer));
        } else {
            println!("{answer}");
            for w in answer.warnings() {
                eprintln!("{w}");
            }
        }
        if i == 0
            && let (Some(run), Answer::Statistical(_)) = (args.replay, &answer)
        {
            println!("{}", analysis.replay(0, args.seed, run)?);
        }
    }
    if errors.has_errors() {
        return Err(errors);
    }
    Ok(if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
