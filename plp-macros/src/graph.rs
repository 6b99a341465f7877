//! `control_graph! { … }`: a control graph as a Rust item. Parse (statement
//! by statement, so every mistake is reported) → build and validate with
//! the `plp-core` graph builder → generate a module with `graph()`, a type
//! alias per PLP path (the one place rustc resolves it: a typo is one
//! "cannot find" error), the graph's `__META` description for `system!`,
//! const checks of each invocation's bindings against the PLP's parameters
//! (unknown parameter, unbound input) and, with a world, the check code for
//! conditions, updates and parameter bindings (each value typed against its
//! parameter through `Param<i>::Ty`).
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
use quote::{format_ident, quote};
use syn::parse::{ParseStream, Parser};
use syn::spanned::Spanned;
use syn::{Expr, Ident};

use plp_core::diagnostic::{Code, PathItem};
use plp_core::model::{ControlGraph, Join};

use crate::args::{ArgValue, Args, doc_of};
use crate::diag::{Ctxt, unknown_key};
use crate::expr::{self, Access, Num};
use plp_core::suggest::suggest;

mod codegen;
mod syntax;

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

struct Branch<C> {
    on: C,
    target: Option<Ident>,
    updates: Vec<String>,
    span: Span,
}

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
    fn runs(&self) -> &[Run] {
        match self {
            Kind::Launcher { runs, .. } | Kind::Fallback { runs, .. } => runs,
            _ => &[],
        }
    }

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

struct Node {
    name: Ident,
    doc: String,
    join: Option<Join>,
    wait: Option<Num>,
    updates: Vec<String>,
    kind: Kind,
}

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

const NODE_KINDS: &[&str] = &[
    "launcher",
    "probabilistic",
    "conditional",
    "concurrent",
    "fallback",
];

/// Lowers `x = 1, y = 2` as assignments, recording them for the check code
/// and what they read and write in `access` (the graph's when `None`).
fn updates(
    g: &mut Graph,
    exprs: Vec<Expr>,
    errors: &mut Ctxt,
    access: Option<&mut Access>,
) -> Vec<String> {
    let mut out = Vec::new();
    let mut local = Access::default();
    for e in exprs {
        if let Some(t) = expr::assignment(&e, errors) {
            local.of(&e);
            g.stmts.push(quote!(#e));
            out.push(t);
        }
    }
    match access {
        Some(a) => a.merge(local),
        None => g.access.merge(local),
    }
    out
}

/// `retry(n)` or `retry(n, wait = w)` of a run.
fn retry(run: &mut Run, r: syntax::Retry, errors: &mut Ctxt) {
    let usage = syntax::RETRY_USAGE;
    let mut args = r.args.into_iter();
    let Some(count) = args.next() else {
        return errors.at(r.span, usage);
    };
    let Some(n) = expr::num(&count, errors) else {
        return;
    };
    match n.text.parse::<i64>() {
        Ok(k) => run.retry = Some((k, n.span)),
        Err(_) => errors.at(
            n.span,
            format!(
                "`retry({})` needs a whole number of attempts [{}]",
                n.text,
                Code::InvalidRetry
            ),
        ),
    }
    for a in args {
        match &a {
            Expr::Assign(w) if expr::single_ident(&w.left).is_some_and(|i| i == "wait") => {
                run.retry_wait = expr::num(&w.right, errors);
            }
            other => errors.at(other.span(), usage),
        }
    }
}

/// Takes the outcomes a condition reads (`grasp.failed_slip`) out of it
/// for the world's type check, and records each with the PLP's alias, for
/// the check that the PLP has that outcome.
fn outcomes(g: &mut Graph, e: &mut Expr) {
    let mut found = Vec::new();
    expr::take_outcomes(e, &mut found);
    for (plp, outcome) in found {
        let (alias, _) = plp_alias(g, &syn::Path::from(plp));
        g.outcomes.push((alias, outcome));
    }
}

fn plp_alias(g: &mut Graph, path: &syn::Path) -> (Ident, String) {
    let key = quote!(#path).to_string();
    let name = path
        .segments
        .last()
        .map(|s| s.ident.to_string())
        .unwrap_or_default();
    if let Some((_, a, _)) = g.plps.iter().find(|(k, _, _)| *k == key) {
        return (a.clone(), name);
    }
    let alias = format_ident!("__plp_{}", g.plps.len());
    g.plps.push((key, alias.clone(), path.clone()));
    (alias, name)
}

/// The bindings of a run, `param = value`: each parameter once.
fn bindings(name: &str, exprs: Vec<Expr>, errors: &mut Ctxt) -> Vec<(Ident, String, Expr)> {
    let mut bindings: Vec<(Ident, String, Expr)> = Vec::new();
    for e in exprs {
        let usage = "write a binding as `parameter = value`";
        let Some((p, value)) = expr::named(&e, usage, "parameter", errors) else {
            continue;
        };
        if bindings.iter().any(|(b, _, _)| *b == p) {
            errors.at(
                p.span(),
                format!(
                    "the parameter `{p}` of `{name}` is bound twice [{}]\n  = help: bind each parameter once",
                    Code::DuplicateName
                ),
            );
            continue;
        }
        if let Some(t) = expr::text(value, errors) {
            bindings.push((p, t, value.clone()));
        }
    }
    bindings
}

/// `run plp(…) [clauses]`: one run of a launcher or fallback.
fn run(g: &mut Graph, s: syntax::RunStmt, errors: &mut Ctxt) -> Run {
    let (alias, name) = plp_alias(g, &s.path);
    let bindings = bindings(&name, s.bindings.unwrap_or_default(), errors);
    let mut access = Access::default();
    for (_, _, v) in &bindings {
        access.of(v);
    }
    let mut run = Run {
        path: s.path,
        alias,
        name,
        bindings,
        wait: None,
        updates: Vec::new(),
        retry: None,
        retry_wait: None,
        on_failure: Vec::new(),
        access,
    };
    for clause in s.clauses {
        match clause {
            syntax::Clause::Wait(e) => run.wait = expr::num(&e, errors),
            syntax::Clause::Retry(r) => retry(&mut run, r, errors),
            syntax::Clause::OnFailure(e) => run.on_failure.push((e.failure, e.target)),
            syntax::Clause::Update(u) => {
                run.updates = updates(g, u, errors, Some(&mut run.access));
            }
        }
    }
    run
}

/// `if cond => node [update …]` of a conditional node.
fn condition_branch(g: &mut Graph, b: syntax::Branch, errors: &mut Ctxt) -> Option<Branch<String>> {
    let text = expr::text(&b.on, errors)?;
    g.access.of(&b.on);
    let mut checked = b.on.clone();
    outcomes(g, &mut checked);
    g.conds.push(checked);
    Some(Branch {
        on: text,
        target: b.target.0,
        updates: updates(g, b.updates, errors, None),
        span: b.on.span(),
    })
}

/// `p => node [update …]` of a probabilistic node.
fn weighted_branch(g: &mut Graph, b: syntax::Branch, errors: &mut Ctxt) -> Option<Branch<Num>> {
    let n = expr::num(&b.on, errors)?;
    Some(Branch {
        span: n.span,
        on: n,
        target: b.target.0,
        updates: updates(g, b.updates, errors, None),
    })
}

impl Kind {
    /// The statements this kind of node has, by first word.
    fn words(&self) -> &'static [&'static str] {
        match self {
            Kind::Launcher { .. } => &["join", "wait", "update", "run", "then"],
            Kind::Conditional(_) => &["join", "wait", "update", "if"],
            Kind::Probabilistic(_) => &["join", "wait", "update"],
            Kind::Concurrent(_) => &["join", "wait", "update", "start"],
            Kind::Fallback { .. } => &["join", "wait", "update", "run", "then", "on_failure"],
        }
    }

    /// Whether the statement ahead is one this node has: a statement word
    /// of the kind, or (probabilistic) a branch `p => node`.
    fn has_statement(&self, input: ParseStream) -> bool {
        let word = syntax::first_word(input).map(|w| w.to_string());
        if word.as_deref().is_some_and(|w| self.words().contains(&w)) {
            return true;
        }
        matches!(self, Kind::Probabilistic(_)) && {
            let fork = input.fork();
            Expr::parse_without_eager_brace(&fork).is_ok() && fork.peek(syn::Token![=>])
        }
    }

    /// The error for a statement this node does not have.
    fn unknown_statement(&self, input: ParseStream, errors: &mut Ctxt) {
        let span = input.span();
        let w = syntax::first_word(input)
            .map(|w| w.to_string())
            .unwrap_or_default();
        let kind = self.name();
        let hint = if matches!(self, Kind::Probabilistic(_)) {
            " (branches are `0.5 => node;`)"
        } else {
            ""
        };
        match suggest(&w, self.words().iter().copied()) {
            Some(s) if !w.is_empty() => errors.at(
                span,
                format!("unknown statement `{w}` in a {kind} node; did you mean `{s}`?"),
            ),
            _ => errors.at(
                span,
                format!(
                    "unexpected statement in a {kind} node; expected one of: {}{hint}",
                    self.words().join(", ")
                ),
            ),
        }
    }
}

/// Lowers one statement into the node.
fn node_stmt(g: &mut Graph, node: &mut Node, stmt: syntax::Stmt, errors: &mut Ctxt) {
    use syntax::Stmt;
    match (stmt, &mut node.kind) {
        (Stmt::Join(j), _) => node.join = Some(j),
        (Stmt::Wait(e), _) => node.wait = expr::num(&e, errors),
        (Stmt::Update(u), _) => node.updates.extend(updates(g, u, errors, None)),
        (Stmt::Run(r), Kind::Launcher { runs, .. } | Kind::Fallback { runs, .. }) => {
            runs.push(run(g, r, errors));
        }
        (Stmt::Then(t), Kind::Launcher { then, .. } | Kind::Fallback { then, .. }) => *then = t.0,
        (Stmt::OnFailure(e), Kind::Fallback { on_failure, .. }) => match e.failure {
            None => *on_failure = Some(e.target),
            Some(f) => errors.at(
                f.span(),
                format!(
                    "a fallback's failure edge is taken when every run has failed, whatever the failure; write `on_failure -> node;` [{}]",
                    Code::MisplacedFailureEdge
                ),
            ),
        },
        (Stmt::Start(t), Kind::Concurrent(ts)) => ts.push(t),
        (Stmt::If(b), Kind::Conditional(_)) => {
            if let Some(b) = condition_branch(g, b, errors)
                && let Kind::Conditional(bs) = &mut node.kind
            {
                bs.push(b);
            }
        }
        (Stmt::Weighted(b), Kind::Probabilistic(_)) => {
            if let Some(b) = weighted_branch(g, b, errors)
                && let Kind::Probabilistic(bs) = &mut node.kind
            {
                bs.push(b);
            }
        }
        // `has_statement` lets through only the statements of the kind.
        _ => {}
    }
}

/// Reads a node's body statement by statement: a statement the node does
/// not have, or with a syntax error, is reported and skipped, and the rest
/// are read.
fn node_body(g: &mut Graph, node: &mut Node, body: TokenStream, errors: &mut Ctxt) {
    let read = |input: ParseStream| {
        while !input.is_empty() {
            if input.peek(syn::Token![;]) {
                input.parse::<syn::Token![;]>()?;
                continue;
            }
            if !node.kind.has_statement(input) {
                node.kind.unknown_statement(input, errors);
                syntax::skip_statement(input)?;
                continue;
            }
            match input.parse::<syntax::Stmt>().and_then(|s| {
                syntax::semicolon(input)?;
                Ok(s)
            }) {
                Ok(s) => node_stmt(g, node, s, errors),
                Err(e) => {
                    errors.push(e);
                    syntax::skip_statement(input)?;
                }
            }
        }
        Ok(())
    };
    if let Err(e) = Parser::parse2(read, body) {
        errors.push(e);
    }
}

/// A node declaration: its kind, a unique name, its statements.
fn node(g: &mut Graph, decl: syntax::NodeDecl, errors: &mut Ctxt) {
    let kind = match decl.kind.to_string().as_str() {
        "launcher" => Kind::Launcher {
            runs: Vec::new(),
            then: None,
        },
        "probabilistic" => Kind::Probabilistic(Vec::new()),
        "conditional" => Kind::Conditional(Vec::new()),
        "concurrent" => Kind::Concurrent(Vec::new()),
        "fallback" => Kind::Fallback {
            runs: Vec::new(),
            then: None,
            on_failure: None,
        },
        other => {
            return unknown_key(errors, decl.kind.span(), "node kind", other, NODE_KINDS);
        }
    };
    let name = decl.name;
    if g.nodes.iter().any(|n| n.name == name) {
        return errors.at(
            name.span(),
            format!("duplicate node `{name}`: node names are unique within a graph [PLP0104]"),
        );
    }
    let mut node = Node {
        name,
        doc: doc_of(&decl.attrs),
        join: None,
        wait: None,
        updates: Vec::new(),
        kind,
    };
    node_body(g, &mut node, decl.body, errors);
    g.nodes.push(node);
}

fn parse(input: TokenStream, errors: &mut Ctxt) -> Option<Graph> {
    let head = |input: ParseStream| {
        let attrs = input.call(syn::Attribute::parse_outer)?;
        let vis: syn::Visibility = input.parse()?;
        let ident: Ident = input.parse()?;
        let opts = if input.peek(syn::token::Paren) {
            let c;
            syn::parenthesized!(c in input);
            c.parse::<TokenStream>()?
        } else {
            TokenStream::new()
        };
        let body;
        syn::braced!(body in input);
        let body: TokenStream = body.parse()?;
        Ok((attrs, vis, ident, opts, body))
    };
    let (attrs, vis, ident, opts, body) = match head.parse2(input) {
        Ok(h) => h,
        Err(e) => {
            errors.push(e);
            return None;
        }
    };
    // An option with a syntax error is left out; the graph is still generated.
    let opts = Args::recover(opts, errors);
    let mut g = Graph {
        name: ident.to_string(),
        ident: ident.clone(),
        vis,
        doc: doc_of(&attrs),
        world: None,
        root: None,
        deny_warnings: false,
        nodes: Vec::new(),
        plps: Vec::new(),
        outcomes: Vec::new(),
        conds: Vec::new(),
        stmts: Vec::new(),
        access: Access::default(),
    };
    for a in &opts.0 {
        match (a.key.to_string().as_str(), &a.value) {
            ("world", ArgValue::Eq(Expr::Path(p))) => g.world = Some(p.path.clone()),
            ("root", ArgValue::Eq(e)) => match expr::single_ident(e) {
                Some(r) => g.root = Some(r.clone()),
                None => errors.at(e.span(), "expected a node name"),
            },
            (
                "name",
                ArgValue::Eq(Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Str(s),
                    ..
                })),
            ) => g.name = s.value(),
            ("deny_warnings", ArgValue::Flag) => g.deny_warnings = true,
            (k, _) => unknown_key(
                errors,
                a.span(),
                "graph option",
                k,
                &[
                    "world = World",
                    "root = node",
                    "name = \"…\"",
                    "deny_warnings",
                ],
            ),
        }
    }
    // Nodes: [attrs] kind name { statements }; a malformed one ends the list.
    let mut decls = Vec::new();
    let read = |input: ParseStream| {
        while !input.is_empty() {
            decls.push(input.parse::<syntax::NodeDecl>()?);
        }
        Ok(())
    };
    let malformed = Parser::parse2(read, body).err();
    for d in decls {
        node(&mut g, d, errors);
    }
    if let Some(e) = malformed {
        errors.push(e);
    }
    Some(g)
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
    let Some(g) = parse(input, &mut errors) else {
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
