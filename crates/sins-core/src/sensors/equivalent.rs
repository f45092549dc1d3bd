//! The paper's equivalent-error model (Zhang et al. 2011, eqs. 1-12): constant sensor errors
//! carried into the body frame b through the turntable geometry.
//!
//! Units: angles in rad, gyro errors δω in rad/s (their integrals in rad), accelerometer
//! errors δf in m/s² (their integrals in m/s), time in s. The table angle θ = Ωt is in rad;
//! Ω may have either sign. Every function is a plain function of scalars and `[f64; 3]`
//! arrays, returning `nalgebra::Vector3<f64>` resolved in b (or in f where said), so that
//! callers can map them over many times; [`EquivalentError`] precomputes the whole model for
//! one configuration as a first-degree trigonometric polynomial in θ and fills slices.
//!
//! # Frames and matrices (see [`crate::model::frames`], `crate::table::turntable`)
//! - g: sensor frame on the rotating layer; s: rotating layer; r: bearing frame (fixed to f,
//!   the table turns about its z axis); f: fixed layer (carries the z sensors in the modified
//!   structure); b: body.
//! - C_s^r(θ) = `rot_z``(θ)`, eq. (1). In the paper's case 1 r and f coincide, so this is
//!   also the C_s^f(Ωt) of eq. (6)-(7).
//! - C_g^s(α, β, γ) = [`paper_tilt_matrix`]`(α, β, γ)`, eq. (6); C_r^f(a, b, c) =
//!   [`paper_tilt_matrix`]`(a, b, c)`, eq. (10), both exactly as printed. Call the product
//!   M(x, y, z). Its rows are
//!   ```text
//!   M = [[cx cz − sx sy sz,  cx sz + sx sy cz,  −sx cy],
//!        [−cy sz,            cy cz,             sy    ],
//!        [sx cz + cx sy sz,  sx sz − cx sy cz,  cx cy ]]
//!   ```
//!   (s = sin, c = cos) and to first order M ≈ I + [[0, z, −x], [−z, 0, y], [x, −y, 0]].
//! - C_f^b: the paper sets it to I in eq. (8); the exact case functions take it as an
//!   `Option<&Matrix3<f64>>`, `None` meaning I.
//!
//! # Why only z survives a period
//! Over a full turn (θ running over any interval of length 2π, T = 2π/|Ω|),
//! ∫₀ᵀ R_z(θ₀ + Ωt) dt = T·diag(0, 0, 1): the x-y block is a rotation whose entries are
//! cos θ and sin θ, which integrate to zero over a period whatever the start phase θ₀ and the
//! sign of Ω. Hence for any constant matrices P, Q and vectors u, k,
//! ∫₀ᵀ (P R_z(θ) Q u + k) dt = T·(P e_z (e_zᵀ Q u) + k).
//! - Case 1 (P = C_f^b, Q = C_g^s): the integral is C_f^b e_z · T·(third row of C_g^s ·
//!   [δω_gx, δω_gy, 0] + δω_fz), see [`case1_period_exact`].
//! - Case 2 (P = C_f^b C_r^f, Q = I): e_zᵀ [δω_gx, δω_gy, 0] = 0, so the tilted rotating part
//!   averages to zero exactly and only C_f^b e_z δω_fz T remains, see [`case2_period_exact`].
//!
//! # Linearization error (eqs. 8, 9, 11, 12)
//! Each factor of M is a rotation R_i = I + D_i by |φ_i| about a unit axis (φ = α, β, γ or a,
//! b, c). With K_i its unit generator, D_i = φ_i K_i + E_i, E_i = (sin φ_i − φ_i) K_i +
//! (1 − cos φ_i) K_i², so ‖E_i‖₂ ≤ φ_i²/2 + |φ_i|³/6 and ‖D_i‖₂ = 2|sin(φ_i/2)| ≤ |φ_i|.
//! Expanding M = I + ΣD_i + Σ_{i<j} D_i D_j + D₁D₂D₃, the part beyond I + Σ φ_i K_i has norm
//! ≤ Σφ_i²/2 + Σ_{i<j}|φ_i φ_j| + Σ|φ_i|³/6 + |φ₁φ₂φ₃| ≤ s²/2 + s³/6 with s = |φ₁|+|φ₂|+|φ₃|.
//! The printed eqs. (8) and (11) are exactly R_z(θ) M_lin [δω_gx, δω_gy, 0] + δω_fz e_z and
//! M_lin R_z(θ) [δω_gx, δω_gy, 0] + δω_fz e_z with M_lin the first-order M, and R_z is an
//! isometry, so (with C_f^b = I)
//! |exact − linear| ≤ (s²/2)(1 + s/3) · √(δω_gx² + δω_gy²)  (see [`linearization_bound`]),
//! and the period integrals differ by at most T times that. In terms of the largest error,
//! that is C·s²·max|δω| with C = (√2/2)(1 + s/3) ≈ 0.72 for s ≤ 0.1 rad.

use crate::model::attitude::rot_z;
#[cfg(test)]
use crate::model::math::sinc;
use crate::model::math::{sin_cos, sqrt, PI};
use crate::table::turntable::{paper_tilt_matrix, Geometry, GeometryMatrices, Structure};
use nalgebra::{Matrix3, Vector3};

/// What a rotation scheme cancels, for any scheme (the cycle integrals of
/// `crate::table::scheme`): the cycle mean of the nominal C_g^f(t), which times a constant bias of
/// g is what the bias leaves per cycle, and of C_g^f δK ω_fg^g, what scale-factor and axis
/// errors δK leave.
pub use crate::table::scheme::{cycle_mean_c_g_f, cycle_mean_scale_misalignment};

/// T = 2π/|Ω|, the period of continuous rotation at rate `omega` (rad/s), in s; `None` when
/// Ω is zero or not finite (or so small that T overflows), since then there is no period.
#[inline]
pub fn rotation_period(omega: f64) -> Option<f64> {
    let t = 2.0 * PI / omega.abs();
    (omega.is_finite() && omega != 0.0 && t.is_finite()).then_some(t)
}

/// The bound (s²/2)(1 + s/3)·√(d_gx² + d_gy²) on |exact − linearized| of eqs. (8) and (11)
/// with C_f^b = I, s = |t₀| + |t₁| + |t₂| the sum of the tilt angles (rad); same unit as the
/// errors. Derived in the module doc; times T it bounds the difference of eqs. (9)/(12).
#[inline]
pub fn linearization_bound(tilt: [f64; 3], d_gx: f64, d_gy: f64) -> f64 {
    let s = tilt[0].abs() + tilt[1].abs() + tilt[2].abs();
    0.5 * s * s * (1.0 + s / 3.0) * sqrt(d_gx * d_gx + d_gy * d_gy)
}

/// Applies C_f^b, `None` meaning the identity (the paper's assumption for eq. 8).
#[inline]
fn to_body(c_f_b: Option<&Matrix3<f64>>, v: Vector3<f64>) -> Vector3<f64> {
    match c_f_b {
        Some(m) => m * v,
        None => v,
    }
}

// ---------------------------------------------------------------------------------------
// Coincident frames: eqs. (2)-(5).
// ---------------------------------------------------------------------------------------

/// Eq. (2), traditional structure, coincident frames: δω^b = C_s^b(Ωt) [δω_sx, δω_sy,
/// δω_sz + δΩ]ᵀ. `dw_s` = [δω_sx, δω_sy, δω_sz] (rad/s, all three gyros on the rotating
/// layer), `d_omega` = δΩ the table-rate error (rad/s), `omega_t` = Ωt (rad); result in b,
/// rad/s.
#[inline]
pub fn traditional_gyro(dw_s: [f64; 3], d_omega: f64, omega_t: f64) -> Vector3<f64> {
    let (s, c) = sin_cos(omega_t);
    Vector3::new(
        dw_s[0] * c - dw_s[1] * s,
        dw_s[0] * s + dw_s[1] * c,
        dw_s[2] + d_omega,
    )
}

/// Eq. (3), traditional structure, coincident frames: δf^b = C_s^b(Ωt) [δf_sx, δf_sy,
/// δf_sz]ᵀ (m/s²); no rate-error term for accelerometers. `omega_t` = Ωt (rad).
#[inline]
pub fn traditional_accel(df_s: [f64; 3], omega_t: f64) -> Vector3<f64> {
    traditional_gyro(df_s, 0.0, omega_t)
}

/// Eq. (4), modified structure, coincident frames: δω^b = [δω_gx cos Ωt − δω_gy sin Ωt,
/// δω_gx sin Ωt + δω_gy cos Ωt, δω_fz]ᵀ (rad/s). x, y gyros rotate, the z gyro sits on the
/// fixed layer, so δΩ does not enter. `omega_t` = Ωt (rad).
#[inline]
pub fn modified_gyro(dw_gx: f64, dw_gy: f64, dw_fz: f64, omega_t: f64) -> Vector3<f64> {
    let (s, c) = sin_cos(omega_t);
    Vector3::new(dw_gx * c - dw_gy * s, dw_gx * s + dw_gy * c, dw_fz)
}

/// Eq. (5), modified structure, coincident frames: the accelerometer form of eq. (4) with
/// δf_gx, δf_gy on the rotating layer and δf_fz on the fixed layer (m/s²). `omega_t` = Ωt.
#[inline]
pub fn modified_accel(df_gx: f64, df_gy: f64, df_fz: f64, omega_t: f64) -> Vector3<f64> {
    modified_gyro(df_gx, df_gy, df_fz, omega_t)
}

// ---------------------------------------------------------------------------------------
// Case 1: g tilted against s by α, β, γ (eqs. 6-9).
// ---------------------------------------------------------------------------------------

/// Eq. (7), exact: δω^b = C_f^b (C_s^f(Ωt) C_g^s(α, β, γ) [δω_gx, δω_gy, 0]ᵀ + [0, 0,
/// δω_fz]ᵀ), with C_s^f = R_z(Ωt) (eq. 1) and C_g^s as printed in eq. (6).
/// `d_gx`, `d_gy`: errors of the rotating-layer x, y sensors along the g axes; `d_fz`: error of
/// the fixed-layer z sensor (rad/s for gyros; pass δf in m/s² for the accelerometer
/// counterpart, the matrices are the same). `omega_t` = Ωt (rad), `tilt_gs` = [α, β, γ]
/// (rad), `c_f_b` = C_f^b or `None` for I. Result in b.
#[inline]
pub fn case1_exact(
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: f64,
    tilt_gs: [f64; 3],
    c_f_b: Option<&Matrix3<f64>>,
) -> Vector3<f64> {
    let [alpha, beta, gamma] = tilt_gs;
    let in_f = rot_z(omega_t)
        * (paper_tilt_matrix(alpha, beta, gamma) * Vector3::new(d_gx, d_gy, 0.0))
        + Vector3::new(0.0, 0.0, d_fz);
    to_body(c_f_b, in_f)
}

/// Eq. (8), the paper's linearization of eq. (7) (C_f^b = I, products of two small angles
/// dropped), exactly as printed:
/// [δω_gx (cos Ωt + γ sin Ωt) + δω_gy (γ cos Ωt − sin Ωt),
///  δω_gx (sin Ωt − γ cos Ωt) + δω_gy (γ sin Ωt + cos Ωt),
///  α δω_gx − β δω_gy + δω_fz]. Units as [`case1_exact`]; its error is ≤
/// [`linearization_bound`].
#[inline]
pub fn case1_linear(
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: f64,
    tilt_gs: [f64; 3],
) -> Vector3<f64> {
    let [alpha, beta, gamma] = tilt_gs;
    let (s, c) = sin_cos(omega_t);
    Vector3::new(
        d_gx * (c + gamma * s) + d_gy * (gamma * c - s),
        d_gx * (s - gamma * c) + d_gy * (gamma * s + c),
        alpha * d_gx - beta * d_gy + d_fz,
    )
}

/// Eq. (9) as printed: ∫₀ᵀ δω^b dt = [0, 0, (α δω_gx − β δω_gy + δω_fz) T] with T = 2π/|Ω|
/// (`omega` = Ω in rad/s); rad for gyros (m/s for accelerometers). `None` if Ω = 0.
#[inline]
pub fn case1_period_linear(
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    tilt_gs: [f64; 3],
    omega: f64,
) -> Option<Vector3<f64>> {
    let t = rotation_period(omega)?;
    let [alpha, beta, _] = tilt_gs;
    Some(Vector3::new(
        0.0,
        0.0,
        (alpha * d_gx - beta * d_gy + d_fz) * t,
    ))
}

/// The exact one-period integral of eq. (7), the exact counterpart of eq. (9):
/// ```text
/// ∫₀ᵀ δω^b dt = C_f^b [0, 0, T·((sin α cos γ + cos α sin β sin γ) δω_gx
///                            + (sin α sin γ − cos α sin β cos γ) δω_gy + δω_fz)]ᵀ
/// ```
/// The bracket is the third row of C_g^s(α, β, γ) (eq. 6) applied to [δω_gx, δω_gy, 0]; the
/// x, y components in f vanish because R_z(Ωt) integrates to T·diag(0, 0, 1) over any full
/// period (module doc). Independent of the start phase and the sign of Ω. `omega` = Ω (rad/s),
/// T = 2π/|Ω|; `None` if Ω = 0. Result in b, rad (m/s for accelerometer errors).
#[inline]
pub fn case1_period_exact(
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    tilt_gs: [f64; 3],
    omega: f64,
    c_f_b: Option<&Matrix3<f64>>,
) -> Option<Vector3<f64>> {
    let t = rotation_period(omega)?;
    let [alpha, beta, gamma] = tilt_gs;
    let (sa, ca) = sin_cos(alpha);
    let (sb, _) = sin_cos(beta);
    let (sg, cg) = sin_cos(gamma);
    let z = (sa * cg + ca * sb * sg) * d_gx + (sa * sg - ca * sb * cg) * d_gy + d_fz;
    Some(to_body(c_f_b, Vector3::new(0.0, 0.0, z * t)))
}

// ---------------------------------------------------------------------------------------
// Case 2: s tilted against f by a, b, c (eqs. 10-12).
// ---------------------------------------------------------------------------------------

/// Eq. (10), exact: δω^b = C_f^b (C_g^f(Ωt) [δω_gx, δω_gy, 0]ᵀ + [0, 0, δω_fz]ᵀ) with
/// C_g^f = C(a, b, c) · R_z(Ωt), C the printed tilt matrix of eq. (10) (the tilt acts after
/// the rotation). Arguments and units as [`case1_exact`], `tilt_sf` = [a, b, c] (rad).
#[inline]
pub fn case2_exact(
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: f64,
    tilt_sf: [f64; 3],
    c_f_b: Option<&Matrix3<f64>>,
) -> Vector3<f64> {
    let [a, b, c] = tilt_sf;
    let in_f = paper_tilt_matrix(a, b, c) * (rot_z(omega_t) * Vector3::new(d_gx, d_gy, 0.0))
        + Vector3::new(0.0, 0.0, d_fz);
    to_body(c_f_b, in_f)
}

/// Eq. (11), the paper's linearization of eq. (10) (C_f^b = I), exactly as printed:
/// [δω_gx (cos Ωt + c sin Ωt) + δω_gy (−sin Ωt + c cos Ωt),
///  δω_gx (−c cos Ωt + sin Ωt) + δω_gy (c sin Ωt + cos Ωt),
///  δω_gx (a cos Ωt − b sin Ωt) − δω_gy (a sin Ωt + b cos Ωt) + δω_fz].
/// Units as [`case1_exact`]; its error is ≤ [`linearization_bound`].
#[inline]
pub fn case2_linear(
    d_gx: f64,
    d_gy: f64,
    d_fz: f64,
    omega_t: f64,
    tilt_sf: [f64; 3],
) -> Vector3<f64> {
    let [a, b, c_] = tilt_sf;
    let (s, c) = sin_cos(omega_t);
    Vector3::new(
        d_gx * (c + c_ * s) + d_gy * (-s + c_ * c),
        d_gx * (-c_ * c + s) + d_gy * (c_ * s + c),
        d_gx * (a * c - b * s) - d_gy * (a * s + b * c) + d_fz,
    )
}

/// Eq. (12) as printed: ∫₀ᵀ δω^b dt = [0, 0, δω_fz T], T = 2π/|Ω| (`omega` = Ω, rad/s);
/// rad (m/s for accelerometers). `None` if Ω = 0.
#[inline]
pub fn case2_period_linear(d_fz: f64, omega: f64) -> Option<Vector3<f64>> {
    let t = rotation_period(omega)?;
    Some(Vector3::new(0.0, 0.0, d_fz * t))
}

/// The exact one-period integral of eq. (10): C_f^b [0, 0, δω_fz T]ᵀ, the same as eq. (12)
/// for C_f^b = I. Exact because the constant tilt C(a, b, c) multiplies ∫R_z(Ωt) dt [δω_gx,
/// δω_gy, 0]ᵀ = T diag(0, 0, 1) [δω_gx, δω_gy, 0]ᵀ = 0: a tilt after the rotation adds no
/// drift at any order (module doc). The sensor errors d_gx, d_gy and the tilts therefore do not
/// appear. `None` if Ω = 0. Result in b, rad (m/s for accelerometer errors).
#[inline]
pub fn case2_period_exact(
    d_fz: f64,
    omega: f64,
    c_f_b: Option<&Matrix3<f64>>,
) -> Option<Vector3<f64>> {
    let t = rotation_period(omega)?;
    Some(to_body(c_f_b, Vector3::new(0.0, 0.0, d_fz * t)))
}

// ---------------------------------------------------------------------------------------
// The general model: both tilts, either structure.
// ---------------------------------------------------------------------------------------

/// The constant parts of the general model: the error of the rotating-layer sensors in g, the
/// fixed-layer error in f and the spin-axis term in r, for the structure's sensor placement.
///
/// `err` = [δ_x, δ_y, δ_z] of the x, y, z sensors. Modified (eqs. 4, 7, 10): x and y sit on
/// the rotating layer (along g axes), z on the fixed layer (along z_f), δΩ does not enter.
/// Traditional (eq. 2): all three along g axes, and δΩ acts about the spin axis z_s = z_r,
/// because the rate error is a rotation of the table, not of the sensor frame (the two differ
/// only at second order in α, β in z).
#[inline]
fn placement(structure: Structure, err: [f64; 3], rate_error: f64) -> (Vector3<f64>, f64, f64) {
    match structure {
        Structure::Modified => (Vector3::new(err[0], err[1], 0.0), err[2], 0.0),
        Structure::Traditional => (Vector3::from(err), 0.0, rate_error),
    }
}

/// The general exact equivalent error at table angle θ (eqs. 2, 4, 7, 10 combined):
/// ```text
/// δ^b(θ) = C_f^b C_r^f(a, b, c) R_z(θ) C_g^s(α, β, γ) δ^g_rot + C_f^b δ^f_fixed
///        + C_f^b C_r^f e_z δΩ
/// ```
/// with the matrices of `geometry` (from [`Geometry::matrices`]). Modified: δ^g_rot = [δ_x, δ_y, 0], δ^f_fixed = [0, 0, δ_z], no δΩ term. Traditional:
/// δ^g_rot = [δ_x, δ_y, δ_z], δ^f_fixed = 0, δΩ = `rate_error` (rad/s) about the spin axis.
/// For accelerometers pass δf (m/s²) and `rate_error` = 0. `theta` = Ωt (rad). Result in b.
/// This is the direct matrix product; [`EquivalentError`] is the same model precomputed.
#[inline]
pub fn general_exact(
    structure: Structure,
    geometry: &GeometryMatrices,
    err: [f64; 3],
    rate_error: f64,
    theta: f64,
) -> Vector3<f64> {
    let (rot_g, fixed_z, d_omega) = placement(structure, err, rate_error);
    let c_r_b = geometry.c_r_b.matrix();
    geometry.c_g_b(theta).matrix() * rot_g
        + geometry.c_f_b.matrix() * Vector3::new(0.0, 0.0, fixed_z)
        + c_r_b * Vector3::new(0.0, 0.0, d_omega)
}

/// The general exact equivalent error of one configuration as a first-degree trigonometric
/// polynomial in the table angle θ, resolved in b:
/// δ^b(θ) = mean + cos θ · cos_coef + sin θ · sin_coef.
///
/// With v = C_g^s δ^g_rot (in s), R_z(θ) v = cos θ [v_x, v_y, 0] + sin θ [−v_y, v_x, 0] +
/// [0, 0, v_z]; so cos_coef = C_r^b [v_x, v_y, 0], sin_coef = C_r^b [−v_y, v_x, 0] and
/// mean = C_r^b [0, 0, v_z + δΩ] + C_f^b [0, 0, δ_fz]. This form makes the period integral
/// T·mean obvious and costs one sin/cos per sample. Units: those of the errors (rad/s or m/s²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EquivalentError {
    /// The part that is not modulated, in b (rad/s or m/s²); T·mean is the one-period integral.
    pub mean: Vector3<f64>,
    /// Coefficient of cos θ, in b (rad/s or m/s²).
    pub cos_coef: Vector3<f64>,
    /// Coefficient of sin θ, in b (rad/s or m/s²).
    pub sin_coef: Vector3<f64>,
}

impl EquivalentError {
    /// The model of [`general_exact`] for this structure, geometry (from
    /// [`Geometry::matrices`]), sensor errors `err` = [δ_x, δ_y, δ_z] (rad/s or m/s²) and
    /// table-rate error `rate_error` = δΩ (rad/s; Traditional gyros only, else pass 0).
    pub fn new(
        structure: Structure,
        geometry: &GeometryMatrices,
        err: [f64; 3],
        rate_error: f64,
    ) -> Self {
        let (rot_g, fixed_z, d_omega) = placement(structure, err, rate_error);
        let v = geometry.c_g_s.matrix() * rot_g;
        let c_r_b = geometry.c_r_b.matrix();
        Self {
            mean: c_r_b * Vector3::new(0.0, 0.0, v.z + d_omega)
                + geometry.c_f_b.matrix() * Vector3::new(0.0, 0.0, fixed_z),
            cos_coef: c_r_b * Vector3::new(v.x, v.y, 0.0),
            sin_coef: c_r_b * Vector3::new(-v.y, v.x, 0.0),
        }
    }

    /// [`EquivalentError::new`] from a [`Geometry`] (computes its matrices once).
    pub fn from_geometry(
        structure: Structure,
        geometry: &Geometry,
        err: [f64; 3],
        rate_error: f64,
    ) -> Self {
        Self::new(structure, &geometry.matrices(), err, rate_error)
    }

    /// δ^b at table angle `theta` = Ωt (rad), in b.
    #[inline]
    pub fn at(&self, theta: f64) -> Vector3<f64> {
        let (s, c) = sin_cos(theta);
        self.mean + self.cos_coef * c + self.sin_coef * s
    }

    /// Writes δ^b(θ_k) into `out[k]` for each angle `thetas[k]` (rad); only the first
    /// min(len) entries of the two slices are used, so mismatched lengths cannot panic.
    pub fn fill(&self, thetas: &[f64], out: &mut [Vector3<f64>]) {
        for (o, &th) in out.iter_mut().zip(thetas) {
            *o = self.at(th);
        }
    }

    /// The exact integral over one full turn at rate `omega` (rad/s), T = 2π/|Ω|: T·mean
    /// (the cos and sin terms integrate to zero over any period, for either sign of Ω and any
    /// start phase). Gives eq. (9)'s and eq. (12)'s exact counterparts in the special cases.
    /// Units: rad (gyro) or m/s (accelerometer); `None` if Ω = 0.
    #[inline]
    pub fn period_integral(&self, omega: f64) -> Option<Vector3<f64>> {
        Some(self.mean * rotation_period(omega)?)
    }

    /// The exact integral ∫ δ^b dt over an interval of `duration` (s) in which θ moves
    /// linearly from `theta0` to `theta1` (rad): duration·(mean + sinc(Δ/2)(cos θ_m cos_coef +
    /// sin θ_m sin_coef)), θ_m = (θ₀ + θ₁)/2, Δ = θ₁ − θ₀, because ∫cos θ dt = (d/Δ)(sin θ₁ −
    /// sin θ₀) = d cos θ_m sinc(Δ/2) and likewise for sin. Finite for Δ → 0 (a dwell), unlike
    /// the (sin θ₁ − sin θ₀)/Ω form. Units: rad (gyro) or m/s (accelerometer).
    #[inline]
    #[cfg(test)]
    pub(crate) fn interval_integral(
        &self,
        theta0: f64,
        theta1: f64,
        duration: f64,
    ) -> Vector3<f64> {
        let (s, c) = sin_cos(0.5 * (theta0 + theta1));
        let k = sinc(0.5 * (theta1 - theta0));
        (self.mean + (self.cos_coef * c + self.sin_coef * s) * k) * duration
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::math::{DEG, DPH};

    const TILT: [f64; 3] = [1.2 * DEG, 1.3 * DEG, 1.5 * DEG];
    const W: f64 = 6.0 * DEG;
    /// Gyro errors of the two grades of §3.2, with different signs so that no term cancels.
    const GRADES: [(f64, f64, f64); 2] =
        [(0.1 * DPH, -0.1 * DPH, 0.1 * DPH), (DPH, 0.7 * DPH, -DPH)];

    /// A fixed-to-body mounting that is not the identity.
    fn c_f_b() -> Matrix3<f64> {
        Geometry {
            fixed_to_body: [0.3 * DEG, -0.2 * DEG, 0.5 * DEG],
            ..Geometry::nominal()
        }
        .c_f_b()
        .matrix()
    }

    /// ∫₀ᵀ f(φ₀ + Ωt) dt by the periodic trapezoid rule with n equally spaced points
    /// (the two end half-weights merge into one full weight). It is exact for trigonometric
    /// polynomials of degree < n in Ωt; the integrands here have degree 1, so any n ≥ 2 is
    /// exact up to rounding, ≈ n·ε·T·max|f| ≈ 1.4e-14 relative for n = 64.
    fn trapezoid_period(
        f: impl Fn(f64) -> Vector3<f64>,
        omega: f64,
        phase: f64,
        n: usize,
    ) -> Vector3<f64> {
        let t = rotation_period(omega).unwrap();
        let dt = t / n as f64;
        let mut acc = Vector3::zeros();
        for k in 0..n {
            acc += f(phase + omega * dt * k as f64);
        }
        acc * dt
    }

    /// |a − b| ≤ tol·scale componentwise-norm, with a message.
    fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64, scale: f64, what: &str) {
        let d = (a - b).norm();
        assert!(
            d <= tol * scale,
            "{what}: |{a:?} − {b:?}| = {d:e} > {tol:e}·{scale:e}"
        );
    }

    #[test]
    fn eq9_exact_period_integral_matches_quadrature() {
        // Tolerance 1e-12 relative to T·(|δω_gx|+|δω_gy|+|δω_fz|) (the size of the integrand
        // times T; x and y are exactly zero, so they need an absolute scale): the quadrature is
        // exact up to rounding (≈ 1e-14, see trapezoid_period). A closed form that used the
        // linear α δω_gx − β δω_gy instead of the exact row would be off by ≈ s²/2 ≈ 2e-3.
        let cfb = c_f_b();
        for &(gx, gy, fz) in &GRADES {
            for omega in [W, -W] {
                for phase in [0.0, 0.7, -2.3] {
                    for c in [None, Some(&cfb)] {
                        let t = rotation_period(omega).unwrap();
                        let scale = t * (gx.abs() + gy.abs() + fz.abs());
                        let num = trapezoid_period(
                            |th| case1_exact(gx, gy, fz, th, TILT, c),
                            omega,
                            phase,
                            64,
                        );
                        let closed = case1_period_exact(gx, gy, fz, TILT, omega, c).unwrap();
                        close(&num, &closed, 1e-12, scale, "eq. (9) exact");
                        if c.is_none() {
                            // x and y vanish exactly in the closed form, to rounding in quadrature.
                            assert_eq!((closed.x, closed.y), (0.0, 0.0));
                            assert!(num.x.abs() <= 1e-12 * scale && num.y.abs() <= 1e-12 * scale);
                        }
                        // The z drift from the tilt is real: it differs from δω_fz T by about
                        // α δω_gx − β δω_gy ≈ 2e-2 δω, far beyond the tolerance.
                        assert!((closed.z - fz * t).abs() > 1e-3 * scale);
                    }
                }
            }
        }
        // A coarse rule with n = 3 is already exact for these degree-1 integrands.
        let (gx, gy, fz) = GRADES[1];
        let t = rotation_period(W).unwrap();
        let num = trapezoid_period(|th| case1_exact(gx, gy, fz, th, TILT, None), W, 0.4, 3);
        close(
            &num,
            &case1_period_exact(gx, gy, fz, TILT, W, None).unwrap(),
            1e-12,
            t * 3.0 * DPH,
            "n = 3",
        );
    }

    #[test]
    fn eq12_exact_period_integral_is_fixed_z_only() {
        // Same tolerance argument as for eq. (9). Case 2 adds no z drift: the quadrature of the
        // exact eq. (10) gives δω_fz T in z and 0 in x, y, to rounding.
        let cfb = c_f_b();
        for &(gx, gy, fz) in &GRADES {
            for omega in [W, -W] {
                for phase in [0.0, 0.7, -2.3] {
                    for c in [None, Some(&cfb)] {
                        let t = rotation_period(omega).unwrap();
                        let scale = t * (gx.abs() + gy.abs() + fz.abs());
                        let num = trapezoid_period(
                            |th| case2_exact(gx, gy, fz, th, TILT, c),
                            omega,
                            phase,
                            64,
                        );
                        let closed = case2_period_exact(fz, omega, c).unwrap();
                        close(&num, &closed, 1e-12, scale, "eq. (12) exact");
                    }
                }
                // The exact closed form is exactly the printed eq. (12) for C_f^b = I.
                assert_eq!(
                    case2_period_exact(fz, omega, None),
                    case2_period_linear(fz, omega)
                );
            }
        }
    }

    #[test]
    fn printed_linear_forms_integrate_to_printed_period_forms() {
        // The paper's own step (8) → (9) and (11) → (12): quadrature of the printed linear
        // rates equals the printed integrals (tolerance as above). In (11) the z row has a and
        // b terms modulated by cos/sin that must integrate away.
        for &(gx, gy, fz) in &GRADES {
            for omega in [W, -W] {
                let scale = rotation_period(omega).unwrap() * (gx.abs() + gy.abs() + fz.abs());
                let n1 = trapezoid_period(|th| case1_linear(gx, gy, fz, th, TILT), omega, 0.7, 64);
                close(
                    &n1,
                    &case1_period_linear(gx, gy, fz, TILT, omega).unwrap(),
                    1e-12,
                    scale,
                    "(8)→(9)",
                );
                let n2 = trapezoid_period(|th| case2_linear(gx, gy, fz, th, TILT), omega, 0.7, 64);
                close(
                    &n2,
                    &case2_period_linear(fz, omega).unwrap(),
                    1e-12,
                    scale,
                    "(11)→(12)",
                );
            }
        }
    }

    #[test]
    fn linear_forms_within_second_order_bound() {
        // |exact − linear| ≤ (s²/2)(1 + s/3)·√(δω_gx² + δω_gy²) (module doc), s = Σ|tilt|;
        // for the period integrals T times that. A first-order mistake (a wrong sign or
        // symbol in (8) or (11)) would be ≈ 2·1.5°·δω ≈ 0.05·δω, twenty times the bound
        // (≈ 2.5e-3·δω); and the bound is not vacuous: the observed maximum is a sizeable
        // fraction of it.
        let mut worst1: f64 = 0.0;
        let mut worst2: f64 = 0.0;
        let mut worst9: f64 = 0.0;
        for &(gx, gy, fz) in &GRADES {
            let bound = linearization_bound(TILT, gx, gy);
            for k in 0..360 {
                let th = k as f64 * DEG + 0.123;
                let d1 = (case1_exact(gx, gy, fz, th, TILT, None)
                    - case1_linear(gx, gy, fz, th, TILT))
                .norm();
                let d2 = (case2_exact(gx, gy, fz, th, TILT, None)
                    - case2_linear(gx, gy, fz, th, TILT))
                .norm();
                assert!(d1 <= bound, "eq. (8): {d1:e} > {bound:e}");
                assert!(d2 <= bound, "eq. (11): {d2:e} > {bound:e}");
                worst1 = worst1.max(d1 / bound);
                worst2 = worst2.max(d2 / bound);
            }
            for omega in [W, -W] {
                let t = rotation_period(omega).unwrap();
                let e = case1_period_exact(gx, gy, fz, TILT, omega, None).unwrap();
                let l = case1_period_linear(gx, gy, fz, TILT, omega).unwrap();
                assert!((e - l).norm() <= bound * t, "eq. (9)");
                worst9 = worst9.max((e - l).norm() / (bound * t));
                // Sharper: expanding the third row of eq. (6), sin α cos γ + cos α sin β sin γ =
                // α + βγ + O(3) and sin α sin γ − cos α sin β cos γ = −β + αγ + O(3), so
                // exact − (9) = T(βγ δω_gx + αγ δω_gy) in z up to third-order terms, each
                // ≤ s³ in size (|α|³/6 + |α|γ²/2 + … ≤ s³): tolerance T·s³·(|δω_gx| + |δω_gy|).
                let [a, b, c] = TILT;
                let second = t * (b * c * gx + a * c * gy);
                let s3 = (a + b + c) * (a + b + c) * (a + b + c);
                assert_eq!((e.x, e.y, l.x, l.y), (0.0, 0.0, 0.0, 0.0));
                assert!(
                    ((e - l).z - second).abs() <= t * s3 * (gx.abs() + gy.abs()),
                    "second-order term of (9)"
                );
            }
        }
        assert!(
            worst1 > 0.05 && worst2 > 0.05 && worst9 > 0.05,
            "bound unexpectedly loose: {worst1}, {worst2}, {worst9}"
        );
        // Quadratic scaling: halving every tilt divides the largest difference by ≈ 4.
        let (gx, gy, fz) = GRADES[1];
        let half = [TILT[0] / 2.0, TILT[1] / 2.0, TILT[2] / 2.0];
        let maxdiff = |tilt: [f64; 3]| {
            (0..360)
                .map(|k| {
                    let th = k as f64 * DEG;
                    (case1_exact(gx, gy, fz, th, tilt, None) - case1_linear(gx, gy, fz, th, tilt))
                        .norm()
                })
                .fold(0.0, f64::max)
        };
        let ratio = maxdiff(TILT) / maxdiff(half);
        assert!((ratio - 4.0).abs() < 0.2, "ratio {ratio}");
    }

    #[test]
    fn zero_tilt_reduces_to_coincident_forms() {
        // With α = β = γ = 0 the printed matrix is exactly I (sin 0 = 0, cos 0 = 1), so eq. (7)
        // and eq. (10) must equal eq. (4) bit for bit, and the linear forms too.
        for &(gx, gy, fz) in &GRADES {
            for k in 0..37 {
                let th = k as f64 * 10.0 * DEG - 0.3;
                let eq4 = modified_gyro(gx, gy, fz, th);
                assert_eq!(case1_exact(gx, gy, fz, th, [0.0; 3], None), eq4);
                assert_eq!(case2_exact(gx, gy, fz, th, [0.0; 3], None), eq4);
                assert_eq!(case1_linear(gx, gy, fz, th, [0.0; 3]), eq4);
                assert_eq!(case2_linear(gx, gy, fz, th, [0.0; 3]), eq4);
                assert_eq!(modified_accel(gx, gy, fz, th), eq4);
                // Eq. (2)-(3): the traditional structure adds δΩ to z only.
                let eq2 = traditional_gyro([gx, gy, fz], 0.01 * DPH, th);
                assert_eq!(eq2.xy(), eq4.xy());
                assert_eq!(eq2.z, fz + 0.01 * DPH);
                assert_eq!(traditional_accel([gx, gy, fz], th), eq4);
            }
        }
    }

    #[test]
    fn general_model_matches_special_cases_and_direct_product() {
        // Different multiplication orders of unit-norm matrices: each result is a few
        // products deep, each costing ≤ 3ε relative to |δ|, so ≈ 20ε ≈ 4e-15; tolerance 1e-14.
        let cfb = c_f_b();
        let mount = [0.3 * DEG, -0.2 * DEG, 0.5 * DEG];
        let sf = [0.8 * DEG, -1.1 * DEG, 0.4 * DEG];
        for &(gx, gy, fz) in &GRADES {
            let scale = gx.abs() + gy.abs() + fz.abs();
            let g1 = Geometry {
                tilt_gs: TILT,
                tilt_sf: [0.0; 3],
                fixed_to_body: mount,
            }
            .matrices();
            let g2 = Geometry {
                tilt_gs: [0.0; 3],
                tilt_sf: TILT,
                fixed_to_body: mount,
            }
            .matrices();
            let g0 = Geometry::nominal().matrices();
            let gall = Geometry {
                tilt_gs: TILT,
                tilt_sf: sf,
                fixed_to_body: mount,
            }
            .matrices();
            let m1 = EquivalentError::new(Structure::Modified, &g1, [gx, gy, fz], 0.5 * DPH);
            let m2 = EquivalentError::new(Structure::Modified, &g2, [gx, gy, fz], 0.5 * DPH);
            let t0 = EquivalentError::new(Structure::Traditional, &g0, [gx, gy, fz], 0.5 * DPH);
            for s in [Structure::Modified, Structure::Traditional] {
                let m = EquivalentError::new(s, &gall, [gx, gy, fz], 0.5 * DPH);
                for k in 0..36 {
                    let th = k as f64 * 10.0 * DEG + 0.05;
                    close(
                        &m.at(th),
                        &general_exact(s, &gall, [gx, gy, fz], 0.5 * DPH, th),
                        1e-14,
                        scale,
                        "poly vs direct",
                    );
                }
            }
            for k in 0..36 {
                let th = k as f64 * 10.0 * DEG + 0.05;
                close(
                    &m1.at(th),
                    &case1_exact(gx, gy, fz, th, TILT, Some(&cfb)),
                    1e-14,
                    scale,
                    "case 1",
                );
                close(
                    &m2.at(th),
                    &case2_exact(gx, gy, fz, th, TILT, Some(&cfb)),
                    1e-14,
                    scale,
                    "case 2",
                );
                close(
                    &t0.at(th),
                    &traditional_gyro([gx, gy, fz], 0.5 * DPH, th),
                    1e-14,
                    scale,
                    "eq. (2)",
                );
            }
            // Period integrals of the general model against eqs. (9)/(12) exact.
            close(
                &m1.period_integral(-W).unwrap(),
                &case1_period_exact(gx, gy, fz, TILT, -W, Some(&cfb)).unwrap(),
                1e-14,
                scale * rotation_period(W).unwrap(),
                "case 1 period",
            );
            close(
                &m2.period_integral(W).unwrap(),
                &case2_period_exact(fz, W, Some(&cfb)).unwrap(),
                1e-14,
                scale * rotation_period(W).unwrap(),
                "case 2 period",
            );
        }
    }

    #[test]
    fn general_period_integral_matches_quadrature_of_direct_product() {
        // Quadrature (n = 64, exact up to ≈ 1e-14 relative) of the direct matrix product with
        // both tilts, a body mounting and δΩ, against T·mean; tolerance 1e-12 as for eq. (9).
        let geo = Geometry {
            tilt_gs: TILT,
            tilt_sf: [0.8 * DEG, -1.1 * DEG, 0.4 * DEG],
            fixed_to_body: [0.3 * DEG, -0.2 * DEG, 0.5 * DEG],
        };
        let gm = geo.matrices();
        for s in [Structure::Modified, Structure::Traditional] {
            for &(gx, gy, fz) in &GRADES {
                let err = [gx, gy, fz];
                let m = EquivalentError::from_geometry(s, &geo, err, 0.5 * DPH);
                for omega in [W, -W] {
                    let scale = rotation_period(omega).unwrap()
                        * (gx.abs() + gy.abs() + fz.abs() + 0.5 * DPH);
                    let num = trapezoid_period(
                        |th| general_exact(s, &gm, err, 0.5 * DPH, th),
                        omega,
                        1.1,
                        64,
                    );
                    close(
                        &num,
                        &m.period_integral(omega).unwrap(),
                        1e-12,
                        scale,
                        "general period",
                    );
                    // The interval form over exactly one turn agrees (sinc(π) ≈ 4e-17).
                    let th0 = 1.1;
                    let full = m.interval_integral(
                        th0,
                        th0 + omega * rotation_period(omega).unwrap(),
                        rotation_period(omega).unwrap(),
                    );
                    close(&full, &num, 1e-12, scale, "interval over a period");
                }
            }
        }
    }

    #[test]
    fn interval_integral_matches_turntable_mean_matrix() {
        // Two independent closed forms of the same integral: this module's sinc form on the
        // trig polynomial and turntable::GeometryMatrices::c_g_b_mean on the matrix (Traditional,
        // δΩ = 0, so δ^b = C_g^b δ^g). Rounding only: tolerance 1e-14 relative. Also a dwell.
        let geo = Geometry {
            tilt_gs: TILT,
            tilt_sf: [0.8 * DEG, -1.1 * DEG, 0.4 * DEG],
            fixed_to_body: [0.3 * DEG, -0.2 * DEG, 0.5 * DEG],
        };
        let gm = geo.matrices();
        let err = [DPH, 0.7 * DPH, -DPH];
        let m = EquivalentError::new(Structure::Traditional, &gm, err, 0.0);
        let scale = 2.7 * DPH * 0.02;
        for (th0, th1) in [
            (0.3, 0.3 + W * 0.02),
            (2.0, 2.0 - W * 0.02),
            (1.0, 1.0),
            (0.0, 3.0),
        ] {
            let want = gm.c_g_b_mean(th0, th1).matrix() * Vector3::from(err) * 0.02;
            close(
                &m.interval_integral(th0, th1, 0.02),
                &want,
                1e-14,
                scale,
                "interval",
            );
        }
    }

    #[test]
    fn degenerate_inputs_do_not_panic() {
        assert_eq!(rotation_period(0.0), None);
        assert_eq!(rotation_period(f64::NAN), None);
        assert_eq!(rotation_period(f64::INFINITY), None);
        assert_eq!(rotation_period(1e-320), None);
        assert!(case1_period_exact(1.0, 1.0, 1.0, TILT, 0.0, None).is_none());
        assert!(case2_period_linear(1.0, -0.0).is_none());
        let m = EquivalentError::from_geometry(
            Structure::Modified,
            &Geometry::nominal(),
            [1.0, 2.0, 3.0],
            0.0,
        );
        assert!(m.period_integral(0.0).is_none());
        let mut out = [Vector3::zeros(); 2];
        m.fill(&[0.0, 1.0, 2.0], &mut out);
        assert_eq!(out[1], m.at(1.0));
        let mut long = [Vector3::zeros(); 4];
        m.fill(&[0.5], &mut long);
        assert_eq!((long[0], long[1]), (m.at(0.5), Vector3::zeros()));
        assert!(case1_exact(f64::NAN, 0.0, 0.0, 1.0, TILT, None).x.is_nan());
    }
}
