//! `sinsrot reproduce`: the paper's §3.2 experiments and Table 1 under every reading of its
//! set-up ([`readings`]), run as sweeps.

pub mod readings;

use super::plot::error_series;
use super::sweep;
use crate::args::ReproduceArgs;
use crate::error::{CliError, EXIT_INTERRUPTED};
use crate::output::{self, prepare_dir, write_atomic, Existing};
use crate::{mcap, plot, table1};
use sins_core::scenario::Shipped;
use sins_core::sweep::{Base, SweepSpec};
use std::path::Path;

/// `sinsrot reproduce`: the paper's §3.2 experiments, and Table 1 under every reading of
/// its set-up ([`reproduce`]).
pub(super) fn reproduce_cmd(a: &ReproduceArgs) -> Result<i32, CliError> {
    let (top, sub) = if a.resume {
        (Existing::Resume, Existing::Resume)
    } else if a.force {
        (Existing::Overwrite, Existing::Overwrite)
    } else {
        (Existing::RefuseResumable, Existing::Overwrite)
    };
    // The readings are checked (every value through the scenario reader) before anything
    // runs, so a bad one cannot leave half a report.
    a.mcap_encoding.check()?;
    let readings = readings::sweeps(a.duration)?;
    prepare_dir(&a.out, top)?;
    fn opts(
        dir: &Path,
        existing: Existing,
        jobs: Option<u16>,
        analytic: bool,
        mcap: bool,
        encoding: mcap::Encoding,
    ) -> sweep::SweepOptions<'_> {
        sweep::SweepOptions {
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
    let Some(exp1) = sweep::execute(&grades, &opts(&dir1, sub, a.jobs, a.analytic, true, enc))?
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
    let Some(exp2) = sweep::execute(&motions, &opts(&dir2, sub, a.jobs, a.analytic, true, enc))?
    else {
        return Ok(EXIT_INTERRUPTED);
    };
    // Table 1 under every reading of the set-up (no logs: 56 hour-long MCAP files would be
    // most of a gigabyte).
    let mut readings_rows = Vec::new();
    for (name, spec) in &readings {
        let dir = a.out.join("interpretations").join(name);
        let Some(res) = sweep::execute(spec, &opts(&dir, sub, a.jobs, a.analytic, false, enc))?
        else {
            return Ok(EXIT_INTERRUPTED);
        };
        readings_rows.extend(readings::rows(&res)?);
    }
    let readings_rows = readings::ordered(readings_rows);
    let mut table = sweep::table_rows(&exp2);
    let mut grade_rows = sweep::table_rows(&exp1);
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
    let mut interp = sweep::interpretations();
    if a.duration != 3600.0 {
        interp.push(format!(
            "Duration {} s instead of the paper's 1 h.",
            a.duration
        ));
    }
    let extra = table1::interpretations_markdown(&readings_rows, &readings::notes());
    write_atomic(
        &a.out.join("table1.md"),
        table1::table1_markdown_with(&table, &sweep::paper_labels(), &interp, Some(&extra))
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
