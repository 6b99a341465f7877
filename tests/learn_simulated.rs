//! Learning back what the simulator did: logs of 1,000 simulated missions of
//! systems with known numbers are learned, and the intervals must contain
//! the declared probabilities and the fit must choose the declared runtime
//! family, for every family, in every container (JSON Lines, CSV, MCAP).

use plp::logs::fit::Family;
use plp::logs::learn::{LearnOptions, learn};
use plp::logs::read::{Format, ReadOptions, read_log};
use plp::prelude::*;
use plp::simulated_log::{SimulatedLog, simulate_log};

const RUNS: u64 = 1_000;

/// One PLP that succeeds with 0.9 (runtime `d`) and fails `stuck` with 0.1
/// (runtime uniform(1, 2)), run once per mission.
fn one_plp(d: Distribution) -> System {
    System::builder("one")
        .plp(
            Plp::achieve("work")
                .success(0.9)
                .failure_mode("stuck", 0.1)
                .runtime(d)
                .failure_runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(ControlGraph::builder("g").launcher("n", |l| l.run("work")))
        .build()
        .expect("builds")
}

fn confident() -> LearnOptions {
    LearnOptions {
        confidence: 0.999,
        ..LearnOptions::default()
    }
}

#[test]
fn every_runtime_family_is_learned_back_from_1000_missions() {
    let cases = [
        (
            Distribution::constant(3.0),
            Family::Constant,
            vec![("value", 3.0)],
        ),
        (
            Distribution::uniform(2.0, 5.0),
            Family::Uniform,
            vec![("lo", 2.0), ("hi", 5.0)],
        ),
        (
            Distribution::exponential(0.5),
            Family::Exponential,
            vec![("rate", 0.5)],
        ),
        (
            Distribution::normal(10.0, 2.0),
            Family::Normal,
            vec![("mean", 10.0), ("sd", 2.0)],
        ),
        (
            Distribution::gamma(2.0, 1.5),
            Family::Gamma,
            vec![("shape", 2.0), ("scale", 1.5)],
        ),
        (
            Distribution::lognormal(1.0, 0.5),
            Family::LogNormal,
            vec![("mu", 1.0), ("sigma", 0.5)],
        ),
    ];
    for (d, family, params) in cases {
        let system = one_plp(d.clone());
        let log = simulate_log(
            &system,
            &SimulatedLog {
                runs: RUNS,
                time_bound: 200.0,
                seed: 11,
            },
        )
        .expect("simulates");
        let learned = learn(log.into_iter().zip(1..), Some(&system), confident()).expect("learns");
        let work = learned.plp("work").expect("learned");
        assert_eq!(work.runs, RUNS, "{d}");
        assert!(
            work.success.contains(0.9),
            "{d}: success {:?}",
            work.success
        );
        let stuck = &work.failure_modes[0];
        assert_eq!(stuck.name, "stuck");
        assert!(
            stuck.probability.contains(0.1),
            "{d}: stuck {:?}",
            stuck.probability
        );
        let rt = work.runtime.as_ref().expect("a success runtime");
        assert_eq!(rt.family, family, "{d}: chose {}", rt.distribution());
        for (key, truth) in params {
            let got = rt.best().param(key).expect("param");
            assert!(
                (got - truth).abs() <= 0.15 * truth.abs().max(0.5),
                "{d}: {key} = {got}, declared {truth}"
            );
        }
        assert!(rt.ks_p > 0.001, "{d}: KS p = {}", rt.ks_p);
        let frt = work.failure_runtime.as_ref().expect("a failure runtime");
        assert_eq!(frt.family, Family::Uniform, "{d}");
        assert!(work.flags.is_empty(), "{d}: {:?}", work.flags);
    }
}

#[test]
fn a_wrong_declaration_is_flagged_with_both_values() {
    // Simulated with 0.9 and uniform(2, 5); declared 0.6 and uniform(2, 3).
    let truth = one_plp(Distribution::uniform(2.0, 5.0));
    let log = simulate_log(
        &truth,
        &SimulatedLog {
            runs: 300,
            time_bound: 50.0,
            seed: 3,
        },
    )
    .expect("simulates");
    let declared = System::builder("one")
        .plp(
            Plp::achieve("work")
                .success(0.6)
                .failure_mode("stuck", 0.4)
                .runtime(Distribution::uniform(2.0, 3.0))
                .failure_runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(ControlGraph::builder("g").launcher("n", |l| l.run("work")))
        .build()
        .expect("builds");
    let learned = learn(
        log.into_iter().zip(1..),
        Some(&declared),
        LearnOptions::default(),
    )
    .expect("learns");
    let work = learned.plp("work").expect("learned");
    let fields: Vec<&str> = work.flags.iter().map(|f| f.field.as_str()).collect();
    assert_eq!(
        fields,
        ["success", "failure_modes.stuck", "runtime_success"]
    );
    let success = &work.flags[0];
    assert_eq!(success.declared, serde_json::json!(0.6));
    assert!(success.message.contains("0.6"), "{}", success.message);
    assert!(
        work.flags[2].message.contains("uniform(2, 3)"),
        "{}",
        work.flags[2].message
    );
    // The learned numbers, applied, make a system that verifies again.
    let updated = plp::logs::emit::apply(&declared, &learned).expect("applies");
    let open = updated.plp("work").expect("kept");
    let p = open.failure_modes()[0]
        .probability
        .fixed()
        .expect("fixed")
        .to_f64();
    assert!((p - 0.1).abs() < 0.05, "learned stuck {p}");
    let answer =
        plp::check(&updated, "Pr[<=10](<> work.succeeded)", &Default::default()).expect("verifies");
    assert!(answer.to_string().contains("Pr"), "{answer}");
}

#[test]
fn the_three_containers_give_the_same_numbers() {
    let system = plp::reference::door_crossing().expect("builds");
    let log = simulate_log(
        &system,
        &SimulatedLog {
            runs: 200,
            time_bound: 60.0,
            seed: 5,
        },
    )
    .expect("simulates");
    let direct = learn(
        log.iter().cloned().zip(1..),
        Some(&system),
        LearnOptions::default(),
    )
    .expect("learns");
    let dir = std::env::temp_dir().join(format!("plp-learn-containers-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (name, format) in [
        ("door.jsonl", Format::JsonLines),
        ("door.csv", Format::Csv),
        ("door.mcap", Format::Mcap),
    ] {
        let path = dir.join(name);
        plp::logs::write::write_log(&path, format, log.iter().cloned()).expect("writes");
        let read = read_log(&path, &ReadOptions::default()).expect("reads");
        assert_eq!(read.events.len(), log.len(), "{name}");
        let again = learn(
            read.events.into_iter().zip(read.numbers),
            Some(&system),
            LearnOptions::default(),
        )
        .expect("learns");
        for (a, b) in direct.plps.iter().zip(&again.plps) {
            assert_eq!(
                (a.name.as_str(), a.runs, a.successes),
                (b.name.as_str(), b.runs, b.successes),
                "{name}"
            );
            assert_eq!(
                a.runtime.as_ref().map(|r| r.distribution()),
                b.runtime.as_ref().map(|r| r.distribution()),
                "{name}: {}",
                a.name
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
