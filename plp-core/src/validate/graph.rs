//! The checks of control graphs.
//!
//! - graph names are identifiers, unique among graphs; node names are
//!   identifiers, unique within their graph;
//! - the root names a node of the graph ([`Code::MissingRoot`]); every
//!   successor (launcher `next`, branch targets, concurrent targets) names a
//!   node ([`Code::UnknownNode`]); nodes that cannot be reached from the root
//!   are warned about ([`Code::UnreachableNode`]);
//! - probabilistic nodes have branches ([`Code::EmptyNode`]); a launcher
//!   without runs, a conditional node without branches and a concurrent node
//!   without targets are warned about (the same code): they pass on, fail
//!   visibly, and end their branch respectively;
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
use crate::diagnostic::{Code, ModelPath};
use crate::expr::Expr;
use crate::expr::typeck::{self, Scope, Symbol, Type};
use crate::model::{ControlGraph, Invocation, NodeKind, ParameterKind, VarType};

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
    let root_ok = idx.contains_key(g.root.as_str());
    if !root_ok {
        let help = match typeck::suggest(&g.root, g.nodes.iter().map(|n| n.name.as_str())) {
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
    let scope = ctx.scope;
    for node in &g.nodes {
        let at = base.clone().node(&node.name);
        names::check_name(ctx, &node.name, "node", at.clone());
        ctx.assignments(&node.updates, scope, &at, "updates");
        if let Some(w) = node.wait {
            distribution::check_duration(ctx, w, "wait", at.clone().field("wait"));
        }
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
                }
                if let Some(n) = next {
                    check_target(ctx, g, &idx, n, at.clone().field("next"));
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
                    if let Some(t) = &b.target {
                        check_target(ctx, g, &idx, t, bp.clone().field("target"));
                    }
                    ctx.assignments(&b.updates, scope, &bp, "updates");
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
                    if let Some(t) = &b.target {
                        check_target(ctx, g, &idx, t, bp.clone().field("target"));
                    }
                    ctx.assignments(&b.updates, scope, &bp, "updates");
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
                    check_target(ctx, g, &idx, t, at.clone().field("targets").index(i));
                }
            }
        }
    }
    if root_ok {
        check_reachability(ctx, g, &idx, &base);
    }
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
    let help = match typeck::suggest(name, g.nodes.iter().map(|n| n.name.as_str())) {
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
    let mut seen = vec![false; g.nodes.len()];
    let mut queue = VecDeque::from([root]);
    seen[root] = true;
    while let Some(i) = queue.pop_front() {
        for s in g.nodes[i].successors() {
            if let Some(&j) = idx.get(s)
                && !seen[j]
            {
                seen[j] = true;
                queue.push_back(j);
            }
        }
    }
    for (i, n) in g.nodes.iter().enumerate() {
        // Duplicates are reported as such, not as unreachable.
        if !seen[i] && idx.get(n.name.as_str()) == Some(&i) {
            ctx.warning(
                Code::UnreachableNode,
                base.clone().node(&n.name),
                format!(
                    "node `{}` cannot be reached from the root `{}` of graph `{}`",
                    n.name, g.root, g.name
                ),
                "connect it from a reachable node, or remove it",
            );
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
            let help =
                match typeck::suggest(&b.param, plp.parameters.iter().map(|q| q.name.as_str())) {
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
