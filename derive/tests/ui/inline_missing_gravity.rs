// Gravity is required, as in the robot file.
#[denavit_derive::robot(convention = "dh")]
#[joint(revolute, a = l1, mass = m1)]
pub struct Arm {
    pub l1: f64,
    pub m1: f64,
}

fn main() {}
