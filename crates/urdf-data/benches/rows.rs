//! Data-set rows per second (`cargo bench -p urdf-data`): forward kinematics, gravity
//! torques and the row written, per row of a workspace data set of each fixture robot.
//! The reference beside it is `urdf-model`'s own bench of forward + gravity alone.

#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use urdf_data::{DatasetParams, Mode};

#[path = "../../urdf-model/benches/common/mod.rs"]
mod common;
use common::robots;

fn rows(c: &mut Criterion) {
    let mut group = c.benchmark_group("rows");
    for (name, model) in robots() {
        let rows = 10_000u64;
        let data = DatasetParams::new(Mode::Workspace, rows)
            .check(&model)
            .unwrap();
        let mut ws = data.workspace();
        let mut row = vec![0.0; data.layout().dim()];
        group.throughput(Throughput::Elements(rows));
        group.bench_function(BenchmarkId::new(name, rows), |b| {
            b.iter(|| {
                for i in 0..rows {
                    data.row_into(&mut ws, i, &mut row);
                    black_box(&row);
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, rows);
criterion_main!(benches);
