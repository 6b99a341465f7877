//! Probabilities and failure modes.
//!
//! A probability group (`success_probability`, `general_failure_probability`,
//! `failure_to_observe_probability`, `correct_*_probability`,
//! `success_prob_given_condition`) holds either one `probability@value` —
//! [`Given::Always`] — or any number of `conditional_probability` (a condition
//! and a probability) — [`Given::Cases`], in document order. Values are read
//! as exact decimals (never through `f64`) and must lie in [0, 1].
//!
//! Failure modes have no names in the XML; the `j`-th (from 0) is named
//! `failure_<j>`, as the original tool named its locations. A failure mode's
//! condition describes what holds after the failure: when it can be read as
//! assignments (see [`crate::assignment`]) it becomes the mode's effects,
//! otherwise it is kept in the mode's doc with a warning; a `description`
//! (on which the original crashed) becomes the doc. Failure modes with an
//! unconditional probability are kept next to conditional success
//! probabilities (the original dropped them).

use plp_core::Decimal;
use plp_core::diagnostic::Code;
use plp_core::model::{Case, FailureMode, Given};

use crate::assignment;
use crate::condition::{self, with_conditions};
use crate::schema;
use crate::scope::Doc;
use crate::xml::Element;

/// Marks that an error was already reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Reported;

/// Reads `probability@value`, checking it lies in [0, 1].
pub(crate) fn probability_value(d: &mut Doc, el: &Element) -> Result<Decimal, Reported> {
    schema::check_empty(&mut d.cx, el);
    if d.cx.required_attr(el, "value").is_none() {
        return Err(Reported);
    }
    let p = d.decimal_attr(el, "value").ok_or(Reported)?;
    if p < Decimal::ZERO || p > Decimal::ONE {
        d.cx.error_at(
            Code::ProbabilityOutOfRange,
            crate::context::Ctx::attr_pos(el, "value"),
            el.name,
            format!("probability {p} in `<{}>` is outside [0, 1]", el.name),
            "a probability lies between 0 and 1",
        );
        return Err(Reported);
    }
    Ok(p)
}

/// Reads a probability group; `Ok(None)` when it is empty.
pub(crate) fn probability_group(
    d: &mut Doc,
    el: &Element,
) -> Result<Option<Given<Decimal>>, Reported> {
    let mark = d.cx.mark();
    schema::check_allowed(&mut d.cx, el, &["probability", "conditional_probability"]);
    let mut fixed = el.children_named("probability");
    let (first_fixed, second_fixed) = (fixed.next(), fixed.next());
    let mut cases = el.children_named("conditional_probability").peekable();
    if let Some(second) = second_fixed {
        d.cx.error(
            Code::DuplicateElement,
            second,
            format!("`<{}>` holds more than one `<probability>`", el.name),
            "use `<conditional_probability>` entries for values that depend on conditions",
        );
    }
    if let (Some(f), Some(_)) = (first_fixed, cases.peek()) {
        d.cx.error(
            Code::DuplicateElement,
            f,
            format!(
                "`<{}>` mixes `<probability>` and `<conditional_probability>`",
                el.name
            ),
            "use either one `<probability>` or a list of `<conditional_probability>`",
        );
    }
    let result = if let Some(f) = first_fixed {
        probability_value(d, f).ok().map(Given::Always)
    } else if cases.peek().is_none() {
        None
    } else {
        let mut out = Vec::new();
        for c in cases {
            if let Ok(case) = conditional_probability(d, c) {
                out.push(case);
            }
        }
        out.shrink_to_fit();
        Some(Given::Cases(out))
    };
    if d.cx.errors_since(mark) {
        Err(Reported)
    } else {
        Ok(result)
    }
}

fn conditional_probability(d: &mut Doc, el: &Element) -> Result<Case<Decimal>, Reported> {
    const ALLOWED: [&str; 8] = with_conditions(&["probability"]);
    schema::check_allowed(&mut d.cx, el, &ALLOWED);
    let cond = condition::the_condition(d, el).ok_or(Reported)?;
    let when = condition::condition(d, cond);
    let Some(p) = el.child("probability") else {
        d.cx.error(
            Code::MissingElement,
            el,
            "`<conditional_probability>` lacks its `<probability>`",
            "write the condition, then `<probability value=\"…\"/>`",
        );
        return Err(Reported);
    };
    let then = probability_value(d, p)?;
    Ok(Case {
        when: when.ok_or(Reported)?,
        then,
    })
}

/// Reads `failure_modes`.
pub(crate) fn failure_modes(d: &mut Doc, el: &Element) -> Result<Vec<FailureMode>, Reported> {
    let mark = d.cx.mark();
    schema::check_allowed(&mut d.cx, el, &["failure_mode"]);
    let mut out = Vec::new();
    for (j, fm) in el.children_named("failure_mode").enumerate() {
        if let Some(m) = failure_mode(d, fm, j) {
            out.push(m);
        }
    }
    out.shrink_to_fit();
    if d.cx.errors_since(mark) {
        Err(Reported)
    } else {
        Ok(out)
    }
}

fn failure_mode(d: &mut Doc, el: &Element, j: usize) -> Option<FailureMode> {
    const ALLOWED: [&str; 10] =
        with_conditions(&["description", "probability", "conditional_probability"]);
    schema::check_allowed(&mut d.cx, el, &ALLOWED);
    let name = format!("failure_{j}");
    let mut effects = Vec::new();
    let mut doc = String::new();
    let mut conds = el.children.iter().filter(|c| condition::is_condition(c));
    let (first_cond, second_cond) = (conds.next(), conds.next());
    let desc = el.child("description");
    match (first_cond, second_cond, desc) {
        (None, _, Some(desc)) => {
            schema::check_empty(&mut d.cx, desc);
            doc = d.cx.required_attr(desc, "value").unwrap_or("").to_string();
        }
        (Some(c), None, None) => {
            if assignment::is_assignable(c) {
                // The original never used failure-mode conditions, so names
                // unknown there drop the effects rather than the project.
                d.scope.lenient = Some(crate::scope::Lenient::FailureMode(j));
                let read = assignment::assignments(d, c, "failure mode");
                d.scope.lenient = None;
                effects = read?;
            } else {
                let e = condition::condition(d, c)?;
                doc = format!("holds after the failure: {e}");
                d.cx.warn(
                    Code::UnsupportedFeature,
                    c,
                    format!("the condition of failure mode `{name}` is not a list of assignments; it is kept as documentation"),
                    "write it as `var = value` formulas under `<AND>` to make it the failure's effects",
                );
            }
            if let Some(k) = c.attr("key_description").filter(|k| !k.trim().is_empty()) {
                doc = if doc.is_empty() {
                    k.trim().to_string()
                } else {
                    format!("{}: {doc}", k.trim())
                };
            }
        }
        (None, _, None) => {
            d.cx.error(
                Code::MissingElement,
                el,
                "`<failure_mode>` has neither a condition nor a `<description>`",
                "start the failure mode with a condition or `<description value=\"…\"/>`",
            );
            return None;
        }
        _ => {
            let extra = second_cond.or(desc).unwrap_or(el);
            d.cx.error(
                Code::DuplicateElement,
                extra,
                "`<failure_mode>` has more than one condition or description",
                "a failure mode has one condition (combine with `<AND>`) or one `<description>`",
            );
            return None;
        }
    }
    let mut fixed = el.children_named("probability");
    let (first_fixed, second_fixed) = (fixed.next(), fixed.next());
    let mut cases = el.children_named("conditional_probability").peekable();
    let no_cases = cases.peek().is_none();
    let probability = match (first_fixed, second_fixed, no_cases) {
        (Some(p), None, true) => Given::Always(probability_value(d, p).ok()?),
        (None, _, false) => {
            let mut out = Vec::new();
            for c in cases {
                out.push(conditional_probability(d, c).ok()?);
            }
            out.shrink_to_fit();
            Given::Cases(out)
        }
        (None, _, true) => {
            d.cx.error(
                Code::MissingElement,
                el,
                format!("failure mode `{name}` has no probability"),
                "add `<probability value=\"…\"/>` or `<conditional_probability>` entries",
            );
            return None;
        }
        _ => {
            d.cx.error(
                Code::DuplicateElement,
                second_fixed.or(first_fixed).unwrap_or(el),
                format!("failure mode `{name}` has more than one kind of probability"),
                "use either one `<probability>` or a list of `<conditional_probability>`",
            );
            return None;
        }
    };
    Some(FailureMode {
        name,
        probability,
        effects,
        doc,
    })
}
