//! Canonical constructors: numbers, symbols, Add and Mul (flattened, collected, sorted), powers,
//! and functions with their cheap exact rules (sin and cos at multiples of π/2, parity).
//!
//! Constructors only do cheap work. They never distribute a product over a sum: expansion and the
//! trigonometric normal form live in `poly.rs`.

use super::node::{intern, Expr, Func, Node, Symbol};
use super::rational::Rational;
use std::ops;

/// The structural sort key of a term or factor: independent of creation order.
fn key(e: Expr) -> (u64, u32) {
    (e.shash(), e.id())
}

impl Expr {
    pub fn num(r: Rational) -> Expr {
        intern(Node::Num(r))
    }
    pub fn int(n: i64) -> Expr {
        Expr::num(Rational::int(n))
    }
    pub fn zero() -> Expr {
        Expr::int(0)
    }
    pub fn one() -> Expr {
        Expr::int(1)
    }
    pub fn sym(name: &str) -> Expr {
        intern(Node::Sym(Symbol::new(name)))
    }
    pub fn symbol(s: Symbol) -> Expr {
        intern(Node::Sym(s))
    }
    /// The constant π (the reserved symbol `pi`).
    pub fn pi() -> Expr {
        Expr::sym("pi")
    }

    pub fn as_num(self) -> Option<Rational> {
        match &*self.node() {
            Node::Num(r) => Some(r.clone()),
            _ => None,
        }
    }
    pub fn as_symbol(self) -> Option<Symbol> {
        match &*self.node() {
            Node::Sym(s) => Some(*s),
            _ => None,
        }
    }
    pub fn is_zero(self) -> bool {
        self.as_num().is_some_and(|r| r.is_zero())
    }
    pub fn is_one(self) -> bool {
        self.as_num().is_some_and(|r| r.is_one())
    }

    pub fn add_all(items: impl IntoIterator<Item = Expr>) -> Expr {
        let mut constant = Rational::ZERO;
        let mut terms = Vec::new();
        for e in items {
            push_term(e, &Rational::ONE, &mut constant, &mut terms);
        }
        finish_add(constant, terms)
    }

    /// Σ coefficient · expression, the workhorse of linear combinations.
    pub fn linear(items: impl IntoIterator<Item = (Expr, Rational)>) -> Expr {
        let mut constant = Rational::ZERO;
        let mut terms = Vec::new();
        for (e, k) in items {
            if !k.is_zero() {
                push_term(e, &k, &mut constant, &mut terms);
            }
        }
        finish_add(constant, terms)
    }

    pub fn mul_all(items: impl IntoIterator<Item = Expr>) -> Expr {
        let mut coeff = Rational::ONE;
        let mut factors = Vec::new();
        for e in items {
            push_factor(e, &Rational::ONE, &mut coeff, &mut factors);
        }
        finish_mul(coeff, factors)
    }

    /// self^exponent.
    pub fn pow(self, exponent: Rational) -> Expr {
        if exponent.is_zero() {
            return Expr::one();
        }
        if exponent.is_one() {
            return self;
        }
        let mut coeff = Rational::ONE;
        let mut factors = Vec::new();
        push_factor(self, &exponent, &mut coeff, &mut factors);
        finish_mul(coeff, factors)
    }
    pub fn powi(self, n: i64) -> Expr {
        self.pow(Rational::int(n))
    }
    pub fn sqrt(self) -> Expr {
        self.pow(Rational::new(1, 2))
    }
    pub fn recip(self) -> Expr {
        self.powi(-1)
    }
    pub fn scale(self, k: &Rational) -> Expr {
        Expr::linear([(self, k.clone())])
    }

    pub fn sin(self) -> Expr {
        trig(Func::Sin, self)
    }
    pub fn cos(self) -> Expr {
        trig(Func::Cos, self)
    }
    pub fn tan(self) -> Expr {
        if self.is_zero() {
            return Expr::zero();
        }
        // Parity first, so that tan(atan(−z)) = tan(−atan(z)) still meets the rule below.
        if self.looks_negative() {
            return -(-self).tan();
        }
        // tan(atan(z)) = z for every real z.
        if let Node::Fun(Func::Atan, args) = &*self.node() {
            return args[0];
        }
        odd(Func::Tan, self)
    }
    pub fn atan(self) -> Expr {
        if self.is_zero() {
            return Expr::zero();
        }
        odd(Func::Atan, self)
    }
    pub fn atan2(y: Expr, x: Expr) -> Expr {
        if y.is_zero() && x.as_num().is_some_and(|r| !r.is_negative() && !r.is_zero()) {
            return Expr::zero();
        }
        intern(Node::Fun(Func::Atan2, Box::new([y, x])))
    }
    pub fn sign(self) -> Expr {
        if let Some(r) = self.as_num() {
            return Expr::int(if r.is_zero() {
                0
            } else if r.is_negative() {
                -1
            } else {
                1
            });
        }
        odd(Func::Sign, self)
    }

    /// Applies a function by its tag (used by the parser, substitution and the normal form).
    pub fn apply(f: Func, args: &[Expr]) -> Expr {
        match f {
            Func::Sin => args[0].sin(),
            Func::Cos => args[0].cos(),
            Func::Tan => args[0].tan(),
            Func::Atan => args[0].atan(),
            Func::Atan2 => Expr::atan2(args[0], args[1]),
            Func::Sign => args[0].sign(),
        }
    }

    /// True when the canonical form reads as a negated expression (so f(-x) rules apply).
    pub fn looks_negative(self) -> bool {
        match &*self.node() {
            Node::Num(r) => r.is_negative(),
            Node::Mul(c, _) => c.is_negative(),
            Node::Add(_, ts) => ts[0].1.is_negative(),
            _ => false,
        }
    }
}

fn push_term(
    e: Expr,
    scale: &Rational,
    constant: &mut Rational,
    terms: &mut Vec<(Expr, Rational)>,
) {
    match &*e.node() {
        Node::Num(r) => *constant = constant.add(&scale.mul(r)),
        Node::Add(c, ts) => {
            *constant = constant.add(&scale.mul(c));
            for (t, k) in ts.iter() {
                terms.push((*t, scale.mul(k)));
            }
        }
        Node::Mul(c, fs) if !c.is_one() => {
            terms.push((mul_canonical(Rational::ONE, fs.to_vec()), scale.mul(c)))
        }
        _ => terms.push((e, scale.clone())),
    }
}

fn finish_add(constant: Rational, mut terms: Vec<(Expr, Rational)>) -> Expr {
    terms.sort_by_key(|(e, _)| key(*e));
    let mut merged: Vec<(Expr, Rational)> = Vec::with_capacity(terms.len());
    for (e, k) in terms {
        match merged.last_mut() {
            Some((last, acc)) if *last == e => *acc = acc.add(&k),
            _ => merged.push((e, k)),
        }
    }
    merged.retain(|(_, k)| !k.is_zero());
    if merged.is_empty() {
        return Expr::num(constant);
    }
    if constant.is_zero() && merged.len() == 1 {
        let (t, k) = merged.pop().expect("one term");
        return scale_term(t, k);
    }
    intern(Node::Add(constant, merged.into_boxed_slice()))
}

/// k · t for a term t that carries no coefficient of its own.
fn scale_term(t: Expr, k: Rational) -> Expr {
    if k.is_one() {
        return t;
    }
    match &*t.node() {
        Node::Mul(_, fs) => mul_canonical(k, fs.to_vec()),
        _ => mul_canonical(k, vec![(t, Rational::ONE)]),
    }
}

fn push_factor(e: Expr, exp: &Rational, coeff: &mut Rational, factors: &mut Vec<(Expr, Rational)>) {
    let node = e.node();
    match &*node {
        Node::Num(r) if exp.is_integer() => match r.powi(exp.as_i64().unwrap_or(1)) {
            Some(p) => *coeff = coeff.mul(&p),
            None => factors.push((e, exp.clone())),
        },
        Node::Mul(c, fs) if exp.is_integer() => {
            let n = exp.as_i64().unwrap_or(1);
            match c.powi(n) {
                Some(p) => *coeff = coeff.mul(&p),
                None => factors.push((Expr::num(c.clone()), exp.clone())),
            }
            for (b, k) in fs.iter() {
                factors.push((*b, k.mul(exp)));
            }
        }
        _ => factors.push((e, exp.clone())),
    }
}

fn finish_mul(coeff: Rational, mut factors: Vec<(Expr, Rational)>) -> Expr {
    if coeff.is_zero() {
        return Expr::zero();
    }
    factors.sort_by_key(|(e, _)| key(*e));
    let mut merged: Vec<(Expr, Rational)> = Vec::with_capacity(factors.len());
    for (b, k) in factors {
        match merged.last_mut() {
            Some((last, acc)) if *last == b => *acc = acc.add(&k),
            _ => merged.push((b, k)),
        }
    }
    merged.retain(|(_, k)| !k.is_zero());
    let mut coeff = coeff;
    let mut kept = Vec::with_capacity(merged.len());
    for (b, k) in merged {
        if let (Some(r), Some(n)) = (b.as_num(), k.as_i64()) {
            if let Some(p) = r.powi(n) {
                coeff = coeff.mul(&p);
                continue;
            }
        }
        kept.push((b, k));
    }
    mul_canonical(coeff, kept)
}

/// Interns a Mul whose factors are already merged and sorted.
fn mul_canonical(coeff: Rational, factors: Vec<(Expr, Rational)>) -> Expr {
    if coeff.is_zero() {
        return Expr::zero();
    }
    if factors.is_empty() {
        return Expr::num(coeff);
    }
    if coeff.is_one() && factors.len() == 1 && factors[0].1.is_one() {
        return factors[0].0;
    }
    intern(Node::Mul(coeff, factors.into_boxed_slice()))
}

/// f(-x) = -f(x) for the odd functions.
fn odd(f: Func, x: Expr) -> Expr {
    if x.looks_negative() {
        -intern(Node::Fun(f, Box::new([-x])))
    } else {
        intern(Node::Fun(f, Box::new([x])))
    }
}

/// Splits x into (rest, k) with x = rest + k·π.
fn split_pi(x: Expr) -> (Expr, Rational) {
    let pi = Expr::pi();
    if x == pi {
        return (Expr::zero(), Rational::ONE);
    }
    match &*x.node() {
        Node::Mul(c, fs) if fs.len() == 1 && fs[0].0 == pi && fs[0].1.is_one() => {
            (Expr::zero(), c.clone())
        }
        Node::Add(c, ts) => match ts.iter().find(|(t, _)| *t == pi) {
            Some((_, k)) => {
                let rest = ts
                    .iter()
                    .filter(|(t, _)| *t != pi)
                    .map(|(t, k)| (*t, k.clone()));
                (
                    Expr::linear(rest.chain([(Expr::num(c.clone()), Rational::ONE)])),
                    k.clone(),
                )
            }
            None => (x, Rational::ZERO),
        },
        _ => (x, Rational::ZERO),
    }
}

/// sin and cos: shifts by multiples of π/2 fold exactly, the parity rules make the argument canonical.
fn trig(f: Func, x: Expr) -> Expr {
    let (rest, k) = split_pi(x);
    let two_k = k.mul(&Rational::int(2));
    let m = two_k.floor();
    let frac = k.sub(&m.mul(&Rational::new(1, 2)));
    let rest = if frac.is_zero() {
        rest
    } else {
        rest + Expr::pi().scale(&frac)
    };
    let quarter = m.as_i64().map(|q| q.rem_euclid(4)).unwrap_or(0);
    // sin(y + qπ/2) and cos(y + qπ/2) as ±sin(y) or ±cos(y).
    let (g, negate) = match (f, quarter) {
        (Func::Sin, 0) => (Func::Sin, false),
        (Func::Sin, 1) => (Func::Cos, false),
        (Func::Sin, 2) => (Func::Sin, true),
        (Func::Sin, _) => (Func::Cos, true),
        (_, 0) => (Func::Cos, false),
        (_, 1) => (Func::Sin, true),
        (_, 2) => (Func::Cos, true),
        (_, _) => (Func::Sin, false),
    };
    let base = if rest.is_zero() {
        Expr::int(if g == Func::Sin { 0 } else { 1 })
    } else if g == Func::Sin {
        odd(Func::Sin, rest)
    } else if rest.looks_negative() {
        intern(Node::Fun(Func::Cos, Box::new([-rest])))
    } else {
        intern(Node::Fun(Func::Cos, Box::new([rest])))
    };
    if negate {
        -base
    } else {
        base
    }
}

impl ops::Add for Expr {
    type Output = Expr;
    fn add(self, o: Expr) -> Expr {
        Expr::add_all([self, o])
    }
}
impl ops::Sub for Expr {
    type Output = Expr;
    fn sub(self, o: Expr) -> Expr {
        Expr::linear([(self, Rational::ONE), (o, Rational::MINUS_ONE)])
    }
}
impl ops::Mul for Expr {
    type Output = Expr;
    fn mul(self, o: Expr) -> Expr {
        if self.is_zero() || o.is_zero() {
            return Expr::zero();
        }
        if self.is_one() {
            return o;
        }
        if o.is_one() {
            return self;
        }
        Expr::mul_all([self, o])
    }
}
impl ops::Div for Expr {
    type Output = Expr;
    // Division is multiplication by the inverse in the canonical form.
    #[allow(clippy::suspicious_arithmetic_impl)]
    fn div(self, o: Expr) -> Expr {
        self * o.recip()
    }
}
impl ops::Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        self.scale(&Rational::MINUS_ONE)
    }
}
impl ops::AddAssign for Expr {
    fn add_assign(&mut self, o: Expr) {
        *self = *self + o;
    }
}
impl ops::SubAssign for Expr {
    fn sub_assign(&mut self, o: Expr) {
        *self = *self - o;
    }
}
impl ops::MulAssign for Expr {
    fn mul_assign(&mut self, o: Expr) {
        *self = *self * o;
    }
}
impl From<i64> for Expr {
    fn from(n: i64) -> Expr {
        Expr::int(n)
    }
}
impl From<Rational> for Expr {
    fn from(r: Rational) -> Expr {
        Expr::num(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn add_collects_and_is_order_free() {
        let (x, y) = (Expr::sym("x"), Expr::sym("y"));
        assert_eq!(x + y, y + x);
        assert_eq!(x + x, Expr::int(2) * x);
        assert_eq!((x + y) - y, x);
        assert_eq!(x - x, Expr::zero());
        assert_eq!(
            (x + Expr::int(1)) + (y + Expr::int(2)),
            Expr::add_all([y, x, Expr::int(3)])
        );
    }

    #[test]
    fn mul_collects_powers() {
        let (x, y) = (Expr::sym("x"), Expr::sym("y"));
        assert_eq!(x * y, y * x);
        assert_eq!(x * x, x.powi(2));
        assert_eq!(x * x.recip(), Expr::one());
        assert_eq!(
            (Expr::int(2) * x) * (Expr::int(3) * y),
            Expr::int(6) * (x * y)
        );
        assert_eq!(Expr::int(2).sqrt() * Expr::int(2).sqrt(), Expr::int(2));
        assert_eq!((x * y).powi(2), x.powi(2) * y.powi(2));
    }

    #[test]
    fn trig_at_multiples_of_half_pi() {
        let pi = Expr::pi();
        let half = Rational::new(1, 2);
        assert_eq!(pi.scale(&half).sin(), Expr::one());
        assert_eq!(pi.scale(&half).cos(), Expr::zero());
        assert_eq!(pi.cos(), Expr::int(-1));
        assert_eq!(pi.scale(&Rational::new(-1, 2)).sin(), Expr::int(-1));
        assert_eq!(pi.scale(&Rational::int(3)).sin(), Expr::zero());
        let q = Expr::sym("q");
        assert_eq!((q + pi.scale(&half)).cos(), -q.sin());
        assert_eq!((-q).sin(), -q.sin());
        assert_eq!((-q).cos(), q.cos());
        let third = pi.scale(&Rational::new(1, 3));
        assert_eq!(third.sin().to_string(), "sin(pi/3)");
        assert_eq!(Expr::sym("alpha").cos().to_string(), "cos(alpha)");
    }
}
