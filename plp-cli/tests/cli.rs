//! The `plp` command end to end: export, compile, and its errors.

use std::path::{Path, PathBuf};

mod common;
use common::plp;

fn examples() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/reference/plps_verification/Examples");
    dir.is_dir().then_some(dir)
}

/// `plp compile` on a reference example's PLPs, graph and configuration.
fn compile_example(
    dir: &Path,
    graph: &str,
    config: &str,
    out: &Path,
    extra: &[&str],
) -> (i32, String, String) {
    let mut args = vec![
        "compile".to_string(),
        dir.join("plps").display().to_string(),
        dir.join(graph).display().to_string(),
        dir.join(config).display().to_string(),
        "-o".to_string(),
        out.display().to_string(),
    ];
    args.extend(extra.iter().map(|a| (*a).to_string()));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    plp(&args)
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("plp-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

#[test]
fn export_writes_a_checked_file() {
    let out = temp("door.xml");
    let o = out.to_str().expect("utf-8 path");
    let (code, stdout, stderr) = plp(&[
        "export",
        "--example",
        "door",
        "-o",
        o,
        "--query",
        "Pr[<=30](<> cross_door.done)",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("7 automata"), "{stdout}");
    let xml = std::fs::read_to_string(&out).expect("written");
    let found = plp::uppaal::check_document(&xml);
    assert!(found.is_empty(), "{found}");
    assert!(
        xml.contains("Pr[&lt;=30](&lt;&gt; cross_door_busy == 0)"),
        "{xml}"
    );
}

#[test]
fn compile_reads_the_original_inputs() {
    let Some(ex) = examples() else {
        eprintln!("skipped: the reference examples are not beside the workspace");
        return;
    };
    let out = temp("example_02.xml");
    let (code, stdout, stderr) = compile_example(
        &ex.join("example_02"),
        "control_graph.xml",
        "configurations.xml",
        &out,
        &[],
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("7 PLPs, 10 control nodes"), "{stdout}");
    assert!(stdout.contains("17 automata"), "{stdout}");
}

/// Every control graph of the original tool's examples that it turned into a
/// model compiles, and the file passes the document check. (The generator
/// templates of `example_comprehensive_test` and the stale
/// `control_graph_test_2_maintains.xml` are rejected on purpose; see
/// `plp-xml/tests/examples.rs`.)
#[test]
fn compile_accepts_every_example_graph() {
    let Some(ex) = examples() else {
        eprintln!("skipped: the reference examples are not beside the workspace");
        return;
    };
    let cases = [
        (
            "example_00",
            "control_graph.xml",
            "configurations.xml",
            "5 PLPs, 12 control nodes",
        ),
        (
            "example_02",
            "control_graph.xml",
            "configurations.xml",
            "7 PLPs, 10 control nodes",
        ),
        (
            "example_comprehensive_test",
            "control_graph.xml",
            "configurations.xml",
            "8 PLPs",
        ),
        (
            "example_loops",
            "concurrent_control_graph.xml",
            "concurrent_configurations.xml",
            "7 PLPs",
        ),
        (
            "example_loops",
            "condition_control_graph.xml",
            "condition_configurations.xml",
            "7 PLPs",
        ),
        (
            "example_loops",
            "probability_control_graph.xml",
            "probability_configurations.xml",
            "7 PLPs",
        ),
        (
            "example_loops",
            "sequential_control_graph.xml",
            "sequential_configurations.xml",
            "7 PLPs",
        ),
        (
            "example_scalability_test",
            "control_graph.xml",
            "configurations.xml",
            "1 PLPs",
        ),
    ];
    for (example, graph, config, counts) in cases {
        let out = temp(&format!("{example}-{graph}"));
        let (code, stdout, stderr) = compile_example(&ex.join(example), graph, config, &out, &[]);
        assert_eq!(code, 0, "{example}/{graph}:\n{stderr}");
        assert!(stdout.contains(counts), "{example}/{graph}: {stdout}");
        let xml = std::fs::read_to_string(&out).expect("written");
        let found = plp::uppaal::check_document(&xml);
        assert!(found.is_empty(), "{example}/{graph}: {found}");
    }
}

/// `example_00` compiles with warnings that say what was read how: its empty
/// nodes (PLP0109), and parameters configured as numbers but compared with
/// TRUE/FALSE (PLP0003).
#[test]
fn example_00_compiles_with_located_warnings() {
    let Some(ex) = examples() else {
        eprintln!("skipped: the reference examples are not beside the workspace");
        return;
    };
    let out = temp("example_00.xml");
    let (code, _, stderr) = compile_example(
        &ex.join("example_00"),
        "control_graph.xml",
        "configurations.xml",
        &out,
        &["--all-warnings"],
    );
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stderr.matches("warning[PLP0109]").count(), 3, "{stderr}");
    assert!(
        stderr.contains("`node_condition_2` has no branches"),
        "{stderr}"
    );
    assert!(
        stderr.contains(
            "warning[PLP0003]: `_achieve_walk_given_distance_clear_path` is a number but is compared with or assigned TRUE or FALSE"
        ),
        "{stderr}"
    );
    assert!(
        stderr.contains("plps/achieve_walk_given_distance.xml:2:1"),
        "{stderr}"
    );
    // `energy_level` (configured `0`) is assigned `energy_level -
    // energy_consumed` with `energy_consumed` real: it is real too, an
    // integer in units of 1/100 like every real of this system.
    let xml = std::fs::read_to_string(&out).expect("written");
    assert!(
        xml.contains("int[-3276800,3276700] _achieve_walk_given_distance_energy_level = 0;"),
        "energy_level is not declared real"
    );
}

#[test]
fn bad_input_gives_a_coded_error_and_status_2() {
    let out = temp("x.xml");
    let (code, _, stderr) = plp(&[
        "export",
        "--example",
        "tree:x",
        "-o",
        out.to_str().expect("path"),
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("error[PLP0002]"), "{stderr}");
    let (code, _, stderr) = plp(&[
        "export",
        "--example",
        "door",
        "-o",
        out.to_str().expect("path"),
        "--query",
        "Pr[<=30](<> dor_open)",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("PLP0204") && stderr.contains("door_open"),
        "{stderr}"
    );
    let (code, _, stderr) = plp(&["export", "-o", out.to_str().expect("path")]);
    assert_eq!(code, 2);
    assert!(stderr.contains("no system given"), "{stderr}");
}

#[test]
fn bench_smc_and_symbolic_print_a_row_per_size() {
    let (code, stdout, stderr) = plp(&["bench", "smc", "--sequence", "10"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("| sequence | 10 | 11 |"), "{stdout}");
    let (code, stdout, stderr) = plp(&["bench", "symbolic", "--tree", "1", "--order", "dfs"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("| tree | 1 |") && stdout.contains("| true |"),
        "{stdout}"
    );
}

#[test]
fn verify_symbolic_with_and_without_reduction() {
    let q = "E<> direction == 1";
    let (code, with, stderr) = plp(&["verify", "--example", "tree:3", "--query", q, "--json"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        with.contains("\"satisfied\":true") && with.contains("\"reduction\":true"),
        "{with}"
    );
    let (code, without, stderr) = plp(&[
        "verify",
        "--example",
        "tree:3",
        "--query",
        q,
        "--json",
        "--no-reduction",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        without.contains("\"satisfied\":true") && without.contains("\"reduction\":false"),
        "{without}"
    );
    let (code, stdout, stderr) = plp(&["bench", "symbolic", "--tree", "2", "--no-reduction"]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("| off |") && stdout.contains("| true |"),
        "{stdout}"
    );
}

#[test]
fn verify_fetch_contains_the_exact_probability() {
    let (code, stdout, stderr) = plp(&[
        "verify",
        "--example",
        "fetch",
        "--query",
        "Pr[<=100](<> fetch.done)",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("JSON");
    let (lo, hi) = (
        v["lower"].as_f64().unwrap_or(1.0),
        v["upper"].as_f64().unwrap_or(0.0),
    );
    let exact = plp::reference::fetch_done_probability();
    assert!(
        lo <= exact && exact <= hi,
        "[{lo}, {hi}] ∌ {exact}: {stdout}"
    );
    let (code, stdout, stderr) = plp(&[
        "verify",
        "--example",
        "fetch",
        "--query",
        "A[] !grasp.trap_concurrent_0",
        "--json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("\"satisfied\":true"), "{stdout}");
}

/// The exit status follows the verdict, whichever engine answered: 0 when
/// every property holds or only estimates were asked, 1 when one is
/// violated or undecided (a symbolic search stopped by a limit, a
/// sequential test stopped by its run limit).
#[test]
fn verify_exit_status_follows_the_verdict() {
    let cases: [(&[&str], i32); 6] = [
        (&["--query", "Pr[<=30](<> cross_door.done)"], 0),
        (&["--query", "Pr[<=30](<> cross_door.done) >= 0.5"], 0),
        (&["--query", "Pr[<=30](<> cross_door.done) >= 0.95"], 1),
        (&["--query", "E<> cross_door.done"], 0),
        (&["--query", "A[] !cross_door.done"], 1),
        (&["--query", "A[] !cross_door.done", "--max-states", "2"], 1),
    ];
    for (extra, expected) in cases {
        let mut args = vec!["verify", "--example", "door", "--json"];
        args.extend_from_slice(extra);
        let (code, stdout, stderr) = plp(&args);
        assert_eq!(code, expected, "{extra:?}\n{stdout}\n{stderr}");
    }
    let (_, stdout, _) = plp(&[
        "verify",
        "--example",
        "door",
        "--json",
        "--query",
        "A[] !cross_door.done",
        "--max-states",
        "2",
    ]);
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("JSON");
    assert_eq!(v["satisfied"], serde_json::Value::Null, "{stdout}");
    assert!(v["limit"].is_string(), "{stdout}");
}

/// `plp bench report` writes the performance document: the command and the
/// machine first, then every table.
#[test]
fn bench_report_writes_the_performance_document() {
    let out = temp("performance.md");
    let o = out.to_str().expect("utf-8 path");
    let (code, _, stderr) = plp(&["bench", "report", "--quick", "-o", o]);
    assert_eq!(code, 0, "{stderr}");
    let doc = std::fs::read_to_string(&out).expect("written");
    assert!(
        doc.starts_with("# Performance\n\nProduced by `plp bench report --quick -o "),
        "{doc}"
    );
    for section in [
        "## Compiling",
        "## Against the original tool",
        "## Statistical engine",
        "| 1 | ",
        "## Symbolic engine",
        "### Breadth-first",
        "### Depth-first",
        "### Without the reduction",
        "| tree | H=4 | 175 |",
        "| sequence | 100 | 101 | `E<> node_sequential_00001.done` | Dfs |",
        "| off |",
    ] {
        assert!(doc.contains(section), "missing `{section}`:\n{doc}");
    }
}

#[test]
fn a_system_document_is_a_system_for_verify_and_export() {
    let doc = temp("door_crossing.plp.json");
    plp::system_file::write(&plp::reference::door_crossing().expect("builds"), &doc)
        .expect("written");
    let doc = doc.display().to_string();
    let (code, out, err) = plp(&["verify", &doc, "--query", "E<> cross_door.done"]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(out.contains("E<> cross_door.done"), "{out}");
    let xml = temp("from_document.xml");
    let (code, _, err) = plp(&["export", &doc, "-o", &xml.display().to_string()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        std::fs::read_to_string(&xml)
            .expect("written")
            .contains("open_door")
    );
    // Hand-edited into something that is not a system: a coded error.
    let bad = temp("bad.plp.json");
    std::fs::write(
        &bad,
        "{\"format\": \"plp-system\", \"version\": 1, \"system\": []}",
    )
    .expect("written");
    let (code, _, err) = plp(&[
        "verify",
        &bad.display().to_string(),
        "--query",
        "E<> deadlock",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("PLP0420"), "{err}");
}
