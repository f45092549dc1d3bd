//! Small rotation helpers local to the alignment (kept here so that the module stays
//! self-contained while the rest of the crate is being reorganised).

use crate::model::attitude::quat_from_half_rotvec;
use crate::model::math::{cos, sin, sqrt};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// The cross-product matrix [v×], so that `skew(a) * b = a × b`.
#[inline]
pub(crate) fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The unit quaternion of the rotation vector `v` (rad): the navigation's own
/// [`quat_from_half_rotvec`] of v/2 (halving is exact), so the alignment and the navigation
/// that follows it turn an increment into a rotation the same way.
#[inline]
pub(crate) fn quat_from_rotvec(v: &Vector3<f64>) -> UnitQuaternion<f64> {
    quat_from_half_rotvec(&(v * 0.5))
}

/// Rodrigues: the matrix of the rotation by `angle` (rad) about the unit axis `u`,
/// I + sin a [u×] + (1 − cos a)[u×]².
#[inline]
pub(crate) fn rodrigues(u: &Vector3<f64>, angle: f64) -> Matrix3<f64> {
    let k = skew(u);
    Matrix3::identity() + k * sin(angle) + k * k * (1.0 - cos(angle))
}

/// ∫₀ᵗ R(u, ω τ) dτ in closed form (u a unit axis, ω rad/s, t s):
/// t·I + (1 − cos ωt)/ω·[u×] + (t − sin(ωt)/ω)·[u×]². Uses the series of both brackets when
/// ωt is small, where the differences would cancel.
pub(crate) fn rodrigues_integral(u: &Vector3<f64>, omega: f64, t: f64) -> Matrix3<f64> {
    let x = omega * t;
    let (a, b) = if x.abs() < 1e-3 {
        let x2 = x * x;
        // (1 − cos x)/ω = t·(x/2 − x³/24 + x⁵/720); (t − sin x/ω) = t·(x²/6 − x⁴/120 + x⁶/5040).
        (
            t * x * (0.5 - x2 / 24.0 + x2 * x2 / 720.0),
            t * x2 * (1.0 / 6.0 - x2 / 120.0 + x2 * x2 / 5040.0),
        )
    } else {
        ((1.0 - cos(x)) / omega, t - sin(x) / omega)
    };
    let k = skew(u);
    Matrix3::identity() * t + k * a + k * k * b
}

/// The double-vector (TRIAD) attitude: the rotation C with b ≈ C·a, the first pair matched
/// exactly in direction, the second only in the plane it spans with the first. `None` when a
/// pair is parallel (no attitude follows).
pub(crate) fn triad(
    a1: &Vector3<f64>,
    a2: &Vector3<f64>,
    b1: &Vector3<f64>,
    b2: &Vector3<f64>,
) -> Option<Matrix3<f64>> {
    let frame = |v1: &Vector3<f64>, v2: &Vector3<f64>| -> Option<Matrix3<f64>> {
        let n1 = sqrt(v1.norm_squared());
        let c = v1.cross(v2);
        let nc = sqrt(c.norm_squared());
        // Relative test: a second vector within 1e-12 rad of the first carries no direction.
        if !(n1 > 0.0 && nc > 1e-12 * n1 * sqrt(v2.norm_squared())) {
            return None;
        }
        let t1 = v1 / n1;
        let t2 = c / nc;
        let t3 = t1.cross(&t2);
        Some(Matrix3::from_columns(&[t1, t2, t3]))
    };
    let fa = frame(a1, a2)?;
    let fb = frame(b1, b2)?;
    Some(fb * fa.transpose())
}

/// Re-orthonormalises a near-rotation through its quaternion (the nearest rotation to first
/// order), so that a triad's rounding does not leak into [`crate::model::frames::Rot`].
pub(crate) fn orthonormal(m: &Matrix3<f64>) -> UnitQuaternion<f64> {
    let r = nalgebra::Rotation3::from_matrix_unchecked(*m);
    UnitQuaternion::new_normalize(UnitQuaternion::from_rotation_matrix(&r).into_inner())
}
