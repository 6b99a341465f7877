//! Which names UPPAAL accepts: identifier syntax and the reserved words.
//!
//! The reserved set is libutap's keyword table (declaration, expression and
//! query keywords, all built-in functions), its predeclared identifiers
//! (`INT32_MAX`, `int32_t`, `M_PI`, …), and the single letters `A E M U W R`
//! that the query language uses as operators, so that every name can also be
//! written in a query.

use crate::hash::HashSet;
use std::sync::OnceLock;

const RESERVED: &[&str] = &[
    // libutap keywords (src/keywords.cpp)
    "const",
    "select",
    "guard",
    "sync",
    "assign",
    "probability",
    "process",
    "state",
    "branchpoint",
    "init",
    "trans",
    "urgent",
    "commit",
    "broadcast",
    "system",
    "true",
    "false",
    "and",
    "or",
    "xor",
    "not",
    "imply",
    "for",
    "while",
    "do",
    "if",
    "else",
    "default",
    "return",
    "typedef",
    "struct",
    "import",
    "meta",
    "before_update",
    "after_update",
    "progress",
    "gantt",
    "assert",
    "IO",
    "forall",
    "exists",
    "sum",
    "deadlock",
    "priority",
    "bool",
    "int",
    "double",
    "string",
    "chan",
    "clock",
    "void",
    "scalar",
    "control",
    "control_t",
    "simulation",
    "minE",
    "loadStrategy",
    "saveStrategy",
    "maxE",
    "minPr",
    "maxPr",
    "under",
    "imitate",
    "strategy",
    "simulate",
    "sat",
    "inf",
    "sup",
    "bounds",
    "Pmax",
    "Pr",
    "X",
    "abs",
    "fabs",
    "fmod",
    "fma",
    "fmax",
    "fmin",
    "fdim",
    "exp",
    "exp2",
    "expm1",
    "ln",
    "log",
    "log10",
    "log2",
    "log1p",
    "pow",
    "sqrt",
    "cbrt",
    "hypot",
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan",
    "atan2",
    "sinh",
    "cosh",
    "tanh",
    "asinh",
    "acosh",
    "atanh",
    "erf",
    "erfc",
    "tgamma",
    "lgamma",
    "ceil",
    "floor",
    "trunc",
    "round",
    "fint",
    "ldexp",
    "ilogb",
    "logb",
    "nextafter",
    "copysign",
    "fpclassify",
    "isfinite",
    "isinf",
    "isnan",
    "isnormal",
    "signbit",
    "isunordered",
    "random",
    "random_arcsine",
    "random_beta",
    "random_gamma",
    "random_normal",
    "random_poisson",
    "random_tri",
    "random_weibull",
    "hybrid",
    "dynamic",
    "spawn",
    "exit",
    "numOf",
    "foreach",
    "query",
    "location",
    // predeclared identifiers
    "INT8_MIN",
    "INT8_MAX",
    "UINT8_MAX",
    "INT16_MIN",
    "INT16_MAX",
    "UINT16_MAX",
    "INT32_MIN",
    "INT32_MAX",
    "int8_t",
    "uint8_t",
    "int16_t",
    "uint16_t",
    "int32_t",
    "FLT_MIN",
    "FLT_MAX",
    "DBL_MIN",
    "DBL_MAX",
    "M_PI",
    "M_PI_2",
    "M_PI_4",
    "M_1_PI",
    "M_2_PI",
    "M_2_SQRTPI",
    "M_E",
    "M_LOG2E",
    "M_LOG10E",
    "M_LN2",
    "M_LN10",
    "M_SQRT2",
    "M_SQRT1_2",
    // query operators written as letters
    "A",
    "E",
    "M",
    "U",
    "W",
    "R",
];

/// The reserved names, and the length of the longest (longer names need
/// no look-up).
fn reserved() -> &'static (HashSet<&'static str>, usize) {
    static SET: OnceLock<(HashSet<&'static str>, usize)> = OnceLock::new();
    SET.get_or_init(|| {
        let longest = RESERVED.iter().map(|w| w.len()).max().unwrap_or(0);
        (RESERVED.iter().copied().collect(), longest)
    })
}

/// Whether `name` is an UPPAAL keyword, built-in or otherwise reserved.
///
/// ```
/// use plp_core::ir::is_reserved;
/// assert!(is_reserved("clock") && is_reserved("random_normal") && is_reserved("int32_t"));
/// assert!(!is_reserved("door_open"));
/// ```
pub fn is_reserved(name: &str) -> bool {
    let (set, longest) = reserved();
    name.len() <= *longest && set.contains(name)
}

/// Whether `name` can be declared in UPPAAL: `[A-Za-z_][A-Za-z0-9_]*`, not
/// reserved.
///
/// ```
/// use plp_core::ir::is_valid_identifier;
/// assert!(is_valid_identifier("open_door") && is_valid_identifier("_x1"));
/// assert!(!is_valid_identifier("1x") && !is_valid_identifier("a.b") && !is_valid_identifier("int"));
/// assert!(!is_valid_identifier(""));
/// ```
pub fn is_valid_identifier(name: &str) -> bool {
    let mut bytes = name.bytes();
    let Some(first) = bytes.next() else {
        return false;
    };
    (first.is_ascii_alphabetic() || first == b'_') && bytes.all(is_word_byte) && !is_reserved(name)
}

/// Whether each byte may appear in an identifier (`[A-Za-z0-9_]`): a
/// table, as every name of a large network is scanned with it.
const WORD_BYTES: [bool; 256] = {
    let mut t = [false; 256];
    let mut b = 0;
    while b < 256 {
        let c = b as u8;
        t[b] = c.is_ascii_alphanumeric() || c == b'_';
        b += 1;
    }
    t
};

/// Whether `b` may appear in an identifier (`[A-Za-z0-9_]`).
pub(crate) fn is_word_byte(b: u8) -> bool {
    WORD_BYTES[usize::from(b)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_reserved_word_is_reserved_whatever_its_length() {
        for w in RESERVED {
            assert!(is_reserved(w), "{w}");
            assert!(!is_valid_identifier(w), "{w}");
            // One character more is never reserved by length alone.
            assert!(!is_reserved(&format!("{w}_")), "{w}_");
        }
        let longest = RESERVED.iter().max_by_key(|w| w.len()).expect("words");
        assert!(is_reserved(longest));
        assert!(!is_reserved(
            "a_name_longer_than_every_reserved_word_of_uppaal"
        ));
    }
}
