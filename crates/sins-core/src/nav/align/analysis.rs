//! The linear error analysis of the alignment: the closed forms of the coarse alignment on a
//! still frame, and the fine alignment's closed-loop response to each error source with its
//! covariance, from the same gain recursion as the filter.
//!
//! With closed-loop feedback the strapdown's error after each update is the estimation
//! error e = x − x̂ (φ and δv are fed back and zeroed; the biases' true values stay in x and
//! their estimates in x̂, or both move into the compensation with `attitude-and-biases`).
//! Either way e⁺ = (I − K H)(Φ e + w) − K ν, so e_k = Ψ_k e₀ + noise with
//! Ψ_k = Π (I − K_j H) Φ_j. The gains come from the filter's covariance recursion run on the
//! true attitude history: to first order the same gains as the filter's own, which runs on
//! its computed attitude.

use super::aligner::{schedule, Schedule};
use super::config::AlignmentConfig;
use super::kalman::{Filter, FilterModel, IntervalSums, M12};
use crate::model::earth::{gravity, OMEGA_IE};
use crate::model::frames::{Frame, Rot, Vec3, N};
use crate::model::math::{cos, sin_cos, sqrt, tan};
use nalgebra::{SMatrix, Vector3};

/// The coarse alignment's steady state on a still frame (analytic method), rad, ENU:
/// φ_E = −∇_N/g, φ_N = ∇_E/g, φ_U = −ε_E/(ω_ie cos L) + tan L·∇_E/g,
/// with ε = C_s^n ε^s and ∇ = C_s^n ∇^s projected by the true attitude `c_s_n` (rad/s,
/// m/s² in `Sen`). Derivation in docs/alignment.md: levelling makes the computed specific
/// force vertical, (I − [φ×])(f^n + ∇^n) ∥ up; the east axis is ⊥ the measured rate, so the
/// east component of (I − [φ×])(ω_ie^n + ε^n) vanishes.
pub fn coarse_closed_form<Sen: Frame>(
    c_s_n: &Rot<Sen, N>,
    gyro_bias: &Vec3<Sen>,
    accel_bias: &Vec3<Sen>,
    lat: f64,
    height: f64,
) -> Vec3<N> {
    let eps = *c_s_n * *gyro_bias;
    let nab = *c_s_n * *accel_bias;
    coarse_closed_form_n(&eps.raw(), &nab.raw(), lat, height)
}

/// [`coarse_closed_form`] of the biases already projected into n (rad/s, m/s²): where the
/// sensors do not share one frame (a turning table's layers), each is projected along its
/// own axis.
pub fn coarse_closed_form_n(
    eps_n: &Vector3<f64>,
    nabla_n: &Vector3<f64>,
    lat: f64,
    height: f64,
) -> Vec3<N> {
    let g = gravity(lat, height);
    Vec3::new(
        -nabla_n.y / g,
        nabla_n.x / g,
        -eps_n.x / (OMEGA_IE * cos(lat)) + tan(lat) * nabla_n.x / g,
    )
}

/// The sensor errors the analysis's covariance is driven by (the truth, which need not be
/// the filter's assumption).
#[derive(Clone, Copy, Debug)]
pub struct TruthNoise {
    /// Angle random walk, rad/√s.
    pub arw: f64,
    /// Velocity random walk, m/s/√s.
    pub vrw: f64,
    /// White noise on the zero-velocity measurement, m/s (zero for a still base: the
    /// computed velocity is then exactly the error).
    pub zupt_sigma: f64,
}

/// One line of the analysis's 1 Hz history.
#[derive(Clone, Copy, Debug)]
pub struct AnalysisRecord {
    /// Time since the alignment began, s.
    pub t_s: f64,
    /// Ψ: the error state e = [φ (rad), δv (m/s), ε (rad/s), ∇ (m/s²)] at `t_s` is Ψ·e₀
    /// (+ noise), e₀ its value at the start of the fine stage. Column j is the closed loop's
    /// deterministic response to a unit e₀ⱼ.
    pub transfer: M12,
    /// The filter's own 1σ of φ, rad (its P on the true attitude).
    pub phi_sigma_filter: [f64; 3],
    /// The actual 1σ of φ under [`TruthNoise`] and the initial covariance given, rad.
    pub phi_sigma: [f64; 3],
}

/// The fine alignment's linear error analysis, streamed over the true attitude history.
pub struct FineAnalysis {
    sch: Schedule,
    filter: Filter,
    sums: IntervalSums,
    psi: M12,
    p_true: M12,
    q_true: FilterModel,
    dt: f64,
    k: u64,
}

impl FineAnalysis {
    /// The analysis of the filter `cfg` at IMU interval `imu_dt_s`, latitude `lat` (rad),
    /// height `height` (m); the true error state at the fine stage's start has covariance
    /// `p0_true` (e.g. the coarse stage's bias-driven error plus the turn-on bias spread).
    pub fn new(
        cfg: &AlignmentConfig,
        imu_dt_s: f64,
        lat: f64,
        height: f64,
        truth: &TruthNoise,
        p0_true: &M12,
    ) -> Self {
        let g = gravity(lat, height);
        let (s, c) = sin_cos(lat);
        let omega_ie_n = Vector3::new(0.0, OMEGA_IE * c, OMEGA_IE * s);
        let model = super::aligner::filter_model(cfg);
        Self {
            sch: schedule(cfg, imu_dt_s),
            filter: Filter::new(model, &omega_ie_n, g),
            sums: IntervalSums::new(),
            psi: M12::identity(),
            p_true: *p0_true,
            q_true: FilterModel {
                arw: truth.arw,
                vrw: truth.vrw,
                zupt_sigma: truth.zupt_sigma,
                ..model
            },
            dt: imu_dt_s,
            k: 0,
        }
    }

    /// One IMU interval of the true attitude C_s^n at its start (`c0`) and end (`c1`),
    /// from the alignment's start (coarse samples are counted and skipped). Records at each
    /// whole second of the fine stage.
    pub fn push<Sen: Frame, K: FnMut(&AnalysisRecord)>(
        &mut self,
        c0: &Rot<Sen, N>,
        c1: &Rot<Sen, N>,
        sink: &mut K,
    ) {
        self.k += 1;
        if self.k > self.sch.n_coarse && self.k <= self.sch.n_total {
            self.sums.push(&c0.matrix(), &c1.matrix(), None, self.dt);
            let since = self.k - self.sch.n_coarse;
            if since.is_multiple_of(self.sch.n_filter) || self.k == self.sch.n_total {
                self.update();
            }
            if self.k.is_multiple_of(self.sch.n_history) {
                sink(&self.record());
            }
        }
    }

    fn update(&mut self) {
        // The gains do not depend on the measurement; z = 0 keeps x̂ at zero.
        let Ok(m) = self.filter.step(&self.sums, &Vector3::zeros()) else {
            // The filter proper reports this; the analysis keeps its last gains' result.
            return;
        };
        let mut ikh = M12::identity();
        {
            let mut blk = ikh.fixed_view_mut::<12, 3>(0, 3);
            blk -= m.k;
        }
        self.psi = ikh * m.phi * self.psi;
        let qd = Filter::process_noise(&self.q_true, self.sums.duration());
        let r = self.q_true.zupt_sigma * self.q_true.zupt_sigma;
        let pm = m.phi * self.p_true * m.phi.transpose() + qd;
        let kk: SMatrix<f64, 12, 12> = m.k * m.k.transpose() * r;
        self.p_true = ikh * pm * ikh.transpose() + kk;
        self.p_true = (self.p_true + self.p_true.transpose()) * 0.5;
        self.sums = IntervalSums::new();
    }

    /// The record at the current sample.
    pub fn record(&self) -> AnalysisRecord {
        let s = |p: &M12, i: usize| sqrt(p[(i, i)].max(0.0));
        AnalysisRecord {
            t_s: self.k as f64 * self.dt,
            transfer: self.psi,
            phi_sigma_filter: [0, 1, 2].map(|i| s(&self.filter.p, i)),
            phi_sigma: [0, 1, 2].map(|i| s(&self.p_true, i)),
        }
    }
}

/// The error state e₀ at the start of the fine stage from its parts: φ₀ (rad, n), δv₀ = 0,
/// and the biases left in the increments (rad/s, m/s² in the sensor frame).
pub fn initial_error<Sen: Frame>(
    phi0: &Vec3<N>,
    gyro_bias: &Vec3<Sen>,
    accel_bias: &Vec3<Sen>,
) -> SMatrix<f64, 12, 1> {
    let mut e = SMatrix::<f64, 12, 1>::zeros();
    e.fixed_rows_mut::<3>(0).copy_from(&phi0.raw());
    e.fixed_rows_mut::<3>(6).copy_from(&gyro_bias.raw());
    e.fixed_rows_mut::<3>(9).copy_from(&accel_bias.raw());
    e
}

/// φ (rad, n) of the response Ψ·e₀.
pub fn phi_of(transfer: &M12, e0: &SMatrix<f64, 12, 1>) -> Vec3<N> {
    let e = transfer * e0;
    Vec3::from_raw(Vector3::new(e[0], e[1], e[2]))
}
