//! The reference systems build, have the structure their sources say, and
//! survive a JSON round trip.

use std::time::Instant;

use plp_core::prelude::*;
use plp_core::reference::{self, benchmarks};

fn built(r: Result<System, Diagnostics>) -> System {
    match r {
        Ok(s) => s,
        Err(e) => panic!("reference system does not build:\n{e}"),
    }
}

fn names<'a>(items: impl IntoIterator<Item = &'a String>) -> Vec<&'a str> {
    items.into_iter().map(String::as_str).collect()
}

#[test]
fn door_crossing_is_fig_4() {
    let s = built(reference::door_crossing());
    assert_eq!(
        names(s.plps.iter().map(|p| &p.name)),
        ["move_to", "is_door_open", "open_door"]
    );
    let g = s.graph("cross_door").expect("graph cross_door");
    assert_eq!(g.root, "go_to_door");
    assert_eq!(
        names(g.nodes.iter().map(|n| &n.name)),
        ["go_to_door", "decide", "open", "go_through"]
    );
    assert!(g.nodes.iter().all(|n| n.join == Join::Any));
    let NodeKind::Launcher { runs, next } = &g.nodes[0].kind else {
        panic!("N1 is a launcher")
    };
    assert_eq!(next.as_deref(), Some("decide"));
    assert_eq!(runs[0].plp, "move_to");
    assert_eq!(runs[0].bindings[0].value, Expr::var("doorway"));
    assert_eq!(runs[1].plp, "is_door_open");
    assert_eq!(g.nodes[1].successors(), vec!["go_through", "open"]);
    assert_eq!(g.nodes[2].successors(), vec!["go_through"]);
    let NodeKind::Launcher { runs, next } = &g.nodes[3].kind else {
        panic!("N4 is a launcher")
    };
    assert_eq!(next, &None);
    let dests: Vec<String> = runs
        .iter()
        .map(|r| r.bindings[0].value.to_string())
        .collect();
    assert_eq!(dests, ["through_doorway", "target"]);
    assert!((reference::door_crossing_reach_probability() - 0.7486427025).abs() < 1e-12);
}

#[test]
fn door_and_key_is_example_02() {
    let s = built(reference::door_and_key());
    assert_eq!(
        names(s.plps.iter().map(|p| &p.name)),
        [
            "achieve_door_open",
            "achieve_door_unlock",
            "achieve_key_take",
            "achieve_move_to",
            "maintain_key_hold",
            "observe_is_door_locked",
            "observe_is_door_open",
        ]
    );
    assert_eq!(s.graphs.len(), 1);
    let g = &s.graphs[0];
    assert_eq!(g.root, "node_sequential_start");
    assert_eq!(
        names(g.nodes.iter().map(|n| &n.name)),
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
            "node_sequential_move_to_target",
        ]
    );
    assert!(
        g.nodes
            .iter()
            .all(|n| n.join == Join::Any && n.wait.is_none())
    );

    // Runtimes, all uniform.
    let uniform = |lo: &str, hi: &str| {
        Given::Always(Distribution::Uniform {
            lo: lo.parse().expect("lo"),
            hi: hi.parse().expect("hi"),
        })
    };
    let runtime = |p: &Plp| match &p.body {
        PlpBody::Achieve(a) => a.runtime_success.clone(),
        PlpBody::Maintain(m) => m.runtime_success.clone(),
        PlpBody::Observe(o) => o.runtime_success.clone(),
        PlpBody::Detect(_) => panic!("no detect in example_02"),
    };
    let expected = [
        ("achieve_door_open", uniform("1", "2")),
        ("achieve_door_unlock", uniform("1", "2")),
        ("achieve_key_take", uniform("1", "2")),
        ("achieve_move_to", uniform("4", "6")),
        ("maintain_key_hold", uniform("25.01", "25.01")),
        ("observe_is_door_locked", uniform("3", "7")),
        ("observe_is_door_open", uniform("3", "10")),
    ];
    for (name, r) in expected {
        assert_eq!(runtime(s.plp(name).expect(name)), r, "{name}");
    }

    // achieve_move_to: input destination, three conditional successes of 1.
    let mv = s.plp("achieve_move_to").expect("move_to");
    assert_eq!(mv.parameters[0].name, "destination");
    assert_eq!(mv.parameters[0].kind, ParameterKind::Input);
    let PlpBody::Achieve(a) = &mv.body else {
        panic!("achieve")
    };
    let Given::Cases(cases) = &a.success else {
        panic!("conditional success")
    };
    assert_eq!(cases.len(), 3);
    assert!(cases.iter().all(|c| c.then == Decimal::ONE));
    assert!(a.failure_modes.is_empty());

    // achieve_door_unlock: concurrency condition and parallel module.
    let unlock = s.plp("achieve_door_unlock").expect("unlock");
    assert_eq!(
        unlock.concurrency_conditions,
        vec![Expr::var("holding_key")]
    );
    assert_eq!(
        unlock.concurrent_modules,
        vec![ConcurrentModule::Parallel("maintain_key_hold".into())]
    );

    // maintain_key_hold: terminations.
    let PlpBody::Maintain(m) = &s.plp("maintain_key_hold").expect("hold").body else {
        panic!("maintain")
    };
    assert_eq!(m.initially, Initially::True);
    assert_eq!(
        m.success_termination,
        vec![Termination::When(Expr::var("key_can_drop"))]
    );
    assert_eq!(
        m.failure_termination,
        vec![Termination::When(Expr::var("key_dropped"))]
    );

    // Observations go to the mangled globals of the original tool.
    let PlpBody::Observe(o) = &s.plp("observe_is_door_open").expect("open").body else {
        panic!("observe")
    };
    assert_eq!(o.output, "_observe_is_door_open_door_is_open");
    assert!(
        s.variable("_observe_is_door_locked_door_is_locked")
            .is_some()
    );

    // Configuration.
    assert_eq!(
        s.variable("robot_location").map(|v| v.initial),
        Some(Value::from(1))
    );
    assert_eq!(
        s.variable("key_location").map(|v| v.initial),
        Some(Value::from(2))
    );
    assert_eq!(s.constants.len(), 6);

    // Bindings of the move_to invocations, in graph order.
    let dests: Vec<String> = g
        .nodes
        .iter()
        .filter_map(|n| match &n.kind {
            NodeKind::Launcher { runs, .. } => Some(runs),
            _ => None,
        })
        .flatten()
        .filter(|r| r.plp == "achieve_move_to")
        .map(|r| r.bindings[0].value.to_string())
        .collect();
    assert_eq!(
        dests,
        ["at_a_key", "at_a_doorway", "at_b_doorway", "at_b_target"]
    );
}

#[test]
fn tree_counts_for_heights_0_to_6() {
    for h in 0..=6u32 {
        let s = built(benchmarks::tree(h));
        let nodes = s.graphs[0].nodes.len() as u64;
        assert_eq!(s.plps.len() as u64, 4 << h, "plps, h = {h}");
        assert_eq!(nodes, (7 << h) - 1, "nodes, h = {h}");
        assert_eq!(
            s.plps.len() as u64 + nodes,
            benchmarks::tree_automata_count(h)
        );
        assert_eq!(benchmarks::tree_plp_count(h), 4 << h);
        assert_eq!(benchmarks::tree_node_count(h), (7 << h) - 1);
        // Per leaf 3 maintain variables and 1 observation, plus 2 shared.
        assert_eq!(s.variables.len() as u64, (4 << h) + 2);
    }
    assert_eq!(benchmarks::tree_automata_count(6), 703);
}

#[test]
fn tree_of_height_1_matches_the_original_files() {
    let s = built(benchmarks::tree(1));
    let g = &s.graphs[0];
    assert_eq!(g.root, "node_probability_00000000");
    let node_names = names(g.nodes.iter().map(|n| &n.name));
    assert_eq!(
        node_names,
        [
            "node_probability_00000000",
            "node_concurrent_00000001",
            "node_sequential_maintain_00000003",
            "node_sequential_observe_00000005",
            "node_condition_00000007",
            "node_sequential_achieve_true_00000008",
            "node_sequential_achieve_false_00000009",
            "node_concurrent_00000002",
            "node_sequential_maintain_00000012",
            "node_sequential_observe_00000014",
            "node_condition_00000016",
            "node_sequential_achieve_true_00000017",
            "node_sequential_achieve_false_00000018",
        ]
    );
    let plp_names = names(s.plps.iter().map(|p| &p.name));
    assert_eq!(
        plp_names,
        [
            "maintain_00000004",
            "observe_00000006",
            "achieve_true_00000010",
            "achieve_false_00000011",
            "maintain_00000013",
            "observe_00000015",
            "achieve_true_00000019",
            "achieve_false_00000020",
        ]
    );
    let NodeKind::Probabilistic { branches } = &g.nodes[0].kind else {
        panic!("root is probabilistic")
    };
    assert!(branches.iter().all(|b| b.probability.to_string() == "0.5"));
    let NodeKind::Conditional { branches } = &g.nodes[4].kind else {
        panic!("condition node")
    };
    assert_eq!(branches[0].condition, Expr::var("observe_goal_00000006"));
    assert_eq!(
        branches[1].condition,
        Expr::var("observe_goal_00000006").not()
    );
    assert!(
        g.nodes
            .iter()
            .all(|n| n.join == Join::Any && n.wait.is_none())
    );

    let PlpBody::Achieve(t) = &s.plp("achieve_true_00000010").expect("true").body else {
        panic!("achieve")
    };
    assert_eq!(t.goal, vec![Assignment::new("direction", 0)]);
    assert_eq!(
        t.success.fixed().map(ToString::to_string),
        Some("0.9".into())
    );
    assert_eq!(t.failure_modes[0].name, "collision");
    assert_eq!(
        t.failure_modes[0]
            .probability
            .fixed()
            .map(ToString::to_string),
        Some("0.1".into())
    );
    let f = s.plp("achieve_false_00000011").expect("false");
    assert_eq!(
        f.concurrent_modules,
        vec![ConcurrentModule::Parallel("maintain_00000004".into())]
    );
    let PlpBody::Achieve(f) = &f.body else {
        panic!("achieve")
    };
    assert_eq!(f.goal, vec![Assignment::new("direction", 1)]);
    assert_eq!(
        f.success.fixed().map(ToString::to_string),
        Some("0.999".into())
    );
    assert_eq!(
        f.failure_modes[0]
            .probability
            .fixed()
            .map(ToString::to_string),
        Some("0.001".into())
    );
    let PlpBody::Maintain(m) = &s.plp("maintain_00000013").expect("maintain").body else {
        panic!("maintain")
    };
    assert_eq!(m.maintained, Expr::var("maintaining_00000013"));
    assert_eq!(
        m.runtime_success,
        Given::Always(Distribution::Uniform {
            lo: "4.2".parse().expect("4.2"),
            hi: "5".parse().expect("5")
        })
    );
    let PlpBody::Observe(o) = &s.plp("observe_00000015").expect("observe").body else {
        panic!("observe")
    };
    assert_eq!(o.output, "observe_goal_00000015");
    assert_eq!(o.ground_truth, None);
    assert_eq!(
        benchmarks::tree_last_achieve_false(1),
        "achieve_false_00000020"
    );
    assert_eq!(benchmarks::tree_direction_one_probability(1), 0.4995);
}

#[test]
fn tree_of_height_2_numbers_like_create_tree_py() {
    let s = built(benchmarks::tree(2));
    let g = &s.graphs[0];
    let NodeKind::Probabilistic { branches } = &g.nodes[0].kind else {
        panic!("root")
    };
    let t: Vec<&str> = branches
        .iter()
        .filter_map(|b| b.target.as_deref())
        .collect();
    assert_eq!(
        t,
        ["node_probability_00000001", "node_probability_00000002"]
    );
    assert_eq!(
        g.nodes[1].successors(),
        vec!["node_concurrent_00000003", "node_concurrent_00000004"]
    );
    assert_eq!(
        g.nodes[2].successors(),
        vec!["node_concurrent_00000005", "node_concurrent_00000006"]
    );
    assert_eq!(g.nodes[3].name, "node_concurrent_00000003");
    assert_eq!(g.nodes[4].name, "node_sequential_maintain_00000007");
    assert_eq!(s.plps[0].name, "maintain_00000008");
    assert_eq!(benchmarks::tree_last_achieve_false(2), s.plps[15].name);
}

#[test]
fn sequence_of_10() {
    let s = built(benchmarks::sequence(10));
    assert_eq!(s.plps.len(), 10);
    assert_eq!(s.plps[0].name, "move_forward_00001");
    assert_eq!(s.plps[9].name, "move_forward_00010");
    assert_eq!(
        names(s.variables.iter().map(|v| &v.name)),
        ["moved", "collision_alert"]
    );
    assert_eq!(s.graphs.len(), 1);
    let g = &s.graphs[0];
    assert_eq!(g.root, "node_sequential_00001");
    assert_eq!(g.nodes.len(), 1);
    let NodeKind::Launcher { runs, next } = &g.nodes[0].kind else {
        panic!("launcher")
    };
    assert_eq!(next, &None);
    let run_names: Vec<&str> = runs.iter().map(|r| r.plp.as_str()).collect();
    let plp_names = names(s.plps.iter().map(|p| &p.name));
    assert_eq!(run_names, plp_names);
    assert!(
        runs.iter()
            .all(|r| r.wait.is_none() && r.bindings.is_empty())
    );
    for p in &s.plps {
        let PlpBody::Achieve(a) = &p.body else {
            panic!("achieve")
        };
        assert_eq!(a.goal, vec![Assignment::new("moved", true)]);
        assert_eq!(
            a.success.fixed().map(ToString::to_string),
            Some("0.999".into())
        );
        assert_eq!(a.failure_modes.len(), 1);
        assert_eq!(a.failure_modes[0].name, "collision");
        assert_eq!(
            a.runtime_success,
            Given::Always(Distribution::uniform(1.0, 2.0))
        );
        assert_eq!(
            a.runtime_failure,
            Some(Given::Always(Distribution::uniform(0.0, 1.0)))
        );
    }
    assert!((benchmarks::sequence_reach_probability(10) - 0.990_044_880_209_748).abs() < 1e-12);
    assert!(benchmarks::sequence(0).is_err());
}

#[test]
fn big_benchmarks_build_quickly() {
    let t = Instant::now();
    let tree = built(benchmarks::tree(13));
    let tree_time = t.elapsed();
    assert_eq!(
        tree.plps.len() as u64 + tree.graphs[0].nodes.len() as u64,
        90_111
    );
    let t = Instant::now();
    let seq = built(benchmarks::sequence(90_000));
    let seq_time = t.elapsed();
    assert_eq!(seq.plps.len(), 90_000);
    assert_eq!(seq.plps[89_999].name, "move_forward_90000");
    // No timing assert (DESIGN §8); the numbers are for whoever reads the log.
    eprintln!("tree(13): {tree_time:?}, sequence(90000): {seq_time:?}");
}

#[test]
fn sizes_out_of_range_are_errors_not_panics() {
    let too_large =
        |r: Result<System, Diagnostics>| matches!(r, Err(e) if e.contains(Code::TooLarge));
    assert!(too_large(benchmarks::tree(benchmarks::MAX_TREE_HEIGHT + 1)));
    assert!(too_large(benchmarks::tree(u32::MAX)));
    assert!(too_large(benchmarks::sequence(u32::MAX)));
    assert_eq!(benchmarks::tree_plp_count(u32::MAX), u64::MAX);
    assert_eq!(benchmarks::tree_last_leaf_success_probability(0), 0.4995);
}

#[test]
fn every_reference_system_round_trips_through_json() {
    let systems = [
        built(reference::door_crossing()),
        built(reference::door_and_key()),
        built(benchmarks::tree(0)),
        built(benchmarks::tree(3)),
        built(benchmarks::sequence(25)),
    ];
    for s in systems {
        let json = serde_json::to_string(&s).expect("serialise");
        let back: System = serde_json::from_str(&json).expect("deserialise");
        assert_eq!(back, s, "{}", s.name);
    }
}
