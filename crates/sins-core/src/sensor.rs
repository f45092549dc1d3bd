//! Single-axis inertial sensor error models (gyros and accelerometers).
//!
//! PLACEHOLDER: the parameter types below are the interface; the model is being written.

/// Error parameters of one single-axis sensor, SI units.
///
/// For a gyro the measured quantity is an angle increment (rad) of an angular rate (rad/s);
/// for an accelerometer a velocity increment (m/s) of a specific force (m/s²). "unit" below
/// is rad/s for gyros and m/s² for accelerometers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SensorErrors {
    /// Constant bias, unit.
    pub bias: f64,
    /// 1σ of the turn-on bias, drawn once per run, unit.
    pub turn_on_sigma: f64,
    /// Stationary 1σ of the first-order Gauss-Markov bias, unit.
    pub markov_sigma: f64,
    /// Correlation time τ of the Gauss-Markov bias, s (ignored when `markov_sigma` is 0).
    pub markov_tau_s: f64,
    /// White-noise density: angle random walk (rad/√s) or velocity random walk (m/s/√s).
    pub white_density: f64,
    /// Bias random walk (rate random walk for gyros): unit/√s.
    pub bias_rw: f64,
    /// Scale-factor error, dimensionless (1 ppm = 1e-6).
    pub scale_factor: f64,
    /// Misalignment of the sensitive axis, rad: tilt towards the next axis and towards the
    /// one after it in x→y→z→x order (for the x sensor: towards y, towards z).
    pub misalignment: [f64; 2],
}

/// Error parameters of the six sensors.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ImuErrors {
    /// x, y, z gyros; unit rad/s.
    pub gyro: [SensorErrors; 3],
    /// x, y, z accelerometers; unit m/s².
    pub accel: [SensorErrors; 3],
}
