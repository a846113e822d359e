//! Fuzz target: see `fuzz/checks/urdf_text.rs` for what it checks.
#![no_main]

#[path = "../checks/urdf_text.rs"]
mod urdf_text;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    urdf_text::check(data);
});
