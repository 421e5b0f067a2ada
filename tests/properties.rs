//! Properties of the derived model on random robots (revolute and prismatic joints, DH and MDH,
//! offsets, friction, rotors, symbolic lengths): B symmetric positive definite, Ḃ − 2C
//! skew-symmetric, C(q, 0) = 0, Newton–Euler equal to Lagrange (numerically and exactly).
#![allow(clippy::needless_range_loop)]

mod support;

use denavit::dynamics::lagrange::mass_matrix_derivative;
use denavit::dynamics::{
    inverse_dynamics, mass_matrix_rnea, state_values, Dynamics, Options, Terms,
};
use denavit::expr::{Evaluator, Expr, Normalizer, Symbol};
use proptest::prelude::*;
use support::{flat, random_robot, random_state, rel_err};

fn symbol_values() -> Vec<(Symbol, f64)> {
    vec![(Symbol::new("L"), 0.37), (Symbol::new("M"), 1.7)]
}

fn cholesky_ok(m: &[Vec<f64>]) -> bool {
    let n = m.len();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                let d = m[i][i] - s;
                if d <= 1e-12 {
                    return false;
                }
                l[i][i] = d.sqrt();
            } else {
                l[i][j] = (m[i][j] - s) / l[j][j];
            }
        }
    }
    true
}

fn eval_matrix(m: &[Vec<Expr>], ev: &mut Evaluator) -> Vec<Vec<f64>> {
    m.iter()
        .map(|r| r.iter().map(|e| ev.eval(*e).expect("bound")).collect())
        .collect()
}

fn check_numeric(seed: u64, symbolic: bool) {
    let robot = random_robot(seed, 4, symbolic);
    let n = robot.dof();
    let d = Dynamics::derive(&robot, Options::default());
    let (q, qd, qdd) = random_state(seed, n);
    let mut values = symbol_values();
    values.extend(state_values(&robot, &q, &qd, &qdd));
    let m = d.eval(&values).expect("bound");
    // B symmetric positive definite.
    for i in 0..n {
        for j in 0..n {
            assert_eq!(m.mass_matrix[i][j], m.mass_matrix[j][i]);
        }
    }
    assert!(
        cholesky_ok(&m.mass_matrix),
        "B not positive definite: {:?}",
        m.mass_matrix
    );
    // Ḃ − 2C skew-symmetric.
    let bdot = mass_matrix_derivative(&d.mass_matrix, &robot.q(), &robot.qd());
    let mut ev = Evaluator::new(values.clone());
    let bd = eval_matrix(&bdot, &mut ev);
    let scale = flat(&bd)
        .iter()
        .chain(flat(&m.coriolis_matrix).iter())
        .fold(1.0f64, |a, x| a.max(x.abs()));
    for i in 0..n {
        for j in 0..n {
            let s =
                bd[i][j] - 2.0 * m.coriolis_matrix[i][j] + bd[j][i] - 2.0 * m.coriolis_matrix[j][i];
            assert!(
                s.abs() < 1e-10 * scale,
                "Bdot - 2C not skew at ({i},{j}): {s}"
            );
        }
    }
    // C(q, 0) = 0.
    let mut at_rest = symbol_values();
    at_rest.extend(state_values(&robot, &q, &vec![0.0; n], &qdd));
    let c0 = eval_matrix(&d.coriolis_matrix, &mut Evaluator::new(at_rest));
    assert!(flat(&c0).iter().all(|x| *x == 0.0), "C(q, 0) = {c0:?}");
    // Newton–Euler (numeric instance) = Lagrange (symbolic, evaluated), drives included.
    let chain = robot.instance_f64(&symbol_values()).expect("bound");
    let ne = inverse_dynamics(&chain, &q, &qd, &qdd, Terms::ALL);
    assert!(
        rel_err(&ne, &m.tau, 1.0) < 1e-10,
        "tau: NE {ne:?} vs Lagrange {:?}",
        m.tau
    );
    let b = mass_matrix_rnea(&chain, &q);
    assert!(
        rel_err(&flat(&b), &flat(&m.mass_matrix), 1.0) < 1e-10,
        "B: NE vs Lagrange"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn numeric_robots(seed in any::<u64>()) {
        check_numeric(seed, false);
    }

    #[test]
    fn robots_with_symbolic_lengths(seed in any::<u64>()) {
        check_numeric(seed, true);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// The symbolic Newton–Euler τ and the Lagrange τ have the same normal form.
    #[test]
    fn newton_euler_equals_lagrange_exactly(seed in any::<u64>(), symbolic in any::<bool>(), coriolis in any::<bool>()) {
        let robot = random_robot(seed, 3, symbolic);
        let options = Options { coriolis };
        let d = Dynamics::derive(&robot, options);
        let ne = Dynamics::tau_newton_euler(&robot, options);
        let mut nf = Normalizer::new();
        for i in 0..robot.dof() {
            prop_assert!(nf.poly(d.tau[i] - ne[i]).is_zero(), "joint {}: {}", i, nf.normalize(d.tau[i] - ne[i]));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// The fast normal form (C and τ built from B's polynomials) equals the expansion of the DAG.
    #[test]
    fn normal_form_from_polynomials_equals_expansion(seed in any::<u64>(), symbolic in any::<bool>()) {
        let robot = random_robot(seed, 3, symbolic);
        let d = Dynamics::derive(&robot, Options::default());
        let fast = d.normal_form(&robot);
        let mut nf = Normalizer::new();
        for i in 0..robot.dof() {
            prop_assert_eq!(nf.normalize(d.tau[i]), fast.tau[i]);
            for j in 0..robot.dof() {
                prop_assert_eq!(nf.normalize(d.coriolis_matrix[i][j]), fast.coriolis_matrix[i][j]);
                prop_assert_eq!(nf.normalize(d.mass_matrix[i][j]), fast.mass_matrix[i][j]);
            }
        }
    }
}

/// The end-effector Jacobian against central differences of the forward kinematics.
fn check_jacobian(seed: u64) {
    use denavit::kinematics::{end_effector_jacobian, forward_kinematics};
    let robot = random_robot(seed, 5, true);
    let chain = robot.instance_f64(&symbol_values()).expect("bound");
    let n = robot.dof();
    let (q, _, _) = random_state(seed, n);
    let frames = forward_kinematics(&chain, &q);
    let jac = end_effector_jacobian(&chain, &frames);
    let h = 1e-6;
    for j in 0..n {
        let (mut qp, mut qm) = (q.clone(), q.clone());
        qp[j] += h;
        qm[j] -= h;
        let (tp, tm) = (
            forward_kinematics(&chain, &qp),
            forward_kinematics(&chain, &qm),
        );
        let (tp, tm) = (tp.end_effector(), tm.end_effector());
        for k in 0..3 {
            let dp = (tp.pos[k] - tm.pos[k]) / (2.0 * h);
            assert!((dp - jac[j][k]).abs() < 1e-6, "linear row {k}, joint {j}");
        }
        // ω× = Ṙ Rᵀ: the angular column from the rotation's derivative.
        let r = &frames.end_effector().rot;
        let dr = |a: usize, b: usize| (tp.rot[a][b] - tm.rot[a][b]) / (2.0 * h);
        let w = |a: usize, b: usize| (0..3).map(|k| dr(a, k) * r[b][k]).sum::<f64>();
        let omega = [w(2, 1), w(0, 2), w(1, 0)];
        for k in 0..3 {
            assert!(
                (omega[k] - jac[j][3 + k]).abs() < 1e-6,
                "angular row {k}, joint {j}"
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn end_effector_jacobian_matches_finite_differences(seed in any::<u64>()) {
        check_jacobian(seed);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// The composite rigid body algorithm gives the Lagrange B exactly, with the composite
    /// inertias moved through each joint's whole transform and stepwise.
    #[test]
    fn crba_equals_lagrange_exactly(seed in any::<u64>(), symbolic in any::<bool>()) {
        use denavit::dynamics::crba::{mass_matrix_crba, mass_matrix_crba_by, Transport};
        use denavit::dynamics::newton_euler::State;
        use denavit::scalar::Trig;
        let robot = random_robot(seed, 3, symbolic);
        let d = Dynamics::derive(&robot, Options::default());
        let chain = robot.instance();
        let sym = |v: Vec<Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
        let (q, qd, qdd) = (sym(robot.q()), sym(robot.qd()), sym(robot.qdd()));
        let positions = chain.joint_positions(&q);
        let trig = Expr::cos_sin(&positions);
        let state = State { q: &positions, trig: &trig, qd: &qd, qdd: &qdd, base: None };
        let forms = [
            mass_matrix_crba(&chain, &state),
            mass_matrix_crba_by(&chain, Transport::Stepwise, &state),
        ];
        let mut nf = Normalizer::new();
        for b in forms {
            for i in 0..robot.dof() {
                for j in 0..robot.dof() {
                    prop_assert!(nf.poly(b[i][j] - d.mass_matrix[i][j]).is_zero(), "b{}{}", i, j);
                }
            }
        }
    }
}

/// The recursive Coriolis matrix (numeric instance) against the Lagrange C of the Christoffel
/// symbols (symbolic, evaluated), on random robots with prismatic joints, rotors and friction.
fn check_recursive_coriolis(seed: u64, symbolic: bool) {
    use denavit::dynamics::coriolis::coriolis_matrix;
    use denavit::dynamics::newton_euler::State;
    let robot = random_robot(seed, 5, symbolic);
    let n = robot.dof();
    let d = Dynamics::derive(&robot, Options::default());
    let (q, qd, qdd) = random_state(seed, n);
    let mut values = symbol_values();
    values.extend(state_values(&robot, &q, &qd, &qdd));
    let m = d.eval(&values).expect("bound");
    let chain = robot.instance_f64(&symbol_values()).expect("bound");
    let positions = chain.joint_positions(&q);
    let trig: Vec<(f64, f64)> = positions.iter().map(|x| (x.cos(), x.sin())).collect();
    let zero = vec![0.0; n];
    let c = coriolis_matrix(
        &chain,
        &State {
            q: &positions,
            trig: &trig,
            qd: &qd,
            qdd: &zero,
            base: None,
        },
    );
    let e = rel_err(&flat(&c), &flat(&m.coriolis_matrix), 1.0);
    assert!(
        e < 1e-10,
        "C: recursive {c:?} vs Christoffel {:?}",
        m.coriolis_matrix
    );
    // The same pairs carried four wrenches at a time (the generated code's form); two joints
    // carry too few wrenches for a vector.
    let lanes = denavit::dynamics::coriolis_lanes::coriolis_lanes(
        &chain,
        &State {
            q: &positions,
            trig: &trig,
            qd: &qd,
            qdd: &zero,
            base: None,
        },
        &|e: &f64| *e,
    );
    match lanes {
        Some((scalar, program)) => {
            let lanes = program.evaluate(&scalar);
            let e = rel_err(&flat(&lanes), &flat(&c), 1.0);
            assert!(e < 1e-12, "C: in lanes {lanes:?} vs recursive {c:?}");
        }
        None => assert!(n <= 2, "no lane program for {n} joints"),
    }
    // C q̇ = Newton–Euler(q, q̇, 0) − g(q), without the drives.
    let cqd: Vec<f64> = (0..n)
        .map(|i| (0..n).map(|j| c[i][j] * qd[j]).sum())
        .collect();
    let ne = inverse_dynamics(&chain, &q, &qd, &zero, Terms::RIGID);
    let g = inverse_dynamics(&chain, &q, &zero, &zero, Terms::RIGID);
    let want: Vec<f64> = ne.iter().zip(&g).map(|(a, b)| a - b).collect();
    assert!(
        rel_err(&cqd, &want, 1.0) < 1e-10,
        "C qd {cqd:?} vs NE {want:?}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn recursive_coriolis_equals_christoffel(seed in any::<u64>(), symbolic in any::<bool>()) {
        check_recursive_coriolis(seed, symbolic);
    }
}

/// A C computed from the symbolic state `(q, trig, q̇)` has the same normal form as the Lagrange C,
/// entry by entry, on a random 3-joint robot.
fn check_exact_coriolis(
    seed: u64,
    symbolic: bool,
    c_of: impl Fn(
        &denavit::model::Robot,
        &denavit::dynamics::newton_euler::State<Expr>,
    ) -> Vec<Vec<Expr>>,
) -> Result<(), TestCaseError> {
    use denavit::dynamics::newton_euler::State;
    let robot = random_robot(seed, 3, symbolic);
    let n = robot.dof();
    let d = Dynamics::derive(&robot, Options::default());
    let sym = |v: Vec<Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
    let (q, qd) = (sym(robot.q()), sym(robot.qd()));
    let positions = robot.instance().joint_positions(&q);
    let trig: Vec<(Expr, Expr)> = positions.iter().map(|x| (x.cos(), x.sin())).collect();
    let zero = vec![Expr::zero(); n];
    let c = c_of(
        &robot,
        &State {
            q: &positions,
            trig: &trig,
            qd: &qd,
            qdd: &zero,
            base: None,
        },
    );
    let mut nf = Normalizer::new();
    for i in 0..n {
        for j in 0..n {
            let diff = c[i][j] - d.coriolis_matrix[i][j];
            prop_assert!(
                nf.poly(diff).is_zero(),
                "c_{}{}: {}",
                i,
                j,
                nf.normalize(diff)
            );
        }
    }
    Ok(())
}

fn check_exact_dtau_in_lanes(seed: u64, symbolic: bool) -> Result<(), TestCaseError> {
    use denavit::dynamics::newton_euler::State;
    use denavit::dynamics::rnea_derivatives::tau_derivatives_in_lanes;
    use denavit::intermediates::{bind, naming};
    let robot = random_robot(seed, 4, symbolic);
    let n = robot.dof();
    let d = Dynamics::derive(&robot, Options::default());
    let sym = |v: Vec<Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
    let (q, qd, qdd) = (sym(robot.q()), sym(robot.qd()), sym(robot.qdd()));
    let positions = robot.instance().joint_positions(&q);
    let trig: Vec<(Expr, Expr)> = positions.iter().map(|x| (x.cos(), x.sin())).collect();
    let x = State {
        q: &positions,
        trig: &trig,
        qd: &qd,
        qdd: &qdd,
        base: None,
    };
    let chain = robot.instance();
    let (lanes, names) = naming(|| {
        tau_derivatives_in_lanes(&chain, &chain.link_inertias(), &x, &|e: &Expr| bind(*e))
    });
    let Some((scalar, program)) = lanes else {
        prop_assert!(n < 2, "no lane program for {} joints", n);
        return Ok(());
    };
    let mut back = denavit::expr::Substitution::recursive(names);
    let got = program.evaluate(&scalar);
    let dq = denavit::expr::jacobian(
        &Dynamics::tau_newton_euler(&robot, Options::default()),
        &robot.q(),
    );
    let mut nf = Normalizer::new();
    for i in 0..n {
        for k in 0..n {
            let two_c = d.coriolis_matrix[i][k] + d.coriolis_matrix[i][k];
            for (what, e, want) in [
                ("dtau/dq", got[i][k], dq[i][k]),
                ("2C", got[i][n + k], two_c),
            ] {
                let diff = back.apply(e) - want;
                prop_assert!(
                    nf.poly(diff).is_zero(),
                    "{} {}{} in lanes differs",
                    what,
                    i,
                    k
                );
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    /// The recursive Coriolis matrix on the symbolic chain has the same normal form as the Lagrange C.
    #[test]
    fn recursive_coriolis_equals_christoffel_exactly(seed in any::<u64>(), symbolic in any::<bool>()) {
        check_exact_coriolis(seed, symbolic, |robot, x| {
            denavit::dynamics::coriolis::coriolis_matrix(&robot.instance(), x)
        })?;
    }

    /// The same with its carried quantities named and the names used once put back, as the
    /// generated code has it (the remaining names replaced by their definitions to compare).
    #[test]
    fn named_recursive_coriolis_equals_christoffel_exactly(seed in any::<u64>(), symbolic in any::<bool>()) {
        use denavit::intermediates::{bind, inline_single_use, naming};
        check_exact_coriolis(seed, symbolic, |robot, x| {
            let (c, names) = naming(|| {
                denavit::dynamics::coriolis::coriolis_matrix_with(&robot.instance(), x, &|e: &Expr| bind(*e))
            });
            let flat: Vec<Expr> = c.iter().flatten().copied().collect();
            let inlined = inline_single_use(&flat, &names);
            let mut back = denavit::expr::Substitution::recursive(names);
            inlined.chunks(c.len()).map(|r| r.iter().map(|e| back.apply(*e)).collect()).collect()
        })?;
    }

    /// The same carried four wrenches at a time in lanes (the generated code's vector form), the
    /// program evaluated on the expressions.
    #[test]
    fn coriolis_in_lanes_equals_christoffel_exactly(seed in any::<u64>(), symbolic in any::<bool>()) {
        use denavit::intermediates::{bind, naming};
        check_exact_coriolis(seed, symbolic, |robot, x| {
            let (lanes, names) = naming(|| {
                denavit::dynamics::coriolis_lanes::coriolis_lanes(&robot.instance(), x, &|e: &Expr| bind(*e))
            });
            let c = match lanes {
                Some((scalar, program)) => program.evaluate(&scalar),
                None => {
                    assert!(robot.dof() <= 2, "no lane program for {} joints", robot.dof());
                    denavit::dynamics::coriolis::coriolis_matrix(&robot.instance(), x)
                }
            };
            let mut back = denavit::expr::Substitution::recursive(names);
            c.iter().map(|r| r.iter().map(|e| back.apply(*e)).collect()).collect()
        })?;
    }

    /// ∂τ/∂q and C with their pairs carried in lanes (the generated ∂τ's vector form, names bound
    /// as there, the program evaluated on the expressions) are Newton–Euler's τ differentiated and
    /// 2 × the Lagrange C, exactly; with up to four joints (one to three vectors).
    #[test]
    fn dtau_in_lanes_is_the_derivative_exactly(seed in any::<u64>(), symbolic in any::<bool>()) {
        check_exact_dtau_in_lanes(seed, symbolic)?;
    }

    /// The generated code's C (½(Ḃ + P − Pᵀ) from ∂B/∂q_k of the composite rigid body B) has the
    /// same normal form as the Lagrange C.
    #[test]
    fn coriolis_from_crba_derivatives_equals_christoffel_exactly(seed in any::<u64>(), symbolic in any::<bool>()) {
        use denavit::dynamics::lagrange::coriolis_from_derivatives;
        use denavit::dynamics::crba::mass_matrix_crba;
        check_exact_coriolis(seed, symbolic, |robot, x| {
            let n = robot.dof();
            let zero = vec![Expr::zero(); n];
            let still = denavit::dynamics::newton_euler::State { qd: &zero, qdd: &zero, ..*x };
            let b = mass_matrix_crba(&robot.instance(), &still);
            let dk: Vec<Vec<Vec<Expr>>> = robot
                .q()
                .into_iter()
                .map(|s| b.iter().map(|r| r.iter().map(|e| denavit::expr::diff(*e, s)).collect()).collect())
                .collect();
            coriolis_from_derivatives(&dk, x.qd)
        })?;
    }
}
