//! The streaming aligner: coarse, then (for `method = kalman`) the fine alignment on zero
//! velocity, one IMU interval at a time, memory independent of the duration.

use super::coarse::{AnalyticCoarse, InertialCoarse};
use super::config::{AlignConfigError, AlignmentConfig, CoarseMethod, Feedback, Method};
use super::kalman::{Filter, FilterFailure, FilterModel, IntervalSums, SensorAxes};
use super::strapdown::FixedPointStrapdown;
use crate::model::earth::{gravity, OMEGA_IE};
use crate::model::frames::{Frame, Rot, Vec3, N};
use crate::model::math::{floor, sin_cos};
use core::marker::PhantomData;
use nalgebra::{Matrix3, Vector3};

/// The filter interval aimed at, s. The covariance is propagated and updated once per
/// interval from the transition accumulated over its IMU samples (see
/// [`super::kalman::IntervalSums`]), as real systems do: 0.1 s keeps ω_ie T ≈ 7e-6 and
/// Ω T ≈ 0.01 rad at 6 °/s (the interval's second-order terms are kept exactly through S₂),
/// and the 12×12 update cost ~10 µs becomes 0.1 µs per sample at 100 Hz.
pub(crate) const FILTER_INTERVAL_S: f64 = 0.1;

/// The history is recorded once per this many seconds.
pub(crate) const HISTORY_INTERVAL_S: f64 = 1.0;

/// Which stage a record or result comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// The coarse alignment.
    Coarse,
    /// The Kalman fine alignment.
    Fine,
}

/// One line of the 1 Hz history. `Sen` is the frame the increments are in (g or b), `Est`
/// the sensors' axes that the bias estimates are along.
#[derive(Clone, Copy, Debug)]
pub struct AlignRecord<Sen: Frame, Est: Frame = Sen> {
    /// Time since the alignment began, s.
    pub t_s: f64,
    /// The stage.
    pub stage: Stage,
    /// The computed attitude C_s^n (s = `Sen`) at `t_s`; `None` while the coarse method has
    /// no attitude yet (before the i0 midpoint).
    pub c_s_n: Option<Rot<Sen, N>>,
    /// The filter's 1σ of φ (E, N, U), rad; `None` in the coarse stage.
    pub phi_sigma: Option<[f64; 3]>,
    /// The last correction φ̂ fed back (E, N, U), rad; zero in the coarse stage.
    #[cfg_attr(not(test), allow(dead_code))] // used by the tests only
    pub phi_estimate: Vec3<N>,
    /// The gyro bias estimate ε̂ in `Sen`, rad/s.
    pub gyro_bias_estimate: Vec3<Est>,
    /// The accelerometer bias estimate ∇̂ in `Sen`, m/s².
    pub accel_bias_estimate: Vec3<Est>,
    /// 1σ of ε̂ per axis of `Sen`, rad/s; of ∇̂, m/s² (zero in the coarse stage).
    pub gyro_bias_sigma: [f64; 3],
    /// See `gyro_bias_sigma`.
    pub accel_bias_sigma: [f64; 3],
}

/// Where the history goes: bounded memory is the sink's business.
pub trait AlignSink<Sen: Frame, Est: Frame = Sen> {
    /// One record, in time order.
    fn record(&mut self, rec: &AlignRecord<Sen, Est>);
}

/// A sink that drops the history.
#[cfg_attr(not(test), allow(dead_code))] // used by the tests only
pub struct NoSink;
impl<Sen: Frame, Est: Frame> AlignSink<Sen, Est> for NoSink {
    fn record(&mut self, _rec: &AlignRecord<Sen, Est>) {}
}
impl<Sen: Frame, Est: Frame, F: FnMut(&AlignRecord<Sen, Est>)> AlignSink<Sen, Est> for F {
    fn record(&mut self, rec: &AlignRecord<Sen, Est>) {
        self(rec)
    }
}

/// Why the alignment failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AlignError {
    /// A setting is out of range.
    Config(AlignConfigError),
    /// The coarse vectors were parallel or zero at `t_s` (no attitude follows from them).
    DegenerateCoarse {
        /// Time since the alignment began, s.
        t_s: f64,
    },
    /// The filter lost positive definiteness at `t_s`.
    NotPositiveDefinite {
        /// Time since the alignment began, s.
        t_s: f64,
    },
    /// An increment was not finite at sample `sample`.
    NonFiniteInput {
        /// Index of the sample.
        sample: u64,
    },
    /// `finish` before the last sample, or `push` after it.
    WrongSampleCount {
        /// Samples pushed.
        pushed: u64,
        /// Samples the alignment takes.
        needed: u64,
    },
}

impl From<AlignConfigError> for AlignError {
    fn from(e: AlignConfigError) -> Self {
        Self::Config(e)
    }
}

impl core::fmt::Display for AlignError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Config(e) => write!(f, "{e}"),
            Self::DegenerateCoarse { t_s } => write!(
                f,
                "coarse alignment at t = {t_s} s: specific force and rate integrals are parallel or zero"
            ),
            Self::NotPositiveDefinite { t_s } => write!(
                f,
                "alignment filter lost positive definiteness at t = {t_s} s"
            ),
            Self::NonFiniteInput { sample } => {
                write!(f, "alignment: non-finite increment at sample {sample}")
            }
            Self::WrongSampleCount { pushed, needed } => write!(
                f,
                "alignment takes {needed} IMU samples, {pushed} were pushed"
            ),
        }
    }
}

/// The aligned state handed to navigation.
#[derive(Clone, Copy, Debug)]
pub struct AlignmentResult<Sen: Frame, Est: Frame = Sen> {
    /// The aligned attitude C_s^n of the sensor-carrying frame `Sen`, at `t_s`.
    pub c_s_n: Rot<Sen, N>,
    /// The residual computed velocity v^n, m/s (ENU; zero after the coarse method alone).
    #[cfg_attr(not(test), allow(dead_code))]
    // read by the tests; the run hands over zero velocity
    pub v_n: Vec3<N>,
    /// Time at the end of the alignment, s.
    #[cfg_attr(not(test), allow(dead_code))] // used by the tests only
    pub t_s: f64,
    /// The filter's 1σ of φ (E, N, U), rad; `None` for the coarse method alone.
    pub phi_sigma: Option<[f64; 3]>,
    /// The gyro bias estimate in `Sen`, rad/s (zero for the coarse method).
    pub gyro_bias_estimate: Vec3<Est>,
    /// The accelerometer bias estimate in `Sen`, m/s².
    pub accel_bias_estimate: Vec3<Est>,
    /// 1σ of the bias estimates per axis, rad/s and m/s².
    pub gyro_bias_sigma: [f64; 3],
    /// See `gyro_bias_sigma`.
    pub accel_bias_sigma: [f64; 3],
    /// Whether navigation should subtract the estimates from the increments
    /// (`feedback = "attitude-and-biases"`).
    pub compensate_biases: bool,
}

enum CoarseState {
    Analytic(AnalyticCoarse),
    Inertial(InertialCoarse),
}

impl CoarseState {
    fn attitude(&self) -> Option<Matrix3<f64>> {
        match self {
            Self::Analytic(a) => a.attitude(),
            Self::Inertial(i) => i.attitude(),
        }
    }
}

struct Fine {
    nav: FixedPointStrapdown,
    filter: Filter,
    sums: IntervalSums,
    /// The biases subtracted from the increments (feedback of biases), rad/s and m/s².
    eps_comp: Vector3<f64>,
    nabla_comp: Vector3<f64>,
    last_phi: Vector3<f64>,
}

/// The streaming aligner of the frame `Sen` that carries the sensors, at a fixed known
/// position. Push every IMU interval's Δθ (rad) and Δv (m/s) in `Sen`; after
/// [`Aligner::samples_needed`] of them, [`Aligner::finish`] gives the aligned state.
pub struct Aligner<Sen: Frame, Est: Frame = Sen> {
    cfg: AlignmentConfig,
    dt: f64,
    g: f64,
    omega_ie_n: Vector3<f64>,
    n_coarse: u64,
    n_total: u64,
    n_filter: u64,
    n_history: u64,
    k: u64,
    coarse: CoarseState,
    fine: Option<Fine>,
    coarse_c: Option<Matrix3<f64>>,
    _f: PhantomData<(Sen, Est)>,
}

/// The nearest whole number of `dt` in `t` (both s), at least one.
fn samples(t: f64, dt: f64) -> u64 {
    (floor(t / dt + 0.5) as u64).max(1)
}

/// The sample counts of an alignment, shared by the aligner and its analysis so that both
/// update at the same samples.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Schedule {
    /// Samples of the coarse stage.
    pub(crate) n_coarse: u64,
    /// Samples of the whole alignment.
    pub(crate) n_total: u64,
    /// Samples per filter interval.
    pub(crate) n_filter: u64,
    /// Samples per history record.
    pub(crate) n_history: u64,
}

pub(crate) fn schedule(cfg: &AlignmentConfig, dt: f64) -> Schedule {
    let n_total = samples(cfg.duration_s, dt);
    let n_coarse = match cfg.method {
        Method::Coarse => n_total,
        Method::Kalman => samples(cfg.coarse_s, dt).min(n_total - 1).max(1),
    };
    Schedule {
        n_coarse,
        n_total,
        n_filter: samples(FILTER_INTERVAL_S, dt),
        n_history: samples(HISTORY_INTERVAL_S, dt),
    }
}

/// The filter's model from the settings.
pub(crate) fn filter_model(cfg: &AlignmentConfig) -> FilterModel {
    FilterModel {
        arw: cfg.arw,
        vrw: cfg.vrw,
        zupt_sigma: cfg.zupt_sigma,
        p0_phi: cfg.attitude_sigma,
        // The strapdown starts at v = 0, the truth: δv₀ is only what the coarse stage
        // could not know, bounded by the measurement's own σ.
        p0_v: cfg.zupt_sigma,
        p0_eps: cfg.gyro_bias_sigma,
        p0_nabla: cfg.accel_bias_sigma,
    }
}

impl<Sen: Frame, Est: Frame> Aligner<Sen, Est> {
    /// An aligner for IMU interval `imu_dt_s` (s) at latitude `lat` (rad) and height
    /// `height` (m), with the coarse method `coarse` (see [`CoarseMethod::for_motion`]).
    pub fn new(
        cfg: &AlignmentConfig,
        coarse: CoarseMethod,
        imu_dt_s: f64,
        lat: f64,
        height: f64,
    ) -> Result<Self, AlignError> {
        cfg.validate(imu_dt_s)?;
        let g = gravity(lat, height);
        let (s, c) = sin_cos(lat);
        let sch = schedule(cfg, imu_dt_s);
        let (n_total, n_coarse) = (sch.n_total, sch.n_coarse);
        let coarse = match coarse {
            CoarseMethod::Analytic => CoarseState::Analytic(AnalyticCoarse::new(lat)),
            CoarseMethod::Inertial => {
                CoarseState::Inertial(InertialCoarse::new(lat, g, imu_dt_s, n_coarse))
            }
        };
        Ok(Self {
            cfg: *cfg,
            dt: imu_dt_s,
            g,
            omega_ie_n: Vector3::new(0.0, OMEGA_IE * c, OMEGA_IE * s),
            n_coarse,
            n_total,
            n_filter: sch.n_filter,
            n_history: sch.n_history,
            k: 0,
            coarse,
            fine: None,
            coarse_c: None,
            _f: PhantomData,
        })
    }

    /// Starts the fine alignment directly from a given attitude C_s^n, skipping the coarse
    /// stage (its samples are still counted). For a caller that has an attitude from
    /// elsewhere, and for the consistency test, which must start from an error drawn from
    /// the filter's own prior.
    #[cfg_attr(not(test), allow(dead_code))] // used by the tests only
    pub fn with_initial_attitude(mut self, c_s_n: &Rot<Sen, N>) -> Self {
        self.coarse_c = Some(c_s_n.matrix());
        self
    }

    /// IMU samples the alignment takes: round(duration_s / dt).
    pub fn samples_needed(&self) -> u64 {
        self.n_total
    }
    /// Samples of the coarse stage.
    #[cfg_attr(not(test), allow(dead_code))] // used by the tests only
    pub fn coarse_samples(&self) -> u64 {
        self.n_coarse
    }
    /// Whether all samples are in.
    #[cfg_attr(not(test), allow(dead_code))] // used by the tests only
    pub fn is_done(&self) -> bool {
        self.k >= self.n_total
    }

    fn start_fine(&mut self) -> Result<(), AlignError> {
        let t_s = self.k as f64 * self.dt;
        let c = match self.coarse_c {
            Some(c) => c,
            None => self
                .coarse
                .attitude()
                .ok_or(AlignError::DegenerateCoarse { t_s })?,
        };
        let model = filter_model(&self.cfg);
        self.fine = Some(Fine {
            nav: FixedPointStrapdown::new(&c, &self.omega_ie_n, self.g, self.dt),
            filter: Filter::new(model, &self.omega_ie_n, self.g),
            sums: IntervalSums::new(),
            eps_comp: Vector3::zeros(),
            nabla_comp: Vector3::zeros(),
            last_phi: Vector3::zeros(),
        });
        Ok(())
    }

    /// One IMU interval: Δθ (rad) and Δv (m/s) in `Sen`, from sensors whose axes point as
    /// `axes` says in `Sen` over the interval (the bias states are along those axes, the
    /// frame `Est`). Records to `sink` at each whole second of alignment time.
    pub fn push_on_table<K: AlignSink<Sen, Est>>(
        &mut self,
        delta_theta: &Vec3<Sen>,
        delta_v: &Vec3<Sen>,
        axes: &SensorAxes,
        sink: &mut K,
    ) -> Result<(), AlignError> {
        self.push_with(delta_theta, delta_v, Some(axes), sink)
    }

    fn push_with<K: AlignSink<Sen, Est>>(
        &mut self,
        delta_theta: &Vec3<Sen>,
        delta_v: &Vec3<Sen>,
        axes: Option<&SensorAxes>,
        sink: &mut K,
    ) -> Result<(), AlignError> {
        if self.k >= self.n_total {
            return Err(AlignError::WrongSampleCount {
                pushed: self.k + 1,
                needed: self.n_total,
            });
        }
        let (dth, dv) = (delta_theta.raw(), delta_v.raw());
        if !(dth.iter().chain(dv.iter()).all(|x| x.is_finite())) {
            return Err(AlignError::NonFiniteInput { sample: self.k });
        }
        if self.k < self.n_coarse && self.coarse_c.is_none() {
            match &mut self.coarse {
                CoarseState::Analytic(a) => a.push(&dth, &dv),
                CoarseState::Inertial(i) => i.push(&dth, &dv),
            }
        }
        self.k += 1;
        if self.k > self.n_coarse {
            let dt = self.dt;
            let fine = self
                .fine
                .as_mut()
                .expect("fine stage started at the coarse end");
            // The compensated biases act along their sensors' axes.
            let (eps, nab) = match axes {
                None => (fine.eps_comp, fine.nabla_comp),
                Some(m) => (m.gyro * fine.eps_comp, m.accel * fine.nabla_comp),
            };
            let dth_c = dth - eps * dt;
            let dv_c = dv - nab * dt;
            let (c0, c1) = fine.nav.step(&dth_c, &dv_c);
            fine.sums.push(&c0, &c1, axes, dt);
            let since = self.k - self.n_coarse;
            if since.is_multiple_of(self.n_filter) || self.k == self.n_total {
                self.update()?;
            }
        }
        if self.k == self.n_coarse && self.cfg.method == Method::Kalman {
            self.start_fine()?;
        }
        if self.k.is_multiple_of(self.n_history) {
            let rec = self.record();
            sink.record(&rec);
        }
        Ok(())
    }

    fn update(&mut self) -> Result<(), AlignError> {
        let t_s = self.k as f64 * self.dt;
        let fine = self.fine.as_mut().expect("update only in the fine stage");
        let z = fine.nav.v_n;
        fine.filter.step(&fine.sums, &z).map_err(|e| match e {
            FilterFailure::Innovation | FilterFailure::Covariance => {
                AlignError::NotPositiveDefinite { t_s }
            }
        })?;
        fine.sums = IntervalSums::new();
        // Closed loop: φ̂ and δv̂ go into the strapdown and leave the state.
        let x = &mut fine.filter.x;
        let phi: Vector3<f64> = x.fixed_rows::<3>(0).into_owned();
        let dv: Vector3<f64> = x.fixed_rows::<3>(3).into_owned();
        fine.nav.correct(&phi, &dv);
        fine.last_phi = phi;
        x.fixed_rows_mut::<6>(0).fill(0.0);
        if self.cfg.feedback == Feedback::AttitudeAndBiases {
            fine.eps_comp += x.fixed_rows::<3>(6);
            fine.nabla_comp += x.fixed_rows::<3>(9);
            x.fixed_rows_mut::<6>(6).fill(0.0);
        }
        Ok(())
    }

    fn record(&self) -> AlignRecord<Sen, Est> {
        let t_s = self.k as f64 * self.dt;
        match &self.fine {
            None => AlignRecord {
                t_s,
                stage: Stage::Coarse,
                c_s_n: self
                    .coarse_c
                    .or_else(|| self.coarse.attitude())
                    .map(|c| super::geom::orthonormal(&c))
                    .map(|q| Rot::from_matrix_unchecked(q.to_rotation_matrix().into_inner())),
                phi_sigma: None,
                phi_estimate: Vec3::zeros(),
                gyro_bias_estimate: Vec3::zeros(),
                accel_bias_estimate: Vec3::zeros(),
                gyro_bias_sigma: [0.0; 3],
                accel_bias_sigma: [0.0; 3],
            },
            Some(f) => {
                let x = &f.filter.x;
                let s = |i| f.filter.sigma(i);
                AlignRecord {
                    t_s,
                    stage: Stage::Fine,
                    c_s_n: Some(Rot::from_matrix_unchecked(
                        f.nav.q_s_n.to_rotation_matrix().into_inner(),
                    )),
                    phi_sigma: Some([s(0), s(1), s(2)]),
                    phi_estimate: Vec3::from_raw(f.last_phi),
                    gyro_bias_estimate: Vec3::from_raw(
                        f.eps_comp + x.fixed_rows::<3>(6).into_owned(),
                    ),
                    accel_bias_estimate: Vec3::from_raw(
                        f.nabla_comp + x.fixed_rows::<3>(9).into_owned(),
                    ),
                    gyro_bias_sigma: [s(6), s(7), s(8)],
                    accel_bias_sigma: [s(9), s(10), s(11)],
                }
            }
        }
    }

    /// The aligned state, after exactly [`Aligner::samples_needed`] samples.
    pub fn finish(&self) -> Result<AlignmentResult<Sen, Est>, AlignError> {
        if self.k != self.n_total {
            return Err(AlignError::WrongSampleCount {
                pushed: self.k,
                needed: self.n_total,
            });
        }
        let t_s = self.k as f64 * self.dt;
        let rec = self.record();
        let c_s_n = rec.c_s_n.ok_or(AlignError::DegenerateCoarse { t_s })?;
        let v_n = self
            .fine
            .as_ref()
            .map(|f| Vec3::from_raw(f.nav.v_n))
            .unwrap_or_else(Vec3::zeros);
        Ok(AlignmentResult {
            c_s_n,
            v_n,
            t_s,
            phi_sigma: rec.phi_sigma,
            gyro_bias_estimate: rec.gyro_bias_estimate,
            accel_bias_estimate: rec.accel_bias_estimate,
            gyro_bias_sigma: rec.gyro_bias_sigma,
            accel_bias_sigma: rec.accel_bias_sigma,
            compensate_biases: self.cfg.feedback == Feedback::AttitudeAndBiases,
        })
    }
}

impl<Sen: Frame> Aligner<Sen> {
    /// One IMU interval: Δθ (rad) and Δv (m/s) in `Sen`, the frame the sensors sit in (the
    /// bias states are along its axes). Records to `sink` at each whole second of alignment
    /// time.
    pub fn push<K: AlignSink<Sen>>(
        &mut self,
        delta_theta: &Vec3<Sen>,
        delta_v: &Vec3<Sen>,
        sink: &mut K,
    ) -> Result<(), AlignError> {
        self.push_with(delta_theta, delta_v, None, sink)
    }
}
