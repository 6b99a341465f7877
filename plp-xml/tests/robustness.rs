//! No input makes the readers panic: arbitrary bytes, and truncated or
//! mutated versions of the original tool's example files.

use std::path::Path;

use proptest::prelude::*;

fn example_files() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/reference/plps_verification/Examples");
    let mut out = Vec::new();
    for example in ["example_00", "example_02", "example_loops"] {
        let base = dir.join(example);
        let mut paths: Vec<_> = std::fs::read_dir(base.join("plps"))
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| e.path())
            .collect();
        paths.extend(
            std::fs::read_dir(&base)
                .into_iter()
                .flatten()
                .flatten()
                .map(|e| e.path()),
        );
        paths.sort();
        for p in paths {
            let is_input = p.extension().is_some_and(|x| x == "xml")
                && !p
                    .file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.contains("generated"));
            if is_input && let Ok(t) = std::fs::read_to_string(&p) {
                out.push((t, p.display().to_string()));
            }
        }
    }
    if out.is_empty() {
        eprintln!(
            "the original tool's examples are not at {}; mutating built-in documents only",
            dir.display()
        );
        out.push((
            r#"<plps:achieve_plp name="a" xmlns:plps="PLP-schemas"><achievement_goal><predicate_condition name="d"/></achievement_goal>
<success_probability><probability value="0.5"/></success_probability><runtime_given_success><distribution><uniform>
<lower_bound value="1"/><upper_bound value="2"/></uniform></distribution></runtime_given_success><failure_modes/></plps:achieve_plp>"#
                .to_string(),
            "a.xml".to_string(),
        ));
    }
    out
}

fn read_all(text: &str) {
    let _ = plp_xml::read_plp_str(text, "f.xml");
    let _ = plp_xml::read_control_graph_str(text, "f.xml");
    let _ = plp_xml::read_configurations_str(text, "f.xml");
    let _ =
        plp_xml::load_project_from_strs(&[(text, "p.xml")], (text, "g.xml"), (text, "c.xml"), "x");
    for d in plp_xml::read_plp_str(text, "f.xml")
        .err()
        .into_iter()
        .flatten()
    {
        let _ = d.to_string();
    }
}

fn cut(text: &str, at: usize) -> &str {
    let mut end = at.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    &text[..end]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = plp_xml::xml::decode(&bytes, "f.xml");
        read_all(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn xml_like_text_never_panics(text in "(<[a-z_:]{0,12}( [a-z_]{1,8}=\"[a-zA-Z0-9_ .&;<>()=+*/-]{0,10}\"){0,3}/?>|</[a-z_]{0,12}>|[a-zA-Z0-9 &;.]{0,6}){0,30}") {
        read_all(&text);
    }

    #[test]
    fn truncated_examples_never_panic(which in any::<prop::sample::Index>(), at in any::<prop::sample::Index>()) {
        let files = example_files();
        let (text, _) = &files[which.index(files.len())];
        read_all(cut(text, at.index(text.len() + 1)));
    }

    #[test]
    fn mutated_examples_never_panic(
        which in any::<prop::sample::Index>(),
        edits in proptest::collection::vec((any::<prop::sample::Index>(), "[<>/=\"a-z0-9 .&;!@_-]{0,3}", 0usize..8), 1..6),
    ) {
        let files = example_files();
        let (text, file) = &files[which.index(files.len())];
        let mut t = text.clone();
        for (pos, insert, delete) in edits {
            let at = cut(&t, pos.index(t.len() + 1)).len();
            let end = cut(&t, at + delete).len().max(at);
            t.replace_range(at..end, &insert);
        }
        let _ = plp_xml::read_plp_str(&t, file);
        let _ = plp_xml::read_control_graph_str(&t, file);
        let _ = plp_xml::read_configurations_str(&t, file);
    }
}

#[test]
fn mutated_example_projects_never_panic() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/reference/plps_verification/Examples/example_02");
    let Ok(graph) = std::fs::read_to_string(dir.join("control_graph.xml")) else {
        eprintln!("skipped: example_02 is not at {}", dir.display());
        return;
    };
    let config = std::fs::read_to_string(dir.join("configurations.xml")).unwrap_or_default();
    let mut plps: Vec<(String, String)> = std::fs::read_dir(dir.join("plps"))
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            Some((
                std::fs::read_to_string(e.path()).ok()?,
                e.path().display().to_string(),
            ))
        })
        .collect();
    plps.sort_by(|a, b| a.1.cmp(&b.1));
    // Delete each line of each file in turn: every variant loads or fails cleanly.
    for i in 0..plps.len() {
        let lines: Vec<&str> = plps[i].0.lines().collect();
        for skip in 0..lines.len() {
            let changed: String = lines
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != skip)
                .map(|(_, l)| format!("{l}\n"))
                .collect();
            let mut docs: Vec<(&str, &str)> =
                plps.iter().map(|(t, f)| (t.as_str(), f.as_str())).collect();
            docs[i].0 = &changed;
            let _ =
                plp_xml::load_project_from_strs(&docs, (&graph, "g.xml"), (&config, "c.xml"), "x");
        }
    }
    for text in [&graph, &config] {
        let lines: Vec<&str> = text.lines().collect();
        for skip in 0..lines.len() {
            let changed: String = lines
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != skip)
                .map(|(_, l)| format!("{l}\n"))
                .collect();
            let docs: Vec<(&str, &str)> =
                plps.iter().map(|(t, f)| (t.as_str(), f.as_str())).collect();
            let (g, c) = if std::ptr::eq(text, &graph) {
                (changed.as_str(), config.as_str())
            } else {
                (graph.as_str(), changed.as_str())
            };
            let _ = plp_xml::load_project_from_strs(&docs, (g, "g.xml"), (c, "c.xml"), "x");
        }
    }
}

#[test]
fn huge_documents_do_not_exhaust_the_stack() {
    let wide: String = (0..20_000)
        .map(|i| format!("<predicate_condition name=\"p{i}\"/>"))
        .collect();
    let text = format!(
        r#"<plps:achieve_plp name="a" xmlns:plps="PLP-schemas"><preconditions><AND>{wide}</AND></preconditions>
<achievement_goal><predicate_condition name="d"/></achievement_goal>
<success_probability><probability value="0.5"/></success_probability><runtime_given_success><distribution><uniform>
<lower_bound value="{}1"/><upper_bound value="2"/></uniform></distribution></runtime_given_success><failure_modes/></plps:achieve_plp>"#,
        "1+".repeat(900)
    );
    let p = plp_xml::read_plp_str(&text, "a.xml").expect("reads");
    assert_eq!(p.decls.predicates.len(), 20_001);
    let _ = p.plp.preconditions[0].to_string();
    let deep = format!("<control_graph>{}", "<node_concurrent>".repeat(10_000));
    assert!(plp_xml::read_control_graph_str(&deep, "g.xml").is_err());
}
