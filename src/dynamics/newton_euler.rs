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
use crate::model::instance::{Drive, Instance, LinkInertia};
use crate::model::JointType;
use crate::scalar::{Scalar, Trig};
use crate::spatial::{add3, cross, mat_t_vec, mat_vec, scale3, zero3, Transform, V3};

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

/// (f, n) at the child frame origin, expressed in the parent frame at its origin.
pub(crate) fn force_to_parent<S: Scalar>(t: &Transform<S>, f: &V3<S>, n: &V3<S>) -> (V3<S>, V3<S>) {
    let fp = mat_vec(&t.rot, f);
    let np = add3(&mat_vec(&t.rot, n), &cross(&t.pos, &fp));
    (fp, np)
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

/// The inertial wrench (F, N_O) of a link, at its origin and in its axes.
pub fn link_wrench<S: Scalar>(p: &LinkInertia<S>, m: &Motion<S>) -> (V3<S>, V3<S>) {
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
    (f, n)
}

/// Carries a wrench at link i's origin back through joint i: returns τ_i's rigid part and the
/// wrench at the parent link's origin.
pub fn through_joint_back<S: Scalar>(
    chain: &Instance<S>,
    i: usize,
    x: &State<S>,
    f: &V3<S>,
    n: &V3<S>,
) -> (S, V3<S>, V3<S>) {
    let j = &chain.joints[i];
    let (f1, n1) = force_to_parent(&j.after, f, n);
    let tau = match j.kind {
        JointType::Revolute => n1[2].clone(),
        JointType::Prismatic => f1[2].clone(),
    };
    let (f0, n0) = force_to_parent(&joint_motion(j.kind, &x.q[i], &x.trig[i]), &f1, &n1);
    let (fp, np) = force_to_parent(&j.before, &f0, &n0);
    (tau, fp, np)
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
    let mut at_base: Vec<(V3<S>, V3<S>)> = Vec::new();
    // The wrenches the children of each joint pass to its link, in the order they arrive.
    let mut carried: Vec<Vec<(V3<S>, V3<S>)>> = vec![Vec::new(); n];
    for i in (0..n).rev() {
        let (mut f, mut nm) = link_wrench(&links[i], &motions[i]);
        for (fc, nc) in std::mem::take(&mut carried[i]) {
            f = add3(&f, &fc);
            nm = add3(&nm, &nc);
        }
        let (t, fp, np) = through_joint_back(chain, i, x, &f, &nm);
        tau[i] = t;
        match chain.parent(i) {
            Some(p) => carried[p].push((fp, np)),
            None => at_base.push((fp, np)),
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
            let (f, n) = at_base
                .into_iter()
                .fold(own, |(f, n), (fc, nc)| (add3(&f, &fc), add3(&n, &nc)));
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

/// A rigid body's inertia (m, h, I_O) moved from a child frame to its parent frame:
/// h' = m·p + R·h, I' = R·I·Rᵀ − [p]×[R·h]× − [R·h]×[p]× − m·[p]×[p]×.
pub(crate) fn inertia_to_parent<S: Scalar>(t: &Transform<S>, l: &LinkInertia<S>) -> LinkInertia<S> {
    use crate::spatial::{dot, mat_mul, mul, transpose};
    let (p, m) = (&t.pos, &l.mass);
    let rh = mat_vec(&t.rot, &l.first_moment);
    let first_moment = add3(&scale3(m, p), &rh);
    let rot = mat_mul(&mat_mul(&t.rot, &l.inertia), &transpose(&t.rot));
    // −[a]×[b]× = (a·b)·1 − b aᵀ
    let neg_cross2 = |a: &V3<S>, b: &V3<S>, i: usize, j: usize| -> S {
        let d = if i == j { dot(a, b) } else { S::zero() };
        d - mul(&b[i], &a[j])
    };
    let inertia = [0, 1, 2].map(|i| {
        [0, 1, 2].map(|j| {
            S::sum(
                [
                    rot[i][j].clone(),
                    neg_cross2(p, &rh, i, j),
                    neg_cross2(&rh, p, i, j),
                    mul(m, &neg_cross2(p, p, i, j)),
                ]
                .into_iter()
                .filter(|x| !x.is_exact_zero())
                .collect(),
            )
        })
    });
    LinkInertia {
        mass: m.clone(),
        first_moment,
        inertia,
    }
}

pub(crate) fn add_inertia<S: Scalar>(a: &LinkInertia<S>, b: &LinkInertia<S>) -> LinkInertia<S> {
    LinkInertia {
        mass: a.mass.clone() + b.mass.clone(),
        first_moment: add3(&a.first_moment, &b.first_moment),
        inertia: [0, 1, 2]
            .map(|i| [0, 1, 2].map(|j| a.inertia[i][j].clone() + b.inertia[i][j].clone())),
    }
}

/// B(q) by the composite rigid body algorithm (Featherstone, ch. 6): the composite inertia of
/// each subtree, moved to the link frame; the wrench it needs for a unit acceleration of joint j,
/// carried back to the base, gives column j on the path to the base (rotor inertia on the
/// diagonal; entries of joints on other branches are zero).
pub fn mass_matrix_crba<S: Scalar>(chain: &Instance<S>, x: &State<S>) -> Vec<Vec<S>> {
    let links = chain.joints.iter().map(|j| j.link_inertia()).collect();
    let rotors: Vec<S> = chain.joints.iter().map(|j| j.rotor.clone()).collect();
    mass_matrix_crba_with(chain, links, chain.base.clone(), &rotors, x)
}

/// [`mass_matrix_crba`] with the bodies' parameters (`links`, a floating base's `base`) and the
/// reflected rotor inertias given (the customised algorithm's base parameters).
pub fn mass_matrix_crba_with<S: Scalar>(
    chain: &Instance<S>,
    links: Vec<LinkInertia<S>>,
    base: Option<LinkInertia<S>>,
    rotors: &[S],
    x: &State<S>,
) -> Vec<Vec<S>> {
    let n = chain.joints.len();
    let o = chain.base_dof();
    let mut composite = links;
    let mut base = (o > 0).then(|| base.unwrap_or_else(LinkInertia::zero));
    for j in (0..n).rev() {
        let jj = &chain.joints[j];
        let parent_from_link = || {
            jj.before
                .then(&joint_motion(jj.kind, &x.q[j], &x.trig[j]))
                .then(&jj.after)
        };
        match (jj.parent, &mut base) {
            (Some(parent), _) => {
                let moved = inertia_to_parent(&parent_from_link(), &composite[j]);
                composite[parent] = add_inertia(&composite[parent], &moved);
            }
            (None, Some(b)) => {
                *b = add_inertia(b, &inertia_to_parent(&parent_from_link(), &composite[j]))
            }
            (None, None) => {}
        }
    }
    let mut b = vec![vec![S::zero(); n + o]; n + o];
    if let Some(c) = &base {
        // The whole robot's spatial inertia at the base origin, rows (f, n), columns (v̇, ω̇):
        // f = m·v̇ − h × ω̇, n = h × v̇ + I_O·ω̇.
        let hx = crate::spatial::skew(&c.first_moment);
        for i in 0..3 {
            b[i][i] = c.mass.clone();
            for k in 0..3 {
                b[i][3 + k] = -hx[i][k].clone();
                b[3 + i][k] = hx[i][k].clone();
                b[3 + i][3 + k] = c.inertia[i][k].clone();
            }
        }
    }
    for j in 0..n {
        let jj = &chain.joints[j];
        // The joint's unit motion at the link origin, in link axes: the axis a = afterᵀ·e_z through
        // the joint frame's origin o = −afterᵀ·after.pos.
        let rt = crate::spatial::transpose(&jj.after.rot);
        let a = [rt[0][2].clone(), rt[1][2].clone(), rt[2][2].clone()];
        let (w, v) = match jj.kind {
            JointType::Revolute => {
                let o = mat_vec(&rt, &jj.after.pos).map(|c| -c);
                let v = cross(&o, &a);
                (a, v)
            }
            JointType::Prismatic => (zero3(), a),
        };
        let c = &composite[j];
        let f = add3(&scale3(&c.mass, &v), &cross(&w, &c.first_moment));
        let nm = add3(&mat_vec(&c.inertia, &w), &cross(&c.first_moment, &v));
        let (mut f, mut nm) = (f, nm);
        for i in chain.path_to_base(j) {
            let (t, fp, np) = through_joint_back(chain, i, x, &f, &nm);
            b[o + i][o + j] = t;
            (f, nm) = (fp, np);
        }
        if o > 0 {
            for (k, e) in f.into_iter().chain(nm).enumerate() {
                b[k][o + j] = e;
            }
        }
        let d = o + j;
        b[d][d] = S::sum(
            [b[d][d].clone(), rotors[j].clone()]
                .into_iter()
                .filter(|s| !s.is_exact_zero())
                .collect(),
        );
        let column: Vec<S> = b.iter().take(d).map(|row| row[d].clone()).collect();
        for (i, v) in column.into_iter().enumerate() {
            b[d][i] = v;
        }
    }
    chain.gather_matrix(b, o)
}
