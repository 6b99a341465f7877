//! "Did you mean": the one rule by which every part of plp (validation,
//! queries, the XML readers, the macros and their compile-time checks)
//! suggests a known name for a misspelt one.
//!
//! A candidate is suggested when it is within **one edit per three
//! characters** of the word (at least one edit), an edit
//! being an insertion, a deletion, a substitution or a transposition of two
//! neighbours (`idel` → `idle`), letters compared without case, and fewer
//! edits than the word has letters (`x` suggests nothing: rewriting every
//! letter is no typo); the closest wins, the first of equals. Words and candidates longer than
//! [`MAX_WORD`] bytes are not compared (a name that long is no typo, and the
//! work stays bounded).
//!
//! The functions are `const`, so the macros' checks across items (which
//! run in rustc's const evaluation) give the same hints as the rest.
//!
//! ```
//! use plp_core::suggest::{closest, suggest};
//! assert_eq!(suggest("opn_door", ["open_door", "close_door"]), Some("open_door"));
//! assert_eq!(closest("Door_Open", &["door_open"]), Some("door_open"));
//! assert_eq!(suggest("xyz", ["open_door"]), None);
//! ```

/// The longest word or candidate compared, in bytes.
pub const MAX_WORD: usize = 64;

/// How many edits a word of `len` bytes may be from its suggestion.
pub const fn limit(len: usize) -> usize {
    let l = len.div_ceil(3);
    if l < 1 { 1 } else { l }
}

const fn lower(b: u8) -> u8 {
    b.to_ascii_lowercase()
}

/// The edit distance of two words, ignoring ASCII case (`usize::MAX` when
/// one is longer than [`MAX_WORD`]): insertions, deletions, substitutions
/// and transpositions of neighbours each cost 1 (optimal string alignment).
///
/// ```
/// use plp_core::suggest::edit_distance;
/// assert_eq!(edit_distance("dor_open", "door_open"), 1);
/// assert_eq!(edit_distance("opne", "open"), 1);
/// assert_eq!(edit_distance("abc", "xyz"), 3);
/// ```
pub const fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() > MAX_WORD || b.len() > MAX_WORD {
        return usize::MAX;
    }
    // Three rolling rows: i - 2, i - 1, i.
    let mut rows = [[0usize; MAX_WORD + 1]; 3];
    let mut j = 0;
    while j <= b.len() {
        rows[0][j] = j;
        j += 1;
    }
    let mut i = 1;
    while i <= a.len() {
        let (cur, prev, prev2) = (i % 3, (i + 2) % 3, (i + 1) % 3);
        rows[cur][0] = i;
        let mut j = 1;
        while j <= b.len() {
            let cost = if lower(a[i - 1]) == lower(b[j - 1]) {
                0
            } else {
                1
            };
            let mut v = rows[prev][j] + 1;
            if rows[cur][j - 1] + 1 < v {
                v = rows[cur][j - 1] + 1;
            }
            if rows[prev][j - 1] + cost < v {
                v = rows[prev][j - 1] + cost;
            }
            if i > 1
                && j > 1
                && lower(a[i - 1]) == lower(b[j - 2])
                && lower(a[i - 2]) == lower(b[j - 1])
                && rows[prev2][j - 2] + 1 < v
            {
                v = rows[prev2][j - 2] + 1;
            }
            rows[cur][j] = v;
            j += 1;
        }
        i += 1;
    }
    rows[a.len() % 3][b.len()]
}

/// String equality in const evaluation (which has no `==` on `str`).
///
/// ```
/// assert!(plp_core::suggest::str_eq("idle", "idle"));
/// assert!(!plp_core::suggest::str_eq("idle", "Idle"));
/// ```
pub const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// How far `candidate` is from `word` if it may be suggested for it.
const fn near(word: &str, candidate: &str) -> Option<usize> {
    if str_eq(word, candidate) || candidate.len().abs_diff(word.len()) > limit(word.len()) {
        return None;
    }
    let d = edit_distance(word, candidate);
    if d <= limit(word.len()) && d < word.len() {
        Some(d)
    } else {
        None
    }
}

/// The candidate to suggest for `word`, if any (a `const fn`, for the
/// macros' compile-time checks).
pub const fn closest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    let mut best: Option<(usize, &'a str)> = None;
    let mut i = 0;
    while i < candidates.len() {
        if let Some(d) = near(word, candidates[i]) {
            let better = match best {
                Some((bd, _)) => d < bd,
                None => true,
            };
            if better {
                best = Some((d, candidates[i]));
            }
        }
        i += 1;
    }
    match best {
        Some((_, c)) => Some(c),
        None => None,
    }
}

/// The candidate to suggest for `name`, if any.
pub fn suggest<'c>(name: &str, candidates: impl IntoIterator<Item = &'c str>) -> Option<&'c str> {
    let mut best: Option<(usize, &'c str)> = None;
    for c in candidates {
        if let Some(d) = near(name, c)
            && best.is_none_or(|(bd, _)| d < bd)
        {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// A "did you mean `…`?" hint for `name`, or `otherwise`.
///
/// ```
/// use plp_core::suggest::hint;
/// assert_eq!(hint("idel", ["idle"], "no such state"), "did you mean `idle`?");
/// assert_eq!(hint("zzz", ["idle"], "no such state"), "no such state");
/// ```
pub fn hint<'c>(
    name: &str,
    candidates: impl IntoIterator<Item = &'c str>,
    otherwise: impl Into<String>,
) -> String {
    match suggest(name, candidates) {
        Some(c) => format!("did you mean `{c}`?"),
        None => otherwise.into(),
    }
}

/// [`suggest`] for candidates produced one at a time (by a callback).
///
/// ```
/// use plp_core::suggest::Suggester;
/// let mut s = Suggester::new("batery");
/// for name in ["battery", "speed"] {
///     s.offer(name);
/// }
/// assert_eq!(s.finish().as_deref(), Some("battery"));
/// ```
#[derive(Debug)]
pub struct Suggester<'n> {
    name: &'n str,
    best: Option<(usize, String)>,
}

impl<'n> Suggester<'n> {
    /// A search for a suggestion for `name`.
    pub fn new(name: &'n str) -> Suggester<'n> {
        Suggester { name, best: None }
    }

    /// Considers one candidate.
    pub fn offer(&mut self, candidate: &str) {
        if let Some(d) = near(self.name, candidate)
            && self.best.as_ref().is_none_or(|(bd, _)| d < *bd)
        {
            self.best = Some((d, candidate.to_string()));
        }
    }

    /// The suggestion, if any candidate was close enough.
    pub fn finish(self) -> Option<String> {
        self.best.map(|(_, s)| s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_edit_per_three_characters() {
        assert_eq!(limit(1), 1);
        assert_eq!(limit(6), 2);
        assert_eq!(limit(9), 3);
        assert_eq!(limit(40), 14);
        // A stale infix in a long generated name is still found.
        assert_eq!(
            closest(
                "_maintain_direction_on_map_param_path_free",
                &[
                    "_maintain_direction_on_map_path_free",
                    "_maintain_direction_on_map_path"
                ]
            ),
            Some("_maintain_direction_on_map_path_free")
        );
        assert_eq!(closest("slp", &["slip", "stuck"]), Some("slip"));
        assert_eq!(closest("destinaton", &["destination"]), Some("destination"));
        assert_eq!(closest("x", &["xyz"]), None);
        assert_eq!(closest("x", &["y", "xx"]), None);
        assert_eq!(closest("ab", &["ba"]), Some("ba"));
        // The closest wins; the first of equals.
        assert_eq!(closest("moev", &["move", "mode"]), Some("move"));
        assert_eq!(closest("cat", &["bat", "hat"]), Some("bat"));
        // Case is ignored, an exact match is no suggestion.
        assert_eq!(closest("DOOR", &["door"]), Some("door"));
        assert_eq!(closest("door", &["door"]), None);
    }

    #[test]
    fn long_words_are_not_compared() {
        let long = "a".repeat(MAX_WORD + 1);
        assert_eq!(edit_distance(&long, "a"), usize::MAX);
        assert_eq!(suggest(&long, [long.as_str()]), None);
        let x = format!("{}b", "a".repeat(MAX_WORD - 1));
        assert_eq!(
            closest(&"a".repeat(MAX_WORD), &[x.as_str()]),
            Some(x.as_str())
        );
    }
}
