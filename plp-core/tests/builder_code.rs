//! Builder code printed by `plp_core::builder::code`, compiled for real: the
//! files under `tests/emitted/` are exactly what `plp_builder_module` prints
//! for the door system, the fetch system and a set of PLPs that uses every
//! builder method (`every_field()` below). Each file is compiled into this
//! test as a module; the tests check that its functions build PLPs equal to
//! the ones it was printed from, and that the printer still prints exactly
//! the checked-in text, so the files cannot go stale.
//!
//! After a change to the printer, regenerate the files with
//! `PLP_BLESS=1 cargo test -p plp-core --test builder_code`, then run the
//! tests again (they compile the new files).

use std::path::PathBuf;

use plp_core::builder::code::{plp_builder_code, plp_builder_module};
use plp_core::prelude::*;

#[rustfmt::skip]
#[path = "emitted/door_plps.rs"]
mod door_plps;

#[rustfmt::skip]
#[path = "emitted/fetch_plps.rs"]
mod fetch_plps;

#[rustfmt::skip]
#[path = "emitted/every_field_plps.rs"]
mod every_field_plps;

const PRELUDE: &str = "plp_core::prelude";

/// Compares the checked-in file with what the printer prints now; with
/// `PLP_BLESS=1`, rewrites the file instead.
fn check_file(name: &str, printed: &str) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/emitted")
        .join(name);
    let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
    if on_disk == printed {
        return;
    }
    if std::env::var("PLP_BLESS").as_deref() == Ok("1") {
        std::fs::write(&path, printed).expect("the emitted file can be written");
        eprintln!(
            "rewrote {}; run the tests again to compile it",
            path.display()
        );
        return;
    }
    let first = on_disk
        .lines()
        .zip(printed.lines())
        .position(|(a, b)| a != b)
        .map_or_else(
            || "at the end".to_string(),
            |i| format!("at line {}", i + 1),
        );
    panic!(
        "`{}` is not what the printer prints now (first difference {first}); regenerate it with \
         `PLP_BLESS=1 cargo test -p plp-core --test builder_code`, then run the tests again\n\
         --- printed now ---\n{printed}",
        path.display()
    );
}

#[test]
fn door_code_rebuilds_the_door_system_plps() -> Result<(), Diagnostics> {
    let system = plp_core::reference::door_crossing()?;
    assert_eq!(door_plps::plps()?, system.plps);
    assert_eq!(door_plps::open_door()?, system.plps[2]);
    Ok(())
}

#[test]
fn door_code_is_what_the_printer_prints() -> Result<(), Diagnostics> {
    let system = plp_core::reference::door_crossing()?;
    check_file("door_plps.rs", &plp_builder_module(&system.plps, PRELUDE));
    Ok(())
}

#[test]
fn fetch_code_rebuilds_the_fetch_system_plps() -> Result<(), Diagnostics> {
    let system = plp_core::reference::fetch()?;
    check_file("fetch_plps.rs", &plp_builder_module(&system.plps, PRELUDE));
    assert_eq!(fetch_plps::plps()?, system.plps);
    Ok(())
}

fn d(s: &str) -> Decimal {
    s.parse().expect("decimal literal")
}

/// PLPs that between them use every builder method and every form of value:
/// parameters of each kind (one given as a whole `Parameter`, with a doc),
/// real types, exclusive and quantity resources, all condition lists,
/// parallel and mutex modules, side effects with `if` and `forall`,
/// progress measures, repeat, conditional values with and without a
/// fallback, failure modes with cases, effects and docs, every
/// distribution, decimals that have no exact `f64` form, and the fields of
/// the four kinds (time-outs among maintain's terminations).
fn every_field() -> Result<Vec<Plp>, Diagnostics> {
    let long = d("0.123456789012345678");
    let achieve = Plp::achieve("fetch_tool")
        .doc("Fetches a tool.\nTwo lines, \"quoted\".")
        .input("tool", VarType::Int { lo: 0, hi: 4 })
        .output_param("found", VarType::Bool)
        .execution_param(
            "speed",
            VarType::Real {
                lo: d("0"),
                hi: d("2.5"),
                resolution: d("0.25"),
            },
            1.5,
        )
        .non_observable_param("attempts", VarType::Int { lo: -3, hi: 3 })
        .parameter(Parameter {
            name: "grip".into(),
            ty: VarType::Real {
                lo: d("-1"),
                hi: long,
                resolution: d("0.000000000000000001"),
            },
            kind: ParameterKind::Execution,
            default: Some(Value::Num(long)),
            doc: "How hard to grip.".into(),
        })
        .requires_exclusive("arm")
        .requires_quantity("power", 2.5)
        .requires_quantity("bandwidth", long)
        .precondition("tool in 0..=3 && !busy")
        .precondition("forall (i : 0..=2) slot_free_i || i > tool")
        .concurrency_condition("battery > 10")
        .parallel_with("hold")
        .mutex_with("drive")
        .parallel_with("watch")
        .side_effect("busy = false; if (found) { count = count + 1 }")
        .side_effect("forall (i : 0..=1) { seen_i = true }")
        .progress_measure("distance < last_distance", 0.5)
        .progress_measure("moving -> !stuck", long)
        .repeat_while("!found && attempts < 3")
        .goal("found = true; held = tool")
        .success_given("battery > 50", 0.9)
        .success_given("battery > 20", 0.7)
        .success(0.5)
        .failure_mode("slip", 0.05)
        .failure_mode_with("drop", |m| {
            m.probability_given("wet", 0.2)
                .probability(0.01)
                .effect("dropped = true; held = -1")
                .doc("Lost the tool.")
        })
        .general_failure_given("battery < 5", 0.3)
        .success_termination("found")
        .failure_termination("emergency_stop")
        .failure_termination("battery == 0")
        .runtime_given("far", Distribution::normal(10.0, 2.0))
        .runtime(Distribution::gamma(2.0, 1.5))
        .failure_runtime(Distribution::Uniform {
            lo: d("0.5"),
            hi: long,
        });
    let maintain = Plp::maintain("hold")
        .complete_mutex()
        .maintained("holding && level == 2")
        .true_after_given("dark", Distribution::exponential(0.5))
        .true_after(Distribution::lognormal(0.1, 0.4))
        .success(Given::Cases(vec![Case {
            when: "level > 1".parse()?,
            then: d("0.99"),
        }]))
        .general_failure(0.01)
        .success_termination("released")
        .success_timeout(30)
        .success_termination("dropped")
        .failure_timeout(long)
        .failure_termination("stop")
        .runtime(Distribution::constant(60.0))
        .failure_runtime_given("slow", Distribution::constant(120.0))
        .failure_runtime(Distribution::uniform(1.0, 2.0));
    let observe = Plp::observe("look")
        .output("seen")
        .ground_truth("door_open || window_open")
        .failure_to_observe_given("dark", 0.3)
        .failure_to_observe(0.01)
        .correct_given("lights_on", 0.99)
        .correct(long)
        .failure_termination("blinded")
        .runtime(Distribution::uniform(1.0, 2.0))
        .failure_runtime(Distribution::Exponential { rate: long });
    let detect = Plp::detect("wall")
        .condition("distance < 1")
        .true_positive_given("foggy", 0.6)
        .true_positive(0.97)
        .false_positive_rate(0.01)
        .detection_time_given("foggy", Distribution::uniform(0.5, 1.0))
        .failure_termination("lost");
    let plain_observe = Plp::observe("peek")
        .output("glimpse")
        .correct_given(true, 0.9)
        .runtime(Distribution::constant(0.5));
    let plain_detect = Plp::detect("bump")
        .condition("contact")
        .detection_time(Distribution::constant(0.1));
    Ok(vec![
        achieve.build()?,
        maintain.build()?,
        observe.build()?,
        detect.build()?,
        plain_observe.build()?,
        plain_detect.build()?,
    ])
}

#[test]
fn every_field_code_rebuilds_its_plps() -> Result<(), Diagnostics> {
    let plps = every_field()?;
    check_file("every_field_plps.rs", &plp_builder_module(&plps, PRELUDE));
    assert_eq!(every_field_plps::plps()?, plps);
    Ok(())
}

#[test]
fn the_code_of_one_plp_is_the_chain_inside_its_function() -> Result<(), Diagnostics> {
    let system = plp_core::reference::door_crossing()?;
    let code = plp_builder_code(&system.plps[0]);
    assert_eq!(
        code,
        "Plp::achieve(\"move_to\")
    .doc(\"Drives to a place; cannot pass a closed door.\")
    .input(\"destination\", VarType::Int { lo: 0, hi: 3 })
    .goal(\"robot_location = destination\")
    .success_given(\"destination == through_doorway && !door_open\", 0.0)
    .success(0.95)
    .runtime(Distribution::uniform(4.0, 6.0))
    .failure_runtime(Distribution::uniform(1.0, 3.0))
    .build()?"
    );
    let module = plp_builder_module(&system.plps, PRELUDE);
    let indented: String = code
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                format!("    let plp = {l}\n")
            } else {
                format!("    {l}\n")
            }
        })
        .collect();
    assert!(
        module.contains(&format!("{indented};\n    Ok(plp)\n}}\n").replace("?\n;", "?;")),
        "{module}"
    );
    Ok(())
}
