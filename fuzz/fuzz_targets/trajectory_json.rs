//! Fuzz target: see `fuzz/checks/trajectory_json.rs` for what it checks.
#![no_main]

#[path = "../checks/mod.rs"]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    checks::trajectory_json::check(data);
});
