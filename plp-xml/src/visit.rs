//! Walks over every expression and assignment of a PLP or a control graph,
//! for the passes of project assembly (type inference, coercions).

use plp_core::expr::{Assignment, Effect, Expr};
use plp_core::model::{ControlGraph, Given, Initially, NodeKind, Plp, PlpBody, Termination};

/// What a walk does at each expression and each assignment. Expressions are
/// visited top-down (a node before its operands); an assignment's value is
/// visited as an expression after the assignment itself.
pub(crate) trait Visitor {
    /// Called for every expression node.
    fn expr(&mut self, _e: &mut Expr) {}
    /// Called for every assignment.
    fn assignment(&mut self, _a: &mut Assignment) {}
}

/// Visits `e` and all its sub-expressions.
pub(crate) fn walk_expr(e: &mut Expr, v: &mut dyn Visitor) {
    v.expr(e);
    match e {
        Expr::Bool(_) | Expr::Num(_) | Expr::Var(_) | Expr::Deadlock => {}
        Expr::Unary { expr, .. } => walk_expr(expr, v),
        Expr::Binary { lhs, rhs, .. } => {
            walk_expr(lhs, v);
            walk_expr(rhs, v);
        }
        Expr::InRange { expr, lo, hi, .. } => {
            walk_expr(expr, v);
            walk_expr(lo, v);
            walk_expr(hi, v);
        }
        Expr::Quant { lo, hi, body, .. } => {
            walk_expr(lo, v);
            walk_expr(hi, v);
            walk_expr(body, v);
        }
    }
}

fn walk_assignment(a: &mut Assignment, v: &mut dyn Visitor) {
    v.assignment(a);
    walk_expr(&mut a.value, v);
}

fn walk_given<T>(g: &mut Given<T>, v: &mut dyn Visitor) {
    if let Given::Cases(cs) = g {
        for c in cs {
            walk_expr(&mut c.when, v);
        }
    }
}

fn walk_effect(e: &mut Effect, v: &mut dyn Visitor) {
    match e {
        Effect::Assign(a) => walk_assignment(a, v),
        Effect::When { condition, effects } => {
            walk_expr(condition, v);
            effects.iter_mut().for_each(|e| walk_effect(e, v));
        }
        Effect::Forall {
            lo, hi, effects, ..
        } => {
            walk_expr(lo, v);
            walk_expr(hi, v);
            effects.iter_mut().for_each(|e| walk_effect(e, v));
        }
    }
}

fn walk_terminations(ts: &mut [Termination], v: &mut dyn Visitor) {
    for t in ts {
        if let Termination::When(e) = t {
            walk_expr(e, v);
        }
    }
}

/// Visits every expression and assignment of a PLP.
pub(crate) fn walk_plp(p: &mut Plp, v: &mut dyn Visitor) {
    p.preconditions.iter_mut().for_each(|e| walk_expr(e, v));
    p.concurrency_conditions
        .iter_mut()
        .for_each(|e| walk_expr(e, v));
    p.side_effects.iter_mut().for_each(|e| walk_effect(e, v));
    p.progress_measures
        .iter_mut()
        .for_each(|m| walk_expr(&mut m.condition, v));
    if let Some(r) = &mut p.repeat {
        walk_expr(r, v);
    }
    match &mut p.body {
        PlpBody::Achieve(a) => {
            a.goal.iter_mut().for_each(|x| walk_assignment(x, v));
            walk_given(&mut a.success, v);
            for m in &mut a.failure_modes {
                walk_given(&mut m.probability, v);
                m.effects.iter_mut().for_each(|x| walk_assignment(x, v));
            }
            if let Some(g) = &mut a.general_failure {
                walk_given(g, v);
            }
            walk_given(&mut a.runtime_success, v);
            if let Some(g) = &mut a.runtime_failure {
                walk_given(g, v);
            }
            a.success_termination
                .iter_mut()
                .for_each(|e| walk_expr(e, v));
            a.failure_termination
                .iter_mut()
                .for_each(|e| walk_expr(e, v));
        }
        PlpBody::Maintain(m) => {
            walk_expr(&mut m.maintained, v);
            if let Initially::After(g) = &mut m.initially {
                walk_given(g, v);
            }
            walk_terminations(&mut m.success_termination, v);
            walk_terminations(&mut m.failure_termination, v);
            walk_given(&mut m.success, v);
            for f in &mut m.failure_modes {
                walk_given(&mut f.probability, v);
                f.effects.iter_mut().for_each(|x| walk_assignment(x, v));
            }
            if let Some(g) = &mut m.general_failure {
                walk_given(g, v);
            }
            walk_given(&mut m.runtime_success, v);
            if let Some(g) = &mut m.runtime_failure {
                walk_given(g, v);
            }
        }
        PlpBody::Observe(o) => {
            if let Some(g) = &mut o.ground_truth {
                walk_expr(g, v);
            }
            walk_given(&mut o.failure_to_observe, v);
            walk_given(&mut o.correct, v);
            o.failure_termination
                .iter_mut()
                .for_each(|e| walk_expr(e, v));
            walk_given(&mut o.runtime_success, v);
            if let Some(g) = &mut o.runtime_failure {
                walk_given(g, v);
            }
        }
        PlpBody::Detect(d) => {
            walk_expr(&mut d.condition, v);
            walk_given(&mut d.true_positive, v);
            if let Some(g) = &mut d.detection_time {
                walk_given(g, v);
            }
            d.failure_termination
                .iter_mut()
                .for_each(|e| walk_expr(e, v));
        }
    }
}

/// Visits every expression and assignment of a control graph.
pub(crate) fn walk_graph(g: &mut ControlGraph, v: &mut dyn Visitor) {
    for n in &mut g.nodes {
        n.updates.iter_mut().for_each(|a| walk_assignment(a, v));
        match &mut n.kind {
            NodeKind::Launcher { runs, .. } | NodeKind::Fallback { runs, .. } => {
                for r in runs {
                    r.updates.iter_mut().for_each(|a| walk_assignment(a, v));
                    r.bindings
                        .iter_mut()
                        .for_each(|b| walk_expr(&mut b.value, v));
                }
            }
            NodeKind::Probabilistic { branches } => {
                for b in branches {
                    b.updates.iter_mut().for_each(|a| walk_assignment(a, v));
                }
            }
            NodeKind::Conditional { branches } => {
                for b in branches {
                    walk_expr(&mut b.condition, v);
                    b.updates.iter_mut().for_each(|a| walk_assignment(a, v));
                }
            }
            NodeKind::Concurrent { .. } => {}
        }
    }
}
