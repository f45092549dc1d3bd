//! TOML scenario files: reading, validating, overriding, writing, and converting to SI.
//!
//! A scenario file is TOML in human units with the unit in each key's name (`lat_deg`,
//! `bias_dph`, `vrw_ugpsHz`, …, as the reported statistics carry theirs).
//! `scenarios/README.md` documents every key, its unit, range and default. This module is the
//! one place where those units are converted to the SI types the engine runs on
//! ([`Scenario::to_sim_config`]).
//!
//! Reading is strict: unknown keys, wrong types, wrong array lengths, non-finite numbers,
//! out-of-range values, unknown words and inconsistent combinations are all errors, and every
//! [`ScenarioError`] names the full key path (`imu.gyro.bias_dph[2]`, `segment[1].duration_s`),
//! the value as written and what is allowed. The text is parsed into a `toml::Table` and
//! walked by hand so that those messages are ours, not serde's.
//!
//! Overrides (`sinsrot run --set key.path=value`) are applied to the scenario's TOML tree,
//! which is then validated again as a whole; see [`Scenario::with_override`].
//!
//! Conventions, as in the rest of the crate: the navigation frame is East-North-Up, the body
//! frame right-forward-up; heading is clockwise from north; roll is right wing down
//! positive, pitch nose up positive.

mod error;
mod fields;
mod keys;
mod literal;
mod overrides;
mod parse;
mod presets;
mod ranges;
mod shipped;
mod write;

#[cfg(test)]
mod tests;

// The alignment's words, exported once, at the crate's root.
use crate::nav::align::{AlignTable, Feedback as AlignFeedback, Method as AlignMethod};
pub use error::{ScenarioError, ScenarioErrorKind};
pub use literal::{float_literal, string_literal};
pub use presets::{Preset, PresetValues};
pub use shipped::Shipped;

use crate::model::attitude::Euler;
use crate::model::earth::Position;
use crate::model::math::{ARCSEC, DEG, DPH, UG};
use crate::model::words::word_enum;
use crate::nav::align::{AlignmentConfig, SelfAlignment};
use crate::nav::{FidelityMode, InitialErrors, Initialisation, NavConfig, VerticalChannel};
use crate::sensors::sensor::{ImuErrors, SensorErrors};
use crate::sim::{ImuConfig, SimConfig};
use crate::table::scheme::{preset, Drive, OuterAxis, Scheme, SchemePreset, Step};
use crate::table::turntable::{
    AssumedGeometry, Encoder, Geometry, OuterGimbal, Residuals, Schedule, Structure, TiltedSensors,
    TurntableConfig,
};
use crate::truth::trajectory::{Segment, StartState, Trajectory};

pub use crate::table::scheme::GimbalAxis;

/// The overrides that command the table with the preset `p` instead of its schedule
/// (`sinsrot run --scheme`, one value of `sinsrot sweep --scheme`).
pub fn scheme_overrides(p: SchemePreset) -> Vec<(String, String)> {
    vec![
        ("turntable.schedule".into(), "\"none\"".into()),
        ("turntable.scheme".into(), format!("\"{p}\"")),
    ]
}

/// The overrides that command the table with the `[[steps]]` of a scheme file (`text`, read
/// from `path`; `--scheme-file`): the file holds only `[[steps]]` tables, each with the keys
/// of `[[turntable.steps]]`, which the scenario reader then validates (as
/// `turntable.steps[i].…`). A file that is not TOML, or holds other keys, is an error naming
/// the file and the key.
pub fn scheme_file_overrides(
    text: &str,
    path: &std::path::Path,
) -> Result<Vec<(String, String)>, ScenarioError> {
    let tree: toml::Table =
        toml::from_str(text).map_err(|e| ScenarioError::syntax(text, &e).in_file(path))?;
    for k in tree.keys() {
        if k != "steps" {
            return Err(
                ScenarioError::unknown_key(k, k, "a scheme file", &["steps"]).in_file(path),
            );
        }
    }
    let Some(steps) = tree.get("steps") else {
        return Err(ScenarioError::missing(
            "steps",
            "one or more [[steps]] tables (axis, angle_deg, rate_dps or duration_s, \
             dwell_before_s, dwell_after_s)"
                .into(),
        )
        .in_file(path));
    };
    Ok(vec![
        ("turntable.schedule".into(), "\"none\"".into()),
        ("turntable.steps".into(), literal::fmt_value(steps)),
    ])
}

/// The canonical form of a key path in override syntax: keys joined by `.`, array indices
/// in brackets (`segment.2.duration_s` → `segment[2].duration_s`), the form in which errors
/// name keys. A malformed path is an error naming it.
pub(crate) fn canonical_key(key_path: &str) -> Result<String, ScenarioError> {
    overrides::canonical(key_path)
}

/// A key's value in force as `Scenario::value_at` gives it.
#[derive(Clone, Debug, PartialEq)]
pub enum KeyValue {
    /// A number.
    Number(f64),
    /// A word, or the TOML literal text of an array, a table or a boolean.
    Text(String),
}

/// A complete scenario in file units (degrees, °/h, µg, ppm, arcsec, …), mirroring the file.
///
/// Values produced by [`Scenario::from_toml_str`], [`Scenario::from_file`] and the override
/// methods have been validated. The serde derives are for embedding a scenario in other
/// documents (e.g. run metadata); deserializing through serde does NOT validate, so call
/// [`Scenario::validate`] on such a value before running it.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Scenario {
    /// Run name, 1-64 characters of `[A-Za-z0-9_.-]` (used in output file names).
    pub name: String,
    /// Duration of the run, s.
    pub duration_s: f64,
    /// Random seed (0 ≤ seed ≤ 2⁶³−1, the range of a TOML integer).
    pub seed: u64,
    /// `[start]`: the start state.
    pub start: StartSpec,
    /// `[[segment]]`: the trajectory segments, in order (may be empty).
    #[cfg_attr(feature = "serde", serde(rename = "segment"))]
    pub segments: Vec<SegmentSpec>,
    /// `[imu]`, `[imu.gyro]`, `[imu.accel]`.
    pub imu: ImuSpec,
    /// `[turntable]`.
    pub turntable: TurntableSpec,
    /// `[nav]`.
    pub nav: NavSpec,
    /// `[alignment]`: the self-alignment before the run; read and written only with
    /// `nav.init = "self-align"` (the defaults otherwise).
    pub alignment: AlignmentSpec,
    /// `[output] log_rate_hz`: rate of the logged (MCAP) records, Hz. Not part of
    /// [`SimConfig`]: the sinks read it from here.
    pub log_rate_hz: f64,
}

/// `[start]`: position, attitude and speed at t = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StartSpec {
    /// Geodetic latitude, °.
    pub lat_deg: f64,
    /// Longitude, °.
    pub lon_deg: f64,
    /// Height above the WGS-84 ellipsoid, m.
    pub height_m: f64,
    /// Roll, °, right wing down positive.
    pub roll_deg: f64,
    /// Pitch, °, nose up positive.
    pub pitch_deg: f64,
    /// Heading, °, clockwise from north.
    pub heading_deg: f64,
    /// Speed along the body forward axis, m/s.
    pub speed_mps: f64,
}

/// `[[segment]]`: constant Euler-angle rates and along-track acceleration for a duration.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SegmentSpec {
    /// Duration, s (required in the file).
    pub duration_s: f64,
    /// Roll rate, °/s.
    pub roll_rate_dps: f64,
    /// Pitch rate, °/s.
    pub pitch_rate_dps: f64,
    /// Heading rate, °/s (must be 0 in a coordinated turn).
    pub heading_rate_dps: f64,
    /// Along-track acceleration, m/s².
    pub accel_mps2: f64,
    /// Coordinated turn: the engine sets the heading rate to g·tan(roll)/speed.
    pub coordinated_turn: bool,
}

/// `[imu]`: sample rate, preset and the resolved per-sensor errors.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ImuSpec {
    /// Sample rate, Hz.
    pub rate_hz: f64,
    /// The preset the error values started from (kept so that summaries can name it).
    pub preset: Preset,
    /// `[imu.gyro]`, the preset's values with the file's keys applied.
    pub gyro: GyroSpec,
    /// `[imu.accel]`, the preset's values with the file's keys applied.
    pub accel: AccelSpec,
}

/// `[imu.gyro]`: per-axis `[x, y, z]` gyro errors in file units.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GyroSpec {
    /// Constant bias, °/h.
    pub bias_dph: [f64; 3],
    /// 1σ of the turn-on bias (drawn once per run), °/h.
    pub turn_on_dph: [f64; 3],
    /// Stationary 1σ of the first-order Gauss-Markov bias, °/h.
    pub markov_sigma_dph: [f64; 3],
    /// Correlation time of the Gauss-Markov bias, s.
    pub markov_tau_s: [f64; 3],
    /// Angle random walk, °/√h.
    pub arw_dpsh: [f64; 3],
    /// Bias (rate) random walk, °/h/√h.
    pub bias_rw_dphpsh: [f64; 3],
    /// Scale-factor error, ppm.
    pub scale_factor_ppm: [f64; 3],
    /// Axis misalignment, arcsec: for sensor k the tilt towards axis (k+1)%3 then (k+2)%3,
    /// i.e. `[[xy, xz], [yz, yx], [zx, zy]]` (as `SensorErrors::misalignment`).
    pub misalignment_arcsec: [[f64; 2]; 3],
}

/// `[imu.accel]`: per-axis `[x, y, z]` accelerometer errors in file units.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AccelSpec {
    /// Constant bias, µg.
    pub bias_ug: [f64; 3],
    /// 1σ of the turn-on bias (drawn once per run), µg.
    pub turn_on_ug: [f64; 3],
    /// Stationary 1σ of the first-order Gauss-Markov bias, µg.
    pub markov_sigma_ug: [f64; 3],
    /// Correlation time of the Gauss-Markov bias, s.
    pub markov_tau_s: [f64; 3],
    /// Velocity random walk (white noise density), µg/√Hz (file key `vrw_ugpsHz`).
    #[cfg_attr(feature = "serde", serde(rename = "vrw_ugpsHz"))]
    pub vrw_ugpshz: [f64; 3],
    /// Bias random walk, µg/√h.
    pub bias_rw_ugpsh: [f64; 3],
    /// Scale-factor error, ppm.
    pub scale_factor_ppm: [f64; 3],
    /// Axis misalignment, arcsec, same layout as [`GyroSpec::misalignment_arcsec`].
    pub misalignment_arcsec: [[f64; 2]; 3],
}

word_enum! {
    /// `[turntable] schedule`: how the table turns.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum ScheduleKind: "schedules" {
        /// The table does not turn.
        None => "none",
        /// Continuous rotation at `rate_dps` (either sign).
        Continuous => "continuous",
        /// +`amplitude_deg` at `rate_dps`, back −`amplitude_deg`, repeat.
        Reciprocating => "reciprocating",
        /// Turn `step_deg` at `rate_dps`, dwell `dwell_s`, repeat.
        Indexed => "indexed",
    }
}

/// `[[turntable.steps]]`: one step of a custom scheme, in file units.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepSpec {
    /// The gimbal axis that turns.
    pub axis: GimbalAxis,
    /// The angle, ° (≠ 0; its sign is the sense).
    pub angle_deg: f64,
    /// Cruise rate magnitude, °/s (exactly one of `rate_dps` and `duration_s`).
    pub rate_dps: Option<f64>,
    /// Duration of the turn, s.
    pub duration_s: Option<f64>,
    /// Dwell before the turn, s.
    pub dwell_before_s: f64,
    /// Dwell after the turn, s.
    pub dwell_after_s: f64,
}

impl StepSpec {
    /// The step in SI units.
    pub(crate) fn to_step(self) -> Step {
        Step {
            axis: self.axis,
            angle_rad: self.angle_deg * DEG,
            drive: match (self.rate_dps, self.duration_s) {
                (Some(r), _) => Drive::Rate(r * DEG),
                (None, Some(t)) => Drive::Duration(t),
                // Validated: one of them is given.
                (None, None) => Drive::Rate(f64::NAN),
            },
            dwell_before_s: self.dwell_before_s,
            dwell_after_s: self.dwell_after_s,
        }
    }
}

/// `[turntable]`: schedule, rate error, structure, true geometry and encoder.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TurntableSpec {
    /// Rotation schedule.
    pub schedule: ScheduleKind,
    /// Commanded table rate, °/s.
    pub rate_dps: f64,
    /// Rate error δΩ added to the magnitude of the commanded rate, °/s.
    pub rate_error_dps: f64,
    /// Reciprocating: angle swept each way, °.
    pub amplitude_deg: f64,
    /// Indexed: angle of one step, °.
    pub step_deg: f64,
    /// Indexed: dwell after each step, s.
    pub dwell_s: f64,
    /// Sensor placement.
    pub structure: Structure,
    /// Which rotating sensors the g-s tilt moves: all of them, or the gyros only (the
    /// rotating accelerometers then sit on the untilted rotating layer s).
    pub tilted_sensors: TiltedSensors,
    /// g-s misalignment [α, β, γ] of the paper's eq. (6), °.
    pub tilt_gs_deg: [f64; 3],
    /// s-f misalignment [a, b, c] of the paper's eq. (10), °.
    pub tilt_sf_deg: [f64; 3],
    /// Mounting of the fixed layer in the body [x, y, z] (see [`Geometry::fixed_to_body`]), °.
    pub fixed_to_body_deg: [f64; 3],
    /// Encoder offset, arcsec.
    pub encoder_bias_arcsec: f64,
    /// Encoder scale-factor error, ppm.
    pub encoder_scale_ppm: f64,
    /// Encoder resolution (quantization step), arcsec; 0 = continuous.
    pub encoder_resolution_arcsec: f64,
    /// Dual-axis table: tilt of the outer axis's bearing against the fixed layer [a, b, c]
    /// (as the s-f tilt, eq. 10), °.
    pub outer_tilt_deg: [f64; 3],
    /// Dual-axis table: rate error of the outer axis, °/s.
    pub outer_rate_error_dps: f64,
    /// Dual-axis table: outer encoder offset, arcsec.
    pub outer_encoder_bias_arcsec: f64,
    /// Dual-axis table: outer encoder scale-factor error, ppm.
    pub outer_encoder_scale_ppm: f64,
    /// Dual-axis table: outer encoder resolution, arcsec; 0 = continuous.
    pub outer_encoder_resolution_arcsec: f64,
    /// `scheme`: a named scheme instead of `schedule` (None = not given).
    pub scheme: Option<SchemePreset>,
    /// `[[turntable.steps]]`: a custom scheme instead of `schedule` (empty = not given).
    pub steps: Vec<StepSpec>,
    /// `max_accel_dps2`: the angular acceleration limit of each gimbal axis, °/s² (None =
    /// unbounded, a step in rate: today's behaviour).
    pub max_accel_dps2: Option<f64>,
    /// `outer_axis`: the fixed-layer axis ("x" or "y") the outer gimbal axis lies along.
    pub outer_axis: OuterAxis,
}

impl TurntableSpec {
    /// The scheme this table is commanded with, resolved (SI): the preset of `scheme`, the
    /// `[[turntable.steps]]`, or None when `schedule` commands the table.
    pub(crate) fn resolved_scheme(&self) -> Option<Scheme> {
        match self.scheme {
            Some(p) => Some(preset(p, self.outer_axis)),
            None if !self.steps.is_empty() => Some(Scheme::Steps(
                self.steps.iter().copied().map(StepSpec::to_step).collect(),
            )),
            None => None,
        }
    }
    /// What commands the table, as the summary's `scheme` column spells it: the preset's
    /// name, `custom` for `[[turntable.steps]]`, otherwise the schedule's word.
    pub fn scheme_label(&self) -> &'static str {
        match self.scheme {
            Some(p) => p.as_str(),
            None if !self.steps.is_empty() => "custom",
            None => self.schedule.as_str(),
        }
    }
    /// The acceleration limit in rad/s² (`f64::INFINITY` when unbounded).
    pub fn max_accel_rps2(&self) -> f64 {
        self.max_accel_dps2.map_or(f64::INFINITY, |a| a * DEG)
    }
}

/// `[nav]`: fidelity mode, initialisation, assumed geometry and its calibration, vertical
/// channel and initial errors.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NavSpec {
    /// Fidelity mode.
    pub mode: FidelityMode,
    /// How the physical-mode computer starts the frame it navigates.
    pub init: Initialisation,
    /// The turntable geometry the navigation computer assumes.
    pub assumed_geometry: AssumedGeometry,
    /// `[nav.calibration]`: present exactly when `assumed_geometry` is `calibrated`.
    pub calibration: Option<CalibrationSpec>,
    /// Vertical channel.
    pub vertical: VerticalChannel,
    /// Initial attitude error [roll, pitch, heading], °.
    pub init_att_err_deg: [f64; 3],
    /// Initial velocity error [east, north, up], m/s.
    pub init_vel_err_mps: [f64; 3],
    /// Initial position error [north, east, up], m.
    pub init_pos_err_m: [f64; 3],
}

/// `[alignment]`: the self-alignment of `nav.init = "self-align"` in file units
/// (`docs/alignment.md`; the filter's defaults are PSINS's `alignvn`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AlignmentSpec {
    /// The whole alignment, s.
    pub duration_s: f64,
    /// Its coarse stage, s.
    pub coarse_s: f64,
    /// Coarse then Kalman, or the coarse alignment alone.
    pub method: AlignMethod,
    /// What the turntable does meanwhile.
    pub table: AlignTable,
    /// The rate of a `continuous` table, °/s (None: `turntable.rate_dps`).
    pub rate_dps: Option<f64>,
    /// Base sway amplitudes (roll, pitch, yaw), °.
    pub sway_deg: [f64; 3],
    /// Base sway period, s.
    pub sway_period_s: f64,
    /// The filter's prior 1σ of φ (E, N, U), °.
    pub attitude_sigma_deg: [f64; 3],
    /// The filter's prior 1σ of each gyro bias, °/h.
    pub gyro_bias_sigma_dph: f64,
    /// The filter's prior 1σ of each accelerometer bias, µg.
    pub accel_bias_sigma_ug: f64,
    /// The filter's angle random walk, °/√h.
    pub arw_dpsh: f64,
    /// The filter's velocity random walk, µg/√Hz (file key `vrw_ugpsHz`).
    #[cfg_attr(feature = "serde", serde(rename = "vrw_ugpsHz"))]
    pub vrw_ugpshz: f64,
    /// The zero-velocity measurement's 1σ, m/s.
    pub zupt_sigma_mps: f64,
    /// What the fine alignment feeds back, and so what the navigation compensates.
    pub feedback: AlignFeedback,
}

impl Default for AlignmentSpec {
    fn default() -> Self {
        Self {
            duration_s: 300.0,
            coarse_s: 60.0,
            method: AlignMethod::Kalman,
            table: AlignTable::Scheme,
            rate_dps: None,
            sway_deg: [0.0; 3],
            sway_period_s: 10.0,
            attitude_sigma_deg: [1.5, 1.5, 3.0],
            gyro_bias_sigma_dph: 0.01,
            accel_bias_sigma_ug: 100.0,
            arw_dpsh: 0.001,
            vrw_ugpshz: 1.0,
            zupt_sigma_mps: 0.01,
            feedback: AlignFeedback::Attitude,
        }
    }
}

impl AlignmentSpec {
    /// The settings in SI, with `table_rate_dps` (`turntable.rate_dps`) for a continuous
    /// table without a rate of its own.
    pub(crate) fn to_si(self, table_rate_dps: f64) -> SelfAlignment {
        SelfAlignment {
            config: AlignmentConfig {
                duration_s: self.duration_s,
                coarse_s: self.coarse_s,
                method: self.method,
                attitude_sigma: self.attitude_sigma_deg.map(|x| x * DEG),
                gyro_bias_sigma: self.gyro_bias_sigma_dph * DPH,
                accel_bias_sigma: self.accel_bias_sigma_ug * UG,
                arw: self.arw_dpsh * DEG / SQRT_HOUR_S,
                vrw: self.vrw_ugpshz * UG,
                zupt_sigma: self.zupt_sigma_mps,
                feedback: self.feedback,
                sway_amplitude: self.sway_deg.map(|x| x * DEG),
                sway_period_s: self.sway_period_s,
            },
            table: self.table,
            rate_rps: self.rate_dps.unwrap_or(table_rate_dps) * DEG,
        }
    }
}

/// `[nav.calibration]`: what the calibration left of each angle, arcsec (assumed = true −
/// residual).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CalibrationSpec {
    /// Residual of the g-s tilt [δα, δβ, δγ], arcsec.
    pub residual_gs_arcsec: [f64; 3],
    /// Residual of the s-f tilt [δa, δb, δc], arcsec.
    pub residual_sf_arcsec: [f64; 3],
    /// Residual of the mounting of the fixed layer in the body [δx, δy, δz], arcsec.
    pub residual_fixed_to_body_arcsec: [f64; 3],
    /// Residual of the encoder offset, arcsec (the inner axis of a dual-axis table).
    pub residual_encoder_arcsec: [f64; 1],
    /// Dual-axis table: residual of the outer bearing's tilt [δa, δb, δc], arcsec.
    pub residual_outer_tilt_arcsec: [f64; 3],
    /// Dual-axis table: residual of the outer encoder's offset, arcsec.
    pub residual_outer_encoder_arcsec: f64,
}

impl Default for StartSpec {
    fn default() -> Self {
        Self {
            lat_deg: 20.0,
            lon_deg: 110.0,
            height_m: 500.0,
            roll_deg: 0.0,
            pitch_deg: 0.0,
            heading_deg: 0.0,
            speed_mps: 0.0,
        }
    }
}

impl Default for SegmentSpec {
    /// A zero-rate segment of 1 s (the file has no default duration: it is required).
    fn default() -> Self {
        Self {
            duration_s: 1.0,
            roll_rate_dps: 0.0,
            pitch_rate_dps: 0.0,
            heading_rate_dps: 0.0,
            accel_mps2: 0.0,
            coordinated_turn: false,
        }
    }
}

impl Default for ImuSpec {
    fn default() -> Self {
        let v = Preset::Ideal.values();
        Self {
            rate_hz: 50.0,
            preset: Preset::Ideal,
            gyro: v.gyro,
            accel: v.accel,
        }
    }
}

impl Default for TurntableSpec {
    fn default() -> Self {
        Self {
            schedule: ScheduleKind::None,
            rate_dps: 6.0,
            rate_error_dps: 0.0,
            amplitude_deg: 360.0,
            step_deg: 180.0,
            dwell_s: 0.0,
            structure: Structure::Modified,
            tilted_sensors: TiltedSensors::All,
            tilt_gs_deg: [0.0; 3],
            tilt_sf_deg: [0.0; 3],
            fixed_to_body_deg: [0.0; 3],
            encoder_bias_arcsec: 0.0,
            encoder_scale_ppm: 0.0,
            encoder_resolution_arcsec: 0.0,
            outer_tilt_deg: [0.0; 3],
            outer_rate_error_dps: 0.0,
            outer_encoder_bias_arcsec: 0.0,
            outer_encoder_scale_ppm: 0.0,
            outer_encoder_resolution_arcsec: 0.0,
            scheme: None,
            steps: Vec::new(),
            max_accel_dps2: None,
            outer_axis: OuterAxis::Y,
        }
    }
}

impl Default for NavSpec {
    fn default() -> Self {
        Self {
            mode: FidelityMode::Equivalent,
            init: Initialisation::Aligned,
            assumed_geometry: AssumedGeometry::Nominal,
            calibration: None,
            vertical: VerticalChannel::Fixed,
            init_att_err_deg: [0.0; 3],
            init_vel_err_mps: [0.0; 3],
            init_pos_err_m: [0.0; 3],
        }
    }
}

impl crate::limits::RunSize for Scenario {
    fn imu_steps(&self) -> u64 {
        self.to_sim_config().steps()
    }
    fn run_duration_s(&self) -> f64 {
        self.duration_s
    }
    fn imu_rate_hz(&self) -> f64 {
        self.imu.rate_hz
    }
}

impl Default for Scenario {
    /// The scenario of an empty file: every key at its default.
    fn default() -> Self {
        Self {
            name: "run".to_string(),
            duration_s: 3600.0,
            seed: 0,
            start: StartSpec::default(),
            segments: Vec::new(),
            imu: ImuSpec::default(),
            turntable: TurntableSpec::default(),
            nav: NavSpec::default(),
            alignment: AlignmentSpec::default(),
            log_rate_hz: 10.0,
        }
    }
}

impl Scenario {
    /// Parses and validates scenario text.
    pub fn from_toml_str(text: &str) -> Result<Scenario, ScenarioError> {
        let table: toml::Table =
            toml::from_str(text).map_err(|e| ScenarioError::syntax(text, &e))?;
        parse::parse_table(&table)
    }

    /// Reads (within [`crate::limits::MAX_SCENARIO_BYTES`], see
    /// [`crate::limits::read_bounded`]), parses and validates a scenario file. Every error
    /// carries the path.
    pub fn from_file(path: &std::path::Path) -> Result<Scenario, ScenarioError> {
        let text = crate::limits::read_bounded_to_string(path, crate::limits::InputKind::Scenario)
            .map_err(|e| ScenarioError::input(&e))?;
        Self::from_toml_str(&text).map_err(|e| e.in_file(path))
    }

    /// This scenario with one key replaced; see [`Scenario::with_overrides`].
    ///
    /// (For a scheme see [`scheme_overrides`] and [`scheme_file_overrides`]: they are
    /// overrides too.)
    pub fn with_override(&self, key_path: &str, value: &str) -> Result<Scenario, ScenarioError> {
        self.with_overrides(&[(key_path.to_string(), value.to_string())])
    }

    /// This scenario with keys replaced, in order, then validated as a whole.
    ///
    /// - `key_path` is dotted: `imu.gyro.bias_dph`, `nav.mode`, `duration_s`. Array elements
    ///   are addressed by a 0-based index, as a path component or in brackets:
    ///   `segment.2.duration_s` = `segment[2].duration_s` is the third `[[segment]]`;
    ///   `imu.gyro.bias_dph.2` = `imu.gyro.bias_dph[2]` is the z gyro's bias. The index one
    ///   past the last segment appends a new segment (which then needs its `duration_s`).
    /// - `value` is a TOML literal (`6.0`, `[0.1, 0.1, 0.1]`, `"physical"`, `true`); text
    ///   that is not a TOML literal is taken as a bare string, so `nav.mode=physical` works.
    ///   (A string that looks like a number, e.g. a name `2024`, must be quoted.)
    /// - Overrides are applied to this scenario's TOML tree, in which the IMU error keys
    ///   equal to the preset's values are left out: so `imu.preset=mems` replaces every
    ///   error value that the scenario did not set differently from its preset.
    /// - A key the scenario does not have is an error like any unknown key, and the result
    ///   is validated exactly as a file is, so every error names the key path and value.
    pub fn with_overrides(&self, pairs: &[(String, String)]) -> Result<Scenario, ScenarioError> {
        let mut tree = write::to_table(self, true);
        let full = write::to_table(self, false);
        for (key, value) in pairs {
            overrides::apply(&mut tree, &full, key, value)?;
        }
        parse::parse_table(&tree)
    }

    /// Checks a scenario built by hand or deserialized through serde exactly as a file is
    /// checked.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        // The one value that the TOML tree cannot carry: a u64 seed beyond i64.
        if i64::try_from(self.seed).is_err() {
            return Err(ScenarioError::not_allowed_text(
                "seed",
                self.seed.to_string(),
                format!("an integer in [0, {}]", i64::MAX),
            ));
        }
        parse::parse_table(&write::to_table(self, false)).map(|_| ())
    }

    /// The fully resolved scenario as TOML: the preset expanded into explicit values and
    /// every key written, except `turntable.tilted_sensors` and `nav.init` at their defaults
    /// and `[nav.calibration]` for a computer that is not `calibrated` (so that the run ids,
    /// hashes of this text, of scenarios without them stay what they were). `from_toml_str(&s.to_toml())` gives back
    /// `s`.
    pub fn to_toml(&self) -> String {
        write::to_toml(self)
    }

    /// The scenario's stable identifier, `<label>-<16 hex digits>`: the label, then a hash of
    /// [`Scenario::to_toml`]. Sweeps name their runs and `--resume` finds finished runs by it,
    /// so its value is fixed: a scenario's identity is all of its resolved values, not only
    /// those a sweep varies (two runs that differ in any key must get two ids).
    pub fn run_id(&self, label: &str) -> String {
        format!("{label}-{:016x}", write::fnv1a(self.to_toml().as_bytes()))
    }

    /// Flat `(dotted key, value)` pairs of every key, in file order, for summary rows. The
    /// keys use the override syntax (`segment.0.duration_s`) and the values are valid
    /// override values (numbers in shortest exact form, words unquoted).
    pub fn parameters(&self) -> Vec<(String, String)> {
        write::parameters(self)
    }

    /// The value in force at `key_path` (override syntax, e.g. `turntable.rate_dps`,
    /// `imu.accel.bias_ug[2]`), as a summary cell shows it: a number as a number, a word
    /// as the word, anything else (an array, a table, a boolean) as its TOML literal text.
    /// An error names the key if the scenario has no such key.
    pub(crate) fn value_at(&self, key_path: &str) -> Result<KeyValue, ScenarioError> {
        let full = write::to_table_every_key(self);
        let v = overrides::get(&full, key_path).ok_or_else(|| {
            ScenarioError::bad_path(key_path, "the scenario has no such key".to_string())
        })?;
        Ok(match v {
            toml::Value::Float(x) => KeyValue::Number(*x),
            // No key in force is an integer but the seed; it reads as a number all the same.
            toml::Value::Integer(i) => KeyValue::Number(*i as f64),
            toml::Value::String(w) => KeyValue::Text(w.clone()),
            other => KeyValue::Text(literal::fmt_value(other)),
        })
    }

    /// The engine configuration in SI units. This is the one place where file units are
    /// converted: ° → rad, °/h → rad/s, °/√h → rad/√s, °/h/√h → rad/s/√s, µg → m/s²,
    /// µg/√Hz → m/s/√s, µg/√h → m/s²/√s, ppm → 1, arcsec → rad.
    ///
    /// Infallible because a scenario from this module is validated; a hand-built one is
    /// converted as it is (see [`Scenario::validate`]).
    pub fn to_sim_config(&self) -> SimConfig {
        let s = &self.start;
        let start = StartState {
            position: Position {
                lat: s.lat_deg * DEG,
                lon: s.lon_deg * DEG,
                height: s.height_m,
            },
            attitude: Euler::new(s.roll_deg * DEG, s.pitch_deg * DEG, s.heading_deg * DEG),
            speed_mps: s.speed_mps,
        };
        let segments = self
            .segments
            .iter()
            .map(|g| Segment {
                duration_s: g.duration_s,
                roll_rate_rps: g.roll_rate_dps * DEG,
                pitch_rate_rps: g.pitch_rate_dps * DEG,
                heading_rate_rps: g.heading_rate_dps * DEG,
                accel_mps2: g.accel_mps2,
                coordinated_turn: g.coordinated_turn,
            })
            .collect();
        let t = &self.turntable;
        let scheme = t.resolved_scheme();
        let from_scheme = scheme
            .as_ref()
            .filter(|_| t.max_accel_dps2.is_none())
            .and_then(Schedule::from_scheme);
        let schedule = match (from_scheme, t.schedule) {
            (Some(s), _) => s,
            (None, ScheduleKind::None) => Schedule::None,
            (None, ScheduleKind::Continuous) => Schedule::Continuous {
                rate_rps: t.rate_dps * DEG,
            },
            (None, ScheduleKind::Reciprocating) => Schedule::Reciprocating {
                rate_rps: t.rate_dps * DEG,
                amplitude_rad: t.amplitude_deg * DEG,
            },
            (None, ScheduleKind::Indexed) => Schedule::Indexed {
                rate_rps: t.rate_dps * DEG,
                step_rad: t.step_deg * DEG,
                dwell_s: t.dwell_s,
            },
        };
        let n = &self.nav;
        SimConfig {
            name: self.name.clone(),
            duration_s: self.duration_s,
            seed: self.seed,
            trajectory: Trajectory { start, segments },
            imu: ImuConfig {
                rate_hz: self.imu.rate_hz,
                errors: ImuErrors {
                    gyro: gyro_si(&self.imu.gyro),
                    accel: accel_si(&self.imu.accel),
                },
            },
            turntable: TurntableConfig {
                schedule,
                outer: OuterGimbal {
                    tilt: t.outer_tilt_deg.map(|x| x * DEG),
                    rate_error_rps: t.outer_rate_error_dps * DEG,
                    encoder: Encoder {
                        bias_rad: t.outer_encoder_bias_arcsec * ARCSEC,
                        scale_factor: t.outer_encoder_scale_ppm * PPM,
                        resolution_rad: t.outer_encoder_resolution_arcsec * ARCSEC,
                    },
                },
                rate_error_rps: t.rate_error_dps * DEG,
                structure: t.structure,
                tilted_sensors: t.tilted_sensors,
                geometry: Geometry {
                    tilt_gs: t.tilt_gs_deg.map(|x| x * DEG),
                    tilt_sf: t.tilt_sf_deg.map(|x| x * DEG),
                    fixed_to_body: t.fixed_to_body_deg.map(|x| x * DEG),
                },
                assumed: n.assumed_geometry,
                residuals: {
                    let c = n.calibration.unwrap_or_default();
                    Residuals {
                        tilt_gs: c.residual_gs_arcsec.map(|x| x * ARCSEC),
                        tilt_sf: c.residual_sf_arcsec.map(|x| x * ARCSEC),
                        fixed_to_body: c.residual_fixed_to_body_arcsec.map(|x| x * ARCSEC),
                        encoder: [
                            c.residual_encoder_arcsec[0] * ARCSEC,
                            c.residual_outer_encoder_arcsec * ARCSEC,
                        ],
                        tilt_outer: c.residual_outer_tilt_arcsec.map(|x| x * ARCSEC),
                    }
                },
                encoder: Encoder {
                    bias_rad: t.encoder_bias_arcsec * ARCSEC,
                    scale_factor: t.encoder_scale_ppm * PPM,
                    resolution_rad: t.encoder_resolution_arcsec * ARCSEC,
                },
                scheme,
                max_accel_rps2: t.max_accel_rps2(),
                outer_axis: t.outer_axis,
            },
            nav: NavConfig {
                mode: n.mode,
                vertical: n.vertical,
                init: n.init,
                initial_errors: InitialErrors {
                    attitude_rad: n.init_att_err_deg.map(|x| x * DEG),
                    velocity_mps: n.init_vel_err_mps,
                    position_m: n.init_pos_err_m,
                },
                alignment: (n.init == Initialisation::SelfAlign)
                    .then(|| self.alignment.to_si(t.rate_dps)),
            },
        }
    }
}

/// One part per million.
const PPM: f64 = 1e-6;
/// √h in √s: a density per √h is 1/60 of the same density per √s.
const SQRT_HOUR_S: f64 = 60.0;

/// Gyro errors in SI: rad/s, rad/√s, rad/s/√s, rad.
fn gyro_si(g: &GyroSpec) -> [SensorErrors; 3] {
    core::array::from_fn(|k| SensorErrors {
        bias: g.bias_dph[k] * DPH,
        turn_on_sigma: g.turn_on_dph[k] * DPH,
        markov_sigma: g.markov_sigma_dph[k] * DPH,
        markov_tau_s: g.markov_tau_s[k],
        // 1 °/√h = DEG rad / √(3600 s) = DEG/60 rad/√s.
        white_density: g.arw_dpsh[k] * DEG / SQRT_HOUR_S,
        // 1 °/h/√h = DPH rad/s / √(3600 s).
        bias_rw: g.bias_rw_dphpsh[k] * DPH / SQRT_HOUR_S,
        scale_factor: g.scale_factor_ppm[k] * PPM,
        misalignment: g.misalignment_arcsec[k].map(|x| x * ARCSEC),
    })
}

/// Accelerometer errors in SI: m/s², m/s/√s, m/s²/√s, rad.
fn accel_si(a: &AccelSpec) -> [SensorErrors; 3] {
    core::array::from_fn(|k| SensorErrors {
        bias: a.bias_ug[k] * UG,
        turn_on_sigma: a.turn_on_ug[k] * UG,
        markov_sigma: a.markov_sigma_ug[k] * UG,
        markov_tau_s: a.markov_tau_s[k],
        // 1 µg/√Hz = UG m/s² · √s = UG m/s/√s.
        white_density: a.vrw_ugpshz[k] * UG,
        // 1 µg/√h = UG m/s² / √(3600 s).
        bias_rw: a.bias_rw_ugpsh[k] * UG / SQRT_HOUR_S,
        scale_factor: a.scale_factor_ppm[k] * PPM,
        misalignment: a.misalignment_arcsec[k].map(|x| x * ARCSEC),
    })
}
