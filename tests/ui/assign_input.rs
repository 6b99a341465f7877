#[plp::world]
pub struct W {
    #[plp(range = 0..=3)]
    robot_location: i64,
}

#[plp::plp(achieve, world = W, input(destination: i64 in 0..=3), goal(destination = 3), runtime = uniform(2.0, 5.0))]
pub fn move_to() {}

fn main() {}
