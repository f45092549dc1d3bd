//! The summary row of a run: its parameters, its statistics, for a sweep run the part its
//! misalignment adds (run − coincident-frame twin), and with the analytic prediction the
//! predicted statistics. `summary.csv`, `summary.json` and the Python package's rows are
//! this row.

use crate::analysis::sweep::RunSpec;
use crate::analytic::Prediction;
use crate::nav::errors::Summary;
use crate::scenario::{KeyValue, Scenario, ScheduleKind};
use std::string::{String, ToString};
use std::vec::Vec;

/// One cell of a summary row.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// Text.
    Text(String),
    /// A number.
    Number(f64),
    /// An integer.
    Integer(u64),
}

impl Cell {
    /// As CSV text (numbers in Rust's shortest round-trip form).
    pub fn to_csv(&self) -> String {
        match self {
            Cell::Text(s) => {
                if s.contains([',', '"', '\n']) {
                    format!("\"{}\"", s.replace('"', "\"\""))
                } else {
                    s.clone()
                }
            }
            Cell::Number(x) => format!("{x:?}"),
            Cell::Integer(i) => i.to_string(),
        }
    }
}

/// The names of the parameter columns that open every summary row, in order: the run's
/// identity (`run_id`, `motion`), then what a sweep can vary.
pub const PARAMETER_COLUMNS: [&str; 16] = [
    "run_id",
    "motion",
    "structure",
    "mode",
    "gyro_dph",
    "tilt_alpha_deg",
    "tilt_beta_deg",
    "tilt_gamma_deg",
    "tilt_a_deg",
    "tilt_b_deg",
    "tilt_c_deg",
    "rotation_rate_dps",
    "scheme",
    "imu_rate_hz",
    "duration_s",
    "seed",
];

/// A summary row: (column, value) pairs in table order. It derefs to the pairs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Row(Vec<(String, Cell)>);

impl Row {
    /// The row of a sweep run: [`PARAMETER_COLUMNS`], the varied keys' columns
    /// ([`varied_cells`]), the run's statistics, `delta_<stat>` = run − twin for every
    /// statistic, then the `pred_` columns of `prediction` (the run's analytic prediction,
    /// see [`Prediction::entries`]) if there is one.
    pub fn sweep(
        run: &RunSpec,
        summary: &Summary,
        twin: &Summary,
        prediction: Option<&Prediction>,
    ) -> Row {
        Row::build(
            &run.run_id,
            &run.motion,
            &run.scenario,
            &run.varied,
            summary,
            Some(twin),
            prediction,
        )
    }

    /// The row of a single run (`sinsrot run`, `sinsrot.run` in Python): parameters, the
    /// statistics, then the `pred_` columns if there is a prediction; `label` fills the
    /// `motion` column and prefixes the run id.
    pub fn single(
        label: &str,
        scenario: &Scenario,
        summary: &Summary,
        prediction: Option<&Prediction>,
    ) -> Row {
        Row::build(
            &scenario.run_id(label),
            label,
            scenario,
            &[],
            summary,
            None,
            prediction,
        )
    }

    fn build(
        run_id: &str,
        motion: &str,
        scenario: &Scenario,
        varied: &[String],
        summary: &Summary,
        twin: Option<&Summary>,
        prediction: Option<&Prediction>,
    ) -> Row {
        let mut row = parameter_cells(run_id, motion, scenario);
        row.extend(varied_cells(scenario, varied));
        let ours = summary.entries();
        row.extend(ours.iter().map(|(k, x)| (k.clone(), Cell::Number(*x))));
        if let Some(twin) = twin {
            for ((k, a), (_, b)) in ours.iter().zip(twin.entries()) {
                row.push((format!("delta_{k}"), Cell::Number(a - b)));
            }
        }
        if let Some(p) = prediction {
            row.extend(prediction_cells(p));
        }
        row.extend(alignment_cells(summary));
        Row(row)
    }

    /// The value of column `key`, if the row has it.
    pub fn get(&self, key: &str) -> Option<&Cell> {
        self.0.iter().find(|(k, _)| k == key).map(|(_, c)| c)
    }

    /// The numeric value of column `key`, if the row has it and it is a number.
    pub fn number(&self, key: &str) -> Option<f64> {
        match self.get(key)? {
            Cell::Number(x) => Some(*x),
            Cell::Integer(i) => Some(*i as f64),
            Cell::Text(_) => None,
        }
    }

    /// Whether the row has the `pred_` columns (was made with the analytic prediction).
    pub fn has_prediction(&self) -> bool {
        self.0.iter().any(|(k, _)| k.starts_with("pred_"))
    }

    /// The (column, value) pairs.
    pub fn into_cells(self) -> Vec<(String, Cell)> {
        self.0
    }
}

impl From<Vec<(String, Cell)>> for Row {
    /// A row from its pairs, e.g. read back from a `summary.json`.
    fn from(cells: Vec<(String, Cell)>) -> Self {
        Row(cells)
    }
}

impl core::ops::Deref for Row {
    type Target = [(String, Cell)];
    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

/// The parameter columns of a run ([`PARAMETER_COLUMNS`]), in the order of the summary table.
pub(crate) fn parameter_cells(run_id: &str, motion: &str, s: &Scenario) -> Vec<(String, Cell)> {
    let t = &s.turntable;
    // A scheme reports the rate of the schedule it runs as (continuous, reciprocating,
    // indexed), 0 otherwise (the `scheme` column says what turns the table).
    let rate = match (t.resolved_scheme(), t.schedule) {
        (Some(sch), _) => match crate::table::turntable::Schedule::from_scheme(&sch) {
            Some(
                crate::table::turntable::Schedule::Continuous { rate_rps }
                | crate::table::turntable::Schedule::Reciprocating { rate_rps, .. }
                | crate::table::turntable::Schedule::Indexed { rate_rps, .. },
            ) => rate_rps / crate::model::math::DEG,
            _ => 0.0,
        },
        (None, ScheduleKind::None) => 0.0,
        (None, _) => t.rate_dps,
    };
    let [a, b, c] = t.tilt_gs_deg;
    let [sa, sb, sc] = t.tilt_sf_deg;
    // A sweep sets all three gyros alike; a scenario that does not is reported by its x gyro
    // in `gyro_dph` (the full arrays are in the MCAP's scenario metadata).
    let values = [
        Cell::Text(run_id.to_string()),
        Cell::Text(motion.to_string()),
        Cell::Text(t.structure.to_string()),
        Cell::Text(s.nav.mode.to_string()),
        Cell::Number(s.imu.gyro.bias_dph[0]),
        Cell::Number(a),
        Cell::Number(b),
        Cell::Number(c),
        Cell::Number(sa),
        Cell::Number(sb),
        Cell::Number(sc),
        Cell::Number(rate),
        Cell::Text(t.scheme_label().to_string()),
        Cell::Number(s.imu.rate_hz),
        Cell::Number(s.duration_s),
        Cell::Integer(s.seed),
    ];
    PARAMETER_COLUMNS
        .iter()
        .zip(values)
        .map(|(k, v)| (k.to_string(), v))
        .collect()
}

/// The columns of a sweep's varied keys (canonical key paths, see
/// `crate::scenario::canonical_key`), in order: each named after its key and holding the
/// value in force (`Scenario::value_at`): a number as a number, anything else as text (a
/// word as the word, an array or a table as its TOML literal). A key that is a parameter
/// column already (`duration_s`) is not repeated.
pub fn varied_cells(s: &Scenario, varied: &[String]) -> Vec<(String, Cell)> {
    varied
        .iter()
        .filter(|k| !PARAMETER_COLUMNS.contains(&k.as_str()))
        .map(|k| {
            let cell = match s.value_at(k) {
                Ok(KeyValue::Number(x)) => Cell::Number(x),
                Ok(KeyValue::Text(t)) => Cell::Text(t),
                // A run's varied keys were applied to it, so it has them.
                Err(_) => Cell::Text(String::new()),
            };
            (k.clone(), cell)
        })
        .collect()
}

/// The names of a row's varied columns: those between the parameter columns and the first
/// statistic (for a row made by [`Row::sweep`], the varied keys'; for a row read back from
/// a file, those it was made with).
pub fn varied_columns(row: &[(String, Cell)]) -> Vec<&str> {
    let first = Summary::default()
        .entries()
        .into_iter()
        .next()
        .map(|(k, _)| k);
    row.iter()
        .skip(PARAMETER_COLUMNS.len())
        .map(|(k, _)| k.as_str())
        .take_while(|k| Some(*k) != first.as_deref())
        .collect()
}

/// The `pred_` columns of a prediction (see [`Prediction::entries`]), as a row ends with
/// them.
pub fn prediction_cells(p: &Prediction) -> Vec<(String, Cell)> {
    p.entries()
        .into_iter()
        .map(|(k, v)| (k, Cell::Number(v)))
        .collect()
}

/// The alignment's columns of a run that aligned itself (none otherwise, so the rows of
/// every other scenario are what they were): φ (E, N, U) of the aligned frame at the
/// hand-over, the heading error handed over and the filter's heading 1σ, arcsec. They come
/// from the alignment the run ran, kept in its summary: a run aligns once, and one whose
/// filter failed has no summary (the drivers return the error). The 1σ is NaN only for
/// `alignment.method = "coarse"`, which has no filter.
fn alignment_cells(summary: &Summary) -> Vec<(String, Cell)> {
    let Some(o) = summary.alignment else {
        return Vec::new();
    };
    let arcsec = crate::model::math::ARCSEC;
    let mut cells: Vec<(String, Cell)> = ["e", "n", "u"]
        .iter()
        .zip(o.last.phi_rad)
        .map(|(a, x)| (format!("align_phi_{a}_arcsec"), Cell::Number(x / arcsec)))
        .collect();
    cells.push((
        "align_heading_arcsec".into(),
        Cell::Number(o.heading_err_rad / arcsec),
    ));
    cells.push((
        "align_sigma_u_arcsec".into(),
        Cell::Number(o.last.sigma_rad.map_or(f64::NAN, |s| s[2] / arcsec)),
    ));
    cells
}
