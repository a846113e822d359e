//! Both planners on long chains, grids and random graphs.

use petgraph::graph::UnGraph;
use proptest::prelude::*;
use stragen_groups::{Layout, Normalization};
use stragen_map::{Map, MapParams, NodeId};
use stragen_plan::{
    Criterion, Details, DiffusionEngine, DiffusionOptions, PlanError, diffusion_path, optimal_path,
};

/// The nodes and the criterion's cost of an optimal path.
fn optimal(map: &Map, start: NodeId, target: NodeId, c: &Criterion) -> (Vec<NodeId>, f64) {
    let path = optimal_path(map, start, target, c).unwrap();
    match path.details {
        Details::Optimal { cost, .. } => (path.nodes, cost),
        other => panic!("an optimal path's details: {other:?}"),
    }
}

fn layout() -> Layout {
    Layout::from_json(
        r#"{"groups": [
          {"name": "pos", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]},
          {"name": "ang", "subgroups": [{"name": "a", "columns": [{"name": "q", "unit": "rad"}]}]}]}"#,
    )
    .unwrap()
}

fn map(weights: Vec<f64>, edges: &[(u32, u32)]) -> Map {
    let layout = layout();
    let norm = Normalization::from_bounds(vec![0.0; 3], vec![1.0; 3]).unwrap();
    let params = MapParams::default().check(&layout).unwrap();
    Map::from_parts(layout, norm, params, weights, edges).unwrap()
}

fn assert_walk(map: &Map, path: &[NodeId], start: NodeId, target: NodeId) {
    assert_eq!(path.first(), Some(&start));
    assert_eq!(path.last(), Some(&target));
    for w in path.windows(2) {
        assert!(
            map.has_edge(w[0], w[1]),
            "{} → {} is not an edge",
            w[0],
            w[1]
        );
    }
    let mut seen = path.to_vec();
    seen.sort();
    seen.dedup();
    assert_eq!(seen.len(), path.len(), "a node is visited twice");
}

#[test]
fn chain_of_ten_thousand_nodes() {
    let n = 10_000u32;
    let weights = (0..n)
        .flat_map(|i| [i as f64 / n as f64, 0.0, 0.5])
        .collect();
    let edges: Vec<(u32, u32)> = (0..n - 1).map(|i| (i, i + 1)).collect();
    let map = map(weights, &edges);
    let path = diffusion_path(&map, NodeId(0), NodeId(n - 1), DiffusionOptions::default()).unwrap();
    assert_eq!(path.nodes.len() - 1, 9_999);
    assert_walk(&map, &path.nodes, NodeId(0), NodeId(n - 1));
    assert_eq!(path.details, Details::Diffusion { iterations: 9_999 });
    // The log-domain engine, asked for, walks the same chain after as many steps.
    let options = DiffusionOptions {
        engine: DiffusionEngine::LogDomain,
        ..DiffusionOptions::default()
    };
    let log = diffusion_path(&map, NodeId(0), NodeId(n - 1), options).unwrap();
    assert_eq!(log, path);
}

#[test]
fn grid_of_one_hundred_by_one_hundred() {
    let side = 100u32;
    let id = |r: u32, c: u32| r * side + c;
    let mut weights = Vec::new();
    let mut edges = Vec::new();
    for r in 0..side {
        for c in 0..side {
            weights.extend([r as f64 / side as f64, c as f64 / side as f64, 0.0]);
            if c + 1 < side {
                edges.push((id(r, c), id(r, c + 1)));
            }
            if r + 1 < side {
                edges.push((id(r, c), id(r + 1, c)));
            }
        }
    }
    let map = map(weights, &edges);
    let (start, target) = (NodeId(0), NodeId(id(side - 1, side - 1)));
    let path = diffusion_path(&map, start, target, DiffusionOptions::default()).unwrap();
    assert_walk(&map, &path.nodes, start, target);
    // The climb is a shortest hop path here: 198 hops corner to corner.
    assert_eq!(path.nodes.len() - 1, 198);
    let criterion = Criterion::named(map.layout(), "pos").unwrap();
    let (optimal, cost) = optimal(&map, start, target, &criterion);
    assert_walk(&map, &optimal, start, target);
    assert!((cost - 1.98).abs() < 1e-9);
}

#[test]
fn different_components_give_no_route() {
    let map = map(vec![0.0; 12], &[(0, 1), (2, 3)]);
    let err = diffusion_path(&map, NodeId(0), NodeId(3), DiffusionOptions::default()).unwrap_err();
    assert!(matches!(
        err,
        PlanError::NoRoute {
            start_component: 0,
            target_component: 1,
            ..
        }
    ));
    let c = Criterion::named(map.layout(), "ang").unwrap();
    assert!(matches!(
        optimal_path(&map, NodeId(1), NodeId(2), &c),
        Err(PlanError::NoRoute { .. })
    ));
    assert!(matches!(
        diffusion_path(&map, NodeId(0), NodeId(9), DiffusionOptions::default()),
        Err(PlanError::UnknownNode { .. })
    ));
}

#[test]
fn iteration_bound_gives_a_typed_error() {
    let weights = (0..50).flat_map(|i| [i as f64 / 50.0, 0.0, 0.0]).collect();
    let edges: Vec<(u32, u32)> = (0..49).map(|i| (i, i + 1)).collect();
    let map = map(weights, &edges);
    let err = diffusion_path(
        &map,
        NodeId(0),
        NodeId(49),
        DiffusionOptions {
            max_iterations: Some(10),
            ..DiffusionOptions::default()
        },
    )
    .unwrap_err();
    assert!(matches!(err, PlanError::DiffusionLimit { iterations: 10 }));
}

/// A random connected graph: a random spanning tree plus random extra edges.
fn arb_graph() -> impl Strategy<Value = (Vec<f64>, Vec<(u32, u32)>)> {
    (2usize..60).prop_flat_map(|n| {
        let parents = proptest::collection::vec(any::<u32>(), n - 1);
        let extra = proptest::collection::vec((0..n as u32, 0..n as u32), 0..2 * n);
        let weights = proptest::collection::vec(0.0f64..1.0, 3 * n);
        (weights, parents, extra).prop_map(move |(w, parents, extra)| {
            let mut edges: Vec<(u32, u32)> = parents
                .iter()
                .enumerate()
                .map(|(i, p)| (p % (i as u32 + 1), i as u32 + 1))
                .collect();
            edges.extend(extra.into_iter().filter(|(a, b)| a != b));
            let mut norm: Vec<(u32, u32)> =
                edges.iter().map(|&(a, b)| (a.min(b), a.max(b))).collect();
            norm.sort();
            norm.dedup();
            (w, norm)
        })
    })
}

proptest! {
    #[test]
    fn planners_agree_with_an_independent_dijkstra((weights, edges) in arb_graph(), s in any::<u32>(), t in any::<u32>()) {
        let n = weights.len() as u32 / 3;
        let map = map(weights, &edges);
        let (start, target) = (NodeId(s % n), NodeId(t % n));
        let diffusion = diffusion_path(&map, start, target, DiffusionOptions::default()).unwrap();
        assert_walk(&map, &diffusion.nodes, start, target);
        for group in ["pos", "ang"] {
            let c = Criterion::named(map.layout(), group).unwrap();
            let (optimal, cost) = optimal(&map, start, target, &c);
            assert_walk(&map, &optimal, start, target);
            prop_assert!((c.path_cost(&map, &optimal) - cost).abs() < 1e-9);
            prop_assert!(cost <= c.path_cost(&map, &diffusion.nodes) + 1e-12);
            // petgraph on the same graph and costs.
            let mut g = UnGraph::<(), f64>::new_undirected();
            let ids: Vec<_> = (0..n).map(|_| g.add_node(())).collect();
            for &(a, b) in &edges {
                g.add_edge(ids[a as usize], ids[b as usize], c.edge_cost(&map, NodeId(a), NodeId(b)));
            }
            let reference = petgraph::algo::dijkstra(&g, ids[start.index()], Some(ids[target.index()]), |e| *e.weight());
            prop_assert!((reference[&ids[target.index()]] - cost).abs() < 1e-9);
        }
    }

    #[test]
    fn disconnected_pairs_give_no_route((weights, edges) in arb_graph()) {
        // Two copies of the graph side by side: no edge between them.
        let n = weights.len() as u32 / 3;
        let mut w2 = weights.clone();
        w2.extend_from_slice(&weights);
        let mut e2 = edges.clone();
        e2.extend(edges.iter().map(|&(a, b)| (a + n, b + n)));
        let map = map(w2, &e2);
        let is_no_route = |r: Result<_, PlanError>| matches!(r, Err(PlanError::NoRoute { .. }));
        prop_assert!(is_no_route(diffusion_path(&map, NodeId(0), NodeId(n), DiffusionOptions::default()).map(|_| ())));
        let c = Criterion::named(map.layout(), "pos").unwrap();
        prop_assert!(is_no_route(optimal_path(&map, NodeId(n - 1), NodeId(n), &c).map(|_| ())));
    }
}
