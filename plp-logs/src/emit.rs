//! Learned numbers back into the model: a PLP with what the log shows.
//!
//! [`learned_plp`] takes a PLP as declared (or, without a system, a bare
//! achieve or observe PLP) and replaces its numbers by the learned ones:
//! the success probability, each failure mode's probability, the general
//! failure when it is declared, an observe PLP's failure to observe and
//! correctness, the runtimes given success and failure (the fitted
//! distributions), and, where the declared success probability is
//! conditional, each case that runs started under. Everything else
//! (preconditions, goals, effects, concurrency, resources) is kept.
//! [`apply`] does so for every learned PLP of a system and validates the
//! result, so it can be verified again; the printers of `plp_core` and
//! `plp_xml` write the PLPs as Rust or as the original XML.
//!
//! Probabilities are written with 6 decimals and made to sum to exactly 1:
//! each is the difference of the rounded cumulative frequencies, so the
//! rounding errors do not add up.
//!
//! ```
//! use plp_logs::{emit, learn, Event, LoggedOutcome};
//! let door = plp_core::reference::door_crossing()?;
//! let mut events = Vec::new();
//! for i in 0..40 {
//!     let t = f64::from(i) * 10.0;
//!     events.push(Event::start(t, "open_door"));
//!     let outcome = if i % 4 == 0 { LoggedOutcome::failure("stuck") } else { LoggedOutcome::Success };
//!     events.push(Event::end(t + 2.0 + f64::from(i % 5) * 0.5, "open_door", outcome));
//! }
//! let learned = learn::learn(events.into_iter().zip(1..), Some(&door), Default::default())?;
//! let updated = emit::apply(&door, &learned)?;
//! let open = updated.plp("open_door").unwrap();
//! assert_eq!(open.failure_modes()[0].probability.fixed().unwrap().to_string(), "0.25");
//! # Ok::<(), plp_core::Diagnostics>(())
//! ```

use plp_core::model::{Case, Distribution, Given, Plp, PlpBody, PlpKind, System};
use plp_core::{Decimal, Diagnostics};

use crate::learn::{Learned, LearnedPlp};

/// Decimal places of the probabilities written.
pub const PROBABILITY_DIGITS: u32 = 6;

/// `k / n` to [`PROBABILITY_DIGITS`] places, as a decimal.
fn rounded(k: u64, n: u64) -> Decimal {
    let scale = 10u64.pow(PROBABILITY_DIGITS);
    let units = if n == 0 {
        0
    } else {
        ((u128::from(k) * u128::from(scale) * 2 + u128::from(n)) / (u128::from(n) * 2)) as i128
    };
    Decimal::new(units, PROBABILITY_DIGITS).unwrap_or(Decimal::ZERO)
}

/// Probabilities for counts that sum to `n`, each rounded so that they sum to 1.
fn shares(counts: &[u64], n: u64) -> Vec<Decimal> {
    let mut out = Vec::with_capacity(counts.len());
    let mut cumulative = 0u64;
    let mut before = Decimal::ZERO;
    for &c in counts {
        cumulative += c;
        let now = rounded(cumulative, n);
        out.push(now - before);
        before = now;
    }
    out
}

/// The PLP with the learned numbers (see the [module](self) docs).
/// `declared` is the PLP of the system, if any.
pub fn learned_plp(learned: &LearnedPlp, declared: Option<&Plp>) -> Plp {
    let mut plp = declared.cloned().unwrap_or_else(|| bare(learned));
    if learned.runs == 0 {
        return plp;
    }
    let n = learned.runs;
    let mode_names: Vec<String> = plp.failure_modes().iter().map(|m| m.name.clone()).collect();
    let mode_count = |name: &str| {
        learned
            .failure_modes
            .iter()
            .find(|m| m.name == name)
            .map_or(0, |m| m.count)
    };
    // success, each declared mode, and the rest (the general failure and
    // failures the PLP does not declare).
    let mut counts = vec![learned.successes];
    counts.extend(mode_names.iter().map(|m| mode_count(m)));
    let named: u64 = counts.iter().sum();
    counts.push(n.saturating_sub(named));
    let p = shares(&counts, n);
    let success = p[0];
    let general = p[p.len() - 1];
    let runtime = learned.runtime.as_ref().map(|r| r.distribution());
    let failure_runtime = learned.failure_runtime.as_ref().map(|r| r.distribution());
    let set_runtimes = |s: &mut Given<Distribution>, f: &mut Option<Given<Distribution>>| {
        if let Some(d) = &runtime {
            *s = Given::Always(d.clone());
        }
        if let Some(d) = &failure_runtime {
            *f = Some(Given::Always(d.clone()));
        }
    };
    let cases = |declared: &Given<Decimal>| -> Given<Decimal> {
        match declared {
            Given::Always(_) => Given::Always(success),
            Given::Cases(cs) => Given::Cases(
                cs.iter()
                    .enumerate()
                    .map(|(k, c)| Case {
                        when: c.when.clone(),
                        then: case_estimate(learned, k).unwrap_or(c.then),
                    })
                    .collect(),
            ),
        }
    };
    let conditional = match &plp.body {
        PlpBody::Achieve(a) => !a.success.is_fixed(),
        PlpBody::Maintain(m) => !m.success.is_fixed(),
        _ => false,
    };
    match &mut plp.body {
        PlpBody::Achieve(a) => {
            a.success = cases(&a.success);
            set_runtimes(&mut a.runtime_success, &mut a.runtime_failure);
        }
        PlpBody::Maintain(m) => {
            m.success = cases(&m.success);
            set_runtimes(&mut m.runtime_success, &mut m.runtime_failure);
        }
        PlpBody::Observe(o) => {
            o.failure_to_observe = Given::Always(Decimal::ONE - success);
            if let Some(obs) = learned.observation.as_ref().filter(|o| o.judged > 0) {
                o.correct = Given::Always(rounded(obs.judged_correct, obs.judged));
            }
            set_runtimes(&mut o.runtime_success, &mut o.runtime_failure);
        }
        PlpBody::Detect(d) => {
            d.true_positive = Given::Always(success);
        }
    }
    // Failure modes of an unconditional PLP take their learned shares (a
    // conditional one keeps its per-case modes, which must match the cases).
    if !conditional {
        let modes = match &mut plp.body {
            PlpBody::Achieve(a) => Some((&mut a.failure_modes, &mut a.general_failure)),
            PlpBody::Maintain(m) => Some((&mut m.failure_modes, &mut m.general_failure)),
            _ => None,
        };
        if let Some((modes, general_failure)) = modes {
            for (m, share) in modes.iter_mut().zip(&p[1..p.len() - 1]) {
                m.probability = Given::Always(*share);
            }
            if general_failure.is_some() {
                *general_failure = Some(Given::Always(general));
            }
        }
    }
    plp
}

/// The learned success probability of declared case `k`.
fn case_estimate(learned: &LearnedPlp, k: usize) -> Option<Decimal> {
    let c = learned.cases.iter().find(|c| c.index == k)?;
    Some(rounded(c.successes, c.runs))
}

/// A PLP for numbers learned without a system: an achieve PLP (an observe
/// PLP when the log reports observations) with its failure modes.
fn bare(learned: &LearnedPlp) -> Plp {
    use plp_core::model::{Achieve, FailureMode, Observe};
    let runtime = Given::Always(
        learned
            .runtime
            .as_ref()
            .map(|r| r.distribution())
            .unwrap_or(Distribution::Constant {
                value: Decimal::ZERO,
            }),
    );
    let body = match learned.kind {
        PlpKind::Observe => PlpBody::Observe(Observe {
            output: "observed".into(),
            ground_truth: None,
            failure_to_observe: Given::Always(Decimal::ZERO),
            correct: Given::Always(Decimal::ONE),
            failure_termination: Vec::new(),
            runtime_success: runtime,
            runtime_failure: None,
        }),
        _ => PlpBody::Achieve(Achieve {
            goal: Vec::new(),
            success: Given::Always(Decimal::ONE),
            failure_modes: learned
                .failure_modes
                .iter()
                .filter(|m| m.name != "general")
                .map(|m| FailureMode {
                    name: m.name.clone(),
                    probability: Given::Always(Decimal::ZERO),
                    effects: Vec::new(),
                    doc: String::new(),
                })
                .collect(),
            general_failure: None,
            runtime_success: runtime,
            runtime_failure: None,
            success_termination: Vec::new(),
            failure_termination: Vec::new(),
        }),
    };
    let mut p = Plp::new(learned.name.clone(), body);
    p.doc = format!("Learned from {} runs.", learned.runs);
    p
}

/// The system with every learned PLP's numbers replaced (see the
/// [module](self) docs), validated.
///
/// # Errors
/// What validation finds in the updated system (for instance a learned
/// runtime that the system's time scale cannot express).
pub fn apply(system: &System, learned: &Learned) -> Result<System, Diagnostics> {
    let mut out = system.clone();
    for p in &mut out.plps {
        if let Some(l) = learned.plp(&p.name) {
            *p = learned_plp(l, Some(p));
        }
    }
    let findings = plp_core::validate::validate(&out);
    if findings.has_errors() {
        return Err(findings);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_sum_to_one_exactly() {
        let p = shares(&[1, 1, 1], 3);
        assert_eq!(
            p.iter().map(ToString::to_string).collect::<Vec<_>>(),
            ["0.333333", "0.333334", "0.333333"]
        );
        let sum = p.iter().fold(Decimal::ZERO, |a, b| a + *b);
        assert_eq!(sum, Decimal::ONE);
        assert_eq!(shares(&[7, 0, 3], 10)[1], Decimal::ZERO);
    }
}
