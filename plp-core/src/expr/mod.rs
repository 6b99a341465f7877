//! Expressions: the one AST for conditions, assignments, side effects and the
//! state predicates of queries.
//!
//! The text syntax is C-like (the same as UPPAAL's where they overlap):
//!
//! | form | meaning |
//! |---|---|
//! | `true`, `false`, `12`, `0.25` | literals (numbers are exact [`Decimal`]s) |
//! | `door_open`, `open_door.succeeded` | names: variables, constants, parameters; dotted names in queries |
//! | `-e`, `!e` (also `not e`) | negation |
//! | `e * e`, `e / e`, `e % e`, `e + e`, `e - e` | arithmetic |
//! | `<  <=  >  >=  ==  !=` | comparison (`=` alone is an error with a hint: it assigns) |
//! | `e && e`, `e \|\| e`, `e -> e` (also `and`, `or`, `imply`) | logic, `->` is implication |
//! | `e in lo..=hi`, `e in lo..hi` | range membership (inclusive / half-open) |
//! | `forall (i : lo..=hi) e`, `exists (i : lo..=hi) e` | finite-domain quantifiers |
//! | `x = e`, `x := e` | assignment (in assignment lists, separated by `,` or `;`) |
//!
//! Precedence, loosest first, as in C: `->` (right-associative), `||`, `&&`,
//! `== !=`, `< <= > >=` and `in`, `+ -`, `* / %`, then the prefix operators `!`
//! and `-`. The keywords `and`, `or`, `imply`, `not` are exact aliases of the
//! symbols. `-3` is the literal minus three; `-(3)` negates the literal three.
//!
//! ```
//! use plp_core::expr::{BinOp, Expr};
//! let e = Expr::var("at_door").and(Expr::var("door_open").not());
//! assert_eq!(e.to_string(), "at_door && !door_open");
//! assert_eq!(e, "at_door && !door_open".parse::<Expr>().unwrap());
//! ```

use serde::{Deserialize, Serialize};

use crate::decimal::Decimal;

pub mod eval;
pub mod lex;
pub mod nnf;
pub mod parse;
mod print;
pub mod quantifier;
pub mod typeck;

pub use eval::{EvalError, evaluate};
pub use nnf::to_nnf;
pub use parse::{Parser, parse_assignments, parse_effects, parse_expr};
pub use quantifier::{expand_effects, expand_quantifiers, substitute_effect};
pub use typeck::{
    Scope, Symbol, Type, TypeEnv, check_assignment, check_condition, check_effect, check_numeric,
    check_value,
};

/// A unary operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UnOp {
    /// Logical negation `!`.
    Not,
    /// Arithmetic negation `-`.
    Neg,
}

/// A binary operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `%`
    Rem,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `==`
    Eq,
    /// `!=`
    Ne,
    /// `&&`
    And,
    /// `||`
    Or,
    /// `->` (implication)
    Imply,
}

impl BinOp {
    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Rem => "%",
            BinOp::Lt => "<",
            BinOp::Le => "<=",
            BinOp::Gt => ">",
            BinOp::Ge => ">=",
            BinOp::Eq => "==",
            BinOp::Ne => "!=",
            BinOp::And => "&&",
            BinOp::Or => "||",
            BinOp::Imply => "->",
        }
    }

    /// Whether the operator compares two values.
    pub fn is_comparison(self) -> bool {
        matches!(
            self,
            BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge | BinOp::Eq | BinOp::Ne
        )
    }

    /// Whether the operator combines booleans.
    pub fn is_logical(self) -> bool {
        matches!(self, BinOp::And | BinOp::Or | BinOp::Imply)
    }

    /// Whether the operator is arithmetic.
    pub fn is_arithmetic(self) -> bool {
        matches!(
            self,
            BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div | BinOp::Rem
        )
    }
}

/// Which quantifier.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantifier {
    /// `forall`: the body holds for every value.
    Forall,
    /// `exists`: the body holds for some value.
    Exists,
}

/// An expression.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Expr {
    /// `true` / `false`.
    Bool(bool),
    /// An exact number.
    Num(Decimal),
    /// A name: variable, constant, parameter, quantified variable, or — in
    /// queries — a dotted name such as `open_door.succeeded`.
    Var(String),
    /// The query keyword `deadlock`.
    Deadlock,
    /// A unary operation.
    Unary {
        /// The operator.
        op: UnOp,
        /// The operand.
        expr: Box<Expr>,
    },
    /// A binary operation.
    Binary {
        /// The operator.
        op: BinOp,
        /// Left operand.
        lhs: Box<Expr>,
        /// Right operand.
        rhs: Box<Expr>,
    },
    /// `expr in lo..=hi` (inclusive) or `expr in lo..hi` (`hi` excluded).
    InRange {
        /// The value tested.
        expr: Box<Expr>,
        /// Lower bound, always included.
        lo: Box<Expr>,
        /// Upper bound.
        hi: Box<Expr>,
        /// Whether `hi` is included.
        inclusive: bool,
    },
    /// `forall (var : lo..=hi) body` / `exists (…)`, over the integers `lo..=hi`.
    Quant {
        /// Which quantifier.
        kind: Quantifier,
        /// The bound variable.
        var: String,
        /// Lowest value (an integer expression over constants).
        lo: Box<Expr>,
        /// Highest value, included.
        hi: Box<Expr>,
        /// The quantified condition.
        body: Box<Expr>,
    },
}

impl Expr {
    /// A name.
    pub fn var(name: impl Into<String>) -> Expr {
        Expr::Var(name.into())
    }

    /// A number literal.
    pub fn num(value: impl Into<Decimal>) -> Expr {
        Expr::Num(value.into())
    }

    /// A boolean literal.
    pub fn bool(value: bool) -> Expr {
        Expr::Bool(value)
    }

    /// A binary operation.
    pub fn binary(op: BinOp, lhs: Expr, rhs: Expr) -> Expr {
        Expr::Binary {
            op,
            lhs: Box::new(lhs),
            rhs: Box::new(rhs),
        }
    }

    /// `self && other`.
    pub fn and(self, other: Expr) -> Expr {
        Expr::binary(BinOp::And, self, other)
    }

    /// `self || other`.
    pub fn or(self, other: Expr) -> Expr {
        Expr::binary(BinOp::Or, self, other)
    }

    /// `self -> other`.
    pub fn imply(self, other: Expr) -> Expr {
        Expr::binary(BinOp::Imply, self, other)
    }

    /// `!self`.
    #[allow(clippy::should_implement_trait)]
    pub fn not(self) -> Expr {
        Expr::Unary {
            op: UnOp::Not,
            expr: Box::new(self),
        }
    }

    /// `self == other`.
    pub fn eq(self, other: Expr) -> Expr {
        Expr::binary(BinOp::Eq, self, other)
    }

    /// The conjunction of all, or `true` when there are none.
    ///
    /// ```
    /// use plp_core::expr::Expr;
    /// assert_eq!(Expr::all([]), Expr::Bool(true));
    /// assert_eq!(Expr::all([Expr::var("a"), Expr::var("b")]).to_string(), "a && b");
    /// ```
    pub fn all(conditions: impl IntoIterator<Item = Expr>) -> Expr {
        conditions
            .into_iter()
            .reduce(Expr::and)
            .unwrap_or(Expr::Bool(true))
    }

    /// The disjunction of all, or `false` when there are none.
    pub fn any(conditions: impl IntoIterator<Item = Expr>) -> Expr {
        conditions
            .into_iter()
            .reduce(Expr::or)
            .unwrap_or(Expr::Bool(false))
    }

    /// Every name the expression reads, in order of first appearance, without
    /// the variables bound by its own quantifiers.
    ///
    /// ```
    /// use plp_core::expr::Expr;
    /// let e: Expr = "forall (i : 0..=2) a + i > b".parse().unwrap();
    /// assert_eq!(e.names(), vec!["a", "b"]);
    /// ```
    pub fn names(&self) -> Vec<&str> {
        let mut out = Vec::new();
        let mut bound = Vec::new();
        self.collect_names(&mut bound, &mut out);
        out
    }

    fn collect_names<'a>(&'a self, bound: &mut Vec<&'a str>, out: &mut Vec<&'a str>) {
        match self {
            Expr::Bool(_) | Expr::Num(_) | Expr::Deadlock => {}
            Expr::Var(n) => {
                if !bound.contains(&n.as_str()) && !out.contains(&n.as_str()) {
                    out.push(n);
                }
            }
            Expr::Unary { expr, .. } => expr.collect_names(bound, out),
            Expr::Binary { lhs, rhs, .. } => {
                lhs.collect_names(bound, out);
                rhs.collect_names(bound, out);
            }
            Expr::InRange { expr, lo, hi, .. } => {
                expr.collect_names(bound, out);
                lo.collect_names(bound, out);
                hi.collect_names(bound, out);
            }
            Expr::Quant {
                var, lo, hi, body, ..
            } => {
                lo.collect_names(bound, out);
                hi.collect_names(bound, out);
                bound.push(var);
                body.collect_names(bound, out);
                bound.pop();
            }
        }
    }

    /// Replaces every free occurrence of the names in `map` (quantified variables
    /// shadow).
    pub fn substitute(&self, map: &dyn Fn(&str) -> Option<Expr>) -> Expr {
        self.substitute_inner(map, &mut Vec::new())
    }

    fn substitute_inner<'a>(
        &'a self,
        map: &dyn Fn(&str) -> Option<Expr>,
        bound: &mut Vec<&'a str>,
    ) -> Expr {
        match self {
            Expr::Var(n) if !bound.contains(&n.as_str()) => map(n).unwrap_or_else(|| self.clone()),
            Expr::Bool(_) | Expr::Num(_) | Expr::Deadlock | Expr::Var(_) => self.clone(),
            Expr::Unary { op, expr } => Expr::Unary {
                op: *op,
                expr: Box::new(expr.substitute_inner(map, bound)),
            },
            Expr::Binary { op, lhs, rhs } => Expr::Binary {
                op: *op,
                lhs: Box::new(lhs.substitute_inner(map, bound)),
                rhs: Box::new(rhs.substitute_inner(map, bound)),
            },
            Expr::InRange {
                expr,
                lo,
                hi,
                inclusive,
            } => Expr::InRange {
                expr: Box::new(expr.substitute_inner(map, bound)),
                lo: Box::new(lo.substitute_inner(map, bound)),
                hi: Box::new(hi.substitute_inner(map, bound)),
                inclusive: *inclusive,
            },
            Expr::Quant {
                kind,
                var,
                lo,
                hi,
                body,
            } => {
                let lo = lo.substitute_inner(map, bound);
                let hi = hi.substitute_inner(map, bound);
                bound.push(var);
                let body = body.substitute_inner(map, bound);
                bound.pop();
                Expr::Quant {
                    kind: *kind,
                    var: var.clone(),
                    lo: Box::new(lo),
                    hi: Box::new(hi),
                    body: Box::new(body),
                }
            }
        }
    }
}

impl From<bool> for Expr {
    fn from(v: bool) -> Self {
        Expr::Bool(v)
    }
}

impl From<i64> for Expr {
    fn from(v: i64) -> Self {
        Expr::Num(Decimal::from_int(v))
    }
}

impl From<i32> for Expr {
    fn from(v: i32) -> Self {
        Expr::Num(Decimal::from(v))
    }
}

impl From<Decimal> for Expr {
    fn from(v: Decimal) -> Self {
        Expr::Num(v)
    }
}

/// An assignment `target = value`.
///
/// ```
/// use plp_core::expr::{Assignment, Expr};
/// let a = Assignment::new("door_open", true);
/// assert_eq!(a.to_string(), "door_open = true");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Assignment {
    /// The variable written.
    pub target: String,
    /// The value written (evaluated in the state before the assignment list).
    pub value: Expr,
}

impl Assignment {
    /// `target = value`.
    pub fn new(target: impl Into<String>, value: impl Into<Expr>) -> Assignment {
        Assignment {
            target: target.into(),
            value: value.into(),
        }
    }
}

/// A side effect: an assignment, an effect that applies only when a condition
/// holds, or one repeated over a finite domain.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Effect {
    /// `x = e`.
    Assign(Assignment),
    /// `if (cond) { effects }`: the effects apply when `cond` holds at that moment.
    When {
        /// The condition.
        condition: Expr,
        /// The effects applied when it holds.
        effects: Vec<Effect>,
    },
    /// `forall (i : lo..=hi) { effects }`, expanded over the integers `lo..=hi`
    /// (the effects name `i` in their targets' indices or values).
    Forall {
        /// The bound variable.
        var: String,
        /// Lowest value.
        lo: Expr,
        /// Highest value, included.
        hi: Expr,
        /// The effects repeated for each value.
        effects: Vec<Effect>,
    },
}

impl From<Assignment> for Effect {
    fn from(a: Assignment) -> Self {
        Effect::Assign(a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_skip_bound_variables() {
        let e = Expr::Quant {
            kind: Quantifier::Exists,
            var: "i".into(),
            lo: Box::new(Expr::num(0)),
            hi: Box::new(Expr::var("n")),
            body: Box::new(Expr::var("i").eq(Expr::var("x"))),
        };
        assert_eq!(e.names(), vec!["n", "x"]);
    }

    #[test]
    fn substitute_respects_shadowing() {
        let e = Expr::var("i").and(Expr::Quant {
            kind: Quantifier::Forall,
            var: "i".into(),
            lo: Box::new(Expr::num(0)),
            hi: Box::new(Expr::num(1)),
            body: Box::new(Expr::var("i").eq(Expr::num(0))),
        });
        let s = e.substitute(&|n| (n == "i").then_some(Expr::Bool(true)));
        let Expr::Binary { lhs, rhs, .. } = s else {
            panic!("shape changed")
        };
        assert_eq!(*lhs, Expr::Bool(true));
        assert!(matches!(*rhs, Expr::Quant { .. }));
        assert_eq!(rhs.names(), Vec::<&str>::new());
    }
}
