//! Printing expressions back to text, with the fewest parentheses that keep
//! the meaning: `parse_expr(&e.to_string()) == Ok(e)` for every expression.

use std::fmt;

use super::parse::{BP_IN, binding_power};
use super::{Assignment, BinOp, Effect, Expr, Quantifier, UnOp};

const PREC_QUANT: u8 = 0;
const PREC_UNARY: u8 = 8;
const PREC_ATOM: u8 = 9;

fn precedence(e: &Expr) -> u8 {
    match e {
        Expr::Bool(_) | Expr::Num(_) | Expr::Var(_) | Expr::Deadlock => PREC_ATOM,
        Expr::Unary { .. } => PREC_UNARY,
        Expr::Binary { op, .. } => binding_power(*op),
        Expr::InRange { .. } => BP_IN,
        Expr::Quant { .. } => PREC_QUANT,
    }
}

struct Operand<'a> {
    expr: &'a Expr,
    parens: bool,
}

impl fmt::Display for Operand<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.parens {
            write!(f, "({})", self.expr)
        } else {
            write!(f, "{}", self.expr)
        }
    }
}

/// `e` in parentheses when its precedence is below `min`.
fn at_least(e: &Expr, min: u8) -> Operand<'_> {
    Operand {
        expr: e,
        parens: precedence(e) < min,
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Expr::Bool(b) => write!(f, "{b}"),
            Expr::Num(d) => write!(f, "{d}"),
            Expr::Var(n) => f.write_str(n),
            Expr::Deadlock => f.write_str("deadlock"),
            Expr::Unary { op, expr } => {
                let sym = match op {
                    UnOp::Not => "!",
                    UnOp::Neg => "-",
                };
                // `-(3)` must not print as `-3`, which is the literal minus three.
                let parens = precedence(expr) < PREC_UNARY
                    || (*op == UnOp::Neg && matches!(**expr, Expr::Num(_)));
                write!(f, "{sym}{}", Operand { expr, parens })
            }
            Expr::Binary { op, lhs, rhs } => {
                let bp = binding_power(*op);
                let right_assoc = *op == BinOp::Imply;
                let lhs_min = if right_assoc { bp + 1 } else { bp };
                let rhs_min = if right_assoc { bp } else { bp + 1 };
                write!(
                    f,
                    "{} {} {}",
                    at_least(lhs, lhs_min),
                    op.symbol(),
                    at_least(rhs, rhs_min)
                )
            }
            Expr::InRange {
                expr,
                lo,
                hi,
                inclusive,
            } => write!(
                f,
                "{} in {}{}{}",
                at_least(expr, BP_IN),
                at_least(lo, BP_IN + 1),
                if *inclusive { "..=" } else { ".." },
                at_least(hi, BP_IN + 1)
            ),
            Expr::Quant {
                kind,
                var,
                lo,
                hi,
                body,
            } => {
                let kw = match kind {
                    Quantifier::Forall => "forall",
                    Quantifier::Exists => "exists",
                };
                write!(
                    f,
                    "{kw} ({var} : {}..={}) {body}",
                    at_least(lo, BP_IN + 1),
                    at_least(hi, BP_IN + 1)
                )
            }
        }
    }
}

impl fmt::Display for Assignment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}", self.target, self.value)
    }
}

/// Writes items separated by `"; "`.
pub(crate) fn write_list<T: fmt::Display>(f: &mut fmt::Formatter<'_>, items: &[T]) -> fmt::Result {
    for (i, item) in items.iter().enumerate() {
        if i > 0 {
            f.write_str("; ")?;
        }
        write!(f, "{item}")?;
    }
    Ok(())
}

impl fmt::Display for Effect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Effect::Assign(a) => write!(f, "{a}"),
            Effect::When { condition, effects } => {
                write!(f, "if ({condition}) {{ ")?;
                write_list(f, effects)?;
                f.write_str(" }")
            }
            Effect::Forall {
                var,
                lo,
                hi,
                effects,
            } => {
                write!(
                    f,
                    "forall ({var} : {}..={}) {{ ",
                    at_least(lo, BP_IN + 1),
                    at_least(hi, BP_IN + 1)
                )?;
                write_list(f, effects)?;
                f.write_str(" }")
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{parse_effects, parse_expr};
    use super::*;
    use crate::decimal::Decimal;
    use proptest::prelude::*;

    fn arb_expr() -> impl Strategy<Value = Expr> {
        let leaf = prop_oneof![
            any::<bool>().prop_map(Expr::Bool),
            (-1000i64..1000, 0u32..4)
                .prop_map(|(m, s)| Expr::Num(Decimal::new(m.into(), s).expect("small scale"))),
            prop_oneof![Just("a"), Just("b"), Just("door_open"), Just("p.succeeded")]
                .prop_map(Expr::var),
            Just(Expr::Deadlock),
        ];
        leaf.prop_recursive(5, 48, 3, |inner| {
            prop_oneof![
                (inner.clone(), any::<bool>()).prop_map(|(e, neg)| Expr::Unary {
                    op: if neg { UnOp::Neg } else { UnOp::Not },
                    expr: Box::new(e)
                }),
                (
                    inner.clone(),
                    inner.clone(),
                    prop_oneof![
                        Just(BinOp::Add),
                        Just(BinOp::Sub),
                        Just(BinOp::Mul),
                        Just(BinOp::Div),
                        Just(BinOp::Rem),
                        Just(BinOp::Lt),
                        Just(BinOp::Le),
                        Just(BinOp::Gt),
                        Just(BinOp::Ge),
                        Just(BinOp::Eq),
                        Just(BinOp::Ne),
                        Just(BinOp::And),
                        Just(BinOp::Or),
                        Just(BinOp::Imply),
                    ]
                )
                    .prop_map(|(l, r, op)| Expr::binary(op, l, r)),
                (inner.clone(), inner.clone(), inner.clone(), any::<bool>()).prop_map(
                    |(e, lo, hi, inclusive)| Expr::InRange {
                        expr: Box::new(e),
                        lo: Box::new(lo),
                        hi: Box::new(hi),
                        inclusive
                    }
                ),
                (inner.clone(), inner.clone(), inner, any::<bool>()).prop_map(
                    |(lo, hi, body, all)| Expr::Quant {
                        kind: if all {
                            Quantifier::Forall
                        } else {
                            Quantifier::Exists
                        },
                        var: "i".into(),
                        lo: Box::new(lo),
                        hi: Box::new(hi),
                        body: Box::new(body)
                    }
                ),
            ]
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        #[test]
        fn print_then_parse_round_trips(e in arb_expr()) {
            let text = e.to_string();
            let back = parse_expr(&text).map_err(|d| TestCaseError::fail(format!("{text}: {d}")))?;
            prop_assert_eq!(back, e, "{}", text);
        }

        #[test]
        fn arbitrary_text_never_panics(s in "\\PC{0,60}") {
            let _ = parse_expr(&s);
            let _ = parse_effects(&s);
        }

        #[test]
        fn operator_soup_never_panics(s in "[a-c0-9 ()!&|<>=+*/%.:;,{}\\[\\]-]{0,40}") {
            let _ = parse_expr(&s);
            let _ = parse_effects(&s);
        }
    }

    #[test]
    fn effects_round_trip() {
        let text = "x = 1; if (a && b) { y = 2; z = x }; forall (i : 0..=3) { w = i }";
        let fx = parse_effects(text).expect("parses");
        let printed = fx
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("; ");
        assert_eq!(printed, text);
    }
}
