//! `with_world!` (hidden): the second stage of `#[plp(world = …)]` and
//! `control_graph!`. The world's callback macro prepends what it declares
//! (its name, fields, constants and resources) to the payload; this
//!
//! - reports, at the user's token, what needs the world but not rustc: an
//!   assignment to a world constant ([`Code::AssignToConstant`]), a
//!   constant value outside the assigned variable's range
//!   ([`Code::ValueOutOfRange`]), and a required resource the world does not declare ([`Code::UnknownResource`])
//!   or has too little of ([`Code::InvalidResourceUse`]);
//! - generates a never-called function where the fields (and the PLP's
//!   parameters) are local variables and every condition, assignment and
//!   binding is written out, so that rustc checks names and types against
//!   the world at the user's own tokens.
//!
//! ```text
//! with_world! {
//!     {
//!         name { Door }
//!         fields { door_open: bool, … }                 // Rust types, for the locals
//!         types { robot_location = "int:0:3", … }       // model types
//!         constants { doorway = "1", open = true, … }
//!         resources { arm, power = "4", }
//!     }
//!     @check {
//!         plp { "open_door" }                      // the item's name, for messages
//!         params { destination: i64, }             // locals besides the fields
//!         resources { arm, power = 2 }             // the PLP's requirements, as written
//!         conds { { cond } … }
//!         stmts { { stmt } … }
//!     }
//! }
//! ```

use proc_macro2::{Delimiter, Span, TokenStream, TokenTree};
use quote::{quote, quote_spanned};
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::spanned::Spanned;
use syn::{Expr, Ident, Token, braced};

use plp_core::Decimal;
use plp_core::diagnostic::Code;
use plp_core::expr::typeck::{self, TypeEnv};
use plp_core::model::{Value, VarType};

use crate::args::{ArgValue, Args};
use crate::diag::Ctxt;
use plp_core::suggest::suggest;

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

#[derive(Default)]
struct Input {
    world: Option<Ident>,
    fields: Vec<Field>,
    /// The world's variables with their model types.
    types: Vec<(String, VarType)>,
    /// The world's constants with their values.
    constants: Vec<(Ident, Value)>,
    /// The world's resources: name, capacity text.
    world_resources: Vec<(String, Option<String>)>,
    item: Option<String>,
    params: Vec<Field>,
    /// The item's requirements, with the user's spans.
    resources: Args,
    conds: Vec<TokenStream>,
    stmts: Vec<TokenStream>,
    /// A graph's bindings: the PLP's alias, the parameter, the value.
    binds: Vec<(Ident, Ident, Expr)>,
}

/// A binding as the graph passes it: `{ __plp_0 destination { value } }`.
struct Bind(Ident, Ident, Expr);

impl Parse for Bind {
    fn parse(input: ParseStream) -> syn::Result<Bind> {
        let alias = input.parse()?;
        let param = input.parse()?;
        let v;
        braced!(v in input);
        Ok(Bind(alias, param, v.parse()?))
    }
}

fn groups(ts: TokenStream) -> Vec<TokenStream> {
    ts.into_iter()
        .filter_map(|t| match t {
            TokenTree::Group(g) if g.delimiter() == Delimiter::Brace => Some(g.stream()),
            _ => None,
        })
        .collect()
}

fn string(ts: TokenStream) -> syn::Result<String> {
    Ok(syn::parse2::<syn::LitStr>(ts)?.value())
}

/// `ident { … }` sections, in any order, into `input`.
fn sections(input: ParseStream, into: &mut Input) -> syn::Result<()> {
    while !input.is_empty() {
        let key: Ident = input.parse()?;
        let c;
        braced!(c in input);
        let body: TokenStream = c.parse()?;
        let fields = |ts: TokenStream| -> syn::Result<Vec<Field>> {
            let p = Punctuated::<Field, Token![,]>::parse_terminated;
            Ok(syn::parse::Parser::parse2(p, ts)?.into_iter().collect())
        };
        match key.to_string().as_str() {
            "name" => into.world = Some(syn::parse2(body)?),
            "fields" => into.fields = fields(body)?,
            "types" => {
                let args: Args = syn::parse2(body)?;
                for a in args.0 {
                    if let ArgValue::Eq(Expr::Lit(syn::ExprLit {
                        lit: syn::Lit::Str(t),
                        ..
                    })) = &a.value
                        && let Some(ty) = crate::values::decode_type(&t.value())
                    {
                        into.types.push((a.key.to_string(), ty));
                    }
                }
            }
            "constants" => {
                let args: Args = syn::parse2(body)?;
                for a in args.0 {
                    let value = match &a.value {
                        ArgValue::Eq(Expr::Lit(syn::ExprLit {
                            lit: syn::Lit::Bool(b),
                            ..
                        })) => Some(Value::Bool(b.value)),
                        ArgValue::Eq(Expr::Lit(syn::ExprLit {
                            lit: syn::Lit::Str(t),
                            ..
                        })) => t.value().parse::<Decimal>().ok().map(Value::Num),
                        _ => None,
                    };
                    if let Some(v) = value {
                        into.constants.push((a.key, v));
                    }
                }
            }
            "plp" => into.item = Some(string(body)?),
            "params" => into.params = fields(body)?,
            "resources" => into.resources = syn::parse2(body)?,
            "binds" => {
                for g in groups(body) {
                    let Bind(a, p, v) = syn::parse2(g)?;
                    into.binds.push((a, p, v));
                }
            }
            "conds" => into.conds = groups(body),
            "stmts" => into.stmts = groups(body),
            other => {
                return Err(syn::Error::new(
                    key.span(),
                    format!("unexpected section `{other}`"),
                ));
            }
        }
    }
    Ok(())
}

impl Parse for Input {
    fn parse(input: ParseStream) -> syn::Result<Input> {
        let mut out = Input::default();
        let w;
        braced!(w in input);
        // The world's own sections: its `resources` are declarations.
        let mut world = Input::default();
        sections(&w, &mut world)?;
        out.world = world.world;
        out.fields = world.fields;
        out.types = world.types;
        out.constants = world.constants;
        out.world_resources = world
            .resources
            .0
            .into_iter()
            .map(|a| {
                let cap = match a.value {
                    ArgValue::Eq(Expr::Lit(syn::ExprLit {
                        lit: syn::Lit::Str(s),
                        ..
                    })) => Some(s.value()),
                    _ => None,
                };
                (a.key.to_string(), cap)
            })
            .collect();
        input.parse::<Token![@]>()?;
        let check: Ident = input.parse()?;
        if check != "check" {
            return Err(syn::Error::new(check.span(), "expected `check`"));
        }
        let p;
        braced!(p in input);
        sections(&p, &mut out)?;
        Ok(out)
    }
}

fn first_span(ts: &[TokenStream]) -> Option<Span> {
    ts.iter()
        .find_map(|t| t.clone().into_iter().next().map(|t| t.span()))
}

impl Input {
    fn world_name(&self) -> String {
        self.world
            .as_ref()
            .map_or_else(|| "the world".to_string(), |w| format!("`{w}`"))
    }

    fn item_name(&self) -> &str {
        self.item.as_deref().unwrap_or("this PLP")
    }

    /// The resources the item requires, against the world's.
    fn check_resources(&self, errors: &mut Ctxt) {
        for r in &self.resources.0 {
            let name = r.key.to_string();
            let Some((_, cap)) = self.world_resources.iter().find(|(n, _)| *n == name) else {
                let help =
                    match suggest(&name, self.world_resources.iter().map(|(n, _)| n.as_str())) {
                        Some(s) => format!("did you mean `{s}`?"),
                        None => format!(
                            "declare it in the world {}: `#[plp::world(resources({name}))]`",
                            self.world_name()
                        ),
                    };
                errors.at(
                    r.span(),
                    format!(
                        "`{}` requires the unknown resource `{name}` [{}]\n  = help: {help}",
                        self.item_name(),
                        Code::UnknownResource
                    ),
                );
                continue;
            };
            let ArgValue::Eq(Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(q),
                ..
            })) = &r.value
            else {
                continue;
            };
            let capacity = cap.as_deref().unwrap_or("1");
            if let (Ok(qd), Ok(cd)) = (q.value().parse::<Decimal>(), capacity.parse::<Decimal>())
                && qd > cd
            {
                errors.at(
                    q.span(),
                    format!(
                        "`{}` requires {} of `{name}`, which has capacity {capacity} [{}]\n  = help: the PLP could never start: lower the quantity or raise the resource's capacity",
                        self.item_name(),
                        q.value(),
                        Code::InvalidResourceUse
                    ),
                );
            }
        }
    }

    /// Why `target` cannot be assigned, if it cannot.
    fn unassignable(&self, target: &Ident) -> Option<String> {
        let n = target.to_string();
        if self.params.iter().any(|p| p.name == n) {
            return None;
        }
        if self.fields.iter().any(|f| f.name == n) {
            return None;
        }
        self.constants.iter().any(|(c, _)| *c == n).then(|| {
            format!(
                "`{n}` is a constant of the world {} and cannot be assigned [{}]\n  = help: declare `{n}` as a field of the world if it changes, or assign another variable",
                self.world_name(),
                Code::AssignToConstant
            )
        })
    }

    /// The model's scope: the world's variables and constants, and the
    /// parameters (typed loosely: only constant values are checked here).
    fn scope(&self) -> TypeEnv<'_> {
        let mut env = TypeEnv::new();
        for (n, t) in &self.types {
            env.add_variable(n.as_str(), t.clone());
        }
        for (c, v) in &self.constants {
            env.add_constant(c.to_string(), *v);
        }
        for p in &self.params {
            let ty = match &p.ty {
                syn::Type::Path(t) if t.path.is_ident("bool") => VarType::Bool,
                _ => VarType::Int {
                    lo: i64::MIN,
                    hi: i64::MAX,
                },
            };
            env.add_parameter(p.name.to_string(), ty, true);
        }
        env
    }

    /// Reports the assignments in `e` that cannot be made, and replaces each
    /// by a plain evaluation of its value (so rustc adds no error of its
    /// own); and the constant values outside the assigned variable's type
    /// ([`Code::ValueOutOfRange`]), which rustc cannot see (it knows `i64`,
    /// not `0..=3`).
    fn assignments(&self, e: &mut Expr, env: &TypeEnv<'_>, errors: &mut Ctxt) {
        match e {
            Expr::Assign(a) => {
                let Some(t) = crate::expr::single_ident(&a.left) else {
                    return;
                };
                if let Some(msg) = self.unassignable(t) {
                    errors.at(t.span(), msg);
                    let right = &a.right;
                    *e = syn::parse_quote_spanned!(right.span()=> { let _ = #right; });
                    return;
                }
                let text = Ctxt::quietly(|c| crate::expr::assignment(e, c));
                let Some(asg) = text
                    .and_then(|t| plp_core::expr::parse_assignments(&t).ok())
                    .and_then(|v| v.into_iter().next())
                else {
                    return;
                };
                let Expr::Assign(a) = e else { return };
                if let Err(ds) = typeck::check_assignment(&asg, env) {
                    for d in ds.iter().filter(|d| d.code == Code::ValueOutOfRange) {
                        errors.at(a.right.span(), crate::diag::render(d));
                    }
                }
            }
            Expr::If(i) => self.block(&mut i.then_branch, env, errors),
            Expr::Block(b) => self.block(&mut b.block, env, errors),
            Expr::Paren(p) => self.assignments(&mut p.expr, env, errors),
            Expr::Group(g) => self.assignments(&mut g.expr, env, errors),
            _ => {}
        }
    }

    fn block(&self, b: &mut syn::Block, env: &TypeEnv<'_>, errors: &mut Ctxt) {
        for s in &mut b.stmts {
            if let syn::Stmt::Expr(e, _) = s {
                self.assignments(e, env, errors);
            }
        }
    }
}

/// The index of the parameter `p` of the PLP `alias` (a `__Params` type),
/// as a const expression that fails to evaluate, with PLP0113, when the PLP
/// has no such parameter.
pub fn param_index(alias: &Ident, p: &Ident) -> TokenStream {
    let pn = p.to_string();
    quote_spanned! {p.span()=>
        match ::plp::__private::param_index(&#alias::META, #pn) {
            ::core::result::Result::Ok(i) => i,
            ::core::result::Result::Err(m) => ::core::panic!("{}", m.as_str()),
        }
    }
}

impl Input {
    /// A graph's bindings: each value typed against its parameter (an
    /// unknown parameter fails the index), and each constant value checked
    /// against the parameter's range.
    fn bindings(&self) -> (Vec<TokenStream>, Vec<TokenStream>) {
        let mut typed = Vec::new();
        let mut ranges = Vec::new();
        for (a, p, v) in &self.binds {
            let i = param_index(a, p);
            let ty = quote_spanned!(p.span()=> <#a as ::plp::__private::Param<{ #i }>>::Ty);
            typed.push(quote!(let _: #ty = #v;));
            let value = Ctxt::quietly(|c| crate::expr::text(v, c))
                .and_then(|t| t.parse::<plp_core::expr::Expr>().ok())
                .and_then(|e| {
                    let consts = |n: &str| {
                        self.constants
                            .iter()
                            .find(|(c, _)| *c == n)
                            .map(|(_, v)| *v)
                    };
                    plp_core::expr::evaluate(&e, &consts).ok()
                });
            if let Some(Value::Num(d)) = value {
                let span = v.span();
                let q = crate::values::quantity_at(&d.to_string(), span);
                let pn = p.to_string();
                ranges.push(crate::diag::panic_if(
                    span,
                    quote!(::plp::__private::binding_in_range(&#a::META, #pn, #q)),
                ));
            }
        }
        (typed, ranges)
    }
}

/// Expands `with_world! { { … } @check { … } }`.
pub fn expand(input: TokenStream) -> TokenStream {
    let input: Input = match syn::parse2(input) {
        Ok(i) => i,
        Err(e) => return e.to_compile_error(),
    };
    let mut errors = Ctxt::new();
    input.check_resources(&mut errors);
    let env = input.scope();
    let stmts: Vec<TokenStream> = input
        .stmts
        .iter()
        .map(|s| match syn::parse2::<Expr>(s.clone()) {
            Ok(mut e) => {
                input.assignments(&mut e, &env, &mut errors);
                quote!(#e)
            }
            Err(_) => s.clone(),
        })
        .collect();
    let (typed, ranges) = input.bindings();
    let stmts: Vec<TokenStream> = stmts.into_iter().chain(typed).collect();
    let errs = errors.into_compile_errors();
    // The locals take the hygiene of the user's own tokens.
    let values: Vec<TokenStream> = input.binds.iter().map(|(_, _, v)| quote!(#v)).collect();
    let user = first_span(&input.conds)
        .or_else(|| first_span(&input.stmts))
        .or_else(|| first_span(&values));
    let Some(user) = user else {
        return quote!(#errs #(#ranges)*);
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
    let stmts = stmts.iter().map(|s| quote!(#s;));
    let use_super = quote_spanned!(user=> #[allow(unused_imports)] use super::*;);
    quote! {
        #errs
        #(#ranges)*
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
