//! The energies T(q, q̇) and U(q), and their regressors in the base parameters Π of τ = Y·Π: T(q, q̇) = y_T·Π and
//! U(q) = y_U·Π + U₀ (energy is linear in the standard parameters, Gautier and Khalil 1988).
//!
//! - Kinetic: each link's T = ½ m v·v + h·(v × ω) + ½ ωᵀI_O ω (v its origin's velocity, all in
//!   its axes) is linear in m, h and I_O, and a rotor's is ½ I_a q̇²; the columns are combined as
//!   Y's. Every standard parameter that τ does not see leaves T unchanged (a Lagrangian ½q̇ᵀK(q)q̇
//!   with no equations of motion has K = 0), so T = y_T·Π exactly.
//! - Potential: U = −Σ_i g₀ᵀ(m_i p_i + R_i h_i) is linear in each link's mass m_i and first
//!   moment h_i (in its frame at p_i, R_i); its columns are combined as Y's. A standard parameter
//!   that τ does not see may still shift U by a constant (a link's height on a vertical first
//!   axis): U₀ depends on the parameters but not on q, and ∂(y_U·Π)/∂q = g(q) exactly.
//! - A floating base's body is one more body: its velocity is the base's (the first six entries of
//!   q̇) and its pose the base's (position and quaternion); T and U of the whole robot then come
//!   from B's base block (`floating_energies`), and U₀ = 0, since τ sees every body's mass.

use super::base::LinearModel;
use super::newton_euler::{forward, BaseState, State};
use super::regressor::{Kind, BASE_BODY};
use crate::expr::{Expr, Rational, Symbol};
use crate::kinematics::{com_positions, forward_kinematics, world_from_base, Frames};
use crate::model::instance::Instance;
use crate::model::Robot;
use crate::scalar::Trig;
use crate::spatial::{cross, dot, identity3, mat_vec, zero3, Transform};

/// y_T (p entries) in the symbols of q and q̇ (with a floating base, its body's velocity is the
/// base's six entries of q̇, and the joints' velocities follow from it).
pub fn kinetic_energy_regressor(robot: &Robot, linear: &LinearModel) -> Vec<Expr> {
    let o = robot.base_dof();
    let chain = robot.instance();
    let sym = |v: Vec<Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
    let (q, qd) = (sym(robot.q()), sym(robot.qd()));
    // One position and rate per joint (a mimic joint's from the joint it follows).
    let joint_q = chain.joint_positions(&q[q.len() - robot.joint_dof()..]);
    let joint_qd = chain.joint_rates(&qd[o..]);
    let trig = Expr::cos_sin(&joint_q);
    let zero = vec![Expr::zero(); chain.joints.len()];
    // The accelerations at rest with q̈ = q̇ and no gravity are the velocities: ω in `dw`, the
    // origin's velocity v in `a`, each link in its own axes (the base's velocity as its
    // acceleration, the base at rest).
    let three = |s: &[Expr]| [s[0], s[1], s[2]];
    let base = robot.floating.as_ref().map(|_| BaseState {
        rot: identity3(),
        v: zero3(),
        w: zero3(),
        dv: three(&qd[0..3]),
        dw: three(&qd[3..6]),
    });
    let x = State {
        q: &joint_q,
        trig: &trig,
        qd: &zero,
        qdd: &joint_qd,
        base: base.as_ref(),
    };
    let velocities = forward(&chain, &x, false);
    let half = Rational::new(1, 2);
    let columns: Vec<Vec<Expr>> = linear
        .base_column_parameters()
        .iter()
        .map(|p| {
            let (w, v) = match p.joint {
                BASE_BODY => (three(&qd[3..6]), three(&qd[0..3])),
                j => (velocities[j].dw, velocities[j].a),
            };
            let square = |x: &Expr| (*x * *x).scale(&half);
            // T = ½ m v·v + h·(v × ω) + ½ ωᵀI_O ω (+ ½ I_a q̇² for a rotor).
            let wv = cross(&v, &w);
            vec![match p.kind {
                Kind::M => Expr::add_all(v.iter().map(square).collect::<Vec<_>>()),
                Kind::MX => wv[0],
                Kind::MY => wv[1],
                Kind::MZ => wv[2],
                Kind::XX => square(&w[0]),
                Kind::YY => square(&w[1]),
                Kind::ZZ => square(&w[2]),
                Kind::XY => w[0] * w[1],
                Kind::XZ => w[0] * w[2],
                Kind::YZ => w[1] * w[2],
                Kind::Ia => square(&joint_qd[p.joint]),
                Kind::Fv | Kind::Fc | Kind::Fo => Expr::zero(),
            }]
        })
        .collect();
    linear.combine(1, &columns).remove(0)
}

/// y_U (p entries) in the symbols of q (with a floating base, each body's pose in the world
/// from the base's position and quaternion).
pub fn potential_energy_regressor(robot: &Robot, linear: &LinearModel) -> Vec<Expr> {
    let chain = robot.instance();
    let q: Vec<Expr> = robot.q().into_iter().map(Expr::symbol).collect();
    let o = robot.nq() - robot.joint_dof();
    let frames = forward_kinematics(&chain, &q[o..]);
    let world = match robot.floating {
        Some(_) => world_from_base(&q[..o]),
        None => Transform::identity(),
    };
    let g = &chain.gravity;
    let columns: Vec<Vec<Expr>> = linear
        .base_column_parameters()
        .iter()
        .map(|p| {
            let t = match p.joint {
                BASE_BODY => world.clone(),
                j => world.then(&frames.link[j]),
            };
            // −g₀ᵀ times the link's origin (for m) or its frame's axis (for a first moment).
            let along = |v: [Expr; 3]| -> Expr {
                -Expr::add_all((0..3).map(|i| g[i] * v[i]).collect::<Vec<_>>())
            };
            let axis = |a: usize| [0, 1, 2].map(|i| t.rot[i][a]);
            vec![match p.kind {
                Kind::M => along(t.pos),
                Kind::MX => along(axis(0)),
                Kind::MY => along(axis(1)),
                Kind::MZ => along(axis(2)),
                _ => Expr::zero(),
            }]
        })
        .collect();
    linear.combine(1, &columns).remove(0)
}

/// T = ½ q̇ᵀB(q)q̇ (rotors included, as in B) and U = −Σ m_i g₀ᵀ p_ci (zero with every centre
/// of mass at the base frame's origin).
pub fn energies(
    chain: &Instance<Expr>,
    frames: &Frames<Expr>,
    mass_matrix: &[Vec<Expr>],
    qd: &[Expr],
) -> (Expr, Expr) {
    let mut terms = Vec::new();
    for (i, row) in mass_matrix.iter().enumerate() {
        for (j, b) in row.iter().enumerate() {
            terms.push(*b * qd[i] * qd[j]);
        }
    }
    let kinetic = Expr::add_all(terms).scale(&Rational::new(1, 2));
    let coms = com_positions(chain, frames);
    let potential = Expr::add_all(
        chain
            .joints
            .iter()
            .zip(&coms)
            .map(|(j, p)| -(j.mass * dot(&chain.gravity, p)))
            .collect::<Vec<_>>(),
    );
    (kinetic, potential)
}

/// T = ½ vᵀB(q)v and U = −g₀ᵀ(m p + R h) of a robot on a floating base: the whole robot's mass m
/// and first moment h about the base origin in base axes (B's upper-left block holds m·1 and
/// [h]×ᵀ), p and R the base's pose (`base_q`: position and quaternion).
pub fn floating_energies(
    robot: &Robot,
    b: &[Vec<Expr>],
    base_q: &[Expr],
    v: &[Expr],
) -> (Expr, Expr) {
    let mut terms = Vec::new();
    for (i, row) in b.iter().enumerate() {
        for (j, bij) in row.iter().enumerate() {
            terms.push(*bij * v[i] * v[j]);
        }
    }
    let kinetic = Expr::add_all(terms).scale(&Rational::new(1, 2));
    let world = world_from_base(base_q);
    let h = mat_vec(&world.rot, &[b[5][1], b[3][2], b[4][0]]);
    let mass = b[0][0];
    let potential = -Expr::add_all(
        (0..3)
            .map(|i| robot.gravity[i] * (mass * world.pos[i] + h[i]))
            .collect::<Vec<_>>(),
    );
    (kinetic, potential)
}

/// T and U of the robot in its own symbols, from its inertia matrix B (fixed or floating base).
pub fn robot_energies(robot: &Robot, b: &[Vec<Expr>]) -> (Expr, Expr) {
    let sym = |v: Vec<Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
    let (q, qd) = (sym(robot.q()), sym(robot.qd()));
    if robot.floating.is_some() {
        return floating_energies(robot, b, &q[..7], &qd);
    }
    let chain = robot.instance();
    let frames = forward_kinematics(&chain, &q);
    energies(&chain, &frames, b, &qd)
}
