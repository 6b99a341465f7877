//! PLPs that two concurrently running branches may both start.
//!
//! A PLP is one automaton: starting it while it runs is a modelling error
//! (the translated model shows a `start_conflict` location). Where this can
//! be seen statically, validation warns ([`Code::ConcurrentStart`]).
//!
//! The analysis, for each concurrent node `c` with targets `t1 … tk`:
//!
//! 1. from each target, walk the successors (not through `c` itself), and
//!    note the nodes with [`Join::All`] the walk reaches, without going past
//!    them;
//! 2. the *join points* of `c` are the `Join::All` nodes that every branch
//!    reaches: there the branches synchronise, and what follows runs once;
//! 3. walk each branch again, up to the join points (a `Join::All` node that
//!    not every branch reaches is walked through), and collect the PLPs its
//!    launchers invoke;
//! 4. warn for every PLP collected by two different branches.
//!
//! This is an approximation in both directions. It may warn when the two
//! starts cannot overlap in time (one branch is sure to finish the PLP before
//! the other starts it, or conditional guards exclude one of them), and it
//! does not look across graphs (every graph starts at time 0) or at loops
//! that restart a concurrent node while its branches still run. The walks
//! cost O(nodes) per concurrent node; their total is capped at
//! [`VISIT_BUDGET`] node visits per system, past which the remaining
//! concurrent nodes are not analysed (the check is a warning, not a rule).
//!
//! On the benchmark "tree" family (each leaf's concurrent node runs a
//! maintain PLP in one branch and the observe and achieve PLPs in the other)
//! and the door-and-key example (`maintain_key_hold` in one branch,
//! `achieve_move_to` and the rest in the other) it gives no warning.

use crate::hash::{HashMap, HashSet};

use super::Ctx;
use super::graph::node_index;
use crate::diagnostic::{Code, ModelPath};
use crate::model::{ControlGraph, Join, NodeKind};

/// The most node visits the analysis makes in one system.
pub const VISIT_BUDGET: usize = 4_000_000;

/// Runs the analysis on every graph.
pub(crate) fn check_all(ctx: &mut Ctx<'_>) {
    let sys = ctx.sys;
    let mut budget = VISIT_BUDGET;
    for g in &sys.graphs {
        if !g
            .nodes
            .iter()
            .any(|n| matches!(n.kind, NodeKind::Concurrent { .. }))
        {
            continue;
        }
        let mut walker = Walker::new(g);
        for (ci, node) in g.nodes.iter().enumerate() {
            let NodeKind::Concurrent { targets } = &node.kind else {
                continue;
            };
            if targets.len() < 2 {
                continue;
            }
            let starts: Vec<(usize, &str)> = targets
                .iter()
                .filter_map(|t| walker.idx.get(t.as_str()).map(|&i| (i, t.as_str())))
                .collect();
            let Some(shared) = walker.shared_plps(ci, &starts, &mut budget) else {
                return;
            };
            for (plp, (a, b)) in shared {
                ctx.warning(
                    Code::ConcurrentStart,
                    ModelPath::graph(&g.name).node(&node.name),
                    format!(
                        "the PLP `{plp}` may be started by two concurrently running branches of node `{}`: `{a}` and `{b}`",
                        node.name
                    ),
                    "a PLP runs one instance at a time, and a second start while it runs is a visible `start_conflict`: use a separate PLP in each branch, or join the branches (`Join::All`) before the node that runs it",
                );
            }
        }
    }
}

struct Walker<'g> {
    g: &'g ControlGraph,
    idx: HashMap<&'g str, usize>,
    stamp: Vec<u32>,
    generation: u32,
}

impl<'g> Walker<'g> {
    fn new(g: &'g ControlGraph) -> Walker<'g> {
        Walker {
            g,
            idx: node_index(g),
            stamp: vec![0; g.nodes.len()],
            generation: 0,
        }
    }

    /// Visits the nodes reachable from `start`, not entering `stop` nodes
    /// (those are passed to `on_stop`) and calling `on_visit` on the others;
    /// `None` when the budget runs out.
    fn walk(
        &mut self,
        start: usize,
        budget: &mut usize,
        stop: &dyn Fn(usize) -> bool,
        on_stop: &mut dyn FnMut(usize),
        on_visit: &mut dyn FnMut(usize),
    ) -> Option<()> {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.generation = 1;
        }
        let generation = self.generation;
        let mut stack = vec![start];
        while let Some(i) = stack.pop() {
            if self.stamp[i] == generation {
                continue;
            }
            self.stamp[i] = generation;
            *budget = budget.checked_sub(1)?;
            if stop(i) {
                on_stop(i);
                continue;
            }
            on_visit(i);
            for s in self.g.nodes[i].successors() {
                if let Some(&j) = self.idx.get(s)
                    && self.stamp[j] != generation
                {
                    stack.push(j);
                }
            }
        }
        Some(())
    }

    /// The PLPs started by two branches of the concurrent node `c`, each with
    /// the first two branches (their target names) that start it.
    fn shared_plps(
        &mut self,
        c: usize,
        starts: &[(usize, &'g str)],
        budget: &mut usize,
    ) -> Option<Vec<(&'g str, (&'g str, &'g str))>> {
        let g = self.g;
        // 1-2: the join points every branch reaches.
        let mut joins: Option<HashSet<usize>> = None;
        for &(s, _) in starts {
            let mut reached = HashSet::default();
            let is_all = |i: usize| i == c || g.nodes[i].join == Join::All;
            self.walk(
                s,
                budget,
                &is_all,
                &mut |i| {
                    if i != c {
                        reached.insert(i);
                    }
                },
                &mut |_| {},
            )?;
            joins = Some(match joins {
                None => reached,
                Some(j) => j.intersection(&reached).copied().collect(),
            });
        }
        let joins = joins.unwrap_or_default();
        // 3-4: the PLPs of each branch up to the join points.
        let mut owner: HashMap<&'g str, usize> = HashMap::default();
        let mut shared: Vec<(&'g str, (&'g str, &'g str))> = Vec::new();
        let mut reported: HashSet<&'g str> = HashSet::default();
        for (b, &(s, name)) in starts.iter().enumerate() {
            let mut plps: Vec<&'g str> = Vec::new();
            let stop = |i: usize| i == c || joins.contains(&i);
            self.walk(s, budget, &stop, &mut |_| {}, &mut |i| {
                plps.extend(g.nodes[i].runs().iter().map(|r| r.plp.as_str()));
            })?;
            for p in plps {
                match owner.get(p) {
                    None => {
                        owner.insert(p, b);
                    }
                    Some(&first) if first != b => {
                        if reported.insert(p) {
                            shared.push((p, (starts[first].1, name)));
                        }
                    }
                    Some(_) => {}
                }
            }
        }
        Some(shared)
    }
}
