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
