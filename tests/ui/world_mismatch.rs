#[plp::world]
pub struct Door {
    door_open: bool,
}

#[plp::world]
pub struct Lab {
    door_open: bool,
    lights_on: bool,
}

#[plp::plp(achieve, world = Lab, goal(lights_on = true), runtime = uniform(1.0, 2.0))]
pub fn switch_on() {}

plp::control_graph! {
    pub script(world = Door) { launcher go { run switch_on; } }
}

plp::system! {
    pub fn doors { world: Door, plps: [switch_on], graphs: [script] }
}

fn main() {}
