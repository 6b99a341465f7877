//! Shared templates: writing each group of alike automata as one
//! parameterised UPPAAL template.
//!
//! # The groups
//!
//! Which automata are alike is the IR's to say ([`Network::alike_classes`],
//! built on [`plp_core::ir::alike`]): automata that are one automaton with
//! the variables, clocks and channels it refers to renamed, one-to-one and
//! type for type (UPPAAL's reference parameters must match their argument's
//! type exactly), constants, literals, location names and kinds equal. An
//! instance is in its base's class without being read; the writer reads
//! nothing of the members but their names. When comments are written, the
//! location origins they show must be equal too: a class is split by the
//! elements its members' origins name (an instance naming its own PLP needs
//! a template of its own).
//!
//! # When a group is shared
//!
//! A group of at least two automata is written as one template (one member
//! alone gains nothing). Its parameters are the globals its first member
//! refers to, in the order they first occur (locations, then edges: guard,
//! synchronisation, updates); each member's arguments are the globals the
//! IR's renaming gives it in their place. A parameter position to which
//! every member passes the same global is not a parameter at all: the
//! template names the global directly. Parameter and template names are
//! derived from what the members' names have in common (`running_00001`,
//! `running_00002` → `running`) and are made distinct from every global
//! name, every location name of the template and each other.

use plp_core::hash::{HashMap, HashSet};
use rayon::prelude::*;
use std::sync::Arc;

use plp_core::ir::{
    AlikeClass, Automaton, AutomatonId, ChannelId, ClockId, ConstId, Edge, Expr, GlobalName,
    LValue, Network, Sync, Update, VarId, VarKind, is_valid_identifier,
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
    /// The global member `k` of `class` refers to where the class's first
    /// member refers to this one.
    fn in_member(self, class: &AlikeClass<'_>, k: usize) -> GlobalRef {
        self.same_kind(class.global(k, self.into()))
    }

    /// `g` if it is a global of this one's kind, else this one.
    fn same_kind(self, g: GlobalName) -> GlobalRef {
        match (self, g) {
            (GlobalRef::Var(_), GlobalName::Var(v)) => GlobalRef::Var(v),
            (GlobalRef::Clock(_), GlobalName::Clock(c)) => GlobalRef::Clock(c),
            (GlobalRef::Chan(_), GlobalName::Channel(c)) => GlobalRef::Chan(c),
            (r, _) => r,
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

/// The globals an automaton refers to, in the order a shared template's
/// parameters follow (first occurrence: location invariants, then per edge
/// its guard, synchronisation and updates), and its constants.
struct References {
    params: Params,
    consts: Vec<ConstId>,
}

impl References {
    fn of(a: &Automaton) -> References {
        let mut r = References {
            params: Params::default(),
            consts: Vec::new(),
        };
        for l in a.locations() {
            if let Some(e) = &l.invariant {
                r.expr(e);
            }
        }
        for e in a.edges() {
            r.edge(e);
        }
        r
    }

    /// The references in order.
    fn refs(&self) -> &[GlobalRef] {
        &self.params.refs
    }

    fn global(&mut self, g: GlobalRef) {
        self.params.number(g);
    }

    fn edge(&mut self, e: &Edge) {
        if let Some(g) = &e.guard {
            self.expr(g);
        }
        if let Some(s) = &e.sync {
            self.global(GlobalRef::Chan(s.channel));
            if let Some(i) = &s.index {
                self.expr(i);
            }
        }
        for u in &e.updates {
            match u {
                Update::Assign {
                    target: LValue::Var(v),
                    value,
                } => {
                    self.global(GlobalRef::Var(*v));
                    self.expr(value);
                }
                Update::Assign {
                    target: LValue::Elem(v, i),
                    value,
                } => {
                    self.global(GlobalRef::Var(*v));
                    self.expr(i);
                    self.expr(value);
                }
                Update::Reset { clock, value } => {
                    self.global(GlobalRef::Clock(*clock));
                    self.expr(value);
                }
            }
        }
    }

    fn expr(&mut self, e: &Expr) {
        match e {
            Expr::Bool(_) | Expr::Int(_) | Expr::Double(_) => {}
            Expr::Const(c) => {
                if !self.consts.contains(c) {
                    self.consts.push(*c);
                }
            }
            Expr::Var(v) => self.global(GlobalRef::Var(*v)),
            Expr::Elem(v, i) => {
                self.global(GlobalRef::Var(*v));
                self.expr(i);
            }
            Expr::Clock(c) => self.global(GlobalRef::Clock(*c)),
            Expr::Unary(_, x) => self.expr(x),
            Expr::Binary(_, l, r) => {
                self.expr(l);
                self.expr(r);
            }
            Expr::Cond(c) => {
                self.expr(&c.0);
                self.expr(&c.1);
                self.expr(&c.2);
            }
            Expr::Call(_, args) => args.iter().for_each(|a| self.expr(a)),
        }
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
    let classes = net.alike_classes();
    let mut groups: Vec<Group<'_, '_>> = classes
        .par_iter()
        .flat_map_iter(|class| Group::split(net, class, with_origins))
        .collect();
    groups.par_sort_unstable_by_key(|g| g.members[0]);
    // The templates are drafted in parallel, then named in order.
    let drafts: Vec<Draft> = groups
        .into_par_iter()
        .filter_map(|g| Draft::of(net, g))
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

/// Members of one alike class that one template can stand for.
struct Group<'c, 'n> {
    class: &'c AlikeClass<'n>,
    /// The members, in automaton order.
    members: Vec<AutomatonId>,
    /// Each member's position in the class.
    positions: Vec<usize>,
    /// The references of the class's first member (walked once per class
    /// that can be shared; `None` for a member alone).
    references: Option<Arc<References>>,
}

impl<'c, 'n> Group<'c, 'n> {
    /// The groups of `class`: all of it, or with `with_origins` one group
    /// per list of elements its members' location origins name; each
    /// member alone when a global it refers to has no type (a dangling id,
    /// never in a validated network).
    fn split(net: &Network, class: &'c AlikeClass<'n>, with_origins: bool) -> Vec<Group<'c, 'n>> {
        let members = class.members();
        let alone = |k: usize| Group {
            class,
            members: vec![members[k]],
            positions: vec![k],
            references: None,
        };
        let Some(first) = net.automaton(members[0]).filter(|_| members.len() > 1) else {
            return (0..members.len()).map(alone).collect();
        };
        let references = References::of(first);
        if references
            .refs()
            .iter()
            .any(|r| param_type(net, *r) == ParamType::Unknown)
        {
            return (0..members.len()).map(alone).collect();
        }
        let references = Arc::new(references);
        if !with_origins || !(0..members.len()).any(|k| class.renames_elements(k)) {
            return vec![Group {
                class,
                members: members.to_vec(),
                positions: (0..members.len()).collect(),
                references: Some(references),
            }];
        }
        // The elements the first member's origins name, in order.
        let mut elements: Vec<&str> = Vec::new();
        let origins = first
            .locations()
            .iter()
            .map(|l| &l.origin)
            .chain(first.branchpoints().iter().map(|b| &b.origin));
        for e in origins.filter_map(|o| o.element.as_deref()) {
            if !elements.contains(&e) {
                elements.push(e);
            }
        }
        let mut groups: Vec<Group<'c, 'n>> = Vec::new();
        let mut by_elements: HashMap<Vec<&str>, usize> = HashMap::default();
        for (k, m) in members.iter().enumerate() {
            let named: Vec<&str> = elements.iter().map(|e| class.element(k, e)).collect();
            let g = *by_elements.entry(named).or_insert_with(|| {
                groups.push(Group {
                    class,
                    members: Vec::new(),
                    positions: Vec::new(),
                    references: Some(Arc::clone(&references)),
                });
                groups.len() - 1
            });
            groups[g].members.push(*m);
            groups[g].positions.push(k);
        }
        groups
    }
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
    /// The template of group `g` (`None` if its first member is missing).
    fn of(net: &Network, g: Group<'_, '_>) -> Option<Draft> {
        let Group {
            class,
            members,
            positions,
            references,
        } = g;
        let Some(references) = references.filter(|_| members.len() > 1) else {
            return Some(Draft {
                members,
                shared: None,
            });
        };
        // Per member, the globals the renaming gives it in place of the
        // class's first member's references: one row each.
        let width = references.refs().len();
        let refs: Vec<GlobalRef> = positions
            .par_iter()
            .flat_map_iter(|&k| references.refs().iter().map(move |r| r.in_member(class, k)))
            .collect();
        let rows = || refs.chunks_exact(width.max(1));
        let rep_row: &[GlobalRef] = rows().next().unwrap_or(&[]);
        // Per reference, whether every member passes the same global, and
        // else what its parameter's name is derived from; and the base of
        // the template's name: in parallel (a group can have many members).
        let (param_bases, base) = rayon::join(
            || -> Vec<Option<String>> {
                rep_row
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
        let rep_a = net.automaton(members[0])?;
        let loc_names: HashSet<&str> = rep_a.location_names().collect();
        let mut local: HashSet<String> = HashSet::default();
        let mut slots = Vec::with_capacity(width);
        for (r, param_base) in rep_row.iter().zip(param_bases) {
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
                consts: references.consts.clone(),
                args,
            }),
        })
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
    use plp_core::ir::{Branchpoint, Location};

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

    #[test]
    fn only_a_renaming_one_to_one_and_type_for_type_shares() {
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
        assert_eq!(groups(&real), vec![vec![0, 1, 3], vec![2, 5], vec![4]]);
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
        // Without origins, the automaton with another origin element shares.
        let mut expected = vec![vec![0, 1, 4, n - 1]];
        expected.extend((2..n - 1).filter(|&i| i != 4).map(|i| vec![i]));
        assert_eq!(groups(&plan(&net, true, false)), expected);
    }

    #[test]
    fn many_automata_form_few_groups() {
        let mut net = Network::new();
        let n = 4099;
        for i in 0..n {
            let a = net.add_int(format!("a{i}"), 0, 5, 0);
            let b = net.add_int(format!("b{i}"), 0, 5, 0);
            // even: two variables; odd: one variable twice
            let b = if i % 2 == 0 { b } else { a };
            copy_automaton(&mut net, &format!("P{i}"), a, b);
        }
        let evens: Vec<u32> = (0..n).step_by(2).map(|i| i as u32).collect();
        let odds: Vec<u32> = (1..n).step_by(2).map(|i| i as u32).collect();
        {
            let t = plan(&net, true, true);
            assert_eq!(groups(&t), vec![evens.clone(), odds.clone()]);
            let s = t[0].shared.as_ref().expect("shared");
            let last = evens.len() - 1;
            assert_eq!(
                argument_names(&net, s, last).collect::<Vec<_>>(),
                [format!("a{}", n - 1), format!("b{}", n - 1)]
            );
            let s = t[1].shared.as_ref().expect("shared");
            assert_eq!(
                argument_names(&net, s, 1024).collect::<Vec<_>>(),
                [format!("a{}", 2049)]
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
