//! Control graphs (`control_graph.xml`, schema `control_graph.xsd`).
//!
//! | XML | model |
//! |---|---|
//! | `root root_name` | [`ControlGraph::root`] (an explicit root, so a root inside a loop starts: the original never started it) |
//! | `node_sequential` (`run_plp*`, `next_node_name`) | [`NodeKind::Launcher`]; each `run_plp` an [`Invocation`] with its `wait_time` and `update`s; `next_node_name=""` or absent = no successor |
//! | `node_probability` (`probability_for_successor_node*`) | [`NodeKind::Probabilistic`]; `node_name=""` = a branch that ends the script; branch `update`s |
//! | `node_condition` (`run_node*` with `preconditions`, `update*`) | [`NodeKind::Conditional`]; the preconditions AND-ed (none = `true`) |
//! | `node_concurrent` (`update*`, `run_node*`) | [`NodeKind::Concurrent`]; its updates are the node's |
//! | `start_policy` `all_predecessor_done` / `any_predecessor_done` | [`Join::All`] / [`Join::Any`]; anything else is an error (the original silently used "any") |
//! | `wait_time` | [`Node::wait`] in time units, an exact decimal (`0` = none). On a concurrent node the original used it as an upper bound ("at most"), on the others as an exact delay; the model has the delay |
//!
//! `update`s hold one `formula_condition` read as assignments (see
//! [`crate::assignment`]). Names in updates and preconditions are system
//! names (`_achieve_move_to_destination`); inside a `run_plp`, the PLP's short
//! parameter names are accepted too, resolved during project assembly.
//! Duplicate successor references (two branches to the same node) are kept
//! as distinct branches. The graph is named after its file (`control_graph`).

use plp_core::Decimal;
use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};
use plp_core::expr::Assignment;
use plp_core::model::{CondBranch, ControlGraph, Invocation, Join, Node, NodeKind, ProbBranch};

use crate::assignment;
use crate::condition;
use crate::context::Ctx;
use crate::names;
use crate::schema;
use crate::scope::{Doc, NameRef, PredicateUse};
use crate::xml::{self, Element, Pos};

/// A control graph, read.
#[derive(Debug, Clone, PartialEq)]
pub struct GraphFile {
    /// The file name, as given.
    pub file: String,
    /// The graph.
    pub graph: ControlGraph,
    /// Every name used by updates and preconditions, with its position.
    pub refs: Vec<NameRef>,
    /// Predicates used by preconditions.
    pub predicates: Vec<PredicateUse>,
    /// Every PLP run, with where.
    pub plp_refs: Vec<(String, Pos)>,
    /// Warnings found while reading.
    pub warnings: Diagnostics,
}

const NODE_KINDS: &[&str] = &[
    "node_sequential",
    "node_probability",
    "node_condition",
    "node_concurrent",
];

/// Reads a control graph from its text; `file` names it in diagnostics and
/// gives the graph its name.
///
/// # Errors
/// Every error found: malformed XML, wrong root, schema violations, unknown
/// or duplicate node names (with did-you-mean), bad start policies or numbers.
pub fn read_control_graph_str(text: &str, file: &str) -> Result<GraphFile, Diagnostics> {
    let arena = xml::Arena::new();
    let root = xml::parse_document(text, file, &arena)?;
    let name = graph_name(file);
    if root.name != "control_graph" {
        return Err(Diagnostic::error(
            Code::WrongRootElement,
            format!("the root element `<{}>` is not `<control_graph>`", root.name),
        )
        .at(ModelPath::graph(name).field(root.name.to_string()))
        .in_file(xml::location(file, root.pos))
        .with_help("a control graph file starts with `<control_graph>`; is this a PLP or configuration file?")
        .into());
    }
    let mut d = Doc::new(file, ModelPath::graph(name.clone()));
    let mut allowed = vec!["root"];
    allowed.extend_from_slice(NODE_KINDS);
    schema::check_allowed(&mut d.cx, &root, &allowed);
    let roots: Vec<&Element> = root.children_named("root").collect();
    let mut root_name = String::new();
    let mut root_pos = root.pos;
    match roots.as_slice() {
        [] => d.cx.error(
            Code::MissingElement,
            &root,
            "`<control_graph>` lacks `<root root_name=\"…\"/>`",
            "name the node that starts the script in `<root>`, the first element",
        ),
        [r, rest @ ..] => {
            if let Some(extra) = rest.first() {
                d.cx.error(
                    Code::DuplicateElement,
                    extra,
                    "a control graph has one `<root>`",
                    "remove the other `<root>` elements",
                );
            }
            if root.children.first().is_some_and(|c| c.name != "root") {
                d.cx.warn(
                    Code::ElementOrder,
                    r,
                    "`<root>` should be the first element of `<control_graph>`",
                    "the schema puts `<root>` first; it is read anyway",
                );
            }
            schema::check_empty(&mut d.cx, r);
            root_pos = Ctx::attr_pos(r, "root_name");
            root_name =
                d.cx.required_attr(r, "root_name")
                    .unwrap_or("")
                    .trim()
                    .to_string();
        }
    }
    let mut nodes: Vec<Node> = Vec::new();
    let mut node_names: std::collections::HashSet<String> = std::collections::HashSet::new();
    let mut targets: Vec<(String, Pos, String)> = Vec::new();
    let mut plp_refs = Vec::new();
    for el in root
        .children
        .iter()
        .filter(|c| NODE_KINDS.contains(&c.name))
    {
        let Some(node) = node(&mut d, el, &mut targets, &mut plp_refs) else {
            continue;
        };
        if !node_names.insert(node.name.clone()) {
            d.cx.error_at(
                Code::DuplicateName,
                Ctx::attr_pos(el, "node_name"),
                el.name,
                format!("two nodes are named `{}`", node.name),
                "node names are unique within a graph",
            );
            continue;
        }
        nodes.push(node);
    }
    let known: Vec<&str> = nodes.iter().map(|n| n.name.as_str()).collect();
    if !root_name.is_empty() && !node_names.contains(&root_name) {
        d.cx.error_at(
            Code::MissingRoot,
            root_pos,
            "root",
            format!("the root `{root_name}` is not a node of the graph"),
            plp_core::suggest::hint(
                &root_name,
                known.iter().copied(),
                "name one of the graph's nodes",
            ),
        );
    }
    for (target, pos, element) in &targets {
        if !node_names.contains(target) {
            d.cx.error_at(
                Code::UnknownNode,
                *pos,
                element,
                format!("no node is named `{target}`"),
                plp_core::suggest::hint(
                    target,
                    known.iter().copied(),
                    "name one of the graph's nodes, or \"\" for none",
                ),
            );
        }
    }
    if d.cx.diags.has_errors() {
        return Err(d.cx.diags);
    }
    Ok(GraphFile {
        file: file.to_string(),
        graph: ControlGraph {
            name,
            doc: String::new(),
            root: root_name,
            nodes,
        },
        refs: d.scope.refs,
        predicates: d.scope.predicates,
        plp_refs,
        warnings: d.cx.diags,
    })
}

/// The graph's name: the file's stem, made an identifier.
pub(crate) fn graph_name(file: &str) -> String {
    let stem = std::path::Path::new(file)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("control_graph");
    names::sanitize(stem)
}

fn node(
    d: &mut Doc,
    el: &Element,
    targets: &mut Vec<(String, Pos, String)>,
    plp_refs: &mut Vec<(String, Pos)>,
) -> Option<Node> {
    let name = d.cx.required_attr(el, "node_name")?.trim().to_string();
    if !names::is_identifier(&name) {
        d.cx.error_at(
            Code::InvalidName,
            Ctx::attr_pos(el, "node_name"),
            el.name,
            format!("the node name `{name}` is not an identifier"),
            "use letters, digits and `_`, starting with a letter (the name becomes an automaton's name)",
        );
        return None;
    }
    let saved = d.cx.path.clone();
    d.cx.path = saved.clone().node(name.clone());
    let node = node_body(d, el, &name, targets, plp_refs);
    d.cx.path = saved;
    node
}

fn node_body(
    d: &mut Doc,
    el: &Element,
    name: &str,
    targets: &mut Vec<(String, Pos, String)>,
    plp_refs: &mut Vec<(String, Pos)>,
) -> Option<Node> {
    let join = match d.cx.required_attr(el, "start_policy").map(str::trim) {
        Some("all_predecessor_done") => Some(Join::All),
        Some("any_predecessor_done") => Some(Join::Any),
        Some(other) => {
            let other = other.to_string();
            d.cx.bad_keyword(
                el,
                "start_policy",
                &other,
                &["all_predecessor_done", "any_predecessor_done"],
            );
            None
        }
        None => None,
    };
    let wait = wait_time(d, el);
    let mut target = |d: &mut Doc, e: &Element, attr: &str| -> Option<Option<String>> {
        let t = d.cx.required_attr(e, attr)?.trim().to_string();
        if t.is_empty() {
            return Some(None);
        }
        targets.push((t.clone(), Ctx::attr_pos(e, attr), e.name.to_string()));
        Some(Some(t))
    };
    let mut updates = Vec::new();
    let kind = match el.name {
        "node_sequential" => {
            schema::check_allowed(&mut d.cx, el, &["run_plp"]);
            let next = match el.attr("next_node_name") {
                Some(_) => target(d, el, "next_node_name")?,
                None => None,
            };
            // A large graph has one launcher with a run per PLP: no slack.
            let mut runs = Vec::with_capacity(el.children.len());
            plp_refs.reserve(el.children.len());
            for r in el.children_named("run_plp") {
                schema::check_allowed(&mut d.cx, r, &["update"]);
                let plp =
                    d.cx.required_attr(r, "plp_name")
                        .map(|s| s.trim().to_string());
                let wait = wait_time(d, r);
                let Some(plp) = plp else { continue };
                plp_refs.push((plp.clone(), Ctx::attr_pos(r, "plp_name")));
                d.scope.run_plp = Some(plp.clone());
                let ups = element_updates(d, r);
                d.scope.run_plp = None;
                runs.push(Invocation {
                    wait: wait?,
                    updates: ups?,
                    ..Invocation::new(plp)
                });
            }
            NodeKind::Launcher { runs, next }
        }
        "node_probability" => {
            schema::check_allowed(&mut d.cx, el, &["probability_for_successor_node"]);
            let mut branches = Vec::new();
            for b in el.children_named("probability_for_successor_node") {
                schema::check_allowed(&mut d.cx, b, &["update"]);
                let p = match b.attr("probability") {
                    Some(_) => probability(d, b),
                    None => {
                        d.cx.required_attr(b, "probability");
                        None
                    }
                };
                let t = target(d, b, "node_name");
                let ups = element_updates(d, b);
                branches.push(ProbBranch {
                    probability: p?,
                    target: t?,
                    updates: ups?,
                });
            }
            NodeKind::Probabilistic { branches }
        }
        "node_condition" => {
            schema::check_allowed(&mut d.cx, el, &["run_node"]);
            let mut branches = Vec::new();
            for b in el.children_named("run_node") {
                schema::check_sequence(
                    &mut d.cx,
                    b,
                    &[
                        schema::slot("preconditions", 0, schema::Occurs::Required),
                        schema::slot("update", 1, schema::Occurs::Many),
                    ],
                );
                let t = target(d, b, "node_name");
                let conds = b
                    .child("preconditions")
                    .map(|p| condition::condition_list(d, p));
                let ups = element_updates(d, b);
                branches.push(CondBranch {
                    condition: condition::conjunction(conds?),
                    target: t?,
                    updates: ups?,
                });
            }
            NodeKind::Conditional { branches }
        }
        _ => {
            schema::check_sequence(
                &mut d.cx,
                el,
                &[
                    schema::slot("update", 0, schema::Occurs::Many),
                    schema::slot("run_node", 1, schema::Occurs::Many),
                ],
            );
            updates = element_updates(d, el)?;
            let mut ts = Vec::new();
            for r in el.children_named("run_node") {
                schema::check_empty(&mut d.cx, r);
                if let Some(Some(t)) = target(d, r, "node_name") {
                    ts.push(t);
                }
            }
            NodeKind::Concurrent { targets: ts }
        }
    };
    Some(Node {
        name: name.to_string(),
        join: join?,
        kind,
        updates,
        wait: wait?,
        doc: String::new(),
    })
}

/// `Some(None)` when absent or zero, `None` after an error.
fn wait_time(d: &mut Doc, el: &Element) -> Option<Option<Decimal>> {
    match el.attr("wait_time").map(str::trim) {
        None | Some("") => Some(None),
        Some(_) => {
            let w = d.decimal_attr(el, "wait_time")?;
            if w.is_negative() {
                d.cx.error_at(
                    Code::InvalidTime,
                    Ctx::attr_pos(el, "wait_time"),
                    el.name,
                    format!("`wait_time=\"{w}\"` is negative"),
                    "a wait time is a delay in time units, at least 0",
                );
                return None;
            }
            Some((!w.is_zero()).then_some(w))
        }
    }
}

fn probability(d: &mut Doc, el: &Element) -> Option<Decimal> {
    let p = d.decimal_attr(el, "probability")?;
    if p < Decimal::ZERO || p > Decimal::ONE {
        d.cx.error_at(
            Code::ProbabilityOutOfRange,
            Ctx::attr_pos(el, "probability"),
            el.name,
            format!("branch probability {p} is outside [0, 1]"),
            "a probability lies between 0 and 1",
        );
        return None;
    }
    Some(p)
}

/// The `update` children of `el`, each one `formula_condition` read as assignments.
fn element_updates(d: &mut Doc, el: &Element) -> Option<Vec<Assignment>> {
    let mark = d.cx.mark();
    let mut out = Vec::new();
    for u in el.children_named("update") {
        schema::check_allowed(&mut d.cx, u, &["formula_condition"]);
        let fs: Vec<&Element> = u.children_named("formula_condition").collect();
        match fs.as_slice() {
            [f] => {
                if let Some(a) = assignment::assignments(d, f, "update") {
                    out.extend(a);
                }
            }
            [] => d.cx.error(
                Code::MissingElement,
                u,
                "`<update>` holds no `<formula_condition>`",
                "write the assignment as `<formula_condition>` with `=`",
            ),
            [_, second, ..] => d.cx.error(
                Code::DuplicateElement,
                second,
                "`<update>` holds more than one `<formula_condition>`",
                "write one `<update>` per assignment",
            ),
        }
    }
    (!d.cx.errors_since(mark)).then_some(out)
}
