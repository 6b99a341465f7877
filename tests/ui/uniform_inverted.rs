#[plp::world(constants(doorway = 1))]
pub struct W {
    #[plp(range = 0..=3)]
    robot_location: i64,
    door_open: bool,
}

#[plp::plp(achieve, world = W, goal(door_open = true), runtime = uniform(5.0, 2.0))]
pub fn open_door() {}

fn main() {}
