//! Data generation rows per second (`cargo bench -p kanguera-data`).

#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use kanguera_data::{DIM, DatasetParams};
use kanguera_model::Hand;
use std::hint::black_box;

fn rows(c: &mut Criterion) {
    let hand = Hand::kanguera();
    let mut group = c.benchmark_group("generate");
    for mode in ["workspace", "parallel"] {
        let rows = 10_000u64;
        let data = DatasetParams::new(mode.parse().unwrap(), rows)
            .check(&hand)
            .unwrap();
        group.throughput(Throughput::Elements(rows));
        group.bench_with_input(BenchmarkId::new(mode, rows), &data, |b, data| {
            b.iter(|| {
                let mut row = [0.0; DIM];
                for i in 0..data.len() {
                    data.row_into(i, &mut row);
                    black_box(&row);
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, rows);
criterion_main!(benches);
