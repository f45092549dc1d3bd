//! Conversions between Python values and the core's types: TOML literals for overrides,
//! summary-row cells, and the signal polling that lets Ctrl-C stop a run.

use crate::error::{not_allowed, type_name};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use sins_core::row::Cell;
use sins_core::scenario::{float_literal, string_literal};
use std::fmt::Write as _;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

pub use sins_core::limits::{MAX_LOGGED_PER_RUN, MAX_RUNS, MAX_STEPS_PER_RUN};

/// Deepest nesting of lists and dicts accepted in an override value (a list that contains
/// itself would otherwise recurse until the stack overflows).
const MAX_DEPTH: usize = 32;

/// The TOML literal of a Python override value for `key`: bool → `true`/`false`, int →
/// integer, float → float (`nan`, `inf` included, so the core names the key in its error),
/// str → basic string, list/tuple → array, dict → inline table; NumPy scalars and arrays
/// through their `tolist()`.
pub fn toml_literal(key: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    let mut out = String::new();
    write_literal(key, v, &mut out, 0)?;
    Ok(out)
}

fn write_literal(key: &str, v: &Bound<'_, PyAny>, out: &mut String, depth: usize) -> PyResult<()> {
    if depth > MAX_DEPTH {
        return Err(not_allowed(
            key,
            "…",
            &format!("a value nested at most {MAX_DEPTH} levels deep"),
        ));
    }
    if v.is_instance_of::<PyBool>() {
        out.push_str(if v.is_truthy()? { "true" } else { "false" });
    } else if v.is_instance_of::<PyInt>() {
        match v.extract::<i64>() {
            Ok(i) => {
                let _ = write!(out, "{i}");
            }
            Err(_) => {
                return Err(not_allowed(
                    key,
                    &v.str()?.to_string_lossy(),
                    "an integer in [-9223372036854775808, 9223372036854775807] (a TOML integer)",
                ))
            }
        }
    } else if v.is_instance_of::<PyFloat>() {
        out.push_str(&float_literal(v.extract::<f64>()?));
    } else if let Ok(s) = v.cast::<PyString>() {
        out.push_str(&string_literal(&s.to_cow()?));
    } else if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        out.push('[');
        for (i, item) in v.try_iter()?.enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            write_literal(key, &item?, out, depth + 1)?;
        }
        out.push(']');
    } else if let Ok(d) = v.cast::<PyDict>() {
        out.push('{');
        for (i, (k, item)) in d.iter().enumerate() {
            let k = k.cast::<PyString>().map_err(|_| {
                PyTypeError::new_err(format!(
                    "key `{key}`: the keys of a table value must be str, not {}",
                    type_name(&k)
                ))
            })?;
            out.push_str(if i > 0 { ", " } else { " " });
            out.push_str(&string_literal(&k.to_cow()?));
            out.push_str(" = ");
            write_literal(key, &item, out, depth + 1)?;
        }
        out.push_str(if d.is_empty() { "}" } else { " }" });
    } else if v.hasattr("tolist")? && v.hasattr("dtype")? {
        // A NumPy scalar or array: its Python equivalent (a 0-d value gives a scalar).
        let plain = v.call_method0("tolist")?;
        if plain.hasattr("dtype")? {
            return Err(unsupported(key, v));
        }
        write_literal(key, &plain, out, depth + 1)?;
    } else {
        return Err(unsupported(key, v));
    }
    Ok(())
}

fn unsupported(key: &str, v: &Bound<'_, PyAny>) -> PyErr {
    PyTypeError::new_err(format!(
        "key `{key}`: a value of type {} cannot be written as TOML; allowed: bool, int, float, str, list, tuple, dict (and NumPy numbers and arrays)",
        type_name(v)
    ))
}

/// What iterates over the `(key, value)` items of `obj`: a dict's (or any mapping's)
/// `items()`, or `obj` itself if it is an iterable of pairs; `None` for an absent argument
/// or Python's None.
pub fn items_of<'py>(obj: Option<&Bound<'py, PyAny>>) -> PyResult<Option<Bound<'py, PyAny>>> {
    match obj {
        None => Ok(None),
        Some(o) if o.is_none() => Ok(None),
        Some(o) if o.hasattr("items")? => Ok(Some(o.call_method0("items")?)),
        Some(o) => Ok(Some(o.clone())),
    }
}

/// `(key, TOML literal)` pairs from a dict (or any mapping with `items()`, or an iterable of
/// pairs), in iteration order; `None` gives none.
pub fn override_pairs(overrides: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<(String, String)>> {
    let Some(items) = items_of(overrides)? else {
        return Ok(Vec::new());
    };
    let mut pairs = Vec::new();
    for item in items.try_iter()? {
        let item = item?;
        let (k, v): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item.extract().map_err(|_| {
            PyTypeError::new_err(
                "overrides: expected a dict {\"key.path\": value} (or (key, value) pairs)",
            )
        })?;
        let k = k.cast::<PyString>().map_err(|_| {
            PyTypeError::new_err(format!(
                "overrides: keys are dotted key paths (str), not {}",
                type_name(&k)
            ))
        })?;
        let key = k.to_cow()?.into_owned();
        let literal = toml_literal(&key, &v)?;
        pairs.push((key, literal));
    }
    Ok(pairs)
}

/// A summary row as a dict in column order, as the CLI's `summary.json` has it: text → str,
/// the seed → int, numbers → float (NaN and ±inf too, which JSON writes as null).
pub fn row_dict<'py>(py: Python<'py>, row: &[(String, Cell)]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, c) in row {
        match c {
            Cell::Text(s) => d.set_item(k, s)?,
            Cell::Integer(i) => d.set_item(k, *i)?,
            Cell::Number(x) => d.set_item(k, *x)?,
        }
    }
    Ok(d)
}

/// How often the running simulation takes the GIL to look for Ctrl-C, at most.
const POLL_INTERVAL: Duration = Duration::from_millis(50);

/// Ctrl-C for code that runs with the GIL released.
///
/// Python runs signal handlers only on its main thread, so only a call made from the main
/// thread polls: at most every [`POLL_INTERVAL`] it briefly takes the GIL and calls
/// `check_signals()` (which runs the handler: KeyboardInterrupt for SIGINT). The exception
/// is kept and raised once the simulation has stopped. Workers of a parallel sweep only read
/// [`SignalPoll::stopped`].
pub struct SignalPoll {
    main_thread: bool,
    last: Mutex<Instant>,
    stopped: AtomicBool,
    error: Mutex<Option<PyErr>>,
}

impl SignalPoll {
    /// A poller for a call made on the current thread.
    pub fn new(py: Python<'_>) -> PyResult<Self> {
        let threading = py.import("threading")?;
        let main = threading.call_method0("main_thread")?;
        let current = threading.call_method0("current_thread")?;
        Ok(Self {
            main_thread: main.is(&current),
            last: Mutex::new(Instant::now()),
            stopped: AtomicBool::new(false),
            error: Mutex::new(None),
        })
    }

    /// Whether a signal handler raised (from any thread's point of view).
    pub fn stopped(&self) -> bool {
        self.stopped.load(Ordering::SeqCst)
    }

    /// On the calling (main) thread, with the GIL released: runs pending signal handlers
    /// if the last look was long enough ago; returns whether to stop.
    pub fn poll(&self) -> bool {
        if self.stopped() {
            return true;
        }
        if !self.main_thread {
            return false;
        }
        {
            let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
            if last.elapsed() < POLL_INTERVAL {
                return false;
            }
            *last = Instant::now();
        }
        if let Err(e) = Python::attach(|py| py.check_signals()) {
            *self.error.lock().unwrap_or_else(|e| e.into_inner()) = Some(e);
            self.stopped.store(true, Ordering::SeqCst);
            return true;
        }
        false
    }

    /// The exception to raise after a stop (KeyboardInterrupt if none was kept).
    pub fn take_error(&self) -> PyErr {
        self.error
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take()
            .unwrap_or_else(|| PyKeyboardInterrupt::new_err("interrupted"))
    }
}

/// The exception of an analysis of `cfg` that gave no result (`budget`, `tolerance`): the
/// stop's, or else a `RuntimeError` for a run whose self-alignment failed, the only other
/// cause (the runs it simulates differ from `cfg` in sensor errors or geometry, not in the
/// filter's assumptions, so `cfg`'s own alignment, aligned only on this path, names it).
pub fn no_result(cfg: &sins_core::SimConfig, poll: &SignalPoll) -> PyErr {
    let aligns = cfg.nav.init == sins_core::Initialisation::SelfAlign;
    match (aligns && !poll.stopped())
        .then(|| sins_core::align(cfg, &mut |_| {}).err())
        .flatten()
    {
        Some(e) => PyRuntimeError::new_err(format!("self-alignment: {e}")),
        None => poll.take_error(),
    }
}

/// The exception of a run that gave no result: the stop's (see [`SignalPoll::take_error`]),
/// or a `RuntimeError` for a self-alignment that failed, as `align()` raises it.
pub fn run_error(e: sins_core::RunError, poll: &SignalPoll) -> PyErr {
    match e {
        sins_core::RunError::Interrupted(_) => poll.take_error(),
        e @ sins_core::RunError::Align { .. } => PyRuntimeError::new_err(e.to_string()),
    }
}
