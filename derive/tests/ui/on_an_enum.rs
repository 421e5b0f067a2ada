#[denavit_derive::robot(file = "../examples/pr_arm.toml")]
pub enum PrArm {
    A,
}

fn main() {}
