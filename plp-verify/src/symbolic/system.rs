//! The network compiled for symbolic exploration: the simulator's flat
//! tables (`sim_network::SimNetwork`) plus what zones need.
//!
//! # Active clocks
//!
//! A clock belongs to its owning automaton (validation forbids other automata
//! to touch it). It is **live** in a location if some path from there reads
//! it (in a guard or an invariant) before resetting it — a backwards
//! fix-point over the automaton's locations and branchpoints:
//! `live(n) = reads(inv n) ∪ ⋃_{e: n → m} reads(guard e) ∪ (live(m) ∖ resets(e))`.
//! A state's zone holds exactly the live clocks of the automata's current
//! locations, plus the **always active** clocks (clocks without owner, and
//! clocks a query predicate reads). So a PLP's clock exists only while the
//! PLP runs, and states that differ only in dead clocks coincide.
//!
//! # Who can move
//!
//! A location is **quiet** when it is normal, has no invariant, every
//! outgoing edge receives on a channel, and no such channel has many
//! receivers; an automaton in a quiet location costs nothing until a sender
//! fires one of its channels (the sender then finds it through the
//! per-channel receiver list). All other automata are *interesting*: each
//! state carries the sorted set of its interesting automata, and only they
//! are asked for moves. Channels with more than [`BIG_CHANNEL`] receiving
//! locations (such as translation's `changed`) find their receivers by
//! scanning the interesting set instead, so their receiving locations are
//! made interesting.
//!
//! # Extrapolation constants
//!
//! For every clock, `L(x)` / `U(x)` are the largest constants it is compared
//! with from below / above in guards, invariants and query predicates. A
//! bound that is an expression over variables is bounded by interval
//! arithmetic over the variables' declared ranges. Diagonal constraints
//! `x - y ≺ c` make LU extrapolation unsound, so a network with one is
//! explored without extrapolation (termination then relies on the limits).
//!
//! # The symbolic fragment
//!
//! `double` variables are not symbolic: a network whose guards, invariants,
//! synchronisation indices or int updates read a `double` (translation's
//! exact-sampling runtime encoding does) is rejected with
//! [`Code::NotSymbolic`], suggesting the discretised encoding
//! (`RuntimeEncoding::Discretised`, `--discretise`). Updates that only write
//! a `double` never influence behaviour and are ignored.

use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};
use plp_core::ir::eval::{Value, fold};
use plp_core::ir::{
    Automaton, BinOp, ClockConstraint, Edge, Expr, Location, LocationKind, Network, Node, UnOp,
    Update, VarKind, invariant_bounds, split_guard,
};

use super::dbm::MAX_CONSTANT;
use crate::sim_network::{SimNetwork, require_valid};

/// Channels with more receiving locations than this find receivers by scanning the interesting set.
pub const BIG_CHANNEL: usize = 8;

/// A clock bound: a constant or an expression evaluated in the state.
#[derive(Debug, Clone, PartialEq)]
pub enum SNum {
    /// A constant.
    Const(i32),
    /// An int expression over variables.
    Expr(Expr),
}

/// An atomic clock constraint `lhs - rhs ≺ bound` over clock ids (`None`: the reference clock).
#[derive(Debug, Clone, PartialEq)]
pub struct SAtom {
    /// The positive clock.
    pub lhs: Option<u32>,
    /// The negative clock.
    pub rhs: Option<u32>,
    /// `<` rather than `≤`.
    pub strict: bool,
    /// The bound.
    pub bound: SNum,
}

/// Receive edges of one location on one flat channel: `(channel, element, edges)`.
pub type RecvEntry = (u32, u32, Box<[u32]>);

/// The compiled network.
#[derive(Debug)]
pub struct System<'n> {
    /// The network.
    pub net: &'n Network,
    /// The simulator's tables (global numbering of locations, edges, receivers).
    pub(crate) model: SimNetwork,
    /// Number of automata (the first entries of a discrete state).
    pub n_aut: usize,
    /// Number of int-store slots (the rest of a discrete state).
    pub n_ints: usize,
    /// Constant values, by `ConstId`.
    pub consts: Vec<i64>,
    /// Clock guards per global edge.
    pub edge_atoms: Vec<Box<[SAtom]>>,
    /// Invariant bounds per global location.
    pub inv_atoms: Vec<Box<[SAtom]>>,
    /// Per global location: whether its automaton must be asked for moves.
    pub interesting: Vec<bool>,
    /// Per global location: the live clocks (sorted).
    live: Vec<Box<[u32]>>,
    /// Per global location: receive edges by flat channel `(channel, element, edges)`.
    pub recv_at: Vec<Box<[RecvEntry]>>,
    /// Per flat channel: find receivers by scanning the interesting set.
    pub big_channel: Vec<bool>,
    /// Per automaton: the clocks it owns (sorted).
    pub owned: Vec<Box<[u32]>>,
    /// Per clock: always in the zone.
    pub always: Vec<bool>,
    /// Per clock: largest lower-bound constant (−1: none).
    pub lower: Vec<i32>,
    /// Per clock: largest upper-bound constant (−1: none).
    pub upper: Vec<i32>,
    /// Whether LU extrapolation is sound (no diagonal constraints).
    pub extrapolate: bool,
    /// Per global edge: updates that write a `double` (ignored).
    pub double_update: Vec<Box<[bool]>>,
}

fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// The interval an int expression can take given the variables' declared ranges.
pub fn interval(e: &Expr, net: &Network) -> Option<(i64, i64)> {
    let r = |e: &Expr| interval(e, net);
    Some(match e {
        Expr::Bool(b) => (i64::from(*b), i64::from(*b)),
        Expr::Int(i) => (*i, *i),
        Expr::Const(c) => {
            let v = net.const_decl(*c)?.value;
            (v, v)
        }
        Expr::Var(v) | Expr::Elem(v, _) => match &net.var_decl(*v)?.kind {
            VarKind::Bool { .. } | VarKind::BoolArray { .. } => (0, 1),
            VarKind::Int { lo, hi, .. } | VarKind::IntArray { lo, hi, .. } => (*lo, *hi),
            VarKind::Double { .. } => return None,
        },
        Expr::Unary(UnOp::Neg, x) => {
            let (a, b) = r(x)?;
            (b.checked_neg()?, a.checked_neg()?)
        }
        Expr::Binary(BinOp::Add, a, b) => {
            let (a, b) = (r(a)?, r(b)?);
            (a.0.checked_add(b.0)?, a.1.checked_add(b.1)?)
        }
        Expr::Binary(BinOp::Sub, a, b) => {
            let (a, b) = (r(a)?, r(b)?);
            (a.0.checked_sub(b.1)?, a.1.checked_sub(b.0)?)
        }
        Expr::Binary(BinOp::Mul, a, b) => {
            let (a, b) = (r(a)?, r(b)?);
            let c = [
                a.0.checked_mul(b.0)?,
                a.0.checked_mul(b.1)?,
                a.1.checked_mul(b.0)?,
                a.1.checked_mul(b.1)?,
            ];
            (*c.iter().min()?, *c.iter().max()?)
        }
        Expr::Cond(c) => {
            let (a, b) = (r(&c.1)?, r(&c.2)?);
            (a.0.min(b.0), a.1.max(b.1))
        }
        Expr::Binary(op, ..) if op.is_comparison() || matches!(op, BinOp::And | BinOp::Or) => {
            (0, 1)
        }
        Expr::Unary(UnOp::Not, _) => (0, 1),
        _ => return None,
    })
}

/// Whether an expression reads a `double` (a variable, a literal or a built-in).
pub fn reads_double(e: &Expr, net: &Network) -> bool {
    e.any_node(&mut |n| match n {
        Expr::Double(_) | Expr::Call(..) => true,
        Expr::Var(v) | Expr::Elem(v, _) => net
            .var_decl(*v)
            .is_some_and(|d| matches!(d.kind, VarKind::Double { .. })),
        _ => false,
    })
}

fn not_symbolic(what: String, path: ModelPath) -> Diagnostic {
    Diagnostic::error(Code::NotSymbolic, what)
        .at(path)
        .with_help("doubles are not symbolic: translate with `RuntimeEncoding::Discretised { windows }` (`--discretise`) so runtimes become integer clock windows")
}

/// The clock atoms and LU constants of a network, gathered in the Model's
/// global order, with every construct outside the symbolic fragment
/// reported.
struct Scan<'n> {
    net: &'n Network,
    errors: Diagnostics,
    lower: Vec<i32>,
    upper: Vec<i32>,
    extrapolate: bool,
    edge_atoms: Vec<Box<[SAtom]>>,
    inv_atoms: Vec<Box<[SAtom]>>,
    double_update: Vec<Box<[bool]>>,
}

impl<'n> Scan<'n> {
    /// Scans every automaton of `net`, then the query's clock constants
    /// `pred_clocks` and the variables' ranges; `Err` with every problem.
    fn run(net: &'n Network, pred_clocks: &[(u32, i32, i32)]) -> Result<Scan<'n>, Diagnostics> {
        let nclocks = net.clocks().len();
        let mut scan = Scan {
            net,
            errors: Diagnostics::new(),
            lower: vec![-1i32; nclocks],
            upper: vec![-1i32; nclocks],
            extrapolate: true,
            edge_atoms: Vec::new(),
            inv_atoms: Vec::new(),
            double_update: Vec::new(),
        };
        for a in net.automata() {
            let path = || ModelPath::root().field(format!("automaton `{}`", a.name()));
            for (ei, e) in a.edges().iter().enumerate() {
                scan.edge(e, &|| path().field(format!("edge {ei}")));
            }
            for l in a.locations() {
                scan.location(l, &|| path().field(format!("location `{}`", l.name())));
            }
        }
        scan.predicate_clocks(pred_clocks);
        scan.check_var_ranges();
        if scan.errors.has_errors() {
            return Err(scan.errors);
        }
        Ok(scan)
    }

    /// Scans an edge: its clock guard's atoms, and the doubles its data
    /// guard, channel index and updates read.
    fn edge(&mut self, e: &Edge, epath: &dyn Fn() -> ModelPath) {
        let net = self.net;
        let mut atoms = Vec::new();
        if let Some(g) = &e.guard
            && let Ok(parts) = split_guard(g, net)
        {
            if parts.data.as_ref().is_some_and(|d| reads_double(d, net)) {
                self.errors.push(not_symbolic(
                    format!("the guard `{}` reads a double", g.to_uppaal(net)),
                    epath(),
                ));
            }
            for c in &parts.clocks {
                if let Some(at) = self.atom(c, epath) {
                    atoms.push(at);
                }
            }
        }
        if let Some(ix) = e.sync.as_ref().and_then(|s| s.index.as_ref())
            && reads_double(ix, net)
        {
            self.errors.push(not_symbolic(
                "a channel index reads a double".to_owned(),
                epath(),
            ));
        }
        let dbl = self.double_updates(&e.updates, epath);
        self.edge_atoms.push(atoms.into_boxed_slice());
        self.double_update.push(dbl);
    }

    /// Which of `updates` write a `double` (ignored); an update that writes
    /// an int from a double is reported.
    fn double_updates(&mut self, updates: &[Update], epath: &dyn Fn() -> ModelPath) -> Box<[bool]> {
        let net = self.net;
        let mut dbl = Vec::with_capacity(updates.len());
        for u in updates {
            let (writes_double, value) = match u {
                Update::Assign { target, value } => (
                    net.var_decl(target.var())
                        .is_some_and(|d| matches!(d.kind, VarKind::Double { .. })),
                    value,
                ),
                Update::Reset { value, .. } => (false, value),
            };
            dbl.push(writes_double);
            if !writes_double && reads_double(value, net) {
                self.errors.push(not_symbolic(
                    format!(
                        "the update `{}` reads a double",
                        plp_core::ir::updates_to_uppaal(std::slice::from_ref(u), net)
                    ),
                    epath(),
                ));
            }
        }
        dbl.into_boxed_slice()
    }

    /// Scans a location: its invariant's atoms.
    fn location(&mut self, l: &Location, lpath: &dyn Fn() -> ModelPath) {
        let mut atoms = Vec::new();
        if let Some(i) = &l.invariant
            && let Ok(bs) = invariant_bounds(i, self.net)
        {
            for c in &bs {
                if let Some(at) = self.atom(c, lpath) {
                    atoms.push(at);
                }
            }
        }
        self.inv_atoms.push(atoms.into_boxed_slice());
    }

    /// The symbolic atom of clock constraint `c`, its constant recorded in
    /// the LU bounds; `None` (reported) if it is outside the fragment.
    fn atom(&mut self, c: &ClockConstraint, path: &dyn Fn() -> ModelPath) -> Option<SAtom> {
        let bound = self.bound(c, path)?;
        self.record_lu(c, &bound);
        Some(SAtom {
            lhs: c.lhs.map(|x| x.0),
            rhs: c.rhs.map(|x| x.0),
            strict: c.strict,
            bound,
        })
    }

    /// The bound of `c`, folded when constant; a bound reading a double or a
    /// constant beyond ±2^28 is reported.
    fn bound(&mut self, c: &ClockConstraint, path: &dyn Fn() -> ModelPath) -> Option<SNum> {
        let net = self.net;
        if reads_double(&c.bound, net) {
            self.errors.push(not_symbolic(
                format!(
                    "the clock constraint `{}` compares a clock with a double",
                    c.to_uppaal(net)
                ),
                path(),
            ));
            return None;
        }
        match fold(&c.bound, net) {
            Some(Value::Int(i)) if i.abs() < MAX_CONSTANT => Some(SNum::Const(i as i32)),
            Some(_) => {
                self.errors.push(not_symbolic(
                    format!(
                        "the clock constraint `{}` has a constant beyond ±2^28",
                        c.to_uppaal(net)
                    ),
                    path(),
                ));
                None
            }
            None => Some(SNum::Expr(c.bound.clone())),
        }
    }

    /// Raises the LU constants of `c`'s clock to `bound` (an expression by
    /// its interval); a diagonal constraint turns extrapolation off.
    fn record_lu(&mut self, c: &ClockConstraint, bound: &SNum) {
        let (lo, hi) = match bound {
            SNum::Const(v) => (i64::from(*v), i64::from(*v)),
            SNum::Expr(e) => {
                interval(e, self.net).unwrap_or((-(MAX_CONSTANT - 1), MAX_CONSTANT - 1))
            }
        };
        let clamp = |x: i64| x.clamp(-1, MAX_CONSTANT - 1) as i32;
        match (c.lhs, c.rhs) {
            (Some(x), None) => {
                let u = &mut self.upper[x.index()];
                *u = (*u).max(clamp(hi));
            }
            (None, Some(y)) => {
                let l = &mut self.lower[y.index()];
                *l = (*l).max(clamp(-lo));
            }
            (Some(_), Some(_)) => self.extrapolate = false,
            (None, None) => {}
        }
    }

    /// Raises the LU constants by the query's `(clock, lower, upper)`.
    fn predicate_clocks(&mut self, pred_clocks: &[(u32, i32, i32)]) {
        for &(c, l, u) in pred_clocks {
            if let Some(x) = self.lower.get_mut(c as usize) {
                *x = (*x).max(l);
            }
            if let Some(x) = self.upper.get_mut(c as usize) {
                *x = (*x).max(u);
            }
        }
    }

    /// Reports int variables whose range is beyond 32-bit integers.
    fn check_var_ranges(&mut self) {
        for d in self.net.vars() {
            if let VarKind::Int { lo, hi, .. } | VarKind::IntArray { lo, hi, .. } = d.kind
                && (lo < i64::from(i32::MIN) || hi > i64::from(i32::MAX))
            {
                self.errors.push(not_symbolic(
                    format!("variable `{}` has a range beyond 32-bit integers", d.name()),
                    ModelPath::root().field(format!("variable `{}`", d.name())),
                ));
            }
        }
    }
}

/// The receivers' tables: per global location its receive edges by flat
/// channel, per flat channel whether it is big, and per global location
/// whether it is interesting (not idle, or receiving on a big channel).
fn receiver_tables(model: &SimNetwork) -> (Vec<Box<[RecvEntry]>>, Vec<bool>, Vec<bool>) {
    let nlocs = model.locs.len();
    let nchan = model.recv.len();
    let mut big_channel = vec![false; nchan];
    let mut recv_lists: Vec<Vec<RecvEntry>> = vec![Vec::new(); nlocs];
    for (c, rs) in model.recv.iter().enumerate() {
        big_channel[c] = rs.len() > BIG_CHANNEL;
        for r in rs {
            if let Some(l) = recv_lists.get_mut(r.loc as usize) {
                l.push((to_u32(c), r.elem, r.edges.clone()));
            }
        }
    }
    let mut interesting: Vec<bool> = model.locs.iter().map(|l| !l.idle).collect();
    for (gl, l) in recv_lists.iter().enumerate() {
        if l.iter().any(|(c, _, _)| big_channel[*c as usize]) {
            interesting[gl] = true;
        }
    }
    let recv_at = recv_lists.into_iter().map(Vec::into_boxed_slice).collect();
    (recv_at, big_channel, interesting)
}

/// The live clocks of every global location, a backwards fix-point per
/// automaton; an automaton with more than 64 clocks keeps them all active
/// (marked in `always`).
fn live_clocks(
    net: &Network,
    model: &SimNetwork,
    owned: &[Box<[u32]>],
    scan: &Scan<'_>,
    always: &mut [bool],
) -> Vec<Box<[u32]>> {
    let mut live: Vec<Box<[u32]>> = vec![Box::default(); model.locs.len()];
    let mut edge_base = 0usize;
    for (ai, a) in net.automata().iter().enumerate() {
        let mine = &owned[ai];
        let loc_base = model.auts.get(ai).map_or(0, |x| x.loc_base as usize);
        if mine.len() > 64 {
            // Too many to track: all of them stay active.
            for &c in mine.iter() {
                always[c as usize] = true;
            }
        } else if !mine.is_empty() {
            let val = live_masks(a, mine, loc_base, edge_base, scan);
            for li in 0..a.locations().len() {
                let m = val[li];
                live[loc_base + li] = mine
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| m >> i & 1 == 1)
                    .map(|(_, c)| *c)
                    .collect();
            }
        }
        edge_base += a.edges().len();
    }
    live
}

/// The live clocks of automaton `a` (owning the at most 64 clocks `mine`)
/// as bit masks over `mine`, per node: locations first, then branchpoints.
fn live_masks(
    a: &Automaton,
    mine: &[u32],
    loc_base: usize,
    edge_base: usize,
    scan: &Scan<'_>,
) -> Vec<u64> {
    let nl = a.locations().len();
    let nb = a.branchpoints().len();
    let bit = |c: u32| mine.binary_search(&c).ok().map(|i| 1u64 << i);
    let mask_of_atoms = |atoms: &[SAtom]| {
        atoms
            .iter()
            .flat_map(|x| [x.lhs, x.rhs])
            .flatten()
            .filter_map(bit)
            .fold(0u64, |m, b| m | b)
    };
    // node index: locations 0..nl, branchpoints nl..nl+nb
    let mut val = vec![0u64; nl + nb];
    for (li, v) in val.iter_mut().take(nl).enumerate() {
        *v = scan
            .inv_atoms
            .get(loc_base + li)
            .map_or(0, |x| mask_of_atoms(x));
    }
    let node_ix = |n: Node| match n {
        Node::Location(l) => l.index(),
        Node::Branchpoint(b) => nl + b.index(),
    };
    let edges: Vec<(usize, usize, u64, u64)> = a
        .edges()
        .iter()
        .enumerate()
        .map(|(ei, e)| {
            let reads = scan
                .edge_atoms
                .get(edge_base + ei)
                .map_or(0, |x| mask_of_atoms(x));
            let resets = e
                .updates
                .iter()
                .filter_map(|u| match u {
                    Update::Reset { clock, .. } => bit(clock.0),
                    Update::Assign { .. } => None,
                })
                .fold(0u64, |m, b| m | b);
            (node_ix(e.source), node_ix(e.target), reads, resets)
        })
        .collect();
    propagate_live(&mut val, &edges);
    val
}

/// Propagates live-clock masks backwards along `edges` `(source, target,
/// reads, resets)` until nothing changes.
fn propagate_live(val: &mut [u64], edges: &[(usize, usize, u64, u64)]) {
    loop {
        let mut changed = false;
        for &(s, t, reads, resets) in edges {
            let (Some(&vt), Some(&vs)) = (val.get(t), val.get(s)) else {
                continue;
            };
            let add = reads | (vt & !resets);
            if vs | add != vs {
                val[s] = vs | add;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
}

impl<'n> System<'n> {
    /// Compiles a valid network, with the clocks `pred_clocks` read by the
    /// query (always active) and their constants `(clock, lower, upper)`.
    ///
    /// # Errors
    /// [`Code::NotSimulable`] for an invalid network, [`Code::NotSymbolic`]
    /// for one outside the symbolic fragment.
    pub fn compile(
        net: &'n Network,
        pred_clocks: &[(u32, i32, i32)],
    ) -> Result<System<'n>, Diagnostics> {
        require_valid(net, "model-checked")?;
        let scan = Scan::run(net, pred_clocks)?;
        let model = SimNetwork::compile(net)?;
        let n_aut = net.automata().len();
        let n_ints = model.layout.int_store_len();

        // Owned clocks and the always-active ones.
        let by_owner = net.clocks_by_owner();
        let owned: Vec<Box<[u32]>> = by_owner
            .iter()
            .map(|cs| cs.iter().map(|c| c.0).collect())
            .collect();
        let mut always: Vec<bool> = net.clocks().iter().map(|c| c.owner.is_none()).collect();
        for &(c, _, _) in pred_clocks {
            if let Some(a) = always.get_mut(c as usize) {
                *a = true;
            }
        }
        let (recv_at, big_channel, interesting) = receiver_tables(&model);
        let live = live_clocks(net, &model, &owned, &scan, &mut always);
        let consts = net.constants().iter().map(|c| c.value).collect();
        Ok(System {
            net,
            model,
            n_aut,
            n_ints,
            consts,
            edge_atoms: scan.edge_atoms,
            inv_atoms: scan.inv_atoms,
            interesting,
            live,
            recv_at,
            big_channel,
            owned,
            always,
            lower: scan.lower,
            upper: scan.upper,
            extrapolate: scan.extrapolate,
            double_update: scan.double_update,
        })
    }

    /// The live clocks of a global location.
    #[inline]
    pub fn live(&self, gl: u32) -> &[u32] {
        self.live.get(gl as usize).map_or(&[], |x| x)
    }

    /// The kind of a global location.
    #[inline]
    pub fn kind(&self, gl: u32) -> LocationKind {
        self.model
            .locs
            .get(gl as usize)
            .map_or(LocationKind::Normal, |l| l.kind)
    }

    /// The initial global location of an automaton.
    pub fn initial(&self, a: usize) -> u32 {
        self.model.auts.get(a).map_or(0, |x| x.initial)
    }

    /// `(automaton name, location name)` of a global location.
    pub fn loc_name(&self, gl: u32) -> (String, String) {
        let (a, l) = self.model.local_loc(gl);
        let aut = self.net.automata().get(a as usize);
        (
            aut.map_or_else(|| format!("automaton{a}"), |x| x.name().to_owned()),
            aut.and_then(|x| x.locations().get(l as usize))
                .map_or_else(|| format!("loc{l}"), |x| x.name().to_owned()),
        )
    }

    /// Bytes held by the tables, approximately.
    pub fn heap_bytes(&self) -> usize {
        self.model.locs.len() * 96 + self.model.edges.len() * 160 + self.n_aut * 64
    }
}
