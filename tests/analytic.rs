//! The analytic model against the simulation (issue 5): the linear error-state model driven by
//! the equivalent sensor errors must predict what the engine simulates, where the
//! linearization holds, and its covariance must predict the Monte Carlo spread.

use sins_core::analytic::{predict, run_with_prediction, NullPredictionSink, PredictionSample};
use sins_core::errors::{quantity_index, N_QUANTITIES, QUANTITIES};
use sins_core::math::{ARCSEC, DEG, DPH, UG};
use sins_core::nav::{FidelityMode, VerticalChannel};
use sins_core::scenario::Scenario;
use sins_core::sim::{run_until, NullSink, Sample, SimConfig};
use sins_core::turntable::AssumedGeometry;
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

/// Asserts that the prediction follows the simulation within 2% of each quantity's peak (the
/// issue's bound), after checking that the run stays where theory says 2% must hold.
///
/// The model is the simulation's first-order expansion, driven by the same per-interval
/// sensor errors, so what it leaves out are products of two errors: each at most ε·X, with ε
/// the largest angular error (attitude, δL, δλ cos L; rad) and X the quantity it multiplies.
/// Relative to a quantity's peak X_q that is ε·X_max/X_q, X_max the largest error of the same
/// kind, which for ε < `eps_bound` = 1e-3 rad and peak ratios below 20 (as here) stays under
/// 2%. One second-order term is worth naming: a rotating-layer axis error a tilts a sensor
/// towards the spin axis, so it reads a·Ω_table, modulated in b; the attitude error it
/// leaves circles at Ω_table with radius a and cones, drifting at ½a²Ω_table about the spin
/// axis — 4e-6 °/h for 4″ at 6°/s, ~0.1% of the heading error here. The model's own
/// approximations are far smaller: the 1-s step (Taylor truncation ~1e-9 relative), the mean
/// C_b^n of an interval (second order in the body's turn per interval), the radii's
/// dependence on δL (e²·δL).
fn assert_follows(sim: &[Sample], pred: &[PredictionSample], eps_bound: f64) {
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
        ang < eps_bound,
        "largest angular error {ang:.2e} rad: outside the linear regime this test is for"
    );
}

#[test]
fn prediction_follows_the_static_simulation() {
    // Four hours: most of a Schuler-Foucault beat and a sixth of the Earth-rate period.
    let cfg = deterministic("static", VerticalChannel::Fixed, 4.0 * 3600.0);
    let (sim, pred) = both(&cfg);
    assert_follows(&sim, &pred, 1e-3);
}

#[test]
fn prediction_follows_the_land_simulation_with_a_damped_vertical_channel() {
    let cfg = deterministic("land", VerticalChannel::Damped, 3600.0);
    let (sim, pred) = both(&cfg);
    assert_follows(&sim, &pred, 1e-3);
}

#[test]
fn prediction_follows_a_free_vertical_channel() {
    // Twenty minutes of the unstable channel: δh grows as cosh(t/τ), τ = √(R/2g) ≈ 9.5 min,
    // to ≈ (b/(2g/R))·(cosh(t/τ) − 1) ≈ 12 m for the 10 µg z bias — still linear.
    let cfg = deterministic("static", VerticalChannel::Free, 1200.0);
    let (sim, pred) = both(&cfg);
    assert_follows(&sim, &pred, 1e-3);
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
    assert_eq!(sins_core::analytic::caveat(&cfg), None);
    let (sim, pred) = both(&cfg);
    assert_follows(&sim, &pred, 1e-3);
}

#[test]
fn an_uncalibrated_physical_computer_is_flagged_as_outside_the_model() {
    let mut cfg = deterministic("static", VerticalChannel::Fixed, 60.0);
    cfg.nav.mode = FidelityMode::Physical;
    cfg.turntable.assumed = AssumedGeometry::Nominal;
    let note = sins_core::analytic::caveat(&cfg).expect("a caveat");
    assert!(note.contains("assumed_geometry"), "{note}");
    // Without tilts nominal is the truth: no caveat.
    cfg.turntable.geometry = sins_core::turntable::Geometry::nominal();
    assert_eq!(sins_core::analytic::caveat(&cfg), None);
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

    let cfg = Scenario::from_toml_str(RANDOM_SCENARIO)
        .unwrap()
        .to_sim_config();
    let pred = predict(&cfg, 1.0, &mut NullPredictionSink, &|| false).unwrap();

    // Each final error at 1 h is a linear function of Gaussian errors (in the linear regime:
    // ε ~ 1e-4 rad here), so it is N(0, σ²) with σ the prediction; the N runs are
    // independent (different seeds). Then (N − 1)s²/σ² ~ χ²_{N−1} and √N·m/σ ~ N(0, 1) for
    // the sample standard deviation s and mean m. Seven quantities are tested, two
    // statistics each: for a family-wise false-alarm rate of 1e-3 each two-sided test runs
    // at α = 1e-3/14, z = Φ⁻¹(1 − α/2) = 3.89.
    let z = 3.89;
    let k = (N - 1) as f64;
    let (lo, hi) = (
        (chi2_quantile(k, -z) / k).sqrt(),
        (chi2_quantile(k, z) / k).sqrt(),
    );
    for q in [
        "roll",
        "pitch",
        "heading",
        "north",
        "east",
        "vel_east",
        "vel_north",
    ] {
        let qi = quantity_index(q).unwrap();
        let key = format!("final_{q}_err_{}", QUANTITIES[qi].1);
        let col = header.iter().position(|h| *h == key).unwrap();
        let x: Vec<f64> = rows.iter().map(|r| r[col]).collect();
        let m = x.iter().sum::<f64>() / N as f64;
        let s = (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / k).sqrt();
        let sigma = pred.sigma_final[qi];
        assert!(sigma > 0.0, "{q}: no predicted spread");
        let r = s / sigma;
        assert!(
            r > lo && r < hi,
            "{q}: Monte Carlo spread {s:.4e} is {r:.3} × the predicted 1σ {sigma:.4e}, outside [{lo:.3}, {hi:.3}]"
        );
        assert!(
            m.abs() < z * sigma / (N as f64).sqrt(),
            "{q}: Monte Carlo mean {m:.4e} against 1σ/√N = {:.4e}",
            sigma / (N as f64).sqrt()
        );
    }
}
