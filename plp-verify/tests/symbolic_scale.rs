//! The DESIGN §8 targets at full size (run in release, ignored by default):
//! `SYM_N` / `SYM_H` / `SYM_ORDER` (bfs|dfs) / `SYM_WHICH` (seq|tree|dir) select a case.
//!
//! ```text
//! SYM_WHICH=seq SYM_N=90000 cargo test --release -p plp-verify --test symbolic_scale -- --ignored --nocapture
//! ```

use plp_core::reference::benchmarks;
use plp_core::translate::translate;
use plp_verify::symbolic::{Order, SymbolicChecker};

fn env(name: &str, default: &str) -> String {
    std::env::var(name).unwrap_or_else(|_| default.to_owned())
}

#[test]
#[ignore = "large: run in release with --ignored"]
fn scale_targets() {
    let order = if env("SYM_ORDER", "bfs") == "dfs" {
        Order::Dfs
    } else {
        Order::Bfs
    };
    let which = env("SYM_WHICH", "seq");
    let started = std::time::Instant::now();
    let (net, query) = if which == "seq" {
        let n: u32 = env("SYM_N", "90000").parse().unwrap_or(90_000);
        let t = translate(benchmarks::sequence(n).expect("builds")).expect("translates");
        (t.network, "E<> node_sequential_00001.done".to_owned())
    } else {
        let h: u32 = env("SYM_H", "13").parse().unwrap_or(13);
        let t = translate(benchmarks::tree(h).expect("builds")).expect("translates");
        let q = if which == "dir" {
            "E<> direction == 1".to_owned()
        } else {
            format!("E<> {}.main_done", benchmarks::tree_last_achieve_false(h))
        };
        (t.network, q)
    };
    let built = started.elapsed().as_secs_f64();
    let r = SymbolicChecker::new(&net)
        .order(order)
        .trace(env("SYM_TRACE", "1") == "1")
        .check_str(&query)
        .expect("checks");
    println!(
        "{which} {} automata: build {built:.2} s; {query} [{order:?}] -> {:?}: {} explored, {} stored, {:.2} s, ~{} MB",
        net.automata().len(),
        r.satisfied,
        r.states_explored,
        r.states_stored,
        r.seconds,
        r.peak_memory_bytes >> 20
    );
    assert_eq!(r.satisfied, Some(true));
}
