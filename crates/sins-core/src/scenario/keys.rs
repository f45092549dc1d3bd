//! The scenario keys in one table: section, name, unit, range, default and meaning of every
//! key a scenario file may hold. The numeric ranges are the parser's own [`Range`]s and the
//! word lists the enums' own [`Word::WORDS`], so the reference page cannot state a bound or a
//! word the reader does not apply. `scenarios/README.md` shows each section's table as
//! [`section_table`] renders it; a test compares the page with the rendering and
//! `SINSROT_BLESS=1` rewrites the page's tables from it. The parser's key checks read the
//! same table ([`allowed`]), so a key it accepts is a key the page documents.

// The parser reads only `section` and `key` (through `allowed`); the other columns are the
// reference page's, rendered by this module's test, which compares and blesses the page.
#![cfg_attr(not(test), allow(dead_code))]

use super::ranges::{
    Range, ALIGN_ATT_SIGMA, ALIGN_DURATION, AMPLITUDE, A_BIAS, A_RW, A_SIGMA, A_VRW, DWELL,
    ENC_BIAS, ENC_RESOLUTION, ENC_SCALE, G_ARW, G_BIAS, G_RW, G_SIGMA, HEADING, HEIGHT, IMU_RATE,
    INIT_ATT, INIT_POS, INIT_VEL, LAT, LOG_RATE, LON, MAX_ACCEL, MISALIGN, PITCH, RESIDUAL, ROLL,
    RUN_DURATION, SCALE, SEG_ACCEL, SEG_DURATION, SEG_RATE, SPEED, STEP, STEP_ANGLE, STEP_DURATION,
    STEP_DWELL, STEP_RATE, SWAY, SWAY_PERIOD, TABLE_RATE, TABLE_RATE_ERR, TAU, TILT, ZUPT_SIGMA,
};
use super::{Preset, ScheduleKind};
use crate::model::words::Word;
use crate::nav::align::{AlignTable, Feedback as AlignFeedback, Method as AlignMethod};
use crate::nav::{FidelityMode, Initialisation, VerticalChannel};
use crate::table::scheme::{GimbalAxis, OuterAxis, SchemePreset};
use crate::table::turntable::{AssumedGeometry, Structure, TiltedSensors};
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

/// What a key's range column says.
#[derive(Clone, Copy)]
pub(crate) enum Lim {
    /// A number (or each element of an array) in the parser's range, then a note
    /// (`" each"`, `"; non-zero unless …"`).
    Num(&'static Range, &'static str),
    /// One of an enum's words, then a note.
    Words(&'static [&'static str], &'static str),
    /// Anything else (a name's characters, a seed's integers, a boolean), in words.
    Text(&'static str),
    /// A sub-table (`[imu.gyro]` in `[imu]`): a key of its section, with a table of its own.
    SubTable,
}

/// One key of a scenario file.
#[derive(Clone, Copy)]
pub(crate) struct KeyDoc {
    /// The section's path: `""` for the top level, `"imu.gyro"`, `"turntable.steps"`, ….
    pub section: &'static str,
    /// The key's name inside its section.
    pub key: &'static str,
    /// Its unit as the page writes it (`–` for none).
    pub unit: &'static str,
    /// What values it takes.
    pub range: Lim,
    /// Its default, as the page writes it (`preset` where the IMU preset decides).
    pub default: &'static str,
    /// What it means.
    pub meaning: &'static str,
}

impl KeyDoc {
    /// The key `key` of `section` that is the sub-table `[section.key]`.
    const fn sub_table(section: &'static str, key: &'static str) -> Self {
        Self {
            section,
            key,
            unit: "",
            range: Lim::SubTable,
            default: "",
            meaning: "",
        }
    }
}

/// The keys `section` accepts, in the table's order (the order messages list them in).
pub(crate) fn allowed(section: &str) -> Vec<&'static str> {
    KEYS.iter()
        .filter(|k| k.section == section)
        .map(|k| k.key)
        .collect()
}

/// The page's sections, in its order, with the heading of their range column.
pub(crate) const SECTIONS: &[(&str, &str)] = &[
    ("", "range"),
    ("start", "range"),
    ("segment", "range"),
    ("imu", "range"),
    ("imu.gyro", "range (each element)"),
    ("imu.accel", "range (each element)"),
    ("turntable", "range"),
    ("turntable.steps", "range"),
    ("nav", "range"),
    ("nav.calibration", "range (each element)"),
    ("alignment", "range"),
    ("output", "range"),
];

/// Every key, section by section in the page's order.
pub(crate) const KEYS: &[KeyDoc] = &[
    KeyDoc {
        section: "",
        key: "name",
        unit: "–",
        range: Lim::Text("1-64 characters of `A-Z a-z 0-9 _ . -`, not `.` or `..`"),
        default: "`\"run\"`",
        meaning: "run name, used in output file names",
    },
    KeyDoc {
        section: "",
        key: "duration_s",
        unit: "s",
        range: Lim::Num(&RUN_DURATION, " (30 days)"),
        default: "3600",
        meaning: "length of the run",
    },
    KeyDoc {
        section: "",
        key: "seed",
        unit: "–",
        range: Lim::Text("integer [0, 2⁶³−1]"),
        default: "0",
        meaning: "random seed (same seed ⇒ same run)",
    },
    KeyDoc::sub_table("", "start"),
    KeyDoc::sub_table("", "segment"),
    KeyDoc::sub_table("", "imu"),
    KeyDoc::sub_table("", "turntable"),
    KeyDoc::sub_table("", "nav"),
    KeyDoc::sub_table("", "alignment"),
    KeyDoc::sub_table("", "output"),
    KeyDoc {
        section: "start",
        key: "lat_deg",
        unit: "°",
        range: Lim::Num(&LAT, ""),
        default: "20",
        meaning: "geodetic latitude (WGS-84)",
    },
    KeyDoc {
        section: "start",
        key: "lon_deg",
        unit: "°",
        range: Lim::Num(&LON, ""),
        default: "110",
        meaning: "longitude",
    },
    KeyDoc {
        section: "start",
        key: "height_m",
        unit: "m",
        range: Lim::Num(&HEIGHT, ""),
        default: "500",
        meaning: "height above the ellipsoid",
    },
    KeyDoc {
        section: "start",
        key: "roll_deg",
        unit: "°",
        range: Lim::Num(&ROLL, ""),
        default: "0",
        meaning: "roll, right wing down positive",
    },
    KeyDoc {
        section: "start",
        key: "pitch_deg",
        unit: "°",
        range: Lim::Num(&PITCH, ""),
        default: "0",
        meaning: "pitch, nose up positive",
    },
    KeyDoc {
        section: "start",
        key: "heading_deg",
        unit: "°",
        range: Lim::Num(&HEADING, ""),
        default: "0",
        meaning: "heading, clockwise from north",
    },
    KeyDoc {
        section: "start",
        key: "speed_mps",
        unit: "m/s",
        range: Lim::Num(&SPEED, ""),
        default: "0",
        meaning: "speed along the body forward (y) axis",
    },
    KeyDoc {
        section: "segment",
        key: "duration_s",
        unit: "s",
        range: Lim::Num(&SEG_DURATION, ", **required**"),
        default: "–",
        meaning: "length of the segment",
    },
    KeyDoc {
        section: "segment",
        key: "roll_rate_dps",
        unit: "°/s",
        range: Lim::Num(&SEG_RATE, ""),
        default: "0",
        meaning: "roll rate",
    },
    KeyDoc {
        section: "segment",
        key: "pitch_rate_dps",
        unit: "°/s",
        range: Lim::Num(&SEG_RATE, ""),
        default: "0",
        meaning: "pitch rate",
    },
    KeyDoc {
        section: "segment",
        key: "heading_rate_dps",
        unit: "°/s",
        range: Lim::Num(&SEG_RATE, ""),
        default: "0",
        meaning: "heading rate (must be 0 in a coordinated turn)",
    },
    KeyDoc {
        section: "segment",
        key: "accel_mps2",
        unit: "m/s²",
        range: Lim::Num(&SEG_ACCEL, ""),
        default: "0",
        meaning: "acceleration along track",
    },
    KeyDoc {
        section: "segment",
        key: "coordinated_turn",
        unit: "–",
        range: Lim::Text("`true` / `false`"),
        default: "`false`",
        meaning: "heading rate = g·tan(roll)/speed (g = 9.80665 m/s², standard gravity, so the command does not depend on position) instead of `heading_rate_dps`",
    },
    KeyDoc {
        section: "imu",
        key: "rate_hz",
        unit: "Hz",
        range: Lim::Num(&IMU_RATE, ""),
        default: "50",
        meaning: "IMU sample rate (one Δθ, Δv pair per 1/rate_hz)",
    },
    KeyDoc {
        section: "imu",
        key: "preset",
        unit: "–",
        range: Lim::Words(<Preset as Word>::WORDS, ""),
        default: "`ideal`",
        meaning: "starting values of `[imu.gyro]` and `[imu.accel]`, see [Presets](#presets)",
    },
    KeyDoc::sub_table("imu", "gyro"),
    KeyDoc::sub_table("imu", "accel"),
    KeyDoc {
        section: "imu.gyro",
        key: "bias_dph",
        unit: "°/h",
        range: Lim::Num(&G_BIAS, ""),
        default: "preset",
        meaning: "constant bias",
    },
    KeyDoc {
        section: "imu.gyro",
        key: "turn_on_dph",
        unit: "°/h",
        range: Lim::Num(&G_SIGMA, ""),
        default: "preset",
        meaning: "1σ of the turn-on bias, drawn once per run",
    },
    KeyDoc {
        section: "imu.gyro",
        key: "markov_sigma_dph",
        unit: "°/h",
        range: Lim::Num(&G_SIGMA, ""),
        default: "preset",
        meaning: "stationary 1σ of the first-order Gauss-Markov bias",
    },
    KeyDoc {
        section: "imu.gyro",
        key: "markov_tau_s",
        unit: "s",
        range: Lim::Num(&TAU, ", and > 0 on every axis whose `markov_sigma_dph` > 0"),
        default: "preset",
        meaning: "correlation time of the Gauss-Markov bias",
    },
    KeyDoc {
        section: "imu.gyro",
        key: "arw_dpsh",
        unit: "°/√h",
        range: Lim::Num(&G_ARW, ""),
        default: "preset",
        meaning: "angle random walk (white rate noise)",
    },
    KeyDoc {
        section: "imu.gyro",
        key: "bias_rw_dphpsh",
        unit: "°/h/√h",
        range: Lim::Num(&G_RW, ""),
        default: "preset",
        meaning: "bias (rate) random walk",
    },
    KeyDoc {
        section: "imu.gyro",
        key: "scale_factor_ppm",
        unit: "ppm",
        range: Lim::Num(&SCALE, ""),
        default: "preset",
        meaning: "scale-factor error",
    },
    KeyDoc {
        section: "imu.gyro",
        key: "misalignment_arcsec",
        unit: "arcsec",
        range: Lim::Num(&MISALIGN, ""),
        default: "preset",
        meaning: "axis misalignment, three pairs, see below",
    },
    KeyDoc {
        section: "imu.accel",
        key: "bias_ug",
        unit: "µg",
        range: Lim::Num(&A_BIAS, ""),
        default: "preset",
        meaning: "constant bias",
    },
    KeyDoc {
        section: "imu.accel",
        key: "turn_on_ug",
        unit: "µg",
        range: Lim::Num(&A_SIGMA, ""),
        default: "preset",
        meaning: "1σ of the turn-on bias, drawn once per run",
    },
    KeyDoc {
        section: "imu.accel",
        key: "markov_sigma_ug",
        unit: "µg",
        range: Lim::Num(&A_SIGMA, ""),
        default: "preset",
        meaning: "stationary 1σ of the first-order Gauss-Markov bias",
    },
    KeyDoc {
        section: "imu.accel",
        key: "markov_tau_s",
        unit: "s",
        range: Lim::Num(&TAU, ", and > 0 on every axis whose `markov_sigma_ug` > 0"),
        default: "preset",
        meaning: "correlation time of the Gauss-Markov bias",
    },
    KeyDoc {
        section: "imu.accel",
        key: "vrw_ugpsHz",
        unit: "µg/√Hz",
        range: Lim::Num(&A_VRW, ""),
        default: "preset",
        meaning: "velocity random walk (white specific-force noise)",
    },
    KeyDoc {
        section: "imu.accel",
        key: "bias_rw_ugpsh",
        unit: "µg/√h",
        range: Lim::Num(&A_RW, ""),
        default: "preset",
        meaning: "bias random walk",
    },
    KeyDoc {
        section: "imu.accel",
        key: "scale_factor_ppm",
        unit: "ppm",
        range: Lim::Num(&SCALE, ""),
        default: "preset",
        meaning: "scale-factor error",
    },
    KeyDoc {
        section: "imu.accel",
        key: "misalignment_arcsec",
        unit: "arcsec",
        range: Lim::Num(&MISALIGN, ""),
        default: "preset",
        meaning: "axis misalignment, three pairs, see below",
    },
    KeyDoc {
        section: "turntable",
        key: "schedule",
        unit: "–",
        range: Lim::Words(<ScheduleKind as Word>::WORDS, ""),
        default: "`none`",
        meaning: "how the table turns",
    },
    KeyDoc {
        section: "turntable",
        key: "rate_dps",
        unit: "°/s",
        range: Lim::Num(&TABLE_RATE, "; non-zero unless `schedule = \"none\"`; > 0 for `reciprocating`"),
        default: "6",
        meaning: "commanded table rate Ω (sign = direction)",
    },
    KeyDoc {
        section: "turntable",
        key: "rate_error_dps",
        unit: "°/s",
        range: Lim::Num(&TABLE_RATE_ERR, ", with |rate_dps| + rate_error_dps > 0"),
        default: "0",
        meaning: "rate error δΩ, added to the magnitude of the commanded rate",
    },
    KeyDoc {
        section: "turntable",
        key: "amplitude_deg",
        unit: "°",
        range: Lim::Num(&AMPLITUDE, ""),
        default: "360",
        meaning: "`reciprocating`: angle swept each way (+ first, then back)",
    },
    KeyDoc {
        section: "turntable",
        key: "step_deg",
        unit: "°",
        range: Lim::Num(&STEP, ""),
        default: "180",
        meaning: "`indexed`: angle of one step",
    },
    KeyDoc {
        section: "turntable",
        key: "dwell_s",
        unit: "s",
        range: Lim::Num(&DWELL, ""),
        default: "0",
        meaning: "`indexed`: dwell after each step",
    },
    KeyDoc {
        section: "turntable",
        key: "structure",
        unit: "–",
        range: Lim::Words(<Structure as Word>::WORDS, ""),
        default: "`modified`",
        meaning: "sensor placement: `modified` = the paper's §1.2 (z gyro and z accelerometer on the fixed layer), `traditional` = all six on the rotating layer",
    },
    KeyDoc {
        section: "turntable",
        key: "tilted_sensors",
        unit: "–",
        range: Lim::Words(<TiltedSensors as Word>::WORDS, ""),
        default: "`all`",
        meaning: "which rotating sensors the g-s tilt moves: `all` = gyros and accelerometers of the rotating layer alike sit on the tilted sensor frame g; `gyros` = only the gyros, the rotating accelerometers sit on the untilted rotating layer s (their frame is s, not g). The physical-mode computer knows the placement and turns the accelerometer increments into g with the C_s^g of its assumed geometry (`nominal`: none); the equivalent mode carries their errors through C_s^b. With a zero g-s tilt the two are the same, bit for bit",
    },
    KeyDoc {
        section: "turntable",
        key: "tilt_gs_deg",
        unit: "°",
        range: Lim::Num(&TILT, " each"),
        default: "[0, 0, 0]",
        meaning: "true g-s misalignment [α, β, γ] of the paper's eq. (6)",
    },
    KeyDoc {
        section: "turntable",
        key: "tilt_sf_deg",
        unit: "°",
        range: Lim::Num(&TILT, " each"),
        default: "[0, 0, 0]",
        meaning: "true s-f misalignment [a, b, c] of the paper's eq. (10)",
    },
    KeyDoc {
        section: "turntable",
        key: "fixed_to_body_deg",
        unit: "°",
        range: Lim::Num(&TILT, " each"),
        default: "[0, 0, 0]",
        meaning: "mounting of the fixed layer in the body [x, y, z], C_f^b = R_z(z)·R_x(x)·R_y(y)",
    },
    KeyDoc {
        section: "turntable",
        key: "encoder_bias_arcsec",
        unit: "arcsec",
        range: Lim::Num(&ENC_BIAS, ""),
        default: "0",
        meaning: "encoder reading offset (a calibrated computer subtracts it, see `nav.assumed_geometry`)",
    },
    KeyDoc {
        section: "turntable",
        key: "encoder_scale_ppm",
        unit: "ppm",
        range: Lim::Num(&ENC_SCALE, ""),
        default: "0",
        meaning: "encoder scale-factor error",
    },
    KeyDoc {
        section: "turntable",
        key: "encoder_resolution_arcsec",
        unit: "arcsec",
        range: Lim::Num(&ENC_RESOLUTION, ""),
        default: "0",
        meaning: "encoder resolution: the reading is rounded to the nearest multiple (0 = a continuous reading). A 20-bit encoder resolves 1.24″",
    },
    KeyDoc {
        section: "turntable",
        key: "outer_tilt_deg",
        unit: "°",
        range: Lim::Num(&TILT, " each"),
        default: "[0, 0, 0]",
        meaning: "dual-axis table: tilt [a, b, c] of the outer axis's bearing against the fixed layer (the matrix of eq. 10). On a dual-axis table `tilt_sf_deg` is the inner axis's tilt on the outer gimbal: its component toward the outer axis is the two axes' non-orthogonality",
    },
    KeyDoc {
        section: "turntable",
        key: "outer_rate_error_dps",
        unit: "°/s",
        range: Lim::Num(&TABLE_RATE_ERR, ""),
        default: "0",
        meaning: "dual-axis table: the outer axis's rate error, added to the magnitude of its commanded rate",
    },
    KeyDoc {
        section: "turntable",
        key: "outer_encoder_bias_arcsec",
        unit: "arcsec",
        range: Lim::Num(&ENC_BIAS, ""),
        default: "0",
        meaning: "dual-axis table: the outer encoder's offset",
    },
    KeyDoc {
        section: "turntable",
        key: "outer_encoder_scale_ppm",
        unit: "ppm",
        range: Lim::Num(&ENC_SCALE, ""),
        default: "0",
        meaning: "dual-axis table: the outer encoder's scale-factor error",
    },
    KeyDoc {
        section: "turntable",
        key: "outer_encoder_resolution_arcsec",
        unit: "arcsec",
        range: Lim::Num(&ENC_RESOLUTION, ""),
        default: "0",
        meaning: "dual-axis table: the outer encoder's resolution",
    },
    KeyDoc {
        section: "turntable",
        key: "scheme",
        unit: "–",
        range: Lim::Words(<SchemePreset as Word>::WORDS, ""),
        default: "absent",
        meaning: "a named scheme commanding the table instead of `schedule` (see [Schemes](#schemes-scheme-turntablesteps)); not with `schedule` other than `none`, not with `[[turntable.steps]]`",
    },
    KeyDoc {
        section: "turntable",
        key: "steps",
        unit: "–",
        range: Lim::Text("one or more `[[turntable.steps]]` tables (below)"),
        default: "absent",
        meaning: "a custom scheme, repeated cyclically",
    },
    KeyDoc {
        section: "turntable",
        key: "max_accel_dps2",
        unit: "°/s²",
        range: Lim::Num(&MAX_ACCEL, ""),
        default: "absent = unbounded",
        meaning: "angular acceleration limit of each gimbal axis: every turn ramps its rate at this acceleration (trapezoid, or triangle when the angle is short); a step given by `duration_s` keeps its duration",
    },
    KeyDoc {
        section: "turntable",
        key: "outer_axis",
        unit: "–",
        range: Lim::Words(<OuterAxis as Word>::WORDS, ""),
        default: "`y`",
        meaning: "the axis of the fixed layer f the outer gimbal axis lies along (PSINS's \"Y-Z\" table is `y`)",
    },
    KeyDoc {
        section: "turntable.steps",
        key: "axis",
        unit: "–",
        range: Lim::Words(<GimbalAxis as Word>::WORDS, ""),
        default: "required",
        meaning: "the gimbal axis that turns (the other dwells)",
    },
    KeyDoc {
        section: "turntable.steps",
        key: "angle_deg",
        unit: "°",
        range: Lim::Num(&STEP_ANGLE, ", ≠ 0"),
        default: "required",
        meaning: "the angle, right-handed about the gimbal axis (sign = sense)",
    },
    KeyDoc {
        section: "turntable.steps",
        key: "rate_dps",
        unit: "°/s",
        range: Lim::Num(&STEP_RATE, ""),
        default: "–",
        meaning: "cruise rate; exactly one of `rate_dps` and `duration_s`",
    },
    KeyDoc {
        section: "turntable.steps",
        key: "duration_s",
        unit: "s",
        range: Lim::Num(&STEP_DURATION, ""),
        default: "–",
        meaning: "the turn's time, kept exactly; its cruise rate must stay within 360 °/s",
    },
    KeyDoc {
        section: "turntable.steps",
        key: "dwell_before_s",
        unit: "s",
        range: Lim::Num(&STEP_DWELL, ""),
        default: "0",
        meaning: "dwell before the turn",
    },
    KeyDoc {
        section: "turntable.steps",
        key: "dwell_after_s",
        unit: "s",
        range: Lim::Num(&STEP_DWELL, ""),
        default: "0",
        meaning: "dwell after the turn",
    },
    KeyDoc {
        section: "nav",
        key: "mode",
        unit: "–",
        range: Lim::Words(<FidelityMode as Word>::WORDS, ""),
        default: "`equivalent`",
        meaning: "fidelity: `equivalent` = the paper's model (sensor errors carried into the body through the true geometry); `physical` = each sensor measures its own layer's motion, the computer rebuilds body increments from the encoder and the assumed geometry",
    },
    KeyDoc {
        section: "nav",
        key: "init",
        unit: "–",
        range: Lim::Words(<Initialisation as Word>::WORDS, ""),
        default: "`aligned`",
        meaning: "physical mode: how the computer starts the sensor frame g it navigates. `aligned` = as an initial alignment does, at g's true attitude C_b^n(0)·C_g^b(true geometry, θ(0)) with the true velocity and position, so geometry errors act only through what the computer does afterwards (the body attitude it reports, the increments it rebuilds); `body` = the true body attitude taken through the assumed geometry, C_b^n(0)·Ĉ_g^b(θ̂(0)), so an uncalibrated computer starts g misaligned by the geometry error; `self-align` = the computer aligns itself first from its own sensors, standing at the start point for `alignment.duration_s` (`[alignment]`, both modes: g in the physical mode, b in the equivalent mode). The `init_*_err` keys apply on top of each. `aligned` and `body` have no effect in the equivalent mode, nor for a computer that knows its table (`true`, or zero residuals)",
    },
    KeyDoc {
        section: "nav",
        key: "assumed_geometry",
        unit: "–",
        range: Lim::Words(<AssumedGeometry as Word>::WORDS, ""),
        default: "`nominal`",
        meaning: "geometry the navigation computer assumes: `nominal` = coincident frames and no encoder offset (uncalibrated table), `true` = the true geometry and encoder offset (perfect calibration), `calibrated` = the true values less the residuals of `[nav.calibration]` (required with it, not allowed without it). `--set nav.assumed_geometry=true` works although `true` reads as a TOML boolean",
    },
    KeyDoc::sub_table("nav", "calibration"),
    KeyDoc {
        section: "nav",
        key: "vertical",
        unit: "–",
        range: Lim::Words(<VerticalChannel as Word>::WORDS, ""),
        default: "`fixed`",
        meaning: "vertical channel: pure inertial, held at truth, or damped by a height reference",
    },
    KeyDoc {
        section: "nav",
        key: "init_att_err_deg",
        unit: "°",
        range: Lim::Num(&INIT_ATT, " each"),
        default: "[0, 0, 0]",
        meaning: "initial attitude error [roll, pitch, heading]",
    },
    KeyDoc {
        section: "nav",
        key: "init_vel_err_mps",
        unit: "m/s",
        range: Lim::Num(&INIT_VEL, " each"),
        default: "[0, 0, 0]",
        meaning: "initial velocity error [east, north, up]",
    },
    KeyDoc {
        section: "nav",
        key: "init_pos_err_m",
        unit: "m",
        range: Lim::Num(&INIT_POS, " each"),
        default: "[0, 0, 0]",
        meaning: "initial position error [north, east, up]",
    },
    KeyDoc {
        section: "nav.calibration",
        key: "residual_gs_arcsec",
        unit: "arcsec",
        range: Lim::Num(&RESIDUAL, ""),
        default: "[0, 0, 0]",
        meaning: "residual [δα, δβ, δγ] of `turntable.tilt_gs_deg`",
    },
    KeyDoc {
        section: "nav.calibration",
        key: "residual_sf_arcsec",
        unit: "arcsec",
        range: Lim::Num(&RESIDUAL, ""),
        default: "[0, 0, 0]",
        meaning: "residual [δa, δb, δc] of `turntable.tilt_sf_deg`",
    },
    KeyDoc {
        section: "nav.calibration",
        key: "residual_fixed_to_body_arcsec",
        unit: "arcsec",
        range: Lim::Num(&RESIDUAL, ""),
        default: "[0, 0, 0]",
        meaning: "residual [δx, δy, δz] of `turntable.fixed_to_body_deg`",
    },
    KeyDoc {
        section: "nav.calibration",
        key: "residual_encoder_arcsec",
        unit: "arcsec",
        range: Lim::Num(&RESIDUAL, ", one element"),
        default: "[0]",
        meaning: "residual of the encoder offset `turntable.encoder_bias_arcsec` (the inner axis of a dual-axis table): the computer subtracts bias − residual from every reading",
    },
    KeyDoc {
        section: "nav.calibration",
        key: "residual_outer_tilt_arcsec",
        unit: "arcsec",
        range: Lim::Num(&RESIDUAL, ""),
        default: "[0, 0, 0]",
        meaning: "dual-axis table: residual of `turntable.outer_tilt_deg`",
    },
    KeyDoc {
        section: "nav.calibration",
        key: "residual_outer_encoder_arcsec",
        unit: "arcsec",
        range: Lim::Num(&RESIDUAL, ""),
        default: "0",
        meaning: "dual-axis table: residual of `turntable.outer_encoder_bias_arcsec`",
    },
    KeyDoc {
        section: "alignment",
        key: "duration_s",
        unit: "s",
        range: Lim::Num(&ALIGN_DURATION, "; above `coarse_s` with `method = kalman`, at least it with `coarse`"),
        default: "300",
        meaning: "the whole alignment: the vehicle stands at its start point this long before the run, whose segments and error histories (t = 0) begin at the hand-over",
    },
    KeyDoc {
        section: "alignment",
        key: "coarse_s",
        unit: "s",
        range: Lim::Num(&ALIGN_DURATION, ""),
        default: "60",
        meaning: "the coarse stage (analytic on a still table, inertial-frame i0 when it turns); `method = coarse` aligns coarse over the whole `duration_s`",
    },
    KeyDoc {
        section: "alignment",
        key: "method",
        unit: "–",
        range: Lim::Words(<AlignMethod as Word>::WORDS, ""),
        default: "`kalman`",
        meaning: "`kalman` = coarse, then the 12-state zero-velocity Kalman fine alignment (φ, δvⁿ, ε, ∇); `coarse` = the coarse alignment alone",
    },
    KeyDoc {
        section: "alignment",
        key: "table",
        unit: "–",
        range: Lim::Words(<AlignTable as Word>::WORDS, "; a dual-axis table only `scheme`"),
        default: "`scheme`",
        meaning: "what the turntable does meanwhile: stand at its zero, turn its inner axis continuously at `rate_dps`, or run the navigation's scheme; at the hand-over it returns to its zero and starts the navigation's scheme",
    },
    KeyDoc {
        section: "alignment",
        key: "rate_dps",
        unit: "°/s",
        range: Lim::Num(&TABLE_RATE, "; non-zero"),
        default: "`turntable.rate_dps`",
        meaning: "the rate of a `continuous` table",
    },
    KeyDoc {
        section: "alignment",
        key: "sway_deg",
        unit: "°",
        range: Lim::Num(&SWAY, " each; only [0, 0, 0] in a run yet"),
        default: "[0, 0, 0]",
        meaning: "base sway amplitudes [roll, pitch, yaw] of a parked vehicle (the core's aligner handles sway; the run's truth does not generate it yet)",
    },
    KeyDoc {
        section: "alignment",
        key: "sway_period_s",
        unit: "s",
        range: Lim::Num(&SWAY_PERIOD, ", above two IMU intervals"),
        default: "10",
        meaning: "base sway period",
    },
    KeyDoc {
        section: "alignment",
        key: "attitude_sigma_deg",
        unit: "°",
        range: Lim::Num(&ALIGN_ATT_SIGMA, " each"),
        default: "[1.5, 1.5, 3]",
        meaning: "the filter's prior 1σ of φ [E, N, U] after the coarse stage",
    },
    KeyDoc {
        section: "alignment",
        key: "gyro_bias_sigma_dph",
        unit: "°/h",
        range: Lim::Num(&G_SIGMA, ""),
        default: "0.01",
        meaning: "the filter's prior 1σ of each gyro bias",
    },
    KeyDoc {
        section: "alignment",
        key: "accel_bias_sigma_ug",
        unit: "µg",
        range: Lim::Num(&A_SIGMA, ""),
        default: "100",
        meaning: "the filter's prior 1σ of each accelerometer bias",
    },
    KeyDoc {
        section: "alignment",
        key: "arw_dpsh",
        unit: "°/√h",
        range: Lim::Num(&G_ARW, ""),
        default: "0.001",
        meaning: "the filter's angle random walk",
    },
    KeyDoc {
        section: "alignment",
        key: "vrw_ugpsHz",
        unit: "µg/√Hz",
        range: Lim::Num(&A_VRW, ""),
        default: "1",
        meaning: "the filter's velocity random walk",
    },
    KeyDoc {
        section: "alignment",
        key: "zupt_sigma_mps",
        unit: "m/s",
        range: Lim::Num(&ZUPT_SIGMA, ""),
        default: "0.01",
        meaning: "1σ of the zero-velocity measurement",
    },
    KeyDoc {
        section: "alignment",
        key: "feedback",
        unit: "–",
        range: Lim::Words(<AlignFeedback as Word>::WORDS, ""),
        default: "`attitude`",
        meaning: "what the fine alignment feeds back: the attitude only, or also the estimated biases, which the navigation then subtracts from every increment (in the sensor frame)",
    },
    KeyDoc {
        section: "output",
        key: "log_rate_hz",
        unit: "Hz",
        range: Lim::Num(&LOG_RATE, ", and ≤ `imu.rate_hz`"),
        default: "10",
        meaning: "rate of the logged (MCAP) records",
    },

];

/// A number as the page writes it: `−` for the minus sign, 10ⁿ for a power of ten from 10⁵
/// on (easier to read than its zeros).
fn number(x: f64) -> String {
    const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let sign = if x < 0.0 { "−" } else { "" };
    let m = x.abs();
    let n = m.log10().round();
    if m >= 1e5 && 10f64.powi(n as i32) == m {
        let digits: String = format!("{n}")
            .chars()
            .map(|c| SUPERSCRIPT[(c as u8 - b'0') as usize])
            .collect();
        format!("{sign}10{digits}")
    } else {
        format!("{sign}{m}")
    }
}

impl Lim {
    /// The range column's text.
    fn text(&self) -> String {
        match *self {
            Lim::Num(r, note) => {
                let (lo, lo_open, hi, hi_open) = r.bounds();
                format!(
                    "{}{}, {}{}{note}",
                    if lo_open { "(" } else { "[" },
                    number(lo),
                    number(hi),
                    if hi_open { ")" } else { "]" },
                )
            }
            Lim::Words(words, note) => {
                let quoted: Vec<String> = words.iter().map(|w| format!("`{w}`")).collect();
                format!("{}{note}", quoted.join(", "))
            }
            Lim::Text(t) => t.into(),
            Lim::SubTable => String::new(),
        }
    }
}

/// The Markdown table of one section's keys, as `scenarios/README.md` shows it.
pub(crate) fn section_table(section: &str) -> String {
    let range = SECTIONS
        .iter()
        .find(|(s, _)| *s == section)
        .map_or("range", |(_, r)| r);
    let mut out = format!("| key | unit | {range} | default | meaning |\n|---|---|---|---|---|\n");
    for k in KEYS
        .iter()
        .filter(|k| k.section == section && !matches!(k.range, Lim::SubTable))
    {
        // A `|` inside a cell would end it.
        let cell = |s: &str| s.replace('|', "\\|");
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            k.key,
            cell(k.unit),
            cell(&k.range.text()),
            cell(k.default),
            cell(k.meaning)
        ));
    }
    out
}

/// The line before each generated table of the page, naming its section.
pub(crate) fn marker(section: &str) -> String {
    let name = if section.is_empty() {
        "top level"
    } else {
        section
    };
    format!(
        "<!-- keys of {name}: generated from crates/sins-core/src/scenario/keys.rs \
         (SINSROT_BLESS=1 cargo test -p sins-core keys rewrites it) -->"
    )
}

/// `page` with the table after each section's marker replaced by its rendering; `Err` names a
/// section whose marker is missing or repeated.
pub(crate) fn render_page(page: &str) -> Result<String, String> {
    let lines: Vec<&str> = page.lines().collect();
    let mut out = String::new();
    let mut seen = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        out.push_str(lines[i]);
        out.push('\n');
        if let Some((section, _)) = SECTIONS.iter().find(|(s, _)| lines[i] == marker(s)) {
            if seen.contains(section) {
                return Err(format!("the marker of [{section}] appears twice"));
            }
            seen.push(*section);
            out.push_str(&section_table(section));
            i += 1;
            // The old table: the lines that start with `|`.
            while i < lines.len() && lines[i].starts_with('|') {
                i += 1;
            }
            continue;
        }
        i += 1;
    }
    if let Some((missing, _)) = SECTIONS.iter().find(|(s, _)| !seen.contains(s)) {
        return Err(format!("no marker for [{missing}]: `{}`", marker(missing)));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `scenarios/README.md`, from this crate's directory.
    fn page_path() -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/README.md")
    }

    #[test]
    fn the_scenarios_page_shows_the_key_table() {
        let path = page_path();
        let page = std::fs::read_to_string(&path).expect("read scenarios/README.md");
        let rendered = render_page(&page).unwrap_or_else(|e| panic!("scenarios/README.md: {e}"));
        if std::env::var_os("SINSROT_BLESS").is_some_and(|v| v == "1") {
            std::fs::write(&path, &rendered).expect("write scenarios/README.md");
            return;
        }
        if let Some((i, (want, got))) = rendered
            .lines()
            .zip(page.lines())
            .enumerate()
            .find(|(_, (a, b))| a != b)
        {
            panic!(
                "scenarios/README.md:{}: the key table is stale (run \
                 `SINSROT_BLESS=1 cargo test -p sins-core keys` to rewrite it)\n  page:  {got}\n  table: {want}",
                i + 1
            );
        }
        assert_eq!(
            rendered, page,
            "scenarios/README.md: the key tables' length differs"
        );
    }

    #[test]
    fn every_section_has_keys_and_a_key_appears_once() {
        for (section, _) in SECTIONS {
            let keys = allowed(section);
            assert!(!keys.is_empty(), "[{section}] has no keys");
            for (i, k) in keys.iter().enumerate() {
                assert!(!keys[..i].contains(k), "[{section}] lists `{k}` twice");
            }
        }
        // Every key belongs to a section the page shows.
        for k in KEYS {
            assert!(SECTIONS.iter().any(|(s, _)| *s == k.section), "{}", k.key);
        }
    }

    #[test]
    fn a_changed_table_makes_the_page_stale() {
        let page = format!("text\n{}\n| old | row |\nafter\n", marker("output"));
        // Every other marker missing: refused, naming one.
        assert!(render_page(&page).is_err_and(|e| e.contains("no marker")));
        let full: String = SECTIONS
            .iter()
            .map(|(s, _)| format!("{}\n| stale |\n\n", marker(s)))
            .collect();
        let rendered = render_page(&full).expect("every marker present");
        assert_ne!(rendered, full);
        assert!(rendered.contains("| `log_rate_hz` | Hz | (0, 1000], and ≤ `imu.rate_hz` | 10 |"));
        // Rendering is idempotent: a current page stays as it is.
        assert_eq!(render_page(&rendered).expect("current"), rendered);
    }
}
