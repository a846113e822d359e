//! The map-file reader never panics; an accepted map's own encoding reads back to the
//! same encoding.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;
use stragen_map::Map;

fuzz_target!(|data: &[u8]| {
    if let Ok(map) = Map::from_bytes(data, Path::new("fuzz.stragen")) {
        for (a, b) in map.edges() {
            assert!(a.index() < map.node_count() && b.index() < map.node_count());
        }
        let bytes = map.to_bytes();
        let again =
            Map::from_bytes(&bytes, Path::new("again.stragen")).expect("own encoding reads back");
        assert_eq!(again.to_bytes(), bytes);
    }
});
