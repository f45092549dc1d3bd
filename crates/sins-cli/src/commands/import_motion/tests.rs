//! The import end to end: gnss-ins-sim's demo files, each command type, and every error.

use super::literal::fmt_num;
use super::render::scenario_name;
use super::*;
use sins_core::scenario::SegmentSpec;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");

fn fixture(name: &str) -> (String, Scenario) {
    let path = Path::new(DATA).join(name);
    let toml = import_motion(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    let sc = Scenario::from_toml_str(&toml).unwrap_or_else(|e| panic!("{name}: {e}"));
    (toml, sc)
}

fn import(text: &str) -> Result<Scenario, CliError> {
    let toml = import_motion_str(text, "test.csv")?;
    Ok(Scenario::from_toml_str(&toml).expect("import_motion_str validated it"))
}

fn err(text: &str) -> String {
    match import_motion_str(text, "bad.csv") {
        Ok(t) => panic!("expected an error, got\n{t}"),
        Err(e) => {
            assert_eq!(e.code, crate::error::EXIT_USAGE);
            assert!(!e.message.contains('\n'), "one line: {}", e.message);
            assert!(e.message.starts_with("bad.csv: "), "{}", e.message);
            e.message
        }
    }
}

fn assert_has(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "`{p}` not in: {msg}");
    }
}

/// [heading, pitch, roll, speed] at the end of the segments, integrated by hand
/// (piecewise-constant rates; the raised-sine transitions do not change the end values).
fn end_state(sc: &Scenario) -> [f64; 4] {
    let s = &sc.start;
    let mut x = [s.heading_deg, s.pitch_deg, s.roll_deg, s.speed_mps];
    for g in &sc.segments {
        x[0] += g.heading_rate_dps * g.duration_s;
        x[1] += g.pitch_rate_dps * g.duration_s;
        x[2] += g.roll_rate_dps * g.duration_s;
        x[3] += g.accel_mps2 * g.duration_s;
    }
    x
}

fn seg(d: f64, roll: f64, pitch: f64, heading: f64, accel: f64) -> SegmentSpec {
    SegmentSpec {
        duration_s: d,
        roll_rate_dps: roll,
        pitch_rate_dps: pitch,
        heading_rate_dps: heading,
        accel_mps2: accel,
        coordinated_turn: false,
    }
}

const HEAD1: &str = "ini lat (deg),ini lon (deg),ini alt (m),ini vx_body (m/s),\
    ini vy_body (m/s),ini vz_body (m/s),ini yaw (deg),ini pitch (deg),ini roll (deg)";
const HEAD3: &str = "command type,yaw (deg),pitch (deg),roll (deg),vx_body (m/s),\
    vy_body (m/s),vz_body (m/s),command duration (s),GPS visibility";

fn csv(init: &str, rows: &[&str]) -> String {
    let mut s = format!("{HEAD1}\n{init}\n{HEAD3}\n");
    for r in rows {
        s.push_str(r);
        s.push('\n');
    }
    s
}

// --- gnss-ins-sim's demo files ------------------------------------------------------

#[test]
fn static_demo() {
    // demo_motion_def_files/motion_def-static.csv: pitched up 30°, still for 500 s, the
    // old layout with empty vy/vz cells and "reserved" headers.
    let (toml, sc) = fixture("motion_def-static.csv");
    assert_eq!(sc.name, "motion_def-static");
    assert_eq!(sc.duration_s, 500.0);
    assert_eq!(sc.seed, 0);
    let s = sc.start;
    assert_eq!(
        [
            s.lat_deg,
            s.lon_deg,
            s.height_m,
            s.roll_deg,
            s.pitch_deg,
            s.heading_deg
        ],
        [32.0, 120.0, 0.0, 0.0, 30.0, 0.0]
    );
    assert_eq!(s.speed_mps, 0.0);
    assert_eq!(sc.segments, vec![seg(500.0, 0.0, 0.0, 0.0, 0.0)]);
    // The rest is sinsrot's defaults.
    let d = Scenario::default();
    assert_eq!(sc.imu, d.imu);
    assert_eq!(sc.turntable, d.turntable);
    assert_eq!(sc.nav, d.nav);
    assert_eq!(sc.log_rate_hz, d.log_rate_hz);
    // Header and layout of the text.
    assert!(toml.starts_with("# Imported by `sinsrot import-motion`"));
    assert_has(
        &toml,
        &[
            "motion_def-static.csv`",
            "# The GPS visibility column is ignored.",
            "duration_s = 500.0\n",
            "lat_deg = 32.0\n",
            "height_m = 0.0\n",
            "pitch_deg = 30.0\n",
        ],
    );
    for section in ["[imu", "[turntable", "[nav", "[output"] {
        assert!(!toml.contains(section), "{section} written");
    }
}

#[test]
fn turn_demo_type1_matches_hand_calculation() {
    // demo_motion_def_files/motion_def-90deg_turn.csv: heading 90° at 10 m/s, then a
    // -15 °/s yaw rate for 6 s: 90 - 15·6 = 0°, speed unchanged.
    let (_, sc) = fixture("motion_def-90deg_turn.csv");
    assert_eq!(sc.start.heading_deg, 90.0);
    assert_eq!(sc.start.speed_mps, 10.0);
    assert_eq!(
        sc.segments,
        vec![
            seg(1.0, 0.0, 0.0, 0.0, 0.0),
            seg(6.0, 0.0, 0.0, -15.0, 0.0),
            seg(3.0, 0.0, 0.0, 0.0, 0.0),
        ]
    );
    assert_eq!(sc.duration_s, 10.0);
    assert_eq!(end_state(&sc), [0.0, 0.0, 0.0, 10.0]);
}

#[test]
fn zero_to_100_demo_type1_acceleration() {
    // demo_motion_def_files/motion_def-0to100.csv: 10 m/s² for 10 s from rest = 100 m/s
    // (its header says "(rad)" but gnss-ins-sim reads the columns as degrees).
    let (_, sc) = fixture("motion_def-0to100.csv");
    assert_eq!(sc.segments, vec![seg(10.0, 0.0, 0.0, 0.0, 10.0)]);
    assert_eq!(end_state(&sc), [0.0, 0.0, 0.0, 100.0]);
}

#[test]
fn ins_demo_types_3_and_5_take_gnss_ins_sim_time() {
    // demo_motion_def_files/motion_def-ins.csv (= the README's example). The step counts
    // are those of a line-by-line transcription of pathgen.py's loop at 100 Hz and the
    // default mobility: pitch +45° and 0 → 10 m/s complete after 1744 steps, yaw +90° with
    // pitch -45° after 1924, each ±180° turn after 2097; the last row (10 → 0 m/s at
    // 1 m/s²) uses its whole 10 s.
    let (toml, sc) = fixture("motion_def-ins.csv");
    let mut expected = vec![
        seg(200.0, 0.0, 0.0, 0.0, 0.0),
        seg(17.44, 0.0, 45.0 / 17.44, 0.0, 10.0 / 17.44),
        seg(10.0, 0.0, 0.0, 0.0, 0.0),
        seg(19.24, 0.0, -45.0 / 19.24, 90.0 / 19.24, 0.0),
    ];
    for k in 0..6 {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        expected.push(seg(50.0, 0.0, 0.0, 0.0, 0.0));
        expected.push(seg(20.97, 0.0, 0.0, sign * 180.0 / 20.97, 0.0));
    }
    expected.push(seg(50.0, 0.0, 0.0, 0.0, 0.0));
    expected.push(seg(10.0, 0.0, 0.0, 0.0, -1.0));
    assert_eq!(sc.segments, expected);
    let total: f64 = expected.iter().map(|s| s.duration_s).sum();
    assert_eq!(sc.duration_s, total);
    assert!((total - 732.5).abs() < 1e-9);
    let [h, p, r, v] = end_state(&sc);
    assert!((h - 90.0).abs() < 1e-9, "{h}");
    assert!(p.abs() < 1e-9 && r == 0.0 && v.abs() < 1e-9, "{p} {r} {v}");
    assert_has(
        &toml,
        &[
            "# row 5: type 5 (relative attitude, absolute velocity), at most 250.0 s",
            "gnss-ins-sim completes it in 17.44 s",
            "gnss-ins-sim reaches it at the end of its 10.0 s",
        ],
    );
}

#[test]
fn demo_3d_is_rejected_for_its_lateral_velocity() {
    // demo_motion_def_files/motion_def-3d.csv commands vy = 10 m/s in row 7.
    let path = Path::new(DATA).join("motion_def-3d.csv");
    let e = import_motion(&path).unwrap_err();
    assert_eq!(e.code, crate::error::EXIT_USAGE);
    assert_has(
        &e.message,
        &[
            "motion_def-3d.csv: row 7, column 6 `vy_body (m/s)`: value `10` is not supported",
            "body forward axis",
            "expected 0",
        ],
    );
}

// --- types 2, 3 and 4 -----------------------------------------------------------------

#[test]
fn types_2_to_4_reach_their_targets() {
    // Start heading west (yaw -90° → heading 270°) at rest. Step counts from the pathgen
    // transcription: 1911, 1590, 1747 and 59 steps.
    let (toml, sc) = fixture("motion_def-types2to4.csv");
    assert_eq!(sc.name, "motion_def-types2to4");
    let s = sc.start;
    assert_eq!([s.lat_deg, s.lon_deg, s.height_m], [45.0, -73.5, 100.0]);
    assert_eq!(s.heading_deg, 270.0);
    assert_eq!(
        sc.segments,
        vec![
            seg(5.0, 0.0, 0.0, 0.0, 0.0),
            // type 2: absolute yaw 0 (+90° from -90°), roll 20°, vx 5 m/s, all at once.
            seg(19.11, 20.0 / 19.11, 0.0, 90.0 / 19.11, 5.0 / 19.11),
            // type 1: 0.5 m/s² for 10 s: 5 → 10 m/s.
            seg(10.0, 0.0, 0.0, 0.0, 0.5),
            // type 3: pitch -10°, roll -20° relative, vx unchanged.
            seg(15.9, -20.0 / 15.9, -10.0 / 15.9, 0.0, 0.0),
            // type 4: absolute attitude [45, 0, 0] (yaw +45°, pitch +10°), vx -5 m/s.
            seg(17.47, 0.0, 10.0 / 17.47, 45.0 / 17.47, -5.0 / 17.47),
            // type 2 to where the vehicle already is: one controller run of 59 steps.
            seg(0.59, 0.0, 0.0, 0.0, 0.0),
        ]
    );
    let [h, p, r, v] = end_state(&sc);
    assert!(
        (h - 405.0).abs() < 1e-9 && p.abs() < 1e-9 && r.abs() < 1e-9,
        "{h} {p} {r}"
    );
    assert!((v - 5.0).abs() < 1e-9, "{v}");
    assert_has(&toml, &["at most 60.0 s", "completes it in 19.11 s"]);
}

#[test]
fn incomplete_command_makes_gnss_ins_sims_change() {
    // Yaw +90° with 5 s allowed: pathgen's PD loop gets to 80.59606847007362° (pathgen
    // transcription), so the segment turns by that much.
    let sc = import(&csv(
        "32,120,0,0,0,0,0,0,0",
        &["2,90,0,0,0,0,0,5,1", "1,0,0,0,0,0,0,5,1"],
    ))
    .unwrap();
    assert_eq!(sc.segments.len(), 2);
    assert_eq!(sc.segments[0].duration_s, 5.0);
    let turned = sc.segments[0].heading_rate_dps * 5.0;
    assert!((turned - 80.59606847007362).abs() < 1e-9, "{turned}");
    let toml = import_motion_str(
        &csv("32,120,0,0,0,0,0,0,0", &["2,90,0,0,0,0,0,5,1"]),
        "x.csv",
    )
    .unwrap();
    assert_has(&toml, &["does NOT reach in 5.0 s", "yaw +80.5961°"]);
}

#[test]
fn absolute_yaw_is_unwrapped_like_gnss_ins_sim() {
    // From yaw 350°, an absolute yaw of 0 turns back by -350° (pathgen does not wrap).
    let sc = import(&csv("0,0,0,0,0,0,350,0,0", &["2,0,0,0,0,0,0,300,1"])).unwrap();
    let g = sc.segments[0];
    assert!(g.heading_rate_dps < 0.0);
    assert!((g.heading_rate_dps * g.duration_s + 350.0).abs() < 1e-9);
    assert!(g.duration_s < 300.0);
    // Start angles are wrapped into sinsrot's ranges.
    let sc = import(&csv("0,0,0,0,0,0,-450,0,190", &["1,0,0,0,0,0,0,1,1"])).unwrap();
    assert_eq!(sc.start.heading_deg, 270.0);
    assert_eq!(sc.start.roll_deg, -170.0);
}

#[test]
fn short_type2_row_is_left_out_and_type1_kept() {
    let toml = import_motion_str(
        &csv(
            "0,0,0,0,0,0,0,0,0",
            &["2,10,0,0,0,0,0,0.004,1", "1,0,0,0,0,0,0,0.004,1"],
        ),
        "s.csv",
    )
    .unwrap();
    let sc = Scenario::from_toml_str(&toml).unwrap();
    assert_eq!(sc.segments, vec![seg(0.004, 0.0, 0.0, 0.0, 0.0)]);
    assert_has(&toml, &["# row 4: type 2", "left out"]);
    let e = err(&csv("0,0,0,0,0,0,0,0,0", &["2,10,0,0,0,0,0,0.004,1"]));
    assert_has(&e, &["row 4", "no command row gives a segment"]);
}

// --- numbers and names ------------------------------------------------------------------

#[test]
fn numbers_round_trip_and_are_written_as_floats() {
    let (toml, sc) = fixture("motion_def-ins.csv");
    // Every `key = value` number line has a '.' or an exponent.
    for line in toml
        .lines()
        .filter(|l| !l.starts_with('#') && l.contains(" = "))
    {
        let v = line.split(" = ").nth(1).unwrap();
        if v.starts_with('"') || line.starts_with("seed") {
            continue;
        }
        assert!(v.contains('.') || v.contains('e'), "{line}");
    }
    assert_eq!(sc.segments[1].pitch_rate_dps, 45.0 / 17.44);
    assert_eq!(fmt_num(1.0), "1.0");
    assert_eq!(fmt_num(-0.0), "0.0");
    assert_eq!(fmt_num(1e-7), "1e-7");
    for x in [0.1, 1.0 / 3.0, 2.580275229357798, 1e20, -123.456] {
        assert_eq!(fmt_num(x).parse::<f64>().unwrap(), x);
    }
}

#[test]
fn name_is_sanitised_file_stem() {
    assert_eq!(scenario_name("dir/motion_def-ins.csv"), "motion_def-ins");
    assert_eq!(scenario_name("my motion (v2).csv"), "my_motion__v2_");
    assert_eq!(scenario_name("vitesse_élevée.csv"), "vitesse__lev_e");
    assert_eq!(
        scenario_name(&format!("{}.csv", "a".repeat(100))),
        "a".repeat(64)
    );
    assert_eq!(scenario_name(""), "imported");
    assert_eq!(scenario_name("..csv"), "imported");
    let toml = import_motion_str(
        &csv("0,0,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0,1,1"]),
        "a b\"c.csv",
    )
    .unwrap();
    assert_has(&toml, &["name = \"a_b_c\"", "`a b\"c.csv`"]);
}

#[test]
fn tolerant_of_crlf_bom_spaces_and_blank_lines() {
    let text = format!(
        "\u{feff}{HEAD1}\r\n 32 , 120 ,0,5,0,0,0,0,0\r\n{HEAD3}\r\n\r\n1, 1,0,0,0,,,2,\r\n,,,,,,,,\r\n\r\n"
    );
    let sc = import(&text).unwrap();
    assert_eq!(sc.start.speed_mps, 5.0);
    assert_eq!(sc.segments, vec![seg(2.0, 0.0, 0.0, 1.0, 0.0)]);
}

// --- errors -----------------------------------------------------------------------------

#[test]
fn missing_rows() {
    assert_has(&err(""), &["row 1", "is missing", "9 columns"]);
    assert_has(
        &err(HEAD1),
        &["row 2 (the initial state) is missing", "columns"],
    );
    assert_has(
        &err(&format!("{HEAD1}\n0,0,0,0,0,0,0,0,0\n")),
        &["row 3 (the header of the motion commands) is missing"],
    );
    assert_has(
        &err(&format!("{HEAD1}\n0,0,0,0,0,0,0,0,0\n{HEAD3}\n\n")),
        &[
            "row 4 (the first motion command) is missing",
            "command duration (s)",
        ],
    );
}

#[test]
fn wrong_column_count() {
    assert_has(
        &err(&csv("0,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0,1,1"])),
        &[
            "row 2:",
            "has 8 columns: expected 9 columns (ini lat (deg),",
        ],
    );
    assert_has(
        &err(&csv(
            "0,0,0,0,0,0,0,0,0",
            &["1,0,0,0,0,0,0,1,1", "1,0,0,0,0,0,0,1,1,7"],
        )),
        &[
            "row 5:",
            "has 10 columns: expected 9 columns (command type,",
        ],
    );
}

#[test]
fn non_numeric_and_non_finite_values() {
    assert_has(
        &err(&csv(
            "0,0,0,0,0,0,0,0,0",
            &["1,0,0,0,0,0,0,1,1", "1,abc,0,0,0,0,0,1,1"],
        )),
        &["row 5, column 2 `yaw (deg)`: value `abc` is not a number: expected a finite number"],
    );
    assert_has(
        &err(&csv("inf,0,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0,1,1"])),
        &["row 2, column 1 `ini lat (deg)`: value `inf` is not allowed: expected a finite"],
    );
    assert_has(
        &err(&csv("0,0,0,0,0,0,0,0,0", &["1,0,0,NaN,0,0,0,1,1"])),
        &["row 4, column 4 `roll (deg)`: value `NaN` is not allowed"],
    );
    assert_has(
        &err(&csv("0,,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0,1,1"])),
        &["row 2, column 2 `ini lon (deg)`: the cell is empty"],
    );
    assert_has(
        &err(&csv("0,0,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0,1,yes"])),
        &["row 4, column 9 `GPS visibility`: value `yes` is not a number"],
    );
    assert_has(
        &err(&csv("0,0,0,0,0,0,0,0,0", &[",0,0,0,0,0,0,1,1"])),
        &["row 4, column 1 `command type`: the cell is empty"],
    );
}

#[test]
fn unknown_command_type() {
    for t in ["6", "0", "1.5", "-1"] {
        let row = format!("{t},0,0,0,0,0,0,1,1");
        assert_has(
            &err(&csv("0,0,0,0,0,0,0,0,0", &[&row])),
            &[
                &format!("row 4, column 1 `command type`: value `{t}` is not allowed"),
                "expected a command type 1, 2, 3, 4 or 5",
            ],
        );
    }
    // "1.0" is the number 1.
    assert!(import(&csv("0,0,0,0,0,0,0,0,0", &["1.0,0,0,0,0,0,0,1,1"])).is_ok());
}

#[test]
fn non_positive_or_too_long_duration() {
    for d in ["0", "-5", "2592001", ""] {
        let row = format!("1,0,0,0,0,0,0,{d},1");
        let e = err(&csv("0,0,0,0,0,0,0,0,0", &[&row]));
        assert_has(&e, &["row 4, column 8 `command duration (s)`"]);
        if !d.is_empty() {
            assert_has(
                &e,
                &[
                    &format!("value `{d}`"),
                    "expected a duration in (0, 2592000] s",
                ],
            );
        }
    }
}

#[test]
fn lateral_or_vertical_velocity_is_rejected() {
    assert_has(
        &err(&csv("0,0,0,10,1.5,0,0,0,0", &["1,0,0,0,0,0,0,1,1"])),
        &[
            "row 2, column 5 `ini vy_body (m/s)`: value `1.5` is not supported",
            "[vx, 0, 0]",
        ],
    );
    assert_has(
        &err(&csv("0,0,0,10,0,-2,0,0,0", &["1,0,0,0,0,0,0,1,1"])),
        &["row 2, column 6 `ini vz_body (m/s)`: value `-2` is not supported"],
    );
    assert_has(
        &err(&csv("0,0,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0.2,1,1"])),
        &[
            "row 4, column 7 `vz_body (m/s)`: value `0.2` is not supported",
            "body-frame acceleration",
        ],
    );
    assert_has(
        &err(&csv(
            "0,0,0,0,0,0,0,0,0",
            &["1,0,0,0,0,0,0,1,1", "3,0,0,0,0,-1,0,9,1"],
        )),
        &[
            "row 5, column 6 `vy_body (m/s)`: value `-1` is not supported",
            "only vx",
        ],
    );
}

#[test]
fn invalid_scenario_names_the_row() {
    // 10 °/s of pitch for 10 s from level: 100° > 89°.
    let e = err(&csv(
        "0,0,0,0,0,0,0,0,0",
        &["1,0,0,0,0,0,0,1,1", "1,0,10,0,0,0,0,10,1"],
    ));
    assert_has(
        &e,
        &[
            "the imported scenario is not valid",
            "segment[1].pitch_rate_dps",
            "(segment[1] comes from row 5)",
        ],
    );
    // A relative velocity change below 0 m/s.
    let e = err(&csv("0,0,0,3,0,0,0,0,0", &["3,0,0,0,-5,0,0,20,1"]));
    assert_has(&e, &["segment[0].accel_mps2", "row 4"]);
    // A start beyond sinsrot's latitude range.
    let e = err(&csv("89.5,0,0,0,0,0,0,0,0", &["1,0,0,0,0,0,0,1,1"]));
    assert_has(&e, &["start.lat_deg", "row 2, column 1 `ini lat (deg)`"]);
    // A rate beyond sinsrot's ±200 °/s.
    let e = err(&csv("0,0,0,0,0,0,0,0,0", &["1,300,0,0,0,0,0,1,1"]));
    assert_has(&e, &["segment[0].heading_rate_dps", "row 4"]);
}

#[test]
fn unreadable_file() {
    let e = import_motion(Path::new("/nonexistent/motion.csv")).unwrap_err();
    assert_eq!(e.code, crate::error::EXIT_USAGE);
    assert_has(&e.message, &["cannot read `/nonexistent/motion.csv`"]);
}

#[test]
fn never_panics_on_truncated_or_mangled_input() {
    let good = std::fs::read_to_string(Path::new(DATA).join("motion_def-types2to4.csv")).unwrap();
    let mut cuts: Vec<usize> = (0..=good.len())
        .filter(|&i| good.is_char_boundary(i))
        .collect();
    cuts.dedup();
    for i in cuts {
        let _ = import_motion_str(&good[..i], "t.csv");
    }
    for (from, to) in [
        (",", ",,"),
        ("0", "-"),
        ("1", "1e999"),
        ("\n", ",\n"),
        ("2", "9"),
        ("5", "0.001"),
    ] {
        let _ = import_motion_str(&good.replace(from, to), "t.csv");
    }
}
