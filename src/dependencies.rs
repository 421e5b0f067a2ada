//! Exact linear dependencies among the columns of a matrix whose entries are polynomials in some
//! constants κ (symbols, and sin/cos of constant angles).
//!
//! The matrix is sampled exactly at random rational points (angles at rational points of the unit
//! circle) and row-reduced over ℚ: the pivot columns are a basis, and the reduced form gives each
//! other column as a combination of them. When κ is not empty the combination coefficients λ are
//! polynomials in κ: they are found at enough points and interpolated (total degree 1, 2, 4, 6),
//! then checked at further points. A relation found this way holds at every point sampled; with
//! random points, a false one would need the points to hit a polynomial's roots.

use crate::expr::{circle_point, ExactPoint, Expr, Rational, Symbol};

/// The constants the entries may depend on.
#[derive(Clone, Debug, Default)]
pub struct Constants {
    pub symbols: Vec<Symbol>,
    /// Constant angles whose sin and cos appear.
    pub angles: Vec<Expr>,
}

/// Pivot columns, and every other column as a combination of them.
#[derive(Clone, Debug)]
pub struct Dependencies {
    pub pivots: Vec<usize>,
    /// (dependent column d, [(pivot column b, λ_db)]) with col_d = Σ λ_db col_b, λ ≠ 0.
    pub relations: Vec<(usize, Vec<(usize, Expr)>)>,
}

/// A small deterministic generator of random rationals.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x2545F4914F6CDD1D)
    }
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    /// ±n/d with 1 ≤ n ≤ 19, 1 ≤ d ≤ 11.
    pub fn rational(&mut self) -> Rational {
        let n = 1 + (self.next() % 19) as i64;
        let d = 1 + (self.next() % 11) as i64;
        Rational::new(if self.next() % 2 == 0 { n } else { -n }, d)
    }
    /// (cos, sin) at a random rational point of the unit circle.
    pub fn angle(&mut self) -> (Rational, Rational) {
        circle_point(&self.rational())
    }
}

/// Row-reduces in place; returns the pivot columns.
pub fn rref(m: &mut [Vec<Rational>], ncols: usize) -> Vec<usize> {
    let mut pivots = Vec::new();
    let mut r = 0;
    for col in 0..ncols {
        if r == m.len() {
            break;
        }
        let Some(p) = (r..m.len()).find(|&i| !m[i][col].is_zero()) else { continue };
        m.swap(r, p);
        let inv = m[r][col].recip().expect("non-zero pivot");
        for x in m[r].iter_mut() {
            if !x.is_zero() {
                *x = x.mul(&inv);
            }
        }
        let pivot_row = m[r].clone();
        for (i, row) in m.iter_mut().enumerate() {
            if i == r || row[col].is_zero() {
                continue;
            }
            let f = row[col].clone();
            for (x, p) in row.iter_mut().zip(&pivot_row) {
                if !p.is_zero() {
                    *x = x.sub(&f.mul(p));
                }
            }
        }
        pivots.push(col);
        r += 1;
    }
    pivots
}

fn constants_point(c: &Constants, rng: &mut Rng) -> ExactPoint {
    let mut p = ExactPoint::default();
    for s in &c.symbols {
        p.symbols.insert(*s, rng.rational());
    }
    for a in &c.angles {
        p.trig.insert(*a, rng.angle());
    }
    p
}

/// λ at one point: pivots and the relation coefficients, from the reduced matrix.
fn reduce_at(m: Vec<Vec<Rational>>, ncols: usize) -> (Vec<usize>, Vec<Vec<Rational>>) {
    let mut m = m;
    let pivots = rref(&mut m, ncols);
    // coef[d][k] = λ of pivot k for column d
    let coef = (0..ncols).map(|d| (0..pivots.len()).map(|k| m[k][d].clone()).collect()).collect();
    (pivots, coef)
}

/// Monomials in the constants of total degree ≤ `degree`: exponents per symbol, then (cos, sin)
/// per angle with sin's exponent at most 1 (sin² = 1 − cos²).
fn monomials(c: &Constants, degree: u32) -> Vec<Vec<u32>> {
    let vars = c.symbols.len() + 2 * c.angles.len();
    let mut out = vec![vec![]];
    for v in 0..vars {
        let is_sin = v >= c.symbols.len() && (v - c.symbols.len()) % 2 == 1;
        let mut next = Vec::new();
        for m in &out {
            let used: u32 = m.iter().sum();
            let top = if is_sin { 1 } else { degree - used };
            for e in 0..=top.min(degree - used) {
                let mut m2 = m.clone();
                m2.push(e);
                next.push(m2);
            }
        }
        out = next;
    }
    out
}

fn monomial_value(m: &[u32], c: &Constants, p: &ExactPoint) -> Rational {
    let mut acc = Rational::ONE;
    for (i, s) in c.symbols.iter().enumerate() {
        acc = acc.mul(&p.symbols[s].powi(m[i] as i64).expect("positive power"));
    }
    for (k, a) in c.angles.iter().enumerate() {
        let (cos, sin) = &p.trig[a];
        let base = c.symbols.len() + 2 * k;
        acc = acc.mul(&cos.powi(m[base] as i64).expect("positive power"));
        acc = acc.mul(&sin.powi(m[base + 1] as i64).expect("positive power"));
    }
    acc
}

fn monomial_expr(m: &[u32], c: &Constants) -> Expr {
    let mut f: Vec<Expr> = c.symbols.iter().enumerate().map(|(i, s)| Expr::symbol(*s).powi(m[i] as i64)).collect();
    for (k, a) in c.angles.iter().enumerate() {
        let base = c.symbols.len() + 2 * k;
        f.push(a.cos().powi(m[base] as i64));
        f.push(a.sin().powi(m[base + 1] as i64));
    }
    Expr::mul_all(f)
}

/// Finds the dependencies among `ncols` columns; `sample(point)` gives the matrix (rows of
/// `ncols` rationals) with the constants at `point`.
pub fn find_dependencies(
    ncols: usize,
    constants: &Constants,
    seed: u64,
    mut sample: impl FnMut(&ExactPoint) -> Result<Vec<Vec<Rational>>, String>,
) -> Result<Dependencies, String> {
    let mut rng = Rng::new(seed);
    let first = constants_point(constants, &mut rng);
    let (pivots, coef) = reduce_at(sample(&first)?, ncols);
    let dependent: Vec<usize> = (0..ncols).filter(|d| !pivots.contains(d)).collect();
    if constants.symbols.is_empty() && constants.angles.is_empty() {
        let relations = dependent
            .iter()
            .map(|&d| {
                let terms =
                    pivots.iter().enumerate().filter(|(k, _)| !coef[d][*k].is_zero()).map(|(k, &b)| (b, Expr::num(coef[d][k].clone())));
                (d, terms.collect())
            })
            .collect();
        return Ok(Dependencies { pivots, relations });
    }
    // Interpolate λ_db(κ): values at points, then solve for the monomial coefficients.
    let mut points = vec![first];
    let mut values = vec![coef];
    for degree in [1u32, 2, 4, 6] {
        let monos = monomials(constants, degree);
        let needed = monos.len() + 3;
        if needed > 400 {
            break;
        }
        while points.len() < needed {
            let p = constants_point(constants, &mut rng);
            let (pv, cv) = reduce_at(sample(&p)?, ncols);
            if pv != pivots {
                continue; // a special point: skip it
            }
            points.push(p);
            values.push(cv);
        }
        let rhs: Vec<(usize, usize)> = dependent.iter().flat_map(|&d| (0..pivots.len()).map(move |k| (d, k))).collect();
        let mut sys: Vec<Vec<Rational>> = points
            .iter()
            .zip(&values)
            .map(|(p, v)| {
                let mut row: Vec<Rational> = monos.iter().map(|m| monomial_value(m, constants, p)).collect();
                row.extend(rhs.iter().map(|&(d, k)| v[d][k].clone()));
                row
            })
            .collect();
        let piv = rref(&mut sys, monos.len() + rhs.len());
        if piv.iter().any(|&c| c >= monos.len()) {
            continue; // inconsistent: the degree is too low
        }
        let mut relations = Vec::new();
        for &d in &dependent {
            let mut terms = Vec::new();
            for (k, &b) in pivots.iter().enumerate() {
                let col = monos.len() + rhs.iter().position(|&x| x == (d, k)).expect("listed");
                let lambda = Expr::linear(piv.iter().enumerate().map(|(r, &mc)| (monomial_expr(&monos[mc], constants), sys[r][col].clone())).collect::<Vec<_>>());
                if !lambda.is_zero() {
                    terms.push((b, lambda));
                }
            }
            relations.push((d, terms));
        }
        return Ok(Dependencies { pivots, relations });
    }
    Err("could not find the grouping relations as polynomials of degree at most 6 in the constants".into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::{parse, ExactEvaluator};

    /// Columns [x, a·x, (a² + 1)·x + y, y·cos(b)] over rows sampled at random x, y.
    #[test]
    fn finds_polynomial_relations() {
        let cols = ["x", "a*x", "(a^2 + 1)*x + y", "y*cos(b)"].map(|s| parse(s).unwrap());
        let constants = Constants { symbols: vec![Symbol::new("a")], angles: vec![Expr::sym("b")] };
        let mut rng = Rng::new(1);
        let deps = find_dependencies(4, &constants, 7, |p| {
            let mut rows = Vec::new();
            for _ in 0..6 {
                let mut p = p.clone();
                p.symbols.insert(Symbol::new("x"), rng.rational());
                p.symbols.insert(Symbol::new("y"), rng.rational());
                let mut ev = ExactEvaluator::new(&p);
                rows.push(cols.iter().map(|c| ev.eval(*c).unwrap()).collect());
            }
            Ok(rows)
        })
        .unwrap();
        assert_eq!(deps.pivots, vec![0, 2]);
        let text: Vec<String> = deps
            .relations
            .iter()
            .map(|(d, t)| format!("{d}: {}", t.iter().map(|(b, l)| format!("{b}*({l})")).collect::<Vec<_>>().join(" + ")))
            .collect();
        assert_eq!(text, ["1: 0*(a)", "3: 0*(-a^2*cos(b) - cos(b)) + 2*(cos(b))"]);
    }
}
