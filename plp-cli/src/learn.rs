//! `plp learn`: PLP numbers from an execution log — success and failure
//! probabilities with exact intervals, fitted runtimes — compared with what
//! a system declares, and written back as Rust or XML.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use plp::logs::learn::{LearnOptions, Learned, LearnedPlp, Learner, RuntimeFit};
use plp::logs::{emit, interval::Interval};
use plp::model::System;
use plp::{Code, Diagnostic, Diagnostics};

use crate::log_input::LogArgs;
use crate::source::SourceArgs;

/// `plp learn`.
#[derive(Args, Debug)]
pub struct LearnArgs {
    #[command(flatten)]
    pub log: LogArgs,
    #[command(flatten)]
    pub system: SourceArgs,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Write the learned PLPs: `--emit rust` prints them as builder code and
    /// as `#[plp::plp(...)]` attributes; `--emit xml DIR` writes them in the
    /// original tool's format.
    #[arg(long, num_args = 1..=2, value_names = ["FORM", "DIR"])]
    pub emit: Vec<String>,
    /// Split the numbers by this parameter's or variable's value at the start.
    #[arg(long, value_name = "NAME")]
    pub by: Option<String>,
    /// Treat the declared success probability as a Beta prior worth K runs
    /// and report the posterior too.
    #[arg(long, value_name = "K")]
    pub prior_weight: Option<f64>,
    /// Confidence of the intervals; declared runtimes are rejected by the
    /// Kolmogorov–Smirnov test at 1 − C.
    #[arg(long, value_name = "C", default_value_t = 0.95)]
    pub confidence: f64,
}

/// What `--emit` asks for.
enum Emit {
    Rust,
    Xml(PathBuf),
}

impl LearnArgs {
    fn emit(&self) -> Result<Option<Emit>, Diagnostics> {
        let bad = |m: String| {
            Diagnostics::from(
                Diagnostic::error(Code::LogOption, m)
                    .with_help("write --emit rust, or --emit xml DIR"),
            )
        };
        match self.emit.as_slice() {
            [] => Ok(None),
            [f] if f == "rust" => Ok(Some(Emit::Rust)),
            [f, dir] if f == "xml" => Ok(Some(Emit::Xml(PathBuf::from(dir)))),
            [f] if f == "xml" => Err(bad("--emit xml needs a directory".into())),
            [f, ..] => Err(bad(format!("--emit {f}: unknown form"))),
        }
    }
}

/// Runs `plp learn`.
pub fn run(args: &LearnArgs) -> Result<ExitCode, Diagnostics> {
    let emit = args.emit()?;
    let system = crate::log_input::system(&args.system)?;
    let opts = LearnOptions {
        confidence: args.confidence,
        by: args.by.clone(),
        prior_weight: args.prior_weight,
    };
    let mut learner = Learner::new(system.as_ref(), opts)?;
    let (records, skipped, mut warnings) =
        crate::log_input::read(&args.log, |e, n| learner.push(e, n))?;
    let mut learned = learner.finish();
    learned.records = records;
    learned.skipped = skipped;
    warnings.append(std::mem::take(&mut learned.warnings));
    if !warnings.is_empty() {
        crate::print_diagnostics(&warnings);
    }
    if args.json {
        println!("{}", serde_json::to_string(&learned).unwrap_or_default());
    } else {
        print!("{}", text(&learned));
    }
    match emit {
        Some(Emit::Rust) => print!("{}", rust(&learned, system.as_ref())),
        Some(Emit::Xml(dir)) => {
            let plps = learned_plps(&learned, system.as_ref());
            let written = plp::xml::write::write_plp_dir(&plps, system.as_ref(), &dir)?;
            eprintln!("wrote {} PLP documents to {}", written.len(), dir.display());
        }
        None => {}
    }
    Ok(if learned.flags().next().is_some() {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// The learned PLPs as models.
fn learned_plps(learned: &Learned, system: Option<&System>) -> Vec<plp::model::Plp> {
    learned
        .plps
        .iter()
        .map(|l| emit::learned_plp(l, system.and_then(|s| s.plp(&l.name))))
        .collect()
}

/// The learned PLPs as builder code (a module of functions) and as attributes.
fn rust(learned: &Learned, system: Option<&System>) -> String {
    let plps = learned_plps(learned, system);
    let mut out = String::from("\n// ── The learned PLPs, builder form ──\n\n");
    out.push_str(&plp::builder::code::plp_builder_module(
        &plps,
        "plp::prelude",
    ));
    out.push_str("\n// ── The learned PLPs, attribute form (add `world = …` to check them against your world) ──\n\n");
    for p in &plps {
        let _ = writeln!(
            out,
            "{}",
            plp::builder::code::plp_attribute(p, None, system)
        );
    }
    out
}

fn interval(i: &Interval) -> String {
    if i.estimate.is_nan() {
        return "—".into();
    }
    format!("{:.4}  [{:.4}, {:.4}]", i.estimate, i.lower, i.upper)
}

fn runtime(r: &RuntimeFit) -> String {
    format!(
        "{}  (KS D = {:.4}, p = {:.3}; {} runs)",
        r.distribution(),
        r.ks_statistic,
        r.ks_p,
        r.samples
    )
}

/// The text `plp learn` prints.
fn text(learned: &Learned) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} records{}; intervals at {} % confidence",
        learned.records,
        if learned.skipped > 0 {
            format!(", {} skipped", learned.skipped)
        } else {
            String::new()
        },
        learned.confidence * 100.0
    );
    for p in &learned.plps {
        plp_text(&mut out, p);
    }
    let flags = learned.flags().count();
    if flags > 0 {
        let _ = writeln!(
            out,
            "\n{flags} declared number{} contradicted by the log",
            if flags == 1 { " is" } else { "s are" }
        );
    }
    out
}

fn plp_text(out: &mut String, p: &LearnedPlp) {
    let _ = writeln!(out, "\n{} ({}): {} runs", p.name, p.kind, p.runs);
    let _ = writeln!(out, "  success            {}", interval(&p.success));
    if let Some(post) = &p.posterior {
        let _ = writeln!(out, "  posterior          {}", interval(post));
    }
    for c in &p.cases {
        let _ = writeln!(
            out,
            "    if {:<14} {}  ({} runs, declared {})",
            c.condition,
            interval(&c.success),
            c.runs,
            c.declared
        );
    }
    for m in &p.failure_modes {
        let _ = writeln!(out, "  failed {:<11} {}", m.name, interval(&m.probability));
    }
    if let Some(o) = &p.observation {
        let _ = writeln!(
            out,
            "  fails to observe   {}",
            interval(&o.failure_to_observe)
        );
        match &o.correct {
            Some(c) => {
                let _ = writeln!(
                    out,
                    "  correct            {}  ({} judged)",
                    interval(c),
                    o.judged
                );
            }
            None => {
                let _ = writeln!(
                    out,
                    "  correct            — (the log carries no ground truth)"
                );
            }
        }
    }
    if let Some(r) = &p.runtime {
        let _ = writeln!(out, "  runtime (success)  {}", runtime(r));
    }
    if let Some(r) = &p.failure_runtime {
        let _ = writeln!(out, "  runtime (failure)  {}", runtime(r));
    }
    if let Some(by) = &p.by {
        for g in &by.groups {
            let value = g
                .value
                .map_or("(not logged)".to_string(), |v| v.to_string());
            let _ = writeln!(
                out,
                "  {} = {:<10} success {}  ({} runs){}",
                by.name,
                value,
                interval(&g.success),
                g.runs,
                g.runtime
                    .as_ref()
                    .map(|r| format!(", runtime {}", r.distribution()))
                    .unwrap_or_default()
            );
        }
    }
    for f in &p.flags {
        let _ = writeln!(out, "  ! {}", f.message);
    }
}
