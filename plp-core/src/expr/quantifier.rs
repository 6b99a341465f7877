//! Expansion of finite-domain quantifiers.
//!
//! The original tool dropped `forall`/`exists` and kept the body; we expand
//! them. [`expand_quantifiers`] replaces `forall (i : lo..=hi) body` by the
//! conjunction of `body[i := v]` for every integer `v` in `lo..=hi`, and
//! `exists` by the disjunction; an empty domain (`hi < lo`) gives `true` for
//! `forall` and `false` for `exists`. Bounds are evaluated from literals,
//! constants of the scope, and the values of enclosing quantifiers (the outer
//! quantifier is expanded first, so `forall (i : 0..=2) forall (j : 0..=i) …`
//! works). [`expand_effects`] does the same for `forall` side effects.
//!
//! Conjunctions and disjunctions of many instances are built as balanced
//! trees (`(a && b) && (c && d)`), so their depth grows with the logarithm of
//! the domain size. The expansion is limited to [`MAX_QUANTIFIER_DOMAIN`] instances per
//! expression (all quantifiers together, nested ones multiplying): beyond
//! that, a [`Code::InvalidQuantifierDomain`] diagnostic is returned.
//!
//! ```
//! use plp_core::expr::{quantifier::expand_quantifiers, typeck::TypeEnv, Expr};
//! use plp_core::model::Value;
//! let mut env = TypeEnv::new();
//! env.add_constant("n", Value::from(2));
//! let e: Expr = "forall (i : 0..=n) x != i".parse().unwrap();
//! assert_eq!(expand_quantifiers(&e, &env).unwrap().to_string(), "x != 0 && x != 1 && x != 2");
//! ```

use super::eval::{EvalError, evaluate, int_domain};
use super::typeck::{Scope, Symbol};
use super::{Assignment, BinOp, Effect, Expr, Quantifier, UnOp};
use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic, TextSpan};

/// The most quantifier instances one expression (or effect list) may expand to.
pub const MAX_QUANTIFIER_DOMAIN: usize = 10_000;

/// Expands every quantifier of `expr` (see the module docs).
///
/// # Errors
/// [`Code::InvalidQuantifierDomain`] when a bound is not an integer constant
/// expression, or the expansion exceeds [`MAX_QUANTIFIER_DOMAIN`] instances.
///
/// ```
/// use plp_core::expr::{quantifier::expand_quantifiers, typeck::TypeEnv, Expr};
/// let env = TypeEnv::new();
/// let e: Expr = "exists (i : 3..=2) a".parse().unwrap();
/// assert_eq!(expand_quantifiers(&e, &env).unwrap(), Expr::Bool(false));
/// let e: Expr = "forall (i : 0..=99999) a".parse().unwrap();
/// assert_eq!(expand_quantifiers(&e, &env).unwrap_err().code.as_str(), "PLP0006");
/// ```
pub fn expand_quantifiers(expr: &Expr, env: &dyn Scope) -> Result<Expr, Diagnostic> {
    let mut x = Expander {
        env,
        text: expr.to_string(),
        budget: MAX_QUANTIFIER_DOMAIN,
    };
    x.expr(expr)
}

/// Expands the `forall` effects of a list (and the quantifiers inside the
/// conditions and values of its effects) into plain effects.
///
/// # Errors
/// As [`expand_quantifiers`].
///
/// ```
/// use plp_core::expr::{parse_effects, quantifier::expand_effects, typeck::TypeEnv};
/// let env = TypeEnv::new();
/// let fx = parse_effects("forall (i : 1..=3) { if (x == i) { y = i * 10 } }").unwrap();
/// let out = expand_effects(&fx, &env).unwrap();
/// assert_eq!(out.len(), 3);
/// assert_eq!(out[2].to_string(), "if (x == 3) { y = 3 * 10 }");
/// ```
pub fn expand_effects(effects: &[Effect], env: &dyn Scope) -> Result<Vec<Effect>, Diagnostic> {
    let text = effects
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("; ");
    let mut x = Expander {
        env,
        text,
        budget: MAX_QUANTIFIER_DOMAIN,
    };
    let mut out = Vec::new();
    for e in effects {
        x.effect(e, &mut out)?;
    }
    Ok(out)
}

struct Expander<'s> {
    env: &'s dyn Scope,
    text: String,
    budget: usize,
}

impl Expander<'_> {
    fn error(&self, message: String, at: &Expr, help: &str) -> Diagnostic {
        let needle = at.to_string();
        let span = self
            .text
            .find(&needle)
            .map_or(TextSpan::new(0, self.text.len()), |i| {
                TextSpan::new(i, i + needle.len())
            });
        Diagnostic::error(Code::InvalidQuantifierDomain, message)
            .in_text(self.text.clone(), span)
            .with_help(help)
    }

    /// The integer values of `lo..=hi`, charged to the budget.
    fn domain(&mut self, lo: &Expr, hi: &Expr) -> Result<Vec<Decimal>, Diagnostic> {
        let env = self.env;
        let consts = |n: &str| match env.lookup(n) {
            Some(Symbol::Constant(v)) => Some(v),
            _ => None,
        };
        let (l, h) = int_domain(lo, hi, &|e| evaluate(e, &consts)).map_err(|err| {
            let (msg, at) = match &err {
                EvalError::UnknownName(n) => (
                    format!("the quantifier bound reads `{n}`, which is not a constant"),
                    Expr::var(n.clone()),
                ),
                other => (format!("invalid quantifier bound: {other}"), lo.clone()),
            };
            self.error(
                msg,
                &at,
                "quantifier bounds are integer expressions over literals and constants",
            )
        })?;
        if h < l {
            return Ok(Vec::new());
        }
        let count = usize::try_from(h - l + 1).unwrap_or(usize::MAX);
        if count > self.budget {
            return Err(self.error(
                format!(
                    "expanding the quantifier domain {l}..={h} ({count} values) exceeds the limit of {MAX_QUANTIFIER_DOMAIN} instances"
                ),
                hi,
                "use a smaller domain, or split the condition",
            ));
        }
        self.budget -= count;
        (l..=h)
            .map(|v| Decimal::new(v, 0))
            .collect::<Option<Vec<_>>>()
            .ok_or_else(|| {
                self.error(
                    "quantifier bound too large".into(),
                    hi,
                    "use smaller bounds",
                )
            })
    }

    fn expr(&mut self, e: &Expr) -> Result<Expr, Diagnostic> {
        Ok(match e {
            Expr::Bool(_) | Expr::Num(_) | Expr::Var(_) | Expr::Deadlock => e.clone(),
            Expr::Unary { op, expr } => {
                let inner = self.expr(expr)?;
                match op {
                    UnOp::Not => inner.not(),
                    UnOp::Neg => Expr::Unary {
                        op: UnOp::Neg,
                        expr: Box::new(inner),
                    },
                }
            }
            Expr::Binary { op, lhs, rhs } => Expr::binary(*op, self.expr(lhs)?, self.expr(rhs)?),
            Expr::InRange {
                expr,
                lo,
                hi,
                inclusive,
            } => Expr::InRange {
                expr: Box::new(self.expr(expr)?),
                lo: Box::new(self.expr(lo)?),
                hi: Box::new(self.expr(hi)?),
                inclusive: *inclusive,
            },
            Expr::Quant {
                kind,
                var,
                lo,
                hi,
                body,
            } => {
                let lo = self.expr(lo)?;
                let hi = self.expr(hi)?;
                let mut parts = Vec::new();
                for v in self.domain(&lo, &hi)? {
                    let inst = body.substitute(&|n| (n == var).then_some(Expr::Num(v)));
                    parts.push(self.expr(&inst)?);
                }
                match kind {
                    Quantifier::Forall => balanced(parts, BinOp::And, true),
                    Quantifier::Exists => balanced(parts, BinOp::Or, false),
                }
            }
        })
    }

    fn effect(&mut self, e: &Effect, out: &mut Vec<Effect>) -> Result<(), Diagnostic> {
        match e {
            Effect::Assign(a) => out.push(Effect::Assign(Assignment {
                target: a.target.clone(),
                value: self.expr(&a.value)?,
            })),
            Effect::When { condition, effects } => {
                let condition = self.expr(condition)?;
                let mut inner = Vec::new();
                for e in effects {
                    self.effect(e, &mut inner)?;
                }
                out.push(Effect::When {
                    condition,
                    effects: inner,
                });
            }
            Effect::Forall {
                var,
                lo,
                hi,
                effects,
            } => {
                let lo = self.expr(lo)?;
                let hi = self.expr(hi)?;
                for v in self.domain(&lo, &hi)? {
                    for e in effects {
                        let inst = substitute_effect(e, var, &Expr::Num(v));
                        self.effect(&inst, out)?;
                    }
                }
            }
        }
        Ok(())
    }
}

/// The conjunction (disjunction) of `parts` as a balanced tree, so that large
/// expansions stay shallow (depth log2 n) for every recursive pass after this
/// one; `empty` when there are none. The left half is the larger, so small
/// lists print without parentheses (`a && b && c`).
fn balanced(mut parts: Vec<Expr>, op: BinOp, empty: bool) -> Expr {
    match parts.len() {
        0 => Expr::Bool(empty),
        1 => parts.pop().unwrap_or(Expr::Bool(empty)),
        n => {
            let right = parts.split_off(n.div_ceil(2));
            Expr::binary(op, balanced(parts, op, empty), balanced(right, op, empty))
        }
    }
}

/// `effect` with the free occurrences of `var` replaced by `value` (an inner
/// `forall` over the same name shadows it).
pub fn substitute_effect(effect: &Effect, var: &str, value: &Expr) -> Effect {
    let map = |n: &str| (n == var).then(|| value.clone());
    match effect {
        Effect::Assign(a) => Effect::Assign(Assignment {
            target: a.target.clone(),
            value: a.value.substitute(&map),
        }),
        Effect::When { condition, effects } => Effect::When {
            condition: condition.substitute(&map),
            effects: effects
                .iter()
                .map(|e| substitute_effect(e, var, value))
                .collect(),
        },
        Effect::Forall {
            var: inner,
            lo,
            hi,
            effects,
        } => Effect::Forall {
            var: inner.clone(),
            lo: lo.substitute(&map),
            hi: hi.substitute(&map),
            // The inner variable shadows the outer one.
            effects: if inner == var {
                effects.clone()
            } else {
                effects
                    .iter()
                    .map(|e| substitute_effect(e, var, value))
                    .collect()
            },
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse_effects;
    use crate::expr::typeck::TypeEnv;
    use crate::model::{Value, VarType};

    fn env() -> TypeEnv<'static> {
        let mut env = TypeEnv::new();
        env.add_constant("n", Value::from(2));
        env.add_variable("x", VarType::Int { lo: 0, hi: 9 });
        env
    }

    fn expand(s: &str) -> Result<String, Diagnostic> {
        let e: Expr = s.parse().unwrap_or_else(|d| panic!("{s}: {d}"));
        expand_quantifiers(&e, &env()).map(|e| e.to_string())
    }

    #[test]
    fn expands() {
        assert_eq!(expand("forall (i : 1..=1) x > i").as_deref(), Ok("x > 1"));
        assert_eq!(
            expand("exists (i : 0..=n) x == i").as_deref(),
            Ok("x == 0 || x == 1 || x == 2")
        );
        assert_eq!(expand("forall (i : 1..=0) x > i").as_deref(), Ok("true"));
        assert_eq!(
            expand("forall (i : 0..=1) exists (j : 0..=i) x == i + j").as_deref(),
            Ok("x == 0 + 0 && (x == 1 + 0 || x == 1 + 1)")
        );
        // Shadowing: the inner `i` is a different variable.
        assert_eq!(
            expand("forall (i : 0..=1) exists (i : 5..=5) x == i").as_deref(),
            Ok("x == 5 && x == 5")
        );
        assert_eq!(expand("a && !b").as_deref(), Ok("a && !b"));
    }

    #[test]
    fn rejects_bad_domains() {
        let err = expand("forall (i : 0..=x) a").expect_err("variable bound");
        assert_eq!(err.code, Code::InvalidQuantifierDomain);
        assert_eq!(err.column(), Some(17));
        let err = expand("forall (i : 0..=0.5) a").expect_err("real bound");
        assert_eq!(err.code, Code::InvalidQuantifierDomain);
        let err = expand("forall (i : 0..=200) forall (j : 0..=200) i != j").expect_err("big");
        assert_eq!(err.code, Code::InvalidQuantifierDomain);
        assert!(err.help.is_some());
        assert!(expand("forall (i : 0..=9998) a").is_ok());
    }

    #[test]
    fn expands_effects() {
        let fx = parse_effects("forall (i : 0..=1) { forall (j : 0..=n) { x = i + j } }; x = 0")
            .expect("parses");
        let out = expand_effects(&fx, &env()).expect("expands");
        let text: Vec<String> = out.iter().map(ToString::to_string).collect();
        assert_eq!(
            text,
            [
                "x = 0 + 0",
                "x = 0 + 1",
                "x = 0 + 2",
                "x = 1 + 0",
                "x = 1 + 1",
                "x = 1 + 2",
                "x = 0"
            ]
        );
        let fx = parse_effects("forall (i : 0..=x) { x = i }").expect("parses");
        assert!(expand_effects(&fx, &env()).is_err());
    }
}
