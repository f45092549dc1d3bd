//! `sinsrot.tolerance`: the calibration tolerances of `sins_core::tolerance`, computed on
//! threads with the GIL released, as the rows `sinsrot tolerance` writes.

use crate::args;
use crate::convert::SignalPoll;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sins_core::tolerance::{analyse, check, Budget, Values, MAX_ARCSEC};
use sins_core::QUANTITIES;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

/// Runs job `i` of `n` for every `i` on `threads` threads, while this (the calling) thread
/// looks for Ctrl-C; results in order (`None` for a job that did not finish).
pub(crate) fn parallel<T: Send>(
    n: usize,
    f: &(dyn Fn(usize) -> Option<T> + Sync),
    threads: usize,
    poll: &SignalPoll,
) -> Vec<Option<T>> {
    let next = AtomicUsize::new(0);
    let mut out: Vec<Option<T>> = (0..n).map(|_| None).collect();
    let (tx, rx) = mpsc::channel::<(usize, Option<T>)>();
    std::thread::scope(|s| {
        for _ in 0..threads.clamp(1, n.max(1)) {
            let tx = tx.clone();
            let next = &next;
            s.spawn(move || loop {
                if poll.stopped() {
                    break;
                }
                let i = next.fetch_add(1, Ordering::SeqCst);
                if i >= n || tx.send((i, f(i))).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        loop {
            match rx.recv_timeout(Duration::from_millis(20)) {
                Ok((i, r)) => out[i] = r,
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
            poll.poll();
        }
    });
    out
}

/// The tolerances of `scenario` (physical mode) for `budget` (`"heading_err_deg=0.05"`), on
/// `jobs` threads (None: all cores): (rows, {budget and baseline}); each row has `label`,
/// `key`, `sign` (+1, −1, NaN), `tolerance_arcsec` and `simulated` (NaN where the
/// budget is not reached up to the residuals' range) and `simulated_over_budget`.
#[pyfunction]
#[pyo3(signature = (scenario, budget, jobs = None, yes = false))]
pub fn tolerance<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    budget: &str,
    jobs: Option<&Bound<'py, PyAny>>,
    yes: bool,
) -> PyResult<(Vec<Bound<'py, PyDict>>, Bound<'py, PyDict>)> {
    let scenario = args::scenario(scenario, "tolerance() expects")?;
    let budget =
        Budget::parse(budget).map_err(|e| PyValueError::new_err(format!("budget: {e}")))?;
    let cfg = scenario.inner.to_sim_config();
    check(&cfg).map_err(PyValueError::new_err)?;
    sins_core::limits::checked_steps(&scenario.inner).map_err(PyValueError::new_err)?;
    let runs = sins_core::tolerance::run_count(&cfg);
    crate::error::check_work("tolerance()", runs, runs as f64 * cfg.duration_s, yes)?;
    let threads = args::jobs(jobs)?;
    let poll = SignalPoll::new(py)?;
    let result = py.detach(|| {
        let map = |n: usize, f: &(dyn Fn(usize) -> Values + Sync)| parallel(n, f, threads, &poll);
        analyse(&cfg, &budget, &map, &|| poll.stopped())
    });
    let Some(t) = result else {
        return Err(crate::convert::no_result(&cfg, &poll));
    };
    let nan = f64::NAN;
    let rows = t
        .rows()
        .iter()
        .map(|r| {
            let d = PyDict::new(py);
            let c = &r.confirmed;
            d.set_item("label", r.label)?;
            d.set_item("key", &r.key)?;
            d.set_item("sign", r.sign.unwrap_or(nan))?;
            d.set_item("tolerance_arcsec", c.tolerance_arcsec.unwrap_or(nan))?;
            d.set_item("simulated", c.simulated.unwrap_or(nan))?;
            d.set_item(
                "simulated_over_budget",
                c.simulated.map_or(nan, |s| s / budget.limit),
            )?;
            Ok(d)
        })
        .collect::<PyResult<Vec<_>>>()?;
    let meta = PyDict::new(py);
    let (q, u) = QUANTITIES[budget.quantity];
    meta.set_item("budget_key", &budget.key)?;
    meta.set_item("quantity", format!("{q}_err_{u}"))?;
    meta.set_item("final", budget.final_only)?;
    meta.set_item("limit", budget.limit)?;
    meta.set_item("max_arcsec", MAX_ARCSEC)?;
    meta.set_item("baseline_largest_angle_rad", t.baseline_largest_angle_rad)?;
    Ok((rows, meta))
}
