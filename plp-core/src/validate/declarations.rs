//! Declarations: variables, constants and resources.
//!
//! - `int[lo, hi]` needs `lo <= hi`; `real[lo, hi] step r` needs `lo <= hi`,
//!   `r > 0`, and `hi - lo` a whole multiple of `r` (the values are the grid
//!   `lo, lo + r, …, hi`) → [`Code::InvalidDeclaration`];
//! - an initial value (a parameter default) of the wrong kind is an
//!   [`Code::InvalidDeclaration`]; of the right kind but outside the range or
//!   off the grid, a [`Code::ValueOutOfRange`]. An ill-formed type reports
//!   only its declaration error;
//! - a resource's capacity, when given, is positive.

use super::{Ctx, names};
use crate::decimal::Decimal;
use crate::diagnostic::{Code, ModelPath, PathItem};
use crate::expr::typeck::{Scope, Symbol, Type, TypeEnv};
use crate::hash::HashMap;
use crate::model::{System, Value, VarType};

/// The expression scope of the system: its variables, then its constants
/// (the first declaration of a name wins), then the outcomes of its PLPs.
pub(crate) fn system_scope<'s>(sys: &'s System, outcomes: &'s Outcomes<'s>) -> TypeEnv<'s> {
    let mut env = TypeEnv::child(outcomes);
    for v in &sys.variables {
        env.add_variable(v.name.as_str(), v.ty.clone());
    }
    for c in &sys.constants {
        env.add_constant(c.name.as_str(), c.value);
    }
    env
}

/// The outcomes of the system's PLPs as names (`grasp.succeeded`,
/// `grasp.failed_slip`, see [`FailureLayout::outcome`](crate::model::FailureLayout::outcome)): resolved when
/// asked for, not stored (a system may have many PLPs), and offered as
/// hints only for a name that starts with a PLP's name and a dot.
pub(crate) struct Outcomes<'s> {
    sys: &'s System,
    plps: &'s HashMap<&'s str, usize>,
}

impl<'s> Outcomes<'s> {
    pub(crate) fn new(sys: &'s System, plps: &'s HashMap<&'s str, usize>) -> Outcomes<'s> {
        Outcomes { sys, plps }
    }

    fn plp(&self, name: &str) -> Option<&'s crate::model::Plp> {
        self.plps.get(name).map(|&i| &self.sys.plps[i])
    }
}

impl Scope for Outcomes<'_> {
    fn lookup(&self, name: &str) -> Option<Symbol> {
        let (head, attr) = name.split_once('.')?;
        self.plp(head)?.failures().outcome(attr)?;
        Some(Symbol::Outcome)
    }

    fn for_each_name(&self, _: &mut dyn FnMut(&str)) {}

    fn for_each_name_like(&self, name: &str, f: &mut dyn FnMut(&str)) {
        if let Some((head, _)) = name.split_once('.')
            && let Some(p) = self.plp(head)
        {
            for attr in p.failures().outcome_names() {
                f(&format!("{head}.{attr}"));
            }
        }
    }
}

/// Checks the declarations of the system.
pub(crate) fn check(ctx: &mut Ctx<'_>) {
    let sys = ctx.sys;
    names::check_unique(
        ctx,
        &"variable or constant",
        sys.variables
            .iter()
            .map(|v| v.name.as_str())
            .chain(sys.constants.iter().map(|c| c.name.as_str())),
        |i| match sys.variables.get(i) {
            Some(v) => ModelPath::variable(&v.name),
            None => ModelPath::constant(&sys.constants[i - sys.variables.len()].name),
        },
    );
    for v in &sys.variables {
        let path = ModelPath::variable(&v.name);
        names::check_name(ctx, &v.name, "variable", path.clone());
        if check_type(ctx, &v.ty, &v.name, path.clone().field("type")) {
            check_initial(ctx, &v.ty, &v.initial, &v.name, path.field("initial"));
        }
    }
    for c in &sys.constants {
        names::check_name(ctx, &c.name, "constant", ModelPath::constant(&c.name));
    }
    let resource_path = |name: &str| ModelPath::root().push(PathItem::Resource(name.to_string()));
    names::check_unique(
        ctx,
        &"resource",
        sys.resources.iter().map(|r| r.name.as_str()),
        |i| resource_path(&sys.resources[i].name),
    );
    for r in &sys.resources {
        let path = resource_path(&r.name);
        names::check_name(ctx, &r.name, "resource", path.clone());
        if let Some(cap) = r.capacity
            && cap <= Decimal::ZERO
        {
            ctx.error(
                Code::InvalidDeclaration,
                path.field("capacity"),
                format!("the resource `{}` has capacity {cap}", r.name),
                "a capacity is positive; leave it out for a single unit",
            );
        }
    }
    if !sys.plps.is_empty() && sys.graphs.is_empty() {
        ctx.warning(
            Code::NoControlGraph,
            ModelPath::root(),
            format!(
                "the system has {} PLP{} but no control graph, so nothing ever runs",
                sys.plps.len(),
                if sys.plps.len() == 1 { "" } else { "s" }
            ),
            "add a control graph that invokes the PLPs",
        );
    }
}

/// Checks that a declared type is well formed; `true` when it is. `owner`
/// names the variable or parameter.
pub(crate) fn check_type(ctx: &mut Ctx<'_>, ty: &VarType, owner: &str, path: ModelPath) -> bool {
    let problem = match ty {
        VarType::Bool => None,
        VarType::Int { lo, hi } => (lo > hi).then(|| {
            (
                format!("the range of `{owner}` is empty: {lo} > {hi}"),
                "write the range as `lo..=hi` with lo <= hi".to_string(),
            )
        }),
        VarType::Real { lo, hi, resolution } => {
            if lo > hi {
                Some((
                    format!("the range of `{owner}` is empty: {lo} > {hi}"),
                    "write the range with lo <= hi".to_string(),
                ))
            } else if *resolution <= Decimal::ZERO {
                Some((
                    format!("the resolution of `{owner}` is {resolution}"),
                    "the resolution (the step between two values) is positive".to_string(),
                ))
            } else if !ty.admits(&Value::Num(*hi)) {
                Some((
                    format!(
                        "the range [{lo}, {hi}] of `{owner}` is not a whole number of steps of {resolution}"
                    ),
                    format!(
                        "choose hi - lo as a multiple of the resolution, e.g. a resolution that divides {}",
                        *hi - *lo
                    ),
                ))
            } else {
                None
            }
        }
    };
    match problem {
        Some((message, help)) => {
            ctx.error(Code::InvalidDeclaration, path, message, help);
            false
        }
        None => true,
    }
}

/// Checks that a (well-formed) type admits an initial or default value.
pub(crate) fn check_initial(
    ctx: &mut Ctx<'_>,
    ty: &VarType,
    value: &Value,
    owner: &str,
    path: ModelPath,
) {
    if ty.admits(value) {
        return;
    }
    let want = Type::of_var_type(ty);
    let have = Type::of_value(value);
    if !have.fits(want) {
        ctx.error(
            Code::InvalidDeclaration,
            path,
            format!("the value {value} of `{owner}` is {have}, but its type is {ty}"),
            format!("give `{owner}` a value of type {want}"),
        );
    } else {
        let help = match ty {
            VarType::Real { lo, resolution, .. } => {
                format!("values of {ty} lie in its range, on the grid {lo} + k × {resolution}")
            }
            _ => format!("values of {ty} lie in its range"),
        };
        ctx.error(
            Code::ValueOutOfRange,
            path,
            format!("the value {value} of `{owner}` is outside its type {ty}"),
            help,
        );
    }
}
