//! The sweep's unit of work: runs that share one truth, simulated in lockstep over it on one
//! worker, each run's row file written as it finishes.

use super::SweepOptions;
use crate::error::CliError;
use crate::exec::{finish_logs, interrupted, log_rate, open_logs, Log};
use crate::output::{json_text, row_json, write_atomic};
use sins_core::analytic::RunSink;
use sins_core::batch::{simulate_all, Job, Options, PredictionCache};
use sins_core::row::Row;
use sins_core::scenario::Scenario;
use sins_core::sweep::RunSpec;
use sins_core::RunError;
use std::path::Path;

/// Most runs driven over one truth: enough to amortise it, few enough to keep every core busy.
const MAX_RUNS_PER_TRUTH: usize = 8;

/// Splits the unfinished runs into chunks that share one truth (same trajectory, IMU rate and
/// duration), sized so that `threads` workers all have work. The results do not depend on the
/// chunking: each chain sees the same truth intervals whichever chunk it is in.
pub(super) fn truth_chunks(
    runs: &[RunSpec],
    done: &[Option<Row>],
    threads: usize,
) -> Vec<Vec<usize>> {
    let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
    for (i, r) in runs.iter().enumerate() {
        if done[i].is_some() {
            continue;
        }
        let c = r.scenario.to_sim_config();
        let key = format!("{:?}|{}|{}", c.trajectory, c.imu.rate_hz, c.duration_s);
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(i),
            None => groups.push((key, vec![i])),
        }
    }
    let mut chunks = Vec::new();
    for (_, members) in groups {
        let size = members
            .len()
            .div_ceil(threads.max(1))
            .clamp(1, MAX_RUNS_PER_TRUTH);
        chunks.extend(members.chunks(size).map(<[usize]>::to_vec));
    }
    chunks
}

/// Simulates a chunk of runs and their twins in lockstep over one truth (twins shared by
/// several runs are simulated once) and writes each run's row file. With `--analytic` the
/// runs' predictions go over the same truth, one per prediction key (Monte Carlo runs of one
/// combination share it), unless `cache` has it and no log needs its samples. An
/// interrupted chunk returns no rows.
pub(super) fn chunk(
    indices: &[usize],
    runs: &[RunSpec],
    runs_dir: &Path,
    o: &SweepOptions<'_>,
    cache: &PredictionCache,
) -> Result<Vec<(usize, Row)>, CliError> {
    if interrupted() {
        return Ok(Vec::new());
    }
    let logs: Vec<Option<Log<'_>>> = indices
        .iter()
        .map(|&i| {
            let r = &runs[i];
            let logged = o.mcap && o.log_only_seed.is_none_or(|s| r.scenario.seed == s);
            logged.then(|| Log {
                path: runs_dir.join(format!("{}.mcap", r.run_id)),
                scenario: &r.scenario,
                name: r.run_id.clone(),
                analytic: o.analytic,
            })
        })
        .collect();
    let mut sinks = open_logs(&logs, o.imu_full_rate)?;
    let scenarios: Vec<&Scenario> = indices.iter().map(|&i| &runs[i].scenario).collect();
    let rate = log_rate(&scenarios, o.log_rate_hz, o.imu_full_rate);
    let options = Options {
        analytic: o.analytic,
        cache: Some(cache),
    };
    let rows = {
        let mut jobs: Vec<Job<'_>> = indices
            .iter()
            .zip(sinks.iter_mut())
            .map(|(&i, sink)| Job {
                run: &runs[i],
                sink: sink.as_mut().map(|s| s as &mut dyn RunSink),
            })
            .collect();
        simulate_all(&mut jobs, &options, rate, &interrupted)
    };
    // After Ctrl-C: dropping the logs removes their temporary files.
    let rows = match rows {
        Ok(rows) => rows,
        Err(RunError::Interrupted(_)) => return Ok(Vec::new()),
        // A run whose self-alignment failed fails the sweep, as a row that cannot be
        // written does: the rows finished so far stay for `--resume`.
        Err(e @ RunError::Align { run, .. }) => {
            let id = indices.get(run).map_or("?", |&i| runs[i].run_id.as_str());
            return Err(CliError::failure(format!("run {id}: {e}")));
        }
    };
    finish_logs(sinks)?;
    let mut out = Vec::with_capacity(indices.len());
    for (&i, row) in indices.iter().zip(rows) {
        write_atomic(
            &runs_dir.join(format!("{}.json", runs[i].run_id)),
            json_text(&row_json(&row)).as_bytes(),
        )?;
        out.push((i, row));
    }
    Ok(out)
}
