// A robot comes from a file or from #[joint] attributes, not both.
#[denavit_derive::robot(file = "robots/unknown_key.toml", gravity = [0.0, 0.0, -9.81])]
#[joint(revolute, mass = 1.0)]
pub struct Arm;

fn main() {}
