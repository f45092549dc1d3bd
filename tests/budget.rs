//! The error budget (`sins_core::budget`): its rows add up to the full prediction, and each
//! row agrees with its source simulated alone.

use sins_core::analytic::NullPredictionSink;
use sins_core::budget::{analyse, chi2_interval, Kind};
use sins_core::predict;
use sins_core::tolerance::{sequential, Series};
use sins_core::FidelityMode;
use sins_core::SimConfig;
use sins_core::{AssumedGeometry, Structure};
use sins_core::{ARCSEC, DEG, DPH, UG};
use sins_core::{N_QUANTITIES, QUANTITIES};
use sinsrot_workspace::{base_config, dual, eight_position, rotating, tilt_everything};

/// A 300-s run on a tilted, rotating table with one of every kind of source, chosen so that
/// the model is exactly additive in them: no sensor has both a scale factor and an axis
/// error (their product is the only second-order term of a sensor's error,
/// k·(y_along − y_nominal)), and in the equivalent mode the geometry enters the drive only
/// through the maps C_g^b(θ(t)) of the true table, which every source shares (the operating
/// point). So the rows' means add to the full mean, and the sources being independent, their
/// variances to the full variance, up to rounding (~1e-13 relative).
fn additive(structure: Structure) -> SimConfig {
    let mut c = rotating(base_config(0.0), 6.0);
    c.duration_s = 300.0;
    let t = &mut c.turntable;
    t.structure = structure;
    t.geometry.tilt_gs = [1.2 * DEG, 1.3 * DEG, 1.5 * DEG];
    t.geometry.tilt_sf = [0.1 * DEG, -0.2 * DEG, 0.0];
    t.rate_error_rps = 0.01 * DEG;
    let e = &mut c.imu.errors;
    for k in 0..3 {
        e.gyro[k].bias = (0.1 + 0.05 * k as f64) * DPH;
        e.accel[k].bias = (100.0 - 40.0 * k as f64) * UG;
    }
    e.gyro[0].scale_factor = 30e-6;
    e.gyro[1].misalignment = [5.0 * ARCSEC, -3.0 * ARCSEC];
    e.accel[2].scale_factor = 50e-6;
    e.accel[0].misalignment = [4.0 * ARCSEC, 4.0 * ARCSEC];
    e.gyro[2].turn_on_sigma = 0.05 * DPH;
    e.gyro[0].white_density = 0.01 * DEG / 60.0;
    e.gyro[1].bias_rw = 0.02 * DPH / 60.0;
    e.accel[0].markov_sigma = 200.0 * UG;
    e.accel[0].markov_tau_s = 60.0;
    e.accel[2].white_density = 20.0 * UG;
    c.nav.initial_errors.attitude_rad = [0.0, 0.0, 0.01 * DEG];
    c.nav.initial_errors.velocity_mps = [0.05, 0.0, 0.0];
    c
}

fn map(n: usize, f: &(dyn Fn(usize) -> Series + Sync)) -> Vec<Series> {
    sequential(n, f)
}

/// The geometry interaction row's heading peak is at most 10·r_max times the sum of the
/// geometry rows' (the residuals' products are ~r_max of the rows, an O(1) coefficient times
/// r; a 10× margin), r_max the largest residual, rad.
fn assert_geometry_interaction_is_second_order(b: &sins_core::budget::Budget, r_max_rad: f64) {
    let geo: f64 = b
        .rows
        .iter()
        .filter(|r| r.entry.key.starts_with("turntable."))
        .map(|r| r.max[2])
        .sum();
    let inter = b
        .rows
        .iter()
        .find(|r| r.entry.label == "geometry interaction")
        .unwrap()
        .max[2];
    assert!(
        inter <= 10.0 * r_max_rad * geo,
        "{inter} against {geo}·10·{r_max_rad}"
    );
}

/// The budget's totals and rows against the full prediction of [`sins_core::analytic` predictor
/// (an independent code path: one drive, one joint covariance) at the end.
fn assert_superposition(cfg: &SimConfig) {
    let b = analyse(cfg, cfg.duration_s, 8, None, &map, &|| false).unwrap();
    let full = predict(cfg, 1.0, &mut NullPredictionSink, &|| false).unwrap();
    let mut sum = [0.0; N_QUANTITIES];
    let mut var = [0.0; N_QUANTITIES];
    for r in &b.rows {
        for q in 0..N_QUANTITIES {
            match r.entry.kind {
                Kind::Sigma => var[q] += r.at[q] * r.at[q],
                _ => sum[q] += r.at[q],
            }
        }
    }
    for q in 0..N_QUANTITIES {
        if q == 8 {
            continue; // horiz is not linear: checked through north and east
        }
        let want = full.mean.stats[q].last;
        let scale = full.mean.stats[q].max.abs().max(1e-300);
        assert!(
            (sum[q] - want).abs() <= 1e-9 * scale,
            "{}: Σ rows {} against the full mean {want}",
            QUANTITIES[q].0,
            sum[q]
        );
        let s = var[q].sqrt();
        let want = full.sigma_final[q];
        assert!(
            (s - want).abs() <= 1e-9 * want.max(1e-300),
            "{}: RSS {s} against the full 1σ {want}",
            QUANTITIES[q].0
        );
    }
}

#[test]
fn budget_rows_add_up_to_the_full_prediction() {
    for st in [Structure::Modified, Structure::Traditional] {
        let cfg = additive(st);
        let b = analyse(&cfg, 300.0, 8, None, &map, &|| false).unwrap();
        // The sources: 6 biases, 2 scale factors, 2 misalignments, 5 random, 2 initial,
        // and the rate error where it acts alone (traditional: the rotating z gyro);
        // no sensor product row (no sensor has both).
        let want = 17 + usize::from(st == Structure::Traditional);
        assert_eq!(
            b.rows.len(),
            want,
            "{:?}",
            b.rows.iter().map(|r| &r.entry.label).collect::<Vec<_>>()
        );
        assert!(b.rows.iter().all(|r| r.entry.kind != Kind::Interaction));
        // Sorted by the largest horizontal contribution.
        assert!(b.rows.windows(2).all(|w| w[0].max[8] >= w[1].max[8]));
        assert_superposition(&cfg);
    }
}

/// The physical mode with a calibrated computer and a sensor with both a scale factor and an
/// axis error: the rows now include the two interaction rows (the sensor products and the
/// geometry interaction), which make the sum exact again — what this checks is that the
/// main pass's sensor and table columns split the physical-mode drive of the full
/// prediction (the computer's maps K(θ̂), its geometric drive and reporting offset).
#[test]
fn physical_mode_rows_with_their_interactions_add_up_to_the_full_prediction() {
    let mut cfg = additive(Structure::Modified);
    cfg.nav.mode = FidelityMode::Physical;
    let t = &mut cfg.turntable;
    t.assumed = AssumedGeometry::Calibrated;
    t.residuals.tilt_gs = [60.0 * ARCSEC, -40.0 * ARCSEC, 30.0 * ARCSEC];
    t.residuals.encoder[0] = 20.0 * ARCSEC;
    cfg.imu.errors.gyro[1].scale_factor = 40e-6;
    let b = analyse(&cfg, 300.0, 2, None, &map, &|| false).unwrap();
    let labels: Vec<&str> = b.rows.iter().map(|r| r.entry.label.as_str()).collect();
    assert!(
        labels.contains(&"scale factor × misalignment"),
        "{labels:?}"
    );
    assert!(labels.contains(&"geometry interaction"), "{labels:?}");
    assert!(
        labels.contains(&"g-s γ (calibration residual)"),
        "{labels:?}"
    );
    // The products are second order: the sensor products are k times the misalignment
    // row (k = 40 ppm), the geometry interaction the residuals' products, ~r_max = 3e-4 of
    // the geometry rows (an O(1) coefficient times r; 10× margin).
    let row = |l: &str| b.rows.iter().find(|r| r.entry.label == l).unwrap();
    let mis = row("gyro y misalignment").max[2];
    assert!(row("scale factor × misalignment").max[2] <= 40e-6 * mis * 1.000001 + 1e-15);
    assert_geometry_interaction_is_second_order(&b, 60.0 * ARCSEC);
    assert_superposition(&cfg);
}

/// `--verify`: each deterministic source simulated alone (less the table alone) agrees with
/// its prediction within 2% of its peak (the model follows the simulation to ~0.1% in this
/// regime, tests/analytic.rs), and each random source's spread over 40 seeds lies inside the
/// 99% χ² interval (39 degrees of freedom) around its predicted σ at the end.
#[test]
fn verified_rows_agree_with_their_sources_simulated_alone() {
    let mut cfg = additive(Structure::Modified);
    cfg.duration_s = 120.0;
    // Fewer random sources keep the Monte Carlo short: 2 × 40 runs of 120 s.
    let e = &mut cfg.imu.errors;
    e.gyro[0].white_density = 0.0;
    e.gyro[1].bias_rw = 0.0;
    e.accel[2].white_density = 0.0;
    let b = analyse(&cfg, 120.0, 2, Some(40), &map, &|| false).unwrap();
    // Against the tabulated quantiles χ²_{0.005, 39} = 19.996 and χ²_{0.995, 39} = 65.476
    // (Abramowitz & Stegun 26.4): Wilson-Hilferty is within 1% of them at 39 dof.
    let (lo, hi) = chi2_interval(40);
    let (want_lo, want_hi) = ((19.996f64 / 39.0).sqrt(), (65.476f64 / 39.0).sqrt());
    assert!(
        (lo - want_lo).abs() < 0.01 * want_lo,
        "{lo} against {want_lo}"
    );
    assert!(
        (hi - want_hi).abs() < 0.01 * want_hi,
        "{hi} against {want_hi}"
    );
    let mut checked = 0;
    for r in &b.rows {
        match r.entry.kind {
            Kind::Interaction => assert_eq!(r.agrees, None),
            _ => {
                assert_eq!(r.agrees, Some(true), "{:?}", r);
                checked += 1;
            }
        }
    }
    assert_eq!(checked, b.rows.len());
}

/// One geometry error (a calibrated computer with one residual, g-s γ): its row is the main
/// pass's table column, there is no geometry interaction, and the rows still add up to the
/// full prediction. δγ turns the reported heading by itself (docs/analytic.md §6.4): at the
/// end the row's heading is −δγ to first order, within 1% (the remainder is the Earth-rate
/// coupling of a 300-s attitude error, ~Ω·t ≈ 2e-2 of it at most, with most of it in roll
/// and pitch; 1% is generous against the ~1e-3 seen in tests/analytic.rs).
#[test]
fn a_single_geometry_error_is_its_own_row_without_interaction() {
    let mut cfg = additive(Structure::Modified);
    cfg.nav.mode = FidelityMode::Physical;
    cfg.turntable.assumed = AssumedGeometry::Calibrated;
    cfg.turntable.residuals.tilt_gs = [0.0, 0.0, 30.0 * ARCSEC];
    let b = analyse(&cfg, 300.0, 2, None, &map, &|| false).unwrap();
    assert!(b
        .rows
        .iter()
        .all(|r| r.entry.label != "geometry interaction"));
    let g = b
        .rows
        .iter()
        .find(|r| r.entry.key == "turntable.tilt_gs_deg[2]")
        .unwrap();
    let want = 30.0 / 3600.0;
    assert!(
        (g.at[2].abs() - want).abs() < 0.01 * want,
        "heading {} against ±{want}",
        g.at[2]
    );
    assert_superposition(&cfg);
}

/// `--verify` in the physical mode with a calibrated computer: each residual alone (a
/// computer of its own) and each sensor source on the calibrated table (less the table
/// alone) agree with their predictions within 2% of their peak, as in the equivalent mode
/// (tests/analytic.rs has the model within ~0.1% of a calibrated physical computer), on the
/// horizontal error. Not on every quantity: a source that hardly moves one (the gyro y axis
/// error's heading, 3e-2″) is met there by the product the linear model drops of its own
/// attitude error (2.4e-5 rad) with the table's (γ's 1.5e-4 rad), ~4e-9 rad = 7e-4″, which
/// is 2% of that tiny peak (docs/budget.md).
#[test]
fn verified_physical_mode_rows_agree_with_their_sources_simulated_alone() {
    let mut cfg = additive(Structure::Modified);
    cfg.duration_s = 120.0;
    cfg.nav.mode = FidelityMode::Physical;
    let t = &mut cfg.turntable;
    t.assumed = AssumedGeometry::Calibrated;
    t.residuals.tilt_gs = [60.0 * ARCSEC, -40.0 * ARCSEC, 30.0 * ARCSEC];
    t.residuals.encoder[0] = 20.0 * ARCSEC;
    // Deterministic sources only: the Monte Carlo part is the equivalent-mode test's.
    for s in cfg
        .imu
        .errors
        .gyro
        .iter_mut()
        .chain(cfg.imu.errors.accel.iter_mut())
    {
        s.turn_on_sigma = 0.0;
        s.markov_sigma = 0.0;
        s.white_density = 0.0;
        s.bias_rw = 0.0;
    }
    let b = analyse(&cfg, 120.0, 8, Some(2), &map, &|| false).unwrap();
    let geometry = b
        .rows
        .iter()
        .filter(|r| r.entry.key.starts_with("turntable.") && r.entry.kind == Kind::Mean)
        .count();
    assert_eq!(geometry, 4, "three g-s residuals and the encoder's");
    for r in &b.rows {
        if r.entry.kind == Kind::Mean {
            assert_eq!(r.agrees, Some(true), "{r:?}");
        }
    }
}

/// [`additive`]'s sources on a dual-axis table turned by the 8-position sequence (12 s steps:
/// 180° in 10 s, 2 s dwells; a 96-s cycle), every angle of the chain tilted, and a rate error
/// on each axis. Still exactly additive in the equivalent mode: both rate errors are parts of
/// one table drive at the same operating point (each along its own axis,
/// `imu::EquivalentDrive::table_outer_b`), and the sensor errors are carried by the true
/// chain's C̄_g^b(θ_o, θ_i), which every source shares.
fn dual_additive(rate_error_dps: f64) -> SimConfig {
    let mut c = tilt_everything(dual(
        additive(Structure::Traditional),
        eight_position(18.0, 2.0),
    ));
    c.turntable.rate_error_rps = rate_error_dps * DEG;
    c.turntable.outer.rate_error_rps = -0.7 * rate_error_dps * DEG;
    c
}

#[test]
fn dual_axis_rows_with_both_rate_errors_add_up_to_the_full_prediction() {
    let cfg = dual_additive(0.01);
    assert!(cfg.turntable.is_dual());
    let b = analyse(&cfg, 300.0, 8, None, &map, &|| false).unwrap();
    let labels: Vec<&str> = b.rows.iter().map(|r| r.entry.label.as_str()).collect();
    // The 17 sensor and initial rows of `additive`, and one rate error per axis.
    assert_eq!(b.rows.len(), 19, "{labels:?}");
    assert!(labels.contains(&"table rate error"), "{labels:?}");
    assert!(labels.contains(&"outer rate error"), "{labels:?}");
    assert!(b.rows.iter().all(|r| r.entry.kind != Kind::Interaction));
    // The outer rate error does something: a heading or level error of its own.
    let outer = b.rows.iter().find(|r| r.entry.label == "outer rate error");
    assert!(outer.unwrap().max[..3].iter().any(|&x| x > 1e-6));
    assert_superposition(&cfg);
}

/// The physical mode on the dual-axis table with a calibrated computer: the outer bearing's
/// tilt residuals, the outer encoder's offset residual and its scale factor are geometry rows
/// like the inner axis's (each a computer of its own), and with the geometry interaction the
/// rows add up to the full prediction.
fn dual_physical() -> SimConfig {
    let mut cfg = dual_additive(0.01);
    cfg.nav.mode = FidelityMode::Physical;
    let t = &mut cfg.turntable;
    t.assumed = AssumedGeometry::Calibrated;
    t.residuals.tilt_gs = [0.0, 0.0, 30.0 * ARCSEC];
    t.residuals.tilt_outer = [40.0 * ARCSEC, -30.0 * ARCSEC, 20.0 * ARCSEC];
    t.residuals.encoder[1] = 25.0 * ARCSEC;
    t.outer.encoder.scale_factor = 30e-6;
    cfg
}

#[test]
fn dual_axis_physical_rows_of_the_outer_gimbal_add_up_to_the_full_prediction() {
    let cfg = dual_physical();
    let b = analyse(&cfg, 300.0, 2, None, &map, &|| false).unwrap();
    let labels: Vec<&str> = b.rows.iter().map(|r| r.entry.label.as_str()).collect();
    for want in [
        "outer a (calibration residual)",
        "outer b (calibration residual)",
        "outer c (calibration residual)",
        "outer encoder offset (calibration residual)",
        "outer encoder scale factor",
        "g-s γ (calibration residual)",
        "geometry interaction",
    ] {
        assert!(labels.contains(&want), "{want} not in {labels:?}");
    }
    // No rate-error rows: the physical computer's encoders measure the real angles.
    assert!(
        !labels.iter().any(|l| l.contains("rate error")),
        "{labels:?}"
    );
    // The interaction is second order: the residuals' products, ~r_max = 40″ = 2e-4 of the
    // geometry rows (an O(1) coefficient times r; 10× margin, as for one axis).
    assert_geometry_interaction_is_second_order(&b, 40.0 * ARCSEC);
    assert_superposition(&cfg);
}

/// `--verify` of the dual-axis rows, 120 s, deterministic sources only: in the equivalent
/// mode each rate error simulated with the other axis's off, in the physical mode each outer
/// gimbal error with a computer of its own, agree with their predictions within 2% of their
/// peak (the products the model drops: the other axis's rate error moves
/// the direction of this one's by ≤ 1e-4°/s · 120 s = 0.012°, 2e-4 rad, a 2e-4 relative
/// change; the residuals' products ~2e-4, as above). Rate errors of 1e-4 °/s keep the attitude
/// errors at arcseconds, inside the linear regime.
#[test]
fn verified_dual_axis_rows_agree_with_their_sources_simulated_alone() {
    let deterministic = |mut c: SimConfig| {
        c.duration_s = 120.0;
        for s in c
            .imu
            .errors
            .gyro
            .iter_mut()
            .chain(c.imu.errors.accel.iter_mut())
        {
            s.turn_on_sigma = 0.0;
            s.markov_sigma = 0.0;
            s.white_density = 0.0;
            s.bias_rw = 0.0;
        }
        c
    };
    let mut phys = dual_physical();
    phys.turntable.rate_error_rps = 1e-4 * DEG;
    phys.turntable.outer.rate_error_rps = -0.7e-4 * DEG;
    // Sorted by (and so verified on) the horizontal error in the equivalent mode, by the
    // heading in the physical one: a traditional computer navigates g with the raw
    // increments, so there the geometry's errors are in its reported attitude alone. And on
    // the horizontal error in the physical mode, where the geometry rows predict none: the
    // simulated runs, less the known table's (`budget::known_table`), show none to rounding
    // either (without that reference, the rate steps' coning error, ~1e-3 m, would show).
    let phys = deterministic(phys);
    for (cfg, want, sort) in [
        (deterministic(dual_additive(1e-4)), 2, 8),
        (phys.clone(), 6, 2),
        (phys, 6, 8),
    ] {
        let b = analyse(&cfg, 120.0, sort, Some(2), &map, &|| false).unwrap();
        let table: Vec<&str> = b
            .rows
            .iter()
            .filter(|r| r.entry.key.starts_with("turntable.") && r.entry.kind == Kind::Mean)
            .map(|r| r.entry.label.as_str())
            .collect();
        assert_eq!(table.len(), want, "{table:?}");
        for r in &b.rows {
            if r.entry.key.starts_with("turntable.")
                && (cfg.nav.mode, sort) != (FidelityMode::Physical, 8)
            {
                // Each table row moves the sort quantity well above the floor of 1e-9 of
                // the largest row: its agreement is a comparison, not the floor.
                let largest = b.rows.iter().map(|r| r.max[sort]).fold(0.0, f64::max);
                assert!(r.max[sort] > 1e-6 * largest, "{r:?}");
            }
            if r.entry.kind == Kind::Mean {
                assert_eq!(r.agrees, Some(true), "{r:?}");
            }
        }
    }
}

/// An encoder's resolution (its quantization step) is an error of the table that no
/// calibration removes: in the physical mode each encoder's is a row of its own (a computer
/// that knows the table, the readings quantized), and the rows still add up to the full
/// prediction, which quantizes (`assert_superposition`: an independent code path). Every
/// other table row is taken with continuous readings: the residuals' rows are, bit for bit,
/// those of the same scenario without the resolution. A 6 °/s turn moves 432″ an interval,
/// no multiple of the 7″ line, so the readings' errors differ from instant to instant and
/// the row is not nil. And it is finite: a reading within rounding of the true angle
/// (E = I to rounding) made the reporting offset acos(> 1) = NaN before.
#[test]
fn an_encoder_resolution_is_a_row_of_its_own() {
    let analysed = |cfg: &SimConfig| analyse(cfg, 300.0, 2, None, &map, &|| false).unwrap();
    let check = |cfg: &SimConfig, want: &[&str], interaction: bool| {
        let b = analysed(cfg);
        let labels: Vec<&str> = b.rows.iter().map(|r| r.entry.label.as_str()).collect();
        for w in want {
            assert!(labels.contains(w), "{w} not in {labels:?}");
        }
        assert_eq!(
            labels.contains(&"geometry interaction"),
            interaction,
            "{labels:?}"
        );
        let row = b
            .rows
            .iter()
            .find(|r| r.entry.key == "turntable.encoder_resolution_arcsec")
            .unwrap();
        assert_eq!(row.entry.label, "encoder resolution");
        assert_eq!(row.entry.value, "7 ″");
        assert!(
            row.max.iter().chain(&row.at).all(|x| x.is_finite()),
            "{row:?}"
        );
        assert!(row.max[2] > 0.0 && row.max[8] > 0.0, "{row:?}");
        assert_superposition(cfg);
        b
    };
    // Alone: the table column is its row.
    let mut cfg = additive(Structure::Modified);
    cfg.nav.mode = FidelityMode::Physical;
    cfg.turntable.assumed = AssumedGeometry::True;
    cfg.turntable.encoder.resolution_rad = 7.0 * ARCSEC;
    check(&cfg, &["encoder resolution"], false);
    // Beside two residuals: rows of their own, and the interaction second order.
    cfg.turntable.assumed = AssumedGeometry::Calibrated;
    cfg.turntable.residuals.tilt_gs = [60.0 * ARCSEC, 0.0, 30.0 * ARCSEC];
    let b = check(
        &cfg,
        &[
            "encoder resolution",
            "g-s α (calibration residual)",
            "g-s γ (calibration residual)",
        ],
        true,
    );
    assert_geometry_interaction_is_second_order(&b, 60.0 * ARCSEC);
    let mut continuous = cfg.clone();
    continuous.turntable.encoder.resolution_rad = 0.0;
    let c = analysed(&continuous);
    for key in ["turntable.tilt_gs_deg[0]", "turntable.tilt_gs_deg[2]"] {
        let of = |b: &sins_core::budget::Budget| {
            let r = b.rows.iter().find(|r| r.entry.key == key).unwrap();
            r.max
                .iter()
                .chain(&r.at)
                .map(|x| x.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(of(&b), of(&c), "{key}");
    }
}

/// On a dual-axis table each encoder's resolution is a row, the outer one's beside the
/// outer gimbal's residuals, and the rows add up to the full prediction. The whole IMU sits
/// on the inner gimbal and the computer navigates its frame, so the readings only turn the
/// reported attitude: by the reading's error, at most half a line (about the inner axis,
/// or the outer one), and never the velocity or the position. Each Euler angle of a
/// rotation δ is at most δ to first order; the second-order part is ~δ·(the chain's tilts
/// and the attitude, ≤ 0.05 rad here), so 1% covers it with room.
#[test]
fn dual_axis_encoder_resolutions_are_rows_of_their_own() {
    let mut cfg = dual_physical();
    cfg.turntable.encoder.resolution_rad = 5.0 * ARCSEC;
    cfg.turntable.outer.encoder.resolution_rad = 9.0 * ARCSEC;
    let b = analyse(&cfg, 300.0, 2, None, &map, &|| false).unwrap();
    for (key, label, value, line_arcsec) in [
        (
            "turntable.encoder_resolution_arcsec",
            "encoder resolution",
            "5 ″",
            5.0,
        ),
        (
            "turntable.outer_encoder_resolution_arcsec",
            "outer encoder resolution",
            "9 ″",
            9.0,
        ),
    ] {
        let row = b.rows.iter().find(|r| r.entry.key == key).unwrap();
        assert_eq!(
            (row.entry.label.as_str(), row.entry.value.as_str()),
            (label, value)
        );
        let half_line_deg = 0.5 * line_arcsec / 3600.0;
        let attitude = row.max[..3].iter().fold(0.0f64, |m, x| m.max(*x));
        assert!(
            attitude > 0.0 && attitude <= 1.01 * half_line_deg,
            "{label}: largest attitude error {attitude}° against half a line {half_line_deg}°"
        );
        assert!(row.max[3..].iter().all(|x| *x == 0.0), "{row:?}");
    }
    assert_geometry_interaction_is_second_order(&b, 40.0 * ARCSEC);
    assert_superposition(&cfg);
}
