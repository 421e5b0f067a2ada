//! Agreement with the reference data of tests/data (the Robotics Toolbox for Python, cross-checked
//! with Pinocchio): B, g, C·q̇ and τ at 20 random states, to 1e-10 relative, for the symbolic
//! model (evaluated) and for the numeric Newton–Euler instance; with and without drives.
#![allow(clippy::needless_range_loop)]

mod support;

use denavit::dynamics::{
    inverse_dynamics, mass_matrix_rnea, state_values, Dynamics, Options, Terms,
};
use denavit::model::Robot;
use serde_json::Value;
use support::{data_robot, example, flat, rel_err, root};

const TOL: f64 = 1e-10;

fn samples(file: &str, set: &str) -> Vec<Value> {
    let text =
        std::fs::read_to_string(root().join("tests/data").join(file)).expect("reference data");
    let v: Value = serde_json::from_str(&text).expect("reference JSON");
    v[set].as_array().expect("samples").clone()
}

fn vec_of(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn mat_of(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("rows")
        .iter()
        .flat_map(vec_of)
        .collect()
}

fn mat_vec(m: &[Vec<f64>], v: &[f64]) -> Vec<f64> {
    m.iter()
        .map(|r| r.iter().zip(v).map(|(a, b)| a * b).sum())
        .collect()
}

fn check(robot: &Robot, file: &str, set: &str) {
    let d = Dynamics::derive(robot, Options::default());
    let chain = robot.instance_f64(&[]).expect("numeric robot");
    let terms = if set == "samples_rigid" {
        Terms::RIGID
    } else {
        Terms::ALL
    };
    for (k, s) in samples(file, set).iter().enumerate() {
        let (q, qd, qdd) = (vec_of(&s["q"]), vec_of(&s["qd"]), vec_of(&s["qdd"]));
        let m = d
            .eval(&state_values(robot, &q, &qd, &qdd))
            .expect("all symbols bound");
        let what = format!("{file} {set} sample {k}");
        assert!(
            rel_err(&flat(&m.mass_matrix), &mat_of(&s["M"]), 1e-3) < TOL,
            "B, {what}"
        );
        assert!(
            rel_err(&m.gravity, &vec_of(&s["g"]), 1e-3) < TOL,
            "g, {what}"
        );
        let cqd = mat_vec(&m.coriolis_matrix, &qd);
        assert!(
            rel_err(&cqd, &vec_of(&s["Cqd"]), 1e-3) < TOL,
            "C qd, {what}"
        );
        let tau_ref = vec_of(&s["tau"]);
        assert!(
            rel_err(&m.tau, &tau_ref, 1e-3) < TOL,
            "tau, {what}: {:?} vs {:?}",
            m.tau,
            tau_ref
        );
        // The numeric Newton–Euler instance, an independent path to the same numbers.
        let ne = inverse_dynamics(&chain, &q, &qd, &qdd, terms);
        assert!(
            rel_err(&ne, &tau_ref, 1e-3) < TOL,
            "Newton-Euler tau, {what}"
        );
        let b = mass_matrix_rnea(&chain, &q);
        assert!(
            rel_err(&flat(&b), &mat_of(&s["M"]), 1e-3) < TOL,
            "Newton-Euler B, {what}"
        );
        if let Some(f) = s.get("friction") {
            // RTB's friction(q̇) is the torque friction exerts, the negative of ours.
            let ours: Vec<f64> = d
                .friction
                .iter()
                .map(|e| {
                    let mut ev = denavit::expr::Evaluator::new(state_values(robot, &q, &qd, &qdd));
                    -ev.eval(*e).expect("bound")
                })
                .collect();
            assert!(rel_err(&ours, &vec_of(f), 1e-3) < TOL, "friction, {what}");
        }
    }
}

#[test]
fn puma560_rigid() {
    check(&example("puma560").1, "rtb_puma560.json", "samples_rigid");
}

#[test]
fn puma560_with_motor_inertia_and_friction() {
    check(
        &data_robot("puma560_drives"),
        "rtb_puma560.json",
        "samples_motor_and_friction_on",
    );
}

#[test]
fn panda_rigid() {
    check(&example("panda").1, "rtb_panda.json", "samples_rigid");
}

#[test]
fn panda_defaults_equal_rigid() {
    check(
        &example("panda").1,
        "rtb_panda.json",
        "samples_motor_and_friction_on",
    );
}
