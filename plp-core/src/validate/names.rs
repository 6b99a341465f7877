//! Names: every declared name is an identifier that is not a reserved word,
//! and unique in its namespace.
//!
//! Namespaces:
//! - expressions: system variables, constants, and the parameters of each
//!   PLP (a parameter may not reuse a variable's or constant's name, but two
//!   PLPs may have parameters of the same name);
//! - resources; PLPs; control graphs;
//! - nodes within one graph; failure modes within one PLP; parameters within
//!   one PLP.
//!
//! An identifier is `[A-Za-z_][A-Za-z0-9_]*`; the reserved words are the
//! expression keywords ([`KEYWORDS`]) and `TRUE`/`FALSE`, which the parser
//! rejects as names (it asks for `true`/`false`). A duplicate is reported at
//! the second declaration; the first one is the one every reference resolves
//! to, so nothing else cascades from it.
//!
//! ```
//! use plp_core::validate::names::is_identifier;
//! assert!(is_identifier("open_door"));
//! assert!(is_identifier("_tmp2"));
//! assert!(!is_identifier("2nd"));
//! assert!(!is_identifier("open-door"));
//! assert!(!is_identifier("forall"));
//! ```

use crate::hash::HashMap;

use super::{At, Ctx};
use crate::diagnostic::{Code, ModelPath};
use crate::expr::parse::KEYWORDS;

/// Whether `name` may name a model element: an identifier, not a reserved word.
pub fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    let Some(first) = chars.next() else {
        return false;
    };
    (first.is_ascii_alphabetic() || first == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !is_reserved(name)
}

fn is_reserved(name: &str) -> bool {
    KEYWORDS.contains(&name) || name == "TRUE" || name == "FALSE"
}

/// Reports an [`Code::InvalidName`] for `name` unless it is an identifier;
/// `what` is the kind of element ("variable", "PLP", …).
pub(crate) fn check_name(ctx: &mut Ctx<'_>, name: &str, what: &str, path: impl At) -> bool {
    if is_identifier(name) {
        return true;
    }
    let (message, help) = if name.is_empty() {
        (
            format!("a {what} has an empty name"),
            "give it a name".to_string(),
        )
    } else if is_reserved(name) {
        (
            format!("the {what} name `{name}` is a reserved word"),
            format!("choose another name, e.g. `{name}_`"),
        )
    } else {
        let fixed: String = name
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
            .collect();
        let fixed = if fixed.starts_with(|c: char| c.is_ascii_digit()) {
            format!("_{fixed}")
        } else {
            fixed
        };
        (
            format!("the {what} name `{name}` is not an identifier"),
            format!(
                "names start with a letter or `_` and contain only letters, digits and `_`, e.g. `{fixed}`"
            ),
        )
    };
    ctx.error(Code::InvalidName, path, message, help);
    false
}

/// Reports a [`Code::DuplicateName`] for each item whose name an earlier item
/// of the same namespace already has. Items are `(name, path)`; `what` names
/// the kind of element.
pub(crate) fn check_unique<'a>(
    ctx: &mut Ctx<'_>,
    what: &dyn std::fmt::Display,
    names: impl IntoIterator<Item = &'a str>,
    path: impl Fn(usize) -> ModelPath,
) {
    let mut first: HashMap<&'a str, usize> = HashMap::default();
    for (i, name) in names.into_iter().enumerate() {
        if let Some(&j) = first.get(name) {
            ctx.error(
                Code::DuplicateName,
                path(i),
                format!(
                    "the {what} `{name}` is declared twice (declarations {} and {})",
                    j + 1,
                    i + 1
                ),
                format!("rename or remove one of them; references resolve to the first `{name}`"),
            );
        } else {
            first.insert(name, i);
        }
    }
}
