#[plp::world]
pub struct W {
    door_open: bool,
    holding_key: bool,
}

#[plp::plp(maintain, world = W, maintained(holding_key), initially_true, success = 1.0, runtime = uniform(1.0, 10.0))]
pub fn hold_key() {}

#[plp::plp(achieve, world = W, parallel(hold_key), mutex(hold_key), goal(door_open = true), runtime = uniform(2.0, 5.0))]
pub fn open_door() {}

fn main() {}
