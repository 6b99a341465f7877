//! Writing PLPs as documents of the original tool's format, so that learned
//! PLPs can be emitted (`plp learn --emit xml DIR`) for the original tool
//! and for [`read_plp_dir`](crate::read_plp_dir).
//!
//! [`plp_document`] writes one PLP; [`write_plp_dir`] writes `<dir>/<name>.xml`
//! for each of a list. A document follows the kind's schema (every element of
//! the common prefix, then the kind's elements in schema order) and reads
//! back with this crate's reader to the same PLP, up to the reader's own
//! conventions, which the format imposes:
//!
//! | model | document | read back as |
//! |---|---|---|
//! | parameter `p` of PLP `x` | `<param name="p"/>` in its list, typed by a `<var>` | the system variable `_x_p` in every expression; [`Plp::parameters`] empty |
//! | failure mode `stuck` (the `j`-th) | `<failure_mode>`, with a comment naming it | `failure_<j>` |
//! | the PLP's doc, a parameter's doc | an XML comment | not read |
//! | the condition `true` (a case's fallback) / `false` | `<formula_condition>` `TRUE = TRUE` / `FALSE = TRUE` | `true == true` / `false == true` |
//! | a boolean parameter `p` used as a condition | `p = TRUE` (a predicate names a global) | `_x_p == true` |
//! | `constant(v)` | `<uniform>` from `v` to `v` | `uniform(v, v)` |
//! | `normal(mean, sd)` | `<normal>` with the variance `sd²` (rounded to 18 decimals when it needs more) | the same `sd`: the square root is exact, or rounds back to `sd` |
//!
//! An observation is written to a parameter of its PLP: the output `p` (one
//! of the PLP's parameters) reads back as `_x_p` like every parameter, and
//! an output `_x_r` (as the reader gives it) is written as the parameter `r`
//! and reads back as itself. A failure mode's doc is the `key_description`
//! of the condition holding its effects, or its `<description>` when it has
//! none.
//!
//! What the format cannot hold is not dropped: [`plp_document`] returns a
//! [`Code::EmitFailed`] diagnostic at the field's [`ModelPath`], with a
//! message naming it. Namely:
//!
//! - an achieve PLP without a goal (the schema requires `achievement_goal`);
//! - `repeat`; a detect PLP's false-positive rate and detection time;
//!   `lognormal` runtimes;
//! - failure modes together with a general failure probability, modules
//!   together with `complete_mutex` (the schema has one or the other);
//! - an observation written to a variable that is not one of the PLP's own
//!   parameters (the system variable `door_seen_open`, say);
//! - parameter defaults (the format gives initial values in the
//!   configuration) and real parameters (it has no resolution);
//! - implications, `%`, comparisons or logic inside a value, `deadlock`,
//!   dotted names (PLP outcomes), names that are not identifiers;
//! - a maintained condition that does not read as assignments (the reader
//!   requires it);
//! - conditional values with no case (an empty group means something else);
//! - quantifier bounds that are not integer literals, a quantified name with
//!   two ranges or named like a parameter, variable or constant;
//! - probabilities outside [0, 1], a variance that does not give the standard
//!   deviation back, values whose text would read back otherwise (`-(3)`),
//!   a failure mode's doc with surrounding spaces next to effects (the
//!   reader trims a `key_description`).
//!
//! With a [`System`], a document also declares what the PLP names: each
//! system variable in `<variables>` (type and range) and each constant in
//! `<constants>` (type and value), as the original's documents do, so that a
//! directory of them loads as a project. Quantified names are declared
//! there too, with their integer range (the reader takes a quantifier's
//! domain from it). A few elements are written in forms the reader accepts
//! beyond the schema: several conditions in a maintain PLP's
//! `success_termination_condition`, several effects in a conditional or
//! `forall` effect, a negated formula, and a `key_description` on an `AND`
//! holding a failure mode's effects.
//!
//! ```
//! use plp_core::prelude::*;
//! let p = Plp::achieve("open_door").goal("door_open = true").success(0.9)
//!     .failure_mode("stuck", 0.1).runtime(Distribution::uniform(2.0, 5.0)).build()?;
//! let xml = plp_xml::write::plp_document(&p, None).map_err(Diagnostics::from)?;
//! assert!(xml.contains("<plps:achieve_plp name=\"open_door\""));
//! let back = plp_xml::read_plp_strs(&[(&xml, "open_door.xml")])?;
//! let (PlpBody::Achieve(a), PlpBody::Achieve(b)) = (&p.body, &back.plps[0].body) else {
//!     unreachable!()
//! };
//! assert_eq!(b.goal, a.goal);
//! assert_eq!(b.failure_modes[0].name, "failure_0");
//! let learned = Plp::maintain("hold").maintained("holding").repeat_while("busy")
//!     .runtime(Distribution::uniform(1.0, 2.0)).build()?;
//! let err = plp_xml::write::plp_document(&learned, None).unwrap_err();
//! assert_eq!(err.code, Code::EmitFailed);
//! assert_eq!(err.path.to_string(), "plp `hold` › repeat");
//! # Ok::<(), Diagnostics>(())
//! ```

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use plp_core::Decimal;
use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath, SourceLocation};
use plp_core::expr::{Assignment, BinOp, Effect, Expr, Quantifier, UnOp};
use plp_core::hash::HashMap;
use plp_core::model::{
    ConcurrentModule, Constant, Distribution, FailureMode, Given, Initially, ParameterKind, Plp,
    PlpBody, PlpKind, ResourceUse, System, Termination, Value, VarType, Variable,
};

use crate::names;

// ── the element tree ───────────────────────────────────────────────────────

/// An element being written.
#[derive(Debug, Clone)]
struct El {
    name: &'static str,
    attrs: Vec<(&'static str, String)>,
    children: Vec<Node>,
}

#[derive(Debug, Clone)]
enum Node {
    El(El),
    Comment(String),
}

impl El {
    fn new(name: &'static str) -> El {
        El {
            name,
            attrs: Vec::new(),
            children: Vec::new(),
        }
    }

    fn attr(mut self, name: &'static str, value: impl Into<String>) -> El {
        self.attrs.push((name, value.into()));
        self
    }

    fn child(mut self, c: El) -> El {
        self.children.push(Node::El(c));
        self
    }

    fn push(&mut self, c: El) {
        self.children.push(Node::El(c));
    }

    fn comment(&mut self, text: impl Into<String>) {
        self.children.push(Node::Comment(text.into()));
    }

    /// An element holding one `value` attribute (`<probability value="0.9"/>`).
    fn value(name: &'static str, v: impl Into<String>) -> El {
        El::new(name).attr("value", v)
    }

    fn write(&self, out: &mut String, depth: usize, prefix: &str) {
        let pad = "  ".repeat(depth);
        let _ = write!(out, "{pad}<{prefix}{}", self.name);
        for (k, v) in &self.attrs {
            let _ = write!(out, " {k}=\"{}\"", escape(v));
        }
        if self.children.is_empty() {
            out.push_str("/>\n");
            return;
        }
        out.push_str(">\n");
        for c in &self.children {
            match c {
                Node::El(e) => e.write(out, depth + 1, ""),
                Node::Comment(t) => {
                    let _ = writeln!(out, "{pad}  <!-- {} -->", comment_text(t));
                }
            }
        }
        let _ = writeln!(out, "{pad}</{prefix}{}>", self.name);
    }
}

/// An attribute value with `& < > "` and line breaks and tabs escaped
/// (character references survive attribute-value normalisation).
fn escape(v: &str) -> String {
    let mut out = String::with_capacity(v.len());
    for c in v.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c if c.is_control() => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out
}

/// Comment text: no `--` (which would end or break the comment), no control
/// characters but line breaks.
fn comment_text(t: &str) -> String {
    let mut s: String = t
        .chars()
        .map(|c| if c.is_control() && c != '\n' { ' ' } else { c })
        .collect();
    while s.contains("--") {
        s = s.replace("--", "- -");
    }
    if s.ends_with('-') {
        s.push(' ');
    }
    s
}

// ── errors ─────────────────────────────────────────────────────────────────

/// What the format cannot hold, at a field of the PLP.
fn cannot(plp: &Plp, path: ModelPath, what: String, help: &str) -> Diagnostic {
    Diagnostic::error(
        Code::EmitFailed,
        format!(
            "PLP `{}` cannot be written in the original XML format: {what}",
            plp.name
        ),
    )
    .at(path)
    .with_help(help.to_string())
}

type R<T> = Result<T, Diagnostic>;

// ── declarations known from the system ────────────────────────────────────

/// The system's variables and constants by name.
struct Known<'a> {
    variables: HashMap<&'a str, &'a Variable>,
    constants: HashMap<&'a str, &'a Constant>,
}

impl<'a> Known<'a> {
    fn of(system: &'a System) -> Known<'a> {
        Known {
            variables: system
                .variables
                .iter()
                .map(|v| (v.name.as_str(), v))
                .collect(),
            constants: system
                .constants
                .iter()
                .map(|c| (c.name.as_str(), c))
                .collect(),
        }
    }
}

// ── the writer of one document ────────────────────────────────────────────

struct W<'a> {
    plp: &'a Plp,
    known: Option<&'a Known<'a>>,
    /// Quantified names and their integer domains, in order of first use.
    domains: Vec<(String, Decimal, Decimal)>,
    /// The names the PLP's parameters have (and a synthesised output parameter).
    params: Vec<String>,
}

/// The element of a binary comparison's operator.
fn operator(op: BinOp) -> Option<&'static str> {
    Some(match op {
        BinOp::Eq => "=",
        BinOp::Ne => "!=",
        BinOp::Lt => "less",
        BinOp::Le => "less_equal",
        BinOp::Gt => "greater",
        BinOp::Ge => "greater_equal",
        _ => return None,
    })
}

/// The most children the reader folds from left to right (longer lists it
/// balances), so that a longer chain is written in nested groups.
const FLAT: usize = 32;

impl<'a> W<'a> {
    fn path(&self) -> ModelPath {
        ModelPath::plp(&self.plp.name)
    }

    fn fail(&self, at: &ModelPath, what: String, help: &str) -> Diagnostic {
        cannot(self.plp, at.clone(), what, help)
    }

    fn ident(&self, name: &str, at: &ModelPath) -> R<String> {
        if names::is_identifier(name) {
            Ok(name.to_string())
        } else if name.contains('.') {
            Err(self.fail(
                at,
                format!("the PLP outcome `{name}` has no name in the format"),
                "the original's conditions name variables, constants and parameters only",
            ))
        } else {
            Err(self.fail(
                at,
                format!("`{name}` is not an identifier"),
                "names in the format are identifiers",
            ))
        }
    }

    /// An expression string (`expression@value`): arithmetic over names,
    /// decimals, TRUE and FALSE. It must parse back to the same expression.
    fn value(&self, e: &Expr, at: &ModelPath) -> R<String> {
        let (text, _) = self.arith(e, at)?;
        match crate::expression::parse_value(&text) {
            Ok(back) if back == *e => Ok(text),
            _ => Err(self.fail(
                at,
                format!("the value `{e}` would not read back as written (as `{text}`)"),
                "write negative numbers as literals (`-3`, not `-(3)`) and avoid names spelt TRUE or FALSE",
            )),
        }
    }

    /// Arithmetic text with its precedence (3 atoms and unary minus, 2
    /// products, 1 sums).
    fn arith(&self, e: &Expr, at: &ModelPath) -> R<(String, u8)> {
        Ok(match e {
            Expr::Bool(b) => ((if *b { "TRUE" } else { "FALSE" }).to_string(), 3),
            Expr::Num(d) => (d.to_string(), 3),
            Expr::Var(n) => (self.ident(n, at)?, 3),
            Expr::Unary {
                op: UnOp::Neg,
                expr,
            } => {
                let (t, p) = self.arith(expr, at)?;
                let t = if p < 3 || t.starts_with('-') {
                    format!("({t})")
                } else {
                    t
                };
                (format!("-{t}"), 3)
            }
            Expr::Binary { op, lhs, rhs }
                if matches!(op, BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div) =>
            {
                let p = if matches!(op, BinOp::Add | BinOp::Sub) {
                    1
                } else {
                    2
                };
                let (l, lp) = self.arith(lhs, at)?;
                let (r, rp) = self.arith(rhs, at)?;
                let l = if lp < p { format!("({l})") } else { l };
                let r = if rp <= p { format!("({r})") } else { r };
                (format!("{l} {} {r}", op.symbol()), p)
            }
            other => {
                return Err(self.fail(
                    at,
                    format!("the value `{other}` is not arithmetic"),
                    "the original's expressions are arithmetic over names and numbers (`+ - * /`); \
                     comparisons and logic go in conditions, and `%` has no counterpart",
                ));
            }
        })
    }

    /// A `formula_condition` comparing two values.
    fn formula(&self, l: &Expr, op: &'static str, r: &Expr, at: &ModelPath) -> R<El> {
        Ok(El::new("formula_condition")
            .attr("key_description", "")
            .child(El::value("expression", self.value(l, at)?))
            .child(El::new("operator").attr("type", op))
            .child(El::value("expression", self.value(r, at)?)))
    }

    /// One condition element.
    fn condition(&mut self, e: &Expr, at: &ModelPath) -> R<El> {
        match e {
            Expr::Bool(_) => self.formula(e, "=", &Expr::Bool(true), at),
            Expr::Var(n) if self.params.contains(n) => {
                // A predicate would name a global of that name.
                self.formula(e, "=", &Expr::Bool(true), at)
            }
            Expr::Var(n) => Ok(El::new("predicate_condition").attr("name", self.ident(n, at)?)),
            Expr::Unary {
                op: UnOp::Not,
                expr,
            } => Ok(El::new("not_condition").child(self.condition(expr, at)?)),
            Expr::Binary {
                op: op @ (BinOp::And | BinOp::Or),
                ..
            } => {
                let mut parts = Vec::new();
                let mut cur = e;
                while let Expr::Binary { op: o, lhs, rhs } = cur
                    && o == op
                {
                    parts.push(&**rhs);
                    cur = lhs;
                }
                parts.push(cur);
                parts.reverse();
                let name = if *op == BinOp::And { "AND" } else { "OR" };
                self.group(name, &parts, at)
            }
            Expr::Binary { op, lhs, rhs } => match operator(*op) {
                Some(o) => self.formula(lhs, o, rhs, at),
                None if *op == BinOp::Imply => Err(self.fail(
                    at,
                    format!("the implication `{e}` has no counterpart"),
                    "write `a -> b` as `!a || b`",
                )),
                None => Err(self.fail(
                    at,
                    format!("`{e}` is a value, not a condition"),
                    "compare it with something",
                )),
            },
            Expr::InRange {
                expr,
                lo,
                hi,
                inclusive,
            } => Ok(El::new("formula_condition")
                .attr("key_description", "")
                .child(El::value("expression", self.value(expr, at)?))
                .child(
                    El::new("inside_range").child(
                        El::new("range")
                            .attr("min_value", self.value(lo, at)?)
                            .attr("min_inclusive", "true")
                            .attr("max_value", self.value(hi, at)?)
                            .attr("max_inclusive", inclusive.to_string()),
                    ),
                )),
            Expr::Quant { kind, .. } => {
                // Directly nested quantifiers of one kind share an element,
                // as the reader nests its `<param>`s.
                let mut vars = Vec::new();
                let mut body = e;
                while let Expr::Quant {
                    kind: k,
                    var,
                    lo,
                    hi,
                    body: b,
                } = body
                    && k == kind
                {
                    vars.push((var, lo, hi));
                    body = b;
                }
                let name = match kind {
                    Quantifier::Forall => "forall_condition",
                    Quantifier::Exists => "exists_condition",
                };
                let mut el = El::new(name);
                for (var, lo, hi) in vars {
                    self.domain(var, lo, hi, at)?;
                    el.push(El::new("param").attr("name", var.clone()));
                }
                el.push(self.condition(body, at)?);
                Ok(el)
            }
            Expr::Num(_) | Expr::Unary { .. } => Err(self.fail(
                at,
                format!("`{e}` is a value, not a condition"),
                "compare it with something",
            )),
            Expr::Deadlock => Err(self.fail(
                at,
                "`deadlock` is a query keyword".into(),
                "conditions of PLPs cannot name it",
            )),
        }
    }

    /// `AND`/`OR` of `parts`, in groups the reader folds from the left.
    fn group(&mut self, name: &'static str, parts: &[&Expr], at: &ModelPath) -> R<El> {
        let mut el = El::new(name);
        let rest = if parts.len() > FLAT {
            let split = parts.len() - (FLAT - 1);
            el.push(self.group(name, &parts[..split], at)?);
            &parts[split..]
        } else {
            parts
        };
        for p in rest {
            el.push(self.condition(p, at)?);
        }
        Ok(el)
    }

    /// Records the integer domain of a quantified name.
    fn domain(&mut self, var: &str, lo: &Expr, hi: &Expr, at: &ModelPath) -> R<()> {
        let (Expr::Num(l), Expr::Num(h)) = (lo, hi) else {
            return Err(self.fail(
                at,
                format!("the range of `{var}` is not two integer literals"),
                "the format takes a quantifier's domain from a declared integer range",
            ));
        };
        if !l.is_integer() || !h.is_integer() {
            return Err(self.fail(
                at,
                format!("the range of `{var}` is not integer"),
                "quantifiers range over integers",
            ));
        }
        let taken = self.params.iter().any(|p| p == var)
            || self
                .known
                .is_some_and(|k| k.variables.contains_key(var) || k.constants.contains_key(var));
        if taken {
            return Err(self.fail(
                at,
                format!("the quantified name `{var}` is also a parameter, variable or constant"),
                "rename the quantified name",
            ));
        }
        match self.domains.iter().find(|d| d.0 == var) {
            Some(d) if (d.1, d.2) != (*l, *h) => Err(self.fail(
                at,
                format!("the quantified name `{var}` has two ranges"),
                "the format declares one range per name: rename one of them",
            )),
            Some(_) => Ok(()),
            None => {
                self.domains.push((var.to_string(), *l, *h));
                Ok(())
            }
        }
    }

    /// A list of conditions (`<preconditions>` and the like).
    fn conditions(&mut self, name: &'static str, es: &[Expr], at: ModelPath) -> R<El> {
        let mut el = El::new(name);
        for (i, e) in es.iter().enumerate() {
            el.push(self.condition(e, &at.clone().index(i))?);
        }
        Ok(el)
    }

    /// Assignments as a condition the reader reads back as them.
    fn assignments(&self, a: &[Assignment], at: &ModelPath) -> R<El> {
        let one = |x: &Assignment| -> R<El> {
            let target = self.ident(&x.target, at)?;
            self.formula(&Expr::Var(target), "=", &x.value, at)
        };
        match a {
            [] => Err(self.fail(at, "no assignment".into(), "")),
            [x] => one(x),
            many => {
                let mut el = El::new("AND");
                for x in many {
                    el.push(one(x)?);
                }
                Ok(el)
            }
        }
    }

    fn probability(&self, p: Decimal, at: &ModelPath) -> R<El> {
        if p < Decimal::ZERO || p > Decimal::ONE {
            return Err(self.fail(
                at,
                format!("the probability {p} is outside [0, 1]"),
                "the format's probabilities lie between 0 and 1",
            ));
        }
        Ok(El::value("probability", p.to_string()))
    }

    /// A probability group: one `<probability>` or conditional entries.
    fn probabilities(&mut self, name: &'static str, g: &Given<Decimal>, at: ModelPath) -> R<El> {
        let mut el = El::new(name);
        self.probability_entries(&mut el, g, &at)?;
        Ok(el)
    }

    fn probability_entries(&mut self, el: &mut El, g: &Given<Decimal>, at: &ModelPath) -> R<()> {
        match g {
            Given::Always(p) => el.push(self.probability(*p, at)?),
            Given::Cases(cs) if cs.is_empty() => {
                return Err(self.fail(
                    at,
                    "a conditional probability with no case".into(),
                    "an empty group means something else in the format (1, or 1 minus the failures)",
                ));
            }
            Given::Cases(cs) => {
                for (i, c) in cs.iter().enumerate() {
                    let at = at.clone().index(i);
                    el.push(
                        El::new("conditional_probability")
                            .child(self.condition(&c.when, &at)?)
                            .child(self.probability(c.then, &at)?),
                    );
                }
            }
        }
        Ok(())
    }

    fn distribution(&self, d: &Distribution, at: &ModelPath) -> R<El> {
        let v = |n: &'static str, x: Decimal| El::value(n, x.to_string());
        let kind = match *d {
            Distribution::Uniform { lo, hi } => El::new("uniform")
                .child(v("lower_bound", lo))
                .child(v("upper_bound", hi)),
            Distribution::Constant { value } => El::new("uniform")
                .child(v("lower_bound", value))
                .child(v("upper_bound", value)),
            Distribution::Normal { mean, sd } => {
                let variance = variance(sd).ok_or_else(|| {
                    self.fail(
                        at,
                        format!("no variance of `{d}` reads back as its standard deviation"),
                        "the format gives a normal distribution's variance: use a standard deviation >= 0 \
                         with at most 9 decimals, or with at most 12 significant digits",
                    )
                })?;
                El::new("normal")
                    .child(v("mean", mean))
                    .child(v("variance", variance))
            }
            Distribution::Gamma { shape, scale } => El::new("gamma")
                .child(v("k-shape", shape))
                .child(v("alpha-shape", scale)),
            Distribution::Exponential { rate } => El::new("exp").child(v("lambda-rate", rate)),
            Distribution::LogNormal { .. } => {
                return Err(self.fail(
                    at,
                    format!("the distribution `{d}` has no counterpart"),
                    "the format has uniform, normal, gamma and exponential runtimes",
                ));
            }
        };
        Ok(El::new("distribution").child(kind))
    }

    /// A runtime list; `None` is the empty list.
    fn runtimes(
        &mut self,
        name: &'static str,
        g: Option<&Given<Distribution>>,
        at: ModelPath,
    ) -> R<El> {
        let mut el = El::new(name);
        match g {
            None => {}
            Some(Given::Always(d)) => el.push(self.distribution(d, &at)?),
            Some(Given::Cases(cs)) if cs.is_empty() => {
                return Err(self.fail(
                    &at,
                    "a conditional runtime with no case".into(),
                    "an empty runtime list means something else in the format",
                ));
            }
            Some(Given::Cases(cs)) => {
                for (i, c) in cs.iter().enumerate() {
                    let at = at.clone().index(i);
                    el.push(
                        El::new("conditional_distribution")
                            .child(self.condition(&c.when, &at)?)
                            .child(self.distribution(&c.then, &at)?),
                    );
                }
            }
        }
        Ok(el)
    }

    fn effect(&mut self, fx: &Effect, at: &ModelPath) -> R<El> {
        match fx {
            Effect::Assign(a) => Ok(El::new("assignment_effect")
                .attr("key_description", "")
                .child(El::new("param").attr("name", self.ident(&a.target, at)?))
                .child(El::value("expression", self.value(&a.value, at)?))),
            Effect::When { condition, effects } => {
                let mut el = El::new("conditional_effect").child(self.condition(condition, at)?);
                self.effects_into(&mut el, effects, at)?;
                Ok(el)
            }
            Effect::Forall {
                var,
                lo,
                hi,
                effects,
            } => {
                self.domain(var, lo, hi, at)?;
                let mut el = El::new("forall_effect").child(El::new("param").attr("name", var));
                self.effects_into(&mut el, effects, at)?;
                Ok(el)
            }
        }
    }

    fn effects_into(&mut self, el: &mut El, effects: &[Effect], at: &ModelPath) -> R<()> {
        if effects.is_empty() {
            return Err(self.fail(
                at,
                "a conditional or `forall` effect with no effect".into(),
                "the format requires one",
            ));
        }
        for fx in effects {
            el.push(self.effect(fx, at)?);
        }
        Ok(())
    }

    fn failure_modes(&mut self, modes: &[FailureMode], at: ModelPath) -> R<El> {
        let mut el = El::new("failure_modes");
        for (j, m) in modes.iter().enumerate() {
            let at = at.clone().index(j);
            let positional = format!("failure_{j}");
            if m.name != positional {
                el.comment(format!(
                    "failure mode `{}` (read back as `{positional}`: the format names failure modes by position)",
                    m.name
                ));
            }
            let mut fm = El::new("failure_mode");
            if m.effects.is_empty() {
                fm.push(El::value("description", m.doc.clone()));
            } else {
                if m.doc.trim() != m.doc {
                    return Err(self.fail(
                        &at.clone().field("doc"),
                        format!(
                            "the doc of failure mode `{}` begins or ends with spaces, which the reader trims",
                            m.name
                        ),
                        "trim the doc",
                    ));
                }
                let mut c = self.assignments(&m.effects, &at.clone().field("effects"))?;
                match c.attrs.iter_mut().find(|(k, _)| *k == "key_description") {
                    Some(k) => k.1 = m.doc.clone(),
                    None if !m.doc.is_empty() => c.attrs.push(("key_description", m.doc.clone())),
                    None => {}
                }
                fm.push(c);
            }
            self.probability_entries(&mut fm, &m.probability, &at.clone().field("probability"))?;
            el.push(fm);
        }
        Ok(el)
    }

    /// `failure_modes` or `general_failure_probability` (a schema choice).
    fn failures(&mut self, modes: &[FailureMode], general: Option<&Given<Decimal>>) -> R<El> {
        match (modes.is_empty(), general) {
            (_, None) => self.failure_modes(modes, self.path().field("failure_modes")),
            (true, Some(g)) => self.probabilities(
                "general_failure_probability",
                g,
                self.path().field("general_failure"),
            ),
            (false, Some(_)) => Err(self.fail(
                &self.path().field("general_failure"),
                "it has both failure modes and a general failure probability".into(),
                "the format has one or the other: make the general failure a failure mode",
            )),
        }
    }

    fn terminations(&mut self, name: &'static str, ts: &[Termination], at: ModelPath) -> R<El> {
        let mut el = El::new(name);
        for (i, t) in ts.iter().enumerate() {
            match t {
                Termination::When(e) => el.push(self.condition(e, &at.clone().index(i))?),
                Termination::After(d) => el.push(El::value("time_exception", d.to_string())),
            }
        }
        Ok(el)
    }

    /// Whether the reader reads a condition as assignments (a maintained
    /// condition must).
    fn assignable(&self, e: &Expr) -> bool {
        match e {
            Expr::Var(_) => true,
            Expr::Unary {
                op: UnOp::Not,
                expr,
            } => matches!(&**expr, Expr::Var(n) if !self.params.contains(n)),
            Expr::Binary {
                op: BinOp::And,
                lhs,
                rhs,
            } => self.assignable(lhs) && self.assignable(rhs),
            Expr::Binary {
                op: BinOp::Eq | BinOp::Le | BinOp::Ge,
                lhs,
                rhs,
            } => matches!(**lhs, Expr::Var(_)) || matches!(**rhs, Expr::Var(_)),
            _ => false,
        }
    }

    fn body(&mut self, root: &mut El) -> R<()> {
        let path = self.path();
        let plp = self.plp;
        match &plp.body {
            PlpBody::Achieve(a) => {
                if a.goal.is_empty() {
                    return Err(self.fail(
                        &path.field("goal"),
                        "an achieve PLP without a goal".into(),
                        "the schema requires an `achievement_goal`: give the PLP a goal",
                    ));
                }
                let goal = self.assignments(&a.goal, &path.clone().field("goal"))?;
                root.push(El::new("achievement_goal").child(goal));
                if !a.success_termination.is_empty() {
                    root.push(self.conditions(
                        "success_termination_condition",
                        &a.success_termination,
                        path.clone().field("success_termination"),
                    )?);
                }
                root.push(self.probabilities(
                    "success_probability",
                    &a.success,
                    path.clone().field("success"),
                )?);
                root.push(self.runtimes(
                    "runtime_given_success",
                    Some(&a.runtime_success),
                    path.clone().field("runtime_success"),
                )?);
                root.push(self.failures(&a.failure_modes, a.general_failure.as_ref())?);
                if !a.failure_termination.is_empty() {
                    root.push(self.conditions(
                        "failure_termination_condition",
                        &a.failure_termination,
                        path.clone().field("failure_termination"),
                    )?);
                }
                root.push(self.runtimes(
                    "runtime_given_failure",
                    a.runtime_failure.as_ref(),
                    path.field("runtime_failure"),
                )?);
            }
            PlpBody::Maintain(m) => {
                let at = path.clone().field("maintained");
                if !self.assignable(&m.maintained) {
                    return Err(self.fail(
                        &at,
                        format!(
                            "the maintained condition `{}` does not read as assignments",
                            m.maintained
                        ),
                        "the format makes a maintained condition true when the PLP starts: \
                         write it as variables, their negations and `=`, `<=`, `>=` comparisons joined by `&&`",
                    ));
                }
                let mut mc =
                    El::new("maintained_condition").child(self.condition(&m.maintained, &at)?);
                match &m.initially {
                    Initially::True => mc.push(El::new("initially_true")),
                    Initially::After(g) => {
                        mc.push(El::new("initially_false"));
                        mc.push(self.runtimes(
                            "time_until_true",
                            Some(g),
                            path.clone().field("initially"),
                        )?);
                    }
                }
                root.push(mc);
                root.push(self.terminations(
                    "success_termination_condition",
                    &m.success_termination,
                    path.clone().field("success_termination"),
                )?);
                root.push(self.terminations(
                    "failure_termination_conditions",
                    &m.failure_termination,
                    path.clone().field("failure_termination"),
                )?);
                root.push(self.probabilities(
                    "success_probability",
                    &m.success,
                    path.clone().field("success"),
                )?);
                root.push(self.runtimes(
                    "runtime_given_success",
                    Some(&m.runtime_success),
                    path.clone().field("runtime_success"),
                )?);
                root.push(self.failures(&m.failure_modes, m.general_failure.as_ref())?);
                root.push(self.runtimes(
                    "runtime_given_failure",
                    m.runtime_failure.as_ref(),
                    path.field("runtime_failure"),
                )?);
            }
            PlpBody::Observe(o) => {
                let local = self.output_parameter(&o.output)?;
                let parameter_goal = o.ground_truth.is_none();
                match &o.ground_truth {
                    None => root.push(
                        El::new("observation_goal_parameter")
                            .child(El::new("param").attr("name", local)),
                    ),
                    Some(g) => {
                        let at = path.clone().field("ground_truth");
                        if let (Expr::Var(n), Some(k)) = (g, self.known)
                            && k.variables
                                .get(n.as_str())
                                .is_some_and(|v| v.ty != VarType::Bool)
                        {
                            return Err(self.fail(
                                &at,
                                format!("the ground truth `{n}` is not boolean"),
                                "the format observes a condition (a boolean) or a parameter with no ground truth",
                            ));
                        }
                        let c = self.condition(g, &at)?;
                        root.push(
                            El::new("observation_goal_condition")
                                .attr("result_parameter_name", local)
                                .child(c),
                        );
                    }
                }
                root.push(self.probabilities(
                    "failure_to_observe_probability",
                    &o.failure_to_observe,
                    path.clone().field("failure_to_observe"),
                )?);
                if !o.failure_termination.is_empty() {
                    root.push(self.conditions(
                        "failure_termination_condition",
                        &o.failure_termination,
                        path.clone().field("failure_termination"),
                    )?);
                }
                let correct = path.clone().field("correct");
                if parameter_goal {
                    root.push(El::new("correct_param_observation_probability").child(
                        self.probabilities(
                            "probability_given_observed_value",
                            &o.correct,
                            correct,
                        )?,
                    ));
                } else {
                    root.push(self.probabilities(
                        "correct_condition_observation_probability",
                        &o.correct,
                        correct,
                    )?);
                }
                root.push(self.runtimes(
                    "runtime_given_success",
                    Some(&o.runtime_success),
                    path.clone().field("runtime_success"),
                )?);
                root.push(self.runtimes(
                    "runtime_given_failure",
                    o.runtime_failure.as_ref(),
                    path.field("runtime_failure"),
                )?);
            }
            PlpBody::Detect(d) => {
                if let Some(r) = d.false_positive_rate {
                    return Err(self.fail(
                        &path.field("false_positive_rate"),
                        format!("a false-positive rate ({r})"),
                        "the detect schema has no false positives",
                    ));
                }
                if d.detection_time.is_some() {
                    return Err(self.fail(
                        &path.field("detection_time"),
                        "a detection time".into(),
                        "the detect schema detects at once",
                    ));
                }
                let at = path.clone().field("condition");
                root.push(El::new("detection_goal").child(self.condition(&d.condition, &at)?));
                root.push(self.probabilities(
                    "success_prob_given_condition",
                    &d.true_positive,
                    path.clone().field("true_positive"),
                )?);
                root.push(self.conditions(
                    "failure_termination_condition",
                    &d.failure_termination,
                    path.field("failure_termination"),
                )?);
            }
        }
        Ok(())
    }

    /// The local name of the parameter an observation is written to: one of
    /// the PLP's parameters, or `r` for an output `_<plp>_r` (as read from
    /// the format), which is added as an output parameter.
    fn output_parameter(&mut self, output: &str) -> R<String> {
        if self.params.iter().any(|p| p == output) {
            return Ok(output.to_string());
        }
        let prefix = format!("_{}_", self.plp.name);
        if let Some(local) = output.strip_prefix(&prefix)
            && names::is_identifier(local)
            && !self.plp_names().iter().any(|n| n == local)
        {
            self.params.push(local.to_string());
            return Ok(local.to_string());
        }
        Err(self.fail(
            &self.path().field("output"),
            format!("the observation is written to `{output}`, which is not one of its parameters"),
            &format!(
                "the format writes an observation to a parameter of the PLP (the variable `{prefix}<name>`): \
                 make the output an output parameter"
            ),
        ))
    }

    /// Every name the PLP's expressions and assignments use, in order of
    /// first use (without quantified names).
    fn plp_names(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        let mut add = |n: &str| {
            if !out.iter().any(|o| o == n) {
                out.push(n.to_string());
            }
        };
        visit_plp(self.plp, &mut |item| match item {
            Item::Expr(e) => {
                for n in e.names() {
                    add(n);
                }
            }
            Item::Target(t) => add(t),
        });
        out
    }
}

/// What [`visit_plp`] visits.
enum Item<'e> {
    /// A condition or a value.
    Expr(&'e Expr),
    /// The variable an assignment or an observation writes.
    Target(&'e str),
}

/// Calls `f` on every expression of the PLP (conditions and values) and on
/// every variable it writes.
fn visit_plp<'e>(plp: &'e Plp, f: &mut dyn FnMut(Item<'e>)) {
    fn given<'e, T>(g: &'e Given<T>, f: &mut dyn FnMut(Item<'e>)) {
        for c in g.conditions() {
            f(Item::Expr(c));
        }
    }
    fn effects<'e>(fx: &'e [Effect], f: &mut dyn FnMut(Item<'e>)) {
        for x in fx {
            match x {
                Effect::Assign(a) => {
                    f(Item::Target(&a.target));
                    f(Item::Expr(&a.value));
                }
                Effect::When {
                    condition,
                    effects: inner,
                } => {
                    f(Item::Expr(condition));
                    effects(inner, f);
                }
                Effect::Forall { effects: inner, .. } => effects(inner, f),
            }
        }
    }
    fn assigns<'e>(a: &'e [Assignment], f: &mut dyn FnMut(Item<'e>)) {
        for x in a {
            f(Item::Target(&x.target));
            f(Item::Expr(&x.value));
        }
    }
    fn modes<'e>(ms: &'e [FailureMode], f: &mut dyn FnMut(Item<'e>)) {
        for m in ms {
            given(&m.probability, f);
            assigns(&m.effects, f);
        }
    }
    fn terms<'e>(ts: &'e [Termination], f: &mut dyn FnMut(Item<'e>)) {
        for t in ts {
            if let Termination::When(e) = t {
                f(Item::Expr(e));
            }
        }
    }
    fn exprs<'e>(es: &'e [Expr], f: &mut dyn FnMut(Item<'e>)) {
        for e in es {
            f(Item::Expr(e));
        }
    }
    exprs(&plp.preconditions, f);
    exprs(&plp.concurrency_conditions, f);
    for m in &plp.progress_measures {
        f(Item::Expr(&m.condition));
    }
    if let Some(r) = &plp.repeat {
        f(Item::Expr(r));
    }
    effects(&plp.side_effects, f);
    match &plp.body {
        PlpBody::Achieve(a) => {
            assigns(&a.goal, f);
            given(&a.success, f);
            modes(&a.failure_modes, f);
            if let Some(g) = &a.general_failure {
                given(g, f);
            }
            given(&a.runtime_success, f);
            if let Some(g) = &a.runtime_failure {
                given(g, f);
            }
            exprs(&a.success_termination, f);
            exprs(&a.failure_termination, f);
        }
        PlpBody::Maintain(m) => {
            f(Item::Expr(&m.maintained));
            if let Initially::After(g) = &m.initially {
                given(g, f);
            }
            terms(&m.success_termination, f);
            terms(&m.failure_termination, f);
            given(&m.success, f);
            modes(&m.failure_modes, f);
            if let Some(g) = &m.general_failure {
                given(g, f);
            }
            given(&m.runtime_success, f);
            if let Some(g) = &m.runtime_failure {
                given(g, f);
            }
        }
        PlpBody::Observe(o) => {
            f(Item::Target(&o.output));
            if let Some(g) = &o.ground_truth {
                f(Item::Expr(g));
            }
            given(&o.failure_to_observe, f);
            given(&o.correct, f);
            exprs(&o.failure_termination, f);
            given(&o.runtime_success, f);
            if let Some(g) = &o.runtime_failure {
                given(g, f);
            }
        }
        PlpBody::Detect(d) => {
            f(Item::Expr(&d.condition));
            given(&d.true_positive, f);
            if let Some(g) = &d.detection_time {
                given(g, f);
            }
            exprs(&d.failure_termination, f);
        }
    }
}

/// A variance whose square root, as the reader takes it, is `sd`: `sd²`
/// when it is a decimal of at most 18 digits after the point (the root is
/// then exact); otherwise `sd²` rounded to 18 digits, when its root rounds
/// back to `sd` (the reader rounds an inexact root to 12 significant digits,
/// with a warning, so a standard deviation read from an inexact root is
/// written back to the same one).
fn variance(sd: Decimal) -> Option<Decimal> {
    if sd.is_negative() {
        return None;
    }
    if let Some(v) = sd.checked_mul(sd) {
        return Some(v);
    }
    let m = sd.mantissa().checked_mul(sd.mantissa())?;
    let drop = (2 * sd.scale()).checked_sub(plp_core::decimal::MAX_SCALE)?;
    let p = 10i128.checked_pow(drop)?;
    let v = Decimal::new((m + p / 2) / p, plp_core::decimal::MAX_SCALE)?;
    (crate::numbers::sqrt(v)?.0 == sd).then_some(v)
}

/// A `<var>` declaring a type (and its range).
fn var_decl(name: &str, ty: &VarType) -> El {
    let el = El::new("var").attr("name", name);
    let range = |lo: String, hi: String| {
        El::new("possible_range")
            .attr("min_value", lo)
            .attr("min_inclusive", "true")
            .attr("max_value", hi)
            .attr("max_inclusive", "true")
    };
    match ty {
        VarType::Bool => el.attr("type", "boolean"),
        VarType::Int { lo, hi } => el
            .attr("type", "integer")
            .child(range(lo.to_string(), hi.to_string())),
        VarType::Real { lo, hi, .. } => el
            .attr("type", "real")
            .child(range(lo.to_string(), hi.to_string())),
    }
}

fn value_text(v: &Value) -> String {
    match v {
        Value::Bool(true) => "TRUE".into(),
        Value::Bool(false) => "FALSE".into(),
        Value::Num(d) => d.to_string(),
    }
}

fn root_name(kind: PlpKind) -> &'static str {
    match kind {
        PlpKind::Achieve => "achieve_plp",
        PlpKind::Maintain => "maintain_plp",
        PlpKind::Observe => "observe_plp",
        PlpKind::Detect => "detect_plp",
    }
}

fn schema_file(kind: PlpKind) -> &'static str {
    match kind {
        PlpKind::Achieve => "AchievePLP_schema.xsd",
        PlpKind::Maintain => "MaintainPLP_schema.xsd",
        PlpKind::Observe => "ObservePLP_schema.xsd",
        PlpKind::Detect => "DetectPLP_schema.xsd",
    }
}

/// The document of one PLP (see the module docs for what is written how).
fn document(plp: &Plp, known: Option<&Known<'_>>) -> R<String> {
    let path = ModelPath::plp(&plp.name);
    if !names::is_identifier(&plp.name) {
        return Err(cannot(
            plp,
            path.field("name"),
            format!("the name `{}` is not an identifier", plp.name),
            "PLP names in the format are identifiers",
        ));
    }
    if let Some(r) = &plp.repeat {
        return Err(cannot(
            plp,
            path.field("repeat"),
            format!("it repeats while `{r}`"),
            "the schema has no repetition: repeat the PLP in the control graph instead",
        ));
    }
    if plp.complete_mutex && !plp.concurrent_modules.is_empty() {
        return Err(cannot(
            plp,
            path.field("concurrent_modules"),
            "it has both concurrent modules and `complete_mutex`".into(),
            "the schema has one or the other",
        ));
    }
    let mut w = W {
        plp,
        known,
        domains: Vec::new(),
        params: plp.parameters.iter().map(|p| p.name.clone()).collect(),
    };

    // Declarations come first in the document but last here: conditions
    // add the domains of quantified names, the observation its output
    // parameter.
    let mut body = El::new("body");
    w.body(&mut body)?;
    let mut res = El::new("required_resources");
    for (i, r) in plp.resources.iter().enumerate() {
        let at = path.clone().field("resources").index(i);
        let mut el = El::new("resource").attr("name", w.ident(&r.resource, &at)?);
        if let ResourceUse::Quantity(q) = r.usage {
            el = el.attr("quantity", q.to_string());
        }
        res.push(el.child(El::new("status").attr("type", "exclusive")));
    }
    let pre = w.conditions(
        "preconditions",
        &plp.preconditions,
        path.clone().field("preconditions"),
    )?;
    let conc = w.conditions(
        "concurrency_conditions",
        &plp.concurrency_conditions,
        path.clone().field("concurrency_conditions"),
    )?;
    let mut modules = El::new("concurrent_modules");
    for (i, m) in plp.concurrent_modules.iter().enumerate() {
        let at = path.clone().field("concurrent_modules").index(i);
        let (name, ty) = match m {
            ConcurrentModule::Parallel(p) => (p, "parallel"),
            ConcurrentModule::Mutex(p) => (p, "mutex"),
        };
        modules.push(
            El::new("module")
                .attr("name", w.ident(name, &at)?)
                .attr("concurrency_type", ty),
        );
    }
    if plp.complete_mutex {
        modules.push(El::new("complete_mutex"));
    }
    let mut fx = El::new("side_effects");
    for (i, e) in plp.side_effects.iter().enumerate() {
        fx.push(w.effect(e, &path.clone().field("side_effects").index(i))?);
    }
    let mut measures = El::new("progress_measures");
    for (i, m) in plp.progress_measures.iter().enumerate() {
        let at = path.clone().field("progress_measures").index(i);
        measures.push(
            El::new("progress_measure")
                .attr("frequency", m.frequency.to_string())
                .child(w.condition(&m.condition, &at)?),
        );
    }
    let params = parameters(&mut w)?;
    let (vars, consts) = declarations(&w);

    let kind = plp.kind();
    let mut root = El::new(root_name(kind))
        .attr("name", plp.name.clone())
        .attr("version", "1.0")
        .attr("glue_file_location", "");
    root.attrs.extend([
        ("xmlns:plps", "PLP-schemas".to_string()),
        (
            "xmlns:xsi",
            "http://www.w3.org/2001/XMLSchema-instance".to_string(),
        ),
        (
            "xsi:schemaLocation",
            format!("PLP-schemas {}", schema_file(kind)),
        ),
    ]);
    if !plp.doc.is_empty() {
        root.comment(plp.doc.clone());
    }
    for c in [params, vars, consts, res, pre, conc, modules, fx, measures] {
        root.push(c);
    }
    root.children.extend(body.children);

    let mut out = String::from("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n");
    root.write(&mut out, 0, "plps:");
    Ok(out)
}

/// `<parameters>`: the four lists, each parameter in its own.
fn parameters(w: &mut W<'_>) -> R<El> {
    let plp = w.plp;
    let lists = [
        ("execution_parameters", ParameterKind::Execution),
        ("input_parameters", ParameterKind::Input),
        ("output_parameters", ParameterKind::Output),
        ("non_observable", ParameterKind::NonObservable),
    ];
    let mut el = El::new("parameters");
    for (name, kind) in lists {
        let mut list = El::new(name);
        for (i, p) in plp.parameters.iter().enumerate() {
            if p.kind != kind {
                continue;
            }
            let at = ModelPath::plp(&plp.name).field("parameters").index(i);
            if let Some(v) = &p.default {
                return Err(w.fail(
                    &at,
                    format!("the parameter `{}` has a default ({v})", p.name),
                    &format!(
                        "the format gives initial values in configurations.xml: set `{}` there",
                        names::mangle_param(&plp.name, &p.name)
                    ),
                ));
            }
            if matches!(p.ty, VarType::Real { .. }) {
                return Err(w.fail(
                    &at,
                    format!(
                        "the parameter `{}` is real ({}), and the format has no resolution",
                        p.name, p.ty
                    ),
                    "use an integer parameter, or a system variable",
                ));
            }
            if !p.doc.is_empty() {
                list.comment(format!("{}: {}", p.name, p.doc));
            }
            list.push(El::new("param").attr("name", w.ident(&p.name, &at)?));
        }
        if kind == ParameterKind::Output {
            // The output parameter an observation `_<plp>_r` implies.
            for extra in w.params.iter().skip(plp.parameters.len()) {
                if let PlpBody::Observe(o) = &plp.body
                    && o.ground_truth.is_none()
                {
                    list.push(El::new("param").attr("name", extra.clone()));
                }
            }
        }
        el.push(list);
    }
    Ok(el)
}

/// `<variables>` and `<constants>`: the parameters' types, the quantified
/// names' ranges, and (with a system) every variable and constant named.
fn declarations(w: &W<'_>) -> (El, El) {
    let plp = w.plp;
    let mut vars = El::new("variables");
    let mut consts = El::new("constants");
    for p in &plp.parameters {
        vars.push(var_decl(&p.name, &p.ty));
    }
    if let (Some(k), PlpBody::Observe(o)) = (w.known, &plp.body)
        && let Some(extra) = w.params.get(plp.parameters.len())
        && o.ground_truth.is_none()
        && let Some(v) = k.variables.get(o.output.as_str())
    {
        vars.push(var_decl(extra, &v.ty));
    }
    for (name, lo, hi) in &w.domains {
        vars.push(var_decl(
            name,
            &VarType::Int {
                lo: lo.to_i64().unwrap_or(0),
                hi: hi.to_i64().unwrap_or(0),
            },
        ));
    }
    // An output `_<plp>_r` written as the parameter `r` is declared as `r`.
    let written_as_parameter = match &plp.body {
        PlpBody::Observe(o) if w.params.len() > plp.parameters.len() => Some(o.output.as_str()),
        _ => None,
    };
    if let Some(k) = w.known {
        for n in w.plp_names() {
            if w.params.contains(&n)
                || w.domains.iter().any(|d| d.0 == n)
                || written_as_parameter == Some(n.as_str())
            {
                continue;
            }
            if let Some(v) = k.variables.get(n.as_str()) {
                vars.push(var_decl(&v.name, &v.ty));
            } else if let Some(c) = k.constants.get(n.as_str()) {
                let ty = match c.value {
                    Value::Bool(_) => "boolean",
                    Value::Num(d) if d.is_integer() => "integer",
                    Value::Num(_) => "real",
                };
                consts.push(
                    El::new("constant")
                        .attr("name", c.name.clone())
                        .attr("type", ty)
                        .attr("value", value_text(&c.value)),
                );
            }
        }
    }
    (vars, consts)
}

/// The PLP document of `plp` in the original tool's format, which
/// [`read_plp_strs`](crate::read_plp_strs) reads back to the same PLP up to
/// the conventions in the module docs. With `system`, the document also
/// declares the variables and constants the PLP names.
///
/// ```
/// let system = plp_core::reference::door_crossing()?;
/// let xml = plp_xml::write::plp_document(&system.plps[2], Some(&system))
///     .map_err(plp_core::Diagnostics::from)?;
/// assert!(xml.contains("<var name=\"robot_location\" type=\"integer\">"));
/// assert!(xml.contains("<constant name=\"doorway\" type=\"integer\" value=\"1\"/>"));
/// assert!(xml.contains("<!-- failure mode `stuck` (read back as `failure_0`"));
/// let read = plp_xml::read_plp_strs(&[(&xml, "open_door.xml")])?;
/// assert_eq!(read.plps[0].preconditions, system.plps[2].preconditions);
///
/// // The observation writes the system variable `door_seen_open`.
/// let err = plp_xml::write::plp_document(&system.plps[1], Some(&system)).unwrap_err();
/// assert_eq!(err.path.to_string(), "plp `is_door_open` › output");
/// # Ok::<(), plp_core::Diagnostics>(())
/// ```
///
/// # Errors
/// A [`Code::EmitFailed`] diagnostic at the first field the format cannot
/// hold (see the module docs).
pub fn plp_document(plp: &Plp, system: Option<&System>) -> Result<String, Diagnostic> {
    let known = system.map(Known::of);
    document(plp, known.as_ref())
}

/// Writes `<dir>/<name>.xml` for each PLP (creating `dir` if needed), as
/// [`plp_document`] writes it, and gives the paths in the PLPs' order.
/// Nothing is written unless every PLP can be: the error lists every PLP
/// that cannot. Other files in `dir` are left alone.
///
/// ```
/// let system = plp_core::reference::benchmarks::sequence(3)?;
/// let dir = std::env::temp_dir().join(format!("plp-write-doc-{}", std::process::id()));
/// let paths = plp_xml::write::write_plp_dir(&system.plps, Some(&system), &dir)?;
/// assert_eq!(paths[0], dir.join("move_forward_00001.xml"));
/// let read = plp_xml::read_plp_dir(&dir)?;
/// assert_eq!(read.plps.len(), 3);
/// # std::fs::remove_dir_all(&dir).ok();
/// # Ok::<(), plp_core::Diagnostics>(())
/// ```
///
/// # Errors
/// [`Code::EmitFailed`] for each PLP the format cannot hold and for two
/// PLPs of one name (they would share a file); [`Code::Io`] when the
/// directory or a file cannot be written.
pub fn write_plp_dir(
    plps: &[Plp],
    system: Option<&System>,
    dir: impl AsRef<Path>,
) -> Result<Vec<PathBuf>, Diagnostics> {
    let dir = dir.as_ref();
    let known = system.map(Known::of);
    let mut errors = Diagnostics::new();
    let mut docs = Vec::with_capacity(plps.len());
    let mut seen: HashMap<&str, usize> = HashMap::default();
    for (i, p) in plps.iter().enumerate() {
        if let Some(first) = seen.insert(p.name.as_str(), i) {
            errors.push(cannot(
                p,
                ModelPath::plp(&p.name).field("name"),
                format!(
                    "PLPs {first} and {i} are both named `{}`, and would share a file",
                    p.name
                ),
                "give each PLP its own name",
            ));
            continue;
        }
        match document(p, known.as_ref()) {
            Ok(d) => docs.push((dir.join(format!("{}.xml", p.name)), d)),
            Err(e) => errors.push(e),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let io = |path: &Path, e: std::io::Error| {
        Diagnostics::from(
            Diagnostic::error(Code::Io, format!("cannot write `{}`: {e}", path.display()))
                .in_file(SourceLocation {
                    file: path.display().to_string(),
                    line: 1,
                    column: 1,
                })
                .with_help("check that the directory exists and is writable"),
        )
    };
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let mut out = Vec::with_capacity(docs.len());
    for (path, text) in docs {
        std::fs::write(&path, text).map_err(|e| io(&path, e))?;
        out.push(path);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_for_attributes_and_comments() {
        assert_eq!(escape("a<b & \"c\"\nd"), "a&lt;b &amp; &quot;c&quot;&#10;d");
        assert_eq!(comment_text("a -- b ---"), "a - - b - - - ");
    }

    #[test]
    fn a_variance_gives_back_its_standard_deviation() {
        let d = |s: &str| s.parse::<Decimal>().expect("decimal");
        assert_eq!(variance(d("2.5")), Some(d("6.25")));
        let sd = crate::numbers::sqrt(d("5")).expect("root").0;
        let v = variance(sd).expect("a variance");
        assert_eq!(crate::numbers::sqrt(v).map(|r| r.0), Some(sd));
        assert_eq!(variance(d("-1")), None);
        assert_eq!(variance(d("0.1234567890123")), None);
    }

    #[test]
    fn long_chains_are_grouped_as_the_reader_folds_them() {
        let parts: Vec<Expr> = (0..40).map(|i| Expr::var(format!("p{i}"))).collect();
        let e = Expr::all(parts);
        let plp = Plp::new(
            "x",
            PlpBody::Detect(plp_core::model::Detect {
                condition: e,
                true_positive: Given::Always(Decimal::ONE),
                false_positive_rate: None,
                detection_time: None,
                failure_termination: Vec::new(),
            }),
        );
        let xml = plp_document(&plp, None).expect("writes");
        let back = crate::read_plp_strs(&[(&xml, "x.xml")]).expect("reads");
        assert_eq!(back.plps[0], plp);
    }
}
