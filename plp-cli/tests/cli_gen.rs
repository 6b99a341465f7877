//! `plp gen` and `plp bench compile` end to end, on small sizes.

use std::path::PathBuf;
use std::process::Command;

mod common;
use common::plp;

/// A fresh directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> TempDir {
        let dir = std::env::temp_dir().join(format!("plp-cli-gen-{}-{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        TempDir(dir)
    }

    fn path(&self, rest: &str) -> String {
        self.0.join(rest).display().to_string()
    }
}

/// `plp compile` of what `plp gen` wrote into `dir`, with `flags` first.
fn compile(dir: &TempDir, flags: &[&str]) -> (i32, String, String) {
    let (plps, graph, config, out) = (
        dir.path("plps"),
        dir.path("control_graph.xml"),
        dir.path("configurations.xml"),
        dir.path("system.xml"),
    );
    let mut args = vec!["compile"];
    args.extend_from_slice(flags);
    args.extend([
        plps.as_str(),
        graph.as_str(),
        config.as_str(),
        "-o",
        out.as_str(),
    ]);
    plp(&args)
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn gen_tree_then_compile() {
    let dir = TempDir::new("tree");
    let (code, stdout, stderr) = plp(&["gen", "tree", "2", &dir.path("")]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("wrote 16 PLP documents"), "{stdout}");
    assert!(stdout.contains("27 nodes"), "{stdout}");
    let files = std::fs::read_dir(dir.0.join("plps")).expect("plps").count();
    assert_eq!(files, 16);
    let (code, stdout, stderr) = compile(&dir, &[]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("43 automata"), "{stdout}");
}

#[test]
fn gen_sequence_then_compile() {
    let dir = TempDir::new("sequence");
    let (code, stdout, stderr) = plp(&["gen", "sequence", "12", &dir.path("")]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("wrote 12 PLP documents"), "{stdout}");
    let (code, stdout, stderr) = compile(&dir, &[]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("13 automata"), "{stdout}");
    // Each generated PLP gives the same warning: three are shown, nine counted.
    assert_eq!(
        stderr.matches("warning[PLP0002]: the effects").count(),
        3,
        "{stderr}"
    );
    assert!(
        stderr.contains("9 more PLP0002 warnings like the ones above are not shown"),
        "{stderr}"
    );
    assert!(stderr.contains("0 error(s), 12 warning(s)"), "{stderr}");
    let (code, _, stderr) = compile(&dir, &["--all-warnings"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        stderr.matches("warning[PLP0002]: the effects").count(),
        12,
        "{stderr}"
    );
    assert!(!stderr.contains("more PLP0002"), "{stderr}");
}

#[test]
fn gen_rejects_bad_sizes() {
    let dir = TempDir::new("bad");
    let (code, _, stderr) = plp(&["gen", "sequence", "0", &dir.path("")]);
    assert_eq!(code, 2);
    assert!(stderr.contains("PLP0109"), "{stderr}");
    let (code, _, stderr) = plp(&["gen", "tree", "17", &dir.path("")]);
    assert_eq!(code, 2);
    assert!(stderr.contains("PLP0151"), "{stderr}");
}

#[test]
fn bench_compile_prints_a_table() {
    let dir = TempDir::new("bench");
    std::fs::create_dir_all(&dir.0).expect("temp dir");
    for from in ["xml", "builder"] {
        let (code, stdout, stderr) = plp(&[
            "bench",
            "compile",
            "--tree",
            "1..2",
            "--sequence",
            "10",
            "--from",
            from,
            "--phases",
            "--temp-dir",
            &dir.path(""),
        ]);
        assert_eq!(code, 0, "{stderr}");
        let lines: Vec<&str> = stdout.lines().collect();
        assert_eq!(lines.len(), 5, "{stdout}");
        assert!(lines[0].starts_with("| family | size | automata | wall time (s) | peak memory (MB) | UPPAAL file size (MB) |"), "{stdout}");
        assert!(lines[2].starts_with("| tree | H=1 | 21 |"), "{stdout}");
        assert!(lines[3].starts_with("| tree | H=2 | 43 |"), "{stdout}");
        assert!(lines[4].starts_with("| sequence | N=10 | 11 |"), "{stdout}");
        assert_eq!(lines[4].matches('|').count(), 14, "{stdout}");
        assert!(
            lines[0].ends_with("| peak after translate (MB) |"),
            "{stdout}"
        );
        // Peaks only grow: after load ≤ after translate ≤ overall.
        let cells: Vec<&str> = lines[4].split('|').map(str::trim).collect();
        let num = |i: usize| cells[i].parse::<f64>().unwrap_or(f64::NAN);
        assert!(num(12) <= num(13) && num(13) <= num(5), "{stdout}");
    }
    // Nothing is left behind.
    assert_eq!(std::fs::read_dir(&dir.0).expect("lists").count(), 0);
}

#[test]
fn plp_runs_with_a_short_allocator_purge_delay_unless_told_another() {
    let dir = TempDir::new("purge");
    std::fs::create_dir_all(&dir.0).expect("temp dir");
    let bench = |value: Option<&str>| {
        let mut command = Command::new(env!("CARGO_BIN_EXE_plp"));
        command.args([
            "bench",
            "compile",
            "--sequence",
            "10",
            "--temp-dir",
            &dir.path(""),
        ]);
        match value {
            Some(v) => command.env("MIMALLOC_PURGE_DELAY", v),
            None => command.env_remove("MIMALLOC_PURGE_DELAY"),
        };
        let out = command.output().expect("runs");
        assert!(out.status.success());
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let stderr = bench(None);
    assert!(
        stderr.contains("allocator: mimalloc, purge delay 30 ms\n"),
        "{stderr}"
    );
    let stderr = bench(Some("250"));
    assert!(
        stderr.contains("allocator: mimalloc, purge delay 250 ms\n"),
        "{stderr}"
    );
}

#[test]
fn bench_rejects_a_bad_list() {
    let (code, _, stderr) = plp(&["bench", "compile", "--tree", "5..2"]);
    assert_ne!(code, 0);
    assert!(
        stderr.contains("`5..2` is not a size or a range"),
        "{stderr}"
    );
}
