//! What one cycle of a rotation scheme leaves of the sensor errors, on a static base.
//!
//! Modulation works by averaging: over a cycle of the table the error of a sensor, carried into
//! the body through the turning C_g^b, sums to what the scheme cannot cancel. For a constant
//! bias b of g that is the cycle mean of C_g^b times b; for scale-factor and axis errors δK it
//! is the cycle mean of C_g^b δK ω_ig^g, ω_ig^g being mostly the table's own rate. This module
//! computes both with the engine's own IMU (the exact interval means of the equivalent mode,
//! [`TurntableImu::equivalent_errors`]) over one period, for the configuration's true geometry,
//! structure and schedule: whatever the chain's tilts, which the nominal closed forms leave out.

use crate::model::frames::Vec3;
use crate::sensors::imu::TurntableImu;
use crate::sim::SimConfig;
use crate::truth::trajectory::Trajectory;
use crate::truth::TruthGenerator;
use nalgebra::{Matrix3, Vector3};

/// The cycle means of one configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleResidue {
    /// The averaging window, s (one period of the table's motion).
    pub period_s: f64,
    /// (1/T)∫ C_g^b dt over the cycle: what a constant bias of g leaves (times the bias). For
    /// the modified structure's fixed-layer z sensors the z column is C_f^b's.
    pub c_g_b_mean: Matrix3<f64>,
    /// The cycle mean of the gyros' deterministic errors as the equivalent mode carries them
    /// into b (biases, scale factors, axis errors, the table-rate error), rad/s.
    pub gyro_b_rps: Vector3<f64>,
    /// The same for the accelerometers, m/s².
    pub accel_b_mps2: Vector3<f64>,
}

/// The cycle means of `cfg` over `period_s` on a static base at `cfg`'s start position and
/// attitude (its trajectory's segments are ignored), with the deterministic part of its
/// sensor errors. The window is rounded to whole IMU intervals; a period that is not a whole
/// number of them leaves up to half an interval of the cycle out (the caller chooses the
/// period, e.g. a scheme's cycle).
pub fn cycle_residue(cfg: &SimConfig, period_s: f64) -> CycleResidue {
    let dt = cfg.dt_s();
    let still = Trajectory {
        start: cfg.trajectory.start,
        segments: alloc::vec::Vec::new(),
    };
    let mut truth = TruthGenerator::new(&still, dt);
    let mut imu = TurntableImu::new(
        &cfg.turntable,
        &cfg.imu.errors.deterministic(),
        dt,
        cfg.seed,
    );
    let n = crate::model::math::floor(period_s / dt + 0.5).max(1.0) as u64;
    let mut c = Matrix3::zeros();
    let mut gyro = Vec3::zeros();
    let mut accel = Vec3::zeros();
    for _ in 0..n {
        let iv = truth.next_interval();
        let d = imu.equivalent_errors(&iv);
        c += d.sensor_to_b;
        gyro += d.dtheta_b;
        accel += d.dv_b;
    }
    let t = n as f64 * dt;
    CycleResidue {
        period_s: t,
        c_g_b_mean: c / n as f64,
        gyro_b_rps: gyro.raw() / t,
        accel_b_mps2: accel.raw() / t,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::math::{DEG, DPH};
    use crate::table::turntable::Schedule;

    /// A single axis turning continuously at Ω leaves, of a constant bias b of g on the
    /// traditional structure, C_r^b diag(0, 0, 1) C_g^s b over a whole turn (nominal frames:
    /// the z bias alone), and of the same bias on a still table all of it. The interval means
    /// are exact; the sum over N = 3000 intervals rounds by N·ε relative: 1e-12.
    #[test]
    fn a_turn_leaves_the_spin_axis_component() {
        let mut cfg = SimConfig {
            name: "cycle".into(),
            duration_s: 60.0,
            seed: 0,
            trajectory: Trajectory {
                start: crate::truth::trajectory::StartState {
                    position: crate::model::earth::Position {
                        lat: 0.5,
                        lon: 0.0,
                        height: 0.0,
                    },
                    attitude: crate::model::attitude::Euler::new(0.0, 0.0, 0.0),
                    speed_mps: 0.0,
                },
                segments: alloc::vec::Vec::new(),
            },
            imu: crate::sim::ImuConfig {
                rate_hz: 50.0,
                errors: Default::default(),
            },
            turntable: Default::default(),
            nav: Default::default(),
        };
        cfg.turntable.structure = crate::table::turntable::Structure::Traditional;
        for (k, b) in [0.3, -0.2, 0.1].into_iter().enumerate() {
            cfg.imu.errors.gyro[k].bias = b * DPH;
        }
        let still = cycle_residue(&cfg, 60.0);
        let want = Vector3::new(0.3, -0.2, 0.1) * DPH;
        assert!((still.gyro_b_rps - want).norm() < 1e-12 * want.norm());
        cfg.turntable.schedule = Schedule::Continuous {
            rate_rps: 6.0 * DEG,
        };
        let turn = cycle_residue(&cfg, 60.0);
        let z = Vector3::new(0.0, 0.0, 0.1) * DPH;
        assert!(
            (turn.gyro_b_rps - z).norm() < 1e-12 * want.norm(),
            "{:?}",
            turn.gyro_b_rps
        );
        let spin = Matrix3::from_diagonal(&Vector3::new(0.0, 0.0, 1.0));
        assert!((turn.c_g_b_mean - spin).norm() < 1e-12);
    }
}
