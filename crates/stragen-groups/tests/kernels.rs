//! Normalization, distances, activities and atomic writes.

use proptest::prelude::*;
use std::io::Write;
use stragen_groups::{
    GroupId, GroupSet, Layout, Normalization, NormalizationError, distance, fsio, squared_distance,
};

fn kanguera_like() -> Layout {
    // 3 groups: 5×3 positions, 5×4 angles, 5×4 torques.
    let mut groups = Vec::new();
    for (g, (dim, unit)) in [
        ("positions", (3, "m")),
        ("angles", (4, "rad")),
        ("torques", (4, "N·m")),
    ] {
        let subgroups: Vec<String> = ["A", "B", "C", "D", "E"]
            .iter()
            .map(|d| {
                let cols: Vec<String> = (0..dim)
                    .map(|k| format!(r#"{{"name": "{d}.{g}{k}", "unit": "{unit}"}}"#))
                    .collect();
                format!(r#"{{"name": "{d}", "columns": [{}]}}"#, cols.join(","))
            })
            .collect();
        groups.push(format!(
            r#"{{"name": "{g}", "subgroups": [{}]}}"#,
            subgroups.join(",")
        ));
    }
    Layout::from_json(&format!(r#"{{"groups": [{}]}}"#, groups.join(","))).unwrap()
}

#[test]
fn normalization_maps_to_unit_interval_and_back() {
    let rows = [1.0, -2.0, 7.0, 3.0, 0.0, 7.0, 2.0, 2.0, 7.0];
    let n = Normalization::fit(&rows, 3).unwrap();
    let mut out = [0.0; 3];
    n.normalize_row(&rows[0..3], &mut out);
    assert_eq!(out, [0.0, 0.0, 0.5]);
    n.normalize_row(&rows[3..6], &mut out);
    assert_eq!(out, [1.0, 0.5, 0.5]);
    let mut back = [0.0; 3];
    n.denormalize_row(&out, &mut back);
    assert_eq!(back, [3.0, 0.0, 7.0]);
    assert_eq!(n.constant_columns(), vec![2]);
}

#[test]
fn normalization_rejects_bad_data() {
    assert!(matches!(
        Normalization::fit(&[], 3),
        Err(NormalizationError::Empty { .. })
    ));
    assert!(matches!(
        Normalization::fit(&[1.0, 2.0], 3),
        Err(NormalizationError::Ragged { len: 2, dim: 3 })
    ));
    assert!(matches!(
        Normalization::fit(&[1.0, 2.0, f64::NAN, 4.0], 2),
        Err(NormalizationError::NotFinite {
            row: 1,
            column: 0,
            ..
        })
    ));
}

#[test]
fn grouped_distances_stay_inside_their_group() {
    let layout = kanguera_like();
    let a = vec![0.0; 55];
    let mut b = vec![0.0; 55];
    b[1] = 3.0; // positions, A
    b[20] = 4.0; // angles
    let pos = GroupId(0);
    let ang = GroupId(1);
    assert_eq!(layout.group_distance(pos, &a, &b), 3.0);
    assert_eq!(layout.group_distance(ang, &a, &b), 4.0);
    assert_eq!(layout.group_distance(GroupId(2), &a, &b), 0.0);
    assert_eq!(layout.subgroup_distance(pos, 0, &a, &b), 3.0);
    assert_eq!(layout.subgroup_distance(pos, 1, &a, &b), 0.0);
    let set = GroupSet::new(&layout, [ang, pos, pos]).unwrap();
    assert_eq!(set.ids(), &[pos, ang]);
    assert_eq!(set.distance(&a, &b), 5.0);
    assert!(matches!(
        GroupSet::new(&layout, [GroupId(9)]),
        Err(stragen_groups::GroupError::UnknownGroup { .. })
    ));
    assert_eq!(
        GroupSet::new(&layout, []),
        Err(stragen_groups::GroupError::NoGroups)
    );
}

proptest! {
    #[test]
    fn kernel_equals_naive_sum(v in proptest::collection::vec((-1e3f64..1e3, -1e3f64..1e3), 0..40)) {
        let (a, b): (Vec<f64>, Vec<f64>) = v.into_iter().unzip();
        let naive: f64 = a.iter().zip(&b).map(|(x, y)| (x - y) * (x - y)).sum();
        prop_assert!((squared_distance(&a, &b) - naive).abs() <= 1e-9 * naive.max(1.0));
        prop_assert!((distance(&a, &b) - naive.sqrt()).abs() <= 1e-9 * naive.sqrt().max(1.0));
    }
}

#[test]
fn failed_write_keeps_the_previous_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("data.csv");
    fsio::write_atomic(&path, |w| w.write_all(b"old,content\n")).unwrap();
    let big = vec![b'x'; 1 << 20];
    let err = fsio::write_atomic(&path, |w| {
        w.write_all(&big[..big.len() / 2])?;
        Err(std::io::Error::other(
            "injected failure after half the bytes",
        ))
    })
    .unwrap_err();
    assert!(err.to_string().contains("data.csv"), "{err}");
    assert_eq!(std::fs::read(&path).unwrap(), b"old,content\n");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        assert_eq!(
            mode, 0o644,
            "new files are readable by all, not private temporaries"
        );
    }
    // No temporary file is left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    // Writing into a missing folder fails and creates nothing.
    let missing = dir.path().join("no/such/dir/out.csv");
    assert!(fsio::write_atomic(&missing, |w| w.write_all(b"x")).is_err());
    assert!(!missing.exists());
}

#[test]
fn a_range_that_overflows_is_an_error_naming_the_column() {
    let err = Normalization::fit(&[0.0, -1e308, 1.0, 1e308], 2).unwrap_err();
    assert!(
        matches!(err, NormalizationError::RangeOverflow { column: 1, .. }),
        "{err}"
    );
    assert!(Normalization::from_bounds(vec![-1e308], vec![1e308]).is_err());
}
