//! Well-formedness of a [`Network`]: everything an engine or the UPPAAL writer
//! relies on, checked in one linear pass, every problem reported (codes
//! `PLP03xx`)..

use std::borrow::Cow;

use rayon::prelude::*;

use crate::hash::{HashMap, HashSet};

use super::expr::{TypeError, check_index, fits_i32};
use super::{
    Automaton, AutomatonId, ClockId, Edge, Expr, GlobalName, LValue, LocationKind, Network, Node,
    Ty, Update, VarKind, eval, invariant_bounds, is_valid_identifier, split_guard,
};
use crate::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};

fn help(code: Code) -> &'static str {
    match code {
        Code::IrInvalidName => {
            "names are [A-Za-z_][A-Za-z0-9_]* and must not be UPPAAL keywords or built-ins"
        }
        Code::IrDuplicateName => {
            "UPPAAL has one global namespace for variables, constants, clocks, channels, processes and location names; rename one of them"
        }
        Code::IrDanglingId => {
            "ids index the network's tables; use the id returned by the add_* call that created the item"
        }
        Code::IrMissingInitial => "call Automaton::set_initial with one of its locations",
        Code::IrTypeMismatch => {
            "guards are bool, arithmetic takes int or double, `%` takes ints; bool and int do not convert implicitly"
        }
        Code::IrMisplacedClock => {
            "clocks appear only in guard and invariant constraints `t ≺ e` / `t - u ≺ e` with a clock-free bound; reset clocks with Update::Reset"
        }
        Code::IrClockDisjunction => {
            "a zone is convex: split the disjunction into separate edges (negation normal form first)"
        }
        Code::IrInvalidInvariant => {
            "an invariant is a conjunction of upper bounds `t <= e` / `t < e`; move other conditions to the guards of the outgoing edges"
        }
        Code::IrMisplacedRandom => {
            "draw the value in an update into a double (`d = random_normal(m, s)`) and use the double"
        }
        Code::IrInvalidDeclaration => {
            "an int range needs lo <= hi; arrays and channel arrays need at least one element"
        }
        Code::IrValueOutOfRange => {
            "UPPAAL aborts on out-of-range assignments and indices; widen the range or fix the value"
        }
        Code::IrNumberRange => {
            "UPPAAL's int is 32-bit: choose a coarser scale or divide weights by their gcd; doubles must be finite"
        }
        Code::IrInvalidWeight => {
            "edges leaving a branchpoint carry a positive integer weight; other edges carry none"
        }
        Code::IrBranchpointLabel => "put the guard and sync on the edge into the branchpoint",
        Code::IrDeadBranchpoint => "a branchpoint needs at least one outgoing weighted edge",
        Code::IrMissingRate => {
            "UPPAAL-SMC has no default delay where time is unbounded: give the location an exponential rate or an invariant, or make it urgent"
        }
        Code::IrInvalidRate => "a rate num:den needs num > 0 and den > 0",
        Code::IrInvalidSync => {
            "use a channel array as `c[i]!` with an int index in range, and a single channel without index"
        }
        Code::IrStrictInvariant => "prefer `t <= e`; UPPAAL warns about strict invariants",
        Code::IrForeignClock => {
            "give the clock no owner (shared), or make the automaton that uses it its owner"
        }
        _ => "",
    }
}

fn err(code: Code, msg: impl Into<String>, path: &ModelPath) -> Diagnostic {
    Diagnostic::error(code, msg)
        .at(path.clone())
        .with_help(help(code))
}

fn from_type_error(e: TypeError, path: &ModelPath) -> Diagnostic {
    err(e.code, e.message, path)
}

fn automaton_path(a: &Automaton) -> ModelPath {
    ModelPath::root().field(format!("automaton `{}`", a.name()))
}

struct Validator<'a> {
    net: &'a Network,
    out: Diagnostics,
    globals: Globals<'a>,
}

/// Where the validator finds what a global name stands for.
enum Globals<'a> {
    /// Every global name is distinct (the network's name index holds one
    /// entry per global): the index answers, and no second table is built.
    Distinct,
    /// Some name is declared twice: global name → description of its first
    /// declaration, in the order the validator visits declarations, so that
    /// each duplicate is reported against the right first declaration.
    Table(Cow<'a, HashMap<&'a str, &'static str>>),
}

/// How a diagnostic describes the kind of a global.
fn describe(g: GlobalName) -> &'static str {
    match g {
        GlobalName::Var(_) => "variable",
        GlobalName::Const(_) => "constant",
        GlobalName::Clock(_) => "clock",
        GlobalName::Channel(_) => "channel",
        GlobalName::Automaton(_) => "automaton",
    }
}

impl Globals<'_> {
    /// The description of the global named `name`, if there is one.
    fn get(&self, net: &Network, name: &str) -> Option<&'static str> {
        match self {
            Globals::Distinct => net.lookup(name).map(describe),
            Globals::Table(t) => t.get(name).copied(),
        }
    }

    /// A view for a parallel worker.
    fn borrowed(&self) -> Globals<'_> {
        match self {
            Globals::Distinct => Globals::Distinct,
            Globals::Table(t) => Globals::Table(Cow::Borrowed(&**t)),
        }
    }
}

/// Automata per parallel work item of [`Network::validate`]; networks with
/// fewer automata are checked on the calling thread.
const CHUNK: usize = 2048;

/// Automata with more locations and edges than this are a parallel work
/// item of their own in [`Network::validate`].
const LARGE: usize = 16_384;

/// Global declarations per parallel work item of [`Network::validate`];
/// networks with fewer globals check them on the calling thread.
const DECL_CHUNK: usize = 8192;

impl Network {
    /// Checks the network's well-formedness and returns every problem found
    /// (empty when the network is fine). Linear in the network's size.
    ///
    /// | code | what |
    /// |---|---|
    /// | `PLP0301` [`Code::IrInvalidName`] | a name is not an identifier, or is an UPPAAL keyword/built-in |
    /// | `PLP0302` [`Code::IrDuplicateName`] | a global name is declared twice; a location name repeats in its automaton or equals a global name |
    /// | `PLP0303` [`Code::IrDanglingId`] | an id (variable, constant, clock, channel, location, branchpoint, clock owner) does not resolve |
    /// | `PLP0304` [`Code::IrMissingInitial`] | an automaton has no initial location |
    /// | `PLP0305` [`Code::IrTypeMismatch`] | an expression, guard, assignment or index has the wrong type |
    /// | `PLP0306` [`Code::IrMisplacedClock`] | a clock outside a clock constraint |
    /// | `PLP0307` [`Code::IrClockDisjunction`] | a clock constraint under `\|\|`, `!`, `?:`, or with `!=` |
    /// | `PLP0308` [`Code::IrInvalidInvariant`] | an invariant that is not a conjunction of clock upper bounds |
    /// | `PLP0309` [`Code::IrMisplacedRandom`] | `random*` outside the value of an update |
    /// | `PLP0310` [`Code::IrInvalidDeclaration`] | an empty int range, an empty array or channel array |
    /// | `PLP0311` [`Code::IrValueOutOfRange`] | a constant initial value, assigned value or index outside its range; a negative clock reset |
    /// | `PLP0312` [`Code::IrNumberRange`] | a number UPPAAL cannot hold (beyond 32-bit `int`, non-finite double) |
    /// | `PLP0313` [`Code::IrInvalidWeight`] | a weight missing or zero after a branchpoint, or present elsewhere |
    /// | `PLP0314` [`Code::IrBranchpointLabel`] | a guard or sync on an edge leaving a branchpoint |
    /// | `PLP0315` [`Code::IrDeadBranchpoint`] | a branchpoint without outgoing edges |
    /// | `PLP0316` [`Code::IrMissingRate`] | a normal location without invariant, with outgoing edges that are not receives, and without rate |
    /// | `PLP0317` [`Code::IrInvalidRate`] | a rate with a zero numerator or denominator |
    /// | `PLP0318` [`Code::IrInvalidSync`] | a channel array used without index, or a single channel with one |
    /// | `PLP0319` [`Code::IrStrictInvariant`] (warning) | an invariant `t < e` (UPPAAL warns `$Strict_invariant`) |
    /// | `PLP0320` [`Code::IrForeignClock`] | an automaton reads or resets a clock owned by another automaton |
    ///
    /// The diagnostics come in a fixed order, whatever the number of
    /// threads: the declarations (constants, variables, clocks, channels,
    /// automaton names), then each automaton in turn.
    ///
    /// ```
    /// use plp_core::ir::{Location, Network, Origin};
    /// use plp_core::Code;
    /// let mut net = Network::new();
    /// let a = net.add_automaton("P", Origin::Other(String::new()));
    /// net.automaton_mut(a).expect("exists").add_location(Location::normal("idle"));
    /// let d = net.validate();
    /// assert!(d.contains(Code::IrMissingInitial));
    /// ```
    pub fn validate(&self) -> Diagnostics {
        let declared = self.global_count();
        if self.distinct_names() != declared {
            // Some name is declared twice: each duplicate is reported
            // against the first declaration in visiting order, so the
            // declarations are checked in order, filling the table the
            // automata's checks then read.
            let mut v = Validator {
                net: self,
                out: Diagnostics::new(),
                globals: Globals::Table(Cow::Owned(crate::hash::map_with_capacity(declared))),
            };
            v.declarations_in(0, declared);
            let found = self.check_automata(&v.globals);
            let mut out = v.out;
            out.extend(found);
            return out;
        }
        // Every name is distinct: the declarations' checks need nothing
        // from each other or from the automata's, so both run side by side.
        if declared <= DECL_CHUNK && self.automata().len() <= CHUNK {
            let mut out = self.check_declarations(declared);
            out.extend(self.check_automata(&Globals::Distinct));
            return out;
        }
        let (mut out, found) = rayon::join(
            || self.check_declarations(declared),
            || self.check_automata(&Globals::Distinct),
        );
        out.extend(found);
        out
    }

    /// The diagnostics of the `declared` global declarations of a network
    /// whose global names are distinct: in parallel chunks (of
    /// [`DECL_CHUNK`]) concatenated in declaration order.
    fn check_declarations(&self, declared: usize) -> Diagnostics {
        let chunk = |lo: usize, hi: usize| {
            let mut w = Validator {
                net: self,
                out: Diagnostics::new(),
                globals: Globals::Distinct,
            };
            w.declarations_in(lo, hi);
            w.out
        };
        if declared <= DECL_CHUNK {
            return chunk(0, declared);
        }
        let found: Vec<Diagnostics> = (0..declared.div_ceil(DECL_CHUNK))
            .into_par_iter()
            .map(|c| chunk(c * DECL_CHUNK, ((c + 1) * DECL_CHUNK).min(declared)))
            .collect();
        let mut out = Diagnostics::new();
        for d in found {
            out.extend(d);
        }
        out
    }

    /// The diagnostics of every automaton, in automaton order: checked
    /// independently, in parallel work items (runs of at most [`CHUNK`]
    /// automata; an automaton larger than [`LARGE`] alone) whose diagnostics
    /// are concatenated in automaton order (the result does not depend on
    /// the number of threads). The large automata are started first, so
    /// that none of them is left to one thread at the end.
    ///
    /// An instance whose base has no diagnostics has none: its tables are
    /// the base's with globals of the same types renamed (see
    /// [`super::alike`]), so every check comes out the same. The bases of
    /// instances are checked first; only an instance of a base with
    /// diagnostics is checked itself (its renamed tables are built).
    fn check_automata(&self, globals: &Globals<'_>) -> Diagnostics {
        let automata = self.automata();
        let bases: HashSet<AutomatonId> = automata
            .par_iter()
            .filter_map(|a| self.base_of(a).map(|(b, _)| b))
            .collect();
        let faulty: HashSet<AutomatonId> = bases
            .into_par_iter()
            .filter(|&b| {
                let Some(a) = self.automaton(b) else {
                    return true;
                };
                let mut w = Validator {
                    net: self,
                    out: Diagnostics::new(),
                    globals: globals.borrowed(),
                };
                w.automaton(b, a, &mut Scratch::default());
                !w.out.is_empty()
            })
            .collect();
        let check = |items: std::ops::Range<usize>| {
            let mut w = Validator {
                net: self,
                out: Diagnostics::new(),
                globals: globals.borrowed(),
            };
            let first = items.start;
            if let [a] = self.automata().get(items.clone()).unwrap_or_default()
                && a.location_count() + a.edge_count() > LARGE
            {
                return w.large_automaton(AutomatonId::from_index(first), a);
            }
            let mut scratch = Scratch::default();
            for (k, a) in self
                .automata()
                .get(items)
                .unwrap_or_default()
                .iter()
                .enumerate()
            {
                if self.base_of(a).is_some_and(|(b, _)| !faulty.contains(&b)) {
                    continue;
                }
                w.automaton(AutomatonId::from_index(first + k), a, &mut scratch);
            }
            w.out
        };
        // Work items: ranges of automata, and whether each is a large one.
        let mut items: Vec<(std::ops::Range<usize>, bool)> = Vec::new();
        let mut start = 0;
        for (i, a) in automata.iter().enumerate() {
            if a.location_count() + a.edge_count() > LARGE {
                if start < i {
                    items.push((start..i, false));
                }
                items.push((i..i + 1, true));
                start = i + 1;
            } else if i + 1 - start == CHUNK {
                items.push((start..i + 1, false));
                start = i + 1;
            }
        }
        if start < automata.len() {
            items.push((start..automata.len(), false));
        }
        if let [(only, _)] = items.as_slice() {
            return check(only.clone());
        }
        // The large automata first, then the others in order.
        let order: Vec<usize> = (0..items.len())
            .filter(|&k| items[k].1)
            .chain((0..items.len()).filter(|&k| !items[k].1))
            .collect();
        let found: Vec<(usize, Diagnostics)> = order
            .into_par_iter()
            .map(|k| (k, check(items[k].0.clone())))
            .collect();
        let mut slots: Vec<Diagnostics> = vec![Diagnostics::new(); items.len()];
        for (k, d) in found {
            if let Some(slot) = slots.get_mut(k) {
                *slot = d;
            }
        }
        let mut out = Diagnostics::new();
        for d in slots {
            out.extend(d);
        }
        out
    }
}

/// The part of `items` whose global indices, counted from `*base`, fall in
/// `lo..hi`; advances `*base` past `items`.
fn part<'s, T>(items: &'s [T], base: &mut usize, lo: usize, hi: usize) -> &'s [T] {
    let start = lo.saturating_sub(*base).min(items.len());
    let end = hi.saturating_sub(*base).min(items.len());
    *base += items.len();
    items.get(start..end).unwrap_or_default()
}

/// The out-degrees of an automaton's locations (edges that are not
/// receives) and branchpoints, counting the edges whose source exists.
fn degrees(a: &Automaton, out_degree: &mut Vec<u32>, bp_degree: &mut Vec<u32>) {
    out_degree.clear();
    out_degree.resize(a.locations().len(), 0);
    bp_degree.clear();
    bp_degree.resize(a.branchpoints().len(), 0);
    for e in a.edges() {
        // Receive edges never fire on their own: only edges a location can
        // take by itself need a delay distribution.
        let slot = match e.source {
            Node::Location(_) if is_receive(e) => None,
            Node::Location(l) => out_degree.get_mut(l.index()),
            Node::Branchpoint(b) => bp_degree.get_mut(b.index()),
        };
        if let Some(d) = slot {
            *d += 1;
        }
    }
}

/// Locations or edges per parallel work item of a large automaton's checks.
const PART: usize = 4096;

/// The diagnostics of `check` over `0..n` in parallel parts of [`PART`],
/// concatenated in order.
fn in_parts(
    n: usize,
    check: impl Fn(std::ops::Range<usize>) -> Diagnostics + Sync + Send,
) -> Diagnostics {
    let found: Vec<Diagnostics> = (0..n.div_ceil(PART))
        .into_par_iter()
        .map(|k| check(k * PART..((k + 1) * PART).min(n)))
        .collect();
    let mut out = Diagnostics::new();
    for d in found {
        out.extend(d);
    }
    out
}

fn is_receive(e: &super::Edge) -> bool {
    e.sync
        .as_ref()
        .is_some_and(|s| s.dir == super::SyncDir::Recv)
}

#[derive(Default)]
struct Scratch<'a> {
    names: HashMap<&'a str, usize>,
    out_degree: Vec<u32>,
    bp_degree: Vec<u32>,
}

impl<'a> Validator<'a> {
    fn push(&mut self, d: Diagnostic) {
        self.out.push(d);
    }

    fn name(&mut self, name: &'a str, what: &'static str, path: &dyn Fn() -> ModelPath) {
        if !is_valid_identifier(name) {
            self.push(err(
                Code::IrInvalidName,
                format!("{what} name `{name}` is not a valid UPPAAL identifier"),
                &path(),
            ));
        }
        let Globals::Table(table) = &mut self.globals else {
            return;
        };
        if let Some(first) = table.get(name) {
            let d = err(
                Code::IrDuplicateName,
                format!("`{name}` is declared as a {first} and again as a {what}"),
                &path(),
            );
            self.push(d);
        } else {
            table.to_mut().insert(name, what);
        }
    }

    fn int_range(&mut self, lo: i64, hi: i64, path: &dyn Fn() -> ModelPath) -> bool {
        let mut ok = true;
        if lo > hi {
            self.push(err(
                Code::IrInvalidDeclaration,
                format!("the range int[{lo},{hi}] is empty"),
                &path(),
            ));
            ok = false;
        }
        for b in [lo, hi] {
            if !fits_i32(b) {
                self.push(err(
                    Code::IrNumberRange,
                    format!("range bound {b} does not fit UPPAAL's 32-bit int"),
                    &path(),
                ));
                ok = false;
            }
        }
        ok
    }

    fn init_values(&mut self, lo: i64, hi: i64, init: &[i64], path: &dyn Fn() -> ModelPath) {
        for (i, v) in init.iter().enumerate() {
            if *v < lo || *v > hi {
                let at = if init.len() == 1 {
                    String::new()
                } else {
                    format!(" of element {i}")
                };
                self.push(err(
                    Code::IrValueOutOfRange,
                    format!("initial value {v}{at} is outside int[{lo},{hi}]"),
                    &path(),
                ));
            }
        }
    }

    /// Checks the global declarations with indices `lo..hi`, counted in
    /// the order they are visited: constants, variables, clocks, channels,
    /// then the automata's names.
    fn declarations_in(&mut self, lo: usize, hi: usize) {
        let net = self.net;
        let mut base = 0;
        for c in part(net.constants(), &mut base, lo, hi) {
            let path = || ModelPath::constant(c.name());
            self.name(c.name(), "constant", &path);
            if !fits_i32(c.value) {
                self.push(err(
                    Code::IrNumberRange,
                    format!(
                        "constant value {} does not fit UPPAAL's 32-bit int",
                        c.value
                    ),
                    &path(),
                ));
            }
        }
        for v in part(net.vars(), &mut base, lo, hi) {
            let path = || ModelPath::variable(v.name());
            self.name(v.name(), "variable", &path);
            match &v.kind {
                VarKind::Bool { .. } => {}
                VarKind::Int { lo, hi, init } => {
                    if self.int_range(*lo, *hi, &path) {
                        self.init_values(*lo, *hi, std::slice::from_ref(init), &path);
                    }
                }
                VarKind::Double { init } => {
                    if !init.is_finite() {
                        self.push(err(
                            Code::IrNumberRange,
                            format!("initial value {init} is not finite"),
                            &path(),
                        ));
                    }
                }
                VarKind::BoolArray { init } => {
                    if init.is_empty() {
                        self.push(err(
                            Code::IrInvalidDeclaration,
                            "the array has no elements",
                            &path(),
                        ));
                    }
                }
                VarKind::IntArray { lo, hi, init } => {
                    if init.is_empty() {
                        self.push(err(
                            Code::IrInvalidDeclaration,
                            "the array has no elements",
                            &path(),
                        ));
                    }
                    if self.int_range(*lo, *hi, &path) {
                        self.init_values(*lo, *hi, init, &path);
                    }
                }
            }
        }
        for c in part(net.clocks(), &mut base, lo, hi) {
            let path = || ModelPath::root().field(format!("clock `{}`", c.name()));
            self.name(c.name(), "clock", &path);
            if let Some(o) = c.owner
                && net.automaton(o).is_none()
            {
                self.push(err(
                    Code::IrDanglingId,
                    format!("the owner {o} of clock `{}` does not exist", c.name()),
                    &path(),
                ));
            }
        }
        for c in part(net.channels(), &mut base, lo, hi) {
            let path = || ModelPath::root().field(format!("channel `{}`", c.name()));
            self.name(c.name(), "channel", &path);
            if c.len == Some(0) {
                self.push(err(
                    Code::IrInvalidDeclaration,
                    format!("channel array `{}` has no elements", c.name()),
                    &path(),
                ));
            }
        }
        for a in part(net.automata(), &mut base, lo, hi) {
            self.name(a.name(), "automaton", &|| automaton_path(a));
        }
    }

    fn automaton(&mut self, id: AutomatonId, a: &'a Automaton, s: &mut Scratch<'a>) {
        self.foreign_clocks(id, a);
        s.names.clear();
        s.names.reserve(a.locations().len());
        for l in a.locations() {
            let n = s.names.entry(l.name()).or_insert(0);
            *n += 1;
            let occurrence = *n;
            self.location_name(a, l, occurrence);
        }
        self.initial(a);
        degrees(a, &mut s.out_degree, &mut s.bp_degree);
        for (i, e) in a.edges().iter().enumerate() {
            self.edge_at(a, i, e);
        }
        for (i, l) in a.locations().iter().enumerate() {
            self.location_body(a, l, s.out_degree.get(i).copied().unwrap_or(0));
        }
        self.branchpoints(a, &s.bp_degree);
    }

    /// The diagnostics of a large automaton, the same as
    /// [`Validator::automaton`]'s and in the same order: its locations and
    /// edges are checked in parallel chunks (of [`PART`]) concatenated in
    /// order, while the location names are counted and the clocks scanned.
    fn large_automaton(&self, id: AutomatonId, a: &'a Automaton) -> Diagnostics {
        let worker = || Validator {
            net: self.net,
            out: Diagnostics::new(),
            globals: self.globals.borrowed(),
        };
        let locations = a.locations();
        let edges = a.edges();
        // How often each location's name has occurred up to it, its
        // automaton's out-degrees, and the foreign clocks, side by side
        // with the edges' checks.
        let ((occurrences, foreign), (edge_diags, (out_degree, bp_degree))) = rayon::join(
            || {
                rayon::join(
                    || {
                        let mut seen: HashMap<&str, usize> =
                            crate::hash::map_with_capacity(locations.len());
                        locations
                            .iter()
                            .map(|l| {
                                let n = seen.entry(l.name()).or_insert(0);
                                *n += 1;
                                *n
                            })
                            .collect::<Vec<usize>>()
                    },
                    || {
                        let mut w = worker();
                        w.foreign_clocks(id, a);
                        w.out
                    },
                )
            },
            || {
                rayon::join(
                    || {
                        in_parts(edges.len(), |range| {
                            let mut w = worker();
                            for i in range {
                                if let Some(e) = edges.get(i) {
                                    w.edge_at(a, i, e);
                                }
                            }
                            w.out
                        })
                    },
                    || {
                        let (mut out, mut bp) = (Vec::new(), Vec::new());
                        degrees(a, &mut out, &mut bp);
                        (out, bp)
                    },
                )
            },
        );
        let (name_diags, body_diags) = rayon::join(
            || {
                in_parts(locations.len(), |range| {
                    let mut w = worker();
                    for i in range {
                        if let (Some(l), Some(&n)) = (locations.get(i), occurrences.get(i)) {
                            w.location_name(a, l, n);
                        }
                    }
                    w.out
                })
            },
            || {
                in_parts(locations.len(), |range| {
                    let mut w = worker();
                    for i in range {
                        if let Some(l) = locations.get(i) {
                            w.location_body(a, l, out_degree.get(i).copied().unwrap_or(0));
                        }
                    }
                    w.out
                })
            },
        );
        let mut w = worker();
        w.out = foreign;
        w.out.extend(name_diags);
        w.initial(a);
        w.out.extend(edge_diags);
        w.out.extend(body_diags);
        w.branchpoints(a, &bp_degree);
        w.out
    }

    /// A location's name: valid, unique in its automaton (`occurrence` is
    /// how often the name has occurred up to this location), distinct from
    /// global names.
    fn location_name(&mut self, a: &Automaton, l: &super::Location, occurrence: usize) {
        let path = || automaton_path(a).field(format!("location `{}`", l.name()));
        if !is_valid_identifier(l.name()) {
            self.push(err(
                Code::IrInvalidName,
                format!(
                    "location name `{}` is not a valid UPPAAL identifier",
                    l.name()
                ),
                &path(),
            ));
        }
        if occurrence == 2 {
            self.push(err(
                Code::IrDuplicateName,
                format!("two locations of `{}` are named `{}`", a.name(), l.name()),
                &path(),
            ));
        }
        if occurrence == 1
            && let Some(what) = self.globals.get(self.net, l.name())
        {
            self.push(err(
                Code::IrDuplicateName,
                format!(
                    "location name `{}` is also the name of a {what}; location names share UPPAAL's global namespace",
                    l.name()
                ),
                &path(),
            ));
        }
    }

    /// The initial location.
    fn initial(&mut self, a: &Automaton) {
        match a.initial() {
            None => self.push(err(
                Code::IrMissingInitial,
                format!("automaton `{}` has no initial location", a.name()),
                &automaton_path(a),
            )),
            Some(l) if l.index() >= a.locations().len() => self.push(err(
                Code::IrDanglingId,
                format!("the initial location {l} of `{}` does not exist", a.name()),
                &automaton_path(a),
            )),
            Some(_) => {}
        }
    }

    /// Edge `i`: its ends exist, and its labels.
    fn edge_at(&mut self, a: &Automaton, i: usize, e: &Edge) {
        let nl = a.locations().len();
        let nb = a.branchpoints().len();
        let path = || automaton_path(a).field("edges").index(i);
        let resolves = |n: Node, end: &str, this: &mut Self| {
            let ok = match n {
                Node::Location(l) => l.index() < nl,
                Node::Branchpoint(b) => b.index() < nb,
            };
            if !ok {
                let what = match n {
                    Node::Location(l) => format!("location {l}"),
                    Node::Branchpoint(b) => format!("branchpoint {b}"),
                };
                this.push(err(
                    Code::IrDanglingId,
                    format!("the {end} of edge {i}, {what}, does not exist"),
                    &path(),
                ));
            }
        };
        resolves(e.source, "source", self);
        resolves(e.target, "target", self);
        self.edge(a, i, e, &path);
    }

    /// A location's invariant and rate (`out_degree`: its outgoing edges
    /// that are not receives).
    fn location_body(&mut self, a: &Automaton, l: &super::Location, out_degree: u32) {
        let path = || automaton_path(a).field(format!("location `{}`", l.name()));
        if let Some(inv) = &l.invariant {
            match invariant_bounds(inv, self.net) {
                Err(e) => self.push(from_type_error(e, &path().field("invariant"))),
                Ok(bounds) => {
                    if bounds.iter().any(|b| b.strict) {
                        self.push(
                            Diagnostic::warning(
                                Code::IrStrictInvariant,
                                format!("the invariant `{}` is strict", inv.to_uppaal(self.net)),
                            )
                            .at(path().field("invariant"))
                            .with_help(help(Code::IrStrictInvariant)),
                        );
                    }
                }
            }
        }
        match l.rate {
            Some(r) => {
                if r.num == 0 || r.den == 0 {
                    self.push(err(
                        Code::IrInvalidRate,
                        format!("the exponential rate {}:{} is not positive", r.num, r.den),
                        &path(),
                    ));
                }
                for x in [r.num, r.den] {
                    if x > i32::MAX as u64 {
                        self.push(err(
                            Code::IrNumberRange,
                            format!("rate term {x} does not fit UPPAAL's 32-bit int"),
                            &path(),
                        ));
                    }
                }
            }
            None => {
                if l.kind == LocationKind::Normal && l.invariant.is_none() && out_degree > 0 {
                    self.push(err(
                        Code::IrMissingRate,
                        format!(
                            "location `{}` of `{}` lets time pass without bound but has no exponential rate",
                            l.name(),
                            a.name()
                        ),
                        &path(),
                    ));
                }
            }
        }
    }

    /// Branchpoints need an outgoing edge (`bp_degree`: their out-degrees).
    fn branchpoints(&mut self, a: &Automaton, bp_degree: &[u32]) {
        for (i, d) in bp_degree.iter().enumerate() {
            if *d == 0 {
                self.push(err(
                    Code::IrDeadBranchpoint,
                    format!("branchpoint {i} of `{}` has no outgoing edge", a.name()),
                    &automaton_path(a).field("branchpoints").index(i),
                ));
            }
        }
    }

    /// Clocks with an owner may be used (read or reset) only by that owner:
    /// the zone checker's active-clock analysis relies on it.
    fn foreign_clocks(&mut self, id: AutomatonId, a: &Automaton) {
        let net = self.net;
        let mut foreign: Vec<ClockId> = Vec::new();
        let mut note = |c: ClockId| {
            if let Some(owner) = net.clock_decl(c).and_then(|d| d.owner)
                && owner != id
                && !foreign.contains(&c)
            {
                foreign.push(c);
            }
        };
        let scan = |e: &Expr, note: &mut dyn FnMut(ClockId)| {
            e.any_node(&mut |x| {
                if let Expr::Clock(c) = x {
                    note(*c);
                }
                false
            });
        };
        for l in a.locations() {
            if let Some(inv) = &l.invariant {
                scan(inv, &mut note);
            }
        }
        for e in a.edges() {
            if let Some(g) = &e.guard {
                scan(g, &mut note);
            }
            for u in &e.updates {
                if let Update::Reset { clock, .. } = u {
                    note(*clock);
                }
            }
        }
        for c in foreign {
            let owner = net
                .clock_decl(c)
                .and_then(|d| d.owner)
                .and_then(|o| net.automaton(o))
                .map_or("?", |o| o.name());
            self.push(err(
                Code::IrForeignClock,
                format!(
                    "`{}` uses clock `{}`, which is owned by `{owner}`",
                    a.name(),
                    net.clock_name(c).unwrap_or("?")
                ),
                &automaton_path(a),
            ));
        }
    }

    fn edge(&mut self, a: &Automaton, i: usize, e: &Edge, path: &dyn Fn() -> ModelPath) {
        let net = self.net;
        let from_bp = matches!(e.source, Node::Branchpoint(_));
        let desc = || {
            format!(
                "edge {i} (`{}` → `{}`)",
                a.node_name(e.source),
                a.node_name(e.target)
            )
        };
        if from_bp {
            if e.guard.is_some() || e.sync.is_some() {
                self.push(err(
                    Code::IrBranchpointLabel,
                    format!("{} leaves a branchpoint but has a guard or sync", desc()),
                    &path(),
                ));
            }
            match e.weight {
                None => self.push(err(
                    Code::IrInvalidWeight,
                    format!("{} leaves a branchpoint but has no weight", desc()),
                    &path(),
                )),
                Some(0) => self.push(err(
                    Code::IrInvalidWeight,
                    format!("{} has weight 0", desc()),
                    &path(),
                )),
                Some(w) if w > i32::MAX as u64 => self.push(err(
                    Code::IrNumberRange,
                    format!(
                        "the weight {w} of {} does not fit UPPAAL's 32-bit int",
                        desc()
                    ),
                    &path(),
                )),
                Some(_) => {}
            }
        } else if let Some(w) = e.weight {
            self.push(err(
                Code::IrInvalidWeight,
                format!("{} has weight {w} but does not leave a branchpoint", desc()),
                &path(),
            ));
        }

        if let Some(g) = &e.guard
            && let Err(t) = split_guard(g, net)
        {
            self.push(from_type_error(t, &path().field("guard")));
        }

        if let Some(sync) = &e.sync {
            let spath = || path().field("sync");
            match net.channel_decl(sync.channel) {
                None => self.push(err(
                    Code::IrDanglingId,
                    format!("channel {} does not exist", sync.channel),
                    &spath(),
                )),
                Some(c) => match (c.len, &sync.index) {
                    (Some(n), Some(idx)) => {
                        if let Err(t) = check_index(net, idx, n as usize, c.name(), false) {
                            self.push(from_type_error(t, &spath()));
                        }
                    }
                    (Some(n), None) => self.push(err(
                        Code::IrInvalidSync,
                        format!(
                            "`{}` is an array of {n} channels but the sync has no index",
                            c.name()
                        ),
                        &spath(),
                    )),
                    (None, Some(_)) => self.push(err(
                        Code::IrInvalidSync,
                        format!(
                            "`{}` is a single channel but the sync has an index",
                            c.name()
                        ),
                        &spath(),
                    )),
                    (None, None) => {}
                },
            }
        }

        for (k, u) in e.updates.iter().enumerate() {
            if let Err(t) = self.update(u) {
                self.push(from_type_error(t, &path().field("updates").index(k)));
            }
        }
    }

    fn update(&self, u: &Update) -> Result<(), TypeError> {
        let net = self.net;
        match u {
            Update::Reset { clock, value } => {
                clock_exists(net, *clock)?;
                let t = value.check(net, false)?;
                if t != Ty::Int {
                    return Err(TypeError::new(
                        Code::IrTypeMismatch,
                        format!(
                            "clock `{}` is reset to a {t}; clocks are reset to ints",
                            net.clock_name(*clock).unwrap_or("?")
                        ),
                    ));
                }
                if let Some(eval::Value::Int(v)) = eval::fold(value, net)
                    && v < 0
                {
                    return Err(TypeError::new(
                        Code::IrValueOutOfRange,
                        format!(
                            "clock `{}` is reset to the negative value {v}",
                            net.clock_name(*clock).unwrap_or("?")
                        ),
                    ));
                }
                Ok(())
            }
            Update::Assign { target, value } => {
                let var = target.var();
                let d = net.var_decl(var).ok_or_else(|| {
                    TypeError::new(
                        Code::IrDanglingId,
                        format!("variable {var} does not exist in this network"),
                    )
                })?;
                match (target, d.kind.is_array()) {
                    (LValue::Var(_), true) => {
                        return Err(TypeError::new(
                            Code::IrTypeMismatch,
                            format!(
                                "array `{}` is assigned as a whole; assign elements",
                                d.name()
                            ),
                        ));
                    }
                    (LValue::Elem(..), false) => {
                        return Err(TypeError::new(
                            Code::IrTypeMismatch,
                            format!("`{}` is not an array but is indexed", d.name()),
                        ));
                    }
                    (LValue::Elem(_, idx), true) => {
                        check_index(net, idx, d.kind.len(), d.name(), false)?;
                    }
                    (LValue::Var(_), false) => {}
                }
                let target_ty = d.kind.elem_ty();
                let t = value.check(net, true)?;
                let ok = match target_ty {
                    Ty::Double => t.is_number(),
                    other => other == t,
                };
                if !ok {
                    return Err(TypeError::new(
                        Code::IrTypeMismatch,
                        format!("a {t} is assigned to the {target_ty} `{}`", d.name()),
                    ));
                }
                if let (Some((lo, hi)), Some(eval::Value::Int(v))) =
                    (d.kind.range(), eval::fold(value, net))
                    && target_ty == Ty::Int
                    && (v < lo || v > hi)
                {
                    return Err(TypeError::new(
                        Code::IrValueOutOfRange,
                        format!("{v} is assigned to `{}` of range int[{lo},{hi}]", d.name()),
                    ));
                }
                Ok(())
            }
        }
    }
}

fn clock_exists(net: &Network, c: ClockId) -> Result<(), TypeError> {
    if net.clock_decl(c).is_some() {
        Ok(())
    } else {
        Err(TypeError::new(
            Code::IrDanglingId,
            format!("clock {c} does not exist in this network"),
        ))
    }
}

#[cfg(test)]
mod tests {
    //! The parallel checks report what one thread checking everything in
    //! order reports, whatever the number of threads.

    #![allow(clippy::unwrap_used)]

    use super::*;
    use crate::ir::{Branchpoint, Edge, Expr, Location, LocationId, Origin, Rate, Update};

    /// A network with more globals than [`DECL_CHUNK`] and more automata
    /// than [`CHUNK`], with invalid declarations of every kind spread over
    /// the chunks (and, with `duplicate`, a global name declared twice).
    fn broken(duplicate: bool) -> Network {
        let mut net = Network::new();
        for i in 0..10 {
            let name = if i == 3 {
                "1bad".to_string()
            } else {
                format!("k{i}")
            };
            net.add_const(name, if i == 7 { i64::MAX } else { i });
        }
        for i in 0..3 * DECL_CHUNK {
            let (lo, hi, init) = match i % 5000 {
                17 => (5, 1, 3),
                4321 => (0, 3, 9),
                _ => (0, 3, 0),
            };
            let name = match i {
                100 => "int".to_string(),
                20_000 => "v 20000".to_string(),
                _ => format!("v{i}"),
            };
            net.add_int(name, lo, hi, init);
        }
        if duplicate {
            net.add_bool("v5", false);
        }
        net.add_double("d", f64::NAN);
        for i in 0..100 {
            let c = net.add_clock(if i == 42 {
                "c-x".to_string()
            } else {
                format!("c{i}")
            });
            if i == 60 {
                net.set_clock_owner(c, AutomatonId::from_index(1 << 30));
            }
        }
        for i in 0..50 {
            if i == 9 {
                net.add_channel_array(format!("ch{i}"), 0);
            } else {
                net.add_channel(format!("ch{i}"));
            }
        }
        for i in 0..2 * CHUNK + 5 {
            if i == CHUNK + 7 {
                // A large automaton, checked on its own: a location named
                // like a clock, a repeated location, a missing rate.
                // Also: a clock of A0's, a strict invariant, a zero rate, a
                // weight off a branchpoint, a dangling edge target and a
                // branchpoint without edges.
                let id = net.add_automaton("Large", Origin::Other(String::new()));
                let c0 = net.add_clock_owned("owned_by_a0", AutomatonId::from_index(0));
                let a = net.automaton_mut(id).unwrap();
                let idle = a.add_location(Location::normal("idle"));
                a.set_initial(idle);
                for k in 0..LARGE {
                    let name = match k {
                        500 => "c7".to_string(),
                        9000 | 12_000 => "twice".to_string(),
                        _ => format!("l{k}"),
                    };
                    let l = match k {
                        7000 => {
                            Location::normal(name).with_invariant(Expr::clock(c0).lt(Expr::int(3)))
                        }
                        11_000 => Location::normal(name).with_rate(Rate::new(0, 1)),
                        _ => Location::urgent(name),
                    };
                    let l = a.add_location(l);
                    let e = Edge::new(idle, l);
                    a.add_edge(match k {
                        6000 => e.with_weight(2),
                        13_000 => e.with_update(Update::reset(c0)),
                        _ => e,
                    });
                }
                a.add_edge(Edge::new(idle, LocationId::from_index(1 << 20)));
                a.add_branchpoint(Branchpoint::new());
            }
            let name = match i % 1000 {
                999 => format!("a.{i}"),
                _ => format!("A{i}"),
            };
            let id = net.add_automaton(name, Origin::Other(String::new()));
            let a = net.automaton_mut(id).unwrap();
            let l = a.add_location(Location::urgent(if i % 700 == 5 { "v12" } else { "idle" }));
            if i % 900 != 1 {
                a.set_initial(l);
            }
        }
        net
    }

    /// What a single validator reports, checking the declarations and then
    /// every automaton in order on the calling thread.
    fn in_order(net: &Network) -> Diagnostics {
        let declared = net.global_count();
        let globals = if net.distinct_names() == declared {
            Globals::Distinct
        } else {
            Globals::Table(Cow::Owned(crate::hash::map_with_capacity(declared)))
        };
        let mut v = Validator {
            net,
            out: Diagnostics::new(),
            globals,
        };
        v.declarations_in(0, declared);
        let mut scratch = Scratch::default();
        for (i, a) in net.automata().iter().enumerate() {
            v.automaton(AutomatonId::from_index(i), a, &mut scratch);
        }
        v.out
    }

    fn with_threads(n: usize, net: &Network) -> Diagnostics {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| net.validate())
    }

    #[test]
    fn diagnostics_do_not_depend_on_the_thread_count() {
        for duplicate in [false, true] {
            let net = broken(duplicate);
            assert_eq!(net.distinct_names() == net.global_count(), !duplicate);
            let one = with_threads(1, &net);
            let four = with_threads(4, &net);
            assert_eq!(one, four, "duplicate: {duplicate}");
            assert_eq!(one, in_order(&net), "duplicate: {duplicate}");
            let codes: Vec<Code> = one.iter().map(|d| d.code).collect();
            let mut expected = vec![
                Code::IrInvalidName,        // 1bad
                Code::IrNumberRange,        // k7
                Code::IrInvalidDeclaration, // v17
                Code::IrInvalidName,        // int (v100)
                Code::IrValueOutOfRange,    // v4321
                Code::IrInvalidDeclaration, // v5017
                Code::IrValueOutOfRange,    // v9321
                Code::IrInvalidDeclaration, // v10017
                Code::IrValueOutOfRange,    // v14321
                Code::IrInvalidDeclaration, // v15017
                Code::IrValueOutOfRange,    // v19321
                Code::IrInvalidName,        // v 20000
                Code::IrInvalidDeclaration, // v20017
                Code::IrValueOutOfRange,    // v24321
            ];
            if duplicate {
                expected.push(Code::IrDuplicateName);
            }
            expected.extend([
                Code::IrNumberRange,        // d
                Code::IrInvalidName,        // c-x
                Code::IrDanglingId,         // owner of c60
                Code::IrInvalidDeclaration, // ch9
            ]);
            expected.extend([Code::IrInvalidName; 4]); // a.999 … a.3999
            assert_eq!(
                codes[..expected.len()],
                expected[..],
                "duplicate: {duplicate}"
            );
            // Then the automata, in order: a location named like a variable
            // (A5, A705, …) and a missing initial location (A1, A901, …).
            let rest: Vec<(Code, &str)> = one.0[expected.len()..]
                .iter()
                .map(|d| (d.code, d.message.as_str()))
                .take(4)
                .collect();
            assert_eq!(
                rest,
                [
                    (
                        Code::IrMissingInitial,
                        "automaton `A1` has no initial location"
                    ),
                    (
                        Code::IrDuplicateName,
                        "location name `v12` is also the name of a variable; location names share UPPAAL's global namespace"
                    ),
                    (
                        Code::IrDuplicateName,
                        "location name `v12` is also the name of a variable; location names share UPPAAL's global namespace"
                    ),
                    (
                        Code::IrMissingInitial,
                        "automaton `A901` has no initial location"
                    ),
                ]
            );
        }
    }

    #[test]
    fn a_large_automaton_is_reported_in_its_place() {
        let net = broken(false);
        let d = with_threads(2, &net);
        let messages: Vec<&str> = d.iter().map(|d| d.message.as_str()).collect();
        let at = messages
            .iter()
            .position(|m| m.starts_with("`Large` uses clock"))
            .unwrap();
        assert_eq!(
            messages[at - 1..at + 10],
            [
                "automaton `A1801` has no initial location",
                "`Large` uses clock `owned_by_a0`, which is owned by `A0`",
                "location name `c7` is also the name of a clock; location names share UPPAAL's global namespace",
                "two locations of `Large` are named `twice`",
                "edge 6000 (`idle` → `l6000`) has weight 2 but does not leave a branchpoint",
                "the target of edge 16384, location loc1048576, does not exist",
                "location `idle` of `Large` lets time pass without bound but has no exponential rate",
                "the invariant `owned_by_a0 < 3` is strict",
                "the exponential rate 0:1 is not positive",
                "branchpoint 0 of `Large` has no outgoing edge",
                "location name `v12` is also the name of a variable; location names share UPPAAL's global namespace",
            ]
        );
    }

    #[test]
    fn small_networks_are_checked_in_order() {
        let mut net = Network::new();
        net.add_int("x", 2, 1, 0);
        net.add_const("int", 1);
        let a = net.add_automaton("P", Origin::Other(String::new()));
        net.automaton_mut(a)
            .unwrap()
            .add_location(Location::urgent("x"));
        let d = with_threads(2, &net);
        assert_eq!(d, in_order(&net));
        let codes: Vec<Code> = d.iter().map(|d| d.code).collect();
        assert_eq!(
            codes,
            [
                Code::IrInvalidName,
                Code::IrInvalidDeclaration,
                Code::IrDuplicateName,
                Code::IrMissingInitial
            ]
        );
    }
}
