//! `sinsrot.budget`: the error budget of `sins_core::budget`, its `--verify` simulations on
//! threads with the GIL released, as the rows `sinsrot budget` writes
//! ([`sins_core::budget::Budget::table`], shared with the CLI).

use crate::args;
use crate::convert::SignalPoll;
use crate::tolerance::parallel;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sins_core::budget::{analyse, check_at, check_runs, parse_quantity, Field, DEFAULT_RUNS};

// The signature's literal default (a constant would show as `...` in the text signature the
// stubs are checked against) is the CLI's.
const _: () = assert!(DEFAULT_RUNS == 50);
use sins_core::tolerance::Series;
use sins_core::QUANTITIES;

/// The budget of `scenario` at `at_s` (None: the end), sorted by `sort`; with `verify`,
/// `runs` Monte Carlo runs per random source on `jobs` threads (None: all cores):
/// (rows as dicts of the CLI's columns, {at_s, sort, runs, chi2_ratio_interval,
/// largest_angle_rad}).
#[pyfunction]
#[pyo3(signature = (scenario, at_s = None, verify = false, runs = 50, sort = "horiz", jobs = None, yes = false))]
#[allow(clippy::too_many_arguments)]
pub fn budget<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    at_s: Option<f64>,
    verify: bool,
    runs: usize,
    sort: &str,
    jobs: Option<&Bound<'py, PyAny>>,
    yes: bool,
) -> PyResult<(Vec<Bound<'py, PyDict>>, Bound<'py, PyDict>)> {
    let scenario = args::scenario(scenario, "budget() expects")?;
    let cfg = scenario.inner.to_sim_config();
    sins_core::limits::checked_steps(&scenario.inner).map_err(PyValueError::new_err)?;
    let sort = parse_quantity(sort).map_err(PyValueError::new_err)?;
    let at_s = at_s.unwrap_or(cfg.steps() as f64 * cfg.dt_s());
    check_at(&cfg, at_s).map_err(PyValueError::new_err)?;
    if verify {
        check_runs(runs).map_err(PyValueError::new_err)?;
        let n = sins_core::budget::verify_run_count(&cfg, runs);
        crate::error::check_work("budget(verify=True)", n, n as f64 * cfg.duration_s, yes)?;
    }
    let threads = args::jobs(jobs)?;
    let poll = SignalPoll::new(py)?;
    let result = py.detach(|| {
        let map = |n: usize, f: &(dyn Fn(usize) -> Series + Sync)| parallel(n, f, threads, &poll);
        analyse(&cfg, at_s, sort, verify.then_some(runs), &map, &|| {
            poll.stopped()
        })
    });
    let Some(b) = result else {
        return Err(crate::convert::no_result(&cfg, &poll));
    };
    let rows = b
        .table()
        .into_iter()
        .map(|r| {
            let d = PyDict::new(py);
            for (k, f) in r {
                match f {
                    Field::Text(t) => d.set_item(k, t)?,
                    Field::Number(x) => d.set_item(k, x)?,
                }
            }
            Ok(d)
        })
        .collect::<PyResult<Vec<_>>>()?;
    let meta = PyDict::new(py);
    let (q, u) = QUANTITIES[b.sort];
    meta.set_item("at_s", b.at_s)?;
    meta.set_item("sort", format!("{q}_err_{u}"))?;
    meta.set_item("runs", b.runs)?;
    meta.set_item("chi2_ratio_interval", b.chi2_ratio)?;
    meta.set_item("largest_angle_rad", b.largest_angle_rad)?;
    Ok((rows, meta))
}
