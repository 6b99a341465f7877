//! Lowering queries from the model's names to the network's.
//!
//! In a query, these names are understood:
//!
//! | name | meaning |
//! |---|---|
//! | `door_open` | a system variable (reals compare in the model's units) or constant |
//! | `open_door.running`, `.succeeded`, `.failed`, `.idle` | the outcome of the PLP's last run (`failed`: it ended in a trap) |
//! | `grasp.failed_slip`, `.failed_precondition`, `.failed_concurrent`, … | the last run failed that way (see [`Plp::failure_names`](crate::model::Plp::failure_names)) |
//! | `move_to.destination` | a PLP parameter |
//! | `open_door.trap_failure_stuck`, `open_door.main`, … | a location of the PLP's automaton |
//! | `open_door.t` | the PLP's clock, in ticks (see [`Scales`](super::Scales)) |
//! | `node_name.done`, `node_name.idle`, … | a location of a node's automaton (also `graph.node.done`) |
//! | `cross_door.done` | the graph has finished: no node of it is active |
//! | `deadlock` | no transition is possible, now or after any delay |
//! | any name of the network | itself (e.g. `open_door_status`, `open_door.start`) |
//!
//! Time bounds are multiplied by the ticks per time unit.

use std::sync::OnceLock;

use crate::hash::HashMap;

use super::lower::{Kind, Lowerer, NameSink, Resolved};
use super::{Ctx, PlpInfo, Translation, status};
use crate::decimal::Decimal;
use crate::diagnostic::{Diagnostics, ModelPath};
use crate::expr::{BinOp, Expr};
use crate::ir::{AutomatonId, VarId};
use crate::model::{Outcome, VarType};
use crate::query::Query;

/// What names mean in queries: the tables translation built, kept as they
/// are (moved out of the context, neither copied nor re-hashed).
#[derive(Debug, Clone, Default)]
pub(crate) struct QueryNames {
    /// The model's variables.
    vars: HashMap<String, (VarId, Kind, VarType)>,
    /// The model's constants (a constant hides a variable of its name).
    consts: HashMap<String, Resolved>,
    /// PLP name → index into `plps` (the last PLP of a repeated name).
    plp_index: HashMap<String, usize>,
    /// Each PLP's automaton, status, clock and parameters, in model order.
    plps: Vec<PlpInfo>,
    /// `(graph, node)` → the node's automaton.
    node_auts: HashMap<(String, String), AutomatonId>,
    /// `node` → its automaton, or `None` when the node name repeats across
    /// graphs; built from `node_auts` when a query first needs it.
    nodes: OnceLock<HashMap<String, Option<AutomatonId>>>,
    /// Graph name → its count of active nodes.
    graphs: HashMap<String, VarId>,
}

impl QueryNames {
    /// The names, moved out of the finished translation context (its
    /// tables are not needed afterwards, and are large for large systems).
    pub fn build(cx: &mut Ctx<'_>) -> QueryNames {
        QueryNames {
            vars: std::mem::take(&mut cx.vars),
            consts: std::mem::take(&mut cx.consts),
            plp_index: std::mem::take(&mut cx.plp_index),
            plps: std::mem::take(&mut cx.plps),
            node_auts: std::mem::take(&mut cx.node_auts),
            nodes: OnceLock::new(),
            graphs: std::mem::take(&mut cx.graph_busy),
        }
    }

    /// A system variable or constant.
    fn global(&self, name: &str) -> Option<Resolved> {
        if let Some(r) = self.consts.get(name) {
            return Some(r.clone());
        }
        self.vars.get(name).map(|(v, k, _)| Resolved::Var(*v, *k))
    }

    /// The PLP of this name.
    fn plp(&self, name: &str) -> Option<&PlpInfo> {
        self.plps.get(*self.plp_index.get(name)?)
    }

    /// The automaton of each node name (`None` when the name repeats
    /// across graphs), built on first use.
    fn nodes(&self) -> &HashMap<String, Option<AutomatonId>> {
        self.nodes.get_or_init(|| {
            let mut out: HashMap<String, Option<AutomatonId>> = HashMap::default();
            for ((_, n), id) in &self.node_auts {
                out.entry(n.clone())
                    .and_modify(|a| *a = None)
                    .or_insert(Some(*id));
            }
            out
        })
    }
}

/// A network variable in a model expression: `@<index>`, a name no model
/// element can have, which the resolvers map back to the variable.
pub(crate) fn internal(v: VarId) -> Expr {
    Expr::Var(format!("@{}", v.index()))
}

/// The variable an internal name (`@<index>`) stands for.
pub(crate) fn internal_var(name: &str) -> Option<VarId> {
    Some(VarId::from_index(name.strip_prefix('@')?.parse().ok()?))
}

fn test(v: VarId, op: BinOp, value: i64) -> Resolved {
    Resolved::Test(Box::new(Expr::binary(op, internal(v), Expr::num(value))))
}

/// `p.<attr>`, an outcome of the PLP's last run, as a test of its status
/// (`grasp.succeeded`: `grasp_status == 2`; `grasp.failed`:
/// `grasp_status >= 3`; `grasp.failed_slip`: the status of that failure).
pub(crate) fn outcome_test(info: &PlpInfo, attr: &str) -> Option<Resolved> {
    let st = info.status;
    Some(match info.failures.outcome(attr)? {
        Outcome::Idle => test(st, BinOp::Eq, status::IDLE),
        Outcome::Running => test(st, BinOp::Eq, status::RUNNING),
        Outcome::Succeeded => test(st, BinOp::Eq, status::SUCCEEDED),
        Outcome::Failed(codes) if codes.is_empty() => test(st, BinOp::Ge, status::FAILED),
        Outcome::Failed(codes) => {
            let one =
                |c: usize| Expr::binary(BinOp::Eq, internal(st), Expr::num(status::failed(c)));
            let mut tests = codes.into_iter().map(one);
            let first = tests.next()?;
            Resolved::Test(Box::new(
                tests.fold(first, |a, b| Expr::binary(BinOp::Or, a, b)),
            ))
        }
    })
}

/// The network variables that stand for a model's values, for reading a
/// simulated state in the model's terms (e.g. to write an execution log).
///
/// ```
/// use plp_core::model::{Value, VarType};
/// use plp_core::{reference, translate::translate, Decimal};
/// let system = reference::door_crossing().unwrap();
/// let t = translate(&system).unwrap();
/// let status = t.plp_status("open_door").unwrap();
/// assert_eq!(t.network.var("open_door_status"), Some(status));
/// assert!(t.variable("door_open").is_some());
/// assert_eq!(t.plp_parameter("open_door", "nope"), None);
/// assert_eq!(t.model_value(&VarType::Bool, 1), Value::Bool(true));
/// ```
impl Translation {
    /// The variable of a system variable.
    pub fn variable(&self, name: &str) -> Option<VarId> {
        self.names.vars.get(name).map(|(v, _, _)| *v)
    }

    /// The status variable of a PLP (see [`status`](super::status)).
    pub fn plp_status(&self, plp: &str) -> Option<VarId> {
        self.names.plp(plp).map(|p| p.status)
    }

    /// The variable of a PLP's parameter.
    pub fn plp_parameter(&self, plp: &str, parameter: &str) -> Option<VarId> {
        self.names.plp(plp)?.params.get(parameter).map(|q| q.var)
    }

    /// The model value of a variable of this type that holds `units` in the
    /// network (booleans are 0 or 1; reals are in units of `1 / Scales::value`).
    pub fn model_value(&self, ty: &VarType, units: i64) -> crate::model::Value {
        use crate::model::Value;
        match ty {
            VarType::Bool => Value::Bool(units != 0),
            VarType::Int { .. } => Value::from(units),
            VarType::Real { .. } => {
                let scale = self.scales.value.max(1);
                let digits = scale.ilog10();
                Value::Num(Decimal::new(i128::from(units), digits).unwrap_or(Decimal::ZERO))
            }
        }
    }
}

impl Translation {
    fn resolve_query_name(&self, name: &str) -> Option<Resolved> {
        let names = &self.names;
        let net = &self.network;
        if let Some(v) = internal_var(name) {
            return Some(Resolved::Var(v, Kind::Int));
        }
        if let Some(r) = names.global(name) {
            return Some(r);
        }
        let location = |aut: &str, loc: &str| -> Option<Resolved> {
            let id = net.automaton_id(aut)?;
            net.automaton(id)?.location_by_name(loc)?;
            Some(Resolved::Location(format!("{aut}.{loc}")))
        };
        if let Some((head, tail)) = name.split_once('.') {
            if let Some(p) = names.plp(head) {
                if let Some(r) = outcome_test(p, tail) {
                    return Some(r);
                }
                if tail == "t" {
                    return Some(Resolved::Clock(p.clock));
                }
                if let Some(q) = p.params.get(tail) {
                    return Some(Resolved::Var(q.var, q.kind));
                }
                if let Some(r) = location(&p.aut_name, tail) {
                    return Some(r);
                }
            }
            if let Some(busy) = names.graphs.get(head)
                && tail == "done"
            {
                return Some(test(*busy, BinOp::Eq, 0));
            }
            if let Some((node, loc)) = tail.split_once('.')
                && let Some(&id) = names.node_auts.get(&(head.to_string(), node.to_string()))
            {
                return location(net.automaton(id)?.name(), loc);
            }
            if let Some(Some(id)) = names.nodes().get(head)
                && let Some(a) = net.automaton(*id)
                && let Some(r) = location(a.name(), tail)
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
        let mut out: Vec<String> = n.vars.keys().chain(n.consts.keys()).cloned().collect();
        for (p, info) in n
            .plp_index
            .iter()
            .filter_map(|(p, &i)| Some((p, n.plps.get(i)?)))
        {
            out.extend(
                info.failures
                    .outcome_names()
                    .iter()
                    .map(|s| format!("{p}.{s}")),
            );
            out.push(format!("{p}.t"));
            out.extend(info.params.keys().map(|k| format!("{p}.{k}")));
            if let Some(id) = self.network.automaton_id(&info.aut_name)
                && let Some(a) = self.network.automaton(id)
            {
                out.extend(a.location_names().map(|l| format!("{p}.{l}")));
            }
        }
        for (node, id) in n.nodes() {
            if let Some(id) = id
                && let Some(a) = self.network.automaton(*id)
            {
                out.extend(a.location_names().map(|l| format!("{node}.{l}")));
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
        // The candidates for suggestions are every name of the model: they
        // are listed only when some name is unknown.
        let candidates = if query.names().into_iter().all(known) {
            Vec::new()
        } else {
            self.query_names()
        };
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
