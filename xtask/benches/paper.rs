//! The paper's two trainings on the Kanguera data sets (`cargo bench -p xtask`):
//! simulation 1 (sequential, L = 1000, P = 1 %, t_max = 3000) and simulation 2
//! (parallel, L = 2000, P = 0.3 %, t_max = 6000).

#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use kanguera_data::{DatasetParams, Mode, layout};
use kanguera_model::{Digit, Hand};
use std::hint::black_box;
use stragen_map::{MapParams, TrainingSet, train};

fn training_set(mode: Mode, samples: u64) -> TrainingSet {
    let data = DatasetParams::new(mode, samples)
        .check(&Hand::kanguera())
        .unwrap();
    TrainingSet::new(layout(), data.values()).unwrap()
}

fn paper(c: &mut Criterion) {
    let mut group = c.benchmark_group("paper-training");
    let sims = [
        (
            "sim1",
            training_set(Mode::Sequential { order: Digit::ALL }, 1000),
            0.01,
        ),
        (
            "sim2",
            training_set(
                Mode::Parallel {
                    variation: Mode::DEFAULT_VARIATION,
                },
                2000,
            ),
            0.003,
        ),
    ];
    for (name, data, p) in &sims {
        let params = MapParams::default()
            .with_p(*p)
            .check(data.layout())
            .unwrap();
        group.throughput(Throughput::Elements(
            params.fit(data.len()).unwrap().t_max(),
        ));
        group.bench_with_input(BenchmarkId::new(*name, data.len()), data, |b, data| {
            b.iter(|| black_box(train(data, &params).unwrap().node_count()))
        });
    }
    group.finish();
}

criterion_group!(benches, paper);
criterion_main!(benches);
