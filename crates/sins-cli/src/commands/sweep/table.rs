//! The Table 1 of a sweep: its rows (each run's maxima, the part the misalignment adds and
//! the prediction), labelled by the parameters that vary, and the readings of the paper's
//! set-up printed beside it.

use super::{text, SweepResult};
use crate::table1::{Table1Row, PAPER_TABLE1};
use sins_core::row::{varied_columns, PARAMETER_COLUMNS};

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

/// The paper's row labels.
pub fn paper_labels() -> Vec<&'static str> {
    PAPER_TABLE1.iter().map(|(l, _)| *l).collect()
}

/// The interpretations as owned strings.
pub fn interpretations() -> Vec<String> {
    INTERPRETATIONS.iter().map(|s| s.to_string()).collect()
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
        let get = |p: &str, q: &str| row.number(&format!("{p}max_{q}")).unwrap_or(f64::NAN);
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
