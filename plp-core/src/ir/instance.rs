//! Instances: automata that are another automaton of the network with its
//! globals renamed.
//!
//! A system of many alike components (a PLP per step of a long script)
//! translates to many automata that differ only in the globals they use:
//! each PLP has its own status variable, clock and channels. An
//! [`Automaton`] can be an **instance** of such a *base*: it shares the
//! base's tables (locations, branchpoints, edges) and holds a [`Renaming`]
//! of the base's globals to its own, so that a network of 90,000 alike
//! automata holds one set of tables, not 90,000.
//!
//! An instance is the automaton it stands for in every respect: its
//! [`Automaton::locations`], [`Automaton::edges`], … are the base's with
//! the globals renamed (built on the first such read, and kept), it
//! compares equal to that automaton, serialises as it, and becomes an
//! automaton of its own when changed. Readers that only need what the
//! renaming leaves alone (names, kinds, sizes: [`Automaton::location_names`],
//! [`Automaton::location_count`], …) or that work per group of alike
//! automata (the UPPAAL writer's shared templates, validation) read the base
//! and never build the renamed tables; a reader that goes through each
//! instance once (the writer's unshared templates) reads a copy that is not
//! kept ([`Automaton::standalone`]).
//!
//! [`alike`] decides whether two automata are one with its globals renamed:
//! their tables are walked in lockstep, field by field, and a global of the
//! first must always meet the same global of the second and no other global
//! of the first may meet it (a bijection), with declarations of the same type
//! (the same `int` range or array length, both clocks owned by their own
//! automaton or by the same one, channel arrays of the same length).
//! Constants, literals, names, kinds, rates and weights must be equal, and
//! so must the roles of the location origins; their elements (the model
//! element a location stands for, such as the PLP a launcher runs) may be
//! renamed too, each element of the first always meeting the same element
//! of the second. Readers that show origins (the writer's comments) tell an
//! instance whose renaming changes elements apart from its base with
//! [`Renaming::renames_elements`].

use super::{
    Automaton, AutomatonId, ChannelId, ClockId, Declarations, Edge, Expr, GlobalName, LValue,
    Location, LocationId, Network, Sync, Update, VarId, VarKind,
};

/// The globals of an instance: each global its base refers to, with the one
/// the instance refers to in its place, in the order the base first refers to
/// them (locations, then edges).
///
/// ```
/// use plp_core::ir::{GlobalName, Renaming, VarId};
/// let r = Renaming::new(vec![(GlobalName::Var(VarId(0)), GlobalName::Var(VarId(7)))]);
/// assert_eq!(r.get(GlobalName::Var(VarId(0))), GlobalName::Var(VarId(7)));
/// // A global the base does not use is left as it is.
/// assert_eq!(r.get(GlobalName::Var(VarId(3))), GlobalName::Var(VarId(3)));
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Renaming {
    pairs: Box<[(GlobalName, GlobalName)]>,
    /// Location-origin elements that differ: (base element, instance element).
    elements: Box<[(Box<str>, Box<str>)]>,
}

impl Renaming {
    /// The renaming of these pairs (base global, instance global).
    pub fn new(pairs: Vec<(GlobalName, GlobalName)>) -> Renaming {
        Renaming {
            pairs: pairs.into_boxed_slice(),
            elements: Box::default(),
        }
    }
    /// This renaming, which also renames the elements of location origins:
    /// pairs (base element, instance element); an element met in no pair
    /// is left as it is.
    ///
    /// ```
    /// use plp_core::ir::Renaming;
    /// let r = Renaming::new(Vec::new()).with_elements(vec![("arm".into(), "leg".into())]);
    /// assert!(r.renames_elements());
    /// assert_eq!(r.element("arm"), "leg");
    /// assert_eq!(r.element("head"), "head");
    /// assert!(!Renaming::new(Vec::new()).renames_elements());
    /// ```
    pub fn with_elements(mut self, elements: Vec<(Box<str>, Box<str>)>) -> Renaming {
        self.elements = elements
            .into_iter()
            .filter(|(b, i)| b != i)
            .collect::<Vec<_>>()
            .into_boxed_slice();
        self
    }
    /// The pairs (base global, instance global), in the base's order of
    /// first reference.
    pub fn pairs(&self) -> &[(GlobalName, GlobalName)] {
        &self.pairs
    }
    /// The location-origin elements this renaming changes: pairs (base
    /// element, instance element), in the base's order of first use.
    pub fn elements(&self) -> &[(Box<str>, Box<str>)] {
        &self.elements
    }
    /// Whether some location origin of the instance names another element
    /// than its base's: an instance that reads the same as its base only
    /// where origins are left out.
    pub fn renames_elements(&self) -> bool {
        !self.elements.is_empty()
    }
    /// The element an instance's location origin names where its base's
    /// names `e`.
    pub fn element<'a>(&'a self, e: &'a str) -> &'a str {
        self.renamed_element(e).unwrap_or(e)
    }
    /// The instance's element where its base's is `e`, if the renaming
    /// changes `e`.
    fn renamed_element(&self, e: &str) -> Option<&str> {
        self.elements
            .iter()
            .find(|(b, _)| &**b == e)
            .map(|(_, i)| &**i)
    }
    /// What the instance refers to where the base refers to `g`.
    pub fn get(&self, g: GlobalName) -> GlobalName {
        self.pairs
            .iter()
            .find(|(b, _)| *b == g)
            .map_or(g, |&(_, i)| i)
    }
    fn var(&self, v: VarId) -> VarId {
        match self.get(GlobalName::Var(v)) {
            GlobalName::Var(w) => w,
            _ => v,
        }
    }
    fn clock(&self, c: ClockId) -> ClockId {
        match self.get(GlobalName::Clock(c)) {
            GlobalName::Clock(d) => d,
            _ => c,
        }
    }
    fn channel(&self, c: ChannelId) -> ChannelId {
        match self.get(GlobalName::Channel(c)) {
            GlobalName::Channel(d) => d,
            _ => c,
        }
    }

    /// Renames the globals of a location.
    pub(super) fn location(&self, l: &mut Location) {
        if let Some(e) = &mut l.invariant {
            self.expr(e);
        }
        if let Some(e) = &mut l.origin.element
            && let Some(i) = self.renamed_element(e)
        {
            *e = i.to_owned();
        }
    }
    /// Renames the globals of an edge.
    pub(super) fn edge(&self, e: &mut Edge) {
        if let Some(g) = &mut e.guard {
            self.expr(g);
        }
        if let Some(s) = &mut e.sync {
            s.channel = self.channel(s.channel);
            if let Some(i) = &mut s.index {
                self.expr(i);
            }
        }
        for u in &mut e.updates {
            match u {
                Update::Assign { target, value } => {
                    match target {
                        LValue::Var(v) => *v = self.var(*v),
                        LValue::Elem(v, i) => {
                            *v = self.var(*v);
                            self.expr(i);
                        }
                    }
                    self.expr(value);
                }
                Update::Reset { clock, value } => {
                    *clock = self.clock(*clock);
                    self.expr(value);
                }
            }
        }
    }
    fn expr(&self, e: &mut Expr) {
        match e {
            Expr::Bool(_) | Expr::Int(_) | Expr::Double(_) | Expr::Const(_) => {}
            Expr::Var(v) => *v = self.var(*v),
            Expr::Elem(v, i) => {
                *v = self.var(*v);
                self.expr(i);
            }
            Expr::Clock(c) => *c = self.clock(*c),
            Expr::Unary(_, a) => self.expr(a),
            Expr::Binary(_, a, b) => {
                self.expr(a);
                self.expr(b);
            }
            Expr::Cond(parts) => {
                let (c, a, b) = &mut **parts;
                self.expr(c);
                self.expr(a);
                self.expr(b);
            }
            Expr::Call(_, args) => args.iter_mut().for_each(|a| self.expr(a)),
        }
    }
}

/// The renaming that turns automaton `base` (with id `base_id`) into
/// `other` (with id `other_id`), if `other` is `base` with its globals
/// renamed (see the [module documentation](self)); their names and origins
/// are not compared.
///
/// ```
/// use plp_core::ir::{alike, Automaton, AutomatonId, Edge, Expr, Location, Network, Origin, Update};
/// let mut net = Network::new();
/// let (x, y) = (net.add_int("x", 0, 3, 0), net.add_int("y", 0, 3, 1));
/// let z = net.add_int("z", 0, 9, 0);
/// let automaton = |name: &str, v| {
///     let mut a = Automaton::new(name, Origin::Other(String::new()));
///     let l = a.add_location(Location::normal("l"));
///     a.set_initial(l);
///     a.add_edge(Edge::new(l, l).with_update(Update::assign(v, Expr::int(1))));
///     a
/// };
/// let (ax, ay, az) = (automaton("A", x), automaton("B", y), automaton("C", z));
/// let ids = (AutomatonId(0), AutomatonId(1));
/// assert!(alike(&net, &ax, ids.0, &ay, ids.1).is_some());
/// // `z` has another range: not the same type of global.
/// assert!(alike(&net, &ax, ids.0, &az, ids.1).is_none());
/// ```
pub fn alike(
    net: &Network,
    base: &Automaton,
    base_id: AutomatonId,
    other: &Automaton,
    other_id: AutomatonId,
) -> Option<Renaming> {
    alike_in(&net.declarations(), base, base_id, other, other_id)
}

/// [`alike`], with the network's declarations.
fn alike_in<'a>(
    decls: &Declarations<'_>,
    base: &'a Automaton,
    base_id: AutomatonId,
    other: &'a Automaton,
    other_id: AutomatonId,
) -> Option<Renaming> {
    if base.location_count() != other.location_count()
        || base.branchpoint_count() != other.branchpoint_count()
        || base.edge_count() != other.edge_count()
        || base.initial() != other.initial()
    {
        return None;
    }
    let mut walk = Lockstep {
        decls,
        ids: (base_id, other_id),
        pairs: Vec::new(),
        elements: Vec::new(),
    };
    let same = base
        .locations()
        .iter()
        .zip(other.locations())
        .all(|(l, m)| walk.location(l, m))
        && base.branchpoints() == other.branchpoints()
        && base
            .edges()
            .iter()
            .zip(other.edges())
            .all(|(e, f)| walk.edge(e, f));
    same.then(|| {
        let elements = walk
            .elements
            .iter()
            .map(|&(b, i)| (Box::from(b), Box::from(i)))
            .collect();
        Renaming::new(walk.pairs).with_elements(elements)
    })
}

/// Two automata walked side by side, with the pairs of globals and of
/// location-origin elements met so far.
struct Lockstep<'d, 'n, 'a> {
    decls: &'d Declarations<'n>,
    ids: (AutomatonId, AutomatonId),
    pairs: Vec<(GlobalName, GlobalName)>,
    elements: Vec<(&'a str, &'a str)>,
}

impl<'a> Lockstep<'_, '_, 'a> {
    /// Whether origin element `x` (of the first) may stand for `y` (of the
    /// second): `x` met `y` before, or it meets its first.
    fn element(&mut self, x: Option<&'a str>, y: Option<&'a str>) -> bool {
        match (x, y) {
            (None, None) => true,
            (Some(x), Some(y)) => match self.elements.iter().find(|(a, _)| *a == x) {
                Some(&(_, b)) => b == y,
                None => {
                    self.elements.push((x, y));
                    true
                }
            },
            _ => false,
        }
    }

    /// Whether `x` (of the first) and `y` (of the second) may stand for each
    /// other: they met before, or neither met another and they are declared
    /// alike.
    fn global(&mut self, x: GlobalName, y: GlobalName) -> bool {
        for &(a, b) in &self.pairs {
            if a == x || b == y {
                return a == x && b == y;
            }
        }
        if !self.same_declaration(x, y) {
            return false;
        }
        self.pairs.push((x, y));
        true
    }

    fn same_declaration(&self, x: GlobalName, y: GlobalName) -> bool {
        let decls = self.decls;
        match (x, y) {
            (GlobalName::Var(a), GlobalName::Var(b)) => {
                match (decls.var(a).map(|d| &d.kind), decls.var(b).map(|d| &d.kind)) {
                    (Some(k), Some(l)) => same_type(k, l),
                    _ => false,
                }
            }
            (GlobalName::Clock(a), GlobalName::Clock(b)) => {
                match (decls.clock(a), decls.clock(b)) {
                    (Some(c), Some(d)) => {
                        let own = (c.owner == Some(self.ids.0), d.owner == Some(self.ids.1));
                        own == (true, true) || (own == (false, false) && c.owner == d.owner)
                    }
                    _ => false,
                }
            }
            (GlobalName::Channel(a), GlobalName::Channel(b)) => {
                match (decls.channel(a), decls.channel(b)) {
                    (Some(c), Some(d)) => c.len == d.len,
                    _ => false,
                }
            }
            _ => false,
        }
    }

    fn location(&mut self, l: &'a Location, m: &'a Location) -> bool {
        l.name() == m.name()
            && l.kind == m.kind
            && l.rate == m.rate
            && l.origin.role == m.origin.role
            && self.element(l.origin.element.as_deref(), m.origin.element.as_deref())
            && self.opt_expr(l.invariant.as_ref(), m.invariant.as_ref())
    }

    fn edge(&mut self, e: &Edge, f: &Edge) -> bool {
        e.source == f.source
            && e.target == f.target
            && e.weight == f.weight
            && e.updates.len() == f.updates.len()
            && self.opt_expr(e.guard.as_ref(), f.guard.as_ref())
            && self.sync(e.sync.as_ref(), f.sync.as_ref())
            && e.updates
                .iter()
                .zip(&f.updates)
                .all(|(u, v)| self.update(u, v))
    }

    fn sync(&mut self, s: Option<&Sync>, t: Option<&Sync>) -> bool {
        match (s, t) {
            (None, None) => true,
            (Some(s), Some(t)) => {
                s.dir == t.dir
                    && self.global(
                        GlobalName::Channel(s.channel),
                        GlobalName::Channel(t.channel),
                    )
                    && self.opt_expr(s.index.as_ref(), t.index.as_ref())
            }
            _ => false,
        }
    }

    fn update(&mut self, u: &Update, v: &Update) -> bool {
        match (u, v) {
            (
                Update::Assign {
                    target: a,
                    value: x,
                },
                Update::Assign {
                    target: b,
                    value: y,
                },
            ) => {
                let target = match (a, b) {
                    (LValue::Var(p), LValue::Var(q)) => {
                        self.global(GlobalName::Var(*p), GlobalName::Var(*q))
                    }
                    (LValue::Elem(p, i), LValue::Elem(q, j)) => {
                        self.global(GlobalName::Var(*p), GlobalName::Var(*q)) && self.expr(i, j)
                    }
                    _ => false,
                };
                target && self.expr(x, y)
            }
            (Update::Reset { clock: c, value: x }, Update::Reset { clock: d, value: y }) => {
                self.global(GlobalName::Clock(*c), GlobalName::Clock(*d)) && self.expr(x, y)
            }
            _ => false,
        }
    }

    fn opt_expr(&mut self, e: Option<&Expr>, f: Option<&Expr>) -> bool {
        match (e, f) {
            (None, None) => true,
            (Some(e), Some(f)) => self.expr(e, f),
            _ => false,
        }
    }

    fn expr(&mut self, e: &Expr, f: &Expr) -> bool {
        e.same_up_to_globals(f, &mut |x, y| self.global(x, y))
    }
}

/// Whether two variables have the same type (their initial values aside).
fn same_type(k: &VarKind, l: &VarKind) -> bool {
    match (k, l) {
        (VarKind::Bool { .. }, VarKind::Bool { .. })
        | (VarKind::Double { .. }, VarKind::Double { .. }) => true,
        (VarKind::Int { lo, hi, .. }, VarKind::Int { lo: a, hi: b, .. }) => (lo, hi) == (a, b),
        (VarKind::BoolArray { init: x }, VarKind::BoolArray { init: y }) => x.len() == y.len(),
        (
            VarKind::IntArray { lo, hi, init: x },
            VarKind::IntArray {
                lo: a,
                hi: b,
                init: y,
            },
        ) => (lo, hi, x.len()) == (a, b, y.len()),
        _ => false,
    }
}

/// The automata that later alike automata become instances of, while a list
/// of automata is built one after the other: per size (locations,
/// branchpoints, edges), the last few automata of that size that are not
/// instances (automata of one size often come in a few kinds that
/// alternate, such as a benchmark's `achieve_true` and `achieve_false`).
#[derive(Default)]
pub(crate) struct Bases {
    by_size: crate::hash::HashMap<(usize, usize, usize), Vec<(usize, AutomatonId)>>,
}

/// How many bases of one size are tried, the most recent first.
const BASES_PER_SIZE: usize = 4;

impl Bases {
    /// Makes `a` (automaton `id`, to be stored at position `pos` of the list,
    /// whose earlier automata `earlier` gives by position) an instance of
    /// a base of its size if it is that base with its globals renamed,
    /// dropping its own tables; else it becomes a base of its size. (Only
    /// automata that are not instances become bases.)
    pub(crate) fn share<'a>(
        &mut self,
        decls: &Declarations<'_>,
        earlier: impl Fn(usize) -> Option<&'a Automaton>,
        a: &mut Automaton,
        id: AutomatonId,
        pos: usize,
    ) {
        let size = (a.location_count(), a.branchpoint_count(), a.edge_count());
        let bases = self.by_size.entry(size).or_default();
        for (i, &(k, base_id)) in bases.iter().enumerate().rev() {
            if let Some(base) = earlier(k)
                && let Some(renaming) = alike_in(decls, base, base_id, a, id)
            {
                a.share_tables_of(base, base_id, renaming);
                // The base found stays among the most recent.
                let found = bases.remove(i);
                bases.push(found);
                return;
            }
        }
        if bases.len() == BASES_PER_SIZE {
            bases.remove(0);
        }
        bases.push((pos, id));
    }
}

/// A class of alike automata of a network: automata that are one automaton
/// (the class's first member) with its globals, and the elements of its
/// location origins, renamed. [`Network::alike_classes`] finds them.
///
/// ```
/// let system = plp_core::reference::benchmarks::sequence(3).expect("builds");
/// let net = plp_core::translate::translate(&system).expect("translates").network;
/// let classes = net.alike_classes();
/// // The three PLPs are one class; the launcher is alone.
/// let sizes: Vec<usize> = classes.iter().map(|c| c.members().len()).collect();
/// assert_eq!(sizes.iter().sum::<usize>(), net.automata().len());
/// assert!(sizes.contains(&3), "{sizes:?}");
/// ```
#[derive(Debug, Clone)]
pub struct AlikeClass<'n> {
    members: Vec<AutomatonId>,
    /// Per member: the renaming of the first member to the member's root
    /// (an index into `roots`; `None`: the root is the first member) and
    /// of the root to the member (`None`: the member is the root).
    links: Vec<(Option<usize>, Option<&'n Renaming>)>,
    /// The renamings of the first member to the other roots of the class.
    roots: Vec<Renaming>,
}

impl AlikeClass<'_> {
    /// The members, in automaton order.
    pub fn members(&self) -> &[AutomatonId] {
        &self.members
    }

    /// The global member `k` refers to where the first member refers to `g`.
    pub fn global(&self, k: usize, g: GlobalName) -> GlobalName {
        let Some(&(root, own)) = self.links.get(k) else {
            return g;
        };
        let g = root.map_or(g, |r| self.roots[r].get(g));
        own.map_or(g, |o| o.get(g))
    }

    /// Whether some location origin of member `k` names another element
    /// than the first member's.
    pub fn renames_elements(&self, k: usize) -> bool {
        let Some(&(root, own)) = self.links.get(k) else {
            return false;
        };
        root.is_some_and(|r| self.roots[r].renames_elements())
            || own.is_some_and(Renaming::renames_elements)
    }

    /// The element a location origin of member `k` names where the first
    /// member's names `e`.
    pub fn element<'a>(&'a self, k: usize, e: &'a str) -> &'a str {
        let Some(&(root, own)) = self.links.get(k) else {
            return e;
        };
        let e = root.map_or(e, |r| self.roots[r].element(e));
        own.map_or(e, |o| o.element(e))
    }
}

/// What roots (automata that are no instance) must share to be compared:
/// their sizes, initial location, and location names and kinds.
fn root_key(a: &Automaton) -> (usize, usize, usize, Option<LocationId>, u64) {
    use std::hash::{Hash, Hasher};
    let mut h = crate::hash::FxHasher::default();
    for l in a.locations() {
        l.name().hash(&mut h);
        l.kind.hash(&mut h);
    }
    (
        a.location_count(),
        a.branchpoint_count(),
        a.edge_count(),
        a.initial(),
        h.finish(),
    )
}

impl Network {
    /// The network's automata in classes of alike automata (see
    /// [`alike`]), the classes in the order of their first members. An
    /// instance is in its base's class without being read; automata that
    /// are no instance are compared with the first of each class of their
    /// size and location names, so alike automata that translation did not
    /// make instances of one base (such as the bases of parallel chunks)
    /// are found too.
    pub fn alike_classes(&self) -> Vec<AlikeClass<'_>> {
        let decls = self.declarations();
        let automata = self.automata();
        let mut classes: Vec<AlikeClass<'_>> = Vec::new();
        // Per root, its class and its link to the class's first member.
        let mut class_of: crate::hash::HashMap<AutomatonId, (usize, Option<usize>)> =
            crate::hash::HashMap::default();
        let mut by_key: crate::hash::HashMap<_, Vec<usize>> = crate::hash::HashMap::default();
        for (i, a) in automata.iter().enumerate() {
            let id = AutomatonId::from_index(i);
            if let Some((base, renaming)) = self.base_of(a)
                && let Some(&(c, root)) = class_of.get(&base)
            {
                let class = &mut classes[c];
                class.members.push(id);
                class.links.push((root, Some(renaming)));
                continue;
            }
            let key = root_key(a);
            let candidates = by_key.entry(key).or_default();
            let joined = candidates.iter().find_map(|&c| {
                let first_id = classes[c].members[0];
                let first = automata.get(first_id.index())?;
                alike_in(&decls, first, first_id, a, id).map(|r| (c, r))
            });
            let (c, root) = match joined {
                Some((c, renaming)) => {
                    let class = &mut classes[c];
                    class.roots.push(renaming);
                    let root = Some(class.roots.len() - 1);
                    class.members.push(id);
                    class.links.push((root, None));
                    (c, root)
                }
                None => {
                    candidates.push(classes.len());
                    classes.push(AlikeClass {
                        members: vec![id],
                        links: vec![(None, None)],
                        roots: Vec::new(),
                    });
                    (classes.len() - 1, None)
                }
            };
            class_of.insert(id, (c, root));
        }
        classes
    }
}
