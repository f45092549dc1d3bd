//! `sinsrot.sweep`: a `sins_core::sweep::SweepSpec` from Python arguments, expanded by the
//! core, simulated here on threads (GIL released) or handed out as TOML tasks for a cluster.

use crate::args::{self, read_key, read_word};
use crate::convert::{override_pairs, row_dict, run_error, toml_literal, SignalPoll};
use crate::error::{not_allowed, scenario_error, type_name};
use crate::run::check_steps;
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use sins_core::batch::{simulate, Options, PredictionCache};
use sins_core::row::Row;
use sins_core::scenario::{float_literal, Scenario, ScenarioError, Shipped};
use sins_core::sweep::{expand, Axis, Base, RunSpec, SweepError, SweepSpec};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

/// Most Monte Carlo runs per combination (the CLI's `--runs` range).
const MAX_RUNS_PER_COMBINATION: i64 = sins_core::limits::MAX_RUNS_PER_COMBINATION as i64;

/// Angle triples, °, for the scenario key `key`, each read by the scenario reader (which
/// checks their length and range) and taken back with `get`.
fn triples(
    key: &str,
    lists: Vec<Vec<f64>>,
    get: fn(&Scenario) -> [f64; 3],
) -> PyResult<Vec<[f64; 3]>> {
    lists
        .iter()
        .map(|t| {
            let items: Vec<String> = t.iter().map(|x| float_literal(*x)).collect();
            read_key(key, &format!("[{}]", items.join(", ")), get)
        })
        .collect()
}

/// The varied axes from `vary`: a dict `{key: [values]}` (or `(key, values)` pairs), each
/// value written as a TOML literal by the override conversion; `None` gives none. A single
/// value that is not a list or tuple is refused (a list value goes inside a list:
/// `{"imu.accel.bias_ug": [[10, 10, 10]]}`).
fn vary_axes(vary: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<Axis>> {
    let Some(items) = crate::convert::items_of(vary)? else {
        return Ok(Vec::new());
    };
    let mut axes = Vec::new();
    for item in items.try_iter()? {
        let (k, values): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item?
            .extract()
            .map_err(|_| PyTypeError::new_err("vary: expected a dict {\"key.path\": [values]}"))?;
        let key: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "vary: keys are dotted key paths (str), not {}",
                type_name(&k)
            ))
        })?;
        if !(values.is_instance_of::<PyList>() || values.is_instance_of::<PyTuple>()) {
            return Err(PyTypeError::new_err(format!(
                "vary: the values of `{key}` must be a list or tuple of values, not {}",
                type_name(&values)
            )));
        }
        let values = values
            .try_iter()?
            .map(|v| toml_literal(&key, &v?))
            .collect::<PyResult<Vec<_>>>()?;
        axes.push(Axis { key, values });
    }
    Ok(axes)
}

/// The planned runs of a sweep, in expansion order (from `plan_sweep`), and how to run them.
#[pyclass(module = "sinsrot._core", frozen)]
pub struct SweepPlan {
    runs: Vec<RunSpec>,
    /// Local threads; None: all cores.
    jobs: Option<usize>,
    /// Whether every row gains the `pred_` columns.
    analytic: bool,
}

/// Checks and converts every argument of `sinsrot.sweep` (see it for their meaning and
/// units) and expands the sweep in the core (`sins_core::sweep::expand`).
#[pyfunction]
#[pyo3(signature = (
    *, gyro, tilt, tilt_sf, motion, rate_dps, duration_s, runs, seed, overrides,
    mode, structure, imu_rate_hz, scenario, jobs = None, analytic = None, vary = None,
    scheme = None, yes = false
))]
#[allow(clippy::too_many_arguments)]
pub fn plan_sweep(
    gyro: Option<&Bound<'_, PyAny>>,
    tilt: Option<&Bound<'_, PyAny>>,
    tilt_sf: Option<&Bound<'_, PyAny>>,
    motion: Option<&Bound<'_, PyAny>>,
    rate_dps: Option<&Bound<'_, PyAny>>,
    duration_s: Option<&Bound<'_, PyAny>>,
    runs: &Bound<'_, PyAny>,
    seed: &Bound<'_, PyAny>,
    overrides: Option<&Bound<'_, PyAny>>,
    mode: Option<&Bound<'_, PyAny>>,
    structure: Option<&Bound<'_, PyAny>>,
    imu_rate_hz: Option<&Bound<'_, PyAny>>,
    scenario: Option<&Bound<'_, PyAny>>,
    jobs: Option<&Bound<'_, PyAny>>,
    analytic: Option<&Bound<'_, PyAny>>,
    vary: Option<&Bound<'_, PyAny>>,
    scheme: Option<&Bound<'_, PyAny>>,
    yes: bool,
) -> PyResult<SweepPlan> {
    let analytic = args::flag("analytic", analytic)?;
    let motion = args::words("motion", motion)?;
    let base = match scenario {
        Some(s) => {
            let s = args::scenario(s, "scenario: expected")?;
            if motion != Shipped::WORDS {
                return Err(PyValueError::new_err(
                    "pass either motion (shipped scenarios) or scenario, not both",
                ));
            }
            Base::Scenario {
                label: s.effective_label(),
                scenario: Box::new(s.inner.clone()),
            }
        }
        None if motion.is_empty() => {
            return Err(not_allowed(
                "motion",
                "()",
                "one or more of the shipped scenarios: static, land, air",
            ))
        }
        None => Base::Motions(
            motion
                .iter()
                .map(|w| {
                    w.parse::<Shipped>()
                        .map_err(|e| scenario_error(ScenarioError::unknown_word("motion", &e)))
                })
                .collect::<PyResult<Vec<_>>>()?,
        ),
    };
    // The gyro grades' range is checked by the core's `expand`.
    let gyro_dph = args::numbers("gyro", "°/h", gyro)?;
    let tilt_gs_deg = triples(
        "turntable.tilt_gs_deg",
        args::angle_lists("tilt", tilt)?,
        |s| s.turntable.tilt_gs_deg,
    )?;
    let tilt_sf_deg = triples(
        "turntable.tilt_sf_deg",
        args::angle_lists("tilt_sf", tilt_sf)?,
        |s| s.turntable.tilt_sf_deg,
    )?;
    let rate_dps = args::numbers("rate_dps", "°/s", rate_dps)?;
    let duration_s = args::optional_number("duration_s", "s", duration_s)?;
    let runs = args::integer(
        "runs",
        runs,
        1,
        MAX_RUNS_PER_COMBINATION,
        &format!("an integer in [1, {MAX_RUNS_PER_COMBINATION}]"),
    )? as u32;
    let seed = args::integer(
        "seed",
        seed,
        0,
        i64::MAX,
        &format!("an integer in [0, {}]", i64::MAX),
    )? as u64;
    let modes = args::words("mode", mode)?
        .iter()
        .map(|m| read_word("nav.mode", m, |s| s.nav.mode))
        .collect::<PyResult<Vec<_>>>()?;
    let structures = args::words("structure", structure)?
        .iter()
        .map(|w| read_word("turntable.structure", w, |s| s.turntable.structure))
        .collect::<PyResult<Vec<_>>>()?;
    let schemes = args::words("scheme", scheme)?
        .iter()
        .map(|w| {
            w.parse::<sins_core::SchemePreset>()
                .map_err(|e| PyValueError::new_err(format!("scheme: {e}")))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let imu_rate_hz = args::optional_number("imu_rate_hz", "Hz", imu_rate_hz)?;
    let jobs = match jobs {
        None => None,
        Some(j) => Some(args::integer(
            "jobs",
            j,
            1,
            i64::MAX,
            "an integer >= 1 (or None: all cores)",
        )? as usize),
    };
    let spec = SweepSpec {
        base,
        gyro_dph,
        tilt_gs_deg,
        tilt_sf_deg,
        rate_dps,
        modes,
        structures,
        schemes,
        runs,
        seed,
        duration_s,
        imu_rate_hz,
        overrides: override_pairs(overrides)?,
        vary: vary_axes(vary)?,
    };
    // The core refuses a sweep beyond the run limit before expanding it.
    let planned = expand(&spec).map_err(|e| match e {
        SweepError::Scenario(e) => scenario_error(e),
        too_many @ SweepError::TooManyRuns { .. } => PyValueError::new_err(too_many.to_string()),
    })?;
    for r in &planned {
        check_steps(&r.scenario)?;
    }
    crate::error::check_work(
        "sweep()",
        planned.len(),
        planned.iter().map(|r| r.scenario.duration_s).sum(),
        yes,
    )?;
    Ok(SweepPlan {
        runs: planned,
        jobs,
        analytic,
    })
}

/// One finished run: its index in the plan and its row (or the stop).
type Finished = (usize, Result<Row, sins_core::RunError>);

#[pymethods]
impl SweepPlan {
    fn __len__(&self) -> usize {
        self.runs.len()
    }

    /// The run ids, in expansion order.
    fn run_ids(&self) -> Vec<String> {
        self.runs.iter().map(|r| r.run_id.clone()).collect()
    }

    /// Whether every row gains the `pred_` columns.
    #[getter]
    fn analytic(&self) -> bool {
        self.analytic
    }

    /// One task per run for a cluster: (run TOML, twin TOML, run id, motion, analytic,
    /// varied keys), the arguments of `simulate_row_toml` that rebuild the run from its
    /// resolved scenarios.
    #[allow(clippy::type_complexity)]
    fn tasks(&self) -> Vec<(String, String, String, String, bool, Vec<String>)> {
        self.runs
            .iter()
            .map(|r| {
                (
                    r.scenario.to_toml(),
                    r.twin.to_toml(),
                    r.run_id.clone(),
                    r.motion.clone(),
                    self.analytic,
                    r.varied.clone(),
                )
            })
            .collect()
    }

    /// Simulates every run with its twin on the plan's `jobs` threads (default: all cores)
    /// with the GIL released; rows in expansion order. With `analytic`, every row gains the
    /// `pred_` columns; Monte Carlo runs of one combination share one prediction (the
    /// threads share a `sins_core::batch::PredictionCache`). Ctrl-C stops every thread
    /// (KeyboardInterrupt).
    fn run<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let n = self.runs.len();
        if n == 0 {
            return Ok(Vec::new());
        }
        let analytic = self.analytic;
        let threads = self
            .jobs
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |p| p.get()))
            .clamp(1, n);
        let poll = SignalPoll::new(py)?;
        let runs = &self.runs;
        let cache = PredictionCache::new();
        // The first run whose self-alignment failed, which fails the sweep.
        let mut failed: Option<(usize, sins_core::RunError)> = None;
        let rows = py.detach(|| {
            let next = AtomicUsize::new(0);
            let mut rows: Vec<Option<Row>> = vec![None; n];
            let (tx, rx) = mpsc::channel::<Finished>();
            std::thread::scope(|s| {
                for _ in 0..threads {
                    let tx = tx.clone();
                    let (next, poll, cache) = (&next, &poll, &cache);
                    s.spawn(move || loop {
                        if poll.stopped() {
                            break;
                        }
                        let i = next.fetch_add(1, Ordering::SeqCst);
                        if i >= n {
                            break;
                        }
                        let options = Options {
                            analytic,
                            cache: Some(cache),
                        };
                        let r = simulate(&runs[i], &options, &|| poll.stopped());
                        if tx.send((i, r)).is_err() {
                            break;
                        }
                    });
                }
                drop(tx);
                // This thread looks for Ctrl-C while the workers run.
                loop {
                    match rx.recv_timeout(Duration::from_millis(20)) {
                        Ok((i, Ok(row))) => rows[i] = Some(row),
                        Ok((i, Err(e @ sins_core::RunError::Align { .. }))) => {
                            failed = failed.or(Some((i, e)));
                        }
                        Ok((_, Err(_))) => {}
                        Err(mpsc::RecvTimeoutError::Timeout) => {}
                        Err(mpsc::RecvTimeoutError::Disconnected) => break,
                    }
                    poll.poll();
                }
            });
            rows
        });
        if let Some((i, e)) = failed {
            return Err(PyRuntimeError::new_err(format!(
                "run {}: {e}",
                self.runs[i].run_id
            )));
        }
        if poll.stopped() {
            return Err(poll.take_error());
        }
        rows.into_iter()
            .map(|r| match r {
                Some(row) => row_dict(py, &row),
                None => Err(PyValueError::new_err("a sweep run did not finish")),
            })
            .collect()
    }
}

/// Simulates one sweep run and its twin, rebuilt from their resolved TOML texts (as
/// `SweepPlan.tasks()` gives them), and returns its summary row (with the `pred_` columns if
/// `analytic`, and the columns of the `varied` keys); the GIL is released meanwhile. This is the task a cluster worker runs: the
/// row equals that of a local sweep.
#[pyfunction]
#[pyo3(signature = (run_toml, twin_toml, run_id, motion, analytic = false, varied = Vec::new()))]
pub fn simulate_row_toml<'py>(
    py: Python<'py>,
    run_toml: &str,
    twin_toml: &str,
    run_id: String,
    motion: String,
    analytic: bool,
    varied: Vec<String>,
) -> PyResult<Bound<'py, PyDict>> {
    let scenario = Scenario::from_toml_str(run_toml).map_err(scenario_error)?;
    let twin = Scenario::from_toml_str(twin_toml).map_err(scenario_error)?;
    check_steps(&scenario)?;
    check_steps(&twin)?;
    let spec = RunSpec {
        run_id,
        motion,
        scenario,
        twin,
        varied,
    };
    let poll = SignalPoll::new(py)?;
    let row = py
        .detach(|| {
            let options = Options {
                analytic,
                cache: None,
            };
            simulate(&spec, &options, &|| poll.poll())
        })
        .map_err(|e| run_error(e, &poll))?;
    row_dict(py, &row)
}
