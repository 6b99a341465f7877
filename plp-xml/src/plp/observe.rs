//! Observe PLPs: a goal, then probabilities and runtimes.
//!
//! Two forms, in schema order:
//! - parameter goal: `observation_goal_parameter` (one `param`), then
//!   `failure_to_observe_probability`, optional `failure_termination_condition`,
//!   `correct_param_observation_probability`. The output is the parameter's
//!   system variable `_<plp>_<param>`; there is no ground truth (the observed
//!   value is a free choice over the output's type, as in the original).
//! - condition goal (the original threw on it): `observation_goal_condition`
//!   (one condition, attribute `result_parameter_name`), then
//!   `failure_to_observe_probability`, optional `failure_termination_condition`,
//!   `correct_condition_observation_probability`. The output is the result
//!   parameter's system variable (a boolean), the ground truth the condition.
//!
//! Both end with `runtime_given_success` and `runtime_given_failure`. An empty
//! failure-to-observe probability means 0, an empty correctness probability 1.
//! The correctness probability becomes [`Observe::correct`] (the original
//! ignored it: its observations were always correct). A correctness given as
//! a `confidence_interval` is an error ([`Code::ConfidenceInterval`]): the
//! model's observation is right or wrong, it has no notion of an interval
//! around a continuous value.

use plp_core::Decimal;
use plp_core::diagnostic::Code;
use plp_core::model::{Given, Observe, ParameterKind};

use super::{ParamDecl, PlpReader};
use crate::condition;
use crate::distribution::DistField;
use crate::effect;
use crate::names;
use crate::probability::{self, Reported};
use crate::schema::{self, Occurs, Slot, slot};
use crate::xml::Element;

pub(super) const SLOTS: &[Slot] = &[
    slot("observation_goal_condition", 9, Occurs::Optional),
    slot("observation_goal_parameter", 9, Occurs::Optional),
    slot("failure_to_observe_probability", 10, Occurs::Required),
    slot("failure_termination_condition", 11, Occurs::Optional),
    slot(
        "correct_condition_observation_probability",
        12,
        Occurs::Optional,
    ),
    slot(
        "correct_param_observation_probability",
        12,
        Occurs::Optional,
    ),
    slot("runtime_given_success", 13, Occurs::Required),
    slot("runtime_given_failure", 14, Occurs::Optional),
];

pub(super) fn read(r: &mut PlpReader, root: &Element) -> Result<Observe, Reported> {
    let goal = match (
        root.child("observation_goal_parameter"),
        root.child("observation_goal_condition"),
    ) {
        (Some(p), None) => parameter_goal(r, p),
        (None, Some(c)) => condition_goal(r, c),
        (Some(_), Some(c)) => {
            r.d.cx.error(
                Code::DuplicateElement,
                c,
                "an observe PLP has both a parameter goal and a condition goal",
                "keep `<observation_goal_parameter>` or `<observation_goal_condition>`",
            );
            None
        }
        (None, None) => {
            r.d.cx.error(
                Code::MissingElement,
                root,
                "the observe PLP has no `<observation_goal_parameter>` or `<observation_goal_condition>`",
                "say what is observed: a parameter, or a condition with a result parameter",
            );
            None
        }
    };
    let failure_to_observe = r.probability(root, "failure_to_observe_probability");
    let failure_termination = r.conditions(root, "failure_termination_condition");
    let correct = correct(r, root);
    let runtime_success =
        r.required_runtime(root, "runtime_given_success", DistField::RuntimeSuccess);
    let runtime_failure = r.runtime(root, "runtime_given_failure", DistField::RuntimeFailure);
    let (output, ground_truth) = goal.ok_or(Reported)?;
    Ok(Observe {
        output,
        ground_truth,
        failure_to_observe: failure_to_observe?.unwrap_or(Given::Always(Decimal::ZERO)),
        correct: correct?,
        failure_termination,
        runtime_success: runtime_success?,
        runtime_failure: runtime_failure?,
    })
}

fn parameter_goal(
    r: &mut PlpReader,
    el: &Element,
) -> Option<(String, Option<plp_core::expr::Expr>)> {
    schema::check_sequence(&mut r.d.cx, el, &[slot("param", 0, Occurs::Required)]);
    let p = el.child("param")?;
    let output = effect::param_target(&mut r.d, p)?;
    match r.param_by_variable(&output) {
        Some(ParamDecl {
            kind: ParameterKind::Output,
            ..
        }) => {}
        Some(decl) => {
            let local = decl.local.clone();
            r.d.cx.warn(
                Code::InvalidObservation,
                p,
                format!("the observed parameter `{local}` is not listed in `<output_parameters>`"),
                "the original tool required observed parameters to be output parameters; move it there",
            );
        }
        None => {
            let written = p.attr("name").unwrap_or("").to_string();
            let locals: Vec<&str> = r.params.iter().map(|q| q.local.as_str()).collect();
            r.d.cx.error(
                Code::InvalidObservation,
                p,
                format!("the observed `{written}` is not a parameter of this PLP"),
                plp_core::suggest::hint(&written, locals, "declare it in `<output_parameters>`"),
            );
            return None;
        }
    }
    Some((output, None))
}

fn condition_goal(
    r: &mut PlpReader,
    el: &Element,
) -> Option<(String, Option<plp_core::expr::Expr>)> {
    schema::check_allowed(&mut r.d.cx, el, condition::CONDITION_KINDS);
    let result =
        r.d.cx
            .required_attr(el, "result_parameter_name")
            .map(|s| s.trim().to_string());
    let truth =
        condition::the_condition(&mut r.d, el).and_then(|c| condition::condition(&mut r.d, c));
    let result = result?;
    if !names::is_identifier(&result) {
        r.d.cx.error_at(
            Code::InvalidName,
            crate::context::Ctx::attr_pos(el, "result_parameter_name"),
            el.name,
            format!("the result parameter `{result}` is not an identifier"),
            "use letters, digits and `_`, starting with a letter",
        );
        return None;
    }
    let plp = r.d.scope.plp.clone().unwrap_or_default();
    let output = match r.params.iter().find(|p| p.local == result) {
        Some(p) => p.variable.clone(),
        None => {
            // The result parameter need not be declared: it is an output of the PLP.
            let variable = names::mangle_param(&plp, &result);
            r.d.scope.params.insert(result.clone(), variable.clone());
            r.params.push(ParamDecl {
                local: result.clone(),
                variable: variable.clone(),
                kind: ParameterKind::Output,
                decl: Some(super::VarDecl {
                    name: result.clone(),
                    ty: Some(super::DeclType::Boolean),
                    range: None,
                    values: Vec::new(),
                    pos: el.pos,
                }),
                pos: el.pos,
            });
            variable
        }
    };
    Some((output, Some(truth?)))
}

fn correct(r: &mut PlpReader, root: &Element) -> Result<Given<Decimal>, Reported> {
    let one = || Given::Always(Decimal::ONE);
    if let Some(el) = root.child("correct_condition_observation_probability") {
        return Ok(probability::probability_group(&mut r.d, el)?.unwrap_or_else(one));
    }
    let Some(el) = root.child("correct_param_observation_probability") else {
        r.d.cx.error(
            Code::MissingElement,
            root,
            "the observe PLP has no `<correct_param_observation_probability>` (or `<correct_condition_observation_probability>`)",
            "add it with `<probability_given_observed_value><probability value=\"1\"/></probability_given_observed_value>` for perfect observations",
        );
        return Err(Reported);
    };
    schema::check_allowed(
        &mut r.d.cx,
        el,
        &[
            "probability_given_observed_value",
            "confidence_interval",
            "confidence_level",
        ],
    );
    if let Some(ci) = el.child("confidence_interval") {
        r.d.cx.error(
            Code::ConfidenceInterval,
            ci,
            "an observation correctness given as a confidence interval cannot be represented",
            "give `<probability_given_observed_value>` with the probability that the observed value is right",
        );
        return Err(Reported);
    }
    match el.child("probability_given_observed_value") {
        Some(p) => Ok(probability::probability_group(&mut r.d, p)?.unwrap_or_else(one)),
        None => {
            r.d.cx.error(
                Code::MissingElement,
                el,
                "`<correct_param_observation_probability>` is empty",
                "add `<probability_given_observed_value>` with a probability",
            );
            Err(Reported)
        }
    }
}
