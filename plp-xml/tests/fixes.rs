//! One test per bug of the original tool that this crate fixes on purpose
//! (seed-tool-notes §7, §9), named after the fix.

mod common;

use common::*;
use plp_core::Decimal;
use plp_core::diagnostic::Code;
use plp_core::expr::Expr;
use plp_core::model::{Distribution, Given, Join, NodeKind, PlpBody, Termination, VarType};

fn d(s: &str) -> Decimal {
    s.parse().expect("decimal")
}

fn achieve_body(p: &plp_xml::PlpFile) -> &plp_core::model::Achieve {
    match &p.plp.body {
        PlpBody::Achieve(a) => a,
        other => panic!("not achieve: {other:?}"),
    }
}

fn read(text: &str) -> plp_xml::PlpFile {
    match plp_xml::read_plp_str(text, "t.xml") {
        Ok(p) => p,
        Err(e) => panic!("does not read:\n{e}"),
    }
}

fn range_pre(min_incl: bool, max_incl: bool) -> String {
    format!(
        r#"<variables><var name="x" type="integer"/><var name="done" type="boolean"/></variables>
  <preconditions>
    <formula_condition key_description="in range"><expression value="x"/>
      <inside_range><range min_value="1" min_inclusive="{min_incl}" max_value="5" max_inclusive="{max_incl}"/></inside_range>
    </formula_condition>
  </preconditions>"#
    )
}

#[test]
fn range_formula_uses_both_bounds() {
    let cases = [
        (true, true, "x in 1..=5"),
        (true, false, "x in 1..5"),
        (false, true, "1 < x && x <= 5"),
        (false, false, "1 < x && x < 5"),
    ];
    for (lo, hi, want) in cases {
        let p = read(&achieve(
            "a",
            &range_pre(lo, hi),
            &eq("done", "TRUE"),
            &tail(),
        ));
        assert_eq!(p.plp.preconditions[0].to_string(), want);
    }
}

#[test]
fn or_in_goal_is_an_error() {
    let goal = format!("<OR>{}{}</OR>", eq("a", "1"), eq("b", "2"));
    let text = achieve("a", "", &goal, &tail());
    let e = plp_xml::read_plp_str(&text, "t.xml").expect_err("OR is not an assignment");
    let d = find(&e, Code::NotAssignable);
    assert_eq!(line(&d), line_of(&text, "<OR>"));
    assert!(d.message.contains("`<OR>`"), "{d}");
    assert!(
        d.help
            .as_deref()
            .unwrap_or("")
            .contains("treated OR as AND"),
        "{d}"
    );
}

#[test]
fn inequalities_in_goal_are_errors() {
    for op in ["!=", "less", "greater"] {
        let goal = format!(
            r#"<formula_condition key_description=""><expression value="x"/><operator type="{op}"/><expression value="3"/></formula_condition>"#
        );
        let e = plp_xml::read_plp_str(&achieve("a", "", &goal, &tail()), "t.xml").expect_err(op);
        assert!(e.contains(Code::NotAssignable), "{op}: {e}");
    }
    // `<=` / `>=` make the condition true by assigning the bound, as the original did.
    let goal = r#"<formula_condition key_description=""><expression value="x"/><operator type="less_equal"/><expression value="3"/></formula_condition>"#;
    let p = read(&achieve("a", "", goal, &tail()));
    assert_eq!(achieve_body(&p).goal[0].to_string(), "x = 3");
}

#[test]
fn and_goal_assigns_every_part() {
    let goal = format!(
        "<AND>{}{}<not_condition><predicate_condition name=\"busy\"/></not_condition></AND>",
        eq("holding_key", "TRUE"),
        eq("key_location", "at_unknown")
    );
    let p = read(&achieve("a", "", &goal, &tail()));
    let goal: Vec<String> = achieve_body(&p)
        .goal
        .iter()
        .map(ToString::to_string)
        .collect();
    assert_eq!(
        goal,
        [
            "holding_key = true",
            "key_location = at_unknown",
            "busy = false"
        ]
    );
}

fn with_runtime(runtime: &str) -> String {
    achieve(
        "a",
        "",
        &eq("done", "TRUE"),
        &format!(
            r#"<success_probability><probability value="1"/></success_probability>
  <runtime_given_success>{runtime}</runtime_given_success>
  <failure_modes/><runtime_given_failure/>"#
        ),
    )
}

#[test]
fn exponential_rate_is_per_time_unit() {
    let p = read(&with_runtime(
        r#"<distribution><exp><lambda-rate value="0.025"/></exp></distribution>"#,
    ));
    assert_eq!(
        achieve_body(&p).runtime_success,
        Given::Always(Distribution::Exponential { rate: d("0.025") })
    );
    // The precision multiplier does not scale it.
    let cfg = r#"<configurations><setting name="precision_multiplier_for_numbers_and_time" value="1000"/>
      <variable name="done" value="FALSE"/></configurations>"#;
    let text =
        with_runtime(r#"<distribution><exp><lambda-rate value="0.025"/></exp></distribution>"#);
    let proj = ok(&[(&text, "a.xml")], &graph_running(&["a"]), cfg);
    let PlpBody::Achieve(a) = &proj.system.plps[0].body else {
        panic!("achieve")
    };
    assert_eq!(
        a.runtime_success,
        Given::Always(Distribution::Exponential { rate: d("0.025") })
    );
}

#[test]
fn gamma_second_parameter_is_scale() {
    let p = read(&with_runtime(
        r#"<distribution><gamma><k-shape value="9"/><alpha-shape value="0.5"/></gamma></distribution>"#,
    ));
    assert_eq!(
        achieve_body(&p).runtime_success,
        Given::Always(Distribution::Gamma {
            shape: d("9"),
            scale: d("0.5")
        })
    );
    // PLP-repo's name for the same element.
    let p = read(&with_runtime(
        "<distribution><gamma><k-shape value=\"2\"/><\u{398}-scale value=\"3\"/></gamma></distribution>",
    ));
    assert_eq!(
        achieve_body(&p).runtime_success,
        Given::Always(Distribution::Gamma {
            shape: d("2"),
            scale: d("3")
        })
    );
}

#[test]
fn normal_variance_becomes_standard_deviation() {
    let p = read(&with_runtime(
        r#"<distribution><normal><mean value="8"/><variance value="6.25"/></normal></distribution>"#,
    ));
    assert_eq!(
        achieve_body(&p).runtime_success,
        Given::Always(Distribution::Normal {
            mean: d("8"),
            sd: d("2.5")
        })
    );
    assert!(p.decls.warnings.is_empty());
    let p = read(&with_runtime(
        r#"<distribution><normal><mean value="8"/><variance value="5"/></normal></distribution>"#,
    ));
    assert_eq!(
        achieve_body(&p).runtime_success,
        Given::Always(Distribution::Normal {
            mean: d("8"),
            sd: d("2.2360679775")
        })
    );
    assert_eq!(p.decls.warnings.len(), 1, "an inexact root is reported");
}

#[test]
fn other_dist_is_an_error() {
    let text = with_runtime(r#"<distribution><other_dist description="weibull"/></distribution>"#);
    let e = plp_xml::read_plp_str(&text, "t.xml").expect_err("other_dist");
    let d = find(&e, Code::UnsupportedDistribution);
    assert_eq!(line(&d), line_of(&text, "<other_dist"));
}

#[test]
fn conditional_runtimes_all_kept() {
    let p = read(&with_runtime(&format!(
        r#"<conditional_distribution>{}<distribution><uniform><lower_bound value="1"/><upper_bound value="2"/></uniform></distribution></conditional_distribution>
           <conditional_distribution>{}<distribution><uniform><lower_bound value="3"/><upper_bound value="4"/></uniform></distribution></conditional_distribution>"#,
        eq("fast", "TRUE"),
        eq("fast", "FALSE")
    )));
    let Given::Cases(cases) = &achieve_body(&p).runtime_success else {
        panic!("cases")
    };
    assert_eq!(cases.len(), 2);
    assert_eq!(cases[1].when.to_string(), "fast == false");
    assert_eq!(
        cases[1].then,
        Distribution::Uniform {
            lo: d("3"),
            hi: d("4")
        }
    );
}

#[test]
fn general_failure_probability_is_kept() {
    let text = achieve(
        "a",
        "",
        &eq("done", "TRUE"),
        &format!(
            r#"<success_probability><probability value="0.7"/></success_probability>
  {RUNTIME}
  <general_failure_probability><probability value="0.3"/></general_failure_probability>
  <runtime_given_failure/>"#
        ),
    );
    let p = read(&text);
    let a = achieve_body(&p);
    assert_eq!(a.success, Given::Always(d("0.7")));
    assert_eq!(a.general_failure, Some(Given::Always(d("0.3"))));
}

#[test]
fn unconditional_failure_modes_kept_with_conditional_success() {
    let text = achieve(
        "a",
        "",
        &eq("done", "TRUE"),
        &format!(
            r#"<success_probability>
    <conditional_probability>{}<probability value="0.9"/></conditional_probability>
    <conditional_probability>{}<probability value="0.5"/></conditional_probability>
  </success_probability>
  {RUNTIME}
  <failure_modes>
    <failure_mode>{}<probability value="0.05"/></failure_mode>
    <failure_mode><description value="the gripper slips"/><probability value="0.01"/></failure_mode>
  </failure_modes>
  <runtime_given_failure/>"#,
            eq("clear", "TRUE"),
            eq("clear", "FALSE"),
            eq("collision_alert", "TRUE")
        ),
    );
    let p = read(&text);
    let a = achieve_body(&p);
    assert!(matches!(&a.success, Given::Cases(c) if c.len() == 2));
    assert_eq!(a.failure_modes.len(), 2);
    assert_eq!(a.failure_modes[0].name, "failure_0");
    assert_eq!(a.failure_modes[0].probability, Given::Always(d("0.05")));
    assert_eq!(
        a.failure_modes[0].effects[0].to_string(),
        "collision_alert = true"
    );
    // A description (the original crashed on it) is the doc.
    assert_eq!(a.failure_modes[1].doc, "the gripper slips");
    assert!(a.failure_modes[1].effects.is_empty());
}

#[test]
fn all_termination_conditions_kept() {
    let text = achieve(
        "a",
        "",
        &eq("done", "TRUE"),
        &format!(
            r#"<success_termination_condition>{}{}</success_termination_condition>
  <success_probability><probability value="1"/></success_probability>
  {RUNTIME}
  <failure_modes/>
  <failure_termination_condition>{}{}</failure_termination_condition>
  <runtime_given_failure/>"#,
            eq("s1", "TRUE"),
            eq("s2", "TRUE"),
            eq("f1", "TRUE"),
            eq("f2", "TRUE")
        ),
    );
    let p = read(&text);
    let a = achieve_body(&p);
    assert_eq!(a.success_termination.len(), 2);
    assert_eq!(a.failure_termination.len(), 2);
    assert_eq!(a.failure_termination[1].to_string(), "f2 == true");
}

fn detect(goal: &str, terminations: &str) -> String {
    format!(
        r#"<plps:detect_plp name="detect_wall" xmlns:plps="PLP-schemas">
  <detection_goal>{goal}</detection_goal>
  <success_prob_given_condition><probability value="0.95"/></success_prob_given_condition>
  <failure_termination_condition>{terminations}</failure_termination_condition>
</plps:detect_plp>"#
    )
}

#[test]
fn detect_goal_is_loaded() {
    let goal = r#"<formula_condition key_description="close"><expression value="distance"/><operator type="less_equal"/><expression value="1"/></formula_condition>"#;
    let p = read(&detect(
        goal,
        &format!("{}{}", eq("off_road", "TRUE"), eq("stuck", "TRUE")),
    ));
    let PlpBody::Detect(det) = &p.plp.body else {
        panic!("detect")
    };
    assert_eq!(det.condition.to_string(), "distance <= 1");
    assert_eq!(det.true_positive, Given::Always(d("0.95")));
    assert_eq!(
        det.failure_termination.len(),
        2,
        "every termination is kept"
    );
    // An empty failure termination (the original crashed) is fine.
    read(&detect(goal, ""));
}

#[test]
fn version_attribute_optional() {
    let text = simple("a").replace(" version=\"1.0\"", "");
    assert!(!text.contains("version=\"1.0\" xmlns"));
    let p = read(&text);
    assert_eq!(p.plp.name, "a");
}

#[test]
fn files_read_in_sorted_order() {
    let dir = std::env::temp_dir().join(format!("plp-xml-sorted-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (file, name) in [
        ("zeta.xml", "zeta"),
        ("Alpha.XML", "alpha"),
        ("mid.xml", "mid"),
    ] {
        std::fs::write(dir.join(file), simple(name)).expect("write");
    }
    std::fs::write(dir.join("glue.xml"), "<code_generator_glue/>").expect("write");
    std::fs::write(dir.join("template_xml"), "not xml at all").expect("write");
    let read = plp_xml::read_plp_dir(&dir);
    std::fs::remove_dir_all(&dir).ok();
    let read = read.expect("reads");
    let names: Vec<&str> = read.plps.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["alpha", "mid", "zeta"]);
    assert_eq!(read.notes.len(), 1);
    assert_eq!(
        read.notes.iter().next().map(|n| n.code),
        Some(Code::SkippedFile)
    );
}

#[test]
fn large_small_and_empty_files_of_a_directory_read_whole() {
    // Files are read into a per-thread buffer of a few kB: a larger file
    // is read on to its end, and reads exactly as its text does.
    let dir = std::env::temp_dir().join(format!("plp-xml-sizes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let padding = format!("<!-- {} -->\n", "x".repeat(100_000));
    let big = simple("big").replacen("\n", &format!("\n{padding}"), 1) + &padding;
    std::fs::write(dir.join("a_big.xml"), &big).expect("write big");
    std::fs::write(dir.join("b_small.xml"), simple("small")).expect("write small");
    std::fs::write(dir.join("c_empty.xml"), "").expect("write empty");
    let read = plp_xml::read_plp_dir(&dir);
    std::fs::remove_dir_all(&dir).ok();
    let e = read.expect_err("the empty file has no root");
    assert!(e.contains(Code::XmlSyntax), "{e}");
    assert_eq!(e.errors().count(), 1, "{e}");
    assert!(e.to_string().contains("c_empty.xml"), "{e}");
    std::fs::create_dir_all(&dir).expect("temp dir");
    std::fs::write(dir.join("a_big.xml"), &big).expect("write big");
    std::fs::write(dir.join("b_small.xml"), simple("small")).expect("write small");
    let read = plp_xml::read_plp_dir(&dir);
    std::fs::remove_dir_all(&dir).ok();
    let read = read.expect("reads");
    let names: Vec<&str> = read.plps.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["big", "small"]);
    let alone = plp_xml::read_plp_str(&big, "a_big.xml").expect("reads");
    assert_eq!(read.plps[0], alone.plp);
}

#[test]
fn parameters_become_global_variables_with_the_original_names() {
    let text = achieve(
        "achieve_move_to",
        r#"<parameters><execution_parameters/><input_parameters><param name="destination"/></input_parameters><output_parameters/><non_observable/></parameters>
  <variables><var name="robot_location" type="integer"/></variables>
  <constants><constant name="at_a" value="1"/><constant name="at_b" value="2"/></constants>"#,
        &eq("robot_location", "destination"),
        &tail(),
    );
    let graph = r#"<control_graph><root root_name="n"/>
<node_sequential node_name="n" start_policy="any_predecessor_done">
  <run_plp plp_name="achieve_move_to"><update><formula_condition key_description="">
    <expression value="destination"/><operator type="="/><expression value="at_b"/></formula_condition></update></run_plp>
  <run_plp plp_name="achieve_move_to"><update><formula_condition key_description="">
    <expression value="_achieve_move_to_destination"/><operator type="="/><expression value="at_a"/></formula_condition></update></run_plp>
</node_sequential></control_graph>"#;
    let cfg = r#"<configurations><variable name="robot_location" value="at_a" min_value="0" max_value="5"/></configurations>"#;
    let p = ok(&[(&text, "m.xml")], graph, cfg);
    let PlpBody::Achieve(a) = &p.system.plps[0].body else {
        panic!("achieve")
    };
    assert_eq!(
        a.goal[0].to_string(),
        "robot_location = _achieve_move_to_destination"
    );
    assert!(p.system.plps[0].parameters.is_empty());
    let v = p
        .system
        .variable("_achieve_move_to_destination")
        .expect("parameter variable");
    assert!(matches!(v.ty, VarType::Int { .. }));
    let r = p.system.variable("robot_location").expect("variable");
    assert_eq!(r.ty, VarType::Int { lo: 0, hi: 5 });
    assert_eq!(
        r.initial.to_string(),
        "1",
        "value copied from the constant at_a"
    );
    let NodeKind::Launcher { runs, .. } = &p.system.graphs[0].nodes[0].kind else {
        panic!("launcher")
    };
    // The short parameter name inside run_plp updates, as the original allowed.
    assert_eq!(
        runs[0].updates[0].to_string(),
        "_achieve_move_to_destination = at_b"
    );
    assert_eq!(
        runs[1].updates[0].to_string(),
        "_achieve_move_to_destination = at_a"
    );
}

#[test]
fn boolean_parameter_range_from_configuration() {
    let text = r#"<plps:observe_plp name="observe_is_door_open" xmlns:plps="PLP-schemas">
  <parameters><execution_parameters/><input_parameters/><output_parameters><param name="door_is_open"/></output_parameters><non_observable/></parameters>
  <observation_goal_parameter><param name="door_is_open"/></observation_goal_parameter>
  <failure_to_observe_probability><probability value="0.1"/></failure_to_observe_probability>
  <correct_param_observation_probability><probability_given_observed_value><probability value="0.9"/></probability_given_observed_value></correct_param_observation_probability>
  <runtime_given_success><distribution><uniform><lower_bound value="3"/><upper_bound value="10"/></uniform></distribution></runtime_given_success>
  <runtime_given_failure/>
</plps:observe_plp>"#;
    let cfg = r#"<configurations><parameter plp_name="observe_is_door_open" name="door_is_open" min_value="FALSE" max_value="TRUE"/></configurations>"#;
    let p = ok(
        &[(text, "o.xml")],
        &graph_running(&["observe_is_door_open"]),
        cfg,
    );
    let v = p
        .system
        .variable("_observe_is_door_open_door_is_open")
        .expect("output");
    assert_eq!(v.ty, VarType::Bool);
    let PlpBody::Observe(o) = &p.system.plps[0].body else {
        panic!("observe")
    };
    assert_eq!(o.output, "_observe_is_door_open_door_is_open");
    assert_eq!(o.ground_truth, None);
    // The correctness probability (ignored by the original) is kept.
    assert_eq!(o.correct, Given::Always(d("0.9")));
    assert_eq!(o.failure_to_observe, Given::Always(d("0.1")));
}

#[test]
fn observation_goal_condition_is_read() {
    let text = format!(
        r#"<plps:observe_plp name="look" xmlns:plps="PLP-schemas">
  <observation_goal_condition result_parameter_name="is_open">{}</observation_goal_condition>
  <failure_to_observe_probability/>
  <correct_condition_observation_probability><probability value="0.8"/></correct_condition_observation_probability>
  {RUNTIME}
</plps:observe_plp>"#,
        eq("door_open", "TRUE")
    );
    let cfg = r#"<configurations><variable name="door_open" value="TRUE"/></configurations>"#;
    let p = ok(&[(&text, "o.xml")], &graph_running(&["look"]), cfg);
    let PlpBody::Observe(o) = &p.system.plps[0].body else {
        panic!("observe")
    };
    assert_eq!(o.output, "_look_is_open");
    assert_eq!(
        o.ground_truth.as_ref().map(ToString::to_string).as_deref(),
        Some("door_open == true")
    );
    assert_eq!(o.correct, Given::Always(d("0.8")));
    assert_eq!(
        p.system.variable("_look_is_open").map(|v| v.ty.clone()),
        Some(VarType::Bool)
    );
}

#[test]
fn confidence_interval_is_an_error() {
    let text = r#"<plps:observe_plp name="o" xmlns:plps="PLP-schemas">
  <parameters><execution_parameters/><input_parameters/><output_parameters><param name="x"/></output_parameters><non_observable/></parameters>
  <observation_goal_parameter><param name="x"/></observation_goal_parameter>
  <failure_to_observe_probability/>
  <correct_param_observation_probability>
    <confidence_interval><lower_bound value="0" inclusive="true"/><upper_bound value="1" inclusive="true"/></confidence_interval>
    <confidence_level value="0.9"/>
  </correct_param_observation_probability>
  <runtime_given_success><distribution><uniform><lower_bound value="1"/><upper_bound value="2"/></uniform></distribution></runtime_given_success>
</plps:observe_plp>"#;
    let e = plp_xml::read_plp_str(text, "o.xml").expect_err("confidence interval");
    assert_eq!(
        line(&find(&e, Code::ConfidenceInterval)),
        line_of(text, "<confidence_interval>")
    );
}

#[test]
fn frequency_resource_is_an_error() {
    let prefix = r#"<required_resources><resource name="camera"><status type="frequency" frequency="5"/></resource></required_resources>"#;
    let text = achieve("a", prefix, &eq("done", "TRUE"), &tail());
    let e = plp_xml::read_plp_str(&text, "t.xml").expect_err("frequency");
    assert_eq!(
        line(&find(&e, Code::FrequencyResource)),
        line_of(&text, "<status")
    );
}

#[test]
fn exclusive_resources_become_system_resources() {
    let prefix = r#"<required_resources><resource name="wheels"><status type="exclusive"/></resource>
      <resource name="fuel" quantity="0.12"><status type="exclusive"/></resource></required_resources>"#;
    let text = achieve("a", prefix, &eq("done", "TRUE"), &tail());
    let cfg = r#"<configurations><variable name="fuel" value="10"/><variable name="done" value="FALSE"/></configurations>"#;
    let p = ok(&[(&text, "a.xml")], &graph_running(&["a"]), cfg);
    assert_eq!(p.system.resources.len(), 2);
    assert_eq!(
        p.system.resource("fuel").and_then(|r| r.capacity),
        Some(d("10"))
    );
    assert_eq!(p.system.plps[0].resources.len(), 2);
}

#[test]
fn quantifiers_are_kept() {
    let prefix = r#"<variables><var name="i" type="integer"><possible_range min_value="0" min_inclusive="true" max_value="3" max_inclusive="false"/></var></variables>
  <preconditions><exists_condition><param name="i"/><formula_condition key_description=""><expression value="i"/><operator type="="/><expression value="slot"/></formula_condition></exists_condition></preconditions>"#;
    let p = read(&achieve("a", prefix, &eq("done", "TRUE"), &tail()));
    assert_eq!(
        p.plp.preconditions[0].to_string(),
        "exists (i : 0..=2) i == slot"
    );
    // A quantifier over a name without a domain is a located error.
    let prefix = r#"<preconditions><forall_condition><param name="k"/><predicate_condition name="p"/></forall_condition></preconditions>"#;
    let text = achieve("a", prefix, &eq("done", "TRUE"), &tail());
    let e = plp_xml::read_plp_str(&text, "t.xml").expect_err("no domain");
    assert_eq!(
        line(&find(&e, Code::InvalidQuantifierDomain)),
        line_of(&text, "<param name=\"k\"")
    );
}

#[test]
fn unknown_start_policy_is_an_error() {
    let graph = r#"<control_graph><root root_name="n"/>
<node_sequential node_name="n" start_policy="all_predecesor_done"><run_plp plp_name="a"/></node_sequential></control_graph>"#;
    let e = plp_xml::read_control_graph_str(graph, "g.xml").expect_err("bad policy");
    let d = find(&e, Code::InvalidAttribute);
    assert_eq!(line(&d), 2);
    assert!(
        d.help
            .as_deref()
            .unwrap_or("")
            .contains("all_predecessor_done"),
        "{d}"
    );
}

#[test]
fn graph_kinds_joins_waits_and_duplicate_edges() {
    let graph = r#"<control_graph><root root_name="p"/>
<node_probability node_name="p" start_policy="all_predecessor_done" wait_time="1.5">
  <probability_for_successor_node probability="0.25" node_name="c"/>
  <probability_for_successor_node probability="0.5" node_name="c"/>
  <probability_for_successor_node probability="0.25" node_name=""/>
</node_probability>
<node_concurrent node_name="c" start_policy="any_predecessor_done"><run_node node_name="p"/></node_concurrent>
</control_graph>"#;
    let g = plp_xml::read_control_graph_str(graph, "loop.xml")
        .expect("reads")
        .graph;
    assert_eq!(g.name, "loop");
    assert_eq!(g.root, "p", "a root inside a loop is kept explicit");
    let p = &g.nodes[0];
    assert_eq!(p.join, Join::All);
    assert_eq!(p.wait, Some(d("1.5")));
    let NodeKind::Probabilistic { branches } = &p.kind else {
        panic!("probabilistic")
    };
    assert_eq!(branches.len(), 3, "duplicate edges stay distinct");
    assert_eq!(branches[2].target, None);
    assert_eq!(g.nodes[1].successors(), ["p"]);
}

#[test]
fn configured_value_outside_range_is_an_error() {
    let cfg = "<configurations>\n<variable name=\"speed\" value=\"12\" min_value=\"0\" max_value=\"10\"/>\n</configurations>";
    let text = achieve("a", "", &eq("speed", "5"), &tail());
    let e = project(&[(&text, "a.xml")], &graph_running(&["a"]), cfg).expect_err("out of range");
    let d = find(&e, Code::ValueOutOfRange);
    assert_eq!(line(&d), 2);
    assert!(d.help.as_deref().unwrap_or("").contains("clamped"), "{d}");
}

#[test]
fn unknown_setting_is_a_warning() {
    let cfg = r#"<configurations><setting name="precision_multiplier" value="10"/><variable name="done" value="FALSE"/></configurations>"#;
    let p = ok(&[(&simple("a"), "a.xml")], &graph_running(&["a"]), cfg);
    assert!(p.warnings.contains(Code::UnknownSetting));
    assert_eq!(p.settings.precision_multiplier, 100);
}

#[test]
fn conflicting_variable_types_are_an_error() {
    let a = achieve(
        "a",
        r#"<variables><var name="x" type="boolean"/></variables>"#,
        &eq("x", "TRUE"),
        &tail(),
    );
    let b = achieve(
        "b",
        "\n<variables><var name=\"x\" type=\"real\"/></variables>",
        &eq("x", "1.5"),
        &tail(),
    );
    let e = project(
        &[(&a, "a.xml"), (&b, "b.xml")],
        &graph_running(&["a", "b"]),
        CONFIG,
    )
    .expect_err("conflict");
    let d = find(&e, Code::ConflictingDeclaration);
    assert_eq!(d.source.as_ref().map(|s| s.file.as_str()), Some("b.xml"));
    assert_eq!(line(&d), line_of(&b, "<var name"));
}

#[test]
fn types_are_inferred_and_booleans_accept_0_and_1() {
    let a = achieve(
        "a",
        r#"<variables><var name="flag" type="boolean"/></variables>"#,
        &format!("<AND>{}{}</AND>", eq("flag", "1"), eq("level", "7.05")),
        &tail(),
    );
    let cfg = r#"<configurations><setting name="precision_multiplier_for_numbers_and_time" value="10"/>
      <variable name="level" value="7" min_value="6" max_value="13"/><variable name="flag" value="0"/></configurations>"#;
    let p = ok(&[(&a, "a.xml")], &graph_running(&["a"]), cfg);
    let level = p.system.variable("level").expect("level");
    assert_eq!(
        level.ty,
        VarType::Real {
            lo: d("6"),
            hi: d("13"),
            resolution: d("0.01")
        }
    );
    let flag = p.system.variable("flag").expect("flag");
    assert_eq!(
        (flag.ty.clone(), flag.initial.to_string()),
        (VarType::Bool, "false".to_string())
    );
    let PlpBody::Achieve(g) = &p.system.plps[0].body else {
        panic!("achieve")
    };
    assert_eq!(g.goal[0].to_string(), "flag = true");
}

/// Untyped variables assigned a value that reads a real are real, along a
/// chain of assignments; a declared `integer` stays an integer (and the
/// assignment is then a type error for the validator to report).
#[test]
fn assigning_a_real_makes_an_untyped_variable_real() {
    let fx = |target: &str, value: &str| {
        format!(
            r#"<assignment_effect key_description="{target}"><param name="{target}"/><expression value="{value}"/></assignment_effect>"#
        )
    };
    let a = achieve(
        "a",
        &format!(
            r#"<variables><var name="consumed" type="real"/><var name="count" type="integer"/><var name="done" type="boolean"/></variables>
  <side_effects>{}{}{}{}</side_effects>"#,
            fx("total", "level"),
            fx("level", "level - consumed"),
            fx("count", "count + consumed"),
            fx("steps", "steps + 1"),
        ),
        &eq("done", "TRUE"),
        &tail(),
    );
    let cfg = r#"<configurations><variable name="level" value="0"/><variable name="total" value="0"/>
      <variable name="steps" value="0"/><variable name="consumed" value="0"/></configurations>"#;
    let p = ok(&[(&a, "a.xml")], &graph_running(&["a"]), cfg);
    let ty = |n: &str| p.system.variable(n).map(|v| v.ty.clone()).expect(n);
    assert!(
        matches!(ty("level"), VarType::Real { .. }),
        "{:?}",
        ty("level")
    );
    // `total = level` is written before `level` turns real: still real.
    assert!(
        matches!(ty("total"), VarType::Real { .. }),
        "{:?}",
        ty("total")
    );
    assert!(
        matches!(ty("count"), VarType::Int { .. }),
        "{:?}",
        ty("count")
    );
    assert!(
        matches!(ty("steps"), VarType::Int { .. }),
        "{:?}",
        ty("steps")
    );
}

/// TRUE/FALSE compared with a number read as 1/0, with one warning per PLP
/// and variable, at the PLP's file.
#[test]
fn truth_values_compared_with_a_number_read_as_1_and_0() {
    let a = achieve(
        "a",
        r#"<variables><var name="done" type="boolean"/></variables>"#,
        &format!("<AND>{}{}</AND>", eq("clear", "TRUE"), eq("done", "TRUE")),
        &format!(
            r#"<success_probability><conditional_probability>{}<probability value="1"/></conditional_probability></success_probability>
  {RUNTIME}
  <failure_modes/>
  <runtime_given_failure/>"#,
            eq("clear", "FALSE")
        ),
    );
    let cfg = r#"<configurations><variable name="clear" value="0.5" min_value="0" max_value="1"/></configurations>"#;
    let p = ok(&[(&a, "a.xml")], &graph_running(&["a"]), cfg);
    let warned: Vec<&plp_core::Diagnostic> = p
        .warnings
        .iter()
        .filter(|d| d.code == Code::TypeMismatch)
        .collect();
    assert_eq!(warned.len(), 1, "{}", p.warnings);
    assert!(
        warned[0].message.contains("`clear` is a number"),
        "{}",
        warned[0]
    );
    assert_eq!(
        warned[0].source.as_ref().map(|s| s.file.as_str()),
        Some("a.xml")
    );
    let PlpBody::Achieve(g) = &p.system.plps[0].body else {
        panic!("achieve")
    };
    assert_eq!(g.goal[0].to_string(), "clear = 1");
    let found = plp_core::validate::validate(&p.system);
    assert!(!found.has_errors(), "{found}");
}

/// In the control graph, the warning points at the variable's first use.
#[test]
fn truth_assigned_to_a_number_in_the_graph_is_located() {
    let graph = format!(
        r#"<control_graph><root root_name="start"/>
<node_concurrent node_name="start" start_policy="all_predecessor_done">
  <update>{}</update>
  <run_node node_name="go"/>
</node_concurrent>
<node_sequential node_name="go" start_policy="any_predecessor_done" next_node_name=""><run_plp plp_name="a"/></node_sequential>
</control_graph>"#,
        eq("level", "TRUE")
    );
    let cfg = r#"<configurations><variable name="level" value="0.5" min_value="0" max_value="1"/></configurations>"#;
    let a = simple("a");
    let p = ok(&[(&a, "a.xml")], &graph, cfg);
    let d = p
        .warnings
        .iter()
        .find(|d| d.code == Code::TypeMismatch)
        .unwrap_or_else(|| panic!("no PLP0003 among:\n{}", p.warnings));
    assert!(d.message.contains("`level` is a number"), "{d}");
    assert_eq!(
        d.source.as_ref().map(|s| s.file.as_str()),
        Some("control_graph.xml")
    );
    assert_eq!(line(d), line_of(&graph, "value=\"level\""), "{d}");
}

#[test]
fn probabilities_are_exact_decimals() {
    let text = achieve(
        "a",
        "",
        &eq("done", "TRUE"),
        &format!(
            r#"<success_probability><probability value="0.999"/></success_probability>{RUNTIME}
  <failure_modes><failure_mode><description value="x"/><probability value="0.001"/></failure_mode></failure_modes>"#
        ),
    );
    let p = read(&text);
    let a = achieve_body(&p);
    let total = *a.success.fixed().expect("fixed")
        + *a.failure_modes[0].probability.fixed().expect("fixed");
    assert_eq!(total, Decimal::ONE);
}

#[test]
fn maintain_terminations_and_initially_false() {
    let text = format!(
        r#"<plps:maintain_plp name="hold" xmlns:plps="PLP-schemas">
  <maintained_condition>{}<initially_false/>
    <time_until_true><distribution><uniform><lower_bound value="2"/><upper_bound value="5"/></uniform></distribution></time_until_true>
  </maintained_condition>
  <success_termination_condition><time_exception value="30"/></success_termination_condition>
  <failure_termination_conditions>{}{}</failure_termination_conditions>
  <success_probability/>
  {RUNTIME}
  <failure_modes/>
  <runtime_given_failure/>
</plps:maintain_plp>"#,
        eq("holding", "TRUE"),
        eq("dropped", "TRUE"),
        eq("broken", "TRUE")
    );
    let p = read(&text);
    let PlpBody::Maintain(m) = &p.plp.body else {
        panic!("maintain")
    };
    assert_eq!(m.maintained.to_string(), "holding == true");
    assert!(matches!(m.initially, plp_core::model::Initially::After(_)));
    assert_eq!(m.success_termination, [Termination::After(d("30"))]);
    assert_eq!(m.failure_termination.len(), 2);
    assert_eq!(
        m.success,
        Given::Always(Decimal::ONE),
        "empty success probability with no failures is 1"
    );
    let bad = text.replace("<initially_false/>", "<initially_true/>");
    assert!(
        plp_xml::read_plp_str(&bad, "m.xml").is_err(),
        "time_until_true needs initially_false"
    );
}

#[test]
fn unknown_plp_and_node_get_suggestions() {
    let graph = "<control_graph><root root_name=\"n\"/>\n<node_sequential node_name=\"n\" start_policy=\"any_predecessor_done\" next_node_name=\"m2\">\n<run_plp plp_name=\"achieve_moveto\"/></node_sequential>\n<node_sequential node_name=\"m1\" start_policy=\"any_predecessor_done\"/></control_graph>";
    let e = plp_xml::read_control_graph_str(graph, "g.xml").expect_err("unknown node");
    let d = find(&e, Code::UnknownNode);
    assert_eq!(line(&d), 2);
    assert!(d.help.as_deref().unwrap_or("").contains("`m1`"), "{d}");
    let graph = graph.replace("m2", "m1");
    let e =
        project(&[(&simple("achieve_move_to"), "a.xml")], &graph, CONFIG).expect_err("unknown plp");
    let d = find(&e, Code::UnknownPlp);
    assert_eq!(line(&d), 3);
    assert!(
        d.help
            .as_deref()
            .unwrap_or("")
            .contains("`achieve_move_to`"),
        "{d}"
    );
}

#[test]
fn side_effects_of_every_kind() {
    let prefix = format!(
        r#"<side_effects>
    <assignment_effect key_description="energy"><param name="energy"/><expression value="energy - 1"/></assignment_effect>
    <predicate_effect name="moved"/>
    <not_effect><predicate_effect name="at"><field value="a"/></predicate_effect></not_effect>
    <conditional_effect>{}<predicate_effect name="tired"/></conditional_effect>
  </side_effects>"#,
        eq("energy", "0")
    );
    let p = read(&achieve("a", &prefix, &eq("done", "TRUE"), &tail()));
    let fx: Vec<String> = p
        .plp
        .side_effects
        .iter()
        .map(|e| format!("{e:?}"))
        .collect();
    assert_eq!(fx.len(), 4);
    assert!(fx[2].contains("at_a"), "{}", fx[2]);
    assert!(
        matches!(&p.plp.side_effects[3], plp_core::expr::Effect::When { condition, .. } if *condition == Expr::var("energy").eq(Expr::num(0)))
    );
}
