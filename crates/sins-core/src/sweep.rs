//! Sweeps: the Cartesian product of parameter lists over the shipped scenarios, with a
//! coincident-frame twin per run, and the rows of the summary table. Shared by the CLI and
//! the Python package so that both expand a sweep identically.

use crate::analytic::Prediction;
use crate::errors::Summary;
use crate::nav::FidelityMode;
use crate::scenario::{float_literal, Scenario, ScenarioError};
use crate::turntable::Structure;
use std::collections::BTreeMap;
use std::string::{String, ToString};
use std::sync::Mutex;
use std::vec::Vec;

/// Most IMU samples one run may have (≈ 10 minutes of compute at 1.5 M samples/s): a guard
/// against a typo such as `duration_s = 3600000` with `rate_hz = 1000`. The CLI and the
/// Python package both enforce it.
pub const MAX_STEPS_PER_RUN: u64 = 1_000_000_000;
/// Most logged instants one run may keep (an MCAP file or a Python series of that many
/// samples is already gigabytes).
pub const MAX_LOGGED_PER_RUN: u64 = 2_000_000;
/// Most runs one sweep may expand to.
pub const MAX_RUNS: usize = 100_000;

/// The number of IMU intervals of `s`, or the one-line message (naming the keys) of a run
/// beyond [`MAX_STEPS_PER_RUN`]. The CLI and the Python package both use it.
pub fn checked_steps(s: &Scenario) -> Result<u64, String> {
    let steps = s.to_sim_config().steps();
    if steps > MAX_STEPS_PER_RUN {
        return Err(format!(
            "duration_s × imu.rate_hz = {} × {} = {steps} IMU samples: more than the limit of {MAX_STEPS_PER_RUN} per run",
            s.duration_s, s.imu.rate_hz
        ));
    }
    Ok(steps)
}

/// The shipped scenarios, compiled in so that the tool works from any directory.
pub const SHIPPED: [(&str, &str); 3] = [
    ("static", include_str!("../../../scenarios/static.toml")),
    ("land", include_str!("../../../scenarios/land.toml")),
    ("air", include_str!("../../../scenarios/air.toml")),
];

/// The text of a shipped scenario by name (`static`, `land`, `air`).
pub fn shipped_scenario(name: &str) -> Option<&'static str> {
    SHIPPED.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Where the runs of a sweep start from.
#[derive(Clone, Debug, PartialEq)]
pub enum Base {
    /// Shipped scenarios by name, one motion each.
    Motions(Vec<String>),
    /// One scenario (e.g. read from a file), reported under `label` in the `motion` column.
    Scenario {
        /// Name for the `motion` column.
        label: String,
        /// The scenario.
        scenario: Box<Scenario>,
    },
}

/// A sweep: every combination of the lists, `runs` Monte Carlo seeds each.
///
/// Empty lists leave that parameter as the base scenario has it.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSpec {
    /// The base scenarios.
    pub base: Base,
    /// Constant bias of every gyro, °/h, set on top of the scenario's preset (the paper's,
    /// for the shipped scenarios).
    pub gyro_dph: Vec<f64>,
    /// g-s tilts (α, β, γ), °.
    pub tilt_gs_deg: Vec<[f64; 3]>,
    /// s-f tilts (a, b, c), °.
    pub tilt_sf_deg: Vec<[f64; 3]>,
    /// Table rates, °/s (0 means no rotation).
    pub rate_dps: Vec<f64>,
    /// Fidelity modes.
    pub modes: Vec<FidelityMode>,
    /// Sensor placements.
    pub structures: Vec<Structure>,
    /// Monte Carlo runs per combination (seeds `seed`, `seed + 1`, …).
    pub runs: u32,
    /// First seed.
    pub seed: u64,
    /// Duration override, s.
    pub duration_s: Option<f64>,
    /// IMU rate override, Hz.
    pub imu_rate_hz: Option<f64>,
    /// Further `key.path=value` overrides, applied to every run before the sweep's own.
    pub overrides: Vec<(String, String)>,
}

impl Default for SweepSpec {
    /// The paper's §3.2 set-up: static, land and air; 0.1°/h gyros; g-s tilts
    /// [1.2°, 1.3°, 1.5°]; 6°/s; modified structure; equivalent mode; one run, seed 0.
    fn default() -> Self {
        Self {
            base: Base::Motions(
                ["static", "land", "air"]
                    .iter()
                    .map(|s| s.to_string())
                    .collect(),
            ),
            gyro_dph: vec![0.1],
            tilt_gs_deg: vec![[1.2, 1.3, 1.5]],
            tilt_sf_deg: vec![],
            rate_dps: vec![],
            modes: vec![],
            structures: vec![],
            runs: 1,
            seed: 0,
            duration_s: None,
            imu_rate_hz: None,
            overrides: vec![],
        }
    }
}

/// One run of a sweep and its coincident-frame twin.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    /// Stable identifier derived from the resolved scenario: `<motion>-<16 hex digits>`.
    pub run_id: String,
    /// Motion label (shipped scenario name or the `--scenario` label).
    pub motion: String,
    /// The run.
    pub scenario: Scenario,
    /// The same run with every tilt zero: what the misalignment itself costs is run − twin.
    pub twin: Scenario,
}

/// FNV-1a, 64 bit: a stable hash (the std hasher may change between releases).
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The stable identifier of a resolved scenario.
pub fn run_id(motion: &str, scenario: &Scenario) -> String {
    format!("{motion}-{:016x}", fnv1a(scenario.to_toml().as_bytes()))
}

fn triple(v: [f64; 3]) -> String {
    format!(
        "[{}, {}, {}]",
        float_literal(v[0]),
        float_literal(v[1]),
        float_literal(v[2])
    )
}

/// Expands a sweep into its runs, in a fixed order (base, gyro, tilt, tilt-sf, rate, mode,
/// structure, seed). Every value is validated by the scenario reader, so a bad value is an
/// error naming the key it went to.
pub fn expand(spec: &SweepSpec) -> Result<Vec<RunSpec>, ScenarioError> {
    // A gyro grade is a bias magnitude; the scenario key would accept a negative bias.
    for &g in &spec.gyro_dph {
        if !(0.0..=3600.0).contains(&g) {
            return Err(ScenarioError::custom(
                "gyro",
                &format!("{g}"),
                "a number in [0, 3600] °/h (a gyro grade is a non-negative bias)",
            ));
        }
    }
    let bases: Vec<(String, Scenario)> = match &spec.base {
        Base::Motions(names) => names
            .iter()
            .map(|n| {
                let text = shipped_scenario(n).ok_or_else(|| {
                    ScenarioError::custom(
                        "motion",
                        n,
                        "one of the shipped scenarios: static, land, air",
                    )
                })?;
                Ok((n.clone(), Scenario::from_toml_str(text)?))
            })
            .collect::<Result<_, ScenarioError>>()?,
        Base::Scenario { label, scenario } => vec![(label.clone(), (**scenario).clone())],
    };
    fn or_keep<T: Clone>(v: &[T]) -> Vec<Option<T>> {
        if v.is_empty() {
            vec![None]
        } else {
            v.iter().cloned().map(Some).collect()
        }
    }
    let mut out = Vec::new();
    for (motion, base) in &bases {
        let mut b = base.with_overrides(&spec.overrides)?;
        if let Some(d) = spec.duration_s {
            b = b.with_override("duration_s", &float_literal(d))?;
        }
        if let Some(r) = spec.imu_rate_hz {
            b = b.with_override("imu.rate_hz", &float_literal(r))?;
        }
        for gyro in or_keep(&spec.gyro_dph) {
            for tilt in or_keep(&spec.tilt_gs_deg) {
                for tilt_sf in or_keep(&spec.tilt_sf_deg) {
                    for rate in or_keep(&spec.rate_dps) {
                        for mode in or_keep(&spec.modes) {
                            for structure in or_keep(&spec.structures) {
                                for k in 0..spec.runs.max(1) {
                                    let mut s = b.clone();
                                    let mut set =
                                        |key: &str, v: String| -> Result<(), ScenarioError> {
                                            s = s.with_override(key, &v)?;
                                            Ok(())
                                        };
                                    if let Some(g) = gyro {
                                        set("imu.gyro.bias_dph", triple([g, g, g]))?;
                                    }
                                    if let Some(t) = tilt {
                                        set("turntable.tilt_gs_deg", triple(t))?;
                                    }
                                    if let Some(t) = tilt_sf {
                                        set("turntable.tilt_sf_deg", triple(t))?;
                                    }
                                    if let Some(r) = rate {
                                        if r == 0.0 {
                                            set("turntable.schedule", "\"none\"".into())?;
                                        } else {
                                            set("turntable.schedule", "\"continuous\"".into())?;
                                            set("turntable.rate_dps", float_literal(r))?;
                                        }
                                    }
                                    if let Some(m) = mode {
                                        set("nav.mode", format!("\"{m}\""))?;
                                    }
                                    if let Some(st) = structure {
                                        set("turntable.structure", format!("\"{st}\""))?;
                                    }
                                    let seed =
                                        spec.seed.checked_add(u64::from(k)).ok_or_else(|| {
                                            ScenarioError::custom(
                                                "seed",
                                                &spec.seed.to_string(),
                                                "a seed that leaves room for --runs",
                                            )
                                        })?;
                                    set("seed", seed.to_string())?;
                                    let twin = s
                                        .with_override("turntable.tilt_gs_deg", "[0.0, 0.0, 0.0]")?
                                        .with_override(
                                            "turntable.tilt_sf_deg",
                                            "[0.0, 0.0, 0.0]",
                                        )?;
                                    out.push(RunSpec {
                                        run_id: run_id(motion, &s),
                                        motion: motion.clone(),
                                        scenario: s,
                                        twin,
                                    });
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    Ok(out)
}

/// One cell of a summary row.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// Text.
    Text(String),
    /// A number.
    Number(f64),
    /// An integer.
    Integer(u64),
}

impl Cell {
    /// As CSV text (numbers in Rust's shortest round-trip form).
    pub fn to_csv(&self) -> String {
        match self {
            Cell::Text(s) => {
                if s.contains([',', '"', '\n']) {
                    format!("\"{}\"", s.replace('"', "\"\""))
                } else {
                    s.clone()
                }
            }
            Cell::Number(x) => format!("{x:?}"),
            Cell::Integer(i) => i.to_string(),
        }
    }
}

/// The names of the parameter columns that open every summary row, in order (see
/// [`parameter_cells`]): the run's identity (`run_id`, `motion`), then what a sweep can vary.
pub const PARAMETER_COLUMNS: [&str; 15] = [
    "run_id",
    "motion",
    "structure",
    "mode",
    "gyro_dph",
    "tilt_alpha_deg",
    "tilt_beta_deg",
    "tilt_gamma_deg",
    "tilt_a_deg",
    "tilt_b_deg",
    "tilt_c_deg",
    "rotation_rate_dps",
    "imu_rate_hz",
    "duration_s",
    "seed",
];

/// The parameter columns of a run ([`PARAMETER_COLUMNS`]), in the order of the summary table.
pub fn parameter_cells(run_id: &str, motion: &str, s: &Scenario) -> Vec<(String, Cell)> {
    let t = &s.turntable;
    let rate = match t.schedule {
        crate::scenario::ScheduleKind::None => 0.0,
        _ => t.rate_dps,
    };
    let [a, b, c] = t.tilt_gs_deg;
    let [sa, sb, sc] = t.tilt_sf_deg;
    // A sweep sets all three gyros alike; a scenario that does not is reported by its x gyro
    // in `gyro_dph` (the full arrays are in the MCAP's scenario metadata).
    let values = [
        Cell::Text(run_id.to_string()),
        Cell::Text(motion.to_string()),
        Cell::Text(t.structure.to_string()),
        Cell::Text(s.nav.mode.to_string()),
        Cell::Number(s.imu.gyro.bias_dph[0]),
        Cell::Number(a),
        Cell::Number(b),
        Cell::Number(c),
        Cell::Number(sa),
        Cell::Number(sb),
        Cell::Number(sc),
        Cell::Number(rate),
        Cell::Number(s.imu.rate_hz),
        Cell::Number(s.duration_s),
        Cell::Integer(s.seed),
    ];
    PARAMETER_COLUMNS
        .iter()
        .zip(values)
        .map(|(k, v)| (k.to_string(), v))
        .collect()
}

/// The full summary row of a run: parameters, the run's statistics, then `delta_<stat>` =
/// run − twin for every statistic.
pub fn summary_row(run: &RunSpec, summary: &Summary, twin: &Summary) -> Vec<(String, Cell)> {
    summary_row_with(run, summary, twin, None)
}

/// [`summary_row`], followed by the `pred_` columns of `prediction` (the run's analytic
/// prediction, see [`prediction_cells`]) if there is one.
pub fn summary_row_with(
    run: &RunSpec,
    summary: &Summary,
    twin: &Summary,
    prediction: Option<&Prediction>,
) -> Vec<(String, Cell)> {
    let mut row = parameter_cells(&run.run_id, &run.motion, &run.scenario);
    let ours = summary.entries();
    let theirs = twin.entries();
    for (k, x) in &ours {
        row.push((k.clone(), Cell::Number(*x)));
    }
    for ((k, a), (_, b)) in ours.iter().zip(theirs.iter()) {
        row.push((format!("delta_{k}"), Cell::Number(a - b)));
    }
    if let Some(p) = prediction {
        row.extend(prediction_cells(p));
    }
    row
}

/// The summary row of a single run (`sinsrot run`, `sinsrot.run` in Python): parameters, then
/// the statistics; `label` fills the `motion` column and prefixes the run id.
pub fn run_row(label: &str, scenario: &Scenario, summary: &Summary) -> Vec<(String, Cell)> {
    run_row_with(label, scenario, summary, None)
}

/// [`run_row`], followed by the `pred_` columns of `prediction` if there is one
/// (`sinsrot run --analytic`, `sinsrot.run(..., analytic=True)`).
pub fn run_row_with(
    label: &str,
    scenario: &Scenario,
    summary: &Summary,
    prediction: Option<&Prediction>,
) -> Vec<(String, Cell)> {
    let mut row = parameter_cells(&run_id(label, scenario), label, scenario);
    row.extend(
        summary
            .entries()
            .into_iter()
            .map(|(k, v)| (k, Cell::Number(v))),
    );
    if let Some(p) = prediction {
        row.extend(prediction_cells(p));
    }
    row
}

/// The `pred_` columns of a prediction (see [`crate::analytic::Prediction::entries`]), to be
/// appended to a summary row.
pub fn prediction_cells(p: &Prediction) -> Vec<(String, Cell)> {
    p.entries()
        .into_iter()
        .map(|(k, v)| (k, Cell::Number(v)))
        .collect()
}

/// Whether a summary row has the `pred_` columns (was made with the analytic prediction).
pub fn has_prediction(row: &[(String, Cell)]) -> bool {
    row.iter().any(|(k, _)| k.starts_with("pred_"))
}

/// The key under which runs share one analytic prediction: the resolved scenario with the
/// seed set to 0. The prediction does not depend on the seed (the random errors enter it
/// only through their statistics), so the Monte Carlo runs of one combination have one key.
pub fn prediction_key(s: &Scenario) -> String {
    let mut s = s.clone();
    s.seed = 0;
    s.to_toml()
}

/// The predictions a sweep has made so far, by [`prediction_key`], shared by its worker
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

/// [`simulate_row`], followed by the `pred_` columns of the run's analytic prediction when
/// `analytic` is set: run, twin and prediction in lockstep over one truth.
pub fn simulate_row_with(
    run: &RunSpec,
    analytic: bool,
    stop: &dyn Fn() -> bool,
) -> Result<Vec<(String, Cell)>, crate::sim::Interrupted> {
    simulate_row_cached(run, analytic, None, stop)
}

/// [`simulate_row_with`], taking the prediction from `cache` if it holds the run's
/// [`prediction_key`], and putting a prediction it makes there. The row is the same with or
/// without a cache.
pub fn simulate_row_cached(
    run: &RunSpec,
    analytic: bool,
    cache: Option<&PredictionCache>,
    stop: &dyn Fn() -> bool,
) -> Result<Vec<(String, Cell)>, crate::sim::Interrupted> {
    use crate::analytic::{predict, run_group_with_predictions, NullPredictionSink, RunSink};
    use crate::sim::{run_until, NullSink};
    let same = run.twin == run.scenario;
    let mut cfgs = vec![run.scenario.to_sim_config()];
    if !same {
        cfgs.push(run.twin.to_sim_config());
    }
    let key = analytic.then(|| prediction_key(&run.scenario));
    let cached = match (&key, cache) {
        (Some(k), Some(c)) => c.get(k),
        _ => None,
    };
    let predicted = if analytic && cached.is_none() {
        vec![cfgs[0].clone()]
    } else {
        Vec::new()
    };
    let of = vec![None; cfgs.len()];
    let mut nulls = vec![NullSink; cfgs.len()];
    let mut sinks: Vec<&mut dyn RunSink> =
        nulls.iter_mut().map(|n| n as &mut dyn RunSink).collect();
    // A run and its twin differ only in the tilts, so they always share the trajectory.
    let (summaries, made) =
        match run_group_with_predictions(&cfgs, &predicted, &of, 1.0, &mut sinks, stop) {
            Some(r) => r?,
            None => {
                let mut s = Vec::with_capacity(cfgs.len());
                for c in &cfgs {
                    s.push(run_until(c, 1.0, &mut NullSink, stop)?);
                }
                let mut p = Vec::with_capacity(predicted.len());
                for c in &predicted {
                    p.push(predict(c, 1.0, &mut NullPredictionSink, stop)?);
                }
                (s, p)
            }
        };
    if let (Some(k), Some(c), Some(p)) = (key, cache, made.first()) {
        c.insert(k, *p);
    }
    let prediction = cached.or(made.first().copied());
    let twin = if same { summaries[0] } else { summaries[1] };
    Ok(summary_row_with(
        run,
        &summaries[0],
        &twin,
        prediction.as_ref(),
    ))
}

/// Simulates a sweep run and its twin in lockstep over one truth, without logging, and
/// returns its summary row. `stop` is polled as in [`crate::sim::run_until`].
pub fn simulate_row(
    run: &RunSpec,
    stop: &dyn Fn() -> bool,
) -> Result<Vec<(String, Cell)>, crate::sim::Interrupted> {
    simulate_row_cached(run, false, None, stop)
}

/// Groups runs whose scenarios are identical (e.g. twins shared by several tilts), so each
/// distinct scenario is simulated once: resolved TOML → indices into `scenarios`.
pub fn distinct(scenarios: &[&Scenario]) -> BTreeMap<String, Vec<usize>> {
    let mut m: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    for (i, s) in scenarios.iter().enumerate() {
        m.entry(s.to_toml()).or_default().push(i);
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_sweep_is_the_papers_three_motions() {
        let runs = expand(&SweepSpec::default()).unwrap();
        assert_eq!(runs.len(), 3);
        assert_eq!(
            runs.iter().map(|r| r.motion.as_str()).collect::<Vec<_>>(),
            ["static", "land", "air"]
        );
        for r in &runs {
            assert_eq!(r.scenario.turntable.tilt_gs_deg, [1.2, 1.3, 1.5]);
            assert_eq!(r.twin.turntable.tilt_gs_deg, [0.0, 0.0, 0.0]);
            assert_eq!(r.scenario.imu.gyro.bias_dph, [0.1, 0.1, 0.1]);
            assert!(r.run_id.starts_with(&r.motion));
        }
        // Stable and distinct identifiers.
        let again = expand(&SweepSpec::default()).unwrap();
        assert_eq!(runs[0].run_id, again[0].run_id);
        assert_ne!(runs[0].run_id, runs[1].run_id);
    }

    #[test]
    fn product_and_seeds() {
        let spec = SweepSpec {
            base: Base::Motions(vec!["static".into()]),
            gyro_dph: vec![0.1, 1.0],
            tilt_gs_deg: vec![[1.2, 1.3, 1.5], [0.0, 0.0, 0.0]],
            rate_dps: vec![0.0, 6.0],
            runs: 3,
            seed: 7,
            ..SweepSpec::default()
        };
        let runs = expand(&spec).unwrap();
        assert_eq!(runs.len(), 2 * 2 * 2 * 3);
        let seeds: Vec<u64> = runs.iter().take(3).map(|r| r.scenario.seed).collect();
        assert_eq!(seeds, [7, 8, 9]);
        let ids: std::collections::BTreeSet<_> = runs.iter().map(|r| r.run_id.clone()).collect();
        assert_eq!(ids.len(), runs.len());
        // Twins of runs that differ only in tilt coincide.
        let twins: Vec<&Scenario> = runs.iter().map(|r| &r.twin).collect();
        assert_eq!(distinct(&twins).len(), runs.len() / 2);
    }

    #[test]
    fn simulated_row_has_parameters_statistics_and_deltas() {
        let spec = SweepSpec {
            base: Base::Motions(vec!["static".into()]),
            duration_s: Some(30.0),
            ..SweepSpec::default()
        };
        let runs = expand(&spec).unwrap();
        let row = simulate_row(&runs[0], &|| false).unwrap();
        let keys: Vec<&str> = row.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys[0], "run_id");
        assert!(keys.contains(&"max_horiz_err_m") && keys.contains(&"delta_max_horiz_err_m"));
        // 15 parameter columns, 48 statistics, 48 deltas.
        assert_eq!(row.len(), 15 + 48 + 48);
        // A run whose twin is itself has zero deltas.
        let mut same = runs[0].clone();
        same.scenario = same.twin.clone();
        let row = simulate_row(&same, &|| false).unwrap();
        assert!(row
            .iter()
            .filter(|(k, _)| k.starts_with("delta_"))
            .all(|(_, c)| *c == Cell::Number(0.0)));
    }

    /// A row as (column, CSV text): the text is Rust's shortest round-trip form, so equal
    /// texts are equal bits (NaN included).
    fn texts(row: &[(String, Cell)]) -> Vec<(String, String)> {
        row.iter().map(|(k, c)| (k.clone(), c.to_csv())).collect()
    }

    fn mc_runs() -> Vec<RunSpec> {
        let spec = SweepSpec {
            base: Base::Motions(vec!["static".into()]),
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
        use crate::analytic::{predict, NullPredictionSink};
        use crate::sim::{run_until, NullSink};
        let runs = mc_runs();
        let r = &runs[0];
        let row = simulate_row_with(r, true, &|| false).unwrap();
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
        let mut want = summary_row(r, &own, &twin);
        want.extend(prediction_cells(&p));
        assert_eq!(texts(&row), texts(&want));
        assert_eq!(
            texts(&row),
            texts(&summary_row_with(r, &own, &twin, Some(&p)))
        );
        // 15 parameters, 48 statistics, 48 deltas, then 48 + 12 + 12 predicted.
        assert_eq!(row.len(), 15 + 48 + 48 + 72);
        assert!(has_prediction(&row));
        let keys: Vec<&str> = row.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys[111], "pred_max_roll_err_deg");
        assert_eq!(keys[182], "pred_sigma_max_vel_up_err_mps");
        // Without the flag: the plain row, no pred_ columns.
        let plain = simulate_row_with(r, false, &|| false).unwrap();
        assert_eq!(texts(&plain), texts(&simulate_row(r, &|| false).unwrap()));
        assert_eq!(texts(&plain), texts(&row[..111]));
        assert!(!has_prediction(&plain));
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
        for r in &runs {
            let cached = simulate_row_cached(r, true, Some(&cache), &|| false).unwrap();
            let alone = simulate_row_with(r, true, &|| false).unwrap();
            assert_eq!(texts(&cached), texts(&alone), "{}", r.run_id);
        }
        assert_eq!(cache.len(), 2, "one prediction per combination");
        // A row without the flag neither reads nor fills the cache.
        let empty = PredictionCache::new();
        let row = simulate_row_cached(&runs[0], false, Some(&empty), &|| false).unwrap();
        assert!(empty.is_empty() && !has_prediction(&row));
    }

    /// What the cache and the CLI's shared predictions rely on: the prediction depends on
    /// neither the seed nor the log rate.
    #[test]
    fn the_prediction_depends_on_neither_seed_nor_log_rate() {
        use crate::analytic::{predict, NullPredictionSink};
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

    #[test]
    fn bad_values_name_their_key() {
        let spec = SweepSpec {
            gyro_dph: vec![f64::NAN],
            ..SweepSpec::default()
        };
        let e = expand(&spec).unwrap_err().to_string();
        assert!(e.contains("gyro") && e.contains("NaN"), "{e}");
        let spec = SweepSpec {
            gyro_dph: vec![-1.0],
            ..SweepSpec::default()
        };
        let e = expand(&spec).unwrap_err().to_string();
        assert!(
            e.contains("`gyro`") && e.contains("-1") && e.contains("[0, 3600]"),
            "{e}"
        );
        let spec = SweepSpec {
            base: Base::Motions(vec!["sea".into()]),
            ..SweepSpec::default()
        };
        let e = expand(&spec).unwrap_err().to_string();
        assert!(e.contains("sea") && e.contains("static"), "{e}");
    }
}
