//! Malformed inputs give located diagnostics: code, file, line and element.

mod common;

use common::*;
use plp_core::diagnostic::{Code, Diagnostic, PathItem};

/// The XML element a diagnostic names (the last field of its path).
fn element(d: &Diagnostic) -> String {
    d.path
        .0
        .iter()
        .rev()
        .find_map(|p| match p {
            PathItem::Field(f) => Some(f.to_string()),
            _ => None,
        })
        .unwrap_or_default()
}

fn plp_err(text: &str) -> plp_core::Diagnostics {
    plp_xml::read_plp_str(text, "bad.xml").expect_err("must be rejected")
}

#[test]
fn missing_required_element() {
    let text = simple("a").replace(
        &format!(
            "<achievement_goal>\n    {}\n  </achievement_goal>",
            eq("done", "TRUE")
        ),
        "",
    );
    let d = find(&plp_err(&text), Code::MissingElement);
    assert_eq!(line(&d), line_of(&text, "<plps:achieve_plp"));
    assert_eq!(element(&d), "achieve_plp");
    assert!(d.message.contains("<achievement_goal>"), "{d}");
    assert_eq!(d.source.as_ref().map(|s| s.file.as_str()), Some("bad.xml"));
    assert!(d.help.is_some());
}

#[test]
fn empty_required_runtime() {
    let text = simple("a").replace(RUNTIME, "<runtime_given_success/>");
    let d = find(&plp_err(&text), Code::MissingElement);
    assert_eq!(element(&d), "runtime_given_success");
    assert_eq!(line(&d), line_of(&text, "<runtime_given_success/>"));
}

#[test]
fn wrong_element_order_is_read_with_a_warning() {
    let prefix = "<constants><constant name=\"k\" value=\"2\"/></constants>\n  <variables><var name=\"done\" type=\"boolean\"/></variables>";
    let text = achieve("a", prefix, &eq("done", "TRUE"), &tail());
    let p = plp_xml::read_plp_str(&text, "bad.xml").expect("read anyway");
    let d = find(&p.decls.warnings, Code::ElementOrder);
    assert!(!d.is_error());
    assert_eq!(line(&d), line_of(&text, "<variables>"));
    assert_eq!(element(&d), "variables");
    assert_eq!(p.decls.constants.len(), 1);
    assert_eq!(p.decls.variables.len(), 1);
}

#[test]
fn unknown_element_with_suggestion() {
    let text = achieve(
        "a",
        "<preconditons></preconditons>",
        &eq("done", "TRUE"),
        &tail(),
    );
    let d = find(&plp_err(&text), Code::UnknownElement);
    assert_eq!(line(&d), line_of(&text, "<preconditons>"));
    assert_eq!(element(&d), "preconditons");
    assert_eq!(d.help.as_deref(), Some("did you mean `<preconditions>`?"));
}

#[test]
fn unknown_name_is_located() {
    let prefix = format!(
        "<variables><var name=\"done\" type=\"boolean\"/></variables>\n<preconditions>\n{}\n</preconditions>",
        eq("robot_locaton", "1")
    );
    let text = achieve("a", &prefix, &eq("done", "TRUE"), &tail());
    let cfg = r#"<configurations><variable name="robot_location" value="1"/></configurations>"#;
    let e = project(&[(&text, "a.xml")], &graph_running(&["a"]), cfg).expect_err("unknown");
    let d = find(&e, Code::UnknownName);
    assert_eq!(line(&d), line_of(&text, "robot_locaton"));
    assert_eq!(element(&d), "expression");
    assert_eq!(d.help.as_deref(), Some("did you mean `robot_location`?"));
    let col = d.source.as_ref().map_or(0, |s| s.column);
    let l = text.lines().nth(line(&d) - 1).unwrap_or("");
    assert_eq!(
        l.chars().skip(col - 1).take(5).collect::<String>(),
        "value",
        "points at the attribute"
    );
}

#[test]
fn unknown_plp_reference() {
    let text = simple("a");
    let graph = graph_running(&["b"]);
    let e = project(
        &[(&text, "a.xml")],
        &graph,
        "<configurations><variable name=\"done\" value=\"FALSE\"/></configurations>",
    )
    .expect_err("unknown PLP");
    let d = find(&e, Code::UnknownPlp);
    assert_eq!(line(&d), 2);
    assert_eq!(element(&d), "run_plp");
}

#[test]
fn bad_numbers() {
    let text = simple("a").replace(
        "<probability value=\"1\"/>",
        "<probability value=\"0.9x\"/>",
    );
    let d = find(&plp_err(&text), Code::InvalidNumber);
    assert_eq!(line(&d), line_of(&text, "0.9x"));
    assert_eq!(element(&d), "probability");
    let text = simple("a").replace("<probability value=\"1\"/>", "<probability value=\"1.5\"/>");
    assert_eq!(
        line(&find(&plp_err(&text), Code::ProbabilityOutOfRange)),
        line_of(&text, "1.5")
    );
    let text = simple("a").replace(
        "<lower_bound value=\"1\"/>",
        "<lower_bound value=\"1..2\"/>",
    );
    let d = find(&plp_err(&text), Code::InvalidNumber);
    assert_eq!(element(&d), "lower_bound");
    let g = "<control_graph><root root_name=\"n\"/>\n<node_probability node_name=\"n\" start_policy=\"any_predecessor_done\" wait_time=\"soon\"/></control_graph>";
    let e = plp_xml::read_control_graph_str(g, "g.xml").expect_err("bad wait");
    assert_eq!(line(&find(&e, Code::InvalidNumber)), 2);
}

#[test]
fn malformed_expression_points_at_the_character() {
    let text = simple("a").replace(
        "<expression value=\"TRUE\"/>",
        "<expression value=\"TRUE &amp;&amp; x\"/>",
    );
    let d = find(&plp_err(&text), Code::ExprSyntax);
    assert_eq!(d.column(), Some(6));
    assert_eq!(element(&d), "expression");
}

#[test]
fn truncated_file() {
    let text = simple("a");
    for cut in [text.len() / 3, text.len() / 2, text.len() - 5] {
        let mut end = cut;
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        let d = find(&plp_err(&text[..end]), Code::XmlSyntax);
        assert!(line(&d) >= 1);
        assert!(
            d.message.contains("never closed") || d.message.contains("malformed"),
            "{d}"
        );
    }
}

#[test]
fn wrong_root_elements() {
    let d = find(&plp_err(CONFIG), Code::WrongRootElement);
    assert_eq!(line(&d), 1);
    assert_eq!(element(&d), "configurations");
    let e = plp_xml::read_control_graph_str(&simple("a"), "g.xml").expect_err("not a graph");
    assert_eq!(line(&find(&e, Code::WrongRootElement)), 2);
    let e = plp_xml::read_configurations_str(&graph_running(&["a"]), "c.xml")
        .expect_err("not a config");
    assert_eq!(
        find(&e, Code::WrongRootElement).code,
        Code::WrongRootElement
    );
}

#[test]
fn missing_attributes() {
    let g = "<control_graph><root root_name=\"n\"/>\n<node_sequential node_name=\"n\" start_policy=\"any_predecessor_done\">\n  <run_plp/>\n</node_sequential></control_graph>";
    let e = plp_xml::read_control_graph_str(g, "g.xml").expect_err("no plp_name");
    let d = find(&e, Code::MissingAttribute);
    assert_eq!(line(&d), 3);
    assert_eq!(element(&d), "run_plp");
    let text = simple("a").replace(" name=\"a\"", "");
    assert_eq!(
        find(&plp_err(&text), Code::MissingAttribute).code,
        Code::MissingAttribute
    );
}

#[test]
fn duplicates_are_errors() {
    let g = "<control_graph><root root_name=\"n\"/>\n<node_concurrent node_name=\"n\" start_policy=\"any_predecessor_done\"/>\n<node_concurrent node_name=\"n\" start_policy=\"any_predecessor_done\"/></control_graph>";
    let e = plp_xml::read_control_graph_str(g, "g.xml").expect_err("duplicate node");
    assert_eq!(line(&find(&e, Code::DuplicateName)), 3);
    let text = simple("a").replace("<failure_modes/>", "<failure_modes/><general_failure_probability><probability value=\"0\"/></general_failure_probability>");
    assert!(plp_err(&text).contains(Code::DuplicateElement));
    let e = project(
        &[(&simple("a"), "a.xml"), (&simple("a"), "b.xml")],
        &graph_running(&["a"]),
        CONFIG,
    )
    .expect_err("two PLPs named a");
    assert_eq!(
        find(&e, Code::DuplicateName).source.map(|s| s.file),
        Some("b.xml".to_string())
    );
}

#[test]
fn missing_root_node() {
    let g = "<control_graph>\n<root root_name=\"strat\"/>\n<node_concurrent node_name=\"start\" start_policy=\"any_predecessor_done\"/></control_graph>";
    let e = plp_xml::read_control_graph_str(g, "g.xml").expect_err("bad root");
    let d = find(&e, Code::MissingRoot);
    assert_eq!(line(&d), 2);
    assert!(d.help.as_deref().unwrap_or("").contains("`start`"), "{d}");
}

#[test]
fn bad_utf8_and_missing_files() {
    let e = plp_xml::read_plp_file("/nonexistent/plp.xml").expect_err("no file");
    assert_eq!(find(&e, Code::Io).code, Code::Io);
    let e = plp_xml::read_plp_dir("/nonexistent-dir").expect_err("no dir");
    assert!(e.contains(Code::Io));
}

#[test]
fn a_plp_directory_file_that_is_not_utf8_is_located() {
    let dir = std::env::temp_dir().join(format!("plp-xml-bad-utf8-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    std::fs::write(dir.join("a.xml"), simple("a")).expect("write a");
    let mut bad = simple("b").into_bytes();
    let at = bad.iter().position(|b| *b == b'\n').expect("a second line") + 1;
    bad.insert(at, 0xFF);
    std::fs::write(dir.join("b.xml"), &bad).expect("write b");
    let e = plp_xml::read_plp_dir(&dir).expect_err("b.xml is not UTF-8");
    std::fs::remove_dir_all(&dir).ok();
    let d = find(&e, Code::XmlSyntax);
    assert!(
        d.message.contains(&format!("invalid byte at offset {at}")),
        "{d}"
    );
    assert_eq!(line(&d), 2, "{d}");
    assert!(d.to_string().contains("b.xml"), "{d}");
}

#[test]
fn all_errors_of_a_document_are_reported() {
    let text = simple("a")
        .replace("<probability value=\"1\"/>", "<probability value=\"x\"/>")
        .replace("<lower_bound value=\"1\"/>", "<lower_bound value=\"y\"/>")
        .replace("<failure_modes/>", "<failure_modez/>");
    let e = plp_err(&text);
    assert!(e.contains(Code::InvalidNumber));
    assert!(e.contains(Code::UnknownElement));
    assert!(e.errors().count() >= 2, "{e}");
}

#[test]
fn diagnostics_of_many_plps_keep_the_plp_order() {
    // Enough PLPs for assembly to check them in parallel: the diagnostics
    // still come PLP by PLP, each PLP's in document order.
    let n = 300;
    let texts: Vec<(String, String)> = (0..n)
        .map(|i| {
            let prefix = format!(
                "<variables><var name=\"done\" type=\"boolean\"/></variables>\n<preconditions>\n{}\n{}\n</preconditions>",
                eq(&format!("first_{i:03}"), "1"),
                eq(&format!("second_{i:03}"), "1"),
            );
            (
                achieve(&format!("p{i:03}"), &prefix, &eq("done", "TRUE"), &tail()),
                format!("p{i:03}.xml"),
            )
        })
        .collect();
    let docs: Vec<(&str, &str)> = texts
        .iter()
        .map(|(t, f)| (t.as_str(), f.as_str()))
        .collect();
    let names: Vec<String> = (0..n).map(|i| format!("p{i:03}")).collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let e = project(&docs, &graph_running(&names), CONFIG).expect_err("unknown names");
    let unknown: Vec<&Diagnostic> = e.iter().filter(|d| d.code == Code::UnknownName).collect();
    assert_eq!(unknown.len(), 2 * n);
    for (k, d) in unknown.iter().enumerate() {
        let (i, which) = (k / 2, if k % 2 == 0 { "first" } else { "second" });
        let name = format!("{which}_{i:03}");
        assert!(
            d.message.contains(&format!("`{name}`")),
            "diagnostic {k} should name `{name}`: {}",
            d.message
        );
        let file = d
            .source
            .as_ref()
            .map(|s| s.file.clone())
            .unwrap_or_default();
        assert!(file.ends_with(&format!("p{i:03}.xml")), "{file}");
    }
}
