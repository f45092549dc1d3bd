//! `sinsrot plot`: figures of the error histories of MCAP logs (the reading of a log's
//! error channels is shared with `reproduce`).

use crate::args::PlotArgs;
use crate::error::CliError;
use crate::{mcap, output, plot};
use std::path::{Path, PathBuf};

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
pub(super) fn error_series(path: &Path, label: &str) -> Result<plot::Series, CliError> {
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
pub(super) fn plot_cmd(a: &PlotArgs) -> Result<i32, CliError> {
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
