//! A rigid body's spatial inertia as its standard parameters about a frame's origin: the mass m,
//! the first moment h = m·c and the inertia I_O (Featherstone, Rigid Body Dynamics Algorithms,
//! §2.13), with what the algorithms do to it: build it from a body, carry it to a parent frame, add
//! two, and apply it to a motion.

use super::motion::Spatial;
use super::{add3, cross, dot, mat_mul, mat_vec, mul, scale3, zero3, Transform, M3, V3};
use crate::scalar::Scalar;

/// A body's standard parameters about a frame's origin, in that frame's axes.
#[derive(Clone, Debug)]
pub struct LinkInertia<S> {
    pub mass: S,
    /// m·c, the first moment of mass.
    pub first_moment: V3<S>,
    /// I_O = I_C + m(|c|²·1 − c cᵀ).
    pub inertia: M3<S>,
}

impl<S: Scalar> LinkInertia<S> {
    pub fn zero() -> Self {
        LinkInertia {
            mass: S::zero(),
            first_moment: zero3(),
            inertia: [zero3(), zero3(), zero3()],
        }
    }

    /// A body's standard parameters from its mass, centre of mass and inertia about the centre.
    pub fn of_body(m: &S, c: &V3<S>, inertia_about_com: &M3<S>) -> Self {
        let first_moment = scale3(m, c);
        let c2 = dot(c, c);
        let inertia = [0, 1, 2].map(|i| {
            [0, 1, 2].map(|j| {
                let mut shift = mul(&c[i], &c[j]);
                shift = if i == j { c2.clone() - shift } else { -shift };
                inertia_about_com[i][j].clone() + mul(m, &shift)
            })
        });
        LinkInertia {
            mass: m.clone(),
            first_moment,
            inertia,
        }
    }

    /// The inertia moved from a child frame to its parent frame through parent_from_child:
    /// h' = m·p + R·h, I' = R·I·Rᵀ − [p]×[R·h]× − [R·h]×[p]× − m·[p]×[p]×.
    pub fn to_parent(&self, t: &Transform<S>) -> Self {
        let (p, m) = (&t.pos, &self.mass);
        let rh = mat_vec(&t.rot, &self.first_moment);
        let first_moment = add3(&scale3(m, p), &rh);
        // R·I·Rᵀ is symmetric: its upper triangle, (R·I)_i · R_j, mirrored.
        let ri = mat_mul(&t.rot, &self.inertia);
        // −[a]×[b]× = (a·b)·1 − b aᵀ
        let neg_cross2 = |a: &V3<S>, b: &V3<S>, i: usize, j: usize| -> S {
            let d = if i == j { dot(a, b) } else { S::zero() };
            d - mul(&b[i], &a[j])
        };
        let entry = |i: usize, j: usize| -> S {
            S::sum(
                [
                    dot(&ri[i], &t.rot[j]),
                    neg_cross2(p, &rh, i, j),
                    neg_cross2(&rh, p, i, j),
                    mul(m, &neg_cross2(p, p, i, j)),
                ]
                .into_iter()
                .filter(|x| !x.is_exact_zero())
                .collect(),
            )
        };
        let upper = [0, 1, 2].map(|i| [0, 1, 2].map(|j| (j >= i).then(|| entry(i, j))));
        let inertia = [0, 1, 2].map(|i| {
            [0, 1, 2].map(|j| {
                upper[i.min(j)][i.max(j)]
                    .clone()
                    .expect("the upper triangle")
            })
        });
        LinkInertia {
            mass: m.clone(),
            first_moment,
            inertia,
        }
    }

    /// The inertia of two bodies about the same frame.
    pub fn add(&self, b: &Self) -> Self {
        LinkInertia {
            mass: self.mass.clone() + b.mass.clone(),
            first_moment: add3(&self.first_moment, &b.first_moment),
            inertia: [0, 1, 2]
                .map(|i| [0, 1, 2].map(|j| self.inertia[i][j].clone() + b.inertia[i][j].clone())),
        }
    }

    /// The momentum of the body moving at (w, u): (I_O w + h × u, m u + w × h).
    pub fn apply(&self, m: &Spatial<S>) -> Spatial<S> {
        let h = &self.first_moment;
        (
            add3(&mat_vec(&self.inertia, &m.0), &cross(h, &m.1)),
            add3(&scale3(&self.mass, &m.1), &cross(&m.0, h)),
        )
    }
}
