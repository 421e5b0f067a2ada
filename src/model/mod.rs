//! The robot: a kinematic tree of joints, each with its parent joint (a serial chain is the case
//! parent(i) = i − 1), a fixed transform from the parent's link frame, a motion about or along its
//! z axis, and a second fixed transform to the link frame, with the link's inertial data, friction
//! and rotor. Joints come in topological order: a parent before its children.
//!
//! DH and modified DH tables build this chain (`dh.rs`); the TOML file reader is `file.rs`. The
//! derivations see only the chain, so a URDF reader can be added without touching them.

mod consistency;
mod dh;
mod error;
pub(crate) mod file;
pub mod geometry;
pub mod urdf;

pub use consistency::{physical_warnings, Warning, WarningKind};
pub use dh::{joint_variable_names, Convention, DhRow};
pub use error::{Location, ModelError, ModelErrorKind};
pub use file::{
    float_rational, inertia_semidefinite, load_file, parse_robot, parse_source, RESERVED_NAMES,
};

use crate::expr::{Expr, Symbol};
use crate::spatial::{Transform, M3, V3};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointType {
    Revolute,
    Prismatic,
}

/// Link inertial data in the link frame: mass, centre of mass, inertia about the centre of mass.
#[derive(Clone, Debug)]
pub struct Inertial {
    pub mass: Expr,
    pub com: V3<Expr>,
    pub inertia: M3<Expr>,
}

/// Coulomb friction: Fc·sgn(q̇), or Fc+ while q̇ > 0 and Fc- while q̇ < 0.
#[derive(Clone, Debug)]
pub enum Coulomb {
    Symmetric(Expr),
    Asymmetric { positive: Expr, negative: Expr },
}

/// Joint-side friction: τ += Fv·q̇ + Coulomb.
#[derive(Clone, Debug)]
pub struct Friction {
    pub viscous: Expr,
    pub coulomb: Coulomb,
}

/// A rotor: adds gear²·inertia to b_ii (gyroscopic terms neglected).
#[derive(Clone, Debug)]
pub struct Rotor {
    pub inertia: Expr,
    pub gear: Expr,
}

#[derive(Clone, Debug)]
pub struct Joint {
    pub kind: JointType,
    /// The joint's name as written (a URDF joint's name; a TOML joint's `name`, else `q{i}`).
    pub name: String,
    /// The joint whose link this joint's `before` starts from (an earlier joint), or `None` for a
    /// joint on the base.
    pub parent: Option<usize>,
    /// Parent link frame → joint frame; the joint moves about or along the joint frame's z axis.
    pub before: Transform<Expr>,
    /// Joint frame after the motion → link frame, in which `link` is given.
    pub after: Transform<Expr>,
    pub link: Inertial,
    pub friction: Option<Friction>,
    pub rotor: Option<Rotor>,
    /// The joint variable q_i and its derivatives (named `name`, `name_d`, `name_dd` or q_i, qd_i, qdd_i).
    pub q: Symbol,
    pub qd: Symbol,
    pub qdd: Symbol,
}

#[derive(Clone, Debug)]
pub struct Robot {
    pub name: String,
    /// The gravity acceleration vector g₀ in the base frame.
    pub gravity: V3<Expr>,
    pub joints: Vec<Joint>,
    /// The table the chain was built from, kept for printing.
    pub convention: Convention,
    /// Named frames fixed to the bodies (a URDF's links, merged ones included), for poses.
    pub frames: Vec<Frame>,
}

/// A frame fixed to a body: its pose in the link frame of joint `body` (`None`: fixed to the base).
#[derive(Clone, Debug)]
pub struct Frame {
    pub name: String,
    pub body: Option<usize>,
    pub pose: Transform<Expr>,
}

impl Robot {
    pub fn dof(&self) -> usize {
        self.joints.len()
    }
    /// Whether joint `a` is joint `b` or on its path to the base.
    pub fn is_on_path(&self, a: usize, b: usize) -> bool {
        std::iter::successors(Some(b), |&k| self.joints[k].parent).any(|k| k == a)
    }
    /// Whether every joint's parent is the joint before it.
    pub fn is_serial(&self) -> bool {
        self.joints
            .iter()
            .enumerate()
            .all(|(i, j)| j.parent == i.checked_sub(1))
    }
    pub fn q(&self) -> Vec<Symbol> {
        self.joints.iter().map(|j| j.q).collect()
    }
    /// The joints' names, in the order of q.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }
    pub fn qd(&self) -> Vec<Symbol> {
        self.joints.iter().map(|j| j.qd).collect()
    }
    pub fn qdd(&self) -> Vec<Symbol> {
        self.joints.iter().map(|j| j.qdd).collect()
    }
    /// The reference velocities q̇_r of the Slotine–Li regressor, one per joint: `{qd}_r`.
    pub fn qd_ref(&self) -> Vec<Symbol> {
        self.joints
            .iter()
            .map(|j| Symbol::new(&format!("{}_r", j.qd.name())))
            .collect()
    }
    /// The reference accelerations q̈_r: `{qdd}_r`.
    pub fn qdd_ref(&self) -> Vec<Symbol> {
        self.joints
            .iter()
            .map(|j| Symbol::new(&format!("{}_r", j.qdd.name())))
            .collect()
    }
    /// Every expression of the model's constants (not the joint variables).
    pub fn constants(&self) -> Vec<Expr> {
        let mut out: Vec<Expr> = self.gravity.to_vec();
        for j in &self.joints {
            out.extend(inertial_exprs(&j.link));
            out.extend(j.friction.iter().flat_map(friction_exprs));
            out.extend(j.rotor.iter().flat_map(|r| [r.inertia, r.gear]));
            for t in [&j.before, &j.after] {
                out.extend(t.rot.iter().flatten().copied());
                out.extend(t.pos.iter().copied());
            }
        }
        out
    }
}

pub(crate) fn inertial_exprs(l: &Inertial) -> Vec<Expr> {
    let mut v = vec![l.mass];
    v.extend(l.com);
    v.extend(l.inertia.iter().flatten().copied());
    v
}

pub(crate) fn friction_exprs(f: &Friction) -> Vec<Expr> {
    match &f.coulomb {
        Coulomb::Symmetric(c) => vec![f.viscous, *c],
        Coulomb::Asymmetric { positive, negative } => vec![f.viscous, *positive, *negative],
    }
}
