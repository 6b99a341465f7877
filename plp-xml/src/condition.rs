//! Conditions: the condition language shared by all PLP kinds and the
//! control graph, read into our [`Expr`].
//!
//! | XML | model |
//! |---|---|
//! | `predicate_condition name="p"` (fields f…) | the boolean variable `p` (`p_f1_…`), declared on first use |
//! | `formula_condition`: `expression`, `operator type="="`, `expression` | `l == r` (`!=`, `less` `<`, `less_equal` `<=`, `greater` `>`, `greater_equal` `>=`) |
//! | `formula_condition`: `expression`, `inside_range/range` | `lo <= x && x <= hi`, each bound with its own inclusivity, written `x in lo..=hi` / `x in lo..hi` when the lower bound is included (the original used the minimum for both bounds) |
//! | `AND` / `OR` | `&&` / `||` of all children |
//! | `not_condition` | `!` (also accepted around a formula, which the schema forbids but which is meaningful) |
//! | `forall_condition` / `exists_condition` | our `forall`/`exists` over the quantified name's declared integer range (the original dropped the quantifier) |
//!
//! A list of conditions (`preconditions`, …) is kept as a list; the model
//! AND-s it.

use plp_core::Decimal;
use plp_core::diagnostic::Code;
use plp_core::expr::{BinOp, Expr, Quantifier};

use crate::context::Ctx;
use crate::schema::{self, Occurs, slot};
use crate::scope::Doc;
use crate::xml::Element;

/// The element names that hold one condition.
pub(crate) const CONDITION_KINDS: &[&str] = &[
    "predicate_condition",
    "formula_condition",
    "not_condition",
    "forall_condition",
    "exists_condition",
    "AND",
    "OR",
];

/// `first` followed by [`CONDITION_KINDS`]: the children allowed where a
/// condition stands next to other elements, as one constant list.
pub(crate) const fn with_conditions<const N: usize>(first: &[&'static str]) -> [&'static str; N] {
    assert!(N == first.len() + CONDITION_KINDS.len());
    let mut out = [""; N];
    let mut i = 0;
    while i < first.len() {
        out[i] = first[i];
        i += 1;
    }
    let mut j = 0;
    while j < CONDITION_KINDS.len() {
        out[i + j] = CONDITION_KINDS[j];
        j += 1;
    }
    out
}

/// Whether an element holds a condition.
pub(crate) fn is_condition(el: &Element) -> bool {
    CONDITION_KINDS.contains(&el.name)
}

/// The comparison operators of `operator@type`.
pub(crate) const OPERATORS: &[&str] =
    &["=", "!=", "less", "less_equal", "greater", "greater_equal"];

/// A formula: a comparison or a range test.
#[derive(Debug, Clone)]
pub(crate) enum Formula {
    Compare {
        lhs: Expr,
        op: BinOp,
        rhs: Expr,
    },
    Range {
        x: Expr,
        lo: Expr,
        lo_incl: bool,
        hi: Expr,
        hi_incl: bool,
    },
}

impl Formula {
    pub fn to_expr(&self) -> Expr {
        match self.clone() {
            Formula::Compare { lhs, op, rhs } => Expr::binary(op, lhs, rhs),
            Formula::Range {
                x,
                lo,
                lo_incl,
                hi,
                hi_incl,
            } => {
                if lo_incl {
                    Expr::InRange {
                        expr: Box::new(x),
                        lo: Box::new(lo),
                        hi: Box::new(hi),
                        inclusive: hi_incl,
                    }
                } else {
                    let upper = if hi_incl { BinOp::Le } else { BinOp::Lt };
                    Expr::binary(BinOp::Lt, lo, x.clone()).and(Expr::binary(upper, x, hi))
                }
            }
        }
    }
}

/// The conjunction of `parts` (`true` for none). Long lists are combined as
/// a balanced tree, so that no input builds an expression deep enough to
/// exhaust the stack of the passes that recurse over it.
pub(crate) fn conjunction(parts: Vec<Expr>) -> Expr {
    combine(parts, BinOp::And, Expr::Bool(true))
}

/// The disjunction of `parts` (`false` for none), balanced like [`conjunction`].
pub(crate) fn disjunction(parts: Vec<Expr>) -> Expr {
    combine(parts, BinOp::Or, Expr::Bool(false))
}

fn combine(mut parts: Vec<Expr>, op: BinOp, empty: Expr) -> Expr {
    const FLAT: usize = 32;
    if parts.len() <= FLAT {
        return parts
            .into_iter()
            .reduce(|a, b| Expr::binary(op, a, b))
            .unwrap_or(empty);
    }
    let right = parts.split_off(parts.len() / 2);
    Expr::binary(
        op,
        combine(parts, op, empty.clone()),
        combine(right, op, empty),
    )
}

/// Reads a list of conditions (`conditions_type`): every child must be a condition.
pub(crate) fn condition_list(d: &mut Doc, el: &Element) -> Vec<Expr> {
    schema::check_allowed(&mut d.cx, el, CONDITION_KINDS);
    el.children
        .iter()
        .filter(|c| is_condition(c))
        .filter_map(|c| condition(d, c))
        .collect()
}

/// The one condition child of `el` (others are checked by the caller);
/// reports a missing or second condition.
pub(crate) fn the_condition<'e, 'a>(d: &mut Doc, el: &'e Element<'a>) -> Option<&'e Element<'a>> {
    let mut conds = el.children.iter().filter(|c| is_condition(c));
    let first = conds.next();
    if let Some(second) = conds.next() {
        d.cx.error(
            Code::DuplicateElement,
            second,
            format!("`<{}>` holds more than one condition", el.name),
            "combine the conditions with `<AND>` or `<OR>`",
        );
    }
    if first.is_none() {
        d.cx.error(
            Code::MissingElement,
            el,
            format!("`<{}>` holds no condition", el.name),
            format!("add one of {}", CONDITION_KINDS.join(", ")),
        );
    }
    first
}

/// Reads one condition element.
pub(crate) fn condition(d: &mut Doc, el: &Element) -> Option<Expr> {
    match el.name {
        "predicate_condition" => predicate(d, el).map(Expr::Var),
        "formula_condition" => formula(d, el).map(|f| f.to_expr()),
        "not_condition" => {
            schema::check_allowed(&mut d.cx, el, CONDITION_KINDS);
            let inner = the_condition(d, el)?;
            condition(d, inner).map(Expr::not)
        }
        "AND" | "OR" => {
            schema::check_allowed(&mut d.cx, el, CONDITION_KINDS);
            let parts: Vec<Expr> = el.children.iter().filter_map(|c| condition(d, c)).collect();
            if el.children.is_empty() {
                d.cx.error(
                    Code::MissingElement,
                    el,
                    format!("`<{}>` holds no condition", el.name),
                    "`<AND>` and `<OR>` combine at least two conditions",
                );
                return None;
            }
            if parts.len() != el.children.len() {
                return None;
            }
            Some(if el.name == "AND" {
                conjunction(parts)
            } else {
                disjunction(parts)
            })
        }
        "forall_condition" | "exists_condition" => quantified(d, el),
        _ => None,
    }
}

/// Reads a predicate and returns its variable.
pub(crate) fn predicate(d: &mut Doc, el: &Element) -> Option<String> {
    schema::check_allowed(&mut d.cx, el, &["field"]);
    let name = d.cx.required_attr(el, "name")?.trim().to_string();
    let mut fields = Vec::new();
    for f in el.children_named("field") {
        fields.push(d.cx.required_attr(f, "value")?.trim().to_string());
    }
    if name.is_empty() {
        d.cx.error(
            Code::InvalidAttribute,
            el,
            "a predicate with an empty name",
            "give the predicate a name",
        );
        return None;
    }
    let var = crate::names::predicate_variable(&name, &fields);
    d.use_predicate(&var, Ctx::attr_pos(el, "name"), el);
    Some(var)
}

/// Reads a `formula_condition`.
pub(crate) fn formula(d: &mut Doc, el: &Element) -> Option<Formula> {
    if !schema::check_allowed(&mut d.cx, el, &["expression", "operator", "inside_range"]) {
        return None;
    }
    // `key_description` is required by the schema but carries no meaning for
    // verification; the examples leave it empty, so its absence is not reported.
    let mut exprs = el.children_named("expression");
    let (first, second, third) = (exprs.next(), exprs.next(), exprs.next());
    let Some(first) = first else {
        d.cx.error(
            Code::MissingElement,
            el,
            "`<formula_condition>` lacks its `<expression>`",
            "a formula is `<expression/>` then `<operator/>` and `<expression/>`, or `<inside_range>`",
        );
        return None;
    };
    let lhs = d.value(first);
    if let Some(range) = el.child("inside_range") {
        if el.child("operator").is_some() {
            d.cx.error(
                Code::DuplicateElement,
                range,
                "a formula has both an `<operator>` and an `<inside_range>`",
                "keep one of them",
            );
            return None;
        }
        if let Some(extra) = second {
            d.cx.error(
                Code::UnknownElement,
                extra,
                "a range formula has a second `<expression>`",
                "a range formula is one `<expression>` then `<inside_range>`",
            );
            return None;
        }
        schema::check_sequence(&mut d.cx, range, &[slot("range", 0, Occurs::Required)]);
        let r = range.child("range")?;
        let (lo, lo_incl, hi, hi_incl) = range_bounds(d, r)?;
        return Some(Formula::Range {
            x: lhs?,
            lo,
            lo_incl,
            hi,
            hi_incl,
        });
    }
    let Some(op_el) = el.child("operator") else {
        d.cx.error(
            Code::MissingElement,
            el,
            "`<formula_condition>` lacks `<operator>` (or `<inside_range>`)",
            "write `<operator type=\"=\"/>` and a second `<expression/>`",
        );
        return None;
    };
    let Some(second) = second else {
        d.cx.error(
            Code::MissingElement,
            el,
            "`<formula_condition>` lacks its second `<expression>`",
            "a comparison is `<expression/>` `<operator/>` `<expression/>`",
        );
        return None;
    };
    if let Some(extra) = third {
        d.cx.error(
            Code::DuplicateElement,
            extra,
            "`<formula_condition>` has more than two `<expression>`s",
            "a comparison is `<expression/>` `<operator/>` `<expression/>`",
        );
    }
    let op_text = d.cx.required_attr(op_el, "type")?;
    let op = match op_text.trim() {
        "=" | "==" => BinOp::Eq,
        "!=" => BinOp::Ne,
        "less" | "<" => BinOp::Lt,
        "less_equal" | "<=" => BinOp::Le,
        "greater" | ">" => BinOp::Gt,
        "greater_equal" | ">=" => BinOp::Ge,
        other => {
            d.cx.bad_keyword(op_el, "type", other, OPERATORS);
            return None;
        }
    };
    let rhs = d.value(second);
    Some(Formula::Compare {
        lhs: lhs?,
        op,
        rhs: rhs?,
    })
}

/// Reads a `range_type` element: both bounds with their own inclusivity.
pub(crate) fn range_bounds(d: &mut Doc, r: &Element) -> Option<(Expr, bool, Expr, bool)> {
    schema::check_empty(&mut d.cx, r);
    let min = d.cx.required_attr(r, "min_value");
    let max = d.cx.required_attr(r, "max_value");
    let lo_incl = inclusive(d, r, "min_inclusive");
    let hi_incl = inclusive(d, r, "max_inclusive");
    let lo = d.expr_text(min?, r, "min_value");
    let hi = d.expr_text(max?, r, "max_value");
    Some((lo?, lo_incl?, hi?, hi_incl?))
}

fn inclusive(d: &mut Doc, r: &Element, attr: &str) -> Option<bool> {
    if r.attr(attr).is_none() {
        d.cx.required_attr(r, attr);
        return None;
    }
    d.bool_attr(r, attr)
}

fn quantified(d: &mut Doc, el: &Element) -> Option<Expr> {
    const ALLOWED: [&str; 8] = with_conditions(&["param"]);
    schema::check_allowed(&mut d.cx, el, &ALLOWED);
    let kind = if el.name == "forall_condition" {
        Quantifier::Forall
    } else {
        Quantifier::Exists
    };
    let mut vars = Vec::new();
    for p in el.children_named("param") {
        let name = d.cx.required_attr(p, "name")?.trim().to_string();
        let Some((lo, hi)) = d.scope.domains.get(&name).cloned() else {
            d.cx.error(
                Code::InvalidQuantifierDomain,
                p,
                format!("the quantified name `{name}` has no finite domain"),
                format!(
                    "declare it in the PLP's `<variables>` with a range, e.g. \
                     `<var name=\"{name}\" type=\"integer\"><possible_range min_value=\"0\" \
                     min_inclusive=\"true\" max_value=\"3\" max_inclusive=\"true\"/></var>`"
                ),
            );
            return None;
        };
        vars.push((name, lo, hi));
    }
    if vars.is_empty() {
        d.cx.error(
            Code::MissingElement,
            el,
            format!("`<{}>` names no `<param>`", el.name),
            "quantifiers start with one or more `<param name=\"…\"/>`",
        );
        return None;
    }
    let inner = the_condition(d, el)?;
    let depth = d.scope.bound.len();
    d.scope.bound.extend(vars.iter().map(|(n, _, _)| n.clone()));
    let body = condition(d, inner);
    d.scope.bound.truncate(depth);
    let mut body = body?;
    for (var, lo, hi) in vars.into_iter().rev() {
        body = Expr::Quant {
            kind,
            var,
            lo: Box::new(lo),
            hi: Box::new(hi),
            body: Box::new(body),
        };
    }
    Some(body)
}

/// An integer domain from a declared range (exclusive bounds moved inwards by one).
pub(crate) fn integer_domain(
    lo: &Expr,
    lo_incl: bool,
    hi: &Expr,
    hi_incl: bool,
) -> Option<(Expr, Expr)> {
    let (Expr::Num(l), Expr::Num(h)) = (lo, hi) else {
        return None;
    };
    if !l.is_integer() || !h.is_integer() {
        return None;
    }
    let l = if lo_incl { *l } else { *l + Decimal::ONE };
    let h = if hi_incl { *h } else { *h - Decimal::ONE };
    Some((Expr::Num(l), Expr::Num(h)))
}
