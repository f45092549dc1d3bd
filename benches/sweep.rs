//! Sweep throughput over all cores: the paper's three motions at two gyro grades (6 runs,
//! each with its coincident-frame twin), 10 min each at 50 Hz, with and without MCAP logs
//! (protobuf, the default).
//! Reported as IMU samples per second summed over every simulated chain (runs and twins).

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sins_cli::commands::sweep::{execute, SweepOptions};
use sins_cli::mcap::Encoding;
use sins_cli::output::Existing;
use sins_core::scenario::Shipped;
use sins_core::sweep::{expand, Base, SweepSpec};
use std::hint::black_box;

fn spec() -> SweepSpec {
    SweepSpec {
        base: Base::Motions(Shipped::ALL.to_vec()),
        gyro_dph: vec![0.1, 1.0],
        duration_s: Some(600.0),
        ..SweepSpec::default()
    }
}

fn sweep(c: &mut Criterion) {
    let spec = spec();
    let runs = expand(&spec).expect("sweep expands");
    // Each run simulates itself and its twin over one shared truth.
    let samples: u64 = runs
        .iter()
        .map(|r| 2 * r.scenario.to_sim_config().steps())
        .sum();
    let dir = std::env::temp_dir().join("sinsrot-bench-sweep");
    let mut group = c.benchmark_group("sweep_6runs_10min_50Hz");
    group.sample_size(10);
    group.throughput(Throughput::Elements(samples));
    for mcap in [false, true] {
        let name = if mcap { "with_mcap" } else { "no_mcap" };
        group.bench_function(name, |b| {
            b.iter(|| {
                let opts = SweepOptions {
                    out: &dir,
                    existing: Existing::Overwrite,
                    jobs: None,
                    log_rate_hz: Some(10.0),
                    imu_full_rate: false,
                    mcap,
                    log_only_seed: None,
                    analytic: false,
                    encoding: Encoding::Protobuf,
                };
                black_box(execute(&spec, &opts).expect("sweep runs"))
            })
        });
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, sweep);
criterion_main!(benches);
