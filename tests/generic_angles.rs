//! Robots with generic angles (twists and offsets not multiples of π/2, prismatic joints with
//! θ ≠ 0, both conventions): their model against Pinocchio built from the same DH tables
//! (tests/data/reference/pin_generic.json), and their base parameters, whose closed-form grouping
//! is out of reach for the 6R arm: the numeric grouping gives Y·Π = τ to rounding with as many
//! parameters as the standard regressor's numeric rank.

mod support;

use denavit::dynamics::base::Grouping;
use denavit::Robot;
use nalgebra::DMatrix;
use serde_json::Value;
use support::{numbers, rel_err, root};

fn reference(robot: &str) -> Vec<Value> {
    let path = root().join("tests/data/reference/pin_generic.json");
    let text = std::fs::read_to_string(path).expect("reference data");
    let v: Value = serde_json::from_str(&text).expect("JSON");
    v[robot].as_array().expect("samples").clone()
}

/// The model of `tests/data/{file}.toml`, with `values` for its symbols, against the reference
/// samples of `name`.
fn check_against_pinocchio(name: &str, file: &str, grouping: Grouping, values: &[(&str, f64)]) {
    let robot = Robot::from_file(root().join(format!("tests/data/{file}.toml"))).expect("reads");
    let model = robot.dynamics().expect("derives");
    assert_eq!(model.grouping(), grouping, "{file}");
    let samples = reference(name);
    assert!(samples.len() >= 10);
    for (k, s) in samples.iter().enumerate() {
        let (q, qd, qdd) = (numbers(&s["q"]), numbers(&s["qd"]), numbers(&s["qdd"]));
        let n = model
            .evaluate(&q, &qd, &qdd, values)
            .expect("every symbol has a value");
        let what = format!("{file} sample {k}");
        // B is symmetric: nalgebra's column-major storage reads as the row-major reference.
        assert!(
            rel_err(n.mass_matrix.as_slice(), &numbers(&s["M"]), 1e-3) < 1e-10,
            "B, {what}"
        );
        assert!(
            rel_err(n.gravity.as_slice(), &numbers(&s["g"]), 1e-3) < 1e-10,
            "g, {what}"
        );
        let cqd = &n.coriolis_matrix * nalgebra::DVector::from_vec(qd.clone());
        assert!(
            rel_err(cqd.as_slice(), &numbers(&s["Cqd"]), 1e-3) < 1e-10,
            "C qd, {what}"
        );
        assert!(
            rel_err(n.tau.as_slice(), &numbers(&s["tau"]), 1e-3) < 1e-10,
            "tau, {what}"
        );
        let y_pi = &n.regressor * &n.base_parameters;
        assert!(
            rel_err(y_pi.as_slice(), n.tau.as_slice(), 1e-3) < 1e-11,
            "Y Pi, {what}: {}",
            rel_err(y_pi.as_slice(), n.tau.as_slice(), 1e-3)
        );
    }
}

#[test]
fn a_6r_arm_with_generic_twists_is_pinocchios_and_groups_numerically() {
    check_against_pinocchio("generic6", "generic6", Grouping::Numeric, &[]);
}

/// Symbolic lengths and a symbolic twist beside generic twists: the grouping coefficients are
/// fitted, polynomials in the lengths and ratios in the twist's cosine and sine; at the
/// reference's values the model is Pinocchio's, and at any other values Y·Π = τ to rounding, with
/// as many base parameters as the numeric rank.
#[test]
fn symbolic_lengths_and_twists_with_generic_twists_group_as_fitted_ratios() {
    let values = [("L", 0.4), ("L2", 0.25), ("al", 0.3)];
    check_against_pinocchio("generic6", "generic6_symbolic", Grouping::Numeric, &values);
    let robot = Robot::from_file(root().join("tests/data/generic6_symbolic.toml")).expect("reads");
    let model = robot.dynamics().expect("derives");
    let numeric = Robot::from_file(root().join("tests/data/generic6.toml")).expect("reads");
    assert_eq!(
        model.base_parameters().len(),
        support::standard_rank(&numeric)
    );
    let symbols: Vec<String> = denavit::expr::free_symbols(model.base_parameters().iter().copied())
        .iter()
        .map(|s| s.name().to_string())
        .collect();
    assert!(
        symbols.iter().any(|s| s == "L"),
        "Pi holds the length L: {symbols:?}"
    );
    for (k, (l, l2, al)) in [(1.3, 0.05, -1.0), (0.07, 2.5, 0.6), (-0.6, 0.9, 2.2)]
        .into_iter()
        .enumerate()
    {
        let (q, qd, qdd) = support::random_state(40 + k as u64, robot.dof());
        let n = model
            .evaluate(&q, &qd, &qdd, &[("L", l), ("L2", l2), ("al", al)])
            .expect("evaluates");
        let y_pi = &n.regressor * &n.base_parameters;
        assert!(
            rel_err(y_pi.as_slice(), n.tau.as_slice(), 1e-3) < 1e-9,
            "Y Pi at L = {l}, L2 = {l2}, al = {al}: {}",
            rel_err(y_pi.as_slice(), n.tau.as_slice(), 1e-3)
        );
    }
}

#[test]
fn mdh_prismatic_joints_with_theta_offsets_and_twists_are_pinocchios() {
    let robot = Robot::from_file(root().join("tests/data/generic_mdh5.toml")).expect("reads");
    let grouping = robot.dynamics().expect("derives").grouping();
    check_against_pinocchio("generic_mdh5", "generic_mdh5", grouping, &[]);
}

#[test]
fn the_base_parameter_count_is_the_numeric_rank() {
    for name in ["generic6", "generic_mdh5"] {
        let robot =
            Robot::from_file(root().join(format!("tests/data/{name}.toml"))).expect("reads");
        let model = robot.dynamics().expect("derives");
        let p = model.base_parameters().len();
        assert_eq!(p, support::standard_rank(&robot), "{name}");
        // The base columns are independent: Y stacked over states has full column rank.
        let mut rows = Vec::new();
        for k in 0..(2 * p).div_ceil(robot.dof()) + 2 {
            let (q, qd, qdd) = support::random_state(k as u64, robot.dof());
            let n = model.evaluate(&q, &qd, &qdd, &[]).expect("evaluates");
            for i in 0..robot.dof() {
                rows.push(n.regressor.row(i).iter().copied().collect::<Vec<f64>>());
            }
        }
        let y = DMatrix::from_fn(rows.len(), p, |i, j| rows[i][j]);
        let sv = y.singular_values();
        assert!(sv.min() > 1e-9 * sv.max(), "{name}: dependent base columns");
    }
}
