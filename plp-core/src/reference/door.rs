//! The door examples: the paper's Fig. 4 door crossing and the original
//! tool's locked door and key (`Examples/example_02`).

use crate::builder::SystemBuilder;
use crate::diagnostic::Diagnostics;
use crate::model::{ControlGraph, Distribution, Plp, System, VarType};

/// Crossing a door: the paper's Fig. 4 (thesis example 1), with numbers of our
/// choosing, since the paper gives none.
///
/// The robot stands in room A; a door (closed at the start, definitely
/// unlocked) leads to room B.
///
/// - Variables: `robot_location` ∈ 0..=3 (initially `room_a`), `door_open`
///   (the truth, initially `false`), `door_seen_open` (what the robot observed,
///   initially `false`). Constants: `room_a` = 0, `doorway` = 1,
///   `through_doorway` = 2, `target` = 3.
/// - `move_to(destination)` (achieve): goal `robot_location = destination`;
///   success 0 when the destination is `through_doorway` and the door is
///   closed, 0.95 otherwise (the rest is a general failure); runtime
///   uniform(4, 6), failure runtime uniform(1, 3).
/// - `is_door_open` (observe): precondition `robot_location == doorway`;
///   writes `door_seen_open` from the ground truth `door_open`; fails to
///   observe with 0.01, correct with 0.98; runtime uniform(1, 2).
/// - `open_door` (achieve): precondition `robot_location == doorway &&
///   !door_open`; goal `door_open = true`; success 0.9, failure mode `stuck`
///   0.1; runtime uniform(2, 5).
/// - Graph `cross_door` (every join `any`): `go_to_door` (N1) runs
///   `move_to(doorway)` then `is_door_open`, then `decide` (N2):
///   `door_seen_open` → `go_through`, `!door_seen_open` → `open` (N3: runs
///   `open_door`, then `go_through`); `go_through` (N4) runs
///   `move_to(through_doorway)` then `move_to(target)`.
///
/// Exact answers: see [`door_crossing_reach_probability`] (0.7486427025),
/// [`door_crossing_wrong_belief_probability`] and
/// [`DOOR_CROSSING_MAX_DURATION`].
///
/// # Errors
/// None in practice (tested); see the [module docs](super).
///
/// ```
/// let s = plp_core::reference::door_crossing()?;
/// assert_eq!(s.plps.len(), 3);
/// assert_eq!(s.graph("cross_door").unwrap().nodes.len(), 4);
/// # Ok::<(), plp_core::Diagnostics>(())
/// ```
pub fn door_crossing() -> Result<System, Diagnostics> {
    System::builder("door_crossing")
        .doc("The paper's Fig. 4: go to the door, look, open it if it is closed, go through.")
        .int_var("robot_location", 0..=3, 0)
        .bool_var("door_open", false)
        .bool_var("door_seen_open", false)
        .constant("room_a", 0)
        .constant("doorway", 1)
        .constant("through_doorway", 2)
        .constant("target", 3)
        .plp(
            Plp::achieve("move_to")
                .doc("Drives to a place; cannot pass a closed door.")
                .input("destination", VarType::Int { lo: 0, hi: 3 })
                .goal("robot_location = destination")
                .success_given("destination == through_doorway && !door_open", 0)
                .success(0.95)
                .runtime(Distribution::uniform(4.0, 6.0))
                .failure_runtime(Distribution::uniform(1.0, 3.0)),
        )
        .plp(
            Plp::observe("is_door_open")
                .doc("Looks at the door.")
                .precondition("robot_location == doorway")
                .output("door_seen_open")
                .ground_truth("door_open")
                .failure_to_observe(0.01)
                .correct(0.98)
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(
            Plp::achieve("open_door")
                .doc("Pushes the door open.")
                .precondition("robot_location == doorway && !door_open")
                .goal("door_open = true")
                .success(0.9)
                .failure_mode("stuck", 0.1)
                .runtime(Distribution::uniform(2.0, 5.0)),
        )
        .graph(
            ControlGraph::builder("cross_door")
                .doc("Fig. 4: N1 go_to_door, N2 decide, N3 open, N4 go_through.")
                .launcher("go_to_door", |l| {
                    l.run_with("move_to", [("destination", "doorway")])
                        .run("is_door_open")
                        .then("decide")
                })
                .conditional("decide", |c| {
                    c.branch("door_seen_open", "go_through")
                        .branch("!door_seen_open", "open")
                })
                .launcher("open", |l| l.run("open_door").then("go_through"))
                .launcher("go_through", |l| {
                    l.run_with("move_to", [("destination", "through_doorway")])
                        .run_with("move_to", [("destination", "target")])
                }),
        )
        .build()
}

/// The probability that [`door_crossing`]'s robot reaches the target
/// (`robot_location == target`), exactly 0.95 × 0.99 × 0.98 × 0.9 × 0.95 ×
/// 0.95 = **0.7486427025**: the first move succeeds, the look succeeds and is
/// correct (the door is closed), the door opens, both moves through succeed.
/// A wrong observation ("open") makes the move through the closed door fail.
/// It is reached within [`DOOR_CROSSING_MAX_DURATION`].
///
/// ```
/// let p = plp_core::reference::door_crossing_reach_probability();
/// assert!((p - 0.7486427025).abs() < 1e-12);
/// ```
pub fn door_crossing_reach_probability() -> f64 {
    0.95 * 0.99 * 0.98 * 0.9 * 0.95 * 0.95
}

/// The probability that [`door_crossing`]'s robot wrongly believes the door
/// open: 0.95 × 0.99 × 0.02 = **0.01881** (it then fails at the closed door).
///
/// ```
/// let p = plp_core::reference::door_crossing_wrong_belief_probability();
/// assert!((p - 0.01881).abs() < 1e-12);
/// ```
pub fn door_crossing_wrong_belief_probability() -> f64 {
    0.95 * 0.99 * 0.02
}

/// The longest successful run of [`door_crossing`], in time units: 6 + 2 + 5
/// + 6 + 6 = 25, so `Pr[<=25](<> robot_location == target)` is already the
///   full [`door_crossing_reach_probability`].
///
/// ```
/// assert_eq!(plp_core::reference::DOOR_CROSSING_MAX_DURATION, 25.0);
/// ```
pub const DOOR_CROSSING_MAX_DURATION: f64 = 25.0;

/// The original tool's `Examples/example_02` (thesis example 2): a locked door
/// and a key, field for field as its XML files say.
///
/// - Constants `at_unknown` = 0, `at_a` = 1, `at_a_key` = 2, `at_a_doorway` =
///   3, `at_b_doorway` = 4, `at_b_target` = 5. Variables (from
///   `configurations.xml`): `robot_location` = `at_a`, `key_location` =
///   `at_a_key` (both in 0..=5), `holding_key`, `key_dropped`, `key_can_drop`,
///   `door_was_opened`, `door_was_unlocked` = `false`.
/// - The observe PLPs' output parameters become system variables under the
///   original tool's mangled global names, which its conditions use:
///   `observe_is_door_open.door_is_open` is `_observe_is_door_open_door_is_open`
///   and `observe_is_door_locked.door_is_locked` is
///   `_observe_is_door_locked_door_is_locked` (both `false` initially; neither
///   PLP has a ground truth, so each observation is a free choice).
/// - `achieve_move_to`'s `destination` is an input parameter bound in each
///   invocation (the original assigns the global `_achieve_move_to_destination`
///   in an update). Its success probability is 1 under each of the three
///   conditions of the XML (inside room A; between the doorways when the door
///   was opened or seen open; inside room B) and undefined otherwise, which our
///   semantics make a visible failure (the original deadlocks).
/// - Absent probabilities are 1 (success) and 0 (failure to observe); absent
///   failure runtimes are the success runtime. Runtimes: `achieve_move_to`
///   U[4, 6], `achieve_key_take` U[1, 2], `maintain_key_hold` U[25.01, 25.01],
///   `observe_is_door_open` U[3, 10], `observe_is_door_locked` U[3, 7],
///   `achieve_door_unlock` U[1, 2], `achieve_door_open` U[1, 2].
/// - Not carried over: the settings (multiplier 100, observe samples 10,
///   intervals 5) are translation options here, and `is_exclusive_access`
///   served the original's critical-section encoding, which we do not need.
///
/// The graph `door_and_key` has the ten nodes of `control_graph.xml`, in its
/// order, all joining `any`, without waits. Exact answers:
/// [`door_and_key_reach_probability`] and [`DOOR_AND_KEY_MAX_DURATION`].
///
/// # Errors
/// None in practice (tested); see the [module docs](super).
///
/// ```
/// let s = plp_core::reference::door_and_key()?;
/// assert_eq!(s.plps.len(), 7);
/// assert_eq!(s.graphs[0].root, "node_sequential_start");
/// # Ok::<(), plp_core::Diagnostics>(())
/// ```
pub fn door_and_key() -> Result<System, Diagnostics> {
    const AT_A_DOORWAY: &str = "robot_location == at_a_doorway || robot_location == at_b_doorway";
    let system = System::builder("door_and_key")
        .doc("The original tool's example_02: take the key, go to the door, look, unlock and open it if needed, cross.")
        .int_var("robot_location", 0..=5, 1)
        .int_var("key_location", 0..=5, 2)
        .bool_var("holding_key", false)
        .bool_var("key_dropped", false)
        .bool_var("key_can_drop", false)
        .bool_var("door_was_opened", false)
        .bool_var("door_was_unlocked", false)
        .bool_var("_observe_is_door_locked_door_is_locked", false)
        .bool_var("_observe_is_door_open_door_is_open", false)
        .constant("at_unknown", 0)
        .constant("at_a", 1)
        .constant("at_a_key", 2)
        .constant("at_a_doorway", 3)
        .constant("at_b_doorway", 4)
        .constant("at_b_target", 5);
    door_and_key_plps(system, AT_A_DOORWAY)
        .graph(door_and_key_graph())
        .build()
}

fn door_and_key_plps(system: SystemBuilder, at_a_doorway: &str) -> SystemBuilder {
    system
        .plp(
            Plp::achieve("achieve_door_open")
                .precondition(format!(
                    "({at_a_doorway}) && (door_was_unlocked || !_observe_is_door_locked_door_is_locked)"
                ))
                .goal("door_was_opened = true")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(
            Plp::achieve("achieve_door_unlock")
                .precondition(at_a_doorway)
                .concurrency_condition("holding_key")
                .parallel_with("maintain_key_hold")
                .goal("door_was_unlocked = true")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(
            Plp::achieve("achieve_key_take")
                .precondition("key_location == robot_location")
                .goal("holding_key = true; key_location = at_unknown")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(
            Plp::achieve("achieve_move_to")
                .input("destination", VarType::Int { lo: 0, hi: 5 })
                .goal("robot_location = destination")
                .success_given(
                    "(robot_location == at_a || robot_location == at_a_key || robot_location == at_a_doorway) \
                     && (destination == at_a || destination == at_a_key || destination == at_a_doorway)",
                    1,
                )
                .success_given(
                    "(robot_location == at_a_doorway || robot_location == at_b_doorway) \
                     && (destination == at_a_doorway || destination == at_b_doorway) \
                     && (door_was_opened || _observe_is_door_open_door_is_open)",
                    1,
                )
                .success_given(
                    "(robot_location == at_b_doorway || robot_location == at_b_target) \
                     && (destination == at_b_doorway || destination == at_b_target)",
                    1,
                )
                .runtime(Distribution::uniform(4.0, 6.0)),
        )
        .plp(
            Plp::maintain("maintain_key_hold")
                .precondition("holding_key")
                .maintained("holding_key")
                .initially_true()
                .success_termination("key_can_drop")
                .failure_termination("key_dropped")
                .runtime(Distribution::uniform(25.01, 25.01)),
        )
        .plp(
            Plp::observe("observe_is_door_locked")
                .precondition(at_a_doorway)
                .output("_observe_is_door_locked_door_is_locked")
                .correct(1)
                .runtime(Distribution::uniform(3.0, 7.0)),
        )
        .plp(
            Plp::observe("observe_is_door_open")
                .output("_observe_is_door_open_door_is_open")
                .correct(1)
                .runtime(Distribution::uniform(3.0, 10.0)),
        )
}

fn door_and_key_graph() -> crate::builder::ControlGraphBuilder {
    ControlGraph::builder("door_and_key")
        .launcher("node_sequential_start", |l| {
            l.run_with("achieve_move_to", [("destination", "at_a_key")])
                .run("achieve_key_take")
                .then("node_concurrent_hold_and_move")
        })
        .concurrent("node_concurrent_hold_and_move", |c| {
            c.target("node_sequential_key_holding")
                .target("node_sequential_move_to_door")
        })
        .launcher("node_sequential_key_holding", |l| {
            l.run("maintain_key_hold")
        })
        .launcher("node_sequential_move_to_door", |l| {
            l.run_with("achieve_move_to", [("destination", "at_a_doorway")])
                .run("observe_is_door_open")
                .then("node_condition_decide_after_is_open")
        })
        .conditional("node_condition_decide_after_is_open", |c| {
            c.branch(
                "_observe_is_door_open_door_is_open",
                "node_sequential_move_to_target",
            )
            .branch(
                "!_observe_is_door_open_door_is_open",
                "node_sequential_is_door_locked",
            )
        })
        .launcher("node_sequential_is_door_locked", |l| {
            l.run("observe_is_door_locked")
                .then("node_condition_decide_after_is_locked")
        })
        .conditional("node_condition_decide_after_is_locked", |c| {
            c.branch(
                "_observe_is_door_locked_door_is_locked",
                "node_sequential_door_unlock",
            )
            .branch(
                "!_observe_is_door_locked_door_is_locked",
                "node_sequential_door_open",
            )
        })
        .launcher("node_sequential_door_unlock", |l| {
            l.run("achieve_door_unlock")
                .then("node_sequential_door_open")
        })
        .launcher("node_sequential_door_open", |l| {
            l.run("achieve_door_open")
                .then("node_sequential_move_to_target")
        })
        .launcher("node_sequential_move_to_target", |l| {
            l.run_with("achieve_move_to", [("destination", "at_b_doorway")])
                .run_with("achieve_move_to", [("destination", "at_b_target")])
        })
        .root("node_sequential_start")
}

/// The probability that [`door_and_key`]'s robot reaches `at_b_target`:
/// exactly **1**. Every probability is 1 and all four paths (door seen open;
/// closed and seen unlocked; closed and seen locked, unlocked while the key is
/// held) end there: `maintain_key_hold` starts right after the key is taken
/// and lasts 25.01, while the unlock ends at most 6 + 10 + 7 + 2 = 25 later, so
/// the parallel requirement always holds (with U[25, 25] it would not, which
/// is why the thesis chose 25.01). So `A<> robot_location == at_b_target`
/// holds, within [`DOOR_AND_KEY_MAX_DURATION`].
///
/// ```
/// assert_eq!(plp_core::reference::door_and_key_reach_probability(), 1.0);
/// ```
pub fn door_and_key_reach_probability() -> f64 {
    1.0
}

/// The longest run of [`door_and_key`] to `at_b_target`, in time units: 6 + 2
/// + 6 + 10 + 7 + 2 + 2 + 6 + 6 = 47 (the shortest, with the door seen open, is
///   4 + 1 + 4 + 3 + 4 + 4 = 20).
///
/// ```
/// assert_eq!(plp_core::reference::DOOR_AND_KEY_MAX_DURATION, 47.0);
/// ```
pub const DOOR_AND_KEY_MAX_DURATION: f64 = 47.0;
