// Values are a small part of Rust: an `if`, a `%` or `exp` has no exact symbolic form here.
#[denavit_derive::robot(gravity = [0.0, -g, 0.0])]
#[joint(revolute, a = l1 % 2.0, d = l1.exp(), mass = m1)]
pub struct Arm {
    pub g: f64,
    pub l1: f64,
    pub m1: f64,
}

fn main() {}
