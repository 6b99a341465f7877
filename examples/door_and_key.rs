//! The original tool's locked-door-and-key example (`example_02`): the robot
//! fetches a key, holds it while moving to the door, looks whether the door
//! is open, and if not whether it is locked, unlocks it (the key must still be
//! held: a `parallel` module), opens it and moves to the target.
//!
//! Run it with `cargo run --example door_and_key`: it writes
//! `door_and_key.xml` and answers a few queries.

use plp::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let system = plp::reference::door_and_key()?;
    let queries = [
        "Pr[<=50](<> robot_location == at_b_target)",
        "Pr[<=50](<> achieve_door_unlock.failed)",
        "Pr[<=50](<> node_sequential_door_unlock.done)",
    ];
    let analysis = Analysis::new(&system, &queries)?;
    println!("{}\n", analysis.summary());
    analysis.write_uppaal_file("door_and_key.xml", &plp::uppaal::WriteOptions::default())?;
    println!("wrote door_and_key.xml with {} queries\n", queries.len());
    for i in 0..queries.len() {
        println!("{}", analysis.check(i, &CheckOptions::default())?);
    }
    Ok(())
}
