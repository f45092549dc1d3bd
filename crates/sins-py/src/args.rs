//! Python arguments to Rust values: the one place where the package checks and converts
//! what a caller passes. Every error names the argument: a `TypeError` for a value of the
//! wrong kind, a `ValueError` for one of the right kind that is not allowed. Values bound
//! for a scenario key are checked by the core's scenario reader ([`read_key`]).

// The helpers of messages live in `error`, which `convert` uses too: `args` (which reads a
// `Scenario` argument) and `convert` (which `scenario` uses) meet there, not in each other.
use crate::error::{not_allowed, scenario_error, type_name};
use crate::scenario::PyScenario;
use nalgebra::Matrix3;
use numpy::{AllowTypeChange, PyArrayLikeDyn};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyBytes, PyString, PyType};
use sins_core::scenario::{string_literal, Scenario};

/// `repr(v)`, for messages (the type's name if `repr` fails).
fn repr(v: &Bound<'_, PyAny>) -> String {
    v.repr()
        .map(|r| r.to_string())
        .unwrap_or_else(|_| type_name(v))
}

/// A `sinsrot.Scenario` argument; `expects` starts the message, e.g. "run() expects".
pub fn scenario<'py>(v: &Bound<'py, PyAny>, expects: &str) -> PyResult<PyRef<'py, PyScenario>> {
    v.extract::<PyRef<'py, PyScenario>>().map_err(|_| {
        PyTypeError::new_err(format!(
            "{expects} a sinsrot.Scenario, not {}; build one with Scenario.shipped(), \
             Scenario.from_file() or Scenario.from_toml()",
            type_name(v)
        ))
    })
}

/// True or False (a NumPy bool too); no other value stands for one.
pub fn flag(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<bool> {
    let Some(v) = v else {
        return Ok(false);
    };
    v.extract::<bool>().map_err(|_| {
        PyTypeError::new_err(format!("{name}: expected True or False, got {}", repr(v)))
    })
}

/// Whether `v` is a real number (`numbers.Real`: int, float, NumPy numbers) and not a bool.
fn is_real(v: &Bound<'_, PyAny>) -> PyResult<bool> {
    static REAL: PyOnceLock<Py<PyType>> = PyOnceLock::new();
    let real = REAL.import(v.py(), "numbers", "Real")?;
    Ok(!v.is_instance_of::<PyBool>() && v.is_instance(real)?)
}

/// One number, in `unit`.
pub fn number(name: &str, unit: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if is_real(v)? {
        return v.extract::<f64>();
    }
    Err(PyTypeError::new_err(format!(
        "{name}: expected a number ({unit}), got {}",
        repr(v)
    )))
}

/// One number in `unit`, or None.
pub fn optional_number(
    name: &str,
    unit: &str,
    v: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<f64>> {
    match v {
        None => Ok(None),
        Some(v) if is_real(v)? => Ok(Some(v.extract::<f64>()?)),
        Some(v) => Err(PyTypeError::new_err(format!(
            "{name}: expected a number ({unit}) or None, got {}",
            repr(v)
        ))),
    }
}

/// A list of numbers in `unit` from None (none), one number, or an iterable of numbers.
pub fn numbers(name: &str, unit: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<f64>> {
    let Some(v) = v else {
        return Ok(Vec::new());
    };
    let wrong = |x: &Bound<'_, PyAny>| {
        PyTypeError::new_err(format!(
            "{name}: expected numbers ({unit}), got {}",
            repr(x)
        ))
    };
    if is_real(v)? {
        return Ok(vec![v.extract::<f64>()?]);
    }
    if is_text(v) {
        return Err(wrong(v));
    }
    let items = v.try_iter().map_err(|_| wrong(v))?;
    items
        .map(|x| {
            let x = x?;
            if is_real(&x)? {
                x.extract::<f64>()
            } else {
                Err(wrong(&x))
            }
        })
        .collect()
}

/// A str or bytes: iterable, but never a list of values here.
fn is_text(v: &Bound<'_, PyAny>) -> bool {
    v.is_instance_of::<PyString>() || v.is_instance_of::<PyBytes>()
}

/// Lists of numbers (angles in degrees) from None (none), one list of numbers, or an
/// iterable of them; NumPy arrays through `tolist()`. Their length is left to the reader of
/// the key they go to.
pub fn angle_lists(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<Vec<f64>>> {
    let Some(v) = v else {
        return Ok(Vec::new());
    };
    let wrong = |x: &Bound<'_, PyAny>| {
        PyTypeError::new_err(format!(
            "{name}: expected triples [x, y, z] of angles in degrees, got {}",
            repr(x)
        ))
    };
    let plain = if v.hasattr("tolist")? {
        v.call_method0("tolist")?
    } else {
        v.clone()
    };
    if is_text(&plain) {
        return Err(wrong(v));
    }
    let items = plain
        .try_iter()
        .map_err(|_| wrong(v))?
        .collect::<PyResult<Vec<_>>>()?;
    let mut one = !items.is_empty();
    for x in &items {
        one &= is_real(x)?;
    }
    if one {
        return Ok(vec![numbers(name, "°", Some(&plain))?]);
    }
    items
        .iter()
        .map(|t| {
            if is_text(t) || t.try_iter().is_err() {
                Err(wrong(t))
            } else {
                numbers(name, "°", Some(t))
            }
        })
        .collect()
}

/// One word (str).
pub fn word(name: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    v.cast::<PyString>()
        .map_err(|_| {
            PyTypeError::new_err(format!("{name}: expected a word (str), got {}", repr(v)))
        })?
        .to_cow()
        .map(|s| s.into_owned())
}

/// A list of words from None (none), one str, or an iterable of str.
pub fn words(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    let Some(v) = v else {
        return Ok(Vec::new());
    };
    if v.is_instance_of::<PyString>() {
        return Ok(vec![word(name, v)?]);
    }
    let wrong = || {
        PyTypeError::new_err(format!(
            "{name}: expected a word (str) or a list of words, got {}",
            repr(v)
        ))
    };
    if v.is_instance_of::<PyBytes>() {
        return Err(wrong());
    }
    v.try_iter()
        .map_err(|_| wrong())?
        .map(|w| {
            let w = w?;
            w.cast::<PyString>()
                .map_err(|_| {
                    PyTypeError::new_err(format!("{name}: expected words (str), got {}", repr(&w)))
                })?
                .to_cow()
                .map(|s| s.into_owned())
        })
        .collect()
}

/// A `jobs` argument: the number of worker threads, an integer ≥ 1, or None for all cores.
pub fn jobs(v: Option<&Bound<'_, PyAny>>) -> PyResult<usize> {
    match v {
        None => Ok(std::thread::available_parallelism().map_or(1, |p| p.get())),
        Some(j) => Ok(integer(
            "jobs",
            j,
            1,
            i64::MAX,
            "an integer >= 1 (or None: all cores)",
        )? as usize),
    }
}

/// An integer (anything `operator.index` takes) in [`lo`, `hi`]; `allowed` describes the
/// range in the message.
pub fn integer(name: &str, v: &Bound<'_, PyAny>, lo: i64, hi: i64, allowed: &str) -> PyResult<i64> {
    static INDEX: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    let index = INDEX.import(v.py(), "operator", "index")?;
    let i = index.call1((v,)).map_err(|_| {
        PyTypeError::new_err(format!("{name}: expected an integer, got {}", repr(v)))
    })?;
    match i.extract::<i64>() {
        Ok(i) if (lo..=hi).contains(&i) => Ok(i),
        _ => Err(not_allowed(name, &i.str()?.to_cow()?, allowed)),
    }
}

/// An array of float64 from anything `numpy.asarray` takes; an error keeps NumPy's type
/// and message, after the argument's name.
pub fn array<'py>(
    name: &str,
    v: &Bound<'py, PyAny>,
) -> PyResult<PyArrayLikeDyn<'py, f64, AllowTypeChange>> {
    v.extract::<PyArrayLikeDyn<'py, f64, AllowTypeChange>>()
        .map_err(|e| {
            let py = v.py();
            PyErr::from_type(e.get_type(py), format!("{name}: {}", e.value(py)))
        })
}

/// A shape as Python prints it: `(3,)`, `(2, 3)`.
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => {
            let dims: Vec<String> = shape.iter().map(|n| n.to_string()).collect();
            format!("({})", dims.join(", "))
        }
    }
}

/// Three numbers (an array-like of shape (3,)).
pub fn vec3(name: &str, v: &Bound<'_, PyAny>) -> PyResult<[f64; 3]> {
    let a = array(name, v)?;
    let view = a.as_array();
    let values: Vec<f64> = view.iter().copied().collect();
    match values[..] {
        [x, y, z] if view.ndim() == 1 => Ok([x, y, z]),
        _ => Err(PyValueError::new_err(format!(
            "{name}: expected three numbers, got shape {}",
            shape_text(view.shape())
        ))),
    }
}

/// A 3×3 matrix (an array-like of shape (3, 3)), or None.
pub fn matrix3(name: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Matrix3<f64>>> {
    let Some(v) = v else {
        return Ok(None);
    };
    let a = array(name, v)?;
    let view = a.as_array();
    let values: Vec<f64> = view.iter().copied().collect();
    if view.shape() != [3, 3] {
        return Err(PyValueError::new_err(format!(
            "{name}: expected a 3×3 matrix, got shape {}",
            shape_text(view.shape())
        )));
    }
    // Row-major: the iteration order of a (3, 3) array.
    Ok(Some(Matrix3::from_row_slice(&values)))
}

/// The value the scenario reader makes of `literal` (TOML) for `key`: the default scenario
/// with `key` set, then read back with `get`. The reader holds every key's words, shape and
/// range, so a value here is checked as `--set key=literal` would be, with its message.
pub fn read_key<T>(key: &str, literal: &str, get: impl FnOnce(&Scenario) -> T) -> PyResult<T> {
    Scenario::default()
        .with_override(key, literal)
        .map(|s| get(&s))
        .map_err(scenario_error)
}

/// A word as the scenario reader reads it for `key` (e.g. `nav.mode`).
pub fn read_word<T>(key: &str, word: &str, get: impl FnOnce(&Scenario) -> T) -> PyResult<T> {
    read_key(key, &string_literal(word), get)
}
