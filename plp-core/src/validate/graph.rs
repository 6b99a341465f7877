//! The checks of control graphs.
//!
//! - graph names are identifiers, unique among graphs; node names are
//!   identifiers, unique within their graph;
//! - the root names a node of the graph ([`Code::MissingRoot`]); every
//!   successor (launcher `next`, branch targets, concurrent targets) names a
//!   node ([`Code::UnknownNode`]); nodes that cannot be reached from the root
//!   are warned about ([`Code::UnreachableNode`]);
//! - probabilistic nodes have branches ([`Code::EmptyNode`]), and fallback
//!   nodes runs to try; a launcher
//!   without runs, a conditional node without branches and a concurrent node
//!   without targets are warned about (the same code): they pass on, fail
//!   visibly, and end their branch respectively;
//! - recovery: a retry count is at least 1, and a retry wait comes with a
//!   retry ([`Code::InvalidRetry`]); a failure edge names a failure of its
//!   PLP ([`Code::UnknownFailure`], with the PLP's failures as hint) and a
//!   node; no two edges take the same failure ([`Code::DuplicateName`]); an
//!   edge for any failure comes last, and a fallback's runs have no edges
//!   of their own ([`Code::MisplacedFailureEdge`]); a retry or failure edge
//!   of a PLP that cannot fail that way is warned about
//!   ([`Code::RecoveryNeverUsed`]), and so is a node reached only through
//!   such edges ([`Code::UnreachableNode`]);
//! - branch probabilities lie in [0, 1] and sum to 1; guards are conditions;
//!   waits are `>= 0`;
//! - graph expressions (guards, node and branch updates) see the system's
//!   variables and constants; an invocation's bindings and updates also see
//!   the invoked PLP's parameters (and the updates may assign them);
//! - an invocation names a declared PLP ([`Code::UnknownPlp`], reported once
//!   per unknown name, and then its bindings are not checked); each binding
//!   names a parameter of that PLP ([`Code::UnknownParameter`]), at most once;
//!   every input parameter without a default is bound ([`Code::MissingBinding`]);
//!   an input, execution or non-observable binding's value fits the
//!   parameter's type; an output binding names a variable
//!   ([`Code::InvalidObservation`]) whose type can hold the parameter's values
//!   ([`Code::TypeMismatch`]; a narrower integer range is a
//!   [`Code::ValueOutOfRange`] warning).

use std::collections::VecDeque;

use crate::hash::HashMap;

use super::plp::plp_scope;
use super::{At, Ctx, distribution, names, probability};
use crate::decimal::Decimal;
use crate::diagnostic::{Code, ModelPath};
use crate::expr::typeck::{self, Scope, Symbol, Type};
use crate::expr::{Assignment, Expr};
use crate::model::{
    ControlGraph, Distribution, Given, Invocation, Node, NodeKind, ParameterKind, Plp, PlpBody,
    Recovery, System, VarType,
};

/// The first node of each name in a graph.
pub(crate) fn node_index(g: &ControlGraph) -> HashMap<&str, usize> {
    let mut idx = crate::hash::map_with_capacity(g.nodes.len());
    for (i, n) in g.nodes.iter().enumerate() {
        idx.entry(n.name.as_str()).or_insert(i);
    }
    idx
}

/// Checks every control graph.
pub(crate) fn check_all(ctx: &mut Ctx<'_>) {
    let sys = ctx.sys;
    names::check_unique(
        ctx,
        &"control graph",
        sys.graphs.iter().map(|g| g.name.as_str()),
        |i| ModelPath::graph(&sys.graphs[i].name),
    );
    for g in &sys.graphs {
        check_graph(ctx, g);
    }
}

/// Checks a control graph: its name, its nodes' names, its root, each node,
/// and (with a root) which nodes the root reaches.
fn check_graph<'s>(ctx: &mut Ctx<'s>, g: &'s ControlGraph) {
    let base = ModelPath::graph(&g.name);
    names::check_name(ctx, &g.name, "control graph", base.clone());
    names::check_unique(
        ctx,
        &format_args!("node of graph `{}`", g.name),
        g.nodes.iter().map(|n| n.name.as_str()),
        |i| base.clone().node(&g.nodes[i].name),
    );
    let idx = node_index(g);
    let root_ok = check_root(ctx, g, &idx, &base);
    for node in &g.nodes {
        check_node(ctx, g, &idx, &base, node);
    }
    if root_ok {
        check_reachability(ctx, g, &idx, &base);
    }
}

/// Whether the graph's root is one of its nodes (reported if not, with a
/// suggestion).
fn check_root(
    ctx: &mut Ctx<'_>,
    g: &ControlGraph,
    idx: &HashMap<&str, usize>,
    base: &ModelPath,
) -> bool {
    let root_ok = idx.contains_key(g.root.as_str());
    if !root_ok {
        let help = match crate::suggest::suggest(&g.root, g.nodes.iter().map(|n| n.name.as_str())) {
            Some(s) => format!("did you mean `{s}`?"),
            None if g.nodes.is_empty() => "add nodes to the graph and name one as its root".into(),
            None => format!(
                "set the root to one of the graph's nodes, e.g. `{}`",
                g.nodes[0].name
            ),
        };
        let message = if g.root.is_empty() {
            format!("the graph `{}` has no root", g.name)
        } else {
            format!(
                "the root `{}` of graph `{}` is not one of its nodes",
                g.root, g.name
            )
        };
        ctx.error(Code::MissingRoot, base.clone().field("root"), message, help);
    }
    root_ok
}

/// Checks a node: its name, updates and wait, then what its kind needs.
fn check_node<'s>(
    ctx: &mut Ctx<'s>,
    g: &'s ControlGraph,
    idx: &HashMap<&str, usize>,
    base: &ModelPath,
    node: &'s Node,
) {
    let scope = ctx.scope;
    let at = base.clone().node(&node.name);
    names::check_name(ctx, &node.name, "node", at.clone());
    ctx.assignments(&node.updates, scope, &at, "updates");
    if let Some(w) = node.wait {
        distribution::check_duration(ctx, w, "wait", at.clone().field("wait"));
    }
    check_node_kind(ctx, g, idx, node, &at);
}

/// Checks what a node's kind needs: its runs, branches or targets (an
/// empty node is reported), and the successors it names.
fn check_node_kind<'s>(
    ctx: &mut Ctx<'s>,
    g: &'s ControlGraph,
    idx: &HashMap<&str, usize>,
    node: &'s Node,
    at: &ModelPath,
) {
    let scope = ctx.scope;
    // An empty launcher, conditional or concurrent node still means
    // something (the original tool's examples use them as markers): a
    // warning. A probabilistic node without branches cannot choose.
    let empty = |ctx: &mut Ctx<'_>, what: &str, help: &str, error: bool| {
        let message = format!("the {} node `{}` {what}", node.kind_name(), node.name);
        if error {
            ctx.error(Code::EmptyNode, at.clone(), message, help);
        } else {
            ctx.warning(Code::EmptyNode, at.clone(), message, help);
        }
    };
    match &node.kind {
        NodeKind::Launcher { runs, next } => {
            if runs.is_empty() {
                empty(
                    ctx,
                    "runs no PLP: once its wait is over it passes on to its successor",
                    "add an invocation, or connect its predecessors to its successor directly",
                    false,
                );
            }
            for (i, inv) in runs.iter().enumerate() {
                check_invocation(ctx, inv, || at.clone().field("runs").index(i));
                if inv.recovery != Recovery::default() {
                    let rp = at.clone().field("runs").index(i);
                    check_recovery(ctx, g, idx, inv, &rp, false);
                }
            }
            if let Some(n) = next {
                check_target(ctx, g, idx, n, at.clone().field("next"));
            }
        }
        NodeKind::Fallback {
            runs,
            next,
            on_failure,
        } => {
            if runs.is_empty() {
                empty(
                    ctx,
                    "has no runs to try",
                    "add the runs it tries in order (`.run(…)`), or use a launcher",
                    true,
                );
            }
            for (i, inv) in runs.iter().enumerate() {
                let rp = at.clone().field("runs").index(i);
                check_invocation(ctx, inv, &rp);
                check_recovery(ctx, g, idx, inv, &rp, true);
            }
            if let Some(n) = next {
                check_target(ctx, g, idx, n, at.clone().field("next"));
            }
            if let Some(n) = on_failure {
                check_target(ctx, g, idx, n, at.clone().field("on_failure"));
            }
        }
        NodeKind::Probabilistic { branches } => {
            if branches.is_empty() {
                empty(
                    ctx,
                    "has no branches",
                    "add branches whose probabilities sum to 1",
                    true,
                );
            }
            let probs: Vec<_> = branches.iter().map(|b| b.probability).collect();
            probability::check_branches(ctx, &node.name, &probs, at.clone().field("branches"));
            for (i, b) in branches.iter().enumerate() {
                let bp = at.clone().field("branches").index(i);
                check_branch_end(ctx, g, idx, b.target.as_deref(), &b.updates, &bp);
            }
        }
        NodeKind::Conditional { branches } => {
            if branches.is_empty() {
                empty(
                    ctx,
                    "has no branches: reaching it is a visible failure (its `no_branch` location)",
                    "add guarded branches, or use a node that ends its branch",
                    false,
                );
            }
            for (i, b) in branches.iter().enumerate() {
                let bp = at.clone().field("branches").index(i);
                ctx.condition(&b.condition, scope, bp.clone().field("condition"));
                check_branch_end(ctx, g, idx, b.target.as_deref(), &b.updates, &bp);
            }
        }
        NodeKind::Concurrent { targets } => {
            if targets.is_empty() {
                empty(
                    ctx,
                    "starts nothing: once its wait is over it ends its branch",
                    "name the nodes it starts, or remove it",
                    false,
                );
            }
            for (i, t) in targets.iter().enumerate() {
                check_target(ctx, g, idx, t, at.clone().field("targets").index(i));
            }
        }
    }
}

/// Checks the end of the branch at `bp`: the successor it names, if any,
/// and its updates.
fn check_branch_end(
    ctx: &mut Ctx<'_>,
    g: &ControlGraph,
    idx: &HashMap<&str, usize>,
    target: Option<&str>,
    updates: &[Assignment],
    bp: &ModelPath,
) {
    if let Some(t) = target {
        check_target(ctx, g, idx, t, bp.clone().field("target"));
    }
    let scope = ctx.scope;
    ctx.assignments(updates, scope, bp, "updates");
}

fn check_target(
    ctx: &mut Ctx<'_>,
    g: &ControlGraph,
    idx: &HashMap<&str, usize>,
    name: &str,
    path: ModelPath,
) {
    if idx.contains_key(name) {
        return;
    }
    let help = match crate::suggest::suggest(name, g.nodes.iter().map(|n| n.name.as_str())) {
        Some(s) => format!("did you mean `{s}`?"),
        None => format!(
            "add a node `{name}` to graph `{}`, or leave the target out to end the branch",
            g.name
        ),
    };
    ctx.error(
        Code::UnknownNode,
        path,
        format!("graph `{}` has no node named `{name}`", g.name),
        help,
    );
}

fn check_reachability(
    ctx: &mut Ctx<'_>,
    g: &ControlGraph,
    idx: &HashMap<&str, usize>,
    base: &ModelPath,
) {
    let Some(&root) = idx.get(g.root.as_str()) else {
        return;
    };
    let seen = reachable(g, idx, root, |_, _| true);
    // Failure edges that no failure can take lead nowhere.
    let sys = ctx.sys;
    let plps = ctx.plps;
    let live = reachable(g, idx, root, |n, target| {
        edge_can_be_taken(sys, plps, n, target)
    });
    for (i, n) in g.nodes.iter().enumerate() {
        // Duplicates are reported as such, not as unreachable.
        if idx.get(n.name.as_str()) != Some(&i) {
            continue;
        }
        if !seen[i] {
            ctx.warning(
                Code::UnreachableNode,
                base.clone().node(&n.name),
                format!(
                    "node `{}` cannot be reached from the root `{}` of graph `{}`",
                    n.name, g.root, g.name
                ),
                "connect it from a reachable node, or remove it",
            );
        } else if !live[i] {
            ctx.warning(
                Code::UnreachableNode,
                base.clone().node(&n.name),
                format!(
                    "node `{}` is reached only through failure edges that no failure can take",
                    n.name
                ),
                "a PLP that cannot fail (or cannot fail that way) never follows its failure edge: connect the node otherwise, or remove it",
            );
        }
    }
}

/// The nodes reachable from `root` along the successors that `follow`
/// accepts (`follow(node, successor)`).
fn reachable(
    g: &ControlGraph,
    idx: &HashMap<&str, usize>,
    root: usize,
    follow: impl Fn(&Node, &str) -> bool,
) -> Vec<bool> {
    let mut seen = vec![false; g.nodes.len()];
    let mut queue = VecDeque::from([root]);
    seen[root] = true;
    while let Some(i) = queue.pop_front() {
        let n = &g.nodes[i];
        for s in n.successors() {
            if let Some(&j) = idx.get(s)
                && !seen[j]
                && follow(n, s)
            {
                seen[j] = true;
                queue.push_back(j);
            }
        }
    }
    seen
}

/// Whether some run may go from `n` to `target`: along an edge that is
/// not a failure edge, or along a failure edge that a failure can take.
fn edge_can_be_taken(sys: &System, plps: &HashMap<&str, usize>, n: &Node, target: &str) -> bool {
    let plp = |name: &str| plps.get(name).map(|&i| &sys.plps[i]);
    match &n.kind {
        NodeKind::Launcher { next, runs } => {
            next.as_deref() == Some(target)
                || runs.iter().any(|r| {
                    r.recovery.on_failure.iter().any(|e| {
                        e.target == target
                            && plp(&r.plp).is_none_or(|p| can_fail_with(p, e.failure.as_deref()))
                    })
                })
        }
        NodeKind::Fallback {
            next,
            runs,
            on_failure,
        } => {
            next.as_deref() == Some(target)
                || on_failure.as_deref() == Some(target)
                    && runs
                        .iter()
                        .all(|r| plp(&r.plp).is_none_or(|p| can_fail_with(p, None)))
        }
        _ => true,
    }
}

/// Whether a run of `p` can fail (with `failure`, when given): judged
/// from the model alone, erring towards yes (a constraint may always hold,
/// a case may never match: that is not known here).
pub(crate) fn can_fail_with(p: &Plp, failure: Option<&str>) -> bool {
    let positive = |g: &Given<Decimal>| match g {
        Given::Always(x) => !x.is_zero(),
        Given::Cases(cs) => cs.iter().any(|c| !c.then.is_zero()),
    };
    let below_one = |g: &Given<Decimal>| match g {
        Given::Always(x) => *x < Decimal::ONE,
        Given::Cases(_) => true,
    };
    let conditional = |g: &Given<Distribution>| !g.is_fixed();
    let failures = p.failures();
    let codes = match failure {
        Some(f) => failures.codes_matching(f),
        None => (0..failures.count()).collect(),
    };
    let names = failures.names();
    let possible = |name: &str| -> bool {
        if let Some(m) = p.failure_modes().iter().find(|m| m.name == name) {
            return positive(&m.probability);
        }
        match (name, &p.body) {
            ("general", PlpBody::Achieve(a)) => {
                general_possible(&a.success, &a.failure_modes, a.general_failure.as_ref())
            }
            ("general", PlpBody::Maintain(m)) => {
                general_possible(&m.success, &m.failure_modes, m.general_failure.as_ref())
            }
            ("general", _) => false,
            ("precondition", _) => !p.preconditions.is_empty(),
            ("no_runtime", PlpBody::Achieve(a)) => {
                conditional(&a.runtime_success)
                    || a.runtime_failure.as_ref().is_some_and(conditional)
            }
            ("no_runtime", _) => true,
            ("termination", PlpBody::Achieve(a)) => !a.failure_termination.is_empty(),
            ("termination", PlpBody::Maintain(m)) => !m.failure_termination.is_empty(),
            ("termination", PlpBody::Observe(o)) => !o.failure_termination.is_empty(),
            ("termination", PlpBody::Detect(d)) => !d.failure_termination.is_empty(),
            ("observe", PlpBody::Observe(o)) => positive(&o.failure_to_observe),
            ("missed", PlpBody::Detect(d)) => below_one(&d.true_positive),
            // Concurrency, resources, a maintained condition lost.
            _ => true,
        }
    };
    codes.iter().any(|&c| {
        let name = &names[c];
        match name.as_str() {
            // A conditional probability may have no case, or only zeros.
            "no_condition" | "no_outcome" => has_cases(p),
            n => possible(n),
        }
    })
}

/// Whether the remainder of an achieve or maintain choice, its general
/// failure, can be positive.
fn general_possible(
    success: &Given<Decimal>,
    modes: &[crate::model::FailureMode],
    general: Option<&Given<Decimal>>,
) -> bool {
    if let Some(g) = general {
        return match g {
            Given::Always(x) => !x.is_zero(),
            Given::Cases(cs) => cs.iter().any(|c| !c.then.is_zero()),
        };
    }
    let sum = |g: &Given<Decimal>| -> Option<Decimal> {
        match g {
            Given::Always(x) => Some(*x),
            Given::Cases(_) => None,
        }
    };
    let mut total = match sum(success) {
        Some(x) => x,
        None => return true,
    };
    for m in modes {
        match sum(&m.probability) {
            Some(x) => total = total + x,
            None => return true,
        }
    }
    total < Decimal::ONE
}

/// Whether some probability of the PLP is conditional (then no case may
/// hold, or every probability of a case may be zero).
fn has_cases(p: &Plp) -> bool {
    let cases = |g: &Given<Decimal>| matches!(g, Given::Cases(_));
    match &p.body {
        PlpBody::Achieve(a) => {
            cases(&a.success)
                || a.failure_modes.iter().any(|m| cases(&m.probability))
                || a.general_failure.as_ref().is_some_and(cases)
        }
        PlpBody::Maintain(m) => {
            cases(&m.success)
                || m.failure_modes.iter().any(|f| cases(&f.probability))
                || m.general_failure.as_ref().is_some_and(cases)
        }
        PlpBody::Observe(o) => cases(&o.failure_to_observe) || cases(&o.correct),
        PlpBody::Detect(d) => cases(&d.true_positive),
    }
}

/// Checks a run's recovery: its retry, and its failure edges (a fallback's
/// runs have none: the fallback tries the next run).
fn check_recovery(
    ctx: &mut Ctx<'_>,
    g: &ControlGraph,
    idx: &HashMap<&str, usize>,
    inv: &Invocation,
    path: &ModelPath,
    in_fallback: bool,
) {
    let r = &inv.recovery;
    match r.retry {
        Some(n) if n < 1 => ctx.error(
            Code::InvalidRetry,
            path.clone().field("retry"),
            format!("`retry({n})` never runs `{}` again", inv.plp),
            "retry at least once (`retry(1)`), or leave the retry out",
        ),
        None if r.retry_wait.is_some() => ctx.error(
            Code::InvalidRetry,
            path.clone().field("retry_wait"),
            format!(
                "a wait between attempts of `{}`, which is not retried",
                inv.plp
            ),
            "give the number of retries (`retry(2)`), or leave the wait out",
        ),
        _ => {}
    }
    if let Some(w) = r.retry_wait {
        distribution::check_duration(ctx, w, "retry wait", path.clone().field("retry_wait"));
    }
    let plp = ctx.plps.get(inv.plp.as_str()).map(|&i| &ctx.sys.plps[i]);
    if let Some(p) = plp
        && (r.retry.is_some() || !r.on_failure.is_empty())
        && !can_fail_with(p, None)
    {
        ctx.warning(
            Code::RecoveryNeverUsed,
            path.clone(),
            format!(
                "`{}` cannot fail, so its {} never apply",
                p.name,
                if r.on_failure.is_empty() { "retries" } else { "retries and failure edges" }
            ),
            "give the PLP a way to fail (a failure mode, a success probability below 1, …), or drop the recovery",
        );
    }
    let mut any_at: Option<usize> = None;
    let mut seen: Vec<&str> = Vec::new();
    for (j, e) in r.on_failure.iter().enumerate() {
        let at = path.clone().field("on_failure").index(j);
        if in_fallback {
            ctx.error(
                Code::MisplacedFailureEdge,
                at.clone(),
                format!(
                    "a run of a fallback node has a failure edge (to `{}`)",
                    e.target
                ),
                "when a run fails, the fallback tries the next one; give the fallback node itself the failure edge (`on_failure`)",
            );
            continue;
        }
        check_target(ctx, g, idx, &e.target, at.clone().field("target"));
        if let Some(first) = any_at {
            ctx.error(
                Code::MisplacedFailureEdge,
                at.clone(),
                format!(
                    "this failure edge of `{}` comes after the edge for any failure (edge {}), which takes every failure first",
                    inv.plp,
                    first + 1
                ),
                "put the edges for named failures before the one for any failure",
            );
        }
        let key = e.failure.as_deref().unwrap_or("");
        if seen.contains(&key) {
            ctx.error(
                Code::DuplicateName,
                at.clone(),
                match &e.failure {
                    Some(f) => format!("two failure edges of `{}` for `{f}`", inv.plp),
                    None => format!("two failure edges of `{}` for any failure", inv.plp),
                },
                "keep one edge per failure",
            );
        }
        seen.push(key);
        match &e.failure {
            None => {
                any_at.get_or_insert(j);
            }
            Some(f) => {
                let Some(p) = plp else { continue };
                let failures = p.failures();
                if failures.codes_matching(f).is_empty() {
                    let mut names = failures.names();
                    names.extend(["concurrent".to_string(), "resource".to_string()]);
                    let help = match crate::suggest::suggest(f, names.iter().map(String::as_str)) {
                        Some(s) => format!("did you mean `{s}`?"),
                        None => format!(
                            "the failures of `{}` are {}",
                            p.name,
                            failures
                                .names()
                                .iter()
                                .map(|n| format!("`{n}`"))
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    };
                    ctx.error(
                        Code::UnknownFailure,
                        at.field("failure"),
                        format!("`{}` has no failure named `{f}`", p.name),
                        help,
                    );
                } else if !can_fail_with(p, Some(f)) && can_fail_with(p, None) {
                    ctx.warning(
                        Code::RecoveryNeverUsed,
                        at,
                        format!(
                            "`{}` never fails with `{f}`, so this edge to `{}` is never taken",
                            p.name, e.target
                        ),
                        "give the failure a positive probability, or drop the edge",
                    );
                }
            }
        }
    }
}

/// Checks a run of a PLP at `path` (made into a path only for a finding:
/// a launcher can run thousands of PLPs).
fn check_invocation<'s>(ctx: &mut Ctx<'s>, inv: &'s Invocation, path: impl At) {
    if let Some(w) = inv.wait {
        distribution::check_duration(ctx, w, "wait", || path.path().field("wait"));
    }
    let sys = ctx.sys;
    let Some(&pi) = ctx.plps.get(inv.plp.as_str()) else {
        ctx.unknown_plps
            .entry(inv.plp.as_str())
            .or_default()
            .push(path.path().field("plp"));
        return;
    };
    if inv.bindings.is_empty() && inv.updates.is_empty() && sys.plps[pi].parameters.is_empty() {
        return;
    }
    let path = path.path();
    let plp = &sys.plps[pi];
    let scope = plp_scope(ctx.scope, plp, true);
    let mut bound: HashMap<&str, usize> = HashMap::default();
    for (j, b) in inv.bindings.iter().enumerate() {
        let at = path.clone().field("bindings").index(j);
        let Some(param) = plp.parameter(&b.param) else {
            let help = match crate::suggest::suggest(
                &b.param,
                plp.parameters.iter().map(|q| q.name.as_str()),
            ) {
                Some(s) => format!("did you mean `{s}`?"),
                None if plp.parameters.is_empty() => {
                    format!("`{}` has no parameters", plp.name)
                }
                None => format!(
                    "the parameters of `{}` are {}",
                    plp.name,
                    plp.parameters
                        .iter()
                        .map(|q| format!("`{}`", q.name))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            };
            ctx.error(
                Code::UnknownParameter,
                at.field("param"),
                format!("`{}` has no parameter named `{}`", plp.name, b.param),
                help,
            );
            continue;
        };
        if let Some(first) = bound.insert(b.param.as_str(), j) {
            bound.insert(b.param.as_str(), first);
            ctx.error(
                Code::DuplicateName,
                at.field("param"),
                format!(
                    "the parameter `{}` of `{}` is bound twice (bindings {} and {})",
                    b.param,
                    plp.name,
                    first + 1,
                    j + 1
                ),
                "bind each parameter once",
            );
            continue;
        }
        let value_at = at.field("value");
        if param.kind == ParameterKind::Output {
            check_output_binding(ctx, &plp.name, &param.name, &param.ty, &b.value, value_at);
        } else {
            let r = typeck::check_value(&b.value, &param.ty, &scope);
            ctx.expr_result(r, &value_at);
        }
    }
    for q in &plp.parameters {
        if q.kind == ParameterKind::Input
            && q.default.is_none()
            && !bound.contains_key(q.name.as_str())
        {
            ctx.error(
                Code::MissingBinding,
                path.clone().field("bindings"),
                format!(
                    "the input parameter `{}` of `{}` is not bound",
                    q.name, plp.name
                ),
                format!(
                    "bind it in the invocation (`{} = …`), or give the parameter a default",
                    q.name
                ),
            );
        }
    }
    ctx.assignments(&inv.updates, &scope, &path, "updates");
}

fn check_output_binding(
    ctx: &mut Ctx<'_>,
    plp: &str,
    param: &str,
    ty: &VarType,
    value: &Expr,
    path: ModelPath,
) {
    let var = match value {
        Expr::Var(n) => match ctx.scope.lookup(n) {
            Some(Symbol::Variable(vt)) => Some((n, vt)),
            _ => None,
        },
        _ => None,
    };
    let Some((name, vt)) = var else {
        let help = match value {
            Expr::Var(n) => match ctx.scope.lookup(n) {
                Some(s) => format!(
                    "`{n}` is a {}: bind the output to a variable that receives the result",
                    s.describe()
                ),
                None => match typeck::suggest_in_scope(n, ctx.scope) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => format!("declare a variable `{n}` to receive the result"),
                },
            },
            _ => "name the variable that receives the result".to_string(),
        };
        ctx.error(
            Code::InvalidObservation,
            path,
            format!(
                "the output parameter `{param}` of `{plp}` is bound to `{value}`, which is not a variable"
            ),
            help,
        );
        return;
    };
    let (pt, vty) = (Type::of_var_type(ty), Type::of_var_type(&vt));
    if !pt.fits(vty) {
        ctx.error(
            Code::TypeMismatch,
            path,
            format!(
                "the output parameter `{param}` of `{plp}` is {pt}, but the variable `{name}` it writes is {vty}"
            ),
            "bind the output to a variable of the same type",
        );
        return;
    }
    if let (VarType::Int { lo, hi }, VarType::Int { lo: vlo, hi: vhi }) = (ty, &vt)
        && (lo < vlo || hi > vhi)
        && lo <= hi
        && vlo <= vhi
    {
        ctx.warning(
            Code::ValueOutOfRange,
            path,
            format!(
                "the output parameter `{param}` of `{plp}` ranges over {ty}, wider than {vt} of `{name}`"
            ),
            "some observed values do not fit the variable: widen its range or narrow the parameter's",
        );
    }
}
