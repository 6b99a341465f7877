//! `control_graph! { … }`: a control graph as a Rust item. Parse (the
//! grammar as `syn` Parse impls in [`syntax`], turned into the IR below by
//! [`lower`], statement by statement, so every mistake is reported) → build
//! and validate with the `plp-core` graph builder (here) → generate
//! ([`codegen`]) a module with `graph()`, a type alias per PLP path (the one
//! place rustc resolves it: a typo is one "cannot find" error), the graph's
//! `__META` description for `system!`, const checks of each invocation's
//! bindings against the PLP's parameters (unknown parameter, unbound input)
//! and, with a world, the check code for conditions, updates and parameter
//! bindings (each value typed against its parameter through `Param<i>::Ty`).
//!
//! ```text
//! control_graph! {
//!     /// Doc of the graph.
//!     pub cross_door(world = Door, root = go_to_door) {
//!         launcher go_to_door {
//!             run move_to(destination = doorway);
//!             run is_door_open;
//!             then decide;
//!         }
//!         conditional decide {
//!             if door_seen_open => go_through;
//!             if !door_seen_open => open;
//!         }
//!         probabilistic pick { 0.75 => room_b; 0.25 => end update gave_up = true; }
//!         concurrent fork { start a; start b; }
//!         launcher both { join all; wait 2.0; update attempts = 0; run p wait 1.0 update x = 1; }
//!         launcher pick_up {
//!             run grasp retry(2, wait = 0.5) on_failure(slip) -> regrasp on_failure -> give_up;
//!             then go_home;
//!         }
//!         conditional why { if grasp.failed_slip => regrasp; if !grasp.failed_slip => give_up; }
//!         fallback route { run navigate(via = 1); run navigate(via = 2) retry(1); then deliver; on_failure -> give_up; }
//!     }
//! }
//! ```
//!
//! A condition may read the outcome of a PLP's last run (`grasp.succeeded`,
//! `grasp.failed_slip`): the PLP is named by its path, as in `run`, and the
//! outcome is checked against it at compile time (`PLP0002`).

use proc_macro2::{Span, TokenStream};
use syn::spanned::Spanned;
use syn::{Expr, Ident};

use plp_core::diagnostic::{Code, PathItem};
use plp_core::model::{ControlGraph, Join};

use crate::diag::Ctxt;
use crate::expr::{Access, Num};

mod codegen;
mod lower;
mod syntax;

/// One run of a PLP in a launcher or fallback.
struct Run {
    path: syn::Path,
    alias: Ident,
    name: String,
    bindings: Vec<(Ident, String, Expr)>,
    wait: Option<Num>,
    updates: Vec<String>,
    /// `retry(n)` and its `wait = w`, with the span of the count.
    retry: Option<(i64, Span)>,
    retry_wait: Option<Num>,
    /// `on_failure[(failure)] -> node`, in order.
    on_failure: Vec<(Option<Ident>, Ident)>,
    /// The names its bindings and updates read and write.
    access: Access,
}

/// A branch of a conditional (`C`: the condition text) or probabilistic
/// (`C`: the probability) node.
struct Branch<C> {
    on: C,
    target: Option<Ident>,
    updates: Vec<String>,
    span: Span,
}

/// What a node does, by kind.
enum Kind {
    Launcher {
        runs: Vec<Run>,
        then: Option<Ident>,
    },
    Probabilistic(Vec<Branch<Num>>),
    Conditional(Vec<Branch<String>>),
    Concurrent(Vec<Ident>),
    Fallback {
        runs: Vec<Run>,
        then: Option<Ident>,
        on_failure: Option<Ident>,
    },
}

impl Kind {
    /// The runs of a launcher or fallback (none for other kinds).
    fn runs(&self) -> &[Run] {
        match self {
            Kind::Launcher { runs, .. } | Kind::Fallback { runs, .. } => runs,
            _ => &[],
        }
    }

    /// The kind's word in the macro.
    fn name(&self) -> &'static str {
        match self {
            Kind::Launcher { .. } => "launcher",
            Kind::Conditional(_) => "conditional",
            Kind::Probabilistic(_) => "probabilistic",
            Kind::Concurrent(_) => "concurrent",
            Kind::Fallback { .. } => "fallback",
        }
    }
}

/// One node of the graph.
struct Node {
    name: Ident,
    doc: String,
    join: Option<Join>,
    wait: Option<Num>,
    updates: Vec<String>,
    kind: Kind,
}

/// The parsed graph: its head, nodes, and what the checks need.
struct Graph {
    name: String,
    ident: Ident,
    vis: syn::Visibility,
    doc: String,
    world: Option<syn::Path>,
    root: Option<Ident>,
    deny_warnings: bool,
    nodes: Vec<Node>,
    /// Distinct PLP paths, each with its alias.
    plps: Vec<(String, Ident, syn::Path)>,
    /// The outcomes conditions read: the PLP's alias and the outcome.
    outcomes: Vec<(Ident, Ident)>,
    conds: Vec<Expr>,
    stmts: Vec<TokenStream>,
    /// The names the guards and node and branch updates read and write.
    access: Access,
}

fn common<K>(
    n: &Node,
    mut nb: plp_core::builder::NodeBuilder<K>,
) -> plp_core::builder::NodeBuilder<K> {
    if let Some(j) = n.join {
        nb = nb.join(j);
    }
    if let Some(w) = &n.wait {
        nb = nb.wait(w.text.as_str());
    }
    for u in &n.updates {
        nb = nb.update(u.as_str());
    }
    if !n.doc.is_empty() {
        nb = nb.doc(n.doc.as_str());
    }
    nb
}

type Table = Vec<(Vec<PathItem>, Span)>;

/// The spans of run `i` of node `np`: the PLP, its bindings, its retry and
/// its failure edges (their failures and targets).
fn run_spans(spans: &mut Table, np: &[PathItem], i: usize, r: &Run) {
    let at = |items: &[PathItem]| {
        let mut v = np.to_vec();
        v.extend_from_slice(&[PathItem::Field("runs".into()), PathItem::Index(i)]);
        v.extend_from_slice(items);
        v
    };
    spans.push((at(&[]), r.path.span()));
    for (j, (p, _, _)) in r.bindings.iter().enumerate() {
        spans.push((
            at(&[PathItem::Field("bindings".into()), PathItem::Index(j)]),
            p.span(),
        ));
    }
    if let Some((_, span)) = r.retry {
        spans.push((at(&[PathItem::Field("retry".into())]), span));
    }
    if let Some(w) = &r.retry_wait {
        spans.push((at(&[PathItem::Field("retry_wait".into())]), w.span));
    }
    for (j, (failure, target)) in r.on_failure.iter().enumerate() {
        let edge = [PathItem::Field("on_failure".into()), PathItem::Index(j)];
        spans.push((
            at(&edge),
            failure.as_ref().map_or(target.span(), Ident::span),
        ));
        if let Some(f) = failure {
            let mut p = edge.to_vec();
            p.push(PathItem::Field("failure".into()));
            spans.push((at(&p), f.span()));
        }
        let mut p = edge.to_vec();
        p.push(PathItem::Field("target".into()));
        spans.push((at(&p), target.span()));
    }
}

/// A launcher's or fallback's runs and successor, as builder calls.
fn with_runs<K: plp_core::builder::RunsKind>(
    mut nb: plp_core::builder::NodeBuilder<K>,
    runs: &[Run],
    then: Option<&Ident>,
) -> plp_core::builder::NodeBuilder<K> {
    for r in runs {
        nb = nb.invoke(r.name.as_str(), |rb| run_builder(r, rb));
    }
    match then {
        Some(t) => nb.then(t.to_string()),
        None => nb,
    }
}

/// A run's builder calls: its bindings, wait, updates and recovery.
fn run_builder(r: &Run, mut rb: plp_core::builder::RunBuilder) -> plp_core::builder::RunBuilder {
    for (p, t, _) in &r.bindings {
        rb = rb.bind(p.to_string(), t.as_str());
    }
    if let Some(w) = &r.wait {
        rb = rb.wait(w.text.as_str());
    }
    for u in &r.updates {
        rb = rb.update(u.as_str());
    }
    if let Some((n, _)) = r.retry {
        rb = rb.retry(n);
    }
    if let Some(w) = &r.retry_wait {
        rb = rb.retry_wait(w.text.as_str());
    }
    for (failure, target) in &r.on_failure {
        rb = match failure {
            Some(f) => rb.on_failure_of(f.to_string(), target.to_string()),
            None => rb.on_failure(target.to_string()),
        };
    }
    rb
}

fn build(g: &Graph) -> (plp_core::builder::ControlGraphBuilder, Table) {
    let mut spans: Table = vec![(vec![], g.ident.span())];
    let mut b = ControlGraph::builder(g.name.as_str()).doc(g.doc.as_str());
    for n in &g.nodes {
        let np = vec![PathItem::Node(n.name.to_string())];
        spans.push((np.clone(), n.name.span()));
        let f = |p: &Vec<PathItem>, items: &[PathItem]| {
            let mut v = p.clone();
            v.extend_from_slice(items);
            v
        };
        let name = n.name.to_string();
        if let Kind::Launcher { runs, then } | Kind::Fallback { runs, then, .. } = &n.kind {
            for (i, r) in runs.iter().enumerate() {
                run_spans(&mut spans, &np, i, r);
            }
            if let Some(t) = then {
                spans.push((f(&np, &[PathItem::Field("then".into())]), t.span()));
                spans.push((f(&np, &[PathItem::Field("next".into())]), t.span()));
            }
        }
        match &n.kind {
            Kind::Launcher { runs, then } => {
                b = b.launcher(name, |l| with_runs(common(n, l), runs, then.as_ref()));
            }
            Kind::Fallback {
                runs,
                then,
                on_failure,
            } => {
                if let Some(t) = on_failure {
                    spans.push((f(&np, &[PathItem::Field("on_failure".into())]), t.span()));
                }
                b = b.fallback(name, |fb| {
                    let fb = with_runs(common(n, fb), runs, then.as_ref());
                    match on_failure {
                        Some(t) => fb.on_failure(t.to_string()),
                        None => fb,
                    }
                });
            }
            Kind::Probabilistic(bs) => {
                for (i, br) in bs.iter().enumerate() {
                    spans.push((
                        f(
                            &np,
                            &[PathItem::Field("branches".into()), PathItem::Index(i)],
                        ),
                        br.span,
                    ));
                }
                b = b.probabilistic(name, |mut p| {
                    p = common(n, p);
                    for br in bs {
                        let u = br.updates.join("; ");
                        p = match &br.target {
                            Some(t) => {
                                p.branch_with(br.on.text.as_str(), t.to_string(), u.as_str())
                            }
                            None => p.end_with(br.on.text.as_str(), u.as_str()),
                        };
                    }
                    p
                });
            }
            Kind::Conditional(bs) => {
                for (i, br) in bs.iter().enumerate() {
                    let bp = f(
                        &np,
                        &[PathItem::Field("branches".into()), PathItem::Index(i)],
                    );
                    spans.push((bp.clone(), br.span));
                    if let Some(t) = &br.target {
                        spans.push((f(&bp, &[PathItem::Field("target".into())]), t.span()));
                    }
                }
                b = b.conditional(name, |mut c| {
                    c = common(n, c);
                    for br in bs {
                        let u = br.updates.join("; ");
                        c = match &br.target {
                            Some(t) => c.branch_with(br.on.as_str(), t.to_string(), u.as_str()),
                            None => c.end_with(br.on.as_str(), u.as_str()),
                        };
                    }
                    c
                });
            }
            Kind::Concurrent(ts) => {
                for (i, t) in ts.iter().enumerate() {
                    spans.push((
                        f(
                            &np,
                            &[PathItem::Field("targets".into()), PathItem::Index(i)],
                        ),
                        t.span(),
                    ));
                }
                b = b.concurrent(name, |mut c| {
                    c = common(n, c);
                    for t in ts {
                        c = c.target(t.to_string());
                    }
                    c
                });
            }
        }
    }
    if let Some(r) = &g.root {
        spans.push((vec![PathItem::Field("root".into())], r.span()));
        b = b.root(r.to_string());
    }
    (b, spans)
}

/// Codes that need the PLPs or the world: rustc and the assembled system check them.
const NEEDS_SYSTEM: &[Code] = &[
    Code::UnknownPlp,
    Code::UnknownParameter,
    Code::MissingBinding,
    Code::UnknownName,
    Code::TypeMismatch,
    Code::AssignToConstant,
    Code::InvalidAssignTarget,
    Code::NoControlGraph,
    Code::ConcurrentStart,
    Code::TranslateExpr,
];

fn validate(g: &Graph, errors: &mut Ctxt) {
    if g.nodes.is_empty() {
        errors.at(
            g.ident.span(),
            format!(
                "control graph `{}` has no nodes, so it has no root [PLP0107]",
                g.name
            ),
        );
        return;
    }
    let (b, spans) = build(g);
    let found = match plp_core::model::System::builder("__plp_graph")
        .graph(b)
        .build_with_warnings()
    {
        Ok((_, w)) => w,
        Err(ds) => ds,
    };
    for d in found.iter() {
        if NEEDS_SYSTEM.contains(&d.code) || (!d.is_error() && !g.deny_warnings) {
            continue;
        }
        let path = match d.path.0.first() {
            Some(PathItem::Graph(_)) => &d.path.0[1..],
            _ => &d.path.0[..],
        };
        let span = crate::plp::span_for(&spans, path).unwrap_or(g.ident.span());
        let mut msg = crate::diag::render(d);
        if !d.is_error() {
            msg.push_str("\n  = note: a warning, made an error by `deny_warnings`");
        }
        errors.at(span, msg);
    }
}

/// The whole expansion of `control_graph!`.
pub fn expand(input: TokenStream) -> TokenStream {
    let mut errors = Ctxt::new();
    let Some(g) = lower::parse(input, &mut errors) else {
        return errors.into_compile_errors();
    };
    if errors.is_empty() {
        validate(&g, &mut errors);
    }
    let valid = errors.is_empty();
    let mut out = errors.into_compile_errors();
    out.extend(codegen::codegen(&g, valid));
    out
}
