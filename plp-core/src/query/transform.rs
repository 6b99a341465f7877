//! Rewriting queries: scaling time bounds to clock ticks, mapping predicates
//! (the exporter renames model names to automaton names), and lowering range
//! tests that UPPAAL's syntax lacks.

use std::convert::Infallible;

use super::{Bound, Query, SimulateFilter, SmcBounds, SymbolicQuery};
use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic};
use crate::expr::{BinOp, Expr};

impl Query {
    /// A copy with every time bound (`<=T` and `x<=C`) multiplied by `scale`,
    /// the system's ticks per time unit. Step bounds, run counts, θ and the
    /// predicates are unchanged.
    ///
    /// Clock bounds are scaled too: every clock of an exported model counts
    /// ticks.
    ///
    /// # Errors
    /// [`Code::InvalidQueryBound`] when `scale` is 0, or when a bound is not a
    /// whole number of ticks after scaling (the exporter writes integers).
    ///
    /// ```
    /// use plp_core::query::Query;
    /// let q: Query = "E[<=0.5; 10](max: x)".parse().unwrap();
    /// assert_eq!(q.scaled_time(4).unwrap().to_string(), "E[<=2; 10](max: x)");
    /// let err = q.scaled_time(3).unwrap_err();
    /// assert!(err.message.contains("1.5"), "{}", err.message);
    /// ```
    pub fn scaled_time(&self, scale: u64) -> Result<Query, Diagnostic> {
        if scale == 0 {
            return Err(Diagnostic::error(
                Code::InvalidQueryBound,
                "the time scale must be at least 1 tick per time unit",
            ));
        }
        let factor = Decimal::new(i128::from(scale), 0).ok_or_else(|| {
            Diagnostic::error(Code::InvalidQueryBound, "the time scale is too large")
        })?;
        let scale_one = |t: Decimal| -> Result<Decimal, Diagnostic> {
            match t.checked_mul(factor) {
                Some(v) if v.is_integer() => Ok(v),
                Some(v) => Err(Diagnostic::error(
                    Code::InvalidQueryBound,
                    format!(
                        "the bound {t} is {v} ticks at {scale} ticks per time unit, not a whole number"
                    ),
                )
                .with_help("write bounds that are whole multiples of the model's time resolution")),
                None => Err(Diagnostic::error(
                    Code::InvalidQueryBound,
                    format!("the bound {t} overflows at {scale} ticks per time unit"),
                )),
            }
        };
        let scale_bounds = |b: &SmcBounds| -> Result<SmcBounds, Diagnostic> {
            let bound = match &b.bound {
                Bound::Time(t) => Bound::Time(scale_one(*t)?),
                Bound::Clock { clock, limit } => Bound::Clock {
                    clock: clock.clone(),
                    limit: scale_one(*limit)?,
                },
                Bound::Steps(k) => Bound::Steps(*k),
            };
            Ok(SmcBounds {
                bound,
                runs: b.runs,
            })
        };
        let mut q = self.clone();
        match &mut q {
            Query::Symbolic(_) => {}
            Query::Probability(p) => p.bounds = scale_bounds(&p.bounds)?,
            Query::Hypothesis(h) => {
                h.probability.bounds = scale_bounds(&h.probability.bounds)?;
            }
            Query::Comparison(c) => {
                c.left.bounds = scale_bounds(&c.left.bounds)?;
                c.right.bounds = scale_bounds(&c.right.bounds)?;
            }
            Query::Expectation(e) => e.bounds = scale_bounds(&e.bounds)?,
            Query::Simulate(s) => s.bounds = scale_bounds(&s.bounds)?,
        }
        Ok(q)
    }

    /// A copy with every predicate and expression replaced by `f` of it, in
    /// the order of [`Query::predicates`]; the first error stops.
    ///
    /// ```
    /// use plp_core::query::Query;
    /// use plp_core::expr::Expr;
    /// let q: Query = "E<> open_door.succeeded".parse().unwrap();
    /// let renamed = q
    ///     .try_map_predicates(|e| -> Result<Expr, String> {
    ///         Ok(e.substitute(&|n| (n == "open_door.succeeded").then(|| Expr::var("succeeded_open_door"))))
    ///     })
    ///     .unwrap();
    /// assert_eq!(renamed.to_string(), "E<> succeeded_open_door");
    /// ```
    ///
    /// # Errors
    /// The first error `f` returns.
    pub fn try_map_predicates<E>(
        &self,
        mut f: impl FnMut(&Expr) -> Result<Expr, E>,
    ) -> Result<Query, E> {
        let mut q = self.clone();
        match &mut q {
            Query::Symbolic(s) => match s {
                SymbolicQuery::Possibly(p)
                | SymbolicQuery::Invariantly(p)
                | SymbolicQuery::Potentially(p)
                | SymbolicQuery::Eventually(p) => *p = f(p)?,
                SymbolicQuery::LeadsTo { from, to } => {
                    *from = f(from)?;
                    *to = f(to)?;
                }
            },
            Query::Probability(p) => map_path(&mut p.path, &mut f)?,
            Query::Hypothesis(h) => map_path(&mut h.probability.path, &mut f)?,
            Query::Comparison(c) => {
                map_path(&mut c.left.path, &mut f)?;
                map_path(&mut c.right.path, &mut f)?;
            }
            Query::Expectation(e) => e.expr = f(&e.expr)?,
            Query::Simulate(s) => {
                for e in &mut s.exprs {
                    *e = f(e)?;
                }
                if let Some(SimulateFilter { predicate, .. }) = &mut s.filter {
                    *predicate = f(predicate)?;
                }
            }
        }
        Ok(q)
    }

    /// A copy with every predicate and expression replaced by `f` of it.
    pub fn map_predicates(&self, mut f: impl FnMut(&Expr) -> Expr) -> Query {
        match self.try_map_predicates(|e| Ok::<Expr, Infallible>(f(e))) {
            Ok(q) => q,
            Err(never) => match never {},
        }
    }

    /// A copy whose range tests `x in lo..=hi` / `x in lo..hi` are rewritten
    /// as comparisons (`lo <= x && x <= hi`), since UPPAAL has no `in`. Call it
    /// before printing a query for UPPAAL when its predicates may hold ranges.
    ///
    /// ```
    /// use plp_core::query::Query;
    /// let q: Query = "A[] battery in 0..=100".parse().unwrap();
    /// assert_eq!(q.lower_ranges().to_string(), "A[] 0 <= battery && battery <= 100");
    /// ```
    pub fn lower_ranges(&self) -> Query {
        self.map_predicates(lower_expr)
    }
}

fn map_path<E>(
    path: &mut super::PathFormula,
    f: &mut impl FnMut(&Expr) -> Result<Expr, E>,
) -> Result<(), E> {
    match path {
        super::PathFormula::Eventually(p) | super::PathFormula::Always(p) => *p = f(p)?,
    }
    Ok(())
}

fn lower_expr(e: &Expr) -> Expr {
    match e {
        Expr::Bool(_) | Expr::Num(_) | Expr::Var(_) | Expr::Deadlock => e.clone(),
        Expr::Unary { op, expr } => Expr::Unary {
            op: *op,
            expr: Box::new(lower_expr(expr)),
        },
        Expr::Binary { op, lhs, rhs } => Expr::binary(*op, lower_expr(lhs), lower_expr(rhs)),
        Expr::InRange {
            expr,
            lo,
            hi,
            inclusive,
        } => {
            let x = lower_expr(expr);
            let upper = if *inclusive { BinOp::Le } else { BinOp::Lt };
            Expr::binary(BinOp::Le, lower_expr(lo), x.clone()).and(Expr::binary(
                upper,
                x,
                lower_expr(hi),
            ))
        }
        Expr::Quant {
            kind,
            var,
            lo,
            hi,
            body,
        } => Expr::Quant {
            kind: *kind,
            var: var.clone(),
            lo: Box::new(lower_expr(lo)),
            hi: Box::new(lower_expr(hi)),
            body: Box::new(lower_expr(body)),
        },
    }
}
