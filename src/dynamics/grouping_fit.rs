//! The grouping of the standard parameters for a geometry with symbols when the closed form is
//! out of reach (symbolic lengths beside generic twist angles: the closed form's coefficients
//! are then of high degree in the angles' sines and cosines).
//!
//! The numeric angles stay numbers; the coefficients λ are polynomials in the geometry's symbols
//! (and in the sine and cosine of an angle that holds one), or ratios of them. Y_std's numeric
//! grouping (`numeric_grouping.rs`) is found at random values of the symbols, and each λ fitted
//! by least squares over the monomials of the lowest total degree that reproduces every sample
//! (as a polynomial, else as a ratio of two). Its coefficients become exact decimals of their
//! f64 values, so that Y·Π = τ holds to rounding at any value of the symbols, and the model says
//! that its grouping is numeric.

use super::numeric_grouping::{exact, sampled_dependencies, Lcg, NumericGroupingError, Sampled};
use super::regressor::Param;
use super::Options;
use crate::expr::{free_symbols, Evaluator, Expr, Symbol};
use crate::linalg::relations::{monomial_expr, monomials, Constants, Dependencies};
use crate::model::Robot;
use nalgebra::{DMatrix, DVector, Dyn, SVD};
use rustc_hash::FxHashMap;

/// The largest total degree of a fitted coefficient.
const MAX_DEGREE: u32 = 6;

/// The most samples of the geometry one fit may use (twice its monomials, plus two).
const MAX_SAMPLES: usize = 600;

/// A fit is accepted when it reproduces every sample to this, relative to the sample (or to a
/// thousandth of the largest, for a sample near a zero of λ).
const FIT_TOLERANCE: f64 = 1e-8;

/// The samples beyond the unknowns of a ratio fit, that check it.
const CHECKS: usize = 6;

/// A fitted coefficient within this (relative) of a simple fraction becomes it.
const SNAP: f64 = 1e-11;

/// A monomial's term below this, relative to the largest sample of its λ, is rounding.
const NEGLIGIBLE: f64 = 1e-12;

/// The dependencies among the columns of Y_std with every λ a polynomial, or a ratio of two, in
/// `variables`: the geometry's symbols, and its constant angles that hold a symbol (numeric
/// angles are numbers here).
pub fn fitted_dependencies(
    geometry: &Robot,
    params: &[Param],
    options: Options,
    variables: &Constants,
) -> Result<Dependencies, NumericGroupingError> {
    let symbols = free_symbols(
        variables
            .symbols
            .iter()
            .map(|s| Expr::symbol(*s))
            .chain(variables.angles.iter().copied()),
    );
    let mut rng = Lcg(0x9E3779B97F4A7C15);
    let mut draw = || sample(geometry, params, options, variables, &symbols, &mut rng);
    let first = draw()?;
    let pivots = first.1.pivots.clone();
    let mut samples = vec![first];
    // Every (dependent column, pivot) pair with a non-zero λ at a degree-0 sample, and its fit
    // once found.
    let mut open: Vec<(usize, usize)> = Vec::new();
    let mut fits: FxHashMap<(usize, usize), (u32, Fit, f64)> = FxHashMap::default();
    for degree in 0..=MAX_DEGREE {
        let monos = monomials(variables, degree);
        let needed = 2 * monos.len() + CHECKS;
        if needed > MAX_SAMPLES {
            break;
        }
        let mut tries = 0;
        while samples.len() < needed {
            tries += 1;
            if tries > 4 * needed {
                return Err(NumericGroupingError::SpecialPoints);
            }
            let s = draw()?;
            // A special value of the symbols, where some base column vanishes, is skipped.
            if s.1.pivots == pivots {
                samples.push(s);
            }
        }
        let used = &samples[..needed];
        if degree == 0 {
            open = (0..pivots.len())
                .flat_map(|k| first_relations(used).map(move |d| (d, k)))
                .filter(|&(d, k)| used.iter().any(|s| lambda_of(&s.1, d, k) != 0.0))
                .collect();
        }
        let a = DMatrix::from_fn(needed, monos.len(), |i, m| value(&monos[m], &used[i].0));
        let solver = a.clone().svd(true, true);
        open.retain(|&(d, k)| {
            let b = DVector::from_iterator(needed, used.iter().map(|s| lambda_of(&s.1, d, k)));
            let scale = b.amax();
            let fit = polynomial_fit(&a, &solver, &b).or_else(|| ratio_fit(&a, &b));
            let Some(fit) = fit else {
                return true;
            };
            fits.insert((d, k), (degree, fit, scale));
            false
        });
        if open.is_empty() {
            return Ok(dependencies(&pivots, &samples, &fits, variables));
        }
    }
    Err(NumericGroupingError::NoFit {
        max_degree: MAX_DEGREE,
    })
}

/// A fitted coefficient: N, or N/D, as coefficients over the monomials of its degree.
enum Fit {
    Polynomial(Vec<f64>),
    Ratio {
        numerator: Vec<f64>,
        denominator: Vec<f64>,
    },
}

/// λ = N(κ) at every sample (`a` holds the monomials' values, `b` the samples of λ).
fn polynomial_fit(a: &DMatrix<f64>, solver: &SVD<f64, Dyn, Dyn>, b: &DVector<f64>) -> Option<Fit> {
    let theta = solver.solve(b, 1e-14).ok()?;
    let fitted = a * &theta;
    let fits = (0..b.len()).all(|i| reproduces(fitted[i], b, i));
    fits.then(|| Fit::Polynomial(theta.iter().copied().collect()))
}

/// Whether `value` is sample i of λ to the tolerance (false for NaN).
fn reproduces(value: f64, b: &DVector<f64>, i: usize) -> bool {
    (value - b[i]).abs() <= FIT_TOLERANCE * b[i].abs().max(1e-3 * b.amax())
}

/// λ = N(κ)/D(κ) at every sample: (N, D) spans the null space of [diag(λ)·A | −A] (its columns
/// scaled to unit length, so that the smallest singular vector is the relation), with D's
/// largest coefficient 1. A coefficient like 1/cos²(α) of a symbolic twist α needs it.
fn ratio_fit(a: &DMatrix<f64>, b: &DVector<f64>) -> Option<Fit> {
    let (rows, w) = (a.nrows(), a.ncols());
    let mut m = DMatrix::from_fn(rows, 2 * w, |i, j| {
        if j < w {
            b[i] * a[(i, j)]
        } else {
            -a[(i, j - w)]
        }
    });
    let norms: Vec<f64> = m.column_iter().map(|c| c.norm()).collect();
    for (j, n) in norms.iter().enumerate() {
        if *n > 0.0 {
            m.column_mut(j).scale_mut(1.0 / n);
        }
    }
    let svd = m.svd(false, true);
    let v_t = svd.v_t?;
    let smallest = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|x, y| x.1.total_cmp(y.1))?
        .0;
    let x: Vec<f64> = (0..2 * w)
        .map(|j| {
            if norms[j] > 0.0 {
                v_t[(smallest, j)] / norms[j]
            } else {
                0.0
            }
        })
        .collect();
    let lead = x[..w]
        .iter()
        .copied()
        .max_by(|p, q| p.abs().total_cmp(&q.abs()))?;
    if lead == 0.0 {
        return None;
    }
    let (denominator, numerator): (Vec<f64>, Vec<f64>) = (
        x[..w].iter().map(|c| c / lead).collect(),
        x[w..].iter().map(|c| c / lead).collect(),
    );
    let at = |coef: &[f64], i: usize| -> f64 { (0..w).map(|j| coef[j] * a[(i, j)]).sum() };
    let largest = (0..rows)
        .map(|i| at(&denominator, i).abs())
        .fold(0.0, f64::max);
    for i in 0..rows {
        let den = at(&denominator, i);
        // A sample at a pole of λ tells nothing; it is too close to check.
        if den.abs() < 1e-9 * largest {
            continue;
        }
        if !reproduces(at(&numerator, i) / den, b, i) {
            return None;
        }
    }
    Some(Fit::Ratio {
        numerator,
        denominator,
    })
}

/// The values of the variables' atoms (each symbol, then cos and sin of each angle) at random
/// values of `symbols`, and the numeric grouping there.
fn sample(
    geometry: &Robot,
    params: &[Param],
    options: Options,
    variables: &Constants,
    symbols: &[Symbol],
    rng: &mut Lcg,
) -> Result<(Vec<f64>, Sampled), NumericGroupingError> {
    // A symbol inside an angle anywhere on the circle; any other of either sign and of a robot's
    // size, away from 0 (where a length's columns vanish): the fit then holds well beyond.
    let in_angle = free_symbols(variables.angles.iter().copied());
    let values: Vec<(Symbol, f64)> = symbols
        .iter()
        .map(|s| {
            let x = if in_angle.contains(s) {
                rng.uniform(std::f64::consts::PI)
            } else {
                let m = rng.uniform(1.0);
                m.signum() * (0.3 + 1.2 * m.abs())
            };
            (*s, x)
        })
        .collect();
    let chain =
        geometry
            .instance_f64(&values)
            .map_err(|u| NumericGroupingError::SymbolicGeometry {
                symbol: u.0.to_string(),
            })?;
    let mut ev = Evaluator::new(values.iter().copied());
    let mut atoms = Vec::new();
    for s in &variables.symbols {
        atoms.push(values.iter().find(|(v, _)| v == s).map_or(0.0, |(_, x)| *x));
    }
    for angle in &variables.angles {
        let unbound = |u: crate::expr::Unbound| NumericGroupingError::SymbolicGeometry {
            symbol: u.0.to_string(),
        };
        atoms.push(ev.eval(angle.cos()).map_err(unbound)?);
        atoms.push(ev.eval(angle.sin()).map_err(unbound)?);
    }
    Ok((
        atoms,
        sampled_dependencies(geometry, &chain, params, options)?,
    ))
}

fn first_relations(samples: &[(Vec<f64>, Sampled)]) -> impl Iterator<Item = usize> + '_ {
    samples[0].1.relations.iter().map(|(d, _)| *d)
}

/// λ_dk at one sample (0 for a column with no relation there).
fn lambda_of(s: &Sampled, d: usize, k: usize) -> f64 {
    s.relations
        .iter()
        .find(|(c, _)| *c == d)
        .and_then(|(_, l)| l.get(k).copied())
        .unwrap_or(0.0)
}

/// A monomial (exponents over the atoms, as `monomials` orders them) at the atoms' values.
fn value(m: &[u32], atoms: &[f64]) -> f64 {
    m.iter()
        .zip(atoms)
        .map(|(e, x)| x.powi(*e as i32))
        .product()
}

/// The fitted λs as expressions: each coefficient an exact decimal, negligible terms left out.
fn dependencies(
    pivots: &[usize],
    samples: &[(Vec<f64>, Sampled)],
    fits: &FxHashMap<(usize, usize), (u32, Fit, f64)>,
    variables: &Constants,
) -> Dependencies {
    let relations = first_relations(samples)
        .map(|d| {
            let mut terms = Vec::new();
            for (k, &b) in pivots.iter().enumerate() {
                let Some((degree, fit, scale)) = fits.get(&(d, k)) else {
                    continue;
                };
                let monos = monomials(variables, *degree);
                let largest = |m: &[u32]| -> f64 {
                    samples
                        .iter()
                        .map(|s| value(m, &s.0).abs())
                        .fold(0.0, f64::max)
                };
                // A term below `NEGLIGIBLE` of `size` at every sample is rounding.
                let poly = |coef: &[f64], size: f64| -> Expr {
                    Expr::linear(
                        monos
                            .iter()
                            .zip(coef)
                            .filter(|(m, c)| c.abs() * largest(m) > NEGLIGIBLE * size)
                            .map(|(m, c)| (monomial_expr(m, variables), exact(*c, SNAP)))
                            .collect::<Vec<_>>(),
                    )
                };
                let lambda = match fit {
                    Fit::Polynomial(theta) => poly(theta, *scale),
                    Fit::Ratio {
                        numerator,
                        denominator,
                    } => {
                        // D's largest coefficient is 1: its terms are measured against that.
                        let den = poly(denominator, 1.0);
                        let num = poly(numerator, *scale * den_size(denominator, &monos, &largest));
                        num / den
                    }
                };
                if !lambda.is_zero() {
                    terms.push((b, lambda));
                }
            }
            (d, terms)
        })
        .collect();
    Dependencies {
        pivots: pivots.to_vec(),
        relations,
    }
}

/// The largest |D| over the samples can reach, bounded by its terms: N = λ·D is measured
/// against λ's scale times it.
fn den_size(denominator: &[f64], monos: &[Vec<u32>], largest: &impl Fn(&[u32]) -> f64) -> f64 {
    monos
        .iter()
        .zip(denominator)
        .map(|(m, c)| c.abs() * largest(m))
        .fold(0.0, f64::max)
}
