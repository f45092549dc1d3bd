//! Truth generation: the vehicle's attitude, velocity and position, and the exact body-frame
//! angular and velocity increments of every IMU interval.
//!
//! The motion is the ODE of [`crate::truth::trajectory`]: Euler angles driven by the segment's rates,
//! speed by its along-track acceleration, v^n = speed · C_b^n · [0, 1, 0]ᵀ, and geodetic
//! position by v^n. The state is augmented with the increments
//!
//! Δθ = ∫ ω_ib^b dt,  ω_ib^b = ω_nb^b + C_n^b (ω_ie^n + ω_en^n),
//! Δv = ∫ f^b dt,     f^b = C_n^b (v̇^n + (2 ω_ie^n + ω_en^n) × v^n − g^n),
//!
//! and the whole system is integrated with the classical fourth-order Runge-Kutta method,
//! with sub-steps split wherever the commands change form (see [`TRANSITION_S`] for how the
//! rates pass from one segment to the next). (RK4 applied to a pure quadrature is Simpson's rule, so Δθ and Δv are the Simpson
//! integrals of the exact rate and specific force.) Its local error is O(h⁵): at 50 Hz and
//! the rates of an aircraft it is below 1e-15 rad per interval, negligible against the
//! mechanization's. The increments are integrated, never differenced from Euler angles, so
//! ideal sensors navigate back onto this truth.

pub mod motion_def;
pub mod trajectory;

use crate::model::attitude::{Euler, EulerTrig};
use crate::model::earth::{EarthState, Position};
use crate::model::frames::{Vec3, B, N};
use crate::model::math::{tan, Near, G0};
use crate::truth::trajectory::{Segment, Trajectory};
use alloc::vec::Vec;
use nalgebra::Vector3;

/// The true navigation state at one instant (C_b^n is `euler.to_c_b_n()`).
#[derive(Clone, Copy, Debug)]
pub struct TruthState {
    /// Time since the start, s.
    pub t: f64,
    /// Attitude as roll, pitch, heading (rad; roll in (−π, π], heading in [0, 2π)).
    pub euler: Euler,
    /// Velocity in n (ENU), m/s.
    pub v_n: Vec3<N>,
    /// Geodetic position.
    pub pos: Position,
}

/// The truth over one IMU interval (t − T, t].
#[derive(Clone, Copy, Debug)]
pub struct TruthInterval {
    /// The time at the start of the interval, s: the previous interval's `end.t`, the same
    /// float. What is evaluated at both ends of every interval (the table angles, the encoder
    /// readings) must take it rather than `end.t − T`: k·T and (k+1)·T − T differ in their last
    /// bit, and table angles that do not telescope from one interval to the next leave the
    /// integrated sensor frame a random walk of ulp(Ωt) per interval behind its encoders (a
    /// heading drift of 4e-5° in a day at 50 Hz and 6 °/s, when the end time was used).
    pub t_start: f64,
    /// The state at the end of the interval.
    pub end: TruthState,
    /// Δθ = ∫ ω_ib^b dt over the interval, rad, in b.
    pub delta_theta_b: Vec3<B>,
    /// Δv = ∫ f^b dt over the interval, m/s, in b.
    pub delta_v_b: Vec3<B>,
    /// ω_ib^b at the start, middle and end of the interval, rad/s (Simpson nodes, for
    /// carrying the increments into a frame that turns against b during the interval).
    pub omega_ib_b: [Vec3<B>; 3],
    /// f^b at the start, middle and end of the interval, m/s².
    pub f_b: [Vec3<B>; 3],
}

/// The ODE state: Euler angles, speed, position.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Kin {
    roll: f64,
    pitch: f64,
    heading: f64,
    speed: f64,
    lat: f64,
    lon: f64,
    h: f64,
}

impl Kin {
    /// `self + k·d` for a rate `d` of the state.
    #[inline]
    fn add(&self, d: &Kin, k: f64) -> Kin {
        Kin {
            roll: self.roll + k * d.roll,
            pitch: self.pitch + k * d.pitch,
            heading: self.heading + k * d.heading,
            speed: self.speed + k * d.speed,
            lat: self.lat + k * d.lat,
            lon: self.lon + k * d.lon,
            h: self.h + k * d.h,
        }
    }
}

/// Time derivative of [`Kin`] plus the integrands of the increments (plain arrays: see
/// [`eval`]).
#[derive(Clone, Copy, Debug)]
struct Deriv {
    /// d/dt of each state component.
    kin: Kin,
    omega_ib_b: [f64; 3],
    f_b: [f64; 3],
}

/// Duration of the smooth transition between the rates of consecutive segments, s.
///
/// A real vehicle cannot step its angular rate; a step also breaks the two-sample coning
/// correction (which takes the previous interval as representative), leaving an attitude
/// error of about (1/12)·|Δω|·T·|ω|·T per step. The rates therefore change from one segment's
/// to the next along a raised sine, S(u) = ½(1 + sin πu) for u ∈ [−½, ½], centred on the
/// boundary. S − ½ is odd, so every angle and speed reached at the end of a transition is
/// exactly what the piecewise-constant commands give: "roll to 30° at 5°/s" still ends at 30°.
/// The width is this value, or half the shorter of the two segments if that is less.
pub const TRANSITION_S: f64 = 0.5;

/// Constant commands of a segment (or of the final hold).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Command {
    roll_rate: f64,
    pitch_rate: f64,
    heading_rate: f64,
    accel: f64,
    coordinated: bool,
}

impl From<&Segment> for Command {
    fn from(s: &Segment) -> Self {
        Command {
            roll_rate: s.roll_rate_rps,
            pitch_rate: s.pitch_rate_rps,
            heading_rate: s.heading_rate_rps,
            accel: s.accel_mps2,
            coordinated: s.coordinated_turn,
        }
    }
}

impl Command {
    /// Whether the attitude cannot change under this command (so C_b^n can be cached).
    fn attitude_frozen(&self, roll: f64) -> bool {
        self.roll_rate == 0.0
            && self.pitch_rate == 0.0
            && if self.coordinated {
                roll == 0.0
            } else {
                self.heading_rate == 0.0
            }
    }

    /// The heading rate this command gives in state `y`, rad/s.
    #[inline]
    fn heading_rate_at(&self, y: &Kin) -> f64 {
        if self.coordinated {
            // Coordinated turn: the lift's horizontal component supplies the centripetal
            // force. Standard gravity is used so that the command does not depend on position.
            if y.speed > 0.0 {
                G0 * tan(y.roll) / y.speed
            } else {
                0.0
            }
        } else {
            self.heading_rate
        }
    }
}

/// The commands on one stretch of time, smooth within it.
#[derive(Clone, Copy, Debug)]
enum Piece {
    /// One segment's constant commands.
    Constant(Command),
    /// The transition from one segment's commands to the next, centred on `t_mid`.
    Blend {
        from: Command,
        to: Command,
        t_mid: f64,
        width: f64,
    },
}

/// Rates in force: (roll, pitch, heading, along-track acceleration), SI.
#[derive(Clone, Copy, Debug)]
struct Rates {
    roll: f64,
    pitch: f64,
    heading: f64,
    accel: f64,
}

impl Piece {
    /// The rates when they depend on neither time nor state (a constant command without a
    /// coordinated turn, the common case): the sub-step computes them once for its stages.
    #[inline]
    fn fixed_rates(&self) -> Option<Rates> {
        match self {
            Piece::Constant(c) if !c.coordinated => Some(Rates {
                roll: c.roll_rate,
                pitch: c.pitch_rate,
                heading: c.heading_rate,
                accel: c.accel,
            }),
            _ => None,
        }
    }

    /// The rates at time `t` in state `y` (out of line: the stages of most sub-steps take
    /// [`Self::fixed_rates`]).
    #[inline(never)]
    fn rates(&self, t: f64, y: &Kin) -> Rates {
        match self {
            Piece::Constant(c) => Rates {
                roll: c.roll_rate,
                pitch: c.pitch_rate,
                heading: c.heading_rate_at(y),
                accel: c.accel,
            },
            Piece::Blend {
                from,
                to,
                t_mid,
                width,
            } => {
                let u = ((t - t_mid) / width).clamp(-0.5, 0.5);
                let w = 0.5 * (1.0 + crate::model::math::sin(core::f64::consts::PI * u));
                let mix = |a: f64, b: f64| a + (b - a) * w;
                Rates {
                    roll: mix(from.roll_rate, to.roll_rate),
                    pitch: mix(from.pitch_rate, to.pitch_rate),
                    heading: mix(from.heading_rate_at(y), to.heading_rate_at(y)),
                    accel: mix(from.accel, to.accel),
                }
            }
        }
    }

    /// Whether a vehicle at rest stays at rest on this piece.
    fn keeps_rest(&self, y: &Kin) -> bool {
        match self {
            Piece::Constant(c) => y.speed == 0.0 && c.accel == 0.0 && c.attitude_frozen(y.roll),
            Piece::Blend { .. } => false,
        }
    }
}

/// What [`eval`] needs of one set of Euler angles: their sines and cosines and C_b^n.
#[derive(Clone, Copy, Debug)]
struct Attitude {
    trig: EulerTrig,
    /// C_b^n by rows (`EulerTrig::c_b_n`'s entries).
    c: [[f64; 3]; 3],
}

impl Attitude {
    #[inline]
    fn of(trig: &EulerTrig) -> Self {
        let c = trig.c_b_n();
        let m = c.matrix();
        Self {
            trig: *trig,
            c: core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)])),
        }
    }
}

/// The attitude of the last Euler angles [`eval`] saw (the two mid-step RK4 stages often
/// share them, every stage does on a straight leg, and the end of an interval is the next
/// one's first stage).
#[derive(Clone, Debug)]
struct AttitudeCache {
    /// Roll, pitch, heading that `att` is of; NaN (equal to nothing) before the first call.
    angles: [f64; 3],
    att: Attitude,
}

impl AttitudeCache {
    fn new() -> Self {
        Self {
            angles: [f64::NAN; 3],
            att: Attitude::of(&Euler::new(0.0, 0.0, 0.0).trig()),
        }
    }

    /// The attitude at the Euler angles of `y`.
    #[inline(always)]
    fn get(&mut self, y: &Kin) -> &Attitude {
        let angles = [y.roll, y.pitch, y.heading];
        // Element by element: the array comparison went through a slice loop.
        let [a, b, c] = self.angles;
        if !(angles[0] == a && angles[1] == b && angles[2] == c) {
            self.refresh(angles);
        }
        &self.att
    }

    /// Recomputes the attitude for `angles`. Out of line, to keep the hit path short.
    #[inline(never)]
    fn refresh(&mut self, [roll, pitch, heading]: [f64; 3]) {
        self.att = Attitude::of(&Euler::new(roll, pitch, heading).trig());
        self.angles = [roll, pitch, heading];
    }
}

/// What [`eval`] can reuse between calls: the attitude and the latitude's trig anchor.
#[derive(Clone, Debug)]
struct EvalCache {
    att: AttitudeCache,
    lat: Near,
}

/// Evaluates the motion ODE in state `y` under rates `r`. With `FROZEN` (a straight leg,
/// see [`rk4`]) the attitude is the cached one and ω_nb^b = 0.
///
/// The specific force is taken in b directly, which needs one product with C_n^b where the
/// form of the module doc needs three (C_b^n for v̇^n, C_n^b for ω_in^n and for f^n). With
/// v^n = s C e_y (s the speed) and C orthonormal, C_n^b v̇^n = ṡ e_y + s ω_nb^b × e_y and
/// C_n^b ((ω_ie^n + ω_in^n) × v^n) = s (C_n^b (ω_ie^n + ω_in^n)) × e_y, so
///
/// f^b = ṡ e_y + s (ω_ib^b + C_n^b ω_ie^n) × e_y + γ C_n^b e_z,
///
/// with ω_ib^b = ω_nb^b + C_n^b ω_in^n (the gyro integrand, computed anyway), C_n^b e_z the
/// last row of C_b^n and u × e_y = [−u_z, 0, u_x]. This is the module doc's f^b regrouped,
/// not a different model: the two differ by the rounding of each and by C's departure from
/// orthonormality, a few ulp of the largest term (γ or s·|ω|; up to 8·EPS·|f^b| over the
/// `air` scenario, where a pull-down at 180 m/s leaves |f^b| ≈ 2 m/s² of terms near 10 m/s²;
/// the test `specific_force_in_b_is_the_definitions` bounds it). ω_ib^b is summed exactly
/// as before. The arithmetic is written out on plain f64 and inlined into the RK step:
/// through nalgebra's generic operators, with the three products, one call took
/// 320 instructions and an interval 1825 (callgrind, chain bench `air`); see [`rk4`].
#[inline(always)]
fn eval<const FROZEN: bool>(r: &Rates, y: &Kin, cache: &mut EvalCache) -> Deriv {
    // By reference: a copy of the 15 values cost 24 instructions per call.
    let Attitude { trig, c } = if FROZEN {
        &cache.att.att
    } else {
        cache.att.get(y)
    };
    let w_nb = if FROZEN {
        [0.0; 3]
    } else {
        let w = trig.omega_nb_b(r.roll, r.pitch, r.heading).raw();
        [w.x, w.y, w.z]
    };
    let s = y.speed;
    // v^n = s · C e_y, the products of `EulerTrig::forward_n`.
    let v_n = Vec3::<N>::new(c[0][1] * s, c[1][1] * s, c[2][1] * s);
    let pos = Position {
        lat: y.lat,
        lon: y.lon,
        height: y.h,
    };
    let earth = EarthState::near(&pos, &v_n, &mut cache.lat);
    let (dlat, dlon, dh) = earth.position_rate(&v_n);
    let w_in = earth.omega_in_n().raw();
    // (C_n^b x)ᵢ = Σₖ C[k][i] xₖ, summed in the order of nalgebra's product.
    let ct = |x: [f64; 3], i: usize| c[0][i] * x[0] + c[1][i] * x[1] + c[2][i] * x[2];
    let w_in = [w_in.x, w_in.y, w_in.z];
    // (A straight leg adds no ω_nb^b: x + 0 = x.)
    let w_ib: [f64; 3] = core::array::from_fn(|i| {
        if FROZEN {
            ct(w_in, i)
        } else {
            w_nb[i] + ct(w_in, i)
        }
    });
    // C_n^b ω_ie^n, x and z (ω_ie^n = [0, ω cos L, ω sin L]).
    let (ie_y, ie_z) = (earth.omega_ie_n.y(), earth.omega_ie_n.z());
    let ie_x_b = c[1][0] * ie_y + c[2][0] * ie_z;
    let ie_z_b = c[1][2] * ie_y + c[2][2] * ie_z;
    let gamma = -earth.g_n.z();
    Deriv {
        kin: Kin {
            roll: r.roll,
            pitch: r.pitch,
            heading: r.heading,
            speed: r.accel,
            lat: dlat,
            lon: dlon,
            h: dh,
        },
        omega_ib_b: w_ib,
        f_b: [
            gamma * c[2][0] - s * (w_ib[2] + ie_z_b),
            r.accel + gamma * c[2][1],
            gamma * c[2][2] + s * (w_ib[0] + ie_x_b),
        ],
    }
}

/// One RK4 sub-step: the state at its end, its increments and the integrands at its nodes.
struct Step {
    y: Kin,
    /// This sub-step's Δθ and Δv (the Simpson sums times h/6).
    theta: [f64; 3],
    vel: [f64; 3],
    /// ω_ib^b and f^b at the first stage, the mean of the two mid stages, the last stage.
    omega: [[f64; 3]; 3],
    f: [[f64; 3]; 3],
}

/// The classical RK4 step from `y` at `ta` to `tb` on `piece` (`fixed`: its
/// [`Piece::fixed_rates`]). With `FROZEN` (fixed rates, all three angular ones zero) the
/// attitude is that of `y` at every stage, and ω_nb^b = 0.
///
/// Each stage's derivative is added into the RK sums as soon as it is known, in the order
/// and grouping of w·(k₁ + 2k₂ + 2k₃ + k₄) for the state and w·(k₁ + (k₂ + k₃)·2 + k₄) for
/// the increments, so the sums have the bits of the four-term expressions while fewer
/// values stay live across the stages.
///
/// Everything of a stage is inlined here, the rare paths (rates of blends and coordinated
/// turns, attitude and latitude re-anchoring) out of line. Per interval (callgrind, chain
/// bench `air`, straight legs 93 % of the hour): [`eval`] called, with its arguments and
/// 13 results through memory, 1577 instructions; inlined, 1426; with the running sums and
/// the straight-leg form, 1160. Inlining `eval` while the rare paths were still in it had
/// cost more than the call (register spills).
#[inline(always)]
fn rk4<const FROZEN: bool>(
    piece: &Piece,
    fixed: Option<Rates>,
    ta: f64,
    tb: f64,
    y: &Kin,
    cache: &mut EvalCache,
) -> Step {
    let h = tb - ta;
    if FROZEN {
        cache.att.get(y);
    }
    let mut stage = |t: f64, y: &Kin| {
        let r = match fixed {
            Some(r) => r,
            None => piece.rates(t, y),
        };
        eval::<FROZEN>(&r, y, cache)
    };
    let add3 = |a: [f64; 3], b: [f64; 3]| -> [f64; 3] { core::array::from_fn(|i| a[i] + b[i]) };
    let k1 = stage(ta, y);
    let mut sum = k1.kin;
    let (w1, f1) = (k1.omega_ib_b, k1.f_b);
    let k2 = stage(ta + 0.5 * h, &y.add(&k1.kin, 0.5 * h));
    sum = sum.add(&k2.kin, 2.0);
    let k3 = stage(ta + 0.5 * h, &y.add(&k2.kin, 0.5 * h));
    sum = sum.add(&k3.kin, 2.0);
    let (w23, f23) = (add3(k2.omega_ib_b, k3.omega_ib_b), add3(k2.f_b, k3.f_b));
    let k4 = stage(tb, &y.add(&k3.kin, h));
    // a + 1·d = a + d exactly.
    sum = sum.add(&k4.kin, 1.0);
    let w = h / 6.0;
    let simpson = |a: [f64; 3], bc: [f64; 3], d: [f64; 3]| -> [f64; 3] {
        core::array::from_fn(|i| (a[i] + bc[i] * 2.0 + d[i]) * w)
    };
    let half = |v: [f64; 3]| -> [f64; 3] { core::array::from_fn(|i| v[i] * 0.5) };
    Step {
        y: y.add(&sum, w),
        theta: simpson(w1, w23, k4.omega_ib_b),
        vel: simpson(f1, f23, k4.f_b),
        omega: [w1, half(w23), k4.omega_ib_b],
        f: [f1, half(f23), k4.f_b],
    }
}

/// The command timeline: pieces with their end times, the last one unbounded.
fn timeline(segments: &[Segment]) -> Vec<(f64, Piece)> {
    let n = segments.len();
    let cmds: Vec<Command> = segments.iter().map(Command::from).collect();
    let cmd = |i: usize| cmds.get(i).copied().unwrap_or_default();
    let dur = |i: usize| segments.get(i).map_or(f64::INFINITY, |s| s.duration_s);
    let mut out = Vec::with_capacity(2 * n + 1);
    let mut t_start = 0.0; // start of the current constant stretch
    let mut t_boundary = 0.0;
    for i in 0..n {
        t_boundary += dur(i);
        let (a, b) = (cmd(i), cmd(i + 1));
        let width = if a == b {
            0.0
        } else {
            TRANSITION_S.min(0.5 * dur(i)).min(0.5 * dur(i + 1))
        };
        let lo = t_boundary - 0.5 * width;
        if lo > t_start {
            out.push((lo, Piece::Constant(a)));
        }
        if width > 0.0 {
            out.push((
                t_boundary + 0.5 * width,
                Piece::Blend {
                    from: a,
                    to: b,
                    t_mid: t_boundary,
                    width,
                },
            ));
        }
        t_start = t_boundary + 0.5 * width;
    }
    out.push((f64::INFINITY, Piece::Constant(cmd(n))));
    out
}

/// Streams the truth of a trajectory, one IMU interval at a time.
///
/// Memory is constant: the generator holds only the current state and the (small) command
/// timeline.
#[derive(Clone, Debug)]
pub struct TruthGenerator {
    /// Pieces of the command timeline with their end times.
    pieces: Vec<(f64, Piece)>,
    piece: usize,
    dt: f64,
    k: u64,
    y: Kin,
    /// The last interval [`Self::advance`] returned, and whether it is a vehicle at rest's,
    /// which has the same interval every time (only its times are then updated).
    interval: TruthInterval,
    at_rest: bool,
    cache: EvalCache,
    /// The last end state's Euler angles as integrated and normalised (NaN: none yet).
    end_euler: ([f64; 3], Euler),
}

impl TruthGenerator {
    /// A generator for `traj` with IMU interval `dt_s`.
    pub fn new(traj: &Trajectory, dt_s: f64) -> Self {
        let s = &traj.start;
        Self {
            pieces: timeline(&traj.segments),
            piece: 0,
            dt: dt_s,
            k: 0,
            y: Kin {
                roll: s.attitude.roll,
                pitch: s.attitude.pitch,
                heading: s.attitude.heading,
                speed: s.speed_mps,
                lat: s.position.lat,
                lon: s.position.lon,
                h: s.position.height,
            },
            // Never returned: `at_rest` is false, so the first interval is integrated.
            interval: TruthInterval {
                t_start: 0.0,
                end: TruthState {
                    t: 0.0,
                    euler: Euler::new(0.0, 0.0, 0.0),
                    v_n: Vec3::zeros(),
                    pos: Position {
                        lat: 0.0,
                        lon: 0.0,
                        height: 0.0,
                    },
                },
                delta_theta_b: Vec3::zeros(),
                delta_v_b: Vec3::zeros(),
                omega_ib_b: [Vec3::zeros(); 3],
                f_b: [Vec3::zeros(); 3],
            },
            at_rest: false,
            cache: EvalCache {
                att: AttitudeCache::new(),
                lat: Near::new(),
            },
            end_euler: ([f64::NAN; 3], Euler::new(0.0, 0.0, 0.0)),
        }
    }

    /// The current true state (at the end of the last interval, or the start).
    pub fn state(&self) -> TruthState {
        let y = &self.y;
        let e = Euler::new(y.roll, y.pitch, y.heading);
        Self::state_of(self.k as f64 * self.dt, y, &e.trig(), e.normalized())
    }

    /// The state at `t` of ODE state `y`, whose Euler angles have the sines and cosines
    /// `trig` (of the angles as integrated) and the normalised form `euler` (reported).
    fn state_of(t: f64, y: &Kin, trig: &EulerTrig, euler: Euler) -> TruthState {
        let v_n = trig.forward_n() * y.speed;
        TruthState {
            t,
            euler,
            v_n,
            pos: Position {
                lat: y.lat,
                lon: y.lon,
                height: y.h,
            },
        }
    }

    /// The normalised Euler angles of `y`, kept while the angles do not change (a straight
    /// leg): normalising a heading beyond 3 rad takes a floor, a library call on baseline
    /// x86-64.
    #[inline]
    fn normalized_euler(&mut self, y: &Kin) -> Euler {
        let (last, euler) = &self.end_euler;
        if y.roll == last[0] && y.pitch == last[1] && y.heading == last[2] {
            return *euler;
        }
        let euler = Euler::new(y.roll, y.pitch, y.heading).normalized();
        self.end_euler = ([y.roll, y.pitch, y.heading], euler);
        euler
    }

    /// Advances `self.piece` to the piece in force just after `t`.
    #[inline]
    fn advance_piece(&mut self, t: f64) {
        while self.piece + 1 < self.pieces.len() && t >= self.pieces[self.piece].0 - 1e-9 {
            self.piece += 1;
        }
    }

    /// Integrates the next IMU interval and returns it.
    pub fn next_interval(&mut self) -> TruthInterval {
        *self.advance()
    }

    /// As [`Self::next_interval`], returning the generator's own copy of the interval: a
    /// vehicle at rest then gets its cached interval with the new times, without a copy of
    /// its 36 numbers per interval (what the drivers' hot loop calls).
    #[inline]
    pub fn advance(&mut self) -> &TruthInterval {
        let t0 = self.k as f64 * self.dt;
        let t1 = (self.k + 1) as f64 * self.dt;
        self.k += 1;
        self.advance_piece(t0);
        let (end0, piece0) = &self.pieces[self.piece];
        let at_rest = piece0.keeps_rest(&self.y) && *end0 >= t1;
        if at_rest && self.at_rest {
            self.interval.t_start = t0;
            self.interval.end.t = t1;
        } else {
            self.at_rest = at_rest;
            self.integrate(t0, t1);
        }
        &self.interval
    }

    /// Integrates the interval (t0, t1] from the current state into `self.interval`. Out of
    /// line, so that the cached interval of a vehicle at rest is returned without this
    /// function's frame (146 instructions per interval inline, 134 so).
    #[inline(never)]
    fn integrate(&mut self, t0: f64, t1: f64) {
        // Plain arrays, as in `eval`.
        let mut theta = [0.0; 3];
        let mut vel = [0.0; 3];
        let mut omega_nodes = [[0.0; 3]; 3];
        let mut f_nodes = [[0.0; 3]; 3];
        let tm = 0.5 * (t0 + t1);
        let mut ta = t0;
        let mut first = true;
        let mut frozen = false;
        while ta < t1 - 1e-12 {
            self.advance_piece(ta);
            let (end, piece) = &self.pieces[self.piece];
            let tb = if *end < t1 - 1e-9 { *end } else { t1 };
            let h = tb - ta;
            let y = self.y;
            let fixed = piece.fixed_rates();
            // A straight leg: every stage has the attitude of `y` (its angles plus h·0).
            frozen = fixed.is_some_and(|r| r.roll == 0.0 && r.pitch == 0.0 && r.heading == 0.0);
            let c = &mut self.cache;
            let step = if frozen {
                rk4::<true>(piece, fixed, ta, tb, &y, c)
            } else {
                rk4::<false>(piece, fixed, ta, tb, &y, c)
            };
            self.y = step.y;
            for i in 0..3 {
                theta[i] += step.theta[i];
                vel[i] += step.vel[i];
            }
            if first {
                omega_nodes[0] = step.omega[0];
                f_nodes[0] = step.f[0];
                first = false;
            }
            if ta <= tm + 1e-12 && tb >= tm - 1e-12 {
                if (h - (t1 - t0)).abs() < 1e-12 {
                    // One sub-step over the whole interval: its mid stages are the mid node.
                    omega_nodes[1] = step.omega[1];
                    f_nodes[1] = step.f[1];
                } else {
                    // Interpolate linearly within the sub-step that contains the middle.
                    let u = if h > 0.0 { (tm - ta) / h } else { 0.0 };
                    let lerp = |a: [f64; 3], b: [f64; 3]| {
                        core::array::from_fn(|i| a[i] * (1.0 - u) + b[i] * u)
                    };
                    omega_nodes[1] = lerp(step.omega[0], step.omega[2]);
                    f_nodes[1] = lerp(step.f[0], step.f[2]);
                }
            }
            omega_nodes[2] = step.omega[2];
            f_nodes[2] = step.f[2];
            ta = tb;
        }
        // The end state's attitude, kept for the next interval's first stage (after a
        // straight leg it is the one the leg's stages used: the angles did not move).
        let y = self.y;
        let end_trig = if frozen {
            self.cache.att.att.trig
        } else {
            self.cache.att.get(&y).trig
        };
        let end_euler = self.normalized_euler(&y);
        let b = |v: [f64; 3]| Vec3::<B>::from_raw(Vector3::from(v));
        // Written in place: the drivers read it by reference ([`Self::advance`]).
        let iv = &mut self.interval;
        iv.t_start = t0;
        iv.end = Self::state_of(t1, &y, &end_trig, end_euler);
        iv.delta_theta_b = b(theta);
        iv.delta_v_b = b(vel);
        iv.omega_ib_b = omega_nodes.map(b);
        iv.f_b = f_nodes.map(b);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::math::DEG;
    use crate::truth::trajectory::StartState;

    fn start(speed: f64) -> StartState {
        StartState {
            position: Position {
                lat: 20.0 * DEG,
                lon: 110.0 * DEG,
                height: 500.0,
            },
            attitude: Euler::new(0.0, 0.0, 0.0),
            speed_mps: speed,
        }
    }

    #[test]
    fn static_truth_is_earth_rate_and_gravity() {
        // At rest, level, heading north: ω_ib^b = [0, ω cos L, ω sin L], f^b = [0, 0, γ].
        let traj = Trajectory {
            start: start(0.0),
            segments: Vec::new(),
        };
        let mut g = TruthGenerator::new(&traj, 0.02);
        let iv = g.next_interval();
        let w = crate::model::earth::OMEGA_IE;
        let l = 20.0 * DEG;
        let expect = Vector3::new(0.0, w * l.cos(), w * l.sin()) * 0.02;
        assert!((iv.delta_theta_b.raw() - expect).norm() < 1e-20);
        let gam = crate::model::earth::gravity(l, 500.0);
        assert!((iv.delta_v_b.raw() - Vector3::new(0.0, 0.0, gam * 0.02)).norm() < 1e-15);
        let iv2 = g.next_interval();
        assert!((iv2.end.t - 0.04).abs() < 1e-15);
    }

    #[test]
    fn straight_line_north_advances_latitude() {
        // 10 m/s north for 100 s: Δlat = ∫ v/(R_M(L)+h) dt; R_M changes by < 1e-6 relative
        // over 1 km, so Δlat = 1000/(R_M+h) to 1e-6 relative.
        let traj = Trajectory {
            start: start(10.0),
            segments: Vec::new(),
        };
        let mut g = TruthGenerator::new(&traj, 0.02);
        for _ in 0..5000 {
            g.next_interval();
        }
        let s = g.state();
        let st = EarthState::new(&start(0.0).position, &Vec3::zeros());
        let expect = 1000.0 / st.r_mh;
        assert!(((s.pos.lat - 20.0 * DEG) - expect).abs() < 1e-6 * expect);
        assert!((s.t - 100.0).abs() < 1e-12);
    }

    #[test]
    fn segment_rates_integrate_to_angles() {
        // Pitch up at 2.5°/s for 4 s (boundary not on an IMU sample: dt = 0.03 s) → 10°.
        let traj = Trajectory {
            start: start(100.0),
            segments: alloc::vec![Segment {
                duration_s: 4.0,
                pitch_rate_rps: 2.5 * DEG,
                ..Default::default()
            }],
        };
        let mut g = TruthGenerator::new(&traj, 0.03);
        for _ in 0..200 {
            g.next_interval();
        }
        let s = g.state();
        // The rate leaves the segment along the raised sine of TRANSITION_S, whose integral
        // is exactly the step's: the end pitch is 10°, up to RK4's (Simpson's) error over the
        // transition, ≤ (w/2880)·h⁴·max|θ⁽⁵⁾| with θ⁽⁵⁾ = r·(π/2w)(π/w)⁴ for w = 0.5 s, h = 0.03 s.
        let (w, h, r): (f64, f64, f64) = (TRANSITION_S, 0.03, 2.5 * DEG);
        let pi = core::f64::consts::PI;
        let bound = w / 2880.0 * h.powi(4) * r * (pi / (2.0 * w)) * (pi / w).powi(4);
        assert!(
            (s.euler.pitch - 10.0 * DEG).abs() < bound,
            "{} vs bound {bound}",
            s.euler.pitch - 10.0 * DEG
        );
    }
}

#[cfg(test)]
mod fast_path_tests {
    use super::*;

    /// A spread of values in [lo, hi] from index `k` (deterministic, no generator needed).
    fn spread(k: usize, salt: f64, lo: f64, hi: f64) -> f64 {
        let u = crate::model::math::sin(k as f64 * 12.9898 + salt * 78.233) * 43758.5453;
        lo + (hi - lo) * (u - libm::floor(u))
    }

    /// [`eval`]'s specific force, taken in b directly, against the module doc's definition
    /// f^b = C_n^b (v̇^n + (2ω_ie^n + ω_en^n) × v^n − g^n) evaluated through nalgebra, over
    /// attitudes, rates, speeds, accelerations, latitudes and heights. The two are the same
    /// quantity: they differ by the rounding of each (about six operations on terms of size
    /// M = γ + |ṡ| + s(|ω_nb| + 2|ω_ie| + |ω_en|), ≤ 3·EPS·M each) and by C's departure from
    /// orthonormality (C is built from sines and cosines rounded once and products rounded
    /// once or twice: |CᵀC − I| ≤ 3·EPS, times M), so |Δf| ≤ 9·EPS·M; 10·EPS·M is asserted.
    /// A sign error in any term (the Coriolis one is 2ω s ≈ 0.02 m/s² at 150 m/s) would be
    /// ten orders of magnitude above it. ω_ib^b, summed as before, must agree to the bit.
    #[test]
    fn specific_force_in_b_is_the_definitions() {
        for k in 0..2000 {
            let y = Kin {
                roll: spread(k, 1.0, -1.5, 1.5),
                pitch: spread(k, 2.0, -1.5, 1.5),
                heading: spread(k, 3.0, -7.0, 7.0),
                speed: spread(k, 4.0, 0.0, 400.0),
                lat: spread(k, 5.0, -1.5, 1.5),
                lon: 1.0,
                h: spread(k, 6.0, -100.0, 12_000.0),
            };
            let r = Rates {
                roll: spread(k, 7.0, -0.5, 0.5),
                pitch: spread(k, 8.0, -0.5, 0.5),
                heading: spread(k, 9.0, -0.5, 0.5),
                accel: spread(k, 10.0, -5.0, 5.0),
            };
            let mut cache = EvalCache {
                att: AttitudeCache::new(),
                lat: Near::new(),
            };
            let d = eval::<false>(&r, &y, &mut cache);
            // The definition, on the same sines and cosines (a fresh tracker anchors at the
            // angle itself, so it returns the library's values).
            let trig = Euler::new(y.roll, y.pitch, y.heading).trig();
            let c = trig.c_b_n();
            let w_nb = trig.omega_nb_b(r.roll, r.pitch, r.heading).raw();
            let fwd = trig.forward_n().raw();
            let v_n = fwd * y.speed;
            let vdot = fwd * r.accel + c.matrix() * Vector3::new(-w_nb.z, 0.0, w_nb.x) * y.speed;
            let pos = Position {
                lat: y.lat,
                lon: y.lon,
                height: y.h,
            };
            let e = EarthState::new(&pos, &Vec3::from_raw(v_n));
            let cor = (e.omega_ie_n.raw() * 2.0 + e.omega_en_n.raw()).cross(&v_n);
            let ct = c.matrix().transpose();
            let f_def = ct * (vdot + cor - e.g_n.raw());
            let w_def = w_nb + ct * e.omega_in_n().raw();
            let m = -e.g_n.z()
                + r.accel.abs()
                + y.speed
                    * (w_nb.norm() + 2.0 * e.omega_ie_n.raw().norm() + e.omega_en_n.raw().norm());
            let df = (Vector3::from(d.f_b) - f_def).norm();
            assert!(
                df <= 10.0 * f64::EPSILON * m,
                "k {k}: |Δf| = {df:e}, M = {m}"
            );
            assert_eq!(Vector3::from(d.omega_ib_b), w_def, "k {k}");
        }
    }

    /// The straight-leg step (attitude read once, ω_nb^b taken as zero) is the general
    /// step's arithmetic without its zero terms: the same bits.
    #[test]
    fn straight_leg_step_is_the_general_one() {
        let piece = Piece::Constant(Command {
            accel: 0.7,
            ..Default::default()
        });
        let fixed = piece.fixed_rates();
        for k in 0..200 {
            let y = Kin {
                roll: spread(k, 1.0, -1.0, 1.0),
                pitch: spread(k, 2.0, -1.0, 1.0),
                heading: spread(k, 3.0, 0.0, 6.3),
                speed: spread(k, 4.0, 0.0, 300.0),
                lat: spread(k, 5.0, -1.4, 1.4),
                lon: 2.0,
                h: spread(k, 6.0, 0.0, 9000.0),
            };
            let new_cache = || EvalCache {
                att: AttitudeCache::new(),
                lat: Near::new(),
            };
            let a = rk4::<true>(&piece, fixed, 1.0, 1.02, &y, &mut new_cache());
            let b = rk4::<false>(&piece, fixed, 1.0, 1.02, &y, &mut new_cache());
            assert_eq!(a.y, b.y);
            assert_eq!(
                (a.theta, a.vel, a.omega, a.f),
                (b.theta, b.vel, b.omega, b.f)
            );
        }
    }
}
