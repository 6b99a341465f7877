//! The attribute form printed by `plp_core::builder::code::plp_attribute`:
//! a snapshot of the door system's PLPs (`tests/emitted/door_attributes.txt`,
//! regenerated with `PLP_BLESS=1 cargo test -p plp-core --test attribute_form`),
//! and, inside the workspace, a comparison with the hand-written twins of the
//! door and fetch systems (`examples/door-robot/src/system.rs`,
//! `examples/shared/fetch_system.rs`), whose attributes the macros compile:
//! the printed attributes are theirs, key for key.
//!
//! Compiling printed attributes here would need the macros and a world type
//! (the macros' own trybuild tests live in the workspace's `tests/`); the
//! comparison with the examples stands in for it, since those files are
//! compiled by the workspace build.

use std::path::PathBuf;

use plp_core::builder::code::plp_attribute;
use plp_core::prelude::*;

fn manifest() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn attributes(system: &System, world: &str) -> Vec<String> {
    system
        .plps
        .iter()
        .map(|p| plp_attribute(p, Some(world), Some(system)))
        .collect()
}

#[test]
fn door_attributes_are_the_checked_in_text() -> Result<(), Diagnostics> {
    let system = plp_core::reference::door_crossing()?;
    let printed = attributes(&system, "Door").join("\n");
    let path = manifest().join("tests/emitted/door_attributes.txt");
    let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
    if on_disk != printed {
        if std::env::var("PLP_BLESS").as_deref() == Ok("1") {
            std::fs::write(&path, &printed).expect("the snapshot can be written");
        } else {
            panic!(
                "`{}` is not what `plp_attribute` prints now; regenerate it with \
                 `PLP_BLESS=1 cargo test -p plp-core --test attribute_form`\n--- printed now ---\n{printed}",
                path.display()
            );
        }
    }
    Ok(())
}

/// The `#[plp::plp(…)]` attributes of a source file, each as its lines.
fn attributes_in(source: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut current: Option<String> = None;
    for line in source.lines() {
        if line.starts_with("#[plp::plp(") {
            current = Some(String::new());
        }
        if let Some(c) = current.as_mut() {
            c.push_str(line);
            c.push('\n');
            if line.ends_with(")]") {
                out.extend(current.take());
            }
        }
    }
    out
}

/// The attribute part of a printed attribute form (no doc, no item).
fn attribute_of(printed: &str) -> String {
    printed
        .lines()
        .skip_while(|l| !l.starts_with("#[plp::plp("))
        .take_while(|l| !l.starts_with("pub fn "))
        .map(|l| format!("{l}\n"))
        .collect()
}

fn compare_with_example(example: &str, system: &System, world: &str) {
    let path = manifest().join("..").join(example);
    let Ok(source) = std::fs::read_to_string(&path) else {
        eprintln!(
            "{} is not here (outside the workspace): comparison skipped",
            path.display()
        );
        return;
    };
    let written = attributes_in(&source);
    let printed: Vec<String> = attributes(system, world)
        .iter()
        .map(|a| attribute_of(a))
        .collect();
    assert_eq!(printed, written, "the attributes of {example}");
}

#[test]
fn door_attributes_are_those_of_the_door_robot_example() -> Result<(), Diagnostics> {
    let system = plp_core::reference::door_crossing()?;
    compare_with_example("examples/door-robot/src/system.rs", &system, "Door");
    Ok(())
}

#[test]
fn fetch_attributes_are_those_of_the_fetch_example() -> Result<(), Diagnostics> {
    let system = plp_core::reference::fetch()?;
    compare_with_example("examples/shared/fetch_system.rs", &system, "Fetch");
    Ok(())
}

#[test]
fn numbers_next_to_real_variables_are_float_literals() -> Result<(), Diagnostics> {
    let system = System::builder("s")
        .real_var("battery", 0.0..=100.0, 0.5, 80.0)
        .int_var("level", 0..=3, 0)
        .constant("half", 0.5)
        .plp(
            Plp::achieve("charge")
                .precondition("battery < 20 && level == 1 && half * 2 == 1")
                .goal("battery = 100; level = level + 1")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .build()?;
    let text = plp_attribute(&system.plps[0], None, Some(&system));
    assert!(
        text.contains("precondition(battery < 20.0 && level == 1 && half * 2.0 == 1.0)"),
        "{text}"
    );
    assert!(
        text.contains("goal(battery = 100.0, level = level + 1)"),
        "{text}"
    );
    let untyped = plp_attribute(&system.plps[0], None, None);
    assert!(
        untyped.contains("precondition(battery < 20 && "),
        "{untyped}"
    );
    Ok(())
}

#[test]
fn docs_become_doc_comments_and_every_kind_has_its_keys() -> Result<(), Diagnostics> {
    let maintain = Plp::maintain("hold")
        .doc("Holds.\n\nFirmly.")
        .input(
            "grip",
            VarType::real("0", "1", "0.1").unwrap_or(VarType::Bool),
        )
        .execution_param("speed", VarType::Int { lo: 0, hi: 3 }, 2)
        .requires_exclusive("arm")
        .requires_quantity("power", 2.5)
        .precondition("grip > 0 && speed < 3")
        .mutex_with("drive")
        .parallel_with("watch")
        .side_effect("busy = true; if (low) { alarm = true; level = level - 1 }")
        .progress_measure("moved", 0.5)
        .maintained("holding")
        .true_after_given("dark", Distribution::exponential(0.5))
        .true_after(Distribution::uniform(1.0, 2.0))
        .success(0.9)
        .failure_mode_with("drop", |m| {
            m.probability_given("wet", 0.2)
                .probability(0.01)
                .effect("dropped = true")
                .doc("Lost it.")
        })
        .success_termination("released")
        .success_timeout(30)
        .failure_termination("stop")
        .failure_timeout(40)
        .failure_termination("halt")
        .runtime(Distribution::constant(60.0))
        .build()?;
    assert_eq!(
        plp_attribute(&maintain, None, None),
        "\
/// Holds.
///
/// Firmly.
#[plp::plp(maintain,
    input(grip: f64 in 0..=1, resolution = 0.1),
    execution(speed: i64 in 0..=3, default = 2),
    resource(arm, power = 2.5),
    precondition(grip > 0.0 && speed < 3),
    mutex(drive),
    parallel(watch),
    side_effect(busy = true, if low { alarm = true; level = level - 1 }),
    progress(moved, frequency = 0.5),
    maintained(holding),
    true_after(if dark => exponential(0.5), uniform(1.0, 2.0)),
    success = 0.9,
    failure(drop(if wet => 0.2, 0.01), effect(dropped = true), doc = \"Lost it.\"),
    success_termination(released),
    success_timeout = 30,
    failure_termination(stop),
    failure_timeout = 40,
    failure_termination(halt),
    runtime = constant(60.0))]
pub fn hold() {}
"
    );
    let detect = Plp::detect("type")
        .condition("distance < 1 && !(a == b)")
        .true_positive(0.97)
        .false_positive_rate(0.01)
        .detection_time(Distribution::normal(0.5, 0.1))
        .build()?;
    assert_eq!(
        plp_attribute(&detect, Some("World"), None),
        "\
#[plp::plp(detect, name = \"type\", world = World,
    condition(distance < 1 && !(a == b)),
    true_positive = 0.97,
    false_positive_rate = 0.01,
    detection_time = normal(0.5, 0.1))]
pub fn r#type() {}
"
    );
    Ok(())
}
