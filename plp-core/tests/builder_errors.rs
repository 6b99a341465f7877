//! The builder collects every problem, at the right path and column, and
//! never panics on bad input.

use plp_core::prelude::*;

fn errors_of(result: Result<System, Diagnostics>) -> Diagnostics {
    match result {
        Ok(s) => panic!("expected errors, built {}", s.name),
        Err(e) => e,
    }
}

#[test]
fn three_bad_strings_give_three_diagnostics_with_paths_and_columns() {
    let err = errors_of(
        System::builder("door")
            .int_var("robot_location", 0..=5, 0)
            .bool_var("door_open", false)
            .constant("doorway", 3)
            .plp(
                Plp::achieve("open_door")
                    .precondition("robot_location == doorway")
                    .precondition("robot_location == && !door_open")
                    .goal("door_open == true")
                    .runtime(Distribution::uniform(2.0, 5.0)),
            )
            .graph(
                ControlGraph::builder("cross_door")
                    .conditional("decide", |c| {
                        c.branch("door_open", "a").branch("door_open)", "b")
                    })
                    .launcher("a", |l| l.run("open_door"))
                    .launcher("b", |l| l.run("open_door")),
            )
            .build(),
    );
    assert_eq!(err.len(), 3, "{err}");
    let found: Vec<(String, Code, Option<usize>, Option<&str>)> = err
        .iter()
        .map(|d| (d.path.to_string(), d.code, d.column(), d.text.as_deref()))
        .collect();
    assert_eq!(
        found,
        vec![
            (
                "plp `open_door` › preconditions[1]".to_string(),
                Code::ExprSyntax,
                Some(19),
                Some("robot_location == && !door_open"),
            ),
            (
                "plp `open_door` › goal".to_string(),
                Code::ExprSyntax,
                Some(11),
                Some("door_open == true"),
            ),
            (
                "graph `cross_door` › node `decide` › branches[1] › condition".to_string(),
                Code::ExprSyntax,
                Some(10),
                Some("door_open)"),
            ),
        ]
    );
    assert!(err.iter().all(Diagnostic::is_error));
    // The rendered report shows each offending text with a caret.
    let text = err.to_string();
    assert!(text.contains("   | door_open)\n   |          ^"), "{text}");
}

#[test]
fn errors_in_every_kind_of_field_are_collected() {
    let err = errors_of(
        System::builder("s")
            .real_var("battery", 0.0..=f64::INFINITY, 0.5, 1.0)
            .constant("c", f64::NAN)
            .resource_with_capacity("power", f64::NAN)
            .plp(
                Plp::achieve("a")
                    .concurrency_condition("(")
                    .side_effect("x = ")
                    .progress_measure("p", f64::NAN)
                    .repeat_while("&&")
                    .success_given("ok ||", 0.5)
                    .success(f64::NAN)
                    .failure_mode_with("f", |m| m.probability_given("", 0.1).effect("= 2"))
                    .general_failure("abc")
                    .requires_quantity("power", f64::INFINITY)
                    .execution_param("speed", VarType::Bool, f64::NAN)
                    .runtime_given("))", Distribution::uniform(1.0, 2.0))
                    .success_termination("1 +")
                    .failure_termination("!"),
            )
            .plp(
                Plp::maintain("m")
                    .maintained("x ==")
                    .success_timeout(f64::NAN)
                    .failure_timeout(f64::NAN)
                    .true_after_given("(", Distribution::constant(1.0))
                    .runtime(Distribution::constant(1.0)),
            )
            .plp(
                Plp::observe("o")
                    .output("v")
                    .ground_truth("a b")
                    .failure_to_observe_given("", 0.1)
                    .correct_given("a", f64::NAN)
                    .runtime(Distribution::constant(1.0)),
            )
            .plp(
                Plp::detect("d")
                    .condition("x <")
                    .true_positive_given("(", 1)
                    .false_positive_rate(f64::NAN)
                    .detection_time_given(")", Distribution::constant(1.0)),
            )
            .graph(
                ControlGraph::builder("g")
                    .launcher("n", |l| {
                        l.update("x")
                            .wait(f64::NAN)
                            .run_with("p", [("a", "1 +")])
                            .invoke("p", |r| r.bind("a", "(").wait(f64::NAN).update("y"))
                    })
                    .probabilistic("pr", |p| p.branch(f64::NAN, "n").end_with(0.5, "z ="))
                    .conditional("co", |c| c.end_with("(", "q")),
            )
            .build(),
    );
    // The builder's own findings (syntax and number errors) come first, in
    // field order; validation then adds what it finds in the rest of the model.
    let paths: Vec<String> = err
        .iter()
        .filter(|d| matches!(d.code, Code::ExprSyntax | Code::InvalidNumber))
        .map(|d| d.path.to_string())
        .collect();
    let expected = [
        "variable `battery`",
        "constant `c`",
        "resource `power`",
        "plp `a` › concurrency_conditions[0]",
        "plp `a` › side_effects",
        "plp `a` › progress_measures[0]",
        "plp `a` › repeat",
        "plp `a` › success[0]",
        "plp `a` › success",
        "plp `a` › failure_modes[0] › probability[0]",
        "plp `a` › failure_modes[0] › effects",
        "plp `a` › general_failure",
        "plp `a` › resources[0]",
        "plp `a` › parameters[0]",
        "plp `a` › runtime_success[0]",
        "plp `a` › success_termination[0]",
        "plp `a` › failure_termination[0]",
        "plp `m` › maintained",
        "plp `m` › success_termination[0]",
        "plp `m` › failure_termination[0]",
        "plp `m` › initially[0]",
        "plp `o` › ground_truth",
        "plp `o` › failure_to_observe[0]",
        "plp `o` › correct[0]",
        "plp `d` › condition",
        "plp `d` › true_positive[0]",
        "plp `d` › false_positive_rate",
        "plp `d` › detection_time[0]",
        "graph `g` › node `n` › updates",
        "graph `g` › node `n` › wait",
        "graph `g` › node `n` › runs[0] › bindings[0]",
        "graph `g` › node `n` › runs[1] › bindings[0]",
        "graph `g` › node `n` › runs[1] › wait",
        "graph `g` › node `n` › runs[1] › updates",
        "graph `g` › node `pr` › branches[0] › probability",
        "graph `g` › node `pr` › branches[1] › updates",
        "graph `g` › node `co` › branches[0] › condition",
        "graph `g` › node `co` › branches[0] › updates",
    ];
    assert_eq!(paths, expected, "{err}");
    assert!(err.iter().take(expected.len()).all(Diagnostic::is_error));
    assert!(
        err.iter()
            .take(expected.len())
            .all(|d| matches!(d.code, Code::ExprSyntax | Code::InvalidNumber)),
        "{err}"
    );
    // Parse errors keep their text; number errors say what was wrong.
    let repeat = err
        .iter()
        .find(|d| d.path.to_string() == "plp `a` › repeat");
    assert_eq!(repeat.and_then(|d| d.text.as_deref()), Some("&&"));
}

#[test]
fn missing_required_fields_are_reported() {
    let err = errors_of(
        System::builder("s")
            .plp(Plp::achieve("a"))
            .plp(Plp::maintain("m"))
            .plp(Plp::observe("o"))
            .plp(Plp::detect("d"))
            .plp(
                Plp::achieve("f")
                    .failure_mode_with("crash", |m| m.doc("no probability"))
                    .runtime(Distribution::constant(1.0)),
            )
            .graph(ControlGraph::builder("empty"))
            .build(),
    );
    let found: Vec<(String, Code)> = err.iter().map(|d| (d.path.to_string(), d.code)).collect();
    assert_eq!(
        found,
        vec![
            ("plp `a` › runtime_success".to_string(), Code::MissingField),
            ("plp `m` › maintained".to_string(), Code::MissingField),
            ("plp `m` › runtime_success".to_string(), Code::MissingField),
            ("plp `o` › output".to_string(), Code::MissingField),
            ("plp `o` › runtime_success".to_string(), Code::MissingField),
            ("plp `d` › condition".to_string(), Code::MissingField),
            (
                "plp `f` › failure_modes[0] › probability".to_string(),
                Code::MissingField
            ),
            ("graph `empty`".to_string(), Code::MissingRoot),
        ],
        "{err}"
    );
    assert!(err.iter().all(|d| d.help.is_some()));
}

#[test]
fn standalone_builds_report_their_own_errors() {
    let plp_err = Plp::observe("o").ground_truth("==").build();
    assert_eq!(plp_err.map_err(|e| e.len()), Err(3)); // bad ground truth, no output, no runtime
    let graph_err = ControlGraph::builder("g")
        .launcher("n", |l| l.run_with("p", [("x", "1 +"), ("y", ")")]))
        .build();
    let paths: Vec<String> = graph_err
        .err()
        .map(|e| e.iter().map(|d| d.path.to_string()).collect())
        .unwrap_or_default();
    assert_eq!(
        paths,
        [
            "graph `g` › node `n` › runs[0] › bindings[0]",
            "graph `g` › node `n` › runs[0] › bindings[1]"
        ]
    );
}

#[test]
fn hostile_input_does_not_panic() {
    let texts = [
        "",
        " ",
        "(((((",
        ")))))",
        "1..=",
        "forall",
        "x in",
        "é",
        "\u{0}",
        "a.b.",
        "1e999999",
        "99999999999999999999999999999999999999999",
        "--1",
        "!!!",
        "if (x) {",
        "x = = 1",
    ];
    for t in texts {
        let r = System::builder("s")
            .plp(
                Plp::achieve("a")
                    .precondition(t)
                    .goal(t)
                    .side_effect(t)
                    .success(t)
                    .runtime(Distribution::uniform(f64::NAN, f64::INFINITY)),
            )
            .graph(ControlGraph::builder("g").conditional("c", |c| c.branch(t, "c").end_with(t, t)))
            .build();
        // Whatever the verdict, no panic; bad text is an error, never dropped.
        if let Err(e) = &r {
            assert!(e.has_errors());
        }
    }
}
