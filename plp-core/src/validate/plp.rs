//! The checks of one PLP.
//!
//! Every expression of a PLP is checked in the PLP's scope: the system's
//! variables and constants, and the PLP's own parameters. Output and
//! non-observable parameters may be assigned inside the PLP; input and
//! execution parameters are read-only there.
//!
//! Beyond expressions: parameter declarations, required resources (declared,
//! sensible quantity), concurrent modules (declared PLP, not the PLP itself,
//! not both parallel and mutex, no parallel module with `complete_mutex`),
//! failure-mode names, probabilities and their sums ([`super::probability`]),
//! distributions and times ([`super::distribution`]), and the observation
//! target of observe PLPs (an output parameter of the PLP, or a variable, of
//! a type compatible with the ground truth).

use crate::hash::HashMap;

use super::probability::Outcome;
use super::{Ctx, declarations, distribution, names, probability};
use crate::decimal::Decimal;
use crate::diagnostic::{Code, ModelPath};
use crate::expr::typeck::{self, Scope, Symbol, Type, TypeEnv};
use crate::model::{
    ConcurrentModule, FailureMode, Given, Initially, ParameterKind, Plp, PlpBody, ResourceUse,
    Termination,
};

/// The scope of a PLP's expressions: its parameters over the system scope.
/// `all_writable` makes every parameter assignable (for invocation updates).
pub(crate) fn plp_scope<'s>(parent: &'s dyn Scope, p: &'s Plp, all_writable: bool) -> TypeEnv<'s> {
    let mut env = TypeEnv::child(parent);
    for param in &p.parameters {
        let writable = all_writable
            || matches!(
                param.kind,
                ParameterKind::Output | ParameterKind::NonObservable
            );
        env.add_parameter(param.name.as_str(), param.ty.clone(), writable);
    }
    env
}

/// Checks the PLP at index `index`.
pub(crate) fn check<'s>(ctx: &mut Ctx<'s>, index: usize, p: &'s Plp) {
    let base = ModelPath::plp(&p.name);
    names::check_name(ctx, &p.name, "PLP", &base);
    if ctx.plps.get(p.name.as_str()).is_some_and(|&i| i != index) {
        let first = ctx.plps.get(p.name.as_str()).copied().unwrap_or(0);
        ctx.error(
            Code::DuplicateName,
            base.clone(),
            format!(
                "the PLP `{}` is declared twice (PLPs {} and {})",
                p.name,
                first + 1,
                index + 1
            ),
            "rename or remove one of them; invocations resolve to the first",
        );
    }
    check_parameters(ctx, p, &base);
    let scope = plp_scope(ctx.scope, p, false);
    check_resources(ctx, p, &base);
    ctx.conditions(&p.preconditions, &scope, &base, "preconditions");
    ctx.conditions(
        &p.concurrency_conditions,
        &scope,
        &base,
        "concurrency_conditions",
    );
    check_modules(ctx, index, p, &base);
    ctx.effects(&p.side_effects, &scope, &base, "side_effects");
    for (i, m) in p.progress_measures.iter().enumerate() {
        let at = base.clone().field("progress_measures").index(i);
        ctx.condition(&m.condition, &scope, at.clone().field("condition"));
        distribution::check_frequency(
            ctx,
            m.frequency,
            "progress frequency",
            at.field("frequency"),
        );
    }
    if let Some(r) = &p.repeat {
        ctx.condition(r, &scope, || base.clone().field("repeat"));
    }
    match &p.body {
        PlpBody::Achieve(a) => {
            ctx.assignments(&a.goal, &scope, &base, "goal");
            check_outcomes(
                ctx,
                p,
                &scope,
                &a.success,
                &a.failure_modes,
                a.general_failure.as_ref(),
                &base,
            );
            runtimes(
                ctx,
                &scope,
                &a.runtime_success,
                a.runtime_failure.as_ref(),
                &base,
            );
            ctx.conditions(&a.success_termination, &scope, &base, "success_termination");
            ctx.conditions(&a.failure_termination, &scope, &base, "failure_termination");
        }
        PlpBody::Maintain(m) => {
            ctx.condition(&m.maintained, &scope, || base.clone().field("maintained"));
            if let Initially::After(d) = &m.initially {
                distribution::check_given(ctx, d, &scope, "time until true", || {
                    base.clone().field("initially")
                });
            }
            terminations(
                ctx,
                &scope,
                &m.success_termination,
                base.clone().field("success_termination"),
            );
            terminations(
                ctx,
                &scope,
                &m.failure_termination,
                base.clone().field("failure_termination"),
            );
            check_outcomes(
                ctx,
                p,
                &scope,
                &m.success,
                &m.failure_modes,
                m.general_failure.as_ref(),
                &base,
            );
            runtimes(
                ctx,
                &scope,
                &m.runtime_success,
                m.runtime_failure.as_ref(),
                &base,
            );
        }
        PlpBody::Observe(o) => {
            check_observation(ctx, p, &scope, o, &base);
            probability::check_given(
                ctx,
                &o.failure_to_observe,
                &scope,
                &"failure-to-observe",
                || base.clone().field("failure_to_observe"),
            );
            probability::check_given(ctx, &o.correct, &scope, &"correct-observation", || {
                base.clone().field("correct")
            });
            ctx.conditions(&o.failure_termination, &scope, &base, "failure_termination");
            runtimes(
                ctx,
                &scope,
                &o.runtime_success,
                o.runtime_failure.as_ref(),
                &base,
            );
        }
        PlpBody::Detect(d) => {
            ctx.condition(&d.condition, &scope, || base.clone().field("condition"));
            probability::check_given(ctx, &d.true_positive, &scope, &"true-positive", || {
                base.clone().field("true_positive")
            });
            if let Some(r) = d.false_positive_rate {
                distribution::check_rate(ctx, r, "false-positive rate", || {
                    base.clone().field("false_positive_rate")
                });
            }
            if let Some(t) = &d.detection_time {
                distribution::check_given(ctx, t, &scope, "detection time", || {
                    base.clone().field("detection_time")
                });
            }
            ctx.conditions(&d.failure_termination, &scope, &base, "failure_termination");
        }
    }
}

fn check_parameters(ctx: &mut Ctx<'_>, p: &Plp, base: &ModelPath) {
    let path = |i: usize| base.clone().field("parameters").index(i);
    names::check_unique(
        ctx,
        &format_args!("parameter of `{}`", p.name),
        p.parameters.iter().map(|q| q.name.as_str()),
        path,
    );
    for (i, q) in p.parameters.iter().enumerate() {
        let at = path(i);
        names::check_name(ctx, &q.name, "parameter", at.clone());
        if let Some(s) = ctx.scope.lookup(&q.name) {
            ctx.error(
                Code::DuplicateName,
                at.clone(),
                format!(
                    "the parameter `{}` of `{}` has the name of the {} `{}`",
                    q.name,
                    p.name,
                    s.describe(),
                    q.name
                ),
                "parameters share the expression namespace with variables and constants: rename the parameter",
            );
        }
        if declarations::check_type(ctx, &q.ty, &q.name, at.clone().field("type"))
            && let Some(d) = &q.default
        {
            declarations::check_initial(ctx, &q.ty, d, &q.name, at.field("default"));
        }
    }
}

fn check_resources(ctx: &mut Ctx<'_>, p: &Plp, base: &ModelPath) {
    for (i, r) in p.resources.iter().enumerate() {
        let at = base.clone().field("resources").index(i);
        let Some(&ri) = ctx.resources.get(r.resource.as_str()) else {
            let help = match crate::suggest::suggest(
                &r.resource,
                ctx.sys.resources.iter().map(|r| r.name.as_str()),
            ) {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!("declare a resource named `{}` in the system", r.resource),
            };
            ctx.error(
                Code::UnknownResource,
                at,
                format!(
                    "`{}` requires the unknown resource `{}`",
                    p.name, r.resource
                ),
                help,
            );
            continue;
        };
        if let ResourceUse::Quantity(q) = r.usage {
            let capacity = ctx.sys.resources[ri].capacity.unwrap_or(Decimal::ONE);
            if q <= Decimal::ZERO {
                ctx.error(
                    Code::InvalidResourceUse,
                    at.field("usage"),
                    format!("`{}` requires the quantity {q} of `{}`", p.name, r.resource),
                    "a required quantity is positive; remove the requirement if none is needed",
                );
            } else if capacity > Decimal::ZERO && q > capacity {
                ctx.error(
                    Code::InvalidResourceUse,
                    at.field("usage"),
                    format!(
                        "`{}` requires {q} of `{}`, which has capacity {capacity}",
                        p.name, r.resource
                    ),
                    "the PLP could never start: lower the quantity or raise the resource's capacity",
                );
            }
        }
    }
}

fn check_modules<'s>(ctx: &mut Ctx<'s>, index: usize, p: &'s Plp, base: &ModelPath) {
    let mut seen: HashMap<&'s str, bool> = HashMap::default();
    for (i, m) in p.concurrent_modules.iter().enumerate() {
        let at = base.clone().field("concurrent_modules").index(i);
        let other = m.plp();
        let parallel = matches!(m, ConcurrentModule::Parallel(_));
        let relation = if parallel { "parallel" } else { "mutex" };
        match ctx.plps.get(other) {
            None => {
                ctx.unknown_plps.entry(other).or_default().push(at);
                continue;
            }
            Some(&j) if j == index || other == p.name => {
                ctx.error(
                    Code::InvalidConcurrentModule,
                    at,
                    format!(
                        "`{}` names itself as a {relation} concurrent module",
                        p.name
                    ),
                    "a PLP cannot run alongside (or exclude) itself: remove this module",
                );
                continue;
            }
            Some(_) => {}
        }
        if let Some(&was_parallel) = seen.get(other) {
            if was_parallel != parallel {
                ctx.error(
                    Code::InvalidConcurrentModule,
                    at,
                    format!(
                        "`{}` requires `{other}` both in parallel and in mutex",
                        p.name
                    ),
                    "a module must either run alongside (parallel) or not (mutex): keep one",
                );
            }
            continue;
        }
        seen.insert(other, parallel);
        if parallel && p.complete_mutex {
            ctx.error(
                Code::InvalidConcurrentModule,
                at,
                format!(
                    "`{}` is a complete mutex but requires `{other}` to run in parallel",
                    p.name
                ),
                "a complete mutex excludes every other PLP: drop `complete_mutex` or the parallel module",
            );
        }
    }
}

fn check_outcomes(
    ctx: &mut Ctx<'_>,
    p: &Plp,
    scope: &dyn Scope,
    success: &Given<Decimal>,
    modes: &[FailureMode],
    general: Option<&Given<Decimal>>,
    base: &ModelPath,
) {
    let mut ok = probability::check_given(ctx, success, scope, &Outcome::Success, || {
        base.clone().field("success")
    });
    let path = |i: usize| base.clone().field("failure_modes").index(i);
    names::check_unique(
        ctx,
        &format_args!("failure mode of `{}`", p.name),
        modes.iter().map(|m| m.name.as_str()),
        |i| path(i).field("name"),
    );
    for (i, m) in modes.iter().enumerate() {
        names::check_name(ctx, &m.name, "failure mode", || path(i).field("name"));
        if crate::model::is_reserved_failure_name(&m.name) {
            ctx.error(
                Code::InvalidName,
                || path(i).field("name"),
                format!(
                    "`{}` cannot name a failure mode of `{}`: it names another way a run fails",
                    m.name, p.name
                ),
                format!(
                    "rename the mode (e.g. `{}_failure`); queries and failure edges use `{}` for the PLP's own failure",
                    m.name, m.name
                ),
            );
        }
        ok &= probability::check_given(
            ctx,
            &m.probability,
            scope,
            &Outcome::FailureMode(&m.name),
            || path(i).field("probability"),
        );
        ctx.assignments(&m.effects, scope, &|| path(i), "effects");
    }
    if let Some(g) = general {
        ok &= probability::check_given(ctx, g, scope, &Outcome::General, || {
            base.clone().field("general_failure")
        });
    }
    if !ok {
        return;
    }
    let mut parts = vec![probability::Part {
        name: Outcome::Success,
        given: success,
    }];
    parts.extend(modes.iter().map(|m| probability::Part {
        name: Outcome::FailureMode(&m.name),
        given: &m.probability,
    }));
    probability::check_outcomes(ctx, &p.name, &parts, general, || {
        base.clone().field("success")
    });
}

fn runtimes(
    ctx: &mut Ctx<'_>,
    scope: &dyn Scope,
    success: &Given<crate::model::Distribution>,
    failure: Option<&Given<crate::model::Distribution>>,
    base: &ModelPath,
) {
    distribution::check_given(ctx, success, scope, "success runtime", || {
        base.clone().field("runtime_success")
    });
    if let Some(f) = failure {
        distribution::check_given(ctx, f, scope, "failure runtime", || {
            base.clone().field("runtime_failure")
        });
    }
}

fn terminations(ctx: &mut Ctx<'_>, scope: &dyn Scope, ts: &[Termination], path: ModelPath) {
    for (i, t) in ts.iter().enumerate() {
        let at = path.clone().index(i);
        match t {
            Termination::When(c) => {
                ctx.condition(c, scope, at);
            }
            Termination::After(d) => distribution::check_duration(ctx, *d, "time-out", at),
        }
    }
}

fn check_observation(
    ctx: &mut Ctx<'_>,
    p: &Plp,
    scope: &dyn Scope,
    o: &crate::model::Observe,
    base: &ModelPath,
) {
    let at = base.clone().field("output");
    let target_ty = match p.parameter(&o.output) {
        Some(q) if q.kind == ParameterKind::Output => Some(Type::of_var_type(&q.ty)),
        Some(q) => {
            let kind = match q.kind {
                ParameterKind::Input => "an input",
                ParameterKind::Execution => "an execution",
                ParameterKind::NonObservable => "a non-observable",
                ParameterKind::Output => "an output",
            };
            ctx.error(
                Code::InvalidObservation,
                at,
                format!(
                    "`{}` observes into `{}`, which is {kind} parameter",
                    p.name, o.output
                ),
                format!(
                    "declare `{}` as an output parameter, or observe into a variable",
                    o.output
                ),
            );
            None
        }
        None => match ctx.scope.lookup(&o.output) {
            Some(Symbol::Variable(ty)) => Some(Type::of_var_type(&ty)),
            other => {
                let what = match other {
                    Some(s) => format!("is a {}", s.describe()),
                    None => "is neither an output parameter nor a variable".to_string(),
                };
                let outputs = p
                    .parameters
                    .iter()
                    .filter(|q| q.kind == ParameterKind::Output)
                    .map(|q| q.name.as_str());
                let variables = ctx.sys.variables.iter().map(|v| v.name.as_str());
                let help = match crate::suggest::suggest(&o.output, outputs.chain(variables)) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => format!(
                        "declare an output parameter `{}` in `{}`, or observe into a variable",
                        o.output, p.name
                    ),
                };
                ctx.error(
                    Code::InvalidObservation,
                    at,
                    format!(
                        "the observation target `{}` of `{}` {what}",
                        o.output, p.name
                    ),
                    help,
                );
                None
            }
        },
    };
    if let Some(truth) = &o.ground_truth {
        let path = base.clone().field("ground_truth");
        match typeck::infer_type(truth, scope) {
            Err(ds) => {
                ctx.expr_result(Err(ds), &path);
            }
            Ok(t) => {
                if let Some(target) = target_ty
                    && !t.fits(target)
                {
                    ctx.error(
                        Code::TypeMismatch,
                        path,
                        format!(
                            "the ground truth `{truth}` of `{}` is {t}, but its output `{}` is {target}",
                            p.name, o.output
                        ),
                        "observe a value of the output's type",
                    );
                }
            }
        }
    }
}
