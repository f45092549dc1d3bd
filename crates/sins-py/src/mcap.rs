//! `read_mcap` and `read_mcap_metadata`: the CLI's logs read by the CLI's own reader
//! (`sins_mcap`) and turned into NumPy columns here, with the
//! GIL released while the file is read and decoded.
//!
//! The columns follow the rules the package's pure-Python reader had, so that a JSON log
//! reads back exactly as before and a protobuf log of the same run the same: per topic,
//! `log_time_s` and then every field in the order first met, nested objects flattened with
//! dots, each field one array of the most specific kind — bool; int64 (integers, none
//! missing); float64 (numbers, a missing one NaN); 2-D float64 (lists of numbers of one
//! length, `null` NaN); else an object array of Python values — and a number field the
//! channel's schema declares but no message has, NaN throughout.

use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;
use sins_core::limits::{read_bounded, InputError, InputKind};
use sins_mcap::{log_of_topics, metadata_from_bytes, TopicLog};
use std::collections::HashMap;

/// One field over the messages of a topic.
enum Column {
    Bool(Vec<bool>),
    Int(Vec<i64>),
    Float(Vec<f64>),
    /// Row-major, `width` values per message.
    Rows(usize, Vec<f64>),
    /// `None` where a message has no value.
    Object(Vec<Option<Value>>),
}

/// The fields of a topic being gathered: names in the order first met, and per field one
/// cell per message.
struct Fields<'a> {
    order: Vec<String>,
    cells: Vec<Vec<Option<&'a Value>>>,
    at: HashMap<String, usize>,
    messages: usize,
}

impl<'a> Fields<'a> {
    /// Message `row`'s value `v` under `key`, flattened: an object's fields as `key.field`,
    /// anything else (a list included) as it is; `null` is no value. `key` is a reused
    /// buffer: a name is allocated only when first met.
    fn add(&mut self, v: &'a Value, key: &mut String, row: usize) {
        match v {
            Value::Object(m) => {
                for (k, x) in m {
                    let len = key.len();
                    if len > 0 {
                        key.push('.');
                    }
                    key.push_str(k);
                    self.add(x, key, row);
                    key.truncate(len);
                }
            }
            Value::Null => {}
            _ => {
                let j = match self.at.get(key.as_str()) {
                    Some(&j) => j,
                    None => {
                        self.order.push(key.clone());
                        self.cells.push(vec![None; self.messages]);
                        self.at.insert(key.clone(), self.cells.len() - 1);
                        self.cells.len() - 1
                    }
                };
                self.cells[j][row] = Some(v);
            }
        }
    }
}

/// A JSON number that is an integer (not written with a fraction or exponent).
fn integer(v: &Value) -> Option<i64> {
    match v {
        Value::Number(n) if !n.is_f64() => n.as_i64(),
        _ => None,
    }
}

/// The most specific column of `values` (one per message, `None` where missing).
fn column(values: Vec<Option<&Value>>) -> Column {
    let present = || values.iter().flatten().copied();
    let any = values.iter().any(Option::is_some);
    let complete = values.iter().all(Option::is_some);
    if any && complete && present().all(Value::is_boolean) {
        return Column::Bool(present().map(|v| v.as_bool() == Some(true)).collect());
    }
    if any && present().all(|v| integer(v).is_some()) {
        if complete {
            return Column::Int(present().filter_map(integer).collect());
        }
        let f = values
            .iter()
            .map(|v| v.and_then(integer).map_or(f64::NAN, |i| i as f64));
        return Column::Float(f.collect());
    }
    if present().all(Value::is_number) {
        let f = values
            .iter()
            .map(|v| v.and_then(Value::as_f64).unwrap_or(f64::NAN));
        return Column::Float(f.collect());
    }
    if any && complete && present().all(Value::is_array) {
        let rows: Vec<&Vec<Value>> = present().filter_map(Value::as_array).collect();
        let width = rows[0].len();
        let numeric = rows
            .iter()
            .all(|r| r.iter().all(|x| x.is_number() || x.is_null()));
        if numeric && rows.iter().all(|r| r.len() == width) {
            let data = rows
                .iter()
                .flat_map(|r| r.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)))
                .collect();
            return Column::Rows(width, data);
        }
    }
    Column::Object(values.into_iter().map(|v| v.cloned()).collect())
}

/// The columns of one topic, `log_time_s` first.
fn columns(t: &TopicLog) -> Vec<(String, Column)> {
    let mut f = Fields {
        order: Vec::new(),
        cells: Vec::new(),
        at: HashMap::new(),
        messages: t.messages.len(),
    };
    let mut key = String::new();
    for (row, (_, m)) in t.messages.iter().enumerate() {
        key.clear();
        f.add(m, &mut key, row);
    }
    // Nanoseconds / 1e9, as the mcap package's reader gave them: 30 s is 30.0 exactly.
    let mut out = vec![(
        "log_time_s".to_string(),
        Column::Float(t.messages.iter().map(|(ns, _)| *ns as f64 / 1e9).collect()),
    )];
    for k in &t.number_fields {
        if !f.at.contains_key(k) && k != "log_time_s" {
            f.order.push(k.clone());
            f.cells.push(Vec::new()); // all missing: NaN below
        }
    }
    let n = t.messages.len();
    out.extend(f.order.into_iter().zip(f.cells).map(|(k, cells)| {
        let c = if cells.is_empty() {
            Column::Float(vec![f64::NAN; n])
        } else {
            column(cells)
        };
        (k, c)
    }));
    out
}

/// A JSON value as a Python one (dicts keep their order).
fn py_value<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) if !n.is_f64() => i.into_pyobject(py)?.into_any(),
            (_, Some(u)) if !n.is_f64() => u.into_pyobject(py)?.into_any(),
            _ => n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| py_value(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, py_value(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A column of `n` messages as a NumPy array.
fn py_column<'py>(py: Python<'py>, c: Column, n: usize) -> PyResult<Bound<'py, PyAny>> {
    Ok(match c {
        Column::Bool(v) => PyArray1::from_vec(py, v).into_any(),
        Column::Int(v) => PyArray1::from_vec(py, v).into_any(),
        Column::Float(v) => PyArray1::from_vec(py, v).into_any(),
        Column::Rows(width, v) => PyArray1::from_vec(py, v).reshape([n, width])?.into_any(),
        Column::Object(v) => {
            let objs = v
                .iter()
                .map(|x| match x {
                    Some(x) => py_value(py, x).map(Bound::unbind),
                    None => Ok(py.None()),
                })
                .collect::<PyResult<Vec<Py<PyAny>>>>()?;
            PyArray1::from_vec(py, objs).into_any()
        }
    })
}

/// The file at `path`, read (by the bounded reader) and decoded with the GIL released: an
/// unreadable file is the `OSError` Python gives for it, a device, a directory or a pipe
/// past its cap `sinsrot.InputLimitError`, a file that is not a complete MCAP log a
/// `ValueError`.
fn read<T: Send>(
    py: Python<'_>,
    path: &str,
    f: impl FnOnce(&[u8], &str) -> Result<T, sins_mcap::Error> + Send,
) -> PyResult<T> {
    let r = py.detach(|| -> Result<Result<T, String>, InputError> {
        let bytes = read_bounded(std::path::Path::new(path), InputKind::Mcap)?;
        Ok(f(&bytes, path).map_err(|e| e.message))
    });
    match r {
        Ok(Ok(t)) => Ok(t),
        Ok(Err(message)) => Err(PyValueError::new_err(message)),
        Err(e) => Err(crate::error::input_error(e)),
    }
}

/// The topics of the MCAP file at `path` as `{topic: {field: array}}` (see the module
/// documentation), in the order of their channels: every topic, or those of `topics` (each
/// one the file must have). The file is read once and decoded one topic at a time, so that
/// only one topic's decoded messages are held beside its arrays: a 1 h log read whole took
/// 1.5 GB when every topic was decoded at once.
#[pyfunction]
#[pyo3(signature = (path, topics = None))]
pub fn read_mcap<'py>(
    py: Python<'py>,
    path: &str,
    topics: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyDict>> {
    let bytes = py
        .detach(|| read_bounded(std::path::Path::new(path), InputKind::Mcap))
        .map_err(crate::error::input_error)?;
    let decode = |wanted: &[&str]| -> PyResult<Vec<TopicLog>> {
        py.detach(|| log_of_topics(&bytes, path, Some(wanted)))
            .map_err(|e| PyValueError::new_err(e.message))
    };
    // The topics the file has (no message decoded), then the ones asked for.
    let all: Vec<String> = decode(&[])?.into_iter().map(|t| t.topic).collect();
    let asked = match topics {
        None => all.clone(),
        Some(asked) => {
            if let Some(t) = asked.iter().find(|t| !all.contains(t)) {
                return Err(PyValueError::new_err(format!(
                    "topics: `{path}` has no topic `{t}`; it has {}",
                    all.join(", ")
                )));
            }
            all.iter().filter(|t| asked.contains(t)).cloned().collect()
        }
    };
    let out = PyDict::new(py);
    for topic in &asked {
        let log = decode(&[topic.as_str()])?;
        let Some(t) = log.iter().find(|t| &t.topic == topic) else {
            continue;
        };
        let d = PyDict::new(py);
        for (k, c) in columns(t) {
            d.set_item(k, py_column(py, c, t.messages.len())?)?;
        }
        out.set_item(&t.topic, d)?;
    }
    Ok(out)
}

/// The metadata records of the MCAP file at `path`: `{name: {key: value}}`.
#[pyfunction]
pub fn read_mcap_metadata<'py>(py: Python<'py>, path: &str) -> PyResult<Bound<'py, PyDict>> {
    let records = read(py, path, metadata_from_bytes)?;
    let out = PyDict::new(py);
    for (name, entries) in records {
        let d = PyDict::new(py);
        for (k, v) in entries {
            d.set_item(k, v)?;
        }
        out.set_item(name, d)?;
    }
    Ok(out)
}
