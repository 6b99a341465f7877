//! Queries: the UPPAAL-style questions asked of a system, answered by the
//! engines of `plp-verify` and written into the `<queries>` of exported models.
//!
//! One [`Query`] type serves every consumer: it is parsed from UPPAAL syntax
//! ([`parse_query`], [`str::parse`], [`parse_queries`] for a `.q` file) or built
//! in Rust, printed back as one line of UPPAAL syntax by [`Display`](std::fmt::Display)
//! (`parse_query(&q.to_string()) == Ok(q)` always holds), and its state
//! predicates are ordinary [`Expr`]essions, parsed by the very parser used for
//! conditions, so a query and a precondition share one syntax.
//!
//! # Query forms
//!
//! `p`, `q` are state predicates, `e` an expression, `T` a time in the user's
//! time units, `C` a bound on a clock, `K` a number of discrete transitions,
//! `N` a number of runs, `θ` a probability literal in \[0,1\].
//!
//! | query | kind ([`Query::kind_name`]) | meaning |
//! |---|---|---|
//! | `E<> p` | `E<>` | some reachable state satisfies p (possibly); `p` may use `deadlock` |
//! | `A[] p` | `A[]` | every reachable state satisfies p (invariantly); `A[] !deadlock` is deadlock freedom |
//! | `E[] p` | `E[]` | some maximal path stays in p forever (potentially always) |
//! | `A<> p` | `A<>` | every path eventually reaches p (inevitably) |
//! | `p --> q` | `-->` | leads-to: whenever p holds, q eventually holds (`A[] (p imply A<> q)`) |
//! | `Pr[<=T](<> p)` | `probability` | estimate the probability that p holds within T time units |
//! | `Pr[<=T]([] p)` | `probability` | estimate the probability that p holds throughout the first T time units |
//! | `Pr[x<=C](<> p)` | `probability` | as above, with the run bounded by the clock `x` reaching C |
//! | `Pr[#<=K](<> p)` | `probability` | as above, with the run bounded by K discrete transitions |
//! | `Pr[<=T; N](<> p)` | `probability` | estimate from exactly N runs instead of sequentially |
//! | `Pr[<=T](<> p) >= θ` | `hypothesis` | test whether the probability is at least θ (Wald's SPRT) |
//! | `Pr[<=T](<> p) <= θ` | `hypothesis` | test whether the probability is at most θ |
//! | `Pr[<=T](<> p) >= Pr[<=T](<> q)` | `comparison` | test whether one probability is at least the other, without estimating them |
//! | `E[<=T; N](max: e)` | `expectation` | mean over N runs of the largest value e takes in a run |
//! | `E[<=T; N](min: e)` | `expectation` | mean over N runs of the smallest value e takes in a run |
//! | `simulate [<=T; N] {e1, e2}` | `simulate` | N runs (1 when `; N` is left out), recording the trajectories of e1, e2 |
//! | `simulate [<=T; N] {e1} : p` | `simulate` | keep only the runs that satisfy p (and estimate how likely that is) |
//! | `simulate [<=T; N] {e1} : k : p` | `simulate` | keep at most k of the runs that satisfy p |
//!
//! The first five are **symbolic** ([`Query::is_symbolic`]): answered exactly
//! by zone-based model checking. The others are **statistical**
//! ([`Query::is_statistical`]): answered by simulating runs. `deadlock` may
//! appear only inside `E<>` and `A[]` (as in UPPAAL); anywhere else it is
//! [`Code::MisplacedDeadlock`].
//!
//! Whitespace is free (`Pr [ <= 100 ] ( <> p )` is fine). θ may be written
//! `1` or `1.0`; the printer always writes it with a decimal point (`1.0`),
//! because UPPAAL rejects an integer θ. Bounds must be literals: time and
//! clock bounds non-negative, K a non-negative integer, N and k positive
//! integers ([`Code::InvalidQueryBound`]).
//!
//! # Statistical parameters
//!
//! A query does not carry the statistical parameters; the engines take them
//! as options and, unless told otherwise, use UPPAAL's defaults:
//!
//! | parameter | meaning | default |
//! |---|---|---|
//! | ε | half-width of the estimation interval, p ± ε | 0.05 |
//! | α | 1 − confidence of intervals; Type-I error of tests | 0.05 |
//! | β | Type-II error of hypothesis tests and comparisons | 0.05 |
//! | δ | indifference region θ ± δ of hypothesis tests | 0.01 |
//! | u0, u1 | indifference region of the ratio in comparisons | 0.9, 1.1 |
//!
//! Estimation without `; N` runs until the Clopper–Pearson interval at
//! confidence 1 − α is within ±ε of the estimate; with `; N` it runs exactly
//! N times. Expectations use a Student-t interval at 1 − α; always give N.
//!
//! # Names in predicates
//!
//! Predicates use the names of the model, never the generated automata names:
//!
//! | name | true when / value |
//! |---|---|
//! | `door_open`, `battery` | the value of a declared variable or constant |
//! | `open_door.succeeded` | the PLP `open_door` has ended in success |
//! | `open_door.failed` | the PLP `open_door` has ended in failure (any failure mode) |
//! | `open_door.running` | the PLP `open_door` is running now |
//! | `cross.done` | the control node `cross` has finished |
//! | `door_script.done` | the control graph `door_script` has finished |
//! | `open_door.trap_failure_gripper_slip` | raw location test `automaton.location` on the PTA network |
//!
//! Dotted names are single names to the parser (`Expr::Var("open_door.succeeded")`);
//! translation decides what each one means in the PTA network, and the
//! exporter rewrites them with [`Query::map_predicates`].
//!
//! Parsing does not know the model; [`Query::check_names`] checks the names
//! against it and suggests the nearest known one for a misspelling
//! ([`Code::UnknownQueryName`]).
//!
//! # Printing
//!
//! `Display` writes one line of UPPAAL syntax, the text of `<formula>`:
//! canonical spacing (`Pr[<=100; 50](<> p) >= 0.9`), the fewest parentheses,
//! implication as `imply` and quantifier domains as `int[lo,hi]` (UPPAAL's
//! spellings; the parser accepts both these and `->` / `lo..=hi`). UPPAAL has
//! no `in` range test: [`Query::lower_ranges`] rewrites those as comparisons.
//!
//! # Time
//!
//! Bounds are written in user time units. The exported model counts integer
//! clock ticks, so the exporter calls [`Query::scaled_time`] with the system's
//! ticks per time unit, which fails when a bound would not be a whole number
//! of ticks.
//!
//! ```
//! use plp_core::query::{parse_query, Query};
//! let q = parse_query("Pr[<=2.5](<> door_crossed) >= 1").unwrap();
//! assert_eq!(q.kind_name(), "hypothesis");
//! assert_eq!(q.to_string(), "Pr[<=2.5](<> door_crossed) >= 1.0");
//! assert_eq!(q.scaled_time(10).unwrap().to_string(), "Pr[<=25](<> door_crossed) >= 1.0");
//! assert!(q.scaled_time(1).is_err());
//! ```

use serde::{Deserialize, Serialize};

use crate::decimal::Decimal;
#[cfg(doc)]
use crate::diagnostic::Code;
use crate::expr::Expr;

mod file;
mod names;
mod parse;
mod print;
#[cfg(test)]
mod tests;
mod transform;

pub use file::{QUERY_FILE, QueryEntry, parse_queries};
pub use parse::parse_query;

/// A query: symbolic (exhaustive) or statistical.
///
/// ```
/// use plp_core::query::{Query, SymbolicQuery};
/// use plp_core::expr::Expr;
/// let q: Query = "A[] !deadlock".parse().unwrap();
/// assert_eq!(q, Query::Symbolic(SymbolicQuery::Invariantly(Expr::Deadlock.not())));
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Query {
    /// `E<> p`, `A[] p`, `E[] p`, `A<> p`, `p --> q`.
    Symbolic(SymbolicQuery),
    /// `Pr[bound](<> p)` / `Pr[bound]([] p)`: estimate a probability.
    Probability(ProbabilityQuery),
    /// `Pr[bound](…) >= θ` / `<= θ`: test a probability against a threshold.
    Hypothesis(HypothesisQuery),
    /// `Pr[bound](…) >= Pr[bound](…)`: compare two probabilities.
    Comparison(ComparisonQuery),
    /// `E[bound; N](max: e)` / `(min: e)`: the expected extreme value of `e`.
    Expectation(ExpectationQuery),
    /// `simulate [bound; N] {e1, e2} : k : p`: record trajectories.
    Simulate(SimulateQuery),
}

/// A symbolic query, answered exhaustively by zone-based model checking.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SymbolicQuery {
    /// `E<> p`: some reachable state satisfies p.
    Possibly(Expr),
    /// `A[] p`: every reachable state satisfies p.
    Invariantly(Expr),
    /// `E[] p`: some maximal path stays in p forever.
    Potentially(Expr),
    /// `A<> p`: every path eventually reaches p.
    Eventually(Expr),
    /// `from --> to`: every state satisfying `from` is always followed by one
    /// satisfying `to`.
    LeadsTo {
        /// The trigger p.
        from: Expr,
        /// The response q.
        to: Expr,
    },
}

/// What bounds each simulated run.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    /// `<=T`: global time, in user time units (non-negative).
    Time(Decimal),
    /// `x<=C`: until the clock `clock` reaches `limit` (in user time units).
    Clock {
        /// The clock's name.
        clock: String,
        /// Its bound (non-negative).
        limit: Decimal,
    },
    /// `#<=K`: at most K discrete transitions.
    Steps(u64),
}

impl Bound {
    /// `<=t`.
    ///
    /// ```
    /// use plp_core::query::Bound;
    /// assert_eq!(Bound::time(100).to_string(), "<=100");
    /// ```
    pub fn time(t: impl Into<Decimal>) -> Bound {
        Bound::Time(t.into())
    }

    /// `#<=k`.
    pub fn steps(k: u64) -> Bound {
        Bound::Steps(k)
    }

    /// `clock<=limit`.
    pub fn clock(clock: impl Into<String>, limit: impl Into<Decimal>) -> Bound {
        Bound::Clock {
            clock: clock.into(),
            limit: limit.into(),
        }
    }
}

/// The bracket of a statistical query: `[bound]` or `[bound; N]`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct SmcBounds {
    /// What bounds each run.
    pub bound: Bound,
    /// A fixed number of runs (at least 1), or `None` to let the engine choose
    /// (sequential estimation; one run for `simulate`).
    pub runs: Option<u64>,
}

impl SmcBounds {
    /// `[bound]`.
    pub fn new(bound: Bound) -> SmcBounds {
        SmcBounds { bound, runs: None }
    }

    /// `[bound; runs]`.
    ///
    /// ```
    /// use plp_core::query::{Bound, SmcBounds};
    /// assert_eq!(SmcBounds::new(Bound::time(10)).with_runs(5).to_string(), "[<=10; 5]");
    /// ```
    pub fn with_runs(mut self, runs: u64) -> SmcBounds {
        self.runs = Some(runs);
        self
    }
}

impl From<Bound> for SmcBounds {
    fn from(bound: Bound) -> Self {
        SmcBounds::new(bound)
    }
}

/// The run property inside `Pr[…](…)`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PathFormula {
    /// `<> p`: p holds at some point of the run.
    Eventually(Expr),
    /// `[] p`: p holds at every point of the run.
    Always(Expr),
}

impl PathFormula {
    /// The state predicate.
    pub fn predicate(&self) -> &Expr {
        match self {
            PathFormula::Eventually(p) | PathFormula::Always(p) => p,
        }
    }
}

/// `Pr[bounds](path)`: the probability that a bounded run satisfies `path`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ProbabilityQuery {
    /// The bracket.
    pub bounds: SmcBounds,
    /// The run property.
    pub path: PathFormula,
}

impl ProbabilityQuery {
    /// `Pr[bounds](<> p)`.
    ///
    /// ```
    /// use plp_core::query::{Bound, ProbabilityQuery};
    /// use plp_core::expr::Expr;
    /// let q = ProbabilityQuery::eventually(Bound::time(100), Expr::var("door_crossed"));
    /// assert_eq!(q.to_string(), "Pr[<=100](<> door_crossed)");
    /// assert_eq!(q.at_least("0.9".parse().unwrap()).to_string(), "Pr[<=100](<> door_crossed) >= 0.9");
    /// ```
    pub fn eventually(bounds: impl Into<SmcBounds>, p: impl Into<Expr>) -> ProbabilityQuery {
        ProbabilityQuery {
            bounds: bounds.into(),
            path: PathFormula::Eventually(p.into()),
        }
    }

    /// `Pr[bounds]([] p)`.
    pub fn always(bounds: impl Into<SmcBounds>, p: impl Into<Expr>) -> ProbabilityQuery {
        ProbabilityQuery {
            bounds: bounds.into(),
            path: PathFormula::Always(p.into()),
        }
    }

    /// The hypothesis `self >= threshold`.
    pub fn at_least(self, threshold: Decimal) -> Query {
        Query::Hypothesis(HypothesisQuery {
            probability: self,
            relation: Relation::AtLeast,
            threshold,
        })
    }

    /// The hypothesis `self <= threshold`.
    pub fn at_most(self, threshold: Decimal) -> Query {
        Query::Hypothesis(HypothesisQuery {
            probability: self,
            relation: Relation::AtMost,
            threshold,
        })
    }
}

/// `>=` or `<=` between a probability and a threshold or another probability.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Relation {
    /// `>=`
    AtLeast,
    /// `<=`
    AtMost,
}

impl Relation {
    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            Relation::AtLeast => ">=",
            Relation::AtMost => "<=",
        }
    }
}

/// `Pr[…](…) >= θ` or `<= θ`: a sequential hypothesis test.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct HypothesisQuery {
    /// The probability tested.
    pub probability: ProbabilityQuery,
    /// `>=` or `<=`.
    pub relation: Relation,
    /// θ, in \[0,1\].
    pub threshold: Decimal,
}

/// `Pr[…](…) >= Pr[…](…)` (or `<=`): which of two probabilities is larger.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ComparisonQuery {
    /// The left probability.
    pub left: ProbabilityQuery,
    /// `>=` or `<=`.
    pub relation: Relation,
    /// The right probability.
    pub right: ProbabilityQuery,
}

/// `max` or `min` in an expectation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Aggregate {
    /// The largest value of the expression in a run.
    Max,
    /// The smallest value of the expression in a run.
    Min,
}

impl Aggregate {
    /// The keyword as written.
    pub fn keyword(self) -> &'static str {
        match self {
            Aggregate::Max => "max",
            Aggregate::Min => "min",
        }
    }
}

/// `E[bounds](max: e)`: the mean over runs of the per-run maximum (or minimum) of `e`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ExpectationQuery {
    /// The bracket; give `runs` (UPPAAL's docs always do).
    pub bounds: SmcBounds,
    /// `max` or `min`.
    pub aggregate: Aggregate,
    /// The expression observed.
    pub expr: Expr,
}

/// The optional filter of a simulation: `: p` or `: k : p`.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct SimulateFilter {
    /// Keep at most this many satisfying runs (at least 1), or all.
    pub limit: Option<u64>,
    /// The run property kept (a state predicate reached during the run).
    pub predicate: Expr,
}

/// `simulate [bounds] {e1, e2, …}` with an optional filter.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct SimulateQuery {
    /// The bracket; `runs` defaults to 1.
    pub bounds: SmcBounds,
    /// The expressions recorded (at least one).
    pub exprs: Vec<Expr>,
    /// Which runs to keep.
    pub filter: Option<SimulateFilter>,
}

impl From<SymbolicQuery> for Query {
    fn from(q: SymbolicQuery) -> Self {
        Query::Symbolic(q)
    }
}
impl From<ProbabilityQuery> for Query {
    fn from(q: ProbabilityQuery) -> Self {
        Query::Probability(q)
    }
}
impl From<HypothesisQuery> for Query {
    fn from(q: HypothesisQuery) -> Self {
        Query::Hypothesis(q)
    }
}
impl From<ComparisonQuery> for Query {
    fn from(q: ComparisonQuery) -> Self {
        Query::Comparison(q)
    }
}
impl From<ExpectationQuery> for Query {
    fn from(q: ExpectationQuery) -> Self {
        Query::Expectation(q)
    }
}
impl From<SimulateQuery> for Query {
    fn from(q: SimulateQuery) -> Self {
        Query::Simulate(q)
    }
}

impl Query {
    /// `E<> p`.
    ///
    /// ```
    /// use plp_core::query::Query;
    /// use plp_core::expr::Expr;
    /// assert_eq!(Query::possibly(Expr::var("door_script.done")).to_string(), "E<> door_script.done");
    /// ```
    pub fn possibly(p: impl Into<Expr>) -> Query {
        Query::Symbolic(SymbolicQuery::Possibly(p.into()))
    }

    /// `A[] p`.
    pub fn invariantly(p: impl Into<Expr>) -> Query {
        Query::Symbolic(SymbolicQuery::Invariantly(p.into()))
    }

    /// `E[] p`.
    pub fn potentially(p: impl Into<Expr>) -> Query {
        Query::Symbolic(SymbolicQuery::Potentially(p.into()))
    }

    /// `A<> p`.
    pub fn eventually(p: impl Into<Expr>) -> Query {
        Query::Symbolic(SymbolicQuery::Eventually(p.into()))
    }

    /// `p --> q`.
    pub fn leads_to(p: impl Into<Expr>, q: impl Into<Expr>) -> Query {
        Query::Symbolic(SymbolicQuery::LeadsTo {
            from: p.into(),
            to: q.into(),
        })
    }

    /// Whether the query is answered by exhaustive (zone-based) model checking.
    ///
    /// ```
    /// use plp_core::query::Query;
    /// let q: Query = "a --> b".parse().unwrap();
    /// assert!(q.is_symbolic() && !q.is_statistical());
    /// ```
    pub fn is_symbolic(&self) -> bool {
        matches!(self, Query::Symbolic(_))
    }

    /// Whether the query is answered by simulation (statistical model checking).
    pub fn is_statistical(&self) -> bool {
        !self.is_symbolic()
    }

    /// A short name of the query's form, for reports: `E<>`, `A[]`, `E[]`,
    /// `A<>`, `-->`, `probability`, `hypothesis`, `comparison`,
    /// `expectation` or `simulate`.
    ///
    /// ```
    /// use plp_core::query::Query;
    /// let q: Query = "E[<=10; 100](max: battery)".parse().unwrap();
    /// assert_eq!(q.kind_name(), "expectation");
    /// ```
    pub fn kind_name(&self) -> &'static str {
        match self {
            Query::Symbolic(SymbolicQuery::Possibly(_)) => "E<>",
            Query::Symbolic(SymbolicQuery::Invariantly(_)) => "A[]",
            Query::Symbolic(SymbolicQuery::Potentially(_)) => "E[]",
            Query::Symbolic(SymbolicQuery::Eventually(_)) => "A<>",
            Query::Symbolic(SymbolicQuery::LeadsTo { .. }) => "-->",
            Query::Probability(_) => "probability",
            Query::Hypothesis(_) => "hypothesis",
            Query::Comparison(_) => "comparison",
            Query::Expectation(_) => "expectation",
            Query::Simulate(_) => "simulate",
        }
    }

    /// The brackets of a statistical query, in order of appearance (two for a
    /// comparison, none for a symbolic query).
    pub fn bounds(&self) -> Vec<&SmcBounds> {
        match self {
            Query::Symbolic(_) => Vec::new(),
            Query::Probability(p) => vec![&p.bounds],
            Query::Hypothesis(h) => vec![&h.probability.bounds],
            Query::Comparison(c) => vec![&c.left.bounds, &c.right.bounds],
            Query::Expectation(e) => vec![&e.bounds],
            Query::Simulate(s) => vec![&s.bounds],
        }
    }

    /// Every state predicate and expression of the query, in order of
    /// appearance.
    ///
    /// ```
    /// use plp_core::query::Query;
    /// let q: Query = "simulate [<=10; 3] {x, y + 1} : 2 : done".parse().unwrap();
    /// let shown: Vec<String> = q.predicates().iter().map(|e| e.to_string()).collect();
    /// assert_eq!(shown, ["x", "y + 1", "done"]);
    /// ```
    pub fn predicates(&self) -> Vec<&Expr> {
        match self {
            Query::Symbolic(s) => match s {
                SymbolicQuery::Possibly(p)
                | SymbolicQuery::Invariantly(p)
                | SymbolicQuery::Potentially(p)
                | SymbolicQuery::Eventually(p) => vec![p],
                SymbolicQuery::LeadsTo { from, to } => vec![from, to],
            },
            Query::Probability(p) => vec![p.path.predicate()],
            Query::Hypothesis(h) => vec![h.probability.path.predicate()],
            Query::Comparison(c) => vec![c.left.path.predicate(), c.right.path.predicate()],
            Query::Expectation(e) => vec![&e.expr],
            Query::Simulate(s) => {
                let mut out: Vec<&Expr> = s.exprs.iter().collect();
                if let Some(f) = &s.filter {
                    out.push(&f.predicate);
                }
                out
            }
        }
    }

    /// Every name the query reads — clocks of `[x<=C]` bounds and the free
    /// names of its predicates — in order of first appearance.
    ///
    /// ```
    /// use plp_core::query::Query;
    /// let q: Query = "Pr[t<=5](<> a && b) >= Pr[<=5](<> a)".parse().unwrap();
    /// assert_eq!(q.names(), vec!["t", "a", "b"]);
    /// ```
    pub fn names(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for part in self.parts() {
            let found = match part {
                Part::Clock(c) => vec![c],
                Part::Expr(e) => e.names(),
            };
            for n in found {
                if !out.contains(&n) {
                    out.push(n);
                }
            }
        }
        out
    }

    /// The clocks of bounds and the predicates, in textual order.
    pub(crate) fn parts(&self) -> Vec<Part<'_>> {
        fn prob<'a>(p: &'a ProbabilityQuery, out: &mut Vec<Part<'a>>) {
            if let Bound::Clock { clock, .. } = &p.bounds.bound {
                out.push(Part::Clock(clock));
            }
            out.push(Part::Expr(p.path.predicate()));
        }
        let mut out = Vec::new();
        match self {
            Query::Probability(p) => prob(p, &mut out),
            Query::Hypothesis(h) => prob(&h.probability, &mut out),
            Query::Comparison(c) => {
                prob(&c.left, &mut out);
                prob(&c.right, &mut out);
            }
            _ => {
                for b in self.bounds() {
                    if let Bound::Clock { clock, .. } = &b.bound {
                        out.push(Part::Clock(clock));
                    }
                }
                out.extend(self.predicates().into_iter().map(Part::Expr));
            }
        }
        out
    }
}

/// A piece of a query that mentions names.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Part<'a> {
    /// The clock of an `[x<=C]` bound.
    Clock(&'a str),
    /// A predicate or expression.
    Expr(&'a Expr),
}

impl std::str::FromStr for Query {
    type Err = crate::diagnostic::Diagnostic;

    /// As [`parse_query`].
    fn from_str(s: &str) -> Result<Query, Self::Err> {
        parse_query(s)
    }
}
