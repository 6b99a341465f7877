//! From the syntax of `control_graph!` ([`syntax`]) to the
//! graph IR: the head and its options, then each node and statement,
//! checked as it is read (what a node's kind has, bindings, updates,
//! retries and branches), with every mistake reported and the rest read.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use syn::parse::{ParseStream, Parser};
use syn::spanned::Spanned;
use syn::{Expr, Ident};

use plp_core::diagnostic::Code;
use plp_core::suggest::suggest;

use super::syntax;
use super::{Branch, Graph, Kind, Node, Run};
use crate::args::{ArgValue, Args, doc_of};
use crate::diag::{Ctxt, unknown_key};
use crate::expr::{self, Access, Num};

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

/// Parses the whole invocation into the graph IR.
pub fn parse(input: TokenStream, errors: &mut Ctxt) -> Option<Graph> {
    // The name first: once it is known, a graph is generated whatever
    // follows (an invalid one when the options or the body do not parse),
    // so that items using it report nothing more.
    let name = |input: ParseStream| {
        let attrs = input.call(syn::Attribute::parse_outer)?;
        let vis: syn::Visibility = input.parse()?;
        let ident: Ident = input.parse()?;
        let rest: TokenStream = input.parse()?;
        Ok((attrs, vis, ident, rest))
    };
    let (attrs, vis, ident, rest) = match name.parse2(input) {
        Ok(h) => h,
        Err(e) => {
            errors.push(e);
            return None;
        }
    };
    let tail = |input: ParseStream| {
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
        Ok((opts, body))
    };
    let (opts, body) = match tail.parse2(rest) {
        Ok(t) => t,
        Err(e) => {
            errors.push(e);
            (TokenStream::new(), TokenStream::new())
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
