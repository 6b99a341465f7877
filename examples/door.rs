//! The paper's door-crossing system (Fig. 4): the robot moves to the doorway,
//! looks whether the door is open, opens it if needed, and goes through to
//! the target.
//!
//! Run it with `cargo run --release --example door`: it builds the system
//! with the builder API, translates it, prints a summary, writes `door.xml`
//! (an UPPAAL model with the queries below) into the current directory.

use plp::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let system = plp::reference::door_crossing()?;
    let queries = [
        "Pr[<=30](<> cross_door.done)",
        "Pr[<=30](<> robot_location == target)",
        "Pr[<=30](<> open_door.failed)",
        "E<> cross_door.done",
    ];
    let model = Model::new(&system, &queries)?;
    println!("{}", model.summary());
    let path = "door.xml";
    model.write_uppaal_file(path, &plp::uppaal::WriteOptions::default())?;
    println!("wrote {path} with {} queries", queries.len());
    Ok(())
}
