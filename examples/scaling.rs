//! How derivation time and memory grow with the number of joints (2 to 12): a chain that repeats
//! the Panda's modified DH rows, every inertial parameter symbolic (ten per link). Each size runs
//! in a fresh thread, so it starts from an empty expression arena.
//!
//! cargo run --release --example scaling [-- MAX_JOINTS [MAX_JOINTS_FOR_NORMAL_FORM]]

use denavit::dynamics::{Dynamics, Options};
use denavit::expr::{Expr, Normalizer};
use denavit::model::{Convention, DhRow, Inertial, JointType, Robot};
use std::time::Instant;

fn e(s: &str) -> Expr {
    denavit::expr::parse(s).expect("constant")
}

fn chain(n: usize) -> Robot {
    let d = ["0.333", "0", "0.316", "0", "0.384", "0", "0.107"];
    let a = ["0", "0", "0", "0.0825", "-0.0825", "0", "0.088"];
    let alpha = ["0", "-pi/2", "pi/2", "pi/2", "-pi/2", "pi/2", "pi/2"];
    let rows = (0..n)
        .map(|i| {
            let s = |p: &str| Expr::sym(&format!("{p}{}", i + 1));
            DhRow {
                kind: JointType::Revolute,
                name: None,
                theta: Expr::zero(),
                d: e(d[i % 7]),
                a: e(a[i % 7]),
                alpha: e(alpha[i % 7]),
                offset: Expr::zero(),
                link: Inertial {
                    mass: s("m"),
                    com: [s("cx"), s("cy"), s("cz")],
                    inertia: [
                        [s("Ixx"), s("Ixy"), s("Ixz")],
                        [s("Ixy"), s("Iyy"), s("Iyz")],
                        [s("Ixz"), s("Iyz"), s("Izz")],
                    ],
                },
                friction: None,
                rotor: None,
            }
        })
        .collect();
    Robot::from_dh(
        "chain",
        Convention::Mdh,
        [Expr::zero(), Expr::zero(), e("-g")],
        rows,
    )
}

fn peak_rss_mib() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    let kib = status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse::<f64>().ok());
    kib.unwrap_or(f64::NAN) / 1024.0
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let max = args.first().copied().unwrap_or(12);
    let max_nf = args.get(1).copied().unwrap_or(7);
    println!("| joints | B, C, g, tau (ms) | arena nodes | Newton-Euler tau (ms) | normal form of B, C, g, tau (ms) | terms of tau_1 | peak RSS (MiB) |");
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    for n in 2..=max {
        std::thread::spawn(move || {
            let robot = chain(n);
            let t = Instant::now();
            let d = Dynamics::derive(&robot, Options::default());
            let t_derive = t.elapsed();
            let nodes = Expr::arena_size();
            let t = Instant::now();
            let ne = Dynamics::tau_newton_euler(&robot, Options::default());
            let t_ne = t.elapsed();
            std::hint::black_box(ne);
            let (t_nf, terms) = if n <= max_nf {
                let t = Instant::now();
                let full = d.normal_form(&robot);
                let terms = Normalizer::new().poly(full.tau[0]).len();
                (
                    format!("{:.0}", t.elapsed().as_secs_f64() * 1e3),
                    terms.to_string(),
                )
            } else {
                ("-".into(), "-".into())
            };
            println!(
                "| {n} | {:.1} | {nodes} | {:.2} | {t_nf} | {terms} | {:.0} |",
                t_derive.as_secs_f64() * 1e3,
                t_ne.as_secs_f64() * 1e3,
                peak_rss_mib()
            );
        })
        .join()
        .expect("size run");
    }
}
