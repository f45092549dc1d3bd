//! Analytic error models beside the simulation: a linear error-state model propagated along
//! the simulated truth, its covariance for the random sensor errors, and closed-form static
//! responses (the corrected eq. 13 of the paper). Derivations: `docs/analytic.md`.
//!
//! # The error state
//! Nine states in the ENU navigation frame n, as in Titterton & Weston (ch. 12) and PSINS:
//! - φ = [φ_E, φ_N, φ_U], rad: the attitude error of the computed frame, C̃_b^n = (I − φ×) C_b^n;
//! - δv = [δv_E, δv_N, δv_U], m/s: navigated minus true velocity;
//! - δL, δλ (rad) and δh (m): navigated minus true latitude, longitude, height.
//!
//! φ̇ = −ω_in^n × φ + δω_in^n − C_b^n δω_ib^b
//! δv̇ = f^n × φ − (2ω_ie^n + ω_en^n) × δv + v^n × (2δω_ie^n + δω_en^n) + δg^n + C_b^n δf^b
//! δL̇ = δv_N/(R_M+h) − v_N δh/(R_M+h)²,  δλ̇ = δv_E sec L/(R_N+h) + v_E sec L tan L δL/(R_N+h)
//! − v_E sec L δh/(R_N+h)²,  δḣ = δv_U,
//!
//! with the vertical channel treated as the mechanization treats it (free, held at truth, or
//! damped by the same loop). The drive δω_ib^b, δf^b is the equivalent sensor error of the
//! turntable model, C_g^b(θ(t))·δ^g for the rotating layer and C_f^b·δ^f for the fixed one,
//! computed by the same code as the `equivalent` fidelity mode, so the modulation is in it.
//! In the `physical` mode the drive is the error of the computer's rebuilt sensor-frame
//! increments, C_b^n C_g^b K(θ̂) e (see `crate::nav::navcomputer::NavComputer::error_map`), plus,
//! when the computer does not know its table exactly (calibration residuals, an uncalibrated
//! tilt or encoder offset, an encoder scale factor), the error its assumed geometry alone
//! makes in the increments it rebuilds and the offset it puts in the body attitude it
//! reports. Whether a prediction is inside the linear regime: [`outside_linear_regime`].
//!
//! - `Predictor`: the model stepped along a truth stream, interval by interval; the drivers
//!   of `crate::lockstep` step it beside the runs ([`crate::lockstep::predict`]: one
//!   scenario's prediction on its own; [`crate::lockstep::run_group`]: runs and predictions
//!   over one truth).
//! - `SourcePredictor`: the same model with its drive split into one column per error
//!   source, all propagated in one pass (the error budget's engine, [`crate::analysis::budget`]).
//! - [`closed_form`]: the static responses to constant equivalent drifts and biases.

pub mod closed_form;
mod model;
mod predictor;
mod sources;

pub(crate) use predictor::Predictor;
pub use sources::Source;
pub(crate) use sources::{ColumnStats, SourcePrediction, SourcePredictor};

use crate::nav::errors::{Summary, N_QUANTITIES, QUANTITIES};
use crate::sim::{NullSink, SampleSink};
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

/// The prediction at one instant, in the reporting units of [`QUANTITIES`] (deg, m, m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PredictionSample {
    /// Time, s.
    pub t: f64,
    /// The predicted (mean) error of each quantity: the response to the deterministic errors
    /// (constant biases, scale factors, axis errors, table-rate error, initial errors).
    pub mean: [f64; N_QUANTITIES],
    /// The predicted 1σ of each quantity from the random errors (turn-on bias, Gauss-Markov,
    /// bias random walk, white noise). For `horiz` it is √(σ_north² + σ_east²).
    pub sigma: [f64; N_QUANTITIES],
}

/// The field name of each quantity's predicted 1σ, `<name>_err_<unit>_sigma`, in the order of
/// [`QUANTITIES`] (the means are [`crate::nav::errors::field_names`]): the `/analytic` MCAP fields
/// and the Python prediction columns.
pub fn sigma_field_names() -> Vec<String> {
    crate::nav::errors::field_names()
        .into_iter()
        .map(|k| format!("{k}_sigma"))
        .collect()
}

/// Receives the predicted samples, at the same instants as the run's [`SampleSink`].
pub trait PredictionSink {
    /// Called at t = 0, every log interval and at the end.
    fn prediction(&mut self, p: &PredictionSample);
}

/// A prediction sink that drops every sample.
#[derive(Clone, Copy, Debug, Default)]
pub struct NullPredictionSink;

impl PredictionSink for NullPredictionSink {
    fn prediction(&mut self, _: &PredictionSample) {}
}

impl<F: FnMut(&PredictionSample)> PredictionSink for F {
    fn prediction(&mut self, p: &PredictionSample) {
        self(p)
    }
}

/// [`NullSink`] drops predicted samples too, so it can stand for a [`RunSink`].
impl PredictionSink for NullSink {
    fn prediction(&mut self, _: &PredictionSample) {}
}

/// A sink for a run's samples and for the predicted samples that go with them (one log file
/// that holds both, for example). Every type that is both sinks is one.
pub trait RunSink: SampleSink + PredictionSink {}

impl<T: SampleSink + PredictionSink + ?Sized> RunSink for T {}

/// The prediction's statistics over a run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Prediction {
    /// Statistics of the predicted mean error, in the form of the simulation's [`Summary`]
    /// (over the model's propagation instants instead of every IMU interval).
    pub mean: Summary,
    /// 1σ of each quantity at the end of the run (order of [`QUANTITIES`]).
    pub sigma_final: [f64; N_QUANTITIES],
    /// Largest 1σ of each quantity over the run.
    pub sigma_max: [f64; N_QUANTITIES],
}

impl Prediction {
    /// The statistics as (key, value) pairs: `pred_<key>` for every key of
    /// [`Summary::entries`], then `pred_sigma_final_<q>_err_<unit>` and
    /// `pred_sigma_max_<q>_err_<unit>` in the order of [`QUANTITIES`].
    pub fn entries(&self) -> Vec<(String, f64)> {
        let mut out: Vec<(String, f64)> = self
            .mean
            .entries()
            .into_iter()
            .map(|(k, v)| (format!("pred_{k}"), v))
            .collect();
        for (s, (q, u)) in self.sigma_final.iter().zip(QUANTITIES.iter()) {
            out.push((format!("pred_sigma_final_{q}_err_{u}"), *s));
        }
        for (s, (q, u)) in self.sigma_max.iter().zip(QUANTITIES.iter()) {
            out.push((format!("pred_sigma_max_{q}_err_{u}"), *s));
        }
        out
    }
}

/// The largest angular error (rad) up to which the model is taken to describe its
/// simulation. What the linear model leaves out are products of two errors, each at most
/// ε·X with ε the largest angular error (attitude; position as an angle, |δr|/R) and X the
/// quantity it multiplies (`docs/analytic.md` §2.5): past ε = 0.02 rad (1.15°) they exceed
/// 2% of the largest errors, and more of smaller ones.
pub const LINEAR_LIMIT_RAD: f64 = 0.02;

/// Mean Earth radius that turns a position error into an angle for [`LINEAR_LIMIT_RAD`], m.
const EARTH_RADIUS_M: f64 = 6.371e6;

/// The largest angular error of a prediction, rad: the largest of the predicted peak |mean|
/// and the largest 1σ of roll, pitch and heading, and of the horizontal position error as an
/// angle. `get` looks a statistic up by its key of [`Prediction::entries`] (`pred_max_…`,
/// `pred_sigma_max_…`), so a summary row read back serves as well as a [`Prediction`].
pub fn largest_predicted_angle_rad(get: impl Fn(&str) -> Option<f64>) -> f64 {
    let mut eps = 0.0f64;
    for kind in ["max", "sigma_max"] {
        for q in ["roll", "pitch", "heading"] {
            let v = get(&format!("pred_{kind}_{q}_err_deg")).unwrap_or(0.0);
            eps = eps.max(v.abs() * crate::model::math::DEG);
        }
        let h = get(&format!("pred_{kind}_horiz_err_m")).unwrap_or(0.0);
        eps = eps.max(h.abs() / EARTH_RADIUS_M);
    }
    eps
}

impl Prediction {
    /// [`largest_predicted_angle_rad`] of this prediction.
    pub fn largest_angle_rad(&self) -> f64 {
        let entries = self.entries();
        largest_predicted_angle_rad(|k| entries.iter().find(|(e, _)| e == k).map(|(_, v)| *v))
    }
}

/// Why a prediction whose largest angular error is `eps_rad` (see
/// [`largest_predicted_angle_rad`]) may not describe its simulation, if it may not: past
/// [`LINEAR_LIMIT_RAD`] the products the linear model neglects exceed 2% of the errors.
/// Everything the simulation contains is in the model's drive (sensor errors, the table
/// rate error, and in the physical mode every error of the geometry and the encoder the
/// computer assumes); only its size can put a run outside the model. Large errors come from
/// an uncalibrated computer on a tilted table (a heading drift Ω(α² + β²)/2: ~10°/h at the
/// paper's tilts), from coarse sensors, or from long runs.
pub fn outside_linear_regime(eps_rad: f64) -> Option<String> {
    (eps_rad > LINEAR_LIMIT_RAD || eps_rad.is_nan()).then(|| {
        format!(
            "the predicted errors reach {:.3}° (largest attitude error, or position error as an \
             angle), past the linear model's regime of {:.2}°: the products of errors it \
             neglects exceed 2% there, so compare with the simulation rather than the \
             prediction",
            eps_rad / crate::model::math::DEG,
            LINEAR_LIMIT_RAD / crate::model::math::DEG
        )
    })
}
