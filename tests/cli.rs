//! The `denavit` program as a user runs it: derive and eval on the bundled robots, and the errors.

mod support;

use serde_json::Value;
use support::{denavit, rel_err, root};

#[test]
fn derive_prints_the_seeds_model() {
    let (ok, out, err) = denavit(&["derive", "examples/pr_arm.toml"]);
    assert!(ok, "{err}");
    for line in [
        "b11 = m1 + m2",
        "b12 = l2*m2*cos(theta2)",
        "b22 = I2 + l2^2*m2",
        "g2 = -g*l2*m2*sin(theta2)",
        "c12 = -l2*m2*theta2_d*sin(theta2)",
    ] {
        assert!(out.contains(line), "missing `{line}` in\n{out}");
    }
}

#[test]
fn derive_json_has_the_contract_keys_and_parseable_entries() {
    let (ok, out, err) = denavit(&["derive", "examples/pr_arm.toml", "--format", "json"]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["dof"], 2);
    assert_eq!(v["B"][1][1], "I2 + l2^2*m2");
    assert_eq!(v["C"][0][1], "-l2*m2*theta2_d*sin(theta2)");
    for key in ["B", "C", "g", "tau"] {
        assert!(v.get(key).is_some(), "{key}");
    }
    // Every entry parses back to the same expression.
    for t in v["tau"].as_array().expect("tau") {
        let s = t.as_str().expect("string");
        assert_eq!(denavit::expr::parse(s).expect("parses").to_string(), s);
    }
    let (_, only, _) = denavit(&[
        "derive",
        "examples/pr_arm.toml",
        "--format",
        "json",
        "--only",
        "g",
    ]);
    let v: Value = serde_json::from_str(&only).expect("JSON");
    assert!(v.get("B").is_none() && v.get("g").is_some());
}

#[test]
fn derive_latex_uses_the_seeds_notation() {
    let (ok, out, _) = denavit(&[
        "derive",
        "examples/pr_arm.toml",
        "--format",
        "latex",
        "--no-coriolis",
    ]);
    assert!(ok);
    assert!(out.contains("b_{12} &= l_{2} m_{2} c_{2}"), "{out}");
    assert!(out.contains("\\left(m_{1} + m_{2}\\right) \\ddot{d}_{1} + l_{2} m_{2} c_{2} \\ddot{\\vartheta}_{2} &= \\tau_{1}"), "{out}");
}

#[test]
fn eval_agrees_with_the_reference_on_the_puma() {
    let text = std::fs::read_to_string(root().join("tests/data/rtb_puma560.json")).expect("data");
    let data: Value = serde_json::from_str(&text).expect("JSON");
    let s = &data["samples_rigid"][3];
    let join = |k: &str| {
        s[k].as_array()
            .expect("vec")
            .iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let (q, qd, qdd) = (join("q"), join("qd"), join("qdd"));
    let (ok, out, err) = denavit(&[
        "eval",
        "examples/puma560.toml",
        "--q",
        &q,
        "--qd",
        &qd,
        "--qdd",
        &qdd,
    ]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).expect("JSON");
    let nums = |x: &Value| {
        x.as_array()
            .expect("vec")
            .iter()
            .map(|y| y.as_f64().expect("number"))
            .collect::<Vec<f64>>()
    };
    let flat = |x: &Value| {
        x.as_array()
            .expect("rows")
            .iter()
            .flat_map(nums)
            .collect::<Vec<f64>>()
    };
    assert!(rel_err(&nums(&v["tau"]), &nums(&s["tau"]), 1e-3) < 1e-10);
    assert!(rel_err(&nums(&v["g"]), &nums(&s["g"]), 1e-3) < 1e-10);
    assert!(rel_err(&flat(&v["B"]), &flat(&s["M"]), 1e-3) < 1e-10);
    assert_eq!(v["dof"], 6);
}

#[test]
fn eval_with_symbols_needs_their_values() {
    let (ok, out, err) = denavit(&[
        "eval",
        "examples/pr_arm.toml",
        "--q",
        "0.1,-0.2",
        "--set",
        "g=9.81",
    ]);
    assert!(!ok);
    assert!(out.is_empty());
    assert!(
        err.contains("symbols without a value: I2, a1, l2, m1, m2"),
        "{err}"
    );
    let (ok, _, err) = denavit(&[
        "eval",
        "examples/pr_arm.toml",
        "--q",
        "0.1",
        "--set",
        "g=9.81",
    ]);
    assert!(
        !ok && err.contains("--q has 1 values but the robot has 2 joints"),
        "{err}"
    );
    let (ok, _, err) = denavit(&[
        "eval",
        "examples/pr_arm.toml",
        "--q",
        "0,0",
        "--set",
        "gg=1",
    ]);
    assert!(
        !ok && err.contains("`gg`: not a symbol of the robot"),
        "{err}"
    );
    let args = [
        "eval",
        "examples/pr_arm.toml",
        "--q",
        "0.1,-pi/4",
        "--qd",
        "0.5,-1",
        "--qdd",
        "1,2",
    ];
    let sets = [
        "--set", "g=9.81", "--set", "m1=1", "--set", "m2=2", "--set", "l2=0.5", "--set", "I2=0.1",
        "--set", "a1=0.3",
    ];
    let (ok, out, err) = denavit(&[&args[..], &sets[..]].concat());
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).expect("JSON");
    // τ2 = m2 l2 c2 d̈1 + (m2 l2² + I2) θ̈2 − m2 g l2 s2 by hand, with θ2 = −π/4.
    let (c, s) = (
        (-std::f64::consts::FRAC_PI_4).cos(),
        (-std::f64::consts::FRAC_PI_4).sin(),
    );
    let tau2 = 2.0 * 0.5 * c * 1.0 + (2.0 * 0.25 + 0.1) * 2.0 - 2.0 * 9.81 * 0.5 * s;
    assert!((v["tau"][1].as_f64().expect("number") - tau2).abs() < 1e-12);
}

#[test]
fn a_bad_file_is_reported_with_its_location_and_nothing_on_stdout() {
    let dir = std::env::temp_dir().join(format!("denavit-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("bad.toml");
    std::fs::write(&path, "name = \"x\"\ngravity = [0, 0, -9.81]\n\n[[joint]]\ntype = \"revolute\"\nalpah = 0\nmass = 1\n")
        .expect("write");
    let (ok, out, err) = denavit(&["derive", path.to_str().expect("utf-8 path")]);
    assert!(!ok);
    assert!(out.is_empty());
    assert!(
        err.contains("bad.toml:6:1: `joint[1].alpah`: unknown key `alpah`, did you mean `alpha`?"),
        "{err}"
    );
    let (ok, _, err) = denavit(&["derive", "no/such/file.toml"]);
    assert!(
        !ok && err.contains("no/such/file.toml: cannot read the file"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn derive_and_eval_give_the_regressor_and_base_parameters() {
    let (ok, out, err) = denavit(&[
        "derive",
        "examples/pr_arm.toml",
        "--format",
        "json",
        "--no-coriolis",
    ]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(
        v["Pi"],
        serde_json::json!(["m1 + m2", "I2 + l2^2*m2", "l2*m2"])
    );
    assert_eq!(v["Y"][1][2], "d1_dd*cos(theta2) - g*sin(theta2)");
    assert_eq!(v["Pi_names"].as_array().map(Vec::len), Some(3));
    // eval on the Puma: Y·Π = τ with Π from the file's numbers, 36 base parameters.
    let (ok, out, err) = denavit(&[
        "eval",
        "examples/puma560.toml",
        "--q",
        "0.1,0.2,0.3,0.4,0.5,0.6",
        "--qd",
        "1,-1,0.5,0.2,0,2",
        "--qdd",
        "0.3,0.2,0.1,-1,1,0",
    ]);
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).expect("JSON");
    let pi: Vec<f64> = v["Pi"]
        .as_array()
        .expect("Pi")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect();
    assert_eq!(pi.len(), 36);
    for i in 0..6 {
        let row = v["Y"][i].as_array().expect("row");
        let yp: f64 = row
            .iter()
            .zip(&pi)
            .map(|(y, p)| y.as_f64().expect("number") * p)
            .sum();
        let tau = v["tau"][i].as_f64().expect("number");
        assert!(
            (yp - tau).abs() < 1e-9 * tau.abs().max(1.0),
            "joint {i}: {yp} vs {tau}"
        );
    }
    let (ok, out, _) = denavit(&[
        "derive",
        "examples/pr_arm.toml",
        "--format",
        "json",
        "--only",
        "Y",
        "--parameters",
        "standard",
    ]);
    assert!(ok);
    let v: Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(
        v["Pi_names"],
        serde_json::json!(["m1R", "Izz2", "mx2", "my2"])
    );
}

/// `eval` groups the base parameters on the geometry its values give: generic6 with symbolic
/// lengths and a twist, at generic6's values, has generic6's Y and Π (numerically grouped, at once: the
/// closed form in the symbols is not searched for).
#[test]
fn eval_groups_on_the_geometry_its_values_give() {
    let state = [
        "--q",
        "0.1,0.2,0.3,0.4,0.5,0.6",
        "--qd",
        "0.3,-0.2,0.5,0.1,0.7,-0.4",
        "--qdd",
        "1,2,3,-1,-2,0.5",
    ];
    let run = |args: &[&str]| -> Value {
        let (ok, out, err) = denavit(&[&["eval"], args, &state[..]].concat());
        assert!(ok, "{err}");
        serde_json::from_str(&out).expect("JSON")
    };
    let symbolic = run(&[
        "tests/data/generic6_symbolic.toml",
        "--set",
        "L=0.4",
        "--set",
        "L2=0.25",
        "--set",
        "al=0.3",
    ]);
    let numeric = run(&["tests/data/generic6.toml"]);
    assert_eq!(symbolic["Pi_grouping"], "numeric");
    assert_eq!(symbolic["Pi_names"], numeric["Pi_names"]);
    for key in ["Y", "Pi", "tau"] {
        let flat = |v: &Value| -> Vec<f64> {
            let mut out = Vec::new();
            let mut stack = vec![v.clone()];
            while let Some(x) = stack.pop() {
                match x {
                    Value::Array(a) => stack.extend(a),
                    x => out.push(x.as_f64().expect("a number")),
                }
            }
            out
        };
        let (a, b) = (flat(&symbolic[key]), flat(&numeric[key]));
        assert_eq!(a.len(), b.len(), "{key}");
        assert!(rel_err(&a, &b, 1e-3) < 1e-12, "{key}");
    }
}
