//! The system-wide scales that make every literal an exact integer.
//!
//! Time: every time literal of the system (uniform bounds, constant runtimes,
//! waits, time-outs) and of its queries is a decimal; the clock tick is
//! `1 / 10^k` time units where `k` is the largest number of digits after the
//! point among them, so every bound becomes an integer number of ticks.
//!
//! Values: real variables are stored as integers in units of `1 / 10^m`, where
//! `m` is the largest number of digits after the point among the real
//! variables' ranges, resolutions and initial values and the decimal literals
//! of all expressions.
//!
//! Both are maxima over the system, so PLPs are scanned in parallel.

use crate::decimal::Decimal;
use crate::expr::{Assignment, Effect, Expr};
use crate::model::{
    Distribution, Given, Initially, NodeKind, Plp, PlpBody, System, Termination, Value, VarType,
};
use rayon::prelude::*;

/// Below this many PLPs the scales are computed on the calling thread.
const PARALLEL_MIN_PLPS: usize = 1024;

/// The largest exponent a scale may have: `10^9` ticks per time unit keeps
/// `i32`-sized clock bounds for runtimes up to about two time units, and
/// UPPAAL's 32-bit integers for everything realistic.
pub const MAX_SCALE_EXPONENT: u32 = 9;

/// Ticks per time unit and value units per real unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Scales {
    /// Clock ticks per time unit (a power of ten).
    pub time: u64,
    /// Integer units per unit of a real variable (a power of ten).
    pub value: u64,
}

impl Scales {
    /// Computes the scales of a system, also making the given extra time
    /// literals (query bounds) exact.
    pub fn of(system: &System, extra_times: &[Decimal]) -> Scales {
        Scales::of_parts(system, &system.plps, extra_times)
    }

    /// [`Scales::of`] a system whose PLPs are `plps` (the system's own
    /// are not read).
    pub(crate) fn of_parts(system: &System, plps: &[Plp], extra_times: &[Decimal]) -> Scales {
        // PLP by PLP (in parallel when there are many): the scales are
        // maxima, so the order does not matter.
        let of_plp = |plp: &Plp| {
            let mut time = TimeCollector::default();
            time.plp(plp);
            let mut value = 0u32;
            plp_literals(plp, &mut |d: Decimal| value = value.max(d.scale()));
            (time.exponent, value)
        };
        let max = |a: (u32, u32), b: (u32, u32)| (a.0.max(b.0), a.1.max(b.1));
        let (plp_time, plp_value) = if plps.len() < PARALLEL_MIN_PLPS {
            plps.iter().map(of_plp).fold((0, 0), max)
        } else {
            plps.par_iter()
                .with_min_len(PARALLEL_MIN_PLPS / 4)
                .map(of_plp)
                .reduce(|| (0, 0), max)
        };
        let mut time = TimeCollector { exponent: plp_time };
        time.graphs(system);
        for t in extra_times {
            time.push(*t);
        }
        let mut value = plp_value;
        let mut note = |d: Decimal| value = value.max(d.scale());
        for v in &system.variables {
            if let VarType::Real { lo, hi, resolution } = v.ty {
                note(lo);
                note(hi);
                note(resolution);
                if let Value::Num(d) = v.initial {
                    note(d);
                }
            }
        }
        for c in &system.constants {
            if let Value::Num(d) = c.value {
                note(d);
            }
        }
        graph_literals(system, &mut note);
        let exp = |e: u32| 10u64.pow(e.min(MAX_SCALE_EXPONENT));
        Scales {
            time: exp(time.exponent),
            value: exp(value),
        }
    }

    /// A time in ticks, if it is exact at this scale.
    pub fn ticks(&self, t: Decimal) -> Option<i64> {
        let exp = self.time.ilog10();
        t.scaled_to(exp).and_then(|v| i64::try_from(v).ok())
    }

    /// A real value in integer units, if it is exact at this scale.
    pub fn units(&self, v: Decimal) -> Option<i64> {
        let exp = self.value.ilog10();
        v.scaled_to(exp).and_then(|v| i64::try_from(v).ok())
    }
}

#[derive(Default)]
struct TimeCollector {
    exponent: u32,
}

impl TimeCollector {
    fn push(&mut self, t: Decimal) {
        self.exponent = self.exponent.max(t.scale());
    }

    fn dist(&mut self, d: &Distribution) {
        match *d {
            Distribution::Uniform { lo, hi } => {
                self.push(lo);
                self.push(hi);
            }
            Distribution::Constant { value } => self.push(value),
            // Sampled (or discretised on a grid of their own): no exactness needed.
            Distribution::Exponential { .. }
            | Distribution::Normal { .. }
            | Distribution::Gamma { .. }
            | Distribution::LogNormal { .. } => {}
        }
    }

    fn given(&mut self, g: &Given<Distribution>) {
        for d in g.values() {
            self.dist(d);
        }
    }

    fn terminations(&mut self, ts: &[Termination]) {
        for t in ts {
            if let Termination::After(d) = t {
                self.push(*d);
            }
        }
    }

    fn plp(&mut self, plp: &Plp) {
        match &plp.body {
            PlpBody::Achieve(a) => {
                self.given(&a.runtime_success);
                if let Some(r) = &a.runtime_failure {
                    self.given(r);
                }
            }
            PlpBody::Maintain(m) => {
                if let Initially::After(g) = &m.initially {
                    self.given(g);
                }
                self.given(&m.runtime_success);
                if let Some(r) = &m.runtime_failure {
                    self.given(r);
                }
                self.terminations(&m.success_termination);
                self.terminations(&m.failure_termination);
            }
            PlpBody::Observe(o) => {
                self.given(&o.runtime_success);
                if let Some(r) = &o.runtime_failure {
                    self.given(r);
                }
            }
            PlpBody::Detect(d) => {
                if let Some(r) = &d.detection_time {
                    self.given(r);
                }
            }
        }
    }

    fn graphs(&mut self, system: &System) {
        for g in &system.graphs {
            for n in &g.nodes {
                if let Some(w) = n.wait {
                    self.push(w);
                }
                for r in n.runs() {
                    if let Some(w) = r.wait {
                        self.push(w);
                    }
                    if let Some(w) = r.recovery.retry_wait {
                        self.push(w);
                    }
                }
            }
        }
    }
}

fn expr_literals(e: &Expr, f: &mut dyn FnMut(Decimal)) {
    match e {
        Expr::Num(d) => f(*d),
        Expr::Bool(_) | Expr::Var(_) | Expr::Deadlock => {}
        Expr::Unary { expr, .. } => expr_literals(expr, f),
        Expr::Binary { lhs, rhs, .. } => {
            expr_literals(lhs, f);
            expr_literals(rhs, f);
        }
        Expr::InRange { expr, lo, hi, .. } => {
            expr_literals(expr, f);
            expr_literals(lo, f);
            expr_literals(hi, f);
        }
        Expr::Quant { lo, hi, body, .. } => {
            expr_literals(lo, f);
            expr_literals(hi, f);
            expr_literals(body, f);
        }
    }
}

fn assignment_literals(a: &[Assignment], f: &mut dyn FnMut(Decimal)) {
    for a in a {
        expr_literals(&a.value, f);
    }
}

fn effect_literals(fx: &[Effect], f: &mut dyn FnMut(Decimal)) {
    for e in fx {
        match e {
            Effect::Assign(a) => expr_literals(&a.value, f),
            Effect::When { condition, effects } => {
                expr_literals(condition, f);
                effect_literals(effects, f);
            }
            Effect::Forall {
                lo, hi, effects, ..
            } => {
                expr_literals(lo, f);
                expr_literals(hi, f);
                effect_literals(effects, f);
            }
        }
    }
}

fn given_literals<T>(g: &Given<T>, f: &mut dyn FnMut(Decimal)) {
    for c in g.conditions() {
        expr_literals(c, f);
    }
}

/// The conditions of every conditional probability and duration of a PLP.
fn case_literals(body: &PlpBody, f: &mut dyn FnMut(Decimal)) {
    let mut probs: Vec<&Given<Decimal>> = Vec::new();
    let mut dists: Vec<&Given<Distribution>> = Vec::new();
    match body {
        PlpBody::Achieve(a) => {
            probs.push(&a.success);
            probs.extend(a.failure_modes.iter().map(|m| &m.probability));
            probs.extend(&a.general_failure);
            dists.push(&a.runtime_success);
            dists.extend(&a.runtime_failure);
        }
        PlpBody::Maintain(m) => {
            probs.push(&m.success);
            probs.extend(m.failure_modes.iter().map(|m| &m.probability));
            probs.extend(&m.general_failure);
            dists.push(&m.runtime_success);
            dists.extend(&m.runtime_failure);
            if let Initially::After(g) = &m.initially {
                dists.push(g);
            }
        }
        PlpBody::Observe(o) => {
            probs.push(&o.failure_to_observe);
            probs.push(&o.correct);
            dists.push(&o.runtime_success);
            dists.extend(&o.runtime_failure);
        }
        PlpBody::Detect(d) => {
            probs.push(&d.true_positive);
            dists.extend(&d.detection_time);
        }
    }
    for g in probs {
        given_literals(g, f);
    }
    for g in dists {
        given_literals(g, f);
    }
}

/// Calls `f` on every numeric literal of every expression of a PLP.
fn plp_literals(plp: &Plp, f: &mut dyn FnMut(Decimal)) {
    for e in plp.preconditions.iter().chain(&plp.concurrency_conditions) {
        expr_literals(e, f);
    }
    case_literals(&plp.body, f);
    effect_literals(&plp.side_effects, f);
    if let Some(r) = &plp.repeat {
        expr_literals(r, f);
    }
    let (goal, modes): (&[Assignment], &[crate::model::FailureMode]) = match &plp.body {
        PlpBody::Achieve(a) => {
            for e in a.success_termination.iter().chain(&a.failure_termination) {
                expr_literals(e, f);
            }
            (&a.goal, &a.failure_modes)
        }
        PlpBody::Maintain(m) => {
            expr_literals(&m.maintained, f);
            for t in m.success_termination.iter().chain(&m.failure_termination) {
                if let Termination::When(e) = t {
                    expr_literals(e, f);
                }
            }
            (&[], &m.failure_modes)
        }
        PlpBody::Observe(o) => {
            if let Some(g) = &o.ground_truth {
                expr_literals(g, f);
            }
            for e in &o.failure_termination {
                expr_literals(e, f);
            }
            (&[], &[])
        }
        PlpBody::Detect(d) => {
            expr_literals(&d.condition, f);
            for e in &d.failure_termination {
                expr_literals(e, f);
            }
            (&[], &[])
        }
    };
    assignment_literals(goal, f);
    for m in modes {
        assignment_literals(&m.effects, f);
    }
}

/// Calls `f` on every numeric literal of the control graphs.
fn graph_literals(system: &System, f: &mut dyn FnMut(Decimal)) {
    for g in &system.graphs {
        for n in &g.nodes {
            assignment_literals(&n.updates, f);
            match &n.kind {
                NodeKind::Launcher { runs, .. } | NodeKind::Fallback { runs, .. } => {
                    for r in runs {
                        assignment_literals(&r.updates, f);
                        for b in &r.bindings {
                            expr_literals(&b.value, f);
                        }
                    }
                }
                NodeKind::Probabilistic { branches } => {
                    for b in branches {
                        assignment_literals(&b.updates, f);
                    }
                }
                NodeKind::Conditional { branches } => {
                    for b in branches {
                        expr_literals(&b.condition, f);
                        assignment_literals(&b.updates, f);
                    }
                }
                NodeKind::Concurrent { .. } => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::benchmarks;

    /// The finest literal decides the scales wherever it is, also when the
    /// PLPs are scanned in parallel (above `PARALLEL_MIN_PLPS`).
    #[test]
    fn the_finest_literal_sets_the_scales_in_any_plp() {
        for n in [10, PARALLEL_MIN_PLPS as u32 * 3] {
            let mut s = benchmarks::sequence(n).expect("sequence");
            let coarse = Scales::of(&s, &[]);
            let last = s.plps.len() - 1;
            let PlpBody::Achieve(a) = &mut s.plps[last].body else {
                panic!("achieve PLPs")
            };
            a.runtime_success = Given::Always(Distribution::Uniform {
                lo: Decimal::ONE,
                hi: "1.125".parse().expect("decimal"),
            });
            a.goal[0].value = Expr::Num("0.25".parse().expect("decimal"));
            let fine = Scales::of(&s, &[]);
            assert_eq!(fine.time, 1000, "n = {n}");
            assert!(fine.time > coarse.time, "n = {n}");
            assert_eq!(fine.value, 100.max(coarse.value), "n = {n}");
        }
    }
}
