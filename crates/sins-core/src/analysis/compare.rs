//! The scheme comparison: rotation schemes side by side on a static base under three error
//! cases, simulated and predicted — does a second axis remove what a single axis leaves?
//!
//! The cases (the paper's question, §3.3 and §4, and PSINS's dual-axis demo):
//! - `biases`: constant biases on every axis, 0.01 °/h gyros and 100 µg accelerometers;
//! - `scale-misalignment`: scale-factor and axis-misalignment errors only
//!   ([`SCALE_PPM`], [`MISALIGNMENT_ARCSEC`] on every gyro and accelerometer);
//! - `biases-tilted`: the biases with the paper's g-s tilt [1.2°, 1.3°, 1.5°].
//!
//! Every run is the equivalent mode (the paper's model: the sensor errors carried into the body
//! through the true geometry, the computer knowing the table angles), the traditional
//! structure (every sensor on the rotating layer, as on the inner gimbal of a dual-axis table
//! and in PSINS's single-axis demo), an ideal IMU but for the case's errors, and a fixed
//! vertical channel. Besides the simulation, each run carries its analytic prediction and what
//! one cycle of its scheme leaves of the case's errors (`crate::sim::cycle`).

use crate::analytic::{Prediction, PredictionSample};
use crate::lockstep::run_with_prediction;
use crate::model::words::word_enum;
use crate::nav::errors::{Summary, N_QUANTITIES};
use crate::scenario::{Scenario, ScenarioError};
use crate::sim::{Sample, SimConfig};
use alloc::string::String;
use alloc::vec::Vec;
use alloc::{format, vec};

word_enum! {
    /// An error case of the comparison.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Case: "comparison cases" {
        /// Constant biases on every axis: 0.01 °/h gyros, 100 µg accelerometers.
        Biases => "biases",
        /// Scale-factor and axis-misalignment errors only.
        ScaleMisalignment => "scale-misalignment",
        /// The biases with the paper's g-s tilt [1.2°, 1.3°, 1.5°].
        BiasesTilted => "biases-tilted",
    }
}

/// The cases in the order of the report.
pub const CASES: [Case; 3] = [Case::Biases, Case::ScaleMisalignment, Case::BiasesTilted];

/// Gyro bias of the bias cases, °/h (PSINS's demo).
pub const GYRO_BIAS_DPH: f64 = 0.01;
/// Accelerometer bias of the bias cases, µg (PSINS's demo).
pub const ACCEL_BIAS_UG: f64 = 100.0;
/// Scale-factor error of every gyro and accelerometer in `scale-misalignment`, ppm.
pub const SCALE_PPM: f64 = 20.0;
/// Axis misalignment of every sensor in `scale-misalignment` (both angles), arcsec.
pub const MISALIGNMENT_ARCSEC: f64 = 10.0;
/// The paper's g-s tilt [α, β, γ], °.
pub const PAPER_TILT_DEG: [f64; 3] = [1.2, 1.3, 1.5];
/// The IMU rate of the comparison, Hz: PSINS's demos run at 10 Hz, and a 24 h run at 10 Hz
/// turns the table by at most 0.6° per sample at 6 °/s.
pub const IMU_RATE_HZ: f64 = 10.0;
/// The logged instants, Hz: one a minute, 70 points per Schuler period.
pub const LOG_RATE_HZ: f64 = 1.0 / 60.0;

impl Case {
    /// The scenario overrides of this case, on top of the common ones of [`case_scenario`].
    pub fn overrides(self) -> Vec<(String, String)> {
        let biases = [
            (
                "imu.gyro.bias_dph",
                format!("[{GYRO_BIAS_DPH}, {GYRO_BIAS_DPH}, {GYRO_BIAS_DPH}]"),
            ),
            (
                "imu.accel.bias_ug",
                format!("[{ACCEL_BIAS_UG}, {ACCEL_BIAS_UG}, {ACCEL_BIAS_UG}]"),
            ),
        ];
        let [a, b, g] = PAPER_TILT_DEG;
        let pairs: Vec<(&str, String)> = match self {
            Case::Biases => biases.to_vec(),
            Case::ScaleMisalignment => {
                let sf = format!("[{SCALE_PPM}, {SCALE_PPM}, {SCALE_PPM}]");
                let m = MISALIGNMENT_ARCSEC;
                let mis = format!("[[{m}, {m}], [{m}, {m}], [{m}, {m}]]");
                vec![
                    ("imu.gyro.scale_factor_ppm", sf.clone()),
                    ("imu.gyro.misalignment_arcsec", mis.clone()),
                    ("imu.accel.scale_factor_ppm", sf),
                    ("imu.accel.misalignment_arcsec", mis),
                ]
            }
            Case::BiasesTilted => {
                let mut v = biases.to_vec();
                v.push(("turntable.tilt_gs_deg", format!("[{a}, {b}, {g}]")));
                v
            }
        };
        pairs
            .into_iter()
            .map(|(k, v)| (String::from(k), v))
            .collect()
    }
}

/// The scenario of one comparison run: `base` (a static scenario) with an ideal IMU at
/// [`IMU_RATE_HZ`], the equivalent mode, the traditional structure, every tilt zero, `hours`
/// long, the case's errors, then `scheme` (the overrides that command the scheme), all
/// applied together and validated as a whole.
pub fn case_scenario(
    base: &Scenario,
    case: Case,
    hours: f64,
    scheme: &[(String, String)],
) -> Result<Scenario, ScenarioError> {
    let mut pairs: Vec<(String, String)> = [
        ("imu.preset", "\"ideal\"".into()),
        ("imu.rate_hz", format!("{IMU_RATE_HZ}")),
        ("nav.mode", "\"equivalent\"".into()),
        ("nav.vertical", "\"fixed\"".into()),
        ("turntable.structure", "\"traditional\"".into()),
        ("turntable.tilt_gs_deg", "[0, 0, 0]".into()),
        ("turntable.tilt_sf_deg", "[0, 0, 0]".into()),
        ("turntable.fixed_to_body_deg", "[0, 0, 0]".into()),
        ("duration_s", format!("{}", hours * 3600.0)),
    ]
    .into_iter()
    .map(|(k, v): (&str, String)| (String::from(k), v))
    .collect();
    pairs.extend(case.overrides());
    pairs.extend_from_slice(scheme);
    base.with_overrides(&pairs)
}

/// One run of the comparison: its history and statistics, simulated and predicted.
#[derive(Clone, Debug)]
pub struct Run {
    /// The scheme's label (a preset's name, or a scheme file's).
    pub scheme: String,
    /// The case.
    pub case: Case,
    /// The simulated errors at the logged instants: (t, values in the order of
    /// [`crate::nav::errors::QUANTITIES`]).
    pub simulated: Vec<(f64, [f64; N_QUANTITIES])>,
    /// The predicted mean and 1σ at the same instants.
    pub predicted: Vec<PredictionSample>,
    /// The simulation's statistics.
    pub summary: Summary,
    /// The prediction's statistics.
    pub prediction: Prediction,
}

/// Simulates and predicts `cfg` (one run of the comparison), logging at [`LOG_RATE_HZ`];
/// `None` if `stop` asked to stop.
pub fn run(scheme: &str, case: Case, cfg: &SimConfig, stop: &dyn Fn() -> bool) -> Option<Run> {
    let mut simulated = Vec::new();
    let mut predicted = Vec::new();
    let (summary, prediction) = run_with_prediction(
        cfg,
        LOG_RATE_HZ,
        &mut |s: &Sample| simulated.push((s.errors.t, s.errors.values)),
        &mut |p: &PredictionSample| predicted.push(*p),
        stop,
    )
    .ok()?;
    Some(Run {
        scheme: String::from(scheme),
        case,
        simulated,
        predicted,
        summary,
        prediction,
    })
}
