//! Difference-bound matrices (DBMs): the zones of the symbolic engine.
//!
//! A [`Dbm`] represents a convex set of clock valuations as constraints
//! `x_i - x_j ≺ c` with `≺ ∈ {<, ≤}` over a **sparse, sorted set of clocks**:
//! only the clocks that are *active* in a state (see [`super::system`]) have a
//! row and a column, index 0 being the constant-zero reference clock. Removing
//! a dead clock is a projection (deleting its row and column), which keeps
//! the matrix canonical, so states that differ only in dead clocks become
//! identical.
//!
//! # Bounds
//!
//! A bound `(c, ≺)` is packed into an `i32` as `c << 1 | (≺ is ≤)`, so the
//! natural integer order is the order of bounds (`(c, <) < (c, ≤) < (c+1, <)`)
//! and [`INF`] (`i32::MAX`) is `< ∞`. Constants must satisfy `|c| <`
//! [`MAX_CONSTANT`]; sums saturate (to [`INF`] above, to the least bound
//! below), which only ever happens far outside any constant of a network.
//!
//! # Invariant
//!
//! Every operation leaves a DBM either **canonical** (all constraints as tight
//! as shortest paths make them: Floyd–Warshall closure, or the incremental
//! O(n²) closure after one new constraint) and non-empty, or **empty**
//! ([`Dbm::is_empty`]). Operations on an empty DBM keep it empty.
//!
//! ```
//! use plp_verify::symbolic::dbm::{Dbm, INF, le, lt};
//! # fn dbm_inf() -> i32 { INF }
//! // clocks 3 and 7, both 0
//! let mut z = Dbm::zero(vec![3, 7]);
//! z.up(); // let time pass: x3 = x7 ≥ 0
//! z.constrain_clock_upper(3, le(5)); // x3 ≤ 5
//! z.reset(7, 0); // x7 := 0
//! assert_eq!(z.upper(3), le(5));
//! assert_eq!(z.upper(7), le(0));
//! assert!(!z.is_empty());
//! z.up();
//! assert_eq!(z.upper(7), dbm_inf());
//! z.constrain_clock_lower(7, lt(5)); // x7 > 5 forces x3 > 5 too
//! assert_eq!(z.lower(3), (5, false));
//! z.constrain_clock_upper(3, le(5));
//! assert!(z.is_empty());
//! ```

use serde::{Deserialize, Serialize};

/// A packed bound `c << 1 | (≺ is ≤)`.
pub type Bound = i32;

/// The bound `< ∞` (no constraint).
pub const INF: Bound = i32::MAX;
/// Constants must be strictly smaller than this in absolute value.
pub const MAX_CONSTANT: i64 = 1 << 28;
/// The least representable bound (sums saturate here).
const MIN_BOUND: Bound = -(1 << 30);
/// The bound `≤ 0`.
pub const LE_ZERO: Bound = 1;

/// The bound `≤ c`.
#[inline]
pub const fn le(c: i32) -> Bound {
    (c << 1) | 1
}

/// The bound `< c`.
#[inline]
pub const fn lt(c: i32) -> Bound {
    c << 1
}

/// The constant of a bound.
#[inline]
pub const fn value(b: Bound) -> i32 {
    b >> 1
}

/// Whether a bound is non-strict (`≤`).
#[inline]
pub const fn is_weak(b: Bound) -> bool {
    b & 1 == 1
}

/// The sum of two bounds: `(a, ≺1) + (b, ≺2) = (a + b, ≤ if both are ≤)`.
#[inline]
pub fn add(a: Bound, b: Bound) -> Bound {
    if a == INF || b == INF {
        return INF;
    }
    let s = i64::from(a >> 1) + i64::from(b >> 1);
    let weak = a & b & 1;
    if s >= i64::from(INF >> 1) {
        INF
    } else if s <= i64::from(MIN_BOUND >> 1) {
        MIN_BOUND | weak
    } else {
        // In range by the checks above.
        ((s as i32) << 1) | weak
    }
}

/// The negation of a constraint: `¬(x - y ≺ c)` is `y - x ≺' -c` with the
/// other strictness. Not defined for [`INF`] (the caller never negates "no
/// constraint").
#[inline]
pub fn negate(b: Bound) -> Bound {
    let c = value(b);
    let weak = is_weak(b);
    if weak { lt(-c) } else { le(-c) }
}

/// Prints a bound as `≤ c`, `< c` or `< ∞`.
pub fn bound_to_string(b: Bound) -> String {
    if b == INF {
        "< ∞".to_owned()
    } else if is_weak(b) {
        format!("≤ {}", value(b))
    } else {
        format!("< {}", value(b))
    }
}

/// A zone over a sorted set of clocks (index 0 is the reference clock).
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Dbm {
    /// The clock ids of rows/columns 1.., sorted ascending.
    clocks: Vec<u32>,
    /// `dim × dim` bounds, row-major: `m[i*dim + j]` bounds `x_i - x_j`.
    m: Vec<Bound>,
}

impl Dbm {
    /// The zone where every clock of `clocks` is 0 (sorted and deduplicated here).
    pub fn zero(mut clocks: Vec<u32>) -> Dbm {
        clocks.sort_unstable();
        clocks.dedup();
        let dim = clocks.len() + 1;
        Dbm {
            clocks,
            m: vec![LE_ZERO; dim * dim],
        }
    }

    /// The zone of all valuations (every clock ≥ 0, nothing else).
    pub fn universe(mut clocks: Vec<u32>) -> Dbm {
        clocks.sort_unstable();
        clocks.dedup();
        let dim = clocks.len() + 1;
        let mut m = vec![INF; dim * dim];
        for i in 0..dim {
            m[i * dim + i] = LE_ZERO;
            m[i] = LE_ZERO; // row 0: 0 - x_i ≤ 0
        }
        Dbm { clocks, m }
    }

    /// The clocks of the zone, sorted.
    pub fn clocks(&self) -> &[u32] {
        &self.clocks
    }

    /// The number of rows (clocks + 1).
    #[inline]
    pub fn dim(&self) -> usize {
        self.clocks.len() + 1
    }

    /// The raw bounds, row-major.
    pub fn raw(&self) -> &[Bound] {
        &self.m
    }

    /// The bound on `x_i - x_j` (matrix indices).
    #[inline]
    pub fn at(&self, i: usize, j: usize) -> Bound {
        self.m[i * self.dim() + j]
    }

    #[inline]
    fn set(&mut self, i: usize, j: usize, b: Bound) {
        let d = self.dim();
        self.m[i * d + j] = b;
    }

    /// The matrix index of a clock id (`None` if the clock is not in the zone).
    #[inline]
    pub fn index_of(&self, clock: u32) -> Option<usize> {
        self.clocks.binary_search(&clock).ok().map(|i| i + 1)
    }

    /// Whether the zone is empty.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.m[0] < LE_ZERO
    }

    /// Makes the zone empty.
    pub fn make_empty(&mut self) {
        self.m[0] = lt(0);
    }

    /// Floyd–Warshall closure; detects emptiness.
    pub fn close(&mut self) {
        if self.is_empty() {
            return;
        }
        let d = self.dim();
        for k in 0..d {
            for i in 0..d {
                let ik = self.m[i * d + k];
                if ik == INF {
                    continue;
                }
                for j in 0..d {
                    let s = add(ik, self.m[k * d + j]);
                    if s < self.m[i * d + j] {
                        self.m[i * d + j] = s;
                    }
                }
            }
        }
        for i in 0..d {
            if self.m[i * d + i] < LE_ZERO {
                self.make_empty();
                return;
            }
        }
    }

    /// Intersects with `x_i - x_j ≺ b` (matrix indices) and re-closes in O(n²).
    pub fn constrain(&mut self, i: usize, j: usize, b: Bound) {
        if self.is_empty() || i == j && b >= LE_ZERO {
            return;
        }
        let d = self.dim();
        if i >= d || j >= d {
            return;
        }
        if i == j {
            self.make_empty();
            return;
        }
        if b >= self.at(i, j) {
            return;
        }
        if add(b, self.at(j, i)) < LE_ZERO {
            self.make_empty();
            return;
        }
        self.set(i, j, b);
        // Every shortest path that improves goes k → i → j → l.
        for k in 0..d {
            let ki = self.m[k * d + i];
            if ki == INF {
                continue;
            }
            let kij = add(ki, b);
            for l in 0..d {
                let s = add(kij, self.m[j * d + l]);
                if s < self.m[k * d + l] {
                    self.m[k * d + l] = s;
                }
            }
        }
    }

    /// Intersects with `x - y ≺ b` over clock ids (`None` is the reference
    /// clock). A constraint on a clock that is not in the zone is ignored (the
    /// clock is inactive, so its value is irrelevant).
    pub fn constrain_clocks(&mut self, x: Option<u32>, y: Option<u32>, b: Bound) {
        let i = match x {
            None => 0,
            Some(c) => match self.index_of(c) {
                Some(i) => i,
                None => return,
            },
        };
        let j = match y {
            None => 0,
            Some(c) => match self.index_of(c) {
                Some(j) => j,
                None => return,
            },
        };
        if i == 0 && j == 0 {
            if b < LE_ZERO {
                self.make_empty();
            }
            return;
        }
        self.constrain(i, j, b);
    }

    /// Intersects with `x ≺ c` (`b` is the bound `≺ c`).
    pub fn constrain_clock_upper(&mut self, x: u32, b: Bound) {
        self.constrain_clocks(Some(x), None, b);
    }

    /// Intersects with `x ≻ c`, where `b` is the bound of `-x ≺ -c`; use
    /// [`le`]/[`lt`] of the **lower** bound: `lt(5)` means `x > 5`.
    pub fn constrain_clock_lower(&mut self, x: u32, b: Bound) {
        let c = value(b);
        let nb = if is_weak(b) { le(-c) } else { lt(-c) };
        self.constrain_clocks(None, Some(x), nb);
    }

    /// Intersects with another zone over the same clocks.
    pub fn intersect(&mut self, other: &Dbm) {
        if self.clocks != other.clocks {
            self.make_empty();
            return;
        }
        let d = self.dim();
        for i in 0..d {
            for j in 0..d {
                if i != j {
                    self.constrain(i, j, other.m[i * d + j]);
                }
            }
        }
    }

    /// Lets time pass: removes the upper bounds of all clocks (canonical form is kept).
    pub fn up(&mut self) {
        if self.is_empty() {
            return;
        }
        let d = self.dim();
        for i in 1..d {
            self.m[i * d] = INF;
        }
    }

    /// The past: every valuation from which some delay reaches the zone.
    pub fn down(&mut self) {
        if self.is_empty() {
            return;
        }
        let d = self.dim();
        for i in 1..d {
            let mut b = LE_ZERO;
            for j in 1..d {
                let ji = self.m[j * d + i];
                if ji < b {
                    b = ji;
                }
            }
            self.m[i] = b;
        }
        self.close();
    }

    /// Resets a clock (by id) to a value `v ≥ 0`; ignored if the clock is not in the zone.
    pub fn reset(&mut self, clock: u32, v: i32) {
        if let Some(i) = self.index_of(clock) {
            self.reset_index(i, v);
        }
    }

    fn reset_index(&mut self, i: usize, v: i32) {
        if self.is_empty() {
            return;
        }
        let d = self.dim();
        let pos = le(v);
        let neg = le(-v);
        for j in 0..d {
            if j == i {
                continue;
            }
            self.m[i * d + j] = add(pos, self.m[j]);
            self.m[j * d + i] = add(self.m[j * d], neg);
        }
        self.m[i * d + i] = LE_ZERO;
    }

    /// Frees a clock (any value ≥ 0, no relation to the others).
    pub fn free(&mut self, clock: u32) {
        let Some(i) = self.index_of(clock) else {
            return;
        };
        if self.is_empty() {
            return;
        }
        let d = self.dim();
        for j in 0..d {
            if j == i {
                continue;
            }
            self.m[i * d + j] = INF;
            self.m[j * d + i] = self.m[j * d];
        }
        self.m[i] = LE_ZERO;
    }

    /// Adds a clock (by id) with value `v`; a clock already present is reset.
    pub fn add_clock(&mut self, clock: u32, v: i32) {
        let pos = match self.clocks.binary_search(&clock) {
            Ok(i) => {
                self.reset_index(i + 1, v);
                return;
            }
            Err(p) => p,
        };
        let old = self.dim();
        let empty = self.is_empty();
        self.clocks.insert(pos, clock);
        let d = old + 1;
        let k = pos + 1;
        let mut m = vec![LE_ZERO; d * d];
        for i in 0..old {
            let ni = if i >= k { i + 1 } else { i };
            for j in 0..old {
                let nj = if j >= k { j + 1 } else { j };
                m[ni * d + nj] = self.m[i * old + j];
            }
        }
        self.m = m;
        if empty {
            self.make_empty();
        } else {
            self.reset_index(k, v);
        }
    }

    /// Projects away every clock for which `keep` is false (canonical form is kept).
    pub fn retain_clocks(&mut self, mut keep: impl FnMut(u32) -> bool) {
        let old = self.dim();
        let mut rows = Vec::with_capacity(old);
        rows.push(0usize);
        let mut clocks = Vec::with_capacity(self.clocks.len());
        for (i, &c) in self.clocks.iter().enumerate() {
            if keep(c) {
                rows.push(i + 1);
                clocks.push(c);
            }
        }
        if clocks.len() == self.clocks.len() {
            return;
        }
        let empty = self.is_empty();
        let d = rows.len();
        let mut m = vec![LE_ZERO; d * d];
        for (ni, &i) in rows.iter().enumerate() {
            for (nj, &j) in rows.iter().enumerate() {
                m[ni * d + nj] = self.m[i * old + j];
            }
        }
        self.clocks = clocks;
        self.m = m;
        if empty {
            self.make_empty();
        }
    }

    /// Whether `self ⊆ other` (both canonical, same clocks).
    pub fn is_subset_of(&self, other: &Dbm) -> bool {
        if self.is_empty() {
            return true;
        }
        if other.is_empty() || self.clocks != other.clocks {
            return false;
        }
        self.m.iter().zip(&other.m).all(|(a, b)| a <= b)
    }

    /// Whether the two zones share a valuation.
    pub fn intersects(&self, other: &Dbm) -> bool {
        let mut z = self.clone();
        z.intersect(other);
        !z.is_empty()
    }

    /// `self \ other` as a list of pairwise disjoint, non-empty zones.
    pub fn subtract(&self, other: &Dbm) -> Vec<Dbm> {
        if self.is_empty() {
            return Vec::new();
        }
        if other.is_empty() || self.clocks != other.clocks || !self.intersects(other) {
            return vec![self.clone()];
        }
        let d = self.dim();
        let mut out = Vec::new();
        let mut rest = self.clone();
        for i in 0..d {
            for j in 0..d {
                let b = other.m[i * d + j];
                if i == j || b == INF || b >= rest.at(i, j) {
                    continue;
                }
                let mut piece = rest.clone();
                piece.constrain(j, i, negate(b));
                if !piece.is_empty() {
                    out.push(piece);
                }
                rest.constrain(i, j, b);
                if rest.is_empty() {
                    return out;
                }
            }
        }
        out
    }

    /// The upper bound of a clock (by id): `x ≺ c`, or [`INF`].
    pub fn upper(&self, clock: u32) -> Bound {
        self.index_of(clock).map_or(INF, |i| self.at(i, 0))
    }

    /// The lower bound of a clock (by id) as `(c, weak)`: `x ≥ c` or `x > c`.
    pub fn lower(&self, clock: u32) -> (i32, bool) {
        self.index_of(clock).map_or((0, true), |i| {
            let b = self.at(0, i);
            (-value(b), is_weak(b))
        })
    }

    /// Whether no clock has an upper bound (time can pass without end).
    pub fn is_unbounded(&self) -> bool {
        !self.is_empty() && (1..self.dim()).all(|i| self.at(i, 0) == INF)
    }

    /// Extra⁺_LU extrapolation (Behrmann, Bouyer, Larsen, Pelánek 2006) with
    /// per-index lower/upper constants (`lower[0] = upper[0] = 0`; −1 means
    /// "never compared"), then re-canonicalises.
    pub fn extrapolate_lu(&mut self, lower: &[i32], upper: &[i32]) {
        if self.is_empty() {
            return;
        }
        let d = self.dim();
        if lower.len() < d || upper.len() < d {
            return;
        }
        let row0: Vec<Bound> = self.m[..d].to_vec();
        let mut changed = false;
        for i in 0..d {
            let li = lower[i];
            let big_lower_i = i != 0 && row0[i] < lt(-li);
            for j in 0..d {
                if i == j {
                    continue;
                }
                let b = self.m[i * d + j];
                if b == INF {
                    continue;
                }
                let uj = upper[j];
                let new = if i != 0 && (b > le(li) || big_lower_i) {
                    INF
                } else if j != 0 && row0[j] < lt(-uj) {
                    if i == 0 { lt(-uj).min(LE_ZERO) } else { INF }
                } else {
                    b
                };
                if new != b {
                    self.m[i * d + j] = new;
                    changed = true;
                }
            }
        }
        if changed {
            self.close();
        }
    }

    /// Whether a point (clock values ×2, so half-integers are exact) lies in the zone.
    pub fn contains_doubled(&self, values: &[i64]) -> bool {
        self.contains_scaled(values, 2)
    }

    /// Whether a point (clock values × `scale`) lies in the zone.
    pub fn contains_scaled(&self, values: &[i64], scale: i64) -> bool {
        if self.is_empty() || values.len() != self.clocks.len() {
            return false;
        }
        let d = self.dim();
        let v = |i: usize| if i == 0 { 0 } else { values[i - 1] };
        for i in 0..d {
            for j in 0..d {
                let b = self.m[i * d + j];
                if b == INF || i == j {
                    continue;
                }
                let diff = v(i) - v(j);
                let c2 = scale * i64::from(value(b));
                if is_weak(b) && diff > c2 || !is_weak(b) && diff >= c2 {
                    return false;
                }
            }
        }
        true
    }

    /// Bytes held (for memory estimates).
    pub fn heap_bytes(&self) -> usize {
        self.clocks.capacity() * 4 + self.m.capacity() * 4
    }

    /// Prints the zone's non-trivial constraints with clock names.
    pub fn to_string_with(&self, name: &dyn Fn(u32) -> String) -> String {
        if self.is_empty() {
            return "false".to_owned();
        }
        let d = self.dim();
        let nm = |i: usize| -> String {
            if i == 0 {
                "0".to_owned()
            } else {
                name(self.clocks[i - 1])
            }
        };
        let mut parts = Vec::new();
        for i in 1..d {
            let lo = self.at(0, i);
            let hi = self.at(i, 0);
            let l = if lo == LE_ZERO {
                String::new()
            } else {
                format!("{} {} ", -value(lo), if is_weak(lo) { "<=" } else { "<" })
            };
            let h = if hi == INF {
                String::new()
            } else {
                format!(" {} {}", if is_weak(hi) { "<=" } else { "<" }, value(hi))
            };
            if !l.is_empty() || !h.is_empty() {
                parts.push(format!("{l}{}{h}", nm(i)));
            }
            for j in 1..d {
                let b = self.at(i, j);
                if i != j && b != INF {
                    // Only print differences not implied by the single-clock bounds.
                    if add(self.at(i, 0), self.at(0, j)) > b {
                        parts.push(format!(
                            "{} - {} {} {}",
                            nm(i),
                            nm(j),
                            if is_weak(b) { "<=" } else { "<" },
                            value(b)
                        ));
                    }
                }
            }
        }
        if parts.is_empty() {
            "true".to_owned()
        } else {
            parts.join(" && ")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A random atomic constraint over 3 clocks (indices 0..=3), constants in -6..=12.
    fn constraint() -> impl Strategy<Value = (usize, usize, i32, bool)> {
        (0usize..4, 0usize..4, -6i32..=12, any::<bool>())
    }

    /// All points of [0, 10]³ with half-integer coordinates, doubled.
    fn grid(n: usize) -> Vec<Vec<i64>> {
        let mut out = vec![vec![]];
        for _ in 0..n {
            let mut next = Vec::new();
            for p in &out {
                for v in 0..=20i64 {
                    let mut q = p.clone();
                    q.push(v);
                    next.push(q);
                }
            }
            out = next;
        }
        out
    }

    /// Membership by brute force at scale 4 (quarter units): the constraints as a list.
    fn holds(cs: &[(usize, usize, Bound)], p: &[i64]) -> bool {
        let v = |i: usize| if i == 0 { 0 } else { p[i - 1] };
        cs.iter().all(|&(i, j, b)| {
            let diff = v(i) - v(j);
            let c4 = 4 * i64::from(value(b));
            if is_weak(b) { diff <= c4 } else { diff < c4 }
        })
    }

    /// A half-integer grid point at scale 4.
    fn q(p: &[i64]) -> Vec<i64> {
        p.iter().map(|x| 2 * x).collect()
    }

    fn build(cs: &[(usize, usize, i32, bool)]) -> (Dbm, Vec<(usize, usize, Bound)>) {
        let mut z = Dbm::universe(vec![10, 20, 30]);
        let mut list = Vec::new();
        for &(i, j, c, weak) in cs {
            if i == j {
                continue;
            }
            let b = if weak { le(c) } else { lt(c) };
            z.constrain(i, j, b);
            list.push((i, j, b));
        }
        (z, list)
    }

    #[test]
    fn bounds_order_and_add() {
        assert!(lt(3) < le(3) && le(3) < lt(4));
        assert_eq!(add(le(2), lt(3)), lt(5));
        assert_eq!(add(le(2), le(-3)), le(-1));
        assert_eq!(add(INF, le(1)), INF);
        assert_eq!(negate(le(3)), lt(-3));
        assert_eq!(negate(lt(3)), le(-3));
    }

    #[test]
    fn add_and_remove_clocks() {
        let mut z = Dbm::zero(vec![1]);
        z.up();
        z.constrain_clock_upper(1, le(4));
        z.add_clock(5, 0);
        z.up();
        assert_eq!(z.clocks(), &[1, 5]);
        // x1 - x5 ∈ [0, 4]
        assert_eq!(z.at(1, 2), le(4));
        assert_eq!(z.at(2, 1), LE_ZERO);
        z.retain_clocks(|c| c == 5);
        assert_eq!(z.clocks(), &[5]);
        assert_eq!(z, Dbm::universe(vec![5]));
    }

    #[test]
    fn extrapolation_merges_above_constants() {
        let mk = |c: i32| {
            let mut z = Dbm::zero(vec![0]);
            z.up();
            z.constrain_clock_lower(0, le(c));
            z.extrapolate_lu(&[0, 3], &[0, 3]);
            z
        };
        assert_eq!(mk(5), mk(7));
        assert_ne!(mk(2), mk(7));
    }

    /// The coordinates reachable for an existential clock at scale 4: 0..=30.
    const EX: std::ops::RangeInclusive<i64> = 0..=120;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        #[test]
        fn constrain_matches_brute_force(cs in prop::collection::vec(constraint(), 0..6)) {
            let (z, list) = build(&cs);
            for p in grid(3).iter().step_by(7) {
                prop_assert_eq!(z.contains_scaled(&q(p), 4), holds(&list, &q(p)), "point {:?}", p);
            }
        }

        #[test]
        fn canonical_equals_full_closure(cs in prop::collection::vec(constraint(), 0..6)) {
            let (z, _) = build(&cs);
            let mut w = z.clone();
            w.close();
            prop_assert_eq!(z.is_empty(), w.is_empty());
            if !z.is_empty() {
                prop_assert_eq!(z, w);
            }
        }

        #[test]
        fn up_down_reset_free(cs in prop::collection::vec(constraint(), 0..5), v in 0i32..4) {
            let (z, list) = build(&cs);
            let mut u = z.clone();
            u.up();
            let mut dn = z.clone();
            dn.down();
            let mut r = z.clone();
            r.reset(20, v);
            let mut f = z.clone();
            f.free(20);
            for p in grid(3).iter().step_by(11) {
                let p = q(p);
                let shift = |d: i64| p.iter().map(|&x| x + d).collect::<Vec<_>>();
                let past = (0..=80).any(|d| p.iter().all(|&x| x - d >= 0) && holds(&list, &shift(-d)));
                prop_assert_eq!(u.contains_scaled(&p, 4), past, "up at {:?}", p);
                let fut = (0..=120).any(|d| holds(&list, &shift(d)));
                prop_assert_eq!(dn.contains_scaled(&p, 4), fut, "down at {:?}", p);
                let pre = EX.clone().any(|y| holds(&list, &[p[0], y, p[2]]));
                prop_assert_eq!(r.contains_scaled(&p, 4), p[1] == 4 * i64::from(v) && pre, "reset at {:?}", p);
                prop_assert_eq!(f.contains_scaled(&p, 4), pre, "free at {:?}", p);
            }
        }

        #[test]
        fn inclusion_subtraction_and_projection(a in prop::collection::vec(constraint(), 0..5),
                                                b in prop::collection::vec(constraint(), 0..5)) {
            let (za, la) = build(&a);
            let (zb, lb) = build(&b);
            let diff = za.subtract(&zb);
            let mut all_in = true;
            for p in grid(3).iter().step_by(5) {
                let p = q(p);
                let ina = holds(&la, &p);
                let inb = holds(&lb, &p);
                if ina && !inb { all_in = false; }
                let in_diff = diff.iter().filter(|d| d.contains_scaled(&p, 4)).count();
                prop_assert_eq!(in_diff, usize::from(ina && !inb), "subtract at {:?}", p);
            }
            if za.is_subset_of(&zb) {
                prop_assert!(all_in);
            }
            if diff.is_empty() {
                prop_assert!(za.is_subset_of(&zb) || za.is_empty());
            }
            // projection: p' ∈ proj(Z) iff some value of the removed clock completes it.
            let mut pz = za.clone();
            pz.retain_clocks(|c| c != 30);
            for p in grid(2).iter().step_by(3) {
                let p = q(p);
                let ext = EX.clone().any(|y| holds(&la, &[p[0], p[1], y]));
                prop_assert_eq!(pz.contains_scaled(&p, 4), ext, "projection at {:?}", p);
            }
        }

        #[test]
        fn extrapolation_is_an_over_approximation(cs in prop::collection::vec(constraint(), 0..5)) {
            let (z, list) = build(&cs);
            let mut e = z.clone();
            e.extrapolate_lu(&[0, 4, 6, 2], &[0, 5, 3, 8]);
            prop_assert!(z.is_subset_of(&e));
            // idempotent
            let mut e2 = e.clone();
            e2.extrapolate_lu(&[0, 4, 6, 2], &[0, 5, 3, 8]);
            prop_assert_eq!(&e, &e2);
            let _ = list;
        }
    }
}
