//! Vacuity of PLP preconditions: `Analysis::check` warns (PLP0711) when every
//! run that started a PLP ended with it in `trap_precondition`, and the
//! checker's end predicates count final states the same for any thread count.

use plp::prelude::*;
use plp::verify::{Checker, Options};

/// `open_door` needs the door closed; `door_open` starts as `initially_open`.
fn door(initially_open: bool) -> System {
    System::builder("door")
        .bool_var("door_open", initially_open)
        .plp(
            Plp::achieve("open_door")
                .precondition("!door_open")
                .goal("door_open = true")
                .success(0.9)
                .failure_mode("stuck", 0.1)
                .runtime(Distribution::uniform(2.0, 5.0)),
        )
        .graph(ControlGraph::builder("script").launcher("open", |l| l.run("open_door")))
        .build()
        .expect("the door system builds")
}

/// The statistical answer to `query`, with default options.
fn statistical(system: &System, query: &str) -> plp::verify::CheckResult {
    plp::check(system, query, &CheckOptions::default())
        .expect("checks")
        .into_statistical()
        .unwrap_or_else(|a| panic!("not estimated: {a}"))
}

fn precondition_warnings(r: &plp::verify::CheckResult) -> Vec<&Diagnostic> {
    r.warnings
        .iter()
        .filter(|w| w.code == Code::PreconditionsNeverHeld)
        .collect()
}

#[test]
fn preconditions_that_never_hold_are_reported() {
    let system = door(true);
    for query in [
        "Pr[<=10](<> open_door.succeeded)",
        "Pr[<=10](<> open_door.failed) >= 0.5",
    ] {
        let r = statistical(&system, query);
        let w = precondition_warnings(&r);
        assert_eq!(w.len(), 1, "{query}: {r}");
        assert_eq!(
            w[0].message,
            format!(
                "the preconditions of `open_door` never held in the {} runs that started it",
                r.runs
            ),
            "{query}"
        );
        assert_eq!(w[0].severity, Severity::Warning);
        assert_eq!(
            w[0].help.as_deref(),
            Some("check the state the script leaves before starting `open_door`")
        );
        assert_eq!(
            w[0].path,
            ModelPath::plp("open_door").field("preconditions")
        );
        // The facade's own end predicates are not reported.
        assert!(r.end_states.is_empty(), "{query}");
    }
}

#[test]
fn preconditions_that_hold_are_not_reported() {
    let system = door(false);
    let r = statistical(&system, "Pr[<=10](<> open_door.succeeded)");
    assert!(r.successes > 0, "{r}");
    assert!(precondition_warnings(&r).is_empty(), "{r}");
}

#[test]
fn a_plp_that_never_starts_is_not_reported() {
    // At time 0 the script has not started the PLP yet: no run started it.
    let system = door(true);
    let r = statistical(&system, "Pr[#<=0](<> open_door.succeeded)");
    assert!(precondition_warnings(&r).is_empty(), "{r}");
}

#[test]
fn other_query_forms_are_not_watched() {
    let system = door(true);
    let r = statistical(&system, "E[<=10; 20](max: open_door.t)");
    assert!(precondition_warnings(&r).is_empty(), "{r}");
}

#[test]
fn user_end_predicates_are_counted_and_kept() {
    let system = door(true);
    let analysis =
        Analysis::new(&system, &["Pr[<=10; 200](<> open_door.succeeded)"]).expect("model");
    let options = CheckOptions::from(Options {
        end_predicates: vec!["door_open".into(), "open_door.trap_precondition".into()],
        ..Options::default()
    });
    let answer = analysis.check(0, &options).expect("checks");
    let r = answer.statistical().expect("estimated");
    assert_eq!(r.runs, 200);
    assert_eq!(r.end_states.len(), 2);
    assert_eq!(r.end_states[0].predicate, "door_open");
    assert_eq!(r.end_states[0].held_in_runs, 200);
    assert_eq!(r.end_states[1].held_in_runs, 200);
    assert_eq!(precondition_warnings(r).len(), 1);
}

#[test]
fn end_states_do_not_depend_on_the_thread_count() {
    let system = door(false);
    let model = Analysis::new(
        &system,
        &[
            "Pr[<=4](<> open_door.succeeded)",
            "Pr[<=4](<> open_door.succeeded) >= 0.5",
        ],
    )
    .expect("model");
    let net = model.network();
    for query in model.lowered() {
        let run = |threads: usize| {
            let mut r = Checker::new(net)
                .seed(5)
                .threads(threads)
                .end_predicate("open_door_status == 2")
                .end_predicate("open_door.trap_failure_stuck")
                .end_predicate("door_open")
                .check(query)
                .expect("checks");
            r.wall_time_s = 0.0;
            r
        };
        let one = run(1);
        assert_eq!(one.end_states.len(), 3);
        // `<>` runs stop once the PLP succeeded, so its status is 2 at the end
        // exactly in the successful runs.
        assert_eq!(one.end_states[0].held_in_runs, one.successes, "{one}");
        assert!(one.end_states[1].held_in_runs > 0, "{one:?}");
        for threads in [2, 4, 7] {
            assert_eq!(run(threads), one, "{threads} threads");
        }
    }
}

#[test]
fn end_predicates_with_unknown_names_are_errors() {
    let system = door(false);
    let model = Analysis::new(&system, &["Pr[<=4](<> open_door.succeeded)"]).expect("model");
    let err = Checker::new(model.network())
        .end_predicate("open_door.trap_nowhere")
        .check(&model.lowered()[0])
        .expect_err("an unknown location");
    assert!(
        err.iter().any(|d| d.code == Code::UnknownPredicateName),
        "{err}"
    );
    let err = Checker::new(model.network())
        .end_predicate("door_open &&")
        .check(&model.lowered()[0])
        .expect_err("a syntax error");
    assert!(err.has_errors(), "{err}");
}

#[test]
fn results_without_end_states_still_deserialise() {
    let system = door(false);
    let r = statistical(&system, "Pr[<=4](<> open_door.succeeded)");
    let mut json = serde_json::to_value(&r).expect("serialises");
    json.as_object_mut().expect("object").remove("end_states");
    let back: plp::verify::CheckResult = serde_json::from_value(json).expect("deserialises");
    assert_eq!(back, r);
    let mut opts = serde_json::to_value(Options::default()).expect("serialises");
    opts.as_object_mut()
        .expect("object")
        .remove("end_predicates");
    let back: Options = serde_json::from_value(opts).expect("deserialises");
    assert_eq!(back, Options::default());
}
