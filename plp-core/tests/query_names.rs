//! Every form of name a query may use, resolved through the translation's
//! own tables: PLPs, graphs, `graph.node`, `node` (only when the node name
//! is unique), raw network names, and the suggestions for unknown names.

#![allow(clippy::unwrap_used)]

mod common;
use common::*;
use plp_core::prelude::*;
use plp_core::query::Query;
use plp_core::translate::Translation;

fn lower(t: &Translation, q: &str) -> Result<String, Diagnostics> {
    let q: Query = q.parse().unwrap_or_else(|e| panic!("{q}: {e}"));
    t.lower_query(&q).map(|l| l.to_string())
}

/// Two graphs with a node `go` each (and a PLP `go`); `g` also has a node
/// `only`.
fn system() -> Translation {
    tr(System::builder("s")
        .int_var("level", 0..=3, 0)
        .constant("top", 3)
        .plp(
            Plp::achieve("p")
                .input("speed", VarType::Int { lo: 0, hi: 2 })
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(Plp::achieve("q").runtime(Distribution::uniform(1.0, 2.0)))
        // A PLP named like the nodes: their automata are `g_go` and `h_go`.
        .plp(Plp::achieve("go").runtime(Distribution::uniform(1.0, 2.0)))
        .graph(
            ControlGraph::builder("g")
                .launcher("go", |l| l.run_with("p", [("speed", "1")]).then("only"))
                .launcher("only", |l| l.run("q"))
                .root("go"),
        )
        .graph(
            ControlGraph::builder("h")
                .launcher("go", |l| l.run("go"))
                .root("go"),
        ))
}

#[test]
fn every_form_of_name_resolves() {
    let t = system();
    let ok = |q: &str| lower(&t, q).unwrap_or_else(|e| panic!("{q}: {e}"));
    assert_eq!(ok("E<> level == top"), "E<> level == top");
    assert_eq!(ok("E<> p.running"), "E<> p_status == 1");
    assert_eq!(ok("E<> q.idle"), "E<> q_status == 0");
    assert_eq!(ok("E<> p.speed == 2"), "E<> p_speed == 2");
    assert_eq!(ok("E<> p.main"), "E<> p.main");
    assert_eq!(ok("E<> p.t > 1"), "E<> p_t > 1");
    assert_eq!(ok("E<> g.done && h.done"), "E<> g_busy == 0 && h_busy == 0");
    assert_eq!(ok("E<> g.go.done"), "E<> g_go.done");
    assert_eq!(ok("E<> h.go.done"), "E<> h_go.done");
    assert_eq!(ok("E<> g.only.done"), "E<> only.done");
    assert_eq!(ok("E<> only.done"), "E<> only.done");
    // Raw network names.
    assert_eq!(ok("E<> g_go.done"), "E<> g_go.done");
    assert_eq!(ok("E<> p_status == 2"), "E<> p_status == 2");
}

#[test]
fn a_node_name_of_two_graphs_needs_its_graph() {
    let t = system();
    let err = lower(&t, "E<> go.done").unwrap_err();
    assert_eq!(err.0[0].code, Code::UnknownQueryName);
    assert_eq!(err.0[0].message, "unknown name `go.done` in query");
    // `go.main` is the PLP's location.
    assert_eq!(lower(&t, "E<> go.main").unwrap(), "E<> go.main");
    // The names for suggestions: the nodes `go` are not among them (only
    // their PLP namesake's locations are), `only` is.
    assert_eq!(
        t.query_names(),
        [
            "g.done",
            "go.end",
            "go.failed",
            "go.failed_general",
            "go.failed_no_condition",
            "go.failed_no_outcome",
            "go.failed_no_runtime",
            "go.failed_precondition",
            "go.failed_termination",
            "go.idle",
            "go.main",
            "go.main_done",
            "go.running",
            "go.start",
            "go.succeeded",
            "go.t",
            "go.wait",
            "h.done",
            "level",
            "only.done",
            "only.idle",
            "only.ran_0",
            "only.running_0",
            "only.start",
            "only.start_conflict",
            "p.end",
            "p.failed",
            "p.failed_general",
            "p.failed_no_condition",
            "p.failed_no_outcome",
            "p.failed_no_runtime",
            "p.failed_precondition",
            "p.failed_termination",
            "p.idle",
            "p.main",
            "p.main_done",
            "p.running",
            "p.speed",
            "p.start",
            "p.succeeded",
            "p.t",
            "p.wait",
            "q.end",
            "q.failed",
            "q.failed_general",
            "q.failed_no_condition",
            "q.failed_no_outcome",
            "q.failed_no_runtime",
            "q.failed_precondition",
            "q.failed_termination",
            "q.idle",
            "q.main",
            "q.main_done",
            "q.running",
            "q.start",
            "q.succeeded",
            "q.t",
            "q.wait",
            "top",
        ]
    );
}

#[test]
fn unknown_names_get_suggestions() {
    let t = system();
    let help = |q: &str| lower(&t, q).unwrap_err().0[0].help.clone().unwrap();
    assert_eq!(help("E<> only.dne"), "did you mean `only.done`?");
    assert_eq!(help("E<> p.sucseeded"), "did you mean `p.succeeded`?");
    assert_eq!(help("E<> levl > 1"), "did you mean `level`?");
    assert_eq!(help("E<> p.sped > 1"), "did you mean `p.speed`?");
}
