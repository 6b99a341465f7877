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
