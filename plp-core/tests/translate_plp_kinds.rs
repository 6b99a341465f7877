//! Translation of the four PLP kinds: locations, invariants, guards, syncs,
//! updates and exact branch weights, held to the module docs of
//! `plp_core::translate`.

#![allow(clippy::unwrap_used)]

mod common;
use common::*;
use plp_core::prelude::*;
use plp_core::translate::{RuntimeEncoding, TranslateOptions};

/// The status of `plp` after it failed with `failure`: 3 + the failure's
/// position among the PLP's failures.
fn failed_status(system: &System, plp: &str, failure: &str) -> i64 {
    let p = system.plp(plp).expect("the PLP");
    let code = p.failures().code(failure).expect("the failure");
    plp_core::translate::status::failed(code)
}

// ---------------------------------------------------------------- achieve

#[test]
fn achieve_preconditions_weights_goal_and_side_effects() {
    let t = tr(System::builder("s")
        .bool_var("door_open", false)
        .int_var("x", 0..=5, 0)
        .plp(
            Plp::achieve("p")
                .precondition("x > 1 && !door_open")
                .goal("door_open = true")
                .success(0.7)
                .failure_mode("stuck", 0.2)
                .side_effect("if (door_open) { x = 1 }")
                .runtime(Distribution::uniform(2.0, 5.0))
                .failure_runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(run_graph("p")));
    let net = &t.network;
    assert_eq!(
        locations(net, "p"),
        [
            "wait:N",
            "start:C",
            "main_done:C",
            "end:C",
            "trap_precondition:N",
            "main:N:p_t <= 5",
            "trap_failure_stuck:N",
            "failure_stuck:N:p_t <= 2",
            "trap_failure_general:N",
            "failure_general:N:p_t <= 2",
        ]
    );
    assert_eq!(
        edges(net, "p"),
        [
            "wait -> start start_p?",
            // The negated precondition, in negation normal form.
            "start -> trap_precondition [x <= 1 || door_open] {p_status = 5}",
            "main -> main_done [p_t >= 2]",
            "failure_stuck -> trap_failure_stuck [p_t >= 1] {p_status = 3}",
            "failure_general -> trap_failure_general [p_t >= 1] {p_status = 4}",
            "start -> _bp0 [x > 1 && !door_open] {p_status = 1}",
            // 0.7 : 0.2 : remainder 0.1.
            "_bp0 -> main {p_t = 0} w=7",
            "_bp0 -> failure_stuck {p_t = 0} w=2",
            "_bp0 -> failure_general {p_t = 0} w=1",
            // Goal, then side effects (conditional: `x = c ? v : x`), status 2.
            "main_done -> end {door_open = true, x = door_open ? 1 : x, p_status = 2}",
            "end -> wait done_p!",
        ]
    );
    let p = aut(net, "p");
    assert_eq!(p.initial(), p.location_by_name("wait"));
    // No watched condition: no `changed` channel at all.
    assert!(net.channel("changed").is_none());
}

fn weights_system() -> SystemBuilder {
    System::builder("s")
        .plp(
            Plp::achieve("p")
                .success(0.999)
                .failure_mode("a", 0.001)
                .runtime(Distribution::uniform(2.0, 5.0)),
        )
        .plp(
            Plp::achieve("q")
                .success(0.8)
                .failure_mode("a", 0.15)
                .general_failure(0.05)
                .runtime(Distribution::constant(3.0)),
        )
        .plp(
            Plp::achieve("r")
                .success(0.5)
                .failure_mode("a", 0.5)
                .runtime(Distribution::constant(3.0)),
        )
        .graph(ControlGraph::builder("g").launcher("l", |l| l.run("p").run("q").run("r")))
}

#[test]
fn achieve_weights_are_exact() {
    let t = tr(weights_system());
    let net = &t.network;
    // 0.999 / 0.001, no remainder: no general failure location.
    assert_eq!(
        branch_of(net, "p", "start"),
        [
            "_bp0 -> main {p_t = 0} w=999",
            "_bp0 -> failure_a {p_t = 0} w=1"
        ]
    );
    assert!(!has_loc(net, "p", "failure_general"));
    // An explicit general failure.
    assert_eq!(
        branch_of(net, "q", "start"),
        [
            "_bp0 -> main {q_t = 0} w=80",
            "_bp0 -> failure_a {q_t = 0} w=15",
            "_bp0 -> failure_general {q_t = 0} w=5",
        ]
    );
    assert_eq!(
        loc(net, "q", "failure_general"),
        "failure_general:N:q_t <= 3"
    );
    assert_eq!(
        the_edge(net, "q", "failure_general", "trap_failure_general"),
        "failure_general -> trap_failure_general [q_t >= 3] {q_status = 4}"
    );
    // Weights are reduced to the precision of the most precise literal: 5:5.
    assert_eq!(
        branch_of(net, "r", "start"),
        [
            "_bp0 -> main {r_t = 0} w=5",
            "_bp0 -> failure_a {r_t = 0} w=5"
        ]
    );
}

#[test]
fn achieve_success_one_has_no_branchpoint() {
    let t = tr(System::builder("s")
        .plp(Plp::achieve("p").runtime(Distribution::uniform(2.0, 5.0)))
        .graph(run_graph("p")));
    assert_eq!(
        edges(&t.network, "p"),
        [
            "wait -> start start_p?",
            "main -> main_done [p_t >= 2]",
            "start -> main {p_status = 1, p_t = 0}",
            "main_done -> end {p_status = 2}",
            "end -> wait done_p!",
        ]
    );
    assert!(aut(&t.network, "p").branchpoints().is_empty());
}

#[test]
fn achieve_conditional_probabilities_first_match() {
    let t = tr(System::builder("s")
        .bool_var("wet", false)
        .plp(
            Plp::achieve("p")
                .success_given("wet", 0.5)
                .success_given("!wet", 0.9)
                .failure_mode_with("slip", |m| {
                    m.probability_given("wet", 0.5)
                        .probability_given("!wet", 0.1)
                })
                .runtime(Distribution::uniform(2.0, 5.0)),
        )
        .graph(run_graph("p")));
    assert_eq!(
        edges(&t.network, "p"),
        [
            "wait -> start start_p?",
            "main -> main_done [p_t >= 2]",
            "failure_slip -> trap_failure_slip [p_t >= 2] {p_status = 3}",
            "start -> _bp0 [wet] {p_status = 1}",
            "_bp0 -> main {p_t = 0} w=5",
            "_bp0 -> failure_slip {p_t = 0} w=5",
            // The second case holds only when the first does not.
            "start -> _bp1 [!wet && !wet] {p_status = 1}",
            "_bp1 -> main {p_t = 0} w=9",
            "_bp1 -> failure_slip {p_t = 0} w=1",
            "start -> trap_no_condition [!wet && wet] {p_status = 6}",
            "main_done -> end {p_status = 2}",
            "end -> wait done_p!",
        ]
    );
    assert_eq!(
        loc(&t.network, "p", "trap_no_condition"),
        "trap_no_condition:N"
    );
}

#[test]
fn achieve_mismatched_conditional_failure_mode_is_an_error() {
    let err = tr_err(
        System::builder("s")
            .bool_var("wet", false)
            .bool_var("dry", false)
            .plp(
                Plp::achieve("p")
                    .success_given("wet", 0.5)
                    .failure_mode_with("slip", |m| m.probability_given("dry", 0.5))
                    .runtime(Distribution::uniform(2.0, 5.0)),
            )
            .graph(run_graph("p")),
    );
    assert!(
        err.iter().any(|d| d.code == Code::ConditionMismatch),
        "{err}"
    );
}

#[test]
fn runtime_uniform_constant_exponential() {
    let t = tr(System::builder("s")
        .plp(Plp::achieve("u").runtime(Distribution::uniform(0.0, 5.0)))
        .plp(Plp::achieve("c").runtime(Distribution::constant(3.0)))
        .plp(Plp::achieve("e").runtime(Distribution::exponential(0.25)))
        .graph(ControlGraph::builder("g").launcher("l", |l| l.run("u").run("c").run("e"))));
    let net = &t.network;
    assert_eq!(t.scales.time, 1);
    // uniform(0, 5): invariant t <= 5, no lower bound needed.
    assert_eq!(loc(net, "u", "main"), "main:N:u_t <= 5");
    assert_eq!(the_edge(net, "u", "main", "main_done"), "main -> main_done");
    assert_eq!(loc(net, "c", "main"), "main:N:c_t <= 3");
    assert_eq!(
        the_edge(net, "c", "main", "main_done"),
        "main -> main_done [c_t >= 3]"
    );
    // exponential(0.25) per unit at 1 tick per unit: rate 1:4, unbounded.
    assert_eq!(loc(net, "e", "main"), "main:N:rate=1:4");
    assert_eq!(the_edge(net, "e", "main", "main_done"), "main -> main_done");
}

#[test]
fn runtime_normal_exact_samples_a_double() {
    let t = tr(System::builder("s")
        .plp(Plp::achieve("p").runtime(Distribution::normal(10.0, 2.0)))
        .graph(run_graph("p")));
    let net = &t.network;
    assert_eq!(decl(net, "p_d"), "double p_d = 0.0;");
    assert!(net.uses_doubles());
    assert_eq!(loc(net, "p", "main"), "main:N:p_t <= p_d");
    assert_eq!(
        the_edge(net, "p", "start", "main"),
        "start -> main {p_status = 1, p_t = 0, p_d = random_normal(10.0, 2.0), p_d = p_d < 0.0 ? 0.0 : p_d}"
    );
    assert_eq!(
        the_edge(net, "p", "main", "main_done"),
        "main -> main_done [p_t >= p_d]"
    );
}

#[test]
fn runtime_normal_discretised_into_weighted_windows() {
    let t = tr_with(
        System::builder("s")
            .plp(Plp::achieve("p").runtime(Distribution::normal(10.0, 2.0)))
            .graph(run_graph("p")),
        &TranslateOptions {
            runtime: RuntimeEncoding::Discretised { windows: 5 },
            ..TranslateOptions::default()
        },
    );
    let net = &t.network;
    assert!(!net.uses_doubles());
    assert_eq!(
        locations(net, "p"),
        [
            "wait:N",
            "start:C",
            "main_done:C",
            "end:C",
            "main:N:p_t <= 7",
            "main_1:N:p_t <= 9",
            "main_2:N:p_t <= 12",
            "main_3:N:p_t <= 14",
            "main_4:N:p_t <= 16",
            "main_setup:C",
        ]
    );
    assert_eq!(
        the_edge(net, "p", "start", "main_setup"),
        "start -> main_setup {p_status = 1, p_t = 0}"
    );
    let branches = branch_of(net, "p", "main_setup");
    assert_eq!(
        branches,
        [
            "_bp0 -> main w=36094",
            "_bp0 -> main_1 w=239641",
            "_bp0 -> main_2 w=448531",
            "_bp0 -> main_3 w=239641",
            "_bp0 -> main_4 w=36094",
        ]
    );
    // Symmetric windows between the 0.15 % and 99.85 % quantiles (4.06 .. 15.94).
    assert_eq!(
        the_edge(net, "p", "main", "main_done"),
        "main -> main_done [p_t >= 4]"
    );
    assert_eq!(
        the_edge(net, "p", "main_4", "main_done"),
        "main_4 -> main_done [p_t >= 13]"
    );
}

#[test]
fn conditional_runtimes_one_timed_location_per_case() {
    let t = tr(System::builder("s")
        .bool_var("wet", false)
        .plp(
            Plp::achieve("p")
                .runtime_given("wet", Distribution::uniform(2.0, 5.0))
                .runtime_given("!wet", Distribution::exponential(0.5)),
        )
        .graph(run_graph("p")));
    assert_eq!(
        locations(&t.network, "p"),
        [
            "wait:N",
            "start:C",
            "main_done:C",
            "end:C",
            "main:N:p_t <= 5",
            "main_1:N:rate=1:2",
            "main_setup:C",
            "trap_no_runtime:N",
        ]
    );
    assert_eq!(
        edges(&t.network, "p"),
        [
            "wait -> start start_p?",
            "main_setup -> main [wet]",
            "main_setup -> main_1 [!wet && !wet]",
            "main_setup -> trap_no_runtime [!wet && wet] {p_status = 7}",
            "main -> main_done [p_t >= 2]",
            "main_1 -> main_done",
            "start -> main_setup {p_status = 1, p_t = 0}",
            "main_done -> end {p_status = 2}",
            "end -> wait done_p!",
        ]
    );
}

#[test]
fn conditional_runtime_with_fallback_has_no_trap_no_runtime() {
    let t = tr(System::builder("s")
        .bool_var("wet", false)
        .plp(
            Plp::achieve("p")
                .runtime_given("wet", Distribution::uniform(2.0, 5.0))
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(run_graph("p")));
    let from_setup = edges_from(&t.network, "p", "main_setup");
    assert_eq!(from_setup[0], "main_setup -> main [wet]");
    assert_eq!(from_setup[1], "main_setup -> main_1 [!wet]");
    assert!(
        !has_loc(&t.network, "p", "trap_no_runtime")
            || from_setup
                .iter()
                .all(|e| !e.contains("trap_no_runtime [true]")),
        "{from_setup:?}"
    );
}

fn terminations() -> SystemBuilder {
    System::builder("s")
        .bool_var("stop", false)
        .bool_var("abort", false)
        .int_var("x", 0..=5, 0)
        .plp(
            Plp::achieve("p")
                .success_termination("stop")
                .failure_termination("abort")
                .goal("x = 1")
                .repeat_while("x < 2")
                .runtime(Distribution::uniform(2.0, 5.0)),
        )
        .plp(
            Plp::achieve("w")
                .goal("abort = true")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(ControlGraph::builder("g").launcher("l", |l| l.run("p").run("w")))
}

#[test]
fn achieve_terminations_checked_on_entry_and_on_change_and_repeat() {
    let t = tr(terminations());
    let net = &t.network;
    assert_eq!(
        edges(net, "p"),
        [
            "wait -> start start_p?",
            "main -> main_done [p_t >= 2]",
            // Judged once the instant has settled, together with every
            // other run waiting to be judged: each edge once as the sender
            // of `settle!`, once as a receiver.
            "check -> trap_failure_termination [abort] settle! {p_status = 8}",
            "check -> main_done [stop] settle!",
            "check -> main [!abort && !stop] settle! {p_t = 0}",
            "check -> trap_failure_termination [abort] settle? {p_status = 8}",
            "check -> main_done [stop] settle?",
            "check -> main [!abort && !stop] settle? {p_t = 0}",
            // A change that may matter: judged again once the instant settles.
            "main -> main_recheck [abort || stop] changed?",
            "main_recheck -> trap_failure_termination [abort] settle! {p_status = 8}",
            "main_recheck -> main_done [stop] settle!",
            "main_recheck -> main [!abort && !stop] settle!",
            "main_recheck -> trap_failure_termination [abort] settle? {p_status = 8}",
            "main_recheck -> main_done [stop] settle?",
            "main_recheck -> main [!abort && !stop] settle?",
            "start -> check {p_status = 1}",
            "main_done -> end {x = 1, p_status = 2}",
            // repeat: again under the condition, done only otherwise.
            "end -> start [x < 2]",
            "end -> wait [x >= 2] done_p!",
        ]
    );
    assert_eq!(loc(net, "p", "check"), "check:U");
    assert_eq!(loc(net, "p", "main_recheck"), "main_recheck:U");
    // `w` writes `abort`, read by p's watcher: a committed notification follows.
    assert_eq!(
        edges(net, "w"),
        [
            "wait -> start start_w?",
            "main -> main_done [w_t >= 1]",
            "start -> main {w_status = 1, w_t = 0}",
            "main_done -> notify_0 {abort = true, w_status = 2}",
            "notify_0 -> end changed!",
            "end -> wait done_w!",
        ]
    );
    assert_eq!(loc(net, "w", "notify_0"), "notify_0:C");
    assert_eq!(assert_notifies(net), 1);
}

#[test]
fn achieve_repeat_restarts_without_reporting_done() {
    let t = tr(terminations());
    let mut run = Run::new(&t.network);
    run.settle(); // the launcher starts p
    assert_eq!(run.loc("p"), "main");
    // p finishes with x = 1; x < 2 still holds: p runs again, no done_p!.
    run.step("p", "main_done").settle();
    assert_eq!(run.loc("p"), "main");
    assert_eq!(run.var("x"), 1);
    assert_eq!(run.var("p_status"), 1);
    assert_eq!(run.loc("l"), "running_0");
}

fn concurrency() -> SystemBuilder {
    System::builder("s")
        .int_var("x", 0..=5, 0)
        .resource("arm")
        .plp(
            Plp::achieve("p")
                .concurrency_condition("x < 3")
                .parallel_with("q")
                .mutex_with("r")
                .requires_exclusive("arm")
                .runtime(Distribution::uniform(2.0, 5.0)),
        )
        .plp(Plp::achieve("q").runtime(Distribution::uniform(1.0, 2.0)))
        .plp(
            Plp::achieve("r")
                .requires_exclusive("arm")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(ControlGraph::builder("g").launcher("l", |l| l.run("p").run("q").run("r")))
}

#[test]
fn concurrency_conditions_modules_and_resources() {
    let t = tr(concurrency());
    let net = &t.network;
    assert_eq!(decl(net, "arm_used"), "int[0,2] arm_used = 0;");
    assert_eq!(
        locations(net, "p")[..10],
        [
            "wait:N",
            "start:C",
            "main_done:C",
            "end:C",
            "trap_concurrent_0:N",
            "trap_concurrent_1:N",
            "trap_concurrent_2:N",
            "trap_resource_0:N",
            "main:N:p_t <= 5",
            "check:U",
        ]
    );
    assert_eq!(
        edges(net, "p"),
        [
            "wait -> start start_p?",
            "main -> main_done [p_t >= 2]",
            "check -> notify_0 [x >= 3] settle! {arm_used = arm_used + -1, p_status = 8, arm_fresh = arm_fresh + -1}",
            "notify_0 -> trap_concurrent_0 changed!",
            "check -> notify_1 [q_status != 1] settle! {arm_used = arm_used + -1, p_status = 9, arm_fresh = arm_fresh + -1}",
            "notify_1 -> trap_concurrent_1 changed!",
            "check -> notify_2 [r_status == 1] settle! {arm_used = arm_used + -1, p_status = 10, arm_fresh = arm_fresh + -1}",
            "notify_2 -> trap_concurrent_2 changed!",
            "check -> notify_3 [arm_fresh > 1] settle! {arm_used = arm_used + -1, p_status = 11, arm_fresh = arm_fresh + -1}",
            "notify_3 -> trap_resource_0 changed!",
            "check -> main [x < 3 && q_status == 1 && r_status != 1 && arm_fresh <= 1] settle! {p_t = 0, arm_fresh = arm_fresh + -1}",
            "check -> notify_4 [x >= 3] settle? {arm_used = arm_used + -1, p_status = 8, arm_fresh = arm_fresh + -1}",
            "notify_4 -> trap_concurrent_0 changed!",
            "check -> notify_5 [q_status != 1] settle? {arm_used = arm_used + -1, p_status = 9, arm_fresh = arm_fresh + -1}",
            "notify_5 -> trap_concurrent_1 changed!",
            "check -> notify_6 [r_status == 1] settle? {arm_used = arm_used + -1, p_status = 10, arm_fresh = arm_fresh + -1}",
            "notify_6 -> trap_concurrent_2 changed!",
            "check -> notify_7 [arm_fresh > 1] settle? {arm_used = arm_used + -1, p_status = 11, arm_fresh = arm_fresh + -1}",
            "notify_7 -> trap_resource_0 changed!",
            "check -> main [x < 3 && q_status == 1 && r_status != 1 && arm_fresh <= 1] settle? {p_t = 0, arm_fresh = arm_fresh + -1}",
            "main -> main_recheck [x >= 3 || q_status != 1 || r_status == 1 || arm_used > 1] changed?",
            "main_recheck -> notify_8 [x >= 3] settle! {arm_used = arm_used + -1, p_status = 8}",
            "notify_8 -> trap_concurrent_0 changed!",
            "main_recheck -> notify_9 [q_status != 1] settle! {arm_used = arm_used + -1, p_status = 9}",
            "notify_9 -> trap_concurrent_1 changed!",
            "main_recheck -> notify_10 [r_status == 1] settle! {arm_used = arm_used + -1, p_status = 10}",
            "notify_10 -> trap_concurrent_2 changed!",
            "main_recheck -> notify_11 [arm_used > 1] settle! {arm_used = arm_used + -1, p_status = 11}",
            "notify_11 -> trap_resource_0 changed!",
            "main_recheck -> main [x < 3 && q_status == 1 && r_status != 1 && arm_used <= 1] settle!",
            "main_recheck -> notify_12 [x >= 3] settle? {arm_used = arm_used + -1, p_status = 8}",
            "notify_12 -> trap_concurrent_0 changed!",
            "main_recheck -> notify_13 [q_status != 1] settle? {arm_used = arm_used + -1, p_status = 9}",
            "notify_13 -> trap_concurrent_1 changed!",
            "main_recheck -> notify_14 [r_status == 1] settle? {arm_used = arm_used + -1, p_status = 10}",
            "notify_14 -> trap_concurrent_2 changed!",
            "main_recheck -> notify_15 [arm_used > 1] settle? {arm_used = arm_used + -1, p_status = 11}",
            "notify_15 -> trap_resource_0 changed!",
            "main_recheck -> main [x < 3 && q_status == 1 && r_status != 1 && arm_used <= 1] settle?",
            "start -> notify_16 {p_status = 1, arm_used = arm_used + 1, arm_fresh = arm_fresh + 1}",
            "notify_16 -> check changed!",
            "main_done -> notify_17 {arm_used = arm_used + -1, p_status = 2}",
            "notify_17 -> end changed!",
            "end -> wait done_p!",
        ]
    );
    // q's status is watched (p runs in parallel with it): its writes notify.
    assert_eq!(
        edges(net, "q"),
        [
            "wait -> start start_q?",
            "main -> main_done [q_t >= 1]",
            "start -> notify_0 {q_status = 1, q_t = 0}",
            "notify_0 -> main changed!",
            "main_done -> notify_1 {q_status = 2}",
            "notify_1 -> end changed!",
            "end -> wait done_q!",
        ]
    );
    assert_eq!(
        edges(net, "r"),
        [
            "wait -> start start_r?",
            "main -> main_done [r_t >= 1]",
            "check -> notify_0 [arm_fresh > 1] settle! {arm_used = arm_used + -1, r_status = 8, arm_fresh = arm_fresh + -1}",
            "notify_0 -> trap_resource_0 changed!",
            "check -> main [arm_fresh <= 1] settle! {r_t = 0, arm_fresh = arm_fresh + -1}",
            "check -> notify_1 [arm_fresh > 1] settle? {arm_used = arm_used + -1, r_status = 8, arm_fresh = arm_fresh + -1}",
            "notify_1 -> trap_resource_0 changed!",
            "check -> main [arm_fresh <= 1] settle? {r_t = 0, arm_fresh = arm_fresh + -1}",
            "main -> main_recheck [arm_used > 1] changed?",
            "main_recheck -> notify_2 [arm_used > 1] settle! {arm_used = arm_used + -1, r_status = 8}",
            "notify_2 -> trap_resource_0 changed!",
            "main_recheck -> main [arm_used <= 1] settle!",
            "main_recheck -> notify_3 [arm_used > 1] settle? {arm_used = arm_used + -1, r_status = 8}",
            "notify_3 -> trap_resource_0 changed!",
            "main_recheck -> main [arm_used <= 1] settle?",
            "start -> notify_4 {r_status = 1, arm_used = arm_used + 1, arm_fresh = arm_fresh + 1}",
            "notify_4 -> check changed!",
            "main_done -> notify_5 {arm_used = arm_used + -1, r_status = 2}",
            "notify_5 -> end changed!",
            "end -> wait done_r!",
        ]
    );
    assert!(assert_notifies(net) >= 10);
}

#[test]
fn complete_mutex_counts_running_plps() {
    let t = tr(System::builder("s")
        .plp(
            Plp::achieve("p")
                .complete_mutex()
                .runtime(Distribution::uniform(2.0, 5.0)),
        )
        .plp(Plp::achieve("q").runtime(Distribution::uniform(1.0, 2.0)))
        .graph(ControlGraph::builder("g").launcher("l", |l| l.run("p").run("q"))));
    let net = &t.network;
    assert_eq!(decl(net, "plps_running"), "int[0,2] plps_running = 0;");
    assert_eq!(
        edges(net, "p"),
        [
            "wait -> start start_p?",
            "main -> main_done [p_t >= 2]",
            "check -> notify_0 [plps_running > 1] settle! {plps_running = plps_running + -1, p_status = 8}",
            "notify_0 -> trap_concurrent_0 changed!",
            "check -> main [plps_running <= 1] settle! {p_t = 0}",
            "check -> notify_1 [plps_running > 1] settle? {plps_running = plps_running + -1, p_status = 8}",
            "notify_1 -> trap_concurrent_0 changed!",
            "check -> main [plps_running <= 1] settle? {p_t = 0}",
            "main -> main_recheck [plps_running > 1] changed?",
            "main_recheck -> notify_2 [plps_running > 1] settle! {plps_running = plps_running + -1, p_status = 8}",
            "notify_2 -> trap_concurrent_0 changed!",
            "main_recheck -> main [plps_running <= 1] settle!",
            "main_recheck -> notify_3 [plps_running > 1] settle? {plps_running = plps_running + -1, p_status = 8}",
            "notify_3 -> trap_concurrent_0 changed!",
            "main_recheck -> main [plps_running <= 1] settle?",
            "start -> notify_4 {p_status = 1, plps_running = plps_running + 1}",
            "notify_4 -> check changed!",
            "main_done -> notify_5 {plps_running = plps_running + -1, p_status = 2}",
            "notify_5 -> end changed!",
            "end -> wait done_p!",
        ]
    );
    // Every PLP counts, so q's start notifies p.
    assert_eq!(
        the_edge(net, "q", "start", "notify_0"),
        "start -> notify_0 {q_status = 1, plps_running = plps_running + 1, q_t = 0}"
    );
    assert_notifies(net);
}

/// Two PLPs that need the same exclusive resource, started together or,
/// with a `later` wait, `r` a while after `p`.
fn arm_conflict_after(later: Option<f64>) -> SystemBuilder {
    System::builder("s")
        .resource("arm")
        .plp(
            Plp::achieve("p")
                .requires_exclusive("arm")
                .runtime(Distribution::uniform(2.0, 5.0)),
        )
        .plp(
            Plp::achieve("r")
                .requires_exclusive("arm")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(
            ControlGraph::builder("g")
                .concurrent("both", |c| c.targets(["lp", "lr"]))
                .launcher("lp", |l| l.run("p"))
                .launcher("lr", |l| match later {
                    Some(w) => l.invoke("r", |r| r.wait(w)),
                    None => l.run("r"),
                })
                .root("both"),
        )
}

fn arm_conflict() -> SystemBuilder {
    arm_conflict_after(Some(1.0))
}

/// Runs the conflict: p starts and runs, then r starts and takes the arm.
fn run_arm_conflict(net: &plp_core::ir::Network) -> Run<'_> {
    let mut run = Run::new(net);
    run.settle(); // p starts and is judged; lr waits
    assert_eq!(run.loc("p"), "main");
    assert_eq!(run.loc("lr"), "delay_0");
    assert_eq!(run.var("arm_used"), 1);
    assert_eq!(run.var("arm_fresh"), 0);
    run.step("lr", "running_0").advance("r"); // a second later, start_r!
    assert_eq!(run.var("arm_used"), 2);
    assert_eq!(run.var("arm_fresh"), 1);
    // r's notification moved p, which holds the arm, to be judged again.
    assert_eq!(run.loc("p"), "main_recheck");
    assert_eq!(run.loc("r"), "check");
    run.settle();
    run
}

#[test]
fn two_runs_that_take_a_resource_in_one_instant_both_lose_it() {
    // Neither took it first: judged on the settled instant, both are over
    // the capacity, whatever the order of their starts.
    let t = tr(arm_conflict_after(None));
    let mut run = Run::new(&t.network);
    run.settle();
    assert_eq!(run.loc("p"), "trap_resource_0");
    assert_eq!(run.loc("r"), "trap_resource_0");
    assert_eq!(run.var("arm_used"), 0);
    assert_eq!(run.var("arm_fresh"), 0);
}

#[test]
fn a_resource_conflict_traps_the_plp_that_holds_it() {
    let t = tr(arm_conflict());
    let run = run_arm_conflict(&t.network);
    assert_eq!(run.loc("p"), "trap_resource_0");
    let system = arm_conflict().build().unwrap();
    assert_eq!(
        run.var("p_status"),
        failed_status(&system, "p", "resource_0")
    );
}

#[test]
fn the_newcomer_takes_the_resource_and_goes_on() {
    // Module docs: the holder loses the resource and fails; the PLP that
    // took it runs on.
    let t = tr(arm_conflict());
    let run = run_arm_conflict(&t.network);
    assert_eq!(run.loc("p"), "trap_resource_0");
    assert_eq!(run.loc("r"), "main");
    assert_eq!(run.var("arm_used"), 1);
}

// ---------------------------------------------------------------- maintain

fn maintain_system() -> SystemBuilder {
    System::builder("s")
        .bool_var("holding", false)
        .int_var("x", 0..=3, 0)
        .bool_var("bad", false)
        .bool_var("ok", false)
        .plp(
            Plp::maintain("m")
                .maintained("holding && x == 2")
                .initially_true()
                .success(0.9)
                .success_termination("ok")
                .failure_termination("bad")
                .success_timeout(20)
                .failure_timeout(30)
                .runtime(Distribution::uniform(1.0, 50.0)),
        )
        .plp(
            Plp::maintain("m2")
                .maintained("!holding")
                .true_after(Distribution::uniform(1.0, 2.0))
                .runtime(Distribution::uniform(1.0, 50.0)),
        )
        .graph(ControlGraph::builder("g").launcher("l", |l| l.run("m").run("m2")))
}

#[test]
fn maintain_initially_true_terminations_and_timeouts() {
    let t = tr(maintain_system());
    let net = &t.network;
    assert_eq!(
        locations(net, "m"),
        [
            "wait:N",
            "start:C",
            "main_done:C",
            "end:C",
            "trap_maintained:N",
            "trap_failure_termination:N",
            // Time-outs bound the invariant.
            "main:N:m_t <= 50 && (m_t <= 20 && m_t <= 30)",
            "check:U",
            "main_recheck:U",
            "trap_failure_general:N",
            "failure_general:N:m_t <= 50",
            "notify_0:C",
        ]
    );
    assert_eq!(
        edges(net, "m"),
        [
            "wait -> start start_m?",
            "main -> main_done [m_t >= 1]",
            "main -> main_done [m_t >= 20]",
            "main -> trap_failure_termination [m_t >= 30] {m_status = 8}",
            "check -> trap_maintained [!holding || x != 2] settle! {m_status = 9}",
            "check -> trap_failure_termination [bad] settle! {m_status = 8}",
            "check -> main_done [ok] settle!",
            "check -> main [holding && x == 2 && !bad && !ok] settle! {m_t = 0}",
            "check -> trap_maintained [!holding || x != 2] settle? {m_status = 9}",
            "check -> trap_failure_termination [bad] settle? {m_status = 8}",
            "check -> main_done [ok] settle?",
            "check -> main [holding && x == 2 && !bad && !ok] settle? {m_t = 0}",
            "main -> main_recheck [!holding || x != 2 || bad || ok] changed?",
            "main_recheck -> trap_maintained [!holding || x != 2] settle! {m_status = 9}",
            "main_recheck -> trap_failure_termination [bad] settle! {m_status = 8}",
            "main_recheck -> main_done [ok] settle!",
            "main_recheck -> main [holding && x == 2 && !bad && !ok] settle!",
            "main_recheck -> trap_maintained [!holding || x != 2] settle? {m_status = 9}",
            "main_recheck -> trap_failure_termination [bad] settle? {m_status = 8}",
            "main_recheck -> main_done [ok] settle?",
            "main_recheck -> main [holding && x == 2 && !bad && !ok] settle?",
            "failure_general -> trap_failure_general [m_t >= 1] {m_status = 3}",
            "start -> _bp0 {m_status = 1}",
            "_bp0 -> notify_0 {holding = true, x = 2} w=9",
            "notify_0 -> check changed!",
            "_bp0 -> failure_general {m_t = 0} w=1",
            "main_done -> end {m_status = 2}",
            "end -> wait done_m!",
        ]
    );
}

#[test]
fn maintain_time_until_true() {
    let t = tr(maintain_system());
    let net = &t.network;
    assert_eq!(
        locations(net, "m2"),
        [
            "wait:N",
            "start:C",
            "main_done:C",
            "end:C",
            "trap_maintained:N",
            "main:N:m2_t <= 50",
            "check:U",
            "main_recheck:U",
            "wait_maintain_true:N:m2_t <= 2",
            "notify_0:C",
        ]
    );
    assert_eq!(
        edges(net, "m2"),
        [
            "wait -> start start_m2?",
            "main -> main_done [m2_t >= 1]",
            "check -> trap_maintained [holding] settle! {m2_status = 9}",
            "check -> main [!holding] settle! {m2_t = 0}",
            "check -> trap_maintained [holding] settle? {m2_status = 9}",
            "check -> main [!holding] settle? {m2_t = 0}",
            "main -> main_recheck [holding] changed?",
            "main_recheck -> trap_maintained [holding] settle! {m2_status = 9}",
            "main_recheck -> main [!holding] settle!",
            "main_recheck -> trap_maintained [holding] settle? {m2_status = 9}",
            "main_recheck -> main [!holding] settle?",
            "wait_maintain_true -> notify_0 [m2_t >= 1] {holding = false}",
            "notify_0 -> check changed!",
            "start -> wait_maintain_true {m2_status = 1, m2_t = 0}",
            "main_done -> end {m2_status = 2}",
            "end -> wait done_m2!",
        ]
    );
}

#[test]
fn maintain_losing_the_condition_traps() {
    // m keeps `holding`; `drop` makes it false while m runs.
    let builder = System::builder("s")
        .bool_var("holding", false)
        .plp(
            Plp::maintain("m")
                .maintained("holding")
                .initially_true()
                .runtime(Distribution::uniform(1.0, 50.0)),
        )
        .plp(
            Plp::achieve("drop")
                .goal("holding = false")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(
            ControlGraph::builder("g")
                .concurrent("both", |c| c.targets(["lm", "ld"]))
                .launcher("lm", |l| l.run("m"))
                .launcher("ld", |l| l.run("drop"))
                .root("both"),
        );
    let system = builder.clone().build().unwrap();
    let t = tr(builder);
    let net = &t.network;
    assert_eq!(
        edges(net, "m"),
        [
            "wait -> start start_m?",
            "main -> main_done [m_t >= 1]",
            "check -> trap_maintained [!holding] settle! {m_status = 9}",
            "check -> main [holding] settle! {m_t = 0}",
            "check -> trap_maintained [!holding] settle? {m_status = 9}",
            "check -> main [holding] settle? {m_t = 0}",
            "main -> main_recheck [!holding] changed?",
            "main_recheck -> trap_maintained [!holding] settle! {m_status = 9}",
            "main_recheck -> main [holding] settle!",
            "main_recheck -> trap_maintained [!holding] settle? {m_status = 9}",
            "main_recheck -> main [holding] settle?",
            "start -> notify_0 {m_status = 1, holding = true}",
            "notify_0 -> check changed!",
            "main_done -> end {m_status = 2}",
            "end -> wait done_m!",
        ]
    );
    let mut run = Run::new(net);
    run.step("both", "fork_0").step("both", "fork_1");
    run.step("lm", "running_0").advance("m");
    // m waits to be judged until the instant has settled: drop starts first.
    assert_eq!(run.loc("m"), "check");
    assert_eq!(run.var("holding"), 1);
    run.step("both", "done").settle(); // drop starts, then both are judged
    assert_eq!(run.loc("m"), "main");
    assert_eq!(run.loc("drop"), "main");
    run.step("drop", "main_done").settle();
    assert_eq!(run.var("holding"), 0);
    assert_eq!(run.loc("m"), "trap_maintained");
    // The status records the failure: `maintained`.
    assert_eq!(
        run.var("m_status"),
        failed_status(&system, "m", "maintained")
    );
}

// ---------------------------------------------------------------- observe

fn observe_system() -> SystemBuilder {
    System::builder("s")
        .bool_var("door", false)
        .bool_var("seen", false)
        .int_var("n", 0..=2, 0)
        .plp(
            Plp::observe("o")
                .output("seen")
                .ground_truth("door")
                .correct(0.98)
                .failure_to_observe(0.1)
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(
            Plp::observe("o2")
                .output("n")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(
            Plp::observe("o3")
                .output("n")
                .ground_truth("n")
                .correct(0.5)
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(ControlGraph::builder("g").launcher("l", |l| l.run("o").run("o2").run("o3")))
}

#[test]
fn observe_bool_with_ground_truth() {
    let t = tr(observe_system());
    assert_eq!(
        locations(&t.network, "o"),
        [
            "wait:N",
            "start:C",
            "main_done:C",
            "end:C",
            "main:N:o_t <= 2",
            "trap_failure_observe:N",
            "failure_observe:N:o_t <= 2",
            "observed:C",
        ]
    );
    assert_eq!(
        edges(&t.network, "o"),
        [
            "wait -> start start_o?",
            "main -> main_done [o_t >= 1]",
            "failure_observe -> trap_failure_observe [o_t >= 1] {o_status = 9}",
            "start -> _bp0 {o_status = 1}",
            "_bp0 -> main {o_t = 0} w=9",
            "_bp0 -> failure_observe {o_t = 0} w=1",
            "main_done -> _bp1",
            "_bp1 -> observed {seen = door} w=98",
            "_bp1 -> observed {seen = !door} w=2",
            "observed -> end {o_status = 2}",
            "end -> wait done_o!",
        ]
    );
}

#[test]
fn observe_int_without_ground_truth_one_edge_per_value() {
    let t = tr(observe_system());
    assert_eq!(
        edges_from(&t.network, "o2", "main_done"),
        [
            "main_done -> observed {n = 0}",
            "main_done -> observed {n = 1}",
            "main_done -> observed {n = 2}",
        ]
    );
    assert!(!has_loc(&t.network, "o2", "failure_observe"));
}

#[test]
fn observe_int_with_ground_truth_wrong_values_differ_from_the_truth() {
    let t = tr(observe_system());
    assert_eq!(
        branch_of(&t.network, "o3", "main_done"),
        ["_bp0 -> observed {n = n} w=5", "_bp0 -> observe_wrong w=5"]
    );
    assert_eq!(loc(&t.network, "o3", "observe_wrong"), "observe_wrong:C");
    assert_eq!(
        edges_from(&t.network, "o3", "observe_wrong"),
        [
            "observe_wrong -> observed [n != 0] {n = 0}",
            "observe_wrong -> observed [n != 1] {n = 1}",
            "observe_wrong -> observed [n != 2] {n = 2}",
        ]
    );
}

#[test]
fn observe_a_too_large_domain_is_reported() {
    let err = tr_err(
        System::builder("s")
            .int_var("n", 0..=1000, 0)
            .plp(
                Plp::observe("o")
                    .output("n")
                    .runtime(Distribution::uniform(1.0, 2.0)),
            )
            .graph(run_graph("o")),
    );
    assert!(
        err.iter().any(|d| d.code == Code::ObservationDomain),
        "{err}"
    );
}

// ---------------------------------------------------------------- detect

#[test]
fn detect_on_entry_on_change_true_positive_false_positive_and_detection_time() {
    let t = tr(System::builder("s")
        .bool_var("wall", false)
        .bool_var("bad", false)
        .plp(
            Plp::detect("d")
                .condition("wall")
                .true_positive(0.95)
                .false_positive_rate(0.01)
                .failure_termination("bad")
                .detection_time(Distribution::uniform(0.5, 1.0)),
        )
        .graph(run_graph("d")));
    assert_eq!(t.scales.time, 10);
    assert_eq!(
        locations(&t.network, "d"),
        [
            "wait:N",
            "start:C",
            "main_done:C",
            "end:C",
            "trap_failure_termination:N",
            "detected:C",
            // 0.01 per unit at 10 ticks per unit.
            "main:N:rate=1:1000",
            "false_positive:C",
            "check:U",
            "main_recheck:U",
            "detecting:N:d_t <= 10",
            "trap_missed:N",
        ]
    );
    assert_eq!(
        edges(&t.network, "d"),
        [
            "wait -> start start_d?",
            "main -> false_positive [!wall]",
            "false_positive -> main_done",
            "check -> trap_failure_termination [bad] settle! {d_status = 8}",
            "check -> detected [wall] settle!",
            "check -> main [!bad && !wall] settle!",
            "check -> trap_failure_termination [bad] settle? {d_status = 8}",
            "check -> detected [wall] settle?",
            "check -> main [!bad && !wall] settle?",
            "main -> main_recheck [bad || wall] changed?",
            "main_recheck -> trap_failure_termination [bad] settle! {d_status = 8}",
            "main_recheck -> detected [wall] settle!",
            "main_recheck -> main [!bad && !wall] settle!",
            "main_recheck -> trap_failure_termination [bad] settle? {d_status = 8}",
            "main_recheck -> detected [wall] settle?",
            "main_recheck -> main [!bad && !wall] settle?",
            "start -> check {d_status = 1}",
            "detecting -> main_done [d_t >= 5]",
            "detected -> _bp0",
            "_bp0 -> detecting {d_t = 0} w=95",
            "_bp0 -> trap_missed {d_status = 9} w=5",
            "main_done -> end {d_status = 2}",
            "end -> wait done_d!",
        ]
    );
}

#[test]
fn detect_without_false_positives_waits_without_rate() {
    let t = tr(System::builder("s")
        .bool_var("wall", false)
        .plp(Plp::detect("d").condition("wall"))
        .graph(run_graph("d")));
    assert_eq!(loc(&t.network, "d", "main"), "main:N");
    assert!(!has_loc(&t.network, "d", "false_positive"));
    // True positive 1: no branchpoint, straight to success.
    assert_eq!(
        edges_from(&t.network, "d", "detected"),
        ["detected -> main_done"]
    );
}
