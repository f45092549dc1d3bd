//! The alignment's settings (issue #24's `[alignment]` keys) and their check.
//!
//! Held in SI inside; the human units live only in the key names, converted once here.

use crate::model::math::{DEG, DPH, UG};
use crate::model::words::word_enum;

word_enum! {
    /// What the alignment does after the coarse stage (`alignment.method`).
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Method: "alignment methods" {
        /// Coarse alignment over `coarse_s`, then the 12-state Kalman fine alignment up to
        /// `duration_s` (the default).
        Kalman => "kalman",
        /// The coarse alignment alone, over the whole `duration_s`.
        Coarse => "coarse",
    }
}

word_enum! {
    /// What the fine alignment feeds back into the strapdown at each filter update
    /// (`alignment.feedback`).
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Feedback: "alignment feedbacks" {
        /// The attitude (and the velocity) only; the bias estimates are kept in the state
        /// (the default, PSINS's `alignvn` practice).
        Attitude => "attitude",
        /// The attitude, the velocity and the biases: the estimated ε, ∇ are subtracted from
        /// the increments from then on, in the alignment and in the navigation after it.
        AttitudeAndBiases => "attitude-and-biases",
    }
}

word_enum! {
    /// What the turntable does while the system aligns (`alignment.table`).
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum AlignTable: "alignment tables" {
        /// The table stands at its zero.
        Still => "still",
        /// The inner axis turns continuously at `alignment.rate_dps`.
        Continuous => "continuous",
        /// The table runs the navigation's own scheme (the default).
        Scheme => "scheme",
    }
}

/// Which coarse method the aligner uses. The aligner does not know the turntable, so the
/// caller picks: [`CoarseMethod::for_motion`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoarseMethod {
    /// Double-vector on the mean specific force and the mean rate: exact for a sensor frame
    /// that is still on the Earth, wrong as soon as it turns.
    Analytic,
    /// The inertial-frame (i0) method: the specific force integrated in the inertially
    /// frozen sensor frame against the Earth-fixed gravity integral, for a turning table or a
    /// swaying base.
    Inertial,
}

impl CoarseMethod {
    /// The analytic method for a still table on a still base, the inertial one otherwise.
    pub fn for_motion(table_turns: bool, base_sways: bool) -> Self {
        if table_turns || base_sways {
            Self::Inertial
        } else {
            Self::Analytic
        }
    }
}

/// The alignment settings, SI inside (rad, s, m/s², rad/√s, m/s/√s, m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlignmentConfig {
    /// Whole alignment time, s (`duration_s`, default 300).
    pub duration_s: f64,
    /// Coarse stage time, s (`coarse_s`, default 60).
    pub coarse_s: f64,
    /// Coarse alone or coarse then Kalman (`method`, default kalman).
    pub method: Method,
    /// The filter's prior 1σ of φ (E, N, U), rad (`attitude_sigma_deg`, default
    /// [1.5, 1.5, 3]°).
    pub attitude_sigma: [f64; 3],
    /// The filter's prior 1σ of each gyro bias, rad/s (`gyro_bias_sigma_dph`, default
    /// 0.01 °/h).
    pub gyro_bias_sigma: f64,
    /// The filter's prior 1σ of each accelerometer bias, m/s² (`accel_bias_sigma_ug`,
    /// default 100 µg).
    pub accel_bias_sigma: f64,
    /// The filter's angle random walk, rad/√s (`arw_dpsh`, default 0.001 °/√h).
    pub arw: f64,
    /// The filter's velocity random walk, m/s/√s (`vrw_ugpsHz`, default 1 µg/√Hz).
    pub vrw: f64,
    /// The zero-velocity measurement's 1σ, m/s (`zupt_sigma_mps`, default 0.01).
    pub zupt_sigma: f64,
    /// What is fed back (`feedback`, default attitude).
    pub feedback: Feedback,
    /// Base sway amplitudes (roll, pitch, yaw), rad (`sway_deg`, default none). The aligner
    /// does not use them; they are checked here because the period must be resolvable.
    pub sway_amplitude: [f64; 3],
    /// Base sway period, s (`sway_period_s`, default 10).
    pub sway_period_s: f64,
}

/// A self-alignment as a run performs it before it navigates (`nav.init = "self-align"`):
/// the filter's settings, what the table does meanwhile and its rate when it turns
/// continuously.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SelfAlignment {
    /// The aligner's settings.
    pub config: AlignmentConfig,
    /// What the turntable does while the system aligns.
    pub table: AlignTable,
    /// The inner axis's rate for [`AlignTable::Continuous`], rad/s.
    pub rate_rps: f64,
}

impl Default for SelfAlignment {
    /// The defaults: 300 s, coarse 60 s then Kalman, the table on its scheme.
    fn default() -> Self {
        Self {
            config: AlignmentConfig::default(),
            table: AlignTable::Scheme,
            rate_rps: 6.0 * DEG,
        }
    }
}

/// °/√h to rad/√s: 1°/√h = (π/180) rad / √(3600 s).
pub(crate) const DPSH: f64 = DEG / 60.0;

impl Default for AlignmentConfig {
    fn default() -> Self {
        Self {
            duration_s: 300.0,
            coarse_s: 60.0,
            method: Method::Kalman,
            attitude_sigma: [1.5 * DEG, 1.5 * DEG, 3.0 * DEG],
            gyro_bias_sigma: 0.01 * DPH,
            accel_bias_sigma: 100.0 * UG,
            arw: 0.001 * DPSH,
            // µg/√Hz = UG m/s² /√Hz = UG m/s/√s.
            vrw: UG,
            zupt_sigma: 0.01,
            feedback: Feedback::Attitude,
            sway_amplitude: [0.0; 3],
            sway_period_s: 10.0,
        }
    }
}

/// A setting the alignment cannot run with; names the key (in its human unit), the value
/// and what is allowed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AlignConfigError {
    /// A key whose value is out of range.
    OutOfRange {
        /// The scenario key, e.g. `"alignment.coarse_s"`.
        key: &'static str,
        /// The offending value in the key's unit.
        value: f64,
        /// What is allowed, in words.
        allowed: &'static str,
    },
}

impl core::fmt::Display for AlignConfigError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::OutOfRange {
                key,
                value,
                allowed,
            } => write!(f, "{key} = {value}: {allowed}"),
        }
    }
}

impl AlignmentConfig {
    /// Checks the settings against an IMU interval `imu_dt_s` (s). The first failure is
    /// returned, in the key's human unit.
    pub fn validate(&self, imu_dt_s: f64) -> Result<(), AlignConfigError> {
        let bad = |key, value, allowed| {
            Err(AlignConfigError::OutOfRange {
                key,
                value,
                allowed,
            })
        };
        // NaN fails every `>` test, so each check is written to reject it.
        if !(self.coarse_s > 0.0 && self.coarse_s.is_finite()) {
            return bad(
                "alignment.coarse_s",
                self.coarse_s,
                "must be a positive number of seconds",
            );
        }
        if !(self.duration_s.is_finite() && self.duration_s >= self.coarse_s) {
            return bad(
                "alignment.duration_s",
                self.duration_s,
                "must be at least alignment.coarse_s",
            );
        }
        if self.method == Method::Kalman && self.duration_s <= self.coarse_s {
            return bad(
                "alignment.duration_s",
                self.duration_s,
                "must exceed alignment.coarse_s for method = \"kalman\" (the fine stage needs time)",
            );
        }
        let sigmas: [(&'static str, f64, f64); 8] = [
            (
                "alignment.attitude_sigma_deg[0]",
                self.attitude_sigma[0],
                DEG,
            ),
            (
                "alignment.attitude_sigma_deg[1]",
                self.attitude_sigma[1],
                DEG,
            ),
            (
                "alignment.attitude_sigma_deg[2]",
                self.attitude_sigma[2],
                DEG,
            ),
            ("alignment.gyro_bias_sigma_dph", self.gyro_bias_sigma, DPH),
            ("alignment.accel_bias_sigma_ug", self.accel_bias_sigma, UG),
            ("alignment.arw_dpsh", self.arw, DPSH),
            ("alignment.vrw_ugpsHz", self.vrw, UG),
            ("alignment.zupt_sigma_mps", self.zupt_sigma, 1.0),
        ];
        for (key, v, unit) in sigmas {
            if !(v >= 0.0 && v.is_finite()) {
                return bad(key, v / unit, "must be a non-negative, finite 1σ");
            }
        }
        // The measurement noise is the only thing that keeps the update's innovation
        // covariance invertible when the velocity σ collapses: zero is a singular filter.
        if self.zupt_sigma == 0.0 {
            return bad(
                "alignment.zupt_sigma_mps",
                0.0,
                "must be positive (a zero measurement σ makes the update singular)",
            );
        }
        for (i, &a) in self.sway_amplitude.iter().enumerate() {
            if !(a >= 0.0 && a.is_finite()) {
                let key = [
                    "alignment.sway_deg[0]",
                    "alignment.sway_deg[1]",
                    "alignment.sway_deg[2]",
                ][i];
                return bad(key, a / DEG, "must be a non-negative, finite amplitude");
            }
        }
        // Sampled at the IMU rate, a sinusoid at or below two intervals is at or beyond Nyquist.
        if !(self.sway_period_s.is_finite() && self.sway_period_s > 2.0 * imu_dt_s) {
            return bad(
                "alignment.sway_period_s",
                self.sway_period_s,
                "must exceed two IMU intervals",
            );
        }
        Ok(())
    }
}
