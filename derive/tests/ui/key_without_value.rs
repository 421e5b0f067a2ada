#[denavit_derive::robot(file)]
pub struct PrArm;

fn main() {}
