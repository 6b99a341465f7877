//! Evaluation of expressions over model [`Value`]s.
//!
//! [`evaluate`] computes the value of an expression given a lookup for names.
//! It is used by validation (constant folding of quantifier bounds and of
//! assigned values), by quantifier expansion, and is meant for the later
//! stages that need the value of a condition in a concrete state (simulation,
//! tests).
//!
//! Semantics, chosen to match UPPAAL and C where they overlap:
//! - numbers are exact [`Decimal`]s; `+ - *` are exact (an overflow of the
//!   38-digit mantissa is an [`EvalError::Overflow`]);
//! - `/` on two integers truncates towards zero (C's and UPPAAL's integer
//!   division); on other numbers it is exact when the quotient has at most
//!   [`MAX_SCALE`] digits after the point, and is
//!   truncated to that many digits otherwise. Literals are normalised
//!   decimals, so `3.0` *is* the integer 3 and `1 / 3.0` is `0`;
//! - `%` needs two integers and takes the sign of the dividend (C);
//! - `&&`, `||` and `->` short-circuit, as in UPPAAL: `false && (1 / 0 > 0)` is
//!   `false`, not an error;
//! - `x in lo..=hi` is `lo <= x && x <= hi`, `x in lo..hi` is `lo <= x && x < hi`;
//! - `forall`/`exists` range over the integers `lo..=hi` (empty: `true`/`false`),
//!   at most [`MAX_EVAL_DOMAIN`] values;
//! - `deadlock` has no value in a state: [`EvalError::Deadlock`].
//!
//! ```
//! use plp_core::expr::{eval::evaluate, Expr};
//! use plp_core::model::Value;
//! let e: Expr = "x + 1 > 2 && !door_open".parse().unwrap();
//! let state = |n: &str| match n {
//!     "x" => Some(Value::from(2)),
//!     "door_open" => Some(Value::Bool(false)),
//!     _ => None,
//! };
//! assert_eq!(evaluate(&e, &state), Ok(Value::Bool(true)));
//! ```

use crate::decimal::{Decimal, MAX_SCALE};
use crate::expr::{BinOp, Expr, Quantifier, UnOp};
use crate::model::Value;

/// The largest quantifier domain [`evaluate`] iterates over.
pub const MAX_EVAL_DOMAIN: i128 = 1_000_000;

/// Why an expression has no value.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EvalError {
    /// A name the lookup does not know.
    #[error("`{0}` has no value")]
    UnknownName(String),
    /// An operand of the wrong kind (a number where a boolean is needed, …).
    #[error("type mismatch: {0}")]
    TypeMismatch(String),
    /// Division or remainder by zero.
    #[error("division by zero")]
    DivisionByZero,
    /// A result too large to represent exactly.
    #[error("arithmetic overflow")]
    Overflow,
    /// A quantifier bound is not an integer, or the domain is too large.
    #[error("invalid quantifier domain: {0}")]
    InvalidDomain(String),
    /// `deadlock` has no value in a state.
    #[error("`deadlock` has no value in a state")]
    Deadlock,
}

/// Evaluates `expr`, reading names through `lookup`.
///
/// # Errors
/// An [`EvalError`] when a name is unknown, an operand has the wrong kind,
/// a division by zero or an overflow happens, or a quantifier domain is
/// invalid.
///
/// ```
/// use plp_core::expr::{eval::{evaluate, EvalError}, Expr};
/// use plp_core::model::Value;
/// let none = |_: &str| None;
/// let e: Expr = "forall (i : 1..=3) i * i < 10".parse().unwrap();
/// assert_eq!(evaluate(&e, &none), Ok(Value::Bool(true)));
/// let e: Expr = "7 / 2".parse().unwrap();
/// assert_eq!(evaluate(&e, &none), Ok(Value::from(3)));
/// let e: Expr = "1 / 0".parse().unwrap();
/// assert_eq!(evaluate(&e, &none), Err(EvalError::DivisionByZero));
/// ```
pub fn evaluate(expr: &Expr, lookup: &dyn Fn(&str) -> Option<Value>) -> Result<Value, EvalError> {
    let mut bound = Vec::new();
    eval(expr, lookup, &mut bound)
}

/// Evaluates `expr` to a boolean.
///
/// # Errors
/// As [`evaluate`], and a [`EvalError::TypeMismatch`] when the value is a number.
pub fn evaluate_bool(
    expr: &Expr,
    lookup: &dyn Fn(&str) -> Option<Value>,
) -> Result<bool, EvalError> {
    as_bool(evaluate(expr, lookup)?, expr)
}

/// Evaluates `expr` to a number.
///
/// # Errors
/// As [`evaluate`], and a [`EvalError::TypeMismatch`] when the value is a boolean.
pub fn evaluate_num(
    expr: &Expr,
    lookup: &dyn Fn(&str) -> Option<Value>,
) -> Result<Decimal, EvalError> {
    as_num(evaluate(expr, lookup)?, expr)
}

fn as_bool(v: Value, e: &Expr) -> Result<bool, EvalError> {
    match v {
        Value::Bool(b) => Ok(b),
        Value::Num(d) => Err(EvalError::TypeMismatch(format!(
            "`{e}` is the number {d}, a condition is needed"
        ))),
    }
}

fn as_num(v: Value, e: &Expr) -> Result<Decimal, EvalError> {
    match v {
        Value::Num(d) => Ok(d),
        Value::Bool(b) => Err(EvalError::TypeMismatch(format!(
            "`{e}` is the boolean {b}, a number is needed"
        ))),
    }
}

fn eval<'a>(
    expr: &'a Expr,
    lookup: &dyn Fn(&str) -> Option<Value>,
    bound: &mut Vec<(&'a str, Decimal)>,
) -> Result<Value, EvalError> {
    match expr {
        Expr::Bool(b) => Ok(Value::Bool(*b)),
        Expr::Num(d) => Ok(Value::Num(*d)),
        Expr::Var(n) => {
            if let Some((_, v)) = bound.iter().rev().find(|(b, _)| *b == n) {
                return Ok(Value::Num(*v));
            }
            lookup(n).ok_or_else(|| EvalError::UnknownName(n.clone()))
        }
        Expr::Deadlock => Err(EvalError::Deadlock),
        Expr::Unary { op, expr: inner } => {
            let v = eval(inner, lookup, bound)?;
            match op {
                UnOp::Not => Ok(Value::Bool(!as_bool(v, inner)?)),
                UnOp::Neg => Ok(Value::Num(-as_num(v, inner)?)),
            }
        }
        Expr::Binary { op, lhs, rhs } => {
            let l = eval(lhs, lookup, bound)?;
            match op {
                BinOp::And => {
                    if !as_bool(l, lhs)? {
                        return Ok(Value::Bool(false));
                    }
                    Ok(Value::Bool(as_bool(eval(rhs, lookup, bound)?, rhs)?))
                }
                BinOp::Or => {
                    if as_bool(l, lhs)? {
                        return Ok(Value::Bool(true));
                    }
                    Ok(Value::Bool(as_bool(eval(rhs, lookup, bound)?, rhs)?))
                }
                BinOp::Imply => {
                    if !as_bool(l, lhs)? {
                        return Ok(Value::Bool(true));
                    }
                    Ok(Value::Bool(as_bool(eval(rhs, lookup, bound)?, rhs)?))
                }
                BinOp::Eq | BinOp::Ne => {
                    let r = eval(rhs, lookup, bound)?;
                    let same = match (l, r) {
                        (Value::Bool(a), Value::Bool(b)) => a == b,
                        (Value::Num(a), Value::Num(b)) => a == b,
                        _ => {
                            return Err(EvalError::TypeMismatch(format!(
                                "`{lhs}` and `{rhs}` are of different kinds"
                            )));
                        }
                    };
                    Ok(Value::Bool(if *op == BinOp::Eq { same } else { !same }))
                }
                BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge => {
                    let a = as_num(l, lhs)?;
                    let b = as_num(eval(rhs, lookup, bound)?, rhs)?;
                    Ok(Value::Bool(match op {
                        BinOp::Lt => a < b,
                        BinOp::Le => a <= b,
                        BinOp::Gt => a > b,
                        _ => a >= b,
                    }))
                }
                BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div | BinOp::Rem => {
                    let a = as_num(l, lhs)?;
                    let b = as_num(eval(rhs, lookup, bound)?, rhs)?;
                    arith(*op, a, b).map(Value::Num)
                }
            }
        }
        Expr::InRange {
            expr: x,
            lo,
            hi,
            inclusive,
        } => {
            let v = as_num(eval(x, lookup, bound)?, x)?;
            let lo_v = as_num(eval(lo, lookup, bound)?, lo)?;
            let hi_v = as_num(eval(hi, lookup, bound)?, hi)?;
            let upper = if *inclusive { v <= hi_v } else { v < hi_v };
            Ok(Value::Bool(lo_v <= v && upper))
        }
        Expr::Quant {
            kind,
            var,
            lo,
            hi,
            body,
        } => {
            let (lo_v, hi_v) = int_domain(lo, hi, &|e| eval(e, lookup, &mut bound.clone()))?;
            if hi_v >= lo_v && hi_v - lo_v >= MAX_EVAL_DOMAIN {
                return Err(EvalError::InvalidDomain(format!(
                    "{lo_v}..={hi_v} has more than {MAX_EVAL_DOMAIN} values"
                )));
            }
            let want = *kind == Quantifier::Exists;
            let mut i = lo_v;
            while i <= hi_v {
                let d = Decimal::new(i, 0).ok_or(EvalError::Overflow)?;
                bound.push((var, d));
                let r = eval(body, lookup, bound);
                bound.pop();
                if as_bool(r?, body)? == want {
                    return Ok(Value::Bool(want));
                }
                i += 1;
            }
            Ok(Value::Bool(!want))
        }
    }
}

/// The integer bounds of a quantifier domain, evaluated by `eval`.
pub(crate) fn int_domain(
    lo: &Expr,
    hi: &Expr,
    eval: &dyn Fn(&Expr) -> Result<Value, EvalError>,
) -> Result<(i128, i128), EvalError> {
    let bound = |e: &Expr| -> Result<i128, EvalError> {
        let d = as_num(eval(e)?, e)?;
        if !d.is_integer() {
            return Err(EvalError::InvalidDomain(format!(
                "the bound `{e}` is {d}, not an integer"
            )));
        }
        Ok(d.mantissa())
    };
    Ok((bound(lo)?, bound(hi)?))
}

/// Exact arithmetic on decimals, with the integer semantics of `/` and `%`.
pub(crate) fn arith(op: BinOp, a: Decimal, b: Decimal) -> Result<Decimal, EvalError> {
    match op {
        BinOp::Add => a.checked_add(b).ok_or(EvalError::Overflow),
        BinOp::Sub => a.checked_sub(b).ok_or(EvalError::Overflow),
        BinOp::Mul => a.checked_mul(b).ok_or(EvalError::Overflow),
        BinOp::Div => divide(a, b),
        BinOp::Rem => {
            if !(a.is_integer() && b.is_integer()) {
                return Err(EvalError::TypeMismatch(format!(
                    "`%` needs integers, found {a} % {b}"
                )));
            }
            if b.is_zero() {
                return Err(EvalError::DivisionByZero);
            }
            a.mantissa()
                .checked_rem(b.mantissa())
                .and_then(|r| Decimal::new(r, 0))
                .ok_or(EvalError::Overflow)
        }
        _ => Err(EvalError::TypeMismatch(format!(
            "`{}` is not arithmetic",
            op.symbol()
        ))),
    }
}

fn divide(a: Decimal, b: Decimal) -> Result<Decimal, EvalError> {
    if b.is_zero() {
        return Err(EvalError::DivisionByZero);
    }
    if a.is_integer() && b.is_integer() {
        return a
            .mantissa()
            .checked_div(b.mantissa())
            .and_then(|q| Decimal::new(q, 0))
            .ok_or(EvalError::Overflow);
    }
    // a / b = (ma / 10^sa) / (mb / 10^sb) = (ma * 10^(sb + S - sa)) / mb / 10^S.
    let s = MAX_SCALE;
    let exp = i64::from(b.scale()) + i64::from(s) - i64::from(a.scale());
    let num = if exp >= 0 {
        let p = 10i128
            .checked_pow(u32::try_from(exp).map_err(|_| EvalError::Overflow)?)
            .ok_or(EvalError::Overflow)?;
        a.mantissa().checked_mul(p).ok_or(EvalError::Overflow)?
    } else {
        let p = 10i128
            .checked_pow(u32::try_from(-exp).map_err(|_| EvalError::Overflow)?)
            .ok_or(EvalError::Overflow)?;
        a.mantissa() / p
    };
    let q = num.checked_div(b.mantissa()).ok_or(EvalError::Overflow)?;
    Decimal::new(q, s).ok_or(EvalError::Overflow)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(text: &str) -> Result<Value, EvalError> {
        let e: Expr = text.parse().unwrap_or_else(|d| panic!("{text}: {d}"));
        evaluate(&e, &|n| match n {
            "t" => Some(Value::Bool(true)),
            "f" => Some(Value::Bool(false)),
            "x" => Some(Value::from(3)),
            _ => None,
        })
    }

    fn num(s: &str) -> Value {
        Value::Num(s.parse().expect("decimal"))
    }

    #[test]
    fn arithmetic() {
        assert_eq!(ev("1 + 2 * 3"), Ok(Value::from(7)));
        assert_eq!(ev("-7 / 2"), Ok(Value::from(-3)));
        assert_eq!(ev("-7 % 2"), Ok(Value::from(-1)));
        assert_eq!(ev("0.5 / 0.25"), Ok(Value::from(2)));
        assert_eq!(ev("1.5 * x"), Ok(num("4.5")));
        assert_eq!(ev("1 / 0.3"), Ok(num("3.333333333333333333")));
        // `3.0` is the integer 3: decimals are normalised.
        assert_eq!(ev("1 / 3.0"), Ok(Value::from(0)));
        assert_eq!(ev("x % 0"), Err(EvalError::DivisionByZero));
        assert!(matches!(ev("1.5 % 1"), Err(EvalError::TypeMismatch(_))));
    }

    #[test]
    fn logic_short_circuits() {
        assert_eq!(ev("f && 1 / 0 > 0"), Ok(Value::Bool(false)));
        assert_eq!(ev("t || 1 / 0 > 0"), Ok(Value::Bool(true)));
        assert_eq!(ev("f -> 1 / 0 > 0"), Ok(Value::Bool(true)));
        assert_eq!(ev("t -> f"), Ok(Value::Bool(false)));
        assert_eq!(ev("t == !f"), Ok(Value::Bool(true)));
        assert!(matches!(ev("t == 1"), Err(EvalError::TypeMismatch(_))));
        assert!(matches!(ev("x && t"), Err(EvalError::TypeMismatch(_))));
    }

    #[test]
    fn ranges_and_quantifiers() {
        assert_eq!(ev("x in 1..=3"), Ok(Value::Bool(true)));
        assert_eq!(ev("x in 1..3"), Ok(Value::Bool(false)));
        assert_eq!(
            ev("exists (i : 0..=5) i * i == x * x"),
            Ok(Value::Bool(true))
        );
        assert_eq!(ev("forall (i : 5..=4) f"), Ok(Value::Bool(true)));
        assert_eq!(ev("exists (i : 5..=4) t"), Ok(Value::Bool(false)));
        assert!(matches!(
            ev("forall (i : 0..=0.5) t"),
            Err(EvalError::InvalidDomain(_))
        ));
        assert!(matches!(
            ev("forall (i : 0..=100000000) t"),
            Err(EvalError::InvalidDomain(_))
        ));
        assert_eq!(ev("y"), Err(EvalError::UnknownName("y".into())));
        assert_eq!(ev("deadlock"), Err(EvalError::Deadlock));
    }
}
