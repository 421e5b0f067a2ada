//! ns per call of the generated functions (tests/generated/, as `denavit generate` writes them)
//! for the Puma 560, the Panda and the UR5 (from its URDF), and Solo-12 on its floating base, 64
//! inputs cycled, results kept with `black_box`.
//!
//! cargo bench --bench generated

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::SVector;
use std::hint::black_box;

#[allow(dead_code)]
mod puma560 {
    include!("../tests/generated/puma560.rs");
}
#[allow(dead_code)]
mod panda {
    include!("../tests/generated/panda.rs");
}

#[allow(dead_code)]
mod ur5 {
    include!("../tests/generated/ur5.rs");
}

#[allow(dead_code)]
mod solo12 {
    include!("../tests/generated/solo12.rs");
}

fn inputs<const N: usize>() -> Vec<(SVector<f64, N>, SVector<f64, N>, SVector<f64, N>)> {
    let mut x = 0x2545F4914F6CDD1Du64;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x % 20_000) as f64 / 10_000.0 - 1.0
    };
    (0..64)
        .map(|_| {
            let q = SVector::<f64, N>::from_fn(|_, _| 3.0 * next());
            let qd = SVector::<f64, N>::from_fn(|_, _| 2.0 * next());
            let qdd = SVector::<f64, N>::from_fn(|_, _| 2.0 * next());
            (q, qd, qdd)
        })
        .collect()
}

macro_rules! bench_robot {
    ($c:expr, $name:literal, $robot:expr, $n:literal) => {{
        let r = $robot;
        let xs = inputs::<$n>();
        let mut g = $c.benchmark_group($name);
        let mut i = 0usize;
        g.bench_function("inverse_dynamics", |b| {
            b.iter(|| {
                let (q, qd, qdd) = &xs[i % 64];
                i += 1;
                black_box(r.inverse_dynamics(black_box(q), black_box(qd), black_box(qdd)))
            })
        });
        g.bench_function("mass_matrix", |b| {
            b.iter(|| {
                i += 1;
                black_box(r.mass_matrix(black_box(&xs[i % 64].0)))
            })
        });
        g.bench_function("gravity", |b| {
            b.iter(|| {
                i += 1;
                black_box(r.gravity(black_box(&xs[i % 64].0)))
            })
        });
        g.bench_function("coriolis_matrix_times_qd", |b| {
            b.iter(|| {
                let (q, qd, _) = &xs[i % 64];
                i += 1;
                black_box(r.coriolis_matrix(black_box(q), black_box(qd)) * qd)
            })
        });
        g.bench_function("coriolis_vector", |b| {
            b.iter(|| {
                let (q, qd, _) = &xs[i % 64];
                i += 1;
                black_box(r.coriolis_vector(black_box(q), black_box(qd)))
            })
        });
        g.bench_function("forward_dynamics", |b| {
            b.iter(|| {
                let (q, qd, tau) = &xs[i % 64];
                i += 1;
                black_box(r.forward_dynamics(black_box(q), black_box(qd), black_box(tau)))
            })
        });
        g.bench_function("regressor", |b| {
            b.iter(|| {
                let (q, qd, qdd) = &xs[i % 64];
                i += 1;
                black_box(r.regressor(black_box(q), black_box(qd), black_box(qdd)))
            })
        });
        g.finish();
    }};
}

/// Solo-12 on its floating base: q with a unit quaternion (NQ = 19), NV = 18.
fn bench_floating(c: &mut Criterion) {
    let r = solo12::Solo;
    let xs: Vec<(SVector<f64, 19>, SVector<f64, 18>, SVector<f64, 18>)> = inputs::<19>()
        .into_iter()
        .map(|(q, qd, qdd)| {
            let mut q = q;
            let norm = q.fixed_rows::<4>(3).norm();
            q.fixed_rows_mut::<4>(3).unscale_mut(norm);
            (
                q,
                qd.fixed_rows::<18>(0).into(),
                qdd.fixed_rows::<18>(0).into(),
            )
        })
        .collect();
    let mut g = c.benchmark_group("generated/solo12_floating");
    let mut i = 0usize;
    g.bench_function("inverse_dynamics", |b| {
        b.iter(|| {
            let (q, qd, qdd) = &xs[i % 64];
            i += 1;
            black_box(r.inverse_dynamics(black_box(q), black_box(qd), black_box(qdd)))
        })
    });
    g.bench_function("mass_matrix", |b| {
        b.iter(|| {
            i += 1;
            black_box(r.mass_matrix(black_box(&xs[i % 64].0)))
        })
    });
    g.bench_function("coriolis_vector", |b| {
        b.iter(|| {
            let (q, qd, _) = &xs[i % 64];
            i += 1;
            black_box(r.coriolis_vector(black_box(q), black_box(qd)))
        })
    });
    g.bench_function("inverse_dynamics_derivatives", |b| {
        b.iter(|| {
            let (q, qd, qdd) = &xs[i % 64];
            i += 1;
            black_box(r.inverse_dynamics_derivatives(black_box(q), black_box(qd), black_box(qdd)))
        })
    });
    g.bench_function("forward_dynamics", |b| {
        b.iter(|| {
            let (q, qd, tau) = &xs[i % 64];
            i += 1;
            black_box(r.forward_dynamics(black_box(q), black_box(qd), black_box(tau)))
        })
    });
    g.finish();
}

fn bench(c: &mut Criterion) {
    bench_robot!(c, "generated/puma560", puma560::Puma560, 6);
    bench_robot!(c, "generated/panda", panda::Panda, 7);
    bench_robot!(c, "generated/ur5", ur5::Ur5, 6);
}

criterion_group!(benches, bench, bench_floating);
criterion_main!(benches);
