//! The network of probabilistic timed automata (the IR): what translation
//! produces and every engine and exporter consumes.
//!
//! # What it is
//!
//! A [`Network`] is a closed system of timed automata with global declarations.
//! It is deliberately a **subset of UPPAAL's model language**: every construct has
//! exactly one UPPAAL spelling, so the XML writer is a 1:1 printer, and an engine
//! implementing UPPAAL(-SMC) semantics on the IR agrees with UPPAAL on the
//! exported file.
//!
//! | IR | UPPAAL |
//! |---|---|
//! | [`VarKind::Bool`] / [`VarKind::Int`] / [`VarKind::Double`] | `bool x = false;` / `int[lo,hi] n = 0;` / `double d = 0.0;` (global) |
//! | [`VarKind::BoolArray`] / [`VarKind::IntArray`] | `bool b[2] = {false,true};` / `int[0,1] a[3] = {0,0,1};` |
//! | [`ConstDecl`] | `const int at_a = 1;` |
//! | [`ClockDecl`] | `clock t;` (global; the owning automaton is recorded, see below) |
//! | [`ChannelDecl`] | `broadcast chan go;` / `broadcast chan start[3];` — **all channels are broadcast** |
//! | [`Automaton`] | a `<template>` without parameters, instantiated once under the same name on the `system` line |
//! | [`Location`] | `<location>` with `<name>`, `invariant` and `exponentialrate` labels, `<urgent/>` / `<committed/>` |
//! | [`Branchpoint`] | `<branchpoint>` |
//! | [`Edge`] | `<transition>` with `guard`, `synchronisation`, `assignment` and `probability` labels |
//! | [`Expr`], [`Update`], [`Sync`], [`Rate`] | label texts, printed by [`Expr::to_uppaal`], [`print::updates_to_uppaal`], … |
//!
//! Not in the IR, on purpose: binary and urgent channels, channel priorities,
//! `select`, functions, templates with parameters, `meta`/`hybrid`, clock rates.
//! None is needed to encode PLPs, and leaving them out keeps every engine simple.
//!
//! # Alike automata are held once
//!
//! An automaton can be an **instance** of an earlier automaton of the
//! network: the same tables with its globals renamed one to one
//! ([`alike`] finds the [`Renaming`]). It shares those tables and keeps
//! only the renaming, so that a system of 90,000 alike PLPs holds one set of
//! tables; translation makes alike automata instances as it builds them.
//! This is a matter of memory, not of meaning: an instance reads, compares,
//! serialises and changes as the automaton it stands for (see the
//! [`instance`] module). Readers that need only names, kinds and sizes
//! ([`Automaton::location_names`], [`Automaton::location_count`], …), or
//! that work per group of alike automata ([`Automaton::instance_of`]),
//! never build an instance's renamed tables.
//!
//! # References by dense ids
//!
//! Everything refers to everything else by a dense integer id ([`VarId`],
//! [`ConstId`], [`ClockId`], [`ChannelId`], [`AutomatonId`], and per automaton
//! [`LocationId`], [`BranchpointId`], [`EdgeId`]): an id is the index into the
//! owning table, so engines index vectors and never hash strings. Names are kept
//! beside the ids for printing, and name look-ups ([`Network::var`],
//! [`Network::automaton_id`], [`Automaton::location_by_name`]) use hash maps built
//! incrementally as items are added, so building a network is linear in its size.
//!
//! # Clocks are global, with an owner
//!
//! All clocks are declared globally; a [`ClockDecl`] records the automaton that
//! owns (resets and reads) it. One flat clock index space makes the zone
//! checker's difference-bound matrices index `ClockId + 1` directly, and the
//! owner gives it the "active clocks" of an automaton
//! ([`Network::clocks_by_owner`]). The price is that clock names must be unique
//! network-wide; translation names them after their automaton. Validation
//! rejects an automaton that reads or resets a clock owned by another one
//! (`PLP0320`); a clock without owner is shared.
//!
//! # Names
//!
//! UPPAAL has one global namespace for variables, constants, clocks, channels and
//! processes, and location names share it (see `uppaal-format.md` §1.2).
//! [`Network::validate`] therefore enforces: every name is an identifier that is
//! not an UPPAAL keyword or built-in; global names are pairwise distinct; location
//! names are distinct within their automaton **and** distinct from every global
//! name (variables, constants, clocks, channels, automata). Different automata may
//! reuse location names (`wait`, `main`, …).
//!
//! Adding an item never fails: a duplicate name is stored (look-ups keep finding
//! the first one) and reported by [`Network::validate`], which collects every
//! problem at once.
//!
//! # Using a network
//!
//! - [`Network::validate`] checks well-formedness (ids, names, types, clock
//!   constraints, weights, rates; codes `PLP0301`–`PLP0320`, listed there) in
//!   one linear pass. Engines and the writer may assume a network without
//!   errors.
//! - [`split_guard`] turns a guard into atomic clock constraints
//!   `x_i - x_j ≺ bound` plus a clock-free data guard; [`invariant_bounds`] reads
//!   an invariant as clock upper bounds. Clock constraints must be conjunctive:
//!   no clock under `||`, `!`, `?:` or `!=` (UPPAAL forbids disjunctive
//!   invariants, and a zone is convex).
//! - [`eval::Layout`] places variables in flat `i64`/`f64` stores;
//!   [`eval::eval`] and [`eval::apply_updates`] evaluate clock-free expressions
//!   and run updates without allocating, drawing random numbers from a
//!   caller-supplied [`eval::Sampler`].
//! - [`Automaton::adjacency`] gives the outgoing edges of every location and
//!   branchpoint; [`Network::clocks_by_owner`] the clocks of every automaton.
//! - [`print`](mod@print) writes labels and declarations in UPPAAL syntax, streaming.
//!
//! Semantics are UPPAAL's throughout: sequential updates, broadcast
//! synchronisation (receivers' updates after the sender's, in automaton order),
//! branchpoints resolved by weight (SMC) or as non-determinism (symbolic),
//! uniform delays within invariants and exponential delays (the location's
//! [`Rate`]) where time is unbounded.
//!
//! # Example
//!
//! The skeleton of `uppaal-format.md` §1.1, without `select`:
//!
//! ```
//! use plp_core::ir::*;
//!
//! let mut net = Network::new();
//! let x = net.add_clock("x");
//! let go = net.add_channel("go");
//! let n = net.add_int("n", 0, 10, 0);
//! let p = net.add_automaton("P", Origin::Other("example".into()));
//! net.set_clock_owner(x, p);
//! let a = net.automaton_mut(p).expect("just added");
//! let idle = a.add_location(
//!     Location::normal("Idle")
//!         .with_invariant(Expr::clock(x).le(Expr::int(5)))
//!         .with_rate(Rate::new(2, 1)),
//! );
//! let busy = a.add_location(Location::committed("Busy"));
//! let bp = a.add_branchpoint(Branchpoint::new());
//! a.set_initial(idle);
//! a.add_edge(
//!     Edge::new(idle, bp)
//!         .with_guard(Expr::clock(x).ge(Expr::int(1)).and(Expr::var(n).lt(Expr::int(10))))
//!         .with_sync(Sync::send(go))
//!         .with_update(Update::assign(n, Expr::var(n) + Expr::int(1)))
//!         .with_update(Update::reset(x)),
//! );
//! a.add_edge(Edge::new(bp, busy).with_weight(3));
//! a.add_edge(Edge::new(bp, idle).with_weight(1));
//! a.add_edge(Edge::new(busy, idle));
//!
//! assert!(net.validate().is_empty(), "{}", net.validate());
//! assert_eq!(
//!     net.declarations_to_string(),
//!     "int[0,10] n = 0;\nclock x;\nbroadcast chan go;\n"
//! );
//! let a = net.automaton(p).expect("exists");
//! let e = &a.edges()[0];
//! assert_eq!(e.guard.as_ref().map(|g| g.to_uppaal(&net)).as_deref(), Some("x >= 1 && n < 10"));
//! assert_eq!(updates_to_uppaal(&e.updates, &net), "n = n + 1, x = 0");
//! assert_eq!(net.stats().edges, 4);
//! ```

use std::fmt;

use serde::{Deserialize, Serialize};

mod automaton;
mod clock;
mod decl;
pub mod eval;
mod expr;
pub mod instance;
mod name_index;
mod names;
mod origin;
pub mod print;
mod validate;

pub use automaton::{
    Adjacency, Automaton, Branchpoint, Edge, LValue, Location, LocationKind, Node, Rate, Sync,
    SyncDir, Update,
};
pub use clock::{ClockConstraint, GuardParts, invariant_bounds, split_guard};
pub use decl::{ChannelDecl, ClockDecl, ConstDecl, VarDecl, VarKind};
pub use expr::{BinOp, Expr, Func, Ty, TypeError, UnOp};
pub(crate) use instance::Bases;
pub use instance::{AlikeClass, Renaming, alike};
pub(crate) use names::is_word_byte;
pub use names::{is_reserved, is_valid_identifier};
pub use origin::{LocationOrigin, Origin, VarOrigin};
pub use print::updates_to_uppaal;

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident, $prefix:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
        #[serde(transparent)]
        pub struct $name(pub u32);

        impl $name {
            /// The id as an index into its table.
            #[inline]
            pub fn index(self) -> usize {
                self.0 as usize
            }

            /// The id of the item at `index` (saturating at `u32::MAX`; tables never grow that large).
            #[inline]
            pub fn from_index(index: usize) -> $name {
                $name(u32::try_from(index).unwrap_or(u32::MAX))
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, concat!($prefix, "{}"), self.0)
            }
        }
    };
}

id_type!(
    /// A global data variable (scalar or array): index into [`Network::vars`].
    VarId, "var"
);
id_type!(
    /// A named integer constant: index into [`Network::constants`].
    ConstId, "const"
);
id_type!(
    /// A clock: index into [`Network::clocks`]. The zone checker's DBM index is `ClockId + 1`.
    ClockId, "clock"
);
id_type!(
    /// A broadcast channel or channel array: index into [`Network::channels`].
    ChannelId, "chan"
);
id_type!(
    /// An automaton (process): index into [`Network::automata`].
    AutomatonId, "automaton"
);
id_type!(
    /// A location of one automaton: index into [`Automaton::locations`].
    LocationId, "loc"
);
id_type!(
    /// A branchpoint of one automaton: index into [`Automaton::branchpoints`].
    BranchpointId, "bp"
);
id_type!(
    /// An edge of one automaton: index into [`Automaton::edges`].
    EdgeId, "edge"
);

/// What a global name stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GlobalName {
    /// A data variable.
    Var(VarId),
    /// A constant.
    Const(ConstId),
    /// A clock.
    Clock(ClockId),
    /// A channel or channel array.
    Channel(ChannelId),
    /// An automaton (process).
    Automaton(AutomatonId),
}

/// Sizes of a network, for summaries.
///
/// ```
/// use plp_core::ir::{Network, Origin};
/// let mut net = Network::new();
/// net.add_bool("b", false);
/// net.add_automaton("A", Origin::Other(String::new()));
/// let s = net.stats();
/// assert_eq!((s.automata, s.variables), (1, 1));
/// assert_eq!(s.to_string(), "1 automata, 0 locations, 0 branchpoints, 0 edges, 1 variables, 0 constants, 0 clocks, 0 channels");
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stats {
    /// Automata (processes).
    pub automata: usize,
    /// Locations, over all automata.
    pub locations: usize,
    /// Branchpoints, over all automata.
    pub branchpoints: usize,
    /// Edges, over all automata.
    pub edges: usize,
    /// Data variable declarations (an array counts once).
    pub variables: usize,
    /// Constants.
    pub constants: usize,
    /// Clocks.
    pub clocks: usize,
    /// Channel declarations (a channel array counts once).
    pub channels: usize,
}

impl fmt::Display for Stats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} automata, {} locations, {} branchpoints, {} edges, {} variables, {} constants, {} clocks, {} channels",
            self.automata,
            self.locations,
            self.branchpoints,
            self.edges,
            self.variables,
            self.constants,
            self.clocks,
            self.channels
        )
    }
}

/// The declarations of a network's variables, clocks and channels, read
/// apart from its automata (see [`alike`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Declarations<'n> {
    vars: &'n [VarDecl],
    clocks: &'n [ClockDecl],
    channels: &'n [ChannelDecl],
}

impl<'n> Declarations<'n> {
    pub(crate) fn var(&self, id: VarId) -> Option<&'n VarDecl> {
        self.vars.get(id.index())
    }
    pub(crate) fn clock(&self, id: ClockId) -> Option<&'n ClockDecl> {
        self.clocks.get(id.index())
    }
    pub(crate) fn channel(&self, id: ChannelId) -> Option<&'n ChannelDecl> {
        self.channels.get(id.index())
    }
}

/// A network of probabilistic timed automata with global declarations.
///
/// See the [module documentation](self) for how it maps onto UPPAAL.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(from = "NetworkData")]
pub struct Network {
    vars: Vec<VarDecl>,
    consts: Vec<ConstDecl>,
    clocks: Vec<ClockDecl>,
    channels: Vec<ChannelDecl>,
    automata: Vec<Automaton>,
    /// Global name → item; the first item wins on duplicates. Rebuilt on deserialisation.
    #[serde(skip)]
    names: name_index::NameIndex,
}

/// Networks are equal when their declarations and automata are (the name
/// index is derived from them).
impl PartialEq for Network {
    fn eq(&self, other: &Network) -> bool {
        self.vars == other.vars
            && self.consts == other.consts
            && self.clocks == other.clocks
            && self.channels == other.channels
            && self.automata == other.automata
    }
}

/// The serialised form of a [`Network`] (everything but the name index).
#[derive(Deserialize)]
struct NetworkData {
    vars: Vec<VarDecl>,
    consts: Vec<ConstDecl>,
    clocks: Vec<ClockDecl>,
    channels: Vec<ChannelDecl>,
    automata: Vec<Automaton>,
}

impl From<NetworkData> for Network {
    fn from(d: NetworkData) -> Network {
        let mut net = Network {
            vars: d.vars,
            consts: d.consts,
            clocks: d.clocks,
            channels: d.channels,
            automata: d.automata,
            names: name_index::NameIndex::default(),
        };
        net.rebuild_names();
        net
    }
}

impl Network {
    /// An empty network.
    pub fn new() -> Network {
        Network::default()
    }

    fn tables(&self) -> name_index::Tables<'_> {
        name_index::tables(
            &self.vars,
            &self.consts,
            &self.clocks,
            &self.channels,
            &self.automata,
        )
    }

    /// For an instance whose base is still what it was when the instance
    /// was made (automaton `b` of this network, with the same tables, not an
    /// instance itself), `b` and the renaming: a reader may then read `b`
    /// in its place for names, sizes, validity and template structure.
    /// `None` for an automaton with tables of its own, or whose base has
    /// been changed or replaced since.
    ///
    /// ```
    /// use plp_core::ir::Network;
    /// let system = plp_core::reference::benchmarks::sequence(3).expect("builds");
    /// let mut net = plp_core::translate::translate(&system).expect("translates").network;
    /// let (second, third) = (&net.automata()[1], &net.automata()[2]);
    /// assert_eq!(net.base_of(second).map(|(b, _)| b.index()), Some(0));
    /// assert_eq!(net.base_of(third).map(|(b, _)| b.index()), Some(0));
    /// // Once the base is changed, its instances stand on their own.
    /// let base = net.automata()[0].name().to_owned();
    /// let id = net.automaton_id(&base).expect("exists");
    /// net.automaton_mut(id).expect("exists").set_initial(plp_core::ir::LocationId(1));
    /// assert!(net.base_of(&net.automata()[1]).is_none());
    /// ```
    pub fn base_of<'a>(&self, a: &'a Automaton) -> Option<(AutomatonId, &'a Renaming)> {
        let (b, renaming) = a.instance_of()?;
        let base = self.automaton(b)?;
        (base.instance_of().is_none() && base.shares_tables_with(a)).then_some((b, renaming))
    }

    /// The declarations of the variables, clocks and channels.
    pub(crate) fn declarations(&self) -> Declarations<'_> {
        Declarations {
            vars: &self.vars,
            clocks: &self.clocks,
            channels: &self.channels,
        }
    }

    /// The index and the tables it points into, borrowed apart.
    fn index_and_tables(&mut self) -> (&mut name_index::NameIndex, name_index::Tables<'_>) {
        let Network {
            vars,
            consts,
            clocks,
            channels,
            automata,
            names,
        } = self;
        (
            names,
            name_index::tables(vars, consts, clocks, channels, automata),
        )
    }

    /// How many globals the network declares (variables, constants, clocks,
    /// channels and automata), duplicates included.
    pub(crate) fn global_count(&self) -> usize {
        self.vars.len()
            + self.consts.len()
            + self.clocks.len()
            + self.channels.len()
            + self.automata.len()
    }

    fn rebuild_names(&mut self) {
        let mut names = name_index::NameIndex::default();
        let tables = self.tables();
        names.reserve(tables, self.global_count());
        let ids = (0..self.vars.len())
            .map(|i| GlobalName::Var(VarId::from_index(i)))
            .chain((0..self.consts.len()).map(|i| GlobalName::Const(ConstId::from_index(i))))
            .chain((0..self.clocks.len()).map(|i| GlobalName::Clock(ClockId::from_index(i))))
            .chain((0..self.channels.len()).map(|i| GlobalName::Channel(ChannelId::from_index(i))))
            .chain(
                (0..self.automata.len()).map(|i| GlobalName::Automaton(AutomatonId::from_index(i))),
            );
        for g in ids {
            names.insert(tables, g);
        }
        self.names = names;
    }

    /// Indexes an item just added to its table.
    fn register(&mut self, g: GlobalName) {
        let (names, tables) = self.index_and_tables();
        names.insert(tables, g);
    }

    // ── declarations ────────────────────────────────────────────────────

    /// Declares a variable of any kind; the other `add_*` methods are shorthands.
    ///
    /// ```
    /// use plp_core::ir::{Network, VarDecl, VarKind, VarOrigin};
    /// let mut net = Network::new();
    /// let v = net.add_var(
    ///     VarDecl::new("door_open", VarKind::Bool { init: false })
    ///         .with_origin(VarOrigin::Model { name: "door_open".into(), unit: None }),
    /// );
    /// assert_eq!(net.var("door_open"), Some(v));
    /// ```
    pub fn add_var(&mut self, decl: VarDecl) -> VarId {
        let id = VarId::from_index(self.vars.len());
        self.vars.push(decl);
        self.register(GlobalName::Var(id));
        id
    }

    /// Declares `bool name = init;`.
    pub fn add_bool(&mut self, name: impl Into<String>, init: bool) -> VarId {
        self.add_var(VarDecl::new(name, VarKind::Bool { init }))
    }

    /// Declares `int[lo,hi] name = init;`.
    pub fn add_int(&mut self, name: impl Into<String>, lo: i64, hi: i64, init: i64) -> VarId {
        self.add_var(VarDecl::new(name, VarKind::Int { lo, hi, init }))
    }

    /// Declares `double name = init;` (SMC only: symbolic analysis ignores doubles).
    pub fn add_double(&mut self, name: impl Into<String>, init: f64) -> VarId {
        self.add_var(VarDecl::new(name, VarKind::Double { init }))
    }

    /// Declares `bool name[init.len()] = {…};`.
    pub fn add_bool_array(&mut self, name: impl Into<String>, init: Vec<bool>) -> VarId {
        self.add_var(VarDecl::new(name, VarKind::BoolArray { init }))
    }

    /// Declares `int[lo,hi] name[init.len()] = {…};`.
    pub fn add_int_array(
        &mut self,
        name: impl Into<String>,
        lo: i64,
        hi: i64,
        init: Vec<i64>,
    ) -> VarId {
        self.add_var(VarDecl::new(name, VarKind::IntArray { lo, hi, init }))
    }

    /// Declares `const int name = value;`.
    pub fn add_const(&mut self, name: impl Into<String>, value: i64) -> ConstId {
        let decl = ConstDecl::new(name, value);
        let id = ConstId::from_index(self.consts.len());
        self.consts.push(decl);
        self.register(GlobalName::Const(id));
        id
    }

    /// Declares `clock name;` without an owner (see [`Network::set_clock_owner`]).
    pub fn add_clock(&mut self, name: impl Into<String>) -> ClockId {
        let decl = ClockDecl::new(name);
        let id = ClockId::from_index(self.clocks.len());
        self.clocks.push(decl);
        self.register(GlobalName::Clock(id));
        id
    }

    /// Declares `clock name;` owned by an automaton.
    pub fn add_clock_owned(&mut self, name: impl Into<String>, owner: AutomatonId) -> ClockId {
        let id = self.add_clock(name);
        self.set_clock_owner(id, owner);
        id
    }

    /// Records which automaton owns a clock. Unknown clock ids are ignored
    /// (there is nothing to record them on); an unknown owner is reported by
    /// [`Network::validate`].
    pub fn set_clock_owner(&mut self, clock: ClockId, owner: AutomatonId) {
        if let Some(c) = self.clocks.get_mut(clock.index()) {
            c.owner = Some(owner);
        }
    }

    /// Declares `broadcast chan name;`.
    pub fn add_channel(&mut self, name: impl Into<String>) -> ChannelId {
        self.push_channel(ChannelDecl::new(name, None))
    }

    /// Declares `broadcast chan name[len];`.
    pub fn add_channel_array(&mut self, name: impl Into<String>, len: u32) -> ChannelId {
        self.push_channel(ChannelDecl::new(name, Some(len)))
    }

    fn push_channel(&mut self, decl: ChannelDecl) -> ChannelId {
        let id = ChannelId::from_index(self.channels.len());
        self.channels.push(decl);
        self.register(GlobalName::Channel(id));
        id
    }

    // ── automata ────────────────────────────────────────────────────────

    /// Adds an empty automaton; fill it through [`Network::automaton_mut`].
    pub fn add_automaton(&mut self, name: impl Into<String>, origin: Origin) -> AutomatonId {
        self.push_automaton(Automaton::new(name, origin))
    }

    /// Adds an automaton built on its own (e.g. in parallel).
    pub fn push_automaton(&mut self, mut automaton: Automaton) -> AutomatonId {
        automaton.shrink_to_fit();
        let id = AutomatonId::from_index(self.automata.len());
        self.automata.push(automaton);
        self.register(GlobalName::Automaton(id));
        id
    }

    /// Adds automata built on their own, in order: the same network as
    /// [`Network::push_automaton`] one by one, with the names indexed in
    /// one batch. Gives the id of the first. A network without automata
    /// adopts the table given, with its spare room (room reserved there for
    /// the automata added next), instead of copying it.
    ///
    /// ```
    /// use plp_core::ir::{Automaton, Network, Origin};
    /// let mut net = Network::new();
    /// net.add_automaton("A", Origin::Other(String::new()));
    /// let other = |n: &str| Automaton::new(n, Origin::Other(String::new()));
    /// let first = net.extend_automata(vec![other("B"), other("C")]);
    /// assert_eq!(first.index(), 1);
    /// assert_eq!(net.automaton_id("C").map(|a| a.index()), Some(2));
    /// ```
    pub fn extend_automata(&mut self, automata: Vec<Automaton>) -> AutomatonId {
        self.extend_automata_beside(automata, |_| ()).0
    }

    /// [`Network::extend_automata`], while `beside` reads the network's
    /// declarations (on another thread of the pool); gives the first id and
    /// what `beside` gave.
    pub(crate) fn extend_automata_beside<R: Send>(
        &mut self,
        automata: Vec<Automaton>,
        beside: impl FnOnce(&Declarations<'_>) -> R + Send,
    ) -> (AutomatonId, R) {
        let Network {
            vars,
            consts,
            clocks,
            channels,
            automata: table,
            names,
        } = self;
        let decls = Declarations {
            vars,
            clocks,
            channels,
        };
        let first = table.len();
        let extend = || {
            let ids: Vec<GlobalName> = (first..first + automata.len())
                .map(|i| GlobalName::Automaton(AutomatonId::from_index(i)))
                .collect();
            if table.is_empty() && automata.capacity() >= table.capacity() {
                // Adopted with its spare room rather than copied: a large
                // table would be held twice for the copy.
                let mut automata = automata;
                automata.iter_mut().for_each(Automaton::shrink_to_fit);
                *table = automata;
            } else {
                table.extend(automata.into_iter().map(|mut a| {
                    a.shrink_to_fit();
                    a
                }));
            }
            names.insert_batch(
                name_index::tables(decls.vars, consts, decls.clocks, decls.channels, table),
                &ids,
            );
        };
        let ((), r) = rayon::join(extend, || beside(&decls));
        (AutomatonId::from_index(first), r)
    }

    /// Declares many globals at once, appended to their tables in the order
    /// given: the same network as adding the variables one by one, then the
    /// clocks, then the channels (on a duplicate name, the first of them
    /// wins look-ups), with the names hashed in parallel and indexed in one
    /// walk over the index.
    ///
    /// ```
    /// use plp_core::ir::{ChannelDecl, ClockDecl, Network, VarDecl, VarKind};
    /// let mut net = Network::new();
    /// net.add_bool("b", false);
    /// net.extend_globals(
    ///     vec![VarDecl::new("n", VarKind::Int { lo: 0, hi: 3, init: 0 })],
    ///     vec![ClockDecl::new("t")],
    ///     vec![ChannelDecl::new("go", None), ChannelDecl::new("b", None)],
    /// );
    /// assert_eq!(net.declarations_to_string(),
    ///     "bool b = false;\nint[0,3] n = 0;\nclock t;\nbroadcast chan go;\nbroadcast chan b;\n");
    /// assert_eq!(net.var("n").map(|v| v.index()), Some(1));
    /// assert!(net.channel("go").is_some() && net.var("b").is_some());
    /// ```
    pub fn extend_globals(
        &mut self,
        vars: Vec<VarDecl>,
        clocks: Vec<ClockDecl>,
        channels: Vec<ChannelDecl>,
    ) {
        self.extend_globals_with(|v, c, h| {
            v.extend(vars);
            c.extend(clocks);
            h.extend(channels);
        });
    }

    /// As [`Network::extend_globals`], with the declarations written by
    /// `append` straight into the tables (which [`Network::reserve_declarations`]
    /// made room in): many declarations made in parallel need not exist
    /// twice, once in lists of their own and once in the tables. `append`
    /// only appends; what it appended is entered in the name index.
    pub(crate) fn extend_globals_with(
        &mut self,
        append: impl FnOnce(&mut Vec<VarDecl>, &mut Vec<ClockDecl>, &mut Vec<ChannelDecl>),
    ) {
        let (vars, clocks, channels) = (self.vars.len(), self.clocks.len(), self.channels.len());
        append(&mut self.vars, &mut self.clocks, &mut self.channels);
        let ids: Vec<GlobalName> = (vars..self.vars.len())
            .map(|i| GlobalName::Var(VarId::from_index(i)))
            .chain((clocks..self.clocks.len()).map(|i| GlobalName::Clock(ClockId::from_index(i))))
            .chain(
                (channels..self.channels.len())
                    .map(|i| GlobalName::Channel(ChannelId::from_index(i))),
            )
            .collect();
        let (names, tables) = self.index_and_tables();
        names.insert_batch(tables, &ids);
    }

    /// Makes room for more declarations: `vars` variables, `clocks` clocks
    /// and `channels` channels.
    pub fn reserve_declarations(&mut self, vars: usize, clocks: usize, channels: usize) {
        self.vars.reserve(vars);
        self.clocks.reserve(clocks);
        self.channels.reserve(channels);
        let (names, tables) = self.index_and_tables();
        names.reserve(tables, vars + clocks + channels);
    }

    /// Gives back the spare room of the declaration tables (translation
    /// calls it once every global is declared: a table that grew by doubling
    /// for its last few entries would otherwise stay up to half empty).
    pub(crate) fn trim_declarations(&mut self) {
        automaton::exact(&mut self.vars);
        automaton::exact(&mut self.consts);
        automaton::exact(&mut self.clocks);
        automaton::exact(&mut self.channels);
    }

    /// The id the next added automaton will get.
    pub fn next_automaton_id(&self) -> AutomatonId {
        AutomatonId::from_index(self.automata.len())
    }

    // ── tables ──────────────────────────────────────────────────────────

    /// All variable declarations, indexed by [`VarId`].
    pub fn vars(&self) -> &[VarDecl] {
        &self.vars
    }
    /// All constants, indexed by [`ConstId`].
    pub fn constants(&self) -> &[ConstDecl] {
        &self.consts
    }
    /// All clocks, indexed by [`ClockId`].
    pub fn clocks(&self) -> &[ClockDecl] {
        &self.clocks
    }
    /// All channels, indexed by [`ChannelId`].
    pub fn channels(&self) -> &[ChannelDecl] {
        &self.channels
    }
    /// All automata, indexed by [`AutomatonId`], in `system`-line order.
    pub fn automata(&self) -> &[Automaton] {
        &self.automata
    }

    /// One variable declaration.
    pub fn var_decl(&self, id: VarId) -> Option<&VarDecl> {
        self.vars.get(id.index())
    }
    /// One variable declaration, to change its kind or origin.
    pub fn var_decl_mut(&mut self, id: VarId) -> Option<&mut VarDecl> {
        self.vars.get_mut(id.index())
    }
    /// One constant.
    pub fn const_decl(&self, id: ConstId) -> Option<&ConstDecl> {
        self.consts.get(id.index())
    }
    /// One clock.
    pub fn clock_decl(&self, id: ClockId) -> Option<&ClockDecl> {
        self.clocks.get(id.index())
    }
    /// One channel.
    pub fn channel_decl(&self, id: ChannelId) -> Option<&ChannelDecl> {
        self.channels.get(id.index())
    }
    /// One automaton.
    pub fn automaton(&self, id: AutomatonId) -> Option<&Automaton> {
        self.automata.get(id.index())
    }
    /// One automaton, to add locations and edges.
    pub fn automaton_mut(&mut self, id: AutomatonId) -> Option<&mut Automaton> {
        self.automata.get_mut(id.index())
    }

    // ── look-ups by name (hash maps, O(1)) ──────────────────────────────

    /// How many distinct global names the network declares (fewer than its
    /// globals when a name is declared twice).
    pub(crate) fn distinct_names(&self) -> usize {
        self.names.len()
    }

    /// What a global name stands for (the first declaration if it is duplicated).
    pub fn lookup(&self, name: &str) -> Option<GlobalName> {
        self.names.get(self.tables(), name)
    }
    /// The variable with this name.
    pub fn var(&self, name: &str) -> Option<VarId> {
        match self.lookup(name)? {
            GlobalName::Var(v) => Some(v),
            _ => None,
        }
    }
    /// The constant with this name.
    pub fn constant(&self, name: &str) -> Option<ConstId> {
        match self.lookup(name)? {
            GlobalName::Const(c) => Some(c),
            _ => None,
        }
    }
    /// The clock with this name.
    pub fn clock(&self, name: &str) -> Option<ClockId> {
        match self.lookup(name)? {
            GlobalName::Clock(c) => Some(c),
            _ => None,
        }
    }
    /// The channel with this name.
    pub fn channel(&self, name: &str) -> Option<ChannelId> {
        match self.lookup(name)? {
            GlobalName::Channel(c) => Some(c),
            _ => None,
        }
    }
    /// The automaton with this name.
    ///
    /// ```
    /// use plp_core::ir::{Location, Network, Origin};
    /// let mut net = Network::new();
    /// let a = net.add_automaton("open_door", Origin::Plp { name: "open_door".into() });
    /// let wait = net.automaton_mut(a).expect("exists").add_location(Location::normal("wait"));
    /// let found = net.automaton_id("open_door").expect("declared");
    /// assert_eq!(net.automaton(found).and_then(|a| a.location_by_name("wait")), Some(wait));
    /// ```
    pub fn automaton_id(&self, name: &str) -> Option<AutomatonId> {
        match self.lookup(name)? {
            GlobalName::Automaton(a) => Some(a),
            _ => None,
        }
    }

    // ── names of ids, for printing ──────────────────────────────────────

    /// The name of a variable, if the id resolves.
    pub fn var_name(&self, id: VarId) -> Option<&str> {
        self.vars.get(id.index()).map(VarDecl::name)
    }
    /// The name of a constant, if the id resolves.
    pub fn const_name(&self, id: ConstId) -> Option<&str> {
        self.consts.get(id.index()).map(ConstDecl::name)
    }
    /// The name of a clock, if the id resolves.
    pub fn clock_name(&self, id: ClockId) -> Option<&str> {
        self.clocks.get(id.index()).map(ClockDecl::name)
    }
    /// The name of a channel, if the id resolves.
    pub fn channel_name(&self, id: ChannelId) -> Option<&str> {
        self.channels.get(id.index()).map(ChannelDecl::name)
    }

    // ── derived facts ───────────────────────────────────────────────────

    /// Counts of everything, for summaries.
    pub fn stats(&self) -> Stats {
        let mut s = Stats {
            automata: self.automata.len(),
            variables: self.vars.len(),
            constants: self.consts.len(),
            clocks: self.clocks.len(),
            channels: self.channels.len(),
            ..Stats::default()
        };
        for a in &self.automata {
            s.locations += a.location_count();
            s.branchpoints += a.branchpoint_count();
            s.edges += a.edge_count();
        }
        s
    }

    /// The clocks owned by each automaton, indexed by [`AutomatonId`] (one pass
    /// over the clocks). Clocks without a valid owner are left out.
    ///
    /// ```
    /// use plp_core::ir::{Network, Origin};
    /// let mut net = Network::new();
    /// let a = net.add_automaton("A", Origin::Other(String::new()));
    /// let t = net.add_clock_owned("t_A", a);
    /// net.add_clock("global_time");
    /// assert_eq!(net.clocks_by_owner(), vec![vec![t]]);
    /// ```
    pub fn clocks_by_owner(&self) -> Vec<Vec<ClockId>> {
        let mut out = vec![Vec::new(); self.automata.len()];
        for (i, c) in self.clocks.iter().enumerate() {
            if let Some(list) = c.owner.and_then(|o| out.get_mut(o.index())) {
                list.push(ClockId::from_index(i));
            }
        }
        out
    }

    /// Whether any variable is a `double` (then symbolic analysis does not apply).
    pub fn uses_doubles(&self) -> bool {
        self.vars
            .iter()
            .any(|v| matches!(v.kind, VarKind::Double { .. }))
    }
}

#[cfg(test)]
mod tests;
