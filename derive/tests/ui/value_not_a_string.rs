#[denavit_derive::robot(file = 42)]
pub struct PrArm;

fn main() {}
