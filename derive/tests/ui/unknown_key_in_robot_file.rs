// tests/ui.rs copies tests/ui/robots/ to robots/ in the folder trybuild compiles this in.
#[denavit_derive::robot(file = "robots/unknown_key.toml")]
pub struct Bad;

fn main() {}
