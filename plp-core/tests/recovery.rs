//! Recovery in the control graph: retries, failure edges (for any failure
//! or one), fallback nodes and outcomes in conditions — their validation,
//! their automata, and scripted runs through them.

#![allow(clippy::unwrap_used)]

mod common;
use common::*;
use plp_core::prelude::*;
use plp_core::translate::status;

/// `grasp`: success 0.8, `slip` 0.2 (effects `dropped = true`), `drop` 0;
/// `regrasp` and `give_up` never fail.
fn world() -> SystemBuilder {
    System::builder("s")
        .bool_var("holding", false)
        .bool_var("dropped", false)
        .plp(
            Plp::achieve("grasp")
                .goal("holding = true")
                .success(0.8)
                .failure_mode_with("slip", |m| m.probability(0.2).effect("dropped = true"))
                .failure_mode("drop", 0)
                .runtime(Distribution::uniform(1.0, 2.0))
                .failure_runtime(Distribution::uniform(0.5, 1.0)),
        )
        .plp(Plp::achieve("regrasp").runtime(Distribution::uniform(1.0, 2.0)))
        .plp(Plp::achieve("give_up").runtime(Distribution::uniform(1.0, 2.0)))
}

fn codes(ds: &Diagnostics) -> Vec<(Code, String)> {
    ds.iter().map(|d| (d.code, d.path.to_string())).collect()
}

fn diagnostics(b: SystemBuilder) -> Diagnostics {
    match b.build_with_warnings() {
        Ok((_, w)) => w,
        Err(e) => e,
    }
}

fn failed(system: &System, plp: &str, failure: &str) -> i64 {
    let code = system.plp(plp).unwrap().failures().code(failure).unwrap();
    status::failed(code)
}

// ---------------------------------------------------------------- validation

#[test]
fn retry_counts_are_at_least_one() {
    for n in [0, -2] {
        let ds = diagnostics(world().graph(
            ControlGraph::builder("g").launcher("pick", |l| l.invoke("grasp", |r| r.retry(n))),
        ));
        let d = ds.iter().find(|d| d.code == Code::InvalidRetry).unwrap();
        assert!(d.is_error(), "{d}");
        assert_eq!(
            d.path.to_string(),
            "graph `g` › node `pick` › runs[0] › retry"
        );
        assert!(d.message.contains(&format!("retry({n})")), "{d}");
    }
    let ds = diagnostics(world().graph(
        ControlGraph::builder("g").launcher("pick", |l| l.invoke("grasp", |r| r.retry_wait(1))),
    ));
    assert!(
        codes(&ds).contains(&(
            Code::InvalidRetry,
            "graph `g` › node `pick` › runs[0] › retry_wait".into()
        )),
        "{ds}"
    );
}

#[test]
fn a_failure_edge_names_a_node_and_a_failure_of_its_plp() {
    let ds = diagnostics(
        world().graph(
            ControlGraph::builder("g")
                .launcher("pick", |l| {
                    l.invoke("grasp", |r| {
                        r.on_failure_of("slp", "regrasp_node")
                            .on_failure("give_up_nod")
                    })
                })
                .launcher("regrasp_node", |l| l.run("regrasp"))
                .launcher("give_up_node", |l| l.run("give_up")),
        ),
    );
    let unknown = ds.iter().find(|d| d.code == Code::UnknownFailure).unwrap();
    assert_eq!(
        unknown.path.to_string(),
        "graph `g` › node `pick` › runs[0] › on_failure[0] › failure"
    );
    assert_eq!(unknown.message, "`grasp` has no failure named `slp`");
    assert_eq!(unknown.help.as_deref(), Some("did you mean `slip`?"));
    let node = ds.iter().find(|d| d.code == Code::UnknownNode).unwrap();
    assert_eq!(
        node.path.to_string(),
        "graph `g` › node `pick` › runs[0] › on_failure[1] › target"
    );
    assert_eq!(node.help.as_deref(), Some("did you mean `give_up_node`?"));
}

#[test]
fn misplaced_and_duplicate_failure_edges() {
    let ds = diagnostics(
        world().graph(
            ControlGraph::builder("g")
                .launcher("pick", |l| {
                    l.invoke("grasp", |r| {
                        r.on_failure("b")
                            .on_failure_of("slip", "b")
                            .on_failure_of("slip", "b")
                    })
                })
                .launcher("b", |l| l.run("give_up")),
        ),
    );
    let found = codes(&ds);
    assert!(
        found.contains(&(
            Code::MisplacedFailureEdge,
            "graph `g` › node `pick` › runs[0] › on_failure[1]".into()
        )),
        "{ds}"
    );
    assert!(
        found.contains(&(
            Code::DuplicateName,
            "graph `g` › node `pick` › runs[0] › on_failure[2]".into()
        )),
        "{ds}"
    );
    // A fallback's runs have no failure edges of their own.
    let ds = diagnostics(
        world().graph(
            ControlGraph::builder("g")
                .fallback("pick", |f| {
                    f.invoke("grasp", |r| r.on_failure("b")).run("regrasp")
                })
                .launcher("b", |l| l.run("give_up")),
        ),
    );
    let d = ds
        .iter()
        .find(|d| d.code == Code::MisplacedFailureEdge)
        .unwrap();
    assert_eq!(
        d.path.to_string(),
        "graph `g` › node `pick` › runs[0] › on_failure[0]"
    );
}

#[test]
fn a_fallback_needs_runs() {
    let ds = diagnostics(world().graph(ControlGraph::builder("g").fallback("try", |f| f)));
    let d = ds.iter().find(|d| d.code == Code::EmptyNode).unwrap();
    assert!(d.is_error());
    assert!(d.message.contains("fallback node `try` has no runs"), "{d}");
}

#[test]
fn recovery_that_never_applies_is_warned_about() {
    // `regrasp` cannot fail: its retries and edge never apply, and `b` is
    // reached only through that edge.
    let ds = diagnostics(
        world().graph(
            ControlGraph::builder("g")
                .launcher("a", |l| l.invoke("regrasp", |r| r.retry(2).on_failure("b")))
                .launcher("b", |l| l.run("give_up")),
        ),
    );
    let found = codes(&ds);
    assert!(
        found.contains(&(
            Code::RecoveryNeverUsed,
            "graph `g` › node `a` › runs[0]".into()
        )),
        "{ds}"
    );
    let unreachable = ds.iter().find(|d| d.code == Code::UnreachableNode).unwrap();
    assert_eq!(unreachable.path.to_string(), "graph `g` › node `b`");
    assert!(unreachable.message.contains("only through failure edges"));
    // `drop` has probability 0: its edge is never taken.
    let ds = diagnostics(
        world().graph(
            ControlGraph::builder("g")
                .launcher("a", |l| l.invoke("grasp", |r| r.on_failure_of("drop", "b")))
                .launcher("b", |l| l.run("give_up")),
        ),
    );
    let d = ds
        .iter()
        .find(|d| d.code == Code::RecoveryNeverUsed)
        .unwrap();
    assert!(!d.is_error());
    assert!(d.message.contains("never fails with `drop`"), "{d}");
    // A PLP that can fail: no warning.
    let ds = diagnostics(
        world().graph(
            ControlGraph::builder("g")
                .launcher("a", |l| l.invoke("grasp", |r| r.retry(1).on_failure("b")))
                .launcher("b", |l| l.run("give_up")),
        ),
    );
    assert!(
        !ds.iter()
            .any(|d| matches!(d.code, Code::RecoveryNeverUsed | Code::UnreachableNode)),
        "{ds}"
    );
}

#[test]
fn failure_modes_may_not_take_the_names_of_other_failures() {
    let ds = diagnostics(
        System::builder("s")
            .plp(
                Plp::achieve("p")
                    .success(0.5)
                    .failure_mode("precondition", 0.5)
                    .runtime(Distribution::uniform(1.0, 2.0)),
            )
            .graph(run_graph("p")),
    );
    let d = ds.iter().find(|d| d.code == Code::InvalidName).unwrap();
    assert_eq!(d.path.to_string(), "plp `p` › failure_modes[0] › name");
}

#[test]
fn outcomes_are_names_in_conditions() {
    let ok = world().graph(
        ControlGraph::builder("g")
            .launcher("pick", |l| {
                l.invoke("grasp", |r| r.on_failure("why")).then("done_node")
            })
            .conditional("why", |c| {
                c.branch("grasp.failed_slip", "again")
                    .branch("!grasp.failed_slip && grasp.failed", "stop")
            })
            .launcher("again", |l| l.run("regrasp"))
            .launcher("stop", |l| l.run("give_up"))
            .launcher("done_node", |l| l.run("give_up")),
    );
    assert!(!diagnostics(ok).has_errors(), "{}", diagnostics(world()));
    let ds = diagnostics(
        world().graph(ControlGraph::builder("g").conditional("why", |c| c.end("grasp.failed_slp"))),
    );
    let d = ds.iter().find(|d| d.code == Code::UnknownName).unwrap();
    assert_eq!(d.help.as_deref(), Some("did you mean `grasp.failed_slip`?"));
    // Outcomes are read-only.
    let ds = diagnostics(
        world().graph(
            ControlGraph::builder("g")
                .launcher("n", |l| l.update("grasp.succeeded = true").run("regrasp")),
        ),
    );
    assert!(
        ds.iter().any(|d| d.code == Code::InvalidAssignTarget),
        "{ds}"
    );
}

// ---------------------------------------------------------------- automata

#[test]
fn a_recovering_plp_reports_its_failures_and_waits_again() {
    let b = world()
        .graph(ControlGraph::builder("g").launcher("pick", |l| l.invoke("grasp", |r| r.retry(2))));
    let system = b.clone().build().unwrap();
    let t = tr(b);
    let net = &t.network;
    assert_eq!(decl(net, "failed_grasp"), "broadcast chan failed_grasp;");
    // Its failure is a passing step that records which failure it was.
    assert_eq!(
        loc(net, "grasp", "trap_failure_slip"),
        "trap_failure_slip:C"
    );
    assert_eq!(
        the_edge(net, "grasp", "failure_slip", "trap_failure_slip"),
        format!(
            "failure_slip -> trap_failure_slip [grasp_t >= 5] {{dropped = true, grasp_status = {}}}",
            failed(&system, "grasp", "slip")
        )
    );
    assert_eq!(
        the_edge(net, "grasp", "trap_failure_slip", "wait"),
        "trap_failure_slip -> wait failed_grasp!"
    );
    // A PLP that no run recovers from keeps final traps.
    assert!(net.channel("failed_regrasp").is_none());
}

#[test]
fn a_launcher_retries_then_stops() {
    let t = tr(world()
        .graph(ControlGraph::builder("g").launcher("pick", |l| l.invoke("grasp", |r| r.retry(2)))));
    let net = &t.network;
    assert_eq!(decl(net, "pick_tries"), "int[0,2] pick_tries = 0;");
    assert_eq!(
        edges(net, "pick"),
        [
            "done -> idle {g_busy = g_busy - 1}",
            "start -> start_conflict [grasp_status == 1]",
            "start -> running_0 [grasp_status != 1] start_grasp!",
            "running_0 -> ran_0 done_grasp? {pick_tries = 0}",
            "running_0 -> failed_0 failed_grasp?",
            // While attempts are left: count one and start again.
            "failed_0 -> start_conflict [pick_tries < 2 && grasp_status == 1]",
            "failed_0 -> running_0 [pick_tries < 2 && grasp_status != 1] start_grasp! {pick_tries = pick_tries + 1}",
            // Then, with no failure edge, the failure is final.
            "failed_0 -> stopped [pick_tries >= 2] {pick_tries = 0}",
            "ran_0 -> done",
        ]
    );
    assert_eq!(loc(net, "pick", "failed_0"), "failed_0:C");
    assert_eq!(loc(net, "pick", "stopped"), "stopped:N");
}

#[test]
fn a_retry_wait_delays_each_new_attempt() {
    let t = tr(
        world().graph(ControlGraph::builder("g").launcher("pick", |l| {
            l.invoke("grasp", |r| r.retry(1).retry_wait(0.5))
        })),
    );
    let net = &t.network;
    assert_eq!(t.scales.time, 10);
    assert_eq!(loc(net, "pick", "retry_0"), "retry_0:N:pick_t <= 5");
    assert_eq!(
        the_edge(net, "pick", "failed_0", "retry_0"),
        "failed_0 -> retry_0 [pick_tries < 1] {pick_tries = pick_tries + 1, pick_t = 0}"
    );
    assert_eq!(
        the_edge(net, "pick", "retry_0", "running_0"),
        "retry_0 -> running_0 [pick_t >= 5 && grasp_status != 1] start_grasp!"
    );
}

#[test]
fn failure_edges_by_failure_then_for_any() {
    let b = world()
        .plp(
            Plp::achieve("carry")
                .success(0.7)
                .failure_mode("slip", 0.2)
                .failure_mode("stuck", 0.1)
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(
            ControlGraph::builder("g")
                .launcher("pick", |l| {
                    l.invoke("carry", |r| {
                        r.on_failure_of("slip", "again").on_failure("stop")
                    })
                    .run("give_up")
                    .then("after")
                })
                .launcher("again", |l| l.run("regrasp"))
                .launcher("stop", |l| l.run("give_up"))
                .launcher("after", |l| l.run("regrasp")),
        );
    let system = b.clone().build().unwrap();
    let t = tr(b);
    let net = &t.network;
    let slip = failed(&system, "carry", "slip");
    // Successors: `next`, then the failure edges: one flag each.
    assert_eq!(
        system.graph("g").unwrap().nodes[0].successors(),
        ["after", "again", "stop"]
    );
    assert_eq!(
        edges_from(net, "pick", "failed_0"),
        [
            format!("failed_0 -> recover_0 [carry_status == {slip}] {{pick_to_again = true}}"),
            format!("failed_0 -> recover_1 [carry_status != {slip}] {{pick_to_stop = true}}"),
        ]
    );
    assert_eq!(
        the_edge(net, "pick", "recover_0", "done"),
        "recover_0 -> done go_again!"
    );
    // The rest of the launcher is skipped: `give_up` runs only after success.
    assert!(!has_loc(net, "pick", "stopped"));
    assert_eq!(
        the_edge(net, "pick", "ran_0", "running_1"),
        "ran_0 -> running_1 [give_up_status != 1] start_give_up!"
    );
}

#[test]
fn a_fallback_tries_its_runs_in_order() {
    let t = tr(world().graph(
        ControlGraph::builder("g")
            .fallback("try", |f| {
                f.invoke("grasp", |r| r.retry(1))
                    .run("regrasp")
                    .then("after")
                    .on_failure("help")
            })
            .launcher("after", |l| l.run("give_up"))
            .launcher("help", |l| l.run("give_up")),
    ));
    let net = &t.network;
    let from_failed = edges_from(net, "try", "failed_0");
    // Retried once, then the next run.
    assert!(
        from_failed.contains(
            &"failed_0 -> running_1 [try_tries >= 1 && regrasp_status != 1] start_regrasp! {try_tries = 0}"
                .to_string()
        ),
        "{}",
        dump(net, "try")
    );
    // Either run's success ends the node through its successor.
    assert_eq!(
        the_edge(net, "try", "ran_0", "forward"),
        "ran_0 -> forward {try_to_after = true}"
    );
    assert_eq!(
        the_edge(net, "try", "ran_1", "forward"),
        "ran_1 -> forward {try_to_after = true}"
    );
    // The last run's failure follows the node's failure edge.
    assert_eq!(
        edges_from(net, "try", "failed_1"),
        ["failed_1 -> recover_0 {try_to_help = true}"]
    );
    assert_eq!(
        the_edge(net, "try", "recover_0", "done"),
        "recover_0 -> done go_help!"
    );
}

#[test]
fn outcomes_in_conditions_test_the_status() {
    let b = world().graph(
        ControlGraph::builder("g")
            .launcher("pick", |l| l.invoke("grasp", |r| r.on_failure("why")))
            .conditional("why", |c| {
                c.branch("grasp.failed_slip", "again")
                    .end("grasp.failed && !grasp.failed_slip")
            })
            .launcher("again", |l| l.run("regrasp")),
    );
    let system = b.clone().build().unwrap();
    let t = tr(b);
    let slip = failed(&system, "grasp", "slip");
    assert_eq!(
        the_edge(&t.network, "why", "start", "branch_0"),
        format!("start -> branch_0 [grasp_status == {slip}] {{why_to_again = true}}")
    );
    assert_eq!(
        the_edge(&t.network, "why", "start", "done"),
        format!("start -> done [grasp_status >= 3 && grasp_status != {slip}]")
    );
}

// ---------------------------------------------------------------- runs

#[test]
fn a_retried_plp_runs_again_and_the_script_goes_on() {
    let b = world().graph(
        ControlGraph::builder("g")
            .launcher("pick", |l| l.invoke("grasp", |r| r.retry(1)).then("home"))
            .launcher("home", |l| l.run("give_up")),
    );
    let system = b.clone().build().unwrap();
    let t = tr(b);
    // The first attempt slips: the failure's effects, the status, then a
    // new attempt in the same instant.
    let mut run = Run::new(&t.network);
    run.step("pick", "running_0")
        .step("grasp", "failure_slip")
        .settle();
    assert_eq!(run.loc("grasp"), "failure_slip");
    run.step("grasp", "trap_failure_slip");
    assert_eq!(run.var("dropped"), 1);
    assert_eq!(run.var("grasp_status"), failed(&system, "grasp", "slip"));
    run.step("grasp", "wait"); // failed_grasp!
    assert_eq!(run.loc("pick"), "failed_0");
    run.step("pick", "running_0").step("grasp", "main");
    assert_eq!(run.loc("pick"), "running_0");
    assert_eq!(run.var("pick_tries"), 1);
    assert_eq!(run.loc("grasp"), "main");
    assert_eq!(run.var("grasp_status"), status::RUNNING);
    // The second attempt succeeds: the counter is reset, the script goes on.
    run.step("grasp", "main_done").settle();
    assert_eq!(run.var("pick_tries"), 0);
    assert_eq!(run.var("holding"), 1);
    assert_eq!(run.loc("home"), "running_0");
}
