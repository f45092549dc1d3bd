//! Writing a scenario back out: as TOML text, as a TOML tree (for overrides) and as flat
//! `(key, value)` parameters. All three come from one list of sections, so they cannot
//! disagree about a key's name or order.

use super::literal::{float_literal, fmt_value, string_literal};
use super::overrides::parse_literal;
use super::{AccelSpec, CalibrationSpec, GyroSpec, NavSpec, Scenario, TurntableSpec};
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

/// A triad's three-vector error keys and their values, in file order.
type Threes = [(&'static str, [f64; 3]); 7];

/// The keys of a triad's IMU errors, `spec`'s: its three-vectors (`threes`) in file order,
/// then its misalignment; with `skip` = the preset's values, keys equal to them are left out.
fn triad_keys<T>(
    spec: &T,
    skip: Option<&T>,
    threes: fn(&T) -> Threes,
    misalignment: fn(&T) -> [[f64; 2]; 3],
) -> Vec<(&'static str, Value)> {
    let preset = skip.map(threes);
    let mut k: Vec<_> = threes(spec)
        .into_iter()
        .enumerate()
        .filter(|(i, (_, v))| preset.map(|p| p[*i].1) != Some(*v))
        .map(|(_, (name, v))| (name, a3(&v)))
        .collect();
    if skip.map(misalignment) != Some(misalignment(spec)) {
        k.push(("misalignment_arcsec", a32(&misalignment(spec))));
    }
    k
}

/// The gyro three-vector keys, in file order.
fn gyro_threes(g: &GyroSpec) -> Threes {
    [
        ("bias_dph", g.bias_dph),
        ("turn_on_dph", g.turn_on_dph),
        ("markov_sigma_dph", g.markov_sigma_dph),
        ("markov_tau_s", g.markov_tau_s),
        ("arw_dpsh", g.arw_dpsh),
        ("bias_rw_dphpsh", g.bias_rw_dphpsh),
        ("scale_factor_ppm", g.scale_factor_ppm),
    ]
}

/// The accelerometer three-vector keys, in file order.
fn accel_threes(a: &AccelSpec) -> Threes {
    [
        ("bias_ug", a.bias_ug),
        ("turn_on_ug", a.turn_on_ug),
        ("markov_sigma_ug", a.markov_sigma_ug),
        ("markov_tau_s", a.markov_tau_s),
        ("vrw_ugpsHz", a.vrw_ugpshz),
        ("bias_rw_ugpsh", a.bias_rw_ugpsh),
        ("scale_factor_ppm", a.scale_factor_ppm),
    ]
}

/// Every section in file order. With `minimal_imu`, IMU error keys equal to the preset's
/// are left out (see [`Scenario::with_overrides`] for why).
fn sections(sc: &Scenario, minimal_imu: bool) -> Vec<Section> {
    sections_with(sc, minimal_imu, false)
}

/// As [`sections`]; with `every_key`, also the keys written only where they differ from
/// their defaults (for [`Scenario::value_at`], which reports the value in force of any key).
fn sections_with(sc: &Scenario, minimal_imu: bool, every_key: bool) -> Vec<Section> {
    let st = &sc.start;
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
            keys: vec![
                ("lat_deg", f(st.lat_deg)),
                ("lon_deg", f(st.lon_deg)),
                ("height_m", f(st.height_m)),
                ("roll_deg", f(st.roll_deg)),
                ("pitch_deg", f(st.pitch_deg)),
                ("heading_deg", f(st.heading_deg)),
                ("speed_mps", f(st.speed_mps)),
            ],
        },
    ];
    for (i, g) in sc.segments.iter().enumerate() {
        out.push(Section {
            place: Place::Segment(i),
            keys: vec![
                ("duration_s", f(g.duration_s)),
                ("roll_rate_dps", f(g.roll_rate_dps)),
                ("pitch_rate_dps", f(g.pitch_rate_dps)),
                ("heading_rate_dps", f(g.heading_rate_dps)),
                ("accel_mps2", f(g.accel_mps2)),
                ("coordinated_turn", Value::Boolean(g.coordinated_turn)),
            ],
        });
    }
    let preset = sc.imu.preset.values();
    out.push(Section {
        place: Place::Table(&["imu"]),
        keys: vec![
            ("rate_hz", f(sc.imu.rate_hz)),
            ("preset", s(sc.imu.preset.as_str())),
        ],
    });
    out.push(Section {
        place: Place::Table(&["imu", "gyro"]),
        keys: triad_keys(
            &sc.imu.gyro,
            minimal_imu.then_some(&preset.gyro),
            gyro_threes,
            |g| g.misalignment_arcsec,
        ),
    });
    out.push(Section {
        place: Place::Table(&["imu", "accel"]),
        keys: triad_keys(
            &sc.imu.accel,
            minimal_imu.then_some(&preset.accel),
            accel_threes,
            |a| a.misalignment_arcsec,
        ),
    });
    let t = &sc.turntable;
    let mut table = vec![
        ("schedule", s(t.schedule.as_str())),
        ("rate_dps", f(t.rate_dps)),
        ("rate_error_dps", f(t.rate_error_dps)),
        ("amplitude_deg", f(t.amplitude_deg)),
        ("step_deg", f(t.step_deg)),
        ("dwell_s", f(t.dwell_s)),
        ("structure", s(t.structure.as_str())),
    ];
    // Written only where it differs from its default, like `nav.init` below: run ids hash
    // this text.
    if every_key || t.tilted_sensors != TurntableSpec::default().tilted_sensors {
        table.push(("tilted_sensors", s(t.tilted_sensors.as_str())));
    }
    table.extend([
        ("tilt_gs_deg", a3(&t.tilt_gs_deg)),
        ("tilt_sf_deg", a3(&t.tilt_sf_deg)),
        ("fixed_to_body_deg", a3(&t.fixed_to_body_deg)),
        ("encoder_bias_arcsec", f(t.encoder_bias_arcsec)),
        ("encoder_scale_ppm", f(t.encoder_scale_ppm)),
    ]);
    // The outer gimbal's keys came later: written only where they differ from the defaults,
    // so that a single-axis scenario keeps its id.
    let dt = TurntableSpec::default();
    if every_key || t.encoder_resolution_arcsec != dt.encoder_resolution_arcsec {
        table.push(("encoder_resolution_arcsec", f(t.encoder_resolution_arcsec)));
    }
    if every_key || t.outer_tilt_deg != dt.outer_tilt_deg {
        table.push(("outer_tilt_deg", a3(&t.outer_tilt_deg)));
    }
    if every_key || t.outer_rate_error_dps != dt.outer_rate_error_dps {
        table.push(("outer_rate_error_dps", f(t.outer_rate_error_dps)));
    }
    if every_key || t.outer_encoder_bias_arcsec != dt.outer_encoder_bias_arcsec {
        table.push(("outer_encoder_bias_arcsec", f(t.outer_encoder_bias_arcsec)));
    }
    if every_key || t.outer_encoder_scale_ppm != dt.outer_encoder_scale_ppm {
        table.push(("outer_encoder_scale_ppm", f(t.outer_encoder_scale_ppm)));
    }
    if every_key || t.outer_encoder_resolution_arcsec != dt.outer_encoder_resolution_arcsec {
        table.push((
            "outer_encoder_resolution_arcsec",
            f(t.outer_encoder_resolution_arcsec),
        ));
    }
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
    if every_key || t.outer_axis != TurntableSpec::default().outer_axis {
        table.push(("outer_axis", s(t.outer_axis.as_str())));
    }
    out.push(Section {
        place: Place::Table(&["turntable"]),
        keys: table,
    });
    let n = &sc.nav;
    let mut nav = vec![("mode", s(n.mode.as_str()))];
    // Run ids hash this text: the keys that came after the others are written only where they
    // differ from their defaults, so that a scenario without them keeps its id.
    if every_key || n.init != NavSpec::default().init {
        nav.push(("init", s(n.init.as_str())));
    }
    nav.extend([
        ("assumed_geometry", s(n.assumed_geometry.as_str())),
        ("vertical", s(n.vertical.as_str())),
        ("init_att_err_deg", a3(&n.init_att_err_deg)),
        ("init_vel_err_mps", a3(&n.init_vel_err_mps)),
        ("init_pos_err_m", a3(&n.init_pos_err_m)),
    ]);
    out.push(Section {
        place: Place::Table(&["nav"]),
        keys: nav,
    });
    if let Some(c) = &n.calibration {
        out.push(Section {
            place: Place::Table(&["nav", "calibration"]),
            keys: vec![
                ("residual_gs_arcsec", a3(&c.residual_gs_arcsec)),
                ("residual_sf_arcsec", a3(&c.residual_sf_arcsec)),
                (
                    "residual_fixed_to_body_arcsec",
                    a3(&c.residual_fixed_to_body_arcsec),
                ),
                (
                    "residual_encoder_arcsec",
                    Value::Array(c.residual_encoder_arcsec.iter().map(|v| f(*v)).collect()),
                ),
            ],
        });
        let keys = &mut out.last_mut().expect("just pushed").keys;
        let dc = CalibrationSpec::default();
        if every_key || c.residual_outer_tilt_arcsec != dc.residual_outer_tilt_arcsec {
            keys.push((
                "residual_outer_tilt_arcsec",
                a3(&c.residual_outer_tilt_arcsec),
            ));
        }
        if every_key || c.residual_outer_encoder_arcsec != dc.residual_outer_encoder_arcsec {
            keys.push((
                "residual_outer_encoder_arcsec",
                f(c.residual_outer_encoder_arcsec),
            ));
        }
    }
    // Only a run that aligns itself has the table, so the text (and the run id) of every
    // other scenario is what it was.
    if n.init == Initialisation::SelfAlign {
        let a = &sc.alignment;
        let mut keys = vec![
            ("duration_s", f(a.duration_s)),
            ("coarse_s", f(a.coarse_s)),
            ("method", s(a.method.as_str())),
            ("table", s(a.table.as_str())),
        ];
        if let Some(r) = a.rate_dps {
            keys.push(("rate_dps", f(r)));
        }
        keys.extend([
            ("sway_deg", a3(&a.sway_deg)),
            ("sway_period_s", f(a.sway_period_s)),
            ("attitude_sigma_deg", a3(&a.attitude_sigma_deg)),
            ("gyro_bias_sigma_dph", f(a.gyro_bias_sigma_dph)),
            ("accel_bias_sigma_ug", f(a.accel_bias_sigma_ug)),
            ("arw_dpsh", f(a.arw_dpsh)),
            ("vrw_ugpsHz", f(a.vrw_ugpshz)),
            ("zupt_sigma_mps", f(a.zupt_sigma_mps)),
            ("feedback", s(a.feedback.as_str())),
        ]);
        out.push(Section {
            place: Place::Table(&["alignment"]),
            keys,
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
