//! Physical consistency of a robot's numeric inertial data, as warnings: the model is still
//! derived, but a real body cannot have these values (placeholders in a URDF, a typo in a file).
//! Errors (a negative mass, an inertia that is not positive semidefinite) are the readers'.
//!
//! - the principal moments of an inertia about the centre of mass break the triangle inequality
//!   (I₁ + I₂ < I₃: no distribution of mass has it);
//! - a joint moves nothing (no mass, inertia or rotor beyond it): B is singular;
//! - a centre of mass far outside the robot (further from its link's origin than the robot's
//!   whole size, and than a metre).

use super::Robot;
use crate::expr::constant_value;
use nalgebra::{Matrix3, SymmetricEigen};
use std::fmt;

/// A warning about one joint's link (0-based `joint`; the message names it 1-based).
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    pub joint: usize,
    /// The joint's variable (its `name` in the file, or q1, q2, ...).
    pub name: String,
    pub kind: WarningKind,
}

#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum WarningKind {
    /// The principal moments (ascending) break I₁ + I₂ ≥ I₃.
    TriangleInequality { principal: [f64; 3] },
    /// Nothing moves with this joint: no mass, inertia or rotor on it or beyond it.
    MovesNothing,
    /// The centre of mass is `distance` from the link frame's origin; the robot's size is `size`.
    CentreOfMassFarAway { distance: f64, size: f64 },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "joint[{}] ({})", self.joint + 1, self.name)?;
        let r = |x: &f64| (x * 1e12).round() / 1e12;
        match &self.kind {
            WarningKind::TriangleInequality { principal } => {
                let [a, b, c] = principal.map(|x| r(&x));
                write!(
                f,
                ": the inertia's principal moments {a}, {b}, {c} break the triangle inequality \
                 ({a} + {b} < {c}): no real body has them"
                )
            }
            WarningKind::MovesNothing => {
                f.write_str(": no mass, inertia or rotor moves with this joint: B is singular")
            }
            WarningKind::CentreOfMassFarAway { distance, size } => write!(
                f,
                ": the centre of mass is {} from the link's origin, outside the robot \
                 (its size is {})",
                r(distance),
                r(size)
            ),
        }
    }
}

/// Relative tolerance of the triangle inequality.
const TOLERANCE: f64 = 1e-9;

/// The warnings about `robot`'s numeric inertial data, in joint order.
pub fn physical_warnings(robot: &Robot) -> Vec<Warning> {
    let size = robot_size(robot);
    let mut out = Vec::new();
    let warn = |joint: usize, kind: WarningKind| Warning {
        joint,
        name: robot.joints[joint].q.name().to_string(),
        kind,
    };
    for (i, j) in robot.joints.iter().enumerate() {
        if let Some(principal) = principal_moments(&j.link.inertia) {
            let [a, b, c] = principal;
            if a + b < c - TOLERANCE * c.abs().max(f64::MIN_POSITIVE) {
                out.push(warn(i, WarningKind::TriangleInequality { principal }));
            }
        }
        if !moves_something(robot, i) {
            out.push(warn(i, WarningKind::MovesNothing));
        }
        let com: Option<Vec<f64>> = j.link.com.iter().map(|e| constant_value(*e)).collect();
        if let (Some(c), Some(size)) = (com, size) {
            let distance = c.iter().map(|x| x * x).sum::<f64>().sqrt();
            if distance > size.max(1.0) {
                out.push(warn(i, WarningKind::CentreOfMassFarAway { distance, size }));
            }
        }
    }
    out
}

/// The principal moments, ascending, of a numeric inertia tensor.
fn principal_moments(m: &[[crate::expr::Expr; 3]; 3]) -> Option<[f64; 3]> {
    let mut v = [[0.0; 3]; 3];
    for (i, row) in m.iter().enumerate() {
        for (k, e) in row.iter().enumerate() {
            v[i][k] = constant_value(*e)?;
        }
    }
    let eigen = SymmetricEigen::new(Matrix3::from_fn(|i, k| v[i][k]));
    let mut p = [
        eigen.eigenvalues[0],
        eigen.eigenvalues[1],
        eigen.eigenvalues[2],
    ];
    p.sort_by(f64::total_cmp);
    Some(p)
}

/// Whether joint `i` or a joint beyond it carries a mass, an inertia or a rotor that is not
/// exactly zero (a symbol counts as something).
fn moves_something(robot: &Robot, i: usize) -> bool {
    let zero = |e: &crate::expr::Expr| e.is_zero();
    robot.joints.iter().enumerate().any(|(k, j)| {
        robot.is_on_path(i, k)
            && (!zero(&j.link.mass)
                || !j.link.inertia.iter().flatten().all(zero)
                || j.rotor
                    .as_ref()
                    .is_some_and(|r| !zero(&r.inertia) && !zero(&r.gear)))
    })
}

/// The sum of the lengths of the robot's fixed translations: a bound on its size (`None` when
/// one is symbolic).
fn robot_size(robot: &Robot) -> Option<f64> {
    let mut total = 0.0;
    for j in &robot.joints {
        for t in [&j.before, &j.after] {
            let p: Option<Vec<f64>> = t.pos.iter().map(|e| constant_value(*e)).collect();
            total += p?.iter().map(|x| x * x).sum::<f64>().sqrt();
        }
        // A prismatic joint's offset is a length (a revolute one's an angle).
        if j.kind == crate::model::JointType::Prismatic {
            total += constant_value(j.offset)?.abs();
        }
    }
    Some(total)
}
