//! The dynamic model τ = B(q)q̈ + C(q,q̇)q̇ + F_v q̇ + F_c sgn(q̇) + g(q), derived symbolically.
//!
//! `lagrange.rs` gives B, C and g by the seed's Jacobian method; `newton_euler.rs` gives τ by the
//! recursive Newton–Euler algorithm, generic over the scalar, and serves as the numeric oracle;
//! `crba.rs` gives B by the composite rigid body algorithm, `coriolis.rs` C by a recursion,
//! `rnea_derivatives.rs` ∂τ/∂q by one on the same wrenches (both also with their wrenches carried
//! four at a time in vector lanes: `carried_lanes.rs`, on `lanes.rs`'s arithmetic), `floating.rs` the
//! floating base's terms, `energy.rs` and `slotine_li.rs` the energies and the Slotine–Li
//! regressor. The identification model: the standard regressor
//! (`regressor.rs`), the base parameters (`base.rs`, `numeric_grouping.rs`) and τ on them
//! (`base_newton_euler.rs`). All of them work on `crate::spatial`'s motion, force and inertia.

pub mod alike;
pub mod base;
pub mod base_newton_euler;
pub(crate) mod carried_lanes;
pub mod coriolis;
pub mod coriolis_lanes;
mod coriolis_setup;
pub mod crba;
pub mod energy;
pub mod floating;
pub mod gravity_moments;
pub mod grouping_fit;
pub mod lagrange;
pub mod lanes;
pub mod mass_matrix_lanes;
pub mod newton_euler;
pub mod numeric_grouping;
pub mod regressor;
pub mod rnea_derivatives;
pub mod slotine_li;

use crate::expr::{Evaluator, Expr, Normalizer, Poly, Rational, Symbol, Unbound};
use crate::kinematics::forward_kinematics;
use crate::model::Robot;
pub use newton_euler::{inverse_dynamics, mass_matrix_rnea, Terms};
use std::rc::Rc;

/// What to derive.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Keep the Coriolis and centrifugal terms (`--no-coriolis` clears this, as the seed's 1.2).
    pub coriolis: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options { coriolis: true }
    }
}

/// The symbolic model of a robot. Entries are exact expressions; `normal_form` expands them.
#[derive(Clone, Debug)]
pub struct Dynamics {
    pub dof: usize,
    pub mass_matrix: Vec<Vec<Expr>>,
    /// Zero when the Coriolis terms are dropped.
    pub coriolis_matrix: Vec<Vec<Expr>>,
    pub gravity: Vec<Expr>,
    /// F_v q̇ + F_c sgn(q̇), per joint.
    pub friction: Vec<Expr>,
    pub tau: Vec<Expr>,
    pub options: Options,
}

impl Dynamics {
    /// Derives B, C, g and τ by the Lagrange (Jacobian) method.
    pub fn derive(robot: &Robot, options: Options) -> Dynamics {
        if robot.floating.is_some() {
            return floating::derive(robot, options);
        }
        let chain = robot.instance();
        let q: Vec<Expr> = robot.q().into_iter().map(Expr::symbol).collect();
        let qd: Vec<Expr> = robot.qd().into_iter().map(Expr::symbol).collect();
        let qdd: Vec<Expr> = robot.qdd().into_iter().map(Expr::symbol).collect();
        let n = robot.dof();
        let frames = forward_kinematics(&chain, &q);
        let b = lagrange::mass_matrix(&chain, &frames);
        let g = lagrange::gravity(&chain, &frames);
        let c = if options.coriolis {
            lagrange::coriolis_matrix(&b, &robot.q(), &robot.qd())
        } else {
            vec![vec![Expr::zero(); n]; n]
        };
        let friction = chain.friction(&qd);
        Dynamics::assemble(b, c, g, friction, &qd, &qdd, options)
    }

    /// The model from B, C, g and the friction: τ = B q̈ + C q̇ + g + friction.
    pub(crate) fn assemble(
        b: Vec<Vec<Expr>>,
        c: Vec<Vec<Expr>>,
        g: Vec<Expr>,
        friction: Vec<Expr>,
        qd: &[Expr],
        qdd: &[Expr],
        options: Options,
    ) -> Dynamics {
        let n = g.len();
        let tau = (0..n)
            .map(|i| {
                let mut t: Vec<Expr> = (0..n).map(|j| b[i][j] * qdd[j]).collect();
                t.extend((0..n).map(|j| c[i][j] * qd[j]));
                t.push(g[i]);
                t.push(friction[i]);
                Expr::add_all(t)
            })
            .collect();
        Dynamics {
            dof: n,
            mass_matrix: b,
            coriolis_matrix: c,
            gravity: g,
            friction,
            tau,
            options,
        }
    }

    /// τ by the recursive Newton–Euler algorithm on the symbolic chain.
    pub fn tau_newton_euler(robot: &Robot, options: Options) -> Vec<Expr> {
        let chain = robot.instance();
        let links: Vec<_> = chain.joints.iter().map(|j| j.link_inertia()).collect();
        let drives: Vec<_> = chain.joints.iter().map(|j| j.drive()).collect();
        tau_with(robot, &links, &drives, chain.base.clone(), options)
    }

    /// Every entry expanded into the polynomial normal form (sin² + cos² = 1 applied).
    ///
    /// B and g are expanded; C and τ are then built from B's normal form (Christoffel symbols
    /// by differentiating the polynomials), which avoids expanding the products twice.
    pub fn normal_form(&self, robot: &Robot) -> Dynamics {
        self.expand(robot, Normalizer::new())
            .expect("an expansion without a budget always finishes")
    }

    /// The normal form, refused when its expansion forms more than `budget` terms (see
    /// `Normalizer::with_budget`): for printing, where a model of millions of terms is no use.
    pub fn normal_form_within(&self, robot: &Robot, budget: u64) -> Result<Dynamics, TooLarge> {
        self.expand(robot, Normalizer::with_budget(budget))
    }

    fn expand(&self, robot: &Robot, mut nf: Normalizer) -> Result<Dynamics, TooLarge> {
        let n = self.dof;
        let b: Vec<Vec<Rc<Poly>>> = self
            .mass_matrix
            .iter()
            .map(|r| r.iter().map(|e| nf.poly(*e)).collect())
            .collect();
        let g: Vec<Rc<Poly>> = self.gravity.iter().map(|e| nf.poly(*e)).collect();
        let friction: Vec<Rc<Poly>> = self.friction.iter().map(|e| nf.poly(*e)).collect();
        let var = |s: Symbol, nf: &mut Normalizer| nf.poly(Expr::symbol(s));
        let qd: Vec<Rc<Poly>> = robot.qd().into_iter().map(|s| var(s, &mut nf)).collect();
        let qdd: Vec<Rc<Poly>> = robot.qdd().into_iter().map(|s| var(s, &mut nf)).collect();
        let c: Vec<Vec<Poly>> = if self.options.coriolis {
            christoffel(robot, &b, &qd, &mut nf)
        } else {
            vec![vec![Poly::zero(); n]; n]
        };
        if nf.exceeded() {
            return Err(TooLarge { spent: nf.spent() });
        }
        let tau: Vec<Expr> = (0..n)
            .map(|i| {
                let mut acc = g[i].add(&friction[i]);
                for j in 0..n {
                    acc = acc.add(&b[i][j].mul(&qdd[j])).add(&c[i][j].mul(&qd[j]));
                }
                acc.to_expr()
            })
            .collect();
        let exprs = |m: &[Vec<Poly>]| -> Vec<Vec<Expr>> {
            m.iter()
                .map(|r| r.iter().map(Poly::to_expr).collect())
                .collect()
        };
        Ok(Dynamics {
            dof: n,
            mass_matrix: b
                .iter()
                .map(|r| r.iter().map(|p| p.to_expr()).collect())
                .collect(),
            coriolis_matrix: exprs(&c),
            gravity: g.iter().map(|p| p.to_expr()).collect(),
            friction: friction.iter().map(|p| p.to_expr()).collect(),
            tau,
            options: self.options,
        })
    }
}

/// C in normal form from B's: c_ij = Σ_k ½(∂b_ij/∂q_k + ∂b_ik/∂q_j − ∂b_jk/∂q_i) q̇_k, plus a
/// floating base's Euler terms; each Christoffel symbol charged to the normalizer's budget.
fn christoffel(
    robot: &Robot,
    b: &[Vec<Rc<Poly>>],
    qd: &[Rc<Poly>],
    nf: &mut Normalizer,
) -> Vec<Vec<Poly>> {
    let n = b.len();
    // d[k][i][j] = ∂b_ij/∂q_k, symmetric in i, j (zero for a floating base's velocities).
    let d: Vec<Vec<Vec<Poly>>> = robot
        .velocity_coordinates()
        .into_iter()
        .map(|qk| {
            (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| match qk {
                            Some(qk) => nf.diff(&b[i.min(j)][i.max(j)], qk),
                            None => Poly::zero(),
                        })
                        .collect()
                })
                .collect()
        })
        .collect();
    // A floating base's Euler terms (`floating.rs`).
    let euler: Option<Vec<Vec<Rc<Poly>>>> = robot.floating.as_ref().map(|_| {
        let be: Vec<Vec<Expr>> = b
            .iter()
            .map(|r| r.iter().map(|p| p.to_expr()).collect())
            .collect();
        let v: Vec<Expr> = robot.qd().into_iter().map(Expr::symbol).collect();
        floating::base_euler_terms(&be, &v)
            .into_iter()
            .map(|r| r.into_iter().map(|e| nf.poly(e)).collect())
            .collect()
    });
    let half = Rational::new(1, 2);
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let mut acc = match &euler {
                        Some(e) => (*e[i][j]).clone(),
                        None => Poly::zero(),
                    };
                    for k in 0..n {
                        let work = d[k][i][j].len() + d[j][i][k].len() + d[i][j][k].len();
                        if !nf.charge(work as u64) {
                            break;
                        }
                        let gamma = d[k][i][j].add(&d[j][i][k]).sub(&d[i][j][k]);
                        acc = acc.add(&gamma.mul(&qd[k]).scale(&half));
                    }
                    acc
                })
                .collect()
        })
        .collect()
}

/// An expansion into normal form that passed its budget.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TooLarge {
    /// The terms formed when it stopped (just past the budget).
    pub spent: u64,
}

/// τ by Newton–Euler on the robot's geometry with the given link parameters and drives (the
/// robot's own in `tau_newton_euler`, base parameters in `base_newton_euler.rs`). Without the Coriolis
/// terms the velocities are zero in the recursion, but friction still sees q̇.
pub(crate) fn tau_with(
    robot: &Robot,
    links: &[crate::spatial::LinkInertia<Expr>],
    drives: &[crate::model::instance::Drive<Expr>],
    base: Option<crate::spatial::LinkInertia<Expr>>,
    options: Options,
) -> Vec<Expr> {
    let sym =
        |v: Vec<crate::expr::Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
    let (q, qd_all, qdd) = (sym(robot.q()), sym(robot.qd()), sym(robot.qdd()));
    let qd = if options.coriolis {
        qd_all.clone()
    } else {
        vec![Expr::zero(); robot.dof()]
    };
    let mut chain = robot.instance();
    if chain.base.is_some() {
        chain.base = base;
    }
    let split = newton_euler::Split::new(&chain, &q, &qd, &qdd);
    let trig = <Expr as crate::scalar::Trig>::cos_sin(&split.q);
    let mut tau = newton_euler::rnea(&chain, links, drives, &split.state(&trig), Terms::ALL);
    if !options.coriolis {
        let o = robot.base_dof();
        let rates = chain.joint_rates(&qd_all[o..]);
        let friction = drives
            .iter()
            .zip(&rates)
            .map(|(d, v)| d.friction(v))
            .collect();
        for (t, f) in tau[o..].iter_mut().zip(chain.gather(friction, 0)) {
            *t += f;
        }
    }
    tau
}

/// The model evaluated at one state: B, C, g and τ as numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct NumericModel {
    pub mass_matrix: Vec<Vec<f64>>,
    pub coriolis_matrix: Vec<Vec<f64>>,
    pub gravity: Vec<f64>,
    pub tau: Vec<f64>,
}

impl Dynamics {
    /// Evaluates every entry; `values` must give the joint variables and the file's symbols.
    pub fn eval(&self, values: &[(Symbol, f64)]) -> Result<NumericModel, Unbound> {
        let mut ev = Evaluator::new(values.iter().copied());
        let mat = |m: &Vec<Vec<Expr>>, ev: &mut Evaluator| -> Result<Vec<Vec<f64>>, Unbound> {
            m.iter()
                .map(|r| r.iter().map(|e| ev.eval(*e)).collect())
                .collect()
        };
        let mass_matrix = mat(&self.mass_matrix, &mut ev)?;
        let coriolis_matrix = mat(&self.coriolis_matrix, &mut ev)?;
        let gravity = self
            .gravity
            .iter()
            .map(|e| ev.eval(*e))
            .collect::<Result<_, _>>()?;
        let tau = self
            .tau
            .iter()
            .map(|e| ev.eval(*e))
            .collect::<Result<_, _>>()?;
        Ok(NumericModel {
            mass_matrix,
            coriolis_matrix,
            gravity,
            tau,
        })
    }
}

/// Values for the joint variables of `robot` at (q, q̇, q̈).
pub fn state_values(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<(Symbol, f64)> {
    let mut v = Vec::with_capacity(3 * q.len());
    for (syms, vals) in [(robot.q(), q), (robot.qd(), qd), (robot.qdd(), qdd)] {
        v.extend(syms.into_iter().zip(vals.iter().copied()));
    }
    v
}
