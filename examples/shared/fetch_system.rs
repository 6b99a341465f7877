//! The fetch system (a mobile manipulator that retries a slipped grasp
//! while holding its arm steady) stated with the `plp` macros: the twin of
//! `plp::reference::fetch()` (the builder API), with the same names,
//! numbers and order, hence the same model (tested in
//! `tests/macros_fetch.rs`). Shared by `examples/fetch.rs` and that test.

#![allow(missing_docs)]

/// What the robot holds.
#[plp::world]
pub struct Fetch {
    /// The object is in the gripper.
    pub holding: bool,
    /// The arm is held steady.
    pub arm_steady: bool,
}

/// Drives to the object.
#[plp::plp(achieve, world = Fetch,
    success = 0.95,
    failure(blocked = 0.05),
    runtime = uniform(4.0, 6.0),
    failure_runtime = uniform(1.0, 2.0))]
pub fn navigate() {}

/// Closes the gripper on the object; needs the arm held steady.
#[plp::plp(achieve, world = Fetch,
    parallel(hold_arm_steady),
    goal(holding = true),
    success = 0.8,
    failure(slip = 0.2),
    runtime = uniform(1.0, 2.0),
    failure_runtime = uniform(0.5, 1.0))]
pub fn grasp() {}

/// Holds the arm steady until the object is held.
#[plp::plp(maintain, world = Fetch,
    maintained(arm_steady),
    initially_true,
    success = 1,
    success_termination(holding),
    runtime = uniform(30.0, 40.0))]
pub fn hold_arm_steady() {}

/// Drives back with the object.
#[plp::plp(achieve, world = Fetch,
    success = 0.95,
    failure(blocked = 0.05),
    runtime = uniform(4.0, 6.0))]
pub fn return_home() {}

plp::control_graph! {
    /// Navigate, grasp (retrying a slip) with the arm held steady, return home.
    pub fetch_script(world = Fetch, name = "fetch") {
        launcher go {
            run navigate;
            then grasp_phase;
        }
        concurrent grasp_phase {
            start do_grasp;
            start steady;
        }
        launcher do_grasp {
            run grasp retry(2);
            then go_home;
        }
        launcher steady {
            run hold_arm_steady;
        }
        launcher go_home {
            run return_home;
        }
    }
}

plp::system! {
    /// A mobile manipulator drives to an object, grasps it while holding its arm steady (retrying a slipped grasp), and brings it home.
    #[verify("Pr[<=100](<> fetch.done) >= 0.85")]
    #[verify(estimate = "Pr[<=100](<> fetch.done)", within = 0.85..=0.94)]
    #[verify("Pr[<=100](<> grasp.trap_concurrent_0) <= 0.01")]
    #[verify("A[] !grasp.trap_concurrent_0")]
    pub fn fetch {
        world: Fetch,
        plps: [navigate, grasp, hold_arm_steady, return_home],
        graphs: [fetch_script],
    }
}

/// The queries the example answers.
pub const QUERIES: &[&str] = &[
    "Pr[<=100](<> fetch.done)",
    "Pr[<=100](<> grasp.failed_slip)",
    "E<> fetch.done",
    "A[] !grasp.trap_concurrent_0",
];
