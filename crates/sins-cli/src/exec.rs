//! Running scenarios: limits, MCAP sinks, lockstep groups, Ctrl-C.

use crate::error::CliError;
use crate::mcap_sink::McapSink;
use sins_core::errors::Summary;
use sins_core::scenario::Scenario;
use sins_core::sim::{log_decimation, run_group, NullSink, SampleSink, SimConfig};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

pub use sins_core::sweep::{MAX_LOGGED_PER_RUN, MAX_RUNS};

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
    let steps = sins_core::sweep::checked_steps(s).map_err(CliError::usage)?;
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

/// One scenario to simulate, with where its log goes.
pub struct Member<'a> {
    /// The scenario.
    pub scenario: &'a Scenario,
    /// Name recorded in the MCAP metadata.
    pub name: String,
    /// The MCAP file to write, if any.
    pub mcap: Option<PathBuf>,
}

/// Simulates scenarios that share trajectory, rate and duration in lockstep (one truth) or,
/// if they do not, one after the other. `Ok(None)` if Ctrl-C stopped it (no MCAP of this
/// group is left behind).
pub fn run_members(
    members: &[Member<'_>],
    log_rate_hz: f64,
    imu_full_rate: bool,
) -> Result<Option<Vec<Summary>>, CliError> {
    let cfgs: Vec<SimConfig> = members.iter().map(|m| m.scenario.to_sim_config()).collect();
    let log_rate = if imu_full_rate {
        cfgs.iter()
            .map(|c| c.imu.rate_hz)
            .fold(log_rate_hz, f64::max)
    } else {
        log_rate_hz
    };
    let mut sinks: Vec<Option<McapSink>> = Vec::with_capacity(members.len());
    for m in members {
        sinks.push(match &m.mcap {
            Some(p) => Some(McapSink::create(
                p,
                &m.scenario.to_toml(),
                &m.name,
                imu_full_rate,
            )?),
            None => None,
        });
    }
    let mut nulls: Vec<NullSink> = vec![NullSink; members.len()];
    let stop = || interrupted();
    let result = {
        let mut dyn_sinks: Vec<&mut dyn SampleSink> = sinks
            .iter_mut()
            .zip(nulls.iter_mut())
            .map(|(s, n)| match s {
                Some(s) => s as &mut dyn SampleSink,
                None => n as &mut dyn SampleSink,
            })
            .collect();
        match run_group(&cfgs, log_rate, &mut dyn_sinks, &stop) {
            Some(r) => r.ok(),
            None => {
                // Different trajectories: one at a time.
                let mut out = Vec::with_capacity(cfgs.len());
                let mut done = true;
                for (cfg, sink) in cfgs.iter().zip(dyn_sinks.iter_mut()) {
                    match sins_core::sim::run_until(cfg, log_rate, *sink, &stop) {
                        Ok(s) => out.push(s),
                        Err(_) => {
                            done = false;
                            break;
                        }
                    }
                }
                done.then_some(out)
            }
        }
    };
    match result {
        Some(summaries) => {
            for s in sinks.into_iter().flatten() {
                s.finish()?;
            }
            Ok(Some(summaries))
        }
        // Dropping the sinks removes their temporary files.
        None => Ok(None),
    }
}
