//! Replays the fuzzing corpus (`fuzz/corpus/<target>/`) through the very checks the fuzz
//! targets make (`fuzz/checks/`), as an ordinary test: every input found interesting
//! stays covered, and the seeds that should be accepted are.

use std::path::Path;

#[path = "../../../fuzz/checks/mod.rs"]
mod checks;

/// Runs `check` on every file of the target's corpus; returns how many were accepted.
fn replay(target: &str, check: fn(&[u8]) -> bool) -> usize {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus")
        .join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "empty corpus {}", dir.display());
    let mut accepted = 0;
    for path in files {
        let data = std::fs::read(&path).unwrap();
        let ok = std::panic::catch_unwind(|| check(&data))
            .unwrap_or_else(|_| panic!("{} breaks a guarantee", path.display()));
        accepted += usize::from(ok);
    }
    accepted
}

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
