#[plp::world]
pub struct W {
    door_open: bool,
    robot_through: bool,
}

#[plp::plp(achieve, world = W, goal(door_open = true), runtime = uniform(2.0, 5.0))]
pub fn open_door() {}

#[plp::plp(achieve, world = W, precondition(door_open), goal(robot_through = true), runtime = uniform(2.0, 5.0))]
pub fn go_through() {}

plp::control_graph! {
    pub script(world = W) {
        launcher go { run open_door; run go_through; }
    }
}

plp::system! {
    pub fn doors { world: W, plps: [open_door], graphs: [script] }
}

fn main() {}
