//! The energies as regressors in the base parameters Π of τ = Y·Π: T(q, q̇) = y_T·Π and
//! U(q) = y_U·Π + U₀ (energy is linear in the standard parameters, Gautier and Khalil 1988).
//!
//! - Kinetic: B(q)a = (Y(q, 0, a) − Y(q, 0, 0))·Π (the velocity and friction terms vanish at
//!   rest, the gravity cancels), so T = ½ q̇ᵀB q̇ = ½ q̇ᵀ(Y(q, 0, q̇) − Y(q, 0, 0))·Π exactly, rotors
//!   included.
//! - Potential: U = −Σ_i g₀ᵀ(m_i p_i + R_i h_i) is linear in each link's mass m_i and first
//!   moment h_i (in its frame at p_i, R_i); its columns are combined as Y's. A standard parameter
//!   that τ does not see may still shift U by a constant (a link's height on a vertical first
//!   axis): U₀ depends on the parameters but not on q, and ∂(y_U·Π)/∂q = g(q) exactly.

use super::base::LinearModel;
use super::newton_euler::State;
use super::regressor::{standard_regressor, Kind};
use crate::expr::{Expr, Rational, Symbol};
use crate::kinematics::forward_kinematics;
use crate::model::Robot;
use crate::scalar::Trig;

/// y_T (p entries) in the symbols of q and q̇.
pub fn kinetic_energy_regressor(robot: &Robot, linear: &LinearModel) -> Vec<Expr> {
    let n = robot.dof();
    let chain = robot.chain();
    let sym = |v: Vec<Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
    let (q, qd) = (sym(robot.q()), sym(robot.qd()));
    let trig = Expr::cos_sin(&q);
    let zero = vec![Expr::zero(); n];
    let params = linear.base_column_parameters();
    // Y(q, 0, q̇) − Y(q, 0, 0): B q̇ without the gravity.
    let at_rest = |qdd: &[Expr]| {
        let x = State {
            q: &q,
            trig: &trig,
            qd: &zero,
            qdd,
        };
        standard_regressor(&chain, &params, &x, true)
    };
    let (y, y_g) = (at_rest(&qd), at_rest(&zero));
    let half = Rational::new(1, 2);
    let columns: Vec<Vec<Expr>> = params
        .iter()
        .enumerate()
        .map(|(b, p)| {
            if matches!(p.kind, Kind::Fv | Kind::Fc | Kind::Fo) {
                return vec![Expr::zero()];
            }
            let terms: Vec<Expr> = (0..n).map(|i| qd[i] * (y[i][b] - y_g[i][b])).collect();
            vec![Expr::add_all(terms).scale(&half)]
        })
        .collect();
    linear.combine(&columns).remove(0)
}

/// y_U (p entries) in the symbols of q.
pub fn potential_energy_regressor(robot: &Robot, linear: &LinearModel) -> Vec<Expr> {
    let chain = robot.chain();
    let q: Vec<Expr> = robot.q().into_iter().map(Expr::symbol).collect();
    let frames = forward_kinematics(&chain, &q);
    let g = &chain.gravity;
    let columns: Vec<Vec<Expr>> = linear
        .base_column_parameters()
        .iter()
        .map(|p| {
            let t = &frames.link[p.joint];
            // −g₀ᵀ times the link's origin (for m) or its frame's axis (for a first moment).
            let along = |v: [Expr; 3]| -> Expr {
                -Expr::add_all((0..3).map(|i| g[i] * v[i]).collect::<Vec<_>>())
            };
            let axis = |a: usize| [0, 1, 2].map(|i| t.rot[i][a]);
            vec![match p.kind {
                Kind::M => along(t.pos.clone()),
                Kind::MX => along(axis(0)),
                Kind::MY => along(axis(1)),
                Kind::MZ => along(axis(2)),
                _ => Expr::zero(),
            }]
        })
        .collect();
    linear.combine(&columns).remove(0)
}
