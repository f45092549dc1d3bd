//! Writing a scenario back out: as TOML text, as a TOML tree (for overrides) and as flat
//! `(key, value)` parameters. All three come from one list of sections, so they cannot
//! disagree about a key's name or order.

use super::fields::{self, Visit};
use super::literal::{float_literal, fmt_value, string_literal};
use super::overrides::parse_literal;
use super::ranges::Range;
use super::{CalibrationSpec, NavSpec, Scenario, TurntableSpec};
use crate::model::words::Word;
use crate::nav::Initialisation;
use toml::{Table, Value};

/// Where a section lives in the tree.
enum Place {
    /// Top-level keys.
    Root,
    /// A (nested) table, e.g. `["imu", "gyro"]`.
    Table(&'static [&'static str]),
    /// Element `i` of the `[[segment]]` array.
    Segment(usize),
}

struct Section {
    place: Place,
    keys: Vec<(&'static str, Value)>,
}

fn f(x: f64) -> Value {
    Value::Float(x)
}

fn s(x: &str) -> Value {
    Value::String(x.to_string())
}

fn a3(x: &[f64; 3]) -> Value {
    Value::Array(x.iter().map(|v| f(*v)).collect())
}

fn a32(x: &[[f64; 2]; 3]) -> Value {
    Value::Array(
        x.iter()
            .map(|p| Value::Array(p.iter().map(|v| f(*v)).collect()))
            .collect(),
    )
}

/// Writes a section's plain keys ([`fields`]) as `(key, value)` pairs, in file order.
struct Writer(Vec<(&'static str, Value)>);

impl Visit for Writer {
    fn num(&mut self, k: &'static str, x: &mut f64, _: &Range) {
        self.0.push((k, f(*x)));
    }
    fn opt_num(&mut self, k: &'static str, x: &mut Option<f64>, _: &Range) {
        if let Some(x) = x {
            self.0.push((k, f(*x)));
        }
    }
    fn arr3(&mut self, k: &'static str, x: &mut [f64; 3], _: &Range, _: &str) {
        self.0.push((k, a3(x)));
    }
    fn pairs3(&mut self, k: &'static str, x: &mut [[f64; 2]; 3], _: &Range) {
        self.0.push((k, a32(x)));
    }
    fn word<T: Word>(&mut self, k: &'static str, x: &mut T) {
        self.0.push((k, s(x.word())));
    }
    fn boolean(&mut self, k: &'static str, x: &mut bool) {
        self.0.push((k, Value::Boolean(*x)));
    }
}

/// The plain keys of `spec` that `visit` (one of [`fields`]' lists) names.
fn keys<T: Clone>(spec: &T, visit: fn(&mut Writer, &mut T)) -> Vec<(&'static str, Value)> {
    let mut w = Writer(Vec::new());
    visit(&mut w, &mut spec.clone());
    w.0
}

/// As [`keys`], less the keys for which `optional` holds whose value equals `reference`'s
/// (with a reference).
fn keys_unless<T: Clone>(
    spec: &T,
    visit: fn(&mut Writer, &mut T),
    reference: Option<&T>,
    optional: fn(&str) -> bool,
) -> Vec<(&'static str, Value)> {
    let mut out = keys(spec, visit);
    if let Some(r) = reference.map(|r| keys(r, visit)) {
        out.retain(|kv| !(optional(kv.0) && r.contains(kv)));
    }
    out
}

/// The keys that came after the others: written only where they differ from their defaults,
/// so that the text (and the run id, its hash) of a scenario without them stays what it was.
fn later(key: &str) -> bool {
    [
        "tilted_sensors",
        "encoder_resolution_arcsec",
        "outer_tilt_deg",
        "outer_rate_error_dps",
        "outer_encoder_bias_arcsec",
        "outer_encoder_scale_ppm",
        "outer_encoder_resolution_arcsec",
        "init",
        "residual_outer_tilt_arcsec",
        "residual_outer_encoder_arcsec",
    ]
    .contains(&key)
}

/// Every section in file order. With `minimal_imu`, IMU error keys equal to the preset's
/// are left out (see [`Scenario::with_overrides`] for why).
fn sections(sc: &Scenario, minimal_imu: bool) -> Vec<Section> {
    sections_with(sc, minimal_imu, false)
}

/// As [`sections`]; with `every_key`, also the keys written only where they differ from
/// their defaults (for [`Scenario::value_at`], which reports the value in force of any key).
fn sections_with(sc: &Scenario, minimal_imu: bool, every_key: bool) -> Vec<Section> {
    let mut out = vec![
        Section {
            place: Place::Root,
            keys: vec![
                ("name", s(&sc.name)),
                ("duration_s", f(sc.duration_s)),
                // A validated seed fits in i64; saturate rather than wrap a hand-built one.
                (
                    "seed",
                    Value::Integer(i64::try_from(sc.seed).unwrap_or(i64::MAX)),
                ),
            ],
        },
        Section {
            place: Place::Table(&["start"]),
            keys: keys(&sc.start, fields::start),
        },
    ];
    for (i, g) in sc.segments.iter().enumerate() {
        out.push(Section {
            place: Place::Segment(i),
            keys: [("duration_s", f(g.duration_s))]
                .into_iter()
                .chain(keys(g, fields::segment))
                .collect(),
        });
    }
    let preset = sc.imu.preset.values();
    out.push(Section {
        place: Place::Table(&["imu"]),
        keys: keys(&sc.imu, fields::imu),
    });
    out.push(Section {
        place: Place::Table(&["imu", "gyro"]),
        keys: keys_unless(
            &sc.imu.gyro,
            fields::gyro,
            minimal_imu.then_some(&preset.gyro),
            |_| true,
        ),
    });
    out.push(Section {
        place: Place::Table(&["imu", "accel"]),
        keys: keys_unless(
            &sc.imu.accel,
            fields::accel,
            minimal_imu.then_some(&preset.accel),
            |_| true,
        ),
    });
    let t = &sc.turntable;
    let dt = TurntableSpec::default();
    let mut table = keys_unless(t, fields::turntable, (!every_key).then_some(&dt), later);
    // The scheme keys came after the others: written only when given (or, for
    // `outer_axis`, when it differs from its default), so that run ids stay as they were.
    if let Some(p) = t.scheme {
        table.push(("scheme", s(p.as_str())));
    }
    if !t.steps.is_empty() {
        let steps = t
            .steps
            .iter()
            .map(|st| {
                let mut m = Table::new();
                m.insert("axis".into(), s(st.axis.as_str()));
                m.insert("angle_deg".into(), f(st.angle_deg));
                if let Some(r) = st.rate_dps {
                    m.insert("rate_dps".into(), f(r));
                }
                if let Some(d) = st.duration_s {
                    m.insert("duration_s".into(), f(d));
                }
                m.insert("dwell_before_s".into(), f(st.dwell_before_s));
                m.insert("dwell_after_s".into(), f(st.dwell_after_s));
                Value::Table(m)
            })
            .collect();
        table.push(("steps", Value::Array(steps)));
    }
    if let Some(a) = t.max_accel_dps2 {
        table.push(("max_accel_dps2", f(a)));
    }
    if every_key || t.outer_axis != dt.outer_axis {
        table.push(("outer_axis", s(t.outer_axis.as_str())));
    }
    out.push(Section {
        place: Place::Table(&["turntable"]),
        keys: table,
    });
    let n = &sc.nav;
    let dn = NavSpec::default();
    let mut nav = keys_unless(n, fields::nav_head, (!every_key).then_some(&dn), later);
    nav.extend(keys(n, fields::nav_tail));
    out.push(Section {
        place: Place::Table(&["nav"]),
        keys: nav,
    });
    if let Some(c) = &n.calibration {
        let mut cal = keys(c, fields::calibration_head);
        let v = c.residual_encoder_arcsec.iter().map(|v| f(*v)).collect();
        cal.push(("residual_encoder_arcsec", Value::Array(v)));
        let dc = CalibrationSpec::default();
        cal.extend(keys_unless(
            c,
            fields::calibration_tail,
            (!every_key).then_some(&dc),
            later,
        ));
        out.push(Section {
            place: Place::Table(&["nav", "calibration"]),
            keys: cal,
        });
    }
    // Only a run that aligns itself has the table, so the text (and the run id) of every
    // other scenario is what it was.
    if n.init == Initialisation::SelfAlign {
        out.push(Section {
            place: Place::Table(&["alignment"]),
            keys: keys(&sc.alignment, fields::alignment),
        });
    }
    out.push(Section {
        place: Place::Table(&["output"]),
        keys: vec![("log_rate_hz", f(sc.log_rate_hz))],
    });
    out
}

/// The fully resolved TOML text.
pub(crate) fn to_toml(sc: &Scenario) -> String {
    let mut text = String::from(
        "# Fully resolved sinsrot scenario: every key written, the IMU preset expanded (the\n\
         # [imu.gyro] and [imu.accel] values below are in force; `preset` records their origin).\n",
    );
    for sec in sections(sc, false) {
        match sec.place {
            Place::Root => {}
            Place::Table(path) => text.push_str(&format!("\n[{}]\n", path.join("."))),
            Place::Segment(i) => text.push_str(&format!("\n# segment {i}\n[[segment]]\n")),
        }
        for (k, v) in &sec.keys {
            text.push_str(&format!("{k} = {}\n", fmt_value(v)));
        }
    }
    text
}

/// The scenario as a TOML tree (what a file with [`to_toml`]'s text parses to, or with
/// `minimal_imu` the same without the IMU keys that equal the preset's).
pub(crate) fn to_table(sc: &Scenario, minimal_imu: bool) -> Table {
    table_of(sections(sc, minimal_imu))
}

/// The scenario as a TOML tree with every key in force, also those that [`to_table`] leaves
/// out where they equal their defaults.
pub(crate) fn to_table_every_key(sc: &Scenario) -> Table {
    table_of(sections_with(sc, false, true))
}

fn table_of(sections: Vec<Section>) -> Table {
    let mut root = Table::new();
    let mut segments = Vec::new();
    for sec in sections {
        let mut t = Table::new();
        for (k, v) in sec.keys {
            t.insert(k.to_string(), v);
        }
        match sec.place {
            Place::Root => root.extend(t),
            Place::Segment(_) => segments.push(Value::Table(t)),
            Place::Table(path) => insert_at(&mut root, path, t),
        }
    }
    if !segments.is_empty() {
        root.insert("segment".to_string(), Value::Array(segments));
    }
    root
}

/// Puts `t` at `path` under `root`, creating the parent tables.
fn insert_at(root: &mut Table, path: &[&str], t: Table) {
    let Some((last, parents)) = path.split_last() else {
        return;
    };
    let mut cur = root;
    for p in parents {
        let entry = cur
            .entry(p.to_string())
            .or_insert_with(|| Value::Table(Table::new()));
        if !entry.is_table() {
            *entry = Value::Table(Table::new());
        }
        let Value::Table(next) = entry else {
            return;
        };
        cur = next;
    }
    // The parent (e.g. [imu]) may already hold keys; merge rather than replace.
    match cur.get_mut(*last) {
        Some(Value::Table(existing)) => existing.extend(t),
        _ => {
            cur.insert(last.to_string(), Value::Table(t));
        }
    }
}

/// Flat `(key, value)` pairs in override syntax.
pub(crate) fn parameters(sc: &Scenario) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for sec in sections(sc, false) {
        let prefix = match sec.place {
            Place::Root => String::new(),
            Place::Table(path) => format!("{}.", path.join(".")),
            Place::Segment(i) => format!("segment.{i}."),
        };
        for (k, v) in &sec.keys {
            out.push((format!("{prefix}{k}"), param_value(v)));
        }
    }
    out
}

/// A value for a summary cell that is also a valid override value: numbers in Rust's
/// shortest exact decimal form without exponent (`3600`, `0.1`), words unquoted.
fn param_value(v: &Value) -> String {
    match v {
        // Unquoted only where the text cannot be read as another TOML literal (`true`,
        // `2024` stay quoted so that they come back as strings).
        Value::String(x)
            if !x.is_empty()
                && x.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_.-".contains(c))
                && parse_literal(x).is_none() =>
        {
            x.clone()
        }
        Value::String(x) => string_literal(x),
        Value::Float(x) if x.is_finite() => format!("{x}"),
        Value::Float(x) => float_literal(*x),
        Value::Array(a) => {
            let items: Vec<String> = a.iter().map(param_value).collect();
            format!("[{}]", items.join(", "))
        }
        other => fmt_value(other),
    }
}

/// FNV-1a, 64 bit: a stable hash (the std hasher may change between releases).
pub(super) fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}
