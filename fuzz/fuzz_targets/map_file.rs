//! Fuzz target: see `fuzz/checks/map_file.rs` for what it checks.
#![no_main]

#[path = "../checks/mod.rs"]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    checks::map_file::check(data);
});
