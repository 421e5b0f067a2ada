// A joint's variable is an argument of the generated functions, not a field.
#[denavit_derive::robot(gravity = [0.0, -g, 0.0])]
#[joint(revolute, name = "theta1", a = l1, mass = m1, offset = theta1)]
pub struct Arm {
    pub g: f64,
    pub l1: f64,
    pub m1: f64,
    pub theta1: f64,
}

fn main() {}
