//! Derivation time of B, C, g and τ (criterion), each run in a fresh thread so that it starts
//! from an empty expression arena, as the command line and the proc macro do.
//!
//! cargo bench --bench derive

use criterion::{criterion_group, criterion_main, Criterion};
use denavit::dynamics::base::{LinearModel, Parameterisation};
use denavit::dynamics::{Dynamics, Options};
use denavit::expr::Expr;
use denavit::model::{load_file, Inertial, Robot};
use std::time::{Duration, Instant};

/// The robot with ten symbolic inertial parameters per link: m, c (3), I about the centre of mass (6).
pub fn symbolic_inertia(robot: &Robot) -> Robot {
    let mut r = robot.clone();
    for (i, j) in r.joints.iter_mut().enumerate() {
        let s = |n: &str| Expr::sym(&format!("{n}{}", i + 1));
        j.link = Inertial {
            mass: s("m"),
            com: [s("cx"), s("cy"), s("cz")],
            inertia: [
                [s("Ixx"), s("Ixy"), s("Ixz")],
                [s("Ixy"), s("Iyy"), s("Iyz")],
                [s("Ixz"), s("Iyz"), s("Izz")],
            ],
        };
    }
    r
}

fn load(name: &str) -> Robot {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let example = root.join("examples").join(format!("{name}.toml"));
    let path = if example.exists() {
        example
    } else {
        root.join("tests/data").join(format!("{name}.toml"))
    };
    load_file(&path).expect("bundled robot")
}

/// Times `iters` runs of `f`, each in a new thread with a fresh arena.
fn fresh(iters: u64, f: impl Fn() + Sync) -> Duration {
    let mut total = Duration::ZERO;
    for _ in 0..iters {
        total += std::thread::scope(|s| {
            s.spawn(|| {
                let t = Instant::now();
                f();
                t.elapsed()
            })
            .join()
            .expect("bench thread")
        });
    }
    total
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("derive");
    g.sample_size(20);
    for name in ["puma560", "panda"] {
        for symbolic in [false, true] {
            let label = format!("{name}/{}", if symbolic { "symbolic" } else { "numeric" });
            g.bench_function(format!("{label}/B_C_g_tau"), |b| {
                b.iter_custom(|iters| {
                    fresh(iters, || {
                        let robot = load(name);
                        let robot = if symbolic {
                            symbolic_inertia(&robot)
                        } else {
                            robot
                        };
                        std::hint::black_box(Dynamics::derive(&robot, Options::default()));
                    })
                })
            });
            g.bench_function(format!("{label}/tau_newton_euler"), |b| {
                b.iter_custom(|iters| {
                    fresh(iters, || {
                        let robot = load(name);
                        let robot = if symbolic {
                            symbolic_inertia(&robot)
                        } else {
                            robot
                        };
                        std::hint::black_box(Dynamics::tau_newton_euler(
                            &robot,
                            Options::default(),
                        ));
                    })
                })
            });
        }
    }
    g.finish();
    let mut g = c.benchmark_group("normal_form");
    g.sample_size(10);
    for name in ["puma560", "panda"] {
        g.bench_function(format!("{name}/symbolic/B_C_g_tau"), |b| {
            b.iter_custom(|iters| {
                fresh(iters, || {
                    let robot = symbolic_inertia(&load(name));
                    let d = Dynamics::derive(&robot, Options::default());
                    std::hint::black_box(d.normal_form(&robot));
                })
            })
        });
    }
    g.finish();
    // The whole derivation of the identification model: B, C, g, τ, the regressor and the base
    // parameters, with every inertial parameter symbolic.
    let mut g = c.benchmark_group("identification");
    g.sample_size(20);
    for name in ["puma560", "panda", "lwr7", "rx90"] {
        g.bench_function(format!("{name}/symbolic/B_C_g_tau_Y_Pi"), |b| {
            b.iter_custom(|iters| {
                fresh(iters, || {
                    let robot = symbolic_inertia(&load(name));
                    std::hint::black_box(Dynamics::derive(&robot, Options::default()));
                    let m = LinearModel::derive(&robot, Options::default(), Parameterisation::File);
                    std::hint::black_box(m.expect("derives"));
                })
            })
        });
    }
    g.finish();
}

/// What the proc macro does at compile time for a robot file: parse, derive, generate tokens.
fn codegen(c: &mut Criterion) {
    let mut g = c.benchmark_group("codegen");
    g.sample_size(10);
    for name in ["puma560", "panda"] {
        g.bench_function(format!("{name}/macro_expansion"), |b| {
            b.iter_custom(|iters| {
                fresh(iters, || {
                    let robot = load(name);
                    let t = denavit::generate::generate_robot_tokens(
                        &robot,
                        "Robot",
                        Parameterisation::File,
                    );
                    std::hint::black_box(t.expect("generates"));
                })
            })
        });
    }
    g.finish();
}

/// A URDF chain of `n` revolute joints with what real files carry beside the dynamics (visual
/// and collision meshes, transmissions, gazebo tags), to time the reader.
fn long_urdf(n: usize) -> String {
    let mut s =
        String::from("<?xml version=\"1.0\"?>\n<robot name=\"long\">\n<link name=\"l0\"/>\n");
    for i in 1..=n {
        s += &format!(
            "<link name=\"l{i}\"><inertial><origin xyz=\"0.01 0 0.1\" rpy=\"0 0 0\"/><mass value=\"1.5\"/>\
             <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.005\"/></inertial>\
             <visual><geometry><mesh filename=\"package://robot/meshes/l{i}.dae\"/></geometry></visual>\
             <collision><geometry><mesh filename=\"package://robot/meshes/l{i}.stl\"/></geometry></collision></link>\n\
             <joint name=\"j{i:03}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/>\
             <origin xyz=\"0 0 0.2\" rpy=\"1.5707963267948966 0 0\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"2\"/><dynamics damping=\"0.1\"/></joint>\n\
             <transmission name=\"t{i}\"><type>transmission_interface/SimpleTransmission</type>\
             <joint name=\"j{i:03}\"><hardwareInterface>EffortJointInterface</hardwareInterface></joint></transmission>\n\
             <gazebo reference=\"l{i}\"><material>Gazebo/Grey</material></gazebo>\n",
            i - 1
        );
    }
    s + "</robot>\n"
}

/// Two Allegro hands (32 joints, 42 in the file) on one torso: a 33-body tree.
fn two_hands() -> String {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let hand = std::fs::read_to_string(root.join("examples/urdf/allegro_right_hand.urdf"))
        .expect("the hand");
    let start = hand
        .find("<robot")
        .and_then(|i| hand[i..].find('>').map(|k| i + k + 1));
    let body = &hand[start.expect("<robot>")..hand.rfind("</robot>").expect("</robot>")];
    let mut s = String::from("<robot name=\"two_hands\">\n<link name=\"torso\"/>\n");
    for (p, y) in [("l_", "0.2"), ("r_", "-0.2")] {
        s += &body
            .replace("name=\"", &format!("name=\"{p}"))
            .replace("link=\"", &format!("link=\"{p}"));
        s += &format!("<joint name=\"{p}mount\" type=\"fixed\"><parent link=\"torso\"/><child link=\"{p}palm_link\"/><origin xyz=\"0 {y} 0\" rpy=\"0 0.3 0\"/></joint>\n");
    }
    s + "</robot>\n"
}

/// Reading URDF files, and a 33-body tree read, derived and generated.
fn urdf(c: &mut Criterion) {
    use denavit::model::urdf::{parse_urdf, UrdfOptions};
    let mut g = c.benchmark_group("urdf");
    g.sample_size(20);
    let long = long_urdf(200);
    g.bench_function("read/200_joints_with_meshes", |b| {
        b.iter_custom(|iters| {
            fresh(iters, || {
                let r = parse_urdf(&long, "long.urdf", &UrdfOptions::default());
                std::hint::black_box(r.expect("reads"));
            })
        })
    });
    let hands = two_hands();
    g.sample_size(10);
    g.bench_function("two_hands/read_derive_generate", |b| {
        b.iter_custom(|iters| {
            fresh(iters, || {
                let robot =
                    parse_urdf(&hands, "two_hands.urdf", &UrdfOptions::default()).expect("reads");
                assert_eq!(robot.dof(), 32);
                let code = denavit::generate::generate_source(
                    &robot,
                    "TwoHands",
                    Parameterisation::File,
                    "",
                );
                std::hint::black_box(code.expect("generates"));
            })
        })
    });
    g.finish();
}

/// Identification of the Panda (7 joints, 43 base parameters) from 10 000 samples of a Fourier
/// trajectory with the model's torques: the base model derived, the regressor stacked (numeric
/// Newton–Euler per sample), least squares by SVD.
fn identify(c: &mut Criterion) {
    use denavit::dynamics::{inverse_dynamics, Terms};
    use denavit::identify::excite::Fourier;
    use denavit::identify::{least_squares, stacked_regressor};
    // The samples and their torques (the robot's expressions stay in this thread's arena).
    let samples = {
        let robot = load("panda");
        let n = robot.dof();
        assert_eq!(n, 7);
        let f = Fourier {
            period: 50.0,
            q0: (0..n).map(|j| 0.1 * j as f64).collect(),
            a: (0..n)
                .map(|j| vec![0.3, -0.2 + 0.05 * j as f64, 0.1])
                .collect(),
            b: (0..n)
                .map(|j| vec![0.1 * j as f64 - 0.2, 0.25, -0.15])
                .collect(),
        };
        let mut samples = f.samples(10_000);
        let chain = robot.instance_f64(&[]).expect("numeric");
        for s in 0..samples.t.len() {
            samples.tau[s] = inverse_dynamics(
                &chain,
                &samples.q[s],
                &samples.qd[s],
                &samples.qdd[s],
                Terms::ALL,
            );
        }
        samples
    };
    let mut g = c.benchmark_group("identify");
    g.sample_size(10);
    g.bench_function("panda/10000_samples/derive_stack_solve", |b| {
        b.iter_custom(|iters| {
            fresh(iters, || {
                let robot = load("panda");
                let linear =
                    LinearModel::derive(&robot, Options::default(), Parameterisation::File)
                        .expect("derives");
                let y = stacked_regressor(&robot, &linear, &[], Options::default(), &samples)
                    .expect("stacks");
                std::hint::black_box(least_squares(&y, &samples.tau, false).expect("solves"));
            })
        })
    });
    g.finish();
}

criterion_group!(benches, bench, codegen, urdf, identify);
criterion_main!(benches);
