#[plp::world]
pub struct W {
    holding: bool,
}

#[plp::plp(achieve, world = W, goal(holding = true), success = 0.8, failure(slip = 0.2), runtime = uniform(1.0, 2.0))]
pub fn grasp() {}

#[plp::plp(achieve, world = W, runtime = uniform(1.0, 2.0))]
pub fn give_up() {}

plp::control_graph! {
    pub script(world = W) {
        fallback pick { run grasp; run give_up; on_failure(slip) -> stop; }
        launcher stop { run give_up; }
    }
}

fn main() {}
