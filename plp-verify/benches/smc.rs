//! Simulation throughput on the hand-built sequence chains (700 and 90,000
//! stages, success weight 999:1) and on the translated sequence family
//! (N = 700, bound 3N, the paper's query; DESIGN's 10 M transitions/s/core
//! target is about this one), and a full `Pr[<=T](<> end)` check of the
//! 700-chain with UPPAAL's defaults.
//!
//! `cargo bench -p plp-verify --bench smc`

#![allow(missing_docs, clippy::unwrap_used)]

use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use plp_core::reference::benchmarks;
use plp_verify::{Checker, fixtures, throughput};

fn chains(c: &mut Criterion) {
    let mut g = c.benchmark_group("simulate");
    g.sample_size(10);
    let translated = plp_core::translate::translate(benchmarks::sequence(700).unwrap())
        .unwrap()
        .network;
    let cases = [
        (
            "chain700".to_owned(),
            fixtures::chain(700, 999, 1),
            1401.0,
            200u64,
        ),
        (
            "chain90000".to_owned(),
            fixtures::chain(90_000, 999, 1),
            180_001.0,
            20,
        ),
        // One tick per time unit: the bound 3N is 2100 ticks.
        ("sequence700".to_owned(), translated, 2100.0, 200),
    ];
    for (name, net, bound, runs) in cases {
        let (per, _) = throughput(&net, runs, bound).unwrap();
        g.throughput(Throughput::Elements(per));
        // Time only the simulation (`throughput` also validates and compiles).
        g.bench_function(format!("{name}_x{runs}_runs"), |b| {
            b.iter_custom(|iters| {
                let mut secs = 0.0;
                for _ in 0..iters {
                    secs += throughput(&net, runs, bound).unwrap().1;
                }
                Duration::from_secs_f64(secs)
            })
        });
    }
    g.finish();

    let net = fixtures::chain(700, 999, 1);
    let q = fixtures::chain_query(700);
    let mut g = c.benchmark_group("check");
    g.sample_size(10);
    g.bench_function("chain700_probability_default_eps", |b| {
        b.iter(|| Checker::new(&net).check_str(&q).unwrap())
    });
    g.finish();
}

criterion_group!(benches, chains);
criterion_main!(benches);
