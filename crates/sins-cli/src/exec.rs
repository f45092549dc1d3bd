//! Running scenarios: limits, MCAP logs, Ctrl-C.

use crate::error::CliError;
use crate::mcap::McapSink;
use sins_core::limits::{read_bounded_to_string, InputKind};
use sins_core::log_decimation;
use sins_core::scenario::{Scenario, Shipped};
use std::path::Path;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

pub use sins_core::limits::{MAX_LOGGED_PER_RUN, MAX_RUNS};

/// Set by the Ctrl-C handler; every running simulation polls it.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Installs the Ctrl-C handler (once).
pub fn install_ctrlc() {
    // Failing to install (e.g. a second call) only means Ctrl-C kills the process outright.
    let _ = ctrlc::set_handler(|| {
        INTERRUPTED.store(true, Ordering::SeqCst);
        // A read waiting for a FIFO's writer gives up too.
        sins_core::limits::interrupt_reads();
    });
}

/// Whether Ctrl-C was pressed.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// What a command says when its analysis of `cfgs` gave no result (`budget`, `tolerance`,
/// `compare-schemes`): Ctrl-C (exit 130, nothing written), or else a run that failed, which
/// only a self-alignment does (the analyses give `None` for both). The runs they simulate
/// differ from `cfgs` in sensor errors or geometry, not in the filter's assumptions that
/// make it fail, so the first of `cfgs` whose own alignment fails names the failure; they
/// are aligned only on this path.
pub fn no_result(cfgs: &[&sins_core::SimConfig]) -> Result<i32, CliError> {
    if interrupted() {
        eprintln!("interrupted: nothing written");
        return Ok(crate::error::EXIT_INTERRUPTED);
    }
    let failure = cfgs
        .iter()
        .filter(|c| c.nav.init == sins_core::Initialisation::SelfAlign)
        .find_map(|c| sins_core::align(c, &mut |_| {}).err());
    Err(CliError::failure(match failure {
        Some(e) => format!("self-alignment: {e}"),
        None => "self-alignment: a simulated run's alignment failed".to_string(),
    }))
}

/// The log rate when `--log-rate` is not given, Hz (or the IMU rate if that is slower).
pub const DEFAULT_LOG_RATE_HZ: f64 = 10.0;

/// The rate a run of `s` logs at: `--log-rate` if given, else [`DEFAULT_LOG_RATE_HZ`] or
/// the scenario's IMU rate, whichever is slower.
pub fn effective_log_rate(s: &Scenario, log_rate_hz: Option<f64>) -> f64 {
    log_rate_hz.unwrap_or(DEFAULT_LOG_RATE_HZ.min(s.imu.rate_hz))
}

/// The overrides of `--scheme NAME` or `--scheme-file FILE` (none without them), to be
/// applied before `--set`.
pub fn scheme_flag_overrides(
    scheme: Option<sins_core::SchemePreset>,
    file: Option<&Path>,
) -> Result<Vec<(String, String)>, CliError> {
    if let Some(p) = scheme {
        return Ok(sins_core::scenario::scheme_overrides(p));
    }
    let Some(path) = file else {
        return Ok(Vec::new());
    };
    let text = read_bounded_to_string(path, InputKind::SchemeFile).map_err(|e| {
        let mut err = CliError::from(e);
        err.message = format!("--scheme-file: {err}");
        err
    })?;
    Ok(sins_core::scenario::scheme_file_overrides(&text, path)?)
}

/// The overrides of one scenario's `--scheme`/`--scheme-file` and then its `--set`s, in the
/// order they apply (`run`, `tolerance`, `budget`).
pub fn scheme_then_set(
    scheme: &crate::args::SchemeArgs,
    set: &[(String, String)],
) -> Result<Vec<(String, String)>, CliError> {
    let mut overrides = scheme_flag_overrides(scheme.scheme, scheme.scheme_file.as_deref())?;
    overrides.extend(set.iter().cloned());
    Ok(overrides)
}

/// Checks a scenario against the run limits and `--log-rate` (if given) against its IMU
/// rate; the error names the keys or the flag.
pub fn check_limits(s: &Scenario, log_rate_hz: Option<f64>) -> Result<(), CliError> {
    let steps = sins_core::limits::checked_steps(s).map_err(CliError::usage)?;
    if let Some(r) = log_rate_hz {
        // As the scenario's `output.log_rate_hz`: there is nothing to log between IMU
        // samples, and a faster rate used to be lowered to the IMU rate without a word.
        if r > s.imu.rate_hz {
            return Err(CliError::usage(format!(
                "invalid value '{r}' for '--log-rate <HZ>': allowed (0, {}] Hz, not above imu.rate_hz = {} of scenario `{}` (there is nothing to log between IMU samples)",
                s.imu.rate_hz, s.imu.rate_hz, s.name
            )));
        }
    }
    let log_rate_hz = effective_log_rate(s, log_rate_hz);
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
                    Ok(McapSink::create(
                        &l.path,
                        &l.scenario.to_toml(),
                        &l.name,
                        imu_full_rate,
                        l.analytic,
                        // The truth's turntable, whose frames the log's `/tf` shows.
                        &l.scenario.to_sim_config().turntable,
                    )?)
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

/// The rate runs over one truth (so of one IMU rate) are driven at: `--log-rate` if given
/// (see [`effective_log_rate`]), or with `--imu-full-rate` every IMU interval of the fastest
/// of `scenarios`.
pub fn log_rate(scenarios: &[&Scenario], log_rate_hz: Option<f64>, imu_full_rate: bool) -> f64 {
    let rate = scenarios
        .iter()
        .map(|s| effective_log_rate(s, log_rate_hz))
        .fold(f64::NAN, f64::max);
    let rate = if rate.is_nan() {
        log_rate_hz.unwrap_or(DEFAULT_LOG_RATE_HZ)
    } else {
        rate
    };
    if imu_full_rate {
        scenarios.iter().map(|s| s.imu.rate_hz).fold(rate, f64::max)
    } else {
        rate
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

/// The worker threads of a command's `--jobs` (default: all cores).
pub fn worker_pool(jobs: Option<u16>) -> Result<rayon::ThreadPool, CliError> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(j) = jobs {
        builder = builder.num_threads(usize::from(j));
    }
    builder
        .build()
        .map_err(|e| CliError::failure(format!("cannot start worker threads: {e}")))
}

/// What `--force` asks of a non-empty output directory: overwrite it, or refuse.
pub fn overwrite_if(force: bool) -> crate::output::Existing {
    if force {
        crate::output::Existing::Overwrite
    } else {
        crate::output::Existing::Refuse
    }
}
