#[plp::world(constants(far = 9))]
pub struct W {
    #[plp(range = 0..=3)]
    robot_location: i64,
    #[plp(range = 0.0..=100.0, resolution = 0.5)]
    battery: f64,
}

#[plp::plp(achieve, world = W, goal(robot_location = 7), side_effect(battery = 10.25), runtime = uniform(2.0, 5.0))]
pub fn move_far() {}

plp::control_graph! {
    pub script(world = W) {
        launcher go { run move_far; update robot_location = far - 1; }
    }
}

fn main() {}
