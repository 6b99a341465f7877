//! A fast, non-cryptographic hasher for the crates' internal hash maps.
//!
//! The standard library's SipHash resists hash flooding, which costs a fifth
//! of the time of translating and writing a large system and buys nothing
//! here: the keys are names and ids of the user's own model. This is the
//! multiply-and-rotate hash of `rustc-hash` (FxHash), written out to avoid a
//! dependency. Iteration order of these maps is unspecified, as with
//! SipHash; nothing that reaches the output may depend on it.

use std::hash::{BuildHasherDefault, Hasher};

/// The hash maps used inside the workspace.
pub type HashMap<K, V> = std::collections::HashMap<K, V, FxBuildHasher>;
/// The hash sets used inside the workspace.
pub type HashSet<T> = std::collections::HashSet<T, FxBuildHasher>;
/// Builds [`FxHasher`]s.
pub type FxBuildHasher = BuildHasherDefault<FxHasher>;

/// The hash of a string as the workspace's maps compute it (for tables
/// addressed by hash, such as hashbrown's `HashTable`).
pub fn hash_str(s: &str) -> u64 {
    use std::hash::BuildHasher;
    FxBuildHasher::default().hash_one(s)
}

/// The bucket mask of a hashbrown table (or hash map) with this capacity
/// (its buckets are a power of two, seven eighths of them usable): only an
/// ordering hint for entering many keys at once, never needed for
/// correctness.
pub(crate) fn bucket_mask(capacity: usize) -> u64 {
    let buckets = (capacity / 7 * 8).max(capacity + 1).next_power_of_two();
    (buckets as u64).wrapping_sub(1)
}

/// The positions of many keys, given by their hashes, with their hashes,
/// in the order of the buckets of a table with this capacity: entering
/// the keys in this order walks the table once instead of jumping about
/// it. Keys of one hash stay in their order, so an equal key that comes
/// first is entered first. Hashed and sorted in parallel.
pub(crate) fn bucket_order(
    hashes: impl rayon::iter::IndexedParallelIterator<Item = u64>,
    capacity: usize,
) -> Vec<(u64, usize)> {
    use rayon::prelude::*;
    let mask = bucket_mask(capacity);
    let mut order: Vec<(u64, u64, usize)> =
        hashes.enumerate().map(|(k, h)| (h & mask, h, k)).collect();
    order.par_sort_unstable();
    order.into_iter().map(|(_, h, k)| (h, k)).collect()
}

/// An empty map with room for `n` entries.
pub fn map_with_capacity<K, V>(n: usize) -> HashMap<K, V> {
    HashMap::with_capacity_and_hasher(n, FxBuildHasher::default())
}

/// An empty set with room for `n` entries.
pub fn set_with_capacity<T>(n: usize) -> HashSet<T> {
    HashSet::with_capacity_and_hasher(n, FxBuildHasher::default())
}

const K: u64 = 0xf135_7aea_2e62_a9c5;

/// The multiplier of the finishing step (the 64-bit golden ratio).
const FOLD: u64 = 0x9e37_79b9_7f4a_7c15;

/// The finishing step: the two halves of a full 128-bit product, combined.
///
/// One multiply per word carries a change of an input bit only to the
/// bits above it, so names that differ only in a few digits (as
/// `p_00001_t` and `p_00201_t`) would share the low bits from which
/// hashbrown picks a bucket (and a top byte it compares first): 360,000
/// generated names filled 121,511 of 524,288 buckets, where a random hash
/// fills 260,000. The high half of the product carries every bit to every
/// other.
#[inline]
fn fold(h: u64) -> u64 {
    let full = u128::from(h) * u128::from(FOLD);
    let [lo, hi] = [full, full >> 64].map(|x| x as u64);
    lo ^ hi
}

/// FxHash: one multiply per word.
#[derive(Debug, Clone, Copy, Default)]
pub struct FxHasher {
    hash: u64,
}

impl FxHasher {
    #[inline]
    fn add(&mut self, word: u64) {
        self.hash = self.hash.wrapping_add(word).wrapping_mul(K);
    }
}

impl Hasher for FxHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            let mut w = [0u8; 8];
            w.copy_from_slice(c);
            self.add(u64::from_le_bytes(w));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut w = [0u8; 8];
            w[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(w) ^ ((rest.len() as u64) << 56));
        }
    }
    #[inline]
    fn write_u8(&mut self, i: u8) {
        self.add(u64::from(i));
    }
    #[inline]
    fn write_u16(&mut self, i: u16) {
        self.add(u64::from(i));
    }
    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.add(u64::from(i));
    }
    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }
    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }
    #[inline]
    fn finish(&self) -> u64 {
        fold(self.hash)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_work_and_strings_differ() {
        let mut m: HashMap<String, usize> = HashMap::default();
        for i in 0..10_000 {
            m.insert(format!("p{i}"), i);
        }
        assert_eq!(m.len(), 10_000);
        assert_eq!(m["p4711"], 4711);
        let h = |s: &str| {
            let mut h = FxHasher::default();
            h.write(s.as_bytes());
            h.finish()
        };
        assert_ne!(h("a"), h("a\0"));
        assert_ne!(h("abcdefgh"), h("abcdefgh\0"));
    }

    /// Generated names that differ only in their digits fill the buckets
    /// of a table as a random hash would (about 1 - 1/e^(n/buckets) of
    /// them), not a fraction of them.
    #[test]
    fn names_that_differ_in_digits_spread_over_the_buckets() {
        let buckets: u64 = 1 << 19;
        let names: Vec<String> = (1..=90_000)
            .flat_map(|i| {
                let p = format!("move_forward_{i:05}");
                [
                    format!("{p}_status"),
                    format!("{p}_t"),
                    format!("start_{p}"),
                    format!("done_{p}"),
                ]
            })
            .collect();
        let filled: HashSet<u64> = names.iter().map(|n| hash_str(n) & (buckets - 1)).collect();
        let load = names.len() as f64 / buckets as f64;
        let random = buckets as f64 * (1.0 - (-load).exp());
        let filled = filled.len() as f64;
        assert!(
            filled > 0.97 * random,
            "{filled} buckets filled, a random hash fills {random:.0}"
        );
        // hashbrown's control byte: the top seven bits take every value.
        let tags: HashSet<u64> = names.iter().map(|n| hash_str(n) >> 57).collect();
        assert_eq!(tags.len(), 128);
    }
}
