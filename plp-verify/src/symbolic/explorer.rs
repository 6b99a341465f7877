//! The passed/waiting list and reachability: breadth- or depth-first
//! exploration of the zone graph with inclusion checking per discrete state.
//!
//! States are kept in one table ([`Passed`]); states with the same discrete
//! part are chained in a bucket found by the discrete state's root id (equal
//! ids are equal location and variable vectors, see [`super::store`]). A new
//! state included in a stored one is dropped; stored states included in the
//! new one are marked *covered* and are neither expanded nor compared again.
//! Every stored state remembers its parent, so a witness is the chain of
//! parents; the transitions are recomputed from it ([`super::trace`]).
//!
//! Limits on stored states, estimated memory and time are checked every few
//! hundred expansions; hitting one ends the search with [`Outcome::Limit`]
//! and the statistics gathered so far.

use std::collections::VecDeque;
use std::time::Instant;

use plp_core::diagnostic::Diagnostic;
use serde::{Deserialize, Serialize};

use super::store::FxMap;
use super::successor::{Engine, Succ, SymState};

/// Search order.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Order {
    /// Breadth-first: witnesses are shortest in transitions.
    #[default]
    Bfs,
    /// Depth-first.
    Dfs,
}

/// Resource limits of a search.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Limits {
    /// Stop after storing this many states.
    pub max_states: Option<u64>,
    /// Stop when the memory estimate exceeds this many bytes.
    pub max_memory: Option<u64>,
    /// Stop after this many seconds.
    pub max_seconds: Option<f64>,
}

/// Counters of a search.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// States whose successors were computed.
    pub explored: u64,
    /// States stored (passed and waiting, including later covered ones).
    pub stored: u64,
    /// Largest memory estimate seen, in bytes.
    pub peak_memory: u64,
    /// States expanded with an ample set of the partial-order reduction.
    #[serde(default)]
    pub reduced: u64,
}

/// No parent.
pub const NONE: u32 = u32::MAX;

/// A stored state.
#[derive(Debug, Clone)]
pub struct Entry {
    /// The state.
    pub state: SymState,
    /// The state it was first reached from ([`NONE`] for an initial state).
    pub parent: u32,
    /// Next entry with the same discrete state.
    next: u32,
    /// Covered by a larger zone: not expanded, not compared.
    pub covered: bool,
    /// Liveness: on the DFS stack.
    pub on_stack: bool,
    /// Liveness: fully explored without a witness.
    pub done: bool,
    /// Reachability: its successors have been computed.
    pub expanded: bool,
}

/// The passed/waiting table.
#[derive(Debug, Default)]
pub struct Passed {
    /// All stored states.
    pub entries: Vec<Entry>,
    buckets: FxMap<u32, u32>,
    zone_bytes: usize,
}

/// What [`Passed::insert`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inserted {
    /// Stored under this index.
    New(u32),
    /// Included in the stored state with this index.
    Included(u32),
}

impl Passed {
    /// Inserts with inclusion checking (`cover`: mark stored subsets covered).
    pub fn insert(&mut self, state: SymState, parent: u32, cover: bool) -> Inserted {
        let head = self.buckets.get(&state.disc).copied().unwrap_or(NONE);
        let mut i = head;
        while i != NONE {
            let e = &self.entries[i as usize];
            if !e.covered && state.zone.is_subset_of(&e.state.zone) {
                return Inserted::Included(i);
            }
            i = e.next;
        }
        if cover {
            let mut i = head;
            while i != NONE {
                let e = &mut self.entries[i as usize];
                if !e.covered && e.state.zone.is_subset_of(&state.zone) {
                    e.covered = true;
                }
                i = e.next;
            }
        }
        let id = u32::try_from(self.entries.len()).unwrap_or(NONE);
        self.zone_bytes += state.zone.heap_bytes();
        self.buckets.insert(state.disc, id);
        self.entries.push(Entry {
            state,
            parent,
            next: head,
            covered: false,
            on_stack: false,
            done: false,
            expanded: false,
        });
        Inserted::New(id)
    }

    /// Stores a state without any inclusion check.
    pub fn insert_unchecked(&mut self, state: SymState, parent: u32) -> Inserted {
        let head = self.buckets.get(&state.disc).copied().unwrap_or(NONE);
        let id = u32::try_from(self.entries.len()).unwrap_or(NONE);
        self.zone_bytes += state.zone.heap_bytes();
        self.buckets.insert(state.disc, id);
        self.entries.push(Entry {
            state,
            parent,
            next: head,
            covered: false,
            on_stack: false,
            done: false,
            expanded: false,
        });
        Inserted::New(id)
    }

    /// Whether a state is included in a stored, uncovered state whose
    /// successors have been computed (the cycle proviso of the reduction).
    pub fn included_in_expanded(&self, state: &SymState) -> bool {
        self.bucket(state.disc).any(|i| {
            let e = &self.entries[i as usize];
            e.expanded && !e.covered && state.zone.is_subset_of(&e.state.zone)
        })
    }

    /// The stored states with a discrete state, newest first.
    pub fn bucket(&self, disc: u32) -> impl Iterator<Item = u32> + '_ {
        let mut i = self.buckets.get(&disc).copied().unwrap_or(NONE);
        std::iter::from_fn(move || {
            if i == NONE {
                return None;
            }
            let cur = i;
            i = self.entries[i as usize].next;
            Some(cur)
        })
    }

    /// The chain of states from an initial state to `i`.
    pub fn path_to(&self, mut i: u32) -> Vec<u32> {
        let mut out = Vec::new();
        while i != NONE && (i as usize) < self.entries.len() && out.len() <= self.entries.len() {
            out.push(i);
            i = self.entries[i as usize].parent;
        }
        out.reverse();
        out
    }

    /// Bytes held, approximately.
    pub fn heap_bytes(&self) -> usize {
        self.entries.capacity() * std::mem::size_of::<Entry>()
            + self.buckets.capacity() * 12
            + self.zone_bytes
    }

    /// Number of stored states.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

/// How a search ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// A goal state (the index in [`Passed`], and the part of its zone where the goal holds).
    Found(u32, super::dbm::Dbm),
    /// The whole reachable zone graph was explored without a goal.
    Exhausted,
    /// A limit was hit.
    Limit(String),
}

/// Limit bookkeeping shared by the searches.
#[derive(Debug)]
pub struct Budget {
    /// The limits.
    pub limits: Limits,
    /// When the search started.
    pub started: Instant,
    /// Counters.
    pub stats: Stats,
    tick: u32,
}

impl Budget {
    /// A budget starting now.
    pub fn new(limits: Limits) -> Budget {
        Budget {
            limits,
            started: Instant::now(),
            stats: Stats::default(),
            tick: 0,
        }
    }

    /// Records memory and checks the limits (cheaply, every 256 calls).
    pub fn check(&mut self, stored: u64, memory: impl FnOnce() -> usize) -> Option<String> {
        self.tick = self.tick.wrapping_add(1);
        if let Some(m) = self.limits.max_states
            && stored > m
        {
            return Some(format!(
                "state limit reached: {stored} states stored (limit {m})"
            ));
        }
        if !self.tick.is_multiple_of(256) {
            return None;
        }
        let mem = memory() as u64;
        self.stats.peak_memory = self.stats.peak_memory.max(mem);
        if let Some(m) = self.limits.max_memory
            && mem > m
        {
            return Some(format!(
                "memory limit reached: about {} MB in use (limit {} MB)",
                mem >> 20,
                m >> 20
            ));
        }
        if let Some(t) = self.limits.max_seconds {
            let el = self.started.elapsed().as_secs_f64();
            if el > t {
                return Some(format!("time limit reached after {el:.1} s (limit {t} s)"));
            }
        }
        None
    }
}

/// A goal test: the part of a state's zone where the goal holds (empty: not a
/// goal); `enabling` are the zones of the state's transitions when the test
/// needs them (for `deadlock`).
pub type Goal<'g> = dyn FnMut(&Engine<'_>, &SymState, Option<&[Succ]>) -> Result<Vec<super::dbm::Dbm>, Diagnostic>
    + 'g;

/// Explores the zone graph from the initial state until `goal` holds somewhere.
///
/// With `goal_needs_successors`, the goal is tested when a state is expanded
/// (it needs the state's transitions); otherwise when it is stored (so BFS
/// stops at the first, shallowest goal state).
///
/// # Errors
/// Runtime errors of the model.
pub fn reach(
    eng: &mut Engine<'_>,
    passed: &mut Passed,
    order: Order,
    goal: &mut Goal<'_>,
    goal_needs_successors: bool,
    budget: &mut Budget,
) -> Result<Outcome, Diagnostic> {
    let init = eng.initial()?;
    let mut waiting: VecDeque<u32> = VecDeque::new();
    let first = match passed.insert(init, NONE, true) {
        Inserted::New(i) => i,
        Inserted::Included(i) => i,
    };
    budget.stats.stored = passed.len() as u64;
    if !goal_needs_successors {
        let hit = goal(eng, &passed.entries[first as usize].state, None)?;
        if let Some(z) = hit.into_iter().next() {
            return Ok(Outcome::Found(first, z));
        }
    }
    waiting.push_back(first);
    let mut succs: Vec<Succ> = Vec::new();
    loop {
        let next = match order {
            Order::Bfs => waiting.pop_front(),
            Order::Dfs => waiting.pop_back(),
        };
        let Some(i) = next else {
            return Ok(Outcome::Exhausted);
        };
        if passed.entries[i as usize].covered {
            continue;
        }
        passed.entries[i as usize].expanded = true;
        let s = passed.entries[i as usize].state.clone();
        succs.clear();
        if eng.ample(&s, &mut succs)? {
            if succs.iter().any(|x| passed.included_in_expanded(&x.state)) {
                // Cycle proviso: an ample successor closes a cycle; expand in full.
                if let Some(r) = eng.reduction.as_mut() {
                    r.stats.proviso += 1;
                }
                succs.clear();
                eng.successors(&s, &mut succs)?;
            } else {
                budget.stats.reduced += 1;
            }
        }
        budget.stats.explored += 1;
        if goal_needs_successors {
            let hit = goal(eng, &s, Some(&succs))?;
            if let Some(z) = hit.into_iter().next() {
                return Ok(Outcome::Found(i, z));
            }
        }
        for sc in succs.drain(..) {
            if let Inserted::New(j) = passed.insert(sc.state, i, true) {
                budget.stats.stored += 1;
                if !goal_needs_successors {
                    let hit = goal(eng, &passed.entries[j as usize].state, None)?;
                    if let Some(z) = hit.into_iter().next() {
                        return Ok(Outcome::Found(j, z));
                    }
                }
                waiting.push_back(j);
            }
        }
        let stored = budget.stats.stored;
        let wl = waiting.len();
        if let Some(msg) = budget.check(stored, || {
            eng.heap_bytes() + passed.heap_bytes() + wl * 4 + eng.sys.heap_bytes()
        }) {
            return Ok(Outcome::Limit(msg));
        }
    }
}
