//! The stochastic simulator: UPPAAL-SMC semantics over the compiled network,
//! stepping one discrete transition at a time.
//!
//! # Semantics
//!
//! - Every automaton in a **normal** location draws a delay: uniform between
//!   the earliest moment one of its own-move edges (no sync, or a send) is
//!   enabled and the location's invariant bound; when the invariant gives no
//!   bound, the earliest enabling moment plus an exponential delay with the
//!   location's rate. The shortest delay wins the race; exact ties (zero
//!   delays, equal deterministic delays) are broken uniformly among all the
//!   automata due at that instant.
//! - The winner takes one of its enabled own-move edges uniformly. A send
//!   `c!` drags along every other automaton that has an enabled `c?` edge
//!   (one per receiver, uniformly if several). All guards are evaluated in
//!   the source state; the sender's updates run first, then each receiver's
//!   in automaton order. Edges into branchpoints continue along a weighted
//!   choice (exact `u64` weights) until a location is reached.
//! - **Urgent** and **committed** locations take no time; while any
//!   automaton is in a committed location only edges leaving committed
//!   locations may fire. Receive-only edges never fire on their own.
//! - If the drawn moment falls in a gap where no edge is enabled (edges
//!   enabled in disjoint windows), the automaton draws again from there.
//! - Clocks are `f64`; a clock is stored as the time of its last reset, so
//!   time passing costs nothing.
//!
//! # Cost
//!
//! A step costs in proportion to the automata that move or whose enabling
//! window reads something that changed — never to the network size. Delays
//! live in a binary heap of per-automaton next-move times with lazy
//! deletion (a version per automaton). When a variable or shared clock
//! changes, only the automata sitting in a location that reads it are
//! re-examined, and one whose window did not change keeps its earlier
//! sample: for a uniform window that is the same distribution as a fresh
//! draw conditioned on not having fired yet, and exponential delays are
//! memoryless. An automaton idle in a location whose edges are all receives
//! is never scheduled.
//!
//! # Abnormal runs
//!
//! Time-locks (an invariant, or an urgent/committed location, forces leaving
//! but no edge can be taken), Zeno runs (more than a limit of transitions
//! without time advancing), runtime errors of updates and guards, and
//! deadlocks in time (nobody will ever move again) end the run with a
//! [`RunEnd`] saying so.

use std::collections::BinaryHeap;

use plp_core::ir::eval::{EvalError, NoRandom, apply_update, eval};
use plp_core::ir::{AutomatonId, ClockId, LocationId, LocationKind, Network, Node, Update};
use serde::{Deserialize, Serialize};

use crate::predicate::StateView;
use crate::rng::SimRng;
use crate::sim_network::{Atom, EdgeM, LiteralUpdate, Num, Receiver, SendChan, SimNetwork, Target};

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum RunEnd {
    /// The bound of the query was reached (time, clock or steps).
    Bound {
        /// The time at the end.
        time: f64,
    },
    /// The observed property was decided and the run stopped early.
    Decided {
        /// The time of the decision.
        time: f64,
    },
    /// No automaton will ever move again (a deadlock in time); the state
    /// stays as it is until the bound.
    Deadlock {
        /// The time of the last transition.
        time: f64,
    },
    /// An invariant or an urgent/committed location forces leaving, but no
    /// edge can be taken.
    TimeLock {
        /// The automaton that cannot leave.
        automaton: String,
        /// Its location.
        location: String,
        /// When time stops.
        time: f64,
    },
    /// Too many transitions without time advancing.
    Zeno {
        /// The time that stopped advancing.
        time: f64,
        /// How many transitions happened at that time.
        steps: u64,
    },
    /// The run made its maximal number of transitions.
    StepLimit {
        /// The time then.
        time: f64,
        /// The limit.
        steps: u64,
    },
    /// A runtime error (division by zero, out-of-range assignment, …).
    Error {
        /// What went wrong, and where.
        message: String,
        /// When.
        time: f64,
    },
}

impl RunEnd {
    /// The time at which the run ended.
    pub fn time(&self) -> f64 {
        match self {
            RunEnd::Bound { time }
            | RunEnd::Decided { time }
            | RunEnd::Deadlock { time }
            | RunEnd::TimeLock { time, .. }
            | RunEnd::Zeno { time, .. }
            | RunEnd::StepLimit { time, .. }
            | RunEnd::Error { time, .. } => *time,
        }
    }
}

impl std::fmt::Display for RunEnd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunEnd::Bound { time } => write!(f, "bound reached at time {time}"),
            RunEnd::Decided { time } => write!(f, "property decided at time {time}"),
            RunEnd::Deadlock { time } => {
                write!(f, "deadlock in time: nothing can move after time {time}")
            }
            RunEnd::TimeLock {
                automaton,
                location,
                time,
            } => write!(f, "time-lock in {automaton}.{location} at time {time}"),
            RunEnd::Zeno { time, steps } => write!(
                f,
                "Zeno run: {steps} transitions without time advancing at time {time}"
            ),
            RunEnd::StepLimit { time, steps } => {
                write!(
                    f,
                    "step limit of {steps} transitions reached at time {time}"
                )
            }
            RunEnd::Error { message, time } => write!(f, "runtime error at time {time}: {message}"),
        }
    }
}

/// What bounds a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Horizon {
    /// Global time `<= T`.
    Time(f64),
    /// The clock's value `<= C` (re-read after every transition, resets move it).
    Clock(u32, f64),
    /// At most this many transitions.
    Steps(u64),
}

/// Limits against runaway runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Limits {
    pub zeno: u64,
    pub max_steps: u64,
}

/// Watches a run; every method may stop it (`Ok(false)`).
pub(crate) trait Observer {
    /// The initial state.
    fn start(&mut self, s: &Sim<'_>) -> Result<bool, EvalError>;
    /// Time is about to pass from `s.now` to `t` (called only when it advances).
    fn before_delay(&mut self, s: &Sim<'_>, t: f64) -> Result<bool, EvalError>;
    /// A transition has happened; `s.moved()` and `s.written()` say what changed.
    fn after_step(&mut self, s: &Sim<'_>) -> Result<bool, EvalError>;
    /// The run ends at time `t` (the state is frozen from `s.now` to `t`).
    fn end(&mut self, s: &Sim<'_>, t: f64, end: &RunEnd);
    /// Whether it reads `s.fired()` (only then are fired edges recorded).
    fn reads_fired(&self) -> bool {
        false
    }
}

/// The schedule of one automaton (for keeping samples when nothing changed).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Sched {
    Idle,
    /// Zero delay (urgent or committed location with an enabled edge).
    Now,
    /// Must leave by `deadline`, but no edge can be taken.
    Blocked(f64),
    Uniform(f64, f64),
    Exp(f64),
}

#[derive(Debug, Clone, Copy)]
struct Ev {
    t: f64,
    aut: u32,
    ver: u32,
}

impl PartialEq for Ev {
    fn eq(&self, o: &Ev) -> bool {
        self.cmp(o) == std::cmp::Ordering::Equal
    }
}
impl Eq for Ev {}
impl PartialOrd for Ev {
    fn partial_cmp(&self, o: &Ev) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Ev {
    /// Reversed: the heap pops the earliest event.
    fn cmp(&self, o: &Ev) -> std::cmp::Ordering {
        o.t.total_cmp(&self.t).then(o.aut.cmp(&self.aut))
    }
}

/// Why a step could not complete.
enum Stop {
    TimeLock(u32, f64),
    Error(String),
}

/// The simulator's state for one run at a time (reused across runs).
pub(crate) struct Sim<'m> {
    pub(crate) m: &'m SimNetwork,
    pub(crate) net: &'m Network,
    pub(crate) now: f64,
    pub(crate) cur: Vec<u32>,
    pub(crate) ints: Vec<i64>,
    pub(crate) doubles: Vec<f64>,
    pub(crate) off: Vec<f64>,
    pub(crate) rng: SimRng,
    pub(crate) steps: u64,
    ver: Vec<u32>,
    sched: Vec<Sched>,
    heap: BinaryHeap<Ev>,
    deadlines: BinaryHeap<Ev>,
    committed: usize,
    ready: Vec<u32>,
    ready_pos: Vec<u32>,
    stamp: Vec<u32>,
    cur_stamp: u32,
    enabled: Vec<u32>,
    cand: Vec<u32>,
    recv_buf: Vec<(u32, u32)>,
    moved: Vec<u32>,
    written: Vec<u32>,
    fired: Vec<(u32, u32)>,
    /// Whether `fired` is kept (the observer of the run reads it).
    record_fired: bool,
    tied: Vec<Ev>,
    /// Automata whose location or schedule changed in this run (reset lazily).
    touched: Vec<u32>,
    is_touched: Vec<bool>,
    /// Clocks reset in this run.
    touched_clocks: Vec<u32>,
    clock_touched: Vec<bool>,
}

const ABSENT: u32 = u32::MAX;

impl<'m> Sim<'m> {
    pub(crate) fn new(m: &'m SimNetwork, net: &'m Network) -> Sim<'m> {
        let n = m.auts.len();
        Sim {
            m,
            net,
            now: 0.0,
            cur: m.auts.iter().map(|a| a.initial).collect(),
            ints: m.init_ints.clone(),
            doubles: m.init_doubles.clone(),
            off: vec![0.0; m.nclocks],
            rng: SimRng::for_run(0, 0),
            steps: 0,
            ver: vec![0; n],
            sched: vec![Sched::Idle; n],
            heap: BinaryHeap::new(),
            deadlines: BinaryHeap::new(),
            committed: 0,
            ready: Vec::new(),
            ready_pos: vec![ABSENT; n],
            stamp: vec![0; n],
            cur_stamp: 0,
            enabled: Vec::new(),
            cand: Vec::new(),
            recv_buf: Vec::new(),
            moved: Vec::new(),
            written: Vec::new(),
            fired: Vec::new(),
            record_fired: false,
            tied: Vec::new(),
            touched: Vec::new(),
            is_touched: vec![false; n],
            touched_clocks: Vec::new(),
            clock_touched: vec![false; m.nclocks],
        }
    }

    /// The automata that moved in the last transition (sender first).
    pub(crate) fn moved(&self) -> &[u32] {
        &self.moved
    }

    /// The dependency keys written in the last transition (variables, then `nvars + clock`).
    pub(crate) fn written(&self) -> &[u32] {
        &self.written
    }

    /// The edges taken in the last transition, `(automaton, global edge)`, in
    /// order; kept only for an observer that [`Observer::reads_fired`].
    pub(crate) fn fired(&self) -> &[(u32, u32)] {
        &self.fired
    }

    /// A view of the state at time `t >= now` (nothing moves in between).
    pub(crate) fn at(&self, t: f64) -> View<'_, 'm> {
        View { s: self, t }
    }

    fn reset(&mut self, seed: u64, run: u64) {
        let m = self.m;
        self.rng = SimRng::for_run(seed, run);
        self.now = 0.0;
        self.steps = 0;
        // Only what the last run touched differs from the initial state.
        for &a in &self.touched {
            let i = a as usize;
            if let (Some(c), Some(init)) = (self.cur.get_mut(i), m.auts.get(i)) {
                *c = init.initial;
            }
            if let Some(s) = self.sched.get_mut(i) {
                *s = Sched::Idle;
            }
            if let Some(t) = self.is_touched.get_mut(i) {
                *t = false;
            }
        }
        self.touched.clear();
        for &c in &self.touched_clocks {
            if let Some(o) = self.off.get_mut(c as usize) {
                *o = 0.0;
            }
            if let Some(t) = self.clock_touched.get_mut(c as usize) {
                *t = false;
            }
        }
        self.touched_clocks.clear();
        self.ints.copy_from_slice(&m.init_ints);
        self.doubles.copy_from_slice(&m.init_doubles);
        self.heap.clear();
        self.deadlines.clear();
        for &a in &self.ready {
            if let Some(p) = self.ready_pos.get_mut(a as usize) {
                *p = ABSENT;
            }
        }
        self.ready.clear();
        self.committed = m
            .active_init
            .iter()
            .filter(|&&a| self.kind_of(a) == LocationKind::Committed)
            .count();
        self.moved.clear();
        self.written.clear();
        self.fired.clear();
    }

    #[inline]
    fn kind_of(&self, a: u32) -> LocationKind {
        self.cur
            .get(a as usize)
            .and_then(|&l| self.m.locs.get(l as usize))
            .map_or(LocationKind::Normal, |l| l.kind)
    }

    #[inline(always)]
    fn bound(&self, n: &Num) -> Result<f64, EvalError> {
        match n {
            Num::Const(c) => Ok(*c),
            Num::Expr(e) => {
                let env = self.m.layout.env(&self.ints, &self.doubles);
                Ok(eval(e, &env, &mut NoRandom)?.as_f64())
            }
        }
    }

    #[inline(always)]
    fn off(&self, c: u32) -> f64 {
        self.off.get(c as usize).copied().unwrap_or(0.0)
    }

    /// The window of absolute times in which an edge is enabled:
    /// `(lo, lo_strict, hi, hi_strict)`, or `None` when never (data guard false).
    #[inline(always)]
    fn window(&self, e: &EdgeM) -> Result<Option<(f64, bool, f64, bool)>, EvalError> {
        if let Some(tests) = &e.tests {
            if !tests.iter().all(|t| t.holds(&self.ints)) {
                return Ok(None);
            }
        } else if let Some(d) = &e.data {
            let env = self.m.layout.env(&self.ints, &self.doubles);
            if !eval(d, &env, &mut NoRandom)?.as_bool() {
                return Ok(None);
            }
        }
        self.atoms_window(&e.atoms)
    }

    #[inline(always)]
    fn atoms_window(&self, atoms: &[Atom]) -> Result<Option<(f64, bool, f64, bool)>, EvalError> {
        let (mut lo, mut ls, mut hi, mut hs) = (f64::NEG_INFINITY, false, f64::INFINITY, false);
        for at in atoms {
            let b = self.bound(&at.bound)?;
            match (at.lhs, at.rhs) {
                (Some(x), None) => {
                    let h = self.off(x) + b;
                    if h < hi || (h == hi && at.strict) {
                        hi = h;
                        hs = at.strict;
                    }
                }
                (None, Some(y)) => {
                    let l = self.off(y) - b;
                    if l > lo || (l == lo && at.strict) {
                        lo = l;
                        ls = at.strict;
                    }
                }
                (Some(x), Some(y)) => {
                    let d = self.off(y) - self.off(x);
                    if !(d < b || (d == b && !at.strict)) {
                        return Ok(None);
                    }
                }
                (None, None) => {
                    if !(0.0 < b || (b == 0.0 && !at.strict)) {
                        return Ok(None);
                    }
                }
            }
        }
        if lo < hi || (lo == hi && !ls && !hs) {
            Ok(Some((lo, ls, hi, hs)))
        } else {
            Ok(None)
        }
    }

    #[inline(always)]
    fn enabled_now(&self, e: &EdgeM) -> Result<bool, EvalError> {
        let t = self.now;
        Ok(match self.window(e)? {
            None => false,
            Some((lo, ls, hi, hs)) => (lo < t || (lo == t && !ls)) && (t < hi || (t == hi && !hs)),
        })
    }

    fn error_text(&self, err: EvalError, aut: u32, edge: Option<u32>) -> String {
        let what = match (err, &self.rng.bad_draw) {
            (EvalError::IllTyped, Some(msg)) => msg.clone(),
            (e, _) => self.describe_error(e),
        };
        let a = self.net.automata().get(aut as usize);
        let name = a.map_or("?", |a| a.name());
        match (edge.and_then(|e| self.m.edges.get(e as usize)), a) {
            (Some(e), Some(a)) => {
                let (src, tgt) = match a.edges().get(e.local.index()) {
                    Some(x) => (a.node_name(x.source), a.node_name(x.target)),
                    None => ("?".into(), "?".into()),
                };
                format!("{what} on edge {name}.{src} → {name}.{tgt}")
            }
            _ => {
                let loc = self.loc_name(aut);
                format!("{what} in {name}.{loc}")
            }
        }
    }

    fn describe_error(&self, e: EvalError) -> String {
        match e {
            EvalError::ValueOutOfRange { var, value } => {
                let name = self.net.var_name(var).unwrap_or("?");
                let range = self
                    .net
                    .var_decl(var)
                    .and_then(|d| d.kind.range())
                    .map_or(String::new(), |(lo, hi)| format!(" [{lo}, {hi}]"));
                format!("value {value} is outside the range{range} of `{name}`")
            }
            EvalError::IndexOutOfRange { var, index } => {
                format!(
                    "index {index} is outside array `{}`",
                    self.net.var_name(var).unwrap_or("?")
                )
            }
            EvalError::NegativeClock(c) => {
                format!(
                    "clock `{}` reset to a negative value",
                    self.net.clock_name(c).unwrap_or("?")
                )
            }
            other => other.to_string(),
        }
    }

    pub(crate) fn loc_name(&self, aut: u32) -> String {
        let (_, l) = self
            .cur
            .get(aut as usize)
            .map_or((0, 0), |&gl| self.m.local_loc(gl));
        self.net
            .automata()
            .get(aut as usize)
            .and_then(|a| a.locations().get(l as usize))
            .map_or_else(|| "?".to_owned(), |l| l.name().to_owned())
    }

    fn remove_ready(&mut self, a: u32) {
        let Some(&p) = self.ready_pos.get(a as usize) else {
            return;
        };
        if p == ABSENT {
            return;
        }
        self.ready.swap_remove(p as usize);
        if let Some(&moved) = self.ready.get(p as usize) {
            self.ready_pos[moved as usize] = p;
        }
        self.ready_pos[a as usize] = ABSENT;
    }

    fn push_ready(&mut self, a: u32) {
        if self.ready_pos.get(a as usize) == Some(&ABSENT) {
            self.ready_pos[a as usize] = u32::try_from(self.ready.len()).unwrap_or(ABSENT);
            self.ready.push(a);
        }
    }

    fn push_event(&mut self, t: f64, a: u32) {
        let ver = self.ver[a as usize];
        self.heap.push(Ev { t, aut: a, ver });
        if self.heap.len() > 2 * self.cur.len() + 1024 {
            let ver = &self.ver;
            self.heap
                .retain(|e| ver.get(e.aut as usize) == Some(&e.ver));
        }
    }

    /// Recomputes the schedule of automaton `a` in its current location.
    /// `moved`: it just entered the location (always draw afresh).
    fn reschedule(&mut self, a: u32, moved: bool) -> Result<(), Stop> {
        let m = self.m;
        let gl = self.cur[a as usize];
        let Some(loc) = m.locs.get(gl as usize) else {
            return Err(Stop::Error("invalid location".into()));
        };
        let new = if loc.idle {
            Sched::Idle
        } else {
            let inv = match self.atoms_window(&loc.inv) {
                Ok(Some((_, _, hi, _))) => hi,
                Ok(None) => return Err(Stop::TimeLock(a, self.now)),
                Err(e) => return Err(Stop::Error(self.error_text(e, a, None))),
            };
            if inv < self.now {
                return Err(Stop::TimeLock(a, self.now));
            }
            let (s, e) = loc.own;
            match loc.kind {
                LocationKind::Urgent | LocationKind::Committed => {
                    let mut any = false;
                    for i in s..e {
                        let ge = m.own[i as usize];
                        let edge = &m.edges[ge as usize];
                        match self.enabled_now(edge) {
                            Ok(true) => {
                                any = true;
                                break;
                            }
                            Ok(false) => {}
                            Err(err) => return Err(Stop::Error(self.error_text(err, a, Some(ge)))),
                        }
                    }
                    if any {
                        Sched::Now
                    } else {
                        Sched::Blocked(self.now)
                    }
                }
                LocationKind::Normal => {
                    let mut earliest = f64::INFINITY;
                    for i in s..e {
                        let ge = m.own[i as usize];
                        let edge = &m.edges[ge as usize];
                        match self.window(edge) {
                            Ok(Some((lo, ls, hi, hs))) => {
                                let l = lo.max(self.now);
                                let ok_hi = l < hi || (l == hi && !hs && !(ls && l == lo));
                                if ok_hi && l <= inv && lo < earliest {
                                    earliest = lo;
                                }
                            }
                            Ok(None) => {}
                            Err(err) => return Err(Stop::Error(self.error_text(err, a, Some(ge)))),
                        }
                    }
                    if earliest == f64::INFINITY {
                        if inv.is_finite() {
                            Sched::Blocked(inv)
                        } else {
                            Sched::Idle
                        }
                    } else if inv.is_finite() {
                        Sched::Uniform(earliest, inv)
                    } else {
                        Sched::Exp(earliest)
                    }
                }
            }
        };
        let ai = a as usize;
        if !moved && self.sched[ai] == new {
            return Ok(());
        }
        self.sched[ai] = new;
        self.touch(a);
        self.ver[ai] = self.ver[ai].wrapping_add(1);
        self.remove_ready(a);
        let committed = loc.kind == LocationKind::Committed;
        match new {
            Sched::Idle => {}
            Sched::Now if committed => self.push_ready(a),
            Sched::Now => self.push_event(self.now, a),
            Sched::Blocked(d) => {
                let ver = self.ver[ai];
                self.deadlines.push(Ev { t: d, aut: a, ver });
            }
            Sched::Uniform(lo, hi) => {
                let t = self.rng.uniform(lo.max(self.now), hi);
                self.push_event(t, a);
            }
            Sched::Exp(lo) => {
                let rate = loc.rate;
                let d = self.rng.exp1() / rate;
                self.push_event(lo.max(self.now) + d, a);
            }
        }
        Ok(())
    }

    /// Resets clock `c` to `v` now.
    #[inline]
    fn reset_clock(&mut self, c: u32, v: f64) {
        if let Some(o) = self.off.get_mut(c as usize) {
            *o = self.now - v;
        }
        if let Some(t) = self.clock_touched.get_mut(c as usize)
            && !*t
        {
            *t = true;
            self.touched_clocks.push(c);
        }
    }

    fn apply_edge(&mut self, ge: u32) -> Result<(), Stop> {
        let m = self.m;
        let e = &m.edges[ge as usize];
        match &e.literal {
            Some(literal) => self.apply_literal(literal),
            None => self.apply_updates(ge)?,
        }
        self.written.extend_from_slice(&e.writes);
        if self.record_fired {
            self.fired.push((e.aut, ge));
        }
        Ok(())
    }

    /// Runs precompiled literal updates.
    #[inline]
    fn apply_literal(&mut self, literal: &[LiteralUpdate]) {
        for u in literal {
            match *u {
                LiteralUpdate::Store { at, value } => {
                    if let Some(x) = self.ints.get_mut(at as usize) {
                        *x = value;
                    }
                }
                LiteralUpdate::Reset { clock, value } => self.reset_clock(clock, value),
            }
        }
    }

    /// Runs the updates of edge `ge` through the evaluator.
    fn apply_updates(&mut self, ge: u32) -> Result<(), Stop> {
        let m = self.m;
        let e = &m.edges[ge as usize];
        for u in e.updates.iter() {
            let r = match u {
                Update::Reset { clock, value } => {
                    let env = m.layout.env(&self.ints, &self.doubles);
                    match eval(value, &env, &mut self.rng).map(|v| v.as_int()) {
                        Ok(Some(v)) if v >= 0 => {
                            self.reset_clock(clock.0, v as f64);
                            Ok(())
                        }
                        Ok(Some(_)) => Err(EvalError::NegativeClock(*clock)),
                        Ok(None) => Err(EvalError::IllTyped),
                        Err(err) => Err(err),
                    }
                }
                Update::Assign { .. } => apply_update(
                    u,
                    &m.layout,
                    &mut self.ints,
                    &mut self.doubles,
                    &mut [],
                    &mut self.rng,
                ),
            };
            if let Err(err) = r {
                return Err(Stop::Error(self.error_text(err, e.aut, Some(ge))));
            }
        }
        Ok(())
    }

    /// Follows branchpoints from `target` to a location, applying branch updates.
    #[inline(always)]
    fn follow(&mut self, aut: u32, target: Target) -> Result<u32, Stop> {
        match target {
            Target::Loc(l) => Ok(l),
            bp @ Target::Bp(_) => self.follow_branchpoints(aut, bp),
        }
    }

    /// [`Sim::follow`] from a branchpoint.
    fn follow_branchpoints(&mut self, aut: u32, mut target: Target) -> Result<u32, Stop> {
        let m = self.m;
        for _ in 0..10_000 {
            match target {
                Target::Loc(l) => return Ok(l),
                Target::Bp(b) => {
                    let Some(bp) = m.bps.get(b as usize) else {
                        return Err(Stop::Error("dangling branchpoint".into()));
                    };
                    let r = self.rng.below_u64(bp.total);
                    let idx = bp.edges.partition_point(|&(_, cum)| cum <= r);
                    let Some(&(ge, _)) = bp.edges.get(idx) else {
                        return Err(Stop::Error(self.error_text(EvalError::IllTyped, aut, None)));
                    };
                    self.apply_edge(ge)?;
                    target = m.edges[ge as usize].target;
                }
            }
        }
        Err(Stop::Error(format!(
            "{}: more than 10,000 branchpoints in a row (a branchpoint cycle)",
            self.net
                .automata()
                .get(aut as usize)
                .map_or("?", |a| a.name())
        )))
    }

    #[inline]
    fn touch(&mut self, a: u32) {
        if let Some(t) = self.is_touched.get_mut(a as usize)
            && !*t
        {
            *t = true;
            self.touched.push(a);
        }
    }

    #[inline]
    fn set_loc(&mut self, a: u32, l: u32) {
        self.touch(a);
        let locs = &self.m.locs;
        let Some(c) = self.cur.get_mut(a as usize) else {
            return;
        };
        let was = locs
            .get(*c as usize)
            .is_some_and(|x| x.kind == LocationKind::Committed);
        let is = locs
            .get(l as usize)
            .is_some_and(|x| x.kind == LocationKind::Committed);
        *c = l;
        self.committed = (self.committed + usize::from(is)).saturating_sub(usize::from(was));
    }

    /// Fires automaton `a` at `now`. `Ok(false)`: it had no enabled edge (drew again).
    fn fire(&mut self, a: u32) -> Result<bool, Stop> {
        let Some(ge) = self.pick_own_edge(a)? else {
            self.reschedule(a, true)?;
            return Ok(false);
        };
        // Receivers, in the source state.
        let mut recv = std::mem::take(&mut self.recv_buf);
        recv.clear();
        let result = self
            .pick_receivers(a, ge, &mut recv)
            .and_then(|()| self.apply_moves(a, ge, &recv));
        self.recv_buf = recv;
        result?;
        self.reschedule_affected()?;
        self.steps += 1;
        Ok(true)
    }

    /// The own edge of `a` to fire at `now`, drawn uniformly among its enabled
    /// edges; `None` if none is enabled.
    #[inline(always)]
    fn pick_own_edge(&mut self, a: u32) -> Result<Option<u32>, Stop> {
        let m = self.m;
        let gl = self.cur[a as usize];
        let (s, e) = m.locs[gl as usize].own;
        if e == s + 1 {
            // One own edge (the common case): no list to build.
            let ge = m.own[s as usize];
            return match self.enabled_now(&m.edges[ge as usize]) {
                Ok(true) => Ok(Some(ge)),
                Ok(false) => Ok(None),
                Err(err) => Err(Stop::Error(self.error_text(err, a, Some(ge)))),
            };
        }
        let mut enabled = std::mem::take(&mut self.enabled);
        enabled.clear();
        for i in s..e {
            let ge = m.own[i as usize];
            match self.enabled_now(&m.edges[ge as usize]) {
                Ok(true) => enabled.push(ge),
                Ok(false) => {}
                Err(err) => {
                    self.enabled = enabled;
                    return Err(Stop::Error(self.error_text(err, a, Some(ge))));
                }
            }
        }
        let ge = if enabled.is_empty() {
            None
        } else {
            Some(enabled[self.rng.below(enabled.len())])
        };
        self.enabled = enabled;
        Ok(ge)
    }

    /// The flat channel index the send `ch` of edge `ge` (of sender `a`) is on,
    /// evaluating a computed array index in the current state.
    #[inline(always)]
    fn send_channel(&self, ch: &SendChan, a: u32, ge: u32) -> Result<u32, Stop> {
        let (base, len, index) = match ch {
            SendChan::Fixed(k) => return Ok(*k),
            SendChan::Dynamic { base, len, index } => (*base, *len, index),
        };
        let env = self.m.layout.env(&self.ints, &self.doubles);
        let v = match eval(index, &env, &mut NoRandom) {
            Ok(v) => v,
            Err(err) => return Err(Stop::Error(self.error_text(err, a, Some(ge)))),
        };
        match v.as_int().and_then(|i| u32::try_from(i).ok()) {
            Some(i) if i < len => Ok(base + i),
            _ => Err(Stop::Error(self.error_text(
                EvalError::IndexOutOfRange {
                    var: plp_core::ir::VarId(u32::MAX),
                    index: v.as_int().unwrap_or(-1),
                },
                a,
                Some(ge),
            ))),
        }
    }

    /// Fills `recv` with the receivers of edge `ge`'s send (if it sends), in
    /// automaton order: for each other automaton waiting on the channel with an
    /// enabled receiving edge, one such edge drawn uniformly.
    #[inline(always)]
    fn pick_receivers(&mut self, a: u32, ge: u32, recv: &mut Vec<(u32, u32)>) -> Result<(), Stop> {
        let m = self.m;
        let Some(ch) = &m.edges[ge as usize].send else {
            return Ok(());
        };
        let k = self.send_channel(ch, a, ge)?;
        let Some(list) = m.recv.get(k as usize) else {
            return Ok(());
        };
        let mut cand = std::mem::take(&mut self.cand);
        for r in list {
            if r.aut == a || self.cur[r.aut as usize] != r.loc {
                continue;
            }
            if let Err(stop) = self.receiving_edges(r, &mut cand) {
                self.cand = cand;
                return Err(stop);
            }
            if !cand.is_empty() {
                let pick = cand[self.rng.below(cand.len())];
                recv.push((r.aut, pick));
            }
        }
        self.cand = cand;
        Ok(())
    }

    /// Fills `cand` with the edges of receiver `r` that can receive now.
    #[inline(always)]
    fn receiving_edges(&self, r: &Receiver, cand: &mut Vec<u32>) -> Result<(), Stop> {
        cand.clear();
        for &re in r.edges.iter() {
            match self.can_receive(r, re) {
                Ok(true) => cand.push(re),
                Ok(false) => {}
                Err(err) => return Err(Stop::Error(self.error_text(err, r.aut, Some(re)))),
            }
        }
        Ok(())
    }

    /// Whether edge `re` of receiver `r` can receive now: its computed channel
    /// index (if any) is `r`'s element and it is enabled.
    #[inline(always)]
    fn can_receive(&self, r: &Receiver, re: u32) -> Result<bool, EvalError> {
        let redge = &self.m.edges[re as usize];
        if let Some(ix) = &redge.recv_index {
            let env = self.m.layout.env(&self.ints, &self.doubles);
            let i = eval(ix, &env, &mut NoRandom)?.as_int();
            if i != Some(i64::from(r.elem)) {
                return Ok(false);
            }
        }
        self.enabled_now(redge)
    }

    /// Applies the sender's edge `ge`, then each receiver's in automaton order,
    /// moving each automaton to its edge's target.
    #[inline(always)]
    fn apply_moves(&mut self, a: u32, ge: u32, recv: &[(u32, u32)]) -> Result<(), Stop> {
        self.moved.clear();
        self.written.clear();
        self.fired.clear();
        self.take_edge(a, ge)?;
        for &(b, re) in recv {
            self.take_edge(b, re)?;
        }
        Ok(())
    }

    /// Applies edge `ge` of automaton `a` and moves `a` to the edge's target.
    #[inline(always)]
    fn take_edge(&mut self, a: u32, ge: u32) -> Result<(), Stop> {
        self.apply_edge(ge)?;
        let l = self.follow(a, self.m.edges[ge as usize].target)?;
        self.set_loc(a, l);
        self.moved.push(a);
        Ok(())
    }

    /// Re-schedules what moved, then what reads what changed: each automaton
    /// once per step.
    #[inline(always)]
    fn reschedule_affected(&mut self) -> Result<(), Stop> {
        let stamp = self.next_stamp();
        let moved = std::mem::take(&mut self.moved);
        for &b in &moved {
            self.stamp[b as usize] = stamp;
        }
        let res = moved.iter().try_for_each(|&b| self.reschedule(b, true));
        self.moved = moved;
        res?;
        let written = std::mem::take(&mut self.written);
        let res = self.reschedule_readers(&written, stamp);
        self.written = written;
        res
    }

    /// A fresh stamp for this step's re-scheduled automata (all stamps clear
    /// when the counter wraps).
    #[inline(always)]
    fn next_stamp(&mut self) -> u32 {
        self.cur_stamp = self.cur_stamp.wrapping_add(1);
        if self.cur_stamp == 0 {
            self.stamp.fill(0);
            self.cur_stamp = 1;
        }
        self.cur_stamp
    }

    /// Re-schedules each automaton not stamped `stamp` whose current location
    /// reads a variable or clock in `written`, stamping it.
    #[inline(always)]
    fn reschedule_readers(&mut self, written: &[u32], stamp: u32) -> Result<(), Stop> {
        let m = self.m;
        for &k in written {
            let Some(readers) = m.deps.get(k as usize) else {
                continue;
            };
            for &rl in readers {
                let b = m.locs[rl as usize].aut;
                if self.cur[b as usize] == rl && self.stamp[b as usize] != stamp {
                    self.stamp[b as usize] = stamp;
                    self.reschedule(b, false)?;
                }
            }
        }
        Ok(())
    }

    fn stop_to_end(&self, s: Stop) -> RunEnd {
        match s {
            Stop::TimeLock(a, t) => RunEnd::TimeLock {
                automaton: self
                    .net
                    .automata()
                    .get(a as usize)
                    .map_or_else(|| "?".to_owned(), |x| x.name().to_owned()),
                location: self.loc_name(a),
                time: t,
            },
            Stop::Error(message) => RunEnd::Error {
                message,
                time: self.now,
            },
        }
    }

    fn horizon_time(&self, h: Horizon) -> f64 {
        match h {
            Horizon::Time(t) => t,
            Horizon::Clock(c, limit) => self.off(c) + limit,
            Horizon::Steps(_) => f64::INFINITY,
        }
    }

    fn peek_valid(heap: &mut BinaryHeap<Ev>, ver: &[u32]) -> Option<Ev> {
        while let Some(top) = heap.peek() {
            if ver.get(top.aut as usize) == Some(&top.ver) {
                return Some(*top);
            }
            heap.pop();
        }
        None
    }

    /// Among all events at exactly the time of `ev` (zero delays of urgent
    /// locations, equal deterministic delays), picks one uniformly; the
    /// others go back. (Drawing a tie-break key with each delay would not
    /// do: a key kept from an earlier race is biased.)
    fn break_tie(&mut self, ev: Ev) -> Ev {
        match Self::peek_valid(&mut self.heap, &self.ver) {
            Some(n) if n.t == ev.t => {}
            _ => return ev,
        }
        let mut tied = std::mem::take(&mut self.tied);
        tied.clear();
        tied.push(ev);
        while let Some(n) = Self::peek_valid(&mut self.heap, &self.ver) {
            if n.t != ev.t {
                break;
            }
            self.heap.pop();
            tied.push(n);
        }
        let pick = tied.swap_remove(self.rng.below(tied.len()));
        for e in tied.drain(..) {
            self.heap.push(e);
        }
        self.tied = tied;
        pick
    }

    fn finish<O: Observer>(&mut self, obs: &mut O, t: f64, end: RunEnd) -> RunEnd {
        obs.end(self, t, &end);
        end
    }

    fn eval_stop(&self, e: EvalError) -> RunEnd {
        RunEnd::Error {
            message: format!("in the query: {e}"),
            time: self.now,
        }
    }

    /// Runs one run of master seed `seed`, index `run`.
    pub(crate) fn run<O: Observer>(
        &mut self,
        seed: u64,
        run: u64,
        horizon: Horizon,
        limits: Limits,
        obs: &mut O,
    ) -> RunEnd {
        self.reset(seed, run);
        self.record_fired = obs.reads_fired();
        let m = self.m;
        for &a in &m.active_init {
            if let Err(s) = self.reschedule(a, true) {
                let end = self.stop_to_end(s);
                return self.finish(obs, self.now, end);
            }
        }
        match obs.start(self) {
            Ok(true) => {}
            Ok(false) => return self.finish(obs, 0.0, RunEnd::Decided { time: 0.0 }),
            Err(e) => {
                let end = self.eval_stop(e);
                return self.finish(obs, 0.0, end);
            }
        }
        let step_limit = match horizon {
            Horizon::Steps(k) => k.min(limits.max_steps),
            _ => limits.max_steps,
        };
        if step_limit == 0 {
            let t = self.now;
            return self.finish(obs, t, RunEnd::Bound { time: t });
        }
        let mut same_time = 0u64;
        loop {
            let hz = self.horizon_time(horizon);
            let a = if self.committed > 0 {
                if self.ready.is_empty() {
                    let who = Self::peek_valid(&mut self.deadlines, &self.ver)
                        .map(|e| e.aut)
                        .or_else(|| {
                            (0..self.cur.len() as u32)
                                .find(|&a| self.kind_of(a) == LocationKind::Committed)
                        })
                        .unwrap_or(0);
                    let end = self.stop_to_end(Stop::TimeLock(who, self.now));
                    return self.finish(obs, self.now, end);
                }
                self.ready[self.rng.below(self.ready.len())]
            } else {
                let next = Self::peek_valid(&mut self.heap, &self.ver);
                let dl = Self::peek_valid(&mut self.deadlines, &self.ver);
                let next_t = next.map_or(f64::INFINITY, |e| e.t);
                if let Some(d) = dl
                    && d.t < next_t
                    && d.t <= hz
                {
                    let t = d.t.max(self.now);
                    let end = self.stop_to_end(Stop::TimeLock(d.aut, t));
                    return self.finish(obs, t, end);
                }
                let Some(ev) = next else {
                    let t = if hz.is_finite() { hz } else { self.now };
                    let end = RunEnd::Deadlock { time: self.now };
                    return self.finish(obs, t, end);
                };
                if ev.t > hz {
                    return self.finish(obs, hz, RunEnd::Bound { time: hz });
                }
                self.heap.pop();
                let ev = self.break_tie(ev);
                if ev.t > self.now {
                    match obs.before_delay(self, ev.t) {
                        Ok(true) => {}
                        Ok(false) => return self.finish(obs, ev.t, RunEnd::Decided { time: ev.t }),
                        Err(e) => {
                            let end = self.eval_stop(e);
                            return self.finish(obs, ev.t, end);
                        }
                    }
                    self.now = ev.t;
                    same_time = 0;
                }
                ev.aut
            };
            same_time += 1;
            if same_time > limits.zeno {
                let end = RunEnd::Zeno {
                    time: self.now,
                    steps: same_time - 1,
                };
                return self.finish(obs, self.now, end);
            }
            match self.fire(a) {
                Ok(true) => {
                    match obs.after_step(self) {
                        Ok(true) => {}
                        Ok(false) => {
                            let t = self.now;
                            return self.finish(obs, t, RunEnd::Decided { time: t });
                        }
                        Err(e) => {
                            let end = self.eval_stop(e);
                            return self.finish(obs, self.now, end);
                        }
                    }
                    if self.steps >= step_limit {
                        let t = self.now;
                        let end = if matches!(horizon, Horizon::Steps(k) if k <= limits.max_steps) {
                            RunEnd::Bound { time: t }
                        } else {
                            RunEnd::StepLimit {
                                time: t,
                                steps: self.steps,
                            }
                        };
                        return self.finish(obs, t, end);
                    }
                }
                Ok(false) => {}
                Err(s) => {
                    let end = self.stop_to_end(s);
                    return self.finish(obs, self.now, end);
                }
            }
        }
    }
}

/// The state at a time `t` at or after the last transition.
pub(crate) struct View<'a, 'm> {
    s: &'a Sim<'m>,
    t: f64,
}

impl StateView for View<'_, '_> {
    #[inline]
    fn ints(&self) -> &[i64] {
        &self.s.ints
    }
    #[inline]
    fn doubles(&self) -> &[f64] {
        &self.s.doubles
    }
    #[inline]
    fn location(&self, a: AutomatonId) -> Option<LocationId> {
        let gl = *self.s.cur.get(a.index())?;
        Some(LocationId(self.s.m.local_loc(gl).1))
    }
    #[inline]
    fn clock(&self, c: ClockId) -> f64 {
        self.t - self.s.off(c.0)
    }
    fn deadlock(&self) -> bool {
        false
    }
}

/// Names of the nodes an edge connects, for traces.
pub(crate) fn edge_names(
    net: &Network,
    m: &SimNetwork,
    ge: u32,
) -> Option<(String, String, String)> {
    let e = m.edges.get(ge as usize)?;
    let a = net.automata().get(e.aut as usize)?;
    let x = a.edges().get(e.local.index())?;
    let node = |n: Node| a.node_name(n);
    Some((a.name().to_owned(), node(x.source), node(x.target)))
}
