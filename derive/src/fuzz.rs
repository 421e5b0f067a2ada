//! The body of the `macro_attribute` fuzz target (`fuzz/`), here so that `cargo test` replays
//! what the fuzzer found (tests/data/fuzz_regressions/macro_attribute/) through the same code.
//!
//! An input is the attribute's tokens, a line break, then the item's: `robot` must return
//! tokens (the expansion or compile errors) for any text that lexes, never panic.

use proc_macro2::TokenStream;

/// Expands `#[robot(ATTR)] ITEM` for `text` = "ATTR\nITEM" (text that does not lex as Rust
/// tokens is not an input the compiler would pass).
pub fn macro_attribute(text: &str) {
    let (attr, item) = text.split_once('\n').unwrap_or((text, "pub struct Fuzz;"));
    let (Ok(attr), Ok(item)) = (attr.parse::<TokenStream>(), item.parse::<TokenStream>()) else {
        return;
    };
    let out = crate::expand::robot(attr, item);
    assert!(!out.is_empty(), "an expansion or an error");
}

#[cfg(test)]
mod tests {
    /// The inputs the fuzzer found once, and the seeds, replayed.
    #[test]
    fn replay_the_kept_inputs() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../tests/data/fuzz_regressions/macro_attribute");
        let mut seen = 0;
        for entry in std::fs::read_dir(&dir).expect("the regression folder") {
            let path = entry.expect("an entry").path();
            let bytes = std::fs::read(&path).expect("readable");
            if let Ok(text) = std::str::from_utf8(&bytes) {
                super::macro_attribute(text);
                seen += 1;
            }
        }
        assert!(seen >= 3, "the seeds are there");
    }
}
