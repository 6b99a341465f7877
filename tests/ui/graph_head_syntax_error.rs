// A graph whose body is not in braces is one error: once its name is read,
// the graph's module is still generated, so the system that lists it
// reports nothing more.
#[plp::world]
pub struct W {
    busy: bool,
}

#[plp::plp(achieve, world = W, goal(busy = true), success = 0.9, runtime = uniform(1.0, 2.0))]
pub fn work() {}

plp::control_graph! {
    pub script(world = W) launcher first { run work; }
}

plp::system! {
    pub fn busy { world: W, plps: [work], graphs: [script] }
}

fn main() {}
