//! Floating-base robots (a free-flyer root joint, Pinocchio's conventions) against Pinocchio:
//! Solo-12 (tests/data/reference/urdf/solo12.json, Pinocchio 4.1.0 with `JointModelFreeFlyer`):
//! B, g, C q̇ and τ at the reference states, joints matched by name; and the model's own
//! cross-checks: Lagrange's C (Christoffel symbols over the joints plus the base's Euler terms)
//! against Newton–Euler, Ḃ − 2C skew-symmetric, Y·Π = τ.

mod support;

use denavit::model::urdf::{parse_urdf, UrdfOptions};
use denavit::Robot;
use serde_json::Value;
use support::{numbers, rel_err, root};

/// A URDF read with `--floating-base`, and its reference (tests/data/reference/urdf/`reference`).
fn floating(file: &str, reference: &str) -> (Robot, Value) {
    let path = root().join(file);
    let text = std::fs::read_to_string(&path).expect("the URDF");
    let options = UrdfOptions {
        floating_base: true,
        ..UrdfOptions::default()
    };
    let robot = parse_urdf(&text, file, &options).expect("the URDF reads");
    let reference = root().join("tests/data/reference/urdf").join(reference);
    let reference = serde_json::from_str(&std::fs::read_to_string(reference).expect("reference"))
        .expect("JSON");
    (robot, reference)
}

fn solo12() -> (Robot, Value) {
    floating("examples/urdf/solo12.urdf", "solo12.json")
}

/// B, g, C q̇, τ and Y·Π at the reference's states, and the base-parameter count.
fn agrees_with_pinocchio(robot: &Robot, reference: &Value) {
    let theirs: Vec<&str> = reference["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .map(|j| j.as_str().expect("a name"))
        .collect();
    assert_eq!(robot.joint_names(), theirs, "Pinocchio's joint order");
    let (nv, nq) = (robot.dof(), robot.nq());
    assert_eq!(
        (Some(nq as u64), Some(nv as u64)),
        (reference["nq"].as_u64(), reference["nv"].as_u64())
    );
    let model = robot.dynamics().expect("the model");
    for (k, s) in reference["samples"]
        .as_array()
        .expect("samples")
        .iter()
        .enumerate()
    {
        let (q, qd, qdd) = (numbers(&s["q"]), numbers(&s["qd"]), numbers(&s["qdd"]));
        let x = model.evaluate(&q, &qd, &qdd, &[]).expect("numbers");
        let c_qd = &x.coriolis_matrix * nalgebra::DVector::from_vec(qd.clone());
        let b: Vec<f64> = x.mass_matrix.transpose().iter().copied().collect();
        let what = format!("{} sample {k}", robot.name);
        for (label, mine, theirs) in [
            ("B", b, numbers(&s["M"])),
            ("g", x.gravity.iter().copied().collect(), numbers(&s["g"])),
            ("C qd", c_qd.iter().copied().collect(), numbers(&s["Cqd"])),
            ("tau", x.tau.iter().copied().collect(), numbers(&s["tau"])),
        ] {
            let err = rel_err(&mine, &theirs, 1.0);
            assert!(err < 1e-9, "{what}: {label} differs by {err:e}");
        }
        let y_pi = &x.regressor * &x.base_parameters;
        let err = rel_err(y_pi.as_slice(), x.tau.as_slice(), 1.0);
        assert!(err < 1e-9, "{what}: Y·Π differs from τ by {err:e}");
    }
    let count = reference["base_parameter_count"].as_u64().expect("a count") as usize;
    assert_eq!(
        model.base_parameter_names().len(),
        count,
        "{}: Pinocchio's rank",
        robot.name
    );
}

#[test]
fn solo12_agrees_with_pinocchio() {
    let (robot, reference) = solo12();
    assert_eq!((robot.nq(), robot.dof()), (19, 18));
    agrees_with_pinocchio(&robot, &reference);
}

/// The mimic gripper on a free flyer (its reference from Pinocchio's mimic model): 4 of its 7
/// joints are coordinates. Without the file's friction, which Pinocchio leaves out.
#[test]
fn a_floating_robot_with_mimic_joints_agrees_with_pinocchio() {
    let (mut robot, reference) = floating(
        "tests/data/urdf/mimic_gripper.urdf",
        "mimic_gripper_floating.json",
    );
    for j in &mut robot.joints {
        j.friction = None;
    }
    assert_eq!((robot.nq(), robot.dof(), robot.joints.len()), (11, 10, 7));
    agrees_with_pinocchio(&robot, &reference);
    cross_checks(&robot, 2);
}

/// A URDF whose own root joint is `floating` (the world link, then the free flyer) is the same
/// robot as the file without it read with `--floating-base`.
#[test]
fn a_floating_root_joint_in_the_file_is_the_free_flyer() {
    let (robot, reference) = solo12();
    let text = std::fs::read_to_string(root().join("examples/urdf/solo12.urdf")).unwrap();
    let at = text.find("<link").expect("a link");
    let own = format!(
        "{}<link name=\"world\"/>\n<joint name=\"root\" type=\"floating\">\n<parent link=\"world\"/>\n<child link=\"base_link\"/>\n</joint>\n{}",
        &text[..at],
        &text[at..]
    );
    let theirs = parse_urdf(&own, "own_root.urdf", &UrdfOptions::default()).expect("reads");
    assert_eq!(theirs.joint_names(), robot.joint_names());
    assert_eq!(
        theirs.floating.as_ref().map(|b| b.name.as_str()),
        Some("base_link")
    );
    let (a, b) = (robot.dynamics().unwrap(), theirs.dynamics().unwrap());
    let s = &reference["samples"][3];
    let (q, qd, qdd) = (numbers(&s["q"]), numbers(&s["qd"]), numbers(&s["qdd"]));
    let (x, y) = (
        a.evaluate(&q, &qd, &qdd, &[]).unwrap(),
        b.evaluate(&q, &qd, &qdd, &[]).unwrap(),
    );
    assert!((&x.tau - &y.tau).amax() < 1e-12 * x.tau.amax());
    assert!((&x.mass_matrix - &y.mass_matrix).amax() < 1e-12);
}

/// Robots on a floating base the references do not cover: a TOML arm (`base = "floating"`, its
/// body in `[base_link]`, a prismatic joint and a tilted axis), a 30-joint humanoid URDF and an
/// ANYmal-like quadruped URDF (hips turned by π and tilted, fixed feet and an IMU link, full
/// inertia tensors; checked against Pinocchio by `../shared/bench/speed_all.sh`) read with
/// `--floating-base`.
#[test]
fn other_floating_robots_pass_the_cross_checks() {
    cross_checks(&support::data_robot("floating_arm"), 3);
    let options = UrdfOptions {
        floating_base: true,
        ..UrdfOptions::default()
    };
    for (file, (nq, nv), states) in [
        ("humanoid30.urdf", (37, 36), 1),
        ("quadruped18.urdf", (19, 18), 2),
    ] {
        let text = std::fs::read_to_string(root().join("tests/data/urdf").join(file)).unwrap();
        let robot = parse_urdf(&text, file, &options).expect("reads");
        assert_eq!((robot.nq(), robot.dof()), (nq, nv), "{file}");
        cross_checks(&robot, states);
    }
}

/// The energies of a floating-base robot: the power balance d(T + U)/dt = vᵀτ (rigid terms), with
/// dT/dt = Σ_j ∂T/∂q_j q̇_j + ∂T/∂v·v̇ (T does not depend on the base's pose) and dU/dt the tangent
/// derivative of U times v; and ∂U/∂δ = g in the tangent space. Then y_T·Π = T and y_U·Π = U
/// (no standard parameter of a floating robot is invisible to τ, so U₀ = 0).
#[test]
fn floating_energies_balance_the_power() {
    use denavit::dynamics::energy::{
        kinetic_energy_regressor, potential_energy_regressor, robot_energies,
    };
    use denavit::dynamics::{inverse_dynamics, Dynamics, Options, Terms};
    use denavit::expr::{jacobian, Evaluator};
    let robot = support::data_robot("floating_arm");
    let (nq, nv, joints) = (robot.nq(), robot.dof(), robot.joints.len());
    let d = Dynamics::derive(&robot, Options::default());
    let (t, u) = robot_energies(&robot, &d.mass_matrix);
    let dt_dq = jacobian(&[t], &robot.joint_q()).remove(0);
    let dt_dv = jacobian(&[t], &robot.qd()).remove(0);
    let du = denavit::dynamics::floating::tangent_jacobian(&robot, &[u]).remove(0);
    let linear = denavit::dynamics::base::LinearModel::derive(
        &robot,
        Options::default(),
        denavit::dynamics::base::Parameterisation::File,
    )
    .expect("the base parameters");
    let (y_t, y_u) = (
        kinetic_energy_regressor(&robot, &linear),
        potential_energy_regressor(&robot, &linear),
    );
    let pi = linear.parameters_in_file_values();
    let chain = robot.instance_f64(&[]).expect("numeric");
    for seed in 0..4 {
        let (mut q, qd, qdd) = support::random_state(70 + seed, nq);
        let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
        q[3..7].iter_mut().for_each(|x| *x /= norm);
        let (qd, qdd) = (qd[..nv].to_vec(), qdd[..nv].to_vec());
        let mut ev = Evaluator::new(denavit::dynamics::state_values(&robot, &q, &qd, &qdd));
        let mut value = |e| ev.eval(e).expect("a number");
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let dt_dq: Vec<f64> = dt_dq.iter().map(|e| value(*e)).collect();
        let dt_dv: Vec<f64> = dt_dv.iter().map(|e| value(*e)).collect();
        let du: Vec<f64> = du.iter().map(|e| value(*e)).collect();
        let power = dot(&dt_dq, &qd[nv - joints..]) + dot(&dt_dv, &qdd) + dot(&du, &qd);
        let tau = inverse_dynamics(&chain, &q, &qd, &qdd, Terms::RIGID);
        let err = rel_err(&[power], &[dot(&qd, &tau)], 1.0);
        assert!(err < 1e-10, "state {seed}: d(T + U)/dt − vᵀτ by {err:e}");
        let zero = vec![0.0; nv];
        let g = inverse_dynamics(&chain, &q, &zero, &zero, Terms::RIGID);
        let err = rel_err(&du, &g, 1.0);
        assert!(err < 1e-10, "state {seed}: ∂U/∂δ − g by {err:e}");
        let pi: Vec<f64> = pi.iter().map(|e| value(*e)).collect();
        let y_t: Vec<f64> = y_t.iter().map(|e| value(*e)).collect();
        let y_u: Vec<f64> = y_u.iter().map(|e| value(*e)).collect();
        let (t, u) = (value(t), value(u));
        let err = rel_err(&[dot(&y_t, &pi), dot(&y_u, &pi)], &[t, u], 1.0);
        assert!(
            err < 1e-10,
            "state {seed}: y_T·Π, y_U·Π against T, U by {err:e}"
        );
    }
}

/// `derive --only energy` of a floating robot prints T, U and their regressors, each an
/// expression in the base's velocity and pose (the quaternion) and the joints.
#[test]
fn derive_prints_the_energies_of_a_floating_base() {
    let out = support::json(&["derive", "tests/data/floating_arm.toml", "--only", "energy"]);
    for key in ["T", "U", "Y_T", "Y_U"] {
        assert!(out.get(key).is_some(), "{key} in {out}");
    }
    let t = out["T"].as_str().expect("text");
    let u = out["U"].as_str().expect("text");
    assert!(t.contains("base_wx") && t.contains("reach"), "{t}");
    assert!(u.contains("base_qx") && u.contains("base_z"), "{u}");
}

/// B symmetric positive definite, C v equal to Newton–Euler's velocity terms, τ to Newton–Euler,
/// Y·Π = τ, Ḃ − 2C skew (Ḃ by differentiating B along the joint rates), forward dynamics
/// against the inverse, and the base parameters numbering the regressor's rank.
fn cross_checks(robot: &Robot, states: u64) {
    use denavit::dynamics::{inverse_dynamics, Terms};
    let (nq, nv) = (robot.nq(), robot.dof());
    let model = robot.dynamics().expect("the model");
    let chain = robot.instance_f64(&[]).expect("numeric");
    let name = &robot.name;
    for seed in 0..states {
        let (mut q, qd, qdd) = support::random_state(40 + seed, nq);
        let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
        q[3..7].iter_mut().for_each(|x| *x /= norm);
        let (qd, qdd) = (qd[..nv].to_vec(), qdd[..nv].to_vec());
        let x = model.evaluate(&q, &qd, &qdd, &[]).expect("numbers");
        let b = &x.mass_matrix;
        assert!((b - b.transpose()).amax() < 1e-12, "{name}");
        assert!(
            b.clone().cholesky().is_some(),
            "{name}: B positive definite"
        );
        let zero = vec![0.0; nv];
        let velocity = Terms {
            gravity: false,
            drives: false,
        };
        let ne = inverse_dynamics(&chain, &q, &qd, &zero, velocity);
        let c_qd = &x.coriolis_matrix * nalgebra::DVector::from_vec(qd.clone());
        let err = rel_err(c_qd.as_slice(), &ne, 1.0);
        assert!(err < 1e-11, "{name}: C v against Newton–Euler by {err:e}");
        let tau = inverse_dynamics(&chain, &q, &qd, &qdd, Terms::ALL);
        let err = rel_err(x.tau.as_slice(), &tau, 1.0);
        assert!(err < 1e-11, "{name}: τ against Newton–Euler by {err:e}");
        let y_pi = &x.regressor * &x.base_parameters;
        let err = rel_err(y_pi.as_slice(), &tau, 1.0);
        assert!(err < 1e-11, "{name}: Y·Π − τ by {err:e}");
        // Forward dynamics: B q̈ = τ − (C q̇ + g).
        let bias = inverse_dynamics(&chain, &q, &qd, &zero, Terms::ALL);
        let rhs = nalgebra::DVector::from_iterator(nv, tau.iter().zip(&bias).map(|(t, h)| t - h));
        let forward = b.clone().cholesky().expect("SPD").solve(&rhs);
        let err = rel_err(forward.as_slice(), &qdd, 1.0);
        assert!(err < 1e-9, "{name}: forward dynamics by {err:e}");
        // Ḃ by central differences along the joint rates.
        let h = 1e-6;
        let joints = robot.joint_dof();
        let at = |s: f64| {
            let mut p = q.clone();
            for j in 0..joints {
                p[7 + j] += s * qd[6 + j];
            }
            model.evaluate(&p, &qd, &qdd, &[]).unwrap().mass_matrix
        };
        let n = (at(h) - at(-h)) / (2.0 * h) - 2.0 * &x.coriolis_matrix;
        let skew = (&n + n.transpose()).amax() / n.amax();
        assert!(skew < 1e-7, "{name}: Ḃ − 2C not skew: {skew:e}");
    }
    // The names: the count without expanding the model into its normal form.
    let p = model.base_parameter_names().len();
    assert_eq!(p, support::standard_rank(robot), "{name}");
}

/// `eval --floating-base` on the command line: nq, nv and the joints, and at a reference state
/// B, τ, the tangent-space ∂τ/∂q, ∂τ/∂q̇ and the forward dynamics as Pinocchio has them, and
/// Y_ref at the reference v_r = v is Y; q with nv values is refused.
#[test]
fn eval_on_the_command_line() {
    let (_, reference) = solo12();
    let s = &reference["samples"][5];
    let list = |key: &str| -> String {
        numbers(&s[key])
            .iter()
            .map(|x| format!("{x:?}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let file = root().join("examples/urdf/solo12.urdf");
    let file = file.to_str().expect("a path");
    let (q, qd, qdd, tau) = (list("q"), list("qd"), list("qdd"), list("tau_in"));
    let (ok, out, err) = support::denavit(&[
        "eval",
        file,
        "--floating-base",
        "--q",
        &q,
        "--qd",
        &qd,
        "--qdd",
        &qdd,
        "--derivatives",
        "--tau",
        &tau,
        "--qd-ref",
        &qd,
        "--qdd-ref",
        &qdd,
    ]);
    assert!(ok, "{err}");
    let out: Value = serde_json::from_str(&out).expect("one JSON object");
    // The Slotine–Li regressor at the reference v_r = v, v̇_r = v̇ is Y.
    let err = rel_err(&numbers(&out["Y_ref"]), &numbers(&out["Y"]), 1.0);
    assert!(
        err < 1e-12 && !numbers(&out["Y"]).is_empty(),
        "Y_ref against Y: {err:e}"
    );
    assert_eq!(
        (out["nq"].as_u64(), out["nv"].as_u64()),
        (Some(19), Some(18))
    );
    assert_eq!(out["joints"], reference["joints"]);
    for (ours, theirs) in [
        ("B", "M"),
        ("tau", "tau"),
        ("dtau_dq", "dtau_dq"),
        ("dtau_dqd", "dtau_dqd"),
        ("qdd_forward", "qdd_forward"),
    ] {
        let err = rel_err(&numbers(&out[ours]), &numbers(&s[theirs]), 1.0);
        assert!(
            err < 1e-9,
            "{ours} differs from Pinocchio's {theirs} by {err:e}"
        );
    }
    let short = list("qd");
    let (ok, _, err) = support::denavit(&["eval", file, "--floating-base", "--q", &short]);
    assert!(!ok && err.contains("--q has 18 values"), "{err}");
}

/// The TOML file's base keys: a wrong `base` and a `[base_link]` without a floating base are
/// errors at their keys; `[base_link]` takes the body keys only.
#[test]
fn toml_base_errors_are_located() {
    let arm =
        "name = \"a\"\ngravity = [0, 0, -9.81]\n{BASE}\n[[joint]]\ntype = \"revolute\"\nmass = 1\n";
    let error =
        |base: &str| Robot::from_toml_str(&arm.replace("{BASE}", base)).expect_err("an error");
    let e = error("base = \"flying\"");
    assert_eq!(
        e.location().and_then(|l| l.key.as_deref()),
        Some("base"),
        "{e}"
    );
    assert!(e.to_string().contains("floating"), "{e}");
    let e = error("[base_link]\nmass = 2\n");
    assert!(e.to_string().contains("base = \"floating\""), "{e}");
    let e = error("base = \"floating\"\n[base_link]\nmass = 2\nmas = 3\n");
    assert_eq!(
        e.location().and_then(|l| l.key.as_deref()),
        Some("base_link.mas"),
        "{e}"
    );
    let ok = Robot::from_toml_str(
        &arm.replace("{BASE}", "base = \"floating\"\n[base_link]\nmass = 2\n"),
    )
    .expect("reads");
    assert_eq!((ok.nq(), ok.dof()), (8, 7));
}
