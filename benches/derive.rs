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

criterion_group!(benches, bench, codegen);
criterion_main!(benches);
