//! The statistical engine on translated PLP systems with exactly known
//! answers: each estimate's interval must contain the exact value (fixed
//! seeds, default ε = α = 0.05).

use plp::prelude::*;
use plp::reference::{self, benchmarks};
use plp::verify::{CheckResult, Options};

fn contains(r: &CheckResult, exact: f64) {
    let (lo, hi) = r.interval;
    assert!(
        lo <= exact && exact <= hi,
        "exact {exact} outside [{lo}, {hi}] for {}: {r}",
        r.query
    );
}

fn estimate(system: &System, query: &str) -> CheckResult {
    estimate_with(system, query, Options::default())
}

fn estimate_with(system: &System, query: &str, options: Options) -> CheckResult {
    plp::check(system, query, &options.into())
        .unwrap_or_else(|e| panic!("{query}: {e}"))
        .into_statistical()
        .unwrap_or_else(|a| panic!("not estimated: {a}"))
}

#[test]
fn sequence_of_n_plps_reaches_its_end_with_probability_p_to_the_n() {
    for n in [10u32, 700] {
        let system = benchmarks::sequence(n).expect("builds");
        let r = estimate(
            &system,
            &format!("Pr[<={}](<> node_sequential_00001.done)", 3 * n),
        );
        contains(&r, benchmarks::sequence_reach_probability(n));
    }
}

#[test]
fn tree_of_height_3_sets_direction_with_probability_0_4995() {
    let system = benchmarks::tree(3).expect("builds");
    let r = estimate(&system, "Pr[<=100](<> direction == 1)");
    contains(&r, 0.4995);
}

#[test]
fn door_crossing_reaches_the_target_with_its_exact_probability() {
    let system = reference::door_crossing().expect("builds");
    let r = estimate(&system, "Pr[<=30](<> robot_location == target)");
    contains(&r, reference::door_crossing_reach_probability());
}

fn one_plp(runtime: Distribution) -> System {
    System::builder("one")
        .plp(Plp::achieve("work").runtime(runtime))
        .graph(ControlGraph::builder("g").launcher("n", |l| l.run("work")))
        .build()
        .expect("builds")
}

#[test]
fn uniform_runtime_under_a_time_bound() {
    let system = one_plp(Distribution::uniform(2.0, 5.0));
    let r = estimate(&system, "Pr[<=4](<> work.succeeded)");
    contains(&r, 2.0 / 3.0);
}

#[test]
fn exponential_runtime_under_a_time_bound() {
    let system = one_plp(Distribution::exponential(0.5));
    let r = estimate(&system, "Pr[<=2](<> work.succeeded)");
    contains(&r, 1.0 - (-1.0f64).exp());
}

#[test]
fn normal_runtime_sampled_exactly() {
    // P(N(10, 2) <= 11) = Φ(0.5).
    let system = one_plp(Distribution::normal(10.0, 2.0));
    let r = estimate(&system, "Pr[<=11](<> work.succeeded)");
    contains(&r, 0.691_462_461);
}

#[test]
fn race_of_two_exponential_plps() {
    let racer = |name: &str, rate: f64, id: i64| {
        Plp::achieve(name)
            .runtime(Distribution::exponential(rate))
            .side_effect(format!("if (winner == 0) {{ winner = {id} }}").as_str())
    };
    let system = System::builder("race")
        .int_var("winner", 0..=2, 0)
        .plp(racer("slow", 1.0, 1))
        .plp(racer("fast", 3.0, 2))
        .graph(
            ControlGraph::builder("g")
                .concurrent("both", |c| c.target("a").target("b"))
                .launcher("a", |l| l.run("slow"))
                .launcher("b", |l| l.run("fast")),
        )
        .build()
        .expect("builds");
    let r = estimate(&system, "Pr[<=100](<> winner == 2)");
    contains(&r, 3.0 / 4.0);
}

#[test]
fn probabilistic_node_splits_by_its_weights() {
    let system = System::builder("split")
        .plp(Plp::achieve("left").runtime(Distribution::constant(1.0)))
        .plp(Plp::achieve("right").runtime(Distribution::constant(1.0)))
        .graph(
            ControlGraph::builder("g")
                .probabilistic("coin", |p| p.branch(0.3, "l").branch(0.7, "r"))
                .launcher("l", |l| l.run("left"))
                .launcher("r", |l| l.run("right")),
        )
        .build()
        .expect("builds");
    let r = estimate(&system, "Pr[<=5](<> left.succeeded)");
    contains(&r, 0.3);
}

#[test]
fn retry_loop_with_the_root_inside_it() {
    // Attempts at t = 0, 1, 2 each succeed with 0.6: 1 - 0.4^3 by t = 2.5.
    let system = System::builder("retry")
        .plp(Plp::achieve("celebrate").runtime(Distribution::constant(0.0)))
        .plp(Plp::achieve("pause").runtime(Distribution::constant(1.0)))
        .graph(
            ControlGraph::builder("g")
                .probabilistic("attempt", |p| p.branch(0.6, "ok").branch(0.4, "again"))
                .launcher("ok", |l| l.run("celebrate"))
                .launcher("again", |l| l.run("pause").then("attempt"))
                .root("attempt"),
        )
        .build()
        .expect("builds");
    let r = estimate(&system, "Pr[<=2.5](<> celebrate.succeeded)");
    contains(&r, 1.0 - 0.4f64.powi(3));
}

#[test]
fn hypothesis_tests_decide_on_both_sides() {
    let system = benchmarks::sequence(10).expect("builds");
    let q = "Pr[<=30](<> node_sequential_00001.done)";
    let options = CheckOptions::default();
    let above = plp::check(&system, &format!("{q} >= 0.95"), &options).expect("checks");
    assert_eq!(above.verdict(), Verdict::Satisfied, "{above}");
    let below = plp::check(&system, &format!("{q} >= 0.999"), &options).expect("checks");
    assert_eq!(below.verdict(), Verdict::Violated, "{below}");
}

#[test]
fn assertion_failure_explains_and_tells_how_to_replay() {
    let system = benchmarks::sequence(10).expect("builds");
    let panic = std::panic::catch_unwind(|| {
        plp::assert_probability!(system, "Pr[<=30](<> node_sequential_00001.done)" >= 0.999);
    })
    .expect_err("the assertion must fail");
    let text = panic.downcast_ref::<String>().cloned().unwrap_or_default();
    assert!(text.contains("assertion failed"), "{text}");
    assert!(text.contains("replay"), "{text}");
    assert!(text.contains("seed 1"), "{text}");
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let system = reference::door_crossing().expect("builds");
    let q = "Pr[<=30](<> cross_door.done)";
    let one = estimate_with(
        &system,
        q,
        Options {
            threads: Some(1),
            ..Options::default()
        },
    );
    let two = estimate_with(
        &system,
        q,
        Options {
            threads: Some(2),
            ..Options::default()
        },
    );
    assert_eq!((one.runs, one.successes), (two.runs, two.successes));
}
