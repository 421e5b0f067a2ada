//! The generated impl's lane helpers (`Self::__l*`), which the vector code of `lanes.rs` calls, in
//! three forms chosen by the target: one AVX register, two SSE2 registers, or a `[f64; 4]`.

use proc_macro2::TokenStream;
use quote::quote;

/// The three forms' `cfg` predicates (AVX and FMA, other x86-64, elsewhere), the AVX and SSE2
/// vector types, and the intrinsics' path.
struct Targets {
    avx: TokenStream,
    sse2: TokenStream,
    plain: TokenStream,
    v: TokenStream,
    w: TokenStream,
    x: TokenStream,
}

fn targets() -> Targets {
    Targets {
        avx: quote!(all(
            target_arch = "x86_64",
            target_feature = "avx",
            target_feature = "fma"
        )),
        sse2: quote!(all(
            target_arch = "x86_64",
            not(all(target_feature = "avx", target_feature = "fma"))
        )),
        plain: quote!(not(target_arch = "x86_64")),
        v: quote!(::core::arch::x86_64::__m256d),
        w: quote!([::core::arch::x86_64::__m128d; 2]),
        x: quote!(::core::arch::x86_64),
    }
}

/// The lane helpers, for impls whose functions have vector code, in three forms chosen by the
/// target: on x86-64 with AVX and FMA a vector is one `__m256d`, on other x86-64 (SSE2) two
/// `__m128d`, elsewhere a `[f64; 4]`. The `unsafe` blocks call `core::arch` intrinsics whose only
/// requirement, the CPU features, is checked at compile time by the `cfg`.
pub(crate) fn helpers() -> TokenStream {
    let t = targets();
    let (avx, sse2, plain) = (avx_helpers(&t), sse2_helpers(&t), plain_helpers(&t));
    quote! {
        #avx
        #sse2
        #plain
    }
}

/// The AVX form: one `__m256d`.
fn avx_helpers(t: &Targets) -> TokenStream {
    let Targets { avx, v, x, .. } = t;
    quote! {
        /// Four lanes. The `unsafe` blocks of the AVX helpers are sound: the `cfg` guarantees
        /// the CPU features (AVX, FMA) their intrinsics need.
        #[cfg(#avx)]
        #[inline(always)]
        fn __lanes(a: f64, b: f64, c: f64, d: f64) -> #v {
            unsafe { #x::_mm256_set_pd(d, c, b, a) }
        }

        /// a in every lane.
        #[cfg(#avx)]
        #[inline(always)]
        fn __lsplat(a: f64) -> #v {
            unsafe { #x::_mm256_set1_pd(a) }
        }

        /// Lane L.
        #[cfg(#avx)]
        #[inline(always)]
        fn __lane<const L: usize>(a: #v) -> f64 {
            const { assert!(L < 4) };
            unsafe {
                let half = if L < 2 {
                    #x::_mm256_castpd256_pd128(a)
                } else {
                    #x::_mm256_extractf128_pd::<1>(a)
                };
                if L % 2 == 0 {
                    #x::_mm_cvtsd_f64(half)
                } else {
                    #x::_mm_cvtsd_f64(#x::_mm_unpackhi_pd(half, half))
                }
            }
        }

        /// a + b, lane by lane.
        #[cfg(#avx)]
        #[inline(always)]
        fn __ladd(a: #v, b: #v) -> #v {
            unsafe { #x::_mm256_add_pd(a, b) }
        }

        /// a − b, lane by lane.
        #[cfg(#avx)]
        #[inline(always)]
        fn __lsub(a: #v, b: #v) -> #v {
            unsafe { #x::_mm256_sub_pd(a, b) }
        }

        /// −a, lane by lane.
        #[cfg(#avx)]
        #[inline(always)]
        fn __lneg(a: #v) -> #v {
            unsafe { #x::_mm256_sub_pd(#x::_mm256_setzero_pd(), a) }
        }

        /// k·a, lane by lane.
        #[cfg(#avx)]
        #[inline(always)]
        fn __lmul(a: #v, k: f64) -> #v {
            unsafe { #x::_mm256_mul_pd(a, #x::_mm256_set1_pd(k)) }
        }

        /// k·a + c, lane by lane, fused.
        #[cfg(#avx)]
        #[inline(always)]
        fn __lfma(a: #v, k: f64, c: #v) -> #v {
            unsafe { #x::_mm256_fmadd_pd(a, #x::_mm256_set1_pd(k), c) }
        }
    }
}

/// The SSE2 form: two `__m128d`.
fn sse2_helpers(t: &Targets) -> TokenStream {
    let (made, arithmetic) = (sse2_lanes(t), sse2_arithmetic(t));
    quote! { #made #arithmetic }
}

/// The SSE2 form's lanes made and read.
fn sse2_lanes(t: &Targets) -> TokenStream {
    let Targets { sse2, w, x, .. } = t;
    quote! {
        /// Four lanes. The `unsafe` blocks of the SSE2 helpers are sound: SSE2 is part of every
        /// x86-64 target.
        #[cfg(#sse2)]
        #[inline(always)]
        fn __lanes(a: f64, b: f64, c: f64, d: f64) -> #w {
            unsafe { [#x::_mm_set_pd(b, a), #x::_mm_set_pd(d, c)] }
        }

        /// a in every lane.
        #[cfg(#sse2)]
        #[inline(always)]
        fn __lsplat(a: f64) -> #w {
            let h = unsafe { #x::_mm_set1_pd(a) };
            [h, h]
        }

        /// Lane L.
        #[cfg(#sse2)]
        #[inline(always)]
        fn __lane<const L: usize>(a: #w) -> f64 {
            const { assert!(L < 4) };
            let half = a[L / 2];
            unsafe {
                if L % 2 == 0 {
                    #x::_mm_cvtsd_f64(half)
                } else {
                    #x::_mm_cvtsd_f64(#x::_mm_unpackhi_pd(half, half))
                }
            }
        }

    }
}

/// The SSE2 form's arithmetic, lane by lane.
fn sse2_arithmetic(t: &Targets) -> TokenStream {
    let Targets { sse2, w, x, .. } = t;
    quote! {
        /// a + b, lane by lane.
        #[cfg(#sse2)]
        #[inline(always)]
        fn __ladd(a: #w, b: #w) -> #w {
            unsafe { [#x::_mm_add_pd(a[0], b[0]), #x::_mm_add_pd(a[1], b[1])] }
        }

        /// a − b, lane by lane.
        #[cfg(#sse2)]
        #[inline(always)]
        fn __lsub(a: #w, b: #w) -> #w {
            unsafe { [#x::_mm_sub_pd(a[0], b[0]), #x::_mm_sub_pd(a[1], b[1])] }
        }

        /// −a, lane by lane.
        #[cfg(#sse2)]
        #[inline(always)]
        fn __lneg(a: #w) -> #w {
            unsafe {
                let z = #x::_mm_setzero_pd();
                [#x::_mm_sub_pd(z, a[0]), #x::_mm_sub_pd(z, a[1])]
            }
        }

        /// k·a, lane by lane.
        #[cfg(#sse2)]
        #[inline(always)]
        fn __lmul(a: #w, k: f64) -> #w {
            unsafe {
                let k = #x::_mm_set1_pd(k);
                [#x::_mm_mul_pd(a[0], k), #x::_mm_mul_pd(a[1], k)]
            }
        }

        /// k·a + c, lane by lane (a product and a sum: SSE2 has no fused multiply-add).
        #[cfg(#sse2)]
        #[inline(always)]
        fn __lfma(a: #w, k: f64, c: #w) -> #w {
            unsafe {
                let k = #x::_mm_set1_pd(k);
                [
                    #x::_mm_add_pd(#x::_mm_mul_pd(a[0], k), c[0]),
                    #x::_mm_add_pd(#x::_mm_mul_pd(a[1], k), c[1]),
                ]
            }
        }
    }
}

/// The portable form: a `[f64; 4]`.
fn plain_helpers(t: &Targets) -> TokenStream {
    let Targets { plain, .. } = t;
    quote! {
        /// Four lanes.
        #[cfg(#plain)]
        #[inline(always)]
        fn __lanes(a: f64, b: f64, c: f64, d: f64) -> [f64; 4] {
            [a, b, c, d]
        }

        /// a in every lane.
        #[cfg(#plain)]
        #[inline(always)]
        fn __lsplat(a: f64) -> [f64; 4] {
            [a; 4]
        }

        /// Lane L.
        #[cfg(#plain)]
        #[inline(always)]
        fn __lane<const L: usize>(a: [f64; 4]) -> f64 {
            const { assert!(L < 4) };
            a[L]
        }

        /// a + b, lane by lane.
        #[cfg(#plain)]
        #[inline(always)]
        fn __ladd(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
            [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]]
        }

        /// a − b, lane by lane.
        #[cfg(#plain)]
        #[inline(always)]
        fn __lsub(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
            [a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]]
        }

        /// −a, lane by lane.
        #[cfg(#plain)]
        #[inline(always)]
        fn __lneg(a: [f64; 4]) -> [f64; 4] {
            [-a[0], -a[1], -a[2], -a[3]]
        }

        /// k·a, lane by lane.
        #[cfg(#plain)]
        #[inline(always)]
        fn __lmul(a: [f64; 4], k: f64) -> [f64; 4] {
            [a[0] * k, a[1] * k, a[2] * k, a[3] * k]
        }

        /// k·a + c, lane by lane, fused where the target has FMA.
        #[cfg(#plain)]
        #[inline(always)]
        fn __lfma(a: [f64; 4], k: f64, c: [f64; 4]) -> [f64; 4] {
            [
                Self::__fma(a[0], k, c[0]),
                Self::__fma(a[1], k, c[1]),
                Self::__fma(a[2], k, c[2]),
                Self::__fma(a[3], k, c[3]),
            ]
        }
    }
}

/// The helpers that multiply vectors (`LaneOp::Product`), in the three forms of `helpers`.
pub(crate) fn product_helpers() -> TokenStream {
    let t = targets();
    let (avx, sse2, plain) = (
        avx_product_helpers(&t),
        sse2_product_helpers(&t),
        plain_product_helpers(&t),
    );
    quote! {
        #avx
        #sse2
        #plain
    }
}

/// `product_helpers` in the AVX form.
fn avx_product_helpers(t: &Targets) -> TokenStream {
    let Targets { avx, v, x, .. } = t;
    quote! {
        /// a·b, lane by lane.
        #[cfg(#avx)]
        #[inline(always)]
        fn __lvmul(a: #v, b: #v) -> #v {
            unsafe { #x::_mm256_mul_pd(a, b) }
        }

        /// a·b + c, lane by lane, fused.
        #[cfg(#avx)]
        #[inline(always)]
        fn __lvfma(a: #v, b: #v, c: #v) -> #v {
            unsafe { #x::_mm256_fmadd_pd(a, b, c) }
        }

        /// c − a·b, lane by lane, fused.
        #[cfg(#avx)]
        #[inline(always)]
        fn __lvfnma(a: #v, b: #v, c: #v) -> #v {
            unsafe { #x::_mm256_fnmadd_pd(a, b, c) }
        }
    }
}

/// `product_helpers` in the SSE2 form.
fn sse2_product_helpers(t: &Targets) -> TokenStream {
    let Targets { sse2, w, x, .. } = t;
    quote! {
        /// a·b, lane by lane.
        #[cfg(#sse2)]
        #[inline(always)]
        fn __lvmul(a: #w, b: #w) -> #w {
            unsafe { [#x::_mm_mul_pd(a[0], b[0]), #x::_mm_mul_pd(a[1], b[1])] }
        }

        /// a·b + c, lane by lane (a product and a sum: SSE2 has no fused multiply-add).
        #[cfg(#sse2)]
        #[inline(always)]
        fn __lvfma(a: #w, b: #w, c: #w) -> #w {
            unsafe {
                [
                    #x::_mm_add_pd(#x::_mm_mul_pd(a[0], b[0]), c[0]),
                    #x::_mm_add_pd(#x::_mm_mul_pd(a[1], b[1]), c[1]),
                ]
            }
        }

        /// c − a·b, lane by lane.
        #[cfg(#sse2)]
        #[inline(always)]
        fn __lvfnma(a: #w, b: #w, c: #w) -> #w {
            unsafe {
                [
                    #x::_mm_sub_pd(c[0], #x::_mm_mul_pd(a[0], b[0])),
                    #x::_mm_sub_pd(c[1], #x::_mm_mul_pd(a[1], b[1])),
                ]
            }
        }
    }
}

/// `product_helpers` in the portable form.
fn plain_product_helpers(t: &Targets) -> TokenStream {
    let Targets { plain, .. } = t;
    quote! {
        /// a·b, lane by lane.
        #[cfg(#plain)]
        #[inline(always)]
        fn __lvmul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
            [a[0] * b[0], a[1] * b[1], a[2] * b[2], a[3] * b[3]]
        }

        /// a·b + c, lane by lane, fused where the target has FMA.
        #[cfg(#plain)]
        #[inline(always)]
        fn __lvfma(a: [f64; 4], b: [f64; 4], c: [f64; 4]) -> [f64; 4] {
            [
                Self::__fma(a[0], b[0], c[0]),
                Self::__fma(a[1], b[1], c[1]),
                Self::__fma(a[2], b[2], c[2]),
                Self::__fma(a[3], b[3], c[3]),
            ]
        }

        /// c − a·b, lane by lane, fused where the target has FMA.
        #[cfg(#plain)]
        #[inline(always)]
        fn __lvfnma(a: [f64; 4], b: [f64; 4], c: [f64; 4]) -> [f64; 4] {
            [
                Self::__fma(-a[0], b[0], c[0]),
                Self::__fma(-a[1], b[1], c[1]),
                Self::__fma(-a[2], b[2], c[2]),
                Self::__fma(-a[3], b[3], c[3]),
            ]
        }
    }
}
