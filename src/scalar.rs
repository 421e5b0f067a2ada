//! The scalar the algorithms are generic over: the symbolic [`Expr`], `f64`, or residues modulo a
//! prime (`crate::linalg::modular::Fp`).
//!
//! One algorithm, two instances: the f64 one is an independent numeric oracle for the symbolic one.

use crate::expr::Expr;
use std::fmt::Debug;
use std::ops::{Add, Mul, Neg, Sub};

pub trait Scalar:
    Clone + Debug + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    fn zero() -> Self;
    fn one() -> Self;
    fn from_i64(n: i64) -> Self;
    /// sign(x): -1, 0 or 1.
    fn sign(&self) -> Self;
    fn is_exact_zero(&self) -> bool;
    /// self / 2 (exact in every instance).
    fn half(&self) -> Self;
    /// Σ items (the symbolic instance builds one flat sum instead of a chain of additions).
    fn sum(items: Vec<Self>) -> Self {
        items
            .into_iter()
            .reduce(|a, b| a + b)
            .unwrap_or_else(Self::zero)
    }
}

/// Scalars with sine and cosine (the symbolic and the floating-point ones; residues have none, so
/// the algorithms also take precomputed (cos, sin) pairs).
pub trait Trig: Scalar {
    fn sin(&self) -> Self;
    fn cos(&self) -> Self;
    /// (cos q, sin q) for each joint value.
    fn cos_sin(q: &[Self]) -> Vec<(Self, Self)> {
        q.iter().map(|x| (x.cos(), x.sin())).collect()
    }
}

impl Trig for Expr {
    fn sin(&self) -> Self {
        Expr::sin(*self)
    }
    fn cos(&self) -> Self {
        Expr::cos(*self)
    }
}

impl Trig for f64 {
    fn sin(&self) -> Self {
        f64::sin(*self)
    }
    fn cos(&self) -> Self {
        f64::cos(*self)
    }
}

impl Scalar for Expr {
    fn zero() -> Self {
        Expr::zero()
    }
    fn one() -> Self {
        Expr::one()
    }
    fn from_i64(n: i64) -> Self {
        Expr::int(n)
    }
    fn sign(&self) -> Self {
        Expr::sign(*self)
    }
    fn is_exact_zero(&self) -> bool {
        self.is_zero()
    }
    fn half(&self) -> Self {
        self.scale(&crate::expr::Rational::new(1, 2))
    }
    fn sum(items: Vec<Self>) -> Self {
        Expr::add_all(items)
    }
}

impl Scalar for f64 {
    fn zero() -> Self {
        0.0
    }
    fn one() -> Self {
        1.0
    }
    fn from_i64(n: i64) -> Self {
        n as f64
    }
    fn sign(&self) -> Self {
        if *self > 0.0 {
            1.0
        } else if *self < 0.0 {
            -1.0
        } else {
            0.0
        }
    }
    fn is_exact_zero(&self) -> bool {
        *self == 0.0
    }
    fn half(&self) -> Self {
        0.5 * self
    }
}
