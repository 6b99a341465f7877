//! Allocation of IR names.
//!
//! UPPAAL has one namespace for variables, constants, clocks, channels and
//! processes, and location names must differ from all of them. Model names
//! are kept where possible; a name that is taken, reserved, or one the
//! network's locations can have ([`LocationNames`], known from the model
//! before any name is claimed) gets a numeric suffix (`main_1`). The
//! mapping back to the model is kept by translation, so queries keep using the
//! model's names.
//!
//! Large systems claim hundreds of thousands of names. They are claimed in
//! batches ([`NameAllocator::claim_all`]): the identifiers and their hashes
//! are made in parallel ([`NameAllocator::prepare`]), and when no name of a
//! batch collides with a taken, reserved or avoided name or with another
//! name of the batch, every name is kept as it is and the batch is entered
//! at once, on one thread while the caller goes on on another. Otherwise the
//! batch is claimed one name after the other. Either way the names are those
//! of claiming one by one, in order, whatever the number of threads.

use hashbrown::HashTable;
use rayon::prelude::*;

use super::location_names::LocationNames;
use crate::hash::hash_str as hash;
use crate::ir::{is_reserved, is_word_byte};

/// Batches smaller than this are claimed one by one (the parallel check
/// would cost more than it saves).
const BULK_MIN: usize = 512;

/// A name to be claimed: the identifier made from the wanted name and its
/// hash, made by [`NameAllocator::prepare`] (in parallel, for batches). Once
/// claimed, it holds the name handed out.
#[derive(Debug, Clone, Default)]
pub(crate) struct Claim {
    /// The identifier wanted (before claiming) or handed out (after).
    name: String,
    /// The hash of `name`.
    hash: u64,
    /// Whether `name` is reserved or to be avoided, so that it cannot be
    /// handed out as it is.
    blocked: bool,
}

impl Claim {
    /// Moves the identifier out (leaving an empty one).
    pub fn take_name(&mut self) -> String {
        std::mem::take(&mut self.name)
    }
}

/// The parts written one after the other (a name made of model names and
/// fixed words, without the formatting machinery).
pub(crate) fn joined(parts: &[&str]) -> String {
    let mut s = String::with_capacity(parts.iter().map(|p| p.len()).sum());
    for p in parts {
        s.push_str(p);
    }
    s
}

/// The positions of `keys` in the order of the buckets of a hash map with
/// this capacity (see [`crate::hash::bucket_order`]).
pub(crate) fn bucket_order<'k>(
    keys: impl IndexedParallelIterator<Item = &'k str>,
    capacity: usize,
) -> Vec<usize> {
    crate::hash::bucket_order(keys.map(hash), capacity)
        .into_iter()
        .map(|(_, k)| k)
        .collect()
}

/// Hands out unique global identifiers.
#[derive(Debug, Default)]
pub(crate) struct NameAllocator {
    /// Every name handed out, in a table addressed by hash (claiming a free
    /// name hashes it once) of positions in `names`.
    taken: HashTable<usize>,
    /// The names handed out, one after the other in one text (no
    /// allocation per name).
    names: Names,
    /// The names the network's locations can have.
    locations: LocationNames,
}

/// Names stored end to end.
#[derive(Debug, Default)]
struct Names {
    text: String,
    /// Where each name ends in `text` (it starts where the one before ends).
    ends: Vec<usize>,
}

impl Names {
    /// The `k`-th name (empty for a position out of range).
    fn get(&self, k: usize) -> &str {
        let start = k
            .checked_sub(1)
            .map_or(0, |j| self.ends.get(j).copied().unwrap_or(0));
        let end = self.ends.get(k).copied().unwrap_or(start);
        self.text.get(start..end).unwrap_or("")
    }

    /// Makes room for a batch of `names` more names of `bytes` bytes in
    /// all, exactly: no spare room is left of the size of the tables. (A
    /// translation claims a handful of batches, so growing the tables by
    /// exactly a batch each time copies them a handful of times.)
    fn reserve(&mut self, bytes: usize, names: usize) {
        self.text.reserve_exact(bytes);
        self.ends.reserve_exact(names);
    }

    /// Stores a name; its position. Full tables grow by an eighth (not by
    /// doubling: after a large batch, a few more names would otherwise
    /// leave the tables half empty).
    fn push(&mut self, name: &str) -> usize {
        if self.text.capacity() - self.text.len() < name.len() {
            self.text
                .reserve_exact(name.len().max(self.text.len() / 8).max(64));
        }
        if self.ends.capacity() == self.ends.len() {
            self.ends.reserve_exact((self.ends.len() / 8).max(16));
        }
        self.text.push_str(name);
        self.ends.push(self.text.len());
        self.ends.len() - 1
    }
}

impl NameAllocator {
    /// An allocator that also avoids the names locations can have.
    pub fn avoiding(locations: LocationNames) -> NameAllocator {
        NameAllocator {
            taken: HashTable::new(),
            names: Names::default(),
            locations,
        }
    }

    /// A unique identifier as close to `wanted` as possible.
    /// A `String` passed in is reused as the name when it can be.
    pub fn claim(&mut self, wanted: impl Into<String> + AsRef<str>) -> String {
        let mut c = self.prepare(wanted);
        self.claim_prepared(&mut c);
        c.name
    }

    /// The identifier to claim for `wanted`, with its hash; it only reads
    /// the names to avoid, so batches are prepared in parallel.
    pub fn prepare(&self, wanted: impl Into<String> + AsRef<str>) -> Claim {
        // Made an identifier here, so that only reserved words remain to be
        // avoided when claiming.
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
        Claim {
            hash: hash(&base),
            blocked: self.blocked(&base),
            name: base,
        }
    }

    /// Whether an identifier is reserved or a location's.
    fn blocked(&self, name: &str) -> bool {
        is_reserved(name) || self.locations.could_name(name)
    }

    /// Claims a prepared name: afterwards it holds the identifier handed
    /// out (its own if free, else the first free one with a suffix).
    pub fn claim_prepared(&mut self, c: &mut Claim) {
        if !c.blocked && self.insert_if_free(c.hash, &c.name) {
            return;
        }
        if let Some((name, h)) = (1u64..)
            .map(|i| format!("{}_{i}", c.name))
            .map(|n| {
                let h = hash(&n);
                (n, h)
            })
            .find(|(n, h)| !self.blocked(n) && self.insert_if_free(*h, n))
        {
            c.name = name;
            c.hash = h;
        }
    }

    /// Takes `name` (with hash `h`, not blocked) if nobody has; whether it did.
    fn insert_if_free(&mut self, h: u64, name: &str) -> bool {
        let names = &self.names;
        let next = names.ends.len();
        match self
            .taken
            .entry(h, |&k| names.get(k) == name, |&k| hash(names.get(k)))
        {
            hashbrown::hash_table::Entry::Occupied(_) => false,
            hashbrown::hash_table::Entry::Vacant(v) => {
                v.insert(next);
                self.names.push(name);
                true
            }
        }
    }

    /// Claims every name of a batch as [`NameAllocator::claim_prepared`]
    /// would one after the other, in order, then runs `then` on the claimed
    /// batch (while the names are entered, when they are entered at once).
    pub fn claim_all<R: Send>(
        &mut self,
        claims: &mut [Claim],
        then: impl FnOnce(&mut [Claim]) -> R + Send,
    ) -> R {
        self.claim_all_with(claims, |alloc, _, c| alloc.claim_prepared(c), then)
    }

    /// As [`NameAllocator::claim_all`], with `one` claiming the `k`-th name
    /// when the batch is claimed one by one. `one` may do something else
    /// than [`NameAllocator::claim_prepared`] in general, but must hand out
    /// the prepared identifier when it is free, unblocked and unique in the
    /// batch: that is what every name gets when the batch is entered at once.
    pub fn claim_all_with<R: Send>(
        &mut self,
        claims: &mut [Claim],
        mut one: impl FnMut(&mut NameAllocator, usize, &mut Claim),
        then: impl FnOnce(&mut [Claim]) -> R + Send,
    ) -> R {
        match self.bulk(claims) {
            Some(order) => {
                // The names are stored in batch order, then entered in the
                // table while `then` runs.
                let first = self.names.ends.len();
                self.names
                    .reserve(claims.iter().map(|c| c.name.len()).sum(), claims.len());
                for c in claims.iter() {
                    self.names.push(&c.name);
                }
                let (taken, names) = (&mut self.taken, &self.names);
                let (_, r) = rayon::join(
                    || {
                        for (h, k) in order {
                            taken.insert_unique(h, first + k, |&j| hash(names.get(j)));
                        }
                    },
                    || then(claims),
                );
                r
            }
            None => {
                for (k, c) in claims.iter_mut().enumerate() {
                    one(self, k, c);
                }
                then(claims)
            }
        }
    }

    /// When every name of the batch can be kept as it is (none blocked,
    /// taken, or twice in the batch), the batch's positions with their
    /// hashes in the order of the table's buckets (so that entering them
    /// walks the table once instead of jumping about it); room is made for
    /// them.
    fn bulk(&mut self, claims: &[Claim]) -> Option<Vec<(u64, usize)>> {
        if claims.len() < BULK_MIN {
            return None;
        }
        let (taken, names) = (&self.taken, &self.names);
        let free = claims
            .par_iter()
            .all(|c| !c.blocked && taken.find(c.hash, |&k| names.get(k) == c.name).is_none());
        if !free {
            return None;
        }
        self.taken.reserve(claims.len(), |&k| hash(names.get(k)));
        let order =
            crate::hash::bucket_order(claims.par_iter().map(|c| c.hash), self.taken.capacity());
        let unique = order
            .par_windows(2)
            .all(|w| w[0].0 != w[1].0 || claims[w[0].1].name != claims[w[1].1].name);
        unique.then_some(order)
    }

    /// Makes room for `n` more names.
    pub fn reserve(&mut self, n: usize) {
        let names = &self.names;
        self.taken.reserve(n, |&k| hash(names.get(k)));
        self.names.ends.reserve(n);
    }

    /// Whether a name has been handed out.
    pub fn is_taken(&self, name: &str) -> bool {
        self.taken
            .find(hash(name), |&k| self.names.get(k) == name)
            .is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffixes_on_collision_and_reserved_words() {
        let mut n = NameAllocator::avoiding(LocationNames::only(&["main"]));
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

    /// Claims `wanted` one by one on a fresh allocator that first claims
    /// `before` and avoids `avoid`.
    fn one_by_one(before: &[String], avoid: &[&str], wanted: &[String]) -> Vec<String> {
        let mut n = NameAllocator::avoiding(LocationNames::only(avoid));
        for b in before {
            n.claim(b.as_str());
        }
        wanted.iter().map(|w| n.claim(w.as_str())).collect()
    }

    /// The same as a batch, and what the next claims of every name give.
    fn batched(before: &[String], avoid: &[&str], wanted: &[String]) -> (Vec<String>, Vec<String>) {
        let mut n = NameAllocator::avoiding(LocationNames::only(avoid));
        for b in before {
            n.claim(b.as_str());
        }
        let mut claims: Vec<Claim> = wanted.iter().map(|w| n.prepare(w.as_str())).collect();
        let got = n.claim_all(&mut claims, |claims| {
            claims.iter_mut().map(Claim::take_name).collect::<Vec<_>>()
        });
        let again = wanted.iter().map(|w| n.claim(w.as_str())).collect();
        (got, again)
    }

    fn check(before: &[String], avoid: &[&str], wanted: &[String]) {
        let expected = one_by_one(before, avoid, wanted);
        let mut twice = wanted.to_vec();
        twice.extend_from_slice(wanted);
        let expected_again = one_by_one(before, avoid, &twice).split_off(wanted.len());
        for threads in [1, 4] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a pool");
            let (got, again) = pool.install(|| batched(before, avoid, wanted));
            assert_eq!(got, expected, "{threads} threads");
            assert_eq!(again, expected_again, "{threads} threads, claimed again");
        }
    }

    fn names(n: usize, f: impl Fn(usize) -> String) -> Vec<String> {
        (0..n).map(f).collect()
    }

    #[test]
    fn a_free_batch_is_entered_at_once_as_claimed_one_by_one() {
        let before = names(100, |i| format!("other_{i}"));
        // Made identifiers (`a.b` → `a_b`, `1x` → `_1x`) count as their identifier.
        let wanted = names(2000, |i| match i % 3 {
            0 => format!("p{i}"),
            1 => format!("p.{i}"),
            _ => format!("{i}p"),
        });
        let mut n = NameAllocator::default();
        let claims: Vec<Claim> = wanted.iter().map(|w| n.prepare(w.as_str())).collect();
        assert!(n.bulk(&claims).is_some(), "free names go in at once");
        check(&before, &[], &wanted);
        // Small batches, claimed one by one.
        check(&before, &[], &wanted[..10]);
    }

    #[test]
    fn a_colliding_batch_is_claimed_one_by_one() {
        let base = names(2000, |i| format!("p{i}"));
        let cases: Vec<(Vec<String>, Vec<&str>, Vec<String>)> = vec![
            // Taken before the batch.
            (vec!["p17".to_string()], vec![], base.clone()),
            // Twice in the batch, also only after making identifiers.
            (vec![], vec![], {
                let mut w = base.clone();
                w[1500] = "p3".into();
                w
            }),
            (vec![], vec![], {
                let mut w = base.clone();
                w[10] = "p.x".into();
                w[1999] = "p-x".into();
                w
            }),
            // A suffix of an earlier name taken by a later one.
            (vec![], vec![], {
                let mut w = base.clone();
                w[0] = "p5".into();
                w[1] = "p5".into();
                w[1990] = "p5_1".into();
                w
            }),
            // Reserved words and avoided names.
            (vec![], vec![], {
                let mut w = base.clone();
                w[700] = "int".into();
                w
            }),
            (vec![], vec!["p42", "main"], base.clone()),
        ];
        for (before, avoid, wanted) in &cases {
            let mut n = NameAllocator::avoiding(LocationNames::only(avoid));
            for b in before {
                n.claim(b.as_str());
            }
            let claims: Vec<Claim> = wanted.iter().map(|w| n.prepare(w.as_str())).collect();
            assert!(
                n.bulk(&claims).is_none(),
                "a collision is claimed one by one"
            );
            check(before, avoid, wanted);
        }
    }

    #[test]
    fn a_custom_one_by_one_claim_runs_only_on_collisions() {
        let wanted = names(1000, |i| format!("n{i}"));
        let mut n = NameAllocator::default();
        n.claim("n7");
        let mut claims: Vec<Claim> = wanted.iter().map(|w| n.prepare(w.as_str())).collect();
        let mut calls = 0;
        let got = n.claim_all_with(
            &mut claims,
            |alloc, k, c| {
                calls += 1;
                if alloc.is_taken(&wanted[k]) {
                    *c = alloc.prepare(joined(&["g_", &wanted[k]]));
                }
                alloc.claim_prepared(c);
            },
            |claims| claims.iter_mut().map(Claim::take_name).collect::<Vec<_>>(),
        );
        assert_eq!(calls, 1000);
        assert_eq!(got[7], "g_n7");
        assert_eq!(got[8], "n8");
        let mut n = NameAllocator::default();
        let mut claims: Vec<Claim> = wanted.iter().map(|w| n.prepare(w.as_str())).collect();
        let got = n.claim_all_with(
            &mut claims,
            |_, _, _| panic!("a free batch is entered at once"),
            |claims| claims.iter_mut().map(Claim::take_name).collect::<Vec<_>>(),
        );
        assert_eq!(got, wanted);
        assert!(wanted.iter().all(|w| n.is_taken(w)));
        assert!(!n.is_taken("n1000"));
    }

    #[test]
    fn stored_names_read_back() {
        let mut names = Names::default();
        assert_eq!(names.get(0), "");
        assert_eq!(names.push("ab"), 0);
        assert_eq!(names.push(""), 1);
        assert_eq!(names.push("c"), 2);
        assert_eq!(
            (names.get(0), names.get(1), names.get(2), names.get(3)),
            ("ab", "", "c", "")
        );
    }

    #[test]
    fn a_batch_gets_exact_room() {
        let mut names = Names::default();
        for i in 0..10 {
            names.push(&format!("n{i}"));
        }
        // 1,000 names of 6 bytes after 10: room for exactly those.
        names.reserve(6000, 1000);
        assert_eq!(names.text.capacity(), names.text.len() + 6000);
        assert_eq!(names.ends.capacity(), 1010);
        for i in 0..1000 {
            names.push(&format!("m{i:05}"));
        }
        // A smaller batch after it: exactly its room again, not double.
        names.reserve(60, 10);
        assert_eq!(names.text.capacity(), names.text.len() + 60);
        assert_eq!(names.ends.capacity(), 1020);
        assert_eq!(names.get(1009), "m00999");
        // Names claimed one by one after it: the full tables grow by an eighth.
        for i in 0..11 {
            names.push(&format!("k{i:04}"));
        }
        assert_eq!(names.ends.capacity(), 1020 + 1020 / 8);
        assert!(names.text.capacity() <= names.text.len() * 9 / 8 + 64);
        assert_eq!(names.get(1020), "k0010");
    }
}
