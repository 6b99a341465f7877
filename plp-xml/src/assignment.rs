//! Conditions read as assignments: Achieve goals, maintained conditions,
//! failure-mode conditions and control-graph `update`s.
//!
//! The original tool made a condition true by assigning to it. We keep the
//! cases where that is unambiguous and reject the rest with a hint:
//!
//! | condition | assignments |
//! |---|---|
//! | `var = c`, `var <= c`, `var >= c` (or mirrored, `c = var`) | `var = c` |
//! | `a = b` with two names | `a = b` (the left side is the target, unless it is one of the PLP's constants) |
//! | predicate `p` / `not_condition(p)` | `p = true` / `p = false` |
//! | `AND` | all parts |
//! | `OR` | error [`Code::NotAssignable`]: the original silently treated it as AND |
//! | `var != c`, `var < c`, `var > c` | error: the original silently assigned `c±1`, which is wrong for reals and arbitrary for integers |
//! | `inside_range`, quantifiers, other negations | error |

use plp_core::diagnostic::Code;
use plp_core::expr::{Assignment, BinOp, Expr};

use crate::condition::{self, Formula};
use crate::scope::Doc;
use crate::xml::Element;

/// Reads a condition element as assignments; `None` after reporting an error.
/// `context` names what is being read, for the messages (`achievement goal`).
pub(crate) fn assignments(d: &mut Doc, el: &Element, context: &str) -> Option<Vec<Assignment>> {
    let mut out = Vec::new();
    let ok = collect(d, el, context, &mut out);
    out.shrink_to_fit();
    ok.then_some(out)
}

/// Whether `el` can be read as assignments, without reporting anything.
pub(crate) fn is_assignable(el: &Element) -> bool {
    match el.name {
        "predicate_condition" => true,
        "not_condition" => el.children.len() == 1 && el.children[0].name == "predicate_condition",
        "AND" => el.children.iter().all(is_assignable),
        "formula_condition" => {
            let op = el
                .child("operator")
                .and_then(|o| o.attr("type"))
                .map(str::trim);
            matches!(
                op,
                Some("=" | "==" | "less_equal" | "greater_equal" | "<=" | ">=")
            ) && el.child("inside_range").is_none()
        }
        _ => false,
    }
}

fn not_assignable(d: &mut Doc, el: &Element, context: &str, what: &str, help: &str) -> bool {
    d.cx.error(
        Code::NotAssignable,
        el,
        format!(
            "in the {context}, `<{}>` {what} cannot be read as an assignment",
            el.name
        ),
        help,
    );
    false
}

fn collect(d: &mut Doc, el: &Element, context: &str, out: &mut Vec<Assignment>) -> bool {
    match el.name {
        "predicate_condition" => match condition::predicate(d, el) {
            Some(p) => {
                out.push(Assignment::new(p, true));
                true
            }
            None => false,
        },
        "not_condition" => {
            let only_predicate =
                el.children.len() == 1 && el.children[0].name == "predicate_condition";
            if !only_predicate {
                return not_assignable(
                    d,
                    el,
                    context,
                    "(a negation of something other than one predicate)",
                    "say what holds instead, e.g. `x = 3`; only `not p` for a predicate `p` means `p = false`",
                );
            }
            match condition::predicate(d, &el.children[0]) {
                Some(p) => {
                    out.push(Assignment::new(p, false));
                    true
                }
                None => false,
            }
        }
        "AND" => {
            crate::schema::check_allowed(&mut d.cx, el, condition::CONDITION_KINDS);
            let mut ok = true;
            for c in el.children {
                ok &= collect(d, c, context, out);
            }
            ok
        }
        "OR" => not_assignable(
            d,
            el,
            context,
            "(a disjunction)",
            "an assignment must say exactly what becomes true: use `<AND>`, or keep one of the alternatives \
             (the original tool silently treated OR as AND)",
        ),
        "forall_condition" | "exists_condition" => not_assignable(
            d,
            el,
            context,
            "(a quantifier)",
            "list the assignments explicitly under `<AND>`",
        ),
        "formula_condition" => {
            let Some(f) = condition::formula(d, el) else {
                return false;
            };
            match f {
                Formula::Range { .. } => not_assignable(
                    d,
                    el,
                    context,
                    "(a range test)",
                    "write the value that holds afterwards, e.g. `<operator type=\"=\"/>` and one value \
                     (the original assigned the middle of the range, computed from the minimum twice)",
                ),
                Formula::Compare { lhs, op, rhs } => match op {
                    BinOp::Eq | BinOp::Le | BinOp::Ge => {
                        let lhs_const =
                            matches!(&lhs, Expr::Var(n) if d.scope.constants.contains(n));
                        match (lhs, rhs) {
                            (Expr::Var(t), v) if !lhs_const => {
                                out.push(Assignment::new(t, v));
                                true
                            }
                            (v, Expr::Var(t)) => {
                                out.push(Assignment::new(t, v));
                                true
                            }
                            (Expr::Var(t), v) => {
                                out.push(Assignment::new(t, v));
                                true
                            }
                            _ => not_assignable(
                                d,
                                el,
                                context,
                                "(neither side is a variable)",
                                "one side of `=` must name the variable that is assigned",
                            ),
                        }
                    }
                    _ => not_assignable(
                        d,
                        el,
                        context,
                        &format!("(`{}` does not fix a value)", op.symbol()),
                        "write `<operator type=\"=\"/>` with the value that holds afterwards \
                         (the original silently assigned the value plus or minus one)",
                    ),
                },
            }
        }
        _ => false,
    }
}
