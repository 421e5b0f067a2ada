//! The scalar the algorithms are generic over: the symbolic [`Expr`] or `f64`.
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
    fn sin(&self) -> Self;
    fn cos(&self) -> Self;
    /// sign(x): -1, 0 or 1.
    fn sign(&self) -> Self;
    fn is_exact_zero(&self) -> bool;
    /// Σ items (the symbolic instance builds one flat sum instead of a chain of additions).
    fn sum(items: Vec<Self>) -> Self {
        items
            .into_iter()
            .reduce(|a, b| a + b)
            .unwrap_or_else(Self::zero)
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
    fn sin(&self) -> Self {
        Expr::sin(*self)
    }
    fn cos(&self) -> Self {
        Expr::cos(*self)
    }
    fn sign(&self) -> Self {
        Expr::sign(*self)
    }
    fn is_exact_zero(&self) -> bool {
        self.is_zero()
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
    fn sin(&self) -> Self {
        f64::sin(*self)
    }
    fn cos(&self) -> Self {
        f64::cos(*self)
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
}
