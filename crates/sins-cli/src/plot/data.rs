//! The series to plot, and their checks: every column a figure draws, of the right length,
//! found before any drawing.

use crate::error::CliError;
use std::borrow::Cow;
use std::collections::BTreeMap;

/// One run's error history, as read from its log or collected from a simulation.
///
/// `values` maps an error-quantity column name (`roll_err_deg`, `pitch_err_deg`,
/// `heading_err_deg`, `lat_err_deg`, `lon_err_deg`, `north_err_m`, `east_err_m`, `up_err_m`,
/// `horiz_err_m`, `vel_east_err_mps`, `vel_north_err_mps`, `vel_up_err_mps`) to one value per
/// entry of `time_s`. Not every column need be present, only those a figure draws (see
/// [`write_figures`](super::write_figures)). NaN marks a missing sample and breaks the drawn line there.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Legend label of the run (any text; it is escaped for SVG and Markdown).
    pub label: String,
    /// Sample times, s, non-decreasing.
    pub time_s: Vec<f64>,
    /// Error values by column name, each as long as `time_s`.
    pub values: BTreeMap<String, Vec<f64>>,
    /// The run's analytic prediction, drawn over it if present.
    pub prediction: Option<PredictedSeries>,
}

/// A run's analytic prediction: for every plotted column (the names of [`Series::values`];
/// `horiz_err_m` must be present itself) the predicted mean and its 1σ, one value per entry
/// of `time_s`. NaN marks a missing value and breaks the drawn line there.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PredictedSeries {
    /// Times of the predicted samples, s, non-decreasing.
    pub time_s: Vec<f64>,
    /// Predicted mean error by column name.
    pub mean: BTreeMap<String, Vec<f64>>,
    /// Predicted 1σ by column name.
    pub sigma: BTreeMap<String, Vec<f64>>,
}

/// A predicted column ready to draw: the mean and the envelope mean − σ, mean + σ.
pub(super) struct Overlay {
    pub(super) mean: Vec<f64>,
    pub(super) lo: Vec<f64>,
    pub(super) hi: Vec<f64>,
}

/// The prediction of column `name` of `s`, checked, if `s` has a prediction.
pub(super) fn overlay(s: &Series, name: &str) -> Result<Option<Overlay>, CliError> {
    let Some(p) = &s.prediction else {
        return Ok(None);
    };
    let get = |map: &BTreeMap<String, Vec<f64>>, what: &str| -> Result<Vec<f64>, CliError> {
        match map.get(name) {
            Some(v) if v.len() == p.time_s.len() => Ok(v.clone()),
            Some(v) => Err(CliError::usage(format!(
                "cannot plot the prediction of run `{}`: its {what} of `{name}` has {} values but its `time_s` has {}",
                s.label,
                v.len(),
                p.time_s.len()
            ))),
            None => Err(CliError::usage(format!(
                "cannot plot the prediction of run `{}`: it has no {what} of `{name}`",
                s.label
            ))),
        }
    };
    let mean = get(&p.mean, "mean")?;
    let sigma = get(&p.sigma, "1σ")?;
    let lo = mean.iter().zip(&sigma).map(|(m, s)| m - s).collect();
    let hi = mean.iter().zip(&sigma).map(|(m, s)| m + s).collect();
    Ok(Some(Overlay { mean, lo, hi }))
}

/// The column `name` of `s`, checked; `horiz_err_m` falls back to √(north² + east²).
pub(super) fn column<'a>(s: &'a Series, name: &str) -> Result<Cow<'a, [f64]>, CliError> {
    if s.time_s.is_empty() {
        return Err(CliError::usage(format!(
            "cannot plot run `{}`: it has no samples (`time_s` is empty)",
            s.label
        )));
    }
    let checked = |col: &str| -> Result<Option<&'a [f64]>, CliError> {
        match s.values.get(col) {
            None => Ok(None),
            Some(v) if v.len() == s.time_s.len() => Ok(Some(v.as_slice())),
            Some(v) => Err(CliError::usage(format!(
                "cannot plot run `{}`: column `{col}` has {} values but `time_s` has {}",
                s.label,
                v.len(),
                s.time_s.len()
            ))),
        }
    };
    if let Some(v) = checked(name)? {
        return Ok(Cow::Borrowed(v));
    }
    if name == "horiz_err_m" {
        if let (Some(n), Some(e)) = (checked("north_err_m")?, checked("east_err_m")?) {
            return Ok(Cow::Owned(
                n.iter().zip(e).map(|(n, e)| n.hypot(*e)).collect(),
            ));
        }
    }
    let have: Vec<&str> = s.values.keys().map(String::as_str).collect();
    let alt = if name == "horiz_err_m" {
        " (or `north_err_m` and `east_err_m`)"
    } else {
        ""
    };
    Err(CliError::usage(format!(
        "cannot plot run `{}`: no column `{name}`{alt}; it has: {}",
        s.label,
        if have.is_empty() {
            "no columns".to_string()
        } else {
            have.join(", ")
        }
    )))
}
