//! The sensors on a dual-axis table, stepped interval by interval over a truth at rest: the
//! encoder angles telescope and a complete cycle cancels a constant error. (The whole chain
//! on the same tables is tested in the workspace's `tests/dual_axis.rs`.)

use super::imu::TurntableImu;
use super::sensor::ImuErrors;
use crate::model::attitude::Euler;
use crate::model::earth::Position;
use crate::model::math::DEG;
use crate::table::scheme::{preset, GimbalAxis, OuterAxis, Scheme, SchemePreset, Step};
use crate::table::turntable::{Schedule, Structure, TurntableConfig};
use crate::truth::trajectory::{StartState, Trajectory};
use crate::truth::TruthGenerator;
use alloc::vec::Vec;

/// At rest at the paper's start point (20°N, 110°E, 500 m), level, heading north.
fn at_rest() -> Trajectory {
    Trajectory {
        start: StartState {
            position: Position {
                lat: 20.0 * DEG,
                lon: 110.0 * DEG,
                height: 500.0,
            },
            attitude: Euler::new(0.0, 0.0, 0.0),
            speed_mps: 0.0,
        },
        segments: Vec::new(),
    }
}

/// A dual-axis table commanded by `scheme`: every sensor on the inner gimbal, the outer axis
/// along f's y.
fn dual(scheme: Scheme) -> TurntableConfig {
    TurntableConfig {
        schedule: Schedule::None,
        scheme: Some(scheme),
        structure: Structure::Traditional,
        outer_axis: OuterAxis::Y,
        ..TurntableConfig::default()
    }
}

/// The 8-position sequence of inner and outer half turns at `rate_dps`, `dwell_s` after each.
fn eight_position(rate_dps: f64, dwell_s: f64) -> Scheme {
    use GimbalAxis::{Inner, Outer};
    Scheme::Steps(
        [
            (Inner, 180.0),
            (Outer, 180.0),
            (Inner, 180.0),
            (Outer, -180.0),
            (Outer, -180.0),
            (Inner, 180.0),
            (Outer, 180.0),
            (Inner, 180.0),
        ]
        .map(|(axis, angle_deg)| Step {
            dwell_after_s: dwell_s,
            ..Step::at_rate(axis, angle_deg * DEG, rate_dps * DEG)
        })
        .to_vec(),
    )
}

/// Every interval's encoder readings start where the previous interval's ended, bit for bit,
/// on both axes: the table angles telescope, so that the turns the sensors measure add up to
/// the angles the encoders report however long the run. (Evaluated at (k+1)·T − T instead of
/// the previous end k·T, the start differs from it in the last bit for many k: a walk of
/// ulp(Ωt) per interval that became a 4e-5° heading error in a day; tests/physics.rs.)
/// `dual-continuous` at 10 Hz (T = 0.1 s is not a binary fraction) for 2·10⁵ intervals.
#[test]
fn the_table_angles_telescope_from_interval_to_interval() {
    let dt = 0.1;
    let table = dual(preset(SchemePreset::DualContinuous, OuterAxis::Y));
    let mut imu = TurntableImu::new(&table, &ImuErrors::default(), dt, 0);
    let mut truth = TruthGenerator::new(&at_rest(), dt);
    let mut prev = imu.sense(&truth.next_interval());
    for k in 1..200_000 {
        let raw = imu.sense(&truth.next_interval());
        assert!(
            raw.encoder[0] == prev.encoder[1] && raw.encoder_outer[0] == prev.encoder_outer[1],
            "interval {k}: inner {:?} after {:?}, outer {:?} after {:?}",
            raw.encoder,
            prev.encoder,
            raw.encoder_outer,
            prev.encoder_outer
        );
        prev = raw;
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
    let table = dual(eight_position(6.0, 10.0));
    let dt = 0.02;
    let cycle_s = 8.0 * (30.0 + 10.0);
    let mut imu = TurntableImu::new(&table, &ImuErrors::default(), dt, 0);
    let mut truth = TruthGenerator::new(&at_rest(), dt);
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
        &TurntableConfig {
            scheme: Some(inner_only),
            ..table.clone()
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
