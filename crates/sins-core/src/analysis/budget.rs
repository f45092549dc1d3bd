//! The error budget: what each error source of a scenario, taken alone, contributes to each
//! error quantity, predicted by the linear model and (on request) confirmed by simulation.
//! Choices and their reasons: `docs/budget.md`.
//!
//! # Sources
//! Every non-zero error term of the resolved scenario: per sensor, the constant bias, the
//! scale factor and the axis misalignment (deterministic: a predicted mean), the turn-on
//! bias, the Gauss-Markov bias, the random walk and the white noise (random: a predicted
//! 1σ); the table (its rate error in the equivalent mode, one row per axis on a dual-axis
//! table; in the physical mode each angle and the encoder offset the computer gets wrong,
//! and the encoder scale factor, of both gimbals on a dual-axis table); each non-zero
//! initial error.
//!
//! # Superposition
//! Each source is evaluated at the scenario's operating point: on the true table (tilts,
//! rate error, encoder) seen by the scenario's computer (its assumed geometry), so what the
//! geometry does to a sensor's error is in that sensor's row. The model is then exactly
//! linear in the sources but for two kinds of product, each given its own row so that the
//! rows add up to the full prediction: a sensor's scale factor times its axis error
//! (`scale factor × misalignment`), and, in the physical mode, the products of the geometry
//! errors with each other in the exact geometric drive (`geometry interaction`: the full
//! table's row less the rows of its angles alone). The random sources are independent, so
//! their variances add exactly.
//!
//! One pass of `SourcePredictor` propagates every column (shared truth and transition
//! matrices); a physical-mode geometry angle, whose drive needs a computer of its own, is
//! one more pass of its own, stepped in lockstep with the first over the same truth so that
//! the interaction row is folded as they go.
//!
//! # Memory
//! Nothing is kept per instant: the passes fold their statistics as they go, and so does
//! `--verify` (each deterministic source beside its baseline over one truth,
//! `crate::lockstep::run_pair`; each Monte Carlo run its value at `at`). The memory does
//! not grow with the run.

use crate::analysis::tolerance::{MapJobs, Series};
use crate::analytic::{ColumnStats, Source, SourcePrediction, SourcePredictor};
use crate::model::math::{sqrt, ARCSEC, DEG, DPH, UG};
use crate::nav::errors::{field_names, N_QUANTITIES, QUANTITIES};
use crate::nav::{FidelityMode, InitialErrors};
use crate::sensors::sensor::{ImuErrors, SensorErrors};
use crate::sim::SimConfig;
use crate::table::turntable::{AssumedGeometry, Residuals};
use crate::truth::TruthGenerator;
use alloc::format;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;

/// Default number of Monte Carlo runs per random source of `--verify`.
pub const DEFAULT_RUNS: usize = 50;

/// The two-sided confidence of the χ² interval of a random source's Monte Carlo spread.
pub const CHI2_CONFIDENCE: f64 = 0.99;

/// The largest difference between a deterministic source simulated alone and its
/// prediction, as a fraction of the predicted peak, that `--verify` accepts.
pub const DETERMINISTIC_TOLERANCE: f64 = 0.02;

/// Rate of the simulated series of `--verify`, Hz: the model's own grid, so that the
/// simulated and predicted statistics are over the same instants.
pub const LOG_RATE_HZ: f64 = 1.0;

/// What a row of the budget holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A deterministic source: its predicted mean.
    Mean,
    /// A random source: its predicted 1σ.
    Sigma,
    /// A product of sources (a mean): what the single-source rows leave out.
    Interaction,
}

impl Kind {
    /// `mean`, `sigma` or `interaction`.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Mean => "mean",
            Kind::Sigma => "sigma",
            Kind::Interaction => "interaction",
        }
    }
}

/// One source of the budget, before it is predicted.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// A short label (`gyro x bias`).
    pub label: String,
    /// The scenario key and element (`imu.gyro.bias_dph[0]`), or `—` for an interaction.
    pub key: String,
    /// The source's value in the key's unit, as text (`0.1 °/h`).
    pub value: String,
    /// Mean, 1σ or interaction.
    pub kind: Kind,
}

/// One row of the budget: a source (or an interaction) and its contribution.
#[derive(Clone, Debug, PartialEq)]
pub struct BudgetRow {
    /// What it is.
    pub entry: Entry,
    /// The predicted largest |mean| (or largest 1σ) over the run, per quantity (order of
    /// [`QUANTITIES`]).
    pub max: [f64; N_QUANTITIES],
    /// The predicted mean (signed) or 1σ at [`Budget::at_s`].
    pub at: [f64; N_QUANTITIES],
    /// The row's share of its total at [`Budget::at_s`]: |mean| over the sum of the rows'
    /// |mean| for means and interactions, σ² over the total variance for 1σ rows.
    pub share: [f64; N_QUANTITIES],
    /// With `--verify`: the simulated largest |error| over the run (deterministic), or
    /// `None` (a random source, an interaction, the sensor products).
    pub sim_max: Option<[f64; N_QUANTITIES]>,
    /// With `--verify`: the simulated value at [`Budget::at_s`] (deterministic), or the
    /// Monte Carlo spread (sample standard deviation) there (random).
    pub sim_at: Option<[f64; N_QUANTITIES]>,
    /// With `--verify`, whether the simulation agrees on the budget's sort quantity: within
    /// [`DETERMINISTIC_TOLERANCE`] of the predicted peak, or the spread inside the χ²
    /// interval of [`chi2_interval`].
    pub agrees: Option<bool>,
}

/// The error budget of one scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Budget {
    /// The rows, sorted by their largest contribution to [`Budget::sort`], largest first.
    pub rows: Vec<BudgetRow>,
    /// The sum of the means (and interactions): largest |·| over the run and value at `at_s`.
    pub total_mean: ColumnStats,
    /// The root-sum-square of the 1σ.
    pub total_sigma: ColumnStats,
    /// The instant of the `at` values, s.
    pub at_s: f64,
    /// The quantity the rows are sorted by (index into [`QUANTITIES`]).
    pub sort: usize,
    /// Monte Carlo runs per random source, when verified.
    pub runs: Option<usize>,
    /// The ratio interval s/σ of [`chi2_interval`] for those runs.
    pub chi2_ratio: Option<(f64, f64)>,
    /// The largest predicted angle of the totals, rad (see
    /// [`crate::analytic::largest_predicted_angle_rad`]).
    pub largest_angle_rad: f64,
}

/// The quantity named `s` (`horiz` or `horiz_err_m`), for `--sort`.
pub fn parse_quantity(s: &str) -> Result<usize, String> {
    let names = field_names();
    QUANTITIES
        .iter()
        .position(|(q, _)| *q == s)
        .or_else(|| names.iter().position(|n| n == s))
        .ok_or_else(|| {
            format!(
                "--sort: unknown quantity '{s}'; allowed: {}",
                QUANTITIES
                    .iter()
                    .map(|(q, _)| *q)
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
}

/// Checks `--at` against the run: a finite time in [0, duration].
pub fn check_at(cfg: &SimConfig, at_s: f64) -> Result<(), String> {
    let end = cfg.steps() as f64 * cfg.dt_s();
    if at_s.is_finite() && (0.0..=end).contains(&at_s) {
        Ok(())
    } else {
        Err(format!(
            "--at: {at_s} s is outside the run; allowed: a time in [0, {end}] s"
        ))
    }
}

/// Checks `--runs`: at least 2 (a spread needs two runs).
pub fn check_runs(runs: usize) -> Result<(), String> {
    if runs >= 2 {
        Ok(())
    } else {
        Err(format!(
            "--runs: {runs}; allowed: an integer >= 2 (Monte Carlo runs per random source)"
        ))
    }
}

/// `cfg` with no sensor errors and no initial errors: the table alone (the baseline every
/// deterministic source's simulation is taken against).
fn table_only(cfg: &SimConfig) -> SimConfig {
    let mut c = cfg.clone();
    c.imu.errors = ImuErrors::default();
    c.nav.initial_errors = InitialErrors::default();
    c
}

/// `cfg`'s table with nothing wrong with it: no sensor or initial errors, no rate errors
/// (equivalent mode), a computer that knows the geometry and both encoder offsets, exact
/// encoder scale factors and continuous readings.
/// What perfect sensors on it show is the mechanization's own error of the motion: nil for
/// a single-axis table's steady turn, but on a dual-axis table each start and stop of a
/// turn is a rate step that the two-sample coning correction misses by ~6e-10 rad
/// (`tests/dual_axis.rs`), a velocity and position error of its own (1e-3 m in 120 s of
/// 18 °/s steps) that the linear model leaves out. `--verify` takes a table source's run
/// less this one there.
fn known_table(cfg: &SimConfig) -> SimConfig {
    let mut c = exact_computer(cfg);
    if c.nav.mode == FidelityMode::Equivalent {
        // Error sources there; in the physical mode part of the true motion the encoders
        // measure, which every table source's run shares.
        c.turntable.rate_error_rps = 0.0;
        c.turntable.outer.rate_error_rps = 0.0;
    }
    c
}

/// [`table_only`] with a computer that knows the geometry and both encoder offsets, and
/// exact encoder scale factors and continuous readings.
fn exact_computer(cfg: &SimConfig) -> SimConfig {
    let mut c = table_only(cfg);
    let t = &mut c.turntable;
    t.assumed = AssumedGeometry::True;
    t.residuals = Residuals::default();
    for e in [&mut t.encoder, &mut t.outer.encoder] {
        e.scale_factor = 0.0;
        e.resolution_rad = 0.0;
    }
    c
}

/// The sensors by index (0..=2 gyros, 3..=5 accelerometers), as the rows name them.
const SENSOR: [&str; 6] = [
    "gyro x", "gyro y", "gyro z", "accel x", "accel y", "accel z",
];

/// One error term of a sensor: a row of the budget for each sensor that has it.
struct SensorTerm {
    /// The row's label after the sensor's name: a gyro's, an accelerometer's.
    label: [&'static str; 2],
    /// The scenario key under `imu.gyro.` and `imu.accel.`.
    key: [&'static str; 2],
    kind: Kind,
    /// Whether the sensor has it.
    on: fn(&SensorErrors) -> bool,
    /// Its value in the key's unit, as text (of a gyro if `true`).
    text: fn(&SensorErrors, bool) -> String,
    /// Its column of the main pass, for sensor `k` (0..=2 gyros, 3..=5 accelerometers).
    source: fn(usize, &SensorErrors) -> Source,
    /// Sets it in the second to that of the first.
    copy: fn(&SensorErrors, &mut SensorErrors),
}

/// `x` in a gyro's unit or an accelerometer's, `units` being (unit, its size in SI) of each.
fn in_unit(x: f64, gyro: bool, units: [(&str, f64); 2]) -> String {
    let (unit, size) = units[usize::from(!gyro)];
    format!("{} {unit}", g(x / size))
}

/// A bias's units: °/h and µg.
const BIAS_UNITS: [(&str, f64); 2] = [("°/h", DPH), ("µg", UG)];

/// The sensor terms in the order of their rows.
const SENSOR_TERMS: [SensorTerm; 7] = [
    SensorTerm {
        label: ["bias"; 2],
        key: ["bias_dph", "bias_ug"],
        kind: Kind::Mean,
        on: |s| s.bias != 0.0,
        text: |s, gyro| in_unit(s.bias, gyro, BIAS_UNITS),
        source: |sensor, s| Source::Bias {
            sensor,
            value: s.bias,
        },
        copy: |f, t| t.bias = f.bias,
    },
    SensorTerm {
        label: ["scale factor"; 2],
        key: ["scale_factor_ppm"; 2],
        kind: Kind::Mean,
        on: |s| s.scale_factor != 0.0,
        text: |s, _| format!("{} ppm", g(s.scale_factor * 1e6)),
        source: |sensor, s| Source::ScaleFactor {
            sensor,
            value: s.scale_factor,
        },
        copy: |f, t| t.scale_factor = f.scale_factor,
    },
    SensorTerm {
        label: ["misalignment"; 2],
        key: ["misalignment_arcsec"; 2],
        kind: Kind::Mean,
        on: |s| s.misalignment != [0.0, 0.0],
        text: |s, _| {
            let m = s.misalignment;
            format!("[{}, {}] ″", g(m[0] / ARCSEC), g(m[1] / ARCSEC))
        },
        source: |sensor, _| Source::Misalignment { sensor },
        copy: |f, t| t.misalignment = f.misalignment,
    },
    SensorTerm {
        label: ["turn-on bias"; 2],
        key: ["turn_on_dph", "turn_on_ug"],
        kind: Kind::Sigma,
        on: |s| s.turn_on_sigma != 0.0,
        text: |s, gyro| in_unit(s.turn_on_sigma, gyro, BIAS_UNITS),
        source: |sensor, s| Source::TurnOn {
            sensor,
            sigma: s.turn_on_sigma,
        },
        copy: |f, t| t.turn_on_sigma = f.turn_on_sigma,
    },
    SensorTerm {
        label: ["Gauss-Markov"; 2],
        key: ["markov_sigma_dph", "markov_sigma_ug"],
        kind: Kind::Sigma,
        on: |s| s.markov_sigma != 0.0,
        text: |s, gyro| {
            let sigma = in_unit(s.markov_sigma, gyro, BIAS_UNITS);
            format!("{sigma}, τ {} s", g(s.markov_tau_s))
        },
        source: |sensor, s| Source::Markov {
            sensor,
            sigma: s.markov_sigma,
            tau_s: s.markov_tau_s,
        },
        copy: |f, t| {
            t.markov_sigma = f.markov_sigma;
            t.markov_tau_s = f.markov_tau_s;
        },
    },
    SensorTerm {
        label: ["bias random walk"; 2],
        key: ["bias_rw_dphpsh", "bias_rw_ugpsh"],
        kind: Kind::Sigma,
        on: |s| s.bias_rw != 0.0,
        text: |s, gyro| {
            in_unit(
                s.bias_rw,
                gyro,
                [("°/h/√h", DPH / 60.0), ("µg/√h", UG / 60.0)],
            )
        },
        source: |sensor, s| Source::Walk {
            sensor,
            q: s.bias_rw,
        },
        copy: |f, t| t.bias_rw = f.bias_rw,
    },
    SensorTerm {
        label: ["angle random walk", "velocity random walk"],
        key: ["arw_dpsh", "vrw_ugpsHz"],
        kind: Kind::Sigma,
        on: |s| s.white_density != 0.0,
        text: |s, gyro| {
            in_unit(
                s.white_density,
                gyro,
                [("°/√h", DEG / 60.0), ("µg/√Hz", UG)],
            )
        },
        source: |sensor, s| Source::White {
            sensor,
            density: s.white_density,
        },
        copy: |f, t| t.white_density = f.white_density,
    },
];

/// A budget source: what it is, and how to predict and simulate it.
#[derive(Clone, Debug)]
struct Planned {
    entry: Entry,
    /// The column of the main pass, or a pass of its own (a geometry angle: its
    /// configuration, predicted with one [`Source::Table`] column).
    how: How,
    /// The configuration that simulates the source alone (with the table), if any.
    sim: Option<SimConfig>,
}

#[derive(Clone, Debug)]
enum How {
    Column(usize),
    Own(alloc::boxed::Box<SimConfig>),
    /// The table's column less the geometry rows.
    Interaction,
}

fn entry(label: String, key: String, value: String, kind: Kind) -> Entry {
    Entry {
        label,
        key,
        value,
        kind,
    }
}

/// The sources of `cfg` and the columns of its main pass.
fn plan(cfg: &SimConfig) -> (Vec<Planned>, Vec<Source>) {
    let mut cols: Vec<Source> = Vec::new();
    let mut out: Vec<Planned> = Vec::new();
    let base = table_only(cfg);
    let e = &cfg.imu.errors;
    let push = |cols: &mut Vec<Source>, out: &mut Vec<Planned>, en: Entry, s: Source, sim| {
        cols.push(s);
        out.push(Planned {
            entry: en,
            how: How::Column(cols.len() - 1),
            sim,
        });
    };
    let mut any_product = false;
    for (k, name) in SENSOR.iter().enumerate() {
        let (gyro, i) = (k < 3, k % 3);
        let (tri, s) = if gyro {
            ("gyro", &e.gyro[i])
        } else {
            ("accel", &e.accel[i])
        };
        any_product |= s.scale_factor != 0.0 && s.misalignment != [0.0, 0.0];
        for term in &SENSOR_TERMS {
            if !(term.on)(s) {
                continue;
            }
            let mut sim = base.clone();
            let t = if gyro {
                &mut sim.imu.errors.gyro[i]
            } else {
                &mut sim.imu.errors.accel[i]
            };
            (term.copy)(s, t);
            let g_or_a = usize::from(!gyro);
            push(
                &mut cols,
                &mut out,
                entry(
                    format!("{name} {}", term.label[g_or_a]),
                    format!("imu.{tri}.{}[{i}]", term.key[g_or_a]),
                    (term.text)(s, gyro),
                    term.kind,
                ),
                (term.source)(k, s),
                Some(sim),
            );
        }
    }
    if any_product {
        push(
            &mut cols,
            &mut out,
            entry(
                "scale factor × misalignment".into(),
                "—".into(),
                "second order".into(),
                Kind::Interaction,
            ),
            Source::SensorProducts,
            None,
        );
    }
    // Initial errors, one component at a time.
    let ie = &cfg.nav.initial_errors;
    // (label, key, values, unit scale, unit, component names).
    type Part<'a> = (&'a str, &'a str, [f64; 3], f64, &'a str, [&'a str; 3]);
    let parts: [Part; 3] = [
        (
            "initial attitude",
            "nav.init_att_err_deg",
            ie.attitude_rad,
            DEG,
            "°",
            ["roll", "pitch", "heading"],
        ),
        (
            "initial velocity",
            "nav.init_vel_err_mps",
            ie.velocity_mps,
            1.0,
            "m/s",
            ["east", "north", "up"],
        ),
        (
            "initial position",
            "nav.init_pos_err_m",
            ie.position_m,
            1.0,
            "m",
            ["north", "east", "up"],
        ),
    ];
    for (p, (label, key, v, sc, unit, comps)) in parts.iter().enumerate() {
        for i in 0..3 {
            if v[i] == 0.0 {
                continue;
            }
            let mut one = InitialErrors::default();
            match p {
                0 => one.attitude_rad[i] = v[i],
                1 => one.velocity_mps[i] = v[i],
                _ => one.position_m[i] = v[i],
            }
            let mut sim = base.clone();
            sim.nav.initial_errors = one;
            push(
                &mut cols,
                &mut out,
                entry(
                    format!("{label} {}", comps[i]),
                    format!("{key}[{i}]"),
                    format!("{} {unit}", g(v[i] / sc)),
                    Kind::Mean,
                ),
                Source::Initial(one),
                Some(sim),
            );
        }
    }
    // The table.
    let t = &cfg.turntable;
    match cfg.nav.mode {
        FidelityMode::Equivalent => {
            // Perfect sensors on a tilted table navigate exactly in this mode (it leaves out
            // the tilts' effect on the true signal): the tilts act only through the sensor
            // rows. The rate error acts alone only in a rotating z gyro (traditional), and a
            // dual-axis table's outer rate error (all its sensors turn with both gimbals)
            // along the outer axis. Each row is its axis's part of the table's drive at the
            // operating point (both true motions), so the two add up exactly; each is
            // simulated with the other axis's rate error off.
            if t.rate_error_rps != 0.0
                && t.structure == crate::table::turntable::Structure::Traditional
            {
                let mut sim = base.clone();
                sim.turntable.outer.rate_error_rps = 0.0;
                push(
                    &mut cols,
                    &mut out,
                    entry(
                        "table rate error".into(),
                        "turntable.rate_error_dps".into(),
                        format!("{} °/s", g(t.rate_error_rps / DEG)),
                        Kind::Mean,
                    ),
                    Source::RateError { outer: false },
                    Some(sim),
                );
            }
            if t.is_dual() && t.outer.rate_error_rps != 0.0 {
                let mut sim = base.clone();
                sim.turntable.rate_error_rps = 0.0;
                push(
                    &mut cols,
                    &mut out,
                    entry(
                        "outer rate error".into(),
                        "turntable.outer_rate_error_dps".into(),
                        format!("{} °/s", g(t.outer.rate_error_rps / DEG)),
                        Kind::Mean,
                    ),
                    Source::RateError { outer: true },
                    Some(sim),
                );
            }
        }
        FidelityMode::Physical => {
            let assumed = t.assumed_geometry();
            let truth = t.geometry;
            let mut diffs: Vec<(String, String, f64, Residuals)> = Vec::new();
            let names = [
                ("turntable.tilt_gs_deg", ["g-s α", "g-s β", "g-s γ"]),
                ("turntable.tilt_sf_deg", ["s-f a", "s-f b", "s-f c"]),
                ("turntable.fixed_to_body_deg", ["f-b x", "f-b y", "f-b z"]),
            ];
            for (a, (key, labels)) in names.iter().enumerate() {
                let (tr, asm) = match a {
                    0 => (truth.tilt_gs, assumed.tilt_gs),
                    1 => (truth.tilt_sf, assumed.tilt_sf),
                    _ => (truth.fixed_to_body, assumed.fixed_to_body),
                };
                for i in 0..3 {
                    let d = tr[i] - asm[i];
                    if d == 0.0 {
                        continue;
                    }
                    let mut r = Residuals::default();
                    match a {
                        0 => r.tilt_gs[i] = d,
                        1 => r.tilt_sf[i] = d,
                        _ => r.fixed_to_body[i] = d,
                    }
                    diffs.push((labels[i].into(), format!("{key}[{i}]"), d, r));
                }
            }
            let de = t.encoder.bias_rad - t.assumed_encoder_offset_rad();
            if de != 0.0 {
                let r = Residuals {
                    encoder: [de, 0.0],
                    ..Residuals::default()
                };
                diffs.push((
                    "encoder offset".into(),
                    "turntable.encoder_bias_arcsec".into(),
                    de,
                    r,
                ));
            }
            // A dual-axis table's outer gimbal: its bearing tilt and encoder offset, as the
            // inner axis's (`Residuals::tilt_outer`, `encoder[1]`).
            if let Some(ao) = t.assumed_outer() {
                for (i, label) in ["outer a", "outer b", "outer c"].iter().enumerate() {
                    let d = t.outer.tilt[i] - ao.tilt[i];
                    if d == 0.0 {
                        continue;
                    }
                    let mut r = Residuals::default();
                    r.tilt_outer[i] = d;
                    diffs.push((
                        (*label).into(),
                        format!("turntable.outer_tilt_deg[{i}]"),
                        d,
                        r,
                    ));
                }
                let de = t.outer.encoder.bias_rad - ao.encoder.bias_rad;
                if de != 0.0 {
                    let r = Residuals {
                        encoder: [0.0, de],
                        ..Residuals::default()
                    };
                    diffs.push((
                        "outer encoder offset".into(),
                        "turntable.outer_encoder_bias_arcsec".into(),
                        de,
                        r,
                    ));
                }
            }
            let calibrated = t.assumed == AssumedGeometry::Calibrated;
            // The encoder errors no calibration removes, each encoder's scale factor then each
            // one's resolution (inner, outer), as [`EncoderError`] finds them.
            let encoder_errors: Vec<(EncoderError, bool)> =
                [EncoderError::Scale, EncoderError::Resolution]
                    .into_iter()
                    .flat_map(|k| [(k, false), (k, true)])
                    .filter(|&(k, outer)| k.on(t, outer))
                    .collect();
            let n_geo = diffs.len() + encoder_errors.len();
            let mut table_col = None;
            if n_geo > 0 {
                cols.push(Source::Table);
                table_col = Some(cols.len() - 1);
            }
            if let ([], [(k, outer)]) = (diffs.as_slice(), encoder_errors.as_slice()) {
                // One encoder error alone: the table column is its row.
                out.push(Planned {
                    entry: k.entry(cfg, *outer),
                    how: How::Column(cols.len() - 1),
                    sim: Some(base.clone()),
                });
                return (out, cols);
            }
            // A computer of its own for one error of the table: every other one known or
            // exact (geometry, offsets, scale factors and resolutions), `set` then putting
            // that one back.
            let alone = |set: &dyn Fn(&mut crate::table::turntable::TurntableConfig)| {
                let mut c = exact_computer(cfg);
                set(&mut c.turntable);
                c
            };
            for (label, key, d, r) in diffs {
                let c = alone(&|t| {
                    t.assumed = AssumedGeometry::Calibrated;
                    t.residuals = r;
                });
                let what = if calibrated {
                    "calibration residual"
                } else {
                    "uncalibrated"
                };
                // A single geometry error is the table column itself (the scenario's own
                // computer); with several, each needs a computer of its own.
                let (how, sim) = if n_geo == 1 {
                    (How::Column(cols.len() - 1), base.clone())
                } else {
                    (How::Own(alloc::boxed::Box::new(c.clone())), c)
                };
                out.push(Planned {
                    entry: entry(
                        format!("{label} ({what})"),
                        key,
                        format!("{} ″", g(d / ARCSEC)),
                        Kind::Mean,
                    ),
                    how,
                    sim: Some(sim),
                });
            }
            // Each encoder error with a computer that knows the table and the other errors
            // exact.
            for (k, outer) in encoder_errors {
                let c = alone(&|t| {
                    let (e, true_e) = if outer {
                        (&mut t.outer.encoder, &cfg.turntable.outer.encoder)
                    } else {
                        (&mut t.encoder, &cfg.turntable.encoder)
                    };
                    k.copy(true_e, e);
                });
                out.push(Planned {
                    entry: k.entry(cfg, outer),
                    how: How::Own(alloc::boxed::Box::new(c.clone())),
                    sim: Some(c),
                });
            }
            if n_geo > 1 && table_col.is_some() {
                out.push(Planned {
                    entry: entry(
                        "geometry interaction".into(),
                        "—".into(),
                        "second order".into(),
                        Kind::Interaction,
                    ),
                    how: How::Interaction,
                    sim: None,
                });
            }
        }
    }
    (out, cols)
}

/// An encoder error the computer cannot know, a row of its own in the physical mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum EncoderError {
    /// The scale factor of the reading.
    Scale,
    /// The resolution: the computer reads the angle to a line of the code disc
    /// (`turntable::Encoder::read`), a sawtooth error of up to half a line.
    Resolution,
}

impl EncoderError {
    /// Whether the inner (`outer = false`) or the outer encoder of `t` has it (the outer one
    /// only on a dual-axis table).
    fn on(self, t: &crate::table::turntable::TurntableConfig, outer: bool) -> bool {
        if outer && !t.is_dual() {
            return false;
        }
        let e = if outer { &t.outer.encoder } else { &t.encoder };
        match self {
            Self::Scale => e.scale_factor != 0.0,
            Self::Resolution => e.resolution_rad > 0.0,
        }
    }

    /// Sets it in `to` to that of `from`.
    fn copy(
        self,
        from: &crate::table::turntable::Encoder,
        to: &mut crate::table::turntable::Encoder,
    ) {
        match self {
            Self::Scale => to.scale_factor = from.scale_factor,
            Self::Resolution => to.resolution_rad = from.resolution_rad,
        }
    }

    /// Its row for the inner (`outer = false`) or the outer encoder of `cfg`.
    fn entry(self, cfg: &SimConfig, outer: bool) -> Entry {
        let t = &cfg.turntable;
        let (e, side) = if outer {
            (&t.outer.encoder, "outer ")
        } else {
            (&t.encoder, "")
        };
        let (what, key, value) = match self {
            Self::Scale => (
                "scale factor",
                "scale_ppm",
                format!("{} ppm", g(e.scale_factor * 1e6)),
            ),
            Self::Resolution => (
                "resolution",
                "resolution_arcsec",
                format!("{} ″", g(e.resolution_rad / ARCSEC)),
            ),
        };
        let prefix = if outer { "outer_" } else { "" };
        entry(
            format!("{side}encoder {what}"),
            format!("turntable.{prefix}encoder_{key}"),
            value,
            Kind::Mean,
        )
    }
}

/// A value as short text (up to 6 significant digits, no trailing zeros).
fn g(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// What [`predict_with_geometry`] gives: the main pass, each geometry angle's own row and
/// the interaction row.
struct GeometryPasses {
    /// The main pass, every column.
    main: SourcePrediction,
    /// Per own pass (order given): its Table column over the run.
    own: Vec<ColumnStats>,
    /// The main pass's Table column less the own passes', point by point (horiz recomputed
    /// from north and east); `None` without a Table column in the main pass.
    interaction: Option<ColumnStats>,
}

/// The main pass of `cfg` (columns `sources`) and the own passes of the physical-mode
/// geometry angles (`own`: the scenario with that angle alone wrong, a Table column each),
/// in lockstep over one truth. The interaction row, the table's column less its angles'
/// rows, is folded point by point as the passes go, so nothing is kept per point: the
/// memory does not grow with the run. Each pass is, bit for bit, what it gives alone (one
/// model per pass, each stepped on the same intervals). `stop` is polled every 4096
/// intervals; `None` if it asked to stop.
fn predict_with_geometry(
    cfg: &SimConfig,
    sources: &[Source],
    own: &[&SimConfig],
    at_s: f64,
    stop: &dyn Fn() -> bool,
) -> Option<GeometryPasses> {
    let mut truth = TruthGenerator::new(&cfg.trajectory, cfg.dt_s());
    let start = truth.state();
    let mut main = SourcePredictor::new(cfg, &start, sources, at_s);
    let mut passes: Vec<SourcePredictor> = own
        .iter()
        .map(|c| SourcePredictor::new(c, &start, &[Source::Table], at_s))
        .collect();
    // Largest |x| (0 before the first point) and the latest point: of each own pass's Table
    // column, and of the interaction.
    let mut own_max = vec![[0.0f64; N_QUANTITIES]; own.len()];
    let mut own_last = vec![[0.0f64; N_QUANTITIES]; own.len()];
    let mut inter_max = [0.0f64; N_QUANTITIES];
    let mut inter_last = None;
    let mut fold = |main: &mut SourcePredictor, passes: &mut [SourcePredictor]| {
        let table = main.take_table_point();
        let mut inter = table;
        for (k, p) in passes.iter_mut().enumerate() {
            let Some(o) = p.take_table_point() else {
                continue;
            };
            for (m, x) in own_max[k].iter_mut().zip(&o) {
                *m = m.max(x.abs());
            }
            own_last[k] = o;
            if let Some(v) = inter.as_mut() {
                for (a, b) in v.iter_mut().zip(&o) {
                    *a -= b;
                }
            }
        }
        if let Some(mut v) = inter {
            v[8] = sqrt(v[5] * v[5] + v[6] * v[6]);
            for (m, x) in inter_max.iter_mut().zip(&v) {
                *m = m.max(x.abs());
            }
            inter_last = Some(v);
        }
    };
    fold(&mut main, &mut passes);
    for i in 0..cfg.steps() {
        if i % 4096 == 4095 && stop() {
            return None;
        }
        let iv = truth.next_interval();
        main.step(&iv);
        for p in passes.iter_mut() {
            p.step(&iv);
        }
        fold(&mut main, &mut passes);
    }
    let main_pred = main.finish();
    let own_preds: Vec<SourcePrediction> = passes.iter_mut().map(SourcePredictor::finish).collect();
    fold(&mut main, &mut passes);
    let own_rows: Vec<ColumnStats> = own_preds
        .iter()
        .zip(own_max.iter().zip(&own_last))
        .map(|(p, (max_abs, last))| ColumnStats {
            max_abs: *max_abs,
            at: p.columns[0].at,
            last: *last,
        })
        .collect();
    // The interaction at `at`: the Table column's less the own passes', in their order.
    let interaction = sources
        .iter()
        .position(|c| *c == Source::Table)
        .zip(inter_last)
        .map(|(j, last)| {
            let mut at = main_pred.columns[j].at;
            for o in &own_rows {
                for (a, b) in at.iter_mut().zip(&o.at) {
                    *a -= b;
                }
            }
            at[8] = sqrt(at[5] * at[5] + at[6] * at[6]);
            ColumnStats {
                max_abs: inter_max,
                at,
                last,
            }
        });
    Some(GeometryPasses {
        main: main_pred,
        own: own_rows,
        interaction,
    })
}

/// The χ² interval of s/σ for `n` runs at [`CHI2_CONFIDENCE`] (two-sided, n − 1 degrees of
/// freedom): s²(n−1)/σ² ~ χ²_{n−1}, so s/σ ∈ [√(χ²_lo/(n−1)), √(χ²_hi/(n−1))]. The quantiles
/// by Wilson and Hilferty's cube-root approximation, χ²_p ≈ k(1 − 2/(9k) + z_p√(2/(9k)))³,
/// accurate to ~1% of the quantile for k ≥ 10 and still to a few % at k = 2.
pub fn chi2_interval(n: usize) -> (f64, f64) {
    let k = (n.max(2) - 1) as f64;
    // z of (1 + 0.99)/2.
    let z = 2.575_829_303_548_901;
    let q = |z: f64| {
        let a = 2.0 / (9.0 * k);
        let c = 1.0 - a + z * sqrt(a);
        k * c * c * c
    };
    (sqrt(q(-z).max(0.0) / k), sqrt(q(z) / k))
}

/// What `--verify` keeps of a simulated error series as it goes, whatever the run's length:
/// the largest |x| per quantity and the value at the logged instant nearest `at_s` (the
/// last, if the run ends before it).
#[derive(Clone, Copy, Debug)]
struct Folded {
    /// Largest |x| so far per quantity (0 before the first instant).
    max_abs: [f64; N_QUANTITIES],
    /// The value at instant `target`, once reached.
    at: Option<[f64; N_QUANTITIES]>,
    /// The latest value.
    last: [f64; N_QUANTITIES],
    /// Instants taken.
    n: usize,
    /// The index of the instant nearest `at_s` on the [`LOG_RATE_HZ`] grid.
    target: usize,
}

impl Folded {
    /// Nothing taken yet, for the value at `at_s`.
    fn new(at_s: f64) -> Self {
        Self {
            max_abs: [0.0; N_QUANTITIES],
            at: None,
            last: [0.0; N_QUANTITIES],
            n: 0,
            target: crate::model::math::floor(at_s * LOG_RATE_HZ + 0.5) as usize,
        }
    }

    /// Takes the next instant's values.
    fn push(&mut self, v: [f64; N_QUANTITIES]) {
        for (a, x) in self.max_abs.iter_mut().zip(&v) {
            *a = a.max(x.abs());
        }
        if self.n == self.target {
            self.at = Some(v);
        }
        self.last = v;
        self.n += 1;
    }

    /// The value at `at_s`.
    fn at(&self) -> [f64; N_QUANTITIES] {
        self.at.unwrap_or(self.last)
    }
}

/// The deterministic sources set beside one reference run in a `--verify` job.
const BESIDE_PER_JOB: usize = 4;

/// Deterministic sources' own simulated errors, `[largest |x|, value at at_s]` per quantity
/// for each of `sims` in turn: each run less, point by point, the run `less` over the same
/// truth (the baseline: the table alone), stepped once beside them all, with the horizontal
/// error recomputed from north and east; with no `less`, each run itself.
fn simulated_own(
    sims: &[&SimConfig],
    less: Option<&SimConfig>,
    at_s: f64,
    stop: &(dyn Fn() -> bool + Sync),
) -> Series {
    let mut f = vec![Folded::new(at_s); sims.len()];
    match less {
        None => {
            for (c, f) in sims.iter().zip(f.iter_mut()) {
                let mut sink = |s: &crate::sim::Sample| f.push(s.errors.values);
                crate::lockstep::run_until(c, LOG_RATE_HZ, &mut sink, stop).ok()?;
            }
        }
        Some(less) => {
            let mut sink = |b: &crate::sim::Sample, i: usize, a: &crate::sim::Sample| {
                let mut d = a.errors.values;
                for (x, y) in d.iter_mut().zip(&b.errors.values) {
                    *x -= y;
                }
                d[8] = sqrt(d[5] * d[5] + d[6] * d[6]);
                f[i].push(d);
            };
            crate::lockstep::run_beside(less, sims, LOG_RATE_HZ, &mut sink, stop).ok()?;
        }
    }
    Some(f.iter().flat_map(|f| [f.max_abs, f.at()]).collect())
}

/// A Monte Carlo run's errors at `at_s` (one entry).
fn simulated_at(cfg: &SimConfig, at_s: f64, stop: &(dyn Fn() -> bool + Sync)) -> Series {
    let mut f = Folded::new(at_s);
    let mut sink = |s: &crate::sim::Sample| f.push(s.errors.values);
    crate::lockstep::run_until(cfg, LOG_RATE_HZ, &mut sink, stop).ok()?;
    Some(vec![f.at()])
}

/// The planned passes of their own (a physical-mode geometry angle each), run in lockstep
/// with the main one.
fn own_passes(planned: &[Planned]) -> Vec<&SimConfig> {
    planned
        .iter()
        .filter_map(|p| match &p.how {
            How::Own(c) => Some(&**c),
            _ => None,
        })
        .collect()
}

/// The budget of `cfg` at `at_s` (see [`check_at`]), rows sorted by `sort`; with
/// `verify = Some(n)`, every deterministic source simulated alone and `n` Monte Carlo runs
/// per random source, through `map` (their results do not depend on how `map` schedules
/// them). `None` if `stop` asked to stop.
pub fn analyse(
    cfg: &SimConfig,
    at_s: f64,
    sort: usize,
    verify: Option<usize>,
    map: MapJobs<'_>,
    stop: &(dyn Fn() -> bool + Sync),
) -> Option<Budget> {
    let (planned, cols) = plan(cfg);
    let own = own_passes(&planned);
    let passes = predict_with_geometry(cfg, &cols, &own, at_s, stop)?;
    let main = &passes.main;
    let mut rows: Vec<BudgetRow> = Vec::with_capacity(planned.len());
    let mut own_rows = passes.own.iter();
    for p in planned.iter() {
        let st = match &p.how {
            How::Column(j) => main.columns[*j],
            How::Own(_) => *own_rows.next()?,
            How::Interaction => passes.interaction?,
        };
        rows.push(BudgetRow {
            entry: p.entry.clone(),
            max: st.max_abs,
            at: st.at,
            share: [0.0; N_QUANTITIES],
            sim_max: None,
            sim_at: None,
            agrees: None,
        });
    }
    // The table column is in the main pass's totals, and its angles and interaction split
    // it; the rows' `at` values add up to the totals' `at`.
    for q in 0..N_QUANTITIES {
        let sum_abs: f64 = rows
            .iter()
            .filter(|r| r.entry.kind != Kind::Sigma)
            .map(|r| r.at[q].abs())
            .sum();
        let var: f64 = rows
            .iter()
            .filter(|r| r.entry.kind == Kind::Sigma)
            .map(|r| r.at[q] * r.at[q])
            .sum();
        for r in rows.iter_mut() {
            r.share[q] = match r.entry.kind {
                Kind::Sigma if var > 0.0 => r.at[q] * r.at[q] / var,
                Kind::Mean | Kind::Interaction if sum_abs > 0.0 => r.at[q].abs() / sum_abs,
                _ => 0.0,
            };
        }
    }
    let mut chi2 = None;
    if let Some(n) = verify {
        chi2 = Some(chi2_interval(n));
        verify_rows(cfg, &planned, &mut rows, at_s, sort, n, map, stop)?;
    }
    let mut order: Vec<usize> = (0..rows.len()).collect();
    order.sort_by(|&a, &b| {
        rows[b].max[sort]
            .partial_cmp(&rows[a].max[sort])
            .unwrap_or(core::cmp::Ordering::Equal)
            .then(a.cmp(&b))
    });
    let rows = order.into_iter().map(|i| rows[i].clone()).collect();
    let mut eps = 0.0f64;
    for st in [&main.total_mean, &main.total_sigma] {
        for q in 0..3 {
            eps = eps.max(st.max_abs[q] * DEG);
        }
        eps = eps.max(st.max_abs[8] / 6.371e6);
    }
    Some(Budget {
        rows,
        total_mean: main.total_mean,
        total_sigma: main.total_sigma,
        at_s,
        sort,
        runs: verify,
        chi2_ratio: chi2,
        largest_angle_rad: eps,
    })
}

/// The simulations [`analyse`] runs to verify the budget of `cfg` with `runs` Monte Carlo
/// seeds per random source: one per deterministic source and `runs` per random one, each
/// over the whole run (`sinsrot budget --verify` announces this count before it starts).
pub fn verify_run_count(cfg: &SimConfig, runs: usize) -> usize {
    plan(cfg)
        .0
        .iter()
        .filter(|p| p.sim.is_some())
        .map(|p| match p.entry.kind {
            Kind::Mean => 1,
            Kind::Sigma => runs,
            Kind::Interaction => 0,
        })
        .sum()
}

/// `--verify`: fills each row's simulated values and whether they agree.
#[allow(clippy::too_many_arguments)]
fn verify_rows(
    cfg: &SimConfig,
    planned: &[Planned],
    rows: &mut [BudgetRow],
    at_s: f64,
    sort: usize,
    n: usize,
    map: MapJobs<'_>,
    stop: &(dyn Fn() -> bool + Sync),
) -> Option<()> {
    // Jobs: the deterministic sources, up to BESIDE_PER_JOB beside one run of what they are
    // taken against over the same truth (the table alone; a table source on a dual-axis
    // table the known table (`known_table`), on a single axis nothing: each alone), then each
    // random source n times (seed + run index). Each job keeps what its rows read, not
    // their series; how the sources are grouped does not change them (lockstep).
    let base = table_only(cfg);
    let reference = cfg.turntable.is_dual().then(|| known_table(cfg));
    // The deterministic sources by what they are taken against: the baseline, the known
    // table, nothing.
    let mut beside: [Vec<usize>; 3] = Default::default();
    let mut seeds: Vec<(usize, SimConfig)> = Vec::new();
    for (i, p) in planned.iter().enumerate() {
        let Some(sim) = &p.sim else { continue };
        match p.entry.kind {
            Kind::Mean => {
                let own_table = p.entry.key.starts_with("turntable.");
                let less = match (own_table, &reference) {
                    (false, _) => 0,
                    (true, Some(_)) => 1,
                    (true, None) => 2,
                };
                beside[less].push(i);
            }
            Kind::Sigma => {
                for r in 0..n {
                    let mut c = sim.clone();
                    c.seed = cfg.seed.wrapping_add(r as u64);
                    seeds.push((i, c));
                }
            }
            Kind::Interaction => {}
        }
    }
    let less_of = [Some(&base), reference.as_ref(), None];
    let mut groups: Vec<(Option<&SimConfig>, &[usize])> = Vec::new();
    for (k, rows) in beside.iter().enumerate() {
        let per_job = if less_of[k].is_some() {
            BESIDE_PER_JOB
        } else {
            1
        };
        groups.extend(rows.chunks(per_job).map(|c| (less_of[k], c)));
    }
    let sim_of = |i: usize| planned[i].sim.as_ref();
    let res = map(groups.len() + seeds.len(), &|k| match groups.get(k) {
        Some((less, rows)) => {
            let sims: Vec<&SimConfig> = rows.iter().filter_map(|&i| sim_of(i)).collect();
            simulated_own(&sims, *less, at_s, stop)
        }
        None => simulated_at(&seeds[k - groups.len()].1, at_s, stop),
    });
    if stop() {
        return None;
    }
    let series: Vec<Vec<[f64; N_QUANTITIES]>> = res.into_iter().collect::<Option<_>>()?;
    // Per row: a deterministic source's [largest |x|, value at `at`], a random source's
    // values at `at`, one per seed.
    let mut own: Vec<Option<[[f64; N_QUANTITIES]; 2]>> = vec![None; planned.len()];
    for ((_, rows), s) in groups.iter().zip(&series) {
        for (&i, v) in rows.iter().zip(s.chunks_exact(2)) {
            own[i] = Some([v[0], v[1]]);
        }
    }
    let mut at_seeds: Vec<Vec<[f64; N_QUANTITIES]>> = vec![Vec::new(); planned.len()];
    for ((i, _), s) in seeds.iter().zip(&series[groups.len()..]) {
        at_seeds[*i].push(s[0]);
    }
    let (lo, hi) = chi2_interval(n);
    // What rounding leaves of a source without effect on the sort quantity: 1e-9 of the
    // largest row (the simulation's errors are differences of ~1e-16-accurate states).
    let largest = rows.iter().map(|r| r.max[sort]).fold(0.0f64, f64::max);
    let mut floor = 1e-9 * largest + 1e-300;
    if matches!(sort, 3..=6 | 8) {
        // The simulation's position resolution: a step moves latitude and longitude by
        // v·dt/R, lost to rounding below half an ulp of the angle, so velocity errors under
        // ulp·R/(2dt) never reach the position; over the run that is at most
        // ulp·steps/2 of angle (ulp ≤ |angle|·ε). Met by calibration residuals of a few
        // arcsec, whose velocity errors are ~1e-8 m/s.
        let p = &cfg.trajectory.start.position;
        let ulp = p.lat.abs().max(p.lon.abs()) * f64::EPSILON;
        let angle = 0.5 * ulp * cfg.steps() as f64;
        floor += match sort {
            3 | 4 => angle / DEG,
            _ => angle * 6.4e6,
        };
    }
    for (i, p) in planned.iter().enumerate() {
        let row = &mut rows[i];
        match p.entry.kind {
            Kind::Mean => {
                // The source's own errors ([`simulated_own`]): largest |x|, value at `at`.
                let Some([m, at]) = own[i] else { continue };
                let peak = row.max[sort];
                // Plus a rounding floor for a source that does nothing to this quantity.
                let tol = DETERMINISTIC_TOLERANCE * peak + floor;
                row.agrees =
                    Some((m[sort] - peak).abs() <= tol && (at[sort] - row.at[sort]).abs() <= tol);
                row.sim_max = Some(m);
                row.sim_at = Some(at);
            }
            Kind::Sigma => {
                let mine = &at_seeds[i];
                if mine.is_empty() {
                    continue;
                }
                let k = mine.len() as f64;
                let mut sd = [0.0; N_QUANTITIES];
                for (q, s) in sd.iter_mut().enumerate() {
                    let mean = mine.iter().map(|v| v[q]).sum::<f64>() / k;
                    let ss: f64 = mine.iter().map(|v| (v[q] - mean) * (v[q] - mean)).sum();
                    *s = sqrt(ss / (k - 1.0));
                }
                // As predicted: the horizontal spread from the north and east ones.
                sd[8] = sqrt(sd[5] * sd[5] + sd[6] * sd[6]);
                let sigma = row.at[sort];
                row.agrees = Some(if sigma > 0.0 {
                    let ratio = sd[sort] / sigma;
                    ratio >= lo && ratio <= hi
                } else {
                    // No effect predicted: none may be simulated, to rounding.
                    sd[sort] <= floor
                });
                row.sim_at = Some(sd);
            }
            Kind::Interaction => {}
        }
    }
    Some(())
}

/// One cell of [`Budget::table`]: text, or a number (NaN where there is none).
#[derive(Clone, Debug, PartialEq)]
pub enum Field {
    /// Text.
    Text(String),
    /// A number.
    Number(f64),
}

impl Budget {
    /// The rows every output writes (the CLI's budget.csv and budget.json, Python's
    /// DataFrame): each source in the order of [`Budget::rows`], then the two totals. Columns:
    /// `source`, `key`, `value`, `kind`, then per quantity `<q>_err_<unit>`: `max_…`, `at_…`,
    /// `share_…`, `sim_max_…`, `sim_at_…`; then `agrees` (`yes`, `no`, or empty).
    pub fn table(&self) -> Vec<Vec<(String, Field)>> {
        let names = field_names();
        let (nan, ones) = ([f64::NAN; N_QUANTITIES], [1.0; N_QUANTITIES]);
        // Per row: source, key, value, kind and agrees; then max, at, share, sim_max, sim_at.
        type Cells<'a> = ([&'a str; 5], [&'a [f64; N_QUANTITIES]; 5]);
        let mut rows: Vec<Cells> = self
            .rows
            .iter()
            .map(|r| {
                let e = &r.entry;
                let agrees = match r.agrees {
                    Some(true) => "yes",
                    Some(false) => "no",
                    None => "",
                };
                let sim_max = r.sim_max.as_ref().unwrap_or(&nan);
                let sim_at = r.sim_at.as_ref().unwrap_or(&nan);
                (
                    [&e.label, &e.key, &e.value, e.kind.name(), agrees],
                    [&r.max, &r.at, &r.share, sim_max, sim_at],
                )
            })
            .collect();
        for (label, kind, t) in [
            ("total (sum of means)", "total_mean", &self.total_mean),
            ("total (RSS of 1σ)", "total_sigma", &self.total_sigma),
        ] {
            rows.push((
                [label, "—", "", kind, ""],
                [&t.max_abs, &t.at, &ones, &nan, &nan],
            ));
        }
        let text = |k: &str, t: &str| (String::from(k), Field::Text(t.into()));
        rows.into_iter()
            .map(|(words, numbers)| {
                let mut r: Vec<(String, Field)> = ["source", "key", "value", "kind"]
                    .iter()
                    .zip(words)
                    .map(|(k, t)| text(k, t))
                    .collect();
                for (prefix, v) in ["max", "at", "share", "sim_max", "sim_at"]
                    .iter()
                    .zip(numbers)
                {
                    for (n, x) in names.iter().zip(v) {
                        r.push((format!("{prefix}_{n}"), Field::Number(*x)));
                    }
                }
                r.push(text("agrees", words[4]));
                r
            })
            .collect()
    }
}

#[cfg(all(test, feature = "std"))]
mod tests;
