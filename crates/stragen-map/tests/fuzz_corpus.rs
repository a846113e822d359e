//! Replays the fuzzing corpus (`fuzz/corpus/<target>/`) through the same checks the fuzz
//! targets make, as an ordinary test: every input found interesting stays covered.

use std::path::{Path, PathBuf};
use stragen_groups::Layout;
use stragen_groups::table::read_csv_from;
use stragen_map::Map;

const LAYOUT: &str = r#"{"groups": [
  {"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]},
  {"name": "q", "subgroups": [{"name": "b", "columns": [{"name": "t", "unit": "rad"}]}]}]}"#;

fn corpus(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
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
    files
        .into_iter()
        .map(|p| {
            let b = std::fs::read(&p).unwrap();
            (p, b)
        })
        .collect()
}

#[test]
fn csv_table_corpus() {
    let layout = Layout::from_json(LAYOUT).unwrap();
    let mut accepted = 0;
    for (path, data) in corpus("csv_table") {
        match read_csv_from(&data[..], &path, &layout, 1) {
            Ok(table) => {
                accepted += 1;
                assert_eq!(table.values().len(), table.len() * layout.dim());
                assert!(table.values().iter().all(|v| v.is_finite()));
            }
            Err(e) => assert!(e.to_string().contains(&*path.to_string_lossy()), "{e}"),
        }
    }
    assert!(accepted >= 1);
}

#[test]
fn layout_json_corpus() {
    for (_, data) in corpus("layout_json") {
        let Ok(text) = std::str::from_utf8(&data) else {
            continue;
        };
        if let Ok(layout) = Layout::from_json(text) {
            let total: usize = layout.groups().iter().map(|g| g.dim()).sum();
            assert_eq!(total, layout.dim());
            assert_eq!(Layout::from_json(&layout.to_json()).unwrap(), layout);
        }
    }
}

#[test]
fn map_file_corpus() {
    let mut accepted = 0;
    for (path, data) in corpus("map_file") {
        if let Ok(map) = Map::from_bytes(&data, &path) {
            accepted += 1;
            let bytes = map.to_bytes();
            let again = Map::from_bytes(&bytes, Path::new("again")).unwrap();
            assert_eq!(again.to_bytes(), bytes);
        }
    }
    assert!(accepted >= 1, "the seed map files load");
}
