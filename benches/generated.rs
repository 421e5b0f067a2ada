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

/// Times `f` on the inputs in turn (the input behind `black_box`, the result kept).
fn time<X, R>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    xs: &[X],
    f: impl Fn(&X) -> R,
) {
    let mut i = 0usize;
    g.bench_function(name, |b| {
        b.iter(|| {
            i += 1;
            black_box(f(black_box(&xs[i % xs.len()])))
        })
    });
}

macro_rules! bench_robot {
    ($c:expr, $name:literal, $robot:expr, $n:literal) => {{
        let r = $robot;
        let xs = inputs::<$n>();
        let mut g = $c.benchmark_group($name);
        time(&mut g, "inverse_dynamics", &xs, |(q, qd, qdd)| {
            r.inverse_dynamics(q, qd, qdd)
        });
        time(&mut g, "mass_matrix", &xs, |(q, _, _)| r.mass_matrix(q));
        time(&mut g, "gravity", &xs, |(q, _, _)| r.gravity(q));
        time(&mut g, "coriolis_matrix_times_qd", &xs, |(q, qd, _)| {
            r.coriolis_matrix(q, qd) * qd
        });
        time(&mut g, "coriolis_vector", &xs, |(q, qd, _)| {
            r.coriolis_vector(q, qd)
        });
        time(&mut g, "forward_dynamics", &xs, |(q, qd, tau)| {
            r.forward_dynamics(q, qd, tau)
        });
        time(&mut g, "regressor", &xs, |(q, qd, qdd)| {
            r.regressor(q, qd, qdd)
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
    time(&mut g, "inverse_dynamics", &xs, |(q, qd, qdd)| {
        r.inverse_dynamics(q, qd, qdd)
    });
    time(&mut g, "mass_matrix", &xs, |(q, _, _)| r.mass_matrix(q));
    time(&mut g, "coriolis_vector", &xs, |(q, qd, _)| {
        r.coriolis_vector(q, qd)
    });
    time(
        &mut g,
        "inverse_dynamics_derivatives",
        &xs,
        |(q, qd, qdd)| r.inverse_dynamics_derivatives(q, qd, qdd),
    );
    time(&mut g, "forward_dynamics", &xs, |(q, qd, tau)| {
        r.forward_dynamics(q, qd, tau)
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
