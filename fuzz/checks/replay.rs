//! Replaying a fuzz target's corpus as an ordinary test: included (by `#[path]`) by the
//! replay tests of `stragen-plan` and `urdf-model`, not by the fuzz targets.

use std::path::Path;

/// Runs `check` on every file of `fuzz/corpus/<target>/` (the including crate being
/// `crates/<name>`); returns how many were accepted. A check that panics fails the test
/// naming the file.
pub(crate) fn replay(target: &str, check: fn(&[u8]) -> bool) -> usize {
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
