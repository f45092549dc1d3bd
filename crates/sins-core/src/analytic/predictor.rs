//! The linear model stepped along a truth stream: the mean error from the deterministic
//! sensor errors and the covariance from the random ones.
//!
//! Every IMU interval adds to an accumulator what the interval contributes, exactly as the
//! simulation sees it:
//! - the deterministic drive u = [−Σ C_b^n δθ^b, Σ C_b^n δv^b], with δθ^b, δv^b the errors
//!   the `equivalent` mode adds to the interval's increments (constant bias, scale factor,
//!   axis error, table-rate error; computed by [`TurntableImu::equivalent_errors`] with the
//!   random terms off), so the modulation C_g^b(θ(t)) is in it interval by interval (in the
//!   physical mode the errors of the computer's rebuilt increments, C̄_g^b K(θ̂) e);
//! - for each random bias state j (turn-on, Gauss-Markov, random walk of one sensor) its
//!   drive column Γ_j = Σ_i ±C_b^n S e_k dt·ρ_j^i, S the interval's sensor-to-body map and
//!   ρ_j^i the decay of a Gauss-Markov state over the i intervals since the step began (1 for
//!   the others): the sensor applies the bias at the start of each interval;
//! - the white-noise covariance W = Σ (C_b^n S) diag(N² dt) (C_b^n S)ᵀ (rad², (m/s)²), and
//!   the effect on x of the noise the Gauss-Markov and random-walk states receive inside the
//!   step, accumulated interval by interval as the sensor draws it (with the covariance of
//!   that part of x with each state's new noise, and the noise's variance);
//! - Σ C_b^n Δv^b, whose mean over the step is the specific force f^n of F.
//!
//! About once a second (a fixed grid of whole intervals, [`GRID_S`]) the step is closed with
//! F at the step's mean operating point: x ← Φ x + Φ̄ u and, for the augmented state
//! y = [x, r] (r the random bias states),
//!
//! P ← A P Aᵀ + Q,  A = [[Φ, Φ̄ Γ], [0, D]],
//!
//! D = 1 (turn-on, random walk) or e^{−h/τ} (Gauss-Markov); Q holds Φ̄ W Φ̄ᵀ, the bias
//! states' noise inside the step (σ²(1 − D²) or q²h, as accumulated) and its covariance with
//! x. Accumulating that noise interval by interval keeps the model exact for any τ against
//! the step: a Gauss-Markov bias that decorrelates within a step (τ ≲ 1 s) acts through it
//! alone. A prediction asked for between grid points propagates a copy to that
//! instant; the statistics use the grid points and the end, so they do not depend on how
//! often the run logs.

use super::model::{
    held, system_matrix, transition, OperatingPoint, StateMatrix, N_STATES, POS, VEL,
};
use super::{Prediction, PredictionSample, Source};
use crate::model::attitude::Euler;
use crate::model::earth::{EarthState, Position};
use crate::model::frames::{Vec3, N};
use crate::model::math::{sqrt, DEG};
use crate::nav::errors::{ErrorSample, Summary, N_QUANTITIES};
use crate::nav::navcomputer::NavComputer;
use crate::nav::{FidelityMode, InitialErrors, Initialisation, VerticalChannel};
use crate::sensors::imu::{EquivalentDrive, TurntableImu};
use crate::sensors::sensor::ImuErrors;
use crate::sim::SimConfig;
use crate::truth::{TruthInterval, TruthState};
use alloc::vec::Vec;
use nalgebra::{Const, DMatrix, Dyn, Matrix3, OMatrix, SMatrix, SVector, Vector3};

/// Length of the model's propagation step, s (rounded to whole IMU intervals, at least one).
/// Against the shortest time constant of the model (the 84-min Schuler period, the 100-s
/// damped vertical loop) a second is tiny; the drive is summed interval by interval anyway.
pub const GRID_S: f64 = 1.0;

/// The error state: attitude, velocity, position (from `PHI`, `VEL`, `POS` of the model).
pub(super) type StateVector = SVector<f64, N_STATES>;
/// The map from the error state to the twelve reported quantities.
pub(super) type Report = SMatrix<f64, N_QUANTITIES, N_STATES>;

/// A 9 × n_r matrix: one column per random bias state.
type BiasColumns = OMatrix<f64, Const<N_STATES>, Dyn>;
/// A 6 × n_r matrix: the [φ; δv] rows' noise covariance with each bias state's noise.
type BiasNoise = OMatrix<f64, Const<6>, Dyn>;

/// The covariance of the augmented state [x, r] by blocks.
#[derive(Clone, Debug)]
struct Covariance {
    /// Of the error state, 9 × 9.
    xx: StateMatrix,
    /// Between the error state and the bias states, 9 × n_r.
    xr: BiasColumns,
    /// Of the bias states, n_r × n_r.
    rr: DMatrix<f64>,
}

/// One random bias state of the joint covariance: of sensor `sensor` (0..=2 gyros, 3..=5
/// accelerometers), with its part of the step being accumulated.
#[derive(Clone, Debug)]
struct RandomBias {
    sensor: usize,
    step: BiasStep,
}

/// A random bias state's part of the step being accumulated (see the module documentation),
/// the same in both models: its drive column Γ_j per unit bias ([φ; δv] rows), its decay
/// ρ_j^i since the step began, the covariance of the rows' noise part with the noise n_j the
/// state received since the step began, and the variance of n_j.
#[derive(Clone, Debug)]
pub(super) struct BiasStep {
    /// Decay over one IMU interval, φ (1 unless Gauss-Markov).
    decay_dt: f64,
    /// Variance of the noise the state receives per interval, unit²: σ²(1 − φ²) for a
    /// Gauss-Markov state, q²dt for a random walk, 0 for a turn-on bias (as the sensor model
    /// draws them).
    noise_dt: f64,
    /// The correlation time of a Gauss-Markov state, s (its start value decays over a step).
    pub(super) tau_s: Option<f64>,
    pub(super) gamma: SVector<f64, 6>,
    weight: f64,
    pub(super) noise_xr: SVector<f64, 6>,
    pub(super) noise_rr: f64,
}

impl BiasStep {
    /// The state of a random [`Source`] over IMU intervals of `dt` s, with its initial
    /// variance (unit²); `None` for a deterministic source. A white noise has no state: its
    /// step only collects the noise's covariance.
    pub(super) fn of(source: &Source, dt: f64) -> Option<(f64, Self)> {
        let (var0, decay_dt, noise_dt, tau_s) = match *source {
            Source::TurnOn { sigma, .. } => (sigma * sigma, 1.0, 0.0, None),
            Source::Markov { sigma, tau_s, .. } => {
                let phi = crate::model::math::exp(-dt / tau_s);
                // The sensor starts the process stationary.
                let noise = sigma * sigma * (1.0 - phi * phi).max(0.0);
                (sigma * sigma, phi, noise, Some(tau_s))
            }
            Source::Walk { q, .. } => (0.0, 1.0, q * q * dt, None),
            Source::White { .. } => (0.0, 1.0, 0.0, None),
            _ => return None,
        };
        let step = Self {
            decay_dt,
            noise_dt,
            tau_s,
            gamma: SVector::zeros(),
            weight: 1.0,
            noise_xr: SVector::zeros(),
            noise_rr: 0.0,
        };
        Some((var0, step))
    }

    /// Empties the step for the next one.
    pub(super) fn reset(&mut self) {
        self.gamma.fill(0.0);
        self.weight = 1.0;
        self.noise_xr.fill(0.0);
        self.noise_rr = 0.0;
    }

    /// Adds an interval in which the state drives rows `row..row + 3` of [φ; δv] by `g` per
    /// unit bias (the sensor applies the bias at the start of the interval), and the effect
    /// of the noise it receives inside the step to the rows' noise covariance `w`.
    pub(super) fn interval(&mut self, row: usize, g: Vector3<f64>, w: &mut SMatrix<f64, 6, 6>) {
        let mut gamma = self.gamma.fixed_rows_mut::<3>(row);
        gamma += g * self.weight;
        self.weight *= self.decay_dt;
        if self.noise_dt != 0.0 {
            // The bias is m = (decayed start value) + n, n the noise received inside the
            // step; the sensor applies m_k this interval, then m_{k+1} = φ m_k + w_k. So x's
            // noise part e gains g·n: Cov(e) += g c̃ᵀ + c̃ gᵀ + g gᵀ Var(n), with
            // c̃ = Cov(e, n); then c̃ ← φ(c̃ + g Var(n)), Var(n) ← φ² Var(n) + noise.
            let vn = self.noise_rr;
            let c: Vector3<f64> = self.noise_xr.fixed_rows::<3>(row).into_owned();
            let mut wb = w.fixed_view_mut::<3, 3>(row, row);
            wb += g * c.transpose() + c * g.transpose() + g * g.transpose() * vn;
            self.noise_xr
                .fixed_rows_mut::<3>(row)
                .copy_from(&((c + g * vn) * self.decay_dt));
            self.noise_rr = self.decay_dt * self.decay_dt * vn + self.noise_dt;
        }
    }
}

/// What both models ([`Predictor`], [`super::SourcePredictor`]) do alike each interval: the
/// equivalent drive of the sensors on the true table, the physical-mode computer's view of
/// it, the mean attitude over the interval, and the step's bookkeeping up to its transition.
#[derive(Clone, Debug)]
pub(super) struct Stepper {
    pub(super) vertical: VerticalChannel,
    pub(super) dt: f64,
    grid: u32,
    /// The sensors with their deterministic errors only, on the true turntable.
    imu: TurntableImu,
    /// The navigation computer of the `physical` mode (`None` in the `equivalent` mode).
    pub(super) computer: Option<NavComputer>,
    /// Whether the physical-mode computer does not know its table exactly (a calibration
    /// residual, an uncalibrated tilt or encoder offset, an encoder scale factor): its
    /// increments then carry a geometric error and its reported body attitude a geometric
    /// offset, both in the models (see [`Stepper::physical`],
    /// [`Stepper::reporting_offset_n`]).
    pub(super) geometry_error: bool,
    /// IMU intervals since the last grid point.
    pub(super) intervals: u32,
    /// Σ C_b^n Δv^b over them, m/s.
    dv_n: Vector3<f64>,
    /// Truth at the last grid point and now.
    step_start: TruthState,
    pub(super) now: TruthState,
    /// The attitude and C_b^n at the end of the last interval.
    euler_prev: Euler,
    c_b_n_prev: Matrix3<f64>,
}

impl Stepper {
    /// The common part of the models of `cfg`, from the true state `start` (t = 0).
    pub(super) fn new(cfg: &SimConfig, start: &TruthState) -> Self {
        let dt = cfg.dt_s();
        let computer = match cfg.nav.mode {
            FidelityMode::Equivalent => None,
            FidelityMode::Physical => Some(NavComputer::for_table(&cfg.turntable)),
        };
        Self {
            vertical: cfg.nav.vertical,
            dt,
            grid: crate::model::math::floor(GRID_S / dt + 0.5).max(1.0) as u32,
            imu: TurntableImu::new(&cfg.turntable, &cfg.imu.errors.deterministic(), dt, 0),
            geometry_error: computer.is_some() && misjudges_table(&cfg.turntable),
            computer,
            intervals: 0,
            dv_n: Vector3::zeros(),
            step_start: *start,
            now: *start,
            euler_prev: start.euler,
            c_b_n_prev: start.euler.to_c_b_n().matrix(),
        }
    }

    /// Begins the interval `iv`: the equivalent drive of the deterministic errors, and
    /// C_b^n over the interval, the mean of its ends (second order in the turn per
    /// interval).
    pub(super) fn begin(&mut self, iv: &TruthInterval) -> (EquivalentDrive, Matrix3<f64>) {
        let drive = self.imu.equivalent_errors(iv);
        // A vehicle at rest keeps its attitude: skip the six sines and cosines.
        let c_end = if iv.end.euler == self.euler_prev {
            self.c_b_n_prev
        } else {
            iv.end.euler.to_c_b_n().matrix()
        };
        self.euler_prev = iv.end.euler;
        let c = (self.c_b_n_prev + c_end) * 0.5;
        self.c_b_n_prev = c_end;
        self.dv_n += c * iv.delta_v_b.raw();
        (drive, c)
    }

    /// Physical mode (`None` in the equivalent one): the maps from the gyro and from the
    /// accelerometer errors to the errors of the computer's rebuilt increments in b,
    /// C̄_g^b K(θ̂) (the table-rate error is no sensor error there: the encoder measures the
    /// real angle); and, if `geometry` and the computer misjudges its table, what its assumed
    /// geometry alone does to its increments in b (Δθ, Δv): its rebuild of error-free outputs
    /// against the true increments of g (else zero). The models are linear in this drive; the
    /// drive itself is exact in the geometry error.
    #[allow(clippy::type_complexity)]
    pub(super) fn physical(
        &mut self,
        iv: &TruthInterval,
        drive: &EquivalentDrive,
        geometry: bool,
    ) -> Option<(Matrix3<f64>, Matrix3<f64>, Vector3<f64>, Vector3<f64>)> {
        let comp = self.computer.as_ref()?;
        let theta = self.imu.encoder_angle(iv.end.t - 0.5 * self.dt);
        let c = drive.c_mean_g_b.matrix();
        let (mut th, mut v) = (Vector3::zeros(), Vector3::zeros());
        if geometry && self.geometry_error {
            let (raw, dth_g, dv_g) = self.imu.ideal_sense(iv);
            let (dth, dv) = comp.increments(&raw);
            th = c * (dth - dth_g).raw();
            v = c * (dv - dv_g).raw();
        }
        Some((
            c * comp.error_map(theta),
            c * comp.accel_error_map(theta),
            th,
            v,
        ))
    }

    /// Ends the interval `iv`; whether it closes a step (a grid point).
    pub(super) fn end(&mut self, iv: &TruthInterval) -> bool {
        self.intervals += 1;
        self.now = iv.end;
        self.intervals >= self.grid
    }

    /// The step from the last grid point over the accumulated intervals (at least one): its
    /// length h (s), Φ at its mean operating point, and the map Φ̄ of its drive
    /// ([`drive_map`]).
    pub(super) fn transition(&self) -> (f64, StateMatrix, SMatrix<f64, N_STATES, 6>) {
        let h = self.intervals as f64 * self.dt;
        let op = operating_point(&self.step_start, &self.now, &self.dv_n, h);
        let f: StateMatrix = system_matrix(&op, self.vertical);
        let (phi, mean) = transition(&f, h);
        (h, phi, drive_map(&mean, self.vertical))
    }

    /// Starts the next step at the current instant.
    pub(super) fn close(&mut self) {
        self.intervals = 0;
        self.dv_n.fill(0.0);
        self.step_start = self.now;
    }

    /// The geometric part of the reported body attitude's error at the true state `truth`,
    /// as an attitude error in n (rad): the computer reports C̃_b^n = C̃_g^n Ĉ_b^g(θ̂), so
    /// with E = C_g^b(θ) Ĉ_b^g(θ̂) = I − ε× (a small rotation when the computer knows its
    /// table nearly) the body attitude is off by C_b^n ε on top of the navigated frame's φ.
    /// Zero when the computer knows its table.
    pub(super) fn reporting_offset_n(&self, truth: &TruthState) -> Vector3<f64> {
        let Some(comp) = self.computer.as_ref().filter(|_| self.geometry_error) else {
            return Vector3::zeros();
        };
        let reading = self.imu.readings(truth.t);
        let e = self.imu.true_c_g_b(truth.t).matrix() * comp.c_g_b(reading).matrix().transpose();
        // E = exp(r×) ⇒ ε = −r (exact for any size). The rotation vector through the
        // quaternion (atan2 of its parts), not the angle acos((tr E − 1)/2) of
        // `Rotation3::scaled_axis`: near the identity that argument rounds past 1, and acos
        // gives NaN, which a quantized encoder reading close to the true angle does (a
        // computer that knows its table).
        let q = nalgebra::UnitQuaternion::from_rotation_matrix(
            &nalgebra::Rotation3::from_matrix_unchecked(e),
        );
        let r = crate::model::attitude::rotvec_from_quat(&q);
        truth.euler.to_c_b_n().matrix() * (-r)
    }
}

/// The error-state model of one configuration, stepped interval by interval along the truth.
#[derive(Clone, Debug)]
pub struct Predictor {
    st: Stepper,
    random: Vec<RandomBias>,
    /// diag(N²) of the gyros (rad²/s) and of the accelerometers ((m/s)²/s); `None` for a
    /// triple without white noise.
    white_psd: [Option<Matrix3<f64>>; 2],
    /// Whether any random error is on (else the covariance stays zero).
    stochastic: bool,
    /// Mean error state at the last grid point.
    x: StateVector,
    /// Covariance of [x, r] at the last grid point.
    p: Covariance,
    /// The step's deterministic drive [φ; δv] rows, rad and m/s.
    u: SVector<f64, 6>,
    /// The step's white-noise covariance of the attitude and velocity rows, plus the effect
    /// of the noise the bias states received inside it (see [`BiasStep::interval`]).
    w: SMatrix<f64, 6, 6>,
    summary: Summary,
    sigma_final: [f64; N_QUANTITIES],
    sigma_max: [f64; N_QUANTITIES],
}

/// The random bias states of `e`, their initial variances, and the white-noise densities².
fn random_states(e: &ImuErrors, dt: f64) -> (Vec<RandomBias>, Vec<f64>, [f64; 6]) {
    let mut states = Vec::new();
    let mut var0 = Vec::new();
    let mut white = [0.0; 6];
    for (sensor, s) in e.gyro.iter().chain(e.accel.iter()).enumerate() {
        white[sensor] = s.white_density * s.white_density;
        let (sigma, tau_s, q) = (s.turn_on_sigma, s.markov_tau_s, s.bias_rw);
        let markov = Source::Markov {
            sensor,
            sigma: s.markov_sigma,
            tau_s,
        };
        let kinds = [
            (sigma != 0.0, Source::TurnOn { sensor, sigma }),
            (s.markov_sigma != 0.0, markov),
            (q != 0.0, Source::Walk { sensor, q }),
        ];
        for (_, source) in kinds.iter().filter(|(on, _)| *on) {
            let (v, step) = BiasStep::of(source, dt).expect("a random source");
            states.push(RandomBias { sensor, step });
            var0.push(v);
        }
    }
    (states, var0, white)
}

/// E_b: body rate ω_nb^b = E_b · [roll, pitch, heading rates] at attitude `e`.
fn euler_rate_matrix(e: &Euler) -> Matrix3<f64> {
    let t = e.trig();
    let mut m = Matrix3::zeros();
    for k in 0..3 {
        let mut r = [0.0; 3];
        r[k] = 1.0;
        m.set_column(k, &t.omega_nb_b(r[0], r[1], r[2]).raw());
    }
    m
}

/// The map from the error state to the reported quantities at the true state `truth`.
///
/// Attitude: the computed C̃_b^n = (I − φ×)C_b^n = C_b^n (I − (C_n^b φ)×), and a change δe of
/// roll, pitch, heading turns b by E_b δe, so δe = −E_b⁻¹ C_n^b φ (E_b is singular only at
/// ±90° pitch, where the angles themselves are). Position: north = (R_M + h) δL, east =
/// (R_N + h) cos L δλ, as the simulation reports them.
pub(super) fn report_matrix(truth: &TruthState) -> Report {
    let to_deg = 1.0 / DEG;
    let c_b_n = truth.euler.to_c_b_n().matrix();
    let e_b = euler_rate_matrix(&truth.euler);
    let att = e_b
        .try_inverse()
        .map(|inv| -(inv * c_b_n.transpose()) * to_deg)
        .unwrap_or_else(|| Matrix3::from_element(f64::NAN));
    let earth = EarthState::new(&truth.pos, &truth.v_n);
    let mut j = Report::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&att);
    j[(3, POS)] = to_deg;
    j[(4, POS + 1)] = to_deg;
    j[(5, POS)] = earth.r_mh;
    j[(6, POS + 1)] = earth.r_nh * earth.cos_lat;
    j[(7, POS + 2)] = 1.0;
    // Row 8 (horiz) is not linear; it is filled from north and east.
    for k in 0..3 {
        j[(9 + k, VEL + k)] = 1.0;
    }
    j
}

/// The initial error state of `ie` at the true start `truth` (the inverse of the report map;
/// see `sim::initial_nav_state`).
pub(super) fn initial_state(
    ie: &InitialErrors,
    truth: &TruthState,
    vertical: VerticalChannel,
) -> StateVector {
    let mut x = StateVector::zeros();
    let c_b_n = truth.euler.to_c_b_n().matrix();
    let e_b = euler_rate_matrix(&truth.euler);
    let phi = -(c_b_n * e_b * Vector3::from(ie.attitude_rad));
    let earth = EarthState::new(&truth.pos, &truth.v_n);
    x.fixed_rows_mut::<3>(0).copy_from(&phi);
    x.fixed_rows_mut::<3>(VEL)
        .copy_from(&Vector3::from(ie.velocity_mps));
    x[POS] = ie.position_m[0] / earth.r_mh;
    x[POS + 1] = ie.position_m[1] / (earth.r_nh * earth.cos_lat);
    x[POS + 2] = ie.position_m[2];
    for i in 0..N_STATES {
        if held(i, vertical) {
            x[i] = 0.0;
        }
    }
    x
}

/// The map Φ̄ from a step's [φ; δv] drive to the state, with no drive into a state the
/// vertical channel holds: the mechanization resets a held vertical velocity every IMU
/// interval, so a vertical specific-force error cannot reach the other states through it
/// (through F's δv_U column over the step) as it would if it were held only at the grid
/// points.
pub(super) fn drive_map(
    mean: &StateMatrix,
    vertical: VerticalChannel,
) -> SMatrix<f64, N_STATES, 6> {
    let mut m = mean.fixed_view::<N_STATES, 6>(0, 0).into_owned();
    for i in 0..6 {
        if held(i, vertical) {
            m.column_mut(i).fill(0.0);
        }
    }
    m
}

/// Whether a physical-mode computer of `table` errs about it: a geometry or encoder offset it
/// does not know exactly, or an encoder error it cannot know (scale factor, quantization).
pub(super) fn misjudges_table(table: &crate::table::turntable::TurntableConfig) -> bool {
    let exact =
        |e: &crate::table::turntable::Encoder| e.scale_factor == 0.0 && e.resolution_rad == 0.0;
    let encoders_exact = exact(&table.encoder) && (!table.is_dual() || exact(&table.outer.encoder));
    !(table.computer_knows_the_table() && encoders_exact)
}

/// The operating point of a step: the mean of its end states and its mean specific force.
pub(super) fn operating_point(
    a: &TruthState,
    b: &TruthState,
    dv_n: &Vector3<f64>,
    h: f64,
) -> OperatingPoint {
    OperatingPoint {
        pos: Position {
            lat: 0.5 * (a.pos.lat + b.pos.lat),
            lon: 0.5 * (a.pos.lon + b.pos.lon),
            height: 0.5 * (a.pos.height + b.pos.height),
        },
        v_n: Vec3::from_raw((a.v_n.raw() + b.v_n.raw()) * 0.5),
        f_n: Vec3::<N>::from_raw(dv_n / h),
    }
}

impl Predictor {
    /// The model of `cfg` starting from the true state `start` (t = 0). It does not depend
    /// on `cfg.seed`: random errors enter only through their statistics.
    pub fn new(cfg: &SimConfig, start: &TruthState) -> Self {
        let st = Stepper::new(cfg, start);
        let (random, var0, white) = random_states(&cfg.imu.errors, st.dt);
        let white_psd = [0, 3].map(|k| {
            let d = Vector3::new(white[k], white[k + 1], white[k + 2]);
            (d != Vector3::zeros()).then(|| Matrix3::from_diagonal(&d))
        });
        let nr = random.len();
        let mut p = Covariance {
            xx: StateMatrix::zeros(),
            xr: BiasColumns::zeros(nr),
            rr: DMatrix::zeros(nr, nr),
        };
        for (j, v) in var0.iter().enumerate() {
            p.rr[(j, j)] = *v;
        }
        let stochastic = !random.is_empty() || white.iter().any(|&w| w != 0.0);
        let mut x = initial_state(&cfg.nav.initial_errors, start, st.vertical);
        if cfg.nav.init == Initialisation::Body {
            // The `body` start takes g through the assumed geometry, Ĉ_g^n = C_b^n Ĉ_g^b(θ̂):
            // with E = C_g^b Ĉ_b^g = I − ε×, that is (I − φ×) C_g^n with φ = −C_b^n ε, which
            // the reported body attitude then shows as zero error at t = 0.
            let off = st.reporting_offset_n(start);
            for k in 0..3 {
                x[k] -= off[k];
            }
        }
        let mut pr = Self {
            st,
            white_psd,
            stochastic,
            x,
            p,
            u: SVector::zeros(),
            w: SMatrix::zeros(),
            random,
            summary: Summary::default(),
            sigma_final: [0.0; N_QUANTITIES],
            sigma_max: [0.0; N_QUANTITIES],
        };
        let s = pr.report(&pr.x, &pr.p.xx, start);
        pr.record(&s);
        pr
    }

    /// Advances by one truth interval.
    pub fn step(&mut self, iv: &TruthInterval) {
        let (mut drive, c) = self.st.begin(iv);
        if let Some((map, amap, th, v)) = self.st.physical(iv, &drive, true) {
            // Physical mode: the computer navigates g with its rebuilt increments, whose errors
            // are K(θ̂)·e, plus what its assumed geometry alone does to them.
            let e = &drive.sensor_errors;
            drive.dtheta_b = Vec3::from_raw(map * Vector3::new(e[0], e[1], e[2]));
            drive.dv_b = Vec3::from_raw(amap * Vector3::new(e[3], e[4], e[5]));
            drive.sensor_to_b = map;
            if self.st.geometry_error {
                drive.dtheta_b += Vec3::from_raw(th);
                drive.dv_b += Vec3::from_raw(v);
            }
            drive.accel_to_b = amap;
        }
        let dth_n = c * drive.dtheta_b.raw();
        let dv_n = c * drive.dv_b.raw();
        for k in 0..3 {
            self.u[k] -= dth_n[k];
            self.u[3 + k] += dv_n[k];
        }
        if self.stochastic {
            let cs = c * drive.sensor_to_b;
            let ca = c * drive.accel_to_b;
            for rb in self.random.iter_mut() {
                // The state's drive this interval, per unit bias: ±C_b^n S e_k dt, in the φ
                // rows for a gyro, the δv rows for an accelerometer (and nowhere else).
                let (row, sign) = if rb.sensor < 3 { (0, -1.0) } else { (3, 1.0) };
                let map = if rb.sensor < 3 { &cs } else { &ca };
                let g = map.column(rb.sensor % 3) * (sign * self.st.dt);
                rb.step.interval(row, g, &mut self.w);
            }
            for (block, d, m) in [
                (0usize, &self.white_psd[0], &cs),
                (3, &self.white_psd[1], &ca),
            ] {
                if let Some(d) = d {
                    let mut v = self.w.fixed_view_mut::<3, 3>(block, block);
                    v += m * d * m.transpose() * self.st.dt;
                }
            }
        }
        if self.st.end(iv) {
            self.close_step();
        }
    }

    /// Propagates the state and covariance from the last grid point over the accumulated
    /// intervals.
    fn propagated(&self) -> (StateVector, Covariance) {
        if self.st.intervals == 0 {
            return (self.x, self.p.clone());
        }
        let (h, phi, mean6) = self.st.transition();
        let mut x = phi * self.x + mean6 * self.u;
        let mut p = if self.stochastic {
            self.propagate_covariance(&phi, &mean6, h)
        } else {
            self.p.clone()
        };
        for i in 0..N_STATES {
            if held(i, self.st.vertical) {
                x[i] = 0.0;
                p.xx.row_mut(i).fill(0.0);
                p.xx.column_mut(i).fill(0.0);
                p.xr.row_mut(i).fill(0.0);
            }
        }
        (x, p)
    }

    /// P ← A P Aᵀ + Q over a step of `h` s (see the module documentation), by blocks: with
    /// A = [[Φ, B], [0, D]], B = Φ̄Γ and D diagonal,
    /// P_xx ← Φ P_xx Φᵀ + C Bᵀ + B Cᵀ + B P_rr Bᵀ, P_xr ← (C + B P_rr) D, P_rr ← D P_rr D,
    /// C = Φ P_xr (each plus its part of Q).
    fn propagate_covariance(
        &self,
        phi: &StateMatrix,
        mean6: &SMatrix<f64, N_STATES, 6>,
        h: f64,
    ) -> Covariance {
        let p = &self.p;
        let nr = self.random.len();
        let gamma = DMatrix::from_fn(6, nr, |r, j| self.random[j].step.gamma[r]);
        let noise_xr = BiasNoise::from_fn(nr, |r, j| self.random[j].step.noise_xr[r]);
        // Φ̄ Γ: the bias states' effect on x over the step (Γ has only φ and δv rows).
        let b: BiasColumns = mean6 * &gamma;
        let c: BiasColumns = phi * &p.xr;
        let b_rr: BiasColumns = &b * &p.rr;
        let mut xx = phi * p.xx * phi.transpose()
            + &c * b.transpose()
            + &b * c.transpose()
            + &b_rr * b.transpose()
            + mean6 * self.w * mean6.transpose();
        let mut xr = c + b_rr;
        let mut rr = p.rr.clone();
        for (j, rb) in self.random.iter().enumerate() {
            if let Some(tau_s) = rb.step.tau_s {
                // The start values decay over the step (D = e^{−h/τ} = φ^m).
                let d = crate::model::math::exp(-h / tau_s);
                xr.column_mut(j).scale_mut(d);
                rr.row_mut(j).scale_mut(d);
                rr.column_mut(j).scale_mut(d);
            }
            // The noise the state received inside the step, exactly as accumulated; its
            // effect on x is in w, hence in Φ̄ W Φ̄ᵀ above.
            rr[(j, j)] += rb.step.noise_rr;
        }
        xr += mean6 * &noise_xr;
        // Keep P symmetric against rounding.
        xx = (xx + xx.transpose()) * 0.5;
        rr = (&rr + rr.transpose()) * 0.5;
        Covariance { xx, xr, rr }
    }

    /// Closes the current step at a grid point (or at the end).
    fn close_step(&mut self) {
        let (x, p) = self.propagated();
        self.x = x;
        self.p = p;
        self.u.fill(0.0);
        self.w.fill(0.0);
        for rb in self.random.iter_mut() {
            rb.step.reset();
        }
        self.st.close();
        let s = self.report(&x, &self.p.xx, &self.st.now);
        self.record(&s);
    }

    /// Adds a grid-point prediction to the statistics.
    fn record(&mut self, s: &PredictionSample) {
        self.summary.push(&ErrorSample {
            t: s.t,
            values: s.mean,
        });
        self.sigma_final = s.sigma;
        for (m, &v) in self.sigma_max.iter_mut().zip(s.sigma.iter()) {
            if v > *m || v.is_nan() {
                *m = v;
            }
        }
    }

    /// The reported mean and 1σ of state `x` with covariance `p` at the true state `truth`.
    fn report(&self, x: &StateVector, pxx: &StateMatrix, truth: &TruthState) -> PredictionSample {
        let j = report_matrix(truth);
        let mut x = *x;
        if self.st.geometry_error {
            let off = self.st.reporting_offset_n(truth);
            for k in 0..3 {
                x[k] += off[k];
            }
        }
        let mean = mean_of(&j, &x);
        let mut sigma = [0.0; N_QUANTITIES];
        if self.stochastic {
            for (i, s) in sigma.iter_mut().enumerate() {
                let row = j.row(i);
                let v: f64 = (0..N_STATES)
                    .map(|a| row[a] * (0..N_STATES).map(|b| pxx[(a, b)] * row[b]).sum::<f64>())
                    .sum();
                *s = sqrt(v.max(0.0));
            }
            sigma[8] = sqrt(sigma[5] * sigma[5] + sigma[6] * sigma[6]);
        }
        PredictionSample {
            t: truth.t,
            mean,
            sigma,
        }
    }

    /// The prediction at the end of the last interval.
    pub fn sample(&self) -> PredictionSample {
        if self.st.intervals == 0 {
            // At a grid point: nothing to propagate (and no copy to make).
            return self.report(&self.x, &self.p.xx, &self.st.now);
        }
        let (x, p) = self.propagated();
        self.report(&x, &p.xx, &self.st.now)
    }

    /// The statistics of the prediction over the run so far, the current instant included.
    pub fn finish(&mut self) -> Prediction {
        if self.st.intervals > 0 {
            self.close_step();
        }
        Prediction {
            mean: self.summary,
            sigma_final: self.sigma_final,
            sigma_max: self.sigma_max,
        }
    }
}

/// The reported mean of state `x` through `j` (horiz from north and east).
pub(super) fn mean_of(j: &Report, x: &StateVector) -> [f64; N_QUANTITIES] {
    let mut m: [f64; N_QUANTITIES] = (j * x).into();
    m[8] = sqrt(m[5] * m[5] + m[6] * m[6]);
    m
}
