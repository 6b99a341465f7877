// A PLP that names no world is checked against the system's world.
#[plp::world(resources(arm))]
pub struct W {
    door_open: bool,
}

#[plp::plp(achieve, resource(gripper), goal(door_open = true), runtime = uniform(2.0, 5.0))]
pub fn open_door() {}

plp::control_graph! {
    pub script { launcher go { run open_door; } }
}

plp::system! {
    pub fn doors { world: W, plps: [open_door], graphs: [script] }
}

fn main() {}
