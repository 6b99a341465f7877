//! Shared templates: finding automata that are identical up to the names of
//! the globals they use, and writing each such group as one parameterised
//! UPPAAL template.
//!
//! # The fingerprint
//!
//! An automaton is walked in document order (locations, branchpoints, initial
//! location, edges, every label expression in prefix form) and turned into a
//! token stream in which every **variable, clock and channel** it refers to is
//! replaced by a positional parameter, numbered by first occurrence. The
//! declared type of each parameter (`bool`, `int[lo,hi]`, array length,
//! `clock`, `broadcast chan[n]`) is part of the stream, because UPPAAL's
//! reference parameters must match their argument's type exactly; initial
//! values are not (they stay in the global declarations). Constants stay
//! global: they are part of the stream by identity. Location names, kinds and
//! (when comments are written) location origins are part of the stream too.
//!
//! Two automata with the same token stream and parameter types are the same
//! template applied to different arguments: the stream numbering makes the
//! argument lists a bijection, so no two globals of one automaton collapse into
//! one parameter of another.
//!
//! # Finding the groups
//!
//! The stream is never stored. Automata are grouped in parallel chunks, in
//! order, and the chunks' groups are merged in order:
//!
//! - an automaton whose number of locations, branchpoints and edges no other
//!   automaton has (a large control automaton, typically) is alone without
//!   being walked;
//! - else it is first compared with the last group of that shape, by walking
//!   it and that group's first member **in lockstep**: both number their
//!   globals by first occurrence, and the walk stops at the first field that
//!   differs (most automata are decided so, without a hash);
//! - else its stream is hashed on the fly (with its parameter types and
//!   constants) and it is compared, in lockstep again, with the groups of
//!   that fingerprint. A hash match is always **confirmed** by the
//!   comparison; memory stays at one fingerprint per group and one argument
//!   list per member of a shared group.
//!
//! The shared templates' parameter and template names are then derived in
//! parallel, and the templates named in order.
//!
//! # When a group is shared
//!
//! A group of at least two automata is written as one template (one member
//! alone gains nothing). A parameter position to which every member passes the
//! same global is not a parameter at all: the template names the global
//! directly. Parameter and template names are derived from what the members'
//! names have in common (`running_00001`, `running_00002` → `running`) and are
//! made distinct from every global name, every location name of the template
//! and each other.

use plp_core::hash::{HashMap, HashSet};
use rayon::prelude::*;
use std::hash::{Hash, Hasher};

use plp_core::ir::{
    Automaton, AutomatonId, Branchpoint, ChannelId, ClockId, ConstId, Edge, Expr, GlobalName,
    LValue, Location, Network, Renaming, Sync, Update, VarId, VarKind, is_valid_identifier,
};

/// A global that an automaton refers to and that can become a template
/// parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum GlobalRef {
    Var(VarId),
    Clock(ClockId),
    Chan(ChannelId),
}

impl GlobalRef {
    /// The global an instance refers to where its base refers to this one.
    fn renamed(self, renaming: &Renaming) -> GlobalRef {
        match (self, renaming.get(self.into())) {
            (GlobalRef::Var(_), GlobalName::Var(v)) => GlobalRef::Var(v),
            (GlobalRef::Clock(_), GlobalName::Clock(c)) => GlobalRef::Clock(c),
            (GlobalRef::Chan(_), GlobalName::Channel(c)) => GlobalRef::Chan(c),
            (r, _) => r,
        }
    }

    /// The reference to a variable, clock or channel (`None` for other globals).
    fn of(g: GlobalName) -> Option<GlobalRef> {
        match g {
            GlobalName::Var(v) => Some(GlobalRef::Var(v)),
            GlobalName::Clock(c) => Some(GlobalRef::Clock(c)),
            GlobalName::Channel(c) => Some(GlobalRef::Chan(c)),
            GlobalName::Const(_) | GlobalName::Automaton(_) => None,
        }
    }
}

impl From<GlobalRef> for GlobalName {
    fn from(r: GlobalRef) -> GlobalName {
        match r {
            GlobalRef::Var(v) => GlobalName::Var(v),
            GlobalRef::Clock(c) => GlobalName::Clock(c),
            GlobalRef::Chan(c) => GlobalName::Channel(c),
        }
    }
}

/// The type of a reference parameter, as UPPAAL must see it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum ParamType {
    Bool,
    Int(i64, i64),
    Double,
    BoolArray(usize),
    IntArray(i64, i64, usize),
    Clock,
    Chan(Option<u32>),
    /// A dangling id (never in a validated network); never shared.
    Unknown,
}

/// One token of the canonical stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Tok<'a> {
    Tag(u8),
    Int(i64),
    Bits(u64),
    Str(&'a str),
    Param(u32),
    Const(u32),
}

/// Per kind of token, a word mixed into its hash (any distinct constants).
const H_TAG: u64 = 0x9e37_79b9_7f4a_7c15;
const H_INT: u64 = 0xc2b2_ae3d_27d4_eb4f;
const H_BITS: u64 = 0x1656_67b1_9e37_79f9;
const H_STR: u64 = 0x27d4_eb2f_1656_67c5;
const H_PARAM: u64 = 0x85eb_ca77_c2b2_ae63;
const H_CONST: u64 = 0x94d0_49bb_1331_11eb;

impl Hash for Tok<'_> {
    /// One word per token (a string adds its bytes): equal tokens hash
    /// alike, and a collision only costs a comparison.
    #[inline]
    fn hash<H: Hasher>(&self, h: &mut H) {
        match *self {
            Tok::Tag(t) => h.write_u64(H_TAG ^ u64::from(t)),
            Tok::Int(v) => h.write_u64(H_INT ^ v.cast_unsigned()),
            Tok::Bits(v) => h.write_u64(H_BITS ^ v),
            Tok::Str(s) => {
                h.write_u64(H_STR ^ s.len() as u64);
                h.write(s.as_bytes());
            }
            Tok::Param(p) => h.write_u64(H_PARAM ^ u64::from(p)),
            Tok::Const(c) => h.write_u64(H_CONST ^ u64::from(c)),
        }
    }
}

// Tags of the stream (any distinct bytes).
const T_LOC: u8 = 1;
const T_INV: u8 = 2;
const T_RATE: u8 = 3;
const T_BP: u8 = 4;
const T_INIT: u8 = 5;
const T_EDGE: u8 = 6;
const T_GUARD: u8 = 7;
const T_SYNC: u8 = 8;
const T_UPD: u8 = 9;
const T_WEIGHT: u8 = 10;
const T_NONE: u8 = 11;
const T_ORIGIN: u8 = 12;
const T_NODE_L: u8 = 13;
const T_NODE_B: u8 = 14;
const E_BOOL: u8 = 20;
const E_INT: u8 = 21;
const E_DOUBLE: u8 = 22;
const E_ELEM: u8 = 23;
const E_UN: u8 = 24;
const E_BIN: u8 = 25;
const E_COND: u8 = 26;
const E_CALL: u8 = 27;
const E_VAR: u8 = 28;
const U_ASSIGN: u8 = 30;
const U_ASSIGN_ELEM: u8 = 31;
const U_RESET: u8 = 32;

/// The globals a walk meets, numbered by first occurrence.
#[derive(Default)]
struct Params {
    refs: Vec<GlobalRef>,
    /// Position of each reference in `refs`, kept once there are
    /// [`LINEAR_REFS`] of them.
    index: HashMap<GlobalRef, u32>,
}

/// Up to this many references, a reference's position is found by a scan.
const LINEAR_REFS: usize = 16;

impl Params {
    fn clear(&mut self) {
        self.refs.clear();
        self.index.clear();
    }

    /// The number of `r`: its position among the references met so far.
    #[inline]
    fn number(&mut self, r: GlobalRef) -> u32 {
        let next = u32::try_from(self.refs.len()).unwrap_or(u32::MAX);
        if self.refs.len() < LINEAR_REFS {
            // Few references (the usual case): a scan beats hashing.
            if let Some(i) = self.refs.iter().position(|x| *x == r) {
                return u32::try_from(i).unwrap_or(u32::MAX);
            }
            self.refs.push(r);
            if self.refs.len() == LINEAR_REFS {
                self.index = self
                    .refs
                    .iter()
                    .enumerate()
                    .map(|(i, g)| (*g, u32::try_from(i).unwrap_or(u32::MAX)))
                    .collect();
            }
            return next;
        }
        *self.index.entry(r).or_insert_with(|| {
            self.refs.push(r);
            next
        })
    }
}

/// The canonical form of one automaton: the hash of its stream (which is
/// never stored), its references and its constants.
struct Canon {
    /// The hash of the stream, token by token.
    hash: plp_core::hash::FxHasher,
    params: Params,
    consts: Vec<ConstId>,
}

impl Canon {
    fn of(a: &Automaton, with_origins: bool) -> Canon {
        let mut c = Canon::empty();
        c.fill(a, with_origins);
        c
    }

    fn empty() -> Canon {
        Canon {
            hash: plp_core::hash::FxHasher::default(),
            params: Params::default(),
            consts: Vec::new(),
        }
    }

    /// The references in stream order.
    fn refs(&self) -> &[GlobalRef] {
        &self.params.refs
    }

    /// Makes this the canonical form of `a`, reusing the buffers.
    fn fill(&mut self, a: &Automaton, with_origins: bool) {
        self.hash = plp_core::hash::FxHasher::default();
        self.params.clear();
        self.consts.clear();
        for l in a.locations() {
            self.location(l, with_origins);
        }
        for b in a.branchpoints() {
            self.branchpoint(b, with_origins);
        }
        self.push(Tok::Tag(T_INIT));
        match a.initial() {
            Some(l) => self.push(Tok::Int(i64::from(l.0))),
            None => self.push(Tok::Tag(T_NONE)),
        }
        for e in a.edges() {
            self.edge(e);
        }
    }

    /// Appends a token to the stream's hash.
    #[inline]
    fn push(&mut self, t: Tok<'_>) {
        t.hash(&mut self.hash);
    }

    fn param(&mut self, r: GlobalRef) -> Tok<'static> {
        Tok::Param(self.params.number(r))
    }

    fn constant(&mut self, c: ConstId) -> Tok<'static> {
        if !self.consts.contains(&c) {
            self.consts.push(c);
        }
        Tok::Const(c.0)
    }

    fn location(&mut self, l: &Location, with_origins: bool) {
        self.push(Tok::Tag(T_LOC));
        self.push(Tok::Str(l.name()));
        self.push(Tok::Int(l.kind as i64));
        match &l.invariant {
            Some(e) => {
                self.push(Tok::Tag(T_INV));
                self.expr(e);
            }
            None => self.push(Tok::Tag(T_NONE)),
        }
        match l.rate {
            Some(r) => {
                self.push(Tok::Tag(T_RATE));
                self.push(Tok::Bits(r.num));
                self.push(Tok::Bits(r.den));
            }
            None => self.push(Tok::Tag(T_NONE)),
        }
        if with_origins {
            self.origin(&l.origin.role, l.origin.element.as_deref());
        }
    }

    fn branchpoint(&mut self, b: &Branchpoint, with_origins: bool) {
        self.push(Tok::Tag(T_BP));
        if with_origins {
            self.origin(&b.origin.role, b.origin.element.as_deref());
        }
    }

    fn origin(&mut self, role: &str, element: Option<&str>) {
        self.push(Tok::Tag(T_ORIGIN));
        self.push(Tok::Str(role));
        match element {
            Some(e) => self.push(Tok::Str(e)),
            None => self.push(Tok::Tag(T_NONE)),
        }
    }

    fn node(&mut self, n: plp_core::ir::Node) {
        match n {
            plp_core::ir::Node::Location(l) => {
                self.push(Tok::Tag(T_NODE_L));
                self.push(Tok::Int(i64::from(l.0)));
            }
            plp_core::ir::Node::Branchpoint(b) => {
                self.push(Tok::Tag(T_NODE_B));
                self.push(Tok::Int(i64::from(b.0)));
            }
        }
    }

    fn edge(&mut self, e: &Edge) {
        self.push(Tok::Tag(T_EDGE));
        self.node(e.source);
        self.node(e.target);
        match &e.guard {
            Some(g) => {
                self.push(Tok::Tag(T_GUARD));
                self.expr(g);
            }
            None => self.push(Tok::Tag(T_NONE)),
        }
        match &e.sync {
            Some(s) => {
                self.push(Tok::Tag(T_SYNC));
                let p = self.param(GlobalRef::Chan(s.channel));
                self.push(p);
                self.push(Tok::Int(s.dir as i64));
                match &s.index {
                    Some(i) => self.expr(i),
                    None => self.push(Tok::Tag(T_NONE)),
                }
            }
            None => self.push(Tok::Tag(T_NONE)),
        }
        self.push(Tok::Tag(T_UPD));
        self.push(Tok::Int(i64::try_from(e.updates.len()).unwrap_or(i64::MAX)));
        for u in &e.updates {
            self.update(u);
        }
        match e.weight {
            Some(w) => {
                self.push(Tok::Tag(T_WEIGHT));
                self.push(Tok::Bits(w));
            }
            None => self.push(Tok::Tag(T_NONE)),
        }
    }

    fn update(&mut self, u: &Update) {
        match u {
            Update::Assign {
                target: LValue::Var(v),
                value,
            } => {
                self.push(Tok::Tag(U_ASSIGN));
                let p = self.param(GlobalRef::Var(*v));
                self.push(p);
                self.expr(value);
            }
            Update::Assign {
                target: LValue::Elem(v, i),
                value,
            } => {
                self.push(Tok::Tag(U_ASSIGN_ELEM));
                let p = self.param(GlobalRef::Var(*v));
                self.push(p);
                self.expr(i);
                self.expr(value);
            }
            Update::Reset { clock, value } => {
                self.push(Tok::Tag(U_RESET));
                let p = self.param(GlobalRef::Clock(*clock));
                self.push(p);
                self.expr(value);
            }
        }
    }

    fn expr(&mut self, e: &Expr) {
        match e {
            Expr::Bool(b) => {
                self.push(Tok::Tag(E_BOOL));
                self.push(Tok::Int(i64::from(*b)));
            }
            Expr::Int(v) => {
                self.push(Tok::Tag(E_INT));
                self.push(Tok::Int(*v));
            }
            Expr::Double(v) => {
                self.push(Tok::Tag(E_DOUBLE));
                self.push(Tok::Bits(v.to_bits()));
            }
            Expr::Const(c) => {
                let t = self.constant(*c);
                self.push(t);
            }
            Expr::Var(v) => {
                self.push(Tok::Tag(E_VAR));
                let p = self.param(GlobalRef::Var(*v));
                self.push(p);
            }
            Expr::Elem(v, i) => {
                self.push(Tok::Tag(E_ELEM));
                let p = self.param(GlobalRef::Var(*v));
                self.push(p);
                self.expr(i);
            }
            Expr::Clock(c) => {
                let p = self.param(GlobalRef::Clock(*c));
                self.push(p);
            }
            Expr::Unary(op, x) => {
                self.push(Tok::Tag(E_UN));
                self.push(Tok::Int(*op as i64));
                self.expr(x);
            }
            Expr::Binary(op, l, r) => {
                self.push(Tok::Tag(E_BIN));
                self.push(Tok::Int(*op as i64));
                self.expr(l);
                self.expr(r);
            }
            Expr::Cond(c) => {
                self.push(Tok::Tag(E_COND));
                self.expr(&c.0);
                self.expr(&c.1);
                self.expr(&c.2);
            }
            Expr::Call(f, args) => {
                self.push(Tok::Tag(E_CALL));
                self.push(Tok::Int(*f as i64));
                self.push(Tok::Int(i64::try_from(args.len()).unwrap_or(i64::MAX)));
                for a in args.iter() {
                    self.expr(a);
                }
            }
        }
    }

    fn types_into(&self, net: &Network, out: &mut Vec<ParamType>) {
        out.clear();
        out.extend(self.refs().iter().map(|r| param_type(net, *r)));
    }
}

/// Whether two automata have the same stream, decided by walking both at
/// once (nothing is hashed or stored; the walk stops at the first
/// difference). Each side numbers its globals as [`Canon`] does, so the
/// streams are equal exactly when every field the stream holds is equal and
/// every reference of one has the number of the other's at the same place.
#[derive(Default)]
struct Lockstep {
    with_origins: bool,
    /// The references of the first automaton, then of the second (complete
    /// when they are the same).
    x: Params,
    y: Params,
}

impl Lockstep {
    fn new(with_origins: bool) -> Lockstep {
        Lockstep {
            with_origins,
            ..Lockstep::default()
        }
    }

    /// Whether `a` and `b` have equal streams.
    fn same(&mut self, a: &Automaton, b: &Automaton) -> bool {
        self.x.clear();
        self.y.clear();
        Shape::of(a) == Shape::of(b)
            && a.locations()
                .iter()
                .zip(b.locations())
                .all(|(l, m)| self.location(l, m))
            && a.branchpoints()
                .iter()
                .zip(b.branchpoints())
                .all(|(p, q)| !self.with_origins || p.origin == q.origin)
            && a.initial() == b.initial()
            && a.edges()
                .iter()
                .zip(b.edges())
                .all(|(e, f)| self.edge(e, f))
    }

    /// Whether the references met so far have pairwise equal types.
    fn same_types(&self, net: &Network) -> bool {
        self.x.refs.len() == self.y.refs.len()
            && self
                .x
                .refs
                .iter()
                .zip(&self.y.refs)
                .all(|(r, s)| param_type(net, *r) == param_type(net, *s))
    }

    fn global(&mut self, r: GlobalRef, s: GlobalRef) -> bool {
        self.x.number(r) == self.y.number(s)
    }

    fn location(&mut self, l: &Location, m: &Location) -> bool {
        l.name() == m.name()
            && l.kind == m.kind
            && self.opt_expr(l.invariant.as_ref(), m.invariant.as_ref())
            && l.rate == m.rate
            && (!self.with_origins || l.origin == m.origin)
    }

    fn edge(&mut self, e: &Edge, f: &Edge) -> bool {
        e.source == f.source
            && e.target == f.target
            && self.opt_expr(e.guard.as_ref(), f.guard.as_ref())
            && match (&e.sync, &f.sync) {
                (Some(s), Some(t)) => {
                    self.global(GlobalRef::Chan(s.channel), GlobalRef::Chan(t.channel))
                        && s.dir == t.dir
                        && self.opt_expr(s.index.as_ref(), t.index.as_ref())
                }
                (None, None) => true,
                _ => false,
            }
            && e.updates.len() == f.updates.len()
            && e.updates
                .iter()
                .zip(&f.updates)
                .all(|(u, v)| self.update(u, v))
            && e.weight == f.weight
    }

    fn update(&mut self, u: &Update, v: &Update) -> bool {
        match (u, v) {
            (
                Update::Assign {
                    target: LValue::Var(a),
                    value: x,
                },
                Update::Assign {
                    target: LValue::Var(b),
                    value: y,
                },
            ) => self.global(GlobalRef::Var(*a), GlobalRef::Var(*b)) && self.expr(x, y),
            (
                Update::Assign {
                    target: LValue::Elem(a, i),
                    value: x,
                },
                Update::Assign {
                    target: LValue::Elem(b, j),
                    value: y,
                },
            ) => {
                self.global(GlobalRef::Var(*a), GlobalRef::Var(*b))
                    && self.expr(i, j)
                    && self.expr(x, y)
            }
            (Update::Reset { clock: a, value: x }, Update::Reset { clock: b, value: y }) => {
                self.global(GlobalRef::Clock(*a), GlobalRef::Clock(*b)) && self.expr(x, y)
            }
            _ => false,
        }
    }

    fn opt_expr(&mut self, e: Option<&Expr>, f: Option<&Expr>) -> bool {
        match (e, f) {
            (Some(e), Some(f)) => self.expr(e, f),
            (None, None) => true,
            _ => false,
        }
    }

    fn expr(&mut self, e: &Expr, f: &Expr) -> bool {
        e.same_up_to_globals(f, &mut |x, y| match (GlobalRef::of(x), GlobalRef::of(y)) {
            (Some(r), Some(s)) => self.global(r, s),
            _ => false,
        })
    }
}

fn param_type(net: &Network, r: GlobalRef) -> ParamType {
    match r {
        GlobalRef::Var(v) => match net.var_decl(v).map(|d| &d.kind) {
            Some(VarKind::Bool { .. }) => ParamType::Bool,
            Some(VarKind::Int { lo, hi, .. }) => ParamType::Int(*lo, *hi),
            Some(VarKind::Double { .. }) => ParamType::Double,
            Some(VarKind::BoolArray { init }) => ParamType::BoolArray(init.len()),
            Some(VarKind::IntArray { lo, hi, init }) => ParamType::IntArray(*lo, *hi, init.len()),
            None => ParamType::Unknown,
        },
        GlobalRef::Clock(c) => match net.clock_decl(c) {
            Some(_) => ParamType::Clock,
            None => ParamType::Unknown,
        },
        GlobalRef::Chan(c) => match net.channel_decl(c) {
            Some(d) => ParamType::Chan(d.len),
            None => ParamType::Unknown,
        },
    }
}

fn global_name(net: &Network, r: GlobalRef) -> Option<&str> {
    match r {
        GlobalRef::Var(v) => net.var_name(v),
        GlobalRef::Clock(c) => net.clock_name(c),
        GlobalRef::Chan(c) => net.channel_name(c),
    }
}

/// One `<template>` of the document.
#[derive(Debug, Clone)]
pub(crate) struct Template {
    /// The first member; its structure is the template's.
    pub rep: AutomatonId,
    /// The members, in automaton order (one for an unshared template).
    pub members: Vec<AutomatonId>,
    /// Shared only: the template's name, its parameters, and each member's arguments.
    pub shared: Option<SharedTemplate>,
}

/// The parameterised form of a template with several members.
#[derive(Debug, Clone)]
pub(crate) struct SharedTemplate {
    /// The template's name (distinct from every global and every other template).
    pub name: String,
    /// The representative's references, in stream order, with what each becomes.
    pub slots: Vec<Slot>,
    /// The representative's constants (they stay global).
    pub consts: Vec<ConstId>,
    /// Per member (same order as `members`), its argument for each slot that
    /// is a parameter, in slot order: `members.len()` rows of
    /// [`SharedTemplate::arity`] globals.
    pub args: Vec<GlobalRef>,
}

impl SharedTemplate {
    /// How many parameters the template has.
    pub fn arity(&self) -> usize {
        self.slots.iter().filter(|s| s.param.is_some()).count()
    }
}

/// What one reference of the representative becomes in a shared template.
#[derive(Debug, Clone)]
pub(crate) struct Slot {
    /// The representative's global.
    pub rep: GlobalRef,
    /// `Some(name)`: a reference parameter of that name; `None`: every member
    /// passes the same global, which the template names directly.
    pub param: Option<String>,
}

/// Groups the automata of `net` into templates (shared when `share` and the
/// group has several members). Templates come in the order of their first
/// member.
pub(crate) fn plan(net: &Network, share: bool, with_origins: bool) -> Vec<Template> {
    plan_with(net, share, with_origins, fingerprint)
}

/// The fingerprint of a canonical stream and its parameter types.
fn fingerprint(canon: &Canon, types: &[ParamType]) -> u64 {
    let mut h = plp_core::hash::FxHasher::default();
    h.write_u64(canon.hash.finish());
    types.hash(&mut h);
    canon.consts.hash(&mut h);
    h.finish()
}

/// [`plan`] with a given fingerprint function (tests use a colliding one).
fn plan_with(
    net: &Network,
    share: bool,
    with_origins: bool,
    hash_of: fn(&Canon, &[ParamType]) -> u64,
) -> Vec<Template> {
    let n = net.automata().len();
    let mut templates: Vec<Template> = Vec::with_capacity(n);
    if !share {
        for i in 0..n {
            let id = AutomatonId::from_index(i);
            templates.push(Template {
                rep: id,
                members: vec![id],
                shared: None,
            });
        }
        return templates;
    }

    let automata = net.automata();
    let shapes = shape_counts(automata);
    // The automata that instances share their tables with.
    let bases: HashSet<AutomatonId> = automata
        .par_iter()
        .filter_map(|a| net.base_of(a).map(|(b, _)| b))
        .collect();

    // Each chunk of automata is grouped on its own, in parallel; the chunks'
    // groups are then merged in order (a chunk's group is compared only with
    // the earlier groups of its fingerprint).
    let chunks: Vec<Vec<(Group, Option<u64>)>> = automata
        .par_chunks(GROUP_CHUNK)
        .enumerate()
        .map(|(k, chunk)| {
            let mut local = Grouping::new(net, with_origins);
            for (j, a) in chunk.iter().enumerate() {
                let id = AutomatonId::from_index(k * GROUP_CHUNK + j);
                if let Some((base, renaming)) = net.base_of(a) {
                    if with_origins && renaming.renames_elements() {
                        local.add_renaming_elements(id, a, base, renaming, hash_of);
                        continue;
                    }
                    if local.add_instance(id, base, renaming) {
                        continue;
                    }
                }
                let shape = Shape::of(a);
                let c = if shapes.get(&shape).is_some_and(|&n| n < 2) {
                    // No other automaton has as many locations, branchpoints
                    // and edges: no other stream can be equal.
                    local.push_group(Group::single(id), None)
                } else {
                    local.add(id, a, shape, hash_of)
                };
                if bases.contains(&id) {
                    local.group_of.insert(id, c);
                }
            }
            local.into_groups()
        })
        .collect();
    let mut all = Grouping::new(net, with_origins);
    for (g, print) in chunks.into_iter().flatten() {
        all.insert(g, print, None);
    }
    // The templates are drafted in parallel, then named in order.
    let drafts: Vec<Draft> = all
        .groups
        .into_par_iter()
        .filter_map(|g| Draft::of(net, g, with_origins))
        .collect();
    // Location names share UPPAAL's global namespace: a template name must
    // avoid all of them. Only names a template name could take matter.
    let location_clashes = LocationClashes::new(
        net,
        drafts
            .iter()
            .filter_map(|d| d.shared.as_ref())
            .map(|s| s.base.clone())
            .collect(),
    );
    let mut taken: HashSet<String> = HashSet::default();
    for Draft { members, shared } in drafts {
        let rep = members[0];
        let shared = shared.map(|s| {
            let name = unique(&s.base, |x| {
                net.lookup(x).is_some()
                    || taken.contains(x)
                    || s.local.contains(x)
                    || location_clashes.contains(x)
            });
            taken.insert(name.clone());
            SharedTemplate {
                name,
                slots: s.slots,
                consts: s.consts,
                args: s.args,
            }
        });
        templates.push(Template {
            rep,
            members,
            shared,
        });
    }
    // Names of unshared templates are automaton names, which are globals and
    // already avoided above.
    templates
}

/// A template before it is named.
struct Draft {
    members: Vec<AutomatonId>,
    /// Several members: all of the shared template but its name.
    shared: Option<SharedDraft>,
}

/// A shared template before it is named.
struct SharedDraft {
    /// What the template's name is derived from.
    base: String,
    /// The parameter names (the template's name must differ from them).
    local: HashSet<String>,
    slots: Vec<Slot>,
    consts: Vec<ConstId>,
    args: Vec<GlobalRef>,
}

impl Draft {
    /// The template of group `g` (`None` if its representative is missing).
    fn of(net: &Network, g: Group, with_origins: bool) -> Option<Draft> {
        let Group { members, refs } = g;
        if members.len() < 2 {
            return Some(Draft {
                members,
                shared: None,
            });
        }
        let rep_a = net.automata().get(members[0].index())?;
        let canon = Canon::of(rep_a, with_origins);
        let width = canon.refs().len();
        let rows = || refs.chunks_exact(width.max(1));
        // Per reference, whether every member passes the same global, and
        // else what its parameter's name is derived from; and the base of
        // the template's name: in parallel (a group can have many members).
        let (param_bases, base) = rayon::join(
            || -> Vec<Option<String>> {
                canon
                    .refs()
                    .par_iter()
                    .enumerate()
                    .map(|(k, r)| {
                        if rows().all(|row| row.get(k) == Some(r)) {
                            return None;
                        }
                        let names = rows()
                            .filter_map(|row| row.get(k))
                            .map(|g| global_name(net, *g).unwrap_or(""));
                        Some(common_name(names, fallback_param(*r)))
                    })
                    .collect()
            },
            || template_base(net, &members),
        );
        let loc_names: HashSet<&str> = rep_a.locations().iter().map(Location::name).collect();
        let mut local: HashSet<String> = HashSet::default();
        let mut slots = Vec::with_capacity(width);
        for (r, param_base) in canon.refs().iter().zip(param_bases) {
            let param = param_base.map(|b| {
                let name = unique(&b, |s| {
                    net.lookup(s).is_some() || loc_names.contains(s) || local.contains(s)
                });
                local.insert(name.clone());
                name
            });
            slots.push(Slot { rep: *r, param });
        }
        // Keep only the arguments of parameters.
        let mut args = Vec::with_capacity(members.len() * slots.len());
        for row in rows() {
            args.extend(
                row.iter()
                    .zip(&slots)
                    .filter(|(_, s)| s.param.is_some())
                    .map(|(g, _)| *g),
            );
        }
        Some(Draft {
            members,
            shared: Some(SharedDraft {
                base,
                local,
                slots,
                consts: canon.consts,
                args,
            }),
        })
    }
}

/// Automata are grouped in parallel chunks of this many.
const GROUP_CHUNK: usize = 2048;

/// How many locations, branchpoints and edges an automaton has: automata
/// with equal streams have equal shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
struct Shape(usize, usize, usize);

impl Shape {
    fn of(a: &Automaton) -> Shape {
        Shape(a.location_count(), a.branchpoint_count(), a.edge_count())
    }
}

/// How many automata have each shape (counted in parallel chunks).
fn shape_counts(automata: &[Automaton]) -> HashMap<Shape, usize> {
    automata
        .par_chunks(GROUP_CHUNK)
        .map(|chunk| {
            let mut counts: HashMap<Shape, usize> = HashMap::default();
            for a in chunk {
                *counts.entry(Shape::of(a)).or_default() += 1;
            }
            counts
        })
        .reduce(HashMap::default, |mut all, part| {
            for (s, n) in part {
                *all.entry(s).or_default() += n;
            }
            all
        })
}

/// Groups of automata with equal streams, being built in automaton order.
struct Grouping<'n> {
    net: &'n Network,
    groups: Vec<Group>,
    /// Per group, its fingerprint (`None`: never shared).
    prints: Vec<Option<u64>>,
    /// Fingerprint → the last group with it.
    by_hash: HashMap<u64, usize>,
    /// Per group, the previous group with its fingerprint ([`NO_GROUP`]:
    /// none).
    same_hash: Vec<usize>,
    /// Per shape, the last group of it with a fingerprint: an automaton is
    /// first compared with it, which decides most automata without a hash.
    last_of_shape: HashMap<Shape, usize>,
    /// The hash walk of the automaton being added, and its types (reused).
    canon: Canon,
    types: Vec<ParamType>,
    /// The comparison of two automata (reused).
    pair: Lockstep,
    /// The bases of instances added so far, with their groups.
    group_of: HashMap<AutomatonId, usize>,
    /// Per base and renaming of origin elements, the group of the first
    /// such instance added (see [`Grouping::add_renaming_elements`]).
    by_elements: HashMap<(AutomatonId, ElementRenaming<'n>), usize>,
}

/// The origin elements an instance's renaming changes ([`Renaming::elements`]).
type ElementRenaming<'n> = &'n [(Box<str>, Box<str>)];

/// No group (the end of a [`Grouping::same_hash`] chain).
const NO_GROUP: usize = usize::MAX;

impl<'n> Grouping<'n> {
    fn new(net: &'n Network, with_origins: bool) -> Grouping<'n> {
        Grouping {
            net,
            groups: Vec::new(),
            prints: Vec::new(),
            by_hash: HashMap::default(),
            same_hash: Vec::new(),
            last_of_shape: HashMap::default(),
            canon: Canon::empty(),
            types: Vec::new(),
            pair: Lockstep::new(with_origins),
            group_of: HashMap::default(),
            by_elements: HashMap::default(),
        }
    }

    /// Adds instance `id` (`a`) of `base` whose renaming also renames the
    /// elements of location origins, which the comments show: it reads as
    /// its base only without them. Instances of the same base with the same
    /// renaming of elements read alike (their globals aside) and join one
    /// group without a comparison; the first of them is added by its
    /// fingerprint, as [`Grouping::add`] adds an automaton. Their renamed
    /// tables are read through copies that are not kept
    /// ([`Automaton::standalone`]): a network of many such instances never
    /// holds all their tables. Returns the group.
    fn add_renaming_elements(
        &mut self,
        id: AutomatonId,
        a: &Automaton,
        base: AutomatonId,
        renaming: &'n Renaming,
        hash_of: fn(&Canon, &[ParamType]) -> u64,
    ) -> usize {
        let with_origins = self.pair.with_origins;
        self.canon.fill(&a.standalone(), with_origins);
        let key = (base, renaming.elements());
        if let Some(&c) = self.by_elements.get(&key)
            && self.prints[c].is_some()
        {
            let g = &mut self.groups[c];
            if g.members.len() == 1
                && let Some(first) = self.net.automaton(g.members[0])
            {
                // A group of one keeps no references: its representative's first.
                g.refs = Canon::of(&first.standalone(), with_origins).refs().to_vec();
            }
            g.refs.extend_from_slice(self.canon.refs());
            g.members.push(id);
            return c;
        }
        let print = self.fingerprint(hash_of);
        let c = self.insert(Group::single(id), print, None);
        self.by_elements.insert(key, c);
        c
    }

    /// Adds instance `id` of `base` to `base`'s group, if `base` was added
    /// here (in this chunk) to a group that can be shared: the instance's
    /// stream is its base's with the globals renamed, so its references are
    /// the base's renamed, and its tables are not read. Whether it was added.
    fn add_instance(&mut self, id: AutomatonId, base: AutomatonId, renaming: &Renaming) -> bool {
        let Some(&c) = self.group_of.get(&base) else {
            return false;
        };
        if self.prints[c].is_none() {
            return false;
        }
        let g = &mut self.groups[c];
        if g.members.len() == 1 {
            // A group of one keeps no references: its representative's first.
            let Some(rep) = self.net.automaton(g.members[0]) else {
                return false;
            };
            g.refs = Canon::of(rep, self.pair.with_origins).refs().to_vec();
        }
        let width = g.refs.len() / g.members.len();
        let Some(row) = g.members.iter().position(|m| *m == base) else {
            return false;
        };
        for k in row * width..(row + 1) * width {
            let r = g.refs[k].renamed(renaming);
            g.refs.push(r);
        }
        g.members.push(id);
        true
    }

    /// Adds automaton `id` (`a`, of shape `shape`; it follows every member
    /// so far). It is first compared with the last group of its shape; if
    /// it is not in that one, its stream is hashed and it is compared with
    /// the groups of its fingerprint. Returns its group.
    fn add(
        &mut self,
        id: AutomatonId,
        a: &Automaton,
        shape: Shape,
        hash_of: fn(&Canon, &[ParamType]) -> u64,
    ) -> usize {
        let last = self.last_of_shape.get(&shape).copied();
        if let Some(c) = last
            && self.is_in(a, c)
        {
            self.join(c, Group::single(id));
            return c;
        }
        self.canon.fill(a, self.pair.with_origins);
        let print = self.fingerprint(hash_of);
        let c = self.insert(Group::single(id), print, last);
        if print.is_some() {
            self.last_of_shape.insert(shape, c);
        }
        c
    }

    /// The fingerprint of the stream in `canon` with its parameters' types
    /// (kept in `types`); `None` when a type is unknown (never shared).
    fn fingerprint(&mut self, hash_of: fn(&Canon, &[ParamType]) -> u64) -> Option<u64> {
        self.canon.types_into(self.net, &mut self.types);
        (!self.types.contains(&ParamType::Unknown)).then(|| hash_of(&self.canon, &self.types))
    }

    /// Whether `a` has the stream and types of group `c`'s representative;
    /// if so, `pair` holds the references of both.
    fn is_in(&mut self, a: &Automaton, c: usize) -> bool {
        let automata = self.net.automata();
        let Some(rep) = automata.get(self.groups[c].members[0].index()) else {
            return false;
        };
        self.pair.same(a, rep) && self.pair.same_types(self.net)
    }

    /// Adds `g` (whose members follow every member so far): merged into the
    /// group with an equal stream if there is one, else a new group; returns
    /// the group's index. `tried`: a group already compared with it.
    fn insert(&mut self, g: Group, print: Option<u64>, tried: Option<usize>) -> usize {
        let automata = self.net.automata();
        if let Some(hash) = print
            && let Some(&last) = self.by_hash.get(&hash)
            && let Some(a) = automata.get(g.members[0].index())
        {
            let mut c = last;
            while c != NO_GROUP {
                // Confirm: never trust the hash alone.
                if Some(c) != tried && self.is_in(a, c) {
                    self.join(c, g);
                    return c;
                }
                c = self.same_hash[c];
            }
        }
        self.push_group(g, print)
    }

    /// Adds `g` as a new group; returns its index.
    fn push_group(&mut self, g: Group, print: Option<u64>) -> usize {
        let c = self.groups.len();
        let previous = match print {
            Some(hash) => self.by_hash.insert(hash, c).unwrap_or(NO_GROUP),
            None => NO_GROUP,
        };
        self.same_hash.push(previous);
        self.groups.push(g);
        self.prints.push(print);
        c
    }

    /// Merges `g` into group `c`, which [`Grouping::is_in`] has just
    /// confirmed (so `pair` holds the references of both representatives).
    fn join(&mut self, c: usize, g: Group) {
        let dst = &mut self.groups[c];
        // A group of one keeps no references: its representative's come first.
        if dst.members.len() == 1 {
            dst.refs.extend_from_slice(&self.pair.y.refs);
        }
        if g.members.len() == 1 {
            dst.refs.extend_from_slice(&self.pair.x.refs);
        } else {
            dst.refs.extend_from_slice(&g.refs);
        }
        dst.members.extend_from_slice(&g.members);
    }

    /// The groups with their fingerprints.
    fn into_groups(self) -> Vec<(Group, Option<u64>)> {
        self.groups.into_iter().zip(self.prints).collect()
    }
}

/// Automata whose canonical streams are equal: their ids and, once there are
/// two, per member the globals of its stream (one row of the same width per
/// member).
struct Group {
    members: Vec<AutomatonId>,
    refs: Vec<GlobalRef>,
}

impl Group {
    fn single(id: AutomatonId) -> Group {
        Group {
            members: vec![id],
            refs: Vec::new(),
        }
    }
}

/// The name a shared template's name is derived from.
fn template_base(net: &Network, members: &[AutomatonId]) -> String {
    let names = members
        .iter()
        .filter_map(|m| net.automaton(*m))
        .map(Automaton::name);
    common_name(names, "T".to_owned())
}

/// The location names (of any automaton) that a shared template's name could
/// take: its base name or the base name with a `_k` suffix.
struct LocationClashes<'n> {
    names: HashSet<&'n str>,
}

impl<'n> LocationClashes<'n> {
    /// The location names that the template names derived from `bases`
    /// could take (found over the automata in parallel).
    fn new(net: &'n Network, bases: HashSet<String>) -> LocationClashes<'n> {
        if bases.is_empty() {
            return LocationClashes {
                names: HashSet::default(),
            };
        }
        let mut first = [false; 256];
        for b in &bases {
            if let Some(&c) = b.as_bytes().first() {
                first[usize::from(c)] = true;
            }
        }
        let could_take = |n: &str| {
            n.as_bytes().first().is_some_and(|&c| first[usize::from(c)])
                && (bases.contains(n)
                    || n.rmatch_indices('_').any(|(i, _)| bases.contains(&n[..i])))
        };
        // An instance has its base's location names: the base is looked at.
        let names = net
            .automata()
            .par_iter()
            .filter(|a| net.base_of(a).is_none())
            .flat_map_iter(|a| a.location_names().filter(|n| could_take(n)))
            .collect();
        LocationClashes { names }
    }

    fn contains(&self, s: &str) -> bool {
        self.names.contains(s)
    }
}

fn fallback_param(r: GlobalRef) -> String {
    match r {
        GlobalRef::Var(_) => "v",
        GlobalRef::Clock(_) => "c",
        GlobalRef::Chan(_) => "ch",
    }
    .to_owned()
}

/// A readable name for what all `names` have in common: their common prefix
/// and suffix, trimmed of digits and underscores at the seam
/// (`running_00001`, `running_00002` → `running`; `P1_t`, `P2_t` → `P_t`).
pub(crate) fn common_name<'a>(names: impl Iterator<Item = &'a str>, fallback: String) -> String {
    let mut prefix: Option<&str> = None;
    let mut suffix: Option<&str> = None;
    for n in names {
        prefix = Some(match prefix {
            None => n,
            Some(p) => &p[..common_prefix_len(p, n)],
        });
        suffix = Some(match suffix {
            None => n,
            Some(s) => &s[s.len() - common_suffix_len(s, n)..],
        });
    }
    let (Some(p), Some(s)) = (prefix, suffix) else {
        return fallback;
    };
    if p.len() == s.len() && p == s {
        // All names equal (cannot happen for distinct globals): keep it.
        return sanitize(p, fallback);
    }
    let p = p.trim_end_matches(|c: char| c.is_ascii_digit() || c == '_');
    let s = s.trim_start_matches(|c: char| c.is_ascii_digit() || c == '_');
    let joined = match (p.is_empty(), s.is_empty()) {
        (true, true) => String::new(),
        (false, true) => p.to_owned(),
        (true, false) => s.to_owned(),
        (false, false) => format!("{p}_{s}"),
    };
    sanitize(&joined, fallback)
}

fn sanitize(s: &str, fallback: String) -> String {
    let cleaned: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if cleaned.is_empty() {
        return fallback;
    }
    if cleaned.starts_with(|c: char| c.is_ascii_digit()) {
        return format!("_{cleaned}");
    }
    cleaned
}

/// The length of the longest common prefix of `a` and `b` that ends on a
/// character boundary (compared byte by byte: equal leading bytes of two
/// different characters are backed off).
fn common_prefix_len(a: &str, b: &str) -> usize {
    let mut n = a
        .bytes()
        .zip(b.bytes())
        .position(|(x, y)| x != y)
        .unwrap_or(a.len().min(b.len()));
    while !a.is_char_boundary(n) {
        n -= 1;
    }
    n
}

/// The length of the longest common suffix of `a` and `b` that starts on a
/// character boundary.
fn common_suffix_len(a: &str, b: &str) -> usize {
    let mut n = a
        .bytes()
        .rev()
        .zip(b.bytes().rev())
        .position(|(x, y)| x != y)
        .unwrap_or(a.len().min(b.len()));
    while !a.is_char_boundary(a.len() - n) {
        n -= 1;
    }
    n
}

/// `base`, or `base_2`, `base_3`, … — the first that is a valid identifier
/// and not `taken`.
fn unique(base: &str, taken: impl Fn(&str) -> bool) -> String {
    if is_valid_identifier(base) && !taken(base) {
        return base.to_owned();
    }
    let mut k = 2u64;
    loop {
        let cand = format!("{base}_{k}");
        if is_valid_identifier(&cand) && !taken(&cand) {
            return cand;
        }
        k += 1;
    }
}

/// The representative of a shared template rewritten over a small network
/// whose declarations carry the parameter names, so that the ordinary IR
/// printer writes the template's labels; also returns the `<parameter>` text.
pub(crate) fn template_view(
    net: &Network,
    rep: &Automaton,
    t: &SharedTemplate,
) -> (Network, Automaton, String) {
    let mut mini = Network::new();
    let mut vars: HashMap<VarId, VarId> = HashMap::default();
    let mut clocks: HashMap<ClockId, ClockId> = HashMap::default();
    let mut chans: HashMap<ChannelId, ChannelId> = HashMap::default();
    let mut consts: HashMap<ConstId, ConstId> = HashMap::default();
    let mut params = String::new();
    for s in &t.slots {
        let name = match &s.param {
            Some(p) => p.clone(),
            None => global_name(net, s.rep).unwrap_or("_").to_owned(),
        };
        if let Some(p) = &s.param {
            if !params.is_empty() {
                params.push_str(", ");
            }
            params.push_str(&param_decl(net, s.rep, p));
        }
        match s.rep {
            GlobalRef::Var(v) => {
                let kind = net
                    .var_decl(v)
                    .map_or(VarKind::Bool { init: false }, |d| d.kind.clone());
                let id = mini.add_var(plp_core::ir::VarDecl::new(name, kind));
                vars.insert(v, id);
            }
            GlobalRef::Clock(c) => {
                clocks.insert(c, mini.add_clock(name));
            }
            GlobalRef::Chan(c) => {
                let id = match net.channel_decl(c).and_then(|d| d.len) {
                    Some(n) => mini.add_channel_array(name, n),
                    None => mini.add_channel(name),
                };
                chans.insert(c, id);
            }
        }
    }
    for c in &t.consts {
        if let Some(d) = net.const_decl(*c) {
            consts.insert(*c, mini.add_const(d.name(), d.value));
        }
    }
    let m = Remap {
        vars: &vars,
        clocks: &clocks,
        chans: &chans,
        consts: &consts,
    };
    let mut a = Automaton::new(t.name.clone(), rep.origin().clone());
    for l in rep.locations() {
        let mut nl = l.clone();
        nl.invariant = l.invariant.as_ref().map(|e| m.expr(e));
        a.add_location(nl);
    }
    for b in rep.branchpoints() {
        a.add_branchpoint(b.clone());
    }
    if let Some(i) = rep.initial() {
        a.set_initial(i);
    }
    for e in rep.edges() {
        let mut ne = Edge::new(e.source, e.target);
        ne.guard = e.guard.as_ref().map(|g| m.expr(g));
        ne.sync = e.sync.as_ref().map(|s| Sync {
            channel: m.chan(s.channel),
            index: s.index.as_ref().map(|i| m.expr(i)),
            dir: s.dir,
        });
        ne.updates = e.updates.iter().map(|u| m.update(u)).collect();
        ne.weight = e.weight;
        a.add_edge(ne);
    }
    (mini, a, params)
}

/// `bool &running`, `int[0,5] &n`, `int[0,1] &a[3]`, `clock &t`, `broadcast chan &go[2]`.
fn param_decl(net: &Network, r: GlobalRef, name: &str) -> String {
    match param_type(net, r) {
        ParamType::Bool => format!("bool &{name}"),
        ParamType::Int(lo, hi) => format!("int[{lo},{hi}] &{name}"),
        ParamType::Double => format!("double &{name}"),
        ParamType::BoolArray(n) => format!("bool &{name}[{n}]"),
        ParamType::IntArray(lo, hi, n) => format!("int[{lo},{hi}] &{name}[{n}]"),
        ParamType::Clock => format!("clock &{name}"),
        ParamType::Chan(None) => format!("broadcast chan &{name}"),
        ParamType::Chan(Some(n)) => format!("broadcast chan &{name}[{n}]"),
        ParamType::Unknown => format!("int &{name}"),
    }
}

/// The global names of one member's arguments, for its instantiation line.
pub(crate) fn argument_names<'n>(
    net: &'n Network,
    t: &'n SharedTemplate,
    member: usize,
) -> impl Iterator<Item = &'n str> {
    let arity = t.arity();
    let row = t
        .args
        .get(member * arity..(member + 1) * arity)
        .unwrap_or(&[]);
    row.iter().map(|a| global_name(net, *a).unwrap_or("?"))
}

struct Remap<'m> {
    vars: &'m HashMap<VarId, VarId>,
    clocks: &'m HashMap<ClockId, ClockId>,
    chans: &'m HashMap<ChannelId, ChannelId>,
    consts: &'m HashMap<ConstId, ConstId>,
}

impl Remap<'_> {
    fn var(&self, v: VarId) -> VarId {
        self.vars.get(&v).copied().unwrap_or(VarId(u32::MAX))
    }
    fn clock(&self, c: ClockId) -> ClockId {
        self.clocks.get(&c).copied().unwrap_or(ClockId(u32::MAX))
    }
    fn chan(&self, c: ChannelId) -> ChannelId {
        self.chans.get(&c).copied().unwrap_or(ChannelId(u32::MAX))
    }
    fn constant(&self, c: ConstId) -> ConstId {
        self.consts.get(&c).copied().unwrap_or(ConstId(u32::MAX))
    }

    fn update(&self, u: &Update) -> Update {
        match u {
            Update::Assign { target, value } => Update::Assign {
                target: match target {
                    LValue::Var(v) => LValue::Var(self.var(*v)),
                    LValue::Elem(v, i) => LValue::Elem(self.var(*v), self.expr(i)),
                },
                value: self.expr(value),
            },
            Update::Reset { clock, value } => Update::Reset {
                clock: self.clock(*clock),
                value: self.expr(value),
            },
        }
    }

    fn expr(&self, e: &Expr) -> Expr {
        match e {
            Expr::Bool(_) | Expr::Int(_) | Expr::Double(_) => e.clone(),
            Expr::Const(c) => Expr::Const(self.constant(*c)),
            Expr::Var(v) => Expr::Var(self.var(*v)),
            Expr::Elem(v, i) => Expr::Elem(self.var(*v), Box::new(self.expr(i))),
            Expr::Clock(c) => Expr::Clock(self.clock(*c)),
            Expr::Unary(op, x) => Expr::Unary(*op, Box::new(self.expr(x))),
            Expr::Binary(op, l, r) => {
                Expr::Binary(*op, Box::new(self.expr(l)), Box::new(self.expr(r)))
            }
            Expr::Cond(c) => Expr::cond(self.expr(&c.0), self.expr(&c.1), self.expr(&c.2)),
            Expr::Call(f, args) => Expr::Call(*f, args.iter().map(|a| self.expr(a)).collect()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn common_names() {
        let f = || "x".to_owned();
        assert_eq!(
            common_name(["running_00001", "running_00002"].into_iter(), f()),
            "running"
        );
        assert_eq!(
            common_name(["running_00001", "running_10000"].into_iter(), f()),
            "running"
        );
        assert_eq!(common_name(["P1_t", "P2_t"].into_iter(), f()), "P_t");
        assert_eq!(common_name(["a1", "b2"].into_iter(), f()), "x");
        assert_eq!(
            common_name(["t_move_1", "t_move_2"].into_iter(), f()),
            "t_move"
        );
        assert_eq!(common_name(std::iter::empty(), f()), "x");
        assert_eq!(common_name(["é1", "é2"].into_iter(), f()), "_");
    }

    /// An automaton `name` with one location `l` and one self-loop
    /// `a = b` over the given variables.
    fn copy_automaton(net: &mut Network, name: &str, a: VarId, b: VarId) -> AutomatonId {
        let p = net.add_automaton(name, plp_core::ir::Origin::Other(String::new()));
        let au = net.automaton_mut(p).expect("exists");
        let l = au.add_location(Location::normal("l").with_rate(plp_core::ir::Rate::new(1, 1)));
        au.set_initial(l);
        au.add_edge(Edge::new(l, l).with_update(Update::assign(a, Expr::var(b))));
        p
    }

    fn groups(t: &[Template]) -> Vec<Vec<u32>> {
        t.iter()
            .map(|t| t.members.iter().map(|m| m.0).collect())
            .collect()
    }

    fn colliding(_: &Canon, _: &[ParamType]) -> u64 {
        0
    }

    #[test]
    fn equality_is_confirmed_on_hash_collisions() {
        let mut net = Network::new();
        let v: Vec<VarId> = (0..8)
            .map(|i| net.add_int(format!("v{i}"), 0, 5, 0))
            .collect();
        let w = net.add_int("w", 0, 9, 0);
        copy_automaton(&mut net, "A0", v[0], v[1]);
        copy_automaton(&mut net, "A1", v[2], v[3]);
        copy_automaton(&mut net, "B0", v[4], v[4]); // one variable twice: not a bijection of A's
        copy_automaton(&mut net, "A2", v[5], v[6]);
        copy_automaton(&mut net, "C0", v[7], w); // another range: not the same parameter type
        copy_automaton(&mut net, "B1", v[6], v[6]);
        let real = plan(&net, true, true);
        let collide = plan_with(&net, true, true, colliding);
        assert_eq!(groups(&real), vec![vec![0, 1, 3], vec![2, 5], vec![4]]);
        assert_eq!(groups(&real), groups(&collide));
        let shared = real[0].shared.as_ref().expect("shared");
        // `A` is reserved (the query operator): the next free name
        assert_eq!(shared.name, "A_2");
        assert_eq!(
            argument_names(&net, shared, 2).collect::<Vec<_>>(),
            ["v5", "v6"]
        );
        assert!(real[2].shared.is_none());
        assert_eq!(groups(&plan(&net, false, true)).len(), 6);
    }

    /// The globals of one [`rich_automaton`].
    struct Globals {
        x: VarId,
        y: VarId,
        arr: VarId,
        t: ClockId,
        ch: ChannelId,
    }

    fn globals(net: &mut Network, i: usize, x_hi: i64) -> Globals {
        Globals {
            x: net.add_int(format!("x{i}"), 0, x_hi, 0),
            y: net.add_int(format!("y{i}"), 0, 5, 0),
            arr: net.add_int_array(format!("arr{i}"), 0, 3, vec![0, 0]),
            t: net.add_clock(format!("t{i}")),
            ch: net.add_channel_array(format!("ch{i}"), 2),
        }
    }

    /// An automaton using every kind of stream element; `tweak` changes one
    /// of them (0: none).
    fn rich_automaton(
        net: &mut Network,
        name: &str,
        g: &Globals,
        consts: (ConstId, ConstId),
        tweak: u8,
    ) {
        use plp_core::ir::{BinOp, Func, LocationOrigin, Rate};
        let lit = |base: i64, t: u8| if tweak == t { base + 1 } else { base };
        let p = net.add_automaton(name, plp_core::ir::Origin::Other(String::new()));
        let au = net.automaton_mut(p).expect("exists");
        let element = if tweak == 3 { "elsewhere" } else { "here" };
        let w = au.add_location(
            Location::normal(if tweak == 2 { "work2" } else { "work" })
                .with_invariant(Expr::clock(g.t).le(Expr::int(lit(5, 1))))
                .with_origin(LocationOrigin::role("busy").with_element(element)),
        );
        let d = au.add_location(Location::normal("done").with_rate(Rate::new(1, lit(2, 4) as u64)));
        let b = au.add_branchpoint(Branchpoint::new());
        au.set_initial(w);
        let c = if tweak == 5 { consts.1 } else { consts.0 };
        let y = if tweak == 6 { g.x } else { g.y };
        let op = if tweak == 7 { BinOp::Sub } else { BinOp::Add };
        let zero = if tweak == 8 { -0.0 } else { 0.0 };
        au.add_edge(
            Edge::new(w, b)
                .with_guard(
                    Expr::var(g.x)
                        .ge(Expr::constant(c))
                        .and(Expr::binary(op, Expr::var(y), Expr::int(1)).lt(Expr::int(4))),
                )
                .with_sync(Sync::send(g.ch).at(Expr::elem(g.arr, Expr::int(lit(0, 9))))),
        );
        let mut first = Edge::new(b, d)
            .with_weight(lit(3, 10) as u64)
            .with_update(Update::assign(
                g.x,
                Expr::cond(Expr::bool(true), Expr::int(1), Expr::var(y)),
            ))
            .with_update(Update::assign_elem(g.arr, Expr::int(1), Expr::int(2)));
        if tweak == 11 {
            first.updates.reverse();
        }
        au.add_edge(first);
        au.add_edge(
            Edge::new(b, w)
                .with_weight(1)
                .with_update(Update::reset(g.t))
                .with_guard(Expr::call(Func::Random, vec![Expr::int(10)]).lt(Expr::double(zero))),
        );
    }

    #[test]
    fn only_automata_equal_but_for_global_names_share() {
        let mut net = Network::new();
        let k1 = net.add_const("k1", 1);
        let k2 = net.add_const("k2", 1); // the same value, another constant
        // 0 and 1: renamed globals only; 2..=12: one difference each
        // (12: another range of `x`, so another parameter type)
        let tweaks = [0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11];
        for (i, &tweak) in tweaks.iter().enumerate() {
            let g = globals(&mut net, i, 5);
            rich_automaton(&mut net, &format!("R{i}"), &g, (k1, k2), tweak);
        }
        let g = globals(&mut net, tweaks.len(), 6);
        rich_automaton(&mut net, "R_range", &g, (k1, k2), 0);
        // again after the others, so that it is first compared with another
        // group of its shape
        let g = globals(&mut net, tweaks.len() + 1, 5);
        rich_automaton(&mut net, "R_last", &g, (k1, k2), 0);
        let n = net.automata().len() as u32;
        let mut expected = vec![vec![0, 1, n - 1]];
        expected.extend((2..n - 1).map(|i| vec![i]));
        assert_eq!(groups(&plan(&net, true, true)), expected);
        assert_eq!(groups(&plan_with(&net, true, true, colliding)), expected);
        // Without origins, the automaton with another origin element shares.
        let mut expected = vec![vec![0, 1, 4, n - 1]];
        expected.extend((2..n - 1).filter(|&i| i != 4).map(|i| vec![i]));
        assert_eq!(groups(&plan(&net, true, false)), expected);
        // The walk in lockstep agrees with the stream's hash on every pair.
        for with_origins in [true, false] {
            let print = |a: &Automaton| {
                let c = Canon::of(a, with_origins);
                let mut types = Vec::new();
                c.types_into(&net, &mut types);
                fingerprint(&c, &types)
            };
            let mut pair = Lockstep::new(with_origins);
            for a in net.automata() {
                for b in net.automata() {
                    let same = pair.same(a, b) && pair.same_types(&net);
                    assert_eq!(same, print(a) == print(b), "{} {}", a.name(), b.name());
                }
            }
        }
    }

    #[test]
    fn groups_are_merged_across_chunks() {
        let mut net = Network::new();
        let n = 2 * GROUP_CHUNK + 3;
        for i in 0..n {
            let a = net.add_int(format!("a{i}"), 0, 5, 0);
            let b = net.add_int(format!("b{i}"), 0, 5, 0);
            // even: two variables; odd: one variable twice
            let b = if i % 2 == 0 { b } else { a };
            copy_automaton(&mut net, &format!("P{i}"), a, b);
        }
        let evens: Vec<u32> = (0..n).step_by(2).map(|i| i as u32).collect();
        let odds: Vec<u32> = (1..n).step_by(2).map(|i| i as u32).collect();
        for t in [
            plan(&net, true, true),
            plan_with(&net, true, true, colliding),
        ] {
            assert_eq!(groups(&t), vec![evens.clone(), odds.clone()]);
            let s = t[0].shared.as_ref().expect("shared");
            let last = evens.len() - 1;
            assert_eq!(
                argument_names(&net, s, last).collect::<Vec<_>>(),
                [format!("a{}", n - 1), format!("b{}", n - 1)]
            );
            let s = t[1].shared.as_ref().expect("shared");
            assert_eq!(
                argument_names(&net, s, GROUP_CHUNK / 2).collect::<Vec<_>>(),
                [format!("a{}", GROUP_CHUNK + 1)]
            );
        }
    }

    #[test]
    fn common_globals_stay_global_and_names_avoid_clashes() {
        let mut net = Network::new();
        let shared_var = net.add_int("l", 0, 5, 0); // clashes with the location name `l`
        let x1 = net.add_int("x_1", 0, 5, 0);
        let x2 = net.add_int("x_2", 0, 5, 0);
        net.add_bool("x", false); // the derived parameter name is taken by a global
        copy_automaton(&mut net, "P_1", x1, shared_var);
        copy_automaton(&mut net, "P_2", x2, shared_var);
        net.add_bool("P", false); // the derived template name is taken too
        let t = plan(&net, true, true);
        let s = t[0].shared.as_ref().expect("shared");
        assert_eq!(s.slots.len(), 2);
        // `x` is a global and `x_2` too: the next free name
        assert_eq!(s.slots[0].param.as_deref(), Some("x_3"));
        assert!(
            s.slots[1].param.is_none(),
            "the common global is no parameter"
        );
        let p = s.slots[0].param.clone().expect("a parameter");
        assert!(net.lookup(&p).is_none() && p != "l", "{p}");
        assert!(net.lookup(&s.name).is_none(), "{}", s.name);
        let rep = net.automaton(t[0].rep).expect("exists");
        let (mini, a, params) = template_view(&net, rep, s);
        assert_eq!(params, format!("int[0,5] &{p}"));
        let e = &a.edges()[0];
        assert_eq!(
            plp_core::ir::updates_to_uppaal(&e.updates, &mini),
            format!("{p} = l")
        );
    }

    #[test]
    fn common_affixes_end_on_characters() {
        assert_eq!(common_prefix_len("é1", "è1"), 0);
        assert_eq!(common_prefix_len("aé", "aè"), 1);
        assert_eq!(common_prefix_len("abc", "ab"), 2);
        assert_eq!(common_suffix_len("1é", "1è"), 0);
        assert_eq!(common_suffix_len("éa", "èa"), 1);
        assert_eq!(common_suffix_len("xbc", "bc"), 2);
    }

    #[test]
    fn unique_names() {
        assert_eq!(unique("int", |_| false), "int_2");
        assert_eq!(unique("a", |s| s == "a" || s == "a_2"), "a_3");
    }
}
