//! The recursive Newton–Euler algorithm, generic over the scalar (Featherstone, Rigid Body
//! Dynamics Algorithms, ch. 5; Siciliano et al. §7.5), on the kinematic tree (a chain is the
//! case parent(i) = i − 1):
//!
//! forward, base to leaves: angular velocity ω, angular acceleration ω̇ and origin acceleration a
//! of each frame from its parent's, starting from a₀ = −g₀ so gravity enters as a base acceleration;
//! per link, with the standard parameters about the link origin (m, h = m·c, I_O):
//! F = m·a + ω̇ × h + ω × (ω × h), N_O = I_O·ω̇ + ω × (I_O·ω) + h × a — linear in (m, h, I_O);
//! backward, leaves to base: force f and moment n at each frame origin, each child's added to its
//! parent's; τ_i is the joint-axis
//! component of n (revolute) or of f (prismatic). Each joint is three stages: the fixed transform
//! before it, the motion about/along z, the fixed transform after it.
//!
//! With a floating base (`Instance::base`, `State::base`) the base's motion starts the forward pass
//! and the base body's wrench, plus what the root joints carry back, ends the backward one: six
//! more entries of τ, first (force, then torque, base frame), as Pinocchio's free flyer.

use crate::kinematics::joint_motion;
use crate::model::instance::{Drive, Instance};
use crate::model::JointType;
use crate::scalar::{Scalar, Trig};
use crate::spatial::motion::{add6, force_to_parent};
use crate::spatial::{
    add3, cross, mat_t_vec, mat_vec, scale3, zero3, LinkInertia, Spatial, Transform, V3,
};

/// Which terms of the model to include.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Terms {
    pub gravity: bool,
    /// Friction and reflected rotor inertia.
    pub drives: bool,
}

impl Terms {
    pub const ALL: Terms = Terms {
        gravity: true,
        drives: true,
    };
    pub const RIGID: Terms = Terms {
        gravity: true,
        drives: false,
    };
}

/// The motion of a link frame: ω, ω̇ and the acceleration a of its origin, in its own axes.
#[derive(Clone, Debug)]
pub struct Motion<S> {
    pub w: V3<S>,
    pub dw: V3<S>,
    pub a: V3<S>,
}

/// The joint state: q, (cos q, sin q), q̇, q̈ of the joints, and a floating base's motion.
pub struct State<'a, S> {
    pub q: &'a [S],
    pub trig: &'a [(S, S)],
    pub qd: &'a [S],
    pub qdd: &'a [S],
    /// For a chain with a floating base (`None`: the base at rest, level).
    pub base: Option<&'a BaseState<S>>,
}

/// A floating base's motion: its orientation (world_from_base), and its velocity (v, ω) and
/// acceleration (v̇, ω̇) in its own frame, as Pinocchio's free flyer has them.
#[derive(Clone, Debug)]
pub struct BaseState<S> {
    pub rot: crate::spatial::M3<S>,
    pub v: V3<S>,
    pub w: V3<S>,
    pub dv: V3<S>,
    pub dw: V3<S>,
}

impl<S: Scalar> BaseState<S> {
    /// From the base's configuration [x, y, z, qx, qy, qz, qw] (the unit quaternion's rotation),
    /// velocity [v, ω] and acceleration [v̇, ω̇].
    pub fn new(q: &[S], v: &[S], a: &[S]) -> Self {
        let three = |s: &[S]| [s[0].clone(), s[1].clone(), s[2].clone()];
        BaseState {
            rot: crate::spatial::quaternion_rotation(&q[3], &q[4], &q[5], &q[6]),
            v: three(&v[0..3]),
            w: three(&v[3..6]),
            dv: three(&a[0..3]),
            dw: three(&a[3..6]),
        }
    }
}

/// A whole state (q with nq entries, q̇ and q̈ with nv) split into the joints' part and a floating
/// base's motion, for building a [`State`].
pub struct Split<S> {
    pub q: Vec<S>,
    pub qd: Vec<S>,
    pub qdd: Vec<S>,
    pub base: Option<BaseState<S>>,
}

impl<S: Scalar> Split<S> {
    /// The first 7 entries of q and 6 of q̇, q̈ are the base's when the chain has a floating base;
    /// the rest are the joints' coordinates, mapped to one value per joint (`Instance::joint_positions`:
    /// mimic joints).
    pub fn new(chain: &Instance<S>, q: &[S], qd: &[S], qdd: &[S]) -> Self {
        let floating = chain.base.is_some();
        let (nq, nv) = if floating { (7, 6) } else { (0, 0) };
        Split {
            q: chain.joint_positions(&q[nq..]),
            qd: chain.joint_rates(&qd[nv..]),
            qdd: chain.joint_rates(&qdd[nv..]),
            base: floating.then(|| BaseState::new(q, qd, qdd)),
        }
    }

    /// The state, with the joints' (cos q, sin q) given.
    pub fn state<'a>(&'a self, trig: &'a [(S, S)]) -> State<'a, S> {
        State {
            q: &self.q,
            trig,
            qd: &self.qd,
            qdd: &self.qdd,
            base: self.base.as_ref(),
        }
    }
}

fn ez<S: Scalar>(k: &S) -> V3<S> {
    [S::zero(), S::zero(), k.clone()]
}

/// Through a fixed transform parent_from_child.
fn through_fixed<S: Scalar>(t: &Transform<S>, m: &Motion<S>) -> Motion<S> {
    let p = &t.pos;
    let a = add3(&add3(&m.a, &cross(&m.dw, p)), &cross(&m.w, &cross(&m.w, p)));
    Motion {
        w: mat_t_vec(&t.rot, &m.w),
        dw: mat_t_vec(&t.rot, &m.dw),
        a: mat_t_vec(&t.rot, &a),
    }
}

/// Through the joint motion at the frame origin.
fn through_joint<S: Scalar>(
    kind: JointType,
    motion: &Transform<S>,
    m: &Motion<S>,
    q: &S,
    qd: &S,
    qdd: &S,
) -> Motion<S> {
    match kind {
        JointType::Revolute => {
            let w0 = mat_t_vec(&motion.rot, &m.w);
            let w = add3(&w0, &ez(qd));
            let dw = add3(
                &add3(&mat_t_vec(&motion.rot, &m.dw), &ez(qdd)),
                &cross(&w0, &ez(qd)),
            );
            Motion {
                w,
                dw,
                a: mat_t_vec(&motion.rot, &m.a),
            }
        }
        JointType::Prismatic => {
            let d = ez(q);
            let a = [
                m.a.clone(),
                cross(&m.dw, &d),
                cross(&m.w, &cross(&m.w, &d)),
                scale3(&S::from_i64(2), &cross(&m.w, &ez(qd))),
                ez(qdd),
            ]
            .into_iter()
            .reduce(|x, y| add3(&x, &y))
            .expect("five terms");
            Motion {
                w: m.w.clone(),
                dw: m.dw.clone(),
                a,
            }
        }
    }
}

/// The base frame's motion: at rest for a fixed base, the free flyer's for a floating one
/// (ω, ω̇ and the origin's acceleration v̇ + ω × v, in base axes); gravity enters as the base
/// accelerating by −g₀.
pub fn base_motion<S: Scalar>(chain: &Instance<S>, x: &State<S>, gravity: bool) -> Motion<S> {
    let g: V3<S> = if gravity {
        chain.gravity.clone().map(|g| -g)
    } else {
        zero3()
    };
    match (&chain.base, x.base) {
        (Some(_), Some(b)) => Motion {
            w: b.w.clone(),
            dw: b.dw.clone(),
            a: add3(&add3(&b.dv, &cross(&b.w, &b.v)), &mat_t_vec(&b.rot, &g)),
        },
        _ => Motion {
            w: zero3(),
            dw: zero3(),
            a: g,
        },
    }
}

/// The forward pass: each link frame's motion, from its parent's (the base's for a root joint).
pub fn forward<S: Scalar>(chain: &Instance<S>, x: &State<S>, gravity: bool) -> Vec<Motion<S>> {
    let base = base_motion(chain, x, gravity);
    let mut out: Vec<Motion<S>> = Vec::with_capacity(chain.joints.len());
    for (i, j) in chain.joints.iter().enumerate() {
        let mj = joint_motion(j.kind, &x.q[i], &x.trig[i]);
        let from = j.parent.map_or(&base, |p| &out[p]);
        let mut m = through_fixed(&j.before, from);
        m = through_joint(j.kind, &mj, &m, &x.q[i], &x.qd[i], &x.qdd[i]);
        m = through_fixed(&j.after, &m);
        out.push(m);
    }
    out
}

/// The inertial wrench (N_O, F) of a link, at its origin and in its axes.
pub fn link_wrench<S: Scalar>(p: &LinkInertia<S>, m: &Motion<S>) -> Spatial<S> {
    let h = &p.first_moment;
    let f = add3(
        &add3(&scale3(&p.mass, &m.a), &cross(&m.dw, h)),
        &cross(&m.w, &cross(&m.w, h)),
    );
    let n = add3(
        &add3(
            &mat_vec(&p.inertia, &m.dw),
            &cross(&m.w, &mat_vec(&p.inertia, &m.w)),
        ),
        &cross(h, &m.a),
    );
    (n, f)
}

/// Carries a wrench (n, f) at link i's origin back through joint i: returns τ_i's rigid part and
/// the wrench at the parent link's origin.
pub fn through_joint_back<S: Scalar>(
    chain: &Instance<S>,
    i: usize,
    x: &State<S>,
    w: &Spatial<S>,
) -> (S, Spatial<S>) {
    let j = &chain.joints[i];
    let w1 = force_to_parent(&j.after, w);
    let tau = match j.kind {
        JointType::Revolute => w1.0[2].clone(),
        JointType::Prismatic => w1.1[2].clone(),
    };
    let w0 = force_to_parent(&joint_motion(j.kind, &x.q[i], &x.trig[i]), &w1);
    (tau, force_to_parent(&j.before, &w0))
}

/// The drive torque of joint i: I_a·q̈ + F_v·q̇ + F_c,odd·sgn(q̇) + F_c,even·sgn(q̇)².
pub fn drive_torque<S: Scalar>(d: &Drive<S>, qd: &S, qdd: &S) -> Vec<S> {
    let terms = [d.rotor.clone() * qdd.clone(), d.friction(qd)];
    terms.into_iter().filter(|t| !t.is_exact_zero()).collect()
}

/// τ with the given link parameters and drives: with a floating base, the wrench on the base
/// (force, torque, base frame; its body's parameters `chain.base`) first, then the joints'.
pub fn rnea<S: Scalar>(
    chain: &Instance<S>,
    links: &[LinkInertia<S>],
    drives: &[Drive<S>],
    x: &State<S>,
    terms: Terms,
) -> Vec<S> {
    let n = chain.joints.len();
    let motions = forward(chain, x, terms.gravity);
    let mut tau = vec![S::zero(); n];
    let mut at_base: Vec<Spatial<S>> = Vec::new();
    // The wrenches the children of each joint pass to its link, in the order they arrive.
    let mut carried: Vec<Vec<Spatial<S>>> = vec![Vec::new(); n];
    for i in (0..n).rev() {
        let mut w = link_wrench(&links[i], &motions[i]);
        for c in std::mem::take(&mut carried[i]) {
            w = add6(&w, &c);
        }
        let (t, up) = through_joint_back(chain, i, x, &w);
        tau[i] = t;
        match chain.parent(i) {
            Some(p) => carried[p].push(up),
            None => at_base.push(up),
        }
        if terms.drives {
            let mut all = vec![tau[i].clone()];
            all.extend(drive_torque(&drives[i], &x.qd[i], &x.qdd[i]));
            tau[i] = S::sum(all);
        }
    }
    match &chain.base {
        None => chain.gather(tau, 0),
        Some(body) => {
            let own = link_wrench(body, &base_motion(chain, x, terms.gravity));
            let (n, f) = at_base.iter().fold(own, |w, c| add6(&w, c));
            // The base wrench as Pinocchio's free flyer: force, then torque.
            chain.gather(f.into_iter().chain(n).chain(tau).collect(), 6)
        }
    }
}

/// τ = B(q)q̈ + C(q,q̇)q̇ + g(q) (+ friction and rotor terms when `terms.drives`). With a
/// floating base, q has the base's seven coordinates first and q̇, q̈ its six velocities and
/// accelerations (Pinocchio's layout), and τ the base wrench first.
pub fn inverse_dynamics<S: Trig>(
    chain: &Instance<S>,
    q: &[S],
    qd: &[S],
    qdd: &[S],
    terms: Terms,
) -> Vec<S> {
    let links: Vec<_> = chain.joints.iter().map(|j| j.link_inertia()).collect();
    let drives: Vec<_> = chain.joints.iter().map(|j| j.drive()).collect();
    let split = Split::new(chain, q, qd, qdd);
    let trig = S::cos_sin(&split.q);
    rnea(chain, &links, &drives, &split.state(&trig), terms)
}

/// B(q) column by column: B e_j = τ(q, 0, e_j) without gravity (rotor inertia included).
pub fn mass_matrix_rnea<S: Trig>(chain: &Instance<S>, q: &[S]) -> Vec<Vec<S>> {
    let n = chain.coordinates() + chain.base_dof();
    let zero = vec![S::zero(); n];
    let cols: Vec<Vec<S>> = (0..n)
        .map(|j| {
            let mut e = zero.clone();
            e[j] = S::one();
            inverse_dynamics(
                chain,
                q,
                &zero,
                &e,
                Terms {
                    gravity: false,
                    drives: true,
                },
            )
        })
        .collect();
    (0..n)
        .map(|i| (0..n).map(|j| cols[j][i].clone()).collect())
        .collect()
}
