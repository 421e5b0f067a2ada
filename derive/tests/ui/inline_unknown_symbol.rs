// A name that is neither a field of the struct nor a known constant.
#[denavit_derive::robot(gravity = [0.0, -g, 0.0])]
#[joint(revolute, a = l1, mass = m1, com = [l3 / 2.0, 0.0, 0.0])]
pub struct Arm {
    pub g: f64,
    pub l1: f64,
    pub l2: f64,
    pub m1: f64,
}

fn main() {}
