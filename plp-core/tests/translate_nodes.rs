//! Translation of control-graph nodes: launchers, probabilistic, conditional
//! and concurrent nodes, joins, loops, `<graph>_busy`, two graphs.

#![allow(clippy::unwrap_used)]

mod common;
use common::*;
use plp_core::prelude::*;

fn script() -> SystemBuilder {
    System::builder("s")
        .int_var("x", 0..=5, 0)
        .bool_var("seen", false)
        .bool_var("flag", false)
        .int_var("tries", 0..=9, 0)
        .plp(
            Plp::achieve("pa")
                .input("dest", VarType::Int { lo: 0, hi: 5 })
                .goal("x = dest")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(
            Plp::observe("pb")
                .output_param("res", VarType::Bool)
                .output("res")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(
            ControlGraph::builder("g")
                .launcher("a", |l| {
                    l.invoke("pa", |r| {
                        r.bind("dest", "x + 1")
                            .wait(1.5)
                            .update("tries = tries + 1")
                    })
                    .invoke("pb", |r| r.bind("res", "seen"))
                    .then("b")
                    .update("flag = true")
                    .wait(2)
                })
                .probabilistic("b", |p| p.branch(0.75, "c").end_with(0.25, "flag = false"))
                .conditional("c", |c| {
                    c.branch("seen", "j")
                        .branch_with("x > 2", "j", "tries = 0")
                        .end("x == 1")
                })
                .launcher("j", |l| l.run_with("pa", [("dest", 2)]).then("a"))
                .root("a"),
        )
        .graph(
            ControlGraph::builder("h")
                .concurrent("c", |c| c.targets(["u", "v"]))
                .launcher("u", |l| l.run("pb").then("w"))
                .launcher("v", |l| l.run("pb").then("w"))
                .launcher("w", |l| l.run("pb").join(Join::All))
                .root("c"),
        )
}

#[test]
fn launcher_bindings_waits_outputs_and_start_conflict() {
    let t = tr(script());
    let net = &t.network;
    assert_eq!(t.scales.time, 10);
    assert_eq!(
        locations(net, "a"),
        [
            "idle:N",
            "start:C",
            "done:C",
            "waiting:N:a_t <= 20",
            "delay_0:N:a_t <= 15",
            "running_0:N",
            "ran_0:C",
            "start_conflict:N",
            "running_1:N",
            "ran_1:C",
            "forward:C",
        ]
    );
    assert_eq!(
        edges(net, "a"),
        [
            // The root sits in a loop (j -> a): it can restart.
            "idle -> start [j_to_a] go_a? {j_to_a = false, g_busy = g_busy + 1}",
            "done -> start [j_to_a] {j_to_a = false}",
            "done -> idle [!j_to_a] {g_busy = g_busy - 1}",
            // Node updates and the node's wait.
            "start -> waiting {flag = true, a_t = 0}",
            "waiting -> delay_0 [a_t >= 20] {a_t = 0}",
            "delay_0 -> start_conflict [a_t >= 15 && pa_status == 1]",
            // Invocation updates, then input bindings, on the start edge.
            "delay_0 -> running_0 [a_t >= 15 && pa_status != 1] start_pa! {tries = tries + 1, pa_dest = x + 1}",
            "running_0 -> ran_0 done_pa?",
            "ran_0 -> start_conflict [pb_status == 1]",
            "ran_0 -> running_1 [pb_status != 1] start_pb!",
            // Output bindings are copied when the PLP reports done.
            "running_1 -> ran_1 done_pb? {seen = pb_res}",
            "ran_1 -> forward {a_to_b = true}",
            "forward -> done go_b!",
        ]
    );
    assert_eq!(decl(net, "a_t"), "clock a_t;");
    assert_eq!(decl(net, "pa_dest"), "int[0,5] pa_dest = 0;");
    // The root starts at time 0 in `start`.
    let a = aut(net, "a");
    assert_eq!(a.initial(), a.location_by_name("start"));
    assert_eq!(decl(net, "g_busy"), "int[0,4] g_busy = 1;");
}

#[test]
fn probabilistic_node_exact_weights_and_terminal_branch() {
    let t = tr(script());
    assert_eq!(
        edges(&t.network, "b"),
        [
            "idle -> start [a_to_b] go_b? {a_to_b = false, g_busy = g_busy + 1}",
            "done -> start [a_to_b] {a_to_b = false}",
            "done -> idle [!a_to_b] {g_busy = g_busy - 1}",
            "start -> _bp0",
            "_bp0 -> branch_0 {b_to_c = true} w=75",
            "branch_0 -> done go_c!",
            "_bp0 -> done {flag = false} w=25",
        ]
    );
    let b = aut(&t.network, "b");
    assert_eq!(b.initial(), b.location_by_name("idle"));
}

#[test]
fn conditional_node_guards_and_no_branch() {
    let t = tr(script());
    assert_eq!(
        edges(&t.network, "c"),
        [
            "idle -> start [b_to_c] go_c? {b_to_c = false, g_busy = g_busy + 1}",
            "done -> start [b_to_c] {b_to_c = false}",
            "done -> idle [!b_to_c] {g_busy = g_busy - 1}",
            "start -> branch_0 [seen] {c_to_j = true}",
            "branch_0 -> done go_j!",
            "start -> branch_1 [x > 2] {tries = 0, c_to_j_1 = true}",
            "branch_1 -> done go_j!",
            "start -> done [x == 1]",
            "start -> no_branch [!seen && x <= 2 && x != 1]",
        ]
    );
    assert_eq!(loc(&t.network, "c", "no_branch"), "no_branch:N");
}

#[test]
fn conditional_node_trap_is_guarded_by_the_negation_of_every_branch() {
    let t = tr(System::builder("s")
        .bool_var("b", false)
        .plp(Plp::achieve("p").runtime(Distribution::uniform(1.0, 2.0)))
        .graph(
            ControlGraph::builder("g")
                .conditional("c", |c| c.branch("b", "l").end("!b"))
                .launcher("l", |l| l.run("p"))
                .root("c"),
        ));
    // `!(b || !b)` is not folded; the trap edge is simply never enabled.
    assert_eq!(
        edges_from(&t.network, "c", "start"),
        [
            "start -> branch_0 [b] {c_to_l = true}",
            "start -> done [!b]",
            "start -> no_branch [!b && b]",
        ]
    );
}

#[test]
fn any_join_is_the_or_of_incoming_flags() {
    let t = tr(script());
    assert_eq!(
        edges(&t.network, "j"),
        [
            "idle -> start [c_to_j || c_to_j_1] go_j? {c_to_j = false, c_to_j_1 = false, g_busy = g_busy + 1}",
            "done -> start [c_to_j || c_to_j_1] {c_to_j = false, c_to_j_1 = false}",
            "done -> idle [!c_to_j && !c_to_j_1] {g_busy = g_busy - 1}",
            "start -> start_conflict [pa_status == 1]",
            "start -> running_0 [pa_status != 1] start_pa! {pa_dest = 2}",
            "running_0 -> ran_0 done_pa?",
            "ran_0 -> forward {j_to_a = true}",
            "forward -> done go_a!",
        ]
    );
}

#[test]
fn concurrent_node_sets_all_flags_then_signals_each_and_all_join() {
    let t = tr(script());
    let net = &t.network;
    // `c` is taken by graph g: graph h's node is `h_c`.
    assert_eq!(
        edges(net, "h_c"),
        [
            "done -> idle {h_busy = h_busy - 1}",
            "start -> fork_0 {h_c_to_u = true, h_c_to_v = true}",
            "fork_0 -> fork_1 go_u!",
            "fork_1 -> done go_v!",
        ]
    );
    assert_eq!(
        edges(net, "w"),
        [
            "idle -> start [u_to_w && v_to_w] go_w? {u_to_w = false, v_to_w = false, h_busy = h_busy + 1}",
            "done -> start [u_to_w && v_to_w] {u_to_w = false, v_to_w = false}",
            "done -> idle [!u_to_w || !v_to_w] {h_busy = h_busy - 1}",
            "start -> start_conflict [pb_status == 1]",
            "start -> running_0 [pb_status != 1] start_pb!",
            "running_0 -> ran_0 done_pb?",
            "ran_0 -> done",
        ]
    );
    // Two graphs, two busy counters.
    assert_eq!(decl(net, "h_busy"), "int[0,4] h_busy = 1;");
    assert_eq!(decl(net, "g_busy"), "int[0,4] g_busy = 1;");
    assert_eq!(net.automata().len(), 2 + 4 + 4);
}

#[test]
fn an_all_join_waits_for_every_predecessor() {
    let t = tr(script());
    let mut run = Run::new(&t.network);
    // Graph h: c forks u and v.
    run.step("h_c", "fork_0").step("h_c", "fork_1");
    assert_eq!(run.loc("u"), "start");
    // u starts pb; then c signals v (settling runs every committed step).
    run.step("u", "running_0").settle();
    assert_eq!(run.loc("h_c"), "idle");
    // v could not start pb while u runs it: a start conflict.
    assert_eq!(run.loc("v"), "start_conflict");
    run.step("pb", "main_done").step("pb", "observed").settle();
    // u forwarded to w, but w's all-join also needs v's flag.
    assert_eq!(run.var("u_to_w"), 1);
    assert_eq!(run.loc("w"), "idle");
    assert_eq!(run.var("h_busy"), 1);
}

#[test]
fn busy_counts_active_nodes_and_graph_done() {
    let t = tr(System::builder("s")
        .plp(Plp::achieve("p").runtime(Distribution::uniform(1.0, 2.0)))
        .graph(
            ControlGraph::builder("g")
                .launcher("l1", |l| l.run("p").then("l2"))
                .launcher("l2", |l| l.run("p"))
                .root("l1"),
        ));
    let mut run = Run::new(&t.network);
    assert_eq!(run.var("g_busy"), 1);
    run.settle();
    assert_eq!(run.loc("p"), "main");
    run.step("p", "main_done");
    run.advance("p");
    // l1 receives done_p, forwards to l2 (busy 2), then goes idle (busy 1).
    run.advance("l1").advance("l2");
    assert_eq!(run.loc("l1"), "idle");
    assert_eq!(run.var("g_busy"), 1);
    run.settle();
    run.step("p", "main_done").settle();
    assert_eq!(run.loc("l2"), "idle");
    assert_eq!(run.var("g_busy"), 0);
}

#[test]
fn a_loop_through_the_root_restarts_it() {
    let t = tr(System::builder("s")
        .int_var("n", 0..=3, 0)
        .plp(
            Plp::achieve("p")
                .goal("n = n + 1")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(
            ControlGraph::builder("g")
                .launcher("l", |l| l.run("p").then("c"))
                .conditional("c", |c| c.branch("n < 2", "l").end("n >= 2"))
                .root("l"),
        ));
    let net = &t.network;
    assert_eq!(
        edges_from(net, "l", "done"),
        [
            "done -> start [c_to_l] {c_to_l = false}",
            "done -> idle [!c_to_l] {g_busy = g_busy - 1}",
        ]
    );
    let mut run = Run::new(net);
    run.settle();
    run.step("p", "main_done").settle();
    assert_eq!(run.var("n"), 1);
    // l went idle, c sent go_l: l started again.
    assert_eq!(run.loc("p"), "main");
    assert_eq!(run.loc("l"), "running_0");
    run.step("p", "main_done").settle();
    assert_eq!(run.var("n"), 2);
    assert_eq!(run.loc("l"), "idle");
    assert_eq!(run.loc("c"), "idle");
    assert_eq!(run.var("g_busy"), 0);
}

#[test]
fn node_and_plp_with_the_same_name() {
    let t = tr(System::builder("s")
        .plp(Plp::achieve("p").runtime(Distribution::uniform(1.0, 2.0)))
        .graph(ControlGraph::builder("g").launcher("p", |l| l.run("p"))));
    let net = &t.network;
    assert!(net.automaton_id("p").is_some());
    assert_eq!(
        edges(net, "g_p"),
        [
            "done -> idle {g_busy = g_busy - 1}",
            "start -> start_conflict [p_status == 1]",
            "start -> running_0 [p_status != 1] start_p!",
            "running_0 -> ran_0 done_p?",
            "ran_0 -> done",
        ]
    );
    let q: plp_core::query::Query = "E<> g.p.done".parse().unwrap();
    assert_eq!(t.lower_query(&q).unwrap().to_string(), "E<> g_p.done");
}

#[test]
fn node_writes_of_watched_variables_notify() {
    let t = tr(System::builder("s")
        .bool_var("stop", false)
        .plp(
            Plp::achieve("p")
                .success_termination("stop")
                .runtime(Distribution::uniform(1.0, 9.0)),
        )
        .graph(
            ControlGraph::builder("g")
                .concurrent("c", |c| c.targets(["l", "k"]))
                .launcher("l", |l| l.run("p"))
                .launcher("k", |l| l.invoke("p", |r| r.wait(1)).update("stop = true"))
                .root("c"),
        ));
    let net = &t.network;
    assert_eq!(
        edges_from(net, "k", "start"),
        ["start -> notify_0 {stop = true, k_t = 0}"]
    );
    assert_eq!(
        the_edge(net, "k", "notify_0", "delay_0"),
        "notify_0 -> delay_0 changed!"
    );
    assert_eq!(assert_notifies(net), 1);
}
