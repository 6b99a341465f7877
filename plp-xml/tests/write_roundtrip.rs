//! PLP documents written by `plp_xml::write` read back, with this crate's
//! reader, to the PLPs they were written from.
//!
//! "The same PLP" means equal after the reader's own conventions, which
//! [`as_read`] applies to the original (the format imposes them; the module
//! docs of `plp_xml::write` list them):
//!
//! - the reader names a parameter `p` of PLP `x` by its system variable
//!   `_x_p` in every expression and assignment, and keeps the parameters
//!   themselves out of the PLP (in `PlpDecls::parameters`, checked apart);
//! - failure modes are named by position, `failure_<j>`;
//! - the PLP's doc is written as an XML comment, which is not read;
//! - the format has no literal condition, so `true` (the fallback case of a
//!   conditional value) is written `TRUE = TRUE` and reads back as
//!   `true == true` (`false` as `false == true`), and a boolean parameter
//!   used as a condition is written `p = TRUE` (a predicate would name a
//!   global);
//! - `constant(v)` is written as a uniform distribution from `v` to `v`.
//!
//! What the format cannot hold at all is a coded error
//! (`Code::EmitFailed`), checked for each case below.

use std::path::{Path, PathBuf};

use plp_core::prelude::*;
use plp_xml::write::{plp_document, write_plp_dir};

// ── the reader's conventions, applied to the original ──────────────────────

/// The condition `e` as the writer writes it: `true`/`false` and boolean
/// parameters as comparisons with `true`, below the logical operators.
fn cond(e: &Expr, params: &[String]) -> Expr {
    match e {
        Expr::Bool(_) => e.clone().eq(Expr::Bool(true)),
        Expr::Var(n) if params.contains(n) => e.clone().eq(Expr::Bool(true)),
        Expr::Unary {
            op: plp_core::expr::UnOp::Not,
            expr,
        } => cond(expr, params).not(),
        Expr::Binary {
            op: op @ (plp_core::expr::BinOp::And | plp_core::expr::BinOp::Or),
            lhs,
            rhs,
        } => Expr::binary(*op, cond(lhs, params), cond(rhs, params)),
        Expr::Quant {
            kind,
            var,
            lo,
            hi,
            body,
        } => Expr::Quant {
            kind: *kind,
            var: var.clone(),
            lo: lo.clone(),
            hi: hi.clone(),
            body: Box::new(cond(body, params)),
        },
        other => other.clone(),
    }
}

struct Norm {
    plp: String,
    params: Vec<String>,
}

impl Norm {
    fn mangle(&self, n: &str) -> String {
        if self.params.iter().any(|p| p == n) {
            format!("_{}_{n}", self.plp)
        } else {
            n.to_string()
        }
    }

    fn value(&self, e: &Expr) -> Expr {
        e.substitute(&|n| {
            self.params
                .iter()
                .any(|p| p == n)
                .then(|| Expr::var(self.mangle(n)))
        })
    }

    fn cond(&self, e: &Expr) -> Expr {
        self.value(&cond(e, &self.params))
    }

    fn conds(&self, es: &[Expr]) -> Vec<Expr> {
        es.iter().map(|e| self.cond(e)).collect()
    }

    fn given<T: Clone>(&self, g: &Given<T>, then: impl Fn(&T) -> T) -> Given<T> {
        match g {
            Given::Always(v) => Given::Always(then(v)),
            Given::Cases(cs) => Given::Cases(
                cs.iter()
                    .map(|c| Case {
                        when: self.cond(&c.when),
                        then: then(&c.then),
                    })
                    .collect(),
            ),
        }
    }

    fn prob(&self, g: &Given<Decimal>) -> Given<Decimal> {
        self.given(g, |p| *p)
    }

    fn dist(&self, g: &Given<Distribution>) -> Given<Distribution> {
        self.given(g, |d| match *d {
            Distribution::Constant { value } => Distribution::Uniform {
                lo: value,
                hi: value,
            },
            ref other => other.clone(),
        })
    }

    fn assignment(&self, a: &Assignment) -> Assignment {
        Assignment::new(self.mangle(&a.target), self.value(&a.value))
    }

    fn effect(&self, fx: &Effect) -> Effect {
        match fx {
            Effect::Assign(a) => Effect::Assign(self.assignment(a)),
            Effect::When { condition, effects } => Effect::When {
                condition: self.cond(condition),
                effects: effects.iter().map(|f| self.effect(f)).collect(),
            },
            Effect::Forall {
                var,
                lo,
                hi,
                effects,
            } => Effect::Forall {
                var: var.clone(),
                lo: lo.clone(),
                hi: hi.clone(),
                effects: effects.iter().map(|f| self.effect(f)).collect(),
            },
        }
    }

    fn modes(&self, ms: &[FailureMode]) -> Vec<FailureMode> {
        ms.iter()
            .enumerate()
            .map(|(j, m)| FailureMode {
                name: format!("failure_{j}"),
                probability: self.prob(&m.probability),
                effects: m.effects.iter().map(|a| self.assignment(a)).collect(),
                doc: m.doc.clone(),
            })
            .collect()
    }

    fn terminations(&self, ts: &[Termination]) -> Vec<Termination> {
        ts.iter()
            .map(|t| match t {
                Termination::When(e) => Termination::When(self.cond(e)),
                Termination::After(d) => Termination::After(*d),
            })
            .collect()
    }
}

/// The PLP the reader gives for the document of `p` (see the file's docs).
fn as_read(p: &Plp) -> Plp {
    let n = Norm {
        plp: p.name.clone(),
        params: p.parameters.iter().map(|q| q.name.clone()).collect(),
    };
    let body = match &p.body {
        PlpBody::Achieve(a) => PlpBody::Achieve(Achieve {
            goal: a.goal.iter().map(|x| n.assignment(x)).collect(),
            success: n.prob(&a.success),
            failure_modes: n.modes(&a.failure_modes),
            general_failure: a.general_failure.as_ref().map(|g| n.prob(g)),
            runtime_success: n.dist(&a.runtime_success),
            runtime_failure: a.runtime_failure.as_ref().map(|g| n.dist(g)),
            success_termination: n.conds(&a.success_termination),
            failure_termination: n.conds(&a.failure_termination),
        }),
        PlpBody::Maintain(m) => PlpBody::Maintain(Maintain {
            maintained: n.cond(&m.maintained),
            initially: match &m.initially {
                Initially::True => Initially::True,
                Initially::After(g) => Initially::After(n.dist(g)),
            },
            success_termination: n.terminations(&m.success_termination),
            failure_termination: n.terminations(&m.failure_termination),
            success: n.prob(&m.success),
            failure_modes: n.modes(&m.failure_modes),
            general_failure: m.general_failure.as_ref().map(|g| n.prob(g)),
            runtime_success: n.dist(&m.runtime_success),
            runtime_failure: m.runtime_failure.as_ref().map(|g| n.dist(g)),
        }),
        PlpBody::Observe(o) => PlpBody::Observe(Observe {
            output: n.mangle(&o.output),
            ground_truth: o.ground_truth.as_ref().map(|g| n.cond(g)),
            failure_to_observe: n.prob(&o.failure_to_observe),
            correct: n.prob(&o.correct),
            failure_termination: n.conds(&o.failure_termination),
            runtime_success: n.dist(&o.runtime_success),
            runtime_failure: o.runtime_failure.as_ref().map(|g| n.dist(g)),
        }),
        PlpBody::Detect(d) => PlpBody::Detect(Detect {
            condition: n.cond(&d.condition),
            true_positive: n.prob(&d.true_positive),
            false_positive_rate: d.false_positive_rate,
            detection_time: d.detection_time.as_ref().map(|g| n.dist(g)),
            failure_termination: n.conds(&d.failure_termination),
        }),
    };
    Plp {
        name: p.name.clone(),
        doc: String::new(),
        parameters: Vec::new(),
        resources: p.resources.clone(),
        preconditions: n.conds(&p.preconditions),
        concurrency_conditions: n.conds(&p.concurrency_conditions),
        concurrent_modules: p.concurrent_modules.clone(),
        complete_mutex: p.complete_mutex,
        side_effects: p.side_effects.iter().map(|f| n.effect(f)).collect(),
        progress_measures: p
            .progress_measures
            .iter()
            .map(|m| ProgressMeasure {
                condition: n.cond(&m.condition),
                frequency: m.frequency,
            })
            .collect(),
        repeat: p.repeat.clone(),
        body,
    }
}

// ── helpers ────────────────────────────────────────────────────────────────

/// Writes `p`, reads the document back and checks it gives [`as_read`]`(p)`,
/// with the parameters declared in their lists and no warning (the elements
/// are in schema order); gives the document.
fn round_trip(p: &Plp, system: Option<&System>) -> String {
    let xml = match plp_document(p, system) {
        Ok(x) => x,
        Err(e) => panic!("`{}` is not written: {e}", p.name),
    };
    let file = format!("{}.xml", p.name);
    let read = match plp_xml::read_plp_strs(&[(&xml, &file)]) {
        Ok(r) => r,
        Err(e) => panic!("the document of `{}` does not read:\n{e}\n{xml}", p.name),
    };
    assert_eq!(read.plps.len(), 1);
    assert_eq!(read.plps[0], as_read(p), "{xml}");
    let decls = &read.decls[0];
    assert!(
        decls.warnings.is_empty(),
        "warnings reading `{}`:\n{}\n{xml}",
        p.name,
        decls.warnings
    );
    for q in &p.parameters {
        let d = decls
            .parameters
            .iter()
            .find(|d| d.local == q.name)
            .unwrap_or_else(|| panic!("parameter `{}` of `{}` is declared", q.name, p.name));
        assert_eq!(d.kind, q.kind);
        assert_eq!(d.variable, format!("_{}_{}", p.name, q.name));
        assert!(d.decl.is_some(), "parameter `{}` is typed", q.name);
    }
    xml
}

/// The error `p`'s document gives: `EmitFailed` at `path`.
fn fails_at(p: &Plp, path: &str) -> Diagnostic {
    match plp_document(p, None) {
        Ok(xml) => panic!(
            "`{}` was written, but the format cannot hold it:\n{xml}",
            p.name
        ),
        Err(e) => {
            assert_eq!(e.code, Code::EmitFailed, "{e}");
            assert_eq!(e.path.to_string(), path, "{e}");
            assert!(e.help.is_some(), "{e}");
            e
        }
    }
}

/// Checks every PLP of a built-in system: those in `cannot` (name, field
/// path) fail with `EmitFailed` at that field, the others round-trip, with
/// and without the system's declarations.
fn system_round_trips(system: &System, cannot: &[(&str, &str)]) {
    let mut failed = Vec::new();
    for p in &system.plps {
        match plp_document(p, Some(system)) {
            Err(e) => {
                assert_eq!(e.code, Code::EmitFailed, "{e}");
                failed.push((p.name.clone(), e.path.to_string()));
            }
            Ok(_) => {
                round_trip(p, Some(system));
                round_trip(p, None);
            }
        }
    }
    let expected: Vec<(String, String)> = cannot
        .iter()
        .map(|(n, f)| ((*n).to_string(), format!("plp `{n}` › {f}")))
        .collect();
    assert_eq!(failed, expected);
}

// ── the built-in systems ───────────────────────────────────────────────────

#[test]
fn the_door_system_round_trips() -> Result<(), Diagnostics> {
    let system = plp_core::reference::door_crossing()?;
    // `is_door_open` writes the system variable `door_seen_open`; the format
    // writes an observation to a parameter of the PLP.
    system_round_trips(&system, &[("is_door_open", "output")]);
    let xml = round_trip(&system.plps[2], Some(&system));
    assert!(xml.contains("<!-- Pushes the door open. -->"), "{xml}");
    assert!(
        xml.contains("<!-- failure mode `stuck` (read back as `failure_0`"),
        "{xml}"
    );
    Ok(())
}

#[test]
fn the_fetch_system_round_trips() -> Result<(), Diagnostics> {
    let system = plp_core::reference::fetch()?;
    // Driving PLPs without a goal: the schema requires one.
    system_round_trips(&system, &[("navigate", "goal"), ("return_home", "goal")]);
    Ok(())
}

#[test]
fn the_benchmark_systems_round_trip() -> Result<(), Diagnostics> {
    let tree = plp_core::reference::benchmarks::tree(2)?;
    // The observations write the system variables `observe_goal_<i>`.
    let observes: Vec<String> = tree
        .plps
        .iter()
        .filter(|p| p.kind() == PlpKind::Observe)
        .map(|p| p.name.clone())
        .collect();
    assert_eq!(observes.len(), 4);
    let cannot: Vec<(&str, &str)> = observes.iter().map(|n| (n.as_str(), "output")).collect();
    system_round_trips(&tree, &cannot);
    let sequence = plp_core::reference::benchmarks::sequence(3)?;
    system_round_trips(&sequence, &[]);
    Ok(())
}

// ── every form the format has ─────────────────────────────────────────────

fn d(s: &str) -> Decimal {
    s.parse().expect("decimal literal")
}

#[test]
fn every_form_the_format_has_round_trips() -> Result<(), Diagnostics> {
    let long: Vec<String> = (0..40).map(|i| format!("ok_{i}")).collect();
    let achieve = Plp::achieve("fetch_tool")
        .doc("Fetches a tool -- carefully.")
        .input("tool", VarType::Int { lo: 0, hi: 4 })
        .input("fast", VarType::Bool)
        .output_param("found", VarType::Bool)
        .non_observable_param("attempts", VarType::Int { lo: -3, hi: 3 })
        .parameter(Parameter {
            name: "effort".into(),
            ty: VarType::Int { lo: 0, hi: 9 },
            kind: ParameterKind::Input,
            default: None,
            doc: "How hard to try.".into(),
        })
        .requires_exclusive("arm")
        .requires_quantity("power", 2.5)
        .precondition("tool in 0..=3 && !busy")
        .precondition("tool in 1..4 || fast")
        .precondition("forall (i : 0..=2) exists (j : 0..=1) slot_i_j || i > tool")
        .precondition("!(battery < 10) && !(a && b)")
        .precondition(long.join(" && ").as_str())
        .precondition("x != y - -3 && (x + y) * 2 / z >= -1.5")
        .concurrency_condition("battery > 10")
        .parallel_with("hold")
        .mutex_with("drive")
        .side_effect("busy = false; if (found) { count = count + 1; seen = true }")
        .side_effect("forall (k : 0..=1) { if (k > tool) { last = k } }")
        .progress_measure("distance < last_distance", 0.5)
        .goal("found = true; held = tool; effort_used = effort * 2")
        .success_given("battery > 50 && fast", 0.9)
        .success_given("battery > 20", 0.7)
        .success(0.5)
        .failure_mode("slip", 0.05)
        .failure_mode_with("drop", |m| {
            m.probability_given("wet", 0.2)
                .probability(0.01)
                .effect("dropped = true; held = -1")
                .doc("Lost the tool.")
        })
        .failure_mode_with("failure_2", |m| m.probability(0.01).doc("Described only."))
        .failure_mode_with("stuck", |m| m.probability(0.02).effect("jammed = true"))
        .success_termination("found")
        .failure_termination("emergency_stop")
        .failure_termination("battery == 0")
        .runtime_given("far", Distribution::normal(10.0, 2.5))
        .runtime(Distribution::gamma(2.0, 1.5))
        .failure_runtime(Distribution::exponential(0.25))
        .build()?;
    let xml = round_trip(&achieve, None);
    assert!(
        xml.contains("<!-- Fetches a tool - - carefully. -->"),
        "{xml}"
    );
    assert!(xml.contains("<!-- effort: How hard to try. -->"), "{xml}");
    assert!(
        !xml.contains("`failure_2`"),
        "a positional name needs no comment"
    );

    let maintain = Plp::maintain("hold")
        .complete_mutex()
        .maintained("holding && level == 2 && !dropped && speed <= 3")
        .true_after_given("dark", Distribution::exponential(0.5))
        .true_after(Distribution::uniform(1.0, 2.0))
        .success(Given::Cases(vec![Case {
            when: "level > 1".parse()?,
            then: d("0.99"),
        }]))
        .general_failure(0.01)
        .success_termination("released")
        .success_timeout(30)
        .success_termination("dropped")
        .failure_timeout(d("0.123456789012345678"))
        .failure_termination("stop")
        .runtime(Distribution::constant(60.0))
        .failure_runtime_given("slow", Distribution::constant(120.0))
        .failure_runtime(Distribution::uniform(1.0, 2.0))
        .build()?;
    round_trip(&maintain, None);

    let observe_param = Plp::observe("measure")
        .output_param("level", VarType::Int { lo: 0, hi: 5 })
        .output("level")
        .failure_to_observe_given("dark", 0.3)
        .failure_to_observe(0.01)
        .correct(0.9)
        .failure_termination("blinded")
        .runtime(Distribution::uniform(1.0, 2.0))
        .build()?;
    round_trip(&observe_param, None);

    let observe_condition = Plp::observe("look")
        .output_param("seen", VarType::Bool)
        .output("seen")
        .ground_truth("door_open || window_open")
        .correct_given("lights_on", 0.99)
        .correct(0.8)
        .runtime(Distribution::uniform(1.0, 2.0))
        .failure_runtime(Distribution::uniform(0.5, 1.0))
        .build()?;
    round_trip(&observe_condition, None);

    let detect = Plp::detect("wall")
        .precondition("moving")
        .condition("distance < 1")
        .true_positive_given("foggy", 0.6)
        .true_positive(0.97)
        .failure_termination("lost")
        .build()?;
    round_trip(&detect, None);
    Ok(())
}

/// An observation of the variable `_<plp>_<name>`, as read from the format,
/// writes the parameter `<name>` back, typed from the system when there is one.
#[test]
fn an_observation_read_from_the_format_is_written_back() -> Result<(), Diagnostics> {
    let system = System::builder("s")
        .int_var("_peek_value", 0..=3, 0)
        .bool_var("_look_seen", false)
        .bool_var("door_open", false)
        .plp(
            Plp::observe("peek")
                .output("_peek_value")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .plp(
            Plp::observe("look")
                .output("_look_seen")
                .ground_truth("door_open")
                .runtime(Distribution::uniform(1.0, 2.0)),
        )
        .build()?;
    for p in &system.plps {
        let xml = round_trip(p, Some(&system));
        let again = round_trip(p, None);
        assert!(
            again.contains("name=\"peek\"") || again.contains("result_parameter_name=\"seen\"")
        );
        if p.name == "peek" {
            assert!(
                xml.contains("<var name=\"value\" type=\"integer\">"),
                "{xml}"
            );
            assert!(
                xml.contains("<output_parameters>\n      <param name=\"value\"/>"),
                "{xml}"
            );
            assert!(!xml.contains("<var name=\"_peek_value\""), "{xml}");
        }
    }
    Ok(())
}

#[test]
fn the_system_declares_what_a_plp_names() -> Result<(), Diagnostics> {
    let system = plp_core::reference::door_crossing()?;
    let xml = plp_document(&system.plps[0], Some(&system)).map_err(Diagnostics::from)?;
    // The parameter's type, then the variables and constants named, in order of use.
    let vars = "  <variables>
    <var name=\"destination\" type=\"integer\">
      <possible_range min_value=\"0\" min_inclusive=\"true\" max_value=\"3\" max_inclusive=\"true\"/>
    </var>
    <var name=\"robot_location\" type=\"integer\">
      <possible_range min_value=\"0\" min_inclusive=\"true\" max_value=\"3\" max_inclusive=\"true\"/>
    </var>
    <var name=\"door_open\" type=\"boolean\"/>
  </variables>
  <constants>
    <constant name=\"through_doorway\" type=\"integer\" value=\"2\"/>
  </constants>
";
    assert!(xml.contains(vars), "{xml}");
    Ok(())
}

// ── what the format cannot hold ───────────────────────────────────────────

#[test]
fn what_the_format_cannot_hold_is_an_error_naming_the_field() -> Result<(), Diagnostics> {
    let rt = || Distribution::uniform(1.0, 2.0);
    let achieve = |name: &str| Plp::achieve(name).goal("done = true").runtime(rt());
    let cases: Vec<(Plp, &str)> = vec![
        (
            Plp::achieve("no_goal").runtime(rt()).build()?,
            "plp `no_goal` › goal",
        ),
        (
            achieve("again").repeat_while("busy").build()?,
            "plp `again` › repeat",
        ),
        (
            achieve("slow")
                .runtime(Distribution::lognormal(0.0, 1.0))
                .build()?,
            "plp `slow` › runtime_success",
        ),
        (
            achieve("both")
                .failure_mode("slip", 0.1)
                .general_failure(0.1)
                .build()?,
            "plp `both` › general_failure",
        ),
        (
            achieve("alone")
                .complete_mutex()
                .parallel_with("other")
                .build()?,
            "plp `alone` › concurrent_modules",
        ),
        (
            achieve("paced")
                .execution_param("speed", VarType::Int { lo: 0, hi: 3 }, 1)
                .build()?,
            "plp `paced` › parameters[0]",
        ),
        (
            achieve("real")
                .input(
                    "x",
                    VarType::Real {
                        lo: d("0"),
                        hi: d("1"),
                        resolution: d("0.5"),
                    },
                )
                .build()?,
            "plp `real` › parameters[0]",
        ),
        (
            achieve("implies").precondition("a -> b").build()?,
            "plp `implies` › preconditions[0]",
        ),
        (
            achieve("modulo").precondition("x % 2 == 0").build()?,
            "plp `modulo` › preconditions[0]",
        ),
        (
            achieve("outcome")
                .concurrency_condition("!grasp.failed")
                .build()?,
            "plp `outcome` › concurrency_conditions[0]",
        ),
        (
            achieve("logic_value").goal("flag = a && b").build()?,
            "plp `logic_value` › goal",
        ),
        (
            achieve("negated").goal("x = -(3)").build()?,
            "plp `negated` › goal",
        ),
        (
            achieve("not_a_condition").precondition("x + 1").build()?,
            "plp `not_a_condition` › preconditions[0]",
        ),
        (
            achieve("bounds")
                .precondition("forall (i : 0..=n) ok_i")
                .build()?,
            "plp `bounds` › preconditions[0]",
        ),
        (
            achieve("two_ranges")
                .precondition("forall (i : 0..=1) a_i")
                .precondition("forall (i : 0..=2) b_i")
                .build()?,
            "plp `two_ranges` › preconditions[1]",
        ),
        (
            {
                // The builder has no call for an empty list of cases.
                let mut p = achieve("no_case").build()?;
                if let PlpBody::Achieve(a) = &mut p.body {
                    a.general_failure = Some(Given::Cases(Vec::new()));
                }
                p
            },
            "plp `no_case` › general_failure",
        ),
        (
            achieve("improbable").success(1.5).build()?,
            "plp `improbable` › success",
        ),
        (
            Plp::maintain("keep")
                .maintained("x > 3")
                .runtime(rt())
                .build()?,
            "plp `keep` › maintained",
        ),
        (
            Plp::observe("look").output("seen").runtime(rt()).build()?,
            "plp `look` › output",
        ),
        (
            Plp::detect("noisy")
                .condition("wall")
                .false_positive_rate(0.01)
                .build()?,
            "plp `noisy` › false_positive_rate",
        ),
        (
            Plp::detect("late")
                .condition("wall")
                .detection_time(rt())
                .build()?,
            "plp `late` › detection_time",
        ),
    ];
    for (p, path) in &cases {
        let e = fails_at(p, path);
        assert!(e.message.contains(&format!("`{}`", p.name)), "{e}");
    }
    Ok(())
}

// ── directories ────────────────────────────────────────────────────────────

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("plp-write-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn a_directory_reads_back_in_name_order() -> Result<(), Diagnostics> {
    let system = plp_core::reference::benchmarks::sequence(3)?;
    let dir = temp_dir("sequence");
    let paths = write_plp_dir(&system.plps, Some(&system), &dir)?;
    let names: Vec<String> = paths
        .iter()
        .map(|p| {
            p.file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default()
        })
        .collect();
    assert_eq!(
        names,
        [
            "move_forward_00001.xml",
            "move_forward_00002.xml",
            "move_forward_00003.xml"
        ]
    );
    let read = plp_xml::read_plp_dir(&dir)?;
    let expected: Vec<Plp> = system.plps.iter().map(as_read).collect();
    assert_eq!(read.plps, expected);
    let _ = std::fs::remove_dir_all(&dir);
    Ok(())
}

#[test]
fn a_directory_is_written_whole_or_not_at_all() -> Result<(), Diagnostics> {
    let system = plp_core::reference::fetch()?;
    let dir = temp_dir("fetch");
    let err = write_plp_dir(&system.plps, None, &dir).expect_err("two PLPs have no goal");
    let paths: Vec<String> = err.iter().map(|e| e.path.to_string()).collect();
    assert_eq!(paths, ["plp `navigate` › goal", "plp `return_home` › goal"]);
    assert!(!dir.exists(), "nothing is written");

    let twice = vec![system.plps[1].clone(), system.plps[1].clone()];
    let err = write_plp_dir(&twice, None, &dir).expect_err("one name twice");
    assert!(err.iter().all(|e| e.code == Code::EmitFailed));
    assert!(
        err.iter().any(|e| e.message.contains("share a file")),
        "{err}"
    );
    Ok(())
}

// ── documents of the original tool ─────────────────────────────────────────

fn original_examples() -> Option<PathBuf> {
    let dir = std::env::var_os("PLP_ORIGINAL_EXAMPLES").map_or_else(
        || {
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../shared/reference/plps_verification/Examples")
        },
        PathBuf::from,
    );
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "skipped: the original tool's examples are not at {} (set PLP_ORIGINAL_EXAMPLES)",
            dir.display()
        );
        None
    }
}

/// Every PLP document of the original examples that reads, written again,
/// reads back to the same PLP: the reader's conventions are already applied.
#[test]
fn the_original_documents_are_written_back() {
    let Some(examples) = original_examples() else {
        return;
    };
    let mut checked = 0;
    let mut entries: Vec<PathBuf> = std::fs::read_dir(&examples)
        .expect("the examples directory lists")
        .filter_map(|e| e.ok().map(|e| e.path().join("plps")))
        .filter(|p| p.is_dir())
        .collect();
    entries.sort();
    for dir in entries {
        let Ok(read) = plp_xml::read_plp_dir(&dir) else {
            continue;
        };
        for p in &read.plps {
            match plp_document(p, None) {
                Ok(xml) => {
                    let back = plp_xml::read_plp_strs(&[(&xml, "again.xml")])
                        .unwrap_or_else(|e| panic!("{}: {e}\n{xml}", p.name));
                    assert_eq!(&back.plps[0], p, "{} in {}\n{xml}", p.name, dir.display());
                    checked += 1;
                }
                Err(e) => eprintln!("{} in {}: {e}", p.name, dir.display()),
            }
        }
    }
    eprintln!("{checked} documents of the original examples written back");
    assert!(checked > 0);
}
