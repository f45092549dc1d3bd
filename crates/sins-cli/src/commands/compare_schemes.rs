//! `sinsrot compare-schemes`: every rotation scheme (the presets, and any scheme files) on a
//! static base under the three cases of `sins_core::compare`, simulated and predicted, as a
//! terminal table, `compare.md`, `compare.json` and figures of each case.

use crate::args::CompareSchemesArgs;
use crate::error::CliError;
use crate::exec::{interrupted, scheme_flag_overrides};
use crate::output::{json_text, prepare_dir, write_atomic};
use crate::plot;
use rayon::prelude::*;
use serde_json::{json, Value};
use sins_core::compare::{case_scenario, run, Case, Run, CASES};
use sins_core::scenario::Scenario;
use sins_core::SimConfig;
use sins_core::{cycle_residue, CycleResidue};
use sins_core::{field_names, quantity_index};
use sins_core::{orientation_cycle_s, SchemePreset};
use sins_core::{DPH, UG};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

/// One scheme of the comparison: its label and the overrides that command it.
struct Choice {
    label: String,
    overrides: Vec<(String, String)>,
}

/// One row of the report: a run's statistics and what its scheme leaves per cycle.
struct Line {
    run: Run,
    residue: Option<CycleResidue>,
    dual: bool,
    /// Latitude of the base, rad.
    lat_rad: f64,
}

/// `sinsrot compare-schemes`: returns the exit status.
pub fn compare_schemes(a: &CompareSchemesArgs) -> Result<i32, CliError> {
    let mut choices: Vec<Choice> = SchemePreset::ALL
        .iter()
        .map(|&p| {
            Ok(Choice {
                label: p.as_str().to_string(),
                overrides: scheme_flag_overrides(Some(p), None)?,
            })
        })
        .collect::<Result<_, CliError>>()?;
    for f in &a.scheme_file {
        choices.push(Choice {
            label: f
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| f.display().to_string()),
            overrides: scheme_flag_overrides(None, Some(f))?,
        });
    }
    let base = Scenario::shipped("static")?;
    let mut jobs: Vec<(String, Case, SimConfig)> = Vec::new();
    for c in &choices {
        for case in CASES {
            let sc = case_scenario(&base, case, a.hours, &c.overrides)?;
            sins_core::limits::checked_steps(&sc).map_err(CliError::usage)?;
            jobs.push((c.label.clone(), case, sc.to_sim_config()));
        }
    }
    prepare_dir(&a.out, crate::exec::overwrite_if(a.force))?;
    let pool = crate::exec::worker_pool(a.jobs)?;
    let stop = || interrupted();
    let lines: Vec<Option<Line>> = pool.install(|| {
        jobs.par_iter()
            .map(|(label, case, cfg)| {
                let r = run(label, *case, cfg, &stop)?;
                let t = &cfg.turntable;
                let residue = orientation_cycle_s(&t.axis_profiles(false))
                    .ok()
                    .map(|p| cycle_residue(cfg, p));
                Some(Line {
                    run: r,
                    residue,
                    dual: t.is_dual(),
                    lat_rad: cfg.trajectory.start.position.lat,
                })
            })
            .collect()
    });
    let Some(lines) = lines.into_iter().collect::<Option<Vec<Line>>>() else {
        let cfgs: Vec<&sins_core::SimConfig> = jobs.iter().map(|(_, _, c)| c).collect();
        return crate::exec::no_result(&cfgs);
    };
    let md = markdown(&lines, a.hours);
    write_atomic(&a.out.join("compare.md"), md.as_bytes())?;
    write_atomic(
        &a.out.join("compare.json"),
        json_text(&to_json(&lines, a.hours)).as_bytes(),
    )?;
    let mut figures: Vec<PathBuf> = Vec::new();
    for case in CASES {
        let series: Vec<plot::Series> = lines
            .iter()
            .filter(|l| l.run.case == case)
            .map(|l| series(&l.run))
            .collect();
        figures.extend(plot::write_figures(&series, &a.out.join(case.as_str()))?);
    }
    crate::output::print(&md)?;
    crate::output::print(&format!(
        "wrote compare.md, compare.json and {} figures in {}\n",
        figures.len(),
        a.out.display()
    ))?;
    Ok(0)
}

/// A statistic of a run: (largest |value|, final value) of quantity `q`, simulated and
/// predicted.
fn stat(r: &Run, q: &str) -> [f64; 4] {
    let i = quantity_index(q).expect("a quantity");
    let (s, p) = (&r.summary.stats[i], &r.prediction.mean.stats[i]);
    [s.max.abs(), s.last, p.max.abs(), p.last]
}

/// Below these a cycle residue is rounding, and shown as `< floor` rather than by its
/// digits: the cycle mean of terms that cancel exactly comes out at 1e-17-1e-16 °/h and
/// 1e-13 µg, and those digits move with the last bit of any sine (or another platform's
/// libm). The floors are 10⁻⁸ of the smallest errors a scenario may set (1e-4 °/h, 0.1 µg),
/// and 10⁴ above the rounding.
const GYRO_FLOOR_DPH: f64 = 1e-12;
/// See [`GYRO_FLOOR_DPH`], µg.
const ACCEL_FLOOR_UG: f64 = 1e-9;

/// A residue `x` for the report: `{:.2e}`, or `< floor` below the rounding floor.
fn residue(x: f64, floor: f64) -> String {
    if x.abs() < floor {
        format!("< {floor:.0e}")
    } else {
        format!("{x:.2e}")
    }
}

/// What the scheme leaves per cycle: |gyro drift| in b (°/h), its vertical part (°/h) and
/// |accelerometer bias| (µg); dashes for an aperiodic scheme.
fn residue_cells(l: &Line) -> [String; 3] {
    match &l.residue {
        Some(c) => [
            residue(c.gyro_b_rps.norm() / DPH, GYRO_FLOOR_DPH),
            residue(c.gyro_b_rps.z / DPH, GYRO_FLOOR_DPH),
            residue(c.accel_b_mps2.norm() / UG, ACCEL_FLOOR_UG),
        ],
        None => ["—".into(), "—".into(), "—".into()],
    }
}

/// The report in Markdown: one table per case, then what it answers.
fn markdown(lines: &[Line], hours: f64) -> String {
    let mut md = format!(
        "# Rotation schemes compared\n\nStatic base at the paper's position, {hours} h at {} Hz, \
         equivalent mode, every sensor on the rotating (inner) gimbal, fixed vertical channel. \
         sim = simulated, pred = the analytic prediction. \"Left per cycle\" is the cycle mean \
         of the sensor errors carried into the body through the true geometry: what the \
         scheme does not modulate away.\n",
        sins_core::compare::IMU_RATE_HZ
    );
    for case in CASES {
        let _ = write!(
            md,
            "\n## {}\n\n| scheme | axes | max horiz (m) sim | pred | final horiz (m) sim | \
             max \\|heading\\| (°) sim | pred | final heading (°) | cycle (s) | left per cycle: \
             gyro (°/h) | of it vertical (°/h) | accel (µg) |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
            case_title(case)
        );
        for l in lines.iter().filter(|l| l.run.case == case) {
            let h = stat(&l.run, "horiz");
            let psi = stat(&l.run, "heading");
            let [g, gz, acc] = residue_cells(l);
            let _ = writeln!(
                md,
                "| {} | {} | {:.1} | {:.1} | {:.1} | {:.4} | {:.4} | {:.4} | {} | {g} | {gz} | {acc} |",
                l.run.scheme,
                if l.dual { 2 } else { 1 },
                h[0],
                h[2],
                h[1],
                psi[0],
                psi[2],
                psi[1],
                l.residue
                    .map_or("—".to_string(), |c| format!("{:.1}", c.period_s))
            );
        }
    }
    md.push_str(&answer(lines));
    md.push_str(&resonance(lines));
    md
}

/// The schemes whose cycle sits within 1% of the Schuler period (or twice it) at the run's
/// latitude: their turns drive the Schuler loop at resonance.
fn resonance(lines: &[Line]) -> String {
    let Some(first) = lines.first() else {
        return String::new();
    };
    let lat = first.lat_rad;
    let t_s = 2.0 * std::f64::consts::PI
        / sins_core::analytic::closed_form::StaticModel::new(lat, 0.0).schuler_rps();
    let mut near: Vec<String> = Vec::new();
    for l in lines.iter().filter(|l| l.run.case == Case::Biases) {
        let Some(c) = l.residue.map(|c| c.period_s) else {
            continue;
        };
        for k in [1.0, 2.0] {
            let r = c / (k * t_s);
            if (r - 1.0).abs() < 0.01 {
                near.push(format!(
                    "{} (cycle {c:.1} s = {:.3} × {k} Schuler periods)",
                    l.run.scheme, r
                ));
            }
        }
    }
    if near.is_empty() {
        return String::new();
    }
    format!(
        "\nThe Schuler period at {:.1}° is {t_s:.1} s. Cycles within 1% of one or two Schuler \
         periods: {}. Such a scheme cancels a constant error over its cycle, but if its \
         excursions within the cycle have a component at the Schuler frequency, that component \
         drives the Schuler loop at resonance and builds up over the day, beyond what a single \
         axis leaves (compare the rows above: an order that reverses its first half in its \
         second cancels that component).\n",
        lat.to_degrees(),
        near.join(", ")
    )
}

/// A case's heading.
fn case_title(case: Case) -> String {
    let c = sins_core::compare::PAPER_TILT_DEG;
    match case {
        Case::Biases => format!(
            "biases: {} °/h gyros, {} µg accelerometers, every axis",
            sins_core::compare::GYRO_BIAS_DPH,
            sins_core::compare::ACCEL_BIAS_UG
        ),
        Case::ScaleMisalignment => format!(
            "scale-misalignment: {} ppm scale factors, {}″ axis misalignments",
            sins_core::compare::SCALE_PPM,
            sins_core::compare::MISALIGNMENT_ARCSEC
        ),
        Case::BiasesTilted => format!(
            "biases-tilted: the biases with the paper's g-s tilt [{}°, {}°, {}°]",
            c[0], c[1], c[2]
        ),
    }
}

/// The paragraph that answers the paper's claim, computed from the tilted case.
fn answer(lines: &[Line]) -> String {
    let tilted: Vec<&Line> = lines
        .iter()
        .filter(|l| l.run.case == Case::BiasesTilted)
        .collect();
    // The smallest and the largest peak horizontal error, with its scheme, of one or two axes.
    let range = |dual: bool| {
        let peaks = tilted
            .iter()
            .filter(|l| l.dual == dual)
            .map(|l| (stat(&l.run, "horiz")[0], l.run.scheme.as_str()));
        let pick = |better: fn(f64, f64) -> bool| {
            peaks
                .clone()
                .fold((f64::NAN, ""), |a, b| if better(a.0, b.0) { a } else { b })
        };
        (pick(|a, b| a <= b), pick(|a, b| a >= b))
    };
    let ((s_best, s_worst), (d_best, d_worst)) = (range(false), range(true));
    let vertical = |dual: bool| {
        tilted
            .iter()
            .filter(|l| l.dual == dual)
            .filter_map(|l| l.residue.map(|c| c.gyro_b_rps.z.abs() / DPH))
            .fold(0.0, f64::max)
    };
    format!(
        "\n## What it answers\n\nWith the g-s tilt, the single-axis schemes leave up to \
         {} °/h of vertical drift per cycle and reach {:.1} m ({}) to {:.1} m ({}) of \
         horizontal error; the dual-axis schemes leave {} °/h and reach {:.1} m \
         ({}) to {:.1} m ({}).\n",
        residue(vertical(false), GYRO_FLOOR_DPH),
        s_best.0,
        s_best.1,
        s_worst.0,
        s_worst.1,
        residue(vertical(true), GYRO_FLOOR_DPH),
        d_best.0,
        d_best.1,
        d_worst.0,
        d_worst.1
    )
}

/// The report as JSON: one object per run.
fn to_json(lines: &[Line], hours: f64) -> Value {
    let runs: Vec<Value> = lines
        .iter()
        .map(|l| {
            let h = stat(&l.run, "horiz");
            let psi = stat(&l.run, "heading");
            json!({
                "scheme": l.run.scheme,
                "case": l.run.case.as_str(),
                "axes": if l.dual { 2 } else { 1 },
                "max_horiz_err_m": h[0],
                "final_horiz_err_m": h[1],
                "pred_max_horiz_err_m": h[2],
                "pred_final_horiz_err_m": h[3],
                "max_abs_heading_err_deg": psi[0],
                "final_heading_err_deg": psi[1],
                "pred_max_abs_heading_err_deg": psi[2],
                "pred_final_heading_err_deg": psi[3],
                "cycle_s": l.residue.map(|c| c.period_s),
                "cycle_gyro_drift_b_dph": l.residue.map(|c| (c.gyro_b_rps / DPH).as_slice().to_vec()),
                "cycle_accel_bias_b_ug": l.residue.map(|c| (c.accel_b_mps2 / UG).as_slice().to_vec()),
            })
        })
        .collect();
    json!({ "hours": hours, "imu_rate_hz": sins_core::compare::IMU_RATE_HZ, "runs": runs })
}

/// A run's history as a plot series, its prediction beside it.
fn series(r: &Run) -> plot::Series {
    let names = field_names();
    let col = |k: usize| r.simulated.iter().map(|(_, v)| v[k]).collect::<Vec<f64>>();
    let pred = |k: usize, sigma: bool| {
        r.predicted
            .iter()
            .map(|p| if sigma { p.sigma[k] } else { p.mean[k] })
            .collect::<Vec<f64>>()
    };
    let values: BTreeMap<String, Vec<f64>> = names
        .iter()
        .enumerate()
        .map(|(k, n)| (n.clone(), col(k)))
        .collect();
    plot::Series {
        label: r.scheme.clone(),
        time_s: r.simulated.iter().map(|(t, _)| *t).collect(),
        values,
        prediction: Some(plot::PredictedSeries {
            time_s: r.predicted.iter().map(|p| p.t).collect(),
            mean: names
                .iter()
                .enumerate()
                .map(|(k, n)| (n.clone(), pred(k, false)))
                .collect(),
            sigma: names
                .iter()
                .enumerate()
                .map(|(k, n)| (n.clone(), pred(k, true)))
                .collect(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A residue at the rounding floor's scale reads as below it; one just above the floor,
    /// and the single-axis schemes' 1e-2 °/h, keep their digits; the sign of a vertical drift
    /// stays.
    #[test]
    fn residues_below_the_rounding_floor_read_as_such() {
        assert_eq!(residue(1.54e-16, GYRO_FLOOR_DPH), "< 1e-12");
        assert_eq!(residue(-3.75e-17, GYRO_FLOOR_DPH), "< 1e-12");
        assert_eq!(residue(6.53e-13, ACCEL_FLOOR_UG), "< 1e-9");
        assert_eq!(residue(2e-12, GYRO_FLOOR_DPH), "2.00e-12");
        assert_eq!(residue(-9.99e-3, GYRO_FLOOR_DPH), "-9.99e-3");
    }
}
