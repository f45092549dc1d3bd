//! `sinsrot.ScenarioError`: the core's `sins_core::scenario::ScenarioError` as a Python
//! exception, a `ValueError` whose message is the CLI's one-line message (without its
//! `sinsrot: ` prefix) and whose attributes carry its parts.

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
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

/// Adds the exception class to the module, with class-level defaults of its attributes so
/// that an instance raised by user code (without them) still has them.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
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
