//! Small fixed-size linear algebra over any [`Scalar`]: 3-vectors, 3×3 matrices, rigid transforms;
//! and the spatial layer on them: motion and force vectors in one order (`motion`), and a body's
//! spatial inertia (`inertia`).
//!
//! Zeros are skipped when multiplying, which keeps symbolic results small (DH tables are full of
//! exact zeros and ones).

pub mod inertia;
pub mod motion;

pub use inertia::LinkInertia;
pub use motion::Spatial;

use crate::scalar::Scalar;

pub type V3<S> = [S; 3];
pub type M3<S> = [[S; 3]; 3];

pub fn zero3<S: Scalar>() -> V3<S> {
    [S::zero(), S::zero(), S::zero()]
}

pub fn identity3<S: Scalar>() -> M3<S> {
    let (o, z) = (S::one(), S::zero());
    [
        [o.clone(), z.clone(), z.clone()],
        [z.clone(), o.clone(), z.clone()],
        [z.clone(), z, o],
    ]
}

/// Σ aᵢ·bᵢ, skipping exact zeros.
pub fn dot_terms<S: Scalar>(pairs: impl IntoIterator<Item = (S, S)>) -> S {
    let terms: Vec<S> = pairs
        .into_iter()
        .filter(|(a, b)| !a.is_exact_zero() && !b.is_exact_zero())
        .map(|(a, b)| a * b)
        .collect();
    S::sum(terms)
}

pub fn dot<S: Scalar>(a: &V3<S>, b: &V3<S>) -> S {
    dot_terms((0..3).map(|i| (a[i].clone(), b[i].clone())))
}

pub fn add3<S: Scalar>(a: &V3<S>, b: &V3<S>) -> V3<S> {
    [
        a[0].clone() + b[0].clone(),
        a[1].clone() + b[1].clone(),
        a[2].clone() + b[2].clone(),
    ]
}

pub fn sub3<S: Scalar>(a: &V3<S>, b: &V3<S>) -> V3<S> {
    [
        a[0].clone() - b[0].clone(),
        a[1].clone() - b[1].clone(),
        a[2].clone() - b[2].clone(),
    ]
}

pub fn scale3<S: Scalar>(k: &S, a: &V3<S>) -> V3<S> {
    [mul(k, &a[0]), mul(k, &a[1]), mul(k, &a[2])]
}

/// a·b with exact zeros short-circuited.
pub fn mul<S: Scalar>(a: &S, b: &S) -> S {
    if a.is_exact_zero() || b.is_exact_zero() {
        S::zero()
    } else {
        a.clone() * b.clone()
    }
}

pub fn cross<S: Scalar>(a: &V3<S>, b: &V3<S>) -> V3<S> {
    [
        mul(&a[1], &b[2]) - mul(&a[2], &b[1]),
        mul(&a[2], &b[0]) - mul(&a[0], &b[2]),
        mul(&a[0], &b[1]) - mul(&a[1], &b[0]),
    ]
}

pub fn mat_vec<S: Scalar>(m: &M3<S>, v: &V3<S>) -> V3<S> {
    [dot(&m[0], v), dot(&m[1], v), dot(&m[2], v)]
}

/// mᵀ·v.
pub fn mat_t_vec<S: Scalar>(m: &M3<S>, v: &V3<S>) -> V3<S> {
    let col = |j: usize| dot_terms((0..3).map(|i| (m[i][j].clone(), v[i].clone())));
    [col(0), col(1), col(2)]
}

pub fn mat_mul<S: Scalar>(a: &M3<S>, b: &M3<S>) -> M3<S> {
    let e = |i: usize, j: usize| dot_terms((0..3).map(|k| (a[i][k].clone(), b[k][j].clone())));
    [
        [e(0, 0), e(0, 1), e(0, 2)],
        [e(1, 0), e(1, 1), e(1, 2)],
        [e(2, 0), e(2, 1), e(2, 2)],
    ]
}

pub fn transpose<S: Scalar>(m: &M3<S>) -> M3<S> {
    let e = |i: usize, j: usize| m[j][i].clone();
    [
        [e(0, 0), e(0, 1), e(0, 2)],
        [e(1, 0), e(1, 1), e(1, 2)],
        [e(2, 0), e(2, 1), e(2, 2)],
    ]
}

/// A rigid transform a_from_b: p_a = rot·p_b + pos.
#[derive(Clone, Debug)]
pub struct Transform<S> {
    pub rot: M3<S>,
    pub pos: V3<S>,
}

impl<S: Scalar> Transform<S> {
    pub fn identity() -> Self {
        Transform {
            rot: identity3(),
            pos: zero3(),
        }
    }
    pub fn rot_x(c: S, s: S) -> Self {
        let (o, z) = (S::one(), S::zero());
        Transform {
            rot: [
                [o, z.clone(), z.clone()],
                [z.clone(), c.clone(), -s.clone()],
                [z, s, c],
            ],
            pos: zero3(),
        }
    }
    pub fn rot_z(c: S, s: S) -> Self {
        let (o, z) = (S::one(), S::zero());
        Transform {
            rot: [
                [c.clone(), -s.clone(), z.clone()],
                [s, c, z.clone()],
                [z.clone(), z, o],
            ],
            pos: zero3(),
        }
    }
    pub fn trans(x: S, y: S, z: S) -> Self {
        Transform {
            rot: identity3(),
            pos: [x, y, z],
        }
    }
    /// self · other.
    pub fn then(&self, other: &Transform<S>) -> Transform<S> {
        Transform {
            rot: mat_mul(&self.rot, &other.rot),
            pos: add3(&mat_vec(&self.rot, &other.pos), &self.pos),
        }
    }
    pub fn apply(&self, p: &V3<S>) -> V3<S> {
        add3(&mat_vec(&self.rot, p), &self.pos)
    }
    pub fn map<T>(&self, f: &mut impl FnMut(&S) -> T) -> Transform<T> {
        Transform {
            rot: [0, 1, 2].map(|i| [0, 1, 2].map(|j| f(&self.rot[i][j]))),
            pos: [0, 1, 2].map(|i| f(&self.pos[i])),
        }
    }
}

/// The rotation of the unit quaternion x i + y j + z k + w (scalar last, as Pinocchio and Eigen
/// store it): R = (w² − |u|²)·1 + 2 u uᵀ + 2w [u]×, written with 1 − 2(·) on the diagonal.
pub fn quaternion_rotation<S: Scalar>(x: &S, y: &S, z: &S, w: &S) -> M3<S> {
    let two = S::from_i64(2);
    let p = |a: &S, b: &S| mul(&two, &mul(a, b));
    let one = S::one();
    [
        [
            one.clone() - p(y, y) - p(z, z),
            p(x, y) - p(z, w),
            p(x, z) + p(y, w),
        ],
        [
            p(x, y) + p(z, w),
            one.clone() - p(x, x) - p(z, z),
            p(y, z) - p(x, w),
        ],
        [
            p(x, z) - p(y, w),
            p(y, z) + p(x, w),
            one - p(x, x) - p(y, y),
        ],
    ]
}

/// The cross-product matrix [a]×, with [a]×·b = a × b.
pub fn skew<S: Scalar>(a: &V3<S>) -> M3<S> {
    let z = S::zero();
    [
        [z.clone(), -a[2].clone(), a[1].clone()],
        [a[2].clone(), z.clone(), -a[0].clone()],
        [-a[1].clone(), a[0].clone(), z],
    ]
}
