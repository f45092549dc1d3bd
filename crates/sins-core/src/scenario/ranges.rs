//! The range of every numeric scenario key: the one bound the reader checks a value against
//! and the reference page (`keys`) prints.

use crate::table::scheme::{MAX_TABLE_ACCEL_DPS2, MAX_TABLE_RATE_DPS};
use alloc::format;
use alloc::string::String;

/// An interval of allowed values with its unit, for checks and for messages.
#[derive(Clone, Copy)]
pub(crate) struct Range {
    lo: f64,
    lo_open: bool,
    pub(super) hi: f64,
    hi_open: bool,
    unit: &'static str,
}

impl Range {
    const fn new(lo: f64, lo_open: bool, hi: f64, hi_open: bool, unit: &'static str) -> Self {
        Self {
            lo,
            lo_open,
            hi,
            hi_open,
            unit,
        }
    }
    pub(super) const fn closed(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self::new(lo, false, hi, false, unit)
    }
    pub(super) const fn sym(hi: f64, unit: &'static str) -> Self {
        Self::closed(-hi, hi, unit)
    }
    pub(super) const fn pos(hi: f64, unit: &'static str) -> Self {
        Self::new(0.0, true, hi, false, unit)
    }
    pub(super) const fn open_hi(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self::new(lo, false, hi, true, unit)
    }
    pub(super) const fn open_lo(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self::new(lo, true, hi, false, unit)
    }

    pub(super) fn contains(&self, x: f64) -> bool {
        // Inside a bound, or on it if it is closed.
        let lo_ok = x > self.lo || (x == self.lo && !self.lo_open);
        let hi_ok = x < self.hi || (x == self.hi && !self.hi_open);
        lo_ok && hi_ok
    }

    /// (lower bound, whether it is open, upper bound, whether it is open), for the key table.
    pub(super) fn bounds(&self) -> (f64, bool, f64, bool) {
        (self.lo, self.lo_open, self.hi, self.hi_open)
    }

    /// "[-3600, 3600] °/h".
    pub(super) fn interval(&self) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!(
            "{}{}, {}{}{unit}",
            if self.lo_open { "(" } else { "[" },
            self.lo,
            self.hi,
            if self.hi_open { ")" } else { "]" },
        )
    }

    /// "a finite number in [-3600, 3600] °/h".
    pub(super) fn describe(&self) -> String {
        format!("a finite number in {}", self.interval())
    }
}

// Ranges of every numeric key (`keys::KEYS` tabulates them for scenarios/README.md). Where a quantity has
// only a natural lower bound (noise densities, turn-on σ, …) a generous upper bound catches
// unit mistakes (a value in °/s typed into a °/h key) without limiting any real sensor.
pub(super) const RUN_DURATION: Range = Range::pos(crate::limits::MAX_DURATION_S, "s");
pub(super) const LAT: Range = Range::closed(-89.0, 89.0, "°");
pub(super) const LON: Range = Range::closed(-180.0, 180.0, "°");
pub(super) const HEIGHT: Range = Range::closed(-1000.0, 100_000.0, "m");
pub(super) const ROLL: Range = Range::open_lo(-180.0, 180.0, "°");
pub(super) const PITCH: Range = Range::closed(-89.0, 89.0, "°");
pub(super) const HEADING: Range = Range::open_hi(0.0, 360.0, "°");
pub(super) const SPEED: Range = Range::closed(0.0, 2000.0, "m/s");
pub(super) const SEG_DURATION: Range = Range::pos(crate::limits::MAX_DURATION_S, "s");
pub(super) const SEG_RATE: Range = Range::sym(200.0, "°/s");
pub(super) const SEG_ACCEL: Range = Range::sym(200.0, "m/s²");
pub(super) const IMU_RATE: Range = Range::closed(1.0, 10_000.0, "Hz");
pub(super) const G_BIAS: Range = Range::sym(3600.0, "°/h");
pub(super) const G_SIGMA: Range = Range::closed(0.0, 3600.0, "°/h");
pub(super) const G_ARW: Range = Range::closed(0.0, 100.0, "°/√h");
pub(super) const G_RW: Range = Range::closed(0.0, 3600.0, "°/h/√h");
pub(super) const A_BIAS: Range = Range::sym(1e6, "µg");
pub(super) const A_SIGMA: Range = Range::closed(0.0, 1e6, "µg");
pub(super) const A_VRW: Range = Range::closed(0.0, 1e5, "µg/√Hz");
pub(super) const A_RW: Range = Range::closed(0.0, 1e6, "µg/√h");
pub(super) const TAU: Range = Range::closed(0.0, 1e7, "s");
pub(super) const SCALE: Range = Range::sym(1e5, "ppm");
pub(super) const MISALIGN: Range = Range::sym(36_000.0, "arcsec");
pub(super) const TABLE_RATE: Range = Range::sym(360.0, "°/s");
pub(super) const TABLE_RATE_ERR: Range = Range::sym(1.0, "°/s");
pub(super) const AMPLITUDE: Range = Range::pos(3600.0, "°");
pub(super) const STEP: Range = Range::pos(360.0, "°");
pub(super) const DWELL: Range = Range::closed(0.0, 3600.0, "s");
pub(super) const STEP_ANGLE: Range = Range::sym(3600.0, "°");
pub(super) const STEP_RATE: Range = Range::pos(MAX_TABLE_RATE_DPS, "°/s");
pub(super) const STEP_DURATION: Range = Range::pos(86_400.0, "s");
pub(super) const STEP_DWELL: Range = Range::closed(0.0, 86_400.0, "s");
pub(super) const MAX_ACCEL: Range = Range::pos(MAX_TABLE_ACCEL_DPS2, "°/s²");
pub(super) const TILT: Range = Range::sym(10.0, "°");
pub(super) const ENC_BIAS: Range = Range::sym(36_000.0, "arcsec");
pub(super) const ENC_SCALE: Range = Range::sym(1e5, "ppm");
pub(super) const ENC_RESOLUTION: Range = Range::closed(0.0, 3600.0, "arcsec");
pub(super) const INIT_ATT: Range = Range::sym(10.0, "°");
pub(super) const INIT_VEL: Range = Range::sym(100.0, "m/s");
pub(super) const INIT_POS: Range = Range::sym(1e5, "m");
// A residual is what a calibration leaves of an angle: arcseconds to arcminutes on a real
// table. 1° (3600″) is already an uncalibrated tilt (the paper's are 1.2-1.5°), for which
// `nominal` is the model, and keeps the assumed geometry within a degree of the true one,
// where the small-angle rebuild stays well conditioned.
pub(super) const RESIDUAL: Range = Range::sym(3600.0, "arcsec");
pub(super) const LOG_RATE: Range = Range::pos(1000.0, "Hz");
// The self-alignment (`[alignment]`). A day bounds its duration (an alignment is minutes);
// a filter σ has only its natural lower bound, with the IMU keys' generous upper bounds.
pub(super) const ALIGN_DURATION: Range = Range::pos(86_400.0, "s");
pub(super) const ALIGN_ATT_SIGMA: Range = Range::closed(0.0, 180.0, "°");
pub(super) const ZUPT_SIGMA: Range = Range::pos(100.0, "m/s");
pub(super) const SWAY: Range = Range::closed(0.0, 30.0, "°");
pub(super) const SWAY_PERIOD: Range = Range::pos(3600.0, "s");
