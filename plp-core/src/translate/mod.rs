//! Translation: a checked [`System`] becomes a network of probabilistic timed
//! automata ([`crate::ir::Network`]) with the semantics below. This is the
//! formal meaning of every PLP field and control node; queries and traces use
//! the location and variable names given here.
//!
//! # Order and parallelism
//!
//! Global names and ids are handed out in model order (the model's
//! variables and constants, then per PLP, then per graph), in batches: the
//! candidate names are made and hashed in parallel, a batch in which no name
//! collides is entered at once, and one with a collision is claimed name by
//! name (`translate::names`), so the names are those of claiming one by one. Ids
//! follow from the order of the declarations, which are made in parallel
//! and added together. The automata themselves read only those declarations, so PLP automata and
//! control-node automata are built in parallel and then added in model order
//! with their diagnostics: the network, its names and the diagnostics do not
//! depend on the number of threads. (A PLP that declares a variable of its own,
//! the sample of an exact normal, gamma or lognormal runtime, is built again
//! in order, so that its variable keeps its place.) Node automata read only
//! what the PLPs' translation recorded about them, so a system given by
//! value ([`Input::Given`]) has its PLPs freed before they are built. The
//! globals are named once: every name the network's locations can have is
//! known from the model before (`translate::location_names`).
//!
//! # Numbers
//!
//! One clock tick is `1 / Scales::time` time units, chosen so that every time
//! literal (uniform bounds, constant runtimes, waits, time-outs, query bounds)
//! is a whole number of ticks; reals are integers in units of
//! `1 / Scales::value` ([`scale`]). Branch weights are the exact decimals of
//! the probabilities scaled to a common denominator: never truncated.
//!
//! # Variables
//!
//! | IR name | what it is |
//! |---|---|
//! | the model's name (`door_open`) | each system variable: `bool`, `int[lo,hi]`, or a real as `int[lo·V, hi·V]` |
//! | the model's name | each constant: `const int` (booleans are inlined) |
//! | `<plp>_<param>` | each PLP parameter, written by invocations (inputs) or by the PLP (outputs) |
//! | `<plp>_status` | `0` never run, `1` running, `2` last run succeeded, `3 + k` last run failed with failure `k` (its position in [`Plp::failure_names`](crate::model::Plp::failure_names)) |
//! | `<plp>_t` | the PLP's clock |
//! | `<resource>_used` | how much of a resource running PLPs hold |
//! | `<resource>_fresh` | how much of it the runs that start in this instant took (0 once they are judged) |
//! | `<a>_to_<b>` | control flag: node `a` finished and lets `b` start |
//! | `<graph>_busy` | number of active nodes of a graph |
//! | `<node>_tries` | the attempts of a node's run after the first (nodes whose runs retry) |
//!
//! Channels (all broadcast): `start_<plp>`, `done_<plp>`, `failed_<plp>`
//! (PLPs that some run recovers from), `go_<node>`, `changed` (see
//! `translate::emit`) and `settle` (below). A name that collides with another gets a numeric
//! suffix; [`Translation::lower_query`] maps the model's names for you.
//!
//! # A PLP
//!
//! ```text
//! wait ─start_p?─▶ start ─¬pre─▶ trap_precondition
//!                    │ pre ∧ case_k (status = 1)
//!                    ▼
//!                 choose_k ─w(success), resources taken─▶ [check] ─settle─▶ main ─runtime─▶ main_done ─goal, effects─▶ end ─done_p!─▶ wait
//!                    ├─w(mode m)─▶ failure_m ─failure runtime─▶ trap_failure_m
//!                    └─w(rest)───▶ failure_general ─▶ trap_failure_general
//! ```
//!
//! - `start` and every intermediate step are committed: a PLP's decisions at
//!   start are atomic. Preconditions are evaluated at start; if they fail, the
//!   PLP stops in `trap_precondition`. Conditional probabilities pick the first
//!   case whose condition holds; if none holds, `trap_no_condition`.
//! - Weights: success, each failure mode, and the general failure (given, or
//!   the remainder up to 1), all at the scale of their most precise literal.
//! - `main` holds for the success runtime (`translate::runtime`); a runtime of
//!   exactly 0 (`constant(0)`, `uniform(0, 0)`) makes it a committed
//!   location, so the run ends within the instant it starts. While in
//!   `main`, and once on entry (`check`), these are **judged once the
//!   instant has settled** (next section) and leave at once: a violated
//!   concurrency condition, a `parallel` module that is not running, a
//!   `mutex` module that is, another running PLP under `complete_mutex` →
//!   `trap_concurrent_<k>` (numbered in that order); a resource over its
//!   capacity → `trap_resource_<k>`; a success termination condition →
//!   `main_done`; a failure termination → `trap_failure_termination`.
//! - Resources are taken on the way into `check` (the failure branches do
//!   not hold them) and given back when the run ends. A run that starts in
//!   this instant loses a resource only if the runs starting with it took
//!   more than its capacity (`<r>_fresh > capacity`): then they all lose
//!   it. A run that held it before loses it whenever it is over capacity
//!   (`<r>_used > capacity`): so a PLP that takes a held resource makes the
//!   holders lose it and fail, and runs on.
//! - `main_done → end` applies the goal's assignments, then the side effects
//!   (conditional effects as `x = c ? v : x`), sets the status to 2, gives
//!   back the resources; `end` sends `done_p!` and returns to `wait`, or,
//!   when `repeat` holds, starts again without reporting done.
//! - Every trap records the failure in the status (`3 + k`) and gives back
//!   what the run holds. Without recovery, traps are final: the launcher
//!   that started the PLP waits for ever, so a script whose PLP failed does
//!   not finish (`graph.done` stays false). When some run recovers from the
//!   PLP's failures (next sections), every trap of it is a committed step
//!   that sends `failed_p!` and returns to `wait`: the failure's effects are
//!   applied, the status keeps the failure, and the PLP can be started
//!   again.
//!
//! **Maintain**: the success branch first waits `wait_maintain_true` (the
//! `time_until_true` distribution) unless the condition is initially true,
//! then makes the maintained condition true (its assignments, when it is a
//! conjunction of `x == c`, `b`, `!b`) and enters `main`; if the condition
//! becomes false while in `main`, `trap_maintained`. Success terminations
//! (conditions, or time-outs `t >= T`) end the run successfully; failure
//! terminations go to `trap_failure_termination`. Time-outs bound `main`'s
//! invariant.
//!
//! **Observe**: the choice is between observing (`1 − failure_to_observe`) and
//! `failure_observe → trap_failure_observe`. After `main` the result is written
//! to the output: with the `correct` probability the ground truth, otherwise
//! another value of the output's type (uniformly); without ground truth, any
//! value of the type (uniformly).
//!
//! **Detect**: `main` waits until the condition holds (checked on entry and on
//! every change), then `detected` decides by the true-positive probability
//! between success (after the `detection_time`, if any) and `trap_missed`.
//! With a false-positive rate λ, `main` also leaves, at rate λ while the
//! condition is false, through `false_positive` to success.
//!
//! # Instants settle before runs are judged
//!
//! Everything that happens in zero time at one instant happens before any
//! run is judged: a concurrent node starting all its successors, launchers
//! starting their first PLP (a wait of 0 is no wait), nodes finishing and
//! signalling their successors, PLPs ending (a runtime of 0 included),
//! updates, `changed` broadcasts. The conditions a running PLP watches
//! (concurrency conditions, `parallel` / `mutex` modules, `complete_mutex`,
//! resources, termination, maintained and detected conditions) are judged
//! on the **settled** state; a violation that persists once the instant
//! has settled still leaves `main` at once, in the same instant.
//!
//! The encoding uses standard constructs only. Every zero-time step of the
//! graph and the PLPs is committed. A run waiting to be judged sits in an
//! **urgent** location: `check` on entry, or `l_recheck` for a running
//! location `l`, which it enters on `changed?` when a watched condition
//! holds. UPPAAL lets no edge leave an urgent location while some automaton
//! is in a committed one, and lets no time pass while one is urgent: so the
//! judgement comes after every committed step of the instant and before
//! time moves on. Every edge that leaves `check` or `l_recheck` exists
//! twice, once sending and once receiving the broadcast `settle`: the first
//! run judged sends it, every other waiting run receives it, and all
//! guards of a broadcast are read in the state before it, so **every
//! waiting run is judged in one step, on the same settled state**. The
//! judgement's updates (a trap's status, the resources it gives back) add
//! up whatever the order of the receivers. Hence the results do not depend
//! on the order in which a concurrent node lists its successors, nor on
//! the order in which the engines (or UPPAAL) interleave committed steps.
//! The one thing left to the interleaving is what UPPAAL leaves to it
//! too: two timed events due at exactly the same time (two constant
//! runtimes that end together) happen one after the other, each followed
//! by its own settling; a violation that persists after both is caught
//! either way.
//!
//! # A control node
//!
//! ```text
//! idle ─go_n? [join]─▶ start ─updates─▶ [waiting] ─▶ work ─▶ done ─[join again]─▶ start
//!                                                             └─[else]──────────▶ idle
//! ```
//!
//! - A predecessor that finishes sets its flag `<pred>_to_<n>` and then sends
//!   `go_n!`; the join is `any` (some flag set) or `all` (every flag set since
//!   the node last started); starting clears the flags. A node that is busy
//!   when a predecessor finishes starts again from `done`, so no signal is lost.
//!   The root starts at time 0 in `start`, also when it sits in a loop.
//! - **launcher**: for each invocation, an optional delay (`delay_<i>`; a
//!   wait of 0 is none), the
//!   bindings and updates, `start_p!` (`running_<i>`, waiting for `done_p?`;
//!   output bindings are copied when it arrives). Starting a PLP that is still
//!   running leads to `start_conflict`.
//! - **probabilistic**: a branchpoint with the branch probabilities as exact
//!   weights; **conditional**: every branch whose condition holds may be taken
//!   (nondeterminism); none → `no_branch`; **concurrent**: sets every
//!   successor's flag, then signals them one by one.
//! - **fallback**: its runs one after another as a launcher's, until one
//!   succeeds: then `next`; a run that failed (after its retries) starts the
//!   next; when the last one has failed, the node's failure edge, or
//!   `stopped`.
//! - `<node>.done` is the location `done`, passed each time the node finishes;
//!   `<graph>.done` holds when no node of the graph is active.
//!
//! # Recovery
//!
//! ```text
//! running_i ─done_p?─▶ ran_i ─▶ (next run, or the node's successor)
//!     └─failed_p?─▶ failed_i ─[tries < n] tries += 1─▶ [retry_i] ─start_p!─▶ running_i
//!                       ├─[tries = n ∧ failure f] flag─▶ recover_k ─go_target!─▶ done
//!                       └─[tries = n, no edge]─────────▶ stopped
//! ```
//!
//! A run with `retry(n)` starts its PLP again (after `retry_i`, the retry
//! wait, when one is given) while fewer than `n` retries were made; the
//! counter `<node>_tries` is reset when the run succeeds or gives up. Then
//! its failure edges are tried in order: an edge for a named failure is
//! taken when the PLP's status is that failure, an edge without one takes
//! any failure; it sets the flag of its target, which `recover_k` signals,
//! and the node ends (the launcher's remaining runs are skipped). With no
//! matching edge the node stops in `stopped` (final, as a trap). A run
//! without recovery of a PLP that recovers elsewhere stops there too when
//! its PLP fails. The failure edges are successors of the node: the
//! launcher's `next` comes first, then the edges in run order (each with its
//! own flag).
//!
//! # Outcomes in conditions
//!
//! Conditions and queries may read the outcome of a PLP's last run:
//! `p.idle`, `p.running`, `p.succeeded` (status 0, 1, 2), `p.failed`
//! (status ≥ 3), `p.failed_<x>` (the status of failure `x`;
//! `p.failed_concurrent` and `p.failed_resource` for any numbered one).

use crate::hash::{HashMap, HashSet};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};
use crate::ir::{self, AutomatonId, ChannelId, ClockId, Network, VarId, VarKind, VarOrigin};
use crate::model::{
    ConcurrentModule, ControlGraph, ParameterKind, Plp, PlpBody, Resource, ResourceUse, System,
    Value, VarType,
};

mod emit;
mod graph;
mod location_names;
mod lower;
mod names;
mod node_locations;
mod plp;
mod query;
mod runtime;
pub mod scale;

pub use runtime::RuntimeEncoding;
pub use scale::Scales;

use lower::{IrSink, Kind, Literal, Lowerer, Resolved};
use names::{Claim, NameAllocator, bucket_order, joined};

/// How to translate.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct TranslateOptions {
    /// How normal, gamma and lognormal runtimes are encoded.
    pub runtime: RuntimeEncoding,
    /// Time literals of queries that must be exact in ticks (their bounds).
    pub query_times: Vec<Decimal>,
}

/// The result of translation: the network and what is needed to speak about
/// it in the model's terms.
#[derive(Debug, Clone)]
pub struct Translation {
    /// The network of automata.
    pub network: Network,
    /// Ticks per time unit and units per real value.
    pub scales: Scales,
    /// How it was translated.
    pub options: TranslateOptions,
    /// Warnings: model elements the automata do not represent.
    pub warnings: Diagnostics,
    names: query::QueryNames,
}

/// A system to translate: borrowed, or given. A given system is freed as
/// translation goes: its PLPs once their automata are built and every
/// global is named (before the control nodes' automata are built: for a
/// system of many PLPs the peak memory is lower by about their size), the
/// rest on the thread pool once the network is built. The translation is
/// the same either way.
#[derive(Debug)]
pub enum Input<'a> {
    /// A system the caller keeps.
    Borrowed(&'a System),
    /// A system translation may free.
    Given(System),
}

impl Input<'_> {
    /// The system, however it is given.
    pub fn system(&self) -> &System {
        match self {
            Input::Borrowed(system) => system,
            Input::Given(system) => system,
        }
    }
}

impl<'a> From<&'a System> for Input<'a> {
    fn from(system: &'a System) -> Input<'a> {
        Input::Borrowed(system)
    }
}

impl From<System> for Input<'static> {
    fn from(system: System) -> Input<'static> {
        Input::Given(system)
    }
}

/// Translates a system with default options.
///
/// # Errors
/// Diagnostics for anything that has no meaning (validation should have
/// caught it first: run [`crate::validate::validate`] or build with the builder).
///
/// ```
/// use plp_core::reference::benchmarks;
/// let t = plp_core::translate::translate(&benchmarks::sequence(3).unwrap()).unwrap();
/// // three PLPs and one launcher
/// assert_eq!(t.network.automata().len(), 4);
/// assert_eq!(t.scales.time, 1);
/// ```
pub fn translate<'a>(system: impl Into<Input<'a>>) -> Result<Translation, Diagnostics> {
    translate_with(system, &TranslateOptions::default())
}

/// Translates a system (see [`Input`] for a system given by value).
///
/// # Errors
/// As [`translate`].
///
/// ```
/// use plp_core::reference::benchmarks;
/// use plp_core::translate::translate_with;
/// let system = benchmarks::sequence(3).unwrap();
/// let borrowed = translate_with(&system, &Default::default()).unwrap();
/// // Given by value, the system is freed on the way; the result is the same.
/// let given = translate_with(system, &Default::default()).unwrap();
/// assert_eq!(given.network, borrowed.network);
/// ```
pub fn translate_with<'a>(
    system: impl Into<Input<'a>>,
    options: &TranslateOptions,
) -> Result<Translation, Diagnostics> {
    match system.into() {
        Input::Borrowed(system) => {
            translate_parts(system, ModelPlps::Borrowed(&system.plps), options)
        }
        Input::Given(mut system) => {
            let plps = std::mem::take(&mut system.plps);
            let t = translate_parts(&system, ModelPlps::Owned(plps), options);
            rayon::spawn(move || drop(system));
            t
        }
    }
}

/// The PLPs a translation reads: the system's own, or taken from it (and
/// freed once the PLP automata are built).
enum ModelPlps<'a> {
    Borrowed(&'a [Plp]),
    Owned(Vec<Plp>),
}

impl ModelPlps<'_> {
    fn get(&self) -> &[Plp] {
        match self {
            ModelPlps::Borrowed(p) => p,
            ModelPlps::Owned(p) => p,
        }
    }

    /// Frees owned PLPs now, in parallel (freeing many PLPs item by item
    /// takes a while; a job left to the pool or a thread of its own would
    /// still be freeing them while the node automata are built);
    /// borrowed ones are left alone.
    fn release(self) {
        if let ModelPlps::Owned(p) = self {
            p.into_par_iter().with_min_len(RUN_CHUNK).for_each(drop);
        }
    }
}

/// Translates `system` whose PLPs are `plps` (the system's own, or taken
/// from it): the globals (named avoiding every name the network's
/// locations can have, [`location_names`]), the PLP automata, then,
/// the PLPs released, the control nodes' automata.
fn translate_parts(
    system: &System,
    plps: ModelPlps<'_>,
    options: &TranslateOptions,
) -> Result<Translation, Diagnostics> {
    let model_plps = plps.get();
    let locations = location_names::LocationNames::of(model_plps, options.runtime);
    let built =
        Ctx::new(system, model_plps, options, locations).build_plps(model_plps, &system.graphs);
    plps.release();
    built.finish()?.validated()
}

/// PLP and node automata are built, and alike ones shared, in chunks of
/// this many.
const RUN_CHUNK: usize = 1024;

/// What building one PLP or node gives: its automaton (if it was built)
/// and its diagnostics.
pub(super) trait Built {
    fn automaton(&self) -> Option<&ir::Automaton>;
    fn automaton_mut(&mut self) -> Option<&mut ir::Automaton>;
}

impl Built for (ir::Automaton, Diagnostics) {
    fn automaton(&self) -> Option<&ir::Automaton> {
        Some(&self.0)
    }
    fn automaton_mut(&mut self) -> Option<&mut ir::Automaton> {
        Some(&mut self.0)
    }
}

impl Built for Option<(ir::Automaton, Diagnostics)> {
    fn automaton(&self) -> Option<&ir::Automaton> {
        self.as_ref().map(|(a, _)| a)
    }
    fn automaton_mut(&mut self) -> Option<&mut ir::Automaton> {
        self.as_mut().map(|(a, _)| a)
    }
}

/// Builds items `0..n` (`build`), in parallel chunks of [`RUN_CHUNK`]
/// built in order; each automaton built that is an earlier one of its chunk
/// with the globals renamed becomes an instance of it at once (see
/// `ir::Bases`), so the full tables of many alike automata never exist
/// together. `id` gives each item's automaton id. The items come in order,
/// chunk by chunk: taking them out chunk after chunk frees each chunk's
/// list as it goes (a list of all items, made of the chunks, would hold
/// them twice while it is made). The result does not depend on the threads.
pub(super) fn build_sharing_alike<'a, T: Built + Send + 'a>(
    n: usize,
    decls: ir::Declarations<'a>,
    id: impl Fn(usize) -> AutomatonId + Sync + Send + 'a,
    build: impl Fn(usize) -> T + Sync + Send + 'a,
) -> Vec<Vec<T>> {
    (0..n.div_ceil(RUN_CHUNK))
        .into_par_iter()
        .map(move |c| {
            let items = c * RUN_CHUNK..n.min((c + 1) * RUN_CHUNK);
            let mut out: Vec<T> = Vec::with_capacity(items.len());
            let mut bases = ir::Bases::default();
            for k in items {
                let mut item = build(k);
                if let Some(aut) = item.automaton_mut() {
                    let earlier = |j: usize| out.get(j).and_then(Built::automaton);
                    bases.share(&decls, earlier, aut, id(k), out.len());
                }
                out.push(item);
            }
            out
        })
        .collect()
}

impl Translation {
    /// The translation, if its network is well-formed.
    fn validated(self) -> Result<Translation, Diagnostics> {
        let problems = self.network.validate();
        if problems.has_errors() {
            let mut out = Diagnostics::new();
            out.push(Diagnostic::error(
                Code::TranslateExpr,
                "translation produced an ill-formed network (a bug in plp: please report it)",
            ));
            out.extend(problems);
            return Err(out);
        }
        Ok(self)
    }
}

/// Status values of a PLP.
pub mod status {
    /// Never run (or waiting for its first start).
    pub const IDLE: i64 = 0;
    /// Running.
    pub const RUNNING: i64 = 1;
    /// The last run succeeded.
    pub const SUCCEEDED: i64 = 2;
    /// The last run failed (this and above): with its failure `k` (the
    /// position in [`Plp::failure_names`](crate::model::Plp::failure_names)),
    /// the status is `FAILED + k`.
    pub const FAILED: i64 = 3;

    /// The status of a run that failed with failure `k`.
    pub fn failed(k: usize) -> i64 {
        FAILED + i64::try_from(k).unwrap_or(i64::from(i32::MAX) - FAILED)
    }
}

/// What translation knows about one PLP.
#[derive(Debug, Clone)]
pub(crate) struct PlpInfo {
    pub aut_name: String,
    pub start: ChannelId,
    pub done: ChannelId,
    /// `failed_<p>`, on which the PLP reports a failure when some run of
    /// it recovers (its traps are then passed, not final).
    pub failed: Option<ChannelId>,
    pub status: VarId,
    /// Its failures' names, for `p.failed_<x>` in conditions and queries.
    pub failures: crate::model::FailureLayout,
    pub clock: ClockId,
    pub params: HashMap<String, ParamInfo>,
}

/// What translation knows about one PLP parameter.
#[derive(Debug, Clone)]
pub(crate) struct ParamInfo {
    /// Its variable.
    pub var: VarId,
    pub kind: Kind,
    pub ty: VarType,
    /// Whether the PLP writes it (an output) rather than reads it.
    pub output: bool,
}

/// What translating one automaton reads: the system, the options and the
/// global declarations made before the automata are built. It is shared
/// (read-only) by the PLP automata, which are translated in parallel.
pub(crate) struct Shared<'s> {
    pub system: &'s System,
    pub options: &'s TranslateOptions,
    pub scales: Scales,
    pub vars: HashMap<String, (VarId, Kind, VarType)>,
    pub consts: HashMap<String, Resolved>,
    pub plps: Vec<PlpInfo>,
    pub plp_index: HashMap<String, usize>,
    /// Per resource: its `<r>_used` counter, its capacity, and its
    /// `<r>_fresh` counter (what runs that start in this instant took).
    pub resources: HashMap<String, ResourceVars>,
    /// The common scale of each resource's capacity and quantities.
    pub resource_scales: HashMap<String, u32>,
    pub running_count: Option<VarId>,
    pub changed: Option<ChannelId>,
    /// The `settle` channel on which the runs that wait for an instant to
    /// settle are judged together (see [`plp`](self::plp) and the module
    /// docs), declared when some PLP has constraints to judge.
    pub settle: Option<ChannelId>,
}

/// The counters of one resource.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ResourceVars {
    /// How much the running PLPs hold.
    pub used: VarId,
    /// How much the runs started in this instant, not yet judged, hold.
    pub fresh: VarId,
    /// The capacity, in the resource's units.
    pub capacity: i64,
}

/// The translation under way: the shared part, the network being built, the
/// names handed out and the diagnostics so far.
pub(crate) struct Ctx<'s> {
    pub shared: Shared<'s>,
    pub net: Network,
    pub alloc: NameAllocator,
    pub watched: HashSet<VarId>,
    pub diags: Diagnostics,
    pub node_auts: HashMap<(String, String), AutomatonId>,
    pub graph_busy: HashMap<String, VarId>,
}

impl<'s> std::ops::Deref for Ctx<'s> {
    type Target = Shared<'s>;
    fn deref(&self) -> &Shared<'s> {
        &self.shared
    }
}

impl std::ops::DerefMut for Ctx<'_> {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut self.shared
    }
}

/// The PLPs that some run recovers from: run with a retry or a failure
/// edge, or by a fallback node.
fn recoverable_plps(graphs: &[ControlGraph]) -> HashSet<&str> {
    let mut out = HashSet::default();
    for n in graphs.iter().flat_map(|g| &g.nodes) {
        let fallback = matches!(n.kind, crate::model::NodeKind::Fallback { .. });
        for r in n.runs() {
            if fallback || !r.recovery.is_final() {
                out.insert(r.plp.as_str());
            }
        }
    }
    out
}

/// The common scale (digits after the point) of each resource's capacity
/// and the quantities PLPs take of it, in one pass over the PLPs.
fn resource_scales(resources: &[Resource], plps: &[Plp]) -> HashMap<String, u32> {
    let mut out: HashMap<String, u32> = HashMap::default();
    for r in resources {
        // As `System::resource`, the first declaration of a name counts.
        out.entry(r.name.clone())
            .or_insert_with(|| r.capacity.map_or(0, Decimal::scale));
    }
    for q in plps.iter().flat_map(|p| &p.resources) {
        if let ResourceUse::Quantity(d) = q.usage
            && let Some(s) = out.get_mut(&q.resource)
        {
            *s = (*s).max(d.scale());
        }
    }
    out
}

pub(crate) fn kind_of(ty: &VarType) -> Kind {
    match ty {
        VarType::Bool => Kind::Bool,
        VarType::Int { .. } => Kind::Int,
        VarType::Real { .. } => Kind::Real,
    }
}

impl<'s> Ctx<'s> {
    /// A translation of `system` whose PLPs are `model_plps` (the
    /// system's own, or taken from it): they are read only while the
    /// globals are declared and the PLP automata built
    /// ([`Ctx::build_plps`]), so the context does not hold them.
    fn new(
        system: &'s System,
        model_plps: &[Plp],
        options: &'s TranslateOptions,
        locations: location_names::LocationNames,
    ) -> Ctx<'s> {
        Ctx {
            shared: Shared {
                system,
                options,
                scales: Scales::of_parts(system, model_plps, &options.query_times),
                vars: HashMap::default(),
                consts: HashMap::default(),
                plps: Vec::new(),
                plp_index: HashMap::default(),
                resources: HashMap::default(),
                resource_scales: HashMap::default(),
                running_count: None,
                changed: None,
                settle: None,
            },
            net: Network::new(),
            alloc: NameAllocator::avoiding(locations),
            watched: HashSet::default(),
            diags: Diagnostics::new(),
            node_auts: HashMap::default(),
            graph_busy: HashMap::default(),
        }
    }

    pub fn error(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// [`Shared::int32`], reporting into the translation's diagnostics.
    pub fn int32(&mut self, v: i128, what: impl std::fmt::Display, path: &ModelPath) -> i64 {
        self.shared.int32(&mut self.diags, v, what, path)
    }

    /// [`Shared::condition`], reporting into the translation's diagnostics.
    pub fn condition(
        &mut self,
        e: &crate::expr::Expr,
        plp: Option<usize>,
        path: &ModelPath,
    ) -> ir::Expr {
        self.shared.condition(&mut self.diags, e, plp, path)
    }
}

impl Shared<'_> {
    /// The IR kind of a model-typed variable with this initial value.
    pub fn var_kind(
        &self,
        diags: &mut Diagnostics,
        ty: &VarType,
        init: &Value,
        path: &ModelPath,
    ) -> VarKind {
        let init = self.value_units(diags, init, ty, path);
        match ty {
            VarType::Bool => VarKind::Bool { init: init != 0 },
            _ => {
                let (lo, hi) = self.range_of(diags, ty, path);
                VarKind::Int { lo, hi, init }
            }
        }
    }

    /// An integer value that must fit UPPAAL's 32-bit int.
    /// `what` names the number in the message; it is formatted only then.
    pub fn int32(
        &self,
        diags: &mut Diagnostics,
        v: i128,
        what: impl std::fmt::Display,
        path: &ModelPath,
    ) -> i64 {
        match i32::try_from(v) {
            Ok(v) => i64::from(v),
            Err(_) => {
                diags.push(
                    Diagnostic::error(
                        Code::InexactNumber,
                        format!("{what} is {v} after scaling, beyond UPPAAL's 32-bit integers"),
                    )
                    .at(path.clone())
                    .with_help("use smaller numbers or a coarser resolution"),
                );
                0
            }
        }
    }

    /// A time in ticks.
    pub fn ticks(&self, diags: &mut Diagnostics, t: Decimal, path: &ModelPath) -> i64 {
        match t.scaled_to(self.scales.time.ilog10()) {
            Some(v) => self.int32(diags, v, format_args!("the time {t}"), path),
            None => {
                diags.push(
                    Diagnostic::error(
                        Code::InexactNumber,
                        format!("the time {t} is finer than 10^-9 time units"),
                    )
                    .at(path.clone())
                    .with_help("round the time to at most 9 digits after the point"),
                );
                0
            }
        }
    }

    /// A value of a variable's type as an IR integer.
    pub fn value_units(
        &self,
        diags: &mut Diagnostics,
        v: &Value,
        ty: &VarType,
        path: &ModelPath,
    ) -> i64 {
        match (v, ty) {
            (Value::Bool(b), _) => i64::from(*b),
            (Value::Num(d), VarType::Real { .. }) => {
                match d.scaled_to(self.scales.value.ilog10()) {
                    Some(x) => self.int32(diags, x, format_args!("the value {d}"), path),
                    None => 0,
                }
            }
            (Value::Num(d), _) => match d.to_i64() {
                Some(x) => self.int32(diags, i128::from(x), format_args!("the value {d}"), path),
                None => {
                    diags.push(
                        Diagnostic::error(Code::InexactNumber, format!("{d} is not an integer"))
                            .at(path.clone())
                            .with_help("integer variables hold whole numbers"),
                    );
                    0
                }
            },
        }
    }

    /// The IR range of a type.
    pub fn range_of(&self, diags: &mut Diagnostics, ty: &VarType, path: &ModelPath) -> (i64, i64) {
        match ty {
            VarType::Bool => (0, 1),
            VarType::Int { lo, hi } => (
                self.int32(diags, i128::from(*lo), "the lower bound", path),
                self.int32(diags, i128::from(*hi), "the upper bound", path),
            ),
            VarType::Real { lo, hi, .. } => {
                let lo = self.value_units(diags, &Value::Num(*lo), ty, path);
                let hi = self.value_units(diags, &Value::Num(*hi), ty, path);
                (lo, hi)
            }
        }
    }

    /// The name resolver of a scope: a PLP's parameters (if any), then the
    /// system's variables and constants.
    pub fn resolver(&self, plp: Option<usize>) -> impl Fn(&str) -> Option<Resolved> + '_ {
        move |name: &str| {
            if let Some(i) = plp
                && let Some(p) = self.plps.get(i).and_then(|p| p.params.get(name))
            {
                return Some(Resolved::Var(p.var, p.kind));
            }
            if let Some((v, k, _)) = self.vars.get(name) {
                return Some(Resolved::Var(*v, *k));
            }
            if let Some(r) = self.consts.get(name) {
                return Some(r.clone());
            }
            // The outcome of a PLP's last run, as a test of its status
            // (a test refers to the status by its internal name).
            if let Some(v) = query::internal_var(name) {
                return Some(Resolved::Var(v, Kind::Int));
            }
            let (head, attr) = name.split_once('.')?;
            let p = self.plps.get(*self.plp_index.get(head)?)?;
            query::outcome_test(p, attr)
        }
    }

    /// Runs a lowering in a scope; an error is recorded at `path` and
    /// `fallback` returned, so translation goes on and reports everything.
    fn lowering<T>(
        &self,
        diags: &mut Diagnostics,
        plp: Option<usize>,
        path: &ModelPath,
        fallback: T,
        f: impl FnOnce(&Lowerer<'_, IrSink>) -> Result<T, Diagnostic>,
    ) -> T {
        let result = {
            let resolve = self.resolver(plp);
            f(&Lowerer {
                sink: &IrSink,
                resolve: &resolve,
                value_scale: self.scales.value as i64,
                what: path,
            })
        };
        result.unwrap_or_else(|d| {
            diags.push(d.at(path.clone()));
            fallback
        })
    }

    /// Lowers a condition in a scope, recording errors at `path`.
    pub fn condition(
        &self,
        diags: &mut Diagnostics,
        e: &crate::expr::Expr,
        plp: Option<usize>,
        path: &ModelPath,
    ) -> ir::Expr {
        self.lowering(diags, plp, path, ir::Expr::Bool(false), |l| l.condition(e))
    }

    /// Lowers a value for a target kind.
    pub fn value_for(
        &self,
        diags: &mut Diagnostics,
        e: &crate::expr::Expr,
        target: Kind,
        plp: Option<usize>,
        path: &ModelPath,
    ) -> ir::Expr {
        self.lowering(diags, plp, path, ir::Expr::Int(0), |l| {
            l.value_for(e, target)
        })
    }

    /// The common scale of a resource's capacity and quantities.
    fn resource_scale(&self, name: &str) -> u32 {
        self.resource_scales.get(name).copied().unwrap_or(0)
    }

    fn resource_units_quiet(&self, d: Decimal, name: &str) -> i64 {
        d.scaled_to(self.resource_scale(name))
            .and_then(|v| i64::try_from(v).ok())
            .unwrap_or(0)
    }

    /// The counters of a resource and the units a PLP takes of it.
    pub fn resource_take(&self, name: &str, usage: ResourceUse) -> Option<(ResourceVars, i64)> {
        let r = *self.resources.get(name)?;
        let q = match usage {
            ResourceUse::Exclusive => r.capacity,
            ResourceUse::Quantity(d) => self.resource_units_quiet(d, name),
        };
        Some((r, q))
    }

    /// The IR variable an assignment target names, with its kind.
    pub fn target(
        &self,
        diags: &mut Diagnostics,
        name: &str,
        plp: Option<usize>,
        path: &ModelPath,
    ) -> Option<(VarId, Kind)> {
        let resolved = self.resolver(plp)(name);
        match resolved {
            Some(Resolved::Var(v, k)) => Some((v, k)),
            _ => {
                diags.push(
                    Diagnostic::error(
                        Code::TranslateExpr,
                        format!("`{name}` is not a variable that can be assigned"),
                    )
                    .at(path.clone())
                    .with_help("assign to a declared variable or parameter"),
                );
                None
            }
        }
    }
}

impl<'s> Ctx<'s> {
    /// The model's variables (claimed as one batch, their kinds made in
    /// parallel) and constants.
    fn declare_model(&mut self) {
        let system = self.system;
        let unit = Decimal::new(1, self.scales.value.ilog10());
        let alloc = &self.alloc;
        let shared = &self.shared;
        let (mut claims, kinds): (Vec<Claim>, Vec<(VarKind, Diagnostics)>) = system
            .variables
            .par_iter()
            .map(|v| {
                let mut diags = Diagnostics::new();
                let kind =
                    shared.var_kind(&mut diags, &v.ty, &v.initial, &ModelPath::variable(&v.name));
                (alloc.prepare(v.name.as_str()), (kind, diags))
            })
            .unzip();
        self.alloc.reserve(claims.len());
        let first = self.net.vars().len();
        let Ctx {
            shared, net, alloc, ..
        } = self;
        let diags = alloc.claim_all(&mut claims, |claims| {
            let (decls, diags): (Vec<ir::VarDecl>, Vec<Diagnostics>) = claims
                .par_iter_mut()
                .zip(kinds)
                .zip(&system.variables)
                .map(|((c, (kind, diags)), v)| {
                    let origin = VarOrigin::Model {
                        name: v.name.clone(),
                        unit: match v.ty {
                            VarType::Real { .. } => unit,
                            _ => None,
                        },
                    };
                    (
                        ir::VarDecl::new(c.take_name(), kind).with_origin(origin),
                        diags,
                    )
                })
                .unzip();
            let vars = &mut shared.vars;
            vars.reserve(system.variables.len());
            let order = bucket_order(
                system.variables.par_iter().map(|v| v.name.as_str()),
                vars.capacity(),
            );
            rayon::join(
                || net.extend_globals(decls, Vec::new(), Vec::new()),
                || {
                    // A name declared twice keeps its last variable, as
                    // when inserting in model order.
                    for k in order {
                        let v = &system.variables[k];
                        vars.insert(
                            v.name.clone(),
                            (VarId::from_index(first + k), kind_of(&v.ty), v.ty.clone()),
                        );
                    }
                },
            );
            diags
        });
        for d in diags {
            self.diags.extend(d);
        }
        for c in &self.system.constants {
            let resolved = match c.value {
                Value::Bool(b) => Resolved::Literal(Literal::Bool(b)),
                Value::Num(d) => {
                    let path = ModelPath::constant(&c.name);
                    let (units, kind) = match d.to_i64() {
                        Some(v) => (i128::from(v), Kind::Int),
                        None => (
                            d.scaled_to(self.scales.value.ilog10()).unwrap_or(0),
                            Kind::Real,
                        ),
                    };
                    let units = self.int32(units, format_args!("the constant {}", c.name), &path);
                    let name = self.alloc.claim(&c.name);
                    Resolved::Const(self.net.add_const(name, units), kind)
                }
            };
            self.consts.insert(c.name.clone(), resolved);
        }
    }

    /// Names and ids of every PLP automaton, parameters, status, clocks, channels.
    ///
    /// The names are claimed as one batch, in model order (per PLP: the
    /// automaton, `{p}_status`, `{p}_t`, `start_{p}`, `done_{p}`, then one
    /// per parameter); everything that does not depend on the allocator is
    /// made in parallel, and the ids follow from the declaration order.
    /// `room` is the room for more globals (variables, clocks, channels)
    /// reserved with the PLPs'.
    #[inline(never)]
    fn declare_plps(&mut self, plps: &[Plp], room: (usize, usize, usize)) {
        let n = plps.len();
        let params = self.parameter_kinds(plps);
        let mut claims = self.prepare_plp_names(plps);
        self.alloc.reserve(claims.len());
        self.reserve_plp_declarations(plps, room);
        // Ids: per PLP one status variable and its parameters, one clock,
        // two channels, its automaton at its index.
        let mut first_var = Vec::with_capacity(n);
        let mut next_var = self.net.vars().len();
        for p in plps {
            first_var.push(next_var);
            next_var += 1 + p.parameters.len();
        }
        let first_clock = self.net.clocks().len();
        let first_channel = self.net.channels().len();
        let Ctx {
            shared, net, alloc, ..
        } = self;
        let (infos, plp_index) = alloc.claim_all(&mut claims, |claims| {
            let mut names = split_plp_claims(plps, claims);
            let globals = PlpGlobalNames::take(&mut names, plps);
            let infos = plp_infos(&mut names, plps, &first_var, first_clock, first_channel);
            // The network's index and the PLP index are filled side by side.
            let mut index = std::mem::take(&mut shared.plp_index);
            index.reserve(n);
            // Entered in the order of the map's buckets; names of several
            // PLPs stay in PLP order, so the last one wins as before.
            let order = bucket_order(plps.par_iter().map(|p| p.name.as_str()), index.capacity());
            let ((), plp_index) = rayon::join(
                || globals.declare(net, plps, &infos, &params),
                || {
                    for i in order {
                        index.insert(plps[i].name.clone(), i);
                    }
                    index
                },
            );
            (infos, plp_index)
        });
        self.plps.extend(infos);
        self.plp_index = plp_index;
        for (_, diags) in params {
            self.diags.extend(diags);
        }
        self.declare_failed_channels(plps);
        self.declare_running_count(plps);
        self.declare_resources(plps);
    }

    /// The kinds and diagnostics of each PLP's parameters' variables (in
    /// order), made in parallel.
    fn parameter_kinds(&self, plps: &[Plp]) -> Vec<(Vec<VarKind>, Diagnostics)> {
        plps.par_iter()
            .map(|p| {
                let mut diags = Diagnostics::new();
                if p.parameters.is_empty() {
                    return (Vec::new(), diags);
                }
                let path = ModelPath::plp(&p.name);
                let kinds = p
                    .parameters
                    .iter()
                    .enumerate()
                    .map(|(k, param)| {
                        let ppath = path.clone().field("parameters").index(k);
                        let init = param.default.unwrap_or(match param.ty {
                            VarType::Bool => Value::Bool(false),
                            VarType::Int { lo, .. } => Value::from(lo),
                            VarType::Real { lo, .. } => Value::Num(lo),
                        });
                        self.shared.var_kind(&mut diags, &param.ty, &init, &ppath)
                    })
                    .collect();
                (kinds, diags)
            })
            .collect()
    }

    /// The PLPs' name claims, prepared in parallel, in model order: per PLP
    /// the automaton, `{p}_status`, `{p}_t`, `start_{p}`, `done_{p}`, then
    /// `{p}_{param}` per parameter.
    fn prepare_plp_names(&self, plps: &[Plp]) -> Vec<Claim> {
        let alloc = &self.alloc;
        plps.par_iter()
            .flat_map_iter(|p| {
                [
                    alloc.prepare(p.name.as_str()),
                    alloc.prepare(joined(&[&p.name, "_status"])),
                    alloc.prepare(joined(&[&p.name, "_t"])),
                    alloc.prepare(joined(&["start_", &p.name])),
                    alloc.prepare(joined(&["done_", &p.name])),
                ]
                .into_iter()
                .chain(
                    p.parameters
                        .iter()
                        .map(move |q| alloc.prepare(joined(&[&p.name, "_", &q.name]))),
                )
            })
            .collect()
    }

    /// Reserves the network's tables for the PLPs' globals, the others
    /// declared with them and `room` more (variables, clocks, channels).
    fn reserve_plp_declarations(&mut self, plps: &[Plp], room: (usize, usize, usize)) {
        let n = plps.len();
        let parameters: usize = plps.iter().map(|p| p.parameters.len()).sum();
        // Besides: the running count and two counters per resource
        // (below), and the `changed` and `settle` channels.
        let others = 1 + 2 * self.system.resources.len();
        self.net.reserve_declarations(
            n + parameters + others + room.0,
            n + room.1,
            2 * n + 2 + room.2,
        );
    }

    /// The PLPs that some run recovers from report their failures: a
    /// `failed_{p}` channel each.
    fn declare_failed_channels(&mut self, plps: &[Plp]) {
        let recoverable = recoverable_plps(&self.system.graphs);
        if !recoverable.is_empty() {
            for (i, p) in plps.iter().enumerate() {
                if recoverable.contains(p.name.as_str()) {
                    let name = self.alloc.claim(joined(&["failed_", &p.name]));
                    self.plps[i].failed = Some(self.net.add_channel(name));
                }
            }
        }
    }

    /// The count of running PLPs, `plps_running`, if some PLP excludes every
    /// other while it runs.
    fn declare_running_count(&mut self, plps: &[Plp]) {
        if plps.iter().any(|p| p.complete_mutex) {
            let n = self.alloc.claim("plps_running");
            let count = self.net.add_var(
                ir::VarDecl::new(
                    n,
                    VarKind::Int {
                        lo: 0,
                        hi: i64::try_from(plps.len())
                            .unwrap_or(i64::from(i32::MAX))
                            .min(i64::from(i32::MAX)),
                        init: 0,
                    },
                )
                .with_origin(VarOrigin::Other("number of running PLPs".into())),
            );
            self.running_count = Some(count);
        }
    }

    /// Resources: per resource a usage counter and a counter of the use by
    /// runs starting now, in units of the finest quantity.
    fn declare_resources(&mut self, plps: &[Plp]) {
        let system = self.system;
        self.resource_scales = resource_scales(&system.resources, plps);
        for r in &system.resources {
            let cap = r.capacity.unwrap_or(Decimal::ONE);
            let path =
                ModelPath::root().push(crate::diagnostic::PathItem::Resource(r.name.clone()));
            let cap_units = self.resource_units(cap, &r.name, &path);
            let total: i64 = plps
                .iter()
                .flat_map(|p| &p.resources)
                .filter(|q| q.resource == r.name)
                .map(|q| match q.usage {
                    ResourceUse::Exclusive => cap_units,
                    ResourceUse::Quantity(d) => self.resource_units_quiet(d, &r.name),
                })
                .sum();
            let hi = total.max(cap_units).max(1);
            let mut counter = |suffix: &str, what: &str| {
                let n = self.alloc.claim(format!("{}_{suffix}", r.name));
                self.net.add_var(
                    ir::VarDecl::new(n, VarKind::Int { lo: 0, hi, init: 0 })
                        .with_origin(VarOrigin::Other(format!("{what} of resource `{}`", r.name))),
                )
            };
            let used = counter("used", "use");
            let fresh = counter("fresh", "use by runs starting now");
            self.resources.insert(
                r.name.clone(),
                ResourceVars {
                    used,
                    fresh,
                    capacity: cap_units,
                },
            );
        }
    }

    fn resource_units(&mut self, d: Decimal, name: &str, path: &ModelPath) -> i64 {
        let v = d.scaled_to(self.resource_scale(name)).unwrap_or(0);
        self.shared
            .int32(&mut self.diags, v, format_args!("the quantity {d}"), path)
    }

    /// Variables read by conditions that must take effect at once.
    fn compute_watched(&mut self, plps: &[Plp]) {
        let mut watched: HashSet<VarId> = HashSet::default();
        let note = |e: &ir::Expr, out: &mut HashSet<VarId>| {
            e.any_node(&mut |n| {
                if let ir::Expr::Var(v) | ir::Expr::Elem(v, _) = n {
                    out.insert(*v);
                }
                false
            });
        };
        for (i, p) in plps.iter().enumerate() {
            let path = ModelPath::plp(&p.name);
            let mut conds: Vec<&crate::expr::Expr> = p.concurrency_conditions.iter().collect();
            match &p.body {
                PlpBody::Achieve(a) => {
                    conds.extend(&a.success_termination);
                    conds.extend(&a.failure_termination);
                }
                PlpBody::Maintain(m) => {
                    conds.push(&m.maintained);
                    for t in m.success_termination.iter().chain(&m.failure_termination) {
                        if let crate::model::Termination::When(c) = t {
                            conds.push(c);
                        }
                    }
                }
                PlpBody::Observe(o) => conds.extend(&o.failure_termination),
                PlpBody::Detect(d) => {
                    conds.push(&d.condition);
                    conds.extend(&d.failure_termination);
                }
            }
            for c in conds {
                let lowered = self.condition(c, Some(i), &path);
                note(&lowered, &mut watched);
            }
            for m in &p.concurrent_modules {
                let other = match m {
                    ConcurrentModule::Parallel(q) | ConcurrentModule::Mutex(q) => q,
                };
                if let Some(&j) = self.plp_index.get(other) {
                    watched.insert(self.plps[j].status);
                }
            }
            for r in &p.resources {
                if let Some(rv) = self.resources.get(&r.resource) {
                    watched.insert(rv.used);
                }
            }
        }
        if let Some(c) = self.running_count {
            watched.insert(c);
        }
        if !watched.is_empty() {
            let n = self.alloc.claim("changed");
            self.changed = Some(self.net.add_channel(n));
        }
        if plps.iter().any(plp::has_constraints) {
            let n = self.alloc.claim("settle");
            self.settle = Some(self.net.add_channel(n));
        }
        self.watched = watched;
    }

    /// Declares every global and builds the PLP automata: all that reads
    /// the PLPs. The control nodes' automata are built next, by
    /// [`PlpsBuilt::finish`].
    fn build_plps<'g>(
        mut self,
        model_plps: &[Plp],
        graphs: &'g [ControlGraph],
    ) -> PlpsBuilt<'s, 'g> {
        self.declare_model();
        self.declare_plps(model_plps, graph::declaration_room(graphs));
        // Lowering during compute_watched only served to find names; real
        // errors are reported again where the expressions are translated.
        // Errors of the declarations (ranges beyond 32 bits) are kept.
        let declared = std::mem::take(&mut self.diags);
        self.compute_watched(model_plps);
        self.diags = declared;
        let watched = std::mem::take(&mut self.watched);
        // PLP automata depend only on the shared context: they are built in
        // parallel, then added in PLP order with their diagnostics, so the
        // result does not depend on the schedule. The few PLPs that declare a
        // variable of their own are built again, in order, declaring it.
        // Alike PLPs make alike automata, held once (`build_sharing_alike`).
        let n = model_plps.len();
        let first = self.net.next_automaton_id().index();
        let (shared, decls) = (&self.shared, self.net.declarations());
        let built = build_sharing_alike(
            n,
            decls,
            |i| AutomatonId::from_index(first + i),
            |i| plp::translate_plp(shared, &watched, i, &model_plps[i]),
        );
        // Room for the PLP automata and then one automaton per control node:
        // the network adopts this table (see `Network::extend_automata`).
        let nodes: usize = graphs.iter().map(|g| g.nodes.len()).sum();
        let mut automata = Vec::with_capacity(n + nodes);
        for (i, b) in built.into_iter().flatten().enumerate() {
            let (aut, diags) = match b {
                Some(done) => done,
                None => plp::translate_plp_declaring(
                    &self.shared,
                    &watched,
                    i,
                    &model_plps[i],
                    &mut self.alloc,
                    &mut self.net,
                ),
            };
            self.diags.extend(diags);
            automata.push(aut);
        }
        let mut warnings = Diagnostics::new();
        for p in model_plps {
            if !p.progress_measures.is_empty() {
                warnings.push(
                    Diagnostic::warning(
                        Code::NotTranslated,
                        format!(
                            "the progress measures of `{}` are not represented in the automata",
                            p.name
                        ),
                    )
                    .at(ModelPath::plp(&p.name).field("progress_measures"))
                    .with_help(
                        "they describe what a run monitor checks on the robot; verification results do not depend on them",
                    ),
                );
            }
        }
        let graph_infos = graph::declare_graphs(&mut self, graphs, automata.len());
        PlpsBuilt {
            cx: self,
            watched,
            plp_automata: automata,
            graphs,
            graph_infos,
            warnings,
        }
    }
}

/// Each PLP's claims apart: its five fixed names, then its parameters'.
fn split_plp_claims<'c>(plps: &[Plp], claims: &'c mut [Claim]) -> Vec<&'c mut [Claim]> {
    let mut names: Vec<&mut [Claim]> = Vec::with_capacity(plps.len());
    let mut rest = claims;
    for p in plps {
        let (head, tail) = std::mem::take(&mut rest).split_at_mut(5 + p.parameters.len());
        names.push(head);
        rest = tail;
    }
    names
}

/// The PLPs' globals' names, moved out of the claims in declaration order:
/// per PLP its status variable and parameters, its clock, its two channels.
struct PlpGlobalNames {
    /// `(name, PLP, parameter)`: the status variable has no parameter.
    vars: Vec<(String, usize, Option<usize>)>,
    clocks: Vec<String>,
    channels: Vec<String>,
}

impl PlpGlobalNames {
    /// Moves the globals' names out of each PLP's claims `names`.
    fn take(names: &mut [&mut [Claim]], plps: &[Plp]) -> PlpGlobalNames {
        let n = plps.len();
        let parameters: usize = plps.iter().map(|p| p.parameters.len()).sum();
        let mut vars: Vec<(String, usize, Option<usize>)> = Vec::with_capacity(n + parameters);
        let mut clocks: Vec<String> = Vec::with_capacity(n);
        let mut channels: Vec<String> = Vec::with_capacity(2 * n);
        for (i, c) in names.iter_mut().enumerate() {
            let (fixed, params) = c.split_at_mut(5);
            vars.push((fixed[1].take_name(), i, None));
            vars.extend(
                params
                    .iter_mut()
                    .enumerate()
                    .map(|(k, c)| (c.take_name(), i, Some(k))),
            );
            clocks.push(fixed[2].take_name());
            channels.push(fixed[3].take_name());
            channels.push(fixed[4].take_name());
        }
        PlpGlobalNames {
            vars,
            clocks,
            channels,
        }
    }

    /// Writes the declarations made of the names straight into the network's
    /// tables, in parallel: the status variables (ranging over the PLPs'
    /// statuses) and parameters (of the kinds `params`), the clocks (owned
    /// by their PLP's automaton), the channels.
    fn declare(
        self,
        net: &mut Network,
        plps: &[Plp],
        infos: &[PlpInfo],
        params: &[(Vec<VarKind>, Diagnostics)],
    ) {
        let PlpGlobalNames {
            vars: var_names,
            clocks: clock_names,
            channels: channel_names,
        } = self;
        net.extend_globals_with(|vars, clocks, channels| {
            vars.par_extend(var_names.into_par_iter().map(|(name, i, param)| {
                let p = &plps[i];
                match param {
                    None => ir::VarDecl::new(
                        name,
                        VarKind::Int {
                            lo: 0,
                            hi: status::failed(infos[i].failures.count() - 1),
                            init: status::IDLE,
                        },
                    )
                    .with_origin(VarOrigin::Running {
                        plp: p.name.clone(),
                    }),
                    Some(k) => ir::VarDecl::new(name, params[i].0[k].clone()).with_origin(
                        VarOrigin::PlpParameter {
                            plp: p.name.clone(),
                            param: p.parameters[k].name.clone(),
                        },
                    ),
                }
            }));
            clocks.par_extend(clock_names.into_par_iter().enumerate().map(|(i, name)| {
                let mut clock = ir::ClockDecl::new(name);
                clock.owner = Some(AutomatonId::from_index(i));
                clock
            }));
            channels.par_extend(
                channel_names
                    .into_par_iter()
                    .map(|name| ir::ChannelDecl::new(name, None)),
            );
        });
    }
}

/// What translation knows about each PLP, its automaton's name moved out of
/// its claims `names`; its variables from `first_var`, its clock and
/// channels numbered from `first_clock` and `first_channel`.
fn plp_infos(
    names: &mut [&mut [Claim]],
    plps: &[Plp],
    first_var: &[usize],
    first_clock: usize,
    first_channel: usize,
) -> Vec<PlpInfo> {
    names
        .par_iter_mut()
        .zip(plps)
        .zip(first_var)
        .enumerate()
        .map(|(i, ((c, p), &v))| PlpInfo {
            aut_name: c[0].take_name(),
            start: ChannelId::from_index(first_channel + 2 * i),
            done: ChannelId::from_index(first_channel + 2 * i + 1),
            failed: None,
            status: VarId::from_index(v),
            failures: p.failures(),
            clock: ClockId::from_index(first_clock + i),
            params: p
                .parameters
                .iter()
                .enumerate()
                .map(|(k, param)| {
                    (
                        param.name.clone(),
                        ParamInfo {
                            var: VarId::from_index(v + 1 + k),
                            kind: kind_of(&param.ty),
                            ty: param.ty.clone(),
                            output: param.kind == ParameterKind::Output,
                        },
                    )
                })
                .collect(),
        })
        .collect()
}

/// A translation whose globals are all declared and whose PLP automata
/// are built: what is left, the control nodes' automata and the names for
/// queries, reads neither the PLPs nor anything else of the system but its
/// graphs.
struct PlpsBuilt<'s, 'g> {
    cx: Ctx<'s>,
    watched: HashSet<VarId>,
    plp_automata: Vec<ir::Automaton>,
    graphs: &'g [ControlGraph],
    graph_infos: Vec<graph::GraphInfo<'g>>,
    warnings: Diagnostics,
}

impl<'g> PlpsBuilt<'_, 'g> {
    /// Builds the control nodes' automata (the PLP automata enter the
    /// network meanwhile) and ends the translation.
    fn finish(self) -> Result<Translation, Diagnostics> {
        let PlpsBuilt {
            mut cx,
            watched,
            plp_automata,
            graphs,
            graph_infos,
            warnings,
        } = self;
        graph::build_node_automata(&mut cx, graphs, graph_infos, &watched, plp_automata);
        cx.watched = watched;
        if cx.diags.has_errors() {
            return Err(cx.diags);
        }
        let names = query::QueryNames::build(&mut cx);
        Ok(Translation {
            network: cx.net,
            scales: cx.shared.scales,
            options: cx.shared.options.clone(),
            warnings,
            names,
        })
    }
}
