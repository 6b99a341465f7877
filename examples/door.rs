//! The paper's door-crossing system (Fig. 4): the robot moves to the doorway,
//! looks whether the door is open, opens it if needed, and goes through to
//! the target.
//!
//! Run it with `cargo run --release --example door`: it builds the system
//! with the builder API (`plp::reference::door_crossing`, whose numbers are
//! documented there), translates it, prints a summary, writes `door.xml` (an
//! UPPAAL model with the queries below) into the current directory, and
//! answers the queries with the built-in statistical and symbolic engines.

use plp::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let system = plp::reference::door_crossing()?;
    let queries = [
        // The script finishes (the robot is through the door and at the target).
        "Pr[<=30](<> cross_door.done)",
        "Pr[<=30](<> robot_location == target)",
        // Opening the door fails (the robot then waits at the doorway for ever).
        "Pr[<=30](<> open_door.failed)",
        // The robot believed the door open when it was not.
        "Pr[<=30](<> door_seen_open && !door_open)",
        // A hypothesis test: the script succeeds in at least 70% of the runs.
        "Pr[<=30](<> cross_door.done) >= 0.7",
        // Exhaustively: can opening the door fail at all? Does every run finish?
        "E<> open_door.failed",
        "A<> cross_door.done",
    ];
    let analysis = Analysis::new(&system, &queries)?;
    println!("{}\n", analysis.summary());
    let path = "door.xml";
    analysis.write_uppaal_file(path, &plp::uppaal::WriteOptions::default())?;
    println!("wrote {path} with {} queries\n", queries.len());
    let options = CheckOptions::default();
    for i in 0..queries.len() {
        println!("{}", analysis.check(i, &options)?);
    }
    println!(
        "exact probability that the robot reaches the target: {:.6}",
        plp::reference::door_crossing_reach_probability()
    );
    Ok(())
}
