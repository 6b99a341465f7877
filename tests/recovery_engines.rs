//! Recovery end to end: the statistical and symbolic engines on systems
//! with retries, failure edges and fallback nodes, against probabilities
//! computed by hand.

use plp::model::PlpBody;
use plp::prelude::*;

/// `Pr[...]` with a fixed number of runs: (runs where it held, runs).
fn estimate(system: &System, query: &str, runs: u64) -> (u64, u64) {
    let bounded = query.replacen("](", &format!("; {runs}]("), 1);
    let r = plp::check(system, &bounded, &CheckOptions::default())
        .unwrap_or_else(|e| panic!("{e}"))
        .into_statistical()
        .unwrap_or_else(|a| panic!("not estimated: {a}"));
    (r.successes, r.runs)
}

/// Asserts that the estimate lies within 4 standard deviations of `p`.
fn assert_near(system: &System, query: &str, p: f64) {
    let runs = 4000;
    let (k, n) = estimate(system, query, runs);
    let hat = k as f64 / n as f64;
    let sd = (p * (1.0 - p) / n as f64).sqrt().max(1e-9);
    assert!(
        (hat - p).abs() <= 4.0 * sd + 1e-12,
        "{query}: {hat} ({k} of {n}), exact {p}"
    );
}

fn symbolic(system: &System, query: &str) -> bool {
    let answer =
        plp::check(system, query, &CheckOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let holds = answer.verdict().holds();
    holds.unwrap_or_else(|| panic!("`{query}` undecided: {answer}"))
}

fn success_of(system: &System, plp: &str) -> f64 {
    let p = system.plp(plp).expect("PLP");
    match &p.body {
        PlpBody::Achieve(a) => match &a.success {
            Given::Always(d) => d.to_f64(),
            Given::Cases(_) => panic!("conditional"),
        },
        _ => panic!("not achieve"),
    }
}

#[test]
fn fetch_finishes_with_the_probability_computed_by_hand() {
    let system = plp::reference::fetch().unwrap_or_else(|e| panic!("{e}"));
    // navigate succeeds; one of the 1 + retries attempts of grasp
    // succeeds; return_home succeeds. Every run takes at most 16 s.
    let attempts = plp::reference::FETCH_GRASP_RETRIES + 1;
    let by_hand = success_of(&system, "navigate")
        * (1.0 - (1.0 - success_of(&system, "grasp")).powi(attempts))
        * success_of(&system, "return_home");
    assert!((by_hand - 0.89528).abs() < 1e-12, "{by_hand}");
    assert!((by_hand - plp::reference::fetch_done_probability()).abs() < 1e-15);
    assert_near(&system, "Pr[<=100](<> fetch.done)", by_hand);
    // Before 16 s every run that finishes has finished.
    assert_near(&system, "Pr[<=16](<> fetch.done)", by_hand);
    // Three slips in a row: the script stops in `do_grasp`.
    assert_near(
        &system,
        "Pr[<=100](<> do_grasp.stopped)",
        0.95 * 0.2f64.powi(3),
    );
    // The last grasp slipped in the runs where a slip was the last
    // outcome: at the end, after 1 or more slips and no success.
    assert_near(&system, "Pr[<=100](<> grasp.failed_slip)", 0.95 * 0.2);
}

#[test]
fn fetch_holds_the_arm_whenever_it_grasps() {
    let system = plp::reference::fetch().unwrap_or_else(|e| panic!("{e}"));
    assert!(symbolic(&system, "E<> fetch.done"));
    assert!(symbolic(&system, "A[] !grasp.trap_concurrent_0"));
    assert!(symbolic(
        &system,
        "A[] (grasp.main imply hold_arm_steady.running)"
    ));
    // Every grasp, retries included, is judged with the arm held.
    assert!(symbolic(&system, "E<> do_grasp.stopped"));
    assert!(symbolic(
        &system,
        "A[] (grasp.running imply !hold_arm_steady.succeeded)"
    ));
}

/// A fallback over two routes, each succeeding with 0.5; the first may be
/// retried.
fn routes(retry_first: bool) -> System {
    let route = |name: &str| {
        Plp::achieve(name)
            .success(0.5)
            .failure_mode("blocked", 0.5)
            .runtime(Distribution::uniform(1.0, 2.0))
    };
    System::builder("routes")
        .plp(route("via_hall"))
        .plp(route("via_garden"))
        .plp(Plp::achieve("deliver").runtime(Distribution::uniform(1.0, 2.0)))
        .plp(Plp::achieve("call_for_help").runtime(Distribution::uniform(1.0, 2.0)))
        .graph(
            ControlGraph::builder("g")
                .fallback("route", |f| {
                    let f = if retry_first {
                        f.invoke("via_hall", |r| r.retry(1))
                    } else {
                        f.run("via_hall")
                    };
                    f.run("via_garden").then("arrive").on_failure("help")
                })
                .launcher("arrive", |l| l.run("deliver"))
                .launcher("help", |l| l.run("call_for_help")),
        )
        .build()
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_fallback_tries_the_next_run_when_one_fails() {
    let system = routes(false);
    assert_near(&system, "Pr[<=50](<> deliver.succeeded)", 0.75);
    assert_near(&system, "Pr[<=50](<> call_for_help.succeeded)", 0.25);
    // The second route is tried only when the first failed.
    assert_near(&system, "Pr[<=50]([] via_garden.idle)", 0.5);
    assert_near(&system, "Pr[<=50](<> g.done)", 1.0);
    let retried = routes(true);
    assert_near(&retried, "Pr[<=50](<> deliver.succeeded)", 0.875);
    assert_near(&retried, "Pr[<=50](<> call_for_help.succeeded)", 0.125);
    assert!(symbolic(&retried, "A<> g.done"));
    assert!(symbolic(&retried, "E<> call_for_help.succeeded"));
    assert!(!symbolic(
        &retried,
        "E<> deliver.succeeded && call_for_help.succeeded"
    ));
}

#[test]
fn failure_edges_choose_by_failure() {
    // `carry` slips (0.3) or is stuck (0.2); a slip is retried once, then
    // each failure has its own edge.
    let system = System::builder("s")
        .plp(
            Plp::achieve("carry")
                .success(0.5)
                .failure_mode("slip", 0.3)
                .failure_mode("stuck", 0.2)
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(Plp::achieve("regrasp").runtime(Distribution::uniform(1.0, 2.0)))
        .plp(Plp::achieve("unjam").runtime(Distribution::uniform(1.0, 2.0)))
        .plp(Plp::achieve("place").runtime(Distribution::uniform(1.0, 2.0)))
        .graph(
            ControlGraph::builder("g")
                .launcher("work", |l| {
                    l.invoke("carry", |r| {
                        r.retry(1).on_failure_of("slip", "again").on_failure("fix")
                    })
                    .run("place")
                })
                .launcher("again", |l| l.run("regrasp"))
                .launcher("fix", |l| l.run("unjam")),
        )
        .build()
        .unwrap_or_else(|e| panic!("{e}"));
    // Two attempts: success in the first or second; the second's failure
    // decides the edge.
    let success = 0.5 + 0.5 * 0.5;
    assert_near(&system, "Pr[<=50](<> place.succeeded)", success);
    assert_near(&system, "Pr[<=50](<> regrasp.succeeded)", 0.5 * 0.3);
    assert_near(&system, "Pr[<=50](<> unjam.succeeded)", 0.5 * 0.2);
    // The launcher's last run is skipped after a failure edge.
    assert!(!symbolic(
        &system,
        "E<> regrasp.succeeded && place.succeeded"
    ));
}

#[test]
fn a_retry_wait_delays_the_next_attempt() {
    // Each attempt takes exactly 1 s; a failed one is retried after 10 s.
    let system = System::builder("s")
        .plp(
            Plp::achieve("knock")
                .success(0.5)
                .failure_mode("unheard", 0.5)
                .runtime(Distribution::constant(1.0)),
        )
        .graph(
            ControlGraph::builder("g")
                .launcher("door", |l| l.invoke("knock", |r| r.retry(2).retry_wait(10))),
        )
        .build()
        .unwrap_or_else(|e| panic!("{e}"));
    assert_near(&system, "Pr[<=5](<> knock.succeeded)", 0.5);
    assert_near(&system, "Pr[<=15](<> knock.succeeded)", 0.75);
    assert_near(&system, "Pr[<=30](<> knock.succeeded)", 0.875);
    assert_near(&system, "Pr[<=50](<> door.stopped)", 0.125);
    assert!(symbolic(
        &system,
        "E<> door.stopped && knock.failed_unheard"
    ));
    assert!(!symbolic(&system, "E<> door.stopped && knock.succeeded"));
}

#[test]
fn a_conditional_node_branches_on_the_last_outcome() {
    let system = System::builder("s")
        .plp(
            Plp::achieve("grasp")
                .success(0.6)
                .failure_mode("slip", 0.3)
                .failure_mode("miss", 0.1)
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(Plp::achieve("wipe_gripper").runtime(Distribution::uniform(1.0, 2.0)))
        .plp(Plp::achieve("look_again").runtime(Distribution::uniform(1.0, 2.0)))
        .graph(
            ControlGraph::builder("g")
                .launcher("pick", |l| l.invoke("grasp", |r| r.on_failure("why")))
                .conditional("why", |c| {
                    c.branch("grasp.failed_slip", "wipe")
                        .branch("grasp.failed_miss", "look")
                })
                .launcher("wipe", |l| l.run("wipe_gripper"))
                .launcher("look", |l| l.run("look_again")),
        )
        .build()
        .unwrap_or_else(|e| panic!("{e}"));
    assert_near(&system, "Pr[<=50](<> wipe_gripper.succeeded)", 0.3);
    assert_near(&system, "Pr[<=50](<> look_again.succeeded)", 0.1);
    assert!(!symbolic(&system, "E<> why.no_branch"));
}

/// The fallback and outcome-reading systems above, with the macros.
mod with_macros {
    #![allow(missing_docs, dead_code)]

    #[plp::world]
    pub struct Nothing {}

    #[plp::plp(achieve, success = 0.5, failure(blocked = 0.5), runtime = uniform(1.0, 2.0))]
    pub fn via_hall() {}
    #[plp::plp(achieve, success = 0.5, failure(blocked = 0.5), runtime = uniform(1.0, 2.0))]
    pub fn via_garden() {}
    #[plp::plp(achieve, runtime = uniform(1.0, 2.0))]
    pub fn deliver() {}
    #[plp::plp(achieve, runtime = uniform(1.0, 2.0))]
    pub fn call_for_help() {}

    plp::control_graph! {
        pub g {
            fallback route {
                run via_hall retry(1);
                run via_garden;
                then arrive;
                on_failure -> help;
            }
            launcher arrive { run deliver; }
            launcher help { run call_for_help; }
        }
    }

    plp::system! {
        pub fn routes {
            plps: [via_hall, via_garden, deliver, call_for_help],
            graphs: [g],
        }
    }

    #[plp::plp(achieve, success = 0.6, failure(slip = 0.3), failure(miss = 0.1), runtime = uniform(1.0, 2.0))]
    pub fn grasp() {}
    #[plp::plp(achieve, runtime = uniform(1.0, 2.0))]
    pub fn wipe_gripper() {}
    #[plp::plp(achieve, runtime = uniform(1.0, 2.0))]
    pub fn look_again() {}

    plp::control_graph! {
        pub why_graph(name = "g") {
            launcher pick { run grasp on_failure -> why; }
            conditional why {
                if grasp.failed_slip => wipe;
                if grasp.failed_miss => look;
            }
            launcher wipe { run wipe_gripper; }
            launcher look { run look_again; }
        }
    }

    plp::system! {
        pub fn s {
            plps: [grasp, wipe_gripper, look_again],
            graphs: [why_graph],
        }
    }

    // A PLP's condition may read another's outcome too.
    #[plp::plp(maintain, maintained(true), initially_true, success_termination(grasp.succeeded || grasp.failed_miss), runtime = uniform(50.0, 60.0))]
    pub fn watch_grasp() {}

    plp::control_graph! {
        pub watch_graph(name = "g") {
            concurrent both { start pick; start watch; }
            launcher pick { run grasp; }
            launcher watch { run watch_grasp; }
        }
    }

    plp::system! {
        pub fn watching {
            plps: [grasp, watch_grasp],
            graphs: [watch_graph],
        }
    }
}

#[test]
fn the_macros_write_the_same_recovery() {
    let mut macros = with_macros::routes();
    macros.name = "routes".into();
    assert_eq!(macros, routes(true));
    let m = with_macros::s();
    let g = &m.graphs[0];
    let plp::model::NodeKind::Conditional { branches } = &g.nodes[1].kind else {
        panic!("{g:?}")
    };
    assert_eq!(branches[0].condition.to_string(), "grasp.failed_slip");
    assert_near(&m, "Pr[<=50](<> wipe_gripper.succeeded)", 0.3);
}

#[test]
fn a_plp_condition_reads_another_plps_outcome() {
    let m = with_macros::watching();
    let p = m.plp("watch_grasp").expect("PLP");
    let plp::model::PlpBody::Maintain(body) = &p.body else {
        panic!("{p:?}")
    };
    assert_eq!(
        body.success_termination[0],
        plp::model::Termination::When(
            "grasp.succeeded || grasp.failed_miss"
                .parse()
                .expect("expr")
        )
    );
    // `watch_grasp` ends with `grasp` when it succeeds or misses, else at
    // its runtime (50 to 60).
    assert_near(&m, "Pr[<=10](<> watch_grasp.succeeded)", 0.7);
    assert_near(&m, "Pr[<=70](<> watch_grasp.succeeded)", 1.0);
}

#[test]
fn recovery_survives_the_json_model() {
    for system in [
        plp::reference::fetch().unwrap_or_else(|e| panic!("{e}")),
        routes(true),
    ] {
        let text = serde_json::to_string(&system).unwrap_or_default();
        let back: System = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(back, system);
    }
    // A system without recovery writes none of its fields.
    let door = plp::reference::door_crossing().unwrap_or_else(|e| panic!("{e}"));
    let text = serde_json::to_string(&door).unwrap_or_default();
    assert!(
        !text.contains("recovery") && !text.contains("retry"),
        "{text}"
    );
}
