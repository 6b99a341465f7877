//! Name resolution for queries: every name a query reads must be known to the
//! model; unknown ones are reported with the nearest known name.

use super::{Part, Query};
use crate::diagnostic::{Code, Diagnostic, Diagnostics, TextSpan};
use crate::expr::lex::{Tok, tokenize};

impl Query {
    /// Reports every name of the query (see [`Query::names`]) that `known`
    /// rejects, as a [`Code::UnknownQueryName`] error with a span into the
    /// printed query and, when one of `candidates` is close enough (edit
    /// distance), a "did you mean" hint.
    ///
    /// ```
    /// use plp_core::query::Query;
    /// use plp_core::Code;
    /// let q: Query = "Pr[<=100](<> open_door.succeded && door_open) >= 0.9".parse().unwrap();
    /// let names = ["door_open", "open_door.succeeded", "open_door.failed"];
    /// let found = q.check_names(&|n| names.contains(&n), &names);
    /// assert_eq!(found.len(), 1);
    /// let d = &found.0[0];
    /// assert_eq!(d.code, Code::UnknownQueryName);
    /// assert_eq!(d.column(), Some(14));
    /// assert_eq!(d.help.as_deref(), Some("did you mean `open_door.succeeded`?"));
    /// ```
    pub fn check_names(&self, known: &dyn Fn(&str) -> bool, candidates: &[&str]) -> Diagnostics {
        let text = self.to_string();
        let tokens = tokenize(&text).unwrap_or_default();
        let mut out = Diagnostics::new();
        for name in self.names() {
            if known(name) {
                continue;
            }
            let is_clock = self
                .parts()
                .iter()
                .any(|p| matches!(p, Part::Clock(c) if *c == name));
            let what = if is_clock { "clock" } else { "name" };
            let mut d = Diagnostic::error(
                Code::UnknownQueryName,
                format!("unknown {what} `{name}` in query"),
            );
            let span = tokens.iter().enumerate().find_map(|(i, t)| {
                let Tok::Ident(w) = &t.tok else { return None };
                if w != name {
                    return None;
                }
                let next = tokens.get(i + 1);
                let prev = i.checked_sub(1).and_then(|j| tokens.get(j));
                let head = ["E", "A", "Pr", "simulate"].contains(&w.as_str())
                    && next.is_some_and(|n| ["<>", "[]", "[", "<"].iter().any(|s| n.is(s)));
                let aggregate = ["max", "min"].contains(&w.as_str())
                    && next.is_some_and(|n| n.is(":"))
                    && prev.is_some_and(|p| p.is("("));
                (!head && !aggregate).then_some(t.span)
            });
            if let Some(span) = span {
                d = d.in_text(text.clone(), span);
            } else {
                d = d.in_text(text.clone(), TextSpan::new(0, text.len()));
            }
            let help = crate::suggest::hint(
                name,
                candidates.iter().copied(),
                "a query reads variables and constants, `plp.succeeded`, `plp.failed`, \
                 `plp.running`, `node.done`, `graph.done`, or a location `automaton.location`",
            );
            out.push(d.with_help(help));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_unknown_name_is_reported_once_with_its_span() {
        let q: Query = "simulate [t<=5; 2] {x, max} : 1 : x > y"
            .parse()
            .expect("parses");
        let found = q.check_names(&|n| n == "y", &["y", "xx"]);
        let names: Vec<_> = found.iter().map(|d| d.message.clone()).collect();
        assert_eq!(
            names,
            [
                "unknown clock `t` in query",
                "unknown name `x` in query",
                "unknown name `max` in query"
            ]
        );
        assert_eq!(found.0[0].column(), Some(11));
        assert_eq!(found.0[1].column(), Some(21));
        assert_eq!(found.0[2].column(), Some(24));
        // One letter is too short to guess from.
        assert!(
            !found.0[1]
                .help
                .as_deref()
                .unwrap_or("")
                .contains("did you mean")
        );
        assert!(
            found.0[0]
                .help
                .as_deref()
                .unwrap_or("")
                .contains("plp.succeeded")
        );
        let e: Query = "E[<=1; 2](max: max)".parse().expect("parses");
        let found = e.check_names(&|_| false, &[]);
        assert_eq!(found.0[0].column(), Some(16));
    }
}
