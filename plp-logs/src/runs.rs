//! Pairing a log's starts and ends into runs.
//!
//! A run is a start and the end that follows it for the same PLP (and the
//! same `id`, when the log gives one: runs of one PLP that overlap must
//! carry ids). The [`Pairer`] also follows the variables the log reports —
//! `var` events and the `vars` of starts and ends — so that a run knows the
//! values of the variables it was asked to track at its start and at its end
//! (the conditions of conditional probabilities, `--by` names, an
//! observation's ground truth).
//!
//! ```
//! use plp_logs::runs::Pairer;
//! use plp_logs::{Event, LoggedOutcome};
//! let mut p = Pairer::new(vec!["door_open".into()]);
//! assert!(p.push(Event::var(0.0, "door_open", false), 1).unwrap().is_none());
//! assert!(p.push(Event::start(1.0, "open_door"), 2).unwrap().is_none());
//! p.push(Event::var(2.0, "door_open", true), 3).unwrap();
//! let run = p.push(Event::end(4.5, "open_door", LoggedOutcome::Success), 4).unwrap().unwrap();
//! assert_eq!(run.duration(), 3.5);
//! assert_eq!(run.at_start[0], Some(false.into()));
//! assert_eq!(run.at_end[0], Some(true.into()));
//! ```

use plp_core::hash::HashMap;
use plp_core::{Code, Diagnostic, Diagnostics};

use crate::event::{Event, EventKind, LoggedOutcome, Value};

/// One run of a PLP: its start, its end and what the log said about them.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The PLP.
    pub plp: String,
    /// The `id` that paired the start with the end, if any.
    pub id: Option<String>,
    /// When it started.
    pub start: f64,
    /// When it ended.
    pub end: f64,
    /// The parameters it was started with.
    pub params: Vec<(String, Value)>,
    /// The tracked variables' values at the start (in the order the
    /// [`Pairer`] was given them; `None`: not reported yet).
    pub at_start: Box<[Option<Value>]>,
    /// The tracked variables' values at the end.
    pub at_end: Box<[Option<Value>]>,
    /// How it ended.
    pub outcome: LoggedOutcome,
    /// What an observe PLP reported.
    pub observed: Option<Value>,
    /// The record number of its start.
    pub record: u64,
}

impl Run {
    /// How long it ran.
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }

    /// The value of a parameter it was started with.
    pub fn param(&self, name: &str) -> Option<Value> {
        self.params.iter().find(|(k, _)| k == name).map(|(_, v)| *v)
    }
}

/// A run that has started and not ended yet.
#[derive(Debug, Clone)]
struct Open {
    start: f64,
    params: Vec<(String, Value)>,
    at_start: Box<[Option<Value>]>,
    record: u64,
}

/// Pairs starts with ends, in log order (see the [module](self) docs).
#[derive(Debug, Clone, Default)]
pub struct Pairer {
    tracked: Vec<String>,
    index: HashMap<String, usize>,
    values: Vec<Option<Value>>,
    open: HashMap<(String, Option<String>), Open>,
}

impl Pairer {
    /// A pairer that records these variables' values at each run's start and end.
    pub fn new(tracked: Vec<String>) -> Pairer {
        let index = tracked
            .iter()
            .enumerate()
            .map(|(i, n)| (n.clone(), i))
            .collect();
        Pairer {
            values: vec![None; tracked.len()],
            tracked,
            index,
            open: HashMap::default(),
        }
    }

    /// The tracked variables, in order.
    pub fn tracked(&self) -> &[String] {
        &self.tracked
    }

    fn note(&mut self, vars: &[(String, Value)]) {
        for (k, v) in vars {
            if let Some(&i) = self.index.get(k.as_str()) {
                self.values[i] = Some(*v);
            }
        }
    }

    /// Takes the next event (with its record number): the run it ends, if any.
    ///
    /// # Errors
    /// `PLP0906` for an end without a running start of that PLP and id, or
    /// a second start of a run that is still open. The pairer is unchanged
    /// by a rejected event.
    pub fn push(&mut self, event: Event, record: u64) -> Result<Option<Run>, Diagnostic> {
        let t = event.t;
        match event.kind {
            EventKind::Var { var, value } => {
                if let Some(&i) = self.index.get(var.as_str()) {
                    self.values[i] = Some(value);
                }
                Ok(None)
            }
            EventKind::Start {
                plp,
                id,
                params,
                vars,
            } => {
                let key = (plp, id);
                if let Some(o) = self.open.get(&key) {
                    return Err(pairing(format!(
                        "`{}`{} starts again at t = {t}, but its run started at t = {} (record {}) has not ended",
                        key.0,
                        id_text(&key.1),
                        o.start,
                        o.record
                    ))
                    .with_help(
                        "runs of one PLP that overlap must carry an `id` that pairs each start with its end",
                    ));
                }
                self.note(&vars);
                let at_start = self.values.clone().into_boxed_slice();
                self.open.insert(
                    key,
                    Open {
                        start: t,
                        params,
                        at_start,
                        record,
                    },
                );
                Ok(None)
            }
            EventKind::End {
                plp,
                id,
                outcome,
                observed,
                vars,
            } => {
                let key = (plp, id);
                let Some(open) = self.open.remove(&key) else {
                    return Err(pairing(format!(
                        "`{}`{} ends at t = {t}, but no run of it started",
                        key.0,
                        id_text(&key.1)
                    ))
                    .with_help("log every start; an end carries the `id` of its start, if any"));
                };
                self.note(&vars);
                let (plp, id) = key;
                Ok(Some(Run {
                    plp,
                    id,
                    start: open.start,
                    end: t,
                    params: open.params,
                    at_start: open.at_start,
                    at_end: self.values.clone().into_boxed_slice(),
                    outcome,
                    observed,
                    record: open.record,
                }))
            }
        }
    }

    /// Ends the log: a warning for each run still open, in the order they started.
    pub fn finish(self) -> Diagnostics {
        let mut open: Vec<_> = self.open.into_iter().collect();
        open.sort_by_key(|(_, o)| o.record);
        open.into_iter()
            .map(|((plp, id), o)| {
                Diagnostic::warning(
                    Code::LogPairing,
                    format!(
                        "`{plp}`{} started at t = {} (record {}) and never ended: the run is left out",
                        id_text(&id),
                        o.start,
                        o.record
                    ),
                )
            })
            .collect()
    }
}

fn id_text(id: &Option<String>) -> String {
    id.as_ref()
        .map(|i| format!(" (id {i})"))
        .unwrap_or_default()
}

fn pairing(message: String) -> Diagnostic {
    Diagnostic::error(Code::LogPairing, message)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlapping_runs_pair_by_id() {
        let mut p = Pairer::new(Vec::new());
        p.push(Event::start(0.0, "scan").with_id("a"), 1)
            .expect("accepted");
        p.push(Event::start(1.0, "scan").with_id("b"), 2)
            .expect("accepted");
        let b = p
            .push(
                Event::end(2.0, "scan", LoggedOutcome::Success).with_id("b"),
                3,
            )
            .expect("accepted")
            .expect("a run");
        assert_eq!((b.start, b.record), (1.0, 2));
        let a = p
            .push(
                Event::end(5.0, "scan", LoggedOutcome::Success).with_id("a"),
                4,
            )
            .expect("accepted")
            .expect("a run");
        assert_eq!(a.duration(), 5.0);
        assert!(p.finish().is_empty());
    }

    #[test]
    fn unmatched_events_are_reported() {
        let mut p = Pairer::new(Vec::new());
        let e = p
            .push(Event::end(1.0, "open_door", LoggedOutcome::Success), 7)
            .expect_err("rejected");
        assert_eq!(e.code, Code::LogPairing);
        assert!(e.message.contains("no run of it started"), "{e}");
        p.push(Event::start(2.0, "open_door"), 8).expect("accepted");
        let again = p
            .push(Event::start(3.0, "open_door"), 9)
            .expect_err("rejected");
        assert!(again.message.contains("record 8"), "{again}");
        let left = p.finish();
        assert_eq!(left.len(), 1);
        assert!(left.iter().all(|d| d.code == Code::LogPairing));
    }
}
