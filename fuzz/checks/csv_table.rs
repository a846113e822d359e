//! The CSV table loader never panics, and whatever it accepts is finite and whole rows.
//!
//! Shared by the fuzz target `fuzz/fuzz_targets/csv_table.rs` and the corpus replay
//! `crates/stragen-plan/tests/fuzz_corpus.rs`, through `fuzz/checks/mod.rs`.

use std::path::Path;
use stragen_groups::Layout;
use stragen_groups::table::read_csv_from;

pub(crate) fn check(data: &[u8]) -> bool {
    let layout = Layout::from_json(super::LAYOUT).expect("valid layout");
    match read_csv_from(data, Path::new("fuzz.csv"), &layout, 1) {
        Ok(table) => {
            assert!(!table.is_empty());
            assert_eq!(table.values().len(), table.len() * layout.dim());
            assert!(table.values().iter().all(|v| v.is_finite()));
            true
        }
        Err(e) => {
            assert!(e.to_string().starts_with("fuzz.csv"), "{e}");
            false
        }
    }
}
