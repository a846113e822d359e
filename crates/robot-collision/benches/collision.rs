//! Self-collision checks of a 7-joint arm (the Panda, its meshes' convex hulls, the
//! allowed-collision matrix computed as MoveIt does) per configuration, beside forward
//! kinematics alone in the same run (`cargo bench -p robot-collision`). MoveIt's FCL
//! checks of such an arm take tens of µs; the goal here is ≤ 20 µs.

#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use robot_collision::{
    AcmOptions, AllowedCollisions, CollisionModel, MissingMeshes, PackagePaths, RobotGeometry,
    Scene,
};
use std::hint::black_box;
use std::path::Path;
use urdf_model::Model;

fn robot(urdf: &str) -> CollisionModel {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/robots");
    let urdf = root.join(urdf);
    let model = Model::from_urdf_file(&urdf).unwrap();
    let packages = PackagePaths::new([root.join("packages")]);
    let g = RobotGeometry::from_urdf(&model, &urdf, &packages, MissingMeshes::Error).unwrap();
    let acm = AllowedCollisions::compute(&model, &g, &AcmOptions::default()).unwrap();
    CollisionModel::new(&model, g, acm, &Scene::empty()).unwrap()
}

/// 64 seeded configurations within the limits.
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

fn checks(c: &mut Criterion) {
    let mut group = c.benchmark_group("self_collision");
    for (name, urdf) in [("panda", "panda/panda.urdf"), ("ur5", "ur5/ur5_robot.urdf")] {
        let checker = robot(urdf);
        let model = checker.model().clone();
        let configs = configurations(&model);
        let mut data = checker.data();
        let mut kin = model.data();
        group.throughput(Throughput::Elements(configs.len() as u64));
        group.bench_function(BenchmarkId::new("forward_kinematics", name), |b| {
            b.iter(|| {
                for q in &configs {
                    model.forward(&mut kin, black_box(q)).unwrap();
                }
            })
        });
        group.bench_function(BenchmarkId::new("is_free", name), |b| {
            b.iter(|| {
                configs
                    .iter()
                    .filter(|q| checker.is_free(&mut data, black_box(q)).unwrap())
                    .count()
            })
        });
        group.bench_function(BenchmarkId::new("distances", name), |b| {
            b.iter(|| {
                for q in &configs {
                    black_box(checker.distances(&mut data, black_box(q)).unwrap());
                }
            })
        });
        // Segments between consecutive configurations, to a 1 mm margin.
        group.throughput(Throughput::Elements(configs.len() as u64 - 1));
        group.bench_function(BenchmarkId::new("segment_1mm", name), |b| {
            b.iter(|| {
                configs
                    .windows(2)
                    .filter(|w| {
                        checker
                            .check_segment(&mut data, &w[0], &w[1], 1e-3)
                            .unwrap()
                            .is_free()
                    })
                    .count()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, checks);
criterion_main!(benches);
