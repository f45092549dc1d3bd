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
    // `run` has no --resume, so its refusal does not offer it; a sweep's does.
    assert!(!err.contains("--resume"), "{err}");
    let (code, _, err) = sinsrot(&d, &["sweep", "--gyro", "0.1", "--out", "r"]);
    assert_eq!(code, 2);
    assert!(err.contains("--resume to continue it"), "{err}");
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

/// `sinsrot run --analytic`: the plain run's columns, then the pred_ columns of the core's
/// prediction; the prediction beside the simulated values in the table; `/analytic` in the
/// MCAP at the `/errors` instants, bit for bit the core's predicted samples.
#[test]
fn run_with_analytic_adds_the_prediction() {
    use sins_core::analytic::PredictionSample;
    use sins_core::predict;
    use sins_core::QUANTITIES;
    let d = scratch_dir("cli_run_analytic");
    let base = ["run", "static", "--set", "duration_s=60", "--log-rate", "5"];
    let (code, plain_out, err) = sinsrot(&d, &[&base[..], &["--out", "plain"]].concat());
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = sinsrot(&d, &[&base[..], &["--out", "a", "--analytic"]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(
        !err.contains("note:"),
        "the equivalent mode is what the model describes: {err}"
    );
    // An uncalibrated physical computer on the paper's tilts is past the linear regime (its
    // reported attitude is off by the tilt at once), and the user is told so.
    let physical = [
        "--set",
        "nav.mode=physical",
        "--out",
        "p",
        "--analytic",
        "--no-mcap",
    ];
    let (code, _, err) = sinsrot(&d, &[&base[..], &physical[..]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(
        err.starts_with("sinsrot: note: ") && err.contains("linear model's regime"),
        "{err}"
    );
    let plain: serde_json::Value =
        serde_json::from_str(&read(&d.join("plain/summary.json"))).unwrap();
    let row: serde_json::Value = serde_json::from_str(&read(&d.join("a/summary.json"))).unwrap();
    let (plain, row) = (plain.as_object().unwrap(), row.as_object().unwrap());
    let keys: Vec<&String> = row.keys().collect();
    assert_eq!(keys[..plain.len()], plain.keys().collect::<Vec<_>>()[..]);
    for (k, v) in plain {
        assert_eq!(&row[k], v, "{k}");
    }
    // The core's prediction of the same scenario, on its own truth.
    let scenario = sins_core::scenario::Scenario::shipped("static")
        .unwrap()
        .with_override("duration_s", "60")
        .unwrap();
    let cfg = scenario.to_sim_config();
    let mut samples: Vec<PredictionSample> = Vec::new();
    let mut keep = |p: &PredictionSample| samples.push(*p);
    let p = predict(&cfg, 5.0, &mut keep, &|| false).unwrap();
    let entries = p.entries();
    assert_eq!(row.len(), plain.len() + entries.len());
    for ((k, v), key) in entries.iter().zip(&keys[plain.len()..]) {
        assert_eq!(k, *key);
        match row[k].as_f64() {
            Some(x) => assert_eq!(x.to_bits(), v.to_bits(), "{k}"),
            None => assert!(row[k].is_null() && !v.is_finite(), "{k}"),
        }
    }
    let csv = read(&d.join("a/summary.csv"));
    assert!(csv
        .lines()
        .next()
        .unwrap()
        .ends_with(",pred_sigma_max_vel_up_err_mps"));
    assert_eq!(csv.lines().count(), 2);
    // The table: the simulated columns as before, the prediction after them.
    let head = out.lines().next().unwrap();
    assert!(
        head.starts_with(plain_out.lines().next().unwrap()),
        "{head}"
    );
    assert!(
        head.ends_with("pred max     pred final       1σ final"),
        "{head}"
    );
    for (a, b) in out
        .lines()
        .zip(plain_out.lines())
        .skip(1)
        .take(QUANTITIES.len())
    {
        assert!(a.starts_with(b), "{a}");
    }
    // The log: /analytic at the /errors instants, the core's samples.
    let mcap = d.join("a/static.mcap");
    let topics = sins_cli::mcap::read_topics(&mcap).unwrap();
    let (errors, predicted) = (&topics["/errors"], &topics["/analytic"]);
    assert_eq!(predicted.len(), samples.len());
    assert_eq!(predicted.len(), 1 + 60 * 5);
    for (((t, e), (tp, m)), s) in errors.iter().zip(predicted).zip(&samples) {
        assert_eq!(t, tp);
        assert_eq!(e["timestamp"], m["timestamp"]);
        for (k, (q, u)) in QUANTITIES.iter().enumerate() {
            for (key, x) in [
                (format!("{q}_err_{u}"), s.mean[k]),
                (format!("{q}_err_{u}_sigma"), s.sigma[k]),
            ] {
                match m.get(&key) {
                    Some(v) => assert_eq!(v.as_f64().unwrap().to_bits(), x.to_bits(), "{key}"),
                    None => assert!(!x.is_finite(), "{key} missing"),
                }
            }
        }
    }
    let plain_topics = sins_cli::mcap::read_topics(&d.join("plain/static.mcap")).unwrap();
    assert!(!plain_topics.contains_key("/analytic"));
    assert_eq!(plain_topics["/errors"], topics["/errors"]);
    // The plot overlays the prediction.
    let (code, _, err) = sinsrot(&d, &["plot", "a/static.mcap", "--out", "figs"]);
    assert_eq!(code, 0, "{err}");
    assert!(read(&d.join("figs/horiz_err.svg")).contains(">static (predicted)</text>"));
    // With --no-mcap: the same summary, no log.
    let (code, _, err) = sinsrot(
        &d,
        &[&base[..], &["--out", "n", "--analytic", "--no-mcap"]].concat(),
    );
    assert_eq!(code, 0, "{err}");
    assert_same(&d.join("a/summary.json"), &d.join("n/summary.json"));
    assert!(!d.join("n/static.mcap").exists());
}

/// `--mcap-encoding`: protobuf, the default and the one encoding written; `json` (retired:
/// it would need a second definition of every message) is a usage error naming the flag,
/// the value and why, leaving no output; `--log-rate` may be the IMU rate itself.
#[test]
fn run_logs_protobuf_and_refuses_the_retired_json_encoding() {
    let d = scratch_dir("cli_encodings");
    let base = ["run", "static", "--set", "duration_s=60"];
    for (out, extra) in [
        ("pb", &[][..]),
        ("pb2", &["--mcap-encoding", "protobuf"][..]),
        ("full", &["--log-rate", "50"][..]),
    ] {
        let (code, _, err) = sinsrot(&d, &[&base[..], &["--out", out], extra].concat());
        assert_eq!(code, 0, "{out}: {err}");
    }
    let summary = |dir: &str| {
        let bytes = fs::read(d.join(dir).join("static.mcap")).unwrap();
        let s = mcap::Summary::read(&bytes).unwrap().unwrap();
        let mut enc: Vec<(String, String)> = s
            .channels
            .values()
            .map(|c| {
                let schema = c.schema.as_ref().unwrap();
                (schema.encoding.clone(), c.message_encoding.clone())
            })
            .collect();
        enc.dedup();
        (enc, s.stats.unwrap().message_count)
    };
    let p = ("protobuf".to_string(), "protobuf".to_string());
    // One message per channel per logged instant (`/tf` included: its three transforms are
    // one foxglove.FrameTransforms), but once a second on `/truth/fix`, `/nav/fix` and `/tf`
    // (t = 0, 1, ..., 60 s: 61 instants; docs/mcap.md).
    let channels = sins_cli::mcap::TOPICS.len() as u64;
    assert_eq!(channels, 8);
    assert_eq!(summary("pb"), (vec![p.clone()], 5 * 601 + 3 * 61));
    assert_eq!(summary("full"), (vec![p], 5 * 3001 + 3 * 61));
    // The same run, the same bytes: the writer thread keeps the file deterministic.
    assert_eq!(
        fs::read(d.join("pb/static.mcap")).unwrap(),
        fs::read(d.join("pb2/static.mcap")).unwrap()
    );
    for cmd in [&["run", "static"][..], &["sweep", "--gyro", "0.1"][..]] {
        let args = [cmd, &["--mcap-encoding", "json", "--out", "js"][..]].concat();
        let (code, out, err) = sinsrot(&d, &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{out}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        for part in ["--mcap-encoding json", ".proto", "protobuf"] {
            assert!(err.contains(part), "{part} in {err}");
        }
        assert!(!d.join("js").exists(), "no output for a refused run");
    }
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
        (
            &["plot", "nothing.mcap", "--analytic", "--out", "o"],
            &["--analytic"],
        ),
        (
            &["run", "static", "--analytic=yes", "--out", "o"],
            &["--analytic"],
        ),
        (
            &[
                "run",
                "static",
                "--analytic",
                "--set",
                "nav.mode=fast",
                "--out",
                "o",
            ],
            &["nav.mode", "fast"],
        ),
        (
            &["sweep", "--analytic", "--gyro", "-1", "--out", "o"],
            &["--gyro", "-1"],
        ),
        (
            &["sweep", "--vary", "turntable.rate_dpz=3;6", "--out", "o"],
            &["turntable.rate_dpz", "did you mean `rate_dps`"],
        ),
        (
            &["sweep", "--vary", "turntable.rate_dps=3;1e9", "--out", "o"],
            &["turntable.rate_dps", "1000000000", "[-360, 360]"],
        ),
        (
            &["sweep", "--vary", "imu.accel.bias_ug=[1, 2]", "--out", "o"],
            &["imu.accel.bias_ug", "[1, 2]", "3"],
        ),
        (
            &["sweep", "--vary", "turntable.rate_dps=", "--out", "o"],
            &["turntable.rate_dps", "one or more values"],
        ),
        (
            &["sweep", "--vary", "turntable.rate_dps=3;;6", "--out", "o"],
            &["turntable.rate_dps", "3;;6", "empty"],
        ),
        (
            &["sweep", "--vary", "3;6", "--out", "o"],
            &["--vary", "KEY=V1;V2"],
        ),
        (
            &[
                "sweep",
                "--vary",
                "turntable.rate_dps=3",
                "--vary",
                "turntable.rate_dps=6",
                "--out",
                "o",
            ],
            &["turntable.rate_dps", "varied already"],
        ),
        (
            &[
                "sweep",
                "--set",
                "nav.mode=physical",
                "--vary",
                "nav.mode=physical;equivalent",
                "--out",
                "o",
            ],
            &["nav.mode", "--set"],
        ),
        (
            &[
                "sweep",
                "--gyro",
                "0.1",
                "--vary",
                "imu.gyro.bias_dph=[1,1,1];[2,2,2]",
                "--out",
                "o",
            ],
            &["imu.gyro.bias_dph", "--gyro"],
        ),
        (
            &["sweep", "--vary", "seed=1;2", "--out", "o"],
            &["seed", "--runs"],
        ),
        (
            &[
                "run",
                "static",
                "--set",
                "nav.assumed_geometry=calibrated",
                "--set",
                "nav.calibration.residual_gs_arcsec=[0, 3601, 0]",
                "--out",
                "o",
            ],
            &[
                "nav.calibration.residual_gs_arcsec[1]",
                "3601",
                "[-3600, 3600]",
            ],
        ),
        (
            &[
                "run",
                "static",
                "--set",
                "nav.assumed_geometry=calibrated",
                "--out",
                "o",
            ],
            &["nav.calibration", "missing", "[nav.calibration] table"],
        ),
        (
            &[
                "run",
                "static",
                "--set",
                "nav.assumed_geometry=calibrated",
                "--set",
                "nav.calibration.residual=1",
                "--out",
                "o",
            ],
            &[
                "nav.calibration.residual",
                "unknown key",
                "residual_gs_arcsec",
            ],
        ),
        // A log rate above the IMU rate: the flag, the value and the allowed range, as the
        // scenario key `output.log_rate_hz` says it (the flag used to be lowered to the IMU
        // rate without a word).
        (
            &["run", "static", "--log-rate", "100", "--out", "o"],
            &["--log-rate", "'100'", "(0, 50] Hz", "imu.rate_hz = 50"],
        ),
        (
            &[
                "sweep",
                "--motion",
                "static",
                "--imu-rate",
                "20",
                "--log-rate",
                "25",
                "--out",
                "o",
            ],
            &["--log-rate", "'25'", "(0, 20] Hz"],
        ),
        (
            &["run", "static", "--mcap-encoding", "xml", "--out", "o"],
            &["--mcap-encoding", "xml", "protobuf, json"],
        ),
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
    let svg = read(&d.join("figs/roll_err.svg"));
    assert!(svg.contains("</svg>") && !svg.contains("(predicted)"));
    for e in fs::read_dir(d.join("j1/runs")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "mcap") {
            let topics = sins_cli::mcap::read_topics(&p).unwrap();
            assert!(!topics.contains_key("/analytic"), "{}", p.display());
        }
    }

    // With --analytic, two Monte Carlo runs each (they share one prediction): byte-identical
    // again, logs included (every seed logs with --logs all); the seed-0 runs are the runs
    // above plus the pred_ columns.
    let analytic = ["--analytic", "--runs", "2", "--logs", "all"];
    let (c1, out1, e1) = small_sweep(&d, "a1", &[&analytic[..], &["--jobs", "1"]].concat());
    assert_eq!(c1, 0, "{e1}");
    let (c2, out2, e2) = small_sweep(&d, "a2", &[&analytic[..], &["--jobs", "2"]].concat());
    assert_eq!(c2, 0, "{e2}");
    assert_eq!(out1, out2, "stdout tables");
    assert!(out1.contains("(predicted)"), "{out1}");
    for f in ["summary.csv", "summary.json", "table1.md"] {
        assert_same(&d.join("a1").join(f), &d.join("a2").join(f));
    }
    let mut logs = 0;
    for e in fs::read_dir(d.join("a1/runs")).unwrap() {
        let p = e.unwrap().path();
        let other = d.join("a2/runs").join(p.file_name().unwrap());
        assert!(
            fs::read(&p).unwrap() == fs::read(&other).unwrap(),
            "{} differs",
            p.display()
        );
        if p.extension().is_some_and(|x| x == "mcap") {
            logs += 1;
            let topics = sins_cli::mcap::read_topics(&p).unwrap();
            let (errors, predicted) = (&topics["/errors"], &topics["/analytic"]);
            assert_eq!(errors.len(), predicted.len(), "{}", p.display());
            for ((t, e), (tp, a)) in errors.iter().zip(predicted) {
                assert_eq!((t, &e["timestamp"]), (tp, &a["timestamp"]));
            }
        }
    }
    assert_eq!(logs, 16);
    let doc: serde_json::Value = serde_json::from_str(&read(&d.join("a1/summary.json"))).unwrap();
    assert_eq!(doc["sweep"]["analytic"], true);
    assert_eq!(json["sweep"]["analytic"], false);
    let rows = doc["runs"].as_array().unwrap();
    assert_eq!(rows.len(), 16);
    let plain = runs;
    for pair in rows.chunks(2) {
        let (a, b) = (pair[0].as_object().unwrap(), pair[1].as_object().unwrap());
        assert_eq!((&a["seed"], &b["seed"]), (&0.into(), &1.into()));
        assert_ne!(a["run_id"], b["run_id"]);
        // The seed-0 run: the plain sweep's row, then the pred_ columns.
        let want = plain
            .iter()
            .find(|r| r["run_id"] == a["run_id"])
            .expect("the seed-0 run is in the plain sweep")
            .as_object()
            .unwrap();
        let keys: Vec<&String> = a.keys().collect();
        assert_eq!(keys[..want.len()], want.keys().collect::<Vec<_>>()[..]);
        for (k, v) in want {
            assert_eq!(&a[k], v, "{k}");
        }
        assert_eq!(a.len(), want.len() + 72);
        assert!(keys[want.len()..].iter().all(|k| k.starts_with("pred_")));
        // One prediction for both seeds.
        for k in &keys[want.len()..] {
            assert_eq!(a[k.as_str()], b[k.as_str()], "{k}");
        }
    }
    let csv = read(&d.join("a1/summary.csv"));
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert_eq!(header.len(), 16 + 96 + 72);
    assert_eq!(header[16 + 96], "pred_max_roll_err_deg");
    // The plot overlays the predictions.
    let (code, _, err) = sinsrot(&d, &["plot", "a1", "--out", "afigs"]);
    assert_eq!(code, 0, "{err}");
    let svg = read(&d.join("afigs/roll_err.svg"));
    assert_eq!(svg.matches(r#"class="predicted""#).count(), 16);
    assert!(svg.contains(" (predicted)</text>"));
}

#[test]
fn resume_after_interruption_gives_the_uninterrupted_files() {
    resume_case("cli_resume", &[]);
}

#[test]
fn resume_with_analytic_gives_the_uninterrupted_files() {
    // Two runs per combination (they share a prediction); without logs a run whose
    // prediction another chunk made takes it from the sweep's cache.
    resume_case("cli_resume_analytic", &["--analytic", "--runs", "2"]);
}

/// A sweep with `extra` flags, interrupted and resumed, against the same sweep run at once;
/// returns the directory (`full/` and `part/` in it).
fn resume_case(name: &str, extra: &[&str]) -> std::path::PathBuf {
    let d = scratch_dir(name);
    fn joined<'a>(a: &[&'a str], b: &[&'a str]) -> Vec<&'a str> {
        [a, b].concat()
    }
    let with = |more: &[&'static str]| joined(extra, more);
    let (c, _, e) = small_sweep(&d, "full", &with(&["--jobs", "2", "--no-mcap"]));
    assert_eq!(c, 0, "{e}");
    // Interrupt a sweep for real with SIGINT once some runs are done.
    let bin = sinsrot_workspace::sinsrot_bin();
    let mut child = std::process::Command::new(&bin)
        .args(SMALL_SWEEP)
        .args(extra)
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
        assert!(done < 8 * 2, "interrupted before the end");
        assert!(
            !d.join("part/summary.csv").exists(),
            "no summary after an interrupt"
        );
    } else {
        // The sweep finished before the signal arrived; resume must still work.
        assert_eq!(status.code(), Some(0));
    }
    let (c, _, e) = small_sweep(&d, "part", &with(&["--jobs", "2", "--no-mcap", "--resume"]));
    assert_eq!(c, 0, "{e}");
    for f in ["summary.csv", "summary.json", "table1.md"] {
        assert_same(&d.join("full").join(f), &d.join("part").join(f));
    }
    // Resuming with the other --analytic setting is refused, naming the flag; nothing
    // changes.
    let before = read(&d.join("part/summary.csv"));
    // The same flags with the other --analytic setting.
    let mut flip: Vec<&str> = extra
        .iter()
        .copied()
        .filter(|a| *a != "--analytic")
        .collect();
    if !extra.contains(&"--analytic") {
        flip.push("--analytic");
    }
    let flip = [&flip[..], &["--no-mcap", "--resume"]].concat();
    let (c, _, e) = small_sweep(&d, "part", &flip);
    assert_eq!(c, 2, "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(
        e.contains("--analytic") && e.contains("--force") && e.contains("part"),
        "{e}"
    );
    assert_eq!(read(&d.join("part/summary.csv")), before);
    d
}

/// The cells of one CSV line (quoted cells unquoted, `""` inside them a `"`).
fn csv_cells(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            c => cur.push(c),
        }
    }
    out.push(cur);
    out
}

/// A summary.csv as rows of (column, text).
fn csv_rows(p: &Path) -> Vec<Vec<(String, String)>> {
    let text = read(p);
    let mut lines = text.lines();
    let header = csv_cells(lines.next().unwrap());
    lines
        .map(|l| header.iter().cloned().zip(csv_cells(l)).collect())
        .collect()
}

/// `--vary` gives the rows of the same runs made one by one with `--set`: every parameter
/// and statistic as the same text (Rust's shortest round-trip form, so the same bits), every
/// delta the run's statistic minus its twin's (tilts zero) in f64; the varied keys are
/// columns after the parameter columns, a list as its TOML literal. `--jobs` does not change
/// the files.
#[test]
fn sweep_with_vary_equals_the_runs_one_by_one_with_set() {
    let d = scratch_dir("cli_vary");
    let sweep = |out: &str, jobs: &str| {
        sinsrot(
            &d,
            &[
                "sweep",
                "--motion",
                "land",
                "--gyro",
                "0.5",
                "--tilt",
                "1.2,1.3,1.5",
                "--duration",
                "60",
                "--vary",
                "turntable.rate_dps=3;6",
                "--vary",
                "imu.accel.bias_ug=[10,10,10];[100, 100, 100]",
                "--no-mcap",
                "--jobs",
                jobs,
                "--out",
                out,
            ],
        )
    };
    let (c, table1, e) = sweep("v1", "1");
    assert_eq!(c, 0, "{e}");
    let (c, table2, e) = sweep("v2", "2");
    assert_eq!(c, 0, "{e}");
    assert_eq!(table1, table2);
    for f in ["summary.csv", "summary.json", "table1.md"] {
        assert_same(&d.join("v1").join(f), &d.join("v2").join(f));
    }
    // The table's labels name the varied keys.
    assert!(
        table1.contains("imu.accel.bias_ug=[100.0, 100.0, 100.0]"),
        "{table1}"
    );
    let rows = csv_rows(&d.join("v1/summary.csv"));
    assert_eq!(rows.len(), 4);
    let names: Vec<&str> = rows[0].iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(
        names[14..19],
        [
            "duration_s",
            "seed",
            "turntable.rate_dps",
            "imu.accel.bias_ug",
            "max_roll_err_deg"
        ]
    );
    assert_eq!(names.len(), 16 + 2 + 96);
    let json: serde_json::Value = serde_json::from_str(&read(&d.join("v1/summary.json"))).unwrap();
    assert_eq!(
        json["runs"][3]["imu.accel.bias_ug"],
        "[100.0, 100.0, 100.0]"
    );
    assert_eq!(json["runs"][3]["turntable.rate_dps"], 6.0);
    assert_eq!(json["sweep"]["vary"][1]["key"], "imu.accel.bias_ug");
    // Expansion order: the first axis outermost.
    let mut i = 0;
    for rate in ["3", "6"] {
        for bias in ["[10,10,10]", "[100, 100, 100]"] {
            let one = |out: &str, tilt: &str| {
                let (c, _, e) = sinsrot(
                    &d,
                    &[
                        "run",
                        "land",
                        "--set",
                        "imu.gyro.bias_dph=[0.5, 0.5, 0.5]",
                        "--set",
                        &format!("turntable.tilt_gs_deg={tilt}"),
                        "--set",
                        "duration_s=60",
                        "--set",
                        &format!("turntable.rate_dps={rate}"),
                        "--set",
                        &format!("imu.accel.bias_ug={bias}"),
                        "--no-mcap",
                        "--out",
                        out,
                    ],
                );
                assert_eq!(c, 0, "{e}");
                csv_rows(&d.join(out).join("summary.csv")).remove(0)
            };
            let run = one(&format!("r{i}"), "[1.2, 1.3, 1.5]");
            let twin = one(&format!("t{i}"), "[0, 0, 0]");
            let row = &rows[i];
            let get = |r: &[(String, String)], k: &str| {
                r.iter()
                    .find(|(n, _)| n == k)
                    .map(|(_, v)| v.clone())
                    .unwrap()
            };
            for (k, v) in &run {
                assert_eq!(&get(row, k), v, "run {i}: {k}");
            }
            for (k, v) in &run[16..] {
                let delta: f64 = v.parse::<f64>().unwrap() - get(&twin, k).parse::<f64>().unwrap();
                assert_eq!(
                    get(row, &format!("delta_{k}")),
                    format!("{delta:?}"),
                    "run {i}: delta_{k}"
                );
            }
            assert_eq!(get(row, "turntable.rate_dps"), format!("{rate}.0"));
            assert!(get(row, "imu.accel.bias_ug").starts_with("[10"), "{row:?}");
            i += 1;
        }
    }
}

/// `--vary` through an interrupted and resumed sweep; resuming with other varied keys is
/// refused, naming the flag and the keys.
#[test]
fn resume_with_vary_gives_the_uninterrupted_files() {
    let vary = ["--vary", "imu.accel.bias_ug=[10,10,10];[100,100,100]"];
    let d = resume_case("cli_resume_vary", &vary);
    let before = read(&d.join("part/summary.csv"));
    // The same runs (the same scenarios) set with --set instead: the rows lack the column.
    let (c, _, e) = small_sweep(
        &d,
        "part",
        &[
            "--set",
            "imu.accel.bias_ug=[10,10,10]",
            "--no-mcap",
            "--resume",
        ],
    );
    assert_eq!(c, 2, "{e}");
    assert_eq!(e.trim_end().lines().count(), 1, "{e}");
    assert!(
        e.contains("--vary") && e.contains("imu.accel.bias_ug") && e.contains("--force"),
        "{e}"
    );
    assert_eq!(read(&d.join("part/summary.csv")), before);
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
    assert!(
        !md.contains("(predicted)"),
        "no prediction without --analytic"
    );

    // With --analytic every run has its predicted row, labelled by grade, and the figures
    // draw the prediction.
    let (code, out, err) = sinsrot(
        &d,
        &[
            "reproduce",
            "--duration",
            "120",
            "--analytic",
            "--out",
            "rep-a",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let md = read(&d.join("rep-a/table1.md"));
    for label in [
        "| Static motion (predicted) |",
        "| Land-motion (predicted) |",
        "| Air-motion (predicted) |",
        "| Static, gyro 1°/h (predicted) |",
        "| Static, gyro 0.1°/h (predicted) |",
        "| Static, gyro 1°/h (misalignment only) |",
        "| Static, gyro 0.1°/h (misalignment only) |",
    ] {
        assert!(md.contains(label), "table1.md lacks {label}");
    }
    assert!(out.contains("Static, gyro 0.1°/h (predicted)"), "{out}");
    let svg = read(&d.join("rep-a/figures/heading_err.svg"));
    assert!(
        svg.contains("(predicted)"),
        "the figure draws the prediction"
    );
}

/// `reproduce` also runs Table 1 under every reading of the paper's set-up: each of the seven
/// computers with the tilt on all sensors and on the gyros only, on static, land straight,
/// land with turns and air, in its own sweep directories, with a row each in table1.md, the
/// closest reading of every paper cell and what the numbers imply; the rows of the
/// equivalent model stay as they were. `--resume` finishes nothing new and writes the same
/// report; `--analytic` adds the predicted column.
#[test]
fn reproduce_writes_every_interpretation() {
    let d = scratch_dir("cli_reproduce_interpretations");
    let (code, out, err) = sinsrot(&d, &["reproduce", "--duration", "60", "--out", "rep"]);
    assert_eq!(code, 0, "{err}");
    let md = read(&d.join("rep/table1.md"));
    let readings = [
        "equivalent (the paper's model)",
        "physical, calibrated exactly",
        "physical, calibrated, residuals 10″",
        "physical, calibrated, residuals 60″",
        "physical, calibrated, residuals 300″",
        "physical, uncalibrated, aligned",
        "physical, uncalibrated, body-initialised",
    ];
    // The tables by motion state come before the closest readings, which repeat some rows.
    let tables = md.split("### Closest").next().unwrap();
    for r in readings {
        for tilt in ["all sensors", "gyros only"] {
            for motion in ["static", "land, straight", "land, turns", "air"] {
                let row = format!("| {r} | {tilt} | {motion} |");
                assert_eq!(tables.matches(&row).count(), 1, "table1.md: {row}");
            }
            assert!(out.contains(&format!("{r}; tilt on {tilt}")), "{out}");
        }
    }
    // The equivalent model's rows of before, with their labels.
    assert!(md.contains("| Static motion | Roll error | 0.0131 | Static motion |"));
    assert!(md.contains("| Static, gyro 1°/h (misalignment only) |"));
    // One closest reading per paper cell, and the paragraph on what they imply.
    let closest = md
        .split("### Closest interpretation of each paper cell")
        .nth(1)
        .and_then(|t| t.split("###").next())
        .expect("closest table");
    assert_eq!(closest.lines().filter(|l| l.starts_with("| ")).count(), 16);
    assert!(md.contains("### What the paper's numbers imply"));
    assert!(md.contains("Land, turns: the same with a 90° right turn every 5 min"));
    assert!(md.contains("Duration 60 s instead of the paper's 1 h."));
    assert!(!md.contains("pred."), "no prediction without --analytic");
    // Each sweep in its directory: 3 motions × 14 readings, and 14 with turns.
    for (dir, runs) in [("motions", 42), ("land-turns", 14)] {
        let csv = read(&d.join("rep/interpretations").join(dir).join("summary.csv"));
        assert_eq!(csv.lines().count(), runs + 1, "{dir}");
        assert!(csv.contains("turntable.tilted_sensors"), "{dir}");
    }
    assert!(
        out.contains("closest interpretation of each paper cell"),
        "{out}"
    );

    // Resumed: every run is there, so the report is the same.
    let before = read(&d.join("rep/table1.md"));
    let (code, _, err) = sinsrot(
        &d,
        &["reproduce", "--duration", "60", "--out", "rep", "--resume"],
    );
    assert_eq!(code, 0, "{err}");
    assert_eq!(read(&d.join("rep/table1.md")), before);

    let (code, _, err) = sinsrot(
        &d,
        &[
            "reproduce",
            "--duration",
            "60",
            "--analytic",
            "--out",
            "rep-a",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let md = read(&d.join("rep-a/table1.md"));
    assert!(
        md.contains("| Roll error (°) | pred. |"),
        "predicted column"
    );
}

/// A bad `turntable.tilted_sensors` is refused with exit status 2 and one line naming the
/// key, the value and the allowed words, from a file and from `--set`.
#[test]
fn a_bad_tilted_sensors_value_exits_2_naming_it() {
    let d = scratch_dir("cli_tilted_sensors");
    fs::write(
        d.join("bad.toml"),
        "[turntable]\ntilted_sensors = \"accels\"\n",
    )
    .unwrap();
    for args in [
        &["run", "bad.toml", "--out", "o"][..],
        &[
            "run",
            "static",
            "--set",
            "turntable.tilted_sensors=accels",
            "--out",
            "o",
        ],
        &[
            "sweep",
            "--vary",
            "turntable.tilted_sensors=all;accels",
            "--out",
            "o",
        ],
    ] {
        let (code, _, err) = sinsrot(&d, args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err:?}");
        for n in ["turntable.tilted_sensors", "accels", "\"all\"", "\"gyros\""] {
            assert!(err.contains(n), "{args:?}: `{n}` missing from {err:?}");
        }
        assert!(!d.join("o").join("summary.csv").exists(), "{args:?}");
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

/// `sinsrot run … | head` closes the pipe before the table is printed: that is the reader's
/// choice, not a failure. The command ends normally with its files written, and nothing
/// panics (Rust's `print!` would panic on the broken pipe).
#[test]
fn a_closed_stdout_pipe_is_not_a_failure() {
    let d = scratch_dir("closed-pipe");
    let mut child = std::process::Command::new(sinsrot_workspace::sinsrot_bin())
        .args([
            "run",
            "static",
            "--set",
            "duration_s=2",
            "--no-mcap",
            "--out",
            "o",
        ])
        .current_dir(&d)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run sinsrot");
    // Close the read end before the child writes anything: every write then fails with EPIPE.
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait for sinsrot");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(d.join("o/summary.csv").is_file() && d.join("o/summary.json").is_file());
}

/// Peak resident memory of `sinsrot args` (run in `dir` to its end, exit status 0), KiB:
/// ru_maxrss as the kernel reaps it, measured by the `peak-rss` tool of this package. Not by
/// a `wait4` here: a child of this test process inherits its peak across exec, and that grows
/// with the tests running beside it (`tests/support/peak_rss.rs`).
fn peak_rss(dir: &Path, args: &[&str]) -> i64 {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_peak-rss"))
        .arg(sinsrot_workspace::sinsrot_bin())
        .args(args)
        .current_dir(dir)
        .output()
        .expect("start peak-rss");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "peak-rss sinsrot {args:?}: {text}");
    let (kib, status) = text.trim().split_once(' ').expect("`KIB STATUS`");
    assert_eq!(status, "0", "sinsrot {args:?}: status {status}");
    kib.parse().expect("a peak in KiB")
}

/// `sinsrot tolerance` streams: its peak memory does not grow with the run. A budget over
/// the run needs the cost along each searched direction at every logged instant (1 Hz);
/// keeping the probes' series (as it once did) took 7.4 MiB more per run-hour for `horiz`
/// on one axis, so a 3 h run peaked at ~2.5× a 1 h run; folded instant by instant, the
/// memory is the stretch of instants in flight and the probes' states, whatever the
/// length. So the 3 h peak must be within 1.2× the 1 h peak (the brief's bound; a process's
/// peak varies by a few per cent with the allocator), for a budget over the run and a
/// final_ one. A 5 Hz IMU keeps the runs short in CPU time; the memory is per logged
/// instant, which the IMU rate does not change.
#[cfg(unix)]
#[test]
fn tolerance_memory_does_not_grow_with_the_run() {
    let d = scratch_dir("cli_tolerance_memory");
    for budget in ["horiz_err_m=20", "final_horiz_err_m=20"] {
        let peak = |hours: u32| {
            let duration = format!("duration_s={}", 3600 * hours);
            let out = format!("out{hours}");
            peak_rss(
                &d,
                &[
                    "tolerance",
                    "static",
                    "--set",
                    "nav.mode=physical",
                    "--set",
                    "imu.rate_hz=5",
                    "--set",
                    "output.log_rate_hz=1",
                    "--set",
                    &duration,
                    "--budget",
                    budget,
                    "--jobs",
                    "1",
                    "--force",
                    "--out",
                    &out,
                ],
            )
        };
        let (one, three) = (peak(1), peak(3));
        assert!(
            one > 0 && (three as f64) <= 1.2 * one as f64,
            "{budget}: peak {three} KiB at 3 h against {one} KiB at 1 h"
        );
    }
}

/// `sinsrot tolerance`: every reported tolerance is confirmed by the simulation at that
/// residual, whose cost must equal the budget within 5%: the model follows the simulation
/// within 2% of a quantity's peak in this regime (tests/analytic.rs), and at a tolerance the
/// cost's peak is the budget, so 2% plus the quadratic form's remainder (≤ r²/12 ≈ 3e-7
/// relative, `sins_core::tolerance`) is inside 5%. Bad input is one line with exit status 2.
#[test]
fn tolerance_reports_confirmed_tolerances_and_refuses_bad_budgets() {
    let d = scratch_dir("cli_tolerance");
    let base = [
        "tolerance",
        "static",
        "--set",
        "nav.mode=physical",
        "--set",
        "duration_s=900",
    ];
    let (code, out, err) = sinsrot(
        &d,
        &[
            &base[..],
            &["--budget", "heading_err_deg=0.005", "--out", "t"],
        ]
        .concat(),
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("worst direction"), "{out}");
    let doc: serde_json::Value = serde_json::from_str(&read(&d.join("t/tolerance.json"))).unwrap();
    assert!(read(&d.join("t/tolerance.md")).contains("| g-s α"));
    let limit = doc["budget"]["limit"].as_f64().unwrap();
    let mut confirmed = 0;
    let worst = doc["worst_direction"]["tolerance_arcsec"].as_f64().unwrap();
    for row in doc["angles"]
        .as_array()
        .unwrap()
        .iter()
        .chain([&doc["worst_direction"]])
    {
        let Some(tol) = row["tolerance_arcsec"].as_f64() else {
            continue;
        };
        // The worst direction is at most every single angle's tolerance.
        assert!(worst <= tol * (1.0 + 1e-9), "worst {worst}″ above {tol}″");
        let sim = row["simulated"].as_f64().unwrap();
        assert!(
            (sim - limit).abs() <= 0.05 * limit,
            "{row}: simulated {sim} against {limit}"
        );
        confirmed += 1;
    }
    // The g-s γ residual turns the reported heading by itself: its tolerance is the budget,
    // 0.005° = 18″, to first order (the product terms are ~1e-4 of it).
    let gamma = doc["angles"][2]["tolerance_arcsec"].as_f64().unwrap();
    assert!((gamma - 18.0).abs() < 0.05 * 18.0, "γ: {gamma}″");
    assert!(confirmed >= 6, "{doc}");
    for (args, want) in [
        (&["--budget", "heading_err_dg=1"][..], "unknown quantity"),
        (&["--budget", "rms_heading_err_deg=1"][..], "no maximum"),
        (&["--budget", "heading_err_deg=-1"][..], "finite bound > 0"),
    ] {
        let (code, _, err) = sinsrot(&d, &[&base[..], args, &["--out", "bad"]].concat());
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(want) && err.contains("allowed"), "{err}");
    }
    let (code, _, err) = sinsrot(
        &d,
        &[
            "tolerance",
            "static",
            "--budget",
            "heading_err_deg=1",
            "--out",
            "eq",
        ],
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("nav.mode") && err.contains("physical"),
        "{err}"
    );
    assert!(!d.join("bad").exists() && !d.join("eq").exists());
}

/// The sweep log policy: by default only the first Monte Carlo seed of each combination
/// writes an MCAP log (8 combinations × 3 seeds here: 8 logs, each the log `--logs all`
/// writes for that run, byte for byte); `--logs all` writes one per run, `--logs none` none;
/// the summaries are the same whichever policy, and a resumed sweep ends with the same files.
#[test]
fn a_sweep_logs_the_first_seed_of_each_combination_by_default() {
    let d = scratch_dir("cli_sweep_logs");
    let mcaps = |dir: &str| -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(d.join(dir).join("runs"))
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n.ends_with(".mcap"))
            .collect();
        v.sort();
        v
    };
    let seeds = ["--runs", "3"];
    let (c, _, e) = small_sweep(&d, "first", &seeds);
    assert_eq!(c, 0, "{e}");
    let (c, _, e) = small_sweep(&d, "all", &[&seeds[..], &["--logs", "all"]].concat());
    assert_eq!(c, 0, "{e}");
    let (c, _, e) = small_sweep(&d, "none", &[&seeds[..], &["--logs", "none"]].concat());
    assert_eq!(c, 0, "{e}");
    let (first, all) = (mcaps("first"), mcaps("all"));
    assert_eq!(all.len(), 24, "{all:?}");
    assert_eq!(first.len(), 8, "{first:?}");
    assert!(mcaps("none").is_empty());
    let summary: serde_json::Value =
        serde_json::from_str(&read(&d.join("first/summary.json"))).unwrap();
    for run in summary["runs"].as_array().unwrap() {
        let name = format!("{}.mcap", run["run_id"].as_str().unwrap());
        assert_eq!(
            first.contains(&name),
            run["seed"].as_u64() == Some(0),
            "{name}"
        );
    }
    for f in &first {
        let (a, b) = (d.join("first/runs").join(f), d.join("all/runs").join(f));
        assert!(
            fs::read(&a).unwrap() == fs::read(&b).unwrap(),
            "{f} differs"
        );
    }
    for f in ["summary.csv", "summary.json", "table1.md"] {
        assert_same(&d.join("first").join(f), &d.join("all").join(f));
        assert_same(&d.join("first").join(f), &d.join("none").join(f));
    }
    // Resuming a sweep that lost half its runs writes the same files again.
    let runs = d.join("first/runs");
    for (k, e) in fs::read_dir(&runs).unwrap().enumerate() {
        let p = e.unwrap().path();
        if k % 2 == 0 && p.extension().is_some_and(|x| x == "json") {
            let mcap = p.with_extension("mcap");
            fs::remove_file(&p).unwrap();
            let _ = fs::remove_file(mcap);
        }
    }
    let (c, _, e) = small_sweep(&d, "first", &[&seeds[..], &["--resume"]].concat());
    assert_eq!(c, 0, "{e}");
    assert_eq!(mcaps("first"), first);
    assert_same(&d.join("first/summary.json"), &d.join("all/summary.json"));
    let (c, _, e) = small_sweep(&d, "bad", &[&seeds[..], &["--logs", "some"]].concat());
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("--logs") && e.contains("first"), "{e}");
}

/// `sinsrot budget`: the four outputs, a verified budget identical whatever the thread count
/// (each simulation is a job of its own, seeded by its index, so scheduling cannot change
/// it), every verified row agreeing (the criteria of tests/budget.rs), and bad input refused
/// with one line naming the flag, the value and what is allowed, writing nothing.
#[test]
fn budget_writes_its_outputs_verifies_and_refuses_bad_flags() {
    let d = scratch_dir("cli_budget");
    let base = ["budget", "static", "--set", "duration_s=120"];
    let mut csvs = Vec::new();
    for jobs in ["1", "2"] {
        let out = format!("b{jobs}");
        let (code, stdout, err) = sinsrot(
            &d,
            &[
                &base[..],
                &["--verify", "--runs", "20", "--jobs", jobs, "--out", &out],
            ]
            .concat(),
        );
        assert_eq!(code, 0, "{err}");
        assert!(stdout.contains("total (RSS of 1σ)"), "{stdout}");
        for f in ["budget.md", "budget.csv", "budget.json", "budget_horiz.svg"] {
            assert!(d.join(&out).join(f).is_file(), "{f}");
        }
        csvs.push(d.join(&out).join("budget.csv"));
    }
    assert_same(&csvs[0], &csvs[1]);
    let doc: serde_json::Value = serde_json::from_str(&read(&d.join("b1/budget.json"))).unwrap();
    let rows = doc["rows"].as_array().unwrap();
    // The paper preset's 15 sources (3 gyro biases; 3 accelerometer biases, scale factors,
    // misalignments and Gauss-Markov biases), the sensor-product row, two totals.
    let labels: Vec<&str> = rows.iter().map(|r| r["source"].as_str().unwrap()).collect();
    assert_eq!(rows.len(), 18, "{labels:?}");
    for r in rows {
        let agrees = r["agrees"].as_str().unwrap();
        let kind = r["kind"].as_str().unwrap();
        match kind {
            "mean" | "sigma" => assert_eq!(agrees, "yes", "{r}"),
            _ => assert_eq!(agrees, "", "{r}"),
        }
    }
    let svg = read(&d.join("b1/budget_horiz.svg"));
    assert!(svg.starts_with("<?xml") && svg.contains("gyro z bias"));
    for (args, want) in [
        (
            &["--sort", "altitude"][..],
            "--sort: unknown quantity 'altitude'",
        ),
        (&["--at", "121"][..], "--at: 121 s is outside the run"),
        (&["--at=-5"][..], "--at: -5 s is outside the run"),
        (&["--at", "soon"][..], "--at: 'soon' is not a number"),
        (&["--verify", "--runs", "0"][..], "--runs: 0"),
    ] {
        let (code, _, err) = sinsrot(&d, &[&base[..], args, &["--out", "bad"]].concat());
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(
            err.contains(want) && err.contains("allowed"),
            "{args:?}: {err}"
        );
    }
    assert!(!d.join("bad").exists());
}

/// `--scheme continuous` commands the table exactly as the static scenario's own
/// `schedule = "continuous"` at 6 °/s: every statistic of the summaries is the same text
/// (shortest round-trip decimals, so the same bits), and the `scheme` column reads
/// `continuous` in both.
#[test]
fn scheme_continuous_is_schedule_continuous_bit_for_bit() {
    let d = scratch_dir("cli_scheme_same");
    let short = ["--set", "duration_s=120", "--no-mcap"];
    let mut a = vec!["run", "static", "--out", "a"];
    a.extend(short);
    let mut b = vec!["run", "static", "--scheme", "continuous", "--out", "b"];
    b.extend(short);
    for args in [&a, &b] {
        let (code, _, err) = sinsrot(&d, args);
        assert_eq!(code, 0, "{args:?}: {err}");
    }
    // Every column but the run id (a hash of the scenario's text, which differs).
    let (ra, rb) = (
        csv_rows(&d.join("a/summary.csv")),
        csv_rows(&d.join("b/summary.csv")),
    );
    assert_eq!(ra[0][1..], rb[0][1..]);
    assert_eq!(ra[0].len(), rb[0].len());
    let get = |k: &str| rb[0].iter().find(|(n, _)| n == k).unwrap().1.clone();
    assert_eq!(get("scheme"), "continuous");
    assert_eq!(get("rotation_rate_dps"), "6.0");
}

/// `tolerance` and `budget` take `--scheme` (and `--scheme-file`) as `run` does, applied before
/// `--set`: `--scheme 16-position-improved` writes the same files, byte for byte, as its
/// spelling in keys (`turntable.schedule = "none"`, `turntable.scheme = …`), and a scheme
/// beside a scheme file is refused with exit 2.
#[test]
fn tolerance_and_budget_take_a_scheme_as_run_does() {
    let d = scratch_dir("cli_scheme_tolerance_budget");
    let common = [
        "--set",
        "duration_s=60",
        "--set",
        "turntable.structure=traditional",
        "--set",
        "nav.mode=physical",
    ];
    let by_flag = ["--scheme", "16-position-improved"];
    let by_keys = [
        "--set",
        "turntable.schedule=none",
        "--set",
        "turntable.scheme=16-position-improved",
    ];
    for (cmd, extra, file) in [
        (
            "tolerance",
            &["--budget", "heading_err_deg=0.01"][..],
            "tolerance.json",
        ),
        ("budget", &[][..], "budget.csv"),
    ] {
        let mut texts = Vec::new();
        for (out, spelling) in [("flag", &by_flag[..]), ("keys", &by_keys[..])] {
            let out = format!("{cmd}-{out}");
            let mut args = vec![cmd, "static", "--out", out.as_str()];
            args.extend(spelling);
            args.extend(common);
            args.extend(extra);
            let (code, _, err) = sinsrot(&d, &args);
            assert_eq!(code, 0, "{args:?}: {err}");
            texts.push(std::fs::read(d.join(&out).join(file)).unwrap());
        }
        assert!(
            texts[0] == texts[1],
            "{cmd}: {file} differs between --scheme and its keys"
        );
        let (code, _, err) = sinsrot(
            &d,
            &[
                cmd,
                "static",
                "--scheme",
                "4-stage",
                "--scheme-file",
                "x.toml",
            ],
        );
        assert_eq!(code, 2, "{cmd}: {err}");
        assert!(err.contains("--scheme-file"), "{cmd}: {err}");
    }
}

/// A sweep over schemes: one run per scheme, the `scheme` column naming each.
#[test]
fn sweep_over_schemes_has_a_scheme_column() {
    let d = scratch_dir("cli_scheme_sweep");
    let (code, _, err) = sinsrot(
        &d,
        &[
            "sweep",
            "--motion",
            "static",
            "--scheme",
            "continuous,reciprocating,indexed",
            "--duration",
            "60",
            "--logs",
            "none",
            "--out",
            "s",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let rows = csv_rows(&d.join("s/summary.csv"));
    let schemes: Vec<&str> = rows
        .iter()
        .map(|r| r.iter().find(|(k, _)| k == "scheme").unwrap().1.as_str())
        .collect();
    assert_eq!(schemes, ["continuous", "reciprocating", "indexed"]);
}

/// Bad schemes: exit 2 and one line naming the key, the value and what is allowed; a
/// dual-axis scheme with the accelerometers off the inner gimbal's sensor frame is refused.
#[test]
fn bad_schemes_exit_2_naming_the_key() {
    let d = scratch_dir("cli_scheme_bad");
    let step = |body: &str| format!("[[steps]]\n{body}\n");
    let files = [
        (
            "zero.toml",
            step("axis = \"inner\"\nangle_deg = 0\nrate_dps = 6"),
            vec!["turntable.steps[0].angle_deg", "0", "non-zero"],
        ),
        (
            "dwell.toml",
            step("axis = \"inner\"\nangle_deg = 90\nrate_dps = 6\ndwell_before_s = -2"),
            vec!["turntable.steps[0].dwell_before_s", "-2", "[0, 86400] s"],
        ),
        (
            "axis.toml",
            step("axis = \"side\"\nangle_deg = 90\nrate_dps = 6"),
            vec!["turntable.steps[0].axis", "side", "\"inner\", \"outer\""],
        ),
        (
            "rate.toml",
            step("axis = \"inner\"\nangle_deg = 90\nrate_dps = 720"),
            vec!["turntable.steps[0].rate_dps", "720", "(0, 360] °/s"],
        ),
        (
            "outer.toml",
            step("axis = \"outer\"\nangle_deg = 90\nrate_dps = 6"),
            vec!["turntable.steps[0].axis", "outer", "traditional"],
        ),
        (
            "empty.toml",
            "steps = []\n".to_string(),
            vec!["turntable.steps", "[]", "at least one"],
        ),
        (
            "other.toml",
            "[[step]]\naxis = \"inner\"\n".to_string(),
            vec!["step", "steps"],
        ),
    ];
    for (name, text, _) in &files {
        fs::write(d.join(name), text).unwrap();
    }
    let mut cases: Vec<(Vec<String>, Vec<&str>)> = files
        .iter()
        .map(|(name, _, needles)| {
            let args = ["run", "static", "--scheme-file", name, "--out", "o"];
            (
                args.iter().map(|s| s.to_string()).collect(),
                needles.clone(),
            )
        })
        .collect();
    let more: [(&[&str], &[&str]); 4] = [
        (
            &[
                "run",
                "static",
                "--scheme",
                "8-position",
                "--set",
                "turntable.structure=traditional",
                "--set",
                "turntable.tilted_sensors=gyros",
                "--out",
                "o",
            ],
            &[
                "turntable.tilted_sensors",
                "gyros",
                "\"all\" with a dual-axis",
            ],
        ),
        (
            &["run", "static", "--scheme", "8-position", "--out", "o"],
            &[
                "turntable.scheme",
                "8-position",
                "structure = \"traditional\"",
            ],
        ),
        (
            &[
                "run",
                "static",
                "--scheme",
                "continuous",
                "--set",
                "turntable.max_accel_dps2=2000",
                "--out",
                "o",
            ],
            &["turntable.max_accel_dps2", "2000", "(0, 1000] °/s²"],
        ),
        (
            &[
                "sweep",
                "--motion",
                "static",
                "--scheme",
                "9-position",
                "--out",
                "o",
            ],
            &["--scheme", "9-position", "16-position-improved"],
        ),
    ];
    for (args, needles) in more {
        cases.push((
            args.iter().map(|s| s.to_string()).collect(),
            needles.to_vec(),
        ));
    }
    for (args, needles) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (code, _, err) = sinsrot(&d, &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{args:?}: one line, got {err:?}"
        );
        for n in needles {
            assert!(err.contains(n), "{args:?}: `{n}` missing from {err:?}");
        }
        assert!(!d.join("o/summary.csv").exists(), "{args:?}: no output");
    }
}

/// `sinsrot compare-schemes`: every preset under the three cases (24 runs) in compare.md,
/// compare.json and a set of figures per case; per cycle, a dual-axis scheme leaves nothing
/// of the constant biases (the engine's cycle mean, exact to the rounding of its 10⁴
/// interval means: 1e-12 of the 0.01 °/h bias) and a single-axis one the vertical bias
/// (0.01 °/h along z, within the same rounding); the prediction is beside every run. A bad
/// `--hours` is refused with one line, writing nothing.
#[test]
fn compare_schemes_writes_every_scheme_under_every_case() {
    let d = scratch_dir("cli_compare");
    let (code, stdout, err) = sinsrot(&d, &["compare-schemes", "--hours", "0.2", "--out", "c"]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("## What it answers"), "{stdout}");
    let doc: serde_json::Value = serde_json::from_str(&read(&d.join("c/compare.json"))).unwrap();
    let runs = doc["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 8 * 3);
    for r in runs.iter().filter(|r| r["case"] == "biases") {
        let Some(g) = r["cycle_gyro_drift_b_dph"].as_array() else {
            assert_eq!(r["scheme"], "dual-continuous", "{r}");
            continue;
        };
        let g: Vec<f64> = g.iter().map(|x| x.as_f64().unwrap()).collect();
        let z = if r["axes"] == 1 { 0.01 } else { 0.0 };
        let want = [0.0, 0.0, z];
        for k in 0..3 {
            assert!((g[k] - want[k]).abs() < 1e-12 * 0.01, "{r}");
        }
        assert!(r["pred_max_horiz_err_m"].as_f64().unwrap() > 0.0);
    }
    for case in ["biases", "scale-misalignment", "biases-tilted"] {
        for f in ["horiz_err.svg", "heading_err.svg"] {
            assert!(d.join("c").join(case).join(f).is_file(), "{case}/{f}");
        }
    }
    let (code, _, err) = sinsrot(&d, &["compare-schemes", "--hours", "0", "--out", "bad"]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("--hours") && err.contains("(0, 720]"), "{err}");
    assert!(!d.join("bad").exists());
}

/// `sinsrot plot` of a sweep over schemes tells the runs apart by their scheme: every
/// legend names it.
#[test]
fn plot_of_a_scheme_sweep_labels_each_scheme() {
    let d = scratch_dir("cli_scheme_plot");
    let (code, _, err) = sinsrot(
        &d,
        &[
            "sweep",
            "--motion",
            "static",
            "--scheme",
            "4-stage,16-position-improved",
            "--set",
            "turntable.structure=traditional",
            "--duration",
            "60",
            "--out",
            "s",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = sinsrot(&d, &["plot", "s", "--out", "p"]);
    assert_eq!(code, 0, "{err}");
    let svg = read(&d.join("p/horiz_err.svg"));
    for scheme in ["4-stage (static-", "16-position-improved (static-"] {
        assert!(svg.contains(scheme), "{scheme} not in the legend");
    }
}
