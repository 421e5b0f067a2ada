//! Compile-error scenarios of `#[robot]`, one per file in tests/ui/, with the expected
//! diagnostics beside each (regenerate with `TRYBUILD=overwrite cargo test -p denavit-derive
//! --test ui` and read the diff).

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
