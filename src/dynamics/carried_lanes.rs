//! Wrenches carried from their joints' frames to the root four at a time, as a 4-lane program
//! (`lanes.rs`): the engine of the Coriolis matrix's and ∂τ's lane forms (`coriolis_lanes.rs`,
//! `rnea_derivatives.rs`).
//!
//! In the pair recursions (Echeandía–Wensing's C, Singh–Russell–Wensing's ∂τ/∂q) every wrench
//! that passes from joint frame k to its parent's goes through the same transform, so the
//! wrenches of joints on one path can travel together, four to a vector, from the frame of the
//! vector's first (deepest) joint to the root, each joint's wrenches joining in its own frame. In
//! each frame the vector is read ([`Reading`]: S_kᵀ w, or a dot product with a vector of the
//! frame), once per reading, and each lane's readings go to output entries. A vector's components
//! are linear combinations, with scalar coefficients, of earlier vectors; the generated code
//! computes each with one vector operation per term, about a quarter of the scalar operations of
//! carrying each wrench on its own. The transports are the scalar recursion's generic code, run
//! on [`Lane`].

use super::coriolis::Setup;
use super::lanes::{Lane, LaneDef, LaneEntry, LaneProgram};
use crate::scalar::Scalar;
use crate::spatial::{dot, Spatial};
use std::cell::RefCell;

/// How a wrench w in joint frame k is read.
pub(crate) enum Reading<S> {
    /// m · S_kᵀ w, the component along the joint's axis times a whole number.
    Along(i64),
    /// cᵀ w with a vector c of frame k.
    Dot(Spatial<S>),
}

/// (reading r, row, col): output entry (row, col) += reading r of a carried wrench.
pub(crate) type Place = (usize, usize, usize);

/// What to carry and what it gives.
pub(crate) struct Carry<'a, S> {
    /// Each joint's parent.
    pub parents: Vec<Option<usize>>,
    /// (joint, wrench in its joint's frame), in lane order: four consecutive items share a
    /// vector, carried from the first one's frame to the root, and the others' joints are on
    /// that path, each after the ones before it (they join the vector in their frames).
    pub items: Vec<(usize, Spatial<S>)>,
    /// `readings[r][k]`: reading r in frame k.
    pub readings: Vec<Vec<Reading<S>>>,
    /// What item m gives in frame k.
    pub place: &'a dyn Fn(usize, usize) -> Vec<Place>,
}

impl<S: Scalar> Carry<'_, S> {
    /// Reading r of w in frame k, S lifted into T.
    fn read<T: Scalar>(
        &self,
        setup: &Setup<S>,
        r: usize,
        k: usize,
        w: &Spatial<T>,
        lift: &dyn Fn(&S) -> T,
    ) -> T {
        match &self.readings[r][k] {
            Reading::Along(1) => setup.along(k, w),
            Reading::Along(m) => T::from_i64(*m) * setup.along(k, w),
            Reading::Dot(c) => {
                let lifted = |v: &[S; 3]| v.clone().map(|e| lift(&e));
                let terms = [dot(&lifted(&c.0), &w.0), dot(&lifted(&c.1), &w.1)];
                T::sum(terms.into_iter().filter(|e| !e.is_exact_zero()).collect())
            }
        }
    }
}

fn add_to<S: Scalar>(entry: &mut S, value: S) {
    *entry = S::sum(
        [entry.clone(), value]
            .into_iter()
            .filter(|e| !e.is_exact_zero())
            .collect(),
    );
}

/// The items carried to the root: the full vectors as a lane program, the items left
/// over (fewer than four) as scalars added into `scalar`; `None` if there is no full vector or
/// the carried arithmetic left the linear combinations (it does not for a chain's transforms).
/// `bind` names the scalar intermediates, as in [`super::coriolis::coriolis_matrix_with`].
pub(crate) fn carry_in_lanes<S: Scalar>(
    setup: &Setup<S>,
    carry: &Carry<S>,
    scalar: &mut [Vec<S>],
    bind: &dyn Fn(&S) -> S,
) -> Option<LaneProgram<S>> {
    // Only full vectors: a lane that no entry reads may hold anything (the compiler may leave
    // it undefined), and arithmetic on a garbage subnormal is slow.
    let bundles_len = carry.items.len() / 4;
    if bundles_len == 0 {
        return None;
    }
    carry_left_over(setup, carry, 4 * bundles_len, scalar, bind);
    let mut recorder = Recorder {
        defs: RefCell::new(Vec::new()),
        entries: Vec::new(),
        invalid: false,
        bind,
    };
    // Bundle by bundle (each one's chain of transports is independent of the others'), from the
    // frame of its first joint to the root.
    for b in 0..bundles_len {
        recorder.bundle(setup, carry, b, scalar);
    }
    if recorder.invalid {
        return None;
    }
    let mut entries = recorder.entries;
    entries.sort_by_key(|e| (e.row, e.col));
    Some(LaneProgram {
        defs: recorder.defs.into_inner(),
        entries,
    })
}

/// The items from `first` on, each carried on its own in scalars, their readings added into
/// `scalar`.
fn carry_left_over<S: Scalar>(
    setup: &Setup<S>,
    carry: &Carry<S>,
    first: usize,
    scalar: &mut [Vec<S>],
    bind: &dyn Fn(&S) -> S,
) {
    let same = |e: &S| e.clone();
    for (m, (i, wrench)) in carry.items.iter().enumerate().skip(first) {
        let (mut w, mut k) = (wrench.clone(), *i);
        while let Some(p) = carry.parents[k] {
            w = setup.carry(k, &w, bind);
            for (r, row, col) in (carry.place)(m, p) {
                let value = carry.read(setup, r, p, &w, &same);
                add_to(&mut scalar[row][col], value);
            }
            k = p;
        }
    }
}

/// The program under construction: its vectors and the entries that read their lanes.
struct Recorder<'b, S> {
    defs: RefCell<Vec<LaneDef<S>>>,
    entries: Vec<LaneEntry>,
    /// Set when the carried arithmetic left the linear combinations.
    invalid: bool,
    bind: &'b dyn Fn(&S) -> S,
}

fn unit<S: Scalar>(c: &S) -> bool {
    (c.clone() - S::one()).is_exact_zero()
}

impl<S: Scalar> Recorder<'_, S> {
    fn push(&self, d: LaneDef<S>) -> usize {
        let mut defs = self.defs.borrow_mut();
        defs.push(d);
        defs.len() - 1
    }

    /// A vector named, unless it already is one named vector, or its negation.
    fn bind_lane(&self, l: Lane<S>) -> Lane<S> {
        match l {
            Lane::Scalar(s) => Lane::Scalar((self.bind)(&s)),
            Lane::Vector(t) => match t.as_slice() {
                [] => Lane::Vector(t),
                [(Some(_), c)] if unit(c) || unit(&-c.clone()) => Lane::Vector(t),
                _ => Lane::Vector(vec![(Some(self.push(LaneDef::Lin(t))), S::one())]),
            },
            Lane::Invalid => Lane::Invalid,
        }
    }

    /// Bundle b (items 4b to 4b + 3) carried from its first joint's frame to the root.
    fn bundle(&mut self, setup: &Setup<S>, carry: &Carry<S>, b: usize, scalar: &mut [Vec<S>]) {
        let lanes = 4 * b..4 * b + 4;
        let empty = || Lane::Vector(Vec::new());
        let mut bundle: Spatial<Lane<S>> =
            ([empty(), empty(), empty()], [empty(), empty(), empty()]);
        let lift = |s: &S| Lane::Scalar(s.clone());
        let mut joined = [false; 4];
        let mut k = carry.items[4 * b].0;
        while let Some(p) = carry.parents[k] {
            // Joint k's wrenches join their lanes, in frame k.
            let joining: Vec<usize> = lanes.clone().filter(|&m| carry.items[m].0 == k).collect();
            for &m in &joining {
                joined[m - 4 * b] = true;
            }
            self.join(&mut bundle, carry, b, &joining);
            // The bundle's wrenches (of joint k and those below it) go to the parent's frame p
            // and are read there.
            let bind6 = |w: Spatial<Lane<S>>| {
                (
                    w.0.map(|e| self.bind_lane(e)),
                    w.1.map(|e| self.bind_lane(e)),
                )
            };
            bundle = setup.to_parent(k, &bundle, &bind6, &lift);
            let places: Vec<(usize, Vec<Place>)> = lanes
                .clone()
                .filter(|&m| joined[m - 4 * b])
                .map(|m| (m - 4 * b, (carry.place)(m, p)))
                .collect();
            let mut wanted: Vec<usize> = places
                .iter()
                .flat_map(|(_, p)| p.iter().map(|&(r, _, _)| r))
                .collect();
            wanted.sort_unstable();
            wanted.dedup();
            // Each reading bound once per frame: the entries take lanes of the same vectors.
            let read: Vec<(usize, Lane<S>)> = wanted
                .into_iter()
                .map(|r| (r, self.bind_lane(carry.read(setup, r, p, &bundle, &lift))))
                .collect();
            for (lane, place) in places {
                for (r, row, col) in place {
                    let v = &read.iter().find(|(q, _)| *q == r).expect("read").1;
                    self.extract(v, lane, (row, col), scalar);
                }
            }
            k = p;
        }
    }

    /// The wrenches of items `joining` (of bundle b) packed into the bundle's components.
    fn join(&self, bundle: &mut Spatial<Lane<S>>, carry: &Carry<S>, b: usize, joining: &[usize]) {
        if joining.is_empty() {
            return;
        }
        for comp in 0..6 {
            let value = |w: &Spatial<S>| match comp {
                0..3 => w.0[comp].clone(),
                _ => w.1[comp - 3].clone(),
            };
            let mut pack: [S; 4] = std::array::from_fn(|_| S::zero());
            for &m in joining {
                pack[m - 4 * b] = value(&carry.items[m].1);
            }
            if pack.iter().all(|e| e.is_exact_zero()) {
                continue;
            }
            let joined = Lane::Vector(vec![(Some(self.push(LaneDef::Pack(pack))), S::one())]);
            let slot = match comp {
                0..3 => &mut bundle.0[comp],
                _ => &mut bundle.1[comp - 3],
            };
            *slot = slot.clone() + joined;
        }
    }

    /// Entry (row, col) reads lane `lane` of `v`, which is bound (one named vector, or its
    /// negation); a scalar is added into `scalar`.
    fn extract(
        &mut self,
        v: &Lane<S>,
        lane: usize,
        (row, col): (usize, usize),
        scalar: &mut [Vec<S>],
    ) {
        let (d, negated) = match v {
            Lane::Scalar(s) => {
                scalar[row][col] = scalar[row][col].clone() + s.clone();
                return;
            }
            Lane::Vector(t) => match t.as_slice() {
                [] => return,
                [(Some(d), c)] => (*d, !unit(c)),
                _ => {
                    self.invalid = true;
                    return;
                }
            },
            Lane::Invalid => {
                self.invalid = true;
                return;
            }
        };
        match self
            .entries
            .iter_mut()
            .find(|e| e.row == row && e.col == col)
        {
            Some(e) => e.terms.push((d, lane, negated)),
            None => self.entries.push(LaneEntry {
                row,
                col,
                terms: vec![(d, lane, negated)],
            }),
        }
    }
}

/// The tests' numeric chain of an example robot (its symbols bound to `values`) and a
/// reproducible source of numbers in [−1, 1), for the lane forms built on this engine.
#[cfg(test)]
pub(crate) mod testing {
    use crate::model::instance::Instance;

    pub(crate) fn numeric_chain(path: &str, values: &[(&str, f64)]) -> Instance<f64> {
        let robot = crate::model::load_file(std::path::Path::new(path)).expect("example robot");
        let values: Vec<(crate::expr::Symbol, f64)> = values
            .iter()
            .map(|(s, v)| (crate::expr::Symbol::new(s), *v))
            .collect();
        robot.instance_f64(&values).expect("numeric robot")
    }

    pub(crate) fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }
}
