//! Achieve PLPs: the kind-specific tail after the common prefix.
//!
//! In schema order: `achievement_goal` (one condition, read as assignments),
//! optional `success_termination_condition`, `success_probability`,
//! `runtime_given_success`, `failure_modes` or `general_failure_probability`,
//! optional `failure_termination_condition`, `runtime_given_failure`.
//!
//! Fixes of the original tool: every termination condition is kept (it kept
//! only the first); `general_failure_probability` becomes
//! [`Achieve::general_failure`] (it was ignored); an empty
//! `runtime_given_failure` means "same as success" instead of a sink.

use plp_core::diagnostic::Code;
use plp_core::model::Achieve;

use super::{PlpReader, implied_success};
use crate::assignment;
use crate::condition;
use crate::distribution::DistField;
use crate::probability::{self, Reported};
use crate::schema::{self, Occurs, Slot, slot};
use crate::xml::Element;

pub(super) const SLOTS: &[Slot] = &[
    slot("achievement_goal", 9, Occurs::Required),
    slot("success_termination_condition", 10, Occurs::Optional),
    slot("success_probability", 11, Occurs::Required),
    slot("runtime_given_success", 12, Occurs::Required),
    slot("failure_modes", 13, Occurs::Optional),
    slot("general_failure_probability", 13, Occurs::Optional),
    slot("failure_termination_condition", 14, Occurs::Optional),
    slot("runtime_given_failure", 15, Occurs::Optional),
];

pub(super) fn read(r: &mut PlpReader, root: &Element) -> Result<Achieve, Reported> {
    let goal = match root.child("achievement_goal") {
        Some(el) => {
            schema::check_allowed(&mut r.d.cx, el, condition::CONDITION_KINDS);
            condition::the_condition(&mut r.d, el)
                .and_then(|c| assignment::assignments(&mut r.d, c, "achievement goal"))
        }
        None => None,
    };
    let success_termination = r.conditions(root, "success_termination_condition");
    let failure_termination = r.conditions(root, "failure_termination_condition");
    let success = r.probability(root, "success_probability");
    let runtime_success =
        r.required_runtime(root, "runtime_given_success", DistField::RuntimeSuccess);
    let failure_modes = match root.child("failure_modes") {
        Some(el) => probability::failure_modes(&mut r.d, el),
        None => Ok(Vec::new()),
    };
    let general_failure = r.probability(root, "general_failure_probability");
    exclusive_failures(r, root);
    let runtime_failure = r.runtime(root, "runtime_given_failure", DistField::RuntimeFailure);
    let (goal, success, runtime_success, failure_modes, general_failure, runtime_failure) = (
        goal.ok_or(Reported)?,
        success?,
        runtime_success?,
        failure_modes?,
        general_failure?,
        runtime_failure?,
    );
    let success = match success {
        Some(s) => s,
        None => implied(r, root, &failure_modes, general_failure.as_ref())?,
    };
    Ok(Achieve {
        goal,
        success,
        failure_modes,
        general_failure,
        runtime_success,
        runtime_failure: runtime_failure.filter(|g| g.values().next().is_some()),
        success_termination,
        failure_termination,
    })
}

/// Reports `failure_modes` and `general_failure_probability` together (a schema choice).
pub(super) fn exclusive_failures(r: &mut PlpReader, root: &Element) {
    if let (Some(_), Some(g)) = (
        root.child("failure_modes"),
        root.child("general_failure_probability"),
    ) {
        r.d.cx.error(
            Code::DuplicateElement,
            g,
            "`<failure_modes>` and `<general_failure_probability>` are alternatives",
            "keep one of them: either named failure modes, or one general failure probability",
        );
    }
}

/// The success probability implied by an empty `success_probability`.
pub(super) fn implied(
    r: &mut PlpReader,
    root: &Element,
    modes: &[plp_core::model::FailureMode],
    general: Option<&plp_core::model::Given<plp_core::Decimal>>,
) -> Result<plp_core::model::Given<plp_core::Decimal>, Reported> {
    match implied_success(modes, general) {
        Some(s) => Ok(s),
        None => {
            if let Some(el) = root.child("success_probability") {
                r.d.cx.error(
                    Code::MissingElement,
                    el,
                    "`<success_probability>` is empty, but the failure probabilities depend on conditions",
                    "give the success probability explicitly (one `<probability>` or `<conditional_probability>` entries)",
                );
            }
            Err(Reported)
        }
    }
}
