#[plp::world]
pub struct W {
    holding: bool,
}

#[plp::plp(achieve, world = W, goal(holding = true), success = 0.8, failure(slip = 0.2), runtime = uniform(1.0, 2.0))]
pub fn grasp() {}

#[plp::plp(maintain, world = W, maintained(holding), initially_true, success_termination(grasp.suceeded), runtime = uniform(5.0, 6.0))]
pub fn hold() {}

fn main() {}
