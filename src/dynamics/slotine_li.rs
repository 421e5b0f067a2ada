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
use super::newton_euler::State;
use super::regressor::{standard_regressor, Kind};
use super::Options;
use crate::expr::{Derivative, Expr, Rational, Symbol};
use crate::model::Robot;
use crate::scalar::Trig;

/// Y_r, n × p, in the symbols of q, q̇ and the reference q̇_r, q̈_r (`Robot::qd_ref`, `qdd_ref`).
pub fn slotine_li_regressor(
    robot: &Robot,
    linear: &LinearModel,
    options: Options,
) -> Vec<Vec<Expr>> {
    let n = robot.dof();
    let chain = robot.chain();
    let sym = |v: Vec<Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
    let (q, qd) = (sym(robot.q()), sym(robot.qd()));
    let (qd_r, qdd_r) = (sym(robot.qd_ref()), sym(robot.qdd_ref()));
    let trig = Expr::cos_sin(&q);
    let zero = vec![Expr::zero(); n];
    let params = linear.base_column_parameters();
    let regressor_at = |qd: &[Expr], qdd: &[Expr]| {
        let x = State {
            q: &q,
            trig: &trig,
            qd,
            qdd,
        };
        standard_regressor(&chain, &params, &x, options.coriolis)
    };
    // B q̈_r + g, and the velocity terms C(q, q̇)q̇ with friction.
    let accelerated = regressor_at(&zero, &qdd_r);
    let moving = regressor_at(&qd, &zero);
    let mut derivatives: Vec<Derivative> = robot.qd().into_iter().map(Derivative::new).collect();
    let half = Rational::new(1, 2);
    let columns: Vec<Vec<Expr>> = params
        .iter()
        .enumerate()
        .map(|(b, p)| {
            (0..n)
                .map(|i| {
                    let y = moving[i][b];
                    if matches!(p.kind, Kind::Fv | Kind::Fc | Kind::Fo) {
                        return y;
                    }
                    let polar: Vec<Expr> = derivatives
                        .iter_mut()
                        .zip(&qd_r)
                        .map(|(d, r)| d.of(y) * *r)
                        .collect();
                    accelerated[i][b] + Expr::add_all(polar).scale(&half)
                })
                .collect()
        })
        .collect();
    linear.combine(&columns)
}
