//! What the table is commanded to do: rotation schemes as data, and the true motion of each
//! gimbal axis with a bounded angular acceleration.
//!
//! A [`Scheme`] is a cyclic list of [`Step`]s, each a turn of one gimbal axis (the other
//! dwells), or a continuous rate per axis. [`Scheme::profiles`] turns it into one
//! [`AxisProfile`] per axis: a periodic list of constant-acceleration [`Segment`]s, evaluated
//! in closed form (no accumulation over time). With an unbounded acceleration
//! (`f64::INFINITY`) every step is a step in rate, as today's single-axis
//! [`crate::table::turntable::Schedule`]s are, and the profile is bit for bit today's
//! the single-axis `TableMotion` it replaced (see `AxisProfile::from_schedule` in `turntable`).
//!
//! Angles are about the GIMBAL axes. The dual-axis chain is C_g^f(t) = R_o(θ_o(t))·R_z(θ_i(t)):
//! the outer axis u_o is fixed in the fixed layer f (its x or y, [`OuterAxis`]), the inner axis
//! is the inner gimbal's z, which carries the IMU. PSINS writes its schemes about the IMU's
//! own body axes; [`body_rows_to_steps`] maps such a sequence onto gimbal steps and the PSINS
//! presets are derived through it ([`preset`]).
//!
//! The cycle integrals [`cycle_mean_c_g_f`] and [`cycle_mean_scale_misalignment`] say what a
//! scheme leaves per cycle of a constant bias and of scale-factor and axis-misalignment errors.

use crate::model::attitude::{rot_x, rot_y, rot_z};
use crate::model::math::{sin_cos, sinc, sqrt, DEG, PI};
use crate::model::words::word_enum;
use alloc::string::String;
use alloc::vec;
use alloc::vec::Vec;
use core::sync::atomic::{AtomicU32, AtomicUsize, Ordering::Relaxed};
use nalgebra::{Matrix3, Vector3};

word_enum! {
    /// A gimbal axis of the table.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum GimbalAxis: "gimbal axes" {
        /// The inner axis: the inner gimbal's z, which carries the IMU (the only axis of a
        /// single-axis table).
        Inner => "inner",
        /// The outer axis, fixed in the fixed layer f.
        Outer => "outer",
    }
}

word_enum! {
    /// Which axis of the fixed layer f the outer gimbal axis lies along.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum OuterAxis: "outer-axis directions" {
        /// Along f's x.
        X => "x",
        /// Along f's y (PSINS's "Y-Z" table).
        Y => "y",
    }
}

impl OuterAxis {
    /// The unit vector of the outer axis in f.
    pub fn unit(self) -> Vector3<f64> {
        match self {
            OuterAxis::X => Vector3::new(1.0, 0.0, 0.0),
            OuterAxis::Y => Vector3::new(0.0, 1.0, 0.0),
        }
    }
    /// The rotation by `a` rad about the outer axis, R_o(a).
    pub fn rot(self, a: f64) -> Matrix3<f64> {
        match self {
            OuterAxis::X => rot_x(a),
            OuterAxis::Y => rot_y(a),
        }
    }
}

/// The nominal sensor-to-fixed-layer rotation of the dual-axis chain,
/// C_g^f = R_o(θ_outer)·R_z(θ_inner).
pub fn c_g_f(outer_axis: OuterAxis, theta_inner: f64, theta_outer: f64) -> Matrix3<f64> {
    outer_axis.rot(theta_outer) * rot_z(theta_inner)
}

// ---------------------------------------------------------------------------------------------
// One axis's motion.

/// One piece of an axis's motion: constant angular acceleration for a duration.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Segment {
    /// Duration, s (> 0; `f64::INFINITY` only for the last segment of a profile that never
    /// repeats, such as a continuous rotation).
    pub duration_s: f64,
    /// Rate at the segment's start, rad/s.
    pub rate0_rps: f64,
    /// Angular acceleration within the segment, rad/s².
    pub accel_rps2: f64,
}

impl Segment {
    /// A constant-rate segment.
    pub fn uniform(duration_s: f64, rate_rps: f64) -> Self {
        Self {
            duration_s,
            rate0_rps: rate_rps,
            accel_rps2: 0.0,
        }
    }
    /// The angle turned `dt` s into the segment. For a zero acceleration it is exactly
    /// `rate0·dt`, the operation the single-axis `TableMotion` it replaced performs.
    #[inline]
    fn angle_at(&self, dt: f64) -> f64 {
        if self.accel_rps2 == 0.0 {
            self.rate0_rps * dt
        } else {
            self.rate0_rps * dt + 0.5 * self.accel_rps2 * dt * dt
        }
    }
    /// The rate `dt` s into the segment.
    #[inline]
    fn rate_at(&self, dt: f64) -> f64 {
        if self.accel_rps2 == 0.0 {
            self.rate0_rps
        } else {
            self.rate0_rps + self.accel_rps2 * dt
        }
    }
}

/// The true motion θ(t) of one axis (θ(0) = 0): a list of segments repeated periodically, or
/// run once when the last segment is unbounded.
///
/// θ is evaluated in closed form: t → period index n = floor(t/T), the time into the period,
/// the segment by a linear scan, then θ = n·Θ + θ_start + ω₀·dt (+ ½·a·dt² when a ≠ 0), the
/// same floating-point operations as the single-axis `TableMotion` it replaced, so a profile of
/// zero accelerations gives its results bit for bit.
#[derive(Clone, Debug, PartialEq)]
pub struct AxisProfile {
    segments: Vec<Segment>,
    period_s: f64,
    angle_per_period: f64,
    /// Segment start times and start angles within one period.
    starts: Vec<(f64, f64)>,
    /// Where the last `locate` landed, to try first.
    hint: LocateHint,
}

/// The period index and segment the last [`AxisProfile::locate`] found. A run asks for
/// nearly the same instant many times per interval (both ends, the middle, rate and
/// acceleration checks) and steps forward, so the answer is almost always the last one or
/// its next segment; checking that is a few comparisons against a libm `floor` and a linear
/// scan over a step scheme's 16-32 segments. The check accepts exactly the answer the full
/// search gives (see `locate`), so the hint changes no result. Atomics (relaxed: a plain
/// load and store) rather than `Cell` keep the profile `Sync`; profiles shared between
/// threads then race only on which valid hint they try first. 32-bit ones, which every
/// target with atomics has (thumbv7em has no 64-bit atomics).
#[derive(Debug, Default)]
struct LocateHint {
    /// The period index n (`NO_PERIOD` before the first call or for an n out of range).
    period: AtomicU32,
    /// The segment index.
    segment: AtomicUsize,
}

/// No period index hinted.
const NO_PERIOD: u32 = u32::MAX;

impl LocateHint {
    fn new() -> Self {
        Self {
            period: AtomicU32::new(NO_PERIOD),
            segment: AtomicUsize::new(0),
        }
    }
}

impl Clone for LocateHint {
    fn clone(&self) -> Self {
        Self {
            period: AtomicU32::new(self.period.load(Relaxed)),
            segment: AtomicUsize::new(self.segment.load(Relaxed)),
        }
    }
}

/// A hint is no part of a profile's value.
impl PartialEq for LocateHint {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl AxisProfile {
    /// The profile of these true segments (rate errors already applied). An empty list is an
    /// axis that never turns.
    pub fn new(segments: Vec<Segment>) -> Self {
        let mut starts = Vec::with_capacity(segments.len());
        let (mut t, mut a) = (0.0, 0.0);
        for s in &segments {
            starts.push((t, a));
            t += s.duration_s;
            if s.duration_s.is_finite() {
                a += s.angle_at(s.duration_s);
            }
        }
        Self {
            segments,
            period_s: t,
            angle_per_period: a,
            starts,
            hint: LocateHint::new(),
        }
    }

    /// An axis that never turns.
    pub fn still() -> Self {
        Self::new(Vec::new())
    }

    /// The segments of one period.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The period, s: `f64::INFINITY` for a profile that never repeats (its last segment is
    /// unbounded), 0 for an axis that never turns.
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// The angle turned per period, rad (0 for a profile that never repeats).
    pub fn angle_per_period_rad(&self) -> f64 {
        if self.period_s.is_finite() {
            self.angle_per_period
        } else {
            0.0
        }
    }

    /// Locates `t` (s, ≥ 0): the segment index, the time into it and the angle at its start
    /// (the same operations as `TableMotion::locate`).
    #[inline]
    fn locate(&self, t: f64) -> Option<(usize, f64, f64)> {
        match self.segments.len() {
            0 => None,
            1 if self.period_s.is_infinite() => Some((0, t, 0.0)),
            _ => Some(self.locate_in_segments(t)),
        }
    }

    /// [`Self::locate`] for a profile of several segments or a finite period (out of line,
    /// so that the two trivial cases above stay inlined where the angle is asked).
    fn locate_in_segments(&self, t: f64) -> (usize, f64, f64) {
        let (tp, base) = if self.period_s.is_infinite() {
            // Run once: no period to fold t into.
            (t, 0.0)
        } else {
            let q = t / self.period_s;
            // floor(q) is the hinted n, bits and all, exactly when n ≤ q < n + 1 and q is
            // not −0 (whose floor is −0): n is a whole number in [0, 2³²), so n + 1 is
            // exact and floor(q) = +n. NaN fails the comparisons and takes floor.
            let h = self.hint.period.load(Relaxed);
            let hinted = f64::from(h);
            let n = if h != NO_PERIOD && hinted <= q && q < hinted + 1.0 && q.is_sign_positive() {
                hinted
            } else {
                let n = crate::model::math::floor(q);
                let fits = (0.0..f64::from(NO_PERIOD)).contains(&n);
                self.hint
                    .period
                    .store(if fits { n as u32 } else { NO_PERIOD }, Relaxed);
                n
            };
            (t - n * self.period_s, n * self.angle_per_period)
        };
        let i = self.segment_of(tp);
        let (ts, a0) = self.starts[i];
        (i, tp - ts, base + a0)
    }

    /// The segment that time `tp` into the period falls in: the last one whose start is at
    /// or before `tp` (the first when `tp` is before the second's start, the last when after
    /// every start), as a linear scan for the first start after `tp` finds it. Segment i is
    /// that answer exactly when (i = 0 or start_i ≤ tp) and (i is the last or tp < start_{i+1}):
    /// the starts do not decrease, so then no earlier start lies after `tp` and the next one
    /// does. The hinted segment and its successor are checked so before scanning.
    #[inline]
    fn segment_of(&self, tp: f64) -> usize {
        let n = self.starts.len();
        let fits = |i: usize| {
            (i == 0 || self.starts[i].0 <= tp) && (i + 1 == n || tp < self.starts[i + 1].0)
        };
        let h = self.hint.segment.load(Relaxed);
        if h < n && fits(h) {
            return h;
        }
        let next = if h + 1 < n { h + 1 } else { 0 };
        if fits(next) {
            self.hint.segment.store(next, Relaxed);
            return next;
        }
        let mut i = n - 1;
        for (k, s) in self.starts.iter().enumerate().skip(1) {
            if tp < s.0 {
                i = k - 1;
                break;
            }
        }
        self.hint.segment.store(i, Relaxed);
        i
    }

    /// True angle θ(t), rad.
    #[inline]
    pub fn angle(&self, t: f64) -> f64 {
        match self.locate(t) {
            None => 0.0,
            Some((i, dt, a0)) => a0 + self.segments[i].angle_at(dt),
        }
    }

    /// True rate θ̇(t), rad/s.
    #[inline]
    pub fn rate(&self, t: f64) -> f64 {
        match self.locate(t) {
            None => 0.0,
            Some((i, dt, _)) => self.segments[i].rate_at(dt),
        }
    }

    /// True angular acceleration θ̈(t), rad/s² (within a segment; at a boundary, the
    /// segment that starts there).
    #[inline]
    pub fn accel(&self, t: f64) -> f64 {
        match self.locate(t) {
            None => 0.0,
            Some((i, _, _)) => self.segments[i].accel_rps2,
        }
    }

    /// (θ(t), θ̇(t), θ̈(t)): [`Self::angle`], [`Self::rate`] and [`Self::accel`] from one
    /// search for the segment.
    #[inline]
    pub fn state(&self, t: f64) -> (f64, f64, f64) {
        match self.locate(t) {
            None => (0.0, 0.0, 0.0),
            Some((i, dt, a0)) => {
                let s = &self.segments[i];
                (a0 + s.angle_at(dt), s.rate_at(dt), s.accel_rps2)
            }
        }
    }

    /// Whether no segment boundary lies strictly inside [t0, t1] (the acceleration is
    /// constant there; tolerance 1e-12 s as `TableMotion::is_linear_on`).
    pub fn is_uniform_on(&self, t0: f64, t1: f64) -> bool {
        match self.locate(t0) {
            None => true,
            Some((i, dt, _)) => dt + (t1 - t0) <= self.segments[i].duration_s + 1e-12,
        }
    }

    /// The segment boundaries in (t0, t1), in order, into `out` (cleared first).
    pub fn breakpoints(&self, t0: f64, t1: f64, out: &mut Vec<f64>) {
        out.clear();
        let Some((mut i, dt, _)) = self.locate(t0) else {
            return;
        };
        let mut t = t0 - dt + self.segments[i].duration_s;
        while t < t1 {
            if t > t0 {
                out.push(t);
            }
            i = (i + 1) % self.segments.len();
            t += self.segments[i].duration_s;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Schemes.

/// How fast a step turns: at a cruise rate, or in a given time.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Drive {
    /// Cruise at this rate magnitude, rad/s (> 0; the sense is the angle's sign). With a
    /// bounded acceleration A the turn takes |φ|/ω + ω/A (trapezoid), or 2·√(|φ|/A) when the
    /// angle is too short to reach ω (triangle, |φ| < ω²/A).
    Rate(f64),
    /// Turn in exactly this time, s (> 0): the cruise rate solves |φ| = ω(T − ω/A), which
    /// needs A·T² ≥ 4|φ|.
    Duration(f64),
}

/// One step of a scheme: dwell, turn one gimbal axis by an angle, dwell. The other axis
/// dwells throughout.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Step {
    /// The axis that turns.
    pub axis: GimbalAxis,
    /// The angle, rad (≠ 0; its sign is the sense, right-handed about the gimbal axis).
    pub angle_rad: f64,
    /// The cruise rate or the turn's duration.
    pub drive: Drive,
    /// Dwell before the turn, s (≥ 0).
    pub dwell_before_s: f64,
    /// Dwell after the turn, s (≥ 0).
    pub dwell_after_s: f64,
}

/// The highest table rate a scheme may command, °/s (the `[turntable]` rate limit).
#[cfg(feature = "std")]
pub const MAX_TABLE_RATE_DPS: f64 = 360.0;
/// The highest angular acceleration a scheme may command, °/s² (a precision table reaches
/// tens to hundreds; beyond this a value is a unit mistake).
pub const MAX_TABLE_ACCEL_DPS2: f64 = 1000.0;

impl Step {
    /// The cruise (or, for a triangular turn, peak) rate magnitude of this step at the
    /// acceleration limit `max_accel_rps2`, rad/s, or why the step cannot be turned (its index
    /// given as `index`).
    pub fn cruise_rate_rps(&self, index: usize, max_accel_rps2: f64) -> Result<f64, SchemeError> {
        turn_segments(index, self.angle_rad, self.drive, max_accel_rps2).map(|(w, _)| w)
    }
    /// A step about `axis` by `angle_rad` at cruise rate `rate_rps`, without dwells.
    pub fn at_rate(axis: GimbalAxis, angle_rad: f64, rate_rps: f64) -> Self {
        Self {
            axis,
            angle_rad,
            drive: Drive::Rate(rate_rps),
            dwell_before_s: 0.0,
            dwell_after_s: 0.0,
        }
    }
}

/// A rotation scheme: what the table is commanded to do.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Scheme {
    /// A cyclic list of steps (not empty).
    Steps(Vec<Step>),
    /// A continuous rate per axis, rad/s (0 = that axis stands still). With a bounded
    /// acceleration each axis ramps up from rest at t = 0, then turns at its rate forever.
    Continuous {
        /// Inner-axis rate, rad/s.
        inner_rps: f64,
        /// Outer-axis rate, rad/s.
        outer_rps: f64,
    },
}

/// Why a scheme, a step or a body-axis sequence cannot be turned into motion.
#[derive(Clone, Debug, PartialEq)]
pub enum SchemeError {
    /// A step list without steps.
    Empty,
    /// Step `step` (0-based) is given by a duration too short to turn its angle at the
    /// acceleration limit: A·T² < 4|φ|.
    DurationTooShort {
        /// Step index, 0-based.
        step: usize,
        /// The shortest duration that reaches the angle, s (2·√(|φ|/A)).
        min_duration_s: f64,
    },
    /// A step with a zero, non-finite angle, or a non-positive rate, duration or negative
    /// dwell.
    BadStep {
        /// Step index, 0-based.
        step: usize,
        /// What is wrong.
        what: String,
    },
    /// Body-axis row `row` (0-based) turns about a body axis that lies along neither gimbal
    /// axis at that instant (the inner angle is not a multiple of 90° that puts it on the
    /// outer axis).
    NotOnAGimbalAxis {
        /// Row index, 0-based.
        row: usize,
        /// The inner angle at the row's start, °.
        inner_deg: f64,
    },
    /// The cycle integrals need a periodic scheme (a step list whose orientation repeats
    /// within 64 of its periods), not a continuous rotation.
    NotPeriodic,
}

impl core::fmt::Display for SchemeError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SchemeError::Empty => f.write_str("the scheme has no steps"),
            SchemeError::DurationTooShort {
                step,
                min_duration_s,
            } => write!(
                f,
                "step {}: its duration is too short for its angle at the acceleration limit \
                 (at least {min_duration_s} s, A·T² ≥ 4|φ|)",
                step + 1
            ),
            SchemeError::BadStep { step, what } => write!(f, "step {}: {what}", step + 1),
            SchemeError::NotOnAGimbalAxis { row, inner_deg } => write!(
                f,
                "row {}: at an inner angle of {inner_deg}° that body axis lies along neither \
                 gimbal axis (a body x/y turn needs an inner angle that puts it on the outer \
                 axis, a multiple of 180° for the outer axis's own letter)",
                row + 1
            ),
            SchemeError::NotPeriodic => {
                f.write_str("a continuous rotation has no cycle; cycle integrals need steps")
            }
        }
    }
}

impl core::error::Error for SchemeError {}

/// A finite cruise/peak rate magnitude and the commanded segments of one turn by `angle` (its
/// sign the sense) at acceleration `accel` (∞ = a step in rate).
fn turn_segments(
    index: usize,
    angle: f64,
    drive: Drive,
    accel: f64,
) -> Result<(f64, Vec<Segment>), SchemeError> {
    let s = angle.signum();
    let phi = angle.abs();
    if accel.is_infinite() {
        // A step in rate: one constant-rate segment, the operations of `Schedule::phases`.
        return Ok(match drive {
            Drive::Rate(w) => (w, vec![Segment::uniform(phi / w, s * w)]),
            Drive::Duration(t) => (phi / t, vec![Segment::uniform(t, angle / t)]),
        });
    }
    let (w, ramp, cruise) = match drive {
        Drive::Rate(w) => {
            if w * w / accel <= phi {
                (w, w / accel, phi / w - w / accel)
            } else {
                // Triangle: the angle is too short to reach the cruise rate.
                let wp = sqrt(phi * accel);
                (wp, wp / accel, 0.0)
            }
        }
        Drive::Duration(t) => {
            let disc = t * t - 4.0 * phi / accel;
            if disc < 0.0 {
                return Err(SchemeError::DurationTooShort {
                    step: index,
                    min_duration_s: 2.0 * sqrt(phi / accel),
                });
            }
            // The smaller root of ω²/A − ωT + |φ| = 0, in the form without cancellation.
            let w = 2.0 * phi / (t + sqrt(disc));
            let ramp = w / accel;
            (w, ramp, (t - 2.0 * ramp).max(0.0))
        }
    };
    let mut segs = vec![Segment {
        duration_s: ramp,
        rate0_rps: 0.0,
        accel_rps2: s * accel,
    }];
    if cruise > 0.0 {
        segs.push(Segment::uniform(cruise, s * w));
    }
    segs.push(Segment {
        duration_s: ramp,
        rate0_rps: s * w,
        accel_rps2: -s * accel,
    });
    Ok((w, segs))
}

/// Applies a rate error `err` (rad/s, added to the cruise-rate magnitude) to the segments of
/// one turn with cruise magnitude `w`. A single constant-rate segment (a step in rate) gets
/// `rate += err·signum(rate)`, exactly as `TableMotion` applies it; a ramped turn has its
/// whole rate profile scaled by (1 + err/w), so its durations stay those commanded and its
/// cruise rate is w + err.
fn apply_rate_error(segs: &mut [Segment], w: f64, err: f64) {
    if err == 0.0 {
        return;
    }
    if segs.len() == 1 && segs[0].accel_rps2 == 0.0 {
        let r = &mut segs[0].rate0_rps;
        if *r != 0.0 {
            *r += err * r.signum();
        }
        return;
    }
    let k = 1.0 + err / w;
    for s in segs {
        s.rate0_rps *= k;
        s.accel_rps2 *= k;
    }
}

impl Scheme {
    /// Whether any step or rate moves the outer axis (a dual-axis scheme).
    pub fn is_dual(&self) -> bool {
        match self {
            Scheme::Steps(steps) => steps.iter().any(|s| s.axis == GimbalAxis::Outer),
            Scheme::Continuous { outer_rps, .. } => *outer_rps != 0.0,
        }
    }

    /// Checks every step: a non-empty list, finite non-zero angles, positive finite rates and
    /// durations, finite non-negative dwells.
    pub fn validate(&self) -> Result<(), SchemeError> {
        let Scheme::Steps(steps) = self else {
            return Ok(());
        };
        if steps.is_empty() {
            return Err(SchemeError::Empty);
        }
        for (k, s) in steps.iter().enumerate() {
            let bad = |what: &str| {
                Err(SchemeError::BadStep {
                    step: k,
                    what: what.into(),
                })
            };
            if !(s.angle_rad.is_finite() && s.angle_rad != 0.0) {
                return bad("the angle must be finite and non-zero");
            }
            match s.drive {
                Drive::Rate(w) if !(w.is_finite() && w > 0.0) => {
                    return bad("the rate must be finite and > 0 (the angle's sign is the sense)")
                }
                Drive::Duration(t) if !(t.is_finite() && t > 0.0) => {
                    return bad("the duration must be finite and > 0")
                }
                _ => {}
            }
            let dwell_ok = |d: f64| d.is_finite() && d >= 0.0;
            if !(dwell_ok(s.dwell_before_s) && dwell_ok(s.dwell_after_s)) {
                return bad("dwells must be finite and ≥ 0");
            }
        }
        Ok(())
    }

    /// The true motion of each axis, `[inner, outer]`, for the acceleration limit of each
    /// axis (rad/s², `f64::INFINITY` = a step in rate, today's behaviour) and the rate error of
    /// each axis (rad/s, added to the cruise-rate magnitude, by this rule:
    /// additive on a step in rate, a scale of the whole turn when ramped).
    ///
    /// For a step list both profiles have the same segment durations (the idle axis dwells
    /// through the other's segments), hence bit for bit the same period. For a continuous
    /// rotation with a finite acceleration each axis ramps up from rest at t = 0.
    pub fn profiles(
        &self,
        max_accel_rps2: [f64; 2],
        rate_error_rps: [f64; 2],
    ) -> Result<[AxisProfile; 2], SchemeError> {
        self.validate()?;
        match self {
            Scheme::Continuous {
                inner_rps,
                outer_rps,
            } => {
                let axis = |w: f64, a: f64, err: f64| {
                    if w == 0.0 {
                        return vec![Segment::uniform(f64::INFINITY, 0.0)];
                    }
                    if a.is_infinite() {
                        return vec![Segment::uniform(f64::INFINITY, w + err * w.signum())];
                    }
                    let k = 1.0 + err / w.abs();
                    vec![
                        Segment {
                            duration_s: w.abs() / a,
                            rate0_rps: 0.0,
                            accel_rps2: w.signum() * a * k,
                        },
                        Segment::uniform(f64::INFINITY, w * k),
                    ]
                };
                let mut inner = axis(*inner_rps, max_accel_rps2[0], rate_error_rps[0]);
                let mut outer = axis(*outer_rps, max_accel_rps2[1], rate_error_rps[1]);
                // Give the axis without a ramp the other's ramp time, so both change at the
                // same instants (a dwell of the same length, or the same rate continued).
                pad_continuous(&mut inner, &outer);
                pad_continuous(&mut outer, &inner);
                Ok([AxisProfile::new(inner), AxisProfile::new(outer)])
            }
            Scheme::Steps(steps) => {
                let mut segs: [Vec<Segment>; 2] = [Vec::new(), Vec::new()];
                for (k, st) in steps.iter().enumerate() {
                    let ax = match st.axis {
                        GimbalAxis::Inner => 0,
                        GimbalAxis::Outer => 1,
                    };
                    let (w, mut turn) =
                        turn_segments(k, st.angle_rad, st.drive, max_accel_rps2[ax])?;
                    apply_rate_error(&mut turn, w, rate_error_rps[ax]);
                    let mut moving = Vec::with_capacity(turn.len() + 2);
                    if st.dwell_before_s > 0.0 {
                        moving.push(Segment::uniform(st.dwell_before_s, 0.0));
                    }
                    moving.extend(turn);
                    if st.dwell_after_s > 0.0 {
                        moving.push(Segment::uniform(st.dwell_after_s, 0.0));
                    }
                    let idle = moving.iter().map(|s| Segment::uniform(s.duration_s, 0.0));
                    segs[1 - ax].extend(idle);
                    segs[ax].extend(moving);
                }
                let [i, o] = segs;
                Ok([AxisProfile::new(i), AxisProfile::new(o)])
            }
        }
    }
}

/// If `this` is one unbounded segment and `other` starts with a ramp, split `this` at the
/// ramp's end so both axes change at the same instants.
fn pad_continuous(this: &mut Vec<Segment>, other: &[Segment]) {
    if this.len() == 1 && other.len() == 2 {
        let r = this[0].rate0_rps;
        if r == 0.0 {
            this.insert(0, Segment::uniform(other[0].duration_s, 0.0));
        }
        // A constant rate split in two would change θ's rounding; leave it whole.
    }
}

// ---------------------------------------------------------------------------------------------
// Body-axis sequences (PSINS) onto gimbal steps.

word_enum! {
    /// An axis of the IMU's own body frame (right-forward-up), as PSINS writes its schemes.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum BodyAxis: "body axes" {
        /// Body x (right).
        X => "x",
        /// Body y (forward).
        Y => "y",
        /// Body z (up).
        Z => "z",
    }
}

/// One row of a body-axis sequence, as PSINS's `attrottt` reads it: dwell, turn about a body
/// axis by an angle at a constant rate over a time, dwell. The row post-multiplies the
/// attitude at its start: C(t) = C₀·Rot(u, φ(t)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyRow {
    /// The body axis.
    pub axis: BodyAxis,
    /// The angle, rad (right-handed about the body axis).
    pub angle_rad: f64,
    /// Rotation time, s.
    pub duration_s: f64,
    /// Dwell before, s.
    pub dwell_before_s: f64,
    /// Dwell after, s.
    pub dwell_after_s: f64,
}

/// The unit vector of a body axis.
fn body_unit(a: BodyAxis) -> Vector3<f64> {
    match a {
        BodyAxis::X => Vector3::new(1.0, 0.0, 0.0),
        BodyAxis::Y => Vector3::new(0.0, 1.0, 0.0),
        BodyAxis::Z => Vector3::new(0.0, 0.0, 1.0),
    }
}

/// Maps a body-axis sequence onto gimbal steps of the chain C_g^f = R_o(θ_o)·R_z(θ_i), the
/// IMU body on g, starting at θ_i = θ_o = 0.
///
/// C_g^f·Rot(u, φ) = R_o(θ_o)·Rot(R_z(θ_i)u, φ)·R_z(θ_i). A body-z row is therefore the inner
/// step θ_i += φ, at any outer angle. A body-x or -y row is an outer step θ_o += σφ when
/// R_z(θ_i)u = σ·u_o (σ = ±1): for u along the outer axis's own letter, θ_i a multiple of 180°
/// and σ = cos θ_i; for the other letter, θ_i an odd multiple of 90°. The gimbal path is then
/// the body path at every instant: the same orientations, and every turn about the same
/// physical line in the same sense. Any other row is an error. Each row keeps its time as a
/// [`Drive::Duration`] and its dwells.
pub fn body_rows_to_steps(
    rows: &[BodyRow],
    outer_axis: OuterAxis,
) -> Result<Vec<Step>, SchemeError> {
    let mut theta_i = 0.0_f64;
    let mut out = Vec::with_capacity(rows.len());
    let quarter = 0.5 * PI;
    for (k, r) in rows.iter().enumerate() {
        let (axis, angle) = match r.axis {
            BodyAxis::Z => (GimbalAxis::Inner, r.angle_rad),
            _ => {
                let q = crate::model::math::floor(theta_i / quarter + 0.5);
                let err = theta_i - q * quarter;
                let inner_deg = theta_i / DEG;
                if err.abs() > 1e-9 {
                    return Err(SchemeError::NotOnAGimbalAxis { row: k, inner_deg });
                }
                // R_z(q·90°) exactly, applied to u.
                let u = body_unit(r.axis);
                let (s, c) = match (q as i64).rem_euclid(4) {
                    0 => (0.0, 1.0),
                    1 => (1.0, 0.0),
                    2 => (0.0, -1.0),
                    _ => (-1.0, 0.0),
                };
                let ru = Vector3::new(c * u.x - s * u.y, s * u.x + c * u.y, 0.0);
                let sigma = ru.dot(&outer_axis.unit());
                if sigma.abs() != 1.0 {
                    return Err(SchemeError::NotOnAGimbalAxis { row: k, inner_deg });
                }
                (GimbalAxis::Outer, sigma * r.angle_rad)
            }
        };
        if axis == GimbalAxis::Inner {
            theta_i += angle;
        }
        out.push(Step {
            axis,
            angle_rad: angle,
            drive: Drive::Duration(r.duration_s),
            dwell_before_s: r.dwell_before_s,
            dwell_after_s: r.dwell_after_s,
        });
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------------
// Presets.

word_enum! {
    /// The named schemes.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum SchemePreset: "schemes" {
        /// Single-axis continuous rotation, inner axis at +6 °/s.
        Continuous => "continuous",
        /// Single-axis reciprocating: +360° then −360° at 6 °/s, no dwell.
        Reciprocating => "reciprocating",
        /// Single-axis indexed: +180° steps at 6 °/s, no dwell (the `schedule = "indexed"`
        /// defaults).
        Indexed => "indexed",
        /// PSINS's single-axis 4-stage demo: body z +180°, −180°, −180°, +180°, each in 30 s
        /// with 30 s dwells before and after (cycle 360 s).
        FourStage => "4-stage",
        /// PSINS's dual-axis 8-position demo (rows 1-8), 315.5 s turns, 157.7 s dwells
        /// (cycle 5047.2 s).
        EightPosition => "8-position",
        /// PSINS's dual-axis 16-position demo before its reordering (cycle 10 094.4 s).
        SixteenPosition => "16-position",
        /// PSINS's dual-axis 16-position demo as it runs, rows 9-16 reordered.
        SixteenPositionImproved => "16-position-improved",
        /// Dual-axis continuous rotation: inner +6 °/s, outer +6/φ_golden ≈ +3.708 °/s (no
        /// common period).
        DualContinuous => "dual-continuous",
    }
}

/// The rate of the single-axis presets, rad/s (6 °/s, the `[turntable]` default).
pub const PRESET_RATE_RPS: f64 = 6.0 * DEG;
/// The outer rate of `dual-continuous`, rad/s: 6 °/s divided by the golden ratio
/// (1 + √5)/2, so that the two rates have no common period.
pub const DUAL_CONTINUOUS_OUTER_RPS: f64 = 6.0 * DEG / 1.618_033_988_749_895;
/// PSINS's 2-axis demo rotation time as it runs: fix(315.6/0.1) samples of 0.1 s, s.
pub const PSINS_DUAL_TURN_S: f64 = 315.5;
/// PSINS's 2-axis demo dwell before and after each row as it runs (fix(157.8/0.1)·0.1), s.
pub const PSINS_DUAL_DWELL_S: f64 = 157.7;

/// PSINS's body-axis rows of a preset (the horizontal axis written as the outer axis's
/// letter: PSINS's "Y-Z" table for [`OuterAxis::Y`], its x-z table before the swap for
/// [`OuterAxis::X`]); `None` for the presets that are not PSINS's.
pub fn psins_rows(p: SchemePreset, outer_axis: OuterAxis) -> Option<Vec<BodyRow>> {
    let h = match outer_axis {
        OuterAxis::X => BodyAxis::X,
        OuterAxis::Y => BodyAxis::Y,
    };
    let z = BodyAxis::Z;
    let row = |axis, deg: f64, t, d| BodyRow {
        axis,
        angle_rad: deg * DEG,
        duration_s: t,
        dwell_before_s: d,
        dwell_after_s: d,
    };
    let dual = |list: &[(BodyAxis, f64)]| {
        list.iter()
            .map(|&(a, d)| row(a, d, PSINS_DUAL_TURN_S, PSINS_DUAL_DWELL_S))
            .collect::<Vec<_>>()
    };
    let first8 = [
        (z, 180.0),
        (h, -180.0),
        (z, 180.0),
        (h, -180.0),
        (h, -180.0),
        (z, 180.0),
        (h, -180.0),
        (z, 180.0),
    ];
    Some(match p {
        SchemePreset::FourStage => [180.0, -180.0, -180.0, 180.0]
            .iter()
            .map(|&d| row(z, d, 30.0, 30.0))
            .collect(),
        SchemePreset::EightPosition => dual(&first8),
        SchemePreset::SixteenPosition => {
            let mut l = first8.to_vec();
            l.extend([
                (z, -180.0),
                (h, 180.0),
                (z, -180.0),
                (h, 180.0),
                (h, 180.0),
                (z, -180.0),
                (h, 180.0),
                (z, -180.0),
            ]);
            dual(&l)
        }
        SchemePreset::SixteenPositionImproved => {
            let mut l = first8.to_vec();
            l.extend([
                (h, 180.0),
                (z, -180.0),
                (h, 180.0),
                (z, -180.0),
                (z, -180.0),
                (h, 180.0),
                (z, -180.0),
                (h, 180.0),
            ]);
            dual(&l)
        }
        _ => return None,
    })
}

/// The scheme of a preset for a table whose outer axis is `outer_axis` (single-axis presets
/// do not depend on it). The PSINS presets are derived from `psins_rows` through
/// `body_rows_to_steps`.
pub fn preset(p: SchemePreset, outer_axis: OuterAxis) -> Scheme {
    let w = PRESET_RATE_RPS;
    let inner = GimbalAxis::Inner;
    match p {
        SchemePreset::Continuous => Scheme::Continuous {
            inner_rps: w,
            outer_rps: 0.0,
        },
        SchemePreset::DualContinuous => Scheme::Continuous {
            inner_rps: w,
            outer_rps: DUAL_CONTINUOUS_OUTER_RPS,
        },
        SchemePreset::Reciprocating => Scheme::Steps(vec![
            Step::at_rate(inner, 360.0 * DEG, w),
            Step::at_rate(inner, -360.0 * DEG, w),
        ]),
        SchemePreset::Indexed => Scheme::Steps(vec![Step::at_rate(inner, 180.0 * DEG, w)]),
        _ => {
            let rows = psins_rows(p, outer_axis).unwrap_or_default();
            // PSINS's rows are all at multiples of 180°: the mapping cannot fail.
            Scheme::Steps(body_rows_to_steps(&rows, outer_axis).unwrap_or_default())
        }
    }
}

/// The cycle time of a scheme's step list with unbounded acceleration, s (None for a
/// continuous rotation).
#[cfg(test)]
pub fn cycle_s(scheme: &Scheme, max_accel_rps2: [f64; 2]) -> Result<f64, SchemeError> {
    match scheme {
        Scheme::Continuous { .. } => Err(SchemeError::NotPeriodic),
        Scheme::Steps(_) => Ok(scheme.profiles(max_accel_rps2, [0.0; 2])?[0].period_s()),
    }
}

// ---------------------------------------------------------------------------------------------
// Cycle integrals.

/// ∫ R(u, θ) dθ from θ₀ to θ₁ = Δ·uuᵀ + (sin θ₁ − sin θ₀)(I − uuᵀ) + (cos θ₀ − cos θ₁)[u×],
/// written with sinc so that it is accurate for small Δ:
/// Δ·(uuᵀ + sinc(Δ/2)(cos θ_m (I − uuᵀ) + sin θ_m [u×])).
fn rot_integral(u: &Vector3<f64>, theta0: f64, theta1: f64) -> Matrix3<f64> {
    let d = theta1 - theta0;
    let (s, c) = sin_cos(0.5 * (theta0 + theta1));
    let k = sinc(0.5 * d);
    let uu = u * u.transpose();
    let ux = u.cross_matrix();
    (uu + (Matrix3::identity() - uu) * (k * c) + ux * (k * s)) * d
}

/// The 16-point Gauss-Legendre nodes and weights on [−1, 1], by Newton's method on P₁₆.
fn gauss_legendre_16() -> ([f64; 16], [f64; 16]) {
    const N: usize = 16;
    let mut x = [0.0; N];
    let mut w = [0.0; N];
    for i in 0..N {
        let mut z = crate::model::math::cos(PI * (i as f64 + 0.75) / (N as f64 + 0.5));
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=N {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            dp = N as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                break;
            }
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

/// Most periods of the profiles a cycle may span: the orientation repeats after k periods
/// when k·Θ is a multiple of 2π for both axes (Θ the angle turned per period).
const MAX_PERIODS_PER_CYCLE: usize = 64;

/// The time after which both axes are back at their starting orientation: the cycle over
/// which [`cycle_mean_c_g_f`] averages, or 2π/|Ω| for one axis turning at a constant rate Ω
/// forever (the other still); `SchemeError::NotPeriodic` otherwise (two continuous rates,
/// a continuous rotation that ramps up).
pub fn orientation_cycle_s(profiles: &[AxisProfile; 2]) -> Result<f64, SchemeError> {
    let turning: Vec<&AxisProfile> = profiles
        .iter()
        .filter(|p| !p.segments().is_empty())
        .collect();
    if let [p] = turning[..] {
        if let [seg] = p.segments() {
            if seg.duration_s.is_infinite() && seg.accel_rps2 == 0.0 && seg.rate0_rps != 0.0 {
                return Ok(2.0 * PI / seg.rate0_rps.abs());
            }
        }
    }
    cycle_knots(profiles).map(|(t, _)| t)
}

/// The cycle of `profiles` (the shortest whole number k ≤ [`MAX_PERIODS_PER_CYCLE`] of
/// periods after which both axes are back at their starting orientation, to 1e-9 rad) and
/// the instants in [0, kT] where either profile changes, sorted, with 0 and kT.
fn cycle_knots(profiles: &[AxisProfile; 2]) -> Result<(f64, Vec<f64>), SchemeError> {
    let t = profiles
        .iter()
        .map(|p| p.period_s())
        .fold(0.0_f64, f64::max);
    // Both axes must repeat together (an axis that never turns has period 0), as the
    // profiles of one scheme do.
    let same = profiles
        .iter()
        .all(|p| p.period_s() == 0.0 || p.period_s() == t);
    if !(t.is_finite() && t > 0.0 && same) {
        return Err(SchemeError::NotPeriodic);
    }
    let whole_turns = |a: f64| {
        let r = a / (2.0 * PI);
        (r - crate::model::math::floor(r + 0.5)).abs() * 2.0 * PI < 1e-9
    };
    let k = (1..=MAX_PERIODS_PER_CYCLE)
        .find(|&k| {
            profiles
                .iter()
                .all(|p| whole_turns(k as f64 * p.angle_per_period_rad()))
        })
        .ok_or(SchemeError::NotPeriodic)?;
    let t = t * k as f64;
    let mut knots = vec![0.0, t];
    let mut buf = Vec::new();
    for p in profiles {
        p.breakpoints(0.0, t, &mut buf);
        knots.extend_from_slice(&buf);
    }
    knots.sort_by(f64::total_cmp);
    knots.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    Ok((t, knots))
}

/// Splits [t0, t1] into pieces on which the integrand's analytic continuation stays below e
/// (so that the 16-point rule's error bound of [`cycle_mean_c_g_f`] applies) and sums `f`'s
/// Gauss-Legendre integral over them.
fn gauss_integrate<F: FnMut(f64) -> Matrix3<f64>>(
    profiles: &[AxisProfile; 2],
    t0: f64,
    t1: f64,
    mut f: F,
) -> Matrix3<f64> {
    let (x, w) = gauss_legendre_16();
    let h = t1 - t0;
    let tm = 0.5 * (t0 + t1);
    // Im θ on the Bernstein ellipse ρ = e of a piece of half-length L is at most
    // sinh(1)·|ω_m|·L + cosh²(1)/2·|a|·L² ≤ 1.2·(|ω_m|L + |a|L²) per axis; the sum over both
    // axes ≤ 1 keeps every entry of C_g^f below e there.
    let (mut wmax, mut amax) = (0.0_f64, 0.0_f64);
    for p in profiles {
        wmax += p.rate(t0).abs().max(p.rate(tm).abs()).max(p.rate(t1).abs());
        amax += p.accel(tm).abs();
    }
    let mut n = 1usize;
    loop {
        let l = 0.5 * h / n as f64;
        if 1.2 * (wmax * l + amax * l * l) <= 1.0 || n >= 1 << 20 {
            break;
        }
        n *= 2;
    }
    let mut acc = Matrix3::zeros();
    let piece = h / n as f64;
    for j in 0..n {
        let a = t0 + piece * j as f64;
        let half = 0.5 * piece;
        let mid = a + half;
        for k in 0..16 {
            acc += f(mid + half * x[k]) * (half * w[k]);
        }
    }
    acc
}

/// (1/T)∫₀ᵀ C_g^f(t) dt over one cycle of `profiles` ([inner, outer]: the shortest whole
/// number of their periods after which the orientation repeats, e.g. two 180° steps of
/// `indexed`), for the nominal chain
/// C_g^f = R_o(θ_o)·R_z(θ_i): what a constant sensor bias b of g leaves per cycle is this
/// times b (in f).
///
/// Exact (sinc) where one axis turns at a constant rate and the other stands still; on an
/// accelerating segment (or where both turn), 16-point Gauss-Legendre on pieces over which
/// the analytic continuation of C_g^f stays below e on the Bernstein ellipse ρ = e. Its
/// error is then at most (64/15)·e·e⁻³²/(e² − 1)·L ≈ 2.3e-14·L per piece of half-length L
/// (Trefethen, *Approximation Theory and Approximation Practice*, thm 19.3), so at most
/// 1.2e-14 times the fraction of the cycle that is computed this way, per entry.
pub fn cycle_mean_c_g_f(
    profiles: &[AxisProfile; 2],
    outer_axis: OuterAxis,
) -> Result<Matrix3<f64>, SchemeError> {
    let (t, knots) = cycle_knots(profiles)?;
    let [pi, po] = profiles;
    let uo = outer_axis.unit();
    let ez = Vector3::new(0.0, 0.0, 1.0);
    let mut acc = Matrix3::zeros();
    for win in knots.windows(2) {
        let (a, b) = (win[0], win[1]);
        let m = 0.5 * (a + b);
        let (ri, ro) = (pi.accel(m) == 0.0, po.accel(m) == 0.0);
        let (wi, wo) = (pi.rate(m), po.rate(m));
        let h = b - a;
        if ri && ro && wo == 0.0 {
            // Inner at a constant rate (or still), outer still.
            let (i0, i1) = (pi.angle(a), pi.angle(b));
            let mean_z = if wi == 0.0 {
                rot_z(i0)
            } else {
                rot_integral(&ez, i0, i1) / (i1 - i0)
            };
            acc += outer_axis.rot(po.angle(m)) * mean_z * h;
        } else if ri && ro && wi == 0.0 {
            let (o0, o1) = (po.angle(a), po.angle(b));
            acc += rot_integral(&uo, o0, o1) / (o1 - o0) * rot_z(pi.angle(m)) * h;
        } else {
            acc += gauss_integrate(profiles, a, b, |s| {
                c_g_f(outer_axis, pi.angle(s), po.angle(s))
            });
        }
    }
    Ok(acc / t)
}

/// (1/T)∫₀ᵀ C_g^f δK ω_fg^g dt over one cycle: what a scale-factor and axis-misalignment
/// error δK of the gyro triad on g leaves per cycle (a vector in f, rad/s averaged), with
/// ω_fg^g = θ̇_i e_z + θ̇_o C_o^g u_o the table's own rate seen in g (C_o^g = R_z(θ_i)ᵀ).
///
/// Where one axis turns and the other stands still, ω dt = dθ along one fixed line, so the
/// integral is ∫R dθ in closed form whatever the acceleration: R_o(θ_o)·∫R_z dθ·δK·e_z for the
/// inner axis, ∫R_o dθ·R_z(θ_i)δK R_z(θ_i)ᵀu_o for the outer. Where both turn, Gauss-Legendre
/// as in [`cycle_mean_c_g_f`] (bound scaled by max |ω|·|δK|).
pub fn cycle_mean_scale_misalignment(
    profiles: &[AxisProfile; 2],
    outer_axis: OuterAxis,
    delta_k: Matrix3<f64>,
) -> Result<Vector3<f64>, SchemeError> {
    let (t, knots) = cycle_knots(profiles)?;
    let [pi, po] = profiles;
    let uo = outer_axis.unit();
    let ez = Vector3::new(0.0, 0.0, 1.0);
    let mut acc = Vector3::zeros();
    for win in knots.windows(2) {
        let (a, b) = (win[0], win[1]);
        let m = 0.5 * (a + b);
        let inner_still = pi.rate(m) == 0.0 && pi.accel(m) == 0.0;
        let outer_still = po.rate(m) == 0.0 && po.accel(m) == 0.0;
        if inner_still && outer_still {
            continue;
        } else if outer_still {
            let g = rot_integral(&ez, pi.angle(a), pi.angle(b));
            acc += outer_axis.rot(po.angle(m)) * g * delta_k * ez;
        } else if inner_still {
            let ci = rot_z(pi.angle(m));
            let g = rot_integral(&uo, po.angle(a), po.angle(b));
            acc += g * ci * delta_k * ci.transpose() * uo;
        } else {
            let m3 = gauss_integrate(profiles, a, b, |s| {
                let (ti, to) = (pi.angle(s), po.angle(s));
                let ci = rot_z(ti);
                let w = ez * pi.rate(s) + ci.transpose() * uo * po.rate(s);
                let v = c_g_f(outer_axis, ti, to) * delta_k * w;
                // Carried as the first column of a matrix to share the integrator.
                Matrix3::from_columns(&[v, Vector3::zeros(), Vector3::zeros()])
            });
            acc += m3.column(0);
        }
    }
    Ok(acc / t)
}

#[cfg(test)]
mod tests;
