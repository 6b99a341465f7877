//! The expression strings of `expression@value`, range bounds and
//! distribution parameters.
//!
//! The original tool treats them as arithmetic over identifiers, decimal
//! numbers, `+ - * /` and parentheses, with the literals `TRUE` and `FALSE`.
//! This module parses exactly that (plus unary minus) into our [`Expr`]:
//! `TRUE`/`FALSE` (any case) become `true`/`false`, numbers are exact
//! decimals. Anything else — `&&`, `==`, `x@pre` — is an error whose offset
//! points at the offending character.
//!
//! ```
//! use plp_xml::expression::parse_value;
//! let e = parse_value("(linear_distance / speed) + 0.01").unwrap();
//! assert_eq!(e.to_string(), "linear_distance / speed + 0.01");
//! assert_eq!(parse_value("TRUE").unwrap().to_string(), "true");
//! let err = parse_value("distance@pre").unwrap_err();
//! assert_eq!(err.offset, 8);
//! assert!(err.unsupported);
//! ```

use plp_core::Decimal;
use plp_core::expr::{BinOp, Expr, UnOp};

/// Why an expression string does not parse.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExprError {
    /// Byte offset of the problem in the text.
    pub offset: usize,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub help: String,
    /// Whether the text uses a feature of the original format that the model
    /// does not represent (`@pre`), rather than being malformed.
    pub unsupported: bool,
    /// Whether the problem is a number that cannot be represented.
    pub bad_number: bool,
}

fn err(offset: usize, message: impl Into<String>, help: impl Into<String>) -> ExprError {
    ExprError {
        offset,
        message: message.into(),
        help: help.into(),
        unsupported: false,
        bad_number: false,
    }
}

/// Parses one expression string.
///
/// # Errors
/// An [`ExprError`] at the first character that does not fit the grammar.
pub fn parse_value(text: &str) -> Result<Expr, ExprError> {
    if let Some(e) = lone_operand(text) {
        return Ok(e);
    }
    let operators = text.bytes().filter(|b| b"+-*/".contains(b)).count();
    if operators > MAX_OPERATORS {
        return Err(err(
            0,
            format!(
                "the expression has {operators} operators, more than the {MAX_OPERATORS} accepted"
            ),
            "split the computation with constants",
        ));
    }
    let mut p = P {
        s: text.as_bytes(),
        text,
        i: 0,
        depth: 0,
    };
    p.ws();
    if p.i >= p.s.len() {
        return Err(err(
            0,
            "empty expression",
            "write a number, a name, TRUE or FALSE",
        ));
    }
    let e = p.sum()?;
    p.ws();
    if p.i < p.s.len() {
        return Err(p.unexpected("an operator (`+ - * /`) or the end"));
    }
    Ok(e)
}

/// A text that is one name or one decimal literal (the common case) read
/// without the parser, as the parser reads it; `None` for anything else,
/// which the parser then reads (or explains).
fn lone_operand(text: &str) -> Option<Expr> {
    let t = text.trim_matches(|c: char| c.is_ascii_whitespace());
    let first = *t.as_bytes().first()?;
    if first.is_ascii_alphabetic() || first == b'_' {
        t.bytes()
            .all(|c| c.is_ascii_alphanumeric() || c == b'_')
            .then(|| name(t))
    } else if first.is_ascii_digit() || first == b'.' {
        if !t.bytes().all(|c| c.is_ascii_digit() || c == b'.') {
            return None;
        }
        t.parse::<Decimal>().ok().map(Expr::Num)
    } else {
        None
    }
}

/// A name: `TRUE` and `FALSE` (any case) are the literals.
fn name(name: &str) -> Expr {
    if name.eq_ignore_ascii_case("TRUE") {
        Expr::Bool(true)
    } else if name.eq_ignore_ascii_case("FALSE") {
        Expr::Bool(false)
    } else {
        Expr::Var(name.to_string())
    }
}

/// Parses a plain decimal number (a probability, a time).
///
/// # Errors
/// A message and a hint when `text` is not a decimal literal.
pub fn parse_decimal(text: &str) -> Result<Decimal, (String, String)> {
    text.trim().parse::<Decimal>().map_err(|e| {
        (
            format!("`{text}` is not a number: {e}"),
            "write a decimal number such as `0.95` or `12`".to_string(),
        )
    })
}

const MAX_DEPTH: usize = 200;
/// The most operators one expression string may hold (each adds a level to
/// the tree that later passes recurse over).
const MAX_OPERATORS: usize = 1000;

struct P<'a> {
    s: &'a [u8],
    text: &'a str,
    i: usize,
    depth: usize,
}

impl P<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }

    fn peek(&self) -> Option<u8> {
        self.s.get(self.i).copied()
    }

    fn unexpected(&self, wanted: &str) -> ExprError {
        match self.text.get(self.i..).and_then(|r| r.chars().next()) {
            Some('@') => ExprError {
                unsupported: true,
                ..err(
                    self.i,
                    "`@` (as in `x@pre`, the value when the PLP started) is not supported",
                    "the model has no `@pre` values; remove it or use a variable that holds the start value",
                )
            },
            Some(c) => err(
                self.i,
                format!("unexpected `{c}`, expected {wanted}"),
                expression_help(),
            ),
            None => err(
                self.i,
                format!("unexpected end, expected {wanted}"),
                expression_help(),
            ),
        }
    }

    fn sum(&mut self) -> Result<Expr, ExprError> {
        let mut lhs = self.product()?;
        loop {
            self.ws();
            let op = match self.peek() {
                Some(b'+') => BinOp::Add,
                Some(b'-') => BinOp::Sub,
                _ => return Ok(lhs),
            };
            self.i += 1;
            let rhs = self.product()?;
            lhs = Expr::binary(op, lhs, rhs);
        }
    }

    fn product(&mut self) -> Result<Expr, ExprError> {
        let mut lhs = self.unary()?;
        loop {
            self.ws();
            let op = match self.peek() {
                Some(b'*') => BinOp::Mul,
                Some(b'/') => BinOp::Div,
                _ => return Ok(lhs),
            };
            self.i += 1;
            let rhs = self.unary()?;
            lhs = Expr::binary(op, lhs, rhs);
        }
    }

    fn unary(&mut self) -> Result<Expr, ExprError> {
        self.ws();
        if self.peek() == Some(b'-') {
            self.i += 1;
            self.depth += 1;
            if self.depth > MAX_DEPTH {
                return Err(err(
                    self.i,
                    "expression nested too deeply",
                    expression_help(),
                ));
            }
            let inner = self.unary()?;
            self.depth -= 1;
            return Ok(match inner {
                Expr::Num(d) => Expr::Num(-d),
                e => Expr::Unary {
                    op: UnOp::Neg,
                    expr: Box::new(e),
                },
            });
        }
        self.primary()
    }

    fn primary(&mut self) -> Result<Expr, ExprError> {
        self.ws();
        let start = self.i;
        match self.peek() {
            Some(b'(') => {
                self.i += 1;
                self.depth += 1;
                if self.depth > MAX_DEPTH {
                    return Err(err(
                        start,
                        "expression nested too deeply",
                        expression_help(),
                    ));
                }
                let e = self.sum()?;
                self.ws();
                if self.peek() != Some(b')') {
                    return Err(self.unexpected("`)`"));
                }
                self.i += 1;
                self.depth -= 1;
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => {
                while self.peek().is_some_and(|c| c.is_ascii_digit() || c == b'.') {
                    self.i += 1;
                }
                let lit = &self.text[start..self.i];
                if self
                    .peek()
                    .is_some_and(|c| c.is_ascii_alphabetic() || c == b'_')
                {
                    return Err(err(
                        self.i,
                        format!("a name cannot start with a digit (`{lit}…`)"),
                        "names start with a letter or `_`",
                    ));
                }
                lit.parse::<Decimal>()
                    .map(Expr::Num)
                    .map_err(|e| ExprError {
                        bad_number: true,
                        ..err(
                            start,
                            format!("bad number `{lit}`: {e}"),
                            "write a decimal number such as `0.5` or `12`",
                        )
                    })
            }
            Some(c) if c.is_ascii_alphabetic() || c == b'_' => {
                while self
                    .peek()
                    .is_some_and(|c| c.is_ascii_alphanumeric() || c == b'_')
                {
                    self.i += 1;
                }
                Ok(name(&self.text[start..self.i]))
            }
            _ => Err(self.unexpected("a number, a name, TRUE, FALSE or `(`")),
        }
    }
}

fn expression_help() -> &'static str {
    "expressions are arithmetic over names, decimal numbers, TRUE/FALSE, `+ - * /` and parentheses"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn precedence_and_literals() {
        let e = parse_value("a + b * 2 - -3").expect("parses");
        assert_eq!(e.to_string(), "a + b * 2 - -3");
        assert_eq!(parse_value("false").expect("bool"), Expr::Bool(false));
        assert_eq!(
            parse_value(" 7.05 ").expect("num"),
            Expr::num("7.05".parse::<Decimal>().expect("d"))
        );
    }

    #[test]
    fn errors_point_at_the_problem() {
        assert_eq!(parse_value("a &&").expect_err("bad").offset, 2);
        assert_eq!(parse_value("(a").expect_err("bad").offset, 2);
        assert_eq!(parse_value("").expect_err("bad").offset, 0);
        assert!(parse_value("1.2.3").expect_err("bad").bad_number);
        assert!(
            parse_value("9999999999999999999999999999999999999999999")
                .expect_err("bad")
                .bad_number
        );
        assert!(parse_value(&"(".repeat(10_000)).is_err());
        assert!(parse_value(&"-".repeat(10_000)).is_err());
        assert!(parse_value(&"a+".repeat(5_000)).is_err());
    }
}
