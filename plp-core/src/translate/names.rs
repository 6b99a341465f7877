//! Allocation of IR names.
//!
//! UPPAAL has one namespace for variables, constants, clocks, channels and
//! processes, and location names must differ from all of them. Model names
//! are kept where possible; a name that is taken, reserved, or equal to a
//! location name used in the network gets a numeric suffix (`main_1`). The
//! mapping back to the model is kept by translation, so queries keep using the
//! model's names.

use hashbrown::HashTable;

use crate::hash::{HashSet, hash_str as hash};
use crate::ir::{is_reserved, is_word_byte};

/// Hands out unique global identifiers.
#[derive(Debug, Default)]
pub(crate) struct NameAllocator {
    /// Every name handed out, in a table addressed by hash: claiming a free
    /// name hashes it once.
    taken: HashTable<String>,
    avoid: HashSet<String>,
}

impl NameAllocator {
    /// An allocator that also avoids the given names (location names found
    /// by an earlier attempt).
    pub fn avoiding(avoid: HashSet<String>) -> NameAllocator {
        NameAllocator {
            taken: HashTable::new(),
            avoid,
        }
    }

    /// A unique identifier as close to `wanted` as possible.
    /// A `String` passed in is reused as the name when it can be.
    pub fn claim(&mut self, wanted: impl Into<String> + AsRef<str>) -> String {
        // Made an identifier here, so that only reserved words remain to be
        // avoided below.
        let mut base: String = if wanted.as_ref().bytes().all(is_word_byte) {
            wanted.into()
        } else {
            let wanted = wanted.as_ref();
            wanted
                .chars()
                .map(|c| match u8::try_from(c) {
                    Ok(b) if is_word_byte(b) => c,
                    _ => '_',
                })
                .collect()
        };
        if base.is_empty() || base.starts_with(|c: char| c.is_ascii_digit()) {
            base.insert(0, '_');
        }
        if self.take(&base) {
            return base;
        }
        (1u64..)
            .map(|i| format!("{base}_{i}"))
            .find(|n| self.take(n))
            .unwrap_or(base)
    }

    /// Takes the identifier `name` if it is free, unreserved and not to be
    /// avoided; whether it did.
    fn take(&mut self, name: &str) -> bool {
        if is_reserved(name) || (!self.avoid.is_empty() && self.avoid.contains(name)) {
            return false;
        }
        let h = hash(name);
        if self.taken.find(h, |t| t == name).is_some() {
            return false;
        }
        self.taken.insert_unique(h, name.to_owned(), |t| hash(t));
        true
    }

    /// Makes room for `n` more names.
    pub fn reserve(&mut self, n: usize) {
        self.taken.reserve(n, |t| hash(t));
    }

    /// Whether a name has been handed out.
    pub fn is_taken(&self, name: &str) -> bool {
        self.taken.find(hash(name), |t| t == name).is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffixes_on_collision_and_reserved_words() {
        let mut n = NameAllocator::avoiding(["main".to_string()].into_iter().collect());
        assert_eq!(n.claim("door_open"), "door_open");
        assert_eq!(n.claim("door_open"), "door_open_1");
        assert_eq!(n.claim("main"), "main_1");
        assert_eq!(n.claim("int"), "int_1");
        assert_eq!(n.claim("a.b"), "a_b");
        assert_eq!(n.claim("1x"), "_1x");
    }

    #[test]
    fn every_claim_is_a_fresh_valid_identifier() {
        let mut n = NameAllocator::default();
        let mut seen = std::collections::HashSet::new();
        for wanted in [
            "", "", "1", "a-b", "a_b", "int", "int", "clock", "é", "x y", "_", "__", "A", "E",
        ] {
            let name = n.claim(wanted);
            assert!(
                crate::ir::is_valid_identifier(&name),
                "{wanted:?} gave {name:?}"
            );
            assert!(seen.insert(name.clone()), "{name} handed out twice");
            assert!(n.is_taken(&name));
        }
    }
}
