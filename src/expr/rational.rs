//! Exact rational numbers: an `i64` fast path that overflows into big integers, never silently.
//!
//! Invariant: a value is `Small` whenever numerator and denominator fit in `i64`; the denominator is
//! positive and coprime with the numerator. So equality and hashing are structural.

use super::gcd::{gcd_big, gcd_u128};
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cmp::Ordering;
use std::fmt;

/// The most places a decimal literal's exponent may move its point, and the most digits a power
/// of a number may have.
pub const MAX_DECIMAL_DIGITS: usize = 1000;
#[derive(Clone, PartialEq, Eq, Hash)]
pub enum Rational {
    Small(i64, i64),
    Big(Box<(BigInt, BigInt)>),
}

impl Rational {
    pub const ZERO: Rational = Rational::Small(0, 1);
    pub const ONE: Rational = Rational::Small(1, 1);
    pub const MINUS_ONE: Rational = Rational::Small(-1, 1);

    pub fn int(n: i64) -> Self {
        Rational::Small(n, 1)
    }

    /// n/d reduced; panics only on d == 0, which callers rule out.
    pub fn new(n: i64, d: i64) -> Self {
        Self::from_i128(n as i128, d as i128)
    }

    fn from_i128(n: i128, d: i128) -> Self {
        assert!(d != 0, "zero denominator");
        let g = gcd_u128(n.unsigned_abs(), d.unsigned_abs()) as i128;
        let (mut n, mut d) = if g > 1 { (n / g, d / g) } else { (n, d) };
        if d < 0 {
            n = -n;
            d = -d;
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) => Rational::Small(n, d),
            _ => Rational::Big(Box::new((BigInt::from(n), BigInt::from(d)))),
        }
    }

    fn from_big(n: BigInt, d: BigInt) -> Self {
        let g = gcd_big(&n, &d);
        let (n, d) = if g.is_one() || g.is_zero() {
            (n, d)
        } else {
            (n / &g, d / &g)
        };
        Self::from_reduced(n, d)
    }

    /// n/d already in lowest terms (d ≠ 0): only the sign is normalised.
    fn from_reduced(mut n: BigInt, mut d: BigInt) -> Self {
        if d.is_negative() {
            n = -n;
            d = -d;
        }
        match (n.to_i64(), d.to_i64()) {
            (Some(n), Some(d)) => Rational::Small(n, d),
            _ => Rational::Big(Box::new((n, d))),
        }
    }

    /// About how many decimal digits the numerator and the denominator have together
    /// (log10 |n| + log10 d): the cost of computing with the number, and of its powers.
    pub fn decimal_size(&self) -> f64 {
        match self {
            Rational::Small(n, d) => {
                (n.unsigned_abs() as f64).max(1.0).log10() + (*d as f64).log10()
            }
            Rational::Big(b) => (b.0.bits() + b.1.bits()) as f64 * std::f64::consts::LOG10_2,
        }
    }

    /// Numerator and denominator as big integers.
    pub fn big_parts(&self) -> (BigInt, BigInt) {
        self.parts()
    }

    /// n/d from big integers (d ≠ 0).
    pub fn from_big_parts(n: BigInt, d: BigInt) -> Self {
        Rational::from_big(n, d)
    }

    fn parts(&self) -> (BigInt, BigInt) {
        match self {
            Rational::Small(n, d) => (BigInt::from(*n), BigInt::from(*d)),
            Rational::Big(b) => (b.0.clone(), b.1.clone()),
        }
    }

    /// Parses `123`, `-4.5`, `1e-3`, `2.5E+2`: the exact decimal value; `None` for a malformed
    /// one, or one whose exponent moves the point by more than [`MAX_DECIMAL_DIGITS`] places
    /// (`1e-2324201` would take a minute and megabytes to build; the digits written cost only
    /// what the text does).
    pub fn parse_decimal(s: &str) -> Option<Self> {
        let s = s.trim();
        let (neg, body) = match s.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, s.strip_prefix('+').unwrap_or(s)),
        };
        let (mantissa, exp) = match body.find(['e', 'E']) {
            Some(i) => (&body[..i], body[i + 1..].parse::<i32>().ok()?),
            None => (body, 0),
        };
        let (int_part, frac_part) = match mantissa.find('.') {
            Some(i) => (&mantissa[..i], &mantissa[i + 1..]),
            None => (mantissa, ""),
        };
        if int_part.is_empty() && frac_part.is_empty() {
            return None;
        }
        if !int_part
            .bytes()
            .chain(frac_part.bytes())
            .all(|b| b.is_ascii_digit())
        {
            return None;
        }
        let digits = format!("{int_part}{frac_part}");
        let scale = exp as i64 - frac_part.len() as i64;
        if scale.unsigned_abs() > MAX_DECIMAL_DIGITS as u64 {
            return None;
        }
        let mut n: BigInt = digits.parse().ok()?;
        if neg {
            n = -n;
        }
        let ten = BigInt::from(10);
        let r = if scale >= 0 {
            Rational::from_big(n * num_traits::pow(ten, scale as usize), BigInt::one())
        } else {
            Rational::from_big(n, num_traits::pow(ten, (-scale) as usize))
        };
        Some(r)
    }

    /// The exact value of the shortest decimal that round-trips to `x` (what a person wrote in a file).
    pub fn from_f64_decimal(x: f64) -> Option<Self> {
        if !x.is_finite() {
            return None;
        }
        Self::parse_decimal(&format!("{x:e}"))
    }

    pub fn is_zero(&self) -> bool {
        matches!(self, Rational::Small(0, _))
    }
    pub fn is_one(&self) -> bool {
        matches!(self, Rational::Small(1, 1))
    }
    pub fn is_integer(&self) -> bool {
        matches!(self, Rational::Small(_, 1))
    }
    pub fn is_negative(&self) -> bool {
        match self {
            Rational::Small(n, _) => *n < 0,
            Rational::Big(b) => b.0.is_negative(),
        }
    }
    /// The value as an `i64` when it is an integer that fits.
    pub fn as_i64(&self) -> Option<i64> {
        match self {
            Rational::Small(n, 1) => Some(*n),
            _ => None,
        }
    }
    /// Numerator and denominator when both fit in `i64`.
    pub fn as_small(&self) -> Option<(i64, i64)> {
        match self {
            Rational::Small(n, d) => Some((*n, *d)),
            Rational::Big(_) => None,
        }
    }

    pub fn to_f64(&self) -> f64 {
        match self {
            Rational::Small(n, d) => *n as f64 / *d as f64,
            Rational::Big(b) => {
                // Each part brought under 2^1000 by its own shift, the shifts' difference put
                // back as a power of two (in two halves, so that neither overflows alone).
                let (n, d) = (&b.0, &b.1);
                let shift = |x: &BigInt| (x.bits() as i64 - 1000).max(0);
                let (sn, sd) = (shift(n), shift(d));
                let nf = (n >> sn as usize).to_f64().unwrap_or(f64::NAN);
                let df = (d >> sd as usize).to_f64().unwrap_or(f64::NAN);
                let e = (sn - sd).clamp(-4000, 4000) as i32;
                nf / df * 2f64.powi(e / 2) * 2f64.powi(e - e / 2)
            }
        }
    }

    pub fn neg(&self) -> Self {
        match self {
            Rational::Small(n, d) => match n.checked_neg() {
                Some(m) => Rational::Small(m, *d),
                None => Self::from_i128(-(*n as i128), *d as i128),
            },
            Rational::Big(b) => Rational::from_reduced(-b.0.clone(), b.1.clone()),
        }
    }

    pub fn abs(&self) -> Self {
        if self.is_negative() {
            self.neg()
        } else {
            self.clone()
        }
    }

    pub fn add(&self, o: &Self) -> Self {
        if let (Rational::Small(a, b), Rational::Small(c, d)) = (self, o) {
            if *b == 1 && *d == 1 {
                if let Some(s) = a.checked_add(*c) {
                    return Rational::Small(s, 1);
                }
            }
            let (a, b, c, d) = (*a as i128, *b as i128, *c as i128, *d as i128);
            if let (Some(x), Some(y)) = (a.checked_mul(d), c.checked_mul(b)) {
                if let (Some(n), Some(den)) = (x.checked_add(y), b.checked_mul(d)) {
                    return Self::from_i128(n, den);
                }
            }
        }
        // Knuth's sum of a/b and c/d in lowest terms: with g = gcd(b, d), t = a(d/g) + c(b/g),
        // the sum is (t/h) / ((b/g)(d/h)) for h = gcd(t, g); gcds of the small parts only (none
        // when b and d are coprime, as integers are).
        let ((a, b), (c, d)) = (self.parts(), o.parts());
        let g = gcd_big(&b, &d);
        if g.is_one() {
            return Rational::from_reduced(a * &d + c * &b, b * d);
        }
        let (bg, dg) = (&b / &g, &d / &g);
        let t = a * &dg + c * &bg;
        if t.is_zero() {
            return Rational::ZERO;
        }
        let h = gcd_big(&t, &g);
        if h.is_one() {
            Rational::from_reduced(t, bg * d)
        } else {
            Rational::from_reduced(t / &h, bg * (d / &h))
        }
    }

    pub fn sub(&self, o: &Self) -> Self {
        self.add(&o.neg())
    }

    pub fn mul(&self, o: &Self) -> Self {
        if let (Rational::Small(a, b), Rational::Small(c, d)) = (self, o) {
            if *b == 1 && *d == 1 {
                if let Some(p) = a.checked_mul(*c) {
                    return Rational::Small(p, 1);
                }
            }
            let (a, b, c, d) = (*a as i128, *b as i128, *c as i128, *d as i128);
            if let (Some(n), Some(den)) = (a.checked_mul(c), b.checked_mul(d)) {
                return Self::from_i128(n, den);
            }
        }
        // a/b and c/d are in lowest terms: cancelling across them leaves the product in lowest
        // terms, with gcds of the factors instead of one of the product.
        let ((a, b), (c, d)) = (self.parts(), o.parts());
        let cancel = |x: BigInt, y: BigInt| {
            let g = gcd_big(&x, &y);
            if g.is_one() || g.is_zero() {
                (x, y)
            } else {
                (x / &g, y / &g)
            }
        };
        let ((a, d), (c, b)) = (cancel(a, d), cancel(c, b));
        Rational::from_reduced(a * c, b * d)
    }

    /// None when dividing by zero.
    pub fn div(&self, o: &Self) -> Option<Self> {
        o.recip().map(|r| self.mul(&r))
    }

    pub fn recip(&self) -> Option<Self> {
        match self {
            Rational::Small(0, _) => None,
            Rational::Small(n, d) => Some(Self::from_i128(*d as i128, *n as i128)),
            Rational::Big(b) => Some(Rational::from_reduced(b.1.clone(), b.0.clone())),
        }
    }

    /// self^e for an integer exponent; None for 0^negative.
    pub fn powi(&self, e: i64) -> Option<Self> {
        if e < 0 {
            return self.recip()?.powi(-e);
        }
        let mut result = Rational::ONE;
        let mut base = self.clone();
        let mut e = e as u64;
        while e > 0 {
            if e & 1 == 1 {
                result = result.mul(&base);
            }
            e >>= 1;
            if e > 0 {
                base = base.mul(&base);
            }
        }
        Some(result)
    }

    /// The largest integer not above the value.
    pub fn floor(&self) -> Self {
        match self {
            Rational::Small(n, d) => Rational::Small(n.div_euclid(*d), 1),
            Rational::Big(b) => Rational::from_reduced(b.0.div_floor(&b.1), BigInt::one()),
        }
    }

    /// True when the denominator has no prime factor but 2 and 5: the value is a finite decimal.
    fn is_finite_decimal(&self) -> bool {
        let (_, mut d) = self.parts();
        for p in [2u32, 5] {
            let p = BigInt::from(p);
            while (&d % &p).is_zero() {
                d /= &p;
            }
        }
        d.is_one()
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Rational {
    fn cmp(&self, o: &Self) -> Ordering {
        if let (Rational::Small(a, b), Rational::Small(c, d)) = (self, o) {
            return (*a as i128 * *d as i128).cmp(&(*c as i128 * *b as i128));
        }
        let ((a, b), (c, d)) = (self.parts(), o.parts());
        (a * d).cmp(&(c * b))
    }
}

impl fmt::Display for Rational {
    /// Integers as integers, finite decimals as decimals (`0.4318`), the rest as `p/q`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (n, d) = self.parts();
        if d.is_one() {
            return write!(f, "{n}");
        }
        if self.is_finite_decimal() && d.bits() < 200 {
            let mut digits = 0usize;
            let mut scale = BigInt::one();
            while !(&scale % &d).is_zero() {
                scale *= 10;
                digits += 1;
            }
            let scaled = n.abs() * (&scale / &d);
            let s = format!("{:0>width$}", scaled.to_string(), width = digits + 1);
            let (ip, fp) = s.split_at(s.len() - digits);
            let sign = if n.is_negative() { "-" } else { "" };
            return write!(f, "{sign}{ip}.{fp}");
        }
        write!(f, "{n}/{d}")
    }
}

impl fmt::Debug for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

impl std::ops::Add for Rational {
    type Output = Rational;
    fn add(self, o: Rational) -> Rational {
        Rational::add(&self, &o)
    }
}
impl std::ops::Sub for Rational {
    type Output = Rational;
    fn sub(self, o: Rational) -> Rational {
        Rational::sub(&self, &o)
    }
}
impl std::ops::Mul for Rational {
    type Output = Rational;
    fn mul(self, o: Rational) -> Rational {
        Rational::mul(&self, &o)
    }
}
impl std::ops::Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        Rational::neg(&self)
    }
}

#[cfg(test)]
mod to_f64_tests {
    use super::*;

    #[test]
    fn big_rationals_convert_at_the_ends_of_the_range() {
        let ten = |k: u32| BigInt::from(10).pow(k);
        let r = |n: BigInt, d: BigInt| Rational::from_big_parts(n, d).to_f64();
        assert_eq!(r(ten(308), BigInt::from(1)), 1e308);
        assert_eq!(r(BigInt::from(1), ten(308)), 1e-308);
        assert_eq!(r(BigInt::from(3) * ten(300), ten(300)), 3.0);
        assert_eq!(r(ten(400), BigInt::from(1)), f64::INFINITY);
        assert_eq!(r(BigInt::from(1), ten(400)), 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Products, sums, negations and reciprocals of big rationals are in lowest terms and equal
    /// to the product reduced by one gcd, with numbers sharing factors across the operands.
    #[test]
    fn big_arithmetic_is_in_lowest_terms() {
        let big = |k: u32, m: i64| BigInt::from(m) * BigInt::from(3).pow(k) * BigInt::from(7);
        let values = [
            Rational::from_big_parts(big(80, 5), big(60, 11)),
            Rational::from_big_parts(-big(90, 2), BigInt::from(13)),
            Rational::from_big_parts(BigInt::from(21), big(70, 1)),
            Rational::from_big_parts(big(100, -1), BigInt::one()),
            Rational::new(6, 35),
            Rational::from_big_parts(big(80, 2), big(60, 13)),
        ];
        let lowest = |r: &Rational| {
            let (n, d) = r.big_parts();
            assert!(
                d.is_positive() && n.gcd(&d).is_one(),
                "{r:?} is not in lowest terms"
            );
        };
        for x in &values {
            lowest(&x.neg());
            lowest(&x.recip().expect("non-zero"));
            for y in &values {
                let (p, s) = (x.mul(y), x.add(y));
                lowest(&p);
                lowest(&s);
                let ((a, b), (c, d)) = (x.big_parts(), y.big_parts());
                let g = (&a * &c).gcd(&(&b * &d));
                assert_eq!(p.big_parts(), (&a * &c / &g, &b * &d / &g), "{x:?} * {y:?}");
                let (n, m) = (&a * &d + &c * &b, &b * &d);
                let h = n.gcd(&m);
                assert_eq!(s.big_parts(), (&n / &h, m / &h), "{x:?} + {y:?}");
                assert_eq!(p.div(y).expect("non-zero"), *x);
                assert_eq!(s.sub(y), *x);
                assert_eq!(x.sub(x), Rational::ZERO);
            }
        }
    }

    #[test]
    fn small_arithmetic_reduces() {
        let a = Rational::new(1, 2);
        let b = Rational::new(1, 3);
        assert_eq!(a.add(&b), Rational::new(5, 6));
        assert_eq!(a.mul(&b), Rational::new(1, 6));
        assert_eq!(a.sub(&a), Rational::ZERO);
        assert_eq!(Rational::new(4, -8), Rational::new(-1, 2));
    }

    #[test]
    fn overflow_goes_big_and_comes_back() {
        let big = Rational::int(i64::MAX);
        let sq = big.mul(&big);
        assert!(matches!(sq, Rational::Big(_)));
        let back = sq.div(&big).unwrap();
        assert_eq!(back, big);
        assert!(matches!(back, Rational::Small(..)));
        assert_eq!(
            Rational::int(i64::MIN).neg().sub(&Rational::ONE),
            Rational::int(i64::MAX)
        );
    }

    #[test]
    fn decimals_are_exact() {
        assert_eq!(Rational::parse_decimal("0.25"), Some(Rational::new(1, 4)));
        assert_eq!(Rational::parse_decimal("-1.5e2"), Some(Rational::int(-150)));
        assert_eq!(
            Rational::from_f64_decimal(0.4318),
            Some(Rational::new(4318, 10000))
        );
        assert_eq!(Rational::parse_decimal("1.2.3"), None);
        assert_eq!(Rational::new(4318, 10000).to_string(), "0.4318");
        assert_eq!(Rational::new(-1, 3).to_string(), "-1/3");
        assert_eq!(Rational::new(-1, 20).to_string(), "-0.05");
        assert_eq!(Rational::int(7).to_string(), "7");
    }

    #[test]
    fn floor_and_order() {
        assert_eq!(Rational::new(-1, 2).floor(), Rational::int(-1));
        assert_eq!(Rational::new(7, 2).floor(), Rational::int(3));
        assert!(Rational::new(1, 3) < Rational::new(1, 2));
        assert_eq!(Rational::new(2, 3).powi(-2), Some(Rational::new(9, 4)));
    }
}
