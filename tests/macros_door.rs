//! The door example written with the macros (`examples/door-robot`) and its
//! builder twin (`plp::reference::door_crossing`) are the same system: the
//! same model, and the same translated network.

#[path = "../examples/door-robot/src/system.rs"]
#[allow(dead_code)]
mod system;

#[test]
fn macros_and_builder_give_the_same_model() {
    let macros = system::door_crossing();
    let builder = plp::reference::door_crossing().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(macros, builder);
}

#[test]
fn macros_and_builder_give_the_same_ir() {
    let macros =
        plp::translate::translate(system::door_crossing()).unwrap_or_else(|e| panic!("{e}"));
    let builder = plp::translate::translate(
        plp::reference::door_crossing().unwrap_or_else(|e| panic!("{e}")),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let a = serde_json::to_string(&macros.network).unwrap_or_default();
    let b = serde_json::to_string(&builder.network).unwrap_or_default();
    assert!(!a.is_empty());
    assert_eq!(a, b);
}

#[test]
fn docs_come_from_doc_comments() {
    let s = system::door_crossing();
    assert_eq!(
        s.plp("open_door").map(|p| p.doc.as_str()),
        Some("Pushes the door open.")
    );
    assert_eq!(
        s.doc,
        "The paper's Fig. 4: go to the door, look, open it if it is closed, go through."
    );
}
