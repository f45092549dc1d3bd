//! Throughput of the full chain (truth, sensors, navigation computer, mechanization, errors)
//! for a 1 h, 50 Hz run: static and air, the paper's 0.1°/h preset, 6°/s rotation, in both
//! fidelity modes. Reported as IMU samples per second (criterion's "elements").

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sins_core::run;
use sins_core::NullSink;
use sinsrot_workspace::{axes_config, shipped_config};
use std::hint::black_box;

fn chain(c: &mut Criterion) {
    let mut group = c.benchmark_group("chain_1h_50Hz");
    group.sample_size(10);
    for stem in ["static", "air"] {
        for mode in ["equivalent", "physical"] {
            let cfg = shipped_config(stem, &[("nav.mode", mode)]);
            group.throughput(Throughput::Elements(cfg.steps()));
            group.bench_function(format!("{stem}/{mode}"), |b| {
                b.iter(|| black_box(run(black_box(&cfg), 10.0, &mut NullSink)))
            });
        }
    }
    group.finish();
    // One axis against two: the same static run (traditional structure, every sensor on the
    // rotating gimbal) with PSINS's single-axis 4-stage and dual-axis 16-position schemes.
    let mut group = c.benchmark_group("chain_axes_1h_50Hz");
    group.sample_size(10);
    for scheme in ["4-stage", "16-position-improved"] {
        for mode in ["equivalent", "physical"] {
            let cfg = axes_config(scheme, mode);
            group.throughput(Throughput::Elements(cfg.steps()));
            group.bench_function(format!("{scheme}/{mode}"), |b| {
                b.iter(|| black_box(run(black_box(&cfg), 10.0, &mut NullSink)))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, chain);
criterion_main!(benches);
