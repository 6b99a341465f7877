// Items that name no world are checked against the system's world.
#[plp::world(constants(doorway = 1))]
pub struct W {
    #[plp(range = 0..=3)]
    robot_location: i64,
    door_open: bool,
}

#[plp::plp(achieve, precondition(!dor_open), goal(door_open = true), runtime = uniform(2.0, 5.0))]
pub fn open_door() {}

#[plp::plp(achieve, input(destination: i64 in 0..=3), goal(robot_location = destination), runtime = uniform(2.0, 5.0))]
pub fn move_to() {}

plp::control_graph! {
    pub script {
        launcher go { run move_to(destination = doorway); run open_door; update doorway = 2; }
    }
}

plp::system! {
    pub fn doors { world: W, plps: [move_to, open_door], graphs: [script] }
}

fn main() {}
