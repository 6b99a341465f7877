//! Query files (UPPAAL `.q`): one query per line, `//` and `/* */` comments
//! kept as the queries' comments, `\` at the end of a line to continue a
//! query on the next one, blank lines skipped.

use serde::{Deserialize, Serialize};

use super::{Query, parse_query};
use crate::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath, SourceLocation, TextSpan};

/// The file name given to diagnostics of [`parse_queries`]; callers that know
/// the real file replace it in [`Diagnostic::source`].
pub const QUERY_FILE: &str = "<queries>";

/// One query of a query file, with its comment.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct QueryEntry {
    /// The query.
    pub query: Query,
    /// The comments written before the query (since the last query or blank
    /// line) and on its own lines, one per line; `None` when there are none.
    pub comment: Option<String>,
    /// The 1-based line where the query starts.
    pub line: usize,
}

/// One logical line: code with the byte offset of each of its bytes in the file.
#[derive(Default)]
struct Logical {
    code: String,
    offsets: Vec<usize>,
    comments: Vec<String>,
}

impl Logical {
    fn push(&mut self, s: &str, offset: usize) {
        self.code.push_str(s);
        self.offsets.extend(std::iter::repeat_n(offset, s.len()));
    }
}

fn location(text: &str, offset: usize) -> SourceLocation {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or("");
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    SourceLocation {
        file: QUERY_FILE.to_string(),
        line: before.matches('\n').count() + 1,
        column: before.get(line_start..).unwrap_or("").chars().count() + 1,
    }
}

fn tidy_comment(raw: &str) -> Option<String> {
    let lines: Vec<&str> = raw
        .lines()
        .map(|l| l.trim().trim_start_matches('*').trim())
        .filter(|l| !l.is_empty())
        .collect();
    (!lines.is_empty()).then(|| lines.join("\n"))
}

/// Splits a query file into logical lines; an unterminated `/*` is an error.
fn logical_lines(text: &str, errors: &mut Diagnostics) -> Vec<Logical> {
    let mut out = Vec::new();
    let mut cur = Logical::default();
    let mut i = 0;
    while i < text.len() {
        let rest = &text[i..];
        if rest.starts_with("//") {
            let end = rest.find('\n').map_or(text.len(), |n| i + n);
            if let Some(c) = tidy_comment(&text[i + 2..end]) {
                cur.comments.push(c);
            }
            i = end;
            continue;
        }
        if let Some(body) = rest.strip_prefix("/*") {
            let close = body.find("*/").map(|n| i + 2 + n);
            let end = close.unwrap_or(text.len());
            if close.is_none() {
                let loc = location(text, i);
                errors.push(
                    Diagnostic::error(Code::QuerySyntax, "unterminated `/*` comment")
                        .in_text(text[i..].lines().next().unwrap_or(""), TextSpan::new(0, 2))
                        .in_file(loc)
                        .with_help("close the comment with `*/`"),
                );
            }
            if let Some(c) = tidy_comment(&text[i + 2..end]) {
                cur.comments.push(c);
            }
            cur.push(" ", i);
            i = close.map_or(text.len(), |c| c + 2);
            continue;
        }
        let Some(ch) = rest.chars().next() else { break };
        if ch == '\\' {
            let line_end = rest.find('\n').map_or(rest.len(), |n| n);
            if rest[1..line_end].trim().is_empty() {
                cur.push(" ", i);
                i += (line_end + 1).min(rest.len());
                continue;
            }
        }
        if ch == '\n' {
            out.push(std::mem::take(&mut cur));
            i += 1;
            continue;
        }
        let mut buf = [0u8; 4];
        cur.push(ch.encode_utf8(&mut buf), i);
        i += ch.len_utf8();
    }
    out.push(cur);
    out
}

/// Parses a query file: one query per line, `//` and `/* */` comments (kept
/// as the comment of the query they precede or share a line with; a blank
/// line drops the comments before it), `\` at the end of a line continues
/// the query on the next line, blank lines are skipped.
///
/// # Errors
/// Every query that fails to parse, each diagnostic with the query's
/// [`ModelPath::query`] index and a [`SourceLocation`] (file [`QUERY_FILE`],
/// line and column of the offending token).
///
/// ```
/// use plp_core::query::parse_queries;
/// let file = "\
/// // the door is crossed in time, most of the time
/// Pr[<=100](<> door_crossed) >= 0.9
///
/// E<> door_script.done && \\
///     !door_open   /* closed again */
/// ";
/// let entries = parse_queries(file).unwrap();
/// assert_eq!(entries.len(), 2);
/// assert_eq!(entries[0].comment.as_deref(), Some("the door is crossed in time, most of the time"));
/// assert_eq!(entries[1].query.to_string(), "E<> door_script.done && !door_open");
/// assert_eq!(entries[1].comment.as_deref(), Some("closed again"));
/// assert_eq!(entries[1].line, 4);
///
/// let err = parse_queries("E<> a\n\nA[] b &&\n").unwrap_err();
/// let source = err.0[0].source.as_ref().unwrap();
/// assert_eq!((source.line, source.column), (3, 9));
/// ```
pub fn parse_queries(text: &str) -> Result<Vec<QueryEntry>, Diagnostics> {
    let mut errors = Diagnostics::new();
    let lines = logical_lines(text, &mut errors);
    let mut entries = Vec::new();
    let mut pending: Vec<String> = Vec::new();
    let mut index = 0;
    for logical in lines {
        let lead = logical.code.len() - logical.code.trim_start().len();
        let trimmed = logical.code.trim();
        if trimmed.is_empty() {
            if logical.comments.is_empty() {
                pending.clear();
            } else {
                pending.extend(logical.comments);
            }
            continue;
        }
        let offset_of = |i: usize| -> usize {
            logical
                .offsets
                .get(lead + i)
                .copied()
                .or_else(|| logical.offsets.get(lead + trimmed.len() - 1).map(|o| o + 1))
                .unwrap_or(0)
        };
        let start = offset_of(0);
        match parse_query(trimmed) {
            Ok(query) => {
                let mut comments = std::mem::take(&mut pending);
                comments.extend(logical.comments);
                entries.push(QueryEntry {
                    query,
                    comment: (!comments.is_empty()).then(|| comments.join("\n")),
                    line: location(text, start).line,
                });
            }
            Err(d) => {
                pending.clear();
                let at = d.span.map_or(start, |s| offset_of(s.start));
                errors.push(d.at(ModelPath::query(index)).in_file(location(text, at)));
            }
        }
        index += 1;
    }
    errors.into_result(entries)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::query::SymbolicQuery;

    #[test]
    fn comments_continuations_and_blank_lines() {
        let file = "/* Queries for the door example.\n * Written by hand. */\n\n\
                    // reachability\nE<> door_script.done\n\
                    A[] !deadlock // no deadlock\n\
                    \n\n\
                    /* leads */ open_door.running \\  \n  --> open_door.succeeded || \\\n open_door.failed\n\
                    simulate [<=100; 2] {x}";
        let entries = parse_queries(file).expect("parses");
        let shown: Vec<(String, Option<&str>, usize)> = entries
            .iter()
            .map(|e| (e.query.to_string(), e.comment.as_deref(), e.line))
            .collect();
        assert_eq!(
            shown,
            vec![
                ("E<> door_script.done".into(), Some("reachability"), 5),
                ("A[] !deadlock".into(), Some("no deadlock"), 6),
                (
                    "open_door.running --> open_door.succeeded || open_door.failed".into(),
                    Some("leads"),
                    9
                ),
                ("simulate [<=100; 2] {x}".into(), None, 12),
            ]
        );
        assert!(matches!(
            entries[2].query,
            Query::Symbolic(SymbolicQuery::LeadsTo { .. })
        ));
    }

    #[test]
    fn every_bad_query_is_reported_with_its_line() {
        let file = "E<> ok\nE<>\n  Pr[<=10](<> deadlock)\nA[] ok\nA[] a && \\\n   (b || c\n";
        let err = parse_queries(file).expect_err("three bad queries");
        let found: Vec<(Code, usize, usize, ModelPath)> = err
            .iter()
            .map(|d| {
                let s = d.source.clone().expect("located");
                (d.code, s.line, s.column, d.path.clone())
            })
            .collect();
        assert_eq!(
            found,
            vec![
                (Code::QuerySyntax, 2, 4, ModelPath::query(1)),
                (Code::MisplacedDeadlock, 3, 15, ModelPath::query(2)),
                (Code::QuerySyntax, 6, 11, ModelPath::query(4)),
            ]
        );
    }

    #[test]
    fn unterminated_comment_and_stray_backslash() {
        let err = parse_queries("E<> a /* oops\nE<> b").expect_err("unterminated");
        assert_eq!(err.0[0].code, Code::QuerySyntax);
        assert_eq!(err.0[0].source.as_ref().map(|s| s.column), Some(7));
        let err = parse_queries("E<> a \\ b").expect_err("stray backslash");
        assert_eq!(err.0[0].source.as_ref().map(|s| s.column), Some(7));
        assert!(parse_queries("").expect("empty file").is_empty());
        assert!(
            parse_queries("\n  \n// only a comment\n")
                .expect("no queries")
                .is_empty()
        );
    }
}
