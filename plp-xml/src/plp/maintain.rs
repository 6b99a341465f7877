//! Maintain PLPs: the kind-specific tail after the common prefix.
//!
//! In schema order: `maintained_condition` (one condition, then
//! `initially_true`, or `initially_false` followed by `time_until_true`),
//! `success_termination_condition` (conditions or `time_exception@value`),
//! `failure_termination_conditions` (the same), `success_probability`,
//! `runtime_given_success`, `failure_modes` or `general_failure_probability`,
//! `runtime_given_failure`.
//!
//! The maintained condition is kept as a condition ([`Maintain::maintained`]);
//! since the PLP makes it true when it starts, it must also read as
//! assignments (see [`crate::assignment`]), which is checked here.
//! `time_exception` (ignored by the original) becomes [`Termination::After`].
//! `initially_false` without `time_until_true` (a crash in the original) is
//! an error.

use plp_core::diagnostic::Code;
use plp_core::model::{Initially, Maintain, Termination};

use super::PlpReader;
use super::achieve::{exclusive_failures, implied};
use crate::assignment;
use crate::condition;
use crate::distribution::DistField;
use crate::probability::{self, Reported};
use crate::schema::{self, Occurs, Slot, slot};
use crate::xml::Element;

pub(super) const SLOTS: &[Slot] = &[
    slot("maintained_condition", 9, Occurs::Required),
    slot("success_termination_condition", 10, Occurs::Optional),
    slot("failure_termination_conditions", 11, Occurs::Optional),
    slot("success_probability", 12, Occurs::Required),
    slot("runtime_given_success", 13, Occurs::Required),
    slot("failure_modes", 14, Occurs::Optional),
    slot("general_failure_probability", 14, Occurs::Optional),
    slot("runtime_given_failure", 15, Occurs::Optional),
];

pub(super) fn read(r: &mut PlpReader, root: &Element) -> Result<Maintain, Reported> {
    let (maintained, initially) = match root.child("maintained_condition") {
        Some(el) => maintained(r, el),
        None => (None, None),
    };
    let success_termination = terminations(r, root, "success_termination_condition");
    let failure_termination = terminations(r, root, "failure_termination_conditions");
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
    let (maintained, initially) = (maintained.ok_or(Reported)?, initially.ok_or(Reported)?);
    let (success, runtime_success, failure_modes, general_failure, runtime_failure) = (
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
    Ok(Maintain {
        maintained,
        initially,
        success_termination: success_termination?,
        failure_termination: failure_termination?,
        success,
        failure_modes,
        general_failure,
        runtime_success,
        runtime_failure,
    })
}

fn maintained(
    r: &mut PlpReader,
    el: &Element,
) -> (Option<plp_core::expr::Expr>, Option<Initially>) {
    let mut allowed = vec!["initially_true", "initially_false", "time_until_true"];
    allowed.extend_from_slice(condition::CONDITION_KINDS);
    schema::check_allowed(&mut r.d.cx, el, &allowed);
    let cond = condition::the_condition(&mut r.d, el).and_then(|c| {
        let e = condition::condition(&mut r.d, c)?;
        assignment::assignments(&mut r.d, c, "maintained condition")?;
        Some(e)
    });
    let initially = match (el.child("initially_true"), el.child("initially_false")) {
        (Some(t), None) => {
            schema::check_empty(&mut r.d.cx, t);
            if let Some(tt) = el.child("time_until_true") {
                r.d.cx.error(
                    Code::DuplicateElement,
                    tt,
                    "`<time_until_true>` follows `<initially_false/>` only",
                    "remove it, or write `<initially_false/>` instead of `<initially_true/>`",
                );
                None
            } else {
                Some(Initially::True)
            }
        }
        (None, Some(f)) => {
            schema::check_empty(&mut r.d.cx, f);
            match el.child("time_until_true") {
                Some(tt) => match crate::distribution::runtimes(
                    &mut r.d,
                    tt,
                    DistField::TimeUntilTrue,
                    &mut r.pending,
                ) {
                    Ok(Some(g)) if g.values().next().is_some() => Some(Initially::After(g)),
                    Ok(_) => {
                        r.d.cx.error(
                            Code::MissingElement,
                            tt,
                            "`<time_until_true>` holds no distribution",
                            "add `<distribution>` with the delay until the condition holds",
                        );
                        None
                    }
                    Err(Reported) => None,
                },
                None => {
                    r.d.cx.error(
                        Code::MissingElement,
                        f,
                        "`<initially_false/>` is not followed by `<time_until_true>`",
                        "add `<time_until_true>` with the delay until the condition holds, or write `<initially_true/>`",
                    );
                    None
                }
            }
        }
        (Some(_), Some(f)) => {
            r.d.cx.error(
                Code::DuplicateElement,
                f,
                "`<initially_true/>` and `<initially_false/>` are alternatives",
                "keep one of them",
            );
            None
        }
        (None, None) => {
            r.d.cx.error(
                Code::MissingElement,
                el,
                "`<maintained_condition>` lacks `<initially_true/>` or `<initially_false/>`",
                "write the condition, then `<initially_true/>` (or `<initially_false/>` and `<time_until_true>`)",
            );
            None
        }
    };
    (cond, initially)
}

fn terminations(
    r: &mut PlpReader,
    root: &Element,
    name: &str,
) -> Result<Vec<Termination>, Reported> {
    let Some(el) = root.child(name) else {
        return Ok(Vec::new());
    };
    let mark = r.d.cx.mark();
    let mut allowed = vec!["time_exception"];
    allowed.extend_from_slice(condition::CONDITION_KINDS);
    schema::check_allowed(&mut r.d.cx, el, &allowed);
    let mut out = Vec::new();
    for c in el.children {
        if c.name == "time_exception" {
            schema::check_empty(&mut r.d.cx, c);
            if r.d.cx.required_attr(c, "value").is_some()
                && let Some(t) = r.d.decimal_attr(c, "value")
            {
                out.push(Termination::After(t));
            }
        } else if condition::is_condition(c)
            && let Some(e) = condition::condition(&mut r.d, c)
        {
            out.push(Termination::When(e));
        }
    }
    if r.d.cx.errors_since(mark) {
        Err(Reported)
    } else {
        Ok(out)
    }
}
