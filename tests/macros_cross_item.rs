//! A system that uses everything the compile-time checks across items look
//! at — bindings of every parameter kind, renamed PLPs, concurrent modules,
//! exclusive and quantity resources, items with and without `world = …` —
//! and is valid: it compiles (no check fires) and `plp-core` accepts it
//! (the generated `lab_is_valid` test, and the assertions below).

#![allow(missing_docs, dead_code)]

mod lab {
    #[plp::world(constants(room_a = 0, bench = 2), resources(arm, power = 4.5))]
    pub struct Lab {
        #[plp(range = 0..=3, init = 0)]
        pub robot_location: i64,
        pub holding_sample: bool,
        pub sample_seen: bool,
        pub lights_on: bool,
    }

    /// Drives somewhere, at a speed (an execution parameter with a default).
    #[plp::plp(achieve, world = Lab,
        input(destination: i64 in 0..=3),
        execution(speed: f64 in 0.0..=2.0, resolution = 0.5, default = 1.0),
        resource(power = 4.5),
        goal(robot_location = destination),
        success = 0.95,
        runtime = uniform(1.0, 2.0))]
    pub fn drive() {}

    /// Keeps the arm steady while the sample is picked (a parallel module).
    #[plp::plp(maintain, world = Lab, name = "steady",
        maintained(holding_sample),
        initially_true,
        success = 1.0,
        runtime = uniform(1.0, 10.0))]
    pub fn keep_steady() {}

    /// Picks the sample; the arm must be held steady meanwhile.
    #[plp::plp(achieve, world = Lab,
        parallel(keep_steady),
        resource(arm),
        precondition(robot_location == bench),
        goal(holding_sample = true),
        success = 0.9,
        failure(dropped = 0.1),
        runtime = uniform(2.0, 4.0))]
    pub fn pick() {}

    /// Looks for the sample, reporting into an output parameter.
    #[plp::plp(observe, world = Lab,
        output_param(seen: bool),
        output = seen,
        ground_truth = holding_sample,
        failure_to_observe = 0.0,
        correct = 0.99,
        runtime = uniform(0.5, 1.0))]
    pub mod look {}

    /// Switches the lights on; names no world (checked by `system!`).
    #[plp::plp(achieve, resource(power = 1),
        precondition(!lights_on),
        goal(lights_on = true),
        runtime = uniform(0.5, 1.0))]
    pub fn lights() {}

    plp::control_graph! {
        pub fetch(world = Lab) {
            launcher go {
                run lights;
                run drive(destination = bench);
                run look(seen = sample_seen);
                then decide;
            }
            conditional decide {
                if !sample_seen => take;
                if sample_seen => back;
            }
            launcher take { run keep_steady; run pick; then back; }
            launcher back { run drive(destination = room_a, speed = 2.0); }
        }
    }

    plp::control_graph! {
        /// Names no world: its names are checked against the system's.
        pub tidy {
            launcher home { run drive(destination = room_a) update lights_on = false; }
        }
    }

    plp::system! {
        pub fn lab {
            world: Lab,
            plps: [drive, keep_steady, pick, look, lights],
            graphs: [fetch, tidy],
        }
    }
}

#[test]
fn the_system_is_valid_and_complete() {
    let s = lab::lab();
    assert_eq!(s.plps.len(), 5);
    assert_eq!(s.graphs.len(), 2);
    assert!(s.plp("steady").is_some());
}

#[test]
fn the_descriptions_match_the_items() {
    let m = lab::drive::__META;
    assert_eq!(m.name, "drive");
    assert_eq!(m.params, ["destination", "speed"]);
    assert_eq!(m.required, ["destination"]);
    let ranges: Vec<_> = m.ranges.iter().map(|r| r.map(|r| r.text)).collect();
    assert_eq!(ranges, [Some("int[0, 3]"), Some("real[0, 2] step 0.5")]);
    assert_eq!(m.resources.len(), 1);
    assert!(m.world.is_some());
    assert_eq!(lab::pick::__META.modules, ["steady"]);
    assert!(lab::lights::__META.world.is_none());
    assert_eq!(lab::lights::__META.reads, ["lights_on"]);
    assert_eq!(lab::lights::__META.writes, ["lights_on"]);
    let g = lab::fetch::__META;
    assert_eq!(g.plps, ["lights", "drive", "look", "steady", "pick"]);
    assert_eq!(g.runs.len(), 6);
    let run = lab::tidy::__META.runs[0];
    assert_eq!(
        (run.reads, run.writes),
        (&["room_a"][..], &["lights_on"][..])
    );
}
