//! Side effects (`side_effects`).
//!
//! | XML | model |
//! |---|---|
//! | `assignment_effect`: `param` (name, fields), `expression` | `target = value`; a PLP parameter target is its system variable |
//! | `predicate_effect p` | `p = true` |
//! | `not_effect(predicate_effect p)` | `p = false` |
//! | `conditional_effect`: condition, effect | `if (condition) { effect }` |
//! | `forall_effect`: `param`s, effect | `forall (x : lo..=hi) { effect }` over each name's declared integer range |
//!
//! The original tool applied only assignment effects and warned about the rest;
//! all of them are kept here.

use plp_core::diagnostic::Code;
use plp_core::expr::{Assignment, Effect};

use crate::condition::{self, CONDITION_KINDS};
use crate::schema;
use crate::scope::Doc;
use crate::xml::Element;

const EFFECT_KINDS: &[&str] = &[
    "conditional_effect",
    "forall_effect",
    "not_effect",
    "predicate_effect",
    "assignment_effect",
];

/// Reads `side_effects`.
pub(crate) fn side_effects(d: &mut Doc, el: &Element) -> Vec<Effect> {
    schema::check_allowed(&mut d.cx, el, EFFECT_KINDS);
    el.children.iter().filter_map(|c| effect(d, c)).collect()
}

fn effect(d: &mut Doc, el: &Element) -> Option<Effect> {
    match el.name {
        "predicate_effect" => {
            let p = condition::predicate(d, el)?;
            Some(Effect::Assign(Assignment::new(p, true)))
        }
        "not_effect" => {
            schema::check_allowed(&mut d.cx, el, &["predicate_effect"]);
            let Some(inner) = el.child("predicate_effect") else {
                d.cx.error(
                    Code::MissingElement,
                    el,
                    "`<not_effect>` lacks its `<predicate_effect>`",
                    "a negative effect negates one predicate",
                );
                return None;
            };
            let p = condition::predicate(d, inner)?;
            Some(Effect::Assign(Assignment::new(p, false)))
        }
        "assignment_effect" => {
            schema::check_allowed(&mut d.cx, el, &["param", "expression"]);
            let (Some(param), Some(expr)) = (el.child("param"), el.child("expression")) else {
                d.cx.error(
                    Code::MissingElement,
                    el,
                    "`<assignment_effect>` needs a `<param>` and an `<expression>`",
                    "write `<param name=\"x\"/><expression value=\"…\"/>`",
                );
                return None;
            };
            let target = param_target(d, param)?;
            let value = d.value(expr)?;
            Some(Effect::Assign(Assignment::new(target, value)))
        }
        "conditional_effect" => {
            let mut allowed = EFFECT_KINDS.to_vec();
            allowed.extend_from_slice(CONDITION_KINDS);
            schema::check_allowed(&mut d.cx, el, &allowed);
            let cond = condition::the_condition(d, el)?;
            let condition = condition::condition(d, cond)?;
            let effects: Vec<Effect> = el
                .children
                .iter()
                .filter(|c| EFFECT_KINDS.contains(&c.name))
                .filter_map(|c| effect(d, c))
                .collect();
            if effects.is_empty() {
                d.cx.error(
                    Code::MissingElement,
                    el,
                    "`<conditional_effect>` has no effect",
                    "write the condition, then one effect",
                );
                return None;
            }
            Some(Effect::When { condition, effects })
        }
        "forall_effect" => {
            let mut allowed = vec!["param"];
            allowed.extend_from_slice(EFFECT_KINDS);
            schema::check_allowed(&mut d.cx, el, &allowed);
            let mut vars = Vec::new();
            for p in el.children_named("param") {
                let name = d.cx.required_attr(p, "name")?.trim().to_string();
                let Some((lo, hi)) = d.scope.domains.get(&name).cloned() else {
                    d.cx.error(
                        Code::InvalidQuantifierDomain,
                        p,
                        format!("the quantified name `{name}` has no finite domain"),
                        "declare it in the PLP's `<variables>` with an integer `<possible_range>`",
                    );
                    return None;
                };
                vars.push((name, lo, hi));
            }
            let depth = d.scope.bound.len();
            d.scope.bound.extend(vars.iter().map(|v| v.0.clone()));
            let effects: Vec<Effect> = el
                .children
                .iter()
                .filter(|c| EFFECT_KINDS.contains(&c.name))
                .filter_map(|c| effect(d, c))
                .collect();
            d.scope.bound.truncate(depth);
            if vars.is_empty() || effects.is_empty() {
                d.cx.error(
                    Code::MissingElement,
                    el,
                    "`<forall_effect>` needs `<param>`s and an effect",
                    "write `<param name=\"i\"/>` then one effect",
                );
                return None;
            }
            let mut out = effects;
            for (var, lo, hi) in vars.into_iter().rev() {
                out = vec![Effect::Forall {
                    var,
                    lo,
                    hi,
                    effects: out,
                }];
            }
            out.pop()
        }
        _ => None,
    }
}

/// The variable a `param` (name and fields) stands for.
pub(crate) fn param_target(d: &mut Doc, param: &Element) -> Option<String> {
    schema::check_allowed(&mut d.cx, param, &["field"]);
    let name = d.cx.required_attr(param, "name")?.trim().to_string();
    let mut fields = Vec::new();
    for f in param.children_named("field") {
        fields.push(d.cx.required_attr(f, "value")?.trim().to_string());
    }
    let written = if fields.is_empty() {
        name
    } else {
        format!("{name}_{}", fields.join("_"))
    };
    let pos = crate::context::Ctx::attr_pos(param, "name");
    Some(d.resolve(&written, pos, param))
}
