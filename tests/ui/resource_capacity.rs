#[plp::world(resources(arm, power = 4))]
pub struct W {
    door_open: bool,
}

#[plp::plp(achieve, world = W, resource(arm, power = 5), goal(door_open = true), runtime = uniform(2.0, 5.0))]
pub fn open_door() {}

fn main() {}
