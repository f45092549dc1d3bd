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

use Lim::{Num, Text, Words};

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

/// Builds [`KEYS`] from one row a key: `[section]` heads its section's rows, a row is
/// `key, unit, range, default, meaning;` (the columns of [`KeyDoc`]) and `key: table;` names
/// a sub-table. A macro so that a row reads as the page's row does, rather than as a
/// struct literal of six named fields.
macro_rules! key_rows {
    ($([$section:literal] $($key:literal $(: $table:ident)? $(, $unit:literal, $range:expr,
        $default:literal, $meaning:literal)?;)*)*) => {
        &[$($(key_row!($section, $key $(, $unit, $range, $default, $meaning)?),)*)*]
    };
}

/// One row of [`key_rows`].
macro_rules! key_row {
    ($section:literal, $key:literal) => {
        KeyDoc::sub_table($section, $key)
    };
    ($section:literal, $key:literal, $unit:literal, $range:expr, $default:literal,
        $meaning:literal) => {
        KeyDoc {
            section: $section,
            key: $key,
            unit: $unit,
            range: $range,
            default: $default,
            meaning: $meaning,
        }
    };
}

/// Every key, section by section in the page's order.
pub(crate) const KEYS: &[KeyDoc] = key_rows! {
    [""]
    "name", "–", Text("1-64 characters of `A-Z a-z 0-9 _ . -`, not `.` or `..`"), "`\"run\"`",
        "run name, used in output file names";
    "duration_s", "s", Num(&RUN_DURATION, " (30 days)"), "3600", "length of the run";
    "seed", "–", Text("integer [0, 2⁶³−1]"), "0", "random seed (same seed ⇒ same run)";
    "start": table;
    "segment": table;
    "imu": table;
    "turntable": table;
    "nav": table;
    "alignment": table;
    "output": table;

    ["start"]
    "lat_deg", "°", Num(&LAT, ""), "20", "geodetic latitude (WGS-84)";
    "lon_deg", "°", Num(&LON, ""), "110", "longitude";
    "height_m", "m", Num(&HEIGHT, ""), "500", "height above the ellipsoid";
    "roll_deg", "°", Num(&ROLL, ""), "0", "roll, right wing down positive";
    "pitch_deg", "°", Num(&PITCH, ""), "0", "pitch, nose up positive";
    "heading_deg", "°", Num(&HEADING, ""), "0", "heading, clockwise from north";
    "speed_mps", "m/s", Num(&SPEED, ""), "0", "speed along the body forward (y) axis";

    ["segment"]
    "duration_s", "s", Num(&SEG_DURATION, ", **required**"), "–", "length of the segment";
    "roll_rate_dps", "°/s", Num(&SEG_RATE, ""), "0", "roll rate";
    "pitch_rate_dps", "°/s", Num(&SEG_RATE, ""), "0", "pitch rate";
    "heading_rate_dps", "°/s", Num(&SEG_RATE, ""), "0",
        "heading rate (must be 0 in a coordinated turn)";
    "accel_mps2", "m/s²", Num(&SEG_ACCEL, ""), "0", "acceleration along track";
    "coordinated_turn", "–", Text("`true` / `false`"), "`false`",
        "heading rate = g·tan(roll)/speed (g = 9.80665 m/s², standard gravity, so the command does not depend on position) instead of `heading_rate_dps`";

    ["imu"]
    "rate_hz", "Hz", Num(&IMU_RATE, ""), "50", "IMU sample rate (one Δθ, Δv pair per 1/rate_hz)";
    "preset", "–", Words(<Preset as Word>::WORDS, ""), "`ideal`",
        "starting values of `[imu.gyro]` and `[imu.accel]`, see [Presets](#presets)";
    "gyro": table;
    "accel": table;

    ["imu.gyro"]
    "bias_dph", "°/h", Num(&G_BIAS, ""), "preset", "constant bias";
    "turn_on_dph", "°/h", Num(&G_SIGMA, ""), "preset", "1σ of the turn-on bias, drawn once per run";
    "markov_sigma_dph", "°/h", Num(&G_SIGMA, ""), "preset",
        "stationary 1σ of the first-order Gauss-Markov bias";
    "markov_tau_s", "s", Num(&TAU, ", and > 0 on every axis whose `markov_sigma_dph` > 0"), "preset",
        "correlation time of the Gauss-Markov bias";
    "arw_dpsh", "°/√h", Num(&G_ARW, ""), "preset", "angle random walk (white rate noise)";
    "bias_rw_dphpsh", "°/h/√h", Num(&G_RW, ""), "preset", "bias (rate) random walk";
    "scale_factor_ppm", "ppm", Num(&SCALE, ""), "preset", "scale-factor error";
    "misalignment_arcsec", "arcsec", Num(&MISALIGN, ""), "preset",
        "axis misalignment, three pairs, see below";

    ["imu.accel"]
    "bias_ug", "µg", Num(&A_BIAS, ""), "preset", "constant bias";
    "turn_on_ug", "µg", Num(&A_SIGMA, ""), "preset", "1σ of the turn-on bias, drawn once per run";
    "markov_sigma_ug", "µg", Num(&A_SIGMA, ""), "preset",
        "stationary 1σ of the first-order Gauss-Markov bias";
    "markov_tau_s", "s", Num(&TAU, ", and > 0 on every axis whose `markov_sigma_ug` > 0"), "preset",
        "correlation time of the Gauss-Markov bias";
    "vrw_ugpsHz", "µg/√Hz", Num(&A_VRW, ""), "preset",
        "velocity random walk (white specific-force noise)";
    "bias_rw_ugpsh", "µg/√h", Num(&A_RW, ""), "preset", "bias random walk";
    "scale_factor_ppm", "ppm", Num(&SCALE, ""), "preset", "scale-factor error";
    "misalignment_arcsec", "arcsec", Num(&MISALIGN, ""), "preset",
        "axis misalignment, three pairs, see below";

    ["turntable"]
    "schedule", "–", Words(<ScheduleKind as Word>::WORDS, ""), "`none`", "how the table turns";
    "rate_dps", "°/s", Num(&TABLE_RATE, "; non-zero unless `schedule = \"none\"`; > 0 for `reciprocating`"), "6",
        "commanded table rate Ω (sign = direction)";
    "rate_error_dps", "°/s", Num(&TABLE_RATE_ERR, ", with |rate_dps| + rate_error_dps > 0"), "0",
        "rate error δΩ, added to the magnitude of the commanded rate";
    "amplitude_deg", "°", Num(&AMPLITUDE, ""), "360",
        "`reciprocating`: angle swept each way (+ first, then back)";
    "step_deg", "°", Num(&STEP, ""), "180", "`indexed`: angle of one step";
    "dwell_s", "s", Num(&DWELL, ""), "0", "`indexed`: dwell after each step";
    "structure", "–", Words(<Structure as Word>::WORDS, ""), "`modified`",
        "sensor placement: `modified` = the paper's §1.2 (z gyro and z accelerometer on the fixed layer), `traditional` = all six on the rotating layer";
    "tilted_sensors", "–", Words(<TiltedSensors as Word>::WORDS, ""), "`all`",
        "which rotating sensors the g-s tilt moves: `all` = gyros and accelerometers of the rotating layer alike sit on the tilted sensor frame g; `gyros` = only the gyros, the rotating accelerometers sit on the untilted rotating layer s (their frame is s, not g). The physical-mode computer knows the placement and turns the accelerometer increments into g with the C_s^g of its assumed geometry (`nominal`: none); the equivalent mode carries their errors through C_s^b. With a zero g-s tilt the two are the same, bit for bit";
    "tilt_gs_deg", "°", Num(&TILT, " each"), "[0, 0, 0]",
        "true g-s misalignment [α, β, γ] of the paper's eq. (6)";
    "tilt_sf_deg", "°", Num(&TILT, " each"), "[0, 0, 0]",
        "true s-f misalignment [a, b, c] of the paper's eq. (10)";
    "fixed_to_body_deg", "°", Num(&TILT, " each"), "[0, 0, 0]",
        "mounting of the fixed layer in the body [x, y, z], C_f^b = R_z(z)·R_x(x)·R_y(y)";
    "encoder_bias_arcsec", "arcsec", Num(&ENC_BIAS, ""), "0",
        "encoder reading offset (a calibrated computer subtracts it, see `nav.assumed_geometry`)";
    "encoder_scale_ppm", "ppm", Num(&ENC_SCALE, ""), "0", "encoder scale-factor error";
    "encoder_resolution_arcsec", "arcsec", Num(&ENC_RESOLUTION, ""), "0",
        "encoder resolution: the reading is rounded to the nearest multiple (0 = a continuous reading). A 20-bit encoder resolves 1.24″";
    "outer_tilt_deg", "°", Num(&TILT, " each"), "[0, 0, 0]",
        "dual-axis table: tilt [a, b, c] of the outer axis's bearing against the fixed layer (the matrix of eq. 10). On a dual-axis table `tilt_sf_deg` is the inner axis's tilt on the outer gimbal: its component toward the outer axis is the two axes' non-orthogonality";
    "outer_rate_error_dps", "°/s", Num(&TABLE_RATE_ERR, ""), "0",
        "dual-axis table: the outer axis's rate error, added to the magnitude of its commanded rate";
    "outer_encoder_bias_arcsec", "arcsec", Num(&ENC_BIAS, ""), "0",
        "dual-axis table: the outer encoder's offset";
    "outer_encoder_scale_ppm", "ppm", Num(&ENC_SCALE, ""), "0",
        "dual-axis table: the outer encoder's scale-factor error";
    "outer_encoder_resolution_arcsec", "arcsec", Num(&ENC_RESOLUTION, ""), "0",
        "dual-axis table: the outer encoder's resolution";
    "scheme", "–", Words(<SchemePreset as Word>::WORDS, ""), "absent",
        "a named scheme commanding the table instead of `schedule` (see [Schemes](#schemes-scheme-turntablesteps)); not with `schedule` other than `none`, not with `[[turntable.steps]]`";
    "steps", "–", Text("one or more `[[turntable.steps]]` tables (below)"), "absent",
        "a custom scheme, repeated cyclically";
    "max_accel_dps2", "°/s²", Num(&MAX_ACCEL, ""), "absent = unbounded",
        "angular acceleration limit of each gimbal axis: every turn ramps its rate at this acceleration (trapezoid, or triangle when the angle is short); a step given by `duration_s` keeps its duration";
    "outer_axis", "–", Words(<OuterAxis as Word>::WORDS, ""), "`y`",
        "the axis of the fixed layer f the outer gimbal axis lies along (PSINS's \"Y-Z\" table is `y`)";

    ["turntable.steps"]
    "axis", "–", Words(<GimbalAxis as Word>::WORDS, ""), "required",
        "the gimbal axis that turns (the other dwells)";
    "angle_deg", "°", Num(&STEP_ANGLE, ", ≠ 0"), "required",
        "the angle, right-handed about the gimbal axis (sign = sense)";
    "rate_dps", "°/s", Num(&STEP_RATE, ""), "–",
        "cruise rate; exactly one of `rate_dps` and `duration_s`";
    "duration_s", "s", Num(&STEP_DURATION, ""), "–",
        "the turn's time, kept exactly; its cruise rate must stay within 360 °/s";
    "dwell_before_s", "s", Num(&STEP_DWELL, ""), "0", "dwell before the turn";
    "dwell_after_s", "s", Num(&STEP_DWELL, ""), "0", "dwell after the turn";

    ["nav"]
    "mode", "–", Words(<FidelityMode as Word>::WORDS, ""), "`equivalent`",
        "fidelity: `equivalent` = the paper's model (sensor errors carried into the body through the true geometry); `physical` = each sensor measures its own layer's motion, the computer rebuilds body increments from the encoder and the assumed geometry";
    "init", "–", Words(<Initialisation as Word>::WORDS, ""), "`aligned`",
        "physical mode: how the computer starts the sensor frame g it navigates. `aligned` = as an initial alignment does, at g's true attitude C_b^n(0)·C_g^b(true geometry, θ(0)) with the true velocity and position, so geometry errors act only through what the computer does afterwards (the body attitude it reports, the increments it rebuilds); `body` = the true body attitude taken through the assumed geometry, C_b^n(0)·Ĉ_g^b(θ̂(0)), so an uncalibrated computer starts g misaligned by the geometry error; `self-align` = the computer aligns itself first from its own sensors, standing at the start point for `alignment.duration_s` (`[alignment]`, both modes: g in the physical mode, b in the equivalent mode). The `init_*_err` keys apply on top of each. `aligned` and `body` have no effect in the equivalent mode, nor for a computer that knows its table (`true`, or zero residuals)";
    "assumed_geometry", "–", Words(<AssumedGeometry as Word>::WORDS, ""), "`nominal`",
        "geometry the navigation computer assumes: `nominal` = coincident frames and no encoder offset (uncalibrated table), `true` = the true geometry and encoder offset (perfect calibration), `calibrated` = the true values less the residuals of `[nav.calibration]` (required with it, not allowed without it). `--set nav.assumed_geometry=true` works although `true` reads as a TOML boolean";
    "calibration": table;
    "vertical", "–", Words(<VerticalChannel as Word>::WORDS, ""), "`fixed`",
        "vertical channel: pure inertial, held at truth, or damped by a height reference";
    "init_att_err_deg", "°", Num(&INIT_ATT, " each"), "[0, 0, 0]",
        "initial attitude error [roll, pitch, heading]";
    "init_vel_err_mps", "m/s", Num(&INIT_VEL, " each"), "[0, 0, 0]",
        "initial velocity error [east, north, up]";
    "init_pos_err_m", "m", Num(&INIT_POS, " each"), "[0, 0, 0]",
        "initial position error [north, east, up]";

    ["nav.calibration"]
    "residual_gs_arcsec", "arcsec", Num(&RESIDUAL, ""), "[0, 0, 0]",
        "residual [δα, δβ, δγ] of `turntable.tilt_gs_deg`";
    "residual_sf_arcsec", "arcsec", Num(&RESIDUAL, ""), "[0, 0, 0]",
        "residual [δa, δb, δc] of `turntable.tilt_sf_deg`";
    "residual_fixed_to_body_arcsec", "arcsec", Num(&RESIDUAL, ""), "[0, 0, 0]",
        "residual [δx, δy, δz] of `turntable.fixed_to_body_deg`";
    "residual_encoder_arcsec", "arcsec", Num(&RESIDUAL, ", one element"), "[0]",
        "residual of the encoder offset `turntable.encoder_bias_arcsec` (the inner axis of a dual-axis table): the computer subtracts bias − residual from every reading";
    "residual_outer_tilt_arcsec", "arcsec", Num(&RESIDUAL, ""), "[0, 0, 0]",
        "dual-axis table: residual of `turntable.outer_tilt_deg`";
    "residual_outer_encoder_arcsec", "arcsec", Num(&RESIDUAL, ""), "0",
        "dual-axis table: residual of `turntable.outer_encoder_bias_arcsec`";

    ["alignment"]
    "duration_s", "s", Num(&ALIGN_DURATION, "; above `coarse_s` with `method = kalman`, at least it with `coarse`"), "300",
        "the whole alignment: the vehicle stands at its start point this long before the run, whose segments and error histories (t = 0) begin at the hand-over";
    "coarse_s", "s", Num(&ALIGN_DURATION, ""), "60",
        "the coarse stage (analytic on a still table, inertial-frame i0 when it turns); `method = coarse` aligns coarse over the whole `duration_s`";
    "method", "–", Words(<AlignMethod as Word>::WORDS, ""), "`kalman`",
        "`kalman` = coarse, then the 12-state zero-velocity Kalman fine alignment (φ, δvⁿ, ε, ∇); `coarse` = the coarse alignment alone";
    "table", "–", Words(<AlignTable as Word>::WORDS, "; a dual-axis table only `scheme`"), "`scheme`",
        "what the turntable does meanwhile: stand at its zero, turn its inner axis continuously at `rate_dps`, or run the navigation's scheme; at the hand-over it returns to its zero and starts the navigation's scheme";
    "rate_dps", "°/s", Num(&TABLE_RATE, "; non-zero"), "`turntable.rate_dps`",
        "the rate of a `continuous` table";
    "sway_deg", "°", Num(&SWAY, " each; only [0, 0, 0] in a run yet"), "[0, 0, 0]",
        "base sway amplitudes [roll, pitch, yaw] of a parked vehicle (the core's aligner handles sway; the run's truth does not generate it yet)";
    "sway_period_s", "s", Num(&SWAY_PERIOD, ", above two IMU intervals"), "10", "base sway period";
    "attitude_sigma_deg", "°", Num(&ALIGN_ATT_SIGMA, " each"), "[1.5, 1.5, 3]",
        "the filter's prior 1σ of φ [E, N, U] after the coarse stage";
    "gyro_bias_sigma_dph", "°/h", Num(&G_SIGMA, ""), "0.01",
        "the filter's prior 1σ of each gyro bias";
    "accel_bias_sigma_ug", "µg", Num(&A_SIGMA, ""), "100",
        "the filter's prior 1σ of each accelerometer bias";
    "arw_dpsh", "°/√h", Num(&G_ARW, ""), "0.001", "the filter's angle random walk";
    "vrw_ugpsHz", "µg/√Hz", Num(&A_VRW, ""), "1", "the filter's velocity random walk";
    "zupt_sigma_mps", "m/s", Num(&ZUPT_SIGMA, ""), "0.01", "1σ of the zero-velocity measurement";
    "feedback", "–", Words(<AlignFeedback as Word>::WORDS, ""), "`attitude`",
        "what the fine alignment feeds back: the attitude only, or also the estimated biases, which the navigation then subtracts from every increment (in the sensor frame)";

    ["output"]
    "log_rate_hz", "Hz", Num(&LOG_RATE, ", and ≤ `imu.rate_hz`"), "10",
        "rate of the logged (MCAP) records";
};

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
