//! `#[plp(kind, key = value, …)]`: parse → build and validate with the
//! `plp-core` builder → generate the item, its `plp()` function (the same
//! builder calls), its `__META` description for the graphs and systems that
//! use it, and the code rustc type-checks against the world.
//!
//! Parsing turns each key into one [`Step`], a builder call with its span and
//! the model path it fills. The steps are applied twice: here, to a real
//! `plp_core` builder whose diagnostics come back as spanned errors (the span
//! table maps each diagnostic's [`ModelPath`] to the token that produced it);
//! and in the generated `plp()`, as the same method calls.

use proc_macro2::{Span, TokenStream};
use quote::{format_ident, quote, quote_spanned};
use syn::spanned::Spanned;
use syn::{Expr, Ident, Item};

use plp_core::builder::{
    IntoPlp, PlpBuilder, PlpKindMarker, WithOutcomes, WithRuntimes, WithSuccessTermination,
};
use plp_core::diagnostic::{Code, Diagnostics, PathItem};
use plp_core::model::{ParameterKind, Plp, PlpKind, VarType};

use crate::args::{Arg, ArgValue, Args, Case, doc_of, list, rebase};
use crate::diag::{Ctxt, unknown_key};
use crate::expr::{self, Num};
use crate::values::{self, Dist, Ty};

/// One builder call.
#[derive(Clone)]
pub enum Step {
    Doc(String),
    Param {
        kind: ParameterKind,
        name: String,
        ty: VarType,
        default: Option<(plp_core::model::Value, TokenStream)>,
    },
    Exclusive(String),
    Quantity(String, Num),
    Precondition(String),
    Concurrency(String),
    Parallel(String, TokenStream),
    Mutex(String, TokenStream),
    CompleteMutex,
    SideEffect(String),
    Progress(String, Num),
    Repeat(String),
    FailureTermination(String),
    Success(Num),
    SuccessGiven(String, Num),
    Failure {
        name: String,
        cases: Vec<(Option<String>, Num)>,
        effects: Vec<String>,
        doc: String,
    },
    GeneralFailure(Num),
    GeneralFailureGiven(String, Num),
    Runtime(Dist),
    RuntimeGiven(String, Dist),
    FailureRuntime(Dist),
    FailureRuntimeGiven(String, Dist),
    SuccessTermination(String),
    Goal(String),
    Maintained(String),
    InitiallyTrue,
    TrueAfter(Dist),
    TrueAfterGiven(String, Dist),
    SuccessTimeout(Num),
    FailureTimeout(Num),
    Output(String),
    GroundTruth(String),
    FailureToObserve(Num),
    FailureToObserveGiven(String, Num),
    Correct(Num),
    CorrectGiven(String, Num),
    Condition(String),
    TruePositive(Num),
    TruePositiveGiven(String, Num),
    FalsePositiveRate(Num),
    DetectionTime(Dist),
    DetectionTimeGiven(String, Dist),
}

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

const KINDS: &[&str] = &["achieve", "maintain", "observe", "detect"];
const COMMON: &[&str] = &[
    "name",
    "world",
    "input",
    "output_param",
    "execution",
    "non_observable",
    "resource",
    "precondition",
    "concurrency",
    "parallel",
    "mutex",
    "complete_mutex",
    "side_effect",
    "progress",
    "repeat",
    "failure_termination",
];
const OUTCOMES: &[&str] = &["success", "failure", "general_failure"];
const RUNTIMES: &[&str] = &["runtime", "failure_runtime"];
fn kind_keys(kind: PlpKind) -> Vec<&'static str> {
    let mut k: Vec<&str> = COMMON.to_vec();
    match kind {
        PlpKind::Achieve => {
            k.extend(OUTCOMES);
            k.extend(RUNTIMES);
            k.extend(["goal", "success_termination"]);
        }
        PlpKind::Maintain => {
            k.extend(OUTCOMES);
            k.extend(RUNTIMES);
            k.extend([
                "maintained",
                "initially_true",
                "true_after",
                "success_termination",
                "success_timeout",
                "failure_timeout",
            ]);
        }
        PlpKind::Observe => {
            k.extend(RUNTIMES);
            k.extend(["output", "ground_truth", "failure_to_observe", "correct"]);
        }
        PlpKind::Detect => k.extend([
            "condition",
            "true_positive",
            "false_positive_rate",
            "detection_time",
        ]),
    }
    k
}
const ONCE: &[&str] = &[
    "name",
    "world",
    "complete_mutex",
    "repeat",
    "success",
    "general_failure",
    "runtime",
    "failure_runtime",
    "maintained",
    "initially_true",
    "true_after",
    "output",
    "ground_truth",
    "failure_to_observe",
    "correct",
    "condition",
    "true_positive",
    "false_positive_rate",
    "detection_time",
];

struct Parser<'e> {
    errors: &'e mut Ctxt,
    def: PlpDef,
    counts: std::collections::HashMap<&'static str, usize>,
}

impl Parser<'_> {
    fn push(&mut self, step: Step, span: Span, field: &'static str, indexed: bool) {
        let mut path = vec![PathItem::Field(field.to_string().into())];
        if indexed {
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
        self.def.steps.push(step);
    }

    fn cond(&mut self, e: &Expr) -> Option<String> {
        let t = expr::text(e, self.errors)?;
        self.def.checks.push(Check::Cond(e.clone()));
        Some(t)
    }

    fn conds(&mut self, arg: &Arg) -> Vec<(String, Span)> {
        let mut out = Vec::new();
        for e in self.exprs(arg) {
            if let Some(t) = self.cond(&e) {
                out.push((t, e.span()));
            }
        }
        out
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

    /// A probability key with optional conditional cases.
    fn prob(
        &mut self,
        arg: &Arg,
        field: &'static str,
        fixed: fn(Num) -> Step,
        given: fn(String, Num) -> Step,
    ) {
        for c in self.cases(arg) {
            let Some(n) = expr::num(&c.value, self.errors) else {
                continue;
            };
            let span = n.span;
            match &c.when {
                None => self.push(fixed(n), span, field, false),
                Some(w) => {
                    if let Some(t) = self.cond(w) {
                        self.push(given(t, n), w.span(), field, false);
                    }
                }
            }
        }
    }

    fn dist(
        &mut self,
        arg: &Arg,
        field: &'static str,
        fixed: fn(Dist) -> Step,
        given: fn(String, Dist) -> Step,
    ) {
        for c in self.cases(arg) {
            let Some(d) = values::dist(&c.value, self.errors) else {
                continue;
            };
            let span = d.span;
            match &c.when {
                None => self.push(fixed(d), span, field, false),
                Some(w) => {
                    if let Some(t) = self.cond(w) {
                        self.push(given(t, d), span, field, false);
                    }
                }
            }
        }
    }

    fn number(&mut self, arg: &Arg) -> Option<Num> {
        match &arg.value {
            ArgValue::Eq(e) => expr::num(e, self.errors),
            _ => {
                self.errors
                    .at(arg.span(), format!("write `{} = <number>`", arg.key));
                None
            }
        }
    }

    fn param(&mut self, arg: &Arg, kind: ParameterKind) {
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
        let step = Step::Param {
            kind,
            name: decl.name.to_string(),
            ty: model,
            default,
        };
        self.push(step, decl.name.span(), "parameters", true);
    }

    fn failure(&mut self, arg: &Arg) {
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
        let mut cases = Vec::new();
        let pcases = match &mode.value {
            ArgValue::Flag => {
                self.errors.at(
                    mode.span(),
                    format!(
                        "failure mode `{}` has no probability: `{} = 0.1`",
                        mode.key, mode.key
                    ),
                );
                return;
            }
            _ => self.cases(mode),
        };
        for c in pcases {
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
        let mut effects = Vec::new();
        let mut doc = String::new();
        for a in it {
            match (a.key.to_string().as_str(), &a.value) {
                ("effect", _) => {
                    for e in self.exprs(a) {
                        if let Some(t) = expr::assignment(&e, self.errors) {
                            self.def.checks.push(Check::Stmt(e));
                            effects.push(t);
                        }
                    }
                }
                (
                    "doc",
                    ArgValue::Eq(Expr::Lit(syn::ExprLit {
                        lit: syn::Lit::Str(s),
                        ..
                    })),
                ) => doc = s.value(),
                (k, _) => unknown_key(
                    self.errors,
                    a.span(),
                    "failure mode option",
                    k,
                    &["effect", "doc"],
                ),
            }
        }
        let step = Step::Failure {
            name: mode.key.to_string(),
            cases,
            effects,
            doc,
        };
        self.push(step, mode.span(), "failure_modes", true);
    }

    fn arg(&mut self, arg: &Arg) {
        let key = arg.key.to_string();
        match key.as_str() {
            "name" => match &arg.value {
                ArgValue::Eq(Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. })) => {
                    self.def.name = s.value();
                    self.def.spans.push((vec![PathItem::Field("name".into())], s.span()));
                }
                _ => self.errors.at(arg.span(), "write `name = \"my_plp\"`"),
            },
            "world" => match &arg.value {
                ArgValue::Eq(Expr::Path(p)) => self.def.world = Some(p.path.clone()),
                _ => self.errors.at(arg.span(), "write `world = MyWorld` (the struct marked `#[plp::world]`)"),
            },
            "input" => self.param(arg, ParameterKind::Input),
            "output_param" => self.param(arg, ParameterKind::Output),
            "execution" => self.param(arg, ParameterKind::Execution),
            "non_observable" => self.param(arg, ParameterKind::NonObservable),
            "resource" => {
                let ArgValue::List(ts, _) = &arg.value else {
                    return self.errors.at(arg.span(), "write `resource(arm)` or `resource(power = 2)`");
                };
                let args: Args = match syn::parse2(ts.clone()) {
                    Ok(a) => a,
                    Err(e) => return self.errors.push(e),
                };
                for a in &args.0 {
                    match &a.value {
                        ArgValue::Flag => {
                            self.def.resources.push((a.key.clone(), None));
                            self.push(Step::Exclusive(a.key.to_string()), a.span(), "resources", true);
                        }
                        ArgValue::Eq(e) => {
                            if let Some(n) = expr::num(e, self.errors) {
                                self.def.resources.push((a.key.clone(), Some(n.clone())));
                                self.push(Step::Quantity(a.key.to_string(), n), a.span(), "resources", true);
                            }
                        }
                        ArgValue::List(_, s) => self.errors.at(*s, "write `resource(arm)` or `resource(power = 2)`"),
                    }
                }
            }
            "precondition" => {
                for (t, s) in self.conds(arg) {
                    self.push(Step::Precondition(t), s, "preconditions", true);
                }
            }
            "concurrency" => {
                for (t, s) in self.conds(arg) {
                    self.push(Step::Concurrency(t), s, "concurrency_conditions", true);
                }
            }
            "parallel" | "mutex" => {
                for e in self.exprs(arg) {
                    let Expr::Path(p) = &e else {
                        self.errors.at(e.span(), "expected the path of another PLP item");
                        continue;
                    };
                    let Some(last) = p.path.segments.last() else { continue };
                    let name = last.ident.to_string();
                    let based = rebase(&p.path);
                    let tokens = quote_spanned!(e.span()=> #based::NAME);
                    let step = if key == "parallel" { Step::Parallel(name, tokens) } else { Step::Mutex(name, tokens) };
                    self.push(step, e.span(), "concurrent_modules", true);
                }
            }
            "complete_mutex" => self.flag(arg, Step::CompleteMutex, "complete_mutex"),
            "side_effect" => {
                for e in self.exprs(arg) {
                    if let Some(t) = expr::effect(&e, self.errors) {
                        self.def.checks.push(Check::Stmt(e.clone()));
                        self.push(Step::SideEffect(t), e.span(), "side_effects", true);
                    }
                }
            }
            "progress" => {
                let es = self.exprs(arg);
                let (Some(c), Some(f)) = (es.first(), es.get(1)) else {
                    return self.errors.at(arg.span(), "write `progress(condition, frequency = 0.5)`");
                };
                let f = if let Expr::Assign(a) = f { &*a.right } else { f };
                if let (Some(t), Some(n)) = (self.cond(c), expr::num(f, self.errors)) {
                    self.push(Step::Progress(t, n), c.span(), "progress_measures", true);
                }
            }
            "repeat" => {
                for (t, s) in self.conds(arg) {
                    self.push(Step::Repeat(t), s, "repeat", false);
                }
            }
            "failure_termination" => {
                for (t, s) in self.conds(arg) {
                    self.push(Step::FailureTermination(t), s, "failure_termination", true);
                }
            }
            "success_termination" => {
                for (t, s) in self.conds(arg) {
                    self.push(Step::SuccessTermination(t), s, "success_termination", true);
                }
            }
            "success" => self.prob(arg, "success", Step::Success, Step::SuccessGiven),
            "general_failure" => self.prob(arg, "general_failure", Step::GeneralFailure, Step::GeneralFailureGiven),
            "failure" => self.failure(arg),
            "runtime" => self.dist(arg, "runtime_success", Step::Runtime, Step::RuntimeGiven),
            "failure_runtime" => self.dist(arg, "runtime_failure", Step::FailureRuntime, Step::FailureRuntimeGiven),
            "goal" => {
                for e in self.exprs(arg) {
                    if let Some(t) = expr::assignment(&e, self.errors) {
                        self.def.checks.push(Check::Stmt(e.clone()));
                        self.push(Step::Goal(t), e.span(), "goal", true);
                    }
                }
            }
            "maintained" => {
                for (t, s) in self.conds(arg) {
                    self.push(Step::Maintained(t), s, "maintained", false);
                }
            }
            "initially_true" => self.flag(arg, Step::InitiallyTrue, "initially"),
            "true_after" => self.dist(arg, "initially", Step::TrueAfter, Step::TrueAfterGiven),
            "success_timeout" => {
                if let Some(n) = self.number(arg) {
                    self.push(Step::SuccessTimeout(n), arg.span(), "success_termination", true);
                }
            }
            "failure_timeout" => {
                if let Some(n) = self.number(arg) {
                    self.push(Step::FailureTimeout(n), arg.span(), "failure_termination", true);
                }
            }
            "output" => match &arg.value {
                ArgValue::Eq(e) if expr::single_ident(e).is_some() => {
                    let id = expr::single_ident(e).cloned();
                    if let Some(id) = id {
                        self.def.checks.push(Check::Output(id.clone(), None));
                        self.push(Step::Output(id.to_string()), id.span(), "output", false);
                    }
                }
                _ => self.errors.at(arg.span(), "write `output = variable` (the variable or output parameter that receives the observation)"),
            },
            "ground_truth" => match &arg.value {
                ArgValue::Eq(e) => {
                    if let Some(t) = expr::text(e, self.errors) {
                        for c in &mut self.def.checks {
                            if let Check::Output(_, g) = c {
                                *g = Some(e.clone());
                            }
                        }
                        self.def.checks.push(Check::Output(Ident::new("__plp_truth", e.span()), Some(e.clone())));
                        self.push(Step::GroundTruth(t), e.span(), "ground_truth", false);
                    }
                }
                _ => self.errors.at(arg.span(), "write `ground_truth = expression`"),
            },
            "failure_to_observe" => self.prob(arg, "failure_to_observe", Step::FailureToObserve, Step::FailureToObserveGiven),
            "correct" => self.prob(arg, "correct", Step::Correct, Step::CorrectGiven),
            "condition" => {
                for (t, s) in self.conds(arg) {
                    self.push(Step::Condition(t), s, "condition", false);
                }
            }
            "true_positive" => self.prob(arg, "true_positive", Step::TruePositive, Step::TruePositiveGiven),
            "false_positive_rate" => {
                if let Some(n) = self.number(arg) {
                    self.push(Step::FalsePositiveRate(n), arg.span(), "false_positive_rate", false);
                }
            }
            "detection_time" => self.dist(arg, "detection_time", Step::DetectionTime, Step::DetectionTimeGiven),
            _ => self.errors.at(arg.span(), format!("unhandled key `{key}`")),
        }
    }

    fn flag(&mut self, arg: &Arg, step: Step, field: &'static str) {
        if !matches!(arg.value, ArgValue::Flag) {
            self.errors.at(
                arg.span(),
                format!("`{}` is a flag and takes no value", arg.key),
            );
            return;
        }
        self.push(step, arg.span(), field, false);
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

/// Parses the attribute's arguments; `default_name` is the item's name.
pub fn parse(args: Args, default_name: &Ident, doc: String, errors: &mut Ctxt) -> Option<PlpDef> {
    let mut it = args.0.into_iter().peekable();
    let kind_arg = it.next();
    let Some(kind_arg) = kind_arg else {
        errors.at(
            Span::call_site(),
            "say what kind of PLP this is: `#[plp(achieve, …)]`, `maintain`, `observe` or `detect`",
        );
        return None;
    };
    let kind = match kind_arg.key.to_string().as_str() {
        "achieve" => PlpKind::Achieve,
        "maintain" => PlpKind::Maintain,
        "observe" => PlpKind::Observe,
        "detect" => PlpKind::Detect,
        other => {
            unknown_key(
                errors,
                kind_arg.span(),
                "PLP kind (the first argument)",
                other,
                KINDS,
            );
            return None;
        }
    };
    let mut p = Parser {
        errors,
        def: PlpDef {
            kind,
            kind_span: kind_arg.span(),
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
        p.def.steps.push(Step::Doc(doc));
    }
    let keys = kind_keys(kind);
    let mut seen: Vec<(String, Span)> = Vec::new();
    for arg in it {
        let key = arg.key.to_string();
        if !keys.contains(&key.as_str()) {
            let other = [
                PlpKind::Achieve,
                PlpKind::Maintain,
                PlpKind::Observe,
                PlpKind::Detect,
            ]
            .into_iter()
            .filter(|k| kind_keys(*k).contains(&key.as_str()))
            .map(|k| k.to_string())
            .collect::<Vec<_>>();
            if other.is_empty() {
                unknown_key(p.errors, arg.span(), "key", &key, &keys);
            } else {
                p.errors.at(
                    arg.span(),
                    format!(
                        "`{key}` is not a key of {kind} PLPs (it belongs to {})",
                        other.join(", ")
                    ),
                );
            }
            continue;
        }
        if ONCE.contains(&key.as_str()) && arg_is_single(&arg) {
            if seen.iter().any(|(k, _)| *k == key) {
                p.errors.at(
                    arg.span(),
                    format!("duplicate key `{key}`: it may be given once"),
                );
                continue;
            }
            seen.push((key, arg.span()));
        }
        p.arg(&arg);
    }
    Some(p.def)
}

fn arg_is_single(_arg: &Arg) -> bool {
    true
}

// ── in-macro build and validation ──────────────────────────────────────────

fn common<K: PlpKindMarker>(b: PlpBuilder<K>, s: &Step) -> PlpBuilder<K> {
    match s {
        Step::Doc(d) => b.doc(d.as_str()),
        Step::Param {
            kind,
            name,
            ty,
            default,
        } => match kind {
            ParameterKind::Input => b.input(name, ty.clone()),
            ParameterKind::Output => b.output_param(name, ty.clone()),
            ParameterKind::Execution => {
                let v = default
                    .as_ref()
                    .map(|d| d.0)
                    .unwrap_or(plp_core::model::Value::Bool(false));
                b.execution_param(name, ty.clone(), v)
            }
            ParameterKind::NonObservable => b.non_observable_param(name, ty.clone()),
        },
        Step::Exclusive(r) => b.requires_exclusive(r.as_str()),
        Step::Quantity(r, n) => b.requires_quantity(r.as_str(), n.text.as_str()),
        Step::Precondition(t) => b.precondition(t.as_str()),
        Step::Concurrency(t) => b.concurrency_condition(t.as_str()),
        Step::Parallel(n, _) => b.parallel_with(n.as_str()),
        Step::Mutex(n, _) => b.mutex_with(n.as_str()),
        Step::CompleteMutex => b.complete_mutex(),
        Step::SideEffect(t) => b.side_effect(t.as_str()),
        Step::Progress(t, n) => b.progress_measure(t.as_str(), n.text.as_str()),
        Step::Repeat(t) => b.repeat_while(t.as_str()),
        Step::FailureTermination(t) => b.failure_termination(t.as_str()),
        _ => b,
    }
}

fn outcomes<K: WithOutcomes>(b: PlpBuilder<K>, s: &Step) -> PlpBuilder<K> {
    match s {
        Step::Success(n) => b.success(n.text.as_str()),
        Step::SuccessGiven(c, n) => b.success_given(c.as_str(), n.text.as_str()),
        Step::GeneralFailure(n) => b.general_failure(n.text.as_str()),
        Step::GeneralFailureGiven(c, n) => b.general_failure_given(c.as_str(), n.text.as_str()),
        Step::Failure {
            name,
            cases,
            effects,
            doc,
        } => b.failure_mode_with(name.as_str(), |mut m| {
            for (when, n) in cases {
                m = match when {
                    Some(c) => m.probability_given(c.as_str(), n.text.as_str()),
                    None => m.probability(n.text.as_str()),
                };
            }
            for e in effects {
                m = m.effect(e.as_str());
            }
            if !doc.is_empty() {
                m = m.doc(doc.as_str());
            }
            m
        }),
        _ => b,
    }
}

fn runtimes<K: WithRuntimes>(b: PlpBuilder<K>, s: &Step) -> PlpBuilder<K> {
    match s {
        Step::Runtime(d) => b.runtime(d.model()),
        Step::RuntimeGiven(c, d) => b.runtime_given(c.as_str(), d.model()),
        Step::FailureRuntime(d) => b.failure_runtime(d.model()),
        Step::FailureRuntimeGiven(c, d) => b.failure_runtime_given(c.as_str(), d.model()),
        _ => b,
    }
}

fn success_term<K: WithSuccessTermination>(b: PlpBuilder<K>, s: &Step) -> PlpBuilder<K> {
    match s {
        Step::SuccessTermination(t) => b.success_termination(t.as_str()),
        _ => b,
    }
}

/// Builds the PLP with the `plp-core` builder, as the generated code will.
pub fn build(def: &PlpDef) -> (Plp, Diagnostics) {
    let name = def.name.as_str();
    let steps = &def.steps;
    match def.kind {
        PlpKind::Achieve => steps
            .iter()
            .fold(Plp::achieve(name), |b, s| {
                let b = success_term(runtimes(outcomes(common(b, s), s), s), s);
                match s {
                    Step::Goal(t) => b.goal(t.as_str()),
                    _ => b,
                }
            })
            .into_plp(),
        PlpKind::Maintain => steps
            .iter()
            .fold(Plp::maintain(name), |b, s| {
                let b = success_term(runtimes(outcomes(common(b, s), s), s), s);
                match s {
                    Step::Maintained(t) => b.maintained(t.as_str()),
                    Step::InitiallyTrue => b.initially_true(),
                    Step::TrueAfter(d) => b.true_after(d.model()),
                    Step::TrueAfterGiven(c, d) => b.true_after_given(c.as_str(), d.model()),
                    Step::SuccessTimeout(n) => b.success_timeout(n.text.as_str()),
                    Step::FailureTimeout(n) => b.failure_timeout(n.text.as_str()),
                    _ => b,
                }
            })
            .into_plp(),
        PlpKind::Observe => steps
            .iter()
            .fold(Plp::observe(name), |b, s| {
                let b = runtimes(common(b, s), s);
                match s {
                    Step::Output(o) => b.output(o.as_str()),
                    Step::GroundTruth(t) => b.ground_truth(t.as_str()),
                    Step::FailureToObserve(n) => b.failure_to_observe(n.text.as_str()),
                    Step::FailureToObserveGiven(c, n) => {
                        b.failure_to_observe_given(c.as_str(), n.text.as_str())
                    }
                    Step::Correct(n) => b.correct(n.text.as_str()),
                    Step::CorrectGiven(c, n) => b.correct_given(c.as_str(), n.text.as_str()),
                    _ => b,
                }
            })
            .into_plp(),
        PlpKind::Detect => steps
            .iter()
            .fold(Plp::detect(name), |b, s| {
                let b = common(b, s);
                match s {
                    Step::Condition(t) => b.condition(t.as_str()),
                    Step::TruePositive(n) => b.true_positive(n.text.as_str()),
                    Step::TruePositiveGiven(c, n) => {
                        b.true_positive_given(c.as_str(), n.text.as_str())
                    }
                    Step::FalsePositiveRate(n) => b.false_positive_rate(n.text.as_str()),
                    Step::DetectionTime(d) => b.detection_time(d.model()),
                    Step::DetectionTimeGiven(c, d) => b.detection_time_given(c.as_str(), d.model()),
                    _ => b,
                }
            })
            .into_plp(),
    }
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

fn step_tokens(s: &Step) -> TokenStream {
    match s {
        Step::Doc(d) => quote!(.doc(#d)),
        Step::Param {
            kind,
            name,
            ty,
            default,
        } => {
            let t = values::ty_tokens(ty);
            match kind {
                ParameterKind::Input => quote!(.input(#name, #t)),
                ParameterKind::Output => quote!(.output_param(#name, #t)),
                ParameterKind::NonObservable => quote!(.non_observable_param(#name, #t)),
                ParameterKind::Execution => {
                    let v = default
                        .as_ref()
                        .map(|d| d.1.clone())
                        .unwrap_or(quote!(false));
                    quote!(.execution_param(#name, #t, #v))
                }
            }
        }
        Step::Exclusive(r) => quote!(.requires_exclusive(#r)),
        Step::Quantity(r, n) => {
            let n = &n.text;
            quote!(.requires_quantity(#r, #n))
        }
        Step::Precondition(t) => quote!(.precondition(#t)),
        Step::Concurrency(t) => quote!(.concurrency_condition(#t)),
        Step::Parallel(_, p) => quote!(.parallel_with(#p)),
        Step::Mutex(_, p) => quote!(.mutex_with(#p)),
        Step::CompleteMutex => quote!(.complete_mutex()),
        Step::SideEffect(t) => quote!(.side_effect(#t)),
        Step::Progress(t, n) => {
            let n = &n.text;
            quote!(.progress_measure(#t, #n))
        }
        Step::Repeat(t) => quote!(.repeat_while(#t)),
        Step::FailureTermination(t) => quote!(.failure_termination(#t)),
        Step::SuccessTermination(t) => quote!(.success_termination(#t)),
        Step::Goal(t) => quote!(.goal(#t)),
        Step::Failure {
            name,
            cases,
            effects,
            doc,
        } => {
            let cs = cases.iter().map(|(w, n)| {
                let n = &n.text;
                match w {
                    Some(c) => quote!(.probability_given(#c, #n)),
                    None => quote!(.probability(#n)),
                }
            });
            let doc = (!doc.is_empty()).then(|| quote!(.doc(#doc)));
            quote!(.failure_mode_with(#name, |m| m #(#cs)* #(.effect(#effects))* #doc))
        }
        Step::Maintained(t) => quote!(.maintained(#t)),
        Step::InitiallyTrue => quote!(.initially_true()),
        Step::Output(o) => quote!(.output(#o)),
        Step::GroundTruth(t) => quote!(.ground_truth(#t)),
        Step::Condition(t) => quote!(.condition(#t)),
        Step::Success(n) => prob("success", None, n),
        Step::SuccessGiven(c, n) => prob("success_given", Some(c), n),
        Step::GeneralFailure(n) => prob("general_failure", None, n),
        Step::GeneralFailureGiven(c, n) => prob("general_failure_given", Some(c), n),
        Step::FailureToObserve(n) => prob("failure_to_observe", None, n),
        Step::FailureToObserveGiven(c, n) => prob("failure_to_observe_given", Some(c), n),
        Step::Correct(n) => prob("correct", None, n),
        Step::CorrectGiven(c, n) => prob("correct_given", Some(c), n),
        Step::TruePositive(n) => prob("true_positive", None, n),
        Step::TruePositiveGiven(c, n) => prob("true_positive_given", Some(c), n),
        Step::FalsePositiveRate(n) => prob("false_positive_rate", None, n),
        Step::SuccessTimeout(n) => prob("success_timeout", None, n),
        Step::FailureTimeout(n) => prob("failure_timeout", None, n),
        Step::Runtime(d) => dist("runtime", None, d),
        Step::RuntimeGiven(c, d) => dist("runtime_given", Some(c), d),
        Step::FailureRuntime(d) => dist("failure_runtime", None, d),
        Step::FailureRuntimeGiven(c, d) => dist("failure_runtime_given", Some(c), d),
        Step::TrueAfter(d) => dist("true_after", None, d),
        Step::TrueAfterGiven(c, d) => dist("true_after_given", Some(c), d),
        Step::DetectionTime(d) => dist("detection_time", None, d),
        Step::DetectionTimeGiven(c, d) => dist("detection_time_given", Some(c), d),
    }
}

fn prob(method: &str, cond: Option<&String>, n: &Num) -> TokenStream {
    let m = format_ident!("{}", method);
    let t = &n.text;
    match cond {
        Some(c) => quote!(.#m(#c, #t)),
        None => quote!(.#m(#t)),
    }
}

fn dist(method: &str, cond: Option<&String>, d: &Dist) -> TokenStream {
    let m = format_ident!("{}", method);
    let t = d.tokens();
    match cond {
        Some(c) => quote!(.#m(#c, #t)),
        None => quote!(.#m(#t)),
    }
}

/// The items generated into the PLP's module: `NAME`, `plp()`, the hidden
/// `__Params` type (one `Param<i>` impl per parameter, for the type of each
/// binding) and `__META` description (for the compile-time checks of the
/// graphs and systems using the PLP), and, with a world, the check code.
fn generated(def: &PlpDef, valid: bool) -> TokenStream {
    let name = &def.name;
    let ctor = format_ident!("{}", def.kind.to_string(), span = def.kind_span);
    let steps = def.steps.iter().map(step_tokens);
    let body = if valid {
        quote!(::plp::__private::finish_plp(::plp::__private::Plp::#ctor(NAME) #(#steps)*))
    } else {
        quote!(::plp::__private::invalid(NAME))
    };
    let param_impls = def.params.iter().enumerate().map(
        |(i, (_, t, _))| quote!(impl ::plp::__private::Param<#i> for __Params { type Ty = #t; }),
    );
    let param_names = def.params.iter().map(|(n, _, _)| n.to_string());
    let ranges = def.steps.iter().filter_map(|s| match s {
        Step::Param { ty, .. } => Some(values::param_range(ty)),
        _ => None,
    });
    let required = def
        .params
        .iter()
        .filter(|p| p.2 == ParameterKind::Input)
        .map(|(n, _, _)| n.to_string());
    let modules = def.steps.iter().filter_map(|s| match s {
        Step::Parallel(_, t) | Step::Mutex(_, t) => Some(t),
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
    let world = def.world.as_ref().map(|w| {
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
    });
    // Each outcome of a PLP its conditions read is one of that PLP's (PLP0002).
    let outcomes = def.checks.iter().flat_map(|c| {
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
    });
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

        #world
    }
}

/// The whole expansion of `#[plp(…)]`.
pub fn expand(attr: TokenStream, item: TokenStream) -> TokenStream {
    let args: Args = match syn::parse2(attr) {
        Ok(a) => a,
        Err(e) => {
            let e = e.to_compile_error();
            return quote!(#e #item);
        }
    };
    let item: Item = match syn::parse2(item.clone()) {
        Ok(i) => i,
        Err(e) => return e.to_compile_error(),
    };
    let (ident, attrs, vis) = match &item {
        Item::Mod(m) if m.content.is_some() => (m.ident.clone(), &m.attrs, m.vis.clone()),
        Item::Fn(f) => (f.sig.ident.clone(), &f.attrs, f.vis.clone()),
        Item::Mod(m) => {
            let e = syn::Error::new(
                m.span(),
                "`#[plp]` goes on an inline module (`mod name { … }`) or a function",
            );
            let e = e.to_compile_error();
            return quote!(#e #item);
        }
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
    let Some(def) = parse(args, &ident, doc, &mut errors) else {
        let e = errors.into_compile_errors();
        return quote!(#e #item);
    };
    // Validate even after key errors (all errors at once), but leave out
    // missing fields then: a misspelt `runtim` would also report "no runtime".
    let parse_failed = !errors.is_empty();
    validate(&def, &mut errors, def.kind_span, parse_failed);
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
