//! Printing a [`Plp`] back as the source users write PLPs in: the builder
//! calls that rebuild it ([`plp_builder_code`], wrapped in a function by
//! [`plp_builder_fn`] and in a whole module by [`plp_builder_module`]), and
//! the `#[plp::plp(…)]` attribute the macros read ([`plp_attribute`]). They
//! let learned PLPs be emitted as code (`plp learn --emit rust`).
//!
//! **Builder code.** Every field of the model is printed, in the order the
//! builder's own examples use (the PLP's doc, parameters, resources,
//! conditions, concurrency, side effects, progress measures, repeat, then the
//! kind's fields), and building the printed code gives back an equal PLP.
//! Expressions are passed as text in the model's syntax (their
//! [`Display`](std::fmt::Display) form, which parses back to the same
//! expression); numbers as `f64` literals when the literal converts back to
//! the same [`Decimal`] (the builder converts an `f64` exactly as it prints),
//! otherwise as decimal text (`"0.1234567890123456789"`), which the builder
//! also accepts. A conditional value ([`Given::Cases`]) prints one
//! `_given(condition, value)` call per case, in order; a last case whose
//! condition is the literal `true`, after other cases, prints as the plain
//! setter, which the builder places last (that is how the builder itself
//! stores a fallback).
//!
//! One thing in the model has no builder call: a conditional value with no
//! case at all (`Given::Cases(vec![])`). The printer says so in a `//`
//! comment at its place in the chain and leaves it out (the builder then
//! applies the field's default, or reports a missing required field).
//!
//! The printed code uses the names of the prelude (`use plp_core::prelude::*;`,
//! or `plp::prelude` with the facade crate) and may use `?` (for decimals that
//! have no exact `f64` form, and at the end: `.build()?`), so it goes in a
//! function returning `Result<_, Diagnostics>`.
//!
//! ```
//! use plp_core::builder::code::plp_builder_code;
//! use plp_core::prelude::*;
//! let p = Plp::achieve("open_door").goal("door_open = true").success(0.9)
//!     .failure_mode("stuck", 0.1).runtime(Distribution::uniform(2.0, 5.0)).build()?;
//! assert_eq!(plp_builder_code(&p), "\
//! Plp::achieve(\"open_door\")
//!     .goal(\"door_open = true\")
//!     .success(0.9)
//!     .failure_mode(\"stuck\", 0.1)
//!     .runtime(Distribution::uniform(2.0, 5.0))
//!     .build()?");
//! # Ok::<(), Diagnostics>(())
//! ```

mod attribute;

pub use attribute::plp_attribute;

use crate::decimal::Decimal;
use crate::expr::{Assignment, Expr};
use crate::model::{
    ConcurrentModule, Distribution, FailureMode, Given, Initially, Parameter, ParameterKind, Plp,
    PlpBody, ResourceUse, Termination, Value, VarType,
};

/// One line of a method chain: a call (`success(0.9)`, printed `.success(0.9)`)
/// or a comment.
enum Line {
    Call(String),
    Comment(String),
}

/// A method chain being printed: its head (`Plp::achieve("x")`) and lines.
struct Chain {
    head: String,
    lines: Vec<Line>,
}

impl Chain {
    fn call(&mut self, text: String) {
        self.lines.push(Line::Call(text));
    }

    fn comment(&mut self, text: String) {
        self.lines.push(Line::Comment(text));
    }

    /// The chain, one call per line below the head, each indented four
    /// spaces more than `indent`, ending with `.build()?`.
    fn render(&self, indent: &str) -> String {
        let mut out = self.head.clone();
        for line in &self.lines {
            out.push('\n');
            out.push_str(indent);
            out.push_str("    ");
            match line {
                Line::Call(c) => {
                    out.push('.');
                    out.push_str(c);
                }
                Line::Comment(c) => {
                    out.push_str("// ");
                    out.push_str(c);
                }
            }
        }
        out.push('\n');
        out.push_str(indent);
        out.push_str("    .build()?");
        out
    }
}

/// The builder code that rebuilds `plp`: an expression ending in
/// `.build()?`, for a function returning `Result<_, Diagnostics>` with the
/// prelude in scope.
///
/// ```
/// use plp_core::builder::code::plp_builder_code;
/// use plp_core::prelude::*;
/// let p = Plp::observe("look").output("seen").ground_truth("door_open")
///     .correct_given("dark", 0.7).correct(0.98)
///     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
/// let code = plp_builder_code(&p);
/// assert!(code.contains(".correct_given(\"dark\", 0.7)\n    .correct(0.98)"));
/// assert!(code.ends_with(".build()?"));
/// # Ok::<(), Diagnostics>(())
/// ```
pub fn plp_builder_code(plp: &Plp) -> String {
    chain(plp).render("")
}

/// [`plp_builder_code`] in a function named after the PLP, returning
/// `Result<Plp, Diagnostics>`:
///
/// ```text
/// /// Builds the PLP `open_door`.
/// pub fn open_door() -> Result<Plp, Diagnostics> {
///     let plp = Plp::achieve("open_door")
///         …
///         .build()?;
///     Ok(plp)
/// }
/// ```
///
/// A PLP named like a Rust keyword gets a raw identifier (`r#type`), or
/// `plp_self` and the like for the keywords that cannot be raw.
///
/// ```
/// use plp_core::builder::code::plp_builder_fn;
/// use plp_core::prelude::*;
/// let p = Plp::detect("wall").condition("distance < 1").build()?;
/// let f = plp_builder_fn(&p);
/// assert!(f.starts_with("/// Builds the PLP `wall`.\npub fn wall() -> Result<Plp, Diagnostics> {\n"));
/// assert!(f.contains("    let plp = Plp::detect(\"wall\")\n        .condition(\"distance < 1\")"));
/// assert!(f.ends_with("        .build()?;\n    Ok(plp)\n}\n"));
/// # Ok::<(), Diagnostics>(())
/// ```
pub fn plp_builder_fn(plp: &Plp) -> String {
    let body = chain(plp).render("    ");
    format!(
        "/// Builds the PLP `{}`.\npub fn {}() -> Result<Plp, Diagnostics> {{\n    let plp = {body};\n    Ok(plp)\n}}\n",
        plp.name,
        fn_ident(&plp.name)
    )
}

/// A whole Rust module: a header, `use <prelude>::*;`, one
/// [`plp_builder_fn`] per PLP, and `plps()` returning them all in order
/// (`plps_all()` should a PLP be named `plps`). `prelude` is the path of the
/// prelude to import: `plp_core::prelude`, or `plp::prelude` with the facade
/// crate. The module allows `clippy::approx_constant` (a learned number may
/// come close to π or e).
///
/// ```
/// use plp_core::builder::code::plp_builder_module;
/// let system = plp_core::reference::door_crossing()?;
/// let module = plp_builder_module(&system.plps, "plp::prelude");
/// assert!(module.contains("use plp::prelude::*;"));
/// assert!(module.contains("pub fn is_door_open() -> Result<Plp, Diagnostics> {"));
/// assert!(module.contains("Ok(vec![move_to()?, is_door_open()?, open_door()?])"));
/// # Ok::<(), plp_core::Diagnostics>(())
/// ```
pub fn plp_builder_module(plps: &[Plp], prelude: &str) -> String {
    let mut out = String::from(
        "//! PLPs in builder code, printed by `plp_core::builder::code::plp_builder_module`.\n\n\
         #![allow(clippy::approx_constant)]\n\n",
    );
    out.push_str(&format!("use {prelude}::*;\n"));
    for p in plps {
        out.push('\n');
        out.push_str(&plp_builder_fn(p));
    }
    let all = if plps.iter().any(|p| p.name == "plps") {
        "plps_all"
    } else {
        "plps"
    };
    let calls: Vec<String> = plps
        .iter()
        .map(|p| format!("{}()?", fn_ident(&p.name)))
        .collect();
    out.push_str(&format!(
        "\n/// Every PLP of this module, in order.\npub fn {all}() -> Result<Vec<Plp>, Diagnostics> {{\n    Ok(vec![{}])\n}}\n",
        calls.join(", ")
    ));
    out
}

/// Rust's keywords (strict, reserved, and those of edition 2024), which a
/// plain identifier may not be.
pub(crate) fn is_rust_keyword(name: &str) -> bool {
    const KEYWORDS: &[&str] = &[
        "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn",
        "for", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref",
        "return", "self", "Self", "static", "struct", "super", "trait", "true", "type", "unsafe",
        "use", "where", "while", "async", "await", "dyn", "abstract", "become", "box", "do",
        "final", "macro", "override", "priv", "typeof", "unsized", "virtual", "yield", "try",
        "gen", "_",
    ];
    KEYWORDS.contains(&name)
}

/// A function or item name for a PLP: the name itself, a raw identifier for
/// a keyword, `plp_<name>` for the keywords that cannot be raw.
pub(crate) fn fn_ident(name: &str) -> String {
    if !is_rust_keyword(name) {
        name.to_string()
    } else if matches!(name, "self" | "Self" | "super" | "crate" | "_") {
        format!("plp_{name}")
    } else {
        format!("r#{name}")
    }
}

/// A Rust string literal.
fn lit(text: &str) -> String {
    format!("{text:?}")
}

/// The `f64` that converts back to exactly `d`, if there is one.
pub(crate) fn exact_f64(d: Decimal) -> Option<f64> {
    let f = d.to_f64();
    (Decimal::from_f64(f) == Some(d)).then_some(f)
}

/// A number argument of a builder call (`impl IntoDecimal`): an `f64`
/// literal, or decimal text.
fn num(d: Decimal) -> String {
    match exact_f64(d) {
        Some(f) => format!("{f:?}"),
        None => lit(&d.to_string()),
    }
}

/// An expression of type [`Decimal`].
fn decimal_expr(d: Decimal) -> String {
    match d.to_i64() {
        Some(i) if d.is_integer() => format!("Decimal::from_int({i})"),
        _ => format!("{}.into_decimal()?", lit(&d.to_string())),
    }
}

/// A [`Distribution`]: its constructor when every parameter is an exact
/// `f64`, otherwise the variant with exact decimals.
fn dist(d: &Distribution) -> String {
    let params = d.parameters();
    if params.iter().all(|(_, v)| exact_f64(*v).is_some()) {
        let args: Vec<String> = params.iter().map(|(_, v)| num(*v)).collect();
        return format!("Distribution::{}({})", d.kind_name(), args.join(", "));
    }
    let variant = match d {
        Distribution::Uniform { .. } => "Uniform",
        Distribution::Exponential { .. } => "Exponential",
        Distribution::Normal { .. } => "Normal",
        Distribution::Gamma { .. } => "Gamma",
        Distribution::LogNormal { .. } => "LogNormal",
        Distribution::Constant { .. } => "Constant",
    };
    let fields: Vec<String> = params
        .iter()
        .map(|(n, v)| format!("{n}: {}", decimal_expr(*v)))
        .collect();
    format!("Distribution::{variant} {{ {} }}", fields.join(", "))
}

fn var_type(t: &VarType) -> String {
    match t {
        VarType::Bool => "VarType::Bool".into(),
        VarType::Int { lo, hi } => format!("VarType::Int {{ lo: {lo}, hi: {hi} }}"),
        VarType::Real { lo, hi, resolution } => format!(
            "VarType::Real {{ lo: {}, hi: {}, resolution: {} }}",
            decimal_expr(*lo),
            decimal_expr(*hi),
            decimal_expr(*resolution)
        ),
    }
}

/// A value as an `impl IntoValue` argument.
fn value_arg(v: &Value) -> String {
    match v {
        Value::Bool(b) => b.to_string(),
        Value::Num(d) => match exact_f64(*d) {
            Some(f) => format!("{f:?}"),
            None => format!("Value::Num({})", decimal_expr(*d)),
        },
    }
}

/// A value as an expression of type [`Value`].
fn value_expr(v: &Value) -> String {
    match v {
        Value::Bool(b) => format!("Value::Bool({b})"),
        Value::Num(d) => format!("Value::Num({})", decimal_expr(*d)),
    }
}

fn expr_arg(e: &Expr) -> String {
    lit(&e.to_string())
}

fn assignments_arg(a: &[Assignment]) -> String {
    let parts: Vec<String> = a.iter().map(ToString::to_string).collect();
    lit(&parts.join("; "))
}

/// The calls of a possibly conditional value: `given` per case, then `set`
/// for a fixed value or a last `true` case.
fn given<T>(
    c: &mut Chain,
    field: &str,
    value: &Given<T>,
    set: &str,
    given: &str,
    arg: &dyn Fn(&T) -> String,
) {
    match value {
        Given::Always(v) => c.call(format!("{set}({})", arg(v))),
        Given::Cases(cases) if cases.is_empty() => c.comment(format!(
            "`{field}` is a conditional value with no case, which no builder call gives: left out"
        )),
        Given::Cases(cases) => {
            let (cases, fallback) = match cases.split_last() {
                // A lone `true` case stays a case: the plain setter would
                // build a fixed value.
                Some((last, rest)) if last.when == Expr::Bool(true) && !rest.is_empty() => {
                    (rest, Some(&last.then))
                }
                _ => (&cases[..], None),
            };
            for case in cases {
                c.call(format!(
                    "{given}({}, {})",
                    expr_arg(&case.when),
                    arg(&case.then)
                ));
            }
            if let Some(v) = fallback {
                c.call(format!("{set}({})", arg(v)));
            }
        }
    }
}

fn prob(p: &Decimal) -> String {
    num(*p)
}

fn parameter(p: &Parameter) -> String {
    let ty = var_type(&p.ty);
    let name = lit(&p.name);
    if p.doc.is_empty() {
        match (p.kind, &p.default) {
            (ParameterKind::Input, None) => return format!("input({name}, {ty})"),
            (ParameterKind::Output, None) => return format!("output_param({name}, {ty})"),
            (ParameterKind::NonObservable, None) => {
                return format!("non_observable_param({name}, {ty})");
            }
            (ParameterKind::Execution, Some(v)) => {
                return format!("execution_param({name}, {ty}, {})", value_arg(v));
            }
            _ => {}
        }
    }
    let kind = match p.kind {
        ParameterKind::Input => "Input",
        ParameterKind::Output => "Output",
        ParameterKind::Execution => "Execution",
        ParameterKind::NonObservable => "NonObservable",
    };
    let default = match &p.default {
        Some(v) => format!("Some({})", value_expr(v)),
        None => "None".into(),
    };
    format!(
        "parameter(Parameter {{ name: {name}.into(), ty: {ty}, kind: ParameterKind::{kind}, default: {default}, doc: {}.into() }})",
        lit(&p.doc)
    )
}

fn failure_mode(c: &mut Chain, m: &FailureMode) {
    if let (Given::Always(p), true, true) = (&m.probability, m.effects.is_empty(), m.doc.is_empty())
    {
        c.call(format!("failure_mode({}, {})", lit(&m.name), prob(p)));
        return;
    }
    let mut inner = Chain {
        head: "m".into(),
        lines: Vec::new(),
    };
    given(
        &mut inner,
        &format!("failure mode `{}` › probability", m.name),
        &m.probability,
        "probability",
        "probability_given",
        &prob,
    );
    if !m.effects.is_empty() {
        inner.call(format!("effect({})", assignments_arg(&m.effects)));
    }
    if !m.doc.is_empty() {
        inner.call(format!("doc({})", lit(&m.doc)));
    }
    let mut calls = String::from("m");
    for line in &inner.lines {
        match line {
            Line::Call(t) => {
                calls.push('.');
                calls.push_str(t);
            }
            Line::Comment(t) => c.comment(t.clone()),
        }
    }
    c.call(format!("failure_mode_with({}, |m| {calls})", lit(&m.name)));
}

/// The calls shared by achieve and maintain: success, failure modes and the
/// general failure.
fn outcomes(
    c: &mut Chain,
    success: &Given<Decimal>,
    modes: &[FailureMode],
    general: Option<&Given<Decimal>>,
) {
    given(c, "success", success, "success", "success_given", &prob);
    for m in modes {
        failure_mode(c, m);
    }
    if let Some(g) = general {
        given(
            c,
            "general_failure",
            g,
            "general_failure",
            "general_failure_given",
            &prob,
        );
    }
}

fn runtimes(c: &mut Chain, success: &Given<Distribution>, failure: Option<&Given<Distribution>>) {
    given(
        c,
        "runtime_success",
        success,
        "runtime",
        "runtime_given",
        &dist,
    );
    if let Some(f) = failure {
        given(
            c,
            "runtime_failure",
            f,
            "failure_runtime",
            "failure_runtime_given",
            &dist,
        );
    }
}

fn terminations(c: &mut Chain, ts: &[Termination], when: &str, after: &str) {
    for t in ts {
        match t {
            Termination::When(e) => c.call(format!("{when}({})", expr_arg(e))),
            Termination::After(d) => c.call(format!("{after}({})", num(*d))),
        }
    }
}

fn chain(plp: &Plp) -> Chain {
    let mut c = Chain {
        head: format!("Plp::{}({})", plp.kind(), lit(&plp.name)),
        lines: Vec::new(),
    };
    if !plp.doc.is_empty() {
        c.call(format!("doc({})", lit(&plp.doc)));
    }
    for p in &plp.parameters {
        c.call(parameter(p));
    }
    for r in &plp.resources {
        match r.usage {
            ResourceUse::Exclusive => c.call(format!("requires_exclusive({})", lit(&r.resource))),
            ResourceUse::Quantity(q) => c.call(format!(
                "requires_quantity({}, {})",
                lit(&r.resource),
                num(q)
            )),
        }
    }
    for e in &plp.preconditions {
        c.call(format!("precondition({})", expr_arg(e)));
    }
    for e in &plp.concurrency_conditions {
        c.call(format!("concurrency_condition({})", expr_arg(e)));
    }
    for m in &plp.concurrent_modules {
        match m {
            ConcurrentModule::Parallel(p) => c.call(format!("parallel_with({})", lit(p))),
            ConcurrentModule::Mutex(p) => c.call(format!("mutex_with({})", lit(p))),
        }
    }
    if plp.complete_mutex {
        c.call("complete_mutex()".into());
    }
    for fx in &plp.side_effects {
        c.call(format!("side_effect({})", lit(&fx.to_string())));
    }
    for m in &plp.progress_measures {
        c.call(format!(
            "progress_measure({}, {})",
            expr_arg(&m.condition),
            num(m.frequency)
        ));
    }
    if let Some(r) = &plp.repeat {
        c.call(format!("repeat_while({})", expr_arg(r)));
    }
    match &plp.body {
        PlpBody::Achieve(a) => {
            if !a.goal.is_empty() {
                c.call(format!("goal({})", assignments_arg(&a.goal)));
            }
            outcomes(
                &mut c,
                &a.success,
                &a.failure_modes,
                a.general_failure.as_ref(),
            );
            for e in &a.success_termination {
                c.call(format!("success_termination({})", expr_arg(e)));
            }
            for e in &a.failure_termination {
                c.call(format!("failure_termination({})", expr_arg(e)));
            }
            runtimes(&mut c, &a.runtime_success, a.runtime_failure.as_ref());
        }
        PlpBody::Maintain(m) => {
            c.call(format!("maintained({})", expr_arg(&m.maintained)));
            match &m.initially {
                Initially::True => c.call("initially_true()".into()),
                Initially::After(d) => given(
                    &mut c,
                    "initially",
                    d,
                    "true_after",
                    "true_after_given",
                    &dist,
                ),
            }
            outcomes(
                &mut c,
                &m.success,
                &m.failure_modes,
                m.general_failure.as_ref(),
            );
            terminations(
                &mut c,
                &m.success_termination,
                "success_termination",
                "success_timeout",
            );
            terminations(
                &mut c,
                &m.failure_termination,
                "failure_termination",
                "failure_timeout",
            );
            runtimes(&mut c, &m.runtime_success, m.runtime_failure.as_ref());
        }
        PlpBody::Observe(o) => {
            c.call(format!("output({})", lit(&o.output)));
            if let Some(g) = &o.ground_truth {
                c.call(format!("ground_truth({})", expr_arg(g)));
            }
            given(
                &mut c,
                "failure_to_observe",
                &o.failure_to_observe,
                "failure_to_observe",
                "failure_to_observe_given",
                &prob,
            );
            given(
                &mut c,
                "correct",
                &o.correct,
                "correct",
                "correct_given",
                &prob,
            );
            for e in &o.failure_termination {
                c.call(format!("failure_termination({})", expr_arg(e)));
            }
            runtimes(&mut c, &o.runtime_success, o.runtime_failure.as_ref());
        }
        PlpBody::Detect(d) => {
            c.call(format!("condition({})", expr_arg(&d.condition)));
            given(
                &mut c,
                "true_positive",
                &d.true_positive,
                "true_positive",
                "true_positive_given",
                &prob,
            );
            if let Some(r) = d.false_positive_rate {
                c.call(format!("false_positive_rate({})", num(r)));
            }
            if let Some(t) = &d.detection_time {
                given(
                    &mut c,
                    "detection_time",
                    t,
                    "detection_time",
                    "detection_time_given",
                    &dist,
                );
            }
            for e in &d.failure_termination {
                c.call(format!("failure_termination({})", expr_arg(e)));
            }
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_as_f64_only_when_exact() {
        let d = |s: &str| s.parse::<Decimal>().expect("decimal");
        assert_eq!(num(d("0.95")), "0.95");
        assert_eq!(num(d("3")), "3.0");
        assert_eq!(num(d("0.0000001")), "1e-7");
        assert_eq!(num(d("0.123456789012345678")), "\"0.123456789012345678\"");
        assert_eq!(decimal_expr(d("-4")), "Decimal::from_int(-4)");
        assert_eq!(
            dist(&Distribution::Uniform {
                lo: d("1"),
                hi: d("0.123456789012345678")
            }),
            "Distribution::Uniform { lo: Decimal::from_int(1), hi: \"0.123456789012345678\".into_decimal()? }"
        );
    }

    #[test]
    fn keyword_names_get_usable_identifiers() {
        assert_eq!(fn_ident("open_door"), "open_door");
        assert_eq!(fn_ident("type"), "r#type");
        assert_eq!(fn_ident("self"), "plp_self");
    }

    #[test]
    fn an_empty_case_list_is_a_comment() {
        let mut p = Plp::new(
            "d",
            PlpBody::Detect(crate::model::Detect {
                condition: Expr::var("x"),
                true_positive: Given::Cases(Vec::new()),
                false_positive_rate: None,
                detection_time: None,
                failure_termination: Vec::new(),
            }),
        );
        p.doc = "Line one.\nLine \"two\".".into();
        let code = plp_builder_code(&p);
        assert!(code.contains(".doc(\"Line one.\\nLine \\\"two\\\".\")"));
        assert!(code.contains(
            "    // `true_positive` is a conditional value with no case, which no builder call gives: left out\n"
        ));
    }
}
