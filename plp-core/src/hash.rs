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
        // hashbrown takes its control bits from the top of the hash.
        self.hash.rotate_left(26)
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
}
