//! The planner's obstacles file on any text: a located error, a refused problem or a plan,
//! never a crash.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        denavit::fuzz::obstacles_toml(text);
    }
});
