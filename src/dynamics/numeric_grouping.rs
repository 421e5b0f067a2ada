//! The grouping of the standard parameters when the exact one is out of reach: a robot whose
//! geometry is all numbers but whose grouping coefficients are not low-degree rational functions
//! of the sines and cosines of its angles (five or more generic twist angles, as a URDF with tilted
//! axes gives).
//!
//! Y_std is sampled in f64 at random states; its base columns are found in column order (the
//! order the exact method uses) by Gram–Schmidt with a relative tolerance, and every other column
//! as a least-squares combination of them. The coefficients become exact decimals of their f64
//! values (snapped to a nearby fraction with a small denominator, or to 0, when within rounding),
//! so that the rest of the pipeline is unchanged; Y·Π = τ then holds to rounding, not exactly,
//! and the model says so ([`Grouping::Numeric`]).

use super::newton_euler::Split;
use super::regressor::{standard_regressor, Param};
use super::Options;
use crate::expr::{Expr, Rational};
use crate::linalg::relations::Dependencies;
use crate::model::instance::Instance;
use crate::model::Robot;
use crate::scalar::Trig;
use nalgebra::{DMatrix, DVector};

/// What the printed model says of a numeric grouping.
pub const NUMERIC_GROUPING_NOTE: &str = "the grouping coefficients of Pi are numeric: out of reach in closed form for these angles, found from f64 samples; Y*Pi = tau to rounding";

/// How the grouping coefficients of the base parameters were found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Grouping {
    /// In closed form: Y·Π = τ exactly.
    Exact,
    /// From f64 samples (of a numeric geometry, or fitted in the symbols of one with symbols):
    /// Y·Π = τ to rounding.
    Numeric,
}

/// A column whose part outside the span of the earlier base columns is below this, relative to
/// its norm, depends on them.
const RANK_TOLERANCE: f64 = 1e-9;

/// Below this, relative to the largest column, a column or a residual is rounding.
const ROUNDING: f64 = 1e-11;

/// Why the numeric grouping cannot be made.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum NumericGroupingError {
    #[error("the geometry has the symbol `{symbol}`: no numeric grouping")]
    SymbolicGeometry { symbol: String },
    /// nalgebra's SVD refused the least-squares solve.
    #[error("the least-squares solve failed: {reason}")]
    Svd { reason: &'static str },
    #[error("the regressor of {robot} is not finite at a random state: a constant of the model is beyond the range of f64")]
    NotFinite { robot: String },
    /// The base columns changed at most random values of the geometry's symbols.
    #[error("the base columns change with the values of the geometry's symbols")]
    SpecialPoints,
    /// Some grouping coefficient is not a ratio of polynomials of at most this degree in the
    /// symbols.
    #[error("the grouping coefficients are not ratios of polynomials of degree at most {max_degree} in the geometry's symbols")]
    NoFit { max_degree: u32 },
}

/// The dependencies among the columns of Y_std for a geometry whose constants are all numbers;
/// an error when one is a symbol (`grouping_fit` covers that case).
pub fn numeric_dependencies(
    geometry: &Robot,
    params: &[Param],
    options: Options,
) -> Result<Dependencies, NumericGroupingError> {
    let chain = geometry
        .instance_f64(&[])
        .map_err(|u| NumericGroupingError::SymbolicGeometry {
            symbol: u.0.to_string(),
        })?;
    let sampled = sampled_dependencies(geometry, &chain, params, options)?;
    let relations = sampled
        .relations
        .iter()
        .map(|(d, lambda)| {
            let terms = sampled
                .pivots
                .iter()
                .zip(lambda)
                .filter(|(_, l)| **l != 0.0)
                .map(|(b, l)| (*b, Expr::num(exact(*l, SNAP))))
                .collect();
            (*d, terms)
        })
        .collect();
    Ok(Dependencies {
        pivots: sampled.pivots,
        relations,
    })
}

/// The base columns of Y_std at one numeric geometry, and every other column's coefficients.
pub(super) struct Sampled {
    pub pivots: Vec<usize>,
    /// (dependent column d, λ_dk for every pivot k), with 0 where the term is below rounding.
    pub relations: Vec<(usize, Vec<f64>)>,
}

/// Y_std of `chain` (the numeric instance of `geometry`) sampled in f64 at random states; its base
/// columns in column order, and every other column as a least-squares combination of them.
pub(super) fn sampled_dependencies(
    geometry: &Robot,
    chain: &Instance<f64>,
    params: &[Param],
    options: Options,
) -> Result<Sampled, NumericGroupingError> {
    let (n, nq) = (geometry.dof(), geometry.nq());
    let ncols = params.len();
    let mut rng = Lcg(0x5DEECE66D);
    let states = (3 * ncols).div_ceil(n) + 4;
    let mut rows: Vec<Vec<f64>> = Vec::with_capacity(states * n);
    for _ in 0..states {
        let mut draw =
            |k: usize, scale: f64| -> Vec<f64> { (0..k).map(|_| rng.uniform(scale)).collect() };
        let (q, mut qd, qdd) = (draw(nq, 3.0), draw(n, 2.0), draw(n, 2.0));
        // Some joints at rest, so that sgn(q̇)² is told apart from a constant.
        for v in qd.iter_mut() {
            if rng.next().is_multiple_of(4) {
                *v = 0.0;
            }
        }
        let split = Split::new(chain, &q, &qd, &qdd);
        let trig = f64::cos_sin(&split.q);
        let x = split.state(&trig);
        rows.extend(standard_regressor(chain, params, &x, options.coriolis));
    }
    let y = DMatrix::from_fn(rows.len(), ncols, |i, j| rows[i][j]);
    if y.iter().any(|x| !x.is_finite()) {
        return Err(NumericGroupingError::NotFinite {
            robot: geometry.name.clone(),
        });
    }
    let (pivots, basis) = base_columns(&y);
    let largest = (0..ncols).map(|c| y.column(c).norm()).fold(0.0, f64::max);
    if pivots.is_empty() {
        // Every column is zero: no base parameter (a robot that nothing moves).
        let relations = (0..ncols).map(|d| (d, Vec::new())).collect();
        return Ok(Sampled { pivots, relations });
    }
    let a = DMatrix::from_fn(y.nrows(), pivots.len(), |i, k| y[(i, pivots[k])]);
    let solver = a.clone().svd(true, true);
    let mut relations = Vec::new();
    for d in (0..ncols).filter(|d| !pivots.contains(d)) {
        let column: DVector<f64> = y.column(d).into_owned();
        let norm = column.norm();
        let mut lambda = vec![0.0; pivots.len()];
        if norm > ROUNDING * largest && !basis.is_empty() {
            let solve = |b: &DVector<f64>| {
                solver
                    .solve(b, 1e-14)
                    .map_err(|reason| NumericGroupingError::Svd { reason })
            };
            // One step of iterative refinement: the SVD's own solution can be off by 1e-10 of
            // the column, a residual ten thousand times rounding (tests/graph.rs, legged robot
            // 12: Y·Π − τ was 4e-9 with a well-conditioned base, cond 250).
            let first = solve(&column)?;
            let solved = &first + solve(&(&column - &a * &first))?;
            for (k, &b) in pivots.iter().enumerate() {
                // The size of λ's contribution relative to the column it rebuilds.
                let weight = solved[k].abs() * y.column(b).norm() / norm;
                if weight > RANK_TOLERANCE {
                    lambda[k] = solved[k];
                }
            }
        }
        relations.push((d, lambda));
    }
    Ok(Sampled { pivots, relations })
}

/// The base columns of `y` in column order, and an orthonormal basis of their span. A column
/// is zero when it is at the rounding level of the largest one (a coefficient that is exactly
/// zero comes out as 1e-17 in f64), and independent when its part outside the earlier columns'
/// span is above the tolerance relative to itself and above rounding relative to the largest.
fn base_columns(y: &DMatrix<f64>) -> (Vec<usize>, Vec<DVector<f64>>) {
    let (mut pivots, mut basis): (Vec<usize>, Vec<DVector<f64>>) = (Vec::new(), Vec::new());
    let largest = (0..y.ncols())
        .map(|c| y.column(c).norm())
        .fold(0.0, f64::max);
    for c in 0..y.ncols() {
        let column: DVector<f64> = y.column(c).into_owned();
        let norm = column.norm();
        if norm <= ROUNDING * largest {
            continue;
        }
        let mut r = column.clone();
        for _ in 0..2 {
            for e in &basis {
                let along = e.dot(&r);
                r -= e * along;
            }
        }
        let rest = r.norm();
        if rest > RANK_TOLERANCE * norm && rest > ROUNDING * largest {
            pivots.push(c);
            basis.push(r / rest);
        }
    }
    (pivots, basis)
}

/// How close, relative to max(|x|, 1), a sampled coefficient x must be to a simple fraction to
/// become it.
const SNAP: f64 = 1e-12;

/// `x` as an exact rational: a fraction with a denominator up to 12 when within `tolerance`
/// (relative to max(|x|, 1)) of it, else the shortest decimal that reads back as `x`.
pub(super) fn exact(x: f64, tolerance: f64) -> Rational {
    for d in 1..=12_i64 {
        let k = (x * d as f64).round();
        if (x - k / d as f64).abs() <= tolerance * x.abs().max(1.0) && k.abs() < 1e15 {
            return Rational::new(k as i64, d);
        }
    }
    Rational::from_f64_decimal(x).expect("a finite coefficient")
}

/// A small deterministic generator, so that the same robot gives the same grouping.
pub(super) struct Lcg(pub u64);

impl Grouping {
    /// `"exact"` or `"numeric"`, as JSON says it.
    pub fn name(self) -> &'static str {
        match self {
            Grouping::Exact => "exact",
            Grouping::Numeric => "numeric",
        }
    }
}

impl Lcg {
    pub fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0 >> 11
    }
    /// Uniform in [−scale, scale].
    pub fn uniform(&mut self, scale: f64) -> f64 {
        scale * (2.0 * (self.next() as f64 / (1u64 << 53) as f64) - 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coefficients_become_simple_fractions_or_shortest_decimals() {
        assert_eq!(exact(0.5, SNAP), Rational::new(1, 2));
        assert_eq!(exact(-2.0 / 3.0 + 1e-15, SNAP), Rational::new(-2, 3));
        assert_eq!(exact(0.0, SNAP), Rational::int(0));
        let x = 1.1_f64.sin();
        assert_eq!(
            exact(x, SNAP),
            Rational::from_f64_decimal(x).expect("finite")
        );
    }

    #[test]
    fn base_columns_are_the_first_independent_ones() {
        // c2 = 2·c0, c3 = 0, c4 independent.
        let y = DMatrix::from_row_slice(
            4,
            5,
            &[
                1.0, 0.0, 2.0, 0.0, 1.0, //
                0.0, 1.0, 0.0, 0.0, 1.0, //
                1.0, 1.0, 2.0, 0.0, 0.0, //
                2.0, 0.0, 4.0, 0.0, 3.0,
            ],
        );
        assert_eq!(base_columns(&y).0, vec![0, 1, 4]);
    }
}
