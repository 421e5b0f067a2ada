#[denavit_derive::robot(file = "../examples/pr_arm.toml")]
pub struct PrArm {
    m1: f64,
}

fn main() {}
