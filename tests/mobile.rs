//! The seed's Exercises 3 and 4 through the program and the library: the rolling wheel's
//! nonholonomy (and a holonomic constraint told apart), the flat trajectory of the bicycle, its
//! generated code, and the linearising laws.

mod support;

use denavit::mobile::flat::FlatPlan;
use support::{denavit, json, root, snapshot_settings};

#[allow(dead_code, clippy::all)]
mod plan {
    include!("generated/bicycle_flat_plan.rs");
}

#[test]
fn holonomic_and_nonholonomic_are_told_apart() {
    let v = json(&[
        "mobile",
        "constraints",
        "examples/mobile/rolling_wheel.toml",
    ]);
    assert_eq!(v["holonomic"], false);
    assert_eq!(v["accessibility_rank"], 3);
    assert_eq!(
        v["G"],
        serde_json::json!([["cos(theta)", "0"], ["sin(theta)", "0"], ["0", "1"]])
    );
    let v = json(&[
        "mobile",
        "constraints",
        "examples/mobile/sliding_joint.toml",
    ]);
    assert_eq!(v["holonomic"], true);
    assert_eq!(v["accessibility_rank"], 2);
    assert_eq!(v["integrals"], serde_json::json!(["x - y"]));
    for (model, rank) in [("wheel", 3), ("unicycle", 3), ("bicycle", 4), ("car", 4)] {
        let v = json(&["mobile", "constraints", "--model", model]);
        assert_eq!(
            (v["holonomic"].as_bool(), v["accessibility_rank"].as_u64()),
            (Some(false), Some(rank)),
            "{model}"
        );
    }
}

#[test]
fn constraint_file_errors_name_the_place() {
    let dir = std::env::temp_dir().join(format!("denavit-mobile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("bad.toml");
    std::fs::write(
        &f,
        "coordinates = [\"x\", \"y\"]\n[[constraint]]\nrow = [1, \"cos(\"]\n",
    )
    .unwrap();
    let (ok, out, err) = denavit(&["mobile", "constraints", f.to_str().unwrap()]);
    assert!(!ok && out.is_empty());
    assert!(err.contains("bad.toml:3:11: `constraint[1].row`"), "{err}");
    let (ok, _, err) = denavit(&["mobile", "constraints", "--model", "tricycle"]);
    assert!(!ok && err.contains("unknown model `tricycle`"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn linearising_laws_have_the_seeds_keys() {
    let v = json(&["mobile", "linearize", "--model", "unicycle"]);
    let law = |k: &str| denavit::expr::parse(v[k].as_str().unwrap()).unwrap();
    assert!(denavit::expr::equivalent(
        law("v"),
        support::e("vxP*cos(theta) + vyP*sin(theta)")
    ));
    assert!(denavit::expr::equivalent(
        law("omega"),
        support::e("(vyP*cos(theta) - vxP*sin(theta))/eps")
    ));
    assert_eq!(v["hidden_states"], serde_json::json!(["theta"]));
    assert_eq!(v["closed_loop"], serde_json::json!(["vxP", "vyP"]));
    let v = json(&["mobile", "linearize", "--model", "bicycle"]);
    let phi = denavit::expr::parse(v["phi"].as_str().unwrap()).unwrap();
    let want =
        support::e("l*(vyP*cos(theta) - vxP*sin(theta))/(eps*(vxP*cos(theta) + vyP*sin(theta)))");
    assert!(denavit::expr::equivalent(phi.tan(), want));
}

/// RK4 on s' = f(t, s) from 0 to t_f.
fn rk4(f: impl Fn(f64, [f64; 3]) -> [f64; 3], mut s: [f64; 3], tf: f64, steps: usize) -> [f64; 3] {
    let h = tf / steps as f64;
    let add =
        |a: [f64; 3], b: [f64; 3], c: f64| [a[0] + c * b[0], a[1] + c * b[1], a[2] + c * b[2]];
    for k in 0..steps {
        let t = k as f64 * h;
        let k1 = f(t, s);
        let k2 = f(t + h / 2.0, add(s, k1, h / 2.0));
        let k3 = f(t + h / 2.0, add(s, k2, h / 2.0));
        let k4 = f(t + h, add(s, k3, h));
        for i in 0..3 {
            s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    s
}

/// ẋ = v cos θ, ẏ = v sin θ, θ̇ = v tan φ / ℓ from the recovered inputs.
fn integrate(plan: &FlatPlan, steps: usize) -> [f64; 3] {
    let f = |t: f64, s: [f64; 3]| {
        let u = plan.sample(t);
        [
            u.v * s[2].cos(),
            u.v * s[2].sin(),
            u.v * u.input.tan() / plan.l,
        ]
    };
    rk4(f, [plan.qi[0], plan.qi[1], plan.qi[2]], plan.tf, steps)
}

#[test]
fn the_bicycle_driven_by_the_recovered_inputs_lands_on_q_f() {
    for (qi, qf, tf, l) in [
        ([0.0, 0.0, 0.0, 1.0], [4.0, 3.0, 0.5, 2.0], 5.0, 2.0),
        ([1.0, -1.0, 1.2, 0.5], [-2.0, 3.0, 2.5, 1.0], 6.0, 0.8),
        ([0.0, 0.0, 0.3, -1.0], [-3.0, -1.0, 0.1, -0.5], 4.0, 1.5),
    ] {
        let plan = FlatPlan::new("bicycle", qi, qf, tf, l).unwrap();
        assert!(plan.singularities().is_empty());
        let end = integrate(&plan, 4000);
        let dtheta = (end[2] - qf[2] + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        assert!(
            (end[0] - qf[0]).abs() < 1e-7 && (end[1] - qf[1]).abs() < 1e-7 && dtheta.abs() < 1e-7,
            "{end:?} vs {qf:?}"
        );
        assert!((plan.sample(tf).v - qf[3]).abs() < 1e-12);
    }
}

#[test]
fn the_generated_plan_matches_the_engine() {
    let (qi, qf, tf, l) = ([1.0, -1.0, 1.2, 0.5], [-2.0, 3.0, 2.5, 1.0], 6.0, 0.8);
    let engine = FlatPlan::new("bicycle", qi, qf, tf, l).unwrap();
    let code = plan::BicycleFlatPlan {
        x_i: qi[0],
        y_i: qi[1],
        theta_i: qi[2],
        v_i: qi[3],
        x_f: qf[0],
        y_f: qf[1],
        theta_f: qf[2],
        v_f: qf[3],
        t_f: tf,
        l,
    };
    let c = code.coefficients();
    for k in 0..4 {
        assert!((c[k] - engine.a[k]).abs() < 1e-12 && (c[k + 4] - engine.b[k]).abs() < 1e-12);
    }
    for k in 0..=20 {
        let t = tf * k as f64 / 20.0;
        let want = engine.sample(t);
        let got = code.sample(t, 1.0);
        let want = [want.x, want.y, want.theta, want.v, want.input];
        for i in 0..5 {
            assert!(
                (got[i] - want[i]).abs() <= 1e-12 * want[i].abs().max(1.0),
                "t = {t}, {i}: {} vs {}",
                got[i],
                want[i]
            );
        }
    }
}

#[test]
fn generated_plans_are_up_to_date_and_emitted_by_the_program() {
    let text = denavit::mobile::flat_code::flat_source("bicycle").unwrap();
    let path = root().join("tests/generated/bicycle_flat_plan.rs");
    let old = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(old == text, "tests/generated/bicycle_flat_plan.rs is out of date: run `cargo run -- mobile flat --qi 0,0,0,1 --qf 1,0,0,1 --tf 1 --emit-rust tests/generated/bicycle_flat_plan.rs`");
    let dir = std::env::temp_dir().join(format!("denavit-flat-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("plan.rs");
    let (ok, _, err) = denavit(&[
        "mobile",
        "flat",
        "--qi",
        "0,0,0,1",
        "--qf",
        "1,0,0,1",
        "--tf",
        "1",
        "--emit-rust",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), text);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn flat_json_csv_and_stops() {
    let v = json(&[
        "mobile",
        "flat",
        "--qi",
        "0,0,0,1",
        "--qf",
        "4,3,0.5,2",
        "--tf",
        "5",
        "--l",
        "2",
    ]);
    assert_eq!(v["a"][0], 0.0);
    assert_eq!(v["a"][1], 1.0);
    assert_eq!(v["a"].as_array().unwrap().len(), 4);
    assert_eq!(v["b"].as_array().unwrap().len(), 4);
    assert_eq!(v["singular_times"], serde_json::json!([]));
    let (ok, out, err) = denavit(&[
        "mobile",
        "flat",
        "--qi",
        "0,0,0,1",
        "--qf",
        "4,3,0.5,2",
        "--tf",
        "5",
        "--samples",
        "10",
    ]);
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "t,x,y,theta,v,phi");
    assert_eq!(lines.len(), 12);
    let last: Vec<f64> = lines[11].split(',').map(|x| x.parse().unwrap()).collect();
    for (got, want) in last[1..5].iter().zip([4.0, 3.0, 0.5, 2.0]) {
        assert!((got - want).abs() < 1e-12);
    }
    // Out and back: a stop at t = 1, reported.
    let (ok, _, err) = denavit(&[
        "mobile",
        "flat",
        "--qi",
        "0,0,0,1",
        "--qf",
        "0,0,0,-1",
        "--tf",
        "2",
        "--samples",
        "4",
    ]);
    assert!(
        ok && err.contains("stops (v = 0) at t = 1") && err.contains("reverses"),
        "{err}"
    );
    let (ok, _, err) = denavit(&[
        "mobile", "flat", "--qi", "0,0,0", "--qf", "1,0,0,1", "--tf", "1",
    ]);
    assert!(!ok && err.contains("four comma-separated values"), "{err}");
}

#[test]
fn snapshots_of_exercises_3_and_4() {
    for (name, args) in [
        (
            "rolling_wheel",
            vec![
                "mobile",
                "constraints",
                "examples/mobile/rolling_wheel.toml",
            ],
        ),
        (
            "sliding_joint",
            vec![
                "mobile",
                "constraints",
                "examples/mobile/sliding_joint.toml",
            ],
        ),
        (
            "bicycle_constraints",
            vec!["mobile", "constraints", "--model", "bicycle"],
        ),
        (
            "flat_bicycle",
            vec![
                "mobile",
                "flat",
                "--qi",
                "0,0,0,1",
                "--qf",
                "4,3,0.5,2",
                "--tf",
                "5",
                "--l",
                "2",
            ],
        ),
        (
            "linearize_unicycle",
            vec!["mobile", "linearize", "--model", "unicycle"],
        ),
        (
            "linearize_bicycle",
            vec!["mobile", "linearize", "--model", "bicycle"],
        ),
    ] {
        for format in ["text", "latex"] {
            let mut a = args.clone();
            a.extend(["--format", format]);
            let (ok, out, err) = denavit(&a);
            assert!(ok, "{err}");
            snapshot_settings("seed", &format!("denavit {}", a.join(" ")))
                .bind(|| insta::assert_snapshot!(format!("exercise34_{name}_{format}"), out));
        }
    }
}

fn system(
    coords: &[&str],
    rows: &[Vec<denavit::expr::Expr>],
) -> denavit::mobile::constraints::Pfaffian {
    denavit::mobile::constraints::Pfaffian {
        name: "test".into(),
        coordinates: coords
            .iter()
            .map(|c| denavit::expr::Symbol::new(c))
            .collect(),
        rows: rows.to_vec(),
        inputs: Vec::new(),
    }
}

fn gradient(h: &str, coords: &[&str], factor: &str) -> Vec<denavit::expr::Expr> {
    let (h, mu) = (support::e(h), support::e(factor));
    coords
        .iter()
        .map(|c| mu * denavit::expr::diff(h, denavit::expr::Symbol::new(c)))
        .collect()
}

/// Constraints made as μ(q)·∇h(q) are holonomic whatever μ; with μ = 1 the integral is found and
/// its gradient is the row.
#[test]
fn gradients_are_holonomic_and_integrate() {
    let q = ["x", "y", "theta"];
    for h in [
        "x*y + sin(theta)",
        "x^2 - cos(theta)*y",
        "x*cos(theta) + y^3",
        "x + 2*y - 3*theta",
    ] {
        for mu in ["1", "2 + x^2", "cos(theta) + 3"] {
            let row = gradient(h, &q, mu);
            let a = denavit::mobile::constraints::analyse(&system(&q, std::slice::from_ref(&row)));
            assert!(a.holonomic, "{h} times {mu}");
            assert_eq!(a.accessibility_rank, 2, "{h} times {mu}");
            if mu == "1" {
                let found = a
                    .integrals
                    .first()
                    .unwrap_or_else(|| panic!("no integral for {h}"));
                for (c, r) in q.iter().zip(&row) {
                    let d = denavit::expr::diff(found.function, denavit::expr::Symbol::new(c));
                    assert!(
                        denavit::expr::equivalent(d * found.factor.recip(), *r)
                            || denavit::expr::equivalent(d, *r * found.factor),
                        "{h}"
                    );
                }
            }
        }
    }
    // Two holonomic constraints on four coordinates.
    let q = ["a", "b", "c", "d"];
    let rows = [
        gradient("a*b - c", &q, "1"),
        gradient("sin(a) + d*b", &q, "1 + c^2"),
    ];
    let an = denavit::mobile::constraints::analyse(&system(&q, &rows));
    assert!(an.holonomic);
    assert_eq!(an.accessibility_rank, 2);
}

#[test]
fn partial_and_higher_order_nonholonomy() {
    // The wheel plus a coordinate held fixed: rank 3 of 4, one constraint integrates.
    let e = support::e;
    let q = ["x", "y", "theta", "z"];
    let rows = vec![
        vec![e("sin(theta)"), e("-cos(theta)"), e("0"), e("0")],
        vec![e("0"), e("0"), e("0"), e("1")],
    ];
    let a = denavit::mobile::constraints::analyse(&system(&q, &rows));
    assert!(!a.holonomic);
    assert_eq!(a.accessibility_rank, 3);
    let text = denavit::output::mobile::constraints_text(&a);
    assert!(
        text.contains("partially nonholonomic: rank 3 of 4"),
        "{text}"
    );
    // The chained form x3' = x2 x1', x4' = x3 x1' needs brackets of depth 3.
    let q = ["x1", "x2", "x3", "x4"];
    let rows = vec![
        vec![e("x2"), e("0"), e("-1"), e("0")],
        vec![e("x3"), e("0"), e("0"), e("-1")],
    ];
    let a = denavit::mobile::constraints::analyse(&system(&q, &rows));
    assert!(!a.holonomic);
    assert_eq!(a.accessibility_rank, 4);
    let deepest = a
        .brackets
        .iter()
        .filter(|b| b.1)
        .map(|b| b.0.name.matches('[').count())
        .max();
    assert_eq!(deepest, Some(2));
    // A redundant row is reported and ignored.
    let rows = vec![
        vec![e("sin(theta)"), e("-cos(theta)"), e("0")],
        vec![e("2*sin(theta)"), e("-2*cos(theta)"), e("0")],
    ];
    let a = denavit::mobile::constraints::analyse(&system(&["x", "y", "theta"], &rows));
    assert_eq!(a.independent, vec![0]);
    assert_eq!(a.accessibility_rank, 3);
}

/// The unicycle's plan: ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω integrated from the recovered inputs.
#[test]
fn the_unicycle_lands_on_q_f() {
    let (qi, qf, tf) = ([0.5, 0.5, -0.4, 0.7], [3.0, -2.0, 1.0, 1.5], 3.0);
    let plan = FlatPlan::new("unicycle", qi, qf, tf, 1.0).unwrap();
    let f = |t: f64, s: [f64; 3]| {
        let u = plan.sample(t);
        [u.v * s[2].cos(), u.v * s[2].sin(), u.input]
    };
    let s = rk4(f, [qi[0], qi[1], qi[2]], tf, 4000);
    for i in 0..3 {
        assert!((s[i] - qf[i]).abs() < 1e-7, "{s:?} vs {qf:?}");
    }
}
