//! The generated code (tests/generated/, checked in, reviewed like a snapshot) compiled and
//! compared with the engine: B, C, C q̇, g, τ, forward dynamics and B⁻¹, the energies, Y·Π = τ, pd_gravity, computed_torque, the pose and the
//! Jacobian, to 1e-12; and a golden check that regenerating gives the same bytes.
#![allow(clippy::needless_range_loop)]

mod support;

mod pr_arm {
    include!("generated/pr_arm.rs");
}
mod puma560 {
    include!("generated/puma560.rs");

    /// The generated one-pass `sin_cos` against the library's sine and cosine: within 3·10⁻¹⁶ on
    /// a million angles up to 10⁵ rad, on and next to multiples of π/2, and through the library
    /// beyond (and for NaN); the 4-lane `sin_cos4` equal to it bit for bit.
    #[test]
    fn sin_cos_matches_the_library() {
        let mut s = 0x9e3779b97f4a7c15u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut xs: Vec<f64> = (0..1_000_000)
            .map(|_| (2.0 * next() - 1.0) * 10f64.powf(5.0 * next()))
            .collect();
        for k in -2000..=2000 {
            let x = k as f64 * core::f64::consts::FRAC_PI_2;
            xs.extend([x, f64::from_bits(x.to_bits() + 1), x + 1e-9, x - 3e-7]);
        }
        xs.extend([
            0.0,
            -0.0,
            99_999.9,
            100_000.0,
            -1.0e9,
            1.0e300,
            f64::MIN_POSITIVE,
        ]);
        let mut worst = (0.0f64, 0.0);
        for &x in &xs {
            let (sin, cos) = Puma560::__sin_cos(x);
            let e = (sin - x.sin()).abs().max((cos - x.cos()).abs());
            if e > worst.0 {
                worst = (e, x);
            }
        }
        assert!(worst.0 <= 3e-16, "error {:e} at x = {}", worst.0, worst.1);
        let (sin, cos) = Puma560::__sin_cos(f64::NAN);
        assert!(sin.is_nan() && cos.is_nan());
        // Four at a time: each lane bit for bit the scalar helper (a lane beyond the reduction
        // limit sends all four through it).
        for four in xs.chunks_exact(4) {
            let (sines, cosines) = Puma560::__sin_cos4([four[0], four[1], four[2], four[3]]);
            for (l, &x) in four.iter().enumerate() {
                let (sin, cos) = Puma560::__sin_cos(x);
                assert_eq!(
                    (sines[l].to_bits(), cosines[l].to_bits()),
                    (sin.to_bits(), cos.to_bits()),
                    "lane {l}, x = {x}"
                );
            }
        }
        // Five with one range check (a function's lone angle and four): the same bits, the
        // library's for all five when one is beyond the limit.
        for five in xs.chunks_exact(5) {
            let within = Puma560::__trig_within([five[0], five[1], five[2], five[3], five[4]]);
            assert_eq!(within, five.iter().all(|x| x.abs() < 1e5), "{five:?}");
            let lone = Puma560::__sin_cos_in(five[0], within);
            let (sines, cosines) =
                Puma560::__sin_cos4_in([five[1], five[2], five[3], five[4]], within);
            let got = std::iter::once(lone).chain(sines.into_iter().zip(cosines));
            for (x, (sin, cos)) in five.iter().zip(got) {
                let want = Puma560::__sin_cos(*x);
                assert_eq!(
                    (sin.to_bits(), cos.to_bits()),
                    (want.0.to_bits(), want.1.to_bits()),
                    "x = {x}"
                );
            }
        }
    }
}
mod panda {
    include!("generated/panda.rs");
}
/// A test arm whose C(q, q̇) has vector code: DH, prismatic joints, offsets, a generic twist,
/// symbolic length and mass, a rotor and friction (tests/data/mixed7.toml).
mod mixed7 {
    include!("generated/mixed7.rs");
}
/// A branched robot (tests/data/tree5.toml): two arms on a yaw joint, a symbolic mass, a rotor
/// and friction.
mod tree5 {
    include!("generated/tree5.rs");
}

/// URDF robots: an arm (the UR5) and a 16-joint tree (the Allegro hand).
mod ur5 {
    include!("generated/ur5.rs");
}
mod allegro_right_hand {
    include!("generated/allegro_right_hand.rs");
}
/// A gripper with mimic joints (tests/data/urdf/mimic_gripper.urdf): 7 joints, 4 coordinates.
mod mimic_gripper {
    include!("generated/mimic_gripper.rs");
}

#[macro_use]
#[path = "generated_parts/engine_check.rs"]
mod engine_check;
#[path = "generated_parts/adaptive.rs"]
mod adaptive;

use denavit::expr::Symbol;
use denavit::model::Robot;
use engine_check::{check, Generated};
use nalgebra::{SMatrix, SVector};
use support::{data_robot, example, random_state, rel_err, root};

generated!(pr_arm::PrArm, 2);
generated!(puma560::Puma560, 6);
generated!(panda::Panda, 7);
generated!(mixed7::Mixed7, 7);
generated!(tree5::Tree5, 5);
generated!(ur5::Ur5, 6);
generated!(allegro_right_hand::AllegroHandRight, 16);
generated!(mimic_gripper::MimicGripper, 4);

#[test]
fn pr_arm_matches_the_engine() {
    let robot = example("pr_arm").1;
    let code = pr_arm::PrArm {
        I2: 0.1,
        a1: 0.3,
        g: 9.81,
        l2: 0.5,
        m1: 1.5,
        m2: 2.0,
    };
    let values: Vec<(Symbol, f64)> = [
        ("I2", 0.1),
        ("a1", 0.3),
        ("g", 9.81),
        ("l2", 0.5),
        ("m1", 1.5),
        ("m2", 2.0),
    ]
    .iter()
    .map(|(n, v)| (Symbol::new(n), *v))
    .collect();
    check(&robot, &values, &code);
}

#[test]
fn puma560_matches_the_engine() {
    check(&example("puma560").1, &[], &puma560::Puma560);
}

#[test]
fn panda_matches_the_engine() {
    check(&example("panda").1, &[], &panda::Panda);
}

#[test]
fn mixed7_matches_the_engine() {
    let source = include_str!("generated/mixed7.rs");
    assert!(
        source.contains("Self::__lfma("),
        "mixed7's C(q, q̇) is meant to exercise the vector code"
    );
    let code = mixed7::Mixed7 {
        L3: 0.35,
        M: 1.2,
        g: 9.81,
    };
    let values: Vec<(Symbol, f64)> = [("L3", 0.35), ("M", 1.2), ("g", 9.81)]
        .iter()
        .map(|(n, v)| (Symbol::new(n), *v))
        .collect();
    check(&data_robot("mixed7"), &values, &code);
}

#[test]
fn tree5_matches_the_engine() {
    let code = tree5::Tree5 { g: 9.81, m3: 0.9 };
    let values: Vec<(Symbol, f64)> = [("g", 9.81), ("m3", 0.9)]
        .iter()
        .map(|(n, v)| (Symbol::new(n), *v))
        .collect();
    check(&data_robot("tree5"), &values, &code);
}

#[test]
fn urdf_robots_match_the_engine() {
    let urdf = |f: &str| Robot::from_file(root().join("examples/urdf").join(f)).expect("reads");
    check(&urdf("ur5.urdf"), &[], &ur5::Ur5);
    check(
        &urdf("allegro_right_hand.urdf"),
        &[],
        &allegro_right_hand::AllegroHandRight,
    );
    let gripper = Robot::from_file(root().join("tests/data/urdf/mimic_gripper.urdf")).unwrap();
    check(&gripper, &[], &mimic_gripper::MimicGripper);
}

/// The generated derivatives of the URDF robots against Pinocchio's `computeRNEADerivatives`
/// (tests/data/reference/urdf/), its ∂τ/∂q̇ plus the file's viscous friction.
#[test]
fn urdf_derivatives_agree_with_pinocchio() {
    fn compare<const N: usize>(dir: &str, name: &str, code: &impl Generated<N>) {
        let path = root().join(format!("tests/data/reference/urdf/{name}.json"));
        let reference: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let urdf = root().join(format!("{dir}/{name}.urdf"));
        let robot = Robot::from_file(&urdf).unwrap();
        let names: Vec<&str> = reference["joints"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| j.as_str().unwrap())
            .collect();
        assert_eq!(robot.joint_names(), names, "the same order as Pinocchio's");
        let friction = support::joint_friction(&std::fs::read_to_string(&urdf).unwrap());
        for s in reference["samples"].as_array().unwrap() {
            let v = |k: &str| SVector::<f64, N>::from_column_slice(&support::numbers(&s[k]));
            let (dq, dqd) = code.dtau(&v("q"), &v("qd"), &v("qdd"));
            let mut want_dqd = support::numbers(&s["dtau_dqd"]);
            for (i, j) in names.iter().enumerate() {
                want_dqd[i * N + i] += friction[*j].0;
            }
            let flat =
                |m: SMatrix<f64, N, N>| (0..N * N).map(|k| m[(k / N, k % N)]).collect::<Vec<_>>();
            // 10⁻⁹: the UR5's file writes π/2 as 1.57079632679, which denavit reads as π/2.
            let e = rel_err(&flat(dq), &support::numbers(&s["dtau_dq"]), 1.0);
            assert!(e < 1e-9, "{name}: dtau_dq {e:e}");
            let e = rel_err(&flat(dqd), &want_dqd, 1.0);
            assert!(e < 1e-9, "{name}: dtau_dqd {e:e}");
        }
    }
    compare("examples/urdf", "ur5", &ur5::Ur5);
    compare(
        "examples/urdf",
        "allegro_right_hand",
        &allegro_right_hand::AllegroHandRight,
    );
    compare(
        "tests/data/urdf",
        "mimic_gripper",
        &mimic_gripper::MimicGripper,
    );
}

/// The generated `link_pose` of every leaf frame against the independent forward kinematics, and
/// `link_jacobian` against central differences of `link_pose` (linear: the origin's velocity;
/// angular: the vee of Ṙ Rᵀ).
#[test]
fn urdf_link_poses_and_jacobians() {
    fn compare<const N: usize, L: Copy + std::fmt::Debug>(
        dir: &str,
        name: &str,
        links: &[L],
        link_name: impl Fn(L) -> &'static str,
        pose: impl Fn(&SVector<f64, N>, L) -> SMatrix<f64, 4, 4>,
        jacobian: impl Fn(&SVector<f64, N>, L) -> SMatrix<f64, 6, N>,
    ) {
        let urdf = std::fs::read_to_string(root().join(format!("{dir}/{name}.urdf"))).unwrap();
        let robot = Robot::from_urdf_str(&urdf).unwrap();
        for s in 0..4u64 {
            let (q, _, _) = random_state(300 + s, N);
            let qv = SVector::<f64, N>::from_column_slice(&q);
            let values = robot
                .joint_names()
                .iter()
                .map(|j| j.to_string())
                .zip(q.iter().copied())
                .collect();
            for &l in links {
                let want = support::urdf_frame_pose(&urdf, link_name(l), &values).to_homogeneous();
                let got = pose(&qv, l);
                // 10⁻⁹: the UR5 writes π/2 as 1.57079632679, read as π/2.
                let e = rel_err(got.as_slice(), want.as_slice(), 1.0);
                assert!(e < 1e-9, "{name}: pose of {}: {e:e}", link_name(l));
                let j = jacobian(&qv, l);
                let h = 1e-6;
                for k in 0..N {
                    let at = |d: f64| {
                        let mut x = qv;
                        x[k] += d;
                        pose(&x, l)
                    };
                    let (plus, minus) = (at(h), at(-h));
                    let dt = (plus - minus) / (2.0 * h);
                    let r = got.fixed_view::<3, 3>(0, 0);
                    let w = dt.fixed_view::<3, 3>(0, 0) * r.transpose();
                    let fd = [
                        dt[(0, 3)],
                        dt[(1, 3)],
                        dt[(2, 3)],
                        w[(2, 1)],
                        w[(0, 2)],
                        w[(1, 0)],
                    ];
                    let col: Vec<f64> = (0..6).map(|r| j[(r, k)]).collect();
                    let e = rel_err(&col, &fd, 1.0);
                    assert!(
                        e < 1e-7,
                        "{name}: Jacobian of {} column {k}: {e:e}",
                        link_name(l)
                    );
                }
            }
        }
    }
    compare::<6, _>(
        "examples/urdf",
        "ur5",
        &ur5::Ur5Link::ALL,
        ur5::Ur5Link::name,
        |q, l| ur5::Ur5.link_pose(q, l),
        |q, l| ur5::Ur5.link_jacobian(q, l),
    );
    use allegro_right_hand::{AllegroHandRight as Hand, AllegroHandRightLink as Link};
    assert_eq!(Link::ALL.len(), 8, "four fingers, each a link and its tip");
    compare::<16, _>(
        "examples/urdf",
        "allegro_right_hand",
        &Link::ALL,
        Link::name,
        |q, l| Hand.link_pose(q, l),
        |q, l| Hand.link_jacobian(q, l),
    );
    // The gripper's leaves move with mimic joints: their columns gather the followed joints'.
    use mimic_gripper::{MimicGripper as Gripper, MimicGripperLink as GripperLink};
    compare::<4, _>(
        "tests/data/urdf",
        "mimic_gripper",
        &GripperLink::ALL,
        GripperLink::name,
        |q, l| Gripper.link_pose(q, l),
        |q, l| Gripper.link_jacobian(q, l),
    );
}

/// The tree's structure in the code: entries of B between two fingers are structural zeros,
/// never computed nor written.
#[test]
fn the_hand_skips_the_entries_between_fingers() {
    let text = include_str!("generated/allegro_right_hand.rs");
    let hand = Robot::from_file(root().join("examples/urdf/allegro_right_hand.urdf")).unwrap();
    let body = text
        .split("pub fn mass_matrix(")
        .nth(1)
        .and_then(|b| b.split("pub fn gravity(").next())
        .expect("mass_matrix");
    for i in 0..16 {
        for j in 0..16 {
            let written = body.contains(&format!("m[({i}, {j})]"));
            let related = hand.is_on_path(i, j) || hand.is_on_path(j, i);
            assert_eq!(written, related, "b[{i}][{j}]");
        }
    }
}

/// Functions of constants are literals (no `sin_cos(0.7)` on every call), no `let` copies
/// another, and no method copies a block out of a matrix a generated function returned (a copy of
/// values just stored stalls on store forwarding: such functions return a tuple of matrices): in
/// the goldens and in the code of an arm with five generic twist angles.
#[test]
fn constants_are_folded_and_nothing_is_copied_out() {
    let robot = data_robot("generic6");
    let (generic, _) = denavit::generate::generate_source(
        &robot,
        "Generic6",
        denavit::dynamics::base::Parameterisation::File,
        "",
    )
    .expect("generates");
    let mut sources = vec![("generic6".to_string(), generic)];
    for name in GOLDEN.map(|(_, f)| f.split('.').next().expect("a stem")) {
        let path = root().join("tests/generated").join(format!("{name}.rs"));
        sources.push((name.into(), std::fs::read_to_string(path).expect("golden")));
    }
    for (name, text) in &sources {
        for line in text.lines().map(str::trim) {
            if let Some(arg) = line
                .split("__sin_cos(")
                .nth(1)
                .filter(|_| line.starts_with("let ("))
            {
                assert!(
                    arg.starts_with("q[") || arg.starts_with("self.") || arg.starts_with('v'),
                    "{name}: a constant's sine at run time: {line}"
                );
            }
            let copy = line
                .strip_prefix("let ")
                .and_then(|l| l.split_once(" = "))
                .is_some_and(|(lhs, rhs)| {
                    let rhs = rhs.trim_end_matches(';');
                    lhs.starts_with('v')
                        && !lhs.contains('(')
                        && rhs.starts_with('v')
                        && rhs.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                });
            assert!(!copy, "{name}: a plain copy: {line}");
            assert!(
                !line.contains("fixed_columns") && !line.contains("fixed_view"),
                "{name}: a block copied out of a returned matrix: {line}"
            );
        }
    }
    assert!(
        sources[0].1.contains("0.8912073600614354"),
        "sin(1.1) folded to its literal"
    );
}

/// The robots of tests/generated/: folder and file.
const GOLDEN: [(&str, &str); 8] = [
    ("examples", "pr_arm.toml"),
    ("examples", "puma560.toml"),
    ("examples", "panda.toml"),
    ("tests/data", "mixed7.toml"),
    ("tests/data", "tree5.toml"),
    ("examples/urdf", "ur5.urdf"),
    ("examples/urdf", "allegro_right_hand.urdf"),
    ("tests/data/urdf", "mimic_gripper.urdf"),
];

/// Regenerating gives the checked-in bytes (prost's bootstrap test).
#[test]
fn generated_files_are_up_to_date() {
    for (dir, file) in GOLDEN {
        let robot = Robot::from_file(root().join(dir).join(file)).expect("reads");
        let name = file.split('.').next().expect("a stem");
        let header = format!("From {file}; regenerate with `denavit generate {file} -o FILE.rs`.");
        let (text, _) = denavit::generate::generate_source(
            &robot,
            &denavit::generate::struct_name(&robot.name),
            denavit::dynamics::base::Parameterisation::File,
            &header,
        )
        .expect("generates");
        let path = root().join("tests/generated").join(format!("{name}.rs"));
        let old = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(old == text, "tests/generated/{name}.rs is out of date: run `cargo run -- generate {dir}/{file} -o tests/generated/{name}.rs` from {dir} and review the diff");
    }
}

/// A URDF through the build-script API gives the golden file's functions (the same code as
/// `denavit generate`, but for the header line).
#[test]
fn build_script_api_reads_urdf() {
    let dir = std::env::temp_dir().join(format!("denavit-build-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = denavit::build::Generator::new(root().join("examples/urdf/ur5.urdf"))
        .out(dir.join("ur5.rs"))
        .compile()
        .expect("compiles");
    let text = std::fs::read_to_string(&path).expect("written");
    let body = |t: &str| t.lines().skip(2).collect::<Vec<_>>().join("\n");
    assert_eq!(body(&text), body(include_str!("generated/ur5.rs")));
    std::fs::remove_dir_all(&dir).ok();
}

/// The build-script API writes the same code as `denavit generate`, and only when it changed.
#[test]
fn build_script_api_writes_once() {
    let dir = std::env::temp_dir().join(format!("denavit-build-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let out = dir.join("pr_arm.rs");
    let file = root().join("examples/pr_arm.toml");
    let path = denavit::build::Generator::new(&file)
        .out(&out)
        .compile()
        .expect("compiles");
    let text = std::fs::read_to_string(&path).expect("written");
    let robot = example("pr_arm").1;
    let header = format!("From {}.", file.display());
    let (want, _) = denavit::generate::generate_source(
        &robot,
        "PrArm",
        denavit::dynamics::base::Parameterisation::File,
        &header,
    )
    .expect("generates");
    assert_eq!(text, want);
    let before = std::fs::metadata(&out)
        .and_then(|m| m.modified())
        .expect("mtime");
    std::thread::sleep(std::time::Duration::from_millis(20));
    denavit::build::Generator::new(&file)
        .out(&out)
        .compile()
        .expect("compiles");
    assert_eq!(
        std::fs::metadata(&out)
            .and_then(|m| m.modified())
            .expect("mtime"),
        before,
        "an unchanged file is not rewritten"
    );
    assert!(denavit::build::Generator::new(root().join("no/such.toml"))
        .out(&out)
        .compile()
        .is_err());
    assert_eq!(
        std::fs::read_to_string(&out).expect("still there"),
        want,
        "a failed run leaves the old file whole"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Reviewed snapshots: the seed's arm's generated code, and the operation counts of the generated
/// functions of the Puma 560, the Panda, and the UR5 and the Allegro hand from their URDFs.
#[test]
fn generated_code_snapshots() {
    use denavit::dynamics::base::Parameterisation;
    for name in ["pr_arm", "puma560", "panda", "ur5", "allegro_right_hand"] {
        let (src, robot) = match name {
            "ur5" | "allegro_right_hand" => {
                let file = format!("examples/urdf/{name}.urdf");
                (
                    file.clone(),
                    Robot::from_file(root().join(&file)).expect("reads"),
                )
            }
            _ => example(name),
        };
        let (text, stats) = denavit::generate::generate_source(
            &robot,
            &denavit::generate::struct_name(&robot.name),
            Parameterisation::File,
            &format!("From {name}.toml."),
        )
        .expect("generates");
        let counts: String = stats
            .iter()
            .map(|(f, s)| {
                let vector = match s.vector {
                    0 => String::new(),
                    v => format!(" {v:>4} vector"),
                };
                format!(
                    "{f:<21} {:>6} mul {:>6} add {:>3} trig{vector}\n",
                    s.mul, s.add, s.trig
                )
            })
            .collect();
        let settings = support::snapshot_settings("codegen", &src);
        settings.bind(|| {
            insta::assert_snapshot!(format!("{name}__operation_counts"), counts);
            if name == "pr_arm" {
                insta::assert_snapshot!("pr_arm__generated_code", text);
            }
        });
    }
}
