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

use std::collections::VecDeque;

use plp_core::hash::HashMap;

use plp_core::ir::{Automaton, Node};

/// Horizontal distance between columns.
const DX: i32 = 200;
/// Vertical distance between the nodes of a column.
const DY: i32 = 120;
/// Vertical distance between stacked labels.
const LINE: i32 = 17;

/// Coordinates of every node of one automaton.
#[derive(Debug, Clone, Default)]
pub(crate) struct Layout {
    locations: Vec<(i32, i32)>,
    branchpoints: Vec<(i32, i32)>,
    /// Per edge: nails, and where its first label goes.
    edges: Vec<EdgeLayout>,
}

/// Where an edge's nails and labels go.
#[derive(Debug, Clone, Default)]
pub(crate) struct EdgeLayout {
    pub nails: Vec<(i32, i32)>,
    pub label: (i32, i32),
}

impl Layout {
    /// Lays out `a`.
    pub(crate) fn of(a: &Automaton) -> Layout {
        let nl = a.locations().len();
        let nb = a.branchpoints().len();
        let slot = |n: Node| match n {
            Node::Location(l) if l.index() < nl => Some(l.index()),
            Node::Branchpoint(b) if b.index() < nb => Some(nl + b.index()),
            _ => None,
        };
        let n = nl + nb;
        let mut succ: Vec<Vec<usize>> = vec![Vec::new(); n];
        for e in a.edges() {
            if let (Some(s), Some(t)) = (slot(e.source), slot(e.target)) {
                succ[s].push(t);
            }
        }
        // BFS columns.
        let mut col = vec![usize::MAX; n];
        let mut order: Vec<usize> = Vec::with_capacity(n);
        let mut queue = VecDeque::new();
        let mut next_col = 0usize;
        let roots = a
            .initial()
            .map(|l| l.index())
            .filter(|&i| i < nl)
            .into_iter()
            .chain(0..n);
        for root in roots {
            if col[root] != usize::MAX {
                continue;
            }
            col[root] = next_col;
            queue.push_back(root);
            while let Some(u) = queue.pop_front() {
                order.push(u);
                for &v in &succ[u] {
                    if col[v] == usize::MAX {
                        col[v] = col[u] + 1;
                        queue.push_back(v);
                    }
                }
            }
            next_col = order.iter().map(|&u| col[u]).max().map_or(0, |m| m + 1);
        }
        let mut rows_used: Vec<i32> = Vec::new();
        let mut pos = vec![(0i32, 0i32); n];
        for &u in &order {
            let c = col[u];
            if rows_used.len() <= c {
                rows_used.resize(c + 1, 0);
            }
            let row = rows_used[c];
            rows_used[c] += 1;
            pos[u] = (to_i32(c) * DX, row * DY);
        }
        let mut parallel: HashMap<(usize, usize), i32> = HashMap::default();
        let mut edges = Vec::with_capacity(a.edges().len());
        for e in a.edges() {
            let (Some(s), Some(t)) = (slot(e.source), slot(e.target)) else {
                edges.push(EdgeLayout::default());
                continue;
            };
            let key = (s.min(t), s.max(t));
            let k = *parallel.entry(key).and_modify(|k| *k += 1).or_insert(0);
            let (sx, sy) = pos[s];
            let (tx, ty) = pos[t];
            let el = if s == t {
                let lift = 50 + 25 * k;
                let w = 25 + 10 * k;
                EdgeLayout {
                    nails: vec![(sx - w, sy - lift), (sx + w, sy - lift)],
                    label: (sx - w, sy - lift - 2 * LINE - 4),
                }
            } else {
                let (mx, my) = ((sx + tx) / 2, (sy + ty) / 2);
                let back = col[t] <= col[s];
                if !back && k == 0 {
                    EdgeLayout {
                        nails: Vec::new(),
                        label: (mx + 4, my - LINE - 4),
                    }
                } else {
                    let drop = 40 * (k + 1) + if back { DY / 3 } else { 0 };
                    let nail = (mx, my.max(sy).max(ty) + drop);
                    EdgeLayout {
                        nails: vec![nail],
                        label: (nail.0 + 4, nail.1 + 4),
                    }
                }
            };
            edges.push(el);
        }
        Layout {
            locations: pos[..nl].to_vec(),
            branchpoints: pos[nl..].to_vec(),
            edges,
        }
    }

    /// Position of a location.
    pub(crate) fn location(&self, i: usize) -> (i32, i32) {
        self.locations.get(i).copied().unwrap_or_default()
    }

    /// Position of a branchpoint.
    pub(crate) fn branchpoint(&self, i: usize) -> (i32, i32) {
        self.branchpoints.get(i).copied().unwrap_or_default()
    }

    /// Nails and label anchor of an edge.
    pub(crate) fn edge(&self, i: usize) -> Option<&EdgeLayout> {
        self.edges.get(i)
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
