//! A simple readable layout for UPPAAL's editor: coordinates for locations,
//! branchpoints, labels and edge nails.
//!
//! Nodes (locations and branchpoints) are placed in columns by breadth-first
//! distance from the initial location, left to right; the nodes of one column
//! are stacked top to bottom in the order they are discovered, so the targets
//! of a branchpoint stand one below the other to its right. Nodes the search
//! does not reach get columns after the last one. Labels sit just beside
//! their element (name above right, invariant and rate below right, as the
//! GUI places them), edge labels stack at the middle of the edge, self-loops
//! get two nails above their location, and back edges and parallel edges get
//! one nail below the straight line so that they do not hide each other.
//!
//! The layout is a pure function of the automaton's structure, so it is
//! deterministic and identical for every member of a shared template.
//!
//! [`Layout::of`] keeps only what the nodes' positions and the edges' shapes
//! are derived from (a position and a column per node, and per edge how many
//! earlier edges join the same two nodes), in flat arrays built without a
//! hash table; an edge's nails and label anchor are computed when the edge
//! is written ([`Layout::edge`]), so that the transitions of a large
//! automaton are shaped on the threads that render them.

use plp_core::ir::{Automaton, Edge, Node};

/// Horizontal distance between columns.
const DX: i32 = 200;
/// Vertical distance between the nodes of a column.
const DY: i32 = 120;
/// Vertical distance between stacked labels.
const LINE: i32 = 17;

/// Marks a node not reached yet, and an edge with a missing end.
const NONE: u32 = u32::MAX;

/// Up to this many edges leave one node (as the lower end of their pair),
/// the parallel edges among them are counted by a scan, beyond by a sort.
const SCAN_GROUP: usize = 16;

/// Coordinates of every node of one automaton, and what its edges' shapes
/// are derived from.
#[derive(Debug, Clone, Default)]
pub(crate) struct Layout {
    /// The number of locations (the nodes before the branchpoints).
    locations: usize,
    /// Per node (locations, then branchpoints): its position.
    pos: Vec<(i32, i32)>,
    /// Per node: its column.
    col: Vec<u32>,
    /// Per edge: how many earlier edges join the same two nodes ([`NONE`]
    /// for an edge with a missing end, which gets no layout).
    parallel: Vec<u32>,
}

/// Where an edge's nails and labels go.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct EdgeLayout {
    nails: [(i32, i32); 2],
    /// How many of `nails` are used.
    nail_count: u8,
    /// Where the edge's first label goes.
    pub label: (i32, i32),
}

impl EdgeLayout {
    /// The edge's nails, in order.
    pub(crate) fn nails(&self) -> &[(i32, i32)] {
        &self.nails[..usize::from(self.nail_count)]
    }
}

impl Layout {
    /// Lays out `a`.
    pub(crate) fn of(a: &Automaton) -> Layout {
        let nl = a.locations().len();
        let nb = a.branchpoints().len();
        let n = nl + nb;
        let ends = |e: &Edge| Some((slot(nl, nb, e.source)?, slot(nl, nb, e.target)?));
        // Successors, in edge order, as one array indexed by node.
        let mut succ_start = vec![0u32; n + 1];
        for e in a.edges() {
            if let Some((s, _)) = ends(e) {
                succ_start[s + 1] += 1;
            }
        }
        prefix_sums(&mut succ_start);
        let mut fill: Vec<u32> = succ_start[..n].to_vec();
        let mut succ = vec![0u32; to_usize(succ_start[n])];
        for e in a.edges() {
            if let Some((s, t)) = ends(e) {
                succ[to_usize(fill[s])] = to_u32(t);
                fill[s] += 1;
            }
        }
        drop(fill);
        // BFS columns; the order nodes are dequeued in is the order they
        // are enqueued in, so `order` is the queue.
        let mut col = vec![NONE; n];
        let mut order: Vec<u32> = Vec::with_capacity(n);
        let mut next_col = 0u32;
        let mut max_col: Option<u32> = None;
        let roots = a
            .initial()
            .map(|l| l.index())
            .filter(|&i| i < nl)
            .into_iter()
            .chain(0..n);
        for root in roots {
            if col[root] != NONE {
                continue;
            }
            col[root] = next_col;
            let mut head = order.len();
            order.push(to_u32(root));
            while let Some(&u) = order.get(head) {
                head += 1;
                let u = to_usize(u);
                let cu = col[u];
                max_col = Some(max_col.map_or(cu, |m| m.max(cu)));
                let range = to_usize(succ_start[u])..to_usize(succ_start[u + 1]);
                for &v in &succ[range] {
                    let v = to_usize(v);
                    if col[v] == NONE {
                        col[v] = cu + 1;
                        order.push(to_u32(v));
                    }
                }
            }
            next_col = max_col.map_or(0, |m| m + 1);
        }
        drop(succ);
        drop(succ_start);
        let mut rows_used: Vec<i32> = Vec::new();
        let mut pos = vec![(0i32, 0i32); n];
        for &u in &order {
            let u = to_usize(u);
            let c = to_usize(col[u]);
            if rows_used.len() <= c {
                rows_used.resize(c + 1, 0);
            }
            let row = rows_used[c];
            rows_used[c] += 1;
            pos[u] = (to_i32(c) * DX, row * DY);
        }
        drop(order);
        Layout {
            locations: nl,
            pos,
            col,
            parallel: parallel_counts(a, n, ends),
        }
    }

    /// Position of a location.
    pub(crate) fn location(&self, i: usize) -> (i32, i32) {
        self.pos
            .get(..self.locations)
            .and_then(|p| p.get(i))
            .copied()
            .unwrap_or_default()
    }

    /// Position of a branchpoint.
    pub(crate) fn branchpoint(&self, i: usize) -> (i32, i32) {
        self.pos
            .get(self.locations..)
            .and_then(|p| p.get(i))
            .copied()
            .unwrap_or_default()
    }

    /// Nails and label anchor of edge `i`, which is `e` (an edge with a
    /// missing end gets no nails and its labels at the origin).
    pub(crate) fn edge(&self, i: usize, e: &Edge) -> Option<EdgeLayout> {
        let k = *self.parallel.get(i)?;
        let nb = self.pos.len() - self.locations;
        let ends = (
            slot(self.locations, nb, e.source),
            slot(self.locations, nb, e.target),
        );
        let (Some(s), Some(t)) = ends else {
            return Some(EdgeLayout::default());
        };
        if k == NONE {
            return Some(EdgeLayout::default());
        }
        let k = i32::try_from(k).unwrap_or(i32::MAX / 2);
        let (sx, sy) = self.pos[s];
        let (tx, ty) = self.pos[t];
        Some(if s == t {
            let lift = 50 + 25 * k;
            let w = 25 + 10 * k;
            EdgeLayout {
                nails: [(sx - w, sy - lift), (sx + w, sy - lift)],
                nail_count: 2,
                label: (sx - w, sy - lift - 2 * LINE - 4),
            }
        } else {
            let (mx, my) = ((sx + tx) / 2, (sy + ty) / 2);
            let back = self.col[t] <= self.col[s];
            if !back && k == 0 {
                EdgeLayout {
                    nails: [(0, 0); 2],
                    nail_count: 0,
                    label: (mx + 4, my - LINE - 4),
                }
            } else {
                let drop = 40 * (k + 1) + if back { DY / 3 } else { 0 };
                let nail = (mx, my.max(sy).max(ty) + drop);
                EdgeLayout {
                    nails: [nail, (0, 0)],
                    nail_count: 1,
                    label: (nail.0 + 4, nail.1 + 4),
                }
            }
        })
    }
}

/// The node index of `n` (locations, then branchpoints), if it exists.
#[inline]
fn slot(nl: usize, nb: usize, n: Node) -> Option<usize> {
    match n {
        Node::Location(l) if l.index() < nl => Some(l.index()),
        Node::Branchpoint(b) if b.index() < nb => Some(nl + b.index()),
        _ => None,
    }
}

/// Per edge of `a` (whose ends, as node indices below `n`, are given by
/// `ends`): how many earlier edges join the same two nodes, in either
/// direction ([`NONE`] for an edge with a missing end).
///
/// Edges are grouped by their lower end (a counting sort, which keeps edge
/// order within a group); within a small group the earlier edges with the
/// same upper end are counted, a large one is sorted by upper end and edge.
fn parallel_counts(
    a: &Automaton,
    n: usize,
    ends: impl Fn(&Edge) -> Option<(usize, usize)>,
) -> Vec<u32> {
    let edges = a.edges();
    let mut parallel = vec![NONE; edges.len()];
    let mut start = vec![0u32; n + 1];
    for e in edges {
        if let Some((s, t)) = ends(e) {
            start[s.min(t) + 1] += 1;
        }
    }
    prefix_sums(&mut start);
    let mut fill: Vec<u32> = start[..n].to_vec();
    // Per group position: (upper end, edge).
    let mut grouped = vec![(0u32, 0u32); to_usize(start[n])];
    for (i, e) in edges.iter().enumerate() {
        if let Some((s, t)) = ends(e) {
            let lo = s.min(t);
            grouped[to_usize(fill[lo])] = (to_u32(s.max(t)), to_u32(i));
            fill[lo] += 1;
        }
    }
    drop(fill);
    for w in start.windows(2) {
        let group = &mut grouped[to_usize(w[0])..to_usize(w[1])];
        if group.len() <= SCAN_GROUP {
            for j in 0..group.len() {
                let (hi, e) = group[j];
                let k = group[..j].iter().filter(|(h, _)| *h == hi).count();
                parallel[to_usize(e)] = to_u32(k);
            }
        } else {
            group.sort_unstable();
            let mut k = 0;
            for j in 0..group.len() {
                k = if j > 0 && group[j - 1].0 == group[j].0 {
                    k + 1
                } else {
                    0
                };
                parallel[to_usize(group[j].1)] = k;
            }
        }
    }
    parallel
}

/// Turns counts (at `i + 1`) into start offsets (at `i`).
fn prefix_sums(v: &mut [u32]) {
    for i in 1..v.len() {
        v[i] += v[i - 1];
    }
}

/// Label positions relative to a location: name, then labels in order.
pub(crate) fn location_name_pos((x, y): (i32, i32)) -> (i32, i32) {
    (x - 10, y - 32)
}

/// The position of the `k`-th label of a location (below right of it).
pub(crate) fn location_label_pos((x, y): (i32, i32), k: usize) -> (i32, i32) {
    (x + 10, y + 8 + to_i32(k) * LINE)
}

/// The position of the `k`-th label of an edge.
pub(crate) fn edge_label_pos((x, y): (i32, i32), k: usize) -> (i32, i32) {
    (x, y + to_i32(k) * LINE)
}

fn to_i32(n: usize) -> i32 {
    i32::try_from(n).unwrap_or(i32::MAX / 2)
}

/// A node or edge index or count as stored (automata index nodes by `u32`).
fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(NONE - 1)
}

fn to_usize(n: u32) -> usize {
    n as usize
}
