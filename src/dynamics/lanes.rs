//! The 4-lane vector arithmetic the carried-wrench recursions record (`carried_lanes.rs`): the
//! [`Lane`] scalar (a scalar the same in every lane, or a linear combination with scalar
//! coefficients of the program's 4-lane vectors), the recorded [`LaneProgram`] (its vectors and
//! the output entries that read their lanes) and [`LaneProgram::evaluate`], which runs it on any
//! scalar (the tests' oracle).

use crate::scalar::Scalar;
use std::ops::{Add, Mul, Neg, Sub};

/// Σ coefficient · vector: `Some(d)` is the program's vector d, `None` the all-ones vector.
pub type Terms<S> = Vec<(Option<usize>, S)>;

/// A scalar (the same in every lane) or a 4-lane vector, as a linear combination of the
/// program's vectors. Multiplying two vectors is outside the carried arithmetic: `Invalid`.
#[derive(Clone, Debug)]
pub enum Lane<S> {
    Scalar(S),
    Vector(Terms<S>),
    Invalid,
}

fn merge<S: Scalar>(mut a: Terms<S>, b: Terms<S>) -> Terms<S> {
    for (key, coefficient) in b {
        match a.iter().position(|(k, _)| *k == key) {
            Some(p) => {
                let sum = a[p].1.clone() + coefficient;
                if sum.is_exact_zero() {
                    a.remove(p);
                } else {
                    a[p].1 = sum;
                }
            }
            None => a.push((key, coefficient)),
        }
    }
    a
}

fn scaled<S: Scalar>(t: Terms<S>, s: &S) -> Terms<S> {
    if s.is_exact_zero() {
        return Vec::new();
    }
    t.into_iter().map(|(k, c)| (k, c * s.clone())).collect()
}

impl<S: Scalar> Add for Lane<S> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        match (self, o) {
            (Lane::Scalar(a), Lane::Scalar(b)) => Lane::Scalar(a + b),
            (Lane::Vector(a), Lane::Vector(b)) => Lane::Vector(merge(a, b)),
            (Lane::Scalar(s), Lane::Vector(v)) | (Lane::Vector(v), Lane::Scalar(s)) => {
                if s.is_exact_zero() {
                    Lane::Vector(v)
                } else {
                    Lane::Vector(merge(v, vec![(None, s)]))
                }
            }
            _ => Lane::Invalid,
        }
    }
}

impl<S: Scalar> Neg for Lane<S> {
    type Output = Self;
    fn neg(self) -> Self {
        match self {
            Lane::Scalar(a) => Lane::Scalar(-a),
            Lane::Vector(t) => Lane::Vector(t.into_iter().map(|(k, c)| (k, -c)).collect()),
            Lane::Invalid => Lane::Invalid,
        }
    }
}

impl<S: Scalar> Sub for Lane<S> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        self + (-o)
    }
}

impl<S: Scalar> Mul for Lane<S> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        match (self, o) {
            (Lane::Scalar(a), Lane::Scalar(b)) => Lane::Scalar(a * b),
            (Lane::Scalar(s), Lane::Vector(v)) | (Lane::Vector(v), Lane::Scalar(s)) => {
                Lane::Vector(scaled(v, &s))
            }
            _ => Lane::Invalid,
        }
    }
}

impl<S: Scalar> Scalar for Lane<S> {
    fn zero() -> Self {
        Lane::Scalar(S::zero())
    }
    fn one() -> Self {
        Lane::Scalar(S::one())
    }
    fn from_i64(n: i64) -> Self {
        Lane::Scalar(S::from_i64(n))
    }
    fn sign(&self) -> Self {
        match self {
            Lane::Scalar(a) => Lane::Scalar(a.sign()),
            _ => Lane::Invalid,
        }
    }
    fn is_exact_zero(&self) -> bool {
        match self {
            Lane::Scalar(a) => a.is_exact_zero(),
            Lane::Vector(t) => t.is_empty(),
            Lane::Invalid => false,
        }
    }
    fn half(&self) -> Self {
        match self {
            Lane::Scalar(a) => Lane::Scalar(a.half()),
            Lane::Vector(t) => Lane::Vector(t.iter().map(|(k, c)| (*k, c.half())).collect()),
            Lane::Invalid => Lane::Invalid,
        }
    }
}

/// One vector of the program.
#[derive(Clone, Debug)]
pub enum LaneDef<S> {
    /// Four scalars.
    Pack([S; 4]),
    /// A linear combination of earlier vectors.
    Lin(Terms<S>),
}

/// Output entry (row, col) += Σ ± lane l of vector d, over `terms` (d, l, negated).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LaneEntry {
    pub row: usize,
    pub col: usize,
    pub terms: Vec<(usize, usize, bool)>,
}

/// A quantity in vector form: its scalar part (the entries outside the vectors, row-major rows)
/// and the program whose entries add to it.
pub type LaneForm<S> = (Vec<Vec<S>>, LaneProgram<S>);

/// The vectors, in order (each refers to earlier ones only), and the entries they give.
#[derive(Clone, Debug)]
pub struct LaneProgram<S> {
    pub defs: Vec<LaneDef<S>>,
    pub entries: Vec<LaneEntry>,
}

impl<S: Scalar> LaneProgram<S> {
    /// The output: `scalar` plus the program's entries, computed lane by lane in S.
    pub fn evaluate(&self, scalar: &[Vec<S>]) -> Vec<Vec<S>> {
        let mut values: Vec<[S; 4]> = Vec::with_capacity(self.defs.len());
        for def in &self.defs {
            let v = match def {
                LaneDef::Pack(x) => x.clone(),
                LaneDef::Lin(terms) => std::array::from_fn(|l| {
                    S::sum(
                        terms
                            .iter()
                            .map(|(k, c)| match k {
                                Some(d) => c.clone() * values[*d][l].clone(),
                                None => c.clone(),
                            })
                            .collect(),
                    )
                }),
            };
            values.push(v);
        }
        let mut c = scalar.to_vec();
        for e in &self.entries {
            let mut items = vec![c[e.row][e.col].clone()];
            items.extend(e.terms.iter().map(|&(d, l, negated)| match negated {
                false => values[d][l].clone(),
                true => -values[d][l].clone(),
            }));
            c[e.row][e.col] = S::sum(items.into_iter().filter(|x| !x.is_exact_zero()).collect());
        }
        c
    }
}
