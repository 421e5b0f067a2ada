//! The Lagrange formulation by the Jacobian method (Siciliano et al. §7.2, the seed's method):
//!
//! B(q) = Σ_i m_i J_P^(l_i)ᵀ J_P^(l_i) + J_O^(l_i)ᵀ R_i I_i R_iᵀ J_O^(l_i)  (+ gear²·I_m on b_ii)
//! c_ij = Σ_k ½(∂b_ij/∂q_k + ∂b_ik/∂q_j − ∂b_jk/∂q_i) q̇_k
//! g_i  = −Σ_j m_j g₀ᵀ J_P,i^(l_j)

use crate::expr::{Derivative, Expr, Rational, Symbol};
use crate::kinematics::{link_jacobians, Frames};
use crate::model::instance::Instance;
use crate::scalar::Scalar;
use crate::spatial::{dot, mat_t_vec, mat_vec, mul, V3};

/// B(q), n × n, symmetric (the upper triangle is computed and mirrored).
pub fn mass_matrix<S: Scalar>(chain: &Instance<S>, frames: &Frames<S>) -> Vec<Vec<S>> {
    let n = chain.joints.len();
    let jac = link_jacobians(chain, frames);
    let mut terms: Vec<Vec<Vec<S>>> = vec![vec![Vec::new(); n]; n];
    for (i, (jp, jo)) in jac.iter().enumerate() {
        let link = &chain.joints[i];
        let r = &frames.link[i].rot;
        // Angular velocity columns in the link frame, where the inertia tensor is given.
        let wl: Vec<V3<S>> = jo.iter().map(|w| mat_t_vec(r, w)).collect();
        let iw: Vec<V3<S>> = wl.iter().map(|w| mat_vec(&link.inertia, w)).collect();
        for a in 0..=i {
            for b in a..=i {
                let lin = dot(&jp[a], &jp[b]);
                terms[a][b].push(mul(&link.mass, &lin));
                terms[a][b].push(dot(&wl[a], &iw[b]));
            }
        }
    }
    let mut m = vec![vec![S::zero(); n]; n];
    for a in 0..n {
        for b in a..n {
            let mut t = std::mem::take(&mut terms[a][b]);
            if a == b {
                t.push(chain.joints[a].rotor.clone());
            }
            t.retain(|x| !x.is_exact_zero());
            m[a][b] = S::sum(t);
            m[b][a] = m[a][b].clone();
        }
    }
    chain.gather_matrix(m, 0)
}

/// g(q), the gravity torques on the left-hand side of the model.
pub fn gravity<S: Scalar>(chain: &Instance<S>, frames: &Frames<S>) -> Vec<S> {
    let n = chain.joints.len();
    let jac = link_jacobians(chain, frames);
    let g = (0..n)
        .map(|r| {
            let t: Vec<S> = jac
                .iter()
                .enumerate()
                .map(|(j, (jp, _))| mul(&chain.joints[j].mass, &dot(&chain.gravity, &jp[r])))
                .filter(|x| !x.is_exact_zero())
                .collect();
            -S::sum(t)
        })
        .collect();
    chain.gather(g, 0)
}

/// C(q, q̇) from the Christoffel symbols of B: c_ij = Σ_k ½(∂b_ij/∂q_k + ∂b_ik/∂q_j − ∂b_jk/∂q_i) q̇_k.
pub fn coriolis_matrix(b: &[Vec<Expr>], q: &[Symbol], qd: &[Symbol]) -> Vec<Vec<Expr>> {
    // d[k][i][j] = ∂b_ij/∂q_k
    let d: Vec<Vec<Vec<Expr>>> = q
        .iter()
        .map(|qk| {
            let mut dk = Derivative::new(*qk);
            b.iter()
                .map(|row| row.iter().map(|e| dk.of(*e)).collect())
                .collect()
        })
        .collect();
    let qd: Vec<Expr> = qd.iter().map(|s| Expr::symbol(*s)).collect();
    coriolis_from_derivatives(&d, &qd)
}

/// The Christoffel C with q̇ folded in before the sums, so that the n³ products are shared:
/// C = ½(Ḃ + P − Pᵀ) with Ḃ_ij = Σ_k ∂b_ij/∂q_k q̇_k and P_ij = Σ_k ∂b_ik/∂q_j q̇_k = ∂(B q̇)_i/∂q_j.
/// `d[k]` is ∂B/∂q_k.
pub fn coriolis_from_derivatives(d: &[Vec<Vec<Expr>>], qd: &[Expr]) -> Vec<Vec<Expr>> {
    let n = qd.len();
    let dot = |f: &dyn Fn(usize) -> Expr| Expr::add_all((0..n).map(|k| f(k) * qd[k]));
    let mut bdot = vec![vec![Expr::zero(); n]; n];
    for i in 0..n {
        for j in i..n {
            bdot[i][j] = dot(&|k| d[k][i][j]);
            bdot[j][i] = bdot[i][j];
        }
    }
    let p: Vec<Vec<Expr>> = (0..n)
        .map(|i| (0..n).map(|j| dot(&|k| d[j][i][k])).collect())
        .collect();
    let half = Rational::new(1, 2);
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    Expr::linear([
                        (bdot[i][j], half.clone()),
                        (p[i][j], half.clone()),
                        (p[j][i], half.neg()),
                    ])
                })
                .collect()
        })
        .collect()
}

/// Ḃ(q, q̇) = Σ_k ∂B/∂q_k q̇_k, for the skew-symmetry check of Ḃ − 2C.
pub fn mass_matrix_derivative(b: &[Vec<Expr>], q: &[Symbol], qd: &[Symbol]) -> Vec<Vec<Expr>> {
    let mut ders: Vec<Derivative> = q.iter().map(|s| Derivative::new(*s)).collect();
    b.iter()
        .map(|row| {
            row.iter()
                .map(|e| {
                    Expr::add_all(
                        ders.iter_mut()
                            .zip(qd)
                            .map(|(d, v)| d.of(*e) * Expr::symbol(*v))
                            .collect::<Vec<_>>(),
                    )
                })
                .collect()
        })
        .collect()
}
