//! The dual-axis gimbal chain: where the sensor frame g points when two axes turn, and what
//! the two turns add to the sensors' angular increments.
//!
//! The chain (frames of [`crate::model::frames`], plus two of the outer gimbal's own):
//!
//! C_g^b(θ_o, θ_i) = C_f^b · C_ob^f · R_u(θ_o) · C_r^o · R_z(θ_i) · C_g^s
//!
//! - f, the fixed layer, mounted in b by [`Geometry::fixed_to_body`];
//! - ob, the outer axis's bearing frame, tilted against f by [`OuterGimbal::tilt`];
//! - o, the outer gimbal, turned by θ_o about u = ob's x or y ([`OuterAxis`]);
//! - r, the inner axis's bearing frame on the outer gimbal, tilted against o by
//!   [`Geometry::tilt_sf`] — on a dual-axis table its b angle tilts the inner axis toward the
//!   outer one (their non-orthogonality) and its a angle within the plane normal to u;
//! - s, the inner gimbal, turned by θ_i about r's z; g, the sensors, tilted against s by the
//!   g-s angles.
//!
//! Where do the table rates get into the gyros? g turns against f at
//! ω_fg^g = C_s^g e_z θ̇_i + C_o^g u θ̇_o: the inner term along a fixed direction of g (as on a
//! single-axis table), the outer term along a direction of g that turns with θ_i.
//!
//! Both rotations are affine in their sine and cosine, R_u(θ) = uuᵀ + cos θ (I − uuᵀ) +
//! sin θ [u×], so C_g^b is a sum of nine constant matrices weighted by products of
//! {1, cos θ_o, sin θ_o} and {1, cos θ_i, sin θ_i}. Over an interval in which both angles move
//! linearly, the mean of each product is exact in closed form (a product of sines and
//! cosines is a sum of sines and cosines of θ_o ± θ_i, whose means are chords), so the mean
//! map that carries a constant sensor error into b needs no quadrature.

use crate::model::frames::{LinearMap, Rot, Vec3, B, G};
use crate::model::math::sin_cos;
use crate::table::scheme::OuterAxis;
use crate::table::turntable::{mean_sin_cos, Geometry, OuterGimbal, TurntableConfig};
use nalgebra::{Matrix3, Vector3};

/// The three constant matrices of a rotation about unit axis `u`: R_u(θ) = m[0] + cos θ·m[1]
/// + sin θ·m[2].
fn rotation_parts(u: Vector3<f64>) -> [Matrix3<f64>; 3] {
    let uu = u * u.transpose();
    [uu, Matrix3::identity() - uu, u.cross_matrix()]
}

/// Weights of the nine products for angles with sines and cosines (s_o, c_o), (s_i, c_i):
/// w[3j + k] = f_j(θ_o) g_k(θ_i), f = (1, cos θ_o, sin θ_o), g = (1, cos θ_i, sin θ_i).
#[inline]
fn point_weights((so, co): (f64, f64), (si, ci): (f64, f64)) -> [f64; 9] {
    [1.0, ci, si, co, co * ci, co * si, so, so * ci, so * si]
}

/// The same weights averaged over an interval in which θ_o goes linearly from `o0` to `o1`
/// and θ_i from `i0` to `i1` (each angle with its sine and cosine at the ends): the means
/// of sin and cos of θ_o, θ_i and θ_o ± θ_i by the chord ([`mean_sin_cos`]), and
/// cos θ_o cos θ_i = ½[cos(θ_o − θ_i) + cos(θ_o + θ_i)] and its kin for the products.
fn mean_weights(o0: Angle, o1: Angle, i0: Angle, i1: Angle) -> [f64; 9] {
    let (mso, mco) = mean_sin_cos(o0.rad, o0.sc, o1.rad, o1.sc);
    let (msi, mci) = mean_sin_cos(i0.rad, i0.sc, i1.rad, i1.sc);
    let (p0, p1) = (o0.plus(i0), o1.plus(i1));
    let (d0, d1) = (o0.minus(i0), o1.minus(i1));
    let (msp, mcp) = mean_sin_cos(p0.rad, p0.sc, p1.rad, p1.sc);
    let (msd, mcd) = mean_sin_cos(d0.rad, d0.sc, d1.rad, d1.sc);
    [
        1.0,
        mci,
        msi,
        mco,
        0.5 * (mcd + mcp),
        0.5 * (msp - msd),
        mso,
        0.5 * (msp + msd),
        0.5 * (mcd - mcp),
    ]
}

/// An angle with its sine and cosine, (sin, cos).
#[derive(Clone, Copy, Debug)]
pub struct Angle {
    /// The angle, rad.
    pub rad: f64,
    /// (sin, cos) of it.
    pub sc: (f64, f64),
}

impl Angle {
    /// The angle `rad` with its sine and cosine.
    #[inline]
    pub fn new(rad: f64) -> Self {
        Self {
            rad,
            sc: sin_cos(rad),
        }
    }
    /// The sum, its sine and cosine by the addition theorems.
    #[inline]
    fn plus(self, o: Angle) -> Angle {
        let ((sa, ca), (sb, cb)) = (self.sc, o.sc);
        Angle {
            rad: self.rad + o.rad,
            sc: (sa * cb + ca * sb, ca * cb - sa * sb),
        }
    }
    /// The difference, its sine and cosine by the addition theorems.
    #[inline]
    fn minus(self, o: Angle) -> Angle {
        let ((sa, ca), (sb, cb)) = (self.sc, o.sc);
        Angle {
            rad: self.rad - o.rad,
            sc: (sa * cb - ca * sb, ca * cb + sa * sb),
        }
    }
}

impl TurntableConfig {
    /// C_g^b with the outer gimbal at `theta_o` and the inner axis at `theta_i` (rad): the
    /// matrices the IMU model senses with (for a single-axis table, `theta_o` does not
    /// matter). The log's published frames are checked against it.
    pub fn c_g_b(&self, theta_o: f64, theta_i: f64) -> Rot<G, B> {
        ChainMatrices::new(&self.geometry, self.outer_axis, &self.outer).c_g_b(theta_o, theta_i)
    }
}

/// The constant matrices of a dual-axis chain, so that C_g^b(θ_o, θ_i) costs nine scaled
/// additions.
#[derive(Clone, Debug)]
pub struct ChainMatrices {
    /// K[3j + k] = C_f^b C_ob^f U_j C_r^o Z_k C_g^s (U, Z the parts of R_u and R_z).
    k: [Matrix3<f64>; 9],
    /// The outer axis in g at θ_i: a(θ_i) = a[0] + cos θ_i·a[1] + sin θ_i·a[2].
    outer_g: [Vector3<f64>; 3],
    /// The inner (spin) axis in g, C_s^g e_z.
    spin_g: Vec3<G>,
    /// The outer axis in b, C_f^b C_ob^f u (fixed: the outer bearing does not turn).
    outer_b: Vec3<B>,
    /// The inner axis in b at θ_o: C_f^b C_ob^f R_u(θ_o) C_r^o e_z = Σ_j f_j(θ_o) spin_b[j].
    spin_b: [Vector3<f64>; 3],
    /// C_r^b at θ_o = Σ_j f_j(θ_o) carrier[j]: C_f^b C_ob^f U_j C_r^o.
    carrier: [Matrix3<f64>; 3],
}

impl ChainMatrices {
    /// The chain of `geometry` (the inner axis's tilts and the mounting) with an outer gimbal
    /// `outer` turning about f's `axis`.
    pub fn new(geometry: &Geometry, axis: OuterAxis, outer: &OuterGimbal) -> Self {
        let c_ob_b = geometry.c_f_b().matrix() * outer.c_ob_f();
        let c_r_o = geometry.c_r_f().matrix();
        let c_g_s = geometry.c_g_s().matrix();
        let u = axis.unit();
        let ez = Vector3::new(0.0, 0.0, 1.0);
        let up = rotation_parts(u);
        let zp = rotation_parts(ez);
        let k = core::array::from_fn(|n| c_ob_b * up[n / 3] * c_r_o * zp[n % 3] * c_g_s);
        // a(θ_i) = C_g^sᵀ R_z(θ_i)ᵀ C_r^oᵀ u, and R_z(θ)ᵀ = Z₀ + cos θ Z₁ − sin θ Z₂.
        let w = c_r_o.transpose() * u;
        let outer_g = [
            c_g_s.transpose() * zp[0] * w,
            c_g_s.transpose() * zp[1] * w,
            -(c_g_s.transpose() * zp[2] * w),
        ];
        let spin_b = core::array::from_fn(|j| c_ob_b * up[j] * c_r_o * ez);
        let carrier = core::array::from_fn(|j| c_ob_b * up[j] * c_r_o);
        Self {
            carrier,
            k,
            outer_g,
            spin_g: geometry.spin_axis_g(),
            outer_b: Vec3::from_raw(c_ob_b * u),
            spin_b,
        }
    }

    /// Σ w_n K_n.
    #[inline]
    fn combine(&self, w: &[f64; 9]) -> Matrix3<f64> {
        let mut m = self.k[0] * w[0];
        for (k, &wn) in self.k.iter().zip(w).skip(1) {
            m += k * wn;
        }
        m
    }

    /// C_g^b for outer and inner angles with these sines and cosines (each pair on the unit
    /// circle to rounding, which makes the result a rotation).
    #[inline]
    pub fn c_g_b_sc(&self, outer: (f64, f64), inner: (f64, f64)) -> Rot<G, B> {
        Rot::from_matrix_unchecked(self.combine(&point_weights(outer, inner)))
    }

    /// C_g^b(θ_o, θ_i).
    #[inline]
    pub fn c_g_b(&self, theta_o: f64, theta_i: f64) -> Rot<G, B> {
        self.c_g_b_sc(sin_cos(theta_o), sin_cos(theta_i))
    }

    /// ∫ C_g^b dt / T over an interval in which both angles move linearly between these
    /// ends: exact (see the module documentation). A [`LinearMap`], not a rotation.
    #[inline]
    pub fn c_g_b_mean(&self, o0: Angle, o1: Angle, i0: Angle, i1: Angle) -> LinearMap<G, B> {
        LinearMap::from_matrix(self.combine(&mean_weights(o0, o1, i0, i1)))
    }

    /// The inner (spin) axis in g, C_s^g e_z.
    #[inline]
    pub fn spin_axis_g(&self) -> Vec3<G> {
        self.spin_g
    }

    /// The outer axis in g, C_o^g u, for the inner angle's (sin, cos).
    #[inline]
    pub fn outer_axis_g(&self, (si, ci): (f64, f64)) -> Vec3<G> {
        Vec3::from_raw(self.outer_g[0] + self.outer_g[1] * ci + self.outer_g[2] * si)
    }

    /// The mean of the outer axis in g over θ_i moving linearly between `i0` and `i1`.
    #[inline]
    pub fn outer_axis_g_mean(&self, i0: Angle, i1: Angle) -> Vec3<G> {
        self.outer_axis_g(mean_sin_cos(i0.rad, i0.sc, i1.rad, i1.sc))
    }

    /// The outer axis in b (fixed).
    #[inline]
    pub fn outer_axis_b(&self) -> Vec3<B> {
        self.outer_b
    }

    /// C_r^b at outer angle θ_o: where the inner axis's bearing frame sits in b. With the outer
    /// gimbal standing still the chain is a single-axis table with this carrier
    /// ([`crate::table::turntable::GeometryMatrices::with_carrier`]).
    pub fn carrier_b(&self, theta_o: f64) -> Rot<crate::model::frames::R, B> {
        let (s, c) = sin_cos(theta_o);
        Rot::from_matrix_unchecked(self.carrier[0] + self.carrier[1] * c + self.carrier[2] * s)
    }

    /// The inner axis in b at θ_o.
    #[inline]
    pub fn spin_axis_b(&self, theta_o: f64) -> Vec3<B> {
        let (s, c) = sin_cos(theta_o);
        Vec3::from_raw(self.spin_b[0] + self.spin_b[1] * c + self.spin_b[2] * s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::attitude::{rot_x, rot_y, rot_z};

    fn tilted() -> (Geometry, OuterGimbal, OuterAxis) {
        let g = Geometry {
            tilt_gs: [0.02, -0.01, 0.03],
            tilt_sf: [0.01, 0.02, -0.02],
            fixed_to_body: [0.001, 0.0, 0.002],
        };
        let o = OuterGimbal {
            tilt: [0.004, -0.003, 0.005],
            rate_error_rps: 0.0,
            encoder: Default::default(),
        };
        (g, o, OuterAxis::Y)
    }

    /// The nine-matrix form is the chain's product: the same matrices multiplied in order,
    /// to the rounding of a few 3×3 products of unit-size matrices (1e-15 each; 1e-14).
    #[test]
    fn the_expansion_is_the_chain_product() {
        let (g, o, _) = tilted();
        for axis in [OuterAxis::X, OuterAxis::Y] {
            let chain = ChainMatrices::new(&g, axis, &o);
            let r_u = |t: f64| match axis {
                OuterAxis::X => rot_x(t),
                OuterAxis::Y => rot_y(t),
            };
            for (to, ti) in [(0.3, -1.2), (2.9, 0.7), (-4.0, 3.3)] {
                let want = g.c_f_b().matrix()
                    * o.c_ob_f()
                    * r_u(to)
                    * g.c_r_f().matrix()
                    * rot_z(ti)
                    * g.c_g_s().matrix();
                assert!((chain.c_g_b(to, ti).matrix() - want).norm() < 1e-14);
                // The outer axis in g: C_g^bᵀ (C_f^b C_ob^f u), with u fixed by R_u.
                let a_b = chain.outer_axis_b().raw();
                let a_g = want.transpose() * a_b;
                let got = chain.outer_axis_g(ti.sin_cos()).raw();
                assert!((got - a_g).norm() < 1e-14, "{got:?} {a_g:?}");
                // The inner axis in b: C_g^b C_s^g e_z.
                let s_b = want * chain.spin_axis_g().raw();
                assert!((chain.spin_axis_b(to).raw() - s_b).norm() < 1e-14);
            }
        }
    }

    /// The closed-form mean against a 4000-point midpoint rule while both axes turn. The
    /// fastest term turns by Δ = |Δθ_o| + |Δθ_i| = 2.4 rad, and the rule's error is
    /// Δ²/(24·n²) of its amplitude: 1.5e-8 per unit, at most three such units of matrix norm
    /// in the sum (4.5e-8; assert 5e-8). Exactly the point value when neither turns.
    #[test]
    fn the_mean_map_is_exact_for_linear_angles() {
        let (g, o, axis) = tilted();
        let chain = ChainMatrices::new(&g, axis, &o);
        let (o0, o1, i0, i1) = (0.2, 1.1, -0.4, 1.1);
        let n = 4000;
        let mut acc = Matrix3::zeros();
        for k in 0..n {
            let f = (k as f64 + 0.5) / n as f64;
            acc += chain.c_g_b(o0 + (o1 - o0) * f, i0 + (i1 - i0) * f).matrix();
        }
        acc /= n as f64;
        let a = |x: f64| Angle::new(x);
        let mean = chain.c_g_b_mean(a(o0), a(o1), a(i0), a(i1)).matrix();
        assert!((acc - mean).norm() < 5e-8, "{}", (acc - mean).norm());
        let still = chain.c_g_b_mean(a(o0), a(o0), a(i0), a(i0)).matrix();
        assert!((still - chain.c_g_b(o0, i0).matrix()).norm() < 1e-15);
        // One axis still: the mean of R_z alone, as the single-axis map has it (sinc form).
        let one = chain.c_g_b_mean(a(o0), a(o0), a(i0), a(i1)).matrix();
        let mut acc = Matrix3::zeros();
        for k in 0..n {
            let f = (k as f64 + 0.5) / n as f64;
            acc += chain.c_g_b(o0, i0 + (i1 - i0) * f).matrix();
        }
        acc /= n as f64;
        // Δ = 1.5 rad: 3·1.5²/(24·4000²) = 1.8e-8.
        assert!((acc - one).norm() < 2e-8);
    }
}
