// A misspelt key of #[joint(...)]: the error is at the key and suggests the right one.
#[denavit_derive::robot(gravity = [0.0, -g, 0.0])]
#[joint(revolute, a = l1, alfa = core::f64::consts::FRAC_PI_2, mass = m1)]
pub struct Arm {
    pub g: f64,
    pub l1: f64,
    pub m1: f64,
}

fn main() {}
