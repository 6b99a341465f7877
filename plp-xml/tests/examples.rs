//! Every example of the original tool loads.

use std::path::{Path, PathBuf};

use plp_core::model::{NodeKind, PlpKind};

fn examples() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/reference/plps_verification/Examples");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "skipped: the original tool's examples are not at {}",
            dir.display()
        );
        None
    }
}

fn load(example: &str, graph: &str, config: &str) -> Option<plp_xml::Project> {
    let base = examples()?.join(example);
    match plp_xml::load_project(base.join("plps"), base.join(graph), base.join(config)) {
        Ok(p) => Some(p),
        Err(e) => panic!("{example}/{graph} does not load:\n{e}"),
    }
}

#[test]
fn example_02_door_and_key() {
    let Some(p) = load("example_02", "control_graph.xml", "configurations.xml") else {
        return;
    };
    for w in &p.warnings {
        eprintln!("{w}");
    }
    let s = &p.system;
    let mut names: Vec<&str> = s.plps.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "achieve_door_open",
            "achieve_door_unlock",
            "achieve_key_take",
            "achieve_move_to",
            "maintain_key_hold",
            "observe_is_door_locked",
            "observe_is_door_open"
        ]
    );
    names.sort_unstable();
    let g = &s.graphs[0];
    assert_eq!(g.root, "node_sequential_start");
    let nodes: Vec<&str> = g.nodes.iter().map(|n| n.name.as_str()).collect();
    assert_eq!(
        nodes,
        [
            "node_sequential_start",
            "node_concurrent_hold_and_move",
            "node_sequential_key_holding",
            "node_sequential_move_to_door",
            "node_condition_decide_after_is_open",
            "node_sequential_is_door_locked",
            "node_condition_decide_after_is_locked",
            "node_sequential_door_unlock",
            "node_sequential_door_open",
            "node_sequential_move_to_target"
        ]
    );
    assert_eq!(p.settings.observe_samples, 10);
    let NodeKind::Launcher { runs, next } = &g.nodes[0].kind else {
        panic!("launcher")
    };
    assert_eq!(next.as_deref(), Some("node_concurrent_hold_and_move"));
    assert_eq!(
        runs[0].updates[0].to_string(),
        "_achieve_move_to_destination = at_a_key"
    );
    assert_eq!(
        s.plp("maintain_key_hold").map(|p| p.kind()),
        Some(PlpKind::Maintain)
    );
    for v in &s.variables {
        eprintln!("{}: {} = {}", v.name, v.ty, v.initial);
    }
}

#[test]
fn example_00_all_kinds() {
    let Some(p) = load("example_00", "control_graph.xml", "configurations.xml") else {
        return;
    };
    for w in &p.warnings {
        eprintln!("{w}");
    }
    assert_eq!(p.system.plps.len(), 5);
}

#[test]
fn example_loops_all_graphs() {
    for kind in ["concurrent", "condition", "probability", "sequential"] {
        let graph = format!("{kind}_control_graph.xml");
        let config = format!("{kind}_configurations.xml");
        let Some(p) = load("example_loops", &graph, &config) else {
            return;
        };
        assert_eq!(p.system.plps.len(), 7);
    }
}

#[test]
fn example_comprehensive_test() {
    let Some(p) = load(
        "example_comprehensive_test",
        "control_graph.xml",
        "configurations.xml",
    ) else {
        return;
    };
    assert_eq!(p.system.plps.len(), 8);
    assert_eq!(p.settings.precision_multiplier, 10);
}

fn load_err(example: &str, graph: &str, config: &str) -> Option<plp_core::Diagnostics> {
    let base = examples()?.join(example);
    match plp_xml::load_project(base.join("plps"), base.join(graph), base.join(config)) {
        Ok(_) => panic!("{example}/{graph} should not load"),
        Err(e) => Some(e),
    }
}

/// The generator templates (`node_probability_`, `maintain_`) name PLPs that
/// the generator fills in; as they stand they are rejected with located errors.
#[test]
fn comprehensive_templates_are_rejected_with_locations() {
    let Some(e) = load_err(
        "example_comprehensive_test",
        "control_graph_basic.xml",
        "configurations.xml",
    ) else {
        return;
    };
    let d = e
        .iter()
        .find(|d| d.code == plp_core::Code::UnknownPlp)
        .expect("unknown PLP");
    assert!(d.message.contains("`maintain_`"), "{d}");
    assert_eq!(d.source.as_ref().map(|s| s.line), Some(12));
}

/// `control_graph_test_2_maintains.xml` uses stale names (`_…_param_path_free`),
/// which the original rejected too; we point at them with a suggestion.
#[test]
fn stale_parameter_names_get_a_suggestion() {
    let Some(e) = load_err(
        "example_00",
        "control_graph_test_2_maintains.xml",
        "configurations.xml",
    ) else {
        return;
    };
    let d = e
        .errors()
        .find(|d| {
            d.message
                .contains("_maintain_direction_on_map_param_path_free")
        })
        .expect("unknown name");
    assert_eq!(d.code, plp_core::Code::UnknownName);
    assert_eq!(d.source.as_ref().map(|s| s.line), Some(19));
    assert!(
        d.help
            .as_deref()
            .unwrap_or("")
            .contains("did you mean `_maintain_direction_on_map"),
        "{d}"
    );
}

#[test]
fn example_scalability_test() {
    let Some(p) = load(
        "example_scalability_test",
        "control_graph.xml",
        "configurations.xml",
    ) else {
        return;
    };
    assert_eq!(p.system.plps.len(), 1);
    assert_eq!(p.settings.precision_multiplier, 1000);
}
