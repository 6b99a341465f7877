//! Configuration files (`configurations.xml`, schema `configurations.xsd`):
//! settings, initial values and ranges of variables and parameters.
//!
//! Settings and their defaults ([`Settings`]):
//!
//! | name | default | field |
//! |---|---|---|
//! | `precision_multiplier_for_numbers_and_time` | 100 | [`Settings::precision_multiplier`] |
//! | `observe_variable_samples` | 5 | [`Settings::observe_samples`] |
//! | `run_time_amount_of_intervals_for_discretization` | 5 | [`Settings::discretisation_intervals`] |
//! | `maximum_run_time_of_plp` | 100 | [`Settings::max_plp_runtime`] (time units) |
//!
//! An unknown setting is a [`Code::UnknownSetting`] warning with a
//! did-you-mean (the original ignored it silently).
//!
//! `variable` and `parameter` entries are kept as written ([`ConfigEntry`]);
//! project assembly applies them in file order (see [`crate::project`]).

use plp_core::Decimal;
use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};

use crate::context::Ctx;
use crate::schema::{self, Occurs, slot};
use crate::xml::{self, Element, Pos};

/// The original tool's settings.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Settings {
    /// `precision_multiplier_for_numbers_and_time`: the original's fixed-point
    /// scale. We compute exact scales ourselves; it gives the resolution of
    /// real variables (1/multiplier) and is kept for reports.
    pub precision_multiplier: u32,
    /// `observe_variable_samples`: how many values an observation of a wide
    /// range chooses among.
    pub observe_samples: u32,
    /// `run_time_amount_of_intervals_for_discretization`: windows used when a
    /// normal or gamma runtime is discretised.
    pub discretisation_intervals: u32,
    /// `maximum_run_time_of_plp`: the bound of unbounded runtimes, in time units.
    pub max_plp_runtime: Decimal,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            precision_multiplier: 100,
            observe_samples: 5,
            discretisation_intervals: 5,
            max_plp_runtime: Decimal::from(100),
        }
    }
}

/// The known setting names.
pub const SETTING_NAMES: &[&str] = &[
    "precision_multiplier_for_numbers_and_time",
    "observe_variable_samples",
    "run_time_amount_of_intervals_for_discretization",
    "maximum_run_time_of_plp",
];

/// A `variable` or `parameter` entry.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConfigEntry {
    /// For a `parameter`: the PLP.
    pub plp: Option<String>,
    /// The name as written (a predicate may be written `at(areaA)`).
    pub name: String,
    /// `value`: a literal (`TRUE`, `FALSE`, a number) or the name of a
    /// variable or constant whose value is copied.
    pub value: Option<String>,
    /// `min_value`, like `value`.
    pub min: Option<String>,
    /// `max_value`, like `value`.
    pub max: Option<String>,
    /// `is_exclusive_access` (the original added a watch on the variable
    /// while a maintain PLP holds it; kept for reference, not modelled).
    pub exclusive: Option<bool>,
    /// Where the entry is.
    pub pos: Pos,
    /// Where each attribute is: value, min, max.
    pub attr_pos: [Pos; 3],
}

/// A configuration file, read.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Configuration {
    /// The file name.
    pub file: String,
    /// The settings (defaults where absent).
    pub settings: Settings,
    /// `variable` entries, in order.
    pub variables: Vec<ConfigEntry>,
    /// `parameter` entries, in order.
    pub parameters: Vec<ConfigEntry>,
    /// Warnings found while reading.
    pub warnings: Diagnostics,
}

/// Reads a configuration from its text.
///
/// # Errors
/// Malformed XML, a wrong root, unknown elements, missing names, and setting
/// values that are not positive integers (or, for the maximum runtime, a
/// positive number).
pub fn read_configurations_str(text: &str, file: &str) -> Result<Configuration, Diagnostics> {
    let arena = xml::Arena::new();
    let root = xml::parse_document(text, file, &arena)?;
    if root.name != "configurations" {
        return Err(Diagnostic::error(
            Code::WrongRootElement,
            format!(
                "the root element `<{}>` is not `<configurations>`",
                root.name
            ),
        )
        .at(ModelPath::root().field(root.name.to_string()))
        .in_file(xml::location(file, root.pos))
        .with_help("a configuration file starts with `<configurations>`")
        .into());
    }
    let mut cx = Ctx::new(file, ModelPath::root());
    schema::check_sequence(
        &mut cx,
        &root,
        &[
            slot("setting", 0, Occurs::Many),
            slot("variable", 1, Occurs::Many),
            slot("parameter", 2, Occurs::Many),
        ],
    );
    let mut out = Configuration {
        file: file.to_string(),
        ..Configuration::default()
    };
    for el in root.children {
        schema::check_empty(&mut cx, el);
        match el.name {
            "setting" => setting(&mut cx, el, &mut out.settings),
            "variable" => {
                if let Some(e) = entry(&mut cx, el, false) {
                    out.variables.push(e);
                }
            }
            "parameter" => {
                if let Some(e) = entry(&mut cx, el, true) {
                    out.parameters.push(e);
                }
            }
            _ => {}
        }
    }
    if cx.diags.has_errors() {
        return Err(cx.diags);
    }
    out.warnings = cx.diags;
    Ok(out)
}

fn setting(cx: &mut Ctx, el: &Element, s: &mut Settings) {
    let name = cx.required_attr(el, "name").map(|n| n.trim().to_string());
    let value = cx.required_attr(el, "value").map(|v| v.trim().to_string());
    let (Some(name), Some(value)) = (name, value) else {
        return;
    };
    let pos = Ctx::attr_pos(el, "value");
    let positive_int = |cx: &mut Ctx| -> Option<u32> {
        match value.parse::<u32>() {
            Ok(v) if v > 0 => Some(v),
            _ => {
                cx.error_at(
                    Code::InvalidAttribute,
                    pos,
                    el.name,
                    format!("setting `{name}` has value `{value}`, not a positive integer"),
                    "write a whole number of at least 1",
                );
                None
            }
        }
    };
    match name.as_str() {
        "precision_multiplier_for_numbers_and_time" => {
            if let Some(v) = positive_int(cx) {
                s.precision_multiplier = v;
            }
        }
        "observe_variable_samples" => {
            if let Some(v) = positive_int(cx) {
                s.observe_samples = v;
            }
        }
        "run_time_amount_of_intervals_for_discretization" => {
            if let Some(v) = positive_int(cx) {
                s.discretisation_intervals = v;
            }
        }
        "maximum_run_time_of_plp" => match value.parse::<Decimal>() {
            Ok(v) if v > Decimal::ZERO => s.max_plp_runtime = v,
            _ => cx.error_at(
                Code::InvalidAttribute,
                pos,
                el.name,
                format!("setting `{name}` has value `{value}`, not a positive number"),
                "write the maximum runtime of a PLP in time units, e.g. `100`",
            ),
        },
        _ => cx.warn_at(
            Code::UnknownSetting,
            Ctx::attr_pos(el, "name"),
            el.name,
            format!("unknown setting `{name}` is ignored"),
            plp_core::suggest::hint(
                &name,
                SETTING_NAMES.iter().copied(),
                format!("known settings: {}", SETTING_NAMES.join(", ")),
            ),
        ),
    }
}

fn entry(cx: &mut Ctx, el: &Element, parameter: bool) -> Option<ConfigEntry> {
    let plp = if parameter {
        Some(cx.required_attr(el, "plp_name")?.trim().to_string())
    } else {
        None
    };
    let name = cx.required_attr(el, "name")?.trim().to_string();
    if name.is_empty() {
        cx.error(
            Code::InvalidAttribute,
            el,
            format!("`<{}>` has an empty name", el.name),
            "name a variable",
        );
        return None;
    }
    let exclusive = match el
        .attr("is_exclusive_access")
        .map(|v| v.trim().to_ascii_lowercase())
    {
        None => None,
        Some(v) if v == "true" || v == "1" => Some(true),
        Some(v) if v == "false" || v == "0" => Some(false),
        Some(v) => {
            cx.bad_keyword(el, "is_exclusive_access", &v, &["true", "false"]);
            return None;
        }
    };
    let get = |a: &str| {
        el.attr(a)
            .map(|v| v.trim().to_string())
            .filter(|v| !v.is_empty())
    };
    Some(ConfigEntry {
        plp,
        name,
        value: get("value"),
        min: get("min_value"),
        max: get("max_value"),
        exclusive,
        pos: el.pos,
        attr_pos: [
            Ctx::attr_pos(el, "value"),
            Ctx::attr_pos(el, "min_value"),
            Ctx::attr_pos(el, "max_value"),
        ],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_unknown_settings() {
        let c = read_configurations_str(
            "<configurations>\n<setting name=\"observe_variable_sample\" value=\"3\"/>\n</configurations>",
            "c.xml",
        )
        .expect("reads");
        assert_eq!(c.settings, Settings::default());
        let w = c.warnings.iter().next().expect("warning");
        assert_eq!(w.code, Code::UnknownSetting);
        assert!(
            w.help
                .as_deref()
                .unwrap_or("")
                .contains("observe_variable_samples")
        );
    }

    #[test]
    fn bad_setting_value() {
        let e = read_configurations_str(
            "<configurations><setting name=\"observe_variable_samples\" value=\"x\"/></configurations>",
            "c.xml",
        )
        .expect_err("bad");
        assert!(e.contains(Code::InvalidAttribute));
    }
}
