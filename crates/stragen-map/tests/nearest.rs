//! `Map::k_nearest` against every node sorted by (squared distance, id): the same nodes
//! in the same order, ties included, on maps that use the best-matching index (from 512
//! nodes, in two dimensions) and on maps that use the scan.

use proptest::prelude::*;
use stragen_groups::{Layout, squared_distance};
use stragen_map::{Map, MapParams, NodeId, TrainingSet, train};

fn layout() -> Layout {
    Layout::from_json(
        r#"{"groups": [{"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]}]}"#,
    )
    .unwrap()
}

/// A map of `rows` seeded points in the unit square, trained with threshold `p`.
fn map(rows: usize, p: f64, seed: u64) -> Map {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let data: Vec<f64> = (0..2 * rows).map(|_| rng.random::<f64>()).collect();
    let data = TrainingSet::new(layout(), data).unwrap();
    let params = MapParams::default()
        .with_p(p)
        .with_seed(seed)
        .check(data.layout())
        .unwrap();
    train(&data, &params).unwrap()
}

/// Every node sorted by (squared distance, id), the first `k`.
fn by_scan(map: &Map, x: &[f64], k: usize) -> Vec<(NodeId, f64)> {
    let eta = map.eta_columns();
    let mut all: Vec<(NodeId, f64)> = map
        .node_ids()
        .map(|n| (n, squared_distance(&map.weight(n)[eta.clone()], x)))
        .collect();
    all.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    all.truncate(k);
    all
}

/// Maps made once: three that use the index, three the scan.
fn maps() -> &'static [Map] {
    static MAPS: std::sync::OnceLock<Vec<Map>> = std::sync::OnceLock::new();
    MAPS.get_or_init(|| {
        (0..3)
            .flat_map(|seed| [map(4000, 0.004, seed), map(300, 0.02, seed)])
            .collect()
    })
}

proptest! {
    #[test]
    fn k_nearest_is_the_sorted_scan(which in 0usize..6, k in 1usize..300, qx in -0.2f64..1.2, qy in -0.2f64..1.2) {
        let map = &maps()[which];
        let x = [qx, qy];
        prop_assert_eq!(map.k_nearest(&x, k), by_scan(map, &x, k));
        // A node's own place: itself first (distance 0), unless a lower id shares it.
        let own = map.weight(NodeId(0))[map.eta_columns()].to_vec();
        prop_assert_eq!(map.k_nearest(&own, k), by_scan(map, &own, k));
    }
}

#[test]
fn the_large_maps_use_the_index_and_ties_go_to_the_lower_id() {
    let map = map(4000, 0.004, 7);
    assert!(map.node_count() >= 512, "{} nodes", map.node_count());
    // Every node's own place, with k from 1 to 40: the scan's answer.
    for n in map.node_ids().step_by(97) {
        let x = map.weight(n)[map.eta_columns()].to_vec();
        for k in [1, 2, 9, 40] {
            assert_eq!(
                map.k_nearest(&x, k),
                by_scan(&map, &x, k),
                "node {n:?}, k {k}"
            );
        }
    }
    // Halfway between two nodes: two at the same distance, the lower id first.
    let (a, b) = (NodeId(3), NodeId(10));
    let mid: Vec<f64> = map.weight(a)[map.eta_columns()]
        .iter()
        .zip(&map.weight(b)[map.eta_columns()])
        .map(|(u, v)| 0.5 * (u + v))
        .collect();
    assert_eq!(map.k_nearest(&mid, 5), by_scan(&map, &mid, 5));
    // More than there are nodes: every node.
    assert_eq!(map.k_nearest(&mid, 1_000_000).len(), map.node_count());
}
