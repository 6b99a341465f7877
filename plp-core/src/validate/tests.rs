//! Tests of validation: a correct system with every PLP and node kind, one
//! test per diagnostic code (a single fault injected into the correct
//! system), several faults at once, no cascades, the rules of conditional
//! probability sums, the concurrent-start analysis on the benchmark shapes,
//! and a large system.

use super::validate;
use crate::decimal::Decimal;
use crate::diagnostic::{Code, Diagnostic, Diagnostics, Severity};
use crate::expr::{Assignment, Effect, Expr, parse_assignments};
use crate::model::Constant;
use crate::model::{
    Achieve, Binding, Case, ConcurrentModule, CondBranch, ControlGraph, Detect, Distribution,
    FailureMode, Given, Initially, Invocation, Join, Maintain, Node, NodeKind, Observe, Parameter,
    ParameterKind, Plp, PlpBody, ProbBranch, ProgressMeasure, Resource, ResourceRequirement,
    ResourceUse, System, Termination, Value, VarType, Variable,
};

fn d(s: &str) -> Decimal {
    s.parse().unwrap_or_else(|e| panic!("{s}: {e}"))
}

fn e(s: &str) -> Expr {
    s.parse().unwrap_or_else(|err| panic!("{s}: {err}"))
}

fn asg(s: &str) -> Vec<Assignment> {
    parse_assignments(s).unwrap_or_else(|err| panic!("{s}: {err}"))
}

fn p(s: &str) -> Given<Decimal> {
    Given::Always(d(s))
}

fn cases(cs: &[(&str, &str)]) -> Given<Decimal> {
    Given::Cases(
        cs.iter()
            .map(|(w, v)| Case {
                when: e(w),
                then: d(v),
            })
            .collect(),
    )
}

fn uniform(lo: &str, hi: &str) -> Given<Distribution> {
    Given::Always(Distribution::Uniform {
        lo: d(lo),
        hi: d(hi),
    })
}

fn mode(name: &str, prob: Given<Decimal>) -> FailureMode {
    FailureMode {
        name: name.into(),
        probability: prob,
        effects: Vec::new(),
        doc: String::new(),
    }
}

fn achieve(name: &str, goal: &str, success: &str, modes: Vec<FailureMode>) -> Plp {
    Plp::new(
        name,
        PlpBody::Achieve(Achieve {
            goal: asg(goal),
            success: p(success),
            failure_modes: modes,
            general_failure: None,
            runtime_success: uniform("1", "2"),
            runtime_failure: None,
            success_termination: Vec::new(),
            failure_termination: Vec::new(),
        }),
    )
}

fn maintain(name: &str, maintained: &str) -> Plp {
    Plp::new(
        name,
        PlpBody::Maintain(Maintain {
            maintained: e(maintained),
            initially: Initially::True,
            success_termination: Vec::new(),
            failure_termination: Vec::new(),
            success: p("1"),
            failure_modes: Vec::new(),
            general_failure: None,
            runtime_success: uniform("4.2", "5"),
            runtime_failure: None,
        }),
    )
}

fn observe(name: &str, output: &str) -> Plp {
    Plp::new(
        name,
        PlpBody::Observe(Observe {
            output: output.into(),
            ground_truth: None,
            failure_to_observe: p("0"),
            correct: p("1"),
            failure_termination: Vec::new(),
            runtime_success: uniform("1", "2"),
            runtime_failure: None,
        }),
    )
}

fn run(plp: &str) -> Invocation {
    Invocation::new(plp)
}

fn run_with(plp: &str, bindings: &[(&str, &str)]) -> Invocation {
    let mut inv = Invocation::new(plp);
    inv.bindings = bindings
        .iter()
        .map(|(k, v)| Binding {
            param: (*k).into(),
            value: e(v),
        })
        .collect();
    inv
}

fn launcher(name: &str, runs: Vec<Invocation>, next: Option<&str>) -> Node {
    Node::new(
        name,
        NodeKind::Launcher {
            runs,
            next: next.map(Into::into),
        },
    )
}

fn concurrent(name: &str, targets: &[&str]) -> Node {
    Node::new(
        name,
        NodeKind::Concurrent {
            targets: targets.iter().map(|t| (*t).into()).collect(),
        },
    )
}

fn conditional(name: &str, branches: &[(&str, Option<&str>)]) -> Node {
    Node::new(
        name,
        NodeKind::Conditional {
            branches: branches
                .iter()
                .map(|(c, t)| CondBranch {
                    condition: e(c),
                    target: t.map(Into::into),
                    updates: Vec::new(),
                })
                .collect(),
        },
    )
}

fn var(name: &str, ty: VarType, initial: impl Into<Value>) -> Variable {
    Variable::new(name, ty, initial)
}

fn int(lo: i64, hi: i64) -> VarType {
    VarType::Int { lo, hi }
}

/// A correct system with every PLP kind, every node kind, conditional
/// probabilities, resources, concurrent modules, parameters of each kind.
fn good() -> System {
    let mut s = System {
        name: "good".into(),
        ..System::default()
    };
    s.variables = vec![
        var("robot_location", int(0, 5), 1),
        var("holding_key", VarType::Bool, false),
        var("door_open", VarType::Bool, false),
        var(
            "battery",
            VarType::real("0", "100", "0.5").expect("real"),
            Value::Num(d("100")),
        ),
        var("observed_open", VarType::Bool, false),
        var("collision_alert", VarType::Bool, false),
        var("person_seen", VarType::Bool, false),
    ];
    s.constants = vec![
        Constant::new("at_a", 1),
        Constant::new("at_door", 3),
        Constant::new("at_target", 5),
        Constant::new("rooms", 5),
    ];
    s.resources = vec![
        Resource {
            name: "arm".into(),
            capacity: None,
            doc: String::new(),
        },
        Resource {
            name: "power".into(),
            capacity: Some(d("10")),
            doc: String::new(),
        },
    ];

    // Achieve with an input parameter, conditional success and failure modes
    // on the same conditions, termination, progress, effects.
    let mut move_to = Plp::new(
        "move_to",
        PlpBody::Achieve(Achieve {
            goal: asg("robot_location = destination"),
            success: cases(&[("robot_location != destination", "0.9"), ("true", "0.8")]),
            failure_modes: vec![FailureMode {
                name: "collision".into(),
                probability: cases(&[("robot_location != destination", "0.05"), ("true", "0.2")]),
                effects: asg("collision_alert = true"),
                doc: String::new(),
            }],
            general_failure: None,
            runtime_success: uniform("1", "2"),
            runtime_failure: Some(Given::Always(Distribution::exponential(2.0))),
            success_termination: vec![e("robot_location == destination")],
            failure_termination: vec![e("collision_alert")],
        }),
    );
    move_to.parameters = vec![
        Parameter {
            name: "destination".into(),
            ty: int(0, 5),
            kind: ParameterKind::Input,
            default: None,
            doc: String::new(),
        },
        Parameter {
            name: "speed".into(),
            ty: VarType::real("0", "2", "0.25").expect("real"),
            kind: ParameterKind::Execution,
            default: Some(Value::Num(d("1"))),
            doc: String::new(),
        },
    ];
    move_to.preconditions = vec![
        e("battery > 10"),
        e("forall (i : 0..=rooms) i != destination || i >= 0"),
    ];
    move_to.progress_measures = vec![ProgressMeasure {
        condition: e("robot_location == destination"),
        frequency: d("0.1"),
    }];
    move_to.side_effects = crate::expr::parse_effects(
        "if (battery >= 1) { battery = battery - 1 }; forall (i : 1..=2) { collision_alert = i > 5 }",
    )
    .expect("effects");

    // Maintain with a delayed start, terminations, explicit general failure.
    let mut hold_key = maintain("hold_key", "holding_key");
    if let PlpBody::Maintain(m) = &mut hold_key.body {
        m.initially = Initially::After(Given::Always(Distribution::normal(5.0, 1.0)));
        m.success_termination = vec![
            Termination::When(e("door_open")),
            Termination::After(d("30")),
        ];
        m.failure_termination = vec![Termination::When(e("!holding_key"))];
        m.success = p("0.95");
        m.general_failure = Some(p("0.05"));
        m.runtime_success = Given::Always(Distribution::gamma(2.0, 1.5));
    }
    hold_key.preconditions = vec![e("holding_key")];
    hold_key.repeat = Some(e("!door_open"));

    // Observe into an output parameter, with a ground truth.
    let mut look = observe("look_door", "result");
    look.parameters = vec![Parameter {
        name: "result".into(),
        ty: VarType::Bool,
        kind: ParameterKind::Output,
        default: None,
        doc: String::new(),
    }];
    if let PlpBody::Observe(o) = &mut look.body {
        o.ground_truth = Some(e("door_open"));
        o.failure_to_observe = p("0.1");
        o.correct = cases(&[("robot_location == at_door", "0.95"), ("true", "0.6")]);
        o.runtime_failure = Some(Given::Always(Distribution::lognormal(0.5, 0.2)));
    }

    // Detect.
    let detect = Plp::new(
        "detect_person",
        PlpBody::Detect(Detect {
            condition: e("person_seen"),
            true_positive: p("0.9"),
            false_positive_rate: Some(d("0.01")),
            detection_time: Some(Given::Always(Distribution::constant(0.5))),
            failure_termination: vec![e("battery < 1")],
        }),
    );

    // Achieve with resources, concurrent modules, concurrency conditions.
    let mut open = achieve(
        "open_door",
        "door_open = true",
        "0.999",
        vec![mode("slip", p("0.001"))],
    );
    open.resources = vec![
        ResourceRequirement {
            resource: "arm".into(),
            usage: ResourceUse::Exclusive,
        },
        ResourceRequirement {
            resource: "power".into(),
            usage: ResourceUse::Quantity(d("2")),
        },
    ];
    open.concurrent_modules = vec![
        ConcurrentModule::Parallel("hold_key".into()),
        ConcurrentModule::Mutex("detect_person".into()),
    ];
    open.concurrency_conditions = vec![e("holding_key")];

    s.plps = vec![move_to, hold_key, look, detect, open];

    let mut start = launcher(
        "start",
        vec![run_with("move_to", &[("destination", "at_door")])],
        Some("look"),
    );
    if let NodeKind::Launcher { runs, .. } = &mut start.kind {
        runs[0].wait = Some(d("0.5"));
        runs[0].updates = asg("speed = 1.5");
    }
    let look_node = launcher(
        "look",
        vec![run_with("look_door", &[("result", "observed_open")])],
        Some("decide"),
    );
    let mut decide = conditional(
        "decide",
        &[
            ("observed_open", Some("go")),
            ("!observed_open", Some("both")),
        ],
    );
    decide.updates = asg("collision_alert = false");
    let both = concurrent("both", &["keep", "open"]);
    let keep = launcher("keep", vec![run("hold_key")], Some("watch"));
    let watch = launcher("watch", vec![run("detect_person")], None);
    let open_node = launcher("open", vec![run("open_door")], Some("go"));
    let go = Node::new(
        "go",
        NodeKind::Probabilistic {
            branches: vec![
                ProbBranch {
                    probability: d("0.75"),
                    target: Some("finish".into()),
                    updates: asg("battery = 50"),
                },
                ProbBranch {
                    probability: d("0.25"),
                    target: None,
                    updates: Vec::new(),
                },
            ],
        },
    );
    let mut finish = launcher(
        "finish",
        vec![run_with("move_to", &[("destination", "at_target")])],
        None,
    );
    finish.wait = Some(d("1"));
    finish.join = Join::Any;
    s.graphs = vec![ControlGraph {
        name: "script".into(),
        doc: String::new(),
        root: "start".into(),
        nodes: vec![
            start, look_node, decide, both, keep, watch, open_node, go, finish,
        ],
    }];
    s
}

fn plp_mut<'a>(s: &'a mut System, name: &str) -> &'a mut Plp {
    s.plps
        .iter_mut()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("no PLP {name}"))
}

fn achieve_mut<'a>(s: &'a mut System, name: &str) -> &'a mut Achieve {
    match &mut plp_mut(s, name).body {
        PlpBody::Achieve(a) => a,
        _ => panic!("{name} is not an achieve PLP"),
    }
}

fn node_mut<'a>(s: &'a mut System, name: &str) -> &'a mut Node {
    s.graphs[0]
        .nodes
        .iter_mut()
        .find(|n| n.name == name)
        .unwrap_or_else(|| panic!("no node {name}"))
}

fn runs_mut<'a>(s: &'a mut System, node: &str) -> &'a mut Vec<Invocation> {
    match &mut node_mut(s, node).kind {
        NodeKind::Launcher { runs, .. } => runs,
        _ => panic!("{node} is not a launcher"),
    }
}

/// The one diagnostic of `s`, which must have `code` and a path that prints as `path`.
#[track_caller]
fn only(s: &System, code: Code, path: &str) -> Diagnostic {
    let all = validate(s);
    assert_eq!(all.len(), 1, "expected one {code} diagnostic, got:\n{all}");
    let diag = all.0[0].clone();
    assert_eq!(diag.code, code, "{diag}");
    assert_eq!(diag.path.to_string(), path, "{diag}");
    assert!(diag.help.is_some(), "no help: {diag}");
    assert!(!diag.message.is_empty());
    diag
}

#[test]
fn correct_system_has_no_diagnostics() {
    let all = validate(&good());
    assert!(all.is_empty(), "{all}");
}

// ── one test per code ────────────────────────────────────────────────────

#[test]
fn plp0002_unknown_name() {
    let mut s = good();
    plp_mut(&mut s, "move_to").preconditions[0] = e("batery > 10");
    let d = only(&s, Code::UnknownName, "plp `move_to` › preconditions[0]");
    assert_eq!(d.help.as_deref(), Some("did you mean `battery`?"));
    assert_eq!(d.column(), Some(1));
    assert!(d.message.contains("batery"));
}

#[test]
fn plp0003_type_mismatch() {
    let mut s = good();
    achieve_mut(&mut s, "open_door").goal = asg("door_open = 1");
    let d = only(&s, Code::TypeMismatch, "plp `open_door` › goal[0]");
    assert!(d.message.contains("door_open"), "{d}");
}

#[test]
fn plp0004_assign_to_constant() {
    let mut s = good();
    plp_mut(&mut s, "open_door").side_effects = vec![Effect::Assign(Assignment::new("at_door", 2))];
    let d = only(
        &s,
        Code::AssignToConstant,
        "plp `open_door` › side_effects[0]",
    );
    assert!(d.message.contains("at_door"));
}

#[test]
fn plp0005_invalid_assign_target() {
    let mut s = good();
    achieve_mut(&mut s, "move_to").goal = asg("destination = 1");
    let d = only(&s, Code::InvalidAssignTarget, "plp `move_to` › goal[0]");
    assert!(d.message.contains("destination"));
}

#[test]
fn plp0006_invalid_quantifier_domain() {
    let mut s = good();
    plp_mut(&mut s, "move_to").preconditions[1] = e("forall (i : 0..=robot_location) i >= 0");
    let d = only(
        &s,
        Code::InvalidQuantifierDomain,
        "plp `move_to` › preconditions[1]",
    );
    assert!(d.message.contains("robot_location"));
}

#[test]
fn plp0008_deadlock_in_model() {
    let mut s = good();
    if let NodeKind::Conditional { branches } = &mut node_mut(&mut s, "decide").kind {
        branches[0].condition = e("observed_open && !deadlock");
    }
    let d = only(
        &s,
        Code::DeadlockInModel,
        "graph `script` › node `decide` › branches[0] › condition",
    );
    assert!(
        d.help
            .as_deref()
            .unwrap_or("")
            .contains("only meaningful in queries")
    );
}

#[test]
fn plp0101_probability_out_of_range() {
    let mut s = good();
    achieve_mut(&mut s, "open_door").failure_modes[0].probability = p("1.2");
    let d = only(
        &s,
        Code::ProbabilityOutOfRange,
        "plp `open_door` › failure_modes[0] › probability",
    );
    assert!(d.message.contains("1.2"), "{d}");
    let mode = &achieve_mut(&mut s, "open_door").failure_modes[0].name;
    assert!(
        d.message.starts_with(&format!(
            "the failure mode `{mode}` probability 1.2 is above 1"
        )),
        "{d}"
    );
}

#[test]
fn plp0102_probability_sum() {
    let mut s = good();
    achieve_mut(&mut s, "open_door").failure_modes[0].probability = p("0.2");
    let d = only(&s, Code::ProbabilitySum, "plp `open_door` › success");
    assert!(d.message.contains("1.199"), "{d}");
    assert!(d.help.as_deref().unwrap_or("").contains("0.999"), "{d}");
    // The breakdown names each part.
    let mode = &achieve_mut(&mut s, "open_door").failure_modes[0].name;
    assert!(
        d.help
            .as_deref()
            .unwrap_or("")
            .starts_with(&format!("success 0.999 + failure mode `{mode}` 0.2")),
        "{d}"
    );
}

#[test]
fn plp0103_invalid_distribution() {
    let mut s = good();
    achieve_mut(&mut s, "open_door").runtime_success = uniform("3", "1");
    let d = only(
        &s,
        Code::InvalidDistribution,
        "plp `open_door` › runtime_success",
    );
    assert!(d.help.as_deref().unwrap_or("").contains("lo <= hi"), "{d}");
}

#[test]
fn plp0104_duplicate_name() {
    let mut s = good();
    s.variables.push(var("door_open", VarType::Bool, true));
    let d = only(&s, Code::DuplicateName, "variable `door_open`");
    assert!(d.message.contains("door_open"));
}

#[test]
fn plp0105_unknown_plp() {
    let mut s = good();
    runs_mut(&mut s, "open")[0].plp = "opn_door".into();
    let d = only(
        &s,
        Code::UnknownPlp,
        "graph `script` › node `open` › runs[0] › plp",
    );
    assert_eq!(d.help.as_deref(), Some("did you mean `open_door`?"));
}

#[test]
fn plp0106_unknown_node() {
    let mut s = good();
    if let NodeKind::Launcher { next, .. } = &mut node_mut(&mut s, "start").kind {
        *next = Some("lok".into());
    }
    let all = validate(&s);
    // `look` and what only it leads to become unreachable: warnings, not errors.
    let errors: Vec<_> = all.errors().collect();
    assert_eq!(errors.len(), 1, "{all}");
    assert_eq!(errors[0].code, Code::UnknownNode);
    assert_eq!(
        errors[0].path.to_string(),
        "graph `script` › node `start` › next"
    );
    assert_eq!(errors[0].help.as_deref(), Some("did you mean `look`?"));
}

#[test]
fn plp0107_missing_root() {
    let mut s = good();
    s.graphs[0].root = "strat".into();
    let d = only(&s, Code::MissingRoot, "graph `script` › root");
    assert_eq!(d.help.as_deref(), Some("did you mean `start`?"));
}

#[test]
fn plp0108_unreachable_node() {
    let mut s = good();
    s.graphs[0]
        .nodes
        .push(launcher("orphan", vec![run("open_door")], None));
    let d = only(&s, Code::UnreachableNode, "graph `script` › node `orphan`");
    assert_eq!(d.severity, Severity::Warning);
}

#[test]
fn plp0109_empty_node() {
    let mut s = good();
    s.graphs[0].nodes.push(conditional("nothing", &[]));
    if let NodeKind::Probabilistic { branches } = &mut node_mut(&mut s, "go").kind {
        branches[1].target = Some("nothing".into());
    }
    let d = only(&s, Code::EmptyNode, "graph `script` › node `nothing`");
    assert!(d.message.contains("nothing"));
    // A conditional node without branches fails visibly when reached: a
    // warning, as for a concurrent node without targets, which ends its
    // branch.
    assert_eq!(d.severity, Severity::Warning);
    assert!(d.message.contains("no_branch"), "{d}");
    let mut s = good();
    s.graphs[0].nodes.push(concurrent("nothing", &[]));
    if let NodeKind::Probabilistic { branches } = &mut node_mut(&mut s, "go").kind {
        branches[1].target = Some("nothing".into());
    }
    let d = only(&s, Code::EmptyNode, "graph `script` › node `nothing`");
    assert_eq!(d.severity, Severity::Warning);
    assert!(d.message.contains("ends its branch"), "{d}");
    // A probabilistic node without branches cannot choose: an error.
    let mut s = good();
    if let NodeKind::Probabilistic { branches } = &mut node_mut(&mut s, "go").kind {
        branches.clear();
    }
    let all = validate(&s);
    assert!(
        all.errors().any(|d| d.code == Code::EmptyNode),
        "expected a PLP0109 error:\n{all}"
    );
}

#[test]
fn plp0110_concurrent_start() {
    let mut s = good();
    runs_mut(&mut s, "open").push(run("hold_key"));
    let d = only(&s, Code::ConcurrentStart, "graph `script` › node `both`");
    assert_eq!(d.severity, Severity::Warning);
    assert!(d.message.contains("`hold_key`"), "{d}");
    assert!(d.message.contains("`keep` and `open`"), "{d}");
}

#[test]
fn plp0111_value_out_of_range() {
    let mut s = good();
    node_mut(&mut s, "look").updates = asg("robot_location = 9");
    let d = only(
        &s,
        Code::ValueOutOfRange,
        "graph `script` › node `look` › updates[0]",
    );
    assert!(d.message.contains('9'));
    assert_eq!(d.column(), Some(18));
}

#[test]
fn plp0112_invalid_declaration() {
    let mut s = good();
    s.variables.push(var("level", int(5, 1), 3));
    let d = only(&s, Code::InvalidDeclaration, "variable `level` › type");
    assert!(d.message.contains("level"));
}

#[test]
fn plp0113_unknown_parameter() {
    let mut s = good();
    runs_mut(&mut s, "finish")[0].bindings[0].param = "destinaton".into();
    let all = validate(&s);
    // The misspelt binding also leaves `destination` unbound.
    let codes: Vec<Code> = all.iter().map(|d| d.code).collect();
    assert_eq!(
        codes,
        [Code::UnknownParameter, Code::MissingBinding],
        "{all}"
    );
    let d = &all.0[0];
    assert_eq!(
        d.path.to_string(),
        "graph `script` › node `finish` › runs[0] › bindings[0] › param"
    );
    assert_eq!(d.help.as_deref(), Some("did you mean `destination`?"));
}

#[test]
fn plp0114_missing_binding() {
    let mut s = good();
    runs_mut(&mut s, "start")[0].bindings.clear();
    let d = only(
        &s,
        Code::MissingBinding,
        "graph `script` › node `start` › runs[0] › bindings",
    );
    assert!(d.message.contains("destination"));
}

#[test]
fn plp0115_unknown_resource() {
    let mut s = good();
    plp_mut(&mut s, "open_door").resources[0].resource = "armm".into();
    let d = only(&s, Code::UnknownResource, "plp `open_door` › resources[0]");
    assert_eq!(d.help.as_deref(), Some("did you mean `arm`?"));
}

#[test]
fn plp0116_invalid_concurrent_module() {
    let mut s = good();
    plp_mut(&mut s, "open_door")
        .concurrent_modules
        .push(ConcurrentModule::Mutex("open_door".into()));
    only(
        &s,
        Code::InvalidConcurrentModule,
        "plp `open_door` › concurrent_modules[2]",
    );
    let mut s = good();
    plp_mut(&mut s, "open_door")
        .concurrent_modules
        .push(ConcurrentModule::Mutex("hold_key".into()));
    let d = only(
        &s,
        Code::InvalidConcurrentModule,
        "plp `open_door` › concurrent_modules[2]",
    );
    assert!(d.message.contains("both in parallel and in mutex"), "{d}");
}

#[test]
fn plp0117_invalid_time() {
    let mut s = good();
    runs_mut(&mut s, "start")[0].wait = Some(d("-1"));
    only(
        &s,
        Code::InvalidTime,
        "graph `script` › node `start` › runs[0] › wait",
    );
    let mut s = good();
    plp_mut(&mut s, "move_to").progress_measures[0].frequency = Decimal::ZERO;
    only(
        &s,
        Code::InvalidTime,
        "plp `move_to` › progress_measures[0] › frequency",
    );
}

#[test]
fn plp0118_invalid_name() {
    let mut s = good();
    s.variables.push(var("in", VarType::Bool, false));
    let d = only(&s, Code::InvalidName, "variable `in`");
    assert!(d.message.contains("reserved"), "{d}");
    let mut s = good();
    s.graphs[0].nodes[8].name = "finish line".into();
    let all = validate(&s);
    // `start` → … → go → `finish` now misses: the rename breaks the reference too.
    assert!(all.iter().any(|d| d.code == Code::InvalidName
        && d.path.to_string() == "graph `script` › node `finish line`"));
}

#[test]
fn plp0119_no_control_graph() {
    let mut s = good();
    s.graphs.clear();
    let d = only(&s, Code::NoControlGraph, "system");
    assert_eq!(d.severity, Severity::Warning);
}

#[test]
fn plp0120_invalid_observation() {
    let mut s = good();
    if let PlpBody::Observe(o) = &mut plp_mut(&mut s, "look_door").body {
        o.output = "reslt".into();
    }
    let d = only(&s, Code::InvalidObservation, "plp `look_door` › output");
    assert_eq!(d.help.as_deref(), Some("did you mean `result`?"));
    // An output binding must name a variable.
    let mut s = good();
    runs_mut(&mut s, "look")[0].bindings[0].value = e("at_door");
    only(
        &s,
        Code::InvalidObservation,
        "graph `script` › node `look` › runs[0] › bindings[0] › value",
    );
}

#[test]
fn plp0121_invalid_resource_use() {
    let mut s = good();
    plp_mut(&mut s, "open_door").resources[1].usage = ResourceUse::Quantity(d("20"));
    let d = only(
        &s,
        Code::InvalidResourceUse,
        "plp `open_door` › resources[1] › usage",
    );
    assert!(d.message.contains("capacity 10"), "{d}");
}

// ── collection and cascades ───────────────────────────────────────────────

#[test]
fn independent_errors_are_all_reported() {
    let mut s = good();
    plp_mut(&mut s, "move_to").preconditions[0] = e("batery > 10");
    achieve_mut(&mut s, "open_door").runtime_success = uniform("3", "1");
    s.variables.push(var("level", int(5, 1), 3));
    runs_mut(&mut s, "start")[0].wait = Some(d("-1"));
    s.graphs[0].nodes.push(conditional("nothing", &[]));
    plp_mut(&mut s, "open_door").resources[0].resource = "armm".into();
    let all = validate(&s);
    let mut codes: Vec<Code> = all.iter().map(|d| d.code).collect();
    codes.sort();
    assert_eq!(
        codes,
        [
            Code::UnknownName,
            Code::InvalidDistribution,
            Code::UnreachableNode,
            Code::EmptyNode,
            Code::InvalidDeclaration,
            Code::UnknownResource,
            Code::InvalidTime,
        ],
        "{all}"
    );
}

#[test]
fn no_cascades() {
    // One unknown PLP, invoked three times with bindings and updates: one error.
    let mut s = good();
    for node in ["start", "finish", "open"] {
        let runs = runs_mut(&mut s, node);
        runs[0].plp = "teleport".into();
        runs[0].updates = asg("where = 3");
    }
    let all = validate(&s);
    assert_eq!(all.len(), 1, "{all}");
    assert_eq!(all.0[0].code, Code::UnknownPlp);
    assert!(all.0[0].message.contains("2 other places"), "{all}");

    // An ill-declared variable: its initial value and assignments are not reported.
    let mut s = good();
    s.variables.push(var("level", int(5, 1), 9));
    node_mut(&mut s, "look").updates = asg("level = 7");
    let all = validate(&s);
    assert_eq!(all.len(), 1, "{all}");
    assert_eq!(all.0[0].code, Code::InvalidDeclaration);

    // A probability out of range: no sum error on top.
    let mut s = good();
    achieve_mut(&mut s, "open_door").success = p("1.5");
    let all = validate(&s);
    assert_eq!(all.len(), 1, "{all}");
    assert_eq!(all.0[0].code, Code::ProbabilityOutOfRange);

    // A missing root: no unreachable-node warnings.
    let mut s = good();
    s.graphs[0].root = String::new();
    let all = validate(&s);
    assert_eq!(all.len(), 1, "{all}");
    assert_eq!(all.0[0].code, Code::MissingRoot);

    // A duplicate node: the duplicate is not also unreachable.
    let mut s = good();
    s.graphs[0]
        .nodes
        .push(launcher("watch", vec![run("detect_person")], None));
    let all = validate(&s);
    assert_eq!(all.len(), 1, "{all}");
    assert_eq!(all.0[0].code, Code::DuplicateName);
}

// ── probability rules ─────────────────────────────────────────────────────

fn sums(s: &System) -> Vec<(Severity, String)> {
    validate(s)
        .into_iter()
        .filter(|d| d.code == Code::ProbabilitySum)
        .map(|d| (d.severity, d.path.to_string()))
        .collect()
}

#[test]
fn conditional_sums_are_checked_per_case() {
    // Same conditions: the second case sums to 1.1.
    let mut s = good();
    achieve_mut(&mut s, "move_to").failure_modes[0].probability =
        cases(&[("robot_location != destination", "0.05"), ("true", "0.3")]);
    assert_eq!(
        sums(&s),
        [(Severity::Error, "plp `move_to` › success[1]".to_string())]
    );
    // An unconditional failure mode is combined with every success case.
    let mut s = good();
    achieve_mut(&mut s, "move_to").failure_modes[0].probability = p("0.15");
    assert_eq!(
        sums(&s),
        [(Severity::Error, "plp `move_to` › success[0]".to_string())]
    );
    // Different conditions: a warning when the largest combination exceeds 1 …
    let mut s = good();
    achieve_mut(&mut s, "move_to").failure_modes[0].probability =
        cases(&[("collision_alert", "0.15"), ("true", "0.05")]);
    assert_eq!(
        sums(&s),
        [(Severity::Warning, "plp `move_to` › success".to_string())]
    );
    // … and an error when even the smallest does.
    let mut s = good();
    achieve_mut(&mut s, "move_to").failure_modes[0].probability =
        cases(&[("collision_alert", "0.3"), ("true", "0.25")]);
    assert_eq!(
        sums(&s),
        [(Severity::Error, "plp `move_to` › success".to_string())]
    );
}

#[test]
fn explicit_general_failure_must_complete_to_one() {
    let mut s = good();
    if let PlpBody::Maintain(m) = &mut plp_mut(&mut s, "hold_key").body {
        m.general_failure = Some(p("0.04"));
    }
    let all = validate(&s);
    let d = all
        .iter()
        .find(|d| d.code == Code::ProbabilitySum)
        .expect("sum");
    assert!(d.message.contains("0.99, not 1"), "{d}");
    // Within 1e-9 is fine (inputs that went through f64).
    let mut s = good();
    if let PlpBody::Maintain(m) = &mut plp_mut(&mut s, "hold_key").body {
        m.general_failure = Some(p("0.0499999999999"));
    }
    assert!(sums(&s).is_empty());
    // Without it the remainder is the general failure: no diagnostic.
    let mut s = good();
    achieve_mut(&mut s, "open_door").success = p("0.5");
    assert!(validate(&s).is_empty());
}

#[test]
fn branch_probabilities_sum_to_one() {
    let mut s = good();
    if let NodeKind::Probabilistic { branches } = &mut node_mut(&mut s, "go").kind {
        branches[1].probability = d("0.15");
    }
    let diag = only(
        &s,
        Code::ProbabilitySum,
        "graph `script` › node `go` › branches",
    );
    assert!(
        diag.help
            .as_deref()
            .unwrap_or("")
            .contains("0.75 + 0.15 = 0.9"),
        "{diag}"
    );
    let mut s = good();
    if let NodeKind::Probabilistic { branches } = &mut node_mut(&mut s, "go").kind {
        branches[1].probability = d("-0.25");
    }
    only(
        &s,
        Code::ProbabilityOutOfRange,
        "graph `script` › node `go` › branches[1] › probability",
    );
}

#[test]
fn distribution_rules() {
    let bad = [
        (Distribution::uniform(-1.0, 2.0), "0 <= lo"),
        (Distribution::exponential(0.0), "rate > 0"),
        (Distribution::normal(5.0, 0.0), "sd > 0"),
        (Distribution::normal(-1.0, 0.1), "mean >= 0"),
        (Distribution::gamma(0.0, 1.0), "shape > 0"),
        (Distribution::gamma(1.0, -1.0), "scale > 0"),
        (Distribution::lognormal(0.0, 0.0), "sigma > 0"),
        (Distribution::constant(-2.0), "c >= 0"),
        (Distribution::exponential(f64::NAN), "rate > 0"),
    ];
    for (dist, constraint) in bad {
        let mut s = good();
        achieve_mut(&mut s, "open_door").runtime_failure = Some(Given::Always(dist.clone()));
        let d = only(
            &s,
            Code::InvalidDistribution,
            "plp `open_door` › runtime_failure",
        );
        assert!(d.is_error());
        assert!(
            d.help.as_deref().unwrap_or("").contains(constraint),
            "{dist}: {d}"
        );
    }
    let mut s = good();
    achieve_mut(&mut s, "open_door").runtime_failure =
        Some(Given::Always(Distribution::normal(2.0, 1.0)));
    let d = only(
        &s,
        Code::InvalidDistribution,
        "plp `open_door` › runtime_failure",
    );
    assert_eq!(d.severity, Severity::Warning);
}

#[test]
fn parameter_scopes() {
    // A graph guard does not see PLP parameters.
    let mut s = good();
    if let NodeKind::Conditional { branches } = &mut node_mut(&mut s, "decide").kind {
        branches[0].condition = e("result");
    }
    only(
        &s,
        Code::UnknownName,
        "graph `script` › node `decide` › branches[0] › condition",
    );
    // A parameter may not reuse a variable's name.
    let mut s = good();
    plp_mut(&mut s, "move_to").parameters[1].name = "battery".into();
    let all = validate(&s);
    assert!(
        all.iter().any(|d| d.code == Code::DuplicateName
            && d.path.to_string() == "plp `move_to` › parameters[1]"),
        "{all}"
    );
    // A binding's value must fit the parameter's type.
    let mut s = good();
    runs_mut(&mut s, "start")[0].bindings[0].value = e("7");
    only(
        &s,
        Code::ValueOutOfRange,
        "graph `script` › node `start` › runs[0] › bindings[0] › value",
    );
    // An output bound to a variable of another type.
    let mut s = good();
    runs_mut(&mut s, "look")[0].bindings[0].value = e("robot_location");
    only(
        &s,
        Code::TypeMismatch,
        "graph `script` › node `look` › runs[0] › bindings[0] › value",
    );
    // The ground truth must have the output's type.
    let mut s = good();
    if let PlpBody::Observe(o) = &mut plp_mut(&mut s, "look_door").body {
        o.ground_truth = Some(e("robot_location"));
    }
    only(&s, Code::TypeMismatch, "plp `look_door` › ground_truth");
}

// ── concurrent starts on the benchmark shapes ─────────────────────────────

fn tree_system(height: u32) -> System {
    let mut s = System {
        name: "tree".into(),
        ..System::default()
    };
    s.variables = vec![
        var("direction", int(0, 1), 0),
        var("collision_alert", VarType::Bool, false),
    ];
    let mut nodes = Vec::new();
    let mut counter = 0u32;
    let mut next = || {
        counter += 1;
        counter
    };
    // Internal probability nodes, level by level; the last level's children are leaves.
    let internal = (1u32 << height) - 1;
    for i in 0..internal {
        let child = |c: u32| {
            if c < internal {
                format!("node_probability_{c:08}")
            } else {
                format!("node_concurrent_{c:08}")
            }
        };
        nodes.push(Node::new(
            format!("node_probability_{i:08}"),
            NodeKind::Probabilistic {
                branches: vec![
                    ProbBranch {
                        probability: d("0.5"),
                        target: Some(child(2 * i + 1)),
                        updates: Vec::new(),
                    },
                    ProbBranch {
                        probability: d("0.5"),
                        target: Some(child(2 * i + 2)),
                        updates: Vec::new(),
                    },
                ],
            },
        ));
    }
    for leaf in internal..(2 * internal + 1) {
        let k = 100 * (leaf + 1) + next();
        let m = format!("maintain_{}", k + 1);
        let o = format!("observe_{}", k + 3);
        let goal = format!("observe_goal_{}", k + 3);
        let at = format!("achieve_true_{}", k + 7);
        let af = format!("achieve_false_{}", k + 8);
        let seq_m = format!("node_sequential_maintain_{k}");
        let seq_o = format!("node_sequential_observe_{}", k + 2);
        let cond = format!("node_condition_{}", k + 4);
        let seq_t = format!("node_sequential_achieve_true_{}", k + 5);
        let seq_f = format!("node_sequential_achieve_false_{}", k + 6);
        for v in [
            format!("maintaining_{}", k + 1),
            format!("maintain_termination_success_{}", k + 1),
            format!("maintain_termination_failure_{}", k + 1),
            goal.clone(),
        ] {
            s.variables.push(var(&v, VarType::Bool, false));
        }
        let mut mp = maintain(&m, &format!("maintaining_{} || true", k + 1));
        if let PlpBody::Maintain(b) = &mut mp.body {
            b.success_termination = vec![Termination::When(e(&format!(
                "maintain_termination_success_{}",
                k + 1
            )))];
            b.failure_termination = vec![Termination::When(e(&format!(
                "maintain_termination_failure_{}",
                k + 1
            )))];
        }
        let mut t = achieve(
            &at,
            "direction = 0",
            "0.9",
            vec![mode("collision", p("0.1"))],
        );
        t.concurrent_modules = vec![ConcurrentModule::Parallel(m.clone())];
        let mut f = achieve(
            &af,
            "direction = 1",
            "0.999",
            vec![mode("collision", p("0.001"))],
        );
        f.concurrent_modules = vec![ConcurrentModule::Parallel(m.clone())];
        s.plps.extend([mp, observe(&o, &goal), t, f]);
        nodes.push(concurrent(
            &format!("node_concurrent_{leaf:08}"),
            &[&seq_m, &seq_o],
        ));
        nodes.push(launcher(&seq_m, vec![run(&m)], None));
        nodes.push(launcher(&seq_o, vec![run(&o)], Some(&cond)));
        nodes.push(conditional(
            &cond,
            &[(&goal, Some(&seq_t)), (&format!("!{goal}"), Some(&seq_f))],
        ));
        nodes.push(launcher(&seq_t, vec![run(&at)], None));
        nodes.push(launcher(&seq_f, vec![run(&af)], None));
    }
    s.graphs = vec![ControlGraph {
        name: "tree".into(),
        doc: String::new(),
        root: "node_probability_00000000".into(),
        nodes,
    }];
    s
}

#[test]
fn tree_family_is_clean() {
    let s = tree_system(3);
    assert_eq!(s.plps.len(), 4 * 8);
    let all = validate(&s);
    assert!(all.is_empty(), "{all}");
}

fn door_and_key() -> System {
    let mut s = System {
        name: "door_and_key".into(),
        ..System::default()
    };
    s.variables = vec![
        var("robot_location", int(0, 5), 1),
        var("key_location", int(0, 5), 2),
        var("holding_key", VarType::Bool, false),
        var("key_dropped", VarType::Bool, false),
        var("key_can_drop", VarType::Bool, false),
        var("door_was_opened", VarType::Bool, false),
        var("door_was_unlocked", VarType::Bool, false),
        var("door_is_open", VarType::Bool, false),
        var("door_is_locked", VarType::Bool, false),
    ];
    s.constants = [
        "at_unknown",
        "at_a",
        "at_a_key",
        "at_a_doorway",
        "at_b_doorway",
        "at_b_target",
    ]
    .iter()
    .enumerate()
    .map(|(i, n)| Constant::new(*n, i64::try_from(i).expect("small")))
    .collect();
    let at_doorway = "robot_location == at_a_doorway || robot_location == at_b_doorway";
    let mut move_to = achieve(
        "achieve_move_to",
        "robot_location = destination",
        "1",
        vec![],
    );
    move_to.parameters = vec![Parameter {
        name: "destination".into(),
        ty: int(0, 5),
        kind: ParameterKind::Input,
        default: None,
        doc: String::new(),
    }];
    let mut take = achieve(
        "achieve_key_take",
        "holding_key = true; key_location = at_unknown",
        "1",
        vec![],
    );
    take.preconditions = vec![e("key_location == robot_location")];
    let mut hold = maintain("maintain_key_hold", "holding_key");
    if let PlpBody::Maintain(m) = &mut hold.body {
        m.success_termination = vec![Termination::When(e("key_can_drop"))];
        m.failure_termination = vec![Termination::When(e("key_dropped"))];
        m.runtime_success = uniform("25.01", "25.01");
    }
    hold.preconditions = vec![e("holding_key")];
    let is_open = observe("observe_is_door_open", "door_is_open");
    let mut is_locked = observe("observe_is_door_locked", "door_is_locked");
    is_locked.preconditions = vec![e(at_doorway)];
    let mut unlock = achieve(
        "achieve_door_unlock",
        "door_was_unlocked = true",
        "1",
        vec![],
    );
    unlock.preconditions = vec![e(at_doorway)];
    unlock.concurrency_conditions = vec![e("holding_key")];
    unlock.concurrent_modules = vec![ConcurrentModule::Parallel("maintain_key_hold".into())];
    let mut open = achieve("achieve_door_open", "door_was_opened = true", "1", vec![]);
    open.preconditions = vec![e(&format!(
        "({at_doorway}) && (door_was_unlocked || !door_is_locked)"
    ))];
    s.plps = vec![move_to, take, hold, is_open, is_locked, unlock, open];
    let mv = |dest: &str| run_with("achieve_move_to", &[("destination", dest)]);
    s.graphs = vec![ControlGraph {
        name: "door_script".into(),
        doc: String::new(),
        root: "node_sequential_start".into(),
        nodes: vec![
            launcher(
                "node_sequential_start",
                vec![mv("at_a_key"), run("achieve_key_take")],
                Some("node_concurrent_hold_and_move"),
            ),
            concurrent(
                "node_concurrent_hold_and_move",
                &[
                    "node_sequential_key_holding",
                    "node_sequential_move_to_door",
                ],
            ),
            launcher(
                "node_sequential_key_holding",
                vec![run("maintain_key_hold")],
                None,
            ),
            launcher(
                "node_sequential_move_to_door",
                vec![mv("at_a_doorway"), run("observe_is_door_open")],
                Some("node_condition_decide_after_is_open"),
            ),
            conditional(
                "node_condition_decide_after_is_open",
                &[
                    ("door_is_open", Some("node_sequential_move_to_target")),
                    ("!door_is_open", Some("node_sequential_is_door_locked")),
                ],
            ),
            launcher(
                "node_sequential_is_door_locked",
                vec![run("observe_is_door_locked")],
                Some("node_condition_decide_after_is_locked"),
            ),
            conditional(
                "node_condition_decide_after_is_locked",
                &[
                    ("door_is_locked", Some("node_sequential_door_unlock")),
                    ("!door_is_locked", Some("node_sequential_door_open")),
                ],
            ),
            launcher(
                "node_sequential_door_unlock",
                vec![run("achieve_door_unlock")],
                Some("node_sequential_door_open"),
            ),
            launcher(
                "node_sequential_door_open",
                vec![run("achieve_door_open")],
                Some("node_sequential_move_to_target"),
            ),
            launcher(
                "node_sequential_move_to_target",
                vec![mv("at_b_doorway"), mv("at_b_target")],
                None,
            ),
        ],
    }];
    s
}

#[test]
fn door_and_key_is_clean() {
    let all = validate(&door_and_key());
    assert!(all.is_empty(), "{all}");
}

#[test]
fn concurrent_branches_joined_with_all_share_nothing() {
    // Both branches lead to `after` (Join::All), which runs `achieve_move_to`:
    // it runs once, after both, so there is no concurrent start …
    let mut s = door_and_key();
    let g = &mut s.graphs[0];
    for n in &mut g.nodes {
        if n.name == "node_sequential_key_holding" {
            n.kind = NodeKind::Launcher {
                runs: vec![run("maintain_key_hold")],
                next: Some("node_sequential_move_to_target".into()),
            };
        }
        if n.name == "node_sequential_move_to_target" {
            n.join = Join::All;
        }
    }
    assert!(!validate(&s).contains(Code::ConcurrentStart));
    // … but with Join::Any it may run twice, concurrently.
    for n in &mut s.graphs[0].nodes {
        if n.name == "node_sequential_move_to_target" {
            n.join = Join::Any;
        }
    }
    let all = validate(&s);
    assert!(
        all.iter()
            .any(|d| d.code == Code::ConcurrentStart && d.message.contains("achieve_move_to")),
        "{all}"
    );
}

// ── scale ─────────────────────────────────────────────────────────────────

#[test]
fn large_sequence_system_validates() {
    let n = 50_000;
    let mut s = System {
        name: "sequence".into(),
        ..System::default()
    };
    s.variables = vec![
        var("moved", VarType::Bool, false),
        var("collision_alert", VarType::Bool, false),
    ];
    let mut runs = Vec::with_capacity(n);
    for i in 1..=n {
        let name = format!("move_forward_{i:05}");
        let mut collision = mode("collision", p("0.001"));
        collision.effects = asg("collision_alert = true");
        let mut plp = achieve(&name, "moved = true", "0.999", vec![collision]);
        if let PlpBody::Achieve(a) = &mut plp.body {
            a.runtime_failure = Some(uniform("0", "1"));
        }
        s.plps.push(plp);
        runs.push(run(&name));
    }
    s.graphs = vec![ControlGraph {
        name: "sequence".into(),
        doc: String::new(),
        root: "node_sequential_00001".into(),
        nodes: vec![launcher("node_sequential_00001", runs, None)],
    }];
    let all: Diagnostics = validate(&s);
    assert!(all.is_empty(), "{all}");
    // One unknown PLP among them: one error, with a suggestion, still linear.
    if let NodeKind::Launcher { runs, .. } = &mut s.graphs[0].nodes[0].kind {
        runs[n / 2].plp = "move_forwrd_25001".into();
    }
    let all = validate(&s);
    assert_eq!(all.len(), 1, "{all}");
    assert_eq!(
        all.0[0].help.as_deref(),
        Some("did you mean `move_forward_25001`?")
    );
}

/// PLPs are checked in parallel: what each finds is merged in PLP order,
/// and unknown PLP names keep the order and the places of their first use.
#[test]
fn per_plp_findings_keep_plp_order() {
    let mut s = good();
    let template = s.plps[0].clone();
    for i in 0..60 {
        let mut p = template.clone();
        p.name = format!("copy_{i:02}");
        // Every third copy names a missing module; every fifth another one.
        if i % 3 == 0 {
            p.concurrent_modules = vec![ConcurrentModule::Parallel("ghost_a".into())];
        }
        if i % 5 == 0 {
            p.concurrent_modules
                .push(ConcurrentModule::Mutex("ghost_b".into()));
        }
        p.preconditions = vec![Expr::var(format!("nowhere_{i:02}"))];
        s.plps.push(p);
    }
    let all = validate(&s);
    let unknown_names: Vec<String> = all
        .0
        .iter()
        .filter(|d| d.code == Code::UnknownName && d.message.contains("nowhere_"))
        .map(|d| d.path.to_string())
        .collect();
    let expected: Vec<String> = (0..60)
        .map(|i| crate::diagnostic::ModelPath::plp(format!("copy_{i:02}")).to_string())
        .collect();
    assert_eq!(unknown_names.len(), 60, "{all}");
    for (got, want) in unknown_names.iter().zip(&expected) {
        assert!(got.starts_with(want.as_str()), "{got} is not in {want}");
    }
    let unknown_plps: Vec<&Diagnostic> = all
        .0
        .iter()
        .filter(|d| d.code == Code::UnknownPlp)
        .collect();
    assert_eq!(unknown_plps.len(), 2, "{all}");
    assert!(
        unknown_plps[0].message.contains("`ghost_a`")
            && unknown_plps[0].message.contains("19 other places"),
        "{all}"
    );
    assert!(
        unknown_plps[0].path.to_string().starts_with(&expected[0]),
        "{all}"
    );
    assert!(
        unknown_plps[1].message.contains("`ghost_b`")
            && unknown_plps[1].message.contains("11 other places"),
        "{all}"
    );
    assert_eq!(all.to_string(), validate(&s).to_string());
}

/// Declarations, PLPs, graphs and the concurrency analysis are checked in
/// parallel; their findings come in that order, and the same on one thread
/// as on four. An unknown PLP named by both a PLP and the graph is reported
/// once, at the PLP's use first.
#[test]
fn findings_come_in_rule_order_whatever_the_threads() {
    let mut s = good();
    s.variables.push(s.variables[0].clone()); // a duplicate declaration
    s.plps[0].concurrent_modules = vec![ConcurrentModule::Parallel("ghost".into())];
    runs_mut(&mut s, "open").push(run("ghost")); // the graph names it too
    runs_mut(&mut s, "open").push(run("hold_key")); // a concurrent start
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| validate(&s))
    };
    let one = on(1);
    assert_eq!(one.to_string(), on(4).to_string());
    let codes: Vec<Code> = one.iter().map(|d| d.code).collect();
    let at = |c: Code| codes.iter().position(|x| *x == c).unwrap_or(usize::MAX);
    assert!(
        codes.contains(&Code::DuplicateName) && codes.contains(&Code::ConcurrentStart),
        "{one}"
    );
    assert!(at(Code::DuplicateName) < at(Code::ConcurrentStart), "{one}");
    let ghost: Vec<&Diagnostic> = one.iter().filter(|d| d.code == Code::UnknownPlp).collect();
    assert_eq!(ghost.len(), 1, "{one}");
    assert!(ghost[0].message.contains("1 other place"), "{one}");
    assert!(ghost[0].path.to_string().starts_with("plp `"), "{one}");
    assert_eq!(codes.last(), Some(&Code::UnknownPlp), "{one}");
}
