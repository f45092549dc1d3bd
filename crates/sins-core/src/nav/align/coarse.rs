//! Coarse alignment: the analytic double-vector method for a still sensor frame, and the
//! inertial-frame (i0) method for a turning table or a swaying base. Both stream: memory
//! does not depend on the coarse time.

use super::geom::{quat_from_rotvec, rodrigues, rodrigues_integral, triad};
use crate::model::earth::OMEGA_IE;
use crate::model::math::sin_cos;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Analytic coarse alignment. Sums Δθ (rad) and Δv (m/s) in the sensor frame; the mean
/// rate ω̄^s and specific force f̄^s are then matched to ω_ie^n = [0, ω cos L, ω sin L] and
/// f^n = [0, 0, g] (ENU, specific force up) by the double-vector method, f primary.
///
/// The means are exact for a frame still on the Earth; the attitude is the frame's own
/// (constant) attitude. The computed frame is levelled by f̄ and its east axis is ⊥ ω̄,
/// which is what gives the closed forms in [`super::analysis::coarse_closed_form`].
#[derive(Clone, Debug)]
pub(crate) struct AnalyticCoarse {
    /// Σ Δθ in the sensor frame, rad.
    sum_delta_theta: Vector3<f64>,
    /// Σ Δv in the sensor frame, m/s.
    sum_delta_v: Vector3<f64>,
    /// ω_ie^n, rad/s.
    omega_ie_n: Vector3<f64>,
}

impl AnalyticCoarse {
    pub(crate) fn new(lat: f64) -> Self {
        let (s, c) = sin_cos(lat);
        Self {
            sum_delta_theta: Vector3::zeros(),
            sum_delta_v: Vector3::zeros(),
            omega_ie_n: Vector3::new(0.0, OMEGA_IE * c, OMEGA_IE * s),
        }
    }
    #[inline]
    pub(crate) fn push(&mut self, delta_theta: &Vector3<f64>, delta_v: &Vector3<f64>) {
        self.sum_delta_theta += delta_theta;
        self.sum_delta_v += delta_v;
    }
    /// C_s^n from the sums so far; `None` if the sums are parallel or zero. The sums are
    /// used as they are: the double-vector method needs only directions.
    pub(crate) fn attitude(&self) -> Option<Matrix3<f64>> {
        let up = Vector3::new(0.0, 0.0, 1.0);
        triad(
            &self.sum_delta_v,
            &self.sum_delta_theta,
            &up,
            &self.omega_ie_n,
        )
    }
}

/// Inertial-frame (i0) coarse alignment.
///
/// Frames: n0 and s0 are n and the sensor frame at the start, frozen in inertial space.
/// - The sensor frame's turn C_s^{s0}(t) is integrated from the raw Δθ (inertial rates,
///   nothing removed).
/// - V^{s0}(t) = Σ C_{s(k−1)}^{s0}(Δv_k + ½Δθ_k × Δv_k), the specific force integrated in s0
///   (the cross term is the rotation compensation of one interval).
/// - In n0, a point fixed on the Earth feels f^n = [0, 0, g] turned by the Earth:
///   V^{n0}(t) = ∫₀ᵗ R(u_e, ω τ) dτ·f^n with u_e = [0, cos L, sin L], in closed form.
///
/// Sway and table rotation average out of V^{s0} because both are rotations about the sensor
/// point (no translation), so V^{s0}(t) = C_{n0}^{s0} V^{n0}(t) up to the sensors' errors.
/// C_{s0}^{n0} follows from two instants by the double-vector method: the end t₂ (primary,
/// the longest integral) and t₁ = the sample nearest t₂/2. Then
/// C_s^n(t) = C_{n0}^{n(t)}·C_{s0}^{n0}·C_s^{s0}(t) with C_{n0}^{n(t)} = R(u_e, ω t)ᵀ.
#[derive(Clone, Debug)]
pub(crate) struct InertialCoarse {
    /// C_s^{s0}, the sensor frame's turn since the start.
    q_s_s0: UnitQuaternion<f64>,
    /// V^{s0}, m/s.
    v_s0: Vector3<f64>,
    /// V^{s0} at the midpoint sample, m/s.
    v_s0_mid: Option<Vector3<f64>>,
    /// The previous Δθ (rad), for the two-sample coning term (as in
    /// [`super::strapdown::FixedPointStrapdown`]).
    prev: Option<Vector3<f64>>,
    /// Samples taken, and the index at which the midpoint is kept.
    n: u64,
    n_mid: u64,
    dt: f64,
    /// Earth axis in n0 and f^n (m/s²).
    u_e: Vector3<f64>,
    f_n: Vector3<f64>,
}

impl InertialCoarse {
    /// For `n_total` samples of `dt` s at latitude `lat` with gravity `g` (m/s²).
    pub(crate) fn new(lat: f64, g: f64, dt: f64, n_total: u64) -> Self {
        let (s, c) = sin_cos(lat);
        Self {
            q_s_s0: UnitQuaternion::identity(),
            v_s0: Vector3::zeros(),
            v_s0_mid: None,
            prev: None,
            n: 0,
            n_mid: (n_total / 2).max(1),
            dt,
            u_e: Vector3::new(0.0, c, s),
            f_n: Vector3::new(0.0, 0.0, g),
        }
    }
    #[inline]
    pub(crate) fn push(&mut self, delta_theta: &Vector3<f64>, delta_v: &Vector3<f64>) {
        let rotvec = match self.prev {
            Some(pth) => delta_theta + pth.cross(delta_theta) / 12.0,
            None => *delta_theta,
        };
        self.prev = Some(*delta_theta);
        let dv = delta_v + 0.5 * delta_theta.cross(delta_v);
        self.v_s0 += self.q_s_s0 * dv;
        self.q_s_s0 =
            UnitQuaternion::new_normalize((self.q_s_s0 * quat_from_rotvec(&rotvec)).into_inner());
        self.n += 1;
        if self.n == self.n_mid {
            self.v_s0_mid = Some(self.v_s0);
        }
    }
    /// C_s^n at the latest sample; `None` before the midpoint or if the two integrals are
    /// parallel (no Earth turn to tell heading by).
    pub(crate) fn attitude(&self) -> Option<Matrix3<f64>> {
        let v1 = self.v_s0_mid?;
        let t2 = self.n as f64 * self.dt;
        let t1 = self.n_mid as f64 * self.dt;
        let w1 = rodrigues_integral(&self.u_e, OMEGA_IE, t1) * self.f_n;
        let w2 = rodrigues_integral(&self.u_e, OMEGA_IE, t2) * self.f_n;
        let c_s0_n0 = triad(&self.v_s0, &v1, &w2, &w1)?;
        let c_n0_n = rodrigues(&self.u_e, OMEGA_IE * t2).transpose();
        Some(c_n0_n * c_s0_n0 * self.q_s_s0.to_rotation_matrix().into_inner())
    }
}
