//! What each fuzz target checks, one module per target. Each `check` returns whether
//! the input was accepted (parsed, loaded, fitted); it panics on a broken guarantee.
//!
//! Included by every fuzz target (`fuzz/fuzz_targets/`) and by the corpus replay
//! `crates/stragen-plan/tests/fuzz_corpus.rs`, so that both check the same things.

#![allow(dead_code)]

pub(crate) mod csv_table;
pub(crate) mod layout_json;
pub(crate) mod map_file;
pub(crate) mod normalization;
pub(crate) mod query;
pub(crate) mod ros_timing;
pub(crate) mod trajectory_json;

/// The layout the CSV, query and normalization checks read against.
pub(crate) const LAYOUT: &str = r#"{"groups": [
  {"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]},
  {"name": "q", "subgroups": [{"name": "b", "columns": [{"name": "t", "unit": "rad"}]}]}]}"#;

/// The names of the targets, as in `fuzz/Cargo.toml` and `fuzz/corpus/`.
pub(crate) const TARGETS: [&str; 7] = [
    "csv_table",
    "layout_json",
    "map_file",
    "normalization",
    "query",
    "ros_timing",
    "trajectory_json",
];
