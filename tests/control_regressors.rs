//! The regressors for control: Slotine–Li's Y_r with Y_r·Π = B q̈_r + C q̇_r + g + friction(q̇),
//! and the energies' y_T·Π = T, ∂(y_U·Π)/∂q = g; exactly on small robots (serial, trees,
//! symbolic lengths, friction and rotors), at random states on the bundled arms.
#![allow(clippy::needless_range_loop)]

mod support;

use denavit::dynamics::base::{LinearModel, Parameterisation};
use denavit::dynamics::energy::{kinetic_energy_regressor, potential_energy_regressor};
use denavit::dynamics::slotine_li::slotine_li_regressor;
use denavit::dynamics::{state_values, Dynamics, Options};
use denavit::expr::{free_symbols, normal_form, Derivative, Evaluator, Expr, Substitution, Symbol};
use denavit::model::Robot;
use support::{
    data_robot, example, random_robot_with, random_state, random_tree, random_tree_with, rel_err,
};

fn sym(v: Vec<Symbol>) -> Vec<Expr> {
    v.into_iter().map(Expr::symbol).collect()
}

/// Π in the file's symbols (the standard parameters written back in the file's data).
fn pi_of(m: &LinearModel) -> Vec<Expr> {
    let mut back = Substitution::new(m.standard.iter().map(|(p, v)| (p.symbol(), *v)).collect());
    m.parameters.iter().map(|p| back.apply(*p)).collect()
}

fn dot(y: &[Expr], pi: &[Expr]) -> Expr {
    Expr::add_all(y.iter().zip(pi).map(|(a, b)| *a * *b).collect::<Vec<_>>())
}

/// The linear model in the file's parameters, its Slotine–Li regressor, and the dynamics.
fn slotine_li_model(robot: &Robot, options: Options) -> (LinearModel, Vec<Vec<Expr>>, Dynamics) {
    let m = LinearModel::derive(robot, options, Parameterisation::File).expect("derives");
    let yr = slotine_li_regressor(robot, &m, options);
    (m, yr, Dynamics::derive(robot, options))
}

/// Small robots of every kind the exact checks run on (angles at multiples of π/2: with generic
/// ones the grouping's rational functions of sin(0.3) are not canonical in the normal form; the
/// numeric checks below take those).
fn small_robots() -> Vec<(String, Robot)> {
    let mut out = vec![("pr_arm".to_string(), example("pr_arm").1)];
    for seed in 0..6 {
        let symbolic = seed % 2 == 0;
        out.push((
            format!("chain {seed}"),
            random_robot_with(seed, 3, symbolic, false),
        ));
        out.push((
            format!("tree {seed}"),
            random_tree_with(100 + seed, 3, !symbolic, false),
        ));
    }
    out
}

/// A value for each of the robot's own symbols (lengths, masses), so that it can be evaluated.
fn constant_values(robot: &Robot) -> Vec<(Symbol, f64)> {
    free_symbols(robot.constants())
        .into_iter()
        .enumerate()
        .map(|(k, s)| (s, 0.7 + 0.1 * k as f64))
        .collect()
}

#[test]
fn slotine_li_is_b_qdd_r_plus_c_qd_r_plus_g_exactly() {
    for (name, robot) in small_robots() {
        let options = Options::default();
        let (m, yr, d) = slotine_li_model(&robot, options);
        let pi = pi_of(&m);
        let n = robot.dof();
        let (qd_r, qdd_r) = (sym(robot.qd_ref()), sym(robot.qdd_ref()));
        for i in 0..n {
            let mut want = vec![d.gravity[i], d.friction[i]];
            for j in 0..n {
                want.push(d.mass_matrix[i][j] * qdd_r[j]);
                want.push(d.coriolis_matrix[i][j] * qd_r[j]);
            }
            let r = normal_form(dot(&yr[i], &pi) - Expr::add_all(want));
            assert!(
                r.is_zero(),
                "{name}, joint {}: Y_r·Π − (B q̈_r + C q̇_r + g + F) = {r}",
                i + 1
            );
        }
        // At the actual state, Y_r is Y.
        let mut at_state = Substitution::new(
            robot
                .qd_ref()
                .into_iter()
                .zip(sym(robot.qd()))
                .chain(robot.qdd_ref().into_iter().zip(sym(robot.qdd())))
                .collect(),
        );
        for i in 0..n {
            for k in 0..m.parameters.len() {
                let r = normal_form(at_state.apply(yr[i][k]) - m.regressor[i][k]);
                assert!(r.is_zero(), "{name}: Y_r(q, q̇, q̇, q̈)[{i}][{k}] − Y = {r}");
            }
        }
    }
}

#[test]
fn energy_regressors_give_t_and_the_gravity_exactly() {
    for (name, robot) in small_robots() {
        let options = Options::default();
        let m = LinearModel::derive(&robot, options, Parameterisation::File).expect("derives");
        let d = Dynamics::derive(&robot, options);
        let pi = pi_of(&m);
        let qd = sym(robot.qd());
        let n = robot.dof();
        let mut kinetic = Vec::new();
        for i in 0..n {
            for j in 0..n {
                kinetic.push(d.mass_matrix[i][j] * qd[i] * qd[j]);
            }
        }
        let half = denavit::expr::Rational::new(1, 2);
        let t = Expr::add_all(kinetic).scale(&half);
        let yt = kinetic_energy_regressor(&robot, &m);
        let r = normal_form(dot(&yt, &pi) - t);
        assert!(r.is_zero(), "{name}: y_T·Π − ½q̇ᵀBq̇ = {r}");
        let u = dot(&potential_energy_regressor(&robot, &m), &pi);
        for (i, qi) in robot.q().into_iter().enumerate() {
            let r = normal_form(Derivative::new(qi).of(u) - d.gravity[i]);
            assert!(r.is_zero(), "{name}: ∂(y_U·Π)/∂q{} − g = {r}", i + 1);
        }
    }
}

/// Y·Π evaluated row by row.
fn times_pi(y: &[Vec<Expr>], pi: &[f64], ev: &mut Evaluator) -> Vec<f64> {
    y.iter()
        .map(|row| {
            row.iter()
                .zip(pi)
                .map(|(e, p)| ev.eval(*e).expect("numeric") * p)
                .sum()
        })
        .collect()
}

/// B q̈_r + C q̇_r + g + friction from the engine's numbers.
fn reference_torques(
    num: &denavit::dynamics::NumericModel,
    friction: &[f64],
    qd_r: &[f64],
    qdd_r: &[f64],
) -> Vec<f64> {
    (0..num.gravity.len())
        .map(|i| {
            let row =
                |m: &[Vec<f64>], v: &[f64]| -> f64 { m[i].iter().zip(v).map(|(a, b)| a * b).sum() };
            num.gravity[i]
                + friction[i]
                + row(&num.mass_matrix, qdd_r)
                + row(&num.coriolis_matrix, qd_r)
        })
        .collect()
}

/// Y_r·Π against the engine's B, C, g and friction at random states (reference values apart from
/// the actual ones), on the bundled arms with friction and rotors and on a URDF arm.
#[test]
fn slotine_li_against_the_engine_on_the_bundled_arms() {
    let mut robots = vec![
        example("puma560").1,
        data_robot("puma560_drives"),
        data_robot("tree5"),
        Robot::from_file(support::root().join("examples/urdf/ur5.urdf")).expect("reads"),
    ];
    // Numeric trees with generic angles.
    robots.extend((0..4).map(|seed| random_tree(200 + seed, 4, false)));
    for robot in robots {
        let options = Options::default();
        let n = robot.dof();
        let (m, yr, d) = slotine_li_model(&robot, options);
        for seed in 0..3 {
            let (q, qd, _) = random_state(seed, n);
            let (_, qd_r, qdd_r) = random_state(seed + 50, n);
            let mut values = constant_values(&robot);
            values.extend(state_values(&robot, &q, &qd, &vec![0.0; n]));
            values.extend(robot.qd_ref().into_iter().zip(qd_r.iter().copied()));
            values.extend(robot.qdd_ref().into_iter().zip(qdd_r.iter().copied()));
            let pi = m.parameter_values(&values).expect("numeric");
            let num = d.eval(&values).expect("numeric");
            let mut ev = Evaluator::new(values.iter().copied());
            let friction: Vec<f64> = d
                .friction
                .iter()
                .map(|f| ev.eval(*f).expect("numeric"))
                .collect();
            let got = times_pi(&yr, &pi, &mut ev);
            let want = reference_torques(&num, &friction, &qd_r, &qdd_r);
            let err = rel_err(&got, &want, 1.0);
            assert!(err < 1e-9, "{}: relative error {err:e}", robot.name);
        }
    }
}

/// `denavit eval --qd-ref --qdd-ref` prints `Y_ref`: Y_ref·Pi = B q̈_r + C q̇_r + g + friction(q̇)
/// with the B, C, g, tau and Pi of the same output, and Y_ref = Y at the reference q̇_r = q̇,
/// q̈_r = q̈; a wrong count is an error naming the flag.
#[test]
fn eval_prints_the_slotine_li_regressor() {
    for robot in ["tests/data/puma560_drives.toml", "examples/urdf/ur5.urdf"] {
        let n = 6;
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:e}"))
                .collect::<Vec<_>>()
                .join(",")
        };
        let (q, qd, qdd) = random_state(7, n);
        let (_, qd_r, qdd_r) = random_state(8, n);
        let run = |qd_r: &[f64], qdd_r: &[f64]| -> serde_json::Value {
            let args = [
                "eval".to_string(),
                robot.to_string(),
                format!("--q={}", list(&q)),
                format!("--qd={}", list(&qd)),
                format!("--qdd={}", list(&qdd)),
                format!("--qd-ref={}", list(qd_r)),
                format!("--qdd-ref={}", list(qdd_r)),
            ];
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let (ok, out, err) = support::denavit(&args);
            assert!(ok, "{err}");
            serde_json::from_str(&out).expect("JSON")
        };
        let got = run(&qd_r, &qdd_r);
        let rows = |key: &str| -> Vec<Vec<f64>> {
            got[key]
                .as_array()
                .expect("rows")
                .iter()
                .map(support::numbers)
                .collect()
        };
        let (b, c, y_ref) = (rows("B"), rows("C"), rows("Y_ref"));
        let (g, tau, pi) = (
            support::numbers(&got["g"]),
            support::numbers(&got["tau"]),
            support::numbers(&got["Pi"]),
        );
        let times = |m: &[Vec<f64>], v: &[f64], i: usize| -> f64 {
            (0..v.len()).map(|j| m[i][j] * v[j]).sum()
        };
        let want: Vec<f64> = (0..n)
            .map(|i| {
                let friction = tau[i] - times(&b, &qdd, i) - times(&c, &qd, i) - g[i];
                times(&b, &qdd_r, i) + times(&c, &qd_r, i) + g[i] + friction
            })
            .collect();
        let y_pi: Vec<f64> = (0..n).map(|i| times(&y_ref, &pi, i)).collect();
        let e = rel_err(&y_pi, &want, 1.0);
        assert!(e < 1e-9, "{robot}: Y_ref Pi: {e:e}");
        let at_state = run(&qd, &qdd);
        let e = rel_err(
            &support::numbers(&at_state["Y_ref"]),
            &support::numbers(&at_state["Y"]),
            1.0,
        );
        assert!(e < 1e-12, "{robot}: Y_ref at the state against Y: {e:e}");
    }
    let (ok, _, err) = support::denavit(&[
        "eval",
        "examples/puma560.toml",
        "--q",
        "0,0,0,0,0,0",
        "--qd-ref",
        "1",
    ]);
    assert!(!ok && err.contains("--qd-ref has 1 values"), "{err}");
}

/// `derive --only Cqd,dtau,Y_ref,energy` in JSON, parsed back and checked exactly against the
/// seed's quantities of the same output: C q̇ = C·q̇, ∂τ/∂q and ∂τ/∂q̇ of τ, Y_ref = Y at the state,
/// T = ½q̇ᵀBq̇ = Y_T·Π, ∂U/∂q = ∂(Y_U·Π)/∂q = g; and the text and LaTeX reports of the PR arm
/// (a snapshot).
#[test]
fn derive_prints_the_further_quantities() {
    use denavit::expr::{equivalent, parse};
    // The numeric URDF in the standard parameters, so that B and Π are in the same symbols.
    for (robot, parameters) in [
        ("examples/pr_arm.toml", "file"),
        ("examples/urdf/double_pendulum_continuous.urdf", "standard"),
    ] {
        let out = support::json(&[
            "derive",
            robot,
            "--only",
            "B,C,g,tau,Y,Cqd,dtau,Y_ref,energy",
            "--parameters",
            parameters,
        ]);
        let ex = |v: &serde_json::Value| parse(v.as_str().expect("a string")).expect("parses");
        let vector =
            |k: &str| -> Vec<Expr> { out[k].as_array().expect(k).iter().map(ex).collect() };
        let matrix = |k: &str| -> Vec<Vec<Expr>> {
            out[k]
                .as_array()
                .expect(k)
                .iter()
                .map(|r| r.as_array().expect("row").iter().map(ex).collect())
                .collect()
        };
        let r = Robot::from_file(support::root().join(robot)).expect("reads");
        let n = r.dof();
        let (q, qd, qdd) = (sym(r.q()), sym(r.qd()), sym(r.qdd()));
        let (b, c, g, tau) = (matrix("B"), matrix("C"), vector("g"), vector("tau"));
        let (y, pi) = (matrix("Y"), vector("Pi"));
        let (cqd, dq, dqd, y_ref) = (
            vector("Cqd"),
            matrix("dtau_dq"),
            matrix("dtau_dqd"),
            matrix("Y_ref"),
        );
        let (t, u) = (ex(&out["T"]), ex(&out["U"]));
        let (y_t, y_u) = (vector("Y_T"), vector("Y_U"));
        let mut at_state = Substitution::new(
            r.qd_ref()
                .into_iter()
                .zip(qd.iter().copied())
                .chain(r.qdd_ref().into_iter().zip(qdd.iter().copied()))
                .collect(),
        );
        let mut kinetic = Vec::new();
        for i in 0..n {
            let c_qd = Expr::add_all((0..n).map(|j| c[i][j] * qd[j]).collect::<Vec<_>>());
            assert!(equivalent(cqd[i], c_qd), "{robot}: Cqd{}", i + 1);
            for k in 0..n {
                let (sq, sqd) = (q[k].as_symbol().unwrap(), qd[k].as_symbol().unwrap());
                assert!(
                    equivalent(dq[i][k], Derivative::new(sq).of(tau[i])),
                    "{robot}: dtau_dq"
                );
                assert!(
                    equivalent(dqd[i][k], Derivative::new(sqd).of(tau[i])),
                    "{robot}: dtau_dqd"
                );
                kinetic.push(b[i][k] * qd[i] * qd[k]);
            }
            for k in 0..pi.len() {
                assert!(
                    equivalent(at_state.apply(y_ref[i][k]), y[i][k]),
                    "{robot}: Y_ref at the state"
                );
            }
        }
        let half = denavit::expr::Rational::new(1, 2);
        let kinetic = Expr::add_all(kinetic).scale(&half);
        assert!(equivalent(t, kinetic), "{robot}: T");
        assert!(equivalent(dot(&y_t, &pi), kinetic), "{robot}: Y_T Pi");
        for (i, qi) in r.q().into_iter().enumerate() {
            assert!(
                equivalent(Derivative::new(qi).of(u), g[i]),
                "{robot}: dU/dq"
            );
            assert!(
                equivalent(Derivative::new(qi).of(dot(&y_u, &pi)), g[i]),
                "{robot}: d(Y_U Pi)/dq"
            );
        }
    }
    let only = "Cqd,dtau,Y_ref,energy";
    let (ok, text, err) = support::denavit(&["derive", "examples/pr_arm.toml", "--only", only]);
    assert!(ok, "{err}");
    let (ok, latex, err) = support::denavit(&[
        "derive",
        "examples/pr_arm.toml",
        "--only",
        only,
        "--format",
        "latex",
    ]);
    assert!(ok, "{err}");
    support::snapshot_settings(
        "derive",
        "derive examples/pr_arm.toml --only Cqd,dtau,Y_ref,energy",
    )
    .bind(|| {
        insta::assert_snapshot!("pr_arm__further_quantities", format!("{text}\n{latex}"));
    });
    let (ok, _, err) = support::denavit(&["derive", "examples/pr_arm.toml", "--only", "qdd"]);
    assert!(
        !ok && err.contains("unknown quantity `qdd`") && err.contains("Y_ref"),
        "{err}"
    );
}

/// A random floating-base state: q = [x, y, z, unit quaternion (x, y, z, w), joints], v, v̇.
fn floating_state(seed: u64, robot: &Robot) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (nq, nv) = (robot.nq(), robot.dof());
    let (mut q, qd, qdd) = random_state(seed, nv);
    q.insert(0, 0.3);
    let (_, quat, _) = random_state(seed + 900, 4);
    let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
    for (k, x) in quat.iter().enumerate() {
        q[3 + k] = x / norm;
    }
    assert_eq!(q.len(), nq);
    (q, qd, qdd)
}

/// On a floating base, C = C_J + C_B is not symmetric in its two velocities: Y_r·Π is still
/// B v̇_r + C(q, v)v_r + g + friction with the engine's C (the one with Ḃ − 2C skew), and Y_r at
/// v_r = v, v̇_r = v̇ is Y; on the TOML floating arm and Solo-12 at random states.
#[test]
fn slotine_li_on_a_floating_base_uses_the_base_euler_terms() {
    let solo = {
        let path = support::root().join("examples/urdf/solo12.urdf");
        let text = std::fs::read_to_string(&path).expect("the URDF");
        let options = denavit::model::urdf::UrdfOptions {
            floating_base: true,
            ..Default::default()
        };
        denavit::model::urdf::parse_urdf(&text, "solo12.urdf", &options).expect("reads")
    };
    for robot in [data_robot("floating_arm"), solo] {
        let options = Options::default();
        let n = robot.dof();
        let (m, yr, d) = slotine_li_model(&robot, options);
        for seed in 0..3 {
            let (q, qd, qdd) = floating_state(seed, &robot);
            let (_, qd_r, qdd_r) = random_state(seed + 50, n);
            let mut values = state_values(&robot, &q, &qd, &qdd);
            values.extend(robot.qd_ref().into_iter().zip(qd_r.iter().copied()));
            values.extend(robot.qdd_ref().into_iter().zip(qdd_r.iter().copied()));
            let pi = m.parameter_values(&values).expect("numeric");
            let num = d.eval(&values).expect("numeric");
            let mut ev = Evaluator::new(values.iter().copied());
            let got = times_pi(&yr, &pi, &mut ev);
            let friction: Vec<f64> = d
                .friction
                .iter()
                .map(|f| ev.eval(*f).expect("numeric"))
                .collect();
            let want = reference_torques(&num, &friction, &qd_r, &qdd_r);
            let err = rel_err(&got, &want, 1.0);
            assert!(err < 1e-9, "{} seed {seed}: Y_r·Π: {err:e}", robot.name);
            // At the actual state, Y_r·Π is τ.
            let mut at_state = Evaluator::new(
                state_values(&robot, &q, &qd, &qdd)
                    .into_iter()
                    .chain(robot.qd_ref().into_iter().zip(qd.iter().copied()))
                    .chain(robot.qdd_ref().into_iter().zip(qdd.iter().copied())),
            );
            let err = rel_err(&times_pi(&yr, &pi, &mut at_state), &num.tau, 1.0);
            assert!(
                err < 1e-9,
                "{} seed {seed}: Y_r(v, v̇)·Π − τ: {err:e}",
                robot.name
            );
        }
    }
}
