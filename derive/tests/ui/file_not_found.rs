#[denavit_derive::robot(file = "robots/no_such_robot.toml")]
pub struct Robot;

fn main() {}
