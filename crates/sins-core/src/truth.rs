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
//! with sub-steps split at every segment boundary so that no step straddles a jump in the
//! rates. (RK4 applied to a pure quadrature is Simpson's rule, so Δθ and Δv are the Simpson
//! integrals of the exact rate and specific force.) Its local error is O(h⁵): at 50 Hz and
//! the rates of an aircraft it is below 1e-15 rad per interval, negligible against the
//! mechanization's. The increments are integrated, never differenced from Euler angles, so
//! ideal sensors navigate back onto this truth.

use crate::attitude::Euler;
use crate::earth::{EarthState, Position};
use crate::frames::{Rot, Vec3, B, N};
use crate::math::{tan, G0};
use crate::trajectory::{Segment, Trajectory};
use alloc::vec::Vec;
use nalgebra::Vector3;

/// The true navigation state at one instant.
#[derive(Clone, Copy, Debug)]
pub struct TruthState {
    /// Time since the start, s.
    pub t: f64,
    /// Attitude as roll, pitch, heading (rad).
    pub euler: Euler,
    /// Attitude C_b^n.
    pub c_b_n: Rot<B, N>,
    /// Velocity in n (ENU), m/s.
    pub v_n: Vec3<N>,
    /// Geodetic position.
    pub pos: Position,
}

/// The truth over one IMU interval (t − T, t].
#[derive(Clone, Copy, Debug)]
pub struct TruthInterval {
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

/// Constant commands of the segment in force (or of the final hold).
#[derive(Clone, Copy, Debug, Default)]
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
}

/// Evaluates the motion ODE. `c_cache` holds C_b^n when the attitude is frozen.
#[inline]
fn eval(cmd: &Command, y: &Kin, c_cache: Option<&Rot<B, N>>) -> Deriv {
    let heading_rate = if cmd.coordinated {
        // Coordinated turn: the lift's horizontal component supplies the centripetal force.
        // Standard gravity is used so that the command does not depend on the position.
        if y.speed > 0.0 {
            G0 * tan(y.roll) / y.speed
        } else {
            0.0
        }
    } else {
        cmd.heading_rate
    };
    let euler = Euler::new(y.roll, y.pitch, y.heading);
    let c = match c_cache {
        Some(c) => *c,
        None => euler.to_c_b_n(),
    };
    let omega_nb_b = euler.rates_to_omega_nb_b(cmd.roll_rate, cmd.pitch_rate, heading_rate);
    // v^n = s · C e_y; v̇^n = ṡ C e_y + s C (ω_nb^b × e_y).
    let fwd_n = Vector3::new(c.m[(0, 1)], c.m[(1, 1)], c.m[(2, 1)]);
    let v_n = Vec3::<N>::from_raw(fwd_n * y.speed);
    let w = omega_nb_b.v;
    // ω × e_y = [−ω_z, 0, ω_x]
    let turn_b = Vector3::new(-w.z, 0.0, w.x);
    let vdot_n = fwd_n * cmd.accel + c.m * turn_b * y.speed;
    let pos = Position {
        lat: y.lat,
        lon: y.lon,
        height: y.h,
    };
    let earth = EarthState::new(&pos, &v_n);
    let (dlat, dlon, dh) = earth.position_rate(&v_n);
    let omega_in_n = earth.omega_in_n().v;
    let cor = (earth.omega_ie_n.v * 2.0 + earth.omega_en_n.v).cross(&v_n.v);
    let f_n = vdot_n + cor - earth.g_n.v;
    let ct = c.m.transpose();
    Deriv {
        roll: cmd.roll_rate,
        pitch: cmd.pitch_rate,
        heading: heading_rate,
        speed: cmd.accel,
        lat: dlat,
        lon: dlon,
        h: dh,
        omega_ib_b: w + ct * omega_in_n,
        f_b: ct * f_n,
    }
}

/// Streams the truth of a trajectory, one IMU interval at a time.
///
/// Memory is constant: the generator holds only the current state.
#[derive(Clone, Debug)]
pub struct TruthGenerator {
    commands: Vec<Command>,
    /// End time of each segment, s.
    seg_end: Vec<f64>,
    dt: f64,
    k: u64,
    y: Kin,
    seg: usize,
    /// A static vehicle (no speed, no commands) has the same interval every time.
    static_cache: Option<TruthInterval>,
}

impl TruthGenerator {
    /// A generator for `traj` with IMU interval `dt_s`.
    pub fn new(traj: &Trajectory, dt_s: f64) -> Self {
        let mut seg_end = Vec::with_capacity(traj.segments.len());
        let mut t = 0.0;
        for s in &traj.segments {
            t += s.duration_s;
            seg_end.push(t);
        }
        let s = &traj.start;
        Self {
            commands: traj.segments.iter().map(Command::from).collect(),
            seg_end,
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
            seg: 0,
            static_cache: None,
        }
    }

    /// The IMU interval, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The current true state (at the end of the last interval, or the start).
    pub fn state(&self) -> TruthState {
        self.state_of(self.k as f64 * self.dt, &self.y)
    }

    fn state_of(&self, t: f64, y: &Kin) -> TruthState {
        let euler = Euler::new(y.roll, y.pitch, y.heading);
        let c_b_n = euler.to_c_b_n();
        let v_n = c_b_n * Vec3::<B>::new(0.0, y.speed, 0.0);
        TruthState {
            t,
            euler: Euler::from_c_b_n(&c_b_n),
            c_b_n,
            v_n,
            pos: Position {
                lat: y.lat,
                lon: y.lon,
                height: y.h,
            },
        }
    }

    /// The command in force at time `t` (just after it), advancing `self.seg`.
    #[inline]
    fn command_at(&mut self, t: f64) -> Command {
        while self.seg < self.seg_end.len() && t >= self.seg_end[self.seg] - 1e-9 {
            self.seg += 1;
        }
        self.commands.get(self.seg).copied().unwrap_or_default()
    }

    /// Integrates the next IMU interval and returns it.
    pub fn next_interval(&mut self) -> TruthInterval {
        let t0 = self.k as f64 * self.dt;
        let t1 = (self.k + 1) as f64 * self.dt;
        self.k += 1;
        let cmd0 = self.command_at(t0);
        let at_rest = self.y.speed == 0.0 && cmd0.accel == 0.0 && cmd0.attitude_frozen(self.y.roll);
        let next_boundary = self.seg_end.get(self.seg).copied().unwrap_or(f64::INFINITY);
        if at_rest && next_boundary >= t1 {
            if let Some(mut c) = self.static_cache {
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
            let cmd = self.command_at(ta);
            let boundary = self.seg_end.get(self.seg).copied().unwrap_or(f64::INFINITY);
            let tb = if boundary < t1 - 1e-9 { boundary } else { t1 };
            let h = tb - ta;
            let frozen = cmd.attitude_frozen(self.y.roll);
            let c_fixed = if frozen {
                Some(Euler::new(self.y.roll, self.y.pitch, self.y.heading).to_c_b_n())
            } else {
                None
            };
            let cc = c_fixed.as_ref();
            let y = self.y;
            let k1 = eval(&cmd, &y, cc);
            let k2 = eval(&cmd, &y.add(&k1, 0.5 * h), cc);
            let k3 = eval(&cmd, &y.add(&k2, 0.5 * h), cc);
            let y4 = y.add(&k3, h);
            let k4 = eval(&cmd, &y4, cc);
            let w = h / 6.0;
            self.y = Kin {
                roll: y.roll + w * (k1.roll + 2.0 * k2.roll + 2.0 * k3.roll + k4.roll),
                pitch: y.pitch + w * (k1.pitch + 2.0 * k2.pitch + 2.0 * k3.pitch + k4.pitch),
                heading: y.heading
                    + w * (k1.heading + 2.0 * k2.heading + 2.0 * k3.heading + k4.heading),
                speed: y.speed + w * (k1.speed + 2.0 * k2.speed + 2.0 * k3.speed + k4.speed),
                lat: y.lat + w * (k1.lat + 2.0 * k2.lat + 2.0 * k3.lat + k4.lat),
                lon: y.lon + w * (k1.lon + 2.0 * k2.lon + 2.0 * k3.lon + k4.lon),
                h: y.h + w * (k1.h + 2.0 * k2.h + 2.0 * k3.h + k4.h),
            };
            theta += (k1.omega_ib_b + (k2.omega_ib_b + k3.omega_ib_b) * 2.0 + k4.omega_ib_b) * w;
            vel += (k1.f_b + (k2.f_b + k3.f_b) * 2.0 + k4.f_b) * w;
            if first {
                omega_nodes[0] = k1.omega_ib_b;
                f_nodes[0] = k1.f_b;
                first = false;
            }
            if ta <= tm + 1e-12 && tb >= tm - 1e-12 {
                if (tb - ta - (t1 - t0)).abs() < 1e-12 {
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
        let out = TruthInterval {
            end: self.state_of(t1, &self.y),
            delta_theta_b: Vec3::from_raw(theta),
            delta_v_b: Vec3::from_raw(vel),
            omega_ib_b: omega_nodes.map(Vec3::from_raw),
            f_b: f_nodes.map(Vec3::from_raw),
        };
        if at_rest && next_boundary >= t1 {
            self.static_cache = Some(out);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
        assert!((iv.delta_theta_b.v - expect).norm() < 1e-20);
        let gam = crate::earth::gravity(l, 500.0);
        assert!((iv.delta_v_b.v - Vector3::new(0.0, 0.0, gam * 0.02)).norm() < 1e-15);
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
        assert!((s.euler.pitch - 10.0 * DEG).abs() < 1e-12);
    }
}
