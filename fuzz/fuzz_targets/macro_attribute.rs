//! The `#[robot(...)]` attribute's expansion on any text: the attribute's tokens, a line break,
//! the item's. The proc-macro crate cannot be linked, so its modules are included by path.
#![no_main]

#[path = "../../derive/src/expand.rs"]
mod expand;
#[path = "../../derive/src/fuzz.rs"]
mod fuzz;
#[path = "../../derive/src/inline.rs"]
mod inline;
#[path = "../../derive/src/rust_expr.rs"]
mod rust_expr;
#[path = "../../derive/src/scratch.rs"]
mod scratch;
#[path = "../../derive/src/suggest.rs"]
mod suggest;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        fuzz::macro_attribute(text);
    }
});
