//! The layout parser never panics; an accepted layout round-trips through JSON.
//!
//! Shared by the fuzz target `fuzz/fuzz_targets/layout_json.rs` and the corpus replay
//! `crates/stragen-plan/tests/fuzz_corpus.rs`, through `fuzz/checks/mod.rs`.

use stragen_groups::Layout;

pub(crate) fn check(data: &[u8]) -> bool {
    let Ok(text) = std::str::from_utf8(data) else {
        return false;
    };
    let Ok(layout) = Layout::from_json(text) else {
        return false;
    };
    {
        let total: usize = layout.groups().iter().map(|g| g.dim()).sum();
        assert_eq!(total, layout.dim());
        assert_eq!(
            Layout::from_json(&layout.to_json()).expect("round trip"),
            layout
        );
    }
    true
}
