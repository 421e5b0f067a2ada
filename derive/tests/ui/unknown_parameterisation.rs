#[denavit_derive::robot(file = "../examples/pr_arm.toml", parameters = "minimal")]
pub struct PrArm;

fn main() {}
