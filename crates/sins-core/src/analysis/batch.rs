//! Sweep runs to summary rows: each run with its coincident-frame twin and, with the
//! analytic prediction, its prediction, driven over one truth (`crate::lockstep`), the
//! predictions shared between Monte Carlo runs through a [`PredictionCache`]. The CLI's
//! sweeps and the Python package's go through here, so their rows are the same.

use crate::analysis::row::Row;
use crate::analysis::sweep::RunSpec;
use crate::analytic::{Prediction, RunSink};
use crate::lockstep::{run_group, Run};
use crate::scenario::Scenario;
use crate::sim::{NullSink, RunError, SimConfig};
use std::collections::BTreeMap;
use std::string::String;
use std::sync::Mutex;
use std::vec::Vec;

/// How runs are simulated into rows.
#[derive(Clone, Copy, Debug, Default)]
pub struct Options<'a> {
    /// Predict every run with the analytic model: the row gains the `pred_` columns.
    pub analytic: bool,
    /// Predictions made before (by other calls or threads), used where no log needs the
    /// predicted samples, and filled with those made here. The rows are the same with or
    /// without it.
    pub cache: Option<&'a PredictionCache>,
}

/// A sweep run to simulate, and where its samples go.
pub struct Job<'a> {
    /// The run (its twin is simulated beside it).
    pub run: &'a RunSpec,
    /// The run's samples and, with [`Options::analytic`], its predicted samples at the same
    /// instants; `None`: the run is not logged.
    pub sink: Option<&'a mut dyn RunSink>,
}

/// Simulates a sweep run and its twin in lockstep over one truth, without logging, and
/// returns its row (see [`Row::sweep`]); with [`Options::analytic`] the prediction goes over
/// the same truth, unless the cache has it. `stop` is polled as by
/// [`crate::lockstep::run_until`].
pub fn simulate(
    run: &RunSpec,
    options: &Options<'_>,
    stop: &dyn Fn() -> bool,
) -> Result<Row, RunError> {
    let mut rows = simulate_all(&mut [Job { run, sink: None }], options, 1.0, stop)?;
    Ok(rows.pop().unwrap_or_default())
}

/// Where a run's prediction comes from.
enum Source {
    /// No prediction.
    None,
    /// Made here: the `j`-th predicted configuration.
    Here(usize),
    /// Made before, by the cache (the run is not logged, so only the numbers matter).
    Cached(Box<Prediction>),
}

/// Simulates several sweep runs and returns their rows, in order: the runs, their twins
/// (each distinct twin once: the twins of runs that differ only in their tilts coincide)
/// and, with [`Options::analytic`], one prediction per `prediction_key` (Monte Carlo runs
/// of one combination share it), taken from the cache for runs that are not logged. Runs
/// that share a truth go in lockstep over it; a logged run's samples, and its prediction's,
/// go to its sink at about `log_rate_hz`. The rows do not depend on the log rate, on the
/// cache, nor on which runs are simulated together. A failed self-alignment (of a run or
/// of its twin) is the error, naming the index of the first job it belongs to.
pub fn simulate_all(
    jobs: &mut [Job<'_>],
    options: &Options<'_>,
    log_rate_hz: f64,
    stop: &dyn Fn() -> bool,
) -> Result<Vec<Row>, RunError> {
    // The scenarios to run: each run's own, then its twin unless another member is it.
    let mut members: Vec<&Scenario> = Vec::new();
    // For each job: the index of its own member and of its twin's.
    let mut slots: Vec<(usize, usize)> = Vec::with_capacity(jobs.len());
    let mut keys: Vec<String> = Vec::new();
    let mut predicted: Vec<&Scenario> = Vec::new();
    let mut sources: Vec<Source> = Vec::with_capacity(jobs.len());
    for job in jobs.iter() {
        let r = job.run;
        let source = if options.analytic {
            let key = prediction_key(&r.scenario);
            let cached = match (job.sink.is_none(), options.cache) {
                (true, Some(c)) => c.get(&key),
                _ => None,
            };
            match (keys.iter().position(|k| *k == key), cached) {
                (Some(j), _) => Source::Here(j),
                (None, Some(p)) => Source::Cached(Box::new(p)),
                (None, None) => {
                    keys.push(key);
                    predicted.push(&r.scenario);
                    Source::Here(predicted.len() - 1)
                }
            }
        } else {
            Source::None
        };
        sources.push(source);
        let own = members.len();
        members.push(&r.scenario);
        let twin = if r.twin == r.scenario {
            own
        } else if let Some(k) = members.iter().position(|m| **m == r.twin) {
            k
        } else {
            members.push(&r.twin);
            members.len() - 1
        };
        slots.push((own, twin));
    }
    let cfgs: Vec<SimConfig> = members.iter().map(|s| s.to_sim_config()).collect();
    let pcfgs: Vec<SimConfig> = predicted.iter().map(|s| s.to_sim_config()).collect();
    let pcfg_refs: Vec<&SimConfig> = pcfgs.iter().collect();
    let (summaries, predictions) = {
        let mut nulls = vec![NullSink; cfgs.len()];
        let mut sinks: Vec<&mut dyn RunSink> =
            nulls.iter_mut().map(|n| n as &mut dyn RunSink).collect();
        // A logged run's own member (members of other jobs are never a job's own) takes its
        // sink, and the samples of its prediction if made here.
        let mut takes: Vec<Option<usize>> = vec![None; cfgs.len()];
        for ((job, &(own, _)), source) in jobs.iter_mut().zip(&slots).zip(&sources) {
            if let Some(s) = job.sink.as_deref_mut() {
                sinks[own] = s;
                if let Source::Here(j) = source {
                    takes[own] = Some(*j);
                }
            }
        }
        let mut runs: Vec<Run<'_>> = cfgs
            .iter()
            .zip(sinks)
            .zip(takes)
            .map(|((cfg, sink), prediction)| Run {
                cfg,
                sink,
                prediction,
            })
            .collect();
        run_group(&mut runs, &pcfg_refs, log_rate_hz, stop).map_err(|e| match e {
            // From the member's index to its job's.
            RunError::Align { run, error } => RunError::Align {
                run: slots
                    .iter()
                    .position(|&(own, twin)| own == run || twin == run)
                    .unwrap_or(run),
                error,
            },
            e => e,
        })?
    };
    if let Some(cache) = options.cache {
        for (k, p) in keys.into_iter().zip(&predictions) {
            cache.insert(k, *p);
        }
    }
    Ok(jobs
        .iter()
        .zip(&slots)
        .zip(&sources)
        .map(|((job, &(own, twin)), source)| {
            let prediction = match source {
                Source::None => None,
                Source::Here(j) => predictions.get(*j),
                Source::Cached(p) => Some(p.as_ref()),
            };
            Row::sweep(job.run, &summaries[own], &summaries[twin], prediction)
        })
        .collect())
}

/// The key under which runs share one analytic prediction: the resolved scenario with the
/// seed set to 0. The prediction does not depend on the seed (the random errors enter it
/// only through their statistics), so the Monte Carlo runs of one combination have one key.
pub(crate) fn prediction_key(s: &Scenario) -> String {
    let mut s = s.clone();
    s.seed = 0;
    s.to_toml()
}

/// The predictions a sweep has made so far, by `prediction_key`, shared by its worker
/// threads so that Monte Carlo runs of one combination compute their prediction once.
/// A value is the same whoever computed it, so the results do not depend on which thread
/// got there first (at worst two threads compute the same prediction at the same time).
#[derive(Debug, Default)]
pub struct PredictionCache {
    done: Mutex<BTreeMap<String, Prediction>>,
}

impl PredictionCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// The prediction under `key`, if one was made.
    pub fn get(&self, key: &str) -> Option<Prediction> {
        self.lock().get(key).copied()
    }

    /// Keeps `p` under `key`.
    pub fn insert(&self, key: String, p: Prediction) {
        self.lock().insert(key, p);
    }

    /// Number of predictions kept.
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    /// Whether no prediction is kept.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, BTreeMap<String, Prediction>> {
        // A poisoned lock only means another thread panicked; the map itself is whole.
        self.done.lock().unwrap_or_else(|e| e.into_inner())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::row::{prediction_cells, Cell};
    use crate::analysis::sweep::{expand, Base, SweepSpec};
    use crate::analytic::{NullPredictionSink, PredictionSample, PredictionSink};
    use crate::lockstep::{predict, run_until, run_with_prediction};
    use crate::scenario::Shipped;
    use crate::sim::{Sample, SampleSink};

    const ANALYTIC: Options<'static> = Options {
        analytic: true,
        cache: None,
    };

    #[test]
    fn simulated_row_has_parameters_statistics_and_deltas() {
        let spec = SweepSpec {
            base: Base::Motions(vec![Shipped::Static]),
            duration_s: Some(30.0),
            ..SweepSpec::default()
        };
        let runs = expand(&spec).unwrap();
        let row = simulate(&runs[0], &Options::default(), &|| false).unwrap();
        let keys: Vec<&str> = row.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys[0], "run_id");
        assert!(keys.contains(&"max_horiz_err_m") && keys.contains(&"delta_max_horiz_err_m"));
        // 16 parameter columns, 48 statistics, 48 deltas.
        assert_eq!(row.len(), 16 + 48 + 48);
        // A run whose twin is itself has zero deltas.
        let mut same = runs[0].clone();
        same.scenario = same.twin.clone();
        let row = simulate(&same, &Options::default(), &|| false).unwrap();
        assert!(row
            .iter()
            .filter(|(k, _)| k.starts_with("delta_"))
            .all(|(_, c)| *c == Cell::Number(0.0)));
    }

    /// The varied keys' columns follow the parameter columns, each holding the value in
    /// force: a number as a number, a word as the word, an array as its TOML literal;
    /// `duration_s` is a parameter column already.
    #[test]
    fn varied_keys_are_columns_after_the_parameters() {
        use crate::analysis::row::{varied_columns, PARAMETER_COLUMNS};
        use crate::analysis::sweep::Axis;
        let axis = |key: &str, v: &str| Axis {
            key: key.into(),
            values: vec![v.into()],
        };
        let spec = SweepSpec {
            base: Base::Motions(vec![Shipped::Static]),
            vary: vec![
                axis("turntable.rate_dps", "3"),
                axis("imu.accel.bias_ug", "[10, 10, 10]"),
                axis("nav.mode", "physical"),
                // Written to the resolved TOML only where it is not the default.
                axis("nav.init", "aligned"),
                axis("duration_s", "20"),
            ],
            ..SweepSpec::default()
        };
        let runs = expand(&spec).unwrap();
        let row = simulate(&runs[0], &Options::default(), &|| false).unwrap();
        assert_eq!(row.len(), 16 + 4 + 48 + 48);
        let keys: Vec<&str> = row.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys[..16], PARAMETER_COLUMNS[..]);
        assert_eq!(
            varied_columns(&row),
            [
                "turntable.rate_dps",
                "imu.accel.bias_ug",
                "nav.mode",
                "nav.init"
            ]
        );
        assert_eq!(row.get("nav.init"), Some(&Cell::Text("aligned".into())));
        assert_eq!(row.get("turntable.rate_dps"), Some(&Cell::Number(3.0)));
        assert_eq!(
            row.get("imu.accel.bias_ug"),
            Some(&Cell::Text("[10.0, 10.0, 10.0]".into()))
        );
        assert_eq!(row.get("nav.mode"), Some(&Cell::Text("physical".into())));
        assert_eq!(row.get("duration_s"), Some(&Cell::Number(20.0)));
        assert_eq!(keys[20], "max_roll_err_deg");
        // A row without varied keys has none.
        let plain = simulate(&mc_runs()[0], &Options::default(), &|| false).unwrap();
        assert!(varied_columns(&plain).is_empty());
    }

    /// A row as (column, CSV text): the text is Rust's shortest round-trip form, so equal
    /// texts are equal bits (NaN included).
    fn texts(row: &[(String, Cell)]) -> Vec<(String, String)> {
        row.iter().map(|(k, c)| (k.clone(), c.to_csv())).collect()
    }

    fn mc_runs() -> Vec<RunSpec> {
        let spec = SweepSpec {
            base: Base::Motions(vec![Shipped::Static]),
            gyro_dph: vec![0.1, 1.0],
            runs: 2,
            seed: 3,
            duration_s: Some(30.0),
            ..SweepSpec::default()
        };
        expand(&spec).unwrap()
    }

    #[test]
    fn an_analytic_row_is_the_row_then_the_separate_prediction() {
        let runs = mc_runs();
        let r = &runs[0];
        let row = simulate(r, &ANALYTIC, &|| false).unwrap();
        let own = run_until(&r.scenario.to_sim_config(), 1.0, &mut NullSink, &|| false).unwrap();
        let twin = run_until(&r.twin.to_sim_config(), 1.0, &mut NullSink, &|| false).unwrap();
        // The prediction on its own truth and at another log rate.
        let p = predict(
            &r.scenario.to_sim_config(),
            10.0,
            &mut NullPredictionSink,
            &|| false,
        )
        .unwrap();
        let mut want = Row::sweep(r, &own, &twin, None).into_cells();
        want.extend(prediction_cells(&p));
        assert_eq!(texts(&row), texts(&want));
        assert_eq!(texts(&row), texts(&Row::sweep(r, &own, &twin, Some(&p))));
        // 16 parameters, 48 statistics, 48 deltas, then 48 + 12 + 12 predicted.
        assert_eq!(row.len(), 16 + 48 + 48 + 72);
        assert!(row.has_prediction());
        let keys: Vec<&str> = row.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys[112], "pred_max_roll_err_deg");
        assert_eq!(keys[183], "pred_sigma_max_vel_up_err_mps");
        // Without the flag: the plain row, no pred_ columns.
        let plain = simulate(r, &Options::default(), &|| false).unwrap();
        assert_eq!(texts(&plain), texts(&row[..112]));
        assert!(!plain.has_prediction());
    }

    #[test]
    fn monte_carlo_runs_share_one_cached_prediction() {
        let runs = mc_runs();
        // Expansion order: gyro 0.1 seeds 3, 4; gyro 1 seeds 3, 4.
        let keys: Vec<String> = runs.iter().map(|r| prediction_key(&r.scenario)).collect();
        assert_eq!(keys[0], keys[1]);
        assert_eq!(keys[2], keys[3]);
        assert_ne!(keys[0], keys[2]);
        assert_ne!(runs[0].scenario.to_toml(), runs[1].scenario.to_toml());
        let cache = PredictionCache::new();
        let cached = Options {
            analytic: true,
            cache: Some(&cache),
        };
        for r in &runs {
            let with_cache = simulate(r, &cached, &|| false).unwrap();
            let alone = simulate(r, &ANALYTIC, &|| false).unwrap();
            assert_eq!(texts(&with_cache), texts(&alone), "{}", r.run_id);
        }
        assert_eq!(cache.len(), 2, "one prediction per combination");
        // A row without the flag neither reads nor fills the cache.
        let empty = PredictionCache::new();
        let plain = Options {
            analytic: false,
            cache: Some(&empty),
        };
        let row = simulate(&runs[0], &plain, &|| false).unwrap();
        assert!(empty.is_empty() && !row.has_prediction());
    }

    /// What the cache and the shared predictions rely on: the prediction depends on neither
    /// the seed nor the log rate.
    #[test]
    fn the_prediction_depends_on_neither_seed_nor_log_rate() {
        let runs = mc_runs();
        let bits = |r: &RunSpec, rate: f64| -> Vec<u64> {
            predict(
                &r.scenario.to_sim_config(),
                rate,
                &mut NullPredictionSink,
                &|| false,
            )
            .unwrap()
            .entries()
            .iter()
            .map(|(_, x)| x.to_bits())
            .collect()
        };
        assert_eq!(bits(&runs[0], 1.0), bits(&runs[1], 10.0));
        assert_eq!(bits(&runs[0], 1.0), bits(&runs[0], 50.0));
    }

    /// The instants a sink was given: (run sample times, predicted sample times).
    #[derive(Default)]
    struct Times(Vec<u64>, Vec<u64>);

    impl SampleSink for Times {
        fn sample(&mut self, s: &Sample) {
            self.0.push(s.truth.t.to_bits());
        }
    }

    impl PredictionSink for Times {
        fn prediction(&mut self, p: &PredictionSample) {
            self.1.push(p.t.to_bits());
        }
    }

    /// Runs simulated together, some logged, give the rows they give one by one; a logged
    /// run receives its own samples and its prediction's, even when the cache already holds
    /// that prediction; the twins that coincide are simulated once.
    #[test]
    fn runs_together_and_logged_give_the_rows_of_runs_alone() {
        let runs = mc_runs();
        let cache = PredictionCache::new();
        let cached = Options {
            analytic: true,
            cache: Some(&cache),
        };
        // Fill the cache with the first combination's prediction.
        simulate(&runs[0], &cached, &|| false).unwrap();
        assert_eq!(cache.len(), 1);
        let (mut log0, mut log3) = (Times::default(), Times::default());
        let rows = {
            let mut jobs = vec![
                Job {
                    run: &runs[0],
                    sink: Some(&mut log0),
                },
                Job {
                    run: &runs[1],
                    sink: None,
                },
                Job {
                    run: &runs[2],
                    sink: None,
                },
                Job {
                    run: &runs[3],
                    sink: Some(&mut log3),
                },
            ];
            simulate_all(&mut jobs, &cached, 5.0, &|| false).unwrap()
        };
        for (r, row) in runs.iter().zip(&rows) {
            let alone = simulate(r, &ANALYTIC, &|| false).unwrap();
            assert_eq!(texts(row), texts(&alone), "{}", r.run_id);
        }
        assert_eq!(cache.len(), 2);
        for (r, log) in [(&runs[0], &log0), (&runs[3], &log3)] {
            let mut want = Times::default();
            let mut p = Times::default();
            run_with_prediction(&r.scenario.to_sim_config(), 5.0, &mut want, &mut p, &|| {
                false
            })
            .unwrap();
            assert_eq!(log.0, want.0, "{}: samples", r.run_id);
            assert_eq!(log.1, p.1, "{}: predicted samples", r.run_id);
        }
    }

    #[test]
    fn a_single_run_row_has_no_deltas() {
        let s = Shipped::Static
            .scenario()
            .unwrap()
            .with_override("duration_s", "30.0")
            .unwrap();
        let cfg = s.to_sim_config();
        let (summary, p) =
            run_with_prediction(&cfg, 1.0, &mut NullSink, &mut NullPredictionSink, &|| false)
                .unwrap();
        let row = Row::single("mine", &s, &summary, None);
        assert_eq!(row.len(), 16 + 48);
        assert!(matches!(row.get("run_id"), Some(Cell::Text(id)) if id.starts_with("mine-")));
        assert_eq!(row.get("motion"), Some(&Cell::Text("mine".into())));
        assert!(!row.iter().any(|(k, _)| k.starts_with("delta_")));
        let with = Row::single("mine", &s, &summary, Some(&p));
        assert_eq!(texts(&with[..64]), texts(&row));
        assert_eq!(with.len(), 16 + 48 + 72);
        assert!(with.has_prediction() && !row.has_prediction());
    }
}
