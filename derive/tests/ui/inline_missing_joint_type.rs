// A joint without its type: the error is at the attribute.
#[denavit_derive::robot(gravity = [0.0, -g, 0.0])]
#[joint(a = l1, mass = m1)]
pub struct Arm {
    pub g: f64,
    pub l1: f64,
    pub m1: f64,
}

fn main() {}
