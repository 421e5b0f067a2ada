//! URDF robots against Pinocchio (tests/data/reference/urdf/, made by Pinocchio 4.1.0 from the same
//! files): B, g, C q̇ and τ at the reference states, joints matched by name, and the base-parameter
//! count against the rank Pinocchio's regressor gives. τ here has the URDF's `<dynamics damping
//! friction>` terms, which Pinocchio leaves out: they are read from the file independently and
//! added to the reference.

mod support;

use denavit::Robot;
use serde_json::Value;
use support::{joint_friction, numbers, rel_err, root};

struct Case {
    /// The robot file (a URDF, or a TOML file of the same robot).
    urdf: std::path::PathBuf,
    reference: Value,
}

fn case(dir: &str, name: &str) -> Case {
    let reference = root().join(format!("tests/data/reference/urdf/{name}.json"));
    Case {
        urdf: root().join(format!("{dir}/{name}.urdf")),
        reference: serde_json::from_str(&std::fs::read_to_string(reference).expect("reference"))
            .expect("JSON"),
    }
}

const FIXED_BASE: &[(&str, &str)] = &[
    ("examples/urdf", "ur5"),
    ("examples/urdf", "panda"),
    ("examples/urdf", "allegro_right_hand"),
    ("examples/urdf", "double_pendulum_continuous"),
    ("tests/data/urdf", "tilted_tree"),
    ("tests/data/urdf", "mimic_gripper"),
];

fn check_against_pinocchio(c: &Case) {
    let robot = Robot::from_file(&c.urdf).expect("the URDF reads");
    let ours = robot.joint_names();
    let theirs: Vec<&str> = c.reference["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .map(|j| j.as_str().expect("a name"))
        .collect();
    let n = theirs.len();
    assert_eq!(robot.dof(), n, "{}", c.urdf.display());
    // Pinocchio's joint i is our joint perm[i].
    let perm: Vec<usize> = theirs
        .iter()
        .map(|t| ours.iter().position(|o| o == t).expect("the same joints"))
        .collect();
    let text = std::fs::read_to_string(&c.urdf).expect("readable");
    let friction = if text.trim_start().starts_with('<') {
        joint_friction(&text)
    } else {
        theirs.iter().map(|j| (j.to_string(), (0.0, 0.0))).collect()
    };
    let model = robot.dynamics().expect("the model");
    for (k, s) in c.reference["samples"]
        .as_array()
        .expect("samples")
        .iter()
        .enumerate()
    {
        let (q_ref, qd_ref, qdd_ref) = (numbers(&s["q"]), numbers(&s["qd"]), numbers(&s["qdd"]));
        let mut q = vec![0.0; n];
        let (mut qd, mut qdd) = (q.clone(), q.clone());
        for i in 0..n {
            q[perm[i]] = q_ref[i];
            qd[perm[i]] = qd_ref[i];
            qdd[perm[i]] = qdd_ref[i];
        }
        let x = model.evaluate(&q, &qd, &qdd, &[]).expect("numbers");
        let c_qd = &x.coriolis_matrix * nalgebra::DVector::from_vec(qd.clone());
        let b: Vec<f64> = (0..n * n)
            .map(|ij| x.mass_matrix[(perm[ij / n], perm[ij % n])])
            .collect();
        let g: Vec<f64> = (0..n).map(|i| x.gravity[perm[i]]).collect();
        let cqd: Vec<f64> = (0..n).map(|i| c_qd[perm[i]]).collect();
        let tau: Vec<f64> = (0..n).map(|i| x.tau[perm[i]]).collect();
        let tau_ref: Vec<f64> = numbers(&s["tau"])
            .iter()
            .zip(&theirs)
            .zip(&qd_ref)
            .map(|((t, name), v)| {
                let (fv, fc) = friction[*name];
                t + fv * v + fc * v.signum()
            })
            .collect();
        let what = format!("{} sample {k}", c.urdf.display());
        for (label, mine, reference) in [
            ("B", b, numbers(&s["M"])),
            ("g", g, numbers(&s["g"])),
            ("C qd", cqd, numbers(&s["Cqd"])),
            ("tau", tau, tau_ref),
        ] {
            let err = rel_err(&mine, &reference, 1.0);
            assert!(err < 1e-9, "{what}: {label} differs by {err:e}");
        }
    }
}

#[test]
fn fixed_base_urdf_robots_agree_with_pinocchio() {
    for (dir, name) in FIXED_BASE {
        check_against_pinocchio(&case(dir, name));
    }
}

/// The UR5 written in TOML with `origin` and `axis` (tests/data/ur5_origin.toml) is the URDF's
/// robot: Pinocchio's dynamics of the URDF hold for it.
#[test]
fn a_toml_robot_with_origins_and_axes_agrees_with_pinocchio() {
    let mut c = case("examples/urdf", "ur5");
    c.urdf = root().join("tests/data/ur5_origin.toml");
    check_against_pinocchio(&c);
}

#[test]
fn joints_come_in_pinocchios_order() {
    let hand = Robot::from_file(root().join("examples/urdf/allegro_right_hand.urdf")).unwrap();
    let fingers: Vec<&str> = hand.joint_names().iter().step_by(4).copied().collect();
    assert_eq!(
        fingers,
        ["joint_0.0", "joint_12.0", "joint_4.0", "joint_8.0"]
    );
    // The tree: each finger's first joint hangs from the palm, the others from the one before.
    let parents: Vec<Option<usize>> = hand.joints.iter().map(|j| j.parent).collect();
    for f in 0..4 {
        assert_eq!(parents[4 * f], None);
        for k in 1..4 {
            assert_eq!(parents[4 * f + k], Some(4 * f + k - 1));
        }
    }
}

/// The base-parameter count is the rank of Pinocchio's regressor, plus Fv and Fc of each joint
/// with friction (a non-zero coefficient in `<dynamics>`; Pinocchio has no friction), and the
/// rank of the standard regressor found numerically.
#[test]
fn base_parameter_counts_equal_pinocchios_rank() {
    for (dir, name) in FIXED_BASE {
        let c = case(dir, name);
        let robot = Robot::from_file(&c.urdf).unwrap();
        let friction = joint_friction(&std::fs::read_to_string(&c.urdf).unwrap());
        let columns: usize = robot
            .joint_names()
            .iter()
            .map(|j| {
                let (fv, fc) = friction[*j];
                2 * usize::from(fv != 0.0 || fc != 0.0)
            })
            .sum();
        let rank = c.reference["base_parameter_count"].as_u64().unwrap() as usize;
        let model = robot.dynamics().unwrap();
        assert_eq!(model.base_parameters().len(), rank + columns, "{name}");
        assert_eq!(support::standard_rank(&robot), rank + columns, "{name}");
    }
}

#[test]
fn right_angles_are_exact_and_the_model_is_symbolic_where_it_should_be() {
    // The UR5 writes π/2 as 1.57079632679: read as π/2, so B has no sin(1.57079632679); with
    // no snapping it has.
    use denavit::model::urdf::{parse_urdf, UrdfOptions};
    let text = std::fs::read_to_string(root().join("examples/urdf/ur5.urdf")).unwrap();
    let b_text = |snap: f64| {
        let robot = parse_urdf(
            &text,
            "ur5.urdf",
            &UrdfOptions {
                snap,
                ..UrdfOptions::default()
            },
        )
        .unwrap();
        let model = robot.dynamics().unwrap();
        let b: Vec<String> = model
            .mass_matrix()
            .iter()
            .flatten()
            .map(|e| e.to_string())
            .collect();
        b.join("; ")
    };
    let (snapped, exact) = (b_text(1e-9), b_text(0.0));
    assert!(!snapped.contains("1.57079632679"), "{snapped}");
    assert!(exact.contains("sin(1.57079632679)"), "{exact}");
    let pendulum =
        Robot::from_file(root().join("examples/urdf/double_pendulum_continuous.urdf")).unwrap();
    let model = pendulum.dynamics().unwrap();
    let b11 = model.mass_matrix()[0][0].to_string();
    assert!(b11.contains("cos("), "B depends on the elbow angle: {b11}");
}

/// `denavit eval ROBOT.urdf --derivatives --tau ...` against Pinocchio: the joints, nq and nv,
/// ∂τ/∂q, ∂τ/∂q̇ (plus the file's viscous friction) and the forward dynamics (given τ plus the
/// friction Pinocchio leaves out).
#[test]
fn eval_prints_joints_derivatives_and_forward_dynamics() {
    for (dir, name) in [
        ("examples/urdf", "panda"),
        ("tests/data/urdf", "tilted_tree"),
        ("tests/data/urdf", "mimic_gripper"),
    ] {
        let c = case(dir, name);
        let text = std::fs::read_to_string(&c.urdf).unwrap();
        let friction = joint_friction(&text);
        let names: Vec<String> = c.reference["joints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j.as_str().unwrap().to_string())
            .collect();
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:e}"))
                .collect::<Vec<_>>()
                .join(",")
        };
        let urdf = c.urdf.display().to_string();
        for s in c.reference["samples"].as_array().unwrap().iter().take(3) {
            let (q, qd, qdd) = (numbers(&s["q"]), numbers(&s["qd"]), numbers(&s["qdd"]));
            let mut args = vec![
                "eval".to_string(),
                urdf.clone(),
                format!("--q={}", list(&q)),
                format!("--qd={}", list(&qd)),
                format!("--qdd={}", list(&qdd)),
                "--derivatives".into(),
            ];
            {
                let tau_in: Vec<f64> = numbers(&s["tau_in"])
                    .iter()
                    .zip(&names)
                    .zip(&qd)
                    .map(|((t, j), v)| t + friction[j].0 * v + friction[j].1 * v.signum())
                    .collect();
                args.push(format!("--tau={}", list(&tau_in)));
            }
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let (ok, out, err) = support::denavit(&args);
            assert!(ok, "{err}");
            let got: Value = serde_json::from_str(&out).unwrap();
            assert_eq!(got["joints"], c.reference["joints"], "{name}");
            // Every link's pose, against a forward kinematics independent of denavit.
            let values = names.iter().cloned().zip(q.iter().copied()).collect();
            let poses = got["poses"].as_object().expect("poses");
            let links = roxmltree::Document::parse(&text)
                .unwrap()
                .descendants()
                .filter(|n| n.has_tag_name("link"))
                .count();
            assert_eq!(poses.len(), links, "{name}: one pose per link");
            for (link, pose) in poses {
                let want = support::urdf_frame_pose(&text, link, &values).to_homogeneous();
                let want: Vec<f64> = (0..16).map(|k| want[(k / 4, k % 4)]).collect();
                let e = rel_err(&numbers(pose), &want, 1.0);
                assert!(e < 1e-12, "{name}: pose of {link}: {e:e}");
            }
            assert_eq!(
                (got["nq"].as_u64(), got["nv"].as_u64()),
                (Some(names.len() as u64), Some(names.len() as u64))
            );
            let n = names.len();
            {
                let dq = &s["dtau_dq"];
                let mut want_dqd = numbers(&s["dtau_dqd"]);
                for (i, j) in names.iter().enumerate() {
                    want_dqd[i * n + i] += friction[j].0;
                }
                let e = rel_err(&numbers(&got["dtau_dq"]), &numbers(dq), 1.0);
                assert!(e < 1e-9, "{name}: dtau_dq {e:e}");
                let e = rel_err(&numbers(&got["dtau_dqd"]), &want_dqd, 1.0);
                assert!(e < 1e-9, "{name}: dtau_dqd {e:e}");
            }
            {
                let f = &s["qdd_forward"];
                let e = rel_err(&numbers(&got["qdd_forward"]), &numbers(f), 1.0);
                assert!(e < 1e-9, "{name}: qdd_forward {e:e}");
            }
        }
    }
}

/// `--snap TOL` reads angles within TOL of a multiple of π/2 as that multiple and says which;
/// `--gravity` replaces the URDF's default.
#[test]
fn snap_and_gravity_on_the_command_line() {
    let text =
        std::fs::read_to_string(root().join("examples/urdf/double_pendulum_continuous.urdf"))
            .unwrap()
            .replace(
                "<origin xyz=\"0.0060872 0 0.035\" rpy=\"0 0 0\" />",
                "<origin xyz=\"0.0060872 0 0.035\" rpy=\"1.5707 0 0\" />",
            );
    let path = std::env::temp_dir().join(format!("denavit-snap-{}.urdf", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let file = path.display().to_string();
    let run = |extra: &[&str]| {
        let mut args = vec!["eval", &file, "--q", "0.3,0.2"];
        args.extend(extra);
        let (ok, out, err) = support::denavit(&args);
        assert!(ok, "{err}");
        (serde_json::from_str::<Value>(&out).unwrap(), err)
    };
    let (plain, err) = run(&[]);
    assert!(!err.contains("note:"), "{err}");
    let (snapped, err) = run(&["--snap", "0.001"]);
    assert!(err.contains("is read as pi/2 (--snap)"), "{err}");
    assert_ne!(
        plain["g"], snapped["g"],
        "the snapped robot is another robot"
    );
    let (up, _) = run(&["--gravity", "0,0,9.81"]);
    let (g, g_up) = (numbers(&plain["g"]), numbers(&up["g"]));
    assert!(g
        .iter()
        .zip(&g_up)
        .all(|(a, b)| (a + b).abs() < 1e-12 * (1.0 + a.abs())));
    std::fs::remove_file(&path).ok();
}

/// `--rigid` leaves out the URDF's damping and friction: the Panda's τ is then Pinocchio's as it
/// stands, and without it τ differs by the file's friction.
#[test]
fn rigid_leaves_out_the_friction() {
    let c = case("examples/urdf", "panda");
    let s = &c.reference["samples"][0];
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:e}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let (q, qd, qdd) = (numbers(&s["q"]), numbers(&s["qd"]), numbers(&s["qdd"]));
    let urdf = c.urdf.display().to_string();
    let tau = |extra: &[&str]| -> Vec<f64> {
        let mut args = vec![
            "eval".to_string(),
            urdf.clone(),
            format!("--q={}", list(&q)),
            format!("--qd={}", list(&qd)),
            format!("--qdd={}", list(&qdd)),
        ];
        args.extend(extra.iter().map(|a| a.to_string()));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (ok, out, err) = support::denavit(&args);
        assert!(ok, "{err}");
        numbers(&serde_json::from_str::<Value>(&out).unwrap()["tau"])
    };
    let want = numbers(&s["tau"]);
    let e = rel_err(&tau(&["--rigid"]), &want, 1.0);
    assert!(e < 1e-9, "--rigid: {e:e}");
    assert!(
        rel_err(&tau(&[]), &want, 1.0) > 1e-6,
        "the file's friction is in τ without --rigid"
    );
}
