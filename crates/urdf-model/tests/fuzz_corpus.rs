//! Replays the URDF fuzz target's corpus (`fuzz/corpus/urdf_text/`) through the check the
//! target makes (`fuzz/checks/urdf_text.rs`), as an ordinary test.

use std::path::Path;

#[path = "../../../fuzz/checks/urdf_text.rs"]
mod urdf_text;

#[test]
fn urdf_text_corpus() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/urdf_text");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "empty corpus {}", dir.display());
    let mut accepted = 0;
    for path in &files {
        let data = std::fs::read(path).unwrap();
        let ok = std::panic::catch_unwind(|| urdf_text::check(&data))
            .unwrap_or_else(|_| panic!("{} breaks a guarantee", path.display()));
        accepted += usize::from(ok);
    }
    assert!(
        accepted >= 4,
        "the seed robots read ({accepted} of {})",
        files.len()
    );
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    let manifest = std::fs::read_to_string(fuzz.join("Cargo.toml")).unwrap();
    assert!(manifest.contains("name = \"urdf_text\""));
}
