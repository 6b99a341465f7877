//! Building one automaton: locations, edges, and the "changed" notifications.
//!
//! Conditions that must take effect "at once when they become true"
//! (termination conditions, concurrency conditions, parallel and mutex
//! modules, resources, maintained conditions, detected conditions) are read
//! by watcher edges that listen on the broadcast channel `changed`. Every edge
//! that writes a watched variable is followed by a committed step that sends
//! `changed!`, so the watchers see the new values (UPPAAL evaluates a
//! receiver's guard before the sender's updates, hence the separate step).

use super::node_locations::NodeLocation;
use crate::hash::HashSet;

use crate::ir::{
    Automaton, Branchpoint, BranchpointId, ChannelId, Edge, Expr, Location, LocationId,
    LocationOrigin, Node, Sync, Update, VarId,
};

/// An automaton under construction.
pub(crate) struct AutomatonBuilder<'a> {
    pub aut: Automaton,
    watched: &'a HashSet<VarId>,
    changed: Option<ChannelId>,
    notify_count: usize,
}

/// One edge to add.
#[derive(Default)]
pub(crate) struct EdgeSpec {
    pub guard: Option<Expr>,
    pub sync: Option<Sync>,
    pub updates: Vec<Update>,
    pub weight: Option<u64>,
}

impl EdgeSpec {
    pub fn guard(g: Expr) -> EdgeSpec {
        EdgeSpec {
            guard: guard_opt(g),
            ..EdgeSpec::default()
        }
    }
    pub fn updates(updates: Vec<Update>) -> EdgeSpec {
        EdgeSpec {
            updates,
            ..EdgeSpec::default()
        }
    }
    pub fn sync(sync: Sync) -> EdgeSpec {
        EdgeSpec {
            sync: Some(sync),
            ..EdgeSpec::default()
        }
    }
    pub fn with_guard(mut self, g: Expr) -> EdgeSpec {
        self.guard = match self.guard.take() {
            None => guard_opt(g),
            Some(old) => guard_opt(and(old, g)),
        };
        self
    }
    pub fn with_updates(mut self, u: impl IntoIterator<Item = Update>) -> EdgeSpec {
        self.updates.extend(u);
        self
    }
    pub fn with_sync(mut self, s: Sync) -> EdgeSpec {
        self.sync = Some(s);
        self
    }
    pub fn with_weight(mut self, w: u64) -> EdgeSpec {
        self.weight = Some(w);
        self
    }
}

/// `Some(g)` unless `g` is the literal `true`.
pub(crate) fn guard_opt(g: Expr) -> Option<Expr> {
    match g {
        Expr::Bool(true) => None,
        g => Some(g),
    }
}

/// `a && b`, folding literals.
pub(crate) fn and(a: Expr, b: Expr) -> Expr {
    match (a, b) {
        (Expr::Bool(true), x) | (x, Expr::Bool(true)) => x,
        (Expr::Bool(false), _) | (_, Expr::Bool(false)) => Expr::Bool(false),
        (a, b) => a.and(b),
    }
}

/// `a || b`, folding literals.
pub(crate) fn or(a: Expr, b: Expr) -> Expr {
    match (a, b) {
        (Expr::Bool(false), x) | (x, Expr::Bool(false)) => x,
        (Expr::Bool(true), _) | (_, Expr::Bool(true)) => Expr::Bool(true),
        (a, b) => a.or(b),
    }
}

/// The negation of a condition, pushed down to comparisons (negation normal form).
pub(crate) fn not(e: Expr) -> Expr {
    use crate::ir::{BinOp, UnOp};
    match e {
        Expr::Bool(b) => Expr::Bool(!b),
        Expr::Unary(UnOp::Not, inner) => *inner,
        Expr::Binary(op, l, r) => {
            let flipped = match op {
                BinOp::And => return or(not(*l), not(*r)),
                BinOp::Or => return and(not(*l), not(*r)),
                BinOp::Lt => BinOp::Ge,
                BinOp::Le => BinOp::Gt,
                BinOp::Gt => BinOp::Le,
                BinOp::Ge => BinOp::Lt,
                BinOp::Eq => BinOp::Ne,
                BinOp::Ne => BinOp::Eq,
                other => return Expr::Unary(UnOp::Not, Box::new(Expr::Binary(other, l, r))),
            };
            Expr::Binary(flipped, l, r)
        }
        other => Expr::Unary(UnOp::Not, Box::new(other)),
    }
}

/// The conjunction of all.
pub(crate) fn all(parts: impl IntoIterator<Item = Expr>) -> Expr {
    parts.into_iter().fold(Expr::Bool(true), and)
}

/// The disjunction of all.
pub(crate) fn any(parts: impl IntoIterator<Item = Expr>) -> Expr {
    parts.into_iter().fold(Expr::Bool(false), or)
}

impl<'a> AutomatonBuilder<'a> {
    pub fn new(
        aut: Automaton,
        watched: &'a HashSet<VarId>,
        changed: Option<ChannelId>,
    ) -> AutomatonBuilder<'a> {
        AutomatonBuilder {
            aut,
            watched,
            changed,
            notify_count: 0,
        }
    }

    /// Adds a location with a role.
    pub fn loc(&mut self, location: Location, role: &'static str) -> LocationId {
        self.aut
            .add_location(location.with_origin(LocationOrigin::role(role)))
    }

    /// Adds a location with a role naming a model element.
    pub fn loc_for(&mut self, location: Location, role: &'static str, element: &str) -> LocationId {
        self.aut
            .add_location(location.with_origin(LocationOrigin::role(role).with_element(element)))
    }

    /// Adds a branchpoint.
    pub fn branchpoint(&mut self, role: &'static str) -> BranchpointId {
        self.aut
            .add_branchpoint(Branchpoint::new().with_origin(LocationOrigin::role(role)))
    }

    fn writes_watched(&self, updates: &[Update]) -> bool {
        updates.iter().any(|u| match u {
            Update::Assign { target, .. } => self.watched.contains(&target.var()),
            Update::Reset { .. } => false,
        })
    }

    /// Adds an edge; when its updates write a watched variable, the edge
    /// leads to a committed step that broadcasts `changed!` on the way to
    /// `to`.
    pub fn edge(&mut self, from: impl Into<Node>, to: impl Into<Node>, spec: EdgeSpec) {
        let from = from.into();
        let to = to.into();
        match self.changed.filter(|_| self.writes_watched(&spec.updates)) {
            None => self.raw_edge(from, to, spec),
            Some(changed) => {
                let name = NodeLocation::Notify(self.notify_count).name();
                self.notify_count += 1;
                let mid = self.aut.add_location(
                    Location::committed(name).with_origin(LocationOrigin::role("notify")),
                );
                self.raw_edge(from, mid.into(), spec);
                self.raw_edge(mid.into(), to, EdgeSpec::sync(Sync::send(changed)));
            }
        }
    }

    fn raw_edge(&mut self, from: Node, to: Node, spec: EdgeSpec) {
        let mut e = Edge::new(from, to);
        e.guard = spec.guard;
        e.sync = spec.sync;
        e.updates = spec.updates;
        e.weight = spec.weight;
        self.aut.add_edge(e);
    }

    /// The `changed` channel, if any condition is watched.
    pub fn changed(&self) -> Option<ChannelId> {
        self.changed
    }

    /// Finishes the automaton.
    /// The automaton, its tables trimmed to size (here, where automata are
    /// built in parallel, rather than when they are added to the network).
    pub fn finish(mut self) -> Automaton {
        self.aut.shrink_to_fit();
        self.aut
    }
}
