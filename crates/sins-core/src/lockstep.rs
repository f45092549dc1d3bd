//! The drivers: runs and their analytic predictions stepped in lockstep over one truth.
//!
//! Every driver here is a thin wrapper over one private loop, which generates a truth stream
//! once, steps each run's [`RunChain`] and each [`Predictor`] along it interval by interval on
//! the clock of [`crate::sim`], and hands the chains and models to the sinks at the logged
//! instants (t = 0, about every 1/`log_rate_hz` seconds, and the end). So a run's results are
//! the same, bit for bit, whichever driver ran it and whatever ran beside it: each chain and
//! each model sees the same truth intervals and is sampled at the same instants.
//!
//! - [`run`], [`run_until`]: one run; [`predict`]: one prediction on its own;
//!   [`run_with_prediction`]: a run and its prediction; [`run_pair`]: two runs over one
//!   truth, their samples given together (a run and the same run less one error);
//!   [`run_beside`]: several runs beside one reference run, each sample given with the
//!   reference's.
//! - [`run_group`]: several runs and predictions (a sweep's runs, their twins and their
//!   predictions); those that share a truth go in lockstep, the rest one truth after another.

use crate::analytic::{Prediction, PredictionSample, PredictionSink, Predictor, RunSink};
use crate::nav::align::AlignError;
use crate::nav::errors::Summary;
use crate::sim::{
    drive, log_decimation, Interrupted, RunChain, RunError, Sample, SampleSink, SimConfig,
};
use crate::truth::TruthGenerator;
use alloc::vec;
use alloc::vec::Vec;

/// One run of a [`run_group`].
pub struct Run<'a> {
    /// What to run.
    pub cfg: &'a SimConfig,
    /// Where its samples go.
    pub sink: &'a mut dyn RunSink,
    /// The prediction (an index into the group's predicted configurations) whose samples go
    /// to the same sink, at the same instants; `None`: no predicted samples.
    pub prediction: Option<usize>,
}

/// What [`run_group`] returns: the runs' summaries and the predictions, in the order given.
pub type GroupResults = (Vec<Summary>, Vec<Prediction>);

/// Whether two configurations have the same truth stream: trajectory, IMU rate, duration.
fn shares_truth(a: &SimConfig, b: &SimConfig) -> bool {
    a.trajectory == b.trajectory && a.imu.rate_hz == b.imu.rate_hz && a.duration_s == b.duration_s
}

/// The truth of `first` at its start and a chain per run of `runs` started on it (each
/// self-alignment runs here, before the loop): a failing alignment is the error, with the
/// index of its run.
fn start(first: &SimConfig, runs: &[&SimConfig]) -> Result<Started, RunError> {
    let truth = TruthGenerator::new(&first.trajectory, first.dt_s());
    let start = truth.state();
    let chains = runs
        .iter()
        .enumerate()
        .map(|(run, c)| RunChain::new(c, &start).map_err(|error| RunError::Align { run, error }))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((truth, chains))
}

/// What [`start`] gives: the truth and the runs' chains.
type Started = (TruthGenerator, Vec<RunChain>);

/// The one loop every driver runs: the truth and chains of [`start`] (whose runs, and
/// `predicted`, must share the truth of `first`) and a model per prediction started on the
/// truth's first state, all stepped interval by interval; `log` is given them at t = 0 and
/// at every logged instant.
fn lockstep(
    first: &SimConfig,
    (mut truth, mut chains): Started,
    predicted: &[&SimConfig],
    log_rate_hz: f64,
    stop: &dyn Fn() -> bool,
    mut log: impl FnMut(&[RunChain], &[Predictor]),
) -> Result<GroupResults, Interrupted> {
    let start = truth.state();
    let mut models: Vec<Predictor> = predicted
        .iter()
        .map(|c| Predictor::new(c, &start))
        .collect();
    log(&chains, &models);
    let decim = log_decimation(first.imu.rate_hz, log_rate_hz);
    drive(&mut truth, first.steps(), decim, stop, |iv, logged| {
        for chain in chains.iter_mut() {
            chain.step(iv);
        }
        for model in models.iter_mut() {
            model.step(iv);
        }
        if logged {
            log(&chains, &models);
        }
    })?;
    Ok((
        chains.iter().map(|c| *c.summary()).collect(),
        models.iter_mut().map(Predictor::finish).collect(),
    ))
}

/// Runs `cfg` to the end; `sink` receives a sample at t = 0, about every 1/`log_rate_hz`
/// seconds, and at the end. The error is a self-alignment that failed (nothing ran).
pub fn run(
    cfg: &SimConfig,
    log_rate_hz: f64,
    sink: &mut dyn SampleSink,
) -> Result<Summary, AlignError> {
    // `stop` never asks to stop, so the only error left is the alignment's.
    match run_until(cfg, log_rate_hz, sink, &|| false) {
        Ok(s) => Ok(s),
        Err(RunError::Align { error, .. }) => Err(error),
        Err(RunError::Interrupted(_)) => Ok(Summary::default()),
    }
}

/// As [`run`], polling `stop` every 4096 intervals; returns `Err` if it asked to stop or
/// the run's self-alignment failed.
pub fn run_until(
    cfg: &SimConfig,
    log_rate_hz: f64,
    sink: &mut dyn SampleSink,
    stop: &dyn Fn() -> bool,
) -> Result<Summary, RunError> {
    let started = start(cfg, &[cfg])?;
    let (summaries, _) = lockstep(cfg, started, &[], log_rate_hz, stop, |chains, _| {
        for c in chains {
            sink.sample(&c.sample());
        }
    })?;
    Ok(summaries.first().copied().unwrap_or_default())
}

/// The prediction for `cfg` on its own (a truth stream of its own); `sink` receives a
/// predicted sample at the instants [`run`] would log at `log_rate_hz`. `stop` is polled as
/// by [`run_until`].
pub fn predict(
    cfg: &SimConfig,
    log_rate_hz: f64,
    sink: &mut dyn PredictionSink,
    stop: &dyn Fn() -> bool,
) -> Result<Prediction, Interrupted> {
    let truth = TruthGenerator::new(&cfg.trajectory, cfg.dt_s());
    let (_, predictions) = lockstep(
        cfg,
        (truth, Vec::new()),
        &[cfg],
        log_rate_hz,
        stop,
        |_, models| {
            for m in models {
                sink.prediction(&m.sample());
            }
        },
    )?;
    Ok(predictions.first().copied().unwrap_or_default())
}

/// Predictions over one truth stepped a stretch at a time: [`Self::advance`] goes on until a
/// number of instants more are logged, and the group can be cloned between stretches and
/// resumed, so a caller can step many predictions in stretches on threads and fold their
/// samples instant by instant without keeping their series. Each model's samples are, bit
/// for bit, those [`predict`] gives at the same instants: the same truth stream (generated
/// once for the group), the same model, the same clock (t = 0, every
/// `round(imu_rate / log_rate)`-th interval and the last), `stop` polled at the same
/// intervals.
#[derive(Clone, Debug)]
pub(crate) struct PredictionRun {
    truth: TruthGenerator,
    models: Vec<Predictor>,
    /// IMU intervals stepped, of `steps`.
    done: u64,
    steps: u64,
    decim: u64,
    /// Whether the sample at t = 0 was given.
    started: bool,
}

impl PredictionRun {
    /// The predictions of `cfgs` logged at `log_rate_hz` over the truth of the first, at
    /// t = 0 with nothing logged yet.
    ///
    /// # Panics
    /// If `cfgs` is empty or they do not share one truth (trajectory, IMU rate, duration): a
    /// mistake of the calling code, which predicts one scenario with other errors.
    pub fn new(cfgs: &[&SimConfig], log_rate_hz: f64) -> Self {
        let first = cfgs[0];
        assert!(
            cfgs.iter().all(|c| shares_truth(first, c)),
            "predictions side by side over another truth"
        );
        let truth = TruthGenerator::new(&first.trajectory, first.dt_s());
        let start = truth.state();
        Self {
            models: cfgs.iter().map(|c| Predictor::new(c, &start)).collect(),
            truth,
            done: 0,
            steps: first.steps(),
            decim: log_decimation(first.imu.rate_hz, log_rate_hz),
            started: false,
        }
    }

    /// Steps on until `logged` more instants are logged (the first call's first is t = 0) or
    /// the run ends, `sink` receiving each logged sample of each model with the model's
    /// index, the models in order at each instant; returns whether the run is over. `stop`
    /// is polled as by [`run_until`].
    pub fn advance(
        &mut self,
        logged: usize,
        sink: &mut dyn FnMut(usize, &PredictionSample),
        stop: &dyn Fn() -> bool,
    ) -> Result<bool, Interrupted> {
        let mut given = 0;
        if !self.started && logged > 0 {
            for (i, m) in self.models.iter().enumerate() {
                sink(i, &m.sample());
            }
            self.started = true;
            given += 1;
        }
        while given < logged && self.done < self.steps {
            // The clock of `sim::drive`, resumed at interval `done`.
            let k = self.done + 1;
            if k.is_multiple_of(4096) && stop() {
                return Err(Interrupted { steps_done: k - 1 });
            }
            let iv = self.truth.advance();
            for m in self.models.iter_mut() {
                m.step(iv);
            }
            self.done = k;
            if k.is_multiple_of(self.decim) || k == self.steps {
                for (i, m) in self.models.iter().enumerate() {
                    sink(i, &m.sample());
                }
                given += 1;
            }
        }
        Ok(self.is_over())
    }

    /// Whether every interval is stepped and every instant logged.
    pub fn is_over(&self) -> bool {
        self.started && self.done >= self.steps
    }
}

/// A run of `cfg` and its prediction over one truth stream: `sink` and `psink` receive the
/// samples of the run and of the prediction at the same instants (the run's first).
pub fn run_with_prediction(
    cfg: &SimConfig,
    log_rate_hz: f64,
    sink: &mut dyn SampleSink,
    psink: &mut dyn PredictionSink,
    stop: &dyn Fn() -> bool,
) -> Result<(Summary, Prediction), RunError> {
    let started = start(cfg, &[cfg])?;
    let (summaries, predictions) =
        lockstep(cfg, started, &[cfg], log_rate_hz, stop, |chains, models| {
            for c in chains {
                sink.sample(&c.sample());
            }
            for m in models {
                psink.prediction(&m.sample());
            }
        })?;
    Ok((
        summaries.first().copied().unwrap_or_default(),
        predictions.first().copied().unwrap_or_default(),
    ))
}

/// Two runs over one truth, stepped in lockstep: `sink` receives their samples together at
/// every logged instant (as [`run`] logs them), so a caller can fold their difference as
/// the runs go and keep nothing per instant. Each run equals, bit for bit, what
/// [`run_until`] gives on its own. `stop` is polled as by [`run_until`].
///
/// # Panics
/// If `a` and `b` do not share a truth (trajectory, IMU rate and duration): a mistake of the
/// calling code, which pairs a run with the same run less one of its errors.
///
/// A failed self-alignment names run 0 for `a`, 1 for `b`.
pub fn run_pair(
    a: &SimConfig,
    b: &SimConfig,
    log_rate_hz: f64,
    sink: &mut dyn FnMut(&Sample, &Sample),
    stop: &dyn Fn() -> bool,
) -> Result<(Summary, Summary), RunError> {
    let (b_summary, a_summary) = run_beside(
        b,
        &[a],
        log_rate_hz,
        &mut |reference, _, run| sink(run, reference),
        stop,
    )
    .map_err(|e| match e {
        // `run_beside` counts the reference (b) first.
        RunError::Align { run, error } => RunError::Align {
            run: 1 - run,
            error,
        },
        e => e,
    })?;
    Ok((a_summary[0], b_summary))
}

/// Runs beside a reference run over one truth, stepped in lockstep: at every logged instant
/// (as [`run`] logs them) `sink` receives the reference's sample with each run's, `(i, run
/// i's sample)` in the order of `runs`, so a caller can fold each run's difference from the
/// reference as they go, the reference stepped once for all. Each run equals, bit for bit,
/// what [`run_until`] gives on its own. `stop` is polled as by [`run_until`]. Returns the
/// reference's summary and the runs'.
///
/// A failed self-alignment names run 0 for the reference, i + 1 for `runs[i]`.
///
/// # Panics
/// If a run does not share the reference's truth (trajectory, IMU rate and duration): a
/// mistake of the calling code, which sets runs beside the same run less their errors.
pub fn run_beside(
    reference: &SimConfig,
    runs: &[&SimConfig],
    log_rate_hz: f64,
    sink: &mut dyn FnMut(&Sample, usize, &Sample),
    stop: &dyn Fn() -> bool,
) -> Result<(Summary, Vec<Summary>), RunError> {
    assert!(
        runs.iter().all(|r| shares_truth(reference, r)),
        "runs beside a reference over another truth"
    );
    let mut all = Vec::with_capacity(runs.len() + 1);
    all.push(reference);
    all.extend_from_slice(runs);
    let started = start(reference, &all)?;
    let (mut s, _) = lockstep(reference, started, &[], log_rate_hz, stop, |chains, _| {
        let r = chains[0].sample();
        for (i, c) in chains[1..].iter().enumerate() {
            sink(&r, i, &c.sample());
        }
    })?;
    let first = s.remove(0);
    Ok((first, s))
}

/// Several runs and several predictions, each run's samples (and, if it takes one, its
/// prediction's samples) going to its own sink.
///
/// Runs and predictions that share a truth (trajectory, IMU rate and duration) are stepped
/// in lockstep over one truth stream, generated once for all of them; groups with different
/// truths run one after the other. Several runs may take the same prediction: Monte Carlo
/// runs of one combination differ only in the seed, which the prediction does not depend on.
/// At each logged instant a sink receives the run's sample, then the predicted one.
///
/// Returns the runs' summaries and the predictions, in the order of `runs` and `predicted`;
/// each equals, bit for bit, what [`run_until`] and [`predict`] give on their own. `stop` is
/// polled as by [`run_until`]; after a stop nothing is returned, nor after a failed
/// self-alignment (which names its run's index in `runs`; its group runs nothing, and no
/// later group runs).
///
/// # Panics
/// If a run's `prediction` is not an index into `predicted`, or names a prediction whose
/// truth differs from the run's (its samples could not be at the run's instants): both are
/// mistakes of the calling code, which predicts a run's own scenario.
pub fn run_group(
    runs: &mut [Run<'_>],
    predicted: &[&SimConfig],
    log_rate_hz: f64,
    stop: &dyn Fn() -> bool,
) -> Result<GroupResults, RunError> {
    // The truth groups, in order of first appearance: a representative configuration, then
    // the indices of its runs and of its predictions.
    let mut groups: Vec<(&SimConfig, Vec<usize>, Vec<usize>)> = Vec::new();
    let mut group_of_run = Vec::with_capacity(runs.len());
    for (i, r) in runs.iter().enumerate() {
        let g = match groups.iter().position(|(c, _, _)| shares_truth(c, r.cfg)) {
            Some(g) => g,
            None => {
                groups.push((r.cfg, Vec::new(), Vec::new()));
                groups.len() - 1
            }
        };
        groups[g].1.push(i);
        group_of_run.push(g);
    }
    for (j, p) in predicted.iter().enumerate() {
        match groups.iter().position(|(c, _, _)| shares_truth(c, p)) {
            Some(g) => groups[g].2.push(j),
            None => groups.push((*p, Vec::new(), vec![j])),
        }
    }
    for (i, r) in runs.iter().enumerate() {
        if let Some(j) = r.prediction {
            assert!(
                j < predicted.len(),
                "run {i} takes prediction {j} of {}",
                predicted.len()
            );
            assert!(
                shares_truth(r.cfg, predicted[j]),
                "run {i} takes prediction {j}, whose truth is another"
            );
        }
    }
    let mut summaries = vec![Summary::default(); runs.len()];
    let mut predictions = vec![Prediction::default(); predicted.len()];
    for (g, (first, run_ids, pred_ids)) in groups.iter().enumerate() {
        let cfgs: Vec<&SimConfig> = run_ids.iter().map(|&i| runs[i].cfg).collect();
        let pcfgs: Vec<&SimConfig> = pred_ids.iter().map(|&j| predicted[j]).collect();
        let mut members: Vec<&mut Run<'_>> = runs
            .iter_mut()
            .zip(&group_of_run)
            .filter(|(_, &k)| k == g)
            .map(|(r, _)| r)
            .collect();
        // Each run's prediction as an index among this group's models.
        let local: Vec<Option<usize>> = members
            .iter()
            .map(|r| {
                r.prediction
                    .and_then(|j| pred_ids.iter().position(|&k| k == j))
            })
            .collect();
        // A model is sampled only where a sink takes its samples (sampling does not change
        // it), once per logged instant however many sinks take it.
        let wanted: Vec<bool> = (0..pcfgs.len()).map(|m| local.contains(&Some(m))).collect();
        let mut samples: Vec<Option<PredictionSample>> = Vec::with_capacity(pcfgs.len());
        // A failed alignment names its run among all the runs given.
        let started = start(first, &cfgs).map_err(|e| match e {
            RunError::Align { run, error } => RunError::Align {
                run: run_ids[run],
                error,
            },
            e => e,
        })?;
        let (s, p) = lockstep(
            first,
            started,
            &pcfgs,
            log_rate_hz,
            stop,
            |chains, models| {
                samples.clear();
                samples.extend(
                    models
                        .iter()
                        .zip(&wanted)
                        .map(|(m, &w)| w.then(|| m.sample())),
                );
                for ((chain, run), m) in chains.iter().zip(members.iter_mut()).zip(&local) {
                    run.sink.sample(&chain.sample());
                    if let Some(p) = m.and_then(|m| samples[m].as_ref()) {
                        run.sink.prediction(p);
                    }
                }
            },
        )?;
        for (&i, s) in run_ids.iter().zip(s) {
            summaries[i] = s;
        }
        for (&j, p) in pred_ids.iter().zip(p) {
            predictions[j] = p;
        }
    }
    Ok((summaries, predictions))
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;
    use crate::scenario::Shipped;
    use crate::sim::NullSink;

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
        let mut s = Shipped::Static
            .scenario()
            .unwrap()
            .with_override("duration_s", "100.0")
            .unwrap();
        for (k, v) in overrides {
            s = s.with_override(k, v).unwrap();
        }
        s.to_sim_config()
    }

    /// Runs beside a reference, and a pair, are each what they give alone, bit for bit:
    /// the reference's samples come with every run's, once per run at each instant, and the
    /// summaries are the runs' own.
    #[test]
    fn runs_beside_a_reference_equal_separate_runs() {
        let reference = config(&[("seed", "1")]);
        let seed2 = config(&[("seed", "2")]);
        let twin = config(&[("seed", "1"), ("turntable.tilt_gs_deg", "[0.0, 0.0, 0.0]")]);
        let log_rate = 7.0;
        let alone = |c: &SimConfig| {
            let mut r = Recorder::default();
            let s = run_until(c, log_rate, &mut r, &|| false).unwrap();
            (s, r.samples)
        };
        let mut seen_ref: Vec<Vec<Vec<u64>>> = vec![Vec::new(); 2];
        let mut seen: Vec<Vec<Vec<u64>>> = vec![Vec::new(); 2];
        let (s_ref, s_runs) = run_beside(
            &reference,
            &[&seed2, &twin],
            log_rate,
            &mut |r, i, s| {
                seen_ref[i].push(sample_bits(r));
                seen[i].push(sample_bits(s));
            },
            &|| false,
        )
        .unwrap();
        let (want_ref, want_ref_samples) = alone(&reference);
        assert_eq!(s_ref, want_ref);
        for (i, c) in [&seed2, &twin].iter().enumerate() {
            let (want, samples) = alone(c);
            assert_eq!(s_runs[i], want, "summary of run {i}");
            assert_eq!(seen[i], samples, "samples of run {i}");
            assert_eq!(seen_ref[i], want_ref_samples, "reference beside run {i}");
        }
        assert!(seen[0].len() > 700, "{} instants", seen[0].len());
        // A pair: (a, b) as given.
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let (sa, sb) = run_pair(
            &seed2,
            &reference,
            log_rate,
            &mut |x, y| {
                a.push(sample_bits(x));
                b.push(sample_bits(y));
            },
            &|| false,
        )
        .unwrap();
        assert_eq!((sa, a), alone(&seed2));
        assert_eq!((sb, b), alone(&reference));
    }

    #[test]
    fn a_group_with_predictions_equals_separate_runs_and_predictions() {
        let seed1 = config(&[("seed", "1")]);
        let seed2 = config(&[("seed", "2")]);
        let twin = config(&[("seed", "1"), ("turntable.tilt_gs_deg", "[0.0, 0.0, 0.0]")]);
        let other = config(&[("imu.gyro.bias_dph", "[1.0, 1.0, 1.0]")]);
        let cfgs = [seed1.clone(), seed2.clone(), twin.clone()];
        // Both seeds take prediction 0; the twin none; prediction 1 goes to no sink.
        let predicted = [&seed1, &other];
        let of = [Some(0), Some(0), None];
        let log_rate = 7.0;
        let mut recs: Vec<Recorder> = (0..3).map(|_| Recorder::default()).collect();
        let (summaries, predictions) = {
            let mut runs: Vec<Run<'_>> = cfgs
                .iter()
                .zip(recs.iter_mut())
                .zip(of)
                .map(|((cfg, r), prediction)| Run {
                    cfg,
                    sink: r,
                    prediction,
                })
                .collect();
            run_group(&mut runs, &predicted, log_rate, &|| false).expect("not stopped")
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
    fn predictions_alone_and_groups_of_several_truths() {
        let a = config(&[]);
        // Only predictions: no runs.
        let (s, p) = run_group(&mut [], &[&a], 10.0, &|| false).unwrap();
        assert!(s.is_empty());
        let alone = predict(&a, 10.0, &mut crate::analytic::NullPredictionSink, &|| {
            false
        })
        .unwrap();
        assert_eq!(stats_bits(&p[0]), stats_bits(&alone));
        // Nothing at all: nothing to return.
        let (s, p) = run_group(&mut [], &[], 10.0, &|| false).unwrap();
        assert!(s.is_empty() && p.is_empty());
        // Another trajectory, with its own prediction, beside the first: each on its own
        // truth, each as alone.
        let moving = config(&[("start.speed_mps", "10.0")]);
        let (mut r1, mut r2) = (Recorder::default(), Recorder::default());
        let (s, p) = {
            let mut runs = [
                Run {
                    cfg: &a,
                    sink: &mut r1,
                    prediction: None,
                },
                Run {
                    cfg: &moving,
                    sink: &mut r2,
                    prediction: Some(0),
                },
            ];
            run_group(&mut runs, &[&moving], 10.0, &|| false).unwrap()
        };
        let mut alone = Recorder::default();
        assert_eq!(s[0], run_until(&a, 10.0, &mut alone, &|| false).unwrap());
        assert_eq!(alone.samples, r1.samples);
        let (mut run_rec, mut pred_rec) = (Recorder::default(), Recorder::default());
        let (own, pred) =
            run_with_prediction(&moving, 10.0, &mut run_rec, &mut pred_rec, &|| false).unwrap();
        assert_eq!(s[1], own);
        assert_eq!(stats_bits(&p[0]), stats_bits(&pred));
        assert_eq!(
            (run_rec.samples, pred_rec.predictions),
            (r2.samples, r2.predictions)
        );
    }

    #[test]
    #[should_panic(expected = "run 0 takes prediction 1 of 1")]
    fn a_prediction_that_is_not_there_is_a_bug_of_the_caller() {
        let a = config(&[]);
        let mut n = NullSink;
        let mut runs = [Run {
            cfg: &a,
            sink: &mut n,
            prediction: Some(1),
        }];
        let _ = run_group(&mut runs, &[&a], 10.0, &|| false);
    }

    #[test]
    #[should_panic(expected = "whose truth is another")]
    fn a_prediction_on_another_truth_is_a_bug_of_the_caller() {
        let a = config(&[]);
        let moving = config(&[("start.speed_mps", "10.0")]);
        let mut n = NullSink;
        let mut runs = [Run {
            cfg: &a,
            sink: &mut n,
            prediction: Some(0),
        }];
        let _ = run_group(&mut runs, &[&moving], 10.0, &|| false);
    }

    #[test]
    fn a_stop_interrupts_the_group() {
        let a = config(&[]);
        let mut n = NullSink;
        let mut runs = [Run {
            cfg: &a,
            sink: &mut n,
            prediction: Some(0),
        }];
        let r = run_group(&mut runs, &[&a], 10.0, &|| true);
        assert_eq!(
            r.unwrap_err(),
            RunError::Interrupted(Interrupted { steps_done: 4095 })
        );
    }
}
