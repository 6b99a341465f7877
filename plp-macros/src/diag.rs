//! Error accumulation for the macros ([`Ctxt`]): every problem becomes a spanned
//! `compile_error!`, all of them at once (serde_derive's habit), with "did you
//! mean" hints for misspelt keys.

use proc_macro2::{Span, TokenStream};

/// The problems found while expanding one macro invocation (serde_derive's
/// `Ctxt`): errors are recorded as they are found, and [`Ctxt::check`] must
/// be called before the context is dropped, to turn them into one
/// [`syn::Error`]. Dropping an unchecked context panics (outside of a
/// panic), so no error can be forgotten on some early return.
pub struct Ctxt {
    /// `None` once checked.
    errors: Option<Vec<syn::Error>>,
}

impl Ctxt {
    /// A context with no errors yet.
    pub fn new() -> Ctxt {
        Ctxt {
            errors: Some(Vec::new()),
        }
    }

    /// The errors so far; a context is never used after it was checked.
    fn errors(&mut self) -> &mut Vec<syn::Error> {
        self.errors.get_or_insert_with(Vec::new)
    }

    /// Records an error at a span.
    pub fn at(&mut self, span: Span, message: impl std::fmt::Display) {
        self.errors().push(syn::Error::new(span, message));
    }

    /// Records a syn error.
    pub fn push(&mut self, e: syn::Error) {
        self.errors().push(e);
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// How many errors were recorded.
    pub fn len(&self) -> usize {
        self.errors.as_ref().map_or(0, Vec::len)
    }

    /// Consumes the context: `Ok` if nothing was recorded, else every error
    /// combined into one, in the order they were found.
    pub fn check(mut self) -> Result<(), syn::Error> {
        let mut errors = self.errors.take().unwrap_or_default().into_iter();
        let Some(mut combined) = errors.next() else {
            return Ok(());
        };
        for e in errors {
            combined.combine(e);
        }
        Err(combined)
    }

    /// Runs `f` with a context of its own whose errors are dropped: for a
    /// trial reading (is this value a number?) whose failure is no mistake
    /// of the user's.
    pub fn quietly<T>(f: impl FnOnce(&mut Ctxt) -> T) -> T {
        let mut scratch = Ctxt::new();
        let out = f(&mut scratch);
        scratch.errors = None;
        out
    }

    /// Consumes the context: its errors as `compile_error!` invocations
    /// (nothing when there are none).
    pub fn into_compile_errors(self) -> TokenStream {
        self.check()
            .err()
            .map(|e| e.to_compile_error())
            .unwrap_or_default()
    }
}

impl Drop for Ctxt {
    fn drop(&mut self) {
        if self.errors.is_some() && !std::thread::panicking() {
            panic!("plp-macros: a Ctxt was dropped without being checked");
        }
    }
}

/// "unknown key `x`", with a hint.
pub fn unknown_key(errors: &mut Ctxt, span: Span, what: &str, word: &str, known: &[&str]) {
    let hint = match plp_core::suggest::suggest(word, known.iter().copied()) {
        Some(s) => format!("; did you mean `{s}`?"),
        None => format!("; expected one of: {}", known.join(", ")),
    };
    errors.at(span, format!("unknown {what} `{word}`{hint}"));
}

/// A `plp-core` diagnostic as a compile-error message: the message with its
/// code, then the hint.
pub fn render(d: &plp_core::Diagnostic) -> String {
    let mut s = format!("{} [{}]", d.message, d.code);
    if let Some(h) = &d.help {
        s.push_str("\n  = help: ");
        s.push_str(h);
    }
    s
}

/// `const _: () = if let Some(m) = check { panic!(m) };` at `span`: a
/// check across items, evaluated by rustc, whose message (a `Msg`) it
/// reports at the user's token.
pub fn panic_if(
    span: proc_macro2::Span,
    check: proc_macro2::TokenStream,
) -> proc_macro2::TokenStream {
    quote::quote_spanned! {span=>
        const _: () = if let ::core::option::Option::Some(m) = #check {
            ::core::panic!("{}", m.as_str())
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_combines_the_errors_in_order() {
        let mut c = Ctxt::new();
        assert!(c.is_empty());
        c.at(Span::call_site(), "first");
        c.push(syn::Error::new(Span::call_site(), "second"));
        assert_eq!(c.len(), 2);
        let e = c.check().expect_err("two errors were recorded");
        let messages: Vec<String> = e.into_iter().map(|e| e.to_string()).collect();
        assert_eq!(messages, ["first", "second"]);
    }

    #[test]
    fn check_without_errors_is_ok() {
        assert!(Ctxt::new().check().is_ok());
        assert!(Ctxt::new().into_compile_errors().is_empty());
    }

    #[test]
    fn quietly_drops_its_errors() {
        let n = Ctxt::quietly(|c| {
            c.at(Span::call_site(), "not the user's");
            c.len()
        });
        assert_eq!(n, 1);
    }

    #[test]
    #[should_panic(expected = "dropped without being checked")]
    fn an_unchecked_context_panics() {
        let mut c = Ctxt::new();
        c.at(Span::call_site(), "forgotten");
    }
}
