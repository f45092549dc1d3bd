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

use super::model::{held, StateMatrix, N_STATES};
use super::predictor::{
    initial_state, mean_of, report_matrix, BiasStep, Report, StateVector, Stepper,
};
use crate::model::math::sqrt;
use crate::nav::errors::N_QUANTITIES;
use crate::nav::{InitialErrors, Initialisation};
use crate::sim::SimConfig;
use crate::truth::{TruthInterval, TruthState};
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{SMatrix, SVector, Vector3};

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
    /// The step's noise covariance of the [φ; δv] rows.
    w: SMatrix<f64, 6, 6>,
    /// The bias state's part of the step (unused by a white noise).
    bias: BiasStep,
}

impl RandomColumn {
    /// P ← A P Aᵀ + Q over the step, as `Predictor::propagate_covariance` with one state.
    fn propagated(
        &self,
        phi: &StateMatrix,
        mean6: &SMatrix<f64, N_STATES, 6>,
        h: f64,
        st: &Stepper,
    ) -> (StateMatrix, StateVector, f64) {
        let b = mean6 * self.bias.gamma;
        let c = phi * self.xr;
        let b_rr = b * self.rr;
        let mut xx = phi * self.xx * phi.transpose()
            + c * b.transpose()
            + b * c.transpose()
            + b_rr * b.transpose()
            + mean6 * self.w * mean6.transpose();
        let mut xr = c + b_rr;
        let mut rr = self.rr;
        if let Some(tau) = self.bias.tau_s {
            let d = crate::model::math::exp(-h / tau);
            xr *= d;
            rr *= d * d;
        }
        rr += self.bias.noise_rr;
        xr += mean6 * self.bias.noise_xr;
        xx = (xx + xx.transpose()) * 0.5;
        for i in 0..N_STATES {
            if held(i, st.vertical) {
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
    st: Stepper,
    /// Index of the [`Source::Table`] column, if any: it carries the reporting offset.
    table: Option<usize>,
    /// Scale factors of the six sensors (for [`Source::SensorProducts`]).
    scale: [f64; 6],
    /// Mean state of every column at the last grid point (zero for random columns).
    x: Vec<StateVector>,
    /// The step's deterministic drive of every column.
    u: Vec<SVector<f64, 6>>,
    random: Vec<Option<RandomColumn>>,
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
        let st = Stepper::new(cfg, start);
        let dt = st.dt;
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
            .map(|s| {
                BiasStep::of(s, dt).map(|(rr, bias)| RandomColumn {
                    xx: StateMatrix::zeros(),
                    xr: StateVector::zeros(),
                    rr,
                    w: SMatrix::zeros(),
                    bias,
                })
            })
            .collect();
        let table_col = sources.iter().position(|s| *s == Source::Table);
        let mut pr = Self {
            sources: sources.to_vec(),
            st,
            table: table_col,
            scale,
            x: Vec::new(),
            u: vec![SVector::zeros(); sources.len()],
            random,
            at_s,
            at_done: false,
            stats: vec![ColumnStats::default(); sources.len()],
            total_mean: ColumnStats::default(),
            total_sigma: ColumnStats::default(),
            table_point: None,
        };
        for (j, s) in sources.iter().enumerate() {
            if let Source::Initial(ie) = s {
                x[j] = initial_state(ie, start, pr.st.vertical);
            }
        }
        if let Some(j) = table_col {
            if cfg.nav.init == Initialisation::Body {
                // As `Predictor::new`: the `body` start puts the geometric reporting offset
                // into the navigated frame at t = 0.
                let off = pr.st.reporting_offset_n(start);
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

    /// Advances by one truth interval.
    pub fn step(&mut self, iv: &TruthInterval) {
        let (drive, c) = self.st.begin(iv);
        // The equivalent mode's table drive, split by axis (zero in the physical mode).
        let mut rate = [Vector3::zeros(); 2];
        let physical = self.st.physical(iv, &drive, self.table.is_some());
        let (sg, sa, table_th, table_v) = physical.unwrap_or_else(|| {
            rate = [
                (drive.table_b - drive.table_outer_b).raw(),
                drive.table_outer_b.raw(),
            ];
            let table = drive.table_b.raw();
            (drive.sensor_to_b, drive.accel_to_b, table, Vector3::zeros())
        });
        let cs = c * sg;
        let ca = c * sa;
        let dt = self.st.dt;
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
                    rc.bias.interval(row, col * (sign * dt), &mut rc.w);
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
        let closes = self.st.end(iv);
        if !self.at_done && iv.end.t >= self.at_s - 0.5 * dt {
            let (xs, rs) = self.propagated();
            let ps: Vec<Option<StateMatrix>> = rs.iter().map(|r| r.map(|r| r.0)).collect();
            let now = self.st.now;
            self.report(&xs, &ps, &now, true);
        }
        if closes {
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
        if self.st.intervals == 0 {
            return (
                self.x.clone(),
                self.random
                    .iter()
                    .map(|r| r.as_ref().map(|r| (r.xx, r.xr, r.rr)))
                    .collect(),
            );
        }
        let (h, phi, mean6) = self.st.transition();
        let xs = self
            .x
            .iter()
            .zip(&self.u)
            .map(|(x, u)| {
                let mut x = phi * x + mean6 * u;
                for i in 0..N_STATES {
                    if held(i, self.st.vertical) {
                        x[i] = 0.0;
                    }
                }
                x
            })
            .collect();
        let rs = self
            .random
            .iter()
            .map(|r| r.as_ref().map(|r| r.propagated(&phi, &mean6, h, &self.st)))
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
                rc.w.fill(0.0);
                rc.bias.reset();
            }
        }
        for u in self.u.iter_mut() {
            u.fill(0.0);
        }
        self.x = xs.clone();
        self.st.close();
        let ps: Vec<Option<StateMatrix>> = rs.iter().map(|r| r.map(|r| r.0)).collect();
        let now = self.st.now;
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
        let off = self.table.map(|_| self.st.reporting_offset_n(truth));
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
        if self.st.intervals > 0 {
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
