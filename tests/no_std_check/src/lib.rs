//! Compiles the generated Puma 560 model without the standard library.
#![no_std]

include!("../../generated/puma560.rs");

/// One call of each generated function, so that all of them are compiled.
pub fn touch(q: &nalgebra::SVector<f64, 6>) -> f64 {
    let r = Puma560;
    r.inverse_dynamics(q, q, q)[0] + r.mass_matrix(q)[(0, 0)] + r.gravity(q)[1] + r.coriolis_matrix(q, q)[(1, 2)]
        + r.regressor(q, q, q)[(0, 0)]
        + r.base_parameters()[0]
        + r.end_effector_pose(q)[(0, 3)]
        + r.jacobian(q)[(0, 0)]
}
