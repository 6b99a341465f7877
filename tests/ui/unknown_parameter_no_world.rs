// Without `world = …` the graph's expressions are not type-checked, but its
// bindings are still checked against the PLP's parameters.
#[plp::plp(achieve, input(destination: i64 in 0..=3), goal(robot_location = destination), runtime = uniform(2.0, 5.0))]
pub fn move_to() {}

plp::control_graph! {
    pub script {
        launcher go { run move_to(destination = 1, speed = 2); }
    }
}

fn main() {}
