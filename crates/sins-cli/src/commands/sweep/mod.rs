//! `sinsrot sweep` and the machinery `reproduce` shares with it.

use crate::args::{Logs, SweepArgs};
use crate::error::{CliError, EXIT_INTERRUPTED};
use crate::exec::{check_limits, interrupted};
use crate::mcap::Encoding;
use crate::output::{csv, json_text, prepare_dir, row_json, write_atomic, Existing};
use crate::table1::{table1_markdown, table1_text};
use rayon::prelude::*;
use serde_json::{json, Value};
use sins_core::batch::{Options, PredictionCache};
use sins_core::row::{Cell, Row};
use sins_core::scenario::{Scenario, Shipped};
use sins_core::sweep::{expand, Base, RunSpec, SweepSpec};
use std::path::Path;

mod chunks;
mod resume;
mod table;

use chunks::{chunk, truth_chunks};
use resume::{check_resumed_rows, check_resumed_vary, finished_row};
pub use table::{interpretations, paper_labels, table_rows, INTERPRETATIONS};

/// The sweep's specification from the command line (empty lists keep the scenario's values;
/// with no flags the shipped scenarios are the paper's §3.2 set-up).
fn spec_from_args(a: &SweepArgs) -> Result<SweepSpec, CliError> {
    let base = match &a.scenario {
        Some(path) => {
            let scenario = Scenario::from_file(path)?;
            let label = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| scenario.name.clone());
            Base::Scenario {
                label,
                scenario: Box::new(scenario),
            }
        }
        None if a.motion.is_empty() => Base::Motions(Shipped::ALL.to_vec()),
        None => Base::Motions(a.motion.clone()),
    };
    Ok(SweepSpec {
        base,
        gyro_dph: a.gyro.clone(),
        tilt_gs_deg: a.tilt.clone(),
        tilt_sf_deg: a.tilt_sf.clone(),
        rate_dps: a.rate.clone(),
        modes: a.mode.clone(),
        structures: a.structure.clone(),
        schemes: a.scheme.clone(),
        runs: a.runs,
        seed: a.seed,
        duration_s: a.duration,
        imu_rate_hz: a.imu_rate,
        overrides: {
            let mut o = crate::exec::scheme_flag_overrides(None, a.scheme_file.as_deref())?;
            o.extend(a.set.iter().cloned());
            o
        },
        vary: a.vary.clone(),
    })
}

/// What a sweep wrote, for `reproduce`.
pub struct SweepResult {
    /// The runs, in expansion order.
    pub runs: Vec<RunSpec>,
    /// Their summary rows, in the same order.
    pub rows: Vec<Row>,
}

/// Options of one sweep execution.
pub struct SweepOptions<'a> {
    /// Output directory.
    pub out: &'a Path,
    /// How to treat an existing output directory.
    pub existing: Existing,
    /// Threads (None: all cores).
    pub jobs: Option<u16>,
    /// MCAP log rate, Hz (`None`: the default, see [`crate::exec::effective_log_rate`]).
    pub log_rate_hz: Option<f64>,
    /// Log every IMU sample.
    pub imu_full_rate: bool,
    /// Write MCAP files of the runs.
    pub mcap: bool,
    /// With `mcap`: log only the runs of this seed (`Some(first seed)`: the first Monte
    /// Carlo run of each combination), or every run (`None`).
    pub log_only_seed: Option<u64>,
    /// Predict every run with the analytic model (`pred_` columns, `/analytic` channels).
    pub analytic: bool,
    /// How the MCAP messages are encoded.
    pub encoding: Encoding,
}

/// `sinsrot sweep`: returns the exit status.
pub fn sweep(a: &SweepArgs) -> Result<i32, CliError> {
    let spec = spec_from_args(a)?;
    let existing = if a.resume {
        Existing::Resume
    } else if a.force {
        Existing::Overwrite
    } else {
        Existing::RefuseResumable
    };
    let opts = SweepOptions {
        out: &a.out,
        existing,
        jobs: a.jobs,
        log_rate_hz: a.log.log_rate_hz,
        imu_full_rate: a.log.imu_full_rate,
        mcap: !a.log.no_mcap && a.logs != Logs::None,
        log_only_seed: (a.logs == Logs::First).then_some(spec.seed),
        analytic: a.analytic,
        encoding: a.log.mcap_encoding,
    };
    let runs = plan(&spec, &opts)?;
    let announce = |todo: &[&RunSpec]| announce_sweep(todo, &opts, a.yes);
    let Some(result) = execute_runs(&spec, runs, &opts, Some(&announce))? else {
        return Ok(EXIT_INTERRUPTED);
    };
    let table = table_rows(&result);
    write_atomic(
        &a.out.join("table1.md"),
        table1_markdown(&table, &paper_labels(), &interpretations()).as_bytes(),
    )?;
    crate::output::print(&table1_text(&table))?;
    Ok(0)
}

/// The runs of a sweep, each checked against the run limits (and the log's encoding against
/// what the writer writes, so a refused flag leaves nothing behind).
pub fn plan(spec: &SweepSpec, o: &SweepOptions<'_>) -> Result<Vec<RunSpec>, CliError> {
    o.encoding.check()?;
    let runs = expand(spec).map_err(|e| CliError::usage(e.to_string()))?;
    for r in &runs {
        check_limits(&r.scenario, o.log_rate_hz)?;
    }
    Ok(runs)
}

/// Announces the sweep's runs to do, their run-hours and the estimated wall time
/// (calibrated on a slice of the first with its twin, see [`crate::work`]); above the
/// thresholds it needs `yes`.
pub fn announce_sweep(runs: &[&RunSpec], o: &SweepOptions<'_>, yes: bool) -> Result<(), CliError> {
    let Some(&first) = runs.first() else {
        return Ok(());
    };
    let options = Options {
        analytic: o.analytic,
        cache: None,
    };
    let (wall_per_sim_s, slice_s) = crate::work::calibrate(first.scenario.duration_s, &|s| {
        let mut r = first.clone();
        r.scenario.duration_s = s;
        r.twin.duration_s = s;
        let _ = sins_core::batch::simulate(&r, &options, &interrupted);
    });
    let work = crate::work::Work {
        what: "sweep",
        runs: runs.len(),
        run_s: runs.iter().map(|r| r.scenario.duration_s).sum(),
        wall_per_sim_s,
        slice_s,
        threads: o.jobs.map_or_else(rayon::current_num_threads, usize::from),
    };
    crate::work::announce(&work, yes)
}

/// Expands and runs a sweep, writing `summary.csv`, `summary.json` and `runs/`; `Ok(None)`
/// after Ctrl-C (finished runs keep their files; nothing that looks complete is written).
pub fn execute(spec: &SweepSpec, o: &SweepOptions<'_>) -> Result<Option<SweepResult>, CliError> {
    execute_runs(spec, plan(spec, o)?, o, None)
}

/// The announcement of a sweep's runs to do, which may refuse them ([`announce_sweep`]).
pub type Announce<'a> = &'a dyn Fn(&[&RunSpec]) -> Result<(), CliError>;

/// [`execute`] of the runs [`plan`] gave; `announce` (if any) is called before anything is
/// written, or with `--resume` once the finished runs are read back and checked, with the
/// runs still to do.
pub fn execute_runs(
    spec: &SweepSpec,
    runs: Vec<RunSpec>,
    o: &SweepOptions<'_>,
    announce: Option<Announce<'_>>,
) -> Result<Option<SweepResult>, CliError> {
    if let (Some(f), false) = (announce, o.existing == Existing::Resume) {
        f(&runs.iter().collect::<Vec<_>>())?;
    }
    prepare_dir(o.out, o.existing)?;
    let runs_dir = o.out.join("runs");
    std::fs::create_dir_all(&runs_dir).map_err(|e| CliError::write(&runs_dir, &e))?;

    let pool = crate::exec::worker_pool(o.jobs)?;
    // Finished runs of an earlier, interrupted sweep are read back.
    let mut done: Vec<Option<Row>> = vec![None; runs.len()];
    if o.existing == Existing::Resume {
        for (slot, r) in done.iter_mut().zip(&runs) {
            *slot = finished_row(&runs_dir.join(format!("{}.json", r.run_id)))?;
        }
        check_resumed_rows(&done, o.analytic, &runs_dir)?;
        check_resumed_vary(&done, &runs, &runs_dir)?;
        if let Some(f) = announce {
            let todo: Vec<&RunSpec> = runs
                .iter()
                .zip(&done)
                .filter(|(_, d)| d.is_none())
                .map(|(r, _)| r)
                .collect();
            f(&todo)?;
        }
    }
    let bar = crate::work::Progress::new(
        "sweep",
        runs.len() as u64,
        done.iter().filter(|d| d.is_some()).count() as u64,
    );
    let chunks = truth_chunks(&runs, &done, pool.current_num_threads());
    let cache = PredictionCache::new();
    let results: Vec<Result<Vec<(usize, Row)>, CliError>> = pool.install(|| {
        chunks
            .par_iter()
            .map(|c| {
                let out = chunk(c, &runs, &runs_dir, o, &cache);
                bar.inc(c.len() as u64);
                out
            })
            .collect()
    });
    bar.finish();
    for r in results {
        for (i, row) in r? {
            done[i] = Some(row);
        }
    }
    let unfinished = done.iter().filter(|d| d.is_none()).count();
    let rows: Vec<Row> = done.into_iter().flatten().collect();
    if unfinished > 0 || interrupted() {
        eprintln!(
            "interrupted: {} of {} runs finished (their rows and logs are in {}); run the same command with --resume to finish",
            rows.len(),
            runs.len(),
            runs_dir.display()
        );
        return Ok(None);
    }
    if o.analytic {
        // Said once, after the work: how many predictions are past the linear regime (the
        // note of the largest).
        let eps: Vec<f64> = rows
            .iter()
            .map(|r| sins_core::analytic::largest_predicted_angle_rad(|k| r.number(k)))
            .filter(|e| sins_core::analytic::outside_linear_regime(*e).is_some())
            .collect();
        if let Some(note) = sins_core::analytic::outside_linear_regime(
            eps.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ) {
            eprintln!(
                "sinsrot: note: {} of {} runs: {note}",
                eps.len(),
                rows.len()
            );
        }
    }
    write_atomic(&o.out.join("summary.csv"), csv(&rows).as_bytes())?;
    let doc = json!({
        "runs": rows.iter().map(|r| row_json(r)).collect::<Vec<Value>>(),
        "sweep": sweep_json(spec, o.analytic),
    });
    write_atomic(&o.out.join("summary.json"), json_text(&doc).as_bytes())?;
    Ok(Some(SweepResult { runs, rows }))
}

/// The sweep's own parameters for `summary.json`.
fn sweep_json(spec: &SweepSpec, analytic: bool) -> Value {
    let base = match &spec.base {
        Base::Motions(m) => json!({ "motions": m }),
        Base::Scenario { label, .. } => json!({ "scenario": label }),
    };
    let mut doc = json!({
        "base": base,
        "gyro_dph": spec.gyro_dph,
        "tilt_gs_deg": spec.tilt_gs_deg,
        "tilt_sf_deg": spec.tilt_sf_deg,
        "rate_dps": spec.rate_dps,
        "modes": spec.modes.iter().map(|m| m.as_str()).collect::<Vec<_>>(),
        "structures": spec.structures.iter().map(|m| m.as_str()).collect::<Vec<_>>(),
        "schemes": spec.schemes.iter().map(|m| m.as_str()).collect::<Vec<_>>(),
        "runs": spec.runs,
        "seed": spec.seed,
        "duration_s": spec.duration_s,
        "imu_rate_hz": spec.imu_rate_hz,
        "overrides": spec.overrides,
        "analytic": analytic,
        "version": env!("CARGO_PKG_VERSION"),
    });
    // Only a sweep that varies keys says so: the others keep their summary.json as it was.
    if !spec.vary.is_empty() {
        doc["vary"] = spec
            .vary
            .iter()
            .map(|a| json!({ "key": a.key, "values": a.values }))
            .collect();
    }
    doc
}

fn text(row: &[(String, Cell)], key: &str) -> String {
    row.iter()
        .find(|(k, _)| k == key)
        .map(|(_, c)| match c {
            Cell::Text(s) => s.clone(),
            other => other.to_csv(),
        })
        .unwrap_or_default()
}
