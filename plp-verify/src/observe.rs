//! Run observers: what a query watches during a run — a path property
//! (`<> p`, `[] p`), the extreme value of an expression (`E[…](max: e)`),
//! trajectories (`simulate`), and a recorder of transitions for replays.
//!
//! Predicates are evaluated **incrementally**: after a transition, only if a
//! variable they read was written or an automaton whose location they test
//! moved. A predicate that reads a clock changes while time passes; it is
//! evaluated at every event (at the end of each delay and after each
//! transition) and at the end of the run. Between events it is not sampled,
//! so a clock predicate true only strictly inside a delay (`x > 2 && x < 3`
//! during one long delay) is missed — a documented limitation.

use plp_core::ir::eval::EvalError;
use plp_core::ir::{AutomatonId, VarId, updates_to_uppaal};
use serde::{Deserialize, Serialize};

use crate::predicate::Predicate;
use crate::sim::{Observer, RunEnd, Sim, edge_names};

/// A predicate and the test "did the last transition touch what it reads?".
#[derive(Debug, Clone, Copy)]
pub(crate) struct Watched<'p> {
    pub p: &'p Predicate,
    nvars: u32,
}

impl<'p> Watched<'p> {
    pub(crate) fn new(p: &'p Predicate, nvars: usize) -> Watched<'p> {
        Watched {
            p,
            nvars: u32::try_from(nvars).unwrap_or(u32::MAX),
        }
    }

    #[inline]
    fn touched(&self, s: &Sim<'_>) -> bool {
        self.p.reads_clock
            || s.written()
                .iter()
                .any(|&k| k < self.nvars && self.p.vars.binary_search(&VarId(k)).is_ok())
            || s.moved()
                .iter()
                .any(|&a| self.p.automata.binary_search(&AutomatonId(a)).is_ok())
    }
}

/// Watches `<> p` or `[] p`.
#[derive(Debug, Clone)]
pub(crate) struct PathObs<'p> {
    w: Watched<'p>,
    always: bool,
    stop_early: bool,
    pub initial: Option<bool>,
    pub ever_true: bool,
    pub ever_false: bool,
}

impl<'p> PathObs<'p> {
    pub(crate) fn new(w: Watched<'p>, always: bool, stop_early: bool) -> PathObs<'p> {
        PathObs {
            w,
            always,
            stop_early,
            initial: None,
            ever_true: false,
            ever_false: false,
        }
    }

    /// Whether the path formula held on the run (so far).
    pub(crate) fn outcome(&self) -> bool {
        if self.always {
            !self.ever_false
        } else {
            self.ever_true
        }
    }

    /// Whether the predicate took both values.
    pub(crate) fn changed(&self) -> bool {
        self.ever_true && self.ever_false
    }

    fn record(&mut self, v: bool) -> bool {
        if self.initial.is_none() {
            self.initial = Some(v);
        }
        if v {
            self.ever_true = true;
        } else {
            self.ever_false = true;
        }
        let decided = if self.always { !v } else { v };
        !(decided && self.stop_early)
    }

    fn check(&mut self, s: &Sim<'_>, t: f64) -> Result<bool, EvalError> {
        let v = self.w.p.holds(&s.at(t))?;
        Ok(self.record(v))
    }
}

impl Observer for PathObs<'_> {
    fn start(&mut self, s: &Sim<'_>) -> Result<bool, EvalError> {
        self.check(s, s.now)
    }
    fn before_delay(&mut self, s: &Sim<'_>, t: f64) -> Result<bool, EvalError> {
        if self.w.p.reads_clock {
            self.check(s, t)
        } else {
            Ok(true)
        }
    }
    fn after_step(&mut self, s: &Sim<'_>) -> Result<bool, EvalError> {
        if self.w.touched(s) {
            self.check(s, s.now)
        } else {
            Ok(true)
        }
    }
    fn end(&mut self, s: &Sim<'_>, t: f64, end: &RunEnd) {
        if self.w.p.reads_clock
            && !matches!(end, RunEnd::Decided { .. } | RunEnd::Error { .. })
            && let Ok(v) = self.w.p.holds(&s.at(t))
        {
            self.record(v);
        }
    }
}

/// Watches the largest or smallest value of an expression.
#[derive(Debug, Clone)]
pub(crate) struct ExtremeObs<'p> {
    w: Watched<'p>,
    max: bool,
    pub best: f64,
}

impl<'p> ExtremeObs<'p> {
    pub(crate) fn new(w: Watched<'p>, max: bool) -> ExtremeObs<'p> {
        ExtremeObs {
            w,
            max,
            best: if max {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            },
        }
    }
    fn see(&mut self, s: &Sim<'_>, t: f64) -> Result<bool, EvalError> {
        let v = self.w.p.value(&s.at(t))?;
        self.best = if self.max {
            self.best.max(v)
        } else {
            self.best.min(v)
        };
        Ok(true)
    }
}

impl Observer for ExtremeObs<'_> {
    fn start(&mut self, s: &Sim<'_>) -> Result<bool, EvalError> {
        self.see(s, s.now)
    }
    fn before_delay(&mut self, s: &Sim<'_>, t: f64) -> Result<bool, EvalError> {
        if self.w.p.reads_clock {
            self.see(s, t)
        } else {
            Ok(true)
        }
    }
    fn after_step(&mut self, s: &Sim<'_>) -> Result<bool, EvalError> {
        if self.w.touched(s) {
            self.see(s, s.now)
        } else {
            Ok(true)
        }
    }
    fn end(&mut self, s: &Sim<'_>, t: f64, end: &RunEnd) {
        if self.w.p.reads_clock && !matches!(end, RunEnd::Error { .. }) {
            let _ = self.see(s, t);
        }
    }
}

/// Records the trajectory of each expression: a point at the start, at each
/// change, and at the end.
#[derive(Debug, Clone)]
pub(crate) struct TrajObs<'p> {
    ws: Vec<Watched<'p>>,
    pub series: Vec<Vec<(f64, f64)>>,
    pub filter: Option<PathObs<'p>>,
}

impl<'p> TrajObs<'p> {
    pub(crate) fn new(ws: Vec<Watched<'p>>, filter: Option<PathObs<'p>>) -> TrajObs<'p> {
        let n = ws.len();
        TrajObs {
            ws,
            series: vec![Vec::new(); n],
            filter,
        }
    }

    fn point(&mut self, i: usize, t: f64, v: f64, force: bool) {
        let Some(s) = self.series.get_mut(i) else {
            return;
        };
        match s.last() {
            Some(&(lt, lv)) if !force && (lv == v || (lv.is_nan() && v.is_nan())) && lt <= t => {}
            Some(&(lt, lv)) if force && lt == t && lv == v => {}
            _ => s.push((t, v)),
        }
    }
}

impl Observer for TrajObs<'_> {
    fn start(&mut self, s: &Sim<'_>) -> Result<bool, EvalError> {
        for i in 0..self.ws.len() {
            let v = self.ws[i].p.value(&s.at(s.now))?;
            self.point(i, s.now, v, true);
        }
        if let Some(f) = &mut self.filter {
            f.start(s)?;
        }
        Ok(true)
    }
    fn before_delay(&mut self, s: &Sim<'_>, t: f64) -> Result<bool, EvalError> {
        for i in 0..self.ws.len() {
            if self.ws[i].p.reads_clock {
                let v = self.ws[i].p.value(&s.at(t))?;
                self.point(i, t, v, true);
            }
        }
        if let Some(f) = &mut self.filter {
            f.before_delay(s, t)?;
        }
        Ok(true)
    }
    fn after_step(&mut self, s: &Sim<'_>) -> Result<bool, EvalError> {
        for i in 0..self.ws.len() {
            if self.ws[i].touched(s) {
                let v = self.ws[i].p.value(&s.at(s.now))?;
                self.point(i, s.now, v, false);
            }
        }
        if let Some(f) = &mut self.filter {
            f.after_step(s)?;
        }
        Ok(true)
    }
    fn end(&mut self, s: &Sim<'_>, t: f64, end: &RunEnd) {
        if !matches!(end, RunEnd::Error { .. }) {
            for i in 0..self.ws.len() {
                if let Ok(v) = self.ws[i].p.value(&s.at(t)) {
                    self.point(i, t, v, true);
                }
            }
        }
        if let Some(f) = &mut self.filter {
            f.end(s, t, end);
        }
    }
}

/// One transition of a trace: what one automaton did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TraceStep {
    /// When.
    pub time: f64,
    /// The automaton that moved.
    pub automaton: String,
    /// Its source location.
    pub from: String,
    /// Its target location (after any branchpoints).
    pub to: String,
    /// The synchronisation of its first edge (`go!`, `go?`), if any.
    pub sync: Option<String>,
    /// Every update it ran, in order, in UPPAAL syntax.
    pub updates: String,
    /// Whether it was dragged along by another automaton's send.
    pub received: bool,
}

impl std::fmt::Display for TraceStep {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "t={:<12} {}{}: {} → {}",
            format!("{:.6}", self.time),
            if self.received { "  ↳ " } else { "" },
            self.automaton,
            self.from,
            self.to
        )?;
        if let Some(s) = &self.sync {
            write!(f, "  [{s}]")?;
        }
        if !self.updates.is_empty() {
            write!(f, "  {{{}}}", self.updates)?;
        }
        Ok(())
    }
}

/// Records every transition, then forwards to another observer.
pub(crate) struct Tracing<'o, O> {
    pub inner: &'o mut O,
    pub steps: Vec<TraceStep>,
}

impl<O: Observer> Observer for Tracing<'_, O> {
    fn start(&mut self, s: &Sim<'_>) -> Result<bool, EvalError> {
        self.inner.start(s)
    }
    fn reads_fired(&self) -> bool {
        true
    }
    fn before_delay(&mut self, s: &Sim<'_>, t: f64) -> Result<bool, EvalError> {
        self.inner.before_delay(s, t)
    }
    fn after_step(&mut self, s: &Sim<'_>) -> Result<bool, EvalError> {
        let fired = s.fired();
        let mut i = 0;
        let mut first = true;
        while i < fired.len() {
            let aut = fired[i].0;
            let mut j = i;
            while j < fired.len() && fired[j].0 == aut {
                j += 1;
            }
            let group = &fired[i..j];
            let (name, from, _) = edge_names(s.net, s.m, group[0].1).unwrap_or_default();
            let (_, _, to) = edge_names(s.net, s.m, group[group.len() - 1].1).unwrap_or_default();
            let a = s.net.automata().get(aut as usize);
            let mut ups = Vec::new();
            let mut sync = None;
            for (k, &(_, ge)) in group.iter().enumerate() {
                let Some(e) = s.m.edges.get(ge as usize) else {
                    continue;
                };
                let Some(x) = a.and_then(|a| a.edges().get(e.local.index())) else {
                    continue;
                };
                if k == 0 {
                    sync = x.sync.as_ref().map(|y| y.to_uppaal(s.net));
                }
                if !x.updates.is_empty() {
                    ups.push(updates_to_uppaal(&x.updates, s.net));
                }
            }
            self.steps.push(TraceStep {
                time: s.now,
                automaton: name,
                from,
                to,
                sync,
                updates: ups.join(", "),
                received: !first,
            });
            first = false;
            i = j;
        }
        self.inner.after_step(s)
    }
    fn end(&mut self, s: &Sim<'_>, t: f64, end: &RunEnd) {
        self.inner.end(s, t, end)
    }
}

/// Watches nothing (for throughput measurements).
pub(crate) struct Nothing;

impl Observer for Nothing {
    fn start(&mut self, _: &Sim<'_>) -> Result<bool, EvalError> {
        Ok(true)
    }
    fn before_delay(&mut self, _: &Sim<'_>, _: f64) -> Result<bool, EvalError> {
        Ok(true)
    }
    fn after_step(&mut self, _: &Sim<'_>) -> Result<bool, EvalError> {
        Ok(true)
    }
    fn end(&mut self, _: &Sim<'_>, _: f64, _: &RunEnd) {}
}
