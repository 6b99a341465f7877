//! Error collection for the macros: every problem becomes a spanned
//! `compile_error!`, all of them at once (serde_derive's habit), with "did you
//! mean" hints for misspelt keys.

use proc_macro2::{Span, TokenStream};

/// The problems found so far.
#[derive(Default)]
pub struct Errors {
    errors: Vec<syn::Error>,
}

impl Errors {
    /// Records an error at a span.
    pub fn at(&mut self, span: Span, message: impl std::fmt::Display) {
        self.errors.push(syn::Error::new(span, message));
    }

    /// Records a syn error.
    pub fn push(&mut self, e: syn::Error) {
        self.errors.push(e);
    }

    /// Whether nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.errors.is_empty()
    }

    /// How many errors were recorded.
    pub fn len(&self) -> usize {
        self.errors.len()
    }

    /// The errors as `compile_error!` invocations.
    pub fn to_compile_errors(&self) -> TokenStream {
        self.errors
            .iter()
            .map(syn::Error::to_compile_error)
            .collect()
    }
}

/// "unknown key `x`", with a hint.
pub fn unknown_key(errors: &mut Errors, span: Span, what: &str, word: &str, known: &[&str]) {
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
