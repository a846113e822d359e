//! `prune_used` against the literal edge step (one connectivity search per edge), and
//! its typed errors.

#[path = "common/naive_prune.rs"]
mod naive_prune;

use naive_prune::naive_kept_edges;
use proptest::prelude::*;
use std::collections::HashSet;
use stragen_groups::{Layout, Normalization};
use stragen_map::{Map, MapError, MapParams, NodeId, prune_used};

fn map(weights: Vec<f64>, edges: &[(u32, u32)]) -> Map {
    let layout = Layout::from_json(
        r#"{"groups": [{"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": ""}, {"name": "y", "unit": ""}]}]}]}"#,
    )
    .unwrap();
    let norm = Normalization::from_bounds(vec![0.0; 2], vec![1.0; 2]).unwrap();
    let params = MapParams::default().check(&layout).unwrap();
    Map::from_parts(layout, norm, params, weights, edges).unwrap()
}

fn arb_map() -> impl Strategy<Value = (Vec<f64>, Vec<(u32, u32)>, Vec<bool>)> {
    (2usize..40).prop_flat_map(|n| {
        (
            // Coarse coordinates: equal lengths, so the tie rule matters.
            proptest::collection::vec((0u8..5).prop_map(|v| f64::from(v) / 4.0), 2 * n),
            proptest::collection::vec((0..n as u32, 0..n as u32), 0..4 * n),
            proptest::collection::vec(any::<bool>(), 4 * n),
        )
            .prop_map(|(w, e, used)| {
                let mut edges: Vec<(u32, u32)> = e
                    .into_iter()
                    .filter(|(a, b)| a != b)
                    .map(|(a, b)| (a.min(b), a.max(b)))
                    .collect();
                edges.sort_unstable();
                edges.dedup();
                (w, edges, used)
            })
    })
}

proptest! {
    #[test]
    fn edge_step_equals_one_search_per_edge((weights, edges, flags) in arb_map()) {
        let mut m = map(weights, &edges);
        let used: Vec<(NodeId, NodeId)> = edges
            .iter()
            .zip(&flags)
            .filter(|(_, f)| **f)
            .map(|(&(a, b), _)| (NodeId(b), NodeId(a)))
            .collect();
        let set: HashSet<(u32, u32)> = used.iter().map(|(a, b)| (a.0.min(b.0), a.0.max(b.0))).collect();
        let expected = naive_kept_edges(&m, &set);
        let every = vec![true; m.node_count()];
        let report = match prune_used(&mut m, &every, &used, false) {
            Ok(report) => report,
            // Every node used: fewer than two survive only when no edge does.
            Err(MapError::TooFewNodes { .. }) => {
                prop_assert!(expected.is_empty());
                return Ok(());
            }
            Err(e) => panic!("{e}"),
        };
        prop_assert_eq!(report.after_edges.edges, expected.len());
        prop_assert_eq!(report.options.iterations, 0);
        let mut got: Vec<(u32, u32)> = m
            .edges()
            .map(|(a, b)| {
                let (a, b) = (report.old_ids[a.index()].0, report.old_ids[b.index()].0);
                (a.min(b), a.max(b))
            })
            .collect();
        got.sort_unstable();
        prop_assert_eq!(got, expected);
    }
}

#[test]
fn pruning_that_would_leave_fewer_than_two_nodes_is_refused_and_changes_nothing() {
    let mut m = map(vec![0.0, 0.0, 1.0, 0.0, 2.0, 0.0], &[(0, 1), (1, 2)]);
    let bytes = m.to_bytes();
    let err = prune_used(&mut m, &[false, true, false], &[], false).unwrap_err();
    assert!(
        matches!(
            err,
            MapError::TooFewNodes {
                nodes: 0,
                needed: 2
            }
        ),
        "{err}"
    );
    assert_eq!(m.to_bytes(), bytes, "the map is as it was");
    // No used edge, but every node used: the connected nodes stay, allowed.
    let report = prune_used(&mut m, &[true, true, true], &[], false).unwrap();
    assert_eq!(report.after_isolated.nodes, 3);
}

#[test]
fn bad_usage_is_a_typed_error() {
    let mut m = map(vec![0.0, 0.0, 1.0, 0.0, 2.0, 0.0], &[(0, 1), (1, 2)]);
    assert!(matches!(
        prune_used(&mut m, &[true, true], &[], false),
        Err(MapError::DimensionMismatch {
            expected: 3,
            got: 2,
            ..
        })
    ));
    assert!(matches!(
        prune_used(&mut m, &[true; 3], &[(NodeId(0), NodeId(2))], false),
        Err(MapError::UnknownEdge {
            a: NodeId(0),
            b: NodeId(2)
        })
    ));
    assert!(matches!(
        prune_used(&mut m, &[true; 3], &[(NodeId(0), NodeId(7))], false),
        Err(MapError::UnknownEdge { .. })
    ));
    assert_eq!(m.node_count(), 3, "a rejected call changes nothing");
}
