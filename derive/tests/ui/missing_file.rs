#[denavit_derive::robot()]
pub struct PrArm;

fn main() {}
