//! Planning on square grids (`cargo bench -p stragen-plan`): diffusion and
//! criterion-optimal paths, and their references in the same run: the log-domain
//! diffusion, petgraph's Dijkstra on the same graph; batches on one thread and two.

#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use petgraph::graph::UnGraph;
use std::hint::black_box;
use stragen_groups::{Layout, Normalization};
use stragen_map::{Map, MapParams, NodeId};
use stragen_plan::{
    Criterion as Cost, DiffusionEngine, DiffusionOptions, diffusion_path, optimal_path,
};

fn grid(side: u32) -> Map {
    strip(side, side)
}

/// A `rows` × `cols` grid graph (4-neighbour), node r·cols + c at (r/rows, c/cols).
fn strip(rows: u32, cols: u32) -> Map {
    let layout = Layout::from_json(
        r#"{"groups": [{"name": "pos", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": ""}, {"name": "y", "unit": ""}]}]}]}"#,
    )
    .unwrap();
    let id = |r: u32, c: u32| r * cols + c;
    let mut weights = Vec::new();
    let mut edges = Vec::new();
    for r in 0..rows {
        for c in 0..cols {
            weights.extend([r as f64 / rows as f64, c as f64 / cols as f64]);
            if c + 1 < cols {
                edges.push((id(r, c), id(r, c + 1)));
            }
            if r + 1 < rows {
                edges.push((id(r, c), id(r + 1, c)));
            }
        }
    }
    let norm = Normalization::from_bounds(vec![0.0; 2], vec![1.0; 2]).unwrap();
    let params = MapParams::default().check(&layout).unwrap();
    Map::from_parts(layout, norm, params, weights, &edges).unwrap()
}

fn planners(c: &mut Criterion) {
    let mut group = c.benchmark_group("plan");
    group.sample_size(10);
    // Square grids corner to corner, and a 100 × 1000 strip from the middle of one
    // short side to the middle of the other (999 hops).
    for (rows, cols) in [(32u32, 32u32), (100, 100), (317, 317), (100, 1000)] {
        let map = strip(rows, cols);
        let nodes = map.node_count();
        let (start, target) = if rows == cols {
            (NodeId(0), NodeId(rows * cols - 1))
        } else {
            (NodeId(rows / 2 * cols), NodeId(rows / 2 * cols + cols - 1))
        };
        let cost = Cost::named(map.layout(), "pos").unwrap();
        let hops = optimal_path(&map, start, target, &cost).unwrap().hops;
        let label = format!("{nodes}-nodes-{hops}-hops");
        group.bench_function(BenchmarkId::new("diffusion", &label), |b| {
            b.iter(|| {
                black_box(diffusion_path(&map, start, target, DiffusionOptions::default()).unwrap())
            })
        });
        // The reference: the same recurrence with every energy as its logarithm.
        let log_domain = DiffusionOptions {
            engine: DiffusionEngine::LogDomain,
            ..DiffusionOptions::default()
        };
        group.bench_function(BenchmarkId::new("diffusion-log-domain", &label), |b| {
            b.iter(|| black_box(diffusion_path(&map, start, target, log_domain).unwrap()))
        });
        group.bench_function(BenchmarkId::new("optimal", &label), |b| {
            b.iter(|| black_box(optimal_path(&map, start, target, &cost).unwrap()))
        });
        let mut g = UnGraph::<(), f64>::new_undirected();
        let ids: Vec<_> = (0..nodes).map(|_| g.add_node(())).collect();
        for (a, b) in map.edges() {
            g.add_edge(ids[a.index()], ids[b.index()], cost.edge_cost(&map, a, b));
        }
        group.bench_function(BenchmarkId::new("petgraph-dijkstra", &label), |b| {
            b.iter(|| {
                black_box(petgraph::algo::dijkstra(
                    &g,
                    ids[start.index()],
                    Some(ids[target.index()]),
                    |e| *e.weight(),
                ))
            })
        });
    }
    group.finish();
}

/// 1000 diffusion queries between random nodes of a 100×100 grid, planned by
/// `Planner::plan_batch` on a pool of one thread and of two.
fn batch(c: &mut Criterion) {
    use stragen_plan::{Method, Planner, Query};
    let map = grid(100);
    let planner = Planner::new(map.clone()).unwrap();
    let layout = map.layout().clone();
    let mut state = 7u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 33) as f64 / (1u64 << 31) as f64
    };
    let pairs: Vec<(Query, Query)> = (0..1000)
        .map(|_| {
            let a = Query::full(&layout, &[next(), next()]).unwrap();
            let b = Query::full(&layout, &[next(), next()]).unwrap();
            (a, b)
        })
        .collect();
    let method = Method::Diffusion(DiffusionOptions::default());
    let mut group = c.benchmark_group("batch-1000-diffusion");
    group.sample_size(10);
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        group.bench_function(BenchmarkId::new("threads", threads), |b| {
            b.iter(|| pool.install(|| black_box(planner.plan_batch(&pairs, &method))))
        });
    }
    group.finish();
}

criterion_group!(benches, planners, batch);
criterion_main!(benches);
