//! Global declarations are claimed in batches, checked and entered in
//! parallel where that pays: the network and its names do not depend on the
//! thread count, and names that collide get the suffixes of claiming one by
//! one, in model order.

#![allow(clippy::unwrap_used)]

use plp_core::prelude::*;
use plp_core::reference::benchmarks;

mod common;

/// Large enough for every batch (PLP names, graph nodes, flags, `go`
/// channels) to be entered at once.
#[test]
fn large_benchmarks_do_not_depend_on_the_thread_count() {
    for system in [
        benchmarks::tree(7).unwrap(),
        benchmarks::sequence(1500).unwrap(),
    ] {
        let t = common::same_every_way(&system);
        let net = &t.network;
        for p in &system.plps {
            // No collisions: every PLP keeps its names.
            assert!(net.automaton_id(&p.name).is_some(), "{}", p.name);
            assert!(net.var(&format!("{}_status", p.name)).is_some());
            assert!(net.clock(&format!("{}_t", p.name)).is_some());
            assert!(net.channel(&format!("start_{}", p.name)).is_some());
            assert!(net.channel(&format!("done_{}", p.name)).is_some());
        }
    }
}

/// 600 PLPs `p00000` … and a chain of 600 launchers `n00000` …, with model
/// names that collide with the names translation makes.
fn colliding() -> SystemBuilder {
    let plps = (0..600).map(|i| {
        Plp::achieve(format!("p{i:05}"))
            .goal("moved = true")
            .runtime(Distribution::uniform(1.0, 2.0))
    });
    let mut graph = ControlGraph::builder("g");
    for i in 0..600 {
        // The first node is named like a PLP: its automaton is `g_p00001`.
        let node = |i: usize| {
            if i == 0 {
                "p00001".to_string()
            } else {
                format!("n{i:05}")
            }
        };
        let next = node(i + 1);
        graph = graph.launcher(node(i), move |l| {
            let l = l.run(format!("p{i:05}"));
            if i + 1 < 600 { l.then(next) } else { l }
        });
    }
    System::builder("colliding")
        .bool_var("moved", false)
        // Taken before the PLPs claim theirs.
        .bool_var("p00003_status", false)
        .bool_var("start_p00005", false)
        .bool_var("p00007_t", false)
        .bool_var("p00010", false)
        // Taken before the graph claims its flags and channels.
        .bool_var("n00002_to_n00003", false)
        .bool_var("go_n00004", false)
        // A location name: avoided on the second attempt.
        .bool_var("main", false)
        .plps(plps)
        .graph(graph.root("p00001"))
}

#[test]
fn colliding_names_get_the_suffixes_of_claiming_in_order() {
    let system = colliding().build().unwrap();
    let t = common::same_every_way(&system);
    let net = &t.network;
    let var_of = |name: &str| {
        net.var(name)
            .and_then(|v| net.var_decl(v))
            .map(|d| d.origin.to_string())
    };
    assert_eq!(
        var_of("p00003_status").as_deref(),
        Some("variable `p00003_status`")
    );
    assert_eq!(
        var_of("p00003_status_1").as_deref(),
        Some("running flag of plp `p00003`")
    );
    assert!(net.channel("start_p00005_1").is_some());
    assert!(net.clock("p00007_t_1").is_some());
    assert!(net.automaton_id("p00010_1").is_some());
    assert!(net.automaton_id("g_p00001").is_some());
    assert!(net.var("n00002_to_n00003_1").is_some());
    assert!(net.channel("go_n00004_1").is_some());
    assert!(net.var("main_1").is_some() && net.var("main").is_none());
    // Everything else keeps its name.
    assert!(net.var("p00004_status").is_some());
    assert!(net.automaton_id("n00002").is_some());
    assert!(net.var("n00001_to_n00002").is_some());
    assert!(net.channel("go_n00002").is_some());
    assert!(!net.validate().has_errors());
}
