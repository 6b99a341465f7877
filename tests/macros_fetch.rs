//! The fetch system written with the macros (`examples/shared/fetch_system.rs`)
//! and its builder twin (`plp::reference::fetch`) are the same system, and
//! the macros' `#[verify]` tests hold on it.

#[path = "../examples/shared/fetch_system.rs"]
#[allow(dead_code)]
mod system;

#[test]
fn macros_and_builder_give_the_same_model() {
    let macros = system::fetch();
    let builder = plp::reference::fetch().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(macros, builder);
}
