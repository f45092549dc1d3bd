//! The chain of `benches/chain.rs` timed by the CPU time of its own thread: the minimum over
//! repeated 1 h, 50 Hz runs. On a machine shared with other jobs criterion's wall-clock
//! times grow with the load (every run is preempted); the least CPU time a run took is close
//! to its time on an idle core (it still moves by a few percent between invocations, with
//! what the other jobs do to the caches and the shared core), so it is the number to compare
//! two versions by, run alternately. Unix (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`); elsewhere it
//! falls back to wall-clock time and says so.
//!
//! `cargo bench --bench chain_cpu` (optionally `-- RUNS`, default 15). With `-- axes` it
//! times the `chain_axes` runs of `benches/chain.rs` instead (one axis against two: the static
//! run, every sensor on the rotating gimbal, PSINS's 4-stage and 16-position-improved schemes).
//! An argument with a `/` in it (`static/equivalent`) keeps only the rows whose name contains
//! it (for a profiler).

use sins_core::run;
use sins_core::NullSink;
use sinsrot_workspace::{axes_config, shipped_config};
use std::hint::black_box;
use std::time::Instant;

/// Seconds this thread has run on a CPU (`CLOCK_THREAD_CPUTIME_ID`, exact to the
/// nanosecond at the call, unlike the tick-updated `/proc` counters).
#[cfg(unix)]
fn thread_cpu_s() -> Option<f64> {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec for the duration of the call.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    (rc == 0).then_some(ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9)
}

/// Elsewhere no thread clock: wall-clock time is used.
#[cfg(not(unix))]
fn thread_cpu_s() -> Option<f64> {
    None
}

fn main() {
    // `cargo bench` passes `--bench`; a number among the arguments is the run count.
    let runs: usize = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(15);
    let axes = std::env::args().any(|a| a == "axes");
    let only: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a.contains('/'))
        .collect();
    let cpu = thread_cpu_s().is_some();
    let clock = if cpu { "thread CPU" } else { "wall-clock" };
    let (name, rows) = if axes {
        ("chain_axes_cpu", ["4-stage", "16-position-improved"])
    } else {
        ("chain_cpu", ["static", "air"])
    };
    for stem in rows {
        for mode in ["equivalent", "physical"] {
            let row = format!("{stem}/{mode}");
            if !only.is_empty() && !only.iter().any(|o| row.contains(o.as_str())) {
                continue;
            }
            let cfg = if axes {
                axes_config(stem, mode)
            } else {
                shipped_config(stem, &[("nav.mode", mode)])
            };
            let mut best = f64::INFINITY;
            for _ in 0..runs {
                let (c0, w0) = (thread_cpu_s(), Instant::now());
                black_box(
                    run(black_box(&cfg), 10.0, &mut NullSink).expect("no self-alignment to fail"),
                );
                let s = match (c0, thread_cpu_s()) {
                    (Some(a), Some(b)) if cpu => b - a,
                    _ => w0.elapsed().as_secs_f64(),
                };
                best = best.min(s);
            }
            println!(
                "{name} {row}: {:.1} ms ({clock}, least of {runs} runs), {:.2} M samples/s",
                best * 1e3,
                cfg.steps() as f64 / best / 1e6
            );
        }
    }
}
