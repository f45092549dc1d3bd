//! `sinsrot.run`: one scenario, its summary row and its logged series.

use crate::convert::{row_dict, SignalPoll, MAX_LOGGED_PER_RUN};
use crate::scenario::PyScenario;
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sins_core::errors::{N_QUANTITIES, QUANTITIES};
use sins_core::scenario::Scenario;
use sins_core::sim::{log_decimation, run_until, Sample};
use sins_core::sweep::run_row;

/// Radians to degrees, as the CLI's MCAP writer converts (so the series equal its fields).
const TO_DEG: f64 = 180.0 / std::f64::consts::PI;

/// Names of the series, in column order: time, the error quantities of
/// `sins_core::errors::QUANTITIES`, truth, navigation, turntable.
pub fn series_names() -> Vec<String> {
    let mut names = vec!["time_s".to_string()];
    names.extend(QUANTITIES.iter().map(|(q, u)| format!("{q}_err_{u}")));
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
    names.extend(["table_angle_deg", "table_rate_dps", "encoder_deg"].map(String::from));
    names
}

/// Number of series columns.
const N_COLUMNS: usize = 1 + N_QUANTITIES + 2 * 9 + 3;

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
        let te = t.euler.normalized();
        let ne = s.nav_euler.normalized();
        let mut row = [0.0; N_COLUMNS];
        row[0] = s.errors.t;
        row[1..=N_QUANTITIES].copy_from_slice(&s.errors.values);
        let base = 1 + N_QUANTITIES;
        let truth = [
            t.pos.lat * TO_DEG,
            t.pos.lon * TO_DEG,
            t.pos.height,
            te.roll * TO_DEG,
            te.pitch * TO_DEG,
            te.heading * TO_DEG,
            t.v_n.x(),
            t.v_n.y(),
            t.v_n.z(),
        ];
        let nav = [
            s.nav_pos.lat * TO_DEG,
            s.nav_pos.lon * TO_DEG,
            s.nav_pos.height,
            ne.roll * TO_DEG,
            ne.pitch * TO_DEG,
            ne.heading * TO_DEG,
            s.nav_v_n.x(),
            s.nav_v_n.y(),
            s.nav_v_n.z(),
        ];
        row[base..base + 9].copy_from_slice(&truth);
        row[base + 9..base + 18].copy_from_slice(&nav);
        row[base + 18] = s.table_angle_rad * TO_DEG;
        row[base + 19] = s.table_rate_rps * TO_DEG;
        row[base + 20] = s.encoder_rad * TO_DEG;
        for (c, x) in self.cols.iter_mut().zip(row) {
            c.push(x);
        }
    }
}

/// The core's run limit (IMU samples per run), as a ValueError with the CLI's message.
pub fn check_steps(s: &Scenario) -> PyResult<u64> {
    sins_core::sweep::checked_steps(s).map_err(PyValueError::new_err)
}

/// Runs `scenario`, logging a sample about every 1/`log_rate_hz` s (and at t = 0 and the
/// end), with the GIL released; Ctrl-C stops it with KeyboardInterrupt.
/// Returns (summary dict as the CLI's summary.json, {column: float64 array}).
#[pyfunction]
#[pyo3(signature = (scenario, log_rate_hz = 10.0))]
pub fn run<'py>(
    py: Python<'py>,
    scenario: PyRef<'py, PyScenario>,
    log_rate_hz: f64,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    if !(log_rate_hz.is_finite() && log_rate_hz > 0.0) {
        return Err(PyValueError::new_err(format!(
            "log_rate_hz: {log_rate_hz} is not allowed: expected a finite number > 0 Hz"
        )));
    }
    let sc = &scenario.inner;
    let cfg = sc.to_sim_config();
    let steps = check_steps(sc)?;
    let decim = log_decimation(cfg.imu.rate_hz, log_rate_hz);
    // t = 0, every `decim` intervals, and the end if it is not on the grid.
    let logged = 1 + steps / decim + u64::from(steps % decim != 0);
    if logged > MAX_LOGGED_PER_RUN {
        return Err(PyValueError::new_err(format!(
            "log_rate_hz = {log_rate_hz} Hz over duration_s = {} s logs {logged} samples: more than the limit of {MAX_LOGGED_PER_RUN} per run; lower log_rate_hz",
            sc.duration_s
        )));
    }
    let poll = SignalPoll::new(py)?;
    let (result, columns) = py.detach(|| {
        let mut columns = Columns::with_capacity(logged as usize);
        let mut sink = |s: &Sample| columns.push(s);
        let r = run_until(&cfg, log_rate_hz, &mut sink, &|| poll.poll());
        (r, columns)
    });
    let summary = result.map_err(|_| poll.take_error())?;
    let row = run_row(&scenario.effective_label(), sc, &summary);
    let series = PyDict::new(py);
    for (name, col) in series_names().into_iter().zip(columns.cols) {
        series.set_item(name, PyArray1::from_vec(py, col))?;
    }
    Ok((row_dict(py, &row)?, series))
}

/// The names of `run()`'s series, in order.
#[pyfunction]
pub fn series_columns() -> Vec<String> {
    series_names()
}
