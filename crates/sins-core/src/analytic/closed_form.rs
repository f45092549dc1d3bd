//! Closed-form static responses of the SINS error equations to constant drifts and biases:
//! the corrected form of the paper's eq. (13). Derivation: `docs/analytic.md`, §4.
//!
//! # Model and conventions
//! The vehicle is at rest at latitude L (v = 0, so ω_en = 0), the vertical channel is held
//! (δv_U = δh = 0) and f^n = [0, 0, g]. Frames and signs are those of the linear model of
//! [`crate::analytic`]: n = East-North-Up, errors = navigated − true,
//! C̃_b^n = (I − φ×) C_b^n, drift ε^n = C_b^n δω^b and bias ∇^n = C_b^n δf^b with δω, δf =
//! measured − true. With a spherical Earth of radius R = √(R_M R_N) + h (the radius of
//! `crate::model::earth::schuler_frequency`) and ω_s² = g/R the equations are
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
//!   − ((1 − cos Ωt)/Ω)[u×] (`StaticModel::drift_kernel`);
//! - z = x_E + i x_N (x_E = R cos L δλ, x_N = R δL, metres) obeys the Schuler-Foucault
//!   oscillator z̈ + 2iω_f ż + ω_s² z = i g (ψ_E + iψ_N) + (∇_E + i∇_N), ω_f = Ω sin L, whose
//!   forcing is a combination of 1, t and e^{±iΩt}: each term has an exact particular solution
//!   and the homogeneous part e^{−iω_f t}(d₀ cos ω₀t + h₁ sin ω₀t), ω₀ = √(ω_s² + ω_f²),
//!   takes up the initial conditions;
//! - then φ = ψ + δθ, δL = x_N/R, δλ = x_E/(R cos L), δv = ż.
//!
//! Units: SI throughout (rad, rad/s, m/s², m, m/s, s). Every function is `no_std`.

use crate::model::earth::{gravity, EarthState, Position, OMEGA_IE};
use crate::model::frames::{Rot, Vec3, B, N};
use crate::model::math::{sin_cos, sqrt};
use crate::sensors::equivalent::EquivalentError;
use nalgebra::{Matrix3, Vector3};
use num_complex::Complex64;

// ---------------------------------------------------------------------------------------
// The horizontal oscillator in complex form (z = x_E + i x_N), with num-complex's Complex64.
// ---------------------------------------------------------------------------------------

/// e^{iθ}, with the crate's own sine and cosine ([`crate::model::math`] picks std or libm) rather
/// than num-complex's `cis`, which needs a float backend feature of its own without std.
#[inline]
fn cis(theta: f64) -> Complex64 {
    let (s, c) = sin_cos(theta);
    Complex64::new(c, s)
}

/// i·z, exactly: a quarter turn swaps the parts (a product by `Complex64::i()` would add
/// 0·re and 0·im, which can flip the sign of a zero).
#[inline]
fn times_i(z: Complex64) -> Complex64 {
    Complex64::new(-z.im, z.re)
}

/// The first two components of a vector in n, as x_E + i x_N.
#[inline]
fn horizontal(v: &Vector3<f64>) -> Complex64 {
    Complex64::new(v.x, v.y)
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
    /// The inputs from body-frame errors: ε^n = C_b^n δω^b (`drift_to_n`) and the horizontal
    /// part of C_b^n δf^b (`bias_to_n`). `drift_b` in rad/s, `bias_b` in m/s².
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
    /// drift, up to the ripple within a period and the start offset of
    /// [`StaticState::modulation_start_offset`] (both of order |cos_coef|/|Ω_table|).
    pub fn unmodulated(c_b_n: &Rot<B, N>, gyro: &EquivalentError, accel: &EquivalentError) -> Self {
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
pub(crate) fn drift_to_n(c_b_n: &Rot<B, N>, drift_b: &Vec3<B>) -> [f64; 3] {
    let v = *c_b_n * *drift_b;
    [v.x(), v.y(), v.z()]
}

/// The horizontal part [∇_E, ∇_N] of ∇^n = C_b^n δf^b for a body-frame accelerometer bias
/// `bias_b` (m/s²), m/s². The up part is dropped (the static model holds the vertical
/// channel).
#[inline]
pub(crate) fn bias_to_n(c_b_n: &Rot<B, N>, bias_b: &Vec3<B>) -> [f64; 2] {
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

    /// The start offset of continuous rotation: the initial error with which the static
    /// solution for [`StaticInputs::unmodulated`] follows the period average of the response
    /// to the full, modulated equivalent errors.
    ///
    /// With the table angle θ = θ₀ + Ω_T t (`theta0_rad`, `table_rate_rps` = Ω_T ≠ 0) the
    /// modulated part u(t) = cos θ·cos_coef + sin θ·sin_coef of an [`EquivalentError`] has the
    /// running integral I(t) = ∫₀ᵗ u, whose period mean is not zero but
    /// m₀ = (cos θ₀·sin_coef − sin θ₀·cos_coef)/Ω_T (in b): the integral starts at 0 and
    /// oscillates about m₀. For the linear error system ẋ = Fx + G(ū + u), writing
    /// x = y + G·I gives ẏ = Fy + FG·m₀ + FG·(I − m₀); the last term is zero-mean at the table
    /// rate, so to leading order in ‖F‖/Ω_T, x(t) ≈ e^{Ft}(x₀ + G m₀) + (response to ū) +
    /// G·(I(t) − m₀). The period average is therefore the static solution from the extra
    /// initial error G·m₀: φ₀ = −C_b^n m₀ (gyro, φ̇ = … − ε) and δv₀ = +C_b^n m₀ (accelerometer,
    /// horizontal part), returned here. At whole periods (θ = θ₀ mod 2π) I − m₀ = −m₀, so
    /// the response there is the static solution minus G·m₀, i.e. φ + C_b^n m₀_gyro and
    /// δv − C_b^n m₀_accel. The next order in ‖F‖/Ω_T is an initial velocity error
    /// ≤ g·|cos_coef_gyro|/Ω_T² and a position offset ≤ |cos_coef_accel|/Ω_T² (for these
    /// models |m₀| = |cos_coef|/|Ω_T| exactly, |cos_coef| = |sin_coef|).
    ///
    /// Size: 1°/h on the x and y gyros at 6°/s gives |m₀| ≈ 6.5e-5 rad (13.5″), an initial
    /// tilt whose Schuler oscillation moves the position by up to ≈ 2R|m₀| ≈ 830 m — more
    /// than eq. (9)'s leak does in a day for the paper's tilts. `None` if Ω_T is zero or not
    /// finite.
    pub fn modulation_start_offset(
        c_b_n: &Rot<B, N>,
        gyro: &EquivalentError,
        accel: &EquivalentError,
        theta0_rad: f64,
        table_rate_rps: f64,
    ) -> Option<StaticState> {
        if !(table_rate_rps.is_finite() && table_rate_rps != 0.0) {
            return None;
        }
        let (s0, c0) = sin_cos(theta0_rad);
        let m0 = |e: &EquivalentError| (e.sin_coef * c0 - e.cos_coef * s0) / table_rate_rps;
        let phi = *c_b_n * Vec3::<B>::from_raw(-m0(gyro));
        let dv = *c_b_n * Vec3::<B>::from_raw(m0(accel));
        Some(StaticState {
            phi_rad: [phi.x(), phi.y(), phi.z()],
            d_vel_mps: [dv.x(), dv.y()],
            d_lat_rad: 0.0,
            d_lon_rad: 0.0,
        })
    }
}

/// The static error model at one latitude and height: the constants of the closed form.
///
/// Valid for |L| < 90° (δλ divides by cos L) and for inputs small enough that the error
/// equations are linear. The Earth is a sphere of radius R = √(R_M R_N) + h with the
/// normal gravity g = [`crate::model::earth::gravity`]`(L, h)`.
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
    /// Schuler frequency ω_s = √(g/R), rad/s (equal to `crate::model::earth::schuler_frequency`).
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
    pub(crate) fn earth_rotation(&self, t_s: f64) -> Matrix3<f64> {
        let u = self.axis();
        let uu = u * u.transpose();
        let (s, c) = sin_cos(self.w_ie * t_s);
        uu + (Matrix3::identity() - uu) * c - u.cross_matrix() * s
    }

    /// K(t) = ∫₀ᵗ R(−Ωs) ds = t uuᵀ + (sin Ωt/Ω)(I − uuᵀ) − ((1 − cos Ωt)/Ω)[u×], s: a
    /// constant drift ε^n (rad/s) moves ψ by −K(t)ε^n (rad) in `t_s` seconds. 1 − cos is
    /// evaluated as 2 sin²(Ωt/2), so K is accurate also for Ωt ≪ 1, where K ≈ t·I.
    pub(crate) fn drift_kernel(&self, t_s: f64) -> Matrix3<f64> {
        let u = self.axis();
        let uu = u * u.transpose();
        let w = self.w_ie;
        let (s, _) = sin_cos(w * t_s);
        let (sh, _) = sin_cos(0.5 * w * t_s);
        uu * t_s + (Matrix3::identity() - uu) * (s / w) - u.cross_matrix() * (2.0 * sh * sh / w)
    }

    /// The solution for initial errors `initial` (at t = 0) and constant inputs `inp`, to be
    /// evaluated at any time with [`StaticSolution::at`].
    pub fn solve(&self, initial: &StaticState, inp: &StaticInputs) -> StaticSolution {
        let (s, c) = (self.sin_lat, self.cos_lat);
        let (r, g, w, ws2, wf) = (
            self.radius,
            self.g,
            self.w_ie,
            self.w_s * self.w_s,
            self.w_f,
        );
        let u = self.axis();
        let uu = u * u.transpose();
        let p = Matrix3::identity() - uu;
        let ux = u.cross_matrix();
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
        let ig = Complex64::new(0.0, g);
        let (a0c, a1c, acc, asc) = (
            horizontal(&a0),
            horizontal(&a1),
            horizontal(&ac),
            horizontal(&as_),
        );
        let nabla = Complex64::new(inp.accel_bias_n_mps2[0], inp.accel_bias_n_mps2[1]);
        let c0 = ig * a0c + nabla;
        let c1 = ig * a1c;
        let cp = ig * (acc - times_i(asc)) * 0.5;
        let cm = ig * (acc + times_i(asc)) * 0.5;
        // Particular solution: z_p = p₀ + p₁t + p₊e^{iΩt} + p₋e^{−iΩt}.
        let d = |nu: f64| ws2 - nu * nu - 2.0 * wf * nu;
        let p1 = c1 * (1.0 / ws2);
        let p0 = c0 * (1.0 / ws2) - times_i(p1) * (2.0 * wf / ws2);
        let pp = cp * (1.0 / d(w));
        let pm = cm * (1.0 / d(-w));
        // Homogeneous part e^{−iω_f t}(d₀ cos ω₀t + h₁ sin ω₀t) from z(0), ż(0).
        let z0 = Complex64::new(r * c * initial.d_lon_rad, r * initial.d_lat_rad);
        let zd0 = Complex64::new(initial.d_vel_mps[0], initial.d_vel_mps[1]);
        let d0 = z0 - (p0 + pp + pm);
        let d1 = zd0 - (p1 + times_i(pp - pm) * w);
        let h1 = (d1 + times_i(d0) * wf) * (1.0 / self.w_0);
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
    #[cfg(test)]
    pub(crate) fn classical(&self, inp: &StaticInputs, t_s: f64) -> StaticState {
        let (r, ws, wf) = (self.radius, self.w_s, self.w_f);
        let eps = Vector3::from(inp.drift_n_rps);
        let psi = -(self.drift_kernel(t_s) * eps);
        let psi_dot = -(self.earth_rotation(t_s) * eps);
        let nabla = Complex64::new(inp.accel_bias_n_mps2[0], inp.accel_bias_n_mps2[1]);
        let eps_c = horizontal(&eps);
        let rot = cis(-wf * t_s);
        let (ss, cs) = sin_cos(ws * t_s);
        let dn = nabla * (1.0 / (ws * ws));
        let de = times_i(eps_c) * r;
        let z = times_i(horizontal(&psi)) * r + dn + rot * (de * (ss / ws) - dn * cs);
        // d/dt of rot·(de sin/ω_s − dn cos) = rot·(−iω_f(…) + de cos + dn ω_s sin).
        let inner = de * (ss / ws) - dn * cs;
        let zd = times_i(horizontal(&psi_dot)) * r
            + rot * (times_i(inner) * (-wf) + de * cs + dn * (ws * ss));
        self.state_from(&psi, z, zd)
    }

    /// φ = ψ + δθ, δL = x_N/R, δλ = x_E/(R cos L), δv = ż.
    #[inline]
    fn state_from(&self, psi: &Vector3<f64>, z: Complex64, zd: Complex64) -> StaticState {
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
    p0: Complex64,
    p1: Complex64,
    pp: Complex64,
    pm: Complex64,
    d0: Complex64,
    h1: Complex64,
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
    fn z(&self, t: f64) -> (Complex64, Complex64) {
        let m = &self.m;
        let ep = cis(m.w_ie * t);
        let em = ep.conj();
        let rot = cis(-m.w_f * t);
        let (s0, c0) = sin_cos(m.w_0 * t);
        let osc = self.d0 * c0 + self.h1 * s0;
        let osc_dot = self.h1 * (m.w_0 * c0) - self.d0 * (m.w_0 * s0);
        let z = self.p0 + self.p1 * t + self.pp * ep + self.pm * em + rot * osc;
        let zd = self.p1
            + times_i(self.pp * ep - self.pm * em) * m.w_ie
            + rot * (osc_dot - times_i(osc) * m.w_f);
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
    use crate::model::math::{DEG, DPH, UG};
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
        rk4_tv(m, &|_| *inp, 0.0, y, h)
    }

    /// One RK4 step from t to t + h with time-varying inputs `inp(t)`.
    fn rk4_tv(
        m: &StaticModel,
        inp: &dyn Fn(f64) -> StaticInputs,
        t: f64,
        y: &[f64; 7],
        h: f64,
    ) -> [f64; 7] {
        let add = |a: &[f64; 7], b: &[f64; 7], k: f64| {
            let mut o = *a;
            for i in 0..7 {
                o[i] += k * b[i];
            }
            o
        };
        let (i0, i1, i2) = (inp(t), inp(t + 0.5 * h), inp(t + h));
        let k1 = deriv(m, &i0, y);
        let k2 = deriv(m, &i1, &add(y, &k1, 0.5 * h));
        let k3 = deriv(m, &i1, &add(y, &k2, 0.5 * h));
        let k4 = deriv(m, &i2, &add(y, &k3, h));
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
            phi_rad: [
                20.0 * crate::model::math::ARCSEC,
                -15.0 * crate::model::math::ARCSEC,
                0.1 * DEG,
            ],
            d_vel_mps: [0.05, -0.02],
            d_lat_rad: 30.0 / m.radius,
            d_lon_rad: -50.0 / m.radius,
        };
        let cases = [
            (
                "eps_E",
                inputs([DPH, 0.0, 0.0], [0.0; 2]),
                StaticState::ZERO,
            ),
            (
                "eps_N",
                inputs([0.0, DPH, 0.0], [0.0; 2]),
                StaticState::ZERO,
            ),
            (
                "eps_U",
                inputs([0.0, 0.0, DPH], [0.0; 2]),
                StaticState::ZERO,
            ),
            (
                "bias_E",
                inputs([0.0; 3], [100.0 * UG, 0.0]),
                StaticState::ZERO,
            ),
            (
                "bias_N",
                inputs([0.0; 3], [0.0, 100.0 * UG]),
                StaticState::ZERO,
            ),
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
                    assert!(
                        e <= 2e-8,
                        "{name} [{i}]: rk4 {} closed {} peak {peak:e}",
                        w[i],
                        g[i]
                    );
                }
            }
            println!("{name}: worst relative error per component {worst:?}");
        }
    }

    /// Times 0, 10 min, …, `hours`.
    fn grid(hours: f64) -> impl Iterator<Item = f64> {
        (0..=(hours * 6.0) as usize).map(|k| k as f64 * 600.0)
    }

    #[test]
    fn up_drift_longitude_grows_as_sin_lat_times_drift() {
        // Exactly, δλ cos L = φ_N − ψ_N and ψ_N = −ε_U sin L cos L (t − sin Ωt/Ω), so
        // δλ − ε_U sin L (t − sin Ωt/Ω) = φ_N/cos L. To first order in Ω/ω_s, ω_f/ω_s the tilt
        // is φ_N ≈ (ε_U Ω cos L/ω_s²)(sin L sin Ωt + sin ω_f t cos ω_s t) (docs/analytic.md
        // §4.6), so the difference is ≤ (1 + sin L) ε_U Ω/ω_s², with 10 % for the neglected
        // relative terms (ω_f/ω_s ≈ 2e-2, Ω/ω_s ≈ 6e-2). The bound is ≈ 2e-3 of the −sin Ωt/Ω
        // correction and ≈ 2e-3 of the secular term at 24 h, so both are checked; over 72 h
        // the peak of sin ω_f t cos ω_s t comes within the 10-min grid, so at least 80 % of
        // the bound must be reached (the derived tilt is really there).
        let m = StaticModel::new(LAT, 0.0);
        let (s, _) = sin_cos(LAT);
        let (w, ws) = (m.earth_rate_rps(), m.schuler_rps());
        let eu = DPH;
        let sol = m.solve(&StaticState::ZERO, &inputs([0.0, 0.0, eu], [0.0; 2]));
        let bound = (1.0 + s) * eu * w / (ws * ws);
        let mut worst = 0.0f64;
        for t in grid(72.0) {
            let (sw, _) = sin_cos(w * t);
            let secular = eu * s * (t - sw / w);
            let d = (sol.at(t).d_lon_rad - secular).abs();
            assert!(
                d <= 1.1 * bound,
                "t = {t}: |δλ − ε_U sin L (t − S)| = {d:e} > {bound:e}"
            );
            worst = worst.max(d);
        }
        assert!(worst >= 0.8 * bound, "{worst:e} vs {bound:e}");
        // At 24 h the secular part is ε_U sin L·t = 0.142 rad for 1°/h.
        let t = 86_400.0;
        assert!((sol.at(t).d_lon_rad / (eu * s * t) - 1.0).abs() < 0.02);
    }

    #[test]
    fn up_drift_tilt_is_of_second_order() {
        // The tilt under a pure up drift (the terms eq. 13's φ_x, φ_y try to print). With
        // A = ε_U Ω cos L/ω_s², to first order in Ω/ω_s and ω_f/ω_s (docs/analytic.md §4.6):
        //   φ_E ≈ A [cos Ωt − cos ω_f t cos ω_s t + 2 sin²L (1 − cos Ωt)],
        //   φ_N ≈ A [sin L sin Ωt + sin ω_f t cos ω_s t].
        // Neglected: relative Ω/ω_s ≈ 6e-2 (the sin ω_s t term of the start transient),
        // Ω²/ω_s², and the phase drift (ω₀ − ω_s)t ≤ 2.2e-2 rad at 24 h. Allow 0.1·A over 24 h;
        // dropping the 2 sin²L term (0.23·A) or the Foucault factor would fail.
        let m = StaticModel::new(LAT, 0.0);
        let (s, c) = sin_cos(LAT);
        let (w, ws, wf) = (m.earth_rate_rps(), m.schuler_rps(), m.foucault_rps());
        let eu = DPH;
        let a = eu * w * c / (ws * ws);
        let sol = m.solve(&StaticState::ZERO, &inputs([0.0, 0.0, eu], [0.0; 2]));
        for k in 0..=8640 {
            let t = k as f64 * 10.0;
            let (sw, cw) = sin_cos(w * t);
            let (sf, cf) = sin_cos(wf * t);
            let (_, cs) = sin_cos(ws * t);
            let pe = a * (cw - cf * cs + 2.0 * s * s * (1.0 - cw));
            let pn = a * (s * sw + sf * cs);
            let p = sol.at(t).phi_rad;
            assert!(
                (p[0] - pe).abs() <= 0.1 * a,
                "t = {t}: φ_E {:e} vs {pe:e}",
                p[0]
            );
            assert!(
                (p[1] - pn).abs() <= 0.1 * a,
                "t = {t}: φ_N {:e} vs {pn:e}",
                p[1]
            );
        }
    }

    #[test]
    fn up_drift_heading_error_stays_bounded() {
        // φ_U = ψ_U + sin L δλ = −ε_U sin Ωt/Ω + tan L φ_N exactly (ψ_U − tan L ψ_N = −ε_U S),
        // so with the tilt bound of the previous test |φ_U + ε_U sin Ωt/Ω| ≤ tan L (1 + sin L)
        // ε_U Ω/ω_s² (+10 %): the heading error is bounded by ε_U/Ω (plus that) for all time,
        // while ψ_U alone grows as −ε_U sin²L·t and leaves that bound after ≈ 1/(Ω sin²L)
        // (≈ 33 h at 20°). The amplitude ε_U/Ω is reached (at Ωt = π/2, within the grid).
        let m = StaticModel::new(LAT, 0.0);
        let (s, c) = sin_cos(LAT);
        let (w, ws) = (m.earth_rate_rps(), m.schuler_rps());
        let eu = -0.7 * DPH;
        let sol = m.solve(&StaticState::ZERO, &inputs([0.0, 0.0, eu], [0.0; 2]));
        let amp = eu.abs() / w;
        let bound = 1.1 * (s / c) * (1.0 + s) * eu.abs() * w / (ws * ws);
        let mut peak = 0.0f64;
        for t in grid(96.0) {
            let phi_u = sol.at(t).phi_rad[2];
            let (sw, _) = sin_cos(w * t);
            assert!((phi_u + eu * sw / w).abs() <= bound, "t = {t}");
            assert!(phi_u.abs() <= amp + bound, "t = {t}: {phi_u:e} > {amp:e}");
            peak = peak.max(phi_u.abs());
        }
        assert!(peak >= amp * 0.999, "{peak:e} vs {amp:e}");
        let t = 96.0 * 3600.0;
        assert!(sol.psi(t)[2].abs() > 2.0 * amp, "ψ_U should be secular");
    }

    #[test]
    fn accel_bias_tilt_oscillates_about_bias_over_g() {
        // For a bias alone ψ ≡ 0, z_p = ∇_c/ω_s², z(0) = ż(0) = 0, so exactly
        // z = (∇_c/ω_s²)(1 − e^{−iω_f t}(cos ω₀t + i(ω_f/ω₀) sin ω₀t)) and, with φ_c = φ_E + iφ_N
        // = iz/R and g = ω_s²R, φ_c − i∇_c/g = −i(∇_c/g) e^{−iω_f t}(cos ω₀t + i(ω_f/ω₀) sin ω₀t).
        // Hence: the tilt oscillates about φ_N = ∇_E/g, φ_E = −∇_N/g; the distance from that
        // centre is (|∇|/g)√(cos²ω₀t + (ω_f/ω₀)² sin²ω₀t) (checked to 1e-9 relative: the
        // closed form's rounding is ~1e-16·|∇|/ω_s² over R), so it never exceeds |∇|/g and
        // equals it at t = kπ/ω₀; its mean over one period 2π/ω₀ is the centre to within
        // 2ρ|sin πρ|/(π(1 − ρ²))·|∇|/g ≈ 2ρ²|∇|/g, ρ = ω_f/ω₀: writing cos ω₀t + iρ sin ω₀t =
        // ((1+ρ)/2)e^{iω₀t} + ((1−ρ)/2)e^{−iω₀t}, the first-order Foucault terms of the two
        // exponentials cancel in the mean and this second-order remainder is left.
        let m = StaticModel::new(LAT, 0.0);
        let (g, w0, wf) = (m.gravity_mps2(), m.split_schuler_rps(), m.foucault_rps());
        for bias in [
            [100.0 * UG, 0.0],
            [0.0, -100.0 * UG],
            [60.0 * UG, 80.0 * UG],
        ] {
            let sol = m.solve(&StaticState::ZERO, &inputs([0.0; 3], bias));
            let mag = sqrt(bias[0] * bias[0] + bias[1] * bias[1]) / g;
            let centre = [-bias[1] / g, bias[0] / g];
            let dist = |t: f64| {
                let p = sol.at(t).phi_rad;
                Complex64::new(p[0] - centre[0], p[1] - centre[1]).norm()
            };
            for k in 0..2000 {
                let t = k as f64 * 97.0;
                let (s0, c0) = sin_cos(w0 * t);
                let want = mag * sqrt(c0 * c0 + (wf / w0) * (wf / w0) * s0 * s0);
                assert!((dist(t) - want).abs() <= 1e-9 * mag, "t = {t}");
                assert!(dist(t) <= mag * (1.0 + 1e-9));
            }
            for k in 1..40 {
                let t = k as f64 * core::f64::consts::PI / w0;
                assert!((dist(t) / mag - 1.0).abs() < 1e-9, "t = kπ/ω₀");
            }
            // Mean over the first period 2π/ω₀ by the trapezoid rule, n = 4000: error ≤
            // (T₀/n)²/12·max|φ̈| ≈ (2π/n)²/12·|∇|/g ≈ 2e-7·|∇|/g; allow 3e-7·|∇|/g against the
            // offset ≈ 8e-4·|∇|/g (a first-order offset ρ|∇|/g would be 25 times larger).
            let (n, tp) = (4000usize, 2.0 * core::f64::consts::PI / w0);
            let mut mean = [0.0f64; 2];
            for k in 0..=n {
                let wk = if k == 0 || k == n { 0.5 } else { 1.0 } / n as f64;
                let p = sol.at(tp * k as f64 / n as f64).phi_rad;
                mean[0] += wk * p[0];
                mean[1] += wk * p[1];
            }
            let off = Complex64::new(mean[0] - centre[0], mean[1] - centre[1]).norm();
            let rho = wf / w0;
            let (spr, _) = sin_cos(core::f64::consts::PI * rho);
            let want = mag * 2.0 * rho * spr.abs() / (core::f64::consts::PI * (1.0 - rho * rho));
            assert!((off - want).abs() <= 3e-7 * mag, "{off:e} vs {want:e}");
            // The centre is really where the bias says (a sign error would put it opposite).
            assert!(Complex64::new(mean[0], mean[1]).norm() > 0.9 * mag);
        }
    }

    /// |φ(T) + Tε| ≤ B for zero initial error, ε constant: ψ(T) = −K(T)ε with
    /// ‖K(T) − T·I‖ ≤ |sin ΩT/Ω − T| + (1 − cos ΩT)/Ω ≤ Ω²T³/6 + ΩT²/2 (‖I − uuᵀ‖ =
    /// ‖[u×]‖ = 1), and φ − ψ = δθ = [−x_N, x_E, x_E tan L]/R with |z(T)| ≤ ∫₀ᵀ (T−s) g|ψ(s)| ds
    /// ≤ g|ε|T³/6 (Green's function e^{−iω_f τ} sin(ω₀τ)/ω₀, |·| ≤ τ; |ψ(s)| ≤ |ε|s since
    /// ‖K(s)‖ ≤ s), i.e. ≤ max(1, tan L)·ω_s²T³|ε|/6 in angle. For T = 60 s: ΩT/2 ≈ 2.2e-3,
    /// ω_s²T²/6 ≈ 9e-4 relative to |ε|T.
    fn one_period_bound(m: &StaticModel, eps: f64, t: f64) -> f64 {
        let (s, c) = sin_cos(m.lat_rad());
        let (w, ws) = (m.earth_rate_rps(), m.schuler_rps());
        eps * t * (w * t / 2.0 + w * w * t * t / 6.0 + (s / c).max(1.0) * ws * ws * t * t / 6.0)
    }

    #[test]
    fn one_period_response_reproduces_eq9_case1() {
        // Case 1 (g-s tilts α, β, γ = 1.2°, 1.3°, 1.5°; modified structure; body level,
        // heading 0 so C_b^n = I and ε^n = ε^b = EquivalentError::mean). Over one table period
        // T = 60 s (6°/s) the closed-form attitude change is −T·mean to within
        // one_period_bound, and T·mean is eq. (9)'s exact counterpart (case1_period_exact).
        // Against the printed, linearized eq. (9) the difference may add T·linearization_bound.
        // The exact and the linear third rows differ by (α + β)γ ≈ 1.1e-3 °/h per °/h of
        // δω_gx = δω_gy, far beyond one_period_bound (≈ 3e-3 of |ε|T): the response follows the
        // exact row, and for δω_fz = 0 it is visibly not the printed one.
        use crate::sensors::equivalent::{
            case1_period_exact, case1_period_linear, linearization_bound, rotation_period,
        };
        use crate::table::turntable::{Geometry, Structure};
        let tilt = [1.2 * DEG, 1.3 * DEG, 1.5 * DEG];
        let geo = Geometry {
            tilt_gs: tilt,
            ..Geometry::nominal()
        };
        let m = StaticModel::new(LAT, 500.0);
        let c_b_n = Rot::<B, N>::identity();
        for omega in [6.0 * DEG, -6.0 * DEG] {
            let t = rotation_period(omega).unwrap();
            for (gx, gy, fz) in [
                (DPH, DPH, 0.0),
                (DPH, DPH, DPH),
                (DPH, -0.7 * DPH, 0.3 * DPH),
            ] {
                let gyro =
                    EquivalentError::from_geometry(Structure::Modified, &geo, [gx, gy, fz], 0.0);
                let accel =
                    EquivalentError::from_geometry(Structure::Modified, &geo, [0.0; 3], 0.0);
                let inp = StaticInputs::unmodulated(&c_b_n, &gyro, &accel);
                let phi = Vector3::from(m.response(&inp, t).phi_rad);
                let eps = gyro.mean.norm();
                let b = one_period_bound(&m, eps, t);
                let exact = case1_period_exact(gx, gy, fz, tilt, omega, None).unwrap();
                let linear = case1_period_linear(gx, gy, fz, tilt, omega).unwrap();
                let lin_b = t * linearization_bound(tilt, gx, gy);
                let d_exact = (phi + exact).norm();
                let d_linear = (phi + linear).norm();
                assert!(
                    d_exact <= b,
                    "{gx} {gy} {fz}: |φ(T) + eq.9 exact| = {d_exact:e} > {b:e}"
                );
                assert!(d_linear <= b + lin_b, "{d_linear:e} > {b:e} + {lin_b:e}");
                // The heading change is the z row of eq. (9), to within the bound.
                assert!((phi.z + exact.z).abs() <= b);
                if fz == 0.0 && gx == gy {
                    assert!(
                        d_linear > 100.0 * b,
                        "linear eq. 9 should be distinguishable"
                    );
                }
            }
        }
    }

    #[test]
    fn one_period_response_reproduces_eq12_case2() {
        // Case 2 (s-f tilts a, b, c; g-s none): EquivalentError::mean = [0, 0, δω_fz] exactly,
        // so after one period φ(T) = −T·δω_fz e_U (eq. 12) to within one_period_bound, whatever
        // δω_gx, δω_gy and the tilts; with δω_fz = 0 there is no response at all.
        use crate::sensors::equivalent::{
            case2_period_exact, case2_period_linear, rotation_period,
        };
        use crate::table::turntable::{Geometry, Structure};
        let geo = Geometry {
            tilt_sf: [1.2 * DEG, 1.3 * DEG, 1.5 * DEG],
            ..Geometry::nominal()
        };
        let m = StaticModel::new(LAT, 500.0);
        let c_b_n = Rot::<B, N>::identity();
        let omega = 6.0 * DEG;
        let t = rotation_period(omega).unwrap();
        let accel = EquivalentError::from_geometry(Structure::Modified, &geo, [0.0; 3], 0.0);
        for fz in [DPH, -0.1 * DPH] {
            let gyro =
                EquivalentError::from_geometry(Structure::Modified, &geo, [DPH, DPH, fz], 0.0);
            let inp = StaticInputs::unmodulated(&c_b_n, &gyro, &accel);
            assert_eq!(inp.drift_n_rps[..2], [0.0, 0.0]);
            let phi = Vector3::from(m.response(&inp, t).phi_rad);
            let b = one_period_bound(&m, fz.abs(), t);
            for want in [
                case2_period_exact(fz, omega, None).unwrap(),
                case2_period_linear(fz, omega).unwrap(),
            ] {
                assert!(
                    (phi + want).norm() <= b,
                    "{:e} > {b:e}",
                    (phi + want).norm()
                );
            }
        }
        let gyro = EquivalentError::from_geometry(Structure::Modified, &geo, [DPH, DPH, 0.0], 0.0);
        let inp = StaticInputs::unmodulated(&c_b_n, &gyro, &accel);
        assert_eq!(m.response(&inp, t), StaticState::ZERO);
    }

    #[test]
    fn classical_form_is_the_first_order_of_the_exact_one() {
        // Both share ψ = −K(t)ε; they differ only in z. Exact z = z_p + z_h; classical
        // z_a = (iRψ_c + ∇_c/ω_s²) + e^{−iω_f t}(d₀ₐ cos ω_s t + (d₁ₐ/ω_s) sin ω_s t) with
        // d₀ₐ = −∇_c/ω_s², d₁ₐ = iRε_c. In angle units (|Δz|/R):
        // - particular: z_p − z_pa = −2iω_f c₁/ω_s⁴ + Σ c±e^{±iΩt}(1/D± − 1/ω_s²) with |c₁| ≤ g|ε|,
        //   |c±| ≤ g|ε|/Ω, |1/D± − 1/ω_s²| ≤ Ω²(1+2 sin L)/(ω_s²(ω_s² − 3Ω²)), so
        //   E_p = |ε|Ω[2 sin L/ω_s² + 2(1 + 2 sin L)/(ω_s² − 3Ω²)];
        // - homogeneous: exact e^{−iω_f t}(d₀ cos ω₀t + ((d₁ + iω_f d₀)/ω₀) sin ω₀t) with
        //   |d₀ − d₀ₐ| ≤ R·E_p, |d₁ − d₁ₐ| ≤ ΩR·E_p, plus ω₀ ≠ ω_s: |cos ω₀t − cos ω_s t| ≤
        //   (ω₀−ω_s)t, |sin ω₀t/ω₀ − sin ω_s t/ω_s| ≤ (ω₀−ω_s)(t/ω₀ + 1/(ω₀ω_s)), and the
        //   dropped iω_f d₀/ω₀: E_h = E_p(1 + (Ω + ω_f)/ω₀) + (|∇|/g)((ω₀−ω_s)t + ω_f/ω₀)
        //   + |ε_h|(ω₀−ω_s)(t/ω₀ + 1/(ω₀ω_s)).
        // Then |Δφ_E|, |Δφ_N|, |ΔδL| ≤ E = E_p + E_h, |Δδλ| ≤ E/cos L, |Δφ_U| ≤ tan L·E. The
        // velocity of the classical form must be the derivative of its position: central
        // differences (h = 10 s) are off by ≤ h²/6·ω_max²·(sum of the velocity amplitudes ≤
        // 3V, V = R(|ε| + ω_s|∇|/g)), ω_max = ω₀ + ω_f.
        let m = StaticModel::new(LAT, 500.0);
        let (s, c) = sin_cos(LAT);
        let (r, g, w, ws, wf, w0) = (
            m.radius_m(),
            m.gravity_mps2(),
            m.earth_rate_rps(),
            m.schuler_rps(),
            m.foucault_rps(),
            m.split_schuler_rps(),
        );
        let cases = [
            inputs([DPH, 0.0, 0.0], [0.0; 2]),
            inputs([0.0, DPH, 0.0], [0.0; 2]),
            inputs([0.0, 0.0, DPH], [0.0; 2]),
            inputs([0.0; 3], [100.0 * UG, 0.0]),
            inputs([0.0; 3], [0.0, 100.0 * UG]),
            inputs([0.3 * DPH, -0.5 * DPH, 0.2 * DPH], [-40.0 * UG, 70.0 * UG]),
        ];
        for inp in cases {
            let e = Vector3::from(inp.drift_n_rps);
            let (en, eh) = (e.norm(), sqrt(e.x * e.x + e.y * e.y));
            let bn = sqrt(inp.accel_bias_n_mps2[0].powi(2) + inp.accel_bias_n_mps2[1].powi(2)) / g;
            let ep =
                en * w * (2.0 * s / (ws * ws) + 2.0 * (1.0 + 2.0 * s) / (ws * ws - 3.0 * w * w));
            let sol = m.solve(&StaticState::ZERO, &inp);
            let v_scale = r * (en + ws * bn);
            let h = 10.0;
            let mut worst = 0.0f64;
            for t in grid(24.0) {
                let eh_t = ep * (1.0 + (w + wf) / w0)
                    + bn * ((w0 - ws) * t + wf / w0)
                    + eh * (w0 - ws) * (t / w0 + 1.0 / (w0 * ws));
                let big_e = ep + eh_t;
                let (a, x) = (m.classical(&inp, t), sol.at(t));
                let d = [
                    (a.phi_rad[0] - x.phi_rad[0]).abs() / big_e,
                    (a.phi_rad[1] - x.phi_rad[1]).abs() / big_e,
                    (a.d_lat_rad - x.d_lat_rad).abs() / big_e,
                    (a.d_lon_rad - x.d_lon_rad).abs() * c / big_e,
                    (a.phi_rad[2] - x.phi_rad[2]).abs() * c / (s * big_e),
                ];
                for (k, dk) in d.iter().enumerate() {
                    assert!(*dk <= 1.0, "{inp:?} t = {t} component {k}: {dk}");
                    worst = worst.max(*dk);
                }
                let (ap, am) = (m.classical(&inp, t + h), m.classical(&inp, t - h));
                let fd = [
                    (ap.d_lon_rad - am.d_lon_rad) * r * c / (2.0 * h),
                    (ap.d_lat_rad - am.d_lat_rad) * r / (2.0 * h),
                ];
                let tol = h * h / 6.0 * (w0 + wf).powi(2) * 3.0 * v_scale;
                for (k, (f, v)) in fd.iter().zip(a.d_vel_mps).enumerate() {
                    assert!((f - v).abs() <= tol, "{inp:?} t = {t} v[{k}]");
                }
            }
            assert!(worst > 0.05, "the bound is vacuous: {worst}");
        }
    }

    #[test]
    fn modulated_drive_is_the_static_response_from_the_start_offset() {
        // The full equivalent errors of case 1 (tilts 1.2°, 1.3°, 1.5°; gyros 1, −0.7, 0.3 °/h;
        // accelerometers 100, 50, 0 µg; modified structure; table at −6°/s from θ₀ = 0.4 rad;
        // heading 30°) integrated by RK4 (h = 0.1 s: Ω_T h = 0.01, per-step error
        // (Ω_T h)⁵/120 ≈ 1e-12 of the ripple) over 6 h, against the closed form from
        // StaticState::modulation_start_offset with StaticInputs::unmodulated, at whole table
        // periods, where the response is the static solution minus G·m₀ (see that function).
        // Tolerances from the next order in ‖F‖/Ω_T: the gyro's gives an initial velocity error
        // v₁ ≤ g|m₁|, |m₁| = |cos_coef_gyro|/Ω_T² (≈ 5e-3 m/s here), the accelerometers' a
        // position offset p₁ ≤ |cos_coef_accel|/Ω_T² (≈ 0.1 m), each with its Schuler
        // response and a ripple: position 1.1·v₁/ω_s + g|m₁|/|Ω_T| + 3p₁, velocity 2.2·v₁ +
        // 3ω_s p₁, tilt 1.1·v₁/(Rω_s) + 2Ω|m₁| + 3p₁/R, heading the tilt bound·(1 + tan L)
        // (observed: up to ≈ 0.85 of each). The signal (the Schuler oscillation of the 13″ start
        // tilt) is ≈ 800 m and ≈ 6e-5 rad: leaving the offset out fails by ~100 times these.
        use crate::model::attitude::Euler;
        use crate::sensors::equivalent::rotation_period;
        use crate::table::turntable::{Geometry, Structure};
        let m = StaticModel::new(LAT, 500.0);
        let geo = Geometry {
            tilt_gs: [1.2 * DEG, 1.3 * DEG, 1.5 * DEG],
            ..Geometry::nominal()
        };
        let gyro = EquivalentError::from_geometry(
            Structure::Modified,
            &geo,
            [DPH, -0.7 * DPH, 0.3 * DPH],
            0.0,
        );
        let accel = EquivalentError::from_geometry(
            Structure::Modified,
            &geo,
            [100.0 * UG, 50.0 * UG, 0.0],
            0.0,
        );
        let c_b_n = Euler::new(0.0, 0.0, 30.0 * DEG).to_c_b_n();
        let (wt, th0) = (-6.0 * DEG, 0.4);
        let period = rotation_period(wt).unwrap();
        let drive = |t: f64| {
            let th = th0 + wt * t;
            StaticInputs::from_body(
                &c_b_n,
                &Vec3::from_raw(gyro.at(th)),
                &Vec3::from_raw(accel.at(th)),
            )
        };
        let start = StaticState::modulation_start_offset(&c_b_n, &gyro, &accel, th0, wt).unwrap();
        let sol = m.solve(&start, &StaticInputs::unmodulated(&c_b_n, &gyro, &accel));
        // G·m₀ at whole periods: φ −= −C m₀_g → φ_whole = φ_static − φ₀; δv_whole = δv − δv₀.
        let (g, w, ws, r) = (
            m.gravity_mps2(),
            m.earth_rate_rps(),
            m.schuler_rps(),
            m.radius_m(),
        );
        let m1 = gyro.cos_coef.norm() / (wt * wt);
        let v1 = g * m1;
        let p1 = accel.cos_coef.norm() / (wt * wt);
        let tol_v = 2.2 * v1 + 3.0 * ws * p1;
        let tol_x = 1.1 * v1 / ws + g * m1 / wt.abs() + 3.0 * p1;
        let tol_tilt = 1.1 * v1 / (r * ws) + 2.0 * w * m1 + 3.0 * p1 / r;
        let (s, c) = sin_cos(LAT);
        let tol_head = tol_tilt * (1.0 + s / c);
        let h = 0.1;
        let steps_per_period = (period / h).round() as usize;
        assert!((steps_per_period as f64 * h - period).abs() < 1e-9);
        let mut y = [0.0; 7];
        let mut peak_x = 0.0f64;
        for k in 1..=(6 * 60 * steps_per_period) {
            y = rk4_tv(&m, &drive, (k - 1) as f64 * h, &y, h);
            if k % steps_per_period != 0 {
                continue;
            }
            let t = k as f64 * h;
            let st = sol.at(t);
            let want = [
                st.phi_rad[0] - start.phi_rad[0],
                st.phi_rad[1] - start.phi_rad[1],
                st.phi_rad[2] - start.phi_rad[2],
                st.d_vel_mps[0] - start.d_vel_mps[0],
                st.d_vel_mps[1] - start.d_vel_mps[1],
            ];
            let dx = Complex64::new((y[6] - st.d_lon_rad) * r * c, (y[5] - st.d_lat_rad) * r);
            peak_x = peak_x.max(Complex64::new(st.d_lon_rad * r * c, st.d_lat_rad * r).norm());
            assert!(
                dx.norm() <= tol_x,
                "t = {t}: position off by {:.3} m > {tol_x:.3}",
                dx.norm()
            );
            for (i, tol) in [
                (0, tol_tilt),
                (1, tol_tilt),
                (2, tol_head),
                (3, tol_v),
                (4, tol_v),
            ] {
                assert!(
                    (y[i] - want[i]).abs() <= tol,
                    "t = {t} [{i}]: {:e} vs {:e}",
                    y[i],
                    want[i]
                );
            }
        }
        // The start offset matters: its Schuler oscillation is far larger than the tolerance.
        assert!(peak_x > 50.0 * tol_x, "{peak_x} vs {tol_x}");
    }

    #[test]
    fn body_errors_are_carried_into_n() {
        // Heading 90° (body forward = east, right = south): C_b^n maps b-x to −N, b-y to E.
        use crate::model::attitude::Euler;
        let c_b_n = Euler::new(0.0, 0.0, 90.0 * DEG).to_c_b_n();
        let inp =
            StaticInputs::from_body(&c_b_n, &Vec3::new(1.0, 2.0, 3.0), &Vec3::new(4.0, 5.0, 6.0));
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        let [e, n, u] = inp.drift_n_rps;
        assert!(close(e, 2.0) && close(n, -1.0) && close(u, 3.0), "{inp:?}");
        let [be, bn] = inp.accel_bias_n_mps2;
        assert!(close(be, 5.0) && close(bn, -4.0), "{inp:?}");
    }

    /// Peak |value| (with its sign) and its time (h) over [0, `hours`] on a 10-s grid.
    fn peaks(sol: &StaticSolution, hours: f64) -> [(f64, f64); 5] {
        let mut pk = [(0.0f64, 0.0f64); 5];
        for k in 0..=(hours * 360.0) as usize {
            let t = k as f64 * 10.0;
            let st = sol.at(t);
            let v = [
                st.phi_rad[0],
                st.phi_rad[1],
                st.phi_rad[2],
                st.d_lat_rad,
                st.d_lon_rad,
            ];
            for (p, x) in pk.iter_mut().zip(v) {
                if x.abs() > p.0.abs() {
                    *p = (x, t / 3600.0);
                }
            }
        }
        pk
    }

    #[test]
    fn paper_section_3_1_recomputation() {
        // §3.1 of the paper: 1°/h gyros, g-s tilts [1.2°, 1.3°, 1.5°], 20°N (height 500 m as in
        // §3.2), body level, heading 0 (ε^n = ε^b). The numbers printed here are the ones
        // quoted in docs/analytic.md §5 (run with --nocapture); the asserts pin them to the
        // quoted digits (relative 5e-3 unless said), so the document cannot drift from the code.
        use crate::sensors::equivalent::{
            case1_period_exact, case1_period_linear, EquivalentError,
        };
        use crate::table::turntable::{Geometry, Structure};
        let pin = |x: f64, want: f64, what: &str| {
            assert!(
                (x / want - 1.0).abs() < 5e-3,
                "{what}: {x:e} vs quoted {want:e}"
            );
        };
        let m = StaticModel::new(LAT, 500.0);
        let (s, c) = sin_cos(LAT);
        let (w, ws) = (m.earth_rate_rps(), m.schuler_rps());
        let tilt = [1.2 * DEG, 1.3 * DEG, 1.5 * DEG];
        let (w_table, t_table) = (6.0 * DEG, 60.0);
        let lin = case1_period_linear(DPH, DPH, 0.0, tilt, w_table).unwrap().z / t_table;
        let exact = case1_period_exact(DPH, DPH, 0.0, tilt, w_table, None)
            .unwrap()
            .z
            / t_table;
        let geo = Geometry {
            tilt_gs: tilt,
            ..Geometry::nominal()
        };
        let mean = EquivalentError::from_geometry(Structure::Modified, &geo, [DPH, DPH, 0.0], 0.0);
        // The model's unmodulated drift is the exact row, not the linear one.
        assert!((mean.mean.z - exact).abs() < 1e-15 * DPH && mean.mean.xy().norm() == 0.0);
        println!(
            "ε_U linear (α−β)·1°/h = {:.4e} °/h, exact row = {:.4e} °/h",
            lin / DPH,
            exact / DPH
        );
        pin(lin / DPH, -1.7453e-3, "linear row");
        pin(exact / DPH, -5.974e-4, "exact row");
        println!(
            "R = {:.1} m, g = {:.6} m/s², ω_s = {:.6e}, ω_f = {:.4e}, ω₀ = {:.6e} rad/s",
            m.radius_m(),
            m.gravity_mps2(),
            ws,
            m.foucault_rps(),
            m.split_schuler_rps()
        );
        // What the printed values imply for ε if they are the coefficients of eq. (13)'s terms
        // (their ratio φ_z/δL = 0.3876 is tan L/cos L = 0.3873: both taken with factor 1).
        let imp_dl = 0.0025 * DEG * w / c;
        let imp_z = 9.69e-4 * DEG * w * c / s;
        let imp_y = 8.33e-6 * DEG * ws * ws / (w * c);
        let imp_x = 0.002 * ws * ws / c; // φ_x taken as ε cos L/ω_s² in SI, labelled °
        println!(
            "ε implied by δL {:.3e}, φ_z {:.3e}, φ_y {:.3e}, φ_x (SI slip) {:.3e} °/h",
            imp_dl / DPH,
            imp_z / DPH,
            imp_y / DPH,
            imp_x / DPH
        );
        pin(imp_dl / DPH, 6.98e-4, "implied by δL");
        pin(imp_z / DPH, 6.99e-4, "implied by φ_z");
        pin(imp_y / DPH, 6.73e-4, "implied by φ_y");
        pin(imp_x / DPH, 6.75e-4, "implied by φ_x");
        let readings = [
            ("linear", lin),
            ("exact", exact),
            ("linear + δω_fz", lin + DPH),
            ("exact + δω_fz", exact + DPH),
        ];
        let lb = crate::sensors::equivalent::linearization_bound(tilt, DPH, DPH) / DPH;
        println!(
            "linearization bound {lb:.4e} °/h; exact − linear {:.4e} °/h",
            (exact - lin) / DPH
        );
        pin(lb, 3.527e-3, "linearization bound");
        let mut table = std::vec::Vec::new();
        for (name, eu) in readings {
            let sol = m.solve(&StaticState::ZERO, &inputs([0.0, 0.0, eu], [0.0; 2]));
            let coef = [eu * c / w, eu / w, eu * s / (c * w), eu * w * c / (ws * ws)];
            let quoted = match name {
                "exact" => Some([-2.138e-3, -2.276e-3, -8.282e-4, -7.393e-6]),
                "linear" => Some([-6.248e-3, -6.648e-3, -2.420e-3, -2.160e-5]),
                _ => None,
            };
            if let Some(q) = quoted {
                for (x, want) in coef.iter().zip(q) {
                    pin(x / DEG, want, "coefficient");
                }
            }
            println!(
                "--- {name}: ε_U = {:.4e} °/h; (ε/Ω)cos L = {:.3e}°, ε/Ω = {:.3e}°, \
                 (ε/Ω)tan L = {:.3e}°, εΩ cos L/ω_s² = {:.3e}°",
                eu / DPH,
                coef[0] / DEG,
                coef[1] / DEG,
                coef[2] / DEG,
                coef[3] / DEG
            );
            for hours in [1.0, 24.0] {
                let p = peaks(&sol, hours);
                println!(
                    "  peaks over {hours} h (°, at h): φ_E {:.3e} @{:.2}, φ_N {:.3e} @{:.2}, \
                     φ_U {:.3e} @{:.2}, δL {:.3e} @{:.2} ({:.1} m), δλ {:.3e} @{:.2}",
                    p[0].0 / DEG,
                    p[0].1,
                    p[1].0 / DEG,
                    p[1].1,
                    p[2].0 / DEG,
                    p[2].1,
                    p[3].0 / DEG,
                    p[3].1,
                    p[3].0 * m.radius_m(),
                    p[4].0 / DEG,
                    p[4].1
                );
                table.push((name, hours, p));
            }
        }
        // Pinned values of the table in docs/analytic.md (exact reading, then linear).
        let get = |name: &str, hours: f64, k: usize| {
            table
                .iter()
                .find(|r| r.0 == name && r.1 == hours)
                .unwrap()
                .2[k]
                .0
        };
        for (name, hours, k, want) in [
            ("exact", 1.0, 0, -1.473e-5),
            ("exact", 1.0, 1, -7.883e-7),
            ("exact", 1.0, 2, 5.903e-4),
            ("exact", 1.0, 3, -6.420e-5),
            ("exact", 1.0, 4, -3.178e-6),
            ("exact", 24.0, 0, -1.473e-5),
            ("exact", 24.0, 1, 9.958e-6),
            ("exact", 24.0, 2, -2.275e-3),
            ("exact", 24.0, 3, -4.277e-3),
            ("exact", 24.0, 4, -4.897e-3),
            ("linear", 1.0, 0, -4.303e-5),
            ("linear", 1.0, 2, 1.725e-3),
            ("linear", 1.0, 3, -1.876e-4),
            ("linear", 24.0, 1, 2.909e-5),
            ("linear", 24.0, 2, -6.647e-3),
            ("linear", 24.0, 3, -1.250e-2),
            ("linear", 24.0, 4, -1.431e-2),
            ("exact + δω_fz", 1.0, 2, -9.875e-1),
            ("exact + δω_fz", 1.0, 3, 1.074e-1),
            ("exact + δω_fz", 24.0, 0, 2.464e-2),
            ("exact + δω_fz", 24.0, 1, -1.666e-2),
            ("exact + δω_fz", 24.0, 2, 3.806),
            ("exact + δω_fz", 24.0, 3, 7.156),
            ("exact + δω_fz", 24.0, 4, 8.192),
        ] {
            pin(get(name, hours, k) / DEG, want, name);
        }
        // The latitude errors of the table in metres.
        for (name, hours, want) in [
            ("exact", 1.0, -7.1),
            ("exact", 24.0, -474.9),
            ("linear", 24.0, -1387.6),
        ] {
            pin(get(name, hours, 3) * m.radius_m(), want, "δL in m");
        }
        pin(2.138e-3 * DEG * m.radius_m(), 237.4, "coefficient in m");
        // Latitude arc lengths of the paper's numbers on this sphere.
        println!(
            "0.0025° = {:.1} m, 0.002° = {:.1} m, 180 m = {:.5}°",
            0.0025 * DEG * m.radius_m(),
            0.002 * DEG * m.radius_m(),
            180.0 / m.radius_m() / DEG
        );
        // The start offset of the rotation (θ₀ = 0, +6°/s) for the same gyros, alone: an
        // initial tilt of |m₀| = |cos_coef|/Ω_T whose Schuler oscillation dominates the first
        // hours of position error.
        let acc0 = EquivalentError::from_geometry(Structure::Modified, &geo, [0.0; 3], 0.0);
        let c_b_n = Rot::<B, N>::identity();
        let off = StaticState::modulation_start_offset(&c_b_n, &mean, &acc0, 0.0, w_table).unwrap();
        let tilt0 = sqrt(off.phi_rad[0].powi(2) + off.phi_rad[1].powi(2));
        let sol = m.solve(&off, &StaticInputs::default());
        let mut peak_m = 0.0f64;
        for k in 0..=8640 {
            let x = sol.position_m(k as f64 * 10.0);
            peak_m = peak_m.max(sqrt(x[0] * x[0] + x[1] * x[1]));
        }
        println!(
            "start offset: tilt {:.3e} rad = {:.2}″, peak horizontal position over 24 h {:.1} m",
            tilt0,
            tilt0 / crate::model::math::ARCSEC,
            peak_m
        );
        pin(tilt0 / crate::model::math::ARCSEC, 13.50, "start tilt");
        pin(peak_m, 831.1, "start offset position");
        pin(0.0025 * DEG * m.radius_m(), 277.6, "0.0025° in m");
        pin(0.002 * DEG * m.radius_m(), 222.1, "0.002° in m");
    }
}
