//! Attitude: elementary rotations, roll/pitch/heading, rotation vectors.
//!
//! Conventions of this crate: n is East-North-Up, b is right-forward-up. The attitude is
//! C_b^n = R_z(−ψ) · R_x(θ) · R_y(φ), with
//! - heading ψ clockwise from north (a right turn increases it), reported in [0°, 360°);
//! - pitch θ about the body x (right) axis, nose up positive, in [−90°, 90°];
//! - roll φ about the body y (forward) axis, right wing down positive, in (−180°, 180°].
//!
//! `R_x`, `R_y`, `R_z` here are *active* rotations by a positive angle about the axis
//! (right-hand rule): `R_z(a) = [[cos a, −sin a, 0], [sin a, cos a, 0], [0, 0, 1]]`.

#[cfg(test)]
use crate::model::frames::{Frame, Quat};
use crate::model::frames::{Rot, Vec3, B, N};
use crate::model::math::{asin, atan2, sin_cos, sqrt, wrap_pi, Near, PI};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// Active rotation about x by `a` radians.
#[inline]
pub fn rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos(a);
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Active rotation about y by `a` radians.
#[inline]
pub fn rot_y(a: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos(a);
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Active rotation about z by `a` radians (eq. 1 of the paper is `rot_z(Ω t)`).
#[inline]
pub fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos(a);
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Roll, pitch and heading in radians (see the module doc for the convention).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Euler {
    /// Roll φ, rad, right wing down positive.
    pub roll: f64,
    /// Pitch θ, rad, nose up positive.
    pub pitch: f64,
    /// Heading ψ, rad, clockwise from north.
    pub heading: f64,
}

/// Euler angles of an attitude that moves in small steps, as [`Euler::from_c_b_n`] gives
/// them but with roll and heading from a [`Near`] each (pitch keeps the library's
/// `asin`, a quarter of an `atan2`): within 3.3 EPS of the exact angles of the entries,
/// against the library's ulp, and the library's own bits at each re-anchoring. A run
/// evaluates its navigated attitude at every IMU sample, where the two library `atan2` were
/// the largest cost of the error evaluation.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct EulerNear {
    roll: Near,
    heading: Near,
}

impl EulerNear {
    /// Trackers with no anchor yet: the first angles are the library's.
    pub const fn new() -> Self {
        Self {
            roll: Near::new(),
            heading: Near::new(),
        }
    }

    /// The angles of the C_b^n whose entry (row `i`, column `j`) `c` returns (see
    /// [`Euler::from_c_b_n_entries`]).
    #[inline]
    pub fn euler_from_c_b_n_entries(&mut self, c: impl Fn(usize, usize) -> f64) -> Euler {
        let (roll, heading) = (&mut self.roll, &mut self.heading);
        Euler::from_c_b_n_entries_with(c, |y, x| roll.atan2(y, x), |y, x| heading.atan2(y, x))
    }
}

impl Euler {
    /// Angles in radians.
    pub const fn new(roll: f64, pitch: f64, heading: f64) -> Self {
        Self {
            roll,
            pitch,
            heading,
        }
    }

    /// C_b^n = R_z(−ψ) R_x(θ) R_y(φ), written out.
    #[inline]
    pub fn to_c_b_n(&self) -> Rot<B, N> {
        self.trig().c_b_n()
    }

    /// The sines and cosines of the three angles (computed once, shared by every use).
    #[inline]
    pub fn trig(&self) -> EulerTrig {
        EulerTrig::from_sin_cos(
            sin_cos(self.roll),
            sin_cos(self.pitch),
            sin_cos(self.heading),
        )
    }

    /// The same attitude with roll in (−π, π] and heading in [0, 2π); pitch is kept (it is
    /// validated to stay within ±89°, where no other representation is needed).
    #[inline]
    pub fn normalized(&self) -> Self {
        let mut heading = wrap_pi(self.heading);
        if heading < 0.0 {
            heading += 2.0 * PI;
        }
        if heading >= 2.0 * PI {
            heading -= 2.0 * PI;
        }
        Self {
            roll: wrap_pi(self.roll),
            pitch: self.pitch,
            heading,
        }
    }

    /// Roll, pitch, heading of C_b^n; heading in [0, 2π), roll in (−π, π].
    pub fn from_c_b_n(c: &Rot<B, N>) -> Self {
        let m = c.matrix();
        Self::from_c_b_n_entries(|i, j| m[(i, j)])
    }

    /// As [`Euler::from_c_b_n`], from a function that returns entry (row `i`, column `j`) of
    /// C_b^n. The angles read five of the nine entries, (2, 0), (2, 1), (2, 2), (0, 1) and
    /// (1, 1), each once, so a caller that has C_b^n as a product can compute just those
    /// (the error evaluation of every IMU sample does).
    #[inline]
    pub fn from_c_b_n_entries(c: impl Fn(usize, usize) -> f64) -> Self {
        Self::from_c_b_n_entries_with(c, atan2, atan2)
    }

    /// As [`Euler::from_c_b_n_entries`], with the arc tangents of roll and of heading given
    /// (`roll_atan2(y, x)`, `heading_atan2(y, x)`): the one statement of the formula, for
    /// `EulerNear`'s trackers as for the library's `atan2`.
    #[inline]
    pub fn from_c_b_n_entries_with(
        c: impl Fn(usize, usize) -> f64,
        roll_atan2: impl FnOnce(f64, f64) -> f64,
        heading_atan2: impl FnOnce(f64, f64) -> f64,
    ) -> Self {
        let pitch = asin(c(2, 1).clamp(-1.0, 1.0));
        let roll = roll_atan2(-c(2, 0), c(2, 2));
        let mut heading = heading_atan2(c(0, 1), c(1, 1));
        if heading < 0.0 {
            heading += 2.0 * PI;
        }
        if heading >= 2.0 * PI {
            heading -= 2.0 * PI;
        }
        Self {
            roll,
            pitch,
            heading,
        }
    }

    /// Body angular rate of b against n, in b, for these angles and their time derivatives.
    pub fn rates_to_omega_nb_b(
        &self,
        roll_rate: f64,
        pitch_rate: f64,
        heading_rate: f64,
    ) -> Vec3<B> {
        self.trig().omega_nb_b(roll_rate, pitch_rate, heading_rate)
    }
}

/// Sines and cosines of roll (r), pitch (p) and heading (h).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerTrig {
    /// sin φ.
    pub sr: f64,
    /// cos φ.
    pub cr: f64,
    /// sin θ.
    pub sp: f64,
    /// cos θ.
    pub cp: f64,
    /// sin ψ.
    pub sh: f64,
    /// cos ψ.
    pub ch: f64,
}

impl EulerTrig {
    /// From the (sin, cos) pairs of roll, pitch and heading, however they were computed.
    #[inline]
    pub fn from_sin_cos(roll: (f64, f64), pitch: (f64, f64), heading: (f64, f64)) -> Self {
        Self {
            sr: roll.0,
            cr: roll.1,
            sp: pitch.0,
            cp: pitch.1,
            sh: heading.0,
            ch: heading.1,
        }
    }

    /// C_b^n = R_z(−ψ) R_x(θ) R_y(φ).
    #[inline]
    pub fn c_b_n(&self) -> Rot<B, N> {
        let EulerTrig {
            sr,
            cr,
            sp,
            cp,
            sh,
            ch,
        } = *self;
        // R_x(θ) R_y(φ) = [[cφ, 0, sφ], [sθ sφ, cθ, −sθ cφ], [−cθ sφ, sθ, cθ cφ]]
        // R_z(−ψ) = [[cψ, sψ, 0], [−sψ, cψ, 0], [0, 0, 1]]
        let m = Matrix3::new(
            ch * cr + sh * sp * sr,
            sh * cp,
            ch * sr - sh * sp * cr,
            -sh * cr + ch * sp * sr,
            ch * cp,
            -sh * sr - ch * sp * cr,
            -cp * sr,
            sp,
            cp * cr,
        );
        Rot::from_matrix_unchecked(m)
    }

    /// The body forward axis in n: C_b^n · [0, 1, 0]ᵀ = [sin ψ cos θ, cos ψ cos θ, sin θ].
    #[inline]
    pub fn forward_n(&self) -> Vec3<N> {
        Vec3::new(self.sh * self.cp, self.ch * self.cp, self.sp)
    }

    /// ω_nb^b = R_y(φ)ᵀ R_x(θ)ᵀ [0, 0, −ψ̇] + R_y(φ)ᵀ [θ̇, 0, 0] + [0, φ̇, 0]
    /// (heading turns about −z because it is clockwise from north), rad/s.
    #[inline]
    pub fn omega_nb_b(&self, roll_rate: f64, pitch_rate: f64, heading_rate: f64) -> Vec3<B> {
        // R_x(θ)ᵀ [0,0,−ψ̇] = [0, −sθ ψ̇, −cθ ψ̇]; then R_y(φ)ᵀ [x, y, z] = [cφ x − sφ z, y, sφ x + cφ z].
        let hy = -self.sp * heading_rate;
        let hz = -self.cp * heading_rate;
        Vec3::new(
            self.cr * pitch_rate - self.sr * hz,
            hy + roll_rate,
            self.sr * pitch_rate + self.cr * hz,
        )
    }
}

/// Difference of two angles wrapped to (−π, π] (for errors: `a − b`).
#[inline]
pub fn angle_diff(a: f64, b: f64) -> f64 {
    wrap_pi(a - b)
}

/// The quaternion of a rotation vector `phi` (axis · angle, rad), exact for any angle.
#[inline]
#[cfg(test)]
pub fn quat_from_rotvec(phi: &Vector3<f64>) -> UnitQuaternion<f64> {
    // Halving is exact (a power of two), so this is the same to the bit as evaluating the
    // series in |φ|² with the constants four times smaller.
    quat_from_half_rotvec(&(phi * 0.5))
}

/// The quaternion of the rotation vector 2·`h` (half the angle along the axis, rad): [cos|h|,
/// (sin|h|/|h|)·h], exact for any angle. Equal to the bit to [`quat_from_rotvec`] of 2h; for a
/// caller that has the half vector anyway (the strapdown update), it saves the halving and
/// the factor ½ of sin(|φ|/2)/|φ|.
#[inline]
pub fn quat_from_half_rotvec(h: &Vector3<f64>) -> UnitQuaternion<f64> {
    let n2 = h.norm_squared();
    let (s, c) = if n2 < 2.5e-5 {
        // Below |h| = 0.005 rad (|φ| = 0.01 rad: every IMU interval of a vehicle) the series is
        // exact to well under an ulp — the first neglected terms are |h|⁸/9! and |h|⁸/8!,
        // < 1e-20 — and avoids a sine, a cosine and a square root per update.
        // Horner's rule on the Taylor coefficients, three products and three sums each (by
        // reciprocal constants: a division costs ten times a product here).
        let s = 1.0 - n2 * (1.0 / 6.0 - n2 * (1.0 / 120.0 - n2 * (1.0 / 5040.0)));
        let c = 1.0 - n2 * (0.5 - n2 * (1.0 / 24.0 - n2 * (1.0 / 720.0)));
        (s, c)
    } else {
        half_angle_trig(n2)
    };
    UnitQuaternion::new_unchecked(Quaternion::new(c, s * h.x, s * h.y, s * h.z))
}

/// (sin|h|/|h|, cos|h|) from |h|² by the library's sine and cosine: out of line and cold, so
/// that the strapdown update, which inlines [`quat_from_half_rotvec`], does not spill its live
/// values on the common path for this call (as [`Near`]'s anchoring).
#[cold]
#[inline(never)]
fn half_angle_trig(n2: f64) -> (f64, f64) {
    let n = sqrt(n2);
    let (sh, ch) = sin_cos(n);
    (sh / n, ch)
}

/// The rotation vector of a unit quaternion (inverse of [`quat_from_rotvec`]), angle in [0, π].
pub fn rotvec_from_quat(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let mut w = q.w;
    let mut v = q.imag();
    if w < 0.0 {
        w = -w;
        v = -v;
    }
    let s = v.norm();
    if s < 1e-12 {
        return v * 2.0;
    }
    let angle = 2.0 * atan2(s, w);
    v * (angle / s)
}

/// The small-angle attitude error φ of a computed rotation against the true one, resolved in
/// the destination frame: `C_computed = (I − φ×) C_true` to first order (φ = rotation vector of
/// C_true · C_computedᵀ).
#[cfg(test)]
pub fn rot_error<From: Frame, To: Frame>(
    computed: &Rot<From, To>,
    truth: &Rot<From, To>,
) -> Vec3<To> {
    let c: Rot<To, To> = *truth * computed.transpose();
    Vec3::from_raw(rotvec_from_quat(&c.to_quat().quaternion()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::math::DEG;

    /// [`EulerNear`] follows an attitude that turns as a vehicle's does (heading through
    /// north and south, roll through ±π/2, steps up to 3 mrad a sample) within the bounds of
    /// [`Near::atan2`] of [`Euler::from_c_b_n`], and starts on its bits. Roll: 3.3 EPS (the
    /// tracker's error) + 2 EPS (the library's ulp at |θ| ≤ π) = 5.3 EPS. Heading: the same,
    /// plus the rounding of the shift into [0, 2π) on each side, ulp(2π)/2 = 2 EPS each, so
    /// 9.3 EPS, compared modulo 2π (at north one side may land just below 2π and the other
    /// just above 0: the same direction, as the errors take it). Pitch is the library's
    /// `asin` in both, so the same bits.
    #[test]
    fn tracked_angles_are_the_librarys_to_a_few_ulp() {
        let mut near = EulerNear::new();
        let mut worst = 0.0f64;
        for k in 0..20_000 {
            let t = k as f64;
            let e = Euler::new(
                1.6 * (1e-3 * t).sin(),
                0.4 * (7e-4 * t).cos(),
                3e-3 * t + 0.2 * (2e-3 * t).sin(),
            );
            let m = e.to_c_b_n().matrix();
            let got = near.euler_from_c_b_n_entries(|i, j| m[(i, j)]);
            let want = Euler::from_c_b_n(&e.to_c_b_n());
            if k == 0 {
                assert_eq!(got, want, "the first angles are the library's");
            }
            assert_eq!(got.pitch.to_bits(), want.pitch.to_bits());
            let d_roll = (got.roll - want.roll).abs();
            let d_heading = wrap_pi(got.heading - want.heading).abs();
            assert!(d_roll <= 5.3 * f64::EPSILON, "roll at {k}: {d_roll:e}");
            assert!(
                d_heading <= 9.3 * f64::EPSILON,
                "heading at {k}: {d_heading:e}"
            );
            assert!((0.0..2.0 * PI).contains(&got.heading));
            worst = worst.max(d_roll).max(d_heading);
        }
        // The series differs from the library somewhere; `reference-math` is the library.
        assert_eq!(worst > 0.0, !cfg!(feature = "reference-math"), "{worst:e}");
    }

    #[test]
    fn euler_round_trip_and_axes() {
        let e = Euler::new(10.0 * DEG, -20.0 * DEG, 300.0 * DEG);
        let c = e.to_c_b_n();
        // Exact composition of the elementary rotations.
        let direct = rot_z(-e.heading) * rot_x(e.pitch) * rot_y(e.roll);
        assert!((c.matrix() - direct).norm() < 1e-15);
        let back = Euler::from_c_b_n(&c);
        assert!((back.roll - e.roll).abs() < 1e-14);
        assert!((back.pitch - e.pitch).abs() < 1e-14);
        assert!((back.heading - e.heading).abs() < 1e-13);
        // Heading 90°, level: the forward axis points east.
        let east = Euler::new(0.0, 0.0, 90.0 * DEG).to_c_b_n() * Vec3::<B>::new(0.0, 1.0, 0.0);
        assert!((east.raw() - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-15);
        // Roll positive: the right wing (x) goes down.
        let wing = Euler::new(30.0 * DEG, 0.0, 0.0).to_c_b_n() * Vec3::<B>::new(1.0, 0.0, 0.0);
        assert!(wing.z() < 0.0);
    }

    #[test]
    fn euler_rates_match_numerical_derivative() {
        // ω_nb^b from the formula against ω× = C_n^b Ċ_b^n by central difference;
        // the difference is O(h²) ≈ 1e-10 for h = 1e-5 and unit-order rates.
        let e = Euler::new(0.3, -0.2, 1.0);
        let (rr, pr, hr) = (0.05, -0.03, 0.07);
        let h = 1e-5;
        let at = |t: f64| {
            Euler::new(e.roll + rr * t, e.pitch + pr * t, e.heading + hr * t)
                .to_c_b_n()
                .matrix()
        };
        let cdot = (at(h) - at(-h)) / (2.0 * h);
        let w = at(0.0).transpose() * cdot;
        let omega = e.rates_to_omega_nb_b(rr, pr, hr);
        assert!((Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]) - omega.raw()).norm() < 1e-9);
    }

    #[test]
    fn rot_error_is_the_rotation_vector_between_the_two() {
        // C_computed = exp(−φ×) C_true, so C_true C_computedᵀ = exp(φ×) and the error is φ,
        // resolved in n; exact up to the rounding of unit-size products (1e-15).
        let truth = Euler::new(10.0 * DEG, -20.0 * DEG, 300.0 * DEG).to_c_b_n();
        let phi = Vector3::new(1e-3, -2e-3, 5e-4);
        let tilt: Quat<N, N> = Quat::from_unit_unchecked(quat_from_rotvec(&-phi));
        let computed = tilt.to_rot() * truth;
        assert!((rot_error(&computed, &truth).raw() - phi).norm() < 1e-15);
        assert!(rot_error(&truth, &truth).norm() < 1e-15);
    }

    #[test]
    fn half_rotvec_quat_matches_the_closed_form_on_both_branches() {
        // The series' truncation is < 1e-19 relative (see quat_from_half_rotvec), so it agrees
        // with the library's sine and cosine to their rounding: c = 1 − n²·(…) to half an ulp
        // of 1 plus the library's ulp, 2ε; s·h to a few roundings of relative ε (the series,
        // the product, the direction's own rounding), 4ε relative. Both branches and their
        // boundary (|φ| = 0.01) are visited.
        for n in [1e-12, 3e-7, 1e-4, 3e-3, 9.99e-3, 1e-2, 1.01e-2, 0.3, 3.1] {
            let phi = Vector3::new(0.6, -0.48, 0.64) * n;
            let q = quat_from_half_rotvec(&(phi * 0.5));
            let (sh, ch) = sin_cos(0.5 * n);
            assert!(
                (q.w - ch).abs() <= 2.0 * f64::EPSILON,
                "{n}: {} vs {ch}",
                q.w
            );
            for (got, d) in [(q.i, 0.6), (q.j, -0.48), (q.k, 0.64)] {
                let want = d * sh;
                assert!((got - want).abs() <= 4.0 * f64::EPSILON * want.abs(), "{n}");
            }
            assert_eq!(quat_from_rotvec(&phi), q);
        }
    }

    #[test]
    fn rotvec_quat_round_trip() {
        let phi = Vector3::new(0.3, -1.2, 0.7);
        let q = quat_from_rotvec(&phi);
        assert!((rotvec_from_quat(&q) - phi).norm() < 1e-14);
        let tiny = Vector3::new(1e-9, 2e-9, -3e-9);
        assert!((rotvec_from_quat(&quat_from_rotvec(&tiny)) - tiny).norm() < 1e-22);
        // The series branch (|φ| < 0.01) agrees with the closed form to rounding.
        for n in [1e-6, 1e-4, 3e-3, 9.9e-3] {
            let phi = Vector3::new(0.6, -0.48, 0.64) * n;
            let q = quat_from_rotvec(&phi);
            let (sh, ch) = (0.5 * n).sin_cos();
            assert!((q.w - ch).abs() < 2.0 * f64::EPSILON, "{n}");
            assert!((q.i - 0.6 * sh).abs() < 2.0 * f64::EPSILON * sh, "{n}");
        }
    }
}
