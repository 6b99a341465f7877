//! Negation normal form of conditions.
//!
//! Translation turns conditions into guards and invariants, where UPPAAL
//! wants negations only on atoms (a negated clock constraint is not a clock
//! constraint). [`to_nnf`] pushes every `!` down to the atoms and removes
//! `->`:
//!
//! | before | after |
//! |---|---|
//! | `a -> b` | `!a \|\| b` |
//! | `!(a && b)`, `!(a \|\| b)` | `!a \|\| !b`, `!a && !b` (De Morgan) |
//! | `!(a -> b)` | `a && !b` |
//! | `!!a` | `a` |
//! | `!(x < y)`, `!(x <= y)`, `!(x > y)`, `!(x >= y)` | `x >= y`, `x > y`, `x <= y`, `x < y` |
//! | `!(x == y)`, `!(x != y)` | `x != y`, `x == y` |
//! | `!(x in lo..=hi)`, `!(x in lo..hi)` | `x < lo \|\| x > hi`, `x < lo \|\| x >= hi` |
//! | `!true`, `!false` | `false`, `true` |
//! | `!forall (i : d) e`, `!exists (i : d) e` | `exists (i : d) !e`, `forall (i : d) !e` |
//!
//! In the result, `->` does not occur and `!` stands only directly on a
//! boolean name (or on `deadlock`). The operands of `==`/`!=` on booleans are
//! themselves put in NNF. Arithmetic is left alone. The rewriting is purely
//! syntactic: it needs no types and preserves the value under every
//! valuation (checked by a property test); an ill-typed negation (`!(x + 1)`)
//! is kept as it is.
//!
//! ```
//! use plp_core::expr::{nnf::to_nnf, Expr};
//! let e: Expr = "!(door_open -> x < 3)".parse().unwrap();
//! assert_eq!(to_nnf(&e).to_string(), "door_open && x >= 3");
//! let e: Expr = "!(x in 1..=3 && !ready)".parse().unwrap();
//! assert_eq!(to_nnf(&e).to_string(), "x < 1 || x > 3 || ready");
//! ```

use super::{BinOp, Expr, Quantifier, UnOp};

/// The negation normal form of `expr`: equivalent, without `->`, with `!` only
/// on boolean names.
///
/// ```
/// use plp_core::expr::{nnf::to_nnf, Expr};
/// let e: Expr = "!forall (i : 0..=2) a || i > x".parse().unwrap();
/// assert_eq!(to_nnf(&e).to_string(), "exists (i : 0..=2) !a && i <= x");
/// ```
pub fn to_nnf(expr: &Expr) -> Expr {
    positive(expr)
}

/// Whether `expr` is in negation normal form: no `->`, and every `!` directly
/// on a name, `deadlock`, or (for ill-typed input) a non-boolean operand.
///
/// ```
/// use plp_core::expr::{nnf::is_nnf, Expr};
/// assert!(is_nnf(&"!a || b".parse().unwrap()));
/// assert!(!is_nnf(&"!(a && b)".parse().unwrap()));
/// assert!(!is_nnf(&"a -> b".parse().unwrap()));
/// ```
pub fn is_nnf(expr: &Expr) -> bool {
    match expr {
        Expr::Bool(_) | Expr::Num(_) | Expr::Var(_) | Expr::Deadlock => true,
        Expr::Unary {
            op: UnOp::Not,
            expr,
        } => matches!(**expr, Expr::Var(_) | Expr::Deadlock) || is_arithmetic(expr),
        Expr::Unary {
            op: UnOp::Neg,
            expr,
        } => is_nnf(expr),
        Expr::Binary {
            op: BinOp::Imply, ..
        } => false,
        Expr::Binary { lhs, rhs, .. } => is_nnf(lhs) && is_nnf(rhs),
        Expr::InRange { expr, lo, hi, .. } => is_nnf(expr) && is_nnf(lo) && is_nnf(hi),
        Expr::Quant { lo, hi, body, .. } => is_nnf(lo) && is_nnf(hi) && is_nnf(body),
    }
}

/// Whether `e` is syntactically a number (so a `!` on it is ill-typed and kept).
fn is_arithmetic(e: &Expr) -> bool {
    match e {
        Expr::Num(_) => true,
        Expr::Unary { op: UnOp::Neg, .. } => true,
        Expr::Binary { op, .. } => op.is_arithmetic(),
        _ => false,
    }
}

fn boxed(e: Expr) -> Box<Expr> {
    Box::new(e)
}

/// `e` in NNF.
fn positive(e: &Expr) -> Expr {
    match e {
        Expr::Bool(_) | Expr::Num(_) | Expr::Var(_) | Expr::Deadlock => e.clone(),
        Expr::Unary {
            op: UnOp::Not,
            expr,
        } => negative(expr),
        Expr::Unary { op: UnOp::Neg, .. } => e.clone(),
        Expr::Binary { op, lhs, rhs } => match op {
            BinOp::And | BinOp::Or => Expr::binary(*op, positive(lhs), positive(rhs)),
            BinOp::Imply => negative(lhs).or(positive(rhs)),
            // Boolean operands of `==`/`!=` are normalised; numeric ones are
            // unchanged by `positive`.
            BinOp::Eq | BinOp::Ne => Expr::binary(*op, positive(lhs), positive(rhs)),
            _ => e.clone(),
        },
        Expr::InRange { .. } => e.clone(),
        Expr::Quant {
            kind,
            var,
            lo,
            hi,
            body,
        } => Expr::Quant {
            kind: *kind,
            var: var.clone(),
            lo: lo.clone(),
            hi: hi.clone(),
            body: boxed(positive(body)),
        },
    }
}

/// `!e` in NNF.
fn negative(e: &Expr) -> Expr {
    match e {
        Expr::Bool(b) => Expr::Bool(!b),
        Expr::Var(_) | Expr::Deadlock => e.clone().not(),
        Expr::Unary {
            op: UnOp::Not,
            expr,
        } => positive(expr),
        Expr::Binary { op, lhs, rhs } => {
            let flipped = match op {
                BinOp::And => return negative(lhs).or(negative(rhs)),
                BinOp::Or => return negative(lhs).and(negative(rhs)),
                BinOp::Imply => return positive(lhs).and(negative(rhs)),
                BinOp::Lt => BinOp::Ge,
                BinOp::Le => BinOp::Gt,
                BinOp::Gt => BinOp::Le,
                BinOp::Ge => BinOp::Lt,
                BinOp::Eq => BinOp::Ne,
                BinOp::Ne => BinOp::Eq,
                // `!` on arithmetic is ill-typed: keep it.
                BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div | BinOp::Rem => {
                    return e.clone().not();
                }
            };
            let (l, r) = if matches!(op, BinOp::Eq | BinOp::Ne) {
                (positive(lhs), positive(rhs))
            } else {
                ((**lhs).clone(), (**rhs).clone())
            };
            Expr::binary(flipped, l, r)
        }
        Expr::InRange {
            expr,
            lo,
            hi,
            inclusive,
        } => {
            let below = Expr::binary(BinOp::Lt, (**expr).clone(), (**lo).clone());
            let above = Expr::binary(
                if *inclusive { BinOp::Gt } else { BinOp::Ge },
                (**expr).clone(),
                (**hi).clone(),
            );
            below.or(above)
        }
        Expr::Quant {
            kind,
            var,
            lo,
            hi,
            body,
        } => Expr::Quant {
            kind: match kind {
                Quantifier::Forall => Quantifier::Exists,
                Quantifier::Exists => Quantifier::Forall,
            },
            var: var.clone(),
            lo: lo.clone(),
            hi: hi.clone(),
            body: boxed(negative(body)),
        },
        Expr::Num(_) | Expr::Unary { op: UnOp::Neg, .. } => e.clone().not(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::eval::evaluate;
    use crate::model::Value;
    use proptest::prelude::*;

    fn nnf(s: &str) -> String {
        to_nnf(&s.parse().unwrap_or_else(|d| panic!("{s}: {d}"))).to_string()
    }

    #[test]
    fn rewrites() {
        for (before, after) in [
            ("a -> b", "!a || b"),
            ("!(a -> b)", "a && !b"),
            ("!(a && b)", "!a || !b"),
            ("!(a || !b)", "!a && b"),
            ("!!a", "a"),
            ("!!!a", "!a"),
            ("!(x < y)", "x >= y"),
            ("!(x <= y)", "x > y"),
            ("!(x > y)", "x <= y"),
            ("!(x >= y)", "x < y"),
            ("!(x == y)", "x != y"),
            ("!(x != y)", "x == y"),
            ("!(x in 1..=3)", "x < 1 || x > 3"),
            ("!(x in 1..3)", "x < 1 || x >= 3"),
            ("!true", "false"),
            ("!false", "true"),
            ("!exists (i : 0..=2) i == x", "forall (i : 0..=2) i != x"),
            ("(a -> b) == !(c && d)", "(!a || b) == (!c || !d)"),
            ("!((a -> b) != c)", "(!a || b) == c"),
            ("!deadlock", "!deadlock"),
            ("a -> b -> c", "!a || (!b || c)"),
        ] {
            assert_eq!(nnf(before), after, "{before}");
        }
    }

    fn arb_num() -> impl Strategy<Value = Expr> {
        let leaf = prop_oneof![
            (-3i64..4).prop_map(Expr::num),
            prop_oneof![Just("x"), Just("y")].prop_map(Expr::var),
        ];
        leaf.prop_recursive(2, 8, 2, |inner| {
            (
                inner.clone(),
                inner,
                prop_oneof![Just(BinOp::Add), Just(BinOp::Sub), Just(BinOp::Mul)],
            )
                .prop_map(|(l, r, op)| Expr::binary(op, l, r))
        })
    }

    fn arb_bool() -> impl Strategy<Value = Expr> {
        let cmp = prop_oneof![
            Just(BinOp::Lt),
            Just(BinOp::Le),
            Just(BinOp::Gt),
            Just(BinOp::Ge),
            Just(BinOp::Eq),
            Just(BinOp::Ne),
        ];
        let leaf = prop_oneof![
            any::<bool>().prop_map(Expr::Bool),
            prop_oneof![Just("a"), Just("b"), Just("c")].prop_map(Expr::var),
            (arb_num(), arb_num(), cmp).prop_map(|(l, r, op)| Expr::binary(op, l, r)),
            (arb_num(), -2i64..2, -1i64..3, any::<bool>()).prop_map(|(e, lo, hi, inclusive)| {
                Expr::InRange {
                    expr: Box::new(e),
                    lo: Box::new(Expr::num(lo)),
                    hi: Box::new(Expr::num(hi)),
                    inclusive,
                }
            }),
            // Comparisons with the quantified variable.
            (arb_num(), any::<bool>()).prop_map(|(e, lt)| Expr::binary(
                if lt { BinOp::Lt } else { BinOp::Eq },
                Expr::var("i"),
                e
            )),
        ];
        leaf.prop_recursive(5, 40, 2, |inner| {
            prop_oneof![
                inner.clone().prop_map(Expr::not),
                (
                    inner.clone(),
                    inner.clone(),
                    prop_oneof![
                        Just(BinOp::And),
                        Just(BinOp::Or),
                        Just(BinOp::Imply),
                        Just(BinOp::Eq),
                        Just(BinOp::Ne)
                    ]
                )
                    .prop_map(|(l, r, op)| Expr::binary(op, l, r)),
                (inner, any::<bool>(), -1i64..2, 0i64..3).prop_map(|(body, all, lo, hi)| {
                    Expr::Quant {
                        kind: if all {
                            Quantifier::Forall
                        } else {
                            Quantifier::Exists
                        },
                        var: "i".into(),
                        lo: Box::new(Expr::num(lo)),
                        hi: Box::new(Expr::num(hi)),
                        body: Box::new(body),
                    }
                }),
            ]
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(1000))]

        #[test]
        fn nnf_preserves_value(
            e in arb_bool(),
            a in any::<bool>(), b in any::<bool>(), c in any::<bool>(),
            x in -3i64..4, y in -3i64..4, i in -3i64..4,
        ) {
            let state = move |n: &str| match n {
                "a" => Some(Value::Bool(a)),
                "b" => Some(Value::Bool(b)),
                "c" => Some(Value::Bool(c)),
                "x" => Some(Value::from(x)),
                "y" => Some(Value::from(y)),
                // A free `i` outside any quantifier.
                "i" => Some(Value::from(i)),
                _ => None,
            };
            let n = to_nnf(&e);
            prop_assert!(is_nnf(&n), "{} -> {}", e, n);
            let before = evaluate(&e, &state);
            let after = evaluate(&n, &state);
            prop_assert!(before.is_ok(), "{}: {:?}", e, before);
            prop_assert_eq!(before, after, "{} -> {}", e, n);
        }

        #[test]
        fn nnf_is_idempotent(e in arb_bool()) {
            let once = to_nnf(&e);
            prop_assert_eq!(to_nnf(&once), once.clone(), "{}", e);
        }
    }
}
