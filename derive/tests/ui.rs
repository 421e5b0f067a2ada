//! Compile-error scenarios of `#[robot]`, one per file in tests/ui/, with the expected
//! diagnostics beside each (regenerate with `TRYBUILD=overwrite cargo test -p denavit-derive
//! --test ui` and read the diff).
//!
//! trybuild compiles the scenarios as a crate in `<target>/tests/trybuild/denavit-derive/`, so
//! the macro resolves `file = "..."` against that folder. The robot files of tests/ui/robots/ are
//! copied to `robots/` there first, wherever the target folder is (`CARGO_TARGET_DIR`, a
//! shared cache), and the scenarios name them `robots/NAME.toml`.

use std::path::{Path, PathBuf};

/// The target folder as cargo reports it (what trybuild itself uses).
fn target_directory() -> PathBuf {
    let out = std::process::Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let metadata: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    PathBuf::from(
        metadata["target_directory"]
            .as_str()
            .expect("target_directory"),
    )
}

fn stage_robot_files(project: &Path) {
    let to = project.join("robots");
    std::fs::create_dir_all(&to).expect("creates the robots folder");
    let from = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/ui/robots");
    for entry in std::fs::read_dir(from).expect("tests/ui/robots") {
        let path = entry.expect("entry").path();
        std::fs::copy(&path, to.join(path.file_name().expect("a file"))).expect("copies");
    }
}

#[test]
fn ui() {
    stage_robot_files(&target_directory().join("tests/trybuild/denavit-derive"));
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
