//! `turntable.tilted_sensors`: the g-s tilt on every rotating sensor (`all`, the default) or
//! on the gyros only (`gyros`, the rotating accelerometers on the untilted layer s). Every
//! tolerance is derived from the theory stated beside it.

use sins_core::analytic::NullPredictionSink;
use sins_core::frames::Vec3;
use sins_core::scenario::Scenario;
use sins_core::Summary;
use sins_core::DEG;
use sins_core::{paper_tilt_matrix, AssumedGeometry, Structure, TiltedSensors};
use sins_core::{predict, run};
use sins_core::{EarthState, Position};
use sins_core::{FidelityMode, Initialisation};
use sins_core::{NullSink, Sample, SimConfig};
use sinsrot_workspace::{base_config, scenario_text, with_mode};

fn summary(cfg: &SimConfig) -> Summary {
    run(cfg, 10.0, &mut NullSink).expect("no self-alignment to fail")
}

fn bits(entries: Vec<(String, f64)>) -> Vec<(String, u64)> {
    entries.into_iter().map(|(k, v)| (k, v.to_bits())).collect()
}

fn max_abs(s: &Summary, q: &str) -> f64 {
    s.quantity(q).unwrap().max.abs()
}

/// A shipped scenario with overrides.
fn shipped(stem: &str, overrides: &[(&str, &str)]) -> Scenario {
    let pairs: Vec<(String, String)> = overrides
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    Scenario::from_toml_str(&scenario_text(stem))
        .and_then(|s| s.with_overrides(&pairs))
        .unwrap_or_else(|e| panic!("{stem}: {e}"))
}

/// With no g-s tilt the layer s is the frame g (C_g^s = I), so where the rotating
/// accelerometers sit makes no difference: every matrix the `gyros` path uses (C_s^b, its
/// interval mean, Ĉ_f^s, Ĉ_s^g) equals the `all` path's to the bit (a product with the
/// identity is exact), and the runs, and their predictions, are the same bit for bit. The
/// rest of the geometry is non-zero (s-f tilt, mounting, encoder offset), the paper's sensor
/// errors are on (accelerometer bias, Gauss-Markov, scale factor, axis errors), in both
/// modes, both structures, every assumed geometry (the calibration residual is on the s-f
/// tilt: one on the g-s tilt would make the computer assume a tilt between s and g).
#[test]
fn gyros_with_zero_tilt_is_all_bit_for_bit() {
    let common = [
        ("duration_s", "600"),
        ("turntable.tilt_gs_deg", "[0, 0, 0]"),
        ("turntable.tilt_sf_deg", "[0.2, -0.1, 0.3]"),
        ("turntable.fixed_to_body_deg", "[0.05, 0.1, -0.2]"),
        ("turntable.encoder_bias_arcsec", "20"),
    ];
    let computers: [&[(&str, &str)]; 4] = [
        &[("nav.mode", "equivalent")],
        &[
            ("nav.mode", "physical"),
            ("nav.assumed_geometry", "nominal"),
        ],
        &[("nav.mode", "physical"), ("nav.assumed_geometry", "true")],
        &[
            ("nav.mode", "physical"),
            ("nav.assumed_geometry", "calibrated"),
            ("nav.calibration.residual_sf_arcsec", "[30, -20, 10]"),
        ],
    ];
    for stem in ["static", "land"] {
        for structure in ["modified", "traditional"] {
            for computer in computers {
                let mut all = common.to_vec();
                all.push(("turntable.structure", structure));
                all.extend_from_slice(computer);
                let mut gyros = all.clone();
                gyros.push(("turntable.tilted_sensors", "gyros"));
                let (a, g) = (shipped(stem, &all), shipped(stem, &gyros));
                assert_eq!(g.turntable.tilted_sensors, TiltedSensors::Gyros);
                let (a, g) = (a.to_sim_config(), g.to_sim_config());
                let what = format!("{stem} {structure} {computer:?}");
                assert_eq!(
                    bits(summary(&a).entries()),
                    bits(summary(&g).entries()),
                    "{what}"
                );
                let p = |c: &SimConfig| predict(c, 1.0, &mut NullPredictionSink, &|| false);
                let (pa, pg) = (p(&a).unwrap(), p(&g).unwrap());
                assert_eq!(bits(pa.entries()), bits(pg.entries()), "{what}");
            }
        }
    }
}

/// A computer that knows its table (`true`) rebuilds the g-frame increments exactly from
/// accelerometers on s (Δv^g = Ĉ_s^g Δv^s, the modified structure's z from the fixed layer
/// through Ĉ_f^s), so ideal sensors navigate back onto the truth with the paper's
/// [1.2°, 1.3°, 1.5°] tilt on the gyros only, as they do with it on every sensor
/// (`ideal_sensors_navigate_onto_truth_on_every_shipped_scenario` in tests/physics.rs, whose
/// bounds these are and where they are derived: round-off for static and land, ≤ 1.1e-3 m
/// and 1.1e-9 rad, asserted < 0.01 m and < 1e-6°; the manoeuvres' transitions for air,
/// ≤ 0.29 m and 1.3e-6°, asserted < 0.5 m and < 1e-3°). Ĉ_s^g does not turn with the
/// table, so its rotation adds no mid-interval error; the s rebuild of the modified
/// structure errs like the g one (second order in tilt and Ω·T, turning with the table).
/// A computer that took s for g would instead see gravity through the 1.2-1.3° tilt: a
/// horizontal bias of 2% of g, kilometres in the hour.
#[test]
fn a_calibrated_computer_with_ideal_sensors_on_s_navigates_onto_truth() {
    for (stem, h_max, a_max) in [
        ("static", 0.01, 1e-6),
        ("land", 0.01, 1e-6),
        ("air", 0.5, 1e-3),
    ] {
        for structure in ["modified", "traditional"] {
            for schedule in ["none", "continuous"] {
                let sc = shipped(
                    stem,
                    &[
                        ("imu.preset", "ideal"),
                        ("turntable.tilted_sensors", "gyros"),
                        ("turntable.structure", structure),
                        ("turntable.schedule", schedule),
                        ("nav.mode", "physical"),
                        ("nav.assumed_geometry", "true"),
                    ],
                );
                let s = summary(&sc.to_sim_config());
                let h = max_abs(&s, "horiz");
                let a = ["roll", "pitch", "heading"]
                    .iter()
                    .map(|q| max_abs(&s, q))
                    .fold(0.0, f64::max);
                assert!(
                    h < h_max && a < a_max,
                    "{stem} {structure} {schedule}: max horiz {h} m, attitude {a}°"
                );
            }
        }
    }
}

/// What the accelerometers on s sense, seen by a computer that takes s for g: ideal sensors at
/// rest (20°N, level, heading north), traditional structure, the table still, the computer
/// uncalibrated (`nominal`) and `aligned`, so that it navigates g from its true attitude with
/// exact gyro increments. With every sensor on g this costs no navigation error at all
/// (tests/calibration.rs); with the accelerometers on s they output f^s = C_g^s f^g, which the
/// computer takes for f^g. At θ = 0 and with no other tilt C_g^n = C_g^s =: C, so the
/// specific-force error in n is C (C − I) Cᵀ f^n = (C − I) f^n: with f^n = (0, 0, g) a
/// constant horizontal bias b = g (C₁₃, C₂₃) (to first order g (−α, β)), C the paper's
/// eq. (6) matrix. The Schuler-Foucault response to a constant bias from rest peaks at
/// t = π/ω with |z| = 2|b|R/g·cos(ω_f t/2) (`accelerometer_bias_gives_the_schuler_oscillation`
/// in tests/physics.rs, from whose solution this is): 2R·√(C₁₃² + C₂₃²), g cancelling.
/// Tolerances as there, ±1% on the time and ±2% on the amplitude (R_M/R_N anisotropy 0.6%,
/// tilt-azimuth coupling < 1%, the Foucault factor cos(ω_f t/2) = 0.9995); the tilt is small
/// enough (|(α, β)| = 1.1e-3 rad, a 14 km peak, ε = 2.2e-3 rad) that the neglected second
/// order stays below 0.3%.
#[test]
fn accelerometers_on_s_read_gravity_through_the_tilt() {
    let tilt = [0.05 * DEG, -0.04 * DEG, 0.1 * DEG];
    let mut cfg = with_mode(base_config(0.0), FidelityMode::Physical);
    cfg.turntable.structure = Structure::Traditional;
    cfg.turntable.geometry.tilt_gs = tilt;
    cfg.turntable.assumed = AssumedGeometry::Nominal;
    cfg.turntable.tilted_sensors = TiltedSensors::Gyros;
    cfg.nav.init = Initialisation::Aligned;
    let (mut peak_t, mut peak_h) = (0.0, 0.0);
    let mut sink = |s: &Sample| {
        let h = s.errors.get("horiz").unwrap();
        if h > peak_h {
            peak_h = h;
            peak_t = s.errors.t;
        }
    };
    run(&cfg, 50.0, &mut sink).expect("no self-alignment to fail");
    let pos = Position {
        lat: 20.0 * DEG,
        lon: 110.0 * DEG,
        height: 500.0,
    };
    let e = EarthState::new(&pos, &Vec3::zeros());
    let g = sins_core::gravity(pos.lat, pos.height);
    let r = (e.r_m * e.r_n).sqrt() + pos.height;
    let ws = (g / r).sqrt();
    let wf = sins_core::OMEGA_IE * pos.lat.sin();
    let w = (ws * ws + wf * wf).sqrt();
    let t_peak = std::f64::consts::PI / w;
    assert!(
        (peak_t - t_peak).abs() < 0.01 * t_peak,
        "peak at {peak_t} s, theory {t_peak} s"
    );
    let c = paper_tilt_matrix(tilt[0], tilt[1], tilt[2]);
    let amp = 2.0 * r * c[(0, 2)].hypot(c[(1, 2)]);
    assert!(
        (peak_h - amp).abs() < 0.02 * amp,
        "peak {peak_h} m, theory {amp} m"
    );
    // With the accelerometers on g the same computer navigates exactly (tests/calibration.rs):
    // the difference is where the accelerometers sit, nothing else.
    cfg.turntable.tilted_sensors = TiltedSensors::All;
    assert!(max_abs(&summary(&cfg), "horiz") < 0.01);
}
