//! IMU error presets: named sets of `[imu.gyro]` and `[imu.accel]` values in file units.
//!
//! A preset only supplies starting values: every key written in the scenario then replaces
//! the preset's value for that key (a whole per-axis array per key). The values live in
//! `const` items and are copied out by [`Preset::values`], so no scenario can change them.
//!
//! The grades other than the paper's are typical data-sheet values of that class of IMU,
//! rounded; they are meant for trade studies, not as the specification of a product.

use super::{AccelSpec, GyroSpec};
use crate::model::words::word_enum;

word_enum! {
    /// A named IMU error set.
    #[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
    pub enum Preset: "presets" {
        /// Error-free sensors: every value zero.
        #[default]
        Ideal => "ideal",
        /// The paper's §3.2 set-up with the 1 °/h gyros.
        Paper1Dph => "paper-1dph",
        /// The paper's §3.2 set-up with the 0.1 °/h gyros (Table 1).
        Paper01Dph => "paper-0.1dph",
        /// Navigation grade (ring-laser or high-end fibre-optic gyros, ~1 nmi/h class).
        Navigation => "navigation",
        /// Tactical grade (low-end fibre-optic or high-end MEMS gyros).
        Tactical => "tactical",
        /// Industrial MEMS.
        Mems => "mems",
    }
}

/// The `[imu.gyro]` and `[imu.accel]` values of a preset, file units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PresetValues {
    /// Gyro values.
    pub gyro: GyroSpec,
    /// Accelerometer values.
    pub accel: AccelSpec,
}

impl Preset {
    /// A copy of the preset's values.
    pub fn values(self) -> PresetValues {
        match self {
            Preset::Ideal => IDEAL,
            Preset::Paper1Dph => PAPER_1DPH,
            Preset::Paper01Dph => PAPER_01DPH,
            Preset::Navigation => NAVIGATION,
            Preset::Tactical => TACTICAL,
            Preset::Mems => MEMS,
        }
    }
}

const Z3: [f64; 3] = [0.0; 3];
const Z32: [[f64; 2]; 3] = [[0.0; 2]; 3];

const fn all3(x: f64) -> [f64; 3] {
    [x, x, x]
}

const fn all32(x: f64) -> [[f64; 2]; 3] {
    [[x, x], [x, x], [x, x]]
}

const ZERO_GYRO: GyroSpec = GyroSpec {
    bias_dph: Z3,
    turn_on_dph: Z3,
    markov_sigma_dph: Z3,
    markov_tau_s: Z3,
    arw_dpsh: Z3,
    bias_rw_dphpsh: Z3,
    scale_factor_ppm: Z3,
    misalignment_arcsec: Z32,
};

const ZERO_ACCEL: AccelSpec = AccelSpec {
    bias_ug: Z3,
    turn_on_ug: Z3,
    markov_sigma_ug: Z3,
    markov_tau_s: Z3,
    vrw_ugpshz: Z3,
    bias_rw_ugpsh: Z3,
    scale_factor_ppm: Z3,
    misalignment_arcsec: Z32,
};

const IDEAL: PresetValues = PresetValues {
    gyro: ZERO_GYRO,
    accel: ZERO_ACCEL,
};

/// The paper's accelerometers (§3.2 item 2): "each bias and first-order Markov process are
/// 5×10⁻⁴ g, scale factor error is 50×10⁻⁶, and installation error is 4″". We read it as a
/// constant bias of 500 µg AND a Gauss-Markov bias of σ = 500 µg on every axis. The paper
/// gives no correlation time; τ = 1800 s is our choice (half the run, so the Markov bias
/// wanders visibly within one hour without being white). The 4″ go on all six
/// misalignment entries. The paper lists no noise, so there is none.
const PAPER_ACCEL: AccelSpec = AccelSpec {
    bias_ug: all3(500.0),
    markov_sigma_ug: all3(500.0),
    markov_tau_s: all3(1800.0),
    scale_factor_ppm: all3(50.0),
    misalignment_arcsec: all32(4.0),
    ..ZERO_ACCEL
};

/// §3.2 item 1: "a kind of gyro is 1°/h": a constant bias of +1 °/h on each axis, nothing
/// else (the paper gives no gyro noise, scale factor or misalignment).
const PAPER_1DPH: PresetValues = PresetValues {
    gyro: GyroSpec {
        bias_dph: all3(1.0),
        ..ZERO_GYRO
    },
    accel: PAPER_ACCEL,
};

/// As [`PAPER_1DPH`] with 0.1 °/h gyros (the gyro of the motion cases, Table 1).
const PAPER_01DPH: PresetValues = PresetValues {
    gyro: GyroSpec {
        bias_dph: all3(0.1),
        ..ZERO_GYRO
    },
    accel: PAPER_ACCEL,
};

const NAVIGATION: PresetValues = PresetValues {
    gyro: GyroSpec {
        bias_dph: all3(0.01),
        turn_on_dph: all3(0.003),
        markov_sigma_dph: all3(0.005),
        markov_tau_s: all3(3600.0),
        arw_dpsh: all3(0.001),
        bias_rw_dphpsh: Z3,
        scale_factor_ppm: all3(5.0),
        misalignment_arcsec: all32(5.0),
    },
    accel: AccelSpec {
        bias_ug: all3(25.0),
        turn_on_ug: all3(10.0),
        markov_sigma_ug: all3(10.0),
        markov_tau_s: all3(3600.0),
        vrw_ugpshz: all3(5.0),
        bias_rw_ugpsh: Z3,
        scale_factor_ppm: all3(10.0),
        misalignment_arcsec: all32(5.0),
    },
};

const TACTICAL: PresetValues = PresetValues {
    gyro: GyroSpec {
        bias_dph: all3(1.0),
        turn_on_dph: all3(0.5),
        markov_sigma_dph: all3(0.3),
        markov_tau_s: all3(600.0),
        arw_dpsh: all3(0.05),
        bias_rw_dphpsh: Z3,
        scale_factor_ppm: all3(100.0),
        misalignment_arcsec: all32(30.0),
    },
    accel: AccelSpec {
        bias_ug: all3(200.0),
        turn_on_ug: all3(100.0),
        markov_sigma_ug: all3(50.0),
        markov_tau_s: all3(600.0),
        vrw_ugpshz: all3(50.0),
        bias_rw_ugpsh: Z3,
        scale_factor_ppm: all3(100.0),
        misalignment_arcsec: all32(30.0),
    },
};

const MEMS: PresetValues = PresetValues {
    gyro: GyroSpec {
        bias_dph: all3(10.0),
        turn_on_dph: all3(5.0),
        markov_sigma_dph: all3(3.0),
        markov_tau_s: all3(300.0),
        arw_dpsh: all3(0.3),
        bias_rw_dphpsh: all3(1.0),
        scale_factor_ppm: all3(1000.0),
        misalignment_arcsec: all32(300.0),
    },
    accel: AccelSpec {
        bias_ug: all3(2000.0),
        turn_on_ug: all3(1000.0),
        markov_sigma_ug: all3(200.0),
        markov_tau_s: all3(300.0),
        vrw_ugpshz: all3(100.0),
        bias_rw_ugpsh: all3(50.0),
        scale_factor_ppm: all3(1000.0),
        misalignment_arcsec: all32(300.0),
    },
};
