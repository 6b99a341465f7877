//! generator
mod common;
use common::*;
use plp_core::prelude::*;
use plp_core::translate::*;

fn p(label: &str, t: &Translation, auts: &[&str]) {
    println!("=== {label}");
    for a in auts {
        println!("--- {a} locations");
        for l in locations(&t.network, a) { println!("        \"{l}\","); }
        println!("--- {a} edges");
        for e in edges(&t.network, a) { println!("        \"{e}\","); }
    }
}

#[test]
fn generate() {
    let t = tr(System::builder("s").bool_var("wet", false)
        .plp(Plp::achieve("p")
            .success_given("wet", 0.5).success_given("!wet", 0.9)
            .failure_mode_with("slip", |m| m.probability_given("wet", 0.5).probability_given("!wet", 0.1))
            .runtime(Distribution::uniform(2.0, 5.0)))
        .graph(run_graph("p")));
    p("conditional", &t, &["p"]);
    let t = tr(System::builder("s").int_var("x", 0..=5, 0).resource("arm")
        .plp(Plp::achieve("p").concurrency_condition("x < 3").parallel_with("q").mutex_with("r")
            .requires_exclusive("arm").runtime(Distribution::uniform(2.0, 5.0)))
        .plp(Plp::achieve("q").runtime(Distribution::uniform(1.0, 2.0)))
        .plp(Plp::achieve("r").requires_exclusive("arm").runtime(Distribution::uniform(1.0, 2.0)))
        .graph(ControlGraph::builder("g").launcher("l", |l| l.run("p").run("q").run("r"))));
    p("concurrency", &t, &["p", "q", "r"]);
    let t = tr(System::builder("s")
        .plp(Plp::achieve("p").complete_mutex().runtime(Distribution::uniform(2.0, 5.0)))
        .plp(Plp::achieve("q").runtime(Distribution::uniform(1.0, 2.0)))
        .graph(ControlGraph::builder("g").launcher("l", |l| l.run("p").run("q"))));
    p("complete mutex", &t, &["p", "q"]);
    println!("{}", t.network.declarations_to_string());
    println!("{}", t.network.declarations_to_string());
}
