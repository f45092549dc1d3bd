//! `sinsrot.sweep`: a `sins_core::sweep::SweepSpec` from Python arguments, expanded by the
//! core, simulated here on threads (GIL released) or handed out as TOML tasks for a cluster.

use crate::convert::{override_pairs, row_dict, value_error, SignalPoll};
use crate::run::check_steps;
use crate::scenario::PyScenario;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyInt};
use sins_core::batch::{simulate, Options, PredictionCache};
use sins_core::row::Row;
use sins_core::scenario::{Scenario, ScenarioError};
use sins_core::sweep::{expand, Base, RunSpec, SweepSpec};
use sins_core::words::Word;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

/// Most Monte Carlo runs per combination (the CLI's `--runs` range).
const MAX_RUNS_PER_COMBINATION: i64 = 10_000;

/// A `ValueError` in the core's words: key, value, what is allowed.
fn not_allowed(key: &str, value: &str, allowed: &str) -> PyErr {
    value_error(ScenarioError::custom(key, value, allowed))
}

/// Triples from lists of three numbers.
fn triples(key: &str, v: Vec<Vec<f64>>) -> PyResult<Vec<[f64; 3]>> {
    v.into_iter()
        .map(|t| {
            <[f64; 3]>::try_from(t.as_slice()).map_err(|_| {
                let shown: Vec<String> = t.iter().map(|x| x.to_string()).collect();
                not_allowed(
                    key,
                    &format!("[{}]", shown.join(", ")),
                    "three angles [x, y, z] in degrees",
                )
            })
        })
        .collect()
}

/// The words of a list argument as the core's enum `T`; an unknown word is a `ValueError`
/// naming `key` and the allowed words.
fn words<T: Word>(key: &str, list: &[String]) -> PyResult<Vec<T>> {
    list.iter()
        .map(|w| {
            sins_core::words::parse::<T>(w)
                .map_err(|e| value_error(ScenarioError::unknown_word(key, &e)))
        })
        .collect()
}

/// An integer argument in [lo, hi].
fn int_in(key: &str, v: &Bound<'_, PyAny>, lo: i64, hi: i64) -> PyResult<i64> {
    let allowed = format!("an integer in [{lo}, {hi}]");
    let i = match v.extract::<i64>() {
        Ok(i) => i,
        Err(_) if v.is_instance_of::<PyInt>() => {
            return Err(not_allowed(key, &v.str()?.to_cow()?, &allowed))
        }
        Err(_) => return Err(PyTypeError::new_err(format!("{key}: expected an integer"))),
    };
    if i < lo || i > hi {
        return Err(not_allowed(key, &i.to_string(), &allowed));
    }
    Ok(i)
}

/// The planned runs of a sweep, in expansion order (from `plan_sweep`).
#[pyclass(module = "sinsrot._core", frozen)]
pub struct SweepPlan {
    runs: Vec<RunSpec>,
}

/// Expands a sweep in the core (`sins_core::sweep::expand`) after the checks the CLI makes on
/// its flags; see `sinsrot.sweep` for the arguments and their units.
#[pyfunction]
#[pyo3(signature = (
    *, gyro, tilt, tilt_sf, motion, rate_dps, duration_s, runs, seed, overrides,
    mode, structure, imu_rate_hz, scenario
))]
#[allow(clippy::too_many_arguments)]
pub fn plan_sweep(
    gyro: Vec<f64>,
    tilt: Vec<Vec<f64>>,
    tilt_sf: Vec<Vec<f64>>,
    motion: Vec<String>,
    rate_dps: Vec<f64>,
    duration_s: Option<f64>,
    runs: &Bound<'_, PyAny>,
    seed: &Bound<'_, PyAny>,
    overrides: Option<&Bound<'_, PyAny>>,
    mode: Vec<String>,
    structure: Vec<String>,
    imu_rate_hz: Option<f64>,
    scenario: Option<PyRef<'_, PyScenario>>,
) -> PyResult<SweepPlan> {
    // The gyro grades' range is checked by the core's `expand`.
    let tilt_gs_deg = triples("tilt", tilt)?;
    let tilt_sf_deg = triples("tilt_sf", tilt_sf)?;
    let modes = words("mode", &mode)?;
    let structures = words("structure", &structure)?;
    let runs = int_in("runs", runs, 1, MAX_RUNS_PER_COMBINATION)? as u32;
    let seed = int_in("seed", seed, 0, i64::MAX)? as u64;
    let base = match scenario {
        Some(s) => Base::Scenario {
            label: s.effective_label(),
            scenario: Box::new(s.inner.clone()),
        },
        None if motion.is_empty() => {
            return Err(not_allowed(
                "motion",
                "()",
                "one or more of the shipped scenarios: static, land, air",
            ))
        }
        None => Base::Motions(words("motion", &motion)?),
    };
    let spec = SweepSpec {
        base,
        gyro_dph: gyro,
        tilt_gs_deg,
        tilt_sf_deg,
        rate_dps,
        modes,
        structures,
        runs,
        seed,
        duration_s,
        imu_rate_hz,
        overrides: override_pairs(overrides)?,
    };
    // The core refuses a sweep beyond the run limit before expanding it.
    let planned = expand(&spec).map_err(value_error)?;
    for r in &planned {
        check_steps(&r.scenario)?;
    }
    Ok(SweepPlan { runs: planned })
}

/// One finished run: its index in the plan and its row (or the stop).
type Finished = (usize, Result<Row, sins_core::sim::Interrupted>);

#[pymethods]
impl SweepPlan {
    fn __len__(&self) -> usize {
        self.runs.len()
    }

    /// The run ids, in expansion order.
    fn run_ids(&self) -> Vec<String> {
        self.runs.iter().map(|r| r.run_id.clone()).collect()
    }

    /// One task per run for a cluster: (run TOML, twin TOML, run id, motion), the resolved
    /// scenarios that `simulate_row_toml` rebuilds the run from.
    fn tasks(&self) -> Vec<(String, String, String, String)> {
        self.runs
            .iter()
            .map(|r| {
                (
                    r.scenario.to_toml(),
                    r.twin.to_toml(),
                    r.run_id.clone(),
                    r.motion.clone(),
                )
            })
            .collect()
    }

    /// Simulates every run with its twin on `jobs` threads (default: all cores) with the GIL
    /// released; rows in expansion order. With `analytic`, every row gains the `pred_`
    /// columns; Monte Carlo runs of one combination share one prediction (the threads share
    /// a `sins_core::batch::PredictionCache`). Ctrl-C stops every thread (KeyboardInterrupt).
    #[pyo3(signature = (jobs = None, analytic = false))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        jobs: Option<usize>,
        analytic: bool,
    ) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let n = self.runs.len();
        if n == 0 {
            return Ok(Vec::new());
        }
        if jobs == Some(0) {
            return Err(not_allowed(
                "jobs",
                "0",
                "an integer >= 1 (or None: all cores)",
            ));
        }
        let threads = jobs
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |p| p.get()))
            .clamp(1, n);
        let poll = SignalPoll::new(py)?;
        let runs = &self.runs;
        let cache = PredictionCache::new();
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
                        Ok((_, Err(_))) => {}
                        Err(mpsc::RecvTimeoutError::Timeout) => {}
                        Err(mpsc::RecvTimeoutError::Disconnected) => break,
                    }
                    poll.poll();
                }
            });
            rows
        });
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
/// `analytic`); the GIL is released meanwhile. This is the task a cluster worker runs: the
/// row equals that of a local sweep.
#[pyfunction]
#[pyo3(signature = (run_toml, twin_toml, run_id, motion, analytic = false))]
pub fn simulate_row_toml<'py>(
    py: Python<'py>,
    run_toml: &str,
    twin_toml: &str,
    run_id: String,
    motion: String,
    analytic: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let scenario = Scenario::from_toml_str(run_toml).map_err(value_error)?;
    let twin = Scenario::from_toml_str(twin_toml).map_err(value_error)?;
    check_steps(&scenario)?;
    check_steps(&twin)?;
    let spec = RunSpec {
        run_id,
        motion,
        scenario,
        twin,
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
        .map_err(|_| poll.take_error())?;
    row_dict(py, &row)
}
