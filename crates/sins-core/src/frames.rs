//! Coordinate frames as types.
//!
//! Every vector knows the frame it is resolved in and every rotation knows which frame it maps
//! from and to, so that a turntable matrix cannot be applied to a vector in the wrong frame:
//!
//! ```compile_fail
//! use sins_core::frames::{Rot, Vec3, G, S, B};
//! let c_g_s: Rot<G, S> = Rot::identity();
//! let omega_b: Vec3<B> = Vec3::zeros();
//! let _ = c_g_s * omega_b; // C_g^s takes vectors in g, not in b: does not compile
//! ```
//!
//! The frames of this crate (DESIGN.md):
//! - [`N`]: navigation frame, local level East-North-Up at the vehicle.
//! - [`B`]: body frame, x right, y forward, z up.
//! - [`F`]: fixed layer of the turntable (carries the z gyro and z accelerometer in the
//!   paper's "modified" structure), related to b by the mounting of the turntable.
//! - [`R`]: bearing frame, fixed to f, whose z axis is the axis the table turns about; the
//!   paper's s-f misalignment (a, b, c, eq. 10) is the rotation from r to f.
//! - [`S`]: rotating layer, turned from r by the table angle θ about z (eq. 1).
//! - [`G`]: gyro (sensor) frame on the rotating layer; the g-s misalignment (α, β, γ, eq. 6)
//!   is the rotation from g to s.
//!
//! A rotation `Rot<A, B>` is the direction cosine matrix written C_a^b in the literature:
//! `v_b = C_a^b · v_a`.

use core::marker::PhantomData;
use core::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// A coordinate frame marker.
pub trait Frame: Copy + Clone + core::fmt::Debug + 'static {
    /// Short name used in messages, e.g. `"n"`.
    const NAME: &'static str;
}

macro_rules! frame {
    ($(#[$doc:meta])* $name:ident, $s:literal) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct $name;
        impl Frame for $name {
            const NAME: &'static str = $s;
        }
    };
}

frame!(
    /// Navigation frame: local-level East-North-Up.
    N,
    "n"
);
frame!(
    /// Body frame: x right, y forward, z up.
    B,
    "b"
);
frame!(
    /// Fixed layer of the turntable.
    F,
    "f"
);
frame!(
    /// Bearing frame: fixed to f, the table turns about its z axis.
    R,
    "r"
);
frame!(
    /// Rotating layer of the turntable.
    S,
    "s"
);
frame!(
    /// Sensor (gyro) frame on the rotating layer.
    G,
    "g"
);

/// A 3-vector resolved in frame `F`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3<Fr: Frame> {
    /// Components along the x, y, z axes of the frame.
    pub v: Vector3<f64>,
    _frame: PhantomData<Fr>,
}

impl<Fr: Frame> Vec3<Fr> {
    /// A vector from its components in `F`.
    #[inline]
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Self {
            v: Vector3::new(x, y, z),
            _frame: PhantomData,
        }
    }
    /// Wraps raw components that are known to be in `F`.
    #[inline]
    pub const fn from_raw(v: Vector3<f64>) -> Self {
        Self {
            v,
            _frame: PhantomData,
        }
    }
    /// The zero vector.
    #[inline]
    pub fn zeros() -> Self {
        Self::from_raw(Vector3::zeros())
    }
    /// Cross product in the same frame.
    #[inline]
    pub fn cross(&self, o: &Self) -> Self {
        Self::from_raw(self.v.cross(&o.v))
    }
    /// Dot product.
    #[inline]
    pub fn dot(&self, o: &Self) -> f64 {
        self.v.dot(&o.v)
    }
    /// Euclidean norm.
    #[inline]
    pub fn norm(&self) -> f64 {
        self.v.norm()
    }
    /// x component.
    #[inline]
    pub fn x(&self) -> f64 {
        self.v.x
    }
    /// y component.
    #[inline]
    pub fn y(&self) -> f64 {
        self.v.y
    }
    /// z component.
    #[inline]
    pub fn z(&self) -> f64 {
        self.v.z
    }
}

impl<Fr: Frame> Add for Vec3<Fr> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::from_raw(self.v + o.v)
    }
}
impl<Fr: Frame> Sub for Vec3<Fr> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::from_raw(self.v - o.v)
    }
}
impl<Fr: Frame> AddAssign for Vec3<Fr> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.v += o.v;
    }
}
impl<Fr: Frame> SubAssign for Vec3<Fr> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        self.v -= o.v;
    }
}
impl<Fr: Frame> Neg for Vec3<Fr> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::from_raw(-self.v)
    }
}
impl<Fr: Frame> Mul<f64> for Vec3<Fr> {
    type Output = Self;
    #[inline]
    fn mul(self, k: f64) -> Self {
        Self::from_raw(self.v * k)
    }
}

/// A rotation from frame `A` to frame `B2`: the direction cosine matrix C_a^b.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rot<A: Frame, B2: Frame> {
    /// The orthonormal matrix; `v_b = m · v_a`.
    pub m: Matrix3<f64>,
    _f: PhantomData<(A, B2)>,
}

impl<A: Frame, B2: Frame> Rot<A, B2> {
    /// Wraps a matrix that is known to be C_a^b. Orthonormality is the caller's promise.
    #[inline]
    pub const fn from_matrix_unchecked(m: Matrix3<f64>) -> Self {
        Self { m, _f: PhantomData }
    }
    /// The identity: frames `A` and `B2` coincide.
    #[inline]
    pub fn identity() -> Self {
        Self::from_matrix_unchecked(Matrix3::identity())
    }
    /// The inverse rotation C_b^a = (C_a^b)ᵀ.
    #[inline]
    pub fn transpose(&self) -> Rot<B2, A> {
        Rot::from_matrix_unchecked(self.m.transpose())
    }
    /// As a unit quaternion, by Shepperd's method (closed form, exact for an orthonormal
    /// matrix; nalgebra's `from_matrix` iterates and was a hot spot of the MCAP writer).
    #[inline]
    pub fn to_quat(&self) -> Quat<A, B2> {
        let m = &self.m;
        let (m00, m11, m22) = (m[(0, 0)], m[(1, 1)], m[(2, 2)]);
        let tr = m00 + m11 + m22;
        // Pivot on the largest of 4w², 4x², 4y², 4z² so the square root is never small.
        let q = if tr >= m00 && tr >= m11 && tr >= m22 {
            let s = 2.0 * crate::math::sqrt(1.0 + tr);
            Quaternion::new(
                0.25 * s,
                (m[(2, 1)] - m[(1, 2)]) / s,
                (m[(0, 2)] - m[(2, 0)]) / s,
                (m[(1, 0)] - m[(0, 1)]) / s,
            )
        } else if m00 >= m11 && m00 >= m22 {
            let s = 2.0 * crate::math::sqrt(1.0 + m00 - m11 - m22);
            Quaternion::new(
                (m[(2, 1)] - m[(1, 2)]) / s,
                0.25 * s,
                (m[(0, 1)] + m[(1, 0)]) / s,
                (m[(0, 2)] + m[(2, 0)]) / s,
            )
        } else if m11 >= m22 {
            let s = 2.0 * crate::math::sqrt(1.0 + m11 - m00 - m22);
            Quaternion::new(
                (m[(0, 2)] - m[(2, 0)]) / s,
                (m[(0, 1)] + m[(1, 0)]) / s,
                0.25 * s,
                (m[(1, 2)] + m[(2, 1)]) / s,
            )
        } else {
            let s = 2.0 * crate::math::sqrt(1.0 + m22 - m00 - m11);
            Quaternion::new(
                (m[(1, 0)] - m[(0, 1)]) / s,
                (m[(0, 2)] + m[(2, 0)]) / s,
                (m[(1, 2)] + m[(2, 1)]) / s,
                0.25 * s,
            )
        };
        Quat::from_unit_unchecked(UnitQuaternion::new_normalize(q))
    }
}

impl<A: Frame, B2: Frame> Mul<Vec3<A>> for Rot<A, B2> {
    type Output = Vec3<B2>;
    #[inline]
    fn mul(self, v: Vec3<A>) -> Vec3<B2> {
        Vec3::from_raw(self.m * v.v)
    }
}
impl<A: Frame, B2: Frame, C: Frame> Mul<Rot<C, A>> for Rot<A, B2> {
    type Output = Rot<C, B2>;
    #[inline]
    fn mul(self, o: Rot<C, A>) -> Rot<C, B2> {
        Rot::from_matrix_unchecked(self.m * o.m)
    }
}

/// A rotation from frame `A` to frame `B2` as a unit quaternion (same meaning as [`Rot`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quat<A: Frame, B2: Frame> {
    /// The unit quaternion; `v_b = q ⊗ v_a ⊗ q*`.
    pub q: UnitQuaternion<f64>,
    _f: PhantomData<(A, B2)>,
}

impl<A: Frame, B2: Frame> Quat<A, B2> {
    /// Wraps a quaternion that is known to rotate a into b.
    #[inline]
    pub const fn from_unit_unchecked(q: UnitQuaternion<f64>) -> Self {
        Self { q, _f: PhantomData }
    }
    /// The identity.
    #[inline]
    pub fn identity() -> Self {
        Self::from_unit_unchecked(UnitQuaternion::identity())
    }
    /// As a direction cosine matrix.
    #[inline]
    pub fn to_rot(&self) -> Rot<A, B2> {
        Rot::from_matrix_unchecked(*self.q.to_rotation_matrix().matrix())
    }
    /// The inverse rotation.
    #[inline]
    pub fn inverse(&self) -> Quat<B2, A> {
        Quat::from_unit_unchecked(self.q.inverse())
    }
}

impl<A: Frame, B2: Frame, C: Frame> Mul<Quat<C, A>> for Quat<A, B2> {
    type Output = Quat<C, B2>;
    #[inline]
    fn mul(self, o: Quat<C, A>) -> Quat<C, B2> {
        Quat::from_unit_unchecked(self.q * o.q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shepperd_quaternion_matches_the_matrix() {
        // Rotations through every pivot branch: the quaternion's matrix equals the input to
        // rounding (a few ulps of unit-size entries).
        let axes = [
            Vector3::new(0.3, -0.5, 0.8),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(0.0, 0.0, 1.0),
        ];
        for a in axes {
            for angle in [0.0, 0.3, 2.0, 3.1, core::f64::consts::PI] {
                let q0 = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(a), angle);
                let r: Rot<B, N> = Rot::from_matrix_unchecked(*q0.to_rotation_matrix().matrix());
                let back = r.to_quat().to_rot();
                assert!((back.m - r.m).norm() < 1e-14, "{a:?} {angle}");
            }
        }
    }
}
