//! The Slotine–Li regressor Y_r(q, q̇, q̇_r, q̈_r), with Y_r·Π = B(q)q̈_r + C(q, q̇)q̇_r + g(q) +
//! friction(q̇) in the base parameters Π of τ = Y·Π, C of the Christoffel symbols.
//!
//! With C of the Christoffel symbols, C(q, a)b is a symmetric bilinear form in (a, b) whose
//! quadratic form is C(q, q̇)q̇, so it is that form's polarisation: C(q, q̇)q̇_r = ½ Σ_k q̇_r,k
//! ∂(C(q, q̇)q̇)/∂q̇_k (Euler's theorem for a quadratic form). Column by standard parameter φ:
//! y_r(φ) = y(φ; q, 0, q̈_r) + ½ Σ_k q̇_r,k ∂y(φ; q, q̇, 0)/∂q̇_k, the friction columns taken at q̇ as
//! they are; then the columns are combined as Y's (`LinearModel::combine`), so that Y_r has the
//! same Π, and Y_r(q, q̇, q̇, q̈) = Y(q, q̇, q̈).
//!
//! On a floating base (v = [v_b, q̇_J], the base's velocity in its own frame), C = C_J + C_B
//! (`floating.rs`) is not symmetric in its two velocities, and the polarisation misses half of
//! the base's Euler terms: with h(v) = C(q, v)v and p = B_b· v the base rows' momentum,
//! C_J(v)v_r = ½ Dh(v)[v_r] − ½Eᵀ(v_r,b ×* p(v) + v_b ×* p(v_r)) and C_B(v)v_r adds
//! ½(Eᵀ(v_b ×*)p(v_r) + B_b·ᵀ(v_b × v_r,b) + Eᵀ(v_r,b ×* p(v))), so that
//! C(q, v)v_r = ½ Dh(v)[v_r] + ½ B(q)[v_b × v_r,b; 0]: the polarisation with the reference
//! acceleration's base part shifted by ½ v_b × v_r,b (zero at v_r = v).

use super::base::LinearModel;
use super::newton_euler::Split;
use super::regressor::{standard_regressor, Kind};
use super::Options;
use crate::expr::{Derivative, Expr, Rational, Substitution, Symbol};
use crate::model::Robot;
use crate::scalar::Trig;
use crate::spatial::motion::motion_cross;

/// Y_r, n × p, in the symbols of q, q̇ and the reference q̇_r, q̈_r (`Robot::qd_ref`, `qdd_ref`).
pub fn slotine_li_regressor(
    robot: &Robot,
    linear: &LinearModel,
    options: Options,
) -> Vec<Vec<Expr>> {
    let n = robot.dof();
    let chain = robot.instance();
    let sym = |v: Vec<Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
    let (q, qd) = (sym(robot.q()), sym(robot.qd()));
    let (qd_r, qdd_r) = (sym(robot.qd_ref()), sym(robot.qdd_ref()));
    let zero = vec![Expr::zero(); n];
    // One position per joint (a floating base's seven coordinates and the mimic joints mapped).
    let trig = Expr::cos_sin(&Split::new(&chain, &q, &zero, &zero).q);
    let params = linear.base_column_parameters();
    let regressor_at = |qd: &[Expr], qdd: &[Expr]| {
        let x = Split::new(&chain, &q, qd, qdd);
        standard_regressor(&chain, &params, &x.state(&trig), options.coriolis)
    };
    // B q̈_r + g; the velocity terms with friction; and along q̇ + ε q̇_r for the polarisation,
    // one directional derivative: Σ_k q̇_r,k ∂y/∂q̇_k = ∂y(q̇ + ε q̇_r)/∂ε at ε = 0.
    let accelerated = regressor_at(&zero, &base_shifted(robot, &qd, &qd_r, &qdd_r));
    let moving = regressor_at(&qd, &zero);
    let epsilon = Symbol::new("__slotine_li_epsilon");
    let e = Expr::symbol(epsilon);
    let along: Vec<Expr> = qd.iter().zip(&qd_r).map(|(v, r)| *v + e * *r).collect();
    let along = regressor_at(&along, &zero);
    let mut derivative = Derivative::new(epsilon);
    let mut at_zero = Substitution::new([(epsilon, Expr::zero())].into_iter().collect());
    let half = Rational::new(1, 2);
    let columns: Vec<Vec<Expr>> = params
        .iter()
        .enumerate()
        .map(|(b, p)| {
            (0..n)
                .map(|i| {
                    if matches!(p.kind, Kind::Fv | Kind::Fc | Kind::Fo) {
                        return moving[i][b];
                    }
                    let polar = at_zero.apply(derivative.of(along[i][b]));
                    accelerated[i][b] + polar.scale(&half)
                })
                .collect()
        })
        .collect();
    linear.combine(n, &columns)
}

/// q̈_r with a floating base's six entries plus ½ v_b × v_r,b (module docs), the motion cross
/// product in Pinocchio's (linear, angular) order: (u, ω) × (u_r, ω_r) = (ω × u_r + u × ω_r,
/// ω × ω_r). For a fixed base, q̈_r.
fn base_shifted(robot: &Robot, qd: &[Expr], qd_r: &[Expr], qdd_r: &[Expr]) -> Vec<Expr> {
    let mut out = qdd_r.to_vec();
    if robot.base_dof() == 6 {
        let v3 = |v: &[Expr], at: usize| [v[at], v[at + 1], v[at + 2]];
        // (angular, linear) pairs for the spatial layer's product.
        let base = motion_cross(&(v3(qd, 3), v3(qd, 0)), &(v3(qd_r, 3), v3(qd_r, 0)));
        let half = Rational::new(1, 2);
        for k in 0..3 {
            out[k] += base.1[k].scale(&half);
            out[3 + k] += base.0[k].scale(&half);
        }
    }
    out
}
