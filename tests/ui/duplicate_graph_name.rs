#[plp::world]
pub struct W {
    door_open: bool,
}

#[plp::plp(achieve, world = W, goal(door_open = true), runtime = uniform(2.0, 5.0))]
pub fn open_door() {}

plp::control_graph! {
    pub first(world = W, name = "script") { launcher go { run open_door; } }
}

plp::control_graph! {
    pub second(world = W, name = "script") { launcher go { run open_door; } }
}

plp::system! {
    pub fn doors { world: W, plps: [open_door], graphs: [first, second, first] }
}

fn main() {}
