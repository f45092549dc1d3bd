//! Physics tests of the whole chain (truth → sensors → navigation computer → mechanization →
//! errors). Every tolerance is derived from the theory stated beside it, never from the
//! output under test.

use sins_core::frames::Vec3;
use sins_core::run;
use sins_core::scenario::Scenario;
use sins_core::AssumedGeometry;
use sins_core::FidelityMode;
use sins_core::Summary;
use sins_core::{gravity, EarthState, Position, OMEGA_IE};
use sins_core::{NullSink, Sample, SimConfig};
use sins_core::{DEG, DPH, UG};
use sinsrot_workspace::{base_config, rotating, scenario_text, with_mode};

fn summary(cfg: &SimConfig) -> Summary {
    run(cfg, 10.0, &mut NullSink).expect("no self-alignment to fail")
}

fn max_abs(s: &Summary, q: &str) -> f64 {
    s.quantity(q).unwrap().max.abs()
}

fn max_attitude(s: &Summary) -> f64 {
    ["roll", "pitch", "heading"]
        .iter()
        .map(|q| max_abs(s, q))
        .fold(0.0, f64::max)
}

fn paper_position() -> Position {
    Position {
        lat: 20.0 * DEG,
        lon: 110.0 * DEG,
        height: 500.0,
    }
}

/// Ideal sensors navigate back onto the truth: static and land, 1 h at 50 Hz, both fidelity
/// modes, with and without 6°/s rotation. What is left is round-off, and 0.01 m / 1e-6° bound it.
///
/// Truncation is nil navigating b: the body rate and specific force are constant, and the
/// two-sample coning and sculling corrections are exact for increments linear in time.
/// Navigating the spinning sensor frame g, the rate Ω_T e_z + R_z(−Ω_T t) ω^b_⊥ (+ the
/// vertical Earth rate) is not linear in time: the two-sample correction leaves (T⁴/24)·ω × ω̈
/// per update, here −(T⁴/24)·Ω_T³·e_z × ω^b_⊥, an east drift (ω_ie cos L)(Ω_T T)³/24 =
/// 2.6e-14 rad/s at 50 Hz (its closed form is tested below, in
/// [`a_turning_sensor_frame_leaves_the_two_sample_truncation_as_an_east_and_a_north_drift`]): 9.5e-11 rad
/// in the hour, a tenth of the round-off below.
///
/// Round-off, with u = 2⁻⁵³ ≈ 1.1e-16 and N = 3600 s · 50 Hz = 1.8e5 updates of T = 0.02 s:
/// - attitude: each update passes the unit quaternion through two Hamilton products (four-term
///   sums, ≤ 4u per component each) and a renormalisation (≤ 6u): ≤ 14u per component, so
///   |δq| ≤ 28u and the orientation moves by at most c·u, c = 56. Even if every rounding went
///   the same way (as they nearly do for the quaternion of g, which turns by the same
///   2.1e-3 rad every update), the drift is at most N·c·u = 1.1e-9 rad = 6.4e-8° after 1 h,
///   a sixteenth of 1e-6°;
/// - position through the attitude: that drift is about the vertical spin axis (a heading
///   error δψ; the level components of the quaternion are small, and so are their roundings).
///   The Earth rate turns it into a level error ψ ≤ Ω cos L ∫δψ dt ≤ Ω cos L·N·c·u·t/2
///   (δψ growing linearly), 1.4e-10 rad at 1 h, which the position follows without overshoot
///   (for ψ = a·t² the Schuler loop gives x = R·a·(t² − 2(1 − cos ω_s t)/ω_s²) ≤ R·ψ):
///   ≤ 8.8e-4 m;
/// - position directly: latitude and longitude (rad, below 2) are rounded by at most half an
///   ulp, 1.1e-16 rad = 0.7 nm, at every update of the truth and of the navigation:
///   ≤ 2·N·0.7 nm = 2.5e-4 m; velocity roundings (≤ u·(|v| + g·T) ≈ 1e-15 m/s per update)
///   move the position by less than 1e-6 m.
///
/// Sum: 1.1e-3 m, a ninth of 0.01 m.
#[test]
fn ideal_sensors_static_and_land_navigate_onto_truth() {
    for speed in [0.0, 10.0] {
        for mode in [FidelityMode::Equivalent, FidelityMode::Physical] {
            for rate in [0.0, 6.0] {
                let cfg = with_mode(rotating(base_config(speed), rate), mode);
                let s = summary(&cfg);
                let h = max_abs(&s, "horiz");
                let a = max_attitude(&s);
                assert!(
                    h < 0.01 && a < 1e-6,
                    "speed {speed} m/s, {mode:?}, {rate}°/s: max horiz {h} m, attitude {a}°"
                );
            }
        }
    }
}

/// The one truncation that navigating a turning sensor frame adds, in closed form. With the
/// table at Ω_T about the vertical, g turns at ω^g = (Ω_T + ω_ie sin L) e_z + R_z(−Ω_T t) a,
/// a = ω_ie cos L north (in g at t = 0). One update's motion is the product of a turn x e_z,
/// x = Ω_T T, and a small one a′T about the Earth-rate direction a′ in g at the interval's
/// start; its exact rotation vector (Baker-Campbell-Hausdorff, first order in a′T) is
/// x e_z + (x/2)cot(x/2)·a′T − (x/2)·w T, w = e_z × a′, while the computer's two-sample vector
/// Δθ + (1/12)Δθ₋ × Δθ is x e_z + (sin x/x + (1 − cos x)/6)·a′T − ((1 − cos x)/x)·w T. They
/// differ by δφ = −(x³/24)·w T − (x⁴/360)·a′T: the (T⁴/24)·ω × ω̈ of a rate that is not linear
/// in time. An error δφ of the rotation vector φ ≈ x e_z is a rotation error J(φ)·δφ,
/// J ≈ I + ½[φ×] (the Jacobian of the rotation vector), which turns the w part by x/2 into
/// a′: (x⁴/48)·a′T. In n, w is the fixed west and a′ north, so the computer sees constant
/// drifts of −(ω_ie cos L)·x³/24 east and −(ω_ie cos L)·(1/48 − 1/360)·x⁴ =
/// −(13/720)(ω_ie cos L)·x⁴ north, rad/s. So a physical computer on a turning table with ideal
/// sensors must make exactly the errors of a computer without a table whose east and north
/// gyros have those biases.
///
/// 24 h at 10 Hz with Ω_T = 30 °/s (x = 0.052: the east drift is 2.3e-9 °/h, a heading error
/// of ~1e-5 rad; the north one, 0.43·x of it, matters through the secular east error it
/// drives). Tolerance 1% of each peak, which covers what the closed form leaves out:
/// - the next terms of the expansion, relative x² = 0.27%;
/// - terms of second order in the Earth rate, relative ω_ie/Ω_T = 1.4e-4, and the vertical
///   Earth rate in the spin, 3·ω_ie sin L/Ω_T = 1.4e-4;
/// - round-off: at most N·c·u = 8.64e5 · 56 · 1.1e-16 = 5.3e-9 rad in a day (the bound of
///   [`ideal_sensors_static_and_land_navigate_onto_truth`]), 0.05% of the heading peak.
///
/// Without the north drift the east position differs by 9% (16% with its sign turned), so the
/// test tells it.
#[test]
fn a_turning_sensor_frame_leaves_the_two_sample_truncation_as_an_east_and_a_north_drift() {
    let rate_dps = 30.0;
    let mut table = with_mode(rotating(base_config(0.0), rate_dps), FidelityMode::Physical);
    table.duration_s = 86_400.0;
    table.imu.rate_hz = 10.0;
    let x = rate_dps * DEG * table.dt_s();
    let horizontal_earth_rate = OMEGA_IE * (20.0 * DEG).cos();
    let east = -horizontal_earth_rate * x.powi(3) / 24.0;
    let north = -horizontal_earth_rate * (13.0 / 720.0) * x.powi(4);
    let mut drifting = base_config(0.0);
    drifting.duration_s = table.duration_s;
    drifting.imu.rate_hz = table.imu.rate_hz;
    // Heading north, level: body x is east, y north.
    drifting.imu.errors.gyro[0].bias = east;
    drifting.imu.errors.gyro[1].bias = north;
    let (with_table, with_drift) = (summary(&table), summary(&drifting));
    for q in [
        "roll",
        "pitch",
        "heading",
        "north",
        "east",
        "vel_east",
        "vel_north",
    ] {
        let (a, b) = (max_abs(&with_table, q), max_abs(&with_drift, q));
        assert!(
            (a - b).abs() <= 0.01 * b,
            "{q}: table {a:.6e}, drifts {east:.3e} east, {north:.3e} north rad/s: {b:.6e}"
        );
    }
}

/// A day on a turning table with ideal sensors stays within round-off and the truncation
/// above: physical mode, 6 °/s, 24 h at 50 Hz (N = 4.32e6 updates). Bounds: round-off
/// N·c·u = 4.32e6 · 56 · 1.1e-16 = 2.7e-8 rad (the worst case of
/// [`ideal_sensors_static_and_land_navigate_onto_truth`]); the east drift
/// (ω_ie cos L)(Ω_T T)³/24 = 2.6e-14 rad/s, whose heading response stays below
/// 2·drift/(ω_ie cos L) = 7.7e-10 rad. Sum 2.8e-8 rad = 1.6e-6°.
///
/// This is where table angles that do not telescope show: when each interval's start angle
/// was evaluated at (k+1)·T − T rather than at the previous interval's end k·T, the two
/// differed by up to ulp(Ω_T t) = 1.5e-12 rad late in the day, and the integrated sensor frame
/// fell behind its encoders by a walk of such steps: a heading error of 4e-5°, 25 times the
/// bound.
#[test]
fn a_day_on_a_turning_table_stays_within_round_off() {
    let mut cfg = with_mode(rotating(base_config(0.0), 6.0), FidelityMode::Physical);
    cfg.duration_s = 86_400.0;
    let a = max_attitude(&summary(&cfg));
    assert!(a < 1.6e-6, "largest attitude error {a:.3e}°");
}

/// Every shipped scenario with ideal sensors, in both modes, with and without rotation, and in
/// the physical mode both with coincident frames and with the scenario's tilts calibrated
/// (assumed = true). Static and land as above (round-off: ≤ 1.1e-9 rad, ≤ 1.1e-3 m). The
/// calibrated computer rebuilds the g-frame z increment at the mid-interval encoder angle,
/// which errs by about (Ω_T T)²/24 · |tilt| · |ω^f| T ≈ 1e-14 rad per update, but along a
/// direction that turns with the table, so that it stays below 1e-11 rad.
///
/// Air: < 0.5 m and < 1e-3°. Its manoeuvres change the rates along raised sines w = 0.5 s wide
/// by Σ|Δω| = 0.70 rad/s over twelve transitions (eight pitch-rate changes of 2.5°/s, four
/// roll-rate changes of 5°/s), plus 0.06 rad/s of coordinated-turn heading rate; the
/// acceleration changes by ∫|ȧ| dt ≈ 90 m/s² (pull-ups and push-overs at 150-180 m/s, the
/// ±1.5 m/s² segments, the turn's centripetal 5.7 m/s² turning through 180°), the specific
/// force in the body by Σ|Δf| ≲ 110 m/s² (with gravity's turn in pitch and roll). Besides the
/// round-off, with T = 0.02 s and Ω_T = 6°/s:
/// - truth: RK4 is Simpson's rule on the rates, whose error over a transition is at most
///   (w/2880)·T⁴·max|ω⁽⁴⁾| = (w/2880)·T⁴·(|Δω|/2)(π/w)⁴ = 2.2e-8·|Δω| rad: ≤ 1.5e-8 rad;
/// - coning: the two-sample correction leaves (T⁴/24)·ω × ω̈ per update (it is exact for a
///   rate linear in time). Navigating b this sums over a transition to (T³/24)·[ω × ω̇] = 0,
///   ω̇ being zero at both ends. Navigating the spinning g frame, ω̈ also holds the term
///   −2Ω_T e_z × ω̇^b, which leaves (T³/12)·Ω_T²·|Δω| per rate change whatever its width:
///   ≤ 7.3e-9·0.76 = 5.6e-9 rad;
/// - sculling: the same term with the specific force leaves (T³/24)·Ω_T²·|Δf| per change,
///   ≤ 4e-7 m/s in all, which the Schuler loop keeps below δv/ω_s = 3e-4 m;
/// - position: the trapezoid rule leaves (T³/12)·v̈ per update, summing to at most
///   (T²/12)·∫|ȧ| dt = 3e-3 m.
///
/// (The kick formulas were checked against a fine integration of a single transition.)
/// Attitude ≤ 2.2e-8 rad = 1.3e-6°, far inside 1e-3°. A level error reached during the
/// manoeuvres moves the position by at most 2R times itself (the Schuler swing after a step
/// tilt): ≤ 0.28 m, and with the rest ≤ 0.29 m, inside 0.5 m.
#[test]
fn ideal_sensors_navigate_onto_truth_on_every_shipped_scenario() {
    for (stem, h_max, a_max) in [
        ("static", 0.01, 1e-6),
        ("land", 0.01, 1e-6),
        ("air", 0.5, 1e-3),
    ] {
        let base = Scenario::from_toml_str(&scenario_text(stem))
            .and_then(|s| s.with_override("imu.preset", "ideal"))
            .unwrap_or_else(|e| panic!("{stem}: {e}"));
        for schedule in ["none", "continuous"] {
            for (mode, geometry) in [
                ("equivalent", None),
                ("physical", Some(("turntable.tilt_gs_deg", "[0, 0, 0]"))),
                ("physical", Some(("nav.assumed_geometry", "true"))),
            ] {
                let mut sc = base
                    .with_override("turntable.schedule", schedule)
                    .and_then(|s| s.with_override("nav.mode", mode))
                    .unwrap();
                if let Some((k, v)) = geometry {
                    sc = sc.with_override(k, v).unwrap();
                }
                let s = summary(&sc.to_sim_config());
                let (h, a) = (max_abs(&s, "horiz"), max_attitude(&s));
                assert!(
                    h < h_max && a < a_max,
                    "{stem} {schedule} {mode} {geometry:?}: max horiz {h} m, attitude {a}°"
                );
            }
        }
    }
}

/// Constant 100 µg accelerometer bias on x (east) and y (north), static, level, heading north,
/// no rotation. Horizontal error z = δE + i·δN obeys z̈ + 2iω_f ż + ω_s² z = b (b = b_x + i b_y,
/// ω_f = ω_ie sin L the Foucault rate, ω_s = √(g/R) the Schuler rate), whose solution from rest
/// z = (b/ω_s²)[1 − e^{−iω_f t}(cos ωt + i(ω_f/ω) sin ωt)], ω = √(ω_s² + ω_f²), has |z| peaking
/// at t = π/ω ≈ π√(R/g) with |z| = 2|b|R/g. Tolerances: ±1% on the time (the mix of R_M and R_N
/// in R shifts it by < 0.3%, the Earth-rate coupling of tilt and azimuth by less), ±2% on
/// the amplitude per axis against this closed form (the R_M/R_N anisotropy is 0.6%; the
/// azimuth error that tilt and Earth rate build up adds < 1%).
#[test]
fn accelerometer_bias_gives_the_schuler_oscillation() {
    let mut cfg = base_config(0.0);
    let b = 100.0 * UG;
    cfg.imu.errors.accel[0].bias = b;
    cfg.imu.errors.accel[1].bias = b;
    let mut peak_t = 0.0;
    let mut peak_h = 0.0;
    let mut sink = |s: &Sample| {
        let h = s.errors.get("horiz").unwrap();
        if h > peak_h {
            peak_h = h;
            peak_t = s.errors.t;
        }
    };
    let s = run(&cfg, 50.0, &mut sink).expect("no self-alignment to fail");
    let pos = paper_position();
    let e = EarthState::new(&pos, &Vec3::zeros());
    let g = gravity(pos.lat, pos.height);
    let r = (e.r_m * e.r_n).sqrt() + pos.height;
    let ws = (g / r).sqrt();
    let wf = OMEGA_IE * pos.lat.sin();
    let w = (ws * ws + wf * wf).sqrt();
    let t_peak = std::f64::consts::PI / w;
    assert!(
        (peak_t - t_peak).abs() < 0.01 * t_peak,
        "peak at {peak_t} s, theory {t_peak} s"
    );
    // Per-axis extremes of the closed form, sampled at 1 s.
    let (mut th_e, mut th_n) = (0.0f64, 0.0f64);
    for k in 0..=3600 {
        let t = k as f64;
        let (sf, cf) = (wf * t).sin_cos();
        // 1 − e^{−iω_f t}(cos ωt + i(ω_f/ω) sin ωt), times b/ω_s² with b = b(1 + i)
        let (c, sn) = ((w * t).cos(), (wf / w) * (w * t).sin());
        let (re, im) = (1.0 - (cf * c + sf * sn), -(cf * sn - sf * c));
        let k0 = b / (ws * ws);
        let (ze, zn) = (k0 * (re - im), k0 * (re + im));
        th_e = th_e.max(ze.abs());
        th_n = th_n.max(zn.abs());
    }
    let (east, north) = (max_abs(&s, "east"), max_abs(&s, "north"));
    assert!(
        (east - th_e).abs() < 0.02 * th_e,
        "east {east} m, theory {th_e} m"
    );
    assert!(
        (north - th_n).abs() < 0.02 * th_n,
        "north {north} m, theory {th_n} m"
    );
    // And the textbook amplitude without Foucault: 2(b/g)R per axis, |z| = 2√2(b/g)R.
    let amp = 2.0 * b / g * r * 2f64.sqrt();
    assert!(
        (peak_h - amp).abs() < 0.02 * amp,
        "peak {peak_h} m, theory {amp} m"
    );
}

/// Rotation modulates the x and y gyro biases: ε = 0.1°/h on each, 1 h static, level, heading
/// north. Without rotation these are east and north drifts of a static INS
/// (docs/analytic.md §4.6): δL ≈ −(ε/Ω) sin Ωt + (ε/ω_s) cos ω_f t sin ω_s t and the secular
/// δλ ≈ ε·(cos L·t + sin²L sin Ωt/(Ω cos L)), about 13 km north and 11 km east at 1 h
/// (17 km). With the table at Ω_T = 6°/s the biases turn with it, and what is left is the
/// start offset of the modulated drive (docs/analytic.md §6.2): an initial tilt
/// |m₀| = √2·ε/Ω_T = 6.5e-6 rad, whose Schuler oscillation moves the position by at most
/// 2R·|m₀| = 84 m, plus a table-rate ripple of g·|m₀|/Ω_T² ≈ 6 mm. The ratio is at least
/// 17 km / 84 m ≈ 200, so a factor 100 holds with a factor 2 to spare.
#[test]
fn rotation_modulates_horizontal_gyro_bias() {
    for mode in [FidelityMode::Equivalent, FidelityMode::Physical] {
        let mut cfg = with_mode(base_config(0.0), mode);
        cfg.imu.errors.gyro[0].bias = 0.1 * DPH;
        cfg.imu.errors.gyro[1].bias = 0.1 * DPH;
        let still = max_abs(&summary(&cfg), "horiz");
        let turning = max_abs(&summary(&rotating(cfg, 6.0)), "horiz");
        assert!(
            still > 100.0 * turning,
            "{mode:?}: {still} m still, {turning} m turning"
        );
    }
}

/// The fixed-layer z gyro is not modulated. Static, 0.1°/h on z: the azimuth error of a static
/// INS driven by an up-gyro bias ε is φ_U = (ε/ω_ie) sin(ω_ie t) (the Earth-rate loop), and the
/// heading error is −φ_U (heading is clockwise, φ_U counter-clockwise). At t = 1 h this differs
/// from ε t by 1.1%, so the ±2% tolerance tells the two apart only in the sign of the curvature;
/// the Schuler-coupled terms are O(ε tan L/ω_ie · ω_ie/ω_s) ≈ 0.1% of it.
#[test]
fn fixed_layer_z_gyro_drift_is_not_modulated() {
    let eps = 0.1 * DPH;
    let t = 3600.0;
    let expect = -(eps / OMEGA_IE) * (OMEGA_IE * t).sin() / DEG;
    for mode in [FidelityMode::Equivalent, FidelityMode::Physical] {
        for rate in [0.0, 6.0] {
            let mut cfg = with_mode(rotating(base_config(0.0), rate), mode);
            cfg.imu.errors.gyro[2].bias = eps;
            let s = summary(&cfg);
            let got = s.quantity("heading").unwrap().last;
            assert!(
                (got - expect).abs() < 0.02 * expect.abs(),
                "{mode:?} {rate}°/s: heading error {got}°, theory {expect}°"
            );
        }
    }
}

/// With coincident frames and nominal geometry the physical mode sees exactly the errors the
/// equivalent mode assumes, so the two differ only in the frame they navigate: b, which
/// stands nearly still, or g, which turns 2.1e-3 rad every update. The rates are steady
/// (10 m/s straight, constant table rate), so the truncation of the two-sample algorithms is
/// nil in both, and what separates them is the round-off of the spinning quaternion derived in
/// `ideal_sensors_static_and_land_navigate_onto_truth`: heading ≤ N·c·u = 1.1e-9 rad
/// (6.4e-8°), level ≤ 1.4e-10 rad (7.9e-9°), north ≤ 8.8e-4 m and its rate
/// R·Ω cos L·N·c·u = 4.9e-7 m/s, east ≤ 2.5e-4 m (latitude and longitude round-off). The
/// tolerance, 1e-6 of the value or a floor of 1 mm, 1 µm/s and for angles the 9e-9° that 1 mm
/// subtends at the Earth's radius, holds every one of these: heading 6.4e-8° against
/// 1e-6·0.099° = 9.9e-8°, north 8.8e-4 m against 1e-6·1.2 km = 1.2e-3 m.
#[test]
fn physical_mode_without_tilts_matches_equivalent_mode() {
    let mut cfg = rotating(base_config(10.0), 6.0);
    for k in 0..3 {
        cfg.imu.errors.gyro[k].bias = 0.1 * DPH;
        cfg.imu.errors.accel[k].bias = 500.0 * UG;
        cfg.imu.errors.accel[k].scale_factor = 50e-6;
        cfg.imu.errors.accel[k].misalignment = [4.0 * sins_core::ARCSEC; 2];
    }
    let eq = summary(&cfg);
    let ph = summary(&with_mode(cfg, FidelityMode::Physical));
    let mm_deg = 1e-3 / 6.371e6 / DEG;
    for ((k, a), (_, b)) in eq.entries().iter().zip(ph.entries().iter()) {
        if !(k.starts_with("max_") || k.starts_with("final_")) {
            continue;
        }
        let floor = if k.ends_with("_m") {
            1e-3
        } else if k.ends_with("_mps") {
            1e-6
        } else {
            mm_deg
        };
        let tol = (1e-6 * a.abs()).max(floor);
        assert!(
            (a - b).abs() <= tol,
            "{k}: equivalent {a}, physical {b}, tol {tol}"
        );
    }
}

/// An uncalibrated g-s tilt: the computer takes g for s, so the body attitude it reports is
/// off by the tilt as seen from the body, C_s^b(θ) C_g^s C_s^b(θ)ᵀ (aligned, the default
/// initialisation; with `body` minus its value at t = 0, which leaves half the peak-to-peak
/// measured here unchanged). The tilt's rotation vector is (−β, −α, −γ) to first order
/// (eq. 6 linearised: C_g^s ≈ I + [[0, γ, −α], [−γ, 0, β], [α, −β, 0]]), turned by θ = Ωt
/// about z: roll and pitch errors oscillate at the table frequency with amplitude
/// A = √(α² + β²). Tolerance ±10% (second-order terms are O(A²) ≈ 1% of A at these tilts).
#[test]
fn uncalibrated_tilt_makes_level_oscillation_at_table_rate() {
    let (alpha, beta, gamma) = (0.5 * DEG, 0.3 * DEG, 0.4 * DEG);
    let mut cfg = with_mode(rotating(base_config(0.0), 6.0), FidelityMode::Physical);
    cfg.duration_s = 240.0; // four table periods
    cfg.turntable.geometry.tilt_gs = [alpha, beta, gamma];
    cfg.turntable.assumed = AssumedGeometry::Nominal;
    let (mut rmin, mut rmax, mut pmin, mut pmax) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let mut sink = |s: &Sample| {
        let r = s.errors.get("roll").unwrap();
        let p = s.errors.get("pitch").unwrap();
        rmin = rmin.min(r);
        rmax = rmax.max(r);
        pmin = pmin.min(p);
        pmax = pmax.max(p);
    };
    run(&cfg, 50.0, &mut sink).expect("no self-alignment to fail");
    let amp = (alpha * alpha + beta * beta).sqrt() / DEG;
    for (name, lo, hi) in [("roll", rmin, rmax), ("pitch", pmin, pmax)] {
        let a = 0.5 * (hi - lo);
        assert!(
            (a - amp).abs() < 0.1 * amp,
            "{name}: amplitude {a}°, theory {amp}°"
        );
    }
    // With the true geometry assumed (calibrated table) the oscillation disappears: what is
    // left is the O(Ω T)² reconstruction error, far below 1e-6°.
    cfg.turntable.assumed = AssumedGeometry::True;
    let s = summary(&cfg);
    assert!(max_attitude(&s) < 1e-6, "calibrated: {}°", max_attitude(&s));
}

/// Same configuration and seed ⇒ bit-identical summaries, whichever thread runs them.
#[test]
fn same_seed_gives_bit_identical_summaries() {
    let mut cfg = rotating(base_config(10.0), 6.0);
    cfg.duration_s = 600.0;
    for k in 0..3 {
        cfg.imu.errors.gyro[k].white_density = 0.01 * DEG / 60.0;
        cfg.imu.errors.accel[k].markov_sigma = 100.0 * UG;
        cfg.imu.errors.accel[k].markov_tau_s = 300.0;
        cfg.imu.errors.gyro[k].turn_on_sigma = 0.05 * DPH;
    }
    let a = summary(&cfg);
    let c2 = cfg.clone();
    let b = std::thread::spawn(move || summary(&c2)).join().unwrap();
    let bits = |s: &Summary| {
        s.entries()
            .iter()
            .map(|(_, v)| v.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
    cfg.seed += 1;
    assert_ne!(
        bits(&a),
        bits(&summary(&cfg)),
        "a different seed must change the noise"
    );
}

/// The paper's eq. (2) against eq. (4): in the traditional structure the rotation-rate error
/// δΩ stays in the z channel (the computer removes the commanded turn from the rotating z gyro),
/// so it drives the heading like an up-gyro bias ε = δΩ: heading error −(δΩ/ω_ie) sin(ω_ie t)
/// (±2%, as for the z gyro above). In the modified structure the z gyro sits on the fixed layer
/// and δΩ only changes the modulation phase: the heading error stays below the O(δΩ·t·ε/Ω)
/// residue of modulated x/y errors — zero here, as the sensors are ideal — so below 1e-6°.
#[test]
fn rotation_rate_error_leaks_into_z_only_in_the_traditional_structure() {
    use sins_core::Structure;
    let d_omega = 0.1 * DPH;
    let t = 3600.0;
    let mut cfg = rotating(base_config(0.0), 6.0);
    cfg.turntable.rate_error_rps = d_omega;
    cfg.turntable.structure = Structure::Traditional;
    let got = summary(&cfg).quantity("heading").unwrap().last;
    let expect = -(d_omega / OMEGA_IE) * (OMEGA_IE * t).sin() / DEG;
    assert!(
        (got - expect).abs() < 0.02 * expect.abs(),
        "traditional: {got}°, theory {expect}°"
    );
    cfg.turntable.structure = Structure::Modified;
    let got = max_attitude(&summary(&cfg));
    assert!(got < 1e-6, "modified: {got}°");
}

/// The free vertical channel is unstable: a vertical accelerometer bias b gives
/// δḧ = (2g/R) δh + b, so δh = (b/k²)(cosh(kt) − 1) with k = √(2g/R) (time constant ≈ 9.5 min).
/// 20 µg for 30 min: δh ≈ 240 m. The tolerance ±3% covers the neglected Coriolis and
/// horizontal couplings (the horizontal channels stay at rest to < 1e-3 of this). The damped
/// channel must hold it to metres: its loop (ω₀ = 0.01 rad/s) leaves a steady offset of
/// b/ω₀² — 2 m — and the fixed channel none at all.
#[test]
fn vertical_channel_modes() {
    use sins_core::VerticalChannel;
    let b = 20.0 * UG;
    let mut cfg = base_config(0.0);
    cfg.duration_s = 1800.0;
    cfg.imu.errors.accel[2].bias = b;
    cfg.nav.vertical = VerticalChannel::Free;
    let pos = paper_position();
    let e = EarthState::new(&pos, &Vec3::zeros());
    let g = gravity(pos.lat, pos.height);
    let k = (2.0 * g / ((e.r_m * e.r_n).sqrt() + pos.height)).sqrt();
    let expect = b / (k * k) * ((k * 1800.0).cosh() - 1.0);
    let got = summary(&cfg).quantity("up").unwrap().last;
    assert!(
        (got - expect).abs() < 0.03 * expect,
        "free: {got} m, theory {expect} m"
    );
    cfg.nav.vertical = VerticalChannel::Damped;
    let omega0 = sins_core::DAMPING_OMEGA_RPS;
    let steady = b / (omega0 * omega0 - k * k);
    let got = summary(&cfg).quantity("up").unwrap().last;
    assert!(
        (got - steady).abs() < 0.05 * steady,
        "damped: {got} m, theory {steady} m"
    );
    cfg.nav.vertical = VerticalChannel::Fixed;
    assert_eq!(summary(&cfg).quantity("up").unwrap().max, 0.0);
}

/// Runs that share a trajectory can be driven in lockstep over one truth stream; each chain
/// sees the same truth intervals as alone, so the summaries are bit-identical.
#[test]
fn lockstep_group_equals_separate_runs() {
    use sins_core::{run_group, Run};
    let mut a = rotating(base_config(10.0), 6.0);
    a.duration_s = 300.0;
    a.imu.errors.gyro[0].bias = 0.1 * DPH;
    a.imu.errors.accel[1].markov_sigma = 50.0 * UG;
    a.imu.errors.accel[1].markov_tau_s = 100.0;
    let mut b = with_mode(a.clone(), FidelityMode::Physical);
    b.turntable.geometry.tilt_gs = [0.01, 0.02, 0.03];
    fn run_of<'a>(cfg: &'a SimConfig, sink: &'a mut NullSink) -> Run<'a> {
        Run {
            cfg,
            sink,
            prediction: None,
        }
    }
    let (mut s1, mut s2) = (NullSink, NullSink);
    let (group, _) = run_group(
        &mut [run_of(&a, &mut s1), run_of(&b, &mut s2)],
        &[],
        10.0,
        &|| false,
    )
    .expect("not stopped");
    let bits = |s: &Summary| {
        s.entries()
            .iter()
            .map(|(_, v)| v.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&group[0]), bits(&summary(&a)));
    assert_eq!(bits(&group[1]), bits(&summary(&b)));
    // A different trajectory cannot share the truth: the group drives it on its own, and
    // every run's summary is still its run alone's.
    let c = base_config(0.0);
    assert_ne!(c.trajectory, a.trajectory);
    let mut s3 = NullSink;
    let (group, _) = run_group(
        &mut [run_of(&a, &mut s1), run_of(&c, &mut s3)],
        &[],
        10.0,
        &|| false,
    )
    .expect("not stopped");
    assert_eq!(bits(&group[0]), bits(&summary(&a)));
    assert_eq!(bits(&group[1]), bits(&summary(&c)));
}

/// A quantized encoder (resolution q = 20″) on an otherwise perfect physical-mode computer,
/// static for 1 h at 6 °/s. Traditional structure: the gyros on g measure every turn, and
/// the encoder enters only the reported body attitude, C_b^n = C_g^n Ĉ_b^g(θ̂); its error
/// e = θ̂ − θ ∈ [−q/2, q/2] is a turn about the spin axis, so the heading is off by −e and
/// nothing else is: the largest |heading error| is the largest |e_k| over the samples
/// θ_k = Ω k T, within the 1e-6° round-off bound of the ideal runs. (θ moves 432″ = 21.6 q a
/// sample, so e_k/q cycles through 0, 0.4, −0.2, 0.2, −0.4: the largest is 0.4 q, not q/2.)
/// Roll and pitch see none of it. Modified structure: the rebuilt z
/// increment adds Δθ̂ = Δθ + e₁ − e₀, which telescopes, and the report subtracts θ̂ again: the
/// heading error is e(t) − e(0) − e(t) = −e(0) = 0 (θ(0) = 0 reads 0 exactly), so below the
/// round-off bound.
#[test]
fn a_quantized_encoder_costs_half_a_count_of_heading() {
    use sins_core::Structure;
    use sins_core::ARCSEC;
    let q = 20.0 * ARCSEC;
    for structure in [Structure::Traditional, Structure::Modified] {
        let mut cfg = with_mode(rotating(base_config(0.0), 6.0), FidelityMode::Physical);
        cfg.turntable.structure = structure;
        cfg.turntable.encoder.resolution_rad = q;
        let s = summary(&cfg);
        let heading = max_abs(&s, "heading") * DEG;
        let level = max_abs(&s, "roll").max(max_abs(&s, "pitch"));
        assert!(level < 1e-6, "{structure:?}: level {level}°");
        let e_max = (0..=180_000)
            .map(|k| {
                let theta = 6.0 * DEG * k as f64 / 50.0;
                ((theta / q + 0.5).floor() * q - theta).abs()
            })
            .fold(0.0, f64::max);
        match structure {
            Structure::Traditional => assert!(
                (heading - e_max).abs() < 1e-6 * DEG,
                "heading {} arcsec, largest encoder error {} arcsec",
                heading / ARCSEC,
                e_max / ARCSEC
            ),
            Structure::Modified => assert!(heading < 1e-6 * DEG, "heading {heading} rad"),
        }
    }
}
