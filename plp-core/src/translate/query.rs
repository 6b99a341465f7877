//! Lowering queries from the model's names to the network's.
//!
//! In a query, these names are understood:
//!
//! | name | meaning |
//! |---|---|
//! | `door_open` | a system variable (reals compare in the model's units) or constant |
//! | `open_door.running`, `.succeeded`, `.failed`, `.idle` | the PLP's status (`failed` means it sits in a trap) |
//! | `move_to.destination` | a PLP parameter |
//! | `open_door.trap_failure_stuck`, `open_door.main`, … | a location of the PLP's automaton |
//! | `open_door.t` | the PLP's clock, in ticks (see [`Scales`](super::Scales)) |
//! | `node_name.done`, `node_name.idle`, … | a location of a node's automaton (also `graph.node.done`) |
//! | `cross_door.done` | the graph has finished: no node of it is active |
//! | `deadlock` | no transition is possible, now or after any delay |
//! | any name of the network | itself (e.g. `open_door_status`, `open_door.start`) |
//!
//! Time bounds are multiplied by the ticks per time unit.

use crate::hash::HashMap;

use super::lower::{Kind, Lowerer, NameSink, Resolved};
use super::{Ctx, Translation, status};
use crate::decimal::Decimal;
use crate::diagnostic::{Diagnostics, ModelPath};
use crate::expr::{BinOp, Expr};
use crate::ir::{ClockId, VarId};
use crate::query::Query;

#[derive(Debug, Clone)]
struct PlpNames {
    aut: String,
    status: VarId,
    clock: ClockId,
    params: HashMap<String, (VarId, Kind)>,
}

/// What names mean in queries.
#[derive(Debug, Clone, Default)]
pub(crate) struct QueryNames {
    globals: HashMap<String, Resolved>,
    plps: HashMap<String, PlpNames>,
    /// `node` → automaton names (several when node names repeat across graphs).
    nodes: HashMap<String, Vec<String>>,
    /// `graph.node` → automaton name.
    graph_nodes: HashMap<String, String>,
    graphs: HashMap<String, VarId>,
}

impl QueryNames {
    /// The names, moved out of the finished translation context (its
    /// tables are not needed afterwards, and are large for large systems).
    pub fn build(cx: &mut Ctx<'_>) -> QueryNames {
        let mut globals = crate::hash::map_with_capacity(cx.vars.len() + cx.consts.len());
        for (name, (v, k, _)) in std::mem::take(&mut cx.vars) {
            globals.insert(name, Resolved::Var(v, k));
        }
        for (name, r) in std::mem::take(&mut cx.consts) {
            globals.insert(name, r);
        }
        let infos = std::mem::take(&mut cx.plps);
        let mut plps = crate::hash::map_with_capacity(infos.len());
        for (p, info) in cx.system.plps.iter().zip(infos) {
            plps.insert(
                p.name.clone(),
                PlpNames {
                    aut: info.aut_name,
                    status: info.status,
                    clock: info.clock,
                    params: info
                        .params
                        .into_iter()
                        .map(|(n, (v, k, _))| (n, (v, k)))
                        .collect(),
                },
            );
        }
        let mut nodes: HashMap<String, Vec<String>> = HashMap::default();
        let mut graph_nodes = HashMap::default();
        for ((g, n), id) in std::mem::take(&mut cx.node_auts) {
            let name = cx
                .net
                .automaton(id)
                .map(|a| a.name().to_string())
                .unwrap_or_default();
            graph_nodes.insert(format!("{g}.{n}"), name.clone());
            nodes.entry(n).or_default().push(name);
        }
        QueryNames {
            globals,
            plps,
            nodes,
            graph_nodes,
            graphs: std::mem::take(&mut cx.graph_busy),
        }
    }
}

fn internal(v: VarId) -> Expr {
    Expr::Var(format!("@{}", v.index()))
}

fn test(v: VarId, op: BinOp, value: i64) -> Resolved {
    Resolved::Test(Box::new(Expr::binary(op, internal(v), Expr::num(value))))
}

impl Translation {
    fn resolve_query_name(&self, name: &str) -> Option<Resolved> {
        let names = &self.names;
        let net = &self.network;
        if let Some(idx) = name.strip_prefix('@') {
            let v = VarId::from_index(idx.parse().ok()?);
            return Some(Resolved::Var(v, Kind::Int));
        }
        if let Some(r) = names.globals.get(name) {
            return Some(r.clone());
        }
        let location = |aut: &str, loc: &str| -> Option<Resolved> {
            let id = net.automaton_id(aut)?;
            net.automaton(id)?.location_by_name(loc)?;
            Some(Resolved::Location(format!("{aut}.{loc}")))
        };
        if let Some((head, tail)) = name.split_once('.') {
            if let Some(p) = names.plps.get(head) {
                match tail {
                    "running" => return Some(test(p.status, BinOp::Eq, status::RUNNING)),
                    "succeeded" => return Some(test(p.status, BinOp::Eq, status::SUCCEEDED)),
                    "failed" => return Some(test(p.status, BinOp::Eq, status::FAILED)),
                    "idle" => return Some(test(p.status, BinOp::Eq, status::IDLE)),
                    "t" => return Some(Resolved::Clock(p.clock)),
                    _ => {}
                }
                if let Some((v, k)) = p.params.get(tail) {
                    return Some(Resolved::Var(*v, *k));
                }
                if let Some(r) = location(&p.aut, tail) {
                    return Some(r);
                }
            }
            if let Some(busy) = names.graphs.get(head)
                && tail == "done"
            {
                return Some(test(*busy, BinOp::Eq, 0));
            }
            if let Some((node, loc)) = tail.split_once('.')
                && let Some(aut) = names.graph_nodes.get(&format!("{head}.{node}"))
            {
                return location(aut, loc);
            }
            if let Some(auts) = names.nodes.get(head)
                && auts.len() == 1
                && let Some(r) = location(&auts[0], tail)
            {
                return Some(r);
            }
            // Raw network names: `automaton.location`.
            return location(head, tail);
        }
        match net.lookup(name)? {
            crate::ir::GlobalName::Var(v) => Some(Resolved::Var(v, Kind::Int)),
            crate::ir::GlobalName::Const(c) => Some(Resolved::Const(c, Kind::Int)),
            crate::ir::GlobalName::Clock(c) => Some(Resolved::Clock(c)),
            _ => None,
        }
    }

    /// Every name a query may use, for suggestions.
    pub fn query_names(&self) -> Vec<String> {
        let n = &self.names;
        let mut out: Vec<String> = n.globals.keys().cloned().collect();
        for (p, info) in &n.plps {
            for s in ["running", "succeeded", "failed", "idle", "t"] {
                out.push(format!("{p}.{s}"));
            }
            out.extend(info.params.keys().map(|k| format!("{p}.{k}")));
            if let Some(id) = self.network.automaton_id(&info.aut)
                && let Some(a) = self.network.automaton(id)
            {
                out.extend(a.locations().iter().map(|l| format!("{p}.{}", l.name())));
            }
        }
        for (node, auts) in &n.nodes {
            if let [aut] = auts.as_slice()
                && let Some(id) = self.network.automaton_id(aut)
                && let Some(a) = self.network.automaton(id)
            {
                out.extend(a.locations().iter().map(|l| format!("{node}.{}", l.name())));
            }
        }
        out.extend(n.graphs.keys().map(|g| format!("{g}.done")));
        out.sort();
        out.dedup();
        out
    }

    /// Rewrites a query from the model's names to the network's, with time
    /// bounds in ticks, ready for the engines and for UPPAAL.
    ///
    /// # Errors
    /// Unknown names (with a suggestion) and bounds that are not whole ticks.
    ///
    /// ```
    /// use plp_core::{query::Query, reference::benchmarks, translate::translate};
    /// let t = translate(&benchmarks::sequence(2).unwrap()).unwrap();
    /// let q: Query = "Pr[<=6](<> move_forward_00002.succeeded)".parse().unwrap();
    /// assert_eq!(
    ///     t.lower_query(&q).unwrap().to_string(),
    ///     "Pr[<=6](<> move_forward_00002_status == 2)"
    /// );
    /// ```
    pub fn lower_query(&self, query: &Query) -> Result<Query, Diagnostics> {
        let resolve = |n: &str| self.resolve_query_name(n);
        let known = |n: &str| resolve(n).is_some();
        let candidates = self.query_names();
        let refs: Vec<&str> = candidates.iter().map(String::as_str).collect();
        let unknown = query.check_names(&known, &refs);
        if !unknown.is_empty() {
            return Err(unknown);
        }
        let sink = NameSink(&self.network);
        let what = format!("query `{query}`");
        let lowerer = Lowerer {
            sink: &sink,
            resolve: &resolve,
            value_scale: self.scales.value as i64,
            what: &what,
        };
        let lowered = query
            .try_map_predicates(|e| lowerer.value(e).map(|(e, _)| e))
            .map_err(|d| Diagnostics::from(d.at(ModelPath::query(0))))?;
        lowered
            .scaled_time(self.scales.time)
            .map_err(Diagnostics::from)
    }

    /// The ticks of a time in the model's units, if exact.
    pub fn ticks(&self, t: Decimal) -> Option<i64> {
        self.scales.ticks(t)
    }
}
