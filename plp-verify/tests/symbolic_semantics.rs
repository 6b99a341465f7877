//! Hand-made networks with known verdicts for the symbolic engine, and the
//! original tool's door-and-key example.

use plp_core::ir::*;
use plp_core::model::{Distribution, Given, PlpBody};
use plp_core::query::Query;
use plp_core::reference::door_and_key;
use plp_core::translate::translate;
use plp_verify::symbolic::{Order, SymbolicChecker, TraceEnd};

fn verdict(net: &Network, q: &str) -> Option<bool> {
    for order in [Order::Bfs, Order::Dfs] {
        let r = SymbolicChecker::new(net)
            .order(order)
            .check_str(q)
            .unwrap_or_else(|d| panic!("{q}: {d}"));
        let other = SymbolicChecker::new(net)
            .order(Order::Bfs)
            .check_str(q)
            .map(|r| r.satisfied)
            .ok()
            .flatten();
        assert_eq!(r.satisfied, other, "{q}: BFS and DFS disagree");
        if order == Order::Dfs {
            return r.satisfied;
        }
    }
    None
}

/// `P` waits in `a` (invariant `x <= inv`, if any) and may go to `b` when `x >= g`.
fn timed(inv: Option<i64>, g: i64) -> Network {
    let mut net = Network::new();
    let p = net.add_automaton("P", Origin::Other(String::new()));
    let x = net.add_clock_owned("x", p);
    let a = net.automaton_mut(p).expect("added");
    let mut la = Location::normal("a").with_rate(Rate::new(1, 1));
    if let Some(c) = inv {
        la = la.with_invariant(Expr::clock(x).le(Expr::int(c)));
    }
    let la = a.add_location(la);
    let lb = a.add_location(Location::normal("b").with_rate(Rate::new(1, 1)));
    a.set_initial(la);
    a.add_edge(Edge::new(la, lb).with_guard(Expr::clock(x).ge(Expr::int(g))));
    net
}

#[test]
fn reachable_and_unreachable_by_one_time_unit() {
    assert_eq!(verdict(&timed(Some(3), 3), "E<> P.b"), Some(true));
    assert_eq!(verdict(&timed(Some(3), 4), "E<> P.b"), Some(false));
    // The guard can never hold: the invariant makes `a` a time-lock.
    assert_eq!(verdict(&timed(Some(3), 4), "E<> deadlock"), Some(true));
    // `b` has no edge: a deadlock in UPPAAL's sense (no action now or after any
    // delay), although time can pass there.
    assert_eq!(verdict(&timed(Some(3), 3), "A[] !deadlock"), Some(false));
    assert_eq!(
        verdict(&timed(Some(3), 3), "A[] P.a imply !deadlock"),
        Some(true)
    );
    // Clock constraints in predicates: some valuation of the zone.
    assert_eq!(verdict(&timed(Some(3), 3), "E<> P.a && x > 2"), Some(true));
    assert_eq!(verdict(&timed(Some(3), 3), "E<> P.a && x > 3"), Some(false));
    assert_eq!(verdict(&timed(Some(3), 3), "A[] x <= 3 || P.b"), Some(true));
}

#[test]
fn invariants_force_progress() {
    assert_eq!(verdict(&timed(Some(3), 2), "A<> P.b"), Some(true));
    assert_eq!(verdict(&timed(Some(3), 2), "E[] P.a"), Some(false));
    // Without an invariant, time may diverge in `a`.
    assert_eq!(verdict(&timed(None, 2), "A<> P.b"), Some(false));
    assert_eq!(verdict(&timed(None, 2), "E[] P.a"), Some(true));
    assert_eq!(verdict(&timed(Some(3), 2), "P.a --> P.b"), Some(true));
    assert_eq!(verdict(&timed(None, 2), "P.a --> P.b"), Some(false));
    let r = SymbolicChecker::new(&timed(None, 2))
        .check_str("A<> P.b")
        .expect("checks");
    assert_eq!(r.trace.expect("counterexample").end, TraceEnd::TimeDiverges);
}

#[test]
fn committed_locations_are_atomic() {
    // P: c0 (committed) -n=1-> c1 (committed) -n=2-> d. Q may react to n == 1, but
    // only if it could move between P's committed steps.
    let mut net = Network::new();
    let n = net.add_int("n", 0, 2, 0);
    let p = net.add_automaton("P", Origin::Other(String::new()));
    let a = net.automaton_mut(p).expect("added");
    let c0 = a.add_location(Location::committed("c0"));
    let c1 = a.add_location(Location::committed("c1"));
    let d = a.add_location(Location::normal("d").with_rate(Rate::new(1, 1)));
    a.set_initial(c0);
    a.add_edge(Edge::new(c0, c1).with_update(Update::assign(n, Expr::int(1))));
    a.add_edge(Edge::new(c1, d).with_update(Update::assign(n, Expr::int(2))));
    let q = net.add_automaton("Q", Origin::Other(String::new()));
    let b = net.automaton_mut(q).expect("added");
    let q0 = b.add_location(Location::normal("q0").with_rate(Rate::new(1, 1)));
    let bad = b.add_location(Location::normal("bad").with_rate(Rate::new(1, 1)));
    b.set_initial(q0);
    b.add_edge(Edge::new(q0, bad).with_guard(Expr::var(n).equals(Expr::int(1))));
    assert_eq!(verdict(&net, "E<> Q.bad"), Some(false));
    assert_eq!(verdict(&net, "E<> n == 1"), Some(true));
    assert_eq!(verdict(&net, "A<> P.d"), Some(true));
    // Made urgent instead of committed, Q still cannot move in between
    // (urgency only stops time), so Q.bad becomes reachable.
    let mut net2 = net.clone();
    if let Some(l) = net2.automaton_mut(p).and_then(|a| a.location_mut(c1)) {
        l.kind = LocationKind::Urgent;
    }
    assert_eq!(verdict(&net2, "E<> Q.bad"), Some(true));
}

#[test]
fn broadcast_with_guarded_receivers() {
    let mut net = Network::new();
    let go = net.add_channel("go");
    let flag = net.add_bool("flag", true);
    let s = net.add_automaton("S", Origin::Other(String::new()));
    let x = net.add_clock("x");
    let a = net.automaton_mut(s).expect("added");
    let s0 = a.add_location(Location::normal("s0").with_invariant(Expr::clock(x).le(Expr::int(5))));
    let s1 = a.add_location(Location::normal("s1").with_rate(Rate::new(1, 1)));
    a.set_initial(s0);
    a.add_edge(Edge::new(s0, s1).with_sync(Sync::send(go)));
    let mut receiver = |name: &str, guard: Expr| {
        let r = net.add_automaton(name, Origin::Other(String::new()));
        let b = net.automaton_mut(r).expect("added");
        let r0 = b.add_location(Location::normal("r0").with_rate(Rate::new(1, 1)));
        let r1 = b.add_location(Location::normal("r1").with_rate(Rate::new(1, 1)));
        b.set_initial(r0);
        b.add_edge(
            Edge::new(r0, r1)
                .with_sync(Sync::recv(go))
                .with_guard(guard),
        );
    };
    receiver("R1", Expr::var(flag));
    receiver("R2", Expr::var(flag).not());
    // A clock guard on a receiver: it joins only if the sender fires at x >= 2.
    receiver("R3", Expr::clock(x).ge(Expr::int(2)));
    assert_eq!(verdict(&net, "A[] S.s1 imply R1.r1"), Some(true));
    assert_eq!(verdict(&net, "E<> R2.r1"), Some(false));
    assert_eq!(verdict(&net, "E<> S.s1 && R3.r1"), Some(true));
    assert_eq!(verdict(&net, "E<> S.s1 && R3.r0"), Some(true));
    assert_eq!(verdict(&net, "E<> S.s1 && R3.r0 && x >= 2"), Some(true));
    assert_eq!(verdict(&net, "E<> S.s1 && R3.r1 && x < 2"), Some(false));
}

#[test]
fn a_deadlock_and_its_counterexample_replays() {
    // P: a (x <= 2) -> b (x <= 4, no edge): time-locked in b.
    let mut net = Network::new();
    let p = net.add_automaton("P", Origin::Plp { name: "P".into() });
    let x = net.add_clock_owned("x", p);
    let a = net.automaton_mut(p).expect("added");
    let la = a.add_location(Location::normal("a").with_invariant(Expr::clock(x).le(Expr::int(2))));
    let lb = a.add_location(
        Location::normal("b")
            .with_invariant(Expr::clock(x).le(Expr::int(4)))
            .with_origin(LocationOrigin::role("stuck")),
    );
    a.set_initial(la);
    a.add_edge(Edge::new(la, lb).with_guard(Expr::clock(x).ge(Expr::int(1))));
    let c = SymbolicChecker::new(&net);
    let r = c.check_str("A[] !deadlock").expect("checks");
    assert_eq!(r.satisfied, Some(false));
    let t = r.trace.clone().expect("a counterexample");
    let printed = t.to_string();
    assert!(
        printed.contains("P: a → b (stuck), at t ∈ [1, 2]"),
        "{printed}"
    );
    assert!(c.replay(&t, "deadlock").expect("replays"));
    assert!(c.replay(&t, "P.b").expect("replays"));
    assert!(!c.replay(&t, "P.a").expect("replays"));
    // A trace edited to an impossible step does not replay.
    let mut bad = t.clone();
    bad.steps.push(bad.steps[0].clone());
    assert!(c.replay(&bad, "P.b").is_err());
    let json = serde_json::to_string(&r).expect("serialises");
    assert!(json.contains("\"satisfied\":false"));
}

#[test]
fn zeno_free_eventually_and_cycles() {
    // P alternates a -> b -> a, each step after 1..2 time units.
    let mut net = Network::new();
    let p = net.add_automaton("P", Origin::Other(String::new()));
    let x = net.add_clock_owned("x", p);
    let a = net.automaton_mut(p).expect("added");
    let inv = || Expr::clock(x).le(Expr::int(2));
    let la = a.add_location(Location::normal("a").with_invariant(inv()));
    let lb = a.add_location(Location::normal("b").with_invariant(inv()));
    a.set_initial(la);
    for (s, t) in [(la, lb), (lb, la)] {
        a.add_edge(
            Edge::new(s, t)
                .with_guard(Expr::clock(x).ge(Expr::int(1)))
                .with_update(Update::reset(x)),
        );
    }
    assert_eq!(verdict(&net, "A<> P.b"), Some(true));
    assert_eq!(verdict(&net, "P.b --> P.a"), Some(true));
    assert_eq!(verdict(&net, "E[] P.a || P.b"), Some(true));
    assert_eq!(verdict(&net, "A[] !deadlock"), Some(true));
    let r = SymbolicChecker::new(&net)
        .check_str("E[] P.a || P.b")
        .expect("checks");
    assert!(matches!(
        r.trace.expect("witness").end,
        TraceEnd::Cycle { .. }
    ));
}

#[test]
fn doubles_in_clock_constraints_are_rejected() {
    let mut net = Network::new();
    let d = net.add_double("d", 1.5);
    let p = net.add_automaton("P", Origin::Other(String::new()));
    let x = net.add_clock_owned("x", p);
    let a = net.automaton_mut(p).expect("added");
    let la = a.add_location(Location::normal("a").with_invariant(Expr::clock(x).le(Expr::var(d))));
    a.set_initial(la);
    let err = SymbolicChecker::new(&net)
        .check_str("E<> P.a")
        .expect_err("rejected");
    assert!(err.contains(plp_core::Code::NotSymbolic), "{err}");
    assert!(err.to_string().contains("Discretised"), "{err}");
    // Statistical queries are refused too.
    assert!(
        SymbolicChecker::new(&net)
            .check_str("Pr[<=1](<> P.a)")
            .is_err()
    );
}

#[test]
fn limits_end_with_partial_statistics() {
    let t = translate(plp_core::reference::benchmarks::sequence(50).expect("builds"))
        .expect("translates");
    let r = SymbolicChecker::new(&t.network)
        .max_states(20)
        .check_str("E<> node_sequential_00001.done")
        .expect("checks");
    assert_eq!(r.satisfied, None);
    assert!(
        r.limit
            .as_deref()
            .is_some_and(|m| m.contains("state limit")),
        "{r}"
    );
    assert!(r.states_stored > 0 && r.states_explored > 0);
}

/// `door_and_key` with the key-hold time replaced (in time units).
fn door_with_hold(hold: f64) -> plp_core::model::System {
    let mut s = door_and_key().expect("builds");
    for plp in &mut s.plps {
        if plp.name == "maintain_key_hold"
            && let PlpBody::Maintain(m) = &mut plp.body
        {
            m.runtime_success = Given::Always(Distribution::uniform(hold, hold));
        }
    }
    s
}

/// seed-tool-notes.md §8.2: "the robot reaches the target on all paths"
/// (`A<> robot_location == at_b_target`) fails with a key-hold time of 25.00
/// and holds with 25.01 (the reference system's value): `achieve_door_unlock`
/// needs `maintain_key_hold` running for its whole run, which can last until
/// 25.00 after the hold started; with exactly 25.00 the maintain ends at the
/// same instant and the unlock fails on some path.
#[test]
fn door_and_key_reaches_the_target_on_all_paths_only_with_25_01() {
    for (hold, expected) in [(25.01, true), (25.0, false)] {
        let t = translate(door_with_hold(hold)).expect("translates");
        let q: Query = "A<> robot_location == at_b_target".parse().expect("parses");
        let q = t.lower_query(&q).expect("lowers");
        let r = SymbolicChecker::new(&t.network)
            .time_scale(t.scales.time)
            .check(&q)
            .expect("checks");
        println!("hold {hold}: {r}");
        assert_eq!(r.satisfied, Some(expected), "hold {hold}: {r}");
    }
}
