//! `sinsrot.align`: the self-alignment of a scenario alone, through the core's entry point
//! `sins_core::align` (the one `sinsrot align` and the run use), as its 1 Hz history and
//! its final values in the CLI's `align.json` names.

use crate::args;
use crate::error::scenario_error;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sins_core::{ARCSEC, DPH, UG};

/// The alignment of `scenario` with `nav.init = "self-align"`: (rows of the 1 Hz history
/// as dicts, the final values as a dict with the keys of `align.json`).
#[pyfunction]
pub fn align<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
) -> PyResult<(Vec<Bound<'py, PyDict>>, Bound<'py, PyDict>)> {
    let scenario = args::scenario(scenario, "align() expects")?;
    let s = scenario
        .inner
        .with_override("nav.init", "\"self-align\"")
        .map_err(scenario_error)?;
    let cfg = s.to_sim_config();
    let mut history = Vec::new();
    let outcome = py
        .detach(|| sins_core::align(&cfg, &mut |r| history.push(*r)))
        .map_err(|e| PyRuntimeError::new_err(format!("align: {e}")))?;
    let arc = |v: [f64; 3]| v.map(|x| x / ARCSEC);
    let per = |v: [f64; 3], u: f64| v.map(|x| x / u);
    let nan3 = [f64::NAN; 3];
    let rows = history
        .iter()
        .map(|r| {
            let d = PyDict::new(py);
            d.set_item("t_s", r.t_s)?;
            d.set_item("stage", if r.fine { "fine" } else { "coarse" })?;
            for (name, v) in [
                ("phi", arc(r.phi_rad)),
                ("body_phi", arc(r.body_phi_rad)),
                ("sigma", r.sigma_rad.map_or(nan3, arc)),
            ] {
                for (a, x) in ["e", "n", "u"].iter().zip(v) {
                    d.set_item(format!("{name}_{a}_arcsec"), x)?;
                }
            }
            for (name, v, unit) in [
                ("gyro_bias", per(r.gyro_bias_estimate_rps, DPH), "dph"),
                ("accel_bias", per(r.accel_bias_estimate_mps2, UG), "ug"),
            ] {
                for (a, x) in ["x", "y", "z"].iter().zip(v) {
                    d.set_item(format!("{name}_{a}_{unit}"), x)?;
                }
            }
            Ok(d)
        })
        .collect::<PyResult<Vec<_>>>()?;
    let o = &outcome;
    let fin = PyDict::new(py);
    fin.set_item("phi_arcsec", arc(o.last.phi_rad).to_vec())?;
    fin.set_item("body_phi_arcsec", arc(o.last.body_phi_rad).to_vec())?;
    fin.set_item("sigma_arcsec", o.last.sigma_rad.map(|v| arc(v).to_vec()))?;
    fin.set_item(
        "closed_form_arcsec",
        o.closed_form_rad.map(|v| arc(v).to_vec()),
    )?;
    fin.set_item(
        "gyro_bias_estimate_dph",
        per(o.last.gyro_bias_estimate_rps, DPH).to_vec(),
    )?;
    fin.set_item(
        "accel_bias_estimate_ug",
        per(o.last.accel_bias_estimate_mps2, UG).to_vec(),
    )?;
    fin.set_item("heading_err_arcsec", o.heading_err_rad / ARCSEC)?;
    fin.set_item("duration_s", o.duration_s)?;
    fin.set_item("table", s.alignment.table.as_str())?;
    fin.set_item("mode", s.nav.mode.as_str())?;
    Ok((rows, fin))
}
