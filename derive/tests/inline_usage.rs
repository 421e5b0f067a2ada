//! The inline form used as a user would: each robot written with #[joint] attributes, checked
//! against the same robot read from its file by the file form (to 1e-12), and a pendulum against
//! its closed form.

use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, FRAC_PI_6};
use nalgebra::SVector;

#[denavit_derive::robot(file = "../examples/pr_arm.toml")]
pub struct FilePrArm;

/// The seed's PR arm, written inline (fields in the user's order, with the user's derives).
#[denavit_derive::robot(convention = "dh", gravity = [-g, 0.0, 0.0])]
#[joint(prismatic, name = "d1", theta = 0.0, a = a1, alpha = FRAC_PI_2, mass = m1)]
#[joint(revolute, name = "theta2", mass = m2, com = [l2, 0.0, 0.0], inertia(zz = I2))]
#[derive(Clone, Copy, Debug)]
#[allow(non_snake_case)]
pub struct PrArm {
    pub a1: f64,
    pub g: f64,
    pub l2: f64,
    pub m1: f64,
    pub m2: f64,
    /// The second link's inertia about its z axis.
    pub I2: f64,
}

#[denavit_derive::robot(file = "tests/robots/mdh_arm.toml")]
pub struct FileMdhArm;

/// An MDH arm with an offset, a prismatic joint, friction, a rotor and symbolic lengths.
#[denavit_derive::robot(convention = "mdh", gravity = [0.0, 0.0, -g])]
#[joint(revolute, offset = FRAC_PI_6, mass = m1, com = [l1 / 2.0, 0.0, 0.0], inertia(zz = I1))]
#[joint(
    prismatic,
    alpha = -FRAC_PI_2,
    theta = FRAC_PI_4,
    offset = 0.1,
    mass = m2,
    inertia(xx = 0.01, yy = 0.02, zz = 0.03),
    friction(viscous = fv2, coulomb = [0.5, 0.4])
)]
#[joint(
    revolute,
    name = "wrist",
    a = L,
    alpha = core::f64::consts::PI / 2.0,
    d = 0.05,
    mass = m3,
    com = [L / 2.0, 0.0, 0.0],
    inertia(yy = m3 * L.powi(2) / 12.0, zz = m3 * L * L / 12.0),
    rotor(inertia = Jm, gear = 50.0)
)]
#[derive(Clone, Copy)]
#[allow(non_snake_case)]
pub struct MdhArm {
    pub g: f64,
    pub l1: f64,
    pub m1: f64,
    pub I1: f64,
    pub m2: f64,
    pub fv2: f64,
    pub L: f64,
    pub m3: f64,
    pub Jm: f64,
}

/// No symbols: a unit struct, every value a number.
#[denavit_derive::robot(gravity = [0.0, -9.81, 0.0])]
#[joint(revolute, a = 1.0, mass = 2.0, com = [-0.5, 0.0, 0.0])]
pub struct Pendulum;

fn close<const R: usize, const C: usize>(
    a: &nalgebra::SMatrix<f64, R, C>,
    b: &nalgebra::SMatrix<f64, R, C>,
) -> bool {
    (a - b).norm() <= 1e-12 * (1.0 + b.norm())
}

#[test]
fn pr_arm_inline_matches_the_file_form() {
    let arm = PrArm {
        a1: 0.3,
        g: 9.81,
        l2: 0.5,
        m1: 1.5,
        m2: 2.0,
        I2: 0.1,
    };
    let file = FilePrArm {
        I2: 0.1,
        a1: 0.3,
        g: 9.81,
        l2: 0.5,
        m1: 1.5,
        m2: 2.0,
    };
    assert_eq!(PrArm::DOF, 2);
    for (q, qd, qdd) in [
        ([0.2, 0.7], [0.4, -1.3], [1.0, 0.5]),
        ([-0.4, 2.1], [0.0, 0.9], [-0.3, 0.2]),
    ] {
        let (q, qd, qdd) = (SVector::from(q), SVector::from(qd), SVector::from(qdd));
        assert!(close(&arm.mass_matrix(&q), &file.mass_matrix(&q)));
        assert!(close(
            &arm.inverse_dynamics(&q, &qd, &qdd),
            &file.inverse_dynamics(&q, &qd, &qdd)
        ));
        assert!(close(
            &arm.end_effector_pose(&q),
            &file.end_effector_pose(&q)
        ));
        // And the seed's closed form: b11 = m1 + m2, b12 = m2 l2 cos θ2.
        let b = arm.mass_matrix(&q);
        assert!((b[(0, 0)] - 3.5).abs() < 1e-12);
        assert!((b[(0, 1)] - 2.0 * 0.5 * q[1].cos()).abs() < 1e-12);
    }
}

#[test]
fn mdh_arm_inline_matches_the_file_form() {
    let arm = MdhArm {
        g: 9.81,
        l1: 0.4,
        m1: 3.0,
        I1: 0.05,
        m2: 2.0,
        fv2: 0.7,
        L: 0.6,
        m3: 1.2,
        Jm: 1e-4,
    };
    let file = FileMdhArm {
        I1: arm.I1,
        Jm: arm.Jm,
        L: arm.L,
        fv2: arm.fv2,
        g: arm.g,
        l1: arm.l1,
        m1: arm.m1,
        m2: arm.m2,
        m3: arm.m3,
    };
    assert_eq!(MdhArm::DOF, 3);
    for (q, qd, qdd) in [
        ([0.3, 0.2, -0.8], [0.5, -0.4, 1.1], [0.2, 0.3, -0.6]),
        ([1.9, -0.1, 0.4], [-1.2, 0.3, 0.0], [0.0, 1.0, 0.7]),
    ] {
        let (q, qd, qdd) = (SVector::from(q), SVector::from(qd), SVector::from(qdd));
        assert!(close(&arm.mass_matrix(&q), &file.mass_matrix(&q)));
        assert!(close(
            &arm.inverse_dynamics(&q, &qd, &qdd),
            &file.inverse_dynamics(&q, &qd, &qdd)
        ));
        assert!(close(&arm.gravity(&q), &file.gravity(&q)));
        assert!(close(&arm.jacobian(&q), &file.jacobian(&q)));
        assert!(close(
            &arm.coriolis_matrix(&q, &qd),
            &file.coriolis_matrix(&q, &qd)
        ));
        let y = arm.regressor(&q, &qd, &qdd) * arm.base_parameters();
        assert!(close(&y, &arm.inverse_dynamics(&q, &qd, &qdd)));
        // The rotor adds gear² Jm to b33.
        let mut heavier = arm;
        heavier.Jm += 1e-3;
        let db = heavier.mass_matrix(&q)[(2, 2)] - arm.mass_matrix(&q)[(2, 2)];
        assert!((db - 2500.0 * 1e-3).abs() < 1e-9);
    }
}

#[test]
fn numeric_pendulum_matches_its_closed_form() {
    let p = Pendulum;
    for q in [0.0, 0.3, 2.0] {
        let q = SVector::<f64, 1>::new(q);
        assert!((p.mass_matrix(&q)[(0, 0)] - 0.5).abs() < 1e-12);
        assert!((p.gravity(&q)[0] - 9.81 * q[0].cos()).abs() < 1e-12);
    }
}
