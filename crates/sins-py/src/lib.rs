//! `sinsrot._core`: the native part of the `sinsrot` Python package (pyo3, abi3, CPython ≥
//! 3.9). The public API is the pure-Python package in `python/sinsrot`, which wraps this.
//!
//! - `scenario`: `Scenario` (from a file, TOML text or a shipped name; overrides).
//! - `run`: one run with the GIL released: the CLI's summary row and the logged series
//!   (with its analytic prediction over the same truth if asked); the prediction alone.
//! - `sweep`: a `sins_core::sweep::SweepSpec` from Python arguments, expanded by the core;
//!   simulated on threads, or as one task per run for a cluster (`simulate_row_toml`).
//! - `tolerance`: calibration tolerances (`sins_core::tolerance`) on threads.
//! - `budget`: the error budget (`sins_core::budget`), its verification on threads.
//! - `align`: the self-alignment alone (`sins_core::align`), its 1 Hz history.
//! - `equivalent`: the paper's equivalent-error functions over NumPy arrays.
//! - `mcap`: the CLI's MCAP logs (JSON or protobuf) read by the CLI's reader into NumPy
//!   columns, and their metadata.
//! - `args`: every Python argument checked and converted, once, naming the argument.
//! - `error`: `sinsrot.ScenarioError`, the core's scenario error as a `ValueError`;
//!   `sinsrot.InputLimitError` and `sinsrot.WorkLimitError`, the limits on files and work.
//!
//! The core's scenario errors become `sinsrot.ScenarioError` with the core's one-line
//! message (the CLI's message without its `sinsrot: ` prefix) and its key, value and what is
//! allowed as attributes; its other errors (run limits) a `ValueError` with its message.

mod align;
mod args;
mod budget;
mod convert;
mod equivalent;
mod error;
mod mcap;
mod run;
mod scenario;
mod sweep;
mod tolerance;

use pyo3::prelude::*;

/// Native core of sinsrot (use the `sinsrot` package, not this module).
#[pymodule]
#[pyo3(name = "_core")]
fn core_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MAX_STEPS_PER_RUN", convert::MAX_STEPS_PER_RUN)?;
    m.add("MAX_LOGGED_PER_RUN", convert::MAX_LOGGED_PER_RUN)?;
    m.add("MAX_RUNS", convert::MAX_RUNS)?;
    error::register(m)?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<sweep::SweepPlan>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(run::series_columns, m)?)?;
    m.add_function(wrap_pyfunction!(run::predict, m)?)?;
    m.add_function(wrap_pyfunction!(run::prediction_columns, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::plan_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::simulate_row_toml, m)?)?;
    m.add_function(wrap_pyfunction!(tolerance::tolerance, m)?)?;
    m.add_function(wrap_pyfunction!(budget::budget, m)?)?;
    m.add_function(wrap_pyfunction!(align::align, m)?)?;
    m.add_function(wrap_pyfunction!(mcap::read_mcap, m)?)?;
    m.add_function(wrap_pyfunction!(mcap::read_mcap_metadata, m)?)?;
    for f in [
        wrap_pyfunction!(equivalent::eq_traditional_gyro, m)?,
        wrap_pyfunction!(equivalent::eq_traditional_accel, m)?,
        wrap_pyfunction!(equivalent::eq_modified_gyro, m)?,
        wrap_pyfunction!(equivalent::eq_modified_accel, m)?,
        wrap_pyfunction!(equivalent::eq_case1, m)?,
        wrap_pyfunction!(equivalent::eq_case1_linear, m)?,
        wrap_pyfunction!(equivalent::eq_case1_period, m)?,
        wrap_pyfunction!(equivalent::eq_case1_period_linear, m)?,
        wrap_pyfunction!(equivalent::eq_case2, m)?,
        wrap_pyfunction!(equivalent::eq_case2_linear, m)?,
        wrap_pyfunction!(equivalent::eq_case2_period, m)?,
        wrap_pyfunction!(equivalent::eq_case2_period_linear, m)?,
        wrap_pyfunction!(equivalent::eq_general, m)?,
        wrap_pyfunction!(equivalent::eq_general_terms, m)?,
        wrap_pyfunction!(equivalent::eq_general_period, m)?,
        wrap_pyfunction!(equivalent::eq_rotation_period, m)?,
        wrap_pyfunction!(equivalent::eq_linearization_bound, m)?,
        wrap_pyfunction!(equivalent::eq_scheme_cycle_mean, m)?,
        wrap_pyfunction!(equivalent::eq_scheme_cycle_scale_misalignment, m)?,
    ] {
        m.add_function(f)?;
    }
    Ok(())
}
