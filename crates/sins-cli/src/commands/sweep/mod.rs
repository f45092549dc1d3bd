//! `sinsrot sweep` and the machinery `reproduce` shares with it.

use crate::args::{Logs, SweepArgs};
use crate::error::{CliError, EXIT_INTERRUPTED};
use crate::exec::{check_limits, finish_logs, interrupted, log_rate, open_logs, Log};
use crate::mcap::Encoding;
use crate::output::{csv, json_text, prepare_dir, row_from_json, row_json, write_atomic, Existing};
use crate::table1::{table1_markdown, table1_text, Table1Row, PAPER_TABLE1};
use rayon::prelude::*;
use serde_json::{json, Value};
use sins_core::analytic::RunSink;
use sins_core::batch::{simulate_all, Job, Options, PredictionCache};
use sins_core::row::{varied_columns, Cell, Row, PARAMETER_COLUMNS};
use sins_core::scenario::{Scenario, Shipped};
use sins_core::sweep::{expand, Base, RunSpec, SweepSpec};
use std::path::Path;

/// How the paper's set-up is read where it leaves a choice open (printed in table1.md).
pub const INTERPRETATIONS: &[&str] = &[
    "Gyro accuracy 1°/h or 0.1°/h is a constant bias of that size on each of the three gyros (positive); no gyro noise.",
    "Accelerometers: constant bias 5e-4 g and first-order Gauss-Markov 5e-4 g (1σ) with τ = 1800 s (the paper gives no τ), scale factor 50 ppm, installation error 4″ on every misalignment entry.",
    "Tilts [1.2°, 1.3°, 1.5°] are the g-s Euler angles α, β, γ of eq. (6); the s-f tilt is zero; the fixed layer is mounted without error.",
    "Modified structure (z gyro and z accelerometer on the fixed layer), continuous rotation at +6°/s, 50 Hz, 1 h, start 110°E 20°N 500 m (air: 5000 m, so that the dive stays above ground).",
    "Land motion: 10 m/s straight and level, heading north. Air motion: the manoeuvre sequence of scenarios/air.toml, every open choice written there.",
    "Equivalent fidelity mode (the paper's model: sensor errors carried into the body frame through the true geometry), vertical channel held at truth, navigation initialised at truth.",
    "Maximum = the signed error of largest magnitude over the hour; `delta` = this run minus its coincident-frame twin (same everything, zero tilts), i.e. what the misalignment itself adds.",
];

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
        Existing::Refuse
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

/// The paper's row labels.
pub fn paper_labels() -> Vec<&'static str> {
    PAPER_TABLE1.iter().map(|(l, _)| *l).collect()
}

/// The interpretations as owned strings.
pub fn interpretations() -> Vec<String> {
    INTERPRETATIONS.iter().map(|s| s.to_string()).collect()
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

/// Refuses to resume into rows made with the other `--analytic` setting: the table would mix
/// rows with and without the `pred_` columns.
fn check_resumed_rows(
    done: &[Option<Row>],
    analytic: bool,
    runs_dir: &Path,
) -> Result<(), CliError> {
    if let Some(row) = done
        .iter()
        .flatten()
        .find(|r| r.has_prediction() != analytic)
    {
        let id = text(row, "run_id");
        let (was, now) = if analytic {
            ("without", "drop --analytic to resume them")
        } else {
            ("with", "add --analytic to resume them")
        };
        return Err(CliError::usage(format!(
            "--analytic: the finished runs in `{}` (e.g. {id}) were made {was} --analytic; {now}, or start over with --force",
            runs_dir.display()
        )));
    }
    Ok(())
}

/// Refuses to resume into rows made with other varied keys (`--vary`): the rows would not
/// have the same columns. (A different value list gives other runs, which are simply run.)
fn check_resumed_vary(
    done: &[Option<Row>],
    runs: &[RunSpec],
    runs_dir: &Path,
) -> Result<(), CliError> {
    let Some(first) = runs.first() else {
        return Ok(());
    };
    let want = sins_core::row::varied_cells(&first.scenario, &first.varied);
    let want: Vec<&str> = want.iter().map(|(k, _)| k.as_str()).collect();
    if let Some(row) = done.iter().flatten().find(|r| varied_columns(r) != want) {
        let list = |k: &[&str]| {
            if k.is_empty() {
                "no key".to_string()
            } else {
                k.join(", ")
            }
        };
        return Err(CliError::usage(format!(
            "--vary: the finished runs in `{}` (e.g. {}) were made varying {}, this sweep varies {}; resume with the same --vary keys, or start over with --force",
            runs_dir.display(),
            text(row, "run_id"),
            list(&varied_columns(row)),
            list(&want)
        )));
    }
    Ok(())
}

/// A finished run's row, if its row file is there and readable (an unreadable one is rerun).
fn finished_row(path: &Path) -> Result<Option<Row>, CliError> {
    if !path.exists() {
        return Ok(None);
    }
    let text =
        sins_core::limits::read_bounded_to_string(path, sins_core::limits::InputKind::ResumeRow)?;
    Ok(serde_json::from_str::<Value>(&text)
        .ok()
        .as_ref()
        .and_then(row_from_json))
}

/// Most runs driven over one truth: enough to amortise it, few enough to keep every core busy.
const MAX_RUNS_PER_TRUTH: usize = 8;

/// Splits the unfinished runs into chunks that share one truth (same trajectory, IMU rate and
/// duration), sized so that `threads` workers all have work. The results do not depend on the
/// chunking: each chain sees the same truth intervals whichever chunk it is in.
fn truth_chunks(runs: &[RunSpec], done: &[Option<Row>], threads: usize) -> Vec<Vec<usize>> {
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
fn chunk(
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
    let Ok(rows) = rows else {
        return Ok(Vec::new());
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

fn number(row: &[(String, Cell)], key: &str) -> f64 {
    row.iter()
        .find(|(k, _)| k == key)
        .and_then(|(_, c)| match c {
            Cell::Number(x) => Some(*x),
            Cell::Integer(i) => Some(*i as f64),
            Cell::Text(_) => None,
        })
        .unwrap_or(f64::NAN)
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

/// The paper's label for a motion.
fn paper_label(motion: &str) -> Option<&'static str> {
    match motion {
        "static" => Some("Static motion"),
        "land" => Some("Land-motion"),
        "air" => Some("Air-motion"),
        _ => None,
    }
}

/// Table-1 rows of a sweep: per run its maximum errors and, as a second row, the part the
/// misalignment adds (`delta_`); with `--analytic` a third, the predicted maxima (`pred_`).
/// Labels name the parameters that vary across the sweep.
pub fn table_rows(res: &SweepResult) -> Vec<Table1Row> {
    // What a sweep can vary: the parameter columns after the run's identity, then the columns
    // of its varied keys.
    let varied = res
        .rows
        .first()
        .map(|r| varied_columns(r))
        .unwrap_or_default();
    let varying: Vec<&str> = PARAMETER_COLUMNS[2..]
        .iter()
        .copied()
        .chain(varied)
        .filter(|k| {
            let first = res.rows.first().map(|r| text(r, k));
            res.rows.iter().any(|r| Some(text(r, k)) != first)
        })
        .collect();
    let mut out = Vec::with_capacity(2 * res.rows.len());
    for row in &res.rows {
        let motion = text(row, "motion");
        let mut label = if varying.is_empty() {
            paper_label(&motion).map_or(motion.clone(), str::to_string)
        } else {
            motion.clone()
        };
        for k in &varying {
            label.push_str(&format!(" {k}={}", text(row, k)));
        }
        let get = |p: &str, q: &str| number(row, &format!("{p}max_{q}"));
        let predicted = row.has_prediction();
        for (prefix, suffix) in [
            ("", ""),
            ("delta_", " (misalignment only)"),
            ("pred_", " (predicted)"),
        ] {
            if prefix == "pred_" && !predicted {
                continue;
            }
            out.push(Table1Row {
                label: format!("{label}{suffix}"),
                max_roll_err_deg: get(prefix, "roll_err_deg"),
                max_pitch_err_deg: get(prefix, "pitch_err_deg"),
                max_heading_err_deg: get(prefix, "heading_err_deg"),
                max_lat_err_deg: get(prefix, "lat_err_deg"),
                max_lon_err_deg: get(prefix, "lon_err_deg"),
            });
        }
    }
    out
}
