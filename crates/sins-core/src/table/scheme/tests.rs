use super::*;
use crate::model::attitude::rot_y;

const E: f64 = 1e-12;

/// Rot(u, φ) for a body axis, the rotation a PSINS row post-multiplies.
fn body_rot(a: BodyAxis, phi: f64) -> Matrix3<f64> {
    match a {
        BodyAxis::X => rot_x(phi),
        BodyAxis::Y => rot_y(phi),
        BodyAxis::Z => rot_z(phi),
    }
}

fn unbounded() -> [f64; 2] {
    [f64::INFINITY; 2]
}

#[test]
fn a_ramped_turn_reaches_its_angle_with_continuous_rate() {
    // Trapezoid: 180° at 6 °/s with A = 2 °/s²: ramps of 3 s, duration φ/ω + ω/A = 33 s.
    let (w, a) = (6.0 * DEG, 2.0 * DEG);
    let sch = Scheme::Steps(vec![Step {
        dwell_before_s: 5.0,
        dwell_after_s: 4.0,
        ..Step::at_rate(GimbalAxis::Inner, PI, w)
    }]);
    let [p, o] = sch.profiles([a, a], [0.0; 2]).unwrap();
    assert!((p.period_s() - 42.0).abs() < E * 42.0);
    assert_eq!(p.period_s().to_bits(), o.period_s().to_bits());
    assert!((p.angle(38.0) - PI).abs() < 1e-14 && o.angle(20.0) == 0.0);
    // θ and θ̇ continuous at every boundary: jumps over ±1e-9 s at most ω·1e-9 and A·1e-9.
    let mut bp = Vec::new();
    p.breakpoints(0.0, 42.0, &mut bp);
    assert_eq!(bp, vec![5.0, 8.0, 35.0, 38.0]);
    for &t in &bp {
        let h = 1e-9;
        assert!((p.angle(t + h) - p.angle(t - h)).abs() <= 2.0 * w * h + 1e-15);
        assert!((p.rate(t + h) - p.rate(t - h)).abs() <= 2.0 * a * h + 1e-15);
    }
    assert!((p.rate(20.0) - w).abs() < 1e-16 && p.accel(6.0) == a && p.accel(36.0) == -a);
    assert!(p.is_uniform_on(8.0, 35.0) && !p.is_uniform_on(7.0, 9.0));
    // Second period: angle adds π per period.
    assert!((p.angle(42.0 + 20.0) - (PI + p.angle(20.0))).abs() < 1e-14);

    // Triangle: 10° at 6 °/s with A = 2 °/s² (ω²/A = 18° > 10°): peak √(φA) = √20 °/s.
    let tri = Scheme::Steps(vec![Step::at_rate(GimbalAxis::Inner, -10.0 * DEG, w)]);
    let [p, _] = tri.profiles([a, a], [0.0; 2]).unwrap();
    let tp = 2.0 * (10.0_f64 / 2.0).sqrt();
    assert!((p.period_s() - tp).abs() < 1e-14);
    assert!((p.rate(0.5 * tp) + (20.0_f64).sqrt() * DEG).abs() < 1e-15);
    assert!((p.angle(tp * 0.999_999_999) + 10.0 * DEG).abs() < 1e-10);

    // Given by duration: the duration is kept and the angle reached; the cruise rate solves
    // φ = ω(T − ω/A).
    let d = Scheme::Steps(vec![Step {
        drive: Drive::Duration(40.0),
        ..Step::at_rate(GimbalAxis::Outer, PI, w)
    }]);
    let [_, o] = d.profiles([a, a], [0.0; 2]).unwrap();
    assert!((o.period_s() - 40.0).abs() < 1e-13);
    let wc = o.rate(20.0);
    assert!((wc * (40.0 - wc / a) - PI).abs() < 1e-14);
    assert!((o.angle(40.0 - 1e-12) - PI).abs() < 1e-12);
    // Too short: A·T² < 4φ.
    let short = Scheme::Steps(vec![Step {
        drive: Drive::Duration(10.0),
        ..Step::at_rate(GimbalAxis::Outer, PI, w)
    }]);
    assert!(matches!(
        short.profiles([a, a], [0.0; 2]),
        Err(SchemeError::DurationTooShort { step: 0, .. })
    ));
}

#[test]
fn rate_error_scales_a_ramped_turn_and_keeps_its_durations() {
    // With a ramped turn the error scales the whole rate profile by k = 1 + err/ω: the
    // durations stay commanded, the cruise rate is ω + err and the angle kφ.
    let (w, a, err) = (6.0 * DEG, 2.0 * DEG, 0.06 * DEG);
    let sch = Scheme::Steps(vec![Step::at_rate(GimbalAxis::Inner, PI, w)]);
    let [p0, _] = sch.profiles([a, a], [0.0; 2]).unwrap();
    let [p, _] = sch.profiles([a, a], [err, 0.0]).unwrap();
    assert_eq!(p.period_s().to_bits(), p0.period_s().to_bits());
    assert!((p.rate(10.0) - (w + err)).abs() < 1e-16);
    assert!((p.angle_per_period_rad() - PI * 1.01).abs() < 1e-14);
    // Unbounded: additive, sign of the rate, as TableMotion.
    let [u, _] = sch.profiles(unbounded(), [err, 0.0]).unwrap();
    assert_eq!(u.rate(1.0), w + err);
}

#[test]
fn continuous_ramps_up_from_rest() {
    let (w, a) = (6.0 * DEG, 1.5 * DEG);
    let s = preset(SchemePreset::DualContinuous, OuterAxis::Y);
    let [i, o] = s.profiles([a, a], [0.0; 2]).unwrap();
    assert!(i.period_s().is_infinite() && o.period_s().is_infinite());
    assert_eq!(i.rate(0.0), 0.0);
    assert!((i.rate(2.0) - 2.0 * a).abs() < 1e-16);
    assert!((i.rate(100.0) - w).abs() < 1e-16);
    // θ(t) = ω t − ω²/(2A) after the ramp.
    assert!((i.angle(100.0) - (w * 100.0 - w * w / (2.0 * a))).abs() < 1e-13);
    assert!((o.rate(100.0) - DUAL_CONTINUOUS_OUTER_RPS).abs() < 1e-16);
    assert!(s.is_dual() && !preset(SchemePreset::Continuous, OuterAxis::Y).is_dual());
}

/// The gimbal steps of each PSINS preset for a Y outer axis, derived by hand from the rows:
/// a body-z row is an inner step of the same angle; a body-y row at inner angle θ_i (a
/// multiple of 180°) is an outer step of cos θ_i times its angle.
#[test]
fn psins_presets_are_their_step_lists() {
    use GimbalAxis::{Inner as I, Outer as O};
    let first8 = [
        (I, 1.0),
        (O, 1.0),
        (I, 1.0),
        (O, -1.0),
        (O, -1.0),
        (I, 1.0),
        (O, 1.0),
        (I, 1.0),
    ];
    let orig = [
        (I, -1.0),
        (O, -1.0),
        (I, -1.0),
        (O, 1.0),
        (O, 1.0),
        (I, -1.0),
        (O, -1.0),
        (I, -1.0),
    ];
    let impr = [
        (O, 1.0),
        (I, -1.0),
        (O, -1.0),
        (I, -1.0),
        (I, -1.0),
        (O, -1.0),
        (I, -1.0),
        (O, 1.0),
    ];
    let dual = |l: &[(GimbalAxis, f64)]| -> Vec<Step> {
        l.iter()
            .map(|&(axis, s)| Step {
                axis,
                angle_rad: s * 180.0 * DEG,
                drive: Drive::Duration(315.5),
                dwell_before_s: 157.7,
                dwell_after_s: 157.7,
            })
            .collect()
    };
    let y = OuterAxis::Y;
    assert_eq!(
        preset(SchemePreset::EightPosition, y),
        Scheme::Steps(dual(&first8))
    );
    let mut l = first8.to_vec();
    l.extend(orig);
    assert_eq!(
        preset(SchemePreset::SixteenPosition, y),
        Scheme::Steps(dual(&l))
    );
    let mut l = first8.to_vec();
    l.extend(impr);
    assert_eq!(
        preset(SchemePreset::SixteenPositionImproved, y),
        Scheme::Steps(dual(&l))
    );
    let four: Vec<Step> = [1.0, -1.0, -1.0, 1.0]
        .iter()
        .map(|&s| Step {
            axis: I,
            angle_rad: s * PI,
            drive: Drive::Duration(30.0),
            dwell_before_s: 30.0,
            dwell_after_s: 30.0,
        })
        .collect();
    assert_eq!(preset(SchemePreset::FourStage, y), Scheme::Steps(four));
    // The native single-axis presets.
    let w = 6.0 * DEG;
    assert_eq!(
        preset(SchemePreset::Reciprocating, y),
        Scheme::Steps(vec![
            Step::at_rate(I, 2.0 * PI, w),
            Step::at_rate(I, -2.0 * PI, w)
        ])
    );
    assert_eq!(
        preset(SchemePreset::Indexed, y),
        Scheme::Steps(vec![Step::at_rate(I, PI, w)])
    );
    // An X outer axis maps PSINS's x-z table the same way.
    let x8 = preset(SchemePreset::EightPosition, OuterAxis::X);
    assert_eq!(x8, Scheme::Steps(dual(&first8)));
}

#[test]
fn a_body_row_off_the_gimbal_axes_is_refused() {
    let row = |axis, deg: f64| BodyRow {
        axis,
        angle_rad: deg * DEG,
        duration_s: 10.0,
        dwell_before_s: 0.0,
        dwell_after_s: 0.0,
    };
    // A body-y turn after a 90° inner turn lies along f's x, not the outer y axis.
    let r = body_rows_to_steps(
        &[row(BodyAxis::Z, 90.0), row(BodyAxis::Y, 180.0)],
        OuterAxis::Y,
    );
    assert!(matches!(
        r,
        Err(SchemeError::NotOnAGimbalAxis { row: 1, .. })
    ));
    // ... but a body-x turn there is along f's y (σ = sin 90° = 1).
    let r = body_rows_to_steps(
        &[row(BodyAxis::Z, 90.0), row(BodyAxis::X, 180.0)],
        OuterAxis::Y,
    )
    .unwrap();
    assert_eq!((r[1].axis, r[1].angle_rad), (GimbalAxis::Outer, PI));
    let r = body_rows_to_steps(
        &[row(BodyAxis::Z, 45.0), row(BodyAxis::X, 180.0)],
        OuterAxis::Y,
    );
    assert!(r.is_err());
}

/// The body attitude after each PSINS row, by the product of the rows: C = Π Rot(u_k, φ_k).
fn body_products(rows: &[BodyRow]) -> Vec<Matrix3<f64>> {
    let mut c = Matrix3::identity();
    let mut out = vec![c];
    for r in rows {
        c *= body_rot(r.axis, r.angle_rad);
        out.push(c);
    }
    out
}

#[test]
fn eight_position_dwells_are_psins_orientations() {
    // PSINS's 8-position demo: IMU axes (x, y, z) in (E, N, U) after each stage, from (E, N, U).
    let (e, n, u) = (Vector3::x(), Vector3::y(), Vector3::z());
    let list = [
        (-e, -n, u),
        (e, -n, -u),
        (-e, n, -u),
        (e, n, u),
        (-e, n, -u),
        (e, -n, -u),
        (-e, -n, u),
        (e, n, u),
    ];
    let y = OuterAxis::Y;
    let s = preset(SchemePreset::EightPosition, y);
    let [pi, po] = s.profiles(unbounded(), [0.0; 2]).unwrap();
    let prods = body_products(&psins_rows(SchemePreset::EightPosition, y).unwrap());
    for (k, (x, yy, z)) in list.iter().enumerate() {
        // Mid-way through the 315.4 s of dwell after turn k (and before turn k + 1).
        let t = 630.9 * k as f64 + 157.7 + 315.5 + 157.7;
        let c = c_g_f(y, pi.angle(t), po.angle(t));
        let want = Matrix3::from_columns(&[*x, *yy, *z]);
        // 8 turns of rounded angles: each entry within 16 ε of the exact ±1/0.
        assert!((c - want).abs().max() < 1e-14, "stage {}: {c}", k + 1);
        assert!((c - prods[k + 1]).abs().max() < 1e-14);
    }
}

#[test]
fn gimbal_paths_are_psins_paths_at_every_instant() {
    // Along every turn the gimbal chain is C₀·Rot(u, φ·τ/T) (PSINS's ramp, unbounded
    // acceleration), C₀ the product of the earlier rows: same orientation, same line, same
    // sense at every instant. Tolerance: rounding of ≤ 16 chained rotations, 1e-13.
    let y = OuterAxis::Y;
    for p in [
        SchemePreset::FourStage,
        SchemePreset::EightPosition,
        SchemePreset::SixteenPosition,
        SchemePreset::SixteenPositionImproved,
    ] {
        let rows = psins_rows(p, y).unwrap();
        let prods = body_products(&rows);
        let [pi, po] = preset(p, y).profiles(unbounded(), [0.0; 2]).unwrap();
        // With a bounded acceleration the path stays on the same line: C₀ᵀC(t)·u = u.
        let [qi, qo] = preset(p, y).profiles([0.05, 0.05], [0.0; 2]).unwrap();
        let mut t0 = 0.0;
        for (k, r) in rows.iter().enumerate() {
            let ts = t0 + r.dwell_before_s;
            for j in 0..=50 {
                let tau = r.duration_s * j as f64 / 50.0;
                let t = ts + tau;
                let want = prods[k] * body_rot(r.axis, r.angle_rad * tau / r.duration_s);
                let got = c_g_f(y, pi.angle(t), po.angle(t));
                assert!(
                    (got - want).abs().max() < 1e-13,
                    "{p} row {} τ {tau}",
                    k + 1
                );
                let rel = prods[k].transpose() * c_g_f(y, qi.angle(t), qo.angle(t));
                let u = body_unit(r.axis);
                assert!((rel * u - u).norm() < 1e-13, "{p} row {} τ {tau}", k + 1);
            }
            t0 = ts + r.duration_s + r.dwell_after_s;
        }
    }
}

#[test]
fn cycle_times_are_psins() {
    // 4 × (30 + 30 + 30) = 360 s; 8 × (157.7 + 315.5 + 157.7) = 5047.2 s; twice for 16.
    let y = OuterAxis::Y;
    let c = |p| cycle_s(&preset(p, y), unbounded()).unwrap();
    assert!((c(SchemePreset::FourStage) - 360.0).abs() < 1e-12);
    assert!((c(SchemePreset::EightPosition) - 5047.2).abs() < 1e-9);
    assert!((c(SchemePreset::SixteenPosition) - 10_094.4).abs() < 1e-9);
    assert!((c(SchemePreset::SixteenPositionImproved) - 10_094.4).abs() < 1e-9);
    // Duration-given steps keep their time with a bounded acceleration.
    let ramped = cycle_s(&preset(SchemePreset::EightPosition, y), [0.1 * DEG; 2]).unwrap();
    assert!((ramped - 5047.2).abs() < 1e-9);
    assert_eq!(
        cycle_s(&preset(SchemePreset::Continuous, y), unbounded()),
        Err(SchemeError::NotPeriodic)
    );
    // Two axes that do not repeat together have no common cycle; a still axis repeats with
    // any.
    let a = AxisProfile::new(vec![Segment::uniform(10.0, PI / 10.0)]);
    let b = AxisProfile::new(vec![Segment::uniform(7.0, PI / 7.0)]);
    assert_eq!(
        cycle_mean_c_g_f(&[a.clone(), b], y),
        Err(SchemeError::NotPeriodic)
    );
    let m = cycle_mean_c_g_f(&[a, AxisProfile::still()], y).unwrap();
    assert!((m - Matrix3::from_diagonal(&Vector3::z())).abs().max() < E);
}

#[test]
fn bias_cycle_integrals() {
    // Dual-axis presets leave nothing of a constant bias: every dwell orientation comes with
    // its opposite and every turn with its reverse image (sinc means exact; rounding of a
    // few dozen unit-size terms, 1e-12).
    for axis in [OuterAxis::X, OuterAxis::Y] {
        for p in [
            SchemePreset::EightPosition,
            SchemePreset::SixteenPosition,
            SchemePreset::SixteenPositionImproved,
        ] {
            let pr = preset(p, axis).profiles(unbounded(), [0.0; 2]).unwrap();
            let m = cycle_mean_c_g_f(&pr, axis).unwrap();
            assert!(m.abs().max() < E, "{p} {axis}: {m}");
        }
    }
    // Single-axis presets leave the vertical: diag(0, 0, 1) (times T, divided by T).
    let zz = Matrix3::from_diagonal(&Vector3::new(0.0, 0.0, 1.0));
    for p in [
        SchemePreset::Reciprocating,
        SchemePreset::Indexed,
        SchemePreset::FourStage,
    ] {
        let pr = preset(p, OuterAxis::Y)
            .profiles(unbounded(), [0.0; 2])
            .unwrap();
        let m = cycle_mean_c_g_f(&pr, OuterAxis::Y).unwrap();
        assert!((m - zz).abs().max() < E, "{p}: {m}");
    }
}

#[test]
fn gauss_legendre_path_agrees_with_a_fine_midpoint_rule() {
    // An indexed turn with slow ramps (A = 0.2 °/s², ramps of 30 s sweeping 90° each) goes
    // through the Gauss-Legendre branch. A midpoint rule of N points over the cycle has error
    // ≤ T·h²/24·max|f''|, |f''| ≤ ω² + A for the entries of R_z(θ(t)): with T = 60 s,
    // h = 1e-4 s this is 120·1e-8/24·(0.011 + 0.0035) < 1e-9, 1e-11 after dividing by T.
    let a = 0.2 * DEG;
    let s = Scheme::Steps(vec![Step {
        dwell_after_s: 7.0,
        ..Step::at_rate(GimbalAxis::Inner, PI, 6.0 * DEG)
    }]);
    let pr = s.profiles([a, a], [0.0; 2]).unwrap();
    // The orientation repeats after two steps.
    let t = 2.0 * pr[0].period_s();
    let n = 1_200_000;
    let mut acc = Matrix3::zeros();
    for k in 0..n {
        let tk = t * (k as f64 + 0.5) / n as f64;
        acc += c_g_f(OuterAxis::Y, pr[0].angle(tk), pr[1].angle(tk));
    }
    acc /= n as f64;
    let m = cycle_mean_c_g_f(&pr, OuterAxis::Y).unwrap();
    assert!((m - acc).abs().max() < 1e-11, "{}", (m - acc).abs().max());
}

/// Σ over the turns of C₀·(sπ·uuᵀ + 2[u×])·δK·u / T (the closed form of a ±180° turn about a
/// body axis u from attitude C₀: ∫R(u, θ)dθ over 0..sπ = sπ·uuᵀ + 2[u×]), from the body rows, independently of
/// the gimbal profiles.
fn body_row_scale_integral(rows: &[BodyRow], dk: &Matrix3<f64>) -> Vector3<f64> {
    let mut c = Matrix3::<f64>::identity();
    let mut acc = Vector3::<f64>::zeros();
    let mut t = 0.0_f64;
    for r in rows {
        let u = body_unit(r.axis);
        let s = r.angle_rad / PI;
        assert!((s.abs() - 1.0).abs() < 1e-15);
        let s = s.signum();
        acc += c * (u * u.transpose() * (s * PI) + u.cross_matrix() * 2.0) * dk * u;
        c *= body_rot(r.axis, r.angle_rad);
        t += r.dwell_before_s + r.duration_s + r.dwell_after_s;
    }
    acc / t
}

#[test]
fn half_turns_leave_the_closed_form_of_the_scale_factor_integral() {
    // Inner +180°, outer (x) +180°, inner +180°, outer +180°: back at the start. A ±180° turn
    // about a line u from orientation C₀ leaves C₀·(π·uuᵀ + 2[u×])·δK'·u, δK' the error seen
    // along the turning line (δK itself for the inner axis; R_z(θ_i)δK R_z(θ_i)ᵀ for the
    // outer one), whatever the acceleration (ω dt = dθ along one line).
    let dk = Matrix3::new(3.0, -1.0, 2.0, 0.5, -2.0, 1.5, -0.7, 0.9, 4.0) * 1e-4;
    let (x, z) = (Vector3::x(), Vector3::z());
    let half = |u: Vector3<f64>| u * u.transpose() * PI + u.cross_matrix() * 2.0;
    let rz = rot_z(PI);
    let rx = rot_x(PI);
    let want_sum = half(z) * dk * z
        + half(x) * rz * dk * rz.transpose() * x
        + rx * rz * half(z) * dk * z
        + rx * half(x) * dk * x;
    let step = |axis| Step {
        dwell_after_s: 10.0,
        ..Step::at_rate(axis, PI, 6.0 * DEG)
    };
    use GimbalAxis::{Inner, Outer};
    let s = Scheme::Steps(vec![step(Inner), step(Outer), step(Inner), step(Outer)]);
    for acc in [f64::INFINITY, 0.5 * DEG] {
        let pr = s.profiles([acc, acc], [0.0; 2]).unwrap();
        let t = pr[0].period_s();
        let got = cycle_mean_scale_misalignment(&pr, OuterAxis::X, dk).unwrap();
        // Rounding of unit-size sums times |δK| ~ 1e-4, over T ≈ 160 s: 1e-18.
        assert!(
            (got - want_sum / t).norm() < 1e-18,
            "{acc}: {got} vs {}",
            want_sum / t
        );
        assert!(want_sum.norm() > 1e-4);
    }
}

#[test]
fn which_presets_cancel_scale_factor_and_misalignment() {
    // (scheme, diagonal δK cancels, off-diagonal δK cancels). Single-axis: the integral
    // telescopes to G(θ_end) − G(0) with G(θ) = θ·zzᵀ + sin θ(I − zzᵀ) − cos θ[z×], zero iff
    // the cycle's net angle is zero (reciprocating, 4-stage); indexed keeps 2π·δK_zz per two
    // steps (only the diagonal z term survives). Dual-axis PSINS presets: the body rows'
    // closed form Σ C₀(sπ·uuᵀ + 2[u×])δK·u (body_row_scale_integral) vanishes for every
    // δK entry, and the gimbal integral must reproduce it row by row. The contrast: PSINS's
    // 8-position rows read naively as gimbal commands (z → inner, y → outer, the same signs)
    // turn some outer stages the other way round (σ = cos θ_i = −1 ignored) and leave the scale-factor
    // (diagonal) error, though not the misalignments.
    let y = OuterAxis::Y;
    let naive8 = {
        let Scheme::Steps(mut st) = preset(SchemePreset::EightPosition, y) else {
            unreachable!()
        };
        let rows = psins_rows(SchemePreset::EightPosition, y).unwrap();
        for (s, r) in st.iter_mut().zip(&rows) {
            s.angle_rad = r.angle_rad;
        }
        Scheme::Steps(st)
    };
    let mut table: Vec<(String, Scheme, bool, bool)> = [
        (SchemePreset::Reciprocating, true, true),
        (SchemePreset::Indexed, false, true),
        (SchemePreset::FourStage, true, true),
        (SchemePreset::EightPosition, true, true),
        (SchemePreset::SixteenPosition, true, true),
        (SchemePreset::SixteenPositionImproved, true, true),
    ]
    .iter()
    .map(|&(p, d, o)| (String::from(p.as_str()), preset(p, y), d, o))
    .collect();
    table.push(("8-position read as gimbal axes".into(), naive8, false, true));
    for (name, scheme, diag_cancels, off_cancels) in &table {
        let rows = SchemePreset::ALL
            .iter()
            .find(|p| p.as_str() == name)
            .and_then(|&p| psins_rows(p, y));
        let pr = scheme.profiles(unbounded(), [0.0; 2]).unwrap();
        let (mut diag, mut off) = (0.0_f64, 0.0_f64);
        for j in 0..3 {
            for k in 0..3 {
                let mut dk = Matrix3::<f64>::zeros();
                dk[(j, k)] = 1.0;
                let got = cycle_mean_scale_misalignment(&pr, y, dk).unwrap();
                if let Some(rows) = &rows {
                    let want = body_row_scale_integral(rows, &dk);
                    // Unit δK entries; sums of ≤ 16 unit-size terms over T ≥ 360 s: 1e-15.
                    assert!(
                        (got - want).norm() < 1e-15,
                        "{name} ({j},{k}): {got} vs {want}"
                    );
                }
                let n = got.norm() * pr[0].period_s();
                if j == k {
                    diag = diag.max(n);
                } else {
                    off = off.max(n);
                }
            }
        }
        // What a cycle leaves, times T: either below rounding (1e-12) or of order 1 (≥ 0.1).
        for (left, cancels, what) in [(diag, diag_cancels, "diagonal"), (off, off_cancels, "off")] {
            assert!(!(1e-12..=0.1).contains(&left), "{name} {what}: {left}");
            assert_eq!(left < 1e-12, *cancels, "{name} {what}: {left}");
        }
    }
}

/// The segment and period hints of `AxisProfile::locate` change no result: angle, rate and
/// acceleration of one profile asked in a run's order (forward by 0.02 s with repeats, the
/// middles and far jumps backward and forward across periods and segment boundaries, which
/// leave the hint stale) equal bit for bit the full search (floor of t/T, linear scan of
/// the segment starts) written out here. Exact equality is the claim: the hint only picks
/// which candidate to check first, and a wrong accept would give another segment's angle
/// (a jump of up to a turn), so any slip fails.
#[test]
fn the_locate_hint_gives_the_full_search_bit_for_bit() {
    let full = |p: &AxisProfile, t: f64| -> (f64, f64, f64) {
        let segs = p.segments();
        let mut starts = Vec::new();
        let (mut ts, mut a) = (0.0, 0.0);
        for s in segs {
            starts.push((ts, a));
            ts += s.duration_s;
            a += s.angle_at(s.duration_s);
        }
        let n = crate::model::math::floor(t / p.period_s());
        let (tp, base) = (t - n * p.period_s(), n * p.angle_per_period);
        let mut i = segs.len() - 1;
        for (k, s) in starts.iter().enumerate().skip(1) {
            if tp < s.0 {
                i = k - 1;
                break;
            }
        }
        let (s0, a0) = starts[i];
        let dt = tp - s0;
        (
            base + a0 + segs[i].angle_at(dt),
            segs[i].rate_at(dt),
            segs[i].accel_rps2,
        )
    };
    let sch = preset(SchemePreset::SixteenPositionImproved, OuterAxis::Y);
    let [inner, outer] = sch.profiles([2.0 * DEG; 2], [1e-5; 2]).unwrap();
    for p in [&inner, &outer] {
        assert!(p.segments().len() > 16 && p.period_s().is_finite());
        let period = p.period_s();
        let mut times = Vec::new();
        for k in 0..30_000 {
            let t = 0.02 * k as f64;
            times.extend([t, t, t + 0.01]);
        }
        // Stale hints: back to the start, into later periods, onto boundaries and back.
        let mut bp = Vec::new();
        p.breakpoints(0.0, period, &mut bp);
        for &b in &bp {
            times.extend([b, 3.0 * period + b, b - 1e-9, 0.0, 7.0 * period - b]);
        }
        // −0 after a hint of period 0 (its floor is −0, not the hinted +0).
        times.extend([0.0, 0.01, -0.0, 0.0]);
        for t in times {
            let want = full(p, t);
            let got = (p.angle(t), p.rate(t), p.accel(t));
            assert_eq!(got.0.to_bits(), want.0.to_bits(), "angle at {t}");
            assert_eq!(got.1.to_bits(), want.1.to_bits(), "rate at {t}");
            assert_eq!(got.2.to_bits(), want.2.to_bits(), "accel at {t}");
        }
    }
}
