//! Compiles the generated Puma 560 and Panda models without the standard library (the Panda's
//! C(q, q̇) has vector code: SSE2 intrinsics from `core::arch` by default on x86-64, AVX ones with
//! AVX and FMA enabled; .ci/run builds both).
#![no_std]

mod puma560 {
    include!("../../generated/puma560.rs");
}
mod panda {
    include!("../../generated/panda.rs");
}

/// One call of each generated function, so that all of them are compiled.
pub fn touch(q: &nalgebra::SVector<f64, 6>) -> f64 {
    let r = puma560::Puma560;
    r.inverse_dynamics(q, q, q)[0] + r.mass_matrix(q)[(0, 0)] + r.gravity(q)[1] + r.coriolis_matrix(q, q)[(1, 2)]
        + r.regressor(q, q, q)[(0, 0)]
        + r.base_parameters()[0]
        + r.end_effector_pose(q)[(0, 3)]
        + r.jacobian(q)[(0, 0)]
}

/// The Panda's C(q, q̇).
pub fn touch_panda(q: &nalgebra::SVector<f64, 7>) -> f64 {
    panda::Panda.coriolis_matrix(q, q)[(1, 2)]
}
