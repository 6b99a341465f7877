//! The parser for the C-like text syntax of expressions, assignments and effects.
//!
//! It is a precedence-climbing parser over the tokens of [`super::lex`]. The
//! [`Parser`] type is public so the query parser can parse the state
//! predicates embedded in a query with exactly the same rules.

use super::lex::{Tok, Token, tokenize};
use super::{Assignment, BinOp, Effect, Expr, Quantifier, UnOp};
use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic, TextSpan};

/// Words that cannot be used as names.
pub const KEYWORDS: &[&str] = &[
    "true", "false", "and", "or", "not", "imply", "in", "forall", "exists", "if", "deadlock", "int",
];

/// Parses a condition or arithmetic expression.
///
/// # Errors
/// A [`Code::ExprSyntax`] (or [`Code::InvalidNumber`]) diagnostic whose span
/// points at the offending token, with a hint.
///
/// ```
/// use plp_core::expr::parse_expr;
/// let e = parse_expr("robot_location in 1..=3 && !door_open").unwrap();
/// assert_eq!(e.to_string(), "robot_location in 1..=3 && !door_open");
///
/// let err = parse_expr("door_open = true").unwrap_err();
/// assert_eq!(err.column(), Some(11));
/// assert!(err.help.unwrap().contains("=="));
/// ```
pub fn parse_expr(text: &str) -> Result<Expr, Diagnostic> {
    let mut p = Parser::new(text)?;
    let e = p.expr()?;
    p.expect_end("an operator")?;
    Ok(e)
}

/// Parses a list of assignments `x = e, y := e; …` (separators `,` or `;`, a
/// trailing one allowed).
///
/// ```
/// use plp_core::expr::parse_assignments;
/// let a = parse_assignments("robot_location = destination; moved = true").unwrap();
/// assert_eq!(a.len(), 2);
/// assert_eq!(a[1].target, "moved");
/// ```
///
/// # Errors
/// As [`parse_expr`].
pub fn parse_assignments(text: &str) -> Result<Vec<Assignment>, Diagnostic> {
    let mut p = Parser::new(text)?;
    let mut out = Vec::new();
    while !p.at_end() {
        out.push(p.assignment()?);
        if !p.eat_separator() {
            break;
        }
    }
    p.expect_end("`,` or `;` between assignments")?;
    Ok(out)
}

/// Parses a list of side effects: assignments, `if (cond) { effects }` and
/// `forall (i : lo..=hi) { effects }`, separated by `,` or `;`.
///
/// ```
/// use plp_core::expr::{parse_effects, Effect};
/// let fx = parse_effects("moved = true; if (battery < 10) { low_battery = true }").unwrap();
/// assert!(matches!(fx[1], Effect::When { .. }));
/// ```
///
/// # Errors
/// As [`parse_expr`].
pub fn parse_effects(text: &str) -> Result<Vec<Effect>, Diagnostic> {
    let mut p = Parser::new(text)?;
    let out = p.effects()?;
    p.expect_end("`,` or `;` between effects")?;
    Ok(out)
}

/// A parser positioned in a token stream.
#[derive(Debug)]
pub struct Parser<'a> {
    text: &'a str,
    tokens: Vec<Token>,
    pos: usize,
}

/// Binding powers, loosest first.
const BP_IMPLY: u8 = 1;
const BP_OR: u8 = 2;
const BP_AND: u8 = 3;
const BP_EQ: u8 = 4;
const BP_REL: u8 = 5;
const BP_ADD: u8 = 6;
const BP_MUL: u8 = 7;

/// The binding power of a binary operator.
pub(crate) fn binding_power(op: BinOp) -> u8 {
    match op {
        BinOp::Imply => BP_IMPLY,
        BinOp::Or => BP_OR,
        BinOp::And => BP_AND,
        BinOp::Eq | BinOp::Ne => BP_EQ,
        BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge => BP_REL,
        BinOp::Add | BinOp::Sub => BP_ADD,
        BinOp::Mul | BinOp::Div | BinOp::Rem => BP_MUL,
    }
}

/// The binding power of `in` ranges.
pub(crate) const BP_IN: u8 = BP_REL;

impl<'a> Parser<'a> {
    /// Tokenizes `text` and places the parser at its start.
    ///
    /// # Errors
    /// A lexical error.
    pub fn new(text: &'a str) -> Result<Parser<'a>, Diagnostic> {
        Ok(Parser {
            text,
            tokens: tokenize(text)?,
            pos: 0,
        })
    }

    /// The text being parsed.
    pub fn text(&self) -> &'a str {
        self.text
    }

    /// The current token.
    pub fn peek(&self) -> &Token {
        &self.tokens[self.pos.min(self.tokens.len() - 1)]
    }

    /// The token `n` places ahead.
    pub fn peek_at(&self, n: usize) -> &Token {
        &self.tokens[(self.pos + n).min(self.tokens.len() - 1)]
    }

    /// Moves past the current token and returns it.
    pub fn bump(&mut self) -> Token {
        let t = self.peek().clone();
        if self.pos < self.tokens.len() - 1 {
            self.pos += 1;
        }
        t
    }

    /// Whether all tokens are consumed.
    pub fn at_end(&self) -> bool {
        self.peek().tok == Tok::End
    }

    /// Consumes the symbol `s` if it is next.
    pub fn eat(&mut self, s: &str) -> bool {
        if self.peek().is(s) {
            self.bump();
            true
        } else {
            false
        }
    }

    /// Consumes the keyword `w` if it is next.
    pub fn eat_word(&mut self, w: &str) -> bool {
        if self.peek().is_word(w) {
            self.bump();
            true
        } else {
            false
        }
    }

    /// An error at the current token.
    pub fn error_here(&self, message: impl Into<String>, help: impl Into<String>) -> Diagnostic {
        self.error_at(self.peek().span, message, help)
    }

    /// An error at a span.
    pub fn error_at(
        &self,
        span: TextSpan,
        message: impl Into<String>,
        help: impl Into<String>,
    ) -> Diagnostic {
        Diagnostic::error(Code::ExprSyntax, message)
            .in_text(self.text, span)
            .with_help(help)
    }

    /// Consumes the symbol `s` or fails with a hint.
    ///
    /// # Errors
    /// When the next token is not `s`.
    pub fn expect(&mut self, s: &str, what: &str) -> Result<Token, Diagnostic> {
        if self.peek().is(s) {
            return Ok(self.bump());
        }
        Err(self.error_here(
            format!("expected `{s}` {what}, found {}", self.peek().describe()),
            format!("insert `{s}`"),
        ))
    }

    /// Fails unless all tokens are consumed.
    ///
    /// # Errors
    /// When tokens remain; `expected` says what could have continued.
    pub fn expect_end(&self, expected: &str) -> Result<(), Diagnostic> {
        if self.at_end() {
            return Ok(());
        }
        let t = self.peek();
        let help = if t.is("=") {
            "`=` assigns; compare with `==`".to_string()
        } else if t.is(")") {
            "this `)` has no matching `(`".to_string()
        } else {
            format!("expected {expected} or the end of the text")
        };
        Err(self.error_here(format!("unexpected {}", t.describe()), help))
    }

    /// Parses an identifier that is not a keyword.
    ///
    /// # Errors
    /// When the next token is not such a name.
    pub fn name(&mut self, what: &str) -> Result<(String, TextSpan), Diagnostic> {
        let t = self.peek().clone();
        match &t.tok {
            Tok::Ident(n) if !KEYWORDS.contains(&n.as_str()) => {
                self.bump();
                Ok((n.clone(), t.span))
            }
            Tok::Ident(n) => Err(self.error_here(
                format!("`{n}` is a keyword, not {what}"),
                "choose another name",
            )),
            _ => Err(self.error_here(
                format!("expected {what}, found {}", t.describe()),
                "names start with a letter or `_`",
            )),
        }
    }

    /// Parses a whole expression (lowest precedence).
    ///
    /// # Errors
    /// A syntax error.
    pub fn expr(&mut self) -> Result<Expr, Diagnostic> {
        self.expr_bp(0)
    }

    fn infix(&self) -> Option<BinOp> {
        let t = self.peek();
        let op = match &t.tok {
            Tok::Sym(s) => match *s {
                "->" => BinOp::Imply,
                "||" => BinOp::Or,
                "&&" => BinOp::And,
                "==" => BinOp::Eq,
                "!=" => BinOp::Ne,
                "<" => BinOp::Lt,
                "<=" => BinOp::Le,
                ">" => BinOp::Gt,
                ">=" => BinOp::Ge,
                "+" => BinOp::Add,
                "-" => BinOp::Sub,
                "*" => BinOp::Mul,
                "/" => BinOp::Div,
                "%" => BinOp::Rem,
                _ => return None,
            },
            Tok::Ident(w) => match w.as_str() {
                "imply" => BinOp::Imply,
                "or" => BinOp::Or,
                "and" => BinOp::And,
                _ => return None,
            },
            _ => return None,
        };
        Some(op)
    }

    /// Parses an expression whose operators bind tighter than `min_bp`.
    ///
    /// # Errors
    /// A syntax error.
    pub fn expr_bp(&mut self, min_bp: u8) -> Result<Expr, Diagnostic> {
        let mut lhs = self.prefix()?;
        loop {
            if self.peek().is_word("in") && BP_IN > min_bp {
                self.bump();
                let lo = self.expr_bp(BP_IN)?;
                let inclusive = if self.eat("..=") {
                    true
                } else if self.eat("..") {
                    false
                } else {
                    return Err(self.error_here(
                        format!(
                            "expected `..=` or `..` in a range, found {}",
                            self.peek().describe()
                        ),
                        "write `x in lo..=hi` (both ends included) or `x in lo..hi`",
                    ));
                };
                let hi = self.expr_bp(BP_IN)?;
                lhs = Expr::InRange {
                    expr: Box::new(lhs),
                    lo: Box::new(lo),
                    hi: Box::new(hi),
                    inclusive,
                };
                continue;
            }
            let Some(op) = self.infix() else { break };
            let bp = binding_power(op);
            if bp <= min_bp {
                break;
            }
            self.bump();
            // `->` is right-associative; everything else is left-associative.
            let rhs = if op == BinOp::Imply {
                self.expr_bp(bp - 1)?
            } else {
                self.expr_bp(bp)?
            };
            lhs = Expr::binary(op, lhs, rhs);
        }
        if self.peek().is("=") {
            return Err(self.error_here(
                "`=` is an assignment, not a comparison",
                "compare with `==`",
            ));
        }
        Ok(lhs)
    }

    fn prefix(&mut self) -> Result<Expr, Diagnostic> {
        let t = self.peek().clone();
        match &t.tok {
            Tok::Num(d) => {
                self.bump();
                Ok(Expr::Num(*d))
            }
            Tok::Sym("(") => {
                self.bump();
                let e = self.expr()?;
                if !self.peek().is(")") {
                    return Err(self.error_here(
                        format!("expected `)`, found {}", self.peek().describe()),
                        format!(
                            "close the `(` opened at column {}",
                            t.span.column(self.text)
                        ),
                    ));
                }
                self.bump();
                Ok(e)
            }
            Tok::Sym("!") => {
                self.bump();
                let e = self.prefix()?;
                Ok(Expr::Unary {
                    op: UnOp::Not,
                    expr: Box::new(e),
                })
            }
            Tok::Sym("-") => {
                self.bump();
                // `-3` is the literal minus three.
                if let Tok::Num(d) = self.peek().tok {
                    self.bump();
                    return Ok(Expr::Num(-d));
                }
                let e = self.prefix()?;
                Ok(Expr::Unary {
                    op: UnOp::Neg,
                    expr: Box::new(e),
                })
            }
            Tok::Ident(w) => match w.as_str() {
                "true" => {
                    self.bump();
                    Ok(Expr::Bool(true))
                }
                "false" => {
                    self.bump();
                    Ok(Expr::Bool(false))
                }
                "deadlock" => {
                    self.bump();
                    Ok(Expr::Deadlock)
                }
                "not" => {
                    self.bump();
                    // The keyword forms are exact aliases of the symbols.
                    let e = self.prefix()?;
                    Ok(Expr::Unary {
                        op: UnOp::Not,
                        expr: Box::new(e),
                    })
                }
                "forall" | "exists" => self.quantifier(),
                "TRUE" | "FALSE" => Err(self.error_here(
                    format!("`{w}` is not a literal here"),
                    format!("write `{}`", w.to_lowercase()),
                )),
                _ if KEYWORDS.contains(&w.as_str()) => Err(self.error_here(
                    format!("expected an expression, found the keyword `{w}`"),
                    "a condition starts with a name, a number, `!`, `-` or `(`",
                )),
                _ => {
                    self.bump();
                    Ok(Expr::Var(w.clone()))
                }
            },
            Tok::End => Err(self.error_here(
                "expected an expression, found the end of the text",
                if self.text.trim().is_empty() {
                    "write a condition such as `door_open`, or `true`"
                } else {
                    "the expression is incomplete"
                },
            )),
            Tok::Sym(s) => Err(self.error_here(
                format!("expected an expression, found `{s}`"),
                "an operand (a name, a number, `(`…`)`) is missing here",
            )),
        }
    }

    /// Parses `(i : lo..=hi)`, `(i : lo..hi)` or `(i : int[lo,hi])` after a quantifier keyword.
    fn binder(&mut self) -> Result<(String, Expr, Expr), Diagnostic> {
        self.expect("(", "before the quantified variable")?;
        let (var, _) = self.name("a variable name")?;
        self.expect(":", "between the variable and its domain")?;
        let (lo, hi) = if self.eat_word("int") {
            self.expect("[", "after `int`")?;
            let lo = self.expr()?;
            self.expect(",", "between the bounds")?;
            let hi = self.expr()?;
            self.expect("]", "after the bounds")?;
            (lo, hi)
        } else {
            let lo = self.expr_bp(BP_IN)?;
            if self.eat("..=") {
                (lo, self.expr_bp(BP_IN)?)
            } else if self.eat("..") {
                let hi = self.expr_bp(BP_IN)?;
                (lo, minus_one(hi))
            } else {
                return Err(self.error_here(
                    format!("expected `..=` or `..`, found {}", self.peek().describe()),
                    "write the domain as `lo..=hi`",
                ));
            }
        };
        self.expect(")", "after the domain")?;
        Ok((var, lo, hi))
    }

    fn quantifier(&mut self) -> Result<Expr, Diagnostic> {
        let kw = self.bump();
        let kind = if kw.is_word("forall") {
            Quantifier::Forall
        } else {
            Quantifier::Exists
        };
        let (var, lo, hi) = self.binder()?;
        let body = self.expr()?;
        Ok(Expr::Quant {
            kind,
            var,
            lo: Box::new(lo),
            hi: Box::new(hi),
            body: Box::new(body),
        })
    }

    /// Parses one assignment `x = e` or `x := e`.
    ///
    /// # Errors
    /// A syntax error.
    pub fn assignment(&mut self) -> Result<Assignment, Diagnostic> {
        let (target, _) = self.name("the variable to assign")?;
        if !(self.eat("=") || self.eat(":=")) {
            let help = if self.peek().is("==") {
                "assign with `=`; `==` compares"
            } else {
                "write `variable = value`"
            };
            return Err(self.error_here(
                format!(
                    "expected `=` after `{target}`, found {}",
                    self.peek().describe()
                ),
                help,
            ));
        }
        let value = self.expr()?;
        Ok(Assignment { target, value })
    }

    fn eat_separator(&mut self) -> bool {
        self.eat(",") || self.eat(";")
    }

    fn effects(&mut self) -> Result<Vec<Effect>, Diagnostic> {
        let mut out = Vec::new();
        while !self.at_end() && !self.peek().is("}") {
            out.push(self.effect()?);
            if !self.eat_separator() {
                break;
            }
        }
        Ok(out)
    }

    fn block(&mut self) -> Result<Vec<Effect>, Diagnostic> {
        let open = self.expect("{", "to open the effects")?;
        let fx = self.effects()?;
        if !self.peek().is("}") {
            return Err(self.error_here(
                format!("expected `}}`, found {}", self.peek().describe()),
                format!(
                    "close the `{{` opened at column {}",
                    open.span.column(self.text)
                ),
            ));
        }
        self.bump();
        Ok(fx)
    }

    fn effect(&mut self) -> Result<Effect, Diagnostic> {
        if self.eat_word("if") {
            let condition = self.expr()?;
            let effects = self.block()?;
            return Ok(Effect::When { condition, effects });
        }
        if self.eat_word("forall") {
            let (var, lo, hi) = self.binder()?;
            let effects = self.block()?;
            return Ok(Effect::Forall {
                var,
                lo,
                hi,
                effects,
            });
        }
        Ok(Effect::Assign(self.assignment()?))
    }
}

fn minus_one(e: Expr) -> Expr {
    match e {
        Expr::Num(d) => Expr::Num(d - Decimal::ONE),
        other => Expr::binary(BinOp::Sub, other, Expr::num(1)),
    }
}

impl std::str::FromStr for Expr {
    type Err = Diagnostic;
    fn from_str(s: &str) -> Result<Expr, Diagnostic> {
        parse_expr(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s: &str) -> Expr {
        parse_expr(s).unwrap_or_else(|e| panic!("{s}: {e}"))
    }

    #[test]
    fn precedence_follows_c() {
        assert_eq!(
            p("a || b && c"),
            Expr::var("a").or(Expr::var("b").and(Expr::var("c")))
        );
        assert_eq!(
            p("1 + 2 * 3 == 7"),
            Expr::binary(
                BinOp::Add,
                Expr::num(1),
                Expr::binary(BinOp::Mul, Expr::num(2), Expr::num(3))
            )
            .eq(Expr::num(7))
        );
        assert_eq!(
            p("a -> b -> c"),
            Expr::var("a").imply(Expr::var("b").imply(Expr::var("c")))
        );
        assert_eq!(p("a - b - c").to_string(), "a - b - c");
        assert_eq!(p("a - (b - c)").to_string(), "a - (b - c)");
    }

    #[test]
    fn keywords_and_ranges() {
        assert_eq!(p("a and b or not c"), p("a && b || !c"));
        assert_eq!(p("x in 0..3"), p("x in 0..3"));
        let Expr::InRange { inclusive, .. } = p("x in 0..3") else {
            panic!("not a range")
        };
        assert!(!inclusive);
        assert_eq!(p("forall (i : 0..3) i < n"), p("forall (i : 0..=2) i < n"));
        assert_eq!(
            p("exists (i : int[0,2]) i == x"),
            p("exists (i : 0..=2) i == x")
        );
    }

    #[test]
    fn negative_literals_fold() {
        assert_eq!(p("-3"), Expr::Num(Decimal::from_int(-3)));
        assert_eq!(p("-(3)").to_string(), "-(3)");
        assert_eq!(
            p("a - -3"),
            Expr::binary(BinOp::Sub, Expr::var("a"), Expr::num(-3))
        );
    }

    #[test]
    fn errors_point_at_the_token() {
        for (text, col, needle) in [
            ("", 1, "end of the text"),
            ("a &&", 5, "end of the text"),
            ("(a && b", 8, "expected `)`"),
            ("a b", 3, "unexpected `b`"),
            ("a == = b", 6, "expected an expression"),
            ("x = 3", 3, "assignment"),
            ("x in 1 5", 8, "`..=`"),
            ("a)", 2, "unexpected `)`"),
            ("TRUE", 1, "not a literal"),
            ("forall i < 3", 8, "expected `(`"),
        ] {
            let err = parse_expr(text).expect_err(text);
            assert_eq!(err.code, Code::ExprSyntax, "{text}");
            assert_eq!(err.column(), Some(col), "{text}: {err}");
            assert!(err.message.contains(needle), "{text}: {}", err.message);
            assert!(err.help.is_some(), "{text}");
        }
    }

    #[test]
    fn assignments_and_effects() {
        let a = parse_assignments("x = 1, y := x + 1;").expect("parses");
        assert_eq!(a.len(), 2);
        assert_eq!(a[1].value, p("x + 1"));
        assert!(parse_assignments("").expect("empty list").is_empty());
        let err = parse_assignments("x == 1").expect_err("comparison");
        assert!(err.help.unwrap_or_default().contains("assign with `=`"));
        let fx =
            parse_effects("forall (i : 0..=1) { y = i }, if (a) { x = 1; z = 2 }").expect("parses");
        assert_eq!(fx.len(), 2);
        let Effect::When { effects, .. } = &fx[1] else {
            panic!("not a conditional effect")
        };
        assert_eq!(effects.len(), 2);
        let err = parse_effects("if a { x = 1").expect_err("unclosed");
        assert!(err.message.contains("`}`"), "{}", err.message);
    }
}
