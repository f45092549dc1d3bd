//! The linear model with one drive per error source, all propagated in one pass: the error
//! budget's engine (see [`crate::analysis::budget`] and `docs/budget.md`).
//!
//! The model is linear in its drive, so the response of the full scenario is the sum of the
//! responses of the parts of its drive. [`SourcePredictor`] splits the drive of
//! [`super::Predictor`] into columns, one per [`Source`], over the same truth, the same
//! operating point (the true table: geometry, rate error, encoder, and the computer's assumed
//! geometry) and the same transition matrices, computed once per step for all the columns:
//! - a deterministic column is a 9-vector state x_j, x_j ← Φ x_j + Φ̄ u_j, with u_j the part
//!   of the interval's drive its parameter makes (a sensor's error is (1 + k)·y_along + b·dt
//!   − y_nominal, split into b·dt, k·y_nominal, y_along − y_nominal and the product
//!   k·(y_along − y_nominal), the last one the [`Source::SensorProducts`] column);
//! - a random column has its own covariance of [x, r_j] (one bias state) or of x (one white
//!   noise), propagated exactly as [`super::Predictor`] propagates the joint one. The sources
//!   are independent, so the joint covariance is the sum of the columns'.

use super::model::{held, system_matrix, transition, StateMatrix, N_STATES};
use super::predictor::{
    drive_map, initial_state, misjudges_table, operating_point, report_matrix, reporting_offset,
    Report, StateVector, GRID_S,
};
use crate::model::math::sqrt;
use crate::nav::errors::N_QUANTITIES;
use crate::nav::navcomputer::NavComputer;
use crate::nav::{FidelityMode, InitialErrors, Initialisation, VerticalChannel};
use crate::sensors::imu::TurntableImu;
use crate::sim::SimConfig;
use crate::truth::{TruthInterval, TruthState};
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// One column of the drive. Sensor indices: 0..=2 gyros x, y, z; 3..=5 accelerometers.
/// Values in SI (rad/s, m/s², rad/√s, …), as `crate::sensors::sensor::SensorErrors`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Source {
    /// A constant bias of one sensor.
    Bias {
        /// Sensor index.
        sensor: usize,
        /// Bias, unit.
        value: f64,
    },
    /// A scale-factor error of one sensor (on the true input along its nominal axis).
    ScaleFactor {
        /// Sensor index.
        sensor: usize,
        /// Scale-factor error, dimensionless.
        value: f64,
    },
    /// The axis misalignment of one sensor (both its angles, as the scenario gives them).
    Misalignment {
        /// Sensor index.
        sensor: usize,
    },
    /// The products of each sensor's scale-factor error with its axis error,
    /// k·(y_along − y_nominal): second order, what the single-source columns leave out.
    SensorProducts,
    /// What perfect sensors on the true table do: the table-rate error left in a rotating z
    /// gyro (equivalent mode, traditional structure), or in the physical mode everything the
    /// computer's assumed geometry and encoder get wrong (its rebuilt increments, the offset
    /// of its reported body attitude, a `body` start).
    Table,
    /// The rate error of one table axis, as the equivalent mode leaves it in the gyros: the
    /// inner axis's (`outer = false`; traditional structure, along the spin axis) or a
    /// dual-axis table's outer axis's (along the outer axis). The two split the equivalent
    /// mode's [`Source::Table`] column exactly (each at the operating point, the true motion
    /// of both axes). Nothing in the physical mode, whose encoder measures the real angles.
    RateError {
        /// Whether it is the outer axis's.
        outer: bool,
    },
    /// Initial errors (one component, typically).
    Initial(InitialErrors),
    /// A turn-on bias of 1σ `sigma`.
    TurnOn {
        /// Sensor index.
        sensor: usize,
        /// 1σ, unit.
        sigma: f64,
    },
    /// A first-order Gauss-Markov bias.
    Markov {
        /// Sensor index.
        sensor: usize,
        /// Stationary 1σ, unit.
        sigma: f64,
        /// Correlation time, s.
        tau_s: f64,
    },
    /// A bias random walk of coefficient `q` (unit/√s).
    Walk {
        /// Sensor index.
        sensor: usize,
        /// Coefficient, unit/√s.
        q: f64,
    },
    /// White noise of density `density` (rad/√s or m/s/√s).
    White {
        /// Sensor index.
        sensor: usize,
        /// Density.
        density: f64,
    },
}

impl Source {
    /// Whether the column is random (reported as a 1σ) rather than deterministic (a mean).
    pub fn is_random(&self) -> bool {
        matches!(
            self,
            Source::TurnOn { .. }
                | Source::Markov { .. }
                | Source::Walk { .. }
                | Source::White { .. }
        )
    }
}

/// The statistics of one column (a mean for a deterministic source, a 1σ for a random one),
/// per quantity in the order of [`crate::nav::errors::QUANTITIES`], over the model's grid points
/// and the end.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ColumnStats {
    /// The largest |value| over the run.
    pub max_abs: [f64; N_QUANTITIES],
    /// The value at the instant asked for (signed for a mean).
    pub at: [f64; N_QUANTITIES],
    /// The value at the end.
    pub last: [f64; N_QUANTITIES],
}

impl ColumnStats {
    fn record(&mut self, v: &[f64; N_QUANTITIES]) {
        for (m, x) in self.max_abs.iter_mut().zip(v) {
            if x.abs() > *m || x.is_nan() {
                *m = x.abs();
            }
        }
        self.last = *v;
    }
}

/// What [`SourcePredictor::finish`] returns: each column's statistics (order of the sources
/// given), and the totals' (the sum of the deterministic columns' means, the root-sum-square
/// of the random columns' 1σ).
#[derive(Clone, Debug, PartialEq)]
pub struct SourcePrediction {
    /// Per source.
    pub columns: Vec<ColumnStats>,
    /// The sum of the means.
    pub total_mean: ColumnStats,
    /// The root-sum-square of the 1σ.
    pub total_sigma: ColumnStats,
}

/// The random part of a column: its covariance and what the step has accumulated.
#[derive(Clone, Debug)]
struct RandomColumn {
    /// Covariance of x, of x with the bias state, of the bias state.
    xx: StateMatrix,
    xr: StateVector,
    rr: f64,
    /// Decay of the bias state per interval, noise variance per interval.
    decay_dt: f64,
    noise_dt: f64,
    tau_s: Option<f64>,
    /// Drive column (per unit bias) of the step, its decay since the step began, the
    /// step's noise covariance of the [φ; δv] rows, their covariance with the state's noise,
    /// the variance of that noise.
    gamma: SVector<f64, 6>,
    weight: f64,
    w: SMatrix<f64, 6, 6>,
    noise_xr: SVector<f64, 6>,
    noise_rr: f64,
}

impl RandomColumn {
    fn new(var0: f64, decay_dt: f64, noise_dt: f64, tau_s: Option<f64>) -> Self {
        Self {
            xx: StateMatrix::zeros(),
            xr: StateVector::zeros(),
            rr: var0,
            decay_dt,
            noise_dt,
            tau_s,
            gamma: SVector::zeros(),
            weight: 1.0,
            w: SMatrix::zeros(),
            noise_xr: SVector::zeros(),
            noise_rr: 0.0,
        }
    }

    fn reset(&mut self) {
        self.gamma.fill(0.0);
        self.weight = 1.0;
        self.w.fill(0.0);
        self.noise_xr.fill(0.0);
        self.noise_rr = 0.0;
    }

    /// P ← A P Aᵀ + Q over the step, as `Predictor::propagate_covariance` with one state.
    fn propagated(
        &self,
        phi: &StateMatrix,
        mean6: &SMatrix<f64, N_STATES, 6>,
        h: f64,
        vertical: VerticalChannel,
    ) -> (StateMatrix, StateVector, f64) {
        let b = mean6 * self.gamma;
        let c = phi * self.xr;
        let b_rr = b * self.rr;
        let mut xx = phi * self.xx * phi.transpose()
            + c * b.transpose()
            + b * c.transpose()
            + b_rr * b.transpose()
            + mean6 * self.w * mean6.transpose();
        let mut xr = c + b_rr;
        let mut rr = self.rr;
        if let Some(tau) = self.tau_s {
            let d = crate::model::math::exp(-h / tau);
            xr *= d;
            rr *= d * d;
        }
        rr += self.noise_rr;
        xr += mean6 * self.noise_xr;
        xx = (xx + xx.transpose()) * 0.5;
        for i in 0..N_STATES {
            if held(i, vertical) {
                xx.row_mut(i).fill(0.0);
                xx.column_mut(i).fill(0.0);
                xr[i] = 0.0;
            }
        }
        (xx, xr, rr)
    }
}

/// The model of one scenario with its drive split into [`Source`] columns, stepped along a
/// truth stream interval by interval (see the module documentation).
#[derive(Clone, Debug)]
pub struct SourcePredictor {
    sources: Vec<Source>,
    vertical: VerticalChannel,
    dt: f64,
    grid: u32,
    /// The sensors with the scenario's deterministic errors, on the true table.
    imu: TurntableImu,
    computer: Option<NavComputer>,
    /// Whether the physical-mode computer errs about its table (see
    /// [`super::predictor::misjudges_table`]).
    geometry_error: bool,
    /// Index of the [`Source::Table`] column, if any: it carries the reporting offset.
    table: Option<usize>,
    /// Scale factors of the six sensors (for [`Source::SensorProducts`]).
    scale: [f64; 6],
    /// Mean state of every column at the last grid point (zero for random columns).
    x: Vec<StateVector>,
    /// The step's deterministic drive of every column.
    u: Vec<SVector<f64, 6>>,
    random: Vec<Option<RandomColumn>>,
    intervals: u32,
    dv_n: Vector3<f64>,
    step_start: TruthState,
    now: TruthState,
    c_b_n_prev: Matrix3<f64>,
    /// The instant of [`ColumnStats::at`], s, and whether it has been recorded.
    at_s: f64,
    at_done: bool,
    stats: Vec<ColumnStats>,
    total_mean: ColumnStats,
    total_sigma: ColumnStats,
    /// The [`Source::Table`] column's mean at the latest point of the statistics, until
    /// [`SourcePredictor::take_table_point`] takes it.
    table_point: Option<[f64; N_QUANTITIES]>,
}

impl SourcePredictor {
    /// The model of `cfg` with one column per source, from the true state `start`; `at_s`
    /// is the instant of [`ColumnStats::at`] (clamped to the run; the end if past it).
    pub fn new(cfg: &SimConfig, start: &TruthState, sources: &[Source], at_s: f64) -> Self {
        let dt = cfg.dt_s();
        let imu = TurntableImu::new(&cfg.turntable, &cfg.imu.errors.deterministic(), dt, 0);
        let computer = match cfg.nav.mode {
            FidelityMode::Equivalent => None,
            FidelityMode::Physical => Some(NavComputer::for_table(&cfg.turntable)),
        };
        let table = &cfg.turntable;
        let geometry_error = computer.is_some() && misjudges_table(table);
        let vertical = cfg.nav.vertical;
        let e = &cfg.imu.errors;
        let scale: [f64; 6] = core::array::from_fn(|k| {
            if k < 3 {
                e.gyro[k].scale_factor
            } else {
                e.accel[k - 3].scale_factor
            }
        });
        let mut x = vec![StateVector::zeros(); sources.len()];
        let random = sources
            .iter()
            .map(|s| match *s {
                Source::TurnOn { sigma, .. } => {
                    Some(RandomColumn::new(sigma * sigma, 1.0, 0.0, None))
                }
                Source::Markov { sigma, tau_s, .. } => {
                    let phi = crate::model::math::exp(-dt / tau_s);
                    Some(RandomColumn::new(
                        sigma * sigma,
                        phi,
                        sigma * sigma * (1.0 - phi * phi).max(0.0),
                        Some(tau_s),
                    ))
                }
                Source::Walk { q, .. } => Some(RandomColumn::new(0.0, 1.0, q * q * dt, None)),
                Source::White { .. } => Some(RandomColumn::new(0.0, 1.0, 0.0, None)),
                _ => None,
            })
            .collect();
        let table_col = sources.iter().position(|s| *s == Source::Table);
        let mut pr = Self {
            sources: sources.to_vec(),
            vertical,
            dt,
            grid: crate::model::math::floor(GRID_S / dt + 0.5).max(1.0) as u32,
            imu,
            computer,
            geometry_error,
            table: table_col,
            scale,
            x: Vec::new(),
            u: vec![SVector::zeros(); sources.len()],
            random,
            intervals: 0,
            dv_n: Vector3::zeros(),
            step_start: *start,
            now: *start,
            c_b_n_prev: start.euler.to_c_b_n().matrix(),
            at_s,
            at_done: false,
            stats: vec![ColumnStats::default(); sources.len()],
            total_mean: ColumnStats::default(),
            total_sigma: ColumnStats::default(),
            table_point: None,
        };
        for (j, s) in sources.iter().enumerate() {
            if let Source::Initial(ie) = s {
                x[j] = initial_state(ie, start, vertical);
            }
        }
        if let Some(j) = table_col {
            if cfg.nav.init == Initialisation::Body {
                // As `Predictor::new`: the `body` start puts the geometric reporting offset
                // into the navigated frame at t = 0.
                let off = pr.offset(start);
                for k in 0..3 {
                    x[j][k] -= off[k];
                }
            }
        }
        pr.x = x;
        let xs = pr.x.clone();
        let rs: Vec<Option<StateMatrix>> =
            pr.random.iter().map(|r| r.as_ref().map(|r| r.xx)).collect();
        pr.report(&xs, &rs, start, false);
        if at_s <= 0.5 * dt {
            pr.report(&xs, &rs, start, true);
        }
        pr
    }

    /// The geometric reporting offset in n at `truth` (zero when the computer knows its table).
    fn offset(&self, truth: &TruthState) -> Vector3<f64> {
        match &self.computer {
            Some(c) if self.geometry_error => reporting_offset(&self.imu, c, truth),
            _ => Vector3::zeros(),
        }
    }

    /// Advances by one truth interval.
    pub fn step(&mut self, iv: &TruthInterval) {
        let drive = self.imu.equivalent_errors(iv);
        // The equivalent mode's table drive, split by axis (zero in the physical mode).
        let mut rate = [Vector3::zeros(); 2];
        let (sg, sa, table_th, table_v) = match &self.computer {
            None => {
                rate = [
                    (drive.table_b - drive.table_outer_b).raw(),
                    drive.table_outer_b.raw(),
                ];
                (
                    drive.sensor_to_b,
                    drive.accel_to_b,
                    drive.table_b.raw(),
                    Vector3::zeros(),
                )
            }
            Some(comp) => {
                let theta = self.imu.encoder_angle(iv.end.t - 0.5 * self.dt);
                let c = drive.c_mean_g_b.matrix();
                let map = c * comp.error_map(theta);
                let amap = c * comp.accel_error_map(theta);
                let (mut th, mut v) = (Vector3::zeros(), Vector3::zeros());
                if self.geometry_error && self.table.is_some() {
                    let (raw, dth_g, dv_g) = self.imu.ideal_sense(iv);
                    let (dth, dv) = comp.increments(&raw);
                    th = c * (dth - dth_g).raw();
                    v = c * (dv - dv_g).raw();
                }
                (map, amap, th, v)
            }
        };
        let c_end = iv.end.euler.to_c_b_n().matrix();
        let c = (self.c_b_n_prev + c_end) * 0.5;
        self.c_b_n_prev = c_end;
        let cs = c * sg;
        let ca = c * sa;
        self.dv_n += c * iv.delta_v_b.raw();
        let dt = self.dt;
        // The drive in n of an error `e` of sensor `k` (rad or m/s over the interval).
        let sensor_drive = |k: usize, e: f64, u: &mut SVector<f64, 6>| {
            if k < 3 {
                let g = cs.column(k) * e;
                for r in 0..3 {
                    u[r] -= g[r];
                }
            } else {
                let g = ca.column(k - 3) * e;
                for r in 0..3 {
                    u[3 + r] += g[r];
                }
            }
        };
        for (j, s) in self.sources.iter().enumerate() {
            let u = &mut self.u[j];
            match *s {
                Source::Bias { sensor, value } => sensor_drive(sensor, value * dt, u),
                Source::ScaleFactor { sensor, value } => {
                    sensor_drive(sensor, value * drive.nominal[sensor], u)
                }
                Source::Misalignment { sensor } => {
                    sensor_drive(sensor, drive.along[sensor] - drive.nominal[sensor], u)
                }
                Source::SensorProducts => {
                    for k in 0..6 {
                        let e = self.scale[k] * (drive.along[k] - drive.nominal[k]);
                        if e != 0.0 {
                            sensor_drive(k, e, u);
                        }
                    }
                }
                Source::Table => {
                    let th = c * table_th;
                    let v = c * table_v;
                    for r in 0..3 {
                        u[r] -= th[r];
                        u[3 + r] += v[r];
                    }
                }
                Source::RateError { outer } => {
                    let th = c * rate[usize::from(outer)];
                    for r in 0..3 {
                        u[r] -= th[r];
                    }
                }
                Source::Initial(_) => {}
                Source::TurnOn { sensor, .. }
                | Source::Markov { sensor, .. }
                | Source::Walk { sensor, .. } => {
                    let Some(rc) = self.random[j].as_mut() else {
                        continue;
                    };
                    // As `Predictor::step`: the state's drive per unit bias, ±C_b^n S e_k dt,
                    // and the effect of the noise it receives inside the step.
                    let (row, sign, col) = if sensor < 3 {
                        (0, -1.0, cs.column(sensor).into_owned())
                    } else {
                        (3, 1.0, ca.column(sensor - 3).into_owned())
                    };
                    let g: Vector3<f64> = col * (sign * dt);
                    let mut gamma = rc.gamma.fixed_rows_mut::<3>(row);
                    gamma += g * rc.weight;
                    rc.weight *= rc.decay_dt;
                    if rc.noise_dt != 0.0 {
                        let vn = rc.noise_rr;
                        let cc: Vector3<f64> = rc.noise_xr.fixed_rows::<3>(row).into_owned();
                        let mut w = rc.w.fixed_view_mut::<3, 3>(row, row);
                        w += g * cc.transpose() + cc * g.transpose() + g * g.transpose() * vn;
                        rc.noise_xr
                            .fixed_rows_mut::<3>(row)
                            .copy_from(&((cc + g * vn) * rc.decay_dt));
                        rc.noise_rr = rc.decay_dt * rc.decay_dt * vn + rc.noise_dt;
                    }
                }
                Source::White { sensor, density } => {
                    let Some(rc) = self.random[j].as_mut() else {
                        continue;
                    };
                    let (row, col) = if sensor < 3 {
                        (0, cs.column(sensor).into_owned())
                    } else {
                        (3, ca.column(sensor - 3).into_owned())
                    };
                    let mut w = rc.w.fixed_view_mut::<3, 3>(row, row);
                    w += col * col.transpose() * (density * density * dt);
                }
            }
        }
        self.intervals += 1;
        self.now = iv.end;
        if !self.at_done && iv.end.t >= self.at_s - 0.5 * dt {
            let (xs, rs) = self.propagated();
            let ps: Vec<Option<StateMatrix>> = rs.iter().map(|r| r.map(|r| r.0)).collect();
            let now = self.now;
            self.report(&xs, &ps, &now, true);
        }
        if self.intervals >= self.grid {
            self.close_step();
        }
    }

    /// Every column propagated from the last grid point over the accumulated intervals.
    #[allow(clippy::type_complexity)]
    fn propagated(
        &self,
    ) -> (
        Vec<StateVector>,
        Vec<Option<(StateMatrix, StateVector, f64)>>,
    ) {
        if self.intervals == 0 {
            return (
                self.x.clone(),
                self.random
                    .iter()
                    .map(|r| r.as_ref().map(|r| (r.xx, r.xr, r.rr)))
                    .collect(),
            );
        }
        let h = self.intervals as f64 * self.dt;
        let op = operating_point(&self.step_start, &self.now, &self.dv_n, h);
        let f: StateMatrix = system_matrix(&op, self.vertical);
        let (phi, mean) = transition(&f, h);
        // As `Predictor`: no drive into a held vertical velocity.
        let mean6 = drive_map(&mean, self.vertical);
        let xs = self
            .x
            .iter()
            .zip(&self.u)
            .map(|(x, u)| {
                let mut x = phi * x + mean6 * u;
                for i in 0..N_STATES {
                    if held(i, self.vertical) {
                        x[i] = 0.0;
                    }
                }
                x
            })
            .collect();
        let rs = self
            .random
            .iter()
            .map(|r| {
                r.as_ref()
                    .map(|r| r.propagated(&phi, &mean6, h, self.vertical))
            })
            .collect();
        (xs, rs)
    }

    /// Closes the current step at a grid point (or at the end).
    fn close_step(&mut self) {
        let (xs, rs) = self.propagated();
        for (rc, p) in self.random.iter_mut().zip(&rs) {
            if let (Some(rc), Some((xx, xr, rr))) = (rc.as_mut(), p) {
                rc.xx = *xx;
                rc.xr = *xr;
                rc.rr = *rr;
                rc.reset();
            }
        }
        for u in self.u.iter_mut() {
            u.fill(0.0);
        }
        self.x = xs.clone();
        self.intervals = 0;
        self.dv_n.fill(0.0);
        self.step_start = self.now;
        let ps: Vec<Option<StateMatrix>> = rs.iter().map(|r| r.map(|r| r.0)).collect();
        let now = self.now;
        self.report(&xs, &ps, &now, false);
    }

    /// Reports every column and the totals at `truth`: into the statistics over the run, or
    /// (`at`) as the values at the instant asked for.
    fn report(
        &mut self,
        xs: &[StateVector],
        ps: &[Option<StateMatrix>],
        truth: &TruthState,
        at: bool,
    ) {
        let j: Report = report_matrix(truth);
        let off = self.table.map(|_| self.offset(truth));
        let mut sum = StateVector::zeros();
        let mut var_total = [0.0; N_QUANTITIES];
        let mut any_mean = false;
        for (k, s) in self.sources.iter().enumerate() {
            let v = if let Some(p) = &ps[k] {
                let mut sigma = [0.0; N_QUANTITIES];
                for (i, sg) in sigma.iter_mut().enumerate() {
                    let row = j.row(i);
                    let var = (row * p * row.transpose())[(0, 0)].max(0.0);
                    if i != 8 {
                        var_total[i] += var;
                    }
                    *sg = sqrt(var);
                }
                sigma[8] = sqrt(sigma[5] * sigma[5] + sigma[6] * sigma[6]);
                sigma
            } else {
                let mut x = xs[k];
                if *s == Source::Table {
                    if let Some(o) = off {
                        for r in 0..3 {
                            x[r] += o[r];
                        }
                    }
                }
                sum += x;
                any_mean = true;
                mean_of(&j, &x)
            };
            let st = &mut self.stats[k];
            if at {
                st.at = v;
            } else {
                st.record(&v);
                if self.table == Some(k) {
                    self.table_point = Some(v);
                }
            }
        }
        let total = if any_mean {
            mean_of(&j, &sum)
        } else {
            [0.0; N_QUANTITIES]
        };
        let mut sigma = var_total.map(sqrt);
        sigma[8] = sqrt(var_total[5] + var_total[6]);
        if at {
            self.total_mean.at = total;
            self.total_sigma.at = sigma;
            self.at_done = true;
        } else {
            self.total_mean.record(&total);
            self.total_sigma.record(&sigma);
        }
    }

    /// The statistics of every column and of the totals; closes the last step.
    pub fn finish(&mut self) -> SourcePrediction {
        if self.intervals > 0 {
            self.close_step();
        }
        if !self.at_done {
            // `at` at or past the end: the end.
            for s in self.stats.iter_mut() {
                s.at = s.last;
            }
            self.total_mean.at = self.total_mean.last;
            self.total_sigma.at = self.total_sigma.last;
            self.at_done = true;
        }
        SourcePrediction {
            columns: self.stats.clone(),
            total_mean: self.total_mean,
            total_sigma: self.total_sigma,
        }
    }

    /// The mean of the [`Source::Table`] column at the point of the statistics reported
    /// since the last call, if one was (one at most: at the start, after a [`Self::step`]
    /// that closed a grid step, or in [`Self::finish`]); `None` without a Table column. The
    /// budget takes each point as it comes, to subtract the geometry angles' own passes
    /// from it in lockstep (`sins_core::budget`), keeping nothing per point.
    pub fn take_table_point(&mut self) -> Option<[f64; N_QUANTITIES]> {
        self.table_point.take()
    }
}

/// The reported mean of state `x` through `j` (horiz from north and east).
fn mean_of(j: &Report, x: &StateVector) -> [f64; N_QUANTITIES] {
    let mut m: [f64; N_QUANTITIES] = (j * x).into();
    m[8] = sqrt(m[5] * m[5] + m[6] * m[6]);
    m
}
