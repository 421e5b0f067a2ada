//! Pfaffian constraints A(q)·q̇ = 0: the kinematic model q̇ = G(q)·u (a basis of A's null space),
//! the Lie brackets of G's columns, the rank of the accessibility distribution, and the verdict.
//!
//! By Frobenius, the constraints are holonomic exactly when the distribution spanned by G is
//! involutive (its brackets add no direction); then each constraint is the differential of a
//! function of q, which is integrated and checked (∂h/∂q = μ(q)·a(q) exactly). Otherwise the
//! brackets that raise the rank are the certificate of nonholonomy.

use crate::expr::{diff, Expr, Normalizer, Symbol};
use crate::linalg::{generic_rank, independent_rows, is_zero, null_space, Matrix};

/// A system of Pfaffian constraints on named coordinates.
#[derive(Clone, Debug)]
pub struct Pfaffian {
    pub name: String,
    pub coordinates: Vec<Symbol>,
    /// One row a(q) per constraint: a(q)·q̇ = 0.
    pub rows: Matrix,
    /// Names of the inputs u of q̇ = G(q)·u, when the model gives them (else u1, u2, ...).
    pub inputs: Vec<String>,
}

/// A vector field with the bracket expression that produced it.
#[derive(Clone, Debug)]
pub struct Field {
    /// `g1`, `[g1, g2]`, `[g1, [g1, g2]]`, ...
    pub name: String,
    pub vector: Vec<Expr>,
}

/// The integral of a holonomic constraint: h(q) = const, with h's gradient μ(q)·a(q).
#[derive(Clone, Debug)]
pub struct Integral {
    /// The constraint's index.
    pub constraint: usize,
    pub function: Expr,
    pub factor: Expr,
}

#[derive(Clone, Debug)]
pub struct Analysis {
    pub system: Pfaffian,
    /// Indices of the independent constraint rows (all of them, unless some are redundant).
    pub independent: Vec<usize>,
    /// The columns of G: q̇ = Σ g_j u_j.
    pub kinematic_model: Vec<Field>,
    /// Every bracket computed, in order, and whether it raised the rank.
    pub brackets: Vec<(Field, bool)>,
    pub accessibility_rank: usize,
    pub holonomic: bool,
    /// The integrals of the constraints (holonomic case; those found in closed form).
    pub integrals: Vec<Integral>,
}

impl Analysis {
    /// The rows that count (the independent ones).
    pub fn constraint_count(&self) -> usize {
        self.independent.len()
    }
}

/// The Lie bracket [f, g] = (∂g/∂q)·f − (∂f/∂q)·g, in normal form.
pub fn lie_bracket(n: &mut Normalizer, q: &[Symbol], f: &[Expr], g: &[Expr]) -> Vec<Expr> {
    (0..q.len())
        .map(|i| {
            let mut terms = Vec::new();
            for (j, qj) in q.iter().enumerate() {
                terms.push(diff(g[i], *qj) * f[j]);
                terms.push(-(diff(f[i], *qj) * g[j]));
            }
            n.normalize(Expr::add_all(terms))
        })
        .collect()
}

/// Analyses the constraints: kinematic model, accessibility rank and verdict.
pub fn analyse(system: &Pfaffian) -> Analysis {
    let q = &system.coordinates;
    let n = q.len();
    let mut norm = Normalizer::new();
    let rows: Matrix = system
        .rows
        .iter()
        .map(|r| r.iter().map(|e| norm.normalize(*e)).collect())
        .collect();
    let independent = independent_rows(&rows);
    let a: Matrix = independent.iter().map(|&i| rows[i].clone()).collect();
    let g = null_space(&a, n);
    let kinematic_model: Vec<Field> = g
        .into_iter()
        .enumerate()
        .map(|(j, vector)| Field {
            name: format!("g{}", j + 1),
            vector,
        })
        .collect();
    let mut span: Vec<Field> = kinematic_model.clone();
    let mut rank = generic_rank(&columns(&span));
    let mut brackets = Vec::new();
    // The filtration Δ_{k+1} = Δ_k + [Δ_1, Δ_k]: at most n − m levels can add a direction.
    let mut last: Vec<Field> = kinematic_model.clone();
    let mut first_level = true;
    while rank < n && !last.is_empty() {
        let mut added = Vec::new();
        for (i, f) in kinematic_model.iter().enumerate() {
            for (j, h) in last.iter().enumerate() {
                // [g_j, g_i] = −[g_i, g_j]: at the first level, each pair once.
                if (first_level && j <= i) || rank == n {
                    continue;
                }
                let vector = lie_bracket(&mut norm, q, &f.vector, &h.vector);
                let field = Field {
                    name: format!("[{}, {}]", f.name, h.name),
                    vector,
                };
                let mut trial = columns(&span);
                for (i, row) in trial.iter_mut().enumerate() {
                    row.push(field.vector[i]);
                }
                let r = generic_rank(&trial);
                let raises = r > rank;
                if raises {
                    rank = r;
                    span.push(field.clone());
                    added.push(field.clone());
                }
                brackets.push((field, raises));
            }
        }
        last = added;
        first_level = false;
    }
    let holonomic = rank == n - a.len();
    let integrals = if holonomic {
        independent
            .iter()
            .filter_map(|&i| integrate_constraint(&mut norm, q, &rows[i]).map(|(h, mu)| (i, h, mu)))
            .map(|(constraint, function, factor)| Integral {
                constraint,
                function,
                factor,
            })
            .collect()
    } else {
        Vec::new()
    };
    Analysis {
        system: system.clone(),
        independent,
        kinematic_model,
        brackets,
        accessibility_rank: rank,
        holonomic,
        integrals,
    }
}

/// The fields as the columns of an n × k matrix.
fn columns(fields: &[Field]) -> Matrix {
    let n = fields.first().map_or(0, |f| f.vector.len());
    (0..n)
        .map(|i| fields.iter().map(|f| f.vector[i]).collect())
        .collect()
}

/// A function h with ∇h = μ·a for μ = 1 or μ = 1/a_k (a single-term entry), checked exactly.
fn integrate_constraint(norm: &mut Normalizer, q: &[Symbol], a: &[Expr]) -> Option<(Expr, Expr)> {
    let mut factors = vec![Expr::one()];
    for e in a {
        if !e.is_zero() && !e.is_one() && !matches!(&*e.node(), crate::expr::Node::Add(..)) {
            factors.push(norm.normalize(e.recip()));
        }
    }
    for mu in factors {
        let scaled: Vec<Expr> = a.iter().map(|e| norm.normalize(*e * mu)).collect();
        if let Some(h) = potential(norm, q, &scaled) {
            return Some((h, mu));
        }
    }
    None
}

/// h with ∂h/∂q_i = w_i, built one coordinate at a time and verified; `None` if w is not exact
/// or a term has no antiderivative here.
fn potential(norm: &mut Normalizer, q: &[Symbol], w: &[Expr]) -> Option<Expr> {
    let mut h = Expr::zero();
    for (i, qi) in q.iter().enumerate() {
        let rest = norm.normalize(w[i] - diff(h, *qi));
        if q[..i].iter().any(|x| !is_zero(norm, diff(rest, *x))) {
            return None;
        }
        let part = antiderivative(norm, rest, *qi)?;
        h = norm.normalize(h + part);
    }
    (0..q.len())
        .all(|i| is_zero(norm, diff(h, q[i]) - w[i]))
        .then_some(h)
}

/// ∫ e dx for a normal-form sum of terms c·x^k·(rest), c·sin(x)·cos(x)^k·(rest) or
/// c·cos(x)·(rest); `None` for any other term.
pub fn antiderivative(norm: &mut Normalizer, e: Expr, x: Symbol) -> Option<Expr> {
    let poly = norm.poly(e);
    let xe = Expr::symbol(x);
    let mut out = Vec::new();
    for (mono, c) in poly.terms() {
        let (mut power, mut sin, mut cos) = (0i64, 0i64, 0i64);
        let mut rest = Vec::new();
        let factors: Vec<(Expr, i64)> = match &*mono.node() {
            crate::expr::Node::Mul(_, fs) => fs
                .iter()
                .map(|(b, k)| Some((*b, k.as_i64()?)))
                .collect::<Option<_>>()?,
            _ if mono.is_one() => Vec::new(),
            _ => vec![(mono, 1)],
        };
        for (b, k) in factors {
            if b == xe {
                power = k;
            } else if b == xe.sin() {
                sin = k;
            } else if b == xe.cos() {
                cos = k;
            } else if crate::expr::free_symbols([b]).contains(&x) {
                return None;
            } else {
                rest.push(b.powi(k));
            }
        }
        let rest = Expr::mul_all(rest) * Expr::num(c.clone());
        let integral = match (power, sin, cos) {
            (p, 0, 0) if p != -1 => xe.powi(p + 1) / Expr::int(p + 1),
            (0, 1, k) if k >= 0 => -(xe.cos().powi(k + 1)) / Expr::int(k + 1),
            (0, 0, 1) => xe.sin(),
            _ => return None,
        };
        out.push(integral * rest);
    }
    Some(norm.normalize(Expr::add_all(out)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse;

    fn system(coords: &[&str], rows: &[&[&str]]) -> Pfaffian {
        Pfaffian {
            name: "test".into(),
            coordinates: coords.iter().map(|c| Symbol::new(c)).collect(),
            rows: rows
                .iter()
                .map(|r| r.iter().map(|s| parse(s).unwrap()).collect())
                .collect(),
            inputs: Vec::new(),
        }
    }

    #[test]
    fn the_rolling_wheel_is_nonholonomic() {
        let a = analyse(&system(
            &["x", "y", "theta"],
            &[&["sin(theta)", "-cos(theta)", "0"]],
        ));
        assert!(!a.holonomic);
        assert_eq!(a.accessibility_rank, 3);
        let raised: Vec<&Field> = a.brackets.iter().filter(|b| b.1).map(|b| &b.0).collect();
        assert_eq!(raised.len(), 1);
        assert_eq!(raised[0].name, "[g1, g2]");
    }

    #[test]
    fn a_linear_constraint_is_holonomic_with_its_integral() {
        let a = analyse(&system(&["x", "y", "theta"], &[&["1", "-1", "0"]]));
        assert!(a.holonomic);
        assert_eq!(a.accessibility_rank, 2);
        assert_eq!(a.integrals.len(), 1);
        assert!(crate::expr::equivalent(
            a.integrals[0].function,
            parse("x - y").unwrap()
        ));
    }

    #[test]
    fn integrating_factors() {
        // y dx + x dy = d(xy); and cos(t) dx − x sin(t) dt... = d(x cos t).
        let a = analyse(&system(&["x", "y"], &[&["y", "x"]]));
        assert!(a.holonomic);
        assert!(crate::expr::equivalent(
            a.integrals[0].function,
            parse("x*y").unwrap()
        ));
        let a = analyse(&system(&["x", "t", "z"], &[&["cos(t)", "-x*sin(t)", "0"]]));
        assert!(a.holonomic);
        assert!(crate::expr::equivalent(
            a.integrals[0].function,
            parse("x*cos(t)").unwrap()
        ));
        // dx/x... with factor: x dy − y dx is d(y/x) times x²: μ = 1/x² is not tried, but
        // the verdict still holds.
        let a = analyse(&system(&["x", "y"], &[&["-y", "x"]]));
        assert!(a.holonomic);
    }
}
