//! Learning from hand-written logs: what is counted where, conditional
//! cases, `by` groups, observations judged against their ground truth, and
//! names the system lacks.

use plp_core::Code;
use plp_core::reference::door_crossing;
use plp_logs::learn::{LearnOptions, learn};
use plp_logs::{Event, LoggedOutcome};

fn numbered(events: Vec<Event>) -> impl Iterator<Item = (Event, u64)> {
    events.into_iter().zip(1..)
}

#[test]
fn failures_at_any_moment_do_not_enter_the_failure_runtime() {
    let mut log = Vec::new();
    for i in 0..10 {
        let t = f64::from(i) * 10.0;
        log.push(Event::start(t, "open_door"));
        let (d, outcome) = match i % 3 {
            0 => (0.0, LoggedOutcome::failure("precondition")),
            1 => (3.0, LoggedOutcome::failure("stuck")),
            _ => (4.0, LoggedOutcome::Success),
        };
        log.push(Event::end(t + d, "open_door", outcome));
    }
    let learned = learn(numbered(log), None, LearnOptions::default()).expect("learns");
    let open = &learned.plps[0];
    assert_eq!((open.runs, open.successes), (10, 3));
    let names: Vec<(&str, u64)> = open
        .failure_modes
        .iter()
        .map(|m| (m.name.as_str(), m.count))
        .collect();
    assert_eq!(names, [("precondition", 4), ("stuck", 3)]);
    let f = open.failure_runtime.as_ref().expect("fitted");
    assert_eq!(f.samples, 3, "only the `stuck` failures");
    assert_eq!(f.distribution().to_string(), "constant(3)");
    assert_eq!(learned.records, 20);
}

#[test]
fn conditional_cases_and_by_groups_are_judged_at_the_start() {
    let door = door_crossing().expect("builds");
    // move_to declares 0 when heading through a closed door, else 0.95.
    let mut log = vec![Event::var(0.0, "door_open", false)];
    let mut t = 1.0;
    for i in 0..40 {
        let through = i % 4 == 0;
        let dest = if through { 2 } else { 1 };
        log.push(Event::start(t, "move_to").with_param("destination", dest));
        let (d, outcome) = if through || i % 10 == 1 {
            // The declared failure runtime is uniform(1, 3).
            (
                1.2 + f64::from(i % 9) * 0.2,
                LoggedOutcome::Failure { mode: None },
            )
        } else {
            // The declared success runtime is uniform(4, 6).
            (4.1 + f64::from(i % 19) * 0.1, LoggedOutcome::Success)
        };
        log.push(Event::end(t + d, "move_to", outcome));
        t += 10.0;
    }
    let opts = LearnOptions {
        by: Some("destination".into()),
        ..LearnOptions::default()
    };
    let learned = learn(numbered(log), Some(&door), opts).expect("learns");
    let m = learned.plp("move_to").expect("learned");
    assert_eq!(m.cases.len(), 2, "{:?}", m.cases);
    assert_eq!((m.cases[0].runs, m.cases[0].successes), (10, 0));
    assert_eq!((m.cases[1].runs, m.cases[1].successes), (30, 26));
    // 26 of 30 against the declared 0.95: inside the interval, no flag.
    assert!(m.flags.is_empty(), "{:?}", m.flags);
    let by = m.by.as_ref().expect("groups");
    let groups: Vec<(String, u64)> = by
        .groups
        .iter()
        .map(|g| (g.value.map(|v| v.to_string()).unwrap_or_default(), g.runs))
        .collect();
    assert_eq!(groups, [("1".to_string(), 30), ("2".to_string(), 10)]);
}

#[test]
fn observations_are_judged_against_the_ground_truth_the_log_reports() {
    let door = door_crossing().expect("builds");
    let mut log = vec![Event::var(0.0, "robot_location", 1)];
    for i in 0..20 {
        let t = 1.0 + f64::from(i) * 10.0;
        let open = i % 2 == 0;
        log.push(Event::var(t, "door_open", open));
        log.push(Event::start(t, "is_door_open"));
        // Wrong once in every five observations.
        let seen = if i % 5 == 0 { !open } else { open };
        log.push(Event::end(t + 1.5, "is_door_open", LoggedOutcome::Success).with_observed(seen));
    }
    let learned = learn(numbered(log), Some(&door), LearnOptions::default()).expect("learns");
    let o = learned.plp("is_door_open").expect("learned");
    let obs = o.observation.as_ref().expect("an observe PLP");
    assert_eq!(obs.judged, 20);
    let correct = obs.correct.expect("judged");
    assert_eq!(correct.estimate, 0.8);
    // Declared 0.98: 16 of 20 is below its interval.
    assert!(
        o.flags.iter().any(|f| f.field == "correct"),
        "{:?}",
        o.flags
    );
}

#[test]
fn without_the_ground_truth_in_the_log_nothing_is_judged() {
    let door = door_crossing().expect("builds");
    let log = vec![
        Event::start(1.0, "is_door_open"),
        Event::end(2.5, "is_door_open", LoggedOutcome::Success).with_observed(true),
    ];
    let learned = learn(numbered(log), Some(&door), LearnOptions::default()).expect("learns");
    let obs = learned.plps[0]
        .observation
        .as_ref()
        .expect("an observe PLP");
    assert_eq!((obs.judged, obs.correct), (0, None));
}

#[test]
fn names_the_system_lacks_are_refused_with_a_suggestion() {
    let door = door_crossing().expect("builds");
    for (event, needle) in [
        (Event::start(1.0, "open_dor"), "did you mean `open_door`?"),
        (
            Event::start(1.0, "move_to").with_param("destnation", 1),
            "did you mean `destination`?",
        ),
        (
            Event::var(1.0, "door_opn", true),
            "did you mean `door_open`?",
        ),
        (
            Event::end(1.0, "open_door", LoggedOutcome::failure("stuk")),
            "did you mean `stuck`?",
        ),
    ] {
        let err = learn(numbered(vec![event]), Some(&door), LearnOptions::default())
            .expect_err("refused");
        let d = err.iter().next().expect("a diagnostic");
        assert_eq!(d.code, Code::LogUnknownName, "{d}");
        assert!(d.to_string().contains(needle), "{d}");
        assert!(d.message.starts_with("record 1:"), "{d}");
    }
}

#[test]
fn the_prior_pulls_the_estimate_towards_the_declaration() {
    let door = door_crossing().expect("builds");
    let mut log = Vec::new();
    for i in 0..10 {
        let t = f64::from(i) * 10.0;
        log.push(Event::start(t, "open_door"));
        log.push(Event::end(
            t + 3.0,
            "open_door",
            if i < 5 {
                LoggedOutcome::Success
            } else {
                LoggedOutcome::failure("stuck")
            },
        ));
    }
    let opts = LearnOptions {
        prior_weight: Some(90.0),
        ..LearnOptions::default()
    };
    let learned = learn(numbered(log), Some(&door), opts).expect("learns");
    let post = learned.plps[0].posterior.expect("a posterior");
    // Beta(81 + 5, 9 + 5): mean 86 / 100.
    assert!((post.estimate - 0.86).abs() < 1e-12, "{post:?}");
    assert!(post.lower < 0.86 && 0.86 < post.upper);
    let bad = LearnOptions {
        prior_weight: Some(-1.0),
        ..LearnOptions::default()
    };
    let err = learn(numbered(Vec::new()), Some(&door), bad).expect_err("refused");
    assert_eq!(err.iter().next().map(|d| d.code), Some(Code::LogOption));
}
