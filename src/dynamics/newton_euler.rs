//! The recursive Newton–Euler algorithm, generic over the scalar (Featherstone, Rigid Body
//! Dynamics Algorithms, ch. 5; Siciliano et al. §7.5), on the joint chain:
//!
//! forward, base to tip: angular velocity ω, angular acceleration ω̇ and origin acceleration a of
//! each frame, starting from a₀ = −g₀ so gravity enters as a base acceleration;
//! per link: F = m·a_C, N = I_C·ω̇ + ω × (I_C·ω);
//! backward, tip to base: force f and moment n at each frame origin; τ_i is the joint-axis
//! component of n (revolute) or of f (prismatic). Each joint is three stages: the fixed transform
//! before it, the motion about/along z, the fixed transform after it.

use crate::chain::Chain;
use crate::kinematics::joint_motion;
use crate::model::JointType;
use crate::scalar::Scalar;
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

#[derive(Clone)]
struct Motion<S> {
    w: V3<S>,
    dw: V3<S>,
    a: V3<S>,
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
fn force_to_parent<S: Scalar>(t: &Transform<S>, f: &V3<S>, n: &V3<S>) -> (V3<S>, V3<S>) {
    let fp = mat_vec(&t.rot, f);
    let np = add3(&mat_vec(&t.rot, n), &cross(&t.pos, &fp));
    (fp, np)
}

/// τ = B(q)q̈ + C(q,q̇)q̇ + g(q) (+ friction and rotor terms when `terms.drives`).
pub fn inverse_dynamics<S: Scalar>(
    chain: &Chain<S>,
    q: &[S],
    qd: &[S],
    qdd: &[S],
    terms: Terms,
) -> Vec<S> {
    let n = chain.joints.len();
    let mut m = Motion {
        w: zero3(),
        dw: zero3(),
        a: if terms.gravity {
            chain.gravity.clone().map(|g| -g)
        } else {
            zero3()
        },
    };
    let mut motions = Vec::with_capacity(n);
    let mut wrench = Vec::with_capacity(n);
    for (i, j) in chain.joints.iter().enumerate() {
        let mj = joint_motion(j.kind, &q[i]);
        m = through_fixed(&j.before, &m);
        m = through_joint(j.kind, &mj, &m, &q[i], &qd[i], &qdd[i]);
        m = through_fixed(&j.after, &m);
        let c = &j.com;
        let ac = add3(&add3(&m.a, &cross(&m.dw, c)), &cross(&m.w, &cross(&m.w, c)));
        let f = scale3(&j.mass, &ac);
        let nc = add3(
            &mat_vec(&j.inertia, &m.dw),
            &cross(&m.w, &mat_vec(&j.inertia, &m.w)),
        );
        wrench.push((f.clone(), add3(&nc, &cross(c, &f))));
        motions.push(mj);
    }
    let mut tau = vec![S::zero(); n];
    let mut child: Option<(V3<S>, V3<S>)> = None;
    for i in (0..n).rev() {
        let j = &chain.joints[i];
        let (mut f, mut nm) = wrench[i].clone();
        if let Some((fc, ncm)) = child.take() {
            f = add3(&f, &fc);
            nm = add3(&nm, &ncm);
        }
        let (f1, n1) = force_to_parent(&j.after, &f, &nm);
        tau[i] = match j.kind {
            JointType::Revolute => n1[2].clone(),
            JointType::Prismatic => f1[2].clone(),
        };
        let (f0, n0) = force_to_parent(&motions[i], &f1, &n1);
        child = Some(force_to_parent(&j.before, &f0, &n0));
        if terms.drives {
            let s = qd[i].sign();
            let extra = vec![
                tau[i].clone(),
                j.rotor.clone() * qdd[i].clone(),
                j.fv.clone() * qd[i].clone(),
                j.fc_odd.clone() * s.clone(),
                j.fc_even.clone() * s.clone() * s,
            ];
            tau[i] = S::sum(extra.into_iter().filter(|x| !x.is_exact_zero()).collect());
        }
    }
    tau
}

/// B(q) column by column: B e_j = τ(q, 0, e_j) without gravity (rotor inertia included).
pub fn mass_matrix_rnea<S: Scalar>(chain: &Chain<S>, q: &[S]) -> Vec<Vec<S>> {
    let n = q.len();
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
