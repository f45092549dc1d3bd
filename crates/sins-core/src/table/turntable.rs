//! The turntable: its rotation schedule and its geometry.
//!
//! Frames (see [`crate::model::frames`]): the table turns the rotating layer s against the bearing
//! frame r by the angle θ(t) about z (C_s^r = R_z(θ), the paper's eq. 1); r is tilted against
//! the fixed layer f by the paper's s-f angles a, b, c (eq. 10); the sensor frame g is tilted
//! against s by the g-s angles α, β, γ (eq. 6); f is mounted in the body b by three small
//! angles. Hence the sensor-to-body rotation
//!
//! C_g^b(θ) = C_f^b · C_r^f(a, b, c) · R_z(θ) · C_g^s(α, β, γ).
//!
//! Where does the turntable rate get into the x gyro? A sensor on the rotating layer feels
//! ω_ig^g = C_b^g ω_ib^b + C_s^g · [0, 0, θ̇]ᵀ: with α, β ≠ 0 the second term has x and y
//! components αθ̇ and −βθ̇ (to first order). That term is [`Geometry::spin_axis_g`] times the
//! table rate; the IMU assembly (`imu.rs`) adds it.

use crate::model::attitude::rot_z;
use crate::model::frames::{LinearMap, Rot, Vec3, B, F, G, R, S};
use crate::model::math::{sin_cos, sinc};
use crate::model::words::word_enum;
use crate::table::scheme::{AxisProfile, OuterAxis, Scheme, Segment};
use nalgebra::{Matrix3, Vector3};

/// The paper's tilt matrix, exactly as printed in eq. (6) and (10):
/// C = [[cos α, 0, −sin α], [0, 1, 0], [sin α, 0, cos α]] · [[1, 0, 0], [0, cos β, sin β],
/// [0, −sin β, cos β]] · [[cos γ, sin γ, 0], [−sin γ, cos γ, 0], [0, 0, 1]].
pub fn paper_tilt_matrix(alpha: f64, beta: f64, gamma: f64) -> Matrix3<f64> {
    let (sa, ca) = sin_cos(alpha);
    let (sb, cb) = sin_cos(beta);
    let (sg, cg) = sin_cos(gamma);
    let ry = Matrix3::new(ca, 0.0, -sa, 0.0, 1.0, 0.0, sa, 0.0, ca);
    let rx = Matrix3::new(1.0, 0.0, 0.0, 0.0, cb, sb, 0.0, -sb, cb);
    let rz = Matrix3::new(cg, sg, 0.0, -sg, cg, 0.0, 0.0, 0.0, 1.0);
    ry * rx * rz
}

word_enum! {
    /// Which sensors sit on which layer.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Structure: "structures" {
        /// The paper's modified structure (§1.2): x and y gyros and accelerometers on the rotating
        /// layer, the z gyro and z accelerometer on the fixed layer.
        Modified => "modified",
        /// All six sensors on the rotating layer (§1.1).
        Traditional => "traditional",
    }
}

word_enum! {
    /// Which sensors of the rotating layer the g-s tilt moves: the frame of the rotating
    /// accelerometers. (The rotating gyros are always on g; the fixed-layer sensors on f.)
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum TiltedSensors: "tilted-sensor sets" {
        /// Gyros and accelerometers of the rotating layer alike sit on the tilted sensor
        /// frame g.
        All => "all",
        /// Only the gyros are tilted: the rotating accelerometers sit on the untilted
        /// rotating layer, so their frame is s, not g.
        Gyros => "gyros",
    }
}

/// The geometry of the turntable: tilts and mounting. All angles in radians.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Geometry {
    /// g-s misalignment (α, β, γ) of eq. (6), rad.
    pub tilt_gs: [f64; 3],
    /// s-f misalignment (a, b, c) of eq. (10), rad.
    pub tilt_sf: [f64; 3],
    /// Mounting of the fixed layer in the body: C_f^b = R_z(z)·R_x(x)·R_y(y) for these small
    /// angles [x, y, z], rad.
    pub fixed_to_body: [f64; 3],
}

impl Geometry {
    /// Coincident frames: every tilt zero.
    pub fn nominal() -> Self {
        Self::default()
    }
    /// C_g^s, eq. (6).
    pub fn c_g_s(&self) -> Rot<G, S> {
        let [a, b, c] = self.tilt_gs;
        Rot::from_matrix_unchecked(paper_tilt_matrix(a, b, c))
    }
    /// C_r^f, the s-f tilt of eq. (10).
    pub fn c_r_f(&self) -> Rot<R, F> {
        let [a, b, c] = self.tilt_sf;
        Rot::from_matrix_unchecked(paper_tilt_matrix(a, b, c))
    }
    /// C_f^b.
    pub fn c_f_b(&self) -> Rot<F, B> {
        let [x, y, z] = self.fixed_to_body;
        Rot::from_matrix_unchecked(
            rot_z(z) * crate::model::attitude::rot_x(x) * crate::model::attitude::rot_y(y),
        )
    }
    /// The table's spin axis resolved in g: C_s^g · [0, 0, 1]. Times θ̇ it is the turntable
    /// rate that the rotating-layer sensors feel.
    pub fn spin_axis_g(&self) -> Vec3<G> {
        self.c_g_s().transpose() * Vec3::<S>::new(0.0, 0.0, 1.0)
    }
    /// Precomputed matrices of this geometry.
    pub fn matrices(&self) -> GeometryMatrices {
        let c_r_b = self.c_f_b() * self.c_r_f();
        GeometryMatrices::with_carrier(c_r_b, self.c_f_b(), self.c_g_s())
    }
}

impl GeometryMatrices {
    /// The matrices of a table whose bearing frame r sits in b as `c_r_b`: C_f^b C_r^f on a
    /// single-axis table; on a dual-axis table whose outer gimbal stands still, the chain up
    /// to the inner bearing at that outer angle (`gimbal::ChainMatrices::carrier_b`).
    pub fn with_carrier(c_r_b: Rot<R, B>, c_f_b: Rot<F, B>, c_g_s: Rot<G, S>) -> Self {
        // R_z(θ) = cos θ·P + sin θ·Q + e_z e_zᵀ, so C_g^b(θ) = cos θ·A + sin θ·B + D.
        let p = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        let q = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let zz = Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        let (a, b, d) = (
            c_r_b.matrix() * p * c_g_s.matrix(),
            c_r_b.matrix() * q * c_g_s.matrix(),
            c_r_b.matrix() * zz * c_g_s.matrix(),
        );
        GeometryMatrices {
            c_g_s,
            c_r_b,
            c_f_b,
            a,
            b,
            d,
            #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
            lanes_g: [
                crate::model::simd::turned::lanes(&a),
                crate::model::simd::turned::lanes(&b),
                crate::model::simd::turned::lanes(&d),
            ],
            #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
            lanes_b_f: crate::model::simd::turned::lanes(&c_f_b.matrix().transpose()),
            a_s: c_r_b.matrix() * p,
            b_s: c_r_b.matrix() * q,
            d_s: c_r_b.matrix() * zz,
        }
    }
}

/// One term of [`GeometryMatrices::c_b_g_sum2`]: (sin θ, cos θ) and the two body vectors
/// that C_b^g(θ) turns.
pub type TurnedPair = ((f64, f64), Vec3<B>, Vec3<B>);

/// The constant matrices of a geometry, so that the per-sample work is one sine and cosine.
#[derive(Clone, Copy, Debug)]
pub struct GeometryMatrices {
    /// C_g^s.
    pub c_g_s: Rot<G, S>,
    /// C_r^b = C_f^b C_r^f.
    pub c_r_b: Rot<R, B>,
    /// C_f^b.
    pub c_f_b: Rot<F, B>,
    /// C_g^b(θ) = cos θ·a + sin θ·b + d.
    a: Matrix3<f64>,
    b: Matrix3<f64>,
    d: Matrix3<f64>,
    /// C_s^b(θ) = cos θ·a_s + sin θ·b_s + d_s (the same without C_g^s).
    a_s: Matrix3<f64>,
    b_s: Matrix3<f64>,
    d_s: Matrix3<f64>,
    /// A, B, D entry by entry in both lanes of an SSE2 register, for
    /// [`Self::c_b_g_sum2`].
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    lanes_g: [crate::model::simd::turned::Lanes; 3],
    /// C_b^f entry by entry in both lanes (`lanes_b_f[i][j]` = C_b^f[i, j]), for
    /// [`Self::c_b_f2`].
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    lanes_b_f: crate::model::simd::turned::Lanes,
}

impl GeometryMatrices {
    /// C_s^r = R_z(θ).
    #[inline]
    pub fn c_s_r(theta: f64) -> Rot<S, R> {
        Rot::from_matrix_unchecked(rot_z(theta))
    }
    /// C_g^b(θ) = C_r^b R_z(θ) C_g^s.
    #[inline]
    pub fn c_g_b(&self, theta: f64) -> Rot<G, B> {
        let (s, c) = sin_cos(theta);
        self.c_g_b_sc(s, c)
    }
    /// C_g^b for sin θ = `s`, cos θ = `c`; the caller promises s² + c² = 1 (to rounding),
    /// which makes the result a rotation. For scaled (averaged) sines and cosines use
    /// [`Self::c_g_b_mean`].
    #[inline]
    pub fn c_g_b_sc(&self, s: f64, c: f64) -> Rot<G, B> {
        Rot::from_matrix_unchecked(self.turn(s, c))
    }
    /// cos θ·A + sin θ·B + D for any `s`, `c`: linear in R_z's entries, so also the mean of
    /// C_g^b when given the means of sin θ and cos θ.
    #[inline]
    fn turn(&self, s: f64, c: f64) -> Matrix3<f64> {
        self.a * c + self.b * s + self.d
    }
    /// C_s^b = C_r^b R_z(θ) for sin θ = `s`, cos θ = `c` (the caller promises s² + c² = 1 to
    /// rounding): where the untilted rotating layer points, for accelerometers that sit on
    /// it ([`TiltedSensors::Gyros`]).
    #[inline]
    pub fn c_s_b_sc(&self, s: f64, c: f64) -> Rot<S, B> {
        Rot::from_matrix_unchecked(self.a_s * c + self.b_s * s + self.d_s)
    }
    /// Σⱼ C_b^g(θⱼ) uⱼ for the sines and cosines `sc` = (sin θⱼ, cos θⱼ) of each term:
    /// C_b^g = C_g^bᵀ = cos θ·Aᵀ + sin θ·Bᵀ + Dᵀ is linear in (cos θ, sin θ), so the sum is
    /// Aᵀ(Σ cⱼuⱼ) + Bᵀ(Σ sⱼuⱼ) + Dᵀ(Σ uⱼ): three matrix-vector products however many terms,
    /// where building each C_b^g and applying it costs four per term. (How an interval's
    /// Simpson rule carries body increments into the turning sensor frame.)
    #[inline]
    pub fn c_b_g_sum<const K: usize>(&self, terms: [((f64, f64), Vec3<B>); K]) -> Vec3<G> {
        Vec3::from_raw(turned_sum(&self.a, &self.b, &self.d, terms))
    }
    /// [`Self::c_b_g_sum`] of two sets of vectors at the same angles, (Σⱼ C_b^g(θⱼ) uⱼ,
    /// Σⱼ C_b^g(θⱼ) vⱼ) for `terms` ((sin θⱼ, cos θⱼ), uⱼ, vⱼ): an interval's gyro and
    /// accelerometer increments. Each result has the bits `c_b_g_sum` gives it: on x86_64
    /// the two sums go side by side in the two lanes of SSE2 registers, each lane doing
    /// `turned_sum`'s operations in its order (IEEE operations lane by lane are the scalar
    /// ones), which shares every load of A, B, D and halves the arithmetic instructions;
    /// elsewhere it is two `c_b_g_sum`.
    #[inline]
    pub fn c_b_g_sum2<const K: usize>(&self, terms: [TurnedPair; K]) -> (Vec3<G>, Vec3<G>) {
        #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
        if !cfg!(feature = "reference-math") {
            let raw = terms.map(|(sc, u, v)| (sc, u.raw(), v.raw()));
            let (u, v) = crate::model::simd::turned::turned_sum2(&self.lanes_g, raw);
            return (Vec3::from_raw(u), Vec3::from_raw(v));
        }
        (
            self.c_b_g_sum(terms.map(|(sc, u, _)| (sc, u))),
            self.c_b_g_sum(terms.map(|(sc, _, v)| (sc, v))),
        )
    }
    /// The Simpson rule of an interval for two sets of body increments at once: for each of
    /// `p` and `q`, (Δ, x₀, x₁) = (the interval's increment, the rate or specific force at
    /// its start and at its end), [`Self::c_b_g_sum`] of the terms (sc₀, w x₀), (sc₁, w x₁),
    /// (sc_m, Δ − w x₀ − w x₁), `sc` = [sc₀, sc₁, sc_m] the sines and cosines of the table
    /// angle at the start, the end and the middle, `w` = T/6. The terms are formed and
    /// summed lane by lane as in [`Self::c_b_g_sum2`], so each result has the bits of the
    /// scalar code.
    #[inline]
    pub fn c_b_g_simpson2(
        &self,
        sc: [(f64, f64); 3],
        w: f64,
        p: [Vec3<B>; 3],
        q: [Vec3<B>; 3],
    ) -> (Vec3<G>, Vec3<G>) {
        #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
        if !cfg!(feature = "reference-math") {
            let (u, v) = crate::model::simd::turned::simpson2(
                &self.lanes_g,
                sc,
                w,
                p.map(|x| x.raw()),
                q.map(|x| x.raw()),
            );
            return (Vec3::from_raw(u), Vec3::from_raw(v));
        }
        let terms = |[delta, x0, x1]: [Vec3<B>; 3]| {
            let (u0, u1) = (x0 * w, x1 * w);
            [(sc[0], u0), (sc[1], u1), (sc[2], delta - u0 - u1)]
        };
        (self.c_b_g_sum(terms(p)), self.c_b_g_sum(terms(q)))
    }
    /// (C_b^f u, C_b^f v) with the bits of nalgebra's `C_f^bᵀ * u` and `C_f^bᵀ * v`, whose
    /// component i is `(C[i, 0] x₀ + C[i, 1] x₁) + C[i, 2] x₂` (column by column, each added
    /// to the sum so far): on x86_64 the two products in SSE2 lanes, as [`Self::c_b_g_sum2`].
    #[inline]
    pub fn c_b_f2(&self, u: Vec3<B>, v: Vec3<B>) -> (Vec3<F>, Vec3<F>) {
        #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
        if !cfg!(feature = "reference-math") {
            let (u, v) = crate::model::simd::turned::rotate2(&self.lanes_b_f, u.raw(), v.raw());
            return (Vec3::from_raw(u), Vec3::from_raw(v));
        }
        let c_b_f = self.c_f_b.transpose();
        (c_b_f * u, c_b_f * v)
    }
    /// [`Self::c_b_g_sum`] for C_b^s (the untilted rotating layer).
    #[inline]
    pub fn c_b_s_sum<const K: usize>(&self, terms: [((f64, f64), Vec3<B>); K]) -> Vec3<S> {
        Vec3::from_raw(turned_sum(&self.a_s, &self.b_s, &self.d_s, terms))
    }
    /// C_s^b(θ) = C_r^b R_z(θ).
    #[inline]
    pub fn c_s_b(&self, theta: f64) -> Rot<S, B> {
        let (s, c) = sin_cos(theta);
        self.c_s_b_sc(s, c)
    }
    /// ∫ C_s^b(θ(t)) dt / T over an interval in which θ moves linearly from θ₀ to θ₁, from
    /// the sines and cosines at the ends: [`Self::c_g_b_mean_sc`] without C_g^s.
    #[inline]
    pub fn c_s_b_mean_sc(
        &self,
        theta0: f64,
        sc0: (f64, f64),
        theta1: f64,
        sc1: (f64, f64),
    ) -> LinearMap<S, B> {
        let (s, c) = mean_sin_cos(theta0, sc0, theta1, sc1);
        LinearMap::from_matrix(self.a_s * c + self.b_s * s + self.d_s)
    }
    /// [`Self::c_s_b_mean_sc`] from the angles alone (the sinc form of [`Self::c_g_b_mean`]).
    #[inline]
    pub fn c_s_b_mean(&self, theta0: f64, theta1: f64) -> LinearMap<S, B> {
        let (s, c) = sin_cos(0.5 * (theta0 + theta1));
        let k = sinc(0.5 * (theta1 - theta0));
        LinearMap::from_matrix(self.a_s * (k * c) + self.b_s * (k * s) + self.d_s)
    }
    /// ∫ C_g^b(θ(t)) dt / T over an interval in which θ moves linearly from θ₀ to θ₁:
    /// the z block is unchanged and the x-y block of R_z is R_z(θ_mid) scaled by
    /// sinc((θ₁ − θ₀)/2). This carries a constant sensor error of g into b exactly. It is a
    /// [`LinearMap`], not a rotation: its turning columns are shorter than unit length.
    #[inline]
    pub fn c_g_b_mean(&self, theta0: f64, theta1: f64) -> LinearMap<G, B> {
        let (s, c) = sin_cos(0.5 * (theta0 + theta1));
        let k = sinc(0.5 * (theta1 - theta0));
        LinearMap::from_matrix(self.turn(k * s, k * c))
    }
    /// [`Self::c_g_b_mean`] from the sines and cosines at the ends, by the chord:
    /// (1/Δ)∫cos θ dθ = (sin θ₁ − sin θ₀)/Δ and (1/Δ)∫sin θ dθ = (cos θ₀ − cos θ₁)/Δ.
    /// For |Δ| < 1e-6 the mean of the ends is used (error Δ²/8 < 2e-13 relative); above, the
    /// cancellation costs ε/Δ relative, both far below anything this matrix is applied to.
    #[inline]
    pub fn c_g_b_mean_sc(
        &self,
        theta0: f64,
        sc0: (f64, f64),
        theta1: f64,
        sc1: (f64, f64),
    ) -> LinearMap<G, B> {
        let (s, c) = mean_sin_cos(theta0, sc0, theta1, sc1);
        LinearMap::from_matrix(self.turn(s, c))
    }
}

/// Aᵀ(Σ cⱼuⱼ) + Bᵀ(Σ sⱼuⱼ) + Dᵀ(Σ uⱼ) for terms ((sⱼ, cⱼ), uⱼ): Σⱼ (cⱼA + sⱼB + D)ᵀ uⱼ.
/// Written out on arrays: through nalgebra's generic products the same sums took twice the
/// instructions (callgrind), this being on every interval's path.
#[inline(always)]
fn turned_sum<const K: usize>(
    a: &Matrix3<f64>,
    b: &Matrix3<f64>,
    d: &Matrix3<f64>,
    terms: [((f64, f64), Vec3<B>); K],
) -> Vector3<f64> {
    let (mut cu, mut su, mut u) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    for ((s, c), v) in terms {
        let v = v.raw();
        for i in 0..3 {
            cu[i] += c * v[i];
            su[i] += s * v[i];
            u[i] += v[i];
        }
    }
    // (Mᵀx)ᵢ = Σₖ M[k, i] xₖ.
    let col = |m: &Matrix3<f64>, x: &[f64; 3], i: usize| {
        m[(0, i)] * x[0] + m[(1, i)] * x[1] + m[(2, i)] * x[2]
    };
    Vector3::from_fn(|i, _| col(a, &cu, i) + col(b, &su, i) + col(d, &u, i))
}

/// The means of sin θ and cos θ over θ moving linearly from θ₀ to θ₁, by the chord (see
/// [`GeometryMatrices::c_g_b_mean_sc`]).
#[inline]
pub(crate) fn mean_sin_cos(
    theta0: f64,
    sc0: (f64, f64),
    theta1: f64,
    sc1: (f64, f64),
) -> (f64, f64) {
    let d = theta1 - theta0;
    if d.abs() < 1e-6 {
        (0.5 * (sc0.0 + sc1.0), 0.5 * (sc0.1 + sc1.1))
    } else {
        ((sc0.1 - sc1.1) / d, (sc1.0 - sc0.0) / d)
    }
}

/// One phase of a periodic rotation schedule: turn at a constant rate for a duration.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Phase {
    /// Duration of the phase, s (> 0).
    pub duration_s: f64,
    /// Commanded table rate during the phase, rad/s (0 = dwell).
    pub rate_rps: f64,
}

/// The commanded rotation of the table.
///
/// Every schedule is a periodic sequence of constant-rate `Phase`s, so θ(t) is piecewise
/// linear and the engine needs no special case for any of them. A two-axis sequence will add
/// a second axis with its own phases; the single-axis interface stays as it is.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Schedule {
    /// The table does not turn.
    None,
    /// Continuous rotation at a constant rate (either sign), rad/s.
    Continuous {
        /// Table rate Ω, rad/s.
        rate_rps: f64,
    },
    /// Turn +amplitude at `rate_rps`, then back −amplitude, and repeat.
    Reciprocating {
        /// Table rate magnitude, rad/s (> 0).
        rate_rps: f64,
        /// Angle swept each way, rad (> 0).
        amplitude_rad: f64,
    },
    /// Rotate by `step_rad` at `rate_rps`, dwell for `dwell_s`, repeat (rotate-dwell).
    Indexed {
        /// Table rate during a step, rad/s (either sign).
        rate_rps: f64,
        /// Angle of one step, rad (> 0).
        step_rad: f64,
        /// Dwell after each step, s (≥ 0).
        dwell_s: f64,
    },
}

impl Schedule {
    /// The phases of one period, or an empty list for a table that never turns and a single
    /// unbounded phase for continuous rotation.
    pub fn phases(&self) -> alloc::vec::Vec<Phase> {
        use alloc::vec;
        match *self {
            Schedule::None => vec![],
            Schedule::Continuous { rate_rps } => vec![Phase {
                duration_s: f64::INFINITY,
                rate_rps,
            }],
            Schedule::Reciprocating {
                rate_rps,
                amplitude_rad,
            } => {
                let d = amplitude_rad / rate_rps.abs();
                vec![
                    Phase {
                        duration_s: d,
                        rate_rps: rate_rps.abs(),
                    },
                    Phase {
                        duration_s: d,
                        rate_rps: -rate_rps.abs(),
                    },
                ]
            }
            Schedule::Indexed {
                rate_rps,
                step_rad,
                dwell_s,
            } => {
                let mut p = vec![Phase {
                    duration_s: step_rad / rate_rps.abs(),
                    rate_rps,
                }];
                if dwell_s > 0.0 {
                    p.push(Phase {
                        duration_s: dwell_s,
                        rate_rps: 0.0,
                    });
                }
                p
            }
        }
    }
}

impl Schedule {
    /// The scheme of this schedule, for a table that accelerates at a bounded rate (None for
    /// a still table): continuous, reciprocating (+A then −A) and indexed (one step, then a
    /// dwell) as step lists of the inner axis.
    pub fn to_scheme(&self) -> Option<Scheme> {
        use crate::table::scheme::{GimbalAxis::Inner, Step};
        match *self {
            Schedule::None => None,
            Schedule::Continuous { rate_rps } => Some(Scheme::Continuous {
                inner_rps: rate_rps,
                outer_rps: 0.0,
            }),
            Schedule::Reciprocating {
                rate_rps,
                amplitude_rad,
            } => Some(Scheme::Steps(alloc::vec![
                Step::at_rate(Inner, amplitude_rad, rate_rps.abs()),
                Step::at_rate(Inner, -amplitude_rad, rate_rps.abs()),
            ])),
            Schedule::Indexed {
                rate_rps,
                step_rad,
                dwell_s,
            } => Some(Scheme::Steps(alloc::vec![Step {
                dwell_after_s: dwell_s,
                ..Step::at_rate(Inner, step_rad * rate_rps.signum(), rate_rps.abs())
            }])),
        }
    }

    /// The schedule that moves the table exactly as `scheme` does with unbounded
    /// acceleration, when there is one (the inverse of [`Self::to_scheme`]): a continuous
    /// inner rate, `+φ` then `−φ` at one rate (reciprocating), or one step at a rate with a
    /// dwell after it (indexed). None for a dual-axis scheme and for other step lists. The
    /// phases are then those of the scheme's inner profile, bit for bit.
    pub fn from_scheme(scheme: &Scheme) -> Option<Schedule> {
        use crate::table::scheme::{Drive, GimbalAxis};
        if scheme.is_dual() {
            return None;
        }
        match scheme {
            Scheme::Continuous { inner_rps, .. } => Some(if *inner_rps == 0.0 {
                Schedule::None
            } else {
                Schedule::Continuous {
                    rate_rps: *inner_rps,
                }
            }),
            Scheme::Steps(steps) => {
                let rate = |k: usize| match steps[k].drive {
                    Drive::Rate(w) if steps[k].axis == GimbalAxis::Inner => Some(w),
                    _ => None,
                };
                match steps.as_slice() {
                    [s] if s.dwell_before_s == 0.0 => Some(Schedule::Indexed {
                        rate_rps: rate(0)? * s.angle_rad.signum(),
                        step_rad: s.angle_rad.abs(),
                        dwell_s: s.dwell_after_s,
                    }),
                    [a, b]
                        if a.angle_rad > 0.0
                            && b.angle_rad == -a.angle_rad
                            && rate(0)? == rate(1)?
                            && [
                                a.dwell_before_s,
                                a.dwell_after_s,
                                b.dwell_before_s,
                                b.dwell_after_s,
                            ] == [0.0; 4] =>
                    {
                        Some(Schedule::Reciprocating {
                            rate_rps: rate(0)?,
                            amplitude_rad: a.angle_rad,
                        })
                    }
                    _ => None,
                }
            }
        }
    }
}

impl AxisProfile {
    /// The profile of `schedule` with rate error `rate_error_rps` added to the magnitude of
    /// every non-zero commanded rate (`rate += err·signum(rate)`; the phase durations are
    /// those commanded). Its angle, rate and breakpoints are bit for bit those of the
    /// single-axis `TableMotion` it replaced (kept as the oracle in this module's tests).
    pub fn from_schedule(schedule: &Schedule, rate_error_rps: f64) -> Self {
        let segments = schedule
            .phases()
            .into_iter()
            .map(|p| {
                let mut r = p.rate_rps;
                if r != 0.0 {
                    r += rate_error_rps * r.signum();
                }
                Segment::uniform(p.duration_s, r)
            })
            .collect();
        AxisProfile::new(segments)
    }
}

/// Encoder: what the navigation computer reads of the table angle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Encoder {
    /// Constant offset of the reading, rad.
    pub bias_rad: f64,
    /// Scale-factor error of the reading, dimensionless.
    pub scale_factor: f64,
    /// Resolution (quantization step) of the reading, rad; 0 = a continuous reading.
    pub resolution_rad: f64,
}

impl Encoder {
    /// The reading for true angle `theta`, rad: scaled, offset, then rounded to the nearest
    /// multiple of the resolution (an encoder counts whole lines).
    #[inline]
    pub fn read(&self, theta: f64) -> f64 {
        let r = theta * (1.0 + self.scale_factor) + self.bias_rad;
        if self.resolution_rad > 0.0 {
            crate::model::math::floor(r / self.resolution_rad + 0.5) * self.resolution_rad
        } else {
            r
        }
    }
}

word_enum! {
    /// Which geometry the navigation computer assumes.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum AssumedGeometry: "assumed geometries" {
        /// Coincident frames (an uncalibrated turntable).
        Nominal => "nominal",
        /// The true geometry and encoder offset (a perfectly calibrated turntable).
        True => "true",
        /// The true geometry and encoder offset less the calibration residuals
        /// ([`TurntableConfig::residuals`]).
        Calibrated => "calibrated",
    }
}

/// What a calibration leaves: the true value of each angle minus the one the computer
/// assumes (assumed = true − residual), rad. Only a [`AssumedGeometry::Calibrated`] computer
/// uses them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Residuals {
    /// Residual of the g-s tilt [δα, δβ, δγ], rad.
    pub tilt_gs: [f64; 3],
    /// Residual of the s-f tilt [δa, δb, δc], rad.
    pub tilt_sf: [f64; 3],
    /// Residual of the mounting of f in b [δx, δy, δz], rad.
    pub fixed_to_body: [f64; 3],
    /// Residual of the encoder offset, one per table axis (inner, outer), rad.
    pub encoder: [f64; 2],
    /// Residual of the outer axis's bearing tilt against f [δa, δb, δc] (dual-axis), rad.
    pub tilt_outer: [f64; 3],
}

impl Residuals {
    /// Whether every residual is zero.
    pub fn is_zero(&self) -> bool {
        *self == Self::default()
    }
}

/// The outer gimbal of a dual-axis table: an axis fixed in the fixed layer f (along f's x or
/// y, [`TurntableConfig::outer_axis`], its bearing tilted against f) that carries the inner
/// axis. The inner axis is the single-axis table's z axis: its bearing frame r sits on the
/// outer gimbal o, tilted by [`Geometry::tilt_sf`] (which, on a dual-axis table, holds the two
/// axes' non-orthogonality), so that C_g^b = C_f^b · C_ob^f · R_u(θ_o) · C_r^o · R_z(θ_i) · C_g^s
/// (see `gimbal.rs`). Its motion is the outer axis's part of the scheme. A single-axis table
/// ignores these settings.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OuterGimbal {
    /// Tilt of the outer bearing frame ob against f, [a, b, c] as in the paper's eq. (10),
    /// rad: C_ob^f = paper_tilt_matrix(a, b, c).
    pub tilt: [f64; 3],
    /// Rate error of the outer axis, rad/s, added to the magnitude of its commanded rate.
    pub rate_error_rps: f64,
    /// The outer axis's encoder.
    pub encoder: Encoder,
}

impl OuterGimbal {
    /// C_ob^f, the outer bearing's tilt.
    pub fn c_ob_f(&self) -> Matrix3<f64> {
        let [a, b, c] = self.tilt;
        paper_tilt_matrix(a, b, c)
    }
}

/// Everything about the turntable, SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct TurntableConfig {
    /// Commanded rotation schedule (of the inner axis on a dual-axis table).
    pub schedule: Schedule,
    /// The outer gimbal's settings, used when the scheme is dual-axis
    /// ([`TurntableConfig::is_dual`]). A dual-axis table carries every sensor on the inner
    /// gimbal ([`Structure::Traditional`]).
    pub outer: OuterGimbal,
    /// Rotation-rate error δΩ, rad/s, added to the magnitude of the commanded rate.
    pub rate_error_rps: f64,
    /// Sensor placement.
    pub structure: Structure,
    /// Which rotating sensors the g-s tilt moves (the frame of the rotating accelerometers:
    /// g, or s). Like the structure, a fact of the design that the computer knows.
    pub tilted_sensors: TiltedSensors,
    /// The true geometry.
    pub geometry: Geometry,
    /// What the navigation computer assumes of the geometry.
    pub assumed: AssumedGeometry,
    /// Calibration residuals (used only when `assumed` is [`AssumedGeometry::Calibrated`]).
    pub residuals: Residuals,
    /// Encoder errors.
    pub encoder: Encoder,
    /// The commanded scheme when the scenario gives one (`turntable.scheme` or
    /// `[[turntable.steps]]`) instead of `schedule`; `None` = `schedule` alone commands the
    /// table. A single-axis scheme with unbounded acceleration also sets an equivalent
    /// `schedule`, which the engine runs today.
    pub scheme: Option<Scheme>,
    /// Angular acceleration limit of each gimbal axis, rad/s² (`f64::INFINITY` = a step in
    /// rate, today's behaviour).
    pub max_accel_rps2: f64,
    /// Which axis of the fixed layer the outer gimbal axis lies along (dual-axis schemes).
    pub outer_axis: OuterAxis,
}

impl Default for TurntableConfig {
    fn default() -> Self {
        Self {
            schedule: Schedule::None,
            outer: OuterGimbal::default(),
            rate_error_rps: 0.0,
            structure: Structure::Modified,
            tilted_sensors: TiltedSensors::All,
            geometry: Geometry::nominal(),
            assumed: AssumedGeometry::Nominal,
            residuals: Residuals::default(),
            encoder: Encoder::default(),
            scheme: None,
            max_accel_rps2: f64::INFINITY,
            outer_axis: OuterAxis::Y,
        }
    }
}

impl TurntableConfig {
    /// Whether the table has two axes: its scheme turns the outer one.
    pub fn is_dual(&self) -> bool {
        self.scheme.as_ref().is_some_and(Scheme::is_dual)
    }

    /// The true (`with_rate_errors`) or commanded motion of the inner and the outer axis: the
    /// scheme's profiles, or, for a table commanded by its schedule (a scheme that is one of
    /// the schedules, with unbounded acceleration, runs as that schedule, bit for bit), the
    /// schedule's profile and a still outer axis. The scenario refuses a scheme whose
    /// profiles cannot be built ([`Scheme::profiles`]); such a scheme built by hand turns
    /// neither axis.
    pub fn axis_profiles(&self, with_rate_errors: bool) -> [AxisProfile; 2] {
        let (ei, eo) = if with_rate_errors {
            (self.rate_error_rps, self.outer.rate_error_rps)
        } else {
            (0.0, 0.0)
        };
        let as_schedule = self
            .scheme
            .as_ref()
            .filter(|_| self.max_accel_rps2.is_infinite())
            .and_then(Schedule::from_scheme);
        // A schedule on a table that accelerates at a bounded rate runs as its scheme.
        let bounded = (self.scheme.is_none() && self.max_accel_rps2.is_finite())
            .then(|| self.schedule.to_scheme())
            .flatten();
        match (self.scheme.as_ref().or(bounded.as_ref()), as_schedule) {
            // The scheme's own schedule (the scenario also sets it as `schedule`).
            (_, Some(schedule)) => [
                AxisProfile::from_schedule(&schedule, ei),
                AxisProfile::still(),
            ],
            (Some(s), None) => s
                .profiles([self.max_accel_rps2; 2], [ei, eo])
                .unwrap_or_else(|_| [AxisProfile::still(), AxisProfile::still()]),
            (None, None) => [
                AxisProfile::from_schedule(&self.schedule, ei),
                AxisProfile::still(),
            ],
        }
    }

    /// The geometry the navigation computer uses: coincident frames, the true geometry, or
    /// the true geometry less the residuals.
    pub fn assumed_geometry(&self) -> Geometry {
        match self.assumed {
            AssumedGeometry::Nominal => Geometry::nominal(),
            AssumedGeometry::True => self.geometry,
            AssumedGeometry::Calibrated => {
                let g = &self.geometry;
                let r = &self.residuals;
                let less = |t: [f64; 3], d: [f64; 3]| core::array::from_fn(|k| t[k] - d[k]);
                Geometry {
                    tilt_gs: less(g.tilt_gs, r.tilt_gs),
                    tilt_sf: less(g.tilt_sf, r.tilt_sf),
                    fixed_to_body: less(g.fixed_to_body, r.fixed_to_body),
                }
            }
        }
    }

    /// The encoder offset the navigation computer subtracts from each reading, rad: none when
    /// uncalibrated, the true offset (`Encoder::bias_rad`) when calibrated exactly, the true
    /// offset less its residual otherwise. (The encoder scale-factor error is not calibrated.)
    pub fn assumed_encoder_offset_rad(&self) -> f64 {
        match self.assumed {
            AssumedGeometry::Nominal => 0.0,
            AssumedGeometry::True => self.encoder.bias_rad,
            AssumedGeometry::Calibrated => self.encoder.bias_rad - self.residuals.encoder[0],
        }
    }

    /// The outer gimbal as the computer assumes it: its bearing tilt and encoder offset as
    /// for the inner axis (zero when uncalibrated, true, or true less the residuals); `None`
    /// for a single-axis table. (The computer's encoder scale factor is nominal, as for the
    /// inner axis.)
    pub fn assumed_outer(&self) -> Option<OuterGimbal> {
        if !self.is_dual() {
            return None;
        }
        let o = &self.outer;
        let (tilt, offset) = match self.assumed {
            AssumedGeometry::Nominal => ([0.0; 3], 0.0),
            AssumedGeometry::True => (o.tilt, o.encoder.bias_rad),
            AssumedGeometry::Calibrated => {
                let r = &self.residuals;
                (
                    core::array::from_fn(|k| o.tilt[k] - r.tilt_outer[k]),
                    o.encoder.bias_rad - r.encoder[1],
                )
            }
        };
        Some(OuterGimbal {
            tilt,
            encoder: Encoder {
                bias_rad: offset,
                scale_factor: 0.0,
                resolution_rad: o.encoder.resolution_rad,
            },
            ..*o
        })
    }

    /// Whether the computer knows the geometry and the encoder offset exactly (what it
    /// assumes equals the truth), as a perfect calibration does.
    pub fn computer_knows_the_table(&self) -> bool {
        let o = &self.outer;
        let outer_known = self
            .assumed_outer()
            .is_none_or(|a| a.tilt == o.tilt && a.encoder.bias_rad == o.encoder.bias_rad);
        self.assumed_geometry() == self.geometry
            && self.assumed_encoder_offset_rad() == self.encoder.bias_rad
            && outer_known
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::math::DEG;

    /// The single-axis table motion as the engine had it before [`AxisProfile`]: the oracle
    /// of the bit-for-bit tests below.
    /// The true motion of the table: the commanded schedule with a rate error.
    ///
    /// θ(t) is evaluated in closed form from the phase list (no accumulation over time), so a
    /// 10-hour run has the same angle accuracy as a 10-second one.
    #[derive(Clone, Debug)]
    struct TableMotion {
        phases: alloc::vec::Vec<Phase>,
        period_s: f64,
        angle_per_period: f64,
        /// Phase start times and start angles within one period.
        starts: alloc::vec::Vec<(f64, f64)>,
    }

    impl TableMotion {
        /// The true table motion for `schedule` with rate error `rate_error_rps` added to the
        /// magnitude of every non-zero commanded rate (in the direction of that rate); the phase
        /// durations are those commanded.
        fn new(schedule: &Schedule, rate_error_rps: f64) -> Self {
            let mut phases = schedule.phases();
            for p in phases.iter_mut() {
                if p.rate_rps != 0.0 {
                    p.rate_rps += rate_error_rps * p.rate_rps.signum();
                }
            }
            let mut starts = alloc::vec::Vec::with_capacity(phases.len());
            let (mut t, mut a) = (0.0, 0.0);
            for p in &phases {
                starts.push((t, a));
                t += p.duration_s;
                a += p.duration_s * p.rate_rps;
            }
            Self {
                phases,
                period_s: t,
                angle_per_period: a,
                starts,
            }
        }

        /// Locates `t` (s, ≥ 0): the phase index, the time into it and the angle at its start.
        #[inline]
        fn locate(&self, t: f64) -> Option<(usize, f64, f64)> {
            match self.phases.len() {
                0 => None,
                1 if self.period_s.is_infinite() => Some((0, t, 0.0)),
                _ => {
                    let n = crate::model::math::floor(t / self.period_s);
                    let tp = t - n * self.period_s;
                    let base = n * self.angle_per_period;
                    // A handful of phases: a linear scan is fastest.
                    let mut i = self.phases.len() - 1;
                    for (k, s) in self.starts.iter().enumerate().skip(1) {
                        if tp < s.0 {
                            i = k - 1;
                            break;
                        }
                    }
                    let (ts, a0) = self.starts[i];
                    Some((i, tp - ts, base + a0))
                }
            }
        }

        /// True table angle θ(t), rad (θ(0) = 0).
        #[inline]
        fn angle(&self, t: f64) -> f64 {
            match self.locate(t) {
                None => 0.0,
                Some((i, dt, a0)) => a0 + self.phases[i].rate_rps * dt,
            }
        }

        /// True table rate θ̇(t), rad/s.
        #[inline]
        fn rate(&self, t: f64) -> f64 {
            match self.locate(t) {
                None => 0.0,
                Some((i, _, _)) => self.phases[i].rate_rps,
            }
        }

        /// Whether θ(t) is linear on [t0, t1] (no phase change strictly inside).
        fn is_linear_on(&self, t0: f64, t1: f64) -> bool {
            match self.locate(t0) {
                None => true,
                Some((i, dt, _)) => dt + (t1 - t0) <= self.phases[i].duration_s + 1e-12,
            }
        }

        /// The times in (t0, t1) where the rate changes, in order (at most `out.len()`).
        fn breakpoints(&self, t0: f64, t1: f64, out: &mut alloc::vec::Vec<f64>) {
            out.clear();
            let Some((mut i, dt, _)) = self.locate(t0) else {
                return;
            };
            let mut t = t0 - dt + self.phases[i].duration_s;
            while t < t1 {
                if t > t0 {
                    out.push(t);
                }
                i = (i + 1) % self.phases.len();
                t += self.phases[i].duration_s;
            }
        }
    }

    #[test]
    fn paper_matrix_is_the_printed_product() {
        // Linearized, eq. (6) is I + [[0, γ, −α], [−γ, 0, β], [α, −β, 0]] (the paper's eq. 8).
        let (a, b, c) = (1e-6, 2e-6, 3e-6);
        let m = paper_tilt_matrix(a, b, c);
        let lin = Matrix3::new(1.0, c, -a, -c, 1.0, b, a, -b, 1.0);
        // The neglected terms are products of two angles: each |entry| ≤ (|α|+|β|+|γ|)²/2.
        let bound = 3.0 * (a + b + c) * (a + b + c) / 2.0;
        assert!((m - lin).norm() < bound);
        assert!((m * m.transpose() - Matrix3::identity()).norm() < 1e-15);
    }

    #[test]
    fn schedules_give_piecewise_linear_angles() {
        let w = 6.0 * DEG;
        let cont = TableMotion::new(&Schedule::Continuous { rate_rps: -w }, 0.0);
        assert!((cont.angle(10.0) + 60.0 * DEG).abs() < 1e-15);
        let rec = TableMotion::new(
            &Schedule::Reciprocating {
                rate_rps: w,
                amplitude_rad: 180.0 * DEG,
            },
            0.0,
        );
        assert!((rec.angle(30.0) - 180.0 * DEG).abs() < 1e-12);
        assert!((rec.angle(45.0) - 90.0 * DEG).abs() < 1e-12);
        assert!(rec.angle(60.0).abs() < 1e-12);
        assert!((rec.rate(40.0) + w).abs() < 1e-15);
        let idx = TableMotion::new(
            &Schedule::Indexed {
                rate_rps: w,
                step_rad: 90.0 * DEG,
                dwell_s: 5.0,
            },
            0.0,
        );
        assert!((idx.angle(17.0) - 90.0 * DEG).abs() < 1e-12);
        assert!((idx.angle(20.0 + 15.0) - 180.0 * DEG).abs() < 1e-12);
        let mut bp = alloc::vec::Vec::new();
        idx.breakpoints(14.0, 21.0, &mut bp);
        assert_eq!(bp.len(), 2);
        assert!((bp[0] - 15.0).abs() < 1e-12 && (bp[1] - 20.0).abs() < 1e-12);
        assert!(!idx.is_linear_on(14.9, 15.1) && idx.is_linear_on(15.0, 16.0));
        // Rate error adds to the magnitude.
        let err = TableMotion::new(&Schedule::Continuous { rate_rps: -w }, 0.01 * DEG);
        assert!((err.rate(1.0) + w + 0.01 * DEG).abs() < 1e-15);
    }

    #[test]
    fn axis_profile_is_table_motion_bit_for_bit() {
        // AxisProfile::from_schedule must perform TableMotion's float operations exactly, so
        // the engine can move onto it without changing one result: compare the bits of
        // angle and rate, is_linear_on/is_uniform_on and the breakpoints at many instants
        // over several periods (including the instants of phase changes), with and without
        // a rate error, for every kind of schedule.
        let w = 6.0 * DEG;
        let schedules = [
            Schedule::None,
            Schedule::Continuous { rate_rps: w },
            Schedule::Continuous { rate_rps: -w },
            Schedule::Reciprocating {
                rate_rps: w,
                amplitude_rad: 360.0 * DEG,
            },
            Schedule::Indexed {
                rate_rps: w,
                step_rad: 180.0 * DEG,
                dwell_s: 0.0,
            },
            Schedule::Indexed {
                rate_rps: -w,
                step_rad: 90.0 * DEG,
                dwell_s: 7.3,
            },
        ];
        let mut checked = 0;
        for sch in &schedules {
            for err in [0.0, 0.013 * DEG, -0.2 * DEG] {
                let tm = TableMotion::new(sch, err);
                let ap = AxisProfile::from_schedule(sch, err);
                let (mut b1, mut b2) = (alloc::vec::Vec::new(), alloc::vec::Vec::new());
                for k in 0..20_000 {
                    // An irrational step (≈ 0.0137 s) over 274 s, plus exact phase ends.
                    let t = k as f64 * 0.013_7 * core::f64::consts::SQRT_2;
                    for t in [t, (k / 100) as f64 * 15.0, (k / 100) as f64 * 60.0] {
                        assert_eq!(tm.angle(t).to_bits(), ap.angle(t).to_bits(), "{sch:?} {t}");
                        assert_eq!(tm.rate(t).to_bits(), ap.rate(t).to_bits(), "{sch:?} {t}");
                        assert_eq!(tm.is_linear_on(t, t + 0.01), ap.is_uniform_on(t, t + 0.01));
                        tm.breakpoints(t, t + 40.0, &mut b1);
                        ap.breakpoints(t, t + 40.0, &mut b2);
                        assert_eq!(b1, b2);
                        checked += 1;
                    }
                }
            }
        }
        assert_eq!(checked, 6 * 3 * 60_000);
    }

    #[test]
    fn single_axis_presets_are_their_schedules_bit_for_bit() {
        // With unbounded acceleration the presets continuous, reciprocating and indexed move
        // the inner axis exactly as schedule = "continuous", "reciprocating" (±360°) and
        // "indexed" (180°, no dwell) at the [turntable] defaults (6 °/s), rate error or not.
        use crate::table::scheme::{preset, SchemePreset};
        let w = 6.0 * DEG;
        let pairs = [
            (
                SchemePreset::Continuous,
                Schedule::Continuous { rate_rps: w },
            ),
            (
                SchemePreset::Reciprocating,
                Schedule::Reciprocating {
                    rate_rps: w,
                    amplitude_rad: 360.0 * DEG,
                },
            ),
            (
                SchemePreset::Indexed,
                Schedule::Indexed {
                    rate_rps: w,
                    step_rad: 180.0 * DEG,
                    dwell_s: 0.0,
                },
            ),
        ];
        for (p, sch) in pairs {
            for err in [0.0, 0.02 * DEG] {
                let tm = TableMotion::new(&sch, err);
                let [inner, outer] = preset(p, OuterAxis::Y)
                    .profiles([f64::INFINITY; 2], [err, 0.0])
                    .unwrap();
                for k in 0..5000 {
                    let t = k as f64 * 0.173;
                    assert_eq!(tm.angle(t).to_bits(), inner.angle(t).to_bits(), "{p} {t}");
                    assert_eq!(tm.rate(t).to_bits(), inner.rate(t).to_bits(), "{p} {t}");
                    assert_eq!(outer.angle(t), 0.0);
                }
            }
        }
    }

    /// A geometry with every tilt of the order of a degree, none zero: the interval-mean tests'
    /// table.
    fn tilted() -> Geometry {
        Geometry {
            tilt_gs: [0.02, -0.01, 0.03],
            tilt_sf: [0.01, 0.02, -0.02],
            fixed_to_body: [0.001, 0.0, 0.002],
        }
    }

    #[test]
    fn mean_rotation_integrates_exactly() {
        // (1/T)∫R_z(θ0 + θ̇t)dt for θ swept by Δ has x-y block R_z(θ_mid)·sin(Δ/2)/(Δ/2):
        // compare with a 2000-point midpoint rule (error ≈ Δ²/(24·2000²)).
        let m = tilted().matrices();
        let (t0, t1) = (0.4, 1.3);
        let n = 2000;
        let mut acc = Matrix3::zeros();
        for k in 0..n {
            let th = t0 + (t1 - t0) * (k as f64 + 0.5) / n as f64;
            acc += m.c_g_b(th).matrix();
        }
        acc /= n as f64;
        assert!((acc - m.c_g_b_mean(t0, t1).matrix()).norm() < 1e-7);
        let sc = |t: f64| t.sin_cos();
        assert!(
            (m.c_g_b_mean_sc(t0, sc(t0), t1, sc(t1)).matrix() - m.c_g_b_mean(t0, t1).matrix())
                .norm()
                < 1e-14
        );
    }

    #[test]
    fn the_mean_map_is_not_a_rotation() {
        // C̄_g^b = C_r^b · M · C_g^s with M = R_z(θ_mid) shortened by k = sinc(Δ/2) in x and y,
        // so det C̄_g^b = k² exactly and its singular values are k, k, 1: the averaged map has
        // to be a LinearMap. Rounding of unit-size 3×3 products: 1e-14. Over a dwell (Δ = 0)
        // it is the rotation itself.
        let m = tilted().matrices();
        let (t0, t1) = (0.4, 1.3);
        let k = sinc(0.5 * (t1 - t0));
        let mean = m.c_g_b_mean(t0, t1).matrix();
        assert!((mean.determinant() - k * k).abs() < 1e-14);
        assert!((mean.transpose() * mean - Matrix3::identity()).norm() > 0.5 * (1.0 - k * k));
        let dwell = m.c_g_b_mean(t0, t0).matrix();
        assert!((dwell - m.c_g_b(t0).matrix()).norm() < 1e-15);
    }

    /// `c_b_g_sum2` returns each of its two sums with the bits `c_b_g_sum` gives it alone
    /// (on x86_64 it runs them in SSE2 lanes), `c_b_g_simpson2` those of `c_b_g_sum` on the
    /// Simpson terms formed in scalar code, and `c_b_f2` those of nalgebra's C_b^f products:
    /// exact equality over 3000 random geometries
    /// (tilts up to 0.5 rad, so that no entry of A, B, D is special; one in eight coincident
    /// frames) with one and three terms of random magnitudes (10⁻⁸ to 10⁸, as increments of
    /// both kinds), signed zeros among the components and the sines, and every fourth single
    /// term a zero increment. Bit equality is the claim; the test can fail: the same sums
    /// regrouped, Aᵀ(Σcu) + (Bᵀ(Σsu) + Dᵀ(Σu)), differ in some last bit for these inputs,
    /// and sums started from the first term instead of +0.0 give −0.0 for the zero
    /// increments on coincident frames (both checked by hand on the SSE2 code).
    #[test]
    fn the_paired_turned_sums_are_two_single_ones_bit_for_bit() {
        let mut rng = crate::model::rng::Stream::new(11, 0);
        // A normal draw times 10^±8, one in eight a zero of its sign.
        let r = |rng: &mut crate::model::rng::Stream| {
            let x = rng.normal() * libm::pow(10.0, 8.0 * (2.0 * rng.uniform() - 1.0));
            if rng.uniform() < 0.125 {
                0.0_f64.copysign(x)
            } else {
                x
            }
        };
        let bits = |v: Vec3<G>| v.raw().map(f64::to_bits);
        let mut regrouped_differs = false;
        for case in 0..3000 {
            let mut angle = || 0.5 * (2.0 * rng.uniform() - 1.0);
            let mut geometry = Geometry {
                tilt_gs: [angle(), angle(), angle()],
                tilt_sf: [angle(), angle(), angle()],
                fixed_to_body: [angle(), angle(), angle()],
            };
            if case % 8 == 0 {
                // Coincident frames: A, B, D of zeros and ones, whose products of zero
                // increments keep the signs of the sums' zeros.
                geometry = Geometry::nominal();
            }
            let m = geometry.matrices();
            let mut term = || {
                // sin θ of a zero θ is that zero, sign and all.
                let sc = crate::model::math::sin_cos(r(&mut rng) * 1e-8);
                let mut v = || Vec3::<B>::new(r(&mut rng), r(&mut rng), r(&mut rng));
                (sc, v(), v())
            };
            let mut one = [term()];
            if case % 4 == 0 {
                // Zero increments: the sums' +0.0 start decides the signs of the zeros.
                one[0].1 = Vec3::new(-0.0, -0.0, -0.0);
                one[0].2 = Vec3::new(0.0, -0.0, 0.0);
            }
            let three = [term(), term(), term()];
            let (u1, v1) = m.c_b_g_sum2(one);
            assert_eq!(
                bits(u1),
                bits(m.c_b_g_sum(one.map(|(sc, u, _)| (sc, u)))),
                "{case}"
            );
            assert_eq!(
                bits(v1),
                bits(m.c_b_g_sum(one.map(|(sc, _, v)| (sc, v)))),
                "{case}"
            );
            let (u3, v3) = m.c_b_g_sum2(three);
            let single_u = m.c_b_g_sum(three.map(|(sc, u, _)| (sc, u)));
            assert_eq!(bits(u3), bits(single_u), "{case}");
            assert_eq!(
                bits(v3),
                bits(m.c_b_g_sum(three.map(|(sc, _, v)| (sc, v)))),
                "{case}"
            );
            // The Simpson form: (Δ, x₀, x₁) of each set, the weight T/6 of a 50-1000 Hz IMU.
            let w = (1.0 + 19.0 * rng.uniform()) * 1e-3 / 6.0;
            let (p, q) = ([0, 1, 2].map(|j| three[j].1), [0, 1, 2].map(|j| three[j].2));
            let sc = [0, 1, 2].map(|j| three[j].0);
            let (ps, qs) = m.c_b_g_simpson2(sc, w, p, q);
            let simpson = |[delta, x0, x1]: [Vec3<B>; 3]| {
                let (u0, u1) = (x0 * w, x1 * w);
                [(sc[0], u0), (sc[1], u1), (sc[2], delta - u0 - u1)]
            };
            assert_eq!(bits(ps), bits(m.c_b_g_sum(simpson(p))), "{case}");
            assert_eq!(bits(qs), bits(m.c_b_g_sum(simpson(q))), "{case}");
            // The fixed layer's pair against nalgebra's products.
            let (fu, fv) = m.c_b_f2(p[0], q[0]);
            let c_b_f = m.c_f_b.transpose();
            let raw_bits = |v: Vector3<f64>| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
            assert_eq!(raw_bits(fu.raw()), raw_bits((c_b_f * p[0]).raw()), "{case}");
            assert_eq!(raw_bits(fv.raw()), raw_bits((c_b_f * q[0]).raw()), "{case}");
            let (mut cu, mut su, mut uu) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
            for ((s, c), u, _) in three {
                cu += u.raw() * c;
                su += u.raw() * s;
                uu += u.raw();
            }
            let regrouped = m.a.transpose() * cu + (m.b.transpose() * su + m.d.transpose() * uu);
            regrouped_differs |= bits(Vec3::from_raw(regrouped)) != bits(single_u);
        }
        assert!(
            regrouped_differs,
            "the inputs never tell a regrouped sum apart"
        );
    }
}
