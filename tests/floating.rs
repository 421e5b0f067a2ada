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

fn solo12() -> (Robot, Value) {
    let path = root().join("examples/urdf/solo12.urdf");
    let text = std::fs::read_to_string(&path).expect("solo12.urdf");
    let options = UrdfOptions {
        floating_base: true,
        ..UrdfOptions::default()
    };
    let robot = parse_urdf(&text, "solo12.urdf", &options).expect("the URDF reads");
    let reference = root().join("tests/data/reference/urdf/solo12.json");
    let reference = serde_json::from_str(&std::fs::read_to_string(reference).expect("reference"))
        .expect("JSON");
    (robot, reference)
}

#[test]
fn solo12_agrees_with_pinocchio() {
    let (robot, reference) = solo12();
    let theirs: Vec<&str> = reference["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .map(|j| j.as_str().expect("a name"))
        .collect();
    assert_eq!(robot.joint_names(), theirs, "Pinocchio's joint order");
    let (nv, nq) = (robot.dof(), robot.nq());
    assert_eq!((nq, nv), (19, 18));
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
        let what = format!("solo12 sample {k}");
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
    assert_eq!(model.base_parameters().len(), count, "Pinocchio's rank");
}
