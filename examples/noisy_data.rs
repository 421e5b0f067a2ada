//! Simulated measurements for identification with the generated code of the Puma 560
//! (tests/generated/puma560.rs, from `denavit generate examples/puma560.toml`): reads a
//! trajectory CSV (`denavit excite … -o traj.csv`), computes the torques with the generated
//! `inverse_dynamics` and adds Gaussian noise of SIGMA times each joint's torque range, then
//! prints the CSV that `denavit identify` reads.
//!
//! denavit excite examples/puma560.toml --period 10 --harmonics 5 -o traj.csv
//! cargo run --release --example noisy_data -- traj.csv 0.01 > data.csv
//! denavit identify examples/puma560.toml data.csv --weighted --consistent

#[allow(dead_code, clippy::all)]
mod puma560 {
    include!("../tests/generated/puma560.rs");
}
use nalgebra::SVector;

type V6 = SVector<f64, 6>;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(path), Some(sigma)) = (args.get(1), args.get(2).and_then(|s| s.parse::<f64>().ok()))
    else {
        eprintln!("usage: noisy_data TRAJECTORY.csv SIGMA");
        std::process::exit(2);
    };
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| {
        eprintln!("{path}: {e}");
        std::process::exit(1)
    });
    let arm = puma560::Puma560;
    // t, q1..q6, qd1..qd6, qdd1..qdd6 (any further columns ignored).
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .take(19)
                .map(|x| x.trim().parse().expect("a number"))
                .collect()
        })
        .collect();
    let taus: Vec<V6> = rows
        .iter()
        .map(|r| {
            let v = |k: usize| V6::from_column_slice(&r[1 + 6 * k..7 + 6 * k]);
            arm.inverse_dynamics(&v(0), &v(1), &v(2))
        })
        .collect();
    // A seeded normal generator (xorshift and Box–Muller): the same data every run.
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut normal =
        || (-2.0 * uniform().ln()).sqrt() * (2.0 * std::f64::consts::PI * uniform()).cos();
    let range: Vec<f64> = (0..6)
        .map(|j| {
            let (lo, hi) = taus
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), t| (a.min(t[j]), b.max(t[j])));
            hi - lo
        })
        .collect();
    println!("t,q1,q2,q3,q4,q5,q6,qd1,qd2,qd3,qd4,qd5,qd6,qdd1,qdd2,qdd3,qdd4,qdd5,qdd6,tau1,tau2,tau3,tau4,tau5,tau6");
    for (r, tau) in rows.iter().zip(&taus) {
        let mut line: Vec<String> = r.iter().map(|x| format!("{x:.12e}")).collect();
        line.extend((0..6).map(|j| format!("{:.12e}", tau[j] + sigma * range[j] * normal())));
        println!("{}", line.join(","));
    }
}
