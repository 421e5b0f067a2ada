//! The expansion of expressions into the polynomial normal form (`Normalizer`): sums and
//! products multiplied out, sin and cos of sums and multiples expanded, sin² + cos² = 1 applied
//! through `Poly`'s reduction, with a memo for shared subtrees and an optional work budget.

use super::node::{Expr, Func, Node, Symbol};
use super::poly::{accumulate, plain_var, reduce, trig_vars, var_expr, Mono, Poly, Var};
use super::rational::Rational;
use rustc_hash::FxHashMap;
use std::rc::Rc;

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
}
