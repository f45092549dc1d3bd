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
//! increments, C_b^n C_g^b K(θ̂) e (see [`crate::navcomputer::NavComputer::error_map`]); that
//! mode's geometric errors of an uncalibrated turntable are not sensor errors and are not
//! modelled (see [`caveat`]).
//!
//! - [`Predictor`]: the model stepped along a truth stream, interval by interval.
//! - [`predict`]: one scenario's prediction on its own; [`run_with_prediction`]: a run and its
//!   prediction over one truth; [`run_group_with_predictions`]: several runs and predictions
//!   over one truth (a sweep's runs that share a trajectory).
//! - [`closed_form`]: the static responses to constant equivalent drifts and biases.

pub mod closed_form;
mod model;
mod predictor;

pub use model::{State, N_STATES};
pub use predictor::{Predictor, GRID_S};

use crate::errors::{Summary, N_QUANTITIES, QUANTITIES};
use crate::sim::{drive, log_decimation, Interrupted, NullSink, RunChain, SampleSink, SimConfig};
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

/// The field name of each quantity's predicted 1σ, `<name>_err_<unit>_sigma`, in the order of
/// [`QUANTITIES`] (the means are [`crate::errors::field_names`]): the `/analytic` MCAP fields
/// and the Python prediction columns.
pub fn sigma_field_names() -> Vec<String> {
    crate::errors::field_names()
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

/// Why the prediction for `cfg` may not describe its simulation, if it may not: the model
/// is driven by sensor errors, and a `physical`-mode computer that assumes coincident frames
/// on a tilted turntable has geometric errors besides (a level oscillation of the tilt's size
/// and a heading drift of about Ω(α² + β²)/2), which are neither sensor errors nor small.
pub fn caveat(cfg: &SimConfig) -> Option<&'static str> {
    let t = &cfg.turntable;
    let uncalibrated =
        cfg.nav.mode == crate::nav::FidelityMode::Physical && t.assumed_geometry() != t.geometry;
    uncalibrated.then_some(
        "the prediction covers the sensor errors only: with nav.mode = \"physical\" and \
         nav.assumed_geometry = \"nominal\" on a tilted turntable, the uncalibrated tilts add \
         geometric errors that the linear model does not contain (set \
         nav.assumed_geometry = \"true\" or nav.mode = \"equivalent\" to compare)",
    )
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
    let decim = log_decimation(cfg.imu.rate_hz, log_rate_hz);
    drive(&mut truth, cfg.steps(), decim, stop, |iv, logged| {
        pred.step(iv);
        if logged {
            sink.prediction(&pred.sample());
        }
    })?;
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
    let decim = log_decimation(cfg.imu.rate_hz, log_rate_hz);
    drive(&mut truth, cfg.steps(), decim, stop, |iv, logged| {
        chain.step(iv);
        pred.step(iv);
        if logged {
            sink.sample(&chain.sample());
            psink.prediction(&pred.sample());
        }
    })?;
    Ok((*chain.summary(), pred.finish()))
}

/// What [`run_group_with_predictions`] returns: the runs' summaries and the predictions.
pub type GroupResults = (Vec<Summary>, Vec<Prediction>);

/// Several runs and several predictions over one truth stream, in lockstep: the truth is
/// generated once for all of them.
///
/// `sinks[i]` receives run `i`'s samples and, if `of[i]` is `Some(j)`, prediction `j`'s
/// samples at the same instants (each instant: the run's sample, then the predicted one).
/// Several runs may receive the same prediction: Monte Carlo runs of one combination differ
/// only in the seed, which the prediction does not depend on. Returns the runs' summaries
/// and the predictions, in the order of `cfgs` and `predicted`; each equals, bit for bit,
/// what [`crate::sim::run_until`] and [`predict`] give on their own (each chain and each
/// model sees the same truth intervals, and is sampled at the same instants).
///
/// Returns `None` if the configurations (runs and predictions) do not share trajectory,
/// IMU rate and duration, if there are no configurations at all, if `sinks` or `of` differ
/// in length from `cfgs`, or if `of` names a prediction that is not in `predicted`.
pub fn run_group_with_predictions(
    cfgs: &[SimConfig],
    predicted: &[SimConfig],
    of: &[Option<usize>],
    log_rate_hz: f64,
    sinks: &mut [&mut dyn RunSink],
    stop: &dyn Fn() -> bool,
) -> Option<Result<GroupResults, Interrupted>> {
    let first = cfgs.first().or(predicted.first())?;
    let shares_truth = |c: &SimConfig| {
        c.trajectory == first.trajectory
            && c.imu.rate_hz == first.imu.rate_hz
            && c.duration_s == first.duration_s
    };
    if sinks.len() != cfgs.len()
        || of.len() != cfgs.len()
        || of.iter().flatten().any(|&j| j >= predicted.len())
        || !cfgs.iter().chain(predicted).all(shares_truth)
    {
        return None;
    }
    let mut truth = TruthGenerator::new(&first.trajectory, first.dt_s());
    let start = truth.state();
    let mut chains: Vec<RunChain> = cfgs.iter().map(|c| RunChain::new(c, &start)).collect();
    let mut models: Vec<Predictor> = predicted
        .iter()
        .map(|c| Predictor::new(c, &start))
        .collect();
    // A model is sampled only where a sink takes its samples (sampling does not change it),
    // once per logged instant however many sinks take it.
    let wanted: Vec<bool> = (0..models.len()).map(|j| of.contains(&Some(j))).collect();
    let sample_all = |models: &[Predictor], samples: &mut Vec<Option<PredictionSample>>| {
        samples.clear();
        samples.extend(
            models
                .iter()
                .zip(&wanted)
                .map(|(m, &w)| w.then(|| m.sample())),
        );
    };
    let deliver = |chains: &[RunChain],
                   samples: &[Option<PredictionSample>],
                   sinks: &mut [&mut dyn RunSink]| {
        for ((chain, sink), j) in chains.iter().zip(sinks.iter_mut()).zip(of) {
            sink.sample(&chain.sample());
            if let Some(p) = j.and_then(|j| samples[j].as_ref()) {
                sink.prediction(p);
            }
        }
    };
    let mut samples = Vec::with_capacity(models.len());
    sample_all(&models, &mut samples);
    deliver(&chains, &samples, sinks);
    let decim = log_decimation(first.imu.rate_hz, log_rate_hz);
    let done = drive(&mut truth, first.steps(), decim, stop, |iv, logged| {
        for chain in chains.iter_mut() {
            chain.step(iv);
        }
        for model in models.iter_mut() {
            model.step(iv);
        }
        if logged {
            sample_all(&models, &mut samples);
            deliver(&chains, &samples, sinks);
        }
    });
    if let Err(e) = done {
        return Some(Err(e));
    }
    Some(Ok((
        chains.iter().map(|c| *c.summary()).collect(),
        models.iter_mut().map(Predictor::finish).collect(),
    )))
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use crate::sim::{run_until, Sample};
    use crate::sweep::shipped_scenario;

    /// Everything a sink was given, as bits (NaN compares equal to itself).
    #[derive(Default, Debug, PartialEq)]
    struct Recorder {
        samples: Vec<Vec<u64>>,
        predictions: Vec<Vec<u64>>,
    }

    fn sample_bits(s: &Sample) -> Vec<u64> {
        let mut v = vec![s.truth.t.to_bits(), s.errors.t.to_bits()];
        v.extend(s.errors.values.iter().map(|x| x.to_bits()));
        v
    }

    fn prediction_bits(p: &PredictionSample) -> Vec<u64> {
        let mut v = vec![p.t.to_bits()];
        v.extend(p.mean.iter().chain(&p.sigma).map(|x| x.to_bits()));
        v
    }

    impl SampleSink for Recorder {
        fn sample(&mut self, s: &Sample) {
            self.samples.push(sample_bits(s));
        }
    }

    impl PredictionSink for Recorder {
        fn prediction(&mut self, p: &PredictionSample) {
            self.predictions.push(prediction_bits(p));
        }
    }

    fn stats_bits(p: &Prediction) -> Vec<u64> {
        p.entries().iter().map(|(_, x)| x.to_bits()).collect()
    }

    /// The static scenario for 100 s (5000 intervals: past the 4096-step stop poll) with
    /// `overrides`.
    fn config(overrides: &[(&str, &str)]) -> SimConfig {
        let mut s = Scenario::from_toml_str(shipped_scenario("static").unwrap())
            .unwrap()
            .with_override("duration_s", "100.0")
            .unwrap();
        for (k, v) in overrides {
            s = s.with_override(k, v).unwrap();
        }
        s.to_sim_config()
    }

    #[test]
    fn a_group_with_predictions_equals_separate_runs_and_predictions() {
        let seed1 = config(&[("seed", "1")]);
        let seed2 = config(&[("seed", "2")]);
        let twin = config(&[("seed", "1"), ("turntable.tilt_gs_deg", "[0.0, 0.0, 0.0]")]);
        let other = config(&[("imu.gyro.bias_dph", "[1.0, 1.0, 1.0]")]);
        let cfgs = [seed1.clone(), seed2.clone(), twin.clone()];
        // Both seeds take prediction 0; the twin none; prediction 1 goes to no sink.
        let predicted = [seed1.clone(), other.clone()];
        let of = [Some(0), Some(0), None];
        let log_rate = 7.0;
        let mut recs: Vec<Recorder> = (0..3).map(|_| Recorder::default()).collect();
        let (summaries, predictions) = {
            let mut sinks: Vec<&mut dyn RunSink> =
                recs.iter_mut().map(|r| r as &mut dyn RunSink).collect();
            run_group_with_predictions(&cfgs, &predicted, &of, log_rate, &mut sinks, &|| false)
                .expect("the configurations share the truth")
                .expect("not stopped")
        };
        // Each run on its own.
        for (i, c) in cfgs.iter().enumerate() {
            let mut alone = Recorder::default();
            let s = run_until(c, log_rate, &mut alone, &|| false).unwrap();
            assert_eq!(s, summaries[i], "summary of run {i}");
            assert_eq!(alone.samples, recs[i].samples, "samples of run {i}");
        }
        // Each prediction on its own, and its samples where `of` sends them.
        for (j, c) in predicted.iter().enumerate() {
            let mut alone = Recorder::default();
            let p = predict(c, log_rate, &mut alone, &|| false).unwrap();
            assert_eq!(
                stats_bits(&p),
                stats_bits(&predictions[j]),
                "prediction {j}"
            );
            for (i, o) in of.iter().enumerate() {
                if *o == Some(j) {
                    assert_eq!(alone.predictions, recs[i].predictions, "run {i}");
                }
            }
        }
        assert!(
            recs[2].predictions.is_empty(),
            "the twin takes no prediction"
        );
        // Predicted samples at the run's instants: t = 0, every log interval, the end.
        assert_eq!(recs[0].samples.len(), recs[0].predictions.len());
        for (s, p) in recs[0].samples.iter().zip(&recs[0].predictions) {
            assert_eq!(s[0], p[0], "same instant");
        }
        // And the run-and-prediction pair of `run_with_prediction`.
        let mut run_rec = Recorder::default();
        let mut pred_rec = Recorder::default();
        let (s, p) =
            run_with_prediction(&seed2, log_rate, &mut run_rec, &mut pred_rec, &|| false).unwrap();
        assert_eq!(s, summaries[1]);
        assert_eq!(stats_bits(&p), stats_bits(&predictions[0]));
        assert_eq!(run_rec.samples, recs[1].samples);
        assert_eq!(pred_rec.predictions, recs[1].predictions);
    }

    #[test]
    fn predictions_alone_and_mismatched_groups() {
        let a = config(&[]);
        // Only predictions: no runs.
        let (s, p) =
            run_group_with_predictions(&[], std::slice::from_ref(&a), &[], 10.0, &mut [], &|| {
                false
            })
            .unwrap()
            .unwrap();
        assert!(s.is_empty());
        let alone = predict(&a, 10.0, &mut NullPredictionSink, &|| false).unwrap();
        assert_eq!(stats_bits(&p[0]), stats_bits(&alone));
        // Nothing at all, another trajectory, a bad index, too few sinks: None.
        assert!(run_group_with_predictions(&[], &[], &[], 10.0, &mut [], &|| false).is_none());
        let moving = config(&[("start.speed_mps", "10.0")]);
        let mut n1 = NullSink;
        let mut n2 = NullSink;
        {
            let mut sinks: Vec<&mut dyn RunSink> = vec![&mut n1];
            assert!(run_group_with_predictions(
                std::slice::from_ref(&a),
                &[moving],
                &[None],
                10.0,
                &mut sinks,
                &|| false
            )
            .is_none());
            assert!(run_group_with_predictions(
                std::slice::from_ref(&a),
                std::slice::from_ref(&a),
                &[Some(1)],
                10.0,
                &mut sinks,
                &|| false
            )
            .is_none());
        }
        let mut sinks: Vec<&mut dyn RunSink> = vec![&mut n1, &mut n2];
        assert!(run_group_with_predictions(
            std::slice::from_ref(&a),
            &[],
            &[None],
            10.0,
            &mut sinks,
            &|| false
        )
        .is_none());
    }

    #[test]
    fn a_stop_interrupts_the_group() {
        let a = config(&[]);
        let mut n = NullSink;
        let mut sinks: Vec<&mut dyn RunSink> = vec![&mut n];
        let r = run_group_with_predictions(
            std::slice::from_ref(&a),
            std::slice::from_ref(&a),
            &[Some(0)],
            10.0,
            &mut sinks,
            &|| true,
        )
        .unwrap();
        assert_eq!(r.unwrap_err(), Interrupted { steps_done: 4095 });
    }
}
