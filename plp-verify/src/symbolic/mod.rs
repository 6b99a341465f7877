//! Symbolic (zone-based) model checking of [`plp_core::ir::Network`]s with
//! UPPAAL's semantics: exhaustive answers to `E<> p`, `A[] p`, `E[] p`,
//! `A<> p`, `p --> q` and `deadlock`, with witness and counterexample traces.
//!
//! The engine is built for the paper's largest systems (90,000 automata):
//! scale comes from structure, not brute force. Reachability (`E<>`, `A[]`)
//! explores, where several automata sit in committed locations, only the
//! moves of one of them when they provably commute with everything else
//! that can happen in the same instant ([`reduction`]; switched off with
//! [`SymbolicChecker::reduction`]`(false)` or `--no-reduction`, and never
//! used for liveness).
//!
//! | module | what it holds |
//! |---|---|
//! | [`dbm`] | difference-bound matrices over a sparse clock set: closure, delay, reset, guards, inclusion, subtraction, LU extrapolation |
//! | [`system`] | the compiled network: live (active) clocks per location, which automata can move, receivers per channel, extrapolation constants, the symbolic fragment check |
//! | [`store`] | hash-consed persistent arrays: a discrete state (locations + variables) is one root id, sharing unchanged parts |
//! | [`successor`] | symbolic states and action successors (committed/urgent locations, broadcast, branchpoints, invariants) |
//! | [`satisfy`] | where a state predicate holds in a zone (clock constraints, `deadlock`) |
//! | [`reduction`] | partial-order reduction of zero-time committed steps for `E<>` / `A[]`: ample sets, phase closure, safe counters, cycle proviso |
//! | [`explorer`] | passed/waiting list with inclusion, BFS/DFS reachability, limits |
//! | [`liveness`] | `E[]` by DFS with cycle, time-divergence and deadlock detection |
//! | [`trace`] | traces as data, exact replay with global time windows, printing in user terms |
//! | [`checker`] | [`SymbolicChecker`]: options, queries, results |
//!
//! ```
//! use plp_core::reference::benchmarks;
//! use plp_core::translate::translate;
//! use plp_verify::symbolic::{Order, SymbolicChecker};
//! let t = translate(&benchmarks::sequence(5).unwrap()).unwrap();
//! let r = SymbolicChecker::new(&t.network)
//!     .order(Order::Dfs)
//!     .check_str("E<> node_sequential_00001.done")
//!     .unwrap();
//! assert_eq!(r.satisfied, Some(true));
//! assert_eq!(r.trace.unwrap().steps.last().unwrap().moves[0].automaton, "node_sequential_00001");
//! ```

pub mod checker;
pub mod dbm;
pub mod explorer;
pub mod liveness;
pub mod reduction;
pub mod satisfy;
pub mod store;
pub mod successor;
pub mod system;
pub mod trace;

use plp_core::diagnostic::Diagnostics;
use plp_core::ir::Network;

pub use checker::{SymbolicChecker, SymbolicOptions, SymbolicResult};
pub use explorer::{Limits, Order};
pub use trace::{SymbolicTrace, TraceEnd, TraceMove, TraceStep, Window};

/// Answers one query for a benchmark table: `(states stored, seconds, satisfied)`.
///
/// ```
/// let t = plp_core::translate::translate(&plp_core::reference::benchmarks::sequence(3).unwrap()).unwrap();
/// let (states, secs, ok) = plp_verify::symbolic::bench(&t.network, "E<> node_sequential_00001.done", plp_verify::symbolic::Order::Bfs).unwrap();
/// assert!(states > 0 && secs >= 0.0 && ok == Some(true));
/// ```
///
/// # Errors
/// As [`SymbolicChecker::check`].
pub fn bench(
    net: &Network,
    query: &str,
    order: Order,
) -> Result<(u64, f64, Option<bool>), Diagnostics> {
    let r = SymbolicChecker::new(net)
        .order(order)
        .trace(false)
        .check_str(query)?;
    Ok((r.states_stored, r.seconds, r.satisfied))
}
