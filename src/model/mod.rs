//! The robot: a kinematic tree of joints, each with its parent joint (a serial chain is the case
//! parent(i) = i − 1), a fixed transform from the parent's link frame, a motion about or along its
//! z axis, and a second fixed transform to the link frame, with the link's inertial data, friction
//! and rotor. Joints come in topological order: a parent before its children.
//!
//! A floating base (`FloatingBase`) joins the root body to the world by a free flyer: joints
//! without a parent then hang from that body, and q, q̇ and q̈ start with its coordinates.
//!
//! DH and modified DH tables build this chain (`dh.rs`); the TOML file reader is `file.rs`, the
//! URDF reader `urdf/`. The derivations see only the chain.

pub mod axis_frames;
mod consistency;
mod dh;
mod error;
pub(crate) mod file;
pub mod geometry;
pub mod instance;
pub mod keys;
pub mod urdf;
pub mod validate;

pub use consistency::{physical_warnings, Warning, WarningKind};
pub use dh::{joint_variable_names, Convention, DhRow};
pub use error::{Location, ModelError, ModelErrorKind};
pub use file::{float_rational, load_file, parse_robot, parse_source, parse_source_with};
pub use validate::{inertia_semidefinite, RESERVED_NAMES};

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
    /// The joint's position at q = 0 (a DH table's offset: θ = q + offset for a revolute joint,
    /// d = q + offset for a prismatic one), not in `before`: the joint moves by q + offset about or
    /// along z, so that a constant angle costs one addition before the joint's sine and cosine
    /// instead of a constant rotation of every vector carried through the joint.
    pub offset: Expr,
    pub link: Inertial,
    pub friction: Option<Friction>,
    pub rotor: Option<Rotor>,
    /// The joint variable q_i and its derivatives (named `name`, `name_d`, `name_dd` or q_i, qd_i, qdd_i).
    /// A mimic joint's are not coordinates of the model (it follows another joint's).
    pub q: Symbol,
    pub qd: Symbol,
    pub qdd: Symbol,
    /// A joint that follows another (a URDF `<mimic>`): not a degree of freedom.
    pub mimic: Option<Mimic>,
}

/// q_j = multiplier · q_i + offset: joint j follows joint i (a free joint, before or after it), so
/// q̇_j = multiplier · q̇_i and its torque acts on q_i (τ_i gets multiplier · τ_j: the model is
/// the free one's with q = G q_r + o, B_r = Gᵀ B G, τ_r = Gᵀ τ, Featherstone's explicit
/// constraint).
#[derive(Clone, Debug)]
pub struct Mimic {
    /// The index of the joint it follows, in `Robot::joints`.
    pub joint: usize,
    pub multiplier: Expr,
    pub offset: Expr,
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
    /// A free-flyer joint between the world and the root body, or `None` for a fixed base.
    pub floating: Option<FloatingBase>,
}

/// A floating base: the root body joined to the world by a free-flyer joint, with Pinocchio's
/// conventions (DESIGN.md, "Floating base"). Its configuration is the base position in the world
/// and the unit quaternion of the base-to-world rotation (x, y, z, w: seven coordinates); its
/// velocity is the base's linear and angular velocity in the base frame (six), so the model has
/// nq = nv + 1. Frames and joints with no parent hang from this body.
#[derive(Clone, Debug)]
pub struct FloatingBase {
    /// The root body's name (a URDF's root link, the child of its floating joint).
    pub name: String,
    /// The root body's inertial data in its frame (links fixed to it merged in).
    pub link: Inertial,
}

impl FloatingBase {
    /// A base body without mass (the robot's mass is in its links).
    pub fn massless(name: &str) -> Self {
        let z = Expr::zero();
        FloatingBase {
            name: name.to_string(),
            link: Inertial {
                mass: z,
                com: [z; 3],
                inertia: [[z; 3]; 3],
            },
        }
    }
}

/// The base's seven configuration symbols: position, then the quaternion (scalar last).
pub const BASE_Q: [&str; 7] = [
    "base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw",
];
/// The base's six velocity symbols: linear, then angular velocity, in the base frame.
pub const BASE_V: [&str; 6] = [
    "base_vx", "base_vy", "base_vz", "base_wx", "base_wy", "base_wz",
];
/// Their time derivatives (the base's spatial acceleration in the base frame).
pub const BASE_A: [&str; 6] = [
    "base_vx_d",
    "base_vy_d",
    "base_vz_d",
    "base_wx_d",
    "base_wy_d",
    "base_wz_d",
];

/// A frame fixed to a body: its pose in the link frame of joint `body` (`None`: fixed to the base).
#[derive(Clone, Debug)]
pub struct Frame {
    pub name: String,
    pub body: Option<usize>,
    pub pose: Transform<Expr>,
}

impl Robot {
    /// The degrees of freedom nv: the free joints, and six more with a floating base.
    pub fn dof(&self) -> usize {
        self.joint_dof() + self.base_dof()
    }
    /// The number of configuration coordinates nq: nv, or nv + 1 with a floating base.
    pub fn nq(&self) -> usize {
        self.joint_dof() + if self.floating.is_some() { 7 } else { 0 }
    }
    /// The joints that are degrees of freedom (all but the mimic ones), in the order of q.
    pub fn free_joints(&self) -> impl Iterator<Item = &Joint> + '_ {
        self.joints.iter().filter(|j| j.mimic.is_none())
    }
    /// The number of free joints: the joints' entries of q (and of q̇).
    pub fn joint_dof(&self) -> usize {
        self.free_joints().count()
    }
    /// Whether a joint follows another (a mimic joint).
    pub fn has_mimic(&self) -> bool {
        self.joints.iter().any(|j| j.mimic.is_some())
    }
    /// For each joint, the index of the joints' coordinate it moves with (its own, or for a
    /// mimic joint the one of the joint it follows).
    pub fn joint_coordinates(&self) -> Vec<usize> {
        let mut own = Vec::with_capacity(self.joints.len());
        let mut next = 0;
        for j in &self.joints {
            own.push(next);
            if j.mimic.is_none() {
                next += 1;
            }
        }
        self.joints
            .iter()
            .enumerate()
            .map(|(i, j)| j.mimic.as_ref().map_or(own[i], |m| own[m.joint]))
            .collect()
    }
    /// For each joint coordinate, the coordinate of its parent joint (`None` at the root): B's
    /// sparsity (B_ij = 0 unless one is the other's ancestor). Mimic joints couple branches, so a
    /// robot with them is taken as a chain of its coordinates (no structural zero).
    pub fn coordinate_parents(&self) -> Vec<Option<usize>> {
        if self.has_mimic() {
            return (0..self.joint_dof()).map(|i| i.checked_sub(1)).collect();
        }
        self.joints.iter().map(|j| j.parent).collect()
    }
    /// The velocities of the base before the joints' in q̇: 6 with a floating base, else 0.
    pub fn base_dof(&self) -> usize {
        if self.floating.is_some() {
            6
        } else {
            0
        }
    }
    /// "6 joints", "4 joints and 3 mimic", or "a floating base and 12 joints (nv = 18)": for headings.
    pub fn size_text(&self) -> String {
        let j = self.joint_dof();
        let mut joints = if j == 1 {
            "1 joint".to_string()
        } else {
            format!("{j} joints")
        };
        let mimic = self.joints.len() - j;
        if mimic > 0 {
            joints += &format!(" and {mimic} mimic");
        }
        match &self.floating {
            None => joints,
            Some(_) => format!("a floating base and {joints} (nv = {})", self.dof()),
        }
    }
    /// An error naming `what` for a robot with a floating base (for what is not built for one).
    pub fn require_fixed_base(&self, what: &'static str) -> Result<(), crate::Error> {
        match &self.floating {
            None => Ok(()),
            Some(_) => Err(crate::Error::FloatingBase { what }),
        }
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
    /// The configuration symbols, nq of them: the base's (`BASE_Q`) first with a floating base.
    pub fn q(&self) -> Vec<Symbol> {
        let base = self.floating.iter().flat_map(|_| BASE_Q.map(Symbol::new));
        base.chain(self.free_joints().map(|j| j.q)).collect()
    }
    /// The joints' own coordinates (q without the base's).
    pub fn joint_q(&self) -> Vec<Symbol> {
        self.free_joints().map(|j| j.q).collect()
    }
    /// For each velocity (entry of q̇), the coordinate it is the rate of: `None` for the base's,
    /// whose velocities are not rates of coordinates (the model does not depend on the base's
    /// pose but through gravity's direction).
    pub fn velocity_coordinates(&self) -> Vec<Option<Symbol>> {
        let base = std::iter::repeat_n(None, self.base_dof());
        base.chain(self.free_joints().map(|j| Some(j.q))).collect()
    }
    /// The joints' names, in the order of q (the mimic joints are not in q).
    pub fn joint_names(&self) -> Vec<&str> {
        self.free_joints().map(|j| j.name.as_str()).collect()
    }
    /// The velocity symbols, nv of them: the base's (`BASE_V`) first with a floating base.
    pub fn qd(&self) -> Vec<Symbol> {
        let base = self.floating.iter().flat_map(|_| BASE_V.map(Symbol::new));
        base.chain(self.free_joints().map(|j| j.qd)).collect()
    }
    /// The acceleration symbols (`BASE_A` first with a floating base).
    pub fn qdd(&self) -> Vec<Symbol> {
        let base = self.floating.iter().flat_map(|_| BASE_A.map(Symbol::new));
        base.chain(self.free_joints().map(|j| j.qdd)).collect()
    }
    /// The reference velocities q̇_r of the Slotine–Li regressor, one per velocity: `{qd}_r`.
    pub fn qd_ref(&self) -> Vec<Symbol> {
        let r = |s: Symbol| Symbol::new(&format!("{}_r", s.name()));
        self.qd().into_iter().map(r).collect()
    }
    /// The reference accelerations q̈_r: `{qdd}_r`.
    pub fn qdd_ref(&self) -> Vec<Symbol> {
        let r = |s: Symbol| Symbol::new(&format!("{}_r", s.name()));
        self.qdd().into_iter().map(r).collect()
    }

    /// The same robot with each joint's offset a constant motion at the end of its `before` (and
    /// `offset` zero): the same link frames, so the same parameters and dynamics, each joint's
    /// position its coordinate.
    pub fn with_offsets_in_before(&self) -> Robot {
        let mut robot = self.clone();
        for j in &mut robot.joints {
            if j.offset.is_zero() {
                continue;
            }
            let motion = match j.kind {
                JointType::Revolute => Transform::rot_z(j.offset.cos(), j.offset.sin()),
                JointType::Prismatic => Transform::trans(Expr::zero(), Expr::zero(), j.offset),
            };
            j.before = j.before.then(&motion);
            j.offset = Expr::zero();
        }
        robot
    }

    /// Every expression of the model's constants (not the joint variables).
    pub fn constants(&self) -> Vec<Expr> {
        let mut out: Vec<Expr> = self.gravity.to_vec();
        out.extend(self.floating.iter().flat_map(|b| inertial_exprs(&b.link)));
        for j in &self.joints {
            out.extend(inertial_exprs(&j.link));
            out.extend(j.friction.iter().flat_map(friction_exprs));
            out.extend(j.rotor.iter().flat_map(|r| [r.inertia, r.gear]));
            out.extend(j.mimic.iter().flat_map(|m| [m.multiplier, m.offset]));
            out.push(j.offset);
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
