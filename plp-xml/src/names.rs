//! Names: identifiers and the original tool's name mangling.
//!
//! - A PLP parameter `p` of PLP `plp` becomes the system variable `_plp_p`; a
//!   parameter with fields `f1 … fn` becomes one variable per field,
//!   `_plp_p_f1` … (exactly the original tool's names, so that queries and
//!   graph updates written for it keep working).
//! - A predicate `name(f1, …, fn)` becomes the boolean variable `name_f1_…_fn`;
//!   without fields, `name` (the original wrote `name()`). Configuration
//!   entries naming `at(areaA)` or `wet_path()` are mapped the same way.
//!
//! ```
//! use plp_xml::names::{mangle_param, predicate_variable};
//! assert_eq!(mangle_param("observe_door", "is_open"), "_observe_door_is_open");
//! assert_eq!(predicate_variable("connected", &["areaA", "areaB"]), "connected_areaA_areaB");
//! ```

/// The system variable of PLP `plp`'s parameter `param` (`_<plp>_<param>`).
pub fn mangle_param(plp: &str, param: &str) -> String {
    format!("_{plp}_{param}")
}

/// The boolean variable of a predicate with fields.
pub fn predicate_variable<S: AsRef<str>>(name: &str, fields: &[S]) -> String {
    let mut out = sanitize(name);
    for f in fields {
        out.push('_');
        out.push_str(&sanitize(f.as_ref()));
    }
    out
}

/// A configuration name written as the original's predicate id
/// (`at(areaA)`, `wet_path()`, `connected(a,b,c)`) mapped to its variable;
/// other names unchanged.
pub fn normalize_config_name(name: &str) -> String {
    let name = name.trim();
    match (name.find('('), name.strip_suffix(')')) {
        (Some(open), Some(inner)) => {
            let fields: Vec<&str> = inner[open + 1..]
                .split(',')
                .map(str::trim)
                .filter(|f| !f.is_empty())
                .collect();
            predicate_variable(&name[..open], &fields)
        }
        _ => name.to_string(),
    }
}

/// Replaces every character that cannot stand in an identifier by `_`.
pub fn sanitize(text: &str) -> String {
    let mut out: String = text
        .trim()
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    out
}

/// Whether `text` is an identifier `[A-Za-z_][A-Za-z0-9_]*`.
pub fn is_identifier(text: &str) -> bool {
    // Every character of an identifier is ASCII, so its bytes are its
    // characters; any other character's bytes are not ASCII.
    let mut bytes = text.bytes();
    bytes
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == b'_')
        && bytes.all(|c| c.is_ascii_alphanumeric() || c == b'_')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn config_predicate_names() {
        assert_eq!(normalize_config_name("at(areaA)"), "at_areaA");
        assert_eq!(normalize_config_name("wet_path()"), "wet_path");
        assert_eq!(
            normalize_config_name("connected(areaA,areaB,gateway)"),
            "connected_areaA_areaB_gateway"
        );
        assert_eq!(normalize_config_name("plain"), "plain");
    }

    #[test]
    fn identifiers() {
        assert!(is_identifier("_a1"));
        assert!(!is_identifier("1a"));
        assert!(!is_identifier(""));
        assert_eq!(sanitize("control graph-1"), "control_graph_1");
        assert_eq!(sanitize("1x"), "_1x");
    }
}
