//! `plp bench report`: every benchmark in one run, written as the
//! performance document (`docs/performance.md`): the command and the
//! machine at its top, then the compile table, the comparison with the
//! original tool, the statistical engine per size and its throughput, and
//! the symbolic engine per size in both orders and without its reduction,
//! and learning and monitoring on a log of 1,000,000 events.
//!
//! The original tool's numbers are the measurements of
//! `../shared/reference/benchmarks.md` (one run each on a 2-core machine);
//! every other number comes from the run that writes the document.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use plp::Diagnostics;

use super::compile::{CompileRow, measure_sizes, megabytes, size_label, thousands};
use super::verify::{BenchOrder, VerifyBench, smc_table, symbolic_table, throughput};
use super::{CompileBench, FamilyName, From, Sizes, error};

/// `plp bench report`.
#[derive(Args, Debug)]
pub struct ReportArgs {
    /// Where to write the document.
    #[arg(
        short,
        long,
        value_name = "FILE",
        default_value = "docs/performance.md"
    )]
    pub output: PathBuf,
    /// Compile each size K times (each in a fresh process), keeping the
    /// fastest time and the largest peak.
    #[arg(long, value_name = "K", default_value_t = 5)]
    pub repeat: u32,
    /// The directory for the compile benchmark's temporary files.
    #[arg(long, value_name = "DIR")]
    pub temp_dir: Option<PathBuf>,
    /// Small sizes only (trees of height 2 to 4, sequences of 50 and 100),
    /// each compiled once: a quick look at the document, not a measurement.
    #[arg(long)]
    pub quick: bool,
}

/// The original tool's compile measurements: family, size, wall time,
/// peak resident set, file size.
const ORIGINAL: [(FamilyName, u32, &str, &str, &str); 6] = [
    (FamilyName::Tree, 6, "1.0 s", "143 MB", "4.0 MB"),
    (FamilyName::Tree, 10, "8.8 s", "947 MB", "64 MB"),
    (FamilyName::Tree, 13, "301 s", "3.0 GB", "514 MB"),
    (FamilyName::Sequence, 700, "4.9 s", "249 MB", "7.2 MB"),
    (FamilyName::Sequence, 11200, "17.6 s", "1.4 GB", "116 MB"),
    (FamilyName::Sequence, 90000, "104 s", "10.3 GB", "936 MB"),
];

/// The sizes each part of the document measures.
struct Plan {
    trees: Vec<u32>,
    sequences: Vec<u32>,
    /// Tree heights searched without the reduction (it grows like 4^H).
    unreduced: Vec<u32>,
    repeat: u32,
    throughput_runs: u64,
    /// Events of the log that learning and monitoring read.
    log_events: u64,
}

impl Plan {
    fn of(args: &ReportArgs) -> Plan {
        if args.quick {
            Plan {
                trees: vec![2, 3, 4],
                sequences: vec![50, 100],
                unreduced: vec![2, 3],
                repeat: 1,
                throughput_runs: 200,
                log_events: 20_000,
            }
        } else {
            Plan {
                trees: super::TREE_DEFAULT.to_vec(),
                sequences: super::SEQUENCE_DEFAULT.to_vec(),
                unreduced: (2..=7).collect(),
                repeat: args.repeat.max(1),
                throughput_runs: 5000,
                log_events: 1_000_000,
            }
        }
    }

    fn verify_bench(&self, order: BenchOrder, no_reduction: bool) -> VerifyBench {
        VerifyBench {
            tree: Some(Sizes(self.trees.clone())),
            sequence: Some(Sizes(self.sequences.clone())),
            order,
            seed: plp::verify::DEFAULT_SEED,
            no_reduction,
        }
    }
}

/// Runs `plp bench report`.
pub fn run(args: &ReportArgs) -> Result<ExitCode, Diagnostics> {
    let plan = Plan::of(args);
    let command = if args.quick {
        format!("plp bench report --quick -o {}", args.output.display())
    } else {
        format!(
            "plp bench report --repeat {} -o {}",
            plan.repeat,
            args.output.display()
        )
    };
    let mut doc = header(&command);

    eprintln!("compile …");
    let compile = CompileBench {
        tree: Some(Sizes(plan.trees.clone())),
        sequence: Some(Sizes(plan.sequences.clone())),
        from: From::Xml,
        phases: true,
        compact: false,
        repeat: plan.repeat,
        temp_dir: args.temp_dir.clone(),
    };
    let rows = measure_sizes(&compile)?;
    doc.push_str(COMPILE_TEXT);
    doc.push_str(&super::compile::table(&rows, &compile));
    doc.push_str(&comparison(&rows));

    eprintln!("statistical engine …");
    doc.push_str(SMC_TEXT);
    doc.push_str(&smc_table(&plan.verify_bench(BenchOrder::Bfs, false))?);
    doc.push_str(&throughput_text(&plan)?);

    eprintln!("symbolic engine …");
    doc.push_str(SYMBOLIC_TEXT);
    doc.push_str("\n### Breadth-first\n\n");
    doc.push_str(&symbolic_table(&plan.verify_bench(BenchOrder::Bfs, false))?);
    doc.push_str("\n### Depth-first\n\n");
    doc.push_str(&symbolic_table(&plan.verify_bench(BenchOrder::Dfs, false))?);
    doc.push_str(UNREDUCED_TEXT);
    let unreduced = VerifyBench {
        tree: Some(Sizes(plan.unreduced.clone())),
        sequence: Some(Sizes(Vec::new())),
        ..plan.verify_bench(BenchOrder::Bfs, true)
    };
    doc.push_str(&symbolic_table(&unreduced)?);

    eprintln!("execution logs …");
    doc.push_str(LOGS_TEXT);
    doc.push_str(&super::logs::table(&super::logs::LogsBench {
        events: plan.log_events,
        repeat: plan.repeat.min(3),
        temp_dir: args.temp_dir.clone(),
    })?);

    std::fs::write(&args.output, doc).map_err(|e| {
        error(
            format!("cannot write `{}`: {e}", args.output.display()),
            "give a writable path with -o",
        )
    })?;
    eprintln!("wrote {}", args.output.display());
    Ok(ExitCode::SUCCESS)
}

/// The title, the command and the machine.
fn header(command: &str) -> String {
    format!(
        "# Performance\n\n\
         Produced by `{command}`, with a release build (`cargo build --release`),\n\
         on {machine}; plp {version}, mimalloc with a purge delay of {delay} ms.\n\
         Every number below comes from that one run,\n\
         except the original tool's, which are the measurements of\n\
         `benchmarks.md` in the project's reference material. Run the command\n\
         again to measure your machine; times vary by some percent from run to run.\n",
        machine = super::measure::machine(),
        version = env!("CARGO_PKG_VERSION"),
        delay = crate::allocator::purge_delay(),
    )
}

const COMPILE_TEXT: &str = "
## Compiling: the original tool's XML inputs to an UPPAAL file

The paper's compile benchmark on both families. For each size the inputs
are generated first (`plp gen`, not timed); then a fresh child process
loads, validates, translates and writes the UPPAAL file with default
options (layout, comments, indentation, shared templates), timing each
step. The peak memory is the child's own `VmHWM` (peak resident set, from
`/proc/self/status`, also read after loading and after translating); the
CPU time, all threads, user and system, comes from `/proc/self/stat`. Each
size ran the given number of times, each in a fresh process: the table
gives the fastest time and the largest peak.

";

/// The six sizes the original tool was measured at, next to ours.
fn comparison(rows: &[CompileRow]) -> String {
    let mut out = String::from(
        "\n## Against the original tool\n\n\
         The original Java tool on the same inputs (one run each, on a 2-core\n\
         machine), next to this run; sizes this run did not measure are left out.\n\n\
         | family | size | automata | original: wall | ours: wall | original: peak RSS | ours: peak | original: file | ours: file |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let mut compared = 0;
    for (family, size, wall, peak, file) in ORIGINAL {
        let Some(row) = rows.iter().find(|r| r.family == family && r.size == size) else {
            continue;
        };
        compared += 1;
        let m = &row.measured;
        let _ = writeln!(
            out,
            "| {} | {} | {} | {wall} | {:.3} s | {peak} | {} MB | {file} | {:.1} MB |",
            super::family_name(family),
            size_label(family, size),
            thousands(m.automata),
            m.total(),
            megabytes(m.peak_kb),
            m.file_bytes as f64 / 1e6,
        );
    }
    if compared == 0 {
        out.push_str("\n(This run measured none of these sizes.)\n");
    }
    out
}

const SMC_TEXT: &str = "
## Statistical engine

The paper's `Pr` queries (tree: `direction == 1` within 100; sequence: the
launcher done within 3N) at UPPAAL's defaults (ε = α = 0.05), seed 1, on
every core. `engine` is the engine's time, including compiling the network
for simulation; `wall` adds building and translating the system. The exact
answers are 0.4995 (tree) and 0.999ᴺ (sequence); one 95 % interval in
twenty is expected to miss its exact value.

";

/// The simulator's throughput on the sequence of 700 PLPs, on one thread
/// and on every core.
fn throughput_text(plan: &Plan) -> Result<String, Diagnostics> {
    let runs = plan.throughput_runs;
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let (one, r1) = throughput(700, runs, 1)?;
    let (all, rn) = throughput(700, runs, cores)?;
    Ok(format!(
        "\nThroughput of the simulator on the sequence of 700 PLPs, {runs} runs to the\n\
         bound 2100 (`plp verify --example sequence:700 --query 'Pr[<=2100; {runs}](<> node_sequential_00001.done)' --threads K --json`):\n\n\
         | threads | transitions | engine (s) | M transitions/s | per thread |\n\
         |---:|---:|---:|---:|---:|\n\
         | 1 | {} | {:.3} | {:.1} | {:.1} |\n\
         | {cores} | {} | {:.3} | {:.1} | {:.1} |\n",
        r1.transitions,
        r1.wall_time_s,
        one / 1e6,
        one / 1e6,
        rn.transitions,
        rn.wall_time_s,
        all / 1e6,
        all / 1e6 / cores as f64,
    ))
}

const SYMBOLIC_TEXT: &str = "
## Symbolic engine

The paper's `E<>` queries (tree: the last leaf's `achieve_false` succeeds;
sequence: the launcher is done), without traces. `states` are stored
states; `reduced` the states expanded with the moves of a single committed
automaton (partial-order reduction, `plp_verify::symbolic::reduction`);
`engine` is the checker's time, `wall` includes building and translating
the system.
";

const LOGS_TEXT: &str = "
## Execution logs

Learning and monitoring (`plp bench logs`) on the JSON Lines log of
simulated missions of the door-crossing system (`plp simulate --example door
--time 60`): the commands in a child process each (wall time, the fastest of
the runs: reading, pairing runs, fitting every runtime family, comparing
with the system), and the online monitor on the same events in memory, on
one thread.

";

const UNREDUCED_TEXT: &str = "
### Without the reduction

Breadth-first search that stores every interleaving of the zero-time
committed steps (a finishing node's `done` step, the forks of a concurrent
node, the launches of PLPs) grows like 4^H on the trees (`--no-reduction`):

";
