//! Monitor throughput: 1,000,000 events (starts, ends, variable changes)
//! of the door crossing and of the sequence benchmark through the fast path
//! (`start` / `end` / `set_var` with ids) and through `event` (names),
//! on one thread. Criterion reports the rate as elements (events) per
//! second; the logs are clean, so this is the steady state.
//!
//! `cargo bench -p plp-logs --bench monitor`

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use plp_core::model::{System, Value};
use plp_logs::monitor::{Monitor, PlpId, VarId};
use plp_logs::{Event, LoggedOutcome};

const EVENTS: usize = 1_000_000;

/// One fast-path call.
#[derive(Clone)]
enum Op {
    Start(PlpId, Option<(&'static str, Value)>),
    End(PlpId, LoggedOutcome),
    Var(VarId, Value),
}

fn id_of<T>(x: Option<T>, what: &str) -> T {
    x.unwrap_or_else(|| panic!("the system has {what}"))
}

/// One round of the door crossing (16 events, every one clean): move to
/// the door, look, open it, move through, then reset the world.
fn door_round(m: &Monitor<'_>, t: f64, out: &mut Vec<(f64, Op)>, events: &mut Vec<Event>) {
    let move_to = id_of(m.plp_id("move_to"), "move_to");
    let look = id_of(m.plp_id("is_door_open"), "is_door_open");
    let open = id_of(m.plp_id("open_door"), "open_door");
    let loc = id_of(m.var_id("robot_location"), "robot_location");
    let door = id_of(m.var_id("door_open"), "door_open");
    let ok = LoggedOutcome::Success;
    let ops = [
        (
            0.0,
            Op::Start(move_to, Some(("destination", Value::from(1)))),
        ),
        (5.0, Op::End(move_to, ok.clone())),
        (5.0, Op::Var(loc, Value::from(1))),
        (5.0, Op::Start(look, None)),
        (6.5, Op::End(look, ok.clone())),
        (6.5, Op::Start(open, None)),
        (9.5, Op::End(open, ok.clone())),
        (9.5, Op::Var(door, Value::Bool(true))),
        (
            9.5,
            Op::Start(move_to, Some(("destination", Value::from(2)))),
        ),
        (14.5, Op::End(move_to, ok.clone())),
        (14.5, Op::Var(loc, Value::from(2))),
        (
            14.5,
            Op::Start(move_to, Some(("destination", Value::from(3)))),
        ),
        (19.5, Op::End(move_to, ok.clone())),
        (19.5, Op::Var(loc, Value::from(3))),
        (20.0, Op::Var(door, Value::Bool(false))),
        (20.0, Op::Var(loc, Value::from(0))),
    ];
    let names = [
        "move_to",
        "is_door_open",
        "open_door",
        "robot_location",
        "door_open",
    ];
    let plp_name = |p: PlpId| {
        names[[move_to, look, open]
            .iter()
            .position(|q| *q == p)
            .unwrap_or(0)]
    };
    let var_name = |v: VarId| if v == loc { names[3] } else { names[4] };
    for (dt, op) in ops {
        let at = t + dt;
        events.push(match &op {
            Op::Start(p, param) => {
                let e = Event::start(at, plp_name(*p));
                match param {
                    Some((n, v)) => e.with_param(*n, *v),
                    None => e,
                }
            }
            Op::End(p, o) => Event::end(at, plp_name(*p), o.clone()),
            Op::Var(v, value) => Event::var(at, var_name(*v), *value),
        });
        out.push((at, op));
    }
}

/// The sequence benchmark: each PLP in turn starts and succeeds, the
/// `moved` flag goes up and down.
fn sequence_round(
    m: &Monitor<'_>,
    names: &[String],
    t: f64,
    out: &mut Vec<(f64, Op)>,
    events: &mut Vec<Event>,
) {
    let moved = id_of(m.var_id("moved"), "moved");
    let mut at = t;
    for (k, name) in names.iter().enumerate() {
        let p = id_of(m.plp_id(name), "its PLPs");
        out.push((at, Op::Start(p, None)));
        events.push(Event::start(at, name.as_str()));
        at += 1.5;
        out.push((at, Op::End(p, LoggedOutcome::Success)));
        events.push(Event::end(at, name.as_str(), LoggedOutcome::Success));
        let v = Value::Bool(k % 2 == 0);
        out.push((at, Op::Var(moved, v)));
        events.push(Event::var(at, "moved", v));
    }
}

fn replay_fast(m: &mut Monitor<'_>, ops: &[(f64, Op)], offset: f64) -> usize {
    let mut n = 0;
    for (t, op) in ops {
        let t = t + offset;
        n += match op {
            Op::Start(p, None) => m.start(t, *p, &[]).len(),
            Op::Start(p, Some(param)) => m.start(t, *p, std::slice::from_ref(param)).len(),
            Op::End(p, o) => m.end(t, *p, o).len(),
            Op::Var(v, value) => m.set_var(t, *v, *value).len(),
        };
    }
    n
}

fn replay_events(m: &mut Monitor<'_>, events: &[Event]) -> usize {
    events.iter().map(|e| m.event(e).len()).sum()
}

fn bench_system(c: &mut Criterion, label: &str, system: &System, seq: Option<&[String]>) {
    let probe = Monitor::new(system);
    let mut ops = Vec::with_capacity(EVENTS + 64);
    let mut events = Vec::with_capacity(EVENTS + 64);
    let mut t = 0.0;
    while ops.len() < EVENTS {
        match seq {
            None => door_round(&probe, t, &mut ops, &mut events),
            Some(names) => sequence_round(&probe, names, t, &mut ops, &mut events),
        }
        t = ops.last().map_or(t, |(at, _)| *at) + 1.0;
    }
    ops.truncate(EVENTS);
    events.truncate(EVENTS);
    // The logs are clean: every event is checked and nothing is reported.
    let mut m = Monitor::new(system);
    assert_eq!(replay_fast(&mut m, &ops, 0.0), 0, "{label}: a clean log");
    let mut m = Monitor::new(system);
    assert_eq!(replay_events(&mut m, &events), 0, "{label}: a clean log");

    let mut group = c.benchmark_group(format!("monitor/{label}"));
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5))
        .throughput(Throughput::Elements(EVENTS as u64));
    // One monitor for all iterations: later iterations replay the log
    // later in time, so runs pair up and the state stays warm.
    let mut m = Monitor::new(system);
    let mut offset = 0.0;
    let span = t + 10.0;
    group.bench_function("fast path", |b| {
        b.iter(|| {
            offset += span;
            black_box(replay_fast(&mut m, &ops, offset))
        });
    });
    let mut m = Monitor::new(system);
    group.bench_function("event", |b| {
        b.iter(|| black_box(replay_events(&mut m, &events)));
    });
    group.finish();
}

fn bench_monitor(c: &mut Criterion) {
    let door = plp_core::reference::door_crossing().unwrap_or_else(|d| panic!("{d:?}"));
    bench_system(c, "door", &door, None);
    let n = 1000;
    let sequence = plp_core::reference::benchmarks::sequence(n).unwrap_or_else(|d| panic!("{d:?}"));
    let names: Vec<String> = sequence.plps.iter().map(|p| p.name.clone()).collect();
    bench_system(c, "sequence_1000", &sequence, Some(&names));
}

criterion_group!(benches, bench_monitor);
criterion_main!(benches);
