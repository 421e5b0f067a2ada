//! Exact linear dependencies among the columns of a matrix whose entries are polynomials in some
//! constants κ (symbols, and sin/cos of constant angles).
//!
//! The matrix is sampled at random points modulo a 62-bit prime (angles at points of the unit
//! circle, so sin² + cos² = 1 holds) and row-reduced: the pivot columns are a basis, and the
//! reduced form gives each other column as a combination of them. When κ is not empty the
//! coefficients λ are rational functions of κ: they are found at enough points and interpolated (total
//! degree 0 to 6) as ratios N/D of polynomials. Residues from several primes are combined (Chinese remaindering) and turned
//! back into rationals; the result is accepted once one more prime leaves it unchanged. A false
//! relation would need every random point to be a root of some non-zero polynomial.

use crate::expr::{Expr, Rational, Symbol};
use crate::linalg::modular::{crt, primes, reconstruct, with_prime, Fp, ModError, ModPoint};
use rustc_hash::FxHashMap;

/// The constants the entries may depend on.
#[derive(Clone, Debug, Default)]
pub struct Constants {
    pub symbols: Vec<Symbol>,
    /// Constant angles whose sin and cos appear.
    pub angles: Vec<Expr>,
}

impl Constants {
    pub fn is_empty(&self) -> bool {
        self.symbols.is_empty() && self.angles.is_empty()
    }
}

/// Pivot columns, and every other column as a combination of them.
#[derive(Clone, Debug)]
pub struct Dependencies {
    pub pivots: Vec<usize>,
    /// (dependent column d, [(pivot column b, λ_db)]) with col_d = Σ λ_db col_b, λ ≠ 0.
    pub relations: Vec<(usize, Vec<(usize, Expr)>)>,
}

/// A small deterministic generator of values modulo the thread's prime.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x2545F4914F6CDD1D)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    /// A number drawn uniformly from [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn value(&mut self) -> Fp {
        Fp::new(self.next_u64())
    }
    /// (cos, sin) = ((1 − t²)/(1 + t²), 2t/(1 + t²)) at a random t.
    pub fn angle(&mut self) -> (Fp, Fp) {
        loop {
            let t = self.value();
            let one = Fp(1);
            if let Some(inv) = (one + t * t).inv() {
                return ((one - t * t) * inv, (t + t) * inv);
            }
        }
    }
}

/// Row-reduces in place; returns the pivot columns.
pub fn rref(m: &mut [Vec<Fp>], ncols: usize) -> Vec<usize> {
    let mut pivots = Vec::new();
    let mut r = 0;
    for col in 0..ncols {
        if r == m.len() {
            break;
        }
        let Some(p) = (r..m.len()).find(|&i| m[i][col].0 != 0) else {
            continue;
        };
        m.swap(r, p);
        let inv = m[r][col].inv().expect("non-zero pivot");
        for x in m[r].iter_mut() {
            *x = *x * inv;
        }
        let pivot_row = m[r].clone();
        for (i, row) in m.iter_mut().enumerate() {
            if i == r || row[col].0 == 0 {
                continue;
            }
            let f = row[col];
            for (x, p) in row.iter_mut().zip(&pivot_row) {
                if p.0 != 0 {
                    *x = *x - f * *p;
                }
            }
        }
        pivots.push(col);
        r += 1;
    }
    pivots
}

fn constants_point(c: &Constants, rng: &mut Rng) -> ModPoint {
    let mut p = ModPoint::default();
    for s in &c.symbols {
        p.symbols.insert(*s, rng.value());
    }
    for a in &c.angles {
        p.trig.insert(*a, rng.angle());
    }
    p
}

/// Pivots and coef[d][k], the coefficient of pivot k in column d, from the reduced matrix.
fn reduce_at(mut m: Vec<Vec<Fp>>, ncols: usize) -> (Vec<usize>, Vec<Vec<Fp>>) {
    let pivots = rref(&mut m, ncols);
    let coef = (0..ncols)
        .map(|d| (0..pivots.len()).map(|k| m[k][d]).collect())
        .collect();
    (pivots, coef)
}

/// Monomials in the constants of total degree ≤ `degree`: exponents per symbol, then (cos, sin)
/// per angle with sin's exponent at most 1 (sin² = 1 − cos²).
pub(crate) fn monomials(c: &Constants, degree: u32) -> Vec<Vec<u32>> {
    let vars = c.symbols.len() + 2 * c.angles.len();
    let mut out = vec![vec![]];
    for v in 0..vars {
        let is_sin = v >= c.symbols.len() && (v - c.symbols.len()) % 2 == 1;
        let mut next = Vec::new();
        for m in &out {
            let left = degree - m.iter().sum::<u32>();
            for e in 0..=(if is_sin { left.min(1) } else { left }) {
                let mut m2 = m.clone();
                m2.push(e);
                next.push(m2);
            }
        }
        out = next;
    }
    out
}

fn monomial_value(m: &[u32], c: &Constants, p: &ModPoint) -> Fp {
    let mut acc = Fp(1);
    for (i, s) in c.symbols.iter().enumerate() {
        acc = acc * p.symbols[s].pow(m[i] as u64);
    }
    for (k, a) in c.angles.iter().enumerate() {
        let (cos, sin) = p.trig[a];
        let base = c.symbols.len() + 2 * k;
        acc = acc * cos.pow(m[base] as u64) * sin.pow(m[base + 1] as u64);
    }
    acc
}

pub(crate) fn monomial_expr(m: &[u32], c: &Constants) -> Expr {
    let mut f: Vec<Expr> = c
        .symbols
        .iter()
        .enumerate()
        .map(|(i, s)| Expr::symbol(*s).powi(m[i] as i64))
        .collect();
    for (k, a) in c.angles.iter().enumerate() {
        let base = c.symbols.len() + 2 * k;
        f.push(a.cos().powi(m[base] as i64));
        f.push(a.sin().powi(m[base + 1] as i64));
    }
    Expr::mul_all(f)
}

/// The largest total degree tried for the numerator and the denominator of a coefficient.
const MAX_DEGREE: u32 = 6;

/// What one prime gives: the pivots and, for each non-zero coefficient λ_dk (dependent column d,
/// pivot k), the degree bound and the residues of [D's coefficients, N's coefficients] over the
/// monomials of that degree, with λ = N/D and D's first non-zero coefficient 1.
struct Residues {
    pivots: Vec<usize>,
    values: FxHashMap<(usize, usize), (u32, Vec<Fp>)>,
}

/// The fraction N/D of degree ≤ `monos` through the points (κ_m, λ_m), if the kernel of
/// D(κ_m)·λ_m − N(κ_m) = 0 is not trivial.
fn fraction(
    monos: &[Vec<u32>],
    constants: &Constants,
    points: &[ModPoint],
    lambda: &[Fp],
) -> Option<Vec<Fp>> {
    let w = monos.len();
    let mut sys: Vec<Vec<Fp>> = points
        .iter()
        .zip(lambda)
        .map(|(p, l)| {
            let mu: Vec<Fp> = monos
                .iter()
                .map(|m| monomial_value(m, constants, p))
                .collect();
            mu.iter()
                .map(|x| *x * *l)
                .chain(mu.iter().map(|x| -*x))
                .collect()
        })
        .collect();
    let piv = rref(&mut sys, 2 * w);
    let free = (0..2 * w).find(|c| !piv.contains(c))?;
    let mut x = vec![Fp(0); 2 * w];
    x[free] = Fp(1);
    for (r, &c) in piv.iter().enumerate() {
        x[c] = -sys[r][free];
    }
    let lead = x[..w].iter().find(|v| v.0 != 0)?.inv()?;
    Some(x.into_iter().map(|v| v * lead).collect())
}

/// One prime's run.
fn run_prime(
    ncols: usize,
    budget: Budget,
    constants: &Constants,
    rng: &mut Rng,
    sample: &mut impl FnMut(&ModPoint, &mut Rng) -> Result<Vec<Vec<Fp>>, ModError>,
) -> Result<Option<Residues>, RelationError> {
    let first = constants_point(constants, rng);
    let (pivots, coef) = reduce_at(sample(&first, rng)?, ncols);
    let pairs: Vec<(usize, usize)> = (0..ncols)
        .filter(|d| !pivots.contains(d))
        .flat_map(|d| (0..pivots.len()).map(move |k| (d, k)))
        .collect();
    if constants.is_empty() {
        let values = pairs
            .iter()
            .filter(|&&(d, k)| coef[d][k].0 != 0)
            .map(|&(d, k)| ((d, k), (0, vec![Fp(1), coef[d][k]])))
            .collect();
        return Ok(Some(Residues { pivots, values }));
    }
    let (mut points, mut coefs) = (vec![first], vec![coef]);
    let mut values = FxHashMap::default();
    let mut open: Vec<(usize, usize)> = Vec::new();
    let mut work = 0.0;
    for deg in 0..=MAX_DEGREE {
        let monos = monomials(constants, deg);
        let needed = 2 * monos.len() + 2;
        if needed > budget.points {
            break;
        }
        let mut tries = 0;
        while points.len() < needed {
            tries += 1;
            if tries > 4 * needed {
                return Ok(None); // too many special points: an unlucky prime
            }
            let p = constants_point(constants, rng);
            let (pv, cv) = reduce_at(sample(&p, rng)?, ncols);
            if pv == pivots {
                points.push(p);
                coefs.push(cv);
            }
        }
        if deg == 0 {
            open = pairs
                .iter()
                .copied()
                .filter(|&(d, k)| coefs.iter().any(|cv| cv[d][k].0 != 0))
                .collect();
        }
        // Each open λ's fit reduces a `needed` × 2w matrix.
        work += (open.len() * needed) as f64 * (2 * monos.len()).pow(2) as f64;
        if work > budget.work {
            break;
        }
        open.retain(|&(d, k)| {
            let lambda: Vec<Fp> = coefs[..needed].iter().map(|cv| cv[d][k]).collect();
            match fraction(&monos, constants, &points[..needed], &lambda) {
                Some(x) => {
                    values.insert((d, k), (deg, x));
                    false
                }
                None => true,
            }
        });
        if open.is_empty() {
            return Ok(Some(Residues { pivots, values }));
        }
    }
    Err(RelationError::NoRationalForm {
        max_degree: MAX_DEGREE,
    })
}

/// Why the exact relations were not found.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum RelationError {
    /// Some coefficient is not a ratio of polynomials of at most this degree in the constants
    /// (within the points allowed).
    #[error("could not find the grouping relations as ratios of polynomials of degree at most {max_degree} in the constants")]
    NoRationalForm { max_degree: u32 },
    /// The rational reconstructions changed up to the last prime.
    #[error("the grouping coefficients did not settle over {primes} primes")]
    Unsettled { primes: usize },
    /// The matrix could not be sampled modulo a prime.
    #[error("cannot sample exactly: {0}")]
    Sample(#[from] ModError),
}

/// The primes tried before giving up.
const PRIMES: usize = 24;

/// Finds the dependencies among `ncols` columns; `sample(point, rng)` gives the matrix (rows of
/// `ncols` residues) with the constants at `point`, sampling whatever else it needs from `rng`.
pub fn find_dependencies(
    ncols: usize,
    constants: &Constants,
    seed: u64,
    sample: impl FnMut(&ModPoint, &mut Rng) -> Result<Vec<Vec<Fp>>, ModError>,
) -> Result<Dependencies, RelationError> {
    find_dependencies_within(ncols, constants, seed, Budget::WHOLE, sample)
}

/// How far the search for a closed form goes before it gives up.
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    /// The most sample points one fit may need (twice its monomials, plus two).
    pub points: usize,
    /// The most work one prime's fits may take, in entries of the matrices they reduce (about
    /// 6 ns each): at degree d, the open coefficients × the points × (2 × the monomials)².
    pub work: f64,
}

impl Budget {
    /// As far as the closed form can go.
    pub const WHOLE: Budget = Budget {
        points: 800,
        work: f64::INFINITY,
    };
}

/// As [`find_dependencies`], giving up once the next fit would pass the budget (for a caller
/// with another way to go on).
pub fn find_dependencies_within(
    ncols: usize,
    constants: &Constants,
    seed: u64,
    budget: Budget,
    mut sample: impl FnMut(&ModPoint, &mut Rng) -> Result<Vec<Vec<Fp>>, ModError>,
) -> Result<Dependencies, RelationError> {
    let mut runs: Vec<(u64, Residues)> = Vec::new();
    let mut previous: Option<FxHashMap<(usize, usize), Vec<Rational>>> = None;
    for (i, p) in primes(PRIMES).into_iter().enumerate() {
        let mut rng = Rng::new(seed.wrapping_add((i as u64).wrapping_mul(0x9E3779B97F4A7C15)));
        let Some(run) = with_prime(p, || {
            run_prime(ncols, budget, constants, &mut rng, &mut sample)
        })?
        else {
            continue;
        };
        if let Some((_, first)) = runs.first() {
            let same_shape = first.pivots == run.pivots
                && first.values.len() == run.values.len()
                && first
                    .values
                    .iter()
                    .all(|(k, (deg, _))| run.values.get(k).is_some_and(|(d2, _)| d2 == deg));
            if !same_shape {
                continue; // an unlucky prime
            }
        }
        runs.push((p, run));
        let moduli: Vec<u64> = runs.iter().map(|(p, _)| *p).collect();
        let rebuild = |key: &(usize, usize), len: usize| -> Option<Vec<Rational>> {
            (0..len)
                .map(|m| {
                    let residues: Vec<u64> =
                        runs.iter().map(|(_, r)| r.values[key].1[m].0).collect();
                    let (x, modulus) = crt(&residues, &moduli);
                    reconstruct(&x, &modulus)
                })
                .collect()
        };
        let now: Option<FxHashMap<(usize, usize), Vec<Rational>>> = runs[0]
            .1
            .values
            .iter()
            .map(|(key, (_, v))| rebuild(key, v.len()).map(|r| (*key, r)))
            .collect();
        let Some(now) = now else { continue };
        if previous.as_ref() != Some(&now) {
            previous = Some(now);
            continue;
        }
        let first = &runs[0].1;
        return Ok(Dependencies {
            pivots: first.pivots.clone(),
            relations: relations(ncols, constants, first, &now),
        });
    }
    Err(RelationError::Unsettled { primes: PRIMES })
}

/// Each non-pivot column's relation to the pivot columns: λ = numerator / denominator, the
/// polynomials in the constants whose coefficients `now` holds (per (column, pivot)), `first`'s
/// degrees.
fn relations(
    ncols: usize,
    constants: &Constants,
    first: &Residues,
    now: &FxHashMap<(usize, usize), Vec<Rational>>,
) -> Vec<(usize, Vec<(usize, Expr)>)> {
    let mut relations = Vec::new();
    for d in (0..ncols).filter(|d| !first.pivots.contains(d)) {
        let mut terms = Vec::new();
        for (k, &b) in first.pivots.iter().enumerate() {
            let Some((deg, _)) = first.values.get(&(d, k)) else {
                continue;
            };
            let monos = monomials(constants, *deg);
            let c = &now[&(d, k)];
            let poly = |part: &[Rational]| -> Expr {
                Expr::linear(
                    monos
                        .iter()
                        .zip(part)
                        .map(|(m, c)| (monomial_expr(m, constants), c.clone()))
                        .collect::<Vec<_>>(),
                )
            };
            let (den, num) = (poly(&c[..monos.len()]), poly(&c[monos.len()..]));
            let lambda = if den.is_one() { num } else { num / den };
            if !lambda.is_zero() {
                terms.push((b, lambda));
            }
        }
        relations.push((d, terms));
    }
    relations
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse;
    use crate::linalg::modular::ModEvaluator;

    /// `rows` rows of the columns at random x and y, with the constants at `p`.
    fn sample(cols: &[Expr], p: &ModPoint, rng: &mut Rng, rows: usize) -> Vec<Vec<Fp>> {
        (0..rows)
            .map(|_| {
                let mut p = p.clone();
                p.symbols.insert(Symbol::new("x"), rng.value());
                p.symbols.insert(Symbol::new("y"), rng.value());
                let mut ev = ModEvaluator::new(&p);
                cols.iter().map(|c| ev.eval(*c).unwrap()).collect()
            })
            .collect()
    }

    /// Columns [x, a·x, (a² + 1)·x + y, y·cos(b)] over rows sampled at random x, y.
    #[test]
    fn finds_polynomial_relations() {
        let cols = ["x", "a*x", "(a^2 + 1)*x + y", "y*cos(b)"].map(|s| parse(s).unwrap());
        let constants = Constants {
            symbols: vec![Symbol::new("a")],
            angles: vec![Expr::sym("b")],
        };
        let deps =
            find_dependencies(4, &constants, 7, |p, rng| Ok(sample(&cols, p, rng, 6))).unwrap();
        assert_eq!(deps.pivots, vec![0, 2]);
        let text: Vec<String> = deps
            .relations
            .iter()
            .map(|(d, t)| {
                format!(
                    "{d}: {}",
                    t.iter()
                        .map(|(b, l)| format!("{b}*({l})"))
                        .collect::<Vec<_>>()
                        .join(" + ")
                )
            })
            .collect();
        assert_eq!(
            text,
            ["1: 0*(a)", "3: 0*(-a^2*cos(b) - cos(b)) + 2*(cos(b))"]
        );
    }

    #[test]
    fn rational_relations_without_constants() {
        let cols = ["x", "3/7*x", "y", "x - 0.4318*y"].map(|s| parse(s).unwrap());
        let deps = find_dependencies(4, &Constants::default(), 3, |p, rng| {
            Ok(sample(&cols, p, rng, 5))
        })
        .unwrap();
        assert_eq!(deps.pivots, vec![0, 2]);
        assert_eq!(deps.relations[0].1[0].1.to_string(), "3/7");
        assert_eq!(deps.relations[1].1[1].1.to_string(), "-0.4318");
    }
}
