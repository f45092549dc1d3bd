//! How the physical-mode computer is initialised (`nav.init`) and what a calibrated computer
//! assumes (`nav.assumed_geometry = "calibrated"` with `[nav.calibration]` residuals). Every
//! tolerance is derived from the theory stated beside it.

use sins_core::frames::{Rot, Vec3, B, N};
use sins_core::run;
use sins_core::scenario::Scenario;
use sins_core::Euler;
use sins_core::Summary;
use sins_core::DEG;
use sins_core::OMEGA_IE;
use sins_core::{AssumedGeometry, Structure};
use sins_core::{FidelityMode, Initialisation};
use sins_core::{NullSink, Sample, SimConfig};
use sinsrot_workspace::{base_config, with_mode};

fn summary(cfg: &SimConfig) -> Summary {
    run(cfg, 10.0, &mut NullSink).expect("no self-alignment to fail")
}

fn bits(s: &Summary) -> Vec<(String, u64)> {
    s.entries()
        .into_iter()
        .map(|(k, v)| (k, v.to_bits()))
        .collect()
}

fn max_abs(s: &Summary, q: &str) -> f64 {
    s.quantity(q).unwrap().max.abs()
}

/// The g-s tilt of these tests, [α, β, γ]: distinct angles so that a swapped component shows.
const TILT: [f64; 3] = [0.1 * DEG, 0.2 * DEG, 0.3 * DEG];

/// Ideal sensors at rest (20°N, level, heading `heading_deg`), the table not turning, a g-s
/// tilt, a physical-mode computer that assumes coincident frames, aligned.
fn tilted_still(structure: Structure, heading_deg: f64) -> SimConfig {
    let mut cfg = with_mode(base_config(0.0), FidelityMode::Physical);
    cfg.trajectory.start.attitude = Euler::new(0.0, 0.0, heading_deg * DEG);
    cfg.turntable.structure = structure;
    cfg.turntable.geometry.tilt_gs = TILT;
    cfg.turntable.assumed = AssumedGeometry::Nominal;
    cfg.nav.init = Initialisation::Aligned;
    cfg
}

/// Traditional structure: all six sensors on the tilted frame g, whose outputs are then exactly
/// g's increments, and `aligned` starts g at its true attitude. The computer therefore
/// navigates g as with ideal sensors and coincident frames, so position and velocity stay at
/// the ideal floor of `ideal_sensors_static_and_land_navigate_onto_truth` (tests/physics.rs):
/// round-off, ≤ 1.1e-3 m in position, asserted < 0.01 m as there; the velocity follows the
/// position through the Schuler loop, ≤ ω_s·1.1e-3 m = 1.4e-6 m/s, asserted < 1e-5 m/s.
///
/// The reported body attitude is C_g^n·Ĉ_b^g with Ĉ_b^g = I (nominal, θ̂ = 0), i.e.
/// C_b^n·C_g^b: the body attitude turned by the tilt, C_g^b = C_g^s(α, β, γ) of the paper's
/// eq. (6). Exactly, the attitude error is Euler(C_b^n·C_g^s) − Euler(C_b^n), constant; to the
/// same round-off (1e-6°, as there) the run must show it at every instant. To first order
/// C_g^s = I + [[0, γ, −α], [−γ, 0, β], [α, −β, 0]] and C_b^n = I + [[0, ψ, φ], [−ψ, 0, −θ],
/// [−φ, θ, 0]] for small roll φ, pitch θ, heading ψ (C_b^n = R_z(−ψ)R_x(θ)R_y(φ)) at a level,
/// north-pointing start, so roll error −α, pitch error −β, heading error +γ; the neglected
/// terms are products of two angles, bounded by s² with s = |α| + |β| + |γ| (3.3e-4 rad here).
#[test]
fn aligned_traditional_tilt_on_a_still_table_costs_only_the_reported_attitude() {
    let cfg = tilted_still(Structure::Traditional, 0.0);
    let c_g_b = cfg.turntable.geometry.matrices().c_g_b(0.0);
    let truth = cfg.trajectory.start.attitude;
    let c_b_n = truth.to_c_b_n();
    // C_b^n·C_g^b taken for the body attitude: the frame g reported as b.
    let exact = exact_error(&truth, Rot::from_matrix_unchecked((c_b_n * c_g_b).matrix()));
    let (mut worst, mut first) = (0.0f64, None);
    let mut sink = |s: &Sample| {
        let e = [
            s.errors.get("roll").unwrap(),
            s.errors.get("pitch").unwrap(),
            s.errors.get("heading").unwrap(),
        ];
        first.get_or_insert(e);
        for k in 0..3 {
            worst = worst.max((e[k] - exact[k]).abs());
        }
    };
    let s = run(&cfg, 10.0, &mut sink).expect("no self-alignment to fail");
    assert!(
        worst < 1e-6,
        "attitude error off the exact tilt by {worst}°"
    );
    let h = max_abs(&s, "horiz");
    let v = ["vel_east", "vel_north"].map(|q| max_abs(&s, q));
    assert!(h < 0.01, "horizontal error {h} m");
    assert!(v[0] < 1e-5 && v[1] < 1e-5, "velocity errors {v:?} m/s");
    let [a, b, g] = TILT;
    let first_order = [-a, -b, g];
    let bound = (a.abs() + b.abs() + g.abs()).powi(2) / DEG;
    let first = first.unwrap();
    for k in 0..3 {
        assert!(
            (first[k] - first_order[k] / DEG).abs() < bound,
            "component {k}: {}° against first order {}°",
            first[k],
            first_order[k] / DEG
        );
    }
}

/// Roll, pitch, heading error, °, of a reported attitude whose C_b^n is `m`, against `truth`
/// (heading wrapped as the error quantities wrap it).
fn exact_error(truth: &Euler, m: Rot<B, N>) -> [f64; 3] {
    let got = Euler::from_c_b_n(&m);
    let wrap = |x: f64| {
        let y = (x + 180.0).rem_euclid(360.0) - 180.0;
        if y <= -180.0 {
            y + 360.0
        } else {
            y
        }
    };
    [
        wrap((got.roll - truth.roll) / DEG),
        (got.pitch - truth.pitch) / DEG,
        wrap((got.heading - truth.heading) / DEG),
    ]
}

/// Modified structure: the x and y sensors sit on the tilted g, the z pair on the fixed layer f
/// (= b here). A computer that assumes coincident frames rebuilds the g-frame z rate as the
/// fixed z gyro's, ω̂_z = e_zᵀω^b, where g's true z rate is e_zᵀC_b^g ω^b: the triad it
/// navigates is not orthogonal, and no alignment removes that. At rest ω^b is the Earth rate
/// C_n^b·[0, Ω cos L, Ω sin L]ᵀ, so the rebuilt z increment errs by the constant
///
///   ε_z = e_zᵀ(I − C_b^g)ω^b ≈ (v × ω^b)_z = α ω^b_x − β ω^b_y
///
/// (C_g^b ≈ I + [v×], v = (−β, −α, −γ), the tilt's rotation vector): the Earth rate seen
/// through the tilt. Heading north, ω^b_x = 0 and ε_z = −β Ω cos L; heading east (body x
/// points south), ω^b_y = 0, ω^b_x = −Ω cos L and ε_z = −α Ω cos L. The test evaluates ε_z
/// exactly from C_b^g and holds the first-order form to its remainder. It acts as an
/// up-gyro bias of the navigated frame (whose z is within the tilt of the vertical), so the
/// heading error grows from its aligned start value by −(ε_z/Ω) sin(Ω t), as for the fixed z
/// gyro in `fixed_layer_z_gyro_drift_is_not_modulated` (tests/physics.rs), with the same ±2%
/// (that formula against the full Earth-rate loop and the Schuler couplings, ≤ 1.1%); the z
/// accelerometer's g(1 − cos tilt) ≈ 8 µg along the nearly vertical z is held by the fixed
/// vertical channel and reaches the level by the tilt only (< 0.04 µg).
#[test]
fn aligned_modified_tilt_leaves_the_earth_rate_drift_of_a_non_orthogonal_triad() {
    let t = 3600.0;
    for heading_deg in [0.0, 90.0] {
        let cfg = tilted_still(Structure::Modified, heading_deg);
        let truth = cfg.trajectory.start.attitude;
        let lat = cfg.trajectory.start.position.lat;
        let w_n = Vec3::<N>::new(0.0, OMEGA_IE * lat.cos(), OMEGA_IE * lat.sin());
        let w_b = truth.to_c_b_n().transpose() * w_n;
        let c_b_g = cfg.turntable.geometry.matrices().c_g_b(0.0).transpose();
        let eps = w_b.z() - (c_b_g * w_b).z();
        let [a, b, g] = TILT;
        // The first-order form, to its second-order remainder: the entries of C_b^g beyond
        // I − [v×] are products of two angles, each ≤ s²/2 with s = |α| + |β| + |γ|, and the
        // row e_zᵀ meets |ω^b| = Ω in at most two of them: ≤ s²·Ω.
        let lin = a * w_b.x() - b * w_b.y();
        let s2 = (a.abs() + b.abs() + g.abs()).powi(2);
        assert!(
            (eps - lin).abs() <= s2 * OMEGA_IE,
            "ε {eps}, first order {lin}"
        );
        let expect = -(eps / OMEGA_IE) * (OMEGA_IE * t).sin() / DEG;
        let got = heading_drift_deg(&cfg);
        assert!(
            (got - expect).abs() < 0.02 * expect.abs(),
            "heading {heading_deg}°: drift {got}°, theory {expect}° (ε = {} °/h)",
            eps / sins_core::DPH
        );
    }
}

/// The shipped scenario `stem` with overrides, as the engine's configuration.
fn shipped(stem: &str, overrides: &[(&str, &str)]) -> SimConfig {
    let pairs: Vec<(String, String)> = overrides
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    Scenario::from_toml_str(&sinsrot_workspace::scenario_text(stem))
        .and_then(|s| s.with_overrides(&pairs))
        .unwrap_or_else(|e| panic!("{stem}: {e}"))
        .to_sim_config()
}

/// Zero residuals are a perfect calibration: assumed = true − 0 is the true geometry and the
/// true encoder offset to the bit (x − 0.0 = x), so the run is the `true` run bit for bit, in
/// both structures and both initialisations, with every angle of the geometry non-zero.
#[test]
fn zero_residuals_are_the_true_geometry_bit_for_bit() {
    let table = [
        ("duration_s", "600"),
        ("nav.mode", "physical"),
        ("turntable.tilt_sf_deg", "[0.2, -0.1, 0.3]"),
        ("turntable.fixed_to_body_deg", "[0.05, 0.1, -0.2]"),
        ("turntable.encoder_bias_arcsec", "20"),
    ];
    for structure in ["modified", "traditional"] {
        for init in ["aligned", "body"] {
            let mut common = table.to_vec();
            common.extend([("turntable.structure", structure), ("nav.init", init)]);
            let mut t = common.clone();
            t.push(("nav.assumed_geometry", "true"));
            let mut c = common.clone();
            c.extend([
                ("nav.assumed_geometry", "calibrated"),
                ("nav.calibration.residual_gs_arcsec", "[0, 0, 0]"),
            ]);
            let (a, b) = (summary(&shipped("land", &t)), summary(&shipped("land", &c)));
            assert_eq!(bits(&a), bits(&b), "{structure} {init}");
        }
    }
}

/// A computer that knows its table starts g the same way under either initialisation
/// (C_b^n·Ĉ_g^b(θ̂ − offset) = C_b^n·C_g^b(θ)), so `aligned` and `body` agree bit for bit.
#[test]
fn a_perfectly_calibrated_computer_is_initialised_alike_either_way() {
    let common = [
        ("duration_s", "600"),
        ("nav.mode", "physical"),
        ("nav.assumed_geometry", "true"),
        ("turntable.encoder_bias_arcsec", "20"),
    ];
    let mut a = common.to_vec();
    a.push(("nav.init", "aligned"));
    let mut b = common.to_vec();
    b.push(("nav.init", "body"));
    assert_eq!(
        bits(&summary(&shipped("static", &a))),
        bits(&summary(&shipped("static", &b)))
    );
}

/// A shipped scenario, its overrides, and summary values of its run.
type Golden = (
    &'static str,
    Vec<(&'static str, &'static str)>,
    [(&'static str, f64); 7],
);

/// `body` is the initialisation of the computer before `aligned` existed: these values are the
/// summaries that computer gave for the same two runs (uncalibrated, the shipped
/// [1.2°, 1.3°, 1.5°] g-s tilt; the second also with an s-f tilt, traditional structure, no
/// rotation), written in Rust's shortest round-trip form, so equality is bit equality.
///
/// The static run's values were re-taken once since, when the table angles were made to
/// telescope (each interval's start angle the previous interval's end angle, not the angle at
/// (k+1)·T − T): they moved by at most 1.5e-9° and 4 mm, inside that change's bound of
/// N·ulp(Ω_T·t) = 3·10⁴ · 7.1e-15 = 2.1e-10 rad (1.2e-8°) of sensor-frame angle in the 600 s
/// (the land run, without rotation, did not move). They were re-taken again when the table
/// angle's sine and cosine came to be tracked (`SinCosNear`, within 2 ulp of the library's
/// instead of half an ulp): the reported attitude C_g^n·C_b^g(θ̂) then moves by a few ulp of
/// its entries, ≲ 4·2.2e-16 rad = 5e-14°; the static run's roll and pitch moved by 4e-16°
/// and 9e-16°, the land run's heading by 1e-17°, the rest not at all. And once more when the
/// mechanization and the truth were written out on plain f64 (regrouped sums: an ulp or two of
/// the rotation matrix, of f^b and of sin L): the land run's final roll, pitch and heading
/// moved by one ulp each (≤ 4.3e-16 relative); nothing else did. And once more when the
/// anchored series merged into `model::math::Near` and the truth attitude went back to the
/// library's sine and cosine (each value within 2.5 ε of the library's, docs/speed.md): the
/// land run's final heading moved by 5e-17° (7e-16 relative, a few ulp); nothing else did.
#[test]
fn body_initialisation_reproduces_the_earlier_computer() {
    let cases: [Golden; 2] = [
        (
            "static",
            vec![("nav.mode", "physical"), ("duration_s", "600")],
            [
                ("final_roll_err_deg", -0.36847192795820194),
                ("final_pitch_err_deg", -0.38725074263350734),
                ("final_heading_err_deg", -1.6671128472830026),
                ("final_north_err_m", -36957.90968279632),
                ("final_east_err_m", 35598.520471892945),
                ("max_horiz_err_m", 51314.147638926166),
                ("rms_vel_east_err_mps", 67.81142408760411),
            ],
        ),
        (
            "land",
            vec![
                ("nav.mode", "physical"),
                ("duration_s", "600"),
                ("turntable.structure", "traditional"),
                ("turntable.schedule", "none"),
                ("turntable.tilt_sf_deg", "[0.2,-0.1,0.3]"),
            ],
            [
                ("final_roll_err_deg", -0.38721457038438406),
                ("final_pitch_err_deg", -0.33651120747829244),
                ("final_heading_err_deg", 0.07367851626441235),
                ("final_north_err_m", -33128.30103031926),
                ("final_east_err_m", 42649.084060497),
                ("max_horiz_err_m", 54003.96930184661),
                ("rms_vel_east_err_mps", 81.34954582831753),
            ],
        ),
    ];
    for (stem, mut overrides, expect) in cases {
        overrides.push(("nav.init", "body"));
        let s = summary(&shipped(stem, &overrides));
        for (k, v) in expect {
            let got = s.get(k).unwrap();
            assert_eq!(got.to_bits(), v.to_bits(), "{stem} {k}: {got} against {v}");
        }
        // And `aligned` is another run: the initial misalignment is gone.
        overrides.pop();
        let a = summary(&shipped(stem, &overrides));
        assert_ne!(bits(&a), bits(&s), "{stem}");
    }
}

/// A residual moves the assumed geometry by exactly −residual.
#[test]
fn residuals_shift_the_assumed_geometry() {
    let cfg = shipped(
        "static",
        &[
            ("nav.mode", "physical"),
            ("nav.assumed_geometry", "calibrated"),
            ("nav.calibration.residual_gs_arcsec", "[10, -20, 30]"),
        ],
    );
    let t = &cfg.turntable;
    let arcsec = DEG / 3600.0;
    let want = [
        1.2 * DEG - 10.0 * arcsec,
        1.3 * DEG + 20.0 * arcsec,
        1.5 * DEG - 30.0 * arcsec,
    ];
    for (got, want) in t.assumed_geometry().tilt_gs.iter().zip(want) {
        // Two roundings (deg → rad, arcsec → rad) and one subtraction: a few ulps of 0.03 rad.
        assert!((got - want).abs() < 1e-17, "{got} against {want}");
    }
    let enc = shipped(
        "static",
        &[
            ("nav.mode", "physical"),
            ("nav.assumed_geometry", "calibrated"),
            ("nav.calibration.residual_encoder_arcsec", "[5]"),
        ],
    );
    assert_eq!(
        enc.turntable.assumed_encoder_offset_rad(),
        enc.turntable.encoder.bias_rad - 5.0 * arcsec
    );
}

/// Bad input is one line naming the key, the value and what is allowed.
#[test]
fn bad_calibration_input_names_key_value_and_allowed() {
    let base = "[nav]\nmode = \"physical\"\n";
    for (text, key, value, allowed) in [
        (
            "assumed_geometry = \"calibrated\"\n[nav.calibration]\nresidual_gs_arcsec = [0, 3601, 0]\n",
            "nav.calibration.residual_gs_arcsec[1]",
            "3601",
            "[-3600, 3600] arcsec",
        ),
        (
            "assumed_geometry = \"calibrated\"\n[nav.calibration]\nresidual_encoder_arcsec = [1, 2]\n",
            "nav.calibration.residual_encoder_arcsec",
            "[1, 2]",
            "an array of 1 number",
        ),
        (
            "assumed_geometry = \"calibrated\"\n",
            "nav.calibration",
            "missing",
            "[nav.calibration] table",
        ),
        (
            "assumed_geometry = \"nominal\"\n[nav.calibration]\nresidual_gs_arcsec = [1, 0, 0]\n",
            "nav.assumed_geometry",
            "\"nominal\"",
            "\"calibrated\" when a [nav.calibration] table is given",
        ),
        (
            "assumed_geometry = \"calibrated\"\n[nav.calibration]\nresidual_gs = [1, 0, 0]\n",
            "nav.calibration.residual_gs",
            "unknown key",
            "residual_gs_arcsec, residual_sf_arcsec",
        ),
        (
            "init = \"aligend\"\n",
            "nav.init",
            "\"aligend\"",
            "one of \"aligned\", \"body\"",
        ),
    ] {
        let e = Scenario::from_toml_str(&format!("{base}{text}"))
            .expect_err(text)
            .to_string();
        assert!(!e.contains('\n'), "{e}");
        for part in [key, value, allowed] {
            assert!(e.contains(part), "`{part}` missing in: {e}");
        }
    }
}

/// The new keys round-trip through the resolved TOML, and a scenario that does not use them
/// writes none of them, so its run id (the hash of that text) is the one it had before.
#[test]
fn the_new_keys_round_trip_and_stay_out_of_default_scenarios() {
    let s = Scenario::from_toml_str(
        "[nav]\nmode = \"physical\"\ninit = \"body\"\nassumed_geometry = \"calibrated\"\n\
         [nav.calibration]\nresidual_gs_arcsec = [1, -2, 3]\nresidual_encoder_arcsec = [4]\n",
    )
    .unwrap();
    let text = s.to_toml();
    assert_eq!(
        Scenario::from_toml_str(&text).ok(),
        Some(s.clone()),
        "{text}"
    );
    assert!(text.contains("init = \"body\"") && text.contains("[nav.calibration]"));
    assert!(
        text.contains("residual_sf_arcsec = [0.0, 0.0, 0.0]"),
        "{text}"
    );
    let p = s.parameters();
    assert!(p.contains(&(
        "nav.calibration.residual_encoder_arcsec".into(),
        "[4]".into()
    )));
    assert_eq!(Scenario::default().with_overrides(&p).ok(), Some(s));
    let plain = Scenario::default().to_toml();
    assert!(
        !plain.contains("init =") && !plain.contains("calibration"),
        "{plain}"
    );
}

/// Ideal sensors at rest (20°N, level, north), the paper's g-s tilts [1.2°, 1.3°, 1.5°] known
/// to the computer up to the residual `residual_gs_arcsec`, modified structure, aligned,
/// turning at `rate_dps` (0: still).
fn calibrated_modified(residual_gs_arcsec: [f64; 3], rate_dps: f64) -> SimConfig {
    let mut cfg = with_mode(base_config(0.0), FidelityMode::Physical);
    if rate_dps != 0.0 {
        cfg = sinsrot_workspace::rotating(cfg, rate_dps);
    }
    cfg.turntable.structure = Structure::Modified;
    cfg.turntable.geometry.tilt_gs = [1.2 * DEG, 1.3 * DEG, 1.5 * DEG];
    cfg.turntable.assumed = AssumedGeometry::Calibrated;
    cfg.turntable.residuals.tilt_gs = residual_gs_arcsec.map(|r| r * DEG / 3600.0);
    cfg.nav.init = Initialisation::Aligned;
    cfg
}

/// The simulated heading error at the end less the one at the start, °.
fn heading_drift_deg(cfg: &SimConfig) -> f64 {
    let mut start = None;
    let mut last = 0.0;
    let mut sink = |s: &Sample| {
        let h = s.errors.get("heading").unwrap();
        start.get_or_insert(h);
        last = h;
    };
    run(cfg, 10.0, &mut sink).expect("no self-alignment to fail");
    last - start.unwrap()
}

/// The heading response of the static closed form (docs/analytic.md §4, level at heading 0:
/// δheading = +φ_U) to a constant drift `drift_b` (rad/s, body axes) after `t` s, °.
fn closed_form_heading_deg(cfg: &SimConfig, drift_b: [f64; 3], t: f64) -> f64 {
    use sins_core::analytic::closed_form::{StaticInputs, StaticModel};
    let p = cfg.trajectory.start.position;
    let c_b_n = cfg.trajectory.start.attitude.to_c_b_n();
    let inp = StaticInputs::from_body(&c_b_n, &Vec3::<B>::from_raw(drift_b.into()), &Vec3::zeros());
    StaticModel::new(p.lat, p.height).response(&inp, t).phi_rad[2] / DEG
}

/// The table-rate leak of a residual in the modified structure, exactly (docs/analytic.md
/// §6.4): the computer rebuilds g's z increment from the x, y gyros (on g) and the fixed z gyro
/// through its assumed geometry, and errs by δω_z = −q̂·d/q̂_z, d = (C_f^g − Ĉ_f^g)ω^f +
/// (c − ĉ)θ̇, with q̂ the assumed fixed-z axis and c, ĉ the true and assumed spin axes in g.
/// Without s-f tilt q̂ = ĉ, and the table-rate part is Ω(1 − ĉ·c)/ĉ_z ≈ Ωψ²/2, ψ the angle
/// between the two spin axes: a constant drift about g's z, SECOND order in the residual — the
/// same for +δ and −δ, four times as large for 2δ — while the Earth-rate part of d is first
/// order but turns with the table (zero mean over a turn; ≤ |δ|Ω_e/Ω ≈ 1e-9 rad of heading).
///
/// Tolerance 2% of the closed form: the drift acts along g's z, which is tilted by ≤ 2° from
/// the body z the closed form takes (its up part is short by 1 − cos 2° = 6e-4, its level part
/// turns with the table); the linear model's neglected products are ε ≈ 1e-3 rad relative;
/// the constant heading offset of the reported attitude (E's z component) cancels in the
/// end-minus-start difference. The ± and 2δ relations hold to the third-order terms of
/// 1 − ĉ·c (relative ~ |α|·... ≤ 2e-3 at these angles): asserted within 1%.
#[test]
fn a_residual_leaks_the_table_rate_at_second_order_only() {
    let t = 3600.0;
    let omega = 6.0 * DEG;
    let drift = |r: [f64; 3]| {
        let cfg = calibrated_modified(r, 6.0);
        let c = cfg.turntable.geometry.spin_axis_g();
        let c_hat = cfg.turntable.assumed_geometry().spin_axis_g();
        let rate = omega * (1.0 - c_hat.raw().dot(&c.raw())) / c_hat.z();
        let expect = closed_form_heading_deg(&cfg, [0.0, 0.0, rate], t);
        (heading_drift_deg(&cfg), expect)
    };
    let (plus, expect) = drift([300.0, 0.0, 0.0]);
    assert!(
        (plus - expect).abs() < 0.02 * expect.abs(),
        "δα = 300″: heading drift {plus}°, closed form {expect}°"
    );
    // Ωψ²/2 in the hour, ψ = 300″: 0.105 · (1.45e-3)²/2 · 3600 s = 4.0e-4 rad ≈ 0.023°.
    let approx = omega * (300.0 * DEG / 3600.0_f64).powi(2) / 2.0 * t / DEG;
    assert!(
        (expect.abs() - approx).abs() < 0.02 * approx,
        "{expect} against {approx}"
    );
    let (minus, _) = drift([-300.0, 0.0, 0.0]);
    let (double, _) = drift([600.0, 0.0, 0.0]);
    assert!(
        (minus - plus).abs() < 0.01 * plus.abs(),
        "±δ: {plus}° and {minus}°"
    );
    assert!(
        (double - 4.0 * plus).abs() < 0.01 * 4.0 * plus.abs(),
        "2δ: {double}° against 4 × {plus}°"
    );
    // δβ tilts the spin axis the other way in g; the leak depends on ψ only.
    let (beta, expect_b) = drift([0.0, 300.0, 0.0]);
    assert!(
        (beta - expect_b).abs() < 0.02 * expect_b.abs(),
        "δβ: {beta}° against {expect_b}°"
    );
    assert!(
        (beta - plus).abs() < 0.01 * plus.abs(),
        "δβ {beta}°, δα {plus}°"
    );
    // δγ turns g about the spin axis itself: ĉ = c, no leak (only a heading offset of the
    // reported attitude, which the difference removes). Bound: the Earth-rate part's ripple.
    let (gamma, _) = drift([0.0, 0.0, 300.0]);
    assert!(gamma.abs() < 0.01 * plus.abs(), "δγ: {gamma}°");
}

/// On a still table the same rebuild error is first order: with θ̇ = 0, δω_z = −q̂·(C_f^g −
/// Ĉ_f^g)ω_ie^f/q̂_z, the Earth rate seen through the residual, constant. It changes sign
/// with the residual and scales with it until its second-order part, relative ≈ |δ| (1.5e-3
/// for 300″), reaches 2% — at |δ| ≈ 0.02 rad, far past any calibration residual. The
/// drift acts about g's z axis, fixed in b on a still table, and is given to the closed form
/// so (about body z instead its 1.8° level part, ε_N tan L ≈ 1% of the heading, would be
/// missing). What remains is ε ≈ 2e-4 rad of neglected products, and the Earth-rate part of
/// the x/y rebuild, which is exact here: 2% is ample, and tighter than the 1% the level part
/// would make.
#[test]
fn a_residual_on_a_still_table_costs_the_earth_rate_through_it_at_first_order() {
    let t = 3600.0;
    let cfg0 = calibrated_modified([0.0; 3], 0.0);
    let lat = cfg0.trajectory.start.position.lat;
    let w_n = Vec3::<N>::new(0.0, OMEGA_IE * lat.cos(), OMEGA_IE * lat.sin());
    let w_b = cfg0.trajectory.start.attitude.to_c_b_n().transpose() * w_n;
    let drift = |r: [f64; 3]| {
        let cfg = calibrated_modified(r, 0.0);
        // C_f^g at θ = 0 (f = b here: no mounting angles), true and assumed.
        let c_f_g = cfg
            .turntable
            .geometry
            .matrices()
            .c_g_b(0.0)
            .transpose()
            .matrix();
        let c_f_g_hat = cfg
            .turntable
            .assumed_geometry()
            .matrices()
            .c_g_b(0.0)
            .transpose()
            .matrix();
        let q_hat = c_f_g_hat.column(2).into_owned();
        let d = (c_f_g - c_f_g_hat) * w_b.raw();
        let rate = -q_hat.dot(&d) / q_hat.z;
        // About g's z axis, which the still table keeps fixed in b: C_g^b e_z.
        let axis = c_f_g.transpose().column(2) * rate;
        (
            heading_drift_deg(&cfg),
            closed_form_heading_deg(&cfg, axis.into(), t),
        )
    };
    let (plus, expect) = drift([300.0, -200.0, 0.0]);
    assert!(
        (plus - expect).abs() < 0.02 * expect.abs(),
        "heading drift {plus}°, closed form {expect}°"
    );
    let (minus, expect_m) = drift([-300.0, 200.0, 0.0]);
    assert!(
        (minus - expect_m).abs() < 0.02 * expect_m.abs(),
        "{minus}° against {expect_m}°"
    );
    assert!(
        minus * plus < 0.0,
        "the sign follows the residual: {plus}°, {minus}°"
    );
    assert!(
        (minus + plus).abs() < 0.02 * plus.abs(),
        "±δ: {plus}°, {minus}°"
    );
    let (tenth, _) = drift([30.0, -20.0, 0.0]);
    assert!(
        (10.0 * tenth - plus).abs() < 0.02 * plus.abs(),
        "δ/10: {tenth}° against {plus}°/10"
    );
}

/// `sinsrot tolerance` folds its search instant by instant (its memory does not grow with
/// the run); its answers must be, bit for bit, those of the search over the full series of
/// every probe, which it once kept: `Response::new` over `lockstep::predict` of each probe,
/// then `per_angle` and `Response::worst`. Per angle (the residual vector at the tolerance,
/// with its sign) and in the worst direction, on one axis and two, for budgets over the run
/// and `final_` ones, reached early (reporting offsets), late, and not at all. Exact
/// equality: the same arithmetic on the same numbers, so any difference is a defect.
#[test]
fn tolerance_streams_the_answers_of_the_full_series() {
    use sins_core::analytic::PredictionSample;
    use sins_core::predict;
    use sins_core::tolerance::{
        analyse, angles, per_angle, probes_for, sequential, with_residuals, Budget, Response,
        LOG_RATE_HZ,
    };
    use sins_core::N_QUANTITIES;
    let single = sinsrot_workspace::shipped_config(
        "static",
        &[("nav.mode", "physical"), ("duration_s", "150")],
    );
    let mut dual = sinsrot_workspace::axes_config("16-position-improved", "physical");
    dual.duration_s = 120.0;
    let bits = |v: &Option<Vec<f64>>| {
        v.as_ref()
            .map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
    };
    let mut reached = 0;
    for cfg in [single, dual] {
        let n = angles(&cfg).len();
        let series: Vec<Vec<[f64; N_QUANTITIES]>> = probes_for(n)
            .iter()
            .map(|r| {
                let mut s = Vec::new();
                let mut sink = |p: &PredictionSample| s.push(p.mean);
                predict(&with_residuals(&cfg, r), LOG_RATE_HZ, &mut sink, &|| false).unwrap();
                s
            })
            .collect();
        let full = Response::new(&series);
        for key in [
            "heading_err_deg=0.01",
            "horiz_err_m=0.3",
            "pitch_err_deg=0.0005",
            "final_horiz_err_m=0.3",
            "final_heading_err_deg=0.01",
            "heading_err_deg=1000",
        ] {
            let budget = Budget::parse(key).unwrap();
            let got = analyse(&cfg, &budget, &sequential, &|| false).unwrap();
            for (t, c) in per_angle(&full, &budget).iter().zip(&got.angles) {
                let want = t.tolerance_arcsec.map(|m| {
                    let mut r = vec![0.0; n];
                    r[t.angle] = t.sign * m;
                    r
                });
                assert_eq!(
                    bits(&c.residual_arcsec),
                    bits(&want),
                    "{key}: angle {}",
                    t.angle
                );
                reached += usize::from(want.is_some());
            }
            let want = full
                .worst(&budget)
                .map(|(m, u)| u.iter().map(|x| x * m).collect::<Vec<f64>>());
            assert_eq!(
                bits(&got.worst.residual_arcsec),
                bits(&want),
                "{key}: worst"
            );
        }
    }
    // The budgets were reached along many axes: the comparison is not of Nones.
    assert!(reached > 30, "{reached} tolerances reached");
}
