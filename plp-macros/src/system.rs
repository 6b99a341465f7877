//! `system! { … }`: world + PLPs + graphs → `fn name() -> System`, the
//! compile-time checks across the items it lists (const blocks over their
//! `__META` descriptions), and `#[verify(…)]` attributes → `#[test]`
//! functions that run the built-in statistical checker with a fixed seed.
//!
//! ```text
//! plp::system! {
//!     /// Doc of the system.
//!     #[verify("Pr[<=30](<> robot_location == target) >= 0.7")]
//!     #[verify(estimate = "Pr[<=30](<> cross_door.done)", within = 0.7..=0.8, seed = 3)]
//!     pub fn door_crossing {
//!         world: Door,
//!         plps: [move_to, is_door_open, open_door],
//!         graphs: [cross_door],
//!     }
//! }
//! ```

use proc_macro2::TokenStream;
use quote::{format_ident, quote, quote_spanned};
use syn::parse::{ParseStream, Parser};
use syn::punctuated::Punctuated;
use syn::spanned::Spanned;
use syn::{Expr, Ident, Lit, Token};

use crate::args::{ArgValue, doc_of};
use crate::diag::{Ctxt, unknown_key};
use crate::expr;

struct Verify {
    query: syn::LitStr,
    within: Option<(expr::Num, expr::Num)>,
    seed: u64,
}

fn verify(attr: &syn::Attribute, errors: &mut Ctxt) -> Option<Verify> {
    let tokens = match &attr.meta {
        syn::Meta::List(l) => l.tokens.clone(),
        _ => {
            errors.at(
                attr.span(),
                "write `#[verify(\"Pr[<=60](<> done) >= 0.9\")]`",
            );
            return None;
        }
    };
    let mut query = None;
    let mut within = None;
    let mut estimate = false;
    let mut seed = 1;
    let items = (|input: ParseStream| {
        let mut out = Vec::new();
        if input.peek(syn::LitStr) {
            out.push((
                None,
                Expr::Lit(syn::ExprLit {
                    attrs: vec![],
                    lit: Lit::Str(input.parse()?),
                }),
            ));
            if !input.is_empty() {
                input.parse::<Token![,]>()?;
            }
        }
        let rest = Punctuated::<crate::args::Arg, Token![,]>::parse_terminated(input)?;
        for a in rest {
            match a.value {
                ArgValue::Eq(e) => out.push((Some(a.key), e)),
                _ => return Err(syn::Error::new(a.key.span(), "write `key = value`")),
            }
        }
        Ok(out)
    })
    .parse2(tokens);
    let items = match items {
        Ok(i) => i,
        Err(e) => {
            errors.push(e);
            return None;
        }
    };
    for (k, v) in items {
        let key = k.as_ref().map(|k| k.to_string());
        match (key.as_deref(), &v) {
            (
                None | Some("query"),
                Expr::Lit(syn::ExprLit {
                    lit: Lit::Str(s), ..
                }),
            ) => query = Some(s.clone()),
            (
                Some("estimate"),
                Expr::Lit(syn::ExprLit {
                    lit: Lit::Str(s), ..
                }),
            ) => {
                query = Some(s.clone());
                estimate = true;
            }
            (Some("within"), Expr::Range(r)) => {
                if let (Some(lo), Some(hi)) = (&r.start, &r.end)
                    && let (Some(lo), Some(hi)) = (expr::num(lo, errors), expr::num(hi, errors))
                {
                    within = Some((lo, hi));
                } else {
                    errors.at(v.span(), "write `within = 0.8..=1.0`");
                }
            }
            (
                Some("seed"),
                Expr::Lit(syn::ExprLit {
                    lit: Lit::Int(i), ..
                }),
            ) => match i.base10_parse() {
                Ok(s) => seed = s,
                Err(e) => errors.push(e),
            },
            (Some(k), _) => unknown_key(
                errors,
                v.span(),
                "verify option",
                k,
                &["estimate", "within", "seed", "query"],
            ),
            (None, _) => errors.at(v.span(), "expected the query text"),
        }
    }
    let Some(query) = query else {
        errors.at(
            attr.span(),
            "`#[verify]` needs a query: `#[verify(\"Pr[<=60](<> done) >= 0.9\")]`",
        );
        return None;
    };
    if estimate && within.is_none() {
        errors.at(
            query.span(),
            "an estimate needs the interval it must fall in: `within = 0.8..=1.0`",
        );
        return None;
    }
    if let Err(d) = plp_core::parse_query(&query.value()) {
        errors.at(query.span(), crate::diag::render(&d));
        return None;
    }
    Some(Verify {
        query,
        within,
        seed,
    })
}

/// The compile-time checks across the items the system lists, each a
/// const block spanned at the item's entry in `plps: […]` / `graphs: […]`:
/// distinct names (PLP0104), one world (PLP0602), every PLP a graph runs or
/// a PLP names as a concurrent module listed (PLP0601), and, for the items
/// that name no world (rustc and `with_world!` checked the others), their
/// names (PLP0002, PLP0004) and resources (PLP0115, PLP0121) against the
/// system's world.
fn cross_checks(
    system: &str,
    world: Option<&syn::Path>,
    plps: &[Expr],
    graphs: &[Expr],
) -> TokenStream {
    let (world_id, resources, world_names) = match world {
        Some(w) => (
            quote_spanned!(w.span()=> ::core::option::Option::Some(<#w as ::plp::__private::World>::ID)),
            quote_spanned!(w.span()=> <#w as ::plp::__private::World>::RESOURCES),
            quote_spanned!(w.span()=> <#w as ::plp::__private::World>::NAMES),
        ),
        None => (
            quote!(::core::option::Option::None),
            quote!(&[]),
            quote!(::plp::__private::Names {
                world: ::core::option::Option::None,
                variables: &[],
                constants: &[]
            }),
        ),
    };
    let names: Vec<TokenStream> = plps.iter().map(|p| quote!(#p::NAME)).collect();
    // An entry listed a second time is reported as such, and checked once.
    let firsts = |items: &[Expr]| -> Vec<Expr> {
        let mut seen: Vec<String> = Vec::new();
        let mut out = Vec::new();
        for e in items {
            let key = quote!(#e).to_string();
            if !seen.contains(&key) {
                seen.push(key);
                out.push(e.clone());
            }
        }
        out
    };
    let (plps, graphs) = (&firsts(plps), &firsts(graphs));
    let mut out = Vec::new();
    for (what, items) in [("PLP", plps), ("control graph", graphs)] {
        for i in 0..items.len() {
            for j in 0..i {
                let (a, b) = (&items[i], &items[j]);
                out.push(crate::diag::panic_if(
                    a.span(),
                    quote!(::plp::__private::distinct_names(#what, #a::NAME, #b::NAME)),
                ));
            }
        }
    }
    for p in plps.iter() {
        out.push(crate::diag::panic_if(
            p.span(),
            quote!(::plp::__private::same_world("PLP", #p::NAME, #p::__META.world, #system, #world_id)),
        ));
        out.push(crate::diag::panic_if(
            p.span(),
            quote!(::plp::__private::modules_listed(&#p::__META, &[#(#names),*], #system)),
        ));
        out.push(crate::diag::panic_if(
            p.span(),
            quote!(::plp::__private::resources_declared(&#p::__META, #world_id, #resources)),
        ));
        out.push(crate::diag::panic_if(
            p.span(),
            quote!(::plp::__private::plp_names_declared(&#p::__META, &#world_names)),
        ));
    }
    for g in graphs.iter() {
        out.push(crate::diag::panic_if(
            g.span(),
            quote!(::plp::__private::same_world("control graph", #g::NAME, #g::__META.world, #system, #world_id)),
        ));
        out.push(crate::diag::panic_if(
            g.span(),
            quote!(::plp::__private::graph_plps_listed(&#g::__META, &[#(#names),*], #system)),
        ));
        out.push(crate::diag::panic_if(
            g.span(),
            quote!(::plp::__private::graph_names_declared(&#g::__META, &#world_names)),
        ));
    }
    quote!(#(#out)*)
}

/// The whole expansion of `system!`.
pub fn expand(input: TokenStream) -> TokenStream {
    let head = |input: ParseStream| {
        let attrs = input.call(syn::Attribute::parse_outer)?;
        let vis: syn::Visibility = input.parse()?;
        if input.peek(Token![fn]) {
            input.parse::<Token![fn]>()?;
        }
        let ident: Ident = input.parse()?;
        let body;
        syn::braced!(body in input);
        let fields = Punctuated::<(Ident, Expr), Token![,]>::parse_terminated_with(&body, |i| {
            let k: Ident = i.parse()?;
            i.parse::<Token![:]>()?;
            Ok((k, i.parse()?))
        })?;
        Ok((attrs, vis, ident, fields))
    };
    let (attrs, vis, ident, fields) = match head.parse2(input) {
        Ok(h) => h,
        Err(e) => return e.to_compile_error(),
    };
    let mut errors = Ctxt::new();
    let mut world = None;
    let mut plps = Vec::new();
    let mut graphs = Vec::new();
    let mut name = ident.to_string();
    for (k, v) in fields {
        match (k.to_string().as_str(), v) {
            ("world", Expr::Path(p)) => world = Some(p.path),
            ("plps", Expr::Array(a)) => plps.extend(a.elems),
            ("graphs", Expr::Array(a)) => graphs.extend(a.elems),
            (
                "name",
                Expr::Lit(syn::ExprLit {
                    lit: Lit::Str(s), ..
                }),
            ) => name = s.value(),
            (ks, _) => unknown_key(
                &mut errors,
                k.span(),
                "system field",
                ks,
                &["world", "plps", "graphs", "name"],
            ),
        }
    }
    let mut seen: Vec<String> = Vec::new();
    for p in plps.iter().chain(&graphs) {
        let key = quote!(#p).to_string();
        if seen.contains(&key) {
            errors.at(
                p.span(),
                format!(
                    "`{key}` is listed twice [{}]\n  = help: remove one of them",
                    plp_core::Code::DuplicateName
                ),
            );
        }
        seen.push(key);
    }
    let mut tests = Vec::new();
    let mut doc_attrs = Vec::new();
    for a in &attrs {
        if a.path().is_ident("verify") {
            if let Some(v) = verify(a, &mut errors) {
                tests.push(v);
            }
        } else {
            doc_attrs.push(a.clone());
        }
    }
    let doc = doc_of(&attrs);
    let checks = cross_checks(&name, world.as_ref(), &plps, &graphs);
    let world = world
        .map(|w| quote_spanned!(w.span()=> let b = <#w as ::plp::__private::World>::declare(b);));
    let plp_calls = plps
        .iter()
        .map(|p| quote_spanned!(p.span()=> .plp(#p::plp())));
    let graph_calls = graphs
        .iter()
        .map(|g| quote_spanned!(g.span()=> .graph(#g::graph())));
    let test_fns = tests.iter().enumerate().map(|(i, v)| {
        let f = format_ident!("{}_verify_{}", ident, i);
        let q = &v.query;
        let seed = v.seed;
        let call = match &v.within {
            Some((lo, hi)) => {
                let (lo, hi) = (lo.f64_lit(), hi.f64_lit());
                quote!(::plp::__private::estimate(&#ident(), #q, #lo, #hi, #seed))
            }
            None => quote!(::plp::__private::verify(&#ident(), #q, #seed)),
        };
        let tdoc = format!(
            "Checks `{}` on the system `{name}` (generated by `#[verify]`).",
            q.value()
        );
        quote_spanned! {q.span()=>
            #[doc = #tdoc]
            #[test]
            fn #f() { #call; }
        }
    });
    let valid_test = format_ident!("{}_is_valid", ident);
    let errs = errors.into_compile_errors();
    quote! {
        #errs
        #(#doc_attrs)*
        #vis fn #ident() -> ::plp::__private::System {
            let b = ::plp::__private::System::builder(#name).doc(#doc);
            #world
            ::plp::__private::finish_system(b #(#plp_calls)* #(#graph_calls)*)
        }
        #checks
        /// The assembled system passes `plp-core` validation (generated by `system!`).
        #[test]
        fn #valid_test() { let _ = #ident(); }
        #(#test_fns)*
    }
}
