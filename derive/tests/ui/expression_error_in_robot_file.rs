// trybuild compiles this in target/tests/trybuild/denavit-derive: the path goes back to derive/.
#[denavit_derive::robot(file = "../../../../derive/tests/ui/robots/bad_expression.toml")]
pub struct Bad;

fn main() {}
