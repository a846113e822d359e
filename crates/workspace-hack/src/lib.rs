//! No code: a dependency of the workspace's binaries (`stragen`, the Python extension,
//! `xtask`) that turns on, for the third-party crates they share with the tests, the
//! features the tests' dev-dependencies turn on. `cargo test --workspace`, `cargo build -p
//! stragen-cli` and maturin's build of `stragen-py` then resolve every shared crate to one
//! feature set, and one build of it serves them all (see this crate's `Cargo.toml`).
