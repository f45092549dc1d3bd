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
use crate::model::frames::{Frame, Rot, Vec3, B, G, N};
use crate::nav::align::{
    coarse_closed_form, AlignError, AlignOutcome, AlignRecord, AlignSample, AlignTable, Aligner,
    CoarseMethod, SelfAlignment, Stage,
};
use crate::nav::navcomputer::NavComputer;
use crate::nav::FidelityMode;
use crate::sensors::imu::TurntableImu;
use crate::sim::SimConfig;
use crate::table::turntable::{Schedule, TurntableConfig};
use crate::truth::trajectory::Trajectory;
use crate::truth::{TruthGenerator, TruthInterval};
use nalgebra::{Matrix3, Vector3};

/// The bias estimates a navigation subtracts, (ε̂ rad/s, ∇̂ m/s²) in the navigated frame.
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

/// The aligner of the frame `Sen` and the sums of its increments' errors (their means are
/// the biases as the aligner sees them, where the ideal increments are known).
struct Stream<Sen: Frame> {
    aligner: Aligner<Sen>,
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
            let mut s = Stream::<B> {
                aligner: Aligner::new(&a.config, coarse, dt, lat, h)?,
                sum_dth_err: Vector3::zeros(),
                sum_dv_err: Vector3::zeros(),
                ideal_known: true,
            };
            let n = s.aligner.samples_needed();
            for _ in 0..n {
                let iv = *truth.advance();
                let (dth, dv) = imu.equivalent_body_increments(&iv);
                s.sum_dth_err += dth.raw() - iv.delta_theta_b.raw();
                s.sum_dv_err += dv.raw() - iv.delta_v_b.raw();
                let c_b_n = c_b_n_of(&iv.end);
                let tr = Truths {
                    c_s_n: c_b_n,
                    c_b_n,
                };
                push(&mut s.aligner, &dth, &dv, &tr, &|c| c, sink)?;
            }
            let c_b_n = c_b_n_of(&truth.state());
            let tr = Truths {
                c_s_n: c_b_n,
                c_b_n,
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
                let tr = Truths {
                    c_s_n: c_b_n * c_g_b,
                    c_b_n,
                };
                let c_hat_g_b = comp.c_g_b(imu.readings(iv.end.t)).matrix();
                let body = move |c: Matrix3<f64>| c * c_hat_g_b.transpose();
                push(&mut s.aligner, &dth, &dv, &tr, &body, sink)?;
            }
            let end = truth.state();
            let c_g_b = imu.true_c_g_b(end.t).matrix();
            let c_hat_g_b = comp.c_g_b(imu.readings(end.t)).matrix();
            let c_b_n = c_b_n_of(&end);
            let tr = Truths {
                c_s_n: c_b_n * c_g_b,
                c_b_n,
            };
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

/// Pushes one interval and turns a history record into an [`AlignSample`].
#[allow(clippy::too_many_arguments)]
fn push<Sen: Frame>(
    aligner: &mut Aligner<Sen>,
    dth: &Vec3<Sen>,
    dv: &Vec3<Sen>,
    truth: &Truths,
    body: &dyn Fn(Matrix3<f64>) -> Matrix3<f64>,
    sink: &mut dyn FnMut(&AlignSample),
) -> Result<(), AlignError> {
    let mut out = |rec: &AlignRecord<Sen>| sink(&sample_of(rec, truth, body));
    aligner.push(dth, dv, &mut out)
}

/// The truth of an instant: C_s^n of the aligned frame and the body's C_b^n.
#[derive(Clone, Copy)]
struct Truths {
    c_s_n: Matrix3<f64>,
    c_b_n: Matrix3<f64>,
}

fn sample_of<Sen: Frame>(
    rec: &AlignRecord<Sen>,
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
fn finish<Sen: Frame>(
    s: &Stream<Sen>,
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
            let cs = Rot::<Sen, N>::from_matrix_unchecked(truth.c_s_n);
            let p = coarse_closed_form(
                &cs,
                &Vec3::from_raw(Vector3::from(e)),
                &Vec3::from_raw(Vector3::from(d)),
                lat,
                h,
            );
            p.raw().into()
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
