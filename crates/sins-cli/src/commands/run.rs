//! `sinsrot run`: one scenario, its summary row (CSV and JSON), its MCAP log and the
//! summary table on the terminal.

use crate::args::RunArgs;
use crate::error::{CliError, EXIT_INTERRUPTED};
use crate::exec::{
    check_limits, finish_logs, interrupted, load_scenario, log_rate, open_logs, Log,
};
use crate::output::{self, csv, json_text, prepare_dir, row_json, write_atomic, Existing};
use sins_core::analytic::{Prediction, RunSink};
use sins_core::row::Row;
use sins_core::NullSink;
use sins_core::{run_group, Run, RunError};
use sins_core::{Summary, QUANTITIES};
use std::path::PathBuf;

/// `sinsrot run`.
pub(super) fn run_cmd(a: &RunArgs) -> Result<i32, CliError> {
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
    // Dropping the log removes its temporary file.
    let (summaries, predictions) = match result {
        Ok(r) => r,
        Err(RunError::Interrupted(_)) => {
            eprintln!("interrupted: nothing written");
            return Ok(EXIT_INTERRUPTED);
        }
        // The run's self-alignment failed before it navigated: nothing ran.
        Err(e @ RunError::Align { .. }) => return Err(CliError::failure(format!("{e}"))),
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
