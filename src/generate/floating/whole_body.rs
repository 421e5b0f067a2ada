//! The whole-body quantities of a floating base: the pose and Jacobian of every leaf body in the
//! world frame, the centre of mass and its Jacobian, and the centroidal momentum matrix.

use crate::expr::Expr;
use crate::kinematics::{forward_kinematics, point_jacobian, world_from_base};
use crate::model::Robot;
use crate::spatial::{mat_vec, skew, Transform, M3};

/// The centre of mass, its Jacobian and the centroidal momentum matrix, from B's first six rows
/// (the robot's momentum at the base origin in base axes: p = B_b· v).
pub(super) struct WholeBody {
    pub(super) com: Vec<Vec<Expr>>,
    pub(super) com_jacobian: Vec<Vec<Expr>>,
    pub(super) centroidal: Vec<Vec<Expr>>,
}

pub(super) fn whole_body(robot: &Robot, b: &[Vec<Expr>], base_q: &[Expr]) -> WholeBody {
    let world = world_from_base(base_q);
    let mass = b[0][0];
    let inverse = mass.recip();
    // The centre of mass in base axes: c_b = h/m with h from the spatial inertia's block [h]×.
    let c_b = [b[5][1], b[3][2], b[4][0]].map(|h| h * inverse);
    let c_w = world.apply(&c_b);
    let rot: &M3<Expr> = &world.rot;
    let nv = robot.dof();
    let column = |k: usize, rows: std::ops::Range<usize>| -> [Expr; 3] {
        let r: Vec<Expr> = rows.map(|i| b[i][k]).collect();
        [r[0], r[1], r[2]]
    };
    let cx = skew(&c_b);
    let mut com_jacobian: Vec<Vec<Expr>> = (0..3).map(|_| Vec::with_capacity(nv)).collect();
    let mut centroidal: Vec<Vec<Expr>> = (0..6).map(|_| Vec::with_capacity(nv)).collect();
    for k in 0..nv {
        let l = column(k, 0..3);
        let n = column(k, 3..6);
        let l_w = mat_vec(rot, &l);
        // k_G = k_b − c_b × l_b.
        let cl = mat_vec(&cx, &l);
        let k_g = mat_vec(rot, &[n[0] - cl[0], n[1] - cl[1], n[2] - cl[2]]);
        for i in 0..3 {
            com_jacobian[i].push(l_w[i] * inverse);
            centroidal[i].push(l_w[i]);
            centroidal[3 + i].push(k_g[i]);
        }
    }
    WholeBody {
        com: c_w.iter().map(|e| vec![*e]).collect(),
        com_jacobian,
        centroidal,
    }
}

/// Rows of entries.
type Matrix = Vec<Vec<Expr>>;

/// The frames on the leaf bodies, each with its pose (4 × 4) in the world and its Jacobian
/// (6 × NV, rows [linear; angular], world axes: the frame origin's velocity and the body's angular
/// velocity), from the base's twist and the joints' base-frame Jacobian.
pub(super) fn leaf_kinematics(robot: &Robot, q: &[Expr]) -> (Vec<String>, Vec<(Matrix, Matrix)>) {
    let chain = robot.instance();
    let o = robot.nq() - robot.joint_dof();
    let frames = forward_kinematics(&chain, &q[o..]);
    let world = world_from_base(&q[..o]);
    let children = chain.children();
    let leaves: Vec<&crate::model::Frame> = robot
        .frames
        .iter()
        .filter(|f| f.body.is_some_and(|b| children[b].is_empty()))
        .collect();
    let nv = robot.dof();
    let kinematics = leaves
        .iter()
        .map(|f| {
            let body = f.body.expect("on a body");
            let t: Transform<Expr> = frames.link[body].then(&f.pose);
            let w = world.then(&t);
            let mut pose: Vec<Vec<Expr>> = (0..3)
                .map(|i| vec![w.rot[i][0], w.rot[i][1], w.rot[i][2], w.pos[i]])
                .collect();
            pose.push(vec![Expr::zero(), Expr::zero(), Expr::zero(), Expr::one()]);
            let (jp, jo) = point_jacobian(&chain, &frames, body, &t.pos);
            // In base axes: linear [1, −[p]×, J_P], angular [0, 1, J_O]; then rotated to the world.
            let px = skew(&t.pos);
            let mut jac = vec![vec![Expr::zero(); nv]; 6];
            for c in 0..nv {
                let (lin, ang): ([Expr; 3], [Expr; 3]) = if c < 3 {
                    let e = unit(c);
                    (e, [Expr::zero(); 3])
                } else if c < 6 {
                    let k = c - 3;
                    ([-px[0][k], -px[1][k], -px[2][k]], unit(k))
                } else {
                    (jp[c - 6], jo[c - 6])
                };
                let (lin, ang) = (mat_vec(&world.rot, &lin), mat_vec(&world.rot, &ang));
                for i in 0..3 {
                    jac[i][c] = lin[i];
                    jac[3 + i][c] = ang[i];
                }
            }
            (pose, jac)
        })
        .collect();
    (leaves.iter().map(|f| f.name.clone()).collect(), kinematics)
}

pub(super) fn unit(k: usize) -> [Expr; 3] {
    let mut e = [Expr::zero(); 3];
    e[k] = Expr::one();
    e
}
