//! Reading `#[plp(kind, key = value, …)]` into a [`PlpDef`]: the kind, then
//! each key through its row of the [`keys`] table, whose value
//! parser (a method here) turns it into steps, checks for rustc and span
//! table entries.

use proc_macro2::Span;
use quote::quote_spanned;
use syn::spanned::Spanned;
use syn::{Expr, Ident};

use plp_core::diagnostic::PathItem;
use plp_core::model::{ParameterKind, PlpKind};

use super::keys::{self, FailureMode, Key, Payload, Step};
use super::{Check, PlpDef};
use crate::args::{Arg, ArgValue, Args, Case, list, rebase};
use crate::diag::{Ctxt, unknown_key};
use crate::expr::{self, Num};
use crate::values::{self, Ty};

const KINDS: &[&str] = &["achieve", "maintain", "observe", "detect"];

/// The state of one attribute's parse: the definition so far.
pub struct Parser<'e> {
    errors: &'e mut Ctxt,
    def: PlpDef,
    /// How many entries each indexed field has so far.
    counts: std::collections::HashMap<&'static str, usize>,
}

impl Parser<'_> {
    /// Records a step of `key`, spanned at `span`.
    fn push(&mut self, payload: Payload, span: Span, key: &'static Key) {
        let field = key.field;
        let mut path = vec![PathItem::Field(field.to_string().into())];
        if key.indexed {
            let c = self.counts.entry(field).or_default();
            path.push(PathItem::Index(*c));
            *c += 1;
        }
        if !self
            .def
            .spans
            .iter()
            .any(|(p, _)| p.len() == 1 && p[0] == path[0])
        {
            self.def.spans.push((vec![path[0].clone()], span));
        }
        self.def.spans.push((path, span));
        self.def.steps.push(Step { key, payload });
    }

    fn cond(&mut self, e: &Expr) -> Option<String> {
        let t = expr::text(e, self.errors)?;
        self.def.checks.push(Check::Cond(e.clone()));
        Some(t)
    }

    fn exprs(&mut self, arg: &Arg) -> Vec<Expr> {
        match &arg.value {
            ArgValue::List(ts, span) => match list::<Expr>(ts) {
                Ok(v) if v.is_empty() => {
                    self.errors.at(
                        *span,
                        format!("`{}(…)` needs at least one expression", arg.key),
                    );
                    Vec::new()
                }
                Ok(v) => v,
                Err(e) => {
                    self.errors.push(e);
                    Vec::new()
                }
            },
            ArgValue::Eq(e) => vec![e.clone()],
            ArgValue::Flag => {
                self.errors.at(
                    arg.span(),
                    format!("`{0}` needs a value: `{0}(…)`", arg.key),
                );
                Vec::new()
            }
        }
    }

    fn cases(&mut self, arg: &Arg) -> Vec<Case> {
        match &arg.value {
            ArgValue::Eq(e) => vec![Case {
                when: None,
                value: e.clone(),
            }],
            ArgValue::List(ts, _) => list::<Case>(ts).unwrap_or_else(|e| {
                self.errors.push(e);
                Vec::new()
            }),
            ArgValue::Flag => {
                self.errors.at(
                    arg.span(),
                    format!(
                        "`{0}` needs a value: `{0} = …` or `{0}(if condition => …, …)`",
                        arg.key
                    ),
                );
                Vec::new()
            }
        }
    }

    /// `name = "…"`: the PLP's name in the model.
    pub fn name(&mut self, arg: &Arg, _: &'static Key) {
        match &arg.value {
            ArgValue::Eq(Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s),
                ..
            })) => {
                self.def.name = s.value();
                self.def
                    .spans
                    .push((vec![PathItem::Field("name".into())], s.span()));
            }
            _ => self.errors.at(arg.span(), "write `name = \"my_plp\"`"),
        }
    }

    /// `world = Path`: the world the PLP's conditions are checked against.
    pub fn world(&mut self, arg: &Arg, _: &'static Key) {
        match &arg.value {
            ArgValue::Eq(Expr::Path(p)) => self.def.world = Some(p.path.clone()),
            _ => self.errors.at(
                arg.span(),
                "write `world = MyWorld` (the struct marked `#[plp::world]`)",
            ),
        }
    }

    /// Conditions, `key(c, …)` or `key = c`: one step each.
    pub fn conditions(&mut self, arg: &Arg, key: &'static Key) {
        for e in self.exprs(arg) {
            if let Some(t) = self.cond(&e) {
                self.push(Payload::Text(t), e.span(), key);
            }
        }
    }

    /// Assignments, `goal(x = v, …)`: one step each.
    pub fn assignments(&mut self, arg: &Arg, key: &'static Key) {
        for e in self.exprs(arg) {
            if let Some(t) = expr::assignment(&e, self.errors) {
                self.def.checks.push(Check::Stmt(e.clone()));
                self.push(Payload::Text(t), e.span(), key);
            }
        }
    }

    /// Effects, `side_effect(x = 1, if c { y = 2 })`: one step each.
    pub fn effects(&mut self, arg: &Arg, key: &'static Key) {
        for e in self.exprs(arg) {
            if let Some(t) = expr::effect(&e, self.errors) {
                self.def.checks.push(Check::Stmt(e.clone()));
                self.push(Payload::Text(t), e.span(), key);
            }
        }
    }

    /// A probability, `key = p` or `key(if c => p, p)`; a conditional
    /// one is spanned at its condition.
    pub fn prob(&mut self, arg: &Arg, key: &'static Key) {
        self.given(
            arg,
            key,
            expr::num,
            |n, when| when.map_or(n.span, Spanned::span),
            Payload::Prob,
        );
    }

    /// A distribution, `key = d` or `key(if c => d, d)`; spanned at the
    /// distribution.
    pub fn dist(&mut self, arg: &Arg, key: &'static Key) {
        self.given(arg, key, values::dist, |d, _| d.span, Payload::Dist);
    }

    /// A value of a key that may be given under conditions: one step per
    /// case, spanned where `span` says (from the value and the condition).
    fn given<V>(
        &mut self,
        arg: &Arg,
        key: &'static Key,
        read: fn(&Expr, &mut Ctxt) -> Option<V>,
        span: fn(&V, Option<&Expr>) -> Span,
        payload: fn(Option<String>, V) -> Payload,
    ) {
        for c in self.cases(arg) {
            let Some(v) = read(&c.value, self.errors) else {
                continue;
            };
            let at = span(&v, c.when.as_ref());
            let when = match &c.when {
                None => None,
                Some(w) => match self.cond(w) {
                    Some(t) => Some(t),
                    None => continue,
                },
            };
            self.push(payload(when, v), at, key);
        }
    }

    /// A plain number, `key = n`.
    pub fn number(&mut self, arg: &Arg, key: &'static Key) {
        let n = match &arg.value {
            ArgValue::Eq(e) => expr::num(e, self.errors),
            _ => {
                self.errors
                    .at(arg.span(), format!("write `{} = <number>`", arg.key));
                None
            }
        };
        if let Some(n) = n {
            self.push(Payload::Number(n), arg.span(), key);
        }
    }

    /// A flag, `key` alone.
    pub fn flag(&mut self, arg: &Arg, key: &'static Key) {
        if !matches!(arg.value, ArgValue::Flag) {
            self.errors.at(
                arg.span(),
                format!("`{}` is a flag and takes no value", arg.key),
            );
            return;
        }
        self.push(Payload::Flag, arg.span(), key);
    }

    /// Other PLPs by path, `parallel(a, b)`: one step each.
    pub fn modules(&mut self, arg: &Arg, key: &'static Key) {
        for e in self.exprs(arg) {
            let Expr::Path(p) = &e else {
                self.errors
                    .at(e.span(), "expected the path of another PLP item");
                continue;
            };
            let Some(last) = p.path.segments.last() else {
                continue;
            };
            let name = last.ident.to_string();
            let based = rebase(&p.path);
            let tokens = quote_spanned!(e.span()=> #based::NAME);
            self.push(Payload::Module(name, tokens), e.span(), key);
        }
    }

    /// `resource(arm, power = 2)`: one step per resource.
    pub fn resource(&mut self, arg: &Arg, key: &'static Key) {
        let usage = "write `resource(arm)` or `resource(power = 2)`";
        let ArgValue::List(ts, _) = &arg.value else {
            return self.errors.at(arg.span(), usage);
        };
        let args: Args = match syn::parse2(ts.clone()) {
            Ok(a) => a,
            Err(e) => return self.errors.push(e),
        };
        for a in &args.0 {
            let quantity = match &a.value {
                ArgValue::Flag => None,
                ArgValue::Eq(e) => match expr::num(e, self.errors) {
                    Some(n) => Some(n),
                    None => continue,
                },
                ArgValue::List(_, s) => {
                    self.errors.at(*s, usage);
                    continue;
                }
            };
            self.def.resources.push((a.key.clone(), quantity.clone()));
            self.push(
                Payload::Resource(a.key.to_string(), quantity),
                a.span(),
                key,
            );
        }
    }

    /// `progress(condition, frequency = 0.5)`.
    pub fn progress(&mut self, arg: &Arg, key: &'static Key) {
        let es = self.exprs(arg);
        let (Some(c), Some(f)) = (es.first(), es.get(1)) else {
            return self
                .errors
                .at(arg.span(), "write `progress(condition, frequency = 0.5)`");
        };
        let f = if let Expr::Assign(a) = f {
            &*a.right
        } else {
            f
        };
        if let (Some(t), Some(n)) = (self.cond(c), expr::num(f, self.errors)) {
            self.push(Payload::Progress(t, n), c.span(), key);
        }
    }

    /// `output = variable`: the observation's target.
    pub fn output(&mut self, arg: &Arg, key: &'static Key) {
        match &arg.value {
            ArgValue::Eq(e) if expr::single_ident(e).is_some() => {
                if let Some(id) = expr::single_ident(e).cloned() {
                    self.def.checks.push(Check::Output(id.clone(), None));
                    self.push(Payload::Text(id.to_string()), id.span(), key);
                }
            }
            _ => self.errors.at(
                arg.span(),
                "write `output = variable` (the variable or output parameter that receives the observation)",
            ),
        }
    }

    /// `ground_truth = expression`: what the observation reports.
    pub fn ground_truth(&mut self, arg: &Arg, key: &'static Key) {
        let ArgValue::Eq(e) = &arg.value else {
            return self
                .errors
                .at(arg.span(), "write `ground_truth = expression`");
        };
        if let Some(t) = expr::text(e, self.errors) {
            for c in &mut self.def.checks {
                if let Check::Output(_, g) = c {
                    *g = Some(e.clone());
                }
            }
            let truth = Ident::new("__plp_truth", e.span());
            self.def.checks.push(Check::Output(truth, Some(e.clone())));
            self.push(Payload::Text(t), e.span(), key);
        }
    }

    /// A parameter, `input(name: i64 in 0..=5)` and the like.
    pub fn param(&mut self, arg: &Arg, key: &'static Key, kind: ParameterKind) {
        let ArgValue::List(ts, _) = &arg.value else {
            self.errors.at(
                arg.span(),
                format!("write `{}(name: i64 in 0..=5)`", arg.key),
            );
            return;
        };
        let decl: ParamDecl = match syn::parse2(ts.clone()) {
            Ok(d) => d,
            Err(e) => return self.errors.push(e),
        };
        let mut resolution = None;
        let mut default = None;
        for a in &decl.extras.0 {
            match (a.key.to_string().as_str(), &a.value) {
                ("resolution", ArgValue::Eq(e)) => resolution = Some(e.clone()),
                ("default", ArgValue::Eq(e)) => default = Some(e.clone()),
                (k, _) => unknown_key(
                    self.errors,
                    a.span(),
                    "parameter option",
                    k,
                    &["resolution", "default"],
                ),
            }
        }
        let Some(Ty { model, rust }) = values::ty(
            &decl.ty,
            decl.range.as_ref(),
            resolution.as_ref(),
            self.errors,
        ) else {
            return;
        };
        let default = match (&default, kind) {
            (Some(d), ParameterKind::Execution) => values::value(d, &model, self.errors),
            (Some(d), _) => {
                self.errors
                    .at(d.span(), "only `execution(…)` parameters have a default");
                None
            }
            (None, ParameterKind::Execution) => {
                self.errors.at(
                    decl.name.span(),
                    "an execution parameter needs a `default = …`",
                );
                None
            }
            (None, _) => None,
        };
        self.def.params.push((decl.name.clone(), rust, kind));
        let payload = Payload::Param {
            name: decl.name.to_string(),
            ty: model,
            default,
        };
        self.push(payload, decl.name.span(), key);
    }

    /// `failure(name = p, effect(…), doc = "…")`: one failure mode.
    pub fn failure(&mut self, arg: &Arg, key: &'static Key) {
        let ArgValue::List(ts, span) = &arg.value else {
            self.errors.at(
                arg.span(),
                "write `failure(name = probability)`, e.g. `failure(stuck = 0.1)`",
            );
            return;
        };
        let args: Args = match syn::parse2(ts.clone()) {
            Ok(a) => a,
            Err(e) => return self.errors.push(e),
        };
        let mut it = args.0.iter();
        let Some(mode) = it.next() else {
            self.errors.at(
                *span,
                "a failure mode needs a name and a probability: `failure(stuck = 0.1)`",
            );
            return;
        };
        if let ArgValue::Flag = &mode.value {
            self.errors.at(
                mode.span(),
                format!(
                    "failure mode `{}` has no probability: `{} = 0.1`",
                    mode.key, mode.key
                ),
            );
            return;
        }
        let mut f = FailureMode {
            name: mode.key.to_string(),
            cases: self.failure_cases(mode),
            effects: Vec::new(),
            doc: String::new(),
        };
        for a in it {
            self.failure_option(a, &mut f);
        }
        self.push(Payload::Failure(f), mode.span(), key);
    }

    /// The probabilities of a failure mode, each under a condition or not.
    fn failure_cases(&mut self, mode: &Arg) -> Vec<(Option<String>, Num)> {
        let mut cases = Vec::new();
        for c in self.cases(mode) {
            let Some(n) = expr::num(&c.value, self.errors) else {
                continue;
            };
            let when = match &c.when {
                Some(w) => match self.cond(w) {
                    Some(t) => Some(t),
                    None => continue,
                },
                None => None,
            };
            cases.push((when, n));
        }
        cases
    }

    /// `effect(…)` or `doc = "…"` of a failure mode.
    fn failure_option(&mut self, a: &Arg, f: &mut FailureMode) {
        match (a.key.to_string().as_str(), &a.value) {
            ("effect", _) => {
                for e in self.exprs(a) {
                    if let Some(t) = expr::assignment(&e, self.errors) {
                        self.def.checks.push(Check::Stmt(e));
                        f.effects.push(t);
                    }
                }
            }
            (
                "doc",
                ArgValue::Eq(Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Str(s),
                    ..
                })),
            ) => f.doc = s.value(),
            (k, _) => unknown_key(
                self.errors,
                a.span(),
                "failure mode option",
                k,
                &["effect", "doc"],
            ),
        }
    }

    /// One key: its row if this kind has it, else the error that says why not.
    fn key(&mut self, arg: &Arg, seen: &mut Vec<&'static str>) {
        let name = arg.key.to_string();
        let kind = self.def.kind;
        let row = keys::find(&name).filter(|k| k.kinds.contains(&kind));
        let Some(row) = row else {
            return self.not_a_key(arg, &name);
        };
        if !row.repeat {
            if seen.contains(&row.name) {
                return self.errors.at(
                    arg.span(),
                    format!("duplicate key `{name}`: it may be given once"),
                );
            }
            seen.push(row.name);
        }
        (row.parse)(self, arg, row);
    }

    /// The error for a key this kind of PLP does not have.
    fn not_a_key(&mut self, arg: &Arg, name: &str) {
        let kind = self.def.kind;
        let owners: Vec<String> = keys::find(name)
            .map(|k| k.kinds.iter().map(|k| k.to_string()).collect())
            .unwrap_or_default();
        if owners.is_empty() {
            let known = keys::of_kind(kind);
            unknown_key(self.errors, arg.span(), "key", name, &known);
        } else {
            self.errors.at(
                arg.span(),
                format!(
                    "`{name}` is not a key of {kind} PLPs (it belongs to {})",
                    owners.join(", ")
                ),
            );
        }
    }
}

/// `name: type [in lo..=hi] [, resolution = r] [, default = v]`.
struct ParamDecl {
    name: Ident,
    ty: syn::Type,
    range: Option<Expr>,
    extras: Args,
}

impl syn::parse::Parse for ParamDecl {
    fn parse(input: syn::parse::ParseStream) -> syn::Result<ParamDecl> {
        let name: Ident = input.parse()?;
        input.parse::<syn::Token![:]>()?;
        let ty: syn::Type = input.parse()?;
        let range = if input.peek(syn::Token![in]) {
            input.parse::<syn::Token![in]>()?;
            Some(input.parse()?)
        } else {
            None
        };
        let extras = if input.peek(syn::Token![,]) {
            input.parse::<syn::Token![,]>()?;
            input.parse()?
        } else {
            Args(Vec::new())
        };
        Ok(ParamDecl {
            name,
            ty,
            range,
            extras,
        })
    }
}

/// The PLP kind the attribute starts with.
fn kind(kind_arg: &Arg, errors: &mut Ctxt) -> Option<PlpKind> {
    match kind_arg.key.to_string().as_str() {
        "achieve" => Some(PlpKind::Achieve),
        "maintain" => Some(PlpKind::Maintain),
        "observe" => Some(PlpKind::Observe),
        "detect" => Some(PlpKind::Detect),
        other => {
            let what = "PLP kind (the first argument)";
            unknown_key(errors, kind_arg.span(), what, other, KINDS);
            None
        }
    }
}

/// Parses the attribute's arguments; `default_name` is the item's name.
pub fn parse(args: Args, default_name: &Ident, doc: String, errors: &mut Ctxt) -> Option<PlpDef> {
    let mut it = args.0.into_iter();
    let Some(kind_arg) = it.next() else {
        errors.at(
            Span::call_site(),
            "say what kind of PLP this is: `#[plp(achieve, …)]`, `maintain`, `observe` or `detect`",
        );
        return None;
    };
    let kind = kind(&kind_arg, errors)?;
    Some(keys_of(
        kind,
        kind_arg.span(),
        it,
        default_name,
        doc,
        errors,
    ))
}

/// Reads the keys after the kind.
fn keys_of(
    kind: PlpKind,
    kind_span: Span,
    args: impl Iterator<Item = Arg>,
    default_name: &Ident,
    doc: String,
    errors: &mut Ctxt,
) -> PlpDef {
    let mut p = Parser {
        errors,
        def: PlpDef {
            kind,
            kind_span,
            name: default_name.to_string(),
            world: None,
            steps: Vec::new(),
            spans: Vec::new(),
            checks: Vec::new(),
            params: Vec::new(),
            resources: Vec::new(),
        },
        counts: Default::default(),
    };
    if !doc.is_empty() {
        p.def.steps.push(Step {
            key: &keys::DOC,
            payload: Payload::Text(doc),
        });
    }
    let mut seen = Vec::new();
    for arg in args {
        p.key(&arg, &mut seen);
    }
    p.def
}

/// A stand-in for a PLP whose kind is missing or unknown (that error is
/// reported by [`parse`]): the keys read quietly as the kind that has the
/// most of them, so that the generated module still names the PLP and its
/// parameters and the graphs and systems using it report nothing more.
pub fn stand_in(args: Args, default_name: &Ident) -> PlpDef {
    let has = |kind: PlpKind| {
        let of_kind =
            |a: &&Arg| keys::find(&a.key.to_string()).is_some_and(|k| k.kinds.contains(&kind));
        args.0.iter().filter(of_kind).count()
    };
    let kinds = [
        PlpKind::Achieve,
        PlpKind::Maintain,
        PlpKind::Observe,
        PlpKind::Detect,
    ];
    let kind = kinds
        .into_iter()
        .rev()
        .max_by_key(|k| has(*k))
        .unwrap_or(PlpKind::Achieve);
    let span = args.0.first().map_or_else(Span::call_site, Arg::span);
    let rest = args.0.into_iter().skip(1);
    Ctxt::quietly(|c| keys_of(kind, span, rest, default_name, String::new(), c))
}
