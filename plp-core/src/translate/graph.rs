//! The automata of control-graph nodes (semantics in the [module docs](super)).

use crate::hash::{HashMap, HashSet};

use rayon::prelude::*;

use super::emit::{AutomatonBuilder, EdgeSpec, all, and, any, not};
use super::names::{Claim, bucket_order, joined};
use super::node_locations::NodeLocation;
use super::{Ctx, Shared, build_sharing_alike, status};
use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};
use crate::expr::Assignment;
use crate::ir::{
    self, Automaton, AutomatonId, ChannelId, ClockId, Expr, Location, Node as IrNode, Origin, Sync,
    Update, VarId, VarKind, VarOrigin,
};
use crate::model::{ControlGraph, Join, Node, NodeKind};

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
    let vars = graphs.len() + nodes.clone().map(|n| n.successors().len()).sum::<usize>();
    let clocks = nodes.clone().filter(|n| waits(n)).count();
    (vars, clocks, nodes.count())
}

/// Whether a node waits, itself or before one of its runs (and so has a
/// clock). A wait of 0 is no wait: the step it delays is a zero-time step
/// of the instant, as if no wait were given.
fn waits(n: &Node) -> bool {
    let positive = |w: &Option<Decimal>| w.is_some_and(|w| !w.is_zero());
    positive(&n.wait)
        || matches!(&n.kind, NodeKind::Launcher { runs, .. } if runs.iter().any(|r| positive(&r.wait)))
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
    let alloc = &cx.alloc;
    let (index, mut claims) = rayon::join(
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
    );
    let first_aut = *next_id;
    *next_id += count;
    let auts: Vec<(String, AutomatonId)> = cx.alloc.claim_all_with(
        &mut claims,
        |alloc, k, c| {
            // A node named like a PLP or an earlier node is prefixed with
            // its graph's name.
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
    );
    // The flags, in node and successor order; unknown successors are
    // reported in that order.
    let resolved: Vec<Result<(usize, usize), Diagnostic>> = g
        .nodes
        .par_iter()
        .enumerate()
        .flat_map_iter(|(i, n)| {
            let index = &index;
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
    let first_var = cx.net.vars().len();
    let first_channel = cx.net.channels().len();
    let first_clock = cx.net.clocks().len();
    let alloc = &cx.alloc;
    let mut flag_claims: Vec<Claim> = edges
        .par_iter()
        .map(|&(i, j)| alloc.prepare(joined(&[&auts[i].0, "_to_", &auts[j].0])))
        .collect();
    let mut vars: Vec<ir::VarDecl> = cx.alloc.claim_all(&mut flag_claims, |claims| {
        claims
            .par_iter_mut()
            .zip(&edges)
            .map(|(c, &(i, _))| {
                ir::VarDecl::new(c.take_name(), VarKind::Bool { init: false }).with_origin(
                    VarOrigin::ControlFlow {
                        graph: g.name.clone(),
                        node: g.nodes[i].name.clone(),
                    },
                )
            })
            .collect()
    });
    let mut incoming = vec![Vec::new(); count];
    let mut outgoing = vec![Vec::new(); count];
    for (e, &(i, j)) in edges.iter().enumerate() {
        let flag = VarId::from_index(first_var + e);
        incoming[j].push(flag);
        outgoing[i].push(flag);
    }
    // `go` channels of the nodes with predecessors, then clocks of the
    // nodes that wait.
    let alloc = &cx.alloc;
    let go_claims: Vec<(usize, Claim)> = incoming
        .par_iter()
        .zip(&auts)
        .enumerate()
        .filter(|(_, (inc, _))| !inc.is_empty())
        .map(|(k, (_, (name, _)))| (k, alloc.prepare(joined(&["go_", name]))))
        .collect();
    let clock_claims: Vec<(usize, Claim)> = g
        .nodes
        .par_iter()
        .zip(&auts)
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
    let busy_name = cx.alloc.claim(joined(&[&g.name, "_busy"]));
    let busy = VarId::from_index(first_var + vars.len());
    vars.push(
        ir::VarDecl::new(
            busy_name,
            VarKind::Int {
                lo: 0,
                hi: i64::try_from(count)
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
        busy,
    }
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
    let is_root = n.name == g.root;
    let incoming = &info.incoming[k];
    let join = join_guard(n.join, incoming);
    let idle =
        nc.b.loc(Location::normal(NodeLocation::Idle.name()), "idle");
    let start =
        nc.b.loc(Location::committed(NodeLocation::Start.name()), "started");
    let done =
        nc.b.loc(Location::committed(NodeLocation::Done.name()), "finished");
    nc.b.aut.set_initial(if is_root { start } else { idle });
    let busy = info.busy;
    if let Some(go) = info.go[k] {
        let mut u = clear(incoming);
        u.push(Update::assign(busy, Expr::var(busy) + Expr::Int(1)));
        nc.b.edge(
            idle,
            start,
            EdgeSpec::guard(join.clone())
                .with_sync(Sync::recv(go))
                .with_updates(u),
        );
        nc.b.edge(
            done,
            start,
            EdgeSpec::guard(join.clone()).with_updates(clear(incoming)),
        );
    }
    nc.b.edge(
        done,
        idle,
        EdgeSpec::guard(if incoming.is_empty() {
            Expr::Bool(true)
        } else {
            not(join)
        })
        .with_updates([Update::assign(busy, Expr::var(busy) - Expr::Int(1))]),
    );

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
    let flags = &info.outgoing[k];
    // A hash look-up: a linear search here made large graphs quadratic.
    let succ_index = |name: &str| info.index.get(name).copied();
    match &n.kind {
        NodeKind::Launcher { runs, next } => {
            // One `start_conflict` location per launcher, made on first need.
            let mut conflict_at: Option<ir::LocationId> = None;
            let cx = nc.cx;
            for (i, run) in runs.iter().enumerate() {
                // Made for what a run has (and for diagnostics) only: a
                // launcher can run thousands of PLPs.
                let rpath = || path.clone().field("runs").index(i);
                let Some(&pi) = nc.cx.plp_index.get(&run.plp) else {
                    nc.diags.push(
                        Diagnostic::error(Code::UnknownPlp, format!("no PLP named `{}`", run.plp))
                            .at(rpath().field("plp"))
                            .with_help("name a PLP of the system"),
                    );
                    continue;
                };
                if let Some(w) = run.wait {
                    cur = nc.delay(
                        cur,
                        clock,
                        w,
                        NodeLocation::Delay(i),
                        &rpath().field("wait"),
                    );
                }
                let info_p = &cx.plps[pi];
                let mut updates = cur.updates;
                if !run.updates.is_empty() {
                    updates.extend(nc.assignments(
                        &run.updates,
                        Some(pi),
                        &rpath().field("updates"),
                    ));
                }
                let mut copies = Vec::new();
                for (bi, bnd) in run.bindings.iter().enumerate() {
                    let bpath = rpath().field("bindings").index(bi);
                    let Some(param) = info_p.params.get(&bnd.param) else {
                        nc.diags.push(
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
                            crate::expr::Expr::Var(v) => {
                                nc.cx.target(&mut nc.diags, v, None, &bpath)
                            }
                            _ => None,
                        };
                        if let Some((tv, _)) = target {
                            copies.push(Update::assign(tv, Expr::var(pv)));
                        } else {
                            nc.diags.push(
                                Diagnostic::error(
                                    Code::InvalidObservation,
                                    format!(
                                        "the output `{}` must be bound to a variable",
                                        bnd.param
                                    ),
                                )
                                .at(bpath)
                                .with_help(
                                    "write the name of the variable that receives the result",
                                ),
                            );
                        }
                    } else {
                        let value =
                            nc.cx
                                .value_for(&mut nc.diags, &bnd.value, pk, Some(pi), &bpath);
                        updates.push(Update::assign(pv, value));
                    }
                }
                let status_p = Expr::var(info_p.status);
                let running = nc.b.loc_for(
                    Location::normal(NodeLocation::Running(i).name()),
                    "running",
                    &run.plp,
                );
                let ran = nc.b.loc_for(
                    Location::committed(NodeLocation::Ran(i).name()),
                    "ran",
                    &run.plp,
                );
                let conflict = match conflict_at {
                    Some(l) => l,
                    None => {
                        let l =
                            nc.b.loc(Location::normal(NodeLocation::StartConflict.name()), "trap");
                        conflict_at = Some(l);
                        l
                    }
                };
                nc.b.edge(
                    cur.at,
                    conflict,
                    EdgeSpec::guard(and(
                        cur.guard.clone(),
                        status_p.clone().equals(Expr::Int(status::RUNNING)),
                    )),
                );
                nc.b.edge(
                    cur.at,
                    running,
                    EdgeSpec::guard(and(
                        cur.guard,
                        status_p.not_equals(Expr::Int(status::RUNNING)),
                    ))
                    .with_updates(updates)
                    .with_sync(Sync::send(info_p.start)),
                );
                nc.b.edge(
                    running,
                    ran,
                    EdgeSpec::sync(Sync::recv(info_p.done)).with_updates(copies),
                );
                cur = Cursor {
                    at: ran.into(),
                    guard: Expr::Bool(true),
                    updates: Vec::new(),
                };
            }
            match next.as_deref().and_then(succ_index) {
                Some(j) => {
                    let fwd = nc.b.loc(
                        Location::committed(NodeLocation::Forward.name()),
                        "signal successor",
                    );
                    let mut u = cur.updates;
                    u.extend(flags.first().map(|f| Update::assign(*f, Expr::Bool(true))));
                    nc.b.edge(cur.at, fwd, EdgeSpec::guard(cur.guard).with_updates(u));
                    match info.go[j] {
                        Some(go) => nc.b.edge(fwd, done, EdgeSpec::sync(Sync::send(go))),
                        None => nc.b.edge(fwd, done, EdgeSpec::default()),
                    }
                }
                None => nc.b.edge(
                    cur.at,
                    done,
                    EdgeSpec::guard(cur.guard).with_updates(cur.updates),
                ),
            }
        }
        NodeKind::Probabilistic { branches } => {
            let scale = Decimal::common_scale(branches.iter().map(|b| b.probability));
            let bp = nc.b.branchpoint("choose branch");
            nc.b.edge(
                cur.at,
                bp,
                EdgeSpec::guard(cur.guard).with_updates(cur.updates),
            );
            let mut flag_iter = flags.iter();
            for (bi, br) in branches.iter().enumerate() {
                let bpath = path.clone().field("branches").index(bi);
                let w = br.probability.scaled_to(scale).unwrap_or(0).max(0);
                let w = u64::try_from(nc.cx.int32(&mut nc.diags, w, "a branch weight", &bpath))
                    .unwrap_or(0);
                let mut u = nc.assignments(&br.updates, None, &bpath.clone().field("updates"));
                let target = br.target.as_deref().and_then(succ_index);
                let flag = if target.is_some() {
                    flag_iter.next()
                } else {
                    None
                };
                if w == 0 {
                    continue;
                }
                match (target, flag) {
                    (Some(j), Some(f)) => {
                        u.push(Update::assign(*f, Expr::Bool(true)));
                        let bl = nc.b.loc(
                            Location::committed(NodeLocation::Branch(bi).name()),
                            "branch taken",
                        );
                        nc.b.edge(bp, bl, EdgeSpec::updates(u).with_weight(w));
                        match info.go[j] {
                            Some(go) => nc.b.edge(bl, done, EdgeSpec::sync(Sync::send(go))),
                            None => nc.b.edge(bl, done, EdgeSpec::default()),
                        }
                    }
                    _ => nc.b.edge(bp, done, EdgeSpec::updates(u).with_weight(w)),
                }
            }
        }
        NodeKind::Conditional { branches } => {
            let mut guards = Vec::new();
            let mut flag_iter = flags.iter();
            for (bi, br) in branches.iter().enumerate() {
                let bpath = path.clone().field("branches").index(bi);
                let c = nc.cx.condition(
                    &mut nc.diags,
                    &br.condition,
                    None,
                    &bpath.clone().field("condition"),
                );
                guards.push(c.clone());
                let mut u = cur.updates.clone();
                u.extend(nc.assignments(&br.updates, None, &bpath.clone().field("updates")));
                let target = br.target.as_deref().and_then(succ_index);
                let flag = if target.is_some() {
                    flag_iter.next()
                } else {
                    None
                };
                let guard = and(cur.guard.clone(), c);
                match (target, flag) {
                    (Some(j), Some(f)) => {
                        u.push(Update::assign(*f, Expr::Bool(true)));
                        let bl = nc.b.loc(
                            Location::committed(NodeLocation::Branch(bi).name()),
                            "branch taken",
                        );
                        nc.b.edge(cur.at, bl, EdgeSpec::guard(guard).with_updates(u));
                        match info.go[j] {
                            Some(go) => nc.b.edge(bl, done, EdgeSpec::sync(Sync::send(go))),
                            None => nc.b.edge(bl, done, EdgeSpec::default()),
                        }
                    }
                    _ => {
                        nc.b.edge(cur.at, done, EdgeSpec::guard(guard).with_updates(u))
                    }
                }
            }
            let none = and(cur.guard.clone(), not(any(guards)));
            if none != Expr::Bool(false) {
                let trap =
                    nc.b.loc(Location::normal(NodeLocation::NoBranch.name()), "trap");
                nc.b.edge(cur.at, trap, EdgeSpec::guard(none));
            }
        }
        NodeKind::Concurrent { targets } => {
            let mut u = cur.updates;
            let mut signals = Vec::new();
            for (t, f) in targets.iter().filter_map(|t| succ_index(t)).zip(flags) {
                u.push(Update::assign(*f, Expr::Bool(true)));
                signals.push(t);
            }
            // Set every flag at once, then signal the successors one by one.
            let mut at = cur.at;
            let mut spec = EdgeSpec::guard(cur.guard).with_updates(u);
            for (si, j) in signals.iter().enumerate() {
                let Some(go) = info.go[*j] else { continue };
                let fork = nc.b.loc(
                    Location::committed(NodeLocation::Fork(si).name()),
                    "starting successors",
                );
                nc.b.edge(at, fork, spec);
                at = fork.into();
                spec = EdgeSpec::sync(Sync::send(go));
            }
            nc.b.edge(at, done, spec);
        }
    }
    let aut = nc.b.finish();
    debug_assert!(
        aut.location_names().all(NodeLocation::could_name),
        "a node location outside the vocabulary of `node_locations`"
    );
    (aut, nc.diags)
}
