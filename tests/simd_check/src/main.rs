//! Prints the generated C(q, q̇) of the Panda and of the test arm mixed7 at 16 fixed inputs, one
//! entry per line, to compare the vector code built with AVX and FMA against its SSE2 form (see
//! Cargo.toml).

mod panda {
    include!("../../generated/panda.rs");
}
mod mixed7 {
    include!("../../generated/mixed7.rs");
}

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
        let c = panda::Panda.coriolis_matrix(&q, &qd);
        let arm = mixed7::Mixed7 {
            L3: 0.35,
            M: 1.2,
            g: 9.81,
        };
        let d = arm.coriolis_matrix(&q, &qd);
        for x in c.iter().chain(d.iter()) {
            println!("{x:.17e}");
        }
    }
}
