//! The polynomial normal form: an expression expanded into a sparse polynomial with rational
//! coefficients over atoms (symbols, sin(u), cos(u), and whatever is not polynomial), with
//! sin(u)² rewritten as 1 − cos(u)², and sin and cos of sums and integer multiples expanded.
//!
//! Monomials with every sine exponent below 2 form a basis of the polynomial ring modulo
//! sin² + cos² − 1, so two equal trigonometric polynomials have the same normal form: equality
//! is exact and decidable. Atoms are numbered per thread; the printers never use those numbers.

use super::node::{intern, Expr, Func, Node, Symbol};
use super::rational::Rational;
use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::rc::Rc;

/// A variable: an index into the atom table; sines carry `SIN`, and the cosine of the same
/// argument is the next index, so the rewriting rule needs no table look-up.
type Var = u32;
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

fn plain_var(e: Expr) -> Var {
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
fn trig_vars(u: Expr) -> (Var, Var) {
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

fn var_expr(v: Var) -> Expr {
    ATOMS.with(|a| a.borrow().exprs[(v & !SIN) as usize])
}

/// A monomial: (variable, exponent) pairs sorted by variable, exponents non-zero.
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug, Default)]
pub struct Mono(Box<[(Var, i32)]>);

impl Mono {
    fn one() -> Mono {
        Mono(Box::new([]))
    }
    fn var(v: Var, e: i32) -> Mono {
        Mono(Box::new([(v, e)]))
    }
    fn mul(&self, o: &Mono) -> Mono {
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
    fn needs_reduction(&self) -> bool {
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
    terms: Vec<(Mono, Rational)>,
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
    fn var(v: Var) -> Poly {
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

    fn from_map(map: FxHashMap<Mono, Rational>) -> Poly {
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

fn accumulate(acc: &mut FxHashMap<Mono, Rational>, m: Mono, c: Rational) {
    match acc.get_mut(&m) {
        Some(x) => *x = x.add(&c),
        None => {
            acc.insert(m, c);
        }
    }
}

/// Rewrites sin(u)^e (e ≥ 2) as sin(u)^(e mod 2) · (1 − cos(u)²)^(e div 2).
fn reduce(m: &Mono) -> Vec<(Mono, Rational)> {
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

/// Expands expressions into normal form; reuse one for expressions that share subtrees.
///
/// `with_budget` bounds the work: every term formed (each pair of a product, each term kept)
/// is counted, and once the count passes the budget every further expansion gives zero at once,
/// so an expansion that would take hours and gigabytes stops in a moment; `exceeded` tells the
/// caller to discard the result.
#[derive(Default)]
pub struct Normalizer {
    memo: FxHashMap<Expr, Rc<Poly>>,
    /// ∂(atom)/∂x in normal form.
    atom_derivatives: FxHashMap<(Var, Symbol), Rc<Poly>>,
    budget: Option<u64>,
    spent: u64,
}

impl Normalizer {
    pub fn new() -> Self {
        Self::default()
    }

    /// A normalizer that stops expanding after `terms` terms formed.
    pub fn with_budget(terms: u64) -> Self {
        Normalizer {
            budget: Some(terms),
            ..Self::default()
        }
    }

    /// The budget was passed: the results are not the normal form.
    pub fn exceeded(&self) -> bool {
        self.budget.is_some_and(|b| self.spent > b)
    }

    /// The terms formed so far.
    pub fn spent(&self) -> u64 {
        self.spent
    }

    /// Counts `terms` of work; false once the budget is passed.
    pub fn charge(&mut self, terms: u64) -> bool {
        self.spent = self.spent.saturating_add(terms);
        !self.exceeded()
    }

    pub fn poly(&mut self, e: Expr) -> Rc<Poly> {
        if let Some(p) = self.memo.get(&e) {
            return p.clone();
        }
        if self.exceeded() {
            return Rc::new(Poly::zero());
        }
        let p = Rc::new(self.compute(e));
        self.charge(p.len() as u64);
        self.memo.insert(e, p.clone());
        p
    }

    /// The normal form as an expression.
    pub fn normalize(&mut self, e: Expr) -> Expr {
        self.poly(e).to_expr()
    }

    /// ∂p/∂x computed on the normal form itself: linear in the number of terms, with no
    /// re-expansion of the products that built p.
    pub fn diff(&mut self, p: &Poly, x: Symbol) -> Poly {
        if !self.charge(p.len() as u64) {
            return Poly::zero();
        }
        let mut acc: FxHashMap<Mono, Rational> = FxHashMap::default();
        for (m, c) in &p.terms {
            for (k, &(v, e)) in m.0.iter().enumerate() {
                let dv = self.atom_derivative(v, x);
                if dv.is_zero() {
                    continue;
                }
                let mut rest: Vec<(Var, i32)> = m.0.to_vec();
                if e == 1 {
                    rest.remove(k);
                } else {
                    rest[k].1 -= 1;
                }
                let rest = Mono(rest.into_boxed_slice());
                let coef = c.mul(&Rational::int(e as i64));
                for (dm, dc) in &dv.terms {
                    let prod = rest.mul(dm);
                    let cc = coef.mul(dc);
                    if prod.needs_reduction() {
                        for (rm, rc) in reduce(&prod) {
                            accumulate(&mut acc, rm, rc.mul(&cc));
                        }
                    } else {
                        accumulate(&mut acc, prod, cc);
                    }
                }
            }
        }
        Poly::from_map(acc)
    }

    fn atom_derivative(&mut self, v: Var, x: Symbol) -> Rc<Poly> {
        if let Some(p) = self.atom_derivatives.get(&(v, x)) {
            return p.clone();
        }
        let d = super::diff::diff(var_expr(v), x);
        let p = self.poly(d);
        self.atom_derivatives.insert((v, x), p.clone());
        p
    }

    fn compute(&mut self, e: Expr) -> Poly {
        match &*e.node() {
            Node::Num(r) => Poly::constant(r.clone()),
            Node::Sym(_) => Poly::var(plain_var(e)),
            Node::Add(c, ts) => {
                // One accumulator for the whole sum: merging term by term would be quadratic.
                let mut acc: FxHashMap<Mono, Rational> = FxHashMap::default();
                if !c.is_zero() {
                    acc.insert(Mono::one(), c.clone());
                }
                for (t, k) in ts.iter() {
                    let p = self.poly(*t);
                    for (m, x) in &p.terms {
                        accumulate(&mut acc, m.clone(), x.mul(k));
                    }
                }
                Poly::from_map(acc)
            }
            Node::Mul(c, fs) => {
                let mut acc = Poly::constant(c.clone());
                for (b, k) in fs.iter() {
                    let p = self.power(*b, k);
                    if !self.charge(acc.len() as u64 * p.len() as u64) {
                        return Poly::zero();
                    }
                    acc = acc.mul(&p);
                }
                acc
            }
            Node::Fun(f, args) => self.function(*f, args),
        }
    }

    fn power(&mut self, b: Expr, k: &Rational) -> Poly {
        let base = self.poly(b);
        match k.as_i64() {
            Some(n) if n > 0 => {
                let estimate = (base.len() as u64).saturating_pow(n.min(64) as u32);
                if !self.charge(estimate) {
                    return Poly::zero();
                }
                base.powi(n as u32)
            }
            Some(n) if n < 0 => match base.terms.as_slice() {
                // (c·m)^n = c^n · m^n for a single term: exponents scale by n.
                [(m, c)] => {
                    let mono = Mono(m.0.iter().map(|&(v, e)| (v, e * n as i32)).collect());
                    let coef = c.powi(n).unwrap_or(Rational::ONE);
                    if mono.needs_reduction() {
                        Poly::from_map(
                            reduce(&mono)
                                .into_iter()
                                .map(|(m, r)| (m, r.mul(&coef)))
                                .collect(),
                        )
                    } else {
                        Poly {
                            terms: vec![(mono, coef)],
                        }
                    }
                }
                _ => Poly::var(plain_var(base.to_expr().pow(k.clone()))),
            },
            _ => Poly::var(plain_var(base.to_expr().pow(k.clone()))),
        }
    }

    fn function(&mut self, f: Func, args: &[Expr]) -> Poly {
        match f {
            Func::Sin | Func::Cos => {
                let arg = self.poly(args[0]);
                let (s, c) = trig_of(&arg);
                if f == Func::Sin {
                    s
                } else {
                    c
                }
            }
            _ => {
                let a: Vec<Expr> = args.iter().map(|x| self.normalize(*x)).collect();
                let e = Expr::apply(f, &a);
                match &*e.node() {
                    Node::Fun(..) => Poly::var(plain_var(e)),
                    _ => (*self.poly(e)).clone(),
                }
            }
        }
    }
}

fn pair_of(u: Expr) -> (Poly, Poly) {
    let (s, c) = trig_vars(u);
    (Poly::var(s), Poly::var(c))
}

/// (sin, cos) of a polynomial argument; sums and integer multiples are expanded.
fn trig_of(arg: &Poly) -> (Poly, Poly) {
    let linear = arg
        .terms
        .iter()
        .all(|(m, _)| m.0.is_empty() || (m.0.len() == 1 && m.0[0].1 == 1));
    if !linear {
        let u = arg.to_expr();
        return if u.looks_negative() {
            let (s, c) = pair_of(-u);
            (s.scale(&Rational::MINUS_ONE), c)
        } else {
            pair_of(u)
        };
    }
    let pi = Expr::pi();
    let mut acc = (Poly::zero(), Poly::constant(Rational::ONE));
    for (m, k) in &arg.terms {
        let part = if m.0.is_empty() {
            let (s, c) = pair_of(Expr::num(k.abs()));
            if k.is_negative() {
                (s.scale(&Rational::MINUS_ONE), c)
            } else {
                (s, c)
            }
        } else {
            let x = var_expr(m.0[0].0);
            if x == pi {
                pi_multiple(k)
            } else if let Some(n) = k.as_i64() {
                multiple_angle(x, n)
            } else {
                let (s, c) = pair_of(x.scale(&k.abs()));
                if k.is_negative() {
                    (s.scale(&Rational::MINUS_ONE), c)
                } else {
                    (s, c)
                }
            }
        };
        // sin(a + b) = sa cb + ca sb, cos(a + b) = ca cb - sa sb
        let s = acc.0.mul(&part.1).add(&acc.1.mul(&part.0));
        let c = acc.1.mul(&part.1).sub(&acc.0.mul(&part.0));
        acc = (s, c);
    }
    acc
}

/// (sin, cos) of k·π: exact at multiples of π/2, otherwise atoms with k reduced to [0, 1).
fn pi_multiple(k: &Rational) -> (Poly, Poly) {
    let two = Rational::int(2);
    let mut r = k.sub(&two.mul(&k.mul(&Rational::new(1, 2)).floor()));
    let mut sign = Rational::ONE;
    if r >= Rational::ONE {
        r = r.sub(&Rational::ONE);
        sign = Rational::MINUS_ONE;
    }
    let (s, c) = if r.is_zero() {
        (Poly::zero(), Poly::constant(Rational::ONE))
    } else if r == Rational::new(1, 2) {
        (Poly::constant(Rational::ONE), Poly::zero())
    } else {
        pair_of(Expr::pi().scale(&r))
    };
    (s.scale(&sign), c.scale(&sign))
}

/// (sin(n x), cos(n x)) as polynomials in sin(x), cos(x).
fn multiple_angle(x: Expr, n: i64) -> (Poly, Poly) {
    let (s1, c1) = pair_of(x);
    let mut acc = (Poly::zero(), Poly::constant(Rational::ONE));
    for _ in 0..n.unsigned_abs() {
        let s = acc.0.mul(&c1).add(&acc.1.mul(&s1));
        let c = acc.1.mul(&c1).sub(&acc.0.mul(&s1));
        acc = (s, c);
    }
    if n < 0 {
        acc.0 = acc.0.scale(&Rational::MINUS_ONE);
    }
    acc
}

/// The normal form of one expression.
pub fn normal_form(e: Expr) -> Expr {
    Normalizer::new().normalize(e)
}

/// Exact equality of two expressions modulo expansion and sin² + cos² = 1.
pub fn equivalent(a: Expr, b: Expr) -> bool {
    Normalizer::new().poly(a - b).is_zero()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::parse;

    #[test]
    fn a_budget_stops_an_expansion() {
        // (x1 + … + x12)^4 has 1 365 terms and forms far more on the way.
        let sum = (1..=12)
            .map(|k| format!("x{k}"))
            .collect::<Vec<_>>()
            .join(" + ");
        let e = parse(&format!("({sum})^4")).unwrap();
        let full = Normalizer::new().poly(e);
        assert_eq!(full.len(), 1365);
        let mut within = Normalizer::with_budget(1_000_000);
        assert_eq!(*within.poly(e), *full);
        assert!(!within.exceeded() && within.spent() > 1365);
        let mut small = Normalizer::with_budget(1000);
        small.poly(e);
        assert!(small.exceeded());
        // Once passed, further expansions cost nothing and give zero.
        let spent = small.spent();
        assert!(small.poly(parse("(a + b)^2").unwrap()).is_zero());
        assert_eq!(small.spent(), spent);
    }

    fn nf(s: &str) -> String {
        normal_form(parse(s).unwrap()).to_string()
    }

    #[test]
    fn pythagoras_and_expansion() {
        assert_eq!(
            nf("m2*(l2^2*sin(q)^2 + l2^2*cos(q)^2) + I2"),
            "I2 + l2^2*m2"
        );
        assert_eq!(nf("(x + y)^2 - x^2 - y^2"), "2*x*y");
        assert_eq!(nf("sin(q)^4 + 2*sin(q)^2*cos(q)^2 + cos(q)^4"), "1");
        assert!(equivalent(
            parse("sin(2*q)").unwrap(),
            parse("2*sin(q)*cos(q)").unwrap()
        ));
        assert!(equivalent(
            parse("cos(a + b)").unwrap(),
            parse("cos(a)*cos(b) - sin(a)*sin(b)").unwrap()
        ));
        assert!(equivalent(
            parse("sin(q + pi/2)").unwrap(),
            parse("cos(q)").unwrap()
        ));
        assert!(equivalent(
            parse("sin(q - pi)").unwrap(),
            parse("-sin(q)").unwrap()
        ));
        assert!(!equivalent(
            parse("sin(q)^2").unwrap(),
            parse("cos(q)^2").unwrap()
        ));
    }

    #[test]
    fn derivative_of_the_normal_form() {
        for (src, x) in [
            ("sin(q)^3*cos(q)*a + q^2*sin(2*q)", "q"),
            ("x^2*y + sqrt(x)*cos(x*y)", "x"),
            ("1/(x*y) + x", "x"),
        ] {
            let e = parse(src).unwrap();
            let mut n = Normalizer::new();
            let p = n.poly(e);
            let via_poly = n.diff(&p, Symbol::new(x));
            let via_expr = n.poly(crate::expr::diff(e, Symbol::new(x)));
            assert_eq!(via_poly, *via_expr, "{src}");
        }
    }

    #[test]
    fn inverses_of_monomials_cancel() {
        assert_eq!(nf("x*y/x"), "y");
        assert_eq!(nf("(x^2*y)^-1 * x"), "1/(x*y)");
        assert_eq!(nf("1/(x + y) * (x + y)"), "1");
    }
}
