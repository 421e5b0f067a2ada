//! Standard and modified Denavit–Hartenberg tables, turned into the joint chain.
//!
//! Standard (Siciliano, Spong): A_i = Rot_z(θ_i)·Trans_z(d_i)·Trans_x(a_i)·Rot_x(α_i), joint i
//! about/along z_{i-1}. Modified (Craig, Khalil): A_i = Rot_x(α_{i-1})·Trans_x(a_{i-1})·Rot_z(θ_i)·
//! Trans_z(d_i), joint i about/along z_i; a row holds the a and α that precede it.
//! θ_i = q_i + offset for a revolute joint, d_i = q_i + offset for a prismatic one.

use super::{Frame, Friction, Inertial, Joint, JointType, Robot, Rotor};
use crate::expr::{Expr, Symbol};
use crate::spatial::{Transform, V3};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convention {
    Dh,
    Mdh,
    /// Not a table: joints given by their origin and axis (a URDF file).
    Urdf,
}

/// One row of a DH table. For a revolute joint `theta` is ignored (θ = q + offset); for a
/// prismatic joint `d` is ignored (d = q + offset).
#[derive(Clone, Debug)]
pub struct DhRow {
    pub kind: JointType,
    pub name: Option<String>,
    pub theta: Expr,
    pub d: Expr,
    pub a: Expr,
    pub alpha: Expr,
    pub offset: Expr,
    pub link: Inertial,
    pub friction: Option<Friction>,
    pub rotor: Option<Rotor>,
}

fn rot_z(angle: Expr) -> Transform<Expr> {
    Transform::rot_z(angle.cos(), angle.sin())
}

fn rot_x(angle: Expr) -> Transform<Expr> {
    Transform::rot_x(angle.cos(), angle.sin())
}

fn trans_z(d: Expr) -> Transform<Expr> {
    Transform::trans(Expr::zero(), Expr::zero(), d)
}

fn trans_x(a: Expr) -> Transform<Expr> {
    Transform::trans(a, Expr::zero(), Expr::zero())
}

impl Robot {
    /// Builds the serial chain from a DH table (each joint's parent is the joint before it).
    pub fn from_dh(
        name: &str,
        convention: Convention,
        gravity: V3<Expr>,
        rows: Vec<DhRow>,
    ) -> Robot {
        let joints = rows
            .into_iter()
            .enumerate()
            .map(|(i, row)| {
                // The fixed part before the joint motion (its offset is the joint's own, `Joint::offset`).
                let offset = match row.kind {
                    JointType::Revolute => Transform::identity(),
                    JointType::Prismatic => rot_z(row.theta),
                };
                let (before, after) = match convention {
                    Convention::Dh => {
                        let tail = match row.kind {
                            JointType::Revolute => trans_z(row.d).then(&trans_x(row.a)),
                            JointType::Prismatic => trans_x(row.a),
                        };
                        (offset, tail.then(&rot_x(row.alpha)))
                    }
                    Convention::Mdh | Convention::Urdf => {
                        let head = rot_x(row.alpha).then(&trans_x(row.a));
                        let tail = match row.kind {
                            JointType::Revolute => trans_z(row.d),
                            JointType::Prismatic => Transform::identity(),
                        };
                        (head.then(&offset), tail)
                    }
                };
                let [q, qd, qdd] = joint_variable_names(i + 1, row.name.as_deref());
                Joint {
                    kind: row.kind,
                    name: q.clone(),
                    parent: i.checked_sub(1),
                    before,
                    after,
                    offset: row.offset,
                    link: row.link,
                    friction: row.friction,
                    rotor: row.rotor,
                    q: Symbol::new(&q),
                    qd: Symbol::new(&qd),
                    qdd: Symbol::new(&qdd),
                    mimic: None,
                }
            })
            .collect::<Vec<Joint>>();
        let frames = (0..joints.len())
            .map(|i| Frame {
                name: format!("link{}", i + 1),
                body: Some(i),
                pose: Transform::identity(),
            })
            .collect();
        Robot {
            name: name.to_string(),
            gravity,
            joints,
            convention,
            frames,
            floating: None,
        }
    }
}

/// The variables of joint `index` (1-based): `name`, `name_d`, `name_dd` when the joint is named,
/// else `q{index}`, `qd{index}`, `qdd{index}`.
pub fn joint_variable_names(index: usize, name: Option<&str>) -> [String; 3] {
    match name {
        Some(n) => [n.to_string(), format!("{n}_d"), format!("{n}_dd")],
        None => [
            format!("q{index}"),
            format!("qd{index}"),
            format!("qdd{index}"),
        ],
    }
}
