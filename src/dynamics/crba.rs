//! The joint-space inertia matrix B(q) by the composite rigid body algorithm (Featherstone, Rigid
//! Body Dynamics Algorithms, ch. 6), generic over the scalar, on the kinematic tree with a fixed or
//! a floating base.

use super::newton_euler::{through_joint_back, State};
use crate::kinematics::joint_motion;
use crate::model::instance::Instance;
use crate::model::JointType;
use crate::scalar::Scalar;
use crate::spatial::{cross, mat_vec, zero3, LinkInertia};

/// B(q) by the composite rigid body algorithm (Featherstone, ch. 6): the composite inertia of
/// each subtree, moved to the link frame; the wrench it needs for a unit acceleration of joint j,
/// carried back to the base, gives column j on the path to the base (rotor inertia on the
/// diagonal; entries of joints on other branches are zero).
pub fn mass_matrix_crba<S: Scalar>(chain: &Instance<S>, x: &State<S>) -> Vec<Vec<S>> {
    mass_matrix_crba_by(chain, Transport::Whole, x)
}

/// [`mass_matrix_crba`] with the composite inertias moved by `transport`.
pub fn mass_matrix_crba_by<S: Scalar>(
    chain: &Instance<S>,
    transport: Transport,
    x: &State<S>,
) -> Vec<Vec<S>> {
    let links = chain.joints.iter().map(|j| j.link_inertia()).collect();
    let rotors: Vec<S> = chain.joints.iter().map(|j| j.rotor.clone()).collect();
    mass_matrix_crba_with(chain, links, chain.base.clone(), &rotors, transport, x)
}

/// How a composite inertia is moved into its parent's frame. The same value either way; as
/// expressions, `Stepwise` moves it through the joint's fixed transform after the motion, the
/// joint's motion and the fixed transform before it one at a time, so that a generic twist's
/// constant rotation is applied to the inertia's entries on its own instead of multiplied into
/// the joint's rotation (the generic 6R arm's B 438 → 362 instructions, the Puma's 153 → 130; a
/// few more for others: the generated code costs both).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transport {
    /// Through the joint's whole transform at once.
    Whole,
    /// Through its three parts one by one.
    Stepwise,
}

/// [`mass_matrix_crba`] with the bodies' parameters (`links`, a floating base's `base`) and the
/// reflected rotor inertias given (the customised algorithm's base parameters), the composite
/// inertias moved by `transport`.
pub fn mass_matrix_crba_with<S: Scalar>(
    chain: &Instance<S>,
    links: Vec<LinkInertia<S>>,
    base: Option<LinkInertia<S>>,
    rotors: &[S],
    transport: Transport,
    x: &State<S>,
) -> Vec<Vec<S>> {
    let n = chain.joints.len();
    let o = chain.base_dof();
    let (composite, base) = composites(chain, links, base, transport, x);
    let mut b = vec![vec![S::zero(); n + o]; n + o];
    if let Some(c) = &base {
        base_block(&mut b, c);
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
        // The composite body's momentum at that unit motion, carried back to the base.
        let mut w = composite[j].apply(&(w, v));
        for i in chain.path_to_base(j) {
            let (t, up) = through_joint_back(chain, i, x, &w);
            b[o + i][o + j] = t;
            w = up;
        }
        if o > 0 {
            // Force, then torque, as the base's rows.
            for (k, e) in w.1.into_iter().chain(w.0).enumerate() {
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

/// Each link's composite inertia (its subtree's, in its frame) and, on a floating base, the whole
/// robot's at the base.
fn composites<S: Scalar>(
    chain: &Instance<S>,
    links: Vec<LinkInertia<S>>,
    base: Option<LinkInertia<S>>,
    transport: Transport,
    x: &State<S>,
) -> (Vec<LinkInertia<S>>, Option<LinkInertia<S>>) {
    let mut composite = links;
    let mut base = (chain.base_dof() > 0).then(|| base.unwrap_or_else(LinkInertia::zero));
    for j in (0..chain.joints.len()).rev() {
        let jj = &chain.joints[j];
        let motion = joint_motion(jj.kind, &x.q[j], &x.trig[j]);
        let moved = || match transport {
            Transport::Whole => composite[j].to_parent(&jj.before.then(&motion).then(&jj.after)),
            Transport::Stepwise => composite[j]
                .to_parent(&jj.after)
                .to_parent(&motion)
                .to_parent(&jj.before),
        };
        match (jj.parent, &mut base) {
            (Some(parent), _) => composite[parent] = composite[parent].add(&moved()),
            (None, Some(b)) => *b = b.add(&moved()),
            (None, None) => {}
        }
    }
    (composite, base)
}

/// The whole robot's spatial inertia `c` at the base origin as B's first 6 × 6 block, rows
/// (f, n), columns (v̇, ω̇): f = m·v̇ − h × ω̇, n = h × v̇ + I_O·ω̇.
fn base_block<S: Scalar>(b: &mut [Vec<S>], c: &LinkInertia<S>) {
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
