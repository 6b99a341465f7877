//! Log benchmarks on 1,000,000 JSON Lines records generated in memory
//! (starts with a parameter and a variable, ends of both outcomes, var
//! events): reading by `read_events_from` into a counting sink, beside the
//! floor (serde_json only checking the lines' syntax); and reading and
//! learning (`Learner`, every runtime family fitted), what `plp learn` does.
//!
//! `cargo bench -p plp-logs --bench logs` (10 samples; `-- --quick` for a
//! shorter run).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use plp_logs::event::number;
use plp_logs::learn::{LearnOptions, Learner};
use plp_logs::read::{Format, ReadOptions, read_events_from};
use plp_logs::write::JsonLinesWriter;
use plp_logs::{Event, LoggedOutcome, Value};

const RECORDS: u64 = 1_000_000;

/// The log: runs of two PLPs with variable changes between them.
fn log() -> Vec<u8> {
    let mut w = JsonLinesWriter::new(Vec::new());
    let mut t = 0.0;
    for i in 0..RECORDS {
        t += 0.25;
        let e = match i % 4 {
            0 => Event::start(t, "open_door")
                .with_param("destination", i64::try_from(i % 7).unwrap_or(0))
                .with_var("door_open", false)
                .with_id(format!("{i}")),
            1 => Event::var(
                t,
                "battery",
                number(0.5 + (i % 100) as f64 / 1000.0).unwrap_or(Value::Bool(false)),
            ),
            2 if i % 8 == 2 => {
                Event::end(t, "open_door", LoggedOutcome::Success).with_id(format!("{}", i - 2))
            }
            2 => Event::end(t, "open_door", LoggedOutcome::failure("stuck"))
                .with_id(format!("{}", i - 2)),
            _ => Event::var(t, "door_open", i % 8 == 3),
        };
        if w.write(&e).is_err() {
            break;
        }
    }
    w.finish().unwrap_or_default()
}

fn bench_read(c: &mut Criterion) {
    let bytes = log();
    let opts = ReadOptions::default();
    let mut group = c.benchmark_group("read");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(8))
        .throughput(Throughput::Elements(RECORDS));
    group.bench_function("jsonl_1m", |b| {
        b.iter(|| {
            let mut n = 0u64;
            let summary = read_events_from(
                black_box(&bytes[..]),
                Format::JsonLines,
                "bench.jsonl",
                &opts,
                |e, _| {
                    n += 1;
                    black_box(e);
                },
            );
            assert!(summary.is_ok_and(|s| s.records == RECORDS) && n == RECORDS);
        });
    });
    // The floor: serde_json checking the same lines without building
    // anything.
    group.bench_function("json_syntax_only_1m", |b| {
        b.iter(|| {
            let parsed = black_box(&bytes[..])
                .split(|&b| b == b'\n')
                .filter(|line| {
                    !line.is_empty()
                        && serde_json::from_slice::<serde::de::IgnoredAny>(line).is_ok()
                })
                .count();
            assert_eq!(parsed as u64, RECORDS);
        });
    });
    group.bench_function("read_and_learn_1m", |b| {
        b.iter(|| {
            let mut learner = Learner::new(None, LearnOptions::default()).expect("options");
            let summary = read_events_from(
                black_box(&bytes[..]),
                Format::JsonLines,
                "bench.jsonl",
                &opts,
                |e, n| {
                    let _ = learner.push(e, n);
                },
            );
            let learned = learner.finish();
            assert!(summary.is_ok_and(|s| s.records == RECORDS));
            assert_eq!(learned.plps[0].runs, RECORDS / 4);
        });
    });
    group.finish();
}

criterion_group!(benches, bench_read);
criterion_main!(benches);
