//! The strapdown the fine alignment corrects: attitude and velocity at a fixed, known point.

use super::geom::quat_from_rotvec;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Attitude C_s^n (s = the frame that carries the sensors) and velocity v^n (ENU, m/s) at a
/// fixed point.
///
/// Per IMU interval dt, with increments Δθ (rad) and Δv (m/s) in s:
/// - v^n += C_s^n(k−1)(Δv + ½Δθ × Δv) − ½(ω_ie^n dt) × C_s^n(k−1)Δv + g^n·dt,
///   g^n = [0, 0, −g]: the rotation compensation is for the turn of s relative to n, so the
///   Earth's part of Δθ comes out again (left in, a still frame would see a false east
///   acceleration ½(ω_ie × f)·dt, a 0.06″ tilt at 100 Hz);
/// - C_s^n(k) = C_{n(k−1)}^{n(k)}·C_s^n(k−1)·R(Δθ), where C_{n(k−1)}^{n(k)} = R(−ω_ie^n dt)
///   removes the turn of n with the Earth (ω_in^n = ω_ie^n at a fixed point).
///
/// Δθ and Δv are the rate and specific-force integrals the sensors give. The rotation vector
/// gets the two-sample coning term (1/12)Δθ_{k−1} × Δθ_k, which removes the O(dt³) coning of
/// the table's turn with the Earth rate ((dt²/12)Ω²|ω_ie⊥| rad/s of drift without it, 2e-9 rad
/// in 300 s at 6 °/s and 100 Hz; the first sample has no predecessor and goes uncorrected).
/// The velocity gets no two-sample sculling term: for a constant turn Ω about u with f at an
/// angle β from u, C(Δv + ½Δθ×Δv) leaves +(1/12)Ω²dt³·f⊥ per interval and the standard
/// sculling term adds the same again (it omits the ½∫θ×(θ×f) term that offsets it). The
/// residual, an Earth-fixed horizontal error (1/12)Ω²dt²·g sin β (3e-9 g at 6 °/s, 100 Hz,
/// β = 2°), is kept and bounded in the tests.
///
/// No Coriolis term: the true velocity is zero and the computed one stays at centimetres per
/// second, so −2ω_ie × v is below 1e-6 m/s² and, left out of both the strapdown and the
/// filter's model, costs no consistency.
#[derive(Clone, Debug)]
pub(crate) struct FixedPointStrapdown {
    /// C_s^n as a unit quaternion.
    pub(crate) q_s_n: UnitQuaternion<f64>,
    /// v^n, m/s.
    pub(crate) v_n: Vector3<f64>,
    /// R(−ω_ie^n dt), one interval's turn of n.
    q_earth_step: UnitQuaternion<f64>,
    /// ½ω_ie^n dt, rad.
    half_earth_dt: Vector3<f64>,
    /// C_s^n as a matrix, kept with `q_s_n` so that each step converts once.
    c_s_n: Matrix3<f64>,
    /// The previous interval's Δθ (rad), for the coning term.
    prev: Option<Vector3<f64>>,
    /// g^n·dt, m/s.
    g_dt: Vector3<f64>,
}

impl FixedPointStrapdown {
    pub(crate) fn new(c_s_n: &Matrix3<f64>, omega_ie_n: &Vector3<f64>, g: f64, dt: f64) -> Self {
        let q = super::geom::orthonormal(c_s_n);
        Self {
            c_s_n: q.to_rotation_matrix().into_inner(),
            q_s_n: q,
            v_n: Vector3::zeros(),
            q_earth_step: quat_from_rotvec(&(-omega_ie_n * dt)),
            half_earth_dt: omega_ie_n * (0.5 * dt),
            prev: None,
            g_dt: Vector3::new(0.0, 0.0, -g * dt),
        }
    }

    /// One IMU interval; returns (C_s^n before, C_s^n after).
    #[inline]
    pub(crate) fn step(
        &mut self,
        delta_theta: &Vector3<f64>,
        delta_v: &Vector3<f64>,
    ) -> (Matrix3<f64>, Matrix3<f64>) {
        let c0 = self.c_s_n;
        let rotvec = match self.prev {
            Some(pth) => delta_theta + pth.cross(delta_theta) / 12.0,
            None => *delta_theta,
        };
        self.prev = Some(*delta_theta);
        let dv_n = c0 * delta_v;
        self.v_n += dv_n + c0 * (0.5 * delta_theta.cross(delta_v))
            - self.half_earth_dt.cross(&dv_n)
            + self.g_dt;
        let q = self.q_earth_step * self.q_s_n * quat_from_rotvec(&rotvec);
        self.q_s_n = UnitQuaternion::new_normalize(q.into_inner());
        self.c_s_n = self.q_s_n.to_rotation_matrix().into_inner();
        (c0, self.c_s_n)
    }

    /// Closed-loop correction with an estimated misalignment φ̂ (rad, n) and velocity error
    /// δv̂ (m/s): C' = (I − [φ×])C, so C ← R(φ̂)·C'; v ← v − δv̂.
    pub(crate) fn correct(&mut self, phi: &Vector3<f64>, dv: &Vector3<f64>) {
        let q = quat_from_rotvec(phi) * self.q_s_n;
        self.q_s_n = UnitQuaternion::new_normalize(q.into_inner());
        self.c_s_n = self.q_s_n.to_rotation_matrix().into_inner();
        self.v_n -= dv;
    }
}
