//! PLP documents: the four kinds, their common prefix, and the declarations
//! a document contributes to the system.
//!
//! A document reads into a [`PlpFile`]: the [`Plp`] itself plus what it
//! declares for the whole system (variables, constants, parameters,
//! resources, predicates) and every name it uses, so that project assembly
//! ([`crate::project`]) can build the global tables and report unknown names
//! with their positions.
//!
//! The common prefix, in schema order: `parameters`, `variables`,
//! `constants`, `required_resources`, `preconditions`,
//! `concurrency_conditions`, `concurrent_modules`, `side_effects`,
//! `progress_measures`. The schema makes each required when the body is not
//! empty; since each is a (possibly empty) list, a missing one is read as
//! empty. Kind-specific elements follow, documented in the private modules
//! `achieve`, `maintain`, `observe` and `detect`:
//!
//! - achieve: `achievement_goal` (assignments), optional
//!   `success_termination_condition`, `success_probability`,
//!   `runtime_given_success`, `failure_modes` or `general_failure_probability`,
//!   optional `failure_termination_condition`, `runtime_given_failure`
//!   (empty = the success runtime). Every termination condition is kept.
//! - maintain: `maintained_condition` (+ `initially_true` or `initially_false`
//!   and `time_until_true`), `success_termination_condition` and
//!   `failure_termination_conditions` (conditions or `time_exception`), then
//!   probabilities and runtimes as for achieve.
//! - observe: a parameter goal (output `_<plp>_<param>`, no ground truth) or a
//!   condition goal (output `_<plp>_<result>`, ground truth the condition),
//!   failure-to-observe and correctness probabilities, runtimes.
//! - detect: `detection_goal`, `success_prob_given_condition` (true
//!   positive), `failure_termination_condition`.
//!
//! An empty `success_probability` means 1 minus the (unconditional) failure
//! probabilities.

mod achieve;
mod detect;
mod maintain;
mod observe;

use plp_core::Decimal;
use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath, Severity};
use plp_core::expr::Expr;
use plp_core::model::{
    Achieve, ConcurrentModule, Distribution, Given, ParameterKind, Plp, PlpBody, PlpKind,
    ProgressMeasure, Resource, ResourceRequirement, ResourceUse,
};

use crate::condition;
use crate::context::Ctx;
use crate::distribution::{DistField, PendingParam};
use crate::effect;
use crate::names;
use crate::probability::Reported;
use crate::schema::{self, Occurs, Slot, slot};
use crate::scope::{Doc, NameRef, PredicateUse};

use crate::xml::{self, Element, Pos};

/// The declared type of a variable or constant in a PLP document.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DeclType {
    /// `boolean`.
    Boolean,
    /// `integer`.
    Integer,
    /// `real`.
    Real,
    /// `string`: read as an integer (the original stored every value as an int).
    String,
}

impl DeclType {
    fn parse(s: &str) -> Option<DeclType> {
        match s.trim() {
            "boolean" => Some(DeclType::Boolean),
            "integer" => Some(DeclType::Integer),
            "real" => Some(DeclType::Real),
            "string" => Some(DeclType::String),
            _ => None,
        }
    }
}

/// A `possible_range`: bounds (expressions over constants) with their inclusivity.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RangeDecl {
    /// Lower bound.
    pub lo: Expr,
    /// Whether the lower bound is included.
    pub lo_incl: bool,
    /// Upper bound.
    pub hi: Expr,
    /// Whether the upper bound is included.
    pub hi_incl: bool,
}

/// A `var` declaration.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VarDecl {
    /// The name.
    pub name: String,
    /// The declared type, if any.
    pub ty: Option<DeclType>,
    /// The first `possible_range`, if any.
    pub range: Option<RangeDecl>,
    /// The `possible_value`s, if any.
    pub values: Vec<Expr>,
    /// Where it is declared.
    pub pos: Pos,
}

/// A `constant` declaration.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConstDecl {
    /// The name.
    pub name: String,
    /// The declared type, if any.
    pub ty: Option<DeclType>,
    /// The value, if given (the configuration may give it instead).
    pub value: Option<Expr>,
    /// Where it is declared.
    pub pos: Pos,
}

/// A parameter: a system variable `_<plp>_<param>` (one per field).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParamDecl {
    /// The name inside the PLP (`destination`, or `param_field` for a field).
    pub local: String,
    /// The system variable (`_achieve_move_to_destination`).
    pub variable: String,
    /// Which list it is declared in.
    pub kind: ParameterKind,
    /// A `var` of the PLP with the same local name, which gives its type and range.
    pub decl: Option<VarDecl>,
    /// Where it is declared.
    pub pos: Pos,
}

/// A PLP document, read.
#[derive(Debug, Clone, PartialEq)]
pub struct PlpFile {
    /// The PLP. Its expressions use system names: parameters are already
    /// rewritten to their variables, so `plp.parameters` is empty.
    pub plp: Plp,
    /// What the document declares and uses.
    pub decls: PlpDecls,
}

/// What a PLP document declares for the whole system and the names it uses,
/// for project assembly (kept apart from the [`Plp`], which goes into the
/// system as it is).
#[derive(Debug, Clone, PartialEq)]
pub struct PlpDecls {
    /// The file name, as given.
    pub file: String,
    /// Declared variables (not counting those that type a parameter).
    pub variables: Vec<VarDecl>,
    /// Declared constants.
    pub constants: Vec<ConstDecl>,
    /// Parameters, in declaration order.
    pub parameters: Vec<ParamDecl>,
    /// Required resources (declared for the system).
    pub resources: Vec<Resource>,
    /// Predicates used, each a boolean variable.
    pub predicates: Vec<PredicateUse>,
    /// Every name used, with its position.
    pub refs: Vec<NameRef>,
    /// Distribution parameters written as expressions.
    pub pending: Vec<PendingParam>,
    /// The concurrent modules named, with where (checked against the loaded PLPs).
    pub module_refs: Vec<(String, Pos)>,
    /// The id of each progress measure kept in `plp.progress_measures`.
    pub measure_ids: Vec<usize>,
    /// Warnings found while reading.
    pub warnings: Diagnostics,
    /// Where the root element is.
    pub pos: Pos,
}

/// The root element names of the four PLP kinds.
pub const PLP_ROOTS: &[&str] = &["achieve_plp", "maintain_plp", "observe_plp", "detect_plp"];

/// The PLP kind of a root element name, if it is one.
pub fn kind_of_root(name: &str) -> Option<PlpKind> {
    match name {
        "achieve_plp" => Some(PlpKind::Achieve),
        "maintain_plp" => Some(PlpKind::Maintain),
        "observe_plp" => Some(PlpKind::Observe),
        "detect_plp" => Some(PlpKind::Detect),
        _ => None,
    }
}

const COMMON: [Slot; 9] = [
    slot("parameters", 0, Occurs::Optional),
    slot("variables", 1, Occurs::Optional),
    slot("constants", 2, Occurs::Optional),
    slot("required_resources", 3, Occurs::Optional),
    slot("preconditions", 4, Occurs::Optional),
    slot("concurrency_conditions", 5, Occurs::Optional),
    slot("concurrent_modules", 6, Occurs::Optional),
    slot("side_effects", 7, Occurs::Optional),
    slot("progress_measures", 8, Occurs::Optional),
];

/// The state of one PLP document being read.
pub(crate) struct PlpReader {
    pub d: Doc,
    pub pending: Vec<PendingParam>,
    pub params: Vec<ParamDecl>,
    pub module_refs: Vec<(String, Pos)>,
}

impl PlpReader {
    /// A probability group that must be present; `Ok(None)` when empty.
    pub(crate) fn probability(
        &mut self,
        root: &Element,
        name: &str,
    ) -> Result<Option<Given<Decimal>>, Reported> {
        match root.child(name) {
            Some(el) => crate::probability::probability_group(&mut self.d, el),
            None => Ok(None),
        }
    }

    /// A runtime list; `Ok(None)` when absent or empty.
    pub(crate) fn runtime(
        &mut self,
        root: &Element,
        name: &str,
        field: DistField,
    ) -> Result<Option<Given<Distribution>>, Reported> {
        match root.child(name) {
            Some(el) => crate::distribution::runtimes(&mut self.d, el, field, &mut self.pending),
            None => Ok(None),
        }
    }

    /// A runtime list that must hold a distribution.
    pub(crate) fn required_runtime(
        &mut self,
        root: &Element,
        name: &str,
        field: DistField,
    ) -> Result<Given<Distribution>, Reported> {
        let r = self.runtime(root, name, field)?;
        match (r, root.child(name)) {
            (Some(Given::Cases(cs)), Some(el)) if cs.is_empty() => {
                self.empty_runtime(el);
                Err(Reported)
            }
            (Some(g), _) => Ok(g),
            (None, Some(el)) => {
                self.empty_runtime(el);
                Err(Reported)
            }
            (None, None) => Err(Reported),
        }
    }

    fn empty_runtime(&mut self, el: &Element) {
        self.d.cx.error(
            Code::MissingElement,
            el,
            format!("`<{}>` holds no distribution", el.name),
            "add `<distribution>` with e.g. `<uniform><lower_bound value=\"1\"/><upper_bound value=\"2\"/></uniform>`",
        );
    }

    /// A list of conditions (absent = empty).
    pub(crate) fn conditions(&mut self, root: &Element, name: &str) -> Vec<Expr> {
        root.child(name)
            .map(|el| condition::condition_list(&mut self.d, el))
            .unwrap_or_default()
    }

    /// The single condition of a required element.
    pub(crate) fn one_condition(&mut self, root: &Element, name: &str) -> Option<Expr> {
        let el = root.child(name)?;
        schema::check_allowed(&mut self.d.cx, el, condition::CONDITION_KINDS);
        let c = condition::the_condition(&mut self.d, el)?;
        condition::condition(&mut self.d, c)
    }

    /// Whether `name` is one of this PLP's parameters (by system variable).
    pub(crate) fn param_by_variable(&self, variable: &str) -> Option<&ParamDecl> {
        self.params.iter().find(|p| p.variable == variable)
    }
}

/// The success probability when `success_probability` is empty: 1 minus the
/// failure probabilities when they are all unconditional (1 when there are
/// none); `None` when some depend on conditions.
pub(crate) fn implied_success(
    modes: &[plp_core::model::FailureMode],
    general: Option<&Given<Decimal>>,
) -> Option<Given<Decimal>> {
    let mut rest = Decimal::ONE;
    for p in modes.iter().map(|m| &m.probability).chain(general) {
        rest = rest.checked_sub(*p.fixed()?)?;
    }
    Some(Given::Always(rest))
}

/// Reads a PLP document from its text.
///
/// # Errors
/// Every error found (malformed XML, a root that is not a PLP, schema
/// violations, bad numbers, unsupported features); warnings travel in
/// [`PlpDecls::warnings`].
pub fn read_plp_str(text: &str, file: &str) -> Result<PlpFile, Diagnostics> {
    let arena = xml::Arena::new();
    let root = xml::parse_document(text, file, &arena)?;
    read_plp_element(&root, file)
}

pub(crate) fn read_plp_element(root: &Element, file: &str) -> Result<PlpFile, Diagnostics> {
    let Some(kind) = kind_of_root(root.name) else {
        let help = match plp_core::suggest::suggest(root.name, PLP_ROOTS.iter().copied()) {
            Some(s) => format!("did you mean `<{s}>`?"),
            None => format!("a PLP document's root is one of {}", PLP_ROOTS.join(", ")),
        };
        return Err(Diagnostic::error(
            Code::WrongRootElement,
            format!(
                "the root element `<{}>` is not a PLP (achieve, maintain, observe or detect)",
                root.name
            ),
        )
        .at(ModelPath::root().field(root.name.to_string()))
        .in_file(xml::location(file, root.pos))
        .with_help(help)
        .into());
    };
    let mut d = Doc::new(file, ModelPath::root());
    let name =
        d.cx.required_attr(root, "name")
            .map(|s| s.trim().to_string());
    let Some(name) = name else {
        return Err(d.cx.diags);
    };
    if !names::is_identifier(&name) {
        d.cx.error_at(
            Code::InvalidName,
            Ctx::attr_pos(root, "name"),
            root.name,
            format!("the PLP name `{name}` is not an identifier"),
            "use letters, digits and `_`, starting with a letter (the name becomes an automaton's name)",
        );
        return Err(d.cx.diags);
    }
    d.cx.path = ModelPath::plp(name.clone());
    d.scope.plp = Some(name.clone());
    // `version` is optional (the original crashed without it); it must be a number when present.
    if let Some(v) = root.attr("version")
        && v.trim().parse::<f64>().is_err()
    {
        d.cx.warn_at(
            Code::InvalidAttribute,
            Ctx::attr_pos(root, "version"),
            root.name,
            format!("`version=\"{v}\"` is not a number"),
            "the schema declares the version as a number, e.g. `1.0`; it is not used",
        );
    }
    let mut r = PlpReader {
        d,
        pending: Vec::new(),
        params: Vec::new(),
        module_refs: Vec::new(),
    };
    let mut plp = Plp::new(name.clone(), PlpBody::Achieve(placeholder_achieve()));
    let mut decls = PlpDecls {
        file: file.to_string(),
        variables: Vec::new(),
        constants: Vec::new(),
        parameters: Vec::new(),
        resources: Vec::new(),
        predicates: Vec::new(),
        refs: Vec::new(),
        pending: Vec::new(),
        module_refs: Vec::new(),
        measure_ids: Vec::new(),
        warnings: Diagnostics::new(),
        pos: root.pos,
    };
    if root.children.is_empty() {
        r.d.cx.error(
            Code::MissingElement,
            root,
            format!("the {kind} PLP `{name}` is empty"),
            "the schema allows an empty PLP, but it describes nothing: add its elements (see the schema)",
        );
        return Err(r.d.cx.diags);
    }
    let mut slots = COMMON.to_vec();
    slots.extend_from_slice(match kind {
        PlpKind::Achieve => achieve::SLOTS,
        PlpKind::Maintain => maintain::SLOTS,
        PlpKind::Observe => observe::SLOTS,
        PlpKind::Detect => detect::SLOTS,
    });
    schema::check_sequence(&mut r.d.cx, root, &slots);

    let vars = root
        .child("variables")
        .map(|el| variables(&mut r, el))
        .unwrap_or_default();
    if let Some(el) = root.child("parameters") {
        parameters(&mut r, el, &name, &vars);
    }
    decls.variables = vars
        .into_iter()
        .filter(|v| !r.params.iter().any(|p| p.local == v.name))
        .collect();
    if let Some(el) = root.child("constants") {
        decls.constants = constants(&mut r, el);
    }
    if let Some(el) = root.child("required_resources") {
        let (res, reqs) = resources(&mut r, el);
        decls.resources = res;
        plp.resources = reqs;
    }
    plp.preconditions = r.conditions(root, "preconditions");
    plp.concurrency_conditions = r.conditions(root, "concurrency_conditions");
    if let Some(el) = root.child("concurrent_modules") {
        let (mods, complete) = concurrent_modules(&mut r, el);
        plp.concurrent_modules = mods;
        plp.complete_mutex = complete;
    }
    if let Some(el) = root.child("side_effects") {
        plp.side_effects = effect::side_effects(&mut r.d, el);
    }
    if let Some(el) = root.child("progress_measures") {
        let (measures, ids) = progress_measures(&mut r, el);
        plp.progress_measures = measures;
        decls.measure_ids = ids;
    }
    let body = match kind {
        PlpKind::Achieve => achieve::read(&mut r, root).map(PlpBody::Achieve),
        PlpKind::Maintain => maintain::read(&mut r, root).map(PlpBody::Maintain),
        PlpKind::Observe => observe::read(&mut r, root).map(PlpBody::Observe),
        PlpKind::Detect => detect::read(&mut r, root).map(PlpBody::Detect),
    };
    if r.d.cx.diags.has_errors() {
        return Err(r.d.cx.diags);
    }
    let Ok(body) = body else {
        return Err(r.d.cx.diags);
    };
    plp.body = body;
    decls.parameters = r.params;
    decls.predicates = r.d.scope.predicates;
    // Kept for every document until assembly: no slack.
    decls.refs = r.d.scope.refs;
    decls.refs.shrink_to_fit();
    decls.pending = r.pending;
    decls.module_refs = r.module_refs;
    decls.warnings = r.d.cx.diags;
    Ok(PlpFile { plp, decls })
}

fn placeholder_achieve() -> Achieve {
    Achieve {
        goal: Vec::new(),
        success: Given::Always(Decimal::ONE),
        failure_modes: Vec::new(),
        general_failure: None,
        runtime_success: Given::Always(Distribution::Constant {
            value: Decimal::ZERO,
        }),
        runtime_failure: None,
        success_termination: Vec::new(),
        failure_termination: Vec::new(),
    }
}

fn variables(r: &mut PlpReader, el: &Element) -> Vec<VarDecl> {
    schema::check_allowed(&mut r.d.cx, el, &["var"]);
    let mut out = Vec::new();
    for v in el.children_named("var") {
        schema::check_allowed(&mut r.d.cx, v, &["possible_range", "possible_value"]);
        let Some(name) =
            r.d.cx
                .required_attr(v, "name")
                .map(|s| s.trim().to_string())
        else {
            continue;
        };
        if !names::is_identifier(&name) {
            r.d.cx.error_at(
                Code::InvalidName,
                Ctx::attr_pos(v, "name"),
                v.name,
                format!("the variable name `{name}` is not an identifier"),
                "use letters, digits and `_`, starting with a letter",
            );
            continue;
        }
        let ty = match v.attr("type") {
            None => None,
            Some(t) => match DeclType::parse(t) {
                Some(DeclType::String) => {
                    r.d.cx.warn_at(
                        Code::UnsupportedFeature,
                        Ctx::attr_pos(v, "type"),
                        v.name,
                        format!("variable `{name}` has type `string`, read as an integer"),
                        "the original stored every value as an integer; give the variable integer values (named by constants)",
                    );
                    Some(DeclType::String)
                }
                Some(t) => Some(t),
                None => {
                    r.d.cx
                        .bad_keyword(v, "type", t, &["boolean", "integer", "real", "string"]);
                    continue;
                }
            },
        };
        let mut range = None;
        let mut values = Vec::new();
        for c in v.children {
            match c.name {
                "possible_range" => {
                    if let Some((lo, lo_incl, hi, hi_incl)) = condition::range_bounds(&mut r.d, c) {
                        if range.is_some() {
                            r.d.cx.warn(
                                Code::UnsupportedFeature,
                                c,
                                format!("variable `{name}` has several ranges; only the first is used"),
                                "a variable has one range; use one `<possible_range>` covering all values",
                            );
                        } else {
                            if let Some(dom) = condition::integer_domain(&lo, lo_incl, &hi, hi_incl)
                            {
                                r.d.scope.domains.insert(name.clone(), dom);
                            }
                            range = Some(RangeDecl {
                                lo,
                                lo_incl,
                                hi,
                                hi_incl,
                            });
                        }
                    }
                }
                "possible_value" => {
                    schema::check_empty(&mut r.d.cx, c);
                    if let Some(e) = r.d.value(c) {
                        values.push(e);
                    }
                }
                _ => {}
            }
        }
        if ty == Some(DeclType::Boolean) && range.is_none() {
            r.d.scope
                .domains
                .insert(name.clone(), (Expr::num(0), Expr::num(1)));
        }
        out.push(VarDecl {
            name,
            ty,
            range,
            values,
            pos: v.pos,
        });
    }
    out
}

fn parameters(r: &mut PlpReader, el: &Element, plp: &str, vars: &[VarDecl]) {
    let lists = [
        ("execution_parameters", ParameterKind::Execution),
        ("input_parameters", ParameterKind::Input),
        ("output_parameters", ParameterKind::Output),
        ("non_observable", ParameterKind::NonObservable),
    ];
    let slots: Vec<Slot> = lists
        .iter()
        .enumerate()
        .map(|(i, (n, _))| slot(n, u8::try_from(i).unwrap_or(0), Occurs::Optional))
        .collect();
    schema::check_sequence(&mut r.d.cx, el, &slots);
    for (list, kind) in lists {
        let Some(l) = el.child(list) else { continue };
        schema::check_allowed(&mut r.d.cx, l, &["param"]);
        for p in l.children_named("param") {
            schema::check_allowed(&mut r.d.cx, p, &["field"]);
            let Some(name) =
                r.d.cx
                    .required_attr(p, "name")
                    .map(|s| s.trim().to_string())
            else {
                continue;
            };
            if !names::is_identifier(&name) {
                r.d.cx.error_at(
                    Code::InvalidName,
                    Ctx::attr_pos(p, "name"),
                    p.name,
                    format!("the parameter name `{name}` is not an identifier"),
                    "use letters, digits and `_`, starting with a letter",
                );
                continue;
            }
            for attr in ["read_frequency", "error_param"] {
                if let Some(v) = p.attr(attr) {
                    r.d.cx.warn_at(
                        Code::UnsupportedFeature,
                        Ctx::attr_pos(p, attr),
                        p.name,
                        format!("`{attr}=\"{v}\"` of parameter `{name}` is not modelled"),
                        "it concerns the robot's middleware, not the verified behaviour; it is ignored",
                    );
                }
            }
            let fields: Vec<String> = p
                .children_named("field")
                .filter_map(|f| {
                    r.d.cx
                        .required_attr(f, "value")
                        .map(|s| s.trim().to_string())
                })
                .collect();
            let locals: Vec<String> = if fields.is_empty() {
                vec![name.clone()]
            } else {
                fields.iter().map(|f| format!("{name}_{f}")).collect()
            };
            for local in &locals {
                if r.params.iter().any(|q| &q.local == local) {
                    r.d.cx.error(
                        Code::DuplicateName,
                        p,
                        format!("parameter `{local}` is declared twice"),
                        "declare each parameter once, in one of the parameter lists",
                    );
                    continue;
                }
                let variable = names::mangle_param(plp, local);
                r.d.scope.params.insert(local.clone(), variable.clone());
                let decl = vars.iter().find(|v| &v.name == local).cloned();
                if let Some(dom) = r.d.scope.domains.get(local).cloned() {
                    r.d.scope.domains.insert(variable.clone(), dom);
                }
                r.params.push(ParamDecl {
                    local: local.clone(),
                    variable,
                    kind,
                    decl,
                    pos: p.pos,
                });
            }
            if let [only] = locals.as_slice()
                && only != &name
            {
                let v = names::mangle_param(plp, only);
                r.d.scope.params.insert(name.clone(), v);
            }
        }
    }
}

fn constants(r: &mut PlpReader, el: &Element) -> Vec<ConstDecl> {
    schema::check_allowed(&mut r.d.cx, el, &["constant"]);
    let mut out = Vec::new();
    for c in el.children_named("constant") {
        schema::check_empty(&mut r.d.cx, c);
        let Some(name) =
            r.d.cx
                .required_attr(c, "name")
                .map(|s| s.trim().to_string())
        else {
            continue;
        };
        if !names::is_identifier(&name) {
            r.d.cx.error_at(
                Code::InvalidName,
                Ctx::attr_pos(c, "name"),
                c.name,
                format!("the constant name `{name}` is not an identifier"),
                "use letters, digits and `_`, starting with a letter",
            );
            continue;
        }
        let ty = match c.attr("type") {
            None => None,
            Some(t) => match DeclType::parse(t) {
                Some(t) => Some(t),
                None => {
                    r.d.cx
                        .bad_keyword(c, "type", t, &["boolean", "integer", "real", "string"]);
                    continue;
                }
            },
        };
        let value = match c.attr("value").map(str::trim) {
            None | Some("") => None,
            Some(v) => {
                let v = v.to_string();
                match r.d.expr_text(&v, c, "value") {
                    Some(e) => Some(e),
                    None => continue,
                }
            }
        };
        r.d.scope.constants.push(name.clone());
        out.push(ConstDecl {
            name,
            ty,
            value,
            pos: c.pos,
        });
    }
    out
}

fn resources(r: &mut PlpReader, el: &Element) -> (Vec<Resource>, Vec<ResourceRequirement>) {
    schema::check_allowed(&mut r.d.cx, el, &["resource"]);
    let mut res = Vec::new();
    let mut reqs = Vec::new();
    for e in el.children_named("resource") {
        schema::check_sequence(&mut r.d.cx, e, &[slot("status", 0, Occurs::Required)]);
        let Some(name) =
            r.d.cx
                .required_attr(e, "name")
                .map(|s| s.trim().to_string())
        else {
            continue;
        };
        if !names::is_identifier(&name) {
            r.d.cx.error_at(
                Code::InvalidName,
                Ctx::attr_pos(e, "name"),
                e.name,
                format!("the resource name `{name}` is not an identifier"),
                "use letters, digits and `_`, starting with a letter",
            );
            continue;
        }
        let quantity = e
            .attr("quantity")
            .and_then(|_| r.d.decimal_attr(e, "quantity"));
        let Some(status) = e.child("status") else {
            continue;
        };
        schema::check_empty(&mut r.d.cx, status);
        let Some(ty) =
            r.d.cx
                .required_attr(status, "type")
                .map(|s| s.trim().to_string())
        else {
            continue;
        };
        match ty.as_str() {
            "exclusive" => {}
            "frequency" => {
                r.d.cx.error_at(
                    Code::FrequencyResource,
                    Ctx::attr_pos(status, "type"),
                    status.name,
                    format!("resource `{name}` has `frequency` status, which the model cannot represent"),
                    "use `exclusive` status, or model the resource's availability with a variable and a concurrency condition",
                );
                continue;
            }
            other => {
                r.d.cx
                    .bad_keyword(status, "type", other, &["exclusive", "frequency"]);
                continue;
            }
        }
        if let Some(v) = status.attr("duration").or(status.attr("frequency")) {
            r.d.cx.warn(
                Code::UnsupportedFeature,
                status,
                format!("the frequency/duration `{v}` of an exclusive resource is not modelled"),
                "an exclusive resource is held for the whole run; the attribute is ignored",
            );
        }
        let usage = match quantity {
            Some(q) => ResourceUse::Quantity(q),
            None => ResourceUse::Exclusive,
        };
        if !res.iter().any(|x: &Resource| x.name == name) {
            res.push(Resource {
                name: name.clone(),
                capacity: None,
                doc: String::new(),
            });
        }
        reqs.push(ResourceRequirement {
            resource: name,
            usage,
        });
    }
    (res, reqs)
}

fn concurrent_modules(r: &mut PlpReader, el: &Element) -> (Vec<ConcurrentModule>, bool) {
    schema::check_allowed(&mut r.d.cx, el, &["module", "complete_mutex"]);
    let complete = el.child("complete_mutex").is_some();
    let mut out = Vec::new();
    for m in el.children_named("module") {
        schema::check_empty(&mut r.d.cx, m);
        let name =
            r.d.cx
                .required_attr(m, "name")
                .map(|s| s.trim().to_string());
        let ty =
            r.d.cx
                .required_attr(m, "concurrency_type")
                .map(|s| s.trim().to_string());
        let (Some(name), Some(ty)) = (name, ty) else {
            continue;
        };
        let pos = Ctx::attr_pos(m, "name");
        r.module_refs.push((name.clone(), pos));
        match ty.as_str() {
            "parallel" => out.push(ConcurrentModule::Parallel(name)),
            "mutex" => out.push(ConcurrentModule::Mutex(name)),
            other => {
                r.d.cx
                    .bad_keyword(m, "concurrency_type", other, &["parallel", "mutex"])
            }
        }
    }
    if complete
        && !out.is_empty()
        && let Some(c) = el.child("complete_mutex")
    {
        r.d.cx.error(
            Code::DuplicateElement,
            c,
            "`<complete_mutex>` cannot be combined with `<module>` entries",
            "use either `<complete_mutex/>` or a list of modules",
        );
    }
    (out, complete)
}

fn progress_measures(r: &mut PlpReader, el: &Element) -> (Vec<ProgressMeasure>, Vec<usize>) {
    schema::check_allowed(&mut r.d.cx, el, &["progress_measure"]);
    let mut out = Vec::new();
    let mut ids = Vec::new();
    for (i, m) in el.children_named("progress_measure").enumerate() {
        let mark = r.d.cx.mark();
        let refs_mark = r.d.scope.refs.len();
        let preds_mark = r.d.scope.predicates.len();
        r.d.scope.lenient = Some(crate::scope::Lenient::ProgressMeasure(i));
        schema::check_allowed(&mut r.d.cx, m, condition::CONDITION_KINDS);
        let frequency = match m.attr("frequency") {
            Some(_) => r.d.decimal_attr(m, "frequency"),
            None => {
                r.d.cx.required_attr(m, "frequency");
                None
            }
        };
        let cond =
            condition::the_condition(&mut r.d, m).and_then(|c| condition::condition(&mut r.d, c));
        r.d.scope.lenient = None;
        if r.d.cx.errors_since(mark) {
            // The original ignored progress measures altogether; one we cannot
            // represent is dropped with warnings rather than failing the PLP.
            let found: Vec<Diagnostic> = r.d.cx.diags.0.drain(mark..).collect();
            for mut d in found {
                if d.severity == Severity::Error {
                    d.severity = Severity::Warning;
                    d.message = format!("progress measure {} skipped: {}", i + 1, d.message);
                }
                r.d.cx.diags.push(d);
            }
            r.d.scope.refs.truncate(refs_mark);
            for dropped in r.d.scope.predicates.drain(preds_mark..) {
                r.d.scope.predicate_names.remove(&dropped.name);
            }
            continue;
        }
        if let (Some(condition), Some(frequency)) = (cond, frequency) {
            out.push(ProgressMeasure {
                condition,
                frequency,
            });
            ids.push(i);
        }
    }
    (out, ids)
}
