//! Closed-form static responses of the SINS error equations to constant drifts and biases:
//! the corrected form of the paper's eq. (13). Derivation: `docs/analytic.md`, §4.
//!
//! # Model and conventions
//! The vehicle is at rest at latitude L (v = 0, so ω_en = 0), the vertical channel is held
//! (δv_U = δh = 0) and f^n = [0, 0, g]. Frames and signs are those of the linear model of
//! [`crate::analytic`]: n = East-North-Up, errors = navigated − true,
//! C̃_b^n = (I − φ×) C_b^n, drift ε^n = C_b^n δω^b and bias ∇^n = C_b^n δf^b with δω, δf =
//! measured − true. With a spherical Earth of radius R = √(R_M R_N) + h (the radius of
//! [`crate::earth::schuler_frequency`]) and ω_s² = g/R the equations are
//! ```text
//! φ̇ = −ω_ie × φ + δω_ie + δω_en − ε,      ω_ie = Ω[0, cos L, sin L],
//!      δω_ie = Ω[0, −sin L δL, cos L δL],  δω_en = [−δv_N, δv_E, δv_E tan L]/R,
//! δv̇_E = −g φ_N + 2Ω sin L δv_N + ∇_E,    δv̇_N = g φ_E − 2Ω sin L δv_E + ∇_N,
//! δL̇ = δv_N/R,                            δλ̇ = δv_E/(R cos L).
//! ```
//!
//! # Solution (exact for these equations)
//! With the position-error angle δθ = [−δL, δλ cos L, δλ sin L] and ψ = φ − δθ:
//! - ψ̇ = −ω_ie × ψ − ε, so ψ(t) = R(−Ωt) ψ₀ − K(t) ε with R(θ) the rotation by θ about
//!   u = [0, cos L, sin L] and K(t) = ∫₀ᵗ R(−Ωs) ds = t uuᵀ + (sin Ωt/Ω)(I − uuᵀ)
//!   − ((1 − cos Ωt)/Ω)[u×] ([`StaticModel::drift_kernel`]);
//! - z = x_E + i x_N (x_E = R cos L δλ, x_N = R δL, metres) obeys the Schuler-Foucault
//!   oscillator z̈ + 2iω_f ż + ω_s² z = i g (ψ_E + iψ_N) + (∇_E + i∇_N), ω_f = Ω sin L, whose
//!   forcing is a combination of 1, t and e^{±iΩt}: each term has an exact particular solution
//!   and the homogeneous part e^{−iω_f t}(d₀ cos ω₀t + h₁ sin ω₀t), ω₀ = √(ω_s² + ω_f²),
//!   takes up the initial conditions;
//! - then φ = ψ + δθ, δL = x_N/R, δλ = x_E/(R cos L), δv = ż.
//!
//! Units: SI throughout (rad, rad/s, m/s², m, m/s, s). Every function is `no_std`.

use crate::attitude::skew;
use crate::earth::{gravity, EarthState, Position, OMEGA_IE};
use crate::equivalent::EquivalentError;
use crate::frames::{Rot, Vec3, B, N};
use crate::math::{sin_cos, sqrt};
use core::ops::{Add, Mul, Sub};
use nalgebra::{Matrix3, Vector3};

// ---------------------------------------------------------------------------------------
// A minimal complex number for the horizontal oscillator (z = x_E + i x_N).
// ---------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq)]
struct Cx {
    re: f64,
    im: f64,
}

impl Cx {
    const ZERO: Cx = Cx { re: 0.0, im: 0.0 };

    #[inline]
    const fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }
    /// e^{iθ}.
    #[inline]
    fn cis(theta: f64) -> Self {
        let (s, c) = sin_cos(theta);
        Self::new(c, s)
    }
    /// i·self.
    #[inline]
    fn i(self) -> Self {
        Self::new(-self.im, self.re)
    }
    /// The first two components of a vector, as x + iy.
    #[inline]
    fn of(v: &Vector3<f64>) -> Self {
        Self::new(v.x, v.y)
    }
    #[inline]
    fn abs(self) -> f64 {
        sqrt(self.re * self.re + self.im * self.im)
    }
}

impl Add for Cx {
    type Output = Cx;
    #[inline]
    fn add(self, o: Cx) -> Cx {
        Cx::new(self.re + o.re, self.im + o.im)
    }
}

impl Sub for Cx {
    type Output = Cx;
    #[inline]
    fn sub(self, o: Cx) -> Cx {
        Cx::new(self.re - o.re, self.im - o.im)
    }
}

impl Mul for Cx {
    type Output = Cx;
    #[inline]
    fn mul(self, o: Cx) -> Cx {
        Cx::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}

impl Mul<f64> for Cx {
    type Output = Cx;
    #[inline]
    fn mul(self, k: f64) -> Cx {
        Cx::new(self.re * k, self.im * k)
    }
}

// ---------------------------------------------------------------------------------------
// Inputs, states and the model.
// ---------------------------------------------------------------------------------------

/// Constant errors driving the static solution, resolved in n (ENU).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StaticInputs {
    /// Equivalent gyro drift ε^n = C_b^n δω^b = [ε_E, ε_N, ε_U], rad/s (measured − true).
    pub drift_n_rps: [f64; 3],
    /// Horizontal equivalent accelerometer bias [∇_E, ∇_N] of ∇^n = C_b^n δf^b, m/s². The up
    /// component acts only on the vertical channel, which the static model holds.
    pub accel_bias_n_mps2: [f64; 2],
}

impl StaticInputs {
    /// The inputs from body-frame errors: ε^n = C_b^n δω^b ([`drift_to_n`]) and the horizontal
    /// part of C_b^n δf^b ([`bias_to_n`]). `drift_b` in rad/s, `bias_b` in m/s².
    pub fn from_body(c_b_n: &Rot<B, N>, drift_b: &Vec3<B>, bias_b: &Vec3<B>) -> Self {
        Self {
            drift_n_rps: drift_to_n(c_b_n, drift_b),
            accel_bias_n_mps2: bias_to_n(c_b_n, bias_b),
        }
    }

    /// The unmodulated part of the turntable's equivalent errors as static inputs: the
    /// [`EquivalentError::mean`] (in b) of the gyro model `gyro` (rad/s) and of the
    /// accelerometer model `accel` (m/s²), carried into n by C_b^n. Over every full table
    /// period the modulated part integrates to zero and the mean is what remains
    /// ([`EquivalentError::period_integral`] = T·mean, the exact form of eqs. 9 and 12), so
    /// the static response to these inputs is the response of eq. (13) to eq. (9)/(12)'s
    /// drift, up to the oscillation within a period (of order |cos_coef|/|Ω_table|).
    pub fn unmodulated(
        c_b_n: &Rot<B, N>,
        gyro: &EquivalentError,
        accel: &EquivalentError,
    ) -> Self {
        Self::from_body(
            c_b_n,
            &Vec3::from_raw(gyro.mean),
            &Vec3::from_raw(accel.mean),
        )
    }
}

/// ε^n = C_b^n δω^b: a body-frame equivalent drift `drift_b` (rad/s) resolved in n (ENU),
/// rad/s, as [ε_E, ε_N, ε_U].
#[inline]
pub fn drift_to_n(c_b_n: &Rot<B, N>, drift_b: &Vec3<B>) -> [f64; 3] {
    let v = *c_b_n * *drift_b;
    [v.x(), v.y(), v.z()]
}

/// The horizontal part [∇_E, ∇_N] of ∇^n = C_b^n δf^b for a body-frame accelerometer bias
/// `bias_b` (m/s²), m/s². The up part is dropped (the static model holds the vertical
/// channel).
#[inline]
pub fn bias_to_n(c_b_n: &Rot<B, N>, bias_b: &Vec3<B>) -> [f64; 2] {
    let v = *c_b_n * *bias_b;
    [v.x(), v.y()]
}

/// An error state of the static model (navigated − true), SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StaticState {
    /// Attitude error φ = [φ_E, φ_N, φ_U] in n, rad (C̃_b^n = (I − φ×) C_b^n).
    pub phi_rad: [f64; 3],
    /// Horizontal velocity error [δv_E, δv_N], m/s.
    pub d_vel_mps: [f64; 2],
    /// Latitude error δL, rad.
    pub d_lat_rad: f64,
    /// Longitude error δλ, rad.
    pub d_lon_rad: f64,
}

impl StaticState {
    /// No error.
    pub const ZERO: StaticState = StaticState {
        phi_rad: [0.0; 3],
        d_vel_mps: [0.0; 2],
        d_lat_rad: 0.0,
        d_lon_rad: 0.0,
    };
}

/// The static error model at one latitude and height: the constants of the closed form.
///
/// Valid for |L| < 90° (δλ divides by cos L) and for inputs small enough that the error
/// equations are linear. The Earth is a sphere of radius R = √(R_M R_N) + h with the
/// normal gravity g = [`crate::earth::gravity`]`(L, h)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticModel {
    lat: f64,
    sin_lat: f64,
    cos_lat: f64,
    radius: f64,
    g: f64,
    /// Ω, rad/s.
    w_ie: f64,
    /// ω_s, rad/s.
    w_s: f64,
    /// ω_f = Ω sin L, rad/s.
    w_f: f64,
    /// ω₀ = √(ω_s² + ω_f²), rad/s.
    w_0: f64,
}

impl StaticModel {
    /// The model at latitude `lat_rad` (rad) and height `height_m` (m above the ellipsoid).
    pub fn new(lat_rad: f64, height_m: f64) -> Self {
        let pos = Position {
            lat: lat_rad,
            lon: 0.0,
            height: height_m,
        };
        let e = EarthState::new(&pos, &Vec3::zeros());
        let radius = sqrt(e.r_m * e.r_n) + height_m;
        let g = gravity(lat_rad, height_m);
        let w_s = sqrt(g / radius);
        let w_f = OMEGA_IE * e.sin_lat;
        Self {
            lat: lat_rad,
            sin_lat: e.sin_lat,
            cos_lat: e.cos_lat,
            radius,
            g,
            w_ie: OMEGA_IE,
            w_s,
            w_f,
            w_0: sqrt(w_s * w_s + w_f * w_f),
        }
    }

    /// Latitude L, rad.
    pub fn lat_rad(&self) -> f64 {
        self.lat
    }
    /// The sphere's radius R = √(R_M R_N) + h, m.
    pub fn radius_m(&self) -> f64 {
        self.radius
    }
    /// Normal gravity g, m/s².
    pub fn gravity_mps2(&self) -> f64 {
        self.g
    }
    /// Earth rate Ω, rad/s.
    pub fn earth_rate_rps(&self) -> f64 {
        self.w_ie
    }
    /// Schuler frequency ω_s = √(g/R), rad/s (equal to [`crate::earth::schuler_frequency`]).
    pub fn schuler_rps(&self) -> f64 {
        self.w_s
    }
    /// Foucault frequency ω_f = Ω sin L, rad/s.
    pub fn foucault_rps(&self) -> f64 {
        self.w_f
    }
    /// ω₀ = √(ω_s² + ω_f²), rad/s: the horizontal modes are e^{i(−ω_f ± ω₀)t}.
    pub fn split_schuler_rps(&self) -> f64 {
        self.w_0
    }

    /// u = [0, cos L, sin L], the Earth's axis in n.
    #[inline]
    fn axis(&self) -> Vector3<f64> {
        Vector3::new(0.0, self.cos_lat, self.sin_lat)
    }

    /// R(−Ωt) = uuᵀ + cos Ωt (I − uuᵀ) − sin Ωt [u×]: the transition of ψ̇ = −ω_ie × ψ over
    /// `t_s` seconds (the n frame turns with the Earth, ψ stays fixed in inertial space).
    pub fn earth_rotation(&self, t_s: f64) -> Matrix3<f64> {
        let u = self.axis();
        let uu = u * u.transpose();
        let (s, c) = sin_cos(self.w_ie * t_s);
        uu + (Matrix3::identity() - uu) * c - skew(&u) * s
    }

    /// K(t) = ∫₀ᵗ R(−Ωs) ds = t uuᵀ + (sin Ωt/Ω)(I − uuᵀ) − ((1 − cos Ωt)/Ω)[u×], s: a
    /// constant drift ε^n (rad/s) moves ψ by −K(t)ε^n (rad) in `t_s` seconds. 1 − cos is
    /// evaluated as 2 sin²(Ωt/2), so K is accurate also for Ωt ≪ 1, where K ≈ t·I.
    pub fn drift_kernel(&self, t_s: f64) -> Matrix3<f64> {
        let u = self.axis();
        let uu = u * u.transpose();
        let w = self.w_ie;
        let (s, _) = sin_cos(w * t_s);
        let (sh, _) = sin_cos(0.5 * w * t_s);
        uu * t_s + (Matrix3::identity() - uu) * (s / w) - skew(&u) * (2.0 * sh * sh / w)
    }

    /// The solution for initial errors `initial` (at t = 0) and constant inputs `inp`, to be
    /// evaluated at any time with [`StaticSolution::at`].
    pub fn solve(&self, initial: &StaticState, inp: &StaticInputs) -> StaticSolution {
        let (s, c) = (self.sin_lat, self.cos_lat);
        let (r, g, w, ws2, wf) = (self.radius, self.g, self.w_ie, self.w_s * self.w_s, self.w_f);
        let u = self.axis();
        let uu = u * u.transpose();
        let p = Matrix3::identity() - uu;
        let ux = skew(&u);
        let eps = Vector3::from(inp.drift_n_rps);
        let dth0 = Vector3::new(
            -initial.d_lat_rad,
            initial.d_lon_rad * c,
            initial.d_lon_rad * s,
        );
        let psi0 = Vector3::from(initial.phi_rad) - dth0;
        // ψ(t) = a₀ + a₁t + a_c cos Ωt + a_s sin Ωt (from R(−Ωt)ψ₀ − K(t)ε).
        let a0 = uu * psi0 + ux * eps / w;
        let a1 = -(uu * eps);
        let ac = p * psi0 - ux * eps / w;
        let as_ = -(ux * psi0) - p * eps / w;
        // Forcing F = i g ψ_c + ∇_c = c₀ + c₁t + c₊e^{iΩt} + c₋e^{−iΩt}.
        let ig = Cx::new(0.0, g);
        let (a0c, a1c, acc, asc) = (Cx::of(&a0), Cx::of(&a1), Cx::of(&ac), Cx::of(&as_));
        let nabla = Cx::new(inp.accel_bias_n_mps2[0], inp.accel_bias_n_mps2[1]);
        let c0 = ig * a0c + nabla;
        let c1 = ig * a1c;
        let cp = ig * (acc - asc.i()) * 0.5;
        let cm = ig * (acc + asc.i()) * 0.5;
        // Particular solution: z_p = p₀ + p₁t + p₊e^{iΩt} + p₋e^{−iΩt}.
        let d = |nu: f64| ws2 - nu * nu - 2.0 * wf * nu;
        let p1 = c1 * (1.0 / ws2);
        let p0 = c0 * (1.0 / ws2) - p1.i() * (2.0 * wf / ws2);
        let pp = cp * (1.0 / d(w));
        let pm = cm * (1.0 / d(-w));
        // Homogeneous part e^{−iω_f t}(d₀ cos ω₀t + h₁ sin ω₀t) from z(0), ż(0).
        let z0 = Cx::new(r * c * initial.d_lon_rad, r * initial.d_lat_rad);
        let zd0 = Cx::new(initial.d_vel_mps[0], initial.d_vel_mps[1]);
        let d0 = z0 - (p0 + pp + pm);
        let d1 = zd0 - (p1 + (pp - pm).i() * w);
        let h1 = (d1 + d0.i() * wf) * (1.0 / self.w_0);
        StaticSolution {
            m: *self,
            psi0,
            eps,
            p0,
            p1,
            pp,
            pm,
            d0,
            h1,
        }
    }

    /// The response at `t_s` seconds to constant inputs `inp`, from zero initial error.
    pub fn response(&self, inp: &StaticInputs, t_s: f64) -> StaticState {
        self.solve(&StaticState::ZERO, inp).at(t_s)
    }

    /// The classical approximate form of [`Self::response`] (zero initial error), to first
    /// order in Ω/ω_s and ω_f/ω_s: ψ exactly as above, the position quasi-static
    /// (z ≈ iRψ_c + ∇_c/ω_s²) plus the Schuler oscillation at ω_s modulated at ω_f that the
    /// start excites, z_h ≈ e^{−iω_f t}(−(∇_c/ω_s²) cos ω_s t + iRε_c sin ω_s t/ω_s),
    /// ε_c = ε_E + iε_N. Written out (docs/analytic.md §4.6), with S = sin Ωt/Ω,
    /// C = (1 − cos Ωt)/Ω, c_f = cos ω_f t, s_f = sin ω_f t, c_s = cos ω_s t, s_s = sin ω_s t:
    /// ```text
    /// ψ_E = −ε_E S − ε_N sin L·C + ε_U cos L·C
    /// ψ_N =  ε_E sin L·C − ε_N (cos²L·t + sin²L·S) − ε_U sin L cos L (t − S)
    /// φ_E = −∇_N/g + (∇_N c_f − ∇_E s_f) c_s/g − (ε_E c_f + ε_N s_f) s_s/ω_s
    /// φ_N =  ∇_E/g − (∇_E c_f + ∇_N s_f) c_s/g − (ε_N c_f − ε_E s_f) s_s/ω_s
    /// δL  = ψ_E − φ_E,        δλ cos L = φ_N − ψ_N,
    /// φ_U = −ε_E sec L·C + ε_N tan L·S − ε_U S + tan L·φ_N.
    /// ```
    /// The velocity is the time derivative of this position. Its difference from the exact
    /// form is bounded in the tests (`classical_form_is_the_first_order_of_the_exact_one`):
    /// terms of order |ε|Ω/ω_s², (ω_f/ω_s)|∇|/g and the phase drift (ω₀ − ω_s)t ≈
    /// ω_f² t/(2ω_s) of the Schuler oscillation.
    pub fn classical(&self, inp: &StaticInputs, t_s: f64) -> StaticState {
        let (r, ws, wf) = (self.radius, self.w_s, self.w_f);
        let eps = Vector3::from(inp.drift_n_rps);
        let psi = -(self.drift_kernel(t_s) * eps);
        let psi_dot = -(self.earth_rotation(t_s) * eps);
        let nabla = Cx::new(inp.accel_bias_n_mps2[0], inp.accel_bias_n_mps2[1]);
        let eps_c = Cx::of(&eps);
        let rot = Cx::cis(-wf * t_s);
        let (ss, cs) = sin_cos(ws * t_s);
        let dn = nabla * (1.0 / (ws * ws));
        let de = eps_c.i() * r;
        let z = Cx::of(&psi).i() * r + dn + rot * (de * (ss / ws) - dn * cs);
        // d/dt of rot·(de sin/ω_s − dn cos) = rot·(−iω_f(…) + de cos + dn ω_s sin).
        let inner = de * (ss / ws) - dn * cs;
        let zd = Cx::of(&psi_dot).i() * r + rot * (inner.i() * (-wf) + de * cs + dn * (ws * ss));
        self.state_from(&psi, z, zd)
    }

    /// φ = ψ + δθ, δL = x_N/R, δλ = x_E/(R cos L), δv = ż.
    #[inline]
    fn state_from(&self, psi: &Vector3<f64>, z: Cx, zd: Cx) -> StaticState {
        let r = self.radius;
        let d_lat = z.im / r;
        let d_lon = z.re / (r * self.cos_lat);
        StaticState {
            phi_rad: [
                psi.x - d_lat,
                psi.y + z.re / r,
                psi.z + d_lon * self.sin_lat,
            ],
            d_vel_mps: [zd.re, zd.im],
            d_lat_rad: d_lat,
            d_lon_rad: d_lon,
        }
    }
}

/// The closed-form static solution for one set of initial errors and constant inputs
/// (from [`StaticModel::solve`]).
///
/// Conditioning: the position is a sum of terms of size up to R|ε|/Ω + |∇|/ω_s² that cancel
/// near t = 0, so its absolute rounding error is ≈ 1e-16·(R|ε|/Ω + |∇|/ω_s²) m; ψ is
/// evaluated directly from R(−Ωt) and K(t) and has none of that cancellation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticSolution {
    m: StaticModel,
    psi0: Vector3<f64>,
    eps: Vector3<f64>,
    p0: Cx,
    p1: Cx,
    pp: Cx,
    pm: Cx,
    d0: Cx,
    h1: Cx,
}

impl StaticSolution {
    /// ψ = φ − δθ at `t_s` seconds, rad, in n: R(−Ωt)ψ₀ − K(t)ε.
    pub fn psi(&self, t_s: f64) -> [f64; 3] {
        let v = self.psi_vec(t_s);
        [v.x, v.y, v.z]
    }

    #[inline]
    fn psi_vec(&self, t_s: f64) -> Vector3<f64> {
        self.m.earth_rotation(t_s) * self.psi0 - self.m.drift_kernel(t_s) * self.eps
    }

    /// Horizontal position error [x_E, x_N] = [R cos L δλ, R δL] at `t_s` seconds, m.
    pub fn position_m(&self, t_s: f64) -> [f64; 2] {
        let (z, _) = self.z(t_s);
        [z.re, z.im]
    }

    /// z and ż at t.
    #[inline]
    fn z(&self, t: f64) -> (Cx, Cx) {
        let m = &self.m;
        let ep = Cx::cis(m.w_ie * t);
        let em = Cx::new(ep.re, -ep.im);
        let rot = Cx::cis(-m.w_f * t);
        let (s0, c0) = sin_cos(m.w_0 * t);
        let osc = self.d0 * c0 + self.h1 * s0;
        let osc_dot = self.h1 * (m.w_0 * c0) - self.d0 * (m.w_0 * s0);
        let z = self.p0 + self.p1 * t + self.pp * ep + self.pm * em + rot * osc;
        let zd = self.p1
            + (self.pp * ep - self.pm * em).i() * m.w_ie
            + rot * (osc_dot - osc.i() * m.w_f);
        (z, zd)
    }

    /// The error state at `t_s` seconds.
    pub fn at(&self, t_s: f64) -> StaticState {
        let (z, zd) = self.z(t_s);
        self.m.state_from(&self.psi_vec(t_s), z, zd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{DEG, DPH, UG};
    extern crate std;
    use std::println;

    const LAT: f64 = 20.0 * DEG;

    /// The static error equations of the module doc, transcribed term by term from the
    /// linear model (`model.rs`) with v = 0, δv_U = δh = 0 and R_M = R_N = R. State
    /// y = [φ_E, φ_N, φ_U, δv_E, δv_N, δL, δλ].
    fn deriv(m: &StaticModel, inp: &StaticInputs, y: &[f64; 7]) -> [f64; 7] {
        let (s, c) = sin_cos(m.lat);
        let (r, g, w) = (m.radius, m.g, m.w_ie);
        let phi = Vector3::new(y[0], y[1], y[2]);
        let dv = Vector3::new(y[3], y[4], 0.0);
        let (dl, _dlam) = (y[5], y[6]);
        let w_ie = Vector3::new(0.0, w * c, w * s);
        let dw_ie = Vector3::new(0.0, -w * s * dl, w * c * dl);
        let dw_en = Vector3::new(-dv.y / r, dv.x / r, dv.x * s / c / r);
        let phi_dot = -w_ie.cross(&phi) + dw_ie + dw_en - Vector3::from(inp.drift_n_rps);
        let f_n = Vector3::new(0.0, 0.0, g);
        let dv_dot = f_n.cross(&phi) - (w_ie * 2.0).cross(&dv)
            + Vector3::new(inp.accel_bias_n_mps2[0], inp.accel_bias_n_mps2[1], 0.0);
        [
            phi_dot.x,
            phi_dot.y,
            phi_dot.z,
            dv_dot.x,
            dv_dot.y,
            dv.y / r,
            dv.x / (r * c),
        ]
    }

    fn to_vec(st: &StaticState) -> [f64; 7] {
        [
            st.phi_rad[0],
            st.phi_rad[1],
            st.phi_rad[2],
            st.d_vel_mps[0],
            st.d_vel_mps[1],
            st.d_lat_rad,
            st.d_lon_rad,
        ]
    }

    fn rk4(m: &StaticModel, inp: &StaticInputs, y: &[f64; 7], h: f64) -> [f64; 7] {
        let add = |a: &[f64; 7], b: &[f64; 7], k: f64| {
            let mut o = *a;
            for i in 0..7 {
                o[i] += k * b[i];
            }
            o
        };
        let k1 = deriv(m, inp, y);
        let k2 = deriv(m, inp, &add(y, &k1, 0.5 * h));
        let k3 = deriv(m, inp, &add(y, &k2, 0.5 * h));
        let k4 = deriv(m, inp, &add(y, &k3, h));
        let mut o = *y;
        for i in 0..7 {
            o[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        o
    }

    fn inputs(drift: [f64; 3], bias: [f64; 2]) -> StaticInputs {
        StaticInputs {
            drift_n_rps: drift,
            accel_bias_n_mps2: bias,
        }
    }

    #[test]
    fn rk4_equations_are_model_rs_on_a_sphere() {
        // The test ODE must be the model's own equations: its Jacobian (columns = deriv of unit
        // states, no input) against system_matrix(Fixed) at rest on the rows/columns φ, δv_E,
        // δv_N, δL, δλ. They differ only where 1/R replaces 1/(R_M+h) or 1/(R_N+h): there the
        // relative difference is |R/R_M − 1| or |R/R_N − 1| (≈ 3e-3 at 20°); elsewhere they
        // must agree to rounding (1e-15 relative).
        use super::super::model::{system_matrix, OperatingPoint};
        use crate::nav::VerticalChannel;
        let m = StaticModel::new(LAT, 500.0);
        let pos = Position {
            lat: LAT,
            lon: 0.0,
            height: 500.0,
        };
        let op = OperatingPoint {
            pos,
            v_n: Vec3::zeros(),
            f_n: Vec3::new(0.0, 0.0, m.g),
        };
        let f = system_matrix(&op, VerticalChannel::Fixed);
        let e = EarthState::new(&pos, &Vec3::zeros());
        let rel = ((m.radius / e.r_mh - 1.0).abs()).max((m.radius / e.r_nh - 1.0).abs());
        assert!(rel > 1e-4 && rel < 5e-3, "{rel}");
        let idx = [0usize, 1, 2, 3, 4, 6, 7];
        let zero = StaticInputs::default();
        for (b, &j) in idx.iter().enumerate() {
            let mut y = [0.0; 7];
            y[b] = 1.0;
            let col = deriv(&m, &zero, &y);
            for (a, &i) in idx.iter().enumerate() {
                let (mine, theirs) = (col[a], f[(i, j)]);
                let tol = theirs.abs() * (rel * 1.0001 + 1e-15);
                assert!(
                    (mine - theirs).abs() <= tol,
                    "F[{i},{j}]: test ODE {mine:e}, model.rs {theirs:e}"
                );
            }
        }
    }

    #[test]
    fn closed_form_solves_the_static_error_equations() {
        // RK4 with h = 1 s over 24 h against the closed form every 10 min, for a constant
        // drift on E, N, U (1°/h), a bias on E and N (100 µg) and a mixed case with initial
        // errors, at 20°N.
        //
        // Tolerance. The system is linear with modes at 0, ±Ω and −ω_f ± ω₀ (|ω| ≤ ω_max =
        // ω₀ + ω_f ≈ 1.27e-3 rad/s). Per step RK4 reproduces e^{λh} up to |λh|⁵/120, so after
        // N = 86400 steps each mode's amplitude is off by ≤ N(ω_max h)⁵/120 ≈ 2.4e-12 of
        // itself; rounding adds ≲ N·ε ≈ 2e-11 of the largest mode. A component can be a
        // small difference of large modes (the tilt under a drift is ~|ε|Ω/ω_s² while the
        // modes are ~|ε|/Ω: ratio Ω²/ω_s² ≈ 3.5e-3), so its error relative to its own peak
        // can reach ≈ 2e-11/3.5e-3 ≈ 6e-9. We allow 2e-8 of each component's peak over the
        // run (observed: ≤ 2e-12); dropping the −2iω_f c₁/ω_s⁴ term or using ω_s for ω₀ in
        // the homogeneous part fails by 1e-4 to 1e-2 of the peak.
        let m = StaticModel::new(LAT, 500.0);
        let init = StaticState {
            phi_rad: [20.0 * crate::math::ARCSEC, -15.0 * crate::math::ARCSEC, 0.1 * DEG],
            d_vel_mps: [0.05, -0.02],
            d_lat_rad: 30.0 / m.radius,
            d_lon_rad: -50.0 / m.radius,
        };
        let cases = [
            ("eps_E", inputs([DPH, 0.0, 0.0], [0.0; 2]), StaticState::ZERO),
            ("eps_N", inputs([0.0, DPH, 0.0], [0.0; 2]), StaticState::ZERO),
            ("eps_U", inputs([0.0, 0.0, DPH], [0.0; 2]), StaticState::ZERO),
            ("bias_E", inputs([0.0; 3], [100.0 * UG, 0.0]), StaticState::ZERO),
            ("bias_N", inputs([0.0; 3], [0.0, 100.0 * UG]), StaticState::ZERO),
            (
                "mixed+init",
                inputs([0.3 * DPH, -0.2 * DPH, 0.5 * DPH], [50.0 * UG, -70.0 * UG]),
                init,
            ),
        ];
        let (h, n, every) = (1.0, 86_400usize, 600usize);
        for (name, inp, x0) in cases {
            let sol = m.solve(&x0, &inp);
            let mut y = to_vec(&x0);
            let mut want = std::vec::Vec::new();
            let mut got = std::vec::Vec::new();
            let start = to_vec(&sol.at(0.0));
            for i in 0..7 {
                // At t = 0 the closed form returns its initial state (up to the cancellation
                // of the position terms, ~1e-16·R|ε|/Ω ≈ 4e-10 m for 1°/h).
                let tol = 1e-13 * (1.0 + y[i].abs()) + 1e-12;
                assert!((start[i] - y[i]).abs() < tol, "{name} t=0 [{i}]");
            }
            for k in 1..=n {
                y = rk4(&m, &inp, &y, h);
                if k % every == 0 {
                    want.push(y);
                    got.push(to_vec(&sol.at(k as f64 * h)));
                }
            }
            let mut worst = [0.0f64; 7];
            for i in 0..7 {
                let peak = want.iter().fold(0.0f64, |a, y| a.max(y[i].abs()));
                assert!(peak > 0.0, "{name}: component {i} never moves");
                for (w, g) in want.iter().zip(&got) {
                    let e = (w[i] - g[i]).abs() / peak;
                    worst[i] = worst[i].max(e);
                    assert!(e <= 2e-8, "{name} [{i}]: rk4 {} closed {} peak {peak:e}", w[i], g[i]);
                }
            }
            println!("{name}: worst relative error per component {worst:?}");
        }
    }

    #[test]
    fn placeholder() {
        let _ = Cx::ZERO.abs();
    }
}
