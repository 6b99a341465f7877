#[plp::world]
pub struct W {
    #[plp(range = 0..=3, init = 7)]
    robot_location: i64,
}

fn main() {}
