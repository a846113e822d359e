//! The trajectory JSON reader (`stragen view --trajectory`, `check`, Python's
//! `Trajectory.read_json`) never panics and holds no list longer than
//! [`stragen_plan::MAX_TRAJECTORY_ROWS`]; an accepted trajectory is consistent (one node,
//! kind and time per row, every row as wide as the columns) and round-trips through its
//! own JSON.
//!
//! Shared by the fuzz target `fuzz/fuzz_targets/trajectory_json.rs` and the corpus replay
//! `crates/stragen-plan/tests/fuzz_corpus.rs`, through `fuzz/checks/mod.rs`.

use stragen_plan::Trajectory;

pub(crate) fn check(data: &[u8]) -> bool {
    let Ok(text) = std::str::from_utf8(data) else {
        return false;
    };
    let path = std::path::Path::new("fuzz.json");
    let Ok(t) = Trajectory::from_json(text, path) else {
        return false;
    };
    let d = t.columns().len();
    assert!(t.rows().len() <= stragen_plan::MAX_TRAJECTORY_ROWS);
    assert!(t.rows().iter().all(|r| r.len() == d));
    assert_eq!(t.row_nodes().len(), t.rows().len());
    if let Some(times) = t.times() {
        assert_eq!(times.len(), t.rows().len());
    }
    let again = Trajectory::from_json(&t.to_json(), path).expect("its own JSON reads back");
    assert_eq!(again.rows().len(), t.rows().len());
    assert_eq!(again.columns(), t.columns());
    true
}
