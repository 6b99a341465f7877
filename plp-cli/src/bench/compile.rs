//! `plp bench compile`: the paper's compile benchmark — from the original
//! tool's XML inputs to an UPPAAL file — over both benchmark families,
//! printed as a markdown table.
//!
//! For each size the inputs are first generated into a temporary directory
//! (not timed, [`plp::xml::generate`]); then a child process measures one
//! compilation ([`super::measure`]), `--repeat` times, keeping the fastest
//! run and the largest peak. The file and the directory are deleted
//! afterwards.

use std::fmt::Write as _;
use std::process::ExitCode;

use plp::Diagnostics;

use super::measure::{Job, Measured, measure};
use super::{CompileBench, FamilyName, From, SEQUENCE_DEFAULT, TREE_DEFAULT, error, family_name};

/// One size's measurement.
#[derive(Debug, Clone)]
pub struct CompileRow {
    /// The family.
    pub family: FamilyName,
    /// The tree's height or the sequence's length.
    pub size: u32,
    /// The fastest run, with the largest peak of all runs.
    pub measured: Measured,
}

/// Runs `plp bench compile`: the table on stdout, a line per size on stderr
/// as it is measured.
pub fn run(args: &CompileBench) -> Result<ExitCode, Diagnostics> {
    // What the measurements depend on besides the machine.
    eprintln!(
        "allocator: mimalloc, purge delay {} ms",
        crate::allocator::purge_delay()
    );
    let rows = measure_sizes(args)?;
    print!("{}", table(&rows, args));
    Ok(ExitCode::SUCCESS)
}

/// Measures every size `args` names (both families' paper sizes by default).
pub fn measure_sizes(args: &CompileBench) -> Result<Vec<CompileRow>, Diagnostics> {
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
    let mut rows = Vec::new();
    for (family, size) in runs {
        let dir = base.join(format!(
            "plp-bench-{}-{}-{size}",
            std::process::id(),
            family_name(family)
        ));
        let measured = measure(&Job {
            exe: &exe,
            dir: &dir,
            family,
            size,
            args,
        });
        let _ = std::fs::remove_dir_all(&dir);
        let measured = measured?;
        eprintln!(
            "{} {size}: {:.3} s, {} kB peak",
            family_name(family),
            measured.total(),
            measured.peak_kb.unwrap_or(0)
        );
        rows.push(CompileRow {
            family,
            size,
            measured,
        });
    }
    Ok(rows)
}

/// The markdown table of `rows`, with the phase columns when `args.phases`.
pub fn table(rows: &[CompileRow], args: &CompileBench) -> String {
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
    let mut out = format!(
        "| family | size | automata | wall time (s) | peak memory (MB) | UPPAAL file size (MB) |{phase_header}\n|---|---:|---:|---:|---:|---:|{phase_rule}\n"
    );
    for row in rows {
        let m = &row.measured;
        let _ = write!(
            out,
            "| {} | {} | {} | {:.3} | {} | {:.1} |",
            family_name(row.family),
            size_label(row.family, row.size),
            thousands(m.automata),
            m.total(),
            megabytes(m.peak_kb),
            m.file_bytes as f64 / 1e6,
        );
        if args.phases {
            let cpu = m
                .cpu
                .map_or_else(|| "n/a".to_string(), |c| format!("{c:.3}"));
            let _ = write!(
                out,
                " {cpu} | {:.3} | {:.3} | {:.3} | {:.3} | {} | {} |",
                m.load,
                m.validate,
                m.translate,
                m.write,
                megabytes(m.load_peak_kb),
                megabytes(m.translate_peak_kb)
            );
        }
        out.push('\n');
    }
    out
}

/// `H=13` for a tree, `N=700` for a sequence.
pub fn size_label(family: FamilyName, size: u32) -> String {
    match family {
        FamilyName::Tree => format!("H={size}"),
        FamilyName::Sequence => format!("N={size}"),
    }
}

/// kB as whole MB, or `n/a`.
pub fn megabytes(kb: Option<u64>) -> String {
    kb.map_or_else(
        || "n/a".to_string(),
        |kb| format!("{:.0}", kb as f64 / 1024.0),
    )
}

/// `90111` → `90,111`.
pub fn thousands(n: u64) -> String {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_for_people() {
        assert_eq!(thousands(90_111), "90,111");
        assert_eq!(thousands(701), "701");
        assert_eq!(megabytes(Some(2048)), "2");
        assert_eq!(megabytes(None), "n/a");
        assert_eq!(size_label(FamilyName::Tree, 13), "H=13");
    }
}
