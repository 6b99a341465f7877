//! Exact arithmetic the readers need beyond [`Decimal`]'s: square roots
//! (normal distributions are given by their variance), division, and the
//! evaluation of constant expressions (distribution parameters written as
//! expressions over constants).
//!
//! Results are exact whenever the exact result is a decimal of at most
//! [`MAX_SCALE`] digits after the point; a square root that is not exact is
//! rounded to 12 significant digits, a quotient that does not terminate to
//! [`MAX_SCALE`] digits after the point, and the caller is told.
//!
//! ```
//! use plp_core::Decimal;
//! use plp_xml::numbers::sqrt;
//! let d = |s: &str| s.parse::<Decimal>().unwrap();
//! assert_eq!(sqrt(d("6.25")), Some((d("2.5"), true)));
//! assert_eq!(sqrt(d("5")), Some((d("2.2360679775"), false)));
//! ```

use plp_core::Decimal;
use plp_core::decimal::MAX_SCALE;
use plp_core::expr::{BinOp, Expr, UnOp};

/// Significant digits of an inexact square root.
pub const SQRT_DIGITS: u32 = 12;

fn digits(mut v: u128) -> u32 {
    let mut n = 1;
    while v >= 10 {
        v /= 10;
        n += 1;
    }
    n
}

/// Rounds `m / 10^scale` (m ≥ 0) to at most `keep` significant digits and at
/// most `MAX_SCALE` digits after the point, half up.
fn round(m: u128, scale: u32, keep: u32) -> Option<Decimal> {
    let mut m = m;
    let mut scale = scale;
    let drop_sig = digits(m).saturating_sub(keep);
    let drop_scale = scale.saturating_sub(MAX_SCALE);
    let drop = drop_sig.max(drop_scale).min(scale);
    if drop > 0 {
        let p = 10u128.checked_pow(drop)?;
        let q = m / p;
        let r = m % p;
        m = if r * 2 >= p { q + 1 } else { q };
        scale -= drop;
    }
    Decimal::new(i128::try_from(m).ok()?, scale)
}

/// The square root: `Some((root, exact))`, `None` for negative input.
pub fn sqrt(v: Decimal) -> Option<(Decimal, bool)> {
    if v.is_negative() {
        return None;
    }
    if v.is_zero() {
        return Some((Decimal::ZERO, true));
    }
    let mut m = u128::try_from(v.mantissa()).ok()?;
    let mut s = v.scale();
    if s % 2 == 1 {
        m = m.checked_mul(10)?;
        s += 1;
    }
    let r = m.isqrt();
    if r * r == m {
        return Some((Decimal::new(i128::try_from(r).ok()?, s / 2)?, true));
    }
    // Scale up so the root has more than SQRT_DIGITS digits, then round.
    let want = 2 * (SQRT_DIGITS + 2);
    let k = want.saturating_sub(digits(m)).div_ceil(2);
    let mut k = k;
    let scaled = loop {
        if let Some(x) = 10u128.checked_pow(2 * k).and_then(|p| m.checked_mul(p)) {
            break x;
        }
        if k == 0 {
            return None;
        }
        k -= 1;
    };
    let r = scaled.isqrt();
    Some((round(r, s / 2 + k, SQRT_DIGITS)?, false))
}

/// The quotient `a / b`: `Some((q, exact))`, `None` for division by zero or overflow.
pub fn div(a: Decimal, b: Decimal) -> Option<(Decimal, bool)> {
    if b.is_zero() {
        return None;
    }
    let negative = a.is_negative() != b.is_negative();
    let ma = a.mantissa().unsigned_abs();
    let mb = b.mantissa().unsigned_abs();
    // a / b = (ma / mb) * 10^e
    let e = i64::from(b.scale()) - i64::from(a.scale());
    let max_frac = i64::from(MAX_SCALE) + e;
    let mut q = ma / mb;
    let mut rem = ma % mb;
    let mut frac: i64 = 0;
    while rem != 0 && frac < max_frac {
        rem = rem.checked_mul(10)?;
        q = q.checked_mul(10)?.checked_add(rem / mb)?;
        rem %= mb;
        frac += 1;
    }
    let exact = rem == 0;
    if !exact && rem.checked_mul(2)? >= mb {
        q = q.checked_add(1)?;
    }
    let q = i128::try_from(q).ok()?;
    let q = if negative { -q } else { q };
    let scale = frac - e;
    let d = if scale >= 0 {
        Decimal::new(q, u32::try_from(scale).ok()?)?
    } else {
        let p = 10i128.checked_pow(u32::try_from(-scale).ok()?)?;
        Decimal::new(q.checked_mul(p)?, 0)?
    };
    Some((d, exact))
}

/// Evaluates an arithmetic expression whose names `lookup` gives numbers
/// for. Returns the value and whether it is exact.
///
/// # Errors
/// A message naming the first name without a value, a division by zero, an
/// overflow, or a non-arithmetic operator.
pub fn eval(e: &Expr, lookup: &dyn Fn(&str) -> Option<Decimal>) -> Result<(Decimal, bool), String> {
    match e {
        Expr::Num(d) => Ok((*d, true)),
        Expr::Bool(b) => Ok((Decimal::from(i64::from(*b)), true)),
        Expr::Var(n) => lookup(n)
            .map(|d| (d, true))
            .ok_or_else(|| format!("`{n}` has no known numeric value")),
        Expr::Unary {
            op: UnOp::Neg,
            expr,
        } => {
            let (d, x) = eval(expr, lookup)?;
            let n = Decimal::ZERO
                .checked_sub(d)
                .ok_or_else(|| format!("`{e}` overflows"))?;
            Ok((n, x))
        }
        Expr::Binary { op, lhs, rhs } if op.is_arithmetic() => {
            let (a, xa) = eval(lhs, lookup)?;
            let (b, xb) = eval(rhs, lookup)?;
            let overflow = || format!("`{e}` overflows");
            let (v, x) = match op {
                BinOp::Add => (a.checked_add(b).ok_or_else(overflow)?, true),
                BinOp::Sub => (a.checked_sub(b).ok_or_else(overflow)?, true),
                BinOp::Mul => (a.checked_mul(b).ok_or_else(overflow)?, true),
                BinOp::Div => {
                    if b.is_zero() {
                        return Err(format!("`{e}` divides by zero"));
                    }
                    div(a, b).ok_or_else(overflow)?
                }
                _ => return Err(format!("`{e}` is not arithmetic")),
            };
            Ok((v, x && xa && xb))
        }
        other => Err(format!("`{other}` is not an arithmetic expression")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn d(s: &str) -> Decimal {
        s.parse().expect("decimal")
    }

    #[test]
    fn exact_roots() {
        assert_eq!(sqrt(d("4")), Some((d("2"), true)));
        assert_eq!(sqrt(d("0.0001")), Some((d("0.01"), true)));
        assert_eq!(sqrt(d("0.09")), Some((d("0.3"), true)));
        assert_eq!(sqrt(d("0.9")).map(|r| r.1), Some(false));
        assert_eq!(sqrt(d("-1")), None);
        assert_eq!(
            sqrt(d("2")).map(|r| r.0.to_string()),
            Some("1.41421356237".to_string())
        );
        assert!(sqrt(d("0.000000000000000002")).is_some());
        assert!(sqrt(d("99999999999999999999")).is_some());
    }

    #[test]
    fn division() {
        assert_eq!(div(d("1"), d("4")), Some((d("0.25"), true)));
        assert_eq!(div(d("0.01"), d("2")), Some((d("0.005"), true)));
        assert_eq!(div(d("10"), d("0.5")), Some((d("20"), true)));
        assert_eq!(div(d("-1"), d("8")), Some((d("-0.125"), true)));
        let (third, exact) = div(d("1"), d("3")).expect("q");
        assert!(!exact);
        assert_eq!(third.scale(), MAX_SCALE);
        assert_eq!(div(d("1"), d("0")), None);
    }

    #[test]
    fn evaluation() {
        let e = crate::expression::parse_value("(a / b) + 0.01").expect("parses");
        let look = |n: &str| match n {
            "a" => Some(d("0.01")),
            "b" => Some(d("1")),
            _ => None,
        };
        assert_eq!(eval(&e, &look), Ok((d("0.02"), true)));
        assert!(eval(&Expr::var("zz"), &look).is_err());
    }
}
