//! `with_world!` (hidden): the second stage of `#[plp(world = …)]` and
//! `control_graph!`. The world's callback macro prepends its fields to the
//! payload; this generates a never-called function where the fields (and the
//! PLP's parameters) are local variables and every condition, assignment and
//! binding is written out, so that rustc checks names and types against the
//! world at the user's own tokens.

use proc_macro2::{Delimiter, Span, TokenStream, TokenTree};
use quote::{quote, quote_spanned};
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{Ident, Token, braced};

struct Field {
    name: Ident,
    ty: syn::Type,
}

impl Parse for Field {
    fn parse(input: ParseStream) -> syn::Result<Field> {
        let name = input.parse()?;
        input.parse::<Token![:]>()?;
        Ok(Field {
            name,
            ty: input.parse()?,
        })
    }
}

struct Input {
    fields: Vec<Field>,
    params: Vec<Field>,
    conds: Vec<TokenStream>,
    stmts: Vec<TokenStream>,
}

fn keyword(input: ParseStream, word: &str) -> syn::Result<()> {
    let id: Ident = input.parse()?;
    if id != word {
        return Err(syn::Error::new(id.span(), format!("expected `{word}`")));
    }
    Ok(())
}

fn parse_fields(input: ParseStream, word: &str) -> syn::Result<Vec<Field>> {
    keyword(input, word)?;
    let c;
    braced!(c in input);
    Ok(Punctuated::<Field, Token![,]>::parse_terminated(&c)?
        .into_iter()
        .collect())
}

fn groups(input: ParseStream, word: &str) -> syn::Result<Vec<TokenStream>> {
    keyword(input, word)?;
    let c;
    braced!(c in input);
    let ts: TokenStream = c.parse()?;
    Ok(ts
        .into_iter()
        .filter_map(|t| match t {
            TokenTree::Group(g) if g.delimiter() == Delimiter::Brace => Some(g.stream()),
            _ => None,
        })
        .collect())
}

impl Parse for Input {
    fn parse(input: ParseStream) -> syn::Result<Input> {
        let w;
        braced!(w in input);
        let fields = parse_fields(&w, "fields")?;
        input.parse::<Token![@]>()?;
        keyword(input, "check")?;
        let p;
        braced!(p in input);
        let params = parse_fields(&p, "params")?;
        let conds = groups(&p, "conds")?;
        let stmts = groups(&p, "stmts")?;
        Ok(Input {
            fields,
            params,
            conds,
            stmts,
        })
    }
}

fn first_span(ts: &[TokenStream]) -> Option<Span> {
    ts.iter()
        .find_map(|t| t.clone().into_iter().next().map(|t| t.span()))
}

/// Expands `with_world! { { fields {…} } @check { params {…} conds {…} stmts {…} } }`.
pub fn expand(input: TokenStream) -> TokenStream {
    let input: Input = match syn::parse2(input) {
        Ok(i) => i,
        Err(e) => return e.to_compile_error(),
    };
    let Some(user) = first_span(&input.conds).or_else(|| first_span(&input.stmts)) else {
        return TokenStream::new();
    };
    let locals = input.fields.iter().chain(&input.params).map(|f| {
        let name = Ident::new(&f.name.to_string(), user);
        let ty = &f.ty;
        quote_spanned!(user=> let mut #name: #ty = ::plp::__private::any();)
    });
    let conds = input.conds.iter().map(|c| {
        let span = c.clone().into_iter().next().map_or(user, |t| t.span());
        quote_spanned!(span=> let _: bool = #c;)
    });
    let stmts = input.stmts.iter().map(|s| quote!(#s;));
    let use_super = quote_spanned!(user=> #[allow(unused_imports)] use super::*;);
    quote! {
        #[doc(hidden)]
        #[allow(unused, unused_mut, unused_assignments, unreachable_code, non_snake_case, clippy::all)]
        fn __plp_check() {
            #use_super
            #(#locals)*
            #(#conds)*
            #(#stmts)*
        }
    }
}
