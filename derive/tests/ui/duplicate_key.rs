#[denavit_derive::robot(file = "../examples/pr_arm.toml", file = "../examples/puma560.toml")]
pub struct PrArm;

fn main() {}
