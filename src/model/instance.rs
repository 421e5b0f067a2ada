//! The robot instantiated in a scalar: every constant of the model as an [`Expr`] (symbolic) or
//! an `f64` (numeric), with friction and rotors reduced to the coefficients the algorithms use.

use crate::expr::{Evaluator, Expr, Rational, Symbol, Unbound};
use crate::model::{Coulomb, JointType, Robot};
use crate::scalar::Scalar;
use crate::spatial::{LinkInertia, Transform, M3, V3};

#[derive(Clone, Debug)]
pub struct InstanceJoint<S> {
    pub kind: JointType,
    /// The parent joint (an earlier one), `None` on the base.
    pub parent: Option<usize>,
    pub before: Transform<S>,
    pub after: Transform<S>,
    /// The joint's position at q = 0 (`Joint::offset`): it moves by q + offset.
    pub offset: S,
    pub mass: S,
    pub com: V3<S>,
    /// About the centre of mass, link-frame axes.
    pub inertia: M3<S>,
    /// Friction τ_f = fv·q̇ + fc_odd·sgn(q̇) + fc_even·sgn(q̇)²: an asymmetric Coulomb pair
    /// (Fc+, Fc-) has fc_odd = (Fc+ − Fc-)/2 and fc_even = (Fc+ + Fc-)/2, so τ_f = 0 at rest.
    pub fv: S,
    pub fc_odd: S,
    pub fc_even: S,
    /// Reflected rotor inertia gear²·I_m, added to b_ii.
    pub rotor: S,
    /// The joints' coordinate (index in q without the base's) this joint moves with: its own,
    /// or for a mimic joint the followed joint's.
    pub coordinate: usize,
    /// A mimic joint's (multiplier, offset): q_j = multiplier · q_coordinate + offset.
    pub mimic: Option<(S, S)>,
}

/// The drive terms of a joint: friction and reflected rotor inertia.
#[derive(Clone, Debug)]
pub struct Drive<S> {
    pub fv: S,
    pub fc_odd: S,
    pub fc_even: S,
    pub rotor: S,
}

impl<S: Scalar> Drive<S> {
    /// The friction torque F_v·q̇ + F_c,odd·sgn(q̇) + F_c,even·sgn(q̇)² (exact zeros left out).
    pub fn friction(&self, qd: &S) -> S {
        let s = qd.sign();
        let terms = [
            self.fv.clone() * qd.clone(),
            self.fc_odd.clone() * s.clone(),
            self.fc_even.clone() * s.clone() * s,
        ];
        S::sum(terms.into_iter().filter(|t| !t.is_exact_zero()).collect())
    }

    pub fn zero() -> Self {
        Drive {
            fv: S::zero(),
            fc_odd: S::zero(),
            fc_even: S::zero(),
            rotor: S::zero(),
        }
    }
}

impl<S: Scalar> InstanceJoint<S> {
    /// The link's standard parameters from its mass, centre of mass and inertia about the centre.
    pub fn link_inertia(&self) -> LinkInertia<S> {
        LinkInertia::of_body(&self.mass, &self.com, &self.inertia)
    }

    pub fn drive(&self) -> Drive<S> {
        Drive {
            fv: self.fv.clone(),
            fc_odd: self.fc_odd.clone(),
            fc_even: self.fc_even.clone(),
            rotor: self.rotor.clone(),
        }
    }
}

#[derive(Clone, Debug)]
pub struct Instance<S> {
    /// In the world frame (the base frame of a fixed base).
    pub gravity: V3<S>,
    /// In topological order: a joint's parent comes before it.
    pub joints: Vec<InstanceJoint<S>>,
    /// A floating base's body (its standard parameters about the base frame's origin), `None`
    /// for a fixed base. The algorithms then give six more rows and columns, first: the base's
    /// (force, then torque, in the base frame), and take the base's motion from `State::base`.
    pub base: Option<LinkInertia<S>>,
}

impl<S> Instance<S> {
    /// The base's degrees of freedom: 6 for a floating base, 0 for a fixed one.
    pub fn base_dof(&self) -> usize {
        if self.base.is_some() {
            6
        } else {
            0
        }
    }
    pub fn parent(&self, i: usize) -> Option<usize> {
        self.joints[i].parent
    }
    /// Joint i, its parent, its parent's parent, ... up to the joint on the base.
    pub fn path_to_base(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        std::iter::successors(Some(i), move |&k| self.joints[k].parent)
    }
    /// The children of each joint, in increasing order.
    pub fn children(&self) -> Vec<Vec<usize>> {
        let mut out = vec![Vec::new(); self.joints.len()];
        for (i, j) in self.joints.iter().enumerate() {
            if let Some(p) = j.parent {
                out[p].push(i);
            }
        }
        out
    }
    /// Whether every joint's parent is the joint before it (and each joint its own coordinate).
    pub fn is_serial(&self) -> bool {
        !self.has_mimic()
            && self
                .joints
                .iter()
                .enumerate()
                .all(|(i, j)| j.parent == i.checked_sub(1))
    }
    /// Whether a joint follows another's coordinate (a mimic joint).
    pub fn has_mimic(&self) -> bool {
        self.joints.iter().any(|j| j.mimic.is_some())
    }
}

/// Mimic joints: the model's coordinates (q without the base's, one per free joint) mapped to one
/// value per joint, q_joint = G q + o, and what the algorithms give per joint mapped back by Gᵀ
/// (a torque on a mimic joint acts on the joint it follows). Without mimic joints G = 1 and each
/// map returns its argument.
impl<S: Scalar> Instance<S> {
    /// Each link's inertia (m, h, I_O) in its own frame.
    pub fn link_inertias(&self) -> Vec<LinkInertia<S>> {
        self.joints.iter().map(|j| j.link_inertia()).collect()
    }

    /// The number of the joints' coordinates.
    pub fn coordinates(&self) -> usize {
        self.joints.iter().filter(|j| j.mimic.is_none()).count()
    }

    /// Each joint's position from the coordinates: q_i + offset_i, for a mimic joint
    /// m q_i + o + offset_j (its own offset, `InstanceJoint::offset`, beside the mimic's).
    pub fn joint_positions(&self, q: &[S]) -> Vec<S> {
        let mut x = self.expand(q, true);
        for (x, j) in x.iter_mut().zip(&self.joints) {
            if !j.offset.is_exact_zero() {
                *x = x.clone() + j.offset.clone();
            }
        }
        x
    }

    /// Whether a joint has an offset of its own (its position is not its coordinate).
    pub fn has_offsets(&self) -> bool {
        self.joints.iter().any(|j| !j.offset.is_exact_zero())
    }

    /// Each joint's rate (velocity or acceleration) from the coordinates' (m q̇_i for a mimic).
    pub fn joint_rates(&self, v: &[S]) -> Vec<S> {
        self.expand(v, false)
    }

    fn expand(&self, x: &[S], offset: bool) -> Vec<S> {
        if !self.has_mimic() {
            return x.to_vec();
        }
        self.joints
            .iter()
            .map(|j| {
                let c = x[j.coordinate].clone();
                match &j.mimic {
                    None => c,
                    Some((m, o)) => {
                        let v = m.clone() * c;
                        if offset && !o.is_exact_zero() {
                            v + o.clone()
                        } else {
                            v
                        }
                    }
                }
            })
            .collect()
    }

    /// The friction torques on the coordinates at their rates `v`: each joint's friction at its own
    /// rate, a mimic joint's acting on the joint it follows (Gᵀ f(G v)).
    pub fn friction(&self, v: &[S]) -> Vec<S> {
        let rates = self.joint_rates(v);
        let f = self
            .joints
            .iter()
            .zip(&rates)
            .map(|(j, r)| j.drive().friction(r))
            .collect();
        self.gather(f, 0)
    }

    /// Each coordinate's viscous friction coefficient (the diagonal Gᵀ F_v G: a mimic joint's
    /// times its multiplier squared).
    pub fn viscous(&self) -> Vec<S> {
        let f = self
            .joints
            .iter()
            .map(|j| match &j.mimic {
                None => j.fv.clone(),
                Some((m, _)) => j.fv.clone() * m.clone(),
            })
            .collect();
        self.gather(f, 0)
    }

    /// Gᵀ f: one entry per joint (after `skip` entries of a floating base, kept) summed onto the
    /// coordinates, a mimic joint's times its multiplier.
    pub fn gather(&self, f: Vec<S>, skip: usize) -> Vec<S> {
        if !self.has_mimic() {
            return f;
        }
        debug_assert_eq!(f.len(), skip + self.joints.len());
        let mut out: Vec<Vec<S>> = vec![Vec::new(); skip + self.coordinates()];
        for (k, v) in f.into_iter().enumerate() {
            if k < skip {
                out[k].push(v);
                continue;
            }
            let j = &self.joints[k - skip];
            out[skip + j.coordinate].push(match &j.mimic {
                None => v,
                Some((m, _)) => m.clone() * v,
            });
        }
        out.into_iter().map(S::sum).collect()
    }

    /// Gᵀ M G of a matrix whose rows and columns are per joint (after `skip` of a base).
    pub fn gather_matrix(&self, m: Vec<Vec<S>>, skip: usize) -> Vec<Vec<S>> {
        if !self.has_mimic() {
            return m;
        }
        let rows: Vec<Vec<S>> = m.into_iter().map(|r| self.gather(r, skip)).collect();
        self.gather_rows(rows, skip)
    }

    /// Gᵀ M of a matrix whose rows are per joint (after `skip` of a base), any columns.
    pub fn gather_rows(&self, m: Vec<Vec<S>>, skip: usize) -> Vec<Vec<S>> {
        if !self.has_mimic() {
            return m;
        }
        let width = m.first().map_or(0, Vec::len);
        let columns: Vec<Vec<S>> = (0..width)
            .map(|c| self.gather(m.iter().map(|r| r[c].clone()).collect(), skip))
            .collect();
        (0..skip + self.coordinates())
            .map(|r| columns.iter().map(|c| c[r].clone()).collect())
            .collect()
    }

    /// J G of Jacobian columns given per joint: one column per coordinate.
    pub fn gather_columns(&self, columns: Vec<V3<S>>) -> Vec<V3<S>> {
        if !self.has_mimic() {
            return columns;
        }
        let [x, y, z] =
            [0, 1, 2].map(|r| self.gather(columns.iter().map(|c| c[r].clone()).collect(), 0));
        x.into_iter()
            .zip(y)
            .zip(z)
            .map(|((a, b), c)| [a, b, c])
            .collect()
    }
}

/// Expressions of the friction and rotor coefficients, in the order of `InstanceJoint`.
fn drive_exprs(j: &crate::model::Joint) -> [Expr; 4] {
    let half = Rational::new(1, 2);
    let (fv, odd, even) = match &j.friction {
        None => (Expr::zero(), Expr::zero(), Expr::zero()),
        Some(f) => match &f.coulomb {
            Coulomb::Symmetric(c) => (f.viscous, *c, Expr::zero()),
            Coulomb::Asymmetric { positive, negative } => (
                f.viscous,
                (*positive - *negative).scale(&half),
                (*positive + *negative).scale(&half),
            ),
        },
    };
    let rotor = j
        .rotor
        .as_ref()
        .map_or(Expr::zero(), |r| r.gear.powi(2) * r.inertia);
    [fv, odd, even, rotor]
}

impl Robot {
    /// The chain with each constant mapped through `f`.
    pub fn instance_with<S: Scalar, E>(
        &self,
        mut f: impl FnMut(Expr) -> Result<S, E>,
    ) -> Result<Instance<S>, E> {
        let map3 = |v: &V3<Expr>, f: &mut dyn FnMut(Expr) -> Result<S, E>| -> Result<V3<S>, E> {
            Ok([f(v[0])?, f(v[1])?, f(v[2])?])
        };
        let gravity = map3(&self.gravity, &mut f)?;
        let mut joints = Vec::with_capacity(self.joints.len());
        let coordinates = self.joint_coordinates();
        for (j, &coordinate) in self.joints.iter().zip(&coordinates) {
            let mut tr = |t: &Transform<Expr>| -> Result<Transform<S>, E> {
                Ok(Transform {
                    rot: [
                        map3(&t.rot[0], &mut f)?,
                        map3(&t.rot[1], &mut f)?,
                        map3(&t.rot[2], &mut f)?,
                    ],
                    pos: map3(&t.pos, &mut f)?,
                })
            };
            let (before, after) = (tr(&j.before)?, tr(&j.after)?);
            let [fv, fc_odd, fc_even, rotor] = drive_exprs(j);
            let l = &j.link;
            joints.push(InstanceJoint {
                kind: j.kind,
                parent: j.parent,
                before,
                after,
                offset: f(j.offset)?,
                mass: f(l.mass)?,
                com: map3(&l.com, &mut f)?,
                inertia: [
                    map3(&l.inertia[0], &mut f)?,
                    map3(&l.inertia[1], &mut f)?,
                    map3(&l.inertia[2], &mut f)?,
                ],
                fv: f(fv)?,
                fc_odd: f(fc_odd)?,
                fc_even: f(fc_even)?,
                rotor: f(rotor)?,
                coordinate,
                mimic: match &j.mimic {
                    None => None,
                    Some(m) => Some((f(m.multiplier)?, f(m.offset)?)),
                },
            });
        }
        let base = match &self.floating {
            None => None,
            Some(b) => {
                let l = &b.link;
                let inertia = [
                    map3(&l.inertia[0], &mut f)?,
                    map3(&l.inertia[1], &mut f)?,
                    map3(&l.inertia[2], &mut f)?,
                ];
                Some(LinkInertia::of_body(
                    &f(l.mass)?,
                    &map3(&l.com, &mut f)?,
                    &inertia,
                ))
            }
        };
        Ok(Instance {
            gravity,
            joints,
            base,
        })
    }

    /// The symbolic chain.
    pub fn instance(&self) -> Instance<Expr> {
        self.instance_with(Ok::<Expr, std::convert::Infallible>)
            .unwrap_or_else(|e| match e {})
    }

    /// The numeric chain under values for the file's symbols.
    pub fn instance_f64(&self, values: &[(Symbol, f64)]) -> Result<Instance<f64>, Unbound> {
        let mut ev = Evaluator::new(values.iter().copied());
        self.instance_with(|e| ev.eval(e))
    }
}
