//! The model of a robot on a floating base (Pinocchio's free flyer, DESIGN.md "Floating base"):
//! B by the composite rigid body algorithm (nv × nv; with the base's velocity in its own frame it
//! depends on the joints only), g by Newton–Euler, and a Coriolis matrix with C v equal to
//! Newton–Euler's velocity terms and Ḃ − 2C skew-symmetric:
//!
//! C = C_J + C_B. C_J holds the Christoffel symbols of B over the joint coordinates (the base's
//! velocities are not rates of coordinates, and B does not change with the base's pose). C_B
//! holds the base's Euler terms. In base axes the robot's momentum p = B_b· v at the base origin
//! obeys ṗ + v_b ×* p = wrench (Boltzmann–Hamel), which C_B gives in a skew-symmetric form:
//!
//! C_B = ½(Eᵀ(v_b ×*)B_b· + B_b·ᵀ(v_b ×)E + Eᵀ(p ×̄*)E),  E = [1₆ 0],
//!
//! with C_B v = Eᵀ(v_b ×*)p, since (v_b ×)v_b = 0 and (p ×̄*)v_b = v_b ×* p. The first two terms
//! are X and −Xᵀ for X = Eᵀ(v_b ×*)B_b· (as (v×)ᵀ = −(v×*)) and (p ×̄*) is skew, so C_B is
//! skew-symmetric, and Ḃ − 2C = (Ḃ − 2C_J) − 2C_B is skew as for a fixed base.

use super::{
    crba::mass_matrix_crba,
    newton_euler::{inverse_dynamics, State, Terms},
};
use super::{Dynamics, Options};
use crate::expr::{Derivative, Expr, Rational, Symbol};
use crate::model::Robot;
use crate::scalar::Trig;

/// B, C, g and τ = B q̈ + C q̇ + g + friction of a floating-base robot.
pub fn derive(robot: &Robot, options: Options) -> Dynamics {
    let chain = robot.instance();
    let sym = |v: Vec<Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
    let (q, qd, qdd) = (sym(robot.q()), sym(robot.qd()), sym(robot.qdd()));
    let n = robot.dof();
    let o = robot.base_dof();
    let joints = chain.joint_positions(&sym(robot.joint_q()));
    let trig = Expr::cos_sin(&joints);
    let still = vec![Expr::zero(); robot.joints.len()];
    let b = mass_matrix_crba(
        &chain,
        &State {
            q: &joints,
            trig: &trig,
            qd: &still,
            qdd: &still,
            base: None,
        },
    );
    let zero = vec![Expr::zero(); n];
    let g = inverse_dynamics(&chain, &q, &zero, &zero, Terms::RIGID);
    let c = if options.coriolis {
        coriolis_matrix(&b, &robot.velocity_coordinates(), &qd)
    } else {
        vec![vec![Expr::zero(); n]; n]
    };
    let friction: Vec<Expr> = std::iter::repeat_n(Expr::zero(), o)
        .chain(chain.friction(&qd[o..]))
        .collect();
    Dynamics::assemble(b, c, g, friction, &qd, &qdd, options)
}

/// C = C_J + C_B (module docs): `coordinates[k]` is the coordinate velocity k is the rate of
/// (`None` for the base's six, which come first).
pub fn coriolis_matrix(
    b: &[Vec<Expr>],
    coordinates: &[Option<Symbol>],
    v: &[Expr],
) -> Vec<Vec<Expr>> {
    let n = v.len();
    let d: Vec<Vec<Vec<Expr>>> = coordinates
        .iter()
        .map(|c| match c {
            None => vec![vec![Expr::zero(); n]; n],
            Some(s) => {
                let mut dk = Derivative::new(*s);
                b.iter()
                    .map(|row| row.iter().map(|e| dk.of(*e)).collect())
                    .collect()
            }
        })
        .collect();
    let mut c = super::lagrange::coriolis_from_derivatives(&d, v);
    let base = coordinates.iter().take_while(|c| c.is_none()).count();
    if base == 6 {
        let cb = base_euler_terms(b, v);
        for (row, extra) in c.iter_mut().zip(cb) {
            for (e, x) in row.iter_mut().zip(extra) {
                *e += x;
            }
        }
    }
    c
}

/// The matrix [ω×, 0; v×, ω×] of m ×* (force cross product) for m = (v, ω), or with `motion`
/// [ω×, v×; 0, ω×] of m × (motion cross product), in (linear, angular) order.
fn cross_matrix(m: &[Expr], motion: bool) -> [[Expr; 6]; 6] {
    let skew = |a: &[Expr]| crate::spatial::skew(&[a[0], a[1], a[2]]);
    let (vx, wx) = (skew(&m[0..3]), skew(&m[3..6]));
    let mut out = [[Expr::zero(); 6]; 6];
    for i in 0..3 {
        for k in 0..3 {
            out[i][k] = wx[i][k];
            out[3 + i][3 + k] = wx[i][k];
            if motion {
                out[i][3 + k] = vx[i][k];
            } else {
                out[3 + i][k] = vx[i][k];
            }
        }
    }
    out
}

/// C_B of the module docs, n × n (non-zero in the base's rows and columns only).
pub fn base_euler_terms(b: &[Vec<Expr>], v: &[Expr]) -> Vec<Vec<Expr>> {
    let n = v.len();
    let half = Rational::new(1, 2);
    let force_cross = cross_matrix(&v[0..6], false);
    let motion_cross = cross_matrix(&v[0..6], true);
    let p: Vec<Expr> = (0..6)
        .map(|s| Expr::add_all((0..n).map(|j| b[s][j] * v[j]).collect::<Vec<_>>()))
        .collect();
    // (p ×̄*) m = m ×* p = (θ × p_f, u × p_f + θ × p_n) for m = (u, θ): [0, −[p_f]×; −[p_f]×, −[p_n]×].
    let pf = crate::spatial::skew(&[p[0], p[1], p[2]]);
    let pn = crate::spatial::skew(&[p[3], p[4], p[5]]);
    let mut bar = [[Expr::zero(); 6]; 6];
    for i in 0..3 {
        for k in 0..3 {
            bar[i][3 + k] = -pf[i][k];
            bar[3 + i][k] = -pf[i][k];
            bar[3 + i][3 + k] = -pn[i][k];
        }
    }
    let mut c = vec![vec![Expr::zero(); n]; n];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            let mut terms = Vec::new();
            if i < 6 {
                terms.extend((0..6).map(|s| force_cross[i][s] * b[s][j]));
            }
            if j < 6 {
                terms.extend((0..6).map(|s| b[s][i] * motion_cross[s][j]));
            }
            if i < 6 && j < 6 {
                terms.push(bar[i][j]);
            }
            *e = Expr::add_all(terms).scale(&half);
        }
    }
    c
}

/// The map from the tangent space to the coordinates, nq × nv: ∂q/∂δ at δ = 0 for q ⊕ δ
/// (Pinocchio's `integrate`: the base pose times exp(δ), δ's translation and rotation in base
/// axes), so that a derivative in the tangent space is ∂f/∂q · this. The base position moves by
/// R·δ_v, the quaternion by ½ q ⊗ (δ_ω, 0), the joints one to one. For a fixed base, the identity.
pub fn tangent_map(robot: &Robot) -> Vec<Vec<Expr>> {
    let (nq, nv, o) = (robot.nq(), robot.dof(), robot.base_dof());
    let mut t = vec![vec![Expr::zero(); nv]; nq];
    let joints = robot.joint_dof();
    for j in 0..joints {
        t[nq - joints + j][nv - joints + j] = Expr::one();
    }
    if o == 6 {
        let q: Vec<Expr> = robot.q().into_iter().map(Expr::symbol).collect();
        let r = crate::spatial::quaternion_rotation(&q[3], &q[4], &q[5], &q[6]);
        let half = Rational::new(1, 2);
        let (u, w) = ([q[3], q[4], q[5]], q[6]);
        let ux = crate::spatial::skew(&u);
        for i in 0..3 {
            for k in 0..3 {
                t[i][k] = r[i][k];
                // d(u)/dδ_ω = ½(w·1 + [u]×), d(w)/dδ_ω = −½ uᵀ.
                let diagonal = if i == k { w } else { Expr::zero() };
                t[3 + i][3 + k] = (diagonal + ux[i][k]).scale(&half);
            }
            t[6][3 + i] = (-u[i]).scale(&half);
        }
    }
    t
}

/// ∂f/∂q in the tangent space, one row per entry of f and nv columns: ∂f/∂q · `tangent_map`
/// (for a fixed base, the plain Jacobian).
pub fn tangent_jacobian(robot: &Robot, f: &[Expr]) -> Vec<Vec<Expr>> {
    let dq = crate::expr::jacobian(f, &robot.q());
    if robot.floating.is_none() {
        return dq;
    }
    let t = tangent_map(robot);
    dq.iter()
        .map(|row| {
            (0..robot.dof())
                .map(|k| {
                    let terms: Vec<Expr> = row
                        .iter()
                        .zip(&t)
                        .filter(|(d, m)| !d.is_zero() && !m[k].is_zero())
                        .map(|(d, m)| *d * m[k])
                        .collect();
                    Expr::add_all(terms)
                })
                .collect()
        })
        .collect()
}
