//! Shared templates mean the same as the automata they replace: expanding
//! each instantiation (parameters replaced by the arguments) gives exactly the
//! labels of the unshared document.

mod common;

use std::collections::HashMap;

use plp_core::ir::Network;
use plp_uppaal::{WriteOptions, check_document, write_network};
use quick_xml::Reader;
use quick_xml::events::Event;

#[derive(Debug, Default, Clone)]
struct Tpl {
    params: Vec<String>,
    /// (what, text): location names, label kinds with text, urgent/committed, refs
    items: Vec<(String, String)>,
}

fn parse(xml: &str) -> (HashMap<String, Tpl>, String) {
    let mut p = Parser::default();
    let mut r = Reader::from_str(xml);
    loop {
        match r.read_event().expect("well-formed") {
            Event::Eof => break,
            Event::Start(e) => p.open(&e, false),
            Event::Empty(e) => p.open(&e, true),
            Event::Text(t) => p.text.push_str(&t.xml10_content()),
            Event::GeneralRef(g) => p.text.push_str(match &*g.xml10_content() {
                "lt" => "<",
                "gt" => ">",
                "amp" => "&",
                _ => "?",
            }),
            Event::End(_) => p.close(),
            _ => {}
        }
    }
    (p.templates, p.system)
}

#[derive(Default)]
struct Parser {
    templates: HashMap<String, Tpl>,
    cur: Option<(String, Tpl)>,
    stack: Vec<(String, Option<String>)>,
    text: String,
    system: String,
    /// ids are renumbered between documents: map them to per-template ordinals
    ids: HashMap<String, usize>,
}

impl Parser {
    fn open(&mut self, e: &quick_xml::events::BytesStart<'_>, empty: bool) {
        let name = e.name().as_ref().to_owned();
        let get = |k: &str| {
            e.attributes()
                .flatten()
                .find(|a| a.key.as_ref() == k)
                .map(|a| a.value.as_ref().to_owned())
        };
        if name == "template" {
            self.cur = Some((String::new(), Tpl::default()));
            self.ids.clear();
        }
        if let Some(id) = get("id") {
            let n = self.ids.len();
            self.ids.insert(id, n);
        }
        if let Some((_, t)) = self.cur.as_mut() {
            if matches!(name.as_str(), "urgent" | "committed") {
                t.items.push((name.clone(), String::new()));
            }
            if let Some(rf) = get("ref") {
                let n = self.ids.get(&rf).map_or(usize::MAX, |n| *n);
                t.items.push((name.clone(), n.to_string()));
            }
        }
        self.text.clear();
        if !empty {
            self.stack.push((name, get("kind")));
        }
    }

    fn close(&mut self) {
        let Some((name, kind)) = self.stack.pop() else {
            return;
        };
        let parent = self
            .stack
            .last()
            .map(|(n, _)| n.clone())
            .unwrap_or_default();
        let text = std::mem::take(&mut self.text);
        match (parent.as_str(), name.as_str()) {
            ("template", "name") => {
                if let Some((n, _)) = self.cur.as_mut() {
                    *n = text;
                }
            }
            ("template", "parameter") => {
                if let Some((_, t)) = self.cur.as_mut() {
                    t.params = split_parameters(&text)
                        .into_iter()
                        .map(|p| {
                            let after = &p[p.find('&').expect("reference") + 1..];
                            after.split('[').next().unwrap_or("").trim().to_owned()
                        })
                        .collect();
                }
            }
            ("location", "name") => {
                if let Some((_, t)) = self.cur.as_mut() {
                    t.items.push(("name".into(), text));
                }
            }
            (_, "label") => {
                let kind = kind.unwrap_or_default();
                if kind != "comments"
                    && let Some((_, t)) = self.cur.as_mut()
                {
                    t.items.push((kind, text));
                }
            }
            ("nta", "system") => self.system = text,
            (_, "template") => {
                if let Some((n, t)) = self.cur.take() {
                    self.templates.insert(n, t);
                }
            }
            _ => {}
        }
    }
}

/// The parameters of a template, split at the commas outside brackets
/// (`int[0,3] &a, clock &t`).
fn split_parameters(text: &str) -> Vec<&str> {
    let (mut parts, mut depth, mut start) = (Vec::new(), 0, 0);
    for (i, c) in text.char_indices() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&text[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&text[start..]);
    parts
}

fn substitute(text: &str, map: &HashMap<&str, &str>) -> String {
    let mut out = String::new();
    let mut word = String::new();
    for c in text.chars().chain(std::iter::once('\u{0}')) {
        if c.is_ascii_alphanumeric() || c == '_' {
            word.push(c);
            continue;
        }
        out.push_str(map.get(word.as_str()).copied().unwrap_or(&word));
        word.clear();
        if c != '\u{0}' {
            out.push(c);
        }
    }
    out
}

/// The document of `net`, with or without shared templates (checked).
fn written(net: &Network, share: bool) -> String {
    written_with(
        net,
        &WriteOptions {
            share_templates: share,
            ..WriteOptions::default()
        },
    )
}

/// The document of `net` written with `opts` (checked).
fn written_with(net: &Network, opts: &WriteOptions) -> String {
    let mut v = Vec::new();
    write_network(net, &[], opts, &mut v).expect("writes");
    let xml = String::from_utf8(v).expect("utf-8");
    assert!(check_document(&xml).is_empty());
    xml
}

fn expanded_equals_unshared(net: &Network) -> usize {
    let write = |share| written(net, share);
    let (shared, system) = parse(&write(true));
    let (plain, _) = parse(&write(false));
    let mut instances = 0;
    for line in system.lines() {
        let line = line.split("//").next().unwrap_or("").trim();
        let Some((inst, call)) = line.split_once(" = ") else {
            continue;
        };
        let (tname, args) = call.trim_end_matches(");").split_once('(').expect("call");
        let t = &shared[tname];
        let args: Vec<&str> = args.split(", ").filter(|a| !a.is_empty()).collect();
        assert_eq!(args.len(), t.params.len(), "{line}");
        let map: HashMap<&str, &str> = t.params.iter().map(String::as_str).zip(args).collect();
        let expanded: Vec<(String, String)> = t
            .items
            .iter()
            .map(|(k, v)| (k.clone(), substitute(v, &map)))
            .collect();
        assert!(expanded.len() > 10, "{expanded:?}");
        assert_eq!(expanded, plain[inst].items, "instance {inst}");
        instances += 1;
    }
    instances
}

#[test]
fn shared_templates_expand_to_the_unshared_automata() {
    assert_eq!(expanded_equals_unshared(&common::shared_network(5)), 5);
    assert_eq!(expanded_equals_unshared(&common::big_network(40, 3)), 40);
    // the small network has nothing to share
    assert_eq!(expanded_equals_unshared(&common::small_network()), 0);
}

/// A network as translation makes it (alike automata are instances of an
/// earlier one), and the same network with every automaton holding its own
/// tables (read back from JSON).
fn translated(system: &plp_core::model::System) -> (Network, Network, usize) {
    let net = plp_core::translate::translate(system)
        .expect("translates")
        .network;
    let instances = net
        .automata()
        .iter()
        .filter(|a| a.instance_of().is_some())
        .count();
    let plain = plain_copy(&net);
    (net, plain, instances)
}

/// The same network with every automaton holding its own tables (read back
/// from JSON).
fn plain_copy(net: &Network) -> Network {
    let plain: Network =
        serde_json::from_str(&serde_json::to_string(net).expect("serialises")).expect("reads");
    assert!(plain.automata().iter().all(|a| a.instance_of().is_none()));
    plain
}

#[test]
fn instances_are_written_as_the_automata_they_stand_for() {
    use plp_core::reference::benchmarks::{sequence, tree};
    for (system, least, renaming_elements) in [
        (sequence(300).expect("builds"), 299, 0),
        // Leaves' achieve PLPs and launchers name their own PLPs in their
        // location origins: instances that rename origin elements.
        (tree(5).expect("builds"), 20, 100),
    ] {
        let (net, plain, instances) = translated(&system);
        assert!(instances >= least, "{instances} instances");
        let renaming = net
            .automata()
            .iter()
            .filter(|a| net.base_of(a).is_some_and(|(_, r)| r.renames_elements()))
            .count();
        assert!(renaming >= renaming_elements, "{renaming} rename elements");
        assert!(net.validate().is_empty());
        for share in [true, false] {
            assert!(
                written(&net, share) == written(&plain, share),
                "share_templates: {share}"
            );
        }
        let no_comments = WriteOptions {
            comments: false,
            ..WriteOptions::default()
        };
        assert!(written_with(&net, &no_comments) == written_with(&plain, &no_comments));
        // Writing reads renamed tables through copies that are not kept
        // (the plain copy above read them all: a fresh translation).
        let fresh = plp_core::translate::translate(&system)
            .expect("translates")
            .network;
        let no_share = WriteOptions {
            share_templates: false,
            ..WriteOptions::default()
        };
        for opts in [WriteOptions::default(), no_comments, no_share] {
            written_with(&fresh, &opts);
        }
        let unbuilt = fresh
            .automata()
            .iter()
            .filter(|a| matches!(a.standalone(), std::borrow::Cow::Owned(_)))
            .count();
        assert_eq!(unbuilt, instances);
        // Every instantiation expands to the automaton written in full.
        assert!(expanded_equals_unshared(&net) >= least);
    }
}

#[test]
fn instances_of_a_changed_base_are_written_as_they_were() {
    use plp_core::ir::{Expr, Update};
    let system = plp_core::reference::benchmarks::sequence(40).expect("builds");
    let (mut net, _, instances) = translated(&system);
    assert_eq!(instances, 39);
    // The base (the first PLP's automaton) is changed after translation,
    // keeping its size: an update more on its first edge.
    let base = net.automata()[0].name().to_owned();
    let id = net.automaton_id(&base).expect("exists");
    let v = net.var("moved").expect("declared");
    let a = net.automaton_mut(id).expect("exists");
    a.edge_mut(plp_core::ir::EdgeId(0))
        .expect("exists")
        .updates
        .push(Update::assign(v, Expr::bool(true)));
    assert!(net.automata().iter().all(|a| net.base_of(a).is_none()));
    let plain = plain_copy(&net);
    assert_eq!(net.validate(), plain.validate());
    for share in [true, false] {
        assert!(
            written(&net, share) == written(&plain, share),
            "share_templates: {share}"
        );
    }
    assert_eq!(expanded_equals_unshared(&net), 39);
}

/// Launchers `first` (runs `a`), `second` and `third` (both run `b`),
/// each starting the next, between a root and a last launcher running `c`:
/// the second and third are instances of one base that rename its origin
/// element the same way, the first is not.
fn one_plp_run_twice() -> plp_core::model::System {
    use plp_core::model::{ControlGraph, Distribution, Plp, System};
    let plp = |name: &str| {
        Plp::achieve(name)
            .goal(plp_core::expr::Assignment::new("moved", true))
            .success(plp_core::Decimal::ONE)
            .runtime(Distribution::uniform(1.0, 2.0))
    };
    let graph = ControlGraph::builder("script")
        .launcher("root", |l| l.run("c").then("first"))
        .launcher("first", |l| l.run("a").then("second"))
        .launcher("second", |l| l.run("b").then("third"))
        .launcher("third", |l| l.run("b").then("last"))
        .launcher("last", |l| l.run("c"));
    System::builder("twice")
        .bool_var("moved", false)
        .plps([plp("a"), plp("b"), plp("c")])
        .graph(graph)
        .build()
        .expect("builds")
}

#[test]
fn instances_renaming_elements_alike_share_a_template_only_with_each_other() {
    let (net, plain, _) = translated(&one_plp_run_twice());
    let instance = |name: &str| {
        let a = &net.automata()[net.automaton_id(name).expect("launcher").index()];
        net.base_of(a)
            .map(|(base, r)| (base, r.element("b"), r.renames_elements()))
    };
    let (second, third) = (instance("second"), instance("third"));
    assert!(second.is_some_and(|(_, _, renames)| renames), "{second:?}");
    assert_eq!(second, third);
    for share in [true, false] {
        assert!(written(&net, share) == written(&plain, share));
    }
    // With comments, `second` and `third` share one template; `first`
    // (whose comments name `a`) stands apart. Without, they all share one.
    let template_of = |system: &str, name: &str| {
        system.lines().find_map(|l| {
            let rest = l.trim_start().strip_prefix(&format!("{name} = "))?;
            Some(rest.split('(').next().unwrap_or("").to_owned())
        })
    };
    let (templates, system) = parse(&written(&net, true));
    assert!(templates.contains_key("first"));
    assert!(template_of(&system, "first").is_none());
    let shared = template_of(&system, "second");
    assert!(shared.is_some());
    assert_eq!(shared, template_of(&system, "third"));
    let no_comments = WriteOptions {
        comments: false,
        ..WriteOptions::default()
    };
    let (_, system) = parse(&written_with(&net, &no_comments));
    let shared = template_of(&system, "first");
    assert!(shared.is_some());
    assert_eq!(shared, template_of(&system, "second"));
    assert_eq!(shared, template_of(&system, "third"));
    assert!(written_with(&net, &no_comments) == written_with(&plain, &no_comments));
    // Grouped without reading their tables: only the shared template's
    // representative (`second`) has its renamed tables built.
    let fresh = plp_core::translate::translate(one_plp_run_twice())
        .expect("translates")
        .network;
    written(&fresh, true);
    let built: Vec<&str> = fresh
        .automata()
        .iter()
        .filter(|a| a.instance_of().is_some())
        .filter(|a| matches!(a.standalone(), std::borrow::Cow::Borrowed(_)))
        .map(|a| a.name())
        .collect();
    assert_eq!(built, ["second"]);
}
