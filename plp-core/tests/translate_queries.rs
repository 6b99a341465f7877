//! Query lowering (`Translation::lower_query`) and names that collide with
//! the network's.

#![allow(clippy::unwrap_used)]

mod common;
use common::*;
use plp_core::prelude::*;
use plp_core::query::Query;
use plp_core::translate::Translation;

fn lower(t: &Translation, q: &str) -> String {
    let q: Query = q.parse().unwrap_or_else(|e| panic!("{q}: {e}"));
    t.lower_query(&q)
        .unwrap_or_else(|e| panic!("{q}: {e}"))
        .to_string()
}

fn system() -> Translation {
    tr(System::builder("s")
        .bool_var("door_open", false)
        .real_var("battery", 0.0..=100.0, 0.5, 80.0)
        .constant("doorway", 3)
        .plp(
            Plp::achieve("move_to")
                .input("destination", VarType::Int { lo: 0, hi: 5 })
                .success(0.9)
                .failure_mode("stuck", 0.1)
                .runtime(Distribution::uniform(4.2, 5.0)),
        )
        .graph(
            ControlGraph::builder("cross")
                .launcher("go", |l| {
                    l.run_with("move_to", [("destination", "doorway")])
                })
                .root("go"),
        ))
}

#[test]
fn model_names_map_to_network_names() {
    let t = system();
    assert_eq!(t.scales.time, 10);
    assert_eq!(lower(&t, "E<> door_open"), "E<> door_open");
    assert_eq!(
        lower(&t, "E<> move_to.succeeded"),
        "E<> move_to_status == 2"
    );
    assert_eq!(lower(&t, "E<> move_to.failed"), "E<> move_to_status >= 3");
    assert_eq!(lower(&t, "E<> move_to.running"), "E<> move_to_status == 1");
    assert_eq!(
        lower(&t, "A[] !move_to.idle || door_open"),
        "A[] !(move_to_status == 0) || door_open"
    );
    assert_eq!(
        lower(&t, "E<> move_to.destination == doorway"),
        "E<> move_to_destination == doorway"
    );
    assert_eq!(
        lower(&t, "E<> move_to.trap_failure_stuck"),
        "E<> move_to.trap_failure_stuck"
    );
    assert_eq!(lower(&t, "E<> move_to.main"), "E<> move_to.main");
    assert_eq!(lower(&t, "E<> go.done"), "E<> go.done");
    assert_eq!(lower(&t, "E<> cross.go.done"), "E<> go.done");
    assert_eq!(lower(&t, "E<> cross.done"), "E<> cross_busy == 0");
}

#[test]
fn reals_and_time_bounds_are_scaled() {
    let t = system();
    assert_eq!(t.scales.value, 10);
    assert_eq!(lower(&t, "E<> battery > 50.5"), "E<> battery > 505");
    assert_eq!(lower(&t, "E<> battery * 2 > 50"), "E<> battery * 2 > 500");
    assert_eq!(
        lower(&t, "Pr[<=2.5](<> move_to.succeeded)"),
        "Pr[<=25](<> move_to_status == 2)"
    );
    assert_eq!(
        lower(&t, "Pr[<=10](<> cross.done)"),
        "Pr[<=100](<> cross_busy == 0)"
    );
}

#[test]
fn a_time_bound_that_is_not_a_whole_tick_is_rejected() {
    let t = system();
    let q: Query = "Pr[<=2.55](<> cross.done)".parse().unwrap();
    assert!(t.lower_query(&q).is_err());
}

#[test]
fn unknown_names_are_rejected_with_a_suggestion() {
    let t = system();
    let q: Query = "E<> move_to.succeded".parse().unwrap();
    let err = t.lower_query(&q).unwrap_err();
    let d = &err.0[0];
    assert_eq!(d.code, Code::UnknownQueryName);
    assert_eq!(d.help.as_deref(), Some("did you mean `move_to.succeeded`?"));

    let q: Query = "E<> batery > 1".parse().unwrap();
    let err = t.lower_query(&q).unwrap_err();
    assert_eq!(err.0[0].code, Code::UnknownQueryName);
    assert_eq!(err.0[0].help.as_deref(), Some("did you mean `battery`?"));

    // A location that does not exist is unknown, too.
    let q: Query = "E<> move_to.trap_failure_slip".parse().unwrap();
    assert_eq!(
        t.lower_query(&q).unwrap_err().0[0].code,
        Code::UnknownQueryName
    );
}

#[test]
fn variables_named_like_locations_are_renamed_and_still_found() {
    let t = tr(System::builder("s")
        .bool_var("main", false)
        .int_var("wait", 0..=3, 0)
        .bool_var("done", false)
        .bool_var("idle", false)
        .plp(
            Plp::achieve("p")
                .precondition("main && wait < 3")
                .success_termination("done")
                .goal("idle = true")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(run_graph("p")));
    let net = &t.network;
    assert!(!net.validate().has_errors());
    for v in ["main", "wait", "done", "idle"] {
        assert!(net.var(v).is_none(), "`{v}` must be renamed");
        assert!(net.var(&format!("{v}_1")).is_some(), "`{v}_1`");
    }
    assert_eq!(
        the_edge(net, "p", "start", "trap_precondition"),
        "start -> trap_precondition [!main_1 || wait_1 >= 3] {p_status = 4}"
    );
    assert_eq!(
        lower(&t, "E<> main && wait == 2"),
        "E<> main_1 && wait_1 == 2"
    );
    assert_eq!(lower(&t, "A[] done || !idle"), "A[] done_1 || !idle_1");
    // The locations keep their names.
    assert_eq!(lower(&t, "E<> p.main"), "E<> p.main");
    assert_eq!(lower(&t, "E<> l.done"), "E<> l.done");
}

#[test]
fn model_names_that_take_generated_names_push_those_aside() {
    // A variable called `p_status` and one called `changed`.
    let t = tr(System::builder("s")
        .bool_var("p_status", false)
        .bool_var("changed", false)
        .plp(
            Plp::achieve("p")
                .success_termination("changed")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(run_graph("p")));
    let net = &t.network;
    assert_eq!(decl(net, "p_status"), "bool p_status = false;");
    assert_eq!(decl(net, "p_status_1"), "int[0,8] p_status_1 = 0;");
    assert!(net.channel("changed_1").is_some());
    assert_eq!(
        lower(&t, "E<> p.succeeded && p_status"),
        "E<> p_status_1 == 2 && p_status"
    );
    assert_eq!(lower(&t, "E<> changed"), "E<> changed");
}
