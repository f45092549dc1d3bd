//! The self-alignment stage of a run (`nav.init = "self-align"`, issue #24): the vehicle
//! stands at its start point for `alignment.duration_s` while the computer aligns itself from
//! its own sensors, then navigates from what it found.
//!
//! The stage uses the run's own objects: one [`TurntableImu`] (its sensors, their turn-on
//! draws and noise streams: the alignment consumes the first samples of the run's streams,
//! there is no second stream), the run's encoders and the geometry the computer assumes. It
//! streams: nothing of the alignment's samples is kept, so memory does not grow with its
//! duration. Model, matrices and the hand-over: `docs/alignment.md` §9-10.
//!
//! Clock: the alignment's own time runs from 0 to its duration, and the run's error histories
//! start at t = 0 at the hand-over. The table does what `alignment.table` says meanwhile, on
//! its own clock from 0; at the hand-over it returns to its zero and starts the navigation's
//! scheme from its beginning, as a run started from truth does. The computer carries its
//! navigated frame across that return as its gyros would, and re-reads the body attitude
//! through the encoders and the assumed geometry at the new angle ([`return_home`]).

use crate::model::attitude::{angle_diff, Euler};
use crate::model::frames::{Frame, Rot, B, G, N};
use crate::nav::align::{
    coarse_closed_form_n, AlignError, AlignOutcome, AlignRecord, AlignSample, AlignTable, Aligner,
    CoarseMethod, SelfAlignment, SensorAxes, Stage,
};
use crate::nav::navcomputer::NavComputer;
use crate::nav::FidelityMode;
use crate::sensors::imu::TurntableImu;
use crate::sim::SimConfig;
use crate::table::turntable::{Schedule, TurntableConfig};
use crate::truth::trajectory::Trajectory;
use crate::truth::{TruthGenerator, TruthInterval};
use nalgebra::{Matrix3, Vector3};

/// The bias estimates a navigation subtracts, (ε̂ rad/s, ∇̂ m/s²) along the sensors' axes
/// (g's in the physical mode).
pub(crate) type Compensation = (Vector3<f64>, Vector3<f64>);

/// The navigation's start after a self-alignment.
pub(crate) struct Handover {
    /// The run's IMU, its streams where the alignment left them, on the navigation's table.
    pub imu: TurntableImu,
    /// The aligned body attitude.
    pub c_b_n: Rot<B, N>,
    /// The bias estimates the navigation subtracts (`feedback = "attitude-and-biases"`), in
    /// the navigated frame, rad/s and m/s².
    pub compensation: Option<Compensation>,
    /// The report.
    pub outcome: AlignOutcome,
}

/// The table configuration of the alignment: the run's, with the table still or turning
/// continuously when `alignment.table` says so (a single-axis table; the scenario refuses
/// those words for a dual-axis one).
fn alignment_table(cfg: &SimConfig, a: &SelfAlignment) -> TurntableConfig {
    let mut t = cfg.turntable.clone();
    let schedule = match a.table {
        AlignTable::Scheme => return t,
        AlignTable::Still => Schedule::None,
        AlignTable::Continuous => Schedule::Continuous {
            rate_rps: a.rate_rps,
        },
    };
    t.schedule = schedule;
    t.scheme = None;
    t.max_accel_rps2 = f64::INFINITY;
    t
}

/// The true attitude C_b^n of a truth state.
fn c_b_n_of(truth: &crate::truth::TruthState) -> Matrix3<f64> {
    truth.euler.to_c_b_n().matrix()
}

/// φ of `computed` against `truth` (C_n^{n′} = I − [φ×]): E = computed·truthᵀ,
/// φ = −vee((E − Eᵀ)/2), exact to O(|φ|³).
pub(crate) fn phi_between(computed: &Matrix3<f64>, truth: &Matrix3<f64>) -> [f64; 3] {
    let e = computed * truth.transpose();
    [
        -0.5 * (e[(2, 1)] - e[(1, 2)]),
        -0.5 * (e[(0, 2)] - e[(2, 0)]),
        -0.5 * (e[(1, 0)] - e[(0, 1)]),
    ]
}

/// The aligner of the frame `Sen` (bias states along the sensor axes `Est`) and the sums of
/// the sensors' errors (their means are the biases as the aligner sees them, where they are
/// known).
struct Stream<Sen: Frame, Est: Frame = Sen> {
    aligner: Aligner<Sen, Est>,
    sum_dth_err: Vector3<f64>,
    sum_dv_err: Vector3<f64>,
    ideal_known: bool,
}

/// Runs the alignment of `cfg` (whose `nav.init` is `self-align`) and hands over: `sink`
/// receives the 1 Hz history.
pub(crate) fn self_align(
    cfg: &SimConfig,
    sink: &mut dyn FnMut(&AlignSample),
) -> Result<Handover, AlignError> {
    let a = cfg.nav.alignment.unwrap_or_default();
    let dt = cfg.dt_s();
    let start = cfg.trajectory.start;
    let (lat, h) = (start.position.lat, start.position.height);
    let table = alignment_table(cfg, &a);
    let turns = !matches!(table.schedule, Schedule::None) || table.scheme.is_some();
    let coarse = CoarseMethod::for_motion(turns, false);
    // The vehicle stands at its start point: no segments, no speed.
    let still = Trajectory {
        start: crate::truth::trajectory::StartState {
            speed_mps: 0.0,
            ..start
        },
        segments: alloc::vec::Vec::new(),
    };
    let mut truth = TruthGenerator::new(&still, dt);
    let mut imu = TurntableImu::new(&table, &cfg.imu.errors, dt, cfg.seed);
    let mut comp = NavComputer::for_table(&table);
    comp.track_outer(imu.readings(0.0).outer_rad);
    comp.track_inner(imu.readings(0.0).inner_rad);
    let ((outcome, c_b_n, comp_s), c_hat_g_b_end) = match cfg.nav.mode {
        FidelityMode::Equivalent => {
            // The computer integrates body increments, but its sensors turn with the table:
            // the filter keeps each bias along its own sensor and maps it into b by where
            // that sensor points over each interval (the geometry the equivalent mode
            // carries the errors through), as a real system's filter does with its encoder.
            // A bias state fixed in b would meet a bias the table turns, which no constant
            // state fits.
            let mut s = Stream::<B, G> {
                aligner: Aligner::new(&a.config, coarse, dt, lat, h)?,
                sum_dth_err: Vector3::zeros(),
                sum_dv_err: Vector3::zeros(),
                ideal_known: true,
            };
            let n = s.aligner.samples_needed();
            let mut axes_n = (Matrix3::identity(), Matrix3::identity());
            for _ in 0..n {
                let iv = *truth.advance();
                let inc = imu.equivalent_body_increments_on_axes(&iv);
                s.sum_dth_err += inc.gyro_errors;
                s.sum_dv_err += inc.accel_errors;
                let (gyro, accel) = (inc.gyro_axes_b, inc.accel_axes_b);
                let (dth, dv) = (inc.dtheta_b, inc.dv_b);
                let c_b_n = c_b_n_of(&iv.end);
                axes_n = (c_b_n * gyro, c_b_n * accel);
                let tr = Truths {
                    c_s_n: c_b_n,
                    c_b_n,
                    axes_n,
                };
                let axes = SensorAxes { gyro, accel };
                let mut out = recorder(&tr, &|c| c, sink);
                s.aligner.push_on_table(&dth, &dv, &axes, &mut out)?;
            }
            let c_b_n = c_b_n_of(&truth.state());
            let tr = Truths {
                c_s_n: c_b_n,
                c_b_n,
                axes_n,
            };
            (finish(&s, &a, dt, lat, h, &tr, &|c| c)?, None)
        }
        FidelityMode::Physical => {
            let still_table = !turns;
            let mut s = Stream::<G> {
                aligner: Aligner::new(&a.config, coarse, dt, lat, h)?,
                sum_dth_err: Vector3::zeros(),
                sum_dv_err: Vector3::zeros(),
                ideal_known: still_table,
            };
            let n = s.aligner.samples_needed();
            for _ in 0..n {
                let iv: TruthInterval = *truth.advance();
                let raw = imu.sense(&iv);
                comp.track_outer(raw.encoder_outer[1]);
                comp.track_inner(raw.encoder[1]);
                let (dth, dv) = comp.increments(&raw);
                let c_g_b = imu.true_c_g_b(iv.end.t).matrix();
                if still_table {
                    // A still table: C_g^b is constant, so the ideal increments of g are
                    // those of b turned by it, exactly.
                    s.sum_dth_err += dth.raw() - c_g_b.transpose() * iv.delta_theta_b.raw();
                    s.sum_dv_err += dv.raw() - c_g_b.transpose() * iv.delta_v_b.raw();
                }
                let c_b_n = c_b_n_of(&iv.end);
                let tr = Truths::of_sensor_frame(c_b_n * c_g_b, c_b_n);
                let c_hat_g_b = comp.c_g_b(imu.readings(iv.end.t)).matrix();
                let body = move |c: Matrix3<f64>| c * c_hat_g_b.transpose();
                let mut out = recorder(&tr, &body, sink);
                s.aligner.push(&dth, &dv, &mut out)?;
            }
            let end = truth.state();
            let c_g_b = imu.true_c_g_b(end.t).matrix();
            let c_hat_g_b = comp.c_g_b(imu.readings(end.t)).matrix();
            let c_b_n = c_b_n_of(&end);
            let tr = Truths::of_sensor_frame(c_b_n * c_g_b, c_b_n);
            let body = move |c: Matrix3<f64>| c * c_hat_g_b.transpose();
            (finish(&s, &a, dt, lat, h, &tr, &body)?, Some(c_hat_g_b))
        }
    };
    let c_g_b_end = imu.true_c_g_b(truth.state().t).matrix();
    let imu = imu.on_table(&cfg.turntable, &cfg.imu.errors, dt);
    let (c_b_n, outcome) = match c_hat_g_b_end {
        None => (c_b_n, outcome),
        Some(c_hat_g_b) => {
            let c_g_n_end = c_b_n * c_hat_g_b;
            return_home(cfg, &imu, &c_g_n_end, &c_g_b_end, outcome)
        }
    };
    Ok(Handover {
        imu,
        c_b_n: Rot::from_matrix_unchecked(c_b_n),
        compensation: comp_s,
        outcome,
    })
}

/// The table's return to its zero at the hand-over (physical mode). A real computer keeps
/// integrating its gyros while the table drives home, so the error of its navigated frame g
/// is carried through the turn unchanged, while the body attitude it reports is re-read
/// through the encoders and the assumed geometry at the new angle. Here the return is
/// instantaneous and its gyros ideal (it lasts a few seconds; their errors over it are left
/// out): Ĉ_g^n at the new angle is the aligned Ĉ_g^n turned by the true rotation between
/// the two table angles, C_{g₁}^n = C_{g₀}^n·(C_{g₀}^b)ᵀ·C_{g₁}^b. Carrying the body attitude
/// instead would move the geometry error of the end angle into g, an error no real return
/// makes. On a table back at its zero (still, or whole turns) nothing changes.
///
/// Returns the body attitude the navigation starts from, Ĉ_g^n·Ĉ_b^g(θ̂(0)), and the report
/// with the body error and heading of that attitude.
fn return_home(
    cfg: &SimConfig,
    imu: &TurntableImu,
    c_g_n_end: &Matrix3<f64>,
    c_g_b_end: &Matrix3<f64>,
    mut outcome: AlignOutcome,
) -> (Matrix3<f64>, AlignOutcome) {
    let mut comp = NavComputer::for_table(&cfg.turntable);
    let reading = imu.readings(0.0);
    comp.track_outer(reading.outer_rad);
    comp.track_inner(reading.inner_rad);
    let c_g_n = c_g_n_end * c_g_b_end.transpose() * imu.true_c_g_b(0.0).matrix();
    let c_b_n = c_g_n * comp.c_g_b(reading).matrix().transpose();
    let truth = cfg.trajectory.start.attitude.to_c_b_n().matrix();
    outcome.last.body_phi_rad = phi_between(&c_b_n, &truth);
    let est = Euler::from_c_b_n(&Rot::from_matrix_unchecked(c_b_n));
    let tru = Euler::from_c_b_n(&Rot::from_matrix_unchecked(truth));
    outcome.heading_err_rad = angle_diff(est.heading, tru.heading);
    (c_b_n, outcome)
}

/// What turns the aligner's history records into [`AlignSample`]s for `sink`.
fn recorder<'a, Sen: Frame, Est: Frame>(
    truth: &'a Truths,
    body: &'a dyn Fn(Matrix3<f64>) -> Matrix3<f64>,
    sink: &'a mut dyn FnMut(&AlignSample),
) -> impl FnMut(&AlignRecord<Sen, Est>) + 'a {
    move |rec| sink(&sample_of(rec, truth, body))
}

/// The truth of an instant: C_s^n of the aligned frame, the body's C_b^n, and where the
/// gyros' and the accelerometers' axes point in n (column k: sensor k).
#[derive(Clone, Copy)]
struct Truths {
    c_s_n: Matrix3<f64>,
    c_b_n: Matrix3<f64>,
    axes_n: (Matrix3<f64>, Matrix3<f64>),
}

impl Truths {
    /// The truth when the aligned frame is the one the sensors sit in.
    fn of_sensor_frame(c_s_n: Matrix3<f64>, c_b_n: Matrix3<f64>) -> Self {
        Self {
            c_s_n,
            c_b_n,
            axes_n: (c_s_n, c_s_n),
        }
    }
}

fn sample_of<Sen: Frame, Est: Frame>(
    rec: &AlignRecord<Sen, Est>,
    truth: &Truths,
    body: &dyn Fn(Matrix3<f64>) -> Matrix3<f64>,
) -> AlignSample {
    let (phi, body_phi) = match rec.c_s_n {
        Some(c) => {
            let c = c.matrix();
            // The computer's body attitude is its aligned frame through the encoders and
            // the geometry it assumes; the true one is the truth's, so a geometry error
            // shows in `body_phi` and not in `phi`.
            (
                phi_between(&c, &truth.c_s_n),
                phi_between(&body(c), &truth.c_b_n),
            )
        }
        None => ([f64::NAN; 3], [f64::NAN; 3]),
    };
    AlignSample {
        t_s: rec.t_s,
        fine: rec.stage == Stage::Fine,
        phi_rad: phi,
        body_phi_rad: body_phi,
        sigma_rad: rec.phi_sigma,
        gyro_bias_estimate_rps: rec.gyro_bias_estimate.raw().into(),
        accel_bias_estimate_mps2: rec.accel_bias_estimate.raw().into(),
    }
}

/// The aligned state and the report at the end.
#[allow(clippy::too_many_arguments)]
fn finish<Sen: Frame, Est: Frame>(
    s: &Stream<Sen, Est>,
    a: &SelfAlignment,
    dt: f64,
    lat: f64,
    h: f64,
    truth: &Truths,
    body: &dyn Fn(Matrix3<f64>) -> Matrix3<f64>,
) -> Result<(AlignOutcome, Matrix3<f64>, Option<Compensation>), AlignError> {
    let r = s.aligner.finish()?;
    let c = r.c_s_n.matrix();
    let c_b_n = body(c);
    let n = s.aligner.samples_needed() as f64;
    let t = n * dt;
    let true_bias = s
        .ideal_known
        .then(|| ((s.sum_dth_err / t).into(), (s.sum_dv_err / t).into()));
    let still = s.ideal_known && a.table == AlignTable::Still;
    let closed_form_rad = true_bias
        .filter(|_| still)
        .map(|(e, d): ([f64; 3], [f64; 3])| {
            let eps_n = truth.axes_n.0 * Vector3::from(e);
            let nabla_n = truth.axes_n.1 * Vector3::from(d);
            coarse_closed_form_n(&eps_n, &nabla_n, lat, h).raw().into()
        });
    let last = AlignSample {
        t_s: t,
        fine: r.phi_sigma.is_some(),
        phi_rad: phi_between(&c, &truth.c_s_n),
        body_phi_rad: phi_between(&c_b_n, &truth.c_b_n),
        sigma_rad: r.phi_sigma,
        gyro_bias_estimate_rps: r.gyro_bias_estimate.raw().into(),
        accel_bias_estimate_mps2: r.accel_bias_estimate.raw().into(),
    };
    let est = Euler::from_c_b_n(&Rot::from_matrix_unchecked(c_b_n));
    let tru = Euler::from_c_b_n(&Rot::from_matrix_unchecked(truth.c_b_n));
    let outcome = AlignOutcome {
        duration_s: t,
        last,
        gyro_bias_sigma_rps: r.gyro_bias_sigma,
        accel_bias_sigma_mps2: r.accel_bias_sigma,
        true_bias,
        closed_form_rad,
        heading_err_rad: angle_diff(est.heading, tru.heading),
    };
    let comp = r
        .compensate_biases
        .then(|| (r.gyro_bias_estimate.raw(), r.accel_bias_estimate.raw()));
    Ok((outcome, c_b_n, comp))
}

/// The alignment of `cfg` alone (`sinsrot align`): `sink` receives the 1 Hz history, and the
/// result is the state handed over. A `cfg` without `nav.init = "self-align"` is aligned
/// with the default settings.
pub fn align(
    cfg: &SimConfig,
    sink: &mut dyn FnMut(&AlignSample),
) -> Result<AlignOutcome, AlignError> {
    self_align(cfg, sink).map(|h| h.outcome)
}
