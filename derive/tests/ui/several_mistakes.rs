// Three mistakes, three errors; the struct is still defined, so the code that names it
// brings no cascade of errors.
#[denavit_derive::robot(fil = "../examples/pr_arm.toml", parameters = "minimal", extra = "x")]
pub struct PrArm;

fn main() {
    let _arm = PrArm;
}
