//! Recording runs: every write of chosen variables, run by run, in the
//! order the simulator makes them — what an execution log of a simulated
//! system is made from.
//!
//! Runs are the checker's: run `i` is seeded from `(seed, i)`, so a
//! recording reproduces the runs that answered a query with the same seed.
//! Times are the simulator's, in clock ticks.
//!
//! ```
//! use plp_core::ir::*;
//! use plp_verify::Checker;
//! use plp_verify::record::Recorded;
//! // One automaton that sets `n = 1` after exactly 2 ticks.
//! let mut net = Network::new();
//! let n = net.add_var(VarDecl::new("n", VarKind::Int { lo: 0, hi: 1, init: 0 }));
//! let t = net.add_clock("t");
//! let p = net.add_automaton("P", Origin::Other(String::new()));
//! let a = net.automaton_mut(p).unwrap();
//! let w = a.add_location(Location::normal("wait").with_invariant(Expr::clock(t).le(Expr::int(2))));
//! let d = a.add_location(Location::normal("done"));
//! a.set_initial(w);
//! a.add_edge(Edge::new(w, d).with_guard(Expr::clock(t).ge(Expr::int(2))).with_update(Update::assign(n, Expr::int(1))));
//! let mut writes = Vec::new();
//! Checker::new(&net).record(3, 10.0, &[n], &mut |r: &Recorded<'_>, _: &_| {
//!     if let Recorded::Write { run, time, value, .. } = r {
//!         writes.push((*run, *time, *value));
//!     }
//! }).unwrap();
//! assert_eq!(writes, [(0, 2.0, 1), (1, 2.0, 1), (2, 2.0, 1)]);
//! ```

use plp_core::Diagnostics;
use plp_core::ir::VarId;
use plp_core::ir::eval::{EvalError, SlotKind};

use crate::checker::Checker;
use crate::sim::{Horizon, Observer, RunEnd, Sim};

/// What a recording reports.
#[derive(Debug, Clone, PartialEq)]
pub enum Recorded<'a> {
    /// A run begins (in its initial state).
    Begin {
        /// The run's index.
        run: u64,
    },
    /// A transition wrote a watched variable (possibly its old value again).
    Write {
        /// The run.
        run: u64,
        /// When, in ticks.
        time: f64,
        /// The variable.
        var: VarId,
        /// Its value after the transition.
        value: i64,
    },
    /// The run ended.
    End {
        /// The run.
        run: u64,
        /// How.
        end: &'a RunEnd,
    },
}

/// The state of the run being recorded, for reading other variables when
/// a watched one is written.
pub struct RunState<'a, 'm> {
    sim: &'a Sim<'m>,
}

impl RunState<'_, '_> {
    /// The value of a bool or int scalar variable (bools are 0 or 1);
    /// `None` for doubles, arrays and unknown variables.
    pub fn int(&self, var: VarId) -> Option<i64> {
        let slot = self.sim.m.layout.slot(var)?;
        if slot.len.is_some() || slot.kind == SlotKind::Double {
            return None;
        }
        self.sim.ints.get(slot.offset as usize).copied()
    }
}

/// The observer behind [`Checker::record`].
struct Recorder<'f, 'x> {
    run: u64,
    watched: &'x [bool],
    sink: &'f mut dyn FnMut(&Recorded<'_>, &RunState<'_, '_>),
}

impl Observer for Recorder<'_, '_> {
    fn start(&mut self, s: &Sim<'_>) -> Result<bool, EvalError> {
        (self.sink)(&Recorded::Begin { run: self.run }, &RunState { sim: s });
        Ok(true)
    }
    fn before_delay(&mut self, _: &Sim<'_>, _: f64) -> Result<bool, EvalError> {
        Ok(true)
    }
    fn after_step(&mut self, s: &Sim<'_>) -> Result<bool, EvalError> {
        let state = RunState { sim: s };
        for &k in s.written() {
            if !self.watched.get(k as usize).copied().unwrap_or(false) {
                continue;
            }
            let var = VarId(k);
            if let Some(value) = state.int(var) {
                (self.sink)(
                    &Recorded::Write {
                        run: self.run,
                        time: s.now,
                        var,
                        value,
                    },
                    &state,
                );
            }
        }
        Ok(true)
    }
    fn end(&mut self, s: &Sim<'_>, _: f64, end: &RunEnd) {
        (self.sink)(&Recorded::End { run: self.run, end }, &RunState { sim: s });
    }
}

impl Checker<'_> {
    /// Runs runs `0..runs` of the checker's seed up to time `time_bound`
    /// (ticks) and reports every write of the `watched` variables, one run
    /// after the other (see the [module](crate::record) docs).
    ///
    /// # Errors
    /// When the network cannot be simulated, or the options are impossible.
    pub fn record(
        &self,
        runs: u64,
        time_bound: f64,
        watched: &[VarId],
        sink: &mut dyn FnMut(&Recorded<'_>, &RunState<'_, '_>),
    ) -> Result<(), Diagnostics> {
        self.options().check()?;
        let model = self.model()?;
        let mut mask = vec![false; model.nvars];
        for v in watched {
            if let Some(m) = mask.get_mut(v.index()) {
                *m = true;
            }
        }
        let mut sim = Sim::new(model, self.net());
        let limits = self.options().limits();
        let seed = self.options().seed;
        for run in 0..runs {
            let mut obs = Recorder {
                run,
                watched: &mask,
                sink: &mut *sink,
            };
            sim.run(seed, run, Horizon::Time(time_bound), limits, &mut obs);
        }
        Ok(())
    }
}
