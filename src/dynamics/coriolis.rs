//! The Coriolis and centrifugal matrix C(q, q̇) of the Christoffel symbols, by a recursive
//! O(n²) algorithm generic over the scalar (Echeandía & Wensing, "Numerical methods to compute the
//! Coriolis matrix and Christoffel symbols for rigid-body systems", J. Comput. Nonlinear Dynam.
//! 16(9), 2021, the algorithm behind Pinocchio's `computeCoriolisMatrix`), in joint frames.
//!
//! With S_i the joint's motion subspace, Ṡ_i = v_i × S_i, the composite inertia I_i^C of the
//! subtree from link i, its time derivative İ_i^C and the subtree's momentum h_i = Σ_{k≥i} I_k v_k
//! (all world-frame quantities, here evaluated in link i's frame):
//!
//! f1_i = I_i^C Ṡ_i + B_i^C S_i = ½(Ẋ_i + I_i^C Ṡ_i + S_i ×* h_i),
//! f3_i = B_i^Cᵀ S_i = ½(Ẋ_i − I_i^C Ṡ_i − S_i ×* h_i),   X_i = I_i^C S_i, Ẋ_i = v_i ×* X_i + İ_i^C S_i,
//!
//! where B^C is the composite of the body factorisation B(I, v) = ½((v×*)I − I(v×) + (Iv)×̄*);
//! then for k on the path from i to the base: c_ki = S_kᵀ f1_i and, for k ≠ i,
//! c_ik = Ṡ_kᵀ X_i + S_kᵀ f3_i, each wrench carried from link i back to link k as in the composite
//! rigid body algorithm (entries of joints on other branches are zero). This C is the one of the
//! Christoffel symbols of B (the unique one with C(q, q̇)e_j = ½ ∂(C q̇)/∂q̇_j), so Ḃ − 2C is
//! skew-symmetric and C q̇ is Newton–Euler's velocity term. It is the O(n²) numeric C of the
//! library, and the generated code's C where it takes fewer operations than the closed form
//! ½(Ḃ + P − Pᵀ) (`generate.rs`, with its carried quantities named: the Panda, not the Puma 560).

pub(crate) use super::coriolis_setup::{axis, Setup};
use super::newton_euler::State;
use crate::model::instance::Instance;
use crate::scalar::Scalar;
use crate::spatial::{LinkInertia, Spatial};

/// C(q, q̇), n × n, row-major, with the Christoffel symbols of B (rotor inertia, on B's diagonal
/// and constant, adds nothing), computed in the joint frames (after each joint's motion), where
/// every S_i is e_z: S_kᵀ w is one component, Ṡ_i = v_i × e_z is sparse, and İ^C comes from
/// the coordinate derivative D_i of the composite inertia, D_{i−1} = X_i(D_i + q̇_i·ρ_i(I^C_i)),
/// with ρ_i the inertia's rate under the joint's own motion (no dual transforms of whole chains).
pub fn coriolis_matrix<S: Scalar>(chain: &Instance<S>, x: &State<S>) -> Vec<Vec<S>> {
    coriolis_matrix_with(chain, x, &|e: &S| e.clone())
}

/// [`coriolis_matrix`] with `bind` applied to the intermediate quantities (each
/// carried wrench, composite inertia, velocity): the symbolic instance can name them so their sums
/// are computed once instead of being flattened into every later sum.
pub fn coriolis_matrix_with<S: Scalar>(
    chain: &Instance<S>,
    x: &State<S>,
    bind: &dyn Fn(&S) -> S,
) -> Vec<Vec<S>> {
    coriolis_matrix_on(chain, &chain.link_inertias(), x, bind)
}

/// [`coriolis_matrix_with`] with the links' inertias (in link frames) given: Khalil's customised
/// bodies on the base parameters (`base_newton_euler.rs`) have the same B up to constants, so the
/// same C.
#[allow(clippy::needless_range_loop)] // c[i][k] and c[k][i]
pub fn coriolis_matrix_on<S: Scalar>(
    chain: &Instance<S>,
    bodies: &[LinkInertia<S>],
    x: &State<S>,
    bind: &dyn Fn(&S) -> S,
) -> Vec<Vec<S>> {
    let n = chain.joints.len();
    let setup = Setup::on_bodies(chain, bodies, x, bind);
    let to_parent = |k: usize, w: &Spatial<S>| setup.carry(k, w, bind);
    let mut c = vec![vec![S::zero(); n]; n];
    for i in 0..n {
        let [mut f1, mut f3, mut x2] = setup.wrenches[i].clone();
        c[i][i] = setup.along(i, &f1);
        let mut child = i;
        while let Some(k) = chain.parent(child) {
            f1 = to_parent(child, &f1);
            x2 = to_parent(child, &x2);
            f3 = to_parent(child, &f3);
            c[k][i] = setup.along(k, &f1);
            c[i][k] = setup.crossed(k, &f3, &x2, &|e: &S| e.clone());
            child = k;
        }
    }
    chain.gather_matrix(c, 0)
}
