#[plp::world(constants(doorway = 1))]
pub struct W {
    #[plp(range = 0..=3)]
    robot_location: i64,
    door_open: bool,
}

#[plp::plp(achieve, world = W, goal(door_open = true), runtime = uniform(2.0, 5.0))]
pub fn open_door() {}

#[plp::plp(achieve, name = "open_door", world = W, goal(door_open = false), runtime = uniform(2.0, 5.0))]
pub fn close_door() {}

plp::control_graph! {
    pub script(world = W) {
        launcher go { run open_door; run close_door; }
    }
}

plp::system! {
    pub fn doors { world: W, plps: [open_door, close_door], graphs: [script] }
}

fn main() {}
