//! Shared helpers for the integration tests: loading bundled robots, snapshot settings, random
//! robots for property tests, numeric comparisons.
#![allow(dead_code)]

use denavit::expr::{parse, Expr, Rational};
use denavit::model::{
    parse_robot, Convention, Coulomb, DhRow, Friction, Inertial, JointType, Robot, Rotor,
};
use std::path::PathBuf;

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the `denavit` program from the project's root: (success, stdout, stderr).
pub fn denavit(args: &[&str]) -> (bool, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_denavit"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// Runs `denavit ARGS --format json`, which must succeed with one JSON object.
pub fn json(args: &[&str]) -> serde_json::Value {
    let mut a = args.to_vec();
    a.extend(["--format", "json"]);
    let (ok, out, err) = denavit(&a);
    assert!(ok, "{err}");
    serde_json::from_str(&out).expect("one JSON object")
}

pub fn example(name: &str) -> (String, Robot) {
    let path = root().join("examples").join(format!("{name}.toml"));
    let src = std::fs::read_to_string(&path).expect("bundled example");
    let robot = parse_robot(&src, &path.display().to_string()).expect("bundled example parses");
    (src, robot)
}

pub fn data_robot(name: &str) -> Robot {
    let path = root().join("tests/data").join(format!("{name}.toml"));
    let src = std::fs::read_to_string(&path).expect("test robot");
    parse_robot(&src, &path.display().to_string()).expect("test robot parses")
}

/// insta settings that put snapshots in the top-level `snapshots/<group>/`.
pub fn snapshot_settings(group: &str, description: &str) -> insta::Settings {
    let mut s = insta::Settings::clone_current();
    s.set_snapshot_path(root().join("snapshots").join(group));
    s.set_prepend_module_to_snapshot(false);
    s.set_description(description);
    s.set_omit_expression(true);
    s
}

pub fn e(s: &str) -> Expr {
    parse(s).expect("test expression parses")
}

/// ‖a − b‖∞ / max(‖b‖∞, floor); infinite when any entry of either side is not finite (NaN or
/// ±∞), so that a check built on it cannot pass on a broken output.
pub fn rel_err(a: &[f64], b: &[f64], floor: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    if a.iter().chain(b).any(|x| !x.is_finite()) {
        return f64::INFINITY;
    }
    let diff = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let scale = b.iter().map(|y| y.abs()).fold(floor, f64::max);
    diff / scale
}

pub fn flat(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

/// A small deterministic generator, so random robots need no extra state in proptest.
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 11
    }
    /// A rational in [lo, hi] with denominator 1000.
    pub fn rat(&mut self, lo: f64, hi: f64) -> Expr {
        let x = lo + (hi - lo) * (self.next() % 1001) as f64 / 1000.0;
        Expr::num(Rational::new((x * 1000.0).round() as i64, 1000))
    }
    pub fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[(self.next() % xs.len() as u64) as usize]
    }
    pub fn chance(&mut self, percent: u64) -> bool {
        self.next() % 100 < percent
    }
}

/// A random physical inertia tensor: R diag(a, b, c) Rᵀ with the triangle inequality, R a
/// rotation about a random axis (every entry non-zero in general, Ixz and Iyz included).
fn inertia(g: &mut Lcg) -> [[Expr; 3]; 3] {
    let (a, b) = (
        0.05 + (g.next() % 100) as f64 / 400.0,
        0.05 + (g.next() % 100) as f64 / 400.0,
    );
    let c = (a - b).abs()
        + 0.01
        + (g.next() % 100) as f64 / 1000.0 * (a + b - (a - b).abs() - 0.01).max(0.0);
    let mut unit = || (g.next() % 2001) as f64 / 1000.0 - 1.0;
    let axis = [unit(), unit(), unit() + 0.01];
    let norm = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
    let [x, y, z] = axis.map(|v| v / norm);
    let th = (g.next() % 628) as f64 / 100.0;
    let (s, co) = th.sin_cos();
    let t = 1.0 - co;
    // Rodrigues' rotation about (x, y, z) by th.
    let r = [
        [co + x * x * t, x * y * t - z * s, x * z * t + y * s],
        [y * x * t + z * s, co + y * y * t, y * z * t - x * s],
        [z * x * t - y * s, z * y * t + x * s, co + z * z * t],
    ];
    let d = [a, b, c];
    let m = |i: usize, j: usize| (0..3).map(|k| r[i][k] * d[k] * r[j][k]).sum::<f64>();
    // Entries rounded to exact rationals: the margins above keep the tensor physical.
    let q = |x: f64| Expr::num(Rational::new((x * 1e6).round() as i64, 1_000_000));
    [
        [q(m(0, 0)), q(m(0, 1)), q(m(0, 2))],
        [q(m(0, 1)), q(m(1, 1)), q(m(1, 2))],
        [q(m(0, 2)), q(m(1, 2)), q(m(2, 2))],
    ]
}

/// A random chain of 1..=max joints: revolute and prismatic, DH or MDH, offsets, angles at
/// multiples of π/2 and elsewhere, optional friction and rotors; `symbolic` puts a symbolic length
/// `L` and mass `M` in.
pub fn random_robot(seed: u64, max: usize, symbolic: bool) -> Robot {
    random_robot_with(seed, max, symbolic, true)
}

/// As `random_robot`; without `generic_angles` every angle is a multiple of π/2.
pub fn random_robot_with(seed: u64, max: usize, symbolic: bool, generic_angles: bool) -> Robot {
    let mut g = Lcg(seed.wrapping_mul(2654435761).wrapping_add(7));
    let n = 1 + (g.next() % max as u64) as usize;
    let convention = if g.chance(50) {
        Convention::Dh
    } else {
        Convention::Mdh
    };
    let angles: &[&str] = if generic_angles {
        &["0", "pi/2", "-pi/2", "pi", "0.3", "-1.1"]
    } else {
        &["0", "pi/2", "-pi/2", "pi"]
    };
    let rows = (0..n)
        .map(|i| {
            let kind = if g.chance(70) {
                JointType::Revolute
            } else {
                JointType::Prismatic
            };
            let len = |g: &mut Lcg| {
                if symbolic && g.chance(30) {
                    e("L")
                } else {
                    g.rat(-0.5, 0.5)
                }
            };
            let mass = if symbolic && i == n - 1 {
                e("M")
            } else {
                g.rat(0.5, 3.0)
            };
            let friction = g.chance(30).then(|| Friction {
                viscous: g.rat(0.0, 0.5),
                coulomb: if g.chance(50) {
                    Coulomb::Symmetric(g.rat(0.0, 0.3))
                } else {
                    Coulomb::Asymmetric {
                        positive: g.rat(0.0, 0.3),
                        negative: g.rat(-0.3, 0.0),
                    }
                },
            });
            let rotor = g.chance(30).then(|| Rotor {
                inertia: g.rat(0.0, 0.01),
                gear: g.rat(-50.0, 50.0),
            });
            DhRow {
                kind,
                name: None,
                theta: e(g.pick(angles)),
                d: len(&mut g),
                a: len(&mut g),
                alpha: e(g.pick(angles)),
                offset: if g.chance(30) {
                    e(g.pick(angles))
                } else {
                    Expr::zero()
                },
                link: Inertial {
                    mass,
                    com: [g.rat(-0.3, 0.3), g.rat(-0.3, 0.3), g.rat(-0.3, 0.3)],
                    inertia: inertia(&mut g),
                },
                friction,
                rotor,
            }
        })
        .collect();
    let gravity = [
        g.rat(-1.0, 1.0),
        g.rat(-1.0, 1.0),
        Expr::num(Rational::new(-981, 100)),
    ];
    Robot::from_dh("random", convention, gravity, rows)
}

/// A random kinematic tree of 1..=max joints: a random robot of `random_robot` whose joints
/// hang from random earlier joints (now and then from the base: a forest).
pub fn random_tree(seed: u64, max: usize, symbolic: bool) -> Robot {
    random_tree_with(seed, max, symbolic, true)
}

/// As `random_tree`; without `generic_angles` every angle is a multiple of π/2.
pub fn random_tree_with(seed: u64, max: usize, symbolic: bool, generic_angles: bool) -> Robot {
    let mut robot = random_robot_with(seed, max, symbolic, generic_angles);
    let mut g = Lcg(seed ^ 0x7F4A_7C15_9E37_79B9);
    for i in 1..robot.joints.len() {
        robot.joints[i].parent = if g.chance(10) {
            None
        } else {
            Some((g.next() % i as u64) as usize)
        };
    }
    robot
}

/// Random joint state from the same generator.
pub fn random_state(seed: u64, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut g = Lcg(seed ^ 0x9E3779B97F4A7C15);
    let mut v = |lo: f64, hi: f64| {
        (0..n)
            .map(|_| lo + (hi - lo) * (g.next() % 100_000) as f64 / 100_000.0)
            .collect::<Vec<_>>()
    };
    (v(-3.1, 3.1), v(-2.0, 2.0), v(-2.0, 2.0))
}

/// The rank of the standard regressor Y_std of a numeric robot stacked over random states, by its
/// singular values: the number of base parameters, found independently of the grouping.
pub fn standard_rank(robot: &Robot) -> usize {
    use denavit::dynamics::newton_euler::Split;
    use denavit::dynamics::regressor::{standard_parameters, standard_regressor};
    use denavit::scalar::Trig;
    let chain = robot.instance_f64(&[]).expect("a numeric robot");
    let params = standard_parameters(robot);
    let (n, nq) = (robot.dof(), robot.nq());
    let mut rows = Vec::new();
    for k in 0..(3 * params.len()).div_ceil(n) + 4 {
        let (q, mut qd, qdd) = random_state(1000 + k as u64, nq);
        let (qd, qdd) = (&mut qd[..n], &qdd[..n]);
        // Each joint at rest in some samples, so that sgn(q̇)² is told apart from a constant
        // (every joint in turn: `k % n` alone would stop the same joint whenever n divides 3).
        if k % 3 == 0 {
            qd[(k / 3) % n] = 0.0;
        }
        let split = Split::new(&chain, &q, qd, qdd);
        let trig = f64::cos_sin(&split.q);
        rows.extend(standard_regressor(
            &chain,
            &params,
            &split.state(&trig),
            true,
        ));
    }
    let y = nalgebra::DMatrix::from_fn(rows.len(), params.len(), |i, j| rows[i][j]);
    let sv = y.singular_values();
    let top = sv.max();
    sv.iter().filter(|s| **s > 1e-9 * top).count()
}

/// The numbers of a JSON vector, or of a matrix's rows one after the other (row-major).
pub fn numbers(v: &serde_json::Value) -> Vec<f64> {
    match v.as_array().expect("array").first() {
        Some(serde_json::Value::Array(_)) => v
            .as_array()
            .expect("rows")
            .iter()
            .flat_map(numbers)
            .collect(),
        _ => v
            .as_array()
            .expect("array")
            .iter()
            .map(|x| x.as_f64().expect("number"))
            .collect(),
    }
}

/// (damping, friction) of each moving joint, by name, read from the XML without denavit.
pub fn joint_friction(urdf: &str) -> std::collections::HashMap<String, (f64, f64)> {
    let doc = roxmltree::Document::parse(urdf).expect("XML");
    let mut out = std::collections::HashMap::new();
    for j in doc.descendants().filter(|n| n.has_tag_name("joint")) {
        let d = j.children().find(|c| c.has_tag_name("dynamics"));
        let get = |a: &str| {
            d.and_then(|d| d.attribute(a))
                .map_or(0.0, |v| v.trim().parse::<f64>().expect("a number"))
        };
        out.insert(
            j.attribute("name").expect("named").to_string(),
            (get("damping"), get("friction")),
        );
    }
    out
}

/// Each frame's pose in the base, by a forward kinematics independent of denavit: the URDF's
/// joints read with roxmltree, their transforms composed with nalgebra (URDF's rpy is nalgebra's
/// `from_euler_angles(roll, pitch, yaw)`), joint values by name (a mimic joint's from the
/// joint it follows).
pub fn urdf_frame_pose(
    urdf: &str,
    frame: &str,
    q: &std::collections::HashMap<String, f64>,
) -> nalgebra::Isometry3<f64> {
    use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
    let doc = roxmltree::Document::parse(urdf).unwrap();
    let nums = |n: Option<roxmltree::Node>, a: &str, d: [f64; 3]| -> [f64; 3] {
        n.and_then(|n| n.attribute(a)).map_or(d, |v| {
            let x: Vec<f64> = v.split_whitespace().map(|w| w.parse().unwrap()).collect();
            [x[0], x[1], x[2]]
        })
    };
    let mut pose = Isometry3::identity();
    let mut link = frame.to_string();
    while let Some(j) = doc
        .descendants()
        .filter(|n| n.has_tag_name("joint"))
        .find(|j| {
            j.children()
                .any(|c| c.has_tag_name("child") && c.attribute("link") == Some(&link))
        })
    {
        let child = |t: &str| j.children().find(|c| c.has_tag_name(t));
        let [x, y, z] = nums(child("origin"), "xyz", [0.0; 3]);
        let [r, p, w] = nums(child("origin"), "rpy", [0.0; 3]);
        let origin = Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(r, p, w),
        );
        let axis = Unit::new_normalize(Vector3::from(nums(child("axis"), "xyz", [1.0, 0.0, 0.0])));
        let value_of = |name: &str| q.get(name).copied().unwrap_or(0.0);
        // A mimic joint's value is multiplier · (the followed joint's) + offset.
        let value = match child("mimic") {
            Some(m) => {
                let number =
                    |a: &str, d: f64| m.attribute(a).map_or(d, |v| v.trim().parse().unwrap());
                number("multiplier", 1.0) * value_of(m.attribute("joint").unwrap())
                    + number("offset", 0.0)
            }
            None => value_of(j.attribute("name").unwrap()),
        };
        let motion = match j.attribute("type").unwrap() {
            "prismatic" => Isometry3::from_parts(
                Translation3::from(axis.into_inner() * value),
                UnitQuaternion::identity(),
            ),
            "fixed" => Isometry3::identity(),
            _ => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&axis, value),
            ),
        };
        pose = origin * motion * pose;
        link = child("parent")
            .unwrap()
            .attribute("link")
            .unwrap()
            .to_string();
    }
    pose
}
