//! The dynamic model τ = B(q)q̈ + C(q,q̇)q̇ + F_v q̇ + F_c sgn(q̇) + g(q), derived symbolically.
//!
//! `lagrange.rs` gives B, C and g by the seed's Jacobian method; `newton_euler.rs` gives τ by the
//! recursive Newton–Euler algorithm, generic over the scalar, and serves as the numeric oracle.

pub mod lagrange;
pub mod newton_euler;

use crate::expr::{Evaluator, Expr, Normalizer, Symbol, Unbound};
use crate::kinematics::forward_kinematics;
use crate::model::Robot;
pub use newton_euler::{inverse_dynamics, mass_matrix_rnea, Terms};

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
        let chain = robot.chain();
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
        let friction: Vec<Expr> = chain
            .joints
            .iter()
            .zip(&qd)
            .map(|(j, v)| {
                let s = v.sign();
                Expr::add_all([j.fv * *v, j.fc_odd * s, j.fc_even * s * s])
            })
            .collect();
        let tau = (0..n)
            .map(|i| {
                let mut t: Vec<Expr> = (0..n).map(|j| b[i][j] * qdd[j]).collect();
                t.extend((0..n).map(|j| c[i][j] * qd[j]));
                t.push(g[i]);
                t.push(friction[i]);
                Expr::add_all(t)
            })
            .collect();
        Dynamics { dof: n, mass_matrix: b, coriolis_matrix: c, gravity: g, friction, tau, options }
    }

    /// τ by the recursive Newton–Euler algorithm on the symbolic chain.
    pub fn tau_newton_euler(robot: &Robot, options: Options) -> Vec<Expr> {
        let chain = robot.chain();
        let sym = |v: Vec<crate::expr::Symbol>| -> Vec<Expr> { v.into_iter().map(Expr::symbol).collect() };
        let (q, qdd) = (sym(robot.q()), sym(robot.qdd()));
        let qd = if options.coriolis { sym(robot.qd()) } else { vec![Expr::zero(); robot.dof()] };
        let mut tau = inverse_dynamics(&chain, &q, &qd, &qdd, Terms::ALL);
        if !options.coriolis {
            // Friction depends on q̇ even when the Coriolis terms are dropped.
            let qd = sym(robot.qd());
            for (i, j) in chain.joints.iter().enumerate() {
                let s = qd[i].sign();
                tau[i] = Expr::add_all([tau[i], j.fv * qd[i], j.fc_odd * s, j.fc_even * s * s]);
            }
        }
        tau
    }

    /// Every entry expanded into the polynomial normal form (sin² + cos² = 1 applied).
    pub fn normal_form(&self) -> Dynamics {
        let mut nf = Normalizer::new();
        let mut mat = |m: &Vec<Vec<Expr>>| -> Vec<Vec<Expr>> {
            m.iter().map(|r| r.iter().map(|e| nf.normalize(*e)).collect()).collect()
        };
        let b = mat(&self.mass_matrix);
        let c = mat(&self.coriolis_matrix);
        let mut vecn = |v: &Vec<Expr>| -> Vec<Expr> { v.iter().map(|e| nf.normalize(*e)).collect() };
        Dynamics {
            dof: self.dof,
            mass_matrix: b,
            coriolis_matrix: c,
            gravity: vecn(&self.gravity),
            friction: vecn(&self.friction),
            tau: vecn(&self.tau),
            options: self.options,
        }
    }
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
            m.iter().map(|r| r.iter().map(|e| ev.eval(*e)).collect()).collect()
        };
        let mass_matrix = mat(&self.mass_matrix, &mut ev)?;
        let coriolis_matrix = mat(&self.coriolis_matrix, &mut ev)?;
        let gravity = self.gravity.iter().map(|e| ev.eval(*e)).collect::<Result<_, _>>()?;
        let tau = self.tau.iter().map(|e| ev.eval(*e)).collect::<Result<_, _>>()?;
        Ok(NumericModel { mass_matrix, coriolis_matrix, gravity, tau })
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
