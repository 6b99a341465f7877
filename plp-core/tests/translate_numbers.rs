//! Translation of numbers: the time scale, scaled reals, exact rates, and
//! diagnostics for numbers UPPAAL cannot hold.

#![allow(clippy::unwrap_used)]

mod common;
use common::*;
use plp_core::prelude::*;
use plp_core::translate::{TranslateOptions, translate};

fn one_plp(runtime: Distribution) -> SystemBuilder {
    System::builder("s")
        .plp(Plp::achieve("p").runtime(runtime))
        .graph(run_graph("p"))
}

#[test]
fn time_scale_comes_from_the_finest_time_literal() {
    let t = tr(one_plp(Distribution::uniform(4.2, 5.0)));
    assert_eq!(t.scales.time, 10);
    assert_eq!(loc(&t.network, "p", "main"), "main:N:p_t <= 50");
    assert_eq!(
        the_edge(&t.network, "p", "main", "main_done"),
        "main -> main_done [p_t >= 42]"
    );

    let t = tr(one_plp(Distribution::constant(25.01)));
    assert_eq!(t.scales.time, 100);
    assert_eq!(loc(&t.network, "p", "main"), "main:N:p_t <= 2501");
    assert_eq!(
        the_edge(&t.network, "p", "main", "main_done"),
        "main -> main_done [p_t >= 2501]"
    );

    // Whole numbers only: one tick per time unit.
    let t = tr(one_plp(Distribution::uniform(2.0, 5.0)));
    assert_eq!(t.scales.time, 1);
}

#[test]
fn node_waits_and_query_times_take_part_in_the_time_scale() {
    let t = tr(System::builder("s")
        .plp(Plp::achieve("p").runtime(Distribution::uniform(1.0, 2.0)))
        .graph(ControlGraph::builder("g").launcher("l", |l| l.invoke("p", |r| r.wait(0.25)))));
    assert_eq!(t.scales.time, 100);
    assert_eq!(loc(&t.network, "l", "delay_0"), "delay_0:N:l_t <= 25");

    let system = one_plp(Distribution::uniform(1.0, 2.0)).build().unwrap();
    let options = TranslateOptions {
        query_times: vec!["2.5".parse().unwrap()],
        ..TranslateOptions::default()
    };
    let t = plp_core::translate::translate_with(&system, &options).unwrap();
    assert_eq!(t.scales.time, 10);
    assert_eq!(t.ticks("2.5".parse().unwrap()), Some(25));
    assert_eq!(loc(&t.network, "p", "main"), "main:N:p_t <= 20");
}

#[test]
fn exponential_rates_are_exact_fractions_per_tick() {
    // 0.5 per time unit at 10 ticks per unit: 1/20 per tick.
    let t = tr(System::builder("s")
        .plp(Plp::achieve("p").runtime(Distribution::exponential(0.5)))
        .plp(Plp::achieve("q").runtime(Distribution::uniform(0.1, 1.0)))
        .graph(ControlGraph::builder("g").launcher("l", |l| l.run("p").run("q"))));
    assert_eq!(t.scales.time, 10);
    assert_eq!(loc(&t.network, "p", "main"), "main:N:rate=1:20");
    // An exponential location is left without a guard.
    assert_eq!(
        the_edge(&t.network, "p", "main", "main_done"),
        "main -> main_done"
    );
}

fn battery_system() -> SystemBuilder {
    System::builder("s")
        .real_var("battery", 0.0..=100.0, 0.5, 80.5)
        .int_var("n", 0..=10, 0)
        .plp(
            Plp::achieve("p")
                .precondition("battery > 20.25")
                .goal("battery = battery - 2 * 1.5")
                .side_effect("n = 3")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(run_graph("p"))
}

#[test]
fn reals_are_scaled_integers() {
    let t = tr(battery_system());
    // 20.25 is the finest real literal: 100 units per real unit.
    assert_eq!(t.scales.value, 100);
    assert_eq!(decl(&t.network, "battery"), "int[0,10000] battery = 8050;");
    assert_eq!(
        the_edge(&t.network, "p", "start", "trap_precondition"),
        "start -> trap_precondition [battery <= 2025] {p_status = 4}"
    );
    // int * real: the int is not scaled, the product is a real.
    assert_eq!(
        the_edge(&t.network, "p", "main_done", "end"),
        "main_done -> end {battery = battery - 300, n = 3, p_status = 2}"
    );
}

#[test]
fn real_products_and_int_promotion() {
    let t = tr(System::builder("s")
        .real_var("a", 0.0..=10.0, 0.1, 1.0)
        .real_var("b", 0.0..=10.0, 0.1, 2.0)
        .int_var("k", 0..=10, 2)
        .plp(
            Plp::achieve("p")
                .precondition("a * b > k && a + k < 9.5")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(run_graph("p")));
    assert_eq!(t.scales.value, 10);
    assert_eq!(decl(&t.network, "a"), "int[0,100] a = 10;");
    // real * real is divided by the scale once; an int meeting a real is multiplied by it.
    assert_eq!(
        the_edge(&t.network, "p", "start", "trap_precondition"),
        "start -> trap_precondition [a * b / 10 <= k * 10 || a + k * 10 >= 95] {p_status = 4}"
    );
}

#[test]
fn real_literals_in_conditional_probabilities_set_the_value_scale() {
    // 50.25 appears only in the conditions of the success probability.
    let t = tr(System::builder("s")
        .real_var("battery", 0.0..=100.0, 0.5, 80.0)
        .plp(
            Plp::achieve("p")
                .success_given("battery > 50.25", 0.9)
                .success_given("battery <= 50.25", 0.5)
                .runtime_given("battery > 10.125", Distribution::uniform(1.0, 2.0))
                .runtime(Distribution::uniform(2.0, 3.0)),
        )
        .graph(run_graph("p")));
    assert_eq!(t.scales.value, 1000);
    assert_eq!(
        decl(&t.network, "battery"),
        "int[0,100000] battery = 80000;"
    );
    assert_eq!(loc(&t.network, "p", "main"), "main:N:p_t <= 2");
    let from_start = edges_from(&t.network, "p", "start");
    assert!(
        from_start
            .iter()
            .any(|e| e.starts_with("start -> _bp0 [battery > 50250]")),
        "{from_start:?}"
    );
    assert_eq!(
        the_edge(&t.network, "p", "main_setup", "main"),
        "main_setup -> main [battery > 10125]"
    );
}

#[test]
fn real_literals_in_observe_and_detect_failure_terminations_set_the_value_scale() {
    let t = tr(System::builder("s")
        .real_var("battery", 0.0..=100.0, 1.0, 80.0)
        .bool_var("seen", false)
        .plp(
            Plp::observe("o")
                .output("seen")
                .failure_termination("battery < 5.5")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(
            Plp::detect("d")
                .condition("seen")
                .failure_termination("battery < 2.25"),
        )
        .graph(ControlGraph::builder("g").launcher("l", |l| l.run("o").run("d"))));
    assert_eq!(t.scales.value, 100);
    let judged: Vec<String> = edges_from(&t.network, "d", "check")
        .into_iter()
        .filter(|e| e.starts_with("check -> trap_failure_termination"))
        .collect();
    assert_eq!(
        judged,
        [
            "check -> trap_failure_termination [battery < 225] settle! {d_status = 8}",
            "check -> trap_failure_termination [battery < 225] settle? {d_status = 8}",
        ]
    );
}

#[test]
fn a_time_finer_than_a_nanosecond_is_reported() {
    let system = one_plp(Distribution::Uniform {
        lo: "1.0000000001".parse().unwrap(),
        hi: Decimal::from_int(2),
    })
    .build()
    .unwrap();
    let err = translate(&system).unwrap_err();
    assert!(
        err.iter()
            .any(|d| d.code == Code::InexactNumber && d.message.contains("finer than 10^-9")),
        "{err}"
    );
}

#[test]
fn numbers_beyond_32_bits_are_reported() {
    let system = System::builder("s")
        .int_var("big", 0..=5_000_000_000, 0)
        .plp(
            Plp::achieve("p")
                .goal("big = 1")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(run_graph("p"))
        .build()
        .unwrap();
    let err = translate(&system).unwrap_err();
    assert!(
        err.iter()
            .any(|d| d.code == Code::InexactNumber && d.message.contains("32-bit")),
        "{err}"
    );

    // A real whose scaled range overflows.
    let system = System::builder("s")
        .real_var("r", "0"..="1000", "0.0000001", "0")
        .plp(
            Plp::achieve("p")
                .goal("r = 1")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(run_graph("p"))
        .build()
        .unwrap();
    let err = translate(&system).unwrap_err();
    assert!(
        err.iter()
            .any(|d| d.code == Code::InexactNumber && d.message.contains("32-bit")),
        "{err}"
    );
}
