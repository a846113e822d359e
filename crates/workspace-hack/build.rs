//! No code: see `Cargo.toml`. (A build script, so that the host-side
//! `[build-dependencies]` are part of the build.)

fn main() {}
