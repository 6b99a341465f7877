//! The door-crossing system written with the macros — the twin of
//! `examples/door.rs` (builder API). The definitions live in
//! `examples/door-robot/src/system.rs`, shared with the `door-robot` crate.
//!
//! Run it with `cargo run --example door_macros`.

#[path = "door-robot/src/system.rs"]
#[allow(dead_code)]
mod system;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let door = system::door_crossing();
    let analysis = plp::Analysis::new(&door, system::QUERIES)?;
    println!("{}", analysis.summary());
    let twin = plp::reference::door_crossing()?;
    println!("same model as the builder twin: {}", door == twin);
    Ok(())
}
