//! The location names of control-node automata, in one place.
//!
//! The node automata take every location name from [`NodeLocation`], and
//! [`NodeLocation::could_name`] tells whether a name is of that form: so
//! the globals, named before any automaton is built, can avoid them (see
//! [`super::location_names`]).

use std::borrow::Cow;

/// A location of a control-node automaton (semantics in the
/// [module docs](super)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum NodeLocation {
    /// `idle`: not active.
    Idle,
    /// `start`: the node starts.
    Start,
    /// `done`: the node finished.
    Done,
    /// `waiting`: the node's own wait.
    Waiting,
    /// `start_conflict`: a launcher started a PLP that was still running.
    StartConflict,
    /// `forward`: a launcher signals its successor.
    Forward,
    /// `no_branch`: no branch condition of a conditional node held.
    NoBranch,
    /// `stopped`: a run failed and no recovery is left (final).
    Stopped,
    /// `delay_<i>`: the wait before a launcher's run `i`.
    Delay(usize),
    /// `running_<i>`: a launcher's run `i` is under way.
    Running(usize),
    /// `ran_<i>`: a launcher's run `i` ended.
    Ran(usize),
    /// `branch_<i>`: branch `i` of a probabilistic or conditional node was taken.
    Branch(usize),
    /// `fork_<i>`: a concurrent node signals its `i`-th successor.
    Fork(usize),
    /// `notify_<i>`: the step after a write of a watched variable that
    /// signals `changed` (made by the automaton builder, so PLP automata
    /// have them too).
    Notify(usize),
    /// `failed_<i>`: the PLP of run `i` failed; the run recovers from here.
    Failed(usize),
    /// `retry_<i>`: the wait before run `i` is attempted again.
    Retry(usize),
    /// `recover_<i>`: the node signals the target of its `i`-th failure edge.
    Recover(usize),
}

/// The names without a number.
const FIXED: [(NodeLocation, &str); 8] = [
    (NodeLocation::Idle, "idle"),
    (NodeLocation::Start, "start"),
    (NodeLocation::Done, "done"),
    (NodeLocation::Waiting, "waiting"),
    (NodeLocation::StartConflict, "start_conflict"),
    (NodeLocation::Forward, "forward"),
    (NodeLocation::NoBranch, "no_branch"),
    (NodeLocation::Stopped, "stopped"),
];

/// The stems of the numbered names (`<stem>_<i>`).
const NUMBERED: [&str; 9] = [
    "delay", "running", "ran", "branch", "fork", "notify", "failed", "retry", "recover",
];

impl NodeLocation {
    /// The location's name.
    pub fn name(self) -> Cow<'static, str> {
        let (stem, i) = match self {
            NodeLocation::Delay(i) => (NUMBERED[0], i),
            NodeLocation::Running(i) => (NUMBERED[1], i),
            NodeLocation::Ran(i) => (NUMBERED[2], i),
            NodeLocation::Branch(i) => (NUMBERED[3], i),
            NodeLocation::Fork(i) => (NUMBERED[4], i),
            NodeLocation::Notify(i) => (NUMBERED[5], i),
            NodeLocation::Failed(i) => (NUMBERED[6], i),
            NodeLocation::Retry(i) => (NUMBERED[7], i),
            NodeLocation::Recover(i) => (NUMBERED[8], i),
            fixed => {
                let name = FIXED.iter().find(|(l, _)| *l == fixed).map(|(_, n)| *n);
                return Cow::Borrowed(name.unwrap_or_default());
            }
        };
        // Written without the formatting machinery: a launcher of many
        // runs names two locations per run.
        let mut digits = [0u8; 20];
        let mut at = digits.len();
        let mut rest = i;
        loop {
            at -= 1;
            digits[at] = b'0' + (rest % 10) as u8;
            rest /= 10;
            if rest == 0 {
                break;
            }
        }
        let mut name = String::with_capacity(stem.len() + 1 + digits.len() - at);
        name.push_str(stem);
        name.push('_');
        name.extend(digits[at..].iter().map(|&d| char::from(d)));
        Cow::Owned(name)
    }

    /// Whether `name` is the name of some node location: one of the fixed
    /// names, or a stem, `_` and a decimal number.
    pub fn could_name(name: &str) -> bool {
        FIXED.iter().any(|(_, n)| *n == name)
            || name.split_once('_').is_some_and(|(stem, number)| {
                NUMBERED.contains(&stem)
                    && !number.is_empty()
                    && number.bytes().all(|b| b.is_ascii_digit())
            })
    }
}

#[cfg(test)]
mod tests {
    use super::NodeLocation;

    #[test]
    fn every_name_is_recognised() {
        let all = [
            NodeLocation::Idle,
            NodeLocation::Start,
            NodeLocation::Done,
            NodeLocation::Waiting,
            NodeLocation::StartConflict,
            NodeLocation::Forward,
            NodeLocation::NoBranch,
            NodeLocation::Delay(0),
            NodeLocation::Running(12),
            NodeLocation::Ran(7),
            NodeLocation::Branch(3),
            NodeLocation::Fork(90_000),
            NodeLocation::Notify(1),
            NodeLocation::Stopped,
            NodeLocation::Failed(2),
            NodeLocation::Retry(0),
            NodeLocation::Recover(5),
        ];
        let names: Vec<_> = all.iter().map(|l| l.name()).collect();
        assert_eq!(names[0], "idle");
        assert_eq!(names[4], "start_conflict");
        assert_eq!(names[8], "running_12");
        assert_eq!(names[11], "fork_90000");
        assert_eq!(names[7], "delay_0");
        assert_eq!(
            NodeLocation::Ran(usize::MAX).name(),
            format!("ran_{}", usize::MAX)
        );
        for n in &names {
            assert!(NodeLocation::could_name(n), "{n}");
        }
        let distinct: std::collections::BTreeSet<_> = names.iter().collect();
        assert_eq!(distinct.len(), all.len());
    }

    #[test]
    fn other_names_are_not() {
        for n in [
            "idle_1",
            "running",
            "running_",
            "running_x",
            "running_1a",
            "start_move",
            "go_idle",
            "done_p",
            "wait",
            "main",
            "",
        ] {
            assert!(!NodeLocation::could_name(n), "{n}");
        }
    }
}
