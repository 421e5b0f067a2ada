//! denavit-derive: the `#[robot]` attribute, which expands a robot definition into the same struct
//! and impl as `denavit generate` writes for it. The robot comes from a TOML or URDF file (`file = "robots/ur5.urdf"`) or is written
//! inline, in Rust.
//!
//! # The file form
//!
//! ```ignore
//! #[denavit_derive::robot(file = "robots/pr_arm.toml")]
//! pub struct PrArm; // fields I2, a1, g, l2, m1, m2: the file's symbols, sorted by name
//! ```
//!
//! The path is relative to the crate's manifest directory; the struct is a unit struct, and the
//! macro writes its fields.
//!
//! # The inline form
//!
//! The joints are `#[joint(...)]` attributes below `#[robot(...)]`, one per joint from the base,
//! with the keys of the robot file's `[[joint]]` tables; the values are Rust expressions, and the
//! struct's fields are the model's symbols:
//!
//! ```
//! use core::f64::consts::FRAC_PI_2;
//!
//! #[denavit_derive::robot(convention = "dh", gravity = [-g, 0.0, 0.0])]
//! #[joint(prismatic, name = "d1", theta = 0.0, a = a1, alpha = FRAC_PI_2, mass = m1)]
//! #[joint(revolute, name = "theta2", mass = m2, com = [l2, 0.0, 0.0], inertia(zz = I2))]
//! #[derive(Clone, Copy, Debug)]
//! #[allow(non_snake_case)]
//! pub struct PrArm {
//!     pub a1: f64,
//!     pub g: f64,
//!     pub l2: f64,
//!     pub m1: f64,
//!     pub m2: f64,
//!     /// The second link's inertia about its z axis.
//!     pub I2: f64,
//! }
//!
//! let arm = PrArm { a1: 0.3, g: 9.81, l2: 0.5, m1: 1.5, m2: 2.0, I2: 0.1 };
//! let q = nalgebra::SVector::<f64, 2>::new(0.2, 0.7);
//! assert!((arm.mass_matrix(&q)[(0, 0)] - 3.5).abs() < 1e-12);
//! ```
//!
//! `#[robot(...)]` takes, for the inline form:
//! - `gravity = [gx, gy, gz]` (required): the gravity acceleration in the base frame;
//! - `convention = "dh"` (standard Denavit–Hartenberg, the default) or `"mdh"` (modified);
//! - `parameters = "file"` (the default) or `"standard"`, as for the file form.
//!
//! `#[joint(...)]` starts with the joint type, `revolute` or `prismatic`, then takes:
//! - `name = "theta1"`: the joint variable's name (default `q1`, `q2`, ...);
//! - `theta`, `d`, `a`, `alpha`, `offset`: the DH row (default 0). The joint's own variable
//!   (`theta` of a revolute joint, `d` of a prismatic one) is left out: a fixed shift of it is
//!   the `offset`;
//! - `mass = m1` (required), `com = [x, y, z]` (default the origin), in the link frame;
//! - `inertia(xx = .., yy = .., zz = .., xy = .., yz = .., xz = ..)` about the centre of mass
//!   (missing entries are 0), or a symmetric `inertia = [[..], [..], [..]]`;
//! - `friction(viscous = fv, coulomb = fc)`, with `coulomb = [fc_plus, fc_minus]` for an
//!   asymmetric one;
//! - `rotor(inertia = jm, gear = 100.0)` (the gear ratio defaults to 1).
//!
//! A value is a Rust expression of:
//! - numbers: `0.5`, `2`, `1e-3`, `0.25_f64`, read as the exact decimal written (`0.1` is 1/10);
//! - the struct's fields, which become the model's symbols;
//! - the `f64::consts` constants with an exact form: `PI`, `TAU`, `FRAC_PI_2`, `FRAC_PI_3`,
//!   `FRAC_PI_4`, `FRAC_PI_6`, `FRAC_PI_8`, `FRAC_1_PI`, `FRAC_2_PI`, `SQRT_2`,
//!   `FRAC_1_SQRT_2`, as `core::f64::consts::PI` / `std::f64::consts::PI`, or imported and bare
//!   (`PI`, `consts::PI`): the name must resolve as it would in Rust, and the expansion checks it
//!   does (so the `use` counts as used). π stays exact, so sin and cos of its multiples are exact;
//! - `+ - * /`, unary `-`, parentheses, `x.powi(n)`, `x.powf(r)` (a number `r`), `x.sqrt()`,
//!   `x.recip()`, `x.sin()`, `x.cos()`, `x.tan()`, and the same as `f64::sqrt(x)`, ...
//!
//! The struct is kept as written (its attributes, doc comments, visibility and field order); the
//! macro adds only the impl, identical to the file form's for the same robot. So it takes its own
//! derives, and `#[allow(non_snake_case)]` for fields such as `I2`. Its fields must be `f64`, and
//! they are exactly the model's symbols: a field that no value uses, or one that drops out of the
//! model, is an error, as is a name in a value that is neither a field nor a constant. A robot
//! without symbols is a unit struct, `pub struct Pendulum;`. The struct cannot be generic.
//!
//! # Errors
//!
//! Every mistake is a compile error at the user's token, all of them at once, not only the first
//! (unknown keys and names come with a "did you mean"). On error the struct is still defined, and
//! for the inline form with a stand-in impl (`DOF` and the functions of `n` joints, whose bodies
//! are unreachable), so the code that uses the robot brings no cascade of errors.
//!
//! Only the entry point lives here: `expand.rs` (the attribute's keys, the two forms),
//! `inline.rs` (the `#[joint]` attributes → the DH table), `rust_expr.rs` (Rust expressions →
//! the engine's expressions) and `suggest.rs` (did you mean) work on `proc_macro2` types so that
//! they can be tested; `scratch.rs` runs the derivation on a thread of its own, so that the
//! compiler's proc-macro server keeps no memory from one expansion to the next.

mod expand;
// The fuzz target's body; the fuzz crate includes these modules by path.
#[allow(dead_code)]
mod fuzz;
mod inline;
mod rust_expr;
mod scratch;
mod suggest;

use proc_macro::TokenStream;

/// Generates a robot's model from its TOML or URDF file, `#[robot(file = "robots/pr_arm.toml")]`, or
/// from the `#[joint(...)]` attributes that follow it,
/// `#[robot(gravity = [0.0, -g, 0.0])] #[joint(revolute, a = l1, mass = m1)]`; both take an
/// optional `parameters = "standard"`. See the crate documentation for the syntax.
#[proc_macro_attribute]
pub fn robot(attr: TokenStream, item: TokenStream) -> TokenStream {
    expand::robot(attr.into(), item.into()).into()
}
