//! PLPs in builder code, printed by `plp_core::builder::code::plp_builder_module`.

#![allow(clippy::approx_constant)]

use plp_core::prelude::*;

/// Builds the PLP `fetch_tool`.
pub fn fetch_tool() -> Result<Plp, Diagnostics> {
    let plp = Plp::achieve("fetch_tool")
        .doc("Fetches a tool.\nTwo lines, \"quoted\".")
        .input("tool", VarType::Int { lo: 0, hi: 4 })
        .output_param("found", VarType::Bool)
        .execution_param("speed", VarType::Real { lo: Decimal::from_int(0), hi: "2.5".into_decimal()?, resolution: "0.25".into_decimal()? }, 1.5)
        .non_observable_param("attempts", VarType::Int { lo: -3, hi: 3 })
        .parameter(Parameter { name: "grip".into(), ty: VarType::Real { lo: Decimal::from_int(-1), hi: "0.123456789012345678".into_decimal()?, resolution: "0.000000000000000001".into_decimal()? }, kind: ParameterKind::Execution, default: Some(Value::Num("0.123456789012345678".into_decimal()?)), doc: "How hard to grip.".into() })
        .requires_exclusive("arm")
        .requires_quantity("power", 2.5)
        .requires_quantity("bandwidth", "0.123456789012345678")
        .precondition("tool in 0..=3 && !busy")
        .precondition("forall (i : 0..=2) slot_free_i || i > tool")
        .concurrency_condition("battery > 10")
        .parallel_with("hold")
        .mutex_with("drive")
        .parallel_with("watch")
        .side_effect("busy = false")
        .side_effect("if (found) { count = count + 1 }")
        .side_effect("forall (i : 0..=1) { seen_i = true }")
        .progress_measure("distance < last_distance", 0.5)
        .progress_measure("moving -> !stuck", "0.123456789012345678")
        .repeat_while("!found && attempts < 3")
        .goal("found = true; held = tool")
        .success_given("battery > 50", 0.9)
        .success_given("battery > 20", 0.7)
        .success(0.5)
        .failure_mode("slip", 0.05)
        .failure_mode_with("drop", |m| m.probability_given("wet", 0.2).probability(0.01).effect("dropped = true; held = -1").doc("Lost the tool."))
        .general_failure_given("battery < 5", 0.3)
        .success_termination("found")
        .failure_termination("emergency_stop")
        .failure_termination("battery == 0")
        .runtime_given("far", Distribution::normal(10.0, 2.0))
        .runtime(Distribution::gamma(2.0, 1.5))
        .failure_runtime(Distribution::Uniform { lo: "0.5".into_decimal()?, hi: "0.123456789012345678".into_decimal()? })
        .build()?;
    Ok(plp)
}

/// Builds the PLP `hold`.
pub fn hold() -> Result<Plp, Diagnostics> {
    let plp = Plp::maintain("hold")
        .complete_mutex()
        .maintained("holding && level == 2")
        .true_after_given("dark", Distribution::exponential(0.5))
        .true_after(Distribution::lognormal(0.1, 0.4))
        .success_given("level > 1", 0.99)
        .general_failure(0.01)
        .success_termination("released")
        .success_timeout(30.0)
        .success_termination("dropped")
        .failure_timeout("0.123456789012345678")
        .failure_termination("stop")
        .runtime(Distribution::constant(60.0))
        .failure_runtime_given("slow", Distribution::constant(120.0))
        .failure_runtime(Distribution::uniform(1.0, 2.0))
        .build()?;
    Ok(plp)
}

/// Builds the PLP `look`.
pub fn look() -> Result<Plp, Diagnostics> {
    let plp = Plp::observe("look")
        .output("seen")
        .ground_truth("door_open || window_open")
        .failure_to_observe_given("dark", 0.3)
        .failure_to_observe(0.01)
        .correct_given("lights_on", 0.99)
        .correct("0.123456789012345678")
        .failure_termination("blinded")
        .runtime(Distribution::uniform(1.0, 2.0))
        .failure_runtime(Distribution::Exponential { rate: "0.123456789012345678".into_decimal()? })
        .build()?;
    Ok(plp)
}

/// Builds the PLP `wall`.
pub fn wall() -> Result<Plp, Diagnostics> {
    let plp = Plp::detect("wall")
        .condition("distance < 1")
        .true_positive_given("foggy", 0.6)
        .true_positive(0.97)
        .false_positive_rate(0.01)
        .detection_time_given("foggy", Distribution::uniform(0.5, 1.0))
        .failure_termination("lost")
        .build()?;
    Ok(plp)
}

/// Builds the PLP `peek`.
pub fn peek() -> Result<Plp, Diagnostics> {
    let plp = Plp::observe("peek")
        .output("glimpse")
        .failure_to_observe(0.0)
        .correct_given("true", 0.9)
        .runtime(Distribution::constant(0.5))
        .build()?;
    Ok(plp)
}

/// Builds the PLP `bump`.
pub fn bump() -> Result<Plp, Diagnostics> {
    let plp = Plp::detect("bump")
        .condition("contact")
        .true_positive(1.0)
        .detection_time(Distribution::constant(0.1))
        .build()?;
    Ok(plp)
}

/// Every PLP of this module, in order.
pub fn plps() -> Result<Vec<Plp>, Diagnostics> {
    Ok(vec![fetch_tool()?, hold()?, look()?, wall()?, peek()?, bump()?])
}
