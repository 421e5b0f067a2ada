//! The macro used as a user would: the PR arm's generated model, compared with the seed's solution.

#[denavit_derive::robot(file = "../examples/pr_arm.toml")]
pub struct PrArm;

#[denavit_derive::robot(file = "../examples/puma560.toml")]
pub struct Puma560;

use nalgebra::SVector;

#[test]
fn seed_model_from_the_macro() {
    let arm = PrArm {
        I2: 0.1,
        a1: 0.3,
        g: 9.81,
        l2: 0.5,
        m1: 1.5,
        m2: 2.0,
    };
    let (q, qd) = (
        SVector::<f64, 2>::new(0.2, 0.7),
        SVector::<f64, 2>::new(0.4, -1.3),
    );
    let b = arm.mass_matrix(&q);
    assert!((b[(0, 0)] - 3.5).abs() < 1e-12);
    assert!((b[(0, 1)] - 2.0 * 0.5 * 0.7f64.cos()).abs() < 1e-12);
    assert!((b[(1, 1)] - (2.0 * 0.25 + 0.1)).abs() < 1e-12);
    assert!((arm.gravity(&q)[1] + 2.0 * 9.81 * 0.5 * 0.7f64.sin()).abs() < 1e-12);
    assert!((arm.coriolis_matrix(&q, &qd)[(0, 1)] + 2.0 * 0.5 * 0.7f64.sin() * -1.3).abs() < 1e-12);
    assert_eq!(PrArm::DOF, 2);
    let y = arm.regressor(&q, &qd, &qd) * arm.base_parameters();
    let tau = arm.inverse_dynamics(&q, &qd, &qd);
    assert!((y - tau).norm() < 1e-12);
    assert_eq!(Puma560::DOF, 6);
    let puma = Puma560;
    let z = SVector::<f64, 6>::zeros();
    assert!((puma.inverse_dynamics(&z, &z, &z) - puma.gravity(&z)).norm() < 1e-12);
}
