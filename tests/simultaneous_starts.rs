//! A concurrent node starts its successors together: a PLP that must run
//! alongside another (`parallel`) is judged once both have started,
//! whatever order the successors are listed in and whatever order the
//! engines take the zero-time steps of that instant in. The same system is
//! written three ways: with the builder, with the macros and in the
//! original tool's XML format; each is checked with the statistical and
//! the symbolic engine, in both orders.
//!
//! `grasp` (success 0.8, else `slip`; runtime uniform(1, 2), failure
//! runtime uniform(0.5, 1)) must run in parallel with `hold_arm_steady`.
//! When `hold_arm_steady` always outlasts `grasp` (uniform(3, 4)), the
//! parallel requirement always holds: `grasp.trap_concurrent_0` is never
//! reached and `grasp` succeeds with probability exactly 0.8. When it is
//! always shorter (uniform(0.5, 0.9)), every successful run of `grasp`
//! (still in `main` after 1) loses its partner: the trap is reached with
//! probability exactly 0.8.

use plp::prelude::*;

/// The successors of the concurrent node, in the two orders.
const ORDERS: [[&str; 2]; 2] = [["do_grasp", "steady"], ["steady", "do_grasp"]];

/// The partner outlasts `grasp`, or ends before it.
const LONGER: (f64, f64) = (3.0, 4.0);
const SHORTER: (f64, f64) = (0.5, 0.9);

const TRAP: &str = "Pr[<=60](<> grasp.trap_concurrent_0)";
const SUCCESS: &str = "Pr[<=60](<> grasp.succeeded)";

fn builder_system(order: [&str; 2], partner: (f64, f64)) -> System {
    System::builder("grasping")
        .bool_var("holding", false)
        .plp(
            Plp::achieve("grasp")
                .parallel_with("hold_arm_steady")
                .goal("holding = true")
                .success(0.8)
                .failure_mode("slip", 0.2)
                .runtime(Distribution::uniform(1.0, 2.0))
                .failure_runtime(Distribution::uniform(0.5, 1.0)),
        )
        .plp(Plp::achieve("hold_arm_steady").runtime(Distribution::uniform(partner.0, partner.1)))
        .graph(
            ControlGraph::builder("fetch")
                .concurrent("grasp_phase", |c| c.targets(order))
                .launcher("do_grasp", |l| l.run("grasp"))
                .launcher("steady", |l| l.run("hold_arm_steady")),
        )
        .build()
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The same system in the original tool's format: a `node_concurrent`
/// whose successors start their PLPs with `wait_time="0"`, and a
/// `<module concurrency_type="parallel">`.
fn xml_system(order: [&str; 2], partner: (f64, f64)) -> System {
    let runtime = |lo: f64, hi: f64| {
        format!(
            r#"<runtime_given_success><distribution><uniform><lower_bound value="{lo}"/><upper_bound value="{hi}"/></uniform></distribution></runtime_given_success>"#
        )
    };
    let achieve = |name: &str, body: &str| {
        format!(
            r#"<?xml version="1.0" encoding="utf-8"?>
<plps:achieve_plp name="{name}" version="1.0" glue_file_location="" xmlns:plps="PLP-schemas">
  <parameters><execution_parameters/><input_parameters/><output_parameters/><non_observable/></parameters>
  <variables><var name="holding" type="boolean"/><var name="steady" type="boolean"/></variables>
  <constants/><required_resources/><preconditions/><concurrency_conditions/>
  {body}
</plps:achieve_plp>"#
        )
    };
    let grasp = achieve(
        "grasp",
        &format!(
            r#"<concurrent_modules><module name="hold_arm_steady" concurrency_type="parallel"/></concurrent_modules>
  <side_effects/><progress_measures/>
  <achievement_goal><formula_condition key_description="holding"><expression value="holding"/><operator type="="/><expression value="TRUE"/></formula_condition></achievement_goal>
  <success_probability><conditional_probability><formula_condition key_description="always"><expression value="TRUE"/><operator type="="/><expression value="TRUE"/></formula_condition><probability value="0.8"/></conditional_probability></success_probability>
  {}
  <failure_modes><failure_mode><formula_condition key_description="slip"><expression value="holding"/><operator type="="/><expression value="FALSE"/></formula_condition><conditional_probability><formula_condition key_description="always"><expression value="TRUE"/><operator type="="/><expression value="TRUE"/></formula_condition><probability value="0.2"/></conditional_probability></failure_mode></failure_modes>
  <runtime_given_failure><distribution><uniform><lower_bound value="0.5"/><upper_bound value="1"/></uniform></distribution></runtime_given_failure>"#,
            runtime(1.0, 2.0)
        ),
    );
    let hold = achieve(
        "hold_arm_steady",
        &format!(
            r#"<concurrent_modules/><side_effects/><progress_measures/>
  <achievement_goal><formula_condition key_description="steady"><expression value="steady"/><operator type="="/><expression value="TRUE"/></formula_condition></achievement_goal>
  <success_probability/>
  {}
  <failure_modes/><runtime_given_failure/>"#,
            runtime(partner.0, partner.1)
        ),
    );
    let node = |name: &str, plp: &str| {
        format!(
            r#"<node_sequential node_name="{name}" start_policy="any_predecessor_done" next_node_name=""><run_plp plp_name="{plp}" wait_time="0"></run_plp></node_sequential>"#
        )
    };
    let graph = format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<control_graph>
<root root_name="grasp_phase"/>
<node_concurrent node_name="grasp_phase" start_policy="any_predecessor_done">
  <run_node node_name="{}"/>
  <run_node node_name="{}"/>
</node_concurrent>
{}
{}
</control_graph>"#,
        order[0],
        order[1],
        node("do_grasp", "grasp"),
        node("steady", "hold_arm_steady")
    );
    let config = r#"<?xml version="1.0" encoding="UTF-8"?>
<configurations>
<setting name="precision_multiplier_for_numbers_and_time" value="10"/>
<variable name="holding" min_value="FALSE" max_value="TRUE" value="FALSE"/>
<variable name="steady" min_value="FALSE" max_value="TRUE" value="FALSE"/>
</configurations>"#;
    let project = plp::xml::load_project_from_strs(
        &[(&grasp, "grasp.xml"), (&hold, "hold_arm_steady.xml")],
        (&graph, "control_graph.xml"),
        (config, "configurations.xml"),
        "grasping",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    project.system
}

/// The same system with the macros, in both orders.
mod with_macros {
    #![allow(missing_docs, dead_code)]

    #[plp::world]
    pub struct Arm {
        pub holding: bool,
    }

    #[plp::plp(achieve, world = Arm,
        parallel(hold_arm_steady),
        goal(holding = true),
        success = 0.8,
        failure(slip = 0.2),
        runtime = uniform(1.0, 2.0),
        failure_runtime = uniform(0.5, 1.0))]
    pub fn grasp() {}

    #[plp::plp(achieve, world = Arm, runtime = uniform(3.0, 4.0))]
    pub fn hold_arm_steady() {}

    plp::control_graph! {
        pub grasp_first(world = Arm, name = "fetch") {
            concurrent grasp_phase { start do_grasp; start steady; }
            launcher do_grasp { run grasp; }
            launcher steady { run hold_arm_steady; }
        }
    }

    plp::control_graph! {
        pub steady_first(world = Arm, name = "fetch") {
            concurrent grasp_phase { start steady; start do_grasp; }
            launcher do_grasp { run grasp; }
            launcher steady { run hold_arm_steady; }
        }
    }

    plp::system! {
        #[verify("Pr[<=60](<> grasp.trap_concurrent_0) <= 0.01")]
        #[verify(estimate = "Pr[<=60](<> grasp.succeeded)", within = 0.75..=0.85)]
        pub fn grasping_grasp_first {
            world: Arm,
            plps: [grasp, hold_arm_steady],
            graphs: [grasp_first],
        }
    }

    plp::system! {
        #[verify("Pr[<=60](<> grasp.trap_concurrent_0) <= 0.01")]
        #[verify(estimate = "Pr[<=60](<> grasp.succeeded)", within = 0.75..=0.85)]
        pub fn grasping_steady_first {
            world: Arm,
            plps: [grasp, hold_arm_steady],
            graphs: [steady_first],
        }
    }
}

/// `Pr[<=60](<> p)` with a fixed number of runs: the runs where `p` held.
fn runs_where(system: &System, query: &str) -> (u64, u64) {
    let bounded = query.replacen("<=60]", "<=60; 2000]", 1);
    let r = plp::check(system, &bounded, &CheckOptions::default())
        .unwrap_or_else(|e| panic!("{e}"))
        .into_statistical()
        .unwrap_or_else(|a| panic!("not estimated: {a}"));
    (r.successes, r.runs)
}

fn symbolic(system: &System, query: &str) -> bool {
    let answer =
        plp::check(system, query, &CheckOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let holds = answer.verdict().holds();
    holds.unwrap_or_else(|| panic!("`{query}` undecided: {answer}"))
}

/// Checks one form of the system: with the longer partner the trap is
/// never reached and `grasp` succeeds with probability 0.8 (SMC), and the
/// symbolic engine proves the trap unreachable; with the shorter partner
/// the trap is reached exactly when `grasp` takes its success branch.
fn check_form(make: impl Fn([&str; 2], (f64, f64)) -> System) {
    for order in ORDERS {
        let longer = make(order, LONGER);
        let (trapped, runs) = runs_where(&longer, TRAP);
        assert_eq!(trapped, 0, "{order:?}: {trapped} of {runs} runs trapped");
        let (ok, runs) = runs_where(&longer, SUCCESS);
        let p = ok as f64 / runs as f64;
        assert!((p - 0.8).abs() < 0.04, "{order:?}: success {p}");
        assert!(
            symbolic(&longer, "A[] !grasp.trap_concurrent_0"),
            "{order:?}: the trap is reachable"
        );
        assert!(symbolic(&longer, "E<> grasp.succeeded"), "{order:?}");

        let shorter = make(order, SHORTER);
        let (trapped, runs) = runs_where(&shorter, TRAP);
        let p = trapped as f64 / runs as f64;
        assert!((p - 0.8).abs() < 0.04, "{order:?}: trapped in {p} of runs");
        assert!(
            symbolic(&shorter, "E<> grasp.trap_concurrent_0"),
            "{order:?}"
        );
        assert!(!symbolic(&shorter, "E<> grasp.succeeded"), "{order:?}");
    }
}

#[test]
fn builder_form_starts_both_together() {
    check_form(builder_system);
}

#[test]
fn original_format_starts_both_together() {
    check_form(xml_system);
}

#[test]
fn both_orders_give_the_same_probabilities() {
    // The order of the successors changes the order of the zero-time steps
    // (and so which random numbers each run draws), never the outcome:
    // both orders estimate the same probability, within sampling error
    // (2000 runs each: a standard deviation of 0.009 for p = 0.8).
    for partner in [LONGER, SHORTER] {
        let [a, b] = ORDERS.map(|o| {
            let (k, n) = runs_where(&builder_system(o, partner), TRAP);
            k as f64 / n as f64
        });
        assert!((a - b).abs() < 0.04, "{partner:?}: {a} vs {b}");
    }
}

#[test]
fn macro_form_starts_both_together() {
    for system in [
        with_macros::grasping_grasp_first(),
        with_macros::grasping_steady_first(),
    ] {
        let (trapped, _) = runs_where(&system, TRAP);
        assert_eq!(trapped, 0);
        assert!(symbolic(&system, "A[] !grasp.trap_concurrent_0"));
    }
}

#[test]
fn the_exported_model_judges_on_settled_instants() {
    // The UPPAAL file carries the same encoding: `check` is urgent and
    // left on the `settle` broadcast.
    let model =
        Analysis::new(builder_system(ORDERS[0], LONGER), &[TRAP]).unwrap_or_else(|e| panic!("{e}"));
    let mut out = Vec::new();
    model
        .write_uppaal(&mut out, &plp::uppaal::WriteOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let text = String::from_utf8(out).unwrap_or_default();
    assert!(text.contains("broadcast chan settle;"), "{text}");
    assert!(text.contains("settle!") && text.contains("settle?"));
    let report = plp::uppaal::check_document(&text);
    assert!(!report.has_errors(), "{report}");
}
