//! Determinism and map files: round trip and every corruption case.

use std::path::Path;
use stragen_groups::Layout;
use stragen_map::{
    Map, MapError, MapFileError, MapParams, PruneOptions, TrainingSet, prune, train,
};

fn data() -> TrainingSet {
    let layout = Layout::from_json(
        r#"{"groups": [
          {"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]},
          {"name": "q", "subgroups": [{"name": "b", "columns": [{"name": "t", "unit": "rad"}]}]}]}"#,
    )
    .unwrap();
    let rows = (0..400)
        .flat_map(|i| {
            let s = f64::from(i) / 399.0;
            [s.cos(), (3.0 * s).sin(), s * s]
        })
        .collect();
    TrainingSet::new(layout, rows).unwrap()
}

fn trained(seed: u64) -> Map {
    let data = data();
    let params = MapParams::default()
        .with_p(0.02)
        .with_seed(seed)
        .check(data.layout())
        .unwrap();
    let mut map = train(&data, &params).unwrap();
    let options = PruneOptions::default();
    prune(&mut map, &data, options).unwrap();
    map
}

#[test]
fn same_seed_same_bytes_other_seed_other_map() {
    let a = trained(3).to_bytes();
    assert_eq!(a, trained(3).to_bytes());
    assert_ne!(a, trained(4).to_bytes());
}

fn assert_same(a: &Map, b: &Map) {
    assert_eq!(a.layout(), b.layout());
    assert_eq!(a.normalization(), b.normalization());
    assert_eq!(a.params(), b.params());
    assert_eq!(a.node_count(), b.node_count());
    for n in a.node_ids() {
        assert_eq!(a.weight(n), b.weight(n));
        assert_eq!(a.firings(n), b.firings(n));
    }
    assert_eq!(a.edges().collect::<Vec<_>>(), b.edges().collect::<Vec<_>>());
    assert_eq!(a.stats(), b.stats());
    assert_eq!(a.prune_report(), b.prune_report());
    assert_eq!(a.to_bytes(), b.to_bytes());
}

#[test]
fn round_trip_through_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.stragen");
    let map = trained(1);
    map.save(&path).unwrap();
    let back = Map::load(&path).unwrap();
    assert_same(&map, &back);
}

fn load_bytes(bytes: &[u8]) -> MapFileError {
    match Map::from_bytes(bytes, Path::new("bad.stragen")) {
        Ok(_) => panic!("a damaged file loaded"),
        Err(e) => e,
    }
}

#[test]
fn truncated_file() {
    let bytes = trained(1).to_bytes();
    for cut in [10, 30, bytes.len() / 2, bytes.len() - 1] {
        let err = load_bytes(&bytes[..cut]);
        assert!(
            matches!(err, MapFileError::Truncated { .. }),
            "cut at {cut}: {err}"
        );
        assert!(err.to_string().contains("bad.stragen"));
    }
}

#[test]
fn flipped_bit_in_the_payload() {
    let bytes = trained(1).to_bytes();
    for at in [24, 100, bytes.len() / 2, bytes.len() - 1] {
        let mut b = bytes.clone();
        b[at] ^= 0x10;
        assert!(
            matches!(load_bytes(&b), MapFileError::Corrupted { .. }),
            "bit at {at}"
        );
    }
}

#[test]
fn foreign_file() {
    assert!(matches!(
        load_bytes(b"PK\x03\x04 a zip file"),
        MapFileError::NotAMapFile { .. }
    ));
    assert!(matches!(load_bytes(b""), MapFileError::NotAMapFile { .. }));
    assert!(matches!(
        load_bytes(b"A.x,A.y\n1,2\n"),
        MapFileError::NotAMapFile { .. }
    ));
}

#[test]
fn newer_version() {
    let mut bytes = trained(1).to_bytes();
    bytes[8..12].copy_from_slice(&(stragen_map::FORMAT_VERSION + 1).to_le_bytes());
    let err = load_bytes(&bytes);
    assert!(
        matches!(
            err,
            MapFileError::NewerVersion {
                found: 3,
                supported: 2,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn header_claiming_a_huge_payload_is_refused_without_allocating() {
    let mut bytes = trained(1).to_bytes();
    bytes[12..20].copy_from_slice(&(1u64 << 40).to_le_bytes());
    assert!(matches!(load_bytes(&bytes), MapFileError::TooLarge { .. }));
}

#[test]
fn missing_file_names_the_path() {
    let err = Map::load(Path::new("/no/such/map.stragen")).unwrap_err();
    assert!(matches!(err, MapError::File(MapFileError::Io { .. })));
    assert!(err.to_string().contains("/no/such/map.stragen"));
}

#[test]
fn failed_save_keeps_the_old_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.stragen");
    let old = trained(1);
    old.save(&path).unwrap();
    // Saving into a read-only folder fails; the old map is still there and loads.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let ro = dir.path().join("ro");
        std::fs::create_dir(&ro).unwrap();
        let target = ro.join("m.stragen");
        old.save(&target).unwrap();
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
        let result = trained(2).save(&target);
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o755)).unwrap();
        if result.is_err() {
            assert_same(&Map::load(&target).unwrap(), &old);
        } // root may write anyway; then the new map replaced it whole.
    }
    assert_same(&Map::load(&path).unwrap(), &old);
}
