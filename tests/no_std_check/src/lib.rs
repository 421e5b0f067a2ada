//! Compiles every generated golden model without the standard library (the Panda's and mixed7's
//! C(q, q̇) has vector code: SSE2 intrinsics from `core::arch` by default on x86-64, AVX ones with
//! AVX and FMA enabled; .ci/run builds both).
#![no_std]

mod puma560 {
    include!("../../generated/puma560.rs");
}
mod panda {
    include!("../../generated/panda.rs");
}
#[allow(non_snake_case)]
mod pr_arm {
    include!("../../generated/pr_arm.rs");
}
mod mixed7 {
    include!("../../generated/mixed7.rs");
}
mod tree5 {
    include!("../../generated/tree5.rs");
}
/// URDF robots: an arm and a tree.
mod ur5 {
    include!("../../generated/ur5.rs");
}
mod allegro_right_hand {
    include!("../../generated/allegro_right_hand.rs");
}
/// A floating base (q has NQ = 19 entries, v NV = 18).
mod solo12 {
    include!("../../generated/solo12.rs");
}
/// A floating-base quadruped: B split leg by leg, written in pairs.
mod quadruped18 {
    include!("../../generated/quadruped18.rs");
}
/// A floating base from TOML (origins and axes).
mod floating_arm {
    include!("../../generated/floating_arm.rs");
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

/// The quadruped's B (its branch helpers and pair stores).
pub fn touch_quadruped(q: &nalgebra::SVector<f64, 19>) -> f64 {
    quadruped18::Quadruped18.mass_matrix(q)[(0, 7)]
}

/// The Panda's C(q, q̇).
pub fn touch_panda(q: &nalgebra::SVector<f64, 7>) -> f64 {
    panda::Panda.coriolis_matrix(q, q)[(1, 2)]
}

/// The other goldens: each function of the seed's arm, the mixed arm and the tree.
pub fn touch_others(q2: &nalgebra::SVector<f64, 2>, q7: &nalgebra::SVector<f64, 7>, q5: &nalgebra::SVector<f64, 5>) -> f64 {
    let arm = pr_arm::PrArm { I2: 0.1, a1: 0.3, g: 9.81, l2: 0.5, m1: 1.5, m2: 2.0 };
    let m7 = mixed7::Mixed7 { L3: 0.35, M: 1.2, g: 9.81 };
    let t5 = tree5::Tree5 { g: 9.81, m3: 0.9 };
    arm.inverse_dynamics(q2, q2, q2)[0]
        + arm.regressor(q2, q2, q2)[(0, 0)]
        + m7.coriolis_matrix(q7, q7)[(1, 2)]
        + m7.inverse_dynamics(q7, q7, q7)[0]
        + t5.mass_matrix(q5)[(0, 0)]
        + t5.coriolis_matrix(q5, q5)[(1, 2)]
        + t5.regressor(q5, q5, q5)[(0, 0)]
        + t5.jacobian(q5)[(0, 0)]
}

/// The floating-base quadruped: every generated function and the whole-body quantities.
pub fn touch_floating(q: &nalgebra::SVector<f64, 19>, v: &nalgebra::SVector<f64, 18>) -> f64 {
    let r = solo12::Solo;
    r.inverse_dynamics(q, v, v)[0]
        + r.mass_matrix(q)[(0, 0)]
        + r.gravity(q)[2]
        + r.coriolis_vector(q, v)[3]
        + r.regressor(q, v, v)[(0, 0)]
        + r.base_parameters()[0]
        + r.center_of_mass(q)[2]
        + r.center_of_mass_jacobian(q)[(0, 0)]
        + r.centroidal_momentum_matrix(q)[(3, 4)]
        + r.link_pose(q, solo12::SoloLink::FlFoot)[(0, 3)]
        + r.link_jacobian(q, solo12::SoloLink::HrFoot)[(2, 7)]
        + r.forward_dynamics(q, v, v)[0]
}
