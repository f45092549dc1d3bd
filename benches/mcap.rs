//! What the MCAP log costs: the run `sinsrot run static` makes (1 h at 50 Hz, the paper's
//! 0.1°/h preset, 6°/s rotation, [1.2°, 1.3°, 1.5°] tilts) with no log, with the default
//! protobuf log, every channel at 10 Hz. Reported per run and as IMU
//! samples per second; the file sizes are printed once before the measurements.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use sins_core::run;
use sins_core::scenario::Scenario;
use sins_core::NullSink;
use sins_mcap::McapSink;
use std::hint::black_box;
use std::path::Path;

/// Runs `sc` into a log at `path`, as the run command does.
fn logged(sc: &Scenario, path: &Path) {
    let cfg = sc.to_sim_config();
    let mut sink = McapSink::create(path, &sc.to_toml(), &sc.name, false, false, &cfg.turntable)
        .expect("create the log");
    black_box(run(&cfg, 10.0, &mut sink));
    sink.finish().expect("finish the log");
}

fn mcap(c: &mut Criterion) {
    let sc = Scenario::shipped("static").expect("the shipped static scenario");
    let cfg = sc.to_sim_config();
    let dir = std::env::temp_dir().join("sinsrot-bench-mcap");
    std::fs::create_dir_all(&dir).expect("bench directory");
    let path = dir.join("static.mcap");
    logged(&sc, &path);
    let bytes = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    println!("log of the 1 h static run: {bytes} bytes");
    let mut group = c.benchmark_group("run_static_1h_50Hz");
    group.sample_size(10);
    group.throughput(Throughput::Elements(cfg.steps()));
    group.bench_function("no_mcap", |b| {
        b.iter(|| black_box(run(black_box(&cfg), 10.0, &mut NullSink)))
    });
    group.bench_function("mcap_protobuf", |b| b.iter(|| logged(&sc, &path)));
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, mcap);
criterion_main!(benches);
