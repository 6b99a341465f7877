//! The benchmark generators write the systems the builder builds, in the
//! original tool's format, and for size 1 the example folders' files.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use plp_core::model::System;
use plp_core::reference::benchmarks;
use plp_xml::generate::{Generated, write_sequence, write_tree};
use plp_xml::xml::{Element, parse_document};

/// A fresh directory under the system's temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> TempDir {
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("plp-xml-generate-{}-{tag}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn load(g: &Generated) -> System {
    let p = plp_xml::load_project(&g.plp_dir, &g.control_graph, &g.configurations)
        .unwrap_or_else(|e| panic!("generated files do not load:\n{e}"));
    let found = plp_core::validate::validate(&p.system);
    assert!(!found.has_errors(), "{found}");
    p.system
}

fn automata(s: &System) -> usize {
    plp_core::translate::translate(s)
        .unwrap_or_else(|e| panic!("does not translate:\n{e}"))
        .network
        .stats()
        .automata
}

fn plp_names(s: &System) -> Vec<String> {
    let mut v: Vec<String> = s.plps.iter().map(|p| p.name.clone()).collect();
    v.sort_unstable();
    v
}

fn node_names(s: &System) -> Vec<String> {
    s.graphs
        .iter()
        .flat_map(|g| g.nodes.iter().map(|n| n.name.clone()))
        .collect()
}

fn same_system(from_xml: &System, built: &System, expected_automata: u64) {
    assert_eq!(plp_names(from_xml), plp_names(built));
    assert_eq!(node_names(from_xml), node_names(built));
    assert_eq!(from_xml.graphs[0].root, built.graphs[0].root);
    let n = automata(from_xml);
    assert_eq!(n, automata(built));
    assert_eq!(n as u64, expected_automata);
}

#[test]
fn trees_load_as_the_builder_builds_them() {
    for h in 0..=3 {
        let dir = TempDir::new("tree");
        let g = write_tree(h, &dir.0).expect("writes");
        assert_eq!(g.plp_files as u64, benchmarks::tree_plp_count(h));
        assert_eq!(g.nodes as u64, benchmarks::tree_node_count(h));
        let built = benchmarks::tree(h).expect("builds");
        same_system(&load(&g), &built, benchmarks::tree_automata_count(h));
    }
}

#[test]
fn sequences_load_as_the_builder_builds_them() {
    for n in 1..=20 {
        let dir = TempDir::new("sequence");
        let g = write_sequence(n, &dir.0).expect("writes");
        assert_eq!((g.plp_files, g.nodes), (n as usize, 1));
        let built = benchmarks::sequence(n).expect("builds");
        let s = load(&g);
        same_system(&s, &built, u64::from(n) + 1);
        // The order of the runs is the builder's.
        assert_eq!(
            format!("{:?}", s.graphs[0].nodes[0].kind),
            format!("{:?}", built.graphs[0].nodes[0].kind)
        );
    }
}

#[test]
fn a_second_run_replaces_the_first() {
    let dir = TempDir::new("rerun");
    write_tree(2, &dir.0).expect("writes");
    std::fs::write(dir.0.join("plps/notes.txt"), "kept").expect("writes");
    let g = write_tree(1, &dir.0).expect("writes");
    assert_eq!(g.removed, 16);
    assert!(dir.0.join("plps/notes.txt").is_file());
    let g = write_sequence(3, &dir.0).expect("writes");
    assert_eq!(g.removed, 8);
    assert_eq!(load(&g).plps.len(), 3);
}

#[test]
fn sizes_out_of_range_are_diagnosed() {
    let dir = TempDir::new("limits");
    let e = write_sequence(0, &dir.0).expect_err("empty");
    assert_eq!(
        e.iter().next().map(|d| d.code),
        Some(plp_core::Code::EmptyNode)
    );
    let e = write_tree(benchmarks::MAX_TREE_HEIGHT + 1, &dir.0).expect_err("too high");
    assert_eq!(
        e.iter().next().map(|d| d.code),
        Some(plp_core::Code::TooLarge)
    );
    let file = dir.0.join("file");
    std::fs::create_dir_all(&dir.0).expect("mkdir");
    std::fs::write(&file, "").expect("writes");
    let e = write_sequence(1, &file).expect_err("not a directory");
    assert_eq!(e.iter().next().map(|d| d.code), Some(plp_core::Code::Io));
}

// ── size 1 against the original examples ──────────────────────────────

fn examples() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/reference/plps_verification/Examples");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "skipped: the original tool's examples are not at {}",
            dir.display()
        );
        None
    }
}

fn read(path: &Path) -> String {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    plp_xml::xml::decode(&bytes, &path.display().to_string()).expect("UTF-8")
}

/// An element tree without positions and blank text, for comparison.
fn shape(e: &Element) -> String {
    let mut out = String::new();
    fn walk(e: &Element, depth: usize, out: &mut String) {
        out.push_str(&"  ".repeat(depth));
        out.push_str(e.qname);
        for a in e.attrs {
            out.push_str(&format!(" {}={:?}", a.name, a.value));
        }
        let text = e.text.trim();
        if !text.is_empty() {
            out.push_str(&format!(" text={text:?}"));
        }
        out.push('\n');
        for c in e.children {
            walk(c, depth + 1, out);
        }
    }
    walk(e, 0, &mut out);
    out
}

fn same_elements(ours: &Path, theirs: &Path) {
    let (ours_text, theirs_text) = (read(ours), read(theirs));
    let arena = plp_xml::xml::Arena::new();
    let a = parse_document(&ours_text, "ours", &arena).expect("ours parses");
    let b = parse_document(&theirs_text, "theirs", &arena).expect("theirs parses");
    assert_eq!(
        shape(&a),
        shape(&b),
        "{} vs {}",
        ours.display(),
        theirs.display()
    );
}

/// The files' bytes, with the committed files' stray `\r` read as `\n`.
fn same_bytes(ours: &Path, theirs: &Path) {
    let a = std::fs::read(ours).expect("ours");
    let b: Vec<u8> = std::fs::read(theirs)
        .expect("theirs")
        .iter()
        .map(|&c| if c == b'\r' { b'\n' } else { c })
        .collect();
    let a: Vec<u8> = a
        .iter()
        .map(|&c| if c == b'\r' { b'\n' } else { c })
        .collect();
    assert!(
        a == b,
        "{} differs from {}",
        ours.display(),
        theirs.display()
    );
}

fn matches_example(g: &Generated, example: &Path) {
    let mut ours: Vec<_> = std::fs::read_dir(&g.plp_dir)
        .expect("lists")
        .filter_map(|e| e.ok().map(|e| e.file_name()))
        .collect();
    ours.sort();
    let mut theirs: Vec<_> = std::fs::read_dir(example.join("plps"))
        .expect("lists")
        .filter_map(|e| e.ok().map(|e| e.file_name()))
        .filter(|f| f.to_str().is_some_and(|f| f.ends_with(".xml")))
        .collect();
    theirs.sort();
    assert_eq!(ours, theirs);
    for f in &ours {
        let (a, b) = (g.plp_dir.join(f), example.join("plps").join(f));
        same_elements(&a, &b);
        same_bytes(&a, &b);
    }
    for (a, b) in [
        (&g.control_graph, example.join("control_graph.xml")),
        (&g.configurations, example.join("configurations.xml")),
    ] {
        same_elements(a, &b);
        same_bytes(a, &b);
    }
}

#[test]
fn tree_of_height_1_is_the_comprehensive_example() {
    let Some(examples) = examples() else { return };
    let dir = TempDir::new("example-tree");
    let g = write_tree(1, &dir.0).expect("writes");
    matches_example(&g, &examples.join("example_comprehensive_test"));
}

#[test]
fn sequence_of_1_is_the_scalability_example() {
    let Some(examples) = examples() else { return };
    let dir = TempDir::new("example-sequence");
    let g = write_sequence(1, &dir.0).expect("writes");
    matches_example(&g, &examples.join("example_scalability_test"));
}

/// A generated sequence gives a PLP0002 warning per PLP (its failure
/// mode's effects name an undeclared variable). Loaded keeping the first
/// `k` warnings of each code, the project is the same and its warnings are
/// exactly the first `k` of each code of the full list, the rest counted:
/// also when glue files' notes, found before any PLP is checked, are cut
/// too, and when the PLPs are checked in parallel.
#[test]
fn keeping_the_first_warnings_of_each_code_keeps_exactly_those() {
    use plp_core::diagnostic::Code;
    use plp_xml::{LoadOptions, load_project_with};
    let dir = TempDir::new("warnings");
    let g = write_sequence(300, &dir.0).expect("writes");
    for i in 0..5 {
        std::fs::write(g.plp_dir.join(format!("glue_{i}.xml")), "<glue/>\n").expect("writes");
    }
    let load = |warnings_per_code| {
        load_project_with(
            &g.plp_dir,
            &g.control_graph,
            &g.configurations,
            &LoadOptions { warnings_per_code },
        )
        .unwrap_or_else(|e| panic!("loads:\n{e}"))
    };
    let all = load(None);
    assert!(all.warnings.omitted().is_empty());
    let count = |code| all.warnings.iter().filter(|d| d.code == code).count();
    assert_eq!(count(Code::UnknownName), 300, "{}", all.warnings.folded(3));
    assert_eq!(count(Code::SkippedFile), 5);
    for k in [0, 1, 3, 400] {
        let kept = load(Some(k));
        assert_eq!(kept.system, all.system, "k = {k}");
        let mut expected = all.warnings.clone();
        expected.keep_per_code(k);
        assert_eq!(kept.warnings.0, expected.0, "k = {k}");
        for code in [Code::UnknownName, Code::SkippedFile] {
            assert_eq!(
                kept.warnings.omitted().count(code),
                count(code).saturating_sub(k),
                "k = {k}, {code}"
            );
        }
        assert_eq!(kept.warnings.warning_count(), all.warnings.warning_count());
        assert_eq!(
            kept.warnings.folded(k).to_string(),
            all.warnings.folded(k).to_string(),
            "k = {k}"
        );
    }
}
