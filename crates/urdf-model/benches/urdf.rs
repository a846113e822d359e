//! Forward kinematics + gravity torques per configuration (`cargo bench -p urdf-model`;
//! data-set rows per second are `urdf-data`'s bench). Pinocchio's class on a 7-joint arm
//! is about 1 µs.

#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use urdf_model::{Model, STANDARD_GRAVITY};

mod common;
use common::{ROBOT_FILES, fixture, robots};

/// 64 seeded configurations within the sampling ranges.
fn configurations(model: &Model) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    (0..64)
        .map(|_| {
            (0..model.dof())
                .map(|k| model.sampling_range(k).lerp(rng.random::<f64>()))
                .collect()
        })
        .collect()
}

fn forward_and_gravity(c: &mut Criterion) {
    let mut group = c.benchmark_group("fk_gravity");
    let g = Vector3::from(STANDARD_GRAVITY);
    for (name, model) in robots() {
        let configs = configurations(&model);
        let mut data = model.data();
        let mut tau = vec![0.0; model.dof()];
        group.throughput(Throughput::Elements(configs.len() as u64));
        group.bench_function(BenchmarkId::new(name, model.dof()), |b| {
            b.iter(|| {
                for q in &configs {
                    model.forward(&mut data, q).unwrap();
                    model.gravity_torques(&mut data, &g, &mut tau).unwrap();
                    black_box(&tau);
                }
            })
        });
    }
    group.finish();
}

/// Forward kinematics alone, ours beside the `k` crate's (`Chain::update_transforms`
/// after setting each actuated joint by name) on the same URDF and configurations.
fn forward_against_k(c: &mut Criterion) {
    let mut group = c.benchmark_group("fk");
    for ((name, model), path) in robots().into_iter().zip(ROBOT_FILES) {
        let configs = configurations(&model);
        let mut data = model.data();
        group.throughput(Throughput::Elements(configs.len() as u64));
        group.bench_function(BenchmarkId::new(format!("ours/{name}"), model.dof()), |b| {
            b.iter(|| {
                for q in &configs {
                    model.forward(&mut data, q).unwrap();
                    black_box(&data);
                }
            })
        });
        let chain = k::Chain::<f64>::from_urdf_file(fixture(path)).unwrap();
        let nodes: Vec<k::Node<f64>> = model
            .actuated()
            .iter()
            .map(|&j| chain.find(&model.joint(j).name).unwrap().clone())
            .collect();
        group.bench_function(BenchmarkId::new(format!("k/{name}"), model.dof()), |b| {
            b.iter(|| {
                for q in &configs {
                    for (node, &v) in nodes.iter().zip(q) {
                        node.set_joint_position_clamped(v);
                    }
                    chain.update_transforms();
                    black_box(&chain);
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, forward_and_gravity, forward_against_k);
criterion_main!(benches);
