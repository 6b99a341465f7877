//! The location names the network will have, known from the model before
//! any global is named.
//!
//! UPPAAL has one namespace for a template's locations and the globals it
//! sees, so no global may be named like a location. Translation names the
//! globals first (the automata refer to them), so it must know the location
//! names before it has built an automaton: [`LocationNames`] holds what they
//! can be, from the model alone, and the name allocator gives a global
//! whose model name is one of them a suffix (`main` → `main_1`).
//!
//! Node automata take every location name from [`NodeLocation`]
//! ([`NodeLocation::could_name`]). PLP automata take theirs from a fixed
//! vocabulary: `wait`, `start`, `check`, `main_done`, `end`, `observed`,
//! `observe_wrong`, `detected`, `false_positive`; the timed phases `main`,
//! `wait_maintain_true`, `detecting` and `failure_<failure>` with their
//! windows (`main_1`, …, fewer than [`LocationNames::windows`]) and setup
//! (`main_setup`); `<phase>_recheck`; and the traps `trap_<failure>` /
//! `trap_failure_<failure>`, whose failures are the fixed ones of
//! [`FAILURES`](crate::model::FAILURES) and the others of
//! [`Plp::failure_names`] and the failure modes declared in the model.

use crate::hash::HashSet;
use crate::model::{Distribution, Given, Plp, PlpBody};

use super::node_locations::NodeLocation;
use super::runtime::RuntimeEncoding;

/// The PLP locations with fixed names.
const FIXED: [&str; 9] = [
    "wait",
    "start",
    "check",
    "main_done",
    "end",
    "observed",
    "observe_wrong",
    "detected",
    "false_positive",
];

/// The timed phases besides the failure phases.
const PHASES: [&str; 3] = ["main", "wait_maintain_true", "detecting"];

/// The failures that are not failure modes, as trap and phase names end.
const OTHER_FAILURES: [&str; 10] = [
    "general",
    "precondition",
    "no_condition",
    "no_outcome",
    "no_runtime",
    "termination",
    "maintained",
    "observe",
    "missed",
    "concurrent",
];

/// What the location names of a network can be.
#[derive(Debug, Clone, Default)]
pub(crate) struct LocationNames {
    /// The failure modes' names, over all PLPs.
    modes: HashSet<String>,
    /// The most timed locations a phase has (`main`, `main_1`, …,
    /// `main_<windows - 1>`).
    windows: usize,
    /// Further names (for tests of the allocator).
    extra: HashSet<String>,
}

impl LocationNames {
    /// The location names of a network of these PLPs translated with
    /// `runtime` (and of any control nodes).
    pub fn of(plps: &[Plp], runtime: RuntimeEncoding) -> LocationNames {
        let per_distribution = match runtime {
            RuntimeEncoding::Discretised { windows } => windows.max(1) as usize,
            RuntimeEncoding::Exact => 1,
        };
        let mut modes = HashSet::default();
        let mut cases = 1;
        for p in plps {
            modes.extend(p.failure_modes().iter().map(|m| m.name.clone()));
            for g in runtimes(p) {
                cases = cases.max(match g {
                    Given::Always(_) => 1,
                    Given::Cases(cs) => cs.len(),
                });
            }
        }
        LocationNames {
            modes,
            windows: cases * per_distribution,
            extra: HashSet::default(),
        }
    }

    /// No PLP location names but `extra` (and every node location name).
    #[cfg(test)]
    pub fn only(extra: &[&str]) -> LocationNames {
        LocationNames {
            extra: extra.iter().map(|s| (*s).to_string()).collect(),
            ..LocationNames::default()
        }
    }

    /// Whether `name` could name a location of the network.
    pub fn could_name(&self, name: &str) -> bool {
        NodeLocation::could_name(name)
            || self.plp_location(name)
            || (!self.extra.is_empty() && self.extra.contains(name))
    }

    fn plp_location(&self, name: &str) -> bool {
        if FIXED.contains(&name) {
            return true;
        }
        if let Some(failure) = name.strip_prefix("trap_") {
            let failure = failure.strip_prefix("failure_").unwrap_or(failure);
            return self.is_failure(failure);
        }
        let phase = name.strip_suffix("_recheck").unwrap_or(name);
        let (base, window) = match phase.rsplit_once('_') {
            Some((b, "setup")) => (b, Some(0)),
            Some((b, k)) if !k.is_empty() && k.bytes().all(|c| c.is_ascii_digit()) => {
                (b, Some(k.parse::<usize>().unwrap_or(usize::MAX)))
            }
            _ => (phase, None),
        };
        let is_phase = |b: &str| {
            PHASES.contains(&b)
                || b.strip_prefix("failure_")
                    .is_some_and(|f| self.is_failure(f))
        };
        match window {
            Some(k) if k < self.windows && is_phase(base) => true,
            _ => is_phase(phase),
        }
    }

    /// Whether `failure` names a failure of some PLP (a mode, one of the
    /// fixed failures, or a numbered concurrency or resource failure).
    fn is_failure(&self, failure: &str) -> bool {
        self.modes.contains(failure)
            || OTHER_FAILURES.contains(&failure)
            || ["concurrent_", "resource_"].iter().any(|stem| {
                failure
                    .strip_prefix(stem)
                    .is_some_and(|k| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()))
            })
    }
}

/// Every runtime-like distribution of a PLP (success and failure runtimes,
/// the time until a maintained condition holds, the detection time).
fn runtimes(p: &Plp) -> Vec<&Given<Distribution>> {
    match &p.body {
        PlpBody::Achieve(a) => [Some(&a.runtime_success), a.runtime_failure.as_ref()]
            .into_iter()
            .flatten()
            .collect(),
        PlpBody::Maintain(m) => {
            let mut out: Vec<&Given<Distribution>> = vec![&m.runtime_success];
            out.extend(m.runtime_failure.as_ref());
            if let crate::model::Initially::After(d) = &m.initially {
                out.push(d);
            }
            out
        }
        PlpBody::Observe(o) => [Some(&o.runtime_success), o.runtime_failure.as_ref()]
            .into_iter()
            .flatten()
            .collect(),
        PlpBody::Detect(d) => d.detection_time.iter().collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::benchmarks;

    #[test]
    fn the_vocabulary_of_plp_locations() {
        let s = benchmarks::tree(2).expect("builds");
        let names = LocationNames::of(&s.plps, RuntimeEncoding::Exact);
        for n in [
            "wait",
            "main",
            "main_recheck",
            "check",
            "trap_failure_collision",
            "failure_collision",
            "trap_concurrent_0",
            "trap_maintained",
            "idle",
            "running_3",
            "notify_12",
        ] {
            assert!(names.could_name(n), "{n}");
        }
        // Names no location of this network has: a model may use them.
        for n in [
            "main_7",
            "failure_count",
            "trap_door",
            "direction",
            "collision_alert",
            "maintaining_00000004",
        ] {
            assert!(!names.could_name(n), "{n}");
        }
        let windows = LocationNames::of(&s.plps, RuntimeEncoding::Discretised { windows: 8 });
        assert!(windows.could_name("main_7") && windows.could_name("main_7_recheck"));
        assert!(!windows.could_name("main_8"));
    }
}
