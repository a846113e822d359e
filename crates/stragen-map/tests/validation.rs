//! Validation per column: each column's mean and largest error agree with the per-group
//! and overall figures (a one-column group's mean distance is its column's mean error),
//! and a constant column has none.

use stragen_groups::Layout;
use stragen_map::{MapParams, TrainingSet, train, validate};

fn layout() -> Layout {
    Layout::from_json(
        r#"{"groups": [
        {"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "c", "unit": "m"}]}]},
        {"name": "t", "subgroups": [{"name": "b", "columns": [{"name": "tau", "unit": "N·m"}]}]}]}"#,
    )
    .unwrap()
}

#[test]
fn column_figures_agree_with_the_group_and_overall_figures() {
    let rows: Vec<f64> = (0..500)
        .flat_map(|i| {
            let s = f64::from(i) / 499.0;
            [s, 3.0, (6.0 * s).sin()]
        })
        .collect();
    let data = TrainingSet::new(layout(), rows).unwrap();
    let params = MapParams::default()
        .with_p(0.05)
        .with_iterations(800)
        .check(data.layout())
        .unwrap();
    let map = train(&data, &params).unwrap();
    let v = validate(&map, &data, 800).unwrap();
    let names: Vec<&str> = v.columns.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["x", "c", "tau"]);
    assert_eq!(
        v.columns[1].mean_percent, 0.0,
        "a constant column has no error"
    );
    assert_eq!(v.columns[1].max_percent, 0.0);
    for c in &v.columns {
        assert!(
            c.mean_percent <= c.max_percent && c.mean_percent >= 0.0,
            "{c:?}"
        );
    }
    let largest = v
        .columns
        .iter()
        .max_by(|a, b| a.max_percent.total_cmp(&b.max_percent))
        .unwrap();
    assert_eq!(largest.max_percent, v.max_column_percent);
    assert_eq!(largest.name, v.max_column);
    assert_eq!(
        v.groups[0].max_column_percent,
        v.columns[0].max_percent.max(v.columns[1].max_percent)
    );
    assert_eq!(v.groups[1].max_column_percent, v.columns[2].max_percent);
    // One column's group: its mean distance is the mean |error| of that column.
    assert!((v.groups[1].mean_error * 100.0 - v.columns[2].mean_percent).abs() < 1e-12);
    assert!(v.columns[0].mean_percent > 0.0);
}

/// A data set held in three parts validates as a whole: the draws made once from the
/// η columns, each part's draws matched and summed where it lies, the sums merged —
/// the largest errors exactly [`validate`]'s, e and the means to a relative 10⁻¹².
#[test]
fn a_data_set_in_parts_validates_as_the_whole() {
    use stragen_map::{ValidationSums, validation_draws};
    let rows: Vec<f64> = (0..700)
        .flat_map(|i| {
            let s = f64::from(i) / 699.0;
            [s, (3.0 * s).cos(), (6.0 * s).sin()]
        })
        .collect();
    let data = TrainingSet::new(layout(), rows.clone()).unwrap();
    let params = MapParams::default()
        .with_p(0.05)
        .with_iterations(900)
        .check(data.layout())
        .unwrap();
    let map = train(&data, &params).unwrap();
    let whole = validate(&map, &data, 2500).unwrap();
    // η is group p (the first two columns) by default.
    let eta: Vec<f64> = (0..data.len())
        .flat_map(|i| data.row(i)[..2].to_vec())
        .collect();
    let draws = validation_draws(&map, &eta, 2500).unwrap();
    assert_eq!(draws.len(), 2500);
    let bounds = [0, 123, 480, 700];
    let mut sums = ValidationSums::new(map.layout());
    for part in bounds.windows(2) {
        let (lo, hi) = (part[0], part[1]);
        let set = TrainingSet::with_normalization(
            layout(),
            data.normalization().clone(),
            rows[lo * 3..hi * 3].to_vec(),
        )
        .unwrap();
        let local: Vec<usize> = draws
            .iter()
            .filter(|&&i| (lo..hi).contains(&i))
            .map(|&i| i - lo)
            .collect();
        let mut part_sums = ValidationSums::new(map.layout());
        part_sums.add_draws(&map, &set, &local).unwrap();
        sums.merge(&part_sums).unwrap();
    }
    let parts = sums.finish(map.layout()).unwrap();
    assert_eq!(parts.iterations, whole.iterations);
    assert_eq!(parts.max_column_percent, whole.max_column_percent);
    assert_eq!(parts.max_column, whole.max_column);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-300);
    assert!(
        close(parts.error, whole.error),
        "{} vs {}",
        parts.error,
        whole.error
    );
    for (a, b) in parts.columns.iter().zip(&whole.columns) {
        assert_eq!(a.max_percent, b.max_percent);
        assert!(close(a.mean_percent, b.mean_percent) || a.mean_percent == b.mean_percent);
    }
    for (a, b) in parts.groups.iter().zip(&whole.groups) {
        assert!(close(a.mean_error, b.mean_error));
    }
    // A row beyond a part is refused, naming it.
    let set = TrainingSet::with_normalization(
        layout(),
        data.normalization().clone(),
        rows[..30].to_vec(),
    )
    .unwrap();
    let err = ValidationSums::new(map.layout())
        .add_draws(&map, &set, &[3, 30])
        .unwrap_err();
    assert!(err.to_string().contains("row 30 is beyond"), "{err}");
}
