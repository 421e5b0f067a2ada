//! Prints the generated Panda's C(q, q̇) at 16 fixed inputs, one entry per line, to compare the
//! vector code built with AVX and FMA against its SSE2 form (see Cargo.toml).

include!("../../generated/panda.rs");

fn main() {
    let mut s = 0x9e3779b97f4a7c15u64;
    let mut r = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let vector = if cfg!(all(target_feature = "avx", target_feature = "fma")) {
        "avx+fma"
    } else {
        "sse2"
    };
    println!("# lanes: {vector}");
    for _ in 0..16 {
        let q = nalgebra::SVector::<f64, 7>::from_fn(|_, _| 3.0 * r());
        let qd = nalgebra::SVector::<f64, 7>::from_fn(|_, _| 2.0 * r());
        let c = Panda.coriolis_matrix(&q, &qd);
        for x in c.iter() {
            println!("{x:.17e}");
        }
    }
}
