//! `Self::__sin_cos`, the generated code's sine and cosine of one angle in one pass, and
//! `Self::__sin_cos4` of four angles in one vector pass: rustc's `f64::sin_cos` is two library
//! calls (gcc merges them into one `sincos`), which cost as much as the rest of a small model.
//! Plain arithmetic, so it also builds without `std`.
//!
//! x = k·π/2 + r with |r| ≤ π/4: k by rounding x·2/π (adding and subtracting 1.5·2⁵², which
//! also leaves k's low bits in the sum's mantissa), r by Cody–Waite reduction with π/2 split
//! into a 33-bit head (k·head is exact for |k| < 2²⁰) and the rest; sin r and cos r by their
//! Taylor series to r¹⁷ and r¹⁶ (what is left out is below 3·10⁻¹⁸ on |r| ≤ π/4), evaluated by
//! Estrin's scheme (a dependent chain of 3 multiply-adds instead of 7: the helper's latency, not
//! its operations, is what the first uses of sin and cos wait for); then the quadrant
//! k mod 4 swaps and negates them through the bits, without branches. Beyond |x| = 10⁵ (and for
//! NaN and infinities) it calls the library's `sin_cos`.

use crate::lower::literal as lit;
use proc_macro2::TokenStream;
use quote::quote;

/// π/2 = P1 + P2 + O(10⁻²⁶): P1 with at most 33 significant bits (k·P1 is exact for |k| < 2²⁰),
/// P2 the rest rounded to f64 (`split_pi_over_2` checks both).
const PI_2_PARTS: [f64; 2] = [1.5707963267341256, 6.077100506506192e-11];
/// Beyond this |x| the reduction would lose bits: the library call takes over.
const REDUCTION_LIMIT: f64 = 1.0e5;

/// (−1)^j / (2j + first)! for j = 0..count: the Taylor coefficients from (first)! on.
fn taylor(first: u32, count: u32) -> Vec<f64> {
    (0..count)
        .map(|j| {
            let n = first + 2 * j;
            let factorial: f64 = (1..=n).map(f64::from).product();
            let c = 1.0 / factorial;
            if j % 2 == 0 {
                c
            } else {
                -c
            }
        })
        .collect()
}

/// `let name = …;` by Estrin's scheme in `z` over `coefficients` (the constant term first): pairs
/// a + b·z, then pairs of those with z², z⁴, …, so the dependent chain is log₂ of the length
/// instead of the length (the powers `z2`, `z4`, … are computed by the caller).
fn estrin(name: &str, coefficients: &[f64]) -> TokenStream {
    let id = |s: String| proc_macro2::Ident::new(&s, proc_macro2::Span::call_site());
    let mut stmts = Vec::new();
    let mut level: Vec<TokenStream> = coefficients.iter().map(|c| lit(*c)).collect();
    let mut power = quote!(z);
    let mut depth = 0;
    while level.len() > 1 {
        let mut next = Vec::new();
        for (j, pair) in level.chunks(2).enumerate() {
            match pair {
                [a, b] => {
                    let v = id(format!("{name}{depth}_{j}"));
                    stmts.push(quote!(let #v = Self::__fma(#b, #power, #a);));
                    next.push(quote!(#v));
                }
                [a] => next.push(a.clone()),
                _ => unreachable!("chunks of two"),
            }
        }
        level = next;
        depth += 1;
        let p = id(format!("z{}", 1 << depth));
        power = quote!(#p);
    }
    let top = &level[0];
    let name = id(name.to_string());
    quote! {
        #(#stmts)*
        let #name = #top;
    }
}

/// The statements that leave `(sin x, cos x)` in `out` for an `x` within the reduction limit.
fn kernel() -> TokenStream {
    // sin r = r − r·z·(1/3! − z/5! + … − z⁷/17!), cos r = 1 + z·(−1/2! + z/4! − … + z⁷/16!).
    let sine = estrin("sp", &taylor(3, 8));
    let cosine = estrin(
        "cp",
        &taylor(2, 8).into_iter().map(|c| -c).collect::<Vec<_>>(),
    );
    let [p1, p2] = PI_2_PARTS.map(lit);
    let two_over_pi = lit(core::f64::consts::FRAC_2_PI);
    quote! {
        let round = 6755399441055744.0;
        let t = Self::__fma(x, #two_over_pi, round);
        let k = t.to_bits();
        let kf = t - round;
        let r = Self::__fma(-kf, #p2, Self::__fma(-kf, #p1, x));
        let z = r * r;
        let z2 = z * z;
        let z4 = z2 * z2;
        #sine
        #cosine
        let s = Self::__fma(-(r * z), sp, r);
        let c = Self::__fma(z, cp, 1.0);
        let odd = 0u64.wrapping_sub(k & 1);
        let (sb, cb) = (s.to_bits(), c.to_bits());
        let sin = (sb & !odd) | (cb & odd);
        let cos = (cb & !odd) | (sb & odd);
        let out = (
            f64::from_bits(sin ^ ((k & 2) << 62)),
            f64::from_bits(cos ^ ((k.wrapping_add(1) & 2) << 62)),
        );
    }
}

/// The helpers' tokens (associated functions of the generated impl): `__sin_cos` of one angle,
/// and `__sin_cos4` of four at once, the same arithmetic lane by lane in a loop that LLVM
/// vectorises (one 4-lane evaluation instead of four: the UR5's B 20 % faster), each lane's
/// result bit for bit the scalar helper's; each is its range check around its kernel
/// (`__sin_cos_fast`, `__sin_cos4_fast`); `__trig_within` checks a function's angles at once,
/// and `__sin_cos_in`, `__sin_cos4_in` take its answer (`lower::batch_trig`).
pub(crate) fn sin_cos_helper() -> TokenStream {
    let kernel = kernel();
    let limit = lit(REDUCTION_LIMIT);
    let within = (0..4usize).map(|i| {
        let i = proc_macro2::Literal::usize_unsuffixed(i);
        quote!((xs[#i] > -#limit) & (xs[#i] < #limit))
    });
    quote! {
        /// (sin x, cos x) in one pass: x = k·π/2 + r (Cody–Waite), Taylor series of sin r and
        /// cos r on |r| ≤ π/4, the quadrant through the bits; the library's beyond |x| = 10⁵.
        #[inline(always)]
        fn __sin_cos(x: f64) -> (f64, f64) {
            if !(x > -#limit && x < #limit) {
                return <f64 as ::nalgebra::ComplexField>::sin_cos(x);
            }
            Self::__sin_cos_fast(x)
        }
        /// `__sin_cos` of four angles in one vector pass: ([sin], [cos]).
        #[inline(always)]
        fn __sin_cos4(xs: [f64; 4]) -> ([f64; 4], [f64; 4]) {
            if !(#(#within)&*) {
                let p = xs.map(Self::__sin_cos);
                return (p.map(|p| p.0), p.map(|p| p.1));
            }
            Self::__sin_cos4_fast(xs)
        }
        /// Whether every angle is within |x| < 10⁵, where the kernels hold (false for NaN).
        #[inline(always)]
        fn __trig_within<const N: usize>(xs: [f64; N]) -> bool {
            xs.iter().fold(true, |all, x| all & (*x > -#limit) & (*x < #limit))
        }
        /// `__sin_cos` with its range known (`__trig_within` of all the function's angles).
        #[inline(always)]
        fn __sin_cos_in(x: f64, within: bool) -> (f64, f64) {
            if within {
                Self::__sin_cos_fast(x)
            } else {
                Self::__sin_cos(x)
            }
        }
        /// `__sin_cos4` with its range known.
        #[inline(always)]
        fn __sin_cos4_in(xs: [f64; 4], within: bool) -> ([f64; 4], [f64; 4]) {
            if within {
                Self::__sin_cos4_fast(xs)
            } else {
                Self::__sin_cos4(xs)
            }
        }
        /// `__sin_cos`'s kernel, for |x| < 10⁵.
        #[inline(always)]
        fn __sin_cos_fast(x: f64) -> (f64, f64) {
            #kernel
            out
        }
        /// `__sin_cos4`'s kernel, for four angles with |x| < 10⁵.
        #[inline(always)]
        fn __sin_cos4_fast(xs: [f64; 4]) -> ([f64; 4], [f64; 4]) {
            let (mut sines, mut cosines) = ([0.0; 4], [0.0; 4]);
            for i in 0..4 {
                let x = xs[i];
                #kernel
                sines[i] = out.0;
                cosines[i] = out.1;
            }
            (sines, cosines)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// P1's width, and P1 + P2 against π/2 as the double-double FRAC_PI_2 + 6.123233995736766e-17
    /// (the differences are exact by Sterbenz's lemma).
    #[test]
    fn split_pi_over_2() {
        let bits = |x: f64| 53 - (x.to_bits() & ((1u64 << 52) - 1) | (1u64 << 52)).trailing_zeros();
        assert!(bits(PI_2_PARTS[0]) <= 33);
        assert_eq!(PI_2_PARTS[0] + PI_2_PARTS[1], core::f64::consts::FRAC_PI_2);
        let hi_miss = core::f64::consts::FRAC_PI_2 - PI_2_PARTS[0];
        let lo = 6.123233995736766e-17;
        assert!(((PI_2_PARTS[1] - hi_miss) - lo).abs() < 1e-26);
    }

    #[test]
    fn taylor_coefficients_alternate_and_shrink() {
        let c = taylor(3, 8);
        assert_eq!(c[0], 1.0 / 6.0);
        assert_eq!(c[1], -1.0 / 120.0);
        assert!(c
            .windows(2)
            .all(|w| w[0] * w[1] < 0.0 && w[1].abs() < w[0].abs()));
        // The first terms left out, (π/4)¹⁹/19! and (π/4)¹⁸/18!, are far below an ulp of 0.7.
        let term = |n: i32| {
            core::f64::consts::FRAC_PI_4.powi(n) / (1..=n as u32).map(f64::from).product::<f64>()
        };
        assert!(term(19) < 1e-19 && term(18) < 3e-18);
    }
}
