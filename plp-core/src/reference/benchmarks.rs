//! The paper's two benchmark families, exactly as the original generators
//! (`create_tree.py`, `multiply_ptas.py`) write them: the same names with the
//! same counters, the same probabilities, runtimes, goals and counts.
//!
//! - [`tree`]: a full binary tree of probabilistic nodes of height H whose
//!   2^H leaves are the paper's Fig. 6 sub-graph ("comprehensive test");
//!   4·2^H PLPs and 7·2^H − 1 nodes.
//! - [`sequence`]: one launcher running N achieve PLPs in a row
//!   ("scalability test"); N PLPs and 1 node.
//!
//! Both build in time linear in their size (H = 13 and N = 90,000 give about
//! 90,000 automata each).
//!
//! ```
//! use plp_core::reference::benchmarks;
//! let s = benchmarks::sequence(10)?;
//! assert_eq!(s.plps.len(), 10);
//! assert!((benchmarks::sequence_reach_probability(10) - 0.990045).abs() < 1e-6);
//! # Ok::<(), plp_core::Diagnostics>(())
//! ```

use crate::builder::ControlGraphBuilder;
use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};
use crate::expr::{Assignment, Expr};
use crate::model::{ControlGraph, Distribution, Plp, System};

/// The largest tree height [`tree`] builds: 2^16 leaves, about 720,000
/// automata (the paper went up to 13).
///
/// ```
/// use plp_core::reference::benchmarks::{tree, MAX_TREE_HEIGHT};
/// assert!(tree(MAX_TREE_HEIGHT + 1).is_err());
/// ```
pub const MAX_TREE_HEIGHT: u32 = 16;

/// The longest sequence [`sequence`] builds.
///
/// ```
/// use plp_core::reference::benchmarks::{sequence, MAX_SEQUENCE_LENGTH};
/// assert!(sequence(MAX_SEQUENCE_LENGTH + 1).is_err());
/// ```
pub const MAX_SEQUENCE_LENGTH: u32 = 1_000_000;

/// The probability tree of height `h` ("comprehensive test", the paper's
/// Fig. 6 leaves), exactly as `create_tree.py` writes it.
///
/// Names carry an 8-digit counter. The root is `node_probability_00000000`;
/// each probabilistic node takes the next two free counters for its children
/// (left then right, depth first), branching 0.5 / 0.5; the bottom level's
/// children are `node_concurrent_<c>`. Then, leaf by leaf in that order, with
/// a running counter `k` starting after the tree (and advancing by 9):
///
/// - `node_concurrent_<c>` starts `node_sequential_maintain_<k>` (runs
///   `maintain_<k+1>`, no next) and `node_sequential_observe_<k+2>` (runs
///   `observe_<k+3>`, then `node_condition_<k+4>`);
/// - `node_condition_<k+4>`: `observe_goal_<k+3>` → `node_sequential_achieve_true_<k+5>`
///   (runs `achieve_true_<k+7>`), `!observe_goal_<k+3>` →
///   `node_sequential_achieve_false_<k+6>` (runs `achieve_false_<k+8>`), both
///   terminal.
///
/// PLPs: `maintain_<i>` keeps `maintaining_<i>` (initially true), with success
/// termination `maintain_termination_success_<i>` and failure termination
/// `maintain_termination_failure_<i>` (both stay false), runtime U[4.2, 5],
/// success 1; `observe_<i>` writes the boolean `observe_goal_<i>` with no
/// ground truth (a free choice), correct with 1, runtime U[1, 2];
/// `achieve_true_<i>` needs `maintain_<k+1>` in parallel, goal `direction =
/// 0`, success 0.9, failure mode `collision` 0.1 (which sets
/// `collision_alert`), runtimes U[1, 2] / U[0, 1]; `achieve_false_<i>` the same
/// with goal `direction = 1`, success 0.999 and `collision` 0.001. Variables:
/// per leaf `maintaining_<i>`, `maintain_termination_success_<i>`,
/// `maintain_termination_failure_<i>`, then `direction` ∈ 0..=1 (0) and
/// `collision_alert` (false), then per leaf `observe_goal_<i>` (false). Every
/// node joins `any`, nothing waits. The graph is named `tree`.
///
/// Two choices where the original is silent or different: the maintained
/// variables `maintaining_<i>` start **true** (the original's configuration
/// says FALSE, but its translation never reads a maintained condition, and
/// `initially_true` says the condition holds), and `h = 0` is a single leaf
/// whose `node_concurrent_00000000` is the root (the original script writes
/// no graph at all then); both keep the counts 4·2^H PLPs and 7·2^H − 1 nodes.
///
/// # Errors
/// A [`Code::TooLarge`] diagnostic when `h > MAX_TREE_HEIGHT`.
///
/// ```
/// use plp_core::reference::benchmarks::tree;
/// let s = tree(1)?;
/// let g = &s.graphs[0];
/// assert_eq!(g.root, "node_probability_00000000");
/// assert!(g.node("node_condition_00000007").is_some());
/// assert!(s.plp("achieve_false_00000020").is_some());
/// # Ok::<(), plp_core::Diagnostics>(())
/// ```
pub fn tree(h: u32) -> Result<System, Diagnostics> {
    if h > MAX_TREE_HEIGHT {
        return Err(Diagnostic::error(
            Code::TooLarge,
            format!("a probability tree of height {h} is too large to build"),
        )
        .at(ModelPath::root())
        .with_help(format!("use a height of at most {MAX_TREE_HEIGHT}"))
        .into());
    }
    let mut graph = ControlGraph::builder("tree").root(if h == 0 {
        name("node_concurrent", 0)
    } else {
        name("node_probability", 0)
    });
    let mut leaves = Vec::with_capacity(1 << h);
    let mut counter = 1;
    if h == 0 {
        leaves.push(0);
    } else {
        graph = probability_tree(graph, h, 0, &mut counter, &mut leaves);
    }

    let leaf_count = leaves.len();
    let mut system = System::builder(format!("tree_{h}")).doc(format!(
        "The paper's probability tree of height {h} (comprehensive test)."
    ));
    let bases: Vec<u64> = (0..leaf_count as u64).map(|j| counter + 9 * j).collect();
    for &k in &bases {
        let m = k + 1;
        system = system
            .bool_var(name("maintaining", m), true)
            .bool_var(name("maintain_termination_success", m), false)
            .bool_var(name("maintain_termination_failure", m), false);
    }
    system = system
        .int_var("direction", 0..=1, 0)
        .bool_var("collision_alert", false);
    for &k in &bases {
        system = system.bool_var(name("observe_goal", k + 3), false);
    }

    let leaf_plps = LeafPlps::new();
    for (&leaf, &k) in leaves.iter().zip(&bases) {
        graph = leaf_nodes(graph, leaf, k);
        system = leaf_plps.add(system, k);
    }
    system.graph(graph).build()
}

/// `prefix_<i>` with the tree's 8-digit counter.
fn name(prefix: &str, i: u64) -> String {
    format!("{prefix}_{i:08}")
}

/// `create_probability_tree`: the node `index` of height `depth`, children
/// first reserved then built left to right, depth first.
fn probability_tree(
    graph: ControlGraphBuilder,
    depth: u32,
    index: u64,
    free: &mut u64,
    leaves: &mut Vec<u64>,
) -> ControlGraphBuilder {
    let (left, right) = (*free, *free + 1);
    *free += 2;
    let child = if depth == 1 {
        leaves.extend([left, right]);
        "node_concurrent"
    } else {
        "node_probability"
    };
    let graph = graph.probabilistic(name("node_probability", index), |p| {
        p.branch(
            Decimal::new(5, 1).unwrap_or(Decimal::ZERO),
            name(child, left),
        )
        .branch(
            Decimal::new(5, 1).unwrap_or(Decimal::ZERO),
            name(child, right),
        )
    });
    if depth == 1 {
        return graph;
    }
    let graph = probability_tree(graph, depth - 1, left, free, leaves);
    probability_tree(graph, depth - 1, right, free, leaves)
}

/// The six nodes of one leaf (Fig. 6), counters from `k`.
fn leaf_nodes(graph: ControlGraphBuilder, leaf: u64, k: u64) -> ControlGraphBuilder {
    let observed = Expr::var(name("observe_goal", k + 3));
    graph
        .concurrent(name("node_concurrent", leaf), |c| {
            c.target(name("node_sequential_maintain", k))
                .target(name("node_sequential_observe", k + 2))
        })
        .launcher(name("node_sequential_maintain", k), |l| {
            l.run(name("maintain", k + 1))
        })
        .launcher(name("node_sequential_observe", k + 2), |l| {
            l.run(name("observe", k + 3))
                .then(name("node_condition", k + 4))
        })
        .conditional(name("node_condition", k + 4), |c| {
            c.branch(
                observed.clone(),
                name("node_sequential_achieve_true", k + 5),
            )
            .branch(observed.not(), name("node_sequential_achieve_false", k + 6))
        })
        .launcher(name("node_sequential_achieve_true", k + 5), |l| {
            l.run(name("achieve_true", k + 7))
        })
        .launcher(name("node_sequential_achieve_false", k + 6), |l| {
            l.run(name("achieve_false", k + 8))
        })
}

/// What every leaf's PLPs share, built once.
struct LeafPlps {
    direction_left: Assignment,
    direction_right: Assignment,
    collision: Assignment,
    p_true: Decimal,
    p_true_fail: Decimal,
    p_false: Decimal,
    p_false_fail: Decimal,
}

impl LeafPlps {
    fn new() -> LeafPlps {
        let d = |m: i128, s: u32| Decimal::new(m, s).unwrap_or(Decimal::ZERO);
        LeafPlps {
            direction_left: Assignment::new("direction", 0),
            direction_right: Assignment::new("direction", 1),
            collision: Assignment::new("collision_alert", true),
            p_true: d(9, 1),
            p_true_fail: d(1, 1),
            p_false: d(999, 3),
            p_false_fail: d(1, 3),
        }
    }

    /// The four PLPs of the leaf with counter base `k`.
    fn add(&self, system: crate::builder::SystemBuilder, k: u64) -> crate::builder::SystemBuilder {
        let maintain = name("maintain", k + 1);
        let achieve = |plp: String, goal: &Assignment, success: Decimal, failure: Decimal| {
            Plp::achieve(plp)
                .parallel_with(maintain.clone())
                .goal(goal)
                .success(success)
                .failure_mode_with("collision", |m| {
                    m.probability(failure).effect(&self.collision)
                })
                .runtime(Distribution::uniform(1.0, 2.0))
                .failure_runtime(Distribution::uniform(0.0, 1.0))
        };
        system
            .plp(
                Plp::maintain(maintain.clone())
                    .maintained(Expr::var(name("maintaining", k + 1)))
                    .initially_true()
                    .success_termination(Expr::var(name("maintain_termination_success", k + 1)))
                    .failure_termination(Expr::var(name("maintain_termination_failure", k + 1)))
                    .runtime(Distribution::uniform(4.2, 5.0)),
            )
            .plp(
                Plp::observe(name("observe", k + 3))
                    .output(name("observe_goal", k + 3))
                    .correct(Decimal::ONE)
                    .runtime(Distribution::uniform(1.0, 2.0)),
            )
            .plp(achieve(
                name("achieve_true", k + 7),
                &self.direction_left,
                self.p_true,
                self.p_true_fail,
            ))
            .plp(achieve(
                name("achieve_false", k + 8),
                &self.direction_right,
                self.p_false,
                self.p_false_fail,
            ))
    }
}

/// How many PLPs [`tree`]`(h)` has: 4·2^h.
///
/// ```
/// assert_eq!(plp_core::reference::benchmarks::tree_plp_count(6), 256);
/// ```
pub fn tree_plp_count(h: u32) -> u64 {
    4u64.checked_shl(h).unwrap_or(u64::MAX)
}

/// How many control nodes [`tree`]`(h)` has: 7·2^h − 1.
///
/// ```
/// assert_eq!(plp_core::reference::benchmarks::tree_node_count(6), 447);
/// ```
pub fn tree_node_count(h: u32) -> u64 {
    7u64.checked_shl(h).map_or(u64::MAX, |n| n - 1)
}

/// How many automata [`tree`]`(h)` translates to (one per PLP and per node):
/// 11·2^h − 1, so 703 for h = 6 and 90,111 for h = 13.
///
/// ```
/// use plp_core::reference::benchmarks::tree_automata_count;
/// assert_eq!(tree_automata_count(6), 703);
/// assert_eq!(tree_automata_count(13), 90_111);
/// ```
pub fn tree_automata_count(h: u32) -> u64 {
    11u64.checked_shl(h).map_or(u64::MAX, |n| n - 1)
}

/// The exact probability of `Pr[<=100](<> direction == 1)` on [`tree`]`(h)`,
/// whatever `h`: **0.4995** = 0.5 (the leaf observes `false`) × 0.999 (its
/// `achieve_false` succeeds). Every maintain outlasts observe + achieve (at
/// most 4 < 4.2), so the parallel requirement always holds, and everything is
/// over by time 2 + 2 + 5 < 100. `E<> direction == 1` is satisfied.
///
/// ```
/// use plp_core::reference::benchmarks::tree_direction_one_probability;
/// assert_eq!(tree_direction_one_probability(6), 0.4995);
/// ```
pub fn tree_direction_one_probability(h: u32) -> f64 {
    let _ = h;
    0.4995
}

/// The name of the last leaf's `achieve_false` PLP in [`tree`]`(h)`
/// (`achieve_false_00000020` for h = 1).
///
/// ```
/// use plp_core::reference::benchmarks::tree_last_achieve_false;
/// assert_eq!(tree_last_achieve_false(1), "achieve_false_00000020");
/// ```
pub fn tree_last_achieve_false(h: u32) -> String {
    // Counters 0 ..= 2^(h+1) - 2 name the tree; the leaves follow, 9 each.
    let leaves = 1u64.checked_shl(h).unwrap_or(0);
    let after_tree = if h == 0 { 1 } else { 2 * leaves - 1 };
    name("achieve_false", after_tree + 9 * (leaves.max(1) - 1) + 8)
}

/// The exact probability that the last leaf's `achieve_false` of [`tree`]`(h)`
/// succeeds: 2^−h × 0.5 × 0.999 (its `E<>` is satisfied).
///
/// ```
/// use plp_core::reference::benchmarks::tree_last_leaf_success_probability;
/// assert!((tree_last_leaf_success_probability(1) - 0.24975).abs() < 1e-15);
/// ```
pub fn tree_last_leaf_success_probability(h: u32) -> f64 {
    0.5f64.powf(f64::from(h)) * 0.4995
}

/// One launcher running `n` achieve PLPs in a row ("scalability test"),
/// exactly as `multiply_ptas.py` writes it: the root `node_sequential_00001`
/// (join `any`, no waits) runs `move_forward_00001` … `move_forward_<n>`
/// (5-digit counters, from 1) in order. Each `move_forward_<i>` has goal
/// `moved = true`, success 0.999, failure mode `collision` 0.001 (which sets
/// `collision_alert`), runtime U[1, 2] given success and U[0, 1] given
/// failure. Variables: `moved` and `collision_alert`, both false. The graph
/// is named `sequence`.
///
/// # Errors
/// A [`Code::EmptyNode`] diagnostic for `n = 0` (a launcher must run
/// something); a [`Code::TooLarge`] one above [`MAX_SEQUENCE_LENGTH`].
///
/// ```
/// use plp_core::reference::benchmarks::sequence;
/// let s = sequence(3)?;
/// assert_eq!(s.plps[2].name, "move_forward_00003");
/// assert_eq!(s.graphs[0].nodes[0].name, "node_sequential_00001");
/// # Ok::<(), plp_core::Diagnostics>(())
/// ```
pub fn sequence(n: u32) -> Result<System, Diagnostics> {
    if n == 0 {
        return Err(
            Diagnostic::error(Code::EmptyNode, "a sequence of 0 PLPs runs nothing")
                .at(ModelPath::root())
                .with_help("use a length of at least 1")
                .into(),
        );
    }
    if n > MAX_SEQUENCE_LENGTH {
        return Err(Diagnostic::error(
            Code::TooLarge,
            format!("a sequence of {n} PLPs is too large to build"),
        )
        .at(ModelPath::root())
        .with_help(format!("use a length of at most {MAX_SEQUENCE_LENGTH}"))
        .into());
    }
    let moved = Assignment::new("moved", true);
    let collision = Assignment::new("collision_alert", true);
    let success = Decimal::new(999, 3).unwrap_or(Decimal::ZERO);
    let failure = Decimal::new(1, 3).unwrap_or(Decimal::ZERO);
    let names: Vec<String> = (1..=n).map(|i| format!("move_forward_{i:05}")).collect();
    let plps = names.iter().map(|plp| {
        Plp::achieve(plp.clone())
            .goal(&moved)
            .success(success)
            .failure_mode_with("collision", |m| m.probability(failure).effect(&collision))
            .runtime(Distribution::uniform(1.0, 2.0))
            .failure_runtime(Distribution::uniform(0.0, 1.0))
    });
    let system = System::builder(format!("sequence_{n}"))
        .doc(format!(
            "The paper's sequence of {n} PLPs (scalability test)."
        ))
        .bool_var("moved", false)
        .bool_var("collision_alert", false)
        .plps(plps);
    let graph = ControlGraph::builder("sequence").launcher("node_sequential_00001", |mut l| {
        for plp in names {
            l = l.run(plp);
        }
        l
    });
    system.graph(graph).build()
}

/// The exact probability that [`sequence`]`(n)` finishes
/// (`Pr[<=3*n](<> node_sequential_00001.done)`): 0.999^n (n = 10: 0.990045…,
/// n = 700: 0.496411…; benchmarks.md says 0.49631, a typo). Each PLP takes at most 2, so the bound `3n` loses nothing.
///
/// ```
/// use plp_core::reference::benchmarks::sequence_reach_probability;
/// assert!((sequence_reach_probability(700) - 0.496411).abs() < 1e-6);
/// ```
pub fn sequence_reach_probability(n: u32) -> f64 {
    0.999f64.powf(f64::from(n))
}

/// The time bound of the sequence's probability query, `3n` time units.
///
/// ```
/// assert_eq!(plp_core::reference::benchmarks::sequence_time_bound(700), 2100.0);
/// ```
pub fn sequence_time_bound(n: u32) -> f64 {
    3.0 * f64::from(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn last_achieve_false_name_matches_the_built_tree() {
        for h in 0..=4 {
            let s = tree(h).expect("tree builds");
            let last = s.plps.last().expect("plps").name.clone();
            assert_eq!(last, tree_last_achieve_false(h), "h = {h}");
        }
    }
}
