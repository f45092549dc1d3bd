//! The dual-axis table: the gimbal chain in the whole chain (truth → sensors on the inner
//! gimbal → computer → mechanization). Every tolerance is derived from the theory beside it.

use sins_core::imu::TurntableImu;
use sins_core::lockstep::run;
use sins_core::math::DEG;
use sins_core::nav::FidelityMode;
use sins_core::scheme::{GimbalAxis, Scheme, Step};
use sins_core::sensor::ImuErrors;
use sins_core::sim::NullSink;
use sins_core::truth::TruthGenerator;
use sins_core::turntable::AssumedGeometry;
use sinsrot_workspace::{base_config, dual, eight_position, tilt_everything};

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
            let s = run(&cfg, 10.0, &mut NullSink);
            let h = s.quantity("horiz").unwrap().max.abs();
            let a = ["roll", "pitch", "heading"]
                .iter()
                .map(|q| s.quantity(q).unwrap().max.abs())
                .fold(0.0, f64::max);
            assert!(
                h < 0.01 && a < 1e-6,
                "{speed} m/s, {name}: max horiz {h} m, attitude {a}°"
            );
        }
    }
}

/// Over one complete 8-position cycle the IMU's interval means of C_g^b add up to zero:
/// what a constant sensor error leaves per cycle. Nominal chain (the sequence's dwell
/// orientations and turns cancel exactly; a tilted chain cancels only to first order).
/// Bound: N = 16 000 intervals, each mean exact to a few ε (the chord form, ε/Δ relative
/// with Δ = 2.1e-3 rad: 1e-13) and its sum rounded by ε per addition: N·(1e-13 + ε)·T
/// = 1.6e-9·T per unit entry; the cycle's sum is T_cycle = 320 s, so 1e-11 of it.
#[test]
fn a_dual_axis_cycle_cancels_a_constant_error() {
    let cfg = dual(base_config(0.0), eight_position(6.0, 10.0));
    let dt = cfg.dt_s();
    let cycle_s = 8.0 * (30.0 + 10.0);
    let mut imu = TurntableImu::new(&cfg.turntable, &ImuErrors::default(), dt, 0);
    let mut truth = TruthGenerator::new(&cfg.trajectory, dt);
    let n = (cycle_s / dt).round() as usize;
    let mut sum = nalgebra::Matrix3::zeros();
    let mut single = nalgebra::Matrix3::zeros();
    // The same inner motion with the outer turns (30 s + 10 s dwell each) as dwells.
    let inner_only = Scheme::Steps(
        [50.0, 90.0, 50.0, 10.0]
            .map(|dwell| Step {
                dwell_after_s: dwell,
                ..Step::at_rate(GimbalAxis::Inner, 180.0 * DEG, 6.0 * DEG)
            })
            .to_vec(),
    );
    let mut one_axis = TurntableImu::new(
        &sins_core::turntable::TurntableConfig {
            scheme: Some(inner_only),
            ..cfg.turntable.clone()
        },
        &ImuErrors::default(),
        dt,
        0,
    );
    for _ in 0..n {
        let iv = truth.next_interval();
        sum += imu.equivalent_errors(&iv).c_mean_g_b.matrix() * dt;
        single += one_axis.equivalent_errors(&iv).c_mean_g_b.matrix() * dt;
    }
    assert!(sum.norm() < 1e-11 * cycle_s, "{sum}");
    // The inner axis alone (same inner motion, outer still) leaves its spin axis: the z
    // column's z entry is the whole cycle, the rest cancels over the inner turns of 720°.
    let spin = nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(0.0, 0.0, cycle_s));
    assert!((single - spin).norm() < 1e-11 * cycle_s, "{single}");
}
