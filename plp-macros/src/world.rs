//! `#[plp::world(constants(…), resources(…))]` on a struct: the system's
//! variables, stated once. Parse the fields → validate the declarations with
//! `plp-core` → generate the struct, its constants, the `World` impl that
//! declares them in a system builder, and the callback macro (named like the
//! struct, in the macro namespace) through which `#[plp(world = …)]` and
//! `control_graph!` learn the fields to type-check their conditions.

use proc_macro2::{Span, TokenStream};
use quote::{format_ident, quote, quote_spanned};
use syn::spanned::Spanned;
use syn::{Expr, ItemStruct, Lit};

use plp_core::diagnostic::{Code, PathItem};
use plp_core::model::VarType;

use crate::args::{ArgValue, Args, list};
use crate::diag::{Ctxt, unknown_key};
use crate::expr;
use crate::values;

/// A hash of what the world declares: two worlds have the same identity
/// only if they have the same name, fields and declarations.
fn identity(st: &ItemStruct, declare: &[TokenStream]) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::hash::DefaultHasher::new();
    quote!(#st).to_string().hash(&mut h);
    for d in declare {
        d.to_string().hash(&mut h);
    }
    h.finish()
}

/// What the world declares, gathered from its attribute and its fields.
struct Decl {
    vis: syn::Visibility,
    /// The builder calls of `World::declare`.
    declare: Vec<TokenStream>,
    /// One Rust `const` per constant.
    consts: Vec<TokenStream>,
    /// Span table: model path → the token that declared it.
    spans: Vec<(Vec<PathItem>, Span)>,
    // For the checks of the PLPs and graphs that name this world, and of
    // `system!`: the constants' names, the resources with their capacities.
    constant_names: Vec<String>,
    resource_payload: Vec<TokenStream>,
    constant_payload: Vec<TokenStream>,
    type_payload: Vec<TokenStream>,
    resource_consts: Vec<TokenStream>,
    /// The fields with their Rust types, for the callback's locals.
    field_list: Vec<TokenStream>,
    variable_names: Vec<String>,
    /// The same declarations in a `plp-core` builder, to validate them.
    builder: plp_core::builder::SystemBuilder,
}

impl Decl {
    /// Applies one call to the validation builder.
    fn with(
        &mut self,
        f: impl FnOnce(plp_core::builder::SystemBuilder) -> plp_core::builder::SystemBuilder,
    ) {
        let b = std::mem::replace(
            &mut self.builder,
            plp_core::model::System::builder("__plp_world"),
        );
        self.builder = f(b);
    }

    /// `constants(NAME = value, …)`.
    fn constants(&mut self, ts: &TokenStream, errors: &mut Ctxt) {
        let vis = self.vis.clone();
        let items = match list::<Expr>(ts) {
            Ok(i) => i,
            Err(e) => {
                errors.push(e);
                return;
            }
        };
        for it in items {
            let Some((id, value)) = expr::named(&it, "write `NAME = value`", "constant", errors)
            else {
                continue;
            };
            let n = id.to_string();
            self.constant_names.push(n.clone());
            self.spans
                .push((vec![PathItem::Constant(n.clone())], id.span()));
            match value {
                Expr::Lit(syn::ExprLit {
                    lit: Lit::Bool(b), ..
                }) => {
                    let v = b.value;
                    self.constant_payload.push(quote!(#id = #v,));
                    self.with(|b| b.constant(n.as_str(), v));
                    self.declare.push(quote!(.constant(#n, #v)));
                    self.consts.push(quote_spanned!(id.span()=> #[allow(non_upper_case_globals, dead_code)] #vis const #id: bool = #v;));
                }
                value => {
                    let Some(num) = expr::num(value, errors) else {
                        continue;
                    };
                    let Ok(d) = num.text.parse::<plp_core::Decimal>() else {
                        errors.at(num.span, "this number cannot be represented exactly");
                        continue;
                    };
                    self.with(|b| b.constant(n.as_str(), d));
                    let text = &num.text;
                    self.constant_payload.push(quote!(#id = #text,));
                    self.declare
                        .push(quote!(.constant(#n, ::plp::__private::num(#text))));
                    let (ty, lit) = if d.is_integer() {
                        (quote!(i64), {
                            let v: i64 = d.to_i64().unwrap_or_default();
                            let mut l = proc_macro2::Literal::i64_unsuffixed(v);
                            l.set_span(num.span);
                            quote!(#l)
                        })
                    } else {
                        let l = num.f64_lit();
                        (quote!(f64), quote!(#l))
                    };
                    self.consts.push(quote_spanned!(id.span()=> #[allow(non_upper_case_globals, dead_code)] #vis const #id: #ty = #lit;));
                }
            }
        }
    }

    /// `resources(arm, power = 4)`.
    fn resources(&mut self, ts: &TokenStream, errors: &mut Ctxt) {
        let rs: Args = match syn::parse2(ts.clone()) {
            Ok(r) => r,
            Err(e) => {
                errors.push(e);
                return;
            }
        };
        for r in &rs.0 {
            let n = r.key.to_string();
            self.spans
                .push((vec![PathItem::Resource(n.clone())], r.span()));
            match &r.value {
                ArgValue::Flag => {
                    self.with(|b| b.resource(n.as_str()));
                    self.declare.push(quote!(.resource(#n)));
                    let id = format_ident!("{}", n);
                    self.resource_payload.push(quote!(#id,));
                    self.resource_consts.push(
                        quote!(::plp::__private::Resource { name: #n, capacity: ::core::option::Option::None }),
                    );
                }
                ArgValue::Eq(e) => {
                    let Some(num) = expr::num(e, errors) else {
                        continue;
                    };
                    let text = num.text.clone();
                    self.with(|b| b.resource_with_capacity(n.as_str(), text.as_str()));
                    self.declare
                        .push(quote!(.resource_with_capacity(#n, #text)));
                    let id = format_ident!("{}", n);
                    self.resource_payload.push(quote!(#id = #text,));
                    let q = crate::values::quantity(&text);
                    self.resource_consts.push(
                        quote!(::plp::__private::Resource { name: #n, capacity: ::core::option::Option::Some(#q) }),
                    );
                }
                ArgValue::List(_, s) => errors.at(*s, "write `resources(arm, power = 4)`"),
            }
        }
    }

    /// One field: a variable, with its `#[plp(range, resolution, init)]`.
    fn field(&mut self, f: &mut syn::Field, errors: &mut Ctxt) {
        let Some(id) = f.ident.clone() else { return };
        let mut range = None;
        let mut resolution = None;
        let mut init = None;
        let mut keep = Vec::new();
        for a in f.attrs.drain(..) {
            if !a.path().is_ident("plp") {
                keep.push(a);
                continue;
            }
            let fa: Args = match a.parse_args() {
                Ok(x) => x,
                Err(e) => {
                    errors.push(e);
                    continue;
                }
            };
            for x in fa.0 {
                match (x.key.to_string().as_str(), x.value) {
                    ("range", ArgValue::Eq(e)) => range = Some(e),
                    ("resolution", ArgValue::Eq(e)) => resolution = Some(e),
                    ("init", ArgValue::Eq(e)) => init = Some(e),
                    (k, _) => unknown_key(
                        errors,
                        x.key.span(),
                        "field option",
                        k,
                        &["range", "resolution", "init"],
                    ),
                }
            }
        }
        f.attrs = keep;
        let Some(ty) = values::ty(&f.ty, range.as_ref(), resolution.as_ref(), errors) else {
            return;
        };
        let n = id.to_string();
        self.spans
            .push((vec![PathItem::Variable(n.clone())], id.span()));
        if let Some(i) = &init {
            self.spans.push((
                vec![
                    PathItem::Variable(n.clone()),
                    PathItem::Field("initial".into()),
                ],
                i.span(),
            ));
        }
        let (value, tokens) = match &init {
            Some(e) => match values::value(e, &ty.model, errors) {
                Some(v) => v,
                None => return,
            },
            None => match &ty.model {
                VarType::Bool => (plp_core::model::Value::Bool(false), quote!(false)),
                VarType::Int { lo, .. } => {
                    let t = lo.to_string();
                    (
                        plp_core::model::Value::from(*lo),
                        quote!(::plp::__private::num(#t)),
                    )
                }
                VarType::Real { lo, .. } => {
                    let t = lo.to_string();
                    (
                        plp_core::model::Value::Num(*lo),
                        quote!(::plp::__private::num(#t)),
                    )
                }
            },
        };
        let variable = plp_core::model::Variable::new(n.as_str(), ty.model.clone(), value);
        self.with(|b| b.add_variable(variable));
        let t = values::ty_tokens(&ty.model);
        self.declare
            .push(quote!(.add_variable(::plp::__private::Variable::new(#n, #t, #tokens))));
        let rust = ty.rust;
        self.field_list.push(quote!(#id: #rust));
        let encoded = crate::values::encode_type(&ty.model);
        self.type_payload.push(quote!(#id = #encoded,));
        self.variable_names.push(n);
    }
}

/// Expands the attribute.
pub fn expand(attr: TokenStream, item: TokenStream) -> TokenStream {
    let mut st: ItemStruct = match syn::parse2(item.clone()) {
        Ok(s) => s,
        Err(_) => {
            return syn::Error::new(
                Span::call_site(),
                "`#[plp::world]` goes on a struct with named fields",
            )
            .to_compile_error();
        }
    };
    let mut errors = Ctxt::new();
    // An argument with a syntax error is left out; the world is still
    // generated, so the PLPs and graphs naming it report nothing more.
    let args = Args::recover(attr, &mut errors);
    let name = st.ident.clone();
    let mut d = Decl {
        vis: st.vis.clone(),
        declare: Vec::new(),
        consts: Vec::new(),
        spans: Vec::new(),
        constant_names: Vec::new(),
        resource_payload: Vec::new(),
        constant_payload: Vec::new(),
        type_payload: Vec::new(),
        resource_consts: Vec::new(),
        field_list: Vec::new(),
        variable_names: Vec::new(),
        builder: plp_core::model::System::builder("__plp_world"),
    };
    for a in &args.0 {
        match (a.key.to_string().as_str(), &a.value) {
            ("constants", ArgValue::List(ts, _)) => d.constants(ts, &mut errors),
            ("resources", ArgValue::List(ts, _)) => d.resources(ts, &mut errors),
            (k, _) => unknown_key(
                &mut errors,
                a.span(),
                "world option",
                k,
                &["constants", "resources"],
            ),
        }
    }
    let syn::Fields::Named(fields) = &mut st.fields else {
        errors.at(
            st.span(),
            "a world struct has named fields: `struct World { door_open: bool }`",
        );
        return errors.into_compile_errors();
    };
    for f in fields.named.iter_mut() {
        d.field(f, &mut errors);
    }
    let Decl {
        declare,
        consts,
        spans,
        constant_names,
        resource_payload,
        constant_payload,
        type_payload,
        resource_consts,
        field_list,
        variable_names,
        builder,
        ..
    } = d;
    if errors.is_empty()
        && let Err(ds) = builder.build_with_warnings()
    {
        for d in ds
            .iter()
            .filter(|d| d.is_error() && d.code != Code::NoControlGraph)
        {
            let span = crate::plp::span_for(&spans, &d.path.0).unwrap_or_else(|| name.span());
            errors.at(span, crate::diag::render(d));
        }
    }

    let mac = format_ident!("__plp_world_{}", name);
    let errs = errors.into_compile_errors();
    let world_name = name.to_string();
    let id = format!("{world_name}#{:016x}", identity(&st, &declare));
    let world_id = quote!(::plp::__private::WorldId { name: #world_name, id: #id });
    quote! {
        #errs
        #st
        #(#consts)*
        impl ::plp::__private::World for #name {
            const ID: ::plp::__private::WorldId = #world_id;
            const RESOURCES: &'static [::plp::__private::Resource] = &[#(#resource_consts),*];
            const NAMES: ::plp::__private::Names = ::plp::__private::Names {
                world: ::core::option::Option::Some(#world_id),
                variables: &[#(#variable_names),*],
                constants: &[#(#constant_names),*],
            };
            fn declare(builder: ::plp::__private::SystemBuilder) -> ::plp::__private::SystemBuilder {
                builder #(#declare)*
            }
        }
        #[doc(hidden)]
        macro_rules! #mac {
            (@id) => { #world_id };
            ($($payload:tt)*) => {
                ::plp::__private::with_world! {
                    {
                        name { #name }
                        fields { #(#field_list,)* }
                        types { #(#type_payload)* }
                        constants { #(#constant_payload)* }
                        resources { #(#resource_payload)* }
                    }
                    $($payload)*
                }
            };
        }
        #[doc(hidden)]
        #[allow(unused_imports)]
        pub(crate) use #mac as #name;
    }
}
