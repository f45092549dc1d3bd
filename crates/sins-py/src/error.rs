//! `sinsrot.ScenarioError`: the core's `sins_core::scenario::ScenarioError` as a Python
//! exception, a `ValueError` whose message is the CLI's one-line message (without its
//! `sinsrot: ` prefix) and whose attributes carry its parts; `sinsrot.InputLimitError` and
//! `sinsrot.WorkLimitError`, the limits of `sins_core::limits` on files and on work.

use pyo3::create_exception;
use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;
use sins_core::limits::{
    work_limit_passed, InputError, MAX_RUNS_WITHOUT_YES, MAX_RUN_HOURS_WITHOUT_YES,
};
use sins_core::scenario::ScenarioError as CoreError;

/// The name of `v`'s type, for messages.
pub fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "object".into())
}

/// A `ValueError` naming `key`, the value as given and what is allowed: a
/// `sinsrot.ScenarioError` in the core's words.
pub fn not_allowed(key: &str, value: &str, allowed: &str) -> PyErr {
    scenario_error(CoreError::custom(key, value, allowed))
}

create_exception!(
    sinsrot,
    ScenarioError,
    PyValueError,
    "A scenario key or an argument whose value the engine does not allow.\n\n\
     The message is the command's one-line message (without its ``sinsrot: `` prefix). \
     Attributes: ``key``, the dotted key path or argument name (``imu.gyro.bias_dph[2]``, \
     ``gyro``; empty for a file that cannot be read or a TOML syntax error); ``value``, \
     the offending value as written in TOML syntax, or None; ``allowed``, what is allowed \
     (for an unreadable file or a syntax error, the reason)."
);

create_exception!(
    sinsrot,
    InputLimitError,
    PyValueError,
    "A file that sinsrot does not read: larger than the limit of its kind, or a device or \
     a directory (refused by type before anything is read).\n\n\
     The message is the CLI's: it names the file, the limit and the flag that raises it. \
     Attributes: ``path``, the file; ``limit``, the name of the limit in \
     ``sins_core::limits`` (``MAX_SCENARIO_BYTES``, ``MAX_PIPED_MCAP_BYTES``, …; see \
     docs/limits.md)."
);

create_exception!(
    sinsrot,
    WorkLimitError,
    PyValueError,
    "Work above the limit that needs ``yes=True``: more than 1,000 runs or 1,000 simulated \
     run-hours (``sweep``, ``budget(verify=True)``, ``tolerance``).\n\n\
     Attributes: ``limit``, the name of the limit passed (``MAX_RUNS_WITHOUT_YES`` or \
     ``MAX_RUN_HOURS_WITHOUT_YES``); ``runs``; ``run_hours``."
);

/// A refused or unreadable file: `InputLimitError` for a limit (a size, a device, a
/// directory), `OSError` for the operating system's error, `KeyboardInterrupt` for a wait
/// for a FIFO's writer that Ctrl-C ended, `ValueError` for an MCAP file without its magic.
pub fn input_error(e: InputError) -> PyErr {
    match e {
        InputError::Io { error, .. } => error.into(),
        InputError::Interrupted { .. } => PyKeyboardInterrupt::new_err(e.to_string()),
        InputError::NotMcap { .. } => PyValueError::new_err(e.to_string()),
        _ => Python::attach(|py| {
            let err = InputLimitError::new_err(e.to_string());
            let instance = err.value(py);
            let attributes = instance
                .setattr("path", e.path().display().to_string())
                .and_then(|()| instance.setattr("limit", e.limit().unwrap_or_default()));
            match attributes {
                Ok(()) => err,
                Err(other) => other,
            }
        }),
    }
}

/// `WorkLimitError` unless `runs` runs of `run_s` simulated seconds in all are within the
/// limits that need `yes=True` (`what` names the call in the message).
pub fn check_work(what: &str, runs: usize, run_s: f64, yes: bool) -> PyResult<()> {
    let hours = run_s / 3600.0;
    let Some(limit) = work_limit_passed(runs, run_s).filter(|_| !yes) else {
        return Ok(());
    };
    Python::attach(|py| {
        let err = WorkLimitError::new_err(format!(
            "yes: {what} would start {runs} runs, {hours:.1} simulated run-hours: above the limit of {MAX_RUNS_WITHOUT_YES} runs or {MAX_RUN_HOURS_WITHOUT_YES} simulated run-hours ({limit}) that needs yes=True; nothing was started"
        ));
        let instance = err.value(py);
        let attributes = instance
            .setattr("limit", limit)
            .and_then(|()| instance.setattr("runs", runs))
            .and_then(|()| instance.setattr("run_hours", hours));
        match attributes {
            Ok(()) => Err(err),
            Err(other) => Err(other),
        }
    })
}

/// Adds the exception classes to the module, with class-level defaults of their attributes
/// so that an instance raised by user code (without them) still has them.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let input = py.get_type::<InputLimitError>();
    input.setattr("path", "")?;
    input.setattr("limit", "")?;
    m.add("InputLimitError", input)?;
    let work = py.get_type::<WorkLimitError>();
    work.setattr("limit", "")?;
    work.setattr("runs", 0)?;
    work.setattr("run_hours", 0.0)?;
    m.add("WorkLimitError", work)?;
    let class = py.get_type::<ScenarioError>();
    class.setattr("key", "")?;
    class.setattr("value", py.None())?;
    class.setattr("allowed", "")?;
    m.add("ScenarioError", class)
}

/// The core's error as a raised `sinsrot.ScenarioError`.
pub fn scenario_error(e: CoreError) -> PyErr {
    Python::attach(|py| {
        let err = ScenarioError::new_err(e.to_string());
        let instance = err.value(py);
        let attributes = instance
            .setattr("key", &e.key)
            .and_then(|()| instance.setattr("value", e.value.as_deref()))
            .and_then(|()| instance.setattr("allowed", &e.allowed));
        match attributes {
            Ok(()) => err,
            Err(other) => other,
        }
    })
}
