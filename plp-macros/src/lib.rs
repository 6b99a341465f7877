//! Procedural macros of `plp`, re-exported by the facade: use them as
//! `plp::plp`, `plp::world`, `plp::control_graph!` and `plp::system!`.
//!
//! Each macro is split RTIC-style into **parse** (attribute keys and node
//! statements into a small IR with spans), **check** (the very `plp-core`
//! builder and validation the builder API runs, at expansion time; every
//! diagnostic becomes a `compile_error!` at the token that produced it, all of
//! them at once) and **codegen** (the same builder calls, so a model the macro
//! accepts is a model the builder accepts).
//!
//! Names and types are checked by rustc: each PLP and graph that names its
//! world (`world = Door`) gets a never-called function in which the world's
//! fields are local variables and every condition, assignment and binding is
//! written out as Rust, so an unknown variable or a type mismatch is a rustc
//! error at the user's span. A PLP named in a graph is a Rust path, so a typo
//! is a "cannot find" error.
//!
//! Mistakes that span items are compile errors too: each item leaves a
//! hidden `const` description of itself (`__META`: a PLP's parameters,
//! modules, resources, names and world; a graph's PLPs, names and world; a
//! world's identity, resources and names), and the macro that uses the item
//! emits `const _: () = …;` blocks that compare the descriptions with the
//! `const fn`s of `plp::__private` and panic with a coded message, spanned at
//! the user's token (the binding, the node's PLP, the entry of `plps: […]`).
//! `control_graph!` checks its bindings against the PLPs' parameters (names,
//! unbound inputs, constant values against the parameter's range);
//! `system!` that its graphs' PLPs and its PLPs' modules are listed, that
//! its items share its world, and the names and resources of the items that
//! name no world. The generated `<system>_is_valid` test stays as the
//! backstop for what needs values rather than names (see `docs/guide.md`,
//! "What is checked when").
//!
//! The guide (`docs/guide.md`) walks through all of it; the example crate
//! `examples/door-robot` uses every macro.

#![forbid(unsafe_code)]

use proc_macro::TokenStream;

mod args;
mod diag;
mod expr;
mod graph;
mod plp;
mod system;
mod values;
mod world;
mod world_callback;

/// Declares the PLP of a component: `#[plp(achieve, key = value, …)]` on an
/// inline module or a function.
///
/// The item stays as written. A module gets `NAME`, `plp()` and hidden
/// check items inside it; a function gets a sibling module of the same name
/// with them (a function and a module live in different namespaces), so
/// `open_door::plp()` works for both. The item's doc comment becomes the
/// PLP's description.
///
/// ```
/// #[plp::world(constants(doorway = 1))]
/// pub struct World {
///     #[plp(range = 0..=3)]
///     robot_location: i64,
///     door_open: bool,
/// }
///
/// /// Pushes the door open.
/// #[plp::plp(achieve, world = World,
///     precondition(robot_location == doorway && !door_open),
///     goal(door_open = true),
///     success = 0.9, failure(stuck = 0.1),
///     runtime = uniform(2.0, 5.0))]
/// pub fn open_door() {}
///
/// fn main() {
///     let p = open_door::plp();
///     assert_eq!(p.name, "open_door");
///     assert_eq!(p.doc, "Pushes the door open.");
/// }
/// ```
///
/// The macros generate paths relative to the enclosing module (`super::…`),
/// so use them at module level, not inside a function body.
///
/// The keys, by kind (see `docs/guide.md` for each one):
/// - every kind: `name = "…"`, `world = Path`, `input(p: i64 in 0..=5)`,
///   `output_param(…)`, `execution(p: f64 in 0.0..=2.0, resolution = 0.1, default = 1.0)`,
///   `non_observable(…)`, `resource(arm, power = 2)`, `precondition(c, …)`,
///   `concurrency(c, …)`, `parallel(other)`, `mutex(other)`, `complete_mutex`,
///   `side_effect(x = 1, if c { y = 2 })`, `progress(c, frequency = 0.5)`,
///   `repeat(c)`, `failure_termination(c, …)`;
/// - achieve: `goal(x = v, …)`, `success = p` or `success(if c => p, p)`,
///   `failure(name = p, effect(x = v), doc = "…")`, `general_failure`,
///   `runtime = dist`, `failure_runtime`, `success_termination(c)`;
/// - maintain: `maintained(c)`, `initially_true`, `true_after = dist`,
///   `success_termination(c)`, `success_timeout = t`, `failure_timeout = t`,
///   and the outcomes and runtimes of achieve;
/// - observe: `output = var`, `ground_truth = e`, `failure_to_observe = p`,
///   `correct = p`, `runtime`, `failure_runtime`;
/// - detect: `condition(c)`, `true_positive = p`, `false_positive_rate = r`,
///   `detection_time = dist`.
///
/// Distributions: `uniform(lo, hi)`, `normal(mean = 3.0, sd = 0.5)`,
/// `exponential(rate = 0.5)`, `gamma(shape, scale)`, `lognormal(mu, sigma)`,
/// `constant(3.0)`, each possibly conditional: `runtime(if c => d, d)`.
#[proc_macro_attribute]
pub fn plp(attr: TokenStream, item: TokenStream) -> TokenStream {
    plp::expand(attr.into(), item.into()).into()
}

/// States the world once: `#[plp::world(constants(…), resources(…))]` on a
/// struct whose fields are the system's variables (`bool`; `i64` with
/// `#[plp(range = lo..=hi)]`; `f64` with `range` and `resolution`; each with
/// an optional `init = …`, default `false` / the lowest value).
///
/// Generates the struct as written, one Rust `const` per constant, an impl of
/// `plp::__private::World` that declares everything in a system builder, and
/// a hidden callback macro in the macro namespace under the struct's name
/// (so `use world::Door;` imports both).
///
/// ```
/// #[plp::world(constants(room_a = 0, doorway = 1), resources(arm))]
/// pub struct Door {
///     #[plp(range = 0..=3, init = 0)]
///     robot_location: i64,
///     door_open: bool,
///     #[plp(range = 0.0..=100.0, resolution = 0.5, init = 100.0)]
///     battery: f64,
/// }
/// fn main() {
///     assert_eq!(doorway, 1);
/// }
/// ```
#[proc_macro_attribute]
pub fn world(attr: TokenStream, item: TokenStream) -> TokenStream {
    world::expand(attr.into(), item.into()).into()
}

/// A control graph as a Rust item: generates `mod name { NAME, graph() }`.
///
/// ```
/// #[plp::world]
/// pub struct W { busy: bool }
///
/// #[plp::plp(achieve, world = W, goal(busy = true), runtime = uniform(1.0, 2.0))]
/// pub fn work() {}
///
/// plp::control_graph! {
///     /// Work, then maybe work again.
///     pub script(world = W) {
///         launcher first { run work; then again; }
///         probabilistic again { 0.5 => first; 0.5 => end; }
///     }
/// }
/// fn main() {
///     assert_eq!(script::graph().nodes.len(), 2);
/// }
/// ```
///
/// Node kinds: `launcher`, `conditional`, `probabilistic`, `concurrent`,
/// `fallback`. Node statements: `run plp(param = value, …) [wait t]
/// [retry(n[, wait = t])] [on_failure[(failure)] -> node]… [update x = v,
/// …];` and `then node;` (launcher, fallback); `on_failure -> node;`
/// (fallback: when every run failed); `if cond => node | end [update …];`
/// (conditional; a condition may read a PLP's outcome, `grasp.failed_slip`);
/// `p => node | end [update …];` (probabilistic); `start node;`
/// (concurrent); and for every kind `join all | any;`, `wait t;`, `update x
/// = v, …;`. Graph options: `world = W`, `root = node`, `name = "…"`,
/// `deny_warnings` (warnings such as an unreachable node become errors).
#[proc_macro]
pub fn control_graph(input: TokenStream) -> TokenStream {
    graph::expand(input.into()).into()
}

/// Assembles world, PLPs and graphs into `fn name() -> System`; each
/// `#[verify(…)]` becomes a `#[test]`.
///
/// ```
/// #[plp::world]
/// pub struct W { busy: bool }
///
/// #[plp::plp(achieve, world = W, goal(busy = true), success = 0.9, runtime = uniform(1.0, 2.0))]
/// pub fn work() {}
///
/// plp::control_graph! { pub script(world = W) { launcher first { run work; } } }
///
/// plp::system! {
///     #[verify("Pr[<=5](<> busy) >= 0.8")]
///     #[verify(estimate = "Pr[<=5](<> busy)", within = 0.85..=0.95)]
///     pub fn busy_system { world: W, plps: [work], graphs: [script] }
/// }
/// fn main() {
///     assert_eq!(busy_system().plps.len(), 1);
/// }
/// ```
#[proc_macro]
pub fn system(input: TokenStream) -> TokenStream {
    system::expand(input.into()).into()
}

/// The second stage of the world callback (hidden; used by generated code).
#[doc(hidden)]
#[proc_macro]
pub fn with_world(input: TokenStream) -> TokenStream {
    world_callback::expand(input.into()).into()
}
