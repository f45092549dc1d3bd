//! `sinsrot.run`: one scenario, its summary row and its logged series (and, with `analytic`,
//! its analytic prediction over the same truth); `sinsrot.predict`: the prediction alone.

use crate::args;
use crate::convert::{row_dict, run_error, SignalPoll, MAX_LOGGED_PER_RUN};
use numpy::PyArray1;
use pyo3::exceptions::{PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sins_core::analytic::{Prediction, PredictionSample};
use sins_core::frames::{Vec3, N};
use sins_core::row::{prediction_cells, Row};
use sins_core::scenario::Scenario;
use sins_core::N_QUANTITIES;
use sins_core::{log_decimation, Euler, Position, Sample, SimConfig};
use sins_core::{predict as core_predict, run_until, run_with_prediction};
use std::ffi::CString;

/// Radians to degrees, as the CLI's MCAP writer converts (so the series equal its fields).
const TO_DEG: f64 = 180.0 / std::f64::consts::PI;

/// Names of the series, in column order: time, the error quantities of
/// `sins_core::QUANTITIES`, truth, navigation, turntable.
pub fn series_names() -> Vec<String> {
    let mut names = vec!["time_s".to_string()];
    names.extend(sins_core::field_names());
    for who in ["truth", "nav"] {
        for col in [
            "lat_deg",
            "lon_deg",
            "height_m",
            "roll_deg",
            "pitch_deg",
            "heading_deg",
            "vel_east_mps",
            "vel_north_mps",
            "vel_up_mps",
        ] {
            names.push(format!("{who}_{col}"));
        }
    }
    names.extend(
        [
            "table_angle_deg",
            "table_rate_dps",
            "encoder_deg",
            "outer_angle_deg",
            "outer_rate_dps",
            "outer_encoder_deg",
        ]
        .map(String::from),
    );
    names
}

/// Number of series columns.
const N_COLUMNS: usize = 1 + N_QUANTITIES + 2 * 9 + 6;

/// Position (°, m), attitude (°) and velocity (m/s) as the truth and nav columns hold them.
fn pose(pos: &Position, euler: &Euler, v_n: &Vec3<N>) -> [f64; 9] {
    let e = euler.normalized();
    [
        pos.lat * TO_DEG,
        pos.lon * TO_DEG,
        pos.height,
        e.roll * TO_DEG,
        e.pitch * TO_DEG,
        e.heading * TO_DEG,
        v_n.x(),
        v_n.y(),
        v_n.z(),
    ]
}

/// The logged samples of a run, one vector per column (order of [`series_names`]).
struct Columns {
    cols: Vec<Vec<f64>>,
}

impl Columns {
    fn with_capacity(n: usize) -> Self {
        Self {
            cols: (0..N_COLUMNS).map(|_| Vec::with_capacity(n)).collect(),
        }
    }

    fn push(&mut self, s: &Sample) {
        let t = &s.truth;
        let mut row = [0.0; N_COLUMNS];
        row[0] = s.errors.t;
        row[1..=N_QUANTITIES].copy_from_slice(&s.errors.values);
        let base = 1 + N_QUANTITIES;
        row[base..base + 9].copy_from_slice(&pose(&t.pos, &t.euler, &t.v_n));
        row[base + 9..base + 18].copy_from_slice(&pose(&s.nav_pos, &s.nav_euler, &s.nav_v_n));
        row[base + 18] = s.table_angle_rad * TO_DEG;
        row[base + 19] = s.table_rate_rps * TO_DEG;
        row[base + 20] = s.encoder_rad * TO_DEG;
        row[base + 21] = s.outer_angle_rad * TO_DEG;
        row[base + 22] = s.outer_rate_rps * TO_DEG;
        row[base + 23] = s.outer_encoder_rad * TO_DEG;
        for (c, x) in self.cols.iter_mut().zip(row) {
            c.push(x);
        }
    }
}

/// Names of the predicted series, in column order: time, the predicted mean of every
/// quantity of `sins_core::QUANTITIES`, then its 1σ (the fields of the CLI's
/// `/analytic` channel).
pub fn prediction_names() -> Vec<String> {
    let mut names = vec!["time_s".to_string()];
    names.extend(sins_core::field_names());
    names.extend(sins_core::analytic::sigma_field_names());
    names
}

/// The predicted samples of a run, one vector per column (order of [`prediction_names`]).
struct PredictedColumns {
    cols: Vec<Vec<f64>>,
}

impl PredictedColumns {
    fn with_capacity(n: usize) -> Self {
        Self {
            cols: (0..1 + 2 * N_QUANTITIES)
                .map(|_| Vec::with_capacity(n))
                .collect(),
        }
    }

    fn push(&mut self, p: &PredictionSample) {
        let values = std::iter::once(&p.t).chain(&p.mean).chain(&p.sigma);
        for (c, x) in self.cols.iter_mut().zip(values) {
            c.push(*x);
        }
    }

    /// `{column: float64 array}`.
    fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let d = PyDict::new(py);
        for (name, col) in prediction_names().into_iter().zip(self.cols) {
            d.set_item(name, PyArray1::from_vec(py, col))?;
        }
        Ok(d)
    }
}

/// The core's run limit (IMU samples per run), as a ValueError with the CLI's message.
pub fn check_steps(s: &Scenario) -> PyResult<u64> {
    sins_core::limits::checked_steps(s).map_err(PyValueError::new_err)
}

/// The log rate, Hz, as given (checked with the run limits by [`checked_log`]); None is
/// 10 Hz, the CLI's default `--log-rate`.
fn log_rate(v: Option<&Bound<'_, PyAny>>) -> PyResult<f64> {
    v.map_or(Ok(10.0), |v| args::number("log_rate_hz", "Hz, > 0", v))
}

/// Warns (UserWarning, attributed to the caller of the package's function) when prediction
/// `p` is past the linear model's regime, with the text the CLI prints as a note.
fn warn_outside_model(py: Python<'_>, p: &Prediction) -> PyResult<()> {
    let Some(note) = sins_core::analytic::outside_linear_regime(p.largest_angle_rad()) else {
        return Ok(());
    };
    let text = CString::new(note).map_err(|e| PyValueError::new_err(e.to_string()))?;
    // 1 is the package's Python function that called here; 2 its caller.
    PyErr::warn(py, &py.get_type::<PyUserWarning>(), &text, 2)
}

/// Checks `log_rate_hz` and the run limits; returns the configuration and the number of
/// logged instants (t = 0, every `decim` intervals, and the end if it is not on the grid).
fn checked_log(sc: &Scenario, log_rate_hz: f64) -> PyResult<(SimConfig, u64)> {
    if !(log_rate_hz.is_finite() && log_rate_hz > 0.0) {
        return Err(PyValueError::new_err(format!(
            "log_rate_hz: {log_rate_hz} is not allowed: expected a finite number > 0 Hz"
        )));
    }
    let cfg = sc.to_sim_config();
    let steps = check_steps(sc)?;
    let decim = log_decimation(cfg.imu.rate_hz, log_rate_hz);
    let logged = 1 + steps / decim + u64::from(steps % decim != 0);
    if logged > MAX_LOGGED_PER_RUN {
        return Err(PyValueError::new_err(format!(
            "log_rate_hz = {log_rate_hz} Hz over duration_s = {} s logs {logged} samples: more than the limit of {MAX_LOGGED_PER_RUN} per run; lower log_rate_hz",
            sc.duration_s
        )));
    }
    Ok((cfg, logged))
}

/// What `run` returns: (summary dict as the CLI's summary.json, {column: float64 array},
/// and with `analytic` the prediction as `predict` returns it).
type RunOutput<'py> = (
    Bound<'py, PyDict>,
    Bound<'py, PyDict>,
    Option<(Bound<'py, PyDict>, Bound<'py, PyDict>)>,
);

/// Runs `scenario`, logging a sample about every 1/`log_rate_hz` s (and at t = 0 and the
/// end; None: 10 Hz), with the GIL released; Ctrl-C stops it with KeyboardInterrupt. With
/// `analytic`, the analytic prediction runs over the same truth (`sins_core::
/// run_with_prediction`): the summary gains the `pred_` columns (as `sinsrot run
/// --analytic`) and the predicted series come back at the same instants.
#[pyfunction]
#[pyo3(signature = (scenario, log_rate_hz = None, analytic = None))]
pub fn run<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    log_rate_hz: Option<&Bound<'py, PyAny>>,
    analytic: Option<&Bound<'py, PyAny>>,
) -> PyResult<RunOutput<'py>> {
    let scenario = args::scenario(scenario, "run() expects")?;
    let log_rate_hz = log_rate(log_rate_hz)?;
    let analytic = args::flag("analytic", analytic)?;
    let sc = &scenario.inner;
    let (cfg, logged) = checked_log(sc, log_rate_hz)?;
    let poll = SignalPoll::new(py)?;
    let (result, columns, predicted) = py.detach(|| {
        let mut columns = Columns::with_capacity(logged as usize);
        let mut predicted =
            PredictedColumns::with_capacity(if analytic { logged as usize } else { 0 });
        let mut sink = |s: &Sample| columns.push(s);
        let stop = || poll.poll();
        let r = if analytic {
            let mut psink = |p: &PredictionSample| predicted.push(p);
            run_with_prediction(&cfg, log_rate_hz, &mut sink, &mut psink, &stop)
                .map(|(s, p)| (s, Some(p)))
        } else {
            run_until(&cfg, log_rate_hz, &mut sink, &stop).map(|s| (s, None))
        };
        (r, columns, predicted)
    });
    let (summary, prediction) = result.map_err(|e| run_error(e, &poll))?;
    if let Some(p) = &prediction {
        warn_outside_model(py, p)?;
    }
    let row = Row::single(
        &scenario.effective_label(),
        sc,
        &summary,
        prediction.as_ref(),
    );
    let series = PyDict::new(py);
    for (name, col) in series_names().into_iter().zip(columns.cols) {
        series.set_item(name, PyArray1::from_vec(py, col))?;
    }
    let prediction = match prediction {
        Some(p) => Some((
            row_dict(py, &prediction_cells(&p))?,
            predicted.into_dict(py)?,
        )),
        None => None,
    };
    Ok((row_dict(py, &row)?, series, prediction))
}

/// The analytic prediction of `scenario` on its own (`sins_core::predict`), with a
/// sample at the instants `run` would log at `log_rate_hz` (None: 10 Hz), with the GIL
/// released; Ctrl-C stops it with KeyboardInterrupt. Returns ({pred_ key: value}, {column:
/// float64 array}).
#[pyfunction]
#[pyo3(signature = (scenario, log_rate_hz = None))]
pub fn predict<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    log_rate_hz: Option<&Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    let scenario = args::scenario(scenario, "predict() expects")?;
    let log_rate_hz = log_rate(log_rate_hz)?;
    let (cfg, logged) = checked_log(&scenario.inner, log_rate_hz)?;
    let poll = SignalPoll::new(py)?;
    let (result, predicted) = py.detach(|| {
        let mut predicted = PredictedColumns::with_capacity(logged as usize);
        let mut psink = |p: &PredictionSample| predicted.push(p);
        let r = core_predict(&cfg, log_rate_hz, &mut psink, &|| poll.poll());
        (r, predicted)
    });
    let p = result.map_err(|_| poll.take_error())?;
    warn_outside_model(py, &p)?;
    Ok((
        row_dict(py, &prediction_cells(&p))?,
        predicted.into_dict(py)?,
    ))
}

/// The names of `predict()`'s series, in order.
#[pyfunction]
pub fn prediction_columns() -> Vec<String> {
    prediction_names()
}

/// The names of `run()`'s series, in order.
#[pyfunction]
pub fn series_columns() -> Vec<String> {
    series_names()
}
