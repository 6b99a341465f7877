//! Detect PLPs: `detection_goal` (one condition), `success_prob_given_condition`
//! (the true-positive probability, possibly conditional; empty means 1) and
//! `failure_termination_condition` (all conditions kept; it may be empty).
//!
//! The original never loaded the detection goal (its loader code was
//! commented out), so its detect PLPs waited for an unset `empty-goal()`
//! variable; here it becomes [`Detect::condition`]. The schema has no
//! false-positive element, so [`Detect::false_positive_rate`] stays `None`.

use plp_core::Decimal;
use plp_core::model::{Detect, Given};

use super::PlpReader;
use crate::probability::Reported;
use crate::schema::{Occurs, Slot, slot};
use crate::xml::Element;

pub(super) const SLOTS: &[Slot] = &[
    slot("detection_goal", 9, Occurs::Required),
    slot("success_prob_given_condition", 10, Occurs::Required),
    slot("failure_termination_condition", 11, Occurs::Optional),
];

pub(super) fn read(r: &mut PlpReader, root: &Element) -> Result<Detect, Reported> {
    let condition = r.one_condition(root, "detection_goal");
    let true_positive = r.probability(root, "success_prob_given_condition");
    let failure_termination = r.conditions(root, "failure_termination_condition");
    Ok(Detect {
        condition: condition.ok_or(Reported)?,
        true_positive: true_positive?.unwrap_or(Given::Always(Decimal::ONE)),
        false_positive_rate: None,
        detection_time: None,
        failure_termination,
    })
}
