//! PLPs in builder code, printed by `plp_core::builder::code::plp_builder_module`.

#![allow(clippy::approx_constant)]

use plp_core::prelude::*;

/// Builds the PLP `navigate`.
pub fn navigate() -> Result<Plp, Diagnostics> {
    let plp = Plp::achieve("navigate")
        .doc("Drives to the object.")
        .success(0.95)
        .failure_mode("blocked", 0.05)
        .runtime(Distribution::uniform(4.0, 6.0))
        .failure_runtime(Distribution::uniform(1.0, 2.0))
        .build()?;
    Ok(plp)
}

/// Builds the PLP `grasp`.
pub fn grasp() -> Result<Plp, Diagnostics> {
    let plp = Plp::achieve("grasp")
        .doc("Closes the gripper on the object; needs the arm held steady.")
        .parallel_with("hold_arm_steady")
        .goal("holding = true")
        .success(0.8)
        .failure_mode("slip", 0.2)
        .runtime(Distribution::uniform(1.0, 2.0))
        .failure_runtime(Distribution::uniform(0.5, 1.0))
        .build()?;
    Ok(plp)
}

/// Builds the PLP `hold_arm_steady`.
pub fn hold_arm_steady() -> Result<Plp, Diagnostics> {
    let plp = Plp::maintain("hold_arm_steady")
        .doc("Holds the arm steady until the object is held.")
        .maintained("arm_steady")
        .initially_true()
        .success(1.0)
        .success_termination("holding")
        .runtime(Distribution::uniform(30.0, 40.0))
        .build()?;
    Ok(plp)
}

/// Builds the PLP `return_home`.
pub fn return_home() -> Result<Plp, Diagnostics> {
    let plp = Plp::achieve("return_home")
        .doc("Drives back with the object.")
        .success(0.95)
        .failure_mode("blocked", 0.05)
        .runtime(Distribution::uniform(4.0, 6.0))
        .build()?;
    Ok(plp)
}

/// Every PLP of this module, in order.
pub fn plps() -> Result<Vec<Plp>, Diagnostics> {
    Ok(vec![navigate()?, grasp()?, hold_arm_steady()?, return_home()?])
}
