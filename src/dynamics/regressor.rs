//! The standard parameterisation: ten inertial parameters per link about the link frame's origin
//! in Pinocchio's order (m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz), plus Fv and Fc where a
//! joint has friction (Fo, the Coulomb offset (Fc+ + Fc-)/2, where it is asymmetric) and Ia
//! (gear²·rotor inertia) where it has a rotor; and the regressor Y_std with τ = Y_std·φ.
//!
//! Y_std is computed by Newton–Euler's forward pass once, then, for each parameter, the wrench
//! it causes on its link alone (the link wrench is linear in m, h, I_O) paired with the unit
//! screws of the joints on the link's path to the base, expressed in the link's axes: τ_i's share
//! of a wrench w at link j is s_ij·w (Featherstone's Sᵀ X* w = (X S)ᵀ w). The screws are carried
//! out from the base once per link, so each entry is one dot product of the link's wrench rather
//! than a wrench carried back joint by joint for each of the link's ten parameters. A floating
//! base's six rows are the wrench itself carried to the base in one transform (base_from_link):
//! six screws per link would cost more.

use super::newton_euler::{base_motion, forward, link_wrench, State};
use crate::expr::Symbol;
use crate::kinematics::{forward_kinematics_with, joint_motion};
use crate::model::instance::{Drive, Instance, InstanceJoint};
use crate::model::{Coulomb, JointType, Robot};
use crate::scalar::Scalar;
use crate::spatial::motion::{force_to_parent, motion_to_child};
use crate::spatial::{dot_terms, zero3, LinkInertia, Spatial};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    M,
    MX,
    MY,
    MZ,
    XX,
    XY,
    YY,
    XZ,
    YZ,
    ZZ,
    Fv,
    Fc,
    Fo,
    Ia,
}

/// Pinocchio's order of the inertial parameters.
pub const INERTIAL: [Kind; 10] = [
    Kind::M,
    Kind::MX,
    Kind::MY,
    Kind::MZ,
    Kind::XX,
    Kind::XY,
    Kind::YY,
    Kind::XZ,
    Kind::YZ,
    Kind::ZZ,
];

/// The `joint` of a floating base's body parameters (named with body number 0: `m0`, `Ixx0`).
pub const BASE_BODY: usize = usize::MAX;

/// One standard parameter of one joint's link or drive, or of a floating base's body.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Param {
    /// 0-based joint index, or [`BASE_BODY`].
    pub joint: usize,
    pub kind: Kind,
}

impl Param {
    pub fn name(&self) -> String {
        let prefix = match self.kind {
            Kind::M => "m",
            Kind::MX => "mx",
            Kind::MY => "my",
            Kind::MZ => "mz",
            Kind::XX => "Ixx",
            Kind::XY => "Ixy",
            Kind::YY => "Iyy",
            Kind::XZ => "Ixz",
            Kind::YZ => "Iyz",
            Kind::ZZ => "Izz",
            Kind::Fv => "Fv",
            Kind::Fc => "Fc",
            Kind::Fo => "Fo",
            Kind::Ia => "Ia",
        };
        format!("{prefix}{}", self.body())
    }

    /// The body's number: 0 for a floating base, joint index + 1 for a link.
    pub fn body(&self) -> usize {
        self.joint.wrapping_add(1)
    }

    pub fn symbol(&self) -> Symbol {
        Symbol::new(&self.name())
    }

    /// The order in which base parameters are chosen: within a link, the parameters that
    /// Khalil's rules regroup (YY, MZ, M of a revolute joint) come last, so that they are the ones
    /// expressed through the others; a rotor's Ia comes after the link's ZZ.
    pub fn elimination_rank(&self) -> (usize, u8) {
        let k = match self.kind {
            Kind::XX => 0,
            Kind::XY => 1,
            Kind::XZ => 2,
            Kind::YZ => 3,
            Kind::ZZ => 4,
            Kind::MX => 5,
            Kind::MY => 6,
            Kind::YY => 7,
            Kind::MZ => 8,
            Kind::M => 9,
            Kind::Ia => 10,
            Kind::Fv => 11,
            Kind::Fc => 12,
            Kind::Fo => 13,
        };
        (self.body(), k)
    }

    /// The parameter's value in a chain (a joint's link or drive, or the floating base's body).
    pub fn value_in<S: Scalar>(&self, chain: &Instance<S>) -> S {
        match (self.joint, &chain.base) {
            (BASE_BODY, Some(base)) => self.inertial_value(base),
            (BASE_BODY, None) => S::zero(),
            (j, _) => self.value(&chain.joints[j]),
        }
    }

    /// The parameter's value from a joint's data.
    pub fn value<S: Scalar>(&self, j: &InstanceJoint<S>) -> S {
        match self.kind {
            Kind::Fv => j.fv.clone(),
            Kind::Fc => j.fc_odd.clone(),
            Kind::Fo => j.fc_even.clone(),
            Kind::Ia => j.rotor.clone(),
            _ => self.inertial_value(&j.link_inertia()),
        }
    }

    /// An inertial parameter's value in a body's standard parameters (zero for a drive's).
    fn inertial_value<S: Scalar>(&self, l: &LinkInertia<S>) -> S {
        let l = l.clone();
        match self.kind {
            Kind::M => l.mass,
            Kind::MX => l.first_moment[0].clone(),
            Kind::MY => l.first_moment[1].clone(),
            Kind::MZ => l.first_moment[2].clone(),
            Kind::XX => l.inertia[0][0].clone(),
            Kind::XY => l.inertia[0][1].clone(),
            Kind::YY => l.inertia[1][1].clone(),
            Kind::XZ => l.inertia[0][2].clone(),
            Kind::YZ => l.inertia[1][2].clone(),
            Kind::ZZ => l.inertia[2][2].clone(),
            Kind::Fv | Kind::Fc | Kind::Fo | Kind::Ia => S::zero(),
        }
    }

    /// Writes `v` as this parameter's value into a link's inertia or its drive (both halves of a
    /// symmetric inertia entry).
    pub fn set_in<S: Scalar>(&self, l: &mut LinkInertia<S>, d: &mut Drive<S>, v: S) {
        let mut inertia = |i: usize, j: usize| {
            l.inertia[i][j] = v.clone();
            l.inertia[j][i] = v.clone();
        };
        match self.kind {
            Kind::XX => inertia(0, 0),
            Kind::XY => inertia(0, 1),
            Kind::YY => inertia(1, 1),
            Kind::XZ => inertia(0, 2),
            Kind::YZ => inertia(1, 2),
            Kind::ZZ => inertia(2, 2),
            Kind::M => l.mass = v,
            Kind::MX => l.first_moment[0] = v,
            Kind::MY => l.first_moment[1] = v,
            Kind::MZ => l.first_moment[2] = v,
            Kind::Fv => d.fv = v,
            Kind::Fc => d.fc_odd = v,
            Kind::Fo => d.fc_even = v,
            Kind::Ia => d.rotor = v,
        }
    }

    /// The link parameters with this one set to 1 and the others to 0.
    fn unit<S: Scalar>(&self) -> LinkInertia<S> {
        let mut l = LinkInertia::zero();
        self.set_in(&mut l, &mut Drive::zero(), S::one());
        l
    }
}

/// The standard parameters of a robot, body by body (a floating base's first), in Pinocchio's
/// order then the drives.
pub fn standard_parameters(robot: &Robot) -> Vec<Param> {
    let mut out = Vec::new();
    if robot.floating.is_some() {
        out.extend(INERTIAL.iter().map(|&kind| Param {
            joint: BASE_BODY,
            kind,
        }));
    }
    for (i, j) in robot.joints.iter().enumerate() {
        out.extend(INERTIAL.iter().map(|&kind| Param { joint: i, kind }));
        if let Some(f) = &j.friction {
            out.push(Param {
                joint: i,
                kind: Kind::Fv,
            });
            out.push(Param {
                joint: i,
                kind: Kind::Fc,
            });
            if matches!(f.coulomb, Coulomb::Asymmetric { .. }) {
                out.push(Param {
                    joint: i,
                    kind: Kind::Fo,
                });
            }
        }
        if j.rotor.is_some() {
            out.push(Param {
                joint: i,
                kind: Kind::Ia,
            });
        }
    }
    out
}

/// Y_std (nv × params.len()) at a state; with a floating base its first six rows are the base
/// wrench's. Without `coriolis` the velocity terms of the rigid body are dropped (friction keeps
/// q̇).
pub fn standard_regressor<S: Scalar>(
    chain: &Instance<S>,
    params: &[Param],
    x: &State<S>,
    coriolis: bool,
) -> Vec<Vec<S>> {
    let n = chain.joints.len();
    let o = chain.base_dof();
    let still = vec![S::zero(); n];
    let still_base = x.base.map(|b| super::newton_euler::BaseState {
        v: crate::spatial::zero3(),
        w: crate::spatial::zero3(),
        ..b.clone()
    });
    let motion_state = State {
        q: x.q,
        trig: x.trig,
        qd: if coriolis { x.qd } else { &still },
        qdd: x.qdd,
        base: if coriolis {
            x.base
        } else {
            still_base.as_ref()
        },
    };
    let motions = forward(chain, &motion_state, true);
    let axes = axes_in_links(chain, x);
    let base_from_link = (o > 0).then(|| forward_kinematics_with(chain, x.q, x.trig).link);
    let mut y = vec![vec![S::zero(); params.len()]; n + o];
    for (col, p) in params.iter().enumerate() {
        let j = p.joint;
        if j == BASE_BODY {
            let (m, f) = link_wrench(&p.unit(), &base_motion(chain, &motion_state, true));
            for (k, e) in f.into_iter().chain(m).enumerate() {
                y[k][col] = e;
            }
            continue;
        }
        let (qd, qdd) = (&x.qd[j], &x.qdd[j]);
        let drive = match p.kind {
            Kind::Ia => Some(qdd.clone()),
            Kind::Fv => Some(qd.clone()),
            Kind::Fc => Some(qd.sign()),
            Kind::Fo => Some(qd.sign() * qd.sign()),
            _ => None,
        };
        if let Some(v) = drive {
            y[o + j][col] = v;
            continue;
        }
        let w = link_wrench(&p.unit(), &motions[j]);
        for (row, s) in &axes[j] {
            y[*row][col] = pairing(s, &w);
        }
        if let Some(t) = &base_from_link {
            // Force, then torque, as the base's rows.
            let (m, f) = force_to_parent(&t[j], &w);
            for (k, e) in f.into_iter().chain(m).enumerate() {
                y[k][col] = e;
            }
        }
    }
    chain.gather_rows(y, o)
}

/// Each link's rows of τ with the unit screw whose pairing with a wrench at the link's origin gives
/// that row's share of it, in the link's axes: the axes of the joints on its path to the base (row
/// `base_dof + joint`), carried out from the base through each joint's fixed transforms and
/// motion, as velocities are.
fn axes_in_links<S: Scalar>(chain: &Instance<S>, x: &State<S>) -> Vec<Vec<(usize, Spatial<S>)>> {
    let o = chain.base_dof();
    let ez = || [S::zero(), S::zero(), S::one()];
    let mut out: Vec<Vec<(usize, Spatial<S>)>> = Vec::with_capacity(chain.joints.len());
    for (i, j) in chain.joints.iter().enumerate() {
        let motion = joint_motion(j.kind, &x.q[i], &x.trig[i]);
        let mut axes: Vec<(usize, Spatial<S>)> = j.parent.map_or_else(Vec::new, |p| {
            out[p]
                .iter()
                .map(|(row, s)| {
                    (
                        *row,
                        motion_to_child(&motion, &motion_to_child(&j.before, s)),
                    )
                })
                .collect()
        });
        axes.push(match j.kind {
            JointType::Revolute => (o + i, (ez(), zero3())),
            JointType::Prismatic => (o + i, (zero3(), ez())),
        });
        for (_, s) in &mut axes {
            *s = motion_to_child(&j.after, s);
        }
        out.push(axes);
    }
    out
}

/// s·w = ω·n + v·f of a motion (ω, v) and a force (n, f).
fn pairing<S: Scalar>(s: &Spatial<S>, w: &Spatial<S>) -> S {
    let angular = (0..3).map(|k| (s.0[k].clone(), w.0[k].clone()));
    dot_terms(angular.chain((0..3).map(|k| (s.1[k].clone(), w.1[k].clone()))))
}

/// The robot with its inertial data, friction and rotors written in the standard parameters:
/// mass m, centre of mass h/m, inertia about the centre I_O − (|h|²·1 − h hᵀ)/m. The divisions by m
/// cancel in the normal form, where the model is linear in the standard parameters.
pub fn with_standard_parameters(robot: &Robot) -> Robot {
    use crate::expr::Expr;
    use crate::model::{Friction, Rotor};
    let mut out = robot.clone();
    if let Some(b) = &mut out.floating {
        b.link = standard_inertial(BASE_BODY);
    }
    for (i, j) in out.joints.iter_mut().enumerate() {
        let p = |kind: Kind| Expr::symbol(Param { joint: i, kind }.symbol());
        j.link = standard_inertial(i);
        if let Some(f) = &j.friction {
            let coulomb = match f.coulomb {
                Coulomb::Symmetric(_) => Coulomb::Symmetric(p(Kind::Fc)),
                Coulomb::Asymmetric { .. } => Coulomb::Asymmetric {
                    positive: p(Kind::Fc) + p(Kind::Fo),
                    negative: p(Kind::Fo) - p(Kind::Fc),
                },
            };
            j.friction = Some(Friction {
                viscous: p(Kind::Fv),
                coulomb,
            });
        }
        if j.rotor.is_some() {
            j.rotor = Some(Rotor {
                inertia: p(Kind::Ia),
                gear: Expr::one(),
            });
        }
    }
    out
}

/// A body's inertial data written in its standard parameters (`m{k}`, `mx{k}`, …, `Izz{k}`).
fn standard_inertial(joint: usize) -> crate::model::Inertial {
    use crate::expr::Expr;
    let p = |kind: Kind| Expr::symbol(Param { joint, kind }.symbol());
    let m = p(Kind::M);
    let h = [p(Kind::MX), p(Kind::MY), p(Kind::MZ)];
    let io = [
        [p(Kind::XX), p(Kind::XY), p(Kind::XZ)],
        [p(Kind::XY), p(Kind::YY), p(Kind::YZ)],
        [p(Kind::XZ), p(Kind::YZ), p(Kind::ZZ)],
    ];
    let h2 = Expr::add_all(h.iter().map(|x| x.powi(2)).collect::<Vec<_>>());
    let inertia = [0, 1, 2].map(|a| {
        [0, 1, 2].map(|b| {
            let shift = if a == b {
                h2 - h[a] * h[b]
            } else {
                -(h[a] * h[b])
            };
            io[a][b] - shift / m
        })
    });
    crate::model::Inertial {
        mass: m,
        com: h.map(|x| x / m),
        inertia,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::carried_lanes::testing::{numeric_chain, uniform};
    use crate::dynamics::newton_euler::{rnea, Split};
    use crate::dynamics::Terms;
    use crate::scalar::Trig;

    /// Y_std·φ against Newton–Euler with the links' and drives' parameters set to random φ, on
    /// chains, trees, prismatic and mimic joints, drives and floating bases, at random states.
    #[test]
    fn times_random_standard_parameters_is_newton_euler() {
        let root = env!("CARGO_MANIFEST_DIR");
        let mut r = uniform(5u64);
        for (path, values) in [
            ("tests/data/generic_mdh5.toml", &[][..]),
            ("tests/data/puma560_drives.toml", &[]),
            ("tests/data/tree5.toml", &[("g", 9.81), ("m3", 0.8)]),
            ("tests/data/floating_arm.toml", &[]),
            ("tests/data/urdf/tilted_tree.urdf", &[]),
            ("tests/data/urdf/mimic_gripper.urdf", &[]),
            ("tests/data/urdf/quadruped18.urdf", &[]),
            ("tests/data/urdf/generic_arm6.urdf", &[]),
        ] {
            let path = format!("{root}/{path}");
            let robot = crate::model::load_file(std::path::Path::new(&path)).expect("test robot");
            let mut chain = numeric_chain(&path, values);
            let params = standard_parameters(&robot);
            let phi: Vec<f64> = params.iter().map(|_| r()).collect();
            let (mut links, mut drives): (Vec<_>, Vec<_>) = chain
                .joints
                .iter()
                .map(|_| (LinkInertia::zero(), Drive::zero()))
                .unzip();
            let mut base = chain.base.as_ref().map(|_| LinkInertia::zero());
            for (p, v) in params.iter().zip(&phi) {
                match (p.joint, &mut base) {
                    (BASE_BODY, Some(b)) => p.set_in(b, &mut Drive::zero(), *v),
                    (j, _) => p.set_in(&mut links[j], &mut drives[j], *v),
                }
            }
            chain.base = base;
            let (nq, nv) = (robot.nq(), robot.dof());
            for _ in 0..3 {
                let mut q: Vec<f64> = (0..nq).map(|_| 2.0 * r()).collect();
                if chain.base.is_some() {
                    let norm = q[3..7].iter().map(|x| x * x).sum::<f64>().sqrt();
                    q[3..7].iter_mut().for_each(|x| *x /= norm);
                }
                let qd: Vec<f64> = (0..nv).map(|_| r()).collect();
                let qdd: Vec<f64> = (0..nv).map(|_| r()).collect();
                let split = Split::new(&chain, &q, &qd, &qdd);
                let trig = f64::cos_sin(&split.q);
                let x = split.state(&trig);
                let want = rnea(&chain, &links, &drives, &x, Terms::ALL);
                let y = standard_regressor(&chain, &params, &x, true);
                assert_eq!(y.len(), want.len(), "{path}");
                let scale = want.iter().fold(1.0f64, |m, w| m.max(w.abs()));
                for (i, (row, w)) in y.iter().zip(&want).enumerate() {
                    let got: f64 = row.iter().zip(&phi).map(|(a, b)| a * b).sum();
                    assert!(
                        (got - w).abs() <= 1e-12 * scale,
                        "{path} τ{i}: Y·φ = {got} against Newton–Euler's {w}"
                    );
                }
            }
        }
    }
}
