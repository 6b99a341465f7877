// One syntax error in one PLP's attribute (a missing comma) is one error:
// the PLP's module is still generated, so the graph that runs the PLP and
// binds its parameter, and the system that lists it, report nothing more.
#[plp::world(constants(doorway = 1))]
pub struct W {
    #[plp(range = 0..=3)]
    robot_location: i64,
    door_open: bool,
}

#[plp::plp(achieve, world = W, input(destination: i64 in 0..=3), goal(robot_location = destination) success = 0.9, runtime = uniform(2.0, 5.0))]
pub fn move_to() {}

#[plp::plp(achieve, world = W, goal(door_open = true), success = 0.9, runtime = uniform(1.0, 2.0))]
pub fn open_door() {}

plp::control_graph! {
    pub script(world = W) {
        launcher go { run move_to(destination = doorway); run open_door; }
    }
}

plp::system! {
    pub fn door { world: W, plps: [move_to, open_door], graphs: [script] }
}

fn main() {}
