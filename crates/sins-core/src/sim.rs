//! The simulation driver: one run from configuration to summary (placeholder for interfaces).

use crate::nav::NavConfig;
use crate::sensor::ImuErrors;
use crate::trajectory::Trajectory;
use crate::turntable::TurntableConfig;
use alloc::string::String;

/// IMU settings.
#[derive(Clone, Debug, PartialEq)]
pub struct ImuConfig {
    /// Sample rate, Hz (one Δθ, Δv pair per 1/rate_hz seconds).
    pub rate_hz: f64,
    /// Sensor errors.
    pub errors: ImuErrors,
}

/// A complete, validated run configuration in SI units: what the engine runs.
#[derive(Clone, Debug, PartialEq)]
pub struct SimConfig {
    /// Run name (used for output file names).
    pub name: String,
    /// Duration of the run, s.
    pub duration_s: f64,
    /// Random seed of the run.
    pub seed: u64,
    /// Trajectory.
    pub trajectory: Trajectory,
    /// IMU.
    pub imu: ImuConfig,
    /// Turntable.
    pub turntable: TurntableConfig,
    /// Navigation computer.
    pub nav: NavConfig,
}
