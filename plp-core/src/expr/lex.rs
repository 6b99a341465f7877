//! The lexer shared by the expression parser and the query parser.
//!
//! Tokens carry byte spans into the source text so that every syntax error can
//! point at the offending characters.

use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic, TextSpan};

/// A token kind.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Tok {
    /// An identifier, possibly dotted (`open_door.succeeded`).
    Ident(String),
    /// A number literal.
    Num(Decimal),
    /// A punctuation or operator symbol.
    Sym(&'static str),
    /// The end of the text.
    End,
}

/// A token and where it stands.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Token {
    /// What it is.
    pub tok: Tok,
    /// Where it is.
    pub span: TextSpan,
}

impl Token {
    /// Whether the token is the symbol `s`.
    pub fn is(&self, s: &str) -> bool {
        matches!(&self.tok, Tok::Sym(x) if *x == s)
    }

    /// Whether the token is the identifier (keyword) `word`.
    pub fn is_word(&self, word: &str) -> bool {
        matches!(&self.tok, Tok::Ident(x) if x == word)
    }

    /// How the token reads in a message.
    pub fn describe(&self) -> String {
        match &self.tok {
            Tok::Ident(s) => format!("`{s}`"),
            Tok::Num(d) => format!("`{d}`"),
            Tok::Sym(s) => format!("`{s}`"),
            Tok::End => "the end of the text".to_string(),
        }
    }
}

/// Symbols, longest first so that the lexer takes the longest match.
const SYMBOLS: &[&str] = &[
    "-->", "..=", "&&", "||", "->", "<=", ">=", "==", "!=", ":=", "..", "<>", "[]", "(", ")", "[",
    "]", "{", "}", ",", ";", ":", "+", "-", "*", "/", "%", "<", ">", "=", "!", "#", "?",
];

/// Splits `text` into tokens; the last one is always [`Tok::End`].
///
/// # Errors
/// A character outside the syntax, or a number that cannot be represented.
pub fn tokenize(text: &str) -> Result<Vec<Token>, Diagnostic> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let start = i;
        if c.is_ascii_alphabetic() || c == b'_' {
            i += 1;
            loop {
                while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                    i += 1;
                }
                // A dot directly followed by a letter continues a dotted name.
                if i + 1 < bytes.len()
                    && bytes[i] == b'.'
                    && (bytes[i + 1].is_ascii_alphabetic() || bytes[i + 1] == b'_')
                {
                    i += 1;
                    continue;
                }
                break;
            }
            out.push(Token {
                tok: Tok::Ident(text[start..i].to_string()),
                span: TextSpan::new(start, i),
            });
            continue;
        }
        if c.is_ascii_digit() || (c == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            while i < bytes.len() && bytes[i].is_ascii_digit() {
                i += 1;
            }
            if i + 1 < bytes.len() && bytes[i] == b'.' && bytes[i + 1].is_ascii_digit() {
                i += 1;
                while i < bytes.len() && bytes[i].is_ascii_digit() {
                    i += 1;
                }
            }
            if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
                let mut j = i + 1;
                if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
                    j += 1;
                }
                if j < bytes.len() && bytes[j].is_ascii_digit() {
                    while j < bytes.len() && bytes[j].is_ascii_digit() {
                        j += 1;
                    }
                    i = j;
                }
            }
            let span = TextSpan::new(start, i);
            let value: Decimal = text[start..i].parse().map_err(|e| {
                Diagnostic::error(Code::InvalidNumber, format!("{e}"))
                    .in_text(text, span)
                    .with_help("numbers are exact decimals with at most 18 digits after the point")
            })?;
            out.push(Token {
                tok: Tok::Num(value),
                span,
            });
            continue;
        }
        if let Some(sym) = SYMBOLS.iter().find(|s| text[i..].starts_with(**s)) {
            i += sym.len();
            out.push(Token {
                tok: Tok::Sym(sym),
                span: TextSpan::new(start, i),
            });
            continue;
        }
        let ch = text[i..].chars().next().unwrap_or('?');
        let span = TextSpan::new(i, i + ch.len_utf8());
        let help = match ch {
            '&' => "logical and is written `&&`",
            '|' => "logical or is written `||`",
            '\'' | '"' => "strings are not values; use a boolean, an integer or a named constant",
            _ => {
                "expressions use names, numbers and the operators + - * / % < <= > >= == != && || ! ->"
            }
        };
        return Err(
            Diagnostic::error(Code::ExprSyntax, format!("unexpected character `{ch}`"))
                .in_text(text, span)
                .with_help(help),
        );
    }
    out.push(Token {
        tok: Tok::End,
        span: TextSpan::new(text.len(), text.len()),
    });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<Tok> {
        tokenize(text)
            .expect("lexes")
            .into_iter()
            .map(|t| t.tok)
            .collect()
    }

    #[test]
    fn ranges_are_not_numbers() {
        assert_eq!(
            kinds("0..=5"),
            vec![
                Tok::Num(Decimal::from_int(0)),
                Tok::Sym("..="),
                Tok::Num(Decimal::from_int(5)),
                Tok::End
            ]
        );
    }

    #[test]
    fn dotted_names_and_leads_to() {
        assert_eq!(
            kinds("a.b-->c.d"),
            vec![
                Tok::Ident("a.b".into()),
                Tok::Sym("-->"),
                Tok::Ident("c.d".into()),
                Tok::End
            ]
        );
    }

    #[test]
    fn bad_character_is_located() {
        let err = tokenize("a & b").expect_err("single ampersand");
        assert_eq!(err.code, Code::ExprSyntax);
        assert_eq!(err.column(), Some(3));
        assert!(err.help.as_deref().unwrap_or("").contains("&&"));
    }
}
