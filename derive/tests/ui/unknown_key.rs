#[denavit_derive::robot(fil = "../examples/pr_arm.toml")]
pub struct PrArm;

fn main() {}
