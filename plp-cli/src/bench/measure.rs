//! The measuring machinery of `plp bench compile`: each measurement runs
//! in a child process of its own (this executable, `plp bench compile-one`,
//! a hidden command), which loads, validates, translates and writes the
//! UPPAAL file with the pipeline `plp compile` runs, timing each step, and
//! reports the times, the automata count, the file size and its own peak
//! resident set size as one JSON line. Running each size in a fresh process
//! makes the peak memory honest: it is the child's `VmHWM` ("high water
//! mark" of the resident set) read from `/proc/self/status` just before it
//! exits, so it covers everything the compilation ever held, plus the
//! executable itself (about 2 MB). CPU time comes from `/proc/self/stat`.

use std::path::Path;
use std::process::{Command, ExitCode};
use std::time::Instant;

use plp::Diagnostics;
use plp::pipeline::{Observer, Source, Step};
use plp::reference::benchmarks;
use plp::uppaal::WriteOptions;
use serde_json::json;

use super::{CompileBench, CompileOne, FamilyName, From, error, family_name};

/// One measurement, as the child reports it (one JSON line on stdout).
#[derive(Debug, Clone, Default)]
pub struct Measured {
    pub automata: u64,
    pub load: f64,
    pub validate: f64,
    pub translate: f64,
    pub write: f64,
    pub file_bytes: u64,
    /// Peak resident set in kB, if the platform tells.
    pub peak_kb: Option<u64>,
    /// CPU time of the whole child process in seconds, if the platform tells.
    pub cpu: Option<f64>,
    /// Peak resident set in kB once loaded (or built), and once translated.
    pub load_peak_kb: Option<u64>,
    pub translate_peak_kb: Option<u64>,
}

impl Measured {
    /// Load (or build), validate, translate and write, in seconds.
    pub fn total(&self) -> f64 {
        self.load + self.validate + self.translate + self.write
    }
}

/// One size to measure: the executable to run as the child, the directory
/// of its inputs and output, the family and size, and the options.
pub struct Job<'a> {
    pub exe: &'a Path,
    pub dir: &'a Path,
    pub family: FamilyName,
    pub size: u32,
    pub args: &'a CompileBench,
}

/// Generates the inputs (if from XML), runs the child (`--repeat` times),
/// keeps the fastest run.
pub fn measure(job: &Job<'_>) -> Result<Measured, Diagnostics> {
    let Job {
        dir,
        family,
        size,
        args,
        ..
    } = *job;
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
        let m = run_child(job)?;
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
fn run_child(job: &Job<'_>) -> Result<Measured, Diagnostics> {
    let Job {
        exe,
        dir,
        family,
        size,
        args,
    } = *job;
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
pub fn run_one(args: &CompileOne) -> Result<ExitCode, Diagnostics> {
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

/// The machine, for people: CPU model, cores, memory and kernel, from
/// `/proc` (what cannot be read is left out).
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo").ok().and_then(|t| {
        t.lines()
            .find(|l| l.starts_with("model name"))
            .and_then(|l| l.split_once(':'))
            .map(|(_, v)| v.trim().to_string())
    });
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let memory = std::fs::read_to_string("/proc/meminfo").ok().and_then(|t| {
        let line = t.lines().find(|l| l.starts_with("MemTotal:"))?;
        let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(format!("{:.0} GiB", kb as f64 / (1024.0 * 1024.0)))
    });
    let kernel = std::fs::read_to_string("/proc/sys/kernel/osrelease")
        .ok()
        .map(|k| format!("Linux {}", k.trim()));
    let mut parts = vec![format!(
        "{} core{}",
        cores,
        if cores == 1 { "" } else { "s" }
    )];
    parts.extend(memory);
    parts.extend(kernel);
    match cpu {
        Some(cpu) => format!("{cpu} ({})", parts.join(", ")),
        None => parts.join(", "),
    }
}
