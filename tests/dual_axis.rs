//! The dual-axis table: the gimbal chain in the whole chain (truth → sensors on the inner
//! gimbal → computer → mechanization). Every tolerance is derived from the theory beside it.

use sins_core::run;
use sins_core::AssumedGeometry;
use sins_core::FidelityMode;
use sins_core::DEG;
use sins_core::{NullSink, Sample, SimConfig};
use sinsrot_workspace::{base_config, dual, eight_position, tilt_everything};

/// The largest horizontal error (m) and the largest attitude error (°) of a run of `cfg`.
fn largest_errors(cfg: &SimConfig) -> (f64, f64) {
    let s = run(cfg, 10.0, &mut NullSink).expect("no self-alignment to fail");
    let h = s.quantity("horiz").unwrap().max.abs();
    let a = ["roll", "pitch", "heading"]
        .iter()
        .map(|q| s.quantity(q).unwrap().max.abs())
        .fold(0.0, f64::max);
    (h, a)
}

/// Ideal sensors on a dual-axis table navigate back onto the truth: 1 h at 50 Hz, static and
/// land (10 m/s), the 8-position sequence at 6 °/s with 10 s dwells (a 320 s cycle, so the
/// hour holds 11 cycles and 180 rate steps); equivalent mode with every angle of the chain
/// tilted, physical mode with coincident frames, and physical mode with the tilted chain
/// known to the computer (`true`). Bounds 0.01 m and 1e-6°, as for one axis
/// (tests/physics.rs), whose round-off budget (≤ 1.1e-9 rad, ≤ 1.1e-3 m) holds unchanged:
/// the updates are the same operations.
///
/// What a second axis adds:
/// - during a turn, g spins about one axis fixed in g (the inner spin axis, or the outer
///   axis, which stands still in g while the inner gimbal dwells), so the motion is the same
///   steady coning as on one axis: error below 1e-20 rad/s;
/// - at each rate step the rate is not linear in time, and the two-sample coning term
///   (1/12)Δθ₁ × Δθ₂ misses by at most (1/12 + 1/8)·|ω_ie|·Ω·T² = 6.4e-10 rad (the second
///   term for a step inside an interval: ½ a × b with a, b the two parts). In n the start and
///   the stop of one turn give opposite errors (ω_ie^n × u^n, u^n the same physical axis at
///   both ends), so the sum stays at one step's worth: 6.4e-10 rad, 4e-3 m through R.
///
/// With the round-off: 5e-3 m and 1.2e-9 rad = 7e-8°, inside the bounds.
#[test]
fn ideal_sensors_on_a_dual_axis_table_navigate_onto_truth() {
    for speed in [0.0, 10.0] {
        let flat = dual(base_config(speed), eight_position(6.0, 10.0));
        let cases = [
            (
                "equivalent, tilted",
                FidelityMode::Equivalent,
                tilt_everything(flat.clone()),
                None,
            ),
            (
                "physical, coincident",
                FidelityMode::Physical,
                flat.clone(),
                None,
            ),
            (
                "physical, tilted, known",
                FidelityMode::Physical,
                tilt_everything(flat.clone()),
                Some(AssumedGeometry::True),
            ),
        ];
        for (name, mode, mut cfg, assumed) in cases {
            cfg.nav.mode = mode;
            if let Some(a) = assumed {
                cfg.turntable.assumed = a;
            }
            let (h, a) = largest_errors(&cfg);
            assert!(
                h < 0.01 && a < 1e-6,
                "{speed} m/s, {name}: max horiz {h} m, attitude {a}°"
            );
        }
    }
}

/// Every preset, each with a step in rate and with a bounded acceleration of 2 °/s² (so that
/// every PSINS turn has ramps of 0.3 s and the 6 °/s presets of 3 s), ideal sensors, 1 h at
/// 50 Hz, static: equivalent mode on the tilted chain, physical mode on it known (`true`).
/// Bounds 0.01 m and 1e-6° as above. A bounded acceleration only lowers the coning residual
/// of the steps: the rate is then continuous and piecewise linear, which the two-sample
/// correction integrates exactly but at the kinks, whose error (T²/12)·|ω_ie|·ΔA·T is below
/// the step's (T²/12)·|ω_ie|·Ω (ΔA·T ≤ 2 °/s²·0.02 s ≪ Ω). `dual-continuous` turns both axes
/// at once: ω^g = Ω_i e_z + Ω_o u′(t) (+ the Earth rate), u′ = R_z(−Ω_i t) u the outer axis
/// in g, and the two-sample correction leaves (T⁴/24)·ω × ω̈ per update (tests/physics.rs).
/// The table's part, ω̈ = −Ω_i²Ω_o u′, gives −(T³/24)·Ω_i³Ω_o·(e_z × u′) per second, a
/// direction that turns in n about the outer axis at Ω_o, so that its integral stays below
/// 2·(T³/24)·Ω_i³ = 7.7e-10 rad; the Earth rate's part, which need not turn, is at most
/// (T³/24)·(Ω_i + Ω_o)³·ω_ie = 1.2e-13 rad/s, 4.3e-10 rad in the hour. Together 1.2e-9 rad,
/// below the 1e-6° (1.7e-8 rad) bound with the round-off. (At 10 Hz these terms are 125
/// times larger: over a day they reach 1e-5° and metres, which is why a physical computer
/// on a `dual-continuous` table needs a higher rate than PSINS's 10 Hz; tests/analytic.rs.)
#[test]
fn every_preset_navigates_ideal_sensors_onto_truth() {
    use sins_core::{preset, OuterAxis, SchemePreset};
    for p in SchemePreset::ALL {
        for accel in [f64::INFINITY, 2.0 * DEG] {
            let mut flat = dual(base_config(0.0), preset(p, OuterAxis::Y));
            flat.turntable.max_accel_rps2 = accel;
            let tilted = tilt_everything(flat);
            for (mode, assumed) in [
                (FidelityMode::Equivalent, AssumedGeometry::Nominal),
                (FidelityMode::Physical, AssumedGeometry::True),
            ] {
                let mut cfg = tilted.clone();
                cfg.nav.mode = mode;
                cfg.turntable.assumed = assumed;
                let (h, a) = largest_errors(&cfg);
                assert!(
                    h < 0.01 && a < 1e-6,
                    "{p} accel {accel}: {mode:?}: max horiz {h} m, attitude {a}°"
                );
            }
        }
    }
}

/// 24 h on a static base with constant biases on every axis (0.01 °/h, 100 µg; PSINS's
/// demo), the equivalent mode, 10 Hz.
///
/// A single-axis scheme (`4-stage`) modulates the horizontal biases and leaves the vertical
/// drift ε_U = 0.01 °/h unmodulated. The static closed form of docs/analytic.md (§5,
/// `StaticModel`: z = x_E + i x_N = p₀ + p₁t + p₊e^{iΩt} + p₋e^{−iΩt} + Schuler-Foucault terms,
/// whose p₁t is the secular drift of the longitude that an up drift leaves) for ε^n =
/// [0, 0, ε_U] alone must then give the simulated horizontal position within 2% of its peak:
/// what the modulated biases add is a ripple at the 360 s cycle, ≤ |∇|T²/(4π²) = 3.3 m of
/// position from the accelerometers and ε_H·T/(2π)·R = 0.6 m from the gyros, 0.05% of the
/// ~9 km peak.
///
/// A dual-axis scheme leaves nothing per cycle (the engine's own cycle mean of the gyro
/// errors in b is zero to the rounding of 10⁵ interval means, 1e-12 of the bias), so the
/// static model's secular term p₁t, which only the cycle mean drives, is absent: what is
/// left is the bounded response to a zero-mean periodic drift, and over the day
/// `16-position-improved` and `dual-continuous` stay below the single-axis peak. That
/// comparison is no theorem: the 8-position and original 16-position orders, whose 5047 s
/// cycle (half-cycle) sits on the 5060 s Schuler period at 20°, are driven at resonance and
/// exceed it within the day (twice over; `sinsrot compare-schemes` shows them), bounded
/// only on a longer scale.
#[test]
fn a_second_axis_removes_the_secular_error_of_the_vertical_drift() {
    use sins_core::analytic::closed_form::{StaticInputs, StaticModel, StaticState};
    use sins_core::cycle_residue;
    use sins_core::{orientation_cycle_s, preset, OuterAxis, SchemePreset};
    use sins_core::{DPH, UG};
    let biased = |p: SchemePreset| {
        let mut cfg = dual(base_config(0.0), preset(p, OuterAxis::Y));
        cfg.duration_s = 86_400.0;
        cfg.imu.rate_hz = 10.0;
        for k in 0..3 {
            cfg.imu.errors.gyro[k].bias = 0.01 * DPH;
            cfg.imu.errors.accel[k].bias = 100.0 * UG;
        }
        cfg
    };
    let horizontal = |cfg: &SimConfig| {
        let mut out = Vec::new();
        run(cfg, 1.0 / 60.0, &mut |s: &Sample| {
            out.push((s.errors.t, s.errors.values[5], s.errors.values[6]))
        })
        .expect("no self-alignment to fail");
        out
    };
    // Single axis against the closed form of its vertical drift.
    let single = biased(SchemePreset::FourStage);
    let pos = single.trajectory.start.position;
    let model = StaticModel::new(pos.lat, pos.height);
    let sol = model.solve(
        &StaticState::default(),
        &StaticInputs {
            drift_n_rps: [0.0, 0.0, 0.01 * DPH],
            accel_bias_n_mps2: [0.0, 0.0],
        },
    );
    let sim = horizontal(&single);
    let peak = sim.iter().map(|&(_, n, e)| n.hypot(e)).fold(0.0, f64::max);
    let worst = sim
        .iter()
        .map(|&(t, n, e)| {
            let [xe, xn] = sol.position_m(t);
            (n - xn).hypot(e - xe)
        })
        .fold(0.0, f64::max);
    assert!(peak > 1000.0, "single-axis peak {peak} m");
    assert!(
        worst < 0.02 * peak,
        "{worst} m off the closed form, peak {peak} m"
    );
    // Two axes: nothing left per cycle, no secular error.
    for p in [
        SchemePreset::SixteenPositionImproved,
        SchemePreset::DualContinuous,
    ] {
        let cfg = biased(p);
        if let Ok(period) = orientation_cycle_s(&cfg.turntable.axis_profiles(false)) {
            let left = cycle_residue(&cfg, period).gyro_b_rps.norm();
            assert!(
                left < 1e-12 * 0.01 * DPH,
                "{p}: {left} rad/s left per cycle"
            );
        }
        let dual_peak = horizontal(&cfg)
            .iter()
            .map(|&(_, n, e)| n.hypot(e))
            .fold(0.0, f64::max);
        assert!(dual_peak < peak, "{p}: {dual_peak} m against {peak} m");
    }
}

/// Scale-factor and axis-misalignment errors over one cycle, every periodic preset: the
/// engine's own cycle mean of the gyro errors in b ([`cycle_residue`], from the sensors'
/// simulated errors on a static base) against the step lists' closed form
/// (`scheme::cycle_mean_scale_misalignment`, the table's own rate), nominal chain. The
/// engine's sensors also feel the Earth rate: for a scale factor k on every gyro that adds
/// C k Cᵀ ω_ie = k·ω_ie^b exactly, subtracted here; a misalignment m adds at most
/// |δK|·|ω_ie| ≤ √6·m·7.3e-5 rad/s, the tolerance of that case (plus 1e-12 of the table
/// part for the rounding of 10⁵ interval means). The equivalent mode carries each interval's
/// error k∫C_b^g ω dt into b through the interval's mean C̄_g^b, so the Earth-rate part comes
/// back as C̄ C̄ᵀ k ω_ie instead of k ω_ie: off by (ΩT)²/12 of it, Ω = 6 °/s the fastest
/// table rate and T = 0.1 s (9e-6 of 20 ppm × 7.3e-5 rad/s = 1.3e-14 rad/s; twice that is the
/// scale factors' tolerance). Which presets cancel what, from the closed
/// form: a reversing scheme (reciprocating, 4-stage) and the PSINS dual-axis orders cancel the
/// table-rate part of both; `continuous` and `indexed`, turning one way, leave k·Ω along z.
#[test]
fn scale_factor_and_misalignment_left_per_cycle_match_the_closed_form() {
    use nalgebra::{Matrix3, Vector3};
    use sins_core::cycle_residue;
    use sins_core::equivalent::cycle_mean_scale_misalignment;
    use sins_core::ARCSEC;
    use sins_core::OMEGA_IE;
    use sins_core::{orientation_cycle_s, preset, OuterAxis, SchemePreset};
    let k = 20e-6;
    let m = 10.0 * ARCSEC;
    for p in SchemePreset::ALL {
        if matches!(p, SchemePreset::DualContinuous | SchemePreset::Continuous) {
            continue; // no step list: the closed form integrates cycles of steps
        }
        for scale in [true, false] {
            let mut cfg = dual(base_config(0.0), preset(p, OuterAxis::Y));
            cfg.imu.rate_hz = 10.0;
            let mut dk = Matrix3::zeros();
            for a in 0..3 {
                let g = &mut cfg.imu.errors.gyro[a];
                if scale {
                    g.scale_factor = k;
                    dk[(a, a)] = k;
                } else {
                    g.misalignment = [m, -m];
                }
            }
            if !scale {
                // The sensitive axis of gyro a is e_a + m₁e_{a+1} + m₂e_{a+2} (cyclic), so the
                // error matrix has row a = [.., m₁ at a+1, m₂ at a+2].
                for a in 0..3 {
                    dk[(a, (a + 1) % 3)] = m;
                    dk[(a, (a + 2) % 3)] = -m;
                }
            }
            let profiles = cfg.turntable.axis_profiles(false);
            let period = orientation_cycle_s(&profiles).unwrap();
            let table = cycle_mean_scale_misalignment(&profiles, OuterAxis::Y, dk).unwrap();
            let got = cycle_residue(&cfg, period).gyro_b_rps;
            let lat = cfg.trajectory.start.position.lat;
            let w_ie_b = Vector3::new(0.0, OMEGA_IE * lat.cos(), OMEGA_IE * lat.sin());
            let (earth, tol) = if scale {
                let omega_t = (6.0 * DEG) * 0.1;
                (
                    w_ie_b * k,
                    2.0 * omega_t * omega_t / 12.0 * k * OMEGA_IE + 1e-12 * table.norm(),
                )
            } else {
                (
                    Vector3::zeros(),
                    6f64.sqrt() * m * OMEGA_IE + 1e-12 * table.norm(),
                )
            };
            let d = (got - earth - table).norm();
            assert!(
                d <= tol,
                "{p} scale {scale}: engine {got:?}, closed form {table:?}, off {d:e} > {tol:e}"
            );
        }
    }
}

/// `sins_core::tolerance` on a dual-axis table probes 14 angles: the single-axis 10 (the s-f
/// tilt labelled as the inner/outer non-orthogonality it is there) and the outer gimbal's
/// bearing tilt (a, b, c) and encoder offset; a single-axis table keeps its 10.
///
/// The physics check, in closed form. True frames coincident, outer axis along f's x = body
/// x (right), level body at heading 0 (C_b^n = I), ideal sensors, aligned start (the
/// computer navigates the true g): C_g^b = C_ob^f·R_x(θ_o)·R_z(θ_i). A residual r of the
/// outer encoder offset makes the computer read θ̂_o = θ_o + r, so it reports
/// Ĉ_b^n = C_g^n·Ĉ_b^g = C_b^n·R_x(θ_o)·R_x(−θ_o − r) = C_b^n·R_x(−r): a rotation about body
/// x by r whatever both gimbals do, which (C_b^n = R_z(ψ)·R_x(θ)·R_y(φ)) is a pitch error
/// of exactly |r| and no roll or heading. A residual r of the outer tilt b (the paper's
/// matrix: b turns about x) gives Ĉ_b^n = C_b^n·C_ob^f·Ĉ_ob^f ᵀ = C_b^n·R_x(±r): the same
/// pitch error; a and c turn about body y and z and leave the pitch at zero
/// (pitch = asin m₂₁ = 0 for those rotations). So under pitch_err_deg = B the tolerance of
/// the outer encoder and the outer b is B/1 (sensitivity 1″ of pitch per ″), 36″ at
/// B = 0.01°, and outer a and c never reach it. The cost is linear in r, so the quadratic
/// form holds it to the model's round-off; the search bisects to 1e-6 relative; the
/// simulated pitch differs from r by the navigation's round-off, ≤ 1.2e-9 rad (the first
/// test) = 7e-6 of 36″ = 1.75e-4 rad. Bound: 1e-4 relative for both the tolerance and the
/// simulated cost. Two 320 s cycles of the 8-position sequence at 10 Hz keep it short.
#[test]
fn tolerance_probes_the_outer_gimbal_whose_encoder_offset_reads_as_pitch() {
    use sins_core::tolerance::{
        analyse, angles, sequential, Budget, Slot, DUAL_AXIS_ANGLES, SINGLE_AXIS_ANGLES,
    };
    use sins_core::OuterAxis;
    let mut single = base_config(0.0);
    single.nav.mode = FidelityMode::Physical;
    assert_eq!(angles(&single), &SINGLE_AXIS_ANGLES[..]);
    let mut cfg = dual(base_config(0.0), eight_position(6.0, 10.0));
    cfg.turntable.outer_axis = OuterAxis::X;
    cfg.nav.mode = FidelityMode::Physical;
    cfg.duration_s = 640.0;
    cfg.imu.rate_hz = 10.0;
    assert_eq!(angles(&cfg), &DUAL_AXIS_ANGLES[..]);
    let budget = Budget::parse("pitch_err_deg=0.01").unwrap();
    let t = analyse(&cfg, &budget, &sequential, &|| false).unwrap();
    let rows = t.rows();
    assert_eq!(rows.len(), 15, "14 angles and the worst direction");
    let keys: Vec<&str> = rows.iter().map(|r| r.key.as_str()).collect();
    for key in [
        "nav.calibration.residual_outer_tilt_arcsec[0]",
        "nav.calibration.residual_outer_tilt_arcsec[1]",
        "nav.calibration.residual_outer_tilt_arcsec[2]",
        "nav.calibration.residual_outer_encoder_arcsec",
        "nav.calibration.residual_encoder_arcsec[0]",
    ] {
        assert!(keys.contains(&key), "{key} missing from {keys:?}");
    }
    assert!(rows.iter().any(|r| r.label == "inner-outer a"), "{keys:?}");
    let row = |slot: Slot| {
        let i = t.probed.iter().position(|a| a.slot == slot).unwrap();
        &rows[i]
    };
    let b_arcsec = 0.01 * 3600.0;
    for slot in [Slot::Encoder(1), Slot::TiltOuter(1)] {
        let c = &row(slot).confirmed;
        let tol = c.tolerance_arcsec.unwrap();
        assert!(
            (tol - b_arcsec).abs() <= 1e-4 * b_arcsec,
            "{slot:?}: tolerance {tol}″ against B/1 = {b_arcsec}″"
        );
        let sim = c.simulated.unwrap();
        assert!(
            (sim - 0.01).abs() <= 1e-4 * 0.01,
            "{slot:?}: simulated pitch cost {sim}° against 0.01°"
        );
    }
    for slot in [Slot::TiltOuter(0), Slot::TiltOuter(2)] {
        assert_eq!(row(slot).confirmed.tolerance_arcsec, None, "{slot:?}");
    }
    let worst = t.worst.tolerance_arcsec.unwrap();
    for r in &rows {
        if let Some(tol) = r.confirmed.tolerance_arcsec {
            assert!(
                worst <= tol * (1.0 + 1e-9),
                "worst {worst}″ above {}: {tol}″",
                r.label
            );
        }
    }
}
