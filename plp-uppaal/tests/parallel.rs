//! The writer renders parts of the document on the rayon pool and writes
//! them in order: the bytes do not depend on the number of threads or on
//! where `write_network` is called from, and a failing output is reported
//! (not a hang, not a panic).

mod common;

use std::io::{self, Write};

use plp_core::ir::*;
use plp_uppaal::{QueryText, WriteError, WriteOptions, check_document, write_file, write_network};

/// Small PLP automata (some shared) and a large automaton whose locations,
/// branchpoints and transitions are rendered in parts: a chain with
/// self-loops, back edges, parallel edges in both directions and
/// branchpoints, and texts that need escaping.
fn network() -> Network {
    let mut net = common::big_network(3000, 3);
    let t = net.add_clock("big_t");
    let go = net.add_channel("big_go");
    let n_var = net.add_int("big_n", 0, 9, 0);
    let big = net.add_automaton(
        "big",
        Origin::Node {
            graph: "g".into(),
            node: "big <&>".into(),
        },
    );
    net.set_clock_owner(t, big);
    let a = net.automaton_mut(big).expect("just added");
    let locs: Vec<LocationId> = (0..5000)
        .map(|i| {
            let mut l = Location::normal(format!("l{i}"))
                .with_origin(LocationOrigin::role("step").with_element(format!("e{i}")));
            if i % 3 == 0 {
                l = l.with_invariant(Expr::clock(t).le(Expr::int(i)));
            } else {
                l = l.with_rate(Rate::new(1, 1 + i as u64 % 4));
            }
            a.add_location(l)
        })
        .collect();
    a.set_initial(locs[0]);
    for i in 0..locs.len() - 1 {
        let mut e =
            Edge::new(locs[i], locs[i + 1]).with_guard(Expr::clock(t).ge(Expr::int(i as i64)));
        if i % 5 == 0 {
            e = e.with_sync(Sync::send(go));
        }
        a.add_edge(e);
        if i % 7 == 0 {
            a.add_edge(Edge::new(locs[i], locs[i]));
            a.add_edge(Edge::new(locs[i], locs[i]));
        }
        if i % 11 == 0 && i > 20 {
            a.add_edge(Edge::new(locs[i], locs[i - 20]));
        }
        if i % 13 == 0 {
            a.add_edge(Edge::new(locs[i + 1], locs[i]));
            a.add_edge(Edge::new(locs[i], locs[i + 1]));
        }
    }
    // Many edges between two nodes and at one of them (parallel edges are
    // counted by a sort beyond a few).
    for k in 0..60 {
        let (s, t) = match k % 3 {
            0 => (locs[100], locs[200]),
            1 => (locs[200], locs[100]),
            _ => (locs[100], locs[100]),
        };
        a.add_edge(Edge::new(s, t));
        a.add_edge(Edge::new(locs[100], locs[101 + k]));
    }
    for i in 0..2500 {
        let b = a.add_branchpoint(
            Branchpoint::new()
                .with_origin(LocationOrigin::role("choose").with_element(format!("b{i}"))),
        );
        a.add_edge(Edge::new(locs[i], b));
        a.add_edge(Edge::new(b, locs[i + 1]).with_weight(3));
        a.add_edge(
            Edge::new(b, locs[i + 2])
                .with_weight(1)
                .with_update(Update::assign(n_var, Expr::int(1))),
        );
    }
    net
}

fn options() -> Vec<WriteOptions> {
    vec![
        WriteOptions::default(),
        WriteOptions::compact(),
        WriteOptions {
            share_templates: false,
            ..WriteOptions::default()
        },
        WriteOptions {
            layout: false,
            comments: true,
            share_templates: true,
            indent: true,
        },
    ]
}

fn write(net: &Network, opts: &WriteOptions) -> Vec<u8> {
    let q = [QueryText::new("Pr[<=10](<> big.l4999)").with_comment("reach the end")];
    let mut v = Vec::new();
    write_network(net, &q, opts, &mut v).expect("writes");
    v
}

#[test]
fn same_bytes_on_one_and_four_threads() {
    let net = network();
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .expect("a pool")
    };
    let (one, four) = (pool(1), pool(4));
    for opts in options() {
        let outside = write(&net, &opts);
        let on_one = one.install(|| write(&net, &opts));
        let on_four = four.install(|| write(&net, &opts));
        assert!(on_one == outside, "1 thread vs the global pool, {opts:?}");
        assert!(on_four == outside, "4 threads vs the global pool, {opts:?}");
        let xml = String::from_utf8(outside).expect("utf-8");
        let problems = check_document(&xml);
        assert!(problems.is_empty(), "{opts:?}: {problems:?}");
        assert_eq!(xml.contains("big &lt;&amp;&gt;"), opts.comments, "{opts:?}");
    }
}

#[test]
fn large_automaton_is_laid_out_and_complete() {
    let net = network();
    let xml = String::from_utf8(write(&net, &WriteOptions::default())).expect("utf-8");
    let big = &xml[xml
        .find("<name x=\"5\" y=\"5\">big</name>")
        .expect("the big template")..];
    let big = &big[..big.find("</template>").expect("ends")];
    assert_eq!(big.matches("<location ").count(), 5000);
    assert_eq!(big.matches("<branchpoint ").count(), 2500);
    let a = net
        .automata()
        .iter()
        .find(|a| a.name() == "big")
        .expect("there");
    assert_eq!(big.matches("<transition>").count(), a.edges().len());
    // self-loops get two nails, back and parallel edges one
    assert!(big.contains("<nail x=\"-25\" y=\"-50\"/>\n\t\t\t<nail x=\"25\" y=\"-50\"/>"));
    assert!(big.contains("<nail x=\"-35\" y=\"-75\"/>"));
}

/// Accepts `left` bytes, then fails.
struct Failing {
    left: usize,
}

impl Write for Failing {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if self.left == 0 {
            return Err(io::Error::new(io::ErrorKind::StorageFull, "disk full"));
        }
        let n = buf.len().min(self.left);
        self.left -= n;
        Ok(n)
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

#[test]
fn a_failing_output_is_reported() {
    let net = network();
    let mut all = Vec::new();
    write_network(&net, &[], &WriteOptions::default(), &mut all).expect("writes");
    let full = all.len();
    for left in [0, 1000, 200_000, full / 2, full - 1] {
        let err = write_network(&net, &[], &WriteOptions::default(), Failing { left })
            .expect_err("the output fails");
        match err {
            WriteError::Io(e) => assert_eq!(e.kind(), io::ErrorKind::StorageFull, "{left}: {e}"),
            other => panic!("{left}: {other}"),
        }
    }
    let mut fine = Failing { left: full };
    write_network(&net, &[], &WriteOptions::default(), &mut fine).expect("just fits");
    assert_eq!(fine.left, 0);
}

#[test]
fn an_unwritable_path_is_reported_and_leaves_nothing() {
    let dir = std::env::temp_dir().join(format!("plp-uppaal-parallel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let net = network();
    let missing = dir.join("no such directory").join("model.xml");
    let err = write_file(&missing, &net, &[], &WriteOptions::default()).expect_err("no directory");
    assert!(matches!(err, WriteError::Io(_)), "{err}");
    // the target is a directory: the rename fails after writing, and the
    // temporary file is removed
    let target = dir.join("model.xml");
    std::fs::create_dir_all(target.join("inside")).expect("a directory in the way");
    let err = write_file(&target, &net, &[], &WriteOptions::default()).expect_err("a directory");
    assert!(matches!(err, WriteError::Io(_)), "{err}");
    let left: Vec<_> = std::fs::read_dir(&dir).expect("dir").collect();
    assert_eq!(left.len(), 1, "{left:?}");
    std::fs::remove_dir_all(&dir).expect("cleanup");
}
