//! Spatial motion and force vectors at a frame's origin, in its axes (Featherstone, Rigid Body
//! Dynamics Algorithms, ch. 2), in one order: angular part first. A motion is (ω, v), the angular
//! velocity and the origin's velocity; a force is (n, f), the moment about the origin and the
//! force.

use super::{add3, cross, mat_t_vec, mat_vec, Transform, V3};
use crate::scalar::Scalar;

/// A spatial motion (ω, v) or force (n, f): the angular part first.
pub type Spatial<S> = (V3<S>, V3<S>);

/// A motion carried through a fixed transform parent_from_child: (Rᵀω, Rᵀ(v + ω × p)).
pub fn motion_to_child<S: Scalar>(t: &Transform<S>, m: &Spatial<S>) -> Spatial<S> {
    let v = add3(&m.1, &cross(&m.0, &t.pos));
    (mat_t_vec(&t.rot, &m.0), mat_t_vec(&t.rot, &v))
}

/// A force (n, f) at the child frame's origin carried through parent_from_child to the parent's
/// origin and axes: (R n + p × R f, R f).
pub fn force_to_parent<S: Scalar>(t: &Transform<S>, w: &Spatial<S>) -> Spatial<S> {
    let f = mat_vec(&t.rot, &w.1);
    let n = add3(&mat_vec(&t.rot, &w.0), &cross(&t.pos, &f));
    (n, f)
}

/// (ω, v) × (w, u) = (ω × w, ω × u + v × w).
pub fn motion_cross<S: Scalar>(a: &Spatial<S>, b: &Spatial<S>) -> Spatial<S> {
    (
        cross(&a.0, &b.0),
        add3(&cross(&a.0, &b.1), &cross(&a.1, &b.0)),
    )
}

/// (ω, v) ×* (n, f) = (ω × n + v × f, ω × f).
pub fn force_cross<S: Scalar>(a: &Spatial<S>, f: &Spatial<S>) -> Spatial<S> {
    (
        add3(&cross(&a.0, &f.0), &cross(&a.1, &f.1)),
        cross(&a.0, &f.1),
    )
}

/// The sum of two motions or of two forces.
pub fn add6<S: Scalar>(a: &Spatial<S>, b: &Spatial<S>) -> Spatial<S> {
    (add3(&a.0, &b.0), add3(&a.1, &b.1))
}
