#[plp::world(constants(doorway = 1))]
pub struct W {
    #[plp(range = 0..=3)]
    robot_location: i64,
    door_open: bool,
}

#[plp::plp(achieve, world = W, goal(door_open = true), runtime = uniform(2.0, 5.0))]
pub fn open_door() {}

plp::control_graph! {
    pub script(world = W) { launcher go { run open_door; } }
}

plp::system! {
    #[verify("Pr[<=60](<> door_open >= 0.9")]
    pub fn doors { world: W, plps: [open_door], graphs: [script] }
}

fn main() {}
