//! The symbolic engine on the paper's `E<>` queries: the last leaf of the
//! probability tree (H = 4, 6, 8) and the end of the sequence (N = 700,
//! 5,600), breadth- and depth-first, with the partial-order reduction of
//! committed steps; and the tree of height 4 without it, for comparison.
//! Sizes are kept modest so that the whole run takes a few minutes; `plp
//! bench symbolic` measures the full-size systems.
//!
//! `cargo bench -p plp-verify --bench symbolic`

#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{Criterion, criterion_group, criterion_main};
use plp_core::reference::benchmarks;
use plp_core::translate::translate;
use plp_verify::symbolic::{Order, SymbolicChecker};

fn check(net: &plp_core::ir::Network, q: &str, order: Order, reduction: bool) -> u64 {
    let r = SymbolicChecker::new(net)
        .order(order)
        .reduction(reduction)
        .trace(false)
        .check_str(q)
        .unwrap();
    assert_eq!(r.satisfied, Some(true));
    r.states_stored
}

fn tree(c: &mut Criterion) {
    let mut g = c.benchmark_group("symbolic_tree");
    g.sample_size(10);
    for h in [4u32, 6, 8] {
        let t = translate(benchmarks::tree(h).unwrap()).unwrap();
        let q = format!("E<> {}.main_done", benchmarks::tree_last_achieve_false(h));
        for order in [Order::Bfs, Order::Dfs] {
            g.bench_function(format!("h{h}_{order:?}"), |b| {
                b.iter(|| check(&t.network, &q, order, true))
            });
        }
        if h == 4 {
            g.bench_function("h4_Bfs_no_reduction", |b| {
                b.iter(|| check(&t.network, &q, Order::Bfs, false))
            });
        }
    }
    g.finish();
}

fn sequence(c: &mut Criterion) {
    let mut g = c.benchmark_group("symbolic_sequence");
    g.sample_size(10);
    for n in [700u32, 5600] {
        let t = translate(benchmarks::sequence(n).unwrap()).unwrap();
        for order in [Order::Bfs, Order::Dfs] {
            g.bench_function(format!("n{n}_{order:?}"), |b| {
                b.iter(|| check(&t.network, "E<> node_sequential_00001.done", order, true))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, tree, sequence);
criterion_main!(benches);
