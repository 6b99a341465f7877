// A probabilistic node without branches cannot choose: PLP0109 is an error
// for it (for an empty conditional node it is a warning: the node fails
// visibly when reached, see docs/errors.md).
#[plp::world(constants(doorway = 1))]
pub struct W {
    #[plp(range = 0..=3)]
    robot_location: i64,
    door_open: bool,
}

#[plp::plp(achieve, world = W, input(destination: i64 in 0..=3), goal(robot_location = destination), runtime = uniform(2.0, 5.0))]
pub fn move_to() {}

plp::control_graph! {
    pub script(world = W) {
        launcher go { run move_to(destination = doorway); then decide; }
        probabilistic decide { }
    }
}

fn main() {}
