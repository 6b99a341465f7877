//! Snapshot tests of the full XML of small hand-built networks; the checker
//! runs on every output.

mod common;

use plp_core::ir::Network;
use plp_uppaal::{QueryText, WriteOptions, check_document, write_network};

fn write(net: &Network, queries: &[QueryText], options: &WriteOptions) -> String {
    let v = net.validate();
    assert!(!v.has_errors(), "{v}");
    let mut out = Vec::new();
    write_network(net, queries, options, &mut out).expect("writes");
    let xml = String::from_utf8(out).expect("utf-8");
    let d = check_document(&xml);
    assert!(d.is_empty(), "{d}\n{xml}");
    xml
}

fn queries() -> Vec<QueryText> {
    vec![
        QueryText::new("Pr[<=100](<> open_door.main && count > 0)").with_comment("reach main"),
        QueryText::new("E<> door_script.finished"),
        QueryText::new("Pr[<=100](<> door_script.finished) >= 0.5")
            .with_comment("a hypothesis & a < b"),
    ]
}

#[test]
fn small_network_default() {
    let xml = write(
        &common::small_network(),
        &queries(),
        &WriteOptions::default(),
    );
    insta::assert_snapshot!(xml);
}

#[test]
fn small_network_compact() {
    let xml = write(
        &common::small_network(),
        &queries(),
        &WriteOptions::compact(),
    );
    insta::assert_snapshot!(xml);
}

#[test]
fn shared_templates_default() {
    let q = [QueryText::new("Pr[<=100](<> controller.finished)")];
    let xml = write(&common::shared_network(3), &q, &WriteOptions::default());
    insta::assert_snapshot!(xml);
}

#[test]
fn shared_templates_off() {
    let q = [QueryText::new("Pr[<=100](<> controller.finished)")];
    let opts = WriteOptions {
        share_templates: false,
        layout: false,
        ..WriteOptions::default()
    };
    let xml = write(&common::shared_network(2), &q, &opts);
    assert!(!xml.contains("<parameter>"));
    assert_eq!(xml.matches("<template>").count(), 3);
    assert!(xml.contains("system P_move_forward_00001, P_move_forward_00002, controller;"));
}
