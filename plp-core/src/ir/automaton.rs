//! Automata: locations, branchpoints and edges, with their labels (guards,
//! synchronisations, updates, probability weights, invariants, exponential
//! rates).
//!
//! Semantics are UPPAAL's (`uppaal-format.md` §2.5, §3, §4):
//! - a **normal** location lets time pass within its invariant; when it has no
//!   invariant, UPPAAL-SMC draws the delay from an exponential distribution with
//!   the location's [`Rate`] (validation requires a rate there);
//! - **urgent** and **committed** locations let no time pass; a committed
//!   location also forces the next transition to leave some committed location;
//! - an edge into a [`Branchpoint`] carries the guard, sync and updates; the
//!   edges leaving it carry only a positive integer weight and updates, and one
//!   of them is taken with probability weight / sum of weights;
//! - updates run **in order** (`x = 1, y = 2 * x` sets `y` to 2);
//! - every channel is broadcast: a `c!` edge fires with all enabled `c?` edges,
//!   whose updates run after the sender's, in automaton order.

use crate::hash::HashMap;
use std::borrow::Cow;
use std::sync::{Arc, OnceLock};

use serde::{Deserialize, Serialize};

use super::{
    AutomatonId, BranchpointId, ChannelId, ClockId, EdgeId, Expr, LocationId, LocationOrigin,
    Origin, Renaming, VarId,
};

/// How time behaves in a location.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LocationKind {
    /// Time may pass (within the invariant).
    #[default]
    Normal,
    /// No time passes (`<urgent/>`).
    Urgent,
    /// No time passes and the next transition leaves a committed location (`<committed/>`).
    Committed,
}

/// An exponential rate `num / den` (positive integers), the `exponentialrate`
/// label of an unbounded location, printed `num:den` (or `num` when `den` is 1).
///
/// ```
/// use plp_core::ir::Rate;
/// assert_eq!(Rate::new(3, 1000).to_string(), "3:1000");
/// assert_eq!(Rate::new(2, 1).to_string(), "2");
/// assert_eq!(Rate::new(3, 1000).value(), 0.003);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Rate {
    /// Numerator, > 0.
    pub num: u64,
    /// Denominator, > 0.
    pub den: u64,
}

impl Rate {
    /// The rate `num / den`.
    pub fn new(num: u64, den: u64) -> Rate {
        Rate { num, den }
    }
    /// The rate as a double (events per tick).
    pub fn value(self) -> f64 {
        self.num as f64 / self.den as f64
    }
}

impl std::fmt::Display for Rate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}:{}", self.num, self.den)
        }
    }
}

/// A location.
///
/// ```
/// use plp_core::ir::{Location, LocationKind, LocationOrigin, Rate};
/// let l = Location::normal("wait").with_rate(Rate::new(1, 1)).with_origin(LocationOrigin::role("wait"));
/// assert_eq!((l.name(), l.kind), ("wait", LocationKind::Normal));
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Location {
    /// The name; the translation's fixed names (`wait`, `start`, …) are
    /// literals and cost no allocation.
    name: Cow<'static, str>,
    /// Normal, urgent or committed.
    pub kind: LocationKind,
    /// A conjunction of clock upper bounds `t <= e` / `t < e`, or none.
    pub invariant: Option<Expr>,
    /// The exponential rate of the delay where time is unbounded.
    pub rate: Option<Rate>,
    /// What the location stands for.
    #[serde(default)]
    pub origin: LocationOrigin,
}

impl Location {
    /// A location of any kind.
    pub fn new(name: impl Into<Cow<'static, str>>, kind: LocationKind) -> Location {
        Location {
            name: name.into(),
            kind,
            invariant: None,
            rate: None,
            origin: LocationOrigin::default(),
        }
    }
    /// A normal location.
    pub fn normal(name: impl Into<Cow<'static, str>>) -> Location {
        Location::new(name, LocationKind::Normal)
    }
    /// An urgent location.
    pub fn urgent(name: impl Into<Cow<'static, str>>) -> Location {
        Location::new(name, LocationKind::Urgent)
    }
    /// A committed location.
    pub fn committed(name: impl Into<Cow<'static, str>>) -> Location {
        Location::new(name, LocationKind::Committed)
    }
    /// The same location with an invariant.
    pub fn with_invariant(mut self, invariant: Expr) -> Location {
        self.invariant = Some(invariant);
        self
    }
    /// The same location with an exponential rate.
    pub fn with_rate(mut self, rate: Rate) -> Location {
        self.rate = Some(rate);
        self
    }
    /// The same location with an origin.
    pub fn with_origin(mut self, origin: LocationOrigin) -> Location {
        self.origin = origin;
        self
    }
    /// The location's name (unique in its automaton).
    pub fn name(&self) -> &str {
        &self.name
    }
}

/// A probabilistic branchpoint (unnamed in UPPAAL; the origin names its role).
///
/// ```
/// use plp_core::ir::{Branchpoint, LocationOrigin};
/// let b = Branchpoint::new().with_origin(LocationOrigin::role("choose"));
/// assert_eq!(b.origin.role, "choose");
/// ```
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Branchpoint {
    /// What the branchpoint stands for.
    #[serde(default)]
    pub origin: LocationOrigin,
}

impl Branchpoint {
    /// A branchpoint without origin.
    pub fn new() -> Branchpoint {
        Branchpoint::default()
    }
    /// The same branchpoint with an origin.
    pub fn with_origin(mut self, origin: LocationOrigin) -> Branchpoint {
        self.origin = origin;
        self
    }
}

/// The source or target of an edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Node {
    /// A location.
    Location(LocationId),
    /// A branchpoint.
    Branchpoint(BranchpointId),
}

impl From<LocationId> for Node {
    fn from(l: LocationId) -> Node {
        Node::Location(l)
    }
}

impl From<BranchpointId> for Node {
    fn from(b: BranchpointId) -> Node {
        Node::Branchpoint(b)
    }
}

/// Sending (`!`) or receiving (`?`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SyncDir {
    /// `c!`
    Send,
    /// `c?`
    Recv,
}

/// A synchronisation on a broadcast channel, `c!` / `c?` or `c[i]!` / `c[i]?`.
///
/// ```
/// use plp_core::ir::{Expr, Network, Sync};
/// let mut net = Network::new();
/// let start = net.add_channel_array("start", 3);
/// assert_eq!(Sync::recv(start).at(Expr::int(2)).to_uppaal(&net), "start[2]?");
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sync {
    /// The channel or channel array.
    pub channel: ChannelId,
    /// The element of a channel array (an int expression); `None` for a single channel.
    pub index: Option<Expr>,
    /// Send or receive.
    pub dir: SyncDir,
}

impl Sync {
    /// `c!`
    pub fn send(channel: ChannelId) -> Sync {
        Sync {
            channel,
            index: None,
            dir: SyncDir::Send,
        }
    }
    /// `c?`
    pub fn recv(channel: ChannelId) -> Sync {
        Sync {
            channel,
            index: None,
            dir: SyncDir::Recv,
        }
    }
    /// The same sync on element `index` of a channel array.
    pub fn at(mut self, index: Expr) -> Sync {
        self.index = Some(index);
        self
    }
}

/// The target of an assignment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LValue {
    /// A scalar variable.
    Var(VarId),
    /// An array element `a[i]`.
    Elem(VarId, Expr),
}

impl LValue {
    /// The variable written.
    pub fn var(&self) -> VarId {
        match self {
            LValue::Var(v) | LValue::Elem(v, _) => *v,
        }
    }
}

/// One update of an edge.
///
/// ```
/// use plp_core::ir::{Expr, Network, Update, updates_to_uppaal};
/// let mut net = Network::new();
/// let d = net.add_double("d", 0.0);
/// let t = net.add_clock("t");
/// let ups = [
///     Update::assign(d, Expr::random_normal(Expr::int(100), Expr::int(5))),
///     Update::reset(t),
/// ];
/// assert_eq!(updates_to_uppaal(&ups, &net), "d = random_normal(100, 5), t = 0");
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Update {
    /// `x = e` or `a[i] = e` (bool, int or double target; `random*` allowed in `e`).
    Assign {
        /// What is written.
        target: LValue,
        /// The value.
        value: Expr,
    },
    /// `t = e`: a clock reset to a non-negative int value.
    Reset {
        /// The clock.
        clock: ClockId,
        /// The new value (an int expression, usually `0`).
        value: Expr,
    },
}

impl Update {
    /// `x = e`
    pub fn assign(var: VarId, value: Expr) -> Update {
        Update::Assign {
            target: LValue::Var(var),
            value,
        }
    }
    /// `a[i] = e`
    pub fn assign_elem(array: VarId, index: Expr, value: Expr) -> Update {
        Update::Assign {
            target: LValue::Elem(array, index),
            value,
        }
    }
    /// `t = 0`
    pub fn reset(clock: ClockId) -> Update {
        Update::Reset {
            clock,
            value: Expr::Int(0),
        }
    }
    /// `t = value`
    pub fn reset_to(clock: ClockId, value: Expr) -> Update {
        Update::Reset { clock, value }
    }
}

/// An edge (`<transition>`).
///
/// ```
/// use plp_core::ir::{Edge, LocationId, Node};
/// let e = Edge::new(LocationId(0), LocationId(1));
/// assert_eq!(e.source, Node::Location(LocationId(0)));
/// assert!(e.guard.is_none() && e.sync.is_none() && e.updates.is_empty() && e.weight.is_none());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Edge {
    /// Where the edge starts.
    pub source: Node,
    /// Where it ends.
    pub target: Node,
    /// The guard (clock constraints conjoined with a data condition), or none (`true`).
    pub guard: Option<Expr>,
    /// The synchronisation, if any.
    pub sync: Option<Sync>,
    /// Updates, run in order.
    pub updates: Vec<Update>,
    /// The probability weight; present exactly on edges leaving a branchpoint.
    pub weight: Option<u64>,
}

impl Edge {
    /// An edge without labels.
    pub fn new(source: impl Into<Node>, target: impl Into<Node>) -> Edge {
        Edge {
            source: source.into(),
            target: target.into(),
            guard: None,
            sync: None,
            updates: Vec::new(),
            weight: None,
        }
    }
    /// The same edge with a guard.
    pub fn with_guard(mut self, guard: Expr) -> Edge {
        self.guard = Some(guard);
        self
    }
    /// The same edge with a synchronisation.
    pub fn with_sync(mut self, sync: Sync) -> Edge {
        self.sync = Some(sync);
        self
    }
    /// The same edge with one more update (run after the earlier ones).
    pub fn with_update(mut self, update: Update) -> Edge {
        self.updates.push(update);
        self
    }
    /// The same edge with a probability weight.
    pub fn with_weight(mut self, weight: u64) -> Edge {
        self.weight = Some(weight);
        self
    }
}

/// One automaton (an UPPAAL process).
///
/// Built with [`Automaton::add_location`], [`Automaton::add_branchpoint`],
/// [`Automaton::add_edge`] and [`Automaton::set_initial`]; ids are indices into
/// [`Automaton::locations`], [`Automaton::branchpoints`], [`Automaton::edges`].
///
/// ```
/// use plp_core::ir::{Automaton, Edge, Location, Origin};
/// let mut a = Automaton::new("P", Origin::Plp { name: "P".into() });
/// let w = a.add_location(Location::urgent("wait"));
/// let d = a.add_location(Location::normal("done"));
/// a.set_initial(w);
/// a.add_edge(Edge::new(w, d));
/// assert_eq!(a.location_by_name("done"), Some(d));
/// assert_eq!(a.initial(), Some(w));
/// ```
#[derive(Debug, Clone)]
pub struct Automaton {
    name: String,
    origin: Origin,
    /// Its own tables; for an instance, its base's (shared).
    tables: Arc<Tables>,
    /// Set for an instance of another automaton.
    instance: Option<Box<Instance>>,
}

/// What an automaton holds besides its name and origin: what an instance
/// shares with its base.
#[derive(Debug, Clone, Default)]
struct Tables {
    locations: Vec<Location>,
    branchpoints: Vec<Branchpoint>,
    edges: Vec<Edge>,
    initial: Option<LocationId>,
    /// Name → location, built on first look-up in large automata.
    index: OnceLock<HashMap<Cow<'static, str>, LocationId>>,
}

impl Tables {
    /// These tables with the globals renamed.
    fn renamed(&self, renaming: &Renaming) -> Tables {
        let mut t = Tables {
            locations: self.locations.clone(),
            branchpoints: self.branchpoints.clone(),
            edges: self.edges.clone(),
            initial: self.initial,
            index: OnceLock::new(),
        };
        t.locations.iter_mut().for_each(|l| renaming.location(l));
        t.edges.iter_mut().for_each(|e| renaming.edge(e));
        t
    }
}

/// An instance: the base it shares its tables with, its renaming, and its
/// own renamed tables once they are read.
#[derive(Debug, Clone)]
struct Instance {
    base: AutomatonId,
    renaming: Renaming,
    renamed: OnceLock<Box<Tables>>,
}

impl PartialEq for Automaton {
    fn eq(&self, other: &Automaton) -> bool {
        self.name == other.name
            && self.origin == other.origin
            && self.locations() == other.locations()
            && self.branchpoints() == other.branchpoints()
            && self.edges() == other.edges()
            && self.initial() == other.initial()
    }
}

/// The serialised form of an automaton (an instance is written as the
/// automaton it stands for).
#[derive(Serialize)]
struct AutomatonOut<'a> {
    name: &'a str,
    origin: &'a Origin,
    locations: &'a [Location],
    branchpoints: &'a [Branchpoint],
    edges: &'a [Edge],
    initial: Option<LocationId>,
}

/// The serialised form of an automaton, read.
#[derive(Deserialize)]
struct AutomatonIn {
    name: String,
    origin: Origin,
    locations: Vec<Location>,
    #[serde(default)]
    branchpoints: Vec<Branchpoint>,
    edges: Vec<Edge>,
    initial: Option<LocationId>,
}

impl Serialize for Automaton {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        AutomatonOut {
            name: &self.name,
            origin: &self.origin,
            locations: self.locations(),
            branchpoints: self.branchpoints(),
            edges: self.edges(),
            initial: self.initial(),
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for Automaton {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Automaton, D::Error> {
        let a = AutomatonIn::deserialize(d)?;
        Ok(Automaton {
            name: a.name,
            origin: a.origin,
            tables: Arc::new(Tables {
                locations: a.locations,
                branchpoints: a.branchpoints,
                edges: a.edges,
                initial: a.initial,
                index: OnceLock::new(),
            }),
            instance: None,
        })
    }
}

/// Moves a table with spare capacity into one of its exact size.
///
/// `Vec::shrink_to_fit` asks the allocator to shrink in place, and an
/// allocator may keep the block when the new size is not much smaller (with
/// mimalloc: at least half); a new allocation of the exact size frees it.
///
/// A table whose spare room is at most 1/64 of its length is left as it
/// is: a large automaton that reserved its size beforehand (give or take a
/// few items) would otherwise be held twice, for the moment of the copy, to
/// give back almost nothing.
pub(super) fn exact<T>(v: &mut Vec<T>) {
    if (v.capacity() - v.len()) * 64 > v.len() {
        let mut fit = Vec::with_capacity(v.len());
        fit.append(v);
        *v = fit;
    }
}

/// Automata with at most this many locations are searched linearly by name.
const LINEAR_LOOKUP: usize = 16;

impl Automaton {
    /// An empty automaton.
    pub fn new(name: impl Into<String>, origin: Origin) -> Automaton {
        Automaton {
            name: name.into(),
            origin,
            tables: Arc::new(Tables::default()),
            instance: None,
        }
    }

    /// The tables as they are read: an instance's renamed ones (built on the
    /// first read).
    fn tables(&self) -> &Tables {
        match &self.instance {
            None => &self.tables,
            Some(i) => i
                .renamed
                .get_or_init(|| Box::new(self.tables.renamed(&i.renaming))),
        }
    }

    /// The tables to change: an instance becomes an automaton of its own
    /// first, and tables shared with instances are copied.
    fn tables_mut(&mut self) -> &mut Tables {
        if let Some(i) = self.instance.take() {
            let Instance {
                renaming, renamed, ..
            } = *i;
            let own = renamed
                .into_inner()
                .map_or_else(|| self.tables.renamed(&renaming), |t| *t);
            self.tables = Arc::new(own);
        }
        Arc::make_mut(&mut self.tables)
    }

    /// Makes this automaton an instance of `base` (automaton `base_id` of
    /// the network): its tables become `base`'s, read through `renaming`.
    /// The caller vouches that `base` with `renaming` applied is this
    /// automaton (as [`alike`](super::alike) finds); its name and origin
    /// stay. A `base` that is an instance itself is not shared (the automaton
    /// is left as it is).
    pub(crate) fn share_tables_of(
        &mut self,
        base: &Automaton,
        base_id: AutomatonId,
        renaming: Renaming,
    ) {
        if base.instance.is_some() {
            return;
        }
        self.tables = Arc::clone(&base.tables);
        self.instance = Some(Box::new(Instance {
            base: base_id,
            renaming,
            renamed: OnceLock::new(),
        }));
    }

    /// For an instance, the automaton of the network whose tables it shares
    /// and the renaming of that automaton's globals to its own. (That
    /// automaton may have been changed since; [`Network::base_of`]
    /// answers only while it has not.)
    ///
    /// [`Network::base_of`]: super::Network::base_of
    pub fn instance_of(&self) -> Option<(AutomatonId, &Renaming)> {
        self.instance.as_deref().map(|i| (i.base, &i.renaming))
    }

    /// This automaton with tables of its own: itself, unless it is an
    /// instance whose renamed tables are not built yet; then a copy with
    /// them, built for the caller and not kept. A reader that goes through
    /// many instances once each (the UPPAAL writer) holds one set of renamed
    /// tables at a time this way, not all of them.
    ///
    /// ```
    /// let system = plp_core::reference::benchmarks::sequence(3).expect("builds");
    /// let net = plp_core::translate::translate(&system).expect("translates").network;
    /// let second = &net.automata()[1];
    /// assert!(second.instance_of().is_some());
    /// let own = second.standalone();
    /// assert!(own.instance_of().is_none());
    /// assert_eq!(*own, *second);
    /// ```
    pub fn standalone(&self) -> Cow<'_, Automaton> {
        match &self.instance {
            Some(i) if i.renamed.get().is_none() => Cow::Owned(Automaton {
                name: self.name.clone(),
                origin: self.origin.clone(),
                tables: Arc::new(self.tables.renamed(&i.renaming)),
                instance: None,
            }),
            _ => Cow::Borrowed(self),
        }
    }

    /// Whether both automata read the same tables (one is an instance of
    /// the other, or both of a third, and none was changed since).
    pub(crate) fn shares_tables_with(&self, other: &Automaton) -> bool {
        Arc::ptr_eq(&self.tables, &other.tables)
    }

    /// The automaton's (process) name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// What the automaton was translated from.
    pub fn origin(&self) -> &Origin {
        &self.origin
    }
    /// Changes the origin.
    pub fn set_origin(&mut self, origin: Origin) {
        self.origin = origin;
    }
    /// The locations, indexed by [`LocationId`].
    pub fn locations(&self) -> &[Location] {
        &self.tables().locations
    }
    /// The branchpoints, indexed by [`BranchpointId`].
    pub fn branchpoints(&self) -> &[Branchpoint] {
        &self.tables().branchpoints
    }
    /// The edges, indexed by [`EdgeId`], in document order.
    pub fn edges(&self) -> &[Edge] {
        &self.tables().edges
    }
    /// The initial location (`None` until [`Automaton::set_initial`]; validation requires one).
    pub fn initial(&self) -> Option<LocationId> {
        self.tables.initial
    }
    /// How many locations there are (an instance's renamed tables are not built).
    pub fn location_count(&self) -> usize {
        self.tables.locations.len()
    }
    /// How many branchpoints there are (an instance's renamed tables are not built).
    pub fn branchpoint_count(&self) -> usize {
        self.tables.branchpoints.len()
    }
    /// How many edges there are (an instance's renamed tables are not built).
    pub fn edge_count(&self) -> usize {
        self.tables.edges.len()
    }
    /// The names of the locations, in [`LocationId`] order (an instance's
    /// renamed tables are not built).
    pub fn location_names(&self) -> impl ExactSizeIterator<Item = &str> {
        self.tables.locations.iter().map(Location::name)
    }

    /// Adds a location.
    pub fn add_location(&mut self, location: Location) -> LocationId {
        let t = self.tables_mut();
        let id = LocationId::from_index(t.locations.len());
        if let Some(map) = t.index.get_mut() {
            map.entry(location.name.clone()).or_insert(id);
        }
        t.locations.push(location);
        id
    }
    /// Adds a branchpoint.
    pub fn add_branchpoint(&mut self, branchpoint: Branchpoint) -> BranchpointId {
        let t = self.tables_mut();
        let id = BranchpointId::from_index(t.branchpoints.len());
        t.branchpoints.push(branchpoint);
        id
    }
    /// Adds an edge.
    pub fn add_edge(&mut self, edge: Edge) -> EdgeId {
        let t = self.tables_mut();
        let id = EdgeId::from_index(t.edges.len());
        t.edges.push(edge);
        id
    }
    /// Makes room for `locations` more locations and `edges` more edges (a
    /// large automaton whose size is known beforehand then grows its tables
    /// without copying them).
    pub fn reserve(&mut self, locations: usize, edges: usize) {
        let t = self.tables_mut();
        t.locations.reserve_exact(locations);
        t.edges.reserve_exact(edges);
    }
    /// Gives back the spare capacity of the tables (a network holds
    /// many automata, built by pushing one item at a time). Tables shared
    /// with instances are left as they are.
    pub(crate) fn shrink_to_fit(&mut self) {
        if self.instance.is_some() {
            return;
        }
        let Some(t) = Arc::get_mut(&mut self.tables) else {
            return;
        };
        exact(&mut t.locations);
        exact(&mut t.branchpoints);
        exact(&mut t.edges);
        for e in &mut t.edges {
            exact(&mut e.updates);
        }
    }
    /// Sets the initial location.
    pub fn set_initial(&mut self, location: LocationId) {
        self.tables_mut().initial = Some(location);
    }

    /// One location.
    pub fn location(&self, id: LocationId) -> Option<&Location> {
        self.locations().get(id.index())
    }
    /// One location, to set its invariant, rate or origin.
    pub fn location_mut(&mut self, id: LocationId) -> Option<&mut Location> {
        self.tables_mut().locations.get_mut(id.index())
    }
    /// One branchpoint.
    pub fn branchpoint(&self, id: BranchpointId) -> Option<&Branchpoint> {
        self.branchpoints().get(id.index())
    }
    /// One edge.
    pub fn edge(&self, id: EdgeId) -> Option<&Edge> {
        self.edges().get(id.index())
    }
    /// One edge, to change its labels.
    pub fn edge_mut(&mut self, id: EdgeId) -> Option<&mut Edge> {
        self.tables_mut().edges.get_mut(id.index())
    }

    /// The location with this name (the first one if duplicated).
    ///
    /// Small automata are searched linearly; larger ones build a hash index on
    /// the first look-up, kept up to date by [`Automaton::add_location`]. An
    /// instance looks up its base's names (they are its own).
    pub fn location_by_name(&self, name: &str) -> Option<LocationId> {
        let t = &*self.tables;
        if t.locations.len() <= LINEAR_LOOKUP && t.index.get().is_none() {
            return t
                .locations
                .iter()
                .position(|l| l.name == name)
                .map(LocationId::from_index);
        }
        let map = t.index.get_or_init(|| {
            let mut m = crate::hash::map_with_capacity(t.locations.len());
            for (i, l) in t.locations.iter().enumerate() {
                m.entry(l.name.clone()).or_insert(LocationId::from_index(i));
            }
            m
        });
        map.get(name).copied()
    }

    /// The name of a node, for messages: the location's name, or `_bp<i>`.
    pub fn node_name(&self, node: Node) -> String {
        match node {
            Node::Location(l) => self
                .tables
                .locations
                .get(l.index())
                .map_or_else(|| format!("?{l}"), |l| l.name.to_string()),
            Node::Branchpoint(b) => format!("_{b}"),
        }
    }

    /// The outgoing edges of every location and branchpoint (one pass).
    pub fn adjacency(&self) -> Adjacency {
        Adjacency::new(self)
    }
}

/// Outgoing edges per location and branchpoint, in compressed-row form: built
/// once in O(edges), then each look-up is a slice.
///
/// Edges whose source does not resolve are left out.
///
/// ```
/// use plp_core::ir::{Automaton, Branchpoint, Edge, EdgeId, Location, Origin};
/// let mut a = Automaton::new("P", Origin::Other(String::new()));
/// let l = a.add_location(Location::normal("l"));
/// let b = a.add_branchpoint(Branchpoint::new());
/// let e0 = a.add_edge(Edge::new(l, b));
/// let e1 = a.add_edge(Edge::new(b, l).with_weight(1));
/// let e2 = a.add_edge(Edge::new(b, l).with_weight(2));
/// let adj = a.adjacency();
/// assert_eq!(adj.from_location(l), &[e0]);
/// assert_eq!(adj.from_branchpoint(b), &[e1, e2]);
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Adjacency {
    /// `offsets[n]..offsets[n + 1]` are the edges of node `n` (locations first, then branchpoints).
    offsets: Vec<u32>,
    edges: Vec<EdgeId>,
    locations: usize,
}

impl Adjacency {
    fn new(a: &Automaton) -> Adjacency {
        let a = a.tables();
        let nl = a.locations.len();
        let n = nl + a.branchpoints.len();
        let slot = |node: Node| -> Option<usize> {
            match node {
                Node::Location(l) if l.index() < nl => Some(l.index()),
                Node::Branchpoint(b) if b.index() < a.branchpoints.len() => Some(nl + b.index()),
                _ => None,
            }
        };
        let mut counts = vec![0u32; n + 1];
        for e in &a.edges {
            if let Some(s) = slot(e.source) {
                counts[s + 1] += 1;
            }
        }
        for i in 0..n {
            counts[i + 1] += counts[i];
        }
        let mut fill = counts.clone();
        let mut edges = vec![EdgeId(0); counts[n] as usize];
        for (i, e) in a.edges.iter().enumerate() {
            if let Some(s) = slot(e.source) {
                edges[fill[s] as usize] = EdgeId::from_index(i);
                fill[s] += 1;
            }
        }
        Adjacency {
            offsets: counts,
            edges,
            locations: nl,
        }
    }

    fn range(&self, slot: usize) -> &[EdgeId] {
        match (self.offsets.get(slot), self.offsets.get(slot + 1)) {
            (Some(&s), Some(&e)) => &self.edges[s as usize..e as usize],
            _ => &[],
        }
    }

    /// The edges leaving a location, in document order.
    pub fn from_location(&self, l: LocationId) -> &[EdgeId] {
        if l.index() >= self.locations {
            return &[];
        }
        self.range(l.index())
    }

    /// The edges leaving a branchpoint, in document order.
    pub fn from_branchpoint(&self, b: BranchpointId) -> &[EdgeId] {
        self.range(self.locations + b.index())
    }

    /// The edges leaving a node.
    pub fn from_node(&self, n: Node) -> &[EdgeId] {
        match n {
            Node::Location(l) => self.from_location(l),
            Node::Branchpoint(b) => self.from_branchpoint(b),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shrinking_leaves_every_table_at_its_exact_size_and_content() {
        let mut a = Automaton::new("A", Origin::Plp { name: "A".into() });
        let mut ids = Vec::new();
        for i in 0..9 {
            ids.push(a.add_location(Location::normal(format!("l{i}"))));
        }
        a.add_branchpoint(Branchpoint::new());
        for w in ids.windows(2) {
            let mut e = Edge::new(w[0], w[1]);
            e.updates.reserve(4);
            e.updates.push(Update::reset(ClockId(0)));
            a.add_edge(e);
        }
        // A deep copy (a clone would share the tables, which are then left
        // as they are).
        let before =
            serde_json::from_str::<Automaton>(&serde_json::to_string(&a).expect("serialises"))
                .expect("deserialises");
        a.shrink_to_fit();
        assert_eq!(a, before);
        assert_eq!(a.tables.locations.capacity(), 9);
        assert_eq!(a.tables.branchpoints.capacity(), 1);
        assert_eq!(a.tables.edges.capacity(), 8);
        assert!(a.tables.edges.iter().all(|e| e.updates.capacity() == 1));
        assert_eq!(a.location_by_name("l8"), Some(ids[8]));
    }

    #[test]
    fn a_large_table_reserved_almost_to_size_is_not_copied() {
        let mut a = Automaton::new("L", Origin::Plp { name: "L".into() });
        a.reserve(6408, 9608);
        for i in 0..6400 {
            a.add_location(Location::normal(format!("l{i}")));
        }
        for i in 0..9600 {
            a.add_edge(Edge::new(LocationId(i % 6400), LocationId((i + 1) % 6400)));
        }
        let (locations, edges) = (a.tables.locations.as_ptr(), a.tables.edges.as_ptr());
        a.shrink_to_fit();
        // Spare room of 8 in 6,400 (and 9,600): kept, not copied.
        assert_eq!(
            (a.tables.locations.as_ptr(), a.tables.locations.capacity()),
            (locations, 6408)
        );
        assert_eq!(
            (a.tables.edges.as_ptr(), a.tables.edges.capacity()),
            (edges, 9608)
        );
        // Spare room above 1/64 of the length: copied to size.
        Arc::get_mut(&mut a.tables)
            .expect("not shared")
            .locations
            .reserve_exact(200);
        a.shrink_to_fit();
        assert_eq!(a.tables.locations.capacity(), 6400);
        assert_eq!(a.location_by_name("l6399"), Some(LocationId(6399)));
    }
}
