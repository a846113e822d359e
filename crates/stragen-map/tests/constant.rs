//! Spec section 1: constant and near-constant columns are held at exactly 0.5 in every
//! node — no training noise — so they never add to a distance; near-constant is a range
//! below 1e-9 of the largest range in the column's group.

use stragen_groups::Layout;
use stragen_map::{Map, MapParams, PruneOptions, TrainingSet, prune, train};

fn layout() -> Layout {
    Layout::from_json(
        r#"{"groups": [
        {"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "c", "unit": "m"}]}]},
        {"name": "t", "subgroups": [{"name": "b", "columns": [{"name": "tau1", "unit": "N·m"}, {"name": "tau2", "unit": "N·m"}]}]}]}"#,
    )
    .unwrap()
}

#[test]
fn constant_and_near_constant_columns_stay_at_one_half_in_every_node() {
    // x sweeps 0..1; c is constant; tau1 sweeps ±2 N·m; tau2 is zero up to round-off
    // (1e-17: below 1e-9 of tau1's range), as a gravity torque of a horizontal joint is.
    let rows: Vec<f64> = (0..400)
        .flat_map(|i| {
            let s = f64::from(i) / 399.0;
            [s, 3.0, 4.0 * s - 2.0, 1e-17 * (f64::from(i) * 0.7).sin()]
        })
        .collect();
    let data = TrainingSet::new(layout(), rows).unwrap();
    assert_eq!(data.normalization().constant_columns(), vec![1, 3]);
    let params = MapParams::default()
        .with_p(0.02)
        .with_noise(0.01)
        .check(data.layout())
        .unwrap();
    let mut map: Map = train(&data, &params).unwrap();
    prune(&mut map, &data, PruneOptions::default()).unwrap();
    assert!(map.node_count() > 10);
    for n in map.node_ids() {
        let w = map.weight(n);
        assert_eq!((w[1], w[3]), (0.5, 0.5), "node {n}: {w:?}");
    }
    // A map file keeps the rule: the flags follow from its bounds and layout.
    let again = Map::from_bytes(&map.to_bytes(), std::path::Path::new("m")).unwrap();
    assert_eq!(again.normalization().constant_columns(), vec![1, 3]);
}
