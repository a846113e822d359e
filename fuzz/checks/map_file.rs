//! The map-file reader never panics; an accepted map's own encoding reads back to the
//! same encoding.
//!
//! Shared by the fuzz target `fuzz/fuzz_targets/map_file.rs` and the corpus replay
//! `crates/stragen-plan/tests/fuzz_corpus.rs`, through `fuzz/checks/mod.rs`.

use std::path::Path;
use stragen_map::Map;

pub(crate) fn check(data: &[u8]) -> bool {
    let Ok(map) = Map::from_bytes(data, Path::new("fuzz.stragen")) else {
        return false;
    };
    {
        for (a, b) in map.edges() {
            assert!(a.index() < map.node_count() && b.index() < map.node_count());
        }
        let bytes = map.to_bytes();
        let again =
            Map::from_bytes(&bytes, Path::new("again.stragen")).expect("own encoding reads back");
        assert_eq!(again.to_bytes(), bytes);
    }
    true
}
