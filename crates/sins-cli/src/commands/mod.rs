//! The commands of `sinsrot`, one function each.

use crate::args::{Command, PlotArgs, ReproduceArgs, RunArgs};
use crate::error::{CliError, EXIT_INTERRUPTED};
use crate::exec::{
    check_limits, finish_logs, interrupted, load_scenario, log_rate, open_logs, Log,
};
use crate::output::{csv, json_text, prepare_dir, row_json, write_atomic, Existing};
use crate::{import_motion, mcap, output, plot, reproduce, sweep_cmd, table1};
use sins_core::analytic::{Prediction, RunSink};
use sins_core::row::Row;
use sins_core::scenario::Shipped;
use sins_core::sweep::{Base, SweepSpec};
use sins_core::NullSink;
use sins_core::{run_group, Run};
use sins_core::{Summary, QUANTITIES};
use std::path::{Path, PathBuf};

/// Runs a parsed command; returns the exit status.
pub fn dispatch(c: &Command) -> Result<i32, CliError> {
    match c {
        Command::Run(a) => run_cmd(a),
        Command::Sweep(a) => sweep_cmd::sweep(a),
        Command::Plot(a) => plot_cmd(a),
        Command::Reproduce(a) => reproduce_cmd(a),
        Command::ImportMotion(a) => {
            output::print(&import_motion::import_motion(&a.file)?)?;
            Ok(0)
        }
        Command::Tolerance(a) => crate::tolerance_cmd::tolerance(a),
        Command::Budget(a) => crate::budget_cmd::budget(a),
        Command::CompareSchemes(a) => crate::compare_cmd::compare_schemes(a),
    }
}

/// `sinsrot run`.
fn run_cmd(a: &RunArgs) -> Result<i32, CliError> {
    let (label, base) = load_scenario(&a.scenario)?;
    let scenario = base.with_overrides(&crate::exec::scheme_then_set(&a.scheme, &a.set)?)?;
    a.log.mcap_encoding.check()?;
    check_limits(&scenario, a.log.log_rate_hz)?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&scenario.name));
    prepare_dir(
        &out,
        if a.force {
            Existing::Overwrite
        } else {
            Existing::Refuse
        },
    )?;
    let mcap = (!a.log.no_mcap).then(|| out.join(format!("{}.mcap", scenario.name)));
    let mut logs = open_logs(
        &[mcap.clone().map(|path| Log {
            path,
            scenario: &scenario,
            name: scenario.name.clone(),
            analytic: a.analytic,
        })],
        a.log.imu_full_rate,
    )?;
    // With --analytic the run's own scenario is predicted over the run's truth.
    let cfg = scenario.to_sim_config();
    let predicted = if a.analytic { vec![&cfg] } else { Vec::new() };
    let rate = log_rate(&[&scenario], a.log.log_rate_hz, a.log.imu_full_rate);
    let result = {
        let mut null = NullSink;
        let sink: &mut dyn RunSink = match logs.first_mut().and_then(Option::as_mut) {
            Some(s) => s,
            None => &mut null,
        };
        let mut runs = [Run {
            cfg: &cfg,
            sink,
            prediction: a.analytic.then_some(0),
        }];
        run_group(&mut runs, &predicted, rate, &interrupted)
    };
    let Ok((summaries, predictions)) = result else {
        // Dropping the log removes its temporary file.
        eprintln!("interrupted: nothing written");
        return Ok(EXIT_INTERRUPTED);
    };
    finish_logs(logs)?;
    let summary = &summaries[0];
    let prediction = predictions.first();
    if let Some(note) =
        prediction.and_then(|p| sins_core::analytic::outside_linear_regime(p.largest_angle_rad()))
    {
        eprintln!("sinsrot: note: {note}");
    }
    let row = Row::single(&label, &scenario, summary, prediction);
    write_atomic(
        &out.join("summary.csv"),
        csv(std::slice::from_ref(&row)).as_bytes(),
    )?;
    write_atomic(
        &out.join("summary.json"),
        json_text(&row_json(&row)).as_bytes(),
    )?;
    output::print(&summary_table(summary, prediction))?;
    output::print(&match mcap {
        Some(p) => format!(
            "wrote {} and summary.json, summary.csv in {}\n",
            p.display(),
            out.display()
        ),
        None => format!("wrote summary.json, summary.csv in {}\n", out.display()),
    })?;
    Ok(0)
}

/// The short terminal table of a run; with a prediction, its maximum and final value and
/// the final 1σ follow the simulated ones on each line.
fn summary_table(s: &Summary, p: Option<&Prediction>) -> String {
    let mut t = format!(
        "{:<10} {:>6} {:>14} {:>12} {:>14} {:>14}",
        "error", "unit", "max", "at (s)", "final", "rms"
    );
    if p.is_some() {
        t.push_str(&format!(
            " {:>14} {:>14} {:>14}",
            "pred max", "pred final", "1σ final"
        ));
    }
    t.push('\n');
    for (k, (st, (q, u))) in s.stats.iter().zip(QUANTITIES.iter()).enumerate() {
        t.push_str(&format!(
            "{:<10} {:>6} {:>14.6e} {:>12.2} {:>14.6e} {:>14.6e}",
            q,
            u,
            st.max,
            st.time_of_max_s,
            st.last,
            st.rms()
        ));
        if let Some(p) = p {
            let m = &p.mean.stats[k];
            t.push_str(&format!(
                " {:>14.6e} {:>14.6e} {:>14.6e}",
                m.max, m.last, p.sigma_final[k]
            ));
        }
        t.push('\n');
    }
    t
}

/// The MCAP files named on the command line (a directory stands for its runs/*.mcap).
fn mcap_inputs(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, CliError> {
    let mut files = Vec::new();
    for p in inputs {
        if p.is_dir() {
            let dir = if p.join("runs").is_dir() {
                p.join("runs")
            } else {
                p.clone()
            };
            let mut found: Vec<PathBuf> = std::fs::read_dir(&dir)
                .map_err(|e| CliError::read(&dir, &e))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "mcap"))
                .collect();
            found.sort();
            if found.is_empty() {
                return Err(CliError::usage(format!(
                    "`{}`: no .mcap files in it; allowed: MCAP files or sweep directories written by sinsrot",
                    p.display()
                )));
            }
            files.extend(found);
        } else if p.exists() {
            files.push(p.clone());
        } else {
            return Err(CliError::usage(format!(
                "`{}`: no such file or directory",
                p.display()
            )));
        }
    }
    Ok(files)
}

/// The field `key` of every message as numbers; a missing or null field (how the logs
/// write NaN) is NaN.
fn field(msgs: &[(f64, serde_json::Value)], key: &str) -> Vec<f64> {
    msgs.iter()
        .map(|(_, m)| {
            m.get(key)
                .and_then(serde_json::Value::as_f64)
                .unwrap_or(f64::NAN)
        })
        .collect()
}

/// The `/errors` channel of an MCAP file as a plot series, with the `/analytic` channel as
/// its prediction if the file has one (written with `--analytic`).
fn error_series(path: &Path, label: &str) -> Result<plot::Series, CliError> {
    let topics = mcap::read_topics_of(path, &["/errors", mcap::ANALYTIC_TOPIC.0])?;
    let msgs = topics.get("/errors").ok_or_else(|| {
        CliError::usage(format!(
            "`{}`: no /errors channel (not written by sinsrot?)",
            path.display()
        ))
    })?;
    let names = sins_core::field_names();
    let sigmas = sins_core::analytic::sigma_field_names();
    let prediction = topics
        .get(mcap::ANALYTIC_TOPIC.0)
        .map(|p| plot::PredictedSeries {
            time_s: p.iter().map(|(t, _)| *t).collect(),
            mean: names.iter().map(|k| (k.clone(), field(p, k))).collect(),
            sigma: names
                .iter()
                .zip(&sigmas)
                .map(|(k, s)| (k.clone(), field(p, s)))
                .collect(),
        });
    Ok(plot::Series {
        label: label.to_string(),
        time_s: msgs.iter().map(|(t, _)| *t).collect(),
        values: names.iter().map(|k| (k.clone(), field(msgs, k))).collect(),
        prediction,
    })
}

/// `sinsrot plot`.
fn plot_cmd(a: &PlotArgs) -> Result<i32, CliError> {
    let files = mcap_inputs(&a.inputs)?;
    let mut labels = Vec::with_capacity(files.len());
    let mut schemes = Vec::with_capacity(files.len());
    for f in &files {
        let meta = mcap::read_metadata(f)?;
        let scenario = meta.get("scenario");
        // The run's name as recorded in the file, else the file name.
        labels.push(
            scenario
                .and_then(|m| m.get("name").cloned())
                .unwrap_or_else(|| {
                    f.file_stem()
                        .map(|s| s.to_string_lossy().into_owned())
                        .unwrap_or_default()
                }),
        );
        // What commands its table (a scheme's name, or the schedule's word).
        schemes.push(
            scenario
                .and_then(|m| m.get("toml"))
                .and_then(|t| sins_core::scenario::Scenario::from_toml_str(t).ok())
                .map(|s| s.turntable.scheme_label().to_string()),
        );
    }
    // Runs that differ in their scheme are told apart by it, so a sweep over schemes
    // (`sweep --scheme …`) plots as a comparison of schemes.
    let differ = schemes.iter().any(|s| *s != schemes[0]);
    let mut series = Vec::with_capacity(files.len());
    for ((f, label), scheme) in files.iter().zip(&labels).zip(&schemes) {
        let label = match (differ, scheme) {
            (true, Some(s)) => format!("{s} ({label})"),
            _ => label.clone(),
        };
        series.push(error_series(f, &label)?);
    }
    std::fs::create_dir_all(&a.out).map_err(|e| CliError::write(&a.out, &e))?;
    for p in plot::write_figures(&series, &a.out)? {
        output::print(&format!("{}\n", p.display()))?;
    }
    Ok(0)
}

/// `sinsrot reproduce`: the paper's §3.2 experiments, and Table 1 under every reading of
/// its set-up ([`reproduce`]).
fn reproduce_cmd(a: &ReproduceArgs) -> Result<i32, CliError> {
    let (top, sub) = if a.resume {
        (Existing::Resume, Existing::Resume)
    } else if a.force {
        (Existing::Overwrite, Existing::Overwrite)
    } else {
        (Existing::Refuse, Existing::Overwrite)
    };
    // The readings are checked (every value through the scenario reader) before anything
    // runs, so a bad one cannot leave half a report.
    a.mcap_encoding.check()?;
    let readings = reproduce::sweeps(a.duration)?;
    prepare_dir(&a.out, top)?;
    fn opts(
        dir: &Path,
        existing: Existing,
        jobs: Option<u16>,
        analytic: bool,
        mcap: bool,
        encoding: mcap::Encoding,
    ) -> sweep_cmd::SweepOptions<'_> {
        sweep_cmd::SweepOptions {
            out: dir,
            existing,
            jobs,
            log_rate_hz: Some(10.0),
            imu_full_rate: false,
            mcap,
            log_only_seed: None,
            analytic,
            encoding,
        }
    }
    let enc = a.mcap_encoding;
    // Experiment 1 (Figs. 3-6): static, gyros of 1°/h and 0.1°/h.
    let grades = SweepSpec {
        base: Base::Motions(vec![Shipped::Static]),
        gyro_dph: vec![1.0, 0.1],
        tilt_gs_deg: vec![],
        duration_s: Some(a.duration),
        ..SweepSpec::default()
    };
    let dir1 = a.out.join("static-grades");
    let Some(exp1) = sweep_cmd::execute(&grades, &opts(&dir1, sub, a.jobs, a.analytic, true, enc))?
    else {
        return Ok(EXIT_INTERRUPTED);
    };
    // Experiment 2 (Table 1): static, land and air at 0.1°/h.
    let motions = SweepSpec {
        gyro_dph: vec![0.1],
        tilt_gs_deg: vec![],
        duration_s: Some(a.duration),
        ..SweepSpec::default()
    };
    let dir2 = a.out.join("motions");
    let Some(exp2) =
        sweep_cmd::execute(&motions, &opts(&dir2, sub, a.jobs, a.analytic, true, enc))?
    else {
        return Ok(EXIT_INTERRUPTED);
    };
    // Table 1 under every reading of the set-up (no logs: 56 hour-long MCAP files would be
    // most of a gigabyte).
    let mut readings_rows = Vec::new();
    for (name, spec) in &readings {
        let dir = a.out.join("interpretations").join(name);
        let Some(res) = sweep_cmd::execute(spec, &opts(&dir, sub, a.jobs, a.analytic, false, enc))?
        else {
            return Ok(EXIT_INTERRUPTED);
        };
        readings_rows.extend(reproduce::rows(&res)?);
    }
    let readings_rows = reproduce::ordered(readings_rows);
    let mut table = sweep_cmd::table_rows(&exp2);
    let mut grade_rows = sweep_cmd::table_rows(&exp1);
    // Each run gives the same number of rows (itself, its misalignment-only delta and, with
    // --analytic, its prediction), in the order of the grades.
    let per_run = grade_rows.len() / exp1.runs.len().max(1);
    for (k, r) in grade_rows.iter_mut().enumerate() {
        let g = ["1°/h", "0.1°/h"][(k / per_run.max(1)).min(1)];
        let suffix = ["(misalignment only)", "(predicted)"]
            .into_iter()
            .find(|s| r.label.ends_with(s))
            .map_or(String::new(), |s| format!(" {s}"));
        r.label = format!("Static, gyro {g}{suffix}");
    }
    table.extend(grade_rows);
    let mut interp = sweep_cmd::interpretations();
    if a.duration != 3600.0 {
        interp.push(format!(
            "Duration {} s instead of the paper's 1 h.",
            a.duration
        ));
    }
    let extra = table1::interpretations_markdown(&readings_rows, &reproduce::notes());
    write_atomic(
        &a.out.join("table1.md"),
        table1::table1_markdown_with(&table, &sweep_cmd::paper_labels(), &interp, Some(&extra))
            .as_bytes(),
    )?;
    // Figures: the two gyro grades overlaid, as in the paper.
    let mut series = Vec::new();
    for (run, g) in exp1.runs.iter().zip(["gyro 1°/h", "gyro 0.1°/h"]) {
        series.push(error_series(
            &dir1.join("runs").join(format!("{}.mcap", run.run_id)),
            g,
        )?);
    }
    let figs = a.out.join("figures");
    std::fs::create_dir_all(&figs).map_err(|e| CliError::write(&figs, &e))?;
    let written = plot::write_figures(&series, &figs)?;
    output::print(&table1::table1_text(&table))?;
    output::print("\nTable 1 under every interpretation (details in table1.md):\n")?;
    output::print(&table1::interpretations_text(&readings_rows))?;
    output::print(&format!(
        "wrote {} and {} figures in {}\n",
        a.out.join("table1.md").display(),
        written.len(),
        figs.display()
    ))?;
    Ok(0)
}
