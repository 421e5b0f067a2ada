// Numeric inertia entries must make a positive semidefinite tensor (here xy² > xx·yy). The
// stand-in impl keeps the calls below compiling, the regressor's among them.
use nalgebra::{SMatrix, SVector};

#[denavit_derive::robot(gravity = [0.0, -g, 0.0])]
#[joint(revolute, a = l1, mass = m1, inertia(xx = 1.0, yy = 1.0, zz = 1.0, xy = 2.0))]
pub struct Arm {
    pub g: f64,
    pub l1: f64,
    pub m1: f64,
}

fn main() {
    let arm = Arm { g: 9.81, l1: 1.0, m1: 1.0 };
    let q = SVector::<f64, 1>::zeros();
    let y: SMatrix<f64, 1, 2> = arm.regressor(&q, &q, &q);
    let _tau = y * arm.base_parameters::<2>() + arm.gravity(&q);
}
