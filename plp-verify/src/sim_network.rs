//! The network compiled for simulation: flat tables indexed by dense
//! integers, built once in one linear pass over the [`Network`].
//!
//! Locations, branchpoints and edges of all automata are numbered globally
//! (an automaton's items are contiguous). Per location the outgoing edges are
//! split into **own moves** (no synchronisation or a send — they can fire on
//! their own) and **receives** (they fire only when dragged along by a send);
//! guards are pre-split into clock atoms with folded constant bounds plus a
//! clock-free data guard, simplified once here: constant parts are folded
//! (`true == true && x` becomes `x`), a guard that is always true is dropped
//! and an edge whose guard is always false is left out of every list, so the
//! simulator never evaluates them. Per flat channel (an element of a channel array
//! counts once) the compiled model lists the `(automaton, location)` pairs
//! that can receive on it, in automaton order, so a broadcast visits only
//! its potential receivers. Per variable and shared clock it lists the
//! locations whose enabling window reads it, so a write re-schedules only
//! the automata that sit in such a location.

use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};
use plp_core::ir::eval::{Layout, SlotKind, Value, fold};
use plp_core::ir::{
    Adjacency, Automaton, BinOp, ClockConstraint, Edge, EdgeId, Expr, LValue, Location,
    LocationKind, Network, Node, Sync, SyncDir, UnOp, Update, invariant_bounds, split_guard,
};

/// A clock bound, folded when constant.
#[derive(Debug, Clone)]
pub(crate) enum Num {
    Const(f64),
    Expr(Expr),
}

/// One atomic clock constraint `lhs - rhs ≺ bound` (clock indices).
#[derive(Debug, Clone)]
pub(crate) struct Atom {
    pub lhs: Option<u32>,
    pub rhs: Option<u32>,
    pub strict: bool,
    pub bound: Num,
}

/// Where an edge leads, in global numbering.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Target {
    Loc(u32),
    Bp(u32),
}

/// The channel of a send.
#[derive(Debug, Clone)]
pub(crate) enum SendChan {
    /// A single channel or an array element with a constant index.
    Fixed(u32),
    /// An array element whose index is computed: base flat index, length, index.
    Dynamic { base: u32, len: u32, index: Expr },
}

/// A compiled edge.
#[derive(Debug, Clone)]
pub(crate) struct EdgeM {
    pub aut: u32,
    pub local: EdgeId,
    pub target: Target,
    /// The data guard is always false: the edge is in no list.
    pub never: bool,
    pub data: Option<Expr>,
    /// `data` as a conjunction of integer tests, when it has that form
    /// (the common `status == 2 && !busy`): checked without the evaluator.
    pub tests: Option<Box<[IntTest]>>,
    /// `updates` when all of them write literals (`status = 2`, `t = 0`):
    /// applied without the evaluator.
    pub literal: Option<Box<[LiteralUpdate]>>,
    pub atoms: Box<[Atom]>,
    pub send: Option<SendChan>,
    /// For receive edges on a channel array with a computed index: the index.
    pub recv_index: Option<Expr>,
    pub updates: Box<[Update]>,
    /// Dependency keys written (variables, then `nvars + clock`).
    pub writes: Box<[u32]>,
}

/// `ints[at] op k` for a scalar int or bool variable at `at` of the int store.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct IntTest {
    pub at: u32,
    pub op: BinOp,
    pub k: i64,
}

impl IntTest {
    #[inline(always)]
    pub fn holds(&self, ints: &[i64]) -> bool {
        let Some(&v) = ints.get(self.at as usize) else {
            return false;
        };
        match self.op {
            BinOp::Lt => v < self.k,
            BinOp::Le => v <= self.k,
            BinOp::Eq => v == self.k,
            BinOp::Ne => v != self.k,
            BinOp::Ge => v >= self.k,
            BinOp::Gt => v > self.k,
            _ => false,
        }
    }
}

/// `e` as a conjunction of [`IntTest`]s, if every conjunct is `x op k`,
/// `k op x`, `x` or `!x` for a scalar int or bool variable `x` and an int
/// literal `k` (what the evaluator would compute the same way).
fn int_tests(e: &Expr, layout: &Layout) -> Option<Box<[IntTest]>> {
    fn scalar(e: &Expr, layout: &Layout) -> Option<u32> {
        let Expr::Var(v) = e else { return None };
        let slot = layout.slot(*v)?;
        (slot.len.is_none() && matches!(slot.kind, SlotKind::Int | SlotKind::Bool))
            .then_some(slot.offset)
    }
    fn flipped(op: BinOp) -> BinOp {
        match op {
            BinOp::Lt => BinOp::Gt,
            BinOp::Le => BinOp::Ge,
            BinOp::Ge => BinOp::Le,
            BinOp::Gt => BinOp::Lt,
            other => other,
        }
    }
    fn collect(e: &Expr, layout: &Layout, out: &mut Vec<IntTest>) -> Option<()> {
        match e {
            Expr::Binary(BinOp::And, l, r) => {
                collect(l, layout, out)?;
                collect(r, layout, out)
            }
            Expr::Binary(op, l, r) if op.is_comparison() => {
                let t = match (l.as_ref(), r.as_ref()) {
                    (x, Expr::Int(k)) => IntTest {
                        at: scalar(x, layout)?,
                        op: *op,
                        k: *k,
                    },
                    (Expr::Int(k), x) => IntTest {
                        at: scalar(x, layout)?,
                        op: flipped(*op),
                        k: *k,
                    },
                    (x, Expr::Bool(b)) => IntTest {
                        at: scalar(x, layout)?,
                        op: *op,
                        k: i64::from(*b),
                    },
                    (Expr::Bool(b), x) => IntTest {
                        at: scalar(x, layout)?,
                        op: flipped(*op),
                        k: i64::from(*b),
                    },
                    _ => return None,
                };
                out.push(t);
                Some(())
            }
            Expr::Unary(UnOp::Not, x) => {
                out.push(IntTest {
                    at: scalar(x, layout)?,
                    op: BinOp::Eq,
                    k: 0,
                });
                Some(())
            }
            x => {
                out.push(IntTest {
                    at: scalar(x, layout)?,
                    op: BinOp::Ne,
                    k: 0,
                });
                Some(())
            }
        }
    }
    let mut out = Vec::new();
    collect(e, layout, &mut out)?;
    Some(out.into_boxed_slice())
}

/// An update that writes a literal: known in range when compiled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum LiteralUpdate {
    /// `ints[at] = value` (a scalar int or bool variable).
    Store { at: u32, value: i64 },
    /// Clock `clock` reset to `value` (≥ 0).
    Reset { clock: u32, value: f64 },
}

/// `updates` as [`LiteralUpdate`]s, if each assigns an int or bool literal
/// within its range to a scalar variable or resets a clock to a literal
/// (anything else, and any value the evaluator would reject, stays with it).
fn literal_updates(updates: &[Update], layout: &Layout) -> Option<Box<[LiteralUpdate]>> {
    updates
        .iter()
        .map(|u| match u {
            Update::Reset {
                clock,
                value: Expr::Int(v),
            } if *v >= 0 => Some(LiteralUpdate::Reset {
                clock: clock.0,
                value: *v as f64,
            }),
            Update::Assign {
                target: LValue::Var(var),
                value,
            } => {
                let slot = layout.slot(*var)?;
                if slot.len.is_some() {
                    return None;
                }
                let value = match (slot.kind, value) {
                    (SlotKind::Bool, Expr::Bool(b)) => i64::from(*b),
                    (SlotKind::Bool, Expr::Int(k)) => i64::from(*k != 0),
                    (SlotKind::Int, Expr::Int(k)) => *k,
                    (SlotKind::Int, Expr::Bool(b)) => i64::from(*b),
                    _ => return None,
                };
                (slot.lo..=slot.hi)
                    .contains(&value)
                    .then_some(LiteralUpdate::Store {
                        at: slot.offset,
                        value,
                    })
            }
            _ => None,
        })
        .collect()
}

/// A compiled location.
#[derive(Debug, Clone)]
pub(crate) struct Loc {
    pub aut: u32,
    pub kind: LocationKind,
    pub inv: Box<[Atom]>,
    pub rate: f64,
    pub own: (u32, u32),
    /// Normal, no invariant and no own move: nothing to schedule.
    pub idle: bool,
}

/// A compiled branchpoint: `(edge, cumulative weight)`.
#[derive(Debug, Clone)]
pub(crate) struct Bp {
    pub edges: Box<[(u32, u64)]>,
    pub total: u64,
}

/// A potential receiver of one flat channel.
#[derive(Debug, Clone)]
pub(crate) struct Receiver {
    pub aut: u32,
    pub loc: u32,
    /// The element of the channel array this entry is for (checked for computed indices).
    pub elem: u32,
    pub edges: Box<[u32]>,
}

/// An automaton's place in the global numbering.
#[derive(Debug, Clone)]
pub(crate) struct AutInfo {
    pub loc_base: u32,
    pub initial: u32,
}

/// The network compiled for simulation (and for the symbolic engine's tables).
#[derive(Debug)]
pub(crate) struct SimNetwork {
    pub layout: Layout,
    pub nvars: usize,
    pub nclocks: usize,
    pub auts: Vec<AutInfo>,
    pub locs: Vec<Loc>,
    pub bps: Vec<Bp>,
    pub edges: Vec<EdgeM>,
    pub own: Vec<u32>,
    pub recv: Vec<Vec<Receiver>>,
    pub deps: Vec<Vec<u32>>,
    pub init_ints: Vec<i64>,
    pub init_doubles: Vec<f64>,
    /// Automata whose initial location needs a schedule.
    pub active_init: Vec<u32>,
}

fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

fn num(e: &Expr, net: &Network) -> Num {
    match fold(e, net) {
        Some(Value::Int(i)) => Num::Const(i as f64),
        Some(Value::Double(d)) => Num::Const(d),
        None => Num::Expr(e.clone()),
    }
}

fn atoms(cs: &[ClockConstraint], net: &Network) -> Box<[Atom]> {
    cs.iter()
        .map(|c| Atom {
            lhs: c.lhs.map(|x| x.0),
            rhs: c.rhs.map(|x| x.0),
            strict: c.strict,
            bound: num(&c.bound, net),
        })
        .collect()
}

/// Every variable an expression reads.
fn vars_of(e: &Expr, out: &mut Vec<u32>) {
    e.any_node(&mut |n| {
        match n {
            Expr::Var(v) | Expr::Elem(v, _) => out.push(v.0),
            _ => {}
        }
        false
    });
}

/// `e` with its constant parts folded: a closed subexpression becomes its
/// value, and `true`/`false` operands of `&&`, `||` and `!` are simplified
/// away. The result evaluates as `e` does in every store where `e`
/// evaluates without error.
fn simplify(e: &Expr, net: &Network) -> Expr {
    // Bottom-up: the operands first, so that folding a node only ever
    // evaluates literals and the first variable it meets.
    let e = match e {
        Expr::Binary(BinOp::And, l, r) => match (simplify(l, net), simplify(r, net)) {
            (Expr::Bool(false), _) => Expr::Bool(false),
            (Expr::Bool(true), x) | (x, Expr::Bool(true)) => x,
            (a, b) => a.and(b),
        },
        Expr::Binary(BinOp::Or, l, r) => match (simplify(l, net), simplify(r, net)) {
            (Expr::Bool(true), _) => Expr::Bool(true),
            (Expr::Bool(false), x) | (x, Expr::Bool(false)) => x,
            (a, b) => a.or(b),
        },
        Expr::Unary(op, x) => Expr::Unary(*op, Box::new(simplify(x, net))),
        Expr::Binary(op, l, r) => Expr::binary(*op, simplify(l, net), simplify(r, net)),
        Expr::Elem(a, i) => Expr::Elem(*a, Box::new(simplify(i, net))),
        other => other.clone(),
    };
    match fold(&e, net) {
        Some(Value::Int(i)) if is_boolean(&e) => Expr::Bool(i != 0),
        Some(Value::Int(i)) => Expr::Int(i),
        Some(Value::Double(d)) => Expr::Double(d),
        None => e,
    }
}

/// Whether `e` is boolean by its form (the evaluator represents booleans
/// as ints, so a folded boolean is written back as `true`/`false`).
fn is_boolean(e: &Expr) -> bool {
    match e {
        Expr::Bool(_) | Expr::Unary(UnOp::Not, _) => true,
        Expr::Binary(op, ..) => op.is_comparison() || matches!(op, BinOp::And | BinOp::Or),
        _ => false,
    }
}

/// A data guard after [`simplify`]: `None` when always true, and whether
/// it is always false.
fn data_guard(data: Option<Expr>, net: &Network) -> (Option<Expr>, bool) {
    match data.map(|d| simplify(&d, net)) {
        None | Some(Expr::Bool(true)) => (None, false),
        Some(Expr::Bool(false)) => (None, true),
        Some(d) => (Some(d), false),
    }
}

/// `Err` with the validation errors if `net` is not valid, saying it
/// cannot be `purpose` (simulated, model-checked).
pub(crate) fn require_valid(net: &Network, purpose: &str) -> Result<(), Diagnostics> {
    let v = net.validate();
    if v.has_errors() {
        let mut out = Diagnostics::from(
            Diagnostic::error(
                Code::NotSimulable,
                format!("the network is not valid, so it cannot be {purpose}"),
            )
            .with_help("fix the errors below (from `Network::validate`)"),
        );
        out.extend(v.into_iter().filter(Diagnostic::is_error));
        return Err(out);
    }
    Ok(())
}

/// The store keys an edge's updates write (variables, then clocks after
/// `nvars`), sorted and deduplicated.
fn edge_writes(updates: &[Update], nvars: usize) -> Box<[u32]> {
    let mut writes: Vec<u32> = updates
        .iter()
        .map(|u| match u {
            Update::Assign { target, .. } => match target {
                LValue::Var(v) | LValue::Elem(v, _) => v.0,
            },
            Update::Reset { clock, .. } => to_u32(nvars) + clock.0,
        })
        .collect();
    writes.sort_unstable();
    writes.dedup();
    writes.into_boxed_slice()
}

/// The tables of a [`SimNetwork`] while [`SimNetwork::compile`] fills them,
/// one automaton after the other.
struct Compiler<'n> {
    net: &'n Network,
    layout: Layout,
    nvars: usize,
    errors: Diagnostics,
    auts: Vec<AutInfo>,
    locs: Vec<Loc>,
    bps: Vec<Bp>,
    edges: Vec<EdgeM>,
    own: Vec<u32>,
    recv: Vec<Vec<Receiver>>,
    deps: Vec<Vec<u32>>,
    active_init: Vec<u32>,
    /// The automaton owning each clock (`None`: shared).
    clock_owner: Vec<Option<u32>>,
    /// Scratch: the store keys one location reads.
    keys: Vec<u32>,
}

/// The automaton being compiled and where its items start in the global
/// numbering.
struct AutCtx<'n> {
    a: &'n Automaton,
    aid: u32,
    loc_base: u32,
    bp_base: u32,
    edge_base: u32,
    adj: Adjacency,
}

impl AutCtx<'_> {
    /// The global target of a node of the automaton.
    fn target_of(&self, n: Node) -> Target {
        match n {
            Node::Location(l) => Target::Loc(self.loc_base + l.0),
            Node::Branchpoint(b) => Target::Bp(self.bp_base + b.0),
        }
    }
}

impl<'n> Compiler<'n> {
    /// Empty tables for `net`.
    fn new(net: &'n Network) -> Compiler<'n> {
        let layout = Layout::new(net);
        let nvars = net.vars().len();
        let nclocks = net.clocks().len();
        let recv = vec![Vec::new(); layout.channel_count()];
        Compiler {
            net,
            layout,
            nvars,
            errors: Diagnostics::new(),
            auts: Vec::with_capacity(net.automata().len()),
            locs: Vec::new(),
            bps: Vec::new(),
            edges: Vec::new(),
            own: Vec::new(),
            recv,
            deps: vec![Vec::new(); nvars + nclocks],
            active_init: Vec::new(),
            clock_owner: net.clocks().iter().map(|c| c.owner.map(|o| o.0)).collect(),
            keys: Vec::new(),
        }
    }

    /// Reports that automaton `a` cannot be simulated.
    fn bad(&mut self, a: &Automaton, msg: String) {
        self.errors.push(
            Diagnostic::error(Code::NotSimulable, msg)
                .at(ModelPath::root().field(format!("automaton `{}`", a.name())))
                .with_help("run `Network::validate` for the full list of problems"),
        );
    }

    /// Compiles automaton `a`, number `aid`: its edges, branchpoints,
    /// locations and receivers, then its initial location.
    fn automaton(&mut self, aid: u32, a: &'n Automaton) {
        let ctx = AutCtx {
            a,
            aid,
            loc_base: to_u32(self.locs.len()),
            bp_base: to_u32(self.bps.len()),
            edge_base: to_u32(self.edges.len()),
            adj: a.adjacency(),
        };
        for (ei, e) in a.edges().iter().enumerate() {
            let em = self.edge(&ctx, ei, e);
            self.edges.push(em);
        }
        for bi in 0..a.branchpoints().len() {
            self.branchpoint(&ctx, bi);
        }
        for (li, l) in a.locations().iter().enumerate() {
            self.location(&ctx, li, l);
        }
        // Receivers, per flat channel and location, in automaton order.
        for li in 0..a.locations().len() {
            self.location_receivers(&ctx, li);
        }
        let initial = match a.initial() {
            Some(l) if l.index() < a.locations().len() => ctx.loc_base + l.0,
            _ => {
                self.bad(
                    a,
                    "the automaton has no (valid) initial location".to_owned(),
                );
                ctx.loc_base
            }
        };
        if self.locs.get(initial as usize).is_some_and(|l| !l.idle) {
            self.active_init.push(aid);
        }
        self.auts.push(AutInfo {
            loc_base: ctx.loc_base,
            initial,
        });
    }

    /// Compiles edge `ei` of the automaton: its guard split into a simplified
    /// data guard and clock atoms, its synchronisation resolved, its writes.
    fn edge(&mut self, ctx: &AutCtx<'n>, ei: usize, e: &Edge) -> EdgeM {
        let net = self.net;
        let (data, atoms_) = match &e.guard {
            None => (None, Box::default()),
            Some(g) => match split_guard(g, net) {
                Ok(p) => (p.data, atoms(&p.clocks, net)),
                Err(err) => {
                    self.bad(
                        ctx.a,
                        format!("edge {ei} has a guard that cannot be simulated: {err}"),
                    );
                    (None, Box::default())
                }
            },
        };
        let (send, recv_index) = match &e.sync {
            None => (None, None),
            Some(s) => self.sync(ctx.a, ei, s),
        };
        let writes = edge_writes(&e.updates, self.nvars);
        let (data, never) = data_guard(data, net);
        let tests = data.as_ref().and_then(|d| int_tests(d, &self.layout));
        let literal = literal_updates(&e.updates, &self.layout);
        EdgeM {
            aut: ctx.aid,
            local: EdgeId::from_index(ei),
            target: ctx.target_of(e.target),
            never,
            tests,
            literal,
            data,
            atoms: atoms_,
            send,
            recv_index,
            updates: e.updates.clone().into_boxed_slice(),
            writes,
        }
    }

    /// The flat index of the channel `s` synchronises on when it is known
    /// without a store: no index, or one that folds to a constant.
    fn fixed_channel(&self, s: &Sync) -> Option<usize> {
        match &s.index {
            None => self.layout.channel_index(s.channel, 0),
            Some(ix) => match fold(ix, self.net) {
                Some(Value::Int(i)) => self.layout.channel_index(s.channel, i),
                _ => None,
            },
        }
    }

    /// The send channel and the computed receive index of synchronisation `s`
    /// on edge `ei` of `a`; an invalid channel is reported.
    fn sync(&mut self, a: &Automaton, ei: usize, s: &Sync) -> (Option<SendChan>, Option<Expr>) {
        let decl = self.net.channel_decl(s.channel);
        let base = self.layout.channel_index(s.channel, 0);
        let len = decl.map_or(0, |d| to_u32(d.count()));
        match (s.dir, self.fixed_channel(s), base) {
            (SyncDir::Send, Some(k), _) => (Some(SendChan::Fixed(to_u32(k))), None),
            (SyncDir::Send, None, Some(b)) if s.index.is_some() => {
                let send = SendChan::Dynamic {
                    base: to_u32(b),
                    len,
                    index: s.index.clone().unwrap_or(Expr::Int(0)),
                };
                (Some(send), None)
            }
            (SyncDir::Recv, None, Some(_)) if s.index.is_some() => (None, s.index.clone()),
            (SyncDir::Recv, Some(_), _) => (None, None),
            _ => {
                self.bad(a, format!("edge {ei} synchronises on an invalid channel"));
                (None, None)
            }
        }
    }

    /// Compiles branchpoint `bi`: its edges with a positive weight, with
    /// cumulative weights.
    fn branchpoint(&mut self, ctx: &AutCtx<'n>, bi: usize) {
        let a = ctx.a;
        let mut acc = 0u64;
        let list: Box<[(u32, u64)]> = ctx
            .adj
            .from_branchpoint(plp_core::ir::BranchpointId::from_index(bi))
            .iter()
            .filter_map(|e| {
                let w = a.edges().get(e.index())?.weight.unwrap_or(0);
                if w == 0 {
                    return None;
                }
                acc = acc.saturating_add(w);
                Some((ctx.edge_base + e.0, acc))
            })
            .collect();
        if list.is_empty() {
            self.bad(
                a,
                format!("branchpoint _bp{bi} has no edge with a positive weight"),
            );
        }
        self.bps.push(Bp {
            edges: list,
            total: acc,
        });
    }

    /// Compiles location `li`: its invariant atoms and own moves, and lists
    /// it as a reader of every variable and shared clock its enabling window
    /// reads.
    fn location(&mut self, ctx: &AutCtx<'n>, li: usize, l: &Location) {
        let gl = ctx.loc_base + to_u32(li);
        let inv = match &l.invariant {
            None => Box::default(),
            Some(i) => match invariant_bounds(i, self.net) {
                Ok(b) => atoms(&b, self.net),
                Err(err) => {
                    self.bad(
                        ctx.a,
                        format!(
                            "location `{}` has an invariant that cannot be simulated: {err}",
                            l.name()
                        ),
                    );
                    Box::default()
                }
            },
        };
        let start = to_u32(self.own.len());
        let mut keys = std::mem::take(&mut self.keys);
        keys.clear();
        self.atom_reads(ctx.aid, &inv, &mut keys);
        self.own_moves(ctx, li, &mut keys);
        let end = to_u32(self.own.len());
        keys.sort_unstable();
        keys.dedup();
        for &k in &keys {
            if let Some(d) = self.deps.get_mut(k as usize) {
                d.push(gl);
            }
        }
        self.keys = keys;
        let idle = l.kind == LocationKind::Normal && inv.is_empty() && start == end;
        self.locs.push(Loc {
            aut: ctx.aid,
            kind: l.kind,
            inv,
            rate: l.rate.map_or(1.0, |r| r.value()),
            own: (start, end),
            idle,
        });
    }

    /// Adds to `keys` what clock atoms of automaton `aid` read: the clocks it
    /// does not own, and the variables of non-constant bounds.
    fn atom_reads(&self, aid: u32, atoms: &[Atom], keys: &mut Vec<u32>) {
        for at in atoms {
            for c in [at.lhs, at.rhs].into_iter().flatten() {
                if self.clock_owner.get(c as usize).copied().flatten() != Some(aid) {
                    keys.push(to_u32(self.nvars) + c);
                }
            }
            if let Num::Expr(e) = &at.bound {
                vars_of(e, keys);
            }
        }
    }

    /// Appends the own moves of location `li` (edges that neither receive nor
    /// are never enabled) to `own`, adding what their guards and computed
    /// send indices read to `keys`.
    fn own_moves(&mut self, ctx: &AutCtx<'n>, li: usize, keys: &mut Vec<u32>) {
        let a = ctx.a;
        for e in ctx
            .adj
            .from_location(plp_core::ir::LocationId::from_index(li))
        {
            let ge = ctx.edge_base + e.0;
            let Some(em) = self.edges.get(ge as usize) else {
                continue;
            };
            let is_recv = a
                .edges()
                .get(e.index())
                .and_then(|x| x.sync.as_ref())
                .is_some_and(|s| s.dir == SyncDir::Recv);
            if is_recv || em.never {
                continue;
            }
            self.own.push(ge);
            if let Some(d) = &em.data {
                vars_of(d, keys);
            }
            self.atom_reads(ctx.aid, &em.atoms, keys);
            if let Some(SendChan::Dynamic { index, .. }) = &em.send {
                vars_of(index, keys);
            }
        }
    }

    /// Lists location `li` as a receiver of each flat channel it can receive
    /// on, with its receiving edges for that channel.
    fn location_receivers(&mut self, ctx: &AutCtx<'n>, li: usize) {
        let gl = ctx.loc_base + to_u32(li);
        let by_chan = self.receiving_edges(ctx, li);
        for group in by_chan.chunk_by(|x, y| x.0 == y.0) {
            let (flat, elem, _) = group[0];
            let list: Box<[u32]> = group.iter().map(|x| x.2).collect();
            if let Some(r) = self.recv.get_mut(flat as usize) {
                r.push(Receiver {
                    aut: ctx.aid,
                    loc: gl,
                    elem,
                    edges: list,
                });
            }
        }
    }

    /// The receiving edges of location `li` that can be enabled, as sorted
    /// `(flat channel, element, edge)`: an edge with a computed index once
    /// per element of its channel array.
    fn receiving_edges(&self, ctx: &AutCtx<'n>, li: usize) -> Vec<(u32, u32, u32)> {
        let a = ctx.a;
        let mut by_chan: Vec<(u32, u32, u32)> = Vec::new();
        for e in ctx
            .adj
            .from_location(plp_core::ir::LocationId::from_index(li))
        {
            let Some(s) = a.edges().get(e.index()).and_then(|x| x.sync.as_ref()) else {
                continue;
            };
            if s.dir != SyncDir::Recv {
                continue;
            }
            let ge = ctx.edge_base + e.0;
            if self.edges.get(ge as usize).is_some_and(|x| x.never) {
                continue;
            }
            let count = self.net.channel_decl(s.channel).map_or(1, |d| d.count());
            let Some(base) = self.layout.channel_index(s.channel, 0) else {
                continue;
            };
            let dynamic = self
                .edges
                .get(ge as usize)
                .is_some_and(|x| x.recv_index.is_some());
            if dynamic {
                for i in 0..count {
                    by_chan.push((to_u32(base + i), to_u32(i), ge));
                }
            } else if let Some(k) = self.fixed_channel(s) {
                by_chan.push((to_u32(k), to_u32(k - base), ge));
            }
        }
        by_chan.sort_unstable();
        by_chan
    }

    /// The compiled network, or every problem found.
    fn finish(self) -> Result<SimNetwork, Diagnostics> {
        if self.errors.has_errors() {
            return Err(self.errors);
        }
        let store = self.layout.initial_store(self.net);
        Ok(SimNetwork {
            nvars: self.nvars,
            nclocks: self.net.clocks().len(),
            auts: self.auts,
            locs: self.locs,
            bps: self.bps,
            edges: self.edges,
            own: self.own,
            recv: self.recv,
            deps: self.deps,
            init_ints: store.ints,
            init_doubles: store.doubles,
            active_init: self.active_init,
            layout: self.layout,
        })
    }
}

impl SimNetwork {
    /// Compiles a network; the network should be valid ([`Network::validate`]).
    pub(crate) fn compile(net: &Network) -> Result<SimNetwork, Diagnostics> {
        let mut compiler = Compiler::new(net);
        for (ai, a) in net.automata().iter().enumerate() {
            compiler.automaton(to_u32(ai), a);
        }
        compiler.finish()
    }

    /// The automaton index and local location id of a global location.
    pub(crate) fn local_loc(&self, gl: u32) -> (u32, u32) {
        let aut = self.locs.get(gl as usize).map_or(0, |l| l.aut);
        let base = self.auts.get(aut as usize).map_or(0, |a| a.loc_base);
        (aut, gl - base)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_parts_of_data_guards_are_folded() {
        let mut net = Network::new();
        let v = net.add_bool("v", false);
        let k = net.add_const("k", 2);
        let always = Expr::bool(true).equals(Expr::bool(true));
        let never = Expr::binary(BinOp::Ne, Expr::bool(true), Expr::bool(true));
        // `true == true && v` is `v`.
        assert_eq!(
            data_guard(Some(always.clone().and(Expr::var(v))), &net),
            (Some(Expr::var(v)), false)
        );
        assert_eq!(data_guard(Some(always.clone()), &net), (None, false));
        assert_eq!(data_guard(Some(never.clone()), &net), (None, true));
        assert_eq!(
            data_guard(Some(never.clone().and(Expr::var(v))), &net),
            (None, true)
        );
        assert_eq!(
            data_guard(Some(never.clone().or(Expr::var(v))), &net),
            (Some(Expr::var(v)), false)
        );
        assert_eq!(
            data_guard(Some(Expr::Unary(UnOp::Not, Box::new(never))), &net),
            (None, false)
        );
        // Arithmetic on constants folds to a number inside a comparison.
        let cmp = Expr::var(v).equals(Expr::constant(k) * Expr::int(0));
        assert_eq!(
            data_guard(Some(cmp), &net),
            (Some(Expr::var(v).equals(Expr::int(0))), false)
        );
        assert_eq!(data_guard(None, &net), (None, false));
    }

    #[test]
    fn simple_guards_become_int_tests_that_agree_with_the_evaluator() {
        use plp_core::ir::eval::{NoRandom, Store, eval};
        let mut net = Network::new();
        let b = net.add_bool("b", false);
        let x = net.add_int("x", 0, 5, 0);
        let d = net.add_double("d", 0.0);
        let layout = Layout::new(&net);
        let guards = [
            Expr::var(x).equals(Expr::int(2)),
            Expr::binary(BinOp::Lt, Expr::int(3), Expr::var(x)).and(Expr::var(b)),
            Expr::Unary(UnOp::Not, Box::new(Expr::var(b))),
            Expr::binary(BinOp::Ne, Expr::var(b), Expr::bool(true)),
            Expr::binary(BinOp::Ge, Expr::var(x), Expr::int(4))
                .and(Expr::var(x).equals(Expr::int(5))),
        ];
        for g in &guards {
            let tests = int_tests(g, &layout).expect("a conjunction of int tests");
            for xv in 0..=5 {
                for bv in 0..=1 {
                    let Store { mut ints, doubles } = layout.initial_store(&net);
                    let xs = layout.slot(x).expect("slot").offset as usize;
                    let bs = layout.slot(b).expect("slot").offset as usize;
                    ints[xs] = xv;
                    ints[bs] = bv;
                    let env = layout.env(&ints, &doubles);
                    let want = eval(g, &env, &mut NoRandom).expect("evaluates").as_bool();
                    let got = tests.iter().all(|t| t.holds(&ints));
                    assert_eq!(got, want, "{g:?} at x = {xv}, b = {bv}");
                }
            }
        }
        // Anything else stays with the evaluator.
        assert!(int_tests(&Expr::var(x).equals(Expr::var(x)), &layout).is_none());
        assert!(int_tests(&Expr::var(d).equals(Expr::int(0)), &layout).is_none());
        assert!(int_tests(&Expr::var(b).or(Expr::var(b)), &layout).is_none());
    }

    #[test]
    fn literal_updates_are_precompiled_only_when_in_range() {
        let mut net = Network::new();
        let b = net.add_bool("b", false);
        let x = net.add_int("x", 0, 5, 0);
        let t = net.add_clock("t");
        let layout = Layout::new(&net);
        let at = |v| layout.slot(v).expect("slot").offset;
        let ups = [
            Update::assign(x, Expr::int(3)),
            Update::assign(b, Expr::bool(true)),
            Update::reset(t),
        ];
        assert_eq!(
            literal_updates(&ups, &layout).as_deref(),
            Some(
                &[
                    LiteralUpdate::Store {
                        at: at(x),
                        value: 3
                    },
                    LiteralUpdate::Store {
                        at: at(b),
                        value: 1
                    },
                    LiteralUpdate::Reset {
                        clock: t.0,
                        value: 0.0
                    },
                ][..]
            )
        );
        // Out of range: the evaluator reports it.
        assert!(literal_updates(&[Update::assign(x, Expr::int(6))], &layout).is_none());
        // Not a literal.
        assert!(literal_updates(&[Update::assign(x, Expr::var(x))], &layout).is_none());
        assert_eq!(literal_updates(&[], &layout).as_deref(), Some(&[][..]));
    }
}
