//! The paper's benchmark families, translated and checked symbolically.

use plp_core::query::Query;
use plp_core::reference::benchmarks;
use plp_core::translate::translate;
use plp_verify::symbolic::{Order, SymbolicChecker};

fn lower(t: &plp_core::translate::Translation, q: &str) -> Query {
    let q: Query = q.parse().expect("parses");
    t.lower_query(&q).expect("lowers")
}

#[test]
fn sequence_reaches_its_end_in_both_orders() {
    let t = translate(benchmarks::sequence(10).expect("builds")).expect("translates");
    for order in [Order::Bfs, Order::Dfs] {
        let r = SymbolicChecker::new(&t.network)
            .order(order)
            .check_str("E<> node_sequential_00001.done")
            .expect("checks");
        println!("{r}");
        assert_eq!(r.satisfied, Some(true), "{r}");
        let trace = r.trace.expect("a witness");
        assert!(
            SymbolicChecker::new(&t.network)
                .replay(&trace, "node_sequential_00001.done")
                .expect("replays")
        );
    }
}

#[test]
fn tree_reaches_direction_one_and_the_last_leaf() {
    let t = translate(benchmarks::tree(2).expect("builds")).expect("translates");
    let last = benchmarks::tree_last_achieve_false(2);
    for q in [
        "E<> direction == 1".to_owned(),
        format!("E<> {last}.main_done"),
    ] {
        for order in [Order::Bfs, Order::Dfs] {
            let r = SymbolicChecker::new(&t.network)
                .order(order)
                .check_str(&q)
                .expect("checks");
            println!("{r}");
            assert_eq!(r.satisfied, Some(true), "{r}");
        }
    }
    let q = lower(&t, &format!("E<> {last}.succeeded"));
    let r = SymbolicChecker::new(&t.network).check(&q).expect("checks");
    assert_eq!(r.satisfied, Some(true), "{r}");
}

/// Every maintain outlasts observe + achieve (4 < 4.2), so the parallel
/// requirement of an achieve never fails: its `trap_concurrent_0` is unreachable,
/// and the tree's scripts always finish their maintain successfully.
#[test]
fn tree_unreachable_location_and_invariants() {
    let t = translate(benchmarks::tree(2).expect("builds")).expect("translates");
    let last = benchmarks::tree_last_achieve_false(2);
    let c = SymbolicChecker::new(&t.network);
    let r = c
        .check_str(&format!("E<> {last}.trap_concurrent_0"))
        .expect("checks");
    assert_eq!(r.satisfied, Some(false), "{r}");
    let r = c
        .check_str(&format!("A[] !{last}.trap_concurrent_0"))
        .expect("checks");
    assert_eq!(r.satisfied, Some(true), "{r}");
    // The sequence: a PLP's collision failure is a trap, so the script can stop
    // there and `done` is not inevitable.
    let s = translate(benchmarks::sequence(3).expect("builds")).expect("translates");
    let r = SymbolicChecker::new(&s.network)
        .check_str("A<> node_sequential_00001.done")
        .expect("checks");
    assert_eq!(r.satisfied, Some(false), "{r}");
    let r = SymbolicChecker::new(&s.network)
        .check_str("A[] move_forward_00001_status != 1 || move_forward_00002_status != 1")
        .expect("checks");
    assert_eq!(r.satisfied, Some(true), "{r}");
}
