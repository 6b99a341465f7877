//! The monitor against hand-written logs: one test per kind of violation
//! (reported at the right time, for the right PLP, with the numbers in the
//! message) and clean logs that report nothing; conditional cases chosen
//! at start; overlapping runs paired by id; the drift test on long runs;
//! and the fast path used directly.

use plp_core::prelude::*;
use plp_logs::monitor::{Monitor, Violation, ViolationKind};
use plp_logs::{Event, LoggedOutcome};
use rand::Rng;
use rand_pcg::Pcg64;

/// A small cell: a door, an arm, a power bus, and PLPs with every kind of
/// requirement.
fn cell() -> System {
    System::builder("cell")
        .int_var("loc", 0..=5, 0)
        .int_var("battery", 0..=100, 80)
        .bool_var("door_open", false)
        .int_var("seen", 0..=3, 0)
        .constant("doorway", 3)
        .resource("arm")
        .resource_with_capacity("power", 10)
        .plp(
            Plp::achieve("open_door")
                .precondition("loc == doorway && !door_open")
                .requires_exclusive("arm")
                .goal("door_open = true")
                .success(0.9)
                .failure_mode("stuck", 0.1)
                .runtime(Distribution::uniform(2.0, 5.0)),
        )
        .plp(
            Plp::achieve("grasp")
                .requires_exclusive("arm")
                .concurrency_condition("battery > 20")
                .success(0.8)
                .failure_mode("slip", 0.2)
                .runtime(Distribution::uniform(1.0, 2.0))
                .failure_runtime(Distribution::constant(0.5)),
        )
        .plp(
            Plp::achieve("drive")
                .input("destination", VarType::Int { lo: 0, hi: 5 })
                .parallel_with("localize")
                .mutex_with("grasp")
                .goal("loc = destination")
                .success_given("destination == doorway && door_open", 0)
                .success(0.95)
                .runtime_given("destination > doorway", Distribution::uniform(10.0, 20.0))
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(
            Plp::achieve("localize")
                .success(0.99)
                .runtime(Distribution::exponential(0.1)),
        )
        .plp(
            Plp::observe("scan")
                .output("seen")
                .ground_truth("loc")
                .failure_to_observe(0.05)
                .correct(0.9)
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(
            Plp::achieve("calibrate")
                .complete_mutex()
                .success(1)
                .runtime(Distribution::constant(1.0)),
        )
        .plp(
            Plp::achieve("charge")
                .requires_quantity("power", 6)
                .success(1)
                .runtime(Distribution::uniform(1.0, 3.0)),
        )
        .build()
        .expect("the cell builds")
}

/// Feeds events, returning every violation with the index of its event.
fn run(m: &mut Monitor<'_>, events: &[Event]) -> Vec<(usize, Violation)> {
    let mut out = Vec::new();
    for (i, e) in events.iter().enumerate() {
        out.extend(m.event(e).iter().cloned().map(|v| (i, v)));
    }
    out
}

fn only(vs: &[(usize, Violation)]) -> &Violation {
    assert_eq!(vs.len(), 1, "one violation expected: {vs:#?}");
    &vs[0].1
}

fn ok() -> LoggedOutcome {
    LoggedOutcome::Success
}

#[test]
fn a_clean_log_reports_nothing() {
    let system = cell();
    let mut m = Monitor::new(&system);
    assert!(m.diagnostics().is_empty(), "{:?}", m.diagnostics());
    let events = [
        Event::start(0.0, "localize"),
        Event::start(0.5, "drive").with_param("destination", 3),
        Event::end(2.0, "drive", ok()).with_var("loc", 3),
        Event::start(2.0, "open_door"),
        Event::end(5.5, "open_door", LoggedOutcome::failure("stuck")),
        Event::start(6.0, "open_door"),
        Event::end(8.0, "open_door", ok()).with_var("door_open", true),
        Event::end(9.0, "localize", ok()),
        Event::start(9.0, "scan"),
        Event::end(10.5, "scan", ok()).with_observed(3),
        Event::start(11.0, "grasp"),
        Event::var(11.5, "battery", 50),
        Event::end(11.5, "grasp", LoggedOutcome::failure("slip")),
        Event::start(12.0, "charge"),
        Event::end(14.0, "charge", ok()),
        Event::start(20.0, "calibrate"),
        Event::end(21.0, "calibrate", ok()),
        Event::start(22.0, "grasp"),
        Event::end(22.5, "grasp", LoggedOutcome::Failure { mode: None }),
    ];
    let vs = run(&mut m, &events);
    assert!(vs.is_empty(), "{vs:#?}");
    assert!(m.finish(30.0).is_empty());
    assert_eq!(m.violations_so_far(), 0);
}

#[test]
fn a_false_precondition_is_reported_with_the_values_it_read() {
    let system = cell();
    let mut m = Monitor::new(&system);
    let vs = run(
        &mut m,
        &[
            Event::var(1.0, "loc", 2),
            Event::start(4.0, "open_door"),
            Event::end(7.0, "open_door", ok()),
        ],
    );
    let v = only(&vs);
    assert_eq!(vs[0].0, 1);
    assert_eq!(
        (v.t, v.plp.as_str(), v.kind),
        (4.0, "open_door", ViolationKind::Precondition)
    );
    assert!(
        v.message.contains("`loc == doorway && !door_open` false"),
        "{}",
        v.message
    );
    assert!(v.message.contains("loc = 2"), "{}", v.message);
    assert!(v.message.contains("door_open = false"), "{}", v.message);
    assert!(v.message.contains("t = 4"), "{}", v.message);
}

#[test]
fn vars_of_a_start_apply_before_its_preconditions() {
    let system = cell();
    let mut m = Monitor::new(&system);
    let vs = run(
        &mut m,
        &[
            Event::start(0.0, "open_door").with_var("loc", 3),
            Event::end(3.0, "open_door", ok()).with_var("door_open", true),
            Event::start(4.0, "open_door"),
        ],
    );
    let v = only(&vs);
    assert_eq!(vs[0].0, 2);
    assert_eq!(v.kind, ViolationKind::Precondition);
    assert!(v.message.contains("door_open = true"), "{}", v.message);
}

#[test]
fn runtimes_outside_their_support_are_reported() {
    let system = cell();
    let mut m = Monitor::new(&system);
    let vs = run(
        &mut m,
        &[
            Event::var(0.0, "loc", 3),
            Event::start(0.0, "open_door"),
            Event::end(7.0, "open_door", ok()),
            Event::start(10.0, "grasp"),
            Event::end(10.25, "grasp", LoggedOutcome::failure("slip")),
            Event::start(11.0, "grasp"),
            Event::end(11.5, "grasp", ok()),
        ],
    );
    assert_eq!(vs.len(), 3, "{vs:#?}");
    let (i, long) = &vs[0];
    assert_eq!(*i, 2);
    assert_eq!((long.t, long.plp.as_str()), (7.0, "open_door"));
    assert_eq!(long.kind, ViolationKind::RuntimeTooLong);
    assert!(
        long.message.contains("ran 7 time units")
            && long.message.contains("uniform(2, 5) allows at most 5"),
        "{}",
        long.message
    );
    // The failure runtime constant(0.5) for a slip.
    let (_, short) = &vs[1];
    assert_eq!(
        (short.t, short.kind),
        (10.25, ViolationKind::RuntimeTooShort)
    );
    assert!(
        short.message.contains("ran 0.25 time units")
            && short
                .message
                .contains("failure runtime constant(0.5) allows at least 0.5"),
        "{}",
        short.message
    );
    // A success of 0.5 under the success runtime uniform(1, 2).
    let (_, short) = &vs[2];
    assert_eq!(short.kind, ViolationKind::RuntimeTooShort);
    assert!(
        short.message.contains("uniform(1, 2) allows at least 1"),
        "{}",
        short.message
    );
}

#[test]
fn runtimes_on_the_bounds_pass_within_the_tolerance() {
    let system = cell();
    let mut m = Monitor::new(&system);
    // 12.5 + 5 computed with rounding: 0.1 + 0.2 style.
    let t0 = 0.1 + 0.2;
    let vs = run(
        &mut m,
        &[
            Event::var(0.0, "loc", 3),
            Event::start(t0, "open_door"),
            Event::end(5.3, "open_door", ok()),
            Event::start(6.0, "grasp"),
            Event::end(6.5, "grasp", LoggedOutcome::failure("slip")),
        ],
    );
    assert!(vs.is_empty(), "{vs:#?}");
}

#[test]
fn the_runtime_case_is_the_one_that_held_at_start() {
    let system = cell();
    let mut m = Monitor::new(&system);
    // destination 5 > doorway: uniform(10, 20), chosen at start even though
    // the parameter alone decides it; a drive of 15 is fine.
    let vs = run(
        &mut m,
        &[
            Event::start(0.0, "localize"),
            Event::start(0.0, "drive").with_param("destination", 5),
            Event::end(15.0, "drive", ok()),
            Event::start(15.0, "drive").with_param("destination", 1),
            Event::end(30.0, "drive", ok()),
        ],
    );
    let v = only(&vs);
    assert_eq!(v.kind, ViolationKind::RuntimeTooLong);
    assert!(v.message.contains("ran 15 time units"), "{}", v.message);
    assert!(v.message.contains("uniform(1, 2)"), "{}", v.message);
    assert!(v.message.contains("(case `true`)"), "{}", v.message);
}

#[test]
fn the_probability_case_is_chosen_at_start_not_at_the_end() {
    let system = cell();
    let mut m = Monitor::new(&system);
    // At the start the door is open: success has probability 0 for the
    // doorway, so a success is impossible even though the door closes later.
    let vs = run(
        &mut m,
        &[
            Event::var(0.0, "door_open", true),
            Event::start(0.0, "localize"),
            Event::start(1.0, "drive").with_param("destination", 3),
            Event::var(1.5, "door_open", false),
            Event::end(2.5, "drive", ok()),
        ],
    );
    let v = only(&vs);
    assert_eq!(
        (v.t, v.plp.as_str(), v.kind),
        (2.5, "drive", ViolationKind::UnknownOutcome)
    );
    assert!(
        v.message.contains("success probability is 0")
            && v.message.contains("destination == doorway && door_open"),
        "{}",
        v.message
    );
}

#[test]
fn impossible_outcomes_are_reported() {
    let system = cell();
    let mut m = Monitor::new(&system);
    let vs = run(
        &mut m,
        &[
            // An end with no start.
            Event::end(1.0, "grasp", ok()),
            // A failure mode that grasp lacks.
            Event::start(2.0, "grasp"),
            Event::end(2.5, "grasp", LoggedOutcome::failure("dropped")),
            // An observation outside the output's type int[0, 3].
            Event::start(3.0, "scan"),
            Event::end(4.0, "scan", ok()).with_observed(7),
            // A second start of a running PLP.
            Event::start(5.0, "charge"),
            Event::start(6.0, "charge"),
            Event::end(7.0, "charge", ok()),
        ],
    );
    let kinds: Vec<_> = vs.iter().map(|(i, v)| (*i, v.kind)).collect();
    assert_eq!(
        kinds,
        [
            (0, ViolationKind::UnknownOutcome),
            (2, ViolationKind::UnknownOutcome),
            (4, ViolationKind::UnknownOutcome),
            (6, ViolationKind::UnknownOutcome),
        ]
    );
    assert!(
        vs[0].1.message.contains("no run of it is running"),
        "{}",
        vs[0].1.message
    );
    assert!(
        vs[1].1.message.contains("`dropped`") && vs[1].1.message.contains("slip"),
        "{}",
        vs[1].1.message
    );
    assert!(
        vs[2].1.message.contains("observes 7") && vs[2].1.message.contains("int[0, 3]"),
        "{}",
        vs[2].1.message
    );
    assert!(
        vs[3].1.message.contains("starts again at t = 6") && vs[3].1.message.contains("from t = 5"),
        "{}",
        vs[3].1.message
    );
    assert_eq!(vs[3].1.plp, "charge");
    // A general failure and the reserved failures are known outcomes.
    let vs = run(
        &mut m,
        &[
            Event::start(10.0, "grasp"),
            Event::end(10.5, "grasp", LoggedOutcome::failure("general")),
            Event::start(11.0, "grasp"),
            Event::end(11.0, "grasp", LoggedOutcome::failure("concurrent_0")),
        ],
    );
    assert!(vs.is_empty(), "{vs:#?}");
}

#[test]
fn a_concurrency_condition_is_judged_when_its_variable_changes() {
    let system = cell();
    let mut m = Monitor::new(&system);
    let vs = run(
        &mut m,
        &[
            // Not running: the battery may be low.
            Event::var(0.0, "battery", 10),
            Event::var(1.0, "battery", 60),
            Event::start(2.0, "grasp"),
            Event::var(2.5, "battery", 15),
            // Reported once per run.
            Event::var(2.6, "battery", 12),
            Event::end(3.0, "grasp", ok()),
            // At start.
            Event::start(4.0, "grasp"),
            Event::end(5.0, "grasp", ok()),
        ],
    );
    assert_eq!(vs.len(), 2, "{vs:#?}");
    let (i, v) = &vs[0];
    assert_eq!((*i, v.t, v.plp.as_str()), (3, 2.5, "grasp"));
    assert_eq!(v.kind, ViolationKind::Concurrency);
    assert!(
        v.message.contains("`battery > 20` false") && v.message.contains("battery = 15"),
        "{}",
        v.message
    );
    assert!(v.message.contains("since t = 2"), "{}", v.message);
    let (i, v) = &vs[1];
    assert_eq!((*i, v.kind), (6, ViolationKind::Concurrency));
    assert!(v.message.contains("battery = 12"), "{}", v.message);
}

#[test]
fn parallel_and_mutex_modules_are_checked_in_either_order() {
    let system = cell();
    let mut m = Monitor::new(&system);
    let vs = run(
        &mut m,
        &[
            // drive needs localize running.
            Event::start(0.0, "drive").with_param("destination", 1),
            Event::end(1.5, "drive", ok()),
            // localize ends while drive runs.
            Event::start(2.0, "localize"),
            Event::start(2.0, "drive").with_param("destination", 2),
            Event::end(3.0, "localize", ok()),
            Event::end(3.5, "drive", ok()),
            // grasp (mutex of drive) starts while drive runs.
            Event::start(4.0, "localize"),
            Event::start(4.0, "drive").with_param("destination", 2),
            Event::start(4.5, "grasp"),
            Event::end(5.5, "grasp", ok()),
            Event::end(5.5, "drive", ok()),
            // drive starts while grasp runs.
            Event::start(6.0, "grasp"),
            Event::start(6.0, "drive").with_param("destination", 2),
            Event::end(7.5, "grasp", ok()),
            Event::end(7.5, "drive", ok()),
        ],
    );
    let got: Vec<_> = vs
        .iter()
        .map(|(i, v)| (*i, v.plp.as_str(), v.kind))
        .collect();
    assert_eq!(
        got,
        [
            (0, "drive", ViolationKind::Concurrency),
            (4, "drive", ViolationKind::Concurrency),
            (8, "drive", ViolationKind::Concurrency),
            (12, "drive", ViolationKind::Concurrency),
        ],
        "{vs:#?}"
    );
    assert!(
        vs[0]
            .1
            .message
            .contains("parallel module `localize` is not running")
    );
    assert!(
        vs[1]
            .1
            .message
            .contains("parallel module `localize` ends at t = 3"),
        "{}",
        vs[1].1.message
    );
    assert!(
        vs[2]
            .1
            .message
            .contains("mutex module `grasp` starts at t = 4.5")
    );
    assert!(vs[3].1.message.contains("mutex module `grasp` is running"));
}

#[test]
fn complete_mutex_allows_nothing_alongside() {
    let system = cell();
    let mut m = Monitor::new(&system);
    let vs = run(
        &mut m,
        &[
            Event::start(0.0, "localize"),
            Event::start(1.0, "calibrate"),
            Event::end(2.0, "calibrate", ok()),
            Event::end(3.0, "localize", ok()),
            Event::start(4.0, "calibrate"),
            Event::start(4.5, "charge"),
            Event::end(5.0, "calibrate", ok()),
            Event::end(6.0, "charge", ok()),
        ],
    );
    let got: Vec<_> = vs.iter().map(|(i, v)| (*i, v.t, v.kind)).collect();
    assert_eq!(
        got,
        [
            (1, 1.0, ViolationKind::Concurrency),
            (5, 4.5, ViolationKind::Concurrency)
        ]
    );
    assert!(vs.iter().all(|(_, v)| v.plp == "calibrate"));
    assert!(
        vs[0].1.message.contains("`localize` is running"),
        "{}",
        vs[0].1.message
    );
    assert!(
        vs[1].1.message.contains("`charge` starts at t = 4.5"),
        "{}",
        vs[1].1.message
    );
}

#[test]
fn resources_over_capacity_name_their_holders() {
    let system = cell();
    let mut m = Monitor::new(&system);
    let vs = run(
        &mut m,
        &[
            Event::var(0.0, "loc", 3),
            Event::start(0.0, "open_door"),
            Event::start(1.0, "grasp"),
            Event::end(2.0, "grasp", ok()),
            Event::end(3.0, "open_door", ok()),
            // Given back: grasp may take the arm again.
            Event::start(4.0, "grasp"),
            Event::end(5.0, "grasp", ok()),
            // power: capacity 10, charge takes 6 (two runs with ids).
            Event::start(6.0, "charge").with_id("a"),
            Event::start(6.5, "charge").with_id("b"),
            Event::end(7.0, "charge", ok()).with_id("a"),
            Event::end(7.5, "charge", ok()).with_id("b"),
        ],
    );
    let got: Vec<_> = vs
        .iter()
        .map(|(i, v)| (*i, v.plp.as_str(), v.kind))
        .collect();
    assert_eq!(
        got,
        [
            (2, "grasp", ViolationKind::Resource),
            (8, "charge", ViolationKind::Resource)
        ],
        "{vs:#?}"
    );
    let arm = &vs[0].1.message;
    assert!(
        arm.contains("hold 2 of its capacity 1")
            && arm.contains("`open_door` 1")
            && arm.contains("`grasp` 1"),
        "{arm}"
    );
    let power = &vs[1].1.message;
    assert!(
        power.contains("takes 6 of `power`")
            && power.contains("hold 12 of its capacity 10")
            && power.contains("`charge` 6 × 2"),
        "{power}"
    );
}

#[test]
fn overlapping_runs_pair_by_id() {
    let system = cell();
    let mut m = Monitor::new(&system);
    let vs = run(
        &mut m,
        &[
            Event::start(0.0, "scan").with_id("1"),
            Event::start(0.5, "scan").with_id("2"),
            // Run 2 ends first: 1.5 after its start, fine; run 1 after 3.
            Event::end(2.0, "scan", ok()).with_id("2"),
            Event::end(3.0, "scan", ok()).with_id("1"),
            Event::end(3.5, "scan", ok()).with_id("3"),
            Event::start(4.0, "scan").with_id("1"),
            Event::start(4.0, "scan").with_id("1"),
        ],
    );
    let got: Vec<_> = vs.iter().map(|(i, v)| (*i, v.kind)).collect();
    assert_eq!(
        got,
        [
            (3, ViolationKind::RuntimeTooLong),
            (4, ViolationKind::UnknownOutcome),
            (6, ViolationKind::UnknownOutcome)
        ],
        "{vs:#?}"
    );
    assert!(vs[0].1.message.contains("ran 3 time units"));
    assert!(
        vs[1].1.message.contains("with id `3`"),
        "{}",
        vs[1].1.message
    );
    assert!(
        vs[2].1.message.contains("(id `1`) starts again"),
        "{}",
        vs[2].1.message
    );
}

#[test]
fn unknown_names_are_reported_and_the_rest_applies() {
    let system = cell();
    let mut m = Monitor::new(&system);
    let vs = run(
        &mut m,
        &[
            Event::start(0.0, "open_dor"),
            Event::var(1.0, "lco", 3),
            Event::start(2.0, "drive")
                .with_param("destinaton", 4)
                .with_var("loc", 1)
                .with_var("batery", 3),
            Event::end(2.0, "open_dor", ok()),
        ],
    );
    let got: Vec<_> = vs
        .iter()
        .map(|(i, v)| (*i, v.plp.as_str(), v.kind))
        .collect();
    assert_eq!(
        got,
        [
            (0, "open_dor", ViolationKind::UnknownName),
            (1, "", ViolationKind::UnknownName),
            (2, "drive", ViolationKind::UnknownName),
            (2, "drive", ViolationKind::UnknownName),
            (2, "drive", ViolationKind::Concurrency),
            (3, "open_dor", ViolationKind::UnknownName),
        ],
        "{vs:#?}"
    );
    assert!(vs[0].1.message.contains("did you mean `open_door`?"));
    assert!(vs[1].1.message.contains("did you mean `loc`?"));
    assert!(vs[2].1.message.contains("no variable `batery`"));
    assert!(vs[3].1.message.contains("no parameter `destinaton`"));
    // `loc` was applied.
    assert_eq!(m.value(m.var_id("loc").expect("loc")), Some(Value::from(1)));
}

#[test]
fn a_condition_reading_a_missing_name_is_reported_once() {
    // Not validated: a hand-made system whose precondition reads `lights`.
    let mut system = cell();
    system.plps[0]
        .preconditions
        .push("lights && loc >= 0".parse().expect("expr"));
    let mut m = Monitor::new(&system);
    assert_eq!(m.diagnostics().len(), 1);
    let d = m.diagnostics().iter().next().expect("one");
    assert_eq!(d.code.as_str(), "PLP0905");
    assert!(d.message.contains("`lights`"), "{}", d.message);
    let vs = run(
        &mut m,
        &[
            Event::var(0.0, "loc", 3),
            Event::start(0.0, "open_door"),
            Event::end(3.0, "open_door", ok()),
            Event::start(4.0, "open_door"),
        ],
    );
    // Reported at the first start only; the condition counts as holding.
    let got: Vec<_> = vs.iter().map(|(i, v)| (*i, v.kind)).collect();
    assert_eq!(got, [(1, ViolationKind::UnknownName)], "{vs:#?}");
    assert!(
        vs[0].1.message.contains("reads `lights`"),
        "{}",
        vs[0].1.message
    );
}

#[test]
fn finish_reports_runs_past_their_longest_runtime() {
    let system = cell();
    let mut m = Monitor::new(&system);
    let vs = run(
        &mut m,
        &[
            Event::start(0.0, "grasp"),
            Event::start(0.0, "localize"),
            Event::start(1.0, "charge"),
        ],
    );
    assert!(vs.is_empty());
    // grasp: at most 2 (success) or 0.5 (failure); charge: at most 3;
    // localize: exponential, unbounded.
    assert!(m.finish(1.5).is_empty());
    let v = m.finish(3.5).to_vec();
    assert_eq!(v.len(), 1, "{v:#?}");
    assert_eq!((v[0].t, v[0].plp.as_str()), (3.5, "grasp"));
    assert_eq!(v[0].kind, ViolationKind::RuntimeTooLong);
    assert!(
        v[0].message.contains("has run 3.5 time units"),
        "{}",
        v[0].message
    );
    assert!(v[0].message.contains("at most 2"), "{}", v[0].message);
    // Each run once.
    let v = m.finish(10.0).to_vec();
    assert_eq!(v.len(), 1);
    assert_eq!(v[0].plp, "charge");
}

/// A deterministic stream of outcomes with success probability `p`.
fn outcomes(seed: u64, p: f64, n: usize) -> Vec<bool> {
    let mut rng = Pcg64::new(
        0xcafe_f00d_d15e_a5e5 ^ u128::from(seed),
        0x0a02_bdbf_7bb3_c0a7_ac28_fa16_a64a_bf96,
    );
    (0..n)
        .map(|_| ((rng.next_u64() >> 11) as f64) * (1.0 / (1u64 << 53) as f64) < p)
        .collect()
}

fn drifts(m: &mut Monitor<'_>, results: &[bool]) -> Vec<(usize, Violation)> {
    let open = m.plp_id("open_door").expect("open_door");
    let loc = m.var_id("loc").expect("loc");
    m.set_var(0.0, loc, Value::from(3));
    let mut out = Vec::new();
    for (i, &s) in results.iter().enumerate() {
        let t = 10.0 * i as f64;
        assert!(m.start(t, open, &[]).is_empty());
        let o = if s {
            LoggedOutcome::Success
        } else {
            LoggedOutcome::failure("stuck")
        };
        out.extend(m.end(t + 3.0, open, &o).iter().cloned().map(|v| (i, v)));
    }
    out
}

#[test]
fn drift_is_found_in_200_runs_at_half_the_declared_probability() {
    let system = cell();
    let mut m = Monitor::new(&system);
    let results = outcomes(1, 0.5, 200);
    let vs = drifts(&mut m, &results);
    assert!(!vs.is_empty());
    assert!(vs.iter().all(|(_, v)| v.kind == ViolationKind::Drift));
    let (i, v) = &vs[0];
    assert!(*i < 60, "found only after {i} runs");
    assert_eq!(v.plp, "open_door");
    let successes = results[..=*i].iter().filter(|s| **s).count();
    assert!(
        v.message
            .contains(&format!("succeeded {successes} of its last {} runs", i + 1)),
        "{}",
        v.message
    );
    assert!(
        v.message
            .contains("declared 0.9: the success probability is below 0.8")
            && v.message.contains("α = 0.05"),
        "{}",
        v.message
    );
    // The test starts again after a report, and finds it again.
    assert!(vs.len() >= 3, "{}", vs.len());
}

#[test]
fn no_drift_in_2000_runs_at_the_declared_probability() {
    let system = cell();
    let mut m = Monitor::new(&system);
    let vs = drifts(&mut m, &outcomes(2, 0.9, 2000));
    assert!(vs.is_empty(), "{vs:#?}");
}

#[test]
fn false_alarms_stay_rare_over_many_long_logs() {
    // With a fixed α per restarted test, most logs of 2,000 runs would
    // raise a false alarm; spending α keeps it near α over the whole log.
    let system = cell();
    let alarmed = (100..150)
        .filter(|&seed| {
            let mut m = Monitor::new(&system);
            !drifts(&mut m, &outcomes(seed, 0.9, 2000)).is_empty()
        })
        .count();
    assert!(alarmed <= 6, "{alarmed} of 50 logs raised a false alarm");
}

#[test]
fn drift_options_are_checked() {
    let system = cell();
    for bad in [0.0, 0.5, 1.0, -0.1, f64::NAN] {
        let e = Monitor::new(&system).with_alpha(bad).expect_err("bad α");
        assert_eq!(e.code.as_str(), "PLP0907");
    }
    for bad in [0.0, 1.0, f64::INFINITY] {
        let e = Monitor::new(&system)
            .with_drift_delta(bad)
            .expect_err("bad δ");
        assert_eq!(e.code.as_str(), "PLP0907");
    }
    // A wider δ and a smaller α: still found at 50 %.
    let mut m = Monitor::new(&system)
        .with_alpha(0.01)
        .and_then(|m| m.with_drift_delta(0.3))
        .expect("valid options");
    let vs = drifts(&mut m, &outcomes(3, 0.5, 200));
    assert!(!vs.is_empty());
    assert!(vs[0].1.message.contains("below 0.6"), "{}", vs[0].1.message);
}

#[test]
fn the_fast_path_needs_no_names() {
    let system = plp_core::reference::door_crossing().expect("door");
    let mut m = Monitor::new(&system);
    let move_to = m.plp_id("move_to").expect("move_to");
    let look = m.plp_id("is_door_open").expect("is_door_open");
    let open = m.plp_id("open_door").expect("open_door");
    let loc = m.var_id("robot_location").expect("robot_location");
    let door = m.var_id("door_open").expect("door_open");
    assert_eq!(m.plp_id("nope"), None);
    assert_eq!(m.var_id("nope"), None);
    let mut t = 0.0;
    for _ in 0..100 {
        assert!(
            m.start(t, move_to, &[("destination", Value::from(1))])
                .is_empty()
        );
        assert_eq!(m.running(move_to), 1);
        t += 5.0;
        assert!(m.end(t, move_to, &LoggedOutcome::Success).is_empty());
        assert!(m.set_var(t, loc, Value::from(1)).is_empty());
        assert!(m.start(t, look, &[]).is_empty());
        t += 1.5;
        assert!(
            m.end_observed(t, look, &LoggedOutcome::Success, Value::Bool(false))
                .is_empty()
        );
        assert!(m.start(t, open, &[]).is_empty());
        t += 3.0;
        assert!(m.end(t, open, &LoggedOutcome::Success).is_empty());
        assert!(m.set_var(t, door, Value::Bool(true)).is_empty());
        assert!(
            m.start(t, move_to, &[("destination", Value::from(2))])
                .is_empty()
        );
        t += 5.0;
        assert!(m.end(t, move_to, &LoggedOutcome::Success).is_empty());
        assert!(m.set_var(t, loc, Value::from(0)).is_empty());
        assert!(m.set_var(t, door, Value::Bool(false)).is_empty());
    }
    // Moving through the closed door: success probability 0 in that case.
    assert!(
        m.start(t, move_to, &[("destination", Value::from(2))])
            .is_empty()
    );
    let v = m.end(t + 5.0, move_to, &LoggedOutcome::Success);
    assert_eq!(v.len(), 1);
    assert_eq!(v[0].kind, ViolationKind::UnknownOutcome);
    // One run per PLP on the fast path.
    assert!(
        m.start(t, look, &[])
            .iter()
            .any(|v| v.kind == ViolationKind::Precondition)
    );
    let again = m.start(t + 1.0, look, &[]);
    assert!(
        again
            .iter()
            .any(|v| v.kind == ViolationKind::UnknownOutcome)
    );
    assert_eq!(m.running(look), 1);
    assert_eq!(m.violations_so_far(), 4);
}

#[test]
fn outcomes_of_plps_are_read_by_conditions() {
    let system = System::builder("outcomes")
        .bool_var("ready", true)
        .plp(
            Plp::achieve("warm_up")
                .success(0.9)
                .failure_mode("cold", 0.1)
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(
            Plp::achieve("work")
                .precondition("warm_up.succeeded")
                .concurrency_condition("!warm_up.running")
                .success(0.9)
                .runtime(Distribution::uniform(1.0, 10.0)),
        )
        .build()
        .expect("builds");
    let mut m = Monitor::new(&system);
    assert!(m.diagnostics().is_empty(), "{:?}", m.diagnostics());
    let vs = run(
        &mut m,
        &[
            Event::start(0.0, "work"),
            Event::end(2.0, "work", ok()),
            Event::start(3.0, "warm_up"),
            Event::end(4.0, "warm_up", ok()),
            Event::start(5.0, "work"),
            Event::start(6.0, "warm_up"),
            Event::end(7.0, "warm_up", LoggedOutcome::failure("cold")),
            Event::end(8.0, "work", ok()),
            Event::start(9.0, "work"),
        ],
    );
    let got: Vec<_> = vs.iter().map(|(i, v)| (*i, v.kind)).collect();
    assert_eq!(
        got,
        [
            (0, ViolationKind::Precondition),
            (5, ViolationKind::Concurrency),
            (8, ViolationKind::Precondition)
        ],
        "{vs:#?}"
    );
    assert!(
        vs[1].1.message.contains("warm_up.running = true"),
        "{}",
        vs[1].1.message
    );
}

#[test]
fn violations_serialize_with_snake_case_kinds() {
    let v = Violation {
        t: 1.5,
        plp: "grasp".into(),
        kind: ViolationKind::RuntimeTooLong,
        message: "m".into(),
    };
    let json = serde_json::to_string(&v).expect("json");
    assert_eq!(
        json,
        r#"{"t":1.5,"plp":"grasp","kind":"runtime_too_long","message":"m"}"#
    );
    assert_eq!(ViolationKind::UnknownName.to_string(), "unknown_name");
}

#[test]
fn maintain_runs_last_their_delay_and_runtime_and_detect_runs_are_not_timed() {
    let system = System::builder("kinds")
        .bool_var("warm", false)
        .bool_var("holding", true)
        .bool_var("person", false)
        .plp(
            Plp::maintain("heat")
                .maintained("warm")
                .true_after(Distribution::uniform(1.0, 2.0))
                .success(0.9)
                .runtime(Distribution::uniform(3.0, 4.0)),
        )
        .plp(
            Plp::maintain("hold")
                .maintained("holding")
                .initially_true()
                .success_timeout(30.0)
                .success(0.9)
                .runtime(Distribution::constant(30.0)),
        )
        .plp(
            Plp::detect("spot")
                .condition("person")
                .true_positive(0.9)
                .detection_time(Distribution::uniform(0.5, 1.0)),
        )
        .build()
        .expect("builds");
    let mut m = Monitor::new(&system);
    let vs = run(
        &mut m,
        &[
            Event::start(0.0, "heat"),
            Event::end(5.0, "heat", ok()),
            Event::start(10.0, "heat"),
            Event::end(13.5, "heat", ok()),
            // A maintained condition that breaks may end the run any time.
            Event::start(20.0, "heat"),
            Event::end(20.5, "heat", LoggedOutcome::failure("maintained")),
            // Terminations decide how long `hold` lasts; `spot` waits.
            Event::start(30.0, "hold"),
            Event::end(31.0, "hold", ok()),
            Event::start(30.0, "spot"),
            Event::end(300.0, "spot", ok()),
        ],
    );
    let v = only(&vs);
    assert_eq!((v.t, v.kind), (13.5, ViolationKind::RuntimeTooShort));
    assert!(
        v.message.contains("ran 3.5 time units")
            && v.message
                .contains("uniform(3, 4) after its time until true uniform(1, 2)")
            && v.message.contains("at least 4"),
        "{}",
        v.message
    );
}
