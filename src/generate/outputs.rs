//! Expressions of the generated functions beyond B, C, g and τ: the derivatives of τ, the poses
//! and Jacobians of the leaf bodies' frames.

use crate::chain::Chain;
use crate::expr::{Derivative, Expr};
use crate::kinematics::{point_jacobian, Frames};
use crate::model::{Frame, Robot};

/// ∂τ/∂q and ∂τ/∂q̇ by differentiating Newton–Euler's expression graph (shared subexpressions
/// differentiated once per variable), row-major n × 2n: row i holds ∂τ_i/∂q_k, then ∂τ_i/∂q̇_k.
pub fn tau_derivatives(robot: &Robot, tau: &[Expr]) -> Vec<Expr> {
    let columns: Vec<Vec<Expr>> = robot
        .q()
        .into_iter()
        .chain(robot.qd())
        .map(|v| {
            let mut d = Derivative::new(v);
            tau.iter().map(|e| d.of(*e)).collect()
        })
        .collect();
    (0..tau.len())
        .flat_map(|i| columns.iter().map(move |c| c[i]))
        .collect()
}

/// A leaf frame's pose (4 × 4) and geometric Jacobian (6 × n, rows [linear; angular]), row-major.
pub type FrameKinematics = (Vec<Expr>, Vec<Expr>);

/// The frames on the leaf bodies (end effectors, fingertips), each with its kinematics.
pub fn leaf_kinematics<'r>(
    robot: &'r Robot,
    chain: &Chain<Expr>,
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
