//! Expressions of the generated functions beyond B, C, g and τ: the derivatives of τ, the poses
//! and Jacobians of the leaf bodies' frames.

use crate::expr::{jacobian, Expr, Rational};
use crate::kinematics::{point_jacobian, Frames};
use crate::model::instance::Instance;
use crate::model::{Frame, Robot};

/// ∂τ/∂q and ∂τ/∂q̇ by differentiating Newton–Euler's expression graph (shared subexpressions
/// differentiated once per variable), row-major nv × 2nv: row i holds ∂τ_i/∂q_k, then ∂τ_i/∂q̇_k
/// (∂τ/∂q in the tangent space for a floating base, as Pinocchio's).
pub fn tau_derivatives(robot: &Robot, tau: &[Expr]) -> Vec<Expr> {
    let dq = crate::dynamics::floating::tangent_jacobian(robot, tau);
    let dqd = jacobian(tau, &robot.qd());
    side_by_side(&dq, &dqd)
}

/// [∂τ/∂q | ∂τ/∂q̇] from ∂τ/∂q (`dq`) and ∂τ/∂q̇ = 2C(q, q̇) + F_v: τ's velocity part is
/// Σ_jk c_ijk q̇_j q̇_k with the Christoffel symbols c_ijk symmetric in j, k, so its derivative
/// in q̇_l is 2 Σ_k c_ilk q̇_k = 2 c_il; viscous friction adds F_v on the diagonal (Coulomb's
/// sgn(q̇) counts as constant, the rotors' B as constant too). `coriolis` is C row-major.
pub fn tau_derivatives_with_coriolis(
    robot: &Robot,
    dq: &[Vec<Expr>],
    coriolis: &[Expr],
) -> Vec<Expr> {
    let n = robot.dof();
    let two = Rational::int(2);
    let dqd: Vec<Vec<Expr>> = (0..n)
        .map(|i| (0..n).map(|k| coriolis[i * n + k].scale(&two)).collect())
        .collect();
    let rows = with_viscous(
        robot,
        dq.iter()
            .zip(dqd)
            .map(|(l, r)| [l.clone(), r].concat())
            .collect(),
    );
    rows.concat()
}

/// [∂τ/∂q | ∂τ/∂q̇] of the rigid body (rows, n × 2n) with viscous friction's F_v added to ∂τ/∂q̇.
pub fn with_viscous(robot: &Robot, mut rows: Vec<Vec<Expr>>) -> Vec<Vec<Expr>> {
    let (n, o) = (robot.dof(), robot.base_dof());
    let viscous = robot.instance().viscous();
    for (i, row) in rows.iter_mut().enumerate().skip(o) {
        let f = viscous[i - o];
        if !f.is_zero() {
            row[n + i] += f;
        }
    }
    rows
}

/// [left | right], row-major, from two matrices' rows.
fn side_by_side(left: &[Vec<Expr>], right: &[Vec<Expr>]) -> Vec<Expr> {
    left.iter()
        .zip(right)
        .flat_map(|(l, r)| l.iter().chain(r).copied())
        .collect()
}

/// A leaf frame's pose (4 × 4) and geometric Jacobian (6 × n, rows [linear; angular]), row-major.
pub type FrameKinematics = (Vec<Expr>, Vec<Expr>);

/// The frames on the leaf bodies (end effectors, fingertips), each with its kinematics.
pub fn leaf_kinematics<'r>(
    robot: &'r Robot,
    chain: &Instance<Expr>,
    frames: &Frames<Expr>,
) -> (Vec<&'r Frame>, Vec<FrameKinematics>) {
    let n = robot.dof();
    let children = chain.children();
    let leaves: Vec<&Frame> = robot
        .frames
        .iter()
        .filter(|f| f.body.is_some_and(|b| children[b].is_empty()))
        .collect();
    let kinematics = leaves
        .iter()
        .map(|f| {
            let b = f.body.expect("on a body");
            let t = frames.link[b].then(&f.pose);
            let mut pose = Vec::with_capacity(16);
            for i in 0..3 {
                pose.extend(t.rot[i].iter().copied());
                pose.push(t.pos[i]);
            }
            pose.extend([Expr::zero(), Expr::zero(), Expr::zero(), Expr::one()]);
            let (jp, jo) = point_jacobian(chain, frames, b, &t.pos);
            let jac = (0..6)
                .flat_map(|r| (0..n).map(move |c| (r, c)))
                .map(|(r, c)| if r < 3 { jp[c][r] } else { jo[c][r - 3] })
                .collect();
            (pose, jac)
        })
        .collect();
    (leaves, kinematics)
}
