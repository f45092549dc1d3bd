//! Throughput of the analytic prediction for a 1 h, 50 Hz run (static and air, the paper's
//! 0.1°/h preset with its Gauss-Markov accelerometer bias, 6°/s rotation): its own truth,
//! the deterministic drive of every IMU interval and the covariance step once a second.
//! Reported as IMU samples per second (criterion's "elements"), beside `chain`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sins_core::analytic::NullPredictionSink;
use sins_core::predict;
use sinsrot_workspace::shipped_config;
use std::hint::black_box;

fn prediction(c: &mut Criterion) {
    let mut group = c.benchmark_group("predict_1h_50Hz");
    group.sample_size(10);
    // At 10 Hz (the CLI's default log rate) nine samples in ten fall between the model's 1-s
    // grid points and propagate a copy there; at 1 Hz (a sweep's rows) none does.
    for stem in ["static", "air"] {
        let cfg = shipped_config(stem, &[]);
        group.throughput(Throughput::Elements(cfg.steps()));
        for log_hz in [10.0, 1.0] {
            group.bench_function(format!("{stem}/log_{log_hz}Hz"), |b| {
                b.iter(|| {
                    black_box(predict(
                        black_box(&cfg),
                        log_hz,
                        &mut NullPredictionSink,
                        &|| false,
                    ))
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, prediction);
criterion_main!(benches);
