//! Printing queries as one line of UPPAAL syntax, the text the exporter writes
//! into `<formula>`: `parse_query(&q.to_string()) == Ok(q)` for every query.
//!
//! Predicates are printed with the fewest parentheses, like [`Expr`]'s own
//! printer, but with UPPAAL's spellings where the two differ: implication is
//! `imply` (UPPAAL has no `->` operator) and a quantifier domain is
//! `int[lo,hi]`. Both spellings are accepted by the parser. θ always carries a
//! decimal point (`1.0`), because UPPAAL's grammar wants a floating literal.

use std::fmt;

use super::{
    Bound, ComparisonQuery, ExpectationQuery, HypothesisQuery, PathFormula, ProbabilityQuery,
    Query, SimulateFilter, SimulateQuery, SmcBounds, SymbolicQuery,
};
use crate::decimal::Decimal;
use crate::expr::parse::{BP_IN, binding_power};
use crate::expr::{BinOp, Expr, Quantifier, UnOp};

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

/// An expression printed in UPPAAL's spelling.
pub(crate) struct Uppaal<'a>(pub(crate) &'a Expr);

/// `e` printed in UPPAAL's spelling, in parentheses when its precedence is below `min`.
struct Operand<'a> {
    expr: &'a Expr,
    parens: bool,
}

impl fmt::Display for Operand<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.parens {
            write!(f, "({})", Uppaal(self.expr))
        } else {
            write!(f, "{}", Uppaal(self.expr))
        }
    }
}

fn at_least(e: &Expr, min: u8) -> Operand<'_> {
    Operand {
        expr: e,
        parens: precedence(e) < min,
    }
}

impl fmt::Display for Uppaal<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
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
                let sym = if *op == BinOp::Imply {
                    "imply"
                } else {
                    op.symbol()
                };
                write!(
                    f,
                    "{} {sym} {}",
                    at_least(lhs, lhs_min),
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
                    "{kw} ({var} : int[{},{}]) {}",
                    Uppaal(lo),
                    Uppaal(hi),
                    Uppaal(body)
                )
            }
        }
    }
}

/// θ with a decimal point: `1.0`, `0.9`.
pub(crate) struct Threshold(pub(crate) Decimal);

impl fmt::Display for Threshold {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_integer() {
            write!(f, "{}.0", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Bound::Time(t) => write!(f, "<={t}"),
            Bound::Clock { clock, limit } => write!(f, "{clock}<={limit}"),
            Bound::Steps(k) => write!(f, "#<={k}"),
        }
    }
}

impl fmt::Display for SmcBounds {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.runs {
            Some(n) => write!(f, "[{}; {n}]", self.bound),
            None => write!(f, "[{}]", self.bound),
        }
    }
}

impl fmt::Display for PathFormula {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PathFormula::Eventually(p) => write!(f, "<> {}", Uppaal(p)),
            PathFormula::Always(p) => write!(f, "[] {}", Uppaal(p)),
        }
    }
}

impl fmt::Display for ProbabilityQuery {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Pr{}({})", self.bounds, self.path)
    }
}

impl fmt::Display for HypothesisQuery {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} {} {}",
            self.probability,
            self.relation.symbol(),
            Threshold(self.threshold)
        )
    }
}

impl fmt::Display for ComparisonQuery {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {} {}", self.left, self.relation.symbol(), self.right)
    }
}

impl fmt::Display for ExpectationQuery {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "E{}({}: {})",
            self.bounds,
            self.aggregate.keyword(),
            Uppaal(&self.expr)
        )
    }
}

impl fmt::Display for SimulateQuery {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "simulate {} {{", self.bounds)?;
        for (i, e) in self.exprs.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{}", Uppaal(e))?;
        }
        f.write_str("}")?;
        match &self.filter {
            Some(SimulateFilter {
                limit: Some(k),
                predicate,
            }) => write!(f, " : {k} : {}", Uppaal(predicate)),
            Some(SimulateFilter {
                limit: None,
                predicate,
            }) => write!(f, " : {}", Uppaal(predicate)),
            None => Ok(()),
        }
    }
}

impl fmt::Display for SymbolicQuery {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SymbolicQuery::Possibly(p) => write!(f, "E<> {}", Uppaal(p)),
            SymbolicQuery::Invariantly(p) => write!(f, "A[] {}", Uppaal(p)),
            SymbolicQuery::Potentially(p) => write!(f, "E[] {}", Uppaal(p)),
            SymbolicQuery::Eventually(p) => write!(f, "A<> {}", Uppaal(p)),
            SymbolicQuery::LeadsTo { from, to } => {
                write!(f, "{} --> {}", Uppaal(from), Uppaal(to))
            }
        }
    }
}

/// One line of UPPAAL query syntax.
///
/// ```
/// use plp_core::query::Query;
/// let q: Query = "simulate[<=10;5]{x,y}:2:a->b".parse().unwrap();
/// assert_eq!(q.to_string(), "simulate [<=10; 5] {x, y} : 2 : a imply b");
/// ```
impl fmt::Display for Query {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Query::Symbolic(q) => write!(f, "{q}"),
            Query::Probability(q) => write!(f, "{q}"),
            Query::Hypothesis(q) => write!(f, "{q}"),
            Query::Comparison(q) => write!(f, "{q}"),
            Query::Expectation(q) => write!(f, "{q}"),
            Query::Simulate(q) => write!(f, "{q}"),
        }
    }
}
