//! Compact storage of discrete states: hash-consed persistent arrays.
//!
//! The discrete part of a state — the location of every automaton followed by
//! the value of every int/bool variable — is a long `u32` array (90,001
//! locations plus tens of thousands of variables on the paper's largest
//! systems) of which a transition changes only a handful of entries. A
//! [`Pool`] stores such arrays as **hash-consed tries** with [`WIDTH`]-wide
//! nodes: an array is the id of its root node, a change copies only the
//! path from the root to the changed leaves (`depth` nodes, ~32 bytes each),
//! and identical sub-arrays are stored once. Two arrays are equal exactly when
//! their root ids are equal, so the root id is the discrete state's key.
//!
//! Reads are `depth` indexed loads ([`Pool::get`]); a batch of writes
//! ([`Pool::set_many`]) rebuilds each touched path once.
//!
//! ```
//! use plp_verify::symbolic::store::Pool;
//! let mut pool = Pool::new(1000);
//! let a = pool.from_slice(&vec![7u32; 1000]);
//! let b = pool.set_many(a, &mut vec![(3, 1), (999, 2)]);
//! assert_eq!((pool.get(a, 3), pool.get(b, 3), pool.get(b, 999), pool.get(b, 4)), (7, 1, 2, 7));
//! // Setting the old values back gives the very same array.
//! assert_eq!(pool.set_many(b, &mut vec![(3, 7), (999, 7)]), a);
//! ```

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Children (or values) per trie node.
pub const WIDTH: usize = 8;
const BITS: u32 = 3;

/// The workspace's fast hasher (FxHash's scheme, with a finishing step that
/// spreads every input bit over the hash).
pub use plp_core::hash::FxHasher;

/// A `HashMap` with [`FxHasher`].
pub type FxMap<K, V> = HashMap<K, V, BuildHasherDefault<FxHasher>>;

type Node = [u32; WIDTH];

fn node_hash(n: &Node) -> u64 {
    let mut h = FxHasher::default();
    for &x in n {
        h.write_u32(x);
    }
    h.finish()
}

/// A pool of hash-consed persistent `u32` arrays of one fixed length.
#[derive(Debug, Clone)]
pub struct Pool {
    len: usize,
    depth: u32,
    nodes: Vec<Node>,
    /// Node hash → id of the first node with that hash.
    index: FxMap<u64, u32>,
    /// Nodes whose hash collided with a different node's.
    overflow: HashMap<Node, u32>,
}

impl Pool {
    /// A pool for arrays of `len` entries.
    pub fn new(len: usize) -> Pool {
        let mut depth = 1u32;
        while (WIDTH as u128).pow(depth) < len.max(1) as u128 {
            depth += 1;
        }
        Pool {
            len,
            depth,
            nodes: Vec::new(),
            index: FxMap::default(),
            overflow: HashMap::new(),
        }
    }

    /// The length of the arrays.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the arrays are empty.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Nodes stored.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bytes held, approximately.
    pub fn heap_bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node>()
            + self.index.capacity() * 16
            + self.overflow.capacity() * (std::mem::size_of::<Node>() + 8)
    }

    fn intern(&mut self, n: Node) -> u32 {
        let h = node_hash(&n);
        if let Some(&id) = self.index.get(&h) {
            if self.nodes[id as usize] == n {
                return id;
            }
            if let Some(&id) = self.overflow.get(&n) {
                return id;
            }
            let id = self.push(n);
            self.overflow.insert(n, id);
            return id;
        }
        let id = self.push(n);
        self.index.insert(h, id);
        id
    }

    fn push(&mut self, n: Node) -> u32 {
        let id = u32::try_from(self.nodes.len()).unwrap_or(u32::MAX);
        self.nodes.push(n);
        id
    }

    /// Stores an array (entries past `len` are ignored, missing ones are 0).
    pub fn from_slice(&mut self, values: &[u32]) -> u32 {
        let leaves = self.len.div_ceil(WIDTH).max(1);
        let mut level: Vec<u32> = Vec::with_capacity(leaves);
        for li in 0..leaves {
            let mut n = [0u32; WIDTH];
            for (k, slot) in n.iter_mut().enumerate() {
                let i = li * WIDTH + k;
                if i < self.len {
                    *slot = values.get(i).copied().unwrap_or(0);
                }
            }
            level.push(self.intern(n));
        }
        // Pad each level to whole nodes with the id of an all-zero subtree.
        let mut zero = self.intern([0; WIDTH]);
        for _ in 1..self.depth {
            let mut next = Vec::with_capacity(level.len().div_ceil(WIDTH));
            for chunk in level.chunks(WIDTH) {
                let mut n = [zero; WIDTH];
                n[..chunk.len()].copy_from_slice(chunk);
                next.push(self.intern(n));
            }
            zero = self.intern([zero; WIDTH]);
            level = next;
        }
        level.first().copied().unwrap_or(zero)
    }

    /// Entry `i` of array `root` (0 outside the array).
    #[inline]
    pub fn get(&self, root: u32, i: usize) -> u32 {
        if i >= self.len {
            return 0;
        }
        let mut id = root as usize;
        let mut shift = BITS * (self.depth - 1);
        loop {
            let Some(n) = self.nodes.get(id) else {
                return 0;
            };
            let k = (i >> shift) & (WIDTH - 1);
            if shift == 0 {
                return n[k];
            }
            id = n[k] as usize;
            shift -= BITS;
        }
    }

    /// The array with the given `(index, value)` writes applied (sorted here;
    /// for a repeated index the last write wins). Out-of-range writes are ignored.
    pub fn set_many(&mut self, root: u32, writes: &mut Vec<(usize, u32)>) -> u32 {
        writes.retain(|&(i, _)| i < self.len);
        if writes.is_empty() {
            return root;
        }
        // Stable sort keeps the order of repeated indices; keep the last.
        writes.sort_by_key(|w| w.0);
        let mut dedup: Vec<(usize, u32)> = Vec::with_capacity(writes.len());
        for &w in writes.iter() {
            match dedup.last_mut() {
                Some(last) if last.0 == w.0 => *last = w,
                _ => dedup.push(w),
            }
        }
        self.rebuild(root, self.depth - 1, 0, &dedup)
    }

    fn rebuild(&mut self, id: u32, level: u32, base: usize, writes: &[(usize, u32)]) -> u32 {
        let Some(mut n) = self.nodes.get(id as usize).copied() else {
            return id;
        };
        let shift = BITS * level;
        if level == 0 {
            for &(i, v) in writes {
                n[i - base] = v;
            }
            return self.intern(n);
        }
        let span = 1usize << shift;
        let mut s = 0;
        while s < writes.len() {
            let k = (writes[s].0 - base) >> shift;
            let mut e = s;
            while e < writes.len() && (writes[e].0 - base) >> shift == k {
                e += 1;
            }
            let child = n[k];
            n[k] = self.rebuild(child, level - 1, base + k * span, &writes[s..e]);
            s = e;
        }
        self.intern(n)
    }

    /// The whole array, decoded.
    pub fn to_vec(&self, root: u32) -> Vec<u32> {
        (0..self.len).map(|i| self.get(root, i)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn behaves_like_a_vector(len in 1usize..300, writes in prop::collection::vec((0usize..320, 0u32..5), 0..40)) {
            let mut pool = Pool::new(len);
            let mut v = vec![1u32; len];
            let mut root = pool.from_slice(&v);
            for chunk in writes.chunks(3) {
                let mut w = chunk.to_vec();
                for &(i, x) in chunk {
                    if i < len { v[i] = x; }
                }
                root = pool.set_many(root, &mut w);
                prop_assert_eq!(pool.to_vec(root), v.clone());
                prop_assert_eq!(pool.from_slice(&v), root);
            }
        }
    }
}
