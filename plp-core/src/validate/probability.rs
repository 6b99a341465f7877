//! Probabilities: each in [0, 1], and each choice summing to 1.
//!
//! Sums are computed exactly with [`Decimal`]s; the tolerance of
//! [`tolerance`] (1e-9) still applies, for inputs that
//! were given as `f64` and converted.
//!
//! **Achieve and maintain outcomes.** success + Σ failure modes (+ the general
//! failure when it is given) must be at most 1; when the general failure is
//! given explicitly, the total must be exactly 1. Without it, the remainder
//! is the general failure, and no diagnostic is given. When probabilities are
//! conditional (`Given::Cases`), the rule is applied per combination that can
//! be determined statically:
//!
//! 1. every conditional part has the *same* list of conditions (the usual
//!    case: failure modes written against the success cases): the sum is
//!    checked per case, each unconditional part (`Given::Always`) contributing
//!    its value to every case;
//! 2. the conditional parts have different conditions: which cases hold
//!    together is not known statically. With the per-part minima and maxima
//!    over the cases, it is an error when even the smallest combination
//!    exceeds 1, and a warning when the largest one does (it is reached if
//!    those conditions can hold together). With an explicit general failure it
//!    is an error when no combination can sum to 1 (the smallest exceeds 1, or
//!    the largest stays below it).
//!
//! A part with a probability outside [0, 1] is reported as such, and its
//! choice's sum is then not checked (no cascade).
//!
//! **Probabilistic nodes.** Each branch in [0, 1], and the branches sum to
//! exactly 1 within the tolerance: there is no remainder.

use super::{At, Ctx, tolerance};
use crate::decimal::Decimal;
use crate::diagnostic::{Code, ModelPath};
use crate::expr::Expr;
use crate::expr::typeck::Scope;
use crate::model::Given;

/// What an outcome probability belongs to, as messages name it
/// (`success`, ``failure mode `collision` ``, `general failure`): made
/// into text only when a message is.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Outcome<'a> {
    Success,
    FailureMode(&'a str),
    General,
}

impl std::fmt::Display for Outcome<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Outcome::Success => f.write_str("success"),
            Outcome::FailureMode(m) => write!(f, "failure mode `{m}`"),
            Outcome::General => f.write_str("general failure"),
        }
    }
}

/// Checks one probability; `true` when it lies in [0, 1].
pub(crate) fn check_one(
    ctx: &mut Ctx<'_>,
    p: Decimal,
    what: &dyn std::fmt::Display,
    path: impl At,
) -> bool {
    if p < Decimal::ZERO || p > Decimal::ONE {
        ctx.error(
            Code::ProbabilityOutOfRange,
            path,
            format!(
                "the {what} probability {p} is {}",
                if p < Decimal::ZERO {
                    "negative"
                } else {
                    "above 1"
                }
            ),
            "a probability lies in [0, 1]",
        );
        return false;
    }
    true
}

/// Checks every value of a possibly conditional probability, and the
/// conditions of its cases (at `path[k].when`); `true` when every value lies
/// in [0, 1].
pub(crate) fn check_given(
    ctx: &mut Ctx<'_>,
    given: &Given<Decimal>,
    scope: &dyn Scope,
    what: &dyn std::fmt::Display,
    path: impl At,
) -> bool {
    match given {
        Given::Always(p) => check_one(ctx, *p, what, path),
        Given::Cases(cases) => {
            let mut ok = true;
            for (k, c) in cases.iter().enumerate() {
                ctx.condition(&c.when, scope, || path.path().index(k).field("when"));
                ok &= check_one(ctx, c.then, what, || path.path().index(k).field("then"));
            }
            ok
        }
    }
}

/// One part of an outcome choice: its name in messages and its probability.
pub(crate) struct Part<'a> {
    pub name: Outcome<'a>,
    pub given: &'a Given<Decimal>,
}

fn sum(values: impl IntoIterator<Item = Decimal>) -> Decimal {
    values
        .into_iter()
        .fold(Decimal::ZERO, |a, b| a.checked_add(b).unwrap_or(a + b))
}

fn breakdown(terms: &[(Outcome<'_>, Decimal)], total: Decimal) -> String {
    let parts: Vec<String> = terms.iter().map(|(n, v)| format!("{n} {v}")).collect();
    format!("{} = {total}", parts.join(" + "))
}

/// Checks the sum of an achieve/maintain outcome choice (see the module
/// docs). `parts` are the success and failure modes; `general` the general
/// failure when given explicitly.
pub(crate) fn check_outcomes(
    ctx: &mut Ctx<'_>,
    plp: &str,
    parts: &[Part<'_>],
    general: Option<&Given<Decimal>>,
    path: impl At,
) {
    let mut all: Vec<(Outcome<'_>, &Given<Decimal>)> =
        parts.iter().map(|p| (p.name, p.given)).collect();
    if let Some(g) = general {
        all.push((Outcome::General, g));
    }
    let explicit = general.is_some();
    let tol = tolerance();
    let over = |t: Decimal| t > Decimal::ONE + tol;
    let off_one = |t: Decimal| (t - Decimal::ONE).abs() > tol;
    let conds: Vec<Vec<&Expr>> = all
        .iter()
        .filter_map(|(_, g)| match g {
            Given::Cases(cs) => Some(cs.iter().map(|c| &c.when).collect()),
            Given::Always(_) => None,
        })
        .collect();
    let rule = if explicit {
        "with an explicit general failure, success + failure modes + general failure must be exactly 1"
    } else {
        "success + failure modes may not exceed 1 (the remainder is the general failure)"
    };

    let same_conditions = conds.windows(2).all(|w| w[0] == w[1]);
    if conds.is_empty() || same_conditions {
        let cases = conds.first().map_or(1, Vec::len);
        for k in 0..cases {
            let terms: Vec<(Outcome<'_>, Decimal)> = all
                .iter()
                .map(|(n, g)| {
                    let v = match g {
                        Given::Always(v) => *v,
                        Given::Cases(cs) => cs.get(k).map_or(Decimal::ZERO, |c| c.then),
                    };
                    (*n, v)
                })
                .collect();
            let total = sum(terms.iter().map(|(_, v)| *v));
            let bad = if explicit {
                off_one(total)
            } else {
                over(total)
            };
            if !bad {
                continue;
            }
            let (when, at) = match conds.first().and_then(|c| c.get(k)) {
                Some(cond) => (format!(" when `{cond}`"), path.path().index(k)),
                None => (String::new(), path.path()),
            };
            ctx.error(
                Code::ProbabilitySum,
                at,
                format!(
                    "the outcome probabilities of `{plp}`{when} sum to {total}, {}",
                    if over(total) { "more than 1" } else { "not 1" }
                ),
                format!("{}; {rule}", breakdown(&terms, total)),
            );
        }
        return;
    }

    // Different conditions: bound the sum over all combinations.
    let extreme = |pick_max: bool| -> Vec<(Outcome<'_>, Decimal)> {
        all.iter()
            .map(|(n, g)| {
                let vs = g.values().copied();
                let v = if pick_max { vs.max() } else { vs.min() };
                (*n, v.unwrap_or(Decimal::ZERO))
            })
            .collect()
    };
    let lo_terms = extreme(false);
    let hi_terms = extreme(true);
    let lo = sum(lo_terms.iter().map(|(_, v)| *v));
    let hi = sum(hi_terms.iter().map(|(_, v)| *v));
    if over(lo) {
        ctx.error(
            Code::ProbabilitySum,
            path,
            format!(
                "the outcome probabilities of `{plp}` sum to more than 1 whatever conditions hold (at least {lo})"
            ),
            format!("smallest combination: {}; {rule}", breakdown(&lo_terms, lo)),
        );
    } else if explicit && hi < Decimal::ONE - tol {
        ctx.error(
            Code::ProbabilitySum,
            path,
            format!(
                "the outcome probabilities of `{plp}` sum to less than 1 whatever conditions hold (at most {hi})"
            ),
            format!("largest combination: {}; {rule}", breakdown(&hi_terms, hi)),
        );
    } else if !explicit && over(hi) {
        ctx.warning(
            Code::ProbabilitySum,
            path,
            format!(
                "the outcome probabilities of `{plp}` may sum to {hi}, more than 1, if the conditions of their largest cases can hold together"
            ),
            format!(
                "largest combination: {}; write the failure modes against the same conditions as the success probability, so that the sum can be checked per case",
                breakdown(&hi_terms, hi)
            ),
        );
    }
}

/// Checks the branch probabilities of a probabilistic node: each in [0, 1]
/// (at `path[i].probability`), summing to exactly 1.
pub(crate) fn check_branches(ctx: &mut Ctx<'_>, node: &str, probs: &[Decimal], path: ModelPath) {
    let mut ok = true;
    for (i, p) in probs.iter().enumerate() {
        ok &= check_one(
            ctx,
            *p,
            &"branch",
            path.clone().index(i).field("probability"),
        );
    }
    if !ok || probs.is_empty() {
        return;
    }
    let total = sum(probs.iter().copied());
    if (total - Decimal::ONE).abs() > tolerance() {
        let terms: Vec<String> = probs.iter().map(ToString::to_string).collect();
        ctx.error(
            Code::ProbabilitySum,
            path,
            format!("the branch probabilities of node `{node}` sum to {total}, not 1"),
            format!(
                "{} = {total}; a probabilistic node has no remainder: make its branches sum to 1",
                terms.join(" + ")
            ),
        );
    }
}
