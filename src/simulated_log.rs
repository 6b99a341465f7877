//! Execution logs of simulated runs: what a robot that behaves exactly as
//! its PLPs declare would log, in the record format of [`plp_logs`].
//!
//! Each simulated run is one mission: the runs are laid end to end, run `r`
//! starting at time `r · T` (`T` the time bound), and every run begins with
//! `var` records for the variables whose value differs from what the log
//! last said (all of them before the first run), so that a reader knows the
//! state at every moment. A PLP run becomes a `start` record (with its
//! parameters) and an `end` record (its outcome, failure mode, and for an
//! observe PLP the observed value); a failure that is not a failure mode
//! carries its name as the mode (`precondition`, `concurrent_0`, …), and the
//! general failure none. A PLP still running when its mission reaches `T`
//! is left out. Runs are seeded as the statistical engine seeds them, so the
//! same seed gives the same log.
//!
//! ```
//! use plp::simulated_log::{SimulatedLog, simulate_log};
//! let door = plp::reference::door_crossing()?;
//! let log = simulate_log(&door, &SimulatedLog { runs: 20, time_bound: 60.0, seed: 7 })?;
//! let learned = plp::logs::learn::learn(
//!     log.into_iter().zip(1..),
//!     Some(&door),
//!     Default::default(),
//! )?;
//! // Every mission drives to the door first.
//! let move_to = learned.plp("move_to").unwrap();
//! assert!(move_to.runs >= 20);
//! # Ok::<(), plp::Diagnostics>(())
//! ```

use plp_core::Diagnostics;
use plp_core::ir::VarId;
use plp_core::model::{PlpBody, System, VarType};
use plp_core::translate::{status, translate};
use plp_logs::{Event, EventKind, LoggedOutcome, Value};
use plp_verify::Checker;
use plp_verify::record::{Recorded, RunState};

/// Which runs to log.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulatedLog {
    /// How many missions.
    pub runs: u64,
    /// How long each mission lasts, in the model's time units.
    pub time_bound: f64,
    /// The master seed (run `i` is seeded from `(seed, i)`).
    pub seed: u64,
}

impl Default for SimulatedLog {
    fn default() -> SimulatedLog {
        SimulatedLog {
            runs: 100,
            time_bound: 100.0,
            seed: plp_verify::DEFAULT_SEED,
        }
    }
}

/// What one watched variable stands for.
#[derive(Debug, Clone)]
enum Watch {
    /// The status of PLP `i`.
    Status(usize),
    /// System variable `i`.
    Variable(usize),
}

/// What the log needs to know of one PLP.
struct PlpLog {
    name: String,
    failures: Vec<String>,
    /// Mode names are written as they are; the general failure without one.
    params: Vec<(String, VarId, VarType)>,
    /// An observe PLP's output.
    output: Option<(VarId, VarType)>,
    running: bool,
}

/// Simulates missions of a system and returns their execution log (see the
/// [module](self) docs).
///
/// # Errors
/// What translation or the simulator reports, and a time bound or run
/// count that is not a positive number.
pub fn simulate_log(system: &System, options: &SimulatedLog) -> Result<Vec<Event>, Diagnostics> {
    let mut events = Vec::new();
    simulate_log_into(system, options, &mut |e| events.push(e))?;
    Ok(events)
}

/// As [`simulate_log`], handing each record to `sink` as it is made.
///
/// # Errors
/// As [`simulate_log`].
pub fn simulate_log_into(
    system: &System,
    options: &SimulatedLog,
    sink: &mut dyn FnMut(Event),
) -> Result<(), Diagnostics> {
    if !(options.time_bound.is_finite() && options.time_bound > 0.0) {
        return Err(Diagnostics::from(plp_core::Diagnostic::error(
            plp_core::Code::InvalidOption,
            format!(
                "the time bound of the simulated missions is {}; it must be a positive number",
                options.time_bound
            ),
        )));
    }
    let t = translate(system)?;
    let ticks = t.scales.time as f64;
    let mut plps: Vec<PlpLog> = Vec::new();
    let mut watched: Vec<VarId> = Vec::new();
    let mut what: Vec<(VarId, Watch)> = Vec::new();
    for p in &system.plps {
        let Some(st) = t.plp_status(&p.name) else {
            continue;
        };
        let params = p
            .parameters
            .iter()
            .filter_map(|q| {
                Some((
                    q.name.clone(),
                    t.plp_parameter(&p.name, &q.name)?,
                    q.ty.clone(),
                ))
            })
            .collect();
        let output = match &p.body {
            PlpBody::Observe(o) => t
                .plp_parameter(&p.name, &o.output)
                .zip(p.parameter(&o.output).map(|q| q.ty.clone()))
                .or_else(|| {
                    t.variable(&o.output)
                        .zip(system.variable(&o.output).map(|v| v.ty.clone()))
                }),
            _ => None,
        };
        what.push((st, Watch::Status(plps.len())));
        watched.push(st);
        plps.push(PlpLog {
            name: p.name.clone(),
            failures: p.failure_names(),
            params,
            output,
            running: false,
        });
    }
    let mut vars: Vec<(String, VarId, VarType, Option<Value>)> = Vec::new();
    for v in &system.variables {
        if let Some(id) = t.variable(&v.name) {
            what.push((id, Watch::Variable(vars.len())));
            watched.push(id);
            vars.push((v.name.clone(), id, v.ty.clone(), None));
        }
    }
    what.sort_by_key(|(id, _)| id.index());
    let find = |id: VarId| -> Option<&Watch> {
        what.binary_search_by_key(&id.index(), |(v, _)| v.index())
            .ok()
            .map(|i| &what[i].1)
    };
    let opts = plp_verify::Options {
        seed: options.seed,
        ..plp_verify::Options::default()
    };
    let checker = Checker::with_options(&t.network, opts);
    let bound = options.time_bound;
    // One mission's records, held until it ends (to drop unfinished runs).
    let mut mission: Vec<Event> = Vec::new();
    let mut offset = 0.0;
    let value = |ty: &VarType, state: &RunState<'_, '_>, id: VarId| {
        state.int(id).map(|units| t.model_value(ty, units))
    };
    checker.record(
        options.runs,
        bound * ticks,
        &watched,
        &mut |r: &Recorded<'_>, state| match r {
            Recorded::Begin { run } => {
                offset = *run as f64 * bound;
                for (name, id, ty, last) in &mut vars {
                    let now = value(ty, state, *id);
                    if now.is_some() && now != *last {
                        *last = now;
                        if let Some(v) = now {
                            mission.push(Event::var(offset, name.clone(), v));
                        }
                    }
                }
                for p in &mut plps {
                    p.running = false;
                }
            }
            Recorded::Write {
                time,
                var,
                value: units,
                ..
            } => {
                let at = offset + time / ticks;
                match find(*var) {
                    Some(Watch::Variable(i)) => {
                        let (name, _, ty, last) = &mut vars[*i];
                        let now = Some(t.model_value(ty, *units));
                        if now != *last {
                            *last = now;
                            if let Some(v) = now {
                                mission.push(Event::var(at, name.clone(), v));
                            }
                        }
                    }
                    Some(Watch::Status(i)) => {
                        let p = &mut plps[*i];
                        let start = |p: &PlpLog| {
                            let params = p
                                .params
                                .iter()
                                .filter_map(|(n, id, ty)| Some((n.clone(), value(ty, state, *id)?)))
                                .collect();
                            Event {
                                t: at,
                                kind: EventKind::Start {
                                    plp: p.name.clone(),
                                    id: None,
                                    params,
                                    vars: Vec::new(),
                                },
                            }
                        };
                        match *units {
                            status::RUNNING => {
                                mission.push(start(p));
                                p.running = true;
                            }
                            status::SUCCEEDED => {
                                let mut end =
                                    Event::end(at, p.name.clone(), LoggedOutcome::Success);
                                if let Some((id, ty)) = &p.output
                                    && let Some(v) = value(ty, state, *id)
                                {
                                    end = end.with_observed(v);
                                }
                                mission.push(end);
                                p.running = false;
                            }
                            code if code >= status::FAILED => {
                                if !p.running {
                                    // A failure decided at the start (a precondition).
                                    mission.push(start(p));
                                }
                                let k =
                                    usize::try_from(code - status::FAILED).unwrap_or(usize::MAX);
                                let mode = p
                                    .failures
                                    .get(k)
                                    .filter(|m| m.as_str() != "general")
                                    .cloned();
                                mission.push(Event::end(
                                    at,
                                    p.name.clone(),
                                    LoggedOutcome::Failure { mode },
                                ));
                                p.running = false;
                            }
                            _ => {}
                        }
                    }
                    None => {}
                }
            }
            Recorded::End { .. } => {
                // Drop the starts of runs the mission's end cut off.
                for p in &plps {
                    if p.running
                        && let Some(k) = mission.iter().rposition(
                            |e| matches!(&e.kind, EventKind::Start { plp, .. } if *plp == p.name),
                        )
                    {
                        mission.remove(k);
                    }
                }
                for e in mission.drain(..) {
                    sink(e);
                }
            }
        },
    )
}
