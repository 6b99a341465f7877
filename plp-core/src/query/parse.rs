//! The query parser: UPPAAL query syntax on top of the expression [`Parser`],
//! so that every state predicate inside a query is parsed exactly like a
//! condition of the model.
//!
//! Errors are [`Code::QuerySyntax`] (a malformed query), [`Code::InvalidQueryBound`]
//! (a bound, run count or θ out of range) and [`Code::MisplacedDeadlock`], each
//! pointing at the offending token, with a hint.

use super::{
    Aggregate, Bound, ComparisonQuery, ExpectationQuery, HypothesisQuery, PathFormula,
    ProbabilityQuery, Query, Relation, SimulateFilter, SimulateQuery, SmcBounds, SymbolicQuery,
};
use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic, TextSpan};
use crate::expr::lex::{Tok, Token, tokenize};
use crate::expr::parse::KEYWORDS;
use crate::expr::{Expr, Parser};

/// Parses one query in UPPAAL syntax.
///
/// Whitespace is free; `deadlock` is accepted only inside `E<>` and `A[]`;
/// θ may be an integer literal (`>= 1`) although it prints as `1.0`.
///
/// # Errors
/// A [`Code::QuerySyntax`], [`Code::InvalidQueryBound`],
/// [`Code::MisplacedDeadlock`] or [`Code::InvalidNumber`] diagnostic whose
/// span points at the offending token, with a hint.
///
/// ```
/// use plp_core::query::{parse_query, Bound, Query, Relation};
/// use plp_core::Code;
///
/// let q = parse_query("Pr[<=100](<> door_crossed) >= 0.9").unwrap();
/// let Query::Hypothesis(h) = &q else { panic!("not a hypothesis test") };
/// assert_eq!(h.probability.bounds.bound, Bound::time(100));
/// assert_eq!(h.relation, Relation::AtLeast);
/// assert_eq!(h.threshold.to_string(), "0.9");
/// assert_eq!(q.to_string(), "Pr[<=100](<> door_crossed) >= 0.9");
///
/// let err = parse_query("Pr[<=100](<> door_crossed) >= 1.5").unwrap_err();
/// assert_eq!(err.code, Code::InvalidQueryBound);
/// assert_eq!(err.column(), Some(31));
///
/// let err = parse_query("Pr[<=100] <> door_crossed").unwrap_err();
/// assert_eq!(err.code, Code::QuerySyntax);
/// assert!(err.help.unwrap().contains("Pr[<=100](<> door_crossed)"));
/// ```
pub fn parse_query(text: &str) -> Result<Query, Diagnostic> {
    let mut qp = QueryParser::new(text)?;
    let q = qp.query()?;
    qp.finish()?;
    Ok(q)
}

/// Expression-parser errors inside a query are query syntax errors.
fn recode(mut d: Diagnostic) -> Diagnostic {
    if d.code == Code::ExprSyntax {
        d.code = Code::QuerySyntax;
    }
    d
}

/// Whether `e` mentions `deadlock`.
pub(crate) fn contains_deadlock(e: &Expr) -> bool {
    match e {
        Expr::Deadlock => true,
        Expr::Bool(_) | Expr::Num(_) | Expr::Var(_) => false,
        Expr::Unary { expr, .. } => contains_deadlock(expr),
        Expr::Binary { lhs, rhs, .. } => contains_deadlock(lhs) || contains_deadlock(rhs),
        Expr::InRange { expr, lo, hi, .. } => {
            contains_deadlock(expr) || contains_deadlock(lo) || contains_deadlock(hi)
        }
        Expr::Quant { lo, hi, body, .. } => {
            contains_deadlock(lo) || contains_deadlock(hi) || contains_deadlock(body)
        }
    }
}

const BINARY_SYMBOLS: &[&str] = &[
    "-->", "->", "||", "&&", "==", "!=", "<", "<=", ">", ">=", "+", "-", "*", "/", "%",
];

const SYMBOLIC_FORMS: &str =
    "the symbolic queries are `E<> p`, `A[] p`, `E[] p`, `A<> p` and `p --> q`";

/// The deepest nesting of brackets, prefix operators, implications and
/// quantifiers a query may have. Parsing recurses once per level, and a
/// query is parsed on whatever stack the caller has (2 MiB for a test
/// thread), so the limit is kept well below what overflows it.
const MAX_NESTING: usize = 64;

/// The most tokens a query may have.
const MAX_TOKENS: usize = 4096;

/// The deepest expression tree a query may hold (a long flat chain `a && b
/// && …` is parsed without recursion but is deep as a tree, and printing,
/// comparing and dropping it recurse).
const MAX_DEPTH: usize = 512;

/// The depth of an expression tree, giving up (returning `limit + 1`) past `limit`.
fn depth(e: &Expr, limit: usize) -> usize {
    if limit == 0 {
        return 1;
    }
    1 + match e {
        Expr::Bool(_) | Expr::Num(_) | Expr::Var(_) | Expr::Deadlock => 0,
        Expr::Unary { expr, .. } => depth(expr, limit - 1),
        Expr::Binary { lhs, rhs, .. } => depth(lhs, limit - 1).max(depth(rhs, limit - 1)),
        Expr::InRange { expr, lo, hi, .. } => depth(expr, limit - 1)
            .max(depth(lo, limit - 1))
            .max(depth(hi, limit - 1)),
        Expr::Quant { lo, hi, body, .. } => depth(lo, limit - 1)
            .max(depth(hi, limit - 1))
            .max(depth(body, limit - 1)),
    }
}

struct QueryParser<'a> {
    p: Parser<'a>,
    text: &'a str,
    tokens: Vec<Token>,
}

impl<'a> QueryParser<'a> {
    fn new(text: &'a str) -> Result<QueryParser<'a>, Diagnostic> {
        let p = Parser::new(text).map_err(recode)?;
        let tokens = tokenize(text).map_err(recode)?;
        let qp = QueryParser { p, text, tokens };
        qp.check_nesting()?;
        Ok(qp)
    }

    /// Rejects queries that nest so deeply that parsing them (which
    /// recurses) could exhaust the stack: no real query comes close.
    fn check_nesting(&self) -> Result<(), Diagnostic> {
        if let Some(t) = self.tokens.get(MAX_TOKENS) {
            return Err(self.err(
                t.span,
                format!("the query has more than {MAX_TOKENS} tokens"),
                "split it into several queries, or name parts of the condition in the model",
            ));
        }
        let mut depth: usize = 0;
        let mut chained: usize = 0;
        let mut prev: Option<&Token> = None;
        for t in &self.tokens {
            if ["(", "[", "{"].iter().any(|s| t.is(s)) {
                depth += 1;
            } else if [")", "]", "}"].iter().any(|s| t.is(s)) {
                depth = depth.saturating_sub(1);
            }
            let operand_before = prev.is_some_and(|p| {
                matches!(p.tok, Tok::Num(_))
                    || matches!(&p.tok, Tok::Ident(w) if !KEYWORDS.contains(&w.as_str()) || w == "true" || w == "false" || w == "deadlock")
                    || [")", "]", "}"].iter().any(|s| p.is(s))
            });
            let recursive = t.is("!")
                || t.is("->")
                || (t.is("-") && !operand_before)
                || ["not", "imply", "forall", "exists"]
                    .iter()
                    .any(|w| t.is_word(w));
            if recursive {
                chained += 1;
            }
            if depth + chained > MAX_NESTING {
                return Err(self.err(
                    t.span,
                    format!("the query nests more than {MAX_NESTING} levels deep"),
                    "split the condition into named parts, or simplify it",
                ));
            }
            prev = Some(t);
        }
        Ok(())
    }

    fn err(
        &self,
        span: TextSpan,
        message: impl Into<String>,
        help: impl Into<String>,
    ) -> Diagnostic {
        Diagnostic::error(Code::QuerySyntax, message)
            .in_text(self.text, span)
            .with_help(help)
    }

    fn err_here(&self, message: impl Into<String>, help: impl Into<String>) -> Diagnostic {
        self.err(self.p.peek().span, message, help)
    }

    fn bound_err(
        &self,
        span: TextSpan,
        message: impl Into<String>,
        help: impl Into<String>,
    ) -> Diagnostic {
        Diagnostic::error(Code::InvalidQueryBound, message)
            .in_text(self.text, span)
            .with_help(help)
    }

    fn peek(&self) -> &Token {
        self.p.peek()
    }

    fn describe_next(&self) -> String {
        self.peek().describe()
    }

    /// The text from the current token to the end, trimmed.
    fn rest(&self) -> &'a str {
        self.text.get(self.peek().span.start..).unwrap_or("").trim()
    }

    /// How many tokens form `<>` here (0 when it is not there).
    fn diamond_len(&self) -> usize {
        if self.peek().is("<>") {
            1
        } else if self.peek().is("<") && self.p.peek_at(1).is(">") {
            2
        } else {
            0
        }
    }

    /// How many tokens form `[]` here (0 when it is not there).
    fn box_len(&self) -> usize {
        if self.peek().is("[]") {
            1
        } else if self.peek().is("[") && self.p.peek_at(1).is("]") {
            2
        } else {
            0
        }
    }

    fn skip(&mut self, n: usize) {
        for _ in 0..n {
            self.p.bump();
        }
    }

    fn eat_diamond(&mut self) -> bool {
        let n = self.diamond_len();
        self.skip(n);
        n > 0
    }

    fn eat_box(&mut self) -> bool {
        let n = self.box_len();
        self.skip(n);
        n > 0
    }

    /// Whether the next token continues an expression after a name.
    fn next_is_binary_op(&self, n: usize) -> bool {
        let t = self.p.peek_at(n);
        BINARY_SYMBOLS.iter().any(|s| t.is(s))
            || ["and", "or", "imply", "in"].iter().any(|w| t.is_word(w))
    }

    fn finish(&self) -> Result<(), Diagnostic> {
        let t = self.peek();
        if t.tok == Tok::End {
            return Ok(());
        }
        let help = if t.is("?") {
            "the old `Pr[…](…) ?` form is gone: `Pr[…](…)` alone estimates the probability"
        } else if t.is(")") {
            "this `)` has no matching `(`"
        } else if t.is("=") {
            "`=` assigns; compare with `==`"
        } else if t.is(">") || t.is("<") || t.is("==") {
            "a probability is compared with `>=` or `<=` only"
        } else {
            "the query is complete before this point; write one query per line"
        };
        Err(self.err(
            t.span,
            format!("unexpected {} after the end of the query", t.describe()),
            help,
        ))
    }

    fn query(&mut self) -> Result<Query, Diagnostic> {
        let t = self.peek().clone();
        match &t.tok {
            Tok::End => Err(self.err(
                t.span,
                "empty query",
                "write a query such as `E<> door_script.done` or `Pr[<=100](<> door_crossed)`",
            )),
            Tok::Sym("<>") | Tok::Sym("[]") => Err(self.err(
                t.span,
                format!("{} needs a path quantifier before it", t.describe()),
                format!(
                    "write `E{0} p` (on some path) or `A{0} p` (on all paths)",
                    match &t.tok {
                        Tok::Sym(s) => s,
                        _ => "",
                    }
                ),
            )),
            Tok::Ident(w) => self.query_at_word(&t, w.clone()),
            _ => self.leads_to(),
        }
    }

    fn query_at_word(&mut self, t: &Token, w: String) -> Result<Query, Diagnostic> {
        let (next, after) = (self.p.peek_at(1), self.p.peek_at(2));
        let quantified = next.is("<>")
            || next.is("[]")
            || (next.is("<") && after.is(">"))
            || (next.is("[") && after.is("]"));
        match w.as_str() {
            "E" | "A" if quantified || (w == "E" && self.p.peek_at(1).is("[")) => {
                self.p.bump();
                self.path_quantified(&w)
            }
            "E" | "A" if !self.next_is_binary_op(1) => {
                self.p.bump();
                let forms = if w == "E" {
                    "write `E<> p`, `E[] p` or an expectation `E[<=T; N](max: e)`"
                } else {
                    "write `A[] p` or `A<> p`"
                };
                Err(self.err_here(
                    format!(
                        "expected `<>` or `[]` after `{w}`, found {}",
                        self.describe_next()
                    ),
                    forms,
                ))
            }
            "Pr" if !self.next_is_binary_op(1) => {
                self.p.bump();
                self.probability_family()
            }
            "simulate" if !self.next_is_binary_op(1) => {
                self.p.bump();
                self.simulate()
            }
            "EF" | "AG" | "EG" | "AF" if !self.next_is_binary_op(1) => {
                let uppaal = match w.as_str() {
                    "EF" => "E<>",
                    "AG" => "A[]",
                    "EG" => "E[]",
                    _ => "A<>",
                };
                Err(self.err(
                    t.span,
                    format!("`{w}` is CTL notation, not UPPAAL's"),
                    format!("write `{uppaal} p`"),
                ))
            }
            "sup" | "inf" | "bounds" if self.p.peek_at(1).is(":") || self.p.peek_at(1).is("{") => {
                Err(self.err(
                    t.span,
                    format!("`{w}` queries are not supported"),
                    format!(
                        "{SYMBOLIC_FORMS}; a maximum can be estimated with `E[<=T; N](max: e)`"
                    ),
                ))
            }
            "strategy" | "control" | "saveStrategy" | "loadStrategy" | "minE" | "maxE" => Err(self
                .err(
                    t.span,
                    format!("strategy queries (`{w}`) are not supported"),
                    "plp answers symbolic and statistical queries; strategies need UPPAAL Stratego",
                )),
            _ if quantified => {
                let help = if w == "e" || w == "a" {
                    format!("path quantifiers are upper case: `{}`", w.to_uppercase())
                } else {
                    format!(
                        "the path quantifiers are `E` (some path) and `A` (all paths); {SYMBOLIC_FORMS}"
                    )
                };
                Err(self.err(t.span, format!("unknown path quantifier `{w}`"), help))
            }
            _ => self.leads_to(),
        }
    }

    /// After `E` or `A`.
    fn path_quantified(&mut self, q: &str) -> Result<Query, Diagnostic> {
        if self.eat_diamond() {
            let ctx = format!("{q}<>");
            return Ok(if q == "E" {
                let p = self.predicate(&ctx, true)?;
                Query::Symbolic(SymbolicQuery::Possibly(p))
            } else {
                let p = self.predicate(&ctx, false)?;
                Query::Symbolic(SymbolicQuery::Eventually(p))
            });
        }
        if self.eat_box() {
            let ctx = format!("{q}[]");
            return Ok(if q == "A" {
                let p = self.predicate(&ctx, true)?;
                Query::Symbolic(SymbolicQuery::Invariantly(p))
            } else {
                let p = self.predicate(&ctx, false)?;
                Query::Symbolic(SymbolicQuery::Potentially(p))
            });
        }
        if q == "E" {
            // `E[` not followed by `]`: an expectation.
            return self.expectation();
        }
        Err(self.err_here(
            format!(
                "expected `<>` or `[]` after `A`, found {}",
                self.describe_next()
            ),
            "write `A[] p` or `A<> p`",
        ))
    }

    /// Parses a state predicate or expression after `ctx`.
    fn predicate(&mut self, ctx: &str, allow_deadlock: bool) -> Result<Expr, Diagnostic> {
        let t = self.peek().clone();
        let missing = t.tok == Tok::End
            || [")", "]", "}", ";", ",", "-->", ":"]
                .iter()
                .any(|s| t.is(s));
        if missing {
            let example = match ctx {
                "E<>" => "`E<> door_script.done` or `E<> deadlock`".to_string(),
                "A[]" => "`A[] !deadlock` or `A[] battery > 0`".to_string(),
                "-->" => {
                    "`open_door.running --> open_door.succeeded || open_door.failed`".to_string()
                }
                _ => format!("`{ctx} door_open`"),
            };
            return Err(self.err(
                t.span,
                format!(
                    "expected a state predicate after `{ctx}`, found {}",
                    t.describe()
                ),
                format!("write a condition over the model's names, e.g. {example}"),
            ));
        }
        let start = t.span.start;
        let e = self.p.expr().map_err(recode)?;
        let end = self.peek().span.start;
        if depth(&e, MAX_DEPTH) > MAX_DEPTH {
            return Err(self.err(
                TextSpan::new(start, end),
                format!("the expression nests more than {MAX_DEPTH} operators deep"),
                "split the condition into named parts, or simplify it",
            ));
        }
        if !allow_deadlock && contains_deadlock(&e) {
            let span = self
                .tokens
                .iter()
                .find(|tok| {
                    tok.is_word("deadlock") && tok.span.start >= start && tok.span.start < end
                })
                .map_or(t.span, |tok| tok.span);
            return Err(Diagnostic::error(
                Code::MisplacedDeadlock,
                format!("`deadlock` cannot be used in {}", describe_ctx(ctx)),
            )
            .in_text(self.text, span)
            .with_help("`deadlock` is allowed only in `E<>` and `A[]` queries, e.g. `E<> deadlock` or `A[] !deadlock`"));
        }
        Ok(e)
    }

    /// `p --> q`, or a lone predicate (an error).
    fn leads_to(&mut self) -> Result<Query, Diagnostic> {
        let start = self.peek().span;
        let from = self.predicate("the start of the query", false)?;
        if self.p.eat("-->") {
            let to = self.predicate("-->", false)?;
            return Ok(Query::Symbolic(SymbolicQuery::LeadsTo { from, to }));
        }
        if self.p.at_end() {
            let end = self.text.trim_end().len().max(start.end);
            return Err(self.err(
                TextSpan::new(start.start, end),
                "a state predicate alone is not a query",
                format!(
                    "add a quantifier, e.g. `E<> {0}` (reachable) or `A[] {0}` (always), or write `p --> q`",
                    self.text.trim()
                ),
            ));
        }
        Err(self.err_here(
            format!(
                "expected `-->` after the state predicate, found {}",
                self.describe_next()
            ),
            SYMBOLIC_FORMS,
        ))
    }

    /// A number literal, possibly negative, and its span.
    fn literal(&mut self, what: &str, help: &str) -> Result<(Decimal, TextSpan), Diagnostic> {
        let t = self.peek().clone();
        if t.is("-")
            && let Tok::Num(d) = self.p.peek_at(1).tok
        {
            let end = self.p.peek_at(1).span.end;
            self.skip(2);
            return Ok((-d, TextSpan::new(t.span.start, end)));
        }
        if let Tok::Num(d) = t.tok {
            self.p.bump();
            return Ok((d, t.span));
        }
        Err(self.err(
            t.span,
            format!("expected {what}, found {}", t.describe()),
            help.to_string(),
        ))
    }

    /// A whole-number literal of at least `min`.
    fn count(&mut self, what: &str, min: u64, help: &str) -> Result<u64, Diagnostic> {
        let (d, span) = self.literal(what, help)?;
        match d.to_i64().and_then(|v| u64::try_from(v).ok()) {
            Some(v) if v >= min => Ok(v),
            _ => Err(self.bound_err(
                span,
                if min == 0 {
                    format!("{what} must be a non-negative whole number, not {d}")
                } else {
                    format!("{what} must be a whole number of at least {min}, not {d}")
                },
                help.to_string(),
            )),
        }
    }

    /// A non-negative number literal.
    fn non_negative(&mut self, what: &str, help: &str) -> Result<Decimal, Diagnostic> {
        let (d, span) = self.literal(what, help)?;
        if d.is_negative() {
            return Err(self.bound_err(
                span,
                format!("{what} must not be negative, found {d}"),
                help.to_string(),
            ));
        }
        Ok(d)
    }

    /// `[bound]` or `[bound; N]`.
    fn bounds(&mut self) -> Result<SmcBounds, Diagnostic> {
        let open = self.peek().clone();
        if !self.p.eat("[") {
            return Err(self.err_here(
                format!("expected `[` and a bound, found {}", self.describe_next()),
                "write a bound such as `[<=100]`, `[<=100; 500]`, `[#<=50]` or `[x<=10]`",
            ));
        }
        const TIME_HELP: &str =
            "a time bound is a non-negative number in the model's time units, e.g. `[<=100]`";
        let bound = if self.p.eat("<=") {
            Bound::Time(self.non_negative("a time bound", TIME_HELP)?)
        } else if self.p.eat("#") {
            if !self.p.eat("<=") {
                return Err(self.err_here(
                    format!("expected `<=` after `#`, found {}", self.describe_next()),
                    "a step bound is written `#<=K`",
                ));
            }
            Bound::Steps(self.count(
                "a step bound",
                0,
                "a step bound counts discrete transitions: a whole number such as `#<=50`",
            )?)
        } else if matches!(&self.peek().tok, Tok::Ident(n) if !KEYWORDS.contains(&n.as_str()))
            && self.p.peek_at(1).is("<=")
        {
            let (clock, _) = self.p.name("a clock").map_err(recode)?;
            self.p.bump();
            let limit = self.non_negative(
                "a clock bound",
                "a clock bound is a non-negative number, e.g. `[x<=10]`",
            )?;
            Bound::Clock { clock, limit }
        } else if self.peek().is("<") || self.peek().is("#") {
            return Err(self.err_here(
                "a run bound must be written with `<=`",
                "write `[<=T]`, `[#<=K]` or `[x<=C]`",
            ));
        } else if let Tok::Num(d) = self.peek().tok {
            return Err(self.err_here(
                format!("expected `<=` before the bound {d}"),
                format!("write `[<={d}]`"),
            ));
        } else {
            return Err(self.err_here(
                format!("expected a run bound, found {}", self.describe_next()),
                "write `[<=T]` (time), `[#<=K]` (transitions) or `[x<=C]` (a clock), optionally followed by `; N` runs",
            ));
        };
        let runs = if self.p.eat(";") {
            Some(self.count(
                "the number of runs",
                1,
                "`; N` fixes the number of runs: a whole number of at least 1",
            )?)
        } else {
            None
        };
        if !self.p.eat("]") {
            let help = if self.peek().is(",") {
                "separate the number of runs with `;`: `[<=100; 500]`".to_string()
            } else {
                format!(
                    "close the `[` opened at column {}",
                    open.span.column(self.text)
                )
            };
            return Err(self.err_here(
                format!("expected `]`, found {}", self.describe_next()),
                help,
            ));
        }
        Ok(SmcBounds { bound, runs })
    }

    /// `(<> p)` or `([] p)` after `Pr[…]`; `bounds_text` is the bracket as written.
    fn path(&mut self, bounds: &SmcBounds) -> Result<PathFormula, Diagnostic> {
        let open = self.peek().clone();
        if !self.p.eat("(") {
            let help = if self.diamond_len() > 0 || self.box_len() > 0 {
                format!("parentheses are required: `Pr{bounds}({})`", self.rest())
            } else {
                "write the run property in parentheses: `Pr[<=100](<> p)` or `Pr[<=100]([] p)`"
                    .to_string()
            };
            return Err(self.err_here(
                format!(
                    "expected `(` after `Pr{bounds}`, found {}",
                    self.describe_next()
                ),
                help,
            ));
        }
        let path = if self.eat_diamond() {
            PathFormula::Eventually(self.predicate("<>", false)?)
        } else if self.eat_box() {
            PathFormula::Always(self.predicate("[]", false)?)
        } else {
            return Err(self.err_here(
                format!("expected `<>` or `[]`, found {}", self.describe_next()),
                "write `(<> p)` (p is reached) or `([] p)` (p holds throughout)",
            ));
        };
        if !self.p.eat(")") {
            let help = if self.peek().is_word("U") {
                "until formulas `p U q` are not supported; use `<> q` with a predicate".to_string()
            } else {
                format!(
                    "close the `(` opened at column {}",
                    open.span.column(self.text)
                )
            };
            return Err(self.err_here(
                format!("expected `)`, found {}", self.describe_next()),
                help,
            ));
        }
        Ok(path)
    }

    /// After `Pr`: `[bounds](path)`.
    fn probability(&mut self) -> Result<ProbabilityQuery, Diagnostic> {
        if self.peek().is("(") {
            return Err(self.err_here(
                "weighted MITL queries `Pr(…)` are not supported",
                "give the run a bound: `Pr[<=100](<> p)`",
            ));
        }
        let bounds = self.bounds()?;
        let path = self.path(&bounds)?;
        Ok(ProbabilityQuery { bounds, path })
    }

    /// After `Pr`: an estimate, a hypothesis test or a comparison.
    fn probability_family(&mut self) -> Result<Query, Diagnostic> {
        let probability = self.probability()?;
        let relation = if self.p.eat(">=") {
            Relation::AtLeast
        } else if self.p.eat("<=") {
            Relation::AtMost
        } else if self.peek().is(">") || self.peek().is("<") || self.peek().is("==") {
            return Err(self.err_here(
                format!(
                    "a probability is tested with `>=` or `<=`, not {}",
                    self.describe_next()
                ),
                "write `Pr[…](…) >= 0.9` or `Pr[…](…) <= 0.1`",
            ));
        } else {
            return Ok(Query::Probability(probability));
        };
        if self.p.eat_word("Pr") {
            let right = self.probability()?;
            return Ok(Query::Comparison(ComparisonQuery {
                left: probability,
                relation,
                right,
            }));
        }
        const THETA_HELP: &str = "θ is a probability literal in [0, 1] such as `0.9`";
        let (threshold, span) = self.literal("a probability threshold θ", THETA_HELP)?;
        if threshold.is_negative() || threshold > Decimal::ONE {
            return Err(self.bound_err(
                span,
                format!("the threshold θ = {threshold} is not a probability"),
                THETA_HELP,
            ));
        }
        Ok(Query::Hypothesis(HypothesisQuery {
            probability,
            relation,
            threshold,
        }))
    }

    /// After `E`, at `[`: `[bounds](max: e)`.
    fn expectation(&mut self) -> Result<Query, Diagnostic> {
        let bounds = self.bounds()?;
        let open = self.peek().clone();
        if !self.p.eat("(") {
            return Err(self.err_here(
                format!(
                    "expected `(` after `E{bounds}`, found {}",
                    self.describe_next()
                ),
                format!("write `E{bounds}(max: e)` or `E{bounds}(min: e)`"),
            ));
        }
        let aggregate = if self.p.eat_word("max") {
            Aggregate::Max
        } else if self.p.eat_word("min") {
            Aggregate::Min
        } else if self.diamond_len() > 0 || self.box_len() > 0 {
            return Err(self.err_here(
                format!(
                    "an expectation takes `max:` or `min:`, not {}",
                    self.describe_next()
                ),
                format!(
                    "for a probability write `Pr{bounds}({})`",
                    self.rest().trim_end_matches(')').trim()
                ),
            ));
        } else {
            return Err(self.err_here(
                format!("expected `max` or `min`, found {}", self.describe_next()),
                "`E[…](max: e)` is the mean of the per-run maxima of e, `E[…](min: e)` of the minima",
            ));
        };
        let keyword = aggregate.keyword();
        if !self.p.eat(":") {
            return Err(self.err_here(
                format!(
                    "expected `:` after `{keyword}`, found {}",
                    self.describe_next()
                ),
                format!("write `{keyword}: e`"),
            ));
        }
        let expr = self.predicate(&format!("{keyword}:"), false)?;
        if !self.p.eat(")") {
            return Err(self.err_here(
                format!("expected `)`, found {}", self.describe_next()),
                format!(
                    "close the `(` opened at column {}",
                    open.span.column(self.text)
                ),
            ));
        }
        Ok(Query::Expectation(ExpectationQuery {
            bounds,
            aggregate,
            expr,
        }))
    }

    /// After `simulate`.
    fn simulate(&mut self) -> Result<Query, Diagnostic> {
        if let Tok::Num(n) = self.peek().tok {
            let at = self.peek().span;
            self.p.bump();
            let help = match self.bounds() {
                Ok(b) if b.runs.is_none() => format!(
                    "this is the UPPAAL 4.1 form, which UPPAAL no longer accepts; the modern form is `simulate [{}; {n}] {}`",
                    b.bound,
                    self.rest()
                ),
                _ => format!(
                    "this is the UPPAAL 4.1 form, which UPPAAL no longer accepts; write the runs inside the bracket: `simulate [<=T; {n}] {{e}}`"
                ),
            };
            return Err(self.err(at, "the number of runs goes inside the bracket", help));
        }
        let bounds = self.bounds()?;
        let open = self.peek().clone();
        if !self.p.eat("{") {
            return Err(self.err_here(
                format!(
                    "expected `{{` after `simulate {bounds}`, found {}",
                    self.describe_next()
                ),
                format!("list the expressions to record: `simulate {bounds} {{x, y}}`"),
            ));
        }
        if self.peek().is("}") {
            return Err(self.err_here(
                "`simulate` needs at least one expression to record",
                format!("list them in the braces: `simulate {bounds} {{x, y}}`"),
            ));
        }
        let mut exprs = Vec::new();
        loop {
            exprs.push(self.predicate("{", false)?);
            if !self.p.eat(",") {
                break;
            }
        }
        if !self.p.eat("}") {
            return Err(self.err_here(
                format!("expected `,` or `}}`, found {}", self.describe_next()),
                format!(
                    "separate the expressions with `,` and close the `{{` opened at column {}",
                    open.span.column(self.text)
                ),
            ));
        }
        let filter = if self.p.eat(":") {
            let limit = if matches!(self.peek().tok, Tok::Num(_)) && self.p.peek_at(1).is(":")
                || self.peek().is("-")
                    && matches!(self.p.peek_at(1).tok, Tok::Num(_))
                    && self.p.peek_at(2).is(":")
            {
                let k = self.count(
                    "the number of runs to keep",
                    1,
                    "`: k : p` keeps at most k runs satisfying p; k is a whole number of at least 1",
                )?;
                self.p.bump();
                Some(k)
            } else {
                None
            };
            let predicate = self.predicate(":", false)?;
            Some(SimulateFilter { limit, predicate })
        } else {
            None
        };
        Ok(Query::Simulate(SimulateQuery {
            bounds,
            exprs,
            filter,
        }))
    }
}

fn describe_ctx(ctx: &str) -> String {
    match ctx {
        "E[]" | "A<>" | "-->" => format!("`{ctx}` queries"),
        "<>" | "[]" => "a probability query".to_string(),
        "max:" | "min:" => "an expectation".to_string(),
        "{" | ":" => "a simulation".to_string(),
        _ => "a leads-to query".to_string(),
    }
}
