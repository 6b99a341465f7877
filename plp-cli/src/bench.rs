//! `plp bench compile`: the paper's compile benchmark — from the original
//! tool's XML inputs to an UPPAAL file — over both benchmark families,
//! printed as a markdown table.
//!
//! For each size the inputs are first generated into a temporary directory
//! (not timed, [`plp::xml::generate`]); then a child process (this executable,
//! `plp bench compile-one`, a hidden command) loads, validates, translates
//! and writes the UPPAAL file into that directory, timing each phase, and
//! reports the times, the automata count, the file size and its own peak
//! resident set size. Running each size in a fresh process makes the peak
//! memory honest: it is the child's `VmHWM` ("high water mark" of the
//! resident set) read from `/proc/self/status` just before it exits, so it
//! covers everything the compilation ever held, plus the executable itself
//! (about 2 MB). The file and the directory are deleted afterwards.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

use clap::{Args, Subcommand, ValueEnum};
use plp::pipeline::{Observer, Source, Step};
use plp::reference::benchmarks;
use plp::uppaal::WriteOptions;
use plp::{Code, Diagnostic, Diagnostics};
use serde_json::json;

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
    Smc(crate::bench_verify::VerifyBench),
    /// The symbolic engine on the paper's `E<>` queries (the last leaf's
    /// `achieve_false` succeeds; the sequence's launcher is done).
    Symbolic(crate::bench_verify::VerifyBench),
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
const TREE_DEFAULT: [u32; 12] = [2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13];
/// The paper's sequence lengths.
const SEQUENCE_DEFAULT: [u32; 12] = [
    50, 100, 200, 400, 700, 1400, 2800, 5600, 11200, 22500, 45000, 90000,
];

/// One measurement, as the child reports it (one JSON line on stdout).
#[derive(Debug, Clone, Default)]
struct Measured {
    automata: u64,
    load: f64,
    validate: f64,
    translate: f64,
    write: f64,
    file_bytes: u64,
    /// Peak resident set in kB, if the platform tells.
    peak_kb: Option<u64>,
    /// CPU time of the whole child process in seconds, if the platform tells.
    cpu: Option<f64>,
    /// Peak resident set in kB once loaded (or built), and once translated.
    load_peak_kb: Option<u64>,
    translate_peak_kb: Option<u64>,
}

impl Measured {
    fn total(&self) -> f64 {
        self.load + self.validate + self.translate + self.write
    }
}

fn error(message: String, help: &str) -> Diagnostics {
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

/// Runs `plp bench`.
pub fn run(args: &BenchArgs) -> Result<ExitCode, Diagnostics> {
    match &args.command {
        BenchCommand::Compile(a) => run_compile(a),
        BenchCommand::CompileOne(a) => run_one(a),
        BenchCommand::Smc(a) => crate::bench_verify::run_smc(a),
        BenchCommand::Symbolic(a) => crate::bench_verify::run_symbolic(a),
    }
}

fn run_compile(args: &CompileBench) -> Result<ExitCode, Diagnostics> {
    let (trees, sequences) = match (&args.tree, &args.sequence) {
        (None, None) => (TREE_DEFAULT.to_vec(), SEQUENCE_DEFAULT.to_vec()),
        (t, s) => (
            t.as_ref().map(|t| t.0.clone()).unwrap_or_default(),
            s.as_ref().map(|s| s.0.clone()).unwrap_or_default(),
        ),
    };
    let mut runs: Vec<(FamilyName, u32)> = Vec::new();
    runs.extend(trees.into_iter().map(|h| (FamilyName::Tree, h)));
    runs.extend(sequences.into_iter().map(|n| (FamilyName::Sequence, n)));
    let exe = std::env::current_exe().map_err(|e| {
        error(
            format!("cannot find this executable to re-run it: {e}"),
            "run plp from a regular file",
        )
    })?;
    let base = args.temp_dir.clone().unwrap_or_else(std::env::temp_dir);

    let phase_header = match (args.phases, args.from) {
        (false, _) => "",
        (true, From::Xml) => {
            " CPU time (s) | load (s) | validate (s) | translate (s) | write (s) | peak after load (MB) | peak after translate (MB) |"
        }
        (true, From::Builder) => {
            " CPU time (s) | build (s) | validate (s) | translate (s) | write (s) | peak after build (MB) | peak after translate (MB) |"
        }
    };
    let phase_rule = if args.phases {
        "---:|---:|---:|---:|---:|---:|---:|"
    } else {
        ""
    };
    // What the measurements depend on besides the machine.
    eprintln!(
        "allocator: mimalloc, purge delay {} ms",
        crate::allocator::purge_delay()
    );
    println!(
        "| family | size | automata | wall time (s) | peak memory (MB) | UPPAAL file size (MB) |{phase_header}"
    );
    println!("|---|---:|---:|---:|---:|---:|{phase_rule}");
    for (family, size) in runs {
        let dir = base.join(format!(
            "plp-bench-{}-{}-{size}",
            std::process::id(),
            family_name(family)
        ));
        let measured = measure(&exe, &dir, family, size, args);
        let _ = std::fs::remove_dir_all(&dir);
        let m = measured?;
        eprintln!(
            "{} {size}: {:.3} s, {} kB peak",
            family_name(family),
            m.total(),
            m.peak_kb.unwrap_or(0)
        );
        let size_text = match family {
            FamilyName::Tree => format!("H={size}"),
            FamilyName::Sequence => format!("N={size}"),
        };
        let mb = |kb: Option<u64>| {
            kb.map_or_else(
                || "n/a".to_string(),
                |kb| format!("{:.0}", kb as f64 / 1024.0),
            )
        };
        let peak = mb(m.peak_kb);
        let mut row = format!(
            "| {} | {size_text} | {} | {:.3} | {peak} | {:.1} |",
            family_name(family),
            thousands(m.automata),
            m.total(),
            m.file_bytes as f64 / 1e6,
        );
        if args.phases {
            let cpu = m
                .cpu
                .map_or_else(|| "n/a".to_string(), |c| format!("{c:.3}"));
            row.push_str(&format!(
                " {cpu} | {:.3} | {:.3} | {:.3} | {:.3} | {} | {} |",
                m.load,
                m.validate,
                m.translate,
                m.write,
                mb(m.load_peak_kb),
                mb(m.translate_peak_kb)
            ));
        }
        println!("{row}");
    }
    Ok(ExitCode::SUCCESS)
}

fn family_name(f: FamilyName) -> &'static str {
    match f {
        FamilyName::Tree => "tree",
        FamilyName::Sequence => "sequence",
    }
}

/// `90111` → `90,111`.
fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// Generates the inputs (if from XML), runs the child (`--repeat` times),
/// keeps the fastest run.
fn measure(
    exe: &Path,
    dir: &Path,
    family: FamilyName,
    size: u32,
    args: &CompileBench,
) -> Result<Measured, Diagnostics> {
    std::fs::create_dir_all(dir).map_err(|e| {
        error(
            format!("cannot create `{}`: {e}", dir.display()),
            "give a writable --temp-dir",
        )
    })?;
    if args.from == From::Xml {
        match family {
            FamilyName::Tree => plp::xml::generate::write_tree(size, dir)?,
            FamilyName::Sequence => plp::xml::generate::write_sequence(size, dir)?,
        };
    }
    let mut best: Option<Measured> = None;
    let mut peak: Option<u64> = None;
    for _ in 0..args.repeat.max(1) {
        let m = run_child(exe, dir, family, size, args)?;
        peak = peak.max(m.peak_kb);
        if best.as_ref().is_none_or(|b| m.total() < b.total()) {
            best = Some(m);
        }
    }
    let mut best = best.unwrap_or_default();
    best.peak_kb = peak;
    Ok(best)
}

/// Runs `plp bench compile-one` once and parses its report.
fn run_child(
    exe: &Path,
    dir: &Path,
    family: FamilyName,
    size: u32,
    args: &CompileBench,
) -> Result<Measured, Diagnostics> {
    let size_arg = size.to_string();
    let dir_arg = dir.as_os_str();
    let mut cmd = Command::new(exe);
    cmd.args(["bench", "compile-one", "--family", family_name(family)])
        .args(["--size", &size_arg])
        .args([
            "--from",
            match args.from {
                From::Xml => "xml",
                From::Builder => "builder",
            },
        ])
        .arg("--dir")
        .arg(dir_arg);
    if args.compact {
        cmd.arg("--compact");
    }
    if crate::load_options().warnings_per_code.is_none() {
        cmd.arg("--all-warnings");
    }
    let out = cmd.output().map_err(|e| {
        error(
            format!("cannot run `{}`: {e}", exe.display()),
            "check that the executable is still there",
        )
    })?;
    if !out.status.success() {
        return Err(error(
            format!(
                "compiling {} {size} failed ({}):\n{}",
                family_name(family),
                out.status,
                String::from_utf8_lossy(&out.stderr)
            ),
            "run `plp gen` and `plp compile` on this size to see the diagnostics",
        ));
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout.lines().last().unwrap_or("");
    let v: serde_json::Value = serde_json::from_str(line).map_err(|e| {
        error(
            format!("the measuring process reported `{line}`: {e}"),
            "this is a bug in plp bench",
        )
    })?;
    let f = |k: &str| v.get(k).and_then(serde_json::Value::as_f64).unwrap_or(0.0);
    let u = |k: &str| v.get(k).and_then(serde_json::Value::as_u64);
    Ok(Measured {
        automata: u("automata").unwrap_or(0),
        load: f("load_s"),
        validate: f("validate_s"),
        translate: f("translate_s"),
        write: f("write_s"),
        file_bytes: u("file_bytes").unwrap_or(0),
        peak_kb: u("peak_rss_kb"),
        cpu: v.get("cpu_s").and_then(serde_json::Value::as_f64),
        load_peak_kb: u("load_peak_rss_kb"),
        translate_peak_kb: u("translate_peak_rss_kb"),
    })
}

/// The peak resident set size of this process in kB (`VmHWM`), on Linux.
fn peak_rss_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// The CPU time this process has used so far on all its threads, user and
/// system, in seconds: `utime + stime` of `/proc/self/stat`, in the kernel's
/// fixed 100 ticks per second, on Linux. On a busy machine it stays honest
/// where wall time grows with the wait for a CPU.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The command name (field 2) is parenthesised and may hold spaces.
    let rest = stat.get(stat.rfind(')')? + 1..)?;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // `rest` starts at field 3 (state): utime and stime are fields 14 and 15.
    let utime: u64 = fields.get(11)?.parse().ok()?;
    let stime: u64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) as f64 / 100.0)
}

/// Times the pipeline's steps and reads the peak memory after loading
/// and after translating.
struct StepClock {
    last: Instant,
    seconds: [f64; 4],
    load_peak: Option<u64>,
    translate_peak: Option<u64>,
}

impl Observer for StepClock {
    fn step_done(&mut self, step: Step, _: &Diagnostics) {
        let now = Instant::now();
        let k = match step {
            Step::Load => 0,
            Step::Validate => 1,
            Step::Translate => 2,
            Step::Write => 3,
        };
        self.seconds[k] += (now - self.last).as_secs_f64();
        self.last = now;
        match step {
            Step::Load => self.load_peak = peak_rss_kb(),
            Step::Translate => self.translate_peak = peak_rss_kb(),
            Step::Validate | Step::Write => {}
        }
    }
}

/// The child: load (or build), validate, translate, write with the
/// pipeline of `plp compile`; one JSON line.
fn run_one(args: &CompileOne) -> Result<ExitCode, Diagnostics> {
    let mut clock = StepClock {
        last: Instant::now(),
        seconds: [0.0; 4],
        load_peak: None,
        translate_peak: None,
    };
    let source = match args.from {
        From::Xml => Source::OriginalFormat {
            plp_dir: args.dir.join("plps"),
            control_graph: args.dir.join("control_graph.xml"),
            configurations: args.dir.join("configurations.xml"),
        },
        // Building is the "load" of the builder.
        From::Builder => Source::System(match args.family {
            FamilyName::Tree => benchmarks::tree(args.size)?,
            FamilyName::Sequence => benchmarks::sequence(args.size)?,
        }),
    };
    let file = args.dir.join("system.xml");
    let options = if args.compact {
        WriteOptions::compact()
    } else {
        WriteOptions::default()
    };
    let compiled =
        crate::export::pipeline(&[], None).compile(source, &file, &options, &mut clock)?;
    let _ = std::fs::remove_file(&file);
    let automata = compiled.analysis.network().stats().automata;
    let peak = peak_rss_kb();
    let cpu = cpu_seconds();
    let [load, validate, translate, write] = clock.seconds;
    println!(
        "{}",
        json!({
            "automata": automata,
            "load_s": load,
            "validate_s": validate,
            "translate_s": translate,
            "write_s": write,
            "file_bytes": compiled.file_bytes,
            "peak_rss_kb": peak,
            "load_peak_rss_kb": clock.load_peak,
            "translate_peak_rss_kb": clock.translate_peak,
            "cpu_s": cpu,
        })
    );
    // As `plp compile` does: the process ends here.
    std::mem::forget(compiled);
    Ok(ExitCode::SUCCESS)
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
        assert_eq!(thousands(90_111), "90,111");
        assert_eq!(thousands(701), "701");
    }
}
