//! Replays the fuzzing corpus (`fuzz/corpus/<target>/`) through the very checks the fuzz
//! targets make (`fuzz/checks/`), as an ordinary test: every input found interesting
//! stays covered, and the seeds that should be accepted are.

use std::path::Path;

#[path = "../../../fuzz/checks/mod.rs"]
mod checks;

#[path = "../../../fuzz/checks/replay.rs"]
mod replay;
use replay::replay;

#[test]
fn every_target_has_a_corpus_and_a_binary() {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    let manifest = std::fs::read_to_string(fuzz.join("Cargo.toml")).unwrap();
    for target in checks::TARGETS {
        assert!(fuzz.join("corpus").join(target).is_dir(), "{target}");
        assert!(
            fuzz.join("fuzz_targets")
                .join(format!("{target}.rs"))
                .is_file(),
            "{target}"
        );
        assert!(
            manifest.contains(&format!("name = \"{target}\"")),
            "{target}"
        );
    }
}

#[test]
fn csv_table_corpus() {
    assert!(replay("csv_table", checks::csv_table::check) >= 1);
}

#[test]
fn layout_json_corpus() {
    assert!(replay("layout_json", checks::layout_json::check) >= 1);
}

#[test]
fn map_file_corpus() {
    assert!(
        replay("map_file", checks::map_file::check) >= 1,
        "the seed map files load"
    );
}

#[test]
fn normalization_corpus() {
    assert!(replay("normalization", checks::normalization::check) >= 1);
}

#[test]
fn query_corpus() {
    assert!(replay("query", checks::query::check) >= 1);
}

#[test]
fn ros_timing_corpus() {
    assert!(replay("ros_timing", checks::ros_timing::check) >= 1);
}

#[test]
fn trajectory_json_corpus() {
    assert!(
        replay("trajectory_json", checks::trajectory_json::check) >= 1,
        "the seed trajectories read"
    );
}
