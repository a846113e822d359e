//! Segments decided exactly (spec section 13) against the state test at dense samples:
//! a segment called known has no sample beyond the threshold, and the fraction of a
//! segment called unknown is the fraction of its samples that are — on maps where ζ = η
//! with one subgroup (the union of the nodes' balls), with two subgroups, and with ζ ≠ η
//! (the η-Voronoi cells' own test), each with and without the best-matching index.

use proptest::prelude::*;
use stragen_groups::Layout;
use stragen_map::{Map, MapParams, NodeId, TrainingSet, train};

const SAMPLES: usize = 4000;

fn layout(json: &str) -> Layout {
    Layout::from_json(json).unwrap()
}

fn plane() -> Layout {
    layout(
        r#"{"groups": [{"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]}]}"#,
    )
}

fn two_subgroups() -> Layout {
    layout(
        r#"{"groups": [{"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}, {"name": "b", "columns": [{"name": "z", "unit": "m"}]}]}]}"#,
    )
}

/// A two-link arm: angles (η) and its tip (ζ).
fn arm() -> Layout {
    layout(
        r#"{"groups": [{"name": "angles", "subgroups": [{"name": "q", "columns": [{"name": "u", "unit": "rad"}, {"name": "v", "unit": "rad"}]}]},
                       {"name": "tip", "subgroups": [{"name": "t", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]}]}"#,
    )
}

/// A map of `rows` seeded rows of each layout (a random walk, so the map has gaps).
fn map(kind: usize, rows: usize, p: f64, seed: u64) -> Map {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (mut u, mut v) = (0.5f64, 0.5f64);
    let mut data = Vec::new();
    for _ in 0..rows {
        u = (u + 0.05 * (rng.random::<f64>() - 0.5)).clamp(0.0, 1.0);
        v = (v + 0.05 * (rng.random::<f64>() - 0.5)).clamp(0.0, 1.0);
        match kind {
            0 => data.extend([u, v]),
            1 => data.extend([u, v, (3.0 * u).sin() * v]),
            _ => data.extend([u, v, u.cos() + (u + v).cos(), u.sin() + (u + v).sin()]),
        }
    }
    let (layout, params) = match kind {
        0 => (plane(), MapParams::default()),
        1 => (two_subgroups(), MapParams::default()),
        _ => {
            let l = arm();
            let (angles, tip) = (l.group_id("angles").unwrap(), l.group_id("tip").unwrap());
            (l, MapParams::default().with_zeta(tip).with_eta(angles))
        }
    };
    let data = TrainingSet::new(layout, data).unwrap();
    let params = params
        .with_p(p)
        .with_seed(seed)
        .check(data.layout())
        .unwrap();
    train(&data, &params).unwrap()
}

/// Maps made once: each kind with the index (many nodes) and with the scan (few).
fn maps() -> &'static [Map] {
    static MAPS: std::sync::OnceLock<Vec<Map>> = std::sync::OnceLock::new();
    MAPS.get_or_init(|| {
        (0..3)
            .flat_map(|kind| {
                [
                    map(kind, 6000, 0.01, kind as u64),
                    map(kind, 800, 0.04, 7 + kind as u64),
                ]
            })
            .collect()
    })
}

/// The fraction of `SAMPLES` + 1 evenly spaced points of `a`–`b` that the state test
/// calls unknown.
fn sampled_unknown(map: &Map, a: &[f64], b: &[f64]) -> f64 {
    let known = map.known();
    let mut x = vec![0.0; a.len()];
    let unknown = (0..=SAMPLES)
        .filter(|&i| {
            stragen_map::Known::sample_into(a, b, i, SAMPLES, &mut x);
            !known.normalized(&x)
        })
        .count();
    unknown as f64 / (SAMPLES + 1) as f64
}

proptest! {
    #[test]
    fn the_exact_test_agrees_with_dense_samples(
        which in 0usize..6,
        from in 0.0f64..1.0,
        hop in 1usize..12,
        offset in proptest::collection::vec(-0.15f64..0.15, 4),
    ) {
        let map = &maps()[which];
        let n = map.node_count();
        let i = ((from * n as f64) as usize).min(n - 1);
        let a = map.weight(NodeId(i as u32)).to_vec();
        // To a near node (a roadmap's edge) or to a point near this one.
        let b: Vec<f64> = if hop % 2 == 0 {
            let eta = map.eta_columns();
            let near = map.k_nearest(&a[eta], hop + 1);
            map.weight(near[near.len() - 1].0).to_vec()
        } else {
            a.iter().zip(&offset).map(|(x, d)| x + d * hop as f64 / 6.0).collect()
        };
        let mut known = map.known();
        let cover = known.cover_normalized(&a, &b, false);
        let sampled = sampled_unknown(map, &a, &b);
        if cover.is_known() {
            prop_assert_eq!(sampled, 0.0, "called known, {} of its samples are not", sampled);
            prop_assert!(cover.worst <= 1.0, "{:?}", cover);
        } else {
            prop_assert!(cover.worst >= 1.0 - 1e-8, "{:?}", cover);
        }
        // Each cell's known part is one interval: at most 2 boundaries per cell.
        let slack = (2 * cover.cells + 2) as f64 / SAMPLES as f64 + 1e-4;
        prop_assert!((sampled - cover.unknown).abs() <= slack,
            "unknown {} exact, {} sampled, cells {}", cover.unknown, sampled, cover.cells);
        prop_assert_eq!(known.segment_normalized(&a, &b), cover.is_known());
        // Reversed, the same segment.
        let back = known.cover_normalized(&b, &a, false);
        prop_assert_eq!(back.is_known(), cover.is_known());
        prop_assert!((back.unknown - cover.unknown).abs() <= 1e-9 + slack);
    }
}

#[test]
fn a_gap_between_samples_is_found() {
    // Two nodes' balls that do not touch: every sample at half a threshold apart may be
    // inside one, the point between them is not.
    let map = &maps()[1];
    let mut known = map.known();
    let mut found = 0;
    for n in map.node_ids().take(400) {
        let a = map.weight(n).to_vec();
        let eta = map.eta_columns();
        for (m, _) in map.k_nearest(&a[eta.clone()], 6).into_iter().skip(1) {
            let b = map.weight(m).to_vec();
            if known.segment_sampled(&a, &b) && !known.segment_normalized(&a, &b) {
                found += 1;
                assert!(sampled_unknown(map, &a, &b) > 0.0);
            }
            // Exact never calls known what sampling calls unknown.
            if known.segment_normalized(&a, &b) {
                assert!(known.segment_sampled(&a, &b));
            }
        }
    }
    assert!(
        found > 0,
        "the maps have segments known at samples and not everywhere"
    );
}

#[test]
fn a_widened_test_says_why_as_it_decides() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    for map in maps() {
        for tolerance in [1.0, 0.5, 2.0] {
            let known = map.known().with_tolerance(tolerance);
            let mut unknown = 0;
            for _ in 0..400 {
                let x: Vec<f64> = (0..map.layout().dim())
                    .map(|_| rng.random::<f64>())
                    .collect();
                let check = known.check_normalized(&x);
                assert_eq!(check.known, known.normalized(&x));
                if tolerance != 1.0 {
                    // The deciding subgroup's distance against its widened threshold.
                    assert_eq!(check.known, check.distance <= check.threshold);
                }
                unknown += usize::from(!check.known);
            }
            assert!(unknown > 0);
        }
    }
}

/// Nodes on a square grid: segments along grid lines, diagonals and the lines between
/// pass exactly through points where two or four Voronoi cells meet (best matches tied).
#[test]
fn on_a_grid_ties_at_every_cell_boundary_are_decided_as_the_samples_are() {
    use stragen_groups::Normalization;
    let layout = plane();
    let norm = Normalization::from_bounds(vec![0.0, 0.0], vec![1.0, 1.0]).unwrap();
    let mut weights = Vec::new();
    for i in 0..11 {
        for j in 0..11 {
            weights.extend([f64::from(i) / 10.0, f64::from(j) / 10.0]);
        }
    }
    let edges: Vec<(u32, u32)> = (0..120).map(|i| (i, i + 1)).collect();
    // Thresholds P·√2: 0.0849 covers the square (a cell's centre is 0.0707 from its four
    // nodes), 0.0566 leaves holes at the cells' centres and 0.0424 gaps on the grid lines.
    for (p, lines_known, diagonals_known) in [
        (0.06, true, true),
        (0.04, true, false),
        (0.03, false, false),
    ] {
        let params = MapParams::default().with_p(p).check(&layout).unwrap();
        let map = Map::from_parts(
            layout.clone(),
            norm.clone(),
            params,
            weights.clone(),
            &edges,
        )
        .unwrap();
        let mut known = map.known();
        for (a, b, expected) in [
            ([0.0, 0.3], [1.0, 0.3], lines_known),
            ([0.3, 0.0], [0.3, 1.0], lines_known),
            ([0.0, 0.0], [1.0, 1.0], diagonals_known),
            ([0.05, 0.05], [0.95, 0.05], diagonals_known),
            ([0.05, 0.0], [0.05, 1.0], diagonals_known),
        ] {
            let cover = known.cover_normalized(&a, &b, false);
            let sampled = sampled_unknown(&map, &a, &b);
            assert_eq!(
                cover.is_known(),
                expected,
                "P {p}: {a:?} → {b:?}: {cover:?}"
            );
            assert_eq!(
                sampled == 0.0,
                expected,
                "P {p}: {a:?} → {b:?}: sampled {sampled}"
            );
            let slack = (2 * cover.cells + 2) as f64 / SAMPLES as f64 + 1e-4;
            assert!(
                (sampled - cover.unknown).abs() <= slack,
                "P {p}: {a:?} → {b:?}: {sampled} against {cover:?}"
            );
        }
    }
}
