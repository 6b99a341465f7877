//! Compile-time checks across macro items (re-exported by `__private`; not
//! a public API).
//!
//! Each macro sees only its own item: `#[plp]` does not know the graphs that
//! run the PLP, `control_graph!` does not know the PLPs' parameters, and
//! `system!` does not know what its PLPs and graphs contain. So every item
//! leaves a hidden `const` description of itself ([`PlpMeta`],
//! [`GraphMeta`], the world's [`World`](super::World) constants), and the
//! macros that use an item emit `const _: () = …;` blocks that compare those
//! descriptions with the `const fn`s below. A finding becomes a `panic!` in
//! the const block, which rustc reports as a compile error at the user's
//! token the block is spanned with (the binding, the node's PLP path, the
//! entry of `plps: […]` or `graphs: […]`).
//!
//! The functions never panic themselves (a panic inside them would point the
//! error at this file): they return the message, and the generated block
//! panics with it. Messages follow the macros' style: the text, the code in
//! brackets, then `= help: …` lines.

use plp_core::Code;

/// The capacity of a message; longer messages are cut with `…`.
const CAP: usize = 1024;

/// A message built in const context (`panic!("{}", m.as_str())`).
#[derive(Clone, Copy)]
pub struct Msg {
    buf: [u8; CAP],
    len: usize,
    cut: bool,
}

impl Msg {
    /// An empty message.
    pub const fn new() -> Msg {
        Msg {
            buf: [0; CAP],
            len: 0,
            cut: false,
        }
    }

    /// Appends a text (cut on a character boundary, and marked with `…`,
    /// when the buffer is full; nothing is appended after a cut).
    pub const fn push(mut self, s: &str) -> Msg {
        let b = s.as_bytes();
        let mut i = 0;
        while i < b.len() && !self.cut {
            let width = match b[i] {
                0..0x80 => 1,
                0xE0..0xF0 => 3,
                0xF0.. => 4,
                _ => 2,
            };
            // Leave room for the 3-byte `…`.
            if self.len + width + 3 > CAP || i + width > b.len() {
                let dots = "…".as_bytes();
                let mut k = 0;
                while k < dots.len() {
                    self.buf[self.len] = dots[k];
                    self.len += 1;
                    k += 1;
                }
                self.cut = true;
                return self;
            }
            let mut k = 0;
            while k < width {
                self.buf[self.len] = b[i + k];
                self.len += 1;
                k += 1;
            }
            i += width;
        }
        self
    }

    /// Appends several texts.
    pub const fn all(mut self, parts: &[&str]) -> Msg {
        let mut i = 0;
        while i < parts.len() {
            self = self.push(parts[i]);
            i += 1;
        }
        self
    }

    /// Appends `` `a`, `b`, `c` ``.
    const fn names(mut self, names: &[&str]) -> Msg {
        let mut i = 0;
        while i < names.len() {
            if i > 0 {
                self = self.push(", ");
            }
            self = self.all(&["`", names[i], "`"]);
            i += 1;
        }
        self
    }

    /// The text.
    pub const fn as_str(&self) -> &str {
        match core::str::from_utf8(self.buf.split_at(self.len).0) {
            Ok(s) => s,
            Err(_) => "(message not representable)",
        }
    }
}

impl Default for Msg {
    fn default() -> Msg {
        Msg::new()
    }
}

impl std::fmt::Debug for Msg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

pub use plp_core::suggest::str_eq;
// The "did you mean" of these checks is plp's one rule, which const
// evaluation can run.
use plp_core::suggest::closest as suggest;

const fn contains(list: &[&str], s: &str) -> bool {
    let mut i = 0;
    while i < list.len() {
        if str_eq(list[i], s) {
            return true;
        }
        i += 1;
    }
    false
}

/// A world as `#[plp::world]` identifies it: its name, and an identity that
/// differs between two worlds unless they declare exactly the same things.
#[derive(Clone, Copy, Debug)]
pub struct WorldId {
    /// The struct's name.
    pub name: &'static str,
    /// The name and a hash of the declarations.
    pub id: &'static str,
}

/// A quantity: its value scaled by 10^18 (exact for the model's decimals),
/// and its text for messages.
#[derive(Clone, Copy, Debug)]
pub struct Quantity {
    /// `value × 10^18` (`i128::MAX` when it does not fit).
    pub scaled: i128,
    /// The number as written.
    pub text: &'static str,
}

/// A resource the world declares.
#[derive(Clone, Copy, Debug)]
pub struct Resource {
    /// Its name.
    pub name: &'static str,
    /// Its capacity (`None`: one unit, an exclusive resource).
    pub capacity: Option<Quantity>,
}

/// A resource a PLP requires.
#[derive(Clone, Copy, Debug)]
pub struct ResourceUse {
    /// The resource's name.
    pub name: &'static str,
    /// The quantity (`None`: exclusive use).
    pub quantity: Option<Quantity>,
}

/// The values a numeric parameter admits, scaled by 10^18 like
/// [`Quantity`]: `lo, lo + step, …, hi`.
#[derive(Clone, Copy, Debug)]
pub struct ParamRange {
    /// The lowest value.
    pub lo: i128,
    /// The highest value.
    pub hi: i128,
    /// The step (1 for integers, the resolution for reals).
    pub step: i128,
    /// The type as the model prints it (`int[0, 3]`).
    pub text: &'static str,
}

/// What `#[plp]` records about a PLP for the other macros (`__META`).
#[derive(Clone, Copy, Debug)]
pub struct PlpMeta {
    /// The PLP's name in the model.
    pub name: &'static str,
    /// Its parameters, in order (their types are `Param<i>::Ty`).
    pub params: &'static [&'static str],
    /// The range of each parameter (`None` for booleans).
    pub ranges: &'static [Option<ParamRange>],
    /// The input parameters every invocation must bind.
    pub required: &'static [&'static str],
    /// The PLPs it names in `parallel(…)` and `mutex(…)`.
    pub modules: &'static [&'static str],
    /// The resources it requires.
    pub resources: &'static [ResourceUse],
    /// How a run of it can fail (`Plp::failure_names`), for failure edges
    /// and outcomes (`on_failure(slip)`, `grasp.failed_slip`).
    pub failures: &'static [&'static str],
    /// The names its expressions read, besides its parameters.
    pub reads: &'static [&'static str],
    /// The names it assigns, besides its parameters.
    pub writes: &'static [&'static str],
    /// The world it names (`world = …`); its expressions and resources were
    /// checked against that world.
    pub world: Option<WorldId>,
}

/// An invocation of a PLP in a graph, for the name checks of `system!`.
#[derive(Clone, Copy, Debug)]
pub struct RunMeta {
    /// The PLP run.
    pub plp: &'static PlpMeta,
    /// The names its bindings and updates read (they may also read the
    /// PLP's parameters).
    pub reads: &'static [&'static str],
    /// The names its updates assign.
    pub writes: &'static [&'static str],
}

/// What `control_graph!` records about a graph for `system!` (`__META`).
#[derive(Clone, Copy, Debug)]
pub struct GraphMeta {
    /// The graph's name in the model.
    pub name: &'static str,
    /// The names of the PLPs it runs.
    pub plps: &'static [&'static str],
    /// The names its guards and node and branch updates read.
    pub reads: &'static [&'static str],
    /// The names its node and branch updates assign.
    pub writes: &'static [&'static str],
    /// Its invocations.
    pub runs: &'static [RunMeta],
    /// The world it names (`world = …`).
    pub world: Option<WorldId>,
}

/// The type of the parameter at index `I` of a PLP: implemented by the
/// PLP's hidden `__Params` type, so that a graph's binding is type-checked
/// against the parameter it names.
pub trait Param<const I: usize> {
    /// The Rust type of the parameter (`bool`, `i64`, `f64`).
    type Ty;
}

/// The index of the parameter `param` of `plp`, or PLP0113.
pub const fn param_index(plp: &PlpMeta, param: &str) -> Result<usize, Msg> {
    let mut i = 0;
    while i < plp.params.len() {
        if str_eq(plp.params[i], param) {
            return Ok(i);
        }
        i += 1;
    }
    let m = Msg::new().all(&[
        "`",
        plp.name,
        "` has no parameter named `",
        param,
        "` [",
        Code::UnknownParameter.as_str(),
        "]\n  = help: ",
    ]);
    Err(match suggest(param, plp.params) {
        Some(s) => m.all(&["did you mean `", s, "`?"]),
        None if plp.params.is_empty() => m.all(&["`", plp.name, "` has no parameters"]),
        None => m
            .all(&["the parameters of `", plp.name, "` are "])
            .names(plp.params),
    })
}

/// Whether `failure` names failures of `plp`: one of its failures, or
/// `concurrent` / `resource` when it has numbered ones.
const fn has_failure(plp: &PlpMeta, failure: &str) -> bool {
    if contains(plp.failures, failure) {
        return true;
    }
    if !(str_eq(failure, "concurrent") || str_eq(failure, "resource")) {
        return false;
    }
    let stem = failure.as_bytes();
    let mut i = 0;
    while i < plp.failures.len() {
        let f = plp.failures[i].as_bytes();
        if f.len() > stem.len() && f[stem.len()] == b'_' {
            let mut k = 0;
            let mut same = true;
            while k < stem.len() {
                if f[k] != stem[k] {
                    same = false;
                }
                k += 1;
            }
            if same {
                return true;
            }
        }
        i += 1;
    }
    false
}

/// PLP0123: a failure edge of a run of `plp` names a failure it does not have.
pub const fn failure_named(plp: &PlpMeta, failure: &str) -> Option<Msg> {
    if has_failure(plp, failure) {
        return None;
    }
    let m = Msg::new().all(&[
        "`",
        plp.name,
        "` has no failure named `",
        failure,
        "` [",
        Code::UnknownFailure.as_str(),
        "]\n  = help: ",
    ]);
    Some(match suggest(failure, plp.failures) {
        Some(s) => m.all(&["did you mean `", s, "`?"]),
        None => m
            .all(&["the failures of `", plp.name, "` are "])
            .names(plp.failures),
    })
}

/// PLP0002: a condition reads an outcome `plp.<outcome>` that `plp` does
/// not have (`idle`, `running`, `succeeded`, `failed`, `failed_<failure>`).
pub const fn outcome_named(plp: &PlpMeta, outcome: &str) -> Option<Msg> {
    const BASIC: &[&str] = &["idle", "running", "succeeded", "failed"];
    if contains(BASIC, outcome) {
        return None;
    }
    let bytes = outcome.as_bytes();
    let prefix = b"failed_";
    let mut failed = bytes.len() > prefix.len();
    let mut k = 0;
    while failed && k < prefix.len() {
        if bytes[k] != prefix[k] {
            failed = false;
        }
        k += 1;
    }
    let failure = match (failed, outcome.split_at_checked(prefix.len())) {
        (true, Some((_, f))) => Some(f),
        _ => None,
    };
    if let Some(f) = failure
        && has_failure(plp, f)
    {
        return None;
    }
    let m = Msg::new().all(&[
        "`",
        plp.name,
        "` has no outcome `",
        outcome,
        "` [",
        Code::UnknownName.as_str(),
        "]\n  = help: ",
    ]);
    let near = match failure {
        Some(f) => match suggest(f, plp.failures) {
            Some(s) => Some(("failed_", s)),
            None => None,
        },
        None => match suggest(outcome, BASIC) {
            Some(s) => Some(("", s)),
            None => None,
        },
    };
    Some(match near {
        Some((pre, s)) => m.all(&["did you mean `", plp.name, ".", pre, s, "`?"]),
        None => m.push(
            "a PLP's outcomes are `idle`, `running`, `succeeded`, `failed` and `failed_<failure>`",
        ),
    })
}

/// PLP0114: an invocation of `plp` binding `bound` leaves required inputs
/// unbound. Not reported while a binding names an unknown parameter: that
/// one is reported (PLP0113), with the likely intended name.
pub const fn missing_bindings(plp: &PlpMeta, bound: &[&str]) -> Option<Msg> {
    let mut k = 0;
    while k < bound.len() {
        if !contains(plp.params, bound[k]) {
            return None;
        }
        k += 1;
    }
    let mut missing = [""; 32];
    let mut n = 0;
    let mut i = 0;
    while i < plp.required.len() {
        if !contains(bound, plp.required[i]) && n < missing.len() {
            missing[n] = plp.required[i];
            n += 1;
        }
        i += 1;
    }
    if n == 0 {
        return None;
    }
    let missing = missing.split_at(n).0;
    let mut m = Msg::new()
        .push(if n == 1 {
            "the input parameter "
        } else {
            "the input parameters "
        })
        .names(missing)
        .all(&[
            " of `",
            plp.name,
            if n == 1 {
                "` is not bound"
            } else {
                "` are not bound"
            },
            " [",
            Code::MissingBinding.as_str(),
            "]\n  = help: bind ",
            if n == 1 { "it" } else { "them" },
            " in the invocation: `run ",
            plp.name,
            "(",
        ]);
    let mut i = 0;
    while i < missing.len() {
        if i > 0 {
            m = m.push(", ");
        }
        m = m.all(&[missing[i], " = …"]);
        i += 1;
    }
    Some(m.push(")`"))
}

/// PLP0111: a binding gives the parameter `param` of `plp` the constant
/// `value`, outside the parameter's type. (An unknown parameter is PLP0113,
/// reported by the binding's other check.)
pub const fn binding_in_range(plp: &PlpMeta, param: &str, value: Quantity) -> Option<Msg> {
    let Ok(i) = param_index(plp, param) else {
        return None;
    };
    if i >= plp.ranges.len() {
        return None;
    }
    let Some(r) = plp.ranges[i] else {
        return None;
    };
    let v = value.scaled;
    let on_grid = r.step <= 0 || (v - r.lo) % r.step == 0;
    if r.lo <= v && v <= r.hi && on_grid {
        return None;
    }
    Some(Msg::new().all(&[
        "the value ",
        value.text,
        " is outside the type ",
        r.text,
        " of the parameter `",
        param,
        "` of `",
        plp.name,
        "` [",
        Code::ValueOutOfRange.as_str(),
        "]\n  = help: values of ",
        r.text,
        if r.step == 1_000_000_000_000_000_000 {
            " lie in its range"
        } else {
            " lie in its range and are multiples of its resolution from its lower bound"
        },
    ]))
}

/// PLP0601: the graph `graph` runs PLPs that are not among `plps`, the
/// names of the system's `plps: […]`.
pub const fn graph_plps_listed(graph: &GraphMeta, plps: &[&str], system: &str) -> Option<Msg> {
    let mut missing = [""; 32];
    let mut n = 0;
    let mut i = 0;
    while i < graph.plps.len() {
        let p = graph.plps[i];
        if !contains(plps, p) && !contains(missing.split_at(n).0, p) && n < missing.len() {
            missing[n] = p;
            n += 1;
        }
        i += 1;
    }
    if n == 0 {
        return None;
    }
    let missing = missing.split_at(n).0;
    let m = Msg::new()
        .all(&["the control graph `", graph.name, "` runs "])
        .names(missing)
        .all(&[
            if n == 1 { ", which is" } else { ", which are" },
            " not in the `plps: [...]` of the system `",
            system,
            "` [",
            Code::PlpNotListed.as_str(),
            "]\n  = help: add ",
        ])
        .names(missing)
        .push(" to `plps: [...]`");
    Some(m)
}

/// PLP0601: the PLP `plp` names concurrent modules that are not among
/// `plps`.
pub const fn modules_listed(plp: &PlpMeta, plps: &[&str], system: &str) -> Option<Msg> {
    let mut i = 0;
    while i < plp.modules.len() {
        let other = plp.modules[i];
        if !contains(plps, other) {
            return Some(Msg::new().all(&[
                "`",
                plp.name,
                "` names `",
                other,
                "` as a concurrent module (`parallel` / `mutex`), but `",
                other,
                "` is not in the `plps: [...]` of the system `",
                system,
                "` [",
                Code::PlpNotListed.as_str(),
                "]\n  = help: add `",
                other,
                "` to `plps: [...]`, or remove the module from `",
                plp.name,
                "`",
            ]));
        }
        i += 1;
    }
    None
}

/// PLP0602: an item (`what` = "PLP" or "control graph") written against
/// `item_world` is used in a system whose world is `system_world`.
pub const fn same_world(
    what: &str,
    name: &str,
    item_world: Option<WorldId>,
    system: &str,
    system_world: Option<WorldId>,
) -> Option<Msg> {
    let Some(w) = item_world else {
        return None;
    };
    let m = Msg::new().all(&[
        "the ",
        what,
        " `",
        name,
        "` is written against the world `",
        w.name,
        "`, but ",
    ]);
    match system_world {
        None => Some(m.all(&[
            "the system `",
            system,
            "` names no world [",
            Code::WorldMismatch.as_str(),
            "]\n  = help: add `world: ",
            w.name,
            ",` to the system",
        ])),
        Some(s) if str_eq(s.id, w.id) => None,
        Some(s) if str_eq(s.name, w.name) => Some(m.all(&[
            "the system `",
            system,
            "` has another world of that name [",
            Code::WorldMismatch.as_str(),
            "]\n  = help: name the same world struct in both (`world = …` and `world: …`)",
        ])),
        Some(s) => Some(m.all(&[
            "the system `",
            system,
            "` has the world `",
            s.name,
            "` [",
            Code::WorldMismatch.as_str(),
            "]\n  = help: write the ",
            what,
            " against the system's world (`world = ",
            s.name,
            "`), or use `world: ",
            w.name,
            "` in the system",
        ])),
    }
}

/// PLP0115 / PLP0121: the resources a PLP requires, against those of the
/// system's world (for PLPs that name no world; the others were checked at
/// their `resource(…)` key).
pub const fn resources_declared(
    plp: &PlpMeta,
    world: Option<WorldId>,
    resources: &[Resource],
) -> Option<Msg> {
    if plp.world.is_some() {
        return None;
    }
    let mut names = [""; 64];
    let mut n = 0;
    while n < resources.len() && n < names.len() {
        names[n] = resources[n].name;
        n += 1;
    }
    let names = names.split_at(n).0;
    let mut i = 0;
    while i < plp.resources.len() {
        let r = plp.resources[i];
        let mut found = None;
        let mut j = 0;
        while j < resources.len() {
            if str_eq(resources[j].name, r.name) {
                found = Some(resources[j]);
                break;
            }
            j += 1;
        }
        let Some(decl) = found else {
            let m = Msg::new().all(&[
                "`",
                plp.name,
                "` requires the unknown resource `",
                r.name,
                "` [",
                Code::UnknownResource.as_str(),
                "]\n  = help: ",
            ]);
            return Some(match (suggest(r.name, names), world) {
                (Some(s), _) => m.all(&["did you mean `", s, "`?"]),
                (None, Some(w)) => m.all(&[
                    "declare it in the world `",
                    w.name,
                    "`: `#[plp::world(resources(",
                    r.name,
                    "))]`",
                ]),
                (None, None) => m.all(&[
                    "declare it in a world (`#[plp::world(resources(",
                    r.name,
                    "))]`) and name that world in the system (`world: …`)",
                ]),
            });
        };
        if let Some(q) = r.quantity {
            let (cap, cap_text) = match decl.capacity {
                Some(c) => (c.scaled, c.text),
                None => (1_000_000_000_000_000_000, "1"),
            };
            if q.scaled > cap {
                return Some(Msg::new().all(&[
                    "`",
                    plp.name,
                    "` requires ",
                    q.text,
                    " of `",
                    r.name,
                    "`, which has capacity ",
                    cap_text,
                    " [", Code::InvalidResourceUse.as_str(), "]\n  = help: the PLP could never start: lower the quantity or raise the resource's capacity",
                ]));
            }
        }
        i += 1;
    }
    None
}

/// The names a world declares, for the name checks of items that name no
/// world.
#[derive(Clone, Copy, Debug)]
pub struct Names {
    /// The world (`None`: the system names none).
    pub world: Option<WorldId>,
    /// Its variables.
    pub variables: &'static [&'static str],
    /// Its constants.
    pub constants: &'static [&'static str],
}

/// The closest of several candidate lists.
const fn suggest_in<'a>(word: &str, lists: &[&[&'a str]]) -> Option<&'a str> {
    let mut best: Option<&str> = None;
    let mut best_d = usize::MAX;
    let mut i = 0;
    while i < lists.len() {
        if let Some(s) = suggest(word, lists[i]) {
            let d = plp_core::suggest::edit_distance(word, s);
            if d < best_d {
                best = Some(s);
                best_d = d;
            }
        }
        i += 1;
    }
    best
}

/// PLP0002 / PLP0004: the names an item reads and writes, against the
/// world's (and `params`, the parameters in scope).
const fn access(
    what: &str,
    item: &str,
    reads: &[&str],
    writes: &[&str],
    params: &[&str],
    names: &Names,
) -> Option<Msg> {
    let world = match names.world {
        Some(w) => w.name,
        None => "",
    };
    let mut i = 0;
    while i < reads.len() {
        let n = reads[i];
        if !contains(names.variables, n) && !contains(names.constants, n) && !contains(params, n) {
            let m = Msg::new().all(&["the ", what, " `", item, "` reads `", n, "`"]);
            return Some(unknown_name(m, n, world, params, names));
        }
        i += 1;
    }
    let mut i = 0;
    while i < writes.len() {
        let n = writes[i];
        if contains(params, n) || contains(names.variables, n) {
            i += 1;
            continue;
        }
        if contains(names.constants, n) {
            return Some(Msg::new().all(&[
                "the ",
                what,
                " `",
                item,
                "` assigns `",
                n,
                "`, a constant of the world `",
                world,
                "`, which cannot be assigned [",
                Code::AssignToConstant.as_str(),
                "]\n  = help: declare `",
                n,
                "` as a field of the world if it changes, or assign another variable",
            ]));
        }
        let m = Msg::new().all(&["the ", what, " `", item, "` assigns `", n, "`"]);
        return Some(unknown_name(m, n, world, params, names));
    }
    None
}

/// Completes "… reads `n`" with why it is unknown and a hint.
const fn unknown_name(m: Msg, n: &str, world: &str, params: &[&str], names: &Names) -> Msg {
    let m = if world.is_empty() {
        m.all(&[
            ", but the system names no world, so it declares no names [",
            Code::UnknownName.as_str(),
            "]\n  = help: ",
        ])
    } else {
        m.all(&[
            ", which the world `",
            world,
            "` does not declare [",
            Code::UnknownName.as_str(),
            "]\n  = help: ",
        ])
    };
    match suggest_in(n, &[names.variables, names.constants, params]) {
        Some(s) => m.all(&["did you mean `", s, "`?"]),
        None if world.is_empty() => m.push("add `world: …` to the system"),
        None => m.all(&["declare `", n, "` as a field of the world `", world, "`"]),
    }
}

/// PLP0002 / PLP0004 for a PLP that names no world: its names against the
/// system's world (a PLP that names its world was checked by rustc).
pub const fn plp_names_declared(plp: &PlpMeta, names: &Names) -> Option<Msg> {
    if plp.world.is_some() {
        return None;
    }
    access("PLP", plp.name, plp.reads, plp.writes, &[], names)
}

/// PLP0002 / PLP0004 for a graph that names no world: its names against the
/// system's world; an invocation also sees the parameters of its PLP.
pub const fn graph_names_declared(graph: &GraphMeta, names: &Names) -> Option<Msg> {
    if graph.world.is_some() {
        return None;
    }
    let found = access(
        "control graph",
        graph.name,
        graph.reads,
        graph.writes,
        &[],
        names,
    );
    if found.is_some() {
        return found;
    }
    let mut i = 0;
    while i < graph.runs.len() {
        let r = graph.runs[i];
        let found = access(
            "control graph",
            graph.name,
            r.reads,
            r.writes,
            r.plp.params,
            names,
        );
        if found.is_some() {
            return found;
        }
        i += 1;
    }
    None
}

/// PLP0104: two items of `plps: […]` or `graphs: […]` have the same model
/// name (an explicit `name = "…"` can make them collide).
pub const fn distinct_names(what: &str, a: &str, b: &str) -> Option<Msg> {
    if !str_eq(a, b) {
        return None;
    }
    Some(Msg::new().all(&[
        "duplicate ",
        what,
        " name: two ",
        what,
        "s of this system are named `",
        a,
        "` [",
        Code::DuplicateName.as_str(),
        "]\n  = help: give one of them another `name = \"…\"`",
    ]))
}

#[cfg(test)]
mod tests {
    use super::*;

    const MOVE_TO: PlpMeta = PlpMeta {
        name: "move_to",
        params: &["destination", "speed"],
        ranges: &[
            Some(ParamRange {
                lo: 0,
                hi: 3_000_000_000_000_000_000,
                step: 1_000_000_000_000_000_000,
                text: "int[0, 3]",
            }),
            None,
        ],
        required: &["destination"],
        modules: &["hold_key"],
        resources: &[
            ResourceUse {
                name: "arm",
                quantity: None,
            },
            ResourceUse {
                name: "power",
                quantity: Some(Quantity {
                    scaled: 5_000_000_000_000_000_000,
                    text: "5",
                }),
            },
        ],
        failures: &[
            "blocked",
            "general",
            "precondition",
            "no_condition",
            "no_outcome",
            "no_runtime",
            "concurrent_0",
            "resource_0",
            "resource_1",
            "termination",
        ],
        reads: &["robot_location", "doorway"],
        writes: &["robot_location"],
        world: None,
    };

    #[test]
    fn messages_are_built_in_const_context() {
        const M: Msg = Msg::new().all(&["a", "b"]).push("c");
        assert_eq!(M.as_str(), "abc");
        assert_eq!(Msg::new().names(&["x", "y"]).as_str(), "`x`, `y`");
    }

    #[test]
    fn long_messages_are_cut_on_a_character_boundary() {
        let mut m = Msg::new();
        for _ in 0..2 * CAP {
            m = m.push("é");
        }
        assert!(m.as_str().ends_with('…'));
        assert!(m.as_str().len() <= CAP);
        assert_eq!(m.push("more").as_str(), m.as_str());
    }

    #[test]
    fn distances_and_suggestions() {
        assert_eq!(
            suggest("destinaton", &["destination", "speed"]),
            Some("destination")
        );
        assert_eq!(suggest("zzz", &["destination"]), None);
    }

    #[test]
    fn parameters() {
        assert_eq!(param_index(&MOVE_TO, "speed").ok(), Some(1));
        let e = param_index(&MOVE_TO, "destinaton")
            .err()
            .unwrap_or_default();
        assert_eq!(
            e.as_str(),
            "`move_to` has no parameter named `destinaton` [PLP0113]\n  = help: did you mean `destination`?"
        );
        let e = param_index(&MOVE_TO, "zzz").err().unwrap_or_default();
        assert!(
            e.as_str()
                .ends_with("the parameters of `move_to` are `destination`, `speed`")
        );
    }

    #[test]
    fn bindings() {
        assert!(missing_bindings(&MOVE_TO, &["destination"]).is_none());
        assert!(missing_bindings(&MOVE_TO, &["destinaton"]).is_none());
        let m = missing_bindings(&MOVE_TO, &["speed"]).unwrap_or_default();
        assert_eq!(
            m.as_str(),
            "the input parameter `destination` of `move_to` is not bound [PLP0114]\n  = help: bind it in the invocation: `run move_to(destination = …)`"
        );
        let two = PlpMeta {
            required: &["a", "b"],
            ..MOVE_TO
        };
        let m = missing_bindings(&two, &[]).unwrap_or_default();
        assert_eq!(
            m.as_str(),
            "the input parameters `a`, `b` of `move_to` are not bound [PLP0114]\n  = help: bind them in the invocation: `run move_to(a = …, b = …)`"
        );
    }

    #[test]
    fn binding_values() {
        let q = |scaled, text| Quantity { scaled, text };
        assert!(
            binding_in_range(&MOVE_TO, "destination", q(2_000_000_000_000_000_000, "2")).is_none()
        );
        assert!(binding_in_range(&MOVE_TO, "speed", q(9, "9")).is_none());
        assert!(binding_in_range(&MOVE_TO, "nowhere", q(9, "9")).is_none());
        let m = binding_in_range(&MOVE_TO, "destination", q(9_000_000_000_000_000_000, "9"))
            .unwrap_or_default();
        assert_eq!(
            m.as_str(),
            "the value 9 is outside the type int[0, 3] of the parameter `destination` of `move_to` [PLP0111]\n  = help: values of int[0, 3] lie in its range"
        );
        let m = binding_in_range(&MOVE_TO, "destination", q(500_000_000_000_000_000, "0.5"));
        assert!(m.is_some());
    }

    #[test]
    fn systems() {
        let g = GraphMeta {
            name: "script",
            plps: &["move_to", "open_door", "open_door"],
            reads: &[],
            writes: &[],
            runs: &[],
            world: None,
        };
        assert!(graph_plps_listed(&g, &["move_to", "open_door"], "s").is_none());
        let m = graph_plps_listed(&g, &["move_to"], "s").unwrap_or_default();
        assert_eq!(
            m.as_str(),
            "the control graph `script` runs `open_door`, which is not in the `plps: [...]` of the system `s` [PLP0601]\n  = help: add `open_door` to `plps: [...]`"
        );
        assert!(modules_listed(&MOVE_TO, &["hold_key"], "s").is_none());
        assert!(modules_listed(&MOVE_TO, &[], "s").is_some());
        assert!(distinct_names("PLP", "a", "b").is_none());
        assert!(distinct_names("PLP", "a", "a").is_some());
    }

    #[test]
    fn worlds() {
        let door = WorldId {
            name: "Door",
            id: "Door#1",
        };
        let other = WorldId {
            name: "Door",
            id: "Door#2",
        };
        let lab = WorldId {
            name: "Lab",
            id: "Lab#1",
        };
        assert!(same_world("PLP", "p", None, "s", Some(door)).is_none());
        assert!(same_world("PLP", "p", Some(door), "s", Some(door)).is_none());
        for (w, s) in [(door, None), (door, Some(other)), (door, Some(lab))] {
            let m = same_world("PLP", "p", Some(w), "s", s).unwrap_or_default();
            assert!(m.as_str().contains("[PLP0602]"), "{m:?}");
        }
    }

    #[test]
    fn names() {
        let w = Names {
            world: Some(WorldId {
                name: "Door",
                id: "Door#1",
            }),
            variables: &["robot_location", "door_open"],
            constants: &["doorway"],
        };
        assert!(plp_names_declared(&MOVE_TO, &w).is_none());
        let typo = PlpMeta {
            reads: &["dor_open"],
            ..MOVE_TO
        };
        let m = plp_names_declared(&typo, &w).unwrap_or_default();
        assert_eq!(
            m.as_str(),
            "the PLP `move_to` reads `dor_open`, which the world `Door` does not declare [PLP0002]\n  = help: did you mean `door_open`?"
        );
        let constant = PlpMeta {
            writes: &["doorway"],
            ..MOVE_TO
        };
        let m = plp_names_declared(&constant, &w).unwrap_or_default();
        assert!(m.as_str().contains("[PLP0004]"), "{m:?}");
        const RUN: RunMeta = RunMeta {
            plp: &MOVE_TO,
            reads: &["destination", "doorway"],
            writes: &["speed"],
        };
        let g = GraphMeta {
            name: "script",
            plps: &["move_to"],
            reads: &["door_open"],
            writes: &[],
            runs: &[RUN],
            world: None,
        };
        assert!(graph_names_declared(&g, &w).is_none());
        let none = Names {
            world: None,
            variables: &[],
            constants: &[],
        };
        let m = graph_names_declared(&g, &none).unwrap_or_default();
        assert!(m.as_str().contains("names no world"), "{m:?}");
    }

    #[test]
    fn resources() {
        let cap = |scaled, text| Some(Quantity { scaled, text });
        let world = [
            Resource {
                name: "arm",
                capacity: None,
            },
            Resource {
                name: "power",
                capacity: cap(10_000_000_000_000_000_000, "10"),
            },
        ];
        assert!(resources_declared(&MOVE_TO, None, &world).is_none());
        let low = [
            world[0],
            Resource {
                name: "power",
                capacity: cap(4_000_000_000_000_000_000, "4"),
            },
        ];
        let m = resources_declared(&MOVE_TO, None, &low).unwrap_or_default();
        assert!(
            m.as_str()
                .starts_with("`move_to` requires 5 of `power`, which has capacity 4 [PLP0121]")
        );
        let m = resources_declared(&MOVE_TO, None, &world[1..]).unwrap_or_default();
        assert!(
            m.as_str()
                .starts_with("`move_to` requires the unknown resource `arm` [PLP0115]")
        );
    }

    #[test]
    fn failures_and_outcomes_are_named() {
        assert!(failure_named(&MOVE_TO, "blocked").is_none());
        assert!(failure_named(&MOVE_TO, "concurrent").is_none());
        assert!(failure_named(&MOVE_TO, "resource_1").is_none());
        let m = failure_named(&MOVE_TO, "blokced").unwrap_or_default();
        assert_eq!(
            m.as_str(),
            "`move_to` has no failure named `blokced` [PLP0123]\n  = help: did you mean `blocked`?"
        );
        assert!(outcome_named(&MOVE_TO, "succeeded").is_none());
        assert!(outcome_named(&MOVE_TO, "failed_blocked").is_none());
        assert!(outcome_named(&MOVE_TO, "failed_resource").is_none());
        let m = outcome_named(&MOVE_TO, "failed_blokced").unwrap_or_default();
        assert_eq!(
            m.as_str(),
            "`move_to` has no outcome `failed_blokced` [PLP0002]\n  = help: did you mean `move_to.failed_blocked`?"
        );
        let m = outcome_named(&MOVE_TO, "suceeded").unwrap_or_default();
        assert!(
            m.as_str().contains("did you mean `move_to.succeeded`?"),
            "{m:?}"
        );
    }
}
