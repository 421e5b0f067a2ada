//! The customised Newton–Euler algorithm on base parameters (Khalil and Kleinfinger): the
//! recursive algorithm run with each link's standard parameters replaced by the base parameters
//! they carry, and zero for every regrouped one. Every product with an eliminated parameter then
//! vanishes on the expression graph, so τ = Y·Π costs fewer operations than Newton–Euler on the
//! full inertial data. This is the τ to use with identified base parameters.

use super::base::LinearModel;
use super::regressor::BASE_BODY;
use super::{tau_with, Options};
use crate::expr::Expr;
use crate::model::instance::Drive;
use crate::model::Robot;
use crate::spatial::LinkInertia;

/// The bodies of the customised algorithm: each link's (and a floating base's) standard
/// parameters replaced by the base parameters `pi` they carry, zero for the regrouped ones; and
/// the drives likewise.
pub fn base_parameter_bodies(
    robot: &Robot,
    linear: &LinearModel,
    pi: &[Expr],
) -> (Vec<LinkInertia<Expr>>, Vec<Drive<Expr>>, LinkInertia<Expr>) {
    let n = robot.joints.len();
    let mut links: Vec<LinkInertia<Expr>> = (0..n).map(|_| LinkInertia::zero()).collect();
    let mut drives: Vec<Drive<Expr>> = (0..n).map(|_| Drive::zero()).collect();
    // A floating base's body (its parameters have `joint` BASE_BODY; it has no drive).
    let (mut base, mut no_drive) = (LinkInertia::zero(), Drive::zero());
    for (param, terms) in &linear.base_columns {
        let v = Expr::add_all(terms.iter().map(|(k, c)| *c * pi[*k]).collect::<Vec<_>>());
        match param.joint {
            BASE_BODY => param.set_in(&mut base, &mut no_drive, v),
            j => param.set_in(&mut links[j], &mut drives[j], v),
        }
    }
    (links, drives, base)
}

/// τ as a function of the base parameters `pi` (one expression each, in Π's order).
pub fn tau_from_base_parameters(
    robot: &Robot,
    linear: &LinearModel,
    pi: &[Expr],
    options: Options,
) -> Vec<Expr> {
    let (links, drives, base) = base_parameter_bodies(robot, linear, pi);
    tau_with(robot, &links, &drives, Some(base), options)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::base::Parameterisation;
    use crate::dynamics::Dynamics;
    use crate::expr::{parse, Normalizer};
    use crate::model::parse_robot;

    /// Exactly Y·Π, in both parameterisations, with and without the Coriolis terms.
    #[test]
    fn equals_the_regressor_times_the_base_parameters() {
        let src = "name = \"rpr\"\nconvention = \"dh\"\ngravity = [0, 0, \"-g\"]\n\
            [[joint]]\ntype = \"revolute\"\nd = \"d1\"\nalpha = \"pi/2\"\nmass = \"m1\"\ncom = [0, \"c1\", 0]\ninertia = { xx = \"Ix1\", yy = \"Iy1\", zz = \"Iz1\" }\nfriction = { viscous = \"fv1\", coulomb = \"fc1\" }\n\
            [[joint]]\ntype = \"prismatic\"\ntheta = \"pi/2\"\nalpha = \"-pi/2\"\nmass = \"m2\"\ncom = [0, 0, \"c2\"]\ninertia = { xx = \"Ix2\", zz = \"Iz2\" }\nrotor = { inertia = \"Jm2\", gear = 3 }\n\
            [[joint]]\ntype = \"revolute\"\na = \"a3\"\nmass = \"m3\"\ncom = [\"c3\", 0, 0]\ninertia = { xx = \"Ix3\", yy = \"Iy3\", zz = \"Iz3\", xy = \"Ixy3\" }\n";
        let robot = parse_robot(src, "rpr.toml").unwrap();
        for parameterisation in [Parameterisation::File, Parameterisation::Standard] {
            for coriolis in [true, false] {
                let options = Options { coriolis };
                let lm = LinearModel::derive(&robot, options, parameterisation).unwrap();
                let pi: Vec<Expr> = (0..lm.parameters.len())
                    .map(|k| parse(&format!("P{k}")).unwrap())
                    .collect();
                let tau = tau_from_base_parameters(&robot, &lm, &pi, options);
                let mut nf = Normalizer::new();
                for (i, t) in tau.iter().enumerate() {
                    let y_pi = Expr::add_all(
                        lm.regressor[i]
                            .iter()
                            .zip(&pi)
                            .map(|(y, p)| *y * *p)
                            .collect::<Vec<_>>(),
                    );
                    assert!(
                        nf.poly(*t - y_pi).is_zero(),
                        "{parameterisation:?} {coriolis} τ{i}"
                    );
                }
                // And with Π's own values it is the model's τ.
                let tau = tau_from_base_parameters(&robot, &lm, &lm.parameters, options);
                let want = Dynamics::tau_newton_euler(&robot, options);
                if parameterisation == Parameterisation::File {
                    for (a, b) in tau.iter().zip(&want) {
                        assert!(nf.poly(*a - *b).is_zero());
                    }
                }
            }
        }
    }
}
