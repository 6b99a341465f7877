//! The builder puts every field it is given where the model expects it.

use plp_core::prelude::*;

fn d(s: &str) -> Decimal {
    s.parse().expect("decimal literal")
}

fn e(s: &str) -> Expr {
    s.parse().expect("expression")
}

fn body_achieve(p: &Plp) -> &Achieve {
    match &p.body {
        PlpBody::Achieve(a) => a,
        other => panic!("expected achieve, got {other:?}"),
    }
}

#[test]
fn system_declarations() -> Result<(), Diagnostics> {
    let s = System::builder("door")
        .doc("Doc.")
        .bool_var("door_open", true)
        .int_var("robot_location", 0..=5, 1)
        .real_var("battery", 0.0..=100.0, 0.5, 80.0)
        .add_variable(Variable {
            doc: "Described.".into(),
            ..Variable::new("x", VarType::Bool, false)
        })
        .constant("doorway", 3)
        .constant("speed", 0.25)
        .constant("flag", true)
        .add_constant(Constant::new("big", 1_000_000i64))
        .resource("arm")
        .resource_with_capacity("power", 2.5)
        .add_resource(Resource {
            name: "camera".into(),
            capacity: None,
            doc: "Front.".into(),
        })
        .build()?;
    assert_eq!(s.name, "door");
    assert_eq!(s.doc, "Doc.");
    assert_eq!(s.variables.len(), 4);
    assert_eq!(s.variables[0].initial, Value::Bool(true));
    assert_eq!(s.variables[1].ty, VarType::Int { lo: 0, hi: 5 });
    assert_eq!(s.variables[1].initial, Value::from(1));
    assert_eq!(
        s.variables[2].ty,
        VarType::Real {
            lo: d("0"),
            hi: d("100"),
            resolution: d("0.5")
        }
    );
    assert_eq!(s.variables[2].initial, Value::Num(d("80")));
    assert_eq!(s.variables[3].doc, "Described.");
    assert_eq!(s.constant("doorway").map(|c| c.value), Some(Value::from(3)));
    assert_eq!(
        s.constant("speed").map(|c| c.value),
        Some(Value::Num(d("0.25")))
    );
    assert_eq!(s.constant("flag").map(|c| c.value), Some(Value::Bool(true)));
    assert_eq!(s.constants.len(), 4);
    assert_eq!(s.resources.len(), 3);
    assert_eq!(s.resource("power").and_then(|r| r.capacity), Some(d("2.5")));
    assert_eq!(s.resource("camera").map(|r| r.doc.as_str()), Some("Front."));
    Ok(())
}

#[test]
fn common_plp_fields() -> Result<(), Diagnostics> {
    let p = Plp::achieve("grasp")
        .doc("Grasps.")
        .input("object", VarType::Int { lo: 0, hi: 9 })
        .output_param("grip", VarType::Bool)
        .execution_param("force", VarType::Int { lo: 1, hi: 3 }, 2)
        .non_observable_param("slip", VarType::Bool)
        .parameter(Parameter {
            name: "tolerance".into(),
            ty: VarType::Int { lo: 0, hi: 1 },
            kind: ParameterKind::Execution,
            default: Some(Value::from(0)),
            doc: "mm".into(),
        })
        .requires_exclusive("arm")
        .requires_quantity("power", 1.5)
        .precondition("!holding")
        .precondition(Expr::var("arm_ready"))
        .concurrency_condition("power_ok")
        .parallel_with("maintain_balance")
        .mutex_with("drive")
        .complete_mutex()
        .side_effect("attempts = attempts + 1; if (slip) { dropped = true }")
        .side_effect(Assignment::new("done", true))
        .progress_measure("closing", 0.5)
        .repeat_while("!holding")
        .runtime(Distribution::uniform(1.0, 2.0))
        .build()?;
    assert_eq!(p.name, "grasp");
    assert_eq!(p.doc, "Grasps.");
    let kinds: Vec<ParameterKind> = p.parameters.iter().map(|q| q.kind).collect();
    assert_eq!(
        kinds,
        [
            ParameterKind::Input,
            ParameterKind::Output,
            ParameterKind::Execution,
            ParameterKind::NonObservable,
            ParameterKind::Execution
        ]
    );
    assert_eq!(p.parameters[2].default, Some(Value::from(2)));
    assert_eq!(p.parameters[4].doc, "mm");
    assert_eq!(
        p.resources,
        vec![
            ResourceRequirement {
                resource: "arm".into(),
                usage: ResourceUse::Exclusive
            },
            ResourceRequirement {
                resource: "power".into(),
                usage: ResourceUse::Quantity(d("1.5"))
            },
        ]
    );
    assert_eq!(p.preconditions, vec![e("!holding"), e("arm_ready")]);
    assert_eq!(p.concurrency_conditions, vec![e("power_ok")]);
    assert_eq!(
        p.concurrent_modules,
        vec![
            ConcurrentModule::Parallel("maintain_balance".into()),
            ConcurrentModule::Mutex("drive".into())
        ]
    );
    assert!(p.complete_mutex);
    assert_eq!(p.side_effects.len(), 3);
    assert!(matches!(p.side_effects[1], Effect::When { .. }));
    assert_eq!(p.progress_measures[0].condition, e("closing"));
    assert_eq!(p.progress_measures[0].frequency, d("0.5"));
    assert_eq!(p.repeat, Some(e("!holding")));
    Ok(())
}

#[test]
fn achieve_fields() -> Result<(), Diagnostics> {
    let p = Plp::achieve("open_door")
        .goal("door_open = true")
        .goal("attempts = attempts + 1")
        .success_given("door_unlocked", 0.95)
        .success(0.5)
        .failure_mode("stuck", 0.03)
        .failure_mode_with("jammed", |m| {
            m.probability_given("door_unlocked", 0.02)
                .probability(0.4)
                .effect("jammed = true")
                .doc("The handle jams.")
        })
        .general_failure(0.0)
        .runtime_given("door_heavy", Distribution::uniform(4.0, 8.0))
        .runtime(Distribution::uniform(2.0, 5.0))
        .failure_runtime(Distribution::exponential(2.0))
        .success_termination("door_open")
        .failure_termination("door_broken")
        .build()?;
    let a = body_achieve(&p);
    assert_eq!(a.goal.len(), 2);
    assert_eq!(a.goal[0], Assignment::new("door_open", true));
    assert_eq!(
        a.success,
        Given::Cases(vec![
            Case {
                when: e("door_unlocked"),
                then: d("0.95")
            },
            Case {
                when: Expr::Bool(true),
                then: d("0.5")
            },
        ])
    );
    assert_eq!(a.failure_modes.len(), 2);
    assert_eq!(a.failure_modes[0].name, "stuck");
    assert_eq!(a.failure_modes[0].probability, Given::Always(d("0.03")));
    assert_eq!(a.failure_modes[1].probability.values().count(), 2);
    assert_eq!(
        a.failure_modes[1].effects,
        vec![Assignment::new("jammed", true)]
    );
    assert_eq!(a.failure_modes[1].doc, "The handle jams.");
    assert_eq!(a.general_failure, Some(Given::Always(Decimal::ZERO)));
    assert_eq!(a.runtime_success.values().count(), 2);
    assert_eq!(
        a.runtime_failure,
        Some(Given::Always(Distribution::exponential(2.0)))
    );
    assert_eq!(a.success_termination, vec![e("door_open")]);
    assert_eq!(a.failure_termination, vec![e("door_broken")]);
    Ok(())
}

#[test]
fn achieve_defaults_and_given_input() -> Result<(), Diagnostics> {
    let p = Plp::achieve("a")
        .runtime(Distribution::constant(1.0))
        .build()?;
    let a = body_achieve(&p);
    assert_eq!(a.success, Given::Always(Decimal::ONE));
    assert_eq!(a.general_failure, None);
    assert_eq!(a.runtime_failure, None);
    // A whole Given, of f64 or of Decimal.
    let p = Plp::achieve("b")
        .success(Given::Cases(vec![Case {
            when: e("x"),
            then: 0.999,
        }]))
        .runtime(Distribution::constant(1.0))
        .build()?;
    assert_eq!(
        body_achieve(&p).success,
        Given::Cases(vec![Case {
            when: e("x"),
            then: d("0.999")
        }])
    );
    let p = Plp::achieve("c")
        .success("0.125")
        .runtime(Given::Cases(vec![Case {
            when: e("y"),
            then: Distribution::gamma(2.0, 1.5),
        }]))
        .build()?;
    assert_eq!(body_achieve(&p).success, Given::Always(d("0.125")));
    Ok(())
}

#[test]
fn probabilities_are_exact() -> Result<(), Diagnostics> {
    let p = Plp::achieve("a")
        .success(0.999)
        .failure_mode("f", 0.001)
        .runtime(Distribution::uniform(0.1, 0.3))
        .build()?;
    let a = body_achieve(&p);
    assert_eq!(
        a.success.fixed().map(|p| p.to_string()),
        Some("0.999".into())
    );
    assert_eq!(
        a.failure_modes[0]
            .probability
            .fixed()
            .map(|p| p.to_string()),
        Some("0.001".into())
    );
    assert_eq!(
        a.runtime_success.fixed().map(|r| r.to_string()),
        Some("uniform(0.1, 0.3)".into())
    );
    Ok(())
}

#[test]
fn maintain_fields() -> Result<(), Diagnostics> {
    let p = Plp::maintain("hold")
        .maintained("holding_key")
        .true_after_given("cold", Distribution::uniform(2.0, 3.0))
        .true_after(Distribution::constant(1.0))
        .success_termination("key_can_drop")
        .success_timeout(30)
        .failure_termination("key_dropped")
        .failure_timeout(45.5)
        .success(0.99)
        .failure_mode("slip", 0.01)
        .general_failure_given("wet", 0.0)
        .runtime(Distribution::uniform(25.01, 25.01))
        .failure_runtime_given("wet", Distribution::uniform(0.0, 1.0))
        .build()?;
    let PlpBody::Maintain(m) = &p.body else {
        panic!("maintain expected")
    };
    assert_eq!(m.maintained, e("holding_key"));
    let Initially::After(delay) = &m.initially else {
        panic!("delay expected")
    };
    assert_eq!(delay.values().count(), 2);
    assert_eq!(
        m.success_termination,
        vec![
            Termination::When(e("key_can_drop")),
            Termination::After(d("30"))
        ]
    );
    assert_eq!(
        m.failure_termination,
        vec![
            Termination::When(e("key_dropped")),
            Termination::After(d("45.5"))
        ]
    );
    assert_eq!(m.success, Given::Always(d("0.99")));
    assert_eq!(m.failure_modes[0].name, "slip");
    assert!(m.general_failure.is_some());
    assert_eq!(
        m.runtime_success,
        Given::Always(Distribution::Uniform {
            lo: d("25.01"),
            hi: d("25.01")
        })
    );
    assert!(m.runtime_failure.is_some());

    // initially_true undoes a delay; the default is true.
    let p = Plp::maintain("h")
        .maintained("x")
        .true_after(Distribution::constant(1.0))
        .initially_true()
        .runtime(Distribution::constant(1.0))
        .build()?;
    let PlpBody::Maintain(m) = &p.body else {
        panic!("maintain expected")
    };
    assert_eq!(m.initially, Initially::True);
    assert_eq!(m.success, Given::Always(Decimal::ONE));
    Ok(())
}

#[test]
fn observe_fields() -> Result<(), Diagnostics> {
    let p = Plp::observe("is_door_open")
        .output("door_seen_open")
        .ground_truth("door_open")
        .failure_to_observe_given("dark", 0.2)
        .failure_to_observe(0.01)
        .correct_given("dark", 0.7)
        .correct(0.98)
        .failure_termination("camera_broken")
        .runtime(Distribution::uniform(1.0, 2.0))
        .failure_runtime(Distribution::uniform(0.5, 1.0))
        .build()?;
    let PlpBody::Observe(o) = &p.body else {
        panic!("observe expected")
    };
    assert_eq!(o.output, "door_seen_open");
    assert_eq!(o.ground_truth, Some(e("door_open")));
    assert_eq!(o.failure_to_observe.values().count(), 2);
    assert_eq!(o.correct.values().count(), 2);
    assert_eq!(o.failure_termination, vec![e("camera_broken")]);
    assert!(o.runtime_failure.is_some());

    let p = Plp::observe("o")
        .output("v")
        .runtime(Distribution::constant(1.0))
        .build()?;
    let PlpBody::Observe(o) = &p.body else {
        panic!("observe expected")
    };
    assert_eq!(o.failure_to_observe, Given::Always(Decimal::ZERO));
    assert_eq!(o.correct, Given::Always(Decimal::ONE));
    assert_eq!(o.ground_truth, None);
    Ok(())
}

#[test]
fn detect_fields() -> Result<(), Diagnostics> {
    let p = Plp::detect("wall")
        .condition("distance < 1")
        .true_positive_given("foggy", 0.6)
        .true_positive(0.97)
        .false_positive_rate(0.01)
        .detection_time(Distribution::uniform(0.1, 0.2))
        .detection_time_given("foggy", Distribution::uniform(0.5, 1.0))
        .failure_termination("sensor_off")
        .build()?;
    let PlpBody::Detect(det) = &p.body else {
        panic!("detect expected")
    };
    assert_eq!(det.condition, e("distance < 1"));
    assert_eq!(det.true_positive.values().count(), 2);
    assert_eq!(det.false_positive_rate, Some(d("0.01")));
    assert_eq!(
        det.detection_time.as_ref().map(|t| t.values().count()),
        Some(2)
    );
    assert_eq!(det.failure_termination, vec![e("sensor_off")]);
    Ok(())
}

#[test]
fn graph_fields() -> Result<(), Diagnostics> {
    let g = ControlGraph::builder("script")
        .doc("A script.")
        .launcher("start", |l| {
            l.doc("First.")
                .update("attempts = 0")
                .wait(1.5)
                .run("look")
                .run_with("move_to", [("destination", "doorway"), ("speed", "2")])
                .invoke("move_to", |r| {
                    r.bind("destination", 4).wait(0.5).update("moving = true")
                })
                .then("pick")
        })
        .probabilistic("pick", |p| {
            p.join(Join::All)
                .branch(0.5, "left")
                .branch_with(0.25, "right", "via_right = true")
                .end(0.125)
                .end_with(0.125, "gave_up = true")
        })
        .conditional("left", |c| {
            c.branch("door_open", "both")
                .branch_with("!door_open", "right", "retry = true")
                .end("battery_low")
                .end_with("lost", "gave_up = true")
        })
        .concurrent("both", |c| c.target("right").targets(["right2"]))
        .launcher("right", |l| l.run("p"))
        .launcher("right2", |l| l.run("q"))
        .root("start")
        .build()?;
    assert_eq!(g.name, "script");
    assert_eq!(g.doc, "A script.");
    assert_eq!(g.root, "start");
    assert_eq!(g.nodes.len(), 6);

    let start = &g.nodes[0];
    assert_eq!(start.doc, "First.");
    assert_eq!(start.updates, vec![Assignment::new("attempts", 0)]);
    assert_eq!(start.wait, Some(d("1.5")));
    assert_eq!(start.join, Join::Any);
    let NodeKind::Launcher { runs, next } = &start.kind else {
        panic!("launcher expected")
    };
    assert_eq!(next.as_deref(), Some("pick"));
    assert_eq!(runs.len(), 3);
    assert!(runs[0].bindings.is_empty());
    assert_eq!(runs[1].bindings[1].param, "speed");
    assert_eq!(runs[1].bindings[1].value, Expr::num(2));
    assert_eq!(runs[2].bindings[0].value, Expr::num(4));
    assert_eq!(runs[2].wait, Some(d("0.5")));
    assert_eq!(runs[2].updates, vec![Assignment::new("moving", true)]);

    let pick = &g.nodes[1];
    assert_eq!(pick.join, Join::All);
    let NodeKind::Probabilistic { branches } = &pick.kind else {
        panic!("probabilistic expected")
    };
    let targets: Vec<Option<&str>> = branches.iter().map(|b| b.target.as_deref()).collect();
    assert_eq!(targets, [Some("left"), Some("right"), None, None]);
    let probs: Vec<String> = branches.iter().map(|b| b.probability.to_string()).collect();
    assert_eq!(probs, ["0.5", "0.25", "0.125", "0.125"]);
    assert_eq!(
        branches[1].updates,
        vec![Assignment::new("via_right", true)]
    );
    assert_eq!(branches[3].updates, vec![Assignment::new("gave_up", true)]);

    let NodeKind::Conditional { branches } = &g.nodes[2].kind else {
        panic!("conditional expected")
    };
    assert_eq!(branches.len(), 4);
    assert_eq!(branches[1].condition, e("!door_open"));
    assert_eq!(branches[1].updates, vec![Assignment::new("retry", true)]);
    assert_eq!(branches[2].target, None);
    assert_eq!(branches[3].updates.len(), 1);

    assert_eq!(g.nodes[3].successors(), vec!["right", "right2"]);
    Ok(())
}

#[test]
fn default_root_is_the_first_node_and_graphs_can_be_many() -> Result<(), Diagnostics> {
    let plp = |name: &str| Plp::achieve(name).runtime(Distribution::constant(1.0));
    let s = System::builder("two")
        .plp(plp("p"))
        .plp(plp("q"))
        .graph(
            ControlGraph::builder("a")
                .launcher("a1", |l| l.run("p").then("a2"))
                .launcher("a2", |l| l.run("p")),
        )
        .graph(ControlGraph::builder("b").launcher("b1", |l| l.run("q")))
        .graph(ControlGraph {
            name: "c".into(),
            doc: String::new(),
            root: "c1".into(),
            nodes: vec![
                Node::new(
                    "c1",
                    NodeKind::Concurrent {
                        targets: vec!["c2".into()],
                    },
                ),
                Node::new(
                    "c2",
                    NodeKind::Launcher {
                        runs: vec![Invocation::new("q")],
                        next: None,
                    },
                ),
            ],
        })
        .build()?;
    assert_eq!(s.graphs.len(), 3);
    assert_eq!(s.graphs[0].root, "a1");
    assert_eq!(s.graphs[1].root, "b1");
    assert_eq!(s.graphs[2].root, "c1");
    Ok(())
}

#[test]
fn ready_made_plps_and_iterators() -> Result<(), Diagnostics> {
    let ready = Plp::new(
        "raw",
        PlpBody::Detect(Detect {
            condition: Expr::Bool(true),
            true_positive: Given::Always(Decimal::ONE),
            false_positive_rate: None,
            detection_time: None,
            failure_termination: Vec::new(),
        }),
    );
    let s = System::builder("s")
        .bool_var("v", false)
        .plp(ready.clone())
        .plps((0..3).map(|i| {
            Plp::observe(format!("o{i}"))
                .output("v")
                .runtime(Distribution::constant(1.0))
        }))
        .graph(
            ControlGraph::builder("g")
                .launcher("n", |l| l.run("raw").run("o0").run("o1").run("o2")),
        )
        .build()?;
    assert_eq!(s.plps.len(), 4);
    assert_eq!(s.plps[0], ready);
    Ok(())
}

#[test]
fn the_brief_example_builds() -> Result<(), Diagnostics> {
    let system = System::builder("door")
        .bool_var("door_open", false)
        .int_var("robot_location", 0..=5, 1)
        .real_var("battery", 0.0..=100.0, 0.5, 80.0)
        .constant("doorway", 3)
        .resource("arm")
        .plp(
            Plp::achieve("open_door")
                .doc("Pushes the door open.")
                .precondition("robot_location == doorway && !door_open")
                .goal("door_open = true")
                .success(0.9)
                .failure_mode("stuck", 0.05)
                .runtime(Distribution::uniform(2.0, 5.0))
                .failure_runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(
            Plp::achieve("move_to")
                .input("destination", VarType::Int { lo: 0, hi: 5 })
                .goal("robot_location = destination")
                .success(0.99)
                .runtime(Distribution::normal(10.0, 2.0)),
        )
        .plp(
            Plp::observe("is_door_open")
                .output("door_open")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .graph(
            ControlGraph::builder("cross_door")
                .launcher("go_to_door", |l| {
                    l.run_with("move_to", [("destination", "doorway")])
                        .run("is_door_open")
                        .then("decide")
                })
                .conditional("decide", |c| {
                    c.branch("door_open", "go_through")
                        .branch("!door_open", "open")
                })
                .launcher("open", |l| l.run("open_door").then("go_through"))
                .launcher("go_through", |l| {
                    l.run_with("move_to", [("destination", "4")])
                })
                .root("go_to_door"),
        )
        .build()?;
    assert_eq!(system.plps.len(), 3);
    assert_eq!(system.graphs[0].nodes.len(), 4);
    let (again, warnings) = System::builder("w").build_with_warnings()?;
    assert_eq!(again.name, "w");
    assert!(!warnings.has_errors());
    Ok(())
}
