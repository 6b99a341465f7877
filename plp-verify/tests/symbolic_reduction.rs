//! The partial-order reduction of committed steps preserves the verdicts of
//! `E<>` and `A[]`: every query is answered with and without it, in both
//! search orders, on the benchmark families, the door examples and many
//! generated networks full of committed locations, shared variables,
//! broadcasts, counters and clocks. Witnesses found with the reduction must
//! replay step by step.

use plp_core::ir::*;
use plp_core::reference::{benchmarks, door_and_key, door_crossing};
use plp_core::translate::{RuntimeEncoding, TranslateOptions, translate, translate_with};
use plp_verify::symbolic::{Order, SymbolicChecker, SymbolicResult};

fn run(net: &Network, q: &str, order: Order, reduction: bool) -> SymbolicResult {
    SymbolicChecker::new(net)
        .order(order)
        .reduction(reduction)
        .check_str(q)
        .unwrap_or_else(|d| panic!("{q}: {d}"))
}

/// Checks one query four ways; returns the states stored (reduced, full) by BFS.
fn agree(net: &Network, q: &str) -> (u64, u64) {
    let full = run(net, q, Order::Bfs, false);
    let full_dfs = run(net, q, Order::Dfs, false);
    assert_eq!(
        full.satisfied, full_dfs.satisfied,
        "{q}: BFS and DFS disagree"
    );
    assert!(!full.reduction);
    let mut stored = 0;
    for order in [Order::Bfs, Order::Dfs] {
        let red = run(net, q, order, true);
        assert_eq!(
            red.satisfied, full.satisfied,
            "{q} [{order:?}]: the reduction changed the verdict\nwith: {red}\nwithout: {full}"
        );
        if order == Order::Bfs {
            stored = red.states_stored;
        }
        if let Some(t) = &red.trace {
            // Witnesses of E<> (and counterexamples of A[]) replay exactly.
            let target = match q.strip_prefix("E<> ") {
                Some(p) => p.to_owned(),
                None => format!("!({})", q.trim_start_matches("A[] ")),
            };
            if !target.contains("deadlock") {
                assert!(
                    SymbolicChecker::new(net)
                        .replay(t, &target)
                        .unwrap_or_else(|d| panic!("{q}: {d}")),
                    "{q} [{order:?}]: the trace does not reach the target"
                );
            }
        }
    }
    (stored, full.states_stored)
}

/// `E<> A.l` for every location of the given automata (all when `None`).
fn location_queries(net: &Network, only: Option<&[&str]>) -> Vec<String> {
    let mut out = Vec::new();
    for a in net.automata() {
        if only.is_some_and(|o| !o.iter().any(|n| a.name().starts_with(n))) {
            continue;
        }
        for l in a.locations() {
            out.push(format!("E<> {}.{}", a.name(), l.name()));
        }
    }
    out
}

#[test]
fn tree_verdicts_agree() {
    for h in 1..=2 {
        let t = translate(benchmarks::tree(h).expect("builds")).expect("translates");
        let mut qs = location_queries(&t.network, None);
        qs.extend(
            [
                "E<> direction == 1",
                "E<> collision_alert",
                "A[] tree_busy <= 4",
                "E<> tree_busy == 0",
                "E<> deadlock",
                "A[] !deadlock",
                "E<> deadlock && direction == 0",
            ]
            .map(str::to_owned),
        );
        for q in &qs {
            agree(&t.network, q);
        }
    }
    // H = 3, 4: the last leaf, the path to it and the variables.
    for h in 3..=4 {
        let t = translate(benchmarks::tree(h).expect("builds")).expect("translates");
        let last = benchmarks::tree_last_achieve_false(h);
        let mut qs = vec![
            format!("E<> {last}.main_done"),
            format!("E<> {last}.trap_concurrent_0"),
            format!("A[] !{last}.trap_concurrent_0"),
            "E<> direction == 1".to_owned(),
            "A[] direction == 0".to_owned(),
            "E<> tree_busy == 0".to_owned(),
            "A[] !deadlock".to_owned(),
        ];
        qs.extend(location_queries(
            &t.network,
            Some(&["node_probability_0000000"]),
        ));
        for q in &qs {
            agree(&t.network, q);
        }
    }
}

#[test]
fn tree_reduction_is_large_and_linear() {
    let mut per_leaf = Vec::new();
    let mut ratios: Vec<f64> = Vec::new();
    for h in 2..=6 {
        let t = translate(benchmarks::tree(h).expect("builds")).expect("translates");
        let q = format!("E<> {}.main_done", benchmarks::tree_last_achieve_false(h));
        let (red, full) = agree(&t.network, &q);
        println!("H={h}: {red} states with the reduction, {full} without");
        assert!(red * 3 < full, "H={h}: {red} vs {full}");
        let ratio = full as f64 / red as f64;
        // Without it the states grow like 4^H, with it like 2^H: the gain
        // grows by a factor near 2 with each level.
        if let Some(&before) = ratios.last() {
            assert!(
                ratio > 1.5 * before,
                "H={h}: gain {ratio:.2} after {before:.2}"
            );
        }
        ratios.push(ratio);
        per_leaf.push(red as f64 / f64::from(1u32 << h));
    }
    assert!(ratios[4] > 30.0, "{ratios:?}");
    // Linear in the number of leaves: the states per leaf stay put.
    let (lo, hi) = per_leaf
        .iter()
        .fold((f64::MAX, 0f64), |(l, h), &x| (l.min(x), h.max(x)));
    assert!(hi < 1.3 * lo, "{per_leaf:?}");
}

#[test]
fn sequence_verdicts_agree() {
    for n in 1..=4 {
        let t = translate(benchmarks::sequence(n).expect("builds")).expect("translates");
        let mut qs = location_queries(&t.network, None);
        qs.extend(
            [
                "E<> moved",
                "E<> collision_alert",
                "A[] !deadlock",
                "E<> deadlock",
                "A[] sequence_busy <= 1",
            ]
            .map(str::to_owned),
        );
        for q in &qs {
            agree(&t.network, q);
        }
    }
}

#[test]
fn door_verdicts_agree() {
    let opts = TranslateOptions {
        runtime: RuntimeEncoding::Discretised { windows: 2 },
        ..TranslateOptions::default()
    };
    for sys in [
        door_crossing().expect("builds"),
        door_and_key().expect("builds"),
    ] {
        let t = translate_with(&sys, &opts).expect("translates");
        let mut qs = location_queries(&t.network, None);
        qs.push("A[] !deadlock".to_owned());
        qs.push("E<> deadlock".to_owned());
        for q in &qs {
            agree(&t.network, q);
        }
    }
}

/// Goals with a negative `deadlock` and liveness queries are explored in full.
#[test]
fn reduction_switched_off_where_it_does_not_apply() {
    let t = translate(benchmarks::tree(2).expect("builds")).expect("translates");
    let net = &t.network;
    let r = run(net, "E<> !deadlock && direction == 1", Order::Bfs, true);
    assert!(!r.reduction && r.states_reduced == 0, "{r}");
    assert!(r.notes.iter().any(|n| n.contains("reduction off")), "{r}");
    let r = run(net, "A[] deadlock || direction == 0", Order::Bfs, true);
    assert!(!r.reduction, "{r}");
    for q in [
        "A<> tree_busy == 0",
        "E[] direction == 0",
        "tree_busy > 0 --> tree_busy == 0",
    ] {
        let r = run(net, q, Order::Bfs, true);
        assert!(!r.reduction && r.states_reduced == 0, "{q}: {r}");
    }
    let r = run(net, "E<> direction == 1", Order::Bfs, true);
    assert!(r.reduction && r.states_reduced > 0, "{r}");
}

// ── generated networks ─────────────────────────────────────────────────

/// SplitMix64: a small reproducible generator.
struct Gen(u64);

impl Gen {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n.max(1)
    }
    fn chance(&mut self, percent: u64) -> bool {
        self.below(100) < percent
    }
}

/// A random network: 2–4 automata of 2–5 locations (many committed), two
/// shared ints in 0..=2, one local int per automaton, a safe counter `busy`
/// (+1 entering, −1 leaving the automaton's "busy" locations), two broadcast
/// channels, one clock per automaton.
fn random_network(g: &mut Gen) -> Network {
    let mut net = Network::new();
    let n_aut = 2 + g.below(3) as usize;
    let vars = [net.add_int("v0", 0, 2, 0), net.add_int("v1", 0, 2, 0)];
    let busy = net.add_int("busy", 0, n_aut as i64, 0);
    let chans = [net.add_channel("c0"), net.add_channel("c1")];
    for ai in 0..n_aut {
        let id = net.add_automaton(format!("P{ai}"), Origin::Other(String::new()));
        let x = net.add_clock_owned(format!("x{ai}"), id);
        let w = net.add_int(format!("w{ai}"), 0, 2, 0);
        // Mostly the automaton's own variable, sometimes a shared one.
        let pick = |g: &mut Gen| {
            if g.chance(40) {
                vars[g.below(2) as usize]
            } else {
                w
            }
        };
        let n_loc = 2 + g.below(4) as usize;
        let mut kinds = Vec::new();
        let mut busy_loc = Vec::new();
        for li in 0..n_loc {
            let k = match g.below(10) {
                _ if li == 0 && g.chance(75) => LocationKind::Committed,
                0..=5 => LocationKind::Committed,
                6 => LocationKind::Urgent,
                _ => LocationKind::Normal,
            };
            kinds.push(k);
            busy_loc.push(li > 0 && g.chance(40));
        }
        let a = net.automaton_mut(id).expect("added");
        let mut locs = Vec::new();
        for (li, &k) in kinds.iter().enumerate() {
            let mut l = Location::new(format!("l{li}"), k);
            if k == LocationKind::Normal {
                l = l.with_rate(Rate::new(1, 1));
                if g.chance(40) {
                    l = l.with_invariant(Expr::clock(x).le(Expr::int(1 + g.below(3) as i64)));
                }
            }
            locs.push(a.add_location(l));
        }
        a.set_initial(locs[0]);
        for li in 0..n_loc {
            for _ in 0..1 + g.below(3) {
                let tj = g.below(n_loc as u64) as usize;
                let mut e = Edge::new(locs[li], locs[tj]);
                let mut guard: Vec<Expr> = Vec::new();
                if g.chance(40) {
                    let v = pick(g);
                    let k = g.below(3) as i64;
                    guard.push(if g.chance(50) {
                        Expr::var(v).equals(Expr::int(k))
                    } else {
                        Expr::var(v).lt(Expr::int(k + 1))
                    });
                }
                let sync = match g.below(10) {
                    0..=2 => Some(Sync::send(chans[g.below(2) as usize])),
                    3..=4 => Some(Sync::recv(chans[g.below(2) as usize])),
                    _ => None,
                };
                let recv = matches!(&sync, Some(s) if s.dir == SyncDir::Recv);
                if !recv && g.chance(30) {
                    let c = g.below(3) as i64;
                    guard.push(if g.chance(50) {
                        Expr::clock(x).ge(Expr::int(c))
                    } else {
                        Expr::clock(x).le(Expr::int(c + 1))
                    });
                }
                if !guard.is_empty() {
                    e = e.with_guard(Expr::all(guard));
                }
                if let Some(s) = sync {
                    e = e.with_sync(s);
                }
                if g.chance(50) {
                    let v = pick(g);
                    e = e.with_update(Update::assign(v, Expr::int(g.below(3) as i64)));
                }
                if g.chance(10) {
                    // w = v0: a read of a shared variable
                    e = e.with_update(Update::assign(w, Expr::var(vars[0])));
                }
                let d = i64::from(busy_loc[tj]) - i64::from(busy_loc[li]);
                if d != 0 {
                    let op = if d > 0 { BinOp::Add } else { BinOp::Sub };
                    e = e.with_update(Update::assign(
                        busy,
                        Expr::binary(op, Expr::var(busy), Expr::int(1)),
                    ));
                }
                if g.chance(40) {
                    e = e.with_update(Update::reset(x));
                }
                a.add_edge(e);
            }
        }
    }
    net
}

#[test]
fn generated_networks_agree() {
    let mut g = Gen(7);
    let (mut checked, mut reduced_cases) = (0, 0);
    for case in 0..600 {
        let net = random_network(&mut g);
        let v = net.validate();
        if v.has_errors() {
            continue;
        }
        checked += 1;
        let mut qs = location_queries(&net, None);
        for v in ["v0", "v1", "w0", "w1"] {
            for k in 0..=2 {
                qs.push(format!("E<> {v} == {k}"));
            }
        }
        for i in 0..=2 {
            for j in 0..=2 {
                qs.push(format!("E<> v0 == {i} && v1 == {j}"));
                qs.push(format!("E<> w0 == {i} && v0 == {j}"));
            }
        }
        qs.extend(
            [
                "E<> busy == 2",
                "A[] busy <= 1",
                "E<> deadlock",
                "A[] !deadlock",
                "E<> deadlock && v0 == 1",
                "E<> P0.l1 && x0 > 2",
                "E<> P1.l0 && x1 < 1 && v1 == 2",
            ]
            .map(str::to_owned),
        );
        let mut any = false;
        for q in &qs {
            let full = run(&net, q, Order::Bfs, false);
            for order in [Order::Bfs, Order::Dfs] {
                let red = run(&net, q, order, true);
                assert_eq!(
                    red.satisfied, full.satisfied,
                    "case {case}, {q} [{order:?}]\nwith: {red}\nwithout: {full}\n{net:#?}"
                );
                any |= red.states_reduced > 0;
                if let (Some(t), Some(p)) = (&red.trace, q.strip_prefix("E<> "))
                    && !p.contains("deadlock")
                {
                    assert!(
                        SymbolicChecker::new(&net).replay(t, p).expect("replays"),
                        "case {case}, {q}: the witness does not reach the target"
                    );
                }
            }
        }
        reduced_cases += usize::from(any);
    }
    println!("{checked} valid networks, {reduced_cases} with reduced states");
    assert!(
        checked >= 300,
        "only {checked} generated networks are valid"
    );
    assert!(reduced_cases >= checked / 4, "{reduced_cases} of {checked}");
}

// ── hand-made networks: each needs one condition of the reduction ─────

/// Builds automata from `(name, [(location, kind)], [(from, to, guard, sync, updates)])`.
struct Net {
    net: Network,
    ints: Vec<(String, VarId)>,
    chans: Vec<(String, ChannelId)>,
}

impl Net {
    fn new(ints: &[(&str, i64, i64, i64)], chans: &[&str]) -> Net {
        let mut net = Network::new();
        let ints = ints
            .iter()
            .map(|&(n, lo, hi, init)| (n.to_owned(), net.add_int(n, lo, hi, init)))
            .collect();
        let chans = chans
            .iter()
            .map(|&n| (n.to_owned(), net.add_channel(n)))
            .collect();
        Net { net, ints, chans }
    }

    fn var(&self, n: &str) -> VarId {
        self.ints.iter().find(|x| x.0 == n).expect("declared").1
    }

    fn chan(&self, n: &str) -> ChannelId {
        self.chans.iter().find(|x| x.0 == n).expect("declared").1
    }

    /// Locations `"name:c"` (committed), `"name:u"` (urgent) or `"name"`
    /// (normal, rate 1); edges `"from -> to"` with an optional guard
    /// `[v == k]`, sync `c!` / `c?` and updates `v = k` / `v += k`.
    fn automaton(&mut self, name: &str, locs: &[&str], edges: &[(&str, &str, &str, &str)]) {
        let id = self.net.add_automaton(name, Origin::Other(String::new()));
        let mut ids = Vec::new();
        let mut names = Vec::new();
        for l in locs {
            let (n, k) = match l.split_once(':') {
                Some((n, "c")) => (n, LocationKind::Committed),
                Some((n, _)) => (n, LocationKind::Urgent),
                None => (*l, LocationKind::Normal),
            };
            let mut loc = Location::new(n.to_string(), k);
            if k == LocationKind::Normal {
                loc = loc.with_rate(Rate::new(1, 1));
            }
            names.push(n.to_owned());
            ids.push(loc);
        }
        let mut edges_built = Vec::new();
        for &(from, to, guard, rest) in edges {
            let f = names.iter().position(|x| x == from).expect("location");
            let t = names.iter().position(|x| x == to).expect("location");
            let mut g = None;
            if !guard.is_empty() {
                let (v, k) = guard.split_once("==").expect("v == k");
                g = Some(
                    Expr::var(self.var(v.trim())).equals(Expr::int(k.trim().parse().expect("int"))),
                );
            }
            let mut sync = None;
            let mut ups = Vec::new();
            for part in rest.split(',').map(str::trim).filter(|p| !p.is_empty()) {
                if let Some(c) = part.strip_suffix('!') {
                    sync = Some(Sync::send(self.chan(c)));
                } else if let Some(c) = part.strip_suffix('?') {
                    sync = Some(Sync::recv(self.chan(c)));
                } else if let Some((v, k)) = part.split_once("+=") {
                    let v = self.var(v.trim());
                    let k: i64 = k.trim().parse().expect("int");
                    let (op, k) = if k < 0 {
                        (BinOp::Sub, -k)
                    } else {
                        (BinOp::Add, k)
                    };
                    ups.push(Update::assign(
                        v,
                        Expr::binary(op, Expr::var(v), Expr::int(k)),
                    ));
                } else if let Some((v, k)) = part.split_once('=') {
                    ups.push(Update::assign(
                        self.var(v.trim()),
                        Expr::int(k.trim().parse().expect("int")),
                    ));
                }
            }
            edges_built.push((f, t, g, sync, ups));
        }
        let a = self.net.automaton_mut(id).expect("added");
        let lids: Vec<LocationId> = ids.into_iter().map(|l| a.add_location(l)).collect();
        a.set_initial(lids[0]);
        for (f, t, g, sync, ups) in edges_built {
            let mut e = Edge::new(lids[f], lids[t]);
            if let Some(g) = g {
                e = e.with_guard(g);
            }
            if let Some(s) = sync {
                e = e.with_sync(s);
            }
            for u in ups {
                e = e.with_update(u);
            }
            a.add_edge(e);
        }
    }

    fn done(self) -> Network {
        let v = self.net.validate();
        assert!(!v.has_errors(), "{v}");
        self.net
    }
}

/// The verdict with and without reduction (both orders); they must agree.
fn both(net: &Network, q: &str) -> Option<bool> {
    let full = run(net, q, Order::Bfs, false).satisfied;
    for order in [Order::Bfs, Order::Dfs] {
        assert_eq!(
            run(net, q, Order::Dfs, false).satisfied,
            full,
            "{q}: BFS and DFS disagree"
        );
        assert_eq!(
            run(net, q, order, true).satisfied,
            full,
            "{q} [{order:?}]: the reduction changed the verdict"
        );
    }
    full
}

/// A's move writes what B's guard reads: the two orders differ.
#[test]
fn dependent_moves_keep_both_orders() {
    let mut n = Net::new(&[("v", 0, 1, 0), ("z", 0, 1, 0)], &[]);
    n.automaton("Pa", &["a0:c", "a1"], &[("a0", "a1", "", "v = 1")]);
    n.automaton("Pb", &["b0:c", "b1"], &[("b0", "b1", "v == 0", "z = 1")]);
    let net = n.done();
    assert_eq!(both(&net, "E<> z == 1"), Some(true));
    assert_eq!(both(&net, "E<> deadlock"), Some(true));
}

/// A's move is invisible to `v == 0 && z == 1` only if it does not write `v`.
#[test]
fn visible_moves_keep_both_orders() {
    let mut n = Net::new(&[("v", 0, 1, 0), ("z", 0, 1, 0)], &[]);
    n.automaton("Pa", &["a0:c", "a1"], &[("a0", "a1", "", "v = 1")]);
    n.automaton("Pb", &["b0:c", "b1"], &[("b0", "b1", "", "z = 1")]);
    let net = n.done();
    assert_eq!(both(&net, "E<> v == 0 && z == 1"), Some(true));
    assert_eq!(both(&net, "A[] v == 1 || z == 0"), Some(false));
}

/// A receiver that can leave before the send is not stable.
#[test]
fn unstable_receivers_keep_both_orders() {
    let mut n = Net::new(&[("w", 0, 1, 0)], &["c"]);
    n.automaton("Pa", &["a0:c", "a1"], &[("a0", "a1", "", "c!")]);
    n.automaton(
        "Rx",
        &["r0:c", "got", "away"],
        &[("r0", "got", "", "c?"), ("r0", "away", "", "w = 1")],
    );
    let net = n.done();
    assert_eq!(both(&net, "E<> w == 1"), Some(true));
}

/// B can move into a location that receives A's channel.
#[test]
fn future_receivers_keep_both_orders() {
    let mut n = Net::new(&[("z", 0, 1, 0)], &["c"]);
    n.automaton("Pa", &["a0:c", "a1"], &[("a0", "a1", "", "c!")]);
    n.automaton(
        "Pb",
        &["b0:c", "b1", "got"],
        &[("b0", "b1", "", ""), ("b1", "got", "", "c?, z = 1")],
    );
    let net = n.done();
    assert_eq!(both(&net, "E<> z == 1"), Some(true));
}

/// After A moves it listens to a channel B sends: B's send differs by order.
#[test]
fn listening_targets_keep_both_orders() {
    let mut n = Net::new(&[("y", 0, 1, 0), ("z", 0, 1, 0)], &["c"]);
    n.automaton(
        "Pa",
        &["a0:c", "a1", "got"],
        &[("a0", "a1", "", ""), ("a1", "got", "", "c?, z = 1")],
    );
    n.automaton("Pb", &["b0:c", "b1"], &[("b0", "b1", "", "c!, y = 1")]);
    let net = n.done();
    assert_eq!(both(&net, "E<> y == 1 && z == 0"), Some(true));
    assert_eq!(both(&net, "E<> z == 1"), Some(true));
}

/// A guard that is false now but made true in the same instant counts.
#[test]
fn guards_made_true_in_the_same_instant_count() {
    let mut n = Net::new(&[("u", 0, 1, 0), ("w", 0, 1, 0)], &[]);
    // Pa moves only while w == 0; Pb sets u, then (because u == 1) w.
    n.automaton(
        "Pa",
        &["a0:c", "a1"],
        &[("a0", "a1", "w == 0", ""), ("a1", "a1", "", "")],
    );
    n.automaton(
        "Pb",
        &["b0:c", "b1:c", "b2"],
        &[
            ("b0", "b1", "", "u = 1"),
            ("b1", "b2", "u == 1", "w = 1"),
            ("b2", "b2", "", ""),
        ],
    );
    let net = n.done();
    assert_eq!(both(&net, "E<> deadlock"), Some(true));
    // The same with the write of u by another automaton, examined after
    // the guard that reads it.
    let mut n = Net::new(&[("u", 0, 1, 0), ("w", 0, 1, 0)], &[]);
    n.automaton(
        "Pa",
        &["a0:c", "a1"],
        &[("a0", "a1", "w == 0", ""), ("a1", "a1", "", "")],
    );
    n.automaton(
        "Pc",
        &["c0:c", "c1"],
        &[("c0", "c1", "", "u = 1"), ("c1", "c1", "", "")],
    );
    n.automaton(
        "Pb",
        &["b0:c", "b1"],
        &[("b0", "b1", "u == 1", "w = 1"), ("b1", "b1", "", "")],
    );
    let net = n.done();
    assert_eq!(both(&net, "E<> deadlock"), Some(true));
}

/// Only moves enabled on the whole zone make an ample set: `x >= 1` of Pa
/// holds on part of it, and where it does not, Pb still moves.
#[test]
fn moves_enabled_on_part_of_the_zone_are_not_ample() {
    let mut net = Network::new();
    let z = net.add_int("z", 0, 1, 0);
    let c = net.add_channel("c");
    let pa = net.add_automaton("Pa", Origin::Other(String::new()));
    let x = net.add_clock_owned("x", pa);
    let a = net.automaton_mut(pa).expect("added");
    let n0 = a.add_location(
        Location::normal("n0")
            .with_rate(Rate::new(1, 1))
            .with_invariant(Expr::clock(x).le(Expr::int(2))),
    );
    let a0 = a.add_location(Location::committed("a0"));
    let a1 = a.add_location(Location::normal("a1").with_rate(Rate::new(1, 1)));
    a.set_initial(n0);
    a.add_edge(Edge::new(n0, a0).with_sync(Sync::send(c)));
    a.add_edge(Edge::new(a0, a1).with_guard(Expr::clock(x).ge(Expr::int(1))));
    let pb = net.add_automaton("Pb", Origin::Other(String::new()));
    let b = net.automaton_mut(pb).expect("added");
    let w = b.add_location(Location::normal("w"));
    let b0 = b.add_location(Location::committed("b0"));
    let b1 = b.add_location(Location::normal("b1").with_rate(Rate::new(1, 1)));
    b.set_initial(w);
    b.add_edge(Edge::new(w, b0).with_sync(Sync::recv(c)));
    b.add_edge(Edge::new(b0, b1).with_update(Update::assign(z, Expr::int(1))));
    assert!(!net.validate().has_errors());
    assert_eq!(both(&net, "E<> z == 1 && x < 1"), Some(true));
    assert_eq!(both(&net, "E<> deadlock"), Some(true));
}

/// A counter whose range is too small fails in one order only: the error must
/// be reported with the reduction too (it is not a safe counter).
#[test]
fn unsafe_counters_do_not_commute() {
    let mut n = Net::new(&[("k", 0, 1, 0)], &[]);
    n.automaton("Pa", &["a0:c", "a1"], &[("a0", "a1", "", "k += 1")]);
    n.automaton("Pb", &["b0:c", "b1"], &[("b0", "b1", "", "k += -1")]);
    let net = n.done();
    for q in ["E<> k == 2", "E<> deadlock"] {
        for reduction in [false, true] {
            // Without a trace: its reconstruction recomputes all successors.
            let r = SymbolicChecker::new(&net)
                .reduction(reduction)
                .trace(false)
                .check_str(q);
            assert!(r.is_err(), "{q}, reduction {reduction}: {r:?}");
        }
    }
}

/// A counter of busy automata (+1 on leaving `idle`, −1 on returning) within
/// its range commutes: the reduction applies and keeps the verdicts.
#[test]
fn safe_counters_commute() {
    let mut n = Net::new(&[("busy", 0, 3, 0), ("z", 0, 1, 0)], &[]);
    for name in ["Pa", "Pb", "Pc"] {
        n.automaton(
            name,
            &["s:c", "m:c", "idle"],
            &[("s", "m", "", "busy += 1"), ("m", "idle", "", "busy += -1")],
        );
    }
    let net = n.done();
    assert_eq!(both(&net, "E<> busy == 3"), Some(true));
    assert_eq!(both(&net, "A[] busy <= 3"), Some(true));
    assert_eq!(both(&net, "E<> Pa.idle && Pb.idle && Pc.idle"), Some(true));
    let r = run(&net, "E<> Pa.idle && Pb.idle", Order::Bfs, true);
    assert!(r.states_reduced > 0, "{r}");
    let f = run(&net, "E<> Pa.idle && Pb.idle", Order::Bfs, false);
    assert!(r.states_stored < f.states_stored, "{r}\n{f}");
}

/// Zero-time cycles of committed steps: the cycle proviso expands in full.
#[test]
fn committed_cycles_keep_all_moves() {
    let mut n = Net::new(&[("z", 0, 1, 0)], &[]);
    n.automaton(
        "Pa",
        &["a0:c", "a1:c"],
        &[("a0", "a1", "", ""), ("a1", "a0", "", "")],
    );
    n.automaton("Pb", &["b0:c", "b1"], &[("b0", "b1", "", "z = 1")]);
    let net = n.done();
    assert_eq!(both(&net, "E<> z == 1"), Some(true));
    assert_eq!(both(&net, "E<> Pb.b1"), Some(true));
}
