//! Kinematic trees: every algorithm over parents. On random trees (revolute and prismatic, DH
//! and MDH, generic angles, symbolic lengths, drives) Newton–Euler, the composite rigid body B and
//! the recursive C equal the Lagrange (Jacobian) model exactly, the recursive ∂τ/∂q (and its
//! form in vector lanes) the derivative of Newton–Euler's τ; B is positive definite and zero
//! between branches; Y·Π = τ, and the recursions on the base parameters' bodies give the same
//! ∂τ/∂q and C. The branched tests/data/tree5.toml against Pinocchio, and the TOML
//! `parent` key and its errors.
#![allow(clippy::needless_range_loop)]

mod support;

use denavit::dynamics::base::{LinearModel, Parameterisation};
use denavit::dynamics::base_newton_euler::base_parameter_bodies;
use denavit::dynamics::coriolis::{coriolis_matrix, coriolis_matrix_on};
use denavit::dynamics::rnea_derivatives::{
    tau_derivatives_in_lanes, tau_position_derivatives, tau_position_derivatives_with,
};
use denavit::dynamics::{crba::mass_matrix_crba, newton_euler::State};
use denavit::dynamics::{state_values, Dynamics, Options};
use denavit::error::ModelErrorKind;
use denavit::expr::{free_symbols, jacobian, Evaluator, Expr, Normalizer, Symbol};
use denavit::model::Robot;
use denavit::scalar::Trig;
use proptest::prelude::*;
use support::{data_robot, flat, numbers, random_state, random_tree, rel_err, root};

fn symbols(v: Vec<Symbol>) -> Vec<Expr> {
    v.into_iter().map(Expr::symbol).collect()
}

/// A fixed-base robot's joint state in symbols, one entry per joint (a mimic joint's from the
/// coordinate it follows).
struct Symbolic {
    q: Vec<Expr>,
    qd: Vec<Expr>,
    qdd: Vec<Expr>,
    trig: Vec<(Expr, Expr)>,
}

impl Symbolic {
    fn new(robot: &Robot) -> Self {
        let chain = robot.instance();
        let q = chain.joint_positions(&symbols(robot.q()));
        Symbolic {
            trig: Expr::cos_sin(&q),
            q,
            qd: chain.joint_rates(&symbols(robot.qd())),
            qdd: chain.joint_rates(&symbols(robot.qdd())),
        }
    }

    fn state(&self) -> State<'_, Expr> {
        State {
            q: &self.q,
            trig: &self.trig,
            qd: &self.qd,
            qdd: &self.qdd,
            base: None,
        }
    }
}

/// A matrix's entries, row by row, at the evaluator's values.
fn evaluate(ev: &mut Evaluator, m: &[Vec<Expr>]) -> Vec<f64> {
    m.iter()
        .flatten()
        .map(|e| ev.eval(*e).expect("bound"))
        .collect()
}

/// Whether joint a is joint b or on its path to the base.
fn on_path(robot: &Robot, a: usize, b: usize) -> bool {
    std::iter::successors(Some(b), |&k| robot.joints[k].parent).any(|k| k == a)
}

fn exact_checks(robot: &Robot) -> Result<(), TestCaseError> {
    let n = robot.dof();
    let d = Dynamics::derive(robot, Options::default());
    let symbolic = Symbolic::new(robot);
    let x = symbolic.state();
    let chain = robot.instance();
    let b = mass_matrix_crba(&chain, &x);
    let c = coriolis_matrix(&chain, &x);
    let ne = Dynamics::tau_newton_euler(robot, Options::default());
    let dq = tau_position_derivatives(&chain, &x).expect("a fixed base");
    let dq_exact = jacobian(&ne, &robot.q());
    let mut nf = Normalizer::new();
    // The same pairs carried four wrenches at a time along each path (the generated ∂τ's vector
    // form): [∂τ/∂q | 2C].
    let same = |e: &Expr| *e;
    let lanes = tau_derivatives_in_lanes(&chain, &chain.link_inertias(), &x, &same)
        .map(|(scalar, program)| program.evaluate(&scalar));
    prop_assert!(
        lanes.is_some() || chain.joints.iter().all(|j| j.parent.is_none()),
        "no lane program"
    );
    for i in 0..n {
        prop_assert!(nf.poly(ne[i] - d.tau[i]).is_zero(), "tau{}", i + 1);
        for j in 0..n {
            prop_assert!(
                nf.poly(dq[i][j] - dq_exact[i][j]).is_zero(),
                "dtau{}/dq{}",
                i + 1,
                j + 1
            );
            if let Some(lanes) = &lanes {
                prop_assert!(
                    nf.poly(lanes[i][j] - dq_exact[i][j]).is_zero(),
                    "dtau{}/dq{} in lanes",
                    i + 1,
                    j + 1
                );
                let two_c = d.coriolis_matrix[i][j] + d.coriolis_matrix[i][j];
                prop_assert!(
                    nf.poly(lanes[i][n + j] - two_c).is_zero(),
                    "2c{}{} in lanes",
                    i,
                    j
                );
            }
            prop_assert!(
                nf.poly(b[i][j] - d.mass_matrix[i][j]).is_zero(),
                "b{}{}",
                i,
                j
            );
            prop_assert!(
                nf.poly(c[i][j] - d.coriolis_matrix[i][j]).is_zero(),
                "c{}{}",
                i,
                j
            );
            if !on_path(robot, i, j) && !on_path(robot, j, i) {
                prop_assert!(
                    d.mass_matrix[i][j].is_zero() || nf.poly(d.mass_matrix[i][j]).is_zero(),
                    "b{}{} couples two branches",
                    i,
                    j
                );
            }
        }
    }
    Ok(())
}

fn numeric_checks(robot: &Robot, seed: u64) {
    let n = robot.dof();
    let values: Vec<(Symbol, f64)> = [("L", 0.35), ("M", 1.3)]
        .iter()
        .map(|(s, v)| (Symbol::new(s), *v))
        .collect();
    let d = Dynamics::derive(robot, Options::default());
    let linear = LinearModel::derive(robot, Options::default(), Parameterisation::File)
        .expect("base parameters");
    let (q, qd, qdd) = random_state(seed, n);
    let mut all = values.clone();
    all.extend(state_values(robot, &q, &qd, &qdd));
    let m = d.eval(&all).expect("bound");
    let b = nalgebra::DMatrix::from_fn(n, n, |i, j| m.mass_matrix[i][j]);
    assert!(
        b.clone().cholesky().is_some(),
        "B is not positive definite: {b}"
    );
    let mut ev = Evaluator::new(all.iter().copied());
    let pi = linear.parameter_values(&all).expect("bound");
    let y_pi: Vec<f64> = linear
        .regressor
        .iter()
        .map(|r| {
            r.iter()
                .zip(&pi)
                .map(|(y, p)| ev.eval(*y).expect("bound") * p)
                .sum()
        })
        .collect();
    assert!(
        rel_err(&y_pi, &m.tau, 1e-3) < 1e-9,
        "Y Pi: {y_pi:?} vs {:?}",
        m.tau
    );
    // ∂τ/∂q and C by the recursions on Khalil's bodies of the base parameters are the model's.
    let (bodies, _, _) = base_parameter_bodies(robot, &linear, &linear.parameters_in_file_values());
    let symbolic = Symbolic::new(robot);
    let x = symbolic.state();
    let chain = robot.instance();
    let same = |e: &Expr| *e;
    let on_links = tau_position_derivatives(&chain, &x).expect("a fixed base");
    let on_base = tau_position_derivatives_with(&chain, &bodies, &x, &same).expect("fixed");
    let c_on_base = coriolis_matrix_on(&chain, &bodies, &x, &same);
    let mut values = |m: &[Vec<Expr>]| evaluate(&mut ev, m);
    let (want, got) = (values(&on_links), values(&on_base));
    assert!(
        rel_err(&got, &want, 1e-3) < 1e-9,
        "dtau/dq on the base bodies"
    );
    let got = values(&c_on_base);
    assert!(
        rel_err(&got, &flat(&m.coriolis_matrix), 1e-3) < 1e-9,
        "C on the base bodies"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn random_trees_are_the_lagrange_model_exactly(seed in any::<u64>(), symbolic in any::<bool>()) {
        exact_checks(&random_tree(seed, 4, symbolic))?;
    }

    #[test]
    fn random_trees_are_positive_definite_and_linear_in_their_base_parameters(seed in any::<u64>(), symbolic in any::<bool>()) {
        // Symbolic lengths beside generic angles: in closed form when it is cheap, else fitted
        // as polynomials in L (an RPR chain with twists 1.1 and 0.3 and a symbolic L was beyond
        // the closed form; it failed this test before the fit).
        numeric_checks(&random_tree(seed, if symbolic { 4 } else { 5 }, symbolic), seed);
    }
}

/// The recursive ∂τ/∂q is Newton–Euler's τ differentiated, exactly, on the bundled robots: the
/// mimic gripper (7 joints on 4 coordinates, gathered), the Puma 560 (offsets, rotors), the
/// branched tree5 and the UR5 (URDF); on the base parameters' bodies to 1e-9 (numeric geometries
/// group numerically).
#[test]
fn recursive_dtau_dq_is_the_derivative_on_the_bundled_robots() {
    let robots = [
        Robot::from_file(root().join("tests/data/urdf/mimic_gripper.urdf")).expect("reads"),
        Robot::from_file(root().join("examples/puma560.toml")).expect("reads"),
        Robot::from_file(root().join("tests/data/tree5.toml")).expect("reads"),
        Robot::from_file(root().join("examples/urdf/ur5.urdf")).expect("reads"),
    ];
    for robot in &robots {
        let chain = robot.instance();
        let symbolic = Symbolic::new(robot);
        let x = symbolic.state();
        let want = jacobian(
            &Dynamics::tau_newton_euler(robot, Options::default()),
            &robot.q(),
        );
        let linear = LinearModel::derive(robot, Options::default(), Parameterisation::File)
            .expect("base parameters");
        let (bodies, _, _) =
            base_parameter_bodies(robot, &linear, &linear.parameters_in_file_values());
        let same = |e: &Expr| *e;
        let on_links = tau_position_derivatives(&chain, &x).expect("a fixed base");
        let on_base = tau_position_derivatives_with(&chain, &bodies, &x, &same).expect("fixed");
        assert_eq!(on_links.len(), robot.dof(), "{}", robot.name);
        let mut nf = Normalizer::new();
        for (i, row) in on_links.iter().enumerate() {
            for (k, e) in row.iter().enumerate() {
                assert!(
                    nf.poly(*e - want[i][k]).is_zero(),
                    "{}: dtau{}/dq{}",
                    robot.name,
                    i + 1,
                    k + 1
                );
            }
        }
        // The base parameters of a numeric geometry are grouped numerically (to 1e-12 or so).
        let n = robot.dof();
        let (sq, sqd, sqdd) = random_state(7, n);
        let mut all = state_values(robot, &sq, &sqd, &sqdd);
        // The file's own symbols (g, masses, lengths) at arbitrary values.
        let state: Vec<Symbol> = all.iter().map(|(s, _)| *s).collect();
        let constants = free_symbols(
            on_base
                .iter()
                .flatten()
                .chain(want.iter().flatten())
                .copied(),
        );
        for (k, s) in constants
            .into_iter()
            .filter(|s| !state.contains(s))
            .enumerate()
        {
            all.push((s, 0.7 + 0.1 * k as f64));
        }
        let mut ev = Evaluator::new(all);
        let mut values = |m: &[Vec<Expr>]| evaluate(&mut ev, m);
        let (want, got) = (values(&want), values(&on_base));
        assert!(
            rel_err(&got, &want, 1e-3) < 1e-9,
            "{} on the base parameters' bodies: {got:?} against {want:?}",
            robot.name
        );
        // The pairs in vector lanes on the same bodies (serial chains only).
        let lanes = tau_derivatives_in_lanes(&chain, &bodies, &x, &same);
        assert_eq!(lanes.is_some(), !chain.has_mimic(), "{}", robot.name);
        if let Some((scalar, program)) = lanes {
            let all = program.evaluate(&scalar);
            let dq: Vec<Vec<Expr>> = all.iter().map(|r| r[..n].to_vec()).collect();
            let got = values(&dq);
            assert!(
                rel_err(&got, &want, 1e-3) < 1e-9,
                "{} in lanes on the base parameters' bodies: {got:?} against {want:?}",
                robot.name
            );
        }
    }
}

#[test]
fn random_trees_branch() {
    // The generator makes trees, not only chains (else the tests above would prove nothing new).
    let branched = (0..64u64)
        .filter(|&s| !random_tree(s, 4, false).is_serial())
        .count();
    assert!(branched > 20, "{branched} of 64 random robots branch");
}

#[test]
fn tree5_is_pinocchios() {
    let mut robot = data_robot("tree5");
    assert!(!robot.is_serial());
    assert_eq!(
        robot.joints.iter().map(|j| j.parent).collect::<Vec<_>>(),
        [None, Some(0), Some(1), Some(0), Some(3)]
    );
    // Pinocchio's model is rigid: the same robot without its friction and rotor.
    for j in &mut robot.joints {
        (j.friction, j.rotor) = (None, None);
    }
    exact_checks(&robot).expect("exact");
    let d = Dynamics::derive(&robot, Options::default());
    let text = std::fs::read_to_string(root().join("tests/data/reference/pin_generic.json"))
        .expect("reference");
    let reference: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    for (k, s) in reference["tree5"]
        .as_array()
        .expect("samples")
        .iter()
        .enumerate()
    {
        let (q, qd, qdd) = (numbers(&s["q"]), numbers(&s["qd"]), numbers(&s["qdd"]));
        let mut values = vec![(Symbol::new("m3"), 0.9), (Symbol::new("g"), 9.81)];
        values.extend(state_values(&robot, &q, &qd, &qdd));
        let m = d.eval(&values).expect("bound");
        assert!(
            rel_err(&flat(&m.mass_matrix), &numbers(&s["M"]), 1e-3) < 1e-10,
            "B {k}"
        );
        assert!(
            rel_err(&m.gravity, &numbers(&s["g"]), 1e-3) < 1e-10,
            "g {k}"
        );
        assert!(
            rel_err(&m.tau, &numbers(&s["tau"]), 1e-3) < 1e-10,
            "tau {k}"
        );
        let cqd: Vec<f64> = m
            .coriolis_matrix
            .iter()
            .map(|r| r.iter().zip(&qd).map(|(c, v)| c * v).sum())
            .collect();
        assert!(rel_err(&cqd, &numbers(&s["Cqd"]), 1e-3) < 1e-10, "C qd {k}");
    }
}

fn parse_err(source: &str) -> denavit::model::ModelError {
    denavit::model::parse_robot(source, "tree.toml").expect_err("a mistake")
}

const TWO_JOINTS: &str = r#"name = "t"
gravity = [0, 0, -9.81]
[[joint]]
type = "revolute"
name = "shoulder"
mass = 1
[[joint]]
type = "revolute"
name = "elbow"
PARENT
mass = 1
"#;

#[test]
fn parent_names_an_earlier_joint() {
    let e = parse_err(&TWO_JOINTS.replace("PARENT", "parent = \"sholder\""));
    assert_eq!(
        e.kind,
        ModelErrorKind::UnknownJoint {
            name: "sholder".into(),
            suggestion: Some("shoulder".into())
        }
    );
    assert_eq!((e.line(), e.key()), (10, "joint[2].parent"));
    let e = parse_err(&TWO_JOINTS.replace("PARENT", "parent = \"elbow\""));
    assert_eq!(
        e.kind,
        ModelErrorKind::ParentNotBefore {
            name: "elbow".into(),
            joint: 2
        }
    );
    let e = parse_err(&TWO_JOINTS.replace("PARENT", "parent = 1"));
    assert!(matches!(e.kind, ModelErrorKind::WrongType { .. }), "{e}");
    let ok =
        denavit::model::parse_robot(&TWO_JOINTS.replace("PARENT", "parent = \"shoulder\""), "t")
            .expect("a chain written with its parent");
    assert!(ok.is_serial());
}
