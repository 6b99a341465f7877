//! State predicates over symbolic states: the part of a zone where a
//! compiled [`Predicate`] holds, as a list of zones (a federation).
//!
//! Data parts (variables, constants, `automaton.location`) are evaluated in
//! the discrete state; clock comparisons `x ≺ e`, `e ≺ x`, `x - y ≺ e`,
//! `x ≺ y` (with `≺` any of `< <= == != >= >` and a clock-free int `e`)
//! become zone constraints, so `E<> x > 3` holds when *some* valuation of a
//! reachable zone has `x > 3`. Negation is pushed to the atoms (`!=` and
//! negated `==` are a union of two zones). `deadlock` is the part of the zone
//! from which no action is possible now or after any delay: the zone minus
//! the past of every transition's enabling zone (exact, with federations).
//!
//! Clocks used any other way (`x + y > 3`, `x * 2`) are rejected when the
//! query is compiled ([`check_clock_usage`]).

use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, TextSpan};
use plp_core::ir::eval::{EvalError, Value};

use super::dbm::{Dbm, MAX_CONSTANT, le, lt};
use super::successor::{Engine, SymState};
use crate::predicate::{PExpr, POp, Predicate};

/// Whether a subtree reads a clock or `deadlock`.
pub fn is_symbolic(e: &PExpr) -> bool {
    match e {
        PExpr::Clock(_) | PExpr::Deadlock => true,
        PExpr::Not(x) | PExpr::Neg(x) => is_symbolic(x),
        PExpr::Bin(_, l, r) => is_symbolic(l) || is_symbolic(r),
        _ => false,
    }
}

fn clock_term(e: &PExpr) -> Option<(u32, Option<u32>)> {
    match e {
        PExpr::Clock(c) => Some((c.0, None)),
        PExpr::Bin(POp::Sub, l, r) => match (&**l, &**r) {
            (PExpr::Clock(a), PExpr::Clock(b)) => Some((a.0, Some(b.0))),
            _ => None,
        },
        _ => None,
    }
}

/// A clock atom: `x - y ≺op bound` where `bound` is clock-free.
struct Atom<'a> {
    x: u32,
    y: Option<u32>,
    op: POp,
    bound: Option<&'a PExpr>,
}

fn flip(op: POp) -> POp {
    match op {
        POp::Lt => POp::Gt,
        POp::Le => POp::Ge,
        POp::Gt => POp::Lt,
        POp::Ge => POp::Le,
        o => o,
    }
}

fn atom(e: &PExpr) -> Option<Atom<'_>> {
    let PExpr::Bin(op, l, r) = e else {
        return None;
    };
    if !matches!(
        op,
        POp::Lt | POp::Le | POp::Gt | POp::Ge | POp::Eq | POp::Ne
    ) {
        return None;
    }
    match (clock_term(l), clock_term(r)) {
        (Some((x, None)), Some((y, None))) => Some(Atom {
            x,
            y: Some(y),
            op: *op,
            bound: None,
        }),
        (Some((x, y)), None) if !is_symbolic(r) => Some(Atom {
            x,
            y,
            op: *op,
            bound: Some(r),
        }),
        (None, Some((x, y))) if !is_symbolic(l) => Some(Atom {
            x,
            y,
            op: flip(*op),
            bound: Some(l),
        }),
        _ => None,
    }
}

/// The clocks a predicate reads with their constants `(clock, L, U)`.
pub type PredClocks = Vec<(u32, i32, i32)>;

/// Checks that clocks appear only in clock atoms and `deadlock` only where
/// allowed; returns the clocks read with their constants `(clock, L, U)` and
/// whether a diagonal `x - y` is compared.
///
/// # Errors
/// [`Code::PredicateType`] for a clock used outside an atom or compared with
/// a non-integer constant.
pub fn check_clock_usage(p: &Predicate, text: &str) -> Result<(PredClocks, bool), Diagnostics> {
    let mut out = Vec::new();
    let mut diagonal = false;
    let mut errors = Diagnostics::new();
    walk(&p.root, text, &mut out, &mut diagonal, &mut errors);
    if errors.has_errors() {
        return Err(errors);
    }
    Ok((out, diagonal))
}

fn walk(
    e: &PExpr,
    text: &str,
    out: &mut Vec<(u32, i32, i32)>,
    diag: &mut bool,
    errors: &mut Diagnostics,
) {
    if !is_symbolic(e) {
        return;
    }
    if let Some(a) = atom(e) {
        let c = match a.bound {
            None => Some(0),
            Some(PExpr::Int(i)) => Some(*i),
            Some(PExpr::Double(d)) if d.fract() == 0.0 && d.abs() < 1e8 => Some(*d as i64),
            Some(PExpr::Double(d)) => {
                errors.push(
                    Diagnostic::error(
                        Code::PredicateType,
                        format!("a clock is compared with {d}, which is not an integer"),
                    )
                    .in_text(text.to_owned(), TextSpan::new(0, text.len()))
                    .with_help("zones compare clocks with integers (clock ticks)"),
                );
                return;
            }
            Some(_) => None,
        };
        let k = c.map_or(MAX_CONSTANT as i32 - 1, |c| {
            c.unsigned_abs().min(MAX_CONSTANT as u64 - 1) as i32
        });
        out.push((a.x, k, k));
        if let Some(y) = a.y {
            out.push((y, k, k));
            *diag = true;
        }
        return;
    }
    match e {
        PExpr::Deadlock => {}
        PExpr::Not(x) => walk(x, text, out, diag, errors),
        PExpr::Bin(POp::And | POp::Or, l, r) => {
            walk(l, text, out, diag, errors);
            walk(r, text, out, diag, errors);
        }
        PExpr::Bin(POp::Eq | POp::Ne, l, r)
            if !matches!(**l, PExpr::Clock(_)) && !matches!(**r, PExpr::Clock(_)) =>
        {
            // `deadlock == b` and similar boolean comparisons.
            walk(l, text, out, diag, errors);
            walk(r, text, out, diag, errors);
            errors.push(
                Diagnostic::error(
                    Code::PredicateType,
                    "`deadlock` and clock constraints cannot be compared as values",
                )
                .in_text(text.to_owned(), TextSpan::new(0, text.len()))
                .with_help("combine them with `&&`, `||` and `!`"),
            );
        }
        _ => errors.push(
            Diagnostic::error(
                Code::PredicateType,
                "a clock is used outside a clock constraint `x ≺ e`, `x - y ≺ e` or `x ≺ y`",
            )
            .in_text(text.to_owned(), TextSpan::new(0, text.len()))
            .with_help("the symbolic engine compares clocks with clock-free int expressions"),
        ),
    }
}

/// Evaluates a clock-free predicate subtree in a discrete state.
pub fn eval_data(e: &PExpr, eng: &Engine<'_>, disc: u32) -> Result<Value, EvalError> {
    let b = |x: bool| Value::Int(i64::from(x));
    Ok(match e {
        PExpr::Bool(x) => b(*x),
        PExpr::Int(i) => Value::Int(*i),
        PExpr::Double(d) => Value::Double(*d),
        PExpr::Var { double, offset, .. } => {
            if *double {
                return Err(EvalError::IllTyped);
            }
            Value::Int(eng.view(disc).int(*offset as usize))
        }
        PExpr::At(a, l) => {
            let base = eng.sys.model.auts.get(a.index()).map_or(0, |x| x.loc_base);
            b(eng.loc(disc, a.0) == base + l.0)
        }
        PExpr::Clock(c) => return Err(EvalError::ClockInExpression(*c)),
        PExpr::Deadlock => return Err(EvalError::IllTyped),
        PExpr::Not(x) => b(!eval_data(x, eng, disc)?.as_bool()),
        PExpr::Neg(x) => match eval_data(x, eng, disc)? {
            Value::Int(i) => Value::Int(i.checked_neg().ok_or(EvalError::Overflow)?),
            Value::Double(d) => Value::Double(-d),
        },
        PExpr::Bin(POp::And, l, r) => {
            b(eval_data(l, eng, disc)?.as_bool() && eval_data(r, eng, disc)?.as_bool())
        }
        PExpr::Bin(POp::Or, l, r) => {
            b(eval_data(l, eng, disc)?.as_bool() || eval_data(r, eng, disc)?.as_bool())
        }
        PExpr::Bin(op, l, r) => {
            let (x, y) = (eval_data(l, eng, disc)?, eval_data(r, eng, disc)?);
            match (x, y) {
                (Value::Int(x), Value::Int(y)) => match op {
                    POp::Add => Value::Int(x.checked_add(y).ok_or(EvalError::Overflow)?),
                    POp::Sub => Value::Int(x.checked_sub(y).ok_or(EvalError::Overflow)?),
                    POp::Mul => Value::Int(x.checked_mul(y).ok_or(EvalError::Overflow)?),
                    POp::Div | POp::Rem if y == 0 => return Err(EvalError::DivisionByZero),
                    POp::Div => Value::Int(x.checked_div(y).ok_or(EvalError::Overflow)?),
                    POp::Rem => Value::Int(x.checked_rem(y).ok_or(EvalError::Overflow)?),
                    POp::Lt => b(x < y),
                    POp::Le => b(x <= y),
                    POp::Gt => b(x > y),
                    POp::Ge => b(x >= y),
                    POp::Eq => b(x == y),
                    POp::Ne => b(x != y),
                    POp::And | POp::Or => return Err(EvalError::IllTyped),
                },
                (x, y) => {
                    let (x, y) = (x.as_f64(), y.as_f64());
                    match op {
                        POp::Add => Value::Double(x + y),
                        POp::Sub => Value::Double(x - y),
                        POp::Mul => Value::Double(x * y),
                        POp::Div => Value::Double(x / y),
                        POp::Rem => return Err(EvalError::IllTyped),
                        POp::Lt => b(x < y),
                        POp::Le => b(x <= y),
                        POp::Gt => b(x > y),
                        POp::Ge => b(x >= y),
                        POp::Eq => b(x == y),
                        POp::Ne => b(x != y),
                        POp::And | POp::Or => return Err(EvalError::IllTyped),
                    }
                }
            }
        }
    })
}

/// Intersection of two federations.
pub fn intersect(a: &[Dbm], b: &[Dbm]) -> Vec<Dbm> {
    let mut out = Vec::new();
    for x in a {
        for y in b {
            let mut z = x.clone();
            z.intersect(y);
            if !z.is_empty() {
                out.push(z);
            }
        }
    }
    out
}

/// `a \ b` for federations.
pub fn subtract(a: &[Dbm], b: &[Dbm]) -> Vec<Dbm> {
    let mut rest: Vec<Dbm> = a.to_vec();
    for y in b {
        rest = rest.iter().flat_map(|x| x.subtract(y)).collect();
        if rest.is_empty() {
            break;
        }
    }
    rest
}

/// The deadlocked part of a state's zone, given the enabling zones of all its transitions.
pub fn deadlock_zone(eng: &Engine<'_>, s: &SymState, enabling: &[Dbm]) -> Vec<Dbm> {
    let delay = eng.delay_allowed(s.disc, s.active);
    let past: Vec<Dbm> = enabling
        .iter()
        .map(|e| {
            let mut p = e.clone();
            if delay {
                p.down();
            }
            p
        })
        .collect();
    subtract(std::slice::from_ref(&s.zone), &past)
}

/// What `sat` needs to evaluate `deadlock`: the enabling zones of the state's transitions.
pub type Enabling<'a> = Option<&'a [Dbm]>;

/// The part of `s`'s zone where `e` holds (`neg`: where it does not).
///
/// # Errors
/// A runtime error in the data part, or `deadlock` without enabling zones.
pub fn sat(
    e: &PExpr,
    neg: bool,
    eng: &Engine<'_>,
    s: &SymState,
    enabling: Enabling<'_>,
) -> Result<Vec<Dbm>, EvalError> {
    let z = &s.zone;
    if z.is_empty() {
        return Ok(Vec::new());
    }
    if !is_symbolic(e) {
        let v = eval_data(e, eng, s.disc)?.as_bool();
        return Ok(if v != neg {
            vec![z.clone()]
        } else {
            Vec::new()
        });
    }
    if let Some(a) = atom(e) {
        let c = match a.bound {
            None => 0i64,
            Some(b) => match eval_data(b, eng, s.disc)? {
                Value::Int(i) => i,
                Value::Double(d) if d.fract() == 0.0 => d as i64,
                Value::Double(_) => return Err(EvalError::IllTyped),
            },
        };
        if c.abs() >= MAX_CONSTANT {
            return Err(EvalError::Overflow);
        }
        let c = c as i32;
        let op = if neg {
            match a.op {
                POp::Lt => POp::Ge,
                POp::Le => POp::Gt,
                POp::Gt => POp::Le,
                POp::Ge => POp::Lt,
                POp::Eq => POp::Ne,
                _ => POp::Eq,
            }
        } else {
            a.op
        };
        // x - y ≺ c  /  y - x ≺ -c
        let upper = |b| {
            let mut w = z.clone();
            w.constrain_clocks(Some(a.x), a.y, b);
            w
        };
        let lower = |b| {
            let mut w = z.clone();
            w.constrain_clocks(a.y, Some(a.x), b);
            w
        };
        let zones = match op {
            POp::Lt => vec![upper(lt(c))],
            POp::Le => vec![upper(le(c))],
            POp::Gt => vec![lower(lt(-c))],
            POp::Ge => vec![lower(le(-c))],
            POp::Eq => {
                let mut w = upper(le(c));
                w.constrain_clocks(a.y, Some(a.x), le(-c));
                vec![w]
            }
            _ => vec![upper(lt(c)), lower(lt(-c))],
        };
        return Ok(zones.into_iter().filter(|w| !w.is_empty()).collect());
    }
    match e {
        PExpr::Deadlock => {
            let en = enabling.ok_or(EvalError::IllTyped)?;
            let d = deadlock_zone(eng, s, en);
            Ok(if neg {
                subtract(std::slice::from_ref(z), &d)
            } else {
                d
            })
        }
        PExpr::Not(x) => sat(x, !neg, eng, s, enabling),
        PExpr::Bin(op @ (POp::And | POp::Or), l, r) => {
            let conj = (*op == POp::And) != neg;
            let a = sat(l, neg, eng, s, enabling)?;
            if conj {
                if a.is_empty() {
                    return Ok(a);
                }
                let b = sat(r, neg, eng, s, enabling)?;
                Ok(intersect(&a, &b))
            } else {
                let b = sat(r, neg, eng, s, enabling)?;
                // Union; drop pieces included in others.
                let mut out = a;
                for x in b {
                    if !out.iter().any(|y| x.is_subset_of(y)) {
                        out.retain(|y| !y.is_subset_of(&x));
                        out.push(x);
                    }
                }
                Ok(out)
            }
        }
        _ => Err(EvalError::IllTyped),
    }
}
