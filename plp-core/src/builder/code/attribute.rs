//! The attribute form: `#[plp::plp(kind, key = value, …)]` on an item, as
//! the `plp-macros` crate reads it (its keys are the table of
//! `plp-macros/src/plp/keys.rs`).
//!
//! The keys come in the order the examples write them: `name` (only for a
//! PLP named like a Rust keyword), `world`, the parameters (`input`,
//! `output_param`, `execution`, `non_observable`, one key each),
//! `resource`, `precondition`, `concurrency`, `parallel` / `mutex` (in runs,
//! keeping the modules' order), `complete_mutex`, `side_effect`, `progress`,
//! `repeat`, then the kind's keys:
//!
//! - achieve: `goal`, `success`, `failure` (one per mode),
//!   `general_failure`, `success_termination`, `failure_termination`,
//!   `runtime`, `failure_runtime`;
//! - maintain: `maintained`, `initially_true` or `true_after`, `success`,
//!   `failure`, `general_failure`, `success_termination` and
//!   `success_timeout`, `failure_termination` and `failure_timeout` (in the
//!   terminations' order), `runtime`, `failure_runtime`;
//! - observe: `output`, `ground_truth`, `failure_to_observe`, `correct`,
//!   `failure_termination`, `runtime`, `failure_runtime`;
//! - detect: `condition`, `true_positive`, `false_positive_rate`,
//!   `detection_time`, `failure_termination`.
//!
//! A conditional value is `key(if c => v, …, fallback)`, a fixed one
//! `key = v`. The PLP's doc becomes the item's `///` comment, and the item
//! is `pub fn <name>() {}` (the macro generates the PLP's module next to it).
//!
//! Conditions are written as the Rust expressions the macro accepts:
//! names, literals, `plp.outcome`, `!`, unary `-`, `+ - * / %`,
//! comparisons, `&&`, `||`, with the parentheses Rust needs (comparisons do
//! not chain in Rust). Numbers keep their exact decimal text (as float
//! literals next to `f64` names, which rustc checks), except the parameters
//! of distributions, which the macro reads as `f64`.
//!
//! What the attribute syntax cannot say is listed in `//` comment lines
//! above the item, and the key (or the one condition) is left out:
//! implications (`->`), ranges (`x in lo..=hi`), quantifiers, the query
//! keyword `deadlock`, names that are Rust keywords, `forall` side effects,
//! parameter docs, a default on a parameter that is not an execution
//! parameter (or none on one that is), conditional values with no case, and
//! distribution parameters that have no exact `f64` form.

use crate::decimal::Decimal;
use crate::expr::{Assignment, BinOp, Effect, Expr, UnOp};
use crate::model::{
    ConcurrentModule, Distribution, FailureMode, Given, Initially, Parameter, ParameterKind, Plp,
    PlpBody, ResourceUse, System, Termination, Value, VarType,
};

use super::{exact_f64, fn_ident, is_rust_keyword};

/// The attribute being printed: its keys, and what could not be written.
struct Attr {
    keys: Vec<String>,
    notes: Vec<String>,
    reals: Reals,
}

impl Attr {
    fn key(&mut self, k: String) {
        self.keys.push(k);
    }

    fn note(&mut self, field: &str, why: String) {
        self.notes.push(format!("{field}: {why}"));
    }

    /// A key holding a list of conditions (`precondition(a, b)`); the
    /// conditions that cannot be written are noted.
    fn conditions(&mut self, key: &str, field: &str, es: &[Expr], base: usize) {
        let mut ok = Vec::new();
        for (i, e) in es.iter().enumerate() {
            match self.reals.rust(e) {
                Ok(t) => ok.push(t),
                Err(why) => self.note(&format!("{field}[{}] `{e}`", base + i), why),
            }
        }
        if !ok.is_empty() {
            self.key(format!("{key}({})", ok.join(", ")));
        }
    }

    /// `key = v` or `key(if c => v, …, v)`.
    fn given<T>(
        &mut self,
        key: &str,
        field: &str,
        value: &Given<T>,
        arg: &dyn Fn(&T) -> Result<String, String>,
    ) {
        match given(&self.reals, value, arg) {
            Ok(Some(g)) => self.key(format!("{key}{g}")),
            Ok(None) => self.note(field, "a conditional value with no case".into()),
            Err(why) => self.note(field, why),
        }
    }
}

/// The value part of a given key: ` = v` or `(if c => v, …)`; `None` for no
/// case at all.
fn given<T>(
    reals: &Reals,
    value: &Given<T>,
    arg: &dyn Fn(&T) -> Result<String, String>,
) -> Result<Option<String>, String> {
    match value {
        Given::Always(v) => Ok(Some(format!(" = {}", arg(v)?))),
        Given::Cases(cases) if cases.is_empty() => Ok(None),
        Given::Cases(cases) => {
            let mut parts = Vec::new();
            let last = cases.len() - 1;
            for (i, c) in cases.iter().enumerate() {
                let v = arg(&c.then)?;
                // A lone `true` case stays a case (a plain value is fixed).
                if i == last && i > 0 && c.when == Expr::Bool(true) {
                    parts.push(v);
                } else {
                    let when = reals
                        .rust(&c.when)
                        .map_err(|why| format!("case `{}`: {why}", c.when))?;
                    parts.push(format!("if {when} => {v}"));
                }
            }
            Ok(Some(format!("({})", parts.join(", "))))
        }
    }
}

/// Precedences as Rust parses them: atoms, unary operators, then the binary
/// levels from `* / %` down to `||`.
const ATOM: u8 = 7;
const UNARY: u8 = 6;
const CMP: u8 = 3;

fn binary_prec(op: BinOp) -> Option<u8> {
    Some(match op {
        BinOp::Mul | BinOp::Div | BinOp::Rem => 5,
        BinOp::Add | BinOp::Sub => 4,
        BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge | BinOp::Eq | BinOp::Ne => CMP,
        BinOp::And => 2,
        BinOp::Or => 1,
        BinOp::Imply => return None,
    })
}

/// A name as a Rust expression: an identifier, or `plp.outcome`.
fn name(n: &str) -> Result<String, String> {
    let ident = |s: &str| {
        let mut b = s.bytes();
        b.next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == b'_')
            && b.all(|c| c.is_ascii_alphanumeric() || c == b'_')
            && !is_rust_keyword(s)
    };
    let ok = match n.split_once('.') {
        Some((a, b)) => ident(a) && ident(b),
        None => ident(n),
    };
    if ok {
        Ok(n.to_string())
    } else {
        Err(format!(
            "the name `{n}` is not a Rust identifier (or is a Rust keyword)"
        ))
    }
}

/// The names whose Rust type is `f64` (real variables and parameters,
/// constants with a fraction): integer-valued numbers next to them are
/// written as float literals (`battery > 10.0`), as rustc wants.
struct Reals(Vec<String>);

impl Reals {
    fn of(plp: &Plp, system: Option<&System>) -> Reals {
        let mut names: Vec<String> = plp
            .parameters
            .iter()
            .filter(|p| matches!(p.ty, VarType::Real { .. }))
            .map(|p| p.name.clone())
            .collect();
        if let Some(s) = system {
            names.extend(
                s.variables
                    .iter()
                    .filter(|v| matches!(v.ty, VarType::Real { .. }))
                    .map(|v| v.name.clone()),
            );
            names.extend(
                s.constants
                    .iter()
                    .filter(|c| matches!(c.value, Value::Num(d) if !d.is_integer()))
                    .map(|c| c.name.clone()),
            );
        }
        Reals(names)
    }

    /// Whether the value of `e` is an `f64` in the Rust check code.
    fn is_real(&self, e: &Expr) -> bool {
        match e {
            Expr::Num(d) => !d.is_integer(),
            Expr::Var(n) => self.0.contains(n),
            Expr::Unary {
                op: UnOp::Neg,
                expr,
            } => self.is_real(expr),
            Expr::Binary { op, lhs, rhs } if op.is_arithmetic() => {
                self.is_real(lhs) || self.is_real(rhs)
            }
            _ => false,
        }
    }

    /// An expression in the Rust syntax the macro reads, with its
    /// precedence; `float` when its numbers are `f64`s.
    fn rust_prec(&self, e: &Expr, float: bool) -> Result<(String, u8), String> {
        Ok(match e {
            Expr::Bool(b) => (b.to_string(), ATOM),
            Expr::Num(d) => {
                let text = if float && d.is_integer() {
                    format!("{d}.0")
                } else {
                    d.to_string()
                };
                (text, if d.is_negative() { UNARY } else { ATOM })
            }
            Expr::Var(n) => (name(n)?, ATOM),
            Expr::Deadlock => return Err("`deadlock` is a query keyword".into()),
            Expr::Unary { op, expr } => {
                let (inner, p) = self.rust_prec(expr, float && *op == UnOp::Neg)?;
                // `-3` would be read back as the literal minus three.
                let parens = p < ATOM || matches!(**expr, Expr::Num(_));
                let inner = if parens { format!("({inner})") } else { inner };
                let sym = match op {
                    UnOp::Not => "!",
                    UnOp::Neg => "-",
                };
                (format!("{sym}{inner}"), UNARY)
            }
            Expr::Binary { op, lhs, rhs } => {
                let Some(p) = binary_prec(*op) else {
                    return Err("implication (`->`) has no Rust form".into());
                };
                let float = if op.is_logical() {
                    false
                } else if op.is_comparison() {
                    self.is_real(lhs) || self.is_real(rhs)
                } else {
                    float || self.is_real(lhs) || self.is_real(rhs)
                };
                let (l, lp) = self.rust_prec(lhs, float)?;
                let (r, rp) = self.rust_prec(rhs, float)?;
                // Comparisons do not chain in Rust: any comparison operand of a
                // comparison takes parentheses.
                let (lparens, rparens) = if p == CMP {
                    (lp <= CMP, rp <= CMP)
                } else {
                    (lp < p, rp <= p)
                };
                let wrap = |s: String, w: bool| if w { format!("({s})") } else { s };
                (
                    format!("{} {} {}", wrap(l, lparens), op.symbol(), wrap(r, rparens)),
                    p,
                )
            }
            Expr::InRange { .. } => {
                return Err("ranges (`x in lo..=hi`) have no Rust form".into());
            }
            Expr::Quant { .. } => return Err("quantifiers have no Rust form".into()),
        })
    }

    fn rust(&self, e: &Expr) -> Result<String, String> {
        self.rust_prec(e, false).map(|(s, _)| s)
    }

    /// A value written to `target`.
    fn value_for(&self, target: &str, e: &Expr) -> Result<String, String> {
        self.rust_prec(e, self.0.iter().any(|r| r == target))
            .map(|(s, _)| s)
    }

    fn assignment(&self, a: &Assignment) -> Result<String, String> {
        Ok(format!(
            "{} = {}",
            plain_name(&a.target)?,
            self.value_for(&a.target, &a.value)?
        ))
    }

    fn effect(&self, fx: &Effect) -> Result<String, String> {
        match fx {
            Effect::Assign(a) => self.assignment(a),
            Effect::When { condition, effects } => {
                let inner: Result<Vec<String>, String> =
                    effects.iter().map(|f| self.effect(f)).collect();
                Ok(format!(
                    "if {} {{ {} }}",
                    self.rust(condition)?,
                    inner?.join("; ")
                ))
            }
            Effect::Forall { .. } => Err("`forall` effects have no attribute form".into()),
        }
    }
}

/// A name that is one identifier (no `plp.outcome`).
fn plain_name(n: &str) -> Result<String, String> {
    if n.contains('.') {
        return Err(format!("`{n}` is not one identifier"));
    }
    name(n)
}

/// A number in an attribute: its exact decimal text.
fn number(d: &Decimal) -> Result<String, String> {
    Ok(d.to_string())
}

/// A distribution: `uniform(4.0, 6.0)`; its parameters must be exact `f64`s.
fn dist(d: &Distribution) -> Result<String, String> {
    let mut args = Vec::new();
    for (n, v) in d.parameters() {
        match exact_f64(v) {
            Some(f) => args.push(format!("{f:?}")),
            None => {
                return Err(format!(
                    "the parameter `{n}` = {v} of `{d}` has no exact `f64` form (the macro reads distributions as `f64`)"
                ));
            }
        }
    }
    Ok(format!("{}({})", d.kind_name(), args.join(", ")))
}

fn ty(t: &VarType) -> String {
    match t {
        VarType::Bool => "bool".into(),
        VarType::Int { lo, hi } => format!("i64 in {lo}..={hi}"),
        VarType::Real { lo, hi, resolution } => {
            format!("f64 in {lo}..={hi}, resolution = {resolution}")
        }
    }
}

fn value(v: &Value) -> String {
    v.to_string()
}

fn parameter(a: &mut Attr, i: usize, p: &Parameter) {
    let field = format!("parameters[{i}] `{}`", p.name);
    let Ok(n) = plain_name(&p.name) else {
        return a.note(&field, "the name is a Rust keyword".into());
    };
    if !p.doc.is_empty() {
        a.note(
            &field,
            format!("parameter docs have no key (doc: {:?})", p.doc),
        );
    }
    let key = match p.kind {
        ParameterKind::Input => "input",
        ParameterKind::Output => "output_param",
        ParameterKind::Execution => "execution",
        ParameterKind::NonObservable => "non_observable",
    };
    match (p.kind, &p.default) {
        (ParameterKind::Execution, Some(v)) => {
            a.key(format!("{key}({n}: {}, default = {})", ty(&p.ty), value(v)));
        }
        (ParameterKind::Execution, None) => a.note(
            &field,
            "the macro requires a default for an execution parameter, and it has none".into(),
        ),
        (_, Some(v)) => {
            a.note(
                &field,
                format!("only execution parameters have a default (default: {v})"),
            );
            a.key(format!("{key}({n}: {})", ty(&p.ty)));
        }
        (_, None) => a.key(format!("{key}({n}: {})", ty(&p.ty))),
    }
}

fn failure_mode(a: &mut Attr, i: usize, m: &FailureMode) {
    let field = format!("failure_modes[{i}] `{}`", m.name);
    let Ok(n) = plain_name(&m.name) else {
        return a.note(&field, "the name is not a Rust identifier".into());
    };
    let mut parts = match given(&a.reals, &m.probability, &|p| number(p)) {
        Ok(Some(g)) => vec![format!("{n}{g}")],
        Ok(None) => {
            return a.note(&field, "a probability with no case".into());
        }
        Err(why) => return a.note(&field, why),
    };
    if !m.effects.is_empty() {
        let fx: Result<Vec<String>, String> =
            m.effects.iter().map(|x| a.reals.assignment(x)).collect();
        match fx {
            Ok(fx) => parts.push(format!("effect({})", fx.join(", "))),
            Err(why) => return a.note(&field, why),
        }
    }
    if !m.doc.is_empty() {
        parts.push(format!("doc = {:?}", m.doc));
    }
    a.key(format!("failure({})", parts.join(", ")));
}

fn outcomes(
    a: &mut Attr,
    success: &Given<Decimal>,
    modes: &[FailureMode],
    general: Option<&Given<Decimal>>,
) {
    a.given("success", "success", success, &number);
    for (i, m) in modes.iter().enumerate() {
        failure_mode(a, i, m);
    }
    if let Some(g) = general {
        a.given("general_failure", "general_failure", g, &number);
    }
}

fn runtimes(a: &mut Attr, success: &Given<Distribution>, failure: Option<&Given<Distribution>>) {
    a.given("runtime", "runtime_success", success, &dist);
    if let Some(f) = failure {
        a.given("failure_runtime", "runtime_failure", f, &dist);
    }
}

/// Terminations in order: runs of conditions as one key, time-outs each.
fn terminations(a: &mut Attr, ts: &[Termination], when: &str, after: &str, field: &str) {
    let mut run: Vec<Expr> = Vec::new();
    let mut start = 0;
    for (i, t) in ts.iter().enumerate() {
        match t {
            Termination::When(e) => {
                if run.is_empty() {
                    start = i;
                }
                run.push(e.clone());
            }
            Termination::After(d) => {
                a.conditions(when, field, &std::mem::take(&mut run), start);
                a.key(format!("{after} = {d}"));
            }
        }
    }
    a.conditions(when, field, &run, start);
}

/// The `#[plp::plp(…)]` attribute of `plp` with the item it sits on
/// (`pub fn <name>() {}`), preceded by the PLP's doc as `///` lines and by
/// `//` lines for what the attribute syntax cannot say (see the module
/// docs). `world` is the type marked `#[plp::world]` that the PLP's
/// conditions are checked against: the model does not know it, so the
/// caller names it; with `None` the attribute has no `world` key (the PLP
/// is then checked where `system!` puts it together with a world).
///
/// `system`, when given, tells which variables and constants are `f64` in
/// the world (real variables, constants with a fraction): an integer-valued
/// number compared with, computed with or assigned to one is written as a
/// float literal (`battery > 10.0`), since rustc checks the attribute's
/// conditions against the world's field types. The PLP's own real
/// parameters count without a system.
///
/// ```
/// use plp_core::builder::code::plp_attribute;
/// let system = plp_core::reference::door_crossing()?;
/// assert_eq!(plp_attribute(&system.plps[2], Some("Door"), Some(&system)), "\
/// /// Pushes the door open.
/// #[plp::plp(achieve, world = Door,
///     precondition(robot_location == doorway && !door_open),
///     goal(door_open = true),
///     success = 0.9,
///     failure(stuck = 0.1),
///     runtime = uniform(2.0, 5.0))]
/// pub fn open_door() {}
/// ");
/// # Ok::<(), plp_core::Diagnostics>(())
/// ```
pub fn plp_attribute(plp: &Plp, world: Option<&str>, system: Option<&System>) -> String {
    let mut a = Attr {
        keys: Vec::new(),
        notes: Vec::new(),
        reals: Reals::of(plp, system),
    };
    let ident = fn_ident(&plp.name);
    if ident != plp.name {
        a.key(format!("name = {:?}", plp.name));
    }
    if let Some(w) = world {
        a.key(format!("world = {w}"));
    }
    common(&mut a, plp);
    body(&mut a, plp);

    let mut out = String::new();
    if !a.notes.is_empty() {
        out.push_str("// Not written as attribute keys (the attribute syntax cannot say them):\n");
        for n in &a.notes {
            for (i, line) in n.lines().enumerate() {
                out.push_str(if i == 0 { "// - " } else { "//   " });
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    for line in plp.doc.lines() {
        if line.is_empty() {
            out.push_str("///\n");
        } else {
            out.push_str("/// ");
            out.push_str(line);
            out.push('\n');
        }
    }
    out.push_str(&format!("#[plp::plp({}", plp.kind()));
    let (head, rest) = match world {
        // `world` stays on the first line, as the examples write it.
        Some(_) => {
            let first = a.keys.iter().position(|k| k.starts_with("world = "));
            let first = first.map_or(0, |i| i + 1);
            (&a.keys[..first], &a.keys[first..])
        }
        None => (&a.keys[..0], &a.keys[..]),
    };
    for k in head {
        out.push_str(", ");
        out.push_str(k);
    }
    for k in rest {
        out.push_str(",\n    ");
        out.push_str(k);
    }
    out.push_str(")]\n");
    out.push_str(&format!("pub fn {ident}() {{}}\n"));
    out
}

fn common(a: &mut Attr, plp: &Plp) {
    for (i, p) in plp.parameters.iter().enumerate() {
        parameter(a, i, p);
    }
    if !plp.resources.is_empty() {
        let mut rs = Vec::new();
        for (i, r) in plp.resources.iter().enumerate() {
            match plain_name(&r.resource) {
                Ok(n) => rs.push(match r.usage {
                    ResourceUse::Exclusive => n,
                    ResourceUse::Quantity(q) => format!("{n} = {q}"),
                }),
                Err(why) => a.note(&format!("resources[{i}]"), why),
            }
        }
        if !rs.is_empty() {
            a.key(format!("resource({})", rs.join(", ")));
        }
    }
    a.conditions("precondition", "preconditions", &plp.preconditions, 0);
    a.conditions(
        "concurrency",
        "concurrency_conditions",
        &plp.concurrency_conditions,
        0,
    );
    // Runs of the same relation, in order (the order numbers the failures).
    let mut i = 0;
    let ms = &plp.concurrent_modules;
    while i < ms.len() {
        let parallel = matches!(ms[i], ConcurrentModule::Parallel(_));
        let mut run = Vec::new();
        while i < ms.len() && matches!(ms[i], ConcurrentModule::Parallel(_)) == parallel {
            match plain_name(ms[i].plp()) {
                Ok(n) => run.push(n),
                _ => a.note(
                    &format!("concurrent_modules[{i}]"),
                    format!("`{}` is not a Rust identifier", ms[i].plp()),
                ),
            }
            i += 1;
        }
        if !run.is_empty() {
            let key = if parallel { "parallel" } else { "mutex" };
            a.key(format!("{key}({})", run.join(", ")));
        }
    }
    if plp.complete_mutex {
        a.key("complete_mutex".into());
    }
    let mut fx = Vec::new();
    for (i, e) in plp.side_effects.iter().enumerate() {
        match a.reals.effect(e) {
            Ok(t) => fx.push(t),
            Err(why) => a.note(&format!("side_effects[{i}] `{e}`"), why),
        }
    }
    if !fx.is_empty() {
        a.key(format!("side_effect({})", fx.join(", ")));
    }
    for (i, m) in plp.progress_measures.iter().enumerate() {
        match a.reals.rust(&m.condition) {
            Ok(c) => a.key(format!("progress({c}, frequency = {})", m.frequency)),
            Err(why) => a.note(&format!("progress_measures[{i}] `{}`", m.condition), why),
        }
    }
    if let Some(r) = &plp.repeat {
        a.conditions("repeat", "repeat", std::slice::from_ref(r), 0);
    }
}

fn body(a: &mut Attr, plp: &Plp) {
    match &plp.body {
        PlpBody::Achieve(x) => {
            if !x.goal.is_empty() {
                let goal: Result<Vec<String>, String> =
                    x.goal.iter().map(|g| a.reals.assignment(g)).collect();
                match goal {
                    Ok(g) => a.key(format!("goal({})", g.join(", "))),
                    Err(why) => a.note("goal", why),
                }
            }
            outcomes(a, &x.success, &x.failure_modes, x.general_failure.as_ref());
            a.conditions(
                "success_termination",
                "success_termination",
                &x.success_termination,
                0,
            );
            a.conditions(
                "failure_termination",
                "failure_termination",
                &x.failure_termination,
                0,
            );
            runtimes(a, &x.runtime_success, x.runtime_failure.as_ref());
        }
        PlpBody::Maintain(m) => {
            a.conditions(
                "maintained",
                "maintained",
                std::slice::from_ref(&m.maintained),
                0,
            );
            match &m.initially {
                Initially::True => a.key("initially_true".into()),
                Initially::After(d) => a.given("true_after", "initially", d, &dist),
            }
            outcomes(a, &m.success, &m.failure_modes, m.general_failure.as_ref());
            terminations(
                a,
                &m.success_termination,
                "success_termination",
                "success_timeout",
                "success_termination",
            );
            terminations(
                a,
                &m.failure_termination,
                "failure_termination",
                "failure_timeout",
                "failure_termination",
            );
            runtimes(a, &m.runtime_success, m.runtime_failure.as_ref());
        }
        PlpBody::Observe(o) => {
            match plain_name(&o.output) {
                Ok(n) => a.key(format!("output = {n}")),
                _ => a.note("output", format!("`{}` is not a Rust identifier", o.output)),
            }
            if let Some(g) = &o.ground_truth {
                match a.reals.value_for(&o.output, g) {
                    Ok(t) => a.key(format!("ground_truth = {t}")),
                    Err(why) => a.note(&format!("ground_truth `{g}`"), why),
                }
            }
            a.given(
                "failure_to_observe",
                "failure_to_observe",
                &o.failure_to_observe,
                &number,
            );
            a.given("correct", "correct", &o.correct, &number);
            a.conditions(
                "failure_termination",
                "failure_termination",
                &o.failure_termination,
                0,
            );
            runtimes(a, &o.runtime_success, o.runtime_failure.as_ref());
        }
        PlpBody::Detect(d) => {
            a.conditions(
                "condition",
                "condition",
                std::slice::from_ref(&d.condition),
                0,
            );
            a.given("true_positive", "true_positive", &d.true_positive, &number);
            if let Some(r) = d.false_positive_rate {
                a.key(format!("false_positive_rate = {r}"));
            }
            if let Some(t) = &d.detection_time {
                a.given("detection_time", "detection_time", t, &dist);
            }
            a.conditions(
                "failure_termination",
                "failure_termination",
                &d.failure_termination,
                0,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(text: &str) -> Expr {
        text.parse().expect("expression")
    }

    #[test]
    fn conditions_take_the_parentheses_rust_needs() {
        let none = Reals(Vec::new());
        let cases = [
            ("a == b && !c", "a == b && !c"),
            ("(a < b) == c", "(a < b) == c"),
            ("a < b == c", "(a < b) == c"),
            ("-(3)", "-(3)"),
            ("x - -3", "x - -3"),
            ("!(a && b)", "!(a && b)"),
            ("a - (b - c)", "a - (b - c)"),
            ("(a + b) * c % 2", "(a + b) * c % 2"),
            ("a || b && c", "a || b && c"),
            ("(a || b) && c", "(a || b) && c"),
            (
                "grasp.succeeded && !grasp.failed_slip",
                "grasp.succeeded && !grasp.failed_slip",
            ),
        ];
        for (model, rust_text) in cases {
            assert_eq!(none.rust(&p(model)).as_deref(), Ok(rust_text), "{model}");
        }
        assert!(none.rust(&p("a -> b")).is_err());
        assert!(none.rust(&p("x in 0..=3")).is_err());
        assert!(none.rust(&p("forall (i : 0..=2) i < n")).is_err());
        let reals = Reals(vec!["battery".into()]);
        assert_eq!(
            reals
                .rust(&p("battery > 10 && level < 3 && battery * 2 - 1 <= 0.5"))
                .as_deref(),
            Ok("battery > 10.0 && level < 3 && battery * 2.0 - 1.0 <= 0.5")
        );
        assert_eq!(
            reals
                .assignment(&Assignment::new("battery", Expr::num(100)))
                .as_deref(),
            Ok("battery = 100.0")
        );
    }

    #[test]
    fn a_lone_true_case_stays_a_case() {
        let none = Reals(Vec::new());
        let one = Given::Cases(vec![crate::model::Case {
            when: Expr::Bool(true),
            then: Decimal::ONE,
        }]);
        assert_eq!(
            given(&none, &one, &number),
            Ok(Some("(if true => 1)".into()))
        );
        assert_eq!(
            given(&none, &Given::Always(Decimal::ONE), &number),
            Ok(Some(" = 1".into()))
        );
    }

    #[test]
    fn what_cannot_be_said_is_listed() {
        let plp = Plp::achieve("p")
            .precondition("forall (i : 0..=2) i < n")
            .precondition("ready")
            .side_effect("forall (i : 0..=1) { y = i }")
            .runtime(Distribution::Uniform {
                lo: Decimal::ONE,
                hi: "1.123456789012345678".parse().expect("decimal"),
            })
            .build()
            .expect("builds");
        let text = plp_attribute(&plp, None, None);
        assert!(
            text.starts_with("// Not written as attribute keys"),
            "{text}"
        );
        assert!(text.contains(
            "// - preconditions[0] `forall (i : 0..=2) i < n`: quantifiers have no Rust form\n"
        ));
        assert!(text.contains("side_effects[0]"));
        assert!(text.contains("runtime_success: the parameter `hi`"));
        assert!(
            text.contains(
                "#[plp::plp(achieve,\n    precondition(ready),\n    success = 1)]\npub fn p() {}\n"
            ),
            "{text}"
        );
    }
}
