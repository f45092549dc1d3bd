//! One run, streaming: its configuration, its chain downstream of the truth, its samples and
//! the clock that drives it.
//!
//! truth interval → each sensor's measurement → navigation computer → mechanization → error
//! against truth → statistics and (decimated) sinks. Memory does not grow with the duration.
//!
//! A [`RunChain`] is everything of one run downstream of the truth, so several runs that share
//! a trajectory and IMU rate can be driven in lockstep by one [`TruthGenerator`]: the drivers
//! of [`crate::lockstep`] do that, with the analytic predictions beside the runs, on the one
//! clock of this module.

pub mod align;
pub mod cycle;

use crate::model::attitude::{Euler, EulerNear};
use crate::model::earth::{EarthState, Position};
use crate::model::frames::{Vec3, B, G, N};
use crate::nav::align::AlignError;
use crate::nav::errors::{ErrorSample, Summary, TrueRadii};
use crate::nav::mechanization::{HeightReference, Mechanization, NavState};
use crate::nav::navcomputer::NavComputer;
use crate::nav::{FidelityMode, Initialisation, NavConfig, VerticalChannel};
use crate::sensors::imu::{TableReading, TurntableImu};
use crate::sensors::sensor::ImuErrors;
use crate::table::turntable::TurntableConfig;
use crate::truth::trajectory::Trajectory;
use crate::truth::{TruthGenerator, TruthInterval, TruthState};
use alloc::string::String;
use nalgebra::Vector3;

/// IMU settings.
#[derive(Clone, Debug, PartialEq)]
pub struct ImuConfig {
    /// Sample rate, Hz (one Δθ, Δv pair per 1/rate_hz seconds).
    pub rate_hz: f64,
    /// Sensor errors.
    pub errors: ImuErrors,
}

/// A complete, validated run configuration in SI units: what the engine runs.
#[derive(Clone, Debug, PartialEq)]
pub struct SimConfig {
    /// Run name (used for output file names).
    pub name: String,
    /// Duration of the run, s.
    pub duration_s: f64,
    /// Random seed of the run.
    pub seed: u64,
    /// Trajectory.
    pub trajectory: Trajectory,
    /// IMU.
    pub imu: ImuConfig,
    /// Turntable.
    pub turntable: TurntableConfig,
    /// Navigation computer.
    pub nav: NavConfig,
}

impl SimConfig {
    /// IMU interval, s.
    pub fn dt_s(&self) -> f64 {
        1.0 / self.imu.rate_hz
    }
    /// Number of IMU intervals: the duration rounded to whole intervals.
    pub fn steps(&self) -> u64 {
        let n = crate::model::math::floor(self.duration_s * self.imu.rate_hz + 0.5);
        if n < 1.0 {
            1
        } else {
            n as u64
        }
    }
}

/// One logged instant of a run (SI units).
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// Errors (reporting units, see [`crate::nav::errors::QUANTITIES`]).
    pub errors: ErrorSample,
    /// The truth.
    pub truth: TruthState,
    /// Navigated attitude of the body.
    pub nav_euler: Euler,
    /// Navigated velocity, m/s (ENU).
    pub nav_v_n: Vec3<N>,
    /// Navigated position.
    pub nav_pos: Position,
    /// True table angle, rad.
    pub table_angle_rad: f64,
    /// True table rate, rad/s.
    pub table_rate_rps: f64,
    /// Encoder reading, rad.
    pub encoder_rad: f64,
    /// True outer-axis angle of a dual-axis table, rad (zero on a single-axis table).
    pub outer_angle_rad: f64,
    /// True outer-axis rate, rad/s (zero on a single-axis table).
    pub outer_rate_rps: f64,
    /// Outer-axis encoder reading, rad (zero on a single-axis table).
    pub outer_encoder_rad: f64,
    /// Angle increment the mechanization used in the last interval (navigated frame), rad.
    pub delta_theta: [f64; 3],
    /// Velocity increment the mechanization used in the last interval, m/s.
    pub delta_v: [f64; 3],
}

/// Receives the decimated samples of a run.
pub trait SampleSink {
    /// Called at t = 0, every log interval and at the end.
    fn sample(&mut self, s: &Sample);
}

/// A sink that drops every sample.
#[derive(Clone, Copy, Debug, Default)]
pub struct NullSink;

impl SampleSink for NullSink {
    fn sample(&mut self, _: &Sample) {}
}

impl<F: FnMut(&Sample)> SampleSink for F {
    fn sample(&mut self, s: &Sample) {
        self(s)
    }
}

/// The navigator of one fidelity mode.
// One per run, stepped in the hot loop: keeping it inline beats boxing the larger variant.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
enum Navigator {
    /// Navigates the body frame with the equivalent body increments.
    Equivalent(Mechanization<B>),
    /// Navigates the sensor frame with rebuilt increments.
    Physical(Mechanization<G>, NavComputer),
}

/// Everything of one run downstream of the truth.
#[derive(Clone, Debug)]
pub struct RunChain {
    imu: TurntableImu,
    nav: Navigator,
    vertical: VerticalChannel,
    summary: Summary,
    /// The latest instant: truth, navigated attitude, errors and the increments that led to it.
    truth: TruthState,
    nav_euler: Euler,
    /// Follows the navigated roll and heading from sample to sample, for `nav_euler`.
    nav_angles: EulerNear,
    errors: ErrorSample,
    delta_theta: [f64; 3],
    delta_v: [f64; 3],
    /// The encoder readings at the latest instant (physical mode: the closing readings of
    /// the last interval's `sense`, which are `imu.readings` at its end, so they need not be
    /// read again for the attitude).
    reading: TableReading,
    /// The radii and cos L at the truth's latest latitude and height, with that latitude and
    /// height: a vehicle at rest keeps them for the whole run, and the same inputs give the
    /// same values. A NaN key (at the start) matches nothing.
    truth_radii: ([f64; 2], TrueRadii),
    /// After a self-alignment with `feedback = "attitude-and-biases"`: the estimated bias
    /// increments (ε̂·dt, ∇̂·dt) subtracted from every increment of the navigated frame, along
    /// the sensors' axes (those of g in the physical mode; in the equivalent mode mapped into
    /// b by where each sensor points over the interval).
    compensation: Option<(Vector3<f64>, Vector3<f64>)>,
}

/// The inputs of the radii the errors read at a truth state: latitude and height (velocity
/// and longitude do not enter).
#[inline]
fn radii_key(truth: &TruthState) -> [f64; 2] {
    [truth.pos.lat, truth.pos.height]
}

/// Whether two keys are equal as numbers. Compared as f64 (not as bits, which LLVM turns
/// into a `memcmp` call): NaN then never matches, and ±0 do, which give the same radii.
#[inline]
fn same_key(a: &[f64; 2], b: &[f64; 2]) -> bool {
    a[0] == b[0] && a[1] == b[1]
}

/// Applies the initial errors of `nav` to the true start state.
fn initial_nav_state(truth: &TruthState, nav: &NavConfig) -> (Euler, Vec3<N>, Position) {
    let ie = &nav.initial_errors;
    let e = truth.euler;
    let euler = Euler::new(
        e.roll + ie.attitude_rad[0],
        e.pitch + ie.attitude_rad[1],
        e.heading + ie.attitude_rad[2],
    );
    let v = truth.v_n + Vec3::new(ie.velocity_mps[0], ie.velocity_mps[1], ie.velocity_mps[2]);
    let earth = EarthState::new(&truth.pos, &truth.v_n);
    let p = truth.pos;
    let pos = Position {
        lat: p.lat + ie.position_m[0] / earth.r_mh,
        lon: p.lon + ie.position_m[1] / (earth.r_nh * earth.cos_lat),
        height: p.height + ie.position_m[2],
    };
    (euler, v, pos)
}

impl RunChain {
    /// A chain for `cfg`, starting from the true state `start` (t = 0). With
    /// `nav.init = "self-align"` the alignment runs first, on the run's own IMU, and the
    /// chain starts from what it found; its outcome is in the chain's [`Summary`]
    /// (`alignment`). A filter that fails is the error, never a start from truth.
    pub fn new(cfg: &SimConfig, start: &TruthState) -> Result<Self, AlignError> {
        let dt = cfg.dt_s();
        let (euler, v_n, pos) = initial_nav_state(start, &cfg.nav);
        let (imu, aligned, compensation, outcome) = match cfg.nav.init {
            Initialisation::SelfAlign => {
                let h = align::self_align(cfg, &mut |_| {})?;
                (
                    h.imu,
                    Some(h.c_b_n),
                    h.compensation.map(|(e, d)| (e * dt, d * dt)),
                    Some(h.outcome),
                )
            }
            _ => (
                TurntableImu::new(&cfg.turntable, &cfg.imu.errors, dt, cfg.seed),
                None,
                None,
                None,
            ),
        };
        let (c_b_n, euler) = match aligned {
            // The initial attitude error applies on top of the aligned attitude too.
            Some(c) => {
                let e = Euler::from_c_b_n(&c);
                let ie = &cfg.nav.initial_errors.attitude_rad;
                let e = Euler::new(e.roll + ie[0], e.pitch + ie[1], e.heading + ie[2]);
                (e.to_c_b_n(), e)
            }
            None => (euler.to_c_b_n(), euler),
        };
        let vertical = cfg.nav.vertical;
        let reading = imu.readings(start.t);
        let nav = match cfg.nav.mode {
            FidelityMode::Equivalent => Navigator::Equivalent(Mechanization::new(
                NavState {
                    q_x_n: c_b_n.to_quat(),
                    v_n,
                    pos,
                },
                dt,
                vertical,
            )),
            FidelityMode::Physical => {
                let mut comp = NavComputer::for_table(&cfg.turntable);
                comp.track_outer(reading.outer_rad);
                let q = match cfg.nav.init {
                    // An alignment finds the attitude of the frame it navigates: the true g
                    // (turned as the body by any initial attitude error).
                    Initialisation::Aligned => (c_b_n * imu.true_c_g_b(0.0)).to_quat(),
                    // The body attitude through the encoders and the geometry the computer
                    // assumes: the true one, or the aligned one as the alignment handed it
                    // over.
                    Initialisation::Body | Initialisation::SelfAlign => {
                        comp.sensor_attitude(&c_b_n, imu.readings(0.0))
                    }
                };
                Navigator::Physical(
                    Mechanization::new(NavState { q_x_n: q, v_n, pos }, dt, vertical),
                    comp,
                )
            }
        };
        let mut chain = Self {
            imu,
            nav,
            vertical,
            summary: Summary {
                alignment: outcome,
                ..Summary::default()
            },
            truth: *start,
            nav_euler: euler,
            nav_angles: EulerNear::new(),
            errors: ErrorSample {
                t: 0.0,
                values: [0.0; crate::nav::errors::N_QUANTITIES],
            },
            delta_theta: [0.0; 3],
            delta_v: [0.0; 3],
            reading,
            truth_radii: (
                [f64::NAN; 2],
                TrueRadii::of(&EarthState::new(&start.pos, &start.v_n)),
            ),
            compensation,
        };
        chain.evaluate(start);
        Ok(chain)
    }

    /// The navigated body attitude (as angles), velocity and position now. The angles come
    /// from just the entries of C_b^n they read: this runs at every IMU sample (and one
    /// match over the navigator for all three keeps the variant test to one).
    #[inline]
    fn nav_solution(&mut self) -> (Euler, Vec3<N>, Position) {
        let angles = &mut self.nav_angles;
        match &self.nav {
            Navigator::Equivalent(m) => {
                let s = m.state();
                let c = s.q_x_n.to_rot().matrix();
                (
                    angles.euler_from_c_b_n_entries(|i, j| c[(i, j)]),
                    s.v_n,
                    s.pos,
                )
            }
            Navigator::Physical(m, comp) => {
                let s = m.state();
                (
                    comp.body_euler(&s.q_x_n, self.reading, angles),
                    s.v_n,
                    s.pos,
                )
            }
        }
    }

    /// The navigated velocity and position now.
    #[inline]
    fn nav_velocity_position(&self) -> (Vec3<N>, Position) {
        match &self.nav {
            Navigator::Equivalent(m) => (m.state().v_n, m.state().pos),
            Navigator::Physical(m, _) => (m.state().v_n, m.state().pos),
        }
    }

    /// Errors against `truth` (the state at the end of the last update) into the statistics.
    fn evaluate(&mut self, truth: &TruthState) {
        self.truth = *truth;
        let (nav_euler, v_n, pos) = self.nav_solution();
        self.nav_euler = nav_euler;
        let key = radii_key(truth);
        // `reference-math`: the plain formula at every sample (the memo saves 5% of a run at
        // rest).
        if cfg!(feature = "reference-math") || !same_key(&self.truth_radii.0, &key) {
            // Only the radii are kept: the rest of the Earth state is not computed.
            let earth = EarthState::new(&truth.pos, &truth.v_n);
            self.truth_radii = (key, TrueRadii::of(&earth));
        }
        self.errors = ErrorSample::with_radii(
            truth.t,
            &self.nav_euler,
            &v_n,
            &pos,
            &truth.euler,
            &truth.v_n,
            &truth.pos,
            &self.truth_radii.1,
        );
        self.summary.push(&self.errors);
    }

    /// Advances by one truth interval; returns the errors at its end.
    #[inline]
    pub fn step(&mut self, iv: &TruthInterval) -> &ErrorSample {
        let reference = match self.vertical {
            VerticalChannel::Free => None,
            _ => Some(HeightReference {
                height_m: iv.end.pos.height,
                v_up_mps: iv.end.v_n.z(),
            }),
        };
        let (dth, dv) = match &mut self.nav {
            Navigator::Equivalent(m) => {
                let (dth, dv) = match &self.compensation {
                    None => self.imu.equivalent_body_increments(iv),
                    // The estimates are along the sensors' axes, which the table turns in b.
                    Some((e, d)) => {
                        let inc = self.imu.equivalent_body_increments_on_axes(iv);
                        (
                            inc.dtheta_b - Vec3::from_raw(inc.gyro_axes_b * e),
                            inc.dv_b - Vec3::from_raw(inc.accel_axes_b * d),
                        )
                    }
                };
                m.update(&dth, &dv, reference);
                (dth.raw(), dv.raw())
            }
            Navigator::Physical(m, comp) => {
                let raw = self.imu.sense(iv);
                self.reading = TableReading {
                    inner_rad: raw.encoder[1],
                    outer_rad: raw.encoder_outer[1],
                };
                comp.track_outer(raw.encoder_outer[1]);
                comp.track_inner(raw.encoder[1]);
                let (mut dth, mut dv) = comp.increments(&raw);
                if let Some((e, d)) = &self.compensation {
                    dth -= Vec3::from_raw(*e);
                    dv -= Vec3::from_raw(*d);
                }
                m.update(&dth, &dv, reference);
                (dth.raw(), dv.raw())
            }
        };
        self.delta_theta = dth.into();
        self.delta_v = dv.into();
        self.evaluate(&iv.end);
        &self.errors
    }

    /// The full sample of the latest instant (built on demand: only logged instants need it).
    pub fn sample(&self) -> Sample {
        let t = self.truth.t;
        let (v_n, pos) = self.nav_velocity_position();
        Sample {
            errors: self.errors,
            truth: self.truth,
            nav_euler: self.nav_euler,
            nav_v_n: v_n,
            nav_pos: pos,
            table_angle_rad: self.imu.table_angle(t),
            table_rate_rps: self.imu.table_rate(t),
            encoder_rad: self.imu.encoder_angle(t),
            outer_angle_rad: self.imu.outer_angle(t),
            outer_rate_rps: self.imu.outer_rate(t),
            outer_encoder_rad: self.imu.outer_encoder_angle(t),
            delta_theta: self.delta_theta,
            delta_v: self.delta_v,
        }
    }

    /// The statistics so far.
    pub fn summary(&self) -> &Summary {
        &self.summary
    }
}

/// Why a run stopped early.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Interrupted {
    /// IMU intervals completed.
    pub steps_done: u64,
}

/// Why a run gave no result: it was asked to stop, or its self-alignment failed before it
/// navigated (a filter that lost positive definiteness, say), which a run reports rather
/// than navigating from truth or giving NaN.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunError {
    /// `stop` asked to stop.
    Interrupted(Interrupted),
    /// The self-alignment of the run `run` (its index among the runs given, in order)
    /// failed.
    Align {
        /// The failing run's index.
        run: usize,
        /// What failed.
        error: AlignError,
    },
}

impl From<Interrupted> for RunError {
    fn from(e: Interrupted) -> Self {
        Self::Interrupted(e)
    }
}

impl core::fmt::Display for RunError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Interrupted(i) => write!(f, "interrupted after {} IMU intervals", i.steps_done),
            Self::Align { error, .. } => write!(f, "self-alignment: {error}"),
        }
    }
}

/// The clock of every driver of this crate: `n` intervals of `truth`, `stop` polled every
/// 4096 intervals, and `step(interval, logged)` for each, `logged` at every `decim`-th
/// interval and at the last (the instants a run logs).
pub(crate) fn drive(
    truth: &mut TruthGenerator,
    n: u64,
    decim: u64,
    stop: &dyn Fn() -> bool,
    mut step: impl FnMut(&TruthInterval, bool),
) -> Result<(), Interrupted> {
    for k in 1..=n {
        if k % 4096 == 0 && stop() {
            return Err(Interrupted { steps_done: k - 1 });
        }
        let iv = truth.advance();
        step(iv, k % decim == 0 || k == n);
    }
    Ok(())
}

/// IMU intervals per logged sample for a log rate (at least 1).
pub fn log_decimation(imu_rate_hz: f64, log_rate_hz: f64) -> u64 {
    if log_rate_hz.is_nan() || imu_rate_hz.is_nan() || log_rate_hz <= 0.0 || imu_rate_hz <= 0.0 {
        return 1;
    }
    let d = crate::model::math::floor(imu_rate_hz / log_rate_hz + 0.5);
    if d < 1.0 {
        1
    } else {
        d as u64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The radii cache of [`RunChain::evaluate`] computes the Earth state only when the
    /// latitude or height changed, where it was once recomputed at every change of the
    /// velocity too: the radii must come out the same bits at every sample either way,
    /// along latitudes that repeat (a vehicle that stops going north) and heights that change
    /// alone. Exact equality: the same function of the same inputs, so anything else (a
    /// stale entry, a key missing an input) is a defect.
    #[test]
    fn the_radii_cache_gives_the_bits_of_every_sample() {
        let mut cache: ([f64; 2], Option<TrueRadii>) = ([f64::NAN; 2], None);
        let mut lat = 0.35;
        let mut asked = 0;
        for k in 0..600u32 {
            // Still for three samples in four.
            if k % 4 == 0 {
                lat += 3e-4 * if k < 300 { 1.0 } else { -1.0 };
            }
            let pos = Position {
                lat,
                lon: 1.9,
                height: 500.0 + f64::from(k / 7),
            };
            let v_n = Vec3::new(f64::from(k), 2.0 - f64::from(k % 5), 0.1);
            let want = TrueRadii::of(&EarthState::new(&pos, &v_n));
            let truth = TruthState {
                t: f64::from(k),
                euler: Euler::new(0.0, 0.0, 0.0),
                v_n,
                pos,
            };
            let key = radii_key(&truth);
            if !same_key(&cache.0, &key) {
                cache = (key, Some(TrueRadii::of(&EarthState::new(&pos, &v_n))));
                asked += 1;
            }
            let got = cache.1.unwrap();
            for (g, w) in [
                (got.r_mh, want.r_mh),
                (got.r_nh, want.r_nh),
                (got.cos_lat, want.cos_lat),
            ] {
                assert_eq!(g.to_bits(), w.to_bits(), "sample {k}");
            }
        }
        // The cache was used (and the test could tell a stale value).
        assert!(asked < 400, "{asked}");
    }
}
