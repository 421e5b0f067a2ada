// Many mistakes at once: each is its own error at its token, and the struct with a stand-in impl
// is still defined, so the code below that builds the arm and calls its functions brings no
// cascade of errors.
use core::f64::consts::FRAC_PI_2;

#[denavit_derive::robot(convention = "dh", gravity = [-g, 0.0, 0.0], parameter = "standard")]
#[joint(prismatic, name = "d1", a = a1, alpha = FRAC_PI_2, mas = m1)]
#[joint(revolute, name = "theta2", mass = m2, com = [l2, 0.0], inertia(zz = I2, zx = 0.0))]
#[joint(prismatik, mass = "m2", offset = l4)]
#[allow(non_snake_case)]
pub struct PrArm {
    pub a1: f64,
    pub g: f64,
    pub l2: f64,
    pub m1: f64,
    pub m2: f64,
    pub I2: f64,
    pub spare: f64,
}

fn main() {
    let arm = PrArm { a1: 0.3, g: 9.81, l2: 0.5, m1: 1.5, m2: 2.0, I2: 0.1, spare: 0.0 };
    let q = nalgebra::SVector::<f64, 3>::zeros();
    let _b = arm.mass_matrix(&q);
    let _tau = arm.inverse_dynamics(&q, &q, &q);
    assert_eq!(PrArm::DOF, 3);
}
