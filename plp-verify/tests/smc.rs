//! Statistical model checking against exact ground truth, with fixed seeds:
//! every test asserts that the analytic value lies inside the reported
//! interval (or that the test decides the right way).

#![allow(clippy::unwrap_used)]

use plp_core::Code;
use plp_core::ir::*;
use plp_verify::{Checker, Details, RunEnd, fixtures, simulate};

fn inside(r: &plp_verify::CheckResult, exact: f64) {
    assert!(
        r.interval.0 <= exact && exact <= r.interval.1,
        "exact {exact} outside the interval:\n{r}"
    );
}

fn other() -> Origin {
    Origin::Other(String::new())
}

/// `P`: `work` (invariant t <= b) --t >= a--> `done`.
fn uniform(a_: i64, b: i64) -> Network {
    let mut net = Network::new();
    let t = net.add_clock("t");
    let p = net.add_automaton("P", other());
    net.set_clock_owner(t, p);
    let a = net.automaton_mut(p).unwrap();
    let w =
        a.add_location(Location::normal("work").with_invariant(Expr::clock(t).le(Expr::int(b))));
    let d = a.add_location(Location::normal("done"));
    a.set_initial(w);
    a.add_edge(Edge::new(w, d).with_guard(Expr::clock(t).ge(Expr::int(a_))));
    net
}

/// Two automata racing with exponential rates; the first sets `winner`.
fn race(ra: Rate, rb: Rate) -> Network {
    let mut net = Network::new();
    let winner = net.add_int("winner", 0, 2, 0);
    for (name, rate, id) in [("Pa", ra, 1), ("Pb", rb, 2)] {
        let p = net.add_automaton(name, other());
        let a = net.automaton_mut(p).unwrap();
        let w = a.add_location(Location::normal("wait").with_rate(rate));
        let d = a.add_location(Location::normal("won"));
        a.set_initial(w);
        a.add_edge(
            Edge::new(w, d)
                .with_guard(Expr::var(winner).equals(Expr::int(0)))
                .with_update(Update::assign(winner, Expr::int(id))),
        );
    }
    net
}

/// Bernoulli(weight / total) decided at time 1.
fn bernoulli(yes: u64, no: u64) -> Network {
    let mut net = Network::new();
    let t = net.add_clock("t");
    let p = net.add_automaton("B", other());
    net.set_clock_owner(t, p);
    let a = net.automaton_mut(p).unwrap();
    let s = a.add_location(Location::normal("s").with_invariant(Expr::clock(t).le(Expr::int(1))));
    let y = a.add_location(Location::normal("yes"));
    let n = a.add_location(Location::normal("no"));
    let bp = a.add_branchpoint(Branchpoint::new());
    a.set_initial(s);
    a.add_edge(Edge::new(s, bp).with_guard(Expr::clock(t).ge(Expr::int(1))));
    a.add_edge(Edge::new(bp, y).with_weight(yes));
    a.add_edge(Edge::new(bp, n).with_weight(no));
    net
}

#[test]
fn chain_of_10_and_700() {
    let net = fixtures::chain(10, 999, 1);
    let r = Checker::new(&net)
        .seed(11)
        .epsilon(0.01)
        .check_str(&fixtures::chain_query(10))
        .unwrap();
    inside(&r, 0.999f64.powi(10));
    assert!(r.runs > 72, "{r}");

    let net = fixtures::chain(700, 999, 1);
    let r = Checker::new(&net)
        .seed(12)
        .check_str(&fixtures::chain_query(700))
        .unwrap();
    inside(&r, 0.999f64.powi(700));
    assert!((380..=411).contains(&r.runs), "{r}");
    assert!(r.transitions > 100_000, "{r}");
    assert!(r.warnings.is_empty(), "{r}");
}

#[test]
fn uniform_delay_under_a_time_bound() {
    let net = uniform(2, 6);
    let r = Checker::new(&net)
        .seed(5)
        .epsilon(0.01)
        .check_str("Pr[<=3](<> P.done)")
        .unwrap();
    inside(&r, 0.25);
    // The same with a clock bound (t is never reset) and a fixed run count.
    let r = Checker::new(&net)
        .seed(5)
        .check_str("Pr[t<=3; 4000](<> P.done)")
        .unwrap();
    assert_eq!(r.runs, 4000);
    inside(&r, 0.25);
    // Before the window opens nothing can happen.
    let r = Checker::new(&net)
        .check_str("Pr[<=1.5](<> P.done)")
        .unwrap();
    assert_eq!((r.successes, r.runs), (0, 72));
    assert!(
        r.warnings.iter().any(|w| w.code == Code::VacuousPredicate),
        "{r}"
    );
}

#[test]
fn exponential_delay_with_a_rational_rate() {
    let mut net = Network::new();
    let p = net.add_automaton("P", other());
    let a = net.automaton_mut(p).unwrap();
    let w = a.add_location(Location::normal("wait").with_rate(Rate::new(3, 10)));
    let d = a.add_location(Location::normal("done"));
    a.set_initial(w);
    a.add_edge(Edge::new(w, d));
    let r = Checker::new(&net)
        .seed(9)
        .epsilon(0.01)
        .check_str("Pr[<=2](<> P.done)")
        .unwrap();
    inside(&r, 1.0 - (-0.6f64).exp());
}

#[test]
fn race_of_two_exponentials() {
    let net = race(Rate::new(1, 1), Rate::new(3, 1));
    let r = Checker::new(&net)
        .seed(2)
        .epsilon(0.01)
        .check_str("Pr[<=1000](<> winner == 1)")
        .unwrap();
    inside(&r, 0.25);
    // Nobody wins twice: the loser's guard became false and it went idle.
    let r = Checker::new(&net)
        .seed(2)
        .check_str("Pr[<=1000](<> Pa.won && Pb.won)")
        .unwrap();
    assert_eq!(r.successes, 0);
    // Comparison: Pr(B wins) >= Pr(A wins).
    let r = Checker::new(&net)
        .seed(2)
        .check_str("Pr[<=1000](<> Pb.won) >= Pr[<=1000](<> Pa.won)")
        .unwrap();
    assert_eq!(r.satisfied, Some(true), "{r}");
    let r = Checker::new(&net)
        .seed(2)
        .check_str("Pr[<=1000](<> Pb.won) <= Pr[<=1000](<> Pa.won)")
        .unwrap();
    assert_eq!(r.satisfied, Some(false), "{r}");
}

/// `A` runs `x = 1` then `x = 0` through two locations of `kind`; `B`, urgent,
/// records `seen = 1` if it ever observes `x == 1`.
fn atomic(kind: LocationKind) -> Network {
    let mut net = Network::new();
    let x = net.add_int("x", 0, 1, 0);
    let seen = net.add_int("seen", 0, 1, 0);
    let pa = net.add_automaton("Worker", other());
    let a = net.automaton_mut(pa).unwrap();
    let c0 = a.add_location(Location::new("c0", kind));
    let c1 = a.add_location(Location::new("c1", kind));
    let end = a.add_location(Location::normal("end"));
    a.set_initial(c0);
    a.add_edge(Edge::new(c0, c1).with_update(Update::assign(x, Expr::int(1))));
    a.add_edge(Edge::new(c1, end).with_update(Update::assign(x, Expr::int(0))));
    let pb = net.add_automaton("Observer", other());
    let b = net.automaton_mut(pb).unwrap();
    let check = b.add_location(Location::urgent("check"));
    let done = b.add_location(Location::normal("done"));
    b.set_initial(check);
    b.add_edge(
        Edge::new(check, done)
            .with_guard(Expr::var(x).equals(Expr::int(1)))
            .with_update(Update::assign(seen, Expr::int(1))),
    );
    b.add_edge(Edge::new(check, done).with_guard(Expr::var(x).equals(Expr::int(0))));
    net
}

#[test]
fn committed_locations_are_atomic() {
    let net = atomic(LocationKind::Committed);
    let r = Checker::new(&net)
        .seed(4)
        .check_str("Pr[<=1](<> seen == 1)")
        .unwrap();
    assert_eq!(r.successes, 0, "{r}");
    // Control: with urgent locations B interleaves (A first, then B before A's second step).
    let net = atomic(LocationKind::Urgent);
    let r = Checker::new(&net)
        .seed(4)
        .epsilon(0.01)
        .check_str("Pr[<=1](<> seen == 1)")
        .unwrap();
    inside(&r, 0.25);
}

#[test]
fn broadcast_with_guarded_receivers() {
    let mut net = Network::new();
    let v = net.add_int("v", 0, 1000, 0);
    let go = net.add_channel("go");
    let t = net.add_clock("t");
    let ps = net.add_automaton("S", other());
    net.set_clock_owner(t, ps);
    let s = net.automaton_mut(ps).unwrap();
    let s0 = s.add_location(Location::normal("s0").with_invariant(Expr::clock(t).le(Expr::int(1))));
    let s1 = s.add_location(Location::normal("s1"));
    s.set_initial(s0);
    s.add_edge(
        Edge::new(s0, s1)
            .with_guard(Expr::clock(t).ge(Expr::int(1)))
            .with_sync(Sync::send(go))
            .with_update(Update::assign(v, Expr::int(1))),
    );
    // R1: guard true in the source state; R2: guard true only after the
    // sender's update (so it must not receive); R3: two enabled edges.
    let recv = |net: &mut Network, name: &str, guard: Expr, digit: i64, two: bool| {
        let p = net.add_automaton(name, other());
        let a = net.automaton_mut(p).unwrap();
        let w = a.add_location(Location::normal("wait").with_rate(Rate::new(1, 1)));
        let g1 = a.add_location(Location::normal("got"));
        let g2 = a.add_location(Location::normal("got2"));
        a.set_initial(w);
        let up = Update::assign(v, Expr::var(v) * Expr::int(10) + Expr::int(digit));
        a.add_edge(
            Edge::new(w, g1)
                .with_guard(guard.clone())
                .with_sync(Sync::recv(go))
                .with_update(up.clone()),
        );
        if two {
            a.add_edge(
                Edge::new(w, g2)
                    .with_guard(guard)
                    .with_sync(Sync::recv(go))
                    .with_update(up),
            );
        }
    };
    recv(&mut net, "R1", Expr::var(v).equals(Expr::int(0)), 2, false);
    recv(&mut net, "R2", Expr::var(v).equals(Expr::int(1)), 9, false);
    recv(&mut net, "R3", Expr::bool(true), 3, true);
    assert!(net.validate().is_empty(), "{}", net.validate());
    let c = Checker::new(&net).seed(8);
    assert_eq!(
        c.check_str("Pr[<=2; 200](<> R1.got)").unwrap().successes,
        200
    );
    assert_eq!(c.check_str("Pr[<=2; 200](<> R2.got)").unwrap().successes, 0);
    // Sender's update first, then receivers in automaton order: v = 1, 12, 123.
    assert_eq!(
        c.check_str("Pr[<=2; 200](<> v == 123)").unwrap().successes,
        200
    );
    let r = Checker::new(&net)
        .seed(8)
        .epsilon(0.01)
        .check_str("Pr[<=2](<> R3.got)")
        .unwrap();
    inside(&r, 0.5);
}

#[test]
fn urgent_locations_take_no_time() {
    let mut net = Network::new();
    let p = net.add_automaton("P", other());
    let a = net.automaton_mut(p).unwrap();
    let u0 = a.add_location(Location::urgent("u0"));
    let u1 = a.add_location(Location::urgent("u1"));
    let d = a.add_location(Location::normal("done"));
    a.set_initial(u0);
    a.add_edge(Edge::new(u0, u1));
    a.add_edge(Edge::new(u1, d));
    let r = Checker::new(&net).check_str("Pr[<=0](<> P.done)").unwrap();
    assert_eq!((r.successes, r.runs), (72, 72), "{r}");
    // A normal location with a window [0, 1] almost surely takes time.
    let r = Checker::new(&uniform(0, 1))
        .check_str("Pr[<=0](<> P.done)")
        .unwrap();
    assert_eq!(r.successes, 0, "{r}");
}

#[test]
fn retry_loop_is_geometric() {
    let mut net = Network::new();
    let t = net.add_clock("t");
    let tries = net.add_int("tries", 0, 1000, 0);
    let p = net.add_automaton("Retry", other());
    net.set_clock_owner(t, p);
    let a = net.automaton_mut(p).unwrap();
    let tr =
        a.add_location(Location::normal("try").with_invariant(Expr::clock(t).le(Expr::int(1))));
    let d = a.add_location(Location::normal("done"));
    let bp = a.add_branchpoint(Branchpoint::new());
    a.set_initial(tr);
    a.add_edge(
        Edge::new(tr, bp)
            .with_guard(Expr::clock(t).ge(Expr::int(1)))
            .with_update(Update::assign(tries, Expr::var(tries) + Expr::int(1))),
    );
    a.add_edge(Edge::new(bp, d).with_weight(1));
    a.add_edge(
        Edge::new(bp, tr)
            .with_weight(1)
            .with_update(Update::reset(t)),
    );
    let c = Checker::new(&net).seed(23).epsilon(0.01);
    inside(&c.check_str("Pr[<=3.5](<> Retry.done)").unwrap(), 0.875);
    inside(&c.check_str("Pr[#<=2](<> Retry.done)").unwrap(), 0.75);
    inside(&c.check_str("Pr[<=100]([] tries <= 2)").unwrap(), 0.75);
    // E[max: tries] of a geometric(1/2) is 2.
    let r = Checker::new(&net)
        .seed(21)
        .check_str("E[<=100; 4000](max: tries)")
        .unwrap();
    inside(&r, 2.0);
    assert!(matches!(r.details, Details::Expectation { .. }));
}

#[test]
fn time_lock_is_detected_and_reported() {
    let mut net = Network::new();
    let t = net.add_clock("t");
    let p = net.add_automaton("P", other());
    net.set_clock_owner(t, p);
    let a = net.automaton_mut(p).unwrap();
    let s =
        a.add_location(Location::normal("stuck").with_invariant(Expr::clock(t).le(Expr::int(5))));
    let d = a.add_location(Location::normal("done"));
    a.set_initial(s);
    a.add_edge(Edge::new(s, d).with_guard(Expr::clock(t).ge(Expr::int(10))));
    let r = Checker::new(&net)
        .check_str("Pr[<=100](<> P.done)")
        .unwrap();
    assert_eq!((r.successes, r.runs), (0, 72));
    assert_eq!(r.abnormal.time_locks, 72);
    let w = r
        .warnings
        .iter()
        .find(|w| w.code == Code::TimeLock)
        .unwrap();
    assert!(
        w.message.contains("time-lock in P.stuck at time 5"),
        "{}",
        w.message
    );
    let q = "Pr[<=100](<> P.done)".parse().unwrap();
    let trace = plp_verify::replay(&net, &q, r.seed, 0).unwrap();
    assert_eq!(
        trace.end,
        RunEnd::TimeLock {
            automaton: "P".into(),
            location: "stuck".into(),
            time: 5.0
        }
    );
    // A bound before the time-lock sees nothing abnormal.
    let r = Checker::new(&net).check_str("Pr[<=4]([] P.stuck)").unwrap();
    assert_eq!((r.successes, r.abnormal.time_locks), (72, 0));
}

#[test]
fn zeno_loop_is_detected() {
    let mut net = Network::new();
    let n = net.add_int("n", 0, 1, 0);
    let p = net.add_automaton("Z", other());
    let a = net.automaton_mut(p).unwrap();
    let u = a.add_location(Location::urgent("spin"));
    a.set_initial(u);
    a.add_edge(Edge::new(u, u).with_update(Update::assign(n, Expr::int(1) - Expr::var(n))));
    let r = Checker::new(&net)
        .zeno_limit(1000)
        .runs(5)
        .check_str("Pr[<=10](<> n == 2)")
        .unwrap();
    assert_eq!(r.abnormal.zeno, 5, "{r}");
    assert!(r.warnings.iter().any(|w| w.code == Code::ZenoRun), "{r}");
}

#[test]
fn runtime_errors_are_reported_once_with_the_run() {
    let mut net = Network::new();
    let n = net.add_int("n", 0, 2, 0);
    let t = net.add_clock("t");
    let p = net.add_automaton("P", other());
    net.set_clock_owner(t, p);
    let a = net.automaton_mut(p).unwrap();
    let l = a.add_location(Location::normal("l").with_invariant(Expr::clock(t).le(Expr::int(1))));
    a.set_initial(l);
    a.add_edge(
        Edge::new(l, l)
            .with_update(Update::assign(n, Expr::var(n) + Expr::int(1)))
            .with_update(Update::reset(t)),
    );
    let e = Checker::new(&net)
        .check_str("Pr[<=100](<> n == 5)")
        .unwrap_err();
    assert_eq!(e.len(), 1);
    let d = &e.0[0];
    assert_eq!(d.code, Code::SimulationError);
    assert!(d.message.starts_with("run 0 aborted"), "{}", d.message);
    assert!(
        d.message
            .contains("value 3 is outside the range [0, 2] of `n`"),
        "{}",
        d.message
    );
    assert!(d.message.contains("P.l → P.l"), "{}", d.message);
    assert!(d.help.as_deref().unwrap_or("").contains("replay"), "{d}");
}

#[test]
fn coverage_of_the_clopper_pearson_interval() {
    let net = bernoulli(3, 7);
    let mut covered = 0;
    for seed in 0..200 {
        let r = Checker::new(&net)
            .seed(seed)
            .check_str("Pr[<=2; 60](<> B.yes)")
            .unwrap();
        if r.interval.0 <= 0.3 && 0.3 <= r.interval.1 {
            covered += 1;
        }
    }
    // Clopper–Pearson is conservative (coverage >= 95%); 186/200 is about
    // three standard deviations below what a 95% procedure gives.
    assert!(covered >= 180, "covered {covered} of 200");
    assert!(covered >= 186, "covered {covered} of 200");
}

#[test]
fn hypothesis_tests_decide_both_sides() {
    let net = bernoulli(3, 7);
    let c = Checker::new(&net).seed(17);
    let verdict = |q: &str| c.check_str(q).unwrap().satisfied;
    assert_eq!(verdict("Pr[<=2](<> B.yes) >= 0.2"), Some(true));
    assert_eq!(verdict("Pr[<=2](<> B.yes) >= 0.4"), Some(false));
    assert_eq!(verdict("Pr[<=2](<> B.yes) <= 0.4"), Some(true));
    assert_eq!(verdict("Pr[<=2](<> B.yes) <= 0.2"), Some(false));
    let r = c.check_str("Pr[<=2](<> B.yes) >= 0.25").unwrap();
    assert_eq!(r.satisfied, Some(true), "{r}");
    assert!(r.runs < 2000, "{r}");
}

#[test]
fn stopping_rule_stops_at_72_when_every_run_fails() {
    let net = bernoulli(3, 7);
    let r = Checker::new(&net).check_str("Pr[<=0.5](<> B.yes)").unwrap();
    assert_eq!((r.runs, r.successes), (72, 0));
    assert!(r.interval.1 <= 0.05);
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let net = fixtures::chain(60, 95, 5);
    let q = fixtures::chain_query(60);
    let strip = |mut r: plp_verify::CheckResult| {
        r.wall_time_s = 0.0;
        r
    };
    let one = strip(
        Checker::new(&net)
            .seed(99)
            .threads(1)
            .check_str(&q)
            .unwrap(),
    );
    let two = strip(
        Checker::new(&net)
            .seed(99)
            .threads(2)
            .check_str(&q)
            .unwrap(),
    );
    let four = strip(
        Checker::new(&net)
            .seed(99)
            .threads(4)
            .check_str(&q)
            .unwrap(),
    );
    assert_eq!(one, two);
    assert_eq!(one, four);
    inside(&one, 0.95f64.powi(60));
    let h = format!("{q} >= 0.1");
    let a = strip(Checker::new(&net).seed(3).threads(1).check_str(&h).unwrap());
    let b = strip(Checker::new(&net).seed(3).threads(4).check_str(&h).unwrap());
    assert_eq!(a, b);
}

#[test]
fn replay_reproduces_a_failing_run() {
    let net = fixtures::chain(20, 9, 1);
    let q: plp_core::Query = fixtures::chain_query(20).parse().unwrap();
    let r = Checker::new(&net).seed(5).check(&q).unwrap();
    let i = r.failing_run.unwrap();
    let t = plp_verify::replay(&net, &q, 5, i).unwrap();
    assert_eq!(t.satisfied, Some(false));
    let last = t.steps.last().unwrap();
    assert_eq!(last.to, "fail", "{t}");
    assert_eq!(t, plp_verify::replay(&net, &q, 5, i).unwrap());
    // A successful run goes through every stage; broadcasts show the receiver.
    let ok = (0..)
        .find(|&j| plp_verify::replay(&net, &q, 5, j).unwrap().satisfied == Some(true))
        .unwrap();
    let t = plp_verify::replay(&net, &q, 5, ok).unwrap();
    assert_eq!(t.steps.len(), 2 * 20 + 19, "{t}");
    assert!(
        t.steps
            .iter()
            .any(|s| s.received && s.automaton == "S1" && s.sync.as_deref() == Some("go[1]?"))
    );
    assert!(matches!(t.end, RunEnd::Decided { .. }));
    assert!(t.to_string().contains("S0: work → succ"), "{t}");
}

#[test]
fn normal_delays_via_random_normal() {
    let mut net = Network::new();
    let x = net.add_clock("x");
    let d = net.add_double("d", 0.0);
    let p = net.add_automaton("P", other());
    net.set_clock_owner(x, p);
    let a = net.automaton_mut(p).unwrap();
    let s = a.add_location(Location::urgent("start"));
    let w =
        a.add_location(Location::normal("work").with_invariant(Expr::clock(x).le(Expr::var(d))));
    let e = a.add_location(Location::normal("done"));
    a.set_initial(s);
    a.add_edge(
        Edge::new(s, w)
            .with_update(Update::assign(
                d,
                Expr::random_normal(Expr::int(10), Expr::int(2)),
            ))
            .with_update(Update::reset(x)),
    );
    a.add_edge(Edge::new(w, e).with_guard(Expr::clock(x).ge(Expr::var(d))));
    assert!(net.validate().is_empty(), "{}", net.validate());
    let r = Checker::new(&net)
        .seed(6)
        .epsilon(0.01)
        .check_str("Pr[<=11](<> P.done)")
        .unwrap();
    // P(N(10, 2) <= 11) = Φ(0.5)
    inside(&r, 0.691_462_461_274_013);
}

#[test]
fn simulate_records_trajectories_and_writes_csv() {
    let net = race(Rate::new(1, 1), Rate::new(1, 1));
    let r = Checker::new(&net)
        .seed(1)
        .check_str("simulate [<=100; 5] {winner, Pa.won}")
        .unwrap();
    let Details::Simulate {
        exprs,
        trajectories,
    } = &r.details
    else {
        panic!("not a simulation");
    };
    assert_eq!(trajectories.len(), 5);
    for t in trajectories {
        let w = &t.series[0];
        assert_eq!(w.first(), Some(&(0.0, 0.0)));
        assert_eq!(w.last().unwrap().0, 100.0);
        assert!(w.iter().any(|&(_, v)| v == 1.0 || v == 2.0));
    }
    let mut out = Vec::new();
    simulate::write_csv(&mut out, exprs, trajectories).unwrap();
    let csv = String::from_utf8(out).unwrap();
    assert!(
        csv.starts_with("run,expr,time,value\n0,winner,0,0\n"),
        "{csv}"
    );
    // A filter keeps only the runs where A won, at most 2 of them.
    let r = Checker::new(&net)
        .seed(1)
        .check_str("simulate [<=100; 20] {winner} : 2 : Pa.won")
        .unwrap();
    let Details::Simulate { trajectories, .. } = &r.details else {
        panic!("not a simulation");
    };
    assert_eq!(trajectories.len(), 2);
    assert!(r.successes > 2 && r.successes < 20, "{r}");
}

#[test]
fn diagnostics_for_bad_queries() {
    let net = uniform(1, 2);
    let c = Checker::new(&net);
    let e = c.check_str("E<> P.done").unwrap_err();
    assert_eq!(e.0[0].code, Code::UnsupportedQuery);
    assert!(e.0[0].message.contains("symbolic"), "{e}");
    let e = c.check_str("Pr[<=3](<> P.dnoe)").unwrap_err();
    assert_eq!(e.0[0].code, Code::UnknownPredicateName);
    assert_eq!(e.0[0].help.as_deref(), Some("did you mean `P.done`?"));
    assert_eq!(e.0[0].column(), Some(12));
    let e = c.check_str("Pr[s<=3](<> P.done)").unwrap_err();
    assert_eq!(e.0[0].code, Code::UnknownPredicateName);
    let e = Checker::new(&net)
        .epsilon(0.0)
        .check_str("Pr[<=3](<> P.done)")
        .unwrap_err();
    assert_eq!(e.0[0].code, Code::InvalidOption);
    // An invalid network is refused, never simulated.
    let mut bad = uniform(1, 2);
    bad.automaton_mut(AutomatonId(0))
        .unwrap()
        .add_edge(Edge::new(LocationId(0), LocationId(9)));
    let e = Checker::new(&bad)
        .check_str("Pr[<=3](<> P.done)")
        .unwrap_err();
    assert_eq!(e.0[0].code, Code::NotSimulable);
}

#[test]
fn results_serialise_and_print() {
    let net = bernoulli(1, 1);
    let r = Checker::new(&net)
        .seed(3)
        .check_str("Pr[<=2](<> B.yes) >= 0.3")
        .unwrap();
    let text = r.to_string();
    assert!(
        text.contains("satisfied") && text.contains("seed 3"),
        "{text}"
    );
    let json = serde_json::to_string(&r).unwrap();
    assert!(
        json.contains("\"kind\":\"hypothesis\"") && json.contains("\"interval\":["),
        "{json}"
    );
    let back: plp_verify::CheckResult = serde_json::from_str(&json).unwrap();
    assert_eq!(back, r);
}
