//! Assertions for tests: check a query and fail with everything needed to
//! understand and replay the failure.
//!
//! [`assert_query`] is the plain function; [`assert_probability!`](crate::assert_probability)
//! is the macro over it. Both take an IR network and an IR-level query
//! (names are IR names); a wrapper over a model `System` translates first.
//!
//! ```
//! use plp_core::ir::*;
//! use plp_verify::{assert_probability, assert_query, Options};
//! let mut net = Network::new();
//! let t = net.add_clock("t");
//! let p = net.add_automaton("P", Origin::Other(String::new()));
//! net.set_clock_owner(t, p);
//! let a = net.automaton_mut(p).unwrap();
//! let w = a.add_location(Location::normal("work").with_invariant(Expr::clock(t).le(Expr::int(10))));
//! let d = a.add_location(Location::normal("done"));
//! a.set_initial(w);
//! a.add_edge(Edge::new(w, d));
//!
//! assert_probability!(net, "Pr[<=5](<> P.done)" >= 0.4);
//! assert_probability!(net, "Pr[<=5](<> P.done)" <= 0.6);
//! let failure = assert_query(&net, "Pr[<=5](<> P.done) >= 0.9", &Options::default()).unwrap_err();
//! let text = failure.to_string();
//! assert!(text.contains("replay") && text.contains("seed 1"), "{text}");
//! ```

use std::fmt;

use plp_core::diagnostic::Diagnostics;
use plp_core::ir::Network;

use crate::checker::{Checker, Options};
use crate::report::CheckResult;

/// Why an assertion failed.
#[derive(Debug, Clone)]
pub enum AssertionFailure {
    /// The query could not be checked (syntax, names, options, runtime error).
    Invalid {
        /// The query text.
        query: String,
        /// What is wrong.
        diagnostics: Diagnostics,
    },
    /// The test rejected the hypothesis, or could not decide.
    Failed {
        /// The result, with estimate, interval, runs and seed.
        result: Box<CheckResult>,
    },
}

impl fmt::Display for AssertionFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AssertionFailure::Invalid { query, diagnostics } => {
                write!(f, "cannot check `{query}`:\n{diagnostics}")
            }
            AssertionFailure::Failed { result } => {
                let r = result;
                let verdict = match r.satisfied {
                    Some(false) => "rejected",
                    _ => "undecided",
                };
                writeln!(f, "assertion {verdict}: {}", r.query)?;
                writeln!(
                    f,
                    "  estimate {:.6}, interval [{:.6}, {:.6}] at {}% confidence, {} successes in {} runs, seed {}",
                    r.estimate,
                    r.interval.0,
                    r.interval.1,
                    r.confidence * 100.0,
                    r.successes,
                    r.runs,
                    r.seed
                )?;
                for w in &r.warnings {
                    writeln!(f, "  warning[{}]: {}", w.code, w.message)?;
                }
                match r.failing_run {
                    Some(i) => write!(
                        f,
                        "  replay a failing run: `plp_verify::replay(&network, &\"{}\".parse()?, {}, {i})`",
                        r.query, r.seed
                    ),
                    None => write!(f, "  (no single run violated the property)"),
                }
            }
        }
    }
}

impl std::error::Error for AssertionFailure {}

/// Checks a query and succeeds when it holds: a hypothesis test or
/// comparison must be accepted; an estimation, expectation or simulation
/// succeeds when it can be computed.
pub fn assert_query(
    net: &Network,
    query: &str,
    options: &Options,
) -> Result<CheckResult, AssertionFailure> {
    let invalid = |diagnostics| AssertionFailure::Invalid {
        query: query.to_owned(),
        diagnostics,
    };
    let q = plp_core::parse_query(query).map_err(|d| invalid(d.into()))?;
    let r = Checker::with_options(net, options.clone())
        .check(&q)
        .map_err(invalid)?;
    let needs_verdict = matches!(r.kind.as_str(), "hypothesis" | "comparison");
    if needs_verdict && r.satisfied != Some(true) {
        return Err(AssertionFailure::Failed {
            result: Box::new(r),
        });
    }
    Ok(r)
}

/// Asserts a probability bound: `assert_probability!(network, "Pr[<=60](<> crossed)" >= 0.9)`
/// (or `<=`), optionally with [`Options`](crate::Options) as a third argument.
/// Panics with the estimate, interval, runs, seed and how to replay a
/// failing run.
#[macro_export]
macro_rules! assert_probability {
    ($net:expr, $q:literal >= $theta:expr) => {
        $crate::assert_probability!($net, $q >= $theta, $crate::Options::default())
    };
    ($net:expr, $q:literal <= $theta:expr) => {
        $crate::assert_probability!($net, $q <= $theta, $crate::Options::default())
    };
    ($net:expr, $q:literal >= $theta:expr, $opts:expr) => {
        match $crate::assert_query(
            &$net,
            &format!("{} >= {}", $q, $crate::__theta($theta)),
            &$opts,
        ) {
            Ok(r) => r,
            Err(f) => panic!("{}", f),
        }
    };
    ($net:expr, $q:literal <= $theta:expr, $opts:expr) => {
        match $crate::assert_query(
            &$net,
            &format!("{} <= {}", $q, $crate::__theta($theta)),
            &$opts,
        ) {
            Ok(r) => r,
            Err(f) => panic!("{}", f),
        }
    };
}
