//! The fetch example: a mobile manipulator drives to an object, grasps it
//! while holding its arm steady (a slipped grasp is retried, three attempts
//! in all), and brings it home.
//!
//! Run it with `cargo run --release --example fetch`: it builds the system
//! with the macros (`examples/shared/fetch_system.rs`, the twin of the
//! builder's `plp::reference::fetch`, whose numbers are documented there),
//! writes `fetch.xml` (an UPPAAL model with the queries) into the current
//! directory, and answers the queries with the built-in statistical and
//! symbolic engines.

#[path = "shared/fetch_system.rs"]
#[allow(dead_code)]
mod system;

use plp::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let fetch = system::fetch();
    println!(
        "same model as the builder twin: {}",
        fetch == plp::reference::fetch()?
    );
    let analysis = Analysis::new(&fetch, system::QUERIES)?;
    println!("{}\n", analysis.summary());
    let path = "fetch.xml";
    analysis.write_uppaal_file(path, &plp::uppaal::WriteOptions::default())?;
    println!("wrote {path} with {} queries\n", system::QUERIES.len());
    let options = CheckOptions::default();
    for i in 0..system::QUERIES.len() {
        println!("{}", analysis.check(i, &options)?);
    }
    println!(
        "exact probability that the script finishes: {:.6}",
        plp::reference::fetch_done_probability()
    );
    Ok(())
}
