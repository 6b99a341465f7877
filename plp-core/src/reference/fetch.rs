//! The fetch example: a mobile manipulator that drives to an object, grasps
//! it (retrying a slipped grasp) while holding its arm steady, and brings
//! it home. It shows the recovery constructs (`retry`) and two PLPs started
//! together by one concurrent node.

use crate::diagnostic::Diagnostics;
use crate::model::{ControlGraph, Distribution, Plp, System};

/// How many more times `grasp` is tried after a slip.
pub const FETCH_GRASP_RETRIES: i32 = 2;

/// The fetch system (time in seconds).
///
/// - Variables: `holding` (the object is in the gripper, initially
///   `false`), `arm_steady` (initially `false`, made true by
///   `hold_arm_steady`).
/// - `navigate` (achieve): success 0.95, failure mode `blocked` 0.05;
///   runtime uniform(4, 6), failure runtime uniform(1, 2).
/// - `grasp` (achieve): must run in parallel with `hold_arm_steady`; goal
///   `holding = true`; success 0.8, failure mode `slip` 0.2; runtime
///   uniform(1, 2), failure runtime uniform(0.5, 1).
/// - `hold_arm_steady` (maintain): keeps `arm_steady` (initially true),
///   never fails (success 1), and ends when `holding` becomes true, that
///   is when the grasp phase is over, retries included (at the latest
///   after its runtime uniform(30, 40)).
/// - `return_home` (achieve): success 0.95, failure mode `blocked` 0.05;
///   runtime uniform(4, 6).
/// - Graph `fetch`: `go` runs `navigate`, then `grasp_phase` starts
///   `do_grasp` (runs `grasp` with `retry(2)`: three attempts in all, then
///   `go_home`) and `steady` (runs `hold_arm_steady`) together; `go_home`
///   runs `return_home`. A failed `navigate` or `return_home`, or a third
///   slip, is final.
///
/// Exact answer: see [`fetch_done_probability`].
///
/// # Errors
/// None in practice (tested); see the [module docs](super).
///
/// ```
/// let s = plp_core::reference::fetch()?;
/// assert_eq!(s.plps.len(), 4);
/// assert_eq!(s.graph("fetch").unwrap().nodes.len(), 5);
/// # Ok::<(), plp_core::Diagnostics>(())
/// ```
pub fn fetch() -> Result<System, Diagnostics> {
    System::builder("fetch")
        .doc("A mobile manipulator drives to an object, grasps it while holding its arm steady (retrying a slipped grasp), and brings it home.")
        .bool_var("holding", false)
        .bool_var("arm_steady", false)
        .plp(
            Plp::achieve("navigate")
                .doc("Drives to the object.")
                .success(0.95)
                .failure_mode("blocked", 0.05)
                .runtime(Distribution::uniform(4.0, 6.0))
                .failure_runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(
            Plp::achieve("grasp")
                .doc("Closes the gripper on the object; needs the arm held steady.")
                .parallel_with("hold_arm_steady")
                .goal("holding = true")
                .success(0.8)
                .failure_mode("slip", 0.2)
                .runtime(Distribution::uniform(1.0, 2.0))
                .failure_runtime(Distribution::uniform(0.5, 1.0)),
        )
        .plp(
            Plp::maintain("hold_arm_steady")
                .doc("Holds the arm steady until the object is held.")
                .maintained("arm_steady")
                .initially_true()
                .success(1)
                .success_termination("holding")
                .runtime(Distribution::uniform(30.0, 40.0)),
        )
        .plp(
            Plp::achieve("return_home")
                .doc("Drives back with the object.")
                .success(0.95)
                .failure_mode("blocked", 0.05)
                .runtime(Distribution::uniform(4.0, 6.0)),
        )
        .graph(
            ControlGraph::builder("fetch")
                .doc("Navigate, grasp (retrying a slip) with the arm held steady, return home.")
                .launcher("go", |l| l.run("navigate").then("grasp_phase"))
                .concurrent("grasp_phase", |c| c.targets(["do_grasp", "steady"]))
                .launcher("do_grasp", |l| {
                    l.invoke("grasp", |r| r.retry(i64::from(FETCH_GRASP_RETRIES)))
                        .then("go_home")
                })
                .launcher("steady", |l| l.run("hold_arm_steady"))
                .launcher("go_home", |l| l.run("return_home")),
        )
        .build()
}

/// The exact probability that the script finishes (`fetch.done`), at any
/// time from 16 s on (the longest run: 6 + 3 attempts of at most 1, 1 and
/// 2 + 6): `navigate` succeeds, one of the three attempts of `grasp`
/// succeeds, `return_home` succeeds,
/// 0.95 · (1 − 0.2³) · 0.95 = 0.8952800.
///
/// ```
/// let p = plp_core::reference::fetch_done_probability();
/// assert!((p - 0.89528).abs() < 1e-12);
/// ```
pub fn fetch_done_probability() -> f64 {
    let grasp_fails = 0.2f64.powi(FETCH_GRASP_RETRIES + 1);
    0.95 * (1.0 - grasp_fails) * 0.95
}

/// The time by which every run of [`fetch`] has ended, in seconds.
pub const FETCH_MAX_DURATION: f64 = 16.0;
