//! Symbolic states and their action successors, with UPPAAL's semantics
//! (`uppaal-format.md` §2.5, §3).
//!
//! A [`SymState`] is a discrete state (the root of a hash-consed array in the
//! [`Pool`]: automaton locations, then the int store), the sorted set of its
//! *interesting* automata ([`super::system`]), and a zone over its active
//! clocks. Stored zones are **delay-closed**: the zone after an action, let
//! time pass (unless an urgent or committed location forbids it) and
//! intersected with the invariants, then extrapolated.
//!
//! One action transition is
//! - an internal edge, or a send `c!` together with **every** automaton that
//!   has an enabled `c?` edge (several enabled receive edges of one automaton
//!   are a non-deterministic choice; a receiver whose edge has a clock guard
//!   splits the zone into the part where it joins and the part where it
//!   does not);
//! - guards (data and clock) of all participants evaluated in the source
//!   state; then updates in order: the sender's, then the receivers' in
//!   automaton order; each participant's edge into a branchpoint continues
//!   with one of the branchpoint's edges (weights ignored: non-determinism);
//! - if some automaton is in a committed location, at least one participant
//!   must leave a committed location;
//! - the invariants of the target state must hold right after the action.
//!
//! The successor also yields the **enabling zone** of the transition (the
//! valuations of the source zone from which it can fire), from which
//! deadlocks are computed.

use plp_core::diagnostic::{Code, Diagnostic};
use plp_core::ir::eval::{self, Env, EvalError, NoRandom, SlotKind, Value};
use plp_core::ir::{ConstId, LValue, LocationKind, Update, VarId};

use super::dbm::{Dbm, MAX_CONSTANT, le, lt};
use super::store::{FxMap, Pool};
use super::system::{SAtom, SNum, System};
use crate::sim_network::{SendChan, Target};

/// A symbolic state.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct SymState {
    /// Root of the discrete array in the pool.
    pub disc: u32,
    /// Id of the sorted interesting-automata set in the [`SetPool`].
    pub active: u32,
    /// The zone.
    pub zone: Dbm,
}

/// One automaton's part in a transition: the edge it takes, then the edges
/// out of branchpoints it passes (global edge numbers).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Move {
    /// The automaton.
    pub aut: u32,
    /// The edges.
    pub edges: Vec<u32>,
}

/// An action transition: the sender (or the internal edge's automaton) first,
/// then the receivers in automaton order.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Transition {
    /// The moves.
    pub moves: Vec<Move>,
}

/// A successor with the transition that produced it and its enabling zone.
#[derive(Debug, Clone)]
pub struct Succ {
    /// The successor state.
    pub state: SymState,
    /// How.
    pub via: Transition,
    /// The valuations of the source zone from which it fires.
    pub enabling: Dbm,
}

/// Interned sorted sets of automata.
#[derive(Debug, Default, Clone)]
pub struct SetPool {
    sets: Vec<Box<[u32]>>,
    index: FxMap<Box<[u32]>, u32>,
}

impl SetPool {
    /// Interns a sorted set.
    pub fn intern(&mut self, s: &[u32]) -> u32 {
        if let Some(&id) = self.index.get(s) {
            return id;
        }
        let id = u32::try_from(self.sets.len()).unwrap_or(u32::MAX);
        let b: Box<[u32]> = s.into();
        self.sets.push(b.clone());
        self.index.insert(b, id);
        id
    }
    /// The set with an id.
    pub fn get(&self, id: u32) -> &[u32] {
        self.sets.get(id as usize).map_or(&[], |b| b)
    }
    /// Bytes held, approximately.
    pub fn heap_bytes(&self) -> usize {
        self.sets.iter().map(|s| s.len() * 8 + 40).sum::<usize>()
    }
}

/// Reads variables from a discrete state plus pending writes.
pub struct View<'a> {
    sys: &'a System<'a>,
    pool: &'a Pool,
    root: u32,
    overlay: &'a [(usize, i64)],
}

impl<'a> View<'a> {
    /// A view of a discrete state with pending int-store writes.
    pub fn new(
        sys: &'a System<'a>,
        pool: &'a Pool,
        root: u32,
        overlay: &'a [(usize, i64)],
    ) -> View<'a> {
        View {
            sys,
            pool,
            root,
            overlay,
        }
    }

    /// The int-store slot `i`.
    #[inline]
    pub fn int(&self, i: usize) -> i64 {
        if let Some(&(_, v)) = self.overlay.iter().rev().find(|w| w.0 == i) {
            return v;
        }
        i64::from(self.pool.get(self.root, self.sys.n_aut + i) as i32)
    }
}

impl Env for View<'_> {
    fn constant(&self, c: ConstId) -> Result<i64, EvalError> {
        self.sys
            .consts
            .get(c.index())
            .copied()
            .ok_or(EvalError::IllTyped)
    }
    fn read(&self, v: VarId) -> Result<Value, EvalError> {
        let slot = self.sys.model.layout.slot(v).ok_or(EvalError::IllTyped)?;
        if slot.len.is_some() || slot.kind == SlotKind::Double {
            return Err(EvalError::IllTyped);
        }
        Ok(Value::Int(self.int(slot.offset as usize)))
    }
    fn read_elem(&self, v: VarId, index: i64) -> Result<Value, EvalError> {
        let slot = self.sys.model.layout.slot(v).ok_or(EvalError::IllTyped)?;
        let len = slot.len.ok_or(EvalError::IllTyped)?;
        if slot.kind == SlotKind::Double {
            return Err(EvalError::IllTyped);
        }
        match u32::try_from(index) {
            Ok(i) if i < len => Ok(Value::Int(self.int(slot.offset as usize + i as usize))),
            _ => Err(EvalError::IndexOutOfRange { var: v, index }),
        }
    }
}

/// The mutable stores of an exploration and the successor function.
#[derive(Debug)]
pub struct Engine<'s> {
    /// The compiled network.
    pub sys: &'s System<'s>,
    /// Discrete states.
    pub pool: Pool,
    /// Interesting-automata sets.
    pub sets: SetPool,
    /// Extra always-active clock ids (the trace's global time), sorted.
    pub extra_clocks: Vec<u32>,
    /// Whether to extrapolate.
    pub extrapolate: bool,
    /// The partial-order reduction of committed steps, when in force ([`Engine::ample`]).
    pub reduction: Option<Box<super::reduction::Reduction>>,
}

/// Builds a runtime-error diagnostic.
fn runtime_error(sys: &System<'_>, aut: u32, edge: u32, e: EvalError) -> Diagnostic {
    let name = sys
        .net
        .automata()
        .get(aut as usize)
        .map_or("?", |a| a.name());
    let local = sys.model.edges.get(edge as usize).map_or(0, |x| x.local.0);
    Diagnostic::error(
        Code::SymbolicError,
        format!("automaton `{name}`, edge {local}: {e}"),
    )
    .with_help("UPPAAL aborts the verification on this error too; fix the model (ranges, indices, divisions)")
}

/// A receiver of a send: (automaton, location, candidate receiving edges).
type Receiving = (u32, u32, Vec<u32>);

/// One way the receivers take part: the zone where it holds and the chosen
/// receivers as (automaton, location, edge).
type Combo = (Dbm, Vec<(u32, u32, u32)>);

/// The flat channel index that send `send` of edge `ge` (of automaton `a`) is
/// on in `view`; a computed index out of the array's range is an error.
#[inline]
fn send_channel(
    sys: &System<'_>,
    send: &SendChan,
    a: u32,
    ge: u32,
    view: &View<'_>,
) -> Result<u32, Diagnostic> {
    match send {
        SendChan::Fixed(c) => Ok(*c),
        SendChan::Dynamic { base, len, index } => {
            let i = eval::eval(index, view, &mut NoRandom)
                .map_err(|e| runtime_error(sys, a, ge, e))?
                .as_int()
                .unwrap_or(-1);
            if i < 0 || i >= i64::from(*len) {
                return Err(runtime_error(
                    sys,
                    a,
                    ge,
                    EvalError::IndexOutOfRange {
                        var: VarId(0),
                        index: i,
                    },
                ));
            }
            Ok(base + i as u32)
        }
    }
}
/// A participant while a transition is being built.
#[derive(Debug, Clone)]
struct Part {
    aut: u32,
    edges: Vec<u32>,
    target: u32,
}

impl<'s> Engine<'s> {
    /// A fresh engine over a compiled system.
    pub fn new(sys: &'s System<'s>) -> Engine<'s> {
        Engine {
            sys,
            pool: Pool::new(sys.n_aut + sys.n_ints),
            sets: SetPool::default(),
            extra_clocks: Vec::new(),
            extrapolate: sys.extrapolate,
            reduction: None,
        }
    }

    /// The location (global id) of automaton `a` in discrete state `disc`.
    #[inline]
    pub fn loc(&self, disc: u32, a: u32) -> u32 {
        self.pool.get(disc, a as usize)
    }

    /// A view of a discrete state.
    pub fn view<'v>(&'v self, disc: u32) -> View<'v> {
        View::new(self.sys, &self.pool, disc, &[])
    }

    fn is_always(&self, c: u32) -> bool {
        self.sys.always.get(c as usize).copied().unwrap_or(true)
            || self.extra_clocks.binary_search(&c).is_ok()
    }

    /// Evaluates a clock bound in a view.
    fn bound(&self, at: &SAtom, view: &View<'_>) -> Result<i32, EvalError> {
        match &at.bound {
            SNum::Const(c) => Ok(*c),
            SNum::Expr(e) => {
                let v = eval::eval(e, view, &mut NoRandom)?
                    .as_int()
                    .ok_or(EvalError::IllTyped)?;
                if v.abs() >= MAX_CONSTANT {
                    return Err(EvalError::Overflow);
                }
                Ok(v as i32)
            }
        }
    }

    /// Intersects a zone with atoms evaluated in a view.
    fn apply_atoms(&self, z: &mut Dbm, atoms: &[SAtom], view: &View<'_>) -> Result<(), EvalError> {
        for at in atoms {
            let c = self.bound(at, view)?;
            let b = if at.strict { lt(c) } else { le(c) };
            z.constrain_clocks(at.lhs, at.rhs, b);
            if z.is_empty() {
                return Ok(());
            }
        }
        Ok(())
    }

    /// The invariant atoms of a set of automata in a discrete state, evaluated.
    fn invariants(
        &self,
        disc: u32,
        active: &[u32],
        out: &mut Vec<(u32, bool, i32)>,
    ) -> Result<(), (u32, EvalError)> {
        out.clear();
        let view = self.view(disc);
        for &a in active {
            let gl = self.loc(disc, a);
            for at in self.sys.inv_atoms.get(gl as usize).map_or(&[][..], |x| x) {
                let c = self.bound(at, &view).map_err(|e| (a, e))?;
                if let Some(x) = at.lhs {
                    out.push((x, at.strict, c));
                }
            }
        }
        Ok(())
    }

    /// Whether time may pass in a discrete state (no urgent or committed location).
    pub fn delay_allowed(&self, disc: u32, active: u32) -> bool {
        self.sets
            .get(active)
            .iter()
            .all(|&a| self.sys.kind(self.loc(disc, a)) == LocationKind::Normal)
    }

    /// Delays (if allowed), applies the invariants and extrapolates.
    fn close_state(&self, disc: u32, active: u32, z: &mut Dbm, invs: &[(u32, bool, i32)]) {
        let apply = |z: &mut Dbm| {
            for &(x, strict, c) in invs {
                z.constrain_clock_upper(x, if strict { lt(c) } else { le(c) });
            }
        };
        apply(z);
        if self.delay_allowed(disc, active) {
            z.up();
            apply(z);
        }
        if self.extrapolate && !z.is_empty() {
            let n = z.dim();
            let mut lo = Vec::with_capacity(n);
            let mut up = Vec::with_capacity(n);
            lo.push(0);
            up.push(0);
            for &c in z.clocks() {
                if self.extra_clocks.binary_search(&c).is_ok() {
                    lo.push(MAX_CONSTANT as i32 - 1);
                    up.push(MAX_CONSTANT as i32 - 1);
                } else {
                    lo.push(self.sys.lower.get(c as usize).copied().unwrap_or(-1));
                    up.push(self.sys.upper.get(c as usize).copied().unwrap_or(-1));
                }
            }
            z.extrapolate_lu(&lo, &up);
            // Extrapolation may drop invariant bounds above L; they hold anyway.
            apply(z);
        }
    }

    /// The initial state.
    ///
    /// # Errors
    /// A runtime error evaluating an invariant bound.
    pub fn initial(&mut self) -> Result<SymState, Diagnostic> {
        let sys = self.sys;
        let mut arr = Vec::with_capacity(sys.n_aut + sys.n_ints);
        let mut active = Vec::new();
        let mut clocks: Vec<u32> = (0..sys.always.len() as u32)
            .filter(|&c| self.is_always(c))
            .collect();
        clocks.extend(self.extra_clocks.iter().copied());
        for a in 0..sys.n_aut {
            let gl = sys.initial(a);
            arr.push(gl);
            if sys.interesting.get(gl as usize).copied().unwrap_or(true) {
                active.push(a as u32);
            }
            clocks.extend_from_slice(sys.live(gl));
        }
        for &v in &sys.model.init_ints {
            arr.push(v as i32 as u32);
        }
        let disc = self.pool.from_slice(&arr);
        let act = self.sets.intern(&active);
        let mut zone = Dbm::zero(clocks);
        let mut invs = Vec::new();
        self.invariants(disc, &active, &mut invs)
            .map_err(|(a, e)| runtime_error(sys, a, 0, e))?;
        self.close_state(disc, act, &mut zone, &invs);
        Ok(SymState {
            disc,
            active: act,
            zone,
        })
    }

    /// The edges of automaton `r` (in location `gl`) receiving on flat channel `c`.
    fn receive_edges(&self, gl: u32, c: u32) -> Option<(u32, &[u32])> {
        self.sys
            .recv_at
            .get(gl as usize)?
            .iter()
            .find(|(ch, _, _)| *ch == c)
            .map(|(_, elem, es)| (*elem, &es[..]))
    }

    /// All action successors of `s`, appended to `out`.
    ///
    /// # Errors
    /// A runtime error in a guard or an update ([`Code::SymbolicError`]).
    pub fn successors(&mut self, s: &SymState, out: &mut Vec<Succ>) -> Result<(), Diagnostic> {
        let sys = self.sys;
        let active: Vec<u32> = self.sets.get(s.active).to_vec();
        let committed_now = active
            .iter()
            .any(|&a| sys.kind(self.loc(s.disc, a)) == LocationKind::Committed);
        for &a in &active {
            let la = self.loc(s.disc, a);
            let Some(l) = sys.model.locs.get(la as usize) else {
                continue;
            };
            let (o0, o1) = l.own;
            for oi in o0..o1 {
                let Some(&ge) = sys.model.own.get(oi as usize) else {
                    continue;
                };
                self.fire(s, a, la, ge, committed_now, &active, out)?;
            }
        }
        Ok(())
    }

    /// The action successors of `s` in which automaton `a` takes one of its
    /// own edges (internal or send), appended to `out`; `active` is the
    /// state's interesting set.
    ///
    /// # Errors
    /// As [`Engine::successors`].
    pub fn successors_of(
        &mut self,
        s: &SymState,
        a: u32,
        active: &[u32],
        out: &mut Vec<Succ>,
    ) -> Result<(), Diagnostic> {
        let sys = self.sys;
        let committed_now = active
            .iter()
            .any(|&b| sys.kind(self.loc(s.disc, b)) == LocationKind::Committed);
        let la = self.loc(s.disc, a);
        let Some(l) = sys.model.locs.get(la as usize) else {
            return Ok(());
        };
        let (o0, o1) = l.own;
        for oi in o0..o1 {
            let Some(&ge) = sys.model.own.get(oi as usize) else {
                continue;
            };
            self.fire(s, a, la, ge, committed_now, active, out)?;
        }
        Ok(())
    }

    /// Data guard of an edge in the source view.
    fn data_ok(&self, ge: u32, view: &View<'_>) -> Result<bool, EvalError> {
        match self
            .sys
            .model
            .edges
            .get(ge as usize)
            .and_then(|e| e.data.as_ref())
        {
            None => Ok(true),
            Some(d) => Ok(eval::eval(d, view, &mut NoRandom)?.as_bool()),
        }
    }

    /// The successors of `s` in which automaton `a` (in location `la`) takes
    /// its own edge `ge`, with every receiver if it sends, appended to `out`.
    #[allow(clippy::too_many_arguments)]
    fn fire(
        &mut self,
        s: &SymState,
        a: u32,
        la: u32,
        ge: u32,
        committed_now: bool,
        active: &[u32],
        out: &mut Vec<Succ>,
    ) -> Result<(), Diagnostic> {
        let sys = self.sys;
        let Some(em) = sys.model.edges.get(ge as usize) else {
            return Ok(());
        };
        let src_committed = sys.kind(la) == LocationKind::Committed;
        if committed_now && !src_committed && em.send.is_none() {
            return Ok(());
        }
        let view = self.view(s.disc);
        if !self
            .data_ok(ge, &view)
            .map_err(|e| runtime_error(sys, a, ge, e))?
        {
            return Ok(());
        }
        let mut zg = s.zone.clone();
        self.apply_atoms(&mut zg, &sys.edge_atoms[ge as usize], &view)
            .map_err(|e| runtime_error(sys, a, ge, e))?;
        if zg.is_empty() {
            return Ok(());
        }
        let receivers = match &em.send {
            None => Vec::new(),
            Some(send) => {
                let c = send_channel(sys, send, a, ge, &view)?;
                self.receivers(s, a, c, active, &view)?
            }
        };
        let combos = self.combine_receivers(zg, &receivers, &view)?;
        for (zc, chosen) in combos {
            if committed_now
                && !src_committed
                && !chosen
                    .iter()
                    .any(|&(_, gl, _)| sys.kind(gl) == LocationKind::Committed)
            {
                continue;
            }
            for parts in self.branch_choices(a, ge, &chosen) {
                if let Some(succ) = self.apply(s, &zc, &parts, active)? {
                    out.push(succ);
                }
            }
        }
        Ok(())
    }

    /// The receivers of a send by automaton `a` on flat channel `c` in `s`,
    /// sorted by automaton: each other automaton with a receiving edge for
    /// `c` whose data guard holds.
    #[inline]
    fn receivers(
        &self,
        s: &SymState,
        a: u32,
        c: u32,
        active: &[u32],
        view: &View<'_>,
    ) -> Result<Vec<Receiving>, Diagnostic> {
        let sys = self.sys;
        let mut receivers: Vec<Receiving> = Vec::new();
        let mut consider = |r: u32, gl: u32, elem: u32, edges: &[u32]| -> Result<(), Diagnostic> {
            if r == a {
                return Ok(());
            }
            let cands = self.receiving_edges(r, elem, edges, view)?;
            if !cands.is_empty() {
                receivers.push((r, gl, cands));
            }
            Ok(())
        };
        if sys.big_channel.get(c as usize).copied().unwrap_or(false) {
            for &r in active {
                let gl = self.loc(s.disc, r);
                if let Some((elem, es)) = self.receive_edges(gl, c) {
                    consider(r, gl, elem, es)?;
                }
            }
        } else if let Some(list) = sys.model.recv.get(c as usize) {
            for rc in list {
                if self.loc(s.disc, rc.aut) == rc.loc {
                    consider(rc.aut, rc.loc, rc.elem, &rc.edges)?;
                }
            }
        }
        receivers.sort_by_key(|r| r.0);
        Ok(receivers)
    }

    /// Which of `edges` (of receiver `r`, for channel element `elem`) can
    /// receive in `view`: computed index equal to `elem`, data guard true.
    #[inline]
    fn receiving_edges(
        &self,
        r: u32,
        elem: u32,
        edges: &[u32],
        view: &View<'_>,
    ) -> Result<Vec<u32>, Diagnostic> {
        let sys = self.sys;
        let mut cands = Vec::new();
        for &re in edges {
            let Some(rm) = sys.model.edges.get(re as usize) else {
                continue;
            };
            if let Some(ix) = &rm.recv_index {
                let i = eval::eval(ix, view, &mut NoRandom)
                    .map_err(|e| runtime_error(sys, r, re, e))?
                    .as_int()
                    .unwrap_or(-1);
                if i != i64::from(elem) {
                    continue;
                }
            }
            if self
                .data_ok(re, view)
                .map_err(|e| runtime_error(sys, r, re, e))?
            {
                cands.push(re);
            }
        }
        Ok(cands)
    }

    /// Combines the receivers' choices, starting from the sender's zone `zg`:
    /// every way the receivers can take part, each with its zone (a clock
    /// guard splits the zone).
    #[inline]
    fn combine_receivers(
        &self,
        zg: Dbm,
        receivers: &[Receiving],
        view: &View<'_>,
    ) -> Result<Vec<Combo>, Diagnostic> {
        let mut combos: Vec<Combo> = vec![(zg, Vec::new())];
        for receiver in receivers {
            let mut next = Vec::new();
            for (z, chosen) in combos {
                self.join_receiver(z, chosen, receiver, view, &mut next)?;
            }
            combos = next;
        }
        Ok(combos)
    }

    /// Appends to `next` the combinations extending `(z, chosen)` with
    /// `receiver`: one per candidate edge whose clock guard meets `z`, and,
    /// if a candidate has a clock guard, the rest of `z` where it stays put.
    #[inline]
    fn join_receiver(
        &self,
        z: Dbm,
        chosen: Vec<(u32, u32, u32)>,
        (r, gl, cands): &Receiving,
        view: &View<'_>,
        next: &mut Vec<Combo>,
    ) -> Result<(), Diagnostic> {
        let sys = self.sys;
        let mut joined: Vec<Dbm> = Vec::new();
        let mut clocked = false;
        for &re in cands {
            let atoms = &sys.edge_atoms[re as usize];
            let mut zr = z.clone();
            if !atoms.is_empty() {
                clocked = true;
                self.apply_atoms(&mut zr, atoms, view)
                    .map_err(|e| runtime_error(sys, *r, re, e))?;
            }
            if !zr.is_empty() {
                let mut ch = chosen.clone();
                ch.push((*r, *gl, re));
                joined.push(zr.clone());
                next.push((zr, ch));
            }
        }
        if clocked {
            // Where no candidate's clock guard holds, r stays put.
            let mut rest = vec![z];
            for j in &joined {
                rest = rest.iter().flat_map(|p| p.subtract(j)).collect();
            }
            for p in rest {
                next.push((p, chosen.clone()));
            }
        }
        Ok(())
    }

    /// The participants of a transition, sender `a` with edge `ge` first, then
    /// the `chosen` receivers, expanded through branchpoints: the product of
    /// every participant's branch choices.
    #[inline]
    fn branch_choices(&self, a: u32, ge: u32, chosen: &[(u32, u32, u32)]) -> Vec<Vec<Part>> {
        let mut parts = vec![Part {
            aut: a,
            edges: vec![ge],
            target: 0,
        }];
        for &(r, _, re) in chosen {
            parts.push(Part {
                aut: r,
                edges: vec![re],
                target: 0,
            });
        }
        let mut choices: Vec<Vec<Part>> = vec![Vec::new()];
        for p in &parts {
            let paths = self.branch_paths(p.edges[0]);
            let mut next = Vec::with_capacity(choices.len() * paths.len());
            for c in &choices {
                for (edges, target) in &paths {
                    let mut c2 = c.clone();
                    c2.push(Part {
                        aut: p.aut,
                        edges: edges.clone(),
                        target: *target,
                    });
                    next.push(c2);
                }
            }
            choices = next;
        }
        choices
    }

    /// The ways an edge continues through branchpoints: `(edges, final location)`.
    fn branch_paths(&self, ge: u32) -> Vec<(Vec<u32>, u32)> {
        let mut out = Vec::new();
        let mut stack = vec![(vec![ge], 0u32)];
        while let Some((edges, depth)) = stack.pop() {
            let last = *edges.last().unwrap_or(&ge);
            match self.sys.model.edges.get(last as usize).map(|e| e.target) {
                Some(Target::Loc(l)) => out.push((edges, l)),
                Some(Target::Bp(b)) if depth < 16 => {
                    if let Some(bp) = self.sys.model.bps.get(b as usize) {
                        for &(e2, _) in bp.edges.iter().rev() {
                            let mut es = edges.clone();
                            es.push(e2);
                            stack.push((es, depth + 1));
                        }
                    }
                }
                _ => {}
            }
        }
        out
    }

    /// Applies a complete transition: updates, targets, invariants, resets, delay.
    fn apply(
        &mut self,
        s: &SymState,
        zc: &Dbm,
        parts: &[Part],
        active: &[u32],
    ) -> Result<Option<Succ>, Diagnostic> {
        let sys = self.sys;
        let mut overlay: Vec<(usize, i64)> = Vec::new();
        let mut resets: Vec<(u32, i32)> = Vec::new();
        let mut zone = zc.clone();
        for p in parts {
            for (k, &e) in p.edges.iter().enumerate() {
                let Some(em) = sys.model.edges.get(e as usize) else {
                    continue;
                };
                // Branch edges may carry guards too (evaluated after the updates so far).
                if k > 0 {
                    let view = View::new(sys, &self.pool, s.disc, &overlay);
                    if !self
                        .data_ok(e, &view)
                        .map_err(|x| runtime_error(sys, p.aut, e, x))?
                    {
                        return Ok(None);
                    }
                    self.apply_atoms(&mut zone, &sys.edge_atoms[e as usize], &view)
                        .map_err(|x| runtime_error(sys, p.aut, e, x))?;
                    if zone.is_empty() {
                        return Ok(None);
                    }
                }
                let dbl = sys.double_update.get(e as usize);
                for (ui, u) in em.updates.iter().enumerate() {
                    if dbl.and_then(|d| d.get(ui)).copied().unwrap_or(false) {
                        continue;
                    }
                    self.update(s.disc, u, &mut overlay, &mut resets)
                        .map_err(|x| runtime_error(sys, p.aut, e, x))?;
                }
            }
        }
        // New discrete state.
        let mut writes: Vec<(usize, u32)> = Vec::with_capacity(parts.len() + overlay.len());
        for p in parts {
            writes.push((p.aut as usize, p.target));
        }
        for &(i, v) in &overlay {
            writes.push((sys.n_aut + i, v as i32 as u32));
        }
        let disc = self.pool.set_many(s.disc, &mut writes);
        let mut act: Vec<u32> = active
            .iter()
            .copied()
            .filter(|x| !parts.iter().any(|p| p.aut == *x))
            .collect();
        for p in parts {
            if sys
                .interesting
                .get(p.target as usize)
                .copied()
                .unwrap_or(true)
            {
                act.push(p.aut);
            }
        }
        act.sort_unstable();
        act.dedup();
        let act_id = self.sets.intern(&act);
        // Invariants of the target state.
        let mut invs = Vec::new();
        self.invariants(disc, &act, &mut invs)
            .map_err(|(a, e)| runtime_error(sys, a, 0, e))?;
        // Enabling zone: the target invariants on clocks that are not reset.
        let mut enabling = zone;
        for &(x, strict, c) in &invs {
            let bound = if strict { lt(c) } else { le(c) };
            if let Some(&(_, v)) = resets.iter().rev().find(|r| r.0 == x) {
                if (strict && v >= c) || (!strict && v > c) {
                    return Ok(None);
                }
            } else {
                enabling.constrain_clock_upper(x, bound);
            }
        }
        if enabling.is_empty() {
            return Ok(None);
        }
        let mut z = enabling.clone();
        for &(x, v) in &resets {
            z.add_clock(x, v);
        }
        // Drop the clocks the moved automata no longer need.
        z.retain_clocks(|c| {
            if self.is_always(c) {
                return true;
            }
            for p in parts {
                if sys
                    .owned
                    .get(p.aut as usize)
                    .is_some_and(|o| o.binary_search(&c).is_ok())
                {
                    return sys.live(p.target).binary_search(&c).is_ok();
                }
            }
            true
        });
        self.close_state(disc, act_id, &mut z, &invs);
        if z.is_empty() {
            return Ok(None);
        }
        Ok(Some(Succ {
            state: SymState {
                disc,
                active: act_id,
                zone: z,
            },
            via: Transition {
                moves: parts
                    .iter()
                    .map(|p| Move {
                        aut: p.aut,
                        edges: p.edges.clone(),
                    })
                    .collect(),
            },
            enabling,
        }))
    }

    /// Runs one update on the overlay (data) or the reset list (clocks).
    fn update(
        &self,
        disc: u32,
        u: &Update,
        overlay: &mut Vec<(usize, i64)>,
        resets: &mut Vec<(u32, i32)>,
    ) -> Result<(), EvalError> {
        let sys = self.sys;
        match u {
            Update::Reset { clock, value } => {
                let view = View::new(sys, &self.pool, disc, overlay);
                let v = eval::eval(value, &view, &mut NoRandom)?
                    .as_int()
                    .ok_or(EvalError::IllTyped)?;
                if v < 0 {
                    return Err(EvalError::NegativeClock(*clock));
                }
                if v >= MAX_CONSTANT {
                    return Err(EvalError::Overflow);
                }
                resets.push((clock.0, v as i32));
            }
            Update::Assign { target, value } => {
                let view = View::new(sys, &self.pool, disc, overlay);
                let var = target.var();
                let slot = *sys.model.layout.slot(var).ok_or(EvalError::IllTyped)?;
                let elem = match target {
                    LValue::Var(_) if slot.len.is_none() => 0usize,
                    LValue::Elem(_, idx) => {
                        let len = slot.len.ok_or(EvalError::IllTyped)?;
                        let i = eval::eval(idx, &view, &mut NoRandom)?
                            .as_int()
                            .ok_or(EvalError::IllTyped)?;
                        match u32::try_from(i) {
                            Ok(i) if i < len => i as usize,
                            _ => return Err(EvalError::IndexOutOfRange { var, index: i }),
                        }
                    }
                    LValue::Var(_) => return Err(EvalError::IllTyped),
                };
                let v = eval::eval(value, &view, &mut NoRandom)?;
                let i = match (slot.kind, v) {
                    (SlotKind::Double, _) => return Ok(()),
                    (SlotKind::Bool, v) => i64::from(v.as_bool()),
                    (_, Value::Int(i)) => i,
                    (_, Value::Double(_)) => return Err(EvalError::IllTyped),
                };
                if i < slot.lo || i > slot.hi {
                    return Err(EvalError::ValueOutOfRange { var, value: i });
                }
                overlay.push((slot.offset as usize + elem, i));
            }
        }
        Ok(())
    }

    /// Bytes held by the stores, approximately.
    pub fn heap_bytes(&self) -> usize {
        self.pool.heap_bytes() + self.sets.heap_bytes()
    }
}
