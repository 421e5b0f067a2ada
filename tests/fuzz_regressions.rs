//! The inputs kept in tests/data/fuzz_regressions/<target>/ (hostile cases written by hand, and
//! every input a fuzzer of fuzz/ found) replayed through the fuzz targets' bodies
//! (`denavit::fuzz`): each returns, none panics. The macro's (`macro_attribute/`) are replayed by
//! the derive crate's own tests (`derive/src/fuzz.rs`): a proc-macro crate exports only macros.

mod support;
use support::root;

fn replay(target: &str, body: fn(&str)) {
    let dir = root().join("tests/data/fuzz_regressions").join(target);
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).expect("the regression folder") {
        let path = entry.expect("an entry").path();
        let bytes = std::fs::read(&path).expect("readable");
        if let Ok(text) = std::str::from_utf8(&bytes) {
            body(text);
            count += 1;
        }
    }
    assert!(count > 0, "no inputs in {}", dir.display());
}

#[test]
fn expression_inputs() {
    replay("expression", denavit::fuzz::expression);
}

#[test]
fn robot_file_inputs() {
    replay("robot_toml", denavit::fuzz::robot_toml);
}

#[test]
fn urdf_file_inputs() {
    replay("robot_urdf", denavit::fuzz::robot_urdf);
}

#[test]
fn constraint_file_inputs() {
    replay("constraints_toml", denavit::fuzz::constraints_toml);
}

#[test]
fn obstacle_file_inputs() {
    replay("obstacles_toml", denavit::fuzz::obstacles_toml);
}
