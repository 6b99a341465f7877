//! Clock constraints: splitting a guard into atomic difference constraints plus
//! a clock-free data condition, and reading an invariant as clock upper bounds.
//!
//! # What is allowed
//!
//! A guard is a conjunction (`&&`, any nesting) of
//! - clock atoms: `t ≺ e`, `e ≺ t`, `t - u ≺ e`, `e ≺ t - u`, `t ≺ u` with
//!   `≺ ∈ {<, <=, ==, >=, >}` and `e` a clock-free int (or, for SMC, double)
//!   expression without `random*`;
//! - clock-free bool expressions (the data guard).
//!
//! A clock **under `||`, `!` or `?:`, or compared with `!=`**, is rejected
//! ([`Code::IrClockDisjunction`]): that would be a disjunction of clock
//! constraints, which UPPAAL forbids in invariants and which a zone (a convex
//! set) cannot represent — the zone checker and the simulator both need
//! conjunctive guards. Translation puts conditions in negation normal form and
//! splits disjunctions into separate edges instead.
//!
//! An invariant must be a conjunction of clock upper bounds `t <= e` / `t < e`
//! (or `e >= t`, `e > t`), nothing else ([`Code::IrInvalidInvariant`]).
//!
//! Every atom is normalised to `lhs - rhs ≺ bound` with `≺ ∈ {<, <=}`, where a
//! missing clock is the constant-zero reference clock: `t >= 5` becomes
//! `0 - t <= -5`, `t == 5` becomes `t - 0 <= 5` and `0 - t <= -5`. This is the
//! form a difference-bound matrix consumes directly.

use serde::{Deserialize, Serialize};

use super::expr::{TypeError, dangling};
use super::{BinOp, ClockId, Expr, Network, Ty, UnOp};
use crate::diagnostic::Code;

/// One atomic clock constraint `lhs - rhs ≺ bound` (`None` = the zero clock).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClockConstraint {
    /// The clock with positive sign (`None`: zero).
    pub lhs: Option<ClockId>,
    /// The clock with negative sign (`None`: zero).
    pub rhs: Option<ClockId>,
    /// `<` when true, `<=` when false.
    pub strict: bool,
    /// The bound: a clock-free int or double expression.
    pub bound: Expr,
}

impl ClockConstraint {
    /// The constraint in UPPAAL syntax, e.g. `t - u < 5`, `t <= 10`, `-t <= -3`.
    ///
    /// ```
    /// use plp_core::ir::{split_guard, Expr, Network};
    /// let mut net = Network::new();
    /// let t = net.add_clock("t");
    /// let parts = split_guard(&Expr::clock(t).ge(Expr::int(3)), &net).unwrap();
    /// assert_eq!(parts.clocks[0].to_uppaal(&net), "-t <= -3");
    /// ```
    pub fn to_uppaal(&self, net: &Network) -> String {
        let name = |c: ClockId| net.clock_name(c).unwrap_or("?").to_owned();
        let term = match (self.lhs, self.rhs) {
            (Some(a), Some(b)) => format!("{} - {}", name(a), name(b)),
            (Some(a), None) => name(a),
            (None, Some(b)) => format!("-{}", name(b)),
            (None, None) => "0".to_owned(),
        };
        let op = if self.strict { "<" } else { "<=" };
        let bound = self.bound.to_uppaal(net);
        let bound = if matches!(self.bound, Expr::Binary(op, ..) if op.is_comparison() || matches!(op, BinOp::And | BinOp::Or))
            || matches!(self.bound, Expr::Cond(_))
        {
            format!("({bound})")
        } else {
            bound
        };
        format!("{term} {op} {bound}")
    }
}

/// A guard split into clock constraints and a clock-free data condition.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct GuardParts {
    /// The clock atoms, normalised, in guard order.
    pub clocks: Vec<ClockConstraint>,
    /// The conjunction of the clock-free conjuncts (`None`: `true`).
    pub data: Option<Expr>,
}

/// Splits a guard into atomic clock constraints and the clock-free remainder,
/// type-checking every part (the data part must be `bool`).
///
/// ```
/// use plp_core::ir::{split_guard, Expr, Network};
/// let mut net = Network::new();
/// let t = net.add_clock("t");
/// let u = net.add_clock("u");
/// let n = net.add_int("n", 0, 9, 0);
/// let g = Expr::clock(t).ge(Expr::int(100))
///     .and(Expr::var(n).lt(Expr::int(3)))
///     .and((Expr::clock(t) - Expr::clock(u)).lt(Expr::int(5)));
/// let parts = split_guard(&g, &net).unwrap();
/// let atoms: Vec<String> = parts.clocks.iter().map(|c| c.to_uppaal(&net)).collect();
/// assert_eq!(atoms, ["-t <= -100", "t - u < 5"]);
/// assert_eq!(parts.data.unwrap().to_uppaal(&net), "n < 3");
///
/// let bad = Expr::clock(t).ge(Expr::int(1)).or(Expr::var(n).lt(Expr::int(3)));
/// assert_eq!(split_guard(&bad, &net).unwrap_err().code, plp_core::Code::IrClockDisjunction);
/// ```
pub fn split_guard(guard: &Expr, net: &Network) -> Result<GuardParts, TypeError> {
    let mut parts = GuardParts::default();
    let mut data: Vec<&Expr> = Vec::new();
    for conjunct in conjuncts(guard) {
        if !conjunct.mentions_clock() {
            data.push(conjunct);
            continue;
        }
        clock_atom(conjunct, net, &mut parts.clocks)?;
    }
    for d in &data {
        let t = d.check(net, false)?;
        if t != Ty::Bool {
            return Err(TypeError::new(
                Code::IrTypeMismatch,
                format!("a guard must be a bool, found {t}"),
            ));
        }
    }
    parts.data = data.into_iter().cloned().reduce(Expr::and);
    Ok(parts)
}

/// Reads an invariant as a list of clock upper bounds (each with `rhs == None`).
///
/// ```
/// use plp_core::ir::{invariant_bounds, Expr, Network};
/// let mut net = Network::new();
/// let t = net.add_clock("t");
/// let d = net.add_double("d", 0.0);
/// let b = invariant_bounds(&Expr::clock(t).le(Expr::var(d)), &net).unwrap();
/// assert_eq!((b[0].lhs, b[0].rhs, b[0].strict), (Some(t), None, false));
/// assert!(invariant_bounds(&Expr::clock(t).ge(Expr::int(1)), &net).is_err());
/// ```
pub fn invariant_bounds(
    invariant: &Expr,
    net: &Network,
) -> Result<Vec<ClockConstraint>, TypeError> {
    let mut out = Vec::new();
    for conjunct in conjuncts(invariant) {
        if !conjunct.mentions_clock() {
            return Err(TypeError::new(
                Code::IrInvalidInvariant,
                format!(
                    "`{}` is not a clock bound; an invariant may contain only upper bounds `t <= e` / `t < e`",
                    conjunct.to_uppaal(net)
                ),
            ));
        }
        let start = out.len();
        clock_atom(conjunct, net, &mut out).map_err(|e| {
            if e.code == Code::IrClockDisjunction {
                TypeError::new(Code::IrInvalidInvariant, e.message)
            } else {
                e
            }
        })?;
        if out[start..]
            .iter()
            .any(|c| c.lhs.is_none() || c.rhs.is_some())
        {
            return Err(TypeError::new(
                Code::IrInvalidInvariant,
                format!(
                    "`{}` is not an upper bound on one clock; an invariant may contain only `t <= e` / `t < e`",
                    conjunct.to_uppaal(net)
                ),
            ));
        }
    }
    Ok(out)
}

/// The conjuncts of `e` (flattening nested `&&`), without recursion.
fn conjuncts(e: &Expr) -> Vec<&Expr> {
    let mut out = Vec::new();
    let mut stack = vec![e];
    while let Some(e) = stack.pop() {
        match e {
            Expr::Binary(BinOp::And, l, r) => {
                stack.push(r);
                stack.push(l);
            }
            e => out.push(e),
        }
    }
    out
}

/// A clock term: `t` or `t - u`.
fn clock_term(e: &Expr) -> Option<(ClockId, Option<ClockId>)> {
    match e {
        Expr::Clock(c) => Some((*c, None)),
        Expr::Binary(BinOp::Sub, l, r) => match (&**l, &**r) {
            (Expr::Clock(a), Expr::Clock(b)) => Some((*a, Some(*b))),
            _ => None,
        },
        _ => None,
    }
}

fn check_clock(net: &Network, c: ClockId) -> Result<(), TypeError> {
    match net.clock_decl(c) {
        Some(_) => Ok(()),
        None => Err(dangling(format!("clock {c}"))),
    }
}

fn clock_atom(e: &Expr, net: &Network, out: &mut Vec<ClockConstraint>) -> Result<(), TypeError> {
    let (op, l, r) = match e {
        Expr::Binary(op, l, r) if op.is_comparison() => (*op, &**l, &**r),
        Expr::Binary(BinOp::Or, ..) | Expr::Unary(UnOp::Not, _) | Expr::Cond(_) => {
            return Err(TypeError::new(
                Code::IrClockDisjunction,
                format!(
                    "`{}` puts a clock constraint under `||`, `!` or `?:`; clock constraints must be conjunctive",
                    e.to_uppaal(net)
                ),
            ));
        }
        _ => {
            return Err(TypeError::new(
                Code::IrMisplacedClock,
                format!(
                    "`{}` uses a clock outside a clock constraint `t ≺ e` / `t - u ≺ e`",
                    e.to_uppaal(net)
                ),
            ));
        }
    };
    if op == BinOp::Ne {
        return Err(TypeError::new(
            Code::IrClockDisjunction,
            format!(
                "`{}` compares a clock with `!=`, which is a disjunction of clock constraints",
                e.to_uppaal(net)
            ),
        ));
    }
    // Normalise to `term ≺ bound` with the clock term on the left: x - y ≺ b.
    let (x, y, bound, op) = match (clock_term(l), clock_term(r)) {
        (Some((x, None)), Some((y, None))) => (Some(x), Some(y), Expr::Int(0), op),
        (Some((x, y)), None) => (Some(x), y, r.clone(), op),
        (None, Some((x, y))) => (Some(x), y, l.clone(), flip(op)),
        _ => {
            return Err(TypeError::new(
                Code::IrMisplacedClock,
                format!(
                    "`{}` is not a clock constraint of the form `t ≺ e`, `t - u ≺ e` or `t ≺ u` with a clock-free `e`",
                    e.to_uppaal(net)
                ),
            ));
        }
    };
    for c in [x, y].into_iter().flatten() {
        check_clock(net, c)?;
    }
    if bound.mentions_clock() {
        return Err(TypeError::new(
            Code::IrMisplacedClock,
            format!("the bound of `{}` mentions a clock", e.to_uppaal(net)),
        ));
    }
    let bt = bound.check(net, false)?;
    if !bt.is_number() {
        return Err(TypeError::new(
            Code::IrTypeMismatch,
            format!("a clock is compared with a {bt}; clock bounds are ints (or doubles in SMC)"),
        ));
    }
    let upper = |strict, bound| ClockConstraint {
        lhs: x,
        rhs: y,
        strict,
        bound,
    };
    let lower = |strict, bound: Expr| ClockConstraint {
        lhs: y,
        rhs: x,
        strict,
        bound: bound.negated(),
    };
    match op {
        BinOp::Lt => out.push(upper(true, bound)),
        BinOp::Le => out.push(upper(false, bound)),
        BinOp::Gt => out.push(lower(true, bound)),
        BinOp::Ge => out.push(lower(false, bound)),
        // `==`, the only comparison left (`!=` was rejected above).
        _ => {
            out.push(upper(false, bound.clone()));
            out.push(lower(false, bound));
        }
    }
    Ok(())
}

/// `e ≺ t` ⇔ `t flip(≺) e`.
fn flip(op: BinOp) -> BinOp {
    match op {
        BinOp::Lt => BinOp::Gt,
        BinOp::Le => BinOp::Ge,
        BinOp::Gt => BinOp::Lt,
        BinOp::Ge => BinOp::Le,
        other => other,
    }
}
