//! The vehicle's commanded motion: a start state and a list of segments.
//!
//! Velocity follows the body forward axis: v^n = speed · C_b^n · [0, 1, 0]ᵀ. Within a
//! segment the roll, pitch and heading rates and the along-track acceleration are constant
//! (in a coordinated turn the heading rate is g·tan(roll)/speed instead). After the last
//! segment the vehicle holds its attitude rates at zero and its speed constant.

use crate::model::attitude::Euler;
use crate::model::earth::Position;
use alloc::vec::Vec;

/// Start state of the vehicle, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartState {
    /// Start position (latitude and longitude in rad, height in m).
    pub position: Position,
    /// Start attitude (rad).
    pub attitude: Euler,
    /// Start speed along the body forward axis, m/s (≥ 0).
    pub speed_mps: f64,
}

/// One segment of the trajectory, SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Segment {
    /// Duration, s (> 0).
    pub duration_s: f64,
    /// Roll rate, rad/s.
    pub roll_rate_rps: f64,
    /// Pitch rate, rad/s.
    pub pitch_rate_rps: f64,
    /// Heading rate, rad/s (ignored in a coordinated turn).
    pub heading_rate_rps: f64,
    /// Acceleration along track, m/s².
    pub accel_mps2: f64,
    /// Coordinated turn: the heading rate is g·tan(roll)/speed, g the local normal gravity.
    pub coordinated_turn: bool,
}

/// A trajectory: start state and segments.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// The start state.
    pub start: StartState,
    /// The segments, in order.
    pub segments: Vec<Segment>,
}
