//! The CSV table loader never panics, and whatever it accepts is finite and whole rows.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;
use stragen_groups::Layout;
use stragen_groups::table::read_csv_from;

const LAYOUT: &str = r#"{"groups": [
  {"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]},
  {"name": "q", "subgroups": [{"name": "b", "columns": [{"name": "t", "unit": "rad"}]}]}]}"#;

fuzz_target!(|data: &[u8]| {
    let layout = Layout::from_json(LAYOUT).expect("valid layout");
    if let Ok(table) = read_csv_from(data, Path::new("fuzz.csv"), &layout, 1) {
        assert!(table.len() >= 1);
        assert_eq!(table.values().len(), table.len() * layout.dim());
        assert!(table.values().iter().all(|v| v.is_finite()));
    }
});
