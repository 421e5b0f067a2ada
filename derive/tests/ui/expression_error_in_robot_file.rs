// tests/ui.rs copies tests/ui/robots/ to robots/ in the folder trybuild compiles this in.
#[denavit_derive::robot(file = "robots/bad_expression.toml")]
pub struct Bad;

fn main() {}
