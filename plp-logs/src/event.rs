//! The events of an execution log: what one record says.
//!
//! A record is one JSON object (a JSON Lines line, a CSV row with these
//! fields as columns, or the text of an MCAP message):
//!
//! ```json
//! {"t": 12.5, "plp": "open_door", "event": "start", "params": {"destination": 2}, "vars": {"door_open": false}}
//! {"t": 15.1, "plp": "open_door", "event": "end", "outcome": "success"}
//! {"t": 15.1, "plp": "open_door", "event": "end", "outcome": "failure", "mode": "stuck"}
//! {"t": 15.3, "event": "var", "var": "door_open", "value": true}
//! ```
//!
//! | field | events | meaning |
//! |---|---|---|
//! | `t` | all | when, in the model's time units (readers multiply by `--time-scale`) |
//! | `event` | all | `start`, `end` or `var` |
//! | `plp` | start, end | the PLP's name |
//! | `id` | start, end | pairs a start with its end when runs of one PLP overlap (string or number) |
//! | `params` | start | the values the run was started with |
//! | `vars` | start, end | variables' values at that moment (what the robot knows) |
//! | `outcome` | end | `success` or `failure` |
//! | `mode` | end | the failure mode of a failure (absent: a general failure) |
//! | `observed` | end | the value an observe PLP reported |
//! | `var`, `value` | var | a variable and its new value |
//!
//! Values are booleans or numbers.

use std::io::{self, Write};

use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

use plp_core::Decimal;
pub use plp_core::model::Value;

/// One record of an execution log.
///
/// ```
/// use plp_logs::{Event, EventKind, LoggedOutcome};
/// let e = Event::end(15.1, "open_door", LoggedOutcome::failure("stuck"));
/// assert_eq!(
///     e.to_json_line(),
///     r#"{"t":15.1,"plp":"open_door","event":"end","outcome":"failure","mode":"stuck"}"#
/// );
/// assert_eq!(e.plp(), Some("open_door"));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// When, in the model's time units.
    pub t: f64,
    /// What happened.
    pub kind: EventKind,
}

/// What happened at an [`Event`].
#[derive(Debug, Clone, PartialEq)]
pub enum EventKind {
    /// A run of a PLP started.
    Start {
        /// The PLP.
        plp: String,
        /// Pairs this start with its end when runs of the PLP overlap.
        id: Option<String>,
        /// The parameters the run was started with.
        params: Vec<(String, Value)>,
        /// Variables' values at the start.
        vars: Vec<(String, Value)>,
    },
    /// A run of a PLP ended.
    End {
        /// The PLP.
        plp: String,
        /// The `id` of its start, if it had one.
        id: Option<String>,
        /// How it ended.
        outcome: LoggedOutcome,
        /// The value an observe PLP reported.
        observed: Option<Value>,
        /// Variables' values at the end (e.g. an observation's ground truth).
        vars: Vec<(String, Value)>,
    },
    /// A variable took a new value.
    Var {
        /// The variable.
        var: String,
        /// Its value from now on.
        value: Value,
    },
}

/// How a logged run ended.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum LoggedOutcome {
    /// It succeeded.
    Success,
    /// It failed: in this failure mode, or a general failure when `None`.
    Failure {
        /// The failure mode's name.
        mode: Option<String>,
    },
}

impl LoggedOutcome {
    /// A failure in the named mode.
    pub fn failure(mode: impl Into<String>) -> LoggedOutcome {
        LoggedOutcome::Failure {
            mode: Some(mode.into()),
        }
    }

    /// Whether it is a success.
    pub fn is_success(&self) -> bool {
        matches!(self, LoggedOutcome::Success)
    }
}

impl Event {
    /// A start without parameters or variables.
    pub fn start(t: f64, plp: impl Into<String>) -> Event {
        Event {
            t,
            kind: EventKind::Start {
                plp: plp.into(),
                id: None,
                params: Vec::new(),
                vars: Vec::new(),
            },
        }
    }

    /// An end with this outcome.
    pub fn end(t: f64, plp: impl Into<String>, outcome: LoggedOutcome) -> Event {
        Event {
            t,
            kind: EventKind::End {
                plp: plp.into(),
                id: None,
                outcome,
                observed: None,
                vars: Vec::new(),
            },
        }
    }

    /// A variable change.
    pub fn var(t: f64, var: impl Into<String>, value: impl Into<Value>) -> Event {
        Event {
            t,
            kind: EventKind::Var {
                var: var.into(),
                value: value.into(),
            },
        }
    }

    /// The same event with a parameter (starts only; others are unchanged).
    pub fn with_param(mut self, name: impl Into<String>, value: impl Into<Value>) -> Event {
        if let EventKind::Start { params, .. } = &mut self.kind {
            params.push((name.into(), value.into()));
        }
        self
    }

    /// The same event with a variable's value (starts and ends).
    pub fn with_var(mut self, name: impl Into<String>, value: impl Into<Value>) -> Event {
        if let EventKind::Start { vars, .. } | EventKind::End { vars, .. } = &mut self.kind {
            vars.push((name.into(), value.into()));
        }
        self
    }

    /// The same event with an `id` (starts and ends).
    pub fn with_id(mut self, run: impl Into<String>) -> Event {
        if let EventKind::Start { id, .. } | EventKind::End { id, .. } = &mut self.kind {
            *id = Some(run.into());
        }
        self
    }

    /// The same end with the observed value (ends only).
    pub fn with_observed(mut self, value: impl Into<Value>) -> Event {
        if let EventKind::End { observed, .. } = &mut self.kind {
            *observed = Some(value.into());
        }
        self
    }

    /// The PLP a start or end is about.
    pub fn plp(&self) -> Option<&str> {
        match &self.kind {
            EventKind::Start { plp, .. } | EventKind::End { plp, .. } => Some(plp),
            EventKind::Var { .. } => None,
        }
    }

    /// The record as one line of JSON (no newline), in the documented shape.
    pub fn to_json_line(&self) -> String {
        let mut out = Vec::with_capacity(96);
        // Writing into a Vec cannot fail.
        let _ = self.write_json(&mut out);
        String::from_utf8(out).unwrap_or_default()
    }

    /// Writes the record as one line of JSON (no newline).
    ///
    /// # Errors
    /// What the writer reports.
    pub fn write_json<W: Write>(&self, out: W) -> io::Result<()> {
        let mut ser = serde_json::Serializer::new(out);
        self.serialize(&mut ser).map_err(io::Error::other)
    }
}

/// A value as JSON: a boolean, an integer, or a number with a fraction.
struct JsonValue<'a>(&'a Value);

impl Serialize for JsonValue<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match *self.0 {
            Value::Bool(b) => s.serialize_bool(b),
            Value::Num(d) => match d.to_i64() {
                Some(i) => s.serialize_i64(i),
                None => s.serialize_f64(d.to_f64()),
            },
        }
    }
}

struct JsonMap<'a>(&'a [(String, Value)]);

impl Serialize for JsonMap<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in self.0 {
            m.serialize_entry(k, &JsonValue(v))?;
        }
        m.end()
    }
}

impl Serialize for Event {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("t", &self.t)?;
        match &self.kind {
            EventKind::Start {
                plp,
                id,
                params,
                vars,
            } => {
                m.serialize_entry("plp", plp)?;
                m.serialize_entry("event", "start")?;
                if let Some(id) = id {
                    m.serialize_entry("id", id)?;
                }
                if !params.is_empty() {
                    m.serialize_entry("params", &JsonMap(params))?;
                }
                if !vars.is_empty() {
                    m.serialize_entry("vars", &JsonMap(vars))?;
                }
            }
            EventKind::End {
                plp,
                id,
                outcome,
                observed,
                vars,
            } => {
                m.serialize_entry("plp", plp)?;
                m.serialize_entry("event", "end")?;
                if let Some(id) = id {
                    m.serialize_entry("id", id)?;
                }
                match outcome {
                    LoggedOutcome::Success => m.serialize_entry("outcome", "success")?,
                    LoggedOutcome::Failure { mode } => {
                        m.serialize_entry("outcome", "failure")?;
                        if let Some(mode) = mode {
                            m.serialize_entry("mode", mode)?;
                        }
                    }
                }
                if let Some(v) = observed {
                    m.serialize_entry("observed", &JsonValue(v))?;
                }
                if !vars.is_empty() {
                    m.serialize_entry("vars", &JsonMap(vars))?;
                }
            }
            EventKind::Var { var, value } => {
                m.serialize_entry("event", "var")?;
                m.serialize_entry("var", var)?;
                m.serialize_entry("value", &JsonValue(value))?;
            }
        }
        m.end()
    }
}

/// A number read from a log as a model value (exact for what `f64`
/// prints; `None` for NaN and infinities).
///
/// ```
/// use plp_logs::event::number;
/// assert_eq!(number(2.5).map(|v| v.to_string()), Some("2.5".into()));
/// assert_eq!(number(f64::NAN), None);
/// ```
pub fn number(x: f64) -> Option<Value> {
    Decimal::from_f64(x).map(Value::Num)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_is_written() {
        let e = Event::start(12.5, "open_door")
            .with_param("destination", 2)
            .with_var("door_open", false)
            .with_id("7");
        assert_eq!(
            e.to_json_line(),
            r#"{"t":12.5,"plp":"open_door","event":"start","id":"7","params":{"destination":2},"vars":{"door_open":false}}"#
        );
        let o = Event::end(3.0, "look", LoggedOutcome::Success).with_observed(1);
        assert_eq!(
            o.to_json_line(),
            r#"{"t":3.0,"plp":"look","event":"end","outcome":"success","observed":1}"#
        );
        let v = Event::var(15.3, "door_open", true);
        assert_eq!(
            v.to_json_line(),
            r#"{"t":15.3,"event":"var","var":"door_open","value":true}"#
        );
        let g = Event::end(1.0, "p", LoggedOutcome::Failure { mode: None });
        assert_eq!(
            g.to_json_line(),
            r#"{"t":1.0,"plp":"p","event":"end","outcome":"failure"}"#
        );
    }
}
