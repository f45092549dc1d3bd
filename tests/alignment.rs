//! Self-alignment wired into the run (`nav.init = "self-align"`, issue #24), end to end:
//! scenario keys → the run's own IMU, table, encoders and assumed geometry → the aligner →
//! the hand-over. Every tolerance comes from the theory stated beside it (docs/alignment.md
//! §3, §7, §10). Conventions: n = ENU, C_n^{n′} = I − [φ×]; for a level vehicle the heading
//! error is +φ_U.

use nalgebra::{Matrix3, Vector3};
use sins_core::scenario::Scenario;
use sins_core::{
    align, gravity, AlignOutcome, Geometry, SimConfig, ARCSEC, DEG, DPH, OMEGA_IE, UG,
};

/// The static scenario aligning itself, with `overrides` (as `--set` takes them).
fn scenario(overrides: &[(&str, &str)]) -> Scenario {
    let mut pairs = vec![("nav.init".to_string(), "self-align".to_string())];
    pairs.extend(
        overrides
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string())),
    );
    Scenario::shipped("static")
        .and_then(|s| s.with_overrides(&pairs))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn config(overrides: &[(&str, &str)]) -> SimConfig {
    scenario(overrides).to_sim_config()
}

fn aligned(cfg: &SimConfig) -> AlignOutcome {
    align(cfg, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"))
}

/// Ideal sensors, the computer knowing its table (no geometry error in the rebuilt
/// increments), a tilted and turned vehicle, then `extra`.
fn clean<'a>(extra: &[(&'a str, &'a str)]) -> Vec<(&'a str, &'a str)> {
    let mut v = vec![
        ("imu.preset", "ideal"),
        ("nav.assumed_geometry", "true"),
        ("start.roll_deg", "1.0"),
        ("start.pitch_deg", "-2.0"),
        ("start.heading_deg", "30.0"),
    ];
    v.extend_from_slice(extra);
    v
}

/// C_b^n of the scenario's start attitude.
fn c_b_n(s: &Scenario) -> Matrix3<f64> {
    sins_core::Euler::new(
        s.start.roll_deg * DEG,
        s.start.pitch_deg * DEG,
        s.start.heading_deg * DEG,
    )
    .to_c_b_n()
    .matrix()
}

/// The run's heading error at t = 0, rad (its first logged sample).
fn heading_at_start(cfg: &SimConfig) -> f64 {
    let mut first = None;
    sins_core::run(cfg, 1.0, &mut |smp: &sins_core::Sample| {
        first.get_or_insert(smp.errors.values[sins_core::quantity_index("heading").unwrap()]);
    })
    .expect("the alignment converges");
    first.expect("a sample at t = 0") * DEG
}

/// The coarse closed forms (docs/alignment.md §3.1) for biases ε (rad/s), ∇ (m/s²) already in
/// n: φ_E = −∇_N/g, φ_N = ∇_E/g, φ_U = −ε_E/(ω cos L) + tan L·∇_E/g.
fn closed_form(eps_n: &Vector3<f64>, nabla_n: &Vector3<f64>, lat: f64, h: f64) -> [f64; 3] {
    let g = gravity(lat, h);
    [
        -nabla_n.y / g,
        nabla_n.x / g,
        -eps_n.x / (OMEGA_IE * lat.cos()) + lat.tan() * nabla_n.x / g,
    ]
}

fn arcsec(v: [f64; 3]) -> [f64; 3] {
    v.map(|x| x / ARCSEC)
}

/// Still table, biases only, noise off, the coarse method over the whole alignment: φ equals
/// the closed forms with ε, ∇ projected into n by the true attitude, in both modes. With zero
/// tilts and the table at its zero, g = b, so ε^n = C_b^n ε. The neglected terms are second
/// order, |φ|²: about 1e-3 of each term for errors of arcminutes, so 1 % (or 0.5″, the issue's
/// floor where a term is smaller) is a bound, not a fit.
#[test]
fn a_still_coarse_alignment_gives_the_closed_forms_in_both_modes() {
    let eps = Vector3::new(0.01, -0.008, 0.006) * DPH;
    let nabla = Vector3::new(100.0, -60.0, 50.0) * UG;
    for mode in ["equivalent", "physical"] {
        let s = scenario(&clean(&[
            ("nav.mode", mode),
            ("turntable.tilt_gs_deg", "[0.0, 0.0, 0.0]"),
            ("imu.gyro.bias_dph", "[0.01, -0.008, 0.006]"),
            ("imu.accel.bias_ug", "[100.0, -60.0, 50.0]"),
            ("alignment.table", "still"),
            ("alignment.method", "coarse"),
        ]));
        let c = c_b_n(&s);
        let (lat, h) = (s.start.lat_deg * DEG, s.start.height_m);
        let want = closed_form(&(c * eps), &(c * nabla), lat, h);
        let got = aligned(&s.to_sim_config()).last.phi_rad;
        eprintln!(
            "{mode}: φ {:.3?}″, closed form {:.3?}″",
            arcsec(got),
            arcsec(want)
        );
        for i in 0..3 {
            let tol = (0.01 * want[i].abs()).max(0.5 * ARCSEC);
            assert!(
                (got[i] - want[i]).abs() <= tol,
                "{mode} axis {i}: {:?}″ against the closed form {:?}″",
                arcsec(got),
                arcsec(want)
            );
        }
        // The engine's own closed form of the increments' mean errors is the same.
        let own = aligned(&s.to_sim_config())
            .closed_form_rad
            .expect("still table");
        for i in 0..3 {
            assert!((own[i] - want[i]).abs() < 1e-3 * want[i].abs().max(ARCSEC));
        }
    }
}

/// Ideal sensors align at the round-off floor, still (analytic coarse, then Kalman) and in
/// both modes, the physical one with the paper's tilts on a computer that knows them. Bound:
/// each of N = 15 000 samples (300 s at 50 Hz) rounds the attitude by a few ε_mach, and the
/// gyrocompass divides the heading's share by cos L: 8·N·ε_mach/cos L ≈ 2.8e-11 rad.
#[test]
fn ideal_sensors_align_at_the_round_off_floor() {
    let n = 15_000.0;
    let bound = 8.0 * n * f64::EPSILON / (20.0 * DEG).cos();
    for mode in ["equivalent", "physical"] {
        let cfg = config(&clean(&[("nav.mode", mode), ("alignment.table", "still")]));
        let o = aligned(&cfg);
        for (what, v) in [("phi", o.last.phi_rad), ("body", o.last.body_phi_rad)] {
            for x in v {
                assert!(x.abs() < bound, "{mode} {what}: {v:?} rad, bound {bound:e}");
            }
        }
    }
}

/// A pure geometry residual: ideal sensors on the traditional structure (every sensor on g,
/// so the rebuilt increments are g's own and the aligned g is exact), the computer calibrated
/// with a g-s residual. The body attitude it hands over is C_g^n·Ĉ_b^g, so its error is the
/// residual carried into n: with M = C_g^b·Ĉ_g^bᵀ = I + [ψ×], C_b^{n′} = C_b^n M, and
/// C_n^{n′} = I − [φ×] gives φ = −C_b^n ψ. Second-order terms |ψ|² ≈ (60″)² = 8e-8 rad: the
/// tolerance is 0.02″. The run's heading error at t = 0 is the hand-over's, to round-off.
#[test]
fn a_geometry_residual_is_the_body_attitude_error_at_the_hand_over() {
    let residual = [20.0, -30.0, 40.0];
    let s = scenario(&clean(&[
        ("nav.mode", "physical"),
        ("turntable.structure", "traditional"),
        ("nav.assumed_geometry", "calibrated"),
        ("nav.calibration.residual_gs_arcsec", "[20.0, -30.0, 40.0]"),
        ("alignment.table", "still"),
        ("duration_s", "10.0"),
    ]));
    let tilt = s.turntable.tilt_gs_deg.map(|x| x * DEG);
    let geometry = |t: [f64; 3]| Geometry {
        tilt_gs: t,
        tilt_sf: [0.0; 3],
        fixed_to_body: [0.0; 3],
    };
    let assumed = core::array::from_fn(|i| tilt[i] - residual[i] * ARCSEC);
    let c_true: Matrix3<f64> = geometry(tilt).matrices().c_g_b(0.0).matrix();
    let c_hat: Matrix3<f64> = geometry(assumed).matrices().c_g_b(0.0).matrix();
    let m = c_true * c_hat.transpose();
    let psi = Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) * 0.5;
    let want = -(c_b_n(&s) * psi);
    let cfg = s.to_sim_config();
    let o = aligned(&cfg);
    let got = o.last.body_phi_rad;
    for i in 0..3 {
        assert!(
            (got[i] - want[i]).abs() < 0.02 * ARCSEC,
            "body φ {:?}″ against the residual carried into n {:?}″",
            arcsec(got),
            arcsec(want.into())
        );
        // The aligned g itself is exact.
        assert!(o.last.phi_rad[i].abs() < 1e-9, "{:?}", o.last.phi_rad);
    }
    // The run starts from it: its heading error at t = 0 is the hand-over's.
    let h0 = heading_at_start(&cfg);
    assert!(
        (h0 - o.heading_err_rad).abs() < 1e-12,
        "run {h0:e} rad, hand-over {:e} rad",
        o.heading_err_rad
    );
}

/// The table's return to its zero at the hand-over carries the navigated frame g as the
/// gyros would (docs/alignment.md §9), not the body attitude. With a g-s residual ψ_s, the
/// body error at angle θ is the residual turned by the table, −C_b^n·R(θ)ψ_s, so it differs
/// between the end angle and zero. Ideal sensors on a table turning 6 °/s for 290 s end at
/// θ = 300°; the navigation then starts at θ = 0 with the error of angle 0, the still
/// table's −C_b^n·ψ. The two differ by the second-order terms of the geometry test above
/// (0.02″) and by what turning adds to the alignment of g (docs/alignment.md §7): the
/// strapdown's O(dt³) velocity residual, an n-fixed accelerometer error
/// a/g = (1/12)Ω²dt² sin β, which levels by a/g and turns the heading by tan L·a/g, β being
/// the angle between f and the table axis (≤ |roll| + |pitch| + |tilt_gs| here). Carrying the
/// body attitude instead would leave the end angle's error, |ψ_s,xy|·2 sin(150°) ≈ 36″ away.
#[test]
fn the_return_to_zero_carries_the_navigated_frame_not_the_end_angles_geometry_error() {
    let common = [
        ("nav.mode", "physical"),
        ("turntable.structure", "traditional"),
        ("nav.assumed_geometry", "calibrated"),
        ("nav.calibration.residual_gs_arcsec", "[20.0, -30.0, 40.0]"),
        ("duration_s", "10.0"),
        ("alignment.duration_s", "290.0"),
    ];
    let body_phi_at_zero = |table: &str| {
        let mut v = common.to_vec();
        v.push(("alignment.table", table));
        let cfg = config(&clean(&v));
        let o = aligned(&cfg);
        let h0 = heading_at_start(&cfg);
        assert!(
            (h0 - o.heading_err_rad).abs() < 1e-12,
            "run {h0:e} rad, hand-over {:e} rad",
            o.heading_err_rad
        );
        o.last.body_phi_rad
    };
    let still = body_phi_at_zero("still");
    let turned = body_phi_at_zero("continuous");
    let s = scenario(&clean(&common));
    let tilt_deg = s
        .turntable
        .tilt_gs_deg
        .iter()
        .map(|x| x * x)
        .sum::<f64>()
        .sqrt();
    let beta = (s.start.roll_deg.abs() + s.start.pitch_deg.abs() + tilt_deg) * DEG;
    let (rate, dt) = (s.turntable.rate_dps * DEG, 1.0 / s.imu.rate_hz);
    let a_over_g = rate * rate * dt * dt / 12.0 * beta.sin();
    let tol = 0.02 * ARCSEC + a_over_g * 1f64.max((s.start.lat_deg * DEG).tan());
    for i in 0..3 {
        assert!(
            (turned[i] - still[i]).abs() < tol,
            "after the return {:?}″, the still table's {:?}″",
            arcsec(turned),
            arcsec(still)
        );
    }
}

/// Turning the table continuously modulates the horizontal gyro biases: their heading error,
/// −ε_E/(ω cos L) on a still table, falls below 5 % of that value (issue #24), in both modes.
/// The vehicle is level and north-pointing and the frames coincide, so ε^n = ε on the still
/// table.
#[test]
fn a_turning_table_removes_the_horizontal_gyro_heading_error() {
    for mode in ["equivalent", "physical"] {
        let base = [
            ("imu.preset", "ideal"),
            ("nav.assumed_geometry", "true"),
            ("nav.mode", mode),
            ("turntable.tilt_gs_deg", "[0.0, 0.0, 0.0]"),
            ("imu.gyro.bias_dph", "[0.01, 0.01, 0.0]"),
        ];
        let still = {
            let mut v = base.to_vec();
            v.push(("alignment.table", "still"));
            aligned(&config(&v)).last.phi_rad[2]
        };
        let want_still = -0.01 * DPH / (OMEGA_IE * (20.0 * DEG).cos());
        // The still table's heading is the closed form's to the Kalman gap of §8 (10 %).
        assert!(
            (still - want_still).abs() < 0.1 * want_still.abs(),
            "{mode}: still {}″, closed form {}″",
            still / ARCSEC,
            want_still / ARCSEC
        );
        let mut v = base.to_vec();
        v.push(("alignment.table", "continuous"));
        let turning = aligned(&config(&v)).last.phi_rad[2];
        eprintln!(
            "{mode}: heading still {:.3}″ (closed form {:.3}″), turning {:.4}″",
            still / ARCSEC,
            want_still / ARCSEC,
            turning / ARCSEC
        );
        assert!(
            turning.abs() < 0.05 * want_still.abs(),
            "{mode}: turning {}″ against still {}″",
            turning / ARCSEC,
            want_still / ARCSEC
        );
    }
}

/// The bias of the gyro along the rotation axis is not modulated. Through the axis's east
/// component u_E it adds −ε_z·u_E/(ω cos L) to the heading (the gyrocompass reads it as an
/// east gyro bias ε_E = ε_z·u_E); its vertical part is the same for a level and a tilted run
/// to (1 − cos 4°) ≈ 0.2 %. So tilted − level = −ε_z·u_E/(ω cos L) within 2 %, with
/// u_E = (C_b^n e_z)_E = sin 4° ≈ 0.07 for a 4° roll, north-pointing.
#[test]
fn a_tilted_axis_turns_the_axial_gyro_bias_into_heading() {
    for mode in ["equivalent", "physical"] {
        let run = |roll: &'static str| {
            let s = scenario(&[
                ("imu.preset", "ideal"),
                ("nav.assumed_geometry", "true"),
                ("nav.mode", mode),
                ("turntable.tilt_gs_deg", "[0.0, 0.0, 0.0]"),
                ("turntable.structure", "traditional"),
                ("imu.gyro.bias_dph", "[0.0, 0.0, 0.01]"),
                ("start.roll_deg", roll),
                ("alignment.table", "continuous"),
            ]);
            let u_e = (c_b_n(&s) * Vector3::z()).x;
            (aligned(&s.to_sim_config()).last.phi_rad[2], u_e)
        };
        let (level, _) = run("0.0");
        let (tilted, u_e) = run("4.0");
        assert!(u_e.abs() >= 0.05, "u_E = {u_e}");
        let want = -0.01 * DPH * u_e / (OMEGA_IE * (20.0 * DEG).cos());
        let got = tilted - level;
        eprintln!(
            "{mode}: tilted − level {:.3}″, −ε_z·u_E/(ω cos L) {:.3}″ (u_E = {u_e:.4})",
            got / ARCSEC,
            want / ARCSEC
        );
        assert!(
            (got - want).abs() < 0.02 * want.abs(),
            "{mode}: tilted − level {}″, −ε_z·u_E/(ω cos L) {}″",
            got / ARCSEC,
            want / ARCSEC
        );
    }
}

/// Existing initialisations are untouched: a scenario that does not align itself has no
/// [alignment] table in its resolved text (so its run id is what it was), and an [alignment]
/// table without `self-align` is refused naming `nav.init`.
#[test]
fn only_a_self_aligning_scenario_carries_the_table() {
    let s = Scenario::shipped("static").unwrap();
    assert!(!s.to_toml().contains("[alignment]"));
    let a = scenario(&[]);
    assert!(a
        .to_toml()
        .contains("[alignment]\nduration_s = 300.0\ncoarse_s = 60.0\n"));
    assert_eq!(Scenario::from_toml_str(&a.to_toml()).unwrap(), a);
    // The summary row gains the alignment's columns only for a run that aligns itself, and
    // they are the numbers of the alignment the run ran (kept in its summary), which is the
    // alignment `align` runs alone: the same streams, so the same bits.
    let short = |s: &Scenario| {
        let s = s.with_override("duration_s", "10").unwrap();
        let summary = sins_core::run(&s.to_sim_config(), 1.0, &mut sins_core::NullSink)
            .expect("the alignment converges");
        sins_core::row::Row::single("static", &s, &summary, None)
    };
    assert!(short(&s).get("align_heading_arcsec").is_none());
    let row = short(&a);
    let o = aligned(&a.to_sim_config());
    let cells = [
        ("align_phi_e_arcsec", o.last.phi_rad[0] / ARCSEC),
        ("align_phi_n_arcsec", o.last.phi_rad[1] / ARCSEC),
        ("align_phi_u_arcsec", o.last.phi_rad[2] / ARCSEC),
        ("align_heading_arcsec", o.heading_err_rad / ARCSEC),
        (
            "align_sigma_u_arcsec",
            o.last.sigma_rad.unwrap()[2] / ARCSEC,
        ),
    ];
    for (k, want) in cells {
        assert_eq!(row.number(k).map(f64::to_bits), Some(want.to_bits()), "{k}");
    }
    let e = s.with_override("alignment.duration_s", "600").unwrap_err();
    assert_eq!(e.key, "nav.init");
    for (key, value, named) in [
        ("alignment.duration_s", "60", "alignment.duration_s"),
        (
            "alignment.gyro_bias_sigma_dph",
            "-1",
            "alignment.gyro_bias_sigma_dph",
        ),
        ("alignment.sway_period_s", "0.03", "alignment.sway_period_s"),
        ("alignment.table", "spin", "alignment.table"),
        ("alignment.method", "ekf", "alignment.method"),
    ] {
        let e = scenario(&[]).with_override(key, value).unwrap_err();
        assert_eq!(e.key, named, "{key} = {value}: {e}");
    }
}

/// The sensors turn with the table, so their horizontal accelerometer biases are constant
/// along their own axes and modulated in n: the rotation makes them observable
/// (docs/alignment.md §7), and the filter finds them within 5 % (the bound). In the
/// physical mode the aligner works in g, which carries the sensors; in the equivalent mode it
/// integrates body increments and keeps each bias along its sensor, mapped into b by where
/// the sensor points (a bias state fixed in b could not hold a bias the table turns: before
/// that mapping this run estimated −2286 µg for 500 µg). Both structures: in the modified one
/// the z accelerometer sits on the fixed layer.
#[test]
fn a_turning_sensor_frame_finds_the_horizontal_accelerometer_biases() {
    for mode in ["physical", "equivalent"] {
        for structure in ["traditional", "modified"] {
            let s = scenario(&[
                ("imu.preset", "ideal"),
                ("nav.assumed_geometry", "true"),
                ("nav.mode", mode),
                ("turntable.structure", structure),
                ("imu.accel.bias_ug", "[100.0, -80.0, 0.0]"),
                ("alignment.table", "continuous"),
                ("alignment.feedback", "attitude-and-biases"),
            ]);
            let o = aligned(&s.to_sim_config());
            let est = o.last.accel_bias_estimate_mps2.map(|x| x / UG);
            eprintln!(
                "{mode} {structure}: accelerometer bias estimate {est:.3?} µg for [100, −80, 0]"
            );
            for (i, want) in [(0, 100.0), (1, -80.0)] {
                assert!(
                    (est[i] - want).abs() < 0.05 * f64::abs(want),
                    "{mode} {structure}, axis {i}: {} µg for {want}",
                    est[i]
                );
            }
        }
    }
}

/// A filter that loses positive definiteness is an error of the run, never a NaN result nor
/// a start from truth (issue #24). An assumption the validation admits but no filter
/// survives: zupt_sigma = 1e-300 m/s (its square underflows to R = 0), no accelerometer
/// bias and no VRW. The up-velocity innovation variance is then H P Hᵀ + R = 0 exactly
/// (nothing drives δv_U: its prior σ is zupt_sigma, and F_v = [f×] with f = [0, 0, g] has
/// no up row), so the Cholesky factor of the first update, at the first filter interval
/// after the 60 s coarse stage, does not exist. The error reaches every entry point: the
/// alignment alone, a run (no sample given), a group naming its run, and the CLI's `run`,
/// `sweep`, `budget --verify` and `tolerance` (a message and exit 1, no summary written).
#[test]
fn a_filter_that_fails_is_an_error_of_the_run() {
    let bad = [
        ("alignment.zupt_sigma_mps", "1e-300"),
        ("alignment.vrw_ugpsHz", "0"),
        ("alignment.accel_bias_sigma_ug", "0"),
        ("duration_s", "60"),
    ];
    let cfg = config(&bad);
    // The first update: one filter interval (0.1 s) after the coarse stage.
    let at = |e: sins_core::AlignError| match e {
        sins_core::AlignError::NotPositiveDefinite { t_s } => t_s,
        other => panic!("{other}"),
    };
    let t_s = at(align(&cfg, &mut |_| {}).unwrap_err());
    assert!((t_s - 60.1).abs() < 1e-9, "{t_s}");
    let mut given = 0;
    let e = sins_core::run_until(&cfg, 1.0, &mut |_: &sins_core::Sample| given += 1, &|| {
        false
    })
    .unwrap_err();
    assert_eq!(given, 0, "a run whose alignment failed gives no sample");
    match e {
        sins_core::RunError::Align { run: 0, error } => assert_eq!(at(error), t_s),
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("positive definiteness"), "{e}");
    // In a group, the failing run is named by its index.
    let good = config(&[("duration_s", "60")]);
    let (mut n0, mut n1) = (sins_core::NullSink, sins_core::NullSink);
    let mut runs = [
        sins_core::Run {
            cfg: &good,
            sink: &mut n0,
            prediction: None,
        },
        sins_core::Run {
            cfg: &cfg,
            sink: &mut n1,
            prediction: None,
        },
    ];
    let e = sins_core::run_group(&mut runs, &[], 1.0, &|| false).unwrap_err();
    assert!(
        matches!(e, sins_core::RunError::Align { run: 1, .. }),
        "{e}"
    );
    // The command line: a message naming the failure, exit 1, nothing written.
    let d = sinsrot_workspace::scratch_dir("align_fails");
    let mut set: Vec<String> = vec!["nav.init=self-align".into()];
    set.extend(bad.iter().map(|(k, v)| format!("{k}={v}")));
    let sets: Vec<&str> = set.iter().flat_map(|kv| ["--set", kv.as_str()]).collect();
    let physical = ["--set", "nav.mode=physical"];
    for cmd in [
        &["run", "static", "--no-mcap"][..],
        &["sweep", "--motion", "static", "--no-mcap"][..],
        // The analyses that simulate runs: their `None` is not a stop here.
        &["budget", "static", "--verify", "--runs", "2"][..],
        &[
            &["tolerance", "static", "--budget", "heading_err_deg=1"][..],
            &physical,
        ]
        .concat(),
    ] {
        let args = [cmd, &sets, &["--out", "o", "--force"][..]].concat();
        let (code, _, err) = sinsrot_workspace::sinsrot(&d, &args);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(
            err.contains(
                "self-alignment: alignment filter lost positive definiteness at t = 60.1 s"
            ),
            "{err}"
        );
        assert!(!d.join("o/summary.csv").exists(), "{cmd:?}");
    }
}
