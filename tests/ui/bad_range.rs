#[plp::world]
pub struct W {
    #[plp(range = 5..=1)]
    robot_location: i64,
}

fn main() {}
