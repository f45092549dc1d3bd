//! Running scenarios: limits, MCAP logs, Ctrl-C.

use crate::error::CliError;
use crate::mcap::McapSink;
use sins_core::scenario::{Scenario, Shipped};
use sins_core::sim::log_decimation;
use std::path::Path;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

pub use sins_core::limits::{MAX_LOGGED_PER_RUN, MAX_RUNS};

/// Set by the Ctrl-C handler; every running simulation polls it.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Installs the Ctrl-C handler (once).
pub fn install_ctrlc() {
    // Failing to install (e.g. a second call) only means Ctrl-C kills the process outright.
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst));
}

/// Whether Ctrl-C was pressed.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// Checks a scenario against the run limits; the error names the keys.
pub fn check_limits(s: &Scenario, log_rate_hz: f64) -> Result<(), CliError> {
    let steps = sins_core::limits::checked_steps(s).map_err(CliError::usage)?;
    let cfg = s.to_sim_config();
    let logged = steps / log_decimation(cfg.imu.rate_hz, log_rate_hz);
    if logged > MAX_LOGGED_PER_RUN {
        return Err(CliError::usage(format!(
            "--log-rate {log_rate_hz} Hz over duration_s = {} s logs {logged} samples: more than the limit of {MAX_LOGGED_PER_RUN} per MCAP file; lower --log-rate or pass --no-mcap",
            s.duration_s
        )));
    }
    Ok(())
}

/// The MCAP log of one run.
pub struct Log<'a> {
    /// The file to write.
    pub path: PathBuf,
    /// The run's scenario (recorded in the file's metadata).
    pub scenario: &'a Scenario,
    /// Name recorded in the metadata.
    pub name: String,
    /// Whether the file has the `/analytic` channel (the run's prediction is logged).
    pub analytic: bool,
}

/// The sinks of `logs`, in order (`None` where no log is written). A sink that is dropped
/// unfinished (after Ctrl-C) removes its temporary file, so nothing incomplete is left.
pub fn open_logs(
    logs: &[Option<Log<'_>>],
    imu_full_rate: bool,
) -> Result<Vec<Option<McapSink>>, CliError> {
    logs.iter()
        .map(|log| {
            log.as_ref()
                .map(|l| {
                    McapSink::create(
                        &l.path,
                        &l.scenario.to_toml(),
                        &l.name,
                        imu_full_rate,
                        l.analytic,
                    )
                })
                .transpose()
        })
        .collect()
}

/// Finishes every log of a complete run.
pub fn finish_logs(sinks: Vec<Option<McapSink>>) -> Result<(), CliError> {
    for s in sinks.into_iter().flatten() {
        s.finish()?;
    }
    Ok(())
}

/// The rate runs are driven at: `log_rate_hz`, or with `--imu-full-rate` every IMU interval
/// of the fastest of `scenarios`.
pub fn log_rate(scenarios: &[&Scenario], log_rate_hz: f64, imu_full_rate: bool) -> f64 {
    if imu_full_rate {
        scenarios
            .iter()
            .map(|s| s.imu.rate_hz)
            .fold(log_rate_hz, f64::max)
    } else {
        log_rate_hz
    }
}

/// A scenario file, or a shipped scenario by name.
pub fn load_scenario(arg: &str) -> Result<(String, Scenario), CliError> {
    let path = Path::new(arg);
    if !path.exists() {
        if let Ok(which) = arg.parse::<Shipped>() {
            return Ok((arg.to_string(), which.scenario()?));
        }
    }
    let label = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| arg.to_string());
    Ok((label, Scenario::from_file(path)?))
}
