//! The polynomial normal form: an expression expanded into a sparse polynomial with rational
//! coefficients over atoms (symbols, sin(u), cos(u), and whatever is not polynomial), with
//! sin(u)² rewritten as 1 − cos(u)², and sin and cos of sums and integer multiples expanded.
//!
//! Monomials with every sine exponent below 2 form a basis of the polynomial ring modulo
//! sin² + cos² − 1, so two equal trigonometric polynomials have the same normal form: equality
//! is exact and decidable. Atoms are numbered per thread; the printers never use those numbers.

use super::node::{intern, Expr, Func, Node};
use super::rational::Rational;
use rustc_hash::FxHashMap;
use std::cell::RefCell;

/// A variable: an index into the atom table; sines carry `SIN`, and the cosine of the same
/// argument is the next index, so the rewriting rule needs no table look-up.
pub(super) type Var = u32;
const SIN: Var = 1 << 31;

fn is_sin(v: Var) -> bool {
    v & SIN != 0
}

fn cos_of(v: Var) -> Var {
    (v & !SIN) + 1
}

#[derive(Default)]
struct Atoms {
    exprs: Vec<Expr>,
    index: FxHashMap<Expr, Var>,
}

thread_local! {
    static ATOMS: RefCell<Atoms> = RefCell::new(Atoms::default());
}

pub(super) fn plain_var(e: Expr) -> Var {
    ATOMS.with(|a| {
        let mut a = a.borrow_mut();
        if let Some(&v) = a.index.get(&e) {
            return v;
        }
        let v = a.exprs.len() as Var;
        a.exprs.push(e);
        a.index.insert(e, v);
        v
    })
}

/// The variables sin(u) and cos(u) for a canonical argument u, created together.
pub(super) fn trig_vars(u: Expr) -> (Var, Var) {
    let s = intern(Node::Fun(Func::Sin, Box::new([u])));
    let c = intern(Node::Fun(Func::Cos, Box::new([u])));
    ATOMS.with(|a| {
        let mut a = a.borrow_mut();
        if let (Some(&vs), Some(&vc)) = (a.index.get(&s), a.index.get(&c)) {
            return (vs, vc);
        }
        let base = a.exprs.len() as Var;
        let (vs, vc) = (base | SIN, base + 1);
        a.exprs.extend([s, c]);
        a.index.insert(s, vs);
        a.index.insert(c, vc);
        (vs, vc)
    })
}

pub(super) fn var_expr(v: Var) -> Expr {
    ATOMS.with(|a| a.borrow().exprs[(v & !SIN) as usize])
}

/// A monomial: (variable, exponent) pairs sorted by variable, exponents non-zero.
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug, Default)]
pub struct Mono(pub(super) Box<[(Var, i32)]>);

impl Mono {
    pub(super) fn one() -> Mono {
        Mono(Box::new([]))
    }
    fn var(v: Var, e: i32) -> Mono {
        Mono(Box::new([(v, e)]))
    }
    pub(super) fn mul(&self, o: &Mono) -> Mono {
        let (a, b) = (&self.0, &o.0);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            if a[i].0 < b[j].0 {
                out.push(a[i]);
                i += 1;
            } else if a[i].0 > b[j].0 {
                out.push(b[j]);
                j += 1;
            } else {
                let e = a[i].1 + b[j].1;
                if e != 0 {
                    out.push((a[i].0, e));
                }
                i += 1;
                j += 1;
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend_from_slice(&b[j..]);
        Mono(out.into_boxed_slice())
    }
    pub(super) fn needs_reduction(&self) -> bool {
        self.0.iter().any(|&(v, e)| e >= 2 && is_sin(v))
    }
    fn to_expr(&self) -> Expr {
        Expr::mul_all(
            self.0
                .iter()
                .map(|&(v, e)| var_expr(v).powi(e as i64))
                .collect::<Vec<_>>(),
        )
    }
}

/// A polynomial in normal form: terms sorted by monomial, coefficients non-zero.
#[derive(Clone, PartialEq, Eq, Debug, Default)]
pub struct Poly {
    pub(super) terms: Vec<(Mono, Rational)>,
}

impl Poly {
    pub fn zero() -> Poly {
        Poly { terms: Vec::new() }
    }
    pub fn constant(r: Rational) -> Poly {
        if r.is_zero() {
            Poly::zero()
        } else {
            Poly {
                terms: vec![(Mono::one(), r)],
            }
        }
    }
    pub(super) fn var(v: Var) -> Poly {
        Poly {
            terms: vec![(Mono::var(v, 1), Rational::ONE)],
        }
    }
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
    pub fn len(&self) -> usize {
        self.terms.len()
    }
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
    pub fn as_constant(&self) -> Option<Rational> {
        match self.terms.as_slice() {
            [] => Some(Rational::ZERO),
            [(m, c)] if m.0.is_empty() => Some(c.clone()),
            _ => None,
        }
    }

    pub(super) fn from_map(map: FxHashMap<Mono, Rational>) -> Poly {
        let mut terms: Vec<_> = map.into_iter().filter(|(_, c)| !c.is_zero()).collect();
        terms.sort_by(|a, b| a.0.cmp(&b.0));
        Poly { terms }
    }

    pub fn add(&self, o: &Poly) -> Poly {
        self.linear(&Rational::ONE, o, &Rational::ONE)
    }
    pub fn sub(&self, o: &Poly) -> Poly {
        self.linear(&Rational::ONE, o, &Rational::MINUS_ONE)
    }

    /// a·self + b·o by merging the sorted term lists.
    fn linear(&self, a: &Rational, o: &Poly, b: &Rational) -> Poly {
        let (x, y) = (&self.terms, &o.terms);
        let mut out = Vec::with_capacity(x.len() + y.len());
        let (mut i, mut j) = (0, 0);
        while i < x.len() || j < y.len() {
            let ord = match (x.get(i), y.get(j)) {
                (Some(p), Some(q)) => p.0.cmp(&q.0),
                (Some(_), None) => std::cmp::Ordering::Less,
                _ => std::cmp::Ordering::Greater,
            };
            match ord {
                std::cmp::Ordering::Less => {
                    out.push((x[i].0.clone(), x[i].1.mul(a)));
                    i += 1;
                }
                std::cmp::Ordering::Greater => {
                    out.push((y[j].0.clone(), y[j].1.mul(b)));
                    j += 1;
                }
                std::cmp::Ordering::Equal => {
                    let c = x[i].1.mul(a).add(&y[j].1.mul(b));
                    if !c.is_zero() {
                        out.push((x[i].0.clone(), c));
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        out.retain(|(_, c)| !c.is_zero());
        Poly { terms: out }
    }

    pub fn scale(&self, k: &Rational) -> Poly {
        if k.is_zero() {
            return Poly::zero();
        }
        Poly {
            terms: self
                .terms
                .iter()
                .map(|(m, c)| (m.clone(), c.mul(k)))
                .collect(),
        }
    }

    pub fn mul(&self, o: &Poly) -> Poly {
        if self.is_zero() || o.is_zero() {
            return Poly::zero();
        }
        if let [(m, c)] = o.terms.as_slice() {
            if m.0.is_empty() {
                return self.scale(c);
            }
            if self.terms.len() > 1 && !m.0.iter().any(|&(v, _)| is_sin(v)) {
                // A monomial free of sines needs no rewriting and maps distinct terms to
                // distinct terms: only the order has to be restored.
                let mut terms: Vec<_> = self
                    .terms
                    .iter()
                    .map(|(a, x)| (a.mul(m), x.mul(c)))
                    .collect();
                terms.sort_by(|a, b| a.0.cmp(&b.0));
                return Poly { terms };
            }
        }
        let mut acc: FxHashMap<Mono, Rational> = FxHashMap::default();
        acc.reserve(self.terms.len() * o.terms.len());
        for (ma, ca) in &self.terms {
            for (mb, cb) in &o.terms {
                let m = ma.mul(mb);
                let c = ca.mul(cb);
                if m.needs_reduction() {
                    for (rm, rc) in reduce(&m) {
                        accumulate(&mut acc, rm, rc.mul(&c));
                    }
                } else {
                    accumulate(&mut acc, m, c);
                }
            }
        }
        Poly::from_map(acc)
    }

    pub fn powi(&self, n: u32) -> Poly {
        let mut result = Poly::constant(Rational::ONE);
        let mut base = self.clone();
        let mut n = n;
        while n > 0 {
            if n & 1 == 1 {
                result = result.mul(&base);
            }
            n >>= 1;
            if n > 0 {
                base = base.mul(&base);
            }
        }
        result
    }

    /// The polynomial as a canonical expression (a sum of products of atoms).
    pub fn to_expr(&self) -> Expr {
        Expr::linear(
            self.terms
                .iter()
                .map(|(m, c)| (m.to_expr(), c.clone()))
                .collect::<Vec<_>>(),
        )
    }

    /// Groups the terms by the part of their monomial made of the atoms `key` selects:
    /// Σ key_monomial · coefficient, the coefficient holding the other atoms.
    pub fn group_by(&self, key: impl Fn(Expr) -> bool) -> Vec<(Expr, Expr)> {
        let mut groups: FxHashMap<Mono, Vec<(Mono, Rational)>> = FxHashMap::default();
        for (m, c) in &self.terms {
            let (k, rest): (Vec<_>, Vec<_>) = m.0.iter().partition(|(v, _)| key(var_expr(*v)));
            groups
                .entry(Mono(k.into_boxed_slice()))
                .or_default()
                .push((Mono(rest.into_boxed_slice()), c.clone()));
        }
        let mut out: Vec<(Expr, Expr)> = groups
            .into_iter()
            .map(|(k, terms)| {
                (
                    k.to_expr(),
                    Poly::from_map(terms.into_iter().collect()).to_expr(),
                )
            })
            .collect();
        out.sort_by_key(|(k, _)| k.to_string());
        out
    }

    /// The terms as (monomial expression, coefficient) pairs.
    pub fn terms(&self) -> impl Iterator<Item = (Expr, &Rational)> + '_ {
        self.terms.iter().map(|(m, c)| (m.to_expr(), c))
    }
}

pub(super) fn accumulate(acc: &mut FxHashMap<Mono, Rational>, m: Mono, c: Rational) {
    match acc.get_mut(&m) {
        Some(x) => *x = x.add(&c),
        None => {
            acc.insert(m, c);
        }
    }
}

/// Rewrites sin(u)^e (e ≥ 2) as sin(u)^(e mod 2) · (1 − cos(u)²)^(e div 2).
pub(super) fn reduce(m: &Mono) -> Vec<(Mono, Rational)> {
    let mut result = vec![(Mono::one(), Rational::ONE)];
    for &(v, e) in m.0.iter() {
        let factor: Vec<(Mono, Rational)> = match is_sin(v) {
            true if e >= 2 => {
                let c = cos_of(v);
                let (half, odd) = (e / 2, e % 2);
                // (1 - c²)^half = Σ_k binom(half, k) (-1)^k c^(2k)
                let mut terms = Vec::new();
                let mut binom = Rational::ONE;
                for k in 0..=half {
                    let sign = if k % 2 == 0 {
                        binom.clone()
                    } else {
                        binom.neg()
                    };
                    let mut pairs = Vec::new();
                    if odd == 1 {
                        pairs.push((v, 1));
                    }
                    if k > 0 {
                        pairs.push((c, 2 * k));
                    }
                    pairs.sort();
                    terms.push((Mono(pairs.into_boxed_slice()), sign));
                    binom = binom.mul(&Rational::new((half - k) as i64, (k + 1) as i64));
                }
                terms
            }
            _ => vec![(Mono::var(v, e), Rational::ONE)],
        };
        let mut next = Vec::with_capacity(result.len() * factor.len());
        for (ma, ca) in &result {
            for (mb, cb) in &factor {
                next.push((ma.mul(mb), ca.mul(cb)));
            }
        }
        result = next;
    }
    result
}
