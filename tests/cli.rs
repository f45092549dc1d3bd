//! The `sinsrot` command as a user runs it: outputs, bad input, determinism across thread
//! counts, resume after an interrupted sweep.

use sinsrot_workspace::{scratch_dir, sinsrot};
use std::fs;
use std::path::Path;

/// Asserts two files' texts are equal, reporting the first differing line only.
fn assert_same(a: &Path, b: &Path) {
    let (ta, tb) = (read(a), read(b));
    if ta != tb {
        let line = ta.lines().zip(tb.lines()).position(|(x, y)| x != y);
        panic!(
            "{} and {} differ (first at line {:?}; {} vs {} lines)",
            a.display(),
            b.display(),
            line.map(|l| l + 1),
            ta.lines().count(),
            tb.lines().count()
        );
    }
}

fn read(p: &Path) -> String {
    fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn run_writes_summary_and_mcap() {
    let d = scratch_dir("cli_run");
    let (code, out, err) = sinsrot(
        &d,
        &["run", "static", "--set", "duration_s=60", "--out", "r"],
    );
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value = serde_json::from_str(&read(&d.join("r/summary.json"))).unwrap();
    for k in [
        "run_id",
        "motion",
        "gyro_dph",
        "tilt_alpha_deg",
        "max_horiz_err_m",
        "time_of_max_heading_err_s",
        "final_lat_err_deg",
        "rms_vel_up_err_mps",
    ] {
        assert!(json.get(k).is_some(), "summary.json lacks {k}");
    }
    assert_eq!(json["duration_s"], 60.0);
    let csv = read(&d.join("r/summary.csv"));
    assert_eq!(csv.lines().count(), 2, "header and one row");
    // The MCAP is named after the scenario's `name`.
    let name = json["run_id"].as_str().unwrap().to_string();
    let found: Vec<_> = fs::read_dir(d.join("r"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mcap"))
        .collect();
    assert_eq!(
        found.len(),
        1,
        "one MCAP file besides the summaries ({name})"
    );
    assert!(
        fs::read(&found[0]).unwrap().starts_with(b"\x89MCAP0\r\n"),
        "MCAP magic"
    );
    assert!(out.contains("horiz"), "summary table on stdout: {out}");
    // Refused into a non-empty directory, accepted with --force.
    let (code, _, err) = sinsrot(
        &d,
        &["run", "static", "--set", "duration_s=10", "--out", "r"],
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("not empty") && err.contains("--force"),
        "{err}"
    );
    let (code, _, _) = sinsrot(
        &d,
        &[
            "run",
            "static",
            "--set",
            "duration_s=10",
            "--out",
            "r",
            "--force",
        ],
    );
    assert_eq!(code, 0);
}

#[test]
fn bad_input_exits_2_with_one_line_and_no_output() {
    let d = scratch_dir("cli_bad");
    fs::write(d.join("bad.toml"), "[imu.gyro]\nbias_dp = [1, 2, 3]\n").unwrap();
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["sweep", "--tilt", "1.2,abc", "--out", "o"],
            &["--tilt", "1.2,abc"],
        ),
        (
            &["sweep", "--gyro", "-1", "--out", "o"],
            &["--gyro", "-1", "[0, 3600]"],
        ),
        (
            &["sweep", "--gyro", "nan", "--out", "o"],
            &["--gyro", "nan"],
        ),
        (
            &["sweep", "--motion", "sea", "--out", "o"],
            &["--motion", "sea"],
        ),
        (
            &["run", "bad.toml", "--out", "o"],
            &["imu.gyro.bias_dp", "bias_dph"],
        ),
        (
            &["run", "static", "--set", "nav.mode=fast", "--out", "o"],
            &["nav.mode", "fast", "equivalent"],
        ),
        (
            &["run", "static", "--set", "duration_s=inf", "--out", "o"],
            &["duration_s", "inf"],
        ),
        (&["run", "missing.toml", "--out", "o"], &["missing.toml"]),
        (
            &[
                "run",
                "static",
                "--set",
                "duration_s=2592000",
                "--set",
                "imu.rate_hz=1000",
                "--out",
                "o",
            ],
            &["limit"],
        ),
        (&["plot", "nothing.mcap", "--out", "o"], &["nothing.mcap"]),
    ];
    for (args, needles) in cases {
        let (code, _, err) = sinsrot(&d, args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{args:?}: one line, got {err:?}"
        );
        for n in *needles {
            assert!(err.contains(n), "{args:?}: `{n}` missing from {err:?}");
        }
        assert!(
            !d.join("o").join("summary.csv").exists(),
            "{args:?} left output"
        );
    }
}

/// The small sweep of these tests: 2 motions × 2 grades × 2 tilts, 120 s each.
const SMALL_SWEEP: &[&str] = &[
    "sweep",
    "--motion",
    "static,land",
    "--gyro",
    "0.1,1",
    "--tilt",
    "1.2,1.3,1.5",
    "--tilt",
    "0.5,0.5,0.5",
    "--duration",
    "120",
];

fn small_sweep(d: &Path, out: &str, extra: &[&str]) -> (i32, String, String) {
    let mut args = SMALL_SWEEP.to_vec();
    args.extend_from_slice(&["--out", out]);
    args.extend_from_slice(extra);
    sinsrot(d, &args)
}

#[test]
fn sweep_is_identical_for_any_thread_count_and_reports_deltas() {
    let d = scratch_dir("cli_sweep");
    let (c1, out1, e1) = small_sweep(&d, "j1", &["--jobs", "1"]);
    assert_eq!(c1, 0, "{e1}");
    let (c2, out2, e2) = small_sweep(&d, "j2", &["--jobs", "2"]);
    assert_eq!(c2, 0, "{e2}");
    assert_eq!(out1, out2, "stdout tables");
    for f in ["summary.csv", "summary.json", "table1.md"] {
        assert_same(&d.join("j1").join(f), &d.join("j2").join(f));
    }
    let csv = read(&d.join("j1/summary.csv"));
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for k in [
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
        "max_roll_err_deg",
        "max_horiz_err_m",
        "delta_max_heading_err_deg",
    ] {
        assert!(header.contains(&k), "summary.csv lacks {k}");
    }
    assert_eq!(csv.lines().count(), 1 + 2 * 2 * 2);
    // Every run has its MCAP.
    let mcaps = fs::read_dir(d.join("j1/runs"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "mcap")
        })
        .count();
    assert_eq!(mcaps, 8);
    // The logs too are byte-identical whatever the thread count.
    for e in fs::read_dir(d.join("j1/runs")).unwrap() {
        let p = e.unwrap().path();
        let twin = d.join("j2/runs").join(p.file_name().unwrap());
        assert!(
            fs::read(&p).unwrap() == fs::read(&twin).unwrap(),
            "{} differs",
            p.display()
        );
    }
    // The delta of a run is run − twin: with tilts, the heading delta is not zero.
    let json: serde_json::Value = serde_json::from_str(&read(&d.join("j1/summary.json"))).unwrap();
    let runs = json["runs"].as_array().unwrap();
    let r = &runs[0];
    assert!(r["delta_max_heading_err_deg"].as_f64().unwrap() != 0.0);
    assert!(json["sweep"].is_object());
    // Plot the sweep.
    let (code, out, err) = sinsrot(&d, &["plot", "j1", "--out", "figs"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("roll_err.svg"), "{out}");
    assert!(read(&d.join("figs/roll_err.svg")).contains("</svg>"));
}

#[test]
fn resume_after_interruption_gives_the_uninterrupted_files() {
    let d = scratch_dir("cli_resume");
    let (c, _, e) = small_sweep(&d, "full", &["--jobs", "2", "--no-mcap"]);
    assert_eq!(c, 0, "{e}");
    // Interrupt a sweep for real with SIGINT once some runs are done.
    let bin = sinsrot_workspace::sinsrot_bin();
    let mut child = std::process::Command::new(&bin)
        .args(SMALL_SWEEP)
        .args(["--out", "part", "--no-mcap", "--jobs", "1"])
        .current_dir(&d)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let rows = |dir: &Path| {
        fs::read_dir(dir)
            .map(|r| {
                r.filter(|e| {
                    e.as_ref()
                        .unwrap()
                        .path()
                        .extension()
                        .is_some_and(|x| x == "json")
                })
                .count()
            })
            .unwrap_or(0)
    };
    let start = std::time::Instant::now();
    while rows(&d.join("part/runs")) < 2 && start.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let _ = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    let status = child.wait().unwrap();
    let done = rows(&d.join("part/runs"));
    if status.code() == Some(130) {
        assert!(done < 8, "interrupted before the end");
        assert!(
            !d.join("part/summary.csv").exists(),
            "no summary after an interrupt"
        );
    } else {
        // The sweep finished before the signal arrived; resume must still work.
        assert_eq!(status.code(), Some(0));
    }
    let (c, _, e) = small_sweep(&d, "part", &["--jobs", "2", "--no-mcap", "--resume"]);
    assert_eq!(c, 0, "{e}");
    for f in ["summary.csv", "summary.json", "table1.md"] {
        assert_same(&d.join("full").join(f), &d.join("part").join(f));
    }
}

#[test]
fn reproduce_writes_table1_beside_the_paper() {
    let d = scratch_dir("cli_reproduce");
    let (code, out, err) = sinsrot(&d, &["reproduce", "--duration", "120", "--out", "rep"]);
    assert_eq!(code, 0, "{err}");
    let md = read(&d.join("rep/table1.md"));
    for v in [
        "0.0131",
        "3.4048",
        "-5.0984",
        "Static motion",
        "Air-motion",
        "τ = 1800 s",
    ] {
        assert!(md.contains(v), "table1.md lacks {v}");
    }
    assert!(out.contains("Static"), "{out}");
    for f in [
        "roll_err.svg",
        "pitch_err.svg",
        "heading_err.svg",
        "latlon_err.svg",
    ] {
        assert!(d.join("rep/figures").join(f).exists(), "{f}");
    }
}

/// `import-motion` turns gnss-ins-sim's 90° turn demo into a scenario that `run` accepts: a
/// −15°/s yaw rate for 6 s from heading 90° ends at heading 0°, at the start's 10 m/s.
#[test]
fn import_motion_output_runs() {
    let d = scratch_dir("cli_import");
    let csv = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("crates/sins-cli/tests/data/motion_def-90deg_turn.csv");
    let (code, toml, err) = sinsrot(&d, &["import-motion", csv.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(toml.contains("heading_rate_dps = -15.0"), "{toml}");
    fs::write(d.join("turn.toml"), &toml).unwrap();
    let (code, _, err) = sinsrot(&d, &["run", "turn.toml", "--out", "r", "--no-mcap"]);
    assert_eq!(code, 0, "{err}");
    let sc = sins_core::scenario::Scenario::from_toml_str(&toml).unwrap();
    assert_eq!(sc.start.heading_deg, 90.0);
    assert_eq!(sc.start.speed_mps, 10.0);
    let turned: f64 = sc
        .segments
        .iter()
        .map(|s| s.heading_rate_dps * s.duration_s)
        .sum();
    assert_eq!(sc.start.heading_deg + turned, 0.0);
    // A file that is not a motion definition is a usage error naming it.
    fs::write(d.join("bad.csv"), "a,b\n1,2\n").unwrap();
    let (code, _, err) = sinsrot(&d, &["import-motion", "bad.csv"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("bad.csv") && err.trim_end().lines().count() == 1,
        "{err}"
    );
}
