//! Coordinate frames as types.
//!
//! Every vector knows the frame it is resolved in and every rotation knows which frame it maps
//! from and to, so that using a matrix on a vector of the wrong frame, or chaining two
//! rotations in the wrong order, is a compile error instead of a wrong number.
//!
//! # The frames
//! - [`N`]: navigation frame, local level East-North-Up at the vehicle.
//! - [`B`]: body frame, x right, y forward, z up.
//! - [`F`]: fixed layer of the turntable (it carries the z gyro and z accelerometer in the
//!   paper's "modified" structure), mounted in b by three small angles.
//! - [`R`]: bearing frame, fixed to f, whose z axis is the axis the table turns about; the
//!   paper's s-f misalignment (a, b, c, eq. 10) is the rotation from r to f.
//! - [`S`]: rotating layer, turned from r by the table angle θ about z (eq. 1).
//! - [`G`]: gyro (sensor) frame on the rotating layer; the g-s misalignment (α, β, γ, eq. 6)
//!   is the rotation from g to s.
//!
//! # The types
//! Every frame parameter is spelled the same way: a vector is `Vec3<In>`, a map is
//! `<From, To>`, and a composition `<Mid, To> * <From, Mid>` gives `<From, To>`.
//! - [`Vec3<In>`]: the components of a vector along the axes of frame `In`.
//! - [`Rot<From, To>`]: a proper rotation, the direction cosine matrix written C_from^to in
//!   the literature: `v_to = C · v_from`. It is orthonormal by construction (built from
//!   angles in `crate::model::attitude` and `crate::table::turntable`, from a unit quaternion, or by
//!   [`Rot::from_matrix_unchecked`], whose caller promises it), so its inverse is its
//!   transpose ([`Rot::transpose`] gives `Rot<To, From>`) and it has a quaternion.
//! - [`Quat<From, To>`]: the same rotation as a unit quaternion.
//! - [`LinearMap<From, To>`]: any linear map from vectors in `From` to vectors in `To`, such
//!   as the mean of a turning rotation over an interval
//!   ([`crate::table::turntable::GeometryMatrices::c_g_b_mean`]), whose turning columns are shortened
//!   by sinc(Δθ/2). It maps vectors and composes with rotations, but it is not a rotation: it
//!   has no transpose-as-inverse and no quaternion, and it does not convert into a [`Rot`].
//!
//! The matrices inside are reached by [`Vec3::raw`], [`Rot::matrix`], [`Quat::quaternion`]
//! and [`LinearMap::matrix`]; the fields are private, so that the only way to make a `Rot` of
//! a matrix is the constructor that says what its caller promises.
//!
//! # What does not compile
//! Each misuse of this domain below is a `compile_fail` test, followed by its twin that must
//! compile (so the failure is the misuse, not the setup).
//!
//! **A turntable matrix applied to a vector of another frame.** C_g^s takes vectors in g; a
//! body rate is in b:
//! ```compile_fail,E0277
//! use sins_core::frames::{Vec3, B, S};
//! use sins_core::Geometry;
//! let geo = Geometry { tilt_gs: [1e-3, 2e-3, 3e-3], ..Geometry::nominal() };
//! let omega_ib_b = Vec3::<B>::new(0.0, 0.0, 1e-4);
//! let _: Vec3<S> = geo.c_g_s() * omega_ib_b;
//! ```
//! ```
//! use sins_core::frames::{Vec3, G, S};
//! use sins_core::Geometry;
//! let geo = Geometry { tilt_gs: [1e-3, 2e-3, 3e-3], ..Geometry::nominal() };
//! let omega_ig_g = Vec3::<G>::new(0.0, 0.0, 1e-4);
//! let _: Vec3<S> = geo.c_g_s() * omega_ig_g;
//! ```
//!
//! **The fixed layer's mounting applied to a rotating-layer vector.** C_f^b carries the
//! fixed-layer sensors (f) into b, not the rotating ones (g):
//! ```compile_fail,E0277
//! use sins_core::frames::{Vec3, B, G};
//! use sins_core::Geometry;
//! let gm = Geometry::nominal().matrices();
//! let _: Vec3<B> = gm.c_f_b * Vec3::<G>::new(0.0, 0.0, 1e-9);
//! ```
//! ```
//! use sins_core::frames::{Vec3, B, F};
//! use sins_core::Geometry;
//! let gm = Geometry::nominal().matrices();
//! let _: Vec3<B> = gm.c_f_b * Vec3::<F>::new(0.0, 0.0, 1e-9);
//! ```
//!
//! **Composing in the wrong order.** C_s^n = C_b^n · C_s^b; the product C_s^b · C_b^n has
//! no meaning (its inner frames s… b, b… n do not meet):
//! ```compile_fail,E0277
//! use sins_core::Euler;
//! use sins_core::{Geometry, GeometryMatrices};
//! let gm = Geometry::nominal().matrices();
//! let c_b_n = Euler::new(0.0, 0.0, 1.0).to_c_b_n();
//! let c_s_b = gm.c_r_b * GeometryMatrices::c_s_r(0.5);
//! let _ = c_s_b * c_b_n;
//! ```
//! ```
//! use sins_core::Euler;
//! use sins_core::frames::{Rot, N, S};
//! use sins_core::{Geometry, GeometryMatrices};
//! let gm = Geometry::nominal().matrices();
//! let c_b_n = Euler::new(0.0, 0.0, 1.0).to_c_b_n();
//! let c_s_b = gm.c_r_b * GeometryMatrices::c_s_r(0.5);
//! let _: Rot<S, N> = c_b_n * c_s_b;
//! ```
//!
//! **The turntable chain out of order.** C_g^b(θ) = C_f^b C_r^f R_z(θ) C_g^s: the table turn
//! R_z(θ) = C_s^r acts between r and s, so it cannot follow C_g^s:
//! ```compile_fail,E0277
//! use sins_core::{Geometry, GeometryMatrices};
//! let geo = Geometry::nominal();
//! let c_s_r = GeometryMatrices::c_s_r(0.5);
//! let _ = geo.c_f_b() * geo.c_r_f() * geo.c_g_s() * c_s_r;
//! ```
//! ```
//! use sins_core::frames::{Rot, B, G};
//! use sins_core::{Geometry, GeometryMatrices};
//! let geo = Geometry::nominal();
//! let c_s_r = GeometryMatrices::c_s_r(0.5);
//! let _: Rot<G, B> = geo.c_f_b() * geo.c_r_f() * c_s_r * geo.c_g_s();
//! ```
//!
//! **Quaternions compose in the same order.** q_g^n = q_b^n ⊗ q_g^b, not q_g^b ⊗ q_b^n:
//! ```compile_fail,E0308
//! use sins_core::Euler;
//! use sins_core::Geometry;
//! let q_b_n = Euler::new(0.0, 0.0, 1.0).to_c_b_n().to_quat();
//! let q_g_b = Geometry::nominal().matrices().c_g_b(0.5).to_quat();
//! let _ = q_g_b * q_b_n;
//! ```
//! ```
//! use sins_core::Euler;
//! use sins_core::frames::{Quat, G, N};
//! use sins_core::Geometry;
//! let q_b_n = Euler::new(0.0, 0.0, 1.0).to_c_b_n().to_quat();
//! let q_g_b = Geometry::nominal().matrices().c_g_b(0.5).to_quat();
//! let _: Quat<G, N> = q_b_n * q_g_b;
//! ```
//!
//! **Transposing gives the reverse type.** (C_g^s)ᵀ = C_s^g is a `Rot<S, G>`: it cannot be
//! kept as a `Rot<G, S>`,
//! ```compile_fail,E0308
//! use sins_core::frames::{Rot, G, S};
//! use sins_core::Geometry;
//! let c_g_s = Geometry::nominal().c_g_s();
//! let _: Rot<G, S> = c_g_s.transpose();
//! ```
//! nor applied to a vector in g;
//! ```compile_fail,E0277
//! use sins_core::frames::{Vec3, G};
//! use sins_core::Geometry;
//! let c_g_s = Geometry::nominal().c_g_s();
//! let _ = c_g_s.transpose() * Vec3::<G>::new(0.0, 0.0, 1.0);
//! ```
//! it takes vectors in s, as the spin axis [`crate::table::turntable::Geometry::spin_axis_g`] needs:
//! ```
//! use sins_core::frames::{Rot, Vec3, G, S};
//! use sins_core::Geometry;
//! let c_g_s = Geometry::nominal().c_g_s();
//! let c_s_g: Rot<S, G> = c_g_s.transpose();
//! let _: Vec3<G> = c_s_g * Vec3::<S>::new(0.0, 0.0, 1.0);
//! ```
//!
//! **An averaged map is not a rotation.** The mean of C_g^b(θ) over an interval in which the
//! table turns has shortened columns: it cannot be kept as a rotation,
//! ```compile_fail,E0308
//! use sins_core::frames::{Rot, B, G};
//! use sins_core::Geometry;
//! let gm = Geometry::nominal().matrices();
//! let _: Rot<G, B> = gm.c_g_b_mean(0.0, 0.5);
//! ```
//! nor inverted by its transpose,
//! ```compile_fail,E0599
//! use sins_core::Geometry;
//! let gm = Geometry::nominal().matrices();
//! let _ = gm.c_g_b_mean(0.0, 0.5).transpose();
//! ```
//! nor turned into a quaternion;
//! ```compile_fail,E0599
//! use sins_core::Geometry;
//! let gm = Geometry::nominal().matrices();
//! let _ = gm.c_g_b_mean(0.0, 0.5).to_quat();
//! ```
//! it carries a constant sensor error of g into b, and a rotation can be used as a linear map:
//! ```
//! use sins_core::frames::{LinearMap, Vec3, B, G};
//! use sins_core::Geometry;
//! let gm = Geometry::nominal().matrices();
//! let drift_g = Vec3::<G>::new(1e-8, 0.0, 0.0);
//! let _: Vec3<B> = gm.c_g_b_mean(0.0, 0.5) * drift_g;
//! let _: LinearMap<G, B> = gm.c_g_b(0.5).to_linear_map();
//! ```
//!
//! **Vectors of different frames do not add or cross.** ω_nb^b = ω_ib^b − C_n^b ω_in^n: the
//! Earth and transport rates must be brought into b first,
//! ```compile_fail,E0308
//! use sins_core::{EarthState, Position};
//! use sins_core::frames::{Vec3, B};
//! let earth = EarthState::new(&Position { lat: 0.5, lon: 0.0, height: 0.0 }, &Vec3::zeros());
//! let omega_ib_b = Vec3::<B>::new(0.0, 0.0, 1e-4);
//! let _ = omega_ib_b - earth.omega_in_n();
//! ```
//! ```
//! use sins_core::Euler;
//! use sins_core::{EarthState, Position};
//! use sins_core::frames::{Vec3, B};
//! let earth = EarthState::new(&Position { lat: 0.5, lon: 0.0, height: 0.0 }, &Vec3::zeros());
//! let c_b_n = Euler::new(0.0, 0.0, 1.0).to_c_b_n();
//! let omega_ib_b = Vec3::<B>::new(0.0, 0.0, 1e-4);
//! let _: Vec3<B> = omega_ib_b - c_b_n.transpose() * earth.omega_in_n();
//! ```
//! and the Coriolis term (2ω_ie^n + ω_en^n) × v^n needs the velocity in n:
//! ```compile_fail,E0308
//! use sins_core::{EarthState, Position};
//! use sins_core::frames::{Vec3, B};
//! let earth = EarthState::new(&Position { lat: 0.5, lon: 0.0, height: 0.0 }, &Vec3::zeros());
//! let v_b = Vec3::<B>::new(0.0, 10.0, 0.0);
//! let _ = (earth.omega_ie_n * 2.0 + earth.omega_en_n).cross(&v_b);
//! ```
//! ```
//! use sins_core::Euler;
//! use sins_core::{EarthState, Position};
//! use sins_core::frames::{Vec3, B, N};
//! let earth = EarthState::new(&Position { lat: 0.5, lon: 0.0, height: 0.0 }, &Vec3::zeros());
//! let v_n = Euler::new(0.0, 0.0, 1.0).to_c_b_n() * Vec3::<B>::new(0.0, 10.0, 0.0);
//! let _: Vec3<N> = (earth.omega_ie_n * 2.0 + earth.omega_en_n).cross(&v_n);
//! ```
//!
//! The three rules below are about the crate's interior (the mechanization, its state, the
//! navigation computer, the attitude error), whose types are not public: the examples show
//! the code the compiler refuses and the code it takes; the latter are unit tests of
//! `nav::mechanization`, `nav::navcomputer` and `model::attitude`.
//!
//! **The mechanization of b takes increments in b.** `Mechanization`
//! is generic over the navigated frame: the one of the equivalent mode navigates b and does not
//! take the increments of the sensor frame g,
//! ```text
//! use sins_core::Position;
//! use sins_core::frames::{Quat, Vec3, B, G};
//! use sins_core::{Mechanization, NavState};
//! use sins_core::VerticalChannel;
//! let pos = Position { lat: 0.5, lon: 0.0, height: 0.0 };
//! let init = NavState::<B> { q_x_n: Quat::identity(), v_n: Vec3::zeros(), pos };
//! let mut mech = Mechanization::new(init, 0.02, VerticalChannel::Free);
//! let (dtheta_g, dv_g) = (Vec3::<G>::new(0.0, 0.0, 1e-6), Vec3::<G>::zeros());
//! mech.update(&dtheta_g, &dv_g, None);
//! ```
//! while the one of the physical mode navigates g and takes them:
//! ```text
//! use sins_core::Position;
//! use sins_core::frames::{Quat, Vec3, B, G};
//! use sins_core::{Mechanization, NavState};
//! use sins_core::VerticalChannel;
//! let pos = Position { lat: 0.5, lon: 0.0, height: 0.0 };
//! let init = NavState::<G> { q_x_n: Quat::identity(), v_n: Vec3::zeros(), pos };
//! let mut mech = Mechanization::new(init, 0.02, VerticalChannel::Free);
//! let (dtheta_g, dv_g) = (Vec3::<G>::new(0.0, 0.0, 1e-6), Vec3::<G>::zeros());
//! mech.update(&dtheta_g, &dv_g, None);
//! # let init_b = NavState::<B> { q_x_n: Quat::identity(), v_n: Vec3::zeros(), pos };
//! # let mut mech_b = Mechanization::new(init_b, 0.02, VerticalChannel::Free);
//! # mech_b.update(&Vec3::<B>::zeros(), &Vec3::<B>::zeros(), None);
//! ```
//!
//! **The sensor frame does not start at the body attitude.** The physical mode navigates g,
//! whose attitude is C_g^n = C_b^n C_g^b(θ̂), not C_b^n:
//! ```text
//! use sins_core::Euler;
//! use sins_core::Position;
//! use sins_core::frames::{Vec3, G};
//! use sins_core::NavState;
//! let c_b_n = Euler::new(0.0, 0.0, 1.0).to_c_b_n();
//! let pos = Position { lat: 0.5, lon: 0.0, height: 0.0 };
//! let _ = NavState::<G> { q_x_n: c_b_n.to_quat(), v_n: Vec3::zeros(), pos };
//! ```
//! ```text
//! use sins_core::Euler;
//! use sins_core::Position;
//! use sins_core::frames::{Vec3, G};
//! use sins_core::NavState;
//! use sins_core::TableReading;
//! use sins_core::NavComputer;
//! use sins_core::{Geometry, Structure};
//! let c_b_n = Euler::new(0.0, 0.0, 1.0).to_c_b_n();
//! let comp = NavComputer::new(Structure::Modified, &Geometry::nominal());
//! let pos = Position { lat: 0.5, lon: 0.0, height: 0.0 };
//! let reading = TableReading { inner_rad: 0.3, outer_rad: 0.0 };
//! let _ = NavState::<G> { q_x_n: comp.sensor_attitude(&c_b_n, reading), v_n: Vec3::zeros(), pos };
//! ```
//!
//! **An attitude error compares like with like.** `rot_error` takes the
//! computed and the true rotation between the same two frames:
//! ```text
//! use sins_core::{rot_error, Euler};
//! use sins_core::Geometry;
//! let c_b_n = Euler::new(0.0, 0.0, 1.0).to_c_b_n();
//! let c_g_n = c_b_n * Geometry::nominal().matrices().c_g_b(0.5);
//! let _ = rot_error(&c_g_n, &c_b_n);
//! ```
//! ```text
//! use sins_core::{rot_error, Euler};
//! use sins_core::frames::{Vec3, N};
//! let computed = Euler::new(0.0, 0.0, 1.0 + 1e-6).to_c_b_n();
//! let truth = Euler::new(0.0, 0.0, 1.0).to_c_b_n();
//! let _: Vec3<N> = rot_error(&computed, &truth);
//! ```

use core::marker::PhantomData;
use core::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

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

/// A 3-vector resolved in frame `In`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3<In: Frame> {
    /// Components along the x, y, z axes of `In`.
    v: Vector3<f64>,
    _frame: PhantomData<In>,
}

impl<In: Frame> Vec3<In> {
    /// A vector from its components in `In`.
    #[inline]
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Self {
            v: Vector3::new(x, y, z),
            _frame: PhantomData,
        }
    }
    /// Wraps raw components; the caller promises that they are resolved in `In`.
    #[inline]
    pub const fn from_raw(v: Vector3<f64>) -> Self {
        Self {
            v,
            _frame: PhantomData,
        }
    }
    /// The components along the axes of `In`, untagged.
    #[inline]
    pub const fn raw(&self) -> Vector3<f64> {
        self.v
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

impl<In: Frame> Add for Vec3<In> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self::from_raw(self.v + o.v)
    }
}
impl<In: Frame> Sub for Vec3<In> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Self::from_raw(self.v - o.v)
    }
}
impl<In: Frame> AddAssign for Vec3<In> {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.v += o.v;
    }
}
impl<In: Frame> SubAssign for Vec3<In> {
    #[inline]
    fn sub_assign(&mut self, o: Self) {
        self.v -= o.v;
    }
}
impl<In: Frame> Neg for Vec3<In> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::from_raw(-self.v)
    }
}
impl<In: Frame> Mul<f64> for Vec3<In> {
    type Output = Self;
    #[inline]
    fn mul(self, k: f64) -> Self {
        Self::from_raw(self.v * k)
    }
}

/// A rotation from frame `From` to frame `To`: the direction cosine matrix C_from^to,
/// `v_to = C · v_from`, orthonormal with determinant +1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rot<From: Frame, To: Frame> {
    /// The orthonormal matrix.
    m: Matrix3<f64>,
    _f: PhantomData<(From, To)>,
}

impl<From: Frame, To: Frame> Rot<From, To> {
    /// Wraps a matrix as C_from^to without checking it. The caller promises that `m` is
    /// orthonormal with determinant +1 to rounding (a product of exact rotations, or the
    /// matrix of a unit quaternion) and that it maps components in `From` to components in
    /// `To`; [`Rot::transpose`] and [`Rot::to_quat`] rely on the first. A matrix that is not
    /// a rotation, such as an average of rotations, belongs in a [`LinearMap`].
    #[inline]
    pub const fn from_matrix_unchecked(m: Matrix3<f64>) -> Self {
        Self { m, _f: PhantomData }
    }
    /// The identity: frames `From` and `To` coincide.
    #[inline]
    pub fn identity() -> Self {
        Self::from_matrix_unchecked(Matrix3::identity())
    }
    /// The direction cosine matrix, dimensionless: `v_to = matrix() · v_from`.
    #[inline]
    pub const fn matrix(&self) -> Matrix3<f64> {
        self.m
    }
    /// Entry (row `i`, column `j`) of the product `self * o.transpose()` (C_from^to ·
    /// (C_from^f)ᵀ = C_f^to), summed in the order nalgebra's 3×3 product sums it,
    /// (a_i0·b_j0 + a_i1·b_j1) + a_i2·b_j2, so that it equals that entry of the full product
    /// to the bit: for a caller that needs only a few entries of a product.
    #[inline]
    pub(crate) fn mul_transpose_entry<F: Frame>(
        &self,
        o: &Rot<From, F>,
        i: usize,
        j: usize,
    ) -> f64 {
        let (a, b) = (&self.m, &o.m);
        a[(i, 0)] * b[(j, 0)] + a[(i, 1)] * b[(j, 1)] + a[(i, 2)] * b[(j, 2)]
    }
    /// The inverse rotation C_to^from = (C_from^to)ᵀ.
    #[inline]
    pub fn transpose(&self) -> Rot<To, From> {
        Rot::from_matrix_unchecked(self.m.transpose())
    }
    /// The same rotation as a linear map (forgetting that it is orthonormal).
    #[inline]
    pub const fn to_linear_map(&self) -> LinearMap<From, To> {
        LinearMap::from_matrix(self.m)
    }
    /// As a unit quaternion, by nalgebra's closed-form conversion (its iterative
    /// `from_matrix` is for matrices that are not quite rotations, and far slower). The
    /// result is renormalised, so that |q| = 1 to an ulp like every quaternion of the crate
    /// (the conversion's own rounding leaves a few ulps).
    #[inline]
    pub fn to_quat(&self) -> Quat<From, To> {
        let r = Rotation3::from_matrix_unchecked(self.m);
        let q = UnitQuaternion::from_rotation_matrix(&r).into_inner();
        Quat::from_unit_unchecked(UnitQuaternion::new_normalize(q))
    }
}

impl<From: Frame, To: Frame> Mul<Vec3<From>> for Rot<From, To> {
    type Output = Vec3<To>;
    #[inline]
    fn mul(self, v: Vec3<From>) -> Vec3<To> {
        Vec3::from_raw(self.m * v.v)
    }
}
impl<From: Frame, Mid: Frame, To: Frame> Mul<Rot<From, Mid>> for Rot<Mid, To> {
    type Output = Rot<From, To>;
    #[inline]
    fn mul(self, o: Rot<From, Mid>) -> Rot<From, To> {
        Rot::from_matrix_unchecked(self.m * o.m)
    }
}

/// A rotation from frame `From` to frame `To` as a unit quaternion (same meaning as [`Rot`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quat<From: Frame, To: Frame> {
    /// The unit quaternion; `v_to = q ⊗ v_from ⊗ q*`.
    q: UnitQuaternion<f64>,
    _f: PhantomData<(From, To)>,
}

impl<From: Frame, To: Frame> Quat<From, To> {
    /// Wraps a unit quaternion; the caller promises that it rotates `From` into `To`.
    #[inline]
    pub const fn from_unit_unchecked(q: UnitQuaternion<f64>) -> Self {
        Self { q, _f: PhantomData }
    }
    /// The identity.
    #[inline]
    pub fn identity() -> Self {
        Self::from_unit_unchecked(UnitQuaternion::identity())
    }
    /// The unit quaternion, untagged: `v_to = q ⊗ v_from ⊗ q*`.
    #[inline]
    pub const fn quaternion(&self) -> UnitQuaternion<f64> {
        self.q
    }
    /// As a direction cosine matrix.
    #[inline]
    pub fn to_rot(&self) -> Rot<From, To> {
        Rot::from_matrix_unchecked(*self.q.to_rotation_matrix().matrix())
    }
    /// The inverse rotation.
    #[inline]
    pub fn inverse(&self) -> Quat<To, From> {
        Quat::from_unit_unchecked(self.q.inverse())
    }
}

impl<From: Frame, Mid: Frame, To: Frame> Mul<Quat<From, Mid>> for Quat<Mid, To> {
    type Output = Quat<From, To>;
    #[inline]
    fn mul(self, o: Quat<From, Mid>) -> Quat<From, To> {
        Quat::from_unit_unchecked(self.q * o.q)
    }
}

/// A linear map from vectors in `From` to vectors in `To` that need not be a rotation:
/// `v_to = M · v_from`, M any 3×3 matrix, dimensionless.
///
/// The mean of a turning rotation is one: ∫C_g^b(θ(t)) dt/T over an interval in which the
/// table turns by Δθ has its x and y columns shortened by sinc(Δθ/2) (1 − 1.8e-7 at 6°/s and
/// 50 Hz), so it carries a constant error of g into b exactly but is neither orthonormal nor
/// invertible by its transpose. Hence this type has no `transpose` and no quaternion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearMap<From: Frame, To: Frame> {
    m: Matrix3<f64>,
    _f: PhantomData<(From, To)>,
}

impl<From: Frame, To: Frame> LinearMap<From, To> {
    /// Wraps a matrix; the caller promises only that it maps components in `From` to
    /// components in `To` (any matrix is a linear map).
    #[inline]
    pub const fn from_matrix(m: Matrix3<f64>) -> Self {
        Self { m, _f: PhantomData }
    }
    /// The identity map.
    #[inline]
    pub fn identity() -> Self {
        Self::from_matrix(Matrix3::identity())
    }
    /// The matrix, dimensionless: `v_to = matrix() · v_from`.
    #[inline]
    pub const fn matrix(&self) -> Matrix3<f64> {
        self.m
    }
}

impl<From: Frame, To: Frame> Mul<Vec3<From>> for LinearMap<From, To> {
    type Output = Vec3<To>;
    #[inline]
    fn mul(self, v: Vec3<From>) -> Vec3<To> {
        Vec3::from_raw(self.m * v.v)
    }
}
impl<From: Frame, Mid: Frame, To: Frame> Mul<LinearMap<From, Mid>> for LinearMap<Mid, To> {
    type Output = LinearMap<From, To>;
    #[inline]
    fn mul(self, o: LinearMap<From, Mid>) -> LinearMap<From, To> {
        LinearMap::from_matrix(self.m * o.m)
    }
}
impl<From: Frame, Mid: Frame, To: Frame> Mul<Rot<From, Mid>> for LinearMap<Mid, To> {
    type Output = LinearMap<From, To>;
    #[inline]
    fn mul(self, o: Rot<From, Mid>) -> LinearMap<From, To> {
        LinearMap::from_matrix(self.m * o.m)
    }
}
impl<From: Frame, Mid: Frame, To: Frame> Mul<LinearMap<From, Mid>> for Rot<Mid, To> {
    type Output = LinearMap<From, To>;
    #[inline]
    fn mul(self, o: LinearMap<From, Mid>) -> LinearMap<From, To> {
        LinearMap::from_matrix(self.m * o.m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternion_matches_the_matrix() {
        // Rotations through every branch of the conversion (trace positive, or the largest
        // diagonal entry x, y or z for angles near π): the quaternion's matrix equals the
        // input to rounding (a few ulps of unit-size entries).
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
                let q = r.to_quat();
                assert!(
                    (q.to_rot().matrix() - r.matrix()).norm() < 1e-14,
                    "{a:?} {angle}"
                );
                // Renormalised: unit to an ulp or two.
                let n = q.quaternion().into_inner().norm();
                assert!((n - 1.0).abs() < 4.0 * f64::EPSILON, "{a:?} {angle}");
            }
        }
    }

    /// Each entry of [`Rot::mul_transpose_entry`] is the bits of that entry of the full
    /// product `a * b.transpose()`, for rotations with every entry non-zero: the sum must be
    /// associated exactly as nalgebra's product associates it, which exact equality checks
    /// (a different order of the three terms moves the last bit of some entry; see the
    /// reassociated sum below, which must differ somewhere, or the check could not fail).
    #[test]
    fn a_product_entry_is_the_products_bits() {
        let unit = |x: f64, y: f64, z: f64, angle: f64| {
            let axis = nalgebra::Unit::new_normalize(Vector3::new(x, y, z));
            *UnitQuaternion::from_axis_angle(&axis, angle)
                .to_rotation_matrix()
                .matrix()
        };
        let mut reassociated_differs = false;
        for (k, angle) in [0.3, 1.1, 2.0, 2.9, -0.7].into_iter().enumerate() {
            let f = k as f64;
            let a: Rot<G, N> = Rot::from_matrix_unchecked(unit(0.3 + f, -0.5, 0.8, angle));
            let b: Rot<G, B> = Rot::from_matrix_unchecked(unit(-0.2, 0.9, 0.4 - f, 0.7 * angle));
            let full = (a * b.transpose()).matrix();
            for i in 0..3 {
                for j in 0..3 {
                    let got = a.mul_transpose_entry(&b, i, j);
                    assert_eq!(got.to_bits(), full[(i, j)].to_bits(), "({i}, {j})");
                    let (am, bm) = (a.matrix(), b.matrix());
                    let other = am[(i, 0)] * bm[(j, 0)]
                        + (am[(i, 1)] * bm[(j, 1)] + am[(i, 2)] * bm[(j, 2)]);
                    reassociated_differs |= other.to_bits() != got.to_bits();
                }
            }
        }
        assert!(
            reassociated_differs,
            "the check cannot tell the orders apart"
        );
    }
}
