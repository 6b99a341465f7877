//! Helpers shared by the translation tests: a readable view of automata.
#![allow(dead_code)]

use plp_core::ir::{Automaton, Edge, LocationKind, Network, Node, updates_to_uppaal};
use plp_core::prelude::*;
use plp_core::translate::{TranslateOptions, Translation, translate, translate_with};

/// Checks that two translations built the same network, declarations
/// included (compared as JSON and as UPPAAL text).
pub fn assert_same_network(a: &Translation, b: &Translation) {
    let json = |t: &Translation| serde_json::to_string(&t.network).expect("serialise");
    assert_eq!(json(a), json(b));
    assert_eq!(
        a.network.declarations_to_string(),
        b.network.declarations_to_string()
    );
}

/// Translates under a one-thread and a four-thread pool, and once more
/// given by value (its PLPs freed on the way); checks that the networks and
/// warnings are the same, and gives the four-thread translation.
pub fn same_every_way(system: &System) -> Translation {
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .expect("a pool")
    };
    let a = pool(1).install(|| translate(system)).expect("translates");
    let b = pool(4).install(|| translate(system)).expect("translates");
    assert_same_network(&a, &b);
    let c = translate_with(system.clone(), &TranslateOptions::default())
        .expect("translates when given by value");
    assert_same_network(&b, &c);
    assert_eq!(b.warnings.to_string(), c.warnings.to_string());
    assert_eq!(b.scales, c.scales);
    b
}

/// Builds and translates a system, panicking with the diagnostics on failure,
/// and checks that the network validates.
pub fn tr(b: SystemBuilder) -> Translation {
    tr_with(b, &TranslateOptions::default())
}

pub fn tr_with(b: SystemBuilder, options: &TranslateOptions) -> Translation {
    let system = b.build().unwrap_or_else(|e| panic!("build: {e}"));
    let t = translate_with(&system, options).unwrap_or_else(|e| panic!("translate: {e}"));
    let problems = t.network.validate();
    assert!(!problems.has_errors(), "invalid network: {problems}");
    t
}

/// The translation's errors.
pub fn tr_err(b: SystemBuilder) -> Diagnostics {
    let system = b.build().unwrap_or_else(|e| panic!("build: {e}"));
    match translate(&system) {
        Ok(_) => panic!("translation should fail"),
        Err(d) => d,
    }
}

pub fn aut<'n>(net: &'n Network, name: &str) -> &'n Automaton {
    let id = net
        .automaton_id(name)
        .unwrap_or_else(|| panic!("no automaton `{name}`"));
    net.automaton(id).expect("automaton")
}

/// A node's name: the location's, or `_bp<i>` for a branchpoint.
pub fn node(a: &Automaton, n: Node) -> String {
    a.node_name(n)
}

/// One edge, as text: `src -> tgt [guard] sync {updates} w=k`.
pub fn edge_text(net: &Network, a: &Automaton, e: &Edge) -> String {
    let mut s = format!("{} -> {}", node(a, e.source), node(a, e.target));
    if let Some(g) = &e.guard {
        s += &format!(" [{}]", g.to_uppaal(net));
    }
    if let Some(y) = &e.sync {
        s += &format!(" {}", y.to_uppaal(net));
    }
    if !e.updates.is_empty() {
        s += &format!(" {{{}}}", updates_to_uppaal(&e.updates, net));
    }
    if let Some(w) = e.weight {
        s += &format!(" w={w}");
    }
    s
}

/// Every edge of an automaton as text, in order.
pub fn edges(net: &Network, name: &str) -> Vec<String> {
    let a = aut(net, name);
    a.edges().iter().map(|e| edge_text(net, a, e)).collect()
}

/// Every location as `name:kind[:inv][:rate]`.
pub fn locations(net: &Network, name: &str) -> Vec<String> {
    let a = aut(net, name);
    a.locations()
        .iter()
        .map(|l| {
            let k = match l.kind {
                LocationKind::Normal => "N",
                LocationKind::Urgent => "U",
                LocationKind::Committed => "C",
            };
            let mut s = format!("{}:{k}", l.name());
            if let Some(i) = &l.invariant {
                s += &format!(":{}", i.to_uppaal(net));
            }
            if let Some(r) = l.rate {
                s += &format!(":rate={r}");
            }
            s
        })
        .collect()
}

/// A full dump, for failure messages and exploration.
pub fn dump(net: &Network, name: &str) -> String {
    let mut s = format!("automaton {name}\n");
    for l in locations(net, name) {
        s += &format!("  loc {l}\n");
    }
    for e in edges(net, name) {
        s += &format!("  {e}\n");
    }
    s
}

/// Edges from `src` to `tgt` (node names as in [`node`]).
pub fn edges_between<'n>(net: &'n Network, name: &str, src: &str, tgt: &str) -> Vec<&'n Edge> {
    let a = aut(net, name);
    a.edges()
        .iter()
        .filter(|e| node(a, e.source) == src && node(a, e.target) == tgt)
        .collect()
}

/// The one edge from `src` to `tgt`, as text.
pub fn the_edge(net: &Network, name: &str, src: &str, tgt: &str) -> String {
    let a = aut(net, name);
    let es = edges_between(net, name, src, tgt);
    assert_eq!(
        es.len(),
        1,
        "expected one edge {src} -> {tgt}\n{}",
        dump(net, name)
    );
    edge_text(net, a, es[0])
}

/// Texts of all edges leaving `src`.
pub fn edges_from(net: &Network, name: &str, src: &str) -> Vec<String> {
    let a = aut(net, name);
    a.edges()
        .iter()
        .filter(|e| node(a, e.source) == src)
        .map(|e| edge_text(net, a, e))
        .collect()
}

/// The edges leaving the branchpoint that `src` leads to (the single
/// edge `src -> _bp<i>`), as text.
pub fn branch_of(net: &Network, name: &str, src: &str) -> Vec<String> {
    let a = aut(net, name);
    let bps: Vec<Node> = a
        .edges()
        .iter()
        .filter(|e| node(a, e.source) == src && matches!(e.target, Node::Branchpoint(_)))
        .map(|e| e.target)
        .collect();
    assert_eq!(
        bps.len(),
        1,
        "one branchpoint after {src}\n{}",
        dump(net, name)
    );
    a.edges()
        .iter()
        .filter(|e| e.source == bps[0])
        .map(|e| edge_text(net, a, e))
        .collect()
}

/// A location's kind, invariant and rate as in [`locations`].
pub fn loc(net: &Network, name: &str, l: &str) -> String {
    locations(net, name)
        .into_iter()
        .find(|s| s.split(':').next() == Some(l))
        .unwrap_or_else(|| panic!("no location `{l}`\n{}", dump(net, name)))
}

pub fn has_loc(net: &Network, name: &str, l: &str) -> bool {
    aut(net, name).location_by_name(l).is_some()
}

/// The declaration line of a global, from `declarations_to_string`.
pub fn decl(net: &Network, needle: &str) -> String {
    net.declarations_to_string()
        .lines()
        .find(|l| {
            l.trim_end_matches(';')
                .split([' ', '='])
                .any(|w| w == needle)
        })
        .unwrap_or_else(|| {
            panic!(
                "no declaration of `{needle}`\n{}",
                net.declarations_to_string()
            )
        })
        .to_string()
}

/// A one-launcher graph running `plp`.
pub fn run_graph(plp: &str) -> ControlGraphBuilder {
    ControlGraph::builder("g").launcher("l", |l| l.run(plp.to_string()))
}

/// A scripted, untimed run of a network: the test chooses each step, the
/// helper applies UPPAAL's broadcast semantics (receivers' guards are read
/// before any update; the sender's updates run first, then the receivers' in
/// automaton order) and the committed-location priority. Clock constraints in
/// guards are ignored (the script decides when time has passed).
pub struct Run<'n> {
    pub net: &'n Network,
    layout: plp_core::ir::eval::Layout,
    pub store: plp_core::ir::eval::Store,
    clocks: Vec<f64>,
    pub at: Vec<Node>,
}

impl<'n> Run<'n> {
    pub fn new(net: &'n Network) -> Run<'n> {
        let layout = plp_core::ir::eval::Layout::new(net);
        let store = layout.initial_store(net);
        let at = net
            .automata()
            .iter()
            .map(|a| Node::Location(a.initial().expect("initial")))
            .collect();
        Run {
            net,
            layout,
            store,
            clocks: vec![0.0; net.clocks().len()],
            at,
        }
    }

    fn index(&self, name: &str) -> usize {
        self.net.automaton_id(name).expect("automaton").index()
    }

    fn holds(&self, guard: &Option<plp_core::ir::Expr>) -> bool {
        use plp_core::ir::eval::{NoRandom, eval};
        let Some(g) = guard else { return true };
        let parts = plp_core::ir::split_guard(g, self.net).expect("guard");
        match parts.data {
            None => true,
            Some(d) => {
                let env = self.layout.env(&self.store.ints, &self.store.doubles);
                eval(&d, &env, &mut NoRandom).expect("eval").as_bool()
            }
        }
    }

    fn apply(&mut self, e: &Edge) {
        use plp_core::ir::eval::{NoRandom, apply_updates};
        apply_updates(
            &e.updates,
            &self.layout,
            &mut self.store.ints,
            &mut self.store.doubles,
            &mut self.clocks,
            &mut NoRandom,
        )
        .expect("updates");
    }

    fn committed(&self, i: usize) -> bool {
        let a = &self.net.automata()[i];
        match self.at[i] {
            Node::Location(l) => a.location(l).expect("loc").kind == LocationKind::Committed,
            Node::Branchpoint(_) => true,
        }
    }

    /// The location (name) an automaton is in.
    pub fn loc(&self, name: &str) -> String {
        let i = self.index(name);
        self.net.automata()[i].node_name(self.at[i])
    }

    /// The value of a variable.
    pub fn var(&self, name: &str) -> i64 {
        let v = self.net.var(name).expect("var");
        let env = self.layout.env(&self.store.ints, &self.store.doubles);
        plp_core::ir::eval::eval(
            &plp_core::ir::Expr::var(v),
            &env,
            &mut plp_core::ir::eval::NoRandom,
        )
        .expect("eval")
        .as_int()
        .expect("int")
    }

    /// Takes the enabled edge of `name` to `target` (through a branchpoint
    /// if needed: then the branch to `target` is chosen).
    pub fn step(&mut self, name: &str, target: &str) -> &mut Self {
        let i = self.index(name);
        let a = &self.net.automata()[i];
        if !self.committed(i) && (0..self.at.len()).any(|j| self.committed(j)) {
            panic!("{name} cannot move while another automaton is committed");
        }
        let from = self.at[i];
        let direct: Vec<&Edge> = a
            .edges()
            .iter()
            .filter(|e| e.source == from && self.holds(&e.guard))
            .filter(|e| {
                e.sync
                    .as_ref()
                    .is_none_or(|s| s.dir == plp_core::ir::SyncDir::Send)
            })
            .collect();
        let mut path: Vec<&Edge> = direct
            .iter()
            .filter(|e| a.node_name(e.target) == target)
            .take(1)
            .copied()
            .collect();
        if path.is_empty() {
            for e in &direct {
                if let Node::Branchpoint(_) = e.target
                    && let Some(b) = a
                        .edges()
                        .iter()
                        .find(|b| b.source == e.target && a.node_name(b.target) == target)
                {
                    path = vec![*e, b];
                    break;
                }
            }
        }
        assert!(
            !path.is_empty(),
            "{name}: no enabled edge from {} to {target}\n{}",
            a.node_name(from),
            dump(self.net, name)
        );
        for e in path {
            self.fire(i, e);
        }
        self
    }

    /// Lets every automaton in a committed location or a branchpoint move
    /// along its only enabled edge, until none is committed; then, if runs
    /// wait to be judged (an urgent location with a `settle!` edge), fires
    /// the first one's enabled `settle!` edge (every other waiting run
    /// receives it) and goes on, until the instant has settled.
    pub fn settle(&mut self) -> &mut Self {
        for _ in 0..1000 {
            let Some(i) = (0..self.at.len()).find(|&j| self.committed(j)) else {
                if self.judge() {
                    continue;
                }
                return self;
            };
            let a = &self.net.automata()[i];
            let from = self.at[i];
            let enabled: Vec<&Edge> = a
                .edges()
                .iter()
                .filter(|e| e.source == from && self.holds(&e.guard))
                .filter(|e| {
                    e.sync
                        .as_ref()
                        .is_none_or(|s| s.dir == plp_core::ir::SyncDir::Send)
                })
                .collect();
            assert_eq!(
                enabled.len(),
                1,
                "settle: {} at {} has {} enabled edges",
                a.name(),
                a.node_name(from),
                enabled.len()
            );
            self.fire(i, enabled[0]);
        }
        panic!("settle did not terminate");
    }

    /// Fires the `settle!` edge of the first automaton waiting to be judged
    /// (exactly one of its `settle!` edges is enabled); false if none waits.
    pub fn judge(&mut self) -> bool {
        let Some(settle) = self.net.channel("settle") else {
            return false;
        };
        for i in 0..self.at.len() {
            let a = &self.net.automata()[i];
            let from = self.at[i];
            let enabled: Vec<&Edge> = a
                .edges()
                .iter()
                .filter(|e| {
                    e.source == from
                        && e.sync.as_ref().is_some_and(|s| {
                            s.channel == settle && s.dir == plp_core::ir::SyncDir::Send
                        })
                        && self.holds(&e.guard)
                })
                .collect();
            if enabled.is_empty() {
                continue;
            }
            assert_eq!(
                enabled.len(),
                1,
                "judge: {} at {} has {} enabled settle! edges",
                a.name(),
                a.node_name(from),
                enabled.len()
            );
            self.fire(i, enabled[0]);
            return true;
        }
        false
    }

    /// Moves one automaton along its only enabled edge while it is committed.
    pub fn advance(&mut self, name: &str) -> &mut Self {
        let i = self.index(name);
        while self.committed(i) {
            let a = &self.net.automata()[i];
            let from = self.at[i];
            let enabled: Vec<&Edge> = a
                .edges()
                .iter()
                .filter(|e| e.source == from && self.holds(&e.guard))
                .filter(|e| {
                    e.sync
                        .as_ref()
                        .is_none_or(|s| s.dir == plp_core::ir::SyncDir::Send)
                })
                .collect();
            assert_eq!(enabled.len(), 1, "advance: {name} at {}", a.node_name(from));
            self.fire(i, enabled[0]);
        }
        self
    }

    fn fire(&mut self, i: usize, e: &'n Edge) {
        let mut receivers: Vec<(usize, &'n Edge)> = Vec::new();
        if let Some(s) = &e.sync {
            for (j, b) in self.net.automata().iter().enumerate() {
                if j == i {
                    continue;
                }
                if let Some(r) = b.edges().iter().find(|r| {
                    r.source == self.at[j]
                        && r.sync.as_ref().is_some_and(|rs| {
                            rs.channel == s.channel && rs.dir == plp_core::ir::SyncDir::Recv
                        })
                        && self.holds(&r.guard)
                }) {
                    receivers.push((j, r));
                }
            }
        }
        self.apply(e);
        self.at[i] = e.target;
        for (j, r) in receivers {
            self.apply(r);
            self.at[j] = r.target;
        }
    }
}

/// Every edge that writes a variable read by a `changed?` watcher leads to a
/// committed `notify_<k>` location whose only edge broadcasts `changed!`.
/// Returns how many such edges there are.
pub fn assert_notifies(net: &Network) -> usize {
    use plp_core::ir::{Expr, SyncDir, Update};
    let Some(changed) = net.channel("changed") else {
        return 0;
    };
    let mut watched = std::collections::HashSet::new();
    for a in net.automata() {
        for e in a.edges() {
            if e.sync
                .as_ref()
                .is_some_and(|s| s.channel == changed && s.dir == SyncDir::Recv)
                && let Some(g) = &e.guard
            {
                g.any_node(&mut |n| {
                    if let Expr::Var(v) = n {
                        watched.insert(*v);
                    }
                    false
                });
            }
        }
    }
    let mut count = 0;
    for a in net.automata() {
        for e in a.edges() {
            let writes = e.updates.iter().any(|u| match u {
                Update::Assign { target, .. } => watched.contains(&target.var()),
                Update::Reset { .. } => false,
            });
            if !writes {
                continue;
            }
            count += 1;
            let Node::Location(l) = e.target else {
                panic!(
                    "{}: {} writes a watched variable into a branchpoint",
                    a.name(),
                    edge_text(net, a, e)
                );
            };
            let target = a.location(l).expect("location");
            assert!(
                target.name().starts_with("notify_") && target.kind == LocationKind::Committed,
                "{}: {} is not followed by a notification",
                a.name(),
                edge_text(net, a, e)
            );
            let out: Vec<&Edge> = a.edges().iter().filter(|x| x.source == e.target).collect();
            assert_eq!(out.len(), 1, "{}: {} has one edge", a.name(), target.name());
            assert_eq!(
                out[0].sync.as_ref().map(|s| s.to_uppaal(net)),
                Some("changed!".to_string())
            );
            assert!(out[0].guard.is_none() && out[0].updates.is_empty());
        }
    }
    count
}
