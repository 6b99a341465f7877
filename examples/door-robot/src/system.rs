//! The door-crossing system (the paper's Fig. 4) stated with the `plp`
//! macros. This one file is compiled twice: as `door_robot::system`, and by
//! `build.rs` (`#[path = "src/system.rs"] mod system;`), which exports it to
//! UPPAAL; so it names nothing of the crate but itself.
//!
//! It is the twin of `plp::reference::door_crossing()` (the builder API):
//! same names, numbers and order, hence the same IR (tested in
//! `tests/macros_door.rs` at the workspace root).

#![allow(missing_docs)]

/// Where the robot is and what it knows.
#[plp::world(constants(room_a = 0, doorway = 1, through_doorway = 2, target = 3))]
pub struct Door {
    /// The robot's place: room A, the doorway, through it, the target.
    #[plp(range = 0..=3, init = 0)]
    pub robot_location: i64,
    /// The truth about the door.
    pub door_open: bool,
    /// What the robot observed.
    pub door_seen_open: bool,
}

/// Drives to a place; cannot pass a closed door.
#[plp::plp(achieve, world = Door,
    input(destination: i64 in 0..=3),
    goal(robot_location = destination),
    success(if destination == through_doorway && !door_open => 0, 0.95),
    runtime = uniform(4.0, 6.0),
    failure_runtime = uniform(1.0, 3.0))]
pub fn move_to(destination: i64) -> i64 {
    // The component itself: here, a stand-in for the driver.
    destination
}

/// Looks at the door.
#[plp::plp(observe, world = Door,
    precondition(robot_location == doorway),
    output = door_seen_open,
    ground_truth = door_open,
    failure_to_observe = 0.01,
    correct = 0.98,
    runtime = uniform(1.0, 2.0))]
pub mod is_door_open {
    /// The component: reads the camera.
    pub fn look() -> bool {
        true
    }
}

/// Pushes the door open.
#[plp::plp(achieve, world = Door,
    precondition(robot_location == doorway && !door_open),
    goal(door_open = true),
    success = 0.9,
    failure(stuck = 0.1),
    runtime = uniform(2.0, 5.0))]
pub fn open_door() {}

plp::control_graph! {
    /// Fig. 4: N1 go_to_door, N2 decide, N3 open, N4 go_through.
    pub cross_door(world = Door) {
        launcher go_to_door {
            run move_to(destination = doorway);
            run is_door_open;
            then decide;
        }
        conditional decide {
            if door_seen_open => go_through;
            if !door_seen_open => open;
        }
        launcher open {
            run open_door;
            then go_through;
        }
        launcher go_through {
            run move_to(destination = through_doorway);
            run move_to(destination = target);
        }
    }
}

plp::system! {
    /// The paper's Fig. 4: go to the door, look, open it if it is closed, go through.
    #[verify("Pr[<=30](<> robot_location == target) >= 0.7")]
    #[verify(estimate = "Pr[<=30](<> robot_location == target)", within = 0.7..=0.8)]
    #[verify("Pr[<=30](<> open_door.failed) <= 0.15")]
    pub fn door_crossing {
        world: Door,
        plps: [move_to, is_door_open, open_door],
        graphs: [cross_door],
    }
}

/// The queries written into the UPPAAL file.
pub const QUERIES: &[&str] = &[
    "Pr[<=30](<> cross_door.done)",
    "Pr[<=30](<> robot_location == target)",
    "E<> cross_door.done",
];
