//! The error budget of the shipped static scenario (1 h at 50 Hz, the paper's 0.1°/h preset:
//! 15 sources and the sensor-product row) without `--verify`: one pass of the linear model
//! with a column per source (`sins_core::budget::analyse`). The bound is 1 s on one
//! core; beside it, the full prediction alone (`predict`, the same truth and model).

use criterion::{criterion_group, criterion_main, Criterion};
use sins_core::analytic::NullPredictionSink;
use sins_core::budget::analyse;
use sins_core::predict;
use sins_core::tolerance::sequential;
use sinsrot_workspace::shipped_config;
use std::hint::black_box;

fn budget(c: &mut Criterion) {
    let mut group = c.benchmark_group("budget_1h_50Hz");
    group.sample_size(10);
    for stem in ["static", "air"] {
        let cfg = shipped_config(stem, &[]);
        group.bench_function(format!("{stem}/budget"), |b| {
            b.iter(|| {
                black_box(analyse(
                    black_box(&cfg),
                    cfg.duration_s,
                    8,
                    None,
                    &sequential,
                    &|| false,
                ))
            })
        });
        group.bench_function(format!("{stem}/full_prediction"), |b| {
            b.iter(|| {
                black_box(predict(
                    black_box(&cfg),
                    1.0,
                    &mut NullPredictionSink,
                    &|| false,
                ))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, budget);
criterion_main!(benches);
