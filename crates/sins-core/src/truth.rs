//! Truth generation: the vehicle's attitude, velocity and position, and the exact body-frame
//! angular and velocity increments of every IMU interval.
//!
//! The motion is the ODE of [`crate::trajectory`]: Euler angles driven by the segment's rates,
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

use crate::attitude::{Euler, EulerTrig};
use crate::earth::{LatTrig, Position};
use crate::frames::{Rot, Vec3, B, N};
use crate::math::{tan, SinCosNear, G0};
use crate::trajectory::{Segment, Trajectory};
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
    #[inline]
    fn add(&self, d: &Deriv, k: f64) -> Kin {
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

/// Time derivative of [`Kin`] plus the integrands of the increments.
#[derive(Clone, Copy, Debug)]
struct Deriv {
    roll: f64,
    pitch: f64,
    heading: f64,
    speed: f64,
    lat: f64,
    lon: f64,
    h: f64,
    omega_ib_b: Vector3<f64>,
    f_b: Vector3<f64>,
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
    #[inline]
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
                let w = 0.5 * (1.0 + crate::math::sin(core::f64::consts::PI * u));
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

/// What [`eval`] can reuse between calls: the attitude trig of the last Euler angles (the
/// two mid-step RK4 stages often share them), the Euler angles' sines and cosines tracked
/// from stage to stage (each moves by at most its rate times an interval between calls),
/// and the latitude's trig reference.
#[derive(Clone, Debug)]
struct EvalCache {
    euler: Option<(Euler, EulerTrig, Rot<B, N>)>,
    near: [SinCosNear; 3],
    lat: LatTrig,
}

impl EvalCache {
    #[inline]
    fn attitude(&mut self, e: &Euler) -> (EulerTrig, Rot<B, N>) {
        if let Some((last, trig, c)) = &self.euler {
            if last == e {
                return (*trig, *c);
            }
        }
        let trig = self.trig(e);
        let c = trig.c_b_n();
        self.euler = Some((*e, trig, c));
        (trig, c)
    }

    /// The trig of the state an interval ends in: the last stage's when the attitude did not
    /// move (a straight leg), else tracked.
    #[inline]
    fn end_trig(&mut self, e: &Euler) -> EulerTrig {
        match &self.euler {
            Some((last, trig, _)) if last == e => *trig,
            _ => self.trig(e),
        }
    }

    /// The sines and cosines of roll, pitch and heading, from the trackers (within 2 ulp of
    /// `e.trig()`, see [`SinCosNear`]).
    #[inline]
    fn trig(&mut self, e: &Euler) -> EulerTrig {
        let [r, p, h] = &mut self.near;
        let (sr, cr) = r.sin_cos(e.roll);
        let (sp, cp) = p.sin_cos(e.pitch);
        let (sh, ch) = h.sin_cos(e.heading);
        EulerTrig {
            sr,
            cr,
            sp,
            cp,
            sh,
            ch,
        }
    }
}

/// Evaluates the motion ODE at time `t`.
#[inline]
fn eval(piece: &Piece, t: f64, y: &Kin, cache: &mut EvalCache) -> Deriv {
    let r = piece.rates(t, y);
    let euler = Euler::new(y.roll, y.pitch, y.heading);
    let (trig, c) = cache.attitude(&euler);
    let omega_nb_b = trig.omega_nb_b(r.roll, r.pitch, r.heading);
    // v^n = s · C e_y; v̇^n = ṡ C e_y + s C (ω_nb^b × e_y).
    let fwd_n = trig.forward_n().raw();
    let v_n = Vec3::<N>::from_raw(fwd_n * y.speed);
    let w = omega_nb_b.raw();
    // ω × e_y = [−ω_z, 0, ω_x]
    let turn_b = Vector3::new(-w.z, 0.0, w.x);
    let vdot_n = fwd_n * r.accel + c.matrix() * turn_b * y.speed;
    let pos = Position {
        lat: y.lat,
        lon: y.lon,
        height: y.h,
    };
    let earth = cache.lat.earth(&pos, &v_n);
    let (dlat, dlon, dh) = earth.position_rate(&v_n);
    let omega_in_n = earth.omega_in_n().raw();
    let cor = (earth.omega_ie_n.raw() * 2.0 + earth.omega_en_n.raw()).cross(&v_n.raw());
    let f_n = vdot_n + cor - earth.g_n.raw();
    let ct = c.matrix().transpose();
    Deriv {
        roll: r.roll,
        pitch: r.pitch,
        heading: r.heading,
        speed: r.accel,
        lat: dlat,
        lon: dlon,
        h: dh,
        omega_ib_b: w + ct * omega_in_n,
        f_b: ct * f_n,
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
    /// A vehicle at rest has the same interval every time.
    static_cache: Option<TruthInterval>,
    cache: EvalCache,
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
            static_cache: None,
            cache: EvalCache {
                euler: None,
                near: [SinCosNear::new(); 3],
                lat: LatTrig::new(s.position.lat),
            },
        }
    }

    /// The IMU interval, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The current true state (at the end of the last interval, or the start).
    pub fn state(&self) -> TruthState {
        let y = &self.y;
        let trig = Euler::new(y.roll, y.pitch, y.heading).trig();
        self.state_of(self.k as f64 * self.dt, y, &trig)
    }

    /// The state at `t` of ODE state `y`, whose Euler angles have the sines and cosines
    /// `trig` (of the angles as integrated; the reported ones are normalised).
    fn state_of(&self, t: f64, y: &Kin, trig: &EulerTrig) -> TruthState {
        let euler = Euler::new(y.roll, y.pitch, y.heading).normalized();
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

    /// The piece in force just after `t` and its end time, advancing `self.piece`.
    #[inline]
    fn piece_at(&mut self, t: f64) -> (Piece, f64) {
        while self.piece + 1 < self.pieces.len() && t >= self.pieces[self.piece].0 - 1e-9 {
            self.piece += 1;
        }
        let (end, p) = self.pieces[self.piece];
        (p, end)
    }

    /// Integrates the next IMU interval and returns it.
    pub fn next_interval(&mut self) -> TruthInterval {
        let t0 = self.k as f64 * self.dt;
        let t1 = (self.k + 1) as f64 * self.dt;
        self.k += 1;
        let (piece0, end0) = self.piece_at(t0);
        let at_rest = piece0.keeps_rest(&self.y) && end0 >= t1;
        if at_rest {
            if let Some(mut c) = self.static_cache {
                c.t_start = t0;
                c.end.t = t1;
                return c;
            }
        } else {
            self.static_cache = None;
        }

        let mut theta = Vector3::zeros();
        let mut vel = Vector3::zeros();
        let mut omega_nodes = [Vector3::zeros(); 3];
        let mut f_nodes = [Vector3::zeros(); 3];
        let tm = 0.5 * (t0 + t1);
        let mut ta = t0;
        let mut first = true;
        while ta < t1 - 1e-12 {
            let (piece, end) = self.piece_at(ta);
            let tb = if end < t1 - 1e-9 { end } else { t1 };
            let h = tb - ta;
            let y = self.y;
            let c = &mut self.cache;
            let k1 = eval(&piece, ta, &y, c);
            let k2 = eval(&piece, ta + 0.5 * h, &y.add(&k1, 0.5 * h), c);
            let k3 = eval(&piece, ta + 0.5 * h, &y.add(&k2, 0.5 * h), c);
            let k4 = eval(&piece, tb, &y.add(&k3, h), c);
            let w = h / 6.0;
            let rk = |a: f64, b: f64, c: f64, d: f64| w * (a + 2.0 * b + 2.0 * c + d);
            self.y = Kin {
                roll: y.roll + rk(k1.roll, k2.roll, k3.roll, k4.roll),
                pitch: y.pitch + rk(k1.pitch, k2.pitch, k3.pitch, k4.pitch),
                heading: y.heading + rk(k1.heading, k2.heading, k3.heading, k4.heading),
                speed: y.speed + rk(k1.speed, k2.speed, k3.speed, k4.speed),
                lat: y.lat + rk(k1.lat, k2.lat, k3.lat, k4.lat),
                lon: y.lon + rk(k1.lon, k2.lon, k3.lon, k4.lon),
                h: y.h + rk(k1.h, k2.h, k3.h, k4.h),
            };
            theta += (k1.omega_ib_b + (k2.omega_ib_b + k3.omega_ib_b) * 2.0 + k4.omega_ib_b) * w;
            vel += (k1.f_b + (k2.f_b + k3.f_b) * 2.0 + k4.f_b) * w;
            if first {
                omega_nodes[0] = k1.omega_ib_b;
                f_nodes[0] = k1.f_b;
                first = false;
            }
            if ta <= tm + 1e-12 && tb >= tm - 1e-12 {
                if (h - (t1 - t0)).abs() < 1e-12 {
                    // One sub-step over the whole interval: its mid stages are the mid node.
                    omega_nodes[1] = (k2.omega_ib_b + k3.omega_ib_b) * 0.5;
                    f_nodes[1] = (k2.f_b + k3.f_b) * 0.5;
                } else {
                    // Interpolate linearly within the sub-step that contains the middle.
                    let u = if h > 0.0 { (tm - ta) / h } else { 0.0 };
                    omega_nodes[1] = k1.omega_ib_b * (1.0 - u) + k4.omega_ib_b * u;
                    f_nodes[1] = k1.f_b * (1.0 - u) + k4.f_b * u;
                }
            }
            omega_nodes[2] = k4.omega_ib_b;
            f_nodes[2] = k4.f_b;
            ta = tb;
        }
        let y = self.y;
        let end_trig = self.cache.end_trig(&Euler::new(y.roll, y.pitch, y.heading));
        let out = TruthInterval {
            t_start: t0,
            end: self.state_of(t1, &self.y, &end_trig),
            delta_theta_b: Vec3::from_raw(theta),
            delta_v_b: Vec3::from_raw(vel),
            omega_ib_b: omega_nodes.map(Vec3::from_raw),
            f_b: f_nodes.map(Vec3::from_raw),
        };
        if at_rest {
            self.static_cache = Some(out);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::earth::EarthState;
    use crate::math::DEG;
    use crate::trajectory::StartState;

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
        let w = crate::earth::OMEGA_IE;
        let l = 20.0 * DEG;
        let expect = Vector3::new(0.0, w * l.cos(), w * l.sin()) * 0.02;
        assert!((iv.delta_theta_b.raw() - expect).norm() < 1e-20);
        let gam = crate::earth::gravity(l, 500.0);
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
