//! Best-matching search, training and pruning (`cargo bench -p stragen-map`).

#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashSet;
use std::hint::black_box;
use stragen_groups::{
    Column, GroupSpec, Layout, LayoutSpec, Normalization, SubgroupSpec, squared_distance,
};
use stragen_map::{Map, MapParams, NodeId, TrainingSet, prune_used, train};

#[path = "../tests/common/naive_prune.rs"]
mod naive_prune;
use naive_prune::naive_kept_edges;

/// One group of five 3-D subgroups: the Kanguera positions group (D_η = 15).
fn positions_layout() -> Layout {
    let subgroups = (0..5)
        .map(|d| SubgroupSpec {
            name: format!("d{d}"),
            columns: (0..3)
                .map(|a| Column {
                    name: format!("d{d}.{a}"),
                    unit: "m".into(),
                })
                .collect(),
        })
        .collect();
    Layout::new(LayoutSpec {
        groups: vec![GroupSpec {
            name: "positions".into(),
            subgroups,
        }],
    })
    .unwrap()
}

/// A point of a closed curve through the 15-D cube, at parameter s ∈ [0, 1).
fn curve(s: f64) -> [f64; 15] {
    std::array::from_fn(|k| {
        0.5 + 0.4 * (std::f64::consts::TAU * s * (1.0 + k as f64 / 5.0) + k as f64).sin()
    })
}

fn map_of(weights: Vec<f64>) -> Map {
    let nodes = weights.len() / 15;
    let edges: Vec<(u32, u32)> = (0..nodes as u32 - 1).map(|i| (i, i + 1)).collect();
    map_of_edges(weights, &edges)
}

fn map_of_edges(weights: Vec<f64>, edges: &[(u32, u32)]) -> Map {
    let layout = positions_layout();
    let norm = Normalization::from_bounds(vec![0.0; 15], vec![1.0; 15]).unwrap();
    let params = MapParams::default().check(&layout).unwrap();
    Map::from_parts(layout, norm, params, weights, edges).unwrap()
}

/// The reference for the scan: every node's exact squared distance in turn, the best
/// two kept (ties to the lower id), as the spec states the search.
fn plain_best_two(map: &Map, q: &[f64]) -> (NodeId, NodeId) {
    let (mut best, mut second) = ((f64::INFINITY, NodeId(0)), (f64::INFINITY, NodeId(0)));
    for n in map.node_ids() {
        let d = squared_distance(q, map.weight(n));
        if d < best.0 {
            second = best;
            best = (d, n);
        } else if d < second.0 {
            second = (d, n);
        }
    }
    (best.1, second.1)
}

/// Best-matching search: the plain scan (the reference: every exact distance), the
/// blocked single-precision scan (`bmu/brute`) and the index, on random
/// points of the 15-D unit cube (a worst case: no low-dimensional structure) and on
/// nodes along a curve (like the paper's maps).
fn bmu(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for nodes in [1_000usize, 10_000, 100_000] {
        let cube = map_of((0..nodes * 15).map(|_| rng.random::<f64>()).collect());
        let cube_queries: Vec<[f64; 15]> = (0..64)
            .map(|_| std::array::from_fn(|_| rng.random()))
            .collect();
        let on_curve = map_of(
            (0..nodes)
                .flat_map(|i| curve(i as f64 / nodes as f64))
                .collect(),
        );
        let curve_queries: Vec<[f64; 15]> = (0..64)
            .map(|_| {
                let p = curve(rng.random::<f64>());
                std::array::from_fn(|k| p[k] + 0.001 * (rng.random::<f64>() - 0.5))
            })
            .collect();
        for (shape, map, queries) in [
            ("cube", &cube, &cube_queries),
            ("curve", &on_curve, &curve_queries),
        ] {
            for name in ["bmu/plain", "bmu/brute", "bmu/indexed"] {
                let mut group = c.benchmark_group(format!("{name}/{shape}"));
                group.throughput(Throughput::Elements(queries.len() as u64));
                group.bench_with_input(BenchmarkId::from_parameter(nodes), map, |b, map| {
                    b.iter(|| {
                        for q in queries.iter() {
                            black_box(match name {
                                "bmu/plain" => plain_best_two(map, q),
                                "bmu/brute" => map.best_two_scan(q),
                                _ => map.best_two(q),
                            });
                        }
                    })
                });
                group.finish();
            }
        }
    }
}

/// `samples` points along a closed 1-D curve through the 15-D cube.
fn curve_set(samples: usize) -> TrainingSet {
    let rows: Vec<f64> = (0..samples)
        .flat_map(|i| {
            let s = i as f64 / samples as f64 * std::f64::consts::TAU;
            (0..15).map(move |k| (s * (1.0 + k as f64 / 7.0)).sin())
        })
        .collect();
    TrainingSet::new(positions_layout(), rows).unwrap()
}

/// Training on a closed 1-D curve through the 15-D cube, sized like the paper's
/// simulation 1 (L = 1000, t_max = 3000); per-iteration time via the throughput.
fn training(c: &mut Criterion) {
    let mut group = c.benchmark_group("train");
    group.sample_size(20);
    for samples in [1_000usize, 4_000] {
        let data = curve_set(samples);
        let params = MapParams::default().check(data.layout()).unwrap();
        group.throughput(Throughput::Elements(
            params.fit(data.len()).unwrap().t_max(),
        ));
        group.bench_with_input(BenchmarkId::new("samples", samples), &data, |b, data| {
            b.iter(|| black_box(train(data, &params).unwrap().node_count()))
        });
    }
    group.finish();
}

/// A whole training at 10³ rows on maps of 17 and 43 nodes (the sizes at which the fixed
/// costs of a run — its thread pool, its buffers, its look-ahead — would show), on the
/// paper's simulation-1 schedule (t_max = 3·L).
fn training_small(c: &mut Criterion) {
    let mut group = c.benchmark_group("train-small");
    group.sample_size(50);
    let data = curve_set(1_000);
    for (nodes, p) in [(17, SMALL_P[0]), (43, SMALL_P[1])] {
        let params = MapParams::default().with_p(p).check(data.layout()).unwrap();
        assert_eq!(train(&data, &params).unwrap().node_count(), nodes);
        group.bench_with_input(BenchmarkId::new("nodes", nodes), &data, |b, data| {
            b.iter(|| black_box(train(data, &params).unwrap().node_count()))
        });
    }
    group.finish();
}

/// P for 17 and 43 nodes on [`training_small`]'s curve.
const SMALL_P: [f64; 2] = [0.3, 0.115];

/// One training step (`Map::learn`) on maps of 10³–10⁵ random nodes of the 15-D cube,
/// samples next to existing nodes, so each step moves a winner and the map keeps its
/// size.
fn training_step(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut group = c.benchmark_group("train-step");
    for nodes in [1_000usize, 10_000, 100_000] {
        let weights: Vec<f64> = (0..nodes * 15).map(|_| rng.random::<f64>()).collect();
        let samples: Vec<Vec<f64>> = (0..256)
            .map(|_| {
                let n = rng.random_range(0..nodes);
                weights[n * 15..(n + 1) * 15]
                    .iter()
                    .map(|w| w + 1e-4 * (rng.random::<f64>() - 0.5))
                    .collect()
            })
            .collect();
        let mut map = map_of(weights);
        let mut k = 0;
        // Timed on a worker of the global pool, as `train` runs its iterations, so
        // that splitting a large scan costs a fork-join, not a wake-up.
        group.bench_function(BenchmarkId::from_parameter(nodes), |b| {
            b.iter_custom(|iters| {
                rayon::scope(|_| {
                    let t0 = std::time::Instant::now();
                    for _ in 0..iters {
                        k = (k + 1) % samples.len();
                        black_box(map.learn(&samples[k]).unwrap());
                    }
                    t0.elapsed()
                })
            })
        });
    }
    group.finish();
}

/// A planar mesh of about `nodes` nodes (jittered grid, 4 neighbours and one
/// diagonal: about 3 edges a node), and seeded usage: 70 % of the nodes and 30 % of the
/// edges.
fn mesh(nodes: usize, seed: u64) -> (Map, Vec<bool>, Vec<(NodeId, NodeId)>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let side = (nodes as f64).sqrt().round() as u32;
    let id = |r: u32, c: u32| r * side + c;
    let mut weights = Vec::new();
    let mut edges = Vec::new();
    for r in 0..side {
        for c in 0..side {
            let mut p: [f64; 15] = std::array::from_fn(|_| rng.random::<f64>() * 0.01);
            p[0] += r as f64 / side as f64;
            p[1] += c as f64 / side as f64;
            weights.extend_from_slice(&p);
            if c + 1 < side {
                edges.push((id(r, c), id(r, c + 1)));
            }
            if r + 1 < side {
                edges.push((id(r, c), id(r + 1, c)));
                if c + 1 < side {
                    edges.push((id(r, c), id(r + 1, c + 1)));
                }
            }
        }
    }
    let map = map_of_edges(weights, &edges);
    let used_nodes = (0..map.node_count())
        .map(|_| rng.random::<f64>() < 0.7)
        .collect();
    let used_edges = edges
        .iter()
        .filter(|_| rng.random::<f64>() < 0.3)
        .map(|&(a, b)| (NodeId(a), NodeId(b)))
        .collect();
    (map, used_nodes, used_edges)
}

/// Pruning's graph part (steps 2 and 3, `prune_used`) at 10⁴ and 10⁵ nodes, and at 10⁴
/// the edge step done with one breadth-first search per unused edge.
fn pruning(c: &mut Criterion) {
    let mut group = c.benchmark_group("prune");
    group.sample_size(10);
    for nodes in [10_000usize, 100_000] {
        let (map, used_nodes, used_edges) = mesh(nodes, 5);
        let label = format!("{}-nodes-{}-edges", map.node_count(), map.edge_count());
        group.bench_function(BenchmarkId::new("union-find", &label), |b| {
            b.iter_batched(
                || map.clone(),
                |mut m| black_box(prune_used(&mut m, &used_nodes, &used_edges, false).unwrap()),
                criterion::BatchSize::LargeInput,
            )
        });
        if nodes <= 10_000 {
            let set: HashSet<(u32, u32)> = used_edges
                .iter()
                .map(|(a, b)| (a.0.min(b.0), a.0.max(b.0)))
                .collect();
            group.bench_function(BenchmarkId::new("search-per-edge", &label), |b| {
                b.iter(|| black_box(naive_kept_edges(&map, &set)))
            });
        }
    }
    group.finish();
}

/// The plain scan one query at a time, four at a time (`two_nearest_batch`, as pruning
/// and validation search), and split over two threads (`two_nearest_parallel`, queried
/// from inside the pool as training does).
fn bmu_parallel(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let mut group = c.benchmark_group("bmu/parallel/cube");
    for nodes in [10_000usize, 100_000] {
        let mut points = stragen_map::BlockedPoints::new(15);
        for _ in 0..nodes {
            let p: [f64; 15] = std::array::from_fn(|_| rng.random());
            points.push(&p);
        }
        let queries: Vec<[f64; 15]> = (0..64)
            .map(|_| std::array::from_fn(|_| rng.random()))
            .collect();
        group.throughput(Throughput::Elements(queries.len() as u64));
        let refs: Vec<&[f64]> = queries.iter().map(|q| q.as_slice()).collect();
        group.bench_function(BenchmarkId::new("one-thread-batched", nodes), |b| {
            b.iter(|| black_box(points.two_nearest_batch(&refs)))
        });
        for (name, parallel) in [("one-thread", false), ("two-threads", true)] {
            group.bench_function(BenchmarkId::new(name, nodes), |b| {
                b.iter(|| {
                    pool.install(|| {
                        for q in &queries {
                            black_box(if parallel {
                                points.two_nearest_parallel(q)
                            } else {
                                points.two_nearest(q)
                            });
                        }
                    })
                })
            });
        }
    }
    group.finish();
}

criterion_group!(
    benches,
    bmu,
    bmu_parallel,
    training,
    training_small,
    training_step,
    pruning
);
criterion_main!(benches);
