//! The analytic model against the simulation: the linear error-state model driven by
//! the equivalent sensor errors must predict what the engine simulates, where the
//! linearization holds, and its covariance must predict the Monte Carlo spread.

use sins_core::analytic::{NullPredictionSink, PredictionSample};
use sins_core::scenario::Scenario;
use sins_core::AssumedGeometry;
use sins_core::{predict, run_until, run_with_prediction};
use sins_core::{quantity_index, N_QUANTITIES, QUANTITIES};
use sins_core::{FidelityMode, VerticalChannel};
use sins_core::{NullSink, Sample, SimConfig};
use sins_core::{ARCSEC, DEG, DPH, UG};
use sinsrot_workspace::scenario_text;

/// Runs `cfg` and its prediction over one truth, both logged at 1 Hz.
fn both(cfg: &SimConfig) -> (Vec<Sample>, Vec<PredictionSample>) {
    let mut sim = Vec::new();
    let mut pred = Vec::new();
    run_with_prediction(
        cfg,
        1.0,
        &mut |s: &Sample| sim.push(*s),
        &mut |p: &PredictionSample| pred.push(*p),
        &|| false,
    )
    .unwrap();
    (sim, pred)
}

/// A shipped scenario with small deterministic sensor errors in place of its preset: gyro
/// biases 0.1, −0.05, 0.01 °/h (the unmodulated z the smallest: it is the one that
/// accumulates), accelerometer biases 100, −50, 10 µg, 50 ppm scale factors and 4″ axis
/// errors, the paper's g-s tilts [1.2°, 1.3°, 1.5°] and s-f tilts [0.5°, −0.3°, 0.2°].
fn deterministic(stem: &str, vertical: VerticalChannel, duration_s: f64) -> SimConfig {
    let sc = Scenario::from_toml_str(&scenario_text(stem)).unwrap();
    let mut cfg = sc.to_sim_config();
    cfg.duration_s = duration_s;
    cfg.nav.vertical = vertical;
    cfg.imu.errors = Default::default();
    for k in 0..3 {
        let g = &mut cfg.imu.errors.gyro[k];
        g.bias = [0.1, -0.05, 0.01][k] * DPH;
        g.scale_factor = 50e-6;
        g.misalignment = [4.0 * ARCSEC, -4.0 * ARCSEC];
        let a = &mut cfg.imu.errors.accel[k];
        a.bias = [100.0, -50.0, 10.0][k] * UG;
        a.scale_factor = 50e-6;
        a.misalignment = [-4.0 * ARCSEC, 4.0 * ARCSEC];
    }
    cfg.turntable.geometry.tilt_gs = [1.2 * DEG, 1.3 * DEG, 1.5 * DEG];
    cfg.turntable.geometry.tilt_sf = [0.5 * DEG, -0.3 * DEG, 0.2 * DEG];
    cfg
}

/// Runs `cfg` with its prediction: each quantity's simulated peak |error| and the largest
/// |simulated − predicted|, checking that the prediction is logged at the run's instants.
fn peaks_and_differences(cfg: &SimConfig) -> ([f64; N_QUANTITIES], [f64; N_QUANTITIES]) {
    let (sim, pred) = both(cfg);
    assert_eq!(sim.len(), pred.len());
    let mut peak = [0.0f64; N_QUANTITIES];
    let mut diff = [0.0f64; N_QUANTITIES];
    for (s, p) in sim.iter().zip(pred) {
        assert_eq!(
            s.errors.t, p.t,
            "the prediction is logged at the run's instants"
        );
        for q in 0..N_QUANTITIES {
            peak[q] = peak[q].max(s.errors.values[q].abs());
            diff[q] = diff[q].max((s.errors.values[q] - p.mean[q]).abs());
        }
    }
    (peak, diff)
}

/// The largest angular error (rad) for which [`assert_prediction_follows`]'s 2% is expected to
/// hold (see there).
const EPS_BOUND_RAD: f64 = 1e-3;

/// Runs `cfg` with its prediction and asserts that the prediction follows the simulation within
/// 2% of each quantity's peak, and that the run stays in the regime where that 2% is derived.
///
/// The 2%: the model is the simulation's first-order expansion, driven by the same
/// per-interval sensor errors, so what it leaves out are products of two errors: each at most
/// ε·X, with ε the largest angular error (attitude, δL, δλ cos L; rad) and X the quantity it
/// multiplies. Relative to a quantity's peak X_q that is ε·X_max/X_q, X_max the largest error
/// of the same kind. With ε < [`EPS_BOUND_RAD`] = 1e-3 rad (asserted below) and peak ratios
/// X_max/X_q below 20 (as here), the neglected terms stay under 1e-3 · 20 = 2% of every peak.
/// One second-order term is worth naming: a rotating-layer axis error a tilts a sensor
/// towards the spin axis, so it reads a·Ω_table, modulated in b; the attitude error it
/// leaves circles at Ω_table with radius a and cones, drifting at ½a²Ω_table about the spin
/// axis — 4e-6 °/h for 4″ at 6°/s, ~0.1% of the heading error here. The model's own
/// approximations are far smaller: the 1-s step (Taylor truncation ~1e-9 relative), the mean
/// C_b^n of an interval (second order in the body's turn per interval), the radii's
/// dependence on δL (e²·δL).
fn assert_prediction_follows(cfg: &SimConfig) {
    let (peak, diff) = peaks_and_differences(cfg);
    for q in 0..N_QUANTITIES {
        let name = QUANTITIES[q].0;
        if peak[q] == 0.0 {
            // A held vertical channel: the model must hold it too.
            assert_eq!(
                diff[q], 0.0,
                "{name}: simulated zero, predicted {}",
                diff[q]
            );
            continue;
        }
        assert!(
            diff[q] <= 0.02 * peak[q],
            "{name}: |sim − pred| up to {:.3e} against a peak of {:.3e} ({:.2}%)",
            diff[q],
            peak[q],
            100.0 * diff[q] / peak[q]
        );
    }
    // ε: the largest angular error, rad.
    let ang = ["roll", "pitch", "heading", "lat"]
        .map(|q| peak[quantity_index(q).unwrap()])
        .into_iter()
        .fold(0.0, f64::max)
        * DEG;
    assert!(
        ang < EPS_BOUND_RAD,
        "largest angular error {ang:.2e} rad: outside the linear regime this test is for"
    );
}

#[test]
fn prediction_follows_the_static_simulation() {
    // Four hours: most of a Schuler-Foucault beat and a sixth of the Earth-rate period.
    let cfg = deterministic("static", VerticalChannel::Fixed, 4.0 * 3600.0);
    assert_prediction_follows(&cfg);
}

#[test]
fn prediction_follows_the_land_simulation_with_a_damped_vertical_channel() {
    let cfg = deterministic("land", VerticalChannel::Damped, 3600.0);
    assert_prediction_follows(&cfg);
}

#[test]
fn prediction_follows_the_air_simulation_through_its_manoeuvres() {
    // Rolls to 30°, coordinated turns, climbs and a dive: F changes with f^n and the attitude
    // report map with roll and pitch, interval by interval; the model follows.
    let cfg = deterministic("air", VerticalChannel::Fixed, 3600.0);
    assert_prediction_follows(&cfg);
}

#[test]
fn prediction_follows_the_traditional_structure_and_other_schedules() {
    use sins_core::{Schedule, Structure};
    // The traditional structure (all sensors rotating) with a 2e-6 °/s table-rate error and
    // 1 ppm gyro scale factors (both leak into z along the spin axis, eq. 2), and the
    // reciprocating (±360° at 6°/s) and indexed (90° steps, 10 s dwell) schedules whose
    // breakpoints the drive splits at, on land.
    let schedules = [
        Schedule::Continuous {
            rate_rps: 6.0 * DEG,
        },
        Schedule::Reciprocating {
            rate_rps: 6.0 * DEG,
            amplitude_rad: 360.0 * DEG,
        },
        Schedule::Indexed {
            rate_rps: 6.0 * DEG,
            step_rad: 90.0 * DEG,
            dwell_s: 10.0,
        },
    ];
    for schedule in schedules {
        let mut cfg = deterministic("land", VerticalChannel::Fixed, 3600.0);
        cfg.turntable.structure = Structure::Traditional;
        cfg.turntable.rate_error_rps = 2e-6 * DEG;
        cfg.turntable.schedule = schedule;
        for g in cfg.imu.errors.gyro.iter_mut() {
            g.scale_factor = 1e-6;
        }
        assert_prediction_follows(&cfg);
    }
}

#[test]
fn prediction_follows_initial_errors() {
    use sins_core::InitialErrors;
    // Initial attitude, velocity and position errors at a non-zero attitude (land profile,
    // heading north, with the sensor errors above): the model starts from the same state as
    // the navigation (Euler offsets → φ₀ = −C_b^n E_b δe, metres → δL, δλ).
    let mut cfg = deterministic("land", VerticalChannel::Damped, 3600.0);
    cfg.nav.initial_errors = InitialErrors {
        attitude_rad: [0.005 * DEG, -0.004 * DEG, 0.02 * DEG],
        velocity_mps: [0.01, -0.02, 0.005],
        position_m: [3.0, -2.0, 1.0],
    };
    assert_prediction_follows(&cfg);
}

#[test]
fn prediction_follows_a_free_vertical_channel() {
    // Twenty minutes of the unstable channel: δh grows as cosh(t/τ), τ = √(R/2g) ≈ 9.5 min,
    // to ≈ (b/(2g/R))·(cosh(t/τ) − 1) ≈ 12 m for the 10 µg z bias — still linear.
    let cfg = deterministic("static", VerticalChannel::Free, 1200.0);
    assert_prediction_follows(&cfg);
}

#[test]
fn prediction_follows_a_calibrated_physical_computer_on_land() {
    // The physical mode navigates g with the computer's rebuilt increments; with the true
    // geometry assumed, their errors are the sensors' errors through the rebuild map K(θ̂)
    // (the fixed z gyro's and the tilted x, y gyros' errors reach the rebuilt z by the
    // geometry), and that is the model's drive in this mode.
    let mut cfg = deterministic("land", VerticalChannel::Fixed, 3600.0);
    cfg.nav.mode = FidelityMode::Physical;
    cfg.turntable.assumed = AssumedGeometry::True;
    assert_prediction_follows(&cfg);
}

/// The regime note fires on the prediction's own size: the uncalibrated computer on the
/// paper's tilts reports the body attitude off by the tilt at once, |C_g^s − I| ≈ 2.3° > the
/// 1.15° of `LINEAR_LIMIT_RAD` (and drifts by Ω(α² + β²)/2 ≈ 10°/h besides); the calibrated
/// one with the same sensors stays at the sensors' ~0.1° and gets no note.
#[test]
fn a_prediction_past_the_linear_regime_is_flagged() {
    use sins_core::analytic::{outside_linear_regime, LINEAR_LIMIT_RAD};
    let mut cfg = deterministic("static", VerticalChannel::Fixed, 60.0);
    cfg.nav.mode = FidelityMode::Physical;
    cfg.turntable.assumed = AssumedGeometry::Nominal;
    let p = predict(&cfg, 1.0, &mut NullPredictionSink, &|| false).unwrap();
    assert!(
        p.largest_angle_rad() > LINEAR_LIMIT_RAD,
        "{}",
        p.largest_angle_rad()
    );
    let note = outside_linear_regime(p.largest_angle_rad()).expect("a note");
    assert!(note.contains("linear model's regime"), "{note}");
    cfg.turntable.assumed = AssumedGeometry::True;
    let p = predict(&cfg, 1.0, &mut NullPredictionSink, &|| false).unwrap();
    assert_eq!(outside_linear_regime(p.largest_angle_rad()), None);
    assert!(outside_linear_regime(f64::NAN).is_some());
}

#[test]
fn a_run_with_its_prediction_is_the_run_alone() {
    let cfg = deterministic("land", VerticalChannel::Fixed, 300.0);
    let alone = run_until(&cfg, 1.0, &mut NullSink, &|| false).unwrap();
    let mut with = Vec::new();
    let (summary, _) = run_with_prediction(
        &cfg,
        1.0,
        &mut |s: &Sample| with.push(s.errors),
        &mut NullPredictionSink,
        &|| false,
    )
    .unwrap();
    assert_eq!(summary, alone);
}

#[test]
fn the_prediction_does_not_depend_on_the_seed_or_the_log_rate() {
    let mut cfg = deterministic("static", VerticalChannel::Fixed, 600.0);
    cfg.imu.errors.gyro[0].white_density = 0.01 * DEG / 60.0;
    let a = predict(&cfg, 1.0, &mut NullPredictionSink, &|| false).unwrap();
    cfg.seed += 17;
    let b = predict(&cfg, 7.0, &mut NullPredictionSink, &|| false).unwrap();
    assert_eq!(a, b);
}

#[test]
fn prediction_follows_accelerometers_on_the_untilted_layer() {
    use sins_core::{Structure, TiltedSensors};
    // With `tilted_sensors = "gyros"` the rotating accelerometers sit on s: the equivalent
    // mode carries their errors through C̄_s^b, a calibrated physical computer through
    // C̄_g^b Ĉ_s^g (and, in the modified structure, the s rebuild of the fixed z), and the
    // model's accelerometer drive and maps must follow, in both structures. (Here the gyro
    // errors dominate, so this checks the whole at 2%; the accelerometer maps themselves are
    // checked exactly by the unit tests of `imu` and `navcomputer`.)
    for (mode, structure) in [
        (FidelityMode::Equivalent, Structure::Modified),
        (FidelityMode::Physical, Structure::Modified),
        (FidelityMode::Physical, Structure::Traditional),
    ] {
        let mut cfg = deterministic("land", VerticalChannel::Fixed, 3600.0);
        cfg.turntable.tilted_sensors = TiltedSensors::Gyros;
        cfg.turntable.structure = structure;
        cfg.nav.mode = mode;
        cfg.turntable.assumed = AssumedGeometry::True;
        if structure == Structure::Traditional {
            // As in the traditional-structure test above: 50 ppm of the 6°/s table rate on
            // the rotating z gyro would be a 1.1°/h unmodulated drift, out of the linear
            // regime within the hour; 1 ppm keeps it in.
            for g in cfg.imu.errors.gyro.iter_mut() {
                g.scale_factor = 1e-6;
            }
        }
        assert_prediction_follows(&cfg);
    }
}

/// The random-error scenario of the Monte Carlo test: static, rotating at 6°/s with the
/// paper's tilts, every random term on (white noise, turn-on bias, Gauss-Markov bias and, for
/// the gyros, a bias random walk), no deterministic error.
const RANDOM_SCENARIO: &str = r#"
name = "mc"
duration_s = 3600.0
seed = 1000

[start]
lat_deg = 20.0
lon_deg = 110.0
height_m = 500.0

[imu]
rate_hz = 20.0

[imu.gyro]
arw_dpsh = [0.005, 0.005, 0.005]
turn_on_dph = [0.01, 0.01, 0.01]
markov_sigma_dph = [0.01, 0.01, 0.01]
markov_tau_s = [600.0, 600.0, 600.0]
bias_rw_dphpsh = [0.001, 0.001, 0.001]

[imu.accel]
vrw_ugpsHz = [10.0, 10.0, 10.0]
turn_on_ug = [20.0, 20.0, 20.0]
markov_sigma_ug = [20.0, 20.0, 20.0]
markov_tau_s = [900.0, 900.0, 900.0]

[turntable]
schedule = "continuous"
rate_dps = 6.0
tilt_gs_deg = [1.2, 1.3, 1.5]

[nav]
mode = "equivalent"
vertical = "fixed"
"#;

/// Quantile of χ²_k by the Wilson-Hilferty approximation, χ²_k ≈ k(1 − 2/(9k) + z√(2/(9k)))³
/// for the standard normal quantile z (relative error below 1e-3 for k ≥ 50 in the tails
/// used here, negligible against the interval's width).
fn chi2_quantile(k: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + z * a.sqrt()).powi(3)
}

/// The quantities the Monte Carlo tests check (lat and lon repeat north and east; horiz and
/// the vertical ones are not Gaussian or are held).
const MC_QUANTITIES: [&str; 7] = [
    "roll",
    "pitch",
    "heading",
    "north",
    "east",
    "vel_east",
    "vel_north",
];

/// Asserts that the final errors `x` of N independent runs of a quantity spread as the
/// predicted 1σ `sigma` says.
///
/// Each final error is a linear function of Gaussian errors (in the linear regime), so it is
/// N(0, σ²); then (N − 1)s²/σ² ~ χ²_{N−1} and √N·m/σ ~ N(0, 1) for the sample standard
/// deviation s and mean m. The [`MC_QUANTITIES`] are tested with two statistics each: for a
/// family-wise false-alarm rate of 1e-3 each two-sided test runs at α = 1e-3/14,
/// z = Φ⁻¹(1 − α/2) = 3.89.
fn assert_spread(q: &str, x: &[f64], sigma: f64) {
    let z = 3.89;
    let n = x.len() as f64;
    let k = n - 1.0;
    let (lo, hi) = (
        (chi2_quantile(k, -z) / k).sqrt(),
        (chi2_quantile(k, z) / k).sqrt(),
    );
    assert!(sigma > 0.0, "{q}: no predicted spread");
    let m = x.iter().sum::<f64>() / n;
    let s = (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / k).sqrt();
    let r = s / sigma;
    assert!(
        r > lo && r < hi,
        "{q}: Monte Carlo spread {s:.4e} is {r:.3} × the predicted 1σ {sigma:.4e}, outside [{lo:.3}, {hi:.3}]"
    );
    assert!(
        m.abs() < z * sigma / n.sqrt(),
        "{q}: Monte Carlo mean {m:.4e} against 1σ/√N = {:.4e}",
        sigma / n.sqrt()
    );
}

#[test]
fn monte_carlo_spread_of_a_cli_sweep_lies_in_the_predicted_confidence_interval() {
    use sinsrot_workspace::{scratch_dir, sinsrot};
    const N: usize = 100;
    let d = scratch_dir("analytic_mc");
    std::fs::write(d.join("mc.toml"), RANDOM_SCENARIO).unwrap();
    let runs = N.to_string();
    let (code, _, err) = sinsrot(
        &d,
        &[
            "sweep",
            "--scenario",
            "mc.toml",
            "--runs",
            &runs,
            "--no-mcap",
            "--analytic",
            "--out",
            "mc",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(d.join("mc").join("summary.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), N);

    // The predicted 1σ as the sweep reports it (`--analytic`), which must be the core's.
    let cfg = Scenario::from_toml_str(RANDOM_SCENARIO)
        .unwrap()
        .to_sim_config();
    let pred = predict(&cfg, 1.0, &mut NullPredictionSink, &|| false).unwrap();
    let column = |key: &str| header.iter().position(|h| *h == key).unwrap();

    // In the linear regime (ε ~ 1e-4 rad here), the seeds independent: see assert_spread.
    for q in MC_QUANTITIES {
        let qi = quantity_index(q).unwrap();
        let unit = QUANTITIES[qi].1;
        let col = column(&format!("final_{q}_err_{unit}"));
        let x: Vec<f64> = rows.iter().map(|r| r[col]).collect();
        let pred_col = column(&format!("pred_sigma_final_{q}_err_{unit}"));
        let sigma = rows[0][pred_col];
        assert_eq!(sigma.to_bits(), pred.sigma_final[qi].to_bits(), "{q}");
        assert!(
            rows.iter().all(|r| r[pred_col] == sigma),
            "{q}: one prediction for all"
        );
        assert_spread(q, &x, sigma);
    }
}

#[test]
fn the_static_closed_form_agrees_with_the_linear_model() {
    use sins_core::analytic::closed_form::{StaticInputs, StaticModel, StaticState};
    use sins_core::equivalent::EquivalentError;
    use sins_core::frames::{Rot, Vec3};
    use sins_core::EarthState;
    // The paper's static case (level, heading 0, 20°N, 6°/s from θ₀ = 0, tilts [1.2°, 1.3°,
    // 1.5°], modified structure) with constant biases only: the closed form is driven by
    // their unmodulated part (eq. 9's exact row and the fixed z gyro) from the start offset
    // of the rotation, the linear model by the full modulated drive along the truth.
    let sc = Scenario::from_toml_str(&scenario_text("static")).unwrap();
    let mut cfg = sc.to_sim_config();
    cfg.duration_s = 4.0 * 3600.0;
    cfg.imu.errors = Default::default();
    let gyro = [0.05 * DPH, -0.03 * DPH, 0.01 * DPH];
    let accel = [50.0 * UG, -30.0 * UG, 20.0 * UG];
    for k in 0..3 {
        cfg.imu.errors.gyro[k].bias = gyro[k];
        cfg.imu.errors.accel[k].bias = accel[k];
    }
    let (st, geo) = (cfg.turntable.structure, cfg.turntable.geometry);
    let ge = EquivalentError::from_geometry(st, &geo, gyro, 0.0);
    let ae = EquivalentError::from_geometry(st, &geo, accel, 0.0);
    let c_b_n = Rot::identity();
    let p0 = cfg.trajectory.start.position;
    let model = StaticModel::new(p0.lat, p0.height);
    let omega_t = 6.0 * DEG;
    let offset = StaticState::modulation_start_offset(&c_b_n, &ge, &ae, 0.0, omega_t).unwrap();
    let sol = model.solve(&offset, &StaticInputs::unmodulated(&c_b_n, &ge, &ae));
    let mut pred = Vec::new();
    predict(
        &cfg,
        1.0,
        &mut |p: &PredictionSample| pred.push(*p),
        &|| false,
    )
    .unwrap();

    // At whole table periods (θ = θ₀) the response is the static solution minus the offset
    // (closed_form::StaticState::modulation_start_offset). Level at heading 0, E_b maps
    // [roll, pitch, heading] rates to ω_nb^b = [pitch, roll, −heading] rates, so the
    // reported δroll = −φ_N, δpitch = −φ_E, δheading = +φ_U.
    let period = 2.0 * std::f64::consts::PI / omega_t;
    let closed = |t: f64| {
        let s = sol.at(t);
        let phi = |k: usize| s.phi_rad[k] - offset.phi_rad[k];
        [
            -phi(1) / DEG,
            -phi(0) / DEG,
            phi(2) / DEG,
            s.d_lat_rad / DEG,
            s.d_lon_rad / DEG,
            s.d_vel_mps[0] - offset.d_vel_mps[0],
            s.d_vel_mps[1] - offset.d_vel_mps[1],
        ]
    };
    let at_periods: Vec<&PredictionSample> = pred
        .iter()
        .filter(|p| (p.t / period - (p.t / period).round()).abs() < 1e-9)
        .collect();
    assert_eq!(at_periods.len(), 241);
    let idx = [0usize, 1, 2, 3, 4, 9, 10];
    let mut peak = [0.0f64; 7];
    for p in &at_periods {
        for (k, &q) in idx.iter().enumerate() {
            peak[k] = peak[k].max(p.mean[q].abs());
        }
    }
    // What the two leave out relative to each other:
    // - the closed form's sphere: the model's north and east channels have the radii r_m and
    //   r_n, δ = (r_n − r_m)/(2R) either side of the closed form's R = √(r_m r_n), so their
    //   Schuler frequencies √(g/r) sit δ/2 either side of ω_s: the Schuler terms drift in
    //   phase by (δ/2)·ω_s·t, and differ in amplitude and in the radius that turns metres
    //   into δL, δλ by δ each: at most δ(2 + ω_s t/2) of a peak;
    // - the next order of the start offset: an initial velocity error up to
    //   v₁ = g|cos_coef_gyro|/Ω_T² (Schuler amplitude v₁ in velocity, v₁/(Rω_s) in tilt and
    //   position angle) and a position offset |cos_coef_accel|/Ω_T².
    let e = EarthState::new(&p0, &Vec3::zeros());
    let r = model.radius_m();
    let delta = (e.r_nh - e.r_mh) / (2.0 * r);
    let ws = model.schuler_rps();
    let v1 = model.gravity_mps2() * ge.cos_coef.norm() / (omega_t * omega_t);
    let pos1 = (v1 / ws + ae.cos_coef.norm() / (omega_t * omega_t)) / r;
    let next_order = [
        v1 / (r * ws) / DEG,
        v1 / (r * ws) / DEG,
        v1 / (r * ws) / DEG,
        pos1 / DEG,
        pos1 / (DEG * e.cos_lat),
        v1,
        v1,
    ];
    let names = [
        "roll",
        "pitch",
        "heading",
        "lat",
        "lon",
        "vel_east",
        "vel_north",
    ];
    for p in &at_periods {
        let cf = closed(p.t);
        for (k, &q) in idx.iter().enumerate() {
            let tol = delta * (2.0 + 0.5 * ws * p.t) * peak[k] + next_order[k];
            let d = (p.mean[q] - cf[k]).abs();
            assert!(
                d <= tol,
                "{} at {} s: linear model {:.5e}, closed form {:.5e}, |Δ| {d:.2e} > {tol:.2e}",
                names[k],
                p.t,
                p.mean[q],
                cf[k]
            );
        }
    }
}

#[test]
fn a_calibrated_physical_computer_removes_the_eq9_leak_and_the_model_says_so() {
    use sins_core::equivalent::EquivalentError;
    // The paper's static case, 1°/h on the rotating x and y gyros only, for 1 h. The
    // equivalent mode (the paper's eq. 7) leaks the exact third row of eq. (9) into z:
    // ε_U = (C_g^s [δω_gx, δω_gy, 0])_z, a heading error (−ε_U/Ω) sin Ωt at rest, level and
    // north (δheading = φ_U there, φ̇_U ∋ −ε_U). A calibrated computer (physical mode with
    // the true geometry) rebuilds the increments with the dual basis of the tilted axes, whose
    // x and y vectors have no z component in case 1, so it does not leak: the heading
    // difference between the two runs is the leak alone. Everything else is common to both
    // (the start offset of the rotation, its coning ½a²Ω_T) and cancels in the difference, up
    // to products of the leak with the other errors, ≤ ε·|leak| with ε the largest angular
    // error (≈ 1e-4 rad here): 1% is far above that.
    let sc = Scenario::from_toml_str(&scenario_text("static")).unwrap();
    let mut cfg = sc.to_sim_config();
    cfg.imu.errors = Default::default();
    cfg.imu.errors.gyro[0].bias = DPH;
    cfg.imu.errors.gyro[1].bias = DPH;
    cfg.turntable.assumed = AssumedGeometry::True;
    let heading = |mode| {
        let mut c = cfg.clone();
        c.nav.mode = mode;
        let (sim, pred) = both(&c);
        (
            sim.last().unwrap().errors.values[2],
            pred.last().unwrap().mean[2],
        )
    };
    let (sim_eq, pred_eq) = heading(FidelityMode::Equivalent);
    let (sim_phys, pred_phys) = heading(FidelityMode::Physical);
    let eps_u = EquivalentError::from_geometry(
        cfg.turntable.structure,
        &cfg.turntable.geometry,
        [DPH, DPH, 0.0],
        0.0,
    )
    .mean
    .z;
    let w = sins_core::OMEGA_IE;
    let t = cfg.duration_s;
    let leak_deg = -(eps_u / w) * (w * t).sin() / DEG;
    for (what, d) in [
        ("simulated", sim_eq - sim_phys),
        ("predicted", pred_eq - pred_phys),
    ] {
        assert!(
            (d - leak_deg).abs() <= 0.01 * leak_deg.abs(),
            "{what}: heading(equivalent) − heading(calibrated physical) = {d:.4e}°, leak {leak_deg:.4e}°"
        );
    }
}

#[test]
fn a_gauss_markov_bias_shorter_than_the_model_step_is_predicted_too() {
    use sins_core::run;
    // τ = 0.2 s against the predictor's 1-s step and 50-ms IMU interval: the bias decorrelates
    // many times inside a step, so what it does to x comes from the noise it receives inside
    // the step, accumulated interval by interval as the sensor draws it. Static, level, 20 min,
    // 100 seeds, checked as in the sweep test (assert_spread).
    const N: usize = 100;
    let mut cfg = sinsrot_workspace::rotating(sinsrot_workspace::base_config(0.0), 6.0);
    cfg.duration_s = 1200.0;
    cfg.imu.rate_hz = 20.0;
    for k in 0..3 {
        let g = &mut cfg.imu.errors.gyro[k];
        g.markov_sigma = 5.0 * DPH;
        g.markov_tau_s = 0.2;
        let a = &mut cfg.imu.errors.accel[k];
        a.markov_sigma = 2000.0 * UG;
        a.markov_tau_s = 0.2;
    }
    let pred = predict(&cfg, 1.0, &mut NullPredictionSink, &|| false).unwrap();
    let mut finals = vec![Vec::with_capacity(N); MC_QUANTITIES.len()];
    // Seeds 1000, 1001, … as in the sweep test (RANDOM_SCENARIO).
    for seed in 0..N as u64 {
        cfg.seed = 1000 + seed;
        let s = run(&cfg, 1.0, &mut NullSink).expect("no self-alignment to fail");
        for (f, q) in finals.iter_mut().zip(MC_QUANTITIES) {
            f.push(s.quantity(q).unwrap().last);
        }
    }
    for (x, q) in finals.iter().zip(MC_QUANTITIES) {
        assert_spread(q, x, pred.sigma_final[quantity_index(q).unwrap()]);
    }
}

/// Sets every calibration residual of `cfg` to `arcsec` (the encoder offset's too) and makes
/// its computer a calibrated physical-mode one.
fn calibrated_with_residuals(mut cfg: SimConfig, arcsec: f64) -> SimConfig {
    cfg.nav.mode = FidelityMode::Physical;
    cfg.turntable.assumed = AssumedGeometry::Calibrated;
    let r = &mut cfg.turntable.residuals;
    r.tilt_gs = [arcsec * ARCSEC; 3];
    r.tilt_sf = [-arcsec * ARCSEC, arcsec * ARCSEC, -arcsec * ARCSEC];
    r.fixed_to_body = [arcsec * ARCSEC, -arcsec * ARCSEC, arcsec * ARCSEC];
    r.encoder[0] = arcsec * ARCSEC;
    cfg
}

/// A calibrated computer with residuals on every angle (60″ each, the encoder offset's too):
/// the errors of its assumed geometry are in the model's drive — the error of the increments it
/// rebuilds from error-free outputs, exact in the residual, and the offset E = C_g^b Ĉ_b^g of
/// the body attitude it reports — so the prediction follows as for the sensor errors, within
/// the 2% derived at [`assert_prediction_follows`]. In the traditional structure the rotating
/// z gyro's 50 ppm scale factor reads the table rate, 50e-6 · 6°/s = 1.1°/h, which takes the
/// heading ~1° in the hour, past that derivation's ε < 1e-3 rad: it is left out there.
#[test]
fn prediction_follows_a_calibrated_computer_with_residuals() {
    use sins_core::Structure;
    for stem in ["static", "air"] {
        for structure in [Structure::Modified, Structure::Traditional] {
            let mut cfg = calibrated_with_residuals(
                deterministic(stem, VerticalChannel::Fixed, 3600.0),
                60.0,
            );
            cfg.turntable.structure = structure;
            if structure == Structure::Traditional {
                cfg.imu.errors.gyro[2].scale_factor = 0.0;
            }
            assert_prediction_follows(&cfg);
        }
    }
    // With the accelerometers on the untilted layer s the computer turns their Δv into g by
    // its assumed Ĉ_s^g, which the residual makes wrong too: the same drive covers it.
    let mut cfg = calibrated_with_residuals(
        deterministic("static", VerticalChannel::Fixed, 3600.0),
        60.0,
    );
    cfg.turntable.tilted_sensors = sins_core::TiltedSensors::Gyros;
    assert_prediction_follows(&cfg);
}

/// An uncalibrated computer (nominal geometry) on a slightly tilted table, aligned: the same
/// drive, now with the whole tilt as the geometry error. Tilts of 0.01°-0.04° keep the
/// reported-attitude offset (≈ the tilt, ≤ 7e-4 rad) and the heading drift Ω(α² + β²)/2
/// (≈ 0.002° in the hour at 6°/s) inside ε < 1e-3 rad, so the 2% holds there as well.
#[test]
fn prediction_follows_an_uncalibrated_computer_on_a_slightly_tilted_table() {
    let mut cfg = deterministic("static", VerticalChannel::Fixed, 3600.0);
    cfg.nav.mode = FidelityMode::Physical;
    cfg.turntable.assumed = AssumedGeometry::Nominal;
    cfg.turntable.geometry.tilt_gs = [0.02 * DEG, 0.03 * DEG, 0.04 * DEG];
    cfg.turntable.geometry.tilt_sf = [0.01 * DEG, -0.01 * DEG, 0.01 * DEG];
    assert_prediction_follows(&cfg);
    // The `body` start takes g through the assumed geometry: φ₀ = −C_b^n ε, which the model
    // starts from, so the reported attitude starts at zero error and g is misaligned by the
    // tilt, which the Schuler loop then works on: the level error swings to about twice the
    // tilt, so half the tilts keep ε < 1e-3 rad.
    cfg.nav.init = sins_core::Initialisation::Body;
    cfg.turntable.geometry.tilt_gs = [0.01 * DEG, 0.015 * DEG, 0.02 * DEG];
    cfg.turntable.geometry.tilt_sf = [0.005 * DEG, -0.005 * DEG, 0.005 * DEG];
    assert_prediction_follows(&cfg);
}

/// A dual-axis table (PSINS's 8-position sequence on a y-outer gimbal, 180° at 6 °/s, 10 s
/// dwells) with every angle of its chain tilted, on land for an hour: the prediction follows
/// within 2% of each peak (the bound of [`assert_prediction_follows`]) in the equivalent mode
/// and for a physical computer that knows its chain, with and without an outer-axis rate
/// error of 2e-6 °/s (which, like the inner one, the encoders see). (A computer that takes
/// this chain for coincident frames errs by the 1.5° tilts, outside the linear regime.)
#[test]
fn prediction_follows_a_dual_axis_table() {
    use sinsrot_workspace::{dual, eight_position, tilt_everything};
    for (mode, assumed, rate_error) in [
        (FidelityMode::Equivalent, AssumedGeometry::Nominal, 0.0),
        (FidelityMode::Physical, AssumedGeometry::True, 0.0),
        (FidelityMode::Physical, AssumedGeometry::True, 2e-6 * DEG),
    ] {
        let mut cfg = tilt_everything(dual(
            deterministic("land", VerticalChannel::Fixed, 3600.0),
            eight_position(6.0, 10.0),
        ));
        cfg.nav.mode = mode;
        cfg.turntable.assumed = assumed;
        cfg.turntable.outer.rate_error_rps = rate_error;
        assert_prediction_follows(&cfg);
    }
}

/// Every preset over 24 h on a static base (10 Hz, PSINS's rate), the chain tilted, constant
/// biases of 0.003 °/h and 30 µg on every axis: the prediction follows the simulation within
/// 2% of every peak (the bound of [`assert_prediction_follows`], whose linear regime these
/// biases keep: the largest angular error, the position error of the 8-position order that
/// its Schuler resonance drives, stays near 8e-4 rad), in the equivalent mode and for a
/// physical computer that knows its chain (but for `dual-continuous`, see below).
#[test]
fn prediction_follows_every_preset_for_a_day() {
    use sins_core::{preset, OuterAxis, SchemePreset};
    use sinsrot_workspace::{base_config, dual, tilt_everything};
    for p in SchemePreset::ALL {
        for (mode, assumed) in [
            (FidelityMode::Equivalent, AssumedGeometry::Nominal),
            (FidelityMode::Physical, AssumedGeometry::True),
        ] {
            let mut cfg = tilt_everything(dual(base_config(0.0), preset(p, OuterAxis::Y)));
            cfg.duration_s = 86_400.0;
            cfg.imu.rate_hz = 10.0;
            if p == SchemePreset::DualContinuous && mode == FidelityMode::Physical {
                // Navigating g while both axes turn at once, the two-sample coning and sculling
                // corrections leave a truncation of order (T³/24)·Ω³ per second
                // (tests/dual_axis.rs): at 10 Hz 1e-5° and 7 m in the day with ideal sensors,
                // the size of what these biases leave on this scheme, and no sensor error, so
                // not in the model. At 50 Hz it is 125 times smaller (7.7e-8°, 1.5 cm in the
                // day), below 2% of every peak, so this case runs at 50 Hz.
                cfg.imu.rate_hz = 50.0;
            }
            for k in 0..3 {
                cfg.imu.errors.gyro[k].bias = 0.003 * DPH;
                cfg.imu.errors.accel[k].bias = 30.0 * UG;
            }
            cfg.nav.mode = mode;
            cfg.turntable.assumed = assumed;
            assert_prediction_follows_to_second_order(&cfg, &format!("{p} {mode:?}"));
        }
    }
}

/// [`assert_prediction_follows`] for runs in which some quantity's peak is far below the
/// others of its kind (a roll error of 3e-5° beside a 0.02° heading error): the neglected
/// products of two errors are each at most ε·X_max (ε the largest angular error, X_max the
/// largest error of the same kind), so a quantity may differ by 2% of its peak or by
/// 2·ε·X_max (two such products), whichever is larger. Kinds: attitude (roll, pitch,
/// heading), latitude and longitude, positions, velocities.
fn assert_prediction_follows_to_second_order(cfg: &SimConfig, what: &str) {
    let (peak, diff) = peaks_and_differences(cfg);
    let ang = ["roll", "pitch", "heading", "lat"]
        .map(|q| peak[quantity_index(q).unwrap()])
        .into_iter()
        .fold(0.0, f64::max)
        * DEG;
    assert!(
        ang < EPS_BOUND_RAD,
        "{what}: largest angular error {ang:.2e} rad"
    );
    let kinds: [&[usize]; 4] = [&[0, 1, 2], &[3, 4], &[5, 6, 7, 8], &[9, 10, 11]];
    for kind in kinds {
        let x_max = kind.iter().map(|&q| peak[q]).fold(0.0, f64::max);
        for &q in kind {
            let tol = (0.02 * peak[q]).max(2.0 * ang * x_max);
            assert!(
                diff[q] <= tol,
                "{what}: {}: |sim − pred| up to {:.3e} against a peak of {:.3e} (tolerance {tol:.3e})",
                QUANTITIES[q].0,
                diff[q],
                peak[q]
            );
        }
    }
}
