//! Compile-fail tests of the macros: each file under `tests/ui/` is one
//! mistake; its `.stderr` is the message the user sees.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
