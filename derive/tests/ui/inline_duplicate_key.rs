// A key given twice in one joint: the second is the error.
#[denavit_derive::robot(gravity = [0.0, -g, 0.0])]
#[joint(revolute, a = l1, mass = m1, a = 0.5)]
pub struct Arm {
    pub g: f64,
    pub l1: f64,
    pub m1: f64,
}

fn main() {}
