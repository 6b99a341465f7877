//! What a PLP system does: the engines over the PTA network.
//!
//! This crate holds the **statistical** engine: a stochastic simulator of
//! [`plp_core::ir::Network`]s with UPPAAL-SMC semantics ([`sim`]), and
//! statistical model checking of [`plp_core::query::Query`]s ([`Checker`]):
//!
//! | query | procedure |
//! |---|---|
//! | `Pr[<=T](<> p)`, `Pr[<=T]([] p)`, `Pr[#<=K](…)`, `Pr[x<=C](…)` | sequential Clopper–Pearson estimation ([`estimate`]), or `; N` fixed runs |
//! | `Pr[…](…) >= θ` / `<= θ` | Wald's SPRT ([`sprt`]) |
//! | `Pr[…](a) >= Pr[…](b)` | SPRT on the pairs of runs where exactly one side holds |
//! | `E[…; N](max: e)` / `min` | mean with a Student-t interval ([`special::t_quantile`]) |
//! | `simulate […; N] {e1, …} : k : p` | trajectories ([`simulate`]) |
//!
//! Symbolic queries (`E<>`, `A[]`, …) belong to the symbolic engine and are
//! refused with [`Code::UnsupportedQuery`](plp_core::Code::UnsupportedQuery).
//! Predicates are compiled by [`predicate`], which the symbolic engine reuses.
//!
//! ```
//! use plp_core::ir::*;
//! use plp_verify::Checker;
//! // One automaton that leaves `wait` at an exponential rate 1/10.
//! let mut net = Network::new();
//! let p = net.add_automaton("P", Origin::Other(String::new()));
//! let a = net.automaton_mut(p).unwrap();
//! let w = a.add_location(Location::normal("wait").with_rate(Rate::new(1, 10)));
//! let d = a.add_location(Location::normal("done"));
//! a.set_initial(w);
//! a.add_edge(Edge::new(w, d));
//! let r = Checker::new(&net).seed(3).check_str("Pr[<=10](<> P.done)").unwrap();
//! let exact = 1.0 - (-1.0f64).exp();
//! assert!(r.interval.0 <= exact && exact <= r.interval.1, "{r}");
//! println!("{r}");
//! ```

#![forbid(unsafe_code)]

mod assert;
mod checker;
pub mod estimate;
pub mod fixtures;
mod observe;
pub mod predicate;
pub mod record;
pub mod report;
pub mod rng;
pub mod sim;
mod sim_network;
pub mod simulate;
pub use plp_core::special;
pub mod sprt;
pub mod symbolic;

pub use assert::{AssertionFailure, assert_query};
pub use checker::{
    __theta, Checker, DEFAULT_EXPECTATION_RUNS, DEFAULT_SEED, Options, Trace, replay, throughput,
};
pub use observe::TraceStep;
pub use report::{CheckResult, Details, Trajectory, Vacuity};
pub use sim::RunEnd;
