//! Sweeps: the Cartesian product of parameter lists over the shipped scenarios (or one
//! scenario), with a coincident-frame twin per run; their size, their expansion into runs
//! and the runs' stable identifiers. Shared by the CLI and the Python package so that both
//! expand a sweep identically; [`crate::analysis::batch`] simulates the runs.

use crate::limits::MAX_RUNS;
use crate::nav::FidelityMode;
use crate::scenario::{
    canonical_key, float_literal, scheme_overrides, Scenario, ScenarioError, Shipped,
};
use crate::table::scheme::SchemePreset;
use crate::table::turntable::Structure;
use std::collections::BTreeMap;
use std::fmt;
use std::string::{String, ToString};
use std::vec::Vec;

/// Where the runs of a sweep start from.
#[derive(Clone, Debug, PartialEq)]
pub enum Base {
    /// Shipped scenarios, one motion each (their names fill the `motion` column).
    Motions(Vec<Shipped>),
    /// One scenario (e.g. read from a file), reported under `label` in the `motion` column.
    Scenario {
        /// Name for the `motion` column.
        label: String,
        /// The scenario.
        scenario: Box<Scenario>,
    },
}

/// A generic sweep axis: one scenario key and the values it takes, each a TOML literal as
/// an override takes it (`6.0`, `[10, 10, 10]`, `"physical"`; text that is not a literal is
/// a bare string).
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The key path in override syntax (`turntable.rate_dps`, `imu.accel.bias_ug[2]`).
    pub key: String,
    /// The values, in order.
    pub values: Vec<String>,
}

impl Axis {
    /// An axis from `KEY=V1;V2;…`: the values split at each `;` that is outside a quoted
    /// string and outside brackets or braces (see `split_values`).
    pub fn parse(text: &str) -> Result<Axis, String> {
        match text.split_once('=') {
            Some((k, v)) if !k.trim().is_empty() => Ok(Axis {
                key: k.trim().to_string(),
                values: split_values(v),
            }),
            _ => Err("expected KEY=V1;V2;…, e.g. turntable.rate_dps=3;6;9".into()),
        }
    }
}

/// Splits `V1;V2;…` at each `;` that is outside a TOML string (`"…"`, `'…'`) and outside
/// `[…]` and `{…}`, so that `["a;b"];[1, 2]` is two values; each is trimmed. An empty text
/// gives no values; an empty item (`3;;6`, a trailing `;`) stays, as an empty string, for
/// the sweep to refuse by name.
pub(crate) fn split_values(text: &str) -> Vec<String> {
    if text.trim().is_empty() {
        return Vec::new();
    }
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut depth = 0usize;
    // The quote that opened the string we are in, and whether the last char was a `\`
    // inside a basic string.
    let mut quote: Option<char> = None;
    let mut escaped = false;
    for c in text.chars() {
        match quote {
            Some(q) => {
                if escaped {
                    escaped = false;
                } else if q == '"' && c == '\\' {
                    escaped = true;
                } else if c == q {
                    quote = None;
                }
            }
            None => match c {
                '"' | '\'' => quote = Some(c),
                '[' | '{' => depth += 1,
                ']' | '}' => depth = depth.saturating_sub(1),
                ';' if depth == 0 => {
                    out.push(cur.trim().to_string());
                    cur.clear();
                    continue;
                }
                _ => {}
            },
        }
        cur.push(c);
    }
    out.push(cur.trim().to_string());
    out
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
    /// Named schemes commanding the table instead of its schedule (`--scheme`; a summary
    /// column `scheme`).
    pub schemes: Vec<SchemePreset>,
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
    /// Generic axes, any scenario key each, after the structures and before the seeds in
    /// the expansion (the first axis outermost). A varied key may not be one that another
    /// part of the sweep sets (an override, a dedicated list that is given, the seed).
    pub vary: Vec<Axis>,
}

impl Default for SweepSpec {
    /// The paper's §3.2 set-up: static, land and air; 0.1°/h gyros; g-s tilts
    /// [1.2°, 1.3°, 1.5°]; 6°/s; modified structure; equivalent mode; one run, seed 0.
    fn default() -> Self {
        Self {
            base: Base::Motions(Shipped::ALL.to_vec()),
            gyro_dph: vec![0.1],
            tilt_gs_deg: vec![[1.2, 1.3, 1.5]],
            tilt_sf_deg: vec![],
            rate_dps: vec![],
            modes: vec![],
            structures: vec![],
            schemes: vec![],
            runs: 1,
            seed: 0,
            duration_s: None,
            imu_rate_hz: None,
            overrides: vec![],
            vary: vec![],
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
    /// The sweep's varied keys in canonical form (`canonical_key`), in axis order: the
    /// row shows each one's value in force after the parameter columns.
    pub varied: Vec<String>,
}

fn triple(v: [f64; 3]) -> String {
    format!(
        "[{}, {}, {}]",
        float_literal(v[0]),
        float_literal(v[1]),
        float_literal(v[2])
    )
}

/// Why a sweep cannot be expanded.
#[derive(Clone, Debug, PartialEq)]
pub enum SweepError {
    /// A value that the scenario reader (or the sweep's own check of a list) refuses; the
    /// error names the key it went to.
    Scenario(ScenarioError),
    /// The sweep would have more runs than [`MAX_RUNS`].
    TooManyRuns {
        /// The number of runs it would have ([`count`], saturated at `usize::MAX`).
        count: usize,
    },
}

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SweepError::Scenario(e) => e.fmt(f),
            SweepError::TooManyRuns { count } => write!(
                f,
                "the sweep expands to {count} runs: more than the limit of {MAX_RUNS}; shorten \
                 the lists or the runs per combination"
            ),
        }
    }
}

impl std::error::Error for SweepError {}

impl From<ScenarioError> for SweepError {
    fn from(e: ScenarioError) -> Self {
        SweepError::Scenario(e)
    }
}

/// The number of runs `spec` expands to (the product of the lists' lengths, the varied
/// axes' included, an empty list counting once, times the bases and the Monte Carlo runs),
/// saturated at `usize::MAX`. (An empty varied axis is refused by [`expand`].)
pub fn count(spec: &SweepSpec) -> usize {
    let bases = match &spec.base {
        Base::Motions(m) => m.len(),
        Base::Scenario { .. } => 1,
    };
    [
        bases,
        spec.gyro_dph.len().max(1),
        spec.tilt_gs_deg.len().max(1),
        spec.tilt_sf_deg.len().max(1),
        spec.rate_dps.len().max(1),
        spec.modes.len().max(1),
        spec.structures.len().max(1),
        spec.schemes.len().max(1),
    ]
    .into_iter()
    .chain(spec.vary.iter().map(|a| a.values.len().max(1)))
    .chain([usize::try_from(spec.runs.max(1)).unwrap_or(usize::MAX)])
    .fold(1usize, |a, b| a.saturating_mul(b))
}

/// Whether key paths `a` and `b` (canonical) are the same key or one holds the other
/// (`imu.gyro` holds `imu.gyro.bias_dph`, which holds `imu.gyro.bias_dph[0]`).
fn overlaps(a: &str, b: &str) -> bool {
    let (short, long) = if a.len() <= b.len() { (a, b) } else { (b, a) };
    long == short
        || long
            .strip_prefix(short)
            .is_some_and(|rest| rest.starts_with('.') || rest.starts_with('['))
}

/// The keys that the sweep's other parts set, with who sets them: a varied key may not be
/// one of them (a run would have two values for it, or the product would repeat runs).
fn keys_set_elsewhere(spec: &SweepSpec) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = Vec::new();
    let mut put = |given: bool, keys: &[&str], by: &str| {
        if given {
            for k in keys {
                out.push((k.to_string(), by.to_string()));
            }
        }
    };
    put(
        !spec.gyro_dph.is_empty(),
        &["imu.gyro.bias_dph"],
        "the gyro grades (--gyro, gyro=)",
    );
    put(
        !spec.tilt_gs_deg.is_empty(),
        &["turntable.tilt_gs_deg"],
        "the g-s tilts (--tilt, tilt=)",
    );
    put(
        !spec.tilt_sf_deg.is_empty(),
        &["turntable.tilt_sf_deg"],
        "the s-f tilts (--tilt-sf, tilt_sf=)",
    );
    put(
        !spec.rate_dps.is_empty(),
        &["turntable.rate_dps", "turntable.schedule"],
        "the table rates (--rate, rate_dps=)",
    );
    put(
        !spec.modes.is_empty(),
        &["nav.mode"],
        "the fidelity modes (--mode, mode=)",
    );
    put(
        !spec.structures.is_empty(),
        &["turntable.structure"],
        "the structures (--structure, structure=)",
    );
    put(
        !spec.schemes.is_empty(),
        &["turntable.scheme", "turntable.schedule", "turntable.steps"],
        "the schemes (--scheme, scheme=)",
    );
    put(
        true,
        &["seed"],
        "the Monte Carlo seeds (--seed and --runs, seed= and runs=)",
    );
    put(
        spec.duration_s.is_some(),
        &["duration_s"],
        "the duration (--duration, duration_s=)",
    );
    put(
        spec.imu_rate_hz.is_some(),
        &["imu.rate_hz"],
        "the IMU rate (--imu-rate, imu_rate_hz=)",
    );
    for (k, _) in &spec.overrides {
        // A malformed override path is refused, naming it, where it is applied.
        if let Ok(k) = canonical_key(k) {
            out.push((k, "an override (--set, overrides=)".to_string()));
        }
    }
    out
}

/// The varied axes with their keys in canonical form, after the checks that need no run:
/// a well-formed key path, at least one value, no empty value, no key varied twice or set by
/// another part of the sweep. (Whether the scenario has the key, and whether each value is
/// allowed, the scenario reader says when the values are applied.)
fn checked_axes(spec: &SweepSpec) -> Result<Vec<Axis>, SweepError> {
    let elsewhere = keys_set_elsewhere(spec);
    let mut axes: Vec<Axis> = Vec::with_capacity(spec.vary.len());
    for a in &spec.vary {
        let key = canonical_key(&a.key)?;
        let given = a.values.join(";");
        if a.values.is_empty() {
            return Err(ScenarioError::custom(
                &key,
                "(none)",
                "one or more values to vary the key over: V1;V2;… (TOML literals)",
            )
            .into());
        }
        if let Some(i) = a.values.iter().position(|v| v.trim().is_empty()) {
            return Err(ScenarioError::custom(
                &key,
                &given,
                &format!(
                    "a TOML literal for every value, but value {} is empty (two `;` in a row \
                     or a trailing `;`)",
                    i + 1
                ),
            )
            .into());
        }
        if let Some(other) = axes.iter().find(|b| overlaps(&b.key, &key)) {
            return Err(ScenarioError::custom(
                &key,
                &given,
                &format!(
                    "a key varied once: `{}` is varied already (give all its values in one \
                     axis)",
                    other.key
                ),
            )
            .into());
        }
        if let Some((k, by)) = elsewhere.iter().find(|(k, _)| overlaps(k, &key)) {
            return Err(ScenarioError::custom(
                &key,
                &given,
                &format!(
                    "a key that no other part of the sweep sets: {by} set `{k}` (vary it or \
                     give those, not both)"
                ),
            )
            .into());
        }
        axes.push(Axis {
            key,
            values: a.values.clone(),
        });
    }
    Ok(axes)
}

/// Every combination of the axes' values, the first axis outermost: (key, value) pairs.
/// No axes give one empty combination.
fn combinations(axes: &[Axis]) -> Vec<Vec<(&str, &str)>> {
    let mut out: Vec<Vec<(&str, &str)>> = vec![Vec::new()];
    for a in axes {
        out = out
            .iter()
            .flat_map(|c| {
                a.values.iter().map(move |v| {
                    let mut c = c.clone();
                    c.push((a.key.as_str(), v.as_str()));
                    c
                })
            })
            .collect();
    }
    out
}

/// Expands a sweep into its runs, in a fixed order (base, gyro, tilt, tilt-sf, rate, mode,
/// structure, scheme, the varied axes in their order, seed). A sweep of more than [`MAX_RUNS`] runs
/// ([`count`]) is refused before any run is built. Every value is validated by the scenario
/// reader, so a bad value (or an unknown varied key) is an error naming the key it went to.
pub fn expand(spec: &SweepSpec) -> Result<Vec<RunSpec>, SweepError> {
    let axes = checked_axes(spec)?;
    let n = count(spec);
    if n > MAX_RUNS {
        return Err(SweepError::TooManyRuns { count: n });
    }
    // A gyro grade is a bias magnitude; the scenario key would accept a negative bias.
    for &g in &spec.gyro_dph {
        if !(0.0..=3600.0).contains(&g) {
            return Err(ScenarioError::custom(
                "gyro",
                &format!("{g}"),
                "a number in [0, 3600] °/h (a gyro grade is a non-negative bias)",
            )
            .into());
        }
    }
    let bases: Vec<(String, Scenario)> = match &spec.base {
        Base::Motions(motions) => motions
            .iter()
            .map(|m| Ok((m.to_string(), m.scenario()?)))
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
    let combos = combinations(&axes);
    let varied: Vec<String> = axes.iter().map(|a| a.key.clone()).collect();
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
                                for scheme in or_keep(&spec.schemes) {
                                    for combo in &combos {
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
                                                    set(
                                                        "turntable.schedule",
                                                        "\"continuous\"".into(),
                                                    )?;
                                                    set("turntable.rate_dps", float_literal(r))?;
                                                }
                                            }
                                            if let Some(m) = mode {
                                                set("nav.mode", format!("\"{m}\""))?;
                                            }
                                            if let Some(st) = structure {
                                                set("turntable.structure", format!("\"{st}\""))?;
                                            }
                                            if let Some(p) = scheme {
                                                for (k, v) in scheme_overrides(p) {
                                                    set(&k, v)?;
                                                }
                                            }
                                            for (key, v) in combo {
                                                set(key, v.to_string())?;
                                            }
                                            let seed = spec
                                                .seed
                                                .checked_add(u64::from(k))
                                                .ok_or_else(|| {
                                                    ScenarioError::custom(
                                                        "seed",
                                                        &spec.seed.to_string(),
                                                        "a seed that leaves room for --runs",
                                                    )
                                                })?;
                                            set("seed", seed.to_string())?;
                                            let twin = s
                                                .with_override(
                                                    "turntable.tilt_gs_deg",
                                                    "[0.0, 0.0, 0.0]",
                                                )?
                                                .with_override(
                                                    "turntable.tilt_sf_deg",
                                                    "[0.0, 0.0, 0.0]",
                                                )?;
                                            out.push(RunSpec {
                                                run_id: s.run_id(motion),
                                                motion: motion.clone(),
                                                scenario: s,
                                                twin,
                                                varied: varied.clone(),
                                            });
                                        }
                                    }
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
            base: Base::Motions(vec![Shipped::Static]),
            gyro_dph: vec![0.1, 1.0],
            tilt_gs_deg: vec![[1.2, 1.3, 1.5], [0.0, 0.0, 0.0]],
            rate_dps: vec![0.0, 6.0],
            runs: 3,
            seed: 7,
            ..SweepSpec::default()
        };
        let runs = expand(&spec).unwrap();
        assert_eq!(runs.len(), 2 * 2 * 2 * 3);
        assert_eq!(count(&spec), runs.len());
        let seeds: Vec<u64> = runs.iter().take(3).map(|r| r.scenario.seed).collect();
        assert_eq!(seeds, [7, 8, 9]);
        let ids: std::collections::BTreeSet<_> = runs.iter().map(|r| r.run_id.clone()).collect();
        assert_eq!(ids.len(), runs.len());
        // Twins of runs that differ only in tilt coincide.
        let twins: Vec<&Scenario> = runs.iter().map(|r| &r.twin).collect();
        assert_eq!(distinct(&twins).len(), runs.len() / 2);
    }

    /// The count is what expansion gives, and a sweep beyond the limit is refused before a
    /// run is built (this one, 400 × 300 runs of the air scenario, would take seconds to
    /// expand and gigabytes to hold).
    #[test]
    fn the_run_limit_is_checked_before_expanding() {
        let small = SweepSpec {
            modes: vec![FidelityMode::Equivalent, FidelityMode::Physical],
            structures: vec![Structure::Modified, Structure::Traditional],
            tilt_sf_deg: vec![[0.0; 3], [0.1; 3]],
            ..SweepSpec::default()
        };
        assert_eq!(count(&small), 3 * 2 * 2 * 2);
        assert_eq!(expand(&small).unwrap().len(), count(&small));
        let big = SweepSpec {
            base: Base::Motions(vec![Shipped::Air]),
            gyro_dph: vec![0.1; 400],
            runs: 300,
            ..SweepSpec::default()
        };
        assert_eq!(count(&big), 120_000);
        let e = expand(&big).unwrap_err();
        assert_eq!(e, SweepError::TooManyRuns { count: 120_000 });
        assert_eq!(
            e.to_string(),
            "the sweep expands to 120000 runs: more than the limit of 100000; shorten the lists \
             or the runs per combination"
        );
        // Saturated, not wrapped.
        let huge = SweepSpec {
            gyro_dph: vec![0.1; 1 << 16],
            tilt_gs_deg: vec![[0.0; 3]; 1 << 16],
            rate_dps: vec![6.0; 1 << 16],
            tilt_sf_deg: vec![[0.0; 3]; 1 << 16],
            runs: u32::MAX,
            ..SweepSpec::default()
        };
        assert_eq!(count(&huge), usize::MAX);
    }

    #[test]
    fn values_split_at_semicolons_outside_strings_and_brackets() {
        assert_eq!(split_values("3;6; 9"), ["3", "6", "9"]);
        assert_eq!(
            split_values("[10,10,10];[100, 100, 100]"),
            ["[10,10,10]", "[100, 100, 100]"]
        );
        assert_eq!(
            split_values(r#""a;b";'c;d';["e;f", "g\";h"];{ x = "1;2" };w"#),
            [
                r#""a;b""#,
                "'c;d'",
                r#"["e;f", "g\";h"]"#,
                r#"{ x = "1;2" }"#,
                "w"
            ]
        );
        assert_eq!(split_values("3;;6;"), ["3", "", "6", ""]);
        assert!(split_values("  ").is_empty());
        let a = Axis::parse("turntable.rate_dps = 3;6").unwrap();
        assert_eq!(
            (a.key.as_str(), a.values),
            ("turntable.rate_dps", vec!["3".into(), "6".into()])
        );
        assert!(Axis::parse("=3;6").is_err() && Axis::parse("3;6").is_err());
    }

    fn static_spec(vary: Vec<Axis>) -> SweepSpec {
        SweepSpec {
            base: Base::Motions(vec![Shipped::Static]),
            gyro_dph: vec![0.1, 1.0],
            runs: 2,
            duration_s: Some(30.0),
            vary,
            ..SweepSpec::default()
        }
    }

    fn axis(key: &str, values: &[&str]) -> Axis {
        Axis {
            key: key.to_string(),
            values: values.iter().map(|v| v.to_string()).collect(),
        }
    }

    /// The varied axes come after the dedicated ones and before the seeds, the first axis
    /// outermost; each run is the base with the `--set` overrides of its values, its twin the
    /// same with zero tilts; without axes the runs (and their ids) are those of before.
    #[test]
    fn varied_axes_expand_after_the_structures_and_before_the_seeds() {
        let spec = static_spec(vec![
            axis("turntable.rate_dps", &["3", "6.0", "9"]),
            axis("imu.accel.bias_ug", &["[10, 10, 10]", "[100.0, 100, 100]"]),
        ]);
        assert_eq!(count(&spec), 2 * 3 * 2 * 2);
        let runs = expand(&spec).unwrap();
        assert_eq!(runs.len(), count(&spec));
        let plain = expand(&static_spec(vec![])).unwrap();
        let mut i = 0;
        for g in [0.1, 1.0] {
            for rate in ["3", "6.0", "9"] {
                for bias in ["[10, 10, 10]", "[100.0, 100, 100]"] {
                    for k in 0..2u64 {
                        let r = &runs[i];
                        let base = &plain[(i / 12) * 2 + usize::try_from(k).unwrap()];
                        assert_eq!(r.scenario.imu.gyro.bias_dph, [g; 3]);
                        assert_eq!(r.scenario.seed, k);
                        let want = base
                            .scenario
                            .with_overrides(&[
                                ("turntable.rate_dps".into(), rate.into()),
                                ("imu.accel.bias_ug".into(), bias.into()),
                            ])
                            .unwrap();
                        assert_eq!(r.scenario, want);
                        let twin = want
                            .with_override("turntable.tilt_gs_deg", "[0.0, 0.0, 0.0]")
                            .unwrap();
                        assert_eq!(r.twin, twin);
                        assert_eq!(r.run_id, want.run_id("static"));
                        assert_eq!(r.varied, ["turntable.rate_dps", "imu.accel.bias_ug"]);
                        i += 1;
                    }
                }
            }
        }
        // The key's canonical form names the column; `3` and `3.0` are one run.
        let spec = static_spec(vec![axis("segment.0.duration_s", &["10", "20.0"])]);
        let one = static_spec(vec![axis("segment[0].duration_s", &["10.0", "20"])]);
        let (a, b) = (expand(&spec).unwrap(), expand(&one).unwrap());
        assert_eq!(a, b);
        assert_eq!(a[0].varied, ["segment[0].duration_s"]);
        let a = expand(&static_spec(vec![axis("turntable.rate_dps", &["3"])])).unwrap();
        let b = expand(&static_spec(vec![axis("turntable.rate_dps", &["3.0"])])).unwrap();
        assert_eq!(a[0].run_id, b[0].run_id);
        assert!(plain.iter().all(|r| r.varied.is_empty()));
    }

    /// A varied key the sweep sets elsewhere, twice, with no value or an empty one, or
    /// unknown: an error naming the key (and, for a conflict, who sets it).
    #[test]
    fn bad_varied_axes_are_refused_naming_the_key() {
        let err = |spec: SweepSpec| expand(&spec).unwrap_err().to_string();
        let e = err(static_spec(vec![axis("turntable.rate_dpz", &["3"])]));
        assert!(
            e.contains("`turntable.rate_dpz`") && e.contains("did you mean `rate_dps`"),
            "{e}"
        );
        let e = err(static_spec(vec![axis("turntable.rate_dps", &["3", "1e9"])]));
        assert!(
            e.contains("`turntable.rate_dps`") && e.contains("1000000000"),
            "{e}"
        );
        let e = err(static_spec(vec![axis("turntable.rate_dps", &[])]));
        assert!(
            e.contains("`turntable.rate_dps`") && e.contains("one or more values"),
            "{e}"
        );
        let e = err(static_spec(vec![axis("turntable.rate_dps", &["3", ""])]));
        assert!(e.contains("value 2 is empty"), "{e}");
        let e = err(static_spec(vec![
            axis("imu.accel.bias_ug", &["[1, 1, 1]"]),
            axis("imu.accel.bias_ug[0]", &["2"]),
        ]));
        assert!(
            e.contains("`imu.accel.bias_ug[0]`") && e.contains("varied already"),
            "{e}"
        );
        let e = err(static_spec(vec![axis("imu.gyro.bias_dph.0", &["2"])]));
        assert!(
            e.contains("`imu.gyro.bias_dph[0]`") && e.contains("--gyro"),
            "{e}"
        );
        let e = err(static_spec(vec![axis("seed", &["1", "2"])]));
        assert!(e.contains("`seed`") && e.contains("--runs"), "{e}");
        let e = err(static_spec(vec![axis("duration_s", &["10", "20"])]));
        assert!(
            e.contains("`duration_s`") && e.contains("--duration"),
            "{e}"
        );
        let mut spec = static_spec(vec![axis("nav", &["{ mode = \"physical\" }"])]);
        spec.overrides = vec![("nav.mode".into(), "physical".into())];
        let e = err(spec);
        assert!(e.contains("`nav`") && e.contains("--set"), "{e}");
        // Varying what no given list sets is allowed: the rate without --rate, the duration
        // without --duration.
        let mut spec = static_spec(vec![axis("duration_s", &["10", "20"])]);
        spec.duration_s = None;
        assert_eq!(expand(&spec).unwrap()[2].scenario.duration_s, 20.0);
        // The run limit counts the varied axes, before any run is built.
        let spec = SweepSpec {
            base: Base::Motions(vec![Shipped::Air]),
            gyro_dph: vec![0.1; 400],
            vary: vec![axis("turntable.rate_dps", &["3"; 300])],
            ..SweepSpec::default()
        };
        assert_eq!(
            expand(&spec).unwrap_err(),
            SweepError::TooManyRuns { count: 120_000 }
        );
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
        // A motion is a shipped scenario by name: an unknown name is refused where the name
        // is read, naming it and the shipped ones.
        let e = "sea".parse::<Shipped>().unwrap_err().to_string();
        assert!(e.contains("sea") && e.contains("static"), "{e}");
    }
}
