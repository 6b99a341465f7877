//! From the robot's log back to the model: the door robot's `open_door`
//! really succeeds only 70 % of the time and takes 3 to 7 time units,
//! although the system declares 0.9 and uniform(2, 5).
//!
//! Run it with `cargo run --release --example learn_door`: it simulates 500
//! missions of the "real" robot and writes their log (`door-log.jsonl`, the
//! records a robot would write), learns the PLPs back from the log against
//! the declared system, prints what the log contradicts, and verifies the
//! script again with the learned numbers.

use plp::logs::learn::{LearnOptions, Learner};
use plp::logs::read::{ReadOptions, read_events};
use plp::prelude::*;
use plp::simulated_log::{SimulatedLog, simulate_log};

/// The door system with `open_door` as it really behaves.
fn real_robot(declared: &System) -> System {
    let mut real = declared.clone();
    let open = Plp::achieve("open_door")
        .precondition("robot_location == doorway && !door_open")
        .goal("door_open = true")
        .success(0.7)
        .failure_mode("stuck", 0.3)
        .runtime(Distribution::uniform(3.0, 7.0))
        .build()
        .expect("a valid PLP");
    if let Some(p) = real.plps.iter_mut().find(|p| p.name == "open_door") {
        *p = open;
    }
    real
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let declared = plp::reference::door_crossing()?;
    let real = real_robot(&declared);
    // 1. The robot's log.
    let log = simulate_log(
        &real,
        &SimulatedLog {
            runs: 500,
            time_bound: 60.0,
            seed: 1,
        },
    )?;
    let path = std::env::temp_dir().join("door-log.jsonl");
    plp::logs::write::write_log(&path, plp::logs::read::Format::JsonLines, log)?;
    println!("the robot's log: {}", path.display());

    // 2. Learn from it, against what the system declares.
    let mut learner = Learner::new(Some(&declared), LearnOptions::default())?;
    let mut rejected = None;
    read_events(&path, &ReadOptions::default(), |event, record| {
        if let Err(d) = learner.push(event, record) {
            rejected.get_or_insert(d);
        }
    })?;
    if let Some(d) = rejected {
        return Err(Box::new(Diagnostics::from(d)));
    }
    let learned = learner.finish();
    for p in &learned.plps {
        println!(
            "{:<14} {:>4} runs  success {:.3} [{:.3}, {:.3}]  runtime {}",
            p.name,
            p.runs,
            p.success.estimate,
            p.success.lower,
            p.success.upper,
            p.runtime
                .as_ref()
                .map_or("—".to_string(), |r| r.distribution().to_string())
        );
    }
    println!("\nwhat the log contradicts:");
    for (plp, flag) in learned.flags() {
        println!("  {plp}.{}: {}", flag.field, flag.message);
    }

    // 3. Verify again with the learned numbers.
    let query = "Pr[<=30](<> cross_door.done)";
    let updated = plp::logs::emit::apply(&declared, &learned)?;
    let options = CheckOptions::default();
    println!("\n{query}");
    println!("  declared: {}", plp::check(&declared, query, &options)?);
    println!("  learned:  {}", plp::check(&updated, query, &options)?);
    Ok(())
}
