//! g(q) from each subtree's mass and first moment, generic over the scalar: gravity's wrench on
//! the subtree from joint i is (h_i × g_i, M_i g_i) at the joint's origin, with g_i the gravity
//! vector and h_i = Σ_k m_k c_k the subtree's first moment, both in the joint's axes, so
//!
//! g_i = −(h_i × g_i)_z (revolute about z), g_i = −M_i g_i,z (prismatic along z).
//!
//! The gravity vector goes from the base to the leaves and the first moments from the leaves to
//! the base, one rotation per joint each; the two recursions are independent, so the function's
//! dependency chain is one of them, not both after each other as in Newton–Euler at rest (whose
//! backward pass carries a force and a moment, six components, where this carries three). Only
//! masses and first moments enter, so Khalil's base parameters' bodies give the same g.

use super::newton_euler::State;
use crate::kinematics::joint_motion;
use crate::model::instance::Instance;
use crate::model::JointType;
use crate::scalar::Scalar;
use crate::spatial::{add3, mat_t_vec, mat_vec, scale3, LinkInertia, Transform, V3};

/// g(q) on the given bodies (link frames), one entry per coordinate; `bind` names the carried
/// vectors (`intermediates::bind` for generated code). `None` for a floating base (its six rows
/// are the base's wrench, which this does not compute).
pub fn gravity_from_moments<S: Scalar>(
    chain: &Instance<S>,
    bodies: &[LinkInertia<S>],
    x: &State<S>,
    bind: &dyn Fn(&S) -> S,
) -> Option<Vec<S>> {
    if chain.base.is_some() {
        return None;
    }
    let n = chain.joints.len();
    let named = |v: V3<S>| v.map(|e| bind(&e));
    let motions: Vec<Transform<S>> = (0..n)
        .map(|i| joint_motion(chain.joints[i].kind, &x.q[i], &x.trig[i]))
        .collect();
    // Base to leaves: gravity in each joint's axes (after its motion) and in its link's.
    let mut in_joint: Vec<V3<S>> = Vec::with_capacity(n);
    let mut in_link: Vec<V3<S>> = Vec::with_capacity(n);
    for (i, j) in chain.joints.iter().enumerate() {
        let from = j.parent.map_or(&chain.gravity, |p| &in_link[p]);
        let g = named(mat_t_vec(&motions[i].rot, &mat_t_vec(&j.before.rot, from)));
        in_link.push(named(mat_t_vec(&j.after.rot, &g)));
        in_joint.push(g);
    }
    // Leaves to base: each subtree's mass and first moment about its link's origin (link axes),
    // a child's added once it is complete (children come after their parents).
    let mut mass: Vec<S> = bodies.iter().map(|b| b.mass.clone()).collect();
    let mut moment: Vec<V3<S>> = bodies.iter().map(|b| b.first_moment.clone()).collect();
    let mut g = vec![S::zero(); n];
    for i in (0..n).rev() {
        let j = &chain.joints[i];
        let h = named(moved(&j.after, &moment[i], &mass[i]));
        let gi = &in_joint[i];
        g[i] = match j.kind {
            JointType::Revolute => h[1].clone() * gi[0].clone() - h[0].clone() * gi[1].clone(),
            JointType::Prismatic => -(mass[i].clone() * gi[2].clone()),
        };
        if let Some(p) = j.parent {
            let before = moved(&j.before, &moved(&motions[i], &h, &mass[i]), &mass[i]);
            moment[p] = named(add3(&moment[p], &before));
            mass[p] = bind(&(mass[p].clone() + mass[i].clone()));
        }
    }
    Some(chain.gather(g, 0))
}

/// A first moment h of mass m about a frame's origin, given in the frame t places (child axes),
/// as the first moment about t's parent frame's origin in its axes: R·h + m·p.
fn moved<S: Scalar>(t: &Transform<S>, h: &V3<S>, m: &S) -> V3<S> {
    add3(&mat_vec(&t.rot, h), &scale3(m, &t.pos))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::carried_lanes::testing::{numeric_chain, uniform};
    use crate::dynamics::newton_euler::rnea;
    use crate::dynamics::Terms;

    /// Against Newton–Euler at rest (q̇ = q̈ = 0, gravity only), at random configurations.
    fn check(path: &str, values: &[(&str, f64)]) {
        let chain = numeric_chain(path, values);
        let n = chain.joints.len();
        let links = chain.link_inertias();
        let drives: Vec<_> = chain.joints.iter().map(|j| j.drive()).collect();
        let mut r = uniform(11u64);
        for _ in 0..5 {
            let q: Vec<f64> = (0..n).map(|_| r() * 3.0).collect();
            let trig: Vec<(f64, f64)> = q.iter().map(|x| (x.cos(), x.sin())).collect();
            let zero = vec![0.0; n];
            let state = State {
                q: &q,
                trig: &trig,
                qd: &zero,
                qdd: &zero,
                base: None,
            };
            let want = rnea(&chain, &links, &drives, &state, Terms::RIGID);
            let got = gravity_from_moments(&chain, &links, &state, &|e: &f64| *e).expect("fixed");
            assert_eq!(got.len(), want.len(), "{path}");
            let scale = want.iter().fold(1.0f64, |m, w| m.max(w.abs()));
            for (k, (a, b)) in got.iter().zip(&want).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-12 * scale,
                    "{path} g_{k}: {a} against Newton–Euler's {b}"
                );
            }
        }
    }

    #[test]
    fn matches_newton_euler_on_arms_and_trees() {
        let root = env!("CARGO_MANIFEST_DIR");
        let mixed = [("g", 9.81), ("M", 1.3), ("L3", 0.25)];
        for (path, values) in [
            ("examples/puma560.toml", &[][..]),
            ("examples/panda.toml", &[]),
            ("tests/data/generic_mdh5.toml", &[]),
            ("tests/data/mixed7.toml", &mixed[..]),
            ("tests/data/tree5.toml", &[("g", 9.81), ("m3", 0.8)]),
            ("tests/data/urdf/tilted_tree.urdf", &[]),
            ("tests/data/urdf/mimic_gripper.urdf", &[]),
        ] {
            check(&format!("{root}/{path}"), values);
        }
    }

    #[test]
    fn a_floating_base_has_no_such_form() {
        let root = env!("CARGO_MANIFEST_DIR");
        let chain = numeric_chain(&format!("{root}/tests/data/floating_arm.toml"), &[]);
        assert!(chain.base.is_some(), "the test robot floats");
        let n = chain.joints.len();
        let (q, trig) = (vec![0.0; n], vec![(1.0, 0.0); n]);
        let state = State {
            q: &q,
            trig: &trig,
            qd: &q,
            qdd: &q,
            base: None,
        };
        let links = chain.link_inertias();
        assert!(gravity_from_moments(&chain, &links, &state, &|e: &f64| *e).is_none());
    }
}
