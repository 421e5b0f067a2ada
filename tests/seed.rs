//! The seed's Exercise 1 (the PR arm): the handwritten solution reproduced exactly, and the
//! printed model as reviewed snapshots.

mod support;

use denavit::dynamics::{Dynamics, Options};
use denavit::expr::{equivalent, normal_form};
use denavit::output::{latex, text, Quantity};
use support::{e, example, snapshot_settings};

fn assert_equiv(got: denavit::expr::Expr, want: &str) {
    assert!(
        equivalent(got, e(want)),
        "got {}, want {want}",
        normal_form(got)
    );
}

#[test]
fn inertia_matrix_is_the_seeds() {
    let (_, robot) = example("pr_arm");
    let d = Dynamics::derive(&robot, Options::default());
    assert_equiv(d.mass_matrix[0][0], "m1 + m2");
    assert_equiv(d.mass_matrix[0][1], "m2*l2*cos(theta2)");
    assert_equiv(d.mass_matrix[1][0], "m2*l2*cos(theta2)");
    assert_equiv(d.mass_matrix[1][1], "m2*l2^2 + I2");
    // The printed normal form is the seed's, term for term.
    assert_eq!(normal_form(d.mass_matrix[1][1]).to_string(), "I2 + l2^2*m2");
    assert_eq!(
        normal_form(d.mass_matrix[0][1]).to_string(),
        "l2*m2*cos(theta2)"
    );
}

#[test]
fn gravity_is_the_seeds() {
    let (_, robot) = example("pr_arm");
    let d = Dynamics::derive(&robot, Options::default());
    assert_equiv(d.gravity[0], "0");
    assert_equiv(d.gravity[1], "-m2*g*l2*sin(theta2)");
}

#[test]
fn coriolis_matrix() {
    let (_, robot) = example("pr_arm");
    let d = Dynamics::derive(&robot, Options::default());
    assert_equiv(d.coriolis_matrix[0][1], "-m2*l2*sin(theta2)*theta2_d");
    for (i, j) in [(0, 0), (1, 0), (1, 1)] {
        assert_equiv(d.coriolis_matrix[i][j], "0");
    }
}

#[test]
fn model_equations_of_exercise_1_2() {
    let (_, robot) = example("pr_arm");
    let d = Dynamics::derive(&robot, Options { coriolis: false });
    assert_equiv(d.tau[0], "(m1 + m2)*d1_dd + m2*l2*cos(theta2)*theta2_dd");
    assert_equiv(
        d.tau[1],
        "m2*l2*cos(theta2)*d1_dd + (m2*l2^2 + I2)*theta2_dd - m2*g*l2*sin(theta2)",
    );
    let full = Dynamics::derive(&robot, Options::default());
    assert_equiv(
        full.tau[0],
        "(m1 + m2)*d1_dd + m2*l2*cos(theta2)*theta2_dd - m2*l2*sin(theta2)*theta2_d^2",
    );
}

#[test]
fn newton_euler_equals_lagrange_exactly() {
    let (_, robot) = example("pr_arm");
    for coriolis in [true, false] {
        let d = Dynamics::derive(&robot, Options { coriolis });
        let ne = Dynamics::tau_newton_euler(&robot, Options { coriolis });
        for (i, (lagrange, newton_euler)) in d.tau.iter().zip(&ne).enumerate() {
            assert!(
                equivalent(*lagrange, *newton_euler),
                "joint {i}, coriolis {coriolis}"
            );
        }
    }
}

#[test]
fn snapshots_text_and_latex() {
    let (src, robot) = example("pr_arm");
    let full = Dynamics::derive(&robot, Options::default()).normal_form(&robot);
    let rigid = Dynamics::derive(&robot, Options { coriolis: false }).normal_form(&robot);
    snapshot_settings("seed", &src).bind(|| {
        insta::assert_snapshot!(
            "pr_arm__text",
            text(&robot, &full, None, &Quantity::ALL[..4])
        );
        insta::assert_snapshot!(
            "pr_arm__latex",
            latex(&robot, &full, None, &Quantity::ALL[..4])
        );
        insta::assert_snapshot!(
            "pr_arm__no_coriolis_text",
            text(&robot, &rigid, None, &Quantity::ALL[..4])
        );
        insta::assert_snapshot!(
            "pr_arm__no_coriolis_latex",
            latex(&robot, &rigid, None, &Quantity::ALL[..4])
        );
    });
}

#[test]
fn link_jacobians_are_the_seeds() {
    use denavit::kinematics::{com_positions, forward_kinematics, link_jacobians};
    let (_, robot) = example("pr_arm");
    let chain = robot.instance();
    let q: Vec<_> = robot
        .q()
        .into_iter()
        .map(denavit::expr::Expr::symbol)
        .collect();
    let frames = forward_kinematics(&chain, &q);
    let jac = link_jacobians(&chain, &frames);
    let col = |v: &[denavit::expr::Expr; 3], want: [&str; 3]| {
        for k in 0..3 {
            assert_equiv(v[k], want[k]);
        }
    };
    // Link 1: J_P = [z0 0], J_O = 0.
    col(&jac[0].0[0], ["0", "0", "1"]);
    col(&jac[0].0[1], ["0", "0", "0"]);
    col(&jac[0].1[0], ["0", "0", "0"]);
    // Link 2: J_P = [z0, z1 × (p_l2 − p1)], J_O = [0, z1].
    col(&jac[1].0[0], ["0", "0", "1"]);
    col(&jac[1].0[1], ["-l2*sin(theta2)", "0", "l2*cos(theta2)"]);
    col(&jac[1].1[0], ["0", "0", "0"]);
    col(&jac[1].1[1], ["0", "-1", "0"]);
    // The auxiliary vectors p_l2, p_1 and z_1.
    let p = com_positions(&chain, &frames);
    col(&p[1], ["a1 + l2*cos(theta2)", "0", "d1 + l2*sin(theta2)"]);
    col(&frames.joint[1].pos, ["a1", "0", "d1"]);
    col(&frames.axis(1), ["0", "-1", "0"]);
}
