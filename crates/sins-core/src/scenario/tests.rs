//! Tests of the scenario reader, writer, overrides, error messages and unit conversions.

use super::*;
use crate::table::turntable::Schedule;

const STATIC: &str = include_str!("../../../../scenarios/static.toml");
const LAND: &str = include_str!("../../../../scenarios/land.toml");
const AIR: &str = include_str!("../../../../scenarios/air.toml");

fn parse(text: &str) -> Scenario {
    match Scenario::from_toml_str(text) {
        Ok(s) => s,
        Err(e) => panic!("should parse: {e}\n{text}"),
    }
}

/// The error of `text`, checking that its message is one line and names `key` and `value`.
fn err(text: &str, key: &str, value: &str) -> ScenarioError {
    let e = match Scenario::from_toml_str(text) {
        Ok(_) => panic!("should fail:\n{text}"),
        Err(e) => e,
    };
    check_err(&e, key, value);
    e
}

fn check_err(e: &ScenarioError, key: &str, value: &str) {
    let msg = e.to_string();
    assert!(!msg.contains('\n'), "one line: {msg}");
    assert_eq!(e.key, key, "{msg}");
    assert!(
        msg.contains(&format!("key `{key}`")),
        "names the key: {msg}"
    );
    if !value.is_empty() {
        assert_eq!(e.value.as_deref(), Some(value), "{msg}");
        assert!(msg.contains(value), "names the value: {msg}");
    }
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

// ---------------------------------------------------------------- shipped scenarios

/// The compiled-in scenarios are the repository's files, by their names; an unknown name
/// names the key `motion` and lists the shipped ones.
#[test]
fn shipped_scenarios_are_the_files_by_name() {
    assert_eq!(Shipped::WORDS, ["static", "land", "air"]);
    for (which, text) in Shipped::ALL.into_iter().zip([STATIC, LAND, AIR]) {
        assert_eq!(which.toml(), text);
        assert_eq!(Scenario::shipped(which.as_str()), Ok(parse(text)));
        assert_eq!(which.scenario(), Ok(parse(text)));
    }
    let e = Scenario::shipped("sea").unwrap_err();
    assert_eq!(
        e.to_string(),
        "key `motion`: value sea is not allowed: expected one of the shipped scenarios: \
         static, land, air"
    );
}

#[test]
fn shipped_scenarios_parse_and_convert() {
    for (text, name, speed, height, n_segments) in [
        (STATIC, "static", 0.0, 500.0, 0),
        (LAND, "land", 10.0, 500.0, 0),
        (AIR, "air", 150.0, 5000.0, 11),
    ] {
        let s = parse(text);
        assert_eq!(s.name, name);
        assert_eq!(s.duration_s, 3600.0);
        assert_eq!(s.imu.rate_hz, 50.0);
        assert_eq!(s.imu.preset, Preset::Paper01Dph);
        assert_eq!(s.imu.gyro, Preset::Paper01Dph.values().gyro);
        assert_eq!(s.imu.accel, Preset::Paper01Dph.values().accel);
        assert_eq!(s.turntable.schedule, ScheduleKind::Continuous);
        assert_eq!(s.turntable.tilt_gs_deg, [1.2, 1.3, 1.5]);
        assert_eq!(s.turntable.structure, Structure::Modified);
        assert_eq!(s.nav.mode, FidelityMode::Equivalent);
        assert_eq!((s.start.lat_deg, s.start.lon_deg), (20.0, 110.0));
        assert_eq!(s.start.speed_mps, speed);
        assert_eq!(s.start.height_m, height);
        assert_eq!(s.segments.len(), n_segments);

        let c = s.to_sim_config();
        assert_eq!(c.name, name);
        assert!(close(
            c.trajectory.start.position.lat,
            0.3490658503988659,
            1e-15
        ));
        assert!(close(
            c.trajectory.start.position.lon,
            1.9198621771937625,
            1e-15
        ));
        match c.turntable.schedule {
            Schedule::Continuous { rate_rps } => {
                assert!(close(rate_rps, 0.10471975511965977, 1e-15))
            }
            ref other => panic!("continuous expected, got {other:?}"),
        }
        assert!(close(c.turntable.geometry.tilt_gs[0], 1.2 * DEG, 1e-15));
        // 0.1 °/h on every gyro, 500 µg on every accelerometer.
        for k in 0..3 {
            assert!(close(c.imu.errors.gyro[k].bias, 4.84813681109536e-7, 1e-14));
            assert!(close(c.imu.errors.accel[k].bias, 4.903325e-3, 1e-14));
            assert!(close(
                c.imu.errors.accel[k].markov_sigma,
                4.903325e-3,
                1e-14
            ));
            assert_eq!(c.imu.errors.accel[k].markov_tau_s, 1800.0);
            assert!(close(c.imu.errors.accel[k].scale_factor, 5e-5, 1e-14));
            assert!(close(
                c.imu.errors.accel[k].misalignment[1],
                4.0 * ARCSEC,
                1e-14
            ));
        }
    }
}

/// The state table in the comments of air.toml: pitch, roll and speed are sums of
/// rate × duration (exact); the height is ∫ v sin(pitch) dt, which does not depend on the
/// heading, integrated here by Simpson's rule (error far below the 1 m of the table).
#[test]
fn air_profile_matches_its_comments() {
    let s = parse(AIR);
    // (pitch °, roll °, speed m/s, height m) after each segment, as in the file.
    let table = [
        (0.0, 0.0, 150.0, 5000.0),
        (10.0, 0.0, 150.0, 5052.0),
        (10.0, 0.0, 180.0, 5625.0),
        (10.0, 30.0, 180.0, 5813.0),
        (10.0, 30.0, 180.0, 8782.0),
        (10.0, 0.0, 180.0, 8970.0),
        (0.0, 0.0, 180.0, 9032.0),
        (0.0, 0.0, 150.0, 9032.0),
        (-45.0, 0.0, 150.0, 8025.0),
        (-45.0, 0.0, 150.0, 6965.0),
        (0.0, 0.0, 150.0, 5958.0),
    ];
    assert_eq!(s.segments.len(), table.len());
    let (mut p, mut r, mut v, mut h) = (0.0, 0.0, s.start.speed_mps, s.start.height_m);
    let (mut t, mut h_min, mut h_max) = (0.0, h, h);
    for (g, want) in s.segments.iter().zip(table) {
        let n = 2000;
        let dt = g.duration_s / n as f64;
        let climb =
            |tau: f64| (v + g.accel_mps2 * tau) * ((p + g.pitch_rate_dps * tau) * DEG).sin();
        for k in 0..n {
            let t0 = k as f64 * dt;
            h += dt / 6.0 * (climb(t0) + 4.0 * climb(t0 + dt / 2.0) + climb(t0 + dt));
            h_min = h_min.min(h);
            h_max = h_max.max(h);
        }
        p += g.pitch_rate_dps * g.duration_s;
        r += g.roll_rate_dps * g.duration_s;
        v += g.accel_mps2 * g.duration_s;
        t += g.duration_s;
        assert!(
            (p - want.0).abs() < 1e-12 && (r - want.1).abs() < 1e-12,
            "{t}: {p} {r}"
        );
        assert!((v - want.2).abs() < 1e-12, "{t}: {v}");
        assert!((h - want.3).abs() < 1.0, "{t}: height {h} vs {}", want.3);
        assert!(p.abs() <= 89.0 && v > 0.0);
    }
    assert_eq!(t, 261.0);
    assert!((h_max - 9032.0).abs() < 1.0 && h_min == 5000.0);
}

// ---------------------------------------------------------------- defaults, round trip

#[test]
fn empty_file_gives_every_default() {
    let s = parse("");
    assert_eq!(s, Scenario::default());
    assert_eq!(s.name, "run");
    assert_eq!((s.duration_s, s.seed, s.log_rate_hz), (3600.0, 0, 10.0));
    let st = s.start;
    assert_eq!((st.lat_deg, st.lon_deg, st.height_m), (20.0, 110.0, 500.0));
    assert_eq!(
        (st.roll_deg, st.pitch_deg, st.heading_deg, st.speed_mps),
        (0.0, 0.0, 0.0, 0.0)
    );
    assert!(s.segments.is_empty());
    assert_eq!((s.imu.rate_hz, s.imu.preset), (50.0, Preset::Ideal));
    assert_eq!(s.imu.gyro, Preset::Ideal.values().gyro);
    assert_eq!(s.imu.accel, Preset::Ideal.values().accel);
    assert_eq!(s.imu.gyro.bias_dph, [0.0; 3]);
    let t = s.turntable;
    assert_eq!(
        (t.schedule, t.structure),
        (ScheduleKind::None, Structure::Modified)
    );
    assert_eq!((t.rate_dps, t.rate_error_dps), (6.0, 0.0));
    assert_eq!(
        (t.amplitude_deg, t.step_deg, t.dwell_s),
        (360.0, 180.0, 0.0)
    );
    assert_eq!(
        (t.tilt_gs_deg, t.tilt_sf_deg, t.fixed_to_body_deg),
        ([0.0; 3], [0.0; 3], [0.0; 3])
    );
    assert_eq!((t.encoder_bias_arcsec, t.encoder_scale_ppm), (0.0, 0.0));
    let n = s.nav;
    assert_eq!(n.mode, FidelityMode::Equivalent);
    assert_eq!(n.assumed_geometry, AssumedGeometry::Nominal);
    assert_eq!(n.vertical, VerticalChannel::Fixed);
    assert_eq!(
        (n.init_att_err_deg, n.init_vel_err_mps, n.init_pos_err_m),
        ([0.0; 3], [0.0; 3], [0.0; 3])
    );

    // Segment defaults: only the duration is required.
    let s = parse("[[segment]]\nduration_s = 5");
    assert_eq!(
        s.segments,
        vec![SegmentSpec {
            duration_s: 5.0,
            ..SegmentSpec::default()
        }]
    );

    // Empty sections are the same as absent ones.
    let s = parse("[start]\n[imu]\n[imu.gyro]\n[imu.accel]\n[turntable]\n[nav]\n[output]\n");
    assert_eq!(s, Scenario::default());

    // The engine defaults agree with the file defaults.
    let c = Scenario::default().to_sim_config();
    assert_eq!(c.nav, crate::nav::NavConfig::default());
    assert_eq!(
        c.turntable,
        crate::table::turntable::TurntableConfig::default()
    );
    assert_eq!(c.imu.errors, crate::sensors::sensor::ImuErrors::default());
}

/// A scenario with every key away from its default and awkward floats.
const EVERYTHING: &str = r#"
name = "all-keys_1.x"
duration_s = 123.456
seed = 9223372036854775807
[start]
lat_deg = -33.3
lon_deg = -180
height_m = -1000
roll_deg = 180
pitch_deg = -89
heading_deg = 359.999999
speed_mps = 0.30000000000000004
[[segment]]
duration_s = 0.9
roll_rate_dps = -200
pitch_rate_dps = 1e-7
heading_rate_dps = 3.5
accel_mps2 = 200
[[segment]]
duration_s = 7
coordinated_turn = true
[imu]
rate_hz = 10000
preset = "mems"
[imu.gyro]
bias_dph = [-3600, 0.1, 1e-9]
markov_sigma_dph = [0, 0, 0.5]
markov_tau_s = [0, 0, 1e7]
misalignment_arcsec = [[1, 2], [3, 4], [5, -6]]
[imu.accel]
vrw_ugpsHz = [1, 2, 3]
bias_rw_ugpsh = [0, 0, 1e6]
[turntable]
schedule = "indexed"
rate_dps = -360
rate_error_dps = 1
amplitude_deg = 3600
step_deg = 90
dwell_s = 3600
structure = "traditional"
tilt_gs_deg = [10, -10, 0.001]
tilt_sf_deg = [0.1, 0.2, 0.3]
fixed_to_body_deg = [-0.5, 0, 0.5]
encoder_bias_arcsec = -36000
encoder_scale_ppm = 1e5
outer_tilt_deg = [0.5, -10, 10]
outer_rate_error_dps = -0.5
outer_encoder_bias_arcsec = 36000
outer_encoder_scale_ppm = -1e5
[nav]
mode = "physical"
assumed_geometry = "true"
vertical = "damped"
init_att_err_deg = [0.01, -0.02, 0.5]
init_vel_err_mps = [0.1, 0.2, -100]
init_pos_err_m = [1e5, 0, -3]
[output]
log_rate_hz = 1000
"#;

#[test]
fn to_toml_round_trips() {
    for text in ["", STATIC, LAND, AIR, EVERYTHING] {
        let s = parse(text);
        let out = s.to_toml();
        assert_eq!(parse(&out), s, "round trip of\n{out}");
        // Fully resolved: writing again gives the same text.
        assert_eq!(parse(&out).to_toml(), out);
    }
    let out = parse(STATIC).to_toml();
    // Every key is written, the preset expanded.
    for key in [
        "lat_deg =",
        "bias_dph = [0.1, 0.1, 0.1]",
        "bias_ug = [500.0, 500.0, 500.0]",
        "vrw_ugpsHz = ",
        "misalignment_arcsec = [[4.0, 4.0], [4.0, 4.0], [4.0, 4.0]]",
        "preset = \"paper-0.1dph\"",
        "encoder_scale_ppm =",
        "init_pos_err_m =",
        "log_rate_hz =",
    ] {
        assert!(out.contains(key), "{key} missing in\n{out}");
    }
    let all = parse(EVERYTHING);
    assert_eq!(all.seed, i64::MAX as u64);
    assert_eq!(all.start.speed_mps, 0.1 + 0.2);
    assert_eq!(all.segments[0].pitch_rate_dps, 1e-7);
}

#[cfg(feature = "serde")]
#[test]
fn serde_round_trips_through_json() {
    let s = parse(EVERYTHING);
    let json = serde_json::to_string(&s).unwrap_or_default();
    assert!(
        json.contains("\"vrw_ugpsHz\"") && json.contains("\"preset\":\"mems\""),
        "{json}"
    );
    let back: Scenario = serde_json::from_str(&json).unwrap_or_default();
    assert_eq!(back, s);
    assert!(back.validate().is_ok());
}

#[test]
fn parameters_are_flat_and_reapply_as_overrides() {
    let s = parse(AIR);
    let p = s.parameters();
    let get = |k: &str| p.iter().find(|(a, _)| a == k).map(|(_, v)| v.as_str());
    assert_eq!(get("name"), Some("air"));
    assert_eq!(get("duration_s"), Some("3600"));
    assert_eq!(get("imu.preset"), Some("paper-0.1dph"));
    assert_eq!(get("imu.gyro.bias_dph"), Some("[0.1, 0.1, 0.1]"));
    assert_eq!(get("turntable.tilt_gs_deg"), Some("[1.2, 1.3, 1.5]"));
    assert_eq!(get("segment.1.pitch_rate_dps"), Some("2.5"));
    assert_eq!(get("segment.4.coordinated_turn"), Some("true"));
    assert_eq!(get("nav.mode"), Some("equivalent"));
    assert_eq!(get("output.log_rate_hz"), Some("10"));
    // Every parameter is a valid override and they reproduce the scenario.
    for text in [AIR, EVERYTHING] {
        let s = parse(text);
        let p = s.parameters();
        assert_eq!(Scenario::default().with_overrides(&p).ok(), Some(s.clone()));
        assert_eq!(s.with_overrides(&p).ok(), Some(s));
    }
    // A word that reads as another literal stays quoted.
    let p = parse(EVERYTHING).parameters();
    assert!(p.contains(&("nav.assumed_geometry".to_string(), "\"true\"".to_string())));
}

// ---------------------------------------------------------------- presets

#[test]
fn preset_then_explicit_keys_field_by_field() {
    let s = parse(
        "[imu]\npreset = \"paper-1dph\"\n[imu.gyro]\nbias_dph = [2, 2, -2]\n\
         [imu.accel]\nscale_factor_ppm = [0, 0, 0]\n",
    );
    let p = Preset::Paper1Dph.values();
    assert_eq!(s.imu.gyro.bias_dph, [2.0, 2.0, -2.0]);
    assert_eq!(s.imu.gyro.markov_sigma_dph, p.gyro.markov_sigma_dph);
    assert_eq!(s.imu.accel.scale_factor_ppm, [0.0; 3]);
    assert_eq!(s.imu.accel.bias_ug, [500.0; 3]);
    assert_eq!(s.imu.accel.markov_sigma_ug, [500.0; 3]);
    assert_eq!(s.imu.accel.markov_tau_s, [1800.0; 3]);
    assert_eq!(s.imu.accel.misalignment_arcsec, [[4.0; 2]; 3]);
    // The preset itself is untouched.
    assert_eq!(Preset::Paper1Dph.values().gyro.bias_dph, [1.0; 3]);
    assert_eq!(Preset::Paper1Dph.values().accel.scale_factor_ppm, [50.0; 3]);
    assert_eq!(Preset::Paper1Dph.values(), p);
}

#[test]
fn presets_are_as_documented() {
    let p1 = Preset::Paper1Dph.values();
    let p01 = Preset::Paper01Dph.values();
    assert_eq!(p1.gyro.bias_dph, [1.0; 3]);
    assert_eq!(p01.gyro.bias_dph, [0.1; 3]);
    assert_eq!(p1.accel, p01.accel);
    assert_eq!(p1.gyro.arw_dpsh, [0.0; 3]);
    assert_eq!(p1.accel.vrw_ugpshz, [0.0; 3]);
    assert_eq!(Preset::Navigation.values().gyro.bias_dph, [0.01; 3]);
    assert_eq!(Preset::Tactical.values().accel.bias_ug, [200.0; 3]);
    assert_eq!(Preset::Mems.values().gyro.turn_on_dph, [5.0; 3]);
    for p in Preset::ALL {
        assert_eq!(p.as_str().parse::<Preset>(), Ok(p));
        // Every preset passes the file's own checks (e.g. τ > 0 where σ > 0).
        let text = format!("[imu]\npreset = \"{}\"", p.as_str());
        assert_eq!(parse(&text).imu.gyro, p.values().gyro);
    }
}

/// Whatever the file accepts, the sensor model accepts (its own parameter checks).
#[test]
fn accepted_imu_errors_pass_the_sensor_checks() {
    let mut texts: Vec<String> = Preset::ALL
        .iter()
        .map(|p| format!("[imu]\npreset = \"{}\"", p.as_str()))
        .collect();
    texts.push(EVERYTHING.to_string());
    texts.push(
        "[imu.gyro]\nscale_factor_ppm = [-1e5, 1e5, 0]\nmarkov_sigma_dph = [3600, 0, 0]\n\
         markov_tau_s = [1e7, 0, 0]\n[imu.accel]\nbias_rw_ugpsh = [1e6, 0, 0]"
            .to_string(),
    );
    for text in &texts {
        let c = parse(text).to_sim_config();
        assert_eq!(c.imu.errors.validate(), Ok(()), "{text}");
    }
}

// ---------------------------------------------------------------- overrides

#[test]
fn overrides_nested_indexed_bare_and_arrays() {
    let s = parse(AIR);
    let o = |k: &str, v: &str| match s.with_override(k, v) {
        Ok(x) => x,
        Err(e) => panic!("{k}={v}: {e}"),
    };
    assert_eq!(
        o("imu.gyro.bias_dph", "[0.1,0.2,0.3]").imu.gyro.bias_dph,
        [0.1, 0.2, 0.3]
    );
    assert_eq!(o("segment.2.duration_s", "7").segments[2].duration_s, 7.0);
    assert_eq!(
        o("segment[2].duration_s", "7.5").segments[2].duration_s,
        7.5
    );
    assert_eq!(o("nav.mode", "physical").nav.mode, FidelityMode::Physical);
    assert_eq!(
        o("nav.mode", "\"physical\"").nav.mode,
        FidelityMode::Physical
    );
    assert_eq!(
        o("nav.assumed_geometry", "true").nav.assumed_geometry,
        AssumedGeometry::True
    );
    assert_eq!(o("turntable.rate_dps", "-6").turntable.rate_dps, -6.0);
    assert_eq!(o("name", "air-2").name, "air-2");
    assert_eq!(o("name", "\"2024\"").name, "2024");
    assert_eq!(o("seed", "42").seed, 42);
    // One element of an array the file leaves to the preset.
    let x = o("imu.gyro.bias_dph.2", "0.5");
    assert_eq!(x.imu.gyro.bias_dph, [0.1, 0.1, 0.5]);
    assert_eq!(
        o("imu.accel.misalignment_arcsec[1][0]", "9")
            .imu
            .accel
            .misalignment_arcsec[1],
        [9.0, 4.0]
    );
    // Appending a segment.
    let x = o("segment.11.duration_s", "30");
    assert_eq!(x.segments.len(), 12);
    assert_eq!(
        x.segments[11],
        SegmentSpec {
            duration_s: 30.0,
            ..SegmentSpec::default()
        }
    );
    // A whole section as an inline table.
    let x = o("output", "{ log_rate_hz = 1 }");
    assert_eq!(x.log_rate_hz, 1.0);
    // The original is unchanged.
    assert_eq!(s, parse(AIR));
}

#[test]
fn preset_override_replaces_the_values_the_file_did_not_change() {
    let s = parse("[imu]\npreset = \"paper-1dph\"\n[imu.gyro]\nbias_dph = [2, 2, 2]\n");
    let m = match s.with_override("imu.preset", "mems") {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    };
    let mems = Preset::Mems.values();
    assert_eq!(m.imu.preset, Preset::Mems);
    assert_eq!(m.imu.gyro.bias_dph, [2.0; 3], "the file's own value stays");
    assert_eq!(m.imu.gyro.arw_dpsh, mems.gyro.arw_dpsh);
    assert_eq!(m.imu.accel, mems.accel);
    // In order: a later key wins over the preset switch.
    let pairs = vec![
        ("imu.preset".to_string(), "ideal".to_string()),
        ("imu.accel.bias_ug".to_string(), "[1, 2, 3]".to_string()),
    ];
    let i = s.with_overrides(&pairs);
    assert_eq!(
        i.as_ref().map(|x| x.imu.accel.bias_ug).ok(),
        Some([1.0, 2.0, 3.0])
    );
    assert_eq!(i.map(|x| x.imu.accel.markov_sigma_ug).ok(), Some([0.0; 3]));
}

#[test]
fn override_errors_name_the_key() {
    let s = parse(AIR);
    let e = |k: &str, v: &str| match s.with_override(k, v) {
        Ok(_) => panic!("{k}={v} should fail"),
        Err(e) => e,
    };
    let x = e("imu.gyro.bias_dp", "1");
    check_err(&x, "imu.gyro.bias_dp", "");
    assert_eq!(x.kind, ScenarioErrorKind::UnknownKey);
    assert!(x.to_string().contains("did you mean `bias_dph`"), "{x}");
    check_err(
        &e("segment.3.duration_s", "-1"),
        "segment[3].duration_s",
        "-1",
    );
    check_err(&e("nav.mode", "phys"), "nav.mode", "\"phys\"");
    assert!(e("nav.mode", "phys")
        .to_string()
        .contains("did you mean \"physical\""));
    check_err(
        &e("imu.gyro.bias_dph", "[1, 2]"),
        "imu.gyro.bias_dph",
        "[1, 2]",
    );
    check_err(&e("name", "2024"), "name", "2024");
    check_err(
        &e("turntable.schedule", "none2"),
        "turntable.schedule",
        "\"none2\"",
    );
    for (k, v) in [
        ("segment.12.duration_s", "1"),
        ("name.x", "1"),
        ("imu.0", "1"),
        ("segment.x", "1"),
        ("a..b", "1"),
        ("", "1"),
        ("segment[1", "1"),
    ] {
        let x = e(k, v);
        assert_eq!(x.kind, ScenarioErrorKind::BadPath, "{x}");
        check_err(&x, k, "");
    }
    assert!(e("segment.12.duration_s", "1")
        .to_string()
        .contains("11 appends"));
    // A new segment needs its duration.
    check_err(
        &e("segment.11.pitch_rate_dps", "1"),
        "segment[11].duration_s",
        "",
    );
}

// ---------------------------------------------------------------- error messages

#[test]
fn unknown_keys_are_errors_with_the_allowed_list() {
    let e = err("durations_s = 5", "durations_s", "");
    let m = e.to_string();
    assert!(
        m.contains("allowed keys in the top level: name, duration_s, seed"),
        "{m}"
    );
    assert!(m.contains("did you mean `duration_s`?"), "{m}");

    let e = err("[imu.gyro]\nbias_dp = [0, 0, 0]", "imu.gyro.bias_dp", "");
    let m = e.to_string();
    assert!(m.starts_with("key `imu.gyro.bias_dp`: unknown key; allowed keys in [imu.gyro]: bias_dph, turn_on_dph,"), "{m}");
    assert!(m.contains("did you mean `bias_dph`?"), "{m}");
    // A wrong unit suffix is caught by the stem.
    let m = err(
        "[imu.gyro]\nbias_deg_per_h = [0, 0, 0]",
        "imu.gyro.bias_deg_per_h",
        "",
    )
    .to_string();
    assert!(
        !m.contains("did you mean") || m.contains("`bias_dph`"),
        "{m}"
    );
    let m = err("[start]\nlat_rad = 0.3", "start.lat_rad", "").to_string();
    assert!(m.contains("did you mean `lat_deg`?"), "{m}");

    let e = err(
        "[[segment]]\nduration_s = 1\n[[segment]]\nduration_s = 2\nroll_rate = 1",
        "segment[1].roll_rate",
        "",
    );
    assert!(
        e.to_string()
            .contains("allowed keys in [[segment]]: duration_s, roll_rate_dps"),
        "{e}"
    );
    assert!(
        e.to_string().contains("did you mean `roll_rate_dps`?"),
        "{e}"
    );

    err("[output]\nlog_rate = 1", "output.log_rate", "");
    err("[foo]\nx = 1", "foo", "");
}

#[test]
fn wrong_types_and_lengths() {
    let e = err("duration_s = \"1h\"", "duration_s", "\"1h\"");
    assert_eq!(
        e.to_string(),
        "key `duration_s`: value \"1h\" is a string: expected a finite number in (0, 2592000] s"
    );
    err("seed = 1.5", "seed", "1.5");
    err("seed = -1", "seed", "-1");
    err("name = 7", "name", "7");
    err("[start]\nlat_deg = true", "start.lat_deg", "true");
    err(
        "[[segment]]\nduration_s = 1\ncoordinated_turn = 1",
        "segment[0].coordinated_turn",
        "1",
    );
    err("[nav]\nmode = 1", "nav.mode", "1");
    err("imu = 5", "imu", "5");
    err("[segment]\nduration_s = 1", "segment", "{ duration_s = 1 }");
    err("segment = [1]", "segment[0]", "1");
    err(
        "[start]\nlat_deg = 1979-05-27",
        "start.lat_deg",
        "1979-05-27",
    );

    let e = err(
        "[imu.gyro]\nbias_dph = [0.1, 0.1]",
        "imu.gyro.bias_dph",
        "[0.1, 0.1]",
    );
    assert_eq!(e.kind, ScenarioErrorKind::WrongLength { found: 2 });
    assert!(
        e.to_string()
            .contains("has 2 elements: expected an array of 3 numbers [x, y, z]"),
        "{e}"
    );
    err("[imu.gyro]\nbias_dph = 0.1", "imu.gyro.bias_dph", "0.1");
    err(
        "[imu.gyro]\nbias_dph = [0.1, \"a\", 0]",
        "imu.gyro.bias_dph[1]",
        "\"a\"",
    );
    err(
        "[turntable]\ntilt_gs_deg = [1, 2, 3, 4]",
        "turntable.tilt_gs_deg",
        "[1, 2, 3, 4]",
    );
    // Misalignment: three pairs.
    err(
        "[imu.accel]\nmisalignment_arcsec = [1, 2, 3]",
        "imu.accel.misalignment_arcsec[0]",
        "1",
    );
    let e = err(
        "[imu.accel]\nmisalignment_arcsec = [[1, 2], [3], [5, 6]]",
        "imu.accel.misalignment_arcsec[1]",
        "[3]",
    );
    assert!(e.to_string().contains("a pair [yz, yx]"), "{e}");
    err(
        "[imu.accel]\nmisalignment_arcsec = [[1, 2], [3, 4], [5, 1e9]]",
        "imu.accel.misalignment_arcsec[2][1]",
        "1000000000.0",
    );
}

#[test]
fn non_finite_and_out_of_range_numbers() {
    let e = err(
        "[imu.gyro]\nbias_dph = [0, 0, -inf]",
        "imu.gyro.bias_dph[2]",
        "-inf",
    );
    assert_eq!(
        e.to_string(),
        "key `imu.gyro.bias_dph[2]`: value -inf is not allowed: expected a finite number in [-3600, 3600] °/h"
    );
    err(
        "[turntable]\nouter_tilt_deg = [0, 10.5, 0]",
        "turntable.outer_tilt_deg[1]",
        "10.5",
    );
    err(
        "[turntable]\nouter_rate_error_dps = 2",
        "turntable.outer_rate_error_dps",
        "2",
    );
    err(
        "[turntable]\nouter_encoder_scale_ppm = 2e5",
        "turntable.outer_encoder_scale_ppm",
        "200000.0",
    );
    err(
        "[nav]\nassumed_geometry = \"calibrated\"\n[nav.calibration]\nresidual_outer_encoder_arcsec = 4000",
        "nav.calibration.residual_outer_encoder_arcsec",
        "4000",
    );
    err("duration_s = nan", "duration_s", "nan");
    err("duration_s = inf", "duration_s", "inf");
    err("[start]\nheight_m = +inf", "start.height_m", "inf");
    err("duration_s = 0", "duration_s", "0");
    err("duration_s = 2592001", "duration_s", "2592001");
    err("[start]\nlat_deg = 89.5", "start.lat_deg", "89.5");
    err("[start]\nroll_deg = -180", "start.roll_deg", "-180");
    err("[start]\nheading_deg = 360", "start.heading_deg", "360");
    err("[start]\nspeed_mps = -1", "start.speed_mps", "-1");
    err("[imu]\nrate_hz = 0.5", "imu.rate_hz", "0.5");
    err(
        "[imu.gyro]\narw_dpsh = [0, -0.1, 0]",
        "imu.gyro.arw_dpsh[1]",
        "-0.1",
    );
    err(
        "[imu.accel]\nvrw_ugpsHz = [0, 0, 1e6]",
        "imu.accel.vrw_ugpsHz[2]",
        "1000000.0",
    );
    err(
        "[turntable]\nrate_error_dps = 1.5",
        "turntable.rate_error_dps",
        "1.5",
    );
    err(
        "[turntable]\ntilt_sf_deg = [0, 11, 0]",
        "turntable.tilt_sf_deg[1]",
        "11",
    );
    err(
        "[nav]\ninit_pos_err_m = [0, 0, 1e6]",
        "nav.init_pos_err_m[2]",
        "1000000.0",
    );
    err("[output]\nlog_rate_hz = 0", "output.log_rate_hz", "0");
    err("[[segment]]\nduration_s = 0", "segment[0].duration_s", "0");
    err(
        "[[segment]]\nduration_s = 1\nroll_rate_dps = 201",
        "segment[0].roll_rate_dps",
        "201",
    );
    err("name = \"\"", "name", "\"\"");
    err("name = \"a b\"", "name", "\"a b\"");
    err("name = \"..\"", "name", "\"..\"");
    err(
        &format!("name = \"{}\"", "x".repeat(65)),
        "name",
        &format!("\"{}\"", "x".repeat(65)),
    );
}

/// Every word of every word-valued setting reads back to its value, the words of one
/// setting are distinct, and an unknown word's error lists them (the parser's messages,
/// below, quote them as the file does).
#[test]
fn every_word_reads_back() {
    use crate::model::words::{parse as word, Word};
    fn check<T: Word + PartialEq + core::fmt::Debug + core::fmt::Display>() {
        assert_eq!(T::ALL.len(), T::WORDS.len());
        for (&v, &w) in T::ALL.iter().zip(T::WORDS) {
            assert_eq!((v.word(), v.to_string()), (w, w.to_string()));
            assert_eq!(word::<T>(w), Ok(v));
        }
        for (i, w) in T::WORDS.iter().enumerate() {
            assert!(!T::WORDS[..i].contains(w), "{w} twice");
        }
        let e = word::<T>("no such word").unwrap_err();
        assert_eq!(e.allowed, T::WORDS);
        assert!(e.to_string().contains(&T::WORDS.join(", ")), "{e}");
    }
    check::<FidelityMode>();
    check::<VerticalChannel>();
    check::<Structure>();
    check::<AssumedGeometry>();
    check::<crate::nav::Initialisation>();
    check::<ScheduleKind>();
    check::<Preset>();
    check::<Shipped>();
    assert_eq!(
        "fast".parse::<FidelityMode>().unwrap_err().to_string(),
        "\"fast\" is not allowed: expected one of the fidelity modes: equivalent, physical"
    );
}

#[test]
fn unknown_words_list_the_allowed_ones() {
    let e = err(
        "[turntable]\nschedule = \"spin\"",
        "turntable.schedule",
        "\"spin\"",
    );
    assert!(
        e.to_string()
            .ends_with("expected one of \"none\", \"continuous\", \"reciprocating\", \"indexed\""),
        "{e}"
    );
    let e = err(
        "[imu]\npreset = \"paper-0.1\"",
        "imu.preset",
        "\"paper-0.1\"",
    );
    assert!(
        e.to_string().contains("\"paper-0.1dph\"") && e.to_string().contains("did you mean"),
        "{e}"
    );
    let e = err("[nav]\nvertical = \"Fixed\"", "nav.vertical", "\"Fixed\"");
    assert!(e.to_string().contains("did you mean \"fixed\""), "{e}");
    err(
        "[turntable]\nstructure = \"modern\"",
        "turntable.structure",
        "\"modern\"",
    );
    err(
        "[nav]\nassumed_geometry = false",
        "nav.assumed_geometry",
        "false",
    );
}

#[test]
fn inconsistent_combinations() {
    let e = err("[[segment]]\nduration_s = 1\n[[segment]]\nduration_s = 10\nheading_rate_dps = 3\ncoordinated_turn = true",
        "segment[1].heading_rate_dps", "3");
    assert!(e.to_string().contains("coordinated_turn = true"), "{e}");
    let e = err(
        "[[segment]]\nduration_s = 10\nroll_rate_dps = 3\ncoordinated_turn = true",
        "segment[0].coordinated_turn",
        "true",
    );
    assert!(e.to_string().contains("speed > 0"), "{e}");
    // Speed reaching zero during the turn.
    err("[start]\nspeed_mps = 10\n[[segment]]\nduration_s = 10\naccel_mps2 = -1\ncoordinated_turn = true",
        "segment[0].coordinated_turn", "true");
    // Roll beyond 89° in a turn.
    err("[start]\nspeed_mps = 100\n[[segment]]\nduration_s = 10\nroll_rate_dps = 9\ncoordinated_turn = true",
        "segment[0].coordinated_turn", "true");
    // Pitch beyond 89° along the segments; speed below zero.
    let e = err("[[segment]]\nduration_s = 10\npitch_rate_dps = 5\n[[segment]]\nduration_s = 10\npitch_rate_dps = 5",
        "segment[1].pitch_rate_dps", "5");
    assert!(e.to_string().contains("from 50.0000° to 100.0000°"), "{e}");
    err(
        "[start]\nspeed_mps = 10\n[[segment]]\nduration_s = 11\naccel_mps2 = -1",
        "segment[0].accel_mps2",
        "-1",
    );
    // Stopping exactly is fine.
    parse("[start]\nspeed_mps = 10\n[[segment]]\nduration_s = 10\naccel_mps2 = -1");
    // Turntable.
    let e = err(
        "[turntable]\nschedule = \"continuous\"\nrate_dps = 0",
        "turntable.rate_dps",
        "0",
    );
    assert!(e.to_string().contains("non-zero"), "{e}");
    err(
        "[turntable]\nschedule = \"indexed\"\nrate_dps = 0.0",
        "turntable.rate_dps",
        "0.0",
    );
    err(
        "[turntable]\nschedule = \"reciprocating\"\nrate_dps = -6",
        "turntable.rate_dps",
        "-6",
    );
    err(
        "[turntable]\nschedule = \"reciprocating\"\namplitude_deg = 0",
        "turntable.amplitude_deg",
        "0",
    );
    err(
        "[turntable]\nschedule = \"continuous\"\nrate_dps = 0.5\nrate_error_dps = -0.5",
        "turntable.rate_error_dps",
        "-0.5",
    );
    // A table that does not turn may have rate 0.
    parse("[turntable]\nschedule = \"none\"\nrate_dps = 0");
    // Markov τ where σ > 0 (τ from the file, or from the preset's 0).
    let e = err(
        "[imu.gyro]\nmarkov_sigma_dph = [0, 0.5, 0]",
        "imu.gyro.markov_tau_s[1]",
        "0.0",
    );
    assert!(e.to_string().contains("markov_sigma_dph[1] = 0.5"), "{e}");
    err(
        "[imu.accel]\nmarkov_sigma_ug = [5, 5, 5]\nmarkov_tau_s = [1, 1, 0]",
        "imu.accel.markov_tau_s[2]",
        "0",
    );
    parse("[imu.accel]\nmarkov_sigma_ug = [5, 5, 0]\nmarkov_tau_s = [1, 1, 0]");
    // Logging faster than the IMU.
    err(
        "[imu]\nrate_hz = 20\n[output]\nlog_rate_hz = 50",
        "output.log_rate_hz",
        "50",
    );
}

#[test]
fn missing_segment_duration() {
    let e = err(
        "[[segment]]\nduration_s = 1\n[[segment]]\npitch_rate_dps = 1",
        "segment[1].duration_s",
        "",
    );
    assert_eq!(e.kind, ScenarioErrorKind::Missing);
    assert!(e.to_string().contains("every [[segment]] needs one"), "{e}");
}

#[test]
fn syntax_errors_have_line_and_column() {
    let e = match Scenario::from_toml_str("name = \"a\"\n[start]\nlat_deg = = 3\n") {
        Err(e) => e,
        Ok(_) => panic!("should fail"),
    };
    let m = e.to_string();
    assert!(
        matches!(e.kind, ScenarioErrorKind::Syntax { line: 3, .. }),
        "{m}"
    );
    assert!(m.starts_with("TOML syntax error at line 3, column "), "{m}");
    assert!(!m.contains('\n'), "{m}");
    // Duplicate keys and tables are TOML errors too.
    for text in [
        "a = 1\na = 2",
        "[start]\n[start]",
        "x = [1, 2",
        "é = 1\n\"\n",
    ] {
        let e = Scenario::from_toml_str(text).err();
        assert!(
            matches!(
                e.as_ref().map(|e| &e.kind),
                Some(ScenarioErrorKind::Syntax { .. })
            ),
            "{text}: {e:?}"
        );
        assert!(!e.map(|e| e.to_string()).unwrap_or_default().contains('\n'));
    }
}

#[test]
fn file_errors_name_the_path() {
    let missing = std::path::Path::new("/nonexistent/dir/air.toml");
    let e = Scenario::from_file(missing).err();
    let m = e.as_ref().map(|e| e.to_string()).unwrap_or_default();
    assert!(
        m.starts_with("cannot read scenario file `/nonexistent/dir/air.toml`: "),
        "{m}"
    );
    assert!(m.contains("No such file") || m.contains("os error"), "{m}");
    assert_eq!(e.map(|e| e.kind), Some(ScenarioErrorKind::Io));

    let dir = std::env::temp_dir().join(format!("sinsrot-scenario-test-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let bad = dir.join("bad.toml");
    let _ = std::fs::write(&bad, "[nav]\nmode = \"exact\"\n");
    let m = Scenario::from_file(&bad)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(
        m.starts_with(&format!(
            "{}: key `nav.mode`: value \"exact\"",
            bad.display()
        )),
        "{m}"
    );
    let good = dir.join("air.toml");
    let _ = std::fs::write(&good, AIR);
    assert_eq!(Scenario::from_file(&good).ok(), Some(parse(AIR)));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Truncating and mangling a real file anywhere never panics, and every error is one line.
#[test]
fn no_panic_on_mangled_input() {
    let mut count = 0;
    for (i, c) in AIR.char_indices() {
        // The file cut at i, and the file without its i-th character.
        let dropped = format!("{}{}", &AIR[..i], &AIR[i + c.len_utf8()..]);
        for text in [&AIR[..i], dropped.as_str()] {
            if let Err(e) = Scenario::from_toml_str(text) {
                assert!(!e.to_string().contains('\n'), "{e}");
                count += 1;
            }
        }
    }
    assert!(count > 100);
    let s = parse(AIR);
    for v in [
        "", "[", "]", "{", "\"", "nan", "-inf", "1e999", "[[]]", "{a=1}", "\u{0}",
    ] {
        for k in [
            "name",
            "segment",
            "segment.0",
            "imu.gyro.bias_dph.1",
            "nav",
            "imu.gyro.misalignment_arcsec.2.1",
        ] {
            if let Err(e) = s.with_override(k, v) {
                assert!(!e.to_string().contains('\n'), "{e}");
            }
        }
    }
}

#[test]
fn validate_checks_hand_built_scenarios() {
    let mut s = Scenario::default();
    assert!(s.validate().is_ok());
    s.imu.gyro.bias_dph[2] = f64::NEG_INFINITY;
    let e = s.validate().err();
    assert_eq!(
        e.as_ref().map(|e| e.key.as_str()),
        Some("imu.gyro.bias_dph[2]")
    );
    assert_eq!(e.and_then(|e| e.value), Some("-inf".to_string()));
    let s = Scenario {
        seed: u64::MAX,
        ..Scenario::default()
    };
    let m = s
        .validate()
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert_eq!(
        m,
        "key `seed`: value 18446744073709551615 is not allowed: expected an integer in \
         [0, 9223372036854775807]"
    );
    // Appending the first segment of a scenario without any.
    let s = Scenario::default().with_override("segment.0.duration_s", "5");
    assert_eq!(s.map(|s| s.segments.len()).ok(), Some(1));
}

// ---------------------------------------------------------------- unit conversions

#[test]
fn unit_conversions_into_si() {
    let s = parse(
        r#"
        [start]
        lat_deg = 45
        heading_deg = 90
        [[segment]]
        duration_s = 2
        heading_rate_dps = 1
        [imu.gyro]
        bias_dph = [1, 0, 0]
        turn_on_dph = [0, 1, 0]
        markov_sigma_dph = [0, 0, 1]
        markov_tau_s = [0, 0, 100]
        arw_dpsh = [1, 0, 0]
        bias_rw_dphpsh = [1, 0, 0]
        scale_factor_ppm = [1, 0, 0]
        misalignment_arcsec = [[1, 2], [3, 4], [5, 6]]
        [imu.accel]
        bias_ug = [1, 0, 0]
        vrw_ugpsHz = [1, 0, 0]
        bias_rw_ugpsh = [1, 0, 0]
        scale_factor_ppm = [0, 0, 1]
        misalignment_arcsec = [[0, 0], [0, 3600], [0, 0]]
        [turntable]
        schedule = "reciprocating"
        rate_dps = 6
        rate_error_dps = 0.01
        amplitude_deg = 180
        tilt_sf_deg = [0, 1, 0]
        encoder_bias_arcsec = 1
        encoder_scale_ppm = 1
        [nav]
        init_att_err_deg = [0, 0, 1]
        init_vel_err_mps = [0.1, 0, 0]
        init_pos_err_m = [0, 0, 3]
        "#,
    );
    let c = s.to_sim_config();
    let rel = 1e-14;
    // Hand-computed: π/180 = 0.017453292519943295 rad; 1 °/h = π/180/3600 rad/s.
    let dph = 4.84813681109536e-6;
    let g = &c.imu.errors.gyro;
    assert!(close(g[0].bias, dph, rel));
    assert!(close(g[1].turn_on_sigma, dph, rel));
    assert!(close(g[2].markov_sigma, dph, rel));
    assert_eq!(g[2].markov_tau_s, 100.0);
    // 1 °/√h = (π/180) rad / 60 √s.
    assert!(close(g[0].white_density, 2.908882086657216e-4, rel));
    // 1 °/h/√h = 4.84813681109536e-6 / 60 rad/s/√s.
    assert!(close(g[0].bias_rw, 8.080228018492267e-8, rel));
    assert!(close(g[0].scale_factor, 1e-6, rel));
    // Misalignment pairs: sensor k towards (k+1)%3, then (k+2)%3; 1″ = 4.84813681109536e-6 rad.
    assert!(close(g[0].misalignment[0], 4.84813681109536e-6, rel));
    assert!(close(g[1].misalignment[0], 3.0 * 4.84813681109536e-6, rel));
    assert!(close(g[1].misalignment[1], 4.0 * 4.84813681109536e-6, rel));
    assert!(close(g[2].misalignment[1], 6.0 * 4.84813681109536e-6, rel));
    let a = &c.imu.errors.accel;
    assert!(close(a[0].bias, 9.80665e-6, rel));
    // 1 µg/√Hz = 9.80665e-6 m/s²/√Hz = 9.80665e-6 m/s/√s.
    assert!(close(a[0].white_density, 9.80665e-6, rel));
    // 1 µg/√h = 9.80665e-6 / 60 m/s²/√s.
    assert!(close(a[0].bias_rw, 1.6344416666666667e-7, rel));
    assert!(close(a[2].scale_factor, 1e-6, rel));
    assert!(close(
        a[1].misalignment[1],
        0.017453292519943295 / 3600.0 * 3600.0,
        rel
    ));
    let tr = &c.trajectory;
    assert!(close(
        tr.start.position.lat,
        core::f64::consts::FRAC_PI_4,
        rel
    ));
    assert!(close(
        tr.start.attitude.heading,
        core::f64::consts::FRAC_PI_2,
        rel
    ));
    assert!(close(
        tr.segments[0].heading_rate_rps,
        0.017453292519943295,
        rel
    ));
    assert_eq!(tr.segments[0].duration_s, 2.0);
    let t = &c.turntable;
    match t.schedule {
        Schedule::Reciprocating {
            rate_rps,
            amplitude_rad,
        } => {
            assert!(close(rate_rps, 0.10471975511965977, rel));
            assert!(close(amplitude_rad, core::f64::consts::PI, rel));
        }
        ref other => panic!("reciprocating expected, got {other:?}"),
    }
    assert!(close(t.rate_error_rps, 1.7453292519943296e-4, rel));
    assert!(close(t.geometry.tilt_sf[1], 0.017453292519943295, rel));
    assert!(close(t.encoder.bias_rad, 4.84813681109536e-6, rel));
    assert!(close(t.encoder.scale_factor, 1e-6, rel));
    assert_eq!(t.assumed, AssumedGeometry::Nominal);
    let n = &c.nav.initial_errors;
    assert!(close(n.attitude_rad[2], 0.017453292519943295, rel));
    assert_eq!(n.velocity_mps, [0.1, 0.0, 0.0]);
    assert_eq!(n.position_m, [0.0, 0.0, 3.0]);

    // Indexed schedule.
    let s =
        parse("[turntable]\nschedule = \"indexed\"\nrate_dps = -10\nstep_deg = 90\ndwell_s = 5");
    match s.to_sim_config().turntable.schedule {
        Schedule::Indexed {
            rate_rps,
            step_rad,
            dwell_s,
        } => {
            assert!(close(rate_rps, -0.17453292519943295, rel));
            assert!(close(step_rad, core::f64::consts::FRAC_PI_2, rel));
            assert_eq!(dwell_s, 5.0);
        }
        ref other => panic!("indexed expected, got {other:?}"),
    }
    assert_eq!(
        Scenario::default().to_sim_config().turntable.schedule,
        Schedule::None
    );
}

/// The value in force of any key, also of one the writer leaves out at its default
/// (`nav.init`): a number as a number, a word as the word, an array as its TOML literal.
#[test]
fn value_at_reports_the_value_in_force() {
    let s = Shipped::Static.scenario().unwrap();
    assert_eq!(s.value_at("duration_s"), Ok(KeyValue::Number(3600.0)));
    assert_eq!(s.value_at("nav.init"), Ok(KeyValue::Text("aligned".into())));
    assert_eq!(
        s.value_at("nav.mode"),
        Ok(KeyValue::Text("equivalent".into()))
    );
    assert_eq!(
        s.value_at("turntable.tilt_gs_deg"),
        Ok(KeyValue::Text("[1.2, 1.3, 1.5]".into()))
    );
    assert_eq!(
        s.value_at("turntable.tilt_gs_deg.2"),
        Ok(KeyValue::Number(1.5))
    );
    let e = s.value_at("turntable.rate_dpz").unwrap_err().to_string();
    assert!(e.contains("turntable.rate_dpz"), "{e}");
    assert_eq!(
        canonical_key("segment.2.duration_s").as_deref(),
        Ok("segment[2].duration_s")
    );
}

/// `turntable.tilted_sensors`: "all" by default and then left out of the resolved text (so
/// that the run ids of scenarios without it stay what they were), "gyros" written, read
/// back and carried into the engine, reported by `value_at` either way, and a bad word an
/// error naming the key, the value and the allowed words.
#[test]
fn tilted_sensors_reads_writes_and_converts() {
    use crate::model::words::{parse as word, Word};
    use crate::table::turntable::TiltedSensors;
    assert_eq!(TiltedSensors::WORDS, ["all", "gyros"]);
    assert_eq!(word::<TiltedSensors>("gyros"), Ok(TiltedSensors::Gyros));
    assert_eq!(
        <TiltedSensors as Word>::ALL,
        [TiltedSensors::All, TiltedSensors::Gyros]
    );
    let land = parse(LAND);
    assert_eq!(land.turntable.tilted_sensors, TiltedSensors::All);
    assert!(!land.to_toml().contains("tilted_sensors"));
    assert_eq!(
        land.value_at("turntable.tilted_sensors"),
        Ok(KeyValue::Text("all".into()))
    );
    // Written explicitly at its default, it is the same scenario (and so the same run id).
    let explicit = land
        .with_override("turntable.tilted_sensors", "all")
        .unwrap();
    assert_eq!(explicit.to_toml(), land.to_toml());
    let gyros = land
        .with_override("turntable.tilted_sensors", "gyros")
        .unwrap();
    assert_eq!(gyros.turntable.tilted_sensors, TiltedSensors::Gyros);
    let text = gyros.to_toml();
    assert!(text.contains("tilted_sensors = \"gyros\"\n"), "{text}");
    assert_eq!(parse(&text), gyros);
    assert_ne!(text, land.to_toml());
    assert_eq!(
        gyros.to_sim_config().turntable.tilted_sensors,
        TiltedSensors::Gyros
    );
    assert_eq!(
        land.to_sim_config().turntable.tilted_sensors,
        TiltedSensors::All
    );
    let e = err(
        "[turntable]\ntilted_sensors = \"accels\"",
        "turntable.tilted_sensors",
        "\"accels\"",
    );
    let msg = e.to_string();
    assert!(
        msg.contains("\"all\"") && msg.contains("\"gyros\""),
        "{msg}"
    );
    err(
        "[turntable]\ntilted_sensors = true",
        "turntable.tilted_sensors",
        "true",
    );
}

// ---------------------------------------------------------------- schemes

/// `turntable.scheme`, `[[turntable.steps]]`, `max_accel_dps2` and `outer_axis` are read,
/// resolved into the scheme of `TurntableConfig`, and written back so that they parse to the
/// same scenario.
#[test]
fn schemes_are_read_resolved_and_written_back() {
    use crate::table::scheme::{preset, Drive, OuterAxis, Scheme, SchemePreset, Step};
    let s = parse(
        "[turntable]\nscheme = \"16-position\"\nstructure = \"traditional\"\nouter_axis = \"x\"",
    );
    assert_eq!(s.turntable.scheme, Some(SchemePreset::SixteenPosition));
    let c = s.to_sim_config();
    assert_eq!(
        c.turntable.scheme,
        Some(preset(SchemePreset::SixteenPosition, OuterAxis::X))
    );
    assert_eq!(c.turntable.outer_axis, OuterAxis::X);
    assert_eq!(c.turntable.max_accel_rps2, f64::INFINITY);
    assert_eq!(c.turntable.schedule, Schedule::None);
    assert_eq!(parse(&s.to_toml()), s);
    let text = "[turntable]\nmax_accel_dps2 = 2.5\n\
                [[turntable.steps]]\naxis = \"inner\"\nangle_deg = 90\nrate_dps = 6\ndwell_after_s = 5\n\
                [[turntable.steps]]\naxis = \"inner\"\nangle_deg = -90\nduration_s = 20\ndwell_before_s = 1.5\n";
    let s = parse(text);
    let c = s.to_sim_config();
    assert_eq!(
        c.turntable.scheme,
        Some(Scheme::Steps(vec![
            Step {
                dwell_after_s: 5.0,
                ..Step::at_rate(GimbalAxis::Inner, 90.0 * DEG, 6.0 * DEG)
            },
            Step {
                axis: GimbalAxis::Inner,
                angle_rad: -90.0 * DEG,
                drive: Drive::Duration(20.0),
                dwell_before_s: 1.5,
                dwell_after_s: 0.0,
            },
        ]))
    );
    assert_eq!(c.turntable.max_accel_rps2, 2.5 * DEG);
    assert_eq!(s.turntable.scheme_label(), "custom");
    assert_eq!(parse(&s.to_toml()), s);
    // Overrides reach the steps (what `--scheme-file` and sweeps use).
    let o = s
        .with_override("turntable.steps[1].duration_s", "30")
        .unwrap();
    assert_eq!(o.turntable.steps[1].duration_s, Some(30.0));
    // A scenario without scheme keys writes none of them: run ids stay as they were.
    assert!(!parse(STATIC).to_toml().contains("scheme"));
}

/// A single-axis scheme with unbounded acceleration that is a continuous, reciprocating or
/// indexed motion becomes that schedule (so today's engine runs it exactly as the schedule);
/// any other scheme keeps `Schedule::None` (and `limits::check_simulable` refuses it).
#[test]
fn simple_single_axis_schemes_become_their_schedules() {
    let pairs = [
        ("scheme = \"continuous\"", "schedule = \"continuous\""),
        ("scheme = \"reciprocating\"", "schedule = \"reciprocating\""),
        ("scheme = \"indexed\"", "schedule = \"indexed\""),
    ];
    for (a, b) in pairs {
        let sa = parse(&format!("[turntable]\n{a}")).to_sim_config();
        let sb = parse(&format!("[turntable]\n{b}")).to_sim_config();
        assert_eq!(sa.turntable.schedule, sb.turntable.schedule, "{a}");
        assert_ne!(sa.turntable.schedule, Schedule::None);
    }
    for text in [
        "[turntable]\nscheme = \"4-stage\"",
        "[turntable]\nscheme = \"8-position\"\nstructure = \"traditional\"",
        "[turntable]\nscheme = \"continuous\"\nmax_accel_dps2 = 1",
    ] {
        assert_eq!(
            parse(text).to_sim_config().turntable.schedule,
            Schedule::None,
            "{text}"
        );
    }
}

/// Bad scheme input: one line naming the key, the value and what is allowed.
#[test]
fn bad_schemes_name_their_key() {
    let step = |body: &str| format!("[[turntable.steps]]\n{body}\n");
    let ok = "axis = \"inner\"\nangle_deg = 180\nrate_dps = 6";
    // Zero angle.
    let e = err(
        &step("axis = \"inner\"\nangle_deg = 0\nrate_dps = 6"),
        "turntable.steps[0].angle_deg",
        "0",
    );
    assert!(e.to_string().contains("non-zero"), "{e}");
    // Negative dwell.
    let e = err(
        &step(&format!("{ok}\ndwell_after_s = -1")),
        "turntable.steps[0].dwell_after_s",
        "-1",
    );
    assert!(e.to_string().contains("[0, 86400] s"), "{e}");
    // Unknown axis.
    let e = err(
        &step("axis = \"middle\"\nangle_deg = 180\nrate_dps = 6"),
        "turntable.steps[0].axis",
        "\"middle\"",
    );
    assert!(e.to_string().contains("\"inner\", \"outer\""), "{e}");
    // Missing axis; rate and duration both or neither.
    err(
        &step("angle_deg = 180\nrate_dps = 6"),
        "turntable.steps[0].axis",
        "",
    );
    err(
        &step("axis = \"inner\"\nangle_deg = 180"),
        "turntable.steps[0].rate_dps",
        "",
    );
    err(
        &step(&format!("{ok}\nduration_s = 3")),
        "turntable.steps[0].rate_dps",
        "6",
    );
    // A rate beyond the table's limit, a duration that would need one, an acceleration
    // beyond its limit, a duration too short at the acceleration limit.
    let e = err(
        &step("axis = \"inner\"\nangle_deg = 180\nrate_dps = 400"),
        "turntable.steps[0].rate_dps",
        "400",
    );
    assert!(e.to_string().contains("(0, 360] °/s"), "{e}");
    let e = err(
        &step("axis = \"inner\"\nangle_deg = 180\nduration_s = 0.25"),
        "turntable.steps[0].duration_s",
        "0.25",
    );
    assert!(e.to_string().contains("within 360 °/s"), "{e}");
    let e = err(
        &format!("[turntable]\nmax_accel_dps2 = 5000\n{}", step(ok)),
        "turntable.max_accel_dps2",
        "5000",
    );
    assert!(e.to_string().contains("(0, 1000] °/s²"), "{e}");
    let e = err(
        &format!(
            "[turntable]\nmax_accel_dps2 = 1\n{}",
            step("axis = \"inner\"\nangle_deg = 180\nduration_s = 20")
        ),
        "turntable.steps[0].duration_s",
        "20",
    );
    assert!(e.to_string().contains("at least 26.832816 s"), "{e}");
    // An outer-axis step on the single-axis (modified) structure; the same preset.
    let e = err(
        &step("axis = \"outer\"\nangle_deg = 180\nrate_dps = 6"),
        "turntable.steps[0].axis",
        "\"outer\"",
    );
    assert!(e.to_string().contains("structure = \"traditional\""), "{e}");
    err(
        "[turntable]\nscheme = \"8-position\"",
        "turntable.scheme",
        "\"8-position\"",
    );
    assert!(Scenario::from_toml_str(&format!(
        "[turntable]\nstructure = \"traditional\"\n{}",
        step("axis = \"outer\"\nangle_deg = 180\nrate_dps = 6")
    ))
    .is_ok());
    // An empty step list; an unknown preset; scheme with schedule; scheme with steps.
    err("[turntable]\nsteps = []", "turntable.steps", "[]");
    let e = err(
        "[turntable]\nscheme = \"4-stages\"",
        "turntable.scheme",
        "\"4-stages\"",
    );
    assert!(e.to_string().contains("did you mean \"4-stage\""), "{e}");
    let e = err(
        "[turntable]\nschedule = \"continuous\"\nscheme = \"4-stage\"",
        "turntable.schedule",
        "\"continuous\"",
    );
    assert!(e.to_string().contains("\"none\""), "{e}");
    err(
        &format!("[turntable]\nscheme = \"4-stage\"\n{}", step(ok)),
        "turntable.steps",
        "",
    );
    // An unknown key in a step; a bad outer axis.
    err(
        &step(&format!("{ok}\nangle_dps = 3")),
        "turntable.steps[0].angle_dps",
        "",
    );
    err(
        "[turntable]\nouter_axis = \"z\"",
        "turntable.outer_axis",
        "\"z\"",
    );
}

/// Every preset, a bounded acceleration and a schedule on an accelerating table are
/// simulable: the engine drives both axes and accelerating profiles.
#[test]
fn every_scheme_is_simulable() {
    use crate::limits::checked_steps;
    let sc = |t: &str| Scenario::from_toml_str(&format!("[turntable]\n{t}")).unwrap();
    for p in crate::table::scheme::SchemePreset::ALL {
        let text = format!("scheme = \"{p}\"\nstructure = \"traditional\"\nmax_accel_dps2 = 2");
        assert!(checked_steps(&sc(&text)).is_ok(), "{text}");
    }
    assert!(checked_steps(&sc("schedule = \"continuous\"\nmax_accel_dps2 = 2")).is_ok());
}

/// Every written form of a scenario (the text whose hash is the run id, the override tree,
/// the every-key tree of `value_at`, the summary parameters) for scenarios that reach every
/// written key: the shipped three, a dual-axis calibrated table with steps, a self-aligning
/// run and an indexed table whose accelerometers are untilted. Pinned as one FNV-1a hash of
/// them all, because a changed byte moves run ids (and `--resume` would no longer find
/// finished runs): the hash is that of the text the writer produced when it was pinned.
#[test]
fn written_forms_are_pinned() {
    const DUAL: &str = r#"
name = "pin"
[imu]
preset = "mems"
[imu.gyro]
bias_dph = [1, 2, 3]
[turntable]
structure = "traditional"
steps = [{ axis = "inner", angle_deg = 90, rate_dps = 10, dwell_after_s = 5 },
         { axis = "outer", angle_deg = -90, duration_s = 9 }]
max_accel_dps2 = 50
outer_axis = "x"
outer_tilt_deg = [0.01, 0.0, 0.02]
outer_encoder_scale_ppm = 3
encoder_resolution_arcsec = 0.5
[nav]
mode = "physical"
init = "body"
assumed_geometry = "calibrated"
[nav.calibration]
residual_gs_arcsec = [1, 2, 3]
residual_encoder_arcsec = [4]
residual_outer_encoder_arcsec = 2
"#;
    const ALIGN: &str = r#"
[nav]
init = "self-align"
[alignment]
table = "continuous"
rate_dps = 10
method = "coarse"
duration_s = 100
coarse_s = 100
"#;
    const INDEXED: &str = r#"
[turntable]
schedule = "indexed"
rate_dps = 10
dwell_s = 2
tilted_sensors = "gyros"
"#;
    let mut all = String::new();
    for text in [STATIC, LAND, AIR, DUAL, ALIGN, INDEXED] {
        let s = parse(text);
        let tactical = s.with_override("imu.preset", "tactical").expect("a preset");
        for t in [&s, &tactical] {
            all.push_str(&t.to_toml());
            all.push_str(&literal::fmt_value(&toml::Value::Table(write::to_table(
                t, true,
            ))));
            let every = write::to_table_every_key(t);
            all.push_str(&literal::fmt_value(&toml::Value::Table(every)));
            for (k, v) in t.parameters() {
                all.push_str(&format!("{k}={v}\n"));
            }
        }
    }
    assert_eq!(
        format!("{:016x}", write::fnv1a(all.as_bytes())),
        "144350d4ebf4ffd4",
        "{all}"
    );
}

/// The whole messages of the arrays of tables (`[[segment]]`, `[[turntable.steps]]`), which
/// one reader builds for both: what is wrong with the array, with an element, with a key.
#[test]
fn array_of_tables_messages() {
    let msg = |text: &str| Scenario::from_toml_str(text).unwrap_err().to_string();
    let table_of = |what: &str| format!("is an integer: expected a table (a [[{what}]] section)");
    assert_eq!(
        msg("segment = 1"),
        "key `segment`: value 1 is an integer: expected an array of tables ([[segment]] sections)"
    );
    assert_eq!(
        msg("segment = [1]"),
        format!("key `segment[0]`: value 1 {}", table_of("segment"))
    );
    assert_eq!(
        msg("[[segment]]\nduration_s = 1\nfoo = 1"),
        "key `segment[0].foo`: unknown key; allowed keys in [[segment]]: duration_s, \
         roll_rate_dps, pitch_rate_dps, heading_rate_dps, accel_mps2, coordinated_turn"
    );
    let steps = "an array of tables ([[turntable.steps]] sections), at least one";
    assert_eq!(
        msg("[turntable]\nsteps = []"),
        format!("key `turntable.steps`: value [] is not allowed: expected {steps}")
    );
    assert_eq!(
        msg("[turntable]\nsteps = 1"),
        format!("key `turntable.steps`: value 1 is an integer: expected {steps}")
    );
    assert_eq!(
        msg("[turntable]\nsteps = [1]"),
        format!(
            "key `turntable.steps[0]`: value 1 {}",
            table_of("turntable.steps")
        )
    );
}
