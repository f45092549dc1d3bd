//! Running scenarios: limits, MCAP sinks, lockstep groups (with analytic predictions), Ctrl-C.

use crate::error::CliError;
use crate::mcap::McapSink;
use sins_core::analytic::{
    predict, run_group_with_predictions, NullPredictionSink, Prediction, RunSink,
};
use sins_core::errors::Summary;
use sins_core::scenario::Scenario;
use sins_core::sim::{log_decimation, NullSink, SimConfig};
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
    /// The prediction (an index into the group's predicted scenarios) whose samples go on
    /// this member's `/analytic` channel; `None`: no such channel.
    pub prediction: Option<usize>,
}

/// What a group of members gives: their summaries and the predictions, in order.
pub type Outcome = (Vec<Summary>, Vec<Prediction>);

/// Simulates scenarios that share trajectory, rate and duration in lockstep (one truth),
/// with the analytic predictions of `predicted` over the same truth, or, if they do not
/// share it, one after the other. `Ok(None)` if Ctrl-C stopped it (no MCAP of this group is
/// left behind).
pub fn run_members(
    members: &[Member<'_>],
    predicted: &[&Scenario],
    log_rate_hz: f64,
    imu_full_rate: bool,
) -> Result<Option<Outcome>, CliError> {
    let cfgs: Vec<SimConfig> = members.iter().map(|m| m.scenario.to_sim_config()).collect();
    let pcfgs: Vec<SimConfig> = predicted.iter().map(|s| s.to_sim_config()).collect();
    let of: Vec<Option<usize>> = members.iter().map(|m| m.prediction).collect();
    if let Some(j) = of.iter().flatten().find(|&&j| j >= pcfgs.len()) {
        return Err(CliError::failure(format!(
            "internal error: a run takes prediction {j} of {}",
            pcfgs.len()
        )));
    }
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
                m.prediction.is_some(),
            )?),
            None => None,
        });
    }
    let mut nulls: Vec<NullSink> = vec![NullSink; members.len()];
    let stop = || interrupted();
    let result = {
        let mut dyn_sinks: Vec<&mut dyn RunSink> = sinks
            .iter_mut()
            .zip(nulls.iter_mut())
            .map(|(s, n)| match s {
                Some(s) => s as &mut dyn RunSink,
                None => n as &mut dyn RunSink,
            })
            .collect();
        match run_group_with_predictions(&cfgs, &pcfgs, &of, log_rate, &mut dyn_sinks, &stop) {
            Some(r) => r.ok(),
            None => one_by_one(&cfgs, &pcfgs, &of, log_rate, &mut dyn_sinks, &stop)?,
        }
    };
    match result {
        Some(outcome) => {
            for s in sinks.into_iter().flatten() {
                s.finish()?;
            }
            Ok(Some(outcome))
        }
        // Dropping the sinks removes their temporary files.
        None => Ok(None),
    }
}

/// Runs that do not share a trajectory: each on its own truth, with its prediction over the
/// same truth (a prediction has its run's trajectory: it is the run's scenario); predictions
/// no run takes, on their own. `Ok(None)` if stopped.
fn one_by_one(
    cfgs: &[SimConfig],
    pcfgs: &[SimConfig],
    of: &[Option<usize>],
    log_rate: f64,
    sinks: &mut [&mut dyn RunSink],
    stop: &dyn Fn() -> bool,
) -> Result<Option<Outcome>, CliError> {
    let mut summaries = Vec::with_capacity(cfgs.len());
    let mut predictions: Vec<Option<Prediction>> = vec![None; pcfgs.len()];
    for ((cfg, sink), j) in cfgs.iter().zip(sinks.iter_mut()).zip(of) {
        let (pred, one_of): (&[SimConfig], [Option<usize>; 1]) = match j {
            Some(j) => (std::slice::from_ref(&pcfgs[*j]), [Some(0)]),
            None => (&[], [None]),
        };
        let mut one: [&mut dyn RunSink; 1] = [&mut **sink];
        let r = run_group_with_predictions(
            std::slice::from_ref(cfg),
            pred,
            &one_of,
            log_rate,
            &mut one,
            stop,
        )
        .ok_or_else(|| {
            CliError::failure("internal error: a run and its prediction do not share the truth")
        })?;
        let Ok((s, p)) = r else {
            return Ok(None);
        };
        summaries.push(s[0]);
        if let (Some(j), Some(p)) = (j, p.first()) {
            predictions[*j] = Some(*p);
        }
    }
    let mut out = Vec::with_capacity(pcfgs.len());
    for (c, p) in pcfgs.iter().zip(predictions) {
        match p {
            Some(p) => out.push(p),
            None => match predict(c, log_rate, &mut NullPredictionSink, stop) {
                Ok(p) => out.push(p),
                Err(_) => return Ok(None),
            },
        }
    }
    Ok(Some((summaries, out)))
}
