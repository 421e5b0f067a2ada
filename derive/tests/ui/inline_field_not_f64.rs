// The fields are the model's f64 symbols.
#[denavit_derive::robot(gravity = [0.0, -g, 0.0])]
#[joint(revolute, a = l1, mass = m1)]
pub struct Arm {
    pub g: f64,
    pub l1: f32,
    pub m1: f64,
}

fn main() {}
