//! The generated code's graph (and its vector code) evaluated node by node, for random robots,
//! against the engine's numeric recursions: C(q, q̇) and τ. The compiled files of
//! `tests/generated.rs` check the lowering to Rust; this checks what is lowered, on robots of
//! every shape (revolute and prismatic, DH and MDH, offsets, twists, symbols).

mod support;

use denavit::dynamics::base::Parameterisation;
use denavit::dynamics::coriolis::coriolis_matrix;
use denavit::dynamics::newton_euler::State;
use denavit::dynamics::{inverse_dynamics, Terms};
use denavit::expr::Symbol;
use denavit_codegen::{Input, LaneOp, Op, Output, Power, RobotCode};
use support::{random_robot, random_state, rel_err};

/// Every node's value at (q, q̇, q̈) and the fields' values.
fn evaluate(
    code: &RobotCode,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    fields: &[(Symbol, f64)],
) -> Vec<f64> {
    let mut v: Vec<f64> = Vec::with_capacity(code.graph.nodes.len());
    for op in &code.graph.nodes {
        let x = match op {
            Op::Const(c) => *c,
            Op::Input(Input::Entry("q", i)) => q[*i],
            Op::Input(Input::Entry("qd", i)) => qd[*i],
            Op::Input(Input::Entry("qdd", i)) => qdd[*i],
            Op::Input(Input::Field(name)) => fields
                .iter()
                .find(|(s, _)| &*s.name() == name.as_str())
                .map(|(_, x)| *x)
                .unwrap_or(f64::NAN),
            Op::Input(Input::Path(p)) if *p == denavit::generate::PI => std::f64::consts::PI,
            Op::Input(_) => f64::NAN,
            Op::Add(c, ts) => c + ts.iter().map(|(t, k)| k * v[*t]).sum::<f64>(),
            Op::Mul(c, fs) => {
                c * fs
                    .iter()
                    .map(|(f, p)| match p {
                        Power::Int(n) => v[*f].powi(*n),
                        Power::Sqrt => v[*f].sqrt(),
                        Power::Real(r) => v[*f].powf(*r),
                    })
                    .product::<f64>()
            }
            Op::Sin(a) => v[*a].sin(),
            Op::Cos(a) => v[*a].cos(),
            Op::Tan(a) => v[*a].tan(),
            Op::Atan(a) => v[*a].atan(),
            Op::Atan2(y, x) => v[*y].atan2(v[*x]),
            Op::Sign(a) => {
                if v[*a] == 0.0 {
                    0.0
                } else {
                    v[*a].signum()
                }
            }
        };
        v.push(x);
    }
    v
}

/// A function's outputs, row-major, with its vector code added.
fn outputs(code: &RobotCode, name: &str, v: &[f64]) -> Vec<f64> {
    let f = code
        .functions
        .iter()
        .find(|f| f.name == name)
        .expect("generated function");
    let mut out: Vec<f64> = match &f.output {
        Output::Vector(ids) => ids.iter().map(|i| v[*i]).collect(),
        Output::Matrix { entries, .. } | Output::Blocks { entries, .. } => {
            entries.iter().map(|i| v[*i]).collect()
        }
    };
    if let Some(lanes) = &f.lanes {
        let mut vec4: Vec<[f64; 4]> = Vec::new();
        for op in &lanes.ops {
            let x = match op {
                LaneOp::Pack(ids) => ids.map(|i| v[i]),
                LaneOp::Lin(terms) => std::array::from_fn(|l| {
                    terms
                        .iter()
                        .map(|(d, c)| v[*c] * d.map_or(1.0, |d| vec4[d][l]))
                        .sum()
                }),
                LaneOp::Product(c, factors) => std::array::from_fn(|l| {
                    v[*c] * factors.iter().map(|d| vec4[*d][l]).product::<f64>()
                }),
            };
            vec4.push(x);
        }
        for (e, reads) in &lanes.entries {
            for &(d, l, negated) in reads {
                out[*e] += if negated { -vec4[d][l] } else { vec4[d][l] };
            }
        }
    }
    out
}

#[test]
fn generated_graph_matches_the_engine_on_random_robots() {
    let values = vec![(Symbol::new("L"), 0.37), (Symbol::new("M"), 1.7)];
    let mut with_lanes = 0;
    for seed in 0..24u64 {
        let symbolic = seed % 3 == 0;
        let robot = random_robot(seed, if symbolic { 5 } else { 7 }, symbolic);
        let n = robot.dof();
        let code = match denavit::generate::robot_code(&robot, "random", Parameterisation::File) {
            Ok(c) => c,
            Err(e) => panic!("seed {seed}: {e}"),
        };
        if code.functions.iter().any(|f| f.lanes.is_some()) {
            with_lanes += 1;
        }
        let chain = robot.instance_f64(&values).expect("bound");
        let (q, qd, qdd) = random_state(seed + 7, n);
        let v = evaluate(&code, &q, &qd, &qdd, &values);
        let trig: Vec<(f64, f64)> = q.iter().map(|x| (x.cos(), x.sin())).collect();
        let zero = vec![0.0; n];
        let c = coriolis_matrix(
            &chain,
            &State {
                q: &q,
                trig: &trig,
                qd: &qd,
                qdd: &zero,
                base: None,
            },
        );
        let want: Vec<f64> = c.iter().flatten().copied().collect();
        let got = outputs(&code, "coriolis_matrix", &v);
        let e = rel_err(&got, &want, 1.0);
        assert!(
            e < 1e-12,
            "seed {seed} ({n} joints): C relative error {e:e}"
        );
        let tau = inverse_dynamics(&chain, &q, &qd, &qdd, Terms::ALL);
        let e = rel_err(&outputs(&code, "inverse_dynamics", &v), &tau, 1.0);
        assert!(
            e < 1e-12,
            "seed {seed} ({n} joints): tau relative error {e:e}"
        );
    }
    assert!(
        with_lanes >= 3,
        "only {with_lanes} of the random robots have vector code"
    );
}
