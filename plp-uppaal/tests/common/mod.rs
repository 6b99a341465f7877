//! Hand-built networks shared by the integration tests and the example.

#![allow(dead_code)]

use plp_core::ir::*;

/// A PLP-like automaton and a script automaton: a branchpoint with weights,
/// invariants, rates, broadcast send and receive, urgent and committed
/// locations, a channel array, a double with a random draw, a constant, and
/// label texts that need escaping (`<`, `&&`).
pub fn small_network() -> Network {
    let mut net = Network::new();
    let max = net.add_const("MAX", 3);
    let count = net.add_int("count", 0, 3, 0);
    let running = net.add_bool("running", false);
    let d = net.add_double("d", 0.0);
    let start = net.add_channel("start");
    let done = net.add_channel("done");
    let fail = net.add_channel_array("fail", 2);

    let p = net.add_automaton(
        "open_door",
        Origin::Plp {
            name: "open_door".into(),
        },
    );
    let s = net.add_automaton(
        "door_script",
        Origin::Node {
            graph: "script".into(),
            node: "n1".into(),
        },
    );
    let t = net.add_clock_owned("t_open_door", p);
    let u = net.add_clock_owned("u_door_script", s);

    let a = net.automaton_mut(p).expect("exists");
    let wait = a.add_location(
        Location::normal("wait")
            .with_rate(Rate::new(1, 1))
            .with_origin(LocationOrigin::role("wait")),
    );
    let check =
        a.add_location(Location::urgent("check").with_origin(LocationOrigin::role("start")));
    let main = a.add_location(
        Location::normal("main")
            .with_invariant(Expr::clock(t).le(Expr::var(count) + Expr::int(10)))
            .with_origin(LocationOrigin::role("main")),
    );
    let failed = a.add_location(
        Location::committed("trap_failure_gripper_slip")
            .with_origin(LocationOrigin::role("trap_failure").with_element("gripper_slip")),
    );
    let choose = a.add_branchpoint(Branchpoint::new().with_origin(LocationOrigin::role("choose")));
    a.set_initial(wait);
    a.add_edge(Edge::new(wait, check).with_sync(Sync::recv(start)));
    a.add_edge(
        Edge::new(check, choose).with_guard(
            Expr::var(count)
                .lt(Expr::constant(max))
                .and(Expr::var(running).not()),
        ),
    );
    a.add_edge(Edge::new(check, wait).with_guard(Expr::var(count).ge(Expr::constant(max))));
    a.add_edge(
        Edge::new(choose, main)
            .with_weight(3)
            .with_update(Update::reset(t))
            .with_update(Update::assign(running, Expr::bool(true))),
    );
    a.add_edge(Edge::new(choose, failed).with_weight(1));
    a.add_edge(
        Edge::new(main, wait)
            .with_guard(Expr::clock(t).ge(Expr::int(2)))
            .with_sync(Sync::send(done))
            .with_update(Update::assign(running, Expr::bool(false)))
            .with_update(Update::assign(count, Expr::var(count) + Expr::int(1))),
    );
    a.add_edge(Edge::new(failed, wait).with_sync(Sync::send(fail).at(Expr::int(0))));

    let b = net.automaton_mut(s).expect("exists");
    let idle = b.add_location(
        Location::normal("idle")
            .with_rate(Rate::new(1, 2))
            .with_origin(LocationOrigin::role("idle")),
    );
    let waiting = b.add_location(
        Location::normal("waiting")
            .with_rate(Rate::new(3, 1000))
            .with_origin(LocationOrigin::role("waiting")),
    );
    let finished =
        b.add_location(Location::normal("finished").with_origin(LocationOrigin::role("done")));
    b.set_initial(idle);
    b.add_edge(
        Edge::new(idle, waiting)
            .with_sync(Sync::send(start))
            .with_update(Update::reset(u))
            .with_update(Update::assign(
                d,
                Expr::random_normal(Expr::int(100), Expr::int(5)),
            )),
    );
    b.add_edge(Edge::new(waiting, finished).with_sync(Sync::recv(done)));
    b.add_edge(Edge::new(waiting, idle).with_sync(Sync::recv(fail).at(Expr::int(0))));
    b.add_edge(
        Edge::new(waiting, waiting)
            .with_guard(Expr::clock(u).gt(Expr::int(50)))
            .with_update(Update::reset(u)),
    );
    net
}

/// Adds one PLP automaton `name` with its own `running_<k>`, `t_<k>`,
/// `start_<k>`, `done_<k>`, reading the shared `battery` and constant `LOW`.
/// `variant` changes a weight, so different variants are not shareable.
pub fn add_plp(net: &mut Network, k: usize, variant: u64) -> AutomatonId {
    let battery = net
        .var("battery")
        .unwrap_or_else(|| net.add_int("battery", 0, 100, 100));
    let low = net
        .constant("LOW")
        .unwrap_or_else(|| net.add_const("LOW", 10));
    let running = net.add_bool(format!("running_{k:05}"), false);
    let start = net.add_channel(format!("start_{k:05}"));
    let done = net.add_channel(format!("done_{k:05}"));
    let name = format!("P_move_forward_{k:05}");
    let p = net.add_automaton(
        name,
        Origin::Plp {
            name: format!("move_forward_{k:05}"),
        },
    );
    let t = net.add_clock_owned(format!("t_{k:05}"), p);
    let a = net.automaton_mut(p).expect("exists");
    let wait = a.add_location(
        Location::normal("wait")
            .with_rate(Rate::new(1, 1))
            .with_origin(LocationOrigin::role("wait")),
    );
    let main = a.add_location(
        Location::normal("main")
            .with_invariant(Expr::clock(t).le(Expr::int(10)))
            .with_origin(LocationOrigin::role("main")),
    );
    let trap = a.add_location(
        Location::normal("trap_low_battery")
            .with_origin(LocationOrigin::role("trap_failure").with_element("low_battery")),
    );
    let bp = a.add_branchpoint(Branchpoint::new().with_origin(LocationOrigin::role("choose")));
    a.set_initial(wait);
    a.add_edge(Edge::new(wait, bp).with_sync(Sync::recv(start)));
    a.add_edge(
        Edge::new(bp, main)
            .with_weight(9)
            .with_update(Update::reset(t))
            .with_update(Update::assign(running, Expr::bool(true))),
    );
    a.add_edge(Edge::new(bp, trap).with_weight(variant));
    a.add_edge(
        Edge::new(main, wait)
            .with_guard(
                Expr::clock(t)
                    .ge(Expr::int(5))
                    .and(Expr::var(battery).gt(Expr::constant(low))),
            )
            .with_sync(Sync::send(done))
            .with_update(Update::assign(running, Expr::bool(false)))
            .with_update(Update::assign(battery, Expr::var(battery) - Expr::int(1))),
    );
    p
}

/// `n` identical PLP automata (up to names) and a controller starting them in
/// sequence.
pub fn shared_network(n: usize) -> Network {
    let mut net = Network::new();
    for k in 1..=n {
        add_plp(&mut net, k, 1);
    }
    let c = net.add_automaton(
        "controller",
        Origin::Node {
            graph: "script".into(),
            node: "seq".into(),
        },
    );
    let mut locs = Vec::new();
    {
        let a = net.automaton_mut(c).expect("exists");
        for k in 0..=n {
            let l = Location::normal(format!("step_{k}")).with_rate(Rate::new(1, 1));
            locs.push(a.add_location(if k == n {
                Location::normal("finished")
            } else {
                l
            }));
        }
        a.set_initial(locs[0]);
    }
    for k in 0..n {
        let start = net
            .channel(&format!("start_{:05}", k + 1))
            .expect("declared");
        let a = net.automaton_mut(c).expect("exists");
        a.add_edge(Edge::new(locs[k], locs[k + 1]).with_sync(Sync::send(start)));
    }
    net
}

/// `n` PLP automata, of `variants` different shapes (1 = all shareable).
pub fn big_network(n: usize, variants: u64) -> Network {
    let mut net = Network::new();
    for k in 1..=n {
        add_plp(&mut net, k, 1 + (k as u64 % variants.max(1)));
    }
    net
}
