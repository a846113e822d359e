//! Best-matching search and training (`cargo bench -p stragen-map`).

#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use stragen_groups::{Column, GroupSpec, Layout, LayoutSpec, Normalization, SubgroupSpec};
use stragen_map::{Map, MapParams, TrainingSet, train};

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
    let layout = positions_layout();
    let nodes = weights.len() / 15;
    let edges: Vec<(u32, u32)> = (0..nodes as u32 - 1).map(|i| (i, i + 1)).collect();
    let norm = Normalization::from_bounds(vec![0.0; 15], vec![1.0; 15]).unwrap();
    let params = MapParams::default().check(&layout, 2).unwrap();
    Map::from_parts(layout, norm, params, weights, &edges).unwrap()
}

/// Best-matching search: the plain scan (the reference) and the index, on random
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
            for (name, indexed) in [("bmu/brute", false), ("bmu/indexed", true)] {
                let mut group = c.benchmark_group(format!("{name}/{shape}"));
                group.throughput(Throughput::Elements(queries.len() as u64));
                group.bench_with_input(BenchmarkId::from_parameter(nodes), map, |b, map| {
                    b.iter(|| {
                        for q in queries.iter() {
                            black_box(if indexed {
                                map.best_two(q)
                            } else {
                                map.best_two_scan(q)
                            });
                        }
                    })
                });
                group.finish();
            }
        }
    }
}

/// Training on a closed 1-D curve through the 15-D cube, sized like the paper's
/// simulation 1 (L = 1000, t_max = 3000); per-iteration time via the throughput.
fn training(c: &mut Criterion) {
    let mut group = c.benchmark_group("train");
    group.sample_size(20);
    for samples in [1_000usize, 4_000] {
        let rows: Vec<f64> = (0..samples)
            .flat_map(|i| {
                let s = i as f64 / samples as f64 * std::f64::consts::TAU;
                (0..15).map(move |k| (s * (1.0 + k as f64 / 7.0)).sin())
            })
            .collect();
        let data = TrainingSet::new(positions_layout(), rows).unwrap();
        let params = MapParams::default()
            .check(data.layout(), data.len())
            .unwrap();
        group.throughput(Throughput::Elements(params.t_max()));
        group.bench_with_input(BenchmarkId::new("samples", samples), &data, |b, data| {
            b.iter(|| black_box(train(data, &params).unwrap().node_count()))
        });
    }
    group.finish();
}

criterion_group!(benches, bmu, training);
criterion_main!(benches);
