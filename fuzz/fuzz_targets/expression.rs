//! The expression parser on any text: an error or an expression, never a crash; what parses
//! prints to text that parses back to the same expression.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        denavit::fuzz::expression(text);
    }
});
