//! Partial-order reduction of zero-time committed steps: in a state where
//! several automata sit in committed locations, explore the moves of **one**
//! of them (an *ample set*) when they provably commute with everything the
//! others can do before it moves, instead of every interleaving.
//!
//! # Why
//!
//! Translation starts many automata in the same instant: a concurrent node
//! forks its successors, a launcher starts a PLP, a finishing node leaves
//! `done` while its successor already runs, and every step is committed
//! (`crate::translate` of `plp-core` documents the automata). Two committed
//! steps of different automata that touch different variables lead, in
//! either order, to the same state, but a plain search stores every
//! intermediate state of every order. On the probability tree of height H
//! the `done` steps of the H nodes on the path to a leaf can be pending in
//! any combination, and the breadth-first state space grows like 4^H
//! (H = 7: 631,164 states; H ≥ 9 did not finish).
//!
//! # The reduction
//!
//! At a state `s` with at least two automata in committed locations, an
//! automaton `A` in a committed location `l` is **ample** when
//!
//! 1. `l` has no receive edge (nobody else can move `A`) and no send with a
//!    computed channel index;
//! 2. the moves of `A` from `l` (every own edge of `l`, enabled or not,
//!    through its branchpoints; with the receivers of its sends, see 4) are
//!    **independent** of every edge another automaton can take *before `A`
//!    moves*: none writes what the other reads or writes (variables, and
//!    clocks without owner; updates `x = x ± k` of a [safe counter](#safe-counters)
//!    commute with each other), and no such edge sends on a channel that a
//!    participant of `A`'s move listens to after it;
//! 3. they are **invisible**: they write no variable and reset no clock the
//!    query's predicate reads, and move no automaton whose location it tests;
//!    and they write no variable read by an invariant bound;
//! 4. for a send, every potential receiver stays where it is until `A`
//!    moves (no edge of it can fire first, and no other automaton can move
//!    into a location receiving the channel), and the receivers' edges join
//!    the footprint of 2 and 3;
//! 5. `A`'s transitions are enabled on the **whole** zone (the union of
//!    their enabling zones covers it), so the choice is right for every
//!    valuation (a clock guard of `A` that holds on part of the zone, or a
//!    receiver's invariant that blocks part of it, rules `A` out);
//! 6. (*cycle proviso*) none of the resulting states is included in a
//!    stored state whose successors were already computed; otherwise `s`
//!    is expanded in full.
//!
//! Then only `A`'s transitions are explored from `s`. Candidates are tried
//! in automaton order; the first one that qualifies is taken.
//!
//! "Before `A` moves" is over-approximated per state by a **phase
//! closure**: while `A` is committed no time passes and only transitions
//! with a committed participant fire, so the edges that can fire first are
//! those from committed locations of the other committed automata (and of
//! senders on channels some committed location receives), followed through
//! the locations they lead to, plus the receive edges of every automaton
//! woken by a channel sent along the way. An edge whose data guard is false
//! in `s` and reads nothing the closure writes cannot fire first and is
//! left out (it is taken in as soon as a closure edge writes what it
//! reads); clock guards are ignored. A closure larger than [`PHASE_LIMIT`]
//! rules the candidate out.
//!
//! # Where it applies
//!
//! [`super::SymbolicChecker`] uses it for `E<> p` and `A[] p` (the goal is
//! `p`, resp. `¬p`), including `deadlock` where it occurs positively in the
//! goal (`E<> deadlock`, `A[] !deadlock`). It is off
//!
//! - for a goal with a negative `deadlock` (`E<> !deadlock && p`,
//!   `A[] deadlock || p`): a non-deadlocked state need not be preserved
//!   (the result carries a note);
//! - for `E[]`, `A<>` and `-->` (liveness needs a stronger proviso on
//!   infinite paths; their searches always compute every successor);
//! - when [`super::SymbolicOptions::reduction`] is false
//!   ([`super::SymbolicChecker::reduction`], `plp verify --no-reduction`,
//!   `plp bench symbolic --no-reduction`).
//!
//! [`super::SymbolicResult::reduction`] says whether it was in force and
//! [`super::SymbolicResult::states_reduced`] how many states it expanded
//! with an ample set. Witnesses and counterexamples are rebuilt from the
//! full successor relation ([`super::trace`]), so they are ordinary runs
//! and replay.
//!
//! # Why it is sound
//!
//! These are the ample-set conditions of Peled (C0–C3; Clarke, Grumberg
//! and Peled, *Model Checking*, ch. 10) for the concrete timed semantics,
//! checked once for all valuations of the zone: C0 by 5; C1 by 1, 2 and 4
//! (every transition that can precede a move of `A` is in the phase
//! closure and commutes with it; a delay cannot, as `A` is committed; `A`
//! leaving its committed location cannot disable another transition, which
//! needs a committed participant of its own); C2 by 3; C3 by 6. The usual
//! argument — a path from a reduced state to a goal either starts with an
//! ample move, or an ample move commutes to its front (or is appended: it
//! stays enabled and, being invisible, keeps the goal), and the proviso
//! bounds how often the path does not get shorter — carries over to the
//! zone graph: each concrete successor lies in the stored state that
//! includes the symbolic successor (extrapolation and inclusion only
//! enlarge), and in any cycle of reduced stored states the one expanded
//! last has its successor in a state expanded before it, which triggers 6
//! whatever the search order. Exploring more than an ample set (a full
//! expansion, or another zone of the same discrete state) never hurts. So
//! the reduced search reaches a goal state of an `E<>` / `A[]` query
//! exactly when the full one does, and every reachable deadlock: a reduced
//! state is never deadlocked anywhere in its zone (5), and a path into a
//! deadlock must contain the ample move.
//!
//! Runtime errors (values out of range, bad indices) are preserved too: an
//! edge that commutes with the ample moves reads nothing they write, so it
//! fails the same way after them, and a safe counter cannot leave its
//! range in any order. (A witness's reconstruction computes every
//! successor of its states, as the full search would, so it can report an
//! error the reduced search did not need to meet.)
//!
//! # Safe counters
//!
//! A variable written only by updates `x = x + k` / `x = x - k` (constant
//! `k`, at most one per edge) is a *counter*; it is **safe** when every
//! automaton admits a potential `φ` on its locations and branchpoints with
//! `φ(target) − φ(source)` equal to the edge's change of `x`: then in every
//! reachable state `x = x₀ + Σ_A (φ_A(loc_A) − φ_A(init_A))`, also between
//! the updates of one transition, and if the declared range contains the
//! extremes of that sum, no order of the updates can leave it. Translation's
//! `<graph>_busy` (the number of active nodes) is such a counter.

use std::collections::HashSet;
use std::hash::BuildHasherDefault;
use std::rc::Rc;

use plp_core::ir::eval::{Value, fold};
use plp_core::ir::{BinOp, Expr, LValue, LocationKind, Network, Node, Update, VarKind};

use super::dbm::Dbm;
use super::satisfy::subtract;
use super::store::{FxHasher, FxMap};
use super::successor::{Engine, Succ, SymState};
use super::system::{SNum, System};
use crate::predicate::PExpr;
use crate::sim_network::{SendChan, Target};

/// Largest phase closure (automaton-location pairs) examined for one candidate.
pub const PHASE_LIMIT: usize = 4096;
/// Most receivers of one ample send.
const RECEIVER_LIMIT: usize = 256;

type FxSet<K> = HashSet<K, BuildHasherDefault<FxHasher>>;

const READ: u8 = 1;
const WRITE: u8 = 2;
const ADD: u8 = 4;

/// What a query's predicate observes: variable and clock keys, automata.
#[derive(Debug, Clone, Default)]
pub struct Visible {
    /// Keys (variables, then `nvars + clock`), sorted.
    pub keys: Vec<u32>,
    /// Automata whose location is tested, sorted.
    pub automata: Vec<u32>,
}

impl Visible {
    /// What a compiled predicate tree reads (`nvars`: the number of variables).
    pub fn of(e: &PExpr, nvars: usize) -> Visible {
        let mut v = Visible::default();
        v.add(e, nvars as u32);
        v.keys.sort_unstable();
        v.keys.dedup();
        v.automata.sort_unstable();
        v.automata.dedup();
        v
    }

    /// Adds what another predicate tree reads.
    pub fn extend(&mut self, e: &PExpr, nvars: usize) {
        self.add(e, nvars as u32);
        self.keys.sort_unstable();
        self.keys.dedup();
        self.automata.sort_unstable();
        self.automata.dedup();
    }

    fn add(&mut self, e: &PExpr, nvars: u32) {
        match e {
            PExpr::Var { var, .. } => self.keys.push(var.0),
            PExpr::Clock(c) => self.keys.push(nvars + c.0),
            PExpr::At(a, _) => self.automata.push(a.0),
            PExpr::Not(x) | PExpr::Neg(x) => self.add(x, nvars),
            PExpr::Bin(_, l, r) => {
                self.add(l, nvars);
                self.add(r, nvars);
            }
            PExpr::Bool(_) | PExpr::Int(_) | PExpr::Double(_) | PExpr::Deadlock => {}
        }
    }
}

/// Whether `deadlock` occurs negatively in `e` (negated when `neg`), or
/// inside a comparison (both polarities): the reduction does not preserve
/// such goals.
pub fn deadlock_negative(e: &PExpr, neg: bool) -> bool {
    fn mentions(e: &PExpr) -> bool {
        match e {
            PExpr::Deadlock => true,
            PExpr::Not(x) | PExpr::Neg(x) => mentions(x),
            PExpr::Bin(_, l, r) => mentions(l) || mentions(r),
            _ => false,
        }
    }
    match e {
        PExpr::Deadlock => neg,
        PExpr::Not(x) => deadlock_negative(x, !neg),
        PExpr::Bin(crate::predicate::POp::And | crate::predicate::POp::Or, l, r) => {
            deadlock_negative(l, neg) || deadlock_negative(r, neg)
        }
        other => mentions(other),
    }
}

/// The footprint of a move: `(key, READ | WRITE | ADD)`, sorted by key.
type Foot = Vec<(u32, u8)>;

/// What the moves of an automaton from one committed location do.
#[derive(Debug, Clone, Default)]
struct Profile {
    ok: bool,
    foot: Foot,
    sends: Vec<u32>,
    /// Channels received at the locations the moves lead to (sorted).
    target_recv: Vec<u32>,
}

/// Counters of the reduction.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReductionStats {
    /// Candidates rejected by the phase closure or visibility.
    pub rejected: u64,
    /// Ample sets given up because of the cycle proviso.
    pub proviso: u64,
}

#[derive(Debug, Default)]
struct Scratch {
    seen: FxSet<(u32, u32)>,
    work: Vec<(u32, u32)>,
    edges: Vec<(u32, u32, u32)>,
    fired: FxSet<(u32, u32)>,
    written: FxSet<u32>,
    blocked: Vec<(u32, u32, u32)>,
    blocked_by: FxMap<u32, Vec<u32>>,
    sent: FxSet<u32>,
    pending: FxMap<u32, Vec<(u32, u32)>>,
    moved: FxSet<u32>,
    fa: FxMap<u32, u8>,
    trecv: FxSet<u32>,
    sends: Vec<u32>,
    receivers: Vec<u32>,
    steps: usize,
}

/// The static tables of the reduction and its per-location caches.
#[derive(Debug)]
pub struct Reduction {
    nvars: u32,
    /// Per global edge `e`: reads `keys[off[3e]..off[3e+1]]`, writes up to
    /// `off[3e+2]`, counter additions up to `off[3e+3]`.
    off: Vec<u32>,
    keys: Vec<u32>,
    /// Per variable: read by an invariant bound.
    inv_var: Vec<bool>,
    /// Per variable: a safe counter.
    counter: Vec<bool>,
    /// Per flat channel: some committed location receives it.
    cr_chan: Vec<bool>,
    any_cr: bool,
    visible_keys: FxSet<u32>,
    visible_auts: FxSet<u32>,
    profiles: FxMap<u32, Rc<Profile>>,
    recv_profiles: FxMap<(u32, u32), Rc<Profile>>,
    scratch: Scratch,
    /// Counters.
    pub stats: ReductionStats,
}

fn expr_vars(e: &Expr, out: &mut Vec<u32>) {
    e.any_node(&mut |n| {
        if let Expr::Var(v) | Expr::Elem(v, _) = n {
            out.push(v.0);
        }
        false
    });
}

/// `Some(k)` when `value` is `x + k`, `k + x` or `x - k` (or `x`) with a constant `k`.
fn additive(value: &Expr, x: plp_core::ir::VarId, net: &Network) -> Option<i64> {
    let konst = |e: &Expr| match fold(e, net) {
        Some(Value::Int(i)) => Some(i),
        _ => None,
    };
    match value {
        Expr::Var(v) if *v == x => Some(0),
        Expr::Binary(BinOp::Add, l, r) => match (&**l, &**r) {
            (Expr::Var(v), k) | (k, Expr::Var(v)) if *v == x => konst(k),
            _ => None,
        },
        Expr::Binary(BinOp::Sub, l, r) => match &**l {
            Expr::Var(v) if *v == x => konst(r).and_then(i64::checked_neg),
            _ => None,
        },
        _ => None,
    }
}

/// The safe counters of a network (see the module docs).
fn safe_counters(sys: &System<'_>) -> Vec<bool> {
    let net = sys.net;
    let nvars = net.vars().len();
    // 0 unseen, 1 additive so far, 2 not a counter.
    let mut status = vec![0u8; nvars];
    // (automaton, local edge, variable, delta)
    let mut recs: Vec<(u32, u32, u32, i64)> = Vec::new();
    for (ai, a) in net.automata().iter().enumerate() {
        for (ei, e) in a.edges().iter().enumerate() {
            let mut here: Vec<u32> = Vec::new();
            for u in &e.updates {
                let Update::Assign { target, value } = u else {
                    continue;
                };
                let v = target.var();
                let Some(st) = status.get_mut(v.index()) else {
                    continue;
                };
                let scalar_int =
                    matches!(net.var_decl(v).map(|d| &d.kind), Some(VarKind::Int { .. }));
                let d = match target {
                    LValue::Var(_) if scalar_int => additive(value, v, net),
                    _ => None,
                };
                match d {
                    Some(d) if *st != 2 && !here.contains(&v.0) => {
                        *st = 1;
                        here.push(v.0);
                        recs.push((ai as u32, ei as u32, v.0, d));
                    }
                    _ => *st = 2,
                }
            }
        }
    }
    let mut out = vec![false; nvars];
    recs.retain(|r| status.get(r.2 as usize) == Some(&1));
    recs.sort_unstable_by_key(|r| (r.2, r.0, r.1));
    let mut i = 0;
    while i < recs.len() {
        let v = recs[i].2;
        let mut j = i;
        while j < recs.len() && recs[j].2 == v {
            j += 1;
        }
        let (mut lo_sum, mut hi_sum) = (0i128, 0i128);
        let mut ok = true;
        let mut k = i;
        while k < j && ok {
            let aut = recs[k].0;
            let mut l = k;
            while l < j && recs[l].0 == aut {
                l += 1;
            }
            match potential_range(net, aut, &recs[k..l]) {
                Some((lo, hi)) => {
                    lo_sum += i128::from(lo);
                    hi_sum += i128::from(hi);
                }
                None => ok = false,
            }
            k = l;
        }
        if ok
            && let Some(VarKind::Int { lo, hi, .. }) =
                net.var_decl(plp_core::ir::VarId(v)).map(|d| &d.kind)
            && let Some(slot) = sys.model.layout.slot(plp_core::ir::VarId(v))
            && let Some(&x0) = sys.model.init_ints.get(slot.offset as usize)
        {
            let x0 = i128::from(x0);
            out[v as usize] = x0 + lo_sum >= i128::from(*lo) && x0 + hi_sum <= i128::from(*hi);
        }
        i = j;
    }
    out
}

/// The range of `φ − φ(init)` of one automaton for one counter, if a
/// consistent potential exists (`recs`: its `(aut, edge, var, delta)` records).
fn potential_range(net: &Network, aut: u32, recs: &[(u32, u32, u32, i64)]) -> Option<(i64, i64)> {
    let a = net.automata().get(aut as usize)?;
    let nl = a.locations().len();
    let n = nl + a.branchpoints().len();
    let ix = |x: Node| match x {
        Node::Location(l) => l.index(),
        Node::Branchpoint(b) => nl + b.index(),
    };
    let mut delta = vec![0i64; a.edges().len()];
    for r in recs {
        *delta.get_mut(r.1 as usize)? += r.3;
    }
    let mut adj: Vec<Vec<(usize, i64)>> = vec![Vec::new(); n];
    for (ei, e) in a.edges().iter().enumerate() {
        let (s, t) = (ix(e.source), ix(e.target));
        if s >= n || t >= n {
            return None;
        }
        adj[s].push((t, delta[ei]));
        adj[t].push((s, -delta[ei]));
    }
    let init = a.initial()?.index();
    let mut phi: Vec<Option<i64>> = vec![None; n];
    *phi.get_mut(init)? = Some(0);
    let mut stack = vec![init];
    let (mut lo, mut hi) = (0i64, 0i64);
    while let Some(u) = stack.pop() {
        let pu = phi[u]?;
        for &(w, d) in &adj[u] {
            let pw = pu.checked_add(d)?;
            match phi[w] {
                Some(x) if x != pw => return None,
                Some(_) => {}
                None => {
                    phi[w] = Some(pw);
                    lo = lo.min(pw);
                    hi = hi.max(pw);
                    stack.push(w);
                }
            }
        }
    }
    Some((lo, hi))
}

fn merge(foot: &mut FxMap<u32, u8>, keys: &[u32], flag: u8) {
    for &k in keys {
        *foot.entry(k).or_insert(0) |= flag;
    }
}

impl Reduction {
    /// The tables for a compiled system and what the query observes.
    pub fn new(sys: &System<'_>, visible: &Visible) -> Reduction {
        let m = &sys.model;
        let nvars = m.nvars as u32;
        let counter = safe_counters(sys);
        let mut inv_var = vec![false; m.nvars];
        for atoms in &sys.inv_atoms {
            for at in atoms.iter() {
                if let SNum::Expr(e) = &at.bound {
                    let mut vs = Vec::new();
                    expr_vars(e, &mut vs);
                    for v in vs {
                        if let Some(x) = inv_var.get_mut(v as usize) {
                            *x = true;
                        }
                    }
                }
            }
        }
        let mut off = Vec::with_capacity(3 * m.edges.len() + 1);
        let mut keys = Vec::new();
        off.push(0u32);
        let mut rs = Vec::new();
        let mut ws = Vec::new();
        let mut ads = Vec::new();
        let atom_reads = |atoms: &[super::system::SAtom], rs: &mut Vec<u32>| {
            for at in atoms {
                for c in [at.lhs, at.rhs].into_iter().flatten() {
                    rs.push(nvars + c);
                }
                if let SNum::Expr(e) = &at.bound {
                    expr_vars(e, rs);
                }
            }
        };
        for (ge, em) in m.edges.iter().enumerate() {
            rs.clear();
            ws.clear();
            ads.clear();
            if let Some(d) = &em.data {
                expr_vars(d, &mut rs);
            }
            atom_reads(sys.edge_atoms.get(ge).map_or(&[][..], |x| x), &mut rs);
            if let Some(SendChan::Dynamic { index, .. }) = &em.send {
                expr_vars(index, &mut rs);
            }
            if let Some(ix) = &em.recv_index {
                expr_vars(ix, &mut rs);
            }
            if let Target::Loc(t) = em.target {
                atom_reads(
                    sys.inv_atoms.get(t as usize).map_or(&[][..], |x| x),
                    &mut rs,
                );
            }
            let dbl = sys.double_update.get(ge);
            for (ui, u) in em.updates.iter().enumerate() {
                if dbl.and_then(|d| d.get(ui)).copied().unwrap_or(false) {
                    continue;
                }
                match u {
                    Update::Reset { clock, value } => {
                        expr_vars(value, &mut rs);
                        ws.push(nvars + clock.0);
                    }
                    Update::Assign { target, value } => {
                        let v = target.var();
                        if let LValue::Elem(_, ix) = target {
                            expr_vars(ix, &mut rs);
                        }
                        let is_counter = counter.get(v.index()).copied().unwrap_or(false);
                        if is_counter && additive(value, v, sys.net).is_some() {
                            ads.push(v.0);
                        } else {
                            expr_vars(value, &mut rs);
                            ws.push(v.0);
                        }
                    }
                }
            }
            for list in [&mut rs, &mut ws, &mut ads] {
                list.sort_unstable();
                list.dedup();
                keys.extend_from_slice(list);
                off.push(keys.len() as u32);
            }
        }
        let mut cr_chan = vec![false; m.recv.len()];
        for (c, rs) in m.recv.iter().enumerate() {
            cr_chan[c] = rs
                .iter()
                .any(|r| sys.kind(r.loc) == LocationKind::Committed);
        }
        let any_cr = cr_chan.iter().any(|&x| x);
        Reduction {
            nvars,
            off,
            keys,
            inv_var,
            counter,
            cr_chan,
            any_cr,
            visible_keys: visible.keys.iter().copied().collect(),
            visible_auts: visible.automata.iter().copied().collect(),
            profiles: FxMap::default(),
            recv_profiles: FxMap::default(),
            scratch: Scratch::default(),
            stats: ReductionStats::default(),
        }
    }

    /// Whether variable `v` is a safe counter.
    pub fn is_safe_counter(&self, v: u32) -> bool {
        self.counter.get(v as usize).copied().unwrap_or(false)
    }

    fn reads(&self, e: u32) -> &[u32] {
        let i = 3 * e as usize;
        match (self.off.get(i), self.off.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.keys[a as usize..b as usize],
            _ => &[],
        }
    }
    fn writes(&self, e: u32) -> &[u32] {
        let i = 3 * e as usize + 1;
        match (self.off.get(i), self.off.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.keys[a as usize..b as usize],
            _ => &[],
        }
    }
    fn adds(&self, e: u32) -> &[u32] {
        let i = 3 * e as usize + 2;
        match (self.off.get(i), self.off.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.keys[a as usize..b as usize],
            _ => &[],
        }
    }

    /// The profile of the edges `first` (and everything after them through
    /// branchpoints). `sends`: whether to record sends.
    fn profile_of(&self, sys: &System<'_>, first: &[u32]) -> Profile {
        let m = &sys.model;
        let mut p = Profile {
            ok: true,
            ..Profile::default()
        };
        let mut foot: FxMap<u32, u8> = FxMap::default();
        let mut trecv: Vec<u32> = Vec::new();
        let mut stack: Vec<(u32, u32)> = first.iter().map(|&e| (e, 0)).collect();
        let mut seen: FxSet<u32> = FxSet::default();
        while let Some((e, depth)) = stack.pop() {
            if !seen.insert(e) {
                continue;
            }
            let Some(em) = m.edges.get(e as usize) else {
                p.ok = false;
                continue;
            };
            merge(&mut foot, self.reads(e), READ);
            merge(&mut foot, self.writes(e), WRITE);
            merge(&mut foot, self.adds(e), ADD);
            match &em.send {
                Some(SendChan::Fixed(c)) => p.sends.push(*c),
                Some(SendChan::Dynamic { .. }) => p.ok = false,
                None => {}
            }
            match em.target {
                Target::Loc(t) => {
                    if let Some(r) = sys.recv_at.get(t as usize) {
                        trecv.extend(r.iter().map(|x| x.0));
                    }
                }
                Target::Bp(b) if depth < 16 => {
                    if let Some(bp) = m.bps.get(b as usize) {
                        stack.extend(bp.edges.iter().map(|&(e2, _)| (e2, depth + 1)));
                    }
                }
                Target::Bp(_) => p.ok = false,
            }
        }
        for (&k, &f) in &foot {
            if k < self.nvars && f & (WRITE | ADD) != 0 && self.inv_var[k as usize] {
                p.ok = false;
            }
        }
        p.foot = foot.into_iter().collect();
        p.foot.sort_unstable();
        p.sends.sort_unstable();
        p.sends.dedup();
        trecv.sort_unstable();
        trecv.dedup();
        p.target_recv = trecv;
        p
    }

    fn profile(&mut self, sys: &System<'_>, l: u32) -> Rc<Profile> {
        if !self.profiles.contains_key(&l) {
            let own: Vec<u32> = sys
                .model
                .locs
                .get(l as usize)
                .map(|x| {
                    (x.own.0..x.own.1)
                        .filter_map(|i| sys.model.own.get(i as usize).copied())
                        .collect()
                })
                .unwrap_or_default();
            let mut p = self.profile_of(sys, &own);
            p.ok &= sys.recv_at.get(l as usize).is_none_or(|r| r.is_empty()) && !own.is_empty();
            self.profiles.insert(l, Rc::new(p));
        }
        Rc::clone(&self.profiles[&l])
    }

    fn recv_profile(&mut self, sys: &System<'_>, l: u32, c: u32) -> Rc<Profile> {
        if !self.recv_profiles.contains_key(&(l, c)) {
            let edges: Vec<u32> = sys
                .recv_at
                .get(l as usize)
                .and_then(|r| r.iter().find(|x| x.0 == c))
                .map(|x| x.2.to_vec())
                .unwrap_or_default();
            let mut p = self.profile_of(sys, &edges);
            p.sends.clear();
            self.recv_profiles.insert((l, c), Rc::new(p));
        }
        Rc::clone(&self.recv_profiles[&(l, c)])
    }

    fn invisible(&self, aut: u32, foot: &Foot) -> bool {
        !self.visible_auts.contains(&aut)
            && foot
                .iter()
                .all(|&(k, f)| f & (WRITE | ADD) == 0 || !self.visible_keys.contains(&k))
    }

    /// Whether automaton `a` (in a committed location) is an ample candidate in `s`.
    fn candidate(&mut self, eng: &Engine<'_>, s: &SymState, active: &[u32], a: u32) -> bool {
        let sys = eng.sys;
        let l = eng.loc(s.disc, a);
        let p = self.profile(sys, l);
        if !p.ok || !self.invisible(a, &p.foot) {
            return false;
        }
        let mut sc = std::mem::take(&mut self.scratch);
        sc.fa.clear();
        sc.trecv.clear();
        sc.receivers.clear();
        for &(k, f) in &p.foot {
            *sc.fa.entry(k).or_insert(0) |= f;
        }
        sc.trecv.extend(p.target_recv.iter().copied());
        sc.sends.clear();
        sc.sends.extend(p.sends.iter().copied());
        let ok =
            self.receivers(eng, s, active, a, &mut sc) && self.phase(eng, s, active, a, &mut sc);
        self.scratch = sc;
        if !ok {
            self.stats.rejected += 1;
        }
        ok
    }

    /// Adds the receivers of `a`'s sends to the footprint (false: not ample).
    fn receivers(
        &mut self,
        eng: &Engine<'_>,
        s: &SymState,
        active: &[u32],
        a: u32,
        sc: &mut Scratch,
    ) -> bool {
        let sends = std::mem::take(&mut sc.sends);
        let ok = self.receivers_of(eng, s, active, a, &sends, sc);
        sc.sends = sends;
        ok
    }

    fn receivers_of(
        &mut self,
        eng: &Engine<'_>,
        s: &SymState,
        active: &[u32],
        a: u32,
        sends: &[u32],
        sc: &mut Scratch,
    ) -> bool {
        let sys = eng.sys;
        for &c in sends {
            let mut found: Vec<(u32, u32)> = Vec::new();
            if sys.big_channel.get(c as usize).copied().unwrap_or(false) {
                for &r in active {
                    let gl = eng.loc(s.disc, r);
                    if r != a
                        && sys
                            .recv_at
                            .get(gl as usize)
                            .is_some_and(|x| x.iter().any(|y| y.0 == c))
                    {
                        found.push((r, gl));
                    }
                }
            } else if let Some(list) = sys.model.recv.get(c as usize) {
                for rc in list {
                    if rc.aut != a && eng.loc(s.disc, rc.aut) == rc.loc {
                        found.push((rc.aut, rc.loc));
                    }
                }
            }
            for (r, gl) in found {
                let rp = self.recv_profile(sys, gl, c);
                if !rp.ok || !self.invisible(r, &rp.foot) {
                    return false;
                }
                for &(k, f) in &rp.foot {
                    *sc.fa.entry(k).or_insert(0) |= f;
                }
                sc.trecv.extend(rp.target_recv.iter().copied());
                sc.receivers.push(r);
                if sc.receivers.len() > RECEIVER_LIMIT {
                    return false;
                }
            }
        }
        true
    }

    /// Whether `e` (of another automaton, able to fire before `a` moves)
    /// commutes with `a`'s moves.
    fn edge_ok(&self, e: u32, sc: &Scratch) -> bool {
        let f = |k: &u32| sc.fa.get(k).copied().unwrap_or(0);
        self.reads(e).iter().all(|k| f(k) & (WRITE | ADD) == 0)
            && self.writes(e).iter().all(|k| f(k) == 0)
            && self.adds(e).iter().all(|k| f(k) & (READ | WRITE) == 0)
    }

    /// The phase closure of everything but `a`, checking each edge found.
    fn phase(
        &self,
        eng: &Engine<'_>,
        s: &SymState,
        active: &[u32],
        a: u32,
        sc: &mut Scratch,
    ) -> bool {
        let sys = eng.sys;
        sc.seen.clear();
        sc.work.clear();
        sc.edges.clear();
        sc.fired.clear();
        sc.written.clear();
        sc.blocked.clear();
        sc.blocked_by.clear();
        sc.sent.clear();
        sc.pending.clear();
        sc.moved.clear();
        sc.steps = 0;
        for &b in active {
            if b == a {
                continue;
            }
            let gl = eng.loc(s.disc, b);
            if (sys.kind(gl) == LocationKind::Committed || (self.any_cr && self.cr_sender(eng, gl)))
                && sc.seen.insert((b, gl))
            {
                sc.work.push((b, gl));
            }
        }
        loop {
            sc.steps += 1;
            if sc.steps > PHASE_LIMIT {
                return false;
            }
            if let Some((b, e, depth)) = sc.edges.pop() {
                if !self.fire(eng, s, active, a, b, e, depth, sc) {
                    return false;
                }
                continue;
            }
            let Some((b, l)) = sc.work.pop() else {
                break;
            };
            let recvs = sys.recv_at.get(l as usize).map_or(&[][..], |x| x);
            if l != eng.loc(s.disc, b) && recvs.iter().any(|x| sc.sends.contains(&x.0)) {
                // b could become a receiver of a's send.
                return false;
            }
            let committed = sys.kind(l) == LocationKind::Committed;
            let Some(lm) = sys.model.locs.get(l as usize) else {
                continue;
            };
            for oi in lm.own.0..lm.own.1 {
                let Some(&ge) = sys.model.own.get(oi as usize) else {
                    continue;
                };
                let allowed = committed
                    || self
                        .channels(eng, ge)
                        .any(|c| self.cr_chan.get(c as usize).copied().unwrap_or(false));
                if allowed {
                    self.consider(eng, s, b, ge, 0, sc);
                }
            }
            for (c, _, edges) in recvs.iter() {
                if sc.sent.contains(c) {
                    for &ge in edges.iter() {
                        self.consider(eng, s, b, ge, 0, sc);
                    }
                } else {
                    sc.pending.entry(*c).or_default().push((b, l));
                }
            }
        }
        sc.receivers.iter().all(|r| !sc.moved.contains(r))
    }

    /// The flat channels an edge can send on.
    fn channels(&self, eng: &Engine<'_>, e: u32) -> std::ops::Range<u32> {
        match eng
            .sys
            .model
            .edges
            .get(e as usize)
            .and_then(|x| x.send.as_ref())
        {
            None => 0..0,
            Some(SendChan::Fixed(c)) => *c..c + 1,
            Some(SendChan::Dynamic { base, len, .. }) => *base..base + len,
        }
    }

    /// Whether a location has a send on a channel some committed location receives.
    fn cr_sender(&self, eng: &Engine<'_>, gl: u32) -> bool {
        let sys = eng.sys;
        let Some(lm) = sys.model.locs.get(gl as usize) else {
            return false;
        };
        (lm.own.0..lm.own.1).any(|oi| {
            sys.model.own.get(oi as usize).is_some_and(|&e| {
                self.channels(eng, e)
                    .any(|c| self.cr_chan.get(c as usize).copied().unwrap_or(false))
            })
        })
    }

    /// Queues edge `e` of `b` unless its data guard is false now and reads
    /// nothing the closure writes (then it is parked until it does).
    fn consider(
        &self,
        eng: &Engine<'_>,
        s: &SymState,
        b: u32,
        e: u32,
        depth: u32,
        sc: &mut Scratch,
    ) {
        let reads = self.reads(e);
        let may = match eng
            .sys
            .model
            .edges
            .get(e as usize)
            .and_then(|x| x.data.as_ref())
        {
            None => true,
            Some(_) if reads.iter().any(|k| sc.written.contains(k)) => true,
            Some(d) => {
                plp_core::ir::eval::eval(d, &eng.view(s.disc), &mut plp_core::ir::eval::NoRandom)
                    .map_or(true, Value::as_bool)
            }
        };
        if may {
            sc.edges.push((b, e, depth));
        } else {
            let idx = sc.blocked.len() as u32;
            sc.blocked.push((b, e, depth));
            for &k in reads {
                sc.blocked_by.entry(k).or_default().push(idx);
            }
        }
    }

    /// `b` can take edge `e` before `a` moves: check it, follow it.
    #[allow(clippy::too_many_arguments)]
    fn fire(
        &self,
        eng: &Engine<'_>,
        s: &SymState,
        active: &[u32],
        a: u32,
        b: u32,
        e: u32,
        depth: u32,
        sc: &mut Scratch,
    ) -> bool {
        if !sc.fired.insert((b, e)) {
            return true;
        }
        if !self.edge_ok(e, sc) {
            return false;
        }
        sc.moved.insert(b);
        for &k in self.writes(e).iter().chain(self.adds(e)) {
            if sc.written.insert(k)
                && let Some(list) = sc.blocked_by.remove(&k)
            {
                for idx in list {
                    if let Some(&x) = sc.blocked.get(idx as usize) {
                        sc.edges.push(x);
                    }
                }
            }
        }
        for c in self.channels(eng, e) {
            if !self.mark_sent(eng, s, active, a, c, sc) {
                return false;
            }
        }
        let m = &eng.sys.model;
        match m.edges.get(e as usize).map(|x| x.target) {
            Some(Target::Loc(t)) => {
                if sc.seen.insert((b, t)) {
                    sc.work.push((b, t));
                }
            }
            Some(Target::Bp(bp)) if depth < 16 => {
                if let Some(bp) = m.bps.get(bp as usize) {
                    for &(e2, _) in bp.edges.iter() {
                        self.consider(eng, s, b, e2, depth + 1, sc);
                    }
                }
            }
            _ => return false,
        }
        true
    }

    /// Channel `c` can be sent before `a` moves: wake its receivers.
    fn mark_sent(
        &self,
        eng: &Engine<'_>,
        s: &SymState,
        active: &[u32],
        a: u32,
        c: u32,
        sc: &mut Scratch,
    ) -> bool {
        if sc.trecv.contains(&c) {
            // A participant of a's move listens to c afterwards.
            return false;
        }
        if !sc.sent.insert(c) {
            return true;
        }
        let sys = eng.sys;
        if sys.big_channel.get(c as usize).copied().unwrap_or(false) {
            for &r in active {
                if r == a {
                    continue;
                }
                let gl = eng.loc(s.disc, r);
                if sys
                    .recv_at
                    .get(gl as usize)
                    .is_some_and(|x| x.iter().any(|y| y.0 == c))
                    && sc.seen.insert((r, gl))
                {
                    sc.work.push((r, gl));
                }
            }
        } else if let Some(list) = sys.model.recv.get(c as usize) {
            for rc in list {
                if rc.aut != a
                    && eng.loc(s.disc, rc.aut) == rc.loc
                    && sc.seen.insert((rc.aut, rc.loc))
                {
                    sc.work.push((rc.aut, rc.loc));
                }
            }
        }
        if let Some(waiting) = sc.pending.remove(&c) {
            for (b, l) in waiting {
                if let Some(x) = sys
                    .recv_at
                    .get(l as usize)
                    .and_then(|r| r.iter().find(|x| x.0 == c))
                {
                    for &ge in x.2.iter() {
                        self.consider(eng, s, b, ge, 0, sc);
                    }
                }
            }
        }
        true
    }
}

/// Whether the enabling zones of `succs` cover `zone`.
pub fn covers(zone: &Dbm, succs: &[Succ]) -> bool {
    if succs.iter().any(|x| zone.is_subset_of(&x.enabling)) {
        return true;
    }
    let en: Vec<Dbm> = succs.iter().map(|x| x.enabling.clone()).collect();
    subtract(std::slice::from_ref(zone), &en).is_empty()
}

impl Engine<'_> {
    /// The successors to explore from `s`: an ample set when the reduction
    /// is on and finds one (returns `true`), otherwise all of them.
    ///
    /// # Errors
    /// As [`Engine::successors`].
    pub fn ample(
        &mut self,
        s: &SymState,
        out: &mut Vec<Succ>,
    ) -> Result<bool, plp_core::diagnostic::Diagnostic> {
        let Some(mut red) = self.reduction.take() else {
            self.successors(s, out)?;
            return Ok(false);
        };
        let r = self.ample_with(&mut red, s, out);
        self.reduction = Some(red);
        r
    }

    fn ample_with(
        &mut self,
        red: &mut Reduction,
        s: &SymState,
        out: &mut Vec<Succ>,
    ) -> Result<bool, plp_core::diagnostic::Diagnostic> {
        let sys = self.sys;
        let active: Vec<u32> = self.sets.get(s.active).to_vec();
        let committed: Vec<u32> = active
            .iter()
            .copied()
            .filter(|&a| sys.kind(self.loc(s.disc, a)) == LocationKind::Committed)
            .collect();
        if committed.len() >= 2 {
            for &a in &committed {
                if !red.candidate(self, s, &active, a) {
                    continue;
                }
                let n0 = out.len();
                self.successors_of(s, a, &active, out)?;
                if out.len() > n0 && covers(&s.zone, &out[n0..]) {
                    return Ok(true);
                }
                out.truncate(n0);
            }
        }
        self.successors(s, out)?;
        Ok(false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicate::compile_predicate;
    use plp_core::ir::{Edge, Location, Origin, Rate, VarId};

    fn pred(net: &Network, text: &str) -> PExpr {
        compile_predicate(&text.parse().expect("parses"), net, None)
            .expect("compiles")
            .root
    }

    #[test]
    fn the_graph_busy_counter_is_safe() {
        let t = plp_core::translate::translate(
            plp_core::reference::benchmarks::tree(2).expect("builds"),
        )
        .expect("translates");
        let sys = System::compile(&t.network, &[]).expect("compiles");
        let r = Reduction::new(&sys, &Visible::default());
        let busy = t.network.var("tree_busy").expect("declared");
        assert!(r.is_safe_counter(busy.0));
        let dir = t.network.var("direction").expect("declared");
        assert!(!r.is_safe_counter(dir.0));
    }

    /// `k` counts automata in `on`; with the range `0..=hi` it is safe only for `hi >= 2`.
    fn counting(hi: i64) -> (Network, VarId) {
        let mut net = Network::new();
        let k = net.add_int("k", 0, hi, 0);
        for name in ["Pa", "Pb"] {
            let id = net.add_automaton(name, Origin::Other(String::new()));
            let a = net.automaton_mut(id).expect("added");
            let off = a.add_location(Location::committed("off"));
            let on = a.add_location(Location::normal("on").with_rate(Rate::new(1, 1)));
            a.set_initial(off);
            let inc = Expr::binary(BinOp::Add, Expr::var(k), Expr::int(1));
            let dec = Expr::binary(BinOp::Sub, Expr::var(k), Expr::int(1));
            a.add_edge(Edge::new(off, on).with_update(Update::assign(k, inc)));
            a.add_edge(Edge::new(on, off).with_update(Update::assign(k, dec)));
        }
        (net, k)
    }

    #[test]
    fn counters_are_safe_when_their_range_holds_every_sum() {
        for (hi, safe) in [(2, true), (5, true), (1, false)] {
            let (net, k) = counting(hi);
            let sys = System::compile(&net, &[]).expect("compiles");
            let r = Reduction::new(&sys, &Visible::default());
            assert_eq!(r.is_safe_counter(k.0), safe, "range 0..={hi}");
        }
    }

    #[test]
    fn deadlock_polarity() {
        let (net, _) = counting(2);
        for (text, neg, negative) in [
            ("deadlock", false, false),
            ("!deadlock", true, false),
            ("deadlock && k == 1", false, false),
            ("deadlock || k == 1", false, false),
            ("!deadlock && k == 1", false, true),
            ("deadlock || k == 1", true, true),
            ("k == 1", true, false),
        ] {
            assert_eq!(
                deadlock_negative(&pred(&net, text), neg),
                negative,
                "{text} (negated: {neg})"
            );
        }
    }

    #[test]
    fn what_a_predicate_observes() {
        let (net, k) = counting(2);
        let v = Visible::of(&pred(&net, "k == 1 && Pb.on"), net.vars().len());
        assert_eq!(v.keys, vec![k.0]);
        assert_eq!(v.automata, vec![1]);
    }
}
