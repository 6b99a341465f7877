//! The reference systems translate into well-formed networks of the expected size.

use plp_core::reference::{self, benchmarks};
use plp_core::translate::translate;

#[test]
fn reference_systems_translate() {
    for (name, system) in [
        ("door_crossing", reference::door_crossing()),
        ("door_and_key", reference::door_and_key()),
        ("tree(2)", benchmarks::tree(2)),
        ("sequence(10)", benchmarks::sequence(10)),
    ] {
        let system = system.unwrap_or_else(|e| panic!("{name}: {e}"));
        let t = translate(&system).unwrap_or_else(|e| panic!("{name}: {e}"));
        let problems = t.network.validate();
        assert!(!problems.has_errors(), "{name}: {problems}");
        assert_eq!(
            t.network.automata().len(),
            system.plps.len() + system.graphs.iter().map(|g| g.nodes.len()).sum::<usize>(),
            "{name}"
        );
    }
}

#[test]
fn progress_measures_are_reported_as_not_translated() {
    use plp_core::prelude::*;
    let system = System::builder("walk")
        .bool_var("moved", false)
        .plp(
            Plp::achieve("walk")
                .progress_measure("moved", 0.5)
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(ControlGraph::builder("g").launcher("n", |l| l.run("walk")))
        .build()
        .expect("builds");
    let t = translate(&system).expect("translates");
    assert_eq!(t.warnings.len(), 1);
    let w = t.warnings.iter().next().expect("one warning");
    assert_eq!(w.code, plp_core::Code::NotTranslated);
    assert_eq!(w.path.to_string(), "plp `walk` › progress_measures");
}
