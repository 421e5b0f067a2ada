// The convention is "dh" or "mdh".
#[denavit_derive::robot(convention = "mhd", gravity = [0.0, -g, 0.0])]
#[joint(revolute, a = l1, mass = m1)]
pub struct Arm {
    pub g: f64,
    pub l1: f64,
    pub m1: f64,
}

fn main() {}
