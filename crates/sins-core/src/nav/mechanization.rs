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

use crate::model::attitude::quat_from_half_rotvec;
use crate::model::earth::{EarthState, Position};
use crate::model::frames::{Frame, Quat, Vec3, N};
use crate::model::math::{sqrt, Near};
use crate::nav::VerticalChannel;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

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
/// `compile_fail` tests in [`crate::model::frames`]).
#[derive(Clone, Debug)]
pub struct Mechanization<X: Frame> {
    state: NavState<X>,
    dt: f64,
    vertical: VerticalChannel,
    /// (Δθ, Δv) of the previous interval in x, rad and m/s, for the two-sample coning and
    /// sculling terms; zero before the first update, where the two-sample terms then vanish
    /// (exactly as with the first interval taken as its own predecessor, which makes them
    /// a×a and a×b + b×a: zero) without a test on every update.
    prev_increments: (V, V),
    /// Half the last velocity change ½(v⁺ − v), m/s: the extrapolation a·T/2 to mid-step with
    /// the last acceleration a = (v⁺ − v)/T, without forming a (the two differ by rounding).
    half_dv_n: V,
    /// Follows the mid-step latitude, for its sine and cosine.
    lat: Near,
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
            vertical,
            prev_increments: ([0.0; 3], [0.0; 3]),
            half_dv_n: [0.0; 3],
            lat: Near::new(),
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
        // Written out on plain f64 triples (see the helpers below): through nalgebra's generic
        // operators the same arithmetic took 700 instructions per call (callgrind), this being
        // on every interval's path; now 590. Both rotation vectors are carried halved, ½φ and
        // ½ζ: the quaternions want the half angle, the velocity wants ½ζ×, and the sculling
        // terms ½Δθ×Δv and (1/6)Δθ×(Δθ×Δv) are ½Δθ×Δv and (2/3)·½Δθ×(½Δθ×Δv). Halving is
        // exact, so these are the same numbers to the bit as with the whole vectors; so are
        // the conjugate product for q(−ζ), the zero components of ω_ie^n and g^n left out, and
        // the factors T/2, T/4 of the position steps. Regrouped, changing the rounding by an
        // ulp or so: C from q in its |q| = 1 form; v_mid as v + ½(v⁺ − v) of the last step
        // instead of v + a·T/2 with a = (v⁺ − v)/T; 2ω_ie^n + ω_en^n as ω_in^n + ω_ie^n; the
        // quaternion series by Horner's rule ([`quat_from_half_rotvec`]).
        // The steps are taken in the order that keeps the fewest values alive at once (the
        // Earth before the increments are read; the matrix C just for its two products; the
        // vertical channel's branches last).
        let (t, half_t, quarter_t) = (self.dt, 0.5 * self.dt, 0.25 * self.dt);

        // 2. mid-interval Earth quantities
        let s = &self.state;
        let v = arr(s.v_n.raw());
        let v_mid: V = core::array::from_fn(|i| v[i] + self.half_dv_n[i]);
        // The half step to the mid point at the mean of v and v_mid: ((v + v_mid)/2)·(T/2).
        let u: V = core::array::from_fn(|i| v[i] + v_mid[i]);
        let (inv_r_mh, inv_lon_radius) = self.inv_radii;
        let pos_mid = Position {
            lat: s.pos.lat + u[1] * inv_r_mh * quarter_t,
            lon: s.pos.lon + u[0] * inv_lon_radius * quarter_t,
            height: s.pos.height + u[2] * quarter_t,
        };
        let em = EarthState::near(
            &pos_mid,
            &Vec3::new(v_mid[0], v_mid[1], v_mid[2]),
            &mut self.lat,
        );
        self.inv_radii = (em.inv_r_mh, em.inv_lon_radius);
        // ω_ie^n = [0, ω cos L, ω sin L] and g^n = [0, 0, −γ]: their zeros are left out.
        let (ie, en) = (arr(em.omega_ie_n.raw()), arr(em.omega_en_n.raw()));
        let omega_in = [en[0], ie[1] + en[1], ie[2] + en[2]];
        let half_zeta = scale(omega_in, half_t);
        // The velocity's Earth terms [g^n − (2ω_ie^n + ω_en^n) × v_mid]·T, with 2ω_ie^n + ω_en^n
        // formed as ω_in^n + ω_ie^n.
        let cor = cross([en[0], omega_in[1] + ie[1], omega_in[2] + ie[2]], v_mid);
        let earth_dv = [-cor[0] * t, -cor[1] * t, (em.g_n.z() - cor[2]) * t];
        let q_n = quat(quat_from_half_rotvec(&Vector3::from(half_zeta)));

        // 1. coning and sculling
        let dth = arr(dtheta.raw());
        let dvb = arr(dv.raw());
        let (pth, pdv) = self.prev_increments;
        self.prev_increments = (dth, dvb);
        let hth = scale(dth, 0.5);
        let cone = cross(pth, hth);
        let half_phi: V = core::array::from_fn(|i| hth[i] + cone[i] * (1.0 / 12.0));
        let q_b = quat(quat_from_half_rotvec(&Vector3::from(half_phi)));
        let rot = cross(hth, dvb);
        let rot2 = cross(hth, rot);
        let (sa, sb) = (cross(pth, dvb), cross(pdv, dth));
        let dv_comp: V = core::array::from_fn(|i| {
            dvb[i] + rot[i] + rot2[i] * (2.0 / 3.0) + (sa[i] + sb[i]) * (1.0 / 12.0)
        });

        // 3. velocity: (v + (C Δv′ − ½ζ × C Δv)) + earth_dv, the sums grouped as before (with
        // the zero components of g^n, (0 − a)·T is −a·T)
        let q = s.q_x_n.quaternion().into_inner().coords;
        let q = [q.x, q.y, q.z, q.w];
        let c = rotation_matrix(q);
        let dv_n = mat_vec(&c, dv_comp);
        let rz = cross(half_zeta, mat_vec(&c, dvb));
        let mut v_new: V = core::array::from_fn(|i| v[i] + (dv_n[i] - rz[i]) + earth_dv[i]);

        // 4. position (trapezoid), with the radii at the mid point: ((v + v⁺)/2)·T
        let u: V = core::array::from_fn(|i| v[i] + v_new[i]);
        let mut pos = Position {
            lat: s.pos.lat + u[1] * em.inv_r_mh * half_t,
            lon: s.pos.lon + u[0] * em.inv_lon_radius * half_t,
            height: s.pos.height + u[2] * half_t,
        };

        // 5. attitude: q(−ζ) ⊗ q ⊗ q(φ), q(−ζ) being the conjugate of q(ζ)
        let q = quat_mul(conj_mul(q_n, q), q_b);
        // Renormalise by one reciprocal and four products (nalgebra's divides four times);
        // |q|² summed as nalgebra does.
        let k = 1.0 / sqrt((q[0] * q[0] + q[2] * q[2]) + (q[1] * q[1] + q[3] * q[3]));
        let q =
            UnitQuaternion::new_unchecked(Quaternion::new(q[3] * k, q[0] * k, q[1] * k, q[2] * k));

        // vertical channel
        match (self.vertical, reference) {
            (VerticalChannel::Fixed, Some(r)) => {
                pos.height = r.height_m;
                v_new[2] = r.v_up_mps;
            }
            (VerticalChannel::Damped, Some(r)) => {
                let dh = pos.height - r.height_m;
                let k1 = 2.0 * DAMPING_ZETA * DAMPING_OMEGA_RPS;
                let k2 = DAMPING_OMEGA_RPS * DAMPING_OMEGA_RPS;
                pos.height -= k1 * dh * t;
                v_new[2] -= k2 * dh * t;
            }
            _ => {}
        }

        self.half_dv_n = core::array::from_fn(|i| (v_new[i] - v[i]) * 0.5);
        self.state = NavState {
            q_x_n: Quat::from_unit_unchecked(q),
            v_n: Vec3::new(v_new[0], v_new[1], v_new[2]),
            pos,
        };
    }
}

// The small arithmetic of the update on plain triples and quaternions [i, j, k, w], each in
// nalgebra's order of operations (so that the results are nalgebra's to the bit) except where
// said.

/// A vector's components as a plain triple.
type V = [f64; 3];

#[inline(always)]
fn arr(v: Vector3<f64>) -> V {
    [v.x, v.y, v.z]
}

#[inline(always)]
fn scale(a: V, k: f64) -> V {
    [a[0] * k, a[1] * k, a[2] * k]
}

/// a × b.
#[inline(always)]
fn cross(a: V, b: V) -> V {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Rows of the rotation matrix of the unit quaternion [i, j, k, w], in the form that uses
/// |q| = 1 (diagonal 1 − 2(j² + k²), …): 12 products and 12 sums, where nalgebra's (w² + i² −
/// j² − k², …) takes 16 and 15. The two differ by the rounding of |q|² − 1 (the quaternion is
/// renormalised every update), a few ulp of the entries.
#[inline(always)]
fn rotation_matrix(q: [f64; 4]) -> [V; 3] {
    let [i, j, k, w] = q;
    let (i2, j2, k2) = (i + i, j + j, k + k);
    let (ii, jj, kk) = (i * i2, j * j2, k * k2);
    let (ij, ik, jk) = (i * j2, i * k2, j * k2);
    let (wi, wj, wk) = (w * i2, w * j2, w * k2);
    [
        [1.0 - (jj + kk), ij - wk, ik + wj],
        [ij + wk, 1.0 - (ii + kk), jk - wi],
        [ik - wj, jk + wi, 1.0 - (ii + jj)],
    ]
}

/// C·x for C given by rows, each row summed left to right.
#[inline(always)]
fn mat_vec(c: &[V; 3], x: V) -> V {
    core::array::from_fn(|r| c[r][0] * x[0] + c[r][1] * x[1] + c[r][2] * x[2])
}

#[inline(always)]
fn quat(q: UnitQuaternion<f64>) -> [f64; 4] {
    [q.i, q.j, q.k, q.w]
}

/// The Hamilton product a ⊗ b.
#[inline(always)]
fn quat_mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
        a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
        a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
        a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2],
    ]
}

/// a* ⊗ b: [`quat_mul`] with the vector part of a negated (the same bits, the negations
/// folded into the signs of the sums).
#[inline(always)]
fn conj_mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[3] * b[0] - a[0] * b[3] - a[1] * b[2] + a[2] * b[1],
        a[3] * b[1] + a[0] * b[2] - a[1] * b[3] - a[2] * b[0],
        a[3] * b[2] - a[0] * b[1] + a[1] * b[0] - a[2] * b[3],
        a[3] * b[3] + a[0] * b[0] + a[1] * b[1] + a[2] * b[2],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::frames::{B, G};

    /// The mechanization of the physical mode navigates g and takes g's increments; the one
    /// of the equivalent mode navigates b (the frame rules of `model::frames`).
    #[test]
    fn each_mechanization_takes_the_increments_of_its_frame() {
        let pos = Position {
            lat: 0.5,
            lon: 0.0,
            height: 0.0,
        };
        let init = NavState::<G> {
            q_x_n: Quat::identity(),
            v_n: Vec3::zeros(),
            pos,
        };
        let mut mech = Mechanization::new(init, 0.02, VerticalChannel::Free);
        mech.update(&Vec3::<G>::new(0.0, 0.0, 1e-6), &Vec3::<G>::zeros(), None);
        let init_b = NavState::<B> {
            q_x_n: Quat::identity(),
            v_n: Vec3::zeros(),
            pos,
        };
        let mut mech_b = Mechanization::new(init_b, 0.02, VerticalChannel::Free);
        mech_b.update(&Vec3::<B>::zeros(), &Vec3::<B>::zeros(), None);
    }
}
