#[plp::world(constants(doorway = 1, target = 3))]
pub struct W {
    #[plp(range = 0..=3)]
    robot_location: i64,
}

#[plp::plp(achieve, world = W, input(destination: i64 in 0..=3), goal(robot_location = destination), runtime = uniform(2.0, 5.0))]
pub fn move_to() {}

plp::control_graph! {
    pub script(world = W) {
        launcher go { run move_to(destination = doorway, destination = target); }
    }
}

fn main() {}
