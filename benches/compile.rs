//! Compile benchmark on the paper's two families: builder → translate →
//! UPPAAL writer into a sink (no file system), for tree H = 6, 10 and
//! sequence N = 700, 11,200.
//!
//! `cargo bench --bench compile` takes a few minutes on 2 cores (10 samples
//! per case). The end-to-end numbers from original-format XML, with peak
//! memory and file sizes, come from `plp bench compile` (see docs/performance.md, written by `plp bench report`).

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use plp::Analysis;
use plp::model::System;
use plp::reference::benchmarks;
use plp::uppaal::WriteOptions;

/// Builds, translates and writes one system; returns the automata count.
fn compile(build: impl Fn() -> Option<System>) -> usize {
    let Some(system) = build() else { return 0 };
    let Ok(model) = Analysis::new(&system, &[]) else {
        return 0;
    };
    if model
        .write_uppaal(std::io::sink(), &WriteOptions::default())
        .is_err()
    {
        return 0;
    }
    model.network().stats().automata
}

fn bench_compile(c: &mut Criterion) {
    let mut group = c.benchmark_group("compile");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(10));
    for h in [6u32, 10] {
        group.throughput(Throughput::Elements(benchmarks::tree_automata_count(h)));
        group.bench_with_input(BenchmarkId::new("tree", h), &h, |b, &h| {
            b.iter(|| compile(|| benchmarks::tree(black_box(h)).ok()));
        });
    }
    for n in [700u32, 11_200] {
        group.throughput(Throughput::Elements(u64::from(n) + 1));
        group.bench_with_input(BenchmarkId::new("sequence", n), &n, |b, &n| {
            b.iter(|| compile(|| benchmarks::sequence(black_box(n)).ok()));
        });
    }
    group.finish();
}

criterion_group!(benches, bench_compile);
criterion_main!(benches);
