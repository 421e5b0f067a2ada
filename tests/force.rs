//! The seed's Exercise 2 through the program: the contact constraints and selection matrices, and
//! the explicit and implicit force controller designs (JSON keys and reviewed snapshots).

mod support;

use support::{denavit, json, snapshot_settings};

#[test]
fn the_seeds_surface_task() {
    let v = json(&[
        "force",
        "constraints",
        "--surface",
        "frictionless",
        "--normal",
        "z",
    ]);
    assert_eq!(
        v["natural"],
        serde_json::json!(["pdot_z = 0", "f_x = 0", "f_y = 0"])
    );
    assert_eq!(
        v["artificial"],
        serde_json::json!(["pdot_x = pdot_x_d", "pdot_y = pdot_y_d", "f_z = f_z_d"])
    );
    assert_eq!(
        v["S_force"],
        serde_json::json!([[0, 0, 0], [0, 0, 0], [0, 0, 1]])
    );
    assert_eq!(
        v["S_velocity"],
        serde_json::json!([[1, 0, 0], [0, 1, 0], [0, 0, 0]])
    );
    // Another normal permutes the directions.
    let v = json(&[
        "force",
        "constraints",
        "--surface",
        "frictionless",
        "--normal",
        "x",
    ]);
    assert_eq!(
        v["natural"],
        serde_json::json!(["pdot_x = 0", "f_y = 0", "f_z = 0"])
    );
}

#[test]
fn the_seeds_designs() {
    let v = json(&["force", "design", "--explicit", "--bandwidth", "30"]);
    assert_eq!(v["k_if"], 30.0);
    assert!((v["crossover"].as_f64().unwrap() - 30.0).abs() < 1e-9);
    assert!((v["phase_margin"].as_f64().unwrap() - 90.0).abs() < 1e-9);
    let v = json(&[
        "force",
        "design",
        "--implicit",
        "--bandwidth",
        "30",
        "--zero-ratio",
        "3",
    ]);
    assert_eq!(
        (v["k_pf"].as_f64(), v["k_if"].as_f64()),
        (Some(30.0), Some(90.0))
    );
    let wc = v["crossover"].as_f64().unwrap();
    assert_eq!(format!("{wc:.2}"), "30.15");
    let pm = v["phase_margin"].as_f64().unwrap();
    assert!((pm - (wc / 3.0).atan().to_degrees()).abs() < 1e-9);
    assert_eq!(v["transfer_functions"]["L_f"], "(k_if + k_pf*s)/s^2");
}

#[test]
fn bad_requests_are_clear_errors() {
    let (ok, _, err) = denavit(&["force", "design", "--bandwidth", "30"]);
    assert!(
        !ok && err.contains("give --explicit or --implicit"),
        "{err}"
    );
    let (ok, _, err) = denavit(&["force", "design", "--explicit", "--bandwidth", "-3"]);
    assert!(!ok && err.contains("positive"), "{err}");
    let (ok, _, err) = denavit(&[
        "force",
        "constraints",
        "--surface",
        "frictionless",
        "--normal",
        "w",
    ]);
    assert!(!ok && err.contains("unknown axis `w`"), "{err}");
    let (ok, _, err) = denavit(&["force", "constraints"]);
    assert!(!ok && err.contains("give one contact task"), "{err}");
}

#[test]
fn snapshots_of_exercise_2() {
    for (name, args) in [
        (
            "surface",
            vec![
                "force",
                "constraints",
                "--surface",
                "frictionless",
                "--normal",
                "z",
            ],
        ),
        ("peg", vec!["force", "constraints", "--peg", "--axis", "z"]),
        (
            "crank",
            vec![
                "force",
                "constraints",
                "--crank",
                "--axis",
                "z",
                "--radial",
                "x",
            ],
        ),
        (
            "explicit",
            vec!["force", "design", "--explicit", "--bandwidth", "30"],
        ),
        (
            "implicit",
            vec![
                "force",
                "design",
                "--implicit",
                "--bandwidth",
                "30",
                "--zero-ratio",
                "3",
            ],
        ),
    ] {
        for format in ["text", "latex"] {
            let mut a = args.clone();
            a.extend(["--format", format]);
            let (ok, out, err) = denavit(&a);
            assert!(ok, "{err}");
            snapshot_settings("seed", &format!("denavit {}", a.join(" ")))
                .bind(|| insta::assert_snapshot!(format!("exercise2_{name}_{format}"), out));
        }
    }
}
