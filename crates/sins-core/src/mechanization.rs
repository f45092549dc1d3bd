//! Strapdown mechanization in the ENU navigation frame.
//!
//! The navigated frame `X` is the frame the increments are resolved in: the body b in the
//! `equivalent` fidelity mode, the (assumed) sensor frame g of the rotating layer in the
//! `physical` mode. One update per IMU interval of length T, after Savage ("Strapdown
//! inertial navigation integration algorithm design", JGCD 1998) as used by PSINS:
//!
//! 1. Coning and sculling, two-sample (this interval and the previous one):
//!    φ = Δθ + (1/12) Δθ₋ × Δθ;
//!    Δv′ = Δv + ½ Δθ × Δv + (1/6) Δθ × (Δθ × Δv) + (1/12)(Δθ₋ × Δv + Δv₋ × Δθ).
//!    The third-order rotation term (1/6) Δθ × (Δθ × Δv) = ½∫α × (α × f) dτ for constant ω
//!    and f is negligible for a body frame, but not for the sensor frame of a rotating table:
//!    without it, a frame spinning at Ω about the axis of f sees a constant velocity error
//!    (1/6)(ΩT)·g·ω_ie,h·T in n — 0.5 µg, a 5e-10 rad tilt, at 6°/s and 50 Hz.
//! 2. Earth quantities at the interval's middle, extrapolated from the last velocity change
//!    (v + ½ a T, and the position half a step on).
//! 3. Velocity: v⁺ = v + (I − ½ ζ×) C_x^n Δv′ + [g^n − (2ω_ie^n + ω_en^n) × v_mid] T, with
//!    ζ = ω_in^n T (the navigation frame turns during the interval).
//! 4. Position by the trapezoid rule on (v + v⁺)/2; latitude and longitude in radians.
//! 5. Attitude: q_x^n⁺ = q(−ζ) ⊗ q_x^n ⊗ q(φ), with exact rotation-vector quaternions.
//!
//! Vertical channel: `free` (pure inertial), `fixed` (height and vertical velocity reset to
//! the reference after every update) or `damped` (a second-order loop on the height
//! difference to the reference; see [`DAMPING_OMEGA_RPS`]).

use crate::attitude::quat_from_rotvec;
use crate::earth::{EarthState, LatTrig, Position};
use crate::frames::{Frame, Quat, Vec3, N};
use crate::nav::VerticalChannel;
use nalgebra::{UnitQuaternion, Vector3};

/// Natural frequency of the damped vertical loop, rad/s (period ≈ 10.5 min).
pub const DAMPING_OMEGA_RPS: f64 = 0.01;
/// Damping ratio of the damped vertical loop.
pub const DAMPING_ZETA: f64 = 0.707;

/// The navigation solution.
#[derive(Clone, Copy, Debug)]
pub struct NavState<X: Frame> {
    /// Attitude of the navigated frame: C_x^n as a quaternion.
    pub q_x_n: Quat<X, N>,
    /// Velocity in n (ENU), m/s.
    pub v_n: Vec3<N>,
    /// Geodetic position (lat, lon in rad; height in m).
    pub pos: Position,
}

/// Height reference for the `fixed` and `damped` vertical channels.
#[derive(Clone, Copy, Debug)]
pub struct HeightReference {
    /// Reference height, m.
    pub height_m: f64,
    /// Reference vertical velocity, m/s.
    pub v_up_mps: f64,
}

/// The strapdown integrator for navigated frame `X`.
///
/// [`Mechanization::update`] takes increments in `X` only: the mechanization of b (the
/// equivalent mode) cannot be given the sensor-frame increments of g, nor the reverse (see the
/// `compile_fail` tests in [`crate::frames`]).
#[derive(Clone, Debug)]
pub struct Mechanization<X: Frame> {
    state: NavState<X>,
    dt: f64,
    inv_dt: f64,
    vertical: VerticalChannel,
    /// (Δθ, Δv) of the previous interval in x, rad and m/s, for the two-sample coning and
    /// sculling terms; `None` before the first update.
    prev_increments: Option<(Vector3<f64>, Vector3<f64>)>,
    /// Last acceleration of the velocity solution dv/dt, m/s², for extrapolating to mid-step.
    accel_n: Vector3<f64>,
    lat_trig: LatTrig,
    /// The reciprocal radii 1/(R_M + h) and 1/((R_N + h)·cos L) at the last mid point, 1/m:
    /// the half step to the next mid point needs them only to first order (a 1e-9 relative
    /// change per step shifts the mid point by nanometres), which saves an Earth evaluation
    /// per update.
    inv_radii: (f64, f64),
}

impl<X: Frame> Mechanization<X> {
    /// Starts from `init` with IMU interval `dt_s`.
    pub fn new(init: NavState<X>, dt_s: f64, vertical: VerticalChannel) -> Self {
        Self {
            state: init,
            dt: dt_s,
            inv_dt: 1.0 / dt_s,
            vertical,
            prev_increments: None,
            accel_n: Vector3::zeros(),
            lat_trig: LatTrig::new(init.pos.lat),
            inv_radii: {
                let e = EarthState::new(&init.pos, &init.v_n);
                (e.inv_r_mh, e.inv_lon_radius)
            },
        }
    }

    /// The current solution.
    #[inline]
    pub fn state(&self) -> &NavState<X> {
        &self.state
    }

    /// Advances by one interval with increments `dtheta` (rad) and `dv` (m/s) resolved in x.
    /// `reference` is required for the `fixed` and `damped` vertical channels (truth at the
    /// end of the interval) and ignored for `free`.
    pub fn update(&mut self, dtheta: &Vec3<X>, dv: &Vec3<X>, reference: Option<HeightReference>) {
        let t = self.dt;
        let dth = dtheta.raw();
        let dvb = dv.raw();
        let (pth, pdv) = self.prev_increments.unwrap_or((dth, dvb));
        self.prev_increments = Some((dth, dvb));

        // 1. coning and sculling
        let phi = dth + pth.cross(&dth) * (1.0 / 12.0);
        let rot = dth.cross(&dvb);
        let dv_comp = dvb
            + rot * 0.5
            + dth.cross(&rot) * (1.0 / 6.0)
            + (pth.cross(&dvb) + pdv.cross(&dth)) * (1.0 / 12.0);

        // 2. mid-interval Earth quantities
        let s = &self.state;
        let v_mid = s.v_n.raw() + self.accel_n * (0.5 * t);
        let v_half = (s.v_n.raw() + v_mid) * 0.5;
        let (inv_r_mh, inv_lon_radius) = self.inv_radii;
        let (dl, dlam, dh) = (v_half.y * inv_r_mh, v_half.x * inv_lon_radius, v_half.z);
        let pos_mid = Position {
            lat: s.pos.lat + 0.5 * t * dl,
            lon: s.pos.lon + 0.5 * t * dlam,
            height: s.pos.height + 0.5 * t * dh,
        };
        let em = self.lat_trig.earth(&pos_mid, &Vec3::from_raw(v_mid));
        self.inv_radii = (em.inv_r_mh, em.inv_lon_radius);
        let zeta = em.omega_in_n().raw() * t;

        // 3. velocity
        let c = s.q_x_n.quaternion().to_rotation_matrix();
        let dv_n = c * dv_comp;
        let dv_sf = dv_n - zeta.cross_matrix() * (c * dvb) * 0.5;
        let cor = (em.omega_ie_n.raw() * 2.0 + em.omega_en_n.raw()).cross(&v_mid);
        let mut v_new = s.v_n.raw() + dv_sf + (em.g_n.raw() - cor) * t;

        // 4. position (trapezoid), with the radii at the mid point
        let v_avg = (s.v_n.raw() + v_new) * 0.5;
        let (dl, dlam, dh) = em.position_rate(&Vec3::from_raw(v_avg));
        let mut pos = Position {
            lat: s.pos.lat + dl * t,
            lon: s.pos.lon + dlam * t,
            height: s.pos.height + dh * t,
        };

        // vertical channel
        match (self.vertical, reference) {
            (VerticalChannel::Fixed, Some(r)) => {
                pos.height = r.height_m;
                v_new.z = r.v_up_mps;
            }
            (VerticalChannel::Damped, Some(r)) => {
                let dh = pos.height - r.height_m;
                let k1 = 2.0 * DAMPING_ZETA * DAMPING_OMEGA_RPS;
                let k2 = DAMPING_OMEGA_RPS * DAMPING_OMEGA_RPS;
                pos.height -= k1 * dh * t;
                v_new.z -= k2 * dh * t;
            }
            _ => {}
        }

        // 5. attitude
        let q_n = quat_from_rotvec(&(-zeta));
        let q_b = quat_from_rotvec(&phi);
        let q = q_n * s.q_x_n.quaternion() * q_b;
        // Renormalise by one reciprocal and four products (nalgebra's divides four times).
        let q = q.into_inner();
        let q = UnitQuaternion::new_unchecked(q * (1.0 / q.norm()));

        self.accel_n = (v_new - s.v_n.raw()) * self.inv_dt;
        self.state = NavState {
            q_x_n: Quat::from_unit_unchecked(q),
            v_n: Vec3::from_raw(v_new),
            pos,
        };
    }
}
