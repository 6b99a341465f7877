//! Small documents for the tests.

#![allow(dead_code)]

use plp_core::diagnostic::{Code, Diagnostic, Diagnostics};
use plp_xml::Project;

/// A uniform runtime.
pub const RUNTIME: &str = r#"<runtime_given_success><distribution><uniform>
      <lower_bound value="1"/><upper_bound value="2"/>
    </uniform></distribution></runtime_given_success>"#;

/// An achieve PLP named `name` with `goal` (inner XML of `achievement_goal`) and `rest`
/// (everything after the goal).
pub fn achieve(name: &str, prefix: &str, goal: &str, rest: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="utf-8"?>
<plps:achieve_plp name="{name}" version="1.0" xmlns:plps="PLP-schemas">
  {prefix}
  <achievement_goal>
    {goal}
  </achievement_goal>
  {rest}
</plps:achieve_plp>
"#
    )
}

/// `var = value` as a formula.
pub fn eq(var: &str, value: &str) -> String {
    format!(
        r#"<formula_condition key_description=""><expression value="{var}"/><operator type="="/><expression value="{value}"/></formula_condition>"#
    )
}

/// A standard tail: success 1, the runtime, no failure modes.
pub fn tail() -> String {
    format!(
        r#"<success_probability><probability value="1"/></success_probability>
  {RUNTIME}
  <failure_modes/>
  <runtime_given_failure/>"#
    )
}

/// A simple achieve PLP setting `done = TRUE`.
pub fn simple(name: &str) -> String {
    achieve(
        name,
        r#"<variables><var name="done" type="boolean"/></variables>"#,
        &eq("done", "TRUE"),
        &tail(),
    )
}

/// A graph running the PLPs one after another from one launcher.
pub fn graph_running(plps: &[&str]) -> String {
    let runs: String = plps
        .iter()
        .map(|p| format!(r#"<run_plp plp_name="{p}"/>"#))
        .collect();
    format!(
        r#"<control_graph><root root_name="start"/>
<node_sequential node_name="start" start_policy="any_predecessor_done" next_node_name="">{runs}</node_sequential>
</control_graph>"#
    )
}

/// An empty configuration.
pub const CONFIG: &str = "<configurations/>";

/// Loads a project from texts.
pub fn project(plps: &[(&str, &str)], graph: &str, config: &str) -> Result<Project, Diagnostics> {
    plp_xml::load_project_from_strs(
        plps,
        (graph, "control_graph.xml"),
        (config, "configurations.xml"),
        "test",
    )
}

/// Loads a project that must load.
pub fn ok(plps: &[(&str, &str)], graph: &str, config: &str) -> Project {
    match project(plps, graph, config) {
        Ok(p) => p,
        Err(e) => panic!("does not load:\n{e}"),
    }
}

/// The first error with `code`, or a panic listing what there is.
pub fn find(diags: &Diagnostics, code: Code) -> Diagnostic {
    match diags.iter().find(|d| d.code == code) {
        Some(d) => d.clone(),
        None => panic!("no {code} among:\n{diags}"),
    }
}

/// The line of a diagnostic.
pub fn line(d: &Diagnostic) -> usize {
    d.source.as_ref().map_or(0, |s| s.line)
}

/// The 1-based line of the first occurrence of `needle` in `text`.
pub fn line_of(text: &str, needle: &str) -> usize {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` not in the text"));
    text[..at].matches('\n').count() + 1
}
