#[plp::world]
pub struct W {
    door_open: bool,
    holding_key: bool,
}

#[plp::plp(maintain, world = W, maintained(holding_key), initially_true, success = 1.0, runtime = uniform(1.0, 10.0))]
pub fn hold_key() {}

#[plp::plp(achieve, world = W, parallel(hold_key), goal(door_open = true), runtime = uniform(2.0, 5.0))]
pub fn open_door() {}

plp::control_graph! {
    pub script(world = W) {
        launcher go { run open_door; }
    }
}

plp::system! {
    pub fn doors { world: W, plps: [open_door], graphs: [script] }
}

fn main() {}
