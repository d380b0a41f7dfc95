//! UI tests: every bad `cable_model!` argument is a compile error at its own token.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
