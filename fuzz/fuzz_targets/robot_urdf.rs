//! The URDF reader on any text: a located error or a robot, never a crash.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        denavit::fuzz::robot_urdf(text);
    }
});
