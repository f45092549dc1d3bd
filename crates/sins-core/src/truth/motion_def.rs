//! How gnss-ins-sim executes the commands of a motion definition: an emulation of the
//! controller of its path generator, for importing its motion files.
//!
//! gnss-ins-sim (Aceinna) describes a trajectory as a list of commands. A type-1 command holds
//! Euler-angle rates and a body acceleration for its duration; types 2-5 give a target
//! attitude and body velocity (absolute or relative) and a *maximum* time, and the path
//! generator steers towards the target until it is reached or the time is up. How long that
//! takes, and where the vehicle is when the time is up, is what [`Controller`] reproduces, so
//! that an imported scenario spends the same time on each command.
//!
//! Sources (repository Aceinna/gnss-ins-sim): `gnss_ins_sim/pathgen/pathgen.py`, `path_gen`
//! (the loop, its low-pass, PD gains and convergence thresholds) and `gnss_ins_sim/sim/ins_sim.py`
//! (`high_mobility = [1.0, 0.5, 2.0]`, the limits used when no mode is given, as in every
//! demo). The demos simulate at 100 Hz (`demo_no_algo.py`, `fs = 100.0`).
//!
//! What pathgen does, each step dt = 1/fs, for a target row:
//! - velocity: a 0.9 low-pass of the target, `vel_dot = (filtered target − vel)/dt` clipped to
//!   ±[`MAX_ACCEL_MPS2`] per axis — in effect 1 m/s² until the target is reached;
//! - attitude: a PD loop per Euler angle, `att_ddot = kp·(target − att) − kd·att_dot` clipped
//!   to ±[`MAX_ANGULAR_ACCEL_RPS2`], `att_dot` clipped to ±[`MAX_ANGULAR_RATE_RPS`] — all
//!   angles at once;
//! - the command is complete when |att − target| < [`ATT_TOL_RAD`] and |vel − target| <
//!   [`VEL_TOL_MPS`] (Euclidean norms); then the rates are zeroed and the next row starts. An
//!   incomplete command leaves its rates to the next row.
//!
//! Only the body x velocity is modelled: sinsrot's velocity follows the body forward axis, so
//! a motion file with lateral or vertical body velocity is refused before this runs.

/// gnss-ins-sim's simulation rate for the emulation: the IMU rate of its demos, Hz.
pub const SIM_RATE_HZ: f64 = 100.0;
/// pathgen's step `dt = 1.0 / sim_freq`, s.
pub const DT_S: f64 = 1.0 / SIM_RATE_HZ;
/// pathgen's `alpha`: the first-order low-pass of the commands, `x ← α·x + (1 − α)·command`.
pub const ALPHA: f64 = 0.9;
/// `high_mobility[0]`: maximum acceleration, m/s².
pub const MAX_ACCEL_MPS2: f64 = 1.0;
/// `high_mobility[1]`: maximum angular acceleration, rad/s².
pub const MAX_ANGULAR_ACCEL_RPS2: f64 = 0.5;
/// `high_mobility[2]`: maximum angular rate, rad/s.
pub const MAX_ANGULAR_RATE_RPS: f64 = 2.0;
/// pathgen's proportional gain of the attitude loop, 1/s².
pub const KP: f64 = 5.0;
/// pathgen's derivative gain of the attitude loop, 1/s.
pub const KD: f64 = 10.0;
/// pathgen's `att_converge_threshold`, rad.
pub const ATT_TOL_RAD: f64 = 1e-4;
/// pathgen's `vel_converge_threshold`, m/s.
pub const VEL_TOL_MPS: f64 = 1e-4;

/// Number of simulation steps of a row of `duration_s` seconds: pathgen's
/// `round(duration · fs · osr)` (numpy rounds halves to even). Negative and NaN durations
/// give 0 steps; durations beyond u64 steps saturate.
pub fn steps(duration_s: f64) -> u64 {
    // IEEE roundToIntegralTiesToEven is exact, so libm's is std's `round_ties_even`; `as`
    // saturates.
    libm::roundeven(duration_s * SIM_RATE_HZ) as u64
}

/// The part of pathgen's state that decides how commands execute: the Euler angles
/// [yaw, pitch, roll] of gnss-ins-sim's ZYX sequence and their rates, and the body forward
/// velocity and its rate. Lateral and vertical body velocity are 0 throughout.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Controller {
    /// Euler angles [yaw, pitch, roll], rad, unwrapped (pathgen does not wrap them).
    pub att: [f64; 3],
    /// Their rates, rad/s.
    pub att_dot: [f64; 3],
    /// Body forward velocity vx, m/s.
    pub vel: f64,
    /// Its rate, m/s².
    pub vel_dot: f64,
}

impl Controller {
    /// At rest in attitude `att` ([yaw, pitch, roll], rad) with body forward velocity `vel`
    /// (m/s): no rates, as at the start of a motion definition.
    pub fn new(att: [f64; 3], vel: f64) -> Self {
        Self {
            att,
            vel,
            ..Self::default()
        }
    }

    /// A type-1 row: the Euler-angle rates `rate` (rad/s) and body acceleration `acc`
    /// (m/s²) through pathgen's low-pass, for `n` steps.
    pub fn run_rates(&mut self, rate: [f64; 3], acc: f64, n: u64) {
        let b = 1.0 - ALPHA;
        let mut k = 0;
        while k < n {
            let mut att_dot = self.att_dot;
            for (r, c) in att_dot.iter_mut().zip(rate) {
                *r = ALPHA * *r + b * c;
            }
            let vel_dot = ALPHA * self.vel_dot + b * acc;
            let settled = att_dot == self.att_dot && vel_dot == self.vel_dot;
            self.att_dot = att_dot;
            self.vel_dot = vel_dot;
            self.integrate(1.0);
            k += 1;
            if settled {
                // The filter has reached its fixed point: the remaining steps only integrate.
                self.integrate((n - k) as f64);
                break;
            }
        }
    }

    /// A type 2-5 row: steer to the attitude `att_com` ([yaw, pitch, roll], rad) and body
    /// forward velocity `vel_com` (m/s) for at most `n` steps. Returns the steps taken and
    /// whether the command completed.
    pub fn run_target(&mut self, att_com: [f64; 3], vel_com: f64, n: u64) -> (u64, bool) {
        let b = 1.0 - ALPHA;
        let mut vel_com_filt = self.vel;
        let mut k = 0;
        let mut complete = false;
        while k < n && !complete {
            vel_com_filt = ALPHA * vel_com_filt + b * vel_com;
            self.vel_dot =
                ((vel_com_filt - self.vel) / DT_S).clamp(-MAX_ACCEL_MPS2, MAX_ACCEL_MPS2);
            for ((w, a), com) in self.att_dot.iter_mut().zip(&self.att).zip(att_com) {
                let att_ddot = (KP * (com - a) + KD * (0.0 - *w))
                    .clamp(-MAX_ANGULAR_ACCEL_RPS2, MAX_ANGULAR_ACCEL_RPS2);
                *w = (*w + att_ddot * DT_S).clamp(-MAX_ANGULAR_RATE_RPS, MAX_ANGULAR_RATE_RPS);
            }
            complete = self.within(att_com, vel_com);
            self.integrate(1.0);
            k += 1;
        }
        if complete {
            self.att_dot = [0.0; 3];
            self.vel_dot = 0.0;
        }
        (k, complete)
    }

    /// pathgen's completion test: attitude within `ATT_TOL_RAD` (Euclidean norm of the
    /// Euler-angle differences) and velocity within `VEL_TOL_MPS` of the target.
    pub fn within(&self, att_com: [f64; 3], vel_com: f64) -> bool {
        let e2: f64 = (0..3)
            .map(|i| {
                let d = self.att[i] - att_com[i];
                d * d
            })
            .sum();
        crate::model::math::sqrt(e2) < ATT_TOL_RAD && (self.vel - vel_com).abs() < VEL_TOL_MPS
    }

    /// `steps` steps of pathgen's `vel_b += vel_dot_b·dt`, `att += att_dot·dt`.
    fn integrate(&mut self, steps: f64) {
        self.vel += self.vel_dot * DT_S * steps;
        for i in 0..3 {
            self.att[i] += self.att_dot[i] * DT_S * steps;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn emulation_matches_pathgen_transcription_for_a_type1_lag() {
        // After a type-1 acceleration, pathgen's low-pass leaves vx 0.045 m/s short
        // (0.5 m/s² · 9 steps · 10 ms; the transcription gives the same 5 → 9.955 m/s in
        // motion_def-types2to4.csv's row 6).
        let mut g = Controller::default();
        g.run_rates([0.0; 3], 0.5, 1000);
        assert!((g.vel - 4.955).abs() < 1e-9, "{}", g.vel);
        // A long type-1 row is fast-forwarded once the filter settles.
        let mut g = Controller::default();
        g.run_rates([0.01, 0.0, 0.0], 0.0, steps(2_592_000.0));
        assert!((g.att[0] - 0.01 * 2_592_000.0).abs() < 1e-3, "{}", g.att[0]);
    }
}
