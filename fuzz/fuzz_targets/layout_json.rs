//! The layout parser never panics; an accepted layout round-trips through JSON.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stragen_groups::Layout;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(layout) = Layout::from_json(text) {
        let total: usize = layout.groups().iter().map(|g| g.dim()).sum();
        assert_eq!(total, layout.dim());
        assert_eq!(
            Layout::from_json(&layout.to_json()).expect("round trip"),
            layout
        );
    }
});
