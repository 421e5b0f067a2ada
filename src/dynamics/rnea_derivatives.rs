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

use super::carried_lanes::{carry_in_lanes, Carry, Reading};
use super::coriolis::{axis, Setup};
use super::lanes::LaneForm;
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

/// What the pairs of ∂τ/∂q start from: the Coriolis recursion's setup (X_i, f3_i), ψ̈_k and the
/// wrench G_j of the second line, each in its joint's frame.
struct Parts<S> {
    setup: Setup<S>,
    psi_dd: Vec<Spatial<S>>,
    carried: Vec<Spatial<S>>,
}

impl<S: Scalar> Parts<S> {
    fn new(
        chain: &Instance<S>,
        bodies: &[LinkInertia<S>],
        x: &State<S>,
        bind: &dyn Fn(&S) -> S,
    ) -> Parts<S> {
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
        Parts {
            setup,
            psi_dd,
            carried,
        }
    }

    /// (I^C_i S_i)ᵀ ψ̈_k + 2 f3_iᵀ ψ̇_k, with X_i and f3_i in frame k.
    fn own(&self, k: usize, x2: &Spatial<S>, f3: &Spatial<S>) -> S {
        let terms = [
            dot6(&self.psi_dd[k], x2),
            S::from_i64(2) * dot6(&self.setup.sdot2[k], f3),
        ];
        S::sum(terms.into_iter().filter(|e| !e.is_exact_zero()).collect())
    }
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
    let parts = Parts::new(chain, bodies, x, bind);
    let setup = &parts.setup;
    let mut dq = vec![vec![S::zero(); n]; n];
    for i in 0..n {
        let [_, mut f3, mut x2] = setup.wrenches[i].clone();
        let mut g = parts.carried[i].clone();
        dq[i][i] = parts.own(i, &x2, &f3);
        let mut child = i;
        while let Some(k) = chain.parent(child) {
            f3 = setup.carry(child, &f3, bind);
            x2 = setup.carry(child, &x2, bind);
            g = setup.carry(child, &g, bind);
            dq[i][k] = parts.own(k, &x2, &f3);
            dq[k][i] = setup.along(k, &g);
            child = k;
        }
    }
    Some(chain.gather_matrix(dq, 0))
}

/// ∂τ/∂q and C(q, q̇) of a fixed-base tree without mimic joints, with their pairs in vector
/// lanes: each joint i with a parent has its f1_i, f3_i, X_i and G_i in one vector, carried from
/// frame i to the root (`carried_lanes.rs`) and read in each ancestor k's frame into c_ki, c_ik,
/// ∂τ_i/∂q_k and ∂τ_k/∂q_i (entries between branches stay zero). Returns [∂τ/∂q | 2C] (n × 2n,
/// the rigid body's: ∂τ/∂q̇ = 2C + F_v) as its scalar part (the diagonals) and the program of its
/// other entries; `None` for a floating base, mimic joints, or no joint with a parent.
pub fn tau_derivatives_in_lanes<S: Scalar>(
    chain: &Instance<S>,
    bodies: &[LinkInertia<S>],
    x: &State<S>,
    bind: &dyn Fn(&S) -> S,
) -> Option<LaneForm<S>> {
    if chain.base.is_some() || chain.has_mimic() {
        return None;
    }
    let n = chain.joints.len();
    let parts = Parts::new(chain, bodies, x, bind);
    let setup = &parts.setup;
    // The diagonals: ∂τ_i/∂q_i and 2c_ii.
    let mut scalar = vec![vec![S::zero(); 2 * n]; n];
    for (i, row) in scalar.iter_mut().enumerate() {
        let [f1, f3, x2] = &setup.wrenches[i];
        row[i] = parts.own(i, x2, f3);
        row[n + i] = S::from_i64(2) * setup.along(i, f1);
    }
    // One vector a joint that has a parent: four wrenches of one joint share its path.
    let items: Vec<(usize, Spatial<S>)> = (0..n)
        .rev()
        .filter(|&i| chain.parent(i).is_some())
        .flat_map(|i| {
            let [f1, f3, x2] = setup.wrenches[i].clone();
            [f1, f3, x2, parts.carried[i].clone()].map(|w| (i, w))
        })
        .collect();
    // In frame k: ∂τ_k/∂q_i = S_kᵀ G_i, 2c_ki = 2 S_kᵀ f1_i, 2c_ik = 2 S_kᵀ f3_i + 2Ṡ_kᵀ X_i,
    // ∂τ_i/∂q_k = ψ̈_kᵀ X_i + 2Ṡ_kᵀ f3_i (Ṡ_k: the setup's `sdot2`).
    const ALONG: usize = 0;
    const TWICE_ALONG: usize = 1;
    const TWICE_SDOT: usize = 2;
    const PSI_DD: usize = 3;
    let place = |m: usize, k: usize| {
        let i = items[m].0;
        match m % 4 {
            0 => vec![(TWICE_ALONG, k, n + i)],
            1 => vec![(TWICE_ALONG, i, n + k), (TWICE_SDOT, i, k)],
            2 => vec![(TWICE_SDOT, i, n + k), (PSI_DD, i, k)],
            _ => vec![(ALONG, k, i)],
        }
    };
    let two = S::from_i64(2);
    let carry = Carry {
        parents: chain.joints.iter().map(|j| j.parent).collect(),
        readings: vec![
            (0..n).map(|_| Reading::Along(1)).collect(),
            (0..n).map(|_| Reading::Along(2)).collect(),
            setup
                .sdot2
                .iter()
                .map(|c| Reading::Dot(scale6(&two, c)))
                .collect(),
            parts
                .psi_dd
                .iter()
                .map(|c| Reading::Dot(c.clone()))
                .collect(),
        ],
        items: items.clone(),
        place: &place,
    };
    // Four wrenches a joint: every one in a full vector, none left over to add to `scalar`.
    let program = carry_in_lanes(setup, &carry, &mut scalar, bind)?;
    Some((scalar, program))
}

/// [`tau_position_derivatives_with`] without names.
pub fn tau_position_derivatives<S: Scalar>(
    chain: &Instance<S>,
    x: &State<S>,
) -> Option<Vec<Vec<S>>> {
    tau_position_derivatives_with(chain, &chain.link_inertias(), x, &|e: &S| e.clone())
}
