// A revolute joint's theta is its variable: a fixed angle is an `offset`.
#[denavit_derive::robot(gravity = [0.0, -g, 0.0])]
#[joint(revolute, theta = 0.5, a = l1, mass = m1)]
pub struct Arm {
    pub g: f64,
    pub l1: f64,
    pub m1: f64,
}

fn main() {}
