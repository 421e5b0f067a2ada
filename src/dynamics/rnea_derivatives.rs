//! ∂τ/∂q of a fixed-base tree by an analytical O(n²) recursion, generic over the scalar (the
//! spatial-vector form of Singh, Russell & Wensing, "Efficient analytical derivatives of
//! rigid-body dynamics using spatial vector algebra", IEEE RA-L 7(2), 2022), on the quantities of
//! the recursive Coriolis matrix (`coriolis.rs`), whose carried wrenches it shares.
//!
//! With world-frame quantities: S_j the joint's motion subspace, v_j and a_j the link's spatial
//! velocity and acceleration (gravity as the base accelerating by −g), f_j = I_j a_j + v_j ×* I_j v_j,
//! F_j = Σ_{k⪰j} f_k the wrench joint j carries, I^C_j, İ^C_j and h_j the subtree's composite
//! inertia, its rate and momentum, B^C_j the composite of B(I, v) (`coriolis.rs`), and
//!
//! ψ̇_j = v_λ(j) × S_j,   ψ̈_j = a_λ(j) × S_j + v_λ(j) × ψ̇_j,
//!
//! moving joint j by δ turns the subtree from j about S_j (each of its quantities changes by
//! S_j× or S_j×*) except for what the subtree inherits from λ(j): ∂v_k/∂q_j = S_j × v_k + ψ̇_j and
//! ∂a_k/∂q_j = S_j × a_k + ψ̈_j + ψ̇_j × v_k for k ⪰ j, so ∂f_k/∂q_j = S_j ×* f_k + I_k ψ̈_j +
//! 2B(I_k, v_k)ψ̇_j. Summed over the subtree, with S_iᵀ(S_j ×* F) + (S_j × S_i)ᵀF = 0:
//!
//! ∂τ_i/∂q_j = (I^C_i S_i)ᵀ ψ̈_j + (2B^C_iᵀ S_i)ᵀ ψ̇_j                 for j ⪯ i,
//! ∂τ_i/∂q_j = S_iᵀ (S_j ×* F_j + I^C_j ψ̈_j + İ^C_j ψ̇_j + ψ̇_j ×* h_j)   for i ≺ j,
//!
//! (2B^C_j ψ = İ^C_j ψ + ψ ×* h_j, İ^C_j the world-frame rate). I^C_i S_i = X_i and B^C_iᵀ S_i = f3_i are the Coriolis
//! recursion's wrenches, carried to the ancestors' frames as there; the second line's wrench is
//! carried with them. Friction and rotor inertia do not depend on q.

use super::coriolis::{axis, Setup};
use super::newton_euler::State;
use crate::model::instance::Instance;
use crate::scalar::Scalar;
use crate::spatial::motion::{add6, force_cross, motion_cross, motion_to_child};
use crate::spatial::{dot, zero3, LinkInertia, Spatial};

fn scale6<S: Scalar>(k: &S, w: &Spatial<S>) -> Spatial<S> {
    let s = |v: &[S; 3]| v.clone().map(|e| k.clone() * e);
    (s(&w.0), s(&w.1))
}

/// The sum of motions or of forces.
fn sum6<S: Scalar>(terms: impl IntoIterator<Item = Spatial<S>>) -> Spatial<S> {
    let zero = || (zero3(), zero3());
    terms
        .into_iter()
        .reduce(|a, b| add6(&a, &b))
        .unwrap_or_else(zero)
}

/// mᵀ f of a motion and a force.
fn dot6<S: Scalar>(m: &Spatial<S>, f: &Spatial<S>) -> S {
    let terms = [dot(&m.0, &f.0), dot(&m.1, &f.1)];
    S::sum(terms.into_iter().filter(|e| !e.is_exact_zero()).collect())
}

/// ∂τ/∂q (coordinates × coordinates, rigid-body and gravity terms; friction and rotors add
/// nothing), `bind` naming the carried quantities as in
/// [`super::coriolis::coriolis_matrix_with`]; `None` for a floating base. The links' inertias
/// (in link frames) are `bodies`: the chain's own, or Khalil's customised bodies on the base
/// parameters (`base_newton_euler.rs`), whose τ is the same up to the drives, constant in q.
#[allow(clippy::needless_range_loop)] // dq[i][k] and dq[k][i]
pub fn tau_position_derivatives_with<S: Scalar>(
    chain: &Instance<S>,
    bodies: &[LinkInertia<S>],
    x: &State<S>,
    bind: &dyn Fn(&S) -> S,
) -> Option<Vec<Vec<S>>> {
    if chain.base.is_some() {
        return None;
    }
    let n = chain.joints.len();
    let setup = Setup::on_bodies(chain, bodies, x, bind);
    let bind6 = |w: Spatial<S>| (w.0.map(|e| bind(&e)), w.1.map(|e| bind(&e)));
    let (two, four) = (S::from_i64(2), S::from_i64(4));
    // Forward: a_λ(i) in frame i, a_i and ψ̈_i; the Setup's velocities are halved.
    let gravity: Spatial<S> = (zero3(), chain.gravity.clone().map(|g| -g));
    let mut acc: Vec<Spatial<S>> = Vec::with_capacity(n);
    let mut psi_dd: Vec<Spatial<S>> = Vec::with_capacity(n);
    for (i, j) in chain.joints.iter().enumerate() {
        let from = j.parent.map_or(&gravity, |p| &acc[p]);
        let moved = bind6(motion_to_child(&setup.fixed[i], from));
        let ap = bind6(motion_to_child(&setup.motions[i], &moved));
        let s = axis(j.kind);
        let sd = &setup.sdot2[i];
        let inherited = scale6(&two, &motion_cross(&setup.parent_vel[i], sd));
        psi_dd.push(bind6(add6(&motion_cross(&ap, &s), &inherited)));
        let own = add6(&scale6(&x.qdd[i], &s), &scale6(&x.qd[i], sd));
        acc.push(bind6(add6(&ap, &own)));
    }
    // Backward: F_i, then the wrench of the second line, G_i.
    let mut force: Vec<Spatial<S>> = (0..n)
        .map(|i| {
            let (l, v) = (&setup.links[i], &setup.vel[i]);
            add6(
                &l.apply(&acc[i]),
                &scale6(&four, &force_cross(v, &l.apply(v))),
            )
        })
        .collect();
    for i in (0..n).rev() {
        force[i] = bind6(force[i].clone());
        if let Some(p) = chain.parent(i) {
            let up = setup.carry(i, &force[i], bind);
            force[p] = add6(&force[p], &up);
        }
    }
    let carried: Vec<Spatial<S>> = (0..n)
        .map(|j| {
            // İ^C_j ψ̇_j/2 = (v_j/2) ×* I^C_j ψ̇_j − I^C_j ((v_j/2) × ψ̇_j) + D_j ψ̇_j, the Setup's
            // rate D_j being the one seen from the moving frame j.
            let (sd, v, ic) = (&setup.sdot2[j], &setup.vel[j], &setup.composite[j]);
            let rate = sum6([
                force_cross(v, &ic.apply(sd)),
                scale6(&S::from_i64(-1), &ic.apply(&motion_cross(v, sd))),
                setup.derivative[j].apply(sd),
                force_cross(sd, &setup.momentum[j]),
            ]);
            bind6(sum6([
                force_cross(&axis(chain.joints[j].kind), &force[j]),
                setup.composite[j].apply(&psi_dd[j]),
                scale6(&two, &rate),
            ]))
        })
        .collect();
    // (I^C_i S_i)ᵀ ψ̈_k + 2 f3_iᵀ ψ̇_k, with X_i and f3_i in frame k.
    let own = |k: usize, x2: &Spatial<S>, f3: &Spatial<S>| {
        let terms = [
            dot6(&psi_dd[k], x2),
            two.clone() * dot6(&setup.sdot2[k], f3),
        ];
        S::sum(terms.into_iter().filter(|e| !e.is_exact_zero()).collect())
    };
    let mut dq = vec![vec![S::zero(); n]; n];
    for i in 0..n {
        let [_, mut f3, mut x2] = setup.wrenches[i].clone();
        let mut g = carried[i].clone();
        dq[i][i] = own(i, &x2, &f3);
        let mut child = i;
        while let Some(k) = chain.parent(child) {
            f3 = setup.carry(child, &f3, bind);
            x2 = setup.carry(child, &x2, bind);
            g = setup.carry(child, &g, bind);
            dq[i][k] = own(k, &x2, &f3);
            dq[k][i] = setup.along(k, &g);
            child = k;
        }
    }
    Some(chain.gather_matrix(dq, 0))
}

/// [`tau_position_derivatives_with`] without names.
pub fn tau_position_derivatives<S: Scalar>(
    chain: &Instance<S>,
    x: &State<S>,
) -> Option<Vec<Vec<S>>> {
    tau_position_derivatives_with(chain, &chain.link_inertias(), x, &|e: &S| e.clone())
}
