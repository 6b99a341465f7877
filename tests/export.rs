//! Exported UPPAAL files: well-formed, in UPPAAL's element order, every
//! reference resolved, ids unique, channels broadcast, rates where time is
//! unbounded (all checked by reading the XML back), deterministic, and
//! snapshot-tested for the two reference systems.

use plp::Analysis;
use plp::reference::{self, benchmarks};
use plp::uppaal::{CheckOptions, WriteOptions, check_document_with};

fn export(system: &plp::model::System, queries: &[&str], options: &WriteOptions) -> String {
    let model = Analysis::new(system, queries).unwrap_or_else(|e| panic!("{e}"));
    let mut out = Vec::new();
    model
        .write_uppaal(&mut out, options)
        .unwrap_or_else(|e| panic!("{e}"));
    String::from_utf8(out).expect("UTF-8")
}

fn assert_clean(name: &str, xml: &str) {
    let found = check_document_with(xml, &CheckOptions::default());
    assert!(found.is_empty(), "{name}: {found}");
}

#[test]
fn reference_systems_export_clean_files() {
    let cases = [
        (
            "door",
            reference::door_crossing(),
            vec!["Pr[<=30](<> cross_door.done)", "E<> open_door.failed"],
        ),
        (
            "door_and_key",
            reference::door_and_key(),
            vec!["A<> robot_location == at_b_target"],
        ),
        (
            "tree(2)",
            benchmarks::tree(2),
            vec!["Pr[<=100](<> direction == 1)"],
        ),
        (
            "sequence(20)",
            benchmarks::sequence(20),
            vec!["Pr[<=60](<> node_sequential_00001.done) >= 0.9"],
        ),
    ];
    for (name, system, queries) in cases {
        let system = system.unwrap_or_else(|e| panic!("{name}: {e}"));
        for options in [WriteOptions::default(), WriteOptions::compact()] {
            let xml = export(&system, &queries, &options);
            assert_clean(name, &xml);
            assert_eq!(xml.matches("<query>").count(), queries.len(), "{name}");
        }
    }
}

#[test]
fn export_is_deterministic() {
    let system = reference::door_and_key().expect("builds");
    let a = export(&system, &[], &WriteOptions::default());
    let b = export(&system, &[], &WriteOptions::default());
    assert_eq!(a, b);
}

#[test]
fn hypothesis_thresholds_are_decimal_and_bounds_in_ticks() {
    // door_and_key runs at 100 ticks per time unit.
    let system = reference::door_and_key().expect("builds");
    let xml = export(
        &system,
        &["Pr[<=50](<> node_sequential_move_to_target.done) >= 1"],
        &WriteOptions::compact(),
    );
    assert!(
        xml.contains(
            "<formula>Pr[&lt;=5000](&lt;&gt; node_sequential_move_to_target.done) &gt;= 1.0</formula>"
        ),
        "{xml}"
    );
}

#[test]
fn door_snapshot() {
    let system = reference::door_crossing().expect("builds");
    insta::assert_snapshot!(export(
        &system,
        &["Pr[<=30](<> cross_door.done)"],
        &WriteOptions::default()
    ));
}

#[test]
fn door_and_key_snapshot() {
    let system = reference::door_and_key().expect("builds");
    insta::assert_snapshot!(export(
        &system,
        &["A<> robot_location == at_b_target"],
        &WriteOptions::default()
    ));
}
