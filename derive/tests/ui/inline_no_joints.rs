// The inline form's keys without a single #[joint].
#[denavit_derive::robot(gravity = [0.0, 0.0, -9.81])]
pub struct Arm;

fn main() {}
