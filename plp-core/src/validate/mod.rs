//! Validation of a model: every rule of the model, every diagnostic collected.
//!
//! [`validate`] checks a whole [`System`] in one pass and returns every
//! problem it finds, errors and warnings, each with a stable [`Code`], a
//! message naming the element, a [`ModelPath`] pointing at it and a hint.
//! It never stops at the first problem, and it does not cascade: a problem is
//! reported once, where it is, and what depends on it is skipped (an
//! invocation of an unknown PLP does not also report its bindings; an
//! ill-declared variable does not also report every value assigned to it; an
//! unknown PLP name is reported once, with the number of places using it).
//!
//! The rules, by concept:
//! - [`names`]: identifiers, reserved words, uniqueness per namespace;
//! - [`declarations`]: variable types, initial values, constants, resources;
//! - [`plp`]: the expressions, probabilities, distributions, times and
//!   references of each PLP, in the PLP's scope (system variables and
//!   constants, and its own parameters);
//! - [`probability`]: probabilities in [0, 1] and the sums of each choice;
//! - [`distribution`]: distribution parameters and times;
//! - [`graph`]: control graphs (roots, targets, reachability, empty nodes,
//!   invocations and their bindings);
//! - [`concurrency`]: PLPs that two concurrent branches may both start.
//!
//! Cost is linear in the size of the system (hash indexes are built once);
//! only the "did you mean" hints scan the names in scope, and only for the
//! names that are wrong.
//!
//! ```
//! use plp_core::model::{System, Variable, VarType, Value};
//! use plp_core::validate::validate;
//! let mut sys = System::default();
//! sys.variables.push(Variable::new("x", VarType::Int { lo: 0, hi: 5 }, Value::from(7)));
//! let diags = validate(&sys);
//! assert_eq!(diags.len(), 1);
//! assert_eq!(diags.0[0].code.as_str(), "PLP0111");
//! assert_eq!(diags.0[0].path.to_string(), "variable `x` › initial");
//! ```

pub mod concurrency;
pub mod declarations;
pub mod distribution;
pub mod graph;
pub mod names;
pub mod plp;
pub mod probability;

#[cfg(test)]
mod tests;

use crate::hash::HashMap;

use indexmap::IndexMap;
use rayon::prelude::*;

use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};
use crate::expr::typeck::{self, Scope, TypeEnv};
use crate::expr::{Assignment, Effect, Expr};
use crate::model::System;

/// Checks a system and returns every problem found (errors and warnings).
///
/// See the [module documentation](self) for the rules; `docs/errors.md`
/// lists every code with a failing example.
pub fn validate(system: &System) -> Diagnostics {
    let index = Index::new(system);
    let outcomes = declarations::Outcomes::new(system, &index.plps);
    let scope = declarations::system_scope(system, &outcomes);
    // The declarations, each PLP, the graphs and the concurrency analysis
    // are checked independently (in parallel, PLPs too); the findings are
    // merged in that order, PLP by PLP, so the result does not depend on
    // the schedule.
    let fresh = || Ctx::new(system, &scope, &index);
    let per_plp = || {
        system
            .plps
            .par_iter()
            .enumerate()
            .map(|(i, p)| checked(fresh(), |c| plp::check(c, i, p)))
            .collect::<Vec<_>>()
    };
    let (declared, (per_plp, (graphs, concurrent))) = rayon::join(
        || checked(fresh(), declarations::check),
        || {
            rayon::join(per_plp, || {
                rayon::join(
                    || checked(fresh(), graph::check_all),
                    || checked(fresh(), concurrency::check_all),
                )
            })
        },
    );
    let mut ctx = declared;
    for c in per_plp.into_iter().chain([graphs, concurrent]) {
        ctx.out.extend(c.out);
        for (name, paths) in c.unknown_plps {
            ctx.unknown_plps.entry(name).or_default().extend(paths);
        }
    }
    ctx.finish()
}

/// `ctx` after `check` has run on it.
fn checked<'s>(mut ctx: Ctx<'s>, check: impl FnOnce(&mut Ctx<'s>)) -> Ctx<'s> {
    check(&mut ctx);
    ctx
}

/// How many distinct unknown PLP names get a "did you mean" hint.
const MAX_PLP_SUGGESTIONS: usize = 100;

/// The absolute tolerance of probability sums, `1e-9`.
pub fn tolerance() -> Decimal {
    Decimal::new(1, 9).unwrap_or(Decimal::ZERO)
}

/// The first PLP and the first resource of each name.
struct Index<'s> {
    plps: HashMap<&'s str, usize>,
    resources: HashMap<&'s str, usize>,
}

impl<'s> Index<'s> {
    fn new(sys: &'s System) -> Index<'s> {
        let mut plps = crate::hash::map_with_capacity(sys.plps.len());
        for (i, p) in sys.plps.iter().enumerate() {
            plps.entry(p.name.as_str()).or_insert(i);
        }
        let mut resources = crate::hash::map_with_capacity(sys.resources.len());
        for (i, r) in sys.resources.iter().enumerate() {
            resources.entry(r.name.as_str()).or_insert(i);
        }
        Index { plps, resources }
    }
}

/// What validation shares between its rules: the system, its indexes, and
/// the diagnostics found so far.
pub(crate) struct Ctx<'s> {
    pub sys: &'s System,
    /// System variables and constants (the first declaration of a name wins).
    pub scope: &'s TypeEnv<'s>,
    /// The first PLP of each name.
    pub plps: &'s HashMap<&'s str, usize>,
    /// The first resource of each name.
    pub resources: &'s HashMap<&'s str, usize>,
    /// References to PLPs that do not exist, reported once per name at the end.
    pub unknown_plps: IndexMap<&'s str, Vec<ModelPath>>,
    pub out: Diagnostics,
}

/// Where in the model a check's findings point: made into a [`ModelPath`]
/// only when there is a finding. Most checks find nothing, and a path is
/// an allocation, so the checks run once per PLP take closures
/// (`|| base.clone().field("success")`); a `ModelPath` itself is one too.
pub(crate) trait At {
    /// The path.
    fn path(&self) -> ModelPath;
}

impl At for ModelPath {
    fn path(&self) -> ModelPath {
        self.clone()
    }
}

impl At for &ModelPath {
    fn path(&self) -> ModelPath {
        (*self).clone()
    }
}

impl<F: Fn() -> ModelPath> At for F {
    fn path(&self) -> ModelPath {
        self()
    }
}

impl<'s> Ctx<'s> {
    fn new(sys: &'s System, scope: &'s TypeEnv<'s>, index: &'s Index<'s>) -> Ctx<'s> {
        Ctx {
            sys,
            scope,
            plps: &index.plps,
            resources: &index.resources,
            unknown_plps: IndexMap::new(),
            out: Diagnostics::new(),
        }
    }

    fn finish(mut self) -> Diagnostics {
        let unknown = std::mem::take(&mut self.unknown_plps);
        for (k, (name, paths)) in unknown.into_iter().enumerate() {
            let mut paths = paths.into_iter();
            let Some(first) = paths.next() else { continue };
            let more = paths.len();
            // Each suggestion scans every PLP name: bound the work when a
            // system has many distinct unknown names.
            let suggestion = (k < MAX_PLP_SUGGESTIONS)
                .then(|| {
                    crate::suggest::suggest(name, self.sys.plps.iter().map(|p| p.name.as_str()))
                })
                .flatten();
            let help = match suggestion {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!("declare a PLP named `{name}`, or use one of the declared PLPs"),
            };
            let message = if more == 0 {
                format!("no PLP named `{name}`")
            } else {
                format!(
                    "no PLP named `{name}` (used here and in {more} other place{})",
                    if more == 1 { "" } else { "s" }
                )
            };
            self.out.push(
                Diagnostic::error(Code::UnknownPlp, message)
                    .at(first)
                    .with_help(help),
            );
        }
        self.out
    }

    /// Adds an error.
    pub fn error(&mut self, code: Code, path: impl At, message: String, help: impl Into<String>) {
        self.out.push(
            Diagnostic::error(code, message)
                .at(path.path())
                .with_help(help),
        );
    }

    /// Adds a warning.
    pub fn warning(&mut self, code: Code, path: impl At, message: String, help: impl Into<String>) {
        self.out.push(
            Diagnostic::warning(code, message)
                .at(path.path())
                .with_help(help),
        );
    }

    /// Records the diagnostics of an expression check at `path`; `true` when
    /// there were none.
    pub fn expr_result(&mut self, r: Result<(), Diagnostics>, path: &ModelPath) -> bool {
        self.expr_result_at(r, || path.clone())
    }

    /// As [`Ctx::expr_result`], with the path made only for a diagnostic.
    fn expr_result_at(
        &mut self,
        r: Result<(), Diagnostics>,
        path: impl FnOnce() -> ModelPath,
    ) -> bool {
        match r {
            Ok(()) => true,
            Err(ds) => {
                let path = path();
                for d in ds {
                    self.out.push(d.at(path.clone()));
                }
                false
            }
        }
    }

    /// Checks a condition in `scope`.
    pub fn condition(&mut self, e: &Expr, scope: &dyn Scope, path: impl At) -> bool {
        self.expr_result_at(typeck::check_condition(e, scope), || path.path())
    }

    /// Checks each item of a list with `check`, reporting at
    /// `base.field[i]` (the paths are made only for diagnostics: most lists
    /// of a PLP are short or empty).
    fn each_at<T>(
        &mut self,
        items: &[T],
        base: &impl At,
        field: &'static str,
        check: impl Fn(&T) -> Result<(), Diagnostics>,
    ) {
        for (i, item) in items.iter().enumerate() {
            self.expr_result_at(check(item), || base.path().field(field).index(i));
        }
    }

    /// Checks a list of conditions, each at `base.field[i]`.
    pub fn conditions(
        &mut self,
        es: &[Expr],
        scope: &dyn Scope,
        base: &impl At,
        field: &'static str,
    ) {
        self.each_at(es, base, field, |e| typeck::check_condition(e, scope));
    }

    /// Checks a list of assignments, each at `base.field[i]`.
    pub fn assignments(
        &mut self,
        asg: &[Assignment],
        scope: &dyn Scope,
        base: &impl At,
        field: &'static str,
    ) {
        self.each_at(asg, base, field, |a| typeck::check_assignment(a, scope));
    }

    /// Checks a list of effects, each at `base.field[i]`.
    pub fn effects(
        &mut self,
        fx: &[Effect],
        scope: &dyn Scope,
        base: &impl At,
        field: &'static str,
    ) {
        self.each_at(fx, base, field, |e| typeck::check_effect(e, scope));
    }
}
