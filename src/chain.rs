//! The robot instantiated in a scalar: every constant of the model as an [`Expr`] (symbolic) or
//! an `f64` (numeric), with friction and rotors reduced to the coefficients the algorithms use.

use crate::expr::{Evaluator, Expr, Rational, Symbol, Unbound};
use crate::model::{Coulomb, JointType, Robot};
use crate::scalar::Scalar;
use crate::spatial::{dot, mul, scale3, zero3, Transform, M3, V3};

#[derive(Clone, Debug)]
pub struct ChainJoint<S> {
    pub kind: JointType,
    /// The parent joint (an earlier one), `None` on the base.
    pub parent: Option<usize>,
    pub before: Transform<S>,
    pub after: Transform<S>,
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
}

/// The ten standard inertial parameters of a link, about the link frame's origin.
#[derive(Clone, Debug)]
pub struct LinkInertia<S> {
    pub mass: S,
    /// m·c, the first moment of mass.
    pub first_moment: V3<S>,
    /// I_O = I_C + m(|c|²·1 − c cᵀ).
    pub inertia: M3<S>,
}

impl<S: Scalar> LinkInertia<S> {
    pub fn zero() -> Self {
        LinkInertia {
            mass: S::zero(),
            first_moment: zero3(),
            inertia: [zero3(), zero3(), zero3()],
        }
    }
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

impl<S: Scalar> LinkInertia<S> {
    /// A body's standard parameters from its mass, centre of mass and inertia about the centre.
    pub fn of_body(m: &S, c: &V3<S>, inertia_about_com: &M3<S>) -> Self {
        let first_moment = scale3(m, c);
        let c2 = dot(c, c);
        let inertia = [0, 1, 2].map(|i| {
            [0, 1, 2].map(|j| {
                let mut shift = mul(&c[i], &c[j]);
                shift = if i == j { c2.clone() - shift } else { -shift };
                inertia_about_com[i][j].clone() + mul(m, &shift)
            })
        });
        LinkInertia {
            mass: m.clone(),
            first_moment,
            inertia,
        }
    }
}

impl<S: Scalar> ChainJoint<S> {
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
pub struct Chain<S> {
    /// In the world frame (the base frame of a fixed base).
    pub gravity: V3<S>,
    /// In topological order: a joint's parent comes before it.
    pub joints: Vec<ChainJoint<S>>,
    /// A floating base's body (its standard parameters about the base frame's origin), `None`
    /// for a fixed base. The algorithms then give six more rows and columns, first: the base's
    /// (force, then torque, in the base frame), and take the base's motion from `State::base`.
    pub base: Option<LinkInertia<S>>,
}

impl<S> Chain<S> {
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
    /// Whether every joint's parent is the joint before it.
    pub fn is_serial(&self) -> bool {
        self.joints
            .iter()
            .enumerate()
            .all(|(i, j)| j.parent == i.checked_sub(1))
    }
}

/// Expressions of the friction and rotor coefficients, in the order of `ChainJoint`.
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
    pub fn chain_with<S: Scalar, E>(
        &self,
        mut f: impl FnMut(Expr) -> Result<S, E>,
    ) -> Result<Chain<S>, E> {
        let map3 = |v: &V3<Expr>, f: &mut dyn FnMut(Expr) -> Result<S, E>| -> Result<V3<S>, E> {
            Ok([f(v[0])?, f(v[1])?, f(v[2])?])
        };
        let gravity = map3(&self.gravity, &mut f)?;
        let mut joints = Vec::with_capacity(self.joints.len());
        for j in &self.joints {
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
            joints.push(ChainJoint {
                kind: j.kind,
                parent: j.parent,
                before,
                after,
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
        Ok(Chain {
            gravity,
            joints,
            base,
        })
    }

    /// The symbolic chain.
    pub fn chain(&self) -> Chain<Expr> {
        self.chain_with(Ok::<Expr, std::convert::Infallible>)
            .unwrap_or_else(|e| match e {})
    }

    /// The numeric chain under values for the file's symbols.
    pub fn chain_f64(&self, values: &[(Symbol, f64)]) -> Result<Chain<f64>, Unbound> {
        let mut ev = Evaluator::new(values.iter().copied());
        self.chain_with(|e| ev.eval(e))
    }
}
