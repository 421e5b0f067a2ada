//! Arithmetic modulo a large prime, for fast exact linear algebra: a matrix sampled at random
//! points is row-reduced modulo several 62-bit primes, and the rational results are rebuilt by
//! Chinese remaindering and rational reconstruction (Wang's algorithm).
//!
//! The prime in use is per thread (`with_prime`), so `Fp` can serve as a [`Scalar`].

use crate::expr::{Expr, Func, Node, Rational, Symbol};
use crate::scalar::Scalar;
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};
use rustc_hash::FxHashMap;
use std::cell::Cell;
use std::ops::{Add, Mul, Neg, Sub};

thread_local! {
    static PRIME: Cell<u64> = const { Cell::new(2305843009213693951) };
}

fn prime() -> u64 {
    PRIME.with(|p| p.get())
}

/// Runs `f` with arithmetic modulo `p`; the thread's prime before is restored when `f` returns or
/// panics.
pub fn with_prime<T>(p: u64, f: impl FnOnce() -> T) -> T {
    struct Restore(u64);
    impl Drop for Restore {
        fn drop(&mut self) {
            PRIME.with(|c| c.set(self.0));
        }
    }
    let _restore = Restore(PRIME.with(|c| c.replace(p)));
    f()
}

/// An element of ℤ/pℤ for the thread's prime.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Fp(pub u64);

impl Fp {
    pub fn new(x: u64) -> Fp {
        Fp(x % prime())
    }
    pub fn from_i64(x: i64) -> Fp {
        let p = prime() as i128;
        Fp((x as i128).rem_euclid(p) as u64)
    }
    pub fn pow(self, mut e: u64) -> Fp {
        let (mut base, mut acc) = (self, Fp(1));
        while e > 0 {
            if e & 1 == 1 {
                acc = acc * base;
            }
            base = base * base;
            e >>= 1;
        }
        acc
    }
    /// None for zero.
    pub fn inv(self) -> Option<Fp> {
        (self.0 != 0).then(|| self.pow(prime() - 2))
    }
    /// The rational's residue; None when p divides its denominator.
    pub fn from_rational(r: &Rational) -> Option<Fp> {
        match r.as_small() {
            Some((n, d)) => Fp::from_i64(d).inv().map(|di| Fp::from_i64(n) * di),
            None => {
                let p = BigInt::from(prime());
                let (n, d) = r.big_parts();
                let red = |x: &BigInt| Fp(x.mod_floor(&p).to_u64().expect("below p"));
                red(&d).inv().map(|di| red(&n) * di)
            }
        }
    }
}

impl Add for Fp {
    type Output = Fp;
    fn add(self, o: Fp) -> Fp {
        let s = self.0 as u128 + o.0 as u128;
        Fp((s % prime() as u128) as u64)
    }
}
impl Sub for Fp {
    type Output = Fp;
    fn sub(self, o: Fp) -> Fp {
        let p = prime();
        Fp(if self.0 >= o.0 {
            self.0 - o.0
        } else {
            p - (o.0 - self.0)
        })
    }
}
impl Mul for Fp {
    type Output = Fp;
    fn mul(self, o: Fp) -> Fp {
        Fp(((self.0 as u128 * o.0 as u128) % prime() as u128) as u64)
    }
}
impl Neg for Fp {
    type Output = Fp;
    fn neg(self) -> Fp {
        Fp(if self.0 == 0 { 0 } else { prime() - self.0 })
    }
}

impl Scalar for Fp {
    fn zero() -> Self {
        Fp(0)
    }
    fn one() -> Self {
        Fp(1)
    }
    fn from_i64(n: i64) -> Self {
        Fp::from_i64(n)
    }
    /// The sign of the representative in (−p/2, p/2).
    fn sign(&self) -> Self {
        if self.0 == 0 {
            Fp(0)
        } else if self.0 <= prime() / 2 {
            Fp(1)
        } else {
            -Fp(1)
        }
    }
    fn is_exact_zero(&self) -> bool {
        self.0 == 0
    }
    fn half(&self) -> Self {
        // p is odd: (x + p)/2 when x is odd.
        let p = prime();
        Fp(if self.0.is_multiple_of(2) {
            self.0 / 2
        } else {
            (self.0 / 2) + (p / 2) + 1
        })
    }
}

/// Values modulo p for an evaluation: symbols, and (cos, sin) for each sin/cos argument.
#[derive(Clone, Debug, Default)]
pub struct ModPoint {
    pub symbols: FxHashMap<Symbol, Fp>,
    pub trig: FxHashMap<Expr, (Fp, Fp)>,
}

/// Evaluates expressions modulo the thread's prime, memoised over the DAG.
pub struct ModEvaluator<'a> {
    point: &'a ModPoint,
    memo: FxHashMap<Expr, Fp>,
}

/// Why an expression has no value modulo the prime at a point.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ModError {
    #[error("the prime divides a denominator")]
    DenominatorDivisible,
    #[error("symbol `{0}` has no value")]
    NoValue(String),
    #[error("`{0}` has no exact value")]
    NotExact(String),
    #[error("division by zero")]
    DivisionByZero,
}

impl<'a> ModEvaluator<'a> {
    pub fn new(point: &'a ModPoint) -> Self {
        ModEvaluator {
            point,
            memo: FxHashMap::default(),
        }
    }

    pub fn eval(&mut self, e: Expr) -> Result<Fp, ModError> {
        if let Some(v) = self.memo.get(&e) {
            return Ok(*v);
        }
        let num = |r: &Rational| Fp::from_rational(r).ok_or(ModError::DenominatorDivisible);
        let v = match &*e.node() {
            Node::Num(r) => num(r)?,
            Node::Sym(s) => *self
                .point
                .symbols
                .get(s)
                .ok_or_else(|| ModError::NoValue(s.name().to_string()))?,
            Node::Add(c, ts) => {
                let mut acc = num(c)?;
                for (t, k) in ts.iter() {
                    acc = acc + num(k)? * self.eval(*t)?;
                }
                acc
            }
            Node::Mul(c, fs) => {
                let mut acc = num(c)?;
                for (b, k) in fs.iter() {
                    let n = k
                        .as_i64()
                        .ok_or_else(|| ModError::NotExact(e.to_string()))?;
                    let x = self.eval(*b)?;
                    let x = if n < 0 {
                        x.inv().ok_or(ModError::DivisionByZero)?
                    } else {
                        x
                    };
                    acc = acc * x.pow(n.unsigned_abs());
                }
                acc
            }
            Node::Fun(f @ (Func::Sin | Func::Cos), args) => {
                let (c, s) = self
                    .point
                    .trig
                    .get(&args[0])
                    .ok_or_else(|| ModError::NotExact(e.to_string()))?;
                if *f == Func::Sin {
                    *s
                } else {
                    *c
                }
            }
            Node::Fun(Func::Sign, args) => self.eval(args[0])?.sign(),
            Node::Fun(..) => return Err(ModError::NotExact(e.to_string())),
        };
        self.memo.insert(e, v);
        Ok(v)
    }
}

fn is_prime(n: u64) -> bool {
    if n < 2 {
        return false;
    }
    for p in [2u64, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37] {
        if n.is_multiple_of(p) {
            return n == p;
        }
    }
    let (mut d, mut s) = (n - 1, 0);
    while d % 2 == 0 {
        d /= 2;
        s += 1;
    }
    let mulmod = |a: u64, b: u64| ((a as u128 * b as u128) % n as u128) as u64;
    let powmod = |mut b: u64, mut e: u64| {
        let mut acc = 1u64;
        while e > 0 {
            if e & 1 == 1 {
                acc = mulmod(acc, b);
            }
            b = mulmod(b, b);
            e >>= 1;
        }
        acc
    };
    // These bases decide primality for every 64-bit integer.
    'bases: for a in [2u64, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37] {
        let mut x = powmod(a, d);
        if x == 1 || x == n - 1 {
            continue;
        }
        for _ in 1..s {
            x = mulmod(x, x);
            if x == n - 1 {
                continue 'bases;
            }
        }
        return false;
    }
    true
}

/// The k largest primes below 2⁶², in decreasing order.
pub fn primes(k: usize) -> Vec<u64> {
    let mut out = Vec::with_capacity(k);
    let mut n = (1u64 << 62) - 1;
    while out.len() < k {
        if is_prime(n) {
            out.push(n);
        }
        n -= 2;
    }
    out
}

/// Chinese remaindering: x ≡ residues[i] (mod moduli[i]) → x mod Π moduli.
pub fn crt(residues: &[u64], moduli: &[u64]) -> (BigInt, BigInt) {
    let mut x = BigInt::zero();
    let mut m = BigInt::one();
    for (&r, &p) in residues.iter().zip(moduli) {
        let p = BigInt::from(p);
        // x + m·t ≡ r (mod p)
        let inv = m.mod_floor(&p).modpow(&(&p - 2), &p);
        let t = ((BigInt::from(r) - &x).mod_floor(&p) * inv).mod_floor(&p);
        x += &m * t;
        m *= p;
    }
    (x, m)
}

/// The rational n/d ≡ x (mod m) with |n|, d below √(m/2), if there is one.
pub fn reconstruct(x: &BigInt, m: &BigInt) -> Option<Rational> {
    let half: BigInt = m / 2;
    let bound = half.sqrt();
    let (mut r0, mut r1) = (m.clone(), x.mod_floor(m));
    let (mut t0, mut t1) = (BigInt::zero(), BigInt::one());
    while r1 > bound {
        let q = &r0 / &r1;
        (r0, r1) = (r1.clone(), &r0 - &q * &r1);
        (t0, t1) = (t1.clone(), &t0 - &q * &t1);
    }
    if t1.is_zero() || t1.abs() > bound {
        return None;
    }
    let (n, d) = if t1.is_negative() {
        (-r1, -t1)
    } else {
        (r1, t1)
    };
    Some(Rational::from_big_parts(n, d))
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_prime_is_restored_after_a_panic() {
        let before = super::prime();
        let caught = std::panic::catch_unwind(|| {
            super::with_prime::<()>(1_000_000_007, || panic!("inside"))
        });
        assert!(caught.is_err());
        assert_eq!(super::prime(), before);
        assert_eq!(super::with_prime(101, super::prime), 101);
        assert_eq!(super::prime(), before);
    }

    use super::*;

    #[test]
    fn field_arithmetic_and_reconstruction() {
        let ps = primes(3);
        assert!(ps.iter().all(|&p| is_prime(p) && p < 1 << 62));
        let r = Rational::mul(&Rational::new(-4318, 10000), &Rational::new(7, 3));
        let residues: Vec<u64> = ps
            .iter()
            .map(|&p| with_prime(p, || Fp::from_rational(&r).unwrap().0))
            .collect();
        let (x, m) = crt(&residues, &ps);
        assert_eq!(reconstruct(&x, &m), Some(r));
        with_prime(ps[0], || {
            let a = Fp::from_i64(-5);
            assert_eq!(a * a.inv().unwrap(), Fp(1));
            assert_eq!(a + Fp::from_i64(5), Fp(0));
            assert_eq!(a.sign(), Fp::from_i64(-1));
        });
    }
}
