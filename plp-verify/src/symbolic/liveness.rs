//! Liveness: `E[] p` (and through it `A<> p = ¬E[] ¬p` and `p --> q`) by a
//! depth-first search over the zone graph restricted to `p`.
//!
//! `E[] p` holds when some maximal path stays in `p` (UPPAAL's definition,
//! `uppaal-format.md` §5.1). The search keeps, for every successor, only the
//! part of its zone where `p` holds, and reports a witness when it finds
//!
//! - a **cycle**: a successor that includes a state on the DFS stack (the
//!   stacked state is simulated by its descendant, so the path from one to
//!   the other repeats for ever);
//! - a state where **time diverges within `p`**: delays are allowed and the
//!   zone (with the invariants) has no upper bound on any clock;
//! - a **deadlocked** valuation: no action is possible now or after any
//!   delay, so the path ends there.
//!
//! As in UPPAAL, a cycle counts whether or not time progresses along it
//! (Zeno cycles are witnesses; the networks translation produces have none,
//! since every loop of a PLP passes a clock lower bound). A successor
//! included in a state that was fully explored without a witness is pruned
//! (sound: that state simulates it). For predicates with clock constraints
//! the restriction intersects the delay-closed zone with `p`, which is exact
//! when `p`'s clock part is convex along delays (a single upper or lower bound,
//! or an interval).

use plp_core::diagnostic::Diagnostic;

use super::dbm::Dbm;
use super::explorer::{Budget, Inserted, NONE, Passed};
use super::satisfy::deadlock_zone;
use super::successor::{Engine, Succ, SymState};

/// Restricts a state to the predicate: the pieces of its zone where it holds.
pub type Restrict<'r> = dyn FnMut(&Engine<'_>, &SymState) -> Result<Vec<Dbm>, Diagnostic> + 'r;

/// How a witness of `E[] p` ends.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Ending {
    /// The last state loops back to the state at this index of the path.
    Cycle(usize),
    /// Time can diverge in the last state.
    TimeDiverges,
    /// The last state has a deadlocked valuation.
    Deadlock,
}

/// A witness of `E[] p`: states (indices into the liveness table) and how it ends.
#[derive(Debug, Clone, PartialEq)]
pub struct Lasso {
    /// The path.
    pub path: Vec<u32>,
    /// How it ends.
    pub ending: Ending,
}

/// The result of an `E[]` search.
#[derive(Debug, Clone, PartialEq)]
pub enum LiveOutcome {
    /// A witness.
    Witness(Lasso),
    /// No witness from the given start states.
    None,
    /// A limit was hit.
    Limit(String),
}

struct Frame {
    idx: u32,
    succs: Vec<SymState>,
    next: usize,
}

/// Terminal checks and p-restricted successors of a state.
fn expand(
    eng: &mut Engine<'_>,
    s: &SymState,
    restrict: &mut Restrict<'_>,
    buf: &mut Vec<Succ>,
) -> Result<(Option<Ending>, Vec<SymState>), Diagnostic> {
    buf.clear();
    eng.successors(s, buf)?;
    if eng.delay_allowed(s.disc, s.active) && s.zone.is_unbounded() {
        return Ok((Some(Ending::TimeDiverges), Vec::new()));
    }
    let enabling: Vec<Dbm> = buf.iter().map(|x| x.enabling.clone()).collect();
    if !deadlock_zone(eng, s, &enabling).is_empty() {
        return Ok((Some(Ending::Deadlock), Vec::new()));
    }
    let mut out = Vec::new();
    for sc in buf.drain(..) {
        for z in restrict(eng, &sc.state)? {
            out.push(SymState {
                disc: sc.state.disc,
                active: sc.state.active,
                zone: z,
            });
        }
    }
    Ok((None, out))
}

/// Searches for a maximal path within `p` from each start state
/// (already restricted to `p`). `table` may be reused across calls (for `-->`):
/// states marked done stay valid.
///
/// # Errors
/// Runtime errors of the model.
pub fn eg(
    eng: &mut Engine<'_>,
    table: &mut Passed,
    starts: Vec<SymState>,
    restrict: &mut Restrict<'_>,
    budget: &mut Budget,
    stored_before: u64,
) -> Result<LiveOutcome, Diagnostic> {
    let mut buf = Vec::new();
    for st in starts {
        if table.bucket(st.disc).any(|i| {
            table.entries[i as usize].done
                && st.zone.is_subset_of(&table.entries[i as usize].state.zone)
        }) {
            continue;
        }
        let Inserted::New(root) = insert_plain(table, st.clone(), NONE) else {
            continue;
        };
        budget.stats.stored += 1;
        let (end, succs) = expand(eng, &st, restrict, &mut buf)?;
        budget.stats.explored += 1;
        if let Some(ending) = end {
            return Ok(LiveOutcome::Witness(Lasso {
                path: vec![root],
                ending,
            }));
        }
        table.entries[root as usize].on_stack = true;
        let mut stack = vec![Frame {
            idx: root,
            succs,
            next: 0,
        }];
        while let Some(top) = stack.last_mut() {
            if top.next >= top.succs.len() {
                let i = top.idx;
                table.entries[i as usize].on_stack = false;
                table.entries[i as usize].done = true;
                stack.pop();
                continue;
            }
            let s = top.succs[top.next].clone();
            top.next += 1;
            let parent = top.idx;
            // A cycle: a stacked state that the successor includes.
            let mut cycle_to = None;
            let mut pruned = false;
            for i in table.bucket(s.disc) {
                let e = &table.entries[i as usize];
                if e.on_stack && e.state.zone.is_subset_of(&s.zone) {
                    cycle_to = Some(i);
                    break;
                }
                if e.done && s.zone.is_subset_of(&e.state.zone) {
                    pruned = true;
                }
            }
            if let Some(t) = cycle_to {
                let path: Vec<u32> = stack.iter().map(|f| f.idx).collect();
                let at = path.iter().position(|&x| x == t).unwrap_or(0);
                return Ok(LiveOutcome::Witness(Lasso {
                    path,
                    ending: Ending::Cycle(at),
                }));
            }
            if pruned {
                continue;
            }
            let Inserted::New(j) = insert_plain(table, s.clone(), parent) else {
                continue;
            };
            budget.stats.stored += 1;
            let (end, succs) = expand(eng, &s, restrict, &mut buf)?;
            budget.stats.explored += 1;
            if let Some(ending) = end {
                let mut path: Vec<u32> = stack.iter().map(|f| f.idx).collect();
                path.push(j);
                return Ok(LiveOutcome::Witness(Lasso { path, ending }));
            }
            table.entries[j as usize].on_stack = true;
            stack.push(Frame {
                idx: j,
                succs,
                next: 0,
            });
            let stored = stored_before + table.len() as u64;
            let depth = stack.len();
            if let Some(msg) = budget.check(stored, || {
                eng.heap_bytes() + table.heap_bytes() + depth * 64 + eng.sys.heap_bytes()
            }) {
                return Ok(LiveOutcome::Limit(msg));
            }
        }
    }
    Ok(LiveOutcome::None)
}

/// Inserts without inclusion merging (liveness needs every distinct state),
/// dropping only exact duplicates of states that are not on the stack.
fn insert_plain(table: &mut Passed, s: SymState, parent: u32) -> Inserted {
    for i in table.bucket(s.disc) {
        let e = &table.entries[i as usize];
        if e.state.zone == s.zone && !e.on_stack {
            return Inserted::Included(i);
        }
    }
    table.insert_unchecked(s, parent)
}
