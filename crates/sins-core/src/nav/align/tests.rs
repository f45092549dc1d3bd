//! Tests derived from theory. Sensor increments come from closed forms written here,
//! independent of the code under test; every tolerance states its formula.

use super::*;
use crate::model::earth::{gravity, OMEGA_IE};
use crate::model::frames::{Rot, Vec3, B, N};
use crate::model::math::{cos, sin, sqrt, tan, ARCSEC, DEG, DPH, PI, UG};
use crate::model::rng::Stream;
use nalgebra::{Matrix3, Vector3};

const LAT: f64 = 34.0 * DEG;
const H: f64 = 100.0;
const DT: f64 = 0.01;

fn omega_ie_n() -> Vector3<f64> {
    Vector3::new(0.0, OMEGA_IE * cos(LAT), OMEGA_IE * sin(LAT))
}
fn f_n() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, gravity(LAT, H))
}

/// Rotation by `a` rad about unit `u` (Rodrigues), written out here for independence.
fn rot(u: &Vector3<f64>, a: f64) -> Matrix3<f64> {
    let k = Matrix3::new(0.0, -u.z, u.y, u.z, 0.0, -u.x, -u.y, u.x, 0.0);
    Matrix3::identity() + k * sin(a) + k * k * (1.0 - cos(a))
}

/// C_b^n of a right-forward-up body in ENU from roll, pitch and heading (clockwise from
/// north), rad: C_b^n = R_z(−ψ)·R_x(θ)·R_y(φ).
fn c_b_n(roll: f64, pitch: f64, heading: f64) -> Matrix3<f64> {
    let x = Vector3::x();
    let y = Vector3::y();
    let z = Vector3::z();
    rot(&z, -heading) * rot(&x, pitch) * rot(&y, roll)
}

/// φ of `computed` against `truth` in the convention C_n^{n'} = I − [φ×]:
/// E = computed·truthᵀ, φ = −vee((E − Eᵀ)/2), exact to O(|φ|³).
fn phi(computed: &Matrix3<f64>, truth: &Matrix3<f64>) -> Vector3<f64> {
    let e = computed * truth.transpose();
    -Vector3::new(
        e[(2, 1)] - e[(1, 2)],
        e[(0, 2)] - e[(2, 0)],
        e[(1, 0)] - e[(0, 1)],
    ) * 0.5
}

/// A still sensor frame with attitude `c`: ω^s = C_n^s ω_ie^n, f^s = C_n^s [0, 0, g], both
/// constant, so Δθ = ω^s dt and Δv = f^s dt are exact (no coning or sculling).
fn still(c: &Matrix3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (
        c.transpose() * omega_ie_n() * DT,
        c.transpose() * f_n() * DT,
    )
}

/// A table turning at `rate` rad/s about the unit axis `u` fixed in a still base b with
/// attitude `cb`: C_s^b(t) = R(u, Ωt), C_s^n(t) = C_b^n R(u, Ωt).
/// ω^s = R(u,Ωt)ᵀ w + Ω u with w = C_n^b ω_ie^n; f^s = R(u,Ωt)ᵀ C_n^b f^n.
/// ∫_{t0}^{t1} R(u,Ωτ)ᵀ dτ = (t1−t0)(u uᵀ) + [(sin a1 − sin a0)/Ω](I − u uᵀ)
///                            − [(cos a0 − cos a1)/Ω][u×] , a = Ωτ (Rᵀ = I − sin[u×] + (1−cos)[u×]²).
/// Δθ = ∫ω^s is the rate integral; the rotation vector differs by the coning term, of order
/// (dt²/12)Ω²|ω_ie| rad/s (5e-12 rad/s at 6 °/s and 100 Hz, 4e-3″ in an hour), neglected;
/// sculling likewise (dt²/12)Ω²g·… ≈ 1e-7 m/s² relative 1e-8 of g.
struct Turning {
    cb: Matrix3<f64>,
    u: Vector3<f64>,
    rate: f64,
}
impl Turning {
    fn c_s_n(&self, t: f64) -> Matrix3<f64> {
        self.cb * rot(&self.u, self.rate * t)
    }
    fn increments(&self, t0: f64, t1: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (a0, a1) = (self.rate * t0, self.rate * t1);
        let uu = self.u * self.u.transpose();
        let k = Matrix3::new(
            0.0, -self.u.z, self.u.y, self.u.z, 0.0, -self.u.x, -self.u.y, self.u.x, 0.0,
        );
        let int_rt = uu * (t1 - t0)
            + (Matrix3::identity() - uu) * ((sin(a1) - sin(a0)) / self.rate)
            - k * ((cos(a0) - cos(a1)) / self.rate);
        let w = self.cb.transpose() * omega_ie_n();
        let fb = self.cb.transpose() * f_n();
        (int_rt * w + self.u * (self.rate * (t1 - t0)), int_rt * fb)
    }
}

fn cfg(duration: f64, coarse: f64, method: Method) -> AlignmentConfig {
    AlignmentConfig {
        duration_s: duration,
        coarse_s: coarse,
        method,
        ..AlignmentConfig::default()
    }
}

/// Runs an aligner of `Sen = B` over `n` samples; `inc(k)` gives sample k's increments and
/// `truth(t)` the true C_s^n at t. Returns the result and the 1 Hz (t, φ_true, record).
type History = Vec<(f64, Vector3<f64>, AlignRecord<B>)>;

fn run(
    c: &AlignmentConfig,
    method: CoarseMethod,
    init: Option<Matrix3<f64>>,
    mut inc: impl FnMut(u64) -> (Vector3<f64>, Vector3<f64>),
    truth: impl Fn(f64) -> Matrix3<f64>,
) -> (AlignmentResult<B>, History) {
    let mut a = Aligner::<B>::new(c, method, DT, LAT, H).expect("valid config");
    if let Some(m) = init {
        a = a.with_initial_attitude(&Rot::from_matrix_unchecked(m));
    }
    let mut hist = Vec::new();
    for k in 0..a.samples_needed() {
        let (dth, dv) = inc(k);
        let mut sink = |r: &AlignRecord<B>| {
            if let Some(cs) = r.c_s_n {
                hist.push((r.t_s, phi(&cs.matrix(), &truth(r.t_s)), *r));
            }
        };
        a.push(&Vec3::from_raw(dth), &Vec3::from_raw(dv), &mut sink)
            .expect("alignment runs");
    }
    (a.finish().expect("finished"), hist)
}

fn arcsec(v: &Vector3<f64>) -> [f64; 3] {
    [v.x / ARCSEC, v.y / ARCSEC, v.z / ARCSEC]
}

#[test]
fn config_defaults_are_the_issues_and_bad_values_name_their_key() {
    let d = AlignmentConfig::default();
    assert_eq!(
        (d.duration_s, d.coarse_s, d.method),
        (300.0, 60.0, Method::Kalman)
    );
    assert_eq!(d.feedback, Feedback::Attitude);
    assert!((d.gyro_bias_sigma / DPH - 0.01).abs() < 1e-15);
    assert!((d.accel_bias_sigma / UG - 100.0).abs() < 1e-12);
    assert!(d.validate(DT).is_ok());
    let key = |c: AlignmentConfig| match c.validate(DT) {
        Err(AlignConfigError::OutOfRange { key, .. }) => key,
        Ok(()) => "ok",
    };
    assert_eq!(
        key(AlignmentConfig {
            duration_s: 60.0,
            ..d
        }),
        "alignment.duration_s"
    );
    assert_eq!(
        key(AlignmentConfig {
            duration_s: 30.0,
            ..d
        }),
        "alignment.duration_s"
    );
    assert_eq!(
        key(AlignmentConfig {
            gyro_bias_sigma: -1e-9,
            ..d
        }),
        "alignment.gyro_bias_sigma_dph"
    );
    assert_eq!(
        key(AlignmentConfig {
            attitude_sigma: [1.0, -1.0, 1.0],
            ..d
        }),
        "alignment.attitude_sigma_deg[1]"
    );
    assert_eq!(
        key(AlignmentConfig { vrw: f64::NAN, ..d }),
        "alignment.vrw_ugpsHz"
    );
    assert_eq!(
        key(AlignmentConfig {
            zupt_sigma: 0.0,
            ..d
        }),
        "alignment.zupt_sigma_mps"
    );
    assert_eq!(
        key(AlignmentConfig {
            sway_period_s: 2.0 * DT,
            ..d
        }),
        "alignment.sway_period_s"
    );
    assert_eq!(
        key(AlignmentConfig {
            sway_period_s: 2.0 * DT * 1.001,
            ..d
        }),
        "ok"
    );
    // The value is reported in the key's unit.
    match (AlignmentConfig {
        accel_bias_sigma: -5.0 * UG,
        ..d
    })
    .validate(DT)
    {
        Err(AlignConfigError::OutOfRange { value, .. }) => assert!((value + 5.0).abs() < 1e-9),
        other => panic!("{other:?}"),
    }
    // The coarse method alone may use the whole duration.
    assert_eq!(
        key(AlignmentConfig {
            duration_s: 60.0,
            method: Method::Coarse,
            ..d
        }),
        "ok"
    );
    assert_eq!(
        CoarseMethod::for_motion(false, false),
        CoarseMethod::Analytic
    );
    assert_eq!(
        CoarseMethod::for_motion(true, false),
        CoarseMethod::Inertial
    );
    assert_eq!(
        CoarseMethod::for_motion(false, true),
        CoarseMethod::Inertial
    );
    assert!(matches!(
        Aligner::<B>::new(
            &AlignmentConfig {
                coarse_s: -1.0,
                ..d
            },
            CoarseMethod::Analytic,
            DT,
            LAT,
            H
        ),
        Err(AlignError::Config(_))
    ));
}

/// Still frame, biases only, no noise: the analytic coarse alignment gives the closed forms.
/// Tolerance max(1%·|closed form|, 0.5″): the closed forms are first order in φ, ε/ω, ∇/g;
/// the neglected second-order terms are |φ|·|φ| ≈ 1e-3 of each (φ ≲ 10′), far below 1%.
#[test]
fn coarse_on_a_still_frame_gives_the_closed_forms() {
    for (att, eps, nab) in [
        (
            (2.0, -1.0, 30.0),
            [0.01, -0.02, 0.015],
            [100.0, -50.0, 80.0],
        ),
        ((0.0, 0.0, 0.0), [0.01, 0.0, 0.0], [0.0, 100.0, 0.0]),
        (
            (-5.0, 3.0, 250.0),
            [-0.03, 0.01, 0.05],
            [-70.0, 20.0, 300.0],
        ),
    ] {
        let c = c_b_n(att.0 * DEG, att.1 * DEG, att.2 * DEG);
        let eps = Vector3::from(eps) * DPH;
        let nab = Vector3::from(nab) * UG;
        let (dth, dv) = still(&c);
        let (res, _) = run(
            &cfg(60.0, 60.0, Method::Coarse),
            CoarseMethod::Analytic,
            None,
            |_| (dth + eps * DT, dv + nab * DT),
            |_| c,
        );
        let got = phi(&res.c_s_n.matrix(), &c);
        let cf = coarse_closed_form::<B>(
            &Rot::from_matrix_unchecked(c),
            &Vec3::from_raw(eps),
            &Vec3::from_raw(nab),
            LAT,
            H,
        )
        .raw();
        for i in 0..3 {
            let tol = (0.01 * cf[i].abs()).max(0.5 * ARCSEC);
            assert!(
                (got[i] - cf[i]).abs() <= tol,
                "axis {i}: got {:?}″ closed form {:?}″",
                arcsec(&got),
                arcsec(&cf)
            );
        }
    }
}

/// Ideal sensors: φ at the round-off floor. Each of the N samples rounds the attitude
/// quaternion product, the velocity sum and the coarse sums by a few ulps; at most ~8 ulps
/// of angle per sample (two quaternion products, normalisation, the rotation vector), all
/// summed in the worst case: |φ| ≤ 8·N·ε_mach rad, N = 30 000, ε_mach = 2.2e-16 → 5.3e-11 rad
/// (1e-5″). The heading from gyrocompassing divides the rate sum's rounding by cos L: the
/// bound is kept with 1/cos L.
#[test]
fn ideal_sensors_align_at_the_round_off_floor() {
    let c = c_b_n(1.0 * DEG, -2.0 * DEG, 123.0 * DEG);
    let (dth, dv) = still(&c);
    let d = AlignmentConfig::default();
    let (res, _) = run(&d, CoarseMethod::Analytic, None, |_| (dth, dv), |_| c);
    let got = phi(&res.c_s_n.matrix(), &c);
    let bound = 8.0 * 30_000.0 * f64::EPSILON / cos(LAT);
    assert!(
        got.amax() <= bound,
        "φ = {:e} rad, bound {bound:e}",
        got.amax()
    );
    // The same with the table turning and the i0 coarse method. The strapdown's velocity
    // increment C(Δv + ½Δθ×Δv) is exact to O(dt²); for a constant turn Ω about u with f at
    // an angle β from u its O(dt³) residual is (1/12)Ω²dt³·f⊥ per interval (expand
    // ∫R(u,Ωτ)ᵀdτ·f to third order), f⊥ = g sin β fixed in the base: an n-fixed horizontal
    // accelerometer error a = (1/12)Ω²dt² g sin β. It levels the frame off by a/g and, by
    // the closed form, turns the heading by tan L·a/g. The coning of Ωu with ω_ie is
    // corrected to O(dt⁴) by the two-sample term and left out of the bound.
    let tt = Turning {
        cb: c,
        u: Vector3::z(),
        rate: 6.0 * DEG,
    };
    let (res, _) = run(
        &d,
        CoarseMethod::Inertial,
        None,
        |k| tt.increments(k as f64 * DT, (k + 1) as f64 * DT),
        |t| tt.c_s_n(t),
    );
    let got = phi(&res.c_s_n.matrix(), &tt.c_s_n(res.t_s));
    let f_b = c.transpose() * Vector3::z();
    let sin_beta = f_b.cross(&Vector3::z()).norm();
    let a_over_g = DT * DT / 12.0 * (6.0 * DEG) * (6.0 * DEG) * sin_beta;
    let tol = bound + a_over_g * 1f64.max(tan(LAT));
    assert!(
        got.amax() <= tol,
        "turning: φ = {:?} rad, bound {tol:e}",
        got
    );
}

/// The Kalman alignment's φ against truth, and the linear analysis's deterministic
/// response Ψ·e₀ on the same schedule, for a still frame with biases only.
/// Returns (t, φ_kalman, φ_linear) at each logged second of the fine stage.
fn still_kalman_vs_analysis(
    c: &Matrix3<f64>,
    eps: &Vector3<f64>,
    nab: &Vector3<f64>,
    duration: f64,
) -> Vec<(f64, Vector3<f64>, Vector3<f64>)> {
    let d = AlignmentConfig {
        duration_s: duration,
        ..AlignmentConfig::default()
    };
    let (dth, dv) = still(c);
    let (_, hist) = run(
        &d,
        CoarseMethod::Analytic,
        None,
        |_| (dth + eps * DT, dv + nab * DT),
        |_| *c,
    );
    let rc = Rot::<B, N>::from_matrix_unchecked(*c);
    let (e, n) = (Vec3::<B>::from_raw(*eps), Vec3::<B>::from_raw(*nab));
    let phi0 = coarse_closed_form(&rc, &e, &n, LAT, H);
    let e0 = initial_error(&phi0, &e, &n);
    let noise = TruthNoise {
        arw: 0.0,
        vrw: 0.0,
        zupt_sigma: 0.0,
    };
    let mut an = FineAnalysis::new(&d, DT, LAT, H, &noise, &M12::zeros());
    let mut lin = Vec::new();
    let total = (duration / DT).round() as u64;
    for _ in 0..total {
        an.push(&rc, &rc, &mut |r: &AnalysisRecord| {
            lin.push((r.t_s, phi_of(&r.transfer, &e0).raw()))
        });
    }
    let kf: Vec<_> = hist
        .iter()
        .filter(|h| h.2.stage == Stage::Fine && h.0 > d.coarse_s + 1e-9)
        .collect();
    assert_eq!(kf.len(), lin.len());
    kf.iter()
        .zip(lin.iter())
        .map(|(k, l)| {
            assert!((k.0 - l.0).abs() < 1e-9);
            (k.0, k.1, l.1)
        })
        .collect()
}

/// Still frame, biases only: the Kalman φ follows the linear error analysis of the same
/// filter at every logged second, within max(2%·|φ_lin|, 0.5″). The analysis is first order:
/// it starts from the coarse closed form (itself within 1% of the coarse result, second
/// order |φ|² ≈ 1e-3 relative) and runs its gains on the true attitude instead of the computed
/// one (a difference of order |φ|·‖Φ‖), so 2% holds the neglected terms with margin.
/// The gap to the closed forms at 300/600/1800/3600 s is printed for docs/alignment.md.
#[test]
fn kalman_follows_the_linear_analysis_on_a_still_frame() {
    let c = c_b_n(1.0 * DEG, -2.0 * DEG, 30.0 * DEG);
    let eps = Vector3::new(0.01, -0.008, 0.006) * DPH;
    let nab = Vector3::new(100.0, -60.0, 50.0) * UG;
    let rows = still_kalman_vs_analysis(&c, &eps, &nab, 3600.0);
    for (t, k, l) in &rows {
        for i in 0..3 {
            let tol = (0.02 * l[i].abs()).max(0.5 * ARCSEC);
            assert!(
                (k[i] - l[i]).abs() <= tol,
                "t = {t} s axis {i}: kalman {:?}″ linear {:?}″",
                arcsec(k),
                arcsec(l)
            );
        }
    }
    let cf = coarse_closed_form::<B>(
        &Rot::from_matrix_unchecked(c),
        &Vec3::from_raw(eps),
        &Vec3::from_raw(nab),
        LAT,
        H,
    )
    .raw();
    println!("closed form φ (E, N, U) = {:.2?}″", arcsec(&cf));
    // Per-source breakdown of the linear response (for docs/alignment.md): the response of φ
    // to each n-frame bias component, Ψ_φε·C_n^s, and to the initial φ₀.
    {
        let d = AlignmentConfig {
            duration_s: 3600.0,
            ..AlignmentConfig::default()
        };
        let rc = Rot::<B, N>::from_matrix_unchecked(c);
        let noise = TruthNoise {
            arw: 0.0,
            vrw: 0.0,
            zupt_sigma: 0.0,
        };
        let mut an = FineAnalysis::new(&d, DT, LAT, H, &noise, &M12::zeros());
        let eps_n = c * eps;
        let nab_n = c * nab;
        let mut k = 0u64;
        for _ in 0..360_000u64 {
            an.push(&rc, &rc, &mut |r: &AnalysisRecord| {
                k += 1;
                if [300.0, 600.0, 1800.0, 3600.0].iter().any(|t| (r.t_s - t).abs() < 1e-6) {
                    let pe = r.transfer.fixed_view::<3, 3>(0, 6) * c.transpose();
                    let pn = r.transfer.fixed_view::<3, 3>(0, 9) * c.transpose();
                    let p0 = r.transfer.fixed_view::<3, 3>(0, 0);
                    let phi0 = Vector3::new(cf.x, cf.y, cf.z);
                    println!(
                        "t = {:6.0} s  φ_U from ε_E {:.2}″ ε_N {:.2}″ ε_U {:.2}″ ∇_E {:.2}″ φ₀ {:.2}″; φ_E from ∇_N {:.2}″ ε_N {:.2}″ ε_U {:.2}″ φ₀ {:.2}″",
                        r.t_s,
                        pe[(2, 0)] * eps_n.x / ARCSEC,
                        pe[(2, 1)] * eps_n.y / ARCSEC,
                        pe[(2, 2)] * eps_n.z / ARCSEC,
                        pn[(2, 0)] * nab_n.x / ARCSEC,
                        (p0 * phi0).z / ARCSEC,
                        pn[(0, 1)] * nab_n.y / ARCSEC,
                        pe[(0, 1)] * eps_n.y / ARCSEC,
                        pe[(0, 2)] * eps_n.z / ARCSEC,
                        (p0 * phi0).x / ARCSEC,
                    );
                }
            });
        }
        println!(
            "ε^n = {:.4?} °/h, ∇^n = {:.1?} µg",
            (eps_n / DPH).as_slice(),
            (nab_n / UG).as_slice()
        );
    }
    for want in [300.0, 600.0, 1800.0, 3600.0] {
        let (t, k, l) = rows
            .iter()
            .find(|r| (r.0 - want).abs() < 1e-6)
            .expect("logged");
        println!(
            "t = {t:6.0} s  kalman {:.2?}″  linear {:.2?}″  kalman − closed form {:.2?}″",
            arcsec(k),
            arcsec(l),
            arcsec(&(k - cf))
        );
        // The issue's expectation at 600 s: within about 10% of the closed forms.
        if want == 600.0 {
            for i in 0..3 {
                assert!(
                    (k[i] - cf[i]).abs() <= (0.1 * cf[i].abs()).max(0.5 * ARCSEC),
                    "axis {i}"
                );
            }
        }
    }
}

/// The Kalman alignment (i0 coarse) on a table turning at 6 °/s about `u` in a base `cb`,
/// biases only. Returns the result and φ at the end.
fn turning_run(
    cb: &Matrix3<f64>,
    u: &Vector3<f64>,
    eps: &Vector3<f64>,
    nab: &Vector3<f64>,
    duration: f64,
) -> (AlignmentResult<B>, Vector3<f64>) {
    let tt = Turning {
        cb: *cb,
        u: *u,
        rate: 6.0 * DEG,
    };
    let d = AlignmentConfig {
        duration_s: duration,
        ..AlignmentConfig::default()
    };
    let (res, _) = run(
        &d,
        CoarseMethod::Inertial,
        None,
        |k| {
            let (a, b) = tt.increments(k as f64 * DT, (k + 1) as f64 * DT);
            (a + eps * DT, b + nab * DT)
        },
        |t| tt.c_s_n(t),
    );
    let p = phi(&res.c_s_n.matrix(), &tt.c_s_n(res.t_s));
    (res, p)
}

/// Continuous rotation about the vertical modulates the horizontal gyro biases: their
/// heading error, −ε_E/(ω_ie cos L) on a still table, averages out. Over whole turns the
/// modulated bias leaves an attitude ripple of amplitude |ε|/Ω (1e-7 of the still value at
/// 6 °/s), so 5% of the still value is a loose bound on what the rotation leaves.
/// The horizontal accelerometer biases become observable (a tilt stays fixed in n, a bias
/// turns with the table) and are estimated within 5%; the horizontal gyro biases are not
/// (their only trace is that ripple), and heading no longer needs them.
#[test]
fn continuous_rotation_removes_the_horizontal_gyro_heading_error_and_finds_the_accel_biases() {
    let cb = c_b_n(0.5 * DEG, -0.3 * DEG, 30.0 * DEG);
    let eps = Vector3::new(0.01, 0.01, 0.0) * DPH;
    let still_cf = coarse_closed_form::<B>(
        &Rot::from_matrix_unchecked(cb),
        &Vec3::from_raw(eps),
        &Vec3::zeros(),
        LAT,
        H,
    )
    .raw();
    let (res, p) = turning_run(&cb, &Vector3::z(), &eps, &Vector3::zeros(), 300.0);
    println!(
        "horizontal gyro biases: still closed-form heading {:.2}″, turning {:.4}″; ε̂ = {:.4?} °/h (true {:.3?})",
        still_cf.z / ARCSEC,
        p.z / ARCSEC,
        [0, 1, 2].map(|i| res.gyro_bias_estimate.raw()[i] / DPH),
        [eps.x / DPH, eps.y / DPH, 0.0]
    );
    assert!(
        p.z.abs() < 0.05 * still_cf.z.abs(),
        "turning heading {:e} rad",
        p.z
    );

    let nab = Vector3::new(100.0, -80.0, 0.0) * UG;
    let (res, p) = turning_run(&cb, &Vector3::z(), &Vector3::zeros(), &nab, 300.0);
    let est = res.accel_bias_estimate.raw();
    println!(
        "horizontal accel biases: ∇̂ = {:.2?} µg (true [100, −80]), φ = {:.3?}″",
        [est.x / UG, est.y / UG],
        arcsec(&p)
    );
    for i in 0..2 {
        assert!(
            (est[i] - nab[i]).abs() < 0.05 * nab[i].abs(),
            "axis {i}: {} µg",
            est[i] / UG
        );
    }
}

/// The bias of the gyro along the rotation axis is not modulated. Through the axis's east
/// component u_E it acts as an east gyro bias ε_z·u_E, which gyrocompassing turns into the
/// heading error −ε_z·u_E/(ω_ie cos L) (the closed form's east term). Its vertical part
/// ε_z·u_U drifts the heading alike in a tilted and a level run (u_U differs by 1 − cos 4°
/// = 0.24%), so the difference tilted − level isolates the east term; tolerance 2% of it.
#[test]
fn a_tilted_axis_turns_the_axial_gyro_bias_into_heading() {
    let cb = Matrix3::identity(); // level base, heading north: u^n = u^b
    let tilt = 4.0 * DEG; // about north, so u_E = sin 4° = 0.0698 ≥ 0.05
    let u_tilted = Vector3::new(sin(tilt), 0.0, cos(tilt));
    let eps_z = 0.01 * DPH;
    let eps = Vector3::new(0.0, 0.0, eps_z); // in s = along the axis u
    let expect = -eps_z * u_tilted.x / (OMEGA_IE * cos(LAT));
    for duration in [300.0, 600.0] {
        let (_, p_t) = turning_run(&cb, &u_tilted, &eps, &Vector3::zeros(), duration);
        let (_, p_l) = turning_run(&cb, &Vector3::z(), &eps, &Vector3::zeros(), duration);
        let diff = p_t.z - p_l.z;
        println!(
            "{duration} s: tilted − level heading {:.3}″, expected −ε_z u_E/(ω cos L) = {:.3}″ (level run φ_U {:.3}″)",
            diff / ARCSEC,
            expect / ARCSEC,
            p_l.z / ARCSEC
        );
        if duration == 300.0 {
            assert!((diff - expect).abs() < 0.02 * expect.abs());
        }
    }
}

/// A base swaying in roll, pitch and yaw (1° each, 10 s period, phases 0, 1, 2 rad, about
/// the sensor point, so no translation). Increments from closed-form rates, integrated by
/// 4-point Gauss–Legendre per interval (error ~ (ω dt)⁸, nil): with C_b^n = R_z(−ψ)R_x(θ)R_y(φ),
/// ω_nb^b = R_y(φ)ᵀR_x(θ)ᵀ(−ψ̇ z) + R_y(φ)ᵀ(θ̇ x) + φ̇ y, ω_ib^b = C_n^b ω_ie^n + ω_nb^b,
/// f^b = C_n^b [0, 0, g]. Roll and pitch out of phase are a coning motion: the strapdown's
/// two-sample coning term handles it to O(dt⁴).
/// The i0 coarse alignment converges; the analytic one, which assumes a still frame, does not.
#[test]
fn the_inertial_coarse_alignment_converges_on_a_swaying_base() {
    let amp = 1.0 * DEG;
    let period = 10.0;
    let w = 2.0 * PI / period;
    let psi0 = 40.0 * DEG;
    let ang = |t: f64| {
        (
            amp * sin(w * t),
            amp * sin(w * t + 1.0),
            psi0 + amp * sin(w * t + 2.0),
            amp * w * cos(w * t),
            amp * w * cos(w * t + 1.0),
            amp * w * cos(w * t + 2.0),
        )
    };
    let c_t = |t: f64| {
        let a = ang(t);
        c_b_n(a.0, a.1, a.2)
    };
    let omega_b = |t: f64| {
        let (r, p, _, rd, pd, yd) = ang(t);
        let d = rot(&Vector3::y(), r);
        let b = rot(&Vector3::x(), p);
        let nb = d.transpose() * b.transpose() * Vector3::new(0.0, 0.0, -yd)
            + d.transpose() * Vector3::new(pd, 0.0, 0.0)
            + Vector3::new(0.0, rd, 0.0);
        c_t(t).transpose() * omega_ie_n() + nb
    };
    let inc = |k: u64| {
        let (t0, t1) = (k as f64 * DT, (k + 1) as f64 * DT);
        let (mut dth, mut dv) = (Vector3::zeros(), Vector3::zeros());
        for (tau, wgt) in crate::model::math::gauss_legendre_4(t0, t1) {
            dth += omega_b(tau) * wgt;
            dv += c_t(tau).transpose() * f_n() * wgt;
        }
        (dth, dv)
    };
    let mut heading = Vec::new();
    for (duration, method) in [
        (30.0, CoarseMethod::Inertial),
        (60.0, CoarseMethod::Inertial),
        (120.0, CoarseMethod::Inertial),
        (60.0, CoarseMethod::Analytic),
    ] {
        let d = AlignmentConfig {
            duration_s: duration,
            coarse_s: duration,
            method: Method::Coarse,
            sway_amplitude: [amp; 3],
            sway_period_s: period,
            ..AlignmentConfig::default()
        };
        let (res, _) = run(&d, method, None, inc, c_t);
        let p = phi(&res.c_s_n.matrix(), &c_t(res.t_s));
        println!(
            "sway, {method:?} coarse over {duration} s: φ = {:.4?}″",
            arcsec(&p)
        );
        if method == CoarseMethod::Inertial {
            heading.push(p.z.abs());
            // Ideal sensors: levelling is exact to the integration's O(dt²) terms.
            assert!(p.x.abs().max(p.y.abs()) < 0.05 * ARCSEC, "{:?}", arcsec(&p));
        } else {
            assert!(
                p.amax() > 60.0 * ARCSEC,
                "the analytic method should fail under sway"
            );
        }
    }
    // The i0 heading comes from the Earth's turn of the gravity integral: the part of V(t₁)
    // across V(t₂) is V₁⊥ ≈ g·t₁·½ω_ie cos L·(t₂ − t₁). The velocity integration
    // C(Δv + ½Δθ×Δv) leaves −(1/12)α×f·dt³ per interval (α the sway's angular
    // acceleration), which sums to the bounded (1/12)dt²·(ω(t) − ω(0))×f: zero when t₁ and
    // t₂ are whole sway periods (60 s, 120 s here), at most δV = (1/6)dt²·|ω|max·g when t₁ is
    // a half period (30 s: t₁ = 15 s). The heading error is then at most δV/V₁⊥.
    let omega_max = amp * w * sqrt(3.0);
    let dv = DT * DT / 6.0 * omega_max * gravity(LAT, H);
    let v1_perp = gravity(LAT, H) * 15.0 * 0.5 * OMEGA_IE * cos(LAT) * 15.0;
    println!("sway heading bound at 30 s: {:.2}″", dv / v1_perp / ARCSEC);
    assert!(heading[0] < dv / v1_perp, "{heading:?}");
    assert!(
        heading[1] < 0.01 * ARCSEC && heading[2] < 0.01 * ARCSEC,
        "{heading:?}"
    );
}

/// Noise drawn from exactly the filter's assumptions: φ₀ from its attitude prior, turn-on
/// biases from its bias priors, white ARW/VRW per sample (σ = arw·√dt, vrw·√dt), and white
/// zero-velocity measurement noise of σ = zupt_sigma at each update (a still base has none,
/// so it is injected as the telescoping Δv increments C_n^s(n_j − n_{j−1}) on the last sample
/// before update j, which makes the computed velocity at update j carry exactly n_j).
/// Over M = 200 seeds the RMS of the final φ estimates σ with relative standard error
/// 1/√(2M) = 5%, so the band 0.85–1.15 is 3 standard errors. The analysis's σ, on the true
/// attitude with the same noise (δv₀ = 0: the strapdown starts at the true zero velocity),
/// must agree as well.
/// The prior φ is kept small ([0.05, 0.05, 0.2]°) so that the nonlinearity |φ|² stays
/// below 0.1% and the linear filter's σ is the right yardstick; fine stage 300 s as the
/// default, after a 1 s coarse stage skipped by starting from the drawn attitude.
#[test]
fn monte_carlo_spread_matches_the_filter_and_the_analysis_sigma() {
    let c = c_b_n(1.0 * DEG, -2.0 * DEG, 30.0 * DEG);
    let d = AlignmentConfig {
        duration_s: 301.0,
        coarse_s: 1.0,
        attitude_sigma: [0.05 * DEG, 0.05 * DEG, 0.2 * DEG],
        ..AlignmentConfig::default()
    };
    let (dth0, dv0) = still(&c);
    let m = 200u64;
    let mut sum2 = Vector3::zeros();
    let mut sig2 = Vector3::zeros();
    let n_coarse = (d.coarse_s / DT).round() as u64;
    let n_filter = (FILTER_INTERVAL_S / DT).round() as u64;
    for seed in 0..m {
        let mut rng = Stream::new(1000 + seed, 7);
        let mut g3 = |s: f64| Vector3::new(rng.normal() * s, rng.normal() * s, rng.normal() * s);
        let p0 = Vector3::new(
            d.attitude_sigma[0],
            d.attitude_sigma[1],
            d.attitude_sigma[2],
        )
        .component_mul(&g3(1.0));
        let init = rot(&p0.normalize(), -p0.norm()) * c;
        let eps = g3(d.gyro_bias_sigma);
        let nab = g3(d.accel_bias_sigma);
        let mut prev_n = Vector3::zeros();
        let (res, _) = run(
            &d,
            CoarseMethod::Analytic,
            Some(init),
            |k| {
                let mut dv = dv0 + nab * DT + g3(d.vrw * sqrt(DT));
                let dth = dth0 + eps * DT + g3(d.arw * sqrt(DT));
                if k + 1 > n_coarse && (k + 1 - n_coarse).is_multiple_of(n_filter) {
                    let nj = g3(d.zupt_sigma);
                    dv += c.transpose() * (nj - prev_n);
                    prev_n = nj;
                }
                (dth, dv)
            },
            |_| c,
        );
        let p = phi(&res.c_s_n.matrix(), &c);
        sum2 += p.component_mul(&p);
        let s = res.phi_sigma.expect("kalman");
        sig2 += Vector3::new(s[0] * s[0], s[1] * s[1], s[2] * s[2]);
    }
    let rms = (sum2 / m as f64).map(sqrt);
    let sigma = (sig2 / m as f64).map(sqrt);
    // The analysis on the true attitude, driven by the same noise.
    let noise = TruthNoise {
        arw: d.arw,
        vrw: d.vrw,
        zupt_sigma: d.zupt_sigma,
    };
    let mut p0 = M12::zeros();
    for i in 0..3 {
        p0[(i, i)] = d.attitude_sigma[i] * d.attitude_sigma[i];
        p0[(6 + i, 6 + i)] = d.gyro_bias_sigma * d.gyro_bias_sigma;
        p0[(9 + i, 9 + i)] = d.accel_bias_sigma * d.accel_bias_sigma;
    }
    let mut an = FineAnalysis::new(&d, DT, LAT, H, &noise, &p0);
    let rc = Rot::<B, N>::from_matrix_unchecked(c);
    for _ in 0..(d.duration_s / DT).round() as u64 {
        an.push(&rc, &rc, &mut |_: &AnalysisRecord| {});
    }
    let rec = an.record();
    let lin = rec.phi_sigma;
    // The analysis's own filter σ is the filter's P on the true attitude: it must equal the
    // aligner's σ to first order in φ (|φ| ≲ 0.2°: 0.4%; plus the seeds' spread of P, nil).
    for i in 0..3 {
        assert!(
            (rec.phi_sigma_filter[i] / sigma[i] - 1.0).abs() < 0.01,
            "axis {i}"
        );
    }
    println!(
        "Monte Carlo ({m} seeds, 300 s): RMS φ {:.3?}″, filter σ {:.3?}″, analysis σ {:.3?}″",
        arcsec(&rms),
        arcsec(&sigma),
        [lin[0] / ARCSEC, lin[1] / ARCSEC, lin[2] / ARCSEC]
    );
    for i in 0..3 {
        let r = rms[i] / sigma[i];
        assert!((0.85..=1.15).contains(&r), "axis {i}: RMS/filter σ = {r}");
        let r = rms[i] / lin[i];
        assert!((0.85..=1.15).contains(&r), "axis {i}: RMS/analysis σ = {r}");
    }
}

/// A covariance that is not positive definite is a typed failure, never a NaN: an
/// innovation covariance with a negative velocity variance fails the Cholesky factor.
#[test]
fn a_covariance_that_loses_positive_definiteness_is_an_error() {
    use super::kalman::{Filter, FilterFailure, IntervalSums};
    let d = AlignmentConfig::default();
    let mut f = Filter::new(
        super::aligner::filter_model(&d),
        &omega_ie_n(),
        gravity(LAT, H),
    );
    f.p[(3, 3)] = -1.0;
    let mut s = IntervalSums::new();
    s.push(&Matrix3::identity(), &Matrix3::identity(), None, DT);
    assert_eq!(
        f.step(&s, &Vector3::zeros()).err(),
        Some(FilterFailure::Innovation)
    );
    // A non-finite increment is refused before it reaches the filter.
    let mut a = Aligner::<B>::new(&d, CoarseMethod::Analytic, DT, LAT, H).unwrap();
    let bad = Vec3::new(f64::NAN, 0.0, 0.0);
    assert_eq!(
        a.push(&bad, &Vec3::zeros(), &mut NoSink),
        Err(AlignError::NonFiniteInput { sample: 0 })
    );
    assert!(matches!(
        a.finish(),
        Err(AlignError::WrongSampleCount { .. })
    ));
}

/// `feedback = "attitude-and-biases"` on a turning table: the biases move into the
/// compensation, the result says so, and the estimates are those of the attitude-only
/// feedback (the same filter; what moves is only where the estimate is kept) within 5%.
/// Also the history's bookkeeping: one record per second, the stage, the sink trait.
#[test]
fn bias_feedback_keeps_the_estimates_and_the_history_is_one_record_a_second() {
    struct Count(u64, f64);
    impl AlignSink<B> for Count {
        fn record(&mut self, r: &AlignRecord<B>) {
            self.0 += 1;
            if r.stage == Stage::Fine {
                self.1 = self.1.max(r.phi_estimate.norm());
            }
        }
    }
    let tt = Turning {
        cb: c_b_n(0.0, 0.0, 10.0 * DEG),
        u: Vector3::z(),
        rate: 6.0 * DEG,
    };
    let nab = Vector3::new(100.0, -80.0, 0.0) * UG;
    let mut out = Vec::new();
    for feedback in [Feedback::Attitude, Feedback::AttitudeAndBiases] {
        let d = AlignmentConfig {
            feedback,
            ..AlignmentConfig::default()
        };
        let mut a = Aligner::<B>::new(&d, CoarseMethod::Inertial, DT, LAT, H).unwrap();
        assert_eq!(a.coarse_samples(), 6000);
        let mut sink = Count(0, 0.0);
        let mut k = 0u64;
        while !a.is_done() {
            let (dth, dv) = tt.increments(k as f64 * DT, (k + 1) as f64 * DT);
            a.push(
                &Vec3::from_raw(dth),
                &Vec3::from_raw(dv + nab * DT),
                &mut sink,
            )
            .unwrap();
            k += 1;
        }
        let r = a.finish().unwrap();
        assert_eq!(sink.0, (d.duration_s / HISTORY_INTERVAL_S) as u64);
        assert!(sink.1 > 0.0, "the fine stage fed a correction back");
        assert_eq!(r.compensate_biases, feedback == Feedback::AttitudeAndBiases);
        // The residual velocity is what the last update left: below 3σ of the measurement.
        assert!(r.v_n.norm() < 3.0 * d.zupt_sigma);
        // Observable horizontal accel biases: σ well below the prior; the vertical gyro's not.
        assert!(r.accel_bias_sigma[0] < 0.1 * d.accel_bias_sigma);
        assert!(r.gyro_bias_sigma[2] > 0.5 * d.gyro_bias_sigma);
        out.push(r.accel_bias_estimate.raw());
    }
    for i in 0..2 {
        assert!((out[1][i] - nab[i]).abs() < 0.05 * nab[i].abs(), "axis {i}");
        assert!(
            (out[1][i] - out[0][i]).abs() < 0.05 * nab[i].abs(),
            "axis {i}"
        );
    }
}

/// Throughput of a default 300 s alignment at 100 Hz on one core (the issue's bench target is
/// ≥ 1 M samples/s). Timing on a shared machine is not a pass/fail test: run by hand with
/// `--ignored --nocapture`.
#[test]
#[ignore]
fn throughput_of_a_300_s_alignment() {
    let c = c_b_n(1.0 * DEG, -2.0 * DEG, 30.0 * DEG);
    let (dth, dv) = still(&c);
    let d = AlignmentConfig::default();
    let t0 = std::time::Instant::now();
    let reps = 10;
    for _ in 0..reps {
        let mut a = Aligner::<B>::new(&d, CoarseMethod::Analytic, DT, LAT, H).unwrap();
        let (th, v) = (Vec3::from_raw(dth), Vec3::from_raw(dv));
        while !a.is_done() {
            a.push(&th, &v, &mut NoSink).unwrap();
        }
        std::hint::black_box(a.finish().unwrap());
    }
    let n = reps as f64 * 30_000.0;
    println!("{:.2} M samples/s", n / t0.elapsed().as_secs_f64() / 1e6);
}
