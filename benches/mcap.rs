//! What the MCAP log costs, and what its container is measured against.
//!
//! `cargo bench --bench mcap` first prints two tables, then runs criterion:
//!
//! - **levels**: the messages of the 1 h static run's log (`sinsrot run static`: 1 h at
//!   50 Hz, the paper's 0.1°/h preset, 6°/s rotation, [1.2°, 1.3°, 1.5°] tilts, logged at
//!   10 Hz) written again by this project's container (`crates/sins-mcap/src/container.rs`)
//!   at each zstd level and chunk size: the file's bytes and the process CPU time of writing
//!   it (every thread, the least of `RUNS` runs; `-- RUNS`, default 5);
//! - **writers**: the same messages through the `mcap` crate's `Writer` (zstd, 1 MiB chunks,
//!   message indexes, CRCs: the same file) with its options set, against this container,
//!   both as CPU time (least of `RUNS`) and as the file's bytes.
//!
//! Criterion then times (wall clock, medians) the run with no log and with its log
//! (`run_static_1h_50Hz`), and the two writers on those messages (`container_1h`).
//! `cargo bench --bench mcap -- tables` prints the tables only.

use criterion::{Criterion, Throughput};
use mcap::records::MessageHeader;
use sins_core::run;
use sins_core::scenario::Scenario;
use sins_core::NullSink;
use sins_mcap::bench_support::{write_with_container, LogRecords};
use sins_mcap::McapSink;
use std::collections::BTreeMap;
use std::hint::black_box;
use std::io::Cursor;
use std::path::Path;

/// The level and chunk size the sink writes with (`crates/sins-mcap/src/writer.rs`).
const SINK_LEVEL: i32 = -3;
const SINK_CHUNK: usize = 1 << 20;

/// Runs `sc` into a log at `path`, as the run command does.
fn logged(sc: &Scenario, path: &Path) {
    let cfg = sc.to_sim_config();
    let mut sink = McapSink::create(path, &sc.to_toml(), &sc.name, false, false, &cfg.turntable)
        .expect("create the log");
    black_box(run(&cfg, 10.0, &mut sink).expect("no self-alignment to fail"));
    sink.finish().expect("finish the log");
}

/// CPU seconds of the whole process so far, every thread (Unix); wall seconds elsewhere.
fn process_cpu_s() -> f64 {
    #[cfg(unix)]
    {
        let mut ts = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: `ts` is a valid, writable timespec for the duration of the call.
        if unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) } == 0 {
            return ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9;
        }
    }
    use std::sync::OnceLock;
    static START: OnceLock<std::time::Instant> = OnceLock::new();
    START
        .get_or_init(std::time::Instant::now)
        .elapsed()
        .as_secs_f64()
}

/// The least CPU time of `runs` calls of `f`, and what the last returned.
fn least_cpu<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..runs.max(1) {
        let t0 = process_cpu_s();
        let v = black_box(f());
        best = best.min(process_cpu_s() - t0);
        out = Some(v);
    }
    (best, out.expect("at least one run"))
}

/// `r` written by the `mcap` crate's writer: zstd at `level` (0: its default, 3), 1 MiB
/// chunks, `threads` compression threads (0: compressed on the calling thread); with its
/// defaults it writes what the container does (message and chunk indexes, statistics,
/// summary, every CRC).
fn mcap_crate_file(r: &LogRecords, level: u32, threads: u32) -> Vec<u8> {
    let opts = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .chunk_size(Some(SINK_CHUNK as u64))
        .compression_level(level)
        .compression_threads(threads);
    let mut w = opts.create(Cursor::new(Vec::new())).expect("writer");
    let mut schema_ids = BTreeMap::new();
    for (id, name, encoding, data) in &r.schemas {
        schema_ids.insert(*id, w.add_schema(name, encoding, data).expect("schema"));
    }
    let mut channel_ids = BTreeMap::new();
    for (id, schema, topic, encoding) in &r.channels {
        let got = w
            .add_channel(schema_ids[schema], topic, encoding, &BTreeMap::new())
            .expect("channel");
        channel_ids.insert(*id, got);
    }
    for (ch, seq, t, data) in &r.messages {
        let header = MessageHeader {
            channel_id: channel_ids[ch],
            sequence: *seq,
            log_time: *t,
            publish_time: *t,
        };
        w.write_to_known_channel(&header, data).expect("message");
    }
    w.finish().expect("finish");
    w.into_inner().into_inner()
}

/// Prints the level and writer tables for the records `r` of the 1 h log.
fn tables(r: &LogRecords, runs: usize) {
    let raw: usize = r.messages.iter().map(|m| m.3.len() + 31).sum();
    println!(
        "messages of the 1 h static log: {}, {raw} bytes of message records",
        r.messages.len()
    );
    println!("levels (this container; CPU: least of {runs}, every thread):");
    println!("  level  chunk KiB      bytes   CPU ms");
    for level in [3, 1, -1, -3, -5, -7] {
        for chunk in [256 << 10, 1 << 20, 4 << 20] {
            if chunk != SINK_CHUNK && level != SINK_LEVEL {
                continue;
            }
            let (cpu, file) = least_cpu(runs, || {
                write_with_container(r, level, chunk).expect("write")
            });
            println!(
                "  {level:>5}  {:>9}  {:>9}  {:>7.1}",
                chunk >> 10,
                file.len(),
                cpu * 1e3
            );
        }
    }
    println!("writers (zstd, 1 MiB chunks; CPU: least of {runs}, every thread):");
    println!("  writer                                   bytes   CPU ms");
    for level in [1, SINK_LEVEL] {
        let (cpu, file) = least_cpu(runs, || write_with_container(r, level, SINK_CHUNK));
        let file = file.expect("write");
        println!(
            "  container.rs, level {level:<3}            {:>9}  {:>7.1}",
            file.len(),
            cpu * 1e3
        );
    }
    for (level, threads) in [(1, 0), (1, 2), (0, 0)] {
        let (cpu, file) = least_cpu(runs, || mcap_crate_file(r, level, threads));
        println!(
            "  mcap crate, level {level}, {threads} threads          {:>9}  {:>7.1}",
            file.len(),
            cpu * 1e3
        );
    }
    println!("  (the mcap crate's level is a u32: it cannot write zstd's negative levels)");
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let runs: usize = args.iter().find_map(|a| a.parse().ok()).unwrap_or(5);
    let sc = Scenario::shipped("static").expect("the shipped static scenario");
    let cfg = sc.to_sim_config();
    let dir = std::env::temp_dir().join(format!("sinsrot-bench-mcap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("bench directory");
    let path = dir.join("static.mcap");
    logged(&sc, &path);
    let bytes = std::fs::read(&path).expect("read the log");
    println!("log of the 1 h static run: {} bytes", bytes.len());
    let records = LogRecords::of(&bytes).expect("the log reads");
    tables(&records, runs);
    if args.iter().any(|a| a == "tables") {
        let _ = std::fs::remove_dir_all(&dir);
        return;
    }

    let mut c = Criterion::default().configure_from_args();
    let mut group = c.benchmark_group("run_static_1h_50Hz");
    group.sample_size(10);
    group.throughput(Throughput::Elements(cfg.steps()));
    group.bench_function("no_mcap", |b| {
        b.iter(|| black_box(run(black_box(&cfg), 10.0, &mut NullSink)))
    });
    group.bench_function("mcap_protobuf", |b| b.iter(|| logged(&sc, &path)));
    group.finish();

    let mut group = c.benchmark_group("container_1h");
    group.sample_size(10);
    group.throughput(Throughput::Elements(records.messages.len() as u64));
    group.bench_function("container_rs", |b| {
        b.iter(|| write_with_container(&records, SINK_LEVEL, SINK_CHUNK).expect("write"))
    });
    group.bench_function("container_rs_level_1", |b| {
        b.iter(|| write_with_container(&records, 1, SINK_CHUNK).expect("write"))
    });
    group.bench_function("mcap_crate_level_1_threads_0", |b| {
        b.iter(|| mcap_crate_file(&records, 1, 0))
    });
    group.finish();
    c.final_summary();
    let _ = std::fs::remove_dir_all(&dir);
}
