//! The automata of control-graph nodes (semantics in the [module docs](super)).

use crate::hash::{HashMap, HashSet};

use rayon::prelude::*;

use super::emit::{AutomatonBuilder, EdgeSpec, all, and, any, not};
use super::names::{Claim, NameAllocator, bucket_order, joined};
use super::node_locations::NodeLocation;
use super::{Ctx, Shared, build_sharing_alike, status};
use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};
use crate::expr::Assignment;
use crate::ir::{
    self, Automaton, AutomatonId, ChannelId, ClockId, Expr, Location, Node as IrNode, Origin, Sync,
    Update, VarId, VarKind, VarOrigin,
};
use crate::model::{CondBranch, ControlGraph, Join, Node, NodeKind, ProbBranch};

/// Where the next edge of a node's work starts.
struct Cursor {
    at: IrNode,
    guard: Expr,
    updates: Vec<Update>,
}

/// The names and ids a graph's node automata use, made when it was declared.
pub(super) struct GraphInfo<'g> {
    /// Node name → position in the graph.
    index: HashMap<&'g str, usize>,
    /// Per node: its automaton's IR name and id.
    auts: Vec<(String, AutomatonId)>,
    /// Per node: the flags of its incoming edges.
    incoming: Vec<Vec<VarId>>,
    /// Per node: the flags of its outgoing edges, in successor order.
    outgoing: Vec<Vec<VarId>>,
    /// Per node: its `go` channel, if it has predecessors.
    go: Vec<Option<ChannelId>>,
    /// Per node: its clock, if it waits.
    clock: Vec<Option<ClockId>>,
    /// Per node: `<node>_tries`, the attempts of the run under way, if a
    /// run of it retries.
    tries: Vec<Option<VarId>>,
    busy: VarId,
}

/// Launchers with at least this many runs reserve their tables at once.
const LARGE_LAUNCHER: usize = 64;

/// Room for the globals [`declare_graphs`] declares, at most: per graph a
/// flag per successor of each node and the busy counter, a `go` channel
/// per node, and a clock per node that waits (itself or before a run).
/// Reserved with the PLPs' globals, the tables need not grow again (by
/// doubling, a copy) for the few globals of the graphs.
pub(super) fn declaration_room(graphs: &[ControlGraph]) -> (usize, usize, usize) {
    let nodes = graphs.iter().flat_map(|g| &g.nodes);
    let vars = graphs.len()
        + nodes.clone().map(|n| n.successors().len()).sum::<usize>()
        + nodes.clone().filter(|n| max_retry(n).is_some()).count();
    let clocks = nodes.clone().filter(|n| waits(n)).count();
    (vars, clocks, nodes.count())
}

/// Whether a node waits, itself, before one of its runs or before a new
/// attempt (and so has a clock). A wait of 0 is no wait: the step it
/// delays is a zero-time step of the instant, as if no wait were given.
fn waits(n: &Node) -> bool {
    let positive = |w: &Option<Decimal>| w.is_some_and(|w| !w.is_zero());
    positive(&n.wait)
        || n.runs()
            .iter()
            .any(|r| positive(&r.wait) || positive(&r.recovery.retry_wait))
}

/// The most retries a run of the node makes, if one retries.
fn max_retry(n: &Node) -> Option<i64> {
    n.runs()
        .iter()
        .filter_map(|r| r.recovery.retry)
        .filter(|&k| k > 0)
        .max()
}

/// Declares the graphs' globals (the last globals of the network): their
/// node automata will have ids after the `plp_automata` PLP automata.
pub(super) fn declare_graphs<'g>(
    cx: &mut Ctx<'_>,
    graphs: &'g [ControlGraph],
    plp_automata: usize,
) -> Vec<GraphInfo<'g>> {
    let mut next_id = cx.net.automata().len() + plp_automata;
    let infos = graphs
        .iter()
        .map(|g| declare_graph(cx, g, &mut next_id))
        .collect();
    // Every global is declared: trimmed before the node automata are built.
    cx.net.trim_declarations();
    infos
}

/// Builds the graphs' node automata (declared by [`declare_graphs`]) while
/// the PLP automata (built before, given in PLP order) enter the network;
/// the PLP automata come first in the network, then each graph's nodes in
/// order.
pub(super) fn build_node_automata(
    cx: &mut Ctx<'_>,
    graphs: &[ControlGraph],
    infos: Vec<GraphInfo<'_>>,
    watched: &HashSet<VarId>,
    plp_automata: Vec<Automaton>,
) {
    // Node automata read only the shared context (everything they use is
    // declared): built in parallel, added in node order.
    let (shared, net) = (&cx.shared, &mut cx.net);
    let (_, built) = net.extend_automata_beside(plp_automata, |decls| {
        graphs
            .iter()
            .zip(&infos)
            .map(|(g, info)| {
                // Built as the PLPs' (alike ones shared), and unzipped
                // chunk by chunk: the automata go to the network as they
                // are (no second list of them).
                let chunks = build_sharing_alike(
                    g.nodes.len(),
                    *decls,
                    |k| info.auts[k].1,
                    |k| translate_node(shared, watched, g, info, k, &g.nodes[k]),
                );
                let mut automata = Vec::with_capacity(g.nodes.len());
                let mut diags = Vec::with_capacity(g.nodes.len());
                for (a, d) in chunks.into_iter().flatten() {
                    automata.push(a);
                    diags.push(d);
                }
                (automata, diags)
            })
            .collect::<Vec<_>>()
    });
    for ((g, info), (automata, diags)) in graphs.iter().zip(&infos).zip(built) {
        for ((k, n), diags) in g.nodes.iter().enumerate().zip(diags) {
            cx.diags.extend(diags);
            cx.node_auts
                .insert((g.name.clone(), n.name.clone()), info.auts[k].1);
        }
        cx.net.extend_automata(automata);
        cx.graph_busy.insert(g.name.clone(), info.busy);
    }
}

/// Names and ids of a graph's node automata, flags, `go` channels, clocks
/// and busy counter. The names are claimed in batches, in the order of
/// claiming them one by one (node names, flags, channels, clocks, the
/// counter); the rest is made in parallel and declared at once.
#[inline(never)]
fn declare_graph<'g>(cx: &mut Ctx<'_>, g: &'g ControlGraph, next_id: &mut usize) -> GraphInfo<'g> {
    let count = g.nodes.len();
    let (index, claims) = node_index_and_claims(&cx.alloc, g);
    let first_aut = *next_id;
    *next_id += count;
    let auts = claim_node_names(cx, g, claims, first_aut);
    let edges = resolve_successors(cx, g, &index);
    let first_var = cx.net.vars().len();
    let mut vars = declare_flags(cx, g, &auts, &edges);
    let mut incoming = vec![Vec::new(); count];
    let mut outgoing = vec![Vec::new(); count];
    for (e, &(i, j)) in edges.iter().enumerate() {
        let flag = VarId::from_index(first_var + e);
        incoming[j].push(flag);
        outgoing[i].push(flag);
    }
    let (channels, go, clocks, clock) = declare_go_and_clocks(cx, g, &auts, &incoming);
    let busy = declare_busy(cx, g, &index, first_var, &mut vars);
    let tries = declare_tries(cx, g, &auts, first_var, &mut vars);
    cx.net.extend_globals(vars, clocks, channels);
    if !index.contains_key(g.root.as_str()) {
        cx.error(
            Diagnostic::error(
                Code::MissingRoot,
                format!("the root `{}` is not a node", g.root),
            )
            .at(ModelPath::graph(&g.name))
            .with_help("name one of the graph's nodes as root"),
        );
    }
    GraphInfo {
        index,
        auts,
        incoming,
        outgoing,
        go,
        clock,
        tries,
        busy,
    }
}

/// The graph's node name → position index, and a prepared name claim per
/// node, made in parallel.
fn node_index_and_claims<'g>(
    alloc: &NameAllocator,
    g: &'g ControlGraph,
) -> (HashMap<&'g str, usize>, Vec<Claim>) {
    let count = g.nodes.len();
    rayon::join(
        || {
            // Entered in bucket order; a name given twice keeps its last
            // position, as when collecting.
            let mut index: HashMap<&str, usize> = crate::hash::map_with_capacity(count);
            let order = bucket_order(
                g.nodes.par_iter().map(|n| n.name.as_str()),
                index.capacity(),
            );
            for k in order {
                index.insert(g.nodes[k].name.as_str(), k);
            }
            index
        },
        || {
            g.nodes
                .par_iter()
                .map(|n| alloc.prepare(n.name.as_str()))
                .collect::<Vec<Claim>>()
        },
    )
}

/// Claims the node automata's names (a node named like a PLP or an earlier
/// node is prefixed with its graph's name), numbered from `first_aut`.
fn claim_node_names(
    cx: &mut Ctx<'_>,
    g: &ControlGraph,
    mut claims: Vec<Claim>,
    first_aut: usize,
) -> Vec<(String, AutomatonId)> {
    cx.alloc.claim_all_with(
        &mut claims,
        |alloc, k, c| {
            let n = &g.nodes[k];
            if alloc.is_taken(&n.name) {
                *c = alloc.prepare(joined(&[&g.name, "_", &n.name]));
            }
            alloc.claim_prepared(c);
        },
        |claims| {
            claims
                .par_iter_mut()
                .enumerate()
                .map(|(k, c)| (c.take_name(), AutomatonId::from_index(first_aut + k)))
                .collect()
        },
    )
}

/// The graph's edges `(node, successor)` as positions, in node and
/// successor order; unknown successors are reported in that order.
fn resolve_successors(
    cx: &mut Ctx<'_>,
    g: &ControlGraph,
    index: &HashMap<&str, usize>,
) -> Vec<(usize, usize)> {
    let resolved: Vec<Result<(usize, usize), Diagnostic>> = g
        .nodes
        .par_iter()
        .enumerate()
        .flat_map_iter(|(i, n)| {
            n.successors().into_iter().map(move |s| match index.get(s) {
                Some(&j) => Ok((i, j)),
                None => Err(
                    Diagnostic::error(Code::UnknownNode, format!("no node named `{s}`"))
                        .at(ModelPath::graph(&g.name).node(&n.name))
                        .with_help("name a node of the same graph"),
                ),
            })
        })
        .collect();
    let mut edges = Vec::with_capacity(resolved.len());
    for r in resolved {
        match r {
            Ok(e) => edges.push(e),
            Err(d) => cx.error(d),
        }
    }
    edges
}

/// The flags of the graph's edges, `<node>_to_<successor>`, in edge order
/// (not declared yet).
fn declare_flags(
    cx: &mut Ctx<'_>,
    g: &ControlGraph,
    auts: &[(String, AutomatonId)],
    edges: &[(usize, usize)],
) -> Vec<ir::VarDecl> {
    let alloc = &cx.alloc;
    let mut flag_claims: Vec<Claim> = edges
        .par_iter()
        .map(|&(i, j)| alloc.prepare(joined(&[&auts[i].0, "_to_", &auts[j].0])))
        .collect();
    cx.alloc.claim_all(&mut flag_claims, |claims| {
        claims
            .par_iter_mut()
            .zip(edges)
            .map(|(c, &(i, _))| {
                ir::VarDecl::new(c.take_name(), VarKind::Bool { init: false }).with_origin(
                    VarOrigin::ControlFlow {
                        graph: g.name.clone(),
                        node: g.nodes[i].name.clone(),
                    },
                )
            })
            .collect()
    })
}

/// The `go` channels of the nodes with predecessors, then the clocks of the
/// nodes that wait (not declared yet), each with its id per node.
#[allow(clippy::type_complexity)]
fn declare_go_and_clocks(
    cx: &mut Ctx<'_>,
    g: &ControlGraph,
    auts: &[(String, AutomatonId)],
    incoming: &[Vec<VarId>],
) -> (
    Vec<ir::ChannelDecl>,
    Vec<Option<ChannelId>>,
    Vec<ir::ClockDecl>,
    Vec<Option<ClockId>>,
) {
    let count = g.nodes.len();
    let first_channel = cx.net.channels().len();
    let first_clock = cx.net.clocks().len();
    let alloc = &cx.alloc;
    let go_claims: Vec<(usize, Claim)> = incoming
        .par_iter()
        .zip(auts)
        .enumerate()
        .filter(|(_, (inc, _))| !inc.is_empty())
        .map(|(k, (_, (name, _)))| (k, alloc.prepare(joined(&["go_", name]))))
        .collect();
    let clock_claims: Vec<(usize, Claim)> = g
        .nodes
        .par_iter()
        .zip(auts)
        .enumerate()
        .filter(|(_, (n, _))| waits(n))
        .map(|(k, (_, (name, _)))| (k, alloc.prepare(joined(&[name, "_t"]))))
        .collect();
    let (go_at, mut go_names): (Vec<usize>, Vec<Claim>) = go_claims.into_iter().unzip();
    let (clock_at, mut clock_names): (Vec<usize>, Vec<Claim>) = clock_claims.into_iter().unzip();
    let channels: Vec<ir::ChannelDecl> = cx.alloc.claim_all(&mut go_names, |claims| {
        claims
            .par_iter_mut()
            .map(|c| ir::ChannelDecl::new(c.take_name(), None))
            .collect()
    });
    let clocks: Vec<ir::ClockDecl> = cx.alloc.claim_all(&mut clock_names, |claims| {
        claims
            .par_iter_mut()
            .zip(&clock_at)
            .map(|(c, &k)| {
                let mut clock = ir::ClockDecl::new(c.take_name());
                clock.owner = Some(auts[k].1);
                clock
            })
            .collect()
    });
    let mut go = vec![None; count];
    for (c, &k) in go_at.iter().enumerate() {
        go[k] = Some(ChannelId::from_index(first_channel + c));
    }
    let mut clock = vec![None; count];
    for (c, &k) in clock_at.iter().enumerate() {
        clock[k] = Some(ClockId::from_index(first_clock + c));
    }
    (channels, go, clocks, clock)
}

/// Appends the graph's busy counter `<graph>_busy` (its active nodes: 1 at
/// first if the root is a node) to `vars`, numbered from `first_var`.
fn declare_busy(
    cx: &mut Ctx<'_>,
    g: &ControlGraph,
    index: &HashMap<&str, usize>,
    first_var: usize,
    vars: &mut Vec<ir::VarDecl>,
) -> VarId {
    let busy_name = cx.alloc.claim(joined(&[&g.name, "_busy"]));
    let busy = VarId::from_index(first_var + vars.len());
    vars.push(
        ir::VarDecl::new(
            busy_name,
            VarKind::Int {
                lo: 0,
                hi: i64::try_from(g.nodes.len())
                    .unwrap_or(i64::from(i32::MAX))
                    .min(i64::from(i32::MAX)),
                init: i64::from(index.contains_key(g.root.as_str())),
            },
        )
        .with_origin(VarOrigin::Other(format!(
            "active nodes of graph `{}`",
            g.name
        ))),
    );
    busy
}

/// Appends the attempt counters `<node>_tries` of the nodes whose runs retry
/// to `vars`, numbered from `first_var`; their ids per node.
fn declare_tries(
    cx: &mut Ctx<'_>,
    g: &ControlGraph,
    auts: &[(String, AutomatonId)],
    first_var: usize,
    vars: &mut Vec<ir::VarDecl>,
) -> Vec<Option<VarId>> {
    let mut tries = vec![None; g.nodes.len()];
    for (k, n) in g.nodes.iter().enumerate() {
        if let Some(most) = max_retry(n) {
            let name = cx.alloc.claim(joined(&[&auts[k].0, "_tries"]));
            tries[k] = Some(VarId::from_index(first_var + vars.len()));
            vars.push(
                ir::VarDecl::new(
                    name,
                    VarKind::Int {
                        lo: 0,
                        hi: most.min(i64::from(i32::MAX)),
                        init: 0,
                    },
                )
                .with_origin(VarOrigin::ControlFlow {
                    graph: g.name.clone(),
                    node: n.name.clone(),
                }),
            );
        }
    }
    tries
}

fn join_guard(join: Join, flags: &[VarId]) -> Expr {
    let fs = flags.iter().map(|f| Expr::var(*f));
    match join {
        Join::Any => any(fs),
        Join::All => all(fs),
    }
}

fn clear(flags: &[VarId]) -> Vec<Update> {
    flags
        .iter()
        .map(|f| Update::assign(*f, Expr::Bool(false)))
        .collect()
}

struct NodeCx<'c, 's, 'w> {
    cx: &'c Shared<'s>,
    diags: Diagnostics,
    b: AutomatonBuilder<'w>,
    path: ModelPath,
}

impl NodeCx<'_, '_, '_> {
    fn assignments(
        &mut self,
        list: &[Assignment],
        plp: Option<usize>,
        path: &ModelPath,
    ) -> Vec<Update> {
        let mut out = Vec::new();
        for (k, a) in list.iter().enumerate() {
            let p = path.clone().index(k);
            if let Some((v, kind)) = self.cx.target(&mut self.diags, &a.target, plp, &p) {
                let value = self.cx.value_for(&mut self.diags, &a.value, kind, plp, &p);
                out.push(Update::assign(v, value));
            }
        }
        out
    }

    fn ticks(&mut self, d: Decimal, path: &ModelPath) -> i64 {
        self.cx.ticks(&mut self.diags, d, path)
    }

    /// A delay of `w` time units from the cursor.
    fn delay(
        &mut self,
        cur: Cursor,
        clock: Option<ClockId>,
        w: Decimal,
        name: NodeLocation,
        path: &ModelPath,
    ) -> Cursor {
        let ticks = self.ticks(w, path);
        let Some(clock) = clock.filter(|_| ticks != 0) else {
            return cur;
        };
        let t = Expr::clock(clock);
        let l = self.b.loc(
            Location::normal(name.name()).with_invariant(t.clone().le(Expr::Int(ticks))),
            "wait",
        );
        let mut updates = cur.updates;
        updates.push(Update::reset(clock));
        self.b
            .edge(cur.at, l, EdgeSpec::guard(cur.guard).with_updates(updates));
        Cursor {
            at: l.into(),
            guard: t.ge(Expr::Int(ticks)),
            updates: Vec::new(),
        }
    }
}

/// How the runs of a node follow one another.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum RunOrder {
    /// A launcher's: one after another; a failure is final unless the run
    /// recovers (retries, failure edges).
    Sequence,
    /// A fallback's: when a run has failed (after its retries) the next is
    /// tried; the first that succeeds ends the node.
    Fallback,
}

/// What the runs of one node share while they are translated: the one
/// `start_conflict`, `stopped` and `forward` locations (made on first need), the
/// number of `recover_<k>` steps so far, and the node's flags, taken in
/// successor order.
struct RunsState<'f> {
    conflict: Option<ir::LocationId>,
    stopped: Option<ir::LocationId>,
    forward: Option<ir::LocationId>,
    recovers: usize,
    flags: std::slice::Iter<'f, VarId>,
}

/// One run, as its PLP and the updates of a start.
struct RunStart {
    plp: usize,
    /// The run's updates and input bindings, made with every start.
    updates: Vec<Update>,
    /// The output bindings, copied when the run is done.
    copies: Vec<Update>,
}

impl NodeCx<'_, '_, '_> {
    /// The runs of a launcher or a fallback from `cur`, then the successor
    /// (`ends.0`) or the end of the node; for a fallback whose runs all
    /// failed, the failure edge (`ends.1`).
    #[allow(clippy::too_many_arguments)]
    fn runs(
        &mut self,
        info: &GraphInfo<'_>,
        k: usize,
        mut cur: Cursor,
        done: ir::LocationId,
        runs: &[crate::model::Invocation],
        order: RunOrder,
        ends: (Option<&str>, Option<&str>),
    ) {
        let succ_index = |name: &str| info.index.get(name).copied();
        let mut st = RunsState {
            conflict: None,
            stopped: None,
            forward: None,
            recovers: 0,
            flags: info.outgoing[k].iter(),
        };
        // Successor order: `next` first, then the failure edges.
        let next = ends.0.and_then(succ_index);
        let next = next.zip(next.and_then(|_| st.flags.next().copied()));
        let path = self.path.clone();
        // Where the node goes on after a run that succeeded: a launcher's
        // last run, each of a fallback's.
        let mut succeeded: Vec<Cursor> = Vec::new();
        for (i, run) in runs.iter().enumerate() {
            let rpath = || path.clone().field("runs").index(i);
            let Some(start) = self.run_start(run, &rpath) else {
                continue;
            };
            if let Some(w) = run.wait {
                cur = self.delay(
                    cur,
                    info.clock[k],
                    w,
                    NodeLocation::Delay(i),
                    &rpath().field("wait"),
                );
            }
            let plp = &self.cx.plps[start.plp];
            let (done_ch, failed_ch) = (plp.done, plp.failed);
            let running = self.b.loc_for(
                Location::normal(NodeLocation::Running(i).name()),
                "running",
                &run.plp,
            );
            let ran = self.b.loc_for(
                Location::committed(NodeLocation::Ran(i).name()),
                "ran",
                &run.plp,
            );
            let mut pre = cur.updates;
            pre.extend(start.updates.iter().cloned());
            self.start_edges(&mut st, &start, cur.at, cur.guard, pre, running);
            let tries = info.tries[k].filter(|_| run.recovery.retry.is_some_and(|n| n > 0));
            let mut copies = start.copies.clone();
            copies.extend(tries.map(|t| Update::assign(t, Expr::Int(0))));
            self.b.edge(
                running,
                ran,
                EdgeSpec::sync(Sync::recv(done_ch)).with_updates(copies),
            );
            let after_success = Cursor {
                at: ran.into(),
                guard: Expr::Bool(true),
                updates: Vec::new(),
            };
            cur = match order {
                RunOrder::Sequence => after_success,
                RunOrder::Fallback => {
                    succeeded.push(after_success);
                    // Until its failure is known, no later run can start.
                    Cursor {
                        at: ran.into(),
                        guard: Expr::Bool(false),
                        updates: Vec::new(),
                    }
                }
            };
            let Some(failed_ch) = failed_ch else {
                continue;
            };
            if order == RunOrder::Sequence && run.recovery.is_final() {
                // The PLP recovers elsewhere; here its failure is final.
                let stopped = self.stopped(&mut st);
                self.b
                    .edge(running, stopped, EdgeSpec::sync(Sync::recv(failed_ch)));
                continue;
            }
            let failed = self.b.loc_for(
                Location::committed(NodeLocation::Failed(i).name()),
                "failed",
                &run.plp,
            );
            self.b
                .edge(running, failed, EdgeSpec::sync(Sync::recv(failed_ch)));
            let given_up = self.retries(&mut st, info, k, i, run, &start, failed, running, tries);
            match order {
                RunOrder::Sequence => {
                    let edges = &run.recovery.on_failure;
                    let unmatched = self.leave_on_failure(
                        &mut st,
                        info,
                        edges,
                        Some(start.plp),
                        given_up,
                        done,
                    );
                    self.stop_if(&mut st, unmatched);
                }
                // The next run is tried.
                RunOrder::Fallback if i + 1 < runs.len() => cur = given_up,
                RunOrder::Fallback => {
                    let edge: Vec<_> = ends
                        .1
                        .map(crate::model::FailureEdge::any)
                        .into_iter()
                        .collect();
                    let unmatched =
                        self.leave_on_failure(&mut st, info, &edge, None, given_up, done);
                    self.stop_if(&mut st, unmatched);
                }
            }
        }
        if order == RunOrder::Sequence {
            succeeded.push(cur);
        }
        for c in succeeded {
            self.finish_runs(&mut st, info, c, next, done);
        }
    }

    /// The PLP of a run and what each start of it updates, or `None` (with
    /// a diagnostic) for an unknown PLP.
    fn run_start(
        &mut self,
        run: &crate::model::Invocation,
        rpath: &dyn Fn() -> ModelPath,
    ) -> Option<RunStart> {
        let Some(&pi) = self.cx.plp_index.get(&run.plp) else {
            self.diags.push(
                Diagnostic::error(Code::UnknownPlp, format!("no PLP named `{}`", run.plp))
                    .at(rpath().field("plp"))
                    .with_help("name a PLP of the system"),
            );
            return None;
        };
        let cx = self.cx;
        let info_p = &cx.plps[pi];
        let mut updates = Vec::new();
        if !run.updates.is_empty() {
            updates.extend(self.assignments(&run.updates, Some(pi), &rpath().field("updates")));
        }
        let mut copies = Vec::new();
        for (bi, bnd) in run.bindings.iter().enumerate() {
            let bpath = rpath().field("bindings").index(bi);
            let Some(param) = info_p.params.get(&bnd.param) else {
                self.diags.push(
                    Diagnostic::error(
                        Code::UnknownParameter,
                        format!("`{}` has no parameter `{}`", run.plp, bnd.param),
                    )
                    .at(bpath)
                    .with_help("bind a declared parameter"),
                );
                continue;
            };
            let (pv, pk) = (param.var, param.kind);
            if param.output {
                let target = match &bnd.value {
                    crate::expr::Expr::Var(v) => cx.target(&mut self.diags, v, None, &bpath),
                    _ => None,
                };
                if let Some((tv, _)) = target {
                    copies.push(Update::assign(tv, Expr::var(pv)));
                } else {
                    self.diags.push(
                        Diagnostic::error(
                            Code::InvalidObservation,
                            format!("the output `{}` must be bound to a variable", bnd.param),
                        )
                        .at(bpath)
                        .with_help("write the name of the variable that receives the result"),
                    );
                }
            } else {
                let value = cx.value_for(&mut self.diags, &bnd.value, pk, Some(pi), &bpath);
                updates.push(Update::assign(pv, value));
            }
        }
        Some(RunStart {
            plp: pi,
            updates,
            copies,
        })
    }

    /// The edges that start a run from `from` under `guard`: into
    /// `start_conflict` when its PLP is still running, else `start_p!`
    /// with `updates` into `running`.
    fn start_edges(
        &mut self,
        st: &mut RunsState<'_>,
        start: &RunStart,
        from: IrNode,
        guard: Expr,
        updates: Vec<Update>,
        running: ir::LocationId,
    ) {
        let info_p = &self.cx.plps[start.plp];
        let (status_p, start_ch) = (Expr::var(info_p.status), info_p.start);
        let conflict = match st.conflict {
            Some(l) => l,
            None => {
                let l = self
                    .b
                    .loc(Location::normal(NodeLocation::StartConflict.name()), "trap");
                st.conflict = Some(l);
                l
            }
        };
        self.b.edge(
            from,
            conflict,
            EdgeSpec::guard(and(
                guard.clone(),
                status_p.clone().equals(Expr::Int(status::RUNNING)),
            )),
        );
        self.b.edge(
            from,
            running,
            EdgeSpec::guard(and(guard, status_p.not_equals(Expr::Int(status::RUNNING))))
                .with_updates(updates)
                .with_sync(Sync::send(start_ch)),
        );
    }

    /// A run's retries from `failed`: while attempts are left, count one
    /// and start the run again (after the retry wait, in `retry_<i>`).
    /// Gives the cursor of a run whose retries are used up (the counter
    /// set back to 0).
    #[allow(clippy::too_many_arguments)]
    fn retries(
        &mut self,
        st: &mut RunsState<'_>,
        info: &GraphInfo<'_>,
        k: usize,
        i: usize,
        run: &crate::model::Invocation,
        start: &RunStart,
        failed: ir::LocationId,
        running: ir::LocationId,
        tries: Option<VarId>,
    ) -> Cursor {
        let (Some(t), Some(n)) = (tries, run.recovery.retry.filter(|&n| n > 0)) else {
            return Cursor {
                at: failed.into(),
                guard: Expr::Bool(true),
                updates: Vec::new(),
            };
        };
        let tv = Expr::var(t);
        let again = tv.clone().lt(Expr::Int(n));
        let count = Update::assign(t, tv.clone() + Expr::Int(1));
        let wait = run.recovery.retry_wait.filter(|w| !w.is_zero());
        match (wait, info.clock[k]) {
            (Some(w), Some(clock)) => {
                let path = self.path.clone().field("runs").index(i).field("retry_wait");
                let ticks = self.ticks(w, &path);
                let c = Expr::clock(clock);
                let retry = self.b.loc_for(
                    Location::normal(NodeLocation::Retry(i).name())
                        .with_invariant(c.clone().le(Expr::Int(ticks))),
                    "waiting to retry",
                    &run.plp,
                );
                self.b.edge(
                    failed,
                    retry,
                    EdgeSpec::guard(again).with_updates([count, Update::reset(clock)]),
                );
                self.start_edges(
                    st,
                    start,
                    retry.into(),
                    c.ge(Expr::Int(ticks)),
                    start.updates.clone(),
                    running,
                );
            }
            _ => {
                let mut updates = vec![count];
                updates.extend(start.updates.iter().cloned());
                self.start_edges(st, start, failed.into(), again, updates, running);
            }
        }
        Cursor {
            at: failed.into(),
            guard: tv.ge(Expr::Int(n)),
            updates: vec![Update::assign(t, Expr::Int(0))],
        }
    }

    /// For each failure edge in order, taken when its failure matches the
    /// PLP's status (and no earlier edge's does): its flag set, the
    /// successor signalled in `recover_<k>`, then the node's end. Gives the
    /// cursor of a failure that no edge takes (none when an edge takes
    /// any failure).
    #[allow(clippy::too_many_arguments)]
    fn leave_on_failure(
        &mut self,
        st: &mut RunsState<'_>,
        info: &GraphInfo<'_>,
        edges: &[crate::model::FailureEdge],
        plp: Option<usize>,
        given_up: Cursor,
        done: ir::LocationId,
    ) -> Cursor {
        let failed = given_up.at;
        let mut earlier: Vec<Expr> = Vec::new();
        let mut rest = Some(given_up);
        for e in edges {
            let Some(j) = info.index.get(e.target.as_str()).copied() else {
                continue;
            };
            // Every edge has its flag, also one no failure can take.
            let flag = st.flags.next().copied();
            let Some(cur) = rest.as_ref() else { continue };
            let matches = match (&e.failure, plp) {
                (Some(f), Some(pi)) => {
                    let p = &self.cx.plps[pi];
                    let codes = p.failures.codes_matching(f);
                    any(codes
                        .into_iter()
                        .map(|c| Expr::var(p.status).equals(Expr::Int(status::failed(c)))))
                }
                _ => Expr::Bool(true),
            };
            let guard = and(
                cur.guard.clone(),
                and(matches.clone(), not(any(earlier.iter().cloned()))),
            );
            let mut u = cur.updates.clone();
            u.extend(flag.map(|f| Update::assign(f, Expr::Bool(true))));
            let recover = self.b.loc(
                Location::committed(NodeLocation::Recover(st.recovers).name()),
                "recovering",
            );
            st.recovers += 1;
            self.b
                .edge(failed, recover, EdgeSpec::guard(guard).with_updates(u));
            match info.go[j] {
                Some(go) => self.b.edge(recover, done, EdgeSpec::sync(Sync::send(go))),
                None => self.b.edge(recover, done, EdgeSpec::default()),
            }
            if e.failure.is_none() {
                rest = None;
            } else {
                earlier.push(matches);
            }
        }
        match rest {
            Some(cur) => Cursor {
                guard: and(cur.guard, not(any(earlier))),
                ..cur
            },
            None => Cursor {
                at: failed,
                guard: Expr::Bool(false),
                updates: Vec::new(),
            },
        }
    }

    /// The `stopped` location: a failure no recovery is left for, final.
    fn stopped(&mut self, st: &mut RunsState<'_>) -> ir::LocationId {
        match st.stopped {
            Some(l) => l,
            None => {
                let l = self
                    .b
                    .loc(Location::normal(NodeLocation::Stopped.name()), "trap");
                st.stopped = Some(l);
                l
            }
        }
    }

    /// Stops from the cursor, unless its guard is false.
    fn stop_if(&mut self, st: &mut RunsState<'_>, cur: Cursor) {
        if cur.guard == Expr::Bool(false) {
            return;
        }
        let stopped = self.stopped(st);
        self.b.edge(
            cur.at,
            stopped,
            EdgeSpec::guard(cur.guard).with_updates(cur.updates),
        );
    }

    /// From the cursor to the successor `next` (its flag set, then `go`
    /// in `forward`), or to the end of the node.
    fn finish_runs(
        &mut self,
        st: &mut RunsState<'_>,
        info: &GraphInfo<'_>,
        cur: Cursor,
        next: Option<(usize, VarId)>,
        done: ir::LocationId,
    ) {
        match next {
            Some((j, flag)) => {
                let (fwd, new) = match st.forward {
                    Some(l) => (l, false),
                    None => {
                        let l = self.b.loc(
                            Location::committed(NodeLocation::Forward.name()),
                            "signal successor",
                        );
                        st.forward = Some(l);
                        (l, true)
                    }
                };
                let mut u = cur.updates;
                u.push(Update::assign(flag, Expr::Bool(true)));
                self.b
                    .edge(cur.at, fwd, EdgeSpec::guard(cur.guard).with_updates(u));
                if new {
                    match info.go[j] {
                        Some(go) => self.b.edge(fwd, done, EdgeSpec::sync(Sync::send(go))),
                        None => self.b.edge(fwd, done, EdgeSpec::default()),
                    }
                }
            }
            None => self.b.edge(
                cur.at,
                done,
                EdgeSpec::guard(cur.guard).with_updates(cur.updates),
            ),
        }
    }
}

/// The automaton of node `k` of graph `g`: its frame (idle, started,
/// finished), its updates and wait, then the work of its kind.
fn translate_node(
    cx: &Shared<'_>,
    watched: &HashSet<VarId>,
    g: &ControlGraph,
    info: &GraphInfo<'_>,
    k: usize,
    n: &Node,
) -> (Automaton, Diagnostics) {
    let (aut_name, _) = info.auts[k].clone();
    let aut = Automaton::new(
        aut_name,
        Origin::Node {
            graph: g.name.clone(),
            node: n.name.clone(),
        },
    );
    let changed = cx.changed;
    let mut nc = NodeCx {
        b: AutomatonBuilder::new(aut, watched, changed),
        path: ModelPath::graph(&g.name).node(&n.name),
        cx,
        diags: Diagnostics::new(),
    };
    // A launcher adds two locations and three edges per run, and a few of
    // each around them: room for them at once, so that the tables of a
    // launcher running thousands of PLPs are not copied (and left half
    // empty) as they grow. Small launchers grow as usual: their few spare
    // places would add up over many nodes.
    if let NodeKind::Launcher { runs, .. } = &n.kind
        && runs.len() >= LARGE_LAUNCHER
    {
        nc.b.aut.reserve(2 * runs.len() + 8, 3 * runs.len() + 8);
    }
    let (start, done) = nc.frame(info, k, n.join, n.name == g.root);
    let path = nc.path.clone();
    let updates = nc.assignments(&n.updates, None, &path.clone().field("updates"));
    let mut cur = Cursor {
        at: start.into(),
        guard: Expr::Bool(true),
        updates,
    };
    let clock = info.clock[k];
    if let Some(w) = n.wait {
        cur = nc.delay(
            cur,
            clock,
            w,
            NodeLocation::Waiting,
            &path.clone().field("wait"),
        );
    }
    match &n.kind {
        NodeKind::Launcher { runs, next } => {
            nc.runs(
                info,
                k,
                cur,
                done,
                runs,
                RunOrder::Sequence,
                (next.as_deref(), None),
            );
        }
        NodeKind::Fallback {
            runs,
            next,
            on_failure,
        } => {
            let ends = (next.as_deref(), on_failure.as_deref());
            nc.runs(info, k, cur, done, runs, RunOrder::Fallback, ends);
        }
        NodeKind::Probabilistic { branches } => nc.probabilistic(info, k, cur, done, branches),
        NodeKind::Conditional { branches } => nc.conditional(info, k, cur, done, branches),
        NodeKind::Concurrent { targets } => nc.concurrent(info, k, cur, done, targets),
    }
    let aut = nc.b.finish();
    debug_assert!(
        aut.location_names().all(NodeLocation::could_name),
        "a node location outside the vocabulary of `node_locations`"
    );
    (aut, nc.diags)
}

/// A branch's successor: its position in the graph and the flag of the
/// edge to it, taken from `flags` (in successor order) if it has a target.
fn branch_successor<'f>(
    info: &GraphInfo<'_>,
    target: Option<&str>,
    flags: &mut std::slice::Iter<'f, VarId>,
) -> Option<(usize, &'f VarId)> {
    // A hash look-up: a linear search here made large graphs quadratic.
    let target = target.and_then(|name| info.index.get(name).copied());
    let flag = if target.is_some() { flags.next() } else { None };
    target.zip(flag)
}

impl NodeCx<'_, '_, '_> {
    /// The frame of node `k`: its idle, started and finished locations (the
    /// root starts started), the edges from idle (on `go`) and finished to
    /// started when the `join` of its incoming flags holds, and from finished
    /// to idle otherwise; `(started, finished)`.
    fn frame(
        &mut self,
        info: &GraphInfo<'_>,
        k: usize,
        join: Join,
        is_root: bool,
    ) -> (ir::LocationId, ir::LocationId) {
        let incoming = &info.incoming[k];
        let join = join_guard(join, incoming);
        let idle = self
            .b
            .loc(Location::normal(NodeLocation::Idle.name()), "idle");
        let start = self
            .b
            .loc(Location::committed(NodeLocation::Start.name()), "started");
        let done = self
            .b
            .loc(Location::committed(NodeLocation::Done.name()), "finished");
        self.b.aut.set_initial(if is_root { start } else { idle });
        let busy = info.busy;
        if let Some(go) = info.go[k] {
            let mut u = clear(incoming);
            u.push(Update::assign(busy, Expr::var(busy) + Expr::Int(1)));
            self.b.edge(
                idle,
                start,
                EdgeSpec::guard(join.clone())
                    .with_sync(Sync::recv(go))
                    .with_updates(u),
            );
            self.b.edge(
                done,
                start,
                EdgeSpec::guard(join.clone()).with_updates(clear(incoming)),
            );
        }
        self.b.edge(
            done,
            idle,
            EdgeSpec::guard(if incoming.is_empty() {
                Expr::Bool(true)
            } else {
                not(join)
            })
            .with_updates([Update::assign(busy, Expr::var(busy) - Expr::Int(1))]),
        );
        (start, done)
    }

    /// The edge of branch `bi` from `from`, made by `spec` from the updates
    /// `u`: to `done` if it has no successor, else setting the successor's
    /// flag, into a committed location from which the successor's `go` is
    /// sent on the way to `done`.
    #[allow(clippy::too_many_arguments)]
    fn branch_edge(
        &mut self,
        info: &GraphInfo<'_>,
        bi: usize,
        from: IrNode,
        done: ir::LocationId,
        succ: Option<(usize, &VarId)>,
        mut u: Vec<Update>,
        spec: impl FnOnce(Vec<Update>) -> EdgeSpec,
    ) {
        match succ {
            Some((j, f)) => {
                u.push(Update::assign(*f, Expr::Bool(true)));
                let bl = self.b.loc(
                    Location::committed(NodeLocation::Branch(bi).name()),
                    "branch taken",
                );
                self.b.edge(from, bl, spec(u));
                match info.go[j] {
                    Some(go) => self.b.edge(bl, done, EdgeSpec::sync(Sync::send(go))),
                    None => self.b.edge(bl, done, EdgeSpec::default()),
                }
            }
            None => self.b.edge(from, done, spec(u)),
        }
    }

    /// A probabilistic node's work from `cur`: a branchpoint with an edge per
    /// branch of positive weight (weights at the branches' common scale).
    fn probabilistic(
        &mut self,
        info: &GraphInfo<'_>,
        k: usize,
        cur: Cursor,
        done: ir::LocationId,
        branches: &[ProbBranch],
    ) {
        let path = self.path.clone();
        let scale = Decimal::common_scale(branches.iter().map(|b| b.probability));
        let bp = self.b.branchpoint("choose branch");
        self.b.edge(
            cur.at,
            bp,
            EdgeSpec::guard(cur.guard).with_updates(cur.updates),
        );
        let mut flag_iter = info.outgoing[k].iter();
        for (bi, br) in branches.iter().enumerate() {
            let bpath = path.clone().field("branches").index(bi);
            let w = br.probability.scaled_to(scale).unwrap_or(0).max(0);
            let w = u64::try_from(self.cx.int32(&mut self.diags, w, "a branch weight", &bpath))
                .unwrap_or(0);
            let u = self.assignments(&br.updates, None, &bpath.clone().field("updates"));
            let succ = branch_successor(info, br.target.as_deref(), &mut flag_iter);
            if w == 0 {
                continue;
            }
            self.branch_edge(info, bi, bp.into(), done, succ, u, |u| {
                EdgeSpec::updates(u).with_weight(w)
            });
        }
    }

    /// A conditional node's work from `cur`: an edge per branch guarded by its
    /// condition, and a trap location where no condition holds.
    fn conditional(
        &mut self,
        info: &GraphInfo<'_>,
        k: usize,
        cur: Cursor,
        done: ir::LocationId,
        branches: &[CondBranch],
    ) {
        let path = self.path.clone();
        let mut guards = Vec::new();
        let mut flag_iter = info.outgoing[k].iter();
        for (bi, br) in branches.iter().enumerate() {
            let bpath = path.clone().field("branches").index(bi);
            let c = self.cx.condition(
                &mut self.diags,
                &br.condition,
                None,
                &bpath.clone().field("condition"),
            );
            guards.push(c.clone());
            let mut u = cur.updates.clone();
            u.extend(self.assignments(&br.updates, None, &bpath.clone().field("updates")));
            let succ = branch_successor(info, br.target.as_deref(), &mut flag_iter);
            let guard = and(cur.guard.clone(), c);
            self.branch_edge(info, bi, cur.at, done, succ, u, |u| {
                EdgeSpec::guard(guard).with_updates(u)
            });
        }
        let none = and(cur.guard.clone(), not(any(guards)));
        if none != Expr::Bool(false) {
            let trap = self
                .b
                .loc(Location::normal(NodeLocation::NoBranch.name()), "trap");
            self.b.edge(cur.at, trap, EdgeSpec::guard(none));
        }
    }

    /// A concurrent node's work from `cur`: every successor's flag set at
    /// once, then the successors signalled one by one through committed
    /// locations.
    fn concurrent(
        &mut self,
        info: &GraphInfo<'_>,
        k: usize,
        cur: Cursor,
        done: ir::LocationId,
        targets: &[String],
    ) {
        let mut u = cur.updates;
        let mut signals = Vec::new();
        // A hash look-up: a linear search here made large graphs quadratic.
        let succ_index = |name: &str| info.index.get(name).copied();
        for (t, f) in targets
            .iter()
            .filter_map(|t| succ_index(t))
            .zip(&info.outgoing[k])
        {
            u.push(Update::assign(*f, Expr::Bool(true)));
            signals.push(t);
        }
        let mut at = cur.at;
        let mut spec = EdgeSpec::guard(cur.guard).with_updates(u);
        for (si, j) in signals.iter().enumerate() {
            let Some(go) = info.go[*j] else { continue };
            let fork = self.b.loc(
                Location::committed(NodeLocation::Fork(si).name()),
                "starting successors",
            );
            self.b.edge(at, fork, spec);
            at = fork.into();
            spec = EdgeSpec::sync(Sync::send(go));
        }
        self.b.edge(at, done, spec);
    }
}
