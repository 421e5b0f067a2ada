//! Greatest common divisors for the exact rationals (`rational.rs`): at once in the trivial
//! cases and within 128 bits, by Lehmer's algorithm beyond.

use num_bigint::{BigInt, BigUint};
use num_traits::{One, Signed, ToPrimitive, Zero};

/// gcd(a, b) ≥ 0, at once where one is 0 or ±1 or both fit in 128 bits. num-integer's binary
/// gcd takes a step per bit even against 1, which made every product of big integers cost
/// as much as a division of them (the expression fuzzer spent most of its time there).
pub(super) fn gcd_big(a: &BigInt, b: &BigInt) -> BigInt {
    if a.is_zero() {
        return b.abs();
    }
    if b.is_zero() {
        return a.abs();
    }
    if a.magnitude().is_one() || b.magnitude().is_one() {
        return BigInt::one();
    }
    if let (Some(x), Some(y)) = (a.magnitude().to_u128(), b.magnitude().to_u128()) {
        return BigInt::from(gcd_u128(x, y));
    }
    BigInt::from(lehmer_gcd(a.magnitude().clone(), b.magnitude().clone()))
}

/// gcd(a, b) by Lehmer's algorithm (Knuth, TAOCP 4.5.2, Algorithm L): Euclid's steps are run on
/// the leading 64 bits while their quotients are certain, and applied to the big numbers at once
/// as a 2 × 2 matrix of cofactors. The matrix is a product of Euclid's steps, so its determinant
/// is ±1 and the gcd is kept whatever the estimates; a single division step is taken where no
/// quotient is certain. About 30 bits of progress per pass over the digits (the quotients stay
/// certain until the cofactors reach about 2^32), where the binary gcd makes one.
fn lehmer_gcd(mut a: BigUint, mut b: BigUint) -> BigUint {
    if a < b {
        std::mem::swap(&mut a, &mut b);
    }
    while b.bits() > 128 {
        let shift = a.bits() - 64;
        let top = |x: &BigUint| (x >> shift).to_u64().map(i128::from);
        let (Some(mut x), Some(mut y)) = (top(&a), top(&b)) else {
            unreachable!("the leading 64 bits fit")
        };
        // a' = p·a + q·b, b' = r·a + s·b.
        let (mut p, mut q, mut r, mut s) = (1_i128, 0_i128, 0_i128, 1_i128);
        while y + r > 0 && y + s > 0 {
            let k = (x + p).div_euclid(y + r);
            if k != (x + q).div_euclid(y + s) {
                break;
            }
            (p, r) = (r, p - k * r);
            (q, s) = (s, q - k * s);
            (x, y) = (y, x - k * y);
        }
        if q == 0 {
            let rem = &a % &b;
            a = std::mem::replace(&mut b, rem);
            continue;
        }
        let (ai, bi) = (BigInt::from(a), BigInt::from(b));
        let na = (&ai * p + &bi * q).magnitude().clone();
        let nb = (ai * r + bi * s).magnitude().clone();
        (a, b) = if na >= nb { (na, nb) } else { (nb, na) };
    }
    if b.is_zero() {
        return a;
    }
    // b and a mod b fit in 128 bits.
    let rem = &a % &b;
    match (b.to_u128(), rem.to_u128()) {
        (Some(x), Some(y)) => BigUint::from(gcd_u128(x, y)),
        _ => unreachable!("b has at most 128 bits"),
    }
}

pub(super) fn gcd_u128(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_integer::Integer;

    /// Lehmer's gcd is the binary gcd's, on numbers of many sizes, with common factors and
    /// without, and far apart in size.
    #[test]
    fn lehmer_gcd_is_the_gcd() {
        let mut x = 0x9E3779B97F4A7C15_u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut big = |words: usize| -> BigUint {
            (0..words).fold(BigUint::from(next() | 1), |acc, _| (acc << 64) + next())
        };
        for (wa, wb, wg) in [
            (3, 3, 0),
            (4, 2, 1),
            (10, 10, 3),
            (30, 5, 2),
            (8, 8, 6),
            (2, 3, 1),
        ] {
            for _ in 0..20 {
                let g = big(wg);
                let (a, b) = (big(wa) * &g, big(wb) * &g);
                assert_eq!(lehmer_gcd(a.clone(), b.clone()), a.gcd(&b), "{a} {b}");
            }
        }
        let a = big(12);
        assert_eq!(lehmer_gcd(a.clone(), a.clone()), a);
        assert_eq!(lehmer_gcd(a.clone() * 6u32, a.clone() * 4u32), a * 2u32);
    }
}
