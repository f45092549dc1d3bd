//! The budget's own tests: the lockstep passes and the sources' rows.

use super::*;
use crate::scenario::Shipped;

fn bits(c: &ColumnStats) -> Vec<u64> {
    [c.max_abs, c.at, c.last]
        .iter()
        .flatten()
        .map(|x| x.to_bits())
        .collect()
}

/// One pass on its own truth, every point of its Table column kept.
fn alone(c: &SimConfig, sources: &[Source], at_s: f64) -> (SourcePrediction, Vec<[f64; 12]>) {
    let mut truth = TruthGenerator::new(&c.trajectory, c.dt_s());
    let start = truth.state();
    let mut m = SourcePredictor::new(c, &start, sources, at_s);
    let mut points = Vec::new();
    points.extend(m.take_table_point());
    for _ in 0..c.steps() {
        m.step(&truth.next_interval());
        points.extend(m.take_table_point());
    }
    let p = m.finish();
    points.extend(m.take_table_point());
    (p, points)
}

/// The main pass and the geometry angles' own passes stepped in lockstep, the rows
/// folded as they go, are bit for bit the passes run alone with every point kept: each
/// own row the largest |x| of its points, its value at `at` and its last point; the
/// interaction the table's points less the own passes' (in their order), horiz from
/// north and east. So the budget keeps nothing per point and its rows are those of
/// the series.
#[test]
fn lockstep_geometry_passes_fold_the_rows_of_the_separate_series() {
    let cfg = Shipped::Static
        .scenario()
        .unwrap()
        .with_override("duration_s", "300.0")
        .unwrap()
        .with_override("nav.mode", "physical")
        .unwrap()
        .with_overrides(&[
            (
                "nav.calibration.residual_gs_arcsec".into(),
                "[30.0, -20.0, 10.0]".into(),
            ),
            ("nav.assumed_geometry".into(), "\"calibrated\"".into()),
        ])
        .unwrap()
        .to_sim_config();
    let at_s = 123.0;
    let (planned, cols) = plan(&cfg);
    let own = own_passes(&planned);
    assert_eq!(own.len(), 3, "one own pass per residual angle");
    let got = predict_with_geometry(&cfg, &cols, &own, at_s, &|| false).unwrap();
    let (main, table) = alone(&cfg, &cols, at_s);
    assert_eq!(got.main, main);
    assert_eq!(table.len(), 301, "a point a second and t = 0");
    let j = cols.iter().position(|c| *c == Source::Table).unwrap();
    let (mut inter, mut inter_at) = (table.clone(), main.columns[j].at);
    for (k, c) in own.iter().enumerate() {
        let (p, points) = alone(c, &[Source::Table], at_s);
        let mut max_abs = [0.0f64; 12];
        for v in &points {
            for (m, x) in max_abs.iter_mut().zip(v) {
                *m = m.max(x.abs());
            }
        }
        let want = ColumnStats {
            max_abs,
            at: p.columns[0].at,
            last: *points.last().unwrap(),
        };
        assert_eq!(bits(&got.own[k]), bits(&want), "own pass {k}");
        for (a, b) in inter.iter_mut().zip(&points) {
            for (x, y) in a.iter_mut().zip(b) {
                *x -= y;
            }
        }
        for (x, y) in inter_at.iter_mut().zip(&p.columns[0].at) {
            *x -= y;
        }
    }
    let mut max_abs = [0.0f64; 12];
    for v in inter.iter_mut().chain([&mut inter_at]) {
        v[8] = sqrt(v[5] * v[5] + v[6] * v[6]);
    }
    for v in &inter {
        for (m, x) in max_abs.iter_mut().zip(v) {
            *m = m.max(x.abs());
        }
    }
    let want = ColumnStats {
        max_abs,
        at: inter_at,
        last: *inter.last().unwrap(),
    };
    assert_eq!(bits(&got.interaction.unwrap()), bits(&want));
    // The residuals' products are there: the interaction is not nil.
    assert!(want.max_abs[2] > 0.0);
}

/// A scenario with every sensor term on one gyro and one accelerometer and an initial
/// error of each kind.
fn every_source() -> SimConfig {
    let pairs: Vec<(String, String)> = [
        ("imu.preset", "\"ideal\""),
        ("imu.gyro.bias_dph", "[0.01, 0.0, 0.0]"),
        ("imu.gyro.scale_factor_ppm", "[5.0, 0.0, 0.0]"),
        (
            "imu.gyro.misalignment_arcsec",
            "[[3.0, -4.0], [0.0, 0.0], [0.0, 0.0]]",
        ),
        ("imu.gyro.turn_on_dph", "[0.002, 0.0, 0.0]"),
        ("imu.gyro.markov_sigma_dph", "[0.003, 0.0, 0.0]"),
        ("imu.gyro.markov_tau_s", "[600.0, 0.0, 0.0]"),
        ("imu.gyro.bias_rw_dphpsh", "[0.0004, 0.0, 0.0]"),
        ("imu.gyro.arw_dpsh", "[0.001, 0.0, 0.0]"),
        ("imu.accel.bias_ug", "[0.0, 50.0, 0.0]"),
        ("imu.accel.scale_factor_ppm", "[0.0, 20.0, 0.0]"),
        (
            "imu.accel.misalignment_arcsec",
            "[[0.0, 0.0], [6.0, 7.0], [0.0, 0.0]]",
        ),
        ("imu.accel.turn_on_ug", "[0.0, 10.0, 0.0]"),
        ("imu.accel.markov_sigma_ug", "[0.0, 30.0, 0.0]"),
        ("imu.accel.markov_tau_s", "[0.0, 900.0, 0.0]"),
        ("imu.accel.bias_rw_ugpsh", "[0.0, 2.0, 0.0]"),
        ("imu.accel.vrw_ugpsHz", "[0.0, 25.0, 0.0]"),
        ("nav.init_att_err_deg", "[0.0, 0.0, 0.5]"),
        ("nav.init_vel_err_mps", "[0.1, 0.0, 0.0]"),
        ("nav.init_pos_err_m", "[0.0, 3.0, 0.0]"),
        ("turntable.rate_error_dps", "0.001"),
    ]
    .iter()
    .map(|(k, v)| (k.to_string(), v.to_string()))
    .collect();
    Shipped::Static
        .scenario()
        .unwrap()
        .with_overrides(&pairs)
        .unwrap()
        .to_sim_config()
}

/// Every source's row names its label, key, value (in the key's unit) and kind; the
/// scale factor × misalignment row follows the sensors; each source's simulation is
/// the table with that one error alone.
#[test]
fn every_source_has_its_row_and_its_own_simulation() {
    let cfg = every_source();
    let (planned, cols) = plan(&cfg);
    let got: Vec<String> = planned
        .iter()
        .map(|p| {
            let e = &p.entry;
            format!("{} | {} | {} | {}", e.label, e.key, e.value, e.kind.name())
        })
        .collect();
    let want = [
        "gyro x bias | imu.gyro.bias_dph[0] | 0.01 °/h | mean",
        "gyro x scale factor | imu.gyro.scale_factor_ppm[0] | 5 ppm | mean",
        "gyro x misalignment | imu.gyro.misalignment_arcsec[0] | [3, -4] ″ | mean",
        "gyro x turn-on bias | imu.gyro.turn_on_dph[0] | 0.002 °/h | sigma",
        "gyro x Gauss-Markov | imu.gyro.markov_sigma_dph[0] | 0.003 °/h, τ 600 s | sigma",
        "gyro x bias random walk | imu.gyro.bias_rw_dphpsh[0] | 0.0004 °/h/√h | sigma",
        "gyro x angle random walk | imu.gyro.arw_dpsh[0] | 0.001 °/√h | sigma",
        "accel y bias | imu.accel.bias_ug[1] | 50 µg | mean",
        "accel y scale factor | imu.accel.scale_factor_ppm[1] | 20 ppm | mean",
        "accel y misalignment | imu.accel.misalignment_arcsec[1] | [6, 7] ″ | mean",
        "accel y turn-on bias | imu.accel.turn_on_ug[1] | 10 µg | sigma",
        "accel y Gauss-Markov | imu.accel.markov_sigma_ug[1] | 30 µg, τ 900 s | sigma",
        "accel y bias random walk | imu.accel.bias_rw_ugpsh[1] | 2 µg/√h | sigma",
        "accel y velocity random walk | imu.accel.vrw_ugpsHz[1] | 25 µg/√Hz | sigma",
        "scale factor × misalignment | — | second order | interaction",
        "initial attitude heading | nav.init_att_err_deg[2] | 0.5 ° | mean",
        "initial velocity east | nav.init_vel_err_mps[0] | 0.1 m/s | mean",
        "initial position east | nav.init_pos_err_m[1] | 3 m | mean",
    ];
    assert_eq!(got, want);
    assert_eq!(cols.len(), planned.len());
    let base = table_only(&cfg);
    for p in &planned {
        let Some(sim) = &p.sim else { continue };
        let label = &p.entry.label;
        assert_ne!(
            format!("{sim:?}"),
            format!("{base:?}"),
            "{label}: the error is set"
        );
        let mut c = sim.clone();
        // Clearing what the source set leaves the table alone.
        c.imu.errors = ImuErrors::default();
        c.nav.initial_errors = InitialErrors::default();
        assert_eq!(format!("{c:?}"), format!("{base:?}"), "{label}");
    }
}

/// Budget::table's rows: each source's label, key, value and kind, its max, at, share,
/// sim_max and sim_at per quantity (NaN where not simulated) and whether it agrees; then
/// the two totals, with shares of 1.
#[test]
fn the_table_rows_are_the_sources_then_the_totals() {
    let cfg = every_source();
    let mut b = analyse(
        &cfg,
        30.0,
        8,
        None,
        &|n, f| (0..n).map(f).collect(),
        &|| false,
    )
    .unwrap();
    b.rows[0].sim_max = Some([2.0; N_QUANTITIES]);
    b.rows[0].sim_at = Some([3.0; N_QUANTITIES]);
    b.rows[0].agrees = Some(true);
    b.rows[1].agrees = Some(false);
    let t = b.table();
    assert_eq!(t.len(), b.rows.len() + 2);
    let names = field_names();
    for (i, r) in t.iter().enumerate() {
        let keys: Vec<&str> = r.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys.len(), 4 + 5 * N_QUANTITIES + 1);
        assert_eq!(keys[..4], ["source", "key", "value", "kind"]);
        assert_eq!(keys[4], format!("max_{}", names[0]));
        assert_eq!(keys[4 + 4 * N_QUANTITIES], format!("sim_at_{}", names[0]));
        assert_eq!(keys[4 + 5 * N_QUANTITIES], "agrees");
        let number = |k: usize| match r[k].1 {
            Field::Number(x) => x,
            Field::Text(_) => panic!("{}: not a number", r[k].0),
        };
        let text = |k: usize| match &r[k].1 {
            Field::Text(t) => t.clone(),
            Field::Number(_) => panic!("{}: not text", r[k].0),
        };
        let Some(row) = b.rows.get(i) else {
            let (label, kind) = [
                ("total (sum of means)", "total_mean"),
                ("total (RSS of 1σ)", "total_sigma"),
            ][i - b.rows.len()];
            let total = [&b.total_mean, &b.total_sigma][i - b.rows.len()];
            assert_eq!([text(0), text(1), text(2), text(3)], [label, "—", "", kind]);
            assert_eq!(number(4 + 8).to_bits(), total.max_abs[8].to_bits());
            assert_eq!(
                number(4 + N_QUANTITIES + 8).to_bits(),
                total.at[8].to_bits()
            );
            assert_eq!(number(4 + 2 * N_QUANTITIES + 8), 1.0);
            assert!(number(4 + 3 * N_QUANTITIES).is_nan());
            assert_eq!(text(4 + 5 * N_QUANTITIES), "");
            continue;
        };
        let e = &row.entry;
        assert_eq!(
            [text(0), text(1), text(2), text(3)],
            [&*e.label, &*e.key, &*e.value, e.kind.name()]
        );
        for q in 0..N_QUANTITIES {
            assert_eq!(number(4 + q).to_bits(), row.max[q].to_bits());
            assert_eq!(number(4 + N_QUANTITIES + q).to_bits(), row.at[q].to_bits());
            assert_eq!(
                number(4 + 2 * N_QUANTITIES + q).to_bits(),
                row.share[q].to_bits()
            );
            let sim = [row.sim_max, row.sim_at].map(|v| v.map_or(f64::NAN, |v| v[q]));
            assert_eq!(number(4 + 3 * N_QUANTITIES + q).to_bits(), sim[0].to_bits());
            assert_eq!(number(4 + 4 * N_QUANTITIES + q).to_bits(), sim[1].to_bits());
        }
        let agrees = ["", "yes", "no"][match row.agrees {
            None => 0,
            Some(true) => 1,
            Some(false) => 2,
        }];
        assert_eq!(text(4 + 5 * N_QUANTITIES), agrees);
    }
}
