//! The reference systems translate into valid networks of the expected size,
//! the large benchmarks translate in linear time, and translation is
//! deterministic.

#![allow(clippy::unwrap_used)]

use std::time::Instant;

use plp_core::reference::{self, benchmarks};
use plp_core::translate::translate;

mod common;

fn json(t: &plp_core::translate::Translation) -> String {
    serde_json::to_string(&t.network).expect("serialise")
}

#[test]
fn reference_systems_validate() {
    for (name, system, automata) in [
        ("door_crossing", reference::door_crossing().unwrap(), None),
        ("door_and_key", reference::door_and_key().unwrap(), None),
        ("tree(1)", benchmarks::tree(1).unwrap(), Some(11 * 2 - 1)),
        ("tree(3)", benchmarks::tree(3).unwrap(), Some(11 * 8 - 1)),
        ("sequence(1)", benchmarks::sequence(1).unwrap(), Some(2)),
        ("sequence(25)", benchmarks::sequence(25).unwrap(), Some(26)),
    ] {
        let t = translate(&system).unwrap_or_else(|e| panic!("{name}: {e}"));
        let problems = t.network.validate();
        assert!(!problems.has_errors(), "{name}: {problems}");
        if let Some(n) = automata {
            assert_eq!(t.network.automata().len(), n, "{name}");
        }
    }
}

#[test]
fn translation_is_deterministic() {
    use plp_core::prelude::*;
    // Names that collide with locations take the renaming path.
    let renamed = System::builder("s")
        .bool_var("main", false)
        .bool_var("done", false)
        .plp(
            Plp::achieve("p")
                .precondition("main")
                .success_termination("done")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(ControlGraph::builder("g").launcher("p", |l| l.run("p")))
        .build()
        .unwrap();
    for system in [
        renamed,
        reference::door_crossing().unwrap(),
        reference::door_and_key().unwrap(),
        benchmarks::tree(2).unwrap(),
    ] {
        let a = translate(&system).unwrap();
        let b = translate(&system).unwrap();
        common::assert_same_network(&a, &b);
    }
}

#[test]
fn large_benchmarks_translate() {
    let system = benchmarks::tree(13).unwrap();
    let start = Instant::now();
    let t = translate(&system).unwrap();
    println!(
        "tree(13): {} automata in {:?}",
        t.network.automata().len(),
        start.elapsed()
    );
    assert_eq!(t.network.automata().len(), 11 * (1 << 13) - 1);

    let system = benchmarks::sequence(90_000).unwrap();
    let start = Instant::now();
    let t = translate(&system).unwrap();
    println!(
        "sequence(90000): {} automata in {:?}",
        t.network.automata().len(),
        start.elapsed()
    );
    assert_eq!(t.network.automata().len(), 90_001);
}

/// PLP automata are built in parallel; those that declare a sample variable
/// of their own are built again in order. The variables must come out in PLP
/// order, each automaton drawing into its own, and errors in PLP order too.
#[test]
fn sample_variables_keep_plp_order_when_built_in_parallel() {
    use plp_core::ir::{Expr, LValue, Update, VarOrigin};
    use plp_core::prelude::*;
    let mut b = System::builder("s");
    let mut names = Vec::new();
    for i in 0..40 {
        let name = format!("p{i:02}");
        let runtime = match i % 3 {
            0 => Distribution::normal(5.0, 1.0),
            1 => Distribution::uniform(1.0, 2.0),
            _ => Distribution::gamma(2.0, 1.5),
        };
        b = b.plp(Plp::achieve(name.as_str()).runtime(runtime));
        names.push(name);
    }
    let system = b
        .graph(ControlGraph::builder("g").launcher("all", |mut l| {
            for n in &names {
                l = l.run(n.as_str());
            }
            l
        }))
        .build()
        .unwrap();
    let t = translate(&system).unwrap();
    let net = &t.network;
    let sampled: Vec<&str> = net
        .vars()
        .iter()
        .filter_map(|v| match &v.origin {
            VarOrigin::Runtime { plp } => Some(plp.as_str()),
            _ => None,
        })
        .collect();
    let expected: Vec<&str> = names
        .iter()
        .enumerate()
        .filter(|(i, _)| i % 3 != 1)
        .map(|(_, n)| n.as_str())
        .collect();
    assert_eq!(sampled, expected);
    for n in &expected {
        let own = net.var(&format!("{n}_d")).unwrap();
        let a = &net.automata()[net.automata().iter().position(|a| a.name() == *n).unwrap()];
        let mut reads = Vec::new();
        let mut note = |e: &Expr| {
            e.any_node(&mut |x| {
                if let Expr::Var(v) = x {
                    reads.push(*v);
                }
                false
            });
        };
        for e in a.edges() {
            if let Some(g) = &e.guard {
                note(g);
            }
            for u in &e.updates {
                if let Update::Assign { target, value } = u {
                    note(value);
                    if let LValue::Var(v) = target {
                        note(&Expr::var(*v));
                    }
                }
            }
        }
        assert!(reads.contains(&own), "{n} does not use {n}_d");
        for v in &reads {
            let name = net.vars()[v.index()].name();
            assert!(
                !name.ends_with("_d") || name == format!("{n}_d"),
                "{n} uses {name}"
            );
        }
    }
    assert_eq!(json(&t), json(&translate(&system).unwrap()));
}

/// Automata are built in parallel: one thread and several give the same
/// network, byte for byte.
#[test]
fn translation_does_not_depend_on_the_thread_count() {
    for system in [
        reference::door_crossing().unwrap(),
        reference::door_and_key().unwrap(),
        benchmarks::tree(4).unwrap(),
        benchmarks::sequence(200).unwrap(),
    ] {
        common::same_every_way(&system);
    }
}

#[test]
fn a_model_name_equal_to_a_location_of_a_large_launcher_is_renamed() {
    use plp_core::model::{Value, VarType, Variable};
    // The launcher of a 5,000-PLP sequence has 10,000 locations; those of
    // a large automaton are checked for clashes in parallel parts.
    let mut system = benchmarks::sequence(5000).unwrap();
    system.variables.push(Variable {
        name: "ran_4500".into(),
        ty: VarType::Bool,
        initial: Value::Bool(false),
        doc: String::new(),
    });
    // Freeing the PLPs early keeps them for the second attempt.
    let t = common::same_every_way(&system);
    let net = &t.network;
    assert!(net.var("ran_4500").is_none(), "the clash was not found");
    assert!(net.var("ran_4500_1").is_some());
    let launcher = net
        .automata()
        .iter()
        .find(|a| a.locations().len() > 4096)
        .expect("a large launcher");
    assert!(launcher.location_by_name("ran_4500").is_some());
    assert!(!net.validate().has_errors());
}
