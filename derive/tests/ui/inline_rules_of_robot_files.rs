// The macro checks the values by the same rules as a robot file (`denavit::model::validate`):
// a negative inertia entry at that entry, a negative rotor inertia, and a key that only a
// robot file's `[[joint]]` takes.
use nalgebra::SVector;

#[denavit_derive::robot(gravity = [0.0, -g, 0.0])]
#[joint(revolute, a = l1, mass = m1, inertia(xx = 1.0, yy = -1.0, zz = 1.0))]
#[joint(revolute, a = l1, mass = m1, rotor(inertia = -0.5))]
#[joint(revolute, a = l1, mass = m1, parent = "theta1")]
pub struct Arm {
    pub g: f64,
    pub l1: f64,
    pub m1: f64,
}

fn main() {
    let arm = Arm { g: 9.81, l1: 1.0, m1: 1.0 };
    let q = SVector::<f64, 3>::zeros();
    let _g = arm.gravity(&q);
}
