// `E` has no exact form in the engine (π and √2 have).
#[denavit_derive::robot(gravity = [0.0, -g, 0.0])]
#[joint(revolute, a = core::f64::consts::E, mass = m1)]
pub struct Arm {
    pub g: f64,
    pub m1: f64,
}

fn main() {}
