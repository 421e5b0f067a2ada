//! The pairs of the recursive Coriolis matrix (`coriolis.rs`) carried four wrenches at a time.
//!
//! Every wrench that passes from joint frame k to frame k − 1 goes through the same transform, so
//! the wrenches f1_i, f3_i and X_i of all joints i ≥ k can travel together, four to a vector
//! (lanes f1, f3, X of joint n − 1, f1 of joint n − 2, …; a vector from its first joint's frame
//! down to frame 0, each joint's wrenches joining in its own frame). A vector's components are
//! linear combinations, with scalar coefficients, of earlier vectors ([`Lane`]); the generated
//! code computes each with one vector operation per term, about a quarter of the scalar
//! operations of carrying each wrench on its own. The program
//! ([`LaneProgram`]) is built by the same generic transport code as the scalar recursion, on the
//! [`Lane`] scalar, and [`LaneProgram::evaluate`] runs it on any scalar (the tests' oracle).

use super::coriolis::Setup;
use super::newton_euler::State;
use crate::model::instance::Instance;
use crate::scalar::Scalar;
use crate::spatial::Spatial;
use std::cell::RefCell;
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

/// C(q, q̇) entry (row, col) += Σ ± lane l of vector d, over `terms` (d, l, negated).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LaneEntry {
    pub row: usize,
    pub col: usize,
    pub terms: Vec<(usize, usize, bool)>,
}

/// The vectors, in order (each refers to earlier ones only), and the entries they give.
#[derive(Clone, Debug)]
pub struct LaneProgram<S> {
    pub defs: Vec<LaneDef<S>>,
    pub entries: Vec<LaneEntry>,
}

impl<S: Scalar> LaneProgram<S> {
    /// C = `scalar` + the program's entries, computed lane by lane in S.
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

/// Which of a joint's three carried wrenches.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Carried {
    F1,
    F3,
    X,
}

/// C(q, q̇) as a scalar part (the diagonal, the wrenches left over from full vectors, anything
/// uniform across lanes) plus a lane program for the pairs k < i; `None` for fewer than four
/// carried wrenches (two joints) or if the carried arithmetic left the linear combinations (it
/// does not for the transforms of a chain), and for a tree: the lanes carry the wrenches of
/// consecutive joints through one transform, which only a serial chain shares. `bind` names the
/// scalar intermediates, as in [`super::coriolis::coriolis_matrix_with`].
pub fn coriolis_lanes<S: Scalar>(
    chain: &Instance<S>,
    x: &State<S>,
    bind: &dyn Fn(&S) -> S,
) -> Option<(Vec<Vec<S>>, LaneProgram<S>)> {
    if !chain.is_serial() {
        return None;
    }
    let n = chain.joints.len();
    let setup = Setup::new(chain, x, bind);
    let defs: RefCell<Vec<LaneDef<S>>> = RefCell::new(Vec::new());
    let push = |d: LaneDef<S>| {
        let mut defs = defs.borrow_mut();
        defs.push(d);
        defs.len() - 1
    };
    let unit = |c: &S| (c.clone() - S::one()).is_exact_zero();
    // A vector is named unless it already is one named vector, or its negation.
    let bind_lane = |l: Lane<S>| match l {
        Lane::Scalar(s) => Lane::Scalar(bind(&s)),
        Lane::Vector(t) => match t.as_slice() {
            [] => Lane::Vector(t),
            [(Some(_), c)] if unit(c) || unit(&-c.clone()) => Lane::Vector(t),
            _ => Lane::Vector(vec![(Some(push(LaneDef::Lin(t))), S::one())]),
        },
        Lane::Invalid => Lane::Invalid,
    };
    let bind6 = |w: Spatial<Lane<S>>| (w.0.map(&bind_lane), w.1.map(&bind_lane));
    let lift = |s: &S| Lane::Scalar(s.clone());
    let mut scalar = vec![vec![S::zero(); n]; n];
    for (i, row) in scalar.iter_mut().enumerate() {
        row[i] = setup.along(i, &setup.wrenches[i][0]);
    }
    // Lane order: f1, f3, X of joint n − 1, then of n − 2, …, of 1 (joint 0's stay in frame 0).
    let items: Vec<(usize, Carried)> = (1..n)
        .rev()
        .flat_map(|i| [(i, Carried::F1), (i, Carried::F3), (i, Carried::X)])
        .collect();
    // Only full vectors: a lane that no entry reads may hold anything (the compiler may leave
    // it undefined), and arithmetic on a garbage subnormal is slow. The wrenches left over (at
    // most three, of joint 1: the shortest chains) are carried as scalars.
    let bundles_len = items.len() / 4;
    if bundles_len == 0 {
        return None;
    }
    let same = |e: &S| e.clone();
    for &(i, which) in &items[4 * bundles_len..] {
        let mut w = setup.wrenches[i][which as usize].clone();
        for k in (1..=i).rev() {
            w = setup.carry(k, &w, bind);
            let (row, col, value) = match which {
                Carried::F1 => (k - 1, i, setup.along(k - 1, &w)),
                Carried::F3 => (i, k - 1, setup.along(k - 1, &w)),
                Carried::X => (i, k - 1, setup.sdot_dot(k - 1, &w, &same)),
            };
            scalar[row][col] = S::sum(
                [scalar[row][col].clone(), value]
                    .into_iter()
                    .filter(|e| !e.is_exact_zero())
                    .collect(),
            );
        }
    }
    let empty = || Lane::Vector(Vec::new());
    let mut bundles: Vec<Spatial<Lane<S>>> = (0..bundles_len)
        .map(|_| ([empty(), empty(), empty()], [empty(), empty(), empty()]))
        .collect();
    let mut entries: Vec<LaneEntry> = Vec::new();
    let mut invalid = false;
    // An entry reads lane `lane` of `v`, which is bound (one named vector, or its negation).
    let mut extract = |v: &Lane<S>, lane: usize, row: usize, col: usize, scalar: &mut [Vec<S>]| {
        let (d, negated) = match v {
            Lane::Scalar(s) => {
                scalar[row][col] = scalar[row][col].clone() + s.clone();
                return;
            }
            Lane::Vector(t) => match t.as_slice() {
                [] => return,
                [(Some(d), c)] => (*d, !unit(c)),
                _ => {
                    invalid = true;
                    return;
                }
            },
            Lane::Invalid => {
                invalid = true;
                return;
            }
        };
        match entries.iter_mut().find(|e| e.row == row && e.col == col) {
            Some(e) => e.terms.push((d, lane, negated)),
            None => entries.push(LaneEntry {
                row,
                col,
                terms: vec![(d, lane, negated)],
            }),
        }
    };
    // Bundle by bundle (each one's chain of transports is independent of the others'), from the
    // frame of its first joint down to frame 0.
    for (b, bundle) in bundles.iter_mut().enumerate() {
        let first = items[4 * b].0;
        for k in (1..=first).rev() {
            // Joint k's wrenches join their lanes, in frame k.
            let lanes: Vec<(usize, usize)> = (0..4)
                .filter_map(|l| match items.get(4 * b + l) {
                    Some(&(owner, which)) if owner == k => Some((l, which as usize)),
                    _ => None,
                })
                .collect();
            for comp in 0..6 {
                if lanes.is_empty() {
                    break;
                }
                let value = |w: &Spatial<S>| match comp {
                    0..3 => w.0[comp].clone(),
                    _ => w.1[comp - 3].clone(),
                };
                let mut pack: [S; 4] = std::array::from_fn(|_| S::zero());
                for &(l, which) in &lanes {
                    pack[l] = value(&setup.wrenches[k][which]);
                }
                if pack.iter().all(|e| e.is_exact_zero()) {
                    continue;
                }
                let joined = Lane::Vector(vec![(Some(push(LaneDef::Pack(pack))), S::one())]);
                let slot = match comp {
                    0..3 => &mut bundle.0[comp],
                    _ => &mut bundle.1[comp - 3],
                };
                *slot = slot.clone() + joined;
            }
            // The bundle's wrenches (of joints ≥ k) go to frame k − 1, and give c_{k−1,i} and
            // c_{i,k−1}.
            let live = 3 * (n - k);
            *bundle = setup.to_parent(k, bundle, &bind6, &lift);
            // Each read once per level, bound: the entries take lanes of the same vectors.
            let along = bind_lane(setup.along(k - 1, bundle));
            let has_x = (0..4).any(|l| 4 * b + l < live && items[4 * b + l].1 == Carried::X);
            let sdot = if has_x {
                bind_lane(setup.sdot_dot(k - 1, bundle, &lift))
            } else {
                Lane::Vector(Vec::new())
            };
            for l in (0..4).filter(|l| 4 * b + l < live) {
                let (i, which) = items[4 * b + l];
                match which {
                    Carried::F1 => extract(&along, l, k - 1, i, &mut scalar),
                    Carried::F3 => extract(&along, l, i, k - 1, &mut scalar),
                    Carried::X => extract(&sdot, l, i, k - 1, &mut scalar),
                }
            }
        }
    }
    if invalid {
        return None;
    }
    entries.sort_by_key(|e| (e.row, e.col));
    Some((
        scalar,
        LaneProgram {
            defs: defs.into_inner(),
            entries,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::coriolis::coriolis_matrix;

    fn check(path: &str, values: &[(&str, f64)]) {
        let robot = crate::model::load_file(std::path::Path::new(path)).expect("example robot");
        let values: Vec<(crate::expr::Symbol, f64)> = values
            .iter()
            .map(|(s, v)| (crate::expr::Symbol::new(s), *v))
            .collect();
        let chain = robot.instance_f64(&values).expect("numeric robot");
        let n = robot.dof();
        let mut seed = 7u64;
        let mut r = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..5 {
            let q: Vec<f64> = (0..n).map(|_| r() * 3.0).collect();
            let qd: Vec<f64> = (0..n).map(|_| r() * 2.0).collect();
            let trig: Vec<(f64, f64)> = q.iter().map(|x| (x.cos(), x.sin())).collect();
            let zero = vec![0.0; n];
            let state = State {
                q: &q,
                trig: &trig,
                qd: &qd,
                qdd: &zero,
                base: None,
            };
            let want = coriolis_matrix(&chain, &state);
            let Some((scalar, program)) = coriolis_lanes(&chain, &state, &|e: &f64| *e) else {
                // Two joints carry three wrenches: no full vector.
                assert_eq!(n, 2, "{path}: no lane program");
                return;
            };
            let got = program.evaluate(&scalar);
            for i in 0..n {
                for j in 0..n {
                    assert!(
                        (got[i][j] - want[i][j]).abs() <= 1e-12 * (1.0 + want[i][j].abs()),
                        "{path} c_{i}{j}: {} against {}",
                        got[i][j],
                        want[i][j]
                    );
                }
            }
        }
    }

    #[test]
    fn lanes_match_the_recursion_on_the_examples() {
        let pr_arm = [
            ("g", 9.81),
            ("a1", 0.4),
            ("m1", 2.0),
            ("m2", 1.5),
            ("l2", 0.7),
            ("I2", 0.3),
        ];
        for (robot, values) in [("pr_arm", &pr_arm[..]), ("puma560", &[]), ("panda", &[])] {
            let path = format!("{}/examples/{robot}.toml", env!("CARGO_MANIFEST_DIR"));
            check(&path, values);
        }
    }
}
