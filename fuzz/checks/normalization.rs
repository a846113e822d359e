//! Normalization and training never panic on any finite data: the bytes are read as
//! f64 rows (any bit pattern, subnormal and huge values included) and as a noise level;
//! fitting is a typed error (a range that overflows names its column) or gives values in
//! [0, 1] that round-trip within the column's resolution; training, validation and
//! pruning on accepted data give typed errors or finite results.
//!
//! Shared by the fuzz target `fuzz/fuzz_targets/normalization.rs` and the corpus replay
//! `crates/stragen-plan/tests/fuzz_corpus.rs`, through `fuzz/checks/mod.rs`.

use stragen_groups::{Layout, Normalization};
use stragen_map::{MAX_NOISE, MapParams, PruneOptions, TrainingSet, prune, train, validate};

const DIM: usize = 3;

pub(crate) fn check(data: &[u8]) -> bool {
    let Some((&control, rest)) = data.split_first() else {
        return false;
    };
    let mut values: Vec<f64> = rest
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .take(64 * DIM)
        .collect();
    values.truncate(values.len() / DIM * DIM);
    match Normalization::fit(&values, DIM) {
        Ok(n) => {
            for (i, &v) in values.iter().enumerate() {
                let j = i % DIM;
                let u = n.normalize(j, v);
                assert!((0.0..=1.0).contains(&u), "column {j}: {v} → {u}");
                let back = n.denormalize(j, u);
                let tolerance = 4.0 * f64::EPSILON * (n.range(j) + v.abs());
                assert!((back - v).abs() <= tolerance, "{v} → {u} → {back}");
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
    let layout = Layout::from_json(super::LAYOUT).expect("valid layout");
    let Ok(set) = TrainingSet::new(layout.clone(), values) else {
        return false;
    };
    // The noise level: 0 to twice the largest accepted, so both sides are covered.
    let noise = f64::from(control) / 127.0 * MAX_NOISE;
    let params = MapParams::default()
        .with_p(0.05)
        .with_noise(noise)
        .with_iterations(200 + u64::from(control));
    let Ok(params) = params.check(&layout) else {
        assert!(noise > MAX_NOISE);
        return false;
    };
    let Ok(mut map) = train(&set, &params) else {
        return false;
    };
    assert!(map.node_count() >= 2);
    assert!(
        map.node_ids()
            .all(|n| map.weight(n).iter().all(|w| w.is_finite()))
    );
    if let Ok(v) = validate(&map, &set, 100) {
        assert!(v.error.is_finite());
    }
    if prune(&mut map, &set, PruneOptions::default()).is_ok() {
        assert!(
            map.edges()
                .all(|(a, b)| a.index() < map.node_count() && b.index() < map.node_count())
        );
    }
    true
}
