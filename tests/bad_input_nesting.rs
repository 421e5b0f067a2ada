//! Hostile nesting: an expression or a TOML value nested 100 000 levels deep is a located error
//! from every command, never a stack overflow; the message quotes only the start of the text.

mod support;
use support::{denavit, root};

const DEPTH: usize = 100_000;

fn pr_arm() -> String {
    std::fs::read_to_string(root().join("examples/pr_arm.toml")).expect("bundled example")
}

/// The seed's arm with `from` replaced by `to`, written to a file of its own.
fn hostile(name: &str, from: &str, to: &str) -> std::path::PathBuf {
    let text = pr_arm();
    assert!(text.contains(from));
    let dir = std::env::temp_dir().join(format!("denavit-nesting-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text.replacen(from, to, 1)).expect("writes");
    path
}

fn refused(path: &std::path::Path, line: usize, says: &str) {
    let p = path.to_str().expect("utf-8");
    let out = std::env::temp_dir().join(format!("denavit-nesting-{}.rs", std::process::id()));
    let runs: [Vec<&str>; 3] = [
        vec!["derive", p],
        vec!["eval", p, "--q", "0.1,0.2", "--set", "g=9.81"],
        vec!["generate", p, "-o", out.to_str().expect("utf-8")],
    ];
    for args in runs {
        let (ok, _, err) = denavit(&args);
        assert!(!ok, "{args:?} accepted a hostile file");
        assert!(
            !err.contains("overflow") && !err.contains("panicked"),
            "{err}"
        );
        assert!(
            err.contains(&format!("{p}:{line}:")),
            "no location in {err}"
        );
        assert!(err.contains(says), "{err}");
        assert!(
            err.len() < 400,
            "the message echoes the input: {} bytes",
            err.len()
        );
        assert!(!out.exists(), "a failed generate wrote its output");
    }
    // The hostile file removed, and its folder with the last one (the two tests share it).
    std::fs::remove_file(path).expect("the hostile file");
    let _ = std::fs::remove_dir(path.parent().expect("a folder"));
}

#[test]
fn deeply_nested_expressions_are_refused_where_they_are() {
    let deep = |open: &str, close: &str| {
        format!("a = \"{}a1{}\"", open.repeat(DEPTH), close.repeat(DEPTH))
    };
    for (name, to) in [
        ("parens", deep("(", ")")),
        ("minus", deep("-", "")),
        ("calls", deep("sin(", ")")),
        ("powers", format!("a = \"a1{}\"", "^2".repeat(DEPTH))),
    ] {
        let path = hostile(name, "a = \"a1\"", &to);
        refused(&path, 9, "nested too deeply");
    }
}

#[test]
fn deeply_nested_toml_values_are_refused_where_they_are() {
    let arrays = format!("com = {}{}", "[".repeat(DEPTH), "]".repeat(DEPTH));
    let path = hostile("arrays", "com = [\"l2\", 0, 0]", &arrays);
    refused(&path, 20, "not a valid TOML file");
    let tables = format!(
        "inertia = {}1{}",
        "{ a = ".repeat(DEPTH),
        " }".repeat(DEPTH)
    );
    let path = hostile("tables", "inertia = { zz = \"I2\" }", &tables);
    refused(&path, 21, "not a valid TOML file");
}
