//! denavit-derive: `#[denavit_derive::robot(file = "robots/x.toml")] pub struct X;` expands to the
//! same struct and impl as `denavit generate` writes for that robot (the path is relative to the
//! crate's manifest directory).
//!
//! Only the entry point lives here; `expand.rs` works on `proc_macro2` types so it can be tested.

mod expand;

use proc_macro::TokenStream;

/// Generates a robot's model from its TOML file: `#[robot(file = "robots/pr_arm.toml")]`, with
/// an optional `parameters = "standard"`.
#[proc_macro_attribute]
pub fn robot(attr: TokenStream, item: TokenStream) -> TokenStream {
    expand::robot(attr.into(), item.into()).into()
}
