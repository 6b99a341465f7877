//! Unit tests of the IR as a whole: building, printing, validation (one test
//! per `PLP03xx` code), guard decomposition, precedence-correct printing
//! (property test), serde round trip, and linear-size construction.

#![allow(clippy::unwrap_used)]

use super::eval::{self, Layout, NoRandom, Value};
use super::*;
use crate::diagnostic::{Code, Severity};

/// The skeleton of uppaal-format.md §1.1 (without `select`), plus a local clock.
fn skeleton() -> (Network, AutomatonId) {
    let mut net = Network::new();
    let x = net.add_clock("x");
    let go = net.add_channel("go");
    let n = net.add_int("n", 0, 10, 0);
    let p = net.add_automaton("P", Origin::Other("skeleton".into()));
    let y = net.add_clock_owned("y", p);
    let a = net.automaton_mut(p).unwrap();
    let idle = a.add_location(
        Location::normal("Idle")
            .with_invariant(Expr::clock(x).le(Expr::int(5)))
            .with_rate(Rate::new(2, 1))
            .with_origin(LocationOrigin::role("wait")),
    );
    let busy = a.add_location(Location::committed("Busy"));
    let bp = a.add_branchpoint(Branchpoint::new().with_origin(LocationOrigin::role("choose")));
    a.set_initial(idle);
    a.add_edge(
        Edge::new(idle, bp)
            .with_guard(
                Expr::clock(x)
                    .ge(Expr::int(1))
                    .and(Expr::var(n).lt(Expr::int(10))),
            )
            .with_sync(Sync::send(go))
            .with_update(Update::assign(n, Expr::var(n) + Expr::int(1)))
            .with_update(Update::reset(x)),
    );
    a.add_edge(
        Edge::new(bp, busy)
            .with_weight(3)
            .with_update(Update::reset(y)),
    );
    a.add_edge(Edge::new(bp, idle).with_weight(1));
    a.add_edge(Edge::new(busy, idle));
    (net, p)
}

#[test]
fn skeleton_prints_exactly() {
    let (net, p) = skeleton();
    assert!(net.validate().is_empty(), "{}", net.validate());
    assert_eq!(
        net.declarations_to_string(),
        "int[0,10] n = 0;\nclock x;\nclock y;\nbroadcast chan go;\n"
    );
    let a = net.automaton(p).unwrap();
    let idle = a.location(LocationId(0)).unwrap();
    assert_eq!(idle.invariant.as_ref().unwrap().to_uppaal(&net), "x <= 5");
    assert_eq!(idle.rate.unwrap().to_string(), "2");
    assert_eq!(
        a.location(LocationId(1)).unwrap().kind,
        LocationKind::Committed
    );
    let e = &a.edges()[0];
    assert_eq!(
        e.guard.as_ref().unwrap().to_uppaal(&net),
        "x >= 1 && n < 10"
    );
    assert_eq!(e.sync.as_ref().unwrap().to_uppaal(&net), "go!");
    assert_eq!(updates_to_uppaal(&e.updates, &net), "n = n + 1, x = 0");
    assert_eq!(a.edges()[1].weight, Some(3));
    assert_eq!(updates_to_uppaal(&a.edges()[1].updates, &net), "y = 0");
    assert_eq!(updates_to_uppaal(&a.edges()[3].updates, &net), "");
    assert_eq!(
        net.stats(),
        Stats {
            automata: 1,
            locations: 2,
            branchpoints: 1,
            edges: 4,
            variables: 1,
            constants: 0,
            clocks: 2,
            channels: 1,
        }
    );
    assert_eq!(net.clocks_by_owner(), vec![vec![ClockId(1)]]);
    let adj = a.adjacency();
    assert_eq!(adj.from_location(LocationId(0)), &[EdgeId(0)]);
    assert_eq!(
        adj.from_branchpoint(BranchpointId(0)),
        &[EdgeId(1), EdgeId(2)]
    );
    assert_eq!(adj.from_location(LocationId(1)), &[EdgeId(3)]);
}

#[test]
fn lookups_by_name() {
    let (mut net, p) = skeleton();
    assert_eq!(net.var("n"), Some(VarId(0)));
    assert_eq!(net.clock("y"), Some(ClockId(1)));
    assert_eq!(net.channel("go"), Some(ChannelId(0)));
    assert_eq!(net.automaton_id("P"), Some(p));
    assert_eq!(net.var("x"), None, "x is a clock");
    assert_eq!(net.lookup("x"), Some(GlobalName::Clock(ClockId(0))));
    let a = net.automaton_mut(p).unwrap();
    assert_eq!(a.location_by_name("Busy"), Some(LocationId(1)));
    // Large automaton: hashed index, kept current by add_location.
    for i in 0..40 {
        a.add_location(Location::urgent(format!("l{i}")));
    }
    assert_eq!(a.location_by_name("l39"), Some(LocationId(41)));
    let late = a.add_location(Location::urgent("late"));
    assert_eq!(a.location_by_name("late"), Some(late));
    assert_eq!(a.location_by_name("nope"), None);
}

#[test]
fn serde_round_trip() {
    let (mut net, _) = skeleton();
    net.add_const("at_a", 1);
    net.add_var(
        VarDecl::new(
            "speed",
            VarKind::Int {
                lo: -5,
                hi: 5,
                init: 0,
            },
        )
        .with_origin(VarOrigin::Model {
            name: "speed".into(),
            unit: Some("0.5".parse().unwrap()),
        }),
    );
    net.add_double("d", 1.5);
    net.add_int_array("arr", 0, 3, vec![0, 1, 2]);
    net.add_bool_array("flags", vec![true]);
    net.add_channel_array("start", 2);
    let json = serde_json::to_string(&net).unwrap();
    let back: Network = serde_json::from_str(&json).unwrap();
    assert_eq!(back, net);
    // The name index is rebuilt.
    assert_eq!(back.var("speed"), net.var("speed"));
    assert_eq!(back.constant("at_a"), Some(ConstId(0)));
    assert_eq!(back.channel("start"), Some(ChannelId(1)));
    assert_eq!(back.declarations_to_string(), net.declarations_to_string());
    assert_eq!(serde_json::to_string(&back).unwrap(), json);
}

#[test]
fn printing_tricky_precedence() {
    let mut net = Network::new();
    let a = net.add_int("a", -9, 9, 0);
    let b = net.add_int("b", -9, 9, 0);
    let c = net.add_bool("c", false);
    let arr = net.add_int_array("arr", 0, 9, vec![0; 3]);
    let k = net.add_const("k", 2);
    let (va, vb, vc) = (Expr::var(a), Expr::var(b), Expr::var(c));
    let p = |e: Expr| e.to_uppaal(&net);
    assert_eq!(p(va.clone() - (vb.clone() - Expr::int(1))), "a - (b - 1)");
    assert_eq!(p((va.clone() - vb.clone()) - Expr::int(1)), "a - b - 1");
    assert_eq!(p((va.clone() + vb.clone()) * Expr::int(2)), "(a + b) * 2");
    assert_eq!(p(va.clone() * (vb.clone() / Expr::int(2))), "a * (b / 2)");
    assert_eq!(p(-(-va.clone())), "-(-a)");
    assert_eq!(p(-Expr::int(-3)), "-(-3)");
    assert_eq!(p(va.clone() - Expr::int(-3)), "a - -3");
    assert_eq!(p(-(va.clone() + vb.clone())), "-(a + b)");
    assert_eq!(p(vc.clone().and(vc.clone()).not()), "!(c && c)");
    assert_eq!(p(vc.clone().not().not()), "!!c");
    assert_eq!(
        p(vc.clone().or(vc.clone().and(vc.clone().not()))),
        "c || (c && !c)"
    );
    assert_eq!(
        p(vc.clone().and(vc.clone().or(vc.clone()))),
        "c && (c || c)"
    );
    assert_eq!(
        p(va.clone().lt(vb.clone()).equals(vc.clone())),
        "(a < b) == c"
    );
    assert_eq!(
        p(Expr::cond(
            vc.clone(),
            va.clone(),
            Expr::cond(vc.clone(), vb.clone(), Expr::int(0))
        )),
        "c ? a : c ? b : 0"
    );
    assert_eq!(
        p(Expr::cond(vc.clone(), va.clone(), vb.clone()) + Expr::int(1)),
        "(c ? a : b) + 1"
    );
    assert_eq!(
        p(Expr::cond(
            Expr::cond(vc.clone(), vc.clone(), vc.clone()),
            va.clone(),
            vb.clone()
        )),
        "(c ? c : c) ? a : b"
    );
    assert_eq!(
        p(Expr::elem(arr, Expr::constant(k) - Expr::int(1)) % Expr::int(4)),
        "arr[k - 1] % 4"
    );
    assert_eq!(p(Expr::int(i64::from(i32::MIN))), "(-2147483647 - 1)");
    assert_eq!(p(Expr::double(0.1) * Expr::double(-2.0)), "0.1 * -2.0");
    assert_eq!(
        p(Expr::exp(Expr::random_normal(
            Expr::double(1.5),
            Expr::int(2)
        ))),
        "exp(random_normal(1.5, 2))"
    );
    assert_eq!(
        p(Expr::random_gamma(Expr::int(2), Expr::int(3)) + Expr::random(Expr::int(1))),
        "random_gamma(2, 3) + random(1)"
    );
    // Dangling ids print visibly wrong, never panic.
    assert_eq!(p(Expr::var(VarId(99))), "?var99");
}

// ── validation: one test per code ───────────────────────────────────────

fn assert_code(net: &Network, code: Code) {
    let d = net.validate();
    assert!(d.contains(code), "expected {code}, got:\n{d}");
    for x in d.iter().filter(|x| x.code == code) {
        assert!(x.help.is_some(), "{x}");
    }
}

/// A valid one-automaton network to break in each test.
fn base() -> (Network, AutomatonId) {
    let (net, p) = skeleton();
    assert!(net.validate().is_empty());
    (net, p)
}

fn first_edge(net: &mut Network, p: AutomatonId) -> &mut Edge {
    net.automaton_mut(p).unwrap().edge_mut(EdgeId(0)).unwrap()
}

#[test]
fn plp0301_invalid_name() {
    let (mut net, p) = base();
    net.add_bool("int", false);
    net.add_bool("3x", false);
    net.automaton_mut(p)
        .unwrap()
        .add_location(Location::urgent("a.b"));
    assert_code(&net, Code::IrInvalidName);
    assert_eq!(
        net.validate()
            .iter()
            .filter(|d| d.code == Code::IrInvalidName)
            .count(),
        3
    );
}

#[test]
fn plp0302_location_clash_reads_the_same_with_and_without_duplicate_globals() {
    // Without duplicates the validator answers from the network's name
    // index; with one it builds its own table. Both describe the clash alike.
    for duplicate in [false, true] {
        let (mut net, p) = base();
        if duplicate {
            net.add_bool("n", false);
        }
        net.automaton_mut(p)
            .unwrap()
            .add_location(Location::urgent("go"));
        let found: Vec<String> = net
            .validate()
            .iter()
            .filter(|d| d.code == Code::IrDuplicateName)
            .map(|d| d.message.clone())
            .collect();
        let mut expected = vec![
            "location name `go` is also the name of a channel; location names share UPPAAL's global namespace"
                .to_string(),
        ];
        if duplicate {
            expected.insert(
                0,
                "`n` is declared as a variable and again as a variable".to_string(),
            );
        }
        assert_eq!(found, expected, "duplicate: {duplicate}");
    }
}

#[test]
fn plp0302_duplicate_name() {
    let (mut net, _) = base();
    net.add_bool("n", false); // n is an int already
    assert_code(&net, Code::IrDuplicateName);
    // First declaration wins in look-ups.
    assert_eq!(net.var("n"), Some(VarId(0)));

    let (mut net, p) = base();
    net.automaton_mut(p)
        .unwrap()
        .add_location(Location::urgent("Busy"));
    assert_code(&net, Code::IrDuplicateName);

    let (mut net, p) = base();
    net.automaton_mut(p)
        .unwrap()
        .add_location(Location::urgent("go")); // a channel's name
    assert_code(&net, Code::IrDuplicateName);

    // Two automata may reuse location names.
    let (mut net, _) = base();
    let q = net.add_automaton("Q", Origin::Other(String::new()));
    let a = net.automaton_mut(q).unwrap();
    let l = a.add_location(Location::normal("Idle"));
    a.set_initial(l);
    assert!(net.validate().is_empty(), "{}", net.validate());
}

#[test]
fn plp0303_dangling_id() {
    let (mut net, p) = base();
    first_edge(&mut net, p).guard = Some(Expr::var(VarId(42)).lt(Expr::int(1)));
    assert_code(&net, Code::IrDanglingId);

    let (mut net, p) = base();
    first_edge(&mut net, p).target = Node::Location(LocationId(9));
    assert_code(&net, Code::IrDanglingId);

    let (mut net, p) = base();
    first_edge(&mut net, p).sync = Some(Sync::send(ChannelId(5)));
    assert_code(&net, Code::IrDanglingId);

    let (mut net, _) = base();
    net.add_clock_owned("z", AutomatonId(7));
    assert_code(&net, Code::IrDanglingId);

    let (mut net, p) = base();
    net.automaton_mut(p).unwrap().set_initial(LocationId(9));
    assert_code(&net, Code::IrDanglingId);

    let (mut net, p) = base();
    first_edge(&mut net, p)
        .updates
        .push(Update::reset(ClockId(9)));
    assert_code(&net, Code::IrDanglingId);
}

#[test]
fn plp0304_missing_initial() {
    let mut net = Network::new();
    let a = net.add_automaton("A", Origin::Other(String::new()));
    net.automaton_mut(a)
        .unwrap()
        .add_location(Location::normal("l"));
    assert_code(&net, Code::IrMissingInitial);
}

#[test]
fn plp0305_type_mismatch() {
    let (mut net, p) = base();
    let n = net.var("n").unwrap();
    first_edge(&mut net, p).guard = Some(Expr::var(n) + Expr::int(1)); // int guard
    assert_code(&net, Code::IrTypeMismatch);

    let (mut net, p) = base();
    let b = net.add_bool("b", false);
    let n = net.var("n").unwrap();
    first_edge(&mut net, p)
        .updates
        .push(Update::assign(n, Expr::var(b))); // bool into int
    assert_code(&net, Code::IrTypeMismatch);

    let (mut net, p) = base();
    let n = net.var("n").unwrap();
    let d = net.add_double("d", 0.0);
    first_edge(&mut net, p)
        .updates
        .push(Update::assign(n, Expr::var(d))); // double into int
    assert_code(&net, Code::IrTypeMismatch);

    let (mut net, p) = base();
    let arr = net.add_int_array("arr", 0, 1, vec![0, 0]);
    first_edge(&mut net, p)
        .updates
        .push(Update::assign(arr, Expr::int(0))); // whole array
    assert_code(&net, Code::IrTypeMismatch);

    let (mut net, p) = base();
    let x = net.clock("x").unwrap();
    first_edge(&mut net, p)
        .updates
        .push(Update::reset_to(x, Expr::double(1.5))); // clock to double
    assert_code(&net, Code::IrTypeMismatch);

    let (mut net, p) = base();
    let x = net.clock("x").unwrap();
    let b = net.add_bool("b", false);
    first_edge(&mut net, p).guard = Some(Expr::clock(x).le(Expr::var(b))); // clock vs bool
    assert_code(&net, Code::IrTypeMismatch);
}

#[test]
fn plp0306_misplaced_clock() {
    let (mut net, p) = base();
    let x = net.clock("x").unwrap();
    let n = net.var("n").unwrap();
    first_edge(&mut net, p)
        .updates
        .push(Update::assign(n, Expr::clock(x)));
    assert_code(&net, Code::IrMisplacedClock);

    let (mut net, p) = base();
    let x = net.clock("x").unwrap();
    first_edge(&mut net, p).guard = Some((Expr::clock(x) + Expr::int(1)).le(Expr::int(5)));
    assert_code(&net, Code::IrMisplacedClock);
}

#[test]
fn plp0307_clock_disjunction() {
    let (mut net, p) = base();
    let x = net.clock("x").unwrap();
    let n = net.var("n").unwrap();
    first_edge(&mut net, p).guard = Some(
        Expr::clock(x)
            .ge(Expr::int(1))
            .or(Expr::var(n).lt(Expr::int(3))),
    );
    assert_code(&net, Code::IrClockDisjunction);

    let (mut net, p) = base();
    let x = net.clock("x").unwrap();
    first_edge(&mut net, p).guard = Some(Expr::clock(x).ge(Expr::int(1)).not());
    assert_code(&net, Code::IrClockDisjunction);

    let (mut net, p) = base();
    let x = net.clock("x").unwrap();
    first_edge(&mut net, p).guard = Some(Expr::clock(x).not_equals(Expr::int(1)));
    assert_code(&net, Code::IrClockDisjunction);
}

#[test]
fn plp0308_invalid_invariant() {
    for bad in [
        |x: ClockId, _n: VarId| Expr::clock(x).ge(Expr::int(1)),
        |_x, n| Expr::var(n).lt(Expr::int(1)),
        |x, _n| {
            Expr::clock(x)
                .le(Expr::int(1))
                .or(Expr::clock(x).le(Expr::int(2)))
        },
        |x, _n| (Expr::clock(x) - Expr::clock(x)).le(Expr::int(1)),
    ] {
        let (mut net, p) = base();
        let x = net.clock("x").unwrap();
        let n = net.var("n").unwrap();
        net.automaton_mut(p)
            .unwrap()
            .location_mut(LocationId(0))
            .unwrap()
            .invariant = Some(bad(x, n));
        assert_code(&net, Code::IrInvalidInvariant);
    }
}

#[test]
fn plp0309_misplaced_random() {
    let (mut net, p) = base();
    let x = net.clock("x").unwrap();
    first_edge(&mut net, p).guard = Some(Expr::clock(x).le(Expr::random(Expr::int(10))));
    assert_code(&net, Code::IrMisplacedRandom);

    let (mut net, p) = base();
    let d = net.add_double("d", 0.0);
    first_edge(&mut net, p).guard = Some(Expr::random(Expr::int(1)).lt(Expr::var(d)));
    assert_code(&net, Code::IrMisplacedRandom);

    // Allowed in an update's value.
    let (mut net, p) = base();
    let d = net.add_double("d", 0.0);
    first_edge(&mut net, p).updates.push(Update::assign(
        d,
        Expr::exp(Expr::random_normal(Expr::int(0), Expr::int(1))),
    ));
    assert!(net.validate().is_empty(), "{}", net.validate());
}

#[test]
fn plp0310_invalid_declaration() {
    let (mut net, _) = base();
    net.add_int("e", 3, 2, 3);
    assert_code(&net, Code::IrInvalidDeclaration);
    let (mut net, _) = base();
    net.add_bool_array("z", vec![]);
    assert_code(&net, Code::IrInvalidDeclaration);
    let (mut net, _) = base();
    net.add_channel_array("c", 0);
    assert_code(&net, Code::IrInvalidDeclaration);
}

#[test]
fn plp0311_value_out_of_range() {
    let (mut net, _) = base();
    net.add_int("i", 0, 5, 6);
    assert_code(&net, Code::IrValueOutOfRange);

    let (mut net, p) = base();
    let n = net.var("n").unwrap();
    first_edge(&mut net, p)
        .updates
        .push(Update::assign(n, Expr::int(11)));
    assert_code(&net, Code::IrValueOutOfRange);

    let (mut net, p) = base();
    let arr = net.add_int_array("arr", 0, 1, vec![0, 0]);
    let k = net.add_const("k", 2);
    first_edge(&mut net, p)
        .updates
        .push(Update::assign_elem(arr, Expr::constant(k), Expr::int(0)));
    assert_code(&net, Code::IrValueOutOfRange);

    let (mut net, p) = base();
    let start = net.add_channel_array("start", 2);
    first_edge(&mut net, p).sync = Some(Sync::recv(start).at(Expr::int(2)));
    assert_code(&net, Code::IrValueOutOfRange);

    let (mut net, p) = base();
    let x = net.clock("x").unwrap();
    first_edge(&mut net, p)
        .updates
        .push(Update::reset_to(x, Expr::int(-1)));
    assert_code(&net, Code::IrValueOutOfRange);
}

#[test]
fn plp0312_number_range() {
    let (mut net, _) = base();
    net.add_const("big", 1 << 40);
    assert_code(&net, Code::IrNumberRange);
    let (mut net, _) = base();
    net.add_int("wide", 0, 1 << 33, 0);
    assert_code(&net, Code::IrNumberRange);
    let (mut net, _) = base();
    net.add_double("nan", f64::NAN);
    assert_code(&net, Code::IrNumberRange);
    let (mut net, p) = base();
    net.automaton_mut(p)
        .unwrap()
        .edge_mut(EdgeId(1))
        .unwrap()
        .weight = Some(u64::from(u32::MAX));
    assert_code(&net, Code::IrNumberRange);
    let (mut net, p) = base();
    let x = net.clock("x").unwrap();
    first_edge(&mut net, p).guard = Some(Expr::clock(x).le(Expr::int(1 << 35)));
    assert_code(&net, Code::IrNumberRange);
}

#[test]
fn plp0313_invalid_weight() {
    let (mut net, p) = base();
    net.automaton_mut(p)
        .unwrap()
        .edge_mut(EdgeId(1))
        .unwrap()
        .weight = Some(0);
    assert_code(&net, Code::IrInvalidWeight);
    let (mut net, p) = base();
    net.automaton_mut(p)
        .unwrap()
        .edge_mut(EdgeId(2))
        .unwrap()
        .weight = None;
    assert_code(&net, Code::IrInvalidWeight);
    let (mut net, p) = base();
    first_edge(&mut net, p).weight = Some(1);
    assert_code(&net, Code::IrInvalidWeight);
}

#[test]
fn plp0314_branchpoint_label() {
    let (mut net, p) = base();
    let go = net.channel("go").unwrap();
    net.automaton_mut(p)
        .unwrap()
        .edge_mut(EdgeId(1))
        .unwrap()
        .sync = Some(Sync::recv(go));
    assert_code(&net, Code::IrBranchpointLabel);
    let (mut net, p) = base();
    net.automaton_mut(p)
        .unwrap()
        .edge_mut(EdgeId(2))
        .unwrap()
        .guard = Some(Expr::bool(true));
    assert_code(&net, Code::IrBranchpointLabel);
}

#[test]
fn plp0315_dead_branchpoint() {
    let (mut net, p) = base();
    net.automaton_mut(p)
        .unwrap()
        .add_branchpoint(Branchpoint::new());
    assert_code(&net, Code::IrDeadBranchpoint);
}

#[test]
fn plp0316_missing_rate() {
    let (mut net, p) = base();
    let a = net.automaton_mut(p).unwrap();
    let l = a.location_mut(LocationId(0)).unwrap();
    l.rate = None;
    // Still bounded by its invariant: fine.
    assert!(net.validate().is_empty(), "{}", net.validate());
    let a = net.automaton_mut(p).unwrap();
    a.location_mut(LocationId(0)).unwrap().invariant = None;
    assert_code(&net, Code::IrMissingRate);
    // Urgent locations need none; nor do locations without outgoing edges.
    let a = net.automaton_mut(p).unwrap();
    a.location_mut(LocationId(0)).unwrap().kind = LocationKind::Urgent;
    a.add_location(Location::normal("sink"));
    assert!(net.validate().is_empty(), "{}", net.validate());
}

#[test]
fn plp0317_invalid_rate() {
    let (mut net, p) = base();
    net.automaton_mut(p)
        .unwrap()
        .location_mut(LocationId(0))
        .unwrap()
        .rate = Some(Rate::new(1, 0));
    assert_code(&net, Code::IrInvalidRate);
}

#[test]
fn plp0318_invalid_sync() {
    let (mut net, p) = base();
    let start = net.add_channel_array("start", 3);
    first_edge(&mut net, p).sync = Some(Sync::send(start));
    assert_code(&net, Code::IrInvalidSync);
    let (mut net, p) = base();
    let go = net.channel("go").unwrap();
    first_edge(&mut net, p).sync = Some(Sync::send(go).at(Expr::int(0)));
    assert_code(&net, Code::IrInvalidSync);
    // A variable index is fine.
    let (mut net, p) = base();
    let start = net.add_channel_array("start", 11);
    let n = net.var("n").unwrap();
    first_edge(&mut net, p).sync = Some(Sync::send(start).at(Expr::var(n)));
    assert!(net.validate().is_empty(), "{}", net.validate());
}

#[test]
fn plp0319_strict_invariant_is_a_warning() {
    let (mut net, p) = base();
    let x = net.clock("x").unwrap();
    net.automaton_mut(p)
        .unwrap()
        .location_mut(LocationId(0))
        .unwrap()
        .invariant = Some(Expr::clock(x).lt(Expr::int(5)));
    assert_code(&net, Code::IrStrictInvariant);
    let d = net.validate();
    assert!(!d.has_errors());
    assert!(d.iter().all(|x| x.severity == Severity::Warning));
}

#[test]
fn plp0320_foreign_clock() {
    let (mut net, p) = base();
    let q = net.add_automaton("Q", Origin::Other(String::new()));
    let z = net.add_clock_owned("z", q);
    first_edge(&mut net, p).updates.push(Update::reset(z));
    assert_code(&net, Code::IrForeignClock);
    // Unowned clocks are shared.
    let (mut net, p) = base();
    let g = net.add_clock("global_time");
    first_edge(&mut net, p).updates.push(Update::reset(g));
    assert!(net.validate().is_empty(), "{}", net.validate());
}

#[test]
fn every_ir_code_has_a_test() {
    // Keep this list in sync with the tests above (one per code).
    let tested = [
        Code::IrInvalidName,
        Code::IrDuplicateName,
        Code::IrDanglingId,
        Code::IrMissingInitial,
        Code::IrTypeMismatch,
        Code::IrMisplacedClock,
        Code::IrClockDisjunction,
        Code::IrInvalidInvariant,
        Code::IrMisplacedRandom,
        Code::IrInvalidDeclaration,
        Code::IrValueOutOfRange,
        Code::IrNumberRange,
        Code::IrInvalidWeight,
        Code::IrBranchpointLabel,
        Code::IrDeadBranchpoint,
        Code::IrMissingRate,
        Code::IrInvalidRate,
        Code::IrInvalidSync,
        Code::IrStrictInvariant,
        Code::IrForeignClock,
    ];
    let ir_codes: Vec<Code> = Code::ALL
        .iter()
        .copied()
        .filter(|c| c.as_str().starts_with("PLP03"))
        .collect();
    assert_eq!(ir_codes, tested);
}

#[test]
fn diagnostics_point_at_the_element() {
    let (mut net, p) = base();
    let x = net.clock("x").unwrap();
    net.automaton_mut(p)
        .unwrap()
        .edge_mut(EdgeId(0))
        .unwrap()
        .guard = Some(Expr::clock(x).ge(Expr::int(1)).not());
    let d = net.validate();
    let text = d.to_string();
    assert!(
        text.contains("--> automaton `P` › edges[0] › guard"),
        "{text}"
    );
    assert!(text.contains("error[PLP0307]"), "{text}");
}

// ── guard decomposition ─────────────────────────────────────────────────

#[test]
fn guard_decomposition() {
    let mut net = Network::new();
    let t = net.add_clock("t");
    let u = net.add_clock("u");
    let n = net.add_int("n", 0, 9, 0);
    let d = net.add_double("d", 0.0);
    let c = |e: &Expr| split_guard(e, &net).unwrap();
    let cc = |lhs, rhs, strict, bound: Expr| ClockConstraint {
        lhs,
        rhs,
        strict,
        bound,
    };

    // 5 <= t  ⇒  0 - t <= -5
    assert_eq!(
        c(&Expr::int(5).le(Expr::clock(t))).clocks,
        vec![cc(None, Some(t), false, Expr::int(-5))]
    );
    // t > n  ⇒  0 - t < -n
    assert_eq!(
        c(&Expr::clock(t).gt(Expr::var(n))).clocks,
        vec![cc(None, Some(t), true, -Expr::var(n))]
    );
    // t == 3  ⇒  t <= 3 and -t <= -3
    assert_eq!(
        c(&Expr::clock(t).equals(Expr::int(3))).clocks,
        vec![
            cc(Some(t), None, false, Expr::int(3)),
            cc(None, Some(t), false, Expr::int(-3)),
        ]
    );
    // t < u  ⇒  t - u < 0
    assert_eq!(
        c(&Expr::clock(t).lt(Expr::clock(u))).clocks,
        vec![cc(Some(t), Some(u), true, Expr::int(0))]
    );
    // t - u >= 2  ⇒  u - t <= -2
    assert_eq!(
        c(&(Expr::clock(t) - Expr::clock(u)).ge(Expr::int(2))).clocks,
        vec![cc(Some(u), Some(t), false, Expr::int(-2))]
    );
    // t <= d (SMC: double bound)
    assert_eq!(
        c(&Expr::clock(t).le(Expr::var(d))).clocks,
        vec![cc(Some(t), None, false, Expr::var(d))]
    );
    // Nested conjunctions, data parts kept in order.
    let g = Expr::var(n)
        .gt(Expr::int(0))
        .and(
            Expr::clock(t)
                .le(Expr::int(4))
                .and(Expr::var(n).lt(Expr::int(5))),
        )
        .and(Expr::clock(u).ge(Expr::int(1)));
    let parts = c(&g);
    assert_eq!(
        parts
            .clocks
            .iter()
            .map(|k| k.to_uppaal(&net))
            .collect::<Vec<_>>(),
        ["t <= 4", "-u <= -1"]
    );
    assert_eq!(parts.data.unwrap().to_uppaal(&net), "n > 0 && n < 5");
    // Clock-free guard: no clock constraints.
    let parts = c(&Expr::var(n).equals(Expr::int(1)));
    assert!(parts.clocks.is_empty());
    assert!(parts.data.is_some());
    // Errors.
    let e = |g: Expr| split_guard(&g, &net).unwrap_err().code;
    assert_eq!(
        e(Expr::cond(
            Expr::bool(true),
            Expr::clock(t).le(Expr::int(1)),
            Expr::bool(false)
        )),
        Code::IrClockDisjunction
    );
    assert_eq!(
        e(Expr::clock(t).le(Expr::clock(u) + Expr::int(1))),
        Code::IrMisplacedClock
    );
    assert_eq!(e(Expr::clock(t)), Code::IrMisplacedClock);
    assert_eq!(e(Expr::var(n)), Code::IrTypeMismatch);

    // Invariants.
    let inv = Expr::clock(t)
        .le(Expr::int(10))
        .and(Expr::int(7).gt(Expr::clock(u)));
    let b = invariant_bounds(&inv, &net).unwrap();
    assert_eq!(
        b,
        vec![
            cc(Some(t), None, false, Expr::int(10)),
            cc(Some(u), None, true, Expr::int(7)),
        ]
    );
}

// ── evaluation vs printing (property test) ──────────────────────────────

/// A tiny parser for printed IR expressions over ints and the variables
/// `a`, `b`, `c`, following C/UPPAAL precedence independently of the printer.
mod reparse {
    use super::super::{BinOp, Expr, UnOp, VarId};

    pub struct P<'s> {
        t: Vec<&'s str>,
        i: usize,
    }

    fn tokens(s: &str) -> Vec<&str> {
        let mut out = Vec::new();
        let b = s.as_bytes();
        let mut i = 0;
        while i < b.len() {
            let c = b[i];
            if c == b' ' {
                i += 1;
                continue;
            }
            let start = i;
            if c.is_ascii_alphanumeric() || c == b'_' {
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                    i += 1;
                }
            } else {
                let two = s.get(i..i + 2).unwrap_or("");
                i += if ["<=", ">=", "==", "!=", "&&", "||"].contains(&two) {
                    2
                } else {
                    1
                };
            }
            out.push(&s[start..i]);
        }
        out
    }

    impl<'s> P<'s> {
        pub fn parse(s: &'s str) -> Expr {
            let mut p = P { t: tokens(s), i: 0 };
            let e = p.cond();
            assert_eq!(p.i, p.t.len(), "trailing tokens in {s}");
            e
        }
        fn peek(&self) -> &'s str {
            self.t.get(self.i).copied().unwrap_or("")
        }
        fn next(&mut self) -> &'s str {
            let t = self.peek();
            self.i += 1;
            t
        }
        fn cond(&mut self) -> Expr {
            let c = self.binary(0);
            if self.peek() == "?" {
                self.next();
                let a = self.cond();
                assert_eq!(self.next(), ":");
                let b = self.cond();
                return Expr::cond(c, a, b);
            }
            c
        }
        fn binary(&mut self, level: usize) -> Expr {
            const LEVELS: &[&[(&str, BinOp)]] = &[
                &[("||", BinOp::Or)],
                &[("&&", BinOp::And)],
                &[("==", BinOp::Eq), ("!=", BinOp::Ne)],
                &[
                    ("<", BinOp::Lt),
                    ("<=", BinOp::Le),
                    (">=", BinOp::Ge),
                    (">", BinOp::Gt),
                ],
                &[("+", BinOp::Add), ("-", BinOp::Sub)],
                &[("*", BinOp::Mul), ("/", BinOp::Div), ("%", BinOp::Mod)],
            ];
            if level == LEVELS.len() {
                return self.unary();
            }
            let mut l = self.binary(level + 1);
            while let Some((_, op)) = LEVELS[level].iter().find(|(s, _)| *s == self.peek()) {
                self.next();
                let r = self.binary(level + 1);
                l = Expr::binary(*op, l, r);
            }
            l
        }
        fn unary(&mut self) -> Expr {
            match self.peek() {
                "-" => {
                    self.next();
                    Expr::Unary(UnOp::Neg, Box::new(self.unary()))
                }
                "!" => {
                    self.next();
                    Expr::Unary(UnOp::Not, Box::new(self.unary()))
                }
                "(" => {
                    self.next();
                    let e = self.cond();
                    assert_eq!(self.next(), ")");
                    e
                }
                "true" => {
                    self.next();
                    Expr::Bool(true)
                }
                "false" => {
                    self.next();
                    Expr::Bool(false)
                }
                "a" | "b" | "c" => {
                    let v = match self.next() {
                        "a" => 0,
                        "b" => 1,
                        _ => 2,
                    };
                    Expr::Var(VarId(v))
                }
                t => {
                    self.next();
                    Expr::Int(t.parse().unwrap_or_else(|_| panic!("token {t}")))
                }
            }
        }
    }
}

mod prop {
    use super::super::eval::{self, Layout, NoRandom};
    use super::super::{BinOp, Expr, Network, UnOp, VarId};
    use super::reparse::P;
    use proptest::prelude::*;

    fn leaf() -> impl Strategy<Value = Expr> {
        prop_oneof![
            (-30i64..30).prop_map(Expr::Int),
            Just(Expr::Int(i64::from(i32::MIN))),
            any::<bool>().prop_map(Expr::Bool),
            (0u32..3).prop_map(|v| Expr::Var(VarId(v))),
        ]
    }

    fn op() -> impl Strategy<Value = BinOp> {
        prop_oneof![
            Just(BinOp::Add),
            Just(BinOp::Sub),
            Just(BinOp::Mul),
            Just(BinOp::Div),
            Just(BinOp::Mod),
            Just(BinOp::Lt),
            Just(BinOp::Le),
            Just(BinOp::Eq),
            Just(BinOp::Ne),
            Just(BinOp::Ge),
            Just(BinOp::Gt),
            Just(BinOp::And),
            Just(BinOp::Or),
        ]
    }

    fn expr() -> impl Strategy<Value = Expr> {
        leaf().prop_recursive(6, 64, 3, |inner| {
            prop_oneof![
                (op(), inner.clone(), inner.clone()).prop_map(|(o, l, r)| Expr::binary(o, l, r)),
                inner
                    .clone()
                    .prop_map(|e| Expr::Unary(UnOp::Neg, Box::new(e))),
                inner
                    .clone()
                    .prop_map(|e| Expr::Unary(UnOp::Not, Box::new(e))),
                (inner.clone(), inner.clone(), inner).prop_map(|(c, a, b)| Expr::cond(c, a, b)),
            ]
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]
        /// Printing is deterministic, and the printed text, re-parsed with C
        /// precedence, evaluates exactly like the tree it was printed from
        /// (dynamically typed evaluation, bools as 0/1; errors must agree too).
        #[test]
        fn printing_preserves_evaluation(e in expr(), a in -5i64..5, b in -5i64..5, c in -5i64..5) {
            let mut net = Network::new();
            net.add_int("a", -5, 5, 0);
            net.add_int("b", -5, 5, 0);
            net.add_int("c", -5, 5, 0);
            let text = e.to_uppaal(&net);
            prop_assert_eq!(&text, &e.to_uppaal(&net));
            let back = P::parse(&text);
            let layout = Layout::new(&net);
            let ints = [a, b, c];
            let env = layout.env(&ints, &[]);
            let v1 = eval::eval(&e, &env, &mut NoRandom);
            let v2 = eval::eval(&back, &env, &mut NoRandom);
            prop_assert_eq!(v1, v2, "printed as {}", text);
            // Printing the re-parsed tree gives the same text (a fixpoint), except
            // that `i32::MIN` is printed as a parenthesised subtraction.
            if !text.contains("2147483647") {
                prop_assert_eq!(back.to_uppaal(&net), text);
            }
        }
    }
}

// ── size ────────────────────────────────────────────────────────────────

#[test]
fn builds_100k_automata_linearly() {
    const N: usize = 100_000;
    let mut net = Network::new();
    let start = net.add_channel_array("start", N as u32);
    let done = net.add_channel_array("done", N as u32);
    for i in 0..N {
        let name = format!("plp{i}");
        let id = net.next_automaton_id();
        let clock = net.add_clock_owned(format!("t_{name}"), id);
        let running = net.add_bool(format!("running_{name}"), false);
        let mut a = Automaton::new(name.clone(), Origin::Plp { name });
        let wait = a.add_location(
            Location::normal("wait")
                .with_rate(Rate::new(1, 1))
                .with_origin(LocationOrigin::role("wait")),
        );
        let main = a.add_location(
            Location::normal("main").with_invariant(Expr::clock(clock).le(Expr::int(100))),
        );
        let bp = a.add_branchpoint(Branchpoint::new());
        a.set_initial(wait);
        let idx = Expr::int(i as i64);
        a.add_edge(Edge::new(wait, bp).with_sync(Sync::recv(start).at(idx.clone())));
        a.add_edge(
            Edge::new(bp, main)
                .with_weight(999)
                .with_update(Update::reset(clock))
                .with_update(Update::assign(running, Expr::bool(true))),
        );
        a.add_edge(Edge::new(bp, wait).with_weight(1));
        a.add_edge(
            Edge::new(main, wait)
                .with_guard(Expr::clock(clock).ge(Expr::int(10)))
                .with_sync(Sync::send(done).at(idx))
                .with_update(Update::assign(running, Expr::bool(false))),
        );
        let got = net.push_automaton(a);
        assert_eq!(got, id);
    }
    let s = net.stats();
    assert_eq!(
        (s.automata, s.locations, s.edges, s.clocks, s.variables),
        (N, 2 * N, 4 * N, N, N)
    );
    let d = net.validate();
    assert!(
        d.is_empty(),
        "{}",
        d.iter()
            .take(3)
            .map(|d| d.to_string())
            .collect::<Vec<_>>()
            .join("\n")
    );
    assert_eq!(net.automaton_id("plp99999"), Some(AutomatonId(99_999)));
    assert_eq!(net.var("running_plp12345"), Some(VarId(12_345)));
    assert_eq!(net.clocks_by_owner()[777], vec![ClockId(777)]);
    let layout = Layout::new(&net);
    assert_eq!(layout.int_store_len(), N);
    assert_eq!(layout.channel_count(), 2 * N);
    let mut sink = std::io::sink();
    print::write_declarations_io(&mut sink, &net).unwrap();
}

#[test]
fn eval_reads_the_layout() {
    let mut net = Network::new();
    let k = net.add_const("k", 4);
    let x = net.add_int("x", 0, 10, 3);
    let d = net.add_double("d", 0.5);
    let arr = net.add_int_array("arr", 0, 9, vec![5, 6, 7]);
    let b = net.add_bool("b", true);
    let layout = Layout::new(&net);
    let store = layout.initial_store(&net);
    assert_eq!(store.ints, vec![3, 5, 6, 7, 1]);
    assert_eq!(store.doubles, vec![0.5]);
    let env = layout.env(&store.ints, &store.doubles);
    let e = Expr::elem(arr, Expr::var(x) - Expr::int(1)) * Expr::constant(k);
    assert_eq!(eval::eval(&e, &env, &mut NoRandom), Ok(Value::Int(28)));
    let e = Expr::cond(Expr::var(b), Expr::var(d) + Expr::var(x), Expr::int(0));
    assert_eq!(eval::eval(&e, &env, &mut NoRandom), Ok(Value::Double(3.5)));
    assert_eq!(
        eval::eval(&Expr::var(b).not(), &env, &mut NoRandom),
        Ok(Value::Int(0))
    );
}

#[test]
fn an_empty_network_adopts_the_table_of_automata_it_is_given() {
    let other = |n: String| Automaton::new(n, Origin::Other(String::new()));
    let mut table = Vec::with_capacity(1000);
    table.extend((0..900).map(|i| other(format!("A{i}"))));
    let at = table.as_ptr();
    let mut net = Network::new();
    assert_eq!(net.extend_automata(table).index(), 0);
    // Not copied: the same allocation, with the room left for 100 more.
    assert_eq!(net.automata().as_ptr(), at);
    assert_eq!(net.automata.capacity(), 1000);
    // Later batches are appended (and indexed) as before.
    let next = net.extend_automata((900..1100).map(|i| other(format!("A{i}"))).collect());
    assert_eq!(next.index(), 900);
    assert_eq!(net.automata().len(), 1100);
    for i in [0, 899, 900, 1099] {
        assert_eq!(
            net.automaton_id(&format!("A{i}")).map(|a| a.index()),
            Some(i)
        );
    }
}

#[test]
fn trimmed_declaration_tables_keep_their_entries_without_spare_room() {
    let mut net = Network::new();
    net.reserve_declarations(1000, 1000, 1000);
    for i in 0..600 {
        net.add_int(format!("v{i}"), 0, 3, 0);
        net.add_clock(format!("t{i}"));
        net.add_channel(format!("c{i}"));
    }
    let before = net.clone();
    net.trim_declarations();
    assert_eq!(net, before);
    assert_eq!(
        (
            net.vars.capacity(),
            net.clocks.capacity(),
            net.channels.capacity()
        ),
        (600, 600, 600)
    );
    assert_eq!(net.var("v599"), Some(VarId(599)));
    assert_eq!(net.channel("c0"), Some(ChannelId(0)));
}

/// A network with globals for [`alike_automaton`]s: `x`, `y` of one range,
/// `w` of another; clocks `c0` (owned by automaton 0), `c1` (owned by
/// automaton 1), `c2` (global); channels `go0`, `go1`; constant `k`.
fn alike_globals() -> Network {
    let mut net = Network::new();
    net.add_int("x", 0, 3, 0);
    net.add_int("y", 0, 3, 1);
    net.add_int("w", 0, 9, 0);
    net.add_automaton("A0", Origin::Other(String::new()));
    net.add_automaton("A1", Origin::Other(String::new()));
    net.add_clock_owned("c0", AutomatonId(0));
    net.add_clock_owned("c1", AutomatonId(1));
    net.add_clock("c2");
    net.add_channel("go0");
    net.add_channel("go1");
    net.add_const("k", 5);
    net
}

/// An automaton reading `guard_var == literal`, setting `set_var`, waiting
/// on `clock` and sending on `chan`.
fn alike_automaton(
    name: &str,
    (guard_var, set_var): (VarId, VarId),
    clock: ClockId,
    chan: ChannelId,
    literal: i64,
) -> Automaton {
    let mut a = Automaton::new(name, Origin::Other(String::new()));
    let l0 = a.add_location(
        Location::normal("wait")
            .with_invariant(Expr::clock(clock).le(Expr::constant(ConstId(0))))
            .with_origin(LocationOrigin::role("wait").with_element("e")),
    );
    let l1 = a.add_location(Location::committed("done"));
    let b = a.add_branchpoint(Branchpoint::new());
    a.set_initial(l0);
    a.add_edge(
        Edge::new(l0, b)
            .with_guard(Expr::var(guard_var).equals(Expr::int(literal)))
            .with_sync(Sync::send(chan))
            .with_update(Update::assign(set_var, Expr::var(set_var) + Expr::int(1))),
    );
    a.add_edge(
        Edge::new(b, l1)
            .with_weight(3)
            .with_update(Update::reset(clock)),
    );
    a.add_edge(Edge::new(b, l0).with_weight(1));
    a
}

fn deep_copy(a: &Automaton) -> Automaton {
    serde_json::from_str(&serde_json::to_string(a).unwrap()).unwrap()
}

#[test]
fn alike_finds_the_renaming_of_the_globals_and_nothing_else() {
    let net = alike_globals();
    let (x, y, w) = (VarId(0), VarId(1), VarId(2));
    let ids = (AutomatonId(0), AutomatonId(1));
    let a = alike_automaton("A0", (x, x), ClockId(0), ChannelId(0), 1);
    let b = alike_automaton("A1", (y, y), ClockId(1), ChannelId(1), 1);
    let r = alike(&net, &a, ids.0, &b, ids.1).expect("alike");
    // In the order the base first refers to them: invariant, guard, sync.
    assert_eq!(
        r.pairs(),
        &[
            (GlobalName::Clock(ClockId(0)), GlobalName::Clock(ClockId(1))),
            (GlobalName::Var(x), GlobalName::Var(y)),
            (
                GlobalName::Channel(ChannelId(0)),
                GlobalName::Channel(ChannelId(1))
            ),
        ]
    );
    // Each automaton's own clock: the owners must follow the ids.
    assert!(alike(&net, &a, ids.0, &b, AutomatonId(7)).is_none());
    // An own clock against a global one.
    let g = alike_automaton("G", (y, y), ClockId(2), ChannelId(1), 1);
    assert!(alike(&net, &a, ids.0, &g, ids.1).is_none());
    // Another range.
    let c = alike_automaton("C", (w, w), ClockId(1), ChannelId(1), 1);
    assert!(alike(&net, &a, ids.0, &c, ids.1).is_none());
    // Another literal.
    let d = alike_automaton("D", (y, y), ClockId(1), ChannelId(1), 2);
    assert!(alike(&net, &a, ids.0, &d, ids.1).is_none());
    // Not one to one: two globals of one for one of the other, either way.
    let two = alike_automaton("T", (x, y), ClockId(0), ChannelId(0), 1);
    let one = alike_automaton("O", (y, y), ClockId(1), ChannelId(1), 1);
    assert!(alike(&net, &two, ids.0, &one, ids.1).is_none());
    assert!(alike(&net, &one, ids.1, &two, ids.0).is_none());
    // Names and kinds of locations, weights and origin roles must be equal.
    let mut e = deep_copy(&b);
    e.location_mut(LocationId(1)).unwrap().origin = LocationOrigin::role("other");
    assert!(alike(&net, &a, ids.0, &e, ids.1).is_none());
    let mut f = deep_copy(&b);
    f.edge_mut(EdgeId(1)).unwrap().weight = Some(4);
    assert!(alike(&net, &a, ids.0, &f, ids.1).is_none());
    // Itself, with every global kept.
    let same = alike(&net, &a, ids.0, &deep_copy(&a), ids.0).expect("itself");
    assert!(same.pairs().iter().all(|(p, q)| p == q));
}

#[test]
fn an_instance_reads_writes_and_changes_as_the_automaton_it_stands_for() {
    let net = alike_globals();
    let ids = (AutomatonId(0), AutomatonId(1));
    let mut a = alike_automaton("A0", (VarId(0), VarId(0)), ClockId(0), ChannelId(0), 1);
    let mut b = alike_automaton("A1", (VarId(1), VarId(1)), ClockId(1), ChannelId(1), 1);
    let (a_before, b_before) = (deep_copy(&a), deep_copy(&b));
    let r = alike(&net, &a, ids.0, &b, ids.1).expect("alike");
    b.share_tables_of(&a, ids.0, r);
    assert_eq!(b.instance_of().map(|(base, _)| base), Some(ids.0));
    // Read without building the renamed tables.
    assert_eq!(b.location_names().collect::<Vec<_>>(), ["wait", "done"]);
    assert_eq!(
        (b.location_count(), b.branchpoint_count(), b.edge_count()),
        (2, 1, 3)
    );
    assert_eq!(b.location_by_name("done"), Some(LocationId(1)));
    assert_eq!(b.node_name(Node::Location(LocationId(0))), "wait");
    // Read in full: the automaton it stands for, field by field and as JSON.
    assert_eq!(b, b_before);
    assert_eq!(b.edges(), b_before.edges());
    assert_eq!(
        serde_json::to_string(&b).unwrap(),
        serde_json::to_string(&b_before).unwrap()
    );
    // Changing the base leaves the instance as it was, and the other way round.
    let mut c = alike_automaton("A1", (VarId(1), VarId(1)), ClockId(1), ChannelId(1), 1);
    c.share_tables_of(&a, ids.0, alike(&net, &a, ids.0, &c, ids.1).unwrap());
    a.edge_mut(EdgeId(1)).unwrap().weight = Some(9);
    assert_eq!(c, b_before);
    assert_eq!(a.edges()[1].weight, Some(9));
    b.add_location(Location::normal("extra"));
    assert!(b.instance_of().is_none());
    assert_eq!(b.location_count(), 3);
    assert_eq!(&b.locations()[..2], b_before.locations());
    assert_eq!(a.locations(), a_before.locations());
    // An instance is not a base.
    let mut d = alike_automaton("A1", (VarId(1), VarId(1)), ClockId(1), ChannelId(1), 1);
    let r = alike(&net, &c, ids.1, &d, ids.1).unwrap();
    d.share_tables_of(&c, ids.1, r);
    assert!(d.instance_of().is_none());
}

#[test]
fn an_instance_of_a_faulty_base_gets_the_diagnostics_it_would_have_on_its_own() {
    // The base's edge refers to a location that does not exist.
    let fault = |a: &mut Automaton| a.add_edge(Edge::new(LocationId(0), LocationId(9)));
    let build = |share: bool| {
        let mut net = alike_globals();
        let mut a = alike_automaton("A0", (VarId(0), VarId(0)), ClockId(0), ChannelId(0), 1);
        let mut b = alike_automaton("A1", (VarId(1), VarId(1)), ClockId(1), ChannelId(1), 1);
        fault(&mut a);
        fault(&mut b);
        if share {
            let r = alike(&net, &a, AutomatonId(0), &b, AutomatonId(1)).expect("alike");
            b.share_tables_of(&a, AutomatonId(0), r);
        }
        *net.automaton_mut(AutomatonId(0)).unwrap() = a;
        *net.automaton_mut(AutomatonId(1)).unwrap() = b;
        net
    };
    let (shared, plain) = (build(true), build(false));
    assert!(shared.automata()[1].instance_of().is_some());
    let found = shared.validate();
    assert_eq!(found, plain.validate());
    // One for each automaton, each at its own.
    let paths: Vec<String> = found.iter().map(|d| d.path.to_string()).collect();
    assert_eq!(paths.len(), 2, "{paths:?}");
    assert!(
        paths[0].contains("A0") && paths[1].contains("A1"),
        "{paths:?}"
    );
    // A clean base: its instance is not read at all, and nothing is found.
    let mut net = alike_globals();
    let a = alike_automaton("A0", (VarId(0), VarId(0)), ClockId(0), ChannelId(0), 1);
    let mut b = alike_automaton("A1", (VarId(1), VarId(1)), ClockId(1), ChannelId(1), 1);
    b.share_tables_of(
        &a,
        AutomatonId(0),
        alike(&net, &a, AutomatonId(0), &b, AutomatonId(1)).unwrap(),
    );
    *net.automaton_mut(AutomatonId(0)).unwrap() = a;
    *net.automaton_mut(AutomatonId(1)).unwrap() = b;
    assert!(net.validate().iter().all(|d| d.severity != Severity::Error));
}

#[test]
fn origin_elements_are_renamed_one_way_consistently() {
    let net = alike_globals();
    let ids = (AutomatonId(0), AutomatonId(1));
    let with_elements = |name: &str, v: u32, elements: [Option<&str>; 2]| {
        let mut a = alike_automaton(name, (VarId(v), VarId(v)), ClockId(v), ChannelId(v), 1);
        for (i, e) in elements.into_iter().enumerate() {
            let l = a.location_mut(LocationId(i as u32)).unwrap();
            l.origin = match e {
                Some(e) => LocationOrigin::role("run").with_element(e),
                None => LocationOrigin::role("run"),
            };
        }
        a
    };
    let a = with_elements("A0", 0, [Some("p"), Some("p")]);
    // Another element in both places: alike, renaming the element.
    let mut b = with_elements("A1", 1, [Some("q"), Some("q")]);
    let b_before = deep_copy(&b);
    let r = alike(&net, &a, ids.0, &b, ids.1).expect("alike");
    assert!(r.renames_elements());
    assert_eq!(r.element("p"), "q");
    b.share_tables_of(&a, ids.0, r);
    assert!(b.instance_of().is_some());
    let own = b.standalone();
    assert!(own.instance_of().is_none());
    assert_eq!(own.locations()[0].origin.element.as_deref(), Some("q"));
    assert_eq!(*own, b_before);
    // The copy was not kept: the instance builds its tables when read.
    assert_eq!(b, b_before);
    assert!(matches!(b.standalone(), std::borrow::Cow::Borrowed(_)));
    // The same element: nothing to rename.
    let same = alike(
        &net,
        &a,
        ids.0,
        &with_elements("A1", 1, [Some("p"); 2]),
        ids.1,
    );
    assert!(!same.expect("alike").renames_elements());
    // `p` cannot stand for `q` in one place and for `r` in the other.
    let split = with_elements("A1", 1, [Some("q"), Some("r")]);
    assert!(alike(&net, &a, ids.0, &split, ids.1).is_none());
    // An element against none.
    let none = with_elements("A1", 1, [Some("q"), None]);
    assert!(alike(&net, &a, ids.0, &none, ids.1).is_none());
    assert!(alike(&net, &none, ids.1, &a, ids.0).is_none());
}

#[test]
fn alike_classes_join_bases_and_compose_their_renamings() {
    let mut net = Network::new();
    let v: Vec<VarId> = (0..5)
        .map(|i| net.add_int(format!("v{i}"), 0, 3, 0))
        .collect();
    let t: Vec<ClockId> = (0..5).map(|i| net.add_clock(format!("t{i}"))).collect();
    let go: Vec<ChannelId> = (0..5).map(|i| net.add_channel(format!("go{i}"))).collect();
    net.add_const("k", 5);
    let make =
        |i: usize, literal| alike_automaton(&format!("A{i}"), (v[i], v[i]), t[i], go[i], literal);
    // 0 and 1 are bases (of different chunks, say), 2 an instance of 1,
    // 3 another literal, 4 an instance of 0 whose origin names another element.
    let a0 = make(0, 1);
    let a1 = make(1, 1);
    let mut a2 = make(2, 1);
    let r = alike(&net, &a1, AutomatonId(1), &a2, AutomatonId(2)).expect("alike");
    a2.share_tables_of(&a1, AutomatonId(1), r);
    let a3 = make(3, 2);
    let mut a4 = make(4, 1);
    a4.location_mut(LocationId(0)).expect("exists").origin =
        LocationOrigin::role("wait").with_element("f");
    let r = alike(&net, &a0, AutomatonId(0), &a4, AutomatonId(4)).expect("alike");
    a4.share_tables_of(&a0, AutomatonId(0), r);
    for a in [a0, a1, a2, a3, a4] {
        net.push_automaton(a);
    }
    let classes = net.alike_classes();
    let members: Vec<Vec<u32>> = classes
        .iter()
        .map(|c| c.members().iter().map(|m| m.0).collect())
        .collect();
    assert_eq!(members, vec![vec![0, 1, 2, 4], vec![3]]);
    let c = &classes[0];
    // Member 2 (an instance of base 1, which is alike to 0): 0's globals
    // renamed twice.
    for (k, i) in [(0, 0), (1, 1), (2, 2), (3, 4)] {
        assert_eq!(c.global(k, GlobalName::Var(v[0])), GlobalName::Var(v[i]));
        assert_eq!(
            c.global(k, GlobalName::Clock(t[0])),
            GlobalName::Clock(t[i])
        );
        assert_eq!(
            c.global(k, GlobalName::Channel(go[0])),
            GlobalName::Channel(go[i])
        );
    }
    // A global the class does not use is left alone.
    assert_eq!(c.global(2, GlobalName::Var(v[3])), GlobalName::Var(v[3]));
    assert_eq!(c.element(3, "e"), "f");
    assert_eq!(c.element(2, "e"), "e");
    assert!(c.renames_elements(3) && !c.renames_elements(2));
}
