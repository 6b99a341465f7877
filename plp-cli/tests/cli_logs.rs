//! `plp simulate`, `plp learn` and `plp monitor` end to end: logs written,
//! learned back, monitored; bad records, options and exit statuses.

use std::path::PathBuf;

mod common;
use common::plp;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("plp-cli-logs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

fn simulate(name: &str, runs: &str) -> String {
    let path = temp(name).display().to_string();
    let (code, _, err) = plp(&[
        "simulate",
        "--example",
        "door",
        "--runs",
        runs,
        "--time",
        "60",
        "--log",
        &path,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains(&format!("missions to {path}")), "{err}");
    path
}

#[test]
fn a_simulated_log_is_learned_back_in_every_container() {
    for name in ["door.jsonl", "door.csv", "door.mcap"] {
        let log = simulate(name, "300");
        let (code, out, err) = plp(&["learn", &log, "--example", "door", "--json"]);
        assert!(code == 0 || code == 1, "{name}: {err}");
        let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
        let plps = v["plps"].as_array().expect("plps");
        let open = plps
            .iter()
            .find(|p| p["name"] == "open_door")
            .expect("open_door learned");
        assert!(open["runs"].as_u64().expect("runs") > 100, "{name}: {open}");
        let p = open["success"]["estimate"].as_f64().expect("estimate");
        assert!((p - 0.9).abs() < 0.1, "{name}: {p}");
        assert_eq!(open["runtime"]["family"], "uniform", "{name}");
        assert!(open["runtime"]["params"]["lo"].as_f64().expect("lo") >= 2.0);
        assert_eq!(v["skipped"], 0);
        assert!(v["records"].as_u64().expect("records") > 1000);
    }
}

#[test]
fn learning_without_a_system_and_the_text_report() {
    let log = simulate("plain.jsonl", "100");
    let (code, out, err) = plp(&["learn", &log]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("open_door (achieve)"), "{out}");
    assert!(out.contains("success"), "{out}");
    assert!(out.contains("runtime (success)  uniform("), "{out}");
    // The observe PLP is recognised by its observed values.
    assert!(out.contains("is_door_open (observe)"), "{out}");
}

#[test]
fn a_contradicted_declaration_exits_with_1_and_says_both_numbers() {
    let log = temp("contradict.jsonl");
    let mut text = String::new();
    for i in 0..40 {
        let t = f64::from(i) * 10.0;
        text.push_str(&format!(
            "{{\"t\": {t}, \"event\": \"var\", \"var\": \"robot_location\", \"value\": 1}}\n"
        ));
        text.push_str(&format!(
            "{{\"t\": {t}, \"plp\": \"open_door\", \"event\": \"start\"}}\n"
        ));
        let outcome = if i % 2 == 0 {
            r#""success""#
        } else {
            r#""failure", "mode": "stuck""#
        };
        text.push_str(&format!(
            "{{\"t\": {}, \"plp\": \"open_door\", \"event\": \"end\", \"outcome\": {outcome}}}\n",
            t + 3.0
        ));
    }
    std::fs::write(&log, text).expect("written");
    let log = log.display().to_string();
    let (code, out, err) = plp(&["learn", &log, "--example", "door"]);
    assert_eq!(code, 1, "{out}\n{err}");
    assert!(
        out.contains("declares a success probability of 0.9; the log shows 0.5000"),
        "{out}"
    );
    // Success, `stuck`, and both runtimes (every run took exactly 3).
    assert!(out.contains("4 declared numbers are contradicted"), "{out}");
    // With a prior worth 1,000 runs the posterior stays near the declaration.
    let (_, out, _) = plp(&[
        "learn",
        &log,
        "--example",
        "door",
        "--prior-weight",
        "1000",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let post = v["plps"][0]["posterior"]["estimate"]
        .as_f64()
        .expect("posterior");
    assert!(post > 0.85 && post < 0.9, "{post}");
    // Split by a variable at the start.
    let (_, out, err) = plp(&["learn", &log, "--example", "door", "--by", "robot_location"]);
    assert!(out.contains("robot_location = 1"), "{out}\n{err}");
}

#[test]
fn bad_records_stop_with_their_line_or_are_skipped() {
    let log = temp("bad.jsonl");
    std::fs::write(
        &log,
        "{\"t\": 1, \"plp\": \"open_door\", \"event\": \"start\"}\n\
         {\"t\": 2, \"plp\": \"open_door\", \"event\": \"end\", \"outcome\": \"succeeded\"}\n\
         {\"t\": 3, \"plp\": \"open_door\", \"event\": \"end\", \"outcome\": \"success\"}\n\
         not json\n",
    )
    .expect("written");
    let log = log.display().to_string();
    let (code, _, err) = plp(&["learn", &log]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("PLP0903") && err.contains("line 2"), "{err}");
    let (code, out, err) = plp(&["learn", &log, "--skip-bad", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["skipped"], 2, "{out}");
    assert_eq!(v["records"], 4, "{out}");
    assert_eq!(v["plps"][0]["runs"], 1);
    assert!(err.contains("PLP0902"), "{err}");
    // A PLP the system lacks, with a suggestion.
    let unknown = temp("unknown.jsonl");
    std::fs::write(
        &unknown,
        "{\"t\": 1, \"plp\": \"open_dor\", \"event\": \"start\"}\n",
    )
    .expect("written");
    let (code, _, err) = plp(&["learn", &unknown.display().to_string(), "--example", "door"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("PLP0905") && err.contains("did you mean `open_door`?"),
        "{err}"
    );
}

#[test]
fn impossible_options_are_refused() {
    let log = simulate("options.jsonl", "5");
    for (args, needle) in [
        (vec!["--confidence", "95"], "for 95 % write 0.95"),
        (vec!["--time-scale", "0"], "--time-scale"),
        (vec!["--format", "xls"], "--format xls"),
        (vec!["--emit", "xml"], "--emit xml needs a directory"),
        (vec!["--emit", "yaml"], "unknown form"),
    ] {
        let mut all = vec!["learn", log.as_str()];
        all.extend(args);
        let (code, _, err) = plp(&all);
        assert_eq!(code, 2, "{all:?}: {err}");
        assert!(
            err.contains("PLP0907") && err.contains(needle),
            "{all:?}: {err}"
        );
    }
    let (code, _, err) = plp(&["learn", "runs.log"]);
    assert_eq!(code, 2);
    assert!(err.contains("PLP0901"), "{err}");
}

#[test]
fn learned_plps_are_emitted_as_rust_and_as_xml() {
    let log = simulate("emit.jsonl", "100");
    let (_, out, err) = plp(&["learn", &log, "--example", "door", "--emit", "rust"]);
    assert!(out.contains("Plp::achieve(\"open_door\")"), "{out}\n{err}");
    assert!(out.contains("#[plp::plp(achieve"), "{out}");
    // The door's observation writes a system variable, which the original
    // format cannot hold: nothing is written, and the error says why.
    let dir = temp("learned-door-xml");
    let (code, _, err) = plp(&[
        "learn",
        &log,
        "--example",
        "door",
        "--emit",
        "xml",
        &dir.display().to_string(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("PLP0909") && err.contains("is_door_open"),
        "{err}"
    );
    // A system in the original format is written back in it, with the learned numbers.
    let inputs = temp("seq3");
    let inputs_s = inputs.display().to_string();
    let (code, _, err) = plp(&["gen", "sequence", "3", &inputs_s]);
    assert_eq!(code, 0, "{err}");
    let original = [
        inputs.join("plps").display().to_string(),
        inputs.join("control_graph.xml").display().to_string(),
        inputs.join("configurations.xml").display().to_string(),
    ];
    let seq_log = temp("seq3.jsonl").display().to_string();
    let mut args = vec!["simulate"];
    args.extend(original.iter().map(String::as_str));
    args.extend(["--runs", "200", "--time", "20", "--log", seq_log.as_str()]);
    let (code, _, err) = plp(&args);
    assert_eq!(code, 0, "{err}");
    let out_dir = temp("learned-seq3");
    let out_s = out_dir.display().to_string();
    let mut args = vec!["learn", seq_log.as_str()];
    args.extend(original.iter().map(String::as_str));
    args.extend(["--emit", "xml", out_s.as_str()]);
    let (code, _, err) = plp(&args);
    assert!(code == 0 || code == 1, "{err}");
    let read = plp::xml::read_plp_dir(&out_dir).expect("the documents read back");
    assert_eq!(read.plps.len(), 3, "{err}");
}

#[test]
fn monitor_reports_violations_and_exits_with_1() {
    let log = temp("monitor.jsonl");
    // open_door starts before the robot is at the doorway, and runs 7 units.
    std::fs::write(
        &log,
        "{\"t\": 0, \"plp\": \"open_door\", \"event\": \"start\"}\n\
         {\"t\": 7, \"plp\": \"open_door\", \"event\": \"end\", \"outcome\": \"success\"}\n",
    )
    .expect("written");
    let log = log.display().to_string();
    let (code, out, err) = plp(&["monitor", &log, "--example", "door", "--json"]);
    assert_eq!(code, 1, "{out}\n{err}");
    let kinds: Vec<String> = out
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).expect("one object per line");
            assert_eq!(v["plp"], "open_door");
            v["kind"].as_str().expect("kind").to_string()
        })
        .collect();
    assert_eq!(kinds, ["precondition", "runtime_too_long"], "{out}");
    // A simulated log of the system itself is clean.
    let clean = simulate("clean.jsonl", "100");
    let (code, out, err) = plp(&["monitor", &clean, "--example", "door"]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(err.contains(": 0 violations"), "{err}");
    // A system is required.
    let (code, _, err) = plp(&["monitor", &clean]);
    assert_eq!(code, 2);
    assert!(err.contains("needs a system"), "{err}");
}

#[test]
fn a_system_document_is_a_system_for_learn_and_monitor() {
    let log = simulate("doc.jsonl", "50");
    let doc = temp("door.plp.json");
    plp::system_file::write(&plp::reference::door_crossing().expect("builds"), &doc)
        .expect("written");
    let doc = doc.display().to_string();
    let (code, out, err) = plp(&["learn", &log, &doc, "--json"]);
    assert!(code == 0 || code == 1, "{err}");
    assert!(out.contains("\"open_door\""), "{out}");
    let (code, _, err) = plp(&["monitor", &log, &doc]);
    assert!(code == 0 || code == 1, "{err}");
    let broken = temp("broken.plp.json");
    std::fs::write(
        &broken,
        "{\"format\": \"plp-system\", \"version\": 1, \"system\": 7}",
    )
    .expect("written");
    let (code, _, err) = plp(&["learn", &log, &broken.display().to_string()]);
    assert_eq!(code, 2);
    assert!(err.contains("PLP0420"), "{err}");
}
