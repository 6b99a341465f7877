//! Name resolution while reading a document.
//!
//! Inside a PLP document a name is, in this order: a variable bound by an
//! enclosing `forall`/`exists`; one of the PLP's own parameters, which is
//! rewritten to its system variable `_<plp>_<param>` (the local declaration
//! wins over a global of the same name — the original looked globals up
//! first, which only differs when a parameter shadows a global, and project
//! assembly warns about that case); or a global (a variable, constant or
//! predicate of any PLP or of the configuration). Globals are only known once
//! every file is read, so every resolved name is recorded as a [`NameRef`]
//! with its position, and project assembly reports the unknown ones.

use plp_core::diagnostic::{Code, ModelPath};
use plp_core::expr::Expr;
use plp_core::hash::{HashMap, HashSet};

use crate::context::Ctx;
use crate::xml::{Element, Pos};

/// A name used by a document, with where it was written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NameRef {
    /// The name after resolution (a parameter's system variable).
    pub name: String,
    /// The name as written.
    pub written: String,
    /// Where (the attribute holding it).
    pub pos: Pos,
    /// The element that holds it.
    pub element: String,
    /// Set where the original tool never resolved the name, so an unknown
    /// name drops the part with a warning instead of failing the project.
    pub lenient: Option<Lenient>,
    /// The PLP whose short parameter names may still apply (graph `run_plp`
    /// updates), resolved during project assembly.
    pub run_plp: Option<String>,
}

/// A part of a PLP that the original tool ignored, and that is dropped
/// (with a warning) when it names something unknown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lenient {
    /// The progress measure with this id (its position among `progress_measure` elements).
    ProgressMeasure(usize),
    /// The effects of failure mode `failure_<j>`.
    FailureMode(usize),
}

/// A predicate used by a document: a boolean variable declared on first use.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PredicateUse {
    /// The variable's name.
    pub name: String,
    /// Where it was first used.
    pub pos: Pos,
}

/// What names mean in the document being read.
#[derive(Debug, Clone, Default)]
pub(crate) struct Scope {
    /// The PLP's name, inside a PLP document.
    pub plp: Option<String>,
    /// Local parameter names and their system variables.
    pub params: HashMap<String, String>,
    /// The PLP's own constants (an assignment never targets them).
    pub constants: Vec<String>,
    /// Variables bound by enclosing quantifiers.
    pub bound: Vec<String>,
    /// Finite domains (integer bounds) for quantified names.
    pub domains: HashMap<String, (Expr, Expr)>,
    /// Every name used, in order.
    pub refs: Vec<NameRef>,
    /// Predicates used, in order of first use.
    pub predicates: Vec<PredicateUse>,
    /// The names in `predicates`.
    pub predicate_names: HashSet<String>,
    /// The lenient part being read.
    pub lenient: Option<Lenient>,
    /// The PLP of the `run_plp` being read (control graphs).
    pub run_plp: Option<String>,
}

/// A document being read: diagnostics and scope.
#[derive(Debug, Clone)]
pub(crate) struct Doc {
    pub cx: Ctx,
    pub scope: Scope,
}

impl Doc {
    pub fn new(file: &str, path: ModelPath) -> Doc {
        Doc {
            cx: Ctx::new(file, path),
            scope: Scope::default(),
        }
    }

    /// Resolves one name written at `pos` of `el`.
    pub fn resolve(&mut self, written: &str, pos: Pos, el: &Element) -> String {
        if self.scope.bound.iter().any(|b| b == written) {
            return written.to_string();
        }
        let name = self
            .scope
            .params
            .get(written)
            .cloned()
            .unwrap_or_else(|| written.to_string());
        self.scope.refs.push(NameRef {
            name: name.clone(),
            written: written.to_string(),
            pos,
            element: el.name.to_string(),
            lenient: self.scope.lenient,
            run_plp: self.scope.run_plp.clone(),
        });
        name
    }

    /// Resolves every name of a parsed expression.
    pub fn resolve_expr(&mut self, e: Expr, pos: Pos, el: &Element) -> Expr {
        // The common operands directly; the same as the general case below.
        match e {
            Expr::Bool(_) | Expr::Num(_) => return e,
            Expr::Var(n) => {
                let r = self.resolve(&n, pos, el);
                return Expr::Var(if r == n { n } else { r });
            }
            _ => {}
        }
        let mut map: HashMap<String, String> = HashMap::default();
        for n in e.names() {
            let r = self.resolve(n, pos, el);
            if r != n {
                map.insert(n.to_string(), r);
            }
        }
        if map.is_empty() {
            return e;
        }
        e.substitute(&|n| map.get(n).map(|r| Expr::Var(r.clone())))
    }

    /// Records a predicate variable.
    pub fn use_predicate(&mut self, name: &str, pos: Pos, el: &Element) {
        if self.scope.predicate_names.insert(name.to_string()) {
            self.scope.predicates.push(PredicateUse {
                name: name.to_string(),
                pos,
            });
        }
        self.resolve(name, pos, el);
    }

    /// Reads `el@value` as an expression and resolves its names.
    pub fn value(&mut self, el: &Element) -> Option<Expr> {
        let text = self.cx.required_attr(el, "value")?;
        self.expr_text(text, el, "value")
    }

    /// Parses and resolves the text of attribute `attr` of `el`.
    pub fn expr_text(&mut self, text: &str, el: &Element, attr: &str) -> Option<Expr> {
        let pos = Ctx::attr_pos(el, attr);
        match crate::expression::parse_value(text) {
            Ok(e) => Some(self.resolve_expr(e, pos, el)),
            Err(e) => {
                let code = if e.unsupported {
                    Code::UnsupportedFeature
                } else if e.bad_number {
                    Code::InvalidNumber
                } else {
                    Code::ExprSyntax
                };
                let d = self
                    .cx
                    .diag(
                        true,
                        code,
                        pos,
                        el.name,
                        format!("in `{attr}` of `<{}>`: {}", el.name, e.message),
                        e.help,
                    )
                    .in_text(
                        text,
                        plp_core::diagnostic::TextSpan::new(e.offset, e.offset + 1),
                    );
                self.cx.diags.push(d);
                None
            }
        }
    }

    /// Reads a decimal attribute.
    pub fn decimal_attr(&mut self, el: &Element, attr: &str) -> Option<plp_core::Decimal> {
        let text = el.attr(attr)?;
        match crate::expression::parse_decimal(text) {
            Ok(d) => Some(d),
            Err((msg, help)) => {
                self.cx.error_at(
                    Code::InvalidNumber,
                    Ctx::attr_pos(el, attr),
                    el.name,
                    format!("`{attr}` of `<{}>`: {msg}", el.name),
                    help,
                );
                None
            }
        }
    }

    /// Reads a boolean attribute (`true`/`false`/`1`/`0`, any case).
    pub fn bool_attr(&mut self, el: &Element, attr: &str) -> Option<bool> {
        let text = el.attr(attr)?;
        match text.trim().to_ascii_lowercase().as_str() {
            "true" | "1" => Some(true),
            "false" | "0" => Some(false),
            _ => {
                self.cx.bad_keyword(el, attr, text, &["true", "false"]);
                None
            }
        }
    }
}
