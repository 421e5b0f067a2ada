// A constant's name resolves as in Rust: `FRAC_PI_2` without its `use` is rustc's own error.
#[denavit_derive::robot(gravity = [0.0, -g, 0.0])]
#[joint(revolute, a = l1, alpha = FRAC_PI_2, mass = m1)]
pub struct Arm {
    pub g: f64,
    pub l1: f64,
    pub m1: f64,
}

fn main() {}
