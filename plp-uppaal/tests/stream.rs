//! Big networks: streaming to a sink, determinism, sharing, and file sizes.

mod common;

use std::io::{self, Write};

use plp_uppaal::{QueryText, WriteError, WriteOptions, check_document, write_file, write_network};

/// Counts bytes without keeping them.
#[derive(Default)]
struct Counter(u64);

impl Write for Counter {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.0 += buf.len() as u64;
        Ok(buf.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

fn size(net: &plp_core::ir::Network, options: &WriteOptions) -> u64 {
    let mut c = Counter::default();
    write_network(net, &[], options, &mut c).expect("writes");
    c.0
}

/// 90,000 small automata streamed to `io::sink()` (peak memory: see the
/// `measure` example, run under `/usr/bin/time -v`).
#[test]
fn ninety_thousand_automata_to_sink() {
    let net = common::big_network(90_000, 1);
    write_network(&net, &[], &WriteOptions::default(), io::sink()).expect("writes");
    let unshared = WriteOptions {
        share_templates: false,
        ..WriteOptions::compact()
    };
    write_network(&net, &[], &unshared, io::sink()).expect("writes");
}

#[test]
fn same_network_same_bytes() {
    let q = [QueryText::new("Pr[<=10](<> P_move_forward_00001.main)")];
    for opts in [
        WriteOptions::default(),
        WriteOptions::compact(),
        WriteOptions {
            share_templates: false,
            ..WriteOptions::default()
        },
    ] {
        let write = |net: &plp_core::ir::Network| {
            let mut v = Vec::new();
            write_network(net, &q, &opts, &mut v).expect("writes");
            v
        };
        let a = write(&common::big_network(300, 3));
        let b = write(&common::big_network(300, 3));
        assert_eq!(a, b, "{opts:?}");
        // a network rebuilt from its serialised form writes the same bytes too
        let small = common::small_network();
        let json = serde_json_roundtrip(&small);
        assert_eq!(write(&small), write(&json));
    }
}

fn serde_json_roundtrip(net: &plp_core::ir::Network) -> plp_core::ir::Network {
    let json = serde_json::to_string(net).expect("serialises");
    serde_json::from_str(&json).expect("deserialises")
}

#[test]
fn big_outputs_pass_the_checker() {
    for variants in [1, 3] {
        let net = common::big_network(2_000, variants);
        for opts in [WriteOptions::default(), WriteOptions::compact()] {
            let mut v = Vec::new();
            write_network(&net, &[], &opts, &mut v).expect("writes");
            let xml = String::from_utf8(v).expect("utf-8");
            let d = check_document(&xml);
            assert!(d.is_empty(), "{d}");
            let templates = xml.matches("<template>").count();
            assert_eq!(templates, variants as usize, "{opts:?}");
        }
    }
}

#[test]
fn ids_are_unique_and_sequential() {
    let net = common::big_network(50, 2);
    let mut v = Vec::new();
    write_network(
        &net,
        &[],
        &WriteOptions {
            share_templates: false,
            ..WriteOptions::default()
        },
        &mut v,
    )
    .expect("writes");
    let xml = String::from_utf8(v).expect("utf-8");
    let ids: Vec<&str> = xml
        .match_indices(" id=\"")
        .map(|(i, _)| {
            let rest = &xml[i + 5..];
            &rest[..rest.find('"').unwrap_or(0)]
        })
        .collect();
    let expected: Vec<String> = (0..ids.len()).map(|i| format!("id{i}")).collect();
    assert_eq!(ids, expected);
    assert_eq!(ids.len(), 50 * 4);
}

#[test]
fn long_system_line_is_wrapped() {
    let net = common::big_network(100, 1);
    let mut v = Vec::new();
    write_network(&net, &[], &WriteOptions::compact(), &mut v).expect("writes");
    let xml = String::from_utf8(v).expect("utf-8");
    let system = &xml[xml.find("system P_").expect("system line")..];
    let system = &system[..system.find(';').expect("ends")];
    assert!(system.lines().count() > 10);
    assert!(system.lines().all(|l| l.len() <= 100), "{system}");
}

#[test]
fn sharing_keeps_the_file_smaller() {
    let net = common::big_network(10_000, 1);
    for base in [WriteOptions::default(), WriteOptions::compact()] {
        let shared = size(&net, &base);
        let unshared = size(
            &net,
            &WriteOptions {
                share_templates: false,
                ..base
            },
        );
        eprintln!("10,000 identical automata, {base:?}: shared {shared} B, unshared {unshared} B");
        assert!(shared * 2 < unshared, "{shared} vs {unshared}");
    }
}

#[test]
fn multi_line_formula_is_rejected_before_writing() {
    let net = common::small_network();
    let mut v = Vec::new();
    let q = [
        QueryText::new("E<> open_door.main"),
        QueryText::new("Pr[<=1](<>\nopen_door.main)"),
    ];
    let err = write_network(&net, &q, &WriteOptions::default(), &mut v).expect_err("rejected");
    assert!(
        matches!(err, WriteError::MultiLineQuery { index: 1 }),
        "{err}"
    );
    assert!(v.is_empty());
    assert_eq!(
        err.to_diagnostic().code,
        plp_core::Code::UppaalMultiLineQuery
    );
    let io: io::Error = err.into();
    assert_eq!(io.kind(), io::ErrorKind::InvalidInput);
}

#[test]
fn broken_network_is_rejected_not_panicking() {
    use plp_core::ir::*;
    let mut net = Network::new();
    let p = net.add_automaton("P", Origin::Other(String::new()));
    let a = net.automaton_mut(p).expect("exists");
    a.add_location(Location::normal("l"));
    let err =
        write_network(&net, &[], &WriteOptions::default(), io::sink()).expect_err("no initial");
    assert!(matches!(err, WriteError::InvalidNetwork { .. }), "{err}");
    let a = net.automaton_mut(p).expect("exists");
    a.set_initial(LocationId(0));
    a.add_edge(Edge::new(LocationId(0), BranchpointId(3)));
    let err = write_network(&net, &[], &WriteOptions::default(), io::sink()).expect_err("dangling");
    assert_eq!(
        err.to_diagnostic().code,
        plp_core::Code::UppaalInvalidNetwork
    );
}

#[test]
fn write_file_is_atomic() {
    let dir = std::env::temp_dir().join(format!("plp-uppaal-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("model.xml");
    std::fs::write(&path, "old").expect("seed");
    // a rejected query leaves the old file untouched and no temp file behind
    let net = common::small_network();
    let bad = [QueryText::new("a\nb")];
    assert!(write_file(&path, &net, &bad, &WriteOptions::default()).is_err());
    assert_eq!(std::fs::read_to_string(&path).expect("read"), "old");
    write_file(&path, &net, &[], &WriteOptions::default()).expect("writes");
    let xml = std::fs::read_to_string(&path).expect("read");
    assert!(check_document(&xml).is_empty());
    let left: Vec<_> = std::fs::read_dir(&dir).expect("dir").collect();
    assert_eq!(left.len(), 1);
    std::fs::remove_dir_all(&dir).expect("cleanup");
}
