//! `docs/errors.md` documents every diagnostic code: one `## PLPnnnn — title`
//! heading per code in [`Code::ALL`], with the code's exact title, so the
//! document can never fall behind the code table.

use plp_core::Code;

const DOC: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/errors.md"));

#[test]
fn every_code_has_a_section() {
    let headings: Vec<&str> = DOC.lines().filter_map(|l| l.strip_prefix("## ")).collect();
    let missing: Vec<String> = Code::ALL
        .iter()
        .map(|c| format!("{} — {}", c.as_str(), c.title()))
        .filter(|h| !headings.contains(&h.as_str()))
        .collect();
    assert!(
        missing.is_empty(),
        "docs/errors.md lacks these headings (`## CODE — title`):\n{}",
        missing.join("\n")
    );
}

#[test]
fn every_section_has_a_trigger_an_example_and_a_fix() {
    let mut sections = DOC.split("\n## ").skip(1);
    for section in sections.by_ref() {
        let heading = section.lines().next().unwrap_or_default();
        if !heading.starts_with("PLP") {
            continue;
        }
        assert!(
            section.contains("**Trigger.**") || section.contains("**Warning.**"),
            "{heading}: no trigger"
        );
        assert!(
            section.contains("**Failing example.**"),
            "{heading}: no example"
        );
        assert!(section.contains("**Fix.**"), "{heading}: no fix");
    }
}
