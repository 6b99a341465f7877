//! The automata of control-graph nodes (semantics in the [module docs](super)).

use crate::hash::{HashMap, HashSet};

use rayon::prelude::*;

use super::emit::{AutomatonBuilder, EdgeSpec, all, and, any, not};
use super::{Ctx, Shared, status};
use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic, Diagnostics, ModelPath};
use crate::expr::Assignment;
use crate::ir::{
    self, Automaton, AutomatonId, ChannelId, ClockId, Expr, Location, Node as IrNode, Origin, Sync,
    Update, VarId, VarKind, VarOrigin,
};
use crate::model::{ControlGraph, Join, Node, NodeKind, ParameterKind};

/// Where the next edge of a node's work starts.
struct Cursor {
    at: IrNode,
    guard: Expr,
    updates: Vec<Update>,
}

struct GraphInfo<'g> {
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

pub(super) fn translate_graphs(cx: &mut Ctx<'_>, watched: &HashSet<VarId>) {
    let system = cx.system;
    let mut next_id = cx.net.automata().len();
    let mut infos = Vec::new();
    for g in &system.graphs {
        infos.push(declare_graph(cx, g, &mut next_id));
    }
    for (g, info) in system.graphs.iter().zip(&infos) {
        // Node automata read only the shared context (everything they use is
        // declared above): built in parallel, added in node order.
        let built: Vec<(Automaton, Diagnostics)> = g
            .nodes
            .par_iter()
            .enumerate()
            .map(|(k, n)| translate_node(&cx.shared, watched, g, info, k, n))
            .collect();
        for ((k, n), (aut, diags)) in g.nodes.iter().enumerate().zip(built) {
            cx.diags.extend(diags);
            cx.node_auts
                .insert((g.name.clone(), n.name.clone()), info.auts[k].1);
            cx.net.push_automaton(aut);
        }
        cx.graph_busy.insert(g.name.clone(), info.busy);
    }
}

fn declare_graph<'g>(cx: &mut Ctx<'_>, g: &'g ControlGraph, next_id: &mut usize) -> GraphInfo<'g> {
    let index: HashMap<&str, usize> = g
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| (n.name.as_str(), i))
        .collect();
    let mut auts = Vec::new();
    for n in &g.nodes {
        let name = if cx.alloc.is_taken(&n.name) {
            cx.alloc.claim(format!("{}_{}", g.name, n.name))
        } else {
            cx.alloc.claim(&n.name)
        };
        auts.push((name, AutomatonId::from_index(*next_id)));
        *next_id += 1;
    }
    let mut incoming = vec![Vec::new(); g.nodes.len()];
    let mut outgoing = vec![Vec::new(); g.nodes.len()];
    for (i, n) in g.nodes.iter().enumerate() {
        for s in n.successors() {
            let Some(&j) = index.get(s) else {
                cx.error(
                    Diagnostic::error(Code::UnknownNode, format!("no node named `{s}`"))
                        .at(ModelPath::graph(&g.name).node(&n.name))
                        .with_help("name a node of the same graph"),
                );
                continue;
            };
            let name = cx.alloc.claim(format!("{}_to_{}", auts[i].0, auts[j].0));
            let flag = cx.net.add_var(
                ir::VarDecl::new(name, VarKind::Bool { init: false }).with_origin(
                    VarOrigin::ControlFlow {
                        graph: g.name.clone(),
                        node: n.name.clone(),
                    },
                ),
            );
            incoming[j].push(flag);
            outgoing[i].push(flag);
        }
    }
    let go = incoming
        .iter()
        .zip(&auts)
        .map(|(inc, (name, _))| {
            (!inc.is_empty()).then(|| {
                let c = cx.alloc.claim(format!("go_{name}"));
                cx.net.add_channel(c)
            })
        })
        .collect();
    let clock = g
        .nodes
        .iter()
        .zip(&auts)
        .map(|(n, (name, id))| {
            let waits = n.wait.is_some()
                || matches!(&n.kind, NodeKind::Launcher { runs, .. } if runs.iter().any(|r| r.wait.is_some()));
            waits.then(|| {
                let c = cx.alloc.claim(format!("{name}_t"));
                cx.net.add_clock_owned(c, *id)
            })
        })
        .collect();
    let busy_name = cx.alloc.claim(format!("{}_busy", g.name));
    let busy = cx.net.add_var(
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
        name: &str,
        path: &ModelPath,
    ) -> Cursor {
        let ticks = self.ticks(w, path);
        let Some(clock) = clock else {
            return cur;
        };
        let t = Expr::clock(clock);
        let l = self.b.loc(
            Location::normal(name.to_string()).with_invariant(t.clone().le(Expr::Int(ticks))),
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
    let idle = nc.b.loc(Location::normal("idle"), "idle");
    let start = nc.b.loc(Location::committed("start"), "started");
    let done = nc.b.loc(Location::committed("done"), "finished");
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
        cur = nc.delay(cur, clock, w, "waiting", &path.clone().field("wait"));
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
                let rpath = path.clone().field("runs").index(i);
                let Some(&pi) = nc.cx.plp_index.get(&run.plp) else {
                    nc.diags.push(
                        Diagnostic::error(Code::UnknownPlp, format!("no PLP named `{}`", run.plp))
                            .at(rpath.clone().field("plp"))
                            .with_help("name a PLP of the system"),
                    );
                    continue;
                };
                if let Some(w) = run.wait {
                    cur = nc.delay(
                        cur,
                        clock,
                        w,
                        &format!("delay_{i}"),
                        &rpath.clone().field("wait"),
                    );
                }
                let plp = &cx.system.plps[pi];
                let info_p = &cx.plps[pi];
                let mut updates = cur.updates;
                updates.extend(nc.assignments(
                    &run.updates,
                    Some(pi),
                    &rpath.clone().field("updates"),
                ));
                let mut copies = Vec::new();
                for (bi, bnd) in run.bindings.iter().enumerate() {
                    let bpath = rpath.clone().field("bindings").index(bi);
                    let Some((pv, pk, _)) = info_p.params.get(&bnd.param).cloned() else {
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
                    let output = plp
                        .parameter(&bnd.param)
                        .is_some_and(|p| p.kind == ParameterKind::Output);
                    if output {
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
                    Location::normal(format!("running_{i}")),
                    "running",
                    &run.plp,
                );
                let ran =
                    nc.b.loc_for(Location::committed(format!("ran_{i}")), "ran", &run.plp);
                let conflict = match conflict_at {
                    Some(l) => l,
                    None => {
                        let l = nc.b.loc(Location::normal("start_conflict"), "trap");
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
                    let fwd = nc.b.loc(Location::committed("forward"), "signal successor");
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
                        let bl =
                            nc.b.loc(Location::committed(format!("branch_{bi}")), "branch taken");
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
                        let bl =
                            nc.b.loc(Location::committed(format!("branch_{bi}")), "branch taken");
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
                let trap = nc.b.loc(Location::normal("no_branch"), "trap");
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
                    Location::committed(format!("fork_{si}")),
                    "starting successors",
                );
                nc.b.edge(at, fork, spec);
                at = fork.into();
                spec = EdgeSpec::sync(Sync::send(go));
            }
            nc.b.edge(at, done, spec);
        }
    }
    (nc.b.finish(), nc.diags)
}
