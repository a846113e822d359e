//! Fuzz target: see `fuzz/checks/ros_timing.rs` for what it checks.
#![no_main]

#[path = "../checks/mod.rs"]
mod checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    checks::ros_timing::check(data);
});
