//! Throughput of a self-alignment as a run performs it (issue #24: a 300 s alignment at
//! 100 Hz at ≥ 1 M samples/s on one core): the static scenario's truth at rest, the run's IMU
//! (the paper's 0.1°/h preset) and table, coarse then the 12-state Kalman filter, in both
//! fidelity modes, the table still and turning. Reported as IMU samples per second
//! (criterion's "elements").

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sinsrot_workspace::shipped_config;
use std::hint::black_box;

fn alignment(c: &mut Criterion) {
    let mut group = c.benchmark_group("align_300s_100Hz");
    group.sample_size(10);
    for mode in ["equivalent", "physical"] {
        for table in ["still", "scheme"] {
            let cfg = shipped_config(
                "static",
                &[
                    ("nav.init", "self-align"),
                    ("imu.rate_hz", "100.0"),
                    ("nav.mode", mode),
                    ("alignment.table", table),
                ],
            );
            // 300 s at 100 Hz: the samples the alignment takes.
            group.throughput(Throughput::Elements(30_000));
            group.bench_function(format!("{mode}/{table}"), |b| {
                b.iter(|| black_box(sins_core::align(black_box(&cfg), &mut |_| {})))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, alignment);
criterion_main!(benches);
