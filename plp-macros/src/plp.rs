//! `#[plp(kind, key = value, …)]`: parse → build and validate with the
//! `plp-core` builder → generate the item, its `plp()` function (the same
//! builder calls), its `__META` description for the graphs and systems that
//! use it, and the code rustc type-checks against the world.
//!
//! Parsing ([`parse`]) turns each key into steps through its row of the
//! [`keys`] table: a builder call with its span and the model path it
//! fills. The steps are applied twice, both from the row: here, to a real
//! `plp_core` builder whose diagnostics come back as spanned errors (the span
//! table maps each diagnostic's [`ModelPath`](plp_core::diagnostic::ModelPath) to the token that produced it);
//! and in the generated `plp()`, as the same method calls.

use proc_macro2::{Span, TokenStream};
use quote::{format_ident, quote};
use syn::spanned::Spanned;
use syn::{Expr, Ident, Item};

use plp_core::diagnostic::{Code, Diagnostics, PathItem};
use plp_core::model::{ParameterKind, Plp, PlpKind};

use crate::args::{Args, doc_of, rebase};
use crate::diag::Ctxt;
use crate::expr::{self, Num};
use crate::values;

mod keys;
mod parse;

use keys::{Payload, Step};

/// What rustc should check against the world, in the PLP's scope.
#[derive(Clone)]
pub enum Check {
    /// A condition: `let _: bool = e;`.
    Cond(Expr),
    /// An assignment or effect statement: `e;`.
    Stmt(Expr),
    /// The observation target: must be assignable from the ground truth.
    Output(Ident, Option<Expr>),
}

/// A parsed `#[plp]` attribute.
pub struct PlpDef {
    pub kind: PlpKind,
    pub kind_span: Span,
    pub name: String,
    pub world: Option<syn::Path>,
    pub steps: Vec<Step>,
    /// Span table: model path below the PLP → the token that produced it.
    pub spans: Vec<(Vec<PathItem>, Span)>,
    pub checks: Vec<Check>,
    /// Parameters: name, Rust type, kind.
    pub params: Vec<(Ident, TokenStream, ParameterKind)>,
    /// Required resources as written: name, quantity (`None`: exclusive).
    pub resources: Vec<(Ident, Option<Num>)>,
}

// ── in-macro validation ────────────────────────────────────────────────────

/// Builds the PLP with the `plp-core` builder, as the generated code will.
pub fn build(def: &PlpDef) -> (Plp, Diagnostics) {
    keys::build(def.kind, &def.name, &def.steps)
}

/// Codes that need the rest of the system (other PLPs, the world's
/// variables, resources, graphs): rustc checks names and types against the
/// world, `with_world!` constants and resources, `system!` (in const
/// blocks) what spans items; the generated `_is_valid` test the rest.
/// (An assignment to a read-only parameter, `InvalidAssignTarget`, is the
/// PLP's own business: its parameters are in the system validated here.)
pub const NEEDS_SYSTEM: &[Code] = &[
    Code::UnknownName,
    Code::TypeMismatch,
    Code::AssignToConstant,
    Code::UnknownPlp,
    Code::UnknownResource,
    Code::InvalidObservation,
    Code::NoControlGraph,
    Code::ConcurrentStart,
    Code::InvalidResourceUse,
    Code::TranslateExpr,
];

/// Validates the PLP alone: the builder's checks, then `plp-core`
/// validation of a system holding this PLP, keeping the findings that do
/// not depend on the rest of the system.
///
/// The system also holds a stand-in for each PLP named in `parallel(…)` /
/// `mutex(…)` and each resource the PLP requires (with a capacity no
/// requirement reaches), so that the rules about them that are the PLP's own
/// (a module both parallel and mutex, a parallel module of a complete mutex,
/// a quantity <= 0) are checked here; whether those PLPs and resources exist,
/// and the real capacities, are checked where the system is known
/// (`system!`, and `with_world!` for a PLP that names its world).
pub fn validate(def: &PlpDef, errors: &mut Ctxt, fallback: Span, skip_missing: bool) {
    let (plp, mut found) = build(def);
    let flagged: Vec<Vec<PathItem>> = found.iter().map(|d| d.path.0.clone()).collect();
    let mut plps = vec![plp.clone()];
    for m in &plp.concurrent_modules {
        let other = m.plp();
        if other != plp.name && !plps.iter().any(|p| p.name == other) {
            let mut stub = plp.clone();
            stub.name = other.to_string();
            stub.concurrent_modules.clear();
            stub.complete_mutex = false;
            plps.push(stub);
        }
    }
    let mut resources: Vec<plp_core::model::Resource> = Vec::new();
    for r in &plp.resources {
        if !resources.iter().any(|x| x.name == r.resource) {
            resources.push(plp_core::model::Resource {
                name: r.resource.clone(),
                capacity: Some(plp_core::Decimal::from_int(i64::MAX)),
                doc: String::new(),
            });
        }
    }
    let system = plp_core::model::System {
        plps,
        resources,
        ..Default::default()
    };
    let own = |d: &plp_core::Diagnostic| match d.path.0.first() {
        Some(PathItem::Plp(n)) => **n == *plp.name,
        Some(PathItem::Resource(_)) => false,
        _ => true,
    };
    for d in plp_core::validate::validate(&system) {
        let repeats =
            (1..=d.path.0.len()).any(|n| flagged.iter().any(|f| f.as_slice() == &d.path.0[..n]));
        if !repeats && own(&d) {
            found.push(d);
        }
    }
    let keep = |d: &&plp_core::Diagnostic| {
        d.is_error()
            && !NEEDS_SYSTEM.contains(&d.code)
            && !(skip_missing && d.code == Code::MissingField)
    };
    for d in found.iter().filter(keep) {
        let path = match d.path.0.first() {
            Some(PathItem::Plp(_)) => &d.path.0[1..],
            _ => &d.path.0[..],
        };
        let span = span_for(&def.spans, path).unwrap_or(fallback);
        let mut d = d.clone();
        if d.code == Code::MissingField {
            let key = match path.first() {
                Some(PathItem::Field(f)) if f == "runtime_success" => {
                    Some("runtime = uniform(lo, hi)")
                }
                Some(PathItem::Field(f)) if f == "maintained" => Some("maintained(condition)"),
                Some(PathItem::Field(f)) if f == "output" => Some("output = variable"),
                Some(PathItem::Field(f)) if f == "condition" => Some("condition(expression)"),
                _ => None,
            };
            if let Some(k) = key {
                d.help = Some(format!("add the key `{k}` to the attribute"));
            }
        }
        errors.at(span, crate::diag::render(&d));
    }
}

/// The span of the longest recorded prefix of `path`.
pub fn span_for(table: &[(Vec<PathItem>, Span)], path: &[PathItem]) -> Option<Span> {
    (1..=path.len()).rev().find_map(|n| {
        table
            .iter()
            .find(|(p, _)| p.as_slice() == &path[..n])
            .map(|(_, s)| *s)
    })
}

// ── code generation ────────────────────────────────────────────────────────

/// The items generated into the PLP's module: `NAME`, `plp()`, the hidden
/// `__Params` type (one `Param<i>` impl per parameter, for the type of each
/// binding) and `__META` description (for the compile-time checks of the
/// graphs and systems using the PLP), and, with a world, the check code.
fn generated(def: &PlpDef, valid: bool) -> TokenStream {
    let name = &def.name;
    let ctor = format_ident!("{}", def.kind.to_string(), span = def.kind_span);
    let steps = def.steps.iter().map(Step::tokens);
    let body = if valid {
        quote!(::plp::__private::finish_plp(::plp::__private::Plp::#ctor(NAME) #(#steps)*))
    } else {
        quote!(::plp::__private::invalid(NAME))
    };
    let param_impls = def.params.iter().enumerate().map(
        |(i, (_, t, _))| quote!(impl ::plp::__private::Param<#i> for __Params { type Ty = #t; }),
    );
    let meta = meta(def);
    let world = def.world.as_ref().map(|w| world_check(def, w));
    let outcomes = outcome_checks(def);
    quote! {
        #(#outcomes)*

        /// The name of this PLP in the model.
        pub const NAME: &str = #name;

        /// The Performance Level Profile of this component (generated by `#[plp]`).
        pub fn plp() -> ::plp::__private::Plp {
            #body
        }

        /// The PLP as the graphs that run it see it (types the bindings).
        #[doc(hidden)]
        pub struct __Params;

        impl __Params {
            /// The PLP's name.
            pub const NAME: &'static str = NAME;
            /// What the compile-time checks know of the PLP.
            pub const META: ::plp::__private::PlpMeta = __META;
        }

        #(#param_impls)*

        #meta

        #world
    }
}

/// The `__META` description of the PLP: what the compile-time checks of
/// graphs and systems know of it.
fn meta(def: &PlpDef) -> TokenStream {
    let param_names = def.params.iter().map(|(n, _, _)| n.to_string());
    let ranges = def.steps.iter().filter_map(|s| match &s.payload {
        Payload::Param { ty, .. } => Some(values::param_range(ty)),
        _ => None,
    });
    let required = def
        .params
        .iter()
        .filter(|p| p.2 == ParameterKind::Input)
        .map(|(n, _, _)| n.to_string());
    let modules = def.steps.iter().filter_map(|s| match &s.payload {
        Payload::Module(_, t) => Some(t),
        _ => None,
    });
    let resources = def.resources.iter().map(|(r, q)| {
        let r = r.to_string();
        let q = q.as_ref().map_or_else(
            || quote!(::core::option::Option::None),
            |q| {
                let q = values::quantity(&q.text);
                quote!(::core::option::Option::Some(#q))
            },
        );
        quote!(::plp::__private::ResourceUse { name: #r, quantity: #q })
    });
    let failures = build(def).0.failure_names();
    let params: Vec<String> = def.params.iter().map(|(n, _, _)| n.to_string()).collect();
    let mut access = expr::Access::default();
    for c in &def.checks {
        match c {
            Check::Cond(e) | Check::Stmt(e) => access.of(e),
            Check::Output(id, g) => {
                if id != "__plp_truth" {
                    access.writes.push(id.to_string());
                }
                if let Some(g) = g {
                    access.of(g);
                }
            }
        }
    }
    let access = access.without(&params);
    let (reads, writes) = (&access.reads, &access.writes);
    let world_id = def.world.as_ref().map_or_else(
        || quote!(::core::option::Option::None),
        |w| {
            let w = rebase(w);
            quote!(::core::option::Option::Some(#w!(@id)))
        },
    );
    quote! {
        /// What the compile-time checks of graphs and systems know of this PLP.
        #[doc(hidden)]
        pub const __META: ::plp::__private::PlpMeta = ::plp::__private::PlpMeta {
            name: NAME,
            params: &[#(#param_names),*],
            ranges: &[#(#ranges),*],
            required: &[#(#required),*],
            modules: &[#(#modules),*],
            resources: &[#(#resources),*],
            failures: &[#(#failures),*],
            reads: &[#(#reads),*],
            writes: &[#(#writes),*],
            world: #world_id,
        };
    }
}

/// The world's check of the PLP (`World! { @check { … } }`): its
/// conditions and statements, typed by rustc with the world's fields and
/// the PLP's parameters as locals.
fn world_check(def: &PlpDef, w: &syn::Path) -> TokenStream {
    let name = &def.name;
    let w = rebase(w);
    let params = def.params.iter().map(|(n, t, _)| quote!(#n: #t));
    let resources = def.resources.iter().map(|(r, q)| match q {
        None => quote!(#r),
        Some(q) => {
            let lit = syn::LitStr::new(&q.text, q.span);
            quote!(#r = #lit)
        }
    });
    let conds = def.checks.iter().filter_map(|c| match c {
        Check::Cond(e) => {
            // Outcomes of PLPs are checked below, not by the world.
            let mut e = e.clone();
            expr::take_outcomes(&mut e, &mut Vec::new());
            Some(quote!({ #e }))
        }
        _ => None,
    });
    let stmts = def.checks.iter().filter_map(|c| match c {
        Check::Stmt(e) => Some(quote!({ #e })),
        Check::Output(id, g) if id != "__plp_truth" => {
            let v = g
                .as_ref()
                .map_or_else(|| quote!(::plp::__private::any()), |g| quote!(#g));
            Some(quote!({ #id = #v }))
        }
        _ => None,
    });
    quote! {
        #w! { @check {
            plp { #name }
            params { #(#params,)* }
            resources { #(#resources,)* }
            conds { #(#conds)* }
            stmts { #(#stmts)* }
        } }
    }
}

/// Each outcome of a PLP its conditions read is one of that PLP's (PLP0002).
fn outcome_checks(def: &PlpDef) -> impl Iterator<Item = TokenStream> + '_ {
    def.checks.iter().flat_map(|c| {
        let mut found = Vec::new();
        if let Check::Cond(e) = c {
            expr::take_outcomes(&mut e.clone(), &mut found);
        }
        found.into_iter().map(|(plp, outcome)| {
            let based = rebase(&syn::Path::from(plp));
            let name = outcome.to_string();
            crate::diag::panic_if(
                outcome.span(),
                quote!(::plp::__private::outcome_named(&#based::__META, #name)),
            )
        })
    })
}

/// The whole expansion of `#[plp(…)]`.
pub fn expand(attr: TokenStream, item: TokenStream) -> TokenStream {
    let item: Item = match syn::parse2(item.clone()) {
        Ok(i) => i,
        Err(e) => return e.to_compile_error(),
    };
    let (ident, attrs, vis) = match &item {
        Item::Mod(m) if m.content.is_some() => (m.ident.clone(), &m.attrs, m.vis.clone()),
        Item::Fn(f) => (f.sig.ident.clone(), &f.attrs, f.vis.clone()),
        other => {
            let e = syn::Error::new(
                other.span(),
                "`#[plp]` goes on an inline module (`mod name { … }`) or a function",
            )
            .to_compile_error();
            return quote!(#e #item);
        }
    };
    let doc = doc_of(attrs);
    let mut errors = Ctxt::new();
    // An argument with a syntax error is left out; the item and its module
    // are still generated (as invalid), so that the graphs and systems using
    // the PLP report nothing more.
    let args = Args::recover(attr, &mut errors);
    let def = match parse::parse(args.clone(), &ident, doc, &mut errors) {
        Some(def) => {
            // Validate even after key errors (all errors at once), but leave
            // out missing fields then: a misspelt `runtim` would also report
            // "no runtime".
            let parse_failed = !errors.is_empty();
            validate(&def, &mut errors, def.kind_span, parse_failed);
            def
        }
        None => parse::stand_in(args, &ident),
    };
    let valid = errors.is_empty();
    let mut extra = errors.into_compile_errors();
    extra.extend(generated(&def, valid));
    match item {
        Item::Mod(mut m) => {
            if let Some((_, items)) = &mut m.content {
                items.push(Item::Verbatim(extra));
            }
            quote!(#m)
        }
        Item::Fn(f) => {
            let doc = format!("The PLP of [`{ident}()`](fn@{ident}) (generated by `#[plp]`).");
            quote! {
                #f
                #[doc = #doc]
                #vis mod #ident { #extra }
            }
        }
        _ => quote!(#item),
    }
}
