//! The linear parameterisation τ = Y·Π: the seed's Exercise 1.3 exactly, Y·Π = τ exactly on random
//! robots, Y free of the dynamic parameters, the count of base parameters against the numerical
//! rank, and the counts that SymPyBotics and OpenSYMORO agree on.
#![allow(clippy::needless_range_loop)]

mod support;

use denavit::dynamics::base::{dynamic_symbols, LinearModel, Parameterisation};
use denavit::dynamics::{state_values, Dynamics, Options};
use denavit::expr::{
    equivalent, free_symbols, normal_form, Evaluator, Expr, Normalizer, Substitution, Symbol,
};
use denavit::model::Robot;
use nalgebra::DMatrix;
use proptest::prelude::*;
use support::{data_robot, e, example, random_robot_with, random_state};

/// Y·Π − τ in normal form, per joint.
fn residual(robot: &Robot, m: &LinearModel, options: Options) -> Vec<Expr> {
    let d = Dynamics::derive(robot, options);
    // Standard parameters are written back in the file's data so both sides use the same symbols.
    let mut back = Substitution::new(m.standard.iter().map(|(p, v)| (p.symbol(), *v)).collect());
    (0..robot.dof())
        .map(|i| {
            let yp: Vec<Expr> = m.regressor[i]
                .iter()
                .zip(&m.parameters)
                .map(|(y, p)| *y * back.apply(*p))
                .collect();
            normal_form(Expr::add_all(yp) - d.tau[i])
        })
        .collect()
}

#[test]
fn seed_exercise_1_3() {
    let (_, robot) = example("pr_arm");
    for coriolis in [false, true] {
        let m = LinearModel::derive(&robot, Options { coriolis }, Parameterisation::File)
            .expect("derives");
        assert_eq!(m.parameters.len(), 3);
        let centrifugal = if coriolis {
            " - sin(theta2)*theta2_d^2"
        } else {
            ""
        };
        let want: [(&str, [String; 2]); 3] = [
            ("m1 + m2", ["d1_dd".into(), "0".into()]),
            (
                "m2*l2",
                [
                    format!("cos(theta2)*theta2_dd{centrifugal}"),
                    "cos(theta2)*d1_dd - g*sin(theta2)".into(),
                ],
            ),
            ("m2*l2^2 + I2", ["0".into(), "theta2_dd".into()]),
        ];
        for (pi, column) in &want {
            let k = m
                .parameters
                .iter()
                .position(|p| equivalent(*p, e(pi)))
                .unwrap_or_else(|| panic!("Π has no {pi}: {:?}", m.parameters));
            for i in 0..2 {
                assert!(
                    equivalent(m.regressor[i][k], e(&column[i])),
                    "Y[{i}] for {pi}: {}",
                    normal_form(m.regressor[i][k])
                );
            }
        }
        assert!(residual(&robot, &m, Options { coriolis })
            .iter()
            .all(|r| r.is_zero()));
    }
}

#[test]
fn seed_snapshot() {
    use denavit::output::{latex, text, Quantity};
    let (src, robot) = example("pr_arm");
    let settings = support::snapshot_settings("seed", &src);
    for (coriolis, tag) in [(false, "no_coriolis_"), (true, "")] {
        let options = Options { coriolis };
        let m = LinearModel::derive(&robot, options, Parameterisation::File)
            .expect("derives")
            .normal_form();
        let d = Dynamics::derive(&robot, options).normal_form(&robot);
        settings.bind(|| {
            insta::assert_snapshot!(
                format!("pr_arm__{tag}Y_Pi_text"),
                text(&robot, &d, Some(&m), &[Quantity::Y])
            );
            insta::assert_snapshot!(
                format!("pr_arm__{tag}Y_Pi_latex"),
                latex(&robot, &d, Some(&m), &[Quantity::Y])
            );
        });
    }
}

fn count(name: &str) -> usize {
    let robot = data_robot(name);
    LinearModel::derive(&robot, Options::default(), Parameterisation::Standard)
        .expect("derives")
        .parameters
        .len()
}

#[test]
fn stäubli_rx90_has_36_base_parameters_and_52_with_drives() {
    assert_eq!(count("rx90"), 36);
    assert_eq!(count("rx90_drives"), 52);
}

#[test]
fn symbolic_lengths_group_like_numbers() {
    let sym = data_robot("rx90_symbolic");
    let m =
        LinearModel::derive(&sym, Options::default(), Parameterisation::Standard).expect("derives");
    assert_eq!(m.parameters.len(), 36);
    let num = LinearModel::derive(
        &data_robot("rx90"),
        Options::default(),
        Parameterisation::Standard,
    )
    .expect("derives");
    let at = [
        (Symbol::new("D3"), e("0.45")),
        (Symbol::new("RL4"), e("0.45")),
    ];
    for (a, b) in m.parameters.iter().zip(&num.parameters) {
        assert!(equivalent(denavit::expr::subs(*a, &at), *b), "{a} vs {b}");
    }
    assert!(
        m.parameters
            .iter()
            .any(|p| free_symbols([*p]).contains(&Symbol::new("D3"))),
        "D3 appears in a grouping"
    );
}

#[test]
fn lwr_7r_has_43_and_puma_36() {
    assert_eq!(count("lwr7"), 43);
    let puma = example("puma560").1;
    assert_eq!(
        LinearModel::derive(&puma, Options::default(), Parameterisation::Standard)
            .expect("derives")
            .parameters
            .len(),
        36
    );
}

/// Numerical rank of the regressor in the file's parameters: the columns of τ grouped by
/// monomials of the dynamic parameters, sampled at random states.
fn numerical_rank(robot: &Robot, values: &[(Symbol, f64)]) -> usize {
    let d = Dynamics::derive(robot, Options::default());
    let dynamic = dynamic_symbols(robot);
    let mut nf = Normalizer::new();
    let grouped: Vec<Vec<(Expr, Expr)>> = d
        .tau
        .iter()
        .map(|t| {
            nf.poly(*t)
                .group_by(|a| a.as_symbol().is_some_and(|s| dynamic.contains(&s)))
        })
        .collect();
    let mut monos: Vec<Expr> = grouped.iter().flatten().map(|(m, _)| *m).collect();
    monos.sort_by_key(|m| m.to_string());
    monos.dedup();
    let n = robot.dof();
    let samples = monos.len() / n + 3;
    let mut rows = Vec::new();
    for s in 0..samples {
        let (q, mut qd, qdd) = random_state(s as u64 * 7919 + 1, n);
        // Some joints at rest, so that sgn(q̇)² is told apart from a constant.
        if s % 3 == 0 {
            qd[s % n] = 0.0;
        }
        let mut vals = values.to_vec();
        vals.extend(state_values(robot, &q, &qd, &qdd));
        let mut ev = Evaluator::new(vals);
        for g in &grouped {
            rows.push(
                monos
                    .iter()
                    .map(|m| {
                        g.iter()
                            .find(|(k, _)| k == m)
                            .map_or(0.0, |(_, c)| ev.eval(*c).expect("bound"))
                    })
                    .collect::<Vec<f64>>(),
            );
        }
    }
    let mat = DMatrix::from_fn(rows.len(), monos.len(), |i, j| rows[i][j]);
    let sv = mat.svd(false, false).singular_values;
    let top = sv.iter().cloned().fold(0.0, f64::max);
    sv.iter().filter(|x| **x > top * 1e-9).count()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn y_times_pi_is_tau_exactly(seed in any::<u64>(), symbolic in any::<bool>(), coriolis in any::<bool>(), standard in any::<bool>()) {
        let robot = random_robot_with(seed, 3, symbolic, false);
        let options = Options { coriolis };
        let p = if standard { Parameterisation::Standard } else { Parameterisation::File };
        let m = LinearModel::derive(&robot, options, p).expect("derives");
        for (i, r) in residual(&robot, &m, options).iter().enumerate() {
            prop_assert!(r.is_zero(), "joint {}: Y·Π − τ = {}", i, r);
        }
        // Y holds no dynamic parameter.
        let dynamic = dynamic_symbols(&robot);
        let in_y = free_symbols(m.regressor.iter().flatten().copied());
        prop_assert!(in_y.iter().all(|s| !dynamic.contains(s)), "Y has {:?}", in_y);
    }

    #[test]
    fn base_count_is_the_numerical_rank(seed in any::<u64>()) {
        let robot = random_robot_with(seed, 4, true, false);
        let m = LinearModel::derive(&robot, Options::default(), Parameterisation::File).expect("derives");
        let values = [(Symbol::new("L"), 0.37), (Symbol::new("M"), 1.7)];
        prop_assert_eq!(m.parameters.len(), numerical_rank(&robot, &values));
    }

    /// With `--parameters standard`, on numeric random robots with prismatic joints, offsets, MDH
    /// and generic angles: as many base parameters as the rank of Y_std, and Y·Π = τ.
    #[test]
    fn standard_base_count_is_the_numerical_rank(seed in any::<u64>()) {
        let robot = random_robot_with(seed, 4, false, true);
        let m = LinearModel::derive(&robot, Options::default(), Parameterisation::Standard).expect("derives");
        prop_assert_eq!(m.parameters.len(), support::standard_rank(&robot));
    }
}

/// A generic (not a multiple of π/2) angle makes the grouping coefficients rational functions of
/// its sine and cosine.
#[test]
fn generic_angles_give_rational_coefficients() {
    for seed in [11u64, 12, 13] {
        let robot = random_robot_with(seed, 2, false, true);
        for p in [Parameterisation::Standard, Parameterisation::File] {
            let m = LinearModel::derive(&robot, Options::default(), p).expect("derives");
            assert!(
                residual(&robot, &m, Options::default())
                    .iter()
                    .all(|r| r.is_zero()),
                "seed {seed}"
            );
        }
    }
}

#[test]
fn eval_values_reproduce_tau() {
    for name in ["puma560", "panda"] {
        let robot = example(name).1;
        let m = LinearModel::derive(&robot, Options::default(), Parameterisation::File)
            .expect("derives");
        assert_eq!(
            m.parameterisation,
            Parameterisation::Standard,
            "a numeric file uses the standard parameters"
        );
        let pi = m.parameter_values(&[]).expect("numbers");
        let d = Dynamics::derive(&robot, Options::default());
        let (q, qd, qdd) = random_state(5, robot.dof());
        let mut ev = Evaluator::new(state_values(&robot, &q, &qd, &qdd));
        for i in 0..robot.dof() {
            let yp: f64 = m.regressor[i]
                .iter()
                .zip(&pi)
                .map(|(y, p)| ev.eval(*y).expect("bound") * p)
                .sum();
            let tau = ev.eval(d.tau[i]).expect("bound");
            assert!(
                (yp - tau).abs() < 1e-9 * tau.abs().max(1.0),
                "{name} joint {i}: {yp} vs {tau}"
            );
        }
    }
}
