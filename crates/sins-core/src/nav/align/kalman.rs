//! The 12-state fine-alignment filter: its model, its transition over one filter interval,
//! its covariance recursion. Shared by the aligner (fed the computed attitude) and by the
//! linear error analysis (fed the true attitude), so that both use one gain recursion.
//!
//! State x = [φ, δvⁿ, ε, ∇] (rad, m/s, rad/s, m/s²): φ the misalignment of the computed n′
//! (C_n^{n′} = I − [φ×], ENU), δvⁿ the computed velocity (truth is zero), ε and ∇ the gyro
//! and accelerometer biases along the sensors' own axes.
//!
//! Continuous model at a fixed point, with C_g = C_s^n(t) M_g(t) and C_a = C_s^n(t) M_a(t):
//! φ̇ = −[ω_ie^n×]φ − C_g ε − C_s^n w_g,  δv̇ = [f^n×]φ + C_a ∇ + C_s^n w_a,  ε̇ = 0,  ∇̇ = 0,
//! f^n = [0, 0, g], w_g and w_a white with densities arw² and vrw². C_s^n is the attitude of
//! the frame s whose increments the strapdown integrates, and M_g, M_a map the gyros' and the
//! accelerometers' axes into s (column k: where sensor k points in s). When s is the frame
//! the sensors sit in, M = I. When the strapdown integrates body increments from sensors on
//! a turning table (the equivalent mode), M is the table's C_g^b(θ(t)), column by column for
//! the layer each sensor is on, so a bias that is constant along its sensor stays one state.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

pub(crate) type M12 = SMatrix<f64, 12, 12>;
pub(crate) type V12 = SVector<f64, 12>;

/// The filter's noise and prior, SI.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FilterModel {
    /// Angle random walk, rad/√s.
    pub(crate) arw: f64,
    /// Velocity random walk, m/s/√s.
    pub(crate) vrw: f64,
    /// Zero-velocity measurement 1σ, m/s.
    pub(crate) zupt_sigma: f64,
    /// Prior 1σ of φ (E, N, U), rad; of δv, m/s; of each ε, rad/s; of each ∇, m/s².
    pub(crate) p0_phi: [f64; 3],
    pub(crate) p0_v: f64,
    pub(crate) p0_eps: f64,
    pub(crate) p0_nabla: f64,
}

/// Why the covariance recursion stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum FilterFailure {
    /// The innovation covariance H P Hᵀ + R was not positive definite.
    Innovation,
    /// A diagonal entry of P became negative or non-finite.
    Covariance,
}

/// The transition accumulated over one filter interval: the parts that depend on the
/// time-varying C_s^n, summed per IMU interval at its midpoint attitude.
#[derive(Clone, Copy, Debug)]
pub(crate) struct IntervalSums {
    /// S₁ = Σ C_g,mid dt (s), the gyros' coupling.
    s1: Matrix3<f64>,
    /// S₂ = Σ τ_mid C_g,mid dt (s²), τ the time since the interval began.
    s2: Matrix3<f64>,
    /// S₁ₐ = Σ C_a,mid dt (s), the accelerometers' coupling.
    s1a: Matrix3<f64>,
    /// T = Σ dt (s).
    t: f64,
}

/// Where the sensors' axes point in the strapdown's frame over one IMU interval: the gyros'
/// map M_g and the accelerometers' M_a (column k: sensor k's axis), each the interval's mean.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SensorAxes {
    pub(crate) gyro: Matrix3<f64>,
    pub(crate) accel: Matrix3<f64>,
}

impl IntervalSums {
    pub(crate) fn new() -> Self {
        Self {
            s1: Matrix3::zeros(),
            s2: Matrix3::zeros(),
            s1a: Matrix3::zeros(),
            t: 0.0,
        }
    }
    /// One IMU interval of `dt` s with C_s^n `c0` at its start and `c1` at its end, the
    /// sensors' axes `axes` in s (`None`: they are s's own). The midpoint (c0 + c1)/2 is where
    /// both biases enter the strapdown (the rotation compensation ½Δθ×Δv and the right
    /// Jacobian of R(Δθ) put them there), to O((Ω dt)²).
    #[inline]
    pub(crate) fn push(
        &mut self,
        c0: &Matrix3<f64>,
        c1: &Matrix3<f64>,
        axes: Option<&SensorAxes>,
        dt: f64,
    ) {
        let c = (c0 + c1) * (0.5 * dt);
        let (cg, ca) = match axes {
            None => (c, c),
            Some(m) => (c * m.gyro, c * m.accel),
        };
        let tau_mid = self.t + 0.5 * dt;
        self.s1 += cg;
        self.s2 += cg * tau_mid;
        self.s1a += ca;
        self.t += dt;
    }
    pub(crate) fn duration(&self) -> f64 {
        self.t
    }
}

/// The filter: covariance P, state x̂ and the constant parts of its model.
#[derive(Clone, Debug)]
pub(crate) struct Filter {
    pub(crate) x: V12,
    pub(crate) p: M12,
    /// A = −[ω_ie^n×], rad/s.
    a: Matrix3<f64>,
    /// F_v = [f^n×], f^n = [0, 0, g], m/s².
    fv: Matrix3<f64>,
    model: FilterModel,
}

/// One step's matrices, for the linear error analysis.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StepMatrices {
    pub(crate) phi: M12,
    /// Gain K (12×3).
    pub(crate) k: SMatrix<f64, 12, 3>,
}

impl Filter {
    pub(crate) fn new(model: FilterModel, omega_ie_n: &Vector3<f64>, g: f64) -> Self {
        let mut p = M12::zeros();
        for i in 0..3 {
            p[(i, i)] = model.p0_phi[i] * model.p0_phi[i];
            p[(3 + i, 3 + i)] = model.p0_v * model.p0_v;
            p[(6 + i, 6 + i)] = model.p0_eps * model.p0_eps;
            p[(9 + i, 9 + i)] = model.p0_nabla * model.p0_nabla;
        }
        Self {
            x: V12::zeros(),
            p,
            a: -super::geom::skew(omega_ie_n),
            fv: super::geom::skew(&Vector3::new(0.0, 0.0, g)),
            model,
        }
    }

    /// Φ over one filter interval from its sums:
    /// Φ_φφ = I + A T + (A T)²/2, Φ_φε = −(S₁ + A(T S₁ − S₂)),
    /// Φ_vφ = F_v(T I + A T²/2), Φ_vε = −F_v(T S₁ − S₂), Φ_v∇ = S₁ₐ, identity elsewhere.
    /// Neglected: (ω_ie T)³ in Φ_φφ, the A-terms of Φ_vε (relative ω_ie T ≈ 7e-6).
    pub(crate) fn transition(&self, s: &IntervalSums) -> M12 {
        let t = s.t;
        let at = self.a * t;
        let w = s.s1 * t - s.s2;
        let mut phi = M12::identity();
        phi.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() + at + at * at * 0.5));
        phi.fixed_view_mut::<3, 3>(0, 6)
            .copy_from(&(-(s.s1 + self.a * w)));
        phi.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(self.fv * (Matrix3::identity() * t + self.a * (0.5 * t * t))));
        phi.fixed_view_mut::<3, 3>(3, 6)
            .copy_from(&(-(self.fv * w)));
        phi.fixed_view_mut::<3, 3>(3, 9).copy_from(&s.s1a);
        phi
    }

    /// Qd over T to first order: diag(arw² T I₃, vrw² T I₃, 0, 0). The noises enter
    /// through C w, and C Q Cᵀ = Q for isotropic white noise, so C drops out.
    pub(crate) fn process_noise(model: &FilterModel, t: f64) -> M12 {
        let mut q = M12::zeros();
        for i in 0..3 {
            q[(i, i)] = model.arw * model.arw * t;
            q[(3 + i, 3 + i)] = model.vrw * model.vrw * t;
        }
        q
    }

    /// Predict over the interval, then update on z = computed velocity (H = [0 I 0 0],
    /// R = zupt_sigma² I) in Joseph form, symmetrised. Returns the step's matrices.
    pub(crate) fn step(
        &mut self,
        sums: &IntervalSums,
        z: &Vector3<f64>,
    ) -> Result<StepMatrices, FilterFailure> {
        let phi = self.transition(sums);
        let qd = Self::process_noise(&self.model, sums.t);
        self.x = phi * self.x;
        self.p = phi * self.p * phi.transpose() + qd;
        let r = self.model.zupt_sigma * self.model.zupt_sigma;
        let s = self.p.fixed_view::<3, 3>(3, 3).into_owned() + Matrix3::identity() * r;
        let chol = s.cholesky().ok_or(FilterFailure::Innovation)?;
        // K = P Hᵀ S⁻¹, P Hᵀ = the velocity columns of P.
        let pht: SMatrix<f64, 12, 3> = self.p.fixed_view::<12, 3>(0, 3).into_owned();
        let k: SMatrix<f64, 12, 3> = chol.solve(&pht.transpose()).transpose();
        let innov = z - self.x.fixed_rows::<3>(3);
        self.x += k * innov;
        let mut ikh = M12::identity();
        {
            let mut blk = ikh.fixed_view_mut::<12, 3>(0, 3);
            blk -= k;
        }
        self.p = ikh * self.p * ikh.transpose() + k * k.transpose() * r;
        self.p = (self.p + self.p.transpose()) * 0.5;
        for i in 0..12 {
            let d = self.p[(i, i)];
            if !(d >= 0.0 && d.is_finite()) {
                return Err(FilterFailure::Covariance);
            }
        }
        Ok(StepMatrices { phi, k })
    }

    /// 1σ of state `i` (its unit).
    pub(crate) fn sigma(&self, i: usize) -> f64 {
        crate::model::math::sqrt(self.p[(i, i)])
    }
}
