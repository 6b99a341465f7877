//! Hand-built networks with known answers, for benchmarks, tests and the
//! `plp bench smc` command.
//!
//! [`chain`] mirrors the *sequence* benchmark family: N stages run one after
//! another; each works for a uniform time in `[1, 2]`, then succeeds with
//! weight `ok : fail` through a branchpoint and, on success, starts the next
//! stage with a broadcast. The last stage reaches `S<N-1>.done` with
//! probability `(ok / (ok + fail))^N`, by time `2N` at the latest.
//!
//! ```
//! use plp_verify::{fixtures, Checker};
//! let net = fixtures::chain(10, 999, 1);
//! assert!(net.validate().is_empty());
//! let q = fixtures::chain_query(10);
//! assert_eq!(q, "Pr[<=21](<> S9.done)");
//! let r = Checker::new(&net).check_str(&q).unwrap();
//! let exact = 0.999f64.powi(10);
//! assert!(r.interval.0 <= exact && exact <= r.interval.1);
//! ```

use plp_core::ir::{Branchpoint, Edge, Expr, Location, Network, Origin, Rate, Sync, Update};

/// The chain of `n` stages with success weight `ok` and failure weight `fail`.
pub fn chain(n: usize, ok: u64, fail: u64) -> Network {
    let mut net = Network::new();
    let go = net.add_channel_array("go", u32::try_from(n + 1).unwrap_or(u32::MAX));
    for i in 0..n {
        let p = net.add_automaton(format!("S{i}"), Origin::Other("chain stage".into()));
        let t = net.add_clock_owned(format!("t{i}"), p);
        let Some(a) = net.automaton_mut(p) else {
            continue;
        };
        let wait = a.add_location(Location::normal("wait").with_rate(Rate::new(1, 1)));
        let work = a
            .add_location(Location::normal("work").with_invariant(Expr::clock(t).le(Expr::int(2))));
        let succ = a.add_location(Location::urgent("succ"));
        let failed = a.add_location(Location::normal("fail"));
        let done = a.add_location(Location::normal("done"));
        let bp = a.add_branchpoint(Branchpoint::new());
        a.set_initial(if i == 0 { work } else { wait });
        a.add_edge(
            Edge::new(wait, work)
                .with_sync(Sync::recv(go).at(Expr::int(i as i64)))
                .with_update(Update::reset(t)),
        );
        a.add_edge(Edge::new(work, bp).with_guard(Expr::clock(t).ge(Expr::int(1))));
        a.add_edge(Edge::new(bp, succ).with_weight(ok));
        a.add_edge(Edge::new(bp, failed).with_weight(fail));
        a.add_edge(Edge::new(succ, done).with_sync(Sync::send(go).at(Expr::int(i as i64 + 1))));
    }
    net
}

/// `Pr[<=2n+1](<> S<n-1>.done)` for [`chain`]`(n, …)`.
pub fn chain_query(n: usize) -> String {
    format!("Pr[<={}](<> S{}.done)", 2 * n + 1, n.saturating_sub(1))
}
