//! Reading cost grows linearly: the paper's "test case 2" shape (one launcher
//! running N copies of an achieve PLP). Ignored by default; run with
//! `cargo test --release -p plp-xml --test scale -- --ignored --nocapture`.

use std::time::Instant;

#[test]
#[ignore = "a measurement, run by hand"]
fn sequence_of_n_plps_reads_in_linear_time() {
    let template = |i: usize| {
        format!(
            r#"<plps:achieve_plp name="move_forward_{i:05}" version="1.0" xmlns:plps="PLP-schemas">
  <parameters/><variables><var name="moved" type="boolean"/></variables><constants/><required_resources/>
  <preconditions/><concurrency_conditions/><concurrent_modules/><side_effects/><progress_measures/>
  <achievement_goal><formula_condition key_description="moved"><expression value="moved"/><operator type="="/><expression value="TRUE"/></formula_condition></achievement_goal>
  <success_probability><probability value="0.999"/></success_probability>
  <runtime_given_success><distribution><uniform><lower_bound value="1"/><upper_bound value="2"/></uniform></distribution></runtime_given_success>
  <failure_modes/><runtime_given_failure/>
</plps:achieve_plp>"#
        )
    };
    for n in [1_000, 10_000, 90_000] {
        let plps: Vec<(String, String)> = (0..n)
            .map(|i| (template(i), format!("move_forward_{i:05}.xml")))
            .collect();
        let runs: String = (0..n)
            .map(|i| format!("<run_plp plp_name=\"move_forward_{i:05}\"/>\n"))
            .collect();
        let graph = format!(
            "<control_graph><root root_name=\"n\"/><node_sequential node_name=\"n\" start_policy=\"any_predecessor_done\">{runs}</node_sequential></control_graph>"
        );
        let docs: Vec<(&str, &str)> = plps.iter().map(|(t, f)| (t.as_str(), f.as_str())).collect();
        let start = Instant::now();
        let p = plp_xml::load_project_from_strs(
            &docs,
            (&graph, "g.xml"),
            ("<configurations/>", "c.xml"),
            "scale",
        )
        .expect("loads");
        println!("N = {n}: {:?}", start.elapsed());
        assert_eq!(p.system.plps.len(), n);
    }
}
