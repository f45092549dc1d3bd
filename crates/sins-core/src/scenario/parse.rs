//! Validation: walks the TOML tree with its key path and builds a [`Scenario`].
//!
//! Each section first checks that it has only known keys, then reads its keys one by one
//! (type, array length, finiteness, range), then checks combinations. The first problem
//! found is returned; nothing here can panic on any tree.

use super::error::{suggest, ScenarioError};
use super::fields::{self, Visit};
use super::keys::allowed;
use super::literal::fmt_value;
use super::ranges::*;
use super::StepSpec;
use super::{
    AlignmentSpec, CalibrationSpec, ImuSpec, NavSpec, Scenario, ScheduleKind, SegmentSpec,
    StartSpec, TurntableSpec,
};
use crate::model::words::{self, Word};
use crate::nav::align::AlignTable;
use crate::nav::Initialisation;
use crate::table::scheme::{GimbalAxis, SchemeError, SchemePreset, MAX_TABLE_RATE_DPS};
use crate::table::turntable::{AssumedGeometry, Structure, TiltedSensors};
use toml::{Table, Value};

type Result<T> = core::result::Result<T, ScenarioError>;

/// Slack for the chained segment checks: end states are sums of products such as 2.5 · 4,
/// exact in binary for the shipped files but not in general.
const CHAIN_EPS: f64 = 1e-9;

/// Names of the misalignment pairs, for messages.
const PAIRS: &str = "[[xy, xz], [yz, yx], [zx, zy]]";

/// A section of the tree being read: its table (absent = all defaults), its dotted path
/// and how messages name it.
struct Sec<'a> {
    t: Option<&'a Table>,
    path: String,
    label: String,
}

impl<'a> Sec<'a> {
    fn root(t: &'a Table) -> Self {
        Self {
            t: Some(t),
            path: String::new(),
            label: "the top level".to_string(),
        }
    }

    /// The full path of key `k` of this section.
    fn key(&self, k: &str) -> String {
        if self.path.is_empty() {
            k.to_string()
        } else {
            format!("{}.{k}", self.path)
        }
    }

    fn get(&self, k: &str) -> Option<&'a Value> {
        self.t.and_then(|t| t.get(k))
    }

    /// Every key of the table must be in `allowed`.
    fn check_keys(&self, allowed: &[&str]) -> Result<()> {
        if let Some(t) = self.t {
            for k in t.keys() {
                if !allowed.contains(&k.as_str()) {
                    return Err(ScenarioError::unknown_key(
                        &self.key(k),
                        k,
                        &self.label,
                        allowed,
                    ));
                }
            }
        }
        Ok(())
    }

    /// The sub-table `k` (e.g. `[imu.gyro]`), its keys checked against `allowed`.
    fn sub(&self, k: &str, allowed: &[&str]) -> Result<Sec<'a>> {
        let path = self.key(k);
        let t = match self.get(k) {
            None => None,
            Some(Value::Table(t)) => Some(t),
            Some(v) => {
                return Err(ScenarioError::wrong_type(
                    &path,
                    v,
                    format!("a table (a [{path}] section)"),
                ))
            }
        };
        let s = Sec {
            t,
            label: format!("[{path}]"),
            path,
        };
        s.check_keys(allowed)?;
        Ok(s)
    }

    /// The elements of the array of tables `k` (`[[name]]` sections), `None` if it is absent;
    /// each is then read with [`Sec::element`].
    fn tables(&self, k: &str, name: &str, at_least_one: bool) -> Result<Option<&'a [Value]>> {
        let Some(v) = self.get(k) else {
            return Ok(None);
        };
        let at_least = if at_least_one { ", at least one" } else { "" };
        let expected = format!("an array of tables ([[{name}]] sections){at_least}");
        match v {
            Value::Array(a) if a.is_empty() && at_least_one => {
                Err(ScenarioError::not_allowed(&self.key(k), v, expected))
            }
            Value::Array(a) => Ok(Some(a)),
            _ => Err(ScenarioError::wrong_type(&self.key(k), v, expected)),
        }
    }

    /// Element `i` (`item`) of the array of tables `k`, its keys checked against those of
    /// `[[name]]`.
    fn element(&self, k: &str, name: &str, i: usize, item: &'a Value) -> Result<Sec<'a>> {
        let path = format!("{}[{i}]", self.key(k));
        let Value::Table(t) = item else {
            let expected = format!("a table (a [[{name}]] section)");
            return Err(ScenarioError::wrong_type(&path, item, expected));
        };
        let s = Sec {
            t: Some(t),
            label: format!("[[{name}]]"),
            path,
        };
        s.check_keys(&allowed(name))?;
        Ok(s)
    }

    /// A number with a default.
    fn num(&self, k: &str, default: f64, r: &Range) -> Result<f64> {
        match self.get(k) {
            None => Ok(default),
            Some(v) => number(&self.key(k), v, r),
        }
    }

    /// A required number.
    fn num_required(&self, k: &str, r: &Range, why: &str) -> Result<f64> {
        match self.get(k) {
            None => Err(ScenarioError::missing(
                &self.key(k),
                format!("{} ({why})", r.describe()),
            )),
            Some(v) => number(&self.key(k), v, r),
        }
    }

    /// A three-element array whose elements are named `names` in messages.
    fn arr3(&self, k: &str, default: [f64; 3], r: &Range, names: &str) -> Result<[f64; 3]> {
        match self.get(k) {
            None => Ok(default),
            Some(v) => array3(&self.key(k), v, r, names),
        }
    }

    /// A misalignment array of three pairs with a default.
    fn pairs3(&self, k: &str, default: [[f64; 2]; 3], r: &Range) -> Result<[[f64; 2]; 3]> {
        let Some(v) = self.get(k) else {
            return Ok(default);
        };
        let key = self.key(k);
        let expected = format!(
            "an array of 3 pairs {PAIRS} (sensor k tilted towards axis k+1, then k+2), each {}",
            r.describe()
        );
        let items = fixed_array(&key, v, 3, &expected)?;
        let mut out = [[0.0; 2]; 3];
        for (i, item) in items.iter().enumerate() {
            let ekey = format!("{key}[{i}]");
            let pair_names = ["[xy, xz]", "[yz, yx]", "[zx, zy]"];
            let pexp = format!("a pair {} of numbers, each {}", pair_names[i], r.describe());
            let pair = fixed_array(&ekey, item, 2, &pexp)?;
            for (j, x) in pair.iter().enumerate() {
                out[i][j] = number(&format!("{ekey}[{j}]"), x, r)?;
            }
        }
        Ok(out)
    }

    /// One of the words of `T` with a default.
    fn word<T: Word>(&self, k: &str, default: T) -> Result<T> {
        let Some(v) = self.get(k) else {
            return Ok(default);
        };
        let expected = one_of(T::WORDS);
        // `assumed_geometry = true` (a TOML boolean) means the word "true": that is what
        // `--set nav.assumed_geometry=true` gives, the value being a valid TOML literal.
        let s = match v {
            Value::String(s) => s.clone(),
            Value::Boolean(b) if T::WORDS.contains(&b.to_string().as_str()) => b.to_string(),
            _ => return Err(ScenarioError::wrong_type(&self.key(k), v, expected)),
        };
        words::parse::<T>(&s).map_err(|_| {
            ScenarioError::not_allowed(&self.key(k), v, with_suggestion(expected, &s, T::WORDS))
        })
    }

    fn boolean(&self, k: &str, default: bool) -> Result<bool> {
        match self.get(k) {
            None => Ok(default),
            Some(Value::Boolean(b)) => Ok(*b),
            Some(v) => Err(ScenarioError::wrong_type(&self.key(k), v, "true or false")),
        }
    }

    /// As [`Sec::shown`] for a word-valued key.
    fn shown_word(&self, k: &str, w: &str) -> Value {
        self.get(k).cloned().unwrap_or(Value::String(w.to_string()))
    }

    /// The value of key `k` for a message about a combination: as written if it is written,
    /// otherwise the value in force (a default or a preset's).
    fn shown(&self, k: &str, x: f64) -> Value {
        self.get(k).cloned().unwrap_or(Value::Float(x))
    }

    /// As [`Sec::shown`] for element `i` of an array key.
    fn shown_elem(&self, k: &str, i: usize, x: f64) -> Value {
        match self.get(k) {
            Some(Value::Array(a)) => a.get(i).cloned().unwrap_or(Value::Float(x)),
            _ => Value::Float(x),
        }
    }
}

/// Reads a section's plain keys ([`fields`]) into its spec, an absent key keeping the spec's
/// value (its default); the first error is kept and the keys after it are not read.
struct Reader<'s, 'a> {
    sec: &'s Sec<'a>,
    err: Option<ScenarioError>,
}

impl Reader<'_, '_> {
    /// `x` read by `read` from the section with `x`'s value as the default.
    fn set<T: Copy>(&mut self, x: &mut T, read: impl FnOnce(&Sec, T) -> Result<T>) {
        if self.err.is_none() {
            match read(self.sec, *x) {
                Ok(v) => *x = v,
                Err(e) => self.err = Some(e),
            }
        }
    }
}

impl Visit for Reader<'_, '_> {
    fn num(&mut self, k: &'static str, x: &mut f64, r: &Range) {
        self.set(x, |s, d| s.num(k, d, r));
    }
    fn opt_num(&mut self, k: &'static str, x: &mut Option<f64>, r: &Range) {
        self.set(x, |s, _| {
            s.get(k).map(|v| number(&s.key(k), v, r)).transpose()
        });
    }
    fn arr3(&mut self, k: &'static str, x: &mut [f64; 3], r: &Range, names: &str) {
        self.set(x, |s, d| s.arr3(k, d, r, names));
    }
    fn pairs3(&mut self, k: &'static str, x: &mut [[f64; 2]; 3], r: &Range) {
        self.set(x, |s, d| s.pairs3(k, d, r));
    }
    fn word<T: Word>(&mut self, k: &'static str, x: &mut T) {
        self.set(x, |s, d| s.word(k, d));
    }
    fn boolean(&mut self, k: &'static str, x: &mut bool) {
        self.set(x, |s, d| s.boolean(k, d));
    }
}

/// `spec` with the plain keys of `s` that `keys` (one of [`fields`]' lists) names read in.
fn read<'s, 'a, T>(
    s: &'s Sec<'a>,
    mut spec: T,
    keys: fn(&mut Reader<'s, 'a>, &mut T),
) -> Result<T> {
    let mut r = Reader { sec: s, err: None };
    keys(&mut r, &mut spec);
    r.err.map_or(Ok(spec), Err)
}

/// `"a", "b" or "c"` → `one of "a", "b", "c"`.
fn one_of(words: &[&str]) -> String {
    let q: Vec<String> = words.iter().map(|w| format!("\"{w}\"")).collect();
    format!("one of {}", q.join(", "))
}

/// `expected` with a "did you mean" for a near miss of a word: other case, an abbreviation
/// of at least three letters, or a typo.
fn with_suggestion(expected: String, got: &str, words: &[&str]) -> String {
    let lower = got.to_ascii_lowercase();
    let near = words
        .iter()
        .copied()
        .find(|w| *w == lower || (lower.len() >= 3 && w.starts_with(lower.as_str())))
        .or_else(|| suggest(&lower, words));
    match near {
        Some(w) => format!("{expected} (did you mean \"{w}\"?)"),
        None => expected,
    }
}

/// A finite number in `r` (a TOML integer is accepted where a float is expected).
fn number(key: &str, v: &Value, r: &Range) -> Result<f64> {
    let x = match v {
        Value::Float(x) => *x,
        Value::Integer(i) => *i as f64,
        _ => return Err(ScenarioError::wrong_type(key, v, r.describe())),
    };
    if x.is_finite() && r.contains(x) {
        Ok(x)
    } else {
        Err(ScenarioError::not_allowed(key, v, r.describe()))
    }
}

/// The elements of an array of exactly `n` elements.
fn fixed_array<'v>(key: &str, v: &'v Value, n: usize, expected: &str) -> Result<&'v [Value]> {
    match v {
        Value::Array(a) if a.len() == n => Ok(a.as_slice()),
        Value::Array(a) => Err(ScenarioError::wrong_length(
            key,
            v,
            a.len(),
            expected.to_string(),
        )),
        _ => Err(ScenarioError::wrong_type(key, v, expected.to_string())),
    }
}

/// `[a, b, c]`, each in `r`; errors name the element as `key[i]`.
fn array3(key: &str, v: &Value, r: &Range, names: &str) -> Result<[f64; 3]> {
    let expected = format!("an array of 3 numbers {names}, each {}", r.describe());
    let items = fixed_array(key, v, 3, &expected)?;
    let mut out = [0.0; 3];
    for (i, item) in items.iter().enumerate() {
        out[i] = number(&format!("{key}[{i}]"), item, r)?;
    }
    Ok(out)
}

/// Wraps degrees to (−180, 180].
fn wrap180(x: f64) -> f64 {
    let y = (x + 180.0).rem_euclid(360.0) - 180.0;
    if y <= -180.0 {
        y + 360.0
    } else {
        y
    }
}

/// Validates the whole tree and builds the scenario.
pub(crate) fn parse_table(root: &Table) -> Result<Scenario> {
    let top = Sec::root(root);
    top.check_keys(&allowed(""))?;
    let d = Scenario::default();

    let name = match top.get("name") {
        None => d.name.clone(),
        Some(v) => name_value(v)?,
    };
    let duration_s = top.num("duration_s", d.duration_s, &RUN_DURATION)?;
    let seed = match top.get("seed") {
        None => d.seed,
        Some(v) => seed_value(v)?,
    };

    let start = read(
        &top.sub("start", &allowed("start"))?,
        StartSpec::default(),
        fields::start,
    )?;
    let segments = parse_segments(&top, &start)?;
    let imu = parse_imu(&top.sub("imu", &allowed("imu"))?)?;
    let turntable = parse_turntable(&top.sub("turntable", &allowed("turntable"))?)?;
    let nav = parse_nav(&top.sub("nav", &allowed("nav"))?)?;
    let alignment = parse_alignment(&top, &nav, &start, &imu, &turntable)?;

    let out = top.sub("output", &allowed("output"))?;
    let log_rate_hz = out.num("log_rate_hz", d.log_rate_hz, &LOG_RATE)?;
    if log_rate_hz > imu.rate_hz {
        return Err(ScenarioError::not_allowed(
            &out.key("log_rate_hz"),
            &out.shown("log_rate_hz", log_rate_hz),
            format!(
                "{} and not above imu.rate_hz = {} (there is nothing to log between IMU samples)",
                LOG_RATE.describe(),
                imu.rate_hz
            ),
        ));
    }

    Ok(Scenario {
        name,
        duration_s,
        seed,
        start,
        segments,
        imu,
        turntable,
        nav,
        alignment,
        log_rate_hz,
    })
}

fn name_value(v: &Value) -> Result<String> {
    let expected =
        "a string of 1-64 characters from A-Z a-z 0-9 _ . -, not \".\" or \"..\" (it names output files)";
    let Value::String(s) = v else {
        return Err(ScenarioError::wrong_type("name", v, expected));
    };
    let ok_char = |c: char| c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-');
    // "." and ".." would be path components, not file names.
    let dots = s == "." || s == "..";
    if s.is_empty() || s.chars().count() > 64 || !s.chars().all(ok_char) || dots {
        return Err(ScenarioError::not_allowed("name", v, expected));
    }
    Ok(s.clone())
}

fn seed_value(v: &Value) -> Result<u64> {
    // TOML integers are i64, so the upper limit 2^63 − 1 holds by construction.
    let expected = format!("an integer in [0, {}]", i64::MAX);
    match v {
        Value::Integer(i) => {
            u64::try_from(*i).map_err(|_| ScenarioError::not_allowed("seed", v, expected))
        }
        _ => Err(ScenarioError::wrong_type("seed", v, expected)),
    }
}

/// The `[[segment]]` array, and the checks that need the state along the trajectory: pitch
/// stays within ±89°, speed within [0, 2000] m/s, and a coordinated turn has no heading
/// rate of its own, speed > 0 and |roll| < 89° throughout. Within a segment pitch, roll
/// and speed are linear in time, so checking both ends of each segment covers every instant.
fn parse_segments(top: &Sec, start: &StartSpec) -> Result<Vec<SegmentSpec>> {
    let Some(items) = top.tables("segment", "segment", false)? else {
        return Ok(Vec::new());
    };
    let (mut pitch, mut roll, mut speed) = (start.pitch_deg, start.roll_deg, start.speed_mps);
    let mut out = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let s = top.element("segment", "segment", i, item)?;
        let duration_s =
            s.num_required("duration_s", &SEG_DURATION, "every [[segment]] needs one")?;
        let zero = SegmentSpec {
            duration_s,
            ..SegmentSpec::default()
        };
        let seg = read(&s, zero, fields::segment)?;
        let dt = seg.duration_s;

        if seg.coordinated_turn && seg.heading_rate_dps != 0.0 {
            return Err(ScenarioError::not_allowed(
                &s.key("heading_rate_dps"),
                &s.shown("heading_rate_dps", seg.heading_rate_dps),
                "0 when coordinated_turn = true (a coordinated turn sets its heading rate to \
                 g·tan(roll)/speed); set one or the other",
            ));
        }

        let pitch_end = pitch + seg.pitch_rate_dps * dt;
        if pitch_end.abs() > PITCH.hi + CHAIN_EPS {
            return Err(ScenarioError::not_allowed(
                &s.key("pitch_rate_dps"),
                &s.shown("pitch_rate_dps", seg.pitch_rate_dps),
                format!(
                    "a rate that keeps the pitch within [-89, 89] ° (over this segment's \
                     {dt} s it goes from {pitch:.4}° to {pitch_end:.4}°)"
                ),
            ));
        }

        let speed_end = speed + seg.accel_mps2 * dt;
        if !(-CHAIN_EPS..=SPEED.hi + CHAIN_EPS).contains(&speed_end) {
            return Err(ScenarioError::not_allowed(
                &s.key("accel_mps2"),
                &s.shown("accel_mps2", seg.accel_mps2),
                format!(
                    "an acceleration that keeps the speed within [0, 2000] m/s (over this \
                     segment's {dt} s it goes from {speed:.4} to {speed_end:.4} m/s)"
                ),
            ));
        }

        let roll0 = wrap180(roll);
        let roll_end = roll0 + seg.roll_rate_dps * dt;
        if seg.coordinated_turn {
            let turn = Value::Boolean(true);
            if speed <= CHAIN_EPS || speed_end <= CHAIN_EPS {
                return Err(ScenarioError::not_allowed(
                    &s.key("coordinated_turn"),
                    &turn,
                    format!(
                        "false here: a coordinated turn needs speed > 0 throughout (heading \
                         rate = g·tan(roll)/speed) but the speed goes from {speed:.4} to \
                         {speed_end:.4} m/s"
                    ),
                ));
            }
            if roll0.abs() >= 89.0 || roll_end.abs() >= 89.0 {
                return Err(ScenarioError::not_allowed(
                    &s.key("coordinated_turn"),
                    &turn,
                    format!(
                        "false here: a coordinated turn needs |roll| < 89° throughout but \
                         the roll goes from {roll0:.4}° to {roll_end:.4}°"
                    ),
                ));
            }
        }

        pitch = pitch_end;
        roll = wrap180(roll_end);
        speed = speed_end.max(0.0);
        out.push(seg);
    }
    Ok(out)
}

fn parse_imu(s: &Sec) -> Result<ImuSpec> {
    let mut imu = read(s, ImuSpec::default(), fields::imu)?;
    // A copy: the preset constants are never touched.
    let base = imu.preset.values();
    let g = s.sub("gyro", &allowed("imu.gyro"))?;
    imu.gyro = read(&g, base.gyro, fields::gyro)?;
    let gyro = &imu.gyro;
    check_tau(
        &g,
        "markov_sigma_dph",
        &gyro.markov_sigma_dph,
        &gyro.markov_tau_s,
    )?;
    let a = s.sub("accel", &allowed("imu.accel"))?;
    imu.accel = read(&a, base.accel, fields::accel)?;
    let accel = &imu.accel;
    check_tau(
        &a,
        "markov_sigma_ug",
        &accel.markov_sigma_ug,
        &accel.markov_tau_s,
    )?;
    Ok(imu)
}

/// τ > 0 on every axis whose Markov σ is > 0 (τ = 0 would be white noise of infinite power).
fn check_tau(s: &Sec, sigma_key: &str, sigma: &[f64; 3], tau: &[f64; 3]) -> Result<()> {
    for k in 0..3 {
        if sigma[k] > 0.0 && tau[k] <= 0.0 {
            return Err(ScenarioError::not_allowed(
                &format!("{}[{k}]", s.key("markov_tau_s")),
                &s.shown_elem("markov_tau_s", k, tau[k]),
                format!(
                    "a finite number in (0, 10000000] s on this axis, because {sigma_key}[{k}] \
                     = {} > 0{}",
                    fmt_value(&s.shown_elem(sigma_key, k, sigma[k])),
                    if s.get("markov_tau_s").is_none() {
                        " (markov_tau_s is not written, so it is the preset's; set it)"
                    } else {
                        ""
                    }
                ),
            ));
        }
    }
    Ok(())
}

fn parse_turntable(s: &Sec) -> Result<TurntableSpec> {
    let mut t = read(s, TurntableSpec::default(), fields::turntable)?;
    t.scheme = match s.get("scheme") {
        None => None,
        Some(_) => Some(s.word::<SchemePreset>("scheme", SchemePreset::Continuous)?),
    };
    t.steps = parse_steps(s)?;
    t.max_accel_dps2 = match s.get("max_accel_dps2") {
        None => None,
        Some(v) => Some(number(&s.key("max_accel_dps2"), v, &MAX_ACCEL)?),
    };
    t.outer_axis = s.word("outer_axis", t.outer_axis)?;
    if t.scheme.is_some() || s.get("steps").is_some() {
        check_scheme(s, &t)?;
        return Ok(t);
    }
    if t.schedule == ScheduleKind::None {
        return Ok(t);
    }
    let word = t.schedule.as_str();
    let rate = s.shown("rate_dps", t.rate_dps);
    if t.schedule == ScheduleKind::Reciprocating && t.rate_dps <= 0.0 {
        // The engine sweeps + first whatever the sign; a negative rate would mislead.
        return Err(ScenarioError::not_allowed(
            &s.key("rate_dps"),
            &rate,
            "a rate in (0, 360] °/s with schedule = \"reciprocating\" (the table always \
             sweeps + first, then back)",
        ));
    }
    if t.rate_dps == 0.0 {
        return Err(ScenarioError::not_allowed(
            &s.key("rate_dps"),
            &rate,
            format!(
                "a non-zero rate in [-360, 360] °/s with schedule = \"{word}\" (use schedule \
                 = \"none\" for a table that does not turn)"
            ),
        ));
    }
    if t.rate_dps.abs() + t.rate_error_dps <= 0.0 {
        return Err(ScenarioError::not_allowed(
            &s.key("rate_error_dps"),
            &s.shown("rate_error_dps", t.rate_error_dps),
            format!(
                "{} with |rate_dps| + rate_error_dps > 0 (the error is added to the rate's \
                 magnitude; here rate_dps = {})",
                TABLE_RATE_ERR.describe(),
                t.rate_dps
            ),
        ));
    }
    Ok(t)
}

/// `[[turntable.steps]]`: each step's keys and ranges (the combinations are checked by
/// [`check_scheme`]).
fn parse_steps(s: &Sec) -> Result<Vec<StepSpec>> {
    let Some(items) = s.tables("steps", "turntable.steps", true)? else {
        return Ok(Vec::new());
    };
    let mut out = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let st = s.element("steps", "turntable.steps", i, item)?;
        let axis = match st.get("axis") {
            None => {
                return Err(ScenarioError::missing(
                    &st.key("axis"),
                    format!(
                        "{} (every step names its gimbal axis)",
                        one_of(&GimbalAxis::WORDS)
                    ),
                ))
            }
            Some(_) => st.word("axis", GimbalAxis::Inner)?,
        };
        let angle_deg = st.num_required("angle_deg", &STEP_ANGLE, "every step needs one")?;
        if angle_deg == 0.0 {
            return Err(ScenarioError::not_allowed(
                &st.key("angle_deg"),
                &st.shown("angle_deg", angle_deg),
                format!(
                    "a non-zero number in {} (its sign is the sense)",
                    STEP_ANGLE.interval()
                ),
            ));
        }
        let opt = |k: &str, r: &Range| -> Result<Option<f64>> {
            st.get(k).map(|v| number(&st.key(k), v, r)).transpose()
        };
        let rate_dps = opt("rate_dps", &STEP_RATE)?;
        let duration_s = opt("duration_s", &STEP_DURATION)?;
        if rate_dps.is_some() == duration_s.is_some() {
            let k = st.key("rate_dps");
            let why = format!(
                "exactly one of rate_dps ({}, the cruise rate) and duration_s ({}, the turn's \
                 time)",
                STEP_RATE.describe(),
                STEP_DURATION.describe()
            );
            return Err(match st.get("rate_dps") {
                Some(v) => ScenarioError::not_allowed(&k, v, why),
                None => ScenarioError::missing(&k, why),
            });
        }
        out.push(StepSpec {
            axis,
            angle_deg,
            rate_dps,
            duration_s,
            dwell_before_s: st.num("dwell_before_s", 0.0, &STEP_DWELL)?,
            dwell_after_s: st.num("dwell_after_s", 0.0, &STEP_DWELL)?,
        });
    }
    Ok(out)
}

/// The checks of a scheme as a whole: not together with a schedule or with the other way of
/// giving a scheme; a dual-axis scheme only on a table that carries the whole IMU on its
/// inner gimbal (`structure = "traditional"`); every step feasible at the acceleration
/// limit, within the rate limit, and with a positive rate after the rate error.
fn check_scheme(s: &Sec, t: &TurntableSpec) -> Result<()> {
    if t.scheme.is_some() && !t.steps.is_empty() {
        return Err(ScenarioError::not_allowed(
            &s.key("steps"),
            s.get("steps").unwrap_or(&Value::Array(Vec::new())),
            "no [[turntable.steps]] together with turntable.scheme (give one of them)",
        ));
    }
    let (skey, sval) = if t.scheme.is_some() {
        ("scheme", s.shown_word("scheme", t.scheme_label()))
    } else {
        ("steps", Value::String("[[turntable.steps]]".into()))
    };
    if t.schedule != ScheduleKind::None {
        return Err(ScenarioError::not_allowed(
            &s.key("schedule"),
            &s.shown_word("schedule", t.schedule.as_str()),
            format!(
                "\"none\" (or no schedule key) with turntable.{skey}: the scheme commands the \
                 table"
            ),
        ));
    }
    let Some(scheme) = t.resolved_scheme() else {
        return Ok(());
    };
    // Which key an error of step k names: its own key for [[turntable.steps]], the scheme
    // (or the acceleration limit) for a preset.
    let step_key = |k: usize, sub: &str| -> (String, Value) {
        if t.scheme.is_some() {
            (s.key(skey), sval.clone())
        } else {
            let path = format!("{}[{k}].{sub}", s.key("steps"));
            let v = s
                .get("steps")
                .and_then(|v| v.get(k))
                .and_then(|v| v.get(sub))
                .cloned()
                .unwrap_or(Value::String(String::new()));
            (path, v)
        }
    };
    if scheme.is_dual() && t.structure == Structure::Modified {
        let k = match &scheme {
            crate::table::scheme::Scheme::Steps(st) => st
                .iter()
                .position(|x| x.axis == GimbalAxis::Outer)
                .unwrap_or(0),
            _ => 0,
        };
        let (key, v) = step_key(k, "axis");
        return Err(ScenarioError::not_allowed(
            &key,
            &v,
            "inner-axis steps only with structure = \"modified\" (a dual-axis table carries \
             the whole IMU on its inner gimbal: set turntable.structure = \"traditional\")",
        ));
    }
    if scheme.is_dual() && t.tilted_sensors == TiltedSensors::Gyros {
        return Err(ScenarioError::not_allowed(
            &s.key("tilted_sensors"),
            &s.shown_word("tilted_sensors", t.tilted_sensors.as_str()),
            format!(
                "\"all\" with a dual-axis turntable.{skey} (the whole IMU sits on the inner \
                 gimbal's sensor frame g)"
            ),
        ));
    }
    let accel = t.max_accel_rps2();
    if let crate::table::scheme::Scheme::Steps(steps) = &scheme {
        for (k, st) in steps.iter().enumerate() {
            let w = match st.cruise_rate_rps(k, accel) {
                Ok(w) => w,
                Err(SchemeError::DurationTooShort { min_duration_s, .. }) => {
                    let (key, v) = step_key(k, "duration_s");
                    return Err(ScenarioError::not_allowed(
                        &key,
                        &v,
                        format!(
                            "a duration of at least {min_duration_s:.6} s for step {} ({}°) at \
                             max_accel_dps2 = {} (A·T² ≥ 4|φ|), or a larger max_accel_dps2",
                            k + 1,
                            st.angle_rad / crate::model::math::DEG,
                            t.max_accel_dps2.unwrap_or(f64::INFINITY)
                        ),
                    ));
                }
                Err(e) => {
                    let (key, v) = step_key(k, "angle_deg");
                    return Err(ScenarioError::not_allowed(&key, &v, e.to_string()));
                }
            };
            let wd = w / crate::model::math::DEG;
            if wd > MAX_TABLE_RATE_DPS {
                let (key, v) = step_key(k, "duration_s");
                return Err(ScenarioError::not_allowed(
                    &key,
                    &v,
                    format!(
                        "a duration that keeps the cruise rate within {MAX_TABLE_RATE_DPS} °/s \
                         (step {} needs {wd:.6} °/s)",
                        k + 1
                    ),
                ));
            }
            if wd + t.rate_error_dps <= 0.0 {
                return Err(ScenarioError::not_allowed(
                    &s.key("rate_error_dps"),
                    &s.shown("rate_error_dps", t.rate_error_dps),
                    format!(
                        "{} with every step's cruise rate + rate_error_dps > 0 (step {} \
                         cruises at {wd} °/s)",
                        TABLE_RATE_ERR.describe(),
                        k + 1
                    ),
                ));
            }
        }
    }
    Ok(())
}

fn parse_nav(s: &Sec) -> Result<NavSpec> {
    let mut n = read(s, NavSpec::default(), fields::nav_head)?;
    n.calibration = match s.get("calibration") {
        None => None,
        Some(_) => Some(parse_calibration(
            &s.sub("calibration", &allowed("nav.calibration"))?,
        )?),
    };
    let calibrated = n.assumed_geometry == AssumedGeometry::Calibrated;
    if calibrated && n.calibration.is_none() {
        return Err(ScenarioError::missing(
            &s.key("calibration"),
            "a [nav.calibration] table of residuals in arcsec (residual_gs_arcsec, \
             residual_sf_arcsec, residual_fixed_to_body_arcsec, residual_encoder_arcsec) \
             when assumed_geometry = \"calibrated\""
                .to_string(),
        ));
    }
    if !calibrated && n.calibration.is_some() {
        return Err(ScenarioError::not_allowed(
            &s.key("assumed_geometry"),
            &s.shown_word("assumed_geometry", n.assumed_geometry.as_str()),
            "\"calibrated\" when a [nav.calibration] table is given (its residuals apply only \
             to a calibrated computer; remove the table for another assumed geometry)",
        ));
    }
    read(s, n, fields::nav_tail)
}

/// `[alignment]`: read only with `nav.init = "self-align"`, and then checked against the
/// rest of the scenario (a vehicle that stands, a table that can do what it is told) and by
/// the aligner's own check ([`crate::nav::align::AlignmentConfig::validate`]).
fn parse_alignment(
    top: &Sec,
    nav: &NavSpec,
    start: &StartSpec,
    imu: &ImuSpec,
    turntable: &TurntableSpec,
) -> Result<AlignmentSpec> {
    let d = AlignmentSpec::default();
    if nav.init != Initialisation::SelfAlign {
        if top.get("alignment").is_some() {
            return Err(ScenarioError::not_allowed_text(
                "nav.init",
                format!("\"{}\"", nav.init.as_str()),
                "\"self-align\" when an [alignment] table is given (its settings apply only \
                 to a run that aligns itself; remove the table otherwise)"
                    .to_string(),
            ));
        }
        return Ok(d);
    }
    let s = top.sub("alignment", &allowed("alignment"))?;
    let a = read(&s, d, fields::alignment)?;
    if start.speed_mps != 0.0 {
        return Err(ScenarioError::not_allowed_text(
            "start.speed_mps",
            format!("{}", start.speed_mps),
            "0 with nav.init = \"self-align\" (the vehicle stands at its start point while \
             it aligns, and the run starts from rest)"
                .to_string(),
        ));
    }
    if a.rate_dps == Some(0.0) {
        return Err(ScenarioError::not_allowed(
            &s.key("rate_dps"),
            &s.shown("rate_dps", 0.0),
            format!(
                "{}, non-zero (a continuous table that does not turn is `table = \"still\"`)",
                TABLE_RATE.describe()
            ),
        ));
    }
    if a.table == AlignTable::Continuous && a.rate_dps.is_none() && turntable.rate_dps == 0.0 {
        return Err(ScenarioError::missing(
            &s.key("rate_dps"),
            "a non-zero rate for `table = \"continuous\"` (turntable.rate_dps, its default, \
             is 0)"
                .to_string(),
        ));
    }
    if a.table != AlignTable::Scheme && turntable.resolved_scheme().is_some_and(|sc| sc.is_dual()) {
        return Err(ScenarioError::not_allowed(
            &s.key("table"),
            &s.shown_word("table", a.table.as_str()),
            "\"scheme\" for a dual-axis table (\"still\" and \"continuous\" move the inner \
             axis of a single-axis table)",
        ));
    }
    if a.sway_deg != [0.0; 3] {
        return Err(ScenarioError::not_allowed(
            &s.key("sway_deg"),
            s.get("sway_deg").unwrap_or(&Value::Float(0.0)),
            "[0, 0, 0] in a run: the run's truth does not generate a swaying base yet \
             (the core's aligner handles one; docs/alignment.md)",
        ));
    }
    let si = a.to_si(turntable.rate_dps);
    if let Err(crate::nav::align::AlignConfigError::OutOfRange {
        key,
        value,
        allowed,
    }) = si.config.validate(1.0 / imu.rate_hz)
    {
        // The aligner's words say what a value "must" be; a scenario message says what is
        // expected.
        let mut allowed = allowed
            .replacen("must be ", "", 1)
            .replacen("must exceed ", "above ", 1);
        if key == "alignment.sway_period_s" {
            allowed = format!("{allowed} (2/imu.rate_hz = {} s)", 2.0 / imu.rate_hz);
        }
        return Err(ScenarioError::not_allowed_text(
            key,
            format!("{value}"),
            allowed,
        ));
    }
    Ok(a)
}

fn parse_calibration(s: &Sec) -> Result<CalibrationSpec> {
    let mut c = read(s, CalibrationSpec::default(), fields::calibration_head)?;
    if let Some(v) = s.get("residual_encoder_arcsec") {
        let key = s.key("residual_encoder_arcsec");
        let expected = format!(
            "an array of 1 number (one per table axis), {}",
            RESIDUAL.describe()
        );
        let items = fixed_array(&key, v, 1, &expected)?;
        c.residual_encoder_arcsec = [number(&format!("{key}[0]"), &items[0], &RESIDUAL)?];
    }
    read(s, c, fields::calibration_tail)
}
