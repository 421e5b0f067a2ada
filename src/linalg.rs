//! Exact linear algebra over expressions: zero tests, determinants, the generic rank of a matrix
//! of expressions (sampled modulo a large prime, or in floating point where an entry has no exact
//! value), fraction-free null spaces and small linear solves.
//!
//! "Generic" means at a random point of the symbols: a rank found there is the rank of the matrix
//! over the field of functions, except with a probability of the order of 10⁻¹⁵ per sample.
//!
//! Beneath it: arithmetic modulo large primes (`modular`) and the exact linear relations among a
//! matrix's columns (`relations`), which the base parameters are found by.

pub mod modular;
pub mod relations;

use crate::expr::{free_symbols, Evaluator, Expr, Func, Node, Normalizer};
use modular::{primes, with_prime, Fp, ModEvaluator, ModPoint};
use relations::{rref, Rng};
use rustc_hash::FxHashSet;

/// A matrix of expressions, row-major.
pub type Matrix = Vec<Vec<Expr>>;

/// True when `e` is identically zero (expansion and sin² + cos² = 1).
pub fn is_zero(n: &mut Normalizer, e: Expr) -> bool {
    n.poly(e).is_zero()
}

/// The determinant by cofactor expansion along the first row (for the small matrices here).
pub fn det(m: &Matrix) -> Expr {
    let cols: Vec<usize> = (0..m.len()).collect();
    minor(m, 0, &cols)
}

fn minor(m: &Matrix, row: usize, cols: &[usize]) -> Expr {
    if cols.is_empty() {
        return Expr::one();
    }
    let mut terms = Vec::new();
    for (k, &c) in cols.iter().enumerate() {
        let a = m[row][c];
        if a.is_zero() {
            continue;
        }
        let rest: Vec<usize> = cols.iter().copied().filter(|&x| x != c).collect();
        let t = a * minor(m, row + 1, &rest);
        terms.push(if k % 2 == 0 { t } else { -t });
    }
    Expr::add_all(terms)
}

/// The arguments of sin and cos in the expressions (each gets a random point of the unit circle).
fn trig_arguments(exprs: &[Expr]) -> Vec<Expr> {
    let mut seen = FxHashSet::default();
    let mut out = Vec::new();
    let mut stack: Vec<Expr> = exprs.to_vec();
    while let Some(e) = stack.pop() {
        if !seen.insert(e) {
            continue;
        }
        match &*e.node() {
            Node::Add(_, ts) => stack.extend(ts.iter().map(|(t, _)| *t)),
            Node::Mul(_, fs) => stack.extend(fs.iter().map(|(b, _)| *b)),
            Node::Fun(f, args) => {
                if matches!(f, Func::Sin | Func::Cos) && !out.contains(&args[0]) {
                    out.push(args[0]);
                }
                stack.extend(args.iter().copied());
            }
            _ => {}
        }
    }
    out.sort_by_key(|a| a.to_string());
    out
}

fn modular_rank(entries: &[Expr], rows: usize, cols: usize, seed: u64) -> Option<usize> {
    let p = primes(1)[0];
    with_prime(p, || {
        let mut rng = Rng::new(seed);
        let mut point = ModPoint::default();
        for s in free_symbols(entries.iter().copied()) {
            point.symbols.insert(s, rng.value());
        }
        for a in trig_arguments(entries) {
            let (c, s) = rng.angle();
            point.trig.insert(a, (c, s));
        }
        let mut ev = ModEvaluator::new(&point);
        let mut m: Vec<Vec<Fp>> = Vec::with_capacity(rows);
        for r in 0..rows {
            let mut row = Vec::with_capacity(cols);
            for c in 0..cols {
                row.push(ev.eval(entries[r * cols + c]).ok()?);
            }
            m.push(row);
        }
        Some(rref(&mut m, cols).len())
    })
}

fn float_rank(entries: &[Expr], rows: usize, cols: usize, seed: u64) -> Option<usize> {
    let mut rng = Rng::new(seed);
    let mut values = Vec::new();
    for s in free_symbols(entries.iter().copied()) {
        // A value in [0.2, 1.8): away from the special angles 0 and π/2.
        values.push((
            s,
            0.2 + 1.6 * (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64,
        ));
    }
    let mut ev = Evaluator::new(values);
    let mut m: Vec<Vec<f64>> = Vec::with_capacity(rows);
    for r in 0..rows {
        let mut row = Vec::with_capacity(cols);
        for c in 0..cols {
            let v = ev.eval(entries[r * cols + c]).ok()?;
            if !v.is_finite() {
                return None;
            }
            row.push(v);
        }
        m.push(row);
    }
    let scale = m.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
    let tol = 1e-9 * scale.max(1.0);
    let mut rank = 0;
    for c in 0..cols {
        let Some(p) = (rank..rows).max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs())) else {
            break;
        };
        if m[p][c].abs() <= tol {
            continue;
        }
        m.swap(rank, p);
        let pivot = m[rank].clone();
        for row in m.iter_mut().skip(rank + 1) {
            let f = row[c] / pivot[c];
            for (x, p) in row.iter_mut().zip(&pivot).skip(c) {
                *x -= f * p;
            }
        }
        rank += 1;
    }
    Some(rank)
}

/// The generic rank of a rows × cols matrix of expressions: the largest rank found at three
/// random points (modulo a prime when every entry has an exact value there, else in f64).
pub fn generic_rank(m: &Matrix) -> usize {
    rank_of_normal(&normalized(m))
}

fn normalized(m: &Matrix) -> Matrix {
    let mut n = Normalizer::new();
    m.iter()
        .map(|r| r.iter().map(|e| n.normalize(*e)).collect())
        .collect()
}

/// `generic_rank` of a matrix already in normal form.
fn rank_of_normal(m: &Matrix) -> usize {
    let rows = m.len();
    let cols = m.first().map_or(0, Vec::len);
    let entries: Vec<Expr> = m.iter().flatten().copied().collect();
    (1..=3u64)
        .map(|seed| {
            modular_rank(&entries, rows, cols, seed)
                .or_else(|| float_rank(&entries, rows, cols, seed))
                .unwrap_or(0)
        })
        .max()
        .unwrap_or(0)
}

/// The first columns (in order) that are generically independent.
pub fn pivot_columns(m: &Matrix) -> Vec<usize> {
    let m = &normalized(m);
    let mut chosen: Vec<usize> = Vec::new();
    let cols = m.first().map_or(0, Vec::len);
    for c in 0..cols {
        let mut trial = chosen.clone();
        trial.push(c);
        let sub: Matrix = m
            .iter()
            .map(|r| trial.iter().map(|&j| r[j]).collect())
            .collect();
        if rank_of_normal(&sub) == trial.len() {
            chosen = trial;
        }
    }
    chosen
}

/// Rows that are generically independent (the first ones, in order).
pub fn independent_rows(m: &Matrix) -> Vec<usize> {
    let rows = m.len();
    let cols = m.first().map_or(0, Vec::len);
    let transposed: Matrix = (0..cols)
        .map(|c| (0..rows).map(|r| m[r][c]).collect())
        .collect();
    pivot_columns(&transposed)
}

/// A basis of the null space of `a` (independent rows, `n` columns), fraction-free: for each
/// free column j, the vector with det(A_p) at j and, at the pivot columns, the Cramer numerators
/// of A_p x = −a_j. Each vector is then divided by the factors common to all its entries.
pub fn null_space(a: &Matrix, n: usize) -> Vec<Vec<Expr>> {
    let mut norm = Normalizer::new();
    if a.is_empty() {
        return (0..n)
            .map(|j| (0..n).map(|i| Expr::int(i64::from(i == j))).collect())
            .collect();
    }
    let pivots = pivot_columns(a);
    let ap: Matrix = a
        .iter()
        .map(|r| pivots.iter().map(|&j| r[j]).collect())
        .collect();
    let d = norm.normalize(det(&ap));
    let mut basis = Vec::new();
    for j in (0..n).filter(|j| !pivots.contains(j)) {
        let mut v = vec![Expr::zero(); n];
        v[j] = d;
        for (i, &pc) in pivots.iter().enumerate() {
            let mut m = ap.clone();
            for (r, row) in m.iter_mut().enumerate() {
                row[i] = -a[r][j];
            }
            v[pc] = norm.normalize(det(&m));
        }
        basis.push(remove_content(&mut norm, v));
    }
    basis
}

/// Divides a vector by the factors of its entries that divide every entry (a sign included, so
/// that the first non-zero entry does not look negative).
pub fn remove_content(norm: &mut Normalizer, v: Vec<Expr>) -> Vec<Expr> {
    let nonzero: Vec<Expr> = v.iter().copied().filter(|e| !e.is_zero()).collect();
    let Some(&first) = nonzero.first() else {
        return v;
    };
    let mut v = v;
    for f in factors(first) {
        let divided: Vec<Expr> = v.iter().map(|e| norm.normalize(*e / f)).collect();
        if divided.iter().all(|e| !has_inverse(*e)) {
            v = divided;
        }
    }
    if let Some(first) = v.iter().find(|e| !e.is_zero()) {
        if first.looks_negative() {
            v = v.into_iter().map(|e| -e).collect();
        }
    }
    v
}

/// The factors of a product (with a numeric factor as one), or the expression itself.
fn factors(e: Expr) -> Vec<Expr> {
    match &*e.node() {
        Node::Mul(c, fs) => {
            let mut out: Vec<Expr> = Vec::new();
            if !c.is_one() {
                out.push(Expr::num(c.abs()));
            }
            for (b, k) in fs.iter() {
                if let Some(n) = k.as_i64().filter(|n| *n > 0) {
                    out.extend(std::iter::repeat_n(*b, n as usize));
                }
            }
            out
        }
        Node::Num(c) if !c.is_zero() => vec![Expr::num(c.abs())],
        _ => vec![e],
    }
}

/// True when a term of the (normal-form) expression divides by a non-constant factor.
pub fn has_inverse(e: Expr) -> bool {
    let negative = |m: Expr| match &*m.node() {
        Node::Mul(_, fs) => fs.iter().any(|(_, k)| k.is_negative()),
        _ => false,
    };
    match &*e.node() {
        Node::Add(_, ts) => ts.iter().any(|(t, _)| negative(*t)),
        _ => negative(e),
    }
}

/// Solves the square system m·x = b by Cramer's rule, each entry in normal form; `None` when m
/// is singular.
pub fn solve(m: &Matrix, b: &[Expr]) -> Option<Vec<Expr>> {
    let mut norm = Normalizer::new();
    let d = norm.normalize(det(m));
    if d.is_zero() {
        return None;
    }
    Some(
        (0..m.len())
            .map(|i| {
                let mut mi = m.clone();
                for (r, row) in mi.iter_mut().enumerate() {
                    row[i] = b[r];
                }
                norm.normalize(det(&mi) / d)
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse;

    fn m(rows: &[&[&str]]) -> Matrix {
        rows.iter()
            .map(|r| r.iter().map(|s| parse(s).unwrap()).collect())
            .collect()
    }

    #[test]
    fn ranks_with_trigonometry() {
        assert_eq!(
            generic_rank(&m(&[&["sin(t)", "cos(t)"], &["cos(t)", "-sin(t)"]])),
            2
        );
        // Rows proportional after sin² + cos² = 1.
        assert_eq!(
            generic_rank(&m(&[&["sin(t)^2 + cos(t)^2", "x"], &["2", "2*x"]])),
            1
        );
        assert_eq!(generic_rank(&m(&[&["tan(t)", "1"], &["1", "1/tan(t)"]])), 1);
        assert_eq!(generic_rank(&m(&[&["0", "0"]])), 0);
    }

    #[test]
    fn the_null_space_is_annihilated() {
        let a = m(&[&["sin(th)", "-cos(th)", "0"]]);
        let g = null_space(&a, 3);
        assert_eq!(g.len(), 2);
        let text: Vec<Vec<String>> = g
            .iter()
            .map(|v| v.iter().map(|e| e.to_string()).collect())
            .collect();
        assert_eq!(text[0], ["cos(th)", "sin(th)", "0"]);
        assert_eq!(text[1], ["0", "0", "1"]);
        let mut n = Normalizer::new();
        let a = m(&[
            &["sin(th)", "-cos(th)", "0", "0"],
            &["sin(th + ph)", "-cos(th + ph)", "-l*cos(ph)", "0"],
        ]);
        for v in null_space(&a, 4) {
            for row in &a {
                let dot = Expr::add_all(row.iter().zip(&v).map(|(x, y)| *x * *y));
                assert!(is_zero(&mut n, dot));
            }
        }
    }

    #[test]
    fn cramer() {
        let x = solve(
            &m(&[&["t^2", "t^3"], &["2*t", "3*t^2"]]),
            &[parse("X").unwrap(), parse("V").unwrap()],
        )
        .unwrap();
        assert!(crate::expr::equivalent(
            x[0],
            parse("(3*X - V*t)/t^2").unwrap()
        ));
        assert!(crate::expr::equivalent(
            x[1],
            parse("(V*t - 2*X)/t^3").unwrap()
        ));
        assert!(solve(&m(&[&["1", "2"], &["2", "4"]]), &[Expr::one(), Expr::one()]).is_none());
    }
}
