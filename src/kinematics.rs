//! Forward kinematics, centre-of-mass positions and Jacobians, generic over the scalar.
//!
//! Siciliano et al., Robotics (2009), §3.1: the geometric Jacobian of a point p on link i has
//! columns j on the path from link i to the base (j ≤ i in a chain) equal to [z_{j} × (p − o_{j}); z_{j}] for a revolute joint and [z_{j}; 0] for a
//! prismatic one, where z_j and o_j are joint j's axis and origin in the base frame.

use crate::model::instance::Instance;
use crate::model::JointType;
use crate::scalar::{Scalar, Trig};
use crate::spatial::{cross, sub3, zero3, Transform, V3};

/// The joint motion: rotation about z by q (given as (cos q, sin q)) or translation along z by q.
pub fn joint_motion<S: Scalar>(kind: JointType, q: &S, trig: &(S, S)) -> Transform<S> {
    match kind {
        JointType::Revolute => Transform::rot_z(trig.0.clone(), trig.1.clone()),
        JointType::Prismatic => Transform::trans(S::zero(), S::zero(), q.clone()),
    }
}

/// The kinematic state of every joint and link in the base frame.
#[derive(Clone, Debug)]
pub struct Frames<S> {
    /// base_from_joint_frame for joint i (before its motion): its z column is the axis z_i.
    pub joint: Vec<Transform<S>>,
    /// base_from_link for link i.
    pub link: Vec<Transform<S>>,
}

/// The frames at the joints' coordinates `q` (one per free joint; a floating base's excluded).
pub fn forward_kinematics<S: Trig>(chain: &Instance<S>, q: &[S]) -> Frames<S> {
    let q = chain.joint_positions(q);
    forward_kinematics_with(chain, &q, &S::cos_sin(&q))
}

/// Forward kinematics with (cos q_i, sin q_i) given: each joint from its parent's link frame.
/// `q` and `trig` are per joint (`Instance::joint_positions`).
pub fn forward_kinematics_with<S: Scalar>(
    chain: &Instance<S>,
    q: &[S],
    trig: &[(S, S)],
) -> Frames<S> {
    let (mut joint, mut link): (Vec<Transform<S>>, Vec<Transform<S>>) = (Vec::new(), Vec::new());
    for ((j, qi), cs) in chain.joints.iter().zip(q).zip(trig) {
        let jf = match j.parent {
            Some(p) => link[p].then(&j.before),
            None => Transform::identity().then(&j.before),
        };
        let t = jf.then(&joint_motion(j.kind, qi, cs)).then(&j.after);
        joint.push(jf);
        link.push(t);
    }
    Frames { joint, link }
}

impl<S: Scalar> Frames<S> {
    pub fn axis(&self, j: usize) -> V3<S> {
        let r = &self.joint[j].rot;
        [r[0][2].clone(), r[1][2].clone(), r[2][2].clone()]
    }
    pub fn end_effector(&self) -> &Transform<S> {
        self.link.last().expect("a robot has at least one joint")
    }
}

/// Centre of mass of each link in the base frame.
pub fn com_positions<S: Scalar>(chain: &Instance<S>, frames: &Frames<S>) -> Vec<V3<S>> {
    chain
        .joints
        .iter()
        .zip(&frames.link)
        .map(|(j, t)| t.apply(&j.com))
        .collect()
}

/// Jacobian columns: one 3-vector per joint.
pub type Columns<S> = Vec<V3<S>>;

/// The geometric Jacobian (J_P, J_O) of point p carried by link `link`: one column of 3-vectors
/// per coordinate (the joints', a mimic joint's column added to the one of the joint it follows
/// times its multiplier), non-zero for the joints on the path from the link to the base.
pub fn point_jacobian<S: Scalar>(
    chain: &Instance<S>,
    frames: &Frames<S>,
    link: usize,
    p: &V3<S>,
) -> (Columns<S>, Columns<S>) {
    let (jp, jo) = joint_point_jacobian(chain, frames, link, p);
    (chain.gather_columns(jp), chain.gather_columns(jo))
}

/// [`point_jacobian`] with one column per joint (mimic joints' their own).
pub fn joint_point_jacobian<S: Scalar>(
    chain: &Instance<S>,
    frames: &Frames<S>,
    link: usize,
    p: &V3<S>,
) -> (Columns<S>, Columns<S>) {
    let n = chain.joints.len();
    let (mut jp, mut jo) = (vec![zero3(); n], vec![zero3(); n]);
    let mut path: Vec<usize> = chain.path_to_base(link).collect();
    path.reverse();
    for j in path {
        let z = frames.axis(j);
        match chain.joints[j].kind {
            JointType::Revolute => {
                jp[j] = cross(&z, &sub3(p, &frames.joint[j].pos));
                jo[j] = z;
            }
            JointType::Prismatic => jp[j] = z,
        }
    }
    (jp, jo)
}

/// J_P^(l_i) and J_O^(l_i) for every link's centre of mass, the seed's link Jacobians (one
/// column per joint).
pub fn link_jacobians<S: Scalar>(
    chain: &Instance<S>,
    frames: &Frames<S>,
) -> Vec<(Columns<S>, Columns<S>)> {
    let coms = com_positions(chain, frames);
    coms.iter()
        .enumerate()
        .map(|(i, p)| joint_point_jacobian(chain, frames, i, p))
        .collect()
}

/// The end-effector geometric Jacobian in the base frame, rows [linear; angular] (6 × n).
pub fn end_effector_jacobian<S: Scalar>(chain: &Instance<S>, frames: &Frames<S>) -> Vec<[S; 6]> {
    let n = chain.joints.len();
    let p = frames.end_effector().pos.clone();
    let (jp, jo) = point_jacobian(chain, frames, n - 1, &p);
    jp.into_iter()
        .zip(jo)
        .map(|(a, b)| {
            [
                a[0].clone(),
                a[1].clone(),
                a[2].clone(),
                b[0].clone(),
                b[1].clone(),
                b[2].clone(),
            ]
        })
        .collect()
}

/// The floating base's pose world_from_base from its coordinates [x, y, z, qx, qy, qz, qw]
/// (the identity for a fixed base, whose coordinates are none).
pub fn world_from_base<S: Scalar>(base: &[S]) -> Transform<S> {
    match base {
        [x, y, z, qx, qy, qz, qw] => Transform {
            rot: crate::spatial::quaternion_rotation(qx, qy, qz, qw),
            pos: [x.clone(), y.clone(), z.clone()],
        },
        _ => Transform::identity(),
    }
}
