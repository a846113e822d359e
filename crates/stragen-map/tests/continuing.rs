//! Continuing a map's training on new data (`continue_training`) and online learning
//! (`Map::learn`): what equals what, as documented on `continue_training_with_control`.

use proptest::prelude::*;
use stragen_groups::Layout;
use stragen_map::{
    Map, MapError, MapParams, TrainingSet, continue_training, continue_training_with_control, train,
};

fn layout() -> Layout {
    Layout::from_json(
        r#"{"groups": [{"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]}]}"#,
    )
    .unwrap()
}

/// Rows along a curve `t ↦ (t, sin(k·t))`, `n` of them, from `t0`.
fn curve(n: usize, t0: f64, k: f64) -> Vec<f64> {
    (0..n)
        .flat_map(|i| {
            let t = t0 + i as f64 / n as f64;
            [t, (k * t).sin()]
        })
        .collect()
}

/// `rows` read with `map`'s normalization, as `train --map` reads new data.
fn for_map(map: &Map, rows: Vec<f64>) -> TrainingSet {
    TrainingSet::with_normalization(map.layout().clone(), map.normalization().clone(), rows)
        .unwrap()
}

fn trained(n: usize, seed: u64) -> Map {
    let data = TrainingSet::new(layout(), curve(n, 0.0, 3.0)).unwrap();
    let params = MapParams::default()
        .with_p(0.05)
        .with_seed(seed)
        .check(data.layout())
        .unwrap();
    train(&data, &params).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Continuing is a function of the map's state (its generator included) and the new
    /// data: the same through a save and a load, and never losing a node.
    #[test]
    fn continuing_through_a_file_is_continuing(
        n in 20usize..120,
        m in 10usize..120,
        seed in 0u64..1000,
        k in 1.0f64..6.0,
        iterations in proptest::option::of(1u64..500),
    ) {
        let map = trained(n, seed);
        let reloaded = Map::from_bytes(&map.to_bytes(), "m.stragen".as_ref()).unwrap();
        let more = for_map(&map, curve(m, 0.5, k));
        let a = continue_training(&map, &more, iterations).unwrap();
        let b = continue_training(&reloaded, &more, iterations).unwrap();
        prop_assert_eq!(a.to_bytes(), b.to_bytes());
        prop_assert!(a.node_count() >= map.node_count());
        prop_assert_eq!(a.stats().iterations, iterations.unwrap_or(3 * m as u64));
        // Two continuations in a row are the second run on the first one's map.
        let c = continue_training(&a, &more, Some(7)).unwrap();
        let d = continue_training(&b, &more, Some(7)).unwrap();
        prop_assert_eq!(c.to_bytes(), d.to_bytes());
    }

    /// Online learning has no state but the map: rows A then rows B, or A followed by B in
    /// one sequence, give the same map bit for bit.
    #[test]
    fn learning_a_then_b_is_learning_a_followed_by_b(
        n in 20usize..80,
        seed in 0u64..1000,
        a in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0), 1..40),
        b in proptest::collection::vec((0.0f64..1.0, 0.0f64..1.0), 1..40),
    ) {
        let map = trained(n, seed);
        let mut first = map.clone();
        for &(x, y) in &a {
            first.learn(&[x, y]).unwrap();
        }
        for &(x, y) in &b {
            first.learn(&[x, y]).unwrap();
        }
        let mut both = map;
        for &(x, y) in a.iter().chain(&b) {
            both.learn(&[x, y]).unwrap();
        }
        prop_assert_eq!(first.to_bytes(), both.to_bytes());
    }
}

#[test]
fn continuing_needs_the_maps_layout_and_normalization() {
    let map = trained(60, 1);
    // Normalized by its own range, not the map's.
    let own = TrainingSet::new(layout(), curve(40, 2.0, 1.0)).unwrap();
    assert!(matches!(
        continue_training(&map, &own, None),
        Err(MapError::LayoutMismatch)
    ));
    let more = for_map(&map, curve(40, 0.0, 3.0));
    assert!(matches!(
        continue_training(&map, &more, Some(0)),
        Err(MapError::Params(_))
    ));
    // An interruption is an error, the map given untouched.
    let before = map.to_bytes();
    let stopped = continue_training_with_control(&map, &more, Some(5000), |_| {
        std::ops::ControlFlow::Break(())
    });
    assert!(matches!(stopped, Err(MapError::Interrupted { .. })));
    assert_eq!(map.to_bytes(), before);
}

#[test]
fn more_data_of_the_same_motion_refines_the_map() {
    // The same curve sampled again, finer: the map's validation error does not grow.
    let map = trained(100, 3);
    let more = for_map(&map, curve(400, 0.0, 3.0));
    let continued = continue_training(&map, &more, None).unwrap();
    let e0 = stragen_map::validate(&map, &more, 2000).unwrap().error;
    let e1 = stragen_map::validate(&continued, &more, 2000)
        .unwrap()
        .error;
    assert!(e1 <= e0 * 1.05, "e {e0} → {e1}");
}
