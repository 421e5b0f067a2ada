// A field that no value uses: the fields are the model's symbols, so it is an error at the field.
#[denavit_derive::robot(gravity = [0.0, -g, 0.0])]
#[joint(revolute, a = l1, mass = m1)]
pub struct Arm {
    pub g: f64,
    pub l1: f64,
    pub m1: f64,
    pub spare: f64,
}

fn main() {}
