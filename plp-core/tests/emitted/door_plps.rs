//! PLPs in builder code, printed by `plp_core::builder::code::plp_builder_module`.

#![allow(clippy::approx_constant)]

use plp_core::prelude::*;

/// Builds the PLP `move_to`.
pub fn move_to() -> Result<Plp, Diagnostics> {
    let plp = Plp::achieve("move_to")
        .doc("Drives to a place; cannot pass a closed door.")
        .input("destination", VarType::Int { lo: 0, hi: 3 })
        .goal("robot_location = destination")
        .success_given("destination == through_doorway && !door_open", 0.0)
        .success(0.95)
        .runtime(Distribution::uniform(4.0, 6.0))
        .failure_runtime(Distribution::uniform(1.0, 3.0))
        .build()?;
    Ok(plp)
}

/// Builds the PLP `is_door_open`.
pub fn is_door_open() -> Result<Plp, Diagnostics> {
    let plp = Plp::observe("is_door_open")
        .doc("Looks at the door.")
        .precondition("robot_location == doorway")
        .output("door_seen_open")
        .ground_truth("door_open")
        .failure_to_observe(0.01)
        .correct(0.98)
        .runtime(Distribution::uniform(1.0, 2.0))
        .build()?;
    Ok(plp)
}

/// Builds the PLP `open_door`.
pub fn open_door() -> Result<Plp, Diagnostics> {
    let plp = Plp::achieve("open_door")
        .doc("Pushes the door open.")
        .precondition("robot_location == doorway && !door_open")
        .goal("door_open = true")
        .success(0.9)
        .failure_mode("stuck", 0.1)
        .runtime(Distribution::uniform(2.0, 5.0))
        .build()?;
    Ok(plp)
}

/// Every PLP of this module, in order.
pub fn plps() -> Result<Vec<Plp>, Diagnostics> {
    Ok(vec![move_to()?, is_door_open()?, open_door()?])
}
