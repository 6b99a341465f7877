//! The symbolic model checker's entry point: [`SymbolicChecker`], a builder
//! over a network with [`SymbolicOptions`], answering
//! [`SymbolicQuery`]s with a serialisable [`SymbolicResult`].
//!
//! | query | procedure |
//! |---|---|
//! | `E<> p` | reachability of a state where `p` holds somewhere in the zone ([`explorer::reach`]) |
//! | `A[] p` | `¬E<> ¬p`; the counterexample reaches `¬p` |
//! | `E[] p` | DFS for a maximal path within `p` ([`liveness::eg`]) |
//! | `A<> p` | `¬E[] ¬p`; the counterexample is a maximal path avoiding `p` |
//! | `p --> q` | every reachable state's `p ∧ ¬q` part is checked for `E[] ¬q` |
//!
//! `deadlock` is allowed in `E<>` and `A[]` only (as in UPPAAL).

use std::time::Instant;

use plp_core::diagnostic::{Code, Diagnostic, Diagnostics, TextSpan};
use plp_core::ir::Network;
use plp_core::query::{Query, SymbolicQuery};
use serde::{Deserialize, Serialize};

use super::dbm::Dbm;
use super::explorer::{self, Budget, Limits, Order, Outcome, Passed, Stats};
use super::liveness::{self, Ending, LiveOutcome};
use super::reduction::{Reduction, Visible, deadlock_negative};
use super::satisfy::{check_clock_usage, intersect, sat};
use super::successor::{Engine, Succ, SymState};
use super::system::System;
use super::trace::{self, SymbolicTrace, TraceEnd};
use crate::predicate::{Predicate, compile_predicate};

/// Options of the symbolic checker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SymbolicOptions {
    /// Search order of reachability (liveness is always depth-first).
    pub order: Order,
    /// Resource limits.
    pub limits: Limits,
    /// LU extrapolation (turned off automatically for diagonal constraints).
    pub extrapolation: bool,
    /// Compute a witness / counterexample trace.
    pub trace: bool,
    /// Ticks per user time unit, for printing trace windows (translation's `Scales::time`).
    pub time_scale: u64,
    /// Partial-order reduction of committed steps for `E<>` and `A[]`
    /// ([`super::reduction`]; never used for liveness queries).
    #[serde(default = "yes")]
    pub reduction: bool,
}

fn yes() -> bool {
    true
}

impl Default for SymbolicOptions {
    fn default() -> SymbolicOptions {
        SymbolicOptions {
            order: Order::Bfs,
            limits: Limits::default(),
            extrapolation: true,
            trace: true,
            time_scale: 1,
            reduction: true,
        }
    }
}

/// The answer to a symbolic query.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SymbolicResult {
    /// The query, as printed.
    pub query: String,
    /// Its kind (`possibly`, `invariantly`, `potentially`, `eventually`, `leads_to`).
    pub kind: String,
    /// The verdict (`None`: a limit stopped the search first).
    pub satisfied: Option<bool>,
    /// States whose successors were computed.
    pub states_explored: u64,
    /// States stored.
    pub states_stored: u64,
    /// States expanded with an ample set of the partial-order reduction
    /// (only their committed moves of one automaton were explored).
    #[serde(default)]
    pub states_reduced: u64,
    /// Whether the partial-order reduction was in force.
    #[serde(default)]
    pub reduction: bool,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Peak memory estimate of the search's tables, in bytes.
    pub peak_memory_bytes: u64,
    /// The search order used.
    pub order: Order,
    /// The witness (satisfied `E<>`, `E[]`) or counterexample (violated `A[]`, `A<>`, `-->`).
    pub trace: Option<SymbolicTrace>,
    /// Why the search stopped early, if it did.
    pub limit: Option<String>,
    /// Notes (extrapolation turned off, …).
    pub notes: Vec<String>,
}

impl std::fmt::Display for SymbolicResult {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let verdict = match self.satisfied {
            Some(true) => "satisfied",
            Some(false) => "NOT satisfied",
            None => "unknown",
        };
        writeln!(f, "{} — {verdict}", self.query)?;
        writeln!(
            f,
            "  {} states explored, {} stored, {:.3} s, ~{} MB, {:?}",
            self.states_explored,
            self.states_stored,
            self.seconds,
            self.peak_memory_bytes >> 20,
            self.order
        )?;
        if self.reduction {
            writeln!(
                f,
                "  partial-order reduction: {} states expanded with the moves of one committed automaton",
                self.states_reduced
            )?;
        }
        if let Some(l) = &self.limit {
            writeln!(f, "  stopped: {l}")?;
        }
        for n in &self.notes {
            writeln!(f, "  note: {n}")?;
        }
        if let Some(t) = &self.trace {
            let what = match (self.kind.as_str(), self.satisfied) {
                ("possibly" | "potentially", Some(true)) => "witness",
                _ => "counterexample",
            };
            writeln!(f, "  {what}:")?;
            write!(f, "{t}")?;
        }
        Ok(())
    }
}

/// The symbolic (zone-based) model checker over one network.
///
/// ```
/// use plp_core::ir::*;
/// use plp_verify::symbolic::SymbolicChecker;
/// // P waits 2..3 time units in `a`, then moves to `b`.
/// let mut net = Network::new();
/// let p = net.add_automaton("P", Origin::Other(String::new()));
/// let x = net.add_clock_owned("x", p);
/// let a = net.automaton_mut(p).unwrap();
/// let la = a.add_location(Location::normal("a").with_invariant(Expr::clock(x).le(Expr::int(3))));
/// let lb = a.add_location(Location::normal("b").with_rate(Rate::new(1, 1)));
/// a.set_initial(la);
/// a.add_edge(Edge::new(la, lb).with_guard(Expr::clock(x).ge(Expr::int(2))));
/// let r = SymbolicChecker::new(&net).check_str("E<> P.b").unwrap();
/// assert_eq!(r.satisfied, Some(true));
/// let t = r.trace.unwrap();
/// assert_eq!(t.steps[0].window.lower, 2);
/// assert_eq!(SymbolicChecker::new(&net).check_str("A<> P.b").unwrap().satisfied, Some(true));
/// // `b` has no edge: UPPAAL calls that a deadlock, even though time passes there.
/// assert_eq!(SymbolicChecker::new(&net).check_str("A[] !deadlock").unwrap().satisfied, Some(false));
/// ```
#[derive(Debug, Clone)]
pub struct SymbolicChecker<'n> {
    net: &'n Network,
    opts: SymbolicOptions,
}

struct Compiled {
    p: Predicate,
    q: Option<Predicate>,
    clocks: Vec<(u32, i32, i32)>,
    diagonal: bool,
}

impl<'n> SymbolicChecker<'n> {
    /// A checker with default options (BFS, no limits, extrapolation, traces).
    pub fn new(net: &'n Network) -> SymbolicChecker<'n> {
        SymbolicChecker::with_options(net, SymbolicOptions::default())
    }

    /// A checker with options.
    pub fn with_options(net: &'n Network, opts: SymbolicOptions) -> SymbolicChecker<'n> {
        SymbolicChecker { net, opts }
    }

    /// The options in force.
    pub fn options(&self) -> &SymbolicOptions {
        &self.opts
    }

    /// Sets the search order.
    pub fn order(mut self, order: Order) -> Self {
        self.opts.order = order;
        self
    }
    /// Stops after storing `n` states.
    pub fn max_states(mut self, n: u64) -> Self {
        self.opts.limits.max_states = Some(n);
        self
    }
    /// Stops when the memory estimate exceeds `bytes`.
    pub fn max_memory(mut self, bytes: u64) -> Self {
        self.opts.limits.max_memory = Some(bytes);
        self
    }
    /// Stops after `seconds`.
    pub fn time_limit(mut self, seconds: f64) -> Self {
        self.opts.limits.max_seconds = Some(seconds);
        self
    }
    /// Turns LU extrapolation on or off.
    pub fn extrapolation(mut self, on: bool) -> Self {
        self.opts.extrapolation = on;
        self
    }
    /// Turns trace computation on or off.
    pub fn trace(mut self, on: bool) -> Self {
        self.opts.trace = on;
        self
    }
    /// Turns the partial-order reduction of committed steps on or off
    /// (on by default; it applies to `E<>` and `A[]` only, see [`super::reduction`]).
    pub fn reduction(mut self, on: bool) -> Self {
        self.opts.reduction = on;
        self
    }
    /// Sets the ticks per user time unit used to print trace windows.
    pub fn time_scale(mut self, ticks_per_unit: u64) -> Self {
        self.opts.time_scale = ticks_per_unit.max(1);
        self
    }

    /// Parses a query (IR names) and checks it.
    ///
    /// # Errors
    /// As [`SymbolicChecker::check`], plus parse errors.
    pub fn check_str(&self, query: &str) -> Result<SymbolicResult, Diagnostics> {
        let q = plp_core::parse_query(query).map_err(Diagnostics::from)?;
        self.check(&q)
    }

    fn compile(&self, q: &SymbolicQuery, text: &str) -> Result<Compiled, Diagnostics> {
        let (pe, qe) = match q {
            SymbolicQuery::Possibly(p)
            | SymbolicQuery::Invariantly(p)
            | SymbolicQuery::Potentially(p)
            | SymbolicQuery::Eventually(p) => (p, None),
            SymbolicQuery::LeadsTo { from, to } => (from, Some(to)),
        };
        let p = compile_predicate(pe, self.net, Some(text))?;
        let q2 = qe
            .map(|e| compile_predicate(e, self.net, Some(text)))
            .transpose()?;
        let liveness = !matches!(
            q,
            SymbolicQuery::Possibly(_) | SymbolicQuery::Invariantly(_)
        );
        if liveness && (p.uses_deadlock || q2.as_ref().is_some_and(|x| x.uses_deadlock)) {
            return Err(Diagnostic::error(
                Code::UnsupportedQuery,
                "`deadlock` is allowed only in `E<>` and `A[]` queries",
            )
            .in_text(text.to_owned(), TextSpan::new(0, text.len()))
            .with_help("UPPAAL has the same rule; ask `A[] !deadlock` separately")
            .into());
        }
        let (mut clocks, mut diagonal) = check_clock_usage(&p, text)?;
        if let Some(q2) = &q2 {
            let (c, d) = check_clock_usage(q2, text)?;
            clocks.extend(c);
            diagonal |= d;
        }
        Ok(Compiled {
            p,
            q: q2,
            clocks,
            diagonal,
        })
    }

    /// Answers a symbolic query.
    ///
    /// # Errors
    /// A statistical query ([`Code::UnsupportedQuery`]); an invalid network
    /// ([`Code::NotSimulable`]) or one outside the symbolic fragment
    /// ([`Code::NotSymbolic`]); unknown or ill-typed names; a runtime error
    /// of the model ([`Code::SymbolicError`]). Hitting a limit is not an
    /// error: the result has `satisfied: None` and says which limit.
    pub fn check(&self, query: &Query) -> Result<SymbolicResult, Diagnostics> {
        let started = Instant::now();
        let text = query.to_string();
        let Query::Symbolic(sq) = query else {
            return Err(Diagnostic::error(
                Code::UnsupportedQuery,
                format!(
                    "`{}` is a statistical query; the symbolic engine answers `E<>`, `A[]`, `E[]`, `A<>` and `-->`",
                    query.kind_name()
                ),
            )
            .in_text(text.clone(), TextSpan::new(0, text.len()))
            .with_help("use the statistical checker (`plp_verify::Checker`)")
            .into());
        };
        let c = self.compile(sq, &text)?;
        let sys = System::compile(self.net, &c.clocks)?;
        let mut notes = Vec::new();
        let mut eng = Engine::new(&sys);
        eng.extrapolate = self.opts.extrapolation && sys.extrapolate && !c.diagonal;
        if self.opts.extrapolation && !eng.extrapolate {
            notes.push("diagonal clock constraints: explored without extrapolation (termination relies on the limits)".to_owned());
        }
        let mut budget = Budget::new(self.opts.limits);
        let kind = match sq {
            SymbolicQuery::Possibly(_) => "possibly",
            SymbolicQuery::Invariantly(_) => "invariantly",
            SymbolicQuery::Potentially(_) => "potentially",
            SymbolicQuery::Eventually(_) => "eventually",
            SymbolicQuery::LeadsTo { .. } => "leads_to",
        };
        let (satisfied, path, end, limit) = match sq {
            SymbolicQuery::Possibly(_) | SymbolicQuery::Invariantly(_) => {
                let neg = matches!(sq, SymbolicQuery::Invariantly(_));
                let p = &c.p;
                let needs = p.uses_deadlock;
                let mut goal = |e: &Engine<'_>, s: &SymState, succ: Option<&[Succ]>| {
                    let en: Option<Vec<Dbm>> =
                        succ.map(|x| x.iter().map(|y| y.enabling.clone()).collect());
                    sat(&p.root, neg, e, s, en.as_deref()).map_err(|err| {
                        Diagnostic::error(
                            Code::SymbolicError,
                            format!("evaluating `{}`: {err}", p.text),
                        )
                    })
                };
                if self.opts.reduction {
                    if deadlock_negative(&p.root, neg) {
                        notes.push(
                            "partial-order reduction off: the goal uses `deadlock` negatively"
                                .to_owned(),
                        );
                    } else {
                        let vis = Visible::of(&p.root, self.net.vars().len());
                        eng.reduction = Some(Box::new(Reduction::new(&sys, &vis)));
                    }
                }
                let mut passed = Passed::default();
                let out = explorer::reach(
                    &mut eng,
                    &mut passed,
                    self.opts.order,
                    &mut goal,
                    needs,
                    &mut budget,
                )?;
                match out {
                    Outcome::Found(i, z) => {
                        let mut states: Vec<SymState> = passed
                            .path_to(i)
                            .iter()
                            .map(|&k| passed.entries[k as usize].state.clone())
                            .collect();
                        if let Some(last) = states.last_mut() {
                            last.zone = z;
                        }
                        (Some(!neg), Some(states), TraceEnd::Reached, None)
                    }
                    Outcome::Exhausted => (Some(neg), None, TraceEnd::Reached, None),
                    Outcome::Limit(m) => (None, None, TraceEnd::Reached, Some(m)),
                }
            }
            SymbolicQuery::Potentially(_) | SymbolicQuery::Eventually(_) => {
                let neg = matches!(sq, SymbolicQuery::Eventually(_));
                let p = &c.p;
                let mut restrict = |e: &Engine<'_>, s: &SymState| {
                    sat(&p.root, neg, e, s, None).map_err(|err| {
                        Diagnostic::error(
                            Code::SymbolicError,
                            format!("evaluating `{}`: {err}", p.text),
                        )
                    })
                };
                let init = eng.initial()?;
                let starts: Vec<SymState> = restrict(&eng, &init)?
                    .into_iter()
                    .map(|z| SymState {
                        disc: init.disc,
                        active: init.active,
                        zone: z,
                    })
                    .collect();
                let mut table = Passed::default();
                let out =
                    liveness::eg(&mut eng, &mut table, starts, &mut restrict, &mut budget, 0)?;
                match out {
                    LiveOutcome::Witness(l) => {
                        let states = table_states(&table, &l.path);
                        (Some(!neg), Some(states), ending(&l.ending), None)
                    }
                    LiveOutcome::None => (Some(neg), None, TraceEnd::Reached, None),
                    LiveOutcome::Limit(m) => (None, None, TraceEnd::Reached, Some(m)),
                }
            }
            SymbolicQuery::LeadsTo { .. } => self.leads_to(&c, &mut eng, &mut budget)?,
        };
        let peak_memory = budget
            .stats
            .peak_memory
            .max((eng.heap_bytes() + sys.heap_bytes()) as u64);
        let reduction = eng.reduction.is_some();
        let mut trace = None;
        if self.opts.trace
            && let Some(states) = path
        {
            trace = Some(self.make_trace(&sys, eng, states, end)?);
        }
        let stats: Stats = budget.stats;
        Ok(SymbolicResult {
            query: text,
            kind: kind.to_owned(),
            satisfied,
            states_explored: stats.explored,
            states_stored: stats.stored,
            states_reduced: stats.reduced,
            reduction,
            seconds: started.elapsed().as_secs_f64(),
            peak_memory_bytes: peak_memory,
            order: self.opts.order,
            trace,
            limit,
            notes,
        })
    }

    #[allow(clippy::type_complexity)]
    fn leads_to(
        &self,
        c: &Compiled,
        eng: &mut Engine<'_>,
        budget: &mut Budget,
    ) -> Result<
        (
            Option<bool>,
            Option<Vec<SymState>>,
            TraceEnd,
            Option<String>,
        ),
        Diagnostics,
    > {
        let p = &c.p;
        let Some(q) = &c.q else {
            return Ok((None, None, TraceEnd::Reached, None));
        };
        let err = |text: &str, e: plp_core::ir::eval::EvalError| {
            Diagnostic::error(Code::SymbolicError, format!("evaluating `{text}`: {e}"))
        };
        // Explore everything; for each new state, the p ∧ ¬q part must not have E[] ¬q.
        let mut passed = Passed::default();
        let mut table = Passed::default();
        let mut found: Option<(u32, liveness::Lasso)> = None;
        let mut limit = None;
        {
            let mut restrict = |e: &Engine<'_>, s: &SymState| {
                sat(&q.root, true, e, s, None).map_err(|x| err(&q.text, x))
            };
            let init = eng.initial()?;
            let mut waiting = std::collections::VecDeque::new();
            if let explorer::Inserted::New(i) = passed.insert(init, explorer::NONE, true) {
                waiting.push_back(i);
                budget.stats.stored += 1;
            }
            let mut buf: Vec<Succ> = Vec::new();
            while let Some(i) = match self.opts.order {
                Order::Bfs => waiting.pop_front(),
                Order::Dfs => waiting.pop_back(),
            } {
                if passed.entries[i as usize].covered {
                    continue;
                }
                let s = passed.entries[i as usize].state.clone();
                let ps = sat(&p.root, false, eng, &s, None).map_err(|x| err(&p.text, x))?;
                let nq = sat(&q.root, true, eng, &s, None).map_err(|x| err(&q.text, x))?;
                let starts: Vec<SymState> = intersect(&ps, &nq)
                    .into_iter()
                    .map(|z| SymState {
                        disc: s.disc,
                        active: s.active,
                        zone: z,
                    })
                    .collect();
                if !starts.is_empty() {
                    let stored = budget.stats.stored;
                    match liveness::eg(eng, &mut table, starts, &mut restrict, budget, stored)? {
                        LiveOutcome::Witness(l) => {
                            found = Some((i, l));
                            break;
                        }
                        LiveOutcome::None => {}
                        LiveOutcome::Limit(m) => {
                            limit = Some(m);
                            break;
                        }
                    }
                }
                buf.clear();
                eng.successors(&s, &mut buf)?;
                budget.stats.explored += 1;
                for sc in buf.drain(..) {
                    if let explorer::Inserted::New(j) = passed.insert(sc.state, i, true) {
                        budget.stats.stored += 1;
                        waiting.push_back(j);
                    }
                }
                let stored = budget.stats.stored;
                if let Some(m) = budget.check(stored, || {
                    eng.heap_bytes() + passed.heap_bytes() + table.heap_bytes()
                }) {
                    limit = Some(m);
                    break;
                }
            }
        }
        if let Some(m) = limit {
            return Ok((None, None, TraceEnd::Reached, Some(m)));
        }
        match found {
            None => Ok((Some(true), None, TraceEnd::Reached, None)),
            Some((i, l)) => {
                let mut states: Vec<SymState> = passed
                    .path_to(i)
                    .iter()
                    .map(|&k| passed.entries[k as usize].state.clone())
                    .collect();
                let live = table_states(&table, &l.path);
                // The first liveness state is a restriction of the last reached state.
                states.pop();
                let offset = states.len();
                states.extend(live);
                let end = match l.ending {
                    Ending::Cycle(k) => TraceEnd::Cycle {
                        back_to: k + offset,
                    },
                    e => ending(&e),
                };
                Ok((Some(false), Some(states), end, None))
            }
        }
    }

    /// The trace of a path of stored states; consumes the search's engine
    /// (its stores are reused by the replay).
    fn make_trace<'s>(
        &self,
        sys: &'s System<'s>,
        mut eng: Engine<'s>,
        states: Vec<SymState>,
        end: TraceEnd,
    ) -> Result<SymbolicTrace, Diagnostics> {
        let mut full: Vec<SymState> = Vec::with_capacity(states.len() + 1);
        let init = eng.initial()?;
        // Liveness paths start at a restriction of the initial state: replay
        // from the initial state itself.
        let skip = usize::from(
            states
                .first()
                .is_some_and(|s| s.disc == init.disc && s.zone.is_subset_of(&init.zone)),
        );
        full.push(init);
        full.extend(states.into_iter().skip(skip));
        let ts = trace::transitions_of(&mut eng, &full)?;
        drop(full);
        eng.reduction = None;
        let r = trace::replay_in(eng, &ts).map_err(|m| {
            Diagnostics::from(Diagnostic::error(
                Code::SymbolicError,
                format!("internal error: the trace does not replay: {m}"),
            ))
        })?;
        drop(ts);
        Ok(trace::build(sys, r, end, self.opts.time_scale))
    }

    /// Replays a trace step by step (exact zones): every step must be enabled
    /// in the state the previous steps reach; returns whether the last state
    /// satisfies `predicate` somewhere (IR names, as in a query).
    ///
    /// # Errors
    /// A step that is not enabled ([`Code::SymbolicError`]), or an invalid predicate.
    pub fn replay(&self, trace: &SymbolicTrace, predicate: &str) -> Result<bool, Diagnostics> {
        let expr: plp_core::expr::Expr = predicate.parse().map_err(Diagnostics::from)?;
        let p = compile_predicate(&expr, self.net, Some(predicate))?;
        let (clocks, _) = check_clock_usage(&p, predicate)?;
        let sys = System::compile(self.net, &clocks)?;
        let ts = trace.transitions(&sys);
        let r = trace::replay(&sys, &ts)
            .map_err(|m| Diagnostics::from(Diagnostic::error(Code::SymbolicError, m)))?;
        let last = &r.last;
        let mut succ = Vec::new();
        let mut eng = r.engine;
        eng.successors(last, &mut succ)?;
        let en: Vec<Dbm> = succ.iter().map(|s| s.enabling.clone()).collect();
        let z = sat(&p.root, false, &eng, last, Some(&en)).map_err(|e| {
            Diagnostics::from(Diagnostic::error(Code::SymbolicError, e.to_string()))
        })?;
        Ok(!z.is_empty())
    }
}

fn table_states(table: &Passed, path: &[u32]) -> Vec<SymState> {
    path.iter()
        .filter_map(|&k| table.entries.get(k as usize).map(|e| e.state.clone()))
        .collect()
}

fn ending(e: &Ending) -> TraceEnd {
    match e {
        Ending::Cycle(k) => TraceEnd::Cycle { back_to: *k },
        Ending::TimeDiverges => TraceEnd::TimeDiverges,
        Ending::Deadlock => TraceEnd::Deadlock,
    }
}
