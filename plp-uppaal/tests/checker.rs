//! The structural checker: on the real UPPAAL models of the reference
//! folder, and on broken files, one per rule, each asserting its code.

use plp_core::Code;
use plp_core::diagnostic::Diagnostics;
use plp_uppaal::{CheckOptions, SmcRules, check_document, check_document_with, check_file};

const MODELS: &str = "../../shared/reference/uppaal-models";

fn model(name: &str) -> Option<std::path::PathBuf> {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(MODELS)
        .join(name);
    p.exists().then_some(p)
}

/// The real models: the structural rules hold for all of them. Under the
/// libutap rule (SMC checks only when a statistical query exists) they pass
/// too, except for what is documented here.
#[test]
fn real_models_pass_structural_rules() {
    let names = [
        "train-gate.xml",
        "fischer.xml",
        "firewire.cav.xml",
        "dice.xml",
        "ex-proba2.xml",
        "leader-election.xml",
    ];
    let mut checked = 0;
    for name in names {
        let Some(path) = model(name) else { continue };
        checked += 1;
        let never = CheckOptions {
            smc: SmcRules::Never,
            ..CheckOptions::default()
        };
        let d = check_file(&path, &never).expect("readable");
        assert!(d.is_empty(), "{name}:\n{d}");

        let auto = CheckOptions {
            smc: SmcRules::Auto,
            ..CheckOptions::default()
        };
        let d = check_file(&path, &auto).expect("readable");
        assert!(d.is_empty(), "{name} (auto SMC rules):\n{d}");
    }
    if checked == 0 {
        eprintln!("reference models not found under {MODELS}; skipped");
    }
}

/// With the SMC rules forced, the symbolic demos break them as expected:
/// train-gate has binary and urgent channels and unbounded locations without
/// rate; fischer has unbounded locations without rate.
#[test]
fn symbolic_models_break_smc_rules() {
    if let Some(p) = model("train-gate.xml") {
        let d = check_file(&p, &CheckOptions::default()).expect("readable");
        assert!(d.contains(Code::UppaalNonBroadcastChannel), "{d}");
        assert!(d.contains(Code::UppaalMissingRate), "{d}");
        assert_eq!(
            d.iter()
                .filter(|d| d.code == Code::UppaalNonBroadcastChannel)
                .count(),
            2,
            "{d}"
        );
        assert!(
            d.to_string()
                .contains("channels `appr`, `stop`, `leave` are not broadcast"),
            "{d}"
        );
        // lines point into the file: `chan appr[N], stop[N], leave[N];` is line 14
        let first = d
            .iter()
            .find(|d| d.code == Code::UppaalNonBroadcastChannel)
            .expect("one");
        assert_eq!(first.source.as_ref().map(|s| s.line), Some(14), "{first}");
    }
    if let Some(p) = model("fischer.xml") {
        let d = check_file(&p, &CheckOptions::default()).expect("readable");
        assert!(d.contains(Code::UppaalMissingRate), "{d}");
        assert!(!d.contains(Code::UppaalNonBroadcastChannel), "{d}");
    }
}

fn doc(body: &str) -> String {
    format!(
        "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<nta>\n<declaration>broadcast chan go;</declaration>\n{body}\n<system>system P;</system>\n</nta>\n"
    )
}

const OK_TEMPLATE: &str = r#"<template>
<name>P</name>
<location id="id0"><name>A</name><label kind="exponentialrate">1</label></location>
<location id="id1"><name>B</name><committed/></location>
<branchpoint id="id2"/>
<init ref="id0"/>
<transition><source ref="id0"/><target ref="id2"/><label kind="synchronisation">go!</label></transition>
<transition><source ref="id2"/><target ref="id1"/><label kind="probability">1</label></transition>
<transition><source ref="id1"/><target ref="id0"/></transition>
</template>"#;

#[test]
fn a_good_file_passes() {
    let d = check_document(&doc(OK_TEMPLATE));
    assert!(d.is_empty(), "{d}");
}

fn only(d: &Diagnostics, code: Code) {
    assert!(d.contains(code), "expected {code}: {d}");
    assert!(
        d.iter().all(|x| x.code == code),
        "only {code} expected: {d}"
    );
}

#[test]
fn duplicate_id() {
    let t = OK_TEMPLATE.replace(r#"<branchpoint id="id2"/>"#, r#"<branchpoint id="id1"/>"#);
    let d = check_document(&doc(&t));
    assert!(d.contains(Code::UppaalDuplicateId), "{d}");
    let dup = d
        .iter()
        .find(|d| d.code == Code::UppaalDuplicateId)
        .expect("found");
    assert_eq!(dup.source.as_ref().map(|s| s.line), Some(8), "{dup}");
}

#[test]
fn duplicate_id_across_templates() {
    let second = OK_TEMPLATE.replace("<name>P</name>", "<name>Q</name>");
    let d = check_document(
        &doc(&format!("{OK_TEMPLATE}\n{second}")).replace("system P;", "system P, Q;"),
    );
    assert_eq!(
        d.iter()
            .filter(|d| d.code == Code::UppaalDuplicateId)
            .count(),
        3,
        "{d}"
    );
}

#[test]
fn invalid_id() {
    let t = OK_TEMPLATE
        .replace(r#"id="id2""#, r#"id="2""#)
        .replace(r#"ref="id2""#, r#"ref="2""#);
    only(&check_document(&doc(&t)), Code::UppaalDuplicateId);
}

#[test]
fn dangling_ref() {
    let t = OK_TEMPLATE.replace(r#"<target ref="id2"/>"#, r#"<target ref="id9"/>"#);
    only(&check_document(&doc(&t)), Code::UppaalDanglingRef);
    let t = OK_TEMPLATE.replace(r#"<init ref="id0"/>"#, r#"<init ref="id2"/>"#);
    only(&check_document(&doc(&t)), Code::UppaalDanglingRef);
}

#[test]
fn ref_into_another_template() {
    let second = r#"<template><name>Q</name><location id="id7"><name>C</name></location><init ref="id0"/></template>"#;
    let d = check_document(
        &doc(&format!("{OK_TEMPLATE}\n{second}")).replace("system P;", "system P, Q;"),
    );
    only(&d, Code::UppaalDanglingRef);
}

#[test]
fn out_of_order_elements() {
    // init before the locations
    let t = OK_TEMPLATE
        .replace("<init ref=\"id0\"/>\n", "")
        .replace("<name>P</name>\n", "<name>P</name>\n<init ref=\"id0\"/>\n");
    let d = check_document(&doc(&t));
    assert!(d.contains(Code::UppaalElementOrder), "{d}");
    // a label after a nail
    let t = OK_TEMPLATE.replace(
        r#"<transition><source ref="id1"/><target ref="id0"/></transition>"#,
        r#"<transition><source ref="id1"/><target ref="id0"/><nail x="1" y="2"/><label kind="guard">true</label></transition>"#,
    );
    only(&check_document(&doc(&t)), Code::UppaalElementOrder);
    // system before a template
    let xml = "<nta><system>system P;</system>".to_owned() + OK_TEMPLATE + "</nta>";
    let d = check_document(&xml);
    assert!(d.contains(Code::UppaalElementOrder), "{d}");
    // urgent before a label
    let t = OK_TEMPLATE.replace(
        r#"<location id="id1"><name>B</name><committed/></location>"#,
        r#"<location id="id1"><name>B</name><committed/><label kind="invariant">true</label></location>"#,
    );
    only(&check_document(&doc(&t)), Code::UppaalElementOrder);
    // two declarations
    let xml = doc(OK_TEMPLATE).replace(
        "<declaration>broadcast chan go;</declaration>",
        "<declaration>broadcast chan go;</declaration><declaration/>",
    );
    only(&check_document(&xml), Code::UppaalElementOrder);
}

#[test]
fn missing_required_children() {
    let t = OK_TEMPLATE.replace(
        r#"<transition><source ref="id1"/><target ref="id0"/></transition>"#,
        r#"<transition><source ref="id1"/></transition>"#,
    );
    only(&check_document(&doc(&t)), Code::UppaalElementOrder);
}

#[test]
fn unknown_label_kind() {
    let t = OK_TEMPLATE.replace(
        r#"<label kind="synchronisation">go!</label>"#,
        r#"<label kind="gaurd">true</label>"#,
    );
    let d = check_document(&doc(&t));
    only(&d, Code::UppaalUnknownLabelKind);
    assert_eq!(
        d.iter().next().and_then(|d| d.help.as_deref()),
        Some("did you mean `guard`?")
    );
    // a transition kind on a location
    let t = OK_TEMPLATE.replace(
        r#"<label kind="exponentialrate">1</label>"#,
        r#"<label kind="guard">true</label><label kind="exponentialrate">1</label>"#,
    );
    only(&check_document(&doc(&t)), Code::UppaalUnknownLabelKind);
}

#[test]
fn unknown_element_is_a_warning() {
    let t = OK_TEMPLATE.replace("<name>P</name>", "<name>P</name><colour/>");
    let d = check_document(&doc(&t));
    only(&d, Code::UppaalUnknownElement);
    assert!(!d.has_errors());
}

#[test]
fn multi_line_formula() {
    let q = "<queries><query><formula>Pr[&lt;=10](&lt;&gt;\n P.B)</formula><comment/></query></queries>";
    let xml = doc(OK_TEMPLATE).replace("</nta>", &format!("{q}\n</nta>"));
    let d = check_document(&xml);
    only(&d, Code::UppaalMultiLineQuery);
    // a trailing newline (as the GUI writes) and a `\` continuation are fine
    let q =
        "<queries><query><formula>Pr[&lt;=10](&lt;&gt; \\\n P.B)\n\t\t</formula></query></queries>";
    let xml = doc(OK_TEMPLATE).replace("</nta>", &format!("{q}\n</nta>"));
    assert!(check_document(&xml).is_empty());
}

#[test]
fn missing_init() {
    let t = OK_TEMPLATE.replace("<init ref=\"id0\"/>\n", "");
    only(&check_document(&doc(&t)), Code::UppaalInitial);
    let t = OK_TEMPLATE.replace(
        "<init ref=\"id0\"/>",
        "<init ref=\"id0\"/><init ref=\"id1\"/>",
    );
    only(&check_document(&doc(&t)), Code::UppaalInitial);
}

#[test]
fn missing_or_blank_system() {
    let xml = doc(OK_TEMPLATE).replace("<system>system P;</system>", "");
    only(&check_document(&xml), Code::UppaalMissingSystem);
    let xml = doc(OK_TEMPLATE).replace(
        "<system>system P;</system>",
        "<system>  // nothing\n</system>",
    );
    only(&check_document(&xml), Code::UppaalMissingSystem);
}

#[test]
fn missing_id_and_ref() {
    let t = OK_TEMPLATE.replace(r#"<branchpoint id="id2"/>"#, "<branchpoint/>");
    let d = check_document(&doc(&t));
    assert!(d.contains(Code::UppaalMissingId), "{d}");
    let t = OK_TEMPLATE.replace(r#"<source ref="id1"/>"#, "<source/>");
    only(&check_document(&doc(&t)), Code::UppaalMissingId);
}

#[test]
fn non_broadcast_channel() {
    let xml = doc(OK_TEMPLATE).replace("broadcast chan go;", "broadcast chan go;\nchan c; urgent chan u[2]; const int N = 2; // chan x;\nchan priority go &lt; default;");
    let d = check_document(&xml);
    only(&d, Code::UppaalNonBroadcastChannel);
    assert_eq!(d.len(), 2, "{d}");
    let lines: Vec<_> = d
        .iter()
        .filter_map(|d| d.source.as_ref())
        .map(|s| (s.line, s.column))
        .collect();
    assert_eq!(lines, [(4, 1), (4, 16)]);
    let relaxed = CheckOptions {
        smc: SmcRules::Never,
        ..CheckOptions::default()
    };
    assert!(check_document_with(&xml, &relaxed).is_empty());
    // Auto: only with a statistical query
    let auto = CheckOptions {
        smc: SmcRules::Auto,
        ..CheckOptions::default()
    };
    assert!(check_document_with(&xml, &auto).is_empty());
    let with_smc = xml.replace(
        "</nta>",
        "<queries><query><formula>Pr[&lt;=1](&lt;&gt; true)</formula></query></queries></nta>",
    );
    assert_eq!(check_document_with(&with_smc, &auto).len(), 2);
}

#[test]
fn missing_rate() {
    let t = OK_TEMPLATE.replace(r#"<label kind="exponentialrate">1</label>"#, "");
    only(&check_document(&doc(&t)), Code::UppaalMissingRate);
    // a location left only by receiving needs no rate
    let t = t.replace("go!", "go?");
    assert!(check_document(&doc(&t)).is_empty());
}

#[test]
fn malformed_xml() {
    for bad in [
        "<nta><system>system P;</system>",
        "<nta><system>system P;</nta>",
        "<nta><system>system P; &bogus;</system></nta>",
        "<nta><system>system P;</system></nta><nta/>",
        "",
        "<nta><template id=\"a\" id=\"b\"/><system>system P;</system></nta>",
    ] {
        let d = check_document(bad);
        assert!(d.contains(Code::UppaalMalformedXml), "{bad:?}: {d}");
    }
}

#[test]
fn diagnostics_carry_file_and_line() {
    let t = OK_TEMPLATE.replace(r#"<target ref="id2"/>"#, r#"<target ref="id9"/>"#);
    let opts = CheckOptions {
        file: Some("m.xml".into()),
        ..CheckOptions::default()
    };
    let d = check_document_with(&doc(&t), &opts);
    let s = d
        .iter()
        .next()
        .and_then(|d| d.source.clone())
        .expect("located");
    assert_eq!((s.file.as_str(), s.line), ("m.xml", 10));
    assert!(d.to_string().contains("m.xml:10:"), "{d}");
}
