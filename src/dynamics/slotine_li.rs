//! The Slotine–Li regressor Y_r(q, q̇, q̇_r, q̈_r), with Y_r·Π = B(q)q̈_r + C(q, q̇)q̇_r + g(q) +
//! friction(q̇) in the base parameters Π of τ = Y·Π, C of the Christoffel symbols.
//!
//! With C of the Christoffel symbols, C(q, a)b is a symmetric bilinear form in (a, b) whose
//! quadratic form is C(q, q̇)q̇, so it is that form's polarisation: C(q, q̇)q̇_r = ½ Σ_k q̇_r,k
//! ∂(C(q, q̇)q̇)/∂q̇_k (Euler's theorem for a quadratic form). Column by standard parameter φ:
//! y_r(φ) = y(φ; q, 0, q̈_r) + ½ Σ_k q̇_r,k ∂y(φ; q, q̇, 0)/∂q̇_k, the friction columns taken at q̇ as
//! they are; then the columns are combined as Y's (`LinearModel::combine`), so that Y_r has the
//! same Π, and Y_r(q, q̇, q̇, q̈) = Y(q, q̇, q̈).

use super::base::LinearModel;
use super::newton_euler::Split;
use super::regressor::{standard_regressor, Kind};
use super::Options;
use crate::expr::{Derivative, Expr, Rational, Substitution, Symbol};
use crate::model::Robot;
use crate::scalar::Trig;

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
    let trig = Expr::cos_sin(&chain.joint_positions(&q));
    let zero = vec![Expr::zero(); n];
    let params = linear.base_column_parameters();
    let regressor_at = |qd: &[Expr], qdd: &[Expr]| {
        let x = Split::new(&chain, &q, qd, qdd);
        standard_regressor(&chain, &params, &x.state(&trig), options.coriolis)
    };
    // B q̈_r + g; the velocity terms with friction; and along q̇ + ε q̇_r for the polarisation,
    // one directional derivative: Σ_k q̇_r,k ∂y/∂q̇_k = ∂y(q̇ + ε q̇_r)/∂ε at ε = 0.
    let accelerated = regressor_at(&zero, &qdd_r);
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
    linear.combine(&columns)
}
