//! One way to check a query: `Analysis::check` sends each form to its
//! engine and gives one `Answer` with a `Verdict`.

use plp::prelude::*;
use plp::verify::symbolic::{Limits, SymbolicOptions};

fn door() -> Analysis {
    let system = plp::reference::door_crossing().expect("builds");
    Analysis::new(
        &system,
        &[
            "Pr[<=30](<> cross_door.done)",
            "Pr[<=30](<> cross_door.done) >= 0.5",
            "Pr[<=30](<> cross_door.done) >= 0.95",
            "E<> cross_door.done",
            "A[] !cross_door.done",
            "E[<=30; 50](max: robot_location)",
        ],
    )
    .expect("analysis")
}

#[test]
fn each_form_gets_its_engine_and_a_verdict() {
    let analysis = door();
    let options = CheckOptions::default();
    let answers: Vec<Answer> = (0..analysis.queries().len())
        .map(|i| analysis.check(i, &options).expect("checks"))
        .collect();
    let verdicts: Vec<Verdict> = answers.iter().map(Answer::verdict).collect();
    assert_eq!(
        verdicts,
        [
            Verdict::Estimated,
            Verdict::Satisfied,
            Verdict::Violated,
            Verdict::Satisfied,
            Verdict::Violated,
            Verdict::Estimated,
        ]
    );
    let engines: Vec<bool> = answers.iter().map(|a| a.symbolic().is_some()).collect();
    assert_eq!(engines, [false, false, false, true, true, false]);
    // The answer speaks of the query as the user wrote it.
    assert_eq!(answers[3].query(), "E<> cross_door.done");
    assert_eq!(answers[0].query(), "Pr[<=30](<> cross_door.done)");
    // It prints as the engine's report.
    assert_eq!(
        answers[4].to_string(),
        answers[4].symbolic().expect("symbolic").to_string()
    );
    // The exact answer lies in the interval.
    let (lo, hi) = answers[0].statistical().expect("statistical").interval;
    let exact = plp::reference::door_crossing_reach_probability();
    assert!(lo <= exact && exact <= hi, "{}", answers[0]);
}

#[test]
fn a_search_stopped_by_a_limit_is_undecided() {
    let analysis = door();
    let options = CheckOptions::from(SymbolicOptions {
        limits: Limits {
            max_states: Some(2),
            ..Limits::default()
        },
        ..SymbolicOptions::default()
    });
    let answer = analysis.check(4, &options).expect("checks");
    assert_eq!(answer.verdict(), Verdict::Undecided, "{answer}");
    assert!(answer.verdict().fails());
}

#[test]
fn the_symbolic_engine_uses_the_translation_time_scale() {
    // A window of 2.5 time units is 5 ticks; the trace prints units.
    let system = System::builder("half")
        .bool_var("done", false)
        .plp(
            Plp::achieve("work")
                .goal("done = true")
                .success(1.0)
                .runtime(Distribution::uniform(2.5, 3.0)),
        )
        .graph(ControlGraph::builder("script").launcher("first", |l| l.run("work")))
        .build()
        .expect("builds");
    let analysis = Analysis::new(&system, &["E<> done"]).expect("analysis");
    assert!(analysis.translation().scales.time > 1);
    let answer = analysis.check(0, &CheckOptions::default()).expect("checks");
    let text = answer.to_string();
    assert!(text.contains("2.5"), "{text}");
}

#[test]
fn a_missing_query_is_an_error() {
    let analysis = door();
    let err = analysis
        .check(6, &CheckOptions::default())
        .expect_err("there are six queries");
    assert!(err.to_string().contains("there is no query 7"), "{err}");
}

#[test]
fn verify_tests_accept_symbolic_properties_and_fail_on_violations() {
    let system = plp::reference::door_crossing().expect("builds");
    plp::__private::verify(&system, "E<> cross_door.done", 1);
    let panic = std::panic::catch_unwind(|| {
        plp::__private::verify(&system, "A[] !cross_door.done", 1);
    })
    .expect_err("the property is violated");
    let text = panic.downcast_ref::<String>().cloned().unwrap_or_default();
    assert!(text.contains("does not hold"), "{text}");
}
