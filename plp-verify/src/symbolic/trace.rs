//! Witness and counterexample traces: as data, replayed, and printed in the
//! user's terms.
//!
//! A search returns a chain of stored states; [`transitions_of`] recovers the
//! transition between each pair (by recomputing the successors of the
//! earlier state). [`replay`] then re-executes the transitions from the
//! initial state **without extrapolation and with an extra clock `τ` that is
//! never reset** (global time): each step must be enabled in the state the
//! previous one produced — that is the replay check — and the range of `τ`
//! in the step's enabling zone is its **time window**: the times at which
//! the step can happen on some run along this prefix.
//!
//! Printed, a step names each automaton that moves, the locations it passes
//! (branchpoints by their role) and the role of the target location, e.g.
//! `open_door: start → choose → main (timed (runtime_success)), at t ∈ [3, 5]`.

use std::fmt;

use plp_core::diagnostic::{Code, Diagnostic};
use plp_core::ir::{Node, updates_to_uppaal};
use serde::{Deserialize, Serialize};

use super::dbm::{INF, is_weak, value};
use super::successor::{Engine, Move, Succ, SymState, Transition};
use super::system::System;
use crate::sim_network::Target;

/// The time window of a step, in clock ticks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Window {
    /// Earliest time.
    pub lower: i64,
    /// Whether the earliest time is excluded.
    pub lower_strict: bool,
    /// Latest time (`None`: unbounded).
    pub upper: Option<i64>,
    /// Whether the latest time is excluded.
    pub upper_strict: bool,
}

/// One automaton's part in a step.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct TraceMove {
    /// Automaton index.
    pub aut: u32,
    /// Automaton name.
    pub automaton: String,
    /// What the automaton stands for (`plp `open_door``, `node `n1` of graph `g``).
    pub origin: String,
    /// Edges taken, as local edge ids of the automaton.
    pub edges: Vec<u32>,
    /// Locations passed: source, branchpoints (by role), target.
    pub path: Vec<String>,
    /// The role of the target location (from the IR origins).
    pub role: String,
    /// The first edge's guard, printed (empty: none).
    pub guard: String,
    /// Its synchronisation (empty: none).
    pub sync: String,
    /// All updates of the edges taken, printed.
    pub updates: String,
}

/// One step of a trace.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct TraceStep {
    /// The automata that move (sender first, then receivers).
    pub moves: Vec<TraceMove>,
    /// When the step can happen.
    pub window: Window,
}

/// How a trace ends.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TraceEnd {
    /// The last state satisfies the target predicate (`E<>` witness, `A[]` counterexample).
    Reached,
    /// The last state loops back to the state after step `back_to` (0: the first state).
    Cycle {
        /// Index of the state looped back to.
        back_to: usize,
    },
    /// Time can diverge in the last state.
    TimeDiverges,
    /// The last state is (partly) deadlocked.
    Deadlock,
}

/// A witness or counterexample.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SymbolicTrace {
    /// The steps.
    pub steps: Vec<TraceStep>,
    /// How it ends.
    pub end: TraceEnd,
    /// Ticks per user time unit used for printing.
    pub time_scale: u64,
    /// The last state: non-initial locations, as `automaton.location`.
    pub final_locations: Vec<String>,
    /// The last state's clock zone, printed.
    pub final_zone: String,
}

/// The transitions between consecutive states of a path (states from one engine).
///
/// # Errors
/// [`Code::SymbolicError`] if a step cannot be matched (an internal error) or a runtime error.
pub fn transitions_of(
    eng: &mut Engine<'_>,
    states: &[SymState],
) -> Result<Vec<Transition>, Diagnostic> {
    let mut out = Vec::with_capacity(states.len().saturating_sub(1));
    let mut buf: Vec<Succ> = Vec::new();
    for w in states.windows(2) {
        buf.clear();
        eng.successors(&w[0], &mut buf)?;
        let found = buf
            .iter()
            .find(|s| s.state.disc == w[1].disc && w[1].zone.is_subset_of(&s.state.zone))
            .or_else(|| buf.iter().find(|s| s.state.disc == w[1].disc));
        match found {
            Some(s) => out.push(s.via.clone()),
            None => {
                return Err(Diagnostic::error(
                    Code::SymbolicError,
                    format!(
                        "internal error: step {} of the trace cannot be reconstructed",
                        out.len() + 1
                    ),
                ));
            }
        }
    }
    Ok(out)
}

/// The result of replaying transitions.
#[derive(Debug)]
pub struct Replayed<'s> {
    /// The engine (with the global-time clock) the states live in.
    pub engine: Engine<'s>,
    /// The state the steps reach (the initial state for no steps).
    pub last: SymState,
    /// The steps with their windows.
    pub steps: Vec<TraceStep>,
}

/// Replays transitions from the initial state (exact zones, global time).
///
/// # Errors
/// A message naming the first step that is not enabled.
pub fn replay<'s>(sys: &'s System<'s>, transitions: &[Transition]) -> Result<Replayed<'s>, String> {
    replay_in(Engine::new(sys), transitions)
}

/// [`replay`] in an existing engine (a search's), whose stores of discrete
/// states it reuses; its clocks and extrapolation are set up for the replay.
///
/// # Errors
/// As [`replay`].
pub fn replay_in<'s>(
    mut eng: Engine<'s>,
    transitions: &[Transition],
) -> Result<Replayed<'s>, String> {
    let sys = eng.sys;
    let tau = u32::try_from(sys.net.clocks().len()).unwrap_or(u32::MAX - 1);
    eng.extra_clocks = vec![tau];
    eng.extrapolate = false;
    let mut s = eng.initial().map_err(|d| d.message.clone())?;
    let mut steps = Vec::with_capacity(transitions.len());
    let mut buf: Vec<Succ> = Vec::new();
    for (k, t) in transitions.iter().enumerate() {
        buf.clear();
        eng.successors(&s, &mut buf)
            .map_err(|d| d.message.clone())?;
        let Some(next) = buf.iter().find(|x| &x.via == t) else {
            return Err(format!(
                "step {} ({}) is not enabled in the state reached by the steps before it",
                k + 1,
                describe(sys, t)
            ));
        };
        let (lo, lo_weak) = next.enabling.lower(tau);
        let hi = next.enabling.upper(tau);
        steps.push(TraceStep {
            moves: t.moves.iter().map(|m| trace_move(sys, m)).collect(),
            window: Window {
                lower: i64::from(lo),
                lower_strict: !lo_weak,
                upper: (hi != INF).then(|| i64::from(value(hi))),
                upper_strict: hi != INF && !is_weak(hi),
            },
        });
        s = next.state.clone();
    }
    Ok(Replayed {
        engine: eng,
        last: s,
        steps,
    })
}

fn describe(sys: &System<'_>, t: &Transition) -> String {
    t.moves
        .iter()
        .map(|m| {
            sys.net
                .automata()
                .get(m.aut as usize)
                .map_or("?", |a| a.name())
                .to_owned()
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn trace_move(sys: &System<'_>, m: &Move) -> TraceMove {
    let net = sys.net;
    let a = net.automata().get(m.aut as usize);
    let name = a.map_or_else(|| format!("automaton{}", m.aut), |a| a.name().to_owned());
    let origin = a.map_or_else(String::new, |a| a.origin().to_string());
    let mut path = Vec::new();
    let mut edges = Vec::new();
    let mut guard = String::new();
    let mut sync = String::new();
    let mut updates = Vec::new();
    let mut role = String::new();
    for (k, &ge) in m.edges.iter().enumerate() {
        let Some(em) = sys.model.edges.get(ge as usize) else {
            continue;
        };
        edges.push(em.local.0);
        let Some(e) = a.and_then(|a| a.edge(em.local)) else {
            continue;
        };
        let aut = a.map(|a| (a, a.node_name(e.source)));
        if k == 0 {
            if let Some((_, n)) = &aut {
                path.push(n.clone());
            }
            guard = e
                .guard
                .as_ref()
                .map(|g| g.to_uppaal(net))
                .unwrap_or_default();
            sync = e
                .sync
                .as_ref()
                .map(|s| s.to_uppaal(net))
                .unwrap_or_default();
        }
        if !e.updates.is_empty() {
            updates.push(updates_to_uppaal(&e.updates, net));
        }
        if let Some((a, _)) = aut {
            match e.target {
                Node::Location(l) => {
                    path.push(a.node_name(e.target));
                    role = a
                        .location(l)
                        .map_or_else(String::new, |x| x.origin.to_string());
                }
                Node::Branchpoint(b) => {
                    let r = a
                        .branchpoint(b)
                        .map(|x| x.origin.to_string())
                        .filter(|r| !r.is_empty())
                        .unwrap_or_else(|| a.node_name(e.target));
                    path.push(r);
                }
            }
        }
        let _ = matches!(em.target, Target::Loc(_));
    }
    TraceMove {
        aut: m.aut,
        automaton: name,
        origin,
        edges,
        path,
        role,
        guard,
        sync,
        updates: updates.join(", "),
    }
}

impl SymbolicTrace {
    /// The transitions of the trace (for replay), resolved against a compiled system.
    pub fn transitions(&self, sys: &System<'_>) -> Vec<Transition> {
        let mut base = Vec::with_capacity(sys.net.automata().len() + 1);
        let mut acc = 0u32;
        for a in sys.net.automata() {
            base.push(acc);
            acc += u32::try_from(a.edges().len()).unwrap_or(0);
        }
        self.steps
            .iter()
            .map(|st| Transition {
                moves: st
                    .moves
                    .iter()
                    .map(|m| Move {
                        aut: m.aut,
                        edges: m
                            .edges
                            .iter()
                            .map(|e| base.get(m.aut as usize).copied().unwrap_or(0) + e)
                            .collect(),
                    })
                    .collect(),
            })
            .collect()
    }
}

/// Formats ticks in user time units.
fn ticks(t: i64, scale: u64) -> String {
    if scale <= 1 {
        return t.to_string();
    }
    let s = scale as i64;
    let whole = t.div_euclid(s);
    let frac = t.rem_euclid(s);
    if frac == 0 {
        return whole.to_string();
    }
    let digits = (scale as f64).log10().ceil() as usize;
    let f = format!(
        "{:0>width$}",
        frac * 10i64.pow(digits as u32) / s,
        width = digits
    );
    format!("{whole}.{}", f.trim_end_matches('0'))
}

impl fmt::Display for Window {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.fmt_scaled(f, 1)
    }
}

impl Window {
    fn fmt_scaled(&self, f: &mut fmt::Formatter<'_>, scale: u64) -> fmt::Result {
        let open = if self.lower_strict { "(" } else { "[" };
        match self.upper {
            Some(u) if u == self.lower && !self.lower_strict && !self.upper_strict => {
                write!(f, "t = {}", ticks(u, scale))
            }
            Some(u) => write!(
                f,
                "t ∈ {open}{}, {}{}",
                ticks(self.lower, scale),
                ticks(u, scale),
                if self.upper_strict { ")" } else { "]" }
            ),
            None => write!(f, "t ∈ {open}{}, ∞)", ticks(self.lower, scale)),
        }
    }
}

impl fmt::Display for TraceMove {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.automaton, self.path.join(" → "))?;
        if !self.role.is_empty() {
            write!(f, " ({})", self.role)?;
        }
        Ok(())
    }
}

impl fmt::Display for SymbolicTrace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, s) in self.steps.iter().enumerate() {
            let moves: Vec<String> = s.moves.iter().map(ToString::to_string).collect();
            write!(f, "{:>4}. {}, at ", i + 1, moves.join("; "))?;
            s.window.fmt_scaled(f, self.time_scale)?;
            writeln!(f)?;
        }
        match &self.end {
            TraceEnd::Reached => write!(f, "      reached: ")?,
            TraceEnd::Cycle { back_to } => write!(
                f,
                "      then loops back to the state after step {back_to}: "
            )?,
            TraceEnd::TimeDiverges => write!(f, "      then time passes for ever in: ")?,
            TraceEnd::Deadlock => write!(f, "      then deadlocks in: ")?,
        }
        write!(f, "{}", self.final_locations.join(", "))?;
        if self.final_zone != "true" {
            write!(f, " with {}", self.final_zone)?;
        }
        Ok(())
    }
}

/// Builds the printable trace of a replay.
pub fn build(sys: &System<'_>, r: Replayed<'_>, end: TraceEnd, time_scale: u64) -> SymbolicTrace {
    let last = Some(&r.last);
    let mut final_locations = Vec::new();
    let mut final_zone = String::new();
    if let Some(s) = last {
        for a in 0..sys.n_aut {
            let gl = r.engine.loc(s.disc, a as u32);
            if gl != sys.initial(a) {
                let (an, ln) = sys.loc_name(gl);
                final_locations.push(format!("{an}.{ln}"));
            }
        }
        let tau = u32::try_from(sys.net.clocks().len()).unwrap_or(u32::MAX - 1);
        let mut z = s.zone.clone();
        z.retain_clocks(|c| c != tau);
        final_zone = z.to_string_with(&|c| {
            sys.net
                .clock_name(plp_core::ir::ClockId(c))
                .unwrap_or("?")
                .to_owned()
        });
    }
    SymbolicTrace {
        steps: r.steps,
        end,
        time_scale: time_scale.max(1),
        final_locations,
        final_zone,
    }
}
