//! The key grammar shared by every attribute: `key`, `key = expr`, `key(…)`,
//! separated by commas. The contents of `key(…)` are kept as tokens and read
//! by the key's own parser.

use proc_macro2::{Span, TokenStream};
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{Expr, Ident, Token};

/// One argument of an attribute.
#[derive(Clone)]
pub struct Arg {
    /// The key.
    pub key: Ident,
    /// What follows it.
    pub value: ArgValue,
}

/// What follows a key.
#[derive(Clone)]
pub enum ArgValue {
    /// Nothing: a flag or a kind (`achieve`, `initially_true`).
    Flag,
    /// `= expr`.
    Eq(Expr),
    /// `(tokens)`, with the span of the parentheses.
    List(TokenStream, Span),
}

impl Arg {
    /// The span of the whole argument's key.
    pub fn span(&self) -> Span {
        self.key.span()
    }
}

impl Parse for Arg {
    fn parse(input: ParseStream) -> syn::Result<Arg> {
        let key: Ident = input.call(syn::ext::IdentExt::parse_any)?;
        let value = if input.peek(Token![=]) {
            input.parse::<Token![=]>()?;
            ArgValue::Eq(input.parse()?)
        } else if input.peek(syn::token::Paren) {
            let content;
            let p = syn::parenthesized!(content in input);
            ArgValue::List(content.parse()?, p.span.join())
        } else {
            ArgValue::Flag
        };
        Ok(Arg { key, value })
    }
}

/// A comma-separated list of arguments.
#[derive(Default, Clone)]
pub struct Args(pub Vec<Arg>);

impl Args {
    /// Parses the arguments one by one, each up to the next top-level
    /// comma: an argument with a syntax error is reported and left out, and
    /// the others are kept, so that one typo costs one error and the item
    /// is still generated from the rest.
    pub fn recover(tokens: TokenStream, errors: &mut crate::diag::Ctxt) -> Args {
        let mut chunks = vec![TokenStream::new()];
        for t in tokens {
            match &t {
                proc_macro2::TokenTree::Punct(p) if p.as_char() == ',' => {
                    chunks.push(TokenStream::new());
                }
                _ => {
                    if let Some(c) = chunks.last_mut() {
                        c.extend([t]);
                    }
                }
            }
        }
        let one = |input: ParseStream| {
            let arg: Arg = input.parse()?;
            if !input.is_empty() {
                return Err(input.error("expected `,`"));
            }
            Ok(arg)
        };
        let mut args = Vec::new();
        for chunk in chunks.into_iter().filter(|c| !c.is_empty()) {
            match syn::parse::Parser::parse2(one, chunk) {
                Ok(a) => args.push(a),
                Err(e) => errors.push(e),
            }
        }
        Args(args)
    }
}

impl Parse for Args {
    fn parse(input: ParseStream) -> syn::Result<Args> {
        let list = Punctuated::<Arg, Token![,]>::parse_terminated(input)?;
        Ok(Args(list.into_iter().collect()))
    }
}

/// One entry of a "given" list: `if cond => value` or a plain `value`.
pub struct Case {
    /// The condition, when there is one.
    pub when: Option<Expr>,
    /// The value.
    pub value: Expr,
}

impl Parse for Case {
    fn parse(input: ParseStream) -> syn::Result<Case> {
        if input.peek(Token![if]) {
            input.parse::<Token![if]>()?;
            let when = Expr::parse_without_eager_brace(input)?;
            input.parse::<Token![=>]>()?;
            Ok(Case {
                when: Some(when),
                value: input.parse()?,
            })
        } else {
            Ok(Case {
                when: None,
                value: input.parse()?,
            })
        }
    }
}

/// Parses `a, b, c` of some item type from tokens.
pub fn list<T: Parse>(tokens: &TokenStream) -> syn::Result<Vec<T>> {
    let p = Punctuated::<T, Token![,]>::parse_terminated;
    Ok(syn::parse::Parser::parse2(p, tokens.clone())?
        .into_iter()
        .collect())
}

/// The doc comment of an item: its `#[doc = "…"]` lines, trimmed and joined.
pub fn doc_of(attrs: &[syn::Attribute]) -> String {
    let mut lines = Vec::new();
    for a in attrs {
        if !a.path().is_ident("doc") {
            continue;
        }
        if let syn::Meta::NameValue(nv) = &a.meta
            && let Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s),
                ..
            }) = &nv.value
        {
            lines.push(s.value());
        }
    }
    let text: Vec<String> = lines
        .iter()
        .map(|l| l.strip_prefix(' ').unwrap_or(l).to_string())
        .collect();
    text.join("\n").trim().to_string()
}

/// A path written at the attribute's site, as seen from code generated one
/// module deeper (inside the PLP's module or its sibling module).
pub fn rebase(path: &syn::Path) -> TokenStream {
    let first = path.segments.first().map(|s| s.ident.to_string());
    match (path.leading_colon.is_some(), first.as_deref()) {
        (true, _) | (false, Some("crate")) => quote::quote!(#path),
        (false, Some("self")) => {
            let rest = path.segments.iter().skip(1);
            quote::quote!(super #(:: #rest)*)
        }
        _ => quote::quote!(super :: #path),
    }
}
