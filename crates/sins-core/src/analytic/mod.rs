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
//!
//! - [`Predictor`]: the model stepped along a truth stream, interval by interval.
//! - [`predict`]: one scenario's prediction on its own; [`run_with_prediction`]: a run and its
//!   prediction over one truth.
//! - [`closed_form`]: the static responses to constant equivalent drifts and biases.

pub mod closed_form;
// The model's pieces are used by the predictor body, which is still a stub: until it lands,
// neither rustfmt nor the dead-code lint should hold the workspace's gate on this file.
// Remove both attributes when `predictor.rs` is merged.
#[rustfmt::skip]
#[allow(dead_code)]
mod model;
mod predictor;

pub use model::{State, N_STATES};
pub use predictor::Predictor;

use crate::errors::{Summary, N_QUANTITIES, QUANTITIES};
use crate::sim::{log_decimation, Interrupted, RunChain, SampleSink, SimConfig};
use crate::truth::TruthGenerator;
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

/// The prediction for `cfg` on its own (a truth stream of its own); `sink` receives a
/// predicted sample at the instants [`crate::sim::run`] would log at `log_rate_hz`. `stop` is
/// polled every 4096 intervals, as by [`crate::sim::run_until`].
pub fn predict(
    cfg: &SimConfig,
    log_rate_hz: f64,
    sink: &mut dyn PredictionSink,
    stop: &dyn Fn() -> bool,
) -> Result<Prediction, Interrupted> {
    let mut truth = TruthGenerator::new(&cfg.trajectory, cfg.dt_s());
    let mut pred = Predictor::new(cfg, &truth.state());
    sink.prediction(&pred.sample());
    let n = cfg.steps();
    let decim = log_decimation(cfg.imu.rate_hz, log_rate_hz);
    for k in 1..=n {
        if k % 4096 == 0 && stop() {
            return Err(Interrupted { steps_done: k - 1 });
        }
        let iv = truth.next_interval();
        pred.step(&iv);
        if k % decim == 0 || k == n {
            sink.prediction(&pred.sample());
        }
    }
    Ok(pred.finish())
}

/// A run of `cfg` and its prediction over one truth stream: `sink` and `psink` receive the
/// samples of the run and of the prediction at the same instants. The run's results equal
/// those of [`crate::sim::run_until`] bit for bit.
pub fn run_with_prediction(
    cfg: &SimConfig,
    log_rate_hz: f64,
    sink: &mut dyn SampleSink,
    psink: &mut dyn PredictionSink,
    stop: &dyn Fn() -> bool,
) -> Result<(Summary, Prediction), Interrupted> {
    let mut truth = TruthGenerator::new(&cfg.trajectory, cfg.dt_s());
    let start = truth.state();
    let mut chain = RunChain::new(cfg, &start);
    let mut pred = Predictor::new(cfg, &start);
    sink.sample(&chain.sample());
    psink.prediction(&pred.sample());
    let n = cfg.steps();
    let decim = log_decimation(cfg.imu.rate_hz, log_rate_hz);
    for k in 1..=n {
        if k % 4096 == 0 && stop() {
            return Err(Interrupted { steps_done: k - 1 });
        }
        let iv = truth.next_interval();
        chain.step(&iv);
        pred.step(&iv);
        if k % decim == 0 || k == n {
            sink.sample(&chain.sample());
            psink.prediction(&pred.sample());
        }
    }
    Ok((*chain.summary(), pred.finish()))
}
